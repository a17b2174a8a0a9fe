//! The setpoint watchdog: when the next setpoint is more than `limit` ticks late, the arm is
//! commanded zero twist until setpoints arrive again.

/// Counts consecutive ticks without a new setpoint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Watchdog {
    limit: u32,
    late: u32,
}

impl Watchdog {
    /// A watchdog that trips after more than `limit` late ticks (the limit is 2).
    pub fn new(limit: u32) -> Self {
        Self { limit, late: 0 }
    }

    /// Records one tick; `fresh` says whether a new setpoint arrived for it. Returns whether
    /// the arm must be stopped (zero twist) this tick.
    pub fn tick(&mut self, fresh: bool) -> bool {
        if fresh {
            self.late = 0;
        } else {
            self.late = self.late.saturating_add(1);
        }
        self.tripped()
    }

    /// Whether the watchdog is tripped (more than `limit` ticks late).
    pub fn tripped(&self) -> bool {
        self.late > self.limit
    }

    /// Consecutive late ticks so far.
    pub fn late_ticks(&self) -> u32 {
        self.late
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trips_after_more_than_limit_late_ticks_and_recovers() {
        let mut w = Watchdog::new(2);
        assert!(!w.tick(true));
        assert!(!w.tick(false));
        assert!(!w.tick(false));
        assert!(w.tick(false));
        assert!(w.tick(false));
        assert!(!w.tick(true));
    }
}
