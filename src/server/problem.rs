//! RFC 9457 problem details (`application/problem+json`): the one error shape of the service.
//!
//! Every 4xx and 5xx answer is a [`Problem`]: the handlers return it for their own errors, the
//! extractors ([`ApiJsonBody`], [`ApiQuery`]) turn axum's rejections into it, the fallbacks
//! answer unknown routes and methods with it, and [`ensure_problem`] rewrites any other error
//! response (from a layer, say) into one as a last resort.

use std::fmt::Display;

use axum::extract::{FromRequest, FromRequestParts, Query, Request};
use axum::http::header::{CONTENT_TYPE, HeaderName, HeaderValue};
use axum::http::request::Parts;
use axum::http::{Method, StatusCode, Uri};
use axum::response::{IntoResponse, Response};
use bytes::Bytes;
use serde::Serialize;
use serde::de::DeserializeOwned;
use utoipa::ToSchema;

use crate::model::ModelError;
use crate::planner::PlanError;
use crate::task::{LimitError, TaskError};

use super::store::StoreError;

/// The media type of every error answer.
pub const PROBLEM_JSON: &str = "application/problem+json";

/// An RFC 9457 problem: what went wrong and what to do about it.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[schema(example = json!({
    "type": "urn:cfplan:problem:not-found",
    "title": "Not found",
    "status": 404,
    "detail": "no task with id t0123456789abcdef: list tasks with GET /v1/tasks"
}))]
pub struct Problem {
    /// A URI naming the kind of problem (`urn:cfplan:problem:<kind>`).
    #[serde(rename = "type")]
    pub kind: String,
    /// A short summary of the kind of problem.
    pub title: String,
    /// The HTTP status code.
    pub status: u16,
    /// What went wrong in this case and how to fix it.
    pub detail: String,
    /// Individual errors, when there are several or one can be located in the input.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    #[schema(nullable = false)]
    pub errors: Vec<ProblemItem>,
    /// Seconds to wait before retrying (429 and 503).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(nullable = false)]
    pub retry_after: Option<u64>,
    #[serde(skip)]
    #[schema(ignore)]
    headers: Vec<(HeaderName, HeaderValue)>,
}

/// One documented error answer, for the routes' OpenAPI `responses` (the variant's doc is
/// the description; the body is a [`Problem`]).
macro_rules! problem_response {
    ($(#[doc = $what:literal] $name:ident = $status:literal: $description:literal;)*) => {$(
        #[doc = $what]
        #[derive(utoipa::IntoResponses)]
        pub enum $name {
            #[doc = $description]
            #[response(status = $status, content_type = "application/problem+json")]
            Problem(Problem),
        }
    )*};
}

problem_response! {
    /// 500, any route.
    ServerFault = 500: "Server fault";
    /// 401, the mutating routes.
    TokenRequired = 401: "A token is required (CFPLAN_TOKEN)";
    /// 415, the routes with a JSON body.
    NotJson = 415: "The body is not sent as application/json";
    /// 404, the task routes.
    NoSuchTask = 404: "No such task";
    /// 404, the execution routes.
    NoSuchExecution = 404: "No such execution";
}

/// One located error of a [`Problem`].
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct ProblemItem {
    /// A JSON pointer (RFC 6901) into the request body, when known.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(nullable = false)]
    pub pointer: Option<String>,
    /// What is wrong there.
    pub detail: String,
}

impl Problem {
    /// A problem of kind `kind` (the last part of its type URI).
    pub fn new(status: StatusCode, kind: &str, title: &str, detail: impl Display) -> Self {
        Self {
            kind: format!("urn:cfplan:problem:{kind}"),
            title: title.to_owned(),
            status: status.as_u16(),
            detail: detail.to_string(),
            errors: Vec::new(),
            retry_after: None,
            headers: Vec::new(),
        }
    }

