//! The workers of a shared database's queue (PostgreSQL): claim, heartbeat, and the other
//! replicas' notices (queued tasks wake a worker; their events reach this replica's event
//! streams; a cancel stops the run here).
//!
//! Idle workers do not poll the queue: each replica keeps the tasks it heard queued and not
//! yet heard taken ([`Heard`]: its own submissions, the other replicas' queue notices and
//! events), and a worker claims only when that list holds a task — or once after a
//! (re)connection to the channels, when notices may have been missed, and every
//! [`fallback`] for the leases that expired, which nobody announces. A task queued by another
//! replica is left to that replica's own idle workers for [`GRACE`] (its `running` event
//! arrives meanwhile), so that one notice does not send every replica's idle workers racing
//! for one row; a worker that just finished a task claims at once whatever it heard. An
//! empty claim forgets what was heard before it: all of it was taken.

use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use tokio::task::JoinHandle;
use tokio::time::Instant;

use super::{CancelSignal, run_started};
use crate::server::store::{Claim, Notice, TaskEvent, TaskStatus};
use crate::server::views::problem_json;
use crate::server::{AppState, MAX_RETRIES, interrupted_problem};

/// How long a task queued by another replica is left to that replica's idle workers before
/// this one's claim it.
pub(super) const GRACE: Duration = Duration::from_millis(50);

/// How often an idle worker that heard of nothing claims anyway, for the leases that expired
/// (nobody announces them): half the lease, within [1 s, 5 s].
fn fallback(lease: Duration) -> Duration {
    (lease / 2).clamp(Duration::from_secs(1), Duration::from_secs(5))
}

/// The queued tasks a replica heard of and has not heard taken, and whether notices may have
/// been missed.
#[derive(Debug, Default)]
pub(super) struct Heard(Mutex<HeardState>);

#[derive(Debug, Default)]
struct HeardState {
    /// Each task heard queued: when it was heard (the [`Self::count`] after it), and from when
    /// an idle worker claims it.
    tasks: HashMap<String, (u64, Instant)>,
    /// What was heard so far (queued tasks and missed notices), counted.
    count: u64,
    /// Notices may have been missed, since the count (an idle worker claims once).
    missed: Option<u64>,
}

/// What an idle worker does next ([`Heard::next`]).
#[derive(Debug, PartialEq)]
enum Next {
    /// Claim; an empty claim forgets what was heard up to this mark ([`Heard::drained`]).
    Claim(u64),
    /// Wait for a wake-up, or until then (a task's grace ends) — at most the fallback.
    Wait(Option<Instant>),
}

impl Heard {
    fn lock(&self) -> std::sync::MutexGuard<'_, HeardState> {
        self.0.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Task `id` was queued; this replica's idle workers claim it from `from` on.
    pub(super) fn queued(&self, id: &str, from: Instant) {
        let mut h = self.lock();
        h.count += 1;
        let count = h.count;
        h.tasks.entry(id.to_owned()).or_insert((count, from));
    }

    /// Notices may have been missed.
    pub(super) fn missed(&self) {
        let mut h = self.lock();
        h.count += 1;
        let count = h.count;
        h.missed.get_or_insert(count);
    }

    /// Task `id` was taken (claimed, finished, cancelled or deleted somewhere).
    pub(super) fn taken(&self, id: &str) {
        self.lock().tasks.remove(id);
    }

    /// Whether a task or a missed notice is claimable at `now`; `eager` (a worker that just
    /// finished a task) does not wait for the grace periods.
    fn next(&self, now: Instant, eager: bool) -> Next {
        let h = self.lock();
        let ready = h.missed.is_some() || h.tasks.values().any(|(_, from)| eager || *from <= now);
        if ready {
            Next::Claim(h.count)
        } else {
            Next::Wait(h.tasks.values().map(|(_, from)| *from).min())
        }
    }

    /// The mark of everything heard so far (a fallback claim's).
    fn mark(&self) -> u64 {
        self.lock().count
    }

    /// A claim started after `mark` found nothing: whatever was heard up to it was taken.
    fn drained(&self, mark: u64) {
        let mut h = self.lock();
        h.tasks.retain(|_, (n, _)| *n > mark);
        if h.missed.is_some_and(|n| n <= mark) {
            h.missed = None;
        }
    }

    /// This replica's own `event`: a task it started, finished or cancelled is taken (its
    /// own queued tasks it heard at the submission).
    pub(super) fn own(&self, event: &TaskEvent) {
        if event.status != TaskStatus::Queued {
            self.taken(&event.id);
        }
    }
}

