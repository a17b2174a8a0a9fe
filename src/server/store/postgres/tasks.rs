//! Tasks, their results and models on PostgreSQL, and the shared queue (claim, lease,
//! heartbeat).

use std::time::Duration;

use super::{EVENTS, Postgres, QUEUE, event_payload, queue_payload, seconds};
use crate::server::store::rows::{self, Dialect::Postgres as PG};
use crate::server::store::{
    Claim, ModelRow, StoreError, TaskEvent, TaskResult, TaskRow, TaskStatus,
};

fn to_i64(n: u64) -> i64 {
    i64::try_from(n).unwrap_or(i64::MAX)
}

impl Postgres {
    /// Inserts a new task with status `queued` and wakes the replicas' idle workers.
    pub fn insert_task_kind(
        &self,
        id: &str,
        name: &str,
        kind: Option<&str>,
        spec: &str,
    ) -> Result<(), StoreError> {
        let pool = self.pool.clone();
        let queued = queue_payload(&self.replica, id);
        let (id, name, kind, spec) = (
            id.to_owned(),
            name.to_owned(),
            kind.map(str::to_owned),
            spec.to_owned(),
        );
        self.run(async move {
            let mut c = pool.get().await?;
            let tx = c.transaction().await?;
            let insert = tx
                .prepare_cached(
                    "INSERT INTO tasks (id, name, spec, kind, status) VALUES ($1, $2, $3, $4, 'queued')",
                )
                .await?;
            tx.execute(&insert, &[&id, &name, &spec, &kind]).await?;
            // Delivered at commit, to every listening replica.
            tx.execute("SELECT pg_notify($1, $2)", &[&QUEUE, &queued])
                .await?;
            tx.commit().await?;
            Ok(())
        })
    }

    /// The task `id`, if any.
    pub fn task(&self, id: &str) -> Result<Option<TaskRow>, StoreError> {
        let pool = self.pool.clone();
        let id = id.to_owned();
        self.run(async move {
            let c = pool.get().await?;
            let st = c
                .prepare_cached(&format!(
                    "SELECT {} FROM tasks WHERE id = $1",
                    rows::select(rows::TASK, PG)
                ))
                .await?;
            Ok(c.query_opt(&st, &[&id])
                .await?
                .as_ref()
                .map(rows::task)
                .transpose()?)
        })
    }

    /// A page of tasks in creation order, and the total count.
    pub fn tasks(&self, offset: u64, limit: u64) -> Result<(Vec<TaskRow>, u64), StoreError> {
        let pool = self.pool.clone();
        self.run(async move {
            let c = pool.get().await?;
            let total: i64 = c.query_one("SELECT COUNT(*) FROM tasks", &[]).await?.get(0);
            let found = c
                .query(
                    &format!(
                        "SELECT {} FROM tasks ORDER BY seq LIMIT $1 OFFSET $2",
                        rows::select(rows::TASK, PG)
                    ),
                    &[&to_i64(limit), &to_i64(offset)],
                )
                .await?;
            Ok((
                found.iter().map(rows::task).collect::<Result<_, _>>()?,
                u64::try_from(total).unwrap_or(0),
            ))
        })
    }

    /// Number of queued tasks (all replicas').
    pub fn queued_count(&self) -> Result<u64, StoreError> {
        let pool = self.pool.clone();
        self.run(async move {
            let c = pool.get().await?;
            let n: i64 = c
                .query_one("SELECT COUNT(*) FROM tasks WHERE status = 'queued'", &[])
                .await?
                .get(0);
            Ok(u64::try_from(n).unwrap_or(0))
        })
    }

