//! `POST /v1/executions/{id}/replan`: a new task that plans from where a running execution
//! really is (the recognised CF, the current pose, the corrected fixed model) to its task's
//! goal ([`PlanningTask::replanned`]), queued like any posted task and recorded in the
//! execution's history.

use axum::extract::{Path, State};
use axum::http::StatusCode;
use axum::response::Response;

use crate::api::{ReplanReason, ReplanRecord, ReplanRequest};
use crate::server::AppState;
use crate::server::problem::{
    ApiJsonBody, NoSuchExecution, NotJson, Problem, ServerFault, TokenRequired,
};
use crate::server::store::{ReplanRow, TaskStatus};
use crate::server::views::Created;
use crate::task::{PlanningTask, ReplanError, ReplanStart, TaskSpec};

/// The stored replans of an execution, as the execution view lists them.
pub fn replan_records(rows: Vec<ReplanRow>) -> Vec<ReplanRecord> {
    rows.into_iter()
        .map(|r| ReplanRecord {
            t: r.t,
            reason: ReplanReason::parse(&r.reason).unwrap_or(ReplanReason::Manual),
            from_cf: r.from_cf,
            task_id: r.task_id,
            created_at: r.created_at,
        })
        .collect()
}

fn unprocessable(kind: &str, title: &str, detail: impl std::fmt::Display) -> Problem {
    Problem::new(StatusCode::UNPROCESSABLE_ENTITY, kind, title, detail)
}

/// Replans a running execution: queues a task from the recognised CF `cf` at `pose` (with
/// the fixed model at `fixed_pose`, if given) to the executed task's goal, and records it in
/// the execution's `replans`. The executor then follows the new task's setpoints.
#[utoipa::path(post, path = "/v1/executions/{id}/replan", tag = "executions", operation_id = "replan_execution",
    params(("id" = String, Path, description = "Execution id")),
    request_body(content = ReplanRequest, content_type = "application/json"),
    responses(
        (status = 202, description = "The new task is queued; `Location` names it", body = Created,
            headers(("Location" = String, description = "URL of the new task"))),
        (status = 400, description = "The body is not JSON", body = Problem, content_type = "application/problem+json"),
        TokenRequired,
        NoSuchExecution,
        (status = 409, description = "The execution has finished (or was abandoned), or its task is an explicit path (nothing to plan from)", body = Problem, content_type = "application/problem+json"),
        NotJson,
        (status = 422, description = "The body is not a ReplanRequest, a pose is not a pose, the CF names unknown features, or the pose is not in the CF (`pose-not-in-contact-formation`)", body = Problem, content_type = "application/problem+json"),
        (status = 429, description = "The queue is full; retry after `Retry-After` seconds", body = Problem, content_type = "application/problem+json",
            headers(("Retry-After" = u64, description = "Seconds to wait"))),
        ServerFault,
    ))]
pub async fn replan_execution(
    State(state): State<AppState>,
    Path(id): Path<String>,
    ApiJsonBody(text): ApiJsonBody,
) -> Result<Response, Problem> {
    let request: ReplanRequest = serde_json::from_str(&text).map_err(|e| {
        unprocessable(
            "invalid-replan",
            "The body is not a replan request",
            format!(
                "not a ReplanRequest ({e}); send {{\"cf\": [{{\"kind\": …, \"moving\": …, \"fixed\": …}}], \"pose\": {{\"position\": […], \"orientation\": […]}}}}"
            ),
        )
    })?;
    let execution = state
        .store
        .execution(&id)?
        .ok_or_else(|| Problem::not_found(format!("no execution with id {id}")))?;
    if execution.status != "running" {
        return Err(Problem::conflict(format!(
            "execution {id} is {}; only a running execution can be replanned",
            execution.status
        )));
    }
    let row = state
        .store
        .task(&execution.task_id)?
        .filter(|r| r.status == TaskStatus::Succeeded)
        .ok_or_else(|| {
            Problem::conflict(format!(
                "the task {} of execution {id} is gone or has not succeeded",
                execution.task_id
            ))
        })?;
    let pose = |pointer: &str, p: &crate::se3::PoseJson| {
        p.to_pose().map_err(|e| {
            unprocessable(
                "invalid-geometry",
                "A pose of the request is not a pose",
                &e,
            )
            .with_item(Some(pointer.to_owned()), e)
        })
    };
    let from = ReplanStart {
        cf: request.cf.clone(),
        pose: pose("/pose", &request.pose)?,
        fixed_pose: request
            .fixed_pose
            .as_ref()
            .map(|p| pose("/fixed_pose", p))
            .transpose()?,
    };
    // Resolving the models and classifying the pose: off the async workers.
    let st = state.clone();
    let spec_text = row.spec.clone();
    let replanned = tokio::task::spawn_blocking(move || replanned_task(&st, &spec_text, &from))
        .await
        .map_err(|e| Problem::internal(format!("replanning stopped unexpectedly: {e}")))??;
    let (task, from_cf) = replanned;
    let body = serde_json::to_string(&task)
        .map_err(|e| Problem::internal(format!("the replanned task is not JSON: {e}")))?;
    let task_id = state.submit(body).await?;
    let recorded = state.store.insert_replan(
        &id,
        &ReplanRow {
            task_id: task_id.clone(),
            t: request.t.filter(|t| t.is_finite()).unwrap_or(0.0),
            reason: request
                .reason
                .unwrap_or(ReplanReason::Manual)
                .as_str()
                .to_owned(),
            from_cf,
            created_at: String::new(),
        },
    )?;
    if !recorded {
        // The execution finished meanwhile: its new task stays, unlinked, and says why.
        return Err(Problem::conflict(format!(
            "execution {id} finished while it was replanned (task {task_id} was queued but is not linked to it)"
        )));
    }
    tracing::info!(execution = %id, task = %task_id, "execution replanned");
    Ok(super::created(StatusCode::ACCEPTED, "/v1/tasks", task_id))
}

/// The stored task `spec_text` replanned from `from`, or the problem why not.
fn replanned_task(
    state: &AppState,
    spec_text: &str,
    from: &ReplanStart,
) -> Result<(PlanningTask, String), Problem> {
    let spec = TaskSpec::from_json(spec_text)
        .map_err(|e| Problem::internal(format!("the stored task no longer parses ({e})")))?;
    let TaskSpec::Planning(task) = spec else {
        return Err(Problem::conflict(
            "the executed task is an explicit path: there is no planning task to replan (post a new path instead)",
        ));
    };
    let lookup = |id: &str| state.stored_model(id);
    task.replanned(from, &lookup).map_err(|e| match e {
        ReplanError::PoseNotInCf { .. } => unprocessable(
            "pose-not-in-contact-formation",
            "The pose is not in the recognised contact formation",
            &e,
        )
        .with_item(Some("/pose".into()), &e),
        ReplanError::Task(t) => {
            let p = Problem::from_task_error(&t, spec_text);
            if p.status == StatusCode::UNPROCESSABLE_ENTITY.as_u16() {
                p.with_item(Some("/cf".into()), &t)
            } else {
                p
            }
        }
    })
}
