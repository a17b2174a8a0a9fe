//! Tests of the quasi-static contact solver: loads, torques, corners, edge–edge contacts,
//! friction, a random walk (seeded), determinism.

use super::*;
use crate::contact::{PenetrationSolid, penetration_depth};
use nalgebra::{Translation3, UnitQuaternion};

pub(crate) fn model(name: &str) -> Polyhedron {
    Polyhedron::load(format!(
        "{}/fixtures/models/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn solid(p: &Polyhedron) -> PenetrationSolid {
    let faces: Vec<Vec<usize>> = p.faces().iter().map(|f| f.vertices().to_vec()).collect();
    PenetrationSolid::new(
        (0..p.vertices().len()).map(|v| p.position(v)).collect(),
        &faces,
    )
    .unwrap()
}

/// The plant's mount stiffness (eq 56), from the simulator's own configuration.
fn k() -> Matrix6 {
    crate::sim::SimConfig::default().mount_stiffness
}

fn at(x: f64, y: f64, z: f64) -> Pose {
    Pose::from_parts(Translation3::new(x, y, z), UnitQuaternion::identity())
}

/// Asserts that the penetration test (parry's oriented mesh) finds no penetration deeper than
/// 0.1 µm of `object` at `pose` into `environment`.
fn assert_no_penetration(object: &Polyhedron, environment: &Polyhedron, pose: &Pose) {
    let pen = penetration_depth(
        &solid(object),
        pose,
        &solid(environment),
        &Pose::identity(),
        1e-7,
    );
    assert!(!pen.penetrates, "parry finds penetration {}", pen.depth);
}

/// Asserts that the wrench is the force `f` (to 1 µN) with no torque about its reference point.
fn assert_pure_force(w: &Wrench, f: Vector3<f64>) {
    assert!((w.force - f).norm() < 1e-6, "{:?}", w.force);
    assert!(w.torque.norm() < 1e-6, "{:?}", w.torque);
}

/// Solves from a start pose `lift` above the nominal one (a feasible start).
fn solve(env: &str, nominal: Pose, start: Pose) -> (ContactSolution, Vec<ActiveContact>) {
    let cube = model("cube_0.25");
    let e = model(env);
    let mut s = QuasiStaticContact::new(&cube, &e, ContactSolverConfig::default());
    let sol = s.solve(&nominal, &start, &k(), &Vector6::zeros());
    assert_no_penetration(&cube, &e, &sol.pose);
    (sol, s.active_contacts().to_vec())
}

#[test]
fn cube_pressed_1mm_into_the_table_rests_on_it_with_50_newton() {
    let (sol, active) = solve("table", at(0.0, 0.0, 0.124), at(0.0, 0.0, 0.126));
    assert!(sol.penetration < 1e-9, "{}", sol.penetration);
    assert!((sol.pose.translation.z - 0.125).abs() < 1e-9);
    let w = sol.contact_wrench;
    assert_pure_force(&w, Vector3::new(0.0, 0.0, 50.0));
    assert_eq!(w.ref_point, Point3::from(sol.pose.translation.vector));
    // The four bottom vertices on the top face, sharing the load.
    assert_eq!(active.len(), 4);
    assert!(active.iter().all(|c| c.kind == ContactKind::VertexFace));
    let total: f64 = active.iter().map(|c| c.force).sum();
    assert!((total - 50.0).abs() < 1e-6);
}

#[test]
fn released_cube_has_no_contact_force() {
    let (sol, active) = solve("table", at(0.0, 0.0, 0.126), at(0.0, 0.0, 0.1252));
    assert!(sol.contact_wrench.to_vector().norm() < 1e-12);
    assert!(sol.deflection.norm() < 1e-12);
    assert!(active.is_empty());
}

#[test]
fn tilted_cube_on_its_edge_gets_the_edge_force_and_torque() {
    let theta: f64 = 0.1;
    let rot = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), theta);
    let h = 0.125 * (theta.sin() + theta.cos());
    let nominal = Pose::from_parts(Translation3::new(0.0, 0.0, h - 1e-3), rot);
    let start = Pose::from_parts(Translation3::new(0.0, 0.0, h + 1e-3), rot);
    let (sol, active) = solve("table", nominal, start);
    assert!(sol.penetration < 1e-9);
    // Linear prediction: f (1/k_t + r_y²/k_r) = 1 mm with the lever r_y of the edge.
    let r_y = -0.125 * (theta.cos() - theta.sin());
    let f = 1e-3 / (1.0 / 50e3 + r_y * r_y / 1e3);
    let w = sol.contact_wrench;
    assert!((w.force.z / f - 1.0).abs() < 0.02, "{} vs {f}", w.force.z);
    assert!(w.force.xy().norm() < 1e-6);
    // Torque about the object origin of a vertical force on the edge line.
    let lever = active[0].point - Point3::from(sol.pose.translation.vector);
    assert!((w.torque.x - lever.y * w.force.z).abs() < 1e-6 * f);
    assert!(w.torque.x < 0.0);
    assert_eq!(active.len(), 2);
    assert!(active.iter().all(|c| (c.point.z).abs() < 1e-9));
}

