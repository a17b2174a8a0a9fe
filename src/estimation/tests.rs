//! The estimator on synthetic contact data of the cube in a moved corner.

use nalgebra::{Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::*;
use crate::contact::ContactFormation;
use crate::model::Polyhedron;
use crate::se3::Pose;

const H: f64 = 0.125;

fn model(name: &str) -> Polyhedron {
    Polyhedron::load(format!(
        "{}/fixtures/models/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn cfs() -> Vec<ContactFormation> {
    let (a, b) = (model("cube_0.25"), model("corner"));
    [
        "{face-face(bottom,floor)}",
        "{face-face(bottom,floor), face-face(side_nx,wall_x)}",
        "{face-face(bottom,floor), face-face(side_ny,wall_y)}",
        "{}",
    ]
    .iter()
    .map(|t| ContactFormation::parse(t, &a, &b).unwrap())
    .collect()
}

fn offset(t: [f64; 3], deg_z: f64) -> Pose {
    Pose::from_parts(
        Translation3::new(t[0], t[1], t[2]),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), deg_z.to_radians()),
    )
}

/// Samples of a slide over the floor, along wall_x and along wall_y of the corner at `e`,
/// with uniform pose noise of ±`noise` m per axis; only the CFs in `use_cfs`.
fn estimator(e: &Pose, noise: f64, use_cfs: &[usize]) -> OffsetEstimator {
    let mut est =
        OffsetEstimator::with_capacity(&cfs(), &model("cube_0.25"), &model("corner"), 500).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(10);
    for k in 0..40 {
        let s = 0.2 + 0.01 * k as f64;
        let yaw = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.02 * k as f64);
        let local = [
            (0, Pose::from_parts(Translation3::new(s, 0.5 - s, H), yaw)),
            (
                1,
                Pose::from_parts(Translation3::new(H, s, H), UnitQuaternion::identity()),
            ),
            (
                2,
                Pose::from_parts(Translation3::new(s, H, H), UnitQuaternion::identity()),
            ),
            (3, Pose::from_parts(Translation3::new(s, s, 0.5), yaw)),
        ];
        for (cf, x) in local {
            if !use_cfs.contains(&cf) {
                continue;
            }
            let jitter = Vector3::from_fn(|_, _| noise * (2.0 * rng.random::<f64>() - 1.0));
            let mut p = e * x;
            p.translation.vector += jitter;
            est.add(cf, &p).unwrap();
        }
    }
    est
}

fn check(e: &Pose, got: &OffsetEstimate) {
    let dt = (got.translation - e.translation.vector).norm();
    let dr = got.pose.rotation.angle_to(&e.rotation).to_degrees();
    assert!(
        dt < 0.5e-3 && dr < 0.2,
        "{:?} vs {e:?}: {dt} m, {dr}°",
        got.translation
    );
}

#[test]
fn a_small_and_a_large_offset_of_the_corner_are_recovered() {
    for e in [
        offset([0.003, -0.002, 0.001], 1.0),
        offset([0.010, -0.008, 0.004], 5.0),
    ] {
        // With 0.2 mm of pose noise: within 0.5 mm / 0.2°.
        let est = estimator(&e, 2e-4, &[0, 1, 2, 3]);
        let got = est.estimate(50).unwrap();
        assert_eq!(got.observable, 6);
        assert!(got.rms_residual < 2e-4, "{}", got.rms_residual);
        assert!(got.rms_residual_nominal > 1e-3);
        check(&e, &got);
        // Without noise: to a micrometre.
        let exact = estimator(&e, 0.0, &[0, 1, 2]).estimate(50).unwrap();
        assert!((exact.translation - e.translation.vector).norm() < 1e-6);
        assert!((exact.rotation_deg.z - e.rotation.angle().to_degrees()).abs() < 1e-4);
    }
}

#[test]
fn directions_no_contact_constrains_stay_nominal() {
    // Only the floor: z and the tilts are fixed, x, y and the yaw are not and stay zero.
    let e = offset([0.003, -0.002, 0.001], 1.0);
    let got = estimator(&e, 0.0, &[0]).estimate(50).unwrap();
    assert_eq!(got.observable, 3);
    assert!((got.translation.z - 0.001).abs() < 1e-6);
    assert!(got.translation.xy().norm() < 1e-6, "{:?}", got.translation);
    assert!(got.rotation_deg.norm() < 1e-4);
}

