//! [`ExplicitPathTask`]: poses, contact formations and elementary contacts given explicitly.

use serde::{Deserialize, Serialize};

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
    /// The JSON object is neither an explicit-path task nor a planning task.
    #[error(
        "the task has neither `path` (an explicit compliant path) nor `models`/`start`/`goal` (planning); found keys: {keys:?}"
    )]
    UnknownForm {
        /// The top-level keys found.
        keys: Vec<String>,
    },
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
        if !self.contact_formations.is_empty() {
            let count = self.contact_formations.len();
            if let Some((pose, p)) = self
                .path
                .iter()
                .enumerate()
                .find(|(_, p)| p.cf_index >= count)
            {
                return Err(TaskError::UnknownContactFormation {
                    pose,
                    cf_index: p.cf_index,
                    count,
                });
            }
        }
        Ok(())
    }

    /// Checks the task and runs the Compliant Task Generator over its path.
    pub fn generate(&self) -> Result<CompliantTask, TaskError> {
        self.check_cf_indices()?;
        let norms = self.magnitudes.resolve()?;
        Ok(CompliantTask::new(&self.path, &norms, &self.generator)?)
    }

    /// The label of contact formation `cf_index` (or `CF<k>` when none is given).
    pub fn cf_label(&self, cf_index: usize) -> String {
        self.contact_formations
            .get(cf_index)
            .filter(|s| !s.is_empty())
            .cloned()
            .unwrap_or_else(|| format!("CF{}", cf_index + 1))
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
