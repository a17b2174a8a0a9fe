//! [`PlannerOptions`]: the planner's settings, in the form a task carries them (the JSON
//! object `planner` of a planning task) and the form [`plan`](super::plan) reads.

use std::time::Duration;

use serde::{Deserialize, Serialize};

use super::manifold::StepLimits;
use crate::cancel::CancelToken;

/// Tuning of [`plan`](super::plan), and a planning task's `planner` settings: one type, its
/// defaults written once ([`PlannerOptions::default`]); every field may be left out of the
/// JSON, unknown fields are refused.
///
/// The time budget stays the number of seconds the task gave
/// ([`time_budget_s`](Self::time_budget_s)), so that a value no [`Duration`] holds
/// (negative, or 10³⁰⁰ s) is still read and then refused where the task is checked, naming
/// its setting.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlannerOptions {
    /// Δtrans and Δrot (eqs 43–44).
    pub steps: StepLimits,
    /// Seed of every random choice.
    pub seed: u64,
    /// Time budget for the whole plan (s); see [`time_budget`](Self::time_budget).
    pub time_budget_s: f64,
    /// Samples of the PRM within one CF when the straight connection fails.
    pub prm_samples: usize,
    /// Shortcut attempts per motion within a CF ([`shortcut`](super::shortcut)); 0 turns
    /// shortcutting off.
    pub shortcut_iterations: usize,
    /// Distance (m; translation + object size · rotation) between the last pose before a
    /// new contact and the first pose with it: the §6.2 robustness bound of the transition,
    /// and the gap the executor closes under force control (DESIGN §12). Shorter where the
    /// geometry does not leave that much room in the less constrained CF, and capped by
    /// the step limits.
    pub approach_gap: f64,
    /// Length (m; translation + object size · rotation) of the step that releases contacts
    /// at a transition into a less constrained CF: long enough for the motion to carry the
    /// object away from the released contact although the mount stays compressed towards it
    /// (paper §7.3, DESIGN §12). Capped by the step limits.
    pub release_step: f64,
    /// Checked once per projected pose: once cancelled, [`plan`](super::plan) stops with
    /// [`PlanError::Cancelled`](super::PlanError::Cancelled). Not part of the JSON form.
    #[serde(skip)]
    pub cancel: CancelToken,
}

impl Default for PlannerOptions {
    fn default() -> Self {
        Self {
            steps: StepLimits::default(),
            seed: 0,
            time_budget_s: 30.0,
            prm_samples: 200,
            shortcut_iterations: 100,
            approach_gap: 0.003,
            release_step: 0.01,
            cancel: CancelToken::default(),
        }
    }
}

impl PlannerOptions {
    /// The time budget as a [`Duration`], saturating: a negative or NaN budget is no time at
    /// all, one beyond what a [`Duration`] holds is [`Duration::MAX`] (no budget). A task
    /// refuses the latter before planning ([`Duration::try_from_secs_f64`]).
    pub fn time_budget(&self) -> Duration {
        Duration::try_from_secs_f64(self.time_budget_s.max(0.0)).unwrap_or(Duration::MAX)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The JSON form: the seven settings at their defaults (the token is not one); absent
    /// ones take their defaults, unknown ones are refused.
    #[test]
    fn the_json_form_is_the_seven_settings() {
        let steps = StepLimits::default();
        assert_eq!(
            serde_json::to_value(PlannerOptions::default()).unwrap(),
            serde_json::json!({
                "steps": {"translation": steps.translation, "rotation": steps.rotation},
                "seed": 0, "time_budget_s": 30.0, "prm_samples": 200, "shortcut_iterations": 100,
                "approach_gap": 0.003, "release_step": 0.01,
            })
        );
        let parsed: PlannerOptions = serde_json::from_str(r#"{"seed": 7}"#).unwrap();
        assert_eq!(parsed.seed, 7);
        assert_eq!(parsed.steps, steps);
        assert!(serde_json::from_str::<PlannerOptions>(r#"{"cancel": true}"#).is_err());
    }

    #[test]
    fn the_budget_saturates() {
        let with = |s| PlannerOptions {
            time_budget_s: s,
            ..PlannerOptions::default()
        };
        assert_eq!(with(1.5).time_budget(), Duration::from_millis(1500));
        assert_eq!(with(-1.0).time_budget(), Duration::ZERO);
        assert_eq!(with(1e300).time_budget(), Duration::MAX);
    }
}
