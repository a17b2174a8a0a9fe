//! The running offset refit of [`super::feedback`], paced by **simulated time** and run **off
//! the control thread**.
//!
//! - **Pacing.** Refits are due on a grid of simulated time anchored at `t = 0`: every
//!   [`FIRST_REFIT_PERIOD`] until a refit is accepted (the recogniser then tests against the
//!   fitted model), then every [`REFIT_PERIOD`]; back to the short period when a refit is no
//!   longer accepted. Contact samples are taken on a grid of [`SAMPLE_PERIOD`]. So the schedule
//!   is the same at any control rate (100 Hz or 1 kHz alike), not a count of ticks.
//! - **Off the control thread.** At a due tick the control thread only copies a subsample of the
//!   contact samples ([`OffsetEstimator::subsample`], at most [`REFIT_SAMPLES`], the CFs'
//!   constraints shared) and hands it to a thread of its own, which runs the trimmed
//!   Levenberg–Marquardt refit ([`OffsetEstimator::refine_trimmed`]).
//! - **Deterministic.** The answer is applied at the first tick at least [`REFIT_LATENCY`]
//!   (simulated) after the request, whatever the wall clock: the control thread waits for the
//!   thread there if it is not done yet (in real time a refit takes a few milliseconds, far
//!   less than the latency, so it never waits in practice). A run is the same, tick for tick,
//!   with the same seed, in fast mode and in real time, on a loaded machine or not.

use std::thread::JoinHandle;

use crate::estimation::{EstimationError, OffsetEstimate, OffsetEstimator, Trim};
use crate::se3::Pose;

/// Simulated time (s) between two refits until one is accepted (and after one is no longer
/// accepted): the nominal model may be off, and the sooner the recogniser tests against the
/// fitted one the better.
pub const FIRST_REFIT_PERIOD: f64 = 0.25;

/// Simulated time (s) between two refits once one is accepted.
pub const REFIT_PERIOD: f64 = 1.0;

/// Simulated time (s) from a refit's request to the tick its answer is applied at.
pub const REFIT_LATENCY: f64 = 0.05;

/// Simulated time (s) between two contact samples (taken only while the recognised CF is
/// likely; see [`super::feedback::SAMPLE_CERTAINTY`]).
pub const SAMPLE_PERIOD: f64 = 0.05;

/// A refit uses at most about this many samples (every k-th) and this many
/// Levenberg–Marquardt steps per trimming round, warm-started from the last estimate.
pub const REFIT_SAMPLES: usize = 300;

/// See [`REFIT_SAMPLES`].
pub const REFIT_ITERATIONS: usize = 6;

/// Slack (s) in comparing simulated times (a time summed from many `dt`s is not exact).
const EPS: f64 = 1e-9;

/// A grid of simulated time anchored at 0: due at the first tick at or after each multiple of
/// the period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Grid {
    next: Option<f64>,
}

impl Grid {
    /// A grid not started yet (its first point is the first multiple of the period after the
    /// first time it is asked about).
    pub(crate) fn new() -> Self {
        Self { next: None }
    }

    /// Whether a point of the grid of `period` is due at `t`; when it is, the next one is the
    /// following multiple of `period` after `t` (points missed are skipped).
    pub(crate) fn due(&mut self, t: f64, period: f64) -> bool {
        let next = *self
            .next
            .get_or_insert_with(|| ((t + EPS) / period).floor() * period + period);
        if t + EPS < next {
            return false;
        }
        self.next = Some(((t + EPS) / period).floor() * period + period);
        true
    }

    /// Moves the next point to the first multiple of `period` after `t` (a period change).
    pub(crate) fn restart(&mut self, t: f64, period: f64) {
        self.next = Some(((t + EPS) / period).floor() * period + period);
    }
}

/// A refit being made on its thread.
#[derive(Debug)]
struct Pending {
    /// When (s, simulated) it was asked for.
    requested_at: f64,
    handle: JoinHandle<Result<OffsetEstimate, EstimationError>>,
}

/// The refit's schedule and the refit in flight. See the [module docs](self).
#[derive(Debug)]
pub(crate) struct RunningRefit {
    grid: Grid,
    /// Whether the last refit applied was accepted (the long period is then in force).
    accepted: bool,
    pending: Option<Pending>,
    /// When (s, simulated) each refit was asked for, in order.
    requests: Vec<f64>,
}