    /// Adds a located error.
    pub fn with_item(mut self, pointer: Option<String>, detail: impl Display) -> Self {
        self.errors.push(ProblemItem {
            pointer,
            detail: detail.to_string(),
        });
        self
    }

    /// Adds a response header.
    pub fn with_header(mut self, name: HeaderName, value: &str) -> Self {
        if let Ok(v) = HeaderValue::from_str(value) {
            self.headers.push((name, v));
        }
        self
    }

    /// The status as a [`StatusCode`].
    pub fn status_code(&self) -> StatusCode {
        StatusCode::from_u16(self.status).unwrap_or(StatusCode::INTERNAL_SERVER_ERROR)
    }

    /// 404 for a resource that does not exist.
    pub fn not_found(detail: impl Display) -> Self {
        Self::new(StatusCode::NOT_FOUND, "not-found", "Not found", detail)
    }

    /// 400 for a request that cannot be understood.
    pub fn bad_request(kind: &str, detail: impl Display) -> Self {
        Self::new(StatusCode::BAD_REQUEST, kind, "Bad request", detail)
    }

    /// 409 for a resource not in the state the request needs.
    pub fn conflict(detail: impl Display) -> Self {
        Self::new(StatusCode::CONFLICT, "conflict", "Conflict", detail)
    }

    /// 500 for a fault of the server (never for bad input).
    pub fn internal(detail: impl Display) -> Self {
        Self::new(
            StatusCode::INTERNAL_SERVER_ERROR,
            "internal",
            "Internal server error",
            detail,
        )
    }

    /// 429 when the job queue is full.
    pub fn queue_full(capacity: usize, retry_after: u64) -> Self {
        let mut p = Self::new(
            StatusCode::TOO_MANY_REQUESTS,
            "queue-full",
            "Too many queued tasks",
            format!(
                "the task queue is full ({capacity} tasks waiting); retry after {retry_after} s or start the server with a larger --queue"
            ),
        )
        .with_header(axum::http::header::RETRY_AFTER, &retry_after.to_string());
        p.retry_after = Some(retry_after);
        p
    }

    /// 401 for a mutating request without the right bearer token.
    pub fn unauthorized(detail: impl Display) -> Self {
        Self::new(
            StatusCode::UNAUTHORIZED,
            "unauthorized",
            "Unauthorized",
            detail,
        )
        .with_header(axum::http::header::WWW_AUTHENTICATE, "Bearer")
    }

    /// The problem for a task that cannot run.
    pub fn from_task_error(e: &TaskError, body: &str) -> Self {
        let unprocessable = StatusCode::UNPROCESSABLE_ENTITY;
        match e {
            // A body that is JSON but not a task (some shapes, such as `{}` where a
            // magnitudes variant belongs, are reported by serde as syntax) is of the wrong form.
            TaskError::Parse(j)
                if j.classify() == serde_json::error::Category::Data
                    || serde_json::from_str::<serde_json::Value>(body).is_ok() =>
            {
                let p = Self::new(
                    unprocessable,
                    "invalid-task",
                    "The task is not of the expected form",
                    format!(
                        "{j}; see fixtures/cube_corner.json (planning) or fixtures/cube_corner_demonstration.json (explicit path) for the forms"
                    ),
                );
                match form_error_pointer(body) {
                    Some(pointer) => p.with_item(Some(pointer), j),
                    None => p,
                }
            }
            TaskError::Parse(j) => malformed_json(j, body),
            TaskError::Norms(n) => Self::located(
                ("invalid-magnitudes", "Invalid magnitudes"),
                "/magnitudes".into(),
                e,
                n,
            ),
            TaskError::Generator(g) => Self::located(
                ("invalid-path", "The path cannot be turned into setpoints"),
                "/path".into(),
                e,
                g,
            ),
            TaskError::UnknownContactFormation { pose, .. } => Self::located(
                (
                    "invalid-path",
                    "The path names an unknown contact formation",
                ),
                format!("/path/{pose}/cf_index"),
                e,
                e,
            ),
            TaskError::Resolve(r) => Self::new(
                unprocessable,
                "invalid-task-models",
                "The task's models or contact formations are invalid",
                r,
            ),
            TaskError::Scene(_) | TaskError::Pose(_) | TaskError::Contacts { .. } => Self::new(
                unprocessable,
                "invalid-geometry",
                "The task's geometry cannot be used",
                e,
            ),
            TaskError::Graph(g) => Self::new(
                unprocessable,
                "infeasible-contact-formation",
                "A contact formation of the task is infeasible",
                e,
            )
            .with_item(None, g),
            TaskError::Plan(p) => plan_problem(p, e),
            TaskError::UnknownForm { .. } => Self::new(
                unprocessable,
                "invalid-task",
                "The task is not of a known form",
                e,
            ),
            TaskError::Setting { field, .. } => Self::new(
                unprocessable,
                "setting-out-of-range",
                "A setting of the task is out of range",
                e,
            )
            .with_item(Some((*field).to_owned()), e),
        }
    }

