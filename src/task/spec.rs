//! [`TaskSpec`]: every form a task can be posted in, recognised by its keys.

use serde::Serialize;

use super::{
    ExplicitPathTask, PathDocument, PlannedPath, PlanningTask, TaskError, build_generator,
    plan_path,
};
use crate::cancel::CancelToken;
use crate::task_generator::{CompliantTask, GeneratorConfig, MagnitudeSpec};

/// Resolves a model id to a model (e.g. the server's stored models); `None` falls back to the
/// built-in models.
pub type ModelLookup<'a> = dyn Fn(&str) -> Option<crate::model::PolyhedronData> + 'a;

/// A task in any of the accepted forms.
///
/// The form is recognised from the top-level keys of the JSON object:
/// - `path` → [`ExplicitPathTask`] (poses + contact formations given; only the task generator
///   runs);
/// - `models` / `start` / `goal` → [`PlanningTask`] (the whole pipeline runs).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
#[non_exhaustive]
// The explicit path's generator settings (with the closed-loop time law) are a few hundred
// bytes; a task is built once per request, so the size does not matter.
#[allow(clippy::large_enum_variant)]
pub enum TaskSpec {
    /// A task with an explicit compliant path.
    ExplicitPath(ExplicitPathTask),
    /// A task that plans from models.
    Planning(Box<PlanningTask>),
}

impl TaskSpec {
    /// Reads a task in any accepted form from JSON text.
    pub fn from_json(text: &str) -> Result<Self, TaskError> {
        let value: serde_json::Value = serde_json::from_str(text)?;
        let Some(object) = value.as_object() else {
            return Err(TaskError::UnknownForm { keys: Vec::new() });
        };
        if object.contains_key("path") {
            // Parse the text again (not the value) so that errors carry line and column.
            return Ok(Self::ExplicitPath(ExplicitPathTask::from_json(text)?));
        }
        if ["models", "start", "goal"]
            .iter()
            .any(|k| object.contains_key(*k))
        {
            return Ok(Self::Planning(Box::new(serde_json::from_str(text)?)));
        }
        Err(TaskError::UnknownForm {
            keys: object.keys().cloned().collect(),
        })
    }

    /// The task with its `{"file": …}` model references read relative to `dir` (the task
    /// file's folder; the command line reads task files so).
    pub fn with_model_dir(mut self, dir: &std::path::Path) -> Self {
        if let Self::Planning(t) = &mut self {
            t.model_dir = Some(dir.to_path_buf());
        }
        self
    }

    /// The task's name.
    pub fn name(&self) -> &str {
        match self {
            Self::ExplicitPath(t) => &t.name,
            Self::Planning(t) => &t.name,
        }
    }

    /// The task's form.
    pub fn kind(&self) -> TaskKind {
        match self {
            Self::ExplicitPath(_) => TaskKind::ExplicitPath,
            Self::Planning(_) => TaskKind::Planning,
        }
    }

    /// The norms and magnitudes the setpoints are generated with.
    pub fn magnitudes(&self) -> &MagnitudeSpec {
        match self {
            Self::ExplicitPath(t) => &t.magnitudes,
            Self::Planning(t) => &t.magnitudes,
        }
    }

    /// The generator's rate and SVD threshold.
    pub fn generator_config(&self) -> &GeneratorConfig {
        match self {
            Self::ExplicitPath(t) => &t.generator,
            Self::Planning(t) => &t.generator,
        }
    }

    /// Cheap validation before any work is queued (see [`ExplicitPathTask::check`]).
    pub fn check(&self) -> Result<(), TaskError> {
        self.check_with(&|_| None)
    }

    /// [`check`](Self::check), resolving model ids through `lookup` before the built-in models.
    pub fn check_with(&self, lookup: &ModelLookup<'_>) -> Result<(), TaskError> {
        match self {
            Self::ExplicitPath(t) => t.check(),
            Self::Planning(t) => {
                t.magnitudes.resolve()?;
                t.graph_options()?;
                t.planner_options()?;
                let (moving, fixed) = t.resolve_models(lookup)?;
                t.resolve_formations(&moving, &fixed)?;
                for pose in [&t.start_pose, &t.goal_pose].into_iter().flatten() {
                    pose.to_pose()?;
                }
                Ok(())
            }
        }
    }

    /// The first half of the one road from a task to its setpoints: the task's path document
    /// — the explicit path as given, or the planned path ([`plan_path`]; `lookup` resolves
    /// model ids before the built-in models, `cancel` stops the planning, `progress` hears
    /// each stage and a fraction of the whole). The second half is
    /// [`build_generator`](Self::build_generator).
    pub fn plan(
        &self,
        lookup: &ModelLookup<'_>,
        cancel: &CancelToken,
        progress: &mut dyn FnMut(&str, f64),
    ) -> Result<Planned, TaskError> {
        Ok(match self {
            Self::ExplicitPath(t) => Planned::Explicit(t.document()?),
            Self::Planning(t) => {
                Planned::Planning(Box::new(plan_path(t, lookup, cancel, progress)?))
            }
        })
    }

