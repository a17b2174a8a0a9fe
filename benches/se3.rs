//! SE(3) exponential and logarithm (eqs 13, 17).

use std::hint::black_box;

use cfplan::se3::{self, Vector6};
use criterion::{Criterion, criterion_group, criterion_main};

fn bench(c: &mut Criterion) {
    let xi = Vector6::new(0.01, -0.02, 0.03, 0.04, -0.05, 0.06);
    let x = se3::exp(&xi);
    c.bench_function("se3_exp", |b| b.iter(|| se3::exp(black_box(&xi))));
    c.bench_function("se3_log", |b| b.iter(|| se3::log(black_box(&x))));
    let small = Vector6::new(0.01, -0.02, 0.03, 1e-5, 0.0, 2e-5);
    c.bench_function("se3_exp_small_angle", |b| {
        b.iter(|| se3::exp(black_box(&small)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
