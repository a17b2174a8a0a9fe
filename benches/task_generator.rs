//! Setpoint generation throughput: the Compliant Task Generator's tick stream over the
//! cube-corner demonstration path (eq 17 per tick), and the per-segment set-up.

use std::hint::black_box;

use cfplan::task::ExplicitPathTask;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};

#[path = "support/alloc_counter.rs"]
mod alloc_counter;

const DEMO: &str = include_str!("../fixtures/cube_corner_demonstration.json");
const PLANNED: &str = include_str!("../fixtures/cube_corner.json");

fn bench(c: &mut Criterion) {
    let task = ExplicitPathTask::from_json(DEMO).unwrap();
    let ctg = task.generate().unwrap();
    let n = ctg.setpoint_count();
    // Generating setpoints must not touch the heap (the iterator yields values).
    let mut it = ctg.setpoints();
    let allocated = alloc_counter::allocations(|| {
        for sp in it.by_ref() {
            black_box(sp);
        }
    });
    assert_eq!(allocated, 0, "setpoint generation allocated");
    println!("setpoint stream: 0 allocations for {n} setpoints");

    let mut g = c.benchmark_group("task_generator");
    g.throughput(Throughput::Elements(n));
    g.bench_function("stream_all_setpoints", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for sp in ctg.setpoints() {
                acc += sp.pose.translation.x + sp.twist.linear.y;
            }
            black_box(acc)
        })
    });
    // The stream as NDJSON: serde per setpoint (guard and settle serialised on every line)
    // against the writer that renders each segment's guard and settle once.
    let mut buf = Vec::with_capacity(1 << 20);
    g.bench_function("ndjson_serde_per_setpoint", |b| {
        b.iter(|| {
            buf.clear();
            for sp in ctg.setpoints() {
                serde_json::to_writer(&mut buf, &sp).unwrap();
                buf.push(b'\n');
            }
            black_box(buf.len())
        })
    });
    g.bench_function("ndjson_write_ndjson", |b| {
        b.iter(|| {
            buf.clear();
            let mut seq = 0;
            while seq < n {
                seq = ctg.write_ndjson(seq, 256, &mut buf).unwrap();
            }
            black_box(buf.len())
        })
    });
    g.finish();

    // A planned task: its guards name their CFs' principal contacts (the costly part of a
    // guard's JSON), which the NDJSON writer renders once per segment.
    let planned = cfplan::task::TaskSpec::from_json(PLANNED)
        .unwrap()
        .generate()
        .unwrap();
    let m = planned.setpoint_count();
    let mut g = c.benchmark_group("task_generator_planned");
    g.throughput(Throughput::Elements(m));
    // Its rolls and tilts project every interpolated pose onto its segment's contacts.
    g.bench_function("stream_all_setpoints", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for sp in planned.setpoints() {
                acc += sp.pose.translation.x + sp.twist.linear.y;
            }
            black_box(acc)
        })
    });
    g.bench_function("ndjson_serde_per_setpoint", |b| {
        b.iter(|| {
            buf.clear();
            for sp in planned.setpoints() {
                serde_json::to_writer(&mut buf, &sp).unwrap();
                buf.push(b'\n');
            }
            black_box(buf.len())
        })
    });
    g.bench_function("ndjson_write_ndjson", |b| {
        b.iter(|| {
            buf.clear();
            let mut seq = 0;
            while seq < m {
                seq = planned.write_ndjson(seq, 256, &mut buf).unwrap();
            }
            black_box(buf.len())
        })
    });
    g.finish();

    let mut g = c.benchmark_group("task_generator_setup");
    g.throughput(Throughput::Elements(task.path.len() as u64));
    g.bench_function("generate_segments", |b| {
        b.iter(|| black_box(task.generate().unwrap()))
    });
    g.finish();

    c.bench_function("setpoint_random_access", |b| {
        let mut k = 0;
        b.iter(|| {
            k = (k + 7919) % n;
            black_box(ctg.setpoint(k))
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