    /// The compare-and-set of a task's state; a running task is finished (succeeded or
    /// failed) only by the replica holding its lease.
    pub fn transition(
        &self,
        id: &str,
        from: &[TaskStatus],
        to: TaskStatus,
        progress: f64,
        error: Option<&str>,
        summary: Option<&str>,
    ) -> Result<bool, StoreError> {
        let pool = self.pool.clone();
        let from: Vec<String> = from.iter().map(|s| s.as_str().to_owned()).collect();
        let finishing = matches!(to, TaskStatus::Succeeded | TaskStatus::Failed);
        let (id, error, summary) = (
            id.to_owned(),
            error.map(str::to_owned),
            summary.map(str::to_owned),
        );
        let to = to.as_str().to_owned();
        let replica = self.replica.clone();
        self.run(async move {
            let c = pool.get().await?;
            let st = c
                .prepare_cached(
                    "UPDATE tasks SET status = $2, progress = $3, error = $4, summary = $5,
                         updated_at = now(),
                         worker = CASE WHEN $2 = 'queued' THEN NULL ELSE worker END
                     WHERE id = $1 AND status = ANY($6)
                       AND NOT ($7 AND status = 'running' AND worker IS DISTINCT FROM $8)",
                )
                .await?;
            let n = c
                .execute(
                    &st,
                    &[
                        &id, &to, &progress, &error, &summary, &from, &finishing, &replica,
                    ],
                )
                .await?;
            Ok(n == 1)
        })
    }

    /// Sets the status of task `id` unconditionally (for tools and tests).
    pub fn set_status(&self, id: &str, status: TaskStatus) -> Result<bool, StoreError> {
        let pool = self.pool.clone();
        let (id, status) = (id.to_owned(), status.as_str().to_owned());
        self.run(async move {
            let c = pool.get().await?;
            let n = c
                .execute(
                    "UPDATE tasks SET status = $2, updated_at = now() WHERE id = $1",
                    &[&id, &status],
                )
                .await?;
            Ok(n == 1)
        })
    }

    /// Raises the progress of the running task `id`.
    pub fn set_progress(&self, id: &str, progress: f64) -> Result<bool, StoreError> {
        let pool = self.pool.clone();
        let id = id.to_owned();
        self.run(async move {
            let c = pool.get().await?;
            let st = c
                .prepare_cached(
                    "UPDATE tasks SET progress = $2, updated_at = now()
                     WHERE id = $1 AND status = 'running' AND progress < $2",
                )
                .await?;
            Ok(c.execute(&st, &[&id, &progress]).await? == 1)
        })
    }

    /// Marks the running task `id` (held by this replica) succeeded and stores its result,
    /// in one transaction.
    pub fn finish_succeeded(
        &self,
        id: &str,
        summary: &str,
        result: Option<&TaskResult>,
    ) -> Result<bool, StoreError> {
        let pool = self.pool.clone();
        let (id, summary, result) = (id.to_owned(), summary.to_owned(), result.cloned());
        let replica = self.replica.clone();
        self.run(async move {
            let mut c = pool.get().await?;
            let tx = c.transaction().await?;
            let n = tx
                .execute(
                    "UPDATE tasks SET status = 'succeeded', progress = 1, error = NULL,
                         summary = $2, updated_at = now()
                     WHERE id = $1 AND status = 'running' AND worker = $3",
                    &[&id, &summary, &replica],
                )
                .await?;
            if n != 1 {
                return Ok(false); // rolled back on drop
            }
            if let Some(r) = result {
                tx.execute(
                    "INSERT INTO task_results (task_id, path, graph, graph_dot)
                     VALUES ($1, $2, $3, $4)
                     ON CONFLICT (task_id) DO UPDATE
                         SET path = $2, graph = $3, graph_dot = $4",
                    &[&id, &r.path, &r.graph, &r.graph_dot],
                )
                .await?;
            }
            tx.commit().await?;
            Ok(true)
        })
    }

    /// The stored path of task `id`.
    pub fn result_path(&self, id: &str) -> Result<Option<String>, StoreError> {
        self.result_column(id, "path")
    }

    /// The stored graph of task `id`, JSON or DOT.
    pub fn result_graph(&self, id: &str, dot: bool) -> Result<Option<String>, StoreError> {
        self.result_column(id, if dot { "graph_dot" } else { "graph" })
    }

