//! The database behind the service, with two backends behind one interface ([`Store`]):
//!
//! - [`sqlite`]: the embedded default (`--db cfplan.db`), one process, zero setup;
//! - [`postgres`]: a shared PostgreSQL (`--db postgres://user@host/db`), for several replicas
//!   that serve any task and take over each other's tasks (a queue with leases, events over
//!   LISTEN/NOTIFY).
//!
//! Both hold the same tables (tasks, models, executions, telemetry, replans, task results) and
//! answer every read the same, so the HTTP layer does not know which one it talks to. Each
//! backend's module documents its schema and migrations.

use std::path::Path;

pub mod postgres;
mod replans;
mod rows;
pub mod sqlite;

pub use crate::api::TaskEvent;
pub use crate::api::TaskStatus;
pub use replans::ReplanRow;

/// The status spelled `s` in the database (anything unknown reads as failed).
fn parse_status(s: &str) -> TaskStatus {
    match s {
        "queued" => TaskStatus::Queued,
        "running" => TaskStatus::Running,
        "succeeded" => TaskStatus::Succeeded,
        "cancelled" => TaskStatus::Cancelled,
        _ => TaskStatus::Failed,
    }
}

/// One row of `tasks`.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskRow {
    /// Task id.
    pub id: String,
    /// The task's name.
    pub name: String,
    /// The task JSON as posted.
    pub spec: String,
    /// The task's form (`planning`, `explicit-path`) as stored with it; `None` for rows
    /// stored before the column existed.
    pub kind: Option<String>,
    /// State.
    pub status: TaskStatus,
    /// 0..=1.
    pub progress: f64,
    /// The problem (JSON) when failed.
    pub error: Option<String>,
    /// The summary (JSON) when succeeded.
    pub summary: Option<String>,
    /// Creation time (RFC 3339).
    pub created_at: String,
    /// Last change (RFC 3339).
    pub updated_at: String,
}

/// What a succeeded planning task produced, as stored in `task_results`.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskResult {
    /// The planned path document (`task::PathDocument` JSON: `contact_formations` labels,
    /// typed `principal_contacts` and the `path`), written and read back exactly.
    pub path: String,
    /// The contact state graph as JSON.
    pub graph: String,
    /// The contact state graph as Graphviz DOT.
    pub graph_dot: String,
}

/// One row of `models`.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelRow {
    /// Model id.
    pub id: String,
    /// The model's name.
    pub name: String,
    /// The model JSON as posted.
    pub spec: String,
    /// Creation time (RFC 3339).
    pub created_at: String,
}

/// One row of `executions`.
#[derive(Debug, Clone, PartialEq)]
pub struct ExecutionRow {
    /// Execution id.
    pub id: String,
    /// The task executed.
    pub task_id: String,
    /// `running`, `succeeded` or `failed`.
    pub status: String,
    /// Why it failed (text), if it did.
    pub error: Option<String>,
    /// The run summary (JSON), once finished.
    pub summary: Option<String>,
    /// RFC 3339, UTC.
    pub created_at: String,
    /// RFC 3339, UTC.
    pub updated_at: String,
}

/// What [`Store::recover`] found.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Recovery {
    /// Queued tasks (re-queued ones included), in creation order.
    pub requeued: Vec<String>,
    /// Tasks interrupted more often than allowed, with their interruption counts: still
    /// `running`, to be failed.
    pub given_up: Vec<(String, u32)>,
}

/// What a worker got from the shared queue ([`Store::claim`]).
#[derive(Debug, Clone, PartialEq)]
pub enum Claim {
    /// Nothing to do.
    Empty,
    /// The task is now `running` under this replica's lease.
    Task(String),
    /// The task's lease had expired once too often (its runs keep dying): it is now `failed`
    /// with the problem the caller gave; nothing to run.
    GaveUp(String),
}

/// What another replica (or this one) told every replica through the database.
#[derive(Debug, Clone)]
pub enum Notice {
    /// Task `id` was queued by another replica: its idle workers should claim it.
    Queued {
        /// The replica that queued it, when it said (`None`: a replica that did not).
        origin: Option<String>,
        /// The task.
        id: String,
    },
    /// Tasks may have been queued unheard (this replica's connection to the channels was
    /// made or came back): idle workers should look once.
    Missed,
    /// A task's status or progress changed on replica `origin`.
    Event {
        /// The replica that sent it ([`Store::replica`]).
        origin: String,
        /// The change.
        event: TaskEvent,
    },
}

