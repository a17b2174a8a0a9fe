//! The embedded backend (SQLite through rusqlite, bundled): one process, one file.
//!
//! Schema (created on open, `PRAGMA user_version = 1`):
//!
//! ```sql
//! tasks (id TEXT PRIMARY KEY, name TEXT, spec TEXT,      -- the task JSON as posted
//!        status TEXT,                                     -- queued|running|succeeded|failed|cancelled
//!        progress REAL, error TEXT,                       -- problem+json when failed
//!        summary TEXT,                                    -- summary JSON when succeeded
//!        created_at TEXT, updated_at TEXT,                -- RFC 3339, UTC
//!        kind TEXT)                                       -- planning|explicit-path (NULL: older rows)
//! models (id TEXT PRIMARY KEY, name TEXT, spec TEXT, created_at TEXT)
//! executions (id TEXT PRIMARY KEY, task_id TEXT,          -- a run of the executor on a task
//!        status TEXT,                                     -- running|succeeded|failed
//!        error TEXT, summary TEXT,                        -- set when the executor finishes
//!        created_at TEXT, updated_at TEXT)
//! telemetry (execution_id TEXT, tick INTEGER, record TEXT, -- one JSON record per control tick
//!        PRIMARY KEY (execution_id, tick))
//! replans (execution_id TEXT, seq INTEGER, task_id TEXT, -- the replans of an execution
//!        t REAL, reason TEXT, from_cf TEXT, created_at TEXT, PRIMARY KEY (execution_id, seq))
//! task_results (task_id TEXT PRIMARY KEY,                 -- what a succeeded planning task produced
//!        path TEXT,                                       -- the path document (task::PathDocument) JSON
//!        graph TEXT, graph_dot TEXT)                      -- the contact state graph, JSON and DOT
//! ```
//!
//! A separate migration step adds `tasks.interruptions INTEGER NOT NULL DEFAULT 0` to a
//! database without it: the number of runs of the task that were cut short because the
//! process stopped or died while it ran (see [`Sqlite::recover`]).
//!
//! Setpoints are not stored: they regenerate deterministically from `spec` (explicit-path
//! tasks) or from the stored path (planning tasks), never by planning again. Every statement
//! is short; the connection sits behind a mutex.

use std::path::Path;
use std::sync::Mutex;

use rusqlite::{Connection, OptionalExtension, params};

use super::{ExecutionRow, ModelRow, Recovery, TaskResult, TaskRow, TaskStatus, parse_status};

/// This backend's error.
pub type StoreError = rusqlite::Error;

/// The SQLite database.
#[derive(Debug)]
pub struct Sqlite {
    conn: Mutex<Connection>,
}

pub(super) const NOW: &str = "strftime('%Y-%m-%dT%H:%M:%fZ','now')";

