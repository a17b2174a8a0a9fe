//! `GET /v1/tasks/{id}/events`: server-sent events for status and progress changes.

use std::convert::Infallible;
use std::time::Duration;

use axum::extract::{Path, State};
use axum::response::sse::{Event, KeepAlive, Sse};
use tokio::sync::broadcast;

use crate::server::problem::{NoSuchTask, Problem, ServerFault};
use crate::server::views::TaskEvent;
use crate::server::{AppState, unknown_task};

/// The task's status and progress as server-sent events: the current state first, then every
/// change; the stream ends after a final state (`succeeded`, `failed`, `cancelled`). Each event
/// is named `status` (`event: status`) with a `TaskEvent` as JSON data (`data: {…}`); see
/// `StatusEventFrame`.
#[utoipa::path(get, path = "/v1/tasks/{id}/events", tag = "tasks", operation_id = "task_events",
    params(("id" = String, Path, description = "Task id")),
    responses(
        (status = 200, description = "A text/event-stream of `status` events: each frame is `event: status` and `data: <TaskEvent JSON>` (the schema describes one frame); `:` lines are keep-alives", body = crate::api::StatusEventFrame, content_type = "text/event-stream"),
        NoSuchTask,
        ServerFault,
    ))]
pub async fn task_events(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Sse<impl futures_util::Stream<Item = Result<Event, Infallible>>>, Problem> {
    // Subscribe before reading the state, so that no change falls between the two.
    let rx = state.events.subscribe();
    let row = state.store.task(&id)?.ok_or_else(|| unknown_task(&id))?;
    let first = TaskEvent {
        id: id.clone(),
        status: row.status,
        progress: row.progress,
    };
    let stream = futures_util::stream::unfold(Some((Some(first), rx, state, id)), |s| async move {
        let (pending, mut rx, state, id) = s?;
        let event = match pending {
            Some(e) => e,
            None => loop {
                match rx.recv().await {
                    Ok(e) if e.id == id => break e,
                    Ok(_) => {}
                    Err(broadcast::error::RecvError::Lagged(_)) => {
                        // Missed some: report the stored state instead.
                        match state.store.task(&id) {
                            Ok(Some(row)) => {
                                break TaskEvent {
                                    id: id.clone(),
                                    status: row.status,
                                    progress: row.progress,
                                };
                            }
                            _ => return None,
                        }
                    }
                    Err(broadcast::error::RecvError::Closed) => return None,
                }
            },
        };
        let sse = Event::default()
            .event("status")
            .json_data(&event)
            .unwrap_or_else(|_| Event::default().event("status"));
        let next = if event.status.is_terminal() {
            None
        } else {
            Some((None, rx, state, id))
        };
        Some((Ok(sse), next))
    });
    Ok(Sse::new(stream).keep_alive(KeepAlive::new().interval(Duration::from_secs(15))))
}
