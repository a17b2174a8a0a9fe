//! The job system: a bounded queue, a fixed set of workers, cancellation and a time budget.
//!
//! Handlers only enqueue ids; `workers` tokio tasks pop them and run the library (the task
//! generator, or the whole planning pipeline with its progress reported) on the blocking pool
//! (`spawn_blocking`), one task per worker, bounded by the per-task time budget. A planning
//! task's path document and graph are stored with its success, and its setpoint generator is
//! built from the document as stored — the same road the setpoint route takes after a
//! restart. The database is the source of truth for a task's state: every change is a
//! compare-and-set ([`Store::transition`](super::store::Store::transition)), so a cancel that
//! lands while a worker is finishing wins, and a deleted task is simply skipped.
//!
//! On a shared database (PostgreSQL, [`Store::is_shared`](super::store::Store::is_shared))
//! the queue is the database's: a worker claims the oldest claimable task
//! ([`Store::claim`](super::store::Store::claim): `FOR UPDATE SKIP LOCKED`, with a lease), a
//! heartbeat extends the lease while it runs (and stops the run when the lease is lost: the
//! task was cancelled on another replica or taken over), and idle workers claim only when
//! this replica heard of a queued task (its own submissions, the database's notices), or
//! every few seconds for the leases that expired (see `shared`). The in-memory queue then
//! only passes wake-ups on.
//!
//! A cancel or an exhausted time budget cancels the task's [`CancelToken`]: the graph
//! generation, the planner and the generator's setup check it within milliseconds of work
//! and return their typed `Cancelled` errors, so the worker's core is free again at once.

use std::collections::{HashMap, VecDeque};
use std::sync::{Arc, Mutex};

use tokio::sync::Notify;
use tokio::task::JoinHandle;

use super::AppState;
use super::problem::Problem;
use super::store::{TaskResult, TaskStatus};

mod shared;
use super::views::{CfNames, TaskSummary, problem_json};
use crate::cancel::CancelToken;
use crate::task::{PathDocument, Planned, TaskError, TaskSpec};
use crate::task_generator::CompliantTask;

/// The queue of task ids waiting for a worker, and the cancel signals of running tasks.
#[derive(Debug)]
pub struct Jobs {
    queue: Mutex<VecDeque<String>>,
    ready: Notify,
    capacity: usize,
    cancels: Mutex<HashMap<String, Arc<CancelSignal>>>,
    /// The queue is the database's: pushes only wake a worker.
    shared: bool,
    /// On a shared database: the workers looking for work (claiming, or waiting to be woken).
    looking: std::sync::atomic::AtomicUsize,
    /// On a shared database: the queued tasks this replica heard of.
    heard: shared::Heard,
}

/// How a running task is told to stop: the worker waits on `notify`; the library checks
/// `token` in its inner loops and stops with a typed `Cancelled` error.
#[derive(Debug, Default)]
struct CancelSignal {
    notify: Notify,
    token: CancelToken,
}

impl CancelSignal {
    fn raise(&self) {
        self.token.cancel();
        self.notify.notify_one();
    }
}

/// The queue is full.
#[derive(Debug, Clone, Copy)]
pub struct QueueFull {
    /// The queue's capacity.
    pub capacity: usize,
}

impl Jobs {
    /// An empty queue holding at most `capacity` waiting tasks; with `shared`, the tasks wait
    /// in the shared database instead and pushes only wake a worker.
    pub fn new(capacity: usize, shared: bool) -> Self {
        Self {
            queue: Mutex::new(VecDeque::new()),
            ready: Notify::new(),
            capacity,
            cancels: Mutex::new(HashMap::new()),
            shared,
            looking: std::sync::atomic::AtomicUsize::new(0),
            heard: shared::Heard::default(),
        }
    }

    /// Notes this replica's own `event` (on a shared database, a task it started, finished
    /// or cancelled is no longer claimable).
    pub fn emitted(&self, event: &super::store::TaskEvent) {
        if self.shared {
            self.heard.own(event);
        }
    }

