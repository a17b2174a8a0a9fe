//! Executions, their telemetry and replans on PostgreSQL.

use std::time::Duration;

use super::Postgres;
use crate::server::store::rows::{self, Dialect::Postgres as PG};
use crate::server::store::{ExecutionRow, ReplanRow, StoreError};

impl Postgres {
    /// Inserts a new execution of `task_id` with status `running`.
    pub fn insert_execution(&self, id: &str, task_id: &str) -> Result<(), StoreError> {
        let pool = self.pool.clone();
        let (id, task_id) = (id.to_owned(), task_id.to_owned());
        self.run(async move {
            let c = pool.get().await?;
            c.execute(
                "INSERT INTO executions (id, task_id, status) VALUES ($1, $2, 'running')",
                &[&id, &task_id],
            )
            .await?;
            Ok(())
        })
    }

    /// The execution `id`, if any.
    pub fn execution(&self, id: &str) -> Result<Option<ExecutionRow>, StoreError> {
        let pool = self.pool.clone();
        let id = id.to_owned();
        self.run(async move {
            let c = pool.get().await?;
            let row = c
                .query_opt(
                    &format!(
                        "SELECT {} FROM executions WHERE id = $1",
                        rows::select(rows::EXECUTION, PG)
                    ),
                    &[&id],
                )
                .await?;
            Ok(row.as_ref().map(rows::execution).transpose()?)
        })
    }

    /// Finishes execution `id`.
    pub fn finish_execution(
        &self,
        id: &str,
        status: &str,
        error: Option<&str>,
        summary: Option<&str>,
    ) -> Result<bool, StoreError> {
        let pool = self.pool.clone();
        let (id, status) = (id.to_owned(), status.to_owned());
        let (error, summary) = (error.map(str::to_owned), summary.map(str::to_owned));
        self.run(async move {
            let c = pool.get().await?;
            let n = c
                .execute(
                    "UPDATE executions SET status = $2, error = $3, summary = $4,
                         updated_at = now()
                     WHERE id = $1",
                    &[&id, &status, &error, &summary],
                )
                .await?;
            Ok(n == 1)
        })
    }

    /// Marks `abandoned` the running executions silent for `timeout`.
    pub fn abandon_silent_executions(&self, timeout: Duration) -> Result<Vec<String>, StoreError> {
        let pool = self.pool.clone();
        let secs = super::seconds(timeout);
        self.run(async move {
            let c = pool.get().await?;
            let rows = c
                .query(
                    "UPDATE executions SET status = 'abandoned', updated_at = now(), error = $2
                     WHERE status = 'running' AND updated_at < now() - make_interval(secs => $1)
                     RETURNING id, seq",
                    &[
                        &secs,
                        &format!(
                            "the executor sent nothing for {secs} s (the server's execution timeout)"
                        ),
                    ],
                )
                .await?;
            let mut found: Vec<(i64, String)> = rows.iter().map(|r| (r.get(1), r.get(0))).collect();
            found.sort();
            Ok(found.into_iter().map(|(_, id)| id).collect())
        })
    }

    /// Appends telemetry records to execution `id` in one transaction.
    pub fn insert_telemetry(&self, id: &str, records: &[(u64, String)]) -> Result<(), StoreError> {
        let pool = self.pool.clone();
        let id = id.to_owned();
        let ticks: Vec<i64> = records
            .iter()
            .map(|(t, _)| i64::try_from(*t).unwrap_or(i64::MAX))
            .collect();
        let texts: Vec<String> = records.iter().map(|(_, r)| r.clone()).collect();
        self.run(async move {
            let mut c = pool.get().await?;
            let tx = c.transaction().await?;
            // One statement for the batch; a tick sent twice (in one batch or two) keeps the
            // last record.
            let st = tx
                .prepare_cached(
                    "INSERT INTO telemetry (execution_id, tick, record)
                     SELECT DISTINCT ON (tick) $1, tick, record
                     FROM unnest($2::BIGINT[], $3::TEXT[]) WITH ORDINALITY AS b(tick, record, n)
                     ORDER BY tick, n DESC
                     ON CONFLICT (execution_id, tick) DO UPDATE SET record = EXCLUDED.record",
                )
                .await?;
            tx.execute(&st, &[&id, &ticks, &texts]).await?;
            // Telemetry is the executor's sign of life.
            tx.execute(
                "UPDATE executions SET updated_at = now() WHERE id = $1 AND status = 'running'",
                &[&id],
            )
            .await?;
            tx.commit().await?;
            Ok(())
        })
    }

    /// The telemetry records of execution `id` in tick order.
    pub fn telemetry(&self, id: &str) -> Result<Vec<String>, StoreError> {
        let pool = self.pool.clone();
        let id = id.to_owned();
        self.run(async move {
            let c = pool.get().await?;
            let rows = c
                .query(
                    "SELECT record FROM telemetry WHERE execution_id = $1 ORDER BY tick",
                    &[&id],
                )
                .await?;
            Ok(rows.iter().map(|r| r.get(0)).collect())
        })
    }

    /// Records a replan of the running execution `execution`.
    pub fn insert_replan(&self, execution: &str, row: &ReplanRow) -> Result<bool, StoreError> {
        let pool = self.pool.clone();
        let (execution, row) = (execution.to_owned(), row.clone());
        self.run(async move {
            let mut c = pool.get().await?;
            let tx = c.transaction().await?;
            // The execution's row lock orders concurrent replans of one execution.
            let n = tx
                .execute(
                    "WITH e AS (SELECT id FROM executions WHERE id = $1::TEXT AND status = 'running'
                                FOR UPDATE)
                     INSERT INTO replans (execution_id, seq, task_id, t, reason, from_cf)
                     SELECT e.id, (SELECT COUNT(*) FROM replans WHERE execution_id = $1)::INTEGER,
                            $2::TEXT, $3::DOUBLE PRECISION, $4::TEXT, $5::TEXT
                     FROM e",
                    &[&execution, &row.task_id, &row.t, &row.reason, &row.from_cf],
                )
                .await?;
            tx.execute(
                "UPDATE executions SET updated_at = now() WHERE id = $1 AND status = 'running'",
                &[&execution],
            )
            .await?;
            tx.commit().await?;
            Ok(n == 1)
        })
    }

    /// The replans of execution `execution`, oldest first.
    pub fn replans(&self, execution: &str) -> Result<Vec<ReplanRow>, StoreError> {
        let pool = self.pool.clone();
        let execution = execution.to_owned();
        self.run(async move {
            let c = pool.get().await?;
            let found = c
                .query(
                    &format!(
                        "SELECT {} FROM replans WHERE execution_id = $1 ORDER BY seq",
                        rows::select(rows::REPLAN, PG)
                    ),
                    &[&execution],
                )
                .await?;
            Ok(found.iter().map(rows::replan).collect::<Result<_, _>>()?)
        })
    }
}
