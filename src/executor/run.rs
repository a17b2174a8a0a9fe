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
//! **Holds** ([`super::holds`]): only those the stream states — a [`Guard`] holds the last
//! setpoint of its segment until its CF is recognised, a [`Settle`] holds a CF's last setpoint
//! until the wrench has settled, each at most its `max_wait_s` (the clock semantics of
//! [`Setpoint`](crate::task_generator::Setpoint)).
//!
//! [`Guard`]: crate::task_generator::Guard
//! [`Settle`]: crate::task_generator::Settle
//!
//! The loop is three parts: the stream cursor ([`super::cursor`]: the lookahead, the
//! connection, the stream clock), the holds, and the per-tick step ([`super::step`]: control,
//! simulation, safety, recognition, the record), which does no I/O. The wall clock and the
//! event source are injected ([`run_loop_with`]), so the loop runs on a simulated clock in tests.
//!
//! Recognition (`classify`, tens of µs with the broad phase) runs every tick by default;
//! [`ExecutorConfig::recognise_every`] can thin it out (it still runs every tick while a hold
//! holds).

use std::sync::mpsc::Receiver;

// The loop's types, also under their old paths (`executor::run::…`).
use super::RunSummary;
pub use super::config::{ExecError, ExecutorConfig};
use super::cursor::{StreamCursor, first_setpoint};
use super::holds::Holds;
pub use super::planned::PlannedCf;
use super::replan::ReplanEvent;
use super::replanning::{NewPlan, Replanner, ShiftedSource, TickState, Triggers, replan_request};
use super::report::ReportBuilder;
pub use super::settle::SETTLED_DWELL;
pub use super::source::StreamEvent;
use super::source::{Clock, EventSource, WallClock};
use super::step::{Plant, TickInput};
use super::telemetry::TelemetryRecord;
use super::watchdog::Watchdog;
use crate::api::ReplanReason;
use crate::contact::ContactScene;

/// Runs the loop over `events` on the wall clock until the stream ends; `sink` receives each
/// tick's record. Returns the run summary, or the reason the run was aborted (the arm is
/// stopped then). See [`run_loop_with`].
pub fn run_loop(
    events: &Receiver<StreamEvent>,
    scene: &ContactScene,
    planned: &[PlannedCf],
    config: &ExecutorConfig,
    sink: &mut dyn FnMut(TelemetryRecord),
) -> Result<RunSummary, ExecError> {
    run_loop_with(&mut &*events, &WallClock, scene, planned, config, sink)
}

/// [`run_loop`] with the event source and the wall clock given: every wait, timeout and
/// real-time deadline is read from `clock`.
pub fn run_loop_with(
    source: &mut dyn EventSource,
    clock: &dyn Clock,
    scene: &ContactScene,
    planned: &[PlannedCf],
    config: &ExecutorConfig,
    sink: &mut dyn FnMut(TelemetryRecord),
) -> Result<RunSummary, ExecError> {
    run_loop_replanning(source, clock, scene, planned, config, None, sink)
}

