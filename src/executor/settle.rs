//! When a CF's wrench error counts as settled: one rule, shared by the stream's settle hold
//! (with the stream's tolerance and dwell) and the "settled" RMS figures of the run summary
//! (with [`SETTLED_DWELL`]).
//!
//! The force error in `W` (N) must stay below a tolerance for a dwell of simulated time: the
//! error counts as settled at the first tick whose time is at least the dwell after the first
//! tick of the run of ticks under the tolerance (the tick times as the simulation reports
//! them, with no slack).

/// How long (s) the force error in W must stay below the settle tolerance for the run summary
/// to count a CF as settled (its settled RMS figures start).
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
    /// for `dwell` (s): a stream's [`Settle::dwell_s`](crate::task_generator::Settle), or
    /// [`SETTLED_DWELL`] for the run summary.
    pub fn settled(&self, t: f64, dwell: f64) -> bool {
        self.since.is_some_and(|s| t - s >= dwell)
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
            if settled_at.is_none() && tr.settled(t, SETTLED_DWELL) {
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
        assert!(!tr.settled(0.2, SETTLED_DWELL));
        assert!(tr.settled(0.3, SETTLED_DWELL));
        tr.observe(0.31, false);
        assert!(!tr.settled(0.31, SETTLED_DWELL));
        tr.observe(0.32, true);
        assert!(!tr.settled(0.5, SETTLED_DWELL));
        assert!(tr.settled(0.58, SETTLED_DWELL));
    }

    #[test]
    fn force_norm_ignores_the_torque() {
        assert_eq!(force_norm(&[3.0, 0.0, 4.0, 100.0, 100.0, 100.0]), 5.0);
    }
}
