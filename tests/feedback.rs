//! Feedback (issue 15): the CF recognised from the measurements on the paper's cube-corner
//! task with sensor noise, scored against the simulated true-pose CF; the simulated fixed model
//! off its nominal pose.

use std::sync::mpsc;

use cfplan::contact::ContactScene;
use cfplan::executor::{ExecError, ExecutorConfig, PlannedCf, RunSummary, StreamEvent, run_loop};
use cfplan::model::{Polyhedron, PolyhedronData};
use cfplan::sim::{FixedOffset, SensorConfig};
use cfplan::task::{BUILTIN_MODELS, TaskSpec};
use cfplan::task_generator::Setpoint;

const TASK: &str = include_str!("../fixtures/cube_corner.json");

fn model(name: &str) -> Polyhedron {
    let text = BUILTIN_MODELS.iter().find(|(n, _)| *n == name).unwrap().1;
    Polyhedron::new(serde_json::from_str::<PolyhedronData>(text).unwrap()).unwrap()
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

/// Plans the paper's task (cube_corner.json) and executes it without the server, with the
/// sensor `sensor` and the fixed model at `offset`.
fn run(sensor: SensorConfig, offset: FixedOffset) -> RunSummary {
    try_run(sensor, offset).unwrap()
}

/// [`run`], keeping the executor's error (a wrench limit, say).
fn try_run(sensor: SensorConfig, offset: FixedOffset) -> Result<RunSummary, ExecError> {
    let spec = TaskSpec::from_json(TASK).unwrap();
    let (task, labels) = spec.run_with(&|_| None).unwrap();
    let scene = ContactScene::new(model("cube_0.25"), model("corner")).unwrap();
    let planned: Vec<PlannedCf> = task
        .cf_spans()
        .iter()
        .map(|s| PlannedCf::new(&labels[s.cf_index], s.dim_wrench, 6 - s.dim_wrench, &scene))
        .collect();
    let sps: Vec<Setpoint> = task.setpoints().collect();
    let poses: Vec<_> = sps.iter().map(|s| s.pose).collect();
    let (tx, rx) = mpsc::sync_channel(sps.len() + 1);
    for sp in sps {
        tx.send(StreamEvent::Setpoint(Box::new(sp))).unwrap();
    }
    tx.send(StreamEvent::End).unwrap();
    let mut config = ExecutorConfig::default().with_fixed_offset(offset);
    config.sim.workspace_centre = cfplan::executor::workspace_centre(&poses);
    config.sim.sensor = sensor;
    let s = run_loop(&rx, &scene, &planned, &config, &mut |_| {})?;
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
