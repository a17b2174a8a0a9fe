//! `StreamCursor`: where the control loop is in the setpoint stream.
//!
//! The cursor holds the setpoint in use (`current`), at most one received setpoint ahead of it
//! (the lookahead), the state of the connection as the follower's events report it, and the
//! **stream clock**: the setpoint time the controller is at. The clock advances by one control
//! period per tick, except while a setpoint is held; setpoints are taken when the clock reaches
//! their time. A setpoint is valid until its successor's time, or for one stream period (the
//! time between the last two setpoints taken) when the successor has not arrived.

use std::sync::mpsc::RecvTimeoutError;
use std::time::{Duration, Instant};

use super::config::ExecError;
use super::source::{Clock, EventSource, StreamEvent};
use crate::task_generator::Setpoint;

/// Waits for the stream's first setpoint (it places the object), at most `timeout` after the
/// last event.
pub(crate) fn first_setpoint(
    source: &mut dyn EventSource,
    clock: &dyn Clock,
    timeout: Duration,
) -> Result<Setpoint, ExecError> {
    loop {
        match source.next_event(clock.now() + timeout, clock) {
            Ok(StreamEvent::Setpoint(sp)) => return Ok(*sp),
            Ok(StreamEvent::Disconnected(_) | StreamEvent::Reconnected) => continue,
            Ok(StreamEvent::End) => return Err(ExecError::Stream("the stream is empty".into())),
            Ok(StreamEvent::Failed(e)) => return Err(ExecError::Stream(e)),
            Err(_) => return Err(ExecError::Stream("no first setpoint".into())),
        }
    }
}

/// Whether `n` continues the part of the stream `current` is in: the same segment with the same
/// guard and settle condition.
fn same_part(n: &Setpoint, current: &Setpoint) -> bool {
    n.segment == current.segment && n.guard == current.guard && n.settle == current.settle
}

/// Where the stream stands at the start of a tick ([`StreamCursor::poll`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Offer {
    /// The stream time this tick would reach.
    pub target: f64,
    /// Whether the current setpoint has run out by `target` (its successor is due).
    pub expired: bool,
    /// Whether this tick crosses into the lookahead (or past the end of the stream).
    pub crossing: bool,
    /// Crossing into another segment (or past the end).
    pub at_segment_end: bool,
    /// Crossing out of the current setpoint's guard: into a setpoint without it or with another
    /// one (or past the end). Only meaningful when the current setpoint carries a guard.
    pub at_guard_end: bool,
    /// Crossing into another CF (or past the end).
    pub at_cf_end: bool,
}

/// What [`StreamCursor::advance`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Advance {
    /// Whether the tick has a valid setpoint (a new one, or the current one still in time).
    pub fresh: bool,
    /// How many setpoints were taken.
    pub took: usize,
    /// The stream time until which the current setpoint is valid.
    pub valid_until: f64,
}

/// The setpoint in use, the lookahead, the connection and the stream clock. See the
/// [module docs](self).
#[derive(Debug, Clone)]
pub(crate) struct StreamCursor {
    current: Setpoint,
    lookahead: Option<Setpoint>,
    connected: bool,
    ended: bool,
    disconnected_at: Option<Instant>,
    clock: f64,
    period: f64,
    dt: f64,
    eps: f64,
}

impl StreamCursor {
    /// A cursor at `first`, for a control period `dt` (s).
    pub(crate) fn new(first: Setpoint, dt: f64) -> Self {
        Self {
            clock: first.time,
            current: first,
            lookahead: None,
            connected: true,
            ended: false,
            disconnected_at: None,
            period: dt,
            dt,
            eps: 1e-6 * dt,
        }
    }

    /// The setpoint in use.
    pub(crate) fn current(&self) -> &Setpoint {
        &self.current
    }

    /// Whether the stream is connected.
    pub(crate) fn connected(&self) -> bool {
        self.connected
    }

    /// Whether the current setpoint runs out during the next tick: only then is the tick worth
    /// waiting for its successor.
    pub(crate) fn due(&self) -> bool {
        self.clock + self.dt + self.eps >= self.current.time + self.period
    }

