//! [`TaskLimits`]: the one check of every task setting against what a runner (the server)
//! accepts, before any work is queued.
//!
//! Every setting that sizes work or memory is bounded here, so that no task that passes the
//! check can make a worker allocate without bound, overflow a duration or a count, or run
//! longer than the runner's budget:
//!
//! | setting (JSON pointer)                   | accepted                                   |
//! |------------------------------------------|--------------------------------------------|
//! | `/generator/rate_hz`                     | (0, `max_rate_hz`]                         |
//! | `/generator/singular_value_threshold`    | (0, 1)                                     |
//! | `/planner/steps/translation`             | [[`MIN_STEP_FRACTION`] · scene size, ∞)   |
//! | `/planner/steps/rotation`                | [[`MIN_ROTATION_STEP`], π]                 |
//! | `/planner/time_budget_s`                 | [0, `max_duration_s`] when given           |
//! | `/planner/prm_samples`                   | [1, [`MAX_PRM_SAMPLES`]]                   |
//! | `/planner/shortcut_iterations`           | [0, [`MAX_SHORTCUT_ITERATIONS`]]           |
//! | `/planner/approach_gap`, `release_step`  | [0, scene size]                            |
//! | `/graph/max_nodes`                       | [1, [`MAX_GRAPH_NODES`]]                   |
//! | `/graph/max_duration_s`                  | [0, `max_duration_s`] when given           |
//! | `/graph/max_simultaneous_relaxations`    | [1, [`MAX_SIMULTANEOUS_RELAXATIONS`]]      |
//! | pose positions, contact points, vertices | finite, within [`COORDINATE_FACTOR`] scene radii (planning) or [`MAX_COORDINATE`] (explicit path, models) |
//! | the setpoint count                       | at most `max_setpoints` (checked once the path is known, before streaming) |
//!
//! The *scene size* is the larger diagonal of the two models' bounding boxes; the *scene
//! radius* the sum of the two models' largest vertex distances from their origins. A time
//! setting that is absent takes its default, which the runner's budget cuts anyway; one that
//! is given longer than the budget could never be used and is refused.

use std::fmt;
use std::time::Duration;

use super::{ExplicitPathTask, ModelLookup, PlanningTask, ResolveError, TaskSpec};

/// Smallest translation step, relative to the scene size (Δtrans ≥ 10⁻⁴ · size).
pub const MIN_STEP_FRACTION: f64 = 1e-4;
/// Smallest rotation step (rad).
pub const MIN_ROTATION_STEP: f64 = 1e-4;
/// Most PRM samples within one CF.
pub const MAX_PRM_SAMPLES: usize = 100_000;
/// Most shortcut attempts per motion.
pub const MAX_SHORTCUT_ITERATIONS: usize = 1_000_000;
/// Most nodes of a contact state graph.
pub const MAX_GRAPH_NODES: usize = 100_000;
/// Most PCs one relaxing motion may relax.
pub const MAX_SIMULTANEOUS_RELAXATIONS: usize = 16;
/// Pose positions of a planning task lie within this many scene radii of the origin.
pub const COORDINATE_FACTOR: f64 = 10.0;
/// Largest coordinate (m) of an explicit path's poses and contacts and of a model's vertices.
pub const MAX_COORDINATE: f64 = 1e4;

/// The limits a runner holds tasks to (the server's `--max-rate`, `--max-setpoints` and
/// `--task-budget`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskLimits {
    /// Highest setpoint rate (Hz); default 10 kHz.
    pub max_rate_hz: f64,
    /// Most setpoints of one task; default 10 million.
    pub max_setpoints: u64,
    /// Longest time setting (s): the runner's budget of one task; default 60 s.
    pub max_duration_s: f64,
}

impl Default for TaskLimits {
    fn default() -> Self {
        Self {
            max_rate_hz: 10_000.0,
            max_setpoints: 10_000_000,
            max_duration_s: 60.0,
        }
    }
}

/// Accepted values of one number: `min` (exclusive or not) up to `max` (exclusive or not).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// Lower end.
    pub min: f64,
    /// Whether `min` itself is refused.
    pub min_exclusive: bool,
    /// Upper end.
    pub max: f64,
    /// Whether `max` itself is refused.
    pub max_exclusive: bool,
}

impl Range {
    /// `[min, max]`.
    pub const fn closed(min: f64, max: f64) -> Self {
        Self {
            min,
            min_exclusive: false,
            max,
            max_exclusive: false,
        }
    }

    /// `(min, max]`.
    pub const fn above(min: f64, max: f64) -> Self {
        Self {
            min,
            min_exclusive: true,
            max,
            max_exclusive: false,
        }
    }

