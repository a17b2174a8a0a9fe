//! The server's side of the JSON bodies: the request documentation, the model view, and the
//! constructors of the wire types of [`crate::api`] (re-exported here) from the store and the
//! library's results.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

pub use crate::api::{
    CfSummary, Created, Health, NormsView, PathView, RobustnessView, SetpointDoc, SetpointPage,
    TaskEvent, TaskModelsView, TaskPage, TaskSummary, TaskView,
};

use super::problem::Problem;
use super::store::TaskRow;
use crate::contact::PrincipalContact;
use crate::planner::TransitionBound;
use crate::task_generator::{CompliantTask, Norms};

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

impl From<&Norms> for NormsView {
    fn from(n: &Norms) -> Self {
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

/// What [`TaskSummary::new`] labels the CFs with, indexed by CF index.
#[derive(Debug, Clone, Copy, Default)]
pub struct CfNames<'a> {
    /// A label per CF.
    pub labels: &'a [String],
    /// The principal contacts of each CF as text with face names (planning tasks; empty for
    /// an explicit path).
    pub pc_labels: &'a [Vec<String>],
    /// The principal contacts of each CF, typed (planning tasks; empty for an explicit path).
    pub pcs: &'a [Vec<PrincipalContact>],
}

impl TaskSummary {
    /// The summary of a generated task; `names` name the CFs by index and `bounds` are the
    /// planned path's robustness bounds (empty for an explicit path).
    pub fn new(names: CfNames<'_>, ctg: &CompliantTask, bounds: &[TransitionBound]) -> Self {
        Self {
            contact_formations: ctg
                .cf_spans()
                .iter()
                .map(|s| CfSummary {
                    cf_index: s.cf_index as u64,
                    label: names
                        .labels
                        .get(s.cf_index)
                        .cloned()
                        .unwrap_or_else(|| format!("CF{}", s.cf_index + 1)),
                    principal_contacts: names
                        .pc_labels
                        .get(s.cf_index)
                        .cloned()
                        .unwrap_or_default(),
                    pcs: names.pcs.get(s.cf_index).cloned(),
                    dim_wrench: s.dim_wrench as u64,
                    dim_twist: 6 - s.dim_wrench.min(6) as u64,
                    segment_count: s.segment_count as u64,
                    start_time: s.start_time,
                    duration: s.duration,
                })
                .collect(),
            norms: NormsView::from(ctg.norms()),
            robustness: bounds.iter().map(RobustnessView::from).collect(),
            setpoint_count: ctg.setpoint_count(),
            duration: ctg.duration(),
            rate_hz: ctg.config().rate_hz,
        }
    }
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

/// The problem stored for a failed task, as JSON text.
pub fn problem_json(p: &Problem) -> String {
    serde_json::to_string(p).unwrap_or_else(|_| "{}".into())
}
