//! The wire types: what the server emits and the executor (or any client) reads.
//!
//! Serde types only — no HTTP, no database. The server builds them from its store and the
//! library's results (`server::views`); the executor deserialises them
//! (`executor::client`). The `ToSchema` derives document them in the OpenAPI document.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::contact::{ContactFormation, PrincipalContact};
use crate::model::PolyhedronData;
use crate::task_generator::PathPoint;

/// One setpoint of the stream (`GET /v1/tasks/{id}/setpoints`, one per line), as the
/// generator makes it and the executor reads it.
pub use crate::task_generator::Setpoint;

/// A task's lifecycle state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "lowercase")]
pub enum TaskStatus {
    /// Waiting for a worker.
    Queued,
    /// A worker is on it.
    Running,
    /// Done; the summary and setpoints are available.
    Succeeded,
    /// Done with an error (see `error`).
    Failed,
    /// Cancelled by a client.
    Cancelled,
}

impl TaskStatus {
    /// The database and JSON spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Queued => "queued",
            Self::Running => "running",
            Self::Succeeded => "succeeded",
            Self::Failed => "failed",
            Self::Cancelled => "cancelled",
        }
    }

    /// Whether the task will not change any more.
    pub fn is_terminal(self) -> bool {
        matches!(self, Self::Succeeded | Self::Failed | Self::Cancelled)
    }
}

impl std::fmt::Display for TaskStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Compares with the JSON spelling (`status == "succeeded"`).
impl PartialEq<&str> for TaskStatus {
    fn eq(&self, other: &&str) -> bool {
        self.as_str() == *other
    }
}

/// An execution's state: a run of the executor on a task.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "lowercase")]
pub enum ExecutionStatus {
    /// The executor is running it.
    Running,
    /// The run finished.
    Succeeded,
    /// The run was aborted (see `error`).
    Failed,
    /// The executor sent nothing (no telemetry, no finish) for the server's execution
    /// timeout (`cfplan serve --execution-timeout`); a late finish still ends it.
    Abandoned,
}

impl ExecutionStatus {
    /// The database and JSON spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Running => "running",
            Self::Succeeded => "succeeded",
            Self::Failed => "failed",
            Self::Abandoned => "abandoned",
        }
    }

    /// The status spelled `s` (the database's text), if any.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "running" => Some(Self::Running),
            "succeeded" => Some(Self::Succeeded),
            "failed" => Some(Self::Failed),
            "abandoned" => Some(Self::Abandoned),
            _ => None,
        }
    }
}

/// The answer to a created resource.
#[derive(Debug, Serialize, Deserialize, ToSchema)]
pub struct Created {
    /// The new resource's id.
    pub id: String,
}

/// A task's state and, when succeeded, its summary.
#[derive(Debug, Serialize, Deserialize, ToSchema)]
pub struct TaskView {
    /// Task id.
    pub id: String,
    /// The task's name.
    pub name: String,
    /// Lifecycle state.
    pub status: TaskStatus,
    /// Progress, 0 to 1.
    pub progress: f64,
    /// Why it failed (when `status` is `failed`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(value_type = crate::server::problem::Problem, nullable = false)]
    pub error: Option<serde_json::Value>,
    /// The result (when `status` is `succeeded`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(nullable = false)]
    pub summary: Option<TaskSummary>,
    /// Creation time (RFC 3339, UTC).
    pub created_at: String,
    /// Last change (RFC 3339, UTC).
    pub updated_at: String,
}

/// What a succeeded task produced (paper Table 1).
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct TaskSummary {
    /// The contact formations in path order.
    pub contact_formations: Vec<CfSummary>,
    /// The norms of §4.1.
    pub norms: NormsView,
    /// The §6.2 robustness bound of every transition into a more constrained CF (planning
    /// tasks; empty for an explicit path).
    #[serde(default)]
    pub robustness: Vec<RobustnessView>,
    /// Number of setpoints of the stream.
    pub setpoint_count: u64,
    /// Duration of the task (s).
    pub duration: f64,
    /// Setpoint rate (Hz).
    pub rate_hz: f64,
}

/// The robustness bound of one transition: how far apart the last pose of the less constrained
/// CF and the first pose of the more constrained one are.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct RobustnessView {
    /// `cf_index` of the CF left.
    pub from: u64,
    /// `cf_index` of the CF entered.
    pub to: u64,
    /// Translational distance (m).
    pub translation: f64,
    /// Rotational distance (rad).
    pub rotation: f64,
}

