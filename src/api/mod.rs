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

mod replan;
pub use replan::{ReplanReason, ReplanRecord, ReplanRequest};
mod setpoint_doc;
pub use setpoint_doc::{
    BlendDoc, GuardDoc, PoseDoc, PoseInputDoc, PrincipalContactDoc, QuaternionDoc,
    QuaternionInputDoc, SetpointDoc, SettleDoc, SubspacesDoc, TwistDoc, WrenchDoc,
};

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
    #[schema(minimum = 0.0, maximum = 1.0)]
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
    #[schema(format = DateTime)]
    pub created_at: String,
    /// Last change (RFC 3339, UTC).
    #[schema(format = DateTime)]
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
    #[schema(value_type = Option<Vec<PrincipalContactDoc>>, nullable = false)]
    pub pcs: Option<Vec<PrincipalContact>>,
    /// `dim W`: force-controlled directions.
    pub dim_wrench: u64,
    /// `dim T = 6 − dim W`: velocity-controlled directions.
    pub dim_twist: u64,
    /// Number of path segments spent in it.
    pub segment_count: u64,
    /// When it starts (s).
    pub start_time: f64,
    /// Time spent in it (s): its planned time, the rest below included.
    pub duration: f64,
    /// Of that, the rest at its last pose for the wrench to settle (s).
    #[serde(default)]
    pub rest_s: f64,
    /// The time (s) the time law expects its wrench to take to settle, dwell included, from
    /// its contact (already allowed for in `duration`; absent for the start CF's empty span).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(nullable = false)]
    pub expected_settle_s: Option<f64>,
    /// The longest settle hold (s) its end's `settle` condition allows.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(nullable = false)]
    pub settle_max_wait_s: Option<f64>,
    /// The limits of the guard of its first segment, when entering it makes a contact.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(nullable = false)]
    pub guard: Option<GuardLimits>,
}

/// The limits of a CF's guarded entry (the stream's `guard` without its contacts).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct GuardLimits {
    /// Longest hold (s) at the guarded segment's end.
    pub max_wait_s: f64,
    /// Expected speed (m/s) at which the force loop closes the gap (0: not predicted).
    pub approach_speed: f64,
    /// Largest gap (m) to the new contact at the segment's start.
    pub gap: f64,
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
    #[schema(value_type = Option<Vec<Vec<PrincipalContactDoc>>>, nullable = false)]
    pub principal_contacts: Option<Vec<Vec<PrincipalContact>>>,
    /// The poses in path order.
    #[schema(value_type = Vec<crate::server::views::PathPointView>)]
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
    #[schema(minimum = 0.0, maximum = 1.0)]
    pub progress: f64,
}

/// One server-sent event of `GET /v1/tasks/{id}/events`. On the wire (`text/event-stream`)
/// each is two lines and a blank one, `event: status` and `data: <TaskEvent as JSON>`; lines
/// starting with `:` are keep-alive comments.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct StatusEventFrame {
    /// The event's name (its `event:` line): always `status`.
    #[schema(schema_with = status_event_name)]
    pub event: String,
    /// The event's data (its `data:` line): a `TaskEvent` as JSON text.
    #[schema(schema_with = status_event_data)]
    pub data: String,
}

/// The `data:` line of a status event: JSON text holding a `TaskEvent`.
fn status_event_data() -> utoipa::openapi::schema::Object {
    utoipa::openapi::schema::ObjectBuilder::new()
        .schema_type(utoipa::openapi::schema::Type::String)
        .description(Some("A `TaskEvent` as JSON text."))
        .content_media_type("application/json")
        .content_schema(Some(utoipa::openapi::Ref::from_schema_name("TaskEvent")))
        .build()
}

/// The one event name of the events stream.
fn status_event_name() -> utoipa::openapi::schema::Object {
    utoipa::openapi::schema::ObjectBuilder::new()
        .schema_type(utoipa::openapi::schema::Type::String)
        .enum_values(Some(["status"]))
        .build()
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
    #[schema(value_type = Option<ExecutionSummary>)]
    pub summary: Option<serde_json::Value>,
    /// Creation time (RFC 3339, UTC).
    #[schema(format = DateTime)]
    pub created_at: String,
    /// Last change (RFC 3339, UTC).
    #[schema(format = DateTime)]
    pub updated_at: String,
    /// Its replans (`POST /v1/executions/{id}/replan`), oldest first.
    #[serde(default)]
    pub replans: Vec<ReplanRecord>,
}