#[test]
fn cube_pushed_into_the_corner_touches_three_faces_without_penetration() {
    let c = 0.125;
    let (sol, active) = solve(
        "corner",
        at(c - 1e-3, c - 1e-3, c - 1e-3),
        at(c + 1e-3, c + 1e-3, c + 1e-3),
    );
    assert!(sol.penetration < 1e-9, "{}", sol.penetration);
    let p = sol.pose.translation.vector;
    assert!((p - Vector3::new(c, c, c)).norm() < 1e-9, "{p:?}");
    let w = sol.contact_wrench;
    assert_pure_force(&w, Vector3::new(50.0, 50.0, 50.0));
    let mut faces: Vec<FeatureId> = active
        .iter()
        .filter(|a| a.kind == ContactKind::VertexFace)
        .map(|a| a.environment)
        .collect();
    faces.sort();
    faces.dedup();
    assert_eq!(
        faces,
        vec![FeatureId::Face(0), FeatureId::Face(1), FeatureId::Face(2)]
    );
}

#[test]
fn cube_edge_across_the_table_edge_makes_an_edge_edge_contact() {
    // Cube on one edge (45° about x), that edge along x, hanging over the table's +x side.
    let rot = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_4);
    let h = 0.125 * std::f64::consts::SQRT_2;
    let tilt = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.05);
    let nominal = Pose::from_parts(Translation3::new(0.52, 0.0, h - 1e-3), tilt * rot);
    let start = Pose::from_parts(Translation3::new(0.52, 0.0, h + 0.02), tilt * rot);
    let cube = model("cube_0.25");
    let e = model("table");
    let mut s = QuasiStaticContact::new(&cube, &e, ContactSolverConfig::default());
    // Walk down in 0.5 mm steps so each solve starts within the margin.
    let mut pose = start;
    let mut sol = s.solve(&start, &start, &k(), &Vector6::zeros());
    for i in 1..=60 {
        let z = (h + 0.02 - i as f64 * 5e-4).max(h - 1e-3);
        let n = Pose::from_parts(Translation3::new(0.52, 0.0, z), tilt * rot);
        sol = s.solve(&n, &pose, &k(), &Vector6::zeros());
        pose = sol.pose;
    }
    let _ = nominal;
    assert!(sol.penetration < 1e-8, "{}", sol.penetration);
    let kinds: Vec<ContactKind> = s.active_contacts().iter().map(|c| c.kind).collect();
    assert!(
        kinds.contains(&ContactKind::EdgeEdge),
        "{:?}",
        s.active_contacts()
    );
    assert_no_penetration(&cube, &e, &sol.pose);
    assert!(sol.contact_wrench.force.z > 1.0);
}

#[test]
fn coulomb_friction_sticks_inside_the_cone_and_slides_on_its_boundary() {
    let cube = model("cube_0.25");
    let table = model("table");
    let config = ContactSolverConfig {
        friction: 0.5,
        ..ContactSolverConfig::default()
    };
    let mut s = QuasiStaticContact::new(&cube, &table, config);
    let rest = s.solve(
        &at(0.0, 0.0, 0.124),
        &at(0.0, 0.0, 0.126),
        &k(),
        &Vector6::zeros(),
    );
    assert!((rest.contact_wrench.force.z - 50.0).abs() < 1e-6);
    // Flange 0.1 mm to the side: 5 N of pull < μN = 25 N, the cube sticks.
    let stick = s.solve(&at(1e-4, 0.0, 0.124), &rest.pose, &k(), &Vector6::zeros());
    assert!(
        stick.pose.translation.x.abs() < 1e-9,
        "{}",
        stick.pose.translation.x
    );
    let w = stick.contact_wrench;
    assert!((w.force.x + 5.0).abs() < 1e-3, "{:?}", w.force);
    assert!((w.force.z - 50.0).abs() < 1e-3);
    let friction: Vector3<f64> = s.active_contacts().iter().map(|c| c.friction).sum();
    assert!((friction.x + 5.0).abs() < 1e-3);
    // Flange 1 mm to the side: 50 N of pull > 25 N, the cube slides until the pull is μN.
    let slide = s.solve(&at(1e-3, 0.0, 0.124), &stick.pose, &k(), &Vector6::zeros());
    let w = slide.contact_wrench;
    assert!((w.force.x + 25.0).abs() < 0.05, "{:?}", w.force);
    assert!(
        (slide.pose.translation.x - 0.5e-3).abs() < 2e-6,
        "{}",
        slide.pose.translation.x
    );
    assert!(slide.penetration < 1e-9);
    // Without friction the cube follows the flange with no tangential force.
    let mut free = QuasiStaticContact::new(&cube, &table, ContactSolverConfig::default());
    let rest = free.solve(
        &at(0.0, 0.0, 0.124),
        &at(0.0, 0.0, 0.126),
        &k(),
        &Vector6::zeros(),
    );
    let moved = free.solve(&at(1e-3, 0.0, 0.124), &rest.pose, &k(), &Vector6::zeros());
    assert!((moved.pose.translation.x - 1e-3).abs() < 1e-9);
    assert!(moved.contact_wrench.force.x.abs() < 1e-9);
}

