//! The `replans` table: each replan of an execution (`POST /v1/executions/{id}/replan`), in
//! the order it was asked for.

use rusqlite::params;

use super::sqlite::{NOW, Sqlite as Store, StoreError};

/// One row of `replans`.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplanRow {
    /// The new task.
    pub task_id: String,
    /// The run's time of the replan (s).
    pub t: f64,
    /// Why (a `ReplanReason` wire name).
    pub reason: String,
    /// The label of the CF planned from.
    pub from_cf: String,
    /// RFC 3339, UTC.
    pub created_at: String,
}

/// Creates the table when missing.
pub(super) fn create_table(conn: &rusqlite::Connection) -> Result<(), StoreError> {
    conn.execute_batch(
        "CREATE TABLE IF NOT EXISTS replans (
             execution_id TEXT NOT NULL,
             seq INTEGER NOT NULL,
             task_id TEXT NOT NULL,
             t REAL NOT NULL,
             reason TEXT NOT NULL,
             from_cf TEXT NOT NULL,
             created_at TEXT NOT NULL,
             PRIMARY KEY (execution_id, seq));",
    )
}

impl Store {
    /// Records a replan of execution `execution` that created task `row.task_id`, after the
    /// execution's earlier ones, if the execution is still running; returns whether it was
    /// (a replan of a finished execution is not recorded).
    pub fn insert_replan(&self, execution: &str, row: &ReplanRow) -> Result<bool, StoreError> {
        let mut conn = self.conn();
        let tx = conn.transaction()?;
        let n = tx.execute(
            &format!(
                "INSERT INTO replans (execution_id, seq, task_id, t, reason, from_cf, created_at)
                 SELECT ?1, (SELECT COUNT(*) FROM replans WHERE execution_id = ?1), ?2, ?3, ?4, ?5, {NOW}
                 FROM executions WHERE id = ?1 AND status = 'running'"
            ),
            params![execution, row.task_id, row.t, row.reason, row.from_cf],
        )?;
        // A replan is a sign of life, as telemetry is.
        tx.execute(
            &format!(
                "UPDATE executions SET updated_at = {NOW} WHERE id = ?1 AND status = 'running'"
            ),
            params![execution],
        )?;
        tx.commit()?;
        Ok(n == 1)
    }

    /// The replans of execution `execution`, oldest first.
    pub fn replans(&self, execution: &str) -> Result<Vec<ReplanRow>, StoreError> {
        let conn = self.conn();
        let mut stmt = conn.prepare(
            "SELECT task_id, t, reason, from_cf, created_at FROM replans
             WHERE execution_id = ?1 ORDER BY seq",
        )?;
        stmt.query_map(params![execution], |r| {
            Ok(ReplanRow {
                task_id: r.get(0)?,
                t: r.get(1)?,
                reason: r.get(2)?,
                from_cf: r.get(3)?,
                created_at: r.get(4)?,
            })
        })?
        .collect()
    }
}
