//! `/v1/models`: store a validated polyhedral model (JSON, or a mesh: OBJ, STL, OFF), read it
//! back.

use axum::Json;
use axum::extract::{FromRequest, Path, Request, State};
use axum::http::StatusCode;
use axum::http::header::CONTENT_TYPE;
use axum::response::Response;
use bytes::Bytes;
use serde::Deserialize;
use utoipa::{IntoParams, ToSchema};

use crate::model::import::{ModelFormat, parse};
use crate::model::{LengthUnit, ModelOptions, Polyhedron};
use crate::server::problem::{ApiJsonBody, ApiQuery, Problem, ServerFault, TokenRequired};
use crate::server::views::{Created, ModelView};
use crate::server::{AppState, new_id};

/// Optional name and unit of a posted model.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct ModelQuery {
    /// A name for people.
    pub name: Option<String>,
    /// The unit of the model's coordinates: `m` (default), `cm`, `mm` (CAD exports) or `in`.
    /// They are converted to metres before the model is validated and stored.
    #[param(inline)]
    pub units: Option<LengthUnit>,
}

/// A mesh file as text: OBJ, ASCII STL or OFF.
#[allow(dead_code)]
#[derive(ToSchema)]
#[schema(value_type = String)]
pub struct MeshText(
    /// The file's text.
    pub String,
);

/// A mesh file as bytes: binary or ASCII STL.
#[allow(dead_code)]
#[derive(ToSchema)]
#[schema(value_type = String, format = Binary)]
pub struct MeshBytes(
    /// The file's bytes.
    pub Vec<u8>,
);

/// A posted model: its format (from `Content-Type`) and its bytes.
#[derive(Debug)]
pub struct ModelBody {
    /// The format the content type names.
    pub format: ModelFormat,
    /// The body.
    pub bytes: Bytes,
}

impl<S: Send + Sync> FromRequest<S> for ModelBody {
    type Rejection = Problem;

    async fn from_request(req: Request, state: &S) -> Result<Self, Problem> {
        let content_type = req
            .headers()
            .get(CONTENT_TYPE)
            .and_then(|v| v.to_str().ok())
            .unwrap_or("")
            .to_owned();
        let Some(format) = ModelFormat::from_media_type(&content_type) else {
            let got = if content_type.is_empty() {
                "no Content-Type".to_owned()
            } else {
                format!("Content-Type {content_type:?}")
            };
            return Err(Problem::new(
                StatusCode::UNSUPPORTED_MEDIA_TYPE,
                "unsupported-media-type",
                "Unsupported media type",
                format!(
                    "a model is sent as JSON (application/json), OBJ (model/obj), STL (model/stl, \
                     binary or ASCII) or OFF (model/x-off); got {got}. Accepted: {}",
                    ModelFormat::media_types()
                ),
            ));
        };
        if format == ModelFormat::Json {
            // JSON as every JSON body: syntax errors are 400 with line and column.
            let ApiJsonBody(text) = ApiJsonBody::from_request(req, state).await?;
            return Ok(Self {
                format,
                bytes: Bytes::from(text),
            });
        }
        let bytes = crate::server::problem::read_body(req, state, "model").await?;
        Ok(Self { format, bytes })
    }
}

/// Validates and stores a polyhedral model: JSON (`{"vertices": [[x,y,z]…], "faces":
/// [[i,j,k…]…], "face_names": {…}}`, as `fixtures/models/*.json`, taken as written), or a
/// mesh — OBJ (`model/obj`), STL binary or ASCII (`model/stl`), OFF (`model/x-off`) — whose
/// triangles are welded and merged into polygonal faces. `?units=mm` converts coordinates
/// written in millimetres (or `cm`, `in`) to metres. A mesh that is not a valid polyhedron
/// (open, non-manifold, a non-planar face, …) is answered 422 with the element named; the
/// stored model is the cleaned-up one, in metres, as JSON.
#[utoipa::path(post, path = "/v1/models", tag = "models", operation_id = "create_model",
    params(ModelQuery),
    request_body(description = "A polyhedron: JSON (vertices, faces CCW seen from outside, optional face_names), or a mesh file (OBJ, STL binary/ASCII, OFF)",
        content(
            (crate::model::PolyhedronData = "application/json"),
            (MeshText = "model/obj"),
            (MeshBytes = "model/stl"),
            (MeshText = "model/x-off"),
        )),
    responses(
        (status = 201, description = "Stored; `Location` names the model", body = Created,
            headers(("Location" = String, description = "URL of the new model"))),
        (status = 400, description = "A JSON body is not JSON, or the query is invalid", body = Problem, content_type = "application/problem+json"),
        TokenRequired,
        (status = 413, description = "The body or the model is too large", body = Problem, content_type = "application/problem+json"),
        (status = 415, description = "The content type is not one of the model formats", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "The model cannot be read, or is not a valid polyhedron (the element is named)", body = Problem, content_type = "application/problem+json"),
        ServerFault,
    ))]
pub async fn create_model(
    State(state): State<AppState>,
    ApiQuery(q): ApiQuery<ModelQuery>,
    body: ModelBody,
) -> Result<Response, Problem> {
    let units = q.units.unwrap_or_default();
    let options = ModelOptions {
        limits: state.config.model_limits,
        ..body.format.default_options()
    };
    let format = body.format;
    let model = tokio::task::spawn_blocking(move || {
        let model = parse(format, &body.bytes, &options, units)?;
        // A JSON model in metres is stored as sent; anything else as the model it became.
        let text = match (format, units) {
            (ModelFormat::Json, LengthUnit::M) => String::from_utf8_lossy(&body.bytes).into_owned(),
            _ => serde_json::to_string(&model.to_data()).unwrap_or_default(),
        };
        Ok::<_, crate::model::ModelError>((model, text))
    })
    .await
    .map_err(|e| Problem::internal(format!("model validation stopped unexpectedly: {e}")))?;
    let (model, text) = model.map_err(|e| Problem::from_model_error(&e))?;
    let id = new_id('m');
    let name = q.name.unwrap_or_default();
    state.store.insert_model(&id, &name, &text)?;
    tracing::info!(model = %id, ?format, faces = model.faces().len(), "model stored");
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
    // Stored models were validated when posted (JSON exactly, meshes with the import
    // tolerances): read back with the import tolerances, as tasks resolve them.
    let options = ModelOptions {
        limits: state.config.model_limits,
        ..ModelOptions::for_import()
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