    /// A 422 of `(kind, title)` saying `detail`, with the located error `item` at `pointer`.
    fn located(
        (kind, title): (&str, &str),
        pointer: String,
        detail: impl Display,
        item: impl Display,
    ) -> Self {
        Self::new(StatusCode::UNPROCESSABLE_ENTITY, kind, title, detail)
            .with_item(Some(pointer), item)
    }

    /// The problem for a task setting outside the server's limits: 422, located at the
    /// setting.
    pub fn from_limit_error(e: &LimitError) -> Self {
        let kind = match e {
            LimitError::TooManySetpoints { .. } => "too-many-setpoints",
            LimitError::OutOfRange { .. } => "setting-out-of-range",
            LimitError::Resolve(_) => "invalid-task-models",
        };
        Self::located(
            (kind, "A task setting is outside the server's limits"),
            e.pointer().to_owned(),
            e,
            e,
        )
    }

    /// The problem for a model that cannot be stored.
    pub fn from_model_error(e: &ModelError) -> Self {
        match e {
            ModelError::InputTooLarge { .. }
            | ModelError::TooManyVertices { .. }
            | ModelError::TooManyFaces { .. }
            | ModelError::FaceTooLarge { .. } => Self::new(
                StatusCode::PAYLOAD_TOO_LARGE,
                "model-too-large",
                "The model is too large",
                format!(
                    "{e}; simplify the model, or start the server with larger --max-model-vertices / --max-model-faces"
                ),
            ),
            _ => Self::new(
                StatusCode::UNPROCESSABLE_ENTITY,
                "invalid-model",
                "The model is not a valid polyhedron",
                e,
            ),
        }
    }
}

/// A database error is the server's fault: 500, logged.
impl From<StoreError> for Problem {
    fn from(e: StoreError) -> Self {
        tracing::error!(error = %e, "database error");
        Self::internal(format!("database error: {e}"))
    }
}

impl IntoResponse for Problem {
    fn into_response(self) -> Response {
        let status = self.status_code();
        let body = serde_json::to_vec(&self).unwrap_or_else(|_| b"{}".to_vec());
        let mut response = (status, [(CONTENT_TYPE, PROBLEM_JSON)], body).into_response();
        for (name, value) in self.headers {
            response.headers_mut().insert(name, value);
        }
        response
    }
}

