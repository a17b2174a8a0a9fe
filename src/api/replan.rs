//! The wire types of replanning (issue 15): `POST /v1/executions/{id}/replan` asks for a new
//! plan from the CF the executor recognised and its current pose to the executed task's goal;
//! each replan is recorded in the execution's history ([`ReplanRecord`]).

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::contact::PrincipalContactSpec;
use crate::se3::PoseJson;

/// Why the executor asked for a new plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "kebab-case")]
pub enum ReplanReason {
    /// The recognised CF differed from the planned one and its planned neighbours for longer
    /// than the executor's threshold.
    Deviation,
    /// A guarded transition waited its whole `max_wait_s` for its CF.
    GuardTimeout,
    /// The measured force approached the wrench limit.
    WrenchLimit,
    /// Asked for by an operator or another client.
    Manual,
}

impl ReplanReason {
    /// The wire name (`deviation`, `guard-timeout`, `wrench-limit`, `manual`).
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Deviation => "deviation",
            Self::GuardTimeout => "guard-timeout",
            Self::WrenchLimit => "wrench-limit",
            Self::Manual => "manual",
        }
    }

    /// The reason named `s` (its wire name), if any.
    pub fn parse(s: &str) -> Option<Self> {
        [
            Self::Deviation,
            Self::GuardTimeout,
            Self::WrenchLimit,
            Self::Manual,
        ]
        .into_iter()
        .find(|r| r.as_str() == s)
    }
}

/// The body of `POST /v1/executions/{id}/replan`. Poses are of the moving object in the task
/// frame (the nominal fixed model's frame), as everywhere in the API.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ReplanRequest {
    /// The recognised CF, as typed principal contacts (feature ids or face names), of the
    /// executed task's models.
    #[schema(value_type = Vec<crate::server::views::PrincipalContactSpecBody>)]
    pub cf: Vec<PrincipalContactSpec>,
    /// The object's current pose; it must be in `cf` (of the corrected fixed model when
    /// `fixed_pose` is given), else 422 `pose-not-in-contact-formation`.
    #[schema(value_type = crate::api::PoseInputDoc)]
    pub pose: PoseJson,
    /// Where the fixed model really is (the pose `E` of its frame in the nominal one, e.g. the
    /// executor's estimate of its offset). The new task plans against the fixed model moved
    /// by `E`, and its goal pose (if the task has one) moves with it. Without it: the nominal
    /// model.
    #[serde(default)]
    #[schema(value_type = Option<crate::api::PoseInputDoc>)]
    pub fixed_pose: Option<PoseJson>,
    /// Why the executor replans (default `manual`).
    #[serde(default)]
    pub reason: Option<ReplanReason>,
    /// When (s, the run's simulated or controller time) the executor decided to replan
    /// (default 0).
    #[serde(default)]
    pub t: Option<f64>,
}

/// One replan of an execution, as recorded (`replans` of the execution view).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ReplanRecord {
    /// The run's time of the replan (s).
    pub t: f64,
    /// Why it was asked for.
    pub reason: ReplanReason,
    /// The CF it plans from (its label).
    pub from_cf: String,
    /// The new task (plans from `from_cf` to the executed task's goal).
    pub task_id: String,
    /// When the server recorded it (RFC 3339, UTC).
    #[schema(format = DateTime)]
    pub created_at: String,
}