/// How an execution ended, posted by the executor.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct ExecutionFinish {
    /// `succeeded` or `failed` (`running` and `abandoned` are the server's states; a finish
    /// with them is refused with 400).
    #[schema(schema_with = finish_status)]
    pub status: ExecutionStatus,
    /// Why it failed.
    #[serde(default)]
    pub error: Option<String>,
    /// The run summary (checked against [`ExecutionSummary`]; 400 when it does not fit).
    #[serde(default)]
    #[schema(value_type = Option<ExecutionSummary>)]
    pub summary: Option<serde_json::Value>,
}

/// The statuses an executor may finish an execution with.
fn finish_status() -> utoipa::openapi::schema::Object {
    utoipa::openapi::schema::ObjectBuilder::new()
        .schema_type(utoipa::openapi::schema::Type::String)
        .enum_values(Some(["succeeded", "failed"]))
        .description(Some("How the run ended."))
        .build()
}

/// The run summary an executor reports with its finish (the JSON of
/// `executor::RunSummary`). The server checks the types of the fields it knows and keeps
/// the summary as sent; fields are optional so that executors of other versions are heard.
/// Numbers that are undefined for a run (an RMS over no samples) are `null`.
#[derive(Debug, Clone, Default, Serialize, Deserialize, ToSchema)]
pub struct ExecutionSummary {
    /// Per planned CF, in path order (only CFs the stream reached).
    #[serde(default)]
    pub cfs: Vec<CfReportDoc>,
    /// Control ticks run.
    #[serde(default)]
    pub ticks: u64,
    /// Simulated time (s).
    #[serde(default)]
    pub sim_time: f64,
    /// Wall-clock time of the loop (s).
    #[serde(default)]
    pub wall_time: f64,
    /// Ticks with the arm stopped (watchdog or lost connection).
    #[serde(default)]
    pub stopped_ticks: u64,
    /// Ticks with a guarded hold.
    #[serde(default)]
    pub guarded_ticks: u64,
    /// The sequence of distinct CFs recognised (consecutive repeats and transients merged).
    #[serde(default)]
    pub achieved_sequence: Vec<String>,
    /// CFs recognised only briefly, each `[label, time first seen (s)]`.
    #[serde(default)]
    #[schema(schema_with = label_fraction_pairs)]
    pub transients: Vec<(String, f64)>,
    /// Whether `achieved_sequence` is the planned CF sequence.
    #[serde(default)]
    pub sequence_as_planned: bool,
    /// Deepest penetration over the run (m).
    #[serde(default)]
    pub max_penetration: Option<f64>,
    /// Largest measured force (N).
    #[serde(default)]
    pub max_force: Option<f64>,
    /// Whether every planned CF was reached.
    #[serde(default)]
    pub all_reached: bool,
    /// Whether the goal CF (the last planned one, of the last plan followed) was reached.
    #[serde(default)]
    pub goal_reached: bool,
    /// The replans of the run, in order.
    #[serde(default)]
    pub replans: Vec<ReplanDoc>,
}

/// One replan of a run summary (the JSON of `executor::ReplanEvent`).
#[derive(Debug, Clone, Default, Serialize, Deserialize, ToSchema)]
#[schema(as = RunReplan)]
pub struct ReplanDoc {
    /// The run's simulated time of the replan (s).
    #[serde(default)]
    pub t: f64,
    /// Why (`deviation`, `guard-timeout`, `wrench-limit`, `manual`).
    #[serde(default)]
    pub reason: String,
    /// The recognised CF planned from (its label).
    #[serde(default)]
    pub from_cf: String,
    /// The new task's id (`null` when the server refused the replan).
    #[serde(default)]
    pub task_id: Option<String>,
}

