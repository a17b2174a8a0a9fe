//! The OpenAPI 3.1 document (utoipa), committed as `openapi/openapi.json`.
//!
//! Regenerate the committed file with `cargo run --release -- openapi > openapi/openapi.json`
//! (or `CFPLAN_UPDATE_OPENAPI=1 cargo test --release --test openapi`); a test fails when it
//! drifts from what the code generates.

use utoipa::OpenApi;

use super::problem::{Problem, ProblemItem};
use super::routes::tasks::GraphFormat;
use super::store::TaskStatus;
use super::views::{
    CfSummary, Created, Health, ModelView, NormsView, PathPointBody, PathView, RobustnessView,
    SetpointDoc, SetpointPage, TaskBody, TaskEvent, TaskModelsView, TaskPage, TaskSummary,
    TaskView,
};
use crate::api::{ExecutionFinish, ExecutionStatus, ExecutionView, TelemetryAccepted};

/// The document's static part; the paths are added by the router (`routes::api`).
#[derive(OpenApi)]
#[openapi(
    info(
        title = "cfplan",
        description = "Plans force-controlled compliant motion between polyhedral objects and serves the setpoints of a hybrid force/velocity controller (Meeussen et al., RAS 56, 2008). Errors are application/problem+json (RFC 9457).",
        license(name = "MIT OR Apache-2.0", identifier = "MIT OR Apache-2.0"),
    ),
    tags(
        (name = "tasks", description = "Submit tasks and follow them"),
        (name = "setpoints", description = "The setpoint stream of a succeeded task"),
        (name = "executions", description = "Runs of the executor and their telemetry"),
        (name = "models", description = "Validated polyhedral models"),
        (name = "health", description = "Liveness"),
    ),
    components(schemas(
        Problem, ProblemItem, TaskStatus, ExecutionStatus, TaskBody, PathPointBody, Created, TaskView, TaskSummary,
        CfSummary, NormsView, TaskPage, SetpointDoc, SetpointPage, PathView, ModelView, TaskEvent,
        Health, ExecutionView, ExecutionFinish, TelemetryAccepted, RobustnessView, GraphFormat,
        TaskModelsView, crate::model::PolyhedronData
    ))
)]
pub struct ApiDoc;

/// The full document, paths included.
pub fn spec() -> utoipa::openapi::OpenApi {
    super::routes::api().into_openapi()
}

/// The full document as pretty JSON with a final newline (the form of `openapi/openapi.json`).
pub fn spec_json() -> String {
    let mut s = spec()
        .to_pretty_json()
        .unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    s.push('\n');
    s
}