impl RunningRefit {
    /// No refit yet.
    pub(crate) fn new() -> Self {
        Self {
            grid: Grid::new(),
            accepted: false,
            pending: None,
            requests: Vec::new(),
        }
    }

    /// The period in force.
    fn period(&self) -> f64 {
        if self.accepted {
            REFIT_PERIOD
        } else {
            FIRST_REFIT_PERIOD
        }
    }

    /// At the tick of simulated time `t`: when a refit is due and none is in flight, starts one
    /// on a thread of its own, on a subsample of `estimator` warm-started at `from` (the last
    /// estimate of the fixed model's pose), when it holds at least `min_samples` samples.
    /// Returns whether one was started.
    pub(crate) fn maybe_start(
        &mut self,
        t: f64,
        estimator: &OffsetEstimator,
        from: &Pose,
        min_samples: usize,
    ) -> bool {
        let period = self.period();
        if self.pending.is_some() || !self.grid.due(t, period) || estimator.len() < min_samples {
            return false;
        }
        let sub = estimator.subsample(REFIT_SAMPLES);
        let from = *from;
        let spawned = std::thread::Builder::new()
            .name("cfplan-refit".into())
            .spawn(move || {
                sub.refine_trimmed(&from, REFIT_ITERATIONS, usize::MAX, &Trim::default())
            });
        match spawned {
            Ok(handle) => {
                self.requests.push(t);
                self.pending = Some(Pending {
                    requested_at: t,
                    handle,
                });
                true
            }
            Err(e) => {
                tracing::warn!(error = %e, "no thread for the offset refit; skipped");
                false
            }
        }
    }

    /// At the tick of simulated time `t`: the answer of the refit in flight, when it was asked
    /// for at least [`REFIT_LATENCY`] ago (waiting for its thread if need be); `None` otherwise.
    /// A refit whose thread panicked answers as no samples.
    pub(crate) fn take_answer(
        &mut self,
        t: f64,
    ) -> Option<Result<OffsetEstimate, EstimationError>> {
        let p = self.pending.as_ref()?;
        if t + EPS < p.requested_at + REFIT_LATENCY {
            return None;
        }
        let p = self.pending.take()?;
        if !p.handle.is_finished() {
            tracing::debug!(t, "waiting for the offset refit past its latency");
        }
        Some(p.handle.join().unwrap_or_else(|_| {
            tracing::warn!("the offset refit thread panicked");
            Err(EstimationError::NoSamples)
        }))
    }

    /// Records whether the refit answered at `t` was accepted: the period changes with it
    /// (from the grid point after `t`).
    pub(crate) fn set_accepted(&mut self, t: f64, accepted: bool) {
        if accepted != self.accepted {
            self.accepted = accepted;
            let period = self.period();
            self.grid.restart(t, period);
        }
    }

    /// When (s, simulated) each refit was asked for.
    pub(crate) fn requests(&self) -> &[f64] {
        &self.requests
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The grid points hit by ticks of `dt` over `[0, until]`, with the period switched to
    /// the long one from `switch_at` on.
    fn schedule(dt: f64, until: f64, switch_at: f64) -> Vec<f64> {
        let mut grid = Grid::new();
        let mut accepted = false;
        let mut hits = Vec::new();
        let mut t = 0.0;
        while t <= until {
            t += dt;
            if !accepted && t + EPS >= switch_at {
                accepted = true;
                grid.restart(t, REFIT_PERIOD);
            }
            let period = if accepted {
                REFIT_PERIOD
            } else {
                FIRST_REFIT_PERIOD
            };
            if grid.due(t, period) {
                hits.push(t);
            }
        }
        hits
    }

    #[test]
    fn the_refit_schedule_is_the_same_in_simulated_time_at_100_hz_and_1_khz() {
        let slow = schedule(0.01, 6.0, 1.1);
        let fast = schedule(0.001, 6.0, 1.1);
        assert_eq!(slow.len(), fast.len(), "{slow:?} vs {fast:?}");
        for (a, b) in slow.iter().zip(&fast) {
            assert!((a - b).abs() < 1e-6, "{slow:?} vs {fast:?}");
        }
        // 0.25 s apart until the switch at 1.1 s, then 1 s apart from 2 s on.
        let expected = [0.25, 0.5, 0.75, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        assert_eq!(slow.len(), expected.len(), "{slow:?}");
        for (a, b) in slow.iter().zip(expected) {
            assert!((a - b).abs() < 1e-6, "{slow:?}");
        }
    }
}