impl Sqlite {
    /// Opens (creating when missing) the database file at `path`.
    pub fn open(path: &Path) -> Result<Self, StoreError> {
        let conn = Connection::open(path)?;
        conn.busy_timeout(std::time::Duration::from_secs(5))?;
        conn.execute_batch(
            "PRAGMA journal_mode = WAL;
             PRAGMA synchronous = NORMAL;
             CREATE TABLE IF NOT EXISTS tasks (
                 id TEXT PRIMARY KEY,
                 name TEXT NOT NULL,
                 spec TEXT NOT NULL,
                 status TEXT NOT NULL,
                 progress REAL NOT NULL DEFAULT 0,
                 error TEXT,
                 summary TEXT,
                 created_at TEXT NOT NULL,
                 updated_at TEXT NOT NULL);
             CREATE INDEX IF NOT EXISTS tasks_status ON tasks(status);
             CREATE TABLE IF NOT EXISTS models (
                 id TEXT PRIMARY KEY,
                 name TEXT NOT NULL,
                 spec TEXT NOT NULL,
                 created_at TEXT NOT NULL);
             PRAGMA user_version = 1;",
        )?;
        conn.execute_batch(
            "CREATE TABLE IF NOT EXISTS executions (
                 id TEXT PRIMARY KEY,
                 task_id TEXT NOT NULL,
                 status TEXT NOT NULL,
                 error TEXT,
                 summary TEXT,
                 created_at TEXT NOT NULL,
                 updated_at TEXT NOT NULL);
             CREATE TABLE IF NOT EXISTS telemetry (
                 execution_id TEXT NOT NULL,
                 tick INTEGER NOT NULL,
                 record TEXT NOT NULL,
                 PRIMARY KEY (execution_id, tick));
             CREATE TABLE IF NOT EXISTS task_results (
                 task_id TEXT PRIMARY KEY,
                 path TEXT NOT NULL,
                 graph TEXT NOT NULL,
                 graph_dot TEXT NOT NULL);",
        )?;
        super::replans::create_table(&conn)?;
        add_kind_column(&conn)?;
        migrate_interruptions(&conn)?;
        Ok(Self {
            conn: Mutex::new(conn),
        })
    }

    pub(super) fn conn(&self) -> std::sync::MutexGuard<'_, Connection> {
        // A panic while holding the lock leaves the connection usable: SQLite is transactional.
        self.conn.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Inserts a new task with status `queued` and no kind (readers then tell it from the
    /// spec).
    #[cfg(test)]
    fn insert_task(&self, id: &str, name: &str, spec: &str) -> Result<(), StoreError> {
        self.insert_task_kind(id, name, None, spec)
    }

    /// Number of tasks waiting for a worker.
    pub fn queued_count(&self) -> Result<u64, StoreError> {
        let n: i64 = self.conn().query_row(
            "SELECT COUNT(*) FROM tasks WHERE status = 'queued'",
            [],
            |r| r.get(0),
        )?;
        Ok(u64::try_from(n).unwrap_or(0))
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
        self.conn().execute(
            &format!(
                "INSERT INTO tasks (id, name, spec, kind, status, progress, created_at, updated_at)
                 VALUES (?1, ?2, ?3, ?4, 'queued', 0, {NOW}, {NOW})"
            ),
            params![id, name, spec, kind],
        )?;
        Ok(())
    }

    /// The task `id`, if any.
    pub fn task(&self, id: &str) -> Result<Option<TaskRow>, StoreError> {
        self.conn()
            .query_row(
                "SELECT id, name, spec, status, progress, error, summary, created_at, updated_at, kind
                 FROM tasks WHERE id = ?1",
                params![id],
                task_row,
            )
            .optional()
    }

    /// A page of tasks in creation order, and the total count.
    pub fn tasks(&self, offset: u64, limit: u64) -> Result<(Vec<TaskRow>, u64), StoreError> {
        let conn = self.conn();
        let total: i64 = conn.query_row("SELECT COUNT(*) FROM tasks", [], |r| r.get(0))?;
        let mut stmt = conn.prepare(
            "SELECT id, name, spec, status, progress, error, summary, created_at, updated_at, kind
             FROM tasks ORDER BY rowid LIMIT ?1 OFFSET ?2",
        )?;
        let rows = stmt
            .query_map(
                params![
                    i64::try_from(limit).unwrap_or(i64::MAX),
                    i64::try_from(offset).unwrap_or(i64::MAX)
                ],
                task_row,
            )?
            .collect::<Result<Vec<_>, _>>()?;
        Ok((rows, u64::try_from(total).unwrap_or(0)))
    }

    /// Sets the state of task `id` to `to` if it is currently in one of `from`; returns whether
    /// it did (the compare-and-set that keeps a cancel from being overwritten by a worker).
    pub fn transition(
        &self,
        id: &str,
        from: &[TaskStatus],
        to: TaskStatus,
        progress: f64,
        error: Option<&str>,
        summary: Option<&str>,
    ) -> Result<bool, StoreError> {
        let from: Vec<&str> = from.iter().map(|s| s.as_str()).collect();
        let list = from
            .iter()
            .map(|s| format!("'{s}'"))
            .collect::<Vec<_>>()
            .join(",");
        let n = self.conn().execute(
            &format!(
                "UPDATE tasks SET status = ?2, progress = ?3, error = ?4, summary = ?5,
                 updated_at = {NOW} WHERE id = ?1 AND status IN ({list})"
            ),
            params![id, to.as_str(), progress, error, summary],
        )?;
        Ok(n == 1)
    }

    /// Sets the status of task `id` unconditionally (for tools and tests).
    pub fn set_status(&self, id: &str, status: TaskStatus) -> Result<bool, StoreError> {
        let n = self.conn().execute(
            &format!("UPDATE tasks SET status = ?2, updated_at = {NOW} WHERE id = ?1"),
            params![id, status.as_str()],
        )?;
        Ok(n == 1)
    }

    /// Raises the progress of task `id` to `progress` while it is `running` (progress never
    /// goes back); returns whether it changed.
    pub fn set_progress(&self, id: &str, progress: f64) -> Result<bool, StoreError> {
        let n = self.conn().execute(
            &format!(
                "UPDATE tasks SET progress = ?2, updated_at = {NOW}
                 WHERE id = ?1 AND status = 'running' AND progress < ?2"
            ),
            params![id, progress],
        )?;
        Ok(n == 1)
    }

    /// Marks the running task `id` succeeded with its summary and, for a planning task, stores
    /// what it produced — in one transaction, so that a succeeded planning task always has its
    /// result. Returns whether the task was still running (else nothing is written: it was
    /// cancelled or deleted meanwhile).
    pub fn finish_succeeded(
        &self,
        id: &str,
        summary: &str,
        result: Option<&TaskResult>,
    ) -> Result<bool, StoreError> {
        let mut conn = self.conn();
        let tx = conn.transaction()?;
        let n = tx.execute(
            &format!(
                "UPDATE tasks SET status = 'succeeded', progress = 1, error = NULL, summary = ?2,
                 updated_at = {NOW} WHERE id = ?1 AND status = 'running'"
            ),
            params![id, summary],
        )?;
        if n != 1 {
            return Ok(false); // the transaction rolls back on drop
        }
        if let Some(r) = result {
            tx.execute(
                "INSERT OR REPLACE INTO task_results (task_id, path, graph, graph_dot)
                 VALUES (?1, ?2, ?3, ?4)",
                params![id, r.path, r.graph, r.graph_dot],
            )?;
        }
        tx.commit()?;
        Ok(true)
    }

    /// The stored path of task `id` (JSON), if it has a result.
    pub fn result_path(&self, id: &str) -> Result<Option<String>, StoreError> {
        self.conn()
            .query_row(
                "SELECT path FROM task_results WHERE task_id = ?1",
                params![id],
                |r| r.get(0),
            )
            .optional()
    }

    /// The stored contact state graph of task `id`, as JSON or (`dot`) Graphviz DOT.
    pub fn result_graph(&self, id: &str, dot: bool) -> Result<Option<String>, StoreError> {
        let column = if dot { "graph_dot" } else { "graph" };
        self.conn()
            .query_row(
                &format!("SELECT {column} FROM task_results WHERE task_id = ?1"),
                params![id],
                |r| r.get(0),
            )
            .optional()
    }

    /// Deletes task `id` and its result; returns whether it existed.
    pub fn delete_task(&self, id: &str) -> Result<bool, StoreError> {
        let mut conn = self.conn();
        let tx = conn.transaction()?;
        tx.execute("DELETE FROM task_results WHERE task_id = ?1", params![id])?;
        let n = tx.execute("DELETE FROM tasks WHERE id = ?1", params![id])?;
        tx.commit()?;
        Ok(n == 1)
    }

    /// Restart recovery. Every task left `running` was interrupted: its interruption count
    /// goes up by one; it goes back to `queued` (its work is lost but deterministic, so it is
    /// simply done again) unless it has now been interrupted more than `max_retries` times —
    /// a task that kills the process every time must not keep the server from coming up — in
    /// which case it stays `running` and is listed in [`Recovery::given_up`] for the caller to
    /// fail. Returns those and the ids of all queued tasks in creation order, to be re-queued.
    pub fn recover(&self, max_retries: u32) -> Result<Recovery, StoreError> {
        let mut conn = self.conn();
        let tx = conn.transaction()?;
        tx.execute(
            "UPDATE tasks SET interruptions = interruptions + 1 WHERE status = 'running'",
            [],
        )?;
        let given_up = {
            let mut stmt = tx.prepare(
                "SELECT id, interruptions FROM tasks
                 WHERE status = 'running' AND interruptions > ?1 ORDER BY rowid",
            )?;
            stmt.query_map(params![max_retries], |r| Ok((r.get(0)?, r.get(1)?)))?
                .collect::<Result<Vec<(String, u32)>, _>>()?
        };
        let n = tx.execute(
            &format!(
                "UPDATE tasks SET status = 'queued', progress = 0, updated_at = {NOW}
                 WHERE status = 'running' AND interruptions <= ?1"
            ),
            params![max_retries],
        )?;
        if n > 0 {
            tracing::warn!(
                count = n,
                "re-queued tasks that were running when the server stopped"
            );
        }
        let requeued = {
            let mut stmt =
                tx.prepare("SELECT id FROM tasks WHERE status = 'queued' ORDER BY rowid")?;
            stmt.query_map([], |r| r.get(0))?
                .collect::<Result<Vec<String>, _>>()?
        };
        tx.commit()?;
        Ok(Recovery { requeued, given_up })
    }

    /// How many times task `id` was interrupted (see [`recover`](Self::recover)).
    pub fn interruptions(&self, id: &str) -> Result<Option<u32>, StoreError> {
        self.conn()
            .query_row(
                "SELECT interruptions FROM tasks WHERE id = ?1",
                params![id],
                |r| r.get(0),
            )
            .optional()
    }

    /// Inserts a model.
    pub fn insert_model(&self, id: &str, name: &str, spec: &str) -> Result<(), StoreError> {
        self.conn().execute(
            &format!("INSERT INTO models (id, name, spec, created_at) VALUES (?1, ?2, ?3, {NOW})"),
            params![id, name, spec],
        )?;
        Ok(())
    }

    /// The model `id`, if any.
    pub fn model(&self, id: &str) -> Result<Option<ModelRow>, StoreError> {
        self.conn()
            .query_row(
                "SELECT id, name, spec, created_at FROM models WHERE id = ?1",
                params![id],
                |r| {
                    Ok(ModelRow {
                        id: r.get(0)?,
                        name: r.get(1)?,
                        spec: r.get(2)?,
                        created_at: r.get(3)?,
                    })
                },
            )
            .optional()
    }
}