#[test]
fn bad_inputs_are_typed_errors() {
    let mut est =
        OffsetEstimator::with_capacity(&cfs(), &model("cube_0.25"), &model("corner"), 4).unwrap();
    assert!(matches!(est.estimate(10), Err(EstimationError::NoSamples)));
    assert!(matches!(
        est.add(9, &Pose::identity()),
        Err(EstimationError::UnknownCf(9))
    ));
    let mut bad = Pose::identity();
    bad.translation.vector.x = f64::NAN;
    assert!(matches!(est.add(0, &bad), Err(EstimationError::NonFinite)));
    // Free-space samples are ignored; the ring keeps at most the capacity.
    est.add(3, &Pose::identity()).unwrap();
    assert!(est.is_empty());
    for _ in 0..10 {
        est.add(0, &Pose::translation(0.3, 0.3, H)).unwrap();
    }
    assert_eq!(est.len(), 4);
}

#[test]
fn a_warm_started_refit_on_every_kth_sample_recovers_the_offset() {
    // From a start 3 mm / 1.5° off, on a quarter of the samples, in a few steps.
    let e = offset([0.010, -0.008, 0.004], 5.0);
    let est = estimator(&e, 2e-4, &[0, 1, 2, 3]);
    let start = offset([0.007, -0.006, 0.002], 3.5);
    let got = est.refine(&start, 8, est.len() / 4).unwrap();
    assert!(
        got.samples <= est.len() / 4 + 1,
        "{} of {}",
        got.samples,
        est.len()
    );
    assert_eq!(got.observable, 6);
    assert!(got.rms_residual_nominal > 1e-3);
    check(&e, &got);
    // A start that is not finite is refused.
    let mut bad = start;
    bad.translation.vector.y = f64::INFINITY;
    assert!(matches!(
        est.refine(&bad, 8, 10),
        Err(EstimationError::NonFinite)
    ));
}

#[test]
fn a_trimmed_fit_rejects_the_samples_of_a_misrecognised_cf() {
    // 30 samples (one in seven) labelled as the CF on wall_x while the cube was 3 to 6 mm off
    // the wall (misrecognised): a plain fit is pulled off, the trimmed one rejects them and
    // recovers the offset.
    let e = offset([0.010, -0.008, 0.004], 5.0);
    let mut est = estimator(&e, 1e-4, &[0, 1, 2, 3]);
    let before = est.len();
    for k in 0..30 {
        let s = 0.2 + 0.01 * k as f64;
        let gap = 0.003 + 1e-4 * k as f64;
        let x = e * Pose::from_parts(Translation3::new(H + gap, s, H), UnitQuaternion::identity());
        est.add(1, &x).unwrap();
    }
    let plain = est.estimate(50).unwrap();
    let dt = (plain.translation - e.translation.vector).norm();
    assert!(dt > 1e-3, "the plain fit is {dt} m off");
    let trimmed = est.estimate_trimmed(50, &Trim::default()).unwrap();
    check(&e, &trimmed);
    assert_eq!(trimmed.rejected, 30, "{trimmed:?}");
    assert_eq!(trimmed.samples, before);
    assert!(trimmed.rms_residual < 2e-4, "{}", trimmed.rms_residual);
    // A subsample shares the CFs and refits the same way, warm-started.
    let sub = est.subsample(est.len() / 2);
    assert!(sub.len() <= est.len() / 2 + 1);
    let again = sub
        .refine_trimmed(&trimmed.pose, 8, usize::MAX, &Trim::default())
        .unwrap();
    check(&e, &again);
    // Without outliers nothing is rejected.
    let clean = estimator(&e, 1e-4, &[0, 1, 2, 3]);
    let got = clean.estimate_trimmed(50, &Trim::default()).unwrap();
    assert_eq!(got.rejected, 0);
    check(&e, &got);
}
