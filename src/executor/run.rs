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
use crate::api::{ReplanReason, ReplanRequest};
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
/// pose (with the estimated fixed-model pose) **on a thread of its own**, and keeps ticking
/// meanwhile — the controller tracks the last setpoint it had, held (its wrench, no
/// feed-forward twist) at the pose the object was measured at when the replan was asked for,
/// and the simulated world advances. In real time the ticks keep their deadlines and the
/// loop switches as soon as the answer is there; in fast mode it switches
/// [`ReplanPolicy::latency_s`](super::ReplanPolicy::latency_s) (simulated) after the request,
/// waiting for the planner at that tick if it is slower, so that the run is reproducible with
/// the same seed whatever the planner's wall-clock time. On the
/// answer the loop switches to the new stream at once — its first setpoint is the pose the
/// request was made from, so the arm is not stopped. A refused replan is listed in the summary
/// and the run goes on with the plan it has.
pub fn run_loop_replanning(
    source: &mut dyn EventSource,
    clock: &dyn Clock,
    scene: &ContactScene,
    planned: &[PlannedCf],
    config: &ExecutorConfig,
    replanner: Option<&mut dyn Replanner>,
    sink: &mut dyn FnMut(TelemetryRecord),
) -> Result<RunSummary, ExecError> {
    if !(config.rate_hz.is_finite() && config.rate_hz > 0.0) {
        return Err(ExecError::Config(format!("bad rate {} Hz", config.rate_hz)));
    }
    config
        .gains
        .validate()
        .map_err(|e| ExecError::Config(e.to_string()))?;
    std::thread::scope(|scope| {
        run_in_scope(
            scope, source, clock, scene, planned, config, replanner, sink,
        )
    })
}

/// What a replanner thread hands back: the replanner itself and its answer.
type Answer<'r> = (&'r mut dyn Replanner, Result<NewPlan, String>);

/// A replan being made on its thread.
struct Pending<'scope, 'r> {
    handle: std::thread::ScopedJoinHandle<'scope, Answer<'r>>,
    /// The replan as the summary lists it (its task id once answered).
    event: ReplanEvent,
    /// The fixed-model pose the request was made with.
    fixed_pose: Option<crate::se3::Pose>,
    /// When (s, simulated) it was asked for.
    requested_at: f64,
}