/// The problem for a planner error: a named CF missing from the graph is infeasible (or
/// unreachable by relaxation), located at its place in the task; the rest mean that no
/// compliant path was found.
fn plan_problem(p: &PlanError, e: &TaskError) -> Problem {
    let unprocessable = StatusCode::UNPROCESSABLE_ENTITY;
    match p {
        PlanError::NotInGraph { role, .. } => Problem::new(
            unprocessable,
            "infeasible-contact-formation",
            "A contact formation of the task is infeasible",
            format!(
                "{e}; check that its principal contacts can hold together (e.g. two faces of the object on one plane cannot), or give a pose in it"
            ),
        )
        .with_item(Some(role_pointer(role)), p),
        PlanError::PoseNotInCf { role, .. } => Problem::new(
            unprocessable,
            "pose-not-in-contact-formation",
            "A pose is not in its contact formation",
            e,
        )
        .with_item(Some(format!("/{role}_pose")), p),
        _ => Problem::new(
            unprocessable,
            "unreachable-goal",
            "No compliant path through the task's contact formations",
            format!(
                "{e}; try other via contact formations, or raise the graph's max_nodes / max_duration_s or the planner's time_budget_s"
            ),
        ),
    }
}

/// The JSON pointer (RFC 6901) of the place where the task `body` (valid JSON) stops being
/// of its form, recognised as [`TaskSpec::from_json`](crate::task::TaskSpec::from_json) does.
fn form_error_pointer(body: &str) -> Option<String> {
    use serde_path_to_error::Segment;
    let value: serde_json::Value = serde_json::from_str(body).ok()?;
    let de = &mut serde_json::Deserializer::from_str(body);
    let path = if value.get("path").is_some() {
        serde_path_to_error::deserialize::<_, crate::task::ExplicitPathTask>(de)
            .err()?
            .path()
            .clone()
    } else {
        serde_path_to_error::deserialize::<_, crate::task::PlanningTask>(de)
            .err()?
            .path()
            .clone()
    };
    let mut pointer = String::new();
    for segment in path.iter() {
        pointer.push('/');
        match segment {
            Segment::Seq { index } => pointer.push_str(&index.to_string()),
            Segment::Map { key } | Segment::Enum { variant: key } => {
                pointer.push_str(&key.replace('~', "~0").replace('/', "~1"))
            }
            Segment::Unknown => pointer.push('?'),
        }
    }
    (!pointer.is_empty() && !pointer.contains('?')).then_some(pointer)
}

/// The JSON pointer of a CF named by the planner's role: "start", "via 2", "goal".
fn role_pointer(role: &str) -> String {
    match role
        .strip_prefix("via ")
        .and_then(|k| k.parse::<usize>().ok())
    {
        Some(k) => format!("/vias/{}", k.saturating_sub(1)),
        None => format!("/{role}"),
    }
}

/// The problem for text that is not JSON. Non-finite numbers (`NaN`, `Infinity`, `1e999`) get
/// 422: the request was well meant, the value is what is wrong.
fn malformed_json(e: &serde_json::Error, body: &str) -> Problem {
    let at = offset_of(body, e.line(), e.column());
    let rest = body.get(at.saturating_sub(1)..).unwrap_or("");
    let non_finite = e.to_string().contains("number out of range")
        || ["NaN", "Infinity", "-Infinity", "inf"]
            .iter()
            .any(|t| rest.starts_with(t) || body.get(at..).unwrap_or("").starts_with(t));
    if non_finite {
        return Problem::new(
            StatusCode::UNPROCESSABLE_ENTITY,
            "non-finite-number",
            "A number is not finite",
            format!(
                "{e}: every number (magnitudes, poses, contacts, coordinates) must be finite; JSON has no NaN or Infinity"
            ),
        );
    }
    Problem::bad_request(
        "malformed-json",
        format!("the body is not valid JSON: {e}; check the syntax at that line and column"),
    )
}

/// Byte offset of 1-based `line` and `column` in `text`.
fn offset_of(text: &str, line: usize, column: usize) -> usize {
    let mut offset = 0;
    for (i, l) in text.split_inclusive('\n').enumerate() {
        if i + 1 == line {
            return offset + column.min(l.len());
        }
        offset += l.len();
    }
    offset
}

/// A JSON request body, checked for its content type and syntax, kept as text so that the
/// library's parser can report line and column.
#[derive(Debug)]
pub struct ApiJsonBody(pub String);