/// [`run_loop_with`] that replans through `replanner` when [`ExecutorConfig::replan`] says so
/// ([`super::replanning`]): the loop asks for a plan from the recognised CF and the estimated
/// pose (with the estimated fixed-model pose), and on an answer switches to the new stream at
/// once — its first setpoint is the pose the arm is at, so the arm is not stopped. While the
/// replanner works the simulated world waits with the loop (no simulated time passes). A
/// refused replan is listed in the summary and the run goes on with the plan it has.
pub fn run_loop_replanning(
    source: &mut dyn EventSource,
    clock: &dyn Clock,
    scene: &ContactScene,
    planned: &[PlannedCf],
    config: &ExecutorConfig,
    mut replanner: Option<&mut dyn Replanner>,
    sink: &mut dyn FnMut(TelemetryRecord),
) -> Result<RunSummary, ExecError> {
    if !(config.rate_hz.is_finite() && config.rate_hz > 0.0) {
        return Err(ExecError::Config(format!("bad rate {} Hz", config.rate_hz)));
    }
    config
        .gains
        .validate()
        .map_err(|e| ExecError::Config(e.to_string()))?;
    let dt = 1.0 / config.rate_hz;
    let period = std::time::Duration::from_secs_f64(dt);
    let started = clock.now();

    // The first setpoint places the object.
    let first = first_setpoint(source, clock, config.stream_timeout)?;
    let mut plant = Plant::new(scene, planned, config, &first, dt)?;
    let mut holds = Holds::new(&first);
    let mut cursor = StreamCursor::new(first, dt);
    let mut report = ReportBuilder::new(planned, config.settle_time, config.settle_tolerance);
    let mut watchdog = Watchdog::new(config.watchdog_ticks);
    // Since when (wall clock) no setpoint has been valid.
    let mut starved_since = None;
    // Replanning: the run's planned CFs (every plan's), where the plan followed starts, the
    // stream of the last new plan (`None`: `source`), the replans.
    let mut plan: Vec<PlannedCf> = planned.to_vec();
    let mut plan_start = 0;
    let mut switched: Option<ShiftedSource> = None;
    let mut triggers = Triggers::default();
    let mut replans: Vec<ReplanEvent> = Vec::new();

    for tick in 0u64.. {
        let source: &mut dyn EventSource = match &mut switched {
            Some(s) => s,
            None => &mut *source,
        };
        let deadline = started + period.mul_f64(tick as f64 + 1.0);
        // Wait for the next setpoint (until the tick's deadline, or `fast_wait` in fast mode)
        // only when it is due this tick; otherwise just look.
        let wait_until = if !cursor.due() {
            clock.now()
        } else if config.realtime {
            deadline
        } else {
            clock.now() + config.fast_wait
        };
        let offer = cursor.poll(source, clock, wait_until, config.stream_timeout)?;
        let held = holds.decide(plant.time(), cursor.current(), &offer, &mut report);
        let advance = cursor.advance(&offer, held, source, clock, &mut |previous, next| {
            holds.taking(previous, next)
        })?;
        if cursor.finished(&offer, held, &advance) {
            break;
        }
        let connected = cursor.connected();
        let valid = advance.fresh || held;
        let stopped = watchdog.tick(valid) || !connected;
        // A stream that stays connected but sends nothing stops the arm (above) and, after
        // `stream_timeout`, the run.
        if valid {
            starved_since = None;
        } else {
            let now = clock.now();
            if now.saturating_duration_since(*starved_since.get_or_insert(now))
                > config.stream_timeout
            {
                return Err(ExecError::Stream(format!(
                    "no setpoint after {} for more than {:?}",
                    cursor.current().seq,
                    config.stream_timeout
                )));
            }
        }

        // A held setpoint keeps its pose and wrench but not its feed-forward twist.
        let now = cursor.setpoint(advance.valid_until);
        let rec = plant.step(TickInput {
            tick,
            current: cursor.current(),
            setpoint: if held { now.held() } else { now },
            held,
            stopped,
            connected,
        })?;
        holds.observe(
            rec.t,
            cursor.current(),
            rec.wrench_error_in_w.force.norm(),
            rec.achieved_matches == Some(true),
        );
        report.record(&rec, dt);
        let state = TickState {
            t: rec.t,
            recognised: plant.feedback().recognised(),
            planned: &plan,
            plan_start,
            current_cf: rec.planned_index(),
            force: rec.wrench.force.norm(),
            limit: config.wrench_limit,
            guard_timeouts: report.guard_timeouts(),
        };
        let reason = match replanner {
            Some(_) => triggers.check(&config.replan, state),
            None => None,
        };
        sink(rec);
        if let (Some(reason), Some(r)) = (reason, replanner.as_deref_mut()) {
            let t = plant.time();
            if let Some((new, fixed_pose)) = replan(r, scene, &plant, reason, t, &mut replans) {
                let from = plan.len();
                plan.extend(new.planned);
                plan_start = from;
                plant.extend_plan(&plan, from, fixed_pose.as_ref());
                report.extend_plan(&plan, from);
                let mut s = ShiftedSource {
                    inner: new.source,
                    offset: from,
                };
                let first = first_setpoint(&mut s, clock, config.stream_timeout)?;
                holds = Holds::new(&first);
                cursor = StreamCursor::new(first, dt);
                watchdog = Watchdog::new(config.watchdog_ticks);
                switched = Some(s);
            } else {
                triggers.refused();
            }
        }

        if config.realtime {
            clock.sleep_until(deadline);
        }
    }
    let mut summary = report.finish(clock.now().saturating_duration_since(started).as_secs_f64());
    summary.recognition = plant.feedback().report();
    summary.estimated_fixed_offset = plant.feedback().estimated_offset();
    summary.replans = replans;
    Ok(summary)
}

/// Asks `replanner` for a plan from where the run is (the CF recognised now, the estimated
/// pose, the estimated fixed-model pose) and lists the replan in `replans`; the new plan and
/// the fixed-model pose it was made with, or `None` (nothing to plan from, or refused).
fn replan(
    replanner: &mut dyn Replanner,
    scene: &ContactScene,
    plant: &Plant<'_>,
    reason: ReplanReason,
    t: f64,
    replans: &mut Vec<ReplanEvent>,
) -> Option<(NewPlan, Option<crate::se3::Pose>)> {
    let feedback = plant.feedback();
    let cf = feedback.recognised()?;
    let pose = feedback.last_pose()?;
    let fixed_pose = feedback.fixed_correction();
    let from_cf = cf.label(scene.moving(), scene.fixed());
    let Some(request) = replan_request(scene, cf, &pose, fixed_pose.as_ref(), reason, t) else {
        tracing::warn!(%from_cf, ?reason, "no replan: the pose cannot be put on the recognised CF");
        return None;
    };
    let answer = replanner.replan(&request);
    replans.push(ReplanEvent {
        t,
        reason,
        from_cf: from_cf.clone(),
        task_id: answer.as_ref().ok().map(|n| n.task_id.clone()),
    });
    match answer {
        Ok(new) => {
            tracing::info!(task = %new.task_id, %from_cf, ?reason, t, "replanned");
            Some((new, fixed_pose))
        }
        Err(why) => {
            tracing::warn!(%from_cf, ?reason, %why, "the replan was refused; going on");
            None
        }
    }
}
