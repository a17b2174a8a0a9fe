//! Feedback (issue 15): the CF recognised from the measurements on the paper's cube-corner
//! task with sensor noise, scored against the simulated true-pose CF; the simulated fixed model
//! off its nominal pose; replanning in process (as the server's replan route does), on a
//! thread of its own while the loop keeps ticking.
//!
//! The paper task is planned once for the whole file ([`paper`]); every run goes through one
//! helper ([`Run::go`]).

mod common;

use std::sync::OnceLock;
use std::time::Duration;

use common::planned_run::{InProcessReplanner, PlannedStream};

use cfplan::api::ReplanRequest;
use cfplan::executor::{
    ExecError, NewPlan, Push, ReplanPolicy, Replanner, RunSummary, TelemetryRecord,
};
use cfplan::sim::{FixedOffset, SensorConfig};
use cfplan::task::TaskSpec;

const TASK: &str = include_str!("../fixtures/cube_corner.json");

/// The small offset of the corner: (3, −2, 1) mm and 1° about z.
const SMALL: &str = "0.003,-0.002,0.001,0,0,1";
/// The large offset: (10, −8, 4) mm and 5° about z.
const LARGE: &str = "0.010,-0.008,0.004,0,0,5";

/// The paper's task (cube_corner.json), planned once, with its contact state graph as the
/// recogniser's candidates.
fn paper() -> &'static PlannedStream {
    static PAPER: OnceLock<PlannedStream> = OnceLock::new();
    PAPER.get_or_init(|| PlannedStream::of(TASK))
}

/// A noisy sensor: 0.5 N, 0.05 N·m, 1 mm/s, 0.002 rad/s per axis (after the 30 Hz filter).
fn noisy() -> SensorConfig {
    SensorConfig {
        force_noise: 0.5,
        torque_noise: 0.05,
        linear_noise: 1e-3,
        angular_noise: 2e-3,
        seed: 15,
        ..SensorConfig::default()
    }
}

/// One run of the paper task with the noisy sensor: the corner at `offset` (a
/// `--perturb-fixed` string, `""` for none), replanning in process or not (with the default
/// policy unless one is given), an optional push, and an optional delay added to every replan
/// (to show the loop does not wait for it).
#[derive(Default)]
struct Run {
    offset: &'static str,
    replanning: bool,
    push: Option<Push>,
    replan_delay: Option<Duration>,
    policy: Option<ReplanPolicy>,
    /// The task's whole contact state graph as the recogniser's candidates (else the planned
    /// CFs and free space).
    graph: bool,
    /// The control rate (Hz); 100 unless given.
    rate_hz: Option<f64>,
}

/// What a [`Run`] gave: the summary (or the executor's error), the records, and the offset
/// estimate's error (mm, degrees) when there is an estimate.
struct Outcome {
    summary: Result<RunSummary, ExecError>,
    records: Vec<TelemetryRecord>,
    estimate_error: Option<(f64, f64)>,
}

impl Outcome {
    /// The summary of a run that was not aborted.
    fn summary(&self) -> &RunSummary {
        self.summary.as_ref().expect("the run was aborted")
    }
}

/// [`InProcessReplanner`] that takes `delay` longer.
struct Slow {
    inner: InProcessReplanner,
    delay: Duration,
}

impl Replanner for Slow {
    fn replan(&mut self, request: &ReplanRequest) -> Result<NewPlan, String> {
        std::thread::sleep(self.delay);
        self.inner.replan(request)
    }
}

/// Logs of the library to the test's output when `CFPLAN_TEST_LOG` is set (an env filter,
/// e.g. `cfplan=debug`).
fn logs() {
    if let Ok(filter) = std::env::var("CFPLAN_TEST_LOG") {
        let _ = tracing_subscriber::fmt()
            .with_env_filter(tracing_subscriber::EnvFilter::new(filter))
            .with_test_writer()
            .try_init();
    }
}