impl<S: Send + Sync> FromRequest<S> for ApiJsonBody {
    type Rejection = Problem;

    async fn from_request(req: Request, state: &S) -> Result<Self, Problem> {
        let content_type = req
            .headers()
            .get(CONTENT_TYPE)
            .and_then(|v| v.to_str().ok())
            .unwrap_or("")
            .to_owned();
        if !crate::model::import::is_json_media_type(&content_type) {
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
                    "the body must be JSON sent with Content-Type: application/json (got {got})"
                ),
            ));
        }
        let bytes = read_body(req, state, "body").await?;
        let text = String::from_utf8(bytes.to_vec()).map_err(|e| {
            Problem::bad_request(
                "malformed-json",
                format!("the body is not UTF-8: {e}; JSON must be sent as UTF-8"),
            )
        })?;
        if let Err(e) = serde_json::from_str::<serde::de::IgnoredAny>(&text) {
            return Err(malformed_json(&e, &text));
        }
        Ok(Self(text))
    }
}

/// `Query<T>` whose rejection is a [`Problem`].
#[derive(Debug)]
pub struct ApiQuery<T>(pub T);

impl<T: DeserializeOwned, S: Send + Sync> FromRequestParts<S> for ApiQuery<T> {
    type Rejection = Problem;

    async fn from_request_parts(parts: &mut Parts, state: &S) -> Result<Self, Problem> {
        Query::<T>::from_request_parts(parts, state)
            .await
            .map(|Query(q)| Self(q))
            .map_err(|r| {
                Problem::bad_request(
                    "invalid-query",
                    format!(
                        "{}; paging parameters (offset, limit, from) are non-negative integers, see /docs for each route's parameters",
                        r.body_text()
                    ),
                )
            })
    }
}

/// Fallback for unknown routes.
pub async fn not_found_fallback(method: Method, uri: Uri) -> Problem {
    Problem::not_found(format!(
        "no route {method} {}; the API lives under /v1 (see /docs or /openapi.json)",
        uri.path()
    ))
}

/// Fallback for known routes asked with a method they do not have.
pub async fn method_not_allowed_fallback(method: Method, uri: Uri) -> Problem {
    Problem::new(
        StatusCode::METHOD_NOT_ALLOWED,
        "method-not-allowed",
        "Method not allowed",
        format!(
            "{} does not accept {method}; see /docs for the methods of each route",
            uri.path()
        ),
    )
}

/// Last resort: rewrites an error response that is not problem+json (from a layer, say) into
/// one, keeping its status and headers.
pub async fn ensure_problem(response: Response) -> Response {
    let status = response.status();
    if !(status.is_client_error() || status.is_server_error()) {
        return response;
    }
    let is_problem = response
        .headers()
        .get(CONTENT_TYPE)
        .is_some_and(|v| v.as_bytes().starts_with(PROBLEM_JSON.as_bytes()));
    if is_problem {
        return response;
    }
    let (parts, _) = response.into_parts();
    let detail = match status {
        StatusCode::PAYLOAD_TOO_LARGE => {
            "the body is too large; send a smaller body or start the server with a larger --body-limit".to_owned()
        }
        _ => status
            .canonical_reason()
            .unwrap_or("the request failed")
            .to_owned(),
    };
    let mut new = Problem::new(
        status,
        "http",
        status.canonical_reason().unwrap_or("Error"),
        detail,
    )
    .into_response();
    for (name, value) in parts.headers.iter() {
        if name != CONTENT_TYPE && name != axum::http::header::CONTENT_LENGTH {
            new.headers_mut().insert(name.clone(), value.clone());
        }
    }
    new
}

/// Maps a panic caught by `tower_http::catch_panic` to a 500 problem.
pub fn panic_problem(err: Box<dyn std::any::Any + Send + 'static>) -> Response {
    let what = err
        .downcast_ref::<String>()
        .cloned()
        .or_else(|| err.downcast_ref::<&str>().map(|s| (*s).to_owned()))
        .unwrap_or_else(|| "unknown panic".into());
    tracing::error!(panic = %what, "handler panicked");
    Problem::internal(format!(
        "the server hit a bug while answering ({what}); please report it with the request"
    ))
    .into_response()
}

