//! The routes, one file per resource, collected with their OpenAPI documentation.

pub mod events;
pub mod executions;
pub mod health;
pub mod models;
pub mod replan;
pub mod setpoints;
pub mod tasks;

use axum::Json;
use axum::http::StatusCode;
use axum::http::header::LOCATION;
use axum::response::{IntoResponse, Response};
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use super::AppState;
use super::views::Created;

/// The answer to a request that created resource `id` at `{collection}/{id}`: `status` (201
/// or 202), `Location` and the id.
pub fn created(status: StatusCode, collection: &str, id: String) -> Response {
    let location = format!("{collection}/{id}");
    (status, [(LOCATION, location)], Json(Created { id })).into_response()
}

/// Every documented route; `openapi::spec_for` completes their document.
pub fn api() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(tasks::create_task, tasks::list_tasks))
        .routes(routes!(tasks::get_task, tasks::delete_task))
        .routes(routes!(tasks::get_path))
        .routes(routes!(tasks::get_graph))
        .routes(routes!(tasks::get_task_models))
        .routes(routes!(setpoints::get_setpoints))
        .routes(routes!(events::task_events))
        .routes(routes!(models::create_model))
        .routes(routes!(models::get_model))
        .routes(routes!(executions::create_execution))
        .routes(routes!(executions::get_execution))
        .routes(routes!(executions::finish_execution))
        .routes(routes!(replan::replan_execution))
        .routes(routes!(
            executions::post_telemetry,
            executions::get_telemetry
        ))
        .routes(routes!(health::healthz))
}