    /// Receives events until a setpoint newer than the current one lands in the lookahead, the
    /// stream ends or `until` passes (at once when `until` is now: only what is already queued
    /// is read).
    fn receive(
        &mut self,
        source: &mut dyn EventSource,
        clock: &dyn Clock,
        until: Instant,
    ) -> Result<(), ExecError> {
        let after = self.current.seq;
        loop {
            match source.next_event(until, clock) {
                Ok(StreamEvent::Setpoint(sp)) => {
                    if sp.seq > after {
                        self.lookahead = Some(*sp);
                        return Ok(());
                    }
                }
                Ok(StreamEvent::Disconnected(e)) => {
                    tracing::warn!(error = %e, seq = after, "setpoint stream lost; arm stopped");
                    self.connected = false;
                    self.disconnected_at.get_or_insert_with(|| clock.now());
                }
                Ok(StreamEvent::Reconnected) => {
                    self.connected = true;
                    self.disconnected_at = None;
                }
                Ok(StreamEvent::End) | Err(RecvTimeoutError::Disconnected) => {
                    self.ended = true;
                    return Ok(());
                }
                Ok(StreamEvent::Failed(e)) => return Err(ExecError::Stream(e)),
                Err(RecvTimeoutError::Timeout) => return Ok(()),
            }
        }
    }

    /// Starts a tick: keeps one setpoint in the lookahead (waiting for it until `wait_until`,
    /// which the caller sets to now unless [`due`](Self::due)), fails the run when the stream
    /// has been lost for more than `timeout`, and says what the tick would cross.
    pub(crate) fn poll(
        &mut self,
        source: &mut dyn EventSource,
        clock: &dyn Clock,
        wait_until: Instant,
        timeout: Duration,
    ) -> Result<Offer, ExecError> {
        let target = self.clock + self.dt;
        let expired = self.due();
        if self.lookahead.is_none() && !self.ended {
            self.receive(source, clock, wait_until)?;
        }
        if let Some(at) = self.disconnected_at
            && clock.now().saturating_duration_since(at) > timeout
        {
            return Err(ExecError::Stream(format!("lost for more than {timeout:?}")));
        }
        let next = self.lookahead.as_ref();
        let crossing = match next {
            Some(n) => n.time <= target + self.eps,
            None => self.ended && expired,
        };
        Ok(Offer {
            target,
            expired,
            crossing,
            at_segment_end: crossing && next.is_none_or(|n| n.segment != self.current.segment),
            at_guard_end: crossing && next.is_none_or(|n| n.guard != self.current.guard),
            at_cf_end: crossing && next.is_none_or(|n| n.cf_index != self.current.cf_index),
        })
    }

    /// Advances the stream clock and takes every setpoint now due, unless the tick is `held`;
    /// `taking` sees each setpoint taken with the one before it (before it becomes current).
    /// A setpoint that starts another segment, or changes the guard or settle condition, is
    /// taken only as the first of a tick, so the holds see every boundary the stream states.
    ///
    /// Past the current setpoint's validity the clock stalls one tick short of the successor's
    /// time, so that the stream resumes where it stopped (and the tick is not fresh: the
    /// watchdog counts it as late).
    pub(crate) fn advance(
        &mut self,
        offer: &Offer,
        held: bool,
        source: &mut dyn EventSource,
        clock: &dyn Clock,
        taking: &mut dyn FnMut(&Setpoint, &Setpoint),
    ) -> Result<Advance, ExecError> {
        let (target, eps) = (offer.target, self.eps);
        let mut fresh = false;
        let mut took = 0;
        if !held {
            while let Some(next) = self
                .lookahead
                .take_if(|n| n.time <= target + eps && (took == 0 || same_part(n, &self.current)))
            {
                taking(&self.current, &next);
                if next.time > self.current.time {
                    self.period = next.time - self.current.time;
                }
                self.current = next;
                took += 1;
                fresh = true;
                if !self.ended {
                    self.receive(source, clock, clock.now())?;
                }
            }
        }
        let valid_until = self
            .lookahead
            .as_ref()
            .map_or(self.current.time + self.period, |n| n.time);
        if !held {
            fresh |= target + eps < valid_until;
            self.clock = if fresh {
                target
            } else {
                self.clock.max(valid_until - self.dt)
            };
        }
        Ok(Advance {
            fresh,
            took,
            valid_until,
        })
    }