impl Run {
    fn go(self) -> Outcome {
        logs();
        let truth: FixedOffset = if self.offset.is_empty() {
            FixedOffset::default()
        } else {
            self.offset.parse().unwrap()
        };
        let stream = paper();
        let mut config = stream
            .config(self.rate_hz.unwrap_or(100.0))
            .with_fixed_offset(truth)
            .with_replanning(self.replanning);
        config.sim.sensor = noisy();
        config.push = self.push;
        if self.graph {
            config.recognition_graph = stream.graph.clone();
        }
        if let Some(p) = self.policy {
            config.replan = p;
        }
        let mut replanner = Slow {
            inner: InProcessReplanner::of(&TaskSpec::from_json(TASK).unwrap()),
            delay: self.replan_delay.unwrap_or_default(),
        };
        let mut records = Vec::new();
        let summary = stream.run_with(&config, &mut replanner, &mut |r| records.push(r));
        let mut estimate_error = None;
        if let Ok(s) = &summary {
            eprintln!("{}", s.table());
            eprintln!("replans: {:?}", s.replans);
            eprintln!("{}", serde_json::to_string_pretty(&s.recognition).unwrap());
            if let Some(e) = &s.estimated_fixed_offset {
                let got = FixedOffset::new(e.translation.into(), e.rotation_deg.into()).unwrap();
                let dt = (got.translation - truth.translation).norm() * 1e3;
                let dr = got
                    .pose()
                    .rotation
                    .angle_to(&truth.pose().rotation)
                    .to_degrees();
                eprintln!("estimated {e:?}: error {dt:.3} mm, {dr:.3}°");
                estimate_error = Some((dt, dr));
            }
        }
        Outcome {
            summary,
            records,
            estimate_error,
        }
    }
}

/// Every planned CF the run went through was recognised on at least `min` of its scored
/// ticks.
fn assert_recognised(s: &RunSummary, min: f64) {
    let r = s.recognition.as_ref().expect("recognition report");
    assert!(!r.per_cf.is_empty());
    for c in r.per_cf.iter().filter(|c| c.planned && c.ticks > 0) {
        assert!(
            c.accuracy >= min,
            "{}: {:.1} % of {} ticks",
            c.label,
            100.0 * c.accuracy,
            c.ticks
        );
    }
}

/// Deliverable 1's target: with sensor noise on and the task's whole contact state graph as
/// the candidates, every planned CF of the paper task is recognised from the measurements on
/// ≥ 95 % of its ticks (from 0.1 s after it starts), and every transition is followed.
#[test]
fn the_paper_task_is_recognised_from_noisy_measurements() {
    let o = Run {
        graph: true,
        ..Run::default()
    }
    .go();
    let s = o.summary();
    assert!(s.goal_reached);
    let r = s.recognition.as_ref().unwrap();
    assert!(
        r.candidates.len() > 100,
        "{} candidates",
        r.candidates.len()
    );
    assert_recognised(s, 0.95);
    assert!(
        r.transitions.iter().all(|t| t.latency.is_some()),
        "{:?}",
        r.transitions
    );
}

/// The large offset in the open loop (`--no-replan`): the plan's start CF is not
/// where the corner is, and the run either misses the goal CF or stops at the wrench limit
/// (the issue accepts both).
#[test]
fn a_large_offset_of_the_corner_in_the_open_loop() {
    let o = Run {
        offset: LARGE,
        ..Run::default()
    }
    .go();
    match &o.summary {
        Ok(s) => assert!(!s.all_reached && !s.goal_reached, "{}", s.table()),
        Err(ExecError::WrenchLimit { force, limit, .. }) => assert!(force >= limit),
        Err(e) => panic!("the open loop failed otherwise: {e}"),
    }
}

