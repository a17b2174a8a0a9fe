//! Criterion benchmarks of one hybrid-controller tick (`HybridController::step`).
//!
//! * `steady`: the subspaces do not change between ticks, so the cached projectors are used
//!   (the common case; target ≤ 1 µs median so a 1 kHz loop spends < 0.1 % of its period here).
//! * `subspace_change`: every tick brings different subspaces (alternating between two contact
//!   formations), so the weighted pseudo-inverses are recomputed through the SVD each time.
//!
//! Before timing, a counting global allocator checks that neither kind of tick touches the heap.

use std::hint::black_box;

use cfplan::contact::ElementaryContact;
use cfplan::control::{ControllerGains, HybridController};
use cfplan::se3::{Frame, Matrix6, Pose, Twist, Vector6, Wrench};
use cfplan::task_generator::{DEFAULT_SINGULAR_VALUE_THRESHOLD, Setpoint, Subspaces};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Point3, Translation3, UnitQuaternion, Vector3};

const ENV: Frame = Frame::Environment;

#[path = "support/alloc_counter.rs"]
mod alloc_counter;
use alloc_counter::allocations;

fn subspaces(ecs: &[(f64, f64, f64, Vector3<f64>)], r: Point3<f64>) -> Subspaces {
    let ecs: Vec<_> = ecs
        .iter()
        .map(|&(x, y, z, n)| ElementaryContact::new(Point3::new(x, y, z), n).unwrap())
        .collect();
    let l = Matrix6::from_diagonal(&Vector6::new(1.0, 1.0, 1.0, 7.0, 7.0, 7.0));
    Subspaces::from_contacts(&ecs, r, &l, DEFAULT_SINGULAR_VALUE_THRESHOLD)
}

fn bench(c: &mut Criterion) {
    let h = 0.125;
    let r = Point3::new(0.3, 0.2, h);
    // Face-face on the floor (dim W = 3) and the same plus a vertex on a wall (dim W = 4).
    let floor: Vec<_> = [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)]
        .iter()
        .map(|&(sx, sy)| (r.x + h * sx, r.y + h * sy, 0.0, Vector3::z()))
        .collect();
    let mut floor_wall = floor.clone();
    floor_wall.push((r.x - h, r.y - h, 0.1, Vector3::x()));
    let s_floor = subspaces(&floor, r);
    let s_floor_wall = subspaces(&floor_wall, r);

    let x_d = Pose::from_parts(
        Translation3::new(r.x, r.y, r.z),
        UnitQuaternion::from_euler_angles(0.0, 0.0, 0.3),
    );
    let x_m = x_d * cfplan::se3::exp(&Vector6::new(1e-3, -2e-3, 5e-4, 1e-3, 0.0, -2e-3));
    let sp = |s: Subspaces| Setpoint {
        seq: 0,
        time: 0.0,
        segment: 0,
        cf_index: 0,
        pose: x_d,
        twist: Twist::new(
            Vector3::new(0.01, 0.005, 0.0),
            Vector3::new(0.0, 0.0, 0.02),
            ENV,
            r,
        ),
        wrench: Wrench::new(Vector3::new(0.0, 0.0, 50.0), Vector3::zeros(), ENV, r),
        subspaces: s,
        guard: None,
        settle: None,
        blend: None,
    };
    let sp_a = sp(s_floor);
    let sp_b = sp(s_floor_wall);
    let w_m = Wrench::new(
        Vector3::new(0.5, -0.3, 42.0),
        Vector3::new(0.1, -0.2, 0.0),
        ENV,
        Point3::new(r.x + 1e-3, r.y, r.z),
    );

    let mut ctl =
        HybridController::new(ControllerGains::default(), &cfplan::sim::eq56_stiffness()).unwrap();
    let n = allocations(|| {
        for k in 0..1000 {
            let sp = if k % 2 == 0 { &sp_a } else { &sp_b };
            black_box(ctl.step(black_box(sp), &x_m, &w_m).unwrap());
        }
    });
    assert_eq!(n, 0, "the controller step allocated");

    let mut ctl =
        HybridController::new(ControllerGains::default(), &cfplan::sim::eq56_stiffness()).unwrap();
    ctl.step(&sp_a, &x_m, &w_m).unwrap();
    c.bench_function("controller_step/steady", |b| {
        b.iter(|| {
            ctl.step(black_box(&sp_a), black_box(&x_m), black_box(&w_m))
                .unwrap()
        })
    });

    let mut ctl =
        HybridController::new(ControllerGains::default(), &cfplan::sim::eq56_stiffness()).unwrap();
    let mut flip = false;
    c.bench_function("controller_step/subspace_change", |b| {
        b.iter(|| {
            flip = !flip;
            let sp = if flip { &sp_a } else { &sp_b };
            ctl.step(black_box(sp), black_box(&x_m), black_box(&w_m))
                .unwrap()
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
