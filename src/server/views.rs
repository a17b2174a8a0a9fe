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
/// their keys: an explicit path (has `path`, exactly as
/// `fixtures/cube_corner_demonstration.json`) or a planning task (has `models`, `start`,
/// `goal`, exactly as `fixtures/cube_corner.json`). Both refuse unknown fields.
#[derive(Debug, Deserialize, Serialize, ToSchema)]
#[serde(untagged)]
pub enum TaskBody {
    /// The compliant path is given; only the task generator runs.
    ExplicitPath(Box<ExplicitPathTaskBody>),
    /// Two models and the CFs to pass through; the whole pipeline runs.
    Planning(Box<PlanningTaskBody>),
}

/// A task whose compliant path is given explicitly (`crate::task::ExplicitPathTask`).
#[derive(Debug, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ExplicitPathTaskBody {
    /// A name for people.
    #[serde(default)]
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Norms and magnitudes (§4.1).
    pub magnitudes: MagnitudesBody,
    /// Rate and SVD threshold (the server's defaults for those left out).
    #[serde(default)]
    #[schema(schema_with = generator_settings)]
    pub generator: Option<serde_json::Value>,
    /// A label per contact formation, indexed by `cf_index`.
    #[serde(default)]
    pub contact_formations: Vec<String>,
    /// The compliant path `X_1..X_n`.
    pub path: Vec<PathPointBody>,
}

/// A task that plans from models (`crate::task::PlanningTask`).
#[derive(Debug, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct PlanningTaskBody {
    /// A name for people.
    #[serde(default)]
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// The manipulated object and the environment.
    pub models: ModelPairBody,
    /// The start CF: its principal contacts (feature ids or face names).
    pub start: Vec<PrincipalContactSpecBody>,
    /// CFs to pass through, in order.
    #[serde(default)]
    pub vias: Vec<Vec<PrincipalContactSpecBody>>,
    /// The goal CF.
    pub goal: Vec<PrincipalContactSpecBody>,
    /// A start pose in the start CF (else the graph's witness of it).
    #[serde(default)]
    #[schema(value_type = Option<crate::api::PoseInputDoc>)]
    pub start_pose: Option<serde_json::Value>,
    /// A goal pose in the goal CF (else the first pose reached in it).
    #[serde(default)]
    #[schema(value_type = Option<crate::api::PoseInputDoc>)]
    pub goal_pose: Option<serde_json::Value>,
    /// Norms and magnitudes (§4.1).
    pub magnitudes: MagnitudesBody,
    /// Rate and SVD threshold (the server's defaults for those left out).
    #[serde(default)]
    #[schema(schema_with = generator_settings)]
    pub generator: Option<serde_json::Value>,
    /// Planner settings (its defaults for those left out).
    #[serde(default)]
    #[schema(schema_with = planner_settings)]
    pub planner: Option<serde_json::Value>,
    /// Contact state graph settings (its defaults for those left out).
    #[serde(default)]
    #[schema(schema_with = graph_settings)]
    pub graph: Option<serde_json::Value>,
}

fn settings_ref(name: &str) -> utoipa::openapi::Ref {
    utoipa::openapi::Ref::from_schema_name(name)
}
fn generator_settings() -> utoipa::openapi::Ref {
    settings_ref("GeneratorSettings")
}
fn planner_settings() -> utoipa::openapi::Ref {
    settings_ref("PlannerSettings")
}
fn graph_settings() -> utoipa::openapi::Ref {
    settings_ref("GraphSettings")
}

/// The two models of a planning task: each a model id (a built-in name such as
/// `"cube_0.25"`, or a model stored with `POST /v1/models`) or an inline model.
#[derive(Debug, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ModelPairBody {
    /// The manipulated object (its own frame).
    pub moving: ModelRefBody,
    /// The environment (the task frame).
    pub fixed: ModelRefBody,
}

/// A model by id or inline.
#[derive(Debug, Deserialize, Serialize, ToSchema)]
#[serde(untagged)]
pub enum ModelRefBody {
    /// A built-in model name or a stored model's id.
    Id(String),
    /// The model itself.
    Inline(crate::model::PolyhedronData),
}

/// A principal contact as written by a user: a kind and two features, each a feature id
/// (`F3`, `E7`, `V0`) or a face name of its model (`floor`).
#[derive(Debug, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(as = PrincipalContactSpec)]
pub struct PrincipalContactSpecBody {
    /// `face-face`, `edge-face`, `vertex-face`, `face-edge`, `edge-edge` or `face-vertex`.
    pub kind: String,
    /// The feature of the moving object.
    pub moving: String,
    /// The feature of the environment.
    pub fixed: String,
}