/// The loop of [`run_loop_replanning`], inside the scope its replanner threads live in.
#[allow(clippy::too_many_arguments)]
fn run_in_scope<'scope, 'r: 'scope>(
    scope: &'scope std::thread::Scope<'scope, '_>,
    source: &mut dyn EventSource,
    clock: &dyn Clock,
    scene: &ContactScene,
    planned: &[PlannedCf],
    config: &ExecutorConfig,
    mut replanner: Option<&'r mut dyn Replanner>,
    sink: &mut dyn FnMut(TelemetryRecord),
) -> Result<RunSummary, ExecError> {
    let dt = 1.0 / config.rate_hz;
    let period = std::time::Duration::from_secs_f64(dt);
    let started = clock.now();

    // The first setpoint places the object.
    let first = first_setpoint(source, clock, config.stream_timeout)?;
    let mut plant = Plant::new(scene, planned, config, &first, dt)?;
    let mut holds = Holds::new(&first);
    let mut last_tracked = first;
    let mut cursor = StreamCursor::new(first, dt);
    let mut report = ReportBuilder::new(planned, config.settle_time, config.settle_tolerance);
    let mut watchdog = Watchdog::new(config.watchdog_ticks);
    // Since when (wall clock) no setpoint has been valid.
    let mut starved_since = None;
    // Replanning: the run's planned CFs (every plan's), where the plan followed starts, the
    // stream of the last new plan (`None`: `source`), the replans, the one being made.
    let mut plan: Vec<PlannedCf> = planned.to_vec();
    let mut plan_start = 0;
    let mut switched: Option<ShiftedSource> = None;
    let mut triggers = Triggers::default();
    let mut replans: Vec<ReplanEvent> = Vec::new();
    let mut pending: Option<Pending<'scope, 'r>> = None;

    for tick in 0u64.. {
        let deadline = started + period.mul_f64(tick as f64 + 1.0);
        let rec = if pending.is_some() {
            // The server is planning: hold what the controller tracked last.
            plant.step(TickInput {
                tick,
                current: cursor.current(),
                setpoint: last_tracked.held(),
                held: true,
                stopped: false,
                connected: true,
            })?
        } else {
            let source: &mut dyn EventSource = match &mut switched {
                Some(s) => s,
                None => &mut *source,
            };
            // Wait for the next setpoint (until the tick's deadline, or `fast_wait` in fast
            // mode) only when it is due this tick; otherwise just look.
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
            // A stream that stays connected but sends nothing stops the arm (above) and,
            // after `stream_timeout`, the run.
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
            let setpoint = if held { now.held() } else { now };
            last_tracked = setpoint;
            let rec = plant.step(TickInput {
                tick,
                current: cursor.current(),
                setpoint,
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
            rec
        };
        report.record(&rec, dt);
        let reason = match (&replanner, &pending) {
            (Some(_), None) => triggers.check(
                &config.replan,
                TickState {
                    t: rec.t,
                    recognised: plant.feedback().recognised(),
                    planned: &plan,
                    plan_start,
                    current_cf: rec.planned_index(),
                    force: rec.wrench.force.norm(),
                    limit: config.wrench_limit,
                    guard_timeouts: report.guard_timeouts(),
                },
            ),
            _ => None,
        };
        sink(rec);
        if let Some(reason) = reason
            && let Some(r) = replanner.take()
        {
            match replan_request_now(scene, &plant, reason, plant.time()) {
                Some((request, event, fixed_pose)) => {
                    // While the plan is made the arm holds where it is, not where the old plan
                    // was going: its pose directions stop (a held setpoint ahead of the object,
                    // inside a wall that is not where the plan believed, would go on pressing
                    // to the wrench limit), its force directions keep their desired wrench.
                    last_tracked = crate::task_generator::Setpoint {
                        pose: plant.measured_pose(),
                        ..last_tracked
                    };
                    let handle = scope.spawn(move || {
                        let answer = r.replan(&request);
                        (r, answer)
                    });
                    pending = Some(Pending {
                        handle,
                        event,
                        fixed_pose,
                        requested_at: plant.time(),
                    });
                }
                None => {
                    replanner = Some(r);
                    triggers.refused();
                }
            }
        }
        // In real time, as soon as the answer is there; in fast mode at a fixed simulated
        // latency (`join` waits for it), for runs reproducible with the same seed.
        let answer_due = |p: &Pending<'_, '_>| {
            if config.realtime {
                p.handle.is_finished()
            } else {
                plant.time() + 1e-9 >= p.requested_at + config.replan.latency_s
            }
        };
        if pending.as_ref().is_some_and(answer_due)
            && let Some(p) = pending.take()
        {
            let (r, answer) = join(p.handle);
            replanner = Some(r);
            match answered(p.event, answer, &mut replans) {
                Some(new) => {
                    let from = plan.len();
                    plan.extend(new.planned);
                    plan_start = from;
                    plant.extend_plan(&plan, from, p.fixed_pose.as_ref());
                    report.extend_plan(&plan, from);
                    let mut s = ShiftedSource {
                        inner: new.source,
                        offset: from,
                    };
                    let first = first_setpoint(&mut s, clock, config.stream_timeout)?;
                    holds = Holds::new(&first);
                    last_tracked = first;
                    cursor = StreamCursor::new(first, dt);
                    watchdog = Watchdog::new(config.watchdog_ticks);
                    starved_since = None;
                    switched = Some(s);
                }
                None => triggers.refused(),
            }
        }

        if config.realtime {
            clock.sleep_until(deadline);
        }
    }
    if let Some(p) = pending.take() {
        // The stream ended while a plan was being made: it is listed, not followed.
        let (_, answer) = join(p.handle);
        let _ = answered(p.event, answer, &mut replans);
    }
    let mut summary = report.finish(clock.now().saturating_duration_since(started).as_secs_f64());
    summary.recognition = plant.feedback().report();
    summary.estimated_fixed_offset = plant.feedback().estimated_offset();
    summary.replans = replans;
    Ok(summary)
}

/// The answer of a replanner thread (a panic in it is re-raised here).
fn join<'r>(handle: std::thread::ScopedJoinHandle<'_, Answer<'r>>) -> Answer<'r> {
    handle
        .join()
        .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
}

/// Lists the replan `event` with its `answer` in `replans`; the new plan, if there is one.
fn answered(
    mut event: ReplanEvent,
    answer: Result<NewPlan, String>,
    replans: &mut Vec<ReplanEvent>,
) -> Option<NewPlan> {
    event.task_id = answer.as_ref().ok().map(|n| n.task_id.clone());
    let (from_cf, reason, t) = (event.from_cf.clone(), event.reason, event.t);
    replans.push(event);
    match answer {
        Ok(new) => {
            tracing::info!(task = %new.task_id, %from_cf, ?reason, t, "replanned");
            Some(new)
        }
        Err(why) => {
            tracing::warn!(%from_cf, ?reason, %why, "the replan was refused; going on");
            None
        }
    }
}

/// The replan request from where the run is (the CF recognised now, the estimated pose,
/// the estimated fixed-model pose), the replan as the summary will list it, and the
/// fixed-model pose; `None` when there is nothing to plan from yet.
fn replan_request_now(
    scene: &ContactScene,
    plant: &Plant<'_>,
    reason: ReplanReason,
    t: f64,
) -> Option<(ReplanRequest, ReplanEvent, Option<crate::se3::Pose>)> {
    let feedback = plant.feedback();
    let cf = feedback.recognised()?;
    let pose = feedback.last_pose()?;
    // The full fit when the contacts fix all six directions, else the running one (the
    // directions fixed so far corrected): planning against the nominal model from a pose that
    // penetrates it is refused, and a large offset never gets its replan.
    let fixed_pose = feedback
        .fixed_correction()
        .or_else(|| feedback.running_fixed_pose());
    match replan_request(scene, cf, &pose, fixed_pose.as_ref(), reason, t) {
        Ok((request, from)) => {
            let event = ReplanEvent {
                t,
                reason,
                from_cf: from.label(scene.moving(), scene.fixed()),
                task_id: None,
            };
            Some((request, event, fixed_pose))
        }
        Err(why) => {
            let recognised = cf.label(scene.moving(), scene.fixed());
            tracing::warn!(%recognised, ?reason, ?why, "no replan from here (yet)");
            None
        }
    }
}