/// One contact formation of the path.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct CfSummary {
    /// Index into the task's `contact_formations`.
    pub cf_index: u64,
    /// Its label (its principal contacts).
    pub label: String,
    /// Its principal contacts, each `kind(moving feature,fixed feature)` with face names
    /// (planning tasks; an explicit path's CFs are only labelled).
    #[serde(default)]
    pub principal_contacts: Vec<String>,
    /// The CF itself as typed principal contacts `{kind, moving, fixed}` with feature ids
    /// (planning tasks; absent for an explicit path's CFs, which are only labelled; empty
    /// for free space).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Option<Vec<Object>>, nullable = false)]
    pub pcs: Option<Vec<PrincipalContact>>,
    /// `dim W`: force-controlled directions.
    pub dim_wrench: u64,
    /// `dim T = 6 − dim W`: velocity-controlled directions.
    pub dim_twist: u64,
    /// Number of path segments spent in it.
    pub segment_count: u64,
    /// When it starts (s).
    pub start_time: f64,
    /// Time spent in it (s).
    pub duration: f64,
}

impl CfSummary {
    /// The CF as a [`ContactFormation`], when the summary carries its typed principal
    /// contacts (planning tasks).
    pub fn formation(&self) -> Option<ContactFormation> {
        self.pcs
            .as_ref()
            .map(|p| ContactFormation::new(p.iter().copied()))
    }
}

/// The norms (§4.1): `M`, `C` as row-major 6×6 matrices and the derived lengths and energies.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct NormsView {
    /// Kinetic energy per unit twist `E_kin` (J).
    pub kinetic_energy: f64,
    /// Potential energy per wrench DOF `E_pot` (J).
    pub potential_energy: f64,
    /// Twist length `l_t` (m).
    pub twist_length: f64,
    /// Wrench length `l_w` (m).
    pub wrench_length: f64,
    /// Inertia `M` (row-major 6×6).
    pub inertia: Vec<Vec<f64>>,
    /// Compliance `C` (row-major 6×6).
    pub compliance: Vec<Vec<f64>>,
    /// The point the norms are reduced to (object frame, m).
    pub reference_point: [f64; 3],
}

/// A page of tasks.
#[derive(Debug, Serialize, Deserialize, ToSchema)]
pub struct TaskPage {
    /// The tasks of this page, oldest first.
    pub items: Vec<TaskView>,
    /// Index of the first item.
    pub offset: u64,
    /// Page size asked for.
    pub limit: u64,
    /// Number of tasks in all.
    pub total: u64,
}

/// One setpoint (the documentation of the library's `Setpoint` JSON): desired pose, twist,
/// wrench and the force/velocity subspaces of one controller tick, and the holds the stream
/// states.
///
/// **Clock semantics.** `t` is the planned time. A conforming executor takes each setpoint
/// when its stream clock reaches `t`, except while a hold is open: at the end of a segment
/// whose setpoints carry a `guard` (the object not yet in `guard.until_cf`), and at the end of
/// a CF whose last setpoints carry a `settle` (the force error in W not yet under
/// `settle.tolerance` for `settle.dwell_s`), it tracks the last setpoint with zero twist and
/// holds the stream clock, until the condition holds or `max_wait_s` has passed. Everything
/// after shifts by the hold. `seq` is the stream index: `?from=SEQ` resumes at the same
/// setpoint whatever the holds were.
#[derive(Debug, Serialize, Deserialize, ToSchema)]
pub struct SetpointDoc {
    /// Sequence number, 0-based.
    pub seq: u64,
    /// Time since the start (s).
    pub t: f64,
    /// Path segment index.
    pub segment: u64,
    /// Contact formation index.
    pub cf: u64,
    /// Desired pose `X_d`.
    #[schema(value_type = Object)]
    pub pose: serde_json::Value,
    /// Desired twist `t_d`.
    #[schema(value_type = Object)]
    pub twist: serde_json::Value,
    /// Desired wrench `w_d`.
    #[schema(value_type = Object)]
    pub wrench: serde_json::Value,
    /// Subspaces `W` and `T`.
    #[schema(value_type = Object)]
    pub subspaces: serde_json::Value,
    /// On every setpoint of a segment that makes a contact (absent otherwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub guard: Option<GuardDoc>,
    /// On every setpoint of a CF's last segment (absent otherwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settle: Option<SettleDoc>,
}