/// The norms and magnitudes (§4.1): exactly one of `indirect` (magnitudes of the twist and
/// wrench components, §4.1.2) or `direct` (inertia, compliance and energies, §4.1.1).
#[derive(Debug, Deserialize, Serialize, ToSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
#[schema(as = Magnitudes)]
pub enum MagnitudesBody {
    /// §4.1.2 (eqs 6–11).
    Indirect(IndirectMagnitudesBody),
    /// §4.1.1.
    Direct(DirectMagnitudesBody),
}

/// Indirect specification of the norms (eqs 6–11, 45–48); every magnitude is positive.
#[derive(Debug, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(as = IndirectMagnitudes)]
pub struct IndirectMagnitudesBody {
    /// `f̄` (N), eq 45.
    #[schema(exclusive_minimum = 0.0)]
    pub force: f64,
    /// `τ̄` (N·m) at the reference point, eq 46.
    #[schema(exclusive_minimum = 0.0)]
    pub torque: f64,
    /// `v̄` (m/s) of the reference point, eq 47.
    #[schema(exclusive_minimum = 0.0)]
    pub speed: f64,
    /// `ω̄` (rad/s), eq 48.
    #[schema(exclusive_minimum = 0.0)]
    pub angular_speed: f64,
    /// `m` of eq 6 (kg, default 1).
    #[serde(default)]
    #[schema(exclusive_minimum = 0.0, nullable = false)]
    pub mass: Option<f64>,
    /// `c` of eq 9 (m/N, default 1).
    #[serde(default)]
    #[schema(exclusive_minimum = 0.0, nullable = false)]
    pub compliance: Option<f64>,
    /// The reference point `[x, y, z]` on the object (m, object frame; default its origin).
    #[serde(default)]
    #[schema(min_items = 3, max_items = 3, nullable = false)]
    pub reference_point: Option<[f64; 3]>,
}

/// Direct specification of the norms (§4.1.1): symmetric positive definite 6×6 matrices.
#[derive(Debug, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(as = DirectMagnitudes)]
pub struct DirectMagnitudesBody {
    /// `M` (row-major 6×6; kg, kg·m, kg·m² blocks).
    #[schema(value_type = Vec<[f64; 6]>, min_items = 6, max_items = 6)]
    pub inertia: Vec<[f64; 6]>,
    /// `C` (row-major 6×6; m/N, 1/N, 1/(N·m) blocks).
    #[schema(value_type = Vec<[f64; 6]>, min_items = 6, max_items = 6)]
    pub compliance: Vec<[f64; 6]>,
    /// `E_kin` (J).
    #[schema(exclusive_minimum = 0.0)]
    pub kinetic_energy: f64,
    /// `E_pot` (J), per wrench-controlled direction (eq 24).
    #[schema(exclusive_minimum = 0.0)]
    pub potential_energy: f64,
    /// The reference point `[x, y, z]` on the object (m, object frame; default its origin).
    #[serde(default)]
    #[schema(min_items = 3, max_items = 3, nullable = false)]
    pub reference_point: Option<[f64; 3]>,
}

/// One pose of an explicit path with its contact formation and elementary contacts.
#[derive(Debug, Deserialize, Serialize, ToSchema)]
pub struct PathPointBody {
    /// `X_i`: the object's pose in the task (environment) frame.
    pub pose: crate::api::PoseInputDoc,
    /// Index into `contact_formations`.
    pub cf_index: u64,
    /// The elementary contacts of the CF at this pose, in the task frame.
    pub contacts: Vec<ElementaryContactBody>,
}

/// One pose of a task's compliant path with its contact formation and elementary contacts
/// (as [`PathPointBody`], with the pose in the output form).
#[derive(Debug, Deserialize, Serialize, ToSchema)]
#[schema(as = PathPoint)]
pub struct PathPointView {
    /// `X_i`: the object's pose in the task (environment) frame.
    pub pose: crate::api::PoseDoc,
    /// Index into `contact_formations`.
    pub cf_index: u64,
    /// The elementary contacts of the CF at this pose, in the task frame.
    pub contacts: Vec<ElementaryContactBody>,
}

/// An elementary contact: a point and the unit normal from the environment towards the
/// object, both in the task (environment) frame.
#[derive(Debug, Deserialize, Serialize, ToSchema)]
#[schema(as = ElementaryContact)]
pub struct ElementaryContactBody {
    /// The contact point `[x, y, z]` (m).
    #[schema(min_items = 3, max_items = 3)]
    pub point: [f64; 3],
    /// The normal `[x, y, z]` (unit; from the environment towards the object).
    #[schema(min_items = 3, max_items = 3)]
    pub normal: [f64; 3],
}

