//! [`AppState::submit`]: everything between a posted task body and a queued task id — the
//! parse, the one check of the task and its settings, the insert and the enqueue — so that
//! the handler only maps the outcome to HTTP.

use axum::http::StatusCode;

use super::problem::Problem;
use super::store::TaskStatus;
use super::{AppState, new_id};
use crate::model::{ModelOptions, Polyhedron};
use crate::task::{ModelRef, TaskSpec};

impl AppState {
    /// Checks the posted task `text` and queues it; returns the new task's id. Every
    /// refusal is a problem: 422 for an invalid task or a setting outside the server's limits
    /// (located by a JSON pointer), 413 for an inline model over the model limits, 429 when
    /// the queue is full.
    pub async fn submit(&self, text: String) -> Result<String, Problem> {
        // Parsing and checking build the models: off the async workers.
        let st = self.clone();
        let (spec, text) = tokio::task::spawn_blocking(move || st.check_task(text))
            .await
            .map_err(|e| {
                Problem::internal(format!("checking the task stopped unexpectedly: {e}"))
            })??;
        let room = if self.store.is_shared() {
            // The shared queue's length, all replicas' tasks.
            self.store.queued_count()? < u64::try_from(self.config.queue).unwrap_or(u64::MAX)
        } else {
            self.jobs.has_room()
        };
        if !room {
            return Err(Problem::queue_full(self.config.queue, 5));
        }
        let id = new_id('t');
        self.store
            .insert_task_kind(&id, spec.name(), Some(spec.kind().as_str()), &text)?;
        if let Err(full) = self.jobs.try_push(id.clone()) {
            let _ = self.store.delete_task(&id);
            return Err(Problem::queue_full(full.capacity, 5));
        }
        tracing::info!(task = %id, name = spec.name(), "task queued");
        self.emit(&id, TaskStatus::Queued, 0.0);
        Ok(id)
    }

    /// Parses and checks a posted task; inline models are held to the server's model limits,
    /// as posted models are, and every setting to the server's task limits.
    fn check_task(&self, text: String) -> Result<(TaskSpec, String), Problem> {
        let spec = TaskSpec::from_json(&text).map_err(|e| Problem::from_task_error(&e, &text))?;
        if let TaskSpec::Planning(t) = &spec {
            let options = ModelOptions {
                limits: self.config.model_limits,
                ..ModelOptions::default()
            };
            for (role, model) in [("moving", &t.models.moving), ("fixed", &t.models.fixed)] {
                if let ModelRef::Inline(data) = model {
                    let too_large = match Polyhedron::from_data(data.clone(), &options) {
                        Err(e) => Problem::from_model_error(&e),
                        Ok(_) => continue,
                    };
                    // Other model errors are reported by the check below, with the model's role.
                    if too_large.status == StatusCode::PAYLOAD_TOO_LARGE.as_u16() {
                        return Err(too_large.with_item(
                            Some(format!("/models/{role}")),
                            format!("the inline {role} model is too large"),
                        ));
                    }
                }
            }
        }
        let lookup = |id: &str| self.stored_model(id);
        spec.check_with(&lookup)
            .map_err(|e| Problem::from_task_error(&e, &text))?;
        // The text parsed as a task, so it is JSON.
        let posted: serde_json::Value =
            serde_json::from_str(&text).map_err(|e| Problem::from_task_error(&e.into(), &text))?;
        self.config
            .task_limits()
            .check(&spec, &posted, &lookup)
            .map_err(|e| Problem::from_limit_error(&e))?;
        Ok((spec, text))
    }
}