/// One planned CF of a run summary (the JSON of `executor::CfReport`).
#[derive(Debug, Clone, Default, Serialize, Deserialize, ToSchema)]
#[schema(as = CfReport)]
pub struct CfReportDoc {
    /// Index of the planned CF.
    #[serde(default)]
    pub cf_index: u64,
    /// Its label.
    #[serde(default)]
    pub label: String,
    /// `dim W`.
    #[serde(default)]
    #[schema(minimum = 0, maximum = 6)]
    pub dim_wrench: u64,
    /// `dim T`.
    #[serde(default)]
    #[schema(minimum = 0, maximum = 6)]
    pub dim_twist: u64,
    /// Simulated time spent on its setpoints (s), holds included.
    #[serde(default)]
    pub time_in_cf: f64,
    /// Each CF recognised during it, `[label, fraction of recognitions]`.
    #[serde(default)]
    #[schema(schema_with = label_fraction_pairs)]
    pub achieved: Vec<(String, f64)>,
    /// Whether the planned CF was recognised at some tick.
    #[serde(default)]
    pub reached: bool,
    /// Fraction of recognitions that matched the planned CF.
    #[serde(default)]
    pub match_fraction: Option<f64>,
    /// RMS of the force part of `P_W (w_d − w_m)` over the CF (N); `null` without samples.
    #[serde(default)]
    pub rms_force_error_w: Option<f64>,
    /// RMS of the torque part (N·m); `null` without samples.
    #[serde(default)]
    pub rms_torque_error_w: Option<f64>,
    /// The force RMS after settling (N); `null` without settled samples.
    #[serde(default)]
    pub rms_force_error_w_settled: Option<f64>,
    /// The torque RMS after settling (N·m); `null` without settled samples.
    #[serde(default)]
    pub rms_torque_error_w_settled: Option<f64>,
    /// Deepest penetration (m).
    #[serde(default)]
    pub max_penetration: Option<f64>,
    /// Simulated time a guarded transition held its setpoint (s), if it did.
    #[serde(default)]
    pub guard_hold: Option<f64>,
    /// Whether the guard gave up before the CF was recognised.
    #[serde(default)]
    pub guard_timed_out: bool,
}

/// `[[label, number], …]`: pairs of a CF label and a number.
fn label_fraction_pairs() -> utoipa::openapi::schema::Array {
    use utoipa::openapi::schema::{ArrayBuilder, ObjectBuilder, Type};
    let pair = ArrayBuilder::new()
        .prefix_items([
            ObjectBuilder::new().schema_type(Type::String).build(),
            ObjectBuilder::new().schema_type(Type::Number).build(),
        ])
        .items(ObjectBuilder::new().schema_type(Type::Number))
        .min_items(Some(2))
        .max_items(Some(2));
    ArrayBuilder::new().items(pair).build()
}

/// One telemetry record as the server reads it (OpenAPI schema `TelemetryRecordInput`): an
/// object with at least an integer `tick` (unique per execution; a resent tick replaces the
/// earlier record), its other fields kept as sent. The executor posts the whole
/// [`crate::executor::TelemetryRecord`] (the typed schema `TelemetryRecord`, which
/// `GET /v1/executions/{id}/telemetry` documents); the server checks only the `tick`, so the
/// request schema is the lenient one.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct TelemetryRecord {
    /// The control tick.
    pub tick: u64,
    /// The record's other fields, as sent.
    #[serde(flatten)]
    pub rest: serde_json::Map<String, serde_json::Value>,
}

impl utoipa::PartialSchema for TelemetryRecord {
    fn schema() -> utoipa::openapi::RefOr<utoipa::openapi::schema::Schema> {
        use utoipa::openapi::schema::{
            AdditionalProperties, KnownFormat, ObjectBuilder, SchemaFormat, Type,
        };
        ObjectBuilder::new()
            .schema_type(Type::Object)
            .description(Some(
                "A telemetry record as posted: an integer `tick` (unique per execution; a resent \
                 tick replaces the earlier record) and any other fields, kept as sent. \
                 `cfplan execute` posts the whole `TelemetryRecord` (the typed schema that \
                 `GET /v1/executions/{id}/telemetry` serves: header {stamp, frame_id}, pose, \
                 twists, wrenches, typed `planned_cf` / `achieved_cf`).",
            ))
            .property(
                "tick",
                ObjectBuilder::new()
                    .schema_type(Type::Integer)
                    .format(Some(SchemaFormat::KnownFormat(KnownFormat::Int64)))
                    .minimum(Some(0))
                    .description(Some("The control tick.")),
            )
            .required("tick")
            .additional_properties(Some(
                AdditionalProperties::<utoipa::openapi::schema::Schema>::FreeForm(true),
            ))
            .build()
            .into()
    }
}

impl ToSchema for TelemetryRecord {
    fn name() -> std::borrow::Cow<'static, str> {
        "TelemetryRecordInput".into()
    }
}

/// How many telemetry records were stored.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct TelemetryAccepted {
    /// Records in the batch.
    pub accepted: u64,
}