    fn result_column(&self, id: &str, column: &'static str) -> Result<Option<String>, StoreError> {
        let pool = self.pool.clone();
        let id = id.to_owned();
        self.run(async move {
            let c = pool.get().await?;
            let row = c
                .query_opt(
                    &format!("SELECT {column} FROM task_results WHERE task_id = $1"),
                    &[&id],
                )
                .await?;
            Ok(row.map(|r| r.get(0)))
        })
    }

    /// Deletes task `id` and (by cascade) its result.
    pub fn delete_task(&self, id: &str) -> Result<bool, StoreError> {
        let pool = self.pool.clone();
        let id = id.to_owned();
        self.run(async move {
            let c = pool.get().await?;
            Ok(c.execute("DELETE FROM tasks WHERE id = $1", &[&id]).await? == 1)
        })
    }

    /// How many times task `id` was interrupted (its lease expired and it was re-claimed).
    pub fn interruptions(&self, id: &str) -> Result<Option<u32>, StoreError> {
        let pool = self.pool.clone();
        let id = id.to_owned();
        self.run(async move {
            let c = pool.get().await?;
            let row = c
                .query_opt("SELECT interruptions FROM tasks WHERE id = $1", &[&id])
                .await?;
            Ok(row.map(|r| u32::try_from(r.get::<_, i32>(0)).unwrap_or(0)))
        })
    }

