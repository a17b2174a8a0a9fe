//! Tests of [`SimWorld`]: placement, contact, damping, sub-stepping, sensing, refusals.

use super::*;
use nalgebra::UnitQuaternion;

fn model(name: &str) -> Polyhedron {
    Polyhedron::load(format!(
        "{}/fixtures/models/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

/// The 0.25 m cube at `x0` in the environment `env`, with `config`.
fn cube_in_with(env: &str, x0: Pose, config: &SimConfig) -> SimWorld {
    SimWorld::with_object_at(&model("cube_0.25"), &model(env), x0, config).unwrap()
}

/// The 0.25 m cube at `x0` in the environment `env`, with the default configuration.
fn cube_in(env: &str, x0: Pose) -> SimWorld {
    cube_in_with(env, x0, &SimConfig::default())
}

fn at(x: f64, y: f64, z: f64) -> Pose {
    Pose::from_parts(Translation3::new(x, y, z), UnitQuaternion::identity())
}

fn twist(v: Vector3<f64>) -> Twist {
    Twist::new(v, Vector3::zeros(), Frame::Environment, Point3::origin())
}

/// Runs `ticks` ticks of `command` at 1 kHz and returns the last output.
fn run(world: &mut SimWorld, command: &Twist, ticks: usize) -> SimOutput {
    let mut out = None;
    for _ in 0..ticks {
        out = Some(world.step(command, 1e-3).unwrap());
    }
    out.unwrap()
}

#[test]
fn the_start_pose_is_where_it_was_asked_and_the_base_is_upright() {
    let x0 = at(0.3, 0.2, 0.4);
    let w = cube_in("corner", x0);
    let n = w.nominal_pose();
    assert!((n.translation.vector - x0.translation.vector).norm() < 1e-12);
    assert!(n.rotation.angle_to(&x0.rotation) < 1e-12);
    assert!(w.base_pose().rotation.angle() < 1e-12);
}

#[test]
fn a_workspace_centre_places_the_base_for_it_and_the_arm_reaches_the_start_pose() {
    let x0 = Pose::from_parts(
        Translation3::new(0.3, 0.2, 0.4),
        UnitQuaternion::from_euler_angles(0.2, -0.1, 0.3),
    );
    let centre = Point3::new(0.5, 0.45, 0.3);
    let config = SimConfig {
        workspace_centre: Some(centre),
        ..SimConfig::default()
    };
    let w = cube_in_with("corner", x0, &config);
    // The object is where it was asked, unloaded …
    let n = w.nominal_pose();
    assert!((n.translation.vector - x0.translation.vector).norm() < 1e-9);
    assert!(n.rotation.angle_to(&x0.rotation) < 1e-9);
    assert!(w.base_pose().rotation.angle() < 1e-12);
    // … and the arm is not where the start configuration would hold it: the start
    // configuration holds the object at the centre.
    let mut at_start = w.arm().clone();
    at_start.set_q(crate::sim::Kuka361::start_configuration());
    let c = w
        .mount()
        .nominal_pose(&(w.base_pose() * at_start.flange_pose()));
    assert!((c.translation.vector - centre.coords).norm() < 1e-12);
    assert!(w.arm().q() != &crate::sim::Kuka361::start_configuration());
    // A centre far out of reach is a clear error.
    let far = SimConfig {
        workspace_centre: Some(Point3::new(5.0, 0.0, 0.0)),
        ..SimConfig::default()
    };
    assert!(matches!(
        SimWorld::with_object_at(&model("cube_0.25"), &model("corner"), x0, &far),
        Err(SimError::Unreachable { .. })
    ));
}

#[test]
fn cube_lowered_onto_the_table_rests_with_50_newton_up_then_releases() {
    let mut w = cube_in("table", at(0.0, 0.0, 0.126));
    let mut worst: f64 = 0.0;
    for _ in 0..200 {
        let o = w.step(&twist(-Vector3::z() * 0.01), 1e-3).unwrap();
        worst = worst.max(o.penetration);
    }
    let o = run(&mut w, &twist(Vector3::zeros()), 200);
    worst = worst.max(o.penetration);
    assert!(worst < 1e-9, "penetration {worst}");
    assert!((o.measured_pose.translation.z - 0.125).abs() < 1e-8);
    // 1 mm into the mount (the arm tracks the command to ~1e-6 relative).
    let f = o.measured_wrench.force;
    assert!((f.z - 50.0).abs() < 0.1, "{f:?}");
    assert!(f.xy().norm() < 0.05);
    // At equilibrium the sensor (mount) and the contact forces agree to solver precision.
    assert!((o.true_wrench.to_vector() - o.measured_wrench.to_vector()).norm() < 1e-6);
    assert_eq!(o.contact_count, 4);
    assert!(o.measured_twist.linear.norm() < 1e-6);
    // Raise by 2 mm: free again, the spring unloads.
    run(&mut w, &twist(Vector3::z() * 0.01), 200);
    let o = run(&mut w, &twist(Vector3::zeros()), 200);
    assert!(o.true_wrench.to_vector().norm() < 1e-12);
    assert!(o.measured_wrench.to_vector().norm() < 1e-6);
    assert_eq!(o.contact_count, 0);
}

#[test]
fn cube_pushed_into_the_corner_gets_three_face_contacts() {
    let c = 0.125;
    let mut w = cube_in("corner", at(c + 1e-3, c + 1e-3, c + 1e-3));
    let mut worst: f64 = 0.0;
    for _ in 0..200 {
        let o = w.step(&twist(-Vector3::repeat(0.01)), 1e-3).unwrap();
        worst = worst.max(o.penetration);
    }
    let o = run(&mut w, &twist(Vector3::zeros()), 300);
    assert!(worst.max(o.penetration) < 1e-9, "{worst}");
    let f = o.measured_wrench.force;
    assert!((f - Vector3::repeat(50.0)).norm() < 0.2, "{f:?}");
    assert!(o.measured_wrench.torque.norm() < 0.05);
    // Geometrically: cube vertices on the floor (F0) and both walls (F1, F2).
    let mut faces: Vec<_> = w
        .active_contacts()
        .iter()
        .filter(|a| a.kind == crate::sim::ContactKind::VertexFace)
        .map(|a| a.environment)
        .collect();
    faces.sort();
    faces.dedup();
    use crate::model::FeatureId::Face;
    assert_eq!(faces, vec![Face(0), Face(1), Face(2)]);
    // The redundant contact set shares the load in some way; per normal it is 50 N.
    let per_normal: Vector3<f64> = w.active_contacts().iter().map(|a| a.normal * a.force).sum();
    assert!(
        (per_normal - Vector3::repeat(50.0)).norm() < 0.2,
        "{per_normal:?}"
    );
}

#[test]
fn lowering_a_tilted_cube_loads_its_lowest_edge() {
    let theta: f64 = 0.1;
    let rot = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), theta);
    let h = 0.125 * (theta.sin() + theta.cos());
    let x0 = Pose::from_parts(Translation3::new(0.0, 0.0, h + 1e-3), rot);
    let mut w = cube_in("table", x0);
    let mut worst: f64 = 0.0;
    for _ in 0..200 {
        worst = worst.max(
            w.step(&twist(-Vector3::z() * 0.01), 1e-3)
                .unwrap()
                .penetration,
        );
    }
    let o = run(&mut w, &twist(Vector3::zeros()), 300);
    assert!(worst.max(o.penetration) < 1e-9);
    // The lowest edge's lever arm and the linear prediction f (1/k_t + r_y²/k_r) = 1 mm.
    let r_y = -0.125 * (theta.cos() - theta.sin());
    let f = 1e-3 / (1.0 / 50e3 + r_y * r_y / 1e3);
    let m = o.measured_wrench;
    assert!((m.force.z / f - 1.0).abs() < 0.02, "{} vs {f}", m.force.z);
    assert!(
        (m.torque.x - r_y * m.force.z).abs() < 0.02 * f * r_y.abs(),
        "{:?}",
        m.torque
    );
    assert_eq!(o.contact_count, 2);
    assert!(w.active_contacts().iter().all(|c| c.point.z.abs() < 1e-9));
}

#[test]
fn mount_damping_adds_d_times_the_compression_rate() {
    let k = eq56_stiffness();
    let config = SimConfig {
        mount_damping: k * 5e-3, // 5 ms damping time constant
        ..SimConfig::default()
    };
    let mut w = cube_in_with("table", at(0.0, 0.0, 0.126), &config);
    let o = run(&mut w, &twist(-Vector3::z() * 0.01), 200);
    // 1 mm compressed at 1 cm/s: K·1 mm + D·v = 50 N + 2.5 N.
    assert!(
        (o.true_wrench.force.z - 52.5).abs() < 0.05,
        "{:?}",
        o.true_wrench.force
    );
    let o = run(&mut w, &twist(Vector3::zeros()), 1);
    assert!(
        (o.true_wrench.force.z - 50.0).abs() < 0.05,
        "{:?}",
        o.true_wrench.force
    );
    // Lifted off quickly, the free (massless) object's compression relaxes with τ = D/K
    // (the spring and damper cancel): δ_k = δ_{k−1} (D/Δt) / (K + D/Δt) = δ_{k−1}·5/6.
    let o = run(&mut w, &twist(Vector3::z() * 0.1), 20);
    assert_eq!(o.contact_count, 0);
    let ahead = o.measured_pose.translation.z - o.nominal_pose.translation.z;
    assert!(
        ahead > 1e-3 * (5.0f64 / 6.0).powi(20) && ahead < 1e-3 * (5.0f64 / 6.0).powi(15),
        "{ahead}"
    );
    assert!(o.true_wrench.to_vector().norm() < 1e-12);
    let o = run(&mut w, &twist(Vector3::zeros()), 100);
    let lag = o.nominal_pose.translation.z - o.measured_pose.translation.z;
    assert!(lag.abs() < 1e-9, "{lag}");
}

#[test]
fn a_fast_tick_is_sub_stepped_and_does_not_jump_the_contact() {
    // 8 mm above the table (beyond the 5 mm candidate margin), then one 40 Hz tick fast
    // enough to end below the table top.
    let mut w = cube_in("table", at(0.0, 0.0, 0.133));
    let o = w.step(&twist(-Vector3::z() * 1.0), 2.5e-2).unwrap();
    let below = 0.125 - o.nominal_pose.translation.z;
    assert!(
        below > 5e-4,
        "the arm only went {below} m below the table top"
    );
    assert!(o.penetration < 1e-9, "{}", o.penetration);
    assert!((o.measured_pose.translation.z - 0.125).abs() < 1e-9);
    assert!((o.true_wrench.force.z - 50e3 * below).abs() < 1e-3 * 50e3 * below);
}

#[test]
fn the_measured_twist_follows_a_free_motion() {
    let mut w = cube_in("corner", at(0.3, 0.3, 0.3));
    let c = Twist::new(
        Vector3::new(0.01, -0.005, 0.002),
        Vector3::new(0.0, 0.0, 0.05),
        Frame::Environment,
        Point3::new(0.3, 0.3, 0.3),
    );
    let o = run(&mut w, &c, 100);
    let expected = c.reduced_to(Point3::from(o.measured_pose.translation.vector));
    assert!((o.measured_twist.angular - expected.angular).norm() < 1e-5);
    // ~τ·|ω×v| of filter lag at a moving reference point, plus the arm's tracking.
    assert!(
        (o.measured_twist.linear - expected.linear).norm() < 1e-5,
        "{:?}",
        o.measured_twist
    );
    assert_eq!(o.contact_count, 0);
}

#[test]
fn noisy_runs_are_deterministic_for_a_seed() {
    let config = SimConfig {
        sensor: SensorConfig {
            force_noise: 0.3,
            torque_noise: 0.01,
            linear_noise: 1e-4,
            angular_noise: 1e-4,
            seed: 42,
            ..SensorConfig::default()
        },
        ..SimConfig::default()
    };
    let go = |seed: u64| {
        let mut cfg = config;
        cfg.sensor.seed = seed;
        let mut w = cube_in_with("table", at(0.0, 0.0, 0.1255), &cfg);
        (0..300)
            .map(|_| w.step(&twist(-Vector3::z() * 0.01), 1e-3).unwrap())
            .collect::<Vec<_>>()
    };
    let a = go(42);
    assert_eq!(a, go(42));
    assert_ne!(a, go(43));
}

#[test]
fn bad_inputs_are_refused_and_leave_the_world_unchanged() {
    let mut w = cube_in("table", at(0.0, 0.0, 0.2));
    let before = *w.object_pose();
    assert!(matches!(
        w.step(&twist(Vector3::zeros()), 0.0),
        Err(SimError::BadTimeStep(_))
    ));
    let mut t = twist(Vector3::zeros());
    t.frame = Frame::RobotBase;
    assert!(matches!(w.step(&t, 1e-3), Err(SimError::Frame(_))));
    assert!(matches!(
        w.step(&twist(Vector3::new(f64::NAN, 0.0, 0.0)), 1e-3),
        Err(SimError::NonFiniteCommand)
    ));
    assert_eq!(*w.object_pose(), before);
    assert_eq!(w.time(), 0.0);
}

#[test]
fn a_fixed_offset_moves_the_simulated_environment_not_the_nominal_one() {
    // The table 1 mm higher than nominal: the cube lowered by 2 mm from 1 mm above the nominal
    // top is pressed 2 mm into its mount (100 N) instead of 1 mm (50 N), and rests 1 mm higher.
    let lower = |config: &SimConfig| {
        let mut w = cube_in_with("table", at(0.0, 0.0, 0.126), config);
        run(&mut w, &twist(-Vector3::z() * 0.01), 200);
        run(&mut w, &twist(Vector3::zeros()), 200)
    };
    let nominal = lower(&SimConfig::default());
    let raised = lower(&SimConfig {
        fixed_offset: FixedOffset::new(Vector3::new(0.0, 0.0, 0.001), Vector3::zeros()).unwrap(),
        ..SimConfig::default()
    });
    assert!((nominal.measured_wrench.force.z - 50.0).abs() < 1.0);
    assert!((raised.measured_wrench.force.z - 100.0).abs() < 1.0);
    let dz = raised.measured_pose.translation.z - nominal.measured_pose.translation.z;
    assert!((dz - 0.001).abs() < 2e-5, "{dz}");
    // A table tilted about x by 1° pushes back with a force tilted by 1°.
    let tilted = lower(&SimConfig {
        fixed_offset: FixedOffset::new(Vector3::zeros(), Vector3::new(1.0, 0.0, 0.0)).unwrap(),
        ..SimConfig::default()
    });
    let f = tilted.measured_wrench.force;
    assert!(f.norm() > 10.0);
    assert!(((-f.y).atan2(f.z).to_degrees() - 1.0).abs() < 0.1, "{f}");
}
