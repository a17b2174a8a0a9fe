//! The control loop: one tick = (maybe) the next setpoint, the hybrid controller on the last
//! measurement, one simulation step with the commanded twist, CF recognition, a telemetry
//! record.
//!
//! Safety:
//! - **watchdog**: when no new setpoint arrives for a tick, the last one is reused; after more
//!   than [`ExecutorConfig::watchdog_ticks`] such ticks the arm is commanded zero twist;
//! - **lost connection**: zero twist at once, until the follower has resumed the stream from
//!   the last sequence number received;
//! - **wrench limit**: a measured force above [`ExecutorConfig::wrench_limit`] stops the arm and
//!   aborts the run with [`ExecError::WrenchLimit`].
//!
//! **Guarded transitions** (DESIGN §12): when the stream enters a CF with more wrench
//! directions than the previous one (`dim W` grows: a contact is added), the approach is under
//! force control and may be slower than the time-based stream. At the end of the first segment
//! of that CF the loop holds the last setpoint ([`Setpoint::held`]: its pose and wrench, zero
//! desired twist; the stream's time does not advance) until the
//! planned CF is recognised at the simulated pose, or [`ExecutorConfig::guard_timeout`] of
//! simulated time has passed (then it goes on and the summary reports the timeout).
//!
//! Recognition (`classify`, tens of µs with the broad phase) runs every tick by default;
//! [`ExecutorConfig::recognise_every`] can thin it out (it still runs every tick while a guard
//! holds).

use std::sync::mpsc::{Receiver, RecvTimeoutError};
use std::time::{Duration, Instant};

use crate::contact::{ContactFormation, ContactScene, classify};
use crate::control::{ControllerGains, HybridController};
use crate::se3::{Frame, Twist};
use crate::sim::{SimConfig, SimWorld};
use crate::task_generator::Setpoint;

use super::RunSummary;
use super::report::ReportBuilder;
use super::telemetry::{TelemetryRecord, arr};
use super::watchdog::Watchdog;

/// How long (s) the force error in W must stay below the settle tolerance for a CF's end hold
/// to let go.
pub const SETTLED_DWELL: f64 = 0.25;

/// How the executor runs.
#[derive(Debug, Clone)]
pub struct ExecutorConfig {
    /// Control rate (Hz); default 100 (the paper's). `None` in the CLI means the task's rate.
    pub rate_hz: f64,
    /// Hold the rate in wall-clock time (sleep to each tick's deadline); otherwise as fast as
    /// possible.
    pub realtime: bool,
    /// Largest measured contact force (N) before the run is aborted. Default 500.
    pub wrench_limit: f64,
    /// Late ticks tolerated before the watchdog stops the arm. Default 2.
    pub watchdog_ticks: u32,
    /// In fast mode, how long a tick waits for its setpoint before it counts as late.
    /// Default 10 ms.
    pub fast_wait: Duration,
    /// Longest (simulated) hold of a guarded transition (s). Default 3.
    pub guard_timeout: f64,
    /// Run CF recognition every n-th tick (and every tick while a guard holds). Default 1:
    /// every tick.
    pub recognise_every: u64,
    /// Longest wait for the stream's first setpoint, for a lost stream to come back, and for a
    /// connected stream that has stopped sending (wall clock); then the run is aborted.
    pub stream_timeout: Duration,
    /// The simulated world, with the mount's stiffness `K_c`.
    pub sim: SimConfig,
    /// The controller's gains. Its `C_c = K_c⁻¹` is not among them: the executor takes `K_c`
    /// from the simulated mount ([`SimConfig::mount_stiffness`]), so the two cannot disagree.
    pub gains: ControllerGains,
    /// Time after a CF is entered that is left out of its "settled" RMS figures (s). Default 1.
    pub settle_time: f64,
    /// Hold the last setpoint of each contact formation ([`Setpoint::held`]) until the wrench
    /// error in W has settled below [`settle_tolerance`](Self::settle_tolerance), for at most
    /// this long (s of simulated time), before moving on to the next CF; 0 disables it.
    /// Default 2: with the paper's `K_w = 3 s⁻¹` the wrench loop needs about a second to
    /// settle, and a planner may cross a CF in a few ticks.
    pub cf_end_hold: f64,
    /// The wrench error (N, force part projected in W) below which a CF counts as settled.
    /// Default 1 N.
    pub settle_tolerance: f64,
}

