//! Tests of smooth motion (issue 14 item 3) and of degenerate segments (item 4): the twist of
//! the stream is continuous with its jerk within the stated bound, CF transitions blend, the
//! NDJSON of the stream is the setpoints' JSON, and zero-length segments are dropped by a
//! relative test.

use nalgebra::{Translation3, Vector3};

use super::test_support::*;
use super::*;
use crate::se3::Vector6;

fn norms() -> Norms {
    MagnitudeSpec::paper_cube_corner().resolve().unwrap()
}

/// The cube-corner fixtures, planned, and the demonstration path.
fn fixture_tasks() -> Vec<(&'static str, CompliantTask)> {
    [
        (
            "cube_corner",
            include_str!("../../fixtures/cube_corner.json"),
        ),
        (
            "cube_corner_table1",
            include_str!("../../fixtures/cube_corner_table1.json"),
        ),
        (
            "demonstration",
            include_str!("../../fixtures/cube_corner_demonstration.json"),
        ),
    ]
    .into_iter()
    .map(|(name, text)| {
        let spec = crate::task::TaskSpec::from_json(text).unwrap();
        (name, spec.generate().unwrap())
    })
    .collect()
}

fn parts(t: &crate::se3::Twist) -> (Vector3<f64>, Vector3<f64>) {
    (t.linear, t.angular)
}

/// The largest second difference of the twist over the stream, divided by dt² (the jerk by
/// finite differences), linear and angular, and the largest change of the twist in one tick
/// relative to the stream's peak twist.
pub(super) fn measured_jerk(task: &CompliantTask) -> (f64, f64, f64) {
    let sps: Vec<_> = task.setpoints().collect();
    let dt = 1.0 / task.config().rate_hz;
    let (mut jl, mut ja, mut step, mut peak) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for w in sps.windows(3) {
        let (l0, a0) = parts(&w[0].twist);
        let (l1, a1) = parts(&w[1].twist);
        let (l2, a2) = parts(&w[2].twist);
        jl = jl.max((l2 - 2.0 * l1 + l0).norm() / (dt * dt));
        ja = ja.max((a2 - 2.0 * a1 + a0).norm() / (dt * dt));
        step = step.max((l1 - l0).norm());
        peak = peak.max(l1.norm());
    }
    (jl, ja, step / peak.max(f64::MIN_POSITIVE))
}

/// Issue 14 item 3: on the cube-corner fixtures the setpoint jerk (second finite differences
/// of `t_d` over the stream) stays within the bound the generator states
/// ([`CompliantTask::jerk_bound`]), and the twist changes by a few percent of its peak per
/// tick at most (it used to step from zero to its full value at every segment).
#[test]
fn the_twist_is_continuous_and_the_jerk_within_the_stated_bound() {
    for (name, task) in fixture_tasks() {
        let bound = task.jerk_bound();
        let (jl, ja, step) = measured_jerk(&task);
        assert!(
            jl <= bound.linear * (1.0 + 1e-6) + 1e-12,
            "{name}: linear jerk {jl} > bound {}",
            bound.linear
        );
        assert!(
            ja <= bound.angular * (1.0 + 1e-6) + 1e-12,
            "{name}: angular jerk {ja} > bound {}",
            bound.angular
        );
        // The bound is not vacuous: the stream comes near it (the profile's jerk peaks at
        // the segment ends, which the ticks sample).
        assert!(jl >= 0.05 * bound.linear, "{name}: {jl} ≪ {}", bound.linear);
        assert!(
            step < 0.1,
            "{name}: the twist steps by {step} of its peak in one tick"
        );
        // Every planned pose is passed at rest.
        for s in task.segments() {
            let t = s.start_time + s.duration;
            let k = (t * task.config().rate_hz).round() as u64;
            if let Some(sp) = task.setpoint(k) {
                let dt = (sp.time - t).abs();
                let v = sp.twist.linear.norm();
                assert!(v <= bound.linear * dt * dt + 1e-12, "{name}: {v} at {t}");
            }
        }
    }
}

/// The profile's peak twist (mid-segment) has at most `E_kin`, exactly `E_kin` on every
/// segment the time law did not slow down.
#[test]
fn the_profile_peaks_at_e_kin_and_reaches_the_planned_pose() {
    let n = norms();
    let task = CompliantTask::new(&sample_path(), &n, &GeneratorConfig::default()).unwrap();
    let mut full = 0;
    for s in task.segments().iter().filter(|s| !s.rest) {
        let rate = profile::PEAK_RATE;
        let o = n.reference_point;
        let v = Vector3::new(s.body_twist[0], s.body_twist[1], s.body_twist[2]);
        let w = Vector3::new(s.body_twist[3], s.body_twist[4], s.body_twist[5]);
        let r = s.start_pose.rotation;
        let (l, a) = (r * (v + w.cross(&o.coords)) * rate, r * w * rate);
        let task_twist = Vector6::new(l.x, l.y, l.z, a.x, a.y, a.z);
        let e = n.kinetic_energy_of(&task_twist);
        assert!(e <= n.kinetic_energy * (1.0 + 1e-9), "{e}");
        if (e - n.kinetic_energy).abs() < 1e-9 * n.kinetic_energy {
            full += 1;
        }
    }
    assert!(full >= 3, "{full}");
}

