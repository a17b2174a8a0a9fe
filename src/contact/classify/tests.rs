//! Tests of classification: every PC kind, degenerate contacts, tolerances, the broad phase.

use super::broad_phase::{
    PairScratch, touching_pairs, touching_pairs_scene, touching_pairs_within,
};
use super::rule::reduce_into;
use super::*;
use crate::contact::principal::PcKind;
use crate::contact::scene::Placed;
use crate::contact::test_models::{corner, cube};
use crate::model::FeatureId;
use nalgebra::Vector3;
use nalgebra::{Isometry3, Translation3, UnitQuaternion};

const H: f64 = 0.125;

fn pose(p: [f64; 3], rot: UnitQuaternion<f64>) -> Pose {
    Isometry3::from_parts(Translation3::new(p[0], p[1], p[2]), rot)
}

fn scene() -> ContactScene {
    ContactScene::new(cube(), corner()).unwrap()
}

fn cf(s: &ContactScene, text: &str) -> ContactFormation {
    ContactFormation::parse(text, s.moving(), s.fixed()).unwrap()
}

#[test]
fn cube_resting_on_the_floor_is_one_face_face() {
    let s = scene();
    let c = classify(&s, &pose([0.5, 0.5, H], UnitQuaternion::identity())).unwrap();
    assert!(c.is_exactly(&cf(&s, "{face-face(bottom,floor)}")), "{c:?}");
}

#[test]
fn cube_in_the_corner_is_three_face_faces() {
    let s = scene();
    let c = classify(&s, &pose([H, H, H], UnitQuaternion::identity())).unwrap();
    let want = cf(
        &s,
        "{face-face(bottom,floor), face-face(side_nx,wall_x), face-face(side_ny,wall_y)}",
    );
    assert!(c.is_exactly(&want), "{}", c.cf);
}

#[test]
fn free_cube_is_free() {
    let s = scene();
    let c = classify(&s, &pose([0.5, 0.5, 0.5], UnitQuaternion::identity())).unwrap();
    assert!(c.is_exactly(&ContactFormation::free()));
}

#[test]
fn tilted_cube_on_a_bottom_edge_is_one_edge_face() {
    let s = scene();
    let t = 30f64.to_radians();
    let lift = H * (t.cos() + t.sin());
    let x = pose(
        [0.5, 0.5, lift],
        UnitQuaternion::from_axis_angle(&Vector3::y_axis(), t),
    );
    let c = classify(&s, &x).unwrap();
    let e = s.moving().edge_between_faces(0, 3).unwrap();
    assert!(
        c.is_exactly(&cf(&s, &format!("{{edge-face(E{e},floor)}}"))),
        "{}",
        c.cf
    );
}

/// The cube balanced on its corner (−H, −H, −H), body diagonal vertical, that corner at
/// `at`: every other point of the cube is higher.
fn on_a_vertex(at: [f64; 3]) -> Pose {
    let diag = Vector3::new(-1.0, -1.0, -1.0).normalize();
    let rot = UnitQuaternion::rotation_between(&diag, &-Vector3::z()).unwrap();
    pose([at[0], at[1], at[2] + H * 3f64.sqrt()], rot)
}

/// A moving cube over a fixed cube (top face z = H, its edges convex).
fn two_cubes() -> ContactScene {
    ContactScene::new(cube(), cube()).unwrap()
}

#[test]
fn cube_on_a_vertex_is_one_vertex_face() {
    let s = scene();
    let c = classify(&s, &on_a_vertex([0.5, 0.5, 0.0])).unwrap();
    assert_eq!(c.cf.len(), 1, "{}", c.cf);
    let pc = *c.cf.iter().next().unwrap();
    assert_eq!(pc.kind(), PcKind::VertexFace);
    assert_eq!(pc.fixed(), s.fixed().feature("floor").unwrap());
    assert!(!c.is_degenerate() && !c.penetrates());
}