    /// Whether `x` is finite and in the range.
    pub fn contains(&self, x: f64) -> bool {
        let above = if self.min_exclusive {
            x > self.min
        } else {
            x >= self.min
        };
        let below = if self.max_exclusive {
            x < self.max
        } else {
            x <= self.max
        };
        x.is_finite() && above && below
    }
}

impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let open = if self.min_exclusive { '(' } else { '[' };
        let close = if self.max_exclusive || self.max == f64::INFINITY {
            ')'
        } else {
            ']'
        };
        // Debug: exponents for the very large and small (1e-12, not 0.000000000001).
        write!(f, "{open}{:?}, {:?}{close}", self.min, self.max)
    }
}

/// One setting's accepted values (those that do not depend on the scene), for the check and
/// for the OpenAPI document.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SettingRange {
    /// JSON pointer of the setting in a task.
    pub pointer: &'static str,
    /// Accepted values.
    pub range: Range,
    /// Why the range is what it is.
    pub why: &'static str,
}

/// Why a task exceeds the limits.
#[derive(Debug, thiserror::Error)]
pub enum LimitError {
    /// A setting is outside its range.
    #[error("{pointer} is {value:?}, outside the accepted {range}: {why}")]
    OutOfRange {
        /// JSON pointer of the setting.
        pointer: String,
        /// The value given.
        value: f64,
        /// The accepted values.
        range: Range,
        /// Why.
        why: String,
    },
    /// The task would stream more setpoints than the runner's limit.
    #[error(
        "the task would stream {count} setpoints, more than this server's limit of {max}; lower \
         generator.rate_hz ({rate_hz} Hz) or shorten the path (or start the server with a larger \
         --max-setpoints)"
    )]
    TooManySetpoints {
        /// Setpoints of the task.
        count: u64,
        /// The limit.
        max: u64,
        /// The task's rate (Hz).
        rate_hz: f64,
    },
    /// A planning task's models cannot be resolved (needed for the scene's size).
    #[error("{0}")]
    Resolve(#[from] ResolveError),
}

impl LimitError {
    /// The JSON pointer of the setting at fault.
    pub fn pointer(&self) -> &str {
        match self {
            Self::OutOfRange { pointer, .. } => pointer,
            Self::TooManySetpoints { .. } => "/generator/rate_hz",
            Self::Resolve(_) => "/models",
        }
    }
}

/// A duration of `s` seconds, saturating: negative or NaN is zero, beyond what a
/// [`Duration`] holds is [`Duration::MAX`] (never a panic, unlike `Duration::from_secs_f64`).
pub fn seconds(s: f64) -> Duration {
    Duration::try_from_secs_f64(s.max(0.0)).unwrap_or(Duration::MAX)
}

impl TaskLimits {
    /// The scene-independent ranges of the generator settings (both task forms).
    pub fn generator_ranges(&self) -> [SettingRange; 2] {
        [
            SettingRange {
                pointer: "/generator/rate_hz",
                range: Range::above(0.0, self.max_rate_hz),
                why: "the server's --max-rate",
            },
            SettingRange {
                pointer: "/generator/singular_value_threshold",
                range: Range {
                    max_exclusive: true,
                    ..Range::above(0.0, 1.0)
                },
                why: "a relative singular value threshold (eq 29)",
            },
        ]
    }

    /// The scene-independent ranges of a planning task's planner and graph settings.
    pub fn planning_ranges(&self) -> [SettingRange; 7] {
        let count = |pointer, min: usize, max: usize, why| SettingRange {
            pointer,
            range: Range::closed(min as f64, max as f64),
            why,
        };
        let budget = |pointer| SettingRange {
            pointer,
            range: Range::closed(0.0, self.max_duration_s),
            why: "no longer than the server's --task-budget",
        };
        [
            SettingRange {
                pointer: "/planner/steps/rotation",
                range: Range::closed(MIN_ROTATION_STEP, std::f64::consts::PI),
                why: "a rotation step between 1e-4 rad and half a turn",
            },
            budget("/planner/time_budget_s"),
            count(
                "/planner/prm_samples",
                1,
                MAX_PRM_SAMPLES,
                "a bounded roadmap",
            ),
            count(
                "/planner/shortcut_iterations",
                0,
                MAX_SHORTCUT_ITERATIONS,
                "bounded shortcutting",
            ),
            count("/graph/max_nodes", 1, MAX_GRAPH_NODES, "a bounded graph"),
            budget("/graph/max_duration_s"),
            count(
                "/graph/max_simultaneous_relaxations",
                1,
                MAX_SIMULTANEOUS_RELAXATIONS,
                "a bounded relaxation search",
            ),
        ]
    }

