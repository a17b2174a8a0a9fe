//! `Holds`: when the control loop holds the last setpoint ([`Setpoint::held`]: its pose and
//! wrench, zero desired twist; the stream clock does not advance) instead of moving on. The
//! loop holds exactly where the stream says so, with the stream's limits, and nowhere else
//! (the clock semantics documented on [`Setpoint`]):
//!
//! - **Guard** ([`Guard`](crate::task_generator::Guard)): at the end of a segment whose
//!   setpoints carry a guard, until the planned CF has been recognised since the segment
//!   began, at most the guard's `max_wait_s` of simulated time (then it goes on and the summary
//!   reports the timeout).
//! - **Settle** ([`Settle`](crate::task_generator::Settle)): at the end of a CF whose last
//!   setpoints carry a settle condition, until the force error in W has stayed under its
//!   `tolerance` for its `dwell_s` ([`SettleTracker`]), at most its `max_wait_s`.

use super::cursor::Offer;
use super::report::ReportBuilder;
use super::settle::SettleTracker;
use crate::task_generator::{Guard, Setpoint};

/// The state of both holds. See the [module docs](self).
#[derive(Debug, Clone, Default)]
pub(crate) struct Holds {
    /// The guard of the segment in use, and whether its CF has been recognised since the
    /// segment began (or the guard has given up).
    guard: Option<(Guard, bool)>,
    /// Since when the guard has held.
    guard_since: Option<f64>,
    /// Since when the settle hold has held.
    settle_since: Option<f64>,
    settle: SettleTracker,
}

impl Holds {
    /// The holds for a stream starting at `first`.
    pub(crate) fn new(first: &Setpoint) -> Self {
        Self {
            guard: first.guard.map(|g| (g, false)),
            ..Self::default()
        }
    }

    /// Whether the tick starting at simulated time `t` (s), where the stream offers `offer`
    /// after `current`, holds the setpoint. A hold that lets go is told to `report`.
    pub(crate) fn decide(
        &mut self,
        t: f64,
        current: &Setpoint,
        offer: &Offer,
        report: &mut ReportBuilder,
    ) -> bool {
        let mut held = false;
        if let Some((g, done)) = &mut self.guard {
            if *done {
                if let Some(since) = self.guard_since.take() {
                    report.guard_held(g.cf, t - since);
                }
            } else if offer.at_guard_end {
                let since = *self.guard_since.get_or_insert(t);
                if t - since < g.max_wait_s {
                    held = true;
                } else {
                    report.guard_timeout(g.cf, t - since);
                    self.guard_since = None;
                    *done = true;
                }
            }
        }
        if !held
            && offer.at_cf_end
            && let Some(s) = current.settle
        {
            let since = *self.settle_since.get_or_insert(t);
            if !self.settle.settled(t, s.dwell_s) {
                if t - since < s.max_wait_s {
                    held = true;
                } else {
                    report.settle_timeout(current.cf_index, t - since);
                }
            } else if t > since {
                report.settle_held(current.cf_index, t - since);
            }
        }
        if !held {
            self.settle_since = None;
        }
        held
    }

    /// The stream takes `next` after `previous`: a guard is armed when `next` carries another
    /// one than `previous`; the settle dwell restarts in another CF.
    pub(crate) fn taking(&mut self, previous: &Setpoint, next: &Setpoint) {
        if next.guard != previous.guard {
            self.guard = next.guard.map(|g| (g, false));
            self.guard_since = None;
        }
        if next.cf_index != previous.cf_index {
            self.settle = SettleTracker::default();
        }
    }

