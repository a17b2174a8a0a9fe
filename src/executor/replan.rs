//! The executor's side of replanning (issue 15): [`Client::replan`] asks the server for a
//! plan from where the run really is (`POST /v1/executions/{id}/replan`); [`ReplanEvent`] is
//! a replan as the run summary lists it; [`ServerReplanner`] is the loop's
//! [`Replanner`] against the server.

use serde::{Deserialize, Serialize};

use std::thread::JoinHandle;

use super::client::{Client, ClientError, FollowConfig, follow_from};
use super::replanning::{NewPlan, Replanner};
use super::retry::Retry;
use crate::api::{Created, ReplanReason, ReplanRequest, TaskStatus};
use crate::contact::ContactScene;

/// One replan of a run (the run summary's `replans`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReplanEvent {
    /// The run's simulated time when the executor decided to replan (s).
    pub t: f64,
    /// Why.
    pub reason: ReplanReason,
    /// The recognised CF it planned from (its label).
    pub from_cf: String,
    /// The new task, `None` when the server refused the replan.
    pub task_id: Option<String>,
}

impl Client {
    /// `POST /v1/executions/{id}/replan`: queues a task from `request`'s recognised CF and
    /// pose to the executed task's goal; returns its id (wait for it with
    /// [`Client::wait_task`]). Sent once (it creates a task).
    pub fn replan(&self, execution: &str, request: &ReplanRequest) -> Result<String, ClientError> {
        let body = serde_json::to_string(request)
            .map_err(|e| ClientError::Task(format!("the replan request is not JSON: {e}")))?;
        let c: Option<Created> = self.post_json(
            &format!("/v1/executions/{execution}/replan"),
            Some(body),
            Retry::UnsentOnly,
        )?;
        c.map(|c| c.id)
            .ok_or_else(|| ClientError::Task("POST …/replan answered no id".into()))
    }
}

/// The tasks a run was replanned to, in order, shared between the replanner (which appends
/// each new task) and the checkpoint writer (which keeps them, so that a resume follows the
/// stream the run was on).
pub type ReplanLog = std::sync::Arc<std::sync::Mutex<Vec<String>>>;

/// How long the executor waits for a replanned task to be planned.
pub const REPLAN_WAIT: std::time::Duration = std::time::Duration::from_secs(120);

/// The [`Replanner`] of a run against the server: `POST /v1/executions/{id}/replan`, waits
/// for the new task, reads its planned CFs and follows its stream.
pub struct ServerReplanner<'c> {
    client: &'c Client,
    execution: String,
    scene: &'c ContactScene,
    follow: FollowConfig,
    followers: Vec<JoinHandle<()>>,
    log: ReplanLog,
}

impl<'c> ServerReplanner<'c> {
    /// Replans execution `execution` through `client`; the new plans' CFs are typed against
    /// `scene`'s models, their streams followed with `follow`, their task ids appended to
    /// `log`.
    pub fn new(
        client: &'c Client,
        execution: &str,
        scene: &'c ContactScene,
        follow: FollowConfig,
        log: ReplanLog,
    ) -> Self {
        Self {
            client,
            execution: execution.to_owned(),
            scene,
            follow,
            followers: Vec::new(),
            log,
        }
    }

    /// Waits for the followers of the new plans' streams (after the loop has dropped them).
    pub fn join(self) {
        for h in self.followers {
            let _ = h.join();
        }
    }
}

impl Replanner for ServerReplanner<'_> {
    fn replan(&mut self, request: &ReplanRequest) -> Result<NewPlan, String> {
        let task = self
            .client
            .replan(&self.execution, request)
            .map_err(|e| e.to_string())?;
        let status = self
            .client
            .wait_task(&task, REPLAN_WAIT)
            .map_err(|e| e.to_string())?;
        if status != TaskStatus::Succeeded {
            return Err(format!("the replanned task {task} is {}", status.as_str()));
        }
        let (planned, _rate) = self
            .client
            .planned(&task, self.scene)
            .map_err(|e| e.to_string())?;
        let (events, follower) = follow_from(
            self.client.base(),
            &task,
            &self.client.access,
            self.follow,
            0,
        );
        self.followers.push(follower);
        self.log
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .push(task.clone());
        Ok(NewPlan {
            task_id: task,
            planned,
            source: Box::new(events),
        })
    }
}