/// The raw body of `req`, or the problem a person can act on: 413 `body-too-large` (send a
/// smaller `what` or raise `--body-limit`), else `bad-body` with the reason.
pub(crate) async fn read_body<S: Send + Sync>(
    req: Request,
    state: &S,
    what: &str,
) -> Result<Bytes, Problem> {
    Bytes::from_request(req, state).await.map_err(|r| {
        let status = r.status();
        if status == StatusCode::PAYLOAD_TOO_LARGE {
            Problem::new(
                status,
                "body-too-large",
                "The body is too large",
                format!(
                    "{}; send a smaller {what} or start the server with a larger --body-limit",
                    r.body_text()
                ),
            )
        } else {
            Problem::new(status, "bad-body", "The body cannot be read", r.body_text())
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[tokio::test]
    async fn a_panic_becomes_a_500_problem() {
        let r = panic_problem(Box::new("boom"));
        assert_eq!(r.status(), StatusCode::INTERNAL_SERVER_ERROR);
        assert_eq!(r.headers()[CONTENT_TYPE], PROBLEM_JSON);
        let body = axum::body::to_bytes(r.into_body(), 1 << 16).await.unwrap();
        let v: serde_json::Value = serde_json::from_slice(&body).unwrap();
        assert!(v["detail"].as_str().unwrap().contains("boom"));
    }

    #[tokio::test]
    async fn plain_error_responses_are_rewritten_as_problems() {
        let plain = (StatusCode::PAYLOAD_TOO_LARGE, [("x-kept", "1")], "too big").into_response();
        let r = ensure_problem(plain).await;
        assert_eq!(r.status(), StatusCode::PAYLOAD_TOO_LARGE);
        assert_eq!(r.headers()[CONTENT_TYPE], PROBLEM_JSON);
        assert_eq!(r.headers()["x-kept"], "1");
        let ok = ensure_problem(StatusCode::OK.into_response()).await;
        assert_eq!(ok.status(), StatusCode::OK);
        assert!(ok.headers().get(CONTENT_TYPE).is_none());
    }

    #[test]
    fn json_of_the_wrong_form_is_a_422_at_the_place_it_goes_wrong() {
        for (text, pointer) in [
            (r#"{"magnitudes": {}, "path": []}"#, Some("/magnitudes")),
            (
                r#"{"magnitudes": {"indirect": {}}, "path": []}"#,
                Some("/magnitudes/indirect"),
            ),
            (
                r#"{"magnitudes": {"bogus": 1}, "path": []}"#,
                Some("/magnitudes"),
            ),
        ] {
            let e = crate::task::TaskSpec::from_json(text).unwrap_err();
            let p = Problem::from_task_error(&e, text);
            assert_eq!(p.status, 422, "{text}");
            assert_eq!(p.kind, "urn:cfplan:problem:invalid-task", "{text}");
            assert_eq!(
                p.errors.first().and_then(|i| i.pointer.as_deref()),
                pointer,
                "{text}: {p:?}"
            );
        }
    }

    #[test]
    fn non_finite_numbers_are_told_apart_from_syntax_errors() {
        for (text, kind) in [
            ("{\n \"a\": NaN}", "non-finite-number"),
            ("{\"a\": -Infinity}", "non-finite-number"),
            ("{\"a\": 1e999}", "non-finite-number"),
            ("{\"a\": }", "malformed-json"),
            ("{\"a\": 1", "malformed-json"),
        ] {
            let e = serde_json::from_str::<serde_json::Value>(text).unwrap_err();
            let p = malformed_json(&e, text);
            assert_eq!(p.kind, format!("urn:cfplan:problem:{kind}"), "{text}");
        }
    }
}