    /// The setpoint generator of `document` with this task's magnitudes and rate
    /// ([`build_generator`]).
    pub fn build_generator(
        &self,
        document: &PathDocument,
        cancel: &CancelToken,
    ) -> Result<CompliantTask, TaskError> {
        build_generator(document, self.magnitudes(), self.generator_config(), cancel)
    }

    /// Runs the pipeline stages the task needs and returns the setpoint generator.
    pub fn generate(&self) -> Result<CompliantTask, TaskError> {
        self.generate_with(&|_| None)
    }

    /// [`generate`](Self::generate), resolving model ids through `lookup` (e.g. the server's
    /// stored models) before the built-in models.
    pub fn generate_with(&self, lookup: &ModelLookup<'_>) -> Result<CompliantTask, TaskError> {
        Ok(self.run_with(lookup)?.0)
    }

    /// Runs the task like [`generate_with`](Self::generate_with) and also returns a label per
    /// contact formation index: the labels the task gives for an explicit path, the planned
    /// CFs' principal contacts (with face names) for a planning task.
    pub fn run_with(
        &self,
        lookup: &ModelLookup<'_>,
    ) -> Result<(CompliantTask, Vec<String>), TaskError> {
        let cancel = CancelToken::default();
        let planned = self.plan(lookup, &cancel, &mut |_, _| {})?;
        let ctg = self.build_generator(planned.document(), &cancel)?;
        Ok((ctg, planned.document().labels()))
    }
}

/// A task's form, as stored with it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TaskKind {
    /// [`PlanningTask`]: the whole pipeline runs.
    Planning,
    /// [`ExplicitPathTask`]: only the task generator runs.
    ExplicitPath,
}

impl TaskKind {
    /// The stored spelling: `planning`, `explicit-path`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Planning => "planning",
            Self::ExplicitPath => "explicit-path",
        }
    }

    /// The kind spelled `s`, if any.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "planning" => Some(Self::Planning),
            "explicit-path" => Some(Self::ExplicitPath),
            _ => None,
        }
    }
}

/// What [`TaskSpec::plan`] produced: a path document, with what planning produced besides.
#[derive(Debug)]
pub enum Planned {
    /// An explicit path's document.
    Explicit(PathDocument),
    /// A planned path (scene, graph, path and document).
    Planning(Box<PlannedPath>),
}

impl Planned {
    /// The path document, the generator's one input.
    pub fn document(&self) -> &PathDocument {
        match self {
            Self::Explicit(d) => d,
            Self::Planning(p) => &p.document,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DEMO: &str = include_str!("../../fixtures/cube_corner_demonstration.json");

    /// Durations too long for a `Duration` are typed errors naming the setting (not panics).
    #[test]
    fn unrepresentable_durations_are_setting_errors() {
        for (section, key, field) in [
            ("graph", "max_duration_s", "/graph/max_duration_s"),
            ("planner", "time_budget_s", "/planner/time_budget_s"),
        ] {
            let mut v: serde_json::Value =
                serde_json::from_str(include_str!("../../fixtures/cube_corner.json")).unwrap();
            v[section][key] = 1e300.into();
            let e = TaskSpec::from_json(&v.to_string())
                .unwrap()
                .check()
                .unwrap_err();
            assert!(
                matches!(e, TaskError::Setting { field: f, .. } if f == field),
                "{field}: {e}"
            );
        }
    }

    #[test]
    fn forms_are_recognised_by_their_keys() {
        assert!(matches!(
            TaskSpec::from_json(DEMO),
            Ok(TaskSpec::ExplicitPath(_))
        ));
        assert!(matches!(
            TaskSpec::from_json(include_str!("../../fixtures/cube_corner.json")),
            Ok(TaskSpec::Planning(_))
        ));
        assert!(matches!(
            TaskSpec::from_json(r#"{"models": {}, "start": "a", "goal": "b"}"#),
            Err(TaskError::Parse(_))
        ));
        assert!(matches!(
            TaskSpec::from_json(r#"{"foo": 1}"#),
            Err(TaskError::UnknownForm { .. })
        ));
        assert!(matches!(
            TaskSpec::from_json("[1]"),
            Err(TaskError::UnknownForm { .. })
        ));
        assert!(matches!(TaskSpec::from_json("{"), Err(TaskError::Parse(_))));
    }
}