/// The small offset with replanning on: the goal CF is reached, every replan (if the
/// executor needed one) was answered, the planned CFs are recognised, and the offset
/// estimated from the recognised CFs' contact data is within 0.5 mm / 0.2°.
#[test]
fn the_small_offset_reaches_the_goal_with_replanning_on() {
    let o = Run {
        offset: SMALL,
        replanning: true,
        ..Run::default()
    }
    .go();
    let s = o.summary();
    assert!(s.goal_reached, "{}", s.table());
    assert!(
        s.replans.iter().all(|r| r.task_id.is_some()),
        "{:?}",
        s.replans
    );
    let e = s.estimated_fixed_offset.as_ref().unwrap();
    assert!(e.samples > 100 && e.observable == 6, "{e:?}");
    assert!(e.rms_residual < 0.1 * e.rms_residual_nominal, "{e:?}");
    let (dt, dr) = o.estimate_error.unwrap();
    assert!(dt < 0.5 && dr < 0.2, "{dt} mm, {dr}°");
    assert_recognised(s, 0.9);
}

/// The small offset with the task's whole contact state graph as the candidates: the running
/// offset estimate (the recogniser tests against the fitted corner, with its pose gate, as
/// soon as the contact samples fit one pose) keeps the graph's coarser CFs from taking over
/// (session 6: the start CF on 0 % of its ticks). Measured: the start CF on 90.3 % of its
/// ticks (the deviation replan at 2 s comes before the first fit), every other planned CF on
/// 100 %, overall 94.8 %; the estimate within 0.002 mm / 0.001°. With the planned CFs as
/// candidates (the default) the same run gives 100 % on every planned CF and 97.9 % overall,
/// so the graph is not the default.
#[test]
fn the_small_offset_with_the_graph_as_candidates_is_recognised_against_the_fitted_corner() {
    let o = Run {
        offset: SMALL,
        replanning: true,
        graph: true,
        ..Run::default()
    }
    .go();
    let s = o.summary();
    assert!(s.goal_reached, "{}", s.table());
    assert!(
        s.recognition.as_ref().unwrap().candidates.len() > 100,
        "the graph's CFs are the candidates"
    );
    assert_recognised(s, 0.85);
    let (dt, dr) = o.estimate_error.unwrap();
    assert!(dt < 0.5 && dr < 0.2, "{dt} mm, {dr}°");
}

