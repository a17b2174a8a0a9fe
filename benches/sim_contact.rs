//! One tick of the simulated plant ([`SimWorld::step`]): arm resolution and integration, the
//! quasi-static contact solve, and the sensor — for the cube pressed 1 mm onto the table (four
//! vertex–face contacts) and 1 mm into the corner (floor and two walls).
//!
//! A counting global allocator checks first that a warmed-up tick allocates nothing.

use std::hint::black_box;

use cfplan::model::Polyhedron;
use cfplan::se3::{Frame, Pose, Twist};
use cfplan::sim::{SimConfig, SimWorld};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Point3, Translation3, UnitQuaternion, Vector3};

#[path = "support/alloc_counter.rs"]
mod alloc_counter;

fn model(name: &str) -> Polyhedron {
    Polyhedron::load(format!(
        "{}/fixtures/models/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

/// A world with the cube 1 mm clear of the environment at `x0`, moved 2 mm along `dir`.
fn pressed(env: &str, x0: Vector3<f64>, dir: Vector3<f64>) -> SimWorld {
    let x0 = Pose::from_parts(Translation3::from(x0), UnitQuaternion::identity());
    let mut w =
        SimWorld::with_object_at(&model("cube_0.25"), &model(env), x0, &SimConfig::default())
            .unwrap();
    let t = Twist::new(
        dir * 0.01,
        Vector3::zeros(),
        Frame::Environment,
        Point3::origin(),
    );
    for _ in 0..200 {
        w.step(&t, 1e-3).unwrap();
    }
    w
}

fn sim_contact(c: &mut Criterion) {
    let still = Twist::zero(Frame::Environment, Point3::origin());
    let c0 = 0.126;
    let cases = [
        (
            "sim_world_step_cube_on_table",
            "table",
            Vector3::new(0.0, 0.0, c0),
            -Vector3::z(),
        ),
        (
            "sim_world_step_cube_in_corner",
            "corner",
            Vector3::repeat(c0),
            -Vector3::repeat(1.0),
        ),
    ];
    for (name, env, x0, dir) in cases {
        let mut w = pressed(env, x0, dir);
        let allocated = alloc_counter::allocations(|| {
            for _ in 0..1000 {
                black_box(w.step(&still, 1e-3).unwrap());
            }
        });
        assert_eq!(allocated, 0, "{name}: the world tick allocated");
        let out = w.step(&still, 1e-3).unwrap();
        println!(
            "{name}: 0 allocations in 1000 steps; {} contacts, force {:?} N",
            out.contact_count,
            out.measured_wrench.force.as_slice()
        );
        c.bench_function(name, |b| {
            b.iter(|| black_box(w.step(black_box(&still), 1e-3).unwrap()))
        });
    }
}

criterion_group!(benches, sim_contact);
criterion_main!(benches);
