//! The workers of a shared database's queue (PostgreSQL): claim, heartbeat, and the other
//! replicas' notices (queued tasks wake a worker; their events reach this replica's event
//! streams; a cancel stops the run here).

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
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

/// Counts a worker as looking for work ([`Jobs::wake`](super::Jobs::wake)) while it lives.
struct Looking<'a>(&'a AtomicUsize);

impl<'a> Looking<'a> {
    fn new(count: &'a AtomicUsize) -> Self {
        count.fetch_add(1, Ordering::SeqCst);
        Self(count)
    }
}

impl Drop for Looking<'_> {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::SeqCst);
    }
}

/// Claims one task and runs it, or waits to be woken (or [`IDLE_POLL`]). The worker counts
/// as looking for work from before its claim until it has a task, and listens for a wake-up
/// from before its claim too, so that a task queued while it claims is not missed.
async fn work_once(state: &AppState) {
    let lease = state.config.lease;
    let give_up = |n: u32| problem_json(&interrupted_problem(n));
    let woken = state.jobs.ready.notified();
    tokio::pin!(woken);
    woken.as_mut().enable();
    let looking = Looking::new(&state.jobs.looking);
    match state.store.claim(lease, MAX_RETRIES, &give_up) {
        Ok(Claim::Task(id)) => {
            drop(looking);
            // There may be more: pass the wake-up on (to a worker looking for work, if any).
            state.jobs.wake();
            run_started(state, &id).await;
        }
        Ok(Claim::GaveUp(id)) => {
            tracing::error!(task = %id, "task failed: interrupted too often");
            state.emit(&id, TaskStatus::Failed, 1.0);
        }
        Ok(Claim::Empty) => {
            let _ = tokio::time::timeout(IDLE_POLL, woken).await;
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
