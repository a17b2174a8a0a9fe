//! Covariance of the planner (issue 13, deliverable 3): with the same seed, a rigidly
//! transformed or rescaled planning task gives the transformed or rescaled path, to 1e-9
//! relative. The graph is generated once per fixture and mapped onto the transformed scene
//! ([`ContactStateGraph::map_poses`]), so what is tested is the planner on its own: its PRM
//! samples, shortcuts, transitions and relaxing steps.

use std::sync::OnceLock;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;

use super::{CompliantPath, PlanRequest, PlannerOptions, plan};
use crate::contact::{ContactFormation, ContactScene};
use crate::graph::ContactStateGraph;
use crate::model::Polyhedron;
use crate::se3::Pose;
use crate::task::{PlannedPath, PlanningTask, plan_path};

/// A fixture task planned once: its scene, graph and CFs.
pub(super) struct Fixture {
    pub(super) task: PlanningTask,
    pub(super) planned: PlannedPath,
    pub(super) cfs: (ContactFormation, Vec<ContactFormation>, ContactFormation),
}

fn fixture(text: &str) -> Fixture {
    let task: PlanningTask = serde_json::from_str(text).unwrap();
    let planned = plan_path(&task, &|_| None, &Default::default(), &mut |_, _| {}).unwrap();
    let (m, f) = (planned.scene.moving(), planned.scene.fixed());
    let cfs = task.resolve_formations(m, f).unwrap();
    Fixture { task, planned, cfs }
}

fn l_block() -> &'static Fixture {
    static F: OnceLock<Fixture> = OnceLock::new();
    F.get_or_init(|| fixture(include_str!("../../fixtures/l_block_slot.json")))
}

pub(super) fn cube_corner() -> &'static Fixture {
    static F: OnceLock<Fixture> = OnceLock::new();
    F.get_or_init(|| fixture(include_str!("../../fixtures/cube_corner.json")))
}

/// `model` with every vertex `v ↦ t · (s v)`.
fn map_model(model: &Polyhedron, t: &Pose, s: f64) -> Polyhedron {
    let mut data = model.to_data();
    for v in &mut data.vertices {
        let p = t * nalgebra::Point3::new(v[0] * s, v[1] * s, v[2] * s);
        *v = [p.x, p.y, p.z];
    }
    Polyhedron::new(data).unwrap()
}

/// The pose of the object in the scene scaled by `s` and then moved by `t`.
fn map_pose(x: &Pose, t: &Pose, s: f64) -> Pose {
    t * Isometry3::from_parts(Translation3::from(x.translation.vector * s), x.rotation)
}

/// Plans `fx`'s task in its scene moved by `t` after scaling by `s` (length settings scaled
/// with it).
fn plan_mapped(fx: &Fixture, t: &Pose, s: f64) -> (CompliantPath, f64) {
    let scene = &fx.planned.scene;
    let moving = map_model(scene.moving(), &Pose::identity(), s);
    let fixed = map_model(scene.fixed(), t, s);
    let mapped = ContactScene::new(moving, fixed).unwrap();
    let graph: ContactStateGraph = fx.planned.graph.map_poses(&|x| map_pose(x, t, s));
    let mut options: PlannerOptions = fx.task.planner.clone();
    options.steps.translation *= s;
    options.approach_gap *= s;
    options.release_step *= s;
    let (start, vias, goal) = &fx.cfs;
    let request = PlanRequest {
        start,
        vias,
        goal,
        start_pose: None,
        goal_pose: None,
    };
    let path = plan(&mapped, &graph, &request, &options, &mut |_| {}).unwrap();
    (path, scene.moving().size() * s)
}

/// The largest relative difference between `path` mapped by `(t, s)` and `mapped`: translation
/// over the scene's size, rotation in radians.
fn difference(path: &CompliantPath, mapped: &CompliantPath, t: &Pose, s: f64, size: f64) -> f64 {
    assert_eq!(path.sequence, mapped.sequence);
    assert_eq!(path.poses.len(), mapped.poses.len(), "pose counts differ");
    path.poses
        .iter()
        .zip(&mapped.poses)
        .map(|(x, y)| {
            let (dp, dr) = crate::se3::pose_distance(&map_pose(x, t, s), y);
            (dp / size).max(dr)
        })
        .fold(0.0, f64::max)
}

fn transform(axis: [f64; 3], angle: f64, shift: [f64; 3]) -> Pose {
    let axis = Vector3::from(axis);
    let rot = if axis.norm() > 1e-6 {
        UnitQuaternion::from_scaled_axis(axis.normalize() * angle)
    } else {
        UnitQuaternion::identity()
    };
    Isometry3::from_parts(Translation3::from(Vector3::from(shift)), rot)
}

fn check(fx: &Fixture, t: &Pose, s: f64) -> f64 {
    let (reference, _) = plan_mapped(fx, &Pose::identity(), 1.0);
    let (mapped, size) = plan_mapped(fx, t, s);
    difference(&reference, &mapped, t, s, size)
}