#[test]
fn edge_edge_crossing() {
    // The moving cube's lowest edge (its faces symmetric about the vertical) tilted by φ
    // about y, crossing the fixed cube's convex top edge x = H, z = H at (H, 0, H).
    let s = two_cubes();
    let phi = 20f64.to_radians();
    let rot = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), phi)
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 45f64.to_radians());
    // Midpoint of the edge between bottom (−z) and side_ny (−y), object frame.
    let mid = rot * Vector3::new(0.0, -H, -H);
    let p = Vector3::new(H, 0.0, H) - mid;
    let c = classify(&s, &pose([p.x, p.y, p.z], rot)).unwrap();
    assert_eq!(c.cf.len(), 1, "{} {:?}", c.cf, c.degenerate);
    let pc = *c.cf.iter().next().unwrap();
    assert_eq!(pc.kind(), PcKind::EdgeEdge);
    assert_eq!(
        pc.moving(),
        FeatureId::Edge(s.moving().edge_between_faces(0, 2).unwrap())
    );
    assert_eq!(
        pc.fixed(),
        FeatureId::Edge(s.fixed().edge_between_faces(1, 3).unwrap())
    );
    assert!(!c.penetrates() && !c.is_degenerate(), "{c:?}");
}

#[test]
fn degenerate_contacts_are_reported() {
    let s = two_cubes();
    // The balanced cube's lowest vertex on the interior of the fixed top edge x = H.
    let c = classify(&s, &on_a_vertex([H, 0.0, H])).unwrap();
    assert!(c.cf.is_free(), "{}", c.cf);
    assert_eq!(c.degenerate.len(), 1, "{c:?}");
    assert_eq!(c.degenerate[0].kind, DegenerateKind::VertexEdge);
    assert!(!c.penetrates());
    match c.regular() {
        Err(e @ SceneError::Degenerate(_)) => {
            let msg = e.to_string();
            assert!(
                msg.contains("degenerate contact at this pose: vertex-edge(V"),
                "{msg}"
            );
        }
        other => panic!("{other:?}"),
    }
    // ... on the fixed top corner (H, H, H).
    let c = classify(&s, &on_a_vertex([H, H, H])).unwrap();
    assert_eq!(c.degenerate.len(), 1, "{c:?}");
    assert_eq!(c.degenerate[0].kind, DegenerateKind::VertexVertex);
    // A fixed vertex on the interior of a moving edge: the moving cube's lowest edge (as in
    // `edge_edge_crossing`) passing through the fixed top corner (H, H, H).
    let rot = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 20f64.to_radians())
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 45f64.to_radians());
    let mid = rot * Vector3::new(0.0, -H, -H);
    let dir = rot * Vector3::x();
    // Put a point of the edge, 0.05 from its midpoint, on the fixed corner (H, H, H).
    let p = Vector3::new(H, H, H) - mid - dir * 0.05;
    let c = classify(&s, &pose([p.x, p.y, p.z], rot)).unwrap();
    assert!(
        c.degenerate
            .iter()
            .any(|d| d.kind == DegenerateKind::EdgeVertex),
        "{c:?}"
    );
    assert!(!c.penetrates());
}

#[test]
fn a_parallel_edge_on_a_ridge_is_degenerate() {
    // The moving cube's lowest edge (faces symmetric, 45° each side) laid along the fixed
    // cube's top edge x = H: two convex edges touching along a segment.
    let s = two_cubes();
    let rot = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 90f64.to_radians())
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 45f64.to_radians());
    let mid = rot * Vector3::new(0.0, -H, -H);
    let p = Vector3::new(H, 0.05, H) - mid;
    let c = classify(&s, &pose([p.x, p.y, p.z], rot)).unwrap();
    assert!(c.cf.is_free(), "{}", c.cf);
    assert_eq!(c.degenerate.len(), 1, "{c:?}");
    assert_eq!(c.degenerate[0].kind, DegenerateKind::ParallelEdges);
}