    /// Wakes an idle worker (something may be claimable). On a shared database only when a
    /// worker is looking for work: a busy one claims again as soon as it is done, and a
    /// wake-up stored for it would only make it claim once more in vain — with every replica
    /// woken by every queue notice, such empty claims grew with the number of replicas.
    pub fn wake(&self) {
        if !self.shared || self.looking.load(std::sync::atomic::Ordering::SeqCst) > 0 {
            self.ready.notify_one();
        }
    }

    fn lock_queue(&self) -> std::sync::MutexGuard<'_, VecDeque<String>> {
        self.queue.lock().unwrap_or_else(|p| p.into_inner())
    }

    fn lock_cancels(&self) -> std::sync::MutexGuard<'_, HashMap<String, Arc<CancelSignal>>> {
        self.cancels.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Enqueues `id` unless the queue is full.
    pub fn try_push(&self, id: String) -> Result<(), QueueFull> {
        if self.shared {
            self.heard.queued(&id, tokio::time::Instant::now());
            self.wake();
            return Ok(());
        }
        let mut q = self.lock_queue();
        if q.len() >= self.capacity {
            return Err(QueueFull {
                capacity: self.capacity,
            });
        }
        q.push_back(id);
        drop(q);
        self.ready.notify_one();
        Ok(())
    }

    /// Enqueues `id` whatever the queue's length (restart recovery).
    pub fn push_recovered(&self, id: String) {
        self.lock_queue().push_back(id);
        self.ready.notify_one();
    }

    /// Number of tasks waiting.
    pub fn waiting(&self) -> usize {
        self.lock_queue().len()
    }

    /// Whether the queue has room.
    pub fn has_room(&self) -> bool {
        self.waiting() < self.capacity
    }

    async fn pop(&self) -> String {
        loop {
            let (next, more) = {
                let mut q = self.lock_queue();
                let next = q.pop_front();
                (next, !q.is_empty())
            };
            if let Some(id) = next {
                if more {
                    // Pass the wake-up on so that idle workers drain the rest.
                    self.ready.notify_one();
                }
                return id;
            }
            self.ready.notified().await;
        }
    }

    /// Raises the cancel signal of every running task (shutdown: their workers are gone).
    pub fn cancel_running(&self) {
        for c in self.lock_cancels().values() {
            c.raise();
        }
    }

    /// Drops `id` from the queue (it was cancelled before a worker took it), so that it no
    /// longer takes a place, and signals the worker running it, if any, to stop waiting for it.
    pub fn cancel(&self, id: &str) {
        self.lock_queue().retain(|q| q != id);
        if let Some(c) = self.lock_cancels().get(id) {
            c.raise();
        }
    }
}

/// Starts `n` workers (on a shared database, workers of its queue, and the handler of the
/// other replicas' notices).
pub fn spawn_workers(state: &AppState, n: usize) -> Vec<JoinHandle<()>> {
    if state.store.is_shared() {
        return shared::spawn(state, n);
    }
    (0..n)
        .map(|_| {
            let state = state.clone();
            tokio::spawn(async move {
                loop {
                    let id = state.jobs.pop().await;
                    run(&state, &id).await;
                }
            })
        })
        .collect()
}

/// Runs one task to its end state.
async fn run(state: &AppState, id: &str) {
    let store = &state.store;
    match store.transition(
        id,
        &[TaskStatus::Queued],
        TaskStatus::Running,
        0.0,
        None,
        None,
    ) {
        Ok(true) => {}
        Ok(false) => return, // cancelled or deleted while waiting
        Err(e) => {
            tracing::error!(task = id, error = %e, "database error starting a task");
            return;
        }
    }
    run_started(state, id).await;
}