/// A random walk of the nominal pose around the corner (up to 3 mm into the walls, tilts up
/// to ~0.1 rad): every solution is free of penetration (ours and parry's check) and in
/// equilibrium with the mount.
#[test]
fn random_walk_in_the_corner_never_penetrates_and_balances_the_mount() {
    use crate::sim::Mount;
    use rand::{Rng, SeedableRng};
    let cube = model("cube_0.25");
    let corner = model("corner");
    let (cs, es) = (solid(&cube), solid(&corner));
    let mut s = QuasiStaticContact::new(&cube, &corner, ContactSolverConfig::default());
    let mount = Mount::new(k(), Pose::identity()).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let base = Vector3::repeat(0.125);
    let mut pose = at(0.13, 0.13, 0.13);
    let mut worst: f64 = 0.0;
    let mut max_contacts = 0;
    let mut max_lin = 0;
    let mut kinds = std::collections::BTreeSet::new();
    for i in 0..400 {
        let phase = i as f64 * 0.05;
        let offset = Vector3::new(phase.sin(), (1.3 * phase).cos(), (0.7 * phase).sin()) * 2e-3
            - Vector3::repeat(1e-3);
        let axis = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let rot = UnitQuaternion::from_scaled_axis(axis * 0.06 * (0.3 * phase).sin());
        let nominal = Pose::from_parts(Translation3::from(base + offset), rot);
        let sol = s.solve(&nominal, &pose, &k(), &Vector6::zeros());
        worst = worst.max(sol.penetration);
        let p = penetration_depth(&cs, &sol.pose, &es, &Pose::identity(), 1e-7);
        assert!(
            !p.penetrates,
            "step {i}: parry depth {} witness {:?}, ours {}, sweeps {} lin {}, contacts {:?}, pose {:?}",
            p.depth,
            p.witness,
            sol.penetration,
            sol.sweeps,
            sol.linearisations,
            s.active_contacts().len(),
            sol.pose
        );
        let spring = mount.spring_wrench(&nominal, &sol.pose, &Vector6::zeros());
        let balance = sol.contact_wrench.to_vector() + spring.to_vector();
        assert!(
            balance.norm() < 1e-6 * (1.0 + spring.to_vector().norm()),
            "step {i}: {balance:?}"
        );
        max_contacts = max_contacts.max(s.active_contacts().len());
        kinds.extend(s.active_contacts().iter().map(|c| format!("{:?}", c.kind)));
        max_lin = max_lin.max(sol.linearisations);
        pose = sol.pose;
    }
    assert!(worst < 1e-8, "penetration {worst}");
    assert!(max_contacts >= 3, "{max_contacts}");
    eprintln!(
        "random walk: worst penetration {worst:e}, up to {max_contacts} contacts, kinds {kinds:?}"
    );
}

#[test]
fn an_initially_penetrating_start_is_pushed_out() {
    let (sol, _) = solve("table", at(0.0, 0.0, 0.124), at(0.0, 0.0, 0.123));
    assert!(sol.penetration < 1e-9);
    assert!((sol.pose.translation.z - 0.125).abs() < 1e-9);
}

#[test]
fn solve_is_deterministic() {
    let a = solve("corner", at(0.12, 0.12, 0.12), at(0.127, 0.127, 0.127)).0;
    let b = solve("corner", at(0.12, 0.12, 0.12), at(0.127, 0.127, 0.127)).0;
    assert_eq!(a, b);
}
