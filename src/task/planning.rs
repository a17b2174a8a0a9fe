//! [`PlanningTask`]: two models and the contact formations to pass through; the whole pipeline
//! runs (graph → plan → task generator).

use serde::{Deserialize, Serialize};

use std::path::PathBuf;
use std::time::Duration;

use super::TaskError;
use crate::contact::{ContactError, ContactFormation, PrincipalContactSpec};
use crate::graph::GraphOptions;
use crate::model::import::load_in;
use crate::model::{LengthUnit, ModelError, ModelFormat, ModelOptions, Polyhedron, PolyhedronData};
use crate::planner::PlannerOptions;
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
    /// A start pose in the start CF (task frame: the fixed model's). Without it the path
    /// starts at the start CF's robust pose with the largest clearance of the features not in
    /// contact: among the graph's witness of the start CF and 8 robust poses spread over its
    /// manifold (seeded by `planner.seed`: the same task gives the same pose), the first
    /// whose clearance (the largest distance at which every other feature pair is still
    /// clear, up to 5 % of the object's size) exceeds every earlier one's by 10 %. Give the
    /// pose when it matters where in the CF the object starts. A pose outside the start CF is
    /// refused (422 `pose-not-in-contact-formation`) with the distance and angle by which it
    /// misses the CF and the contact that fails.
    #[serde(default)]
    pub start_pose: Option<PoseJson>,
    /// A goal pose in the goal CF (task frame). Without it the path ends at the first pose
    /// reached in the goal CF (the transition into it, made near the path's pose before it:
    /// no motion within the goal CF is planned). Checked like `start_pose`.
    #[serde(default)]
    pub goal_pose: Option<PoseJson>,
    /// Norms and magnitudes (§4.1).
    pub magnitudes: MagnitudeSpec,
    /// Rate and SVD threshold.
    #[serde(default)]
    pub generator: GeneratorConfig,
    /// Planner settings (its own defaults for those left out).
    #[serde(default)]
    pub planner: PlannerOptions,
    /// Graph generation settings (its own defaults for those left out).
    #[serde(default)]
    pub graph: GraphOptions,
    /// The folder `{"file": …}` model references are read from: the task file's folder, set
    /// by the command line ([`super::TaskSpec::from_file`]). `None` (a task posted to the
    /// server): file references are refused.
    #[serde(skip)]
    pub model_dir: Option<PathBuf>,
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

/// A model by id, inline, or (command line only) by file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ModelRef {
    /// An id: a built-in model name or a stored model's id.
    Id(String),
    /// The model itself.
    Inline(PolyhedronData),
    /// A model file, `{"file": "peg.stl", "units": "mm"}`, relative to the task file.
    File(ModelFile),
}

/// A model file referenced by a task: `.json`, `.obj`, `.stl` (ASCII or binary) or `.off`,
/// relative to the task file, its coordinates in `units` (default metres).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// The file, relative to the task file's folder (or absolute).
    pub file: PathBuf,
    /// The unit of the file's coordinates: `m` (default), `cm`, `mm` or `in`.
    #[serde(default)]
    pub units: LengthUnit,
}

/// `s` seconds, the time setting at `field` (a JSON pointer), as a [`Duration`] (negative:
/// zero); a [`TaskError::Setting`] naming `field` when no duration holds it.
fn seconds(field: &'static str, s: f64) -> Result<Duration, TaskError> {
    Duration::try_from_secs_f64(s.max(0.0)).map_err(|_| TaskError::Setting {
        field,
        value: s,
        reason: "is not a duration the server can represent",
    })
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
    (
        "block_hex_hole",
        include_str!("../../fixtures/models/block_hex_hole.json"),
    ),
    (
        "peg_hex",
        include_str!("../../fixtures/models/peg_hex.json"),
    ),
    (
        "peg_hex_0.2",
        include_str!("../../fixtures/models/peg_hex_0.2.json"),
    ),
    (
        "block_16gon_hole",
        include_str!("../../fixtures/models/block_16gon_hole.json"),
    ),
    (
        "peg_16gon",
        include_str!("../../fixtures/models/peg_16gon.json"),
    ),
];