/// Runs the task `id`, now `running` (by this worker's transition or claim), to its end state.
async fn run_started(state: &AppState, id: &str) {
    let store = &state.store;
    state.emit(id, TaskStatus::Running, 0.0);
    tracing::info!(task = id, "task running");

    let cancel = Arc::new(CancelSignal::default());
    state
        .jobs
        .lock_cancels()
        .insert(id.to_owned(), cancel.clone());
    // Stopped with the run, also when the worker is aborted (shutdown).
    let heartbeat = store
        .is_shared()
        .then(|| AbortOnDrop(shared::spawn_heartbeat(state, id, cancel.clone())));
    let outcome = generate(state, id, &cancel).await;
    drop(heartbeat);
    state.jobs.lock_cancels().remove(id);

    let finished = match outcome {
        Outcome::Done(done) => {
            let summary = serde_json::to_string(&done.summary).unwrap_or_default();
            state.cache_put(id, Arc::new(done.ctg));
            store
                .finish_succeeded(id, &summary, done.result.as_ref())
                .map(|ok| (ok, TaskStatus::Succeeded))
        }
        Outcome::Failed(p) => store
            .transition(
                id,
                &[TaskStatus::Running],
                TaskStatus::Failed,
                1.0,
                Some(&problem_json(&p)),
                None,
            )
            .map(|ok| (ok, TaskStatus::Failed)),
        Outcome::Cancelled => {
            // DELETE already wrote `cancelled`; nothing to do.
            tracing::info!(task = id, "task cancelled while running");
            return;
        }
    };
    match finished {
        Ok((true, status)) => {
            tracing::info!(task = id, status = status.as_str(), "task finished");
            state.emit(id, status, 1.0);
        }
        Ok((false, _)) => state.cache_remove(id), // cancelled meanwhile: discard the result
        Err(e) => tracing::error!(task = id, error = %e, "database error finishing a task"),
    }
}

/// A spawned task aborted when this is dropped.
struct AbortOnDrop(JoinHandle<()>);

impl Drop for AbortOnDrop {
    fn drop(&mut self) {
        self.0.abort();
    }
}

/// What a succeeded task produced.
struct Done {
    summary: TaskSummary,
    ctg: CompliantTask,
    /// The stored result (planning tasks).
    result: Option<TaskResult>,
}

enum Outcome {
    Done(Box<Done>),
    Failed(Problem),
    Cancelled,
}

/// Reports a running task's progress: raises it in the database and sends an event, at most
/// every 2 % (the graph generator calls back once per node).
struct Reporter {
    state: AppState,
    id: String,
    last: f64,
}

impl Reporter {
    fn report(&mut self, progress: f64) {
        // Never past 0.99: 1 is the final state's, written with it.
        let p = progress.clamp(0.0, 0.99);
        if p < self.last + 0.02 {
            return;
        }
        self.last = p;
        match self.state.store.set_progress(&self.id, p) {
            Ok(true) => self.state.emit(&self.id, TaskStatus::Running, p),
            Ok(false) => {} // no longer running (cancelled): stay quiet
            Err(e) => tracing::warn!(task = %self.id, error = %e, "database error saving progress"),
        }
    }
}

/// Runs the library on the task (blocking), the road every task takes: its path document
/// ([`TaskSpec::plan`]: the explicit path, or the planned one, stored with the graph), then
/// the setpoint generator of the document as stored ([`TaskSpec::build_generator`]), so that
/// the stream served after a restart, rebuilt from the stored document, is the same.
/// `cancel` stops the work (a cancelled task ends in an error for which
/// [`TaskError::is_cancelled`] holds).
fn execute(
    state: &AppState,
    id: &str,
    text: &str,
    cancel: &CancelToken,
) -> Result<Done, TaskError> {
    let spec = TaskSpec::from_json(text)?;
    let mut reporter = Reporter {
        state: state.clone(),
        id: id.to_owned(),
        last: 0.0,
    };
    let planned = spec.plan(&|m| state.stored_model(m), cancel, &mut |_, p| {
        reporter.report(p)
    })?;
    // The generator's input: a planned path as stored (and as read back after a restart).
    let (document, result, planning) = match planned {
        Planned::Explicit(document) => (document, None, None),
        Planned::Planning(p) => {
            let path = p.document.to_json()?;
            let graph = serde_json::to_string(&crate::graph::export::to_json(&p.graph, &p.scene))?;
            let graph_dot = crate::graph::export::to_dot(&p.graph, &p.scene);
            let result = TaskResult {
                graph,
                graph_dot,
                path,
            };
            (
                PathDocument::from_json(&result.path)?,
                Some(result),
                Some(p),
            )
        }
    };
    let ctg = spec.build_generator(&document, cancel)?;
    let labels = document.labels();
    let pcs = document.principal_contacts.clone().unwrap_or_default();
    let names = CfNames {
        labels: &labels,
        pc_labels: planning.as_ref().map_or(&[], |p| &p.pc_labels),
        pcs: &pcs,
    };
    let bounds = planning.as_ref().map_or(&[][..], |p| &p.path.bounds);
    Ok(Done {
        summary: TaskSummary::new(names, &ctg, bounds),
        ctg,
        result,
    })
}

