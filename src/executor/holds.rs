//! `Holds`: when the control loop holds the last setpoint ([`Setpoint::held`]: its pose and
//! wrench, zero desired twist; the stream clock does not advance) instead of moving on.
//!
//! - **Guarded transition** (DESIGN §12): when the stream enters a CF with more wrench
//!   directions than the previous one (`dim W` grows: a contact is added), the approach is under
//!   force control and may be slower than the time-based stream. At the end of the first segment
//!   of that CF the loop holds until the planned CF is recognised at the simulated pose, or
//!   [`ExecutorConfig::guard_timeout`] of simulated time has passed (then it goes on and the
//!   summary reports the timeout).
//! - **End-of-CF hold**: before the stream moves into another CF (or ends), the loop holds until
//!   the wrench error in W has settled ([`SettleTracker`]), at most
//!   [`ExecutorConfig::cf_end_hold`] of simulated time.

use super::config::ExecutorConfig;
use super::cursor::Offer;
use super::report::ReportBuilder;
use super::settle::SettleTracker;
use crate::task_generator::Setpoint;

/// The state of both holds. See the [module docs](self).
#[derive(Debug, Clone)]
pub(crate) struct Holds {
    guard_timeout: f64,
    cf_end_hold: f64,
    settle_tolerance: f64,
    /// The CF whose first segment ends in a guarded hold, and since when the hold has held.
    pending_guard: Option<usize>,
    guard_since: Option<f64>,
    /// Whether the current planned CF has been recognised since the stream entered it.
    recognised: bool,
    /// `dim W` of the current CF.
    dim_wrench: usize,
    /// Since when the end-of-CF hold has held.
    end_hold_since: Option<f64>,
    settle: SettleTracker,
}

impl Holds {
    /// The holds of `config` for a stream starting at `first`.
    pub(crate) fn new(config: &ExecutorConfig, first: &Setpoint) -> Self {
        Self {
            guard_timeout: config.guard_timeout,
            cf_end_hold: config.cf_end_hold,
            settle_tolerance: config.settle_tolerance,
            pending_guard: None,
            guard_since: None,
            recognised: false,
            dim_wrench: first.dim_wrench(),
            end_hold_since: None,
            settle: SettleTracker::default(),
        }
    }

    /// Whether the tick starting at simulated time `t` (s), where the stream offers `offer`,
    /// holds the setpoint. A guard that lets go (recognised, or timed out) is told to `report`.
    pub(crate) fn decide(&mut self, t: f64, offer: &Offer, report: &mut ReportBuilder) -> bool {
        let mut held = false;
        if let Some(cf) = self.pending_guard
            && offer.at_segment_end
            && !self.recognised
        {
            let since = *self.guard_since.get_or_insert(t);
            if t - since < self.guard_timeout {
                held = true;
            } else {
                report.guard_timeout(cf, t - since);
                self.pending_guard = None;
                self.guard_since = None;
            }
        }
        if let Some(cf) = self.pending_guard
            && self.recognised
        {
            if let Some(since) = self.guard_since {
                report.guard_held(cf, t - since);
            }
            self.pending_guard = None;
            self.guard_since = None;
        }
        if !held && offer.at_cf_end && self.cf_end_hold > 0.0 {
            let since = *self.end_hold_since.get_or_insert(t);
            if !self.settle.settled(t) && t - since < self.cf_end_hold {
                held = true;
            }
        }
        if !held {
            self.end_hold_since = None;
        }
        held
    }

    /// The stream takes `next`, the first setpoint of another CF: a guard is armed when it adds
    /// wrench directions.
    pub(crate) fn entering(&mut self, next: &Setpoint) {
        self.recognised = false;
        self.pending_guard = (next.dim_wrench() > self.dim_wrench).then_some(next.cf_index);
        self.dim_wrench = next.dim_wrench();
    }