    /// The tick at simulated time `t` (s) on `current` ended with a force error in W of
    /// `force_error` (N), and `recognised` says whether the planned CF was recognised at its
    /// pose.
    pub(crate) fn observe(
        &mut self,
        t: f64,
        current: &Setpoint,
        force_error: f64,
        recognised: bool,
    ) {
        if let Some((_, done)) = &mut self.guard {
            *done |= recognised;
        }
        let tolerance = current.settle.map_or(f64::INFINITY, |s| s.tolerance);
        self.settle.observe(t, force_error < tolerance);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::se3::{Frame, Pose, Twist, Wrench};
    use crate::task_generator::{CfContacts, Settle, Subspaces};
    use nalgebra::Point3;

    /// A setpoint of CF `cf` (only the fields the holds read matter).
    fn sp(cf: usize) -> Setpoint {
        let r = Point3::origin();
        Setpoint {
            seq: 0,
            time: 0.0,
            segment: cf,
            cf_index: cf,
            pose: Pose::identity(),
            twist: Twist::zero(Frame::Environment, r),
            wrench: Wrench::zero(Frame::Environment, r),
            subspaces: Subspaces::free(Frame::Environment, r),
            guard: None,
            settle: None,
            blend: None,
        }
    }

    fn guarded(cf: usize, max_wait_s: f64) -> Setpoint {
        Setpoint {
            guard: Some(Guard {
                cf,
                until_cf: CfContacts::default(),
                max_wait_s,
                approach_speed: 2e-3,
                gap: 1e-3,
            }),
            ..sp(cf)
        }
    }

    fn settling(cf: usize) -> Setpoint {
        Setpoint {
            settle: Some(SETTLE),
            ..sp(cf)
        }
    }

    const SETTLE: Settle = Settle {
        tolerance: 1.0,
        dwell_s: 0.25,
        max_wait_s: 2.0,
        expected_s: 1.0,
    };

    fn offer(at_guard_end: bool, at_cf_end: bool) -> Offer {
        Offer {
            target: 0.0,
            expired: true,
            crossing: at_guard_end || at_cf_end,
            at_segment_end: at_guard_end || at_cf_end,
            at_guard_end,
            at_cf_end,
        }
    }

    fn report() -> ReportBuilder {
        ReportBuilder::new(&[], 1.0, 1.0)
    }

    #[test]
    fn a_guarded_segment_is_held_at_its_end_until_its_cf_is_recognised() {
        let g = guarded(1, 3.0);
        let mut h = Holds::new(&sp(0));
        let mut r = report();
        h.taking(&sp(0), &g);
        assert!(!h.decide(0.0, &g, &offer(false, false), &mut r));
        assert!(h.decide(0.1, &g, &offer(true, false), &mut r));
        h.observe(0.1, &g, 5.0, false);
        assert!(h.decide(0.2, &g, &offer(true, false), &mut r));
        h.observe(0.2, &g, 5.0, true);
        assert!(!h.decide(0.3, &g, &offer(true, false), &mut r));
        let s = r.finish(0.0);
        let cf = s.cfs.iter().find(|c| c.cf_index == 1).unwrap();
        assert!((cf.guard_hold.unwrap() - 0.2).abs() < 1e-12);
        assert!(!cf.guard_timed_out);
    }

    #[test]
    fn a_guard_gives_up_after_the_streams_max_wait() {
        let g = guarded(1, 0.5);
        let mut h = Holds::new(&sp(0));
        let mut r = report();
        h.taking(&sp(0), &g);
        assert!(h.decide(1.0, &g, &offer(true, false), &mut r));
        assert!(h.decide(1.45, &g, &offer(true, false), &mut r));
        assert!(!h.decide(1.5, &g, &offer(true, false), &mut r));
        // Once given up, it does not hold again in the same segment.
        assert!(!h.decide(1.6, &g, &offer(true, false), &mut r));
        let s = r.finish(0.0);
        assert!(s.cfs.iter().any(|c| c.cf_index == 1 && c.guard_timed_out));
    }

    #[test]
    fn no_guard_in_the_stream_no_hold() {
        let mut h = Holds::new(&sp(0));
        h.taking(&sp(0), &sp(1));
        assert!(!h.decide(0.0, &sp(1), &offer(true, true), &mut report()));
    }

    #[test]
    fn the_end_of_a_cf_is_held_until_the_wrench_has_settled() {
        let s = settling(0);
        let mut h = Holds::new(&s);
        let mut r = report();
        let dt = 0.01;
        h.observe(0.0, &s, 5.0, false);
        assert!(h.decide(0.0, &s, &offer(false, true), &mut r));
        // Under the tolerance from t = 0.1: held until the stream's dwell later.
        let mut released = None;
        for k in 10..100 {
            let t = k as f64 * dt;
            h.observe(t, &s, 0.5 * SETTLE.tolerance, false);
            if !h.decide(t, &s, &offer(false, true), &mut r) {
                released = Some(t);
                break;
            }
        }
        let t = released.unwrap();
        assert!((t - 0.1 - SETTLE.dwell_s).abs() < 1.5 * dt, "{t}");
    }

    #[test]
    fn the_settle_hold_lets_go_after_the_streams_max_wait_even_unsettled() {
        let s = settling(0);
        let mut h = Holds::new(&s);
        let mut r = report();
        h.observe(0.0, &s, 5.0, false);
        assert!(h.decide(0.0, &s, &offer(false, true), &mut r));
        assert!(h.decide(0.9 * SETTLE.max_wait_s, &s, &offer(false, true), &mut r));
        assert!(!h.decide(SETTLE.max_wait_s, &s, &offer(false, true), &mut r));
        // A CF end without a settle condition is not held.
        assert!(!h.decide(0.0, &sp(0), &offer(false, true), &mut r));
    }
}