    /// Checks every setting of `spec` against the limits. `posted` is the task's JSON as
    /// posted (it tells a time setting given from one left at its default); `lookup` resolves
    /// stored model ids, as for [`TaskSpec::check_with`].
    pub fn check(
        &self,
        spec: &TaskSpec,
        posted: &serde_json::Value,
        lookup: &ModelLookup<'_>,
    ) -> Result<(), LimitError> {
        match spec {
            TaskSpec::ExplicitPath(t) => self.check_explicit(t),
            TaskSpec::Planning(t) => self.check_planning(t, posted, lookup),
        }
    }

    /// Checks a task's setpoint count (known once its path is) against `max_setpoints`.
    pub fn check_setpoints(&self, count: u64, rate_hz: f64) -> Result<(), LimitError> {
        if count > self.max_setpoints {
            return Err(LimitError::TooManySetpoints {
                count,
                max: self.max_setpoints,
                rate_hz,
            });
        }
        Ok(())
    }

    fn check_generator(
        &self,
        g: &crate::task_generator::GeneratorConfig,
    ) -> Result<(), LimitError> {
        let [rate, threshold] = self.generator_ranges();
        within(&rate, g.rate_hz)?;
        within(&threshold, g.singular_value_threshold)
    }

    fn check_explicit(&self, t: &ExplicitPathTask) -> Result<(), LimitError> {
        self.check_generator(&t.generator)?;
        let bound = Range::closed(-MAX_COORDINATE, MAX_COORDINATE);
        let why = "a coordinate within 10 km of the origin";
        for (i, p) in t.path.iter().enumerate() {
            for (k, x) in p.pose.translation.vector.iter().enumerate() {
                within_at(format!("/path/{i}/pose/position/{k}"), bound, why, *x)?;
            }
            for (c, ec) in p.contacts.iter().enumerate() {
                for (k, x) in ec.point.coords.iter().enumerate() {
                    within_at(format!("/path/{i}/contacts/{c}/point/{k}"), bound, why, *x)?;
                }
            }
        }
        Ok(())
    }

    fn check_planning(
        &self,
        t: &PlanningTask,
        posted: &serde_json::Value,
        lookup: &ModelLookup<'_>,
    ) -> Result<(), LimitError> {
        self.check_generator(&t.generator)?;
        let p = &t.planner;
        let g = &t.graph;
        let values = [
            p.steps.rotation,
            p.time_budget_s,
            p.prm_samples as f64,
            p.shortcut_iterations as f64,
            g.max_nodes as f64,
            g.max_duration_s,
            g.max_simultaneous_relaxations as f64,
        ];
        for (setting, value) in self.planning_ranges().iter().zip(values) {
            let given = posted.pointer(setting.pointer).is_some();
            if setting.pointer.ends_with("_s") && !given {
                // A default; the budget cuts it.
                continue;
            }
            within(setting, value)?;
        }

        let (moving, fixed) = t.resolve_models(lookup)?;
        let mut radius = 0.0;
        for (role, model) in [("moving", &moving), ("fixed", &fixed)] {
            let r = model
                .to_data()
                .vertices
                .iter()
                .map(|v| v.iter().map(|x| x * x).sum::<f64>().sqrt())
                .fold(0.0, f64::max);
            within_at(
                format!("/models/{role}"),
                Range::closed(0.0, MAX_COORDINATE),
                "the model's vertices lie within 10 km of its origin",
                r,
            )?;
            radius += r;
        }
        let size = moving.size().max(fixed.size());
        within_at(
            "/planner/steps/translation".into(),
            Range::closed(MIN_STEP_FRACTION * size, f64::INFINITY),
            "at least 1e-4 of the scene's size (the larger model diagonal)",
            p.steps.translation,
        )?;
        for (pointer, value) in [
            ("/planner/approach_gap", p.approach_gap),
            ("/planner/release_step", p.release_step),
        ] {
            within_at(
                pointer.into(),
                Range::closed(0.0, size),
                "a length within the scene's size (the larger model diagonal)",
                value,
            )?;
        }
        let reach = COORDINATE_FACTOR * radius;
        for (role, pose) in [("start_pose", &t.start_pose), ("goal_pose", &t.goal_pose)] {
            if let Some(pose) = pose {
                for (k, x) in pose.position.iter().enumerate() {
                    within_at(
                        format!("/{role}/position/{k}"),
                        Range::closed(-reach, reach),
                        "a position within ten scene radii of the environment's origin",
                        *x,
                    )?;
                }
            }
        }
        Ok(())
    }
}

fn within(setting: &SettingRange, value: f64) -> Result<(), LimitError> {
    within_at(setting.pointer.into(), setting.range, setting.why, value)
}