/// The large offset with replanning on: where the open loop misses the goal or stops
/// at the wrench limit, the executor replans from the recognised CF with the estimated corner
/// and reaches the goal CF; the estimate is within 0.5 mm / 0.2°.
///
/// Not met yet (session 8, measured with the noisy sensor; `CFPLAN_TEST_GRAPH=1` runs it with
/// the task's whole contact state graph as the candidates, `CFPLAN_TEST_LOG=cfplan::executor=debug`
/// shows the refits and the replans):
/// - replans are now made: the start is stepped out of the believed model (projected onto the
///   recognised CF plus the contacts it penetrates, 9.7 to 47 mm deep), and the four replans
///   the policy allows (deviation, at 2.0, 4.0, 6.0 and 8.0 s) are all answered — each from
///   the start CF {face-face(bottom,floor), face-face(side_ny,wall_y), face-face(side_nx,wall_x)}
///   of the believed model, so each new plan is the first plan again, against a model still
///   centimetres off;
/// - the last plan runs to the wrench limit: |f| = 500 N at t = 49.29 s (planned CFs as
///   candidates) or 49.24 s (the graph), with the replans switched to 0.5 s after the request;
/// - the true CFs (printed by this test): {edge-face(bottom/side_py,floor)} from t = 0 to
///   3.7 s (the planned start is inside the moved corner), vertex contacts on the floor and
///   wall_x until 9 s, then mostly {face-vertex(side_ny,floor/wall_x/wall_y), …}: the
///   corner's own vertex on the cube's side — no face-face contact the plan has;
/// - why the model stays off: the contact samples are of misrecognised CFs that agree with one
///   wrong pose of the corner, so trimming (which rejects 2 to 61 of about 250) cannot tell
///   them apart. With the planned CFs as candidates, the tilted cube on an edge is labelled
///   {face-face(bottom,floor)}: the fit tilts the floor (3 directions observable, z drifting
///   from −0.9 to −58 mm, RMS 0.4 to 22 mm) and is never used. With the graph, the first fits
///   fix five or six directions at an RMS of 0.05 to 0.5 mm but at (−1.4, −2.4…0.5, 4.1) mm and
///   2.3° about z, not (10, −8, 4) mm and 5° (z right, x/y and the yaw wrong); from about 9 s
///   they drift (7° tilts, 10° yaw, then tens of mm).
///
/// Missing: recognition that tells an edge on a face from the face on the face under a 5°
/// yaw of the walls (the graph's edge contacts are candidates, but lose to the face contacts
/// on the wrench), or a replan from the CF the stepped-out pose really touches with a
/// model fitted only to directions whose samples agree.
#[test]
#[ignore = "issue 15: the large offset now replans (4 answered replans) but from the believed start CF of a model still cm off (samples of misrecognised CFs), so the last plan runs into the wrench limit at 49.2 s; see the doc comment"]
fn the_large_offset_reaches_the_goal_by_replanning() {
    let o = Run {
        offset: LARGE,
        replanning: true,
        graph: std::env::var_os("CFPLAN_TEST_GRAPH").is_some(),
        ..Run::default()
    }
    .go();
    // The true CFs the run went through (from the ground truth of the records).
    let mut last = String::new();
    for r in &o.records {
        if let Some(a) = &r.achieved_cf
            && a.label != last
        {
            eprintln!("t = {:.2} s: true CF {}", r.t, a.label);
            last = a.label.clone();
        }
    }
    let s = o.summary();
    assert!(
        s.replans.iter().any(|r| r.task_id.is_some()),
        "{:?}",
        s.replans
    );
    assert!(s.goal_reached, "{}", s.table());
    let (dt, dr) = o.estimate_error.unwrap();
    assert!(dt < 0.5 && dr < 0.2, "{dt} mm, {dr}°");
}

/// Issue 15's unplanned push: 30 s into the paper task the flange is moved up by 10 mm in
/// 0.2 s (a wrench pulse on the object through the mount), which lifts the cube off the floor;
/// the executor recovers (replanning when the recognised CF is off the plan) and reaches the
/// goal CF.
#[test]
fn an_unplanned_push_that_breaks_a_contact_is_recovered() {
    let o = Run {
        replanning: true,
        graph: true,
        push: Some(Push {
            t: 30.0,
            duration: 0.2,
            twist: [0.0, 0.0, 0.05, 0.0, 0.0, 0.0],
        }),
        ..Run::default()
    }
    .go();
    let s = o.summary();
    // The push broke a contact: the true CF left the plan (a CF off the first plan, or a
    // replan from one: its CFs are planned then).
    let r = s.recognition.as_ref().unwrap();
    assert!(
        r.per_cf.iter().any(|c| !c.planned) || !s.replans.is_empty(),
        "{:?}",
        r.per_cf
    );
    assert!(s.goal_reached, "{}", s.table());
}