/// The limit cases: identity, a half turn, a pure shift far away, millimetres (s = 1000), a
/// general transform at centimetre scale. (Before the planner compared poses to a relative
/// tolerance, a rotation of 0.5 rad about x changed the cube-corner path's pose count.)
#[test]
fn limit_cases_give_the_mapped_path() {
    for fx in [l_block(), cube_corner()] {
        for (t, s) in [
            (Pose::identity(), 1.0),
            (
                transform([0.0, 0.0, 1.0], std::f64::consts::PI, [0.0; 3]),
                1.0,
            ),
            (transform([1.0, 1.0, 0.0], 0.0, [100.0, -50.0, 3.0]), 1.0),
            (Pose::identity(), 1000.0),
            (transform([0.3, -1.0, 0.2], 2.0, [0.4, 0.1, -0.2]), 0.01),
        ] {
            let d = check(fx, &t, s);
            assert!(d <= 1e-9, "{}: s = {s}: {d}", fx.task.name);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, ..ProptestConfig::default() })]
    /// Random rigid transforms and units (m, cm, mm; km for the limit): the mapped path.
    #[test]
    fn random_transforms_and_units_give_the_mapped_path(
        axis in prop::array::uniform3(-1.0..1.0f64),
        angle in -3.1..3.1f64,
        shift in prop::array::uniform3(-2.0..2.0f64),
        unit in prop::sample::select(vec![1.0, 0.01, 1000.0, 0.001]),
    ) {
        // The shift in the task's units: a rigid transform of the task, then a change of
        // unit. (An object of 0.1 mm placed 2 m from the origin, 2·10⁴ sizes away, flipped
        // a decision of the planner: a 17 mrad difference; not covered here.)
        let t = transform(axis, angle, shift.map(|x| x * unit));
        let d = check(l_block(), &t, unit);
        prop_assert!(d <= 1e-9, "{d}");
    }
}

/// The PRM itself (its samples are what a frame-bound draw would change): the cube on the
/// corner's floor, 5 mm from a wall, turning a quarter turn about its vertical axis, which
/// the straight motion cannot (a vertical edge would swing into the wall); the roadmap moves
/// it away from the wall. The same seed in the moved and rescaled scene gives the moved and
/// rescaled motion.
#[test]
fn prm_motions_are_covariant() {
    use super::manifold::{EndDirections, Stop, WithinCf, plan_in_cf};
    use rand::SeedableRng;
    let model = |name: &str| {
        let text = crate::task::BUILTIN_MODELS
            .iter()
            .find(|(n, _)| *n == name)
            .unwrap()
            .1;
        Polyhedron::from_json_str(text).unwrap()
    };
    let (cube, corner) = (model("cube_0.25"), model("corner"));
    let stop = Stop {
        deadline: std::time::Instant::now() + std::time::Duration::from_secs(60),
        cancel: Default::default(),
    };
    let a = transform([0.0, 0.0, 1.0], 0.0, [0.13, 0.5, 0.125]);
    let b = transform(
        [0.0, 0.0, 1.0],
        std::f64::consts::FRAC_PI_2,
        [0.13, 0.5, 0.125],
    );
    let run = |t: &Pose, s: f64| {
        let scene = ContactScene::new(
            map_model(&cube, &Pose::identity(), s),
            map_model(&corner, t, s),
        )
        .unwrap();
        let cf = ContactFormation::parse("face-face(bottom,floor)", scene.moving(), scene.fixed())
            .unwrap();
        let limits = super::StepLimits {
            translation: 0.03 * s,
            ..Default::default()
        };
        let within = WithinCf {
            oracle: &scene,
            cf: &cf,
            limits: &limits,
            stop: &stop,
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let (a, b) = (map_pose(&a, t, s), map_pose(&b, t, s));
        let constraints =
            crate::contact::Constraints::new(&cf, scene.moving(), scene.fixed()).unwrap();
        assert!(super::manifold::connect(&within, &constraints, &a, &b).is_none());
        plan_in_cf(&within, &a, &b, &EndDirections::default(), 300, &mut rng).unwrap()
    };
    // Without samples the roadmap is the two poses, a quarter turn (size · π/2) apart.
    {
        let scene = ContactScene::new(cube.clone(), corner.clone()).unwrap();
        let cf = ContactFormation::parse("face-face(bottom,floor)", scene.moving(), scene.fixed())
            .unwrap();
        let limits = super::StepLimits::default();
        let within = WithinCf {
            oracle: &scene,
            cf: &cf,
            limits: &limits,
            stop: &stop,
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let e = plan_in_cf(&within, &a, &b, &EndDirections::default(), 0, &mut rng).unwrap_err();
        let super::InCfFailure::Exhausted {
            gap,
            roadmap,
            rejected,
            transit: None,
        } = e
        else {
            panic!("{e:?}")
        };
        let quarter = cube.size() * std::f64::consts::FRAC_PI_2;
        assert!((gap - quarter).abs() < 1e-9 * quarter, "{gap} vs {quarter}");
        assert_eq!((roadmap, rejected), (2, 0));
    }
    let reference = run(&Pose::identity(), 1.0);
    for (t, s) in [
        (transform([0.3, -1.0, 0.2], 2.0, [0.4, 0.1, -0.2]), 1.0),
        (transform([1.0, 0.0, 0.0], 0.7, [0.0; 3]), 1000.0),
    ] {
        let mapped = run(&t, s);
        assert_eq!(reference.len(), mapped.len(), "pose counts");
        for (x, y) in reference.iter().zip(&mapped) {
            let (dp, dr) = crate::se3::pose_distance(&map_pose(x, &t, s), y);
            assert!(dp / s <= 1e-9 && dr <= 1e-9, "{dp} m, {dr} rad");
        }
    }
}