/// The contact state graph of a planning task as JSON (the documentation of
/// `graph::GraphJson`): the CFs generated and the arcs between them.
#[derive(Debug, Deserialize, Serialize, ToSchema)]
#[schema(as = ContactStateGraph)]
pub struct GraphView {
    /// True when a limit (`graph.max_nodes`, `graph.max_duration_s`) stopped generation early.
    pub partial: bool,
    /// What the node and arc sets are guaranteed to be (`graph::export::GUARANTEE`).
    pub guarantee: String,
    /// The nodes in index order.
    pub nodes: Vec<GraphNodeView>,
    /// The arcs (each joins two nodes whose CFs a motion links).
    pub arcs: Vec<GraphArcView>,
}

/// One node of the contact state graph: a contact formation.
#[derive(Debug, Deserialize, Serialize, ToSchema)]
#[schema(as = ContactStateGraphNode)]
pub struct GraphNodeView {
    /// Node index.
    pub id: u64,
    /// The CF with face names where the models give them.
    pub label: String,
    /// The CF's principal contacts, with feature ids.
    pub principal_contacts: Vec<crate::api::PrincipalContactDoc>,
    /// `dim W`.
    #[schema(minimum = 0, maximum = 6)]
    pub dim_wrench: u64,
    /// `dim T`.
    #[schema(minimum = 0, maximum = 6)]
    pub dim_twist: u64,
    /// A pose of the object in exactly this CF (task frame).
    pub witness: crate::api::PoseDoc,
    /// The witness's clearance (m): every feature pair not in the CF is farther apart than
    /// this, every PC touches at least this far inside its features (capped at `0.05 L`).
    #[schema(minimum = 0)]
    pub witness_margin: f64,
}

/// One arc of the contact state graph, with the motion that shows it.
#[derive(Debug, Deserialize, Serialize, ToSchema)]
#[schema(as = ContactStateGraphArc)]
pub struct GraphArcView {
    /// One end (a node id).
    pub from: u64,
    /// The other end.
    pub to: u64,
    /// The poses of the evidence motion (task frame).
    pub evidence: Vec<crate::api::PoseDoc>,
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
                    rest_s: s.rest_s,
                    expected_settle_s: s.settle.map(|x| x.expected_s),
                    settle_max_wait_s: s.settle.map(|x| x.max_wait_s),
                    guard: s.guard.map(|g| crate::api::GuardLimits {
                        max_wait_s: g.max_wait_s,
                        approach_speed: g.approach_speed,
                        gap: g.gap,
                    }),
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
    /// The model as stored.
    #[schema(value_type = crate::model::PolyhedronData)]
    pub model: serde_json::Value,
    /// Creation time (RFC 3339, UTC).
    #[schema(format = DateTime)]
    pub created_at: String,
}

/// The problem stored for a failed task, as JSON text.
pub fn problem_json(p: &Problem) -> String {
    serde_json::to_string(p).unwrap_or_else(|_| "{}".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 14 item 2: the summary reports per CF the planned time, the expected settle time
    /// and the guard limits, from the time law (the planned cube-corner task: its approaches
    /// are guarded).
    #[test]
    fn the_summary_reports_settle_times_and_guard_limits_per_cf() {
        let spec =
            crate::task::TaskSpec::from_json(include_str!("../../fixtures/cube_corner.json"))
                .unwrap();
        let ctg = spec.generate().unwrap();
        let summary = TaskSummary::new(CfNames::default(), &ctg, &[]);
        let json = serde_json::to_value(&summary).unwrap();
        let spans = ctg.cf_spans();
        let cfs = json["contact_formations"].as_array().unwrap();
        assert_eq!(cfs.len(), spans.len());
        let mut guarded = 0;
        for (cf, span) in cfs.iter().zip(&spans) {
            let duration = cf["duration"].as_f64().unwrap();
            assert_eq!(cf["rest_s"].as_f64().unwrap(), span.rest_s);
            match span.settle {
                Some(s) => {
                    let expected = cf["expected_settle_s"].as_f64().unwrap();
                    assert_eq!(expected, s.expected_s);
                    assert!(expected > 0.0 && expected <= duration + 1e-9, "{cf}");
                    assert_eq!(cf["settle_max_wait_s"].as_f64().unwrap(), s.max_wait_s);
                }
                None => assert!(cf.get("expected_settle_s").is_none(), "{cf}"),
            }
            match span.guard {
                Some(g) => {
                    guarded += 1;
                    assert_eq!(cf["guard"]["max_wait_s"].as_f64().unwrap(), g.max_wait_s);
                    assert_eq!(
                        cf["guard"]["approach_speed"].as_f64().unwrap(),
                        g.approach_speed
                    );
                    assert_eq!(cf["guard"]["gap"].as_f64().unwrap(), g.gap);
                    assert!(g.max_wait_s > 0.0);
                }
                None => assert!(cf.get("guard").is_none(), "{cf}"),
            }
        }
        assert!(guarded > 0, "{json}");
        // It reads back as the API type.
        let back: TaskSummary = serde_json::from_value(json).unwrap();
        assert_eq!(back.contact_formations.len(), spans.len());
    }
}