fn within_at(pointer: String, range: Range, why: &str, value: f64) -> Result<(), LimitError> {
    if range.contains(value) {
        return Ok(());
    }
    Err(LimitError::OutOfRange {
        pointer,
        value,
        range,
        why: why.to_owned(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const PEG: &str = include_str!("../../fixtures/peg_in_hole.json");
    const DEMO: &str = include_str!("../../fixtures/cube_corner_demonstration.json");

    /// The pointer of the limit `text` (a task with one setting changed) breaks.
    fn broken(text: &str, pointer: &str, value: serde_json::Value) -> Option<String> {
        let mut posted: serde_json::Value = serde_json::from_str(text).unwrap();
        let (parent, key) = pointer.rsplit_once('/').unwrap();
        match posted.pointer_mut(parent).unwrap() {
            serde_json::Value::Array(a) => a[key.parse::<usize>().unwrap()] = value,
            other => {
                other.as_object_mut().unwrap().insert(key.into(), value);
            }
        }
        let spec = TaskSpec::from_json(&posted.to_string()).unwrap();
        TaskLimits::default()
            .check(&spec, &posted, &|_| None)
            .err()
            .map(|e| e.pointer().to_owned())
    }

    #[test]
    fn the_fixtures_are_within_the_limits() {
        for text in [
            PEG,
            DEMO,
            include_str!("../../fixtures/cube_corner.json"),
            include_str!("../../fixtures/l_block_slot.json"),
            include_str!("../../fixtures/cube_corner_table1.json"),
        ] {
            let posted: serde_json::Value = serde_json::from_str(text).unwrap();
            let spec = TaskSpec::from_json(text).unwrap();
            let checked = TaskLimits::default().check(&spec, &posted, &|_| None);
            assert!(checked.is_ok(), "{checked:?}");
        }
    }

    #[test]
    fn each_out_of_range_setting_is_refused_at_its_pointer() {
        use serde_json::json;
        let cases = [
            (PEG, "/planner/steps/translation", json!(1e-12)),
            (PEG, "/planner/steps/translation", json!(0.0)),
            (PEG, "/planner/steps/rotation", json!(1e-12)),
            (PEG, "/planner/time_budget_s", json!(1e300)),
            (PEG, "/graph/max_duration_s", json!(1e20)),
            (PEG, "/graph/max_duration_s", json!(1e308)),
            (PEG, "/graph/max_nodes", json!(1_000_000_000u64)),
            (PEG, "/generator/rate_hz", json!(1e7)),
            (PEG, "/generator/rate_hz", json!(1e308)),
            (DEMO, "/generator/rate_hz", json!(0.0)),
            (DEMO, "/path/0/pose/position/0", json!(1e308)),
        ];
        for (text, pointer, value) in cases {
            assert_eq!(
                broken(text, pointer, value.clone()).as_deref(),
                Some(pointer),
                "{pointer} = {value}"
            );
        }
    }

    #[test]
    fn a_time_setting_left_at_its_default_is_not_held_to_a_short_budget() {
        let limits = TaskLimits {
            max_duration_s: 1e-9,
            ..TaskLimits::default()
        };
        let mut posted: serde_json::Value = serde_json::from_str(PEG).unwrap();
        posted["graph"]
            .as_object_mut()
            .unwrap()
            .remove("max_duration_s");
        let spec = TaskSpec::from_json(&posted.to_string()).unwrap();
        let checked = limits.check(&spec, &posted, &|_| None);
        assert!(checked.is_ok(), "{checked:?}");
        let given: serde_json::Value = serde_json::from_str(PEG).unwrap();
        let spec = TaskSpec::from_json(PEG).unwrap();
        assert_eq!(
            limits
                .check(&spec, &given, &|_| None)
                .unwrap_err()
                .pointer(),
            "/graph/max_duration_s"
        );
    }

    #[test]
    fn the_setpoint_count_is_held_to_its_limit() {
        let limits = TaskLimits {
            max_setpoints: 10,
            ..TaskLimits::default()
        };
        assert!(limits.check_setpoints(10, 100.0).is_ok());
        assert!(matches!(
            limits.check_setpoints(11, 100.0),
            Err(LimitError::TooManySetpoints { count: 11, .. })
        ));
    }

    #[test]
    fn seconds_saturate_instead_of_panicking() {
        assert_eq!(seconds(1e300), Duration::MAX);
        assert_eq!(seconds(-1.0), Duration::ZERO);
        assert_eq!(seconds(f64::NAN), Duration::ZERO);
        assert_eq!(seconds(1.5), Duration::from_millis(1500));
    }

    #[test]
    fn ranges_print_as_intervals() {
        assert_eq!(Range::above(0.0, 10.0).to_string(), "(0.0, 10.0]");
        assert_eq!(
            Range::closed(1e-12, f64::INFINITY).to_string(),
            "[1e-12, inf)"
        );
    }
}