/// A database error.
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    /// From SQLite.
    #[error("sqlite: {0}")]
    Sqlite(#[from] rusqlite::Error),
    /// From PostgreSQL.
    #[error("postgres: {0}")]
    Postgres(#[from] tokio_postgres::Error),
    /// No connection could be had from the pool.
    #[error("postgres pool: {0}")]
    Pool(#[from] deadpool_postgres::PoolError),
    /// The `--db` URL or the pool settings are not usable.
    #[error("postgres settings: {0}")]
    Settings(String),
    /// The backend's I/O runtime is gone (the store is being dropped).
    #[error("the database connection task stopped")]
    Closed,
}

/// The database: SQLite or PostgreSQL.
#[derive(Debug)]
pub struct Store {
    backend: Backend,
}

#[derive(Debug)]
enum Backend {
    Sqlite(sqlite::Sqlite),
    Postgres(Box<postgres::Postgres>),
}

/// Calls `$call` on the backend; SQLite's errors become [`StoreError::Sqlite`].
macro_rules! dispatch {
    ($self:ident, $b:ident => $call:expr) => {
        match &$self.backend {
            Backend::Sqlite($b) => Ok($call?),
            Backend::Postgres($b) => $call,
        }
    };
}

/// Whether `db` names a PostgreSQL database (`postgres://…` or `postgresql://…`) rather than
/// a SQLite file.
pub fn is_postgres_url(db: &Path) -> bool {
    db.to_str()
        .is_some_and(|s| s.starts_with("postgres://") || s.starts_with("postgresql://"))
}

impl Store {
    /// Opens the database `db`: a PostgreSQL URL ([`is_postgres_url`]), connected and
    /// migrated, or else a SQLite file, created when missing.
    pub fn open(db: &Path) -> Result<Self, StoreError> {
        let backend = match db.to_str().filter(|_| is_postgres_url(db)) {
            Some(url) => Backend::Postgres(Box::new(postgres::Postgres::connect(url)?)),
            None => Backend::Sqlite(sqlite::Sqlite::open(db)?),
        };
        Ok(Self { backend })
    }

    /// Whether several replicas share this database (PostgreSQL): then the queue, the
    /// leases and the events go through it ([`claim`](Self::claim), [`notices`](Self::notices)).
    pub fn is_shared(&self) -> bool {
        matches!(self.backend, Backend::Postgres(_))
    }

    /// This process's replica id (the worker id of its leases); `local` for SQLite.
    pub fn replica(&self) -> &str {
        match &self.backend {
            Backend::Sqlite(_) => "local",
            Backend::Postgres(p) => p.replica(),
        }
    }

    /// Inserts a new task with status `queued` and no kind (readers then tell it from the
    /// spec).
    pub fn insert_task(&self, id: &str, name: &str, spec: &str) -> Result<(), StoreError> {
        self.insert_task_kind(id, name, None, spec)
    }

    /// Inserts a new task with status `queued` and its form `kind` (`planning`,
    /// `explicit-path`).
    pub fn insert_task_kind(
        &self,
        id: &str,
        name: &str,
        kind: Option<&str>,
        spec: &str,
    ) -> Result<(), StoreError> {
        dispatch!(self, b => b.insert_task_kind(id, name, kind, spec))
    }

    /// The task `id`, if any.
    pub fn task(&self, id: &str) -> Result<Option<TaskRow>, StoreError> {
        dispatch!(self, b => b.task(id))
    }

    /// A page of tasks in creation order, and the total count.
    pub fn tasks(&self, offset: u64, limit: u64) -> Result<(Vec<TaskRow>, u64), StoreError> {
        dispatch!(self, b => b.tasks(offset, limit))
    }

    /// Number of tasks waiting for a worker.
    pub fn queued_count(&self) -> Result<u64, StoreError> {
        dispatch!(self, b => b.queued_count())
    }

    /// Sets the state of task `id` to `to` if it is currently in one of `from`; returns whether
    /// it did (the compare-and-set that keeps a cancel from being overwritten by a worker).
    /// On PostgreSQL a running task is finished (`to` succeeded or failed) only by the replica
    /// holding its lease.
    pub fn transition(
        &self,
        id: &str,
        from: &[TaskStatus],
        to: TaskStatus,
        progress: f64,
        error: Option<&str>,
        summary: Option<&str>,
    ) -> Result<bool, StoreError> {
        dispatch!(self, b => b.transition(id, from, to, progress, error, summary))
    }

    /// Sets the status of task `id` unconditionally (for tools and tests).
    pub fn set_status(&self, id: &str, status: TaskStatus) -> Result<bool, StoreError> {
        dispatch!(self, b => b.set_status(id, status))
    }

    /// Raises the progress of task `id` to `progress` while it is `running` (progress never
    /// goes back); returns whether it changed.
    pub fn set_progress(&self, id: &str, progress: f64) -> Result<bool, StoreError> {
        dispatch!(self, b => b.set_progress(id, progress))
    }

    /// Marks the running task `id` succeeded with its summary and, for a planning task, stores
    /// what it produced — in one transaction, so that a succeeded planning task always has its
    /// result. Returns whether the task was still running (else nothing is written: it was
    /// cancelled or deleted meanwhile, or on PostgreSQL its lease went to another replica).
    pub fn finish_succeeded(
        &self,
        id: &str,
        summary: &str,
        result: Option<&TaskResult>,
    ) -> Result<bool, StoreError> {
        dispatch!(self, b => b.finish_succeeded(id, summary, result))
    }

    /// The stored path of task `id` (JSON), if it has a result.
    pub fn result_path(&self, id: &str) -> Result<Option<String>, StoreError> {
        dispatch!(self, b => b.result_path(id))
    }

    /// The stored contact state graph of task `id`, as JSON or (`dot`) Graphviz DOT.
    pub fn result_graph(&self, id: &str, dot: bool) -> Result<Option<String>, StoreError> {
        dispatch!(self, b => b.result_graph(id, dot))
    }

    /// Deletes task `id` and its result; returns whether it existed.
    pub fn delete_task(&self, id: &str) -> Result<bool, StoreError> {
        dispatch!(self, b => b.delete_task(id))
    }

    /// Restart recovery (SQLite): every task left `running` was interrupted and goes back to
    /// `queued` unless interrupted more than `max_retries` times (see
    /// [`Sqlite::recover`](sqlite::Sqlite::recover)). On PostgreSQL other replicas may be
    /// running those tasks: nothing is taken back here, an expired lease is re-claimed by
    /// [`claim`](Self::claim) instead, so this finds nothing.
    pub fn recover(&self, max_retries: u32) -> Result<Recovery, StoreError> {
        match &self.backend {
            Backend::Sqlite(b) => Ok(b.recover(max_retries)?),
            Backend::Postgres(_) => Ok(Recovery::default()),
        }
    }

    /// Graceful shutdown: hands this process's running tasks back to the queue at once,
    /// without counting an interruption (the run was stopped, not killed by the task) and
    /// keeping its attempt count; returns their ids in creation order. On PostgreSQL only the
    /// tasks under this replica's lease, which it gives up, and every replica is told (the
    /// queue's `NOTIFY` wakes their idle workers; each task's `queued` event reaches their
    /// event streams), so another one takes them over without waiting for the lease to
    /// expire. On SQLite every running task (one process owns the file). The caller stops
    /// its workers first.
    pub fn release(&self) -> Result<Vec<String>, StoreError> {
        dispatch!(self, b => b.release())
    }

    /// How many times task `id` was interrupted (see [`recover`](Self::recover)).
    pub fn interruptions(&self, id: &str) -> Result<Option<u32>, StoreError> {
        dispatch!(self, b => b.interruptions(id))
    }

    /// Takes the oldest claimable task of the shared queue (PostgreSQL): a queued one, or a
    /// running one whose lease expired (its replica died), whose interruption count goes up —
    /// past `max_retries` it is failed with `give_up(interruptions)` as its problem instead.
    /// The claim holds for `lease`; [`heartbeat`](Self::heartbeat) extends it. SQLite has no
    /// shared queue: always [`Claim::Empty`].
    pub fn claim(
        &self,
        lease: std::time::Duration,
        max_retries: u32,
        give_up: &(dyn Fn(u32) -> String + Sync),
    ) -> Result<Claim, StoreError> {
        match &self.backend {
            Backend::Sqlite(_) => Ok(Claim::Empty),
            Backend::Postgres(p) => p.claim(lease, max_retries, give_up),
        }
    }

    /// Extends this replica's lease of the running task `id` by `lease`; `false` when the
    /// task is no longer running under it (cancelled, deleted, or taken over), so the worker
    /// should stop. SQLite: always `true` while the task runs.
    pub fn heartbeat(&self, id: &str, lease: std::time::Duration) -> Result<bool, StoreError> {
        match &self.backend {
            Backend::Sqlite(b) => Ok(b.task(id)?.is_some_and(|t| t.status == TaskStatus::Running)),
            Backend::Postgres(p) => p.heartbeat(id, lease),
        }
    }

    /// Tells every replica about `event` (PostgreSQL `NOTIFY`, sent in order, without
    /// waiting); nothing on SQLite.
    pub fn publish(&self, event: &TaskEvent) {
        if let Backend::Postgres(p) = &self.backend {
            p.publish(event);
        }
    }

    /// The notices of the other replicas (PostgreSQL `LISTEN`), once; `None` on SQLite or
    /// when already taken.
    pub fn notices(&self) -> Option<tokio::sync::mpsc::UnboundedReceiver<Notice>> {
        match &self.backend {
            Backend::Sqlite(_) => None,
            Backend::Postgres(p) => p.notices(),
        }
    }

    /// Inserts a model.
    pub fn insert_model(&self, id: &str, name: &str, spec: &str) -> Result<(), StoreError> {
        dispatch!(self, b => b.insert_model(id, name, spec))
    }

    /// The model `id`, if any.
    pub fn model(&self, id: &str) -> Result<Option<ModelRow>, StoreError> {
        dispatch!(self, b => b.model(id))
    }

    /// Inserts a new execution of `task_id` with status `running`.
    pub fn insert_execution(&self, id: &str, task_id: &str) -> Result<(), StoreError> {
        dispatch!(self, b => b.insert_execution(id, task_id))
    }

    /// The execution `id`, if any.
    pub fn execution(&self, id: &str) -> Result<Option<ExecutionRow>, StoreError> {
        dispatch!(self, b => b.execution(id))
    }

    /// Finishes execution `id` with `status` and its summary or error; returns whether it existed.
    pub fn finish_execution(
        &self,
        id: &str,
        status: &str,
        error: Option<&str>,
        summary: Option<&str>,
    ) -> Result<bool, StoreError> {
        dispatch!(self, b => b.finish_execution(id, status, error, summary))
    }

    /// Marks `abandoned` every running execution that has sent nothing (no telemetry, no
    /// finish) for `timeout`; returns their ids.
    pub fn abandon_silent_executions(
        &self,
        timeout: std::time::Duration,
    ) -> Result<Vec<String>, StoreError> {
        dispatch!(self, b => b.abandon_silent_executions(timeout))
    }

    /// Appends telemetry records `(tick, JSON)` to execution `id` in one transaction (a tick
    /// sent twice replaces the earlier record, so a resent batch is harmless).
    pub fn insert_telemetry(&self, id: &str, records: &[(u64, String)]) -> Result<(), StoreError> {
        dispatch!(self, b => b.insert_telemetry(id, records))
    }

    /// The telemetry records of execution `id` in tick order.
    pub fn telemetry(&self, id: &str) -> Result<Vec<String>, StoreError> {
        dispatch!(self, b => b.telemetry(id))
    }

    /// Records a replan of execution `execution` that created task `row.task_id`, after the
    /// execution's earlier ones, if the execution is still running; returns whether it was
    /// (a replan of a finished execution is not recorded).
    pub fn insert_replan(&self, execution: &str, row: &ReplanRow) -> Result<bool, StoreError> {
        dispatch!(self, b => b.insert_replan(execution, row))
    }

    /// The replans of execution `execution`, oldest first.
    pub fn replans(&self, execution: &str) -> Result<Vec<ReplanRow>, StoreError> {
        dispatch!(self, b => b.replans(execution))
    }
}