/// The migration step that adds the interruption counter to a database without it.
fn migrate_interruptions(conn: &Connection) -> Result<(), StoreError> {
    let present: i64 = conn.query_row(
        "SELECT COUNT(*) FROM pragma_table_info('tasks') WHERE name = 'interruptions'",
        [],
        |r| r.get(0),
    )?;
    if present == 0 {
        conn.execute_batch(
            "ALTER TABLE tasks ADD COLUMN interruptions INTEGER NOT NULL DEFAULT 0;",
        )?;
    }
    Ok(())
}

impl Sqlite {
    /// Inserts a new execution of `task_id` with status `running`.
    pub fn insert_execution(&self, id: &str, task_id: &str) -> Result<(), StoreError> {
        self.conn().execute(
            &format!(
                "INSERT INTO executions (id, task_id, status, created_at, updated_at)
                 VALUES (?1, ?2, 'running', {NOW}, {NOW})"
            ),
            params![id, task_id],
        )?;
        Ok(())
    }

    /// The execution `id`, if any.
    pub fn execution(&self, id: &str) -> Result<Option<ExecutionRow>, StoreError> {
        self.conn()
            .query_row(
                "SELECT id, task_id, status, error, summary, created_at, updated_at
                 FROM executions WHERE id = ?1",
                params![id],
                |r| {
                    Ok(ExecutionRow {
                        id: r.get(0)?,
                        task_id: r.get(1)?,
                        status: r.get(2)?,
                        error: r.get(3)?,
                        summary: r.get(4)?,
                        created_at: r.get(5)?,
                        updated_at: r.get(6)?,
                    })
                },
            )
            .optional()
    }

