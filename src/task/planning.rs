//! [`PlanningTask`]: two models and the contact formations to pass through; the whole pipeline
//! runs (graph → plan → task generator).

use serde::{Deserialize, Serialize};

use crate::contact::{ContactError, ContactFormation, PrincipalContactSpec};
use crate::model::{ModelError, Polyhedron, PolyhedronData};
use crate::planner::StepLimits;
use crate::se3::PoseJson;
use crate::task_generator::{GeneratorConfig, MagnitudeSpec};

/// A task that plans from models (paper §7.2's experiment is one).
///
/// ```json
/// {"name": "…", "models": {"moving": "cube_0.25", "fixed": "corner"},
///  "start": [{"kind": "face-face", "moving": "bottom", "fixed": "floor"}, …],
///  "vias": [[…], …], "goal": […],
///  "magnitudes": {"indirect": {…}}, "planner": {"steps": {"translation": 0.03, "rotation": 0.0873}}}
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanningTask {
    /// A name for people.
    #[serde(default)]
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// The manipulated object and the environment.
    pub models: ModelPair,
    /// The start CF: its principal contacts (feature ids or face names).
    pub start: Vec<PrincipalContactSpec>,
    /// CFs to pass through, in order.
    #[serde(default)]
    pub vias: Vec<Vec<PrincipalContactSpec>>,
    /// The goal CF.
    pub goal: Vec<PrincipalContactSpec>,
    /// A start pose in the start CF (else the graph's witness of it).
    #[serde(default)]
    pub start_pose: Option<PoseJson>,
    /// A goal pose in the goal CF (else the first pose reached in it).
    #[serde(default)]
    pub goal_pose: Option<PoseJson>,
    /// Norms and magnitudes (§4.1).
    pub magnitudes: MagnitudeSpec,
    /// Rate and SVD threshold.
    #[serde(default)]
    pub generator: GeneratorConfig,
    /// Planner settings.
    #[serde(default)]
    pub planner: PlannerSpec,
    /// Graph generation settings.
    #[serde(default)]
    pub graph: GraphSpec,
}

/// The two models: each a model id (a built-in fixture name such as `"cube_0.25"`, or a model
/// stored on the server) or an inline model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelPair {
    /// The manipulated object (its own frame).
    pub moving: ModelRef,
    /// The environment (the task frame).
    pub fixed: ModelRef,
}

/// A model by id or inline.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ModelRef {
    /// An id: a built-in model name or a stored model's id.
    Id(String),
    /// The model itself.
    Inline(PolyhedronData),
}

/// Planner settings of a task.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlannerSpec {
    /// Δtrans and Δrot (eqs 43–44).
    pub steps: StepLimits,
    /// Seed of the planner's random choices.
    pub seed: u64,
    /// Time budget of the planner (s).
    pub time_budget_s: f64,
    /// PRM samples within one CF.
    pub prm_samples: usize,
    /// Shortcut attempts per motion within a CF (0: no shortcutting).
    pub shortcut_iterations: usize,
    /// Gap (m) between the last pose before a new contact and the first with it (§6.2).
    pub approach_gap: f64,
    /// Length (m) of the step that releases contacts (transition to a less constrained CF).
    pub release_step: f64,
}

impl Default for PlannerSpec {
    fn default() -> Self {
        Self {
            steps: StepLimits::default(),
            seed: 0,
            time_budget_s: 30.0,
            prm_samples: 200,
            shortcut_iterations: 100,
            approach_gap: 0.003,
            release_step: 0.01,
        }
    }
}

/// Graph generation settings of a task.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GraphSpec {
    /// Seed of the generation's random choices.
    pub seed: u64,
    /// Node limit.
    pub max_nodes: usize,
    /// Time limit (s).
    pub max_duration_s: f64,
    /// The most PCs one relaxing motion may relax.
    pub max_simultaneous_relaxations: usize,
}

impl GraphSpec {
    /// The generation options these settings stand for (the rest at their defaults).
    pub fn options(&self) -> crate::graph::GraphOptions {
        crate::graph::GraphOptions {
            seed: self.seed,
            max_nodes: self.max_nodes,
            max_duration: super::seconds(self.max_duration_s),
            max_simultaneous_relaxations: self.max_simultaneous_relaxations,
            ..crate::graph::GraphOptions::default()
        }
    }
}

