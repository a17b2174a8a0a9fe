//! Feedback (issue 15): the CF recognised from the measurements on the paper's cube-corner
//! task with sensor noise, scored against the simulated true-pose CF; the simulated fixed model
//! off its nominal pose.

mod common;

use common::planned_run::PlannedStream;

use cfplan::executor::{ExecError, RunSummary};
use cfplan::sim::{FixedOffset, SensorConfig};

const TASK: &str = include_str!("../fixtures/cube_corner.json");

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

/// Plans the paper's task (cube_corner.json) and executes it without the server, with the
/// sensor `sensor` and the fixed model at `offset`.
fn run(sensor: SensorConfig, offset: FixedOffset) -> RunSummary {
    try_run(sensor, offset).unwrap()
}

/// [`run`], keeping the executor's error (a wrench limit, say).
fn try_run(sensor: SensorConfig, offset: FixedOffset) -> Result<RunSummary, ExecError> {
    let stream = PlannedStream::of(TASK);
    let mut config = stream.config(100.0).with_fixed_offset(offset);
    config.sim.sensor = sensor;
    let s = stream.run(&config)?;
    eprintln!("{}", s.table());
    eprintln!("{}", serde_json::to_string_pretty(&s.recognition).unwrap());
    Ok(s)
}

/// Deliverable 1's target: with sensor noise on, every planned CF of the paper task is
/// recognised from the measurements on ≥ 95 % of its ticks (from 0.1 s after it starts), and
/// every transition is followed.
#[test]
fn the_paper_task_is_recognised_from_noisy_measurements() {
    let s = run(noisy(), FixedOffset::default());
    assert!(s.goal_reached);
    let r = s.recognition.as_ref().expect("recognition report");
    assert!(!r.per_cf.is_empty());
    for c in r.per_cf.iter().filter(|c| c.planned && c.ticks > 0) {
        assert!(
            c.accuracy >= 0.95,
            "{}: {:.1} % of {} ticks",
            c.label,
            100.0 * c.accuracy,
            c.ticks
        );
    }
    assert!(
        r.transitions.iter().all(|t| t.latency.is_some()),
        "{:?}",
        r.transitions
    );
}

/// The run with the corner at `truth`: the offset estimated from the recognised CFs' contact
/// data, its error (m, degrees), and the recognition accuracy.
fn offset_run(truth: &str) -> (RunSummary, f64, f64) {
    let truth: FixedOffset = truth.parse().unwrap();
    let s = run(noisy(), truth);
    let e = s.estimated_fixed_offset.clone().expect("an estimate");
    let got = FixedOffset::new(e.translation.into(), e.rotation_deg.into()).unwrap();
    let dt = (got.translation - truth.translation).norm();
    let dr = got
        .pose()
        .rotation
        .angle_to(&truth.pose().rotation)
        .to_degrees();
    eprintln!("estimated {e:?}: error {:.3} mm, {dr:.3}°", dt * 1e3);
    (s, dt, dr)
}

/// The small offset of the corner, (3, −2, 1) mm and 1° about z: the open loop still
/// reaches every planned CF, the CF is recognised from the measurements, and the offset
/// estimated from the recognised CFs' contact data is within 0.5 mm / 0.2°.
#[test]
fn a_small_offset_of_the_corner_is_estimated_from_the_contact_data() {
    let (s, dt, dr) = offset_run("0.003,-0.002,0.001,0,0,1");
    let e = s.estimated_fixed_offset.as_ref().unwrap();
    assert!(e.samples > 100 && e.observable == 6, "{e:?}");
    assert!(e.rms_residual < 0.1 * e.rms_residual_nominal, "{e:?}");
    assert!(dt < 0.5e-3 && dr < 0.2, "{dt} m, {dr}°");
    // The planned CFs are still recognised from the measurements against the nominal model
    // (93–100 % per CF measured; CFs off the plan are not candidates).
    let r = s.recognition.as_ref().unwrap();
    for c in r.per_cf.iter().filter(|c| c.planned && c.ticks > 0) {
        assert!(c.accuracy >= 0.9, "{}: {:.3}", c.label, c.accuracy);
    }
}

/// The large offset, (10, −8, 4) mm and 5° about z, in the open loop (no replanning
/// yet): the plan's start CF is not where the corner is, and the run either misses the planned
/// CFs or stops at the wrench limit (the issue accepts both; which one depends on how long the
/// time law lets the force loop push against the misplaced wall).
#[test]
fn a_large_offset_of_the_corner_in_the_open_loop() {
    let truth: FixedOffset = "0.010,-0.008,0.004,0,0,5".parse().unwrap();
    match try_run(noisy(), truth) {
        Ok(s) => {
            let r = s.recognition.as_ref().unwrap();
            eprintln!(
                "recognition accuracy {:.3}; all reached {}",
                r.overall_accuracy, s.all_reached
            );
            assert!(!s.all_reached && !s.goal_reached, "{}", s.table());
        }
        Err(ExecError::WrenchLimit { force, limit, .. }) => assert!(force >= limit),
        Err(e) => panic!("the open loop failed otherwise: {e}"),
    }
}