    /// Finishes execution `id` with `status` and its summary or error; returns whether it existed.
    pub fn finish_execution(
        &self,
        id: &str,
        status: &str,
        error: Option<&str>,
        summary: Option<&str>,
    ) -> Result<bool, StoreError> {
        let n = self.conn().execute(
            &format!(
                "UPDATE executions SET status = ?2, error = ?3, summary = ?4, updated_at = {NOW}
                 WHERE id = ?1"
            ),
            params![id, status, error, summary],
        )?;
        Ok(n == 1)
    }

    /// Marks `abandoned` every running execution that has sent nothing (no telemetry, no
    /// finish) for `timeout`; returns their ids.
    pub fn abandon_silent_executions(
        &self,
        timeout: std::time::Duration,
    ) -> Result<Vec<String>, StoreError> {
        let secs = timeout.as_secs_f64();
        let mut conn = self.conn();
        let tx = conn.transaction()?;
        let cutoff = format!("strftime('%Y-%m-%dT%H:%M:%fZ', 'now', '-{secs:.3} seconds')");
        let ids = {
            let mut stmt = tx.prepare(&format!(
                "SELECT id FROM executions WHERE status = 'running' AND updated_at < {cutoff}
                 ORDER BY rowid"
            ))?;
            stmt.query_map([], |r| r.get::<_, String>(0))?
                .collect::<Result<Vec<_>, _>>()?
        };
        for id in &ids {
            tx.execute(
                &format!(
                    "UPDATE executions SET status = 'abandoned', updated_at = {NOW},
                     error = ?2 WHERE id = ?1 AND status = 'running'"
                ),
                params![
                    id,
                    format!(
                        "the executor sent nothing for {secs} s (the server's execution timeout)"
                    )
                ],
            )?;
        }
        tx.commit()?;
        Ok(ids)
    }