impl Default for GraphSpec {
    fn default() -> Self {
        Self {
            seed: 0,
            max_nodes: 5000,
            max_duration_s: 60.0,
            max_simultaneous_relaxations: 3,
        }
    }
}

/// Built-in models: the fixtures in `fixtures/models/`, by file stem.
pub const BUILTIN_MODELS: &[(&str, &str)] = &[
    (
        "cube_0.25",
        include_str!("../../fixtures/models/cube_0.25.json"),
    ),
    ("corner", include_str!("../../fixtures/models/corner.json")),
    (
        "peg_square",
        include_str!("../../fixtures/models/peg_square.json"),
    ),
    (
        "block_with_hole",
        include_str!("../../fixtures/models/block_with_hole.json"),
    ),
    (
        "l_block",
        include_str!("../../fixtures/models/l_block.json"),
    ),
    ("slot", include_str!("../../fixtures/models/slot.json")),
    ("prism", include_str!("../../fixtures/models/prism.json")),
    ("table", include_str!("../../fixtures/models/table.json")),
];

/// Why a planning task's models or CFs cannot be resolved.
#[derive(Debug, thiserror::Error)]
pub enum ResolveError {
    /// A model id names nothing.
    #[error(
        "unknown model id {id:?} for the {role} model; built-in models are {builtin}, or store \
         one with POST /v1/models",
        builtin = BUILTIN_MODELS.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
    )]
    UnknownModel {
        /// "moving" or "fixed".
        role: &'static str,
        /// The id given.
        id: String,
    },
    /// A model is invalid.
    #[error("the {role} model is invalid: {source}")]
    InvalidModel {
        /// "moving" or "fixed".
        role: &'static str,
        /// What is wrong with it.
        source: ModelError,
    },
    /// A CF names a feature that does not exist or does not fit.
    #[error("{role} contact formation: {source}")]
    Contact {
        /// "start", "via 1", "goal".
        role: String,
        /// What is wrong.
        source: ContactError,
    },
}

impl PlanningTask {
    /// Builds the two models, looking ids up first in `lookup` (e.g. the server's store), then
    /// among the built-in models.
    pub fn resolve_models(
        &self,
        lookup: &dyn Fn(&str) -> Option<PolyhedronData>,
    ) -> Result<(Polyhedron, Polyhedron), ResolveError> {
        let build = |role: &'static str, r: &ModelRef| -> Result<Polyhedron, ResolveError> {
            let data = match r {
                ModelRef::Inline(d) => d.clone(),
                ModelRef::Id(id) => match lookup(id) {
                    Some(d) => d,
                    None => {
                        let text = BUILTIN_MODELS
                            .iter()
                            .find(|(n, _)| n == id)
                            .map(|(_, t)| *t)
                            .ok_or_else(|| ResolveError::UnknownModel {
                                role,
                                id: id.clone(),
                            })?;
                        serde_json::from_str(text).expect("built-in models are valid JSON")
                    }
                },
            };
            Polyhedron::new(data).map_err(|source| ResolveError::InvalidModel { role, source })
        };
        Ok((
            build("moving", &self.models.moving)?,
            build("fixed", &self.models.fixed)?,
        ))
    }

    /// The start, via and goal CFs, resolved against the models.
    #[allow(clippy::type_complexity)]
    pub fn resolve_formations(
        &self,
        moving: &Polyhedron,
        fixed: &Polyhedron,
    ) -> Result<(ContactFormation, Vec<ContactFormation>, ContactFormation), ResolveError> {
        let one = |role: String, specs: &[PrincipalContactSpec]| {
            ContactFormation::resolve(specs.iter(), moving, fixed)
                .map_err(|source| ResolveError::Contact { role, source })
        };
        let start = one("start".into(), &self.start)?;
        let vias = self
            .vias
            .iter()
            .enumerate()
            .map(|(i, v)| one(format!("via {}", i + 1), v))
            .collect::<Result<Vec<_>, _>>()?;
        let goal = one("goal".into(), &self.goal)?;
        Ok((start, vias, goal))
    }
}
