//! `/v1/models`: store a validated polyhedral model, read it back.

use axum::Json;
use axum::extract::{Path, State};
use axum::http::StatusCode;
use axum::response::Response;
use serde::Deserialize;
use utoipa::IntoParams;

use crate::model::{ModelOptions, Polyhedron};
use crate::server::problem::{ApiJsonBody, ApiQuery, NotJson, Problem, ServerFault, TokenRequired};
use crate::server::views::{Created, ModelView};
use crate::server::{AppState, new_id};

/// Optional name of a posted model.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct ModelQuery {
    /// A name for people.
    pub name: Option<String>,
}

/// Validates and stores a polyhedral model (`{"vertices": [[x,y,z]…], "faces": [[i,j,k…]…],
/// "face_names": {…}}`, as `fixtures/models/*.json`). An invalid model is answered 422 with
/// the offending face, edge or vertex named.
#[utoipa::path(post, path = "/v1/models", tag = "models", operation_id = "create_model",
    params(ModelQuery),
    request_body(content = crate::model::PolyhedronData, description = "A polyhedron: vertices, faces (CCW seen from outside), optional face_names", content_type = "application/json"),
    responses(
        (status = 201, description = "Stored; `Location` names the model", body = Created,
            headers(("Location" = String, description = "URL of the new model"))),
        (status = 400, description = "The body is not JSON", body = Problem, content_type = "application/problem+json"),
        TokenRequired,
        (status = 413, description = "The body or the model is too large", body = Problem, content_type = "application/problem+json"),
        NotJson,
        (status = 422, description = "The model is not a valid polyhedron (the element is named)", body = Problem, content_type = "application/problem+json"),
        ServerFault,
    ))]
pub async fn create_model(
    State(state): State<AppState>,
    ApiQuery(q): ApiQuery<ModelQuery>,
    ApiJsonBody(text): ApiJsonBody,
) -> Result<Response, Problem> {
    let options = ModelOptions {
        limits: state.config.model_limits,
        ..ModelOptions::default()
    };
    let model = tokio::task::spawn_blocking(move || {
        Polyhedron::from_json_str_with(&text, &options).map(|m| (m, text))
    })
    .await
    .map_err(|e| Problem::internal(format!("model validation stopped unexpectedly: {e}")))?;
    let (model, text) = model.map_err(|e| Problem::from_model_error(&e))?;
    let id = new_id('m');
    let name = q.name.unwrap_or_default();
    state.store.insert_model(&id, &name, &text)?;
    tracing::info!(model = %id, faces = model.faces().len(), "model stored");
    Ok(super::created(StatusCode::CREATED, "/v1/models", id))
}

/// A stored model with its counts.
#[utoipa::path(get, path = "/v1/models/{id}", tag = "models", operation_id = "get_model",
    params(("id" = String, Path, description = "Model id")),
    responses(
        (status = 200, description = "The model", body = ModelView),
        (status = 404, description = "No such model", body = Problem, content_type = "application/problem+json"),
        ServerFault,
    ))]
pub async fn get_model(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Json<ModelView>, Problem> {
    let row = state.store.model(&id)?.ok_or_else(|| {
        Problem::not_found(format!(
            "no model with id {id}; store one with POST /v1/models"
        ))
    })?;
    let options = ModelOptions {
        limits: state.config.model_limits,
        ..ModelOptions::default()
    };
    let model = Polyhedron::from_json_str_with(&row.spec, &options)
        .map_err(|e| Problem::internal(format!("the stored model no longer validates ({e})")))?;
    Ok(Json(ModelView {
        id: row.id,
        name: row.name,
        vertices: model.vertices().len() as u64,
        edges: model.edges().len() as u64,
        faces: model.faces().len() as u64,
        volume: model.volume(),
        model: serde_json::to_value(model.to_data()).unwrap_or_default(),
        created_at: row.created_at,
    }))
}
