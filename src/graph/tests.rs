//! Graph generation on the fixtures.

use nalgebra::{Translation3, UnitQuaternion};

use super::*;
use crate::contact::{ContactScene, PcKind};
use crate::model::Polyhedron;
use crate::se3::Pose;

fn model(name: &str) -> Polyhedron {
    Polyhedron::load(format!(
        "{}/fixtures/models/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

pub(crate) fn cube_corner_scene() -> ContactScene {
    ContactScene::new(model("cube_0.25"), model("corner")).unwrap()
}

pub(crate) fn in_corner() -> Pose {
    Pose::from_parts(
        Translation3::new(0.125, 0.125, 0.125),
        UnitQuaternion::identity(),
    )
}

#[test]
fn cube_corner_graph_stats() {
    let scene = cube_corner_scene();
    let mut opts = GraphOptions::default();
    if let Ok(r) = std::env::var("RD") {
        opts.search.random_directions = r.parse().unwrap();
    }
    if let Ok(r) = std::env::var("ONESTEP") {
        opts.search.step_fractions = [r.parse().unwrap(), r.parse().unwrap()];
    }
    let started = std::time::Instant::now();
    let g = generate(&scene, &[Seed::Pose(in_corner())], &opts, &mut |_| {}).unwrap();
    eprintln!(
        "nodes {} arcs {} partial {} in {:?}",
        g.node_count(),
        g.arc_count(),
        g.is_partial(),
        started.elapsed()
    );
    let mut sig = std::collections::BTreeMap::new();
    for (_, n) in g.nodes() {
        let mut kinds: Vec<&str> = n.cf.iter().map(|p| p.kind().as_str()).collect();
        kinds.sort();
        *sig.entry(kinds.join("+")).or_insert(0) += 1;
    }
    eprintln!("{sig:#?}");
    let _ = PcKind::FaceFace;
}

struct Counting<'a>(
    &'a ContactScene,
    std::cell::Cell<usize>,
    std::cell::Cell<f64>,
);
impl ContactOracle for Counting<'_> {
    fn moving(&self) -> &Polyhedron {
        self.0.moving()
    }
    fn fixed(&self) -> &Polyhedron {
        self.0.fixed()
    }
    fn classify(&self, pose: &Pose) -> Option<crate::contact::ContactFormation> {
        self.1.set(self.1.get() + 1);
        let t = std::time::Instant::now();
        let r = ContactOracle::classify(self.0, pose);
        self.2.set(self.2.get() + t.elapsed().as_secs_f64());
        r
    }
    fn contact_points(
        &self,
        cf: &crate::contact::ContactFormation,
        pose: &Pose,
    ) -> Option<Vec<(crate::contact::PrincipalContact, Vec<nalgebra::Point3<f64>>)>> {
        self.0.contact_points(cf, pose)
    }
}

#[test]
fn count_calls() {
    let scene = cube_corner_scene();
    let c = Counting(&scene, Default::default(), Default::default());
    let started = std::time::Instant::now();
    let g = generate(
        &c,
        &[Seed::Pose(in_corner())],
        &GraphOptions::default(),
        &mut |_| {},
    )
    .unwrap();
    eprintln!(
        "nodes {} classify calls {} classify time {:.3} total {:?}",
        g.node_count(),
        c.1.get(),
        c.2.get(),
        started.elapsed()
    );
}

/// The corner's three-fold symmetry: the rotation taking x → y → z → x maps the corner onto
/// itself (floor → wall_x → wall_y → floor), so it maps every CF-compliant pose to one.
fn corner_symmetry() -> Pose {
    let p = nalgebra::Matrix3::new(0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    let r = nalgebra::Rotation3::from_matrix_unchecked(p);
    Pose::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_rotation_matrix(&r),
    )
}

#[test]
fn symmetry_images() {
    let scene = cube_corner_scene();
    let mut opts = GraphOptions::default();
    if let Ok(r) = std::env::var("RD") {
        opts.search.random_directions = r.parse().unwrap();
    }
    let t = std::time::Instant::now();
    let g = generate(&scene, &[Seed::Pose(in_corner())], &opts, &mut |_| {}).unwrap();
    eprintln!("time {:?}", t.elapsed());
    let s = corner_symmetry();
    let mut missing = 0;
    for (_, n) in g.nodes() {
        let image = ContactOracle::classify(&scene, &(s * n.witness * s.inverse()))
            .expect("image is a valid pose");
        if g.node(&image).is_none() {
            missing += 1;
            eprintln!(
                "missing image of {} : {}",
                n.cf.label(scene.moving(), scene.fixed()),
                image.label(scene.moving(), scene.fixed())
            );
        }
    }
    eprintln!("missing {missing} of {}", g.node_count());
}