    /// The tick at simulated time `t` (s) ended with a force error in W of `force_error` (N),
    /// and `recognised` says whether the planned CF was recognised at its pose.
    pub(crate) fn observe(&mut self, t: f64, force_error: f64, recognised: bool) {
        self.recognised |= recognised;
        self.settle.observe(t, force_error < self.settle_tolerance);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::se3::{Frame, Pose, Twist, Wrench};
    use crate::task_generator::Subspaces;
    use nalgebra::Point3;

    /// A setpoint of CF `cf` with `dim W = dim` (only the fields the holds read matter).
    fn sp(cf: usize, dim: usize) -> Setpoint {
        let r = Point3::origin();
        let mut subspaces = Subspaces::free(Frame::Environment, r);
        subspaces.dim_wrench = dim;
        Setpoint {
            seq: 0,
            time: 0.0,
            segment: cf,
            cf_index: cf,
            pose: Pose::identity(),
            twist: Twist::zero(Frame::Environment, r),
            wrench: Wrench::zero(Frame::Environment, r),
            subspaces,
        }
    }

    fn offer(at_segment_end: bool, at_cf_end: bool) -> Offer {
        Offer {
            target: 0.0,
            expired: true,
            crossing: at_segment_end || at_cf_end,
            at_segment_end,
            at_cf_end,
        }
    }

    /// Holds without the end-of-CF hold, so that only the guard decides.
    fn guard_only() -> ExecutorConfig {
        ExecutorConfig {
            cf_end_hold: 0.0,
            ..ExecutorConfig::default()
        }
    }

    fn report() -> ReportBuilder {
        ReportBuilder::new(&[], 1.0, 1.0)
    }

    #[test]
    fn a_cf_that_adds_a_contact_is_guarded_until_it_is_recognised() {
        let mut h = Holds::new(&guard_only(), &sp(0, 1));
        let mut r = report();
        h.entering(&sp(1, 3));
        assert!(!h.decide(0.0, &offer(false, false), &mut r));
        assert!(h.decide(0.1, &offer(true, false), &mut r));
        h.observe(0.1, 5.0, false);
        assert!(h.decide(0.2, &offer(true, false), &mut r));
        h.observe(0.2, 5.0, true);
        assert!(!h.decide(0.3, &offer(true, false), &mut r));
        let s = r.finish(0.0);
        let cf = s.cfs.iter().find(|c| c.cf_index == 1).unwrap();
        assert!((cf.guard_hold.unwrap() - 0.2).abs() < 1e-12);
        assert!(!cf.guard_timed_out);
    }

    #[test]
    fn a_guard_gives_up_after_its_timeout() {
        let config = guard_only();
        let mut h = Holds::new(&config, &sp(0, 1));
        let mut r = report();
        h.entering(&sp(1, 3));
        assert!(h.decide(1.0, &offer(true, false), &mut r));
        assert!(h.decide(
            1.0 + 0.9 * config.guard_timeout,
            &offer(true, false),
            &mut r
        ));
        assert!(!h.decide(1.0 + config.guard_timeout, &offer(true, false), &mut r));
        // Once given up, it does not hold again in the same CF.
        assert!(!h.decide(1.1 + config.guard_timeout, &offer(true, false), &mut r));
        let s = r.finish(0.0);
        assert!(s.cfs.iter().any(|c| c.cf_index == 1 && c.guard_timed_out));
    }

    #[test]
    fn a_cf_that_removes_a_contact_is_not_guarded() {
        let mut h = Holds::new(&guard_only(), &sp(0, 3));
        h.entering(&sp(1, 2));
        assert!(!h.decide(0.0, &offer(true, false), &mut report()));
    }

    #[test]
    fn the_end_of_a_cf_is_held_until_the_wrench_has_settled() {
        let config = ExecutorConfig::default();
        let mut h = Holds::new(&config, &sp(0, 1));
        let mut r = report();
        let dt = 0.01;
        // Unsettled: held.
        h.observe(0.0, 5.0, false);
        assert!(h.decide(0.0, &offer(false, true), &mut r));
        // Under the tolerance from t = 0.1: held until SETTLED_DWELL later.
        let mut released = None;
        for k in 10..100 {
            let t = k as f64 * dt;
            h.observe(t, 0.5 * config.settle_tolerance, false);
            if !h.decide(t, &offer(false, true), &mut r) {
                released = Some(t);
                break;
            }
        }
        let t = released.unwrap();
        assert!(
            (t - 0.1 - crate::executor::SETTLED_DWELL).abs() < 1.5 * dt,
            "{t}"
        );
    }

    #[test]
    fn the_end_hold_lets_go_after_cf_end_hold_even_unsettled() {
        let config = ExecutorConfig::default();
        let mut h = Holds::new(&config, &sp(0, 1));
        let mut r = report();
        h.observe(0.0, 5.0, false);
        assert!(h.decide(0.0, &offer(false, true), &mut r));
        assert!(h.decide(0.9 * config.cf_end_hold, &offer(false, true), &mut r));
        assert!(!h.decide(config.cf_end_hold, &offer(false, true), &mut r));
    }
}
