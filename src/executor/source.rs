//! What the control loop waits on: the stream follower's [`StreamEvent`]s from an
//! [`EventSource`], and the wall [`Clock`]. Both are traits, so that a test can run the loop on
//! a simulated clock with a scripted stream (no sleeping, no threads).

use std::sync::mpsc::{Receiver, RecvTimeoutError};
use std::time::Instant;

use crate::task_generator::Setpoint;

/// What the stream follower tells the loop.
#[derive(Debug, Clone)]
pub enum StreamEvent {
    /// The next setpoint.
    Setpoint(Box<Setpoint>),
    /// The connection was lost; the follower is reconnecting.
    Disconnected(String),
    /// The stream is back (resumed from the last sequence number + 1).
    Reconnected,
    /// Every setpoint has been sent.
    End,
    /// The follower gave up (reconnect attempts exhausted, or the server refused).
    Failed(String),
}

/// The wall clock of the control loop: deadlines, timeouts, the real-time pacing.
pub trait Clock {
    /// The current instant.
    fn now(&self) -> Instant;
    /// Returns at `deadline` (at once if it has passed).
    fn sleep_until(&self, deadline: Instant);
}

/// The real clock ([`Instant::now`], [`std::thread::sleep`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct WallClock;

impl Clock for WallClock {
    fn now(&self) -> Instant {
        Instant::now()
    }

    fn sleep_until(&self, deadline: Instant) {
        let now = Instant::now();
        if deadline > now {
            std::thread::sleep(deadline - now);
        }
    }
}

/// Where the control loop's [`StreamEvent`]s come from.
pub trait EventSource {
    /// The next event, waiting for it until `until` on `clock` at the latest (not at all when
    /// `until` has passed). [`RecvTimeoutError::Timeout`] when none came in time,
    /// [`RecvTimeoutError::Disconnected`] when the source is gone for good.
    fn next_event(
        &mut self,
        until: Instant,
        clock: &dyn Clock,
    ) -> Result<StreamEvent, RecvTimeoutError>;
}

impl EventSource for &Receiver<StreamEvent> {
    fn next_event(
        &mut self,
        until: Instant,
        clock: &dyn Clock,
    ) -> Result<StreamEvent, RecvTimeoutError> {
        self.recv_timeout(until.saturating_duration_since(clock.now()))
    }
}

impl EventSource for Receiver<StreamEvent> {
    fn next_event(
        &mut self,
        until: Instant,
        clock: &dyn Clock,
    ) -> Result<StreamEvent, RecvTimeoutError> {
        (&*self).next_event(until, clock)
    }
}