async fn generate(state: &AppState, id: &str, cancel: &Arc<CancelSignal>) -> Outcome {
    let spec_text = match state.store.task(id) {
        Ok(Some(row)) => row.spec,
        Ok(None) => return Outcome::Cancelled,
        Err(e) => return Outcome::Failed(Problem::internal(format!("database error: {e}"))),
    };
    // Test hooks, inert unless their environment variables are set (src/server/fault.rs).
    super::fault::abort_if_asked(&spec_text);
    super::fault::delay_if_asked().await;
    let budget = state.config.task_budget;
    let limits = state.config.task_limits();
    let st = state.clone();
    let task_id = id.to_owned();
    let token = cancel.token.clone();
    let work = tokio::task::spawn_blocking(move || {
        execute(&st, &task_id, &spec_text, &token).map_err(|e| (e, spec_text))
    });
    let started = std::time::Instant::now();
    tokio::select! {
        r = tokio::time::timeout(budget, work) => match r {
            // The timer has millisecond granularity: a result that comes back after the
            // budget is over budget too.
            Ok(Ok(Ok(_))) if started.elapsed() > budget => Outcome::Failed(over_budget(budget)),
            // The setpoint count is known now, before any is streamed: held to the limit.
            Ok(Ok(Ok(done))) => {
                let (count, rate) = (done.ctg.setpoint_count(), done.ctg.config().rate_hz);
                match limits.check_setpoints(count, rate) {
                    Ok(()) => Outcome::Done(Box::new(done)),
                    Err(e) => Outcome::Failed(Problem::from_limit_error(&e)),
                }
            }
            // Stopped by its token: only after a cancel (a timeout is handled below).
            Ok(Ok(Err((e, _)))) if e.is_cancelled() => Outcome::Cancelled,
            Ok(Ok(Err((e, text)))) => Outcome::Failed(Problem::from_task_error(&e, &text)),
            Ok(Err(join)) => Outcome::Failed(Problem::internal(format!(
                "the task generator stopped unexpectedly ({join}); please report it with the task"
            ))),
            Err(_) => {
                cancel.raise(); // stop the work that runs on
                Outcome::Failed(over_budget(budget))
            }
        },
        _ = cancel.notify.notified() => Outcome::Cancelled,
    }
}

fn over_budget(budget: std::time::Duration) -> Problem {
    Problem::new(
        axum::http::StatusCode::UNPROCESSABLE_ENTITY,
        "time-budget-exceeded",
        "The task took too long",
        format!(
            "the task did not finish within its time budget of {} s; shorten the path or start the server with a larger --task-budget",
            budget.as_secs_f64()
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::server::ServerConfig;
    use crate::server::store::Store;

    /// A raised signal stops a planning task at once (the graph generation checks the token
    /// before its first seed), with a typed cancellation.
    #[test]
    fn a_raised_cancel_signal_stops_the_planning() {
        let db = std::env::temp_dir().join(format!("cfplan-jobs-{}.db", std::process::id()));
        let state = AppState::new(Store::open(&db).unwrap(), ServerConfig::default());
        let signal = Arc::new(CancelSignal::default());
        signal.raise();
        let text = include_str!("../../fixtures/cube_corner.json");
        let started = std::time::Instant::now();
        let e = execute(&state, "t1", text, &signal.token)
            .err()
            .expect("the planning ran to its end");
        assert!(e.is_cancelled(), "the planning was not cancelled: {e}");
        assert!(started.elapsed() < std::time::Duration::from_millis(500));
        drop(state);
        for suffix in ["", "-wal", "-shm"] {
            let _ = std::fs::remove_file(format!("{}{suffix}", db.display()));
        }
    }
}
