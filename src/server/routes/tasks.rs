//! `/v1/tasks`: create, list, read, cancel/delete, path, graph (served from the stored result,
//! never re-planned).

use axum::Json;
use axum::extract::{Path, State};
use axum::http::StatusCode;
use axum::http::header::CONTENT_TYPE;
use axum::response::{IntoResponse, Response};
use serde::Deserialize;
use utoipa::IntoParams;

use crate::server::problem::{
    ApiJsonBody, ApiQuery, NoSuchTask, NotJson, Problem, ServerFault, TokenRequired,
};
use crate::server::store::{TaskRow, TaskStatus};
use crate::server::views::{Created, PathView, TaskBody, TaskModelsView, TaskPage, TaskView};
use crate::server::{AppState, unknown_task};
use crate::task::{TaskKind, TaskSpec};

/// Paging of a list.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct PageQuery {
    /// Index of the first item (default 0).
    pub offset: Option<u64>,
    /// Page size (default 50, at most 500).
    pub limit: Option<u64>,
}

/// Submits a task. The body is checked (form, magnitudes, contact formation indices) at once;
/// the generation runs in the worker pool. Watch the task with `GET /v1/tasks/{id}` or its
/// events.
#[utoipa::path(post, path = "/v1/tasks", tag = "tasks", operation_id = "create_task",
    request_body(content = TaskBody, description = "A task: a planning task as in fixtures/cube_corner.json, or an explicit path as in fixtures/cube_corner_demonstration.json", content_type = "application/json"),
    responses(
        (status = 202, description = "Accepted and queued; `Location` names the task", body = Created,
            headers(("Location" = String, description = "URL of the new task"))),
        (status = 400, description = "The body is not JSON", body = Problem, content_type = "application/problem+json"),
        TokenRequired,
        (status = 413, description = "The body, or an inline model, is too large", body = Problem, content_type = "application/problem+json"),
        NotJson,
        (status = 422, description = "The task is invalid (form, magnitudes, models, features, path), or a setting is outside the server's limits (rate, steps, budgets, counts, coordinates: see the settings schemas); the problem names what and where (a JSON pointer)", body = Problem, content_type = "application/problem+json"),
        (status = 429, description = "The queue is full; retry after `Retry-After` seconds", body = Problem, content_type = "application/problem+json",
            headers(("Retry-After" = u64, description = "Seconds to wait"))),
        ServerFault,
    ))]
pub async fn create_task(
    State(state): State<AppState>,
    ApiJsonBody(text): ApiJsonBody,
) -> Result<Response, Problem> {
    let id = state.submit(text).await?;
    Ok(super::created(StatusCode::ACCEPTED, "/v1/tasks", id))
}

/// Lists tasks, oldest first.
#[utoipa::path(get, path = "/v1/tasks", tag = "tasks", operation_id = "list_tasks",
    params(PageQuery),
    responses(
        (status = 200, description = "A page of tasks", body = TaskPage),
        (status = 400, description = "Bad paging parameters", body = Problem, content_type = "application/problem+json"),
        ServerFault,
    ))]
pub async fn list_tasks(
    State(state): State<AppState>,
    ApiQuery(q): ApiQuery<PageQuery>,
) -> Result<Json<TaskPage>, Problem> {
    let offset = q.offset.unwrap_or(0);
    let limit = q.limit.unwrap_or(50).min(500);
    let (rows, total) = state.store.tasks(offset, limit)?;
    Ok(Json(TaskPage {
        items: rows.iter().map(TaskView::from_row).collect(),
        offset,
        limit,
        total,
    }))
}

/// A task's state; its summary when succeeded, its error when failed.
#[utoipa::path(get, path = "/v1/tasks/{id}", tag = "tasks", operation_id = "get_task",
    params(("id" = String, Path, description = "Task id")),
    responses(
        (status = 200, description = "The task", body = TaskView),
        NoSuchTask,
        ServerFault,
    ))]
pub async fn get_task(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Json<TaskView>, Problem> {
    Ok(Json(TaskView::from_row(&state.task_row(&id)?)))
}

/// Cancels a queued or running task (200 with the cancelled task), or deletes a finished one
/// (204).
#[utoipa::path(delete, path = "/v1/tasks/{id}", tag = "tasks", operation_id = "delete_task",
    params(("id" = String, Path, description = "Task id")),
    responses(
        (status = 200, description = "The task was queued or running and is now cancelled", body = TaskView),
        (status = 204, description = "The finished task was deleted"),
        TokenRequired,
        NoSuchTask,
        ServerFault,
    ))]
pub async fn delete_task(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Response, Problem> {
    let row = state.task_row(&id)?;
    if !row.status.is_terminal() {
        let cancelled = state.store.transition(
            &id,
            &[TaskStatus::Queued, TaskStatus::Running],
            TaskStatus::Cancelled,
            row.progress,
            None,
            None,
        )?;
        if cancelled {
            state.jobs.cancel(&id);
            state.emit(&id, TaskStatus::Cancelled, row.progress);
            tracing::info!(task = %id, "task cancelled");
            return Ok(Json(TaskView::from_row(&state.task_row(&id)?)).into_response());
        }
        // It finished meanwhile: fall through and delete it.
    }
    if !state.store.delete_task(&id)? {
        return Err(unknown_task(&id));
    }
    state.cache_remove(&id);
    tracing::info!(task = %id, "task deleted");
    Ok(StatusCode::NO_CONTENT.into_response())
}

/// The task's compliant path: poses with their contact formations and elementary contacts.
/// For an explicit-path task, the path as posted; for a planning task, the planned path, once
/// the task has succeeded.
#[utoipa::path(get, path = "/v1/tasks/{id}/path", tag = "tasks", operation_id = "get_path",
    params(("id" = String, Path, description = "Task id")),
    responses(
        (status = 200, description = "The path", body = PathView),
        NoSuchTask,
        (status = 409, description = "A planning task that has not succeeded (yet): it has no path", body = Problem, content_type = "application/problem+json"),
        ServerFault,
    ))]
