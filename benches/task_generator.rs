//! Setpoint generation throughput: the Compliant Task Generator's tick stream over the
//! cube-corner demonstration path (eq 17 per tick), and the per-segment set-up; and the cost
//! of projecting each interpolated pose onto its segment's contacts (issue 13 item 4): a
//! prism tipping about its edge while the edge slides across the table, streamed with the
//! projection and without it ([`CompliantTask::without_projection`]).

use std::hint::black_box;

use cfplan::cancel::CancelToken;
use cfplan::contact::{ContactFormation, ContactScene, elementary_contacts};
use cfplan::model::Polyhedron;
use cfplan::se3::Pose;
use cfplan::task::ExplicitPathTask;
use cfplan::task_generator::{CompliantTask, GeneratorConfig, MagnitudeSpec, PathPoint};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::{Translation3, UnitQuaternion, Vector3};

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
    let allocated = alloc_counter::allocations(|| {
        for sp in planned.setpoints() {
            black_box(sp);
        }
    });
    assert_eq!(allocated, 0, "the planned stream allocated");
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

/// The prism tipping by 40° about its bottom/back edge in 8 steps while the edge slides 8 cm
/// across the table (each step's screw leaves the table by up to 0.11 mm between the poses),
/// with its contacts.
fn tipping_roll() -> CompliantTask {
    let load = |text| Polyhedron::from_json_str(text).unwrap();
    let scene = ContactScene::new(
        load(include_str!("../fixtures/models/prism.json")),
        load(include_str!("../fixtures/models/table.json")),
    )
    .unwrap();
    let cf = |t| ContactFormation::parse(t, scene.moving(), scene.fixed()).unwrap();
    let sequence = [
        cf("{face-face(bottom,top)}"),
        cf("{edge-face(bottom/back,top)}"),
    ];
    let path: Vec<PathPoint> = (0..=8)
        .map(|j| {
            let (theta, d) = (f64::from(j) * 5f64.to_radians(), f64::from(j) * 0.01);
            let tip = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -theta);
            let pose = Pose::from_parts(Translation3::new(d, 0.0, 0.0), tip);
            let cf_index = usize::from(j > 0);
            PathPoint {
                pose,
                cf_index,
                contacts: elementary_contacts(&scene, &sequence[cf_index], &pose).unwrap(),
            }
        })
        .collect();
    let norms: MagnitudeSpec = serde_json::from_str(
        r#"{"indirect": {"force": 10.0, "torque": 0.5, "speed": 0.01, "angular_speed": 0.05}}"#,
    )
    .unwrap();
    let norms = norms.resolve().unwrap();
    let config = GeneratorConfig::default();
    CompliantTask::with_cancel(&path, &norms, &config, &CancelToken::default()).unwrap()
}

fn bench_projection(c: &mut Criterion) {
    let projected = tipping_roll();
    let screw = projected.without_projection();
    let n = projected.setpoint_count();
    // The ticks of motion segments (the projected ones; rests and the final hold are not).
    let moving: f64 = projected
        .segments()
        .iter()
        .filter(|s| !s.rest)
        .map(|s| s.duration * projected.config().rate_hz)
        .sum();
    println!("projected roll: {n} setpoints, ~{moving:.0} of them on motion segments");
    // The projection must not touch the heap either.
    let allocated = alloc_counter::allocations(|| {
        for sp in projected.setpoints() {
            black_box(sp);
        }
    });
    assert_eq!(allocated, 0, "the projected stream allocated");
    println!("projected roll stream: 0 allocations for {n} setpoints");
    let mut g = c.benchmark_group("task_generator_projection");
    g.throughput(Throughput::Elements(n));
    for (name, task) in [
        ("tipping_roll_projected", &projected),
        ("tipping_roll_screw_only", &screw),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for sp in task.setpoints() {
                    acc += sp.pose.translation.x + sp.twist.linear.y;
                }
                black_box(acc)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench, bench_projection);
criterion_main!(benches);
