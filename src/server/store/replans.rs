//! The `replans` table: each replan of an execution (`POST /v1/executions/{id}/replan`), in
//! the order it was asked for.

use rusqlite::params;

use super::rows::{self, Dialect};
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
        let mut stmt = conn.prepare(&format!(
            "SELECT {} FROM replans WHERE execution_id = ?1 ORDER BY seq",
            rows::select(rows::REPLAN, Dialect::Sqlite)
        ))?;
        stmt.query_map(params![execution], |r| rows::replan(r))?
            .collect()
    }
}