    /// Appends telemetry records `(tick, JSON)` to execution `id` in one transaction (a tick
    /// sent twice replaces the earlier record, so a resent batch is harmless).
    pub fn insert_telemetry(&self, id: &str, records: &[(u64, String)]) -> Result<(), StoreError> {
        let mut conn = self.conn();
        let tx = conn.transaction()?;
        {
            let mut stmt = tx.prepare_cached(
                "INSERT OR REPLACE INTO telemetry (execution_id, tick, record) VALUES (?1, ?2, ?3)",
            )?;
            for (tick, record) in records {
                stmt.execute(params![
                    id,
                    i64::try_from(*tick).unwrap_or(i64::MAX),
                    record
                ])?;
            }
        }
        // Telemetry is the executor's sign of life (see `abandon_silent_executions`).
        tx.execute(
            &format!(
                "UPDATE executions SET updated_at = {NOW} WHERE id = ?1 AND status = 'running'"
            ),
            params![id],
        )?;
        tx.commit()?;
        Ok(())
    }

    /// The telemetry records of execution `id` in tick order.
    pub fn telemetry(&self, id: &str) -> Result<Vec<String>, StoreError> {
        let conn = self.conn();
        let mut stmt =
            conn.prepare("SELECT record FROM telemetry WHERE execution_id = ?1 ORDER BY tick")?;
        let rows = stmt
            .query_map(params![id], |r| r.get(0))?
            .collect::<Result<Vec<String>, _>>()?;
        Ok(rows)
    }
}