impl Default for ExecutorConfig {
    fn default() -> Self {
        Self {
            rate_hz: 100.0,
            realtime: false,
            wrench_limit: 500.0,
            watchdog_ticks: 2,
            fast_wait: Duration::from_millis(10),
            guard_timeout: 3.0,
            recognise_every: 1,
            stream_timeout: Duration::from_secs(30),
            sim: SimConfig::default(),
            gains: ControllerGains::default(),
            settle_time: 1.0,
            cf_end_hold: 2.0,
            settle_tolerance: 1.0,
        }
    }
}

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

/// A planned CF as the executor knows it (from the task's summary).
#[derive(Debug, Clone)]
pub struct PlannedCf {
    /// The label the task gives it.
    pub label: String,
    /// `dim W`.
    pub dim_wrench: usize,
    /// `dim T`.
    pub dim_twist: usize,
    /// The CF itself when the label parses against the models (planned tasks); explicit-path
    /// tasks with free-text labels are matched by their number of PCs (` + `-separated parts).
    pub formation: Option<ContactFormation>,
    /// The number of PCs.
    pub pc_count: usize,
}

impl PlannedCf {
    /// From a label, resolving it against the scene if it is in the `{kind(a,b), …}` form.
    pub fn new(label: &str, dim_wrench: usize, dim_twist: usize, scene: &ContactScene) -> Self {
        let formation = ContactFormation::parse(label, scene.moving(), scene.fixed()).ok();
        let pc_count = match &formation {
            Some(f) => f.len(),
            None if label.trim().is_empty() || label.starts_with("CF") => 0,
            None => label.split(" + ").count(),
        };
        Self {
            label: label.to_owned(),
            dim_wrench,
            dim_twist,
            formation,
            pc_count,
        }
    }

    /// Whether `achieved` is this CF.
    pub fn matches(&self, achieved: &ContactFormation) -> bool {
        match &self.formation {
            Some(f) => f == achieved,
            None => self.pc_count == achieved.len(),
        }
    }
}

