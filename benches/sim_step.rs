//! One full kinematic tick of the simulated arm: forward kinematics + Jacobian + damped
//! least-squares resolution + limit scaling + integration.

use std::hint::black_box;

use cfplan::se3::{Frame, Twist};
use cfplan::sim::{Kuka361, SimulatedArm};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector3;

fn sim_step(c: &mut Criterion) {
    let mut arm = SimulatedArm::default();
    let p0 = arm.flange_origin();
    let t = Twist::new(
        Vector3::new(0.01, -0.02, -0.01),
        Vector3::new(0.02, 0.0, 0.05),
        Frame::RobotBase,
        p0,
    );
    c.bench_function("sim_step_twist", |b| {
        b.iter(|| {
            // Keep the arm near the start pose so every iteration does the same work.
            arm.set_q(Kuka361::start_configuration());
            black_box(arm.step_twist(black_box(&t), 1e-3).unwrap())
        })
    });
    let model = Kuka361::default();
    let q = Kuka361::start_configuration();
    c.bench_function("kuka361_forward_and_jacobian", |b| {
        b.iter(|| {
            let ch = model.chain(black_box(&q));
            black_box((ch.flange_pose(), ch.jacobian()))
        })
    });
}

criterion_group!(benches, sim_step);
criterion_main!(benches);