#[test]
fn tolerances_decide_touching() {
    let s = scene();
    let eps = s.distance_tolerance();
    let on_floor = cf(&s, "{face-face(bottom,floor)}");
    let up = |dz: f64| pose([0.5, 0.5, H + dz], UnitQuaternion::identity());
    assert!(classify(&s, &up(0.5 * eps)).unwrap().is_exactly(&on_floor));
    assert!(classify(&s, &up(-0.5 * eps)).unwrap().is_exactly(&on_floor));
    assert!(classify(&s, &up(2.0 * eps)).unwrap().cf.is_free());
    // Tilted by more than the angle tolerance but with every vertex within ε of the floor:
    // still one face-face, not four edge-faces.
    let t = 1.5 * eps / H / 2.0;
    assert!(t > s.angle_tolerance());
    let x = pose(
        [0.5, 0.5, H],
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), t),
    );
    let c = classify(&s, &x).unwrap();
    assert!(c.is_exactly(&on_floor), "{}", c.cf);
}

/// The broad phase only skips pairs that cannot touch: at poses with every kind of
/// contact (and random ones near the corner) the pairs are those of testing every pair.
#[test]
fn broad_phase_keeps_every_touching_pair() {
    use rand::{Rng, SeedableRng};
    let (s, cubes) = (scene(), two_cubes());
    let t = 30f64.to_radians();
    let rot = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 20f64.to_radians())
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 45f64.to_radians());
    let mid = rot * Vector3::new(0.0, -H, -H);
    let ee = Vector3::new(H, 0.0, H) - mid;
    let mut poses: Vec<(&ContactScene, Pose)> = vec![
        (&s, pose([H, H, H], UnitQuaternion::identity())),
        (&s, pose([0.5, 0.5, H], UnitQuaternion::identity())),
        (
            &s,
            pose(
                [0.5, 0.5, H * (t.cos() + t.sin())],
                UnitQuaternion::from_axis_angle(&Vector3::y_axis(), t),
            ),
        ),
        (&s, on_a_vertex([0.5, 0.5, 0.0])),
        (&cubes, pose([ee.x, ee.y, ee.z], rot)),
        (&cubes, on_a_vertex([H, 0.0, H])),
        (&cubes, on_a_vertex([H, H, H])),
    ];
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    for _ in 0..200 {
        let p: [f64; 3] = std::array::from_fn(|_| rng.random_range(0.1..0.3));
        let axis = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let r = UnitQuaternion::from_scaled_axis(axis * 0.05);
        poses.push((&s, pose(p, r)));
    }
    let mut touching = 0;
    let (mut scratch, mut skipped) = (PairScratch::default(), 0);
    for (sc, x) in poses {
        let a = Placed::new(sc.moving(), &x);
        let b = Placed::new(sc.fixed(), &Pose::identity());
        let (tol, angle) = (sc.distance_tolerance(), sc.angle_tolerance());
        let fast = touching_pairs(&a, &b, tol, angle);
        assert_eq!(
            fast,
            touching_pairs_within(&a, &b, tol, angle, f64::INFINITY)
        );
        touching += usize::from(!fast.is_empty());
        // The scene's search (buffers reused, absorbed pairs skipped) keeps what the
        // boundary-element rule keeps of every touching pair.
        let (cl_a, cl_b) = sc.closures();
        let mut want = Vec::new();
        reduce_into(cl_a, cl_b, &fast, &mut want);
        touching_pairs_scene(
            sc.moving(),
            &x,
            &sc.fixed_placed(),
            sc.fixed_boxes(),
            sc.closures(),
            tol,
            angle,
            &mut scratch,
        );
        let mut got = Vec::new();
        reduce_into(cl_a, cl_b, &scratch.touches, &mut got);
        assert_eq!(got.len(), want.len(), "{got:?} vs {want:?}");
        assert!(want.iter().all(|t| got.contains(t)), "{got:?} vs {want:?}");
        skipped += fast.len() - scratch.touches.len();
    }
    assert!(touching >= 7, "the hand-made poses touch");
    assert!(skipped > 0, "some absorbed pairs are not tested");
}

#[test]
fn non_finite_pose_is_an_error() {
    let s = scene();
    let x = pose([f64::NAN, 0.0, 0.0], UnitQuaternion::identity());
    assert_eq!(classify(&s, &x), Err(SceneError::NonFinitePose));
}