pub async fn get_path(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Json<PathView>, Problem> {
    let row = state.task_row(&id)?;
    let document = tokio::task::spawn_blocking(move || state.path_document(&row, "path"))
        .await
        .map_err(|e| Problem::internal(format!("reading the path stopped unexpectedly: {e}")))??
        .1;
    Ok(Json(PathView {
        id,
        contact_formations: document.contact_formations,
        principal_contacts: document.principal_contacts,
        path: document.path,
    }))
}

/// 409 unless the planning task `row` has succeeded (it has no `what` before).
fn require_succeeded(row: &TaskRow, what: &str) -> Result<(), Problem> {
    if row.status == TaskStatus::Succeeded {
        return Ok(());
    }
    let id = &row.id;
    Err(Problem::conflict(format!(
        "task {id} is {}; its {what} exists once it has succeeded (poll GET /v1/tasks/{id} or watch /v1/tasks/{id}/events)",
        row.status.as_str()
    )))
}

/// `?format=json|dot` of the graph route.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct GraphQuery {
    /// `json` (default) or `dot` (Graphviz).
    pub format: Option<GraphFormat>,
}

/// The forms of a contact state graph.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, utoipa::ToSchema)]
#[serde(rename_all = "lowercase")]
pub enum GraphFormat {
    /// JSON: nodes and arcs.
    Json,
    /// Graphviz DOT.
    Dot,
}

/// The task's contact state graph, as generated when the task ran (planning tasks;
/// explicit-path tasks skip graph generation and answer 404). `?format=dot` gives Graphviz
/// DOT.
#[utoipa::path(get, path = "/v1/tasks/{id}/graph", tag = "tasks", operation_id = "get_graph",
    params(("id" = String, Path, description = "Task id"), GraphQuery),
    responses(
        (status = 200, description = "The contact state graph: nodes (CF, dim W/T, witness) and arcs (evidence) as JSON, or Graphviz DOT with ?format=dot",
            content((crate::server::views::GraphView = "application/json"), (String = "text/vnd.graphviz"))),
        (status = 400, description = "Unknown format", body = Problem, content_type = "application/problem+json"),
        (status = 404, description = "No such task, or the task has no graph", body = Problem, content_type = "application/problem+json"),
        (status = 409, description = "The planning task has not succeeded (yet)", body = Problem, content_type = "application/problem+json"),
        ServerFault,
    ))]
pub async fn get_graph(
    State(state): State<AppState>,
    Path(id): Path<String>,
    ApiQuery(q): ApiQuery<GraphQuery>,
) -> Result<Response, Problem> {
    let row = state.task_row(&id)?;
    if state.task_kind(&row)? != TaskKind::Planning {
        return Err(Problem::new(
            StatusCode::NOT_FOUND,
            "no-graph",
            "No contact state graph",
            format!(
                "task {id} has no contact state graph (explicit-path tasks skip graph generation)"
            ),
        ));
    }
    require_succeeded(&row, "graph")?;
    let dot = q.format == Some(GraphFormat::Dot);
    let text = state.store.result_graph(&id, dot)?.ok_or_else(|| {
        Problem::internal(format!(
            "task {id} succeeded but its graph is not in the database; submit the task again"
        ))
    })?;
    let content_type = if dot {
        "text/vnd.graphviz"
    } else {
        "application/json"
    };
    Ok(([(CONTENT_TYPE, content_type)], text).into_response())
}

/// The two models of a planning task as resolved for it: a built-in model name, a stored
/// model's id or an inline model, each answered as the model itself (`vertices`, `faces`,
/// `face_names`), in any state of the task. An executor simulates these. Explicit-path tasks
/// carry no models and answer 404 with the problem type `urn:cfplan:problem:no-models`
/// (an unknown task answers 404 with `urn:cfplan:problem:not-found`).
#[utoipa::path(get, path = "/v1/tasks/{id}/models", tag = "tasks", operation_id = "get_task_models",
    params(("id" = String, Path, description = "Task id")),
    responses(
        (status = 200, description = "The moving and the fixed model", body = TaskModelsView),
        (status = 404, description = "No such task (type `urn:cfplan:problem:not-found`), or an explicit-path task, which carries no models (type `urn:cfplan:problem:no-models`)", body = Problem, content_type = "application/problem+json"),
        (status = 500, description = "Server fault (e.g. a stored model the task names can no longer be read)", body = Problem, content_type = "application/problem+json"),
    ))]
pub async fn get_task_models(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Json<TaskModelsView>, Problem> {
    let row = state.task_row(&id)?;
    let spec = crate::server::parse_stored(&row.spec)?;
    let TaskSpec::Planning(t) = spec else {
        return Err(Problem::new(
            StatusCode::NOT_FOUND,
            "no-models",
            "The task has no models",
            format!(
                "task {id} is an explicit-path task: it carries no models (only planning tasks name them); an executor must be told which models to simulate"
            ),
        ));
    };
    // Building the models validates them: off the async workers.
    let st = state.clone();
    let (moving, fixed) =
        tokio::task::spawn_blocking(move || t.resolve_models(&|m| st.stored_model(m)))
            .await
            .map_err(|e| {
                Problem::internal(format!("resolving the models stopped unexpectedly: {e}"))
            })?
            .map_err(|e| {
                Problem::internal(format!(
                    "task {id} was accepted but its models no longer resolve ({e})"
                ))
            })?;
    Ok(Json(TaskModelsView {
        moving: moving.to_data(),
        fixed: fixed.to_data(),
    }))
}