/// The assembly tasks of issue 13 (`fixtures/assembly/`): each with its start and goal pose.
/// Their CFs and poses are checked here; `tests/assembly.rs` plans each, checks every setpoint
/// pose for penetration and executes it in the simulator to its goal CF, and
/// `benches/assembly.rs` times the planning. The peg tasks' graphs join the top face's family
/// to the hole's by contact-making transitions ([`crate::graph::bridge`]) where they are
/// found (on these four none is found yet: the bridge test is ignored with the measured
/// reasons); the planner prefers the contact path and falls back to the free-space
/// lift–carry–lower transit ([`crate::planner::transit`]), by which all four plan today.
pub const ASSEMBLY_TASKS: &[(&str, &str)] = &[
    (
        "square_peg_top_to_hole",
        include_str!("../../fixtures/assembly/square_peg_top_to_hole.json"),
    ),
    (
        "hex_peg_top_to_hole_1mm",
        include_str!("../../fixtures/assembly/hex_peg_top_to_hole_1mm.json"),
    ),
    (
        "hex_peg_top_to_hole_0.2mm",
        include_str!("../../fixtures/assembly/hex_peg_top_to_hole_0.2mm.json"),
    ),
    (
        "16gon_peg_top_to_hole",
        include_str!("../../fixtures/assembly/16gon_peg_top_to_hole.json"),
    ),
    (
        "box_floor_to_corner",
        include_str!("../../fixtures/assembly/box_floor_to_corner.json"),
    ),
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
    /// A model is a file reference where no file can be read (a task posted to the server).
    #[error(
        "the {role} model is a file reference ({file:?}); only the command line reads model \
         files (relative to the task file): on a server, upload the file with POST /v1/models \
         and name the id it returns"
    )]
    FileReference {
        /// "moving" or "fixed".
        role: &'static str,
        /// The file named.
        file: PathBuf,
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
    /// The planner settings, once their time budget is one a [`Duration`] holds (else a
    /// [`TaskError::Setting`] at `/planner/time_budget_s`).
    pub fn planner_options(&self) -> Result<PlannerOptions, TaskError> {
        seconds("/planner/time_budget_s", self.planner.time_budget_s)?;
        Ok(self.planner.clone())
    }

    /// The graph generation settings, once their time limit is one a [`Duration`] holds (else
    /// a [`TaskError::Setting`] at `/graph/max_duration_s`).
    pub fn graph_options(&self) -> Result<GraphOptions, TaskError> {
        seconds("/graph/max_duration_s", self.graph.max_duration_s)?;
        Ok(self.graph.clone())
    }

    /// Builds the two models, looking ids up first in `lookup` (e.g. the server's store), then
    /// among the built-in models; file references are read from [`model_dir`](Self::model_dir).
    /// A stored model was validated when it was stored (JSON exactly, meshes with the import
    /// tolerances), so it is read back with [`ModelOptions::for_import`]; built-in and inline
    /// models are held to the exact tolerances.
    pub fn resolve_models(
        &self,
        lookup: &dyn Fn(&str) -> Option<PolyhedronData>,
    ) -> Result<(Polyhedron, Polyhedron), ResolveError> {
        let build = |role: &'static str, r: &ModelRef| -> Result<Polyhedron, ResolveError> {
            let invalid = |source| ResolveError::InvalidModel { role, source };
            let data = match r {
                ModelRef::Inline(d) => d.clone(),
                ModelRef::File(f) => {
                    let Some(dir) = &self.model_dir else {
                        return Err(ResolveError::FileReference {
                            role,
                            file: f.file.clone(),
                        });
                    };
                    let path = dir.join(&f.file);
                    let options = path
                        .extension()
                        .and_then(|e| e.to_str())
                        .and_then(ModelFormat::from_extension)
                        .map(ModelFormat::default_options)
                        .unwrap_or_default();
                    return load_in(&path, &options, f.units).map_err(invalid);
                }
                ModelRef::Id(id) => match lookup(id) {
                    Some(d) => {
                        return Polyhedron::from_data(d, &ModelOptions::for_import())
                            .map_err(invalid);
                    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::ContactScene;
    use crate::graph::ContactOracle;

    /// Every built-in model is a valid polyhedron that a scene accepts.
    #[test]
    fn the_builtin_models_are_valid() {
        for (name, text) in BUILTIN_MODELS {
            let m = Polyhedron::from_json_str(text).unwrap_or_else(|e| panic!("{name}: {e}"));
            ContactScene::new(m.clone(), m).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
    }

    /// Each assembly task resolves, and its start and goal poses are exactly in its start and
    /// goal CFs (the fixtures' geometry is what their descriptions say).
    #[test]
    fn the_assembly_tasks_poses_are_in_their_cfs() {
        for (name, text) in ASSEMBLY_TASKS {
            let task: PlanningTask = serde_json::from_str(text).unwrap();
            let (m, f) = task.resolve_models(&|_| None).unwrap();
            let (start, _, goal) = task.resolve_formations(&m, &f).unwrap();
            let scene = ContactScene::new(m, f).unwrap();
            for (role, pose, cf) in [
                ("start", &task.start_pose, &start),
                ("goal", &task.goal_pose, &goal),
            ] {
                let x = pose.unwrap().to_pose().unwrap();
                let found = scene.classify(&x);
                assert_eq!(found.as_ref(), Some(cf), "{name}: {role}");
            }
        }
    }
}
