//! When a CF's wrench error counts as settled: one rule, shared by the end-of-CF hold of the
//! control loop and the "settled" RMS figures of the run summary.
//!
//! The force error in `W` (N) must stay below a tolerance for [`SETTLED_DWELL`] of simulated
//! time: the error counts as settled at the first tick whose time is at least `SETTLED_DWELL`
//! after the first tick of the run of ticks under the tolerance (the tick times as the
//! simulation reports them, with no slack). This is the rule the control loop's end-of-CF hold
//! always used; the run summary used to allow half a tick of slack, so it could call a CF
//! settled one tick before the hold let go.

/// How long (s) the force error in W must stay below the settle tolerance for a CF to count as
/// settled (the end-of-CF hold lets go, the settled RMS figures start).
pub const SETTLED_DWELL: f64 = 0.25;

/// Since when an error has stayed below its tolerance.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SettleTracker {
    since: Option<f64>,
}

impl SettleTracker {
    /// Records the tick at simulated time `t` (s): whether its error was `under` the tolerance.
    /// An error at or above the tolerance restarts the dwell.
    pub fn observe(&mut self, t: f64, under: bool) {
        if under {
            self.since.get_or_insert(t);
        } else {
            self.since = None;
        }
    }

    /// Whether, at the tick of simulated time `t` (s), the error has been under the tolerance
    /// for [`SETTLED_DWELL`].
    pub fn settled(&self, t: f64) -> bool {
        self.since.is_some_and(|s| t - s >= SETTLED_DWELL)
    }
}

/// The norm (N) of the force part of a wrench 6-vector `[fx, fy, fz, τx, τy, τz]`.
pub fn force_norm(w: &[f64; 6]) -> f64 {
    w[..3].iter().map(|x| x * x).sum::<f64>().sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_dwell_is_counted_from_the_first_tick_under_the_tolerance() {
        // A period that divides the dwell exactly in binary: 16 ticks.
        let dt = SETTLED_DWELL / 16.0;
        // Times accumulated tick by tick, as the simulation does.
        let mut t = 0.0;
        let mut tr = SettleTracker::default();
        let mut settled_at = None;
        for k in 0..100 {
            t += dt;
            tr.observe(t, k >= 10);
            if settled_at.is_none() && tr.settled(t) {
                settled_at = Some(k);
            }
        }
        // Under from tick 10 on: settled 16 ticks later, not a tick before.
        assert_eq!(settled_at, Some(26));
    }

    #[test]
    fn an_error_over_the_tolerance_restarts_the_dwell() {
        let mut tr = SettleTracker::default();
        tr.observe(0.0, true);
        assert!(!tr.settled(0.2));
        assert!(tr.settled(0.3));
        tr.observe(0.31, false);
        assert!(!tr.settled(0.31));
        tr.observe(0.32, true);
        assert!(!tr.settled(0.5));
        assert!(tr.settled(0.58));
    }

    #[test]
    fn force_norm_ignores_the_torque() {
        assert_eq!(force_norm(&[3.0, 0.0, 4.0, 100.0, 100.0, 100.0]), 5.0);
    }
}