/// Migration: the `kind` column of `tasks` (the task's form), added to databases made before
/// it existed (their rows keep `NULL`).
fn add_kind_column(conn: &Connection) -> Result<(), StoreError> {
    let has_kind = conn
        .prepare("SELECT 1 FROM pragma_table_info('tasks') WHERE name = 'kind'")?
        .exists([])?;
    if !has_kind {
        conn.execute_batch("ALTER TABLE tasks ADD COLUMN kind TEXT;")?;
    }
    Ok(())
}

fn task_row(r: &rusqlite::Row<'_>) -> rusqlite::Result<TaskRow> {
    Ok(TaskRow {
        id: r.get(0)?,
        name: r.get(1)?,
        spec: r.get(2)?,
        status: parse_status(&r.get::<_, String>(3)?),
        progress: r.get(4)?,
        error: r.get(5)?,
        summary: r.get(6)?,
        created_at: r.get(7)?,
        updated_at: r.get(8)?,
        kind: r.get(9)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A temporary database, removed on drop.
    struct TempDb(std::path::PathBuf);

    impl Drop for TempDb {
        fn drop(&mut self) {
            for suffix in ["", "-wal", "-shm"] {
                let _ = std::fs::remove_file(format!("{}{suffix}", self.0.display()));
            }
        }
    }

    #[test]
    fn an_interrupted_task_is_requeued_max_retries_times_then_given_up() {
        let db = TempDb(
            std::env::temp_dir().join(format!("cfplan-store-recover-{}.db", std::process::id())),
        );
        let store = Sqlite::open(&db.0).unwrap();
        store.insert_task("t1", "n", "{}").unwrap();
        store.insert_task("t2", "n", "{}").unwrap();
        for interruption in 1..=4 {
            store.set_status("t1", TaskStatus::Running).unwrap();
            let r = store.recover(3).unwrap();
            assert_eq!(store.interruptions("t1").unwrap(), Some(interruption));
            if interruption <= 3 {
                assert_eq!(r.requeued, ["t1", "t2"], "interruption {interruption}");
                assert!(r.given_up.is_empty());
            } else {
                assert_eq!(r.requeued, ["t2"]);
                assert_eq!(r.given_up, [("t1".to_owned(), 4)]);
                assert_eq!(
                    store.task("t1").unwrap().unwrap().status,
                    TaskStatus::Running
                );
            }
        }
        // A queued task that was never interrupted keeps its count.
        assert_eq!(store.interruptions("t2").unwrap(), Some(0));
    }

    #[test]
    fn the_interruption_column_is_added_to_an_older_database() {
        let db = TempDb(
            std::env::temp_dir().join(format!("cfplan-store-migrate-{}.db", std::process::id())),
        );
        {
            let conn = Connection::open(&db.0).unwrap();
            conn.execute_batch(
                "CREATE TABLE tasks (id TEXT PRIMARY KEY, name TEXT NOT NULL, spec TEXT NOT NULL,
                 status TEXT NOT NULL, progress REAL NOT NULL DEFAULT 0, error TEXT, summary TEXT,
                 created_at TEXT NOT NULL, updated_at TEXT NOT NULL);
                 INSERT INTO tasks VALUES ('t1', 'n', '{}', 'running', 0, NULL, NULL, 'x', 'x');",
            )
            .unwrap();
        }
        let store = Sqlite::open(&db.0).unwrap();
        assert_eq!(store.interruptions("t1").unwrap(), Some(0));
        assert_eq!(store.recover(3).unwrap().requeued, ["t1"]);
    }
}