/// A guarded segment (the library's `task_generator::Guard`): at its end, hold the stream
/// clock until the object is in `until_cf`, at most `max_wait_s`.
#[derive(Debug, Serialize, Deserialize, ToSchema)]
pub struct GuardDoc {
    /// Index of the CF the segment enters.
    pub cf: u64,
    /// That CF's principal contacts `{kind, moving, fixed}` (empty when the task's CFs are
    /// only labelled; then `cf` names it).
    #[schema(value_type = Vec<Object>)]
    pub until_cf: Vec<serde_json::Value>,
    /// Longest hold at the segment's end (s).
    pub max_wait_s: f64,
    /// Expected speed (m/s) at which the force loop closes the gap (0: not predicted).
    pub approach_speed: f64,
    /// Largest gap (m) to the new contact at the segment's start.
    pub gap: f64,
}

/// The end of a CF (the library's `task_generator::Settle`): hold the stream clock until the
/// force error in W has stayed under `tolerance` for `dwell_s`, at most `max_wait_s`.
#[derive(Debug, Serialize, Deserialize, ToSchema)]
pub struct SettleDoc {
    /// Force error (N, in W) under which the wrench counts as settled.
    pub tolerance: f64,
    /// How long (s) it must stay under the tolerance.
    pub dwell_s: f64,
    /// Longest hold (s).
    pub max_wait_s: f64,
    /// Settle time (s) the time law expects from the CF's contact, dwell included.
    pub expected_s: f64,
}

/// A page of setpoints (the JSON form of the stream, for generated clients).
#[derive(Debug, Serialize, Deserialize, ToSchema)]
pub struct SetpointPage {
    /// The setpoints of this page, in sequence order.
    #[schema(value_type = Vec<SetpointDoc>)]
    pub items: Vec<Setpoint>,
    /// Sequence number of the first item.
    pub offset: u64,
    /// Page size asked for.
    pub limit: u64,
    /// Number of setpoints in all.
    pub total: u64,
}

/// The compliant path of a task: its poses with contact formations and contacts.
#[derive(Debug, Serialize, Deserialize, ToSchema)]
pub struct PathView {
    /// Task id.
    pub id: String,
    /// Labels of the contact formations, indexed by `cf_index`.
    pub contact_formations: Vec<String>,
    /// The contact formations as typed principal contacts `{kind, moving, fixed}`, indexed
    /// by `cf_index` (planning tasks; absent for an explicit path, whose CFs are only
    /// labelled).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Option<Vec<Vec<Object>>>, nullable = false)]
    pub principal_contacts: Option<Vec<Vec<PrincipalContact>>>,
    /// The poses in path order.
    #[schema(value_type = Vec<crate::server::views::PathPointBody>)]
    pub path: Vec<PathPoint>,
}

/// The two models of a planning task, as resolved for it (a built-in name, a stored model or
/// the inline model): what the planner planned with and what an executor should simulate.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct TaskModelsView {
    /// The manipulated object, in its own frame.
    pub moving: PolyhedronData,
    /// The environment, in the task frame.
    pub fixed: PolyhedronData,
}

/// A status or progress change, as sent on the events stream.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct TaskEvent {
    /// Task id.
    pub id: String,
    /// New state.
    pub status: TaskStatus,
    /// Progress, 0 to 1.
    pub progress: f64,
}

/// Liveness.
#[derive(Debug, Serialize, Deserialize, ToSchema)]
pub struct Health {
    /// `"ok"`.
    pub status: String,
    /// The server's version.
    pub version: String,
}

/// An execution: a run of the executor on a task.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct ExecutionView {
    /// Execution id.
    pub id: String,
    /// The task executed.
    pub task_id: String,
    /// Its state.
    pub status: ExecutionStatus,
    /// Why the run failed (e.g. the wrench limit), if it did.
    pub error: Option<String>,
    /// The run summary the executor reported (per planned CF: time, achieved CFs, RMS wrench
    /// error in W, max penetration), once finished.
    #[schema(value_type = Option<Object>)]
    pub summary: Option<serde_json::Value>,
    /// RFC 3339, UTC.
    pub created_at: String,
    /// RFC 3339, UTC.
    pub updated_at: String,
}

/// How an execution ended, posted by the executor.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct ExecutionFinish {
    /// `succeeded` or `failed`.
    pub status: ExecutionStatus,
    /// Why it failed.
    pub error: Option<String>,
    /// The run summary.
    #[schema(value_type = Option<Object>)]
    pub summary: Option<serde_json::Value>,
}

/// How many telemetry records were stored.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct TelemetryAccepted {
    /// Records in the batch.
    pub accepted: u64,
}
