//! The recogniser on synthetic measurements of the cube in the corner.

use nalgebra::{Point3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::*;
use crate::contact::ContactFormation;
use crate::model::Polyhedron;
use crate::se3::{Frame, Pose, Twist, Wrench};

const H: f64 = 0.125;

fn model(name: &str) -> Polyhedron {
    Polyhedron::load(format!(
        "{}/fixtures/models/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn cf(text: &str) -> ContactFormation {
    ContactFormation::parse(text, &model("cube_0.25"), &model("corner")).unwrap()
}

/// Free, bottom on the floor, + side_nx on wall_x, + side_ny on wall_y: a chain.
fn candidates() -> Vec<ContactFormation> {
    vec![
        ContactFormation::free(),
        cf("{face-face(bottom,floor)}"),
        cf("{face-face(bottom,floor), face-face(side_nx,wall_x)}"),
        cf("{face-face(bottom,floor), face-face(side_nx,wall_x), face-face(side_ny,wall_y)}"),
    ]
}

fn recogniser() -> Recogniser {
    Recogniser::new(
        &candidates(),
        &[(0, 1), (1, 2), (2, 3)],
        &model("cube_0.25"),
        &model("corner"),
        Some(0),
        RecognitionConfig::default(),
    )
    .unwrap()
}

/// A standard normal sample (Box–Muller).
fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    let u: f64 = rng.random::<f64>().max(1e-300);
    let v: f64 = rng.random();
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
}

/// A noisy measurement: the cube at `p`, pressed with `force` (environment on object, through
/// the cube's centre), moving at `v`; noise 0.5 N, 0.05 N·m, 1 mm/s, and 0.2 mm on the pose.
fn measurement(
    p: [f64; 3],
    force: Vector3<f64>,
    v: Vector3<f64>,
    rng: &mut ChaCha8Rng,
) -> Measurement {
    let n = |s: f64, rng: &mut ChaCha8Rng| Vector3::from_fn(|_, _| s * gaussian(rng));
    let c = Point3::new(p[0], p[1], p[2]) + n(2e-4, rng);
    Measurement {
        pose: Pose::from_parts(Translation3::from(c.coords), UnitQuaternion::identity()),
        wrench: Wrench::new(force + n(0.5, rng), n(0.05, rng), Frame::Environment, c),
        twist: Twist::new(v + n(1e-3, rng), n(1e-3, rng), Frame::Environment, c),
    }
}

#[test]
fn the_active_cf_is_recognised_from_wrench_twist_and_pose_and_follows_changes() {
    let mut r = recogniser();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    // Free motion towards the floor.
    for _ in 0..20 {
        r.update(&measurement(
            [0.3, 0.3, H + 0.02],
            Vector3::zeros(),
            -Vector3::z() * 0.01,
            &mut rng,
        ))
        .unwrap();
    }
    assert_eq!(r.recognised(), 0);
    // On the floor with 25 N, sliding in x towards the wall.
    let mut first = None;
    for k in 0..30 {
        let i = r
            .update(&measurement(
                [0.3, 0.3, H],
                Vector3::z() * 25.0,
                Vector3::x() * -0.01,
                &mut rng,
            ))
            .unwrap();
        if i == 1 && first.is_none() {
            first = Some(k);
        }
    }
    assert_eq!(r.recognised(), 1);
    assert!(first.unwrap() <= 3, "{first:?}");
    // Against wall_x as well, sliding in y.
    for _ in 0..30 {
        r.update(&measurement(
            [H, 0.3, H],
            Vector3::new(25.0, 0.0, 25.0),
            Vector3::y() * -0.01,
            &mut rng,
        ))
        .unwrap();
    }
    assert_eq!(r.recognised(), 2);
    assert!(r.probability(2) > 0.9);
    // Into the corner.
    for _ in 0..30 {
        r.update(&measurement(
            [H, H, H],
            Vector3::new(25.0, 25.0, 25.0),
            Vector3::zeros(),
            &mut rng,
        ))
        .unwrap();
    }
    assert_eq!(r.recognised(), 3);
    // A push breaks the contacts with both walls: an unplanned jump 3 → 1 is followed.
    for _ in 0..60 {
        r.update(&measurement(
            [0.2, 0.2, H],
            Vector3::z() * 25.0,
            Vector3::new(0.01, 0.01, 0.0),
            &mut rng,
        ))
        .unwrap();
    }
    assert_eq!(r.recognised(), 1);
}

#[test]
fn a_contact_without_force_is_not_recognised_even_at_touching_distance() {
    // Touching wall_x geometrically but pressing only on the floor: CF 1, not CF 2 (the
    // compression test), and the same pose pressing on both is CF 2 (the wrench-space test).
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut r = recogniser();
    for _ in 0..30 {
        r.update(&measurement(
            [H, 0.3, H],
            Vector3::z() * 25.0,
            Vector3::zeros(),
            &mut rng,
        ))
        .unwrap();
    }
    assert_eq!(r.recognised(), 1);
    for _ in 0..30 {
        r.update(&measurement(
            [H, 0.3, H],
            Vector3::new(25.0, 0.0, 25.0),
            Vector3::zeros(),
            &mut rng,
        ))
        .unwrap();
    }
    assert_eq!(r.recognised(), 2);
}

#[test]
fn the_believed_fixed_pose_moves_the_geometry_the_tests_use() {
    // The corner really 10 mm further in +x and rotated 5° about z: the cube against the moved
    // wall_x. Told where the corner is, the recogniser sees the pose on CF 2's manifold.
    let e = Pose::from_parts(
        Translation3::new(0.010, -0.008, 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 5f64.to_radians()),
    );
    let local = Pose::from_parts(Translation3::new(H, 0.3, H), UnitQuaternion::identity());
    let x = e * local;
    let f = e.rotation * Vector3::new(25.0, 0.0, 25.0);
    let c = Point3::from(x.translation.vector);
    let m = Measurement {
        pose: x,
        wrench: Wrench::new(f, Vector3::zeros(), Frame::Environment, c),
        twist: Twist::zero(Frame::Environment, c),
    };
    let mut r = recogniser();
    r.update(&m).unwrap();
    let nominal_gap = r.consistency(2).unwrap().max_gap;
    r.set_fixed_pose(&e);
    r.update(&m).unwrap();
    let moved = *r.consistency(2).unwrap();
    assert!(nominal_gap > 5e-3, "{nominal_gap}");
    assert!(moved.max_gap < 1e-9, "{}", moved.max_gap);
    assert!(moved.wrench_residual < 1e-9);
    assert!(
        (moved.min_pc_force - 25.0).abs() < 1e-6,
        "{}",
        moved.min_pc_force
    );
}

#[test]
fn bad_inputs_are_typed_errors() {
    let (a, b) = (model("cube_0.25"), model("corner"));
    let cfg = RecognitionConfig::default();
    assert!(matches!(
        Recogniser::new(&[], &[], &a, &b, None, cfg),
        Err(RecognitionError::NoCandidates)
    ));
    assert!(matches!(
        Recogniser::new(&candidates(), &[(0, 9)], &a, &b, None, cfg),
        Err(RecognitionError::BadTransition { .. })
    ));
    let bad = RecognitionConfig { stay: 1.5, ..cfg };
    assert!(matches!(
        Recogniser::new(&candidates(), &[], &a, &b, None, bad),
        Err(RecognitionError::BadConfig("stay"))
    ));
    let mut r = recogniser();
    let c = Point3::origin();
    let m = Measurement {
        pose: Pose::identity(),
        wrench: Wrench::new(
            Vector3::new(f64::NAN, 0.0, 0.0),
            Vector3::zeros(),
            Frame::Environment,
            c,
        ),
        twist: Twist::zero(Frame::Environment, c),
    };
    assert!(matches!(
        r.update(&m),
        Err(RecognitionError::NonFiniteMeasurement)
    ));
}

#[test]
fn the_pose_gate_keeps_a_far_manifold_from_winning_on_the_wrench() {
    // On the floor 17.5 cm from wall_x, with a wrench as if pressed against wall_x too (a
    // push): the capped pose term lets CF 2 win on the wrench; with a 3 mm gate it cannot.
    let run = |gate: Option<f64>| {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut r = recogniser();
        if let Some(g) = gate {
            r.set_gate(g);
        }
        for _ in 0..40 {
            r.update(&measurement(
                [0.3, 0.3, H],
                Vector3::new(25.0, 0.0, 25.0),
                Vector3::zeros(),
                &mut rng,
            ))
            .unwrap();
        }
        (r.recognised(), r.consistency(2).unwrap().max_gap)
    };
    let (ungated, gap) = run(None);
    assert!(gap > 0.1, "{gap}");
    assert_eq!(ungated, 2);
    let (gated, _) = run(Some(3e-3));
    assert_ne!(gated, 2);
    // A non-positive gate is no gate.
    let mut r = recogniser();
    r.set_gate(-1.0);
    assert!(r.gate().is_infinite());
}
