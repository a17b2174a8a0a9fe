//! `/v1/tasks/{id}/executions` and `/v1/executions/{id}`: runs of the executor on a task, and
//! their telemetry (one JSON record per control tick, stored as sent).

use axum::Json;
use axum::body::Body;
use axum::extract::{Path, State};
use axum::http::HeaderValue;
use axum::http::StatusCode;
use axum::http::header::CONTENT_TYPE;
use axum::response::Response;
use bytes::Bytes;
use serde::Deserialize;

use crate::api::ExecutionStatus;
pub use crate::api::{ExecutionFinish, ExecutionView, TelemetryAccepted};
use crate::server::problem::{NoSuchExecution, NoSuchTask, Problem, ServerFault, TokenRequired};
use crate::server::store::ExecutionRow;
use crate::server::views::Created;
use crate::server::{AppState, new_id};

/// The view of a stored execution (an unknown status text reads as `failed`).
fn execution_view(r: ExecutionRow, replans: Vec<crate::api::ReplanRecord>) -> ExecutionView {
    ExecutionView {
        replans,
        id: r.id,
        task_id: r.task_id,
        status: ExecutionStatus::parse(&r.status).unwrap_or(ExecutionStatus::Failed),
        error: r.error,
        summary: r.summary.and_then(|s| serde_json::from_str(&s).ok()),
        created_at: r.created_at,
        updated_at: r.updated_at,
    }
}

fn unknown_execution(id: &str) -> Problem {
    Problem::not_found(format!("no execution with id {id}"))
}

/// Starts an execution of a succeeded task (the executor calls this before it follows the
/// setpoint stream).
#[utoipa::path(post, path = "/v1/tasks/{id}/executions", tag = "executions", operation_id = "create_execution",
    params(("id" = String, Path, description = "Task id")),
    responses(
        (status = 201, description = "Created; `Location` names the execution", body = Created,
            headers(("Location" = String, description = "URL of the new execution"))),
        TokenRequired,
        NoSuchTask,
        (status = 409, description = "The task has not succeeded", body = Problem, content_type = "application/problem+json"),
        ServerFault,
    ))]
pub async fn create_execution(
    State(state): State<AppState>,
    Path(task): Path<String>,
) -> Result<Response, Problem> {
    let row = state.task_row(&task)?;
    if row.status != crate::server::store::TaskStatus::Succeeded {
        return Err(Problem::conflict(format!(
            "task {task} is {}; only a succeeded task can be executed",
            row.status.as_str()
        )));
    }
    let id = new_id('e');
    state.store.insert_execution(&id, &task)?;
    Ok(super::created(StatusCode::CREATED, "/v1/executions", id))
}

/// An execution's state and, once finished, its summary.
#[utoipa::path(get, path = "/v1/executions/{id}", tag = "executions", operation_id = "get_execution",
    params(("id" = String, Path, description = "Execution id")),
    responses(
        (status = 200, description = "The execution", body = ExecutionView),
        NoSuchExecution,
        ServerFault,
    ))]
pub async fn get_execution(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Json<ExecutionView>, Problem> {
    let row = state
        .store
        .execution(&id)?
        .ok_or_else(|| unknown_execution(&id))?;
    let replans = super::replan::replan_records(state.store.replans(&id)?);
    Ok(Json(execution_view(row, replans)))
}

/// Ends an execution with its status and summary (the executor's last call).
#[utoipa::path(post, path = "/v1/executions/{id}/finish", tag = "executions", operation_id = "finish_execution",
    params(("id" = String, Path, description = "Execution id")),
    request_body = ExecutionFinish,
    responses(
        (status = 200, description = "The finished execution", body = ExecutionView),
        (status = 400, description = "The body is not an ExecutionFinish", body = Problem, content_type = "application/problem+json"),
        TokenRequired,
        NoSuchExecution,
        ServerFault,
    ))]
pub async fn finish_execution(
    State(state): State<AppState>,
    Path(id): Path<String>,
    body: Bytes,
) -> Result<Json<ExecutionView>, Problem> {
    let f: ExecutionFinish = serde_json::from_slice(&body).map_err(|e| {
        Problem::bad_request("invalid-body", format!("not an ExecutionFinish: {e}"))
    })?;
    if matches!(
        f.status,
        ExecutionStatus::Running | ExecutionStatus::Abandoned
    ) {
        return Err(Problem::bad_request(
            "invalid-body",
            format!(
                "status must be succeeded or failed, not {:?} (a state only the server sets)",
                f.status.as_str()
            ),
        ));
    }
    if let Some(summary) = &f.summary {
        // Checked as the document types it; stored as it was sent.
        let mut typed = summary.clone();
        integral_numbers_as_integers(&mut typed);
        check_summary(&typed)?;
    }
    let summary = f.summary.as_ref().map(|s| s.to_string());
    let found = state.store.finish_execution(
        &id,
        f.status.as_str(),
        f.error.as_deref(),
        summary.as_deref(),
    )?;
    if !found {
        return Err(unknown_execution(&id));
    }
    get_execution(State(state), Path(id)).await
}