    /// Whether the stream is over: its last setpoint has had its time (and any hold).
    pub(crate) fn finished(&self, offer: &Offer, held: bool, advance: &Advance) -> bool {
        self.ended && self.lookahead.is_none() && !held && advance.took == 0 && offer.expired
    }

    /// The current setpoint carried to the stream clock by eq 17 (the control rate may be
    /// higher than the stream's), at most to `valid_until`.
    pub(crate) fn setpoint(&self, valid_until: f64) -> Setpoint {
        self.current.at(self.clock.min(valid_until))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::executor::WallClock;
    use crate::se3::{Frame, Pose, Twist, Wrench};
    use crate::task_generator::Subspaces;
    use nalgebra::Point3;
    use std::collections::VecDeque;

    /// Events already queued; then the end of the stream.
    struct Queue(VecDeque<StreamEvent>);

    impl EventSource for Queue {
        fn next_event(
            &mut self,
            _until: Instant,
            _clock: &dyn Clock,
        ) -> Result<StreamEvent, RecvTimeoutError> {
            self.0.pop_front().ok_or(RecvTimeoutError::Disconnected)
        }
    }

    fn sp(seq: u64, time: f64, segment: usize) -> Setpoint {
        let r = Point3::origin();
        Setpoint {
            seq,
            time,
            segment,
            cf_index: segment,
            pose: Pose::identity(),
            twist: Twist::zero(Frame::Environment, r),
            wrench: Wrench::zero(Frame::Environment, r),
            subspaces: Subspaces::free(Frame::Environment, r),
            guard: None,
            settle: None,
            blend: None,
        }
    }

    /// Runs ticks of `dt` over `setpoints` (all queued); returns per tick the sequence number in
    /// use and whether the tick was fresh, until the stream is finished.
    fn ticks(setpoints: Vec<Setpoint>, dt: f64) -> Vec<(u64, bool)> {
        let clock = WallClock;
        let mut events: VecDeque<StreamEvent> = setpoints
            .into_iter()
            .map(|s| StreamEvent::Setpoint(Box::new(s)))
            .collect();
        let StreamEvent::Setpoint(first) = events.pop_front().unwrap() else {
            unreachable!()
        };
        let mut source = Queue(events);
        let mut c = StreamCursor::new(*first, dt);
        let mut out = Vec::new();
        for _ in 0..100 {
            let offer = c
                .poll(&mut source, &clock, clock.now(), Duration::from_secs(1))
                .unwrap();
            let a = c
                .advance(&offer, false, &mut source, &clock, &mut |_, _| {})
                .unwrap();
            if c.finished(&offer, false, &a) {
                return out;
            }
            out.push((c.current().seq, a.fresh));
        }
        panic!("the stream did not finish: {out:?}");
    }

    #[test]
    fn a_slower_control_rate_takes_every_setpoint_due_in_a_tick() {
        // A 100 Hz stream at 50 Hz: two setpoints per tick.
        let sps = (0..7).map(|k| sp(k, k as f64 * 0.01, 0)).collect();
        let t = ticks(sps, 0.02);
        assert_eq!(t, vec![(2, true), (4, true), (6, true)]);
    }

    #[test]
    fn a_setpoint_that_starts_a_segment_is_taken_first_in_its_tick() {
        // The 2nd setpoint starts segment 1: the first tick stops before it.
        let sps = vec![
            sp(0, 0.0, 0),
            sp(1, 0.01, 0),
            sp(2, 0.02, 1),
            sp(3, 0.03, 1),
        ];
        let t = ticks(sps, 0.02);
        assert_eq!(t[0], (1, true));
        assert_eq!(t[1].0, 3);
    }

    #[test]
    fn a_faster_control_rate_carries_a_setpoint_over_several_ticks() {
        // A 100 Hz stream at 400 Hz: each setpoint is used for four ticks.
        let sps = (0..3).map(|k| sp(k, k as f64 * 0.01, 0)).collect();
        let t = ticks(sps, 0.0025);
        let seqs: Vec<u64> = t.iter().map(|(s, _)| *s).collect();
        assert_eq!(seqs, vec![0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2]);
        assert!(t.iter().all(|(_, fresh)| *fresh));
    }
}
