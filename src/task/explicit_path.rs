//! [`ExplicitPathTask`]: poses, contact formations and elementary contacts given explicitly.

use serde::{Deserialize, Serialize};

use super::{PathDocument, build_generator};
use crate::cancel::CancelToken;
use crate::task_generator::{
    CompliantTask, GeneratorConfig, MagnitudeSpec, NormError, PathPoint, TaskGeneratorError,
};

/// A task whose compliant path is given explicitly (only the task generator runs).
///
/// ```json
/// {"name": "…", "magnitudes": {"indirect": {…}}, "generator": {"rate_hz": 100},
///  "contact_formations": ["face-face with floor", …],
///  "path": [{"pose": {"position": […], "orientation": […]}, "cf_index": 0,
///            "contacts": [{"point": […], "normal": […]}, …]}, …]}
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExplicitPathTask {
    /// A name for people.
    #[serde(default)]
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Norms and magnitudes (§4.1).
    pub magnitudes: MagnitudeSpec,
    /// Rate and SVD threshold.
    #[serde(default)]
    pub generator: GeneratorConfig,
    /// A label per contact formation of the path, indexed by `PathPoint::cf_index`.
    #[serde(default)]
    pub contact_formations: Vec<String>,
    /// `X_1..X_n` with their contact formations and elementary contacts.
    pub path: Vec<PathPoint>,
}

/// Why a task cannot run.
#[derive(Debug, thiserror::Error)]
pub enum TaskError {
    /// The text is not a task (JSON syntax, missing or unknown fields, bad values).
    #[error("the task is not valid JSON of the expected form: {0}")]
    Parse(#[from] serde_json::Error),
    /// The norms or magnitudes are invalid.
    #[error("magnitudes: {0}")]
    Norms(#[from] NormError),
    /// The path cannot be turned into setpoints.
    #[error("path: {0}")]
    Generator(#[from] TaskGeneratorError),
    /// A pose names a contact formation that has no label.
    #[error("pose {pose} has cf_index {cf_index}, but only {count} contact formations are listed")]
    UnknownContactFormation {
        /// Index of the pose.
        pose: usize,
        /// The index it names.
        cf_index: usize,
        /// How many labels there are.
        count: usize,
    },
    /// The models or the named contact formations of a planning task are invalid.
    #[error("{0}")]
    Resolve(#[from] super::ResolveError),
    /// The contact model cannot be built from the two models.
    #[error("contact model: {0}")]
    Scene(#[from] crate::contact::SceneError),
    /// A start or goal pose is not a pose.
    #[error("pose: {0}")]
    Pose(#[from] crate::se3::PoseJsonError),
    /// The contact state graph cannot be generated (e.g. a named CF is infeasible).
    #[error("contact state graph: {0}")]
    Graph(#[from] crate::graph::GraphError),
    /// No compliant path (e.g. the goal is unreachable).
    #[error("planner: {0}")]
    Plan(#[from] crate::planner::PlanError),
    /// The elementary contacts of a planned pose cannot be computed.
    #[error("elementary contacts of pose {pose}: {source}")]
    Contacts {
        /// Index of the pose in the path.
        pose: usize,
        /// Why.
        source: crate::contact::SceneError,
    },
    /// A setting of the task is out of range.
    #[error("{field} = {value}: {reason}")]
    Setting {
        /// The setting, as a JSON pointer into the task (`/planner/time_budget_s`).
        field: &'static str,
        /// Its value.
        value: f64,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// The JSON object is neither an explicit-path task nor a planning task.
    #[error(
        "the task has neither `path` (an explicit compliant path) nor `models`/`start`/`goal` (planning); found keys: {keys:?}"
    )]
    UnknownForm {
        /// The top-level keys found.
        keys: Vec<String>,
    },
}

impl TaskError {
    /// Whether the work was cancelled through its [`CancelToken`](crate::cancel::CancelToken)
    /// (the graph generation, the planner or the generator's setup stopped early).
    pub fn is_cancelled(&self) -> bool {
        matches!(
            self,
            Self::Graph(crate::graph::GraphError::Cancelled)
                | Self::Plan(crate::planner::PlanError::Cancelled)
                | Self::Generator(TaskGeneratorError::Cancelled)
        )
    }
}

impl ExplicitPathTask {
    /// Reads a task from JSON text.
    pub fn from_json(text: &str) -> Result<Self, TaskError> {
        Ok(serde_json::from_str(text)?)
    }

    /// Cheap checks done before any generation: every `cf_index` names a listed contact
    /// formation and the magnitudes resolve into valid norms.
    pub fn check(&self) -> Result<(), TaskError> {
        self.check_cf_indices()?;
        self.magnitudes.resolve()?;
        Ok(())
    }

    fn check_cf_indices(&self) -> Result<(), TaskError> {
        PathDocument::check_cf_indices_of(&self.contact_formations, &self.path)
    }

    /// The task's path document: its path and labels as given (checked: every `cf_index`
    /// names a listed contact formation).
    pub fn document(&self) -> Result<PathDocument, TaskError> {
        self.check_cf_indices()?;
        Ok(PathDocument {
            contact_formations: self.contact_formations.clone(),
            principal_contacts: None,
            edge_edge_lines: None,
            path: self.path.clone(),
        })
    }

    /// Checks the task and runs the Compliant Task Generator over its path
    /// ([`build_generator`] on its [`document`](Self::document)).
    pub fn generate(&self) -> Result<CompliantTask, TaskError> {
        build_generator(
            &self.document()?,
            &self.magnitudes,
            &self.generator,
            &CancelToken::default(),
        )
    }

    /// The label of contact formation `cf_index` (or `CF<k>` when none is given).
    pub fn cf_label(&self, cf_index: usize) -> String {
        PathDocument::label_of(&self.contact_formations, cf_index)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DEMO: &str = include_str!("../../fixtures/cube_corner_demonstration.json");

    #[test]
    fn the_demonstration_fixture_generates_table_1_dimensions() {
        let task = ExplicitPathTask::from_json(DEMO).unwrap();
        let ctg = task.generate().unwrap();
        let dims: Vec<_> = ctg.cf_spans().iter().map(|s| s.dim_wrench).collect();
        // 3×face-face, 2×face-face, 1×face-face, 1×edge-face, 1×face-face (Table 1's kinds).
        assert_eq!(dims, vec![6, 5, 3, 2, 3]);
        assert!(ctg.setpoint_count() > 100);
    }

    #[test]
    fn bad_tasks_are_typed_errors() {
        assert!(matches!(
            ExplicitPathTask::from_json("{"),
            Err(TaskError::Parse(_))
        ));
        let mut task = ExplicitPathTask::from_json(DEMO).unwrap();
        task.path[3].cf_index = 99;
        assert!(matches!(
            task.generate(),
            Err(TaskError::UnknownContactFormation {
                pose: 3,
                cf_index: 99,
                ..
            })
        ));
        let nan = DEMO.replacen("\"force\": 25.0", "\"force\": -1.0", 1);
        let task = ExplicitPathTask::from_json(&nan).unwrap();
        assert!(matches!(task.generate(), Err(TaskError::Norms(_))));
    }
}