/// Why a run stopped early.
#[derive(Debug, thiserror::Error)]
pub enum ExecError {
    /// The measured force exceeded the limit.
    #[error(
        "wrench limit: measured force {force:.1} N exceeds the limit of {limit:.1} N at t = {t:.3} s (setpoint {seq}); the arm was stopped"
    )]
    WrenchLimit {
        /// |f| measured (N).
        force: f64,
        /// The limit (N).
        limit: f64,
        /// Simulated time (s).
        t: f64,
        /// Setpoint sequence number.
        seq: u64,
    },
    /// The setpoint stream failed for good.
    #[error("setpoint stream: {0}; the arm was stopped")]
    Stream(String),
    /// The controller refused a tick.
    #[error("controller: {0}")]
    Control(#[from] crate::control::ControlError),
    /// The simulation refused a tick.
    #[error("simulation: {0}")]
    Sim(#[from] crate::sim::SimError),
    /// The scene could not classify a pose.
    #[error("CF recognition: {0}")]
    Scene(#[from] crate::contact::SceneError),
    /// Bad configuration.
    #[error("configuration: {0}")]
    Config(String),
}

/// The state of the stream connection, as the follower's events report it.
struct Link {
    connected: bool,
    ended: bool,
    disconnected_at: Option<Instant>,
}

/// Receives events until a setpoint newer than `after` lands in `lookahead`, the stream ends
/// or `until` passes (at once when `until` is now: only what is already queued is read).
fn receive(
    events: &Receiver<StreamEvent>,
    until: Instant,
    after: u64,
    lookahead: &mut Option<Setpoint>,
    link: &mut Link,
) -> Result<(), ExecError> {
    loop {
        let timeout = until.saturating_duration_since(Instant::now());
        match events.recv_timeout(timeout) {
            Ok(StreamEvent::Setpoint(sp)) => {
                if sp.seq > after {
                    *lookahead = Some(*sp);
                    return Ok(());
                }
            }
            Ok(StreamEvent::Disconnected(e)) => {
                tracing::warn!(error = %e, seq = after, "setpoint stream lost; arm stopped");
                link.connected = false;
                link.disconnected_at.get_or_insert_with(Instant::now);
            }
            Ok(StreamEvent::Reconnected) => {
                link.connected = true;
                link.disconnected_at = None;
            }
            Ok(StreamEvent::End) | Err(RecvTimeoutError::Disconnected) => {
                link.ended = true;
                return Ok(());
            }
            Ok(StreamEvent::Failed(e)) => return Err(ExecError::Stream(e)),
            Err(RecvTimeoutError::Timeout) => return Ok(()),
        }
    }
}

/// Runs the loop over `events` until the stream ends; `sink` receives each tick's record.
/// Returns the run summary, or the reason the run was aborted (the arm is stopped then).
pub fn run_loop(
    events: &Receiver<StreamEvent>,
    scene: &ContactScene,
    planned: &[PlannedCf],
    config: &ExecutorConfig,
    sink: &mut dyn FnMut(TelemetryRecord),
) -> Result<RunSummary, ExecError> {
    if !(config.rate_hz.is_finite() && config.rate_hz > 0.0) {
        return Err(ExecError::Config(format!("bad rate {} Hz", config.rate_hz)));
    }
    let dt = 1.0 / config.rate_hz;
    let period = Duration::from_secs_f64(dt);
    config
        .gains
        .validate()
        .map_err(|e| ExecError::Config(e.to_string()))?;
    let started = Instant::now();

    // The first setpoint places the object.
    let mut current = loop {
        match events.recv_timeout(config.stream_timeout) {
            Ok(StreamEvent::Setpoint(sp)) => break *sp,
            Ok(StreamEvent::Disconnected(_) | StreamEvent::Reconnected) => continue,
            Ok(StreamEvent::End) => return Err(ExecError::Stream("the stream is empty".into())),
            Ok(StreamEvent::Failed(e)) => return Err(ExecError::Stream(e)),
            Err(_) => return Err(ExecError::Stream("no first setpoint".into())),
        }
    };
    let mut world =
        SimWorld::with_object_at(scene.moving(), scene.fixed(), current.pose, &config.sim)?;
    let mut controller = HybridController::new(config.gains, world.mount().stiffness())
        .map_err(|e| ExecError::Config(e.to_string()))?;
    let mut meas = world.step(
        &Twist::zero(Frame::Environment, nalgebra::Point3::origin()),
        dt,
    )?;

    let mut report = ReportBuilder::new(planned, config.settle_time, config.settle_tolerance);
    let mut watchdog = Watchdog::new(config.watchdog_ticks);
    let mut lookahead: Option<Setpoint> = None;
    let mut link = Link {
        connected: true,
        ended: false,
        disconnected_at: None,
    };
    // The CF whose first segment ends in a guarded hold, and the hold's start time.
    let mut pending_guard: Option<usize> = None;
    let mut guard_since: Option<f64> = None;
    let mut recognised_current = false;
    let mut prev_dim = current.dim_wrench();
    // The end-of-CF hold: when it started.
    let mut end_hold_since: Option<f64> = None;
    // Since when the force error in W has stayed below the settle tolerance.
    let mut settled_since: Option<f64> = None;
    let mut tick: u64 = 0;
    // The stream clock: the setpoint time the controller is at. It advances by `dt` per tick
    // except while a setpoint is held; setpoints are taken when the clock reaches their time.
    let mut clock = current.time;
    // The time between the last two setpoints taken (the stream's period; `dt` until known).
    // A setpoint is valid until its successor's time, or for one period when the successor
    // has not arrived.
    let mut sp_period = dt;
    let eps = 1e-6 * dt;
    // Since when (wall clock) no setpoint has been valid.
    let mut starved_since: Option<Instant> = None;

    loop {
        let deadline = started + period.mul_f64(tick as f64 + 1.0);
        // The stream time this tick would reach, and whether `current` has run out by then
        // (its successor is due).
        let target = clock + dt;
        let expired = target + eps >= current.time + sp_period;
        // 1. Keep one setpoint in the lookahead. Wait for it (until the tick's deadline, or
        // `fast_wait` in fast mode) only when it is due this tick; otherwise just look.
        if lookahead.is_none() && !link.ended {
            let wait_until = if !expired {
                Instant::now()
            } else if config.realtime {
                deadline
            } else {
                Instant::now() + config.fast_wait
            };
            receive(events, wait_until, current.seq, &mut lookahead, &mut link)?;
        }
        if let Some(at) = link.disconnected_at
            && at.elapsed() > config.stream_timeout
        {
            return Err(ExecError::Stream(format!(
                "lost for more than {:?}",
                config.stream_timeout
            )));
        }

        // Does this tick cross into the lookahead (or past the end of the stream)?
        let crossing = match &lookahead {
            Some(next) => next.time <= target + eps,
            None => link.ended && expired,
        };

        // 2. Guard: hold `current` at the end of a guarded CF's first segment until the CF is
        // recognised (or the timeout).
        let at_segment_end = crossing
            && match &lookahead {
                Some(next) => next.segment != current.segment,
                None => true,
            };
        let mut guarded = false;
        if let Some(cf) = pending_guard
            && at_segment_end
            && !recognised_current
        {
            let since = *guard_since.get_or_insert(meas.time);
            if meas.time - since < config.guard_timeout {
                guarded = true;
            } else {
                report.guard_timeout(cf, meas.time - since);
                pending_guard = None;
                guard_since = None;
            }
        }
        if pending_guard.is_some() && recognised_current {
            if let (Some(cf), Some(since)) = (pending_guard, guard_since) {
                report.guard_held(cf, meas.time - since);
            }
            pending_guard = None;
            guard_since = None;
        }

        // 2b. End-of-CF hold: before the stream moves into another CF (or ends), hold the
        // last setpoint until the wrench error in W is below the tolerance, at most
        // `cf_end_hold` of simulated time.
        let at_cf_end = crossing
            && match &lookahead {
                Some(next) => next.cf_index != current.cf_index,
                None => true,
            };
        if !guarded && at_cf_end && config.cf_end_hold > 0.0 {
            let since = *end_hold_since.get_or_insert(meas.time);
            let settled = settled_since.is_some_and(|s| meas.time - s >= SETTLED_DWELL);
            if !settled && meas.time - since < config.cf_end_hold {
                guarded = true;
            }
        }
        if !guarded {
            end_hold_since = None;
        }

        // 3. Advance the stream clock and take every setpoint now due, unless held. A
        // setpoint that starts another segment is taken only as the first of a tick, so the
        // guards above see every segment boundary.
        let mut fresh = false;
        let mut took = 0;
        if !guarded {
            while let Some(next) = lookahead
                .take_if(|n| n.time <= target + eps && (took == 0 || n.segment == current.segment))
            {
                if next.cf_index != current.cf_index {
                    recognised_current = false;
                    if next.dim_wrench() > prev_dim {
                        pending_guard = Some(next.cf_index);
                    } else {
                        pending_guard = None;
                    }
                    prev_dim = next.dim_wrench();
                }
                if next.time > current.time {
                    sp_period = next.time - current.time;
                }
                current = next;
                took += 1;
                fresh = true;
                if !link.ended {
                    receive(
                        events,
                        Instant::now(),
                        current.seq,
                        &mut lookahead,
                        &mut link,
                    )?;
                }
            }
        }
        // The current setpoint is valid until its successor's time (one period when the
        // successor has not arrived). Past it the clock stalls one tick short of the successor's
        // time, so that the stream resumes where it stopped, and the watchdog counts the tick
        // as late.
        let valid_until = lookahead
            .as_ref()
            .map_or(current.time + sp_period, |n| n.time);
        if !guarded {
            fresh |= target + eps < valid_until;
            clock = if fresh {
                target
            } else {
                clock.max(valid_until - dt)
            };
        }
        // The stream is over once its last setpoint has had its time (and any hold).
        if link.ended && lookahead.is_none() && !guarded && took == 0 && expired {
            break;
        }
        let connected = link.connected;
        let stopped = watchdog.tick(fresh || guarded) || !connected;
        // A stream that stays connected but sends nothing stops the arm (above) and, after
        // `stream_timeout`, the run.
        if fresh || guarded {
            starved_since = None;
        } else if starved_since.get_or_insert_with(Instant::now).elapsed() > config.stream_timeout {
            return Err(ExecError::Stream(format!(
                "no setpoint after {} for more than {:?}",
                current.seq, config.stream_timeout
            )));
        }

        // 4. Control on the last measurement, then one simulation step. The setpoint is
        // carried to the stream clock by eq 17 (the control rate may be higher than the
        // stream's); a held one keeps its pose and wrench but not its feed-forward twist.
        let now = current.at(clock.min(valid_until));
        let setpoint = if guarded { now.held() } else { now };
        let out = controller.step(&setpoint, &meas.measured_pose, &meas.measured_wrench)?;
        let command = if stopped {
            Twist::zero(Frame::Environment, out.twist.ref_point)
        } else {
            out.twist
        };
        meas = world.step(&command, dt)?;

        // 5. Safety: the wrench limit.
        let force = meas.measured_wrench.force.norm();
        if force > config.wrench_limit {
            let _ = world.step(&Twist::zero(Frame::Environment, out.twist.ref_point), dt);
            return Err(ExecError::WrenchLimit {
                force,
                limit: config.wrench_limit,
                t: meas.time,
                seq: current.seq,
            });
        }

        // 6. Recognition (throttled).
        let (achieved, matches) = if guarded || tick.is_multiple_of(config.recognise_every.max(1)) {
            let c = classify(scene, &meas.measured_pose)?;
            let m = planned.get(current.cf_index).map(|p| p.matches(&c.cf));
            if m == Some(true) {
                recognised_current = true;
            }
            (Some(c.cf.label(scene.moving(), scene.fixed())), m)
        } else {
            (None, None)
        };

        // 7. Telemetry.
        let r = current.subspaces.ref_point;
        let w_d = current.wrench.reduced_to(r).to_vector();
        let e_w = out.wrench_error_in_w.reduced_to(r).to_vector();
        if e_w.fixed_rows::<3>(0).norm() < config.settle_tolerance {
            settled_since.get_or_insert(meas.time);
        } else {
            settled_since = None;
        }
        let rec = TelemetryRecord {
            tick,
            seq: current.seq,
            t: meas.time,
            setpoint_t: setpoint.time,
            planned_cf: current.cf_index,
            achieved_cf: achieved,
            achieved_matches: matches,
            pose: meas.measured_pose,
            twist: arr(&meas.measured_twist.reduced_to(r).to_vector()),
            wrench: arr(&meas.measured_wrench.reduced_to(r).to_vector()),
            desired_wrench: arr(&w_d),
            wrench_in_w: arr(&(w_d - e_w)),
            wrench_error_in_w: arr(&e_w),
            desired_twist: arr(&setpoint.twist.reduced_to(r).to_vector()),
            pose_error: arr(&out.pose_error.to_vector()),
            command: arr(&command.to_vector()),
            penetration: meas.penetration,
            contact_count: meas.contact_count,
            stopped,
            guarded,
            connected,
        };
        report.record(&rec, dt);
        sink(rec);
        tick += 1;

        if config.realtime {
            let now = Instant::now();
            if deadline > now {
                std::thread::sleep(deadline - now);
            }
        }
    }
    Ok(report.finish(started.elapsed().as_secs_f64()))
}