/// Replanning does not stop the loop: a replan asked for at once (the wrench trigger set to
/// 5 % of the limit, one replan), whose replanner takes 0.5 s longer than it needs. From the
/// request to the switch (the first record on the new plan's CFs) the loop kept ticking at the
/// control rate — the simulated world advanced by at least the delay — tracking the setpoint
/// it had, held; then it followed the new plan to the goal.
#[test]
fn replanning_runs_off_the_control_thread() {
    let delay = Duration::from_millis(500);
    let o = Run {
        replanning: true,
        graph: true,
        replan_delay: Some(delay),
        policy: Some(ReplanPolicy {
            wrench_fraction: 0.05,
            max_replans: 1,
            ..ReplanPolicy::default()
        }),
        ..Run::default()
    }
    .go();
    let s = o.summary();
    let [replan] = s.replans.as_slice() else {
        panic!("one replan expected: {:?}", s.replans)
    };
    assert!(replan.task_id.is_some(), "{replan:?}");
    let first_plan = paper().planned.len();
    let waiting: Vec<&TelemetryRecord> = o
        .records
        .iter()
        .skip_while(|r| r.t <= replan.t + 1e-9)
        .take_while(|r| r.planned_index() < first_plan)
        .collect();
    let held_s = waiting.len() as f64 / 100.0;
    assert!(
        held_s >= 0.9 * delay.as_secs_f64(),
        "{held_s} s of ticks while the replan at {} s was made",
        replan.t
    );
    assert!(waiting.iter().all(|r| r.guarded && !r.stopped));
    assert!(waiting.windows(2).all(|w| w[0].seq == w[1].seq));
    assert!(o.records.iter().any(|r| r.planned_index() >= first_plan));
    assert!(s.goal_reached, "{}", s.table());
}

/// The running offset refit is paced by simulated time, not ticks: the paper task with the
/// small offset at 100 Hz and at 1 kHz asks for its refits at the same simulated times, on the
/// grid of 0.25 s until a refit is accepted and of 1 s after.
#[test]
fn the_refit_schedule_is_the_same_in_simulated_time_at_100_hz_and_1_khz() {
    let refits = |rate_hz| {
        let o = Run {
            offset: SMALL,
            rate_hz: Some(rate_hz),
            ..Run::default()
        }
        .go();
        o.summary().recognition.as_ref().unwrap().refits.clone()
    };
    let (slow, fast) = (refits(100.0), refits(1000.0));
    eprintln!("100 Hz: {slow:?}\n1 kHz: {fast:?}");
    assert!(slow.len() > 10, "{slow:?}");
    let on_grid = |t: f64| ((t * 4.0) - (t * 4.0).round()).abs() < 1e-6;
    assert!(slow.iter().chain(&fast).all(|&t| on_grid(t)));
    // Both switch to the 1 s period after the first accepted refit.
    let gaps = |v: &[f64]| v.windows(2).filter(|w| w[1] - w[0] > 0.9).count();
    assert!(gaps(&slow) > 5 && gaps(&fast) > 5, "{slow:?} / {fast:?}");
    let n = slow.len().min(fast.len());
    let same = slow[..n]
        .iter()
        .zip(&fast[..n])
        .filter(|(a, b)| (*a - *b).abs() < 1e-6)
        .count();
    assert_eq!(same, n, "100 Hz: {slow:?}\n1 kHz: {fast:?}");
}

/// The refit runs on a thread of its own but is applied at a fixed simulated latency, so a run
/// is reproducible: the same seed gives the same recognition, refits, estimate and replans,
/// even when the replanner (on its thread too) answers 0.3 s later in wall-clock time (fast
/// mode switches to a new plan [`ReplanPolicy::latency_s`] after the request).
#[test]
fn a_run_with_refits_off_the_control_thread_is_reproducible() {
    let run = |delay_ms| {
        let o = Run {
            offset: SMALL,
            replanning: true,
            graph: true,
            replan_delay: Some(Duration::from_millis(delay_ms)),
            ..Run::default()
        }
        .go();
        let s = o.summary();
        let replans: Vec<(String, String)> = s
            .replans
            .iter()
            .map(|r| (format!("{:.3}", r.t), r.from_cf.clone()))
            .collect();
        (
            serde_json::to_string(&s.recognition).unwrap(),
            serde_json::to_string(&s.estimated_fixed_offset).unwrap(),
            replans,
        )
    };
    let (a, b) = (run(0), run(300));
    assert_eq!(a, b);
    assert!(!a.2.is_empty(), "the run replans: {:?}", a.2);
}