/// Writes every number of `v` that is an integer written with a fraction (`1.0`) as that
/// integer. JSON Schema's `integer` includes `1.0`, so a client that writes its counts as
/// floats conforms to the document, and serde's integer fields would refuse them; a float
/// field reads an integer as well. Only the copy that is checked is changed.
fn integral_numbers_as_integers(v: &mut serde_json::Value) {
    match v {
        serde_json::Value::Number(n) => {
            if let Some(x) = n.as_f64().filter(|_| n.is_f64())
                && x.fract() == 0.0
                && x.abs() < 9.007_199_254_740_992e15
            {
                *n = serde_json::Number::from(x as i64);
            }
        }
        serde_json::Value::Array(a) => a.iter_mut().for_each(integral_numbers_as_integers),
        serde_json::Value::Object(m) => m.values_mut().for_each(integral_numbers_as_integers),
        _ => {}
    }
}

/// Checks that a posted run summary is an [`ExecutionSummary`](crate::api::ExecutionSummary)
/// (its known fields of their documented types), as the OpenAPI document says.
fn check_summary(summary: &serde_json::Value) -> Result<(), Problem> {
    let bad = |e: String| Problem::bad_request("invalid-body", format!("summary: {e}"));
    if !summary.is_object() {
        return Err(bad("is not a JSON object (an ExecutionSummary)".into()));
    }
    crate::api::ExecutionSummary::deserialize(summary).map_err(|e| bad(e.to_string()))?;
    Ok(())
}

/// Appends a batch of telemetry records: NDJSON (one object per line) or a JSON array. Each
/// record is an object with at least an integer `tick` (unique per execution; a resent tick
/// replaces the earlier record) — the executor sends `seq`, `t`, measured pose, twist and
/// wrench, the recognised and the planned CF and the tracking errors.
#[utoipa::path(post, path = "/v1/executions/{id}/telemetry", tag = "executions", operation_id = "post_telemetry",
    params(("id" = String, Path, description = "Execution id")),
    request_body(description = "At least one telemetry record: NDJSON (one record per line; the schema is that of a line) or a JSON array. The server checks only that each record is an object with an integer `tick` and keeps its other fields as sent; `cfplan execute` sends the whole `TelemetryRecord`.",
        content(
            (crate::api::TelemetryRecord = "application/x-ndjson"),
            (Vec<crate::api::TelemetryRecord> = "application/json"),
        )),
    responses(
        (status = 200, description = "Stored", body = TelemetryAccepted),
        (status = 400, description = "The body holds no record, or a record is not a JSON object with an integer `tick`", body = Problem, content_type = "application/problem+json"),
        TokenRequired,
        NoSuchExecution,
        ServerFault,
    ))]
pub async fn post_telemetry(
    State(state): State<AppState>,
    Path(id): Path<String>,
    body: Bytes,
) -> Result<Json<TelemetryAccepted>, Problem> {
    if state.store.execution(&id)?.is_none() {
        return Err(unknown_execution(&id));
    }
    let values: Vec<serde_json::Value> = if body.iter().find(|b| !b.is_ascii_whitespace())
        == Some(&b'[')
    {
        serde_json::from_slice(&body)
            .map_err(|e| Problem::bad_request("invalid-body", format!("not a JSON array: {e}")))?
    } else {
        body.split(|b| *b == b'\n')
            .enumerate()
            .filter(|(_, l)| l.iter().any(|b| !b.is_ascii_whitespace()))
            .map(|(i, l)| {
                serde_json::from_slice(l).map_err(|e| {
                    Problem::bad_request("invalid-body", format!("line {}: {e}", i + 1))
                })
            })
            .collect::<Result<_, _>>()?
    };
    if values.is_empty() {
        return Err(Problem::bad_request(
            "invalid-body",
            "the body holds no telemetry record: send at least one JSON object with an integer `tick`, as NDJSON or in a JSON array",
        ));
    }
    let mut rows = Vec::with_capacity(values.len());
    for (i, v) in values.iter().enumerate() {
        let tick = v.get("tick").and_then(|t| t.as_u64()).ok_or_else(|| {
            Problem::bad_request(
                "invalid-body",
                format!("record {i} is not an object with an integer `tick`"),
            )
        })?;
        rows.push((tick, v.to_string()));
    }
    let n = rows.len() as u64;
    let store_state = state.clone();
    tokio::task::spawn_blocking(move || store_state.store.insert_telemetry(&id, &rows))
        .await
        .map_err(|e| Problem::internal(format!("storing telemetry stopped: {e}")))??;
    Ok(Json(TelemetryAccepted { accepted: n }))
}

/// An execution's telemetry as NDJSON, one record per tick in tick order.
#[utoipa::path(get, path = "/v1/executions/{id}/telemetry", tag = "executions", operation_id = "get_telemetry",
    params(("id" = String, Path, description = "Execution id")),
    responses(
        (status = 200, description = "The records as posted, one JSON object per line (the schema is that of a line: the `TelemetryRecord` that `cfplan execute` posts)", content_type = "application/x-ndjson", body = crate::executor::TelemetryRecord),
        NoSuchExecution,
        ServerFault,
    ))]
pub async fn get_telemetry(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Response, Problem> {
    if state.store.execution(&id)?.is_none() {
        return Err(unknown_execution(&id));
    }
    let records = state.store.telemetry(&id)?;
    let mut text = String::with_capacity(records.iter().map(|r| r.len() + 1).sum());
    for r in records {
        text.push_str(&r);
        text.push('\n');
    }
    let mut r = Response::new(Body::from(text));
    r.headers_mut().insert(
        CONTENT_TYPE,
        HeaderValue::from_static("application/x-ndjson"),
    );
    Ok(r)
}
