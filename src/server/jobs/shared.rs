//! The workers of a shared database's queue (PostgreSQL): claim, heartbeat, and the other
//! replicas' notices (queued tasks wake a worker; their events reach this replica's event
//! streams; a cancel stops the run here).

use std::sync::Arc;
use std::time::Duration;

use tokio::task::JoinHandle;

use super::{CancelSignal, run_started};
use crate::server::store::{Claim, Notice, TaskStatus};
use crate::server::views::problem_json;
use crate::server::{AppState, MAX_RETRIES, interrupted_problem};

/// How long an idle worker waits for a wake-up before it looks again (for leases that
/// expired, which nobody announces).
const IDLE_POLL: Duration = Duration::from_secs(1);

/// Starts `n` workers of the shared queue and the handler of the database's notices.
pub(super) fn spawn(state: &AppState, n: usize) -> Vec<JoinHandle<()>> {
    let mut handles: Vec<JoinHandle<()>> = (0..n)
        .map(|_| {
            let state = state.clone();
            tokio::spawn(async move {
                loop {
                    work_once(&state).await;
                }
            })
        })
        .collect();
    if let Some(mut notices) = state.store.notices() {
        let state = state.clone();
        handles.push(tokio::spawn(async move {
            while let Some(notice) = notices.recv().await {
                handle(&state, notice);
            }
        }));
    }
    handles
}

/// Claims one task and runs it, or waits to be woken (or [`IDLE_POLL`]).
async fn work_once(state: &AppState) {
    let lease = state.config.lease;
    let give_up = |n: u32| problem_json(&interrupted_problem(n));
    match state.store.claim(lease, MAX_RETRIES, &give_up) {
        Ok(Claim::Task(id)) => {
            // There may be more: pass the wake-up on.
            state.jobs.wake();
            run_started(state, &id).await;
        }
        Ok(Claim::GaveUp(id)) => {
            tracing::error!(task = %id, "task failed: interrupted too often");
            state.emit(&id, TaskStatus::Failed, 1.0);
        }
        Ok(Claim::Empty) => {
            let _ = tokio::time::timeout(IDLE_POLL, state.jobs.ready.notified()).await;
        }
        Err(e) => {
            tracing::error!(error = %e, "database error claiming a task");
            tokio::time::sleep(IDLE_POLL).await;
        }
    }
}

/// Acts on another replica's notice.
fn handle(state: &AppState, notice: Notice) {
    match notice {
        Notice::Queued => state.jobs.wake(),
        Notice::Event { event, .. } => {
            if event.status == TaskStatus::Cancelled {
                state.jobs.cancel(&event.id);
                state.cache_remove(&event.id);
            }
            // To this replica's event streams only: it came from the database.
            let _ = state.events.send(event);
        }
    }
}

/// Extends the lease of the running task `id` every third of it; when the lease is lost
/// (cancelled elsewhere, deleted, or taken over after a stall) raises `cancel`.
pub(super) fn spawn_heartbeat(
    state: &AppState,
    id: &str,
    cancel: Arc<CancelSignal>,
) -> JoinHandle<()> {
    let (state, id) = (state.clone(), id.to_owned());
    tokio::spawn(async move {
        let lease = state.config.lease;
        let mut tick = tokio::time::interval(lease / 3);
        tick.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Delay);
        tick.tick().await; // the claim set the first lease
        loop {
            tick.tick().await;
            match state.store.heartbeat(&id, lease) {
                Ok(true) => {}
                Ok(false) => {
                    tracing::warn!(task = %id, "the task's lease is gone (cancelled or taken over): stopping");
                    cancel.raise();
                    return;
                }
                Err(e) => tracing::warn!(task = %id, error = %e, "database error renewing a lease"),
            }
        }
    })
}