/// Issue 14 item 3: at every CF transition the new CF's first setpoints blend from the
/// previous CF's subspaces and wrench, the weight rising from 0 to 1 over the window.
#[test]
fn a_cf_transition_blends_from_the_previous_cf() {
    let config = GeneratorConfig::default();
    let task = CompliantTask::new(&sample_path(), &norms(), &config).unwrap();
    let sps: Vec<_> = task.setpoints().collect();
    let mut transitions = 0;
    for w in sps.windows(2) {
        if w[1].cf_index == w[0].cf_index || w[1].seq + 1 == task.setpoint_count() {
            continue;
        }
        transitions += 1;
        let b = w[1].blend.expect("a CF's first setpoint blends");
        assert_eq!(b.subspaces, w[0].subspaces);
        assert_eq!(b.wrench, w[0].wrench);
        assert!(b.weight < 0.01, "{}", b.weight);
        // The weight rises to 1 and the blend ends within the window.
        let mut last = b.weight;
        let blended: Vec<_> = sps[w[1].seq as usize..]
            .iter()
            .take_while(|s| s.blend.is_some())
            .collect();
        for s in &blended {
            let x = s.blend.unwrap().weight;
            assert!(x >= last && x <= 1.0, "{x} after {last}");
            assert_eq!(s.cf_index, w[1].cf_index);
            last = x;
        }
        let window = blended.len() as f64 / config.rate_hz;
        assert!(window <= config.blend_s + 1.5 / config.rate_hz, "{window}");
        assert!(last > 0.8, "{last}");
    }
    assert!(transitions >= 3, "{transitions}");
    // No blend before the first transition, none with blend_s = 0.
    assert!(sps[0].blend.is_none());
    let off = GeneratorConfig {
        blend_s: 0.0,
        ..config
    };
    let task = CompliantTask::new(&sample_path(), &norms(), &off).unwrap();
    assert!(task.setpoints().all(|s| s.blend.is_none()));
    let bad = GeneratorConfig {
        blend_s: -1.0,
        ..config
    };
    assert!(matches!(
        CompliantTask::new(&sample_path(), &norms(), &bad),
        Err(TaskGeneratorError::InvalidProfile {
            field: "blend_s",
            ..
        })
    ));
}

/// The NDJSON writer (guard and settle rendered once per segment) writes exactly the
/// setpoints' own JSON, guards, settle conditions and blends included, from any start.
#[test]
fn the_ndjson_lines_are_the_setpoints_json() {
    let (_, task) = fixture_tasks().swap_remove(0);
    let mut expected = Vec::new();
    let (mut guards, mut settles, mut blends) = (0, 0, 0);
    for sp in task.setpoints() {
        serde_json::to_writer(&mut expected, &sp).unwrap();
        expected.push(b'\n');
        guards += usize::from(sp.guard.is_some());
        settles += usize::from(sp.settle.is_some());
        blends += usize::from(sp.blend.is_some());
    }
    assert!(
        guards > 0 && settles > 0 && blends > 0,
        "{guards} {settles} {blends}"
    );
    let mut got = Vec::new();
    let mut seq = 0;
    while seq < task.setpoint_count() {
        seq = task.write_ndjson(seq, 97, &mut got).unwrap();
    }
    assert!(
        got == expected,
        "the NDJSON differs from the setpoints' JSON"
    );
    let mut tail = Vec::new();
    let n = task.setpoint_count();
    assert_eq!(task.write_ndjson(n - 3, 10, &mut tail).unwrap(), n);
    assert_eq!(tail.iter().filter(|&&b| b == b'\n').count(), 3);
    assert_eq!(task.write_ndjson(n + 5, 10, &mut tail).unwrap(), n + 5);
}

/// Issue 14 item 4: a repeat of a pose up to the rounding of its own coordinates is dropped
/// however far from the origin the path lies (the test is relative), while a real motion of
/// a micrometre is kept; tick 0 of a start CF with an empty T has zero twist.
#[test]
fn zero_length_segments_are_dropped_by_a_relative_test() {
    let far = Translation3::new(1.0e3, -2.0e3, 0.5e3);
    let path: Vec<_> = sample_path()
        .into_iter()
        .map(|mut p| {
            p.pose = far * p.pose;
            for ec in &mut p.contacts {
                ec.point = far * ec.point;
            }
            p
        })
        .collect();
    let clean = CompliantTask::new(&path, &norms(), &GeneratorConfig::default()).unwrap();
    // A repeat off by 1e-13 relative (0.25 nm at 2.3 km): rounding, no segment.
    let mut noisy = path.clone();
    let mut dup = path[0].clone();
    dup.pose = Translation3::new(2.5e-10, 0.0, -1e-10) * dup.pose;
    noisy.insert(1, dup);
    let task = CompliantTask::new(&noisy, &norms(), &GeneratorConfig::default()).unwrap();
    assert_eq!(task.segments().len(), clean.segments().len());
    assert_eq!(task.setpoint_count(), clean.setpoint_count());
    let tick0 = task.setpoint(0).unwrap();
    assert_eq!(tick0.subspaces.dim_wrench, 6);
    assert_eq!(tick0.twist.to_vector(), Vector6::zeros());
    // A real motion of 1 µm near the origin is a segment.
    let near = sample_path();
    let mut moved = near.clone();
    let mut step = near[0].clone();
    step.pose = Translation3::new(0.0, 1e-6, 0.0) * step.pose;
    step.cf_index = near[1].cf_index;
    step.contacts = cube_corner_contacts(&step.pose);
    moved.insert(1, step);
    let base = CompliantTask::new(&near, &norms(), &GeneratorConfig::default()).unwrap();
    let task = CompliantTask::new(&moved, &norms(), &GeneratorConfig::default()).unwrap();
    assert_eq!(task.segments().len(), base.segments().len() + 1);
}
