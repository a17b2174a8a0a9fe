//! The JSON bodies of the API (request documentation and responses), built from library types.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::problem::Problem;
use super::store::{TaskRow, TaskStatus};
use crate::planner::TransitionBound;
use crate::task_generator::{CompliantTask, Norms, PathPoint, Setpoint};

/// A task as posted (documentation of the request body), in one of two forms recognised by
/// their keys:
/// - planning (`models`, `start`, `vias`, `goal`, `start_pose`, `goal_pose`, `planner`,
///   `graph`, `magnitudes`, `generator`), exactly as `fixtures/cube_corner.json`: models inline
///   or by id (built-in or stored with `POST /v1/models`), CFs as lists of principal contacts;
/// - explicit path (`path`, `contact_formations`, `magnitudes`, `generator`), exactly as
///   `fixtures/cube_corner_demonstration.json`.
///
/// The schema below documents the explicit-path form's fields; the planning form is accepted
/// as documented in `fixtures/README.md`.
#[derive(Debug, Deserialize, Serialize, ToSchema)]
pub struct TaskBody {
    /// A name for people.
    #[schema(nullable = false)]
    pub name: Option<String>,
    /// Free text.
    #[schema(nullable = false)]
    pub description: Option<String>,
    /// Norms (§4.1): `{"indirect": {"force", "torque", "speed", "angular_speed", …}}` or
    /// `{"direct": {"inertia", "compliance", "kinetic_energy", "potential_energy", …}}`.
    #[schema(value_type = Object)]
    pub magnitudes: serde_json::Value,
    /// Generator configuration: `{"rate_hz": 100}`.
    #[schema(value_type = Object, nullable = false)]
    pub generator: Option<serde_json::Value>,
    /// A label per contact formation, indexed by `cf_index`.
    #[schema(nullable = false)]
    pub contact_formations: Option<Vec<String>>,
    /// The compliant path `X_1..X_n`.
    pub path: Vec<PathPointBody>,
}

/// One pose of an explicit path.
#[derive(Debug, Deserialize, Serialize, ToSchema)]
pub struct PathPointBody {
    /// `{"position": [x, y, z], "orientation": [qx, qy, qz, qw]}`.
    #[schema(value_type = Object)]
    pub pose: serde_json::Value,
    /// Index into `contact_formations`.
    pub cf_index: u64,
    /// Elementary contacts `{"point": [x, y, z], "normal": [x, y, z]}`.
    #[schema(value_type = Vec<Object>)]
    pub contacts: Vec<serde_json::Value>,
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
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Problem, nullable = false)]
    pub error: Option<serde_json::Value>,
    /// The result (when `status` is `succeeded`).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(nullable = false)]
    pub summary: Option<TaskSummary>,
    /// Creation time (RFC 3339, UTC).
    pub created_at: String,
    /// Last change (RFC 3339, UTC).
    pub updated_at: String,
}

impl TaskView {
    /// The view of a stored task.
    pub fn from_row(row: &TaskRow) -> Self {
        Self {
            id: row.id.clone(),
            name: row.name.clone(),
            status: row.status,
            progress: row.progress,
            error: row
                .error
                .as_deref()
                .and_then(|e| serde_json::from_str(e).ok()),
            summary: row
                .summary
                .as_deref()
                .and_then(|s| serde_json::from_str(s).ok()),
            created_at: row.created_at.clone(),
            updated_at: row.updated_at.clone(),
        }
    }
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

impl From<&TransitionBound> for RobustnessView {
    fn from(b: &TransitionBound) -> Self {
        Self {
            from: b.from as u64,
            to: b.to as u64,
            translation: b.translation,
            rotation: b.rotation,
        }
    }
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

impl NormsView {
    fn new(n: &Norms) -> Self {
        let rows = |m: &crate::se3::Matrix6| {
            (0..6)
                .map(|r| (0..6).map(|c| m[(r, c)]).collect())
                .collect()
        };
        Self {
            kinetic_energy: n.kinetic_energy,
            potential_energy: n.potential_energy,
            twist_length: n.twist_length,
            wrench_length: n.wrench_length,
            inertia: rows(&n.inertia),
            compliance: rows(&n.compliance),
            reference_point: [
                n.reference_point.x,
                n.reference_point.y,
                n.reference_point.z,
            ],
        }
    }
}

impl TaskSummary {
    /// The summary of a generated task; `labels` name the CFs by index, `pcs` list their
    /// principal contacts and `bounds` are the planned path's robustness bounds (both empty
    /// for an explicit path).
    pub fn new(
        labels: &[String],
        pcs: &[Vec<String>],
        ctg: &CompliantTask,
        bounds: &[TransitionBound],
    ) -> Self {
        Self {
            contact_formations: ctg
                .cf_spans()
                .iter()
                .map(|s| CfSummary {
                    cf_index: s.cf_index as u64,
                    label: labels
                        .get(s.cf_index)
                        .cloned()
                        .unwrap_or_else(|| format!("CF{}", s.cf_index + 1)),
                    principal_contacts: pcs.get(s.cf_index).cloned().unwrap_or_default(),
                    dim_wrench: s.dim_wrench as u64,
                    dim_twist: 6 - s.dim_wrench.min(6) as u64,
                    segment_count: s.segment_count as u64,
                    start_time: s.start_time,
                    duration: s.duration,
                })
                .collect(),
            norms: NormsView::new(ctg.norms()),
            robustness: bounds.iter().map(RobustnessView::from).collect(),
            setpoint_count: ctg.setpoint_count(),
            duration: ctg.duration(),
            rate_hz: ctg.config().rate_hz,
        }
    }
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
/// wrench and the force/velocity subspaces of one controller tick.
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
}

/// A page of setpoints (the JSON form of the stream, for generated clients).
#[derive(Debug, Serialize, ToSchema)]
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
#[derive(Debug, Serialize, ToSchema)]
pub struct PathView {
    /// Task id.
    pub id: String,
    /// Labels of the contact formations, indexed by `cf_index`.
    pub contact_formations: Vec<String>,
    /// The poses in path order.
    #[schema(value_type = Vec<PathPointBody>)]
    pub path: Vec<PathPoint>,
}

/// A planned path as stored with a succeeded planning task: a label per CF and the poses, the
/// `contact_formations` and `path` of the equivalent explicit-path task.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PathDoc {
    /// Labels of the contact formations, indexed by `cf_index`.
    pub contact_formations: Vec<String>,
    /// The poses in path order.
    pub path: Vec<PathPoint>,
}

/// A stored model.
#[derive(Debug, Serialize, ToSchema)]
pub struct ModelView {
    /// Model id.
    pub id: String,
    /// The model's name.
    pub name: String,
    /// Number of vertices.
    pub vertices: u64,
    /// Number of edges.
    pub edges: u64,
    /// Number of faces.
    pub faces: u64,
    /// Volume (m³).
    pub volume: f64,
    /// The model as stored (`vertices`, `faces`, `face_names`).
    #[schema(value_type = Object)]
    pub model: serde_json::Value,
    /// Creation time (RFC 3339, UTC).
    pub created_at: String,
}

/// The two models of a planning task, as resolved for it (a built-in name, a stored model or
/// the inline model): what the planner planned with and what an executor should simulate.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct TaskModelsView {
    /// The manipulated object, in its own frame.
    pub moving: crate::model::PolyhedronData,
    /// The environment, in the task frame.
    pub fixed: crate::model::PolyhedronData,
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

/// The problem stored for a failed task, as JSON text.
pub fn problem_json(p: &Problem) -> String {
    serde_json::to_string(p).unwrap_or_else(|_| "{}".into())
}