/// Starts `n` workers of the shared queue and the handler of the database's notices.
pub(super) fn spawn(state: &AppState, n: usize) -> Vec<JoinHandle<()>> {
    let mut handles: Vec<JoinHandle<()>> = (0..n)
        .map(|_| {
            let state = state.clone();
            tokio::spawn(async move {
                let mut ran = false;
                loop {
                    ran = work_once(&state, ran).await;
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

/// Claims one task and runs it (and says so), when something was heard claimable (`eager`:
/// this worker just finished a task, and claims without waiting for grace periods) or the
/// fallback poll is due; else waits to be woken. The worker counts as looking for work from
/// before it looks at what was heard until it has a task, and listens for a wake-up from
/// before that too, so that a task heard meanwhile is not missed.
async fn work_once(state: &AppState, eager: bool) -> bool {
    let lease = state.config.lease;
    let give_up = |n: u32| problem_json(&interrupted_problem(n));
    let heard = &state.jobs.heard;
    let woken = state.jobs.ready.notified();
    tokio::pin!(woken);
    woken.as_mut().enable();
    let looking = Looking::new(&state.jobs.looking);
    let mark = match heard.next(Instant::now(), eager) {
        Next::Claim(mark) => mark,
        Next::Wait(until) => {
            let deadline = Instant::now() + fallback(lease);
            let deadline = until.map_or(deadline, |u| u.min(deadline));
            match tokio::time::timeout_at(deadline, woken).await {
                // Woken (something was heard), or a grace period is over: look again.
                Ok(()) => return false,
                Err(_) if until.is_some_and(|u| u <= deadline) => return false,
                // The fallback poll, for expired leases.
                Err(_) => heard.mark(),
            }
        }
    };
    match state.store.claim(lease, MAX_RETRIES, &give_up) {
        Ok(Claim::Task(id)) => {
            drop(looking);
            heard.taken(&id);
            // There may be more: pass the wake-up on (to a worker looking for work, if any).
            if matches!(heard.next(Instant::now(), false), Next::Claim(_)) {
                state.jobs.wake();
            }
            run_started(state, &id).await;
            true
        }
        Ok(Claim::GaveUp(id)) => {
            tracing::error!(task = %id, "task failed: interrupted too often");
            state.emit(&id, TaskStatus::Failed, 1.0);
            false
        }
        Ok(Claim::Empty) => {
            heard.drained(mark);
            false
        }
        Err(e) => {
            tracing::error!(error = %e, "database error claiming a task");
            tokio::time::sleep(Duration::from_secs(1)).await;
            false
        }
    }
}

/// Acts on another replica's notice.
fn handle(state: &AppState, notice: Notice) {
    let heard = &state.jobs.heard;
    match notice {
        Notice::Queued { id, .. } => {
            heard.queued(&id, Instant::now() + GRACE);
            state.jobs.wake();
        }
        Notice::Missed => {
            heard.missed();
            state.jobs.wake();
        }
        Notice::Event { event, .. } => {
            match event.status {
                TaskStatus::Queued => {
                    heard.queued(&event.id, Instant::now() + GRACE);
                    state.jobs.wake();
                }
                TaskStatus::Cancelled => {
                    heard.taken(&event.id);
                    state.jobs.cancel(&event.id);
                    state.cache_remove(&event.id);
                }
                _ => heard.taken(&event.id),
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_task_heard_from_another_replica_waits_for_its_grace_but_not_for_a_worker_just_done() {
        let heard = Heard::default();
        let now = Instant::now();
        assert_eq!(heard.next(now, false), Next::Wait(None));
        assert_eq!(heard.next(now, true), Next::Wait(None));
        heard.queued("t1", now + GRACE);
        assert_eq!(heard.next(now, false), Next::Wait(Some(now + GRACE)));
        assert!(matches!(heard.next(now, true), Next::Claim(_)));
        assert!(matches!(heard.next(now + GRACE, false), Next::Claim(_)));
        // Its `running` event: taken, nothing left to claim.
        heard.own(&TaskEvent {
            id: "t1".into(),
            status: TaskStatus::Running,
            progress: 0.0,
        });
        assert_eq!(heard.next(now + GRACE, true), Next::Wait(None));
    }

    #[test]
    fn an_empty_claim_forgets_only_what_was_heard_before_it() {
        let heard = Heard::default();
        let now = Instant::now();
        heard.missed();
        heard.queued("t1", now);
        let Next::Claim(mark) = heard.next(now, false) else {
            panic!("claimable");
        };
        heard.queued("t2", now); // heard while the claim ran
        heard.drained(mark);
        let Next::Claim(again) = heard.next(now, false) else {
            panic!("t2 is still claimable");
        };
        heard.drained(again);
        assert_eq!(heard.next(now, true), Next::Wait(None));
        // A task's own `queued` event does not add it (the submission did).
        heard.own(&TaskEvent {
            id: "t3".into(),
            status: TaskStatus::Queued,
            progress: 0.0,
        });
        assert_eq!(heard.next(now, true), Next::Wait(None));
    }
}
