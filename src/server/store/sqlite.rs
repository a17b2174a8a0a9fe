//! The embedded backend (SQLite through rusqlite, bundled): one process, one file.
//!
//! Schema: versioned migrations (`sqlite/migrations/NNNN_*.sql`, numbered as PostgreSQL's,
//! recorded in `schema_version`; see [`migrate`]), applied on open. Schema 1 holds `tasks`
//! (with `kind` and `interruptions`: the number of runs of the task cut short because the
//! process died while it ran, see [`Sqlite::recover`]), `models`, `executions`, `telemetry`,
//! `replans` and `task_results`. A database file from before the versioned migrations opens
//! and is brought to schema 1.
//!
//! Setpoints are not stored: they regenerate deterministically from `spec` (explicit-path
//! tasks) or from the stored path (planning tasks), never by planning again. Every statement
//! is short; the connection sits behind a mutex.

use std::path::Path;
use std::sync::Mutex;

use rusqlite::{Connection, OptionalExtension, params};

mod migrate;

use super::rows::{self, Dialect::Sqlite as SQLITE};
use super::{ExecutionRow, ModelRow, Recovery, TaskResult, TaskRow, TaskStatus};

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
        let mut conn = Connection::open(path)?;
        conn.busy_timeout(std::time::Duration::from_secs(5))?;
        conn.execute_batch(
            "PRAGMA journal_mode = WAL;
             PRAGMA synchronous = NORMAL;",
        )?;
        migrate::migrate(&mut conn)?;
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
                &format!(
                    "SELECT {} FROM tasks WHERE id = ?1",
                    rows::select(rows::TASK, SQLITE)
                ),
                params![id],
                |r| rows::task(r),
            )
            .optional()
    }

    /// A page of tasks in creation order, and the total count.
    pub fn tasks(&self, offset: u64, limit: u64) -> Result<(Vec<TaskRow>, u64), StoreError> {
        let conn = self.conn();
        let total: i64 = conn.query_row("SELECT COUNT(*) FROM tasks", [], |r| r.get(0))?;
        let mut stmt = conn.prepare(&format!(
            "SELECT {} FROM tasks ORDER BY rowid LIMIT ?1 OFFSET ?2",
            rows::select(rows::TASK, SQLITE)
        ))?;
        let rows = stmt
            .query_map(
                params![
                    i64::try_from(limit).unwrap_or(i64::MAX),
                    i64::try_from(offset).unwrap_or(i64::MAX)
                ],
                |r| rows::task(r),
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

    /// Graceful shutdown: every running task goes back to `queued` (progress 0), its
    /// interruption count unchanged; returns their ids in creation order.
    pub fn release(&self) -> Result<Vec<String>, StoreError> {
        let mut conn = self.conn();
        let tx = conn.transaction()?;
        let ids = {
            let mut stmt =
                tx.prepare("SELECT id FROM tasks WHERE status = 'running' ORDER BY rowid")?;
            stmt.query_map([], |r| r.get(0))?
                .collect::<Result<Vec<String>, _>>()?
        };
        tx.execute(
            &format!(
                "UPDATE tasks SET status = 'queued', progress = 0, updated_at = {NOW}
                 WHERE status = 'running'"
            ),
            [],
        )?;
        tx.commit()?;
        Ok(ids)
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
                &format!(
                    "SELECT {} FROM models WHERE id = ?1",
                    rows::select(rows::MODEL, SQLITE)
                ),
                params![id],
                |r| rows::model(r),
            )
            .optional()
    }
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
                &format!(
                    "SELECT {} FROM executions WHERE id = ?1",
                    rows::select(rows::EXECUTION, SQLITE)
                ),
                params![id],
                |r| rows::execution(r),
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

    /// The versions recorded in `schema_version`.
    fn versions(store: &Sqlite) -> Vec<i32> {
        let conn = store.conn();
        let mut stmt = conn
            .prepare("SELECT version FROM schema_version ORDER BY version")
            .unwrap();
        stmt.query_map([], |r| r.get(0))
            .unwrap()
            .collect::<Result<_, _>>()
            .unwrap()
    }

    /// Every table's columns, in order, and every index's name (not SQLite's own).
    fn layout(store: &Sqlite) -> Vec<String> {
        let conn = store.conn();
        let mut stmt = conn
            .prepare(
                "SELECT m.type || ' ' || m.name || ' ' || COALESCE(p.name, '') || ' '
                     || COALESCE(p.type, '') || ' ' || COALESCE(p.\"notnull\", '') || ' '
                     || COALESCE(p.pk, '')
                 FROM sqlite_master m LEFT JOIN pragma_table_info(m.name) p
                     ON m.type = 'table'
                 WHERE m.name NOT LIKE 'sqlite_%'
                 ORDER BY m.type, m.name, p.cid",
            )
            .unwrap();
        stmt.query_map([], |r| r.get(0))
            .unwrap()
            .collect::<Result<_, _>>()
            .unwrap()
    }

    /// A database of `sql` (an older layout) in a fresh file.
    fn legacy(name: &str, sql: &str) -> TempDb {
        let db = TempDb(
            std::env::temp_dir().join(format!("cfplan-store-{name}-{}.db", std::process::id())),
        );
        let conn = Connection::open(&db.0).unwrap();
        conn.execute_batch(sql).unwrap();
        db
    }

    /// The oldest layout (before executions, results, replans, `kind` and `interruptions`).
    const OLDEST: &str = "
        CREATE TABLE tasks (id TEXT PRIMARY KEY, name TEXT NOT NULL, spec TEXT NOT NULL,
            status TEXT NOT NULL, progress REAL NOT NULL DEFAULT 0, error TEXT, summary TEXT,
            created_at TEXT NOT NULL, updated_at TEXT NOT NULL);
        CREATE INDEX tasks_status ON tasks(status);
        CREATE TABLE models (id TEXT PRIMARY KEY, name TEXT NOT NULL, spec TEXT NOT NULL,
            created_at TEXT NOT NULL);
        PRAGMA user_version = 1;
        INSERT INTO tasks VALUES ('t1', 'n', '{}', 'running', 0.5, NULL, NULL, 'x', 'x');
        INSERT INTO tasks VALUES ('t2', 'm', '{\"a\":1}', 'succeeded', 1, NULL, '{}', 'x', 'y');
        INSERT INTO models VALUES ('m1', 'cube', '{}', 'z');";

    #[test]
    fn a_database_of_the_oldest_layout_opens_at_schema_1_with_its_rows() {
        let db = legacy("oldest", OLDEST);
        let store = Sqlite::open(&db.0).unwrap();
        assert_eq!(versions(&store), [1]);
        let t2 = store.task("t2").unwrap().unwrap();
        assert_eq!(
            (
                t2.name.as_str(),
                t2.spec.as_str(),
                t2.status,
                t2.kind.as_deref()
            ),
            ("m", "{\"a\":1}", TaskStatus::Succeeded, None)
        );
        assert_eq!(t2.summary.as_deref(), Some("{}"));
        assert_eq!(store.model("m1").unwrap().unwrap().name, "cube");
        assert_eq!(store.interruptions("t1").unwrap(), Some(0));
        assert_eq!(store.recover(3).unwrap().requeued, ["t1"]);
        // The tables added since work.
        store.insert_execution("e1", "t2").unwrap();
        let replan = super::super::ReplanRow {
            task_id: "t1".into(),
            t: 0.5,
            reason: "deviation".into(),
            from_cf: "cf".into(),
            created_at: String::new(),
        };
        assert!(store.insert_replan("e1", &replan).unwrap());
        store.insert_telemetry("e1", &[(0, "{}".into())]).unwrap();
        assert_eq!(store.telemetry("e1").unwrap(), ["{}"]);
        // Migrated to the very layout a new file gets.
        let fresh = TempDb(
            std::env::temp_dir().join(format!("cfplan-store-fresh-{}.db", std::process::id())),
        );
        assert_eq!(layout(&store), layout(&Sqlite::open(&fresh.0).unwrap()));
        // Opened again: nothing more to apply, the rows still there.
        drop(store);
        let store = Sqlite::open(&db.0).unwrap();
        assert_eq!(versions(&store), [1]);
        assert_eq!(store.task("t2").unwrap().unwrap(), t2);
    }

    #[test]
    fn a_database_of_a_later_unversioned_layout_keeps_its_kinds() {
        // The layout after `kind`, before `interruptions` (and without `replans`).
        let db = legacy(
            "kind",
            &format!(
                "{OLDEST}
                 ALTER TABLE tasks ADD COLUMN kind TEXT;
                 UPDATE tasks SET kind = 'planning' WHERE id = 't2';
                 CREATE TABLE executions (id TEXT PRIMARY KEY, task_id TEXT NOT NULL,
                     status TEXT NOT NULL, error TEXT, summary TEXT, created_at TEXT NOT NULL,
                     updated_at TEXT NOT NULL);
                 CREATE TABLE task_results (task_id TEXT PRIMARY KEY, path TEXT NOT NULL,
                     graph TEXT NOT NULL, graph_dot TEXT NOT NULL);
                 INSERT INTO task_results VALUES ('t2', 'p', 'g', 'd');"
            ),
        );
        let store = Sqlite::open(&db.0).unwrap();
        assert_eq!(versions(&store), [1]);
        assert_eq!(
            store.task("t2").unwrap().unwrap().kind.as_deref(),
            Some("planning")
        );
        assert_eq!(store.task("t1").unwrap().unwrap().kind, None);
        assert_eq!(store.result_path("t2").unwrap().as_deref(), Some("p"));
        assert_eq!(
            store.result_graph("t2", true).unwrap().as_deref(),
            Some("d")
        );
        assert_eq!(store.interruptions("t1").unwrap(), Some(0));
        assert!(store.replans("e1").unwrap().is_empty());
    }
}
