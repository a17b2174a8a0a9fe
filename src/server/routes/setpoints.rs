//! `GET /v1/tasks/{id}/setpoints`: the NDJSON stream (resumable, back-pressured) and its
//! paged JSON form.

use std::convert::Infallible;
use std::sync::Arc;

use axum::Json;
use axum::body::Body;
use axum::extract::{Path, State};
use axum::http::header::{ACCEPT, CONTENT_TYPE};
use axum::http::{HeaderMap, HeaderValue};
use axum::response::{IntoResponse, Response};
use bytes::Bytes;
use serde::Deserialize;
use utoipa::IntoParams;

use crate::server::AppState;
use crate::server::problem::{ApiQuery, Problem};
use crate::server::views::{SetpointDoc, SetpointPage};
use crate::task_generator::CompliantTask;

/// Setpoints serialised per body chunk: the stream pulls the next chunk from the generator only
/// when the connection has taken the previous one, so memory stays bounded whatever the
/// length of the task.
const CHUNK: u64 = 256;

/// Where the setpoints start, and the paged form.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct SetpointQuery {
    /// NDJSON: first sequence number to send (resume after `from - 1`). Default 0.
    pub from: Option<u64>,
    /// Paged JSON: first sequence number of the page. Giving `offset` or `limit` selects the
    /// paged JSON form.
    pub offset: Option<u64>,
    /// Paged JSON: page size (default 1000, at most 10000).
    pub limit: Option<u64>,
}

/// The setpoints of a succeeded task, one per controller tick. By default an NDJSON stream
/// (`application/x-ndjson`, one setpoint per line, from `?from=SEQ`); with
/// `Accept: application/json` or `offset`/`limit`, a page `{items, offset, limit, total}`.
/// The header `X-Setpoint-Count` gives the total either way.
#[utoipa::path(get, path = "/v1/tasks/{id}/setpoints", tag = "setpoints", operation_id = "get_setpoints",
    params(("id" = String, Path, description = "Task id"), SetpointQuery),
    responses(
        (status = 200, description = "The setpoints: a page (application/json) or a stream of setpoints, one JSON object per line (application/x-ndjson)",
            content(
                (SetpointPage = "application/json"),
                (SetpointDoc = "application/x-ndjson"),
            ),
            headers(("X-Setpoint-Count" = u64, description = "Number of setpoints of the task"))),
        (status = 400, description = "Bad query parameters", body = Problem, content_type = "application/problem+json"),
        (status = 404, description = "No such task", body = Problem, content_type = "application/problem+json"),
        (status = 409, description = "The task has not succeeded (yet)", body = Problem, content_type = "application/problem+json"),
        (status = 500, description = "Server fault", body = Problem, content_type = "application/problem+json"),
    ))]
pub async fn get_setpoints(
    State(state): State<AppState>,
    Path(id): Path<String>,
    ApiQuery(q): ApiQuery<SetpointQuery>,
    headers: HeaderMap,
) -> Result<Response, Problem> {
    let ctg = state.result(&id).await?;
    let total = ctg.setpoint_count();
    let wants_json = headers
        .get(ACCEPT)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|a| a.contains("application/json") && !a.contains("application/x-ndjson"));
    let count = HeaderValue::from(total);
    if wants_json || q.offset.is_some() || q.limit.is_some() {
        let offset = q.offset.or(q.from).unwrap_or(0);
        let limit = q.limit.unwrap_or(1000).min(10_000);
        let items = if offset < total {
            ctg.setpoints_from(offset)
                .take(usize::try_from(limit).unwrap_or(usize::MAX))
                .collect()
        } else {
            Vec::new()
        };
        let mut r = Json(SetpointPage {
            items,
            offset,
            limit,
            total,
        })
        .into_response();
        r.headers_mut().insert("x-setpoint-count", count);
        return Ok(r);
    }
    let from = q.from.unwrap_or(0).min(total);
    let mut r = Response::new(Body::from_stream(ndjson(ctg, from)));
    r.headers_mut().insert(
        CONTENT_TYPE,
        HeaderValue::from_static("application/x-ndjson"),
    );
    r.headers_mut().insert("x-setpoint-count", count);
    Ok(r)
}

/// The NDJSON body from `from` on, [`CHUNK`] setpoints per item. Each chunk is serialised on
/// the blocking pool while the previous one is being sent (one chunk ahead, no more), so the
/// serialisation overlaps the transfer and never runs on the async workers, and no thread is
/// held while a slow client reads.
fn ndjson(
    ctg: Arc<CompliantTask>,
    from: u64,
) -> impl futures_util::Stream<Item = Result<Bytes, Infallible>> + Send + 'static {
    let total = ctg.setpoint_count();
    let first = (from < total).then(|| spawn_chunk(ctg.clone(), from));
    futures_util::stream::unfold((first, ctg), move |(pending, ctg)| async move {
        let (bytes, end) = pending?.await.ok()?;
        let next = (end < total).then(|| spawn_chunk(ctg.clone(), end));
        Some((Ok(bytes), (next, ctg)))
    })
}

/// Serialises the setpoints `start..start + CHUNK` (fewer at the end) as NDJSON.
fn spawn_chunk(ctg: Arc<CompliantTask>, start: u64) -> tokio::task::JoinHandle<(Bytes, u64)> {
    tokio::task::spawn_blocking(move || {
        let end = (start + CHUNK).min(ctg.setpoint_count());
        let mut buf = Vec::with_capacity(1024 * CHUNK as usize);
        for sp in ctg.setpoints_from(start).take((end - start) as usize) {
            if serde_json::to_writer(&mut buf, &sp).is_err() {
                break;
            }
            buf.push(b'\n');
        }
        (Bytes::from(buf), end)
    })
}