    /// Claims the oldest queued task, or a running one whose lease expired (or that has
    /// none: marked running by a tool) held by another replica — a replica's own stalled
    /// heartbeat is renewed, not raced (see
    /// [`Store::claim`](crate::server::store::Store::claim)).
    pub fn claim(
        &self,
        lease: Duration,
        max_retries: u32,
        give_up: &(dyn Fn(u32) -> String + Sync),
    ) -> Result<Claim, StoreError> {
        let pool = self.pool.clone();
        let replica = self.replica.clone();
        // The give-up problem is built here, before the statement, for the interruption
        // count it would have: max_retries + 1.
        let max = i32::try_from(max_retries).unwrap_or(i32::MAX);
        let problem = give_up(max_retries.saturating_add(1));
        self.run(async move {
            let c = pool.get().await?;
            // One statement, one round trip (an empty claim included): pick and lock the
            // oldest claimable row, count an interruption if its lease expired, and take it —
            // or, interrupted too often, fail it.
            let st = c
                .prepare_cached(
                    "WITH pick AS (
                         SELECT id, status = 'running' AS expired, interruptions FROM tasks
                         WHERE status = 'queued'
                            OR (status = 'running' AND worker IS DISTINCT FROM $1
                                AND (lease_until IS NULL OR lease_until < now()))
                         ORDER BY seq LIMIT 1 FOR UPDATE SKIP LOCKED
                     ), counted AS (
                         SELECT id, expired, interruptions + expired::INTEGER AS n,
                                expired AND interruptions + expired::INTEGER > $2 AS give_up
                         FROM pick
                     )
                     UPDATE tasks t SET
                         interruptions = c.n,
                         status = CASE WHEN c.give_up THEN 'failed' ELSE 'running' END,
                         progress = CASE WHEN c.give_up THEN 1 ELSE 0 END,
                         error = CASE WHEN c.give_up THEN $3 ELSE t.error END,
                         attempts = t.attempts + CASE WHEN c.give_up THEN 0 ELSE 1 END,
                         worker = CASE WHEN c.give_up THEN NULL ELSE $1 END,
                         lease_until = CASE WHEN c.give_up THEN NULL
                                            ELSE now() + make_interval(secs => $4) END,
                         heartbeat_at = CASE WHEN c.give_up THEN t.heartbeat_at ELSE now() END,
                         updated_at = now()
                     FROM counted c WHERE t.id = c.id
                     RETURNING t.id, c.give_up, c.expired, c.n",
                )
                .await?;
            let Some(row) = c
                .query_opt(&st, &[&replica, &max, &problem, &seconds(lease)])
                .await?
            else {
                return Ok(Claim::Empty);
            };
            let id: String = row.try_get(0)?;
            let (give_up, expired, interruptions): (bool, bool, i32) =
                (row.try_get(1)?, row.try_get(2)?, row.try_get(3)?);
            if give_up {
                return Ok(Claim::GaveUp(id));
            }
            if expired {
                tracing::warn!(task = %id, interruptions, "re-claimed a task whose replica's lease expired");
            }
            Ok(Claim::Task(id))
        })
    }

    /// Extends this replica's lease of the running task `id`.
    pub fn heartbeat(&self, id: &str, lease: Duration) -> Result<bool, StoreError> {
        let pool = self.pool.clone();
        let (id, replica) = (id.to_owned(), self.replica.clone());
        self.run(async move {
            let c = pool.get().await?;
            let st = c
                .prepare_cached(
                    "UPDATE tasks SET lease_until = now() + make_interval(secs => $3),
                         heartbeat_at = now()
                     WHERE id = $1 AND worker = $2 AND status = 'running'",
                )
                .await?;
            Ok(c.execute(&st, &[&id, &replica, &seconds(lease)]).await? == 1)
        })
    }

    /// Gives up this replica's leases (graceful shutdown): its running tasks go back to
    /// `queued` (progress 0, no worker, interruptions unchanged) and, in the same
    /// transaction, every replica is told — a `queued` event and a queue notice per task.
    pub fn release(&self) -> Result<Vec<String>, StoreError> {
        let pool = self.pool.clone();
        let replica = self.replica.clone();
        self.run(async move {
            let mut c = pool.get().await?;
            let tx = c.transaction().await?;
            let rows = tx
                .query(
                    "UPDATE tasks SET status = 'queued', progress = 0, worker = NULL,
                         lease_until = NULL, heartbeat_at = NULL, updated_at = now()
                     WHERE status = 'running' AND worker = $1
                     RETURNING seq, id",
                    &[&replica],
                )
                .await?;
            let mut released: Vec<(i64, String)> =
                rows.iter().map(|r| (r.get(0), r.get(1))).collect();
            released.sort();
            let ids: Vec<String> = released.into_iter().map(|(_, id)| id).collect();
            for id in &ids {
                let event = TaskEvent {
                    id: id.clone(),
                    status: TaskStatus::Queued,
                    progress: 0.0,
                };
                if let Some(payload) = event_payload(&replica, &event) {
                    tx.execute("SELECT pg_notify($1, $2)", &[&EVENTS, &payload])
                        .await?;
                }
            }
            // Every replica but this one (which is stopping) hears each task queued again.
            for id in &ids {
                tx.execute(
                    "SELECT pg_notify($1, $2)",
                    &[&QUEUE, &queue_payload(&replica, id)],
                )
                .await?;
            }
            tx.commit().await?;
            Ok(ids)
        })
    }

    /// Inserts a model.
    pub fn insert_model(&self, id: &str, name: &str, spec: &str) -> Result<(), StoreError> {
        let pool = self.pool.clone();
        let (id, name, spec) = (id.to_owned(), name.to_owned(), spec.to_owned());
        self.run(async move {
            let c = pool.get().await?;
            c.execute(
                "INSERT INTO models (id, name, spec) VALUES ($1, $2, $3)",
                &[&id, &name, &spec],
            )
            .await?;
            Ok(())
        })
    }

    /// The model `id`, if any.
    pub fn model(&self, id: &str) -> Result<Option<ModelRow>, StoreError> {
        let pool = self.pool.clone();
        let id = id.to_owned();
        self.run(async move {
            let c = pool.get().await?;
            let row = c
                .query_opt(
                    &format!(
                        "SELECT {} FROM models WHERE id = $1",
                        rows::select(rows::MODEL, PG)
                    ),
                    &[&id],
                )
                .await?;
            Ok(row.as_ref().map(rows::model).transpose()?)
        })
    }
}
