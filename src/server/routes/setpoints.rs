//! `GET /v1/tasks/{id}/setpoints`: the NDJSON stream (resumable, back-pressured) and its
//! paged JSON form.

use std::convert::Infallible;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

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

/// How far one NDJSON response has pulled its setpoints from the generator: the sequence
/// number after the last setpoint serialised so far (the chunks sent plus the one chunk made
/// ahead). The route puts it in the response's extensions (it is not sent); the stream logs it
/// when it ends or the client leaves. It shows that the stream is made as it is read.
#[derive(Debug, Clone, Default)]
pub struct StreamPosition(Arc<AtomicU64>);

impl StreamPosition {
    /// The sequence number after the last setpoint serialised.
    pub fn get(&self) -> u64 {
        self.0.load(Ordering::Relaxed)
    }

    fn advance_to(&self, end: u64) {
        self.0.fetch_max(end, Ordering::Relaxed);
    }
}

/// Logs where a stream stopped once its body is dropped (sent to the end, or the client left).
struct StreamEnd {
    position: StreamPosition,
    total: u64,
}

impl Drop for StreamEnd {
    fn drop(&mut self) {
        tracing::debug!(
            serialised_to = self.position.get(),
            total = self.total,
            "setpoint stream closed"
        );
    }
}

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
    let position = StreamPosition::default();
    let mut r = Response::new(Body::from_stream(ndjson(ctg, from, position.clone())));
    r.extensions_mut().insert(position);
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
/// held while a slow client reads. `position` follows the chunks serialised.
fn ndjson(
    ctg: Arc<CompliantTask>,
    from: u64,
    position: StreamPosition,
) -> impl futures_util::Stream<Item = Result<Bytes, Infallible>> + Send + 'static {
    let total = ctg.setpoint_count();
    position.advance_to(from);
    let first = (from < total).then(|| spawn_chunk(ctg.clone(), from, position.clone()));
    let end = StreamEnd { position, total };
    futures_util::stream::unfold((first, ctg, end), move |(pending, ctg, end)| async move {
        let (bytes, to) = pending?.await.ok()?;
        let next = (to < total).then(|| spawn_chunk(ctg.clone(), to, end.position.clone()));
        Some((Ok(bytes), (next, ctg, end)))
    })
}

/// Serialises the setpoints `start..start + CHUNK` (fewer at the end) as NDJSON and advances
/// `position` past them.
fn spawn_chunk(
    ctg: Arc<CompliantTask>,
    start: u64,
    position: StreamPosition,
) -> tokio::task::JoinHandle<(Bytes, u64)> {
    tokio::task::spawn_blocking(move || {
        let end = (start + CHUNK).min(ctg.setpoint_count());
        let mut buf = Vec::with_capacity(1024 * CHUNK as usize);
        // (Serialising to memory fails only for a non-string map key, which a setpoint has
        // not: a failure would end the body early, as before.)
        let _ = ctg.write_ndjson(start, end - start, &mut buf);
        position.advance_to(end);
        (Bytes::from(buf), end)
    })
}

#[cfg(test)]
mod tests {
    use std::time::Duration;

    use futures_util::StreamExt;

    use super::*;
    use crate::server::ServerConfig;
    use crate::server::store::{Store, TaskStatus};

    /// The route's NDJSON body pulls setpoints from the generator as it is read: after three
    /// chunks are read and the server has had ample time to run ahead, it has serialised those
    /// three chunks and at most one more, of a stream of at least twenty. A route that built
    /// the whole body (or buffered it in a channel) before or while sending would be at the
    /// end.
    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn the_stream_is_made_as_it_is_read() {
        let db = std::env::temp_dir().join(format!("cfplan-setpoints-{}.db", std::process::id()));
        let state = AppState::new(Store::open(&db).unwrap(), ServerConfig::default());
        let mut spec: serde_json::Value = serde_json::from_str(include_str!(
            "../../../fixtures/cube_corner_demonstration.json"
        ))
        .unwrap();
        spec["generator"]["rate_hz"] = 2000.0.into();
        let store = &state.store;
        store.insert_task("t1", "long", &spec.to_string()).unwrap();
        let queued = [TaskStatus::Queued];
        assert!(
            store
                .transition("t1", &queued, TaskStatus::Running, 0.0, None, None)
                .unwrap()
        );
        assert!(store.finish_succeeded("t1", "{}", None).unwrap());

        let query = SetpointQuery {
            from: None,
            offset: None,
            limit: None,
        };
        let r = get_setpoints(
            State(state.clone()),
            Path("t1".to_owned()),
            ApiQuery(query),
            HeaderMap::new(),
        )
        .await
        .unwrap();
        let total: u64 = r.headers()["x-setpoint-count"]
            .to_str()
            .unwrap()
            .parse()
            .unwrap();
        assert!(total >= 20 * CHUNK, "the task is too short: {total}");
        let position = r.extensions().get::<StreamPosition>().unwrap().clone();
        let mut body = r.into_body().into_data_stream();
        let mut text = Vec::new();
        for _ in 0..3 {
            text.extend_from_slice(&body.next().await.unwrap().unwrap());
        }
        tokio::time::sleep(Duration::from_millis(500)).await;
        let read = text.iter().filter(|b| **b == b'\n').count() as u64;
        assert_eq!(read, 3 * CHUNK);
        let last: serde_json::Value = serde_json::from_slice(
            text.trim_ascii_end()
                .rsplit(|b| *b == b'\n')
                .next()
                .unwrap(),
        )
        .unwrap();
        assert_eq!(last["seq"], 3 * CHUNK - 1);
        let at = position.get();
        assert!(
            (read..=read + CHUNK).contains(&at),
            "read {read} setpoints of {total}, the server serialised {at}"
        );
        // Reading on moves it on.
        for _ in 0..2 {
            body.next().await.unwrap().unwrap();
        }
        assert!(position.get() >= 5 * CHUNK, "{}", position.get());

        drop(body);
        drop(state);
        for suffix in ["", "-wal", "-shm"] {
            let _ = std::fs::remove_file(format!("{}{suffix}", db.display()));
        }
    }
}