/// The paper task with the corner at `truth`, replanning in process (as the server would)
/// when the executor deviates: the summary, and the estimate's error (m, degrees).
fn replanning_run(truth: &str) -> Result<(RunSummary, f64, f64), ExecError> {
    let truth: FixedOffset = truth.parse().unwrap();
    let stream = PlannedStream::of(TASK);
    let spec = cfplan::task::TaskSpec::from_json(TASK).unwrap();
    let mut config = stream.config(100.0).with_fixed_offset(truth);
    config.sim.sensor = noisy();
    let s = stream.run_replanning(&spec, &config)?;
    eprintln!("{}", s.table());
    eprintln!("replans: {:?}", s.replans);
    let e = s.estimated_fixed_offset.clone().expect("an estimate");
    let got = FixedOffset::new(e.translation.into(), e.rotation_deg.into()).unwrap();
    let dt = (got.translation - truth.translation).norm();
    let dr = got
        .pose()
        .rotation
        .angle_to(&truth.pose().rotation)
        .to_degrees();
    eprintln!("estimated {e:?}: error {:.3} mm, {dr:.3}°", dt * 1e3);
    Ok((s, dt, dr))
}

/// Issue 15's small offset with replanning on: the goal CF is reached, every replan (if the
/// executor needed one) was answered, the offset is estimated within 0.5 mm / 0.2°.
#[test]
fn the_small_offset_reaches_the_goal_with_replanning_on() {
    let (s, dt, dr) = replanning_run("0.003,-0.002,0.001,0,0,1").unwrap();
    assert!(s.goal_reached, "{}", s.table());
    assert!(
        s.replans.iter().all(|r| r.task_id.is_some()),
        "{:?}",
        s.replans
    );
    assert!(dt < 0.5e-3 && dr < 0.2, "{dt} m, {dr}°");
    assert!(s.recognition.is_some());
}

/// Issue 15's large offset with replanning on: where the open loop misses the goal or stops
/// at the wrench limit (`a_large_offset_of_the_corner_in_the_open_loop`), the executor
/// replans from the recognised CF with the estimated corner and reaches the goal CF.
///
/// Not met yet: the executor asks for replans (deviation, every 2 s from t = 2 s), but each is
/// refused — the recogniser, whose candidates are only the planned CFs, names a one-contact CF
/// (`face-face(bottom,floor)`, then `edge-face(bottom/side_nx,floor)`) and the estimated pose
/// projected onto it penetrates a wall of the model planned with — and the run stops at the
/// wrench limit at t = 38.3 s. The whole task graph as candidates (issue 15, item 3) is the
/// next step.
#[test]
#[ignore = "issue 15: the large offset still stops at the wrench limit (replans refused: pose penetrating); see the doc comment"]
fn the_large_offset_reaches_the_goal_by_replanning() {
    let (s, dt, dr) = replanning_run("0.010,-0.008,0.004,0,0,5").unwrap();
    assert!(!s.replans.is_empty(), "no replan: {}", s.table());
    assert!(
        s.replans.iter().any(|r| r.task_id.is_some()),
        "{:?}",
        s.replans
    );
    assert!(s.goal_reached, "{}", s.table());
    assert!(dt < 0.5e-3 && dr < 0.2, "{dt} m, {dr}°");
}

/// Issue 15's unplanned push: 30 s into the paper task the flange is moved up by 10 mm in
/// 0.2 s (a wrench pulse on the object through the mount), which lifts the cube off the floor;
/// the executor recovers (replanning when the recognised CF is off the plan) and reaches the
/// goal CF.
#[test]
fn an_unplanned_push_that_breaks_a_contact_is_recovered() {
    let stream = PlannedStream::of(TASK);
    let spec = cfplan::task::TaskSpec::from_json(TASK).unwrap();
    let mut config = stream.config(100.0);
    config.sim.sensor = noisy();
    config.push = Some(cfplan::executor::Push {
        t: 30.0,
        duration: 0.2,
        twist: [0.0, 0.0, 0.05, 0.0, 0.0, 0.0],
    });
    let s = stream.run_replanning(&spec, &config).unwrap();
    eprintln!("{}", s.table());
    eprintln!("replans: {:?}", s.replans);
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
