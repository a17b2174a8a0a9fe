//! Contact state graph generation and planning per fixture (issues 4 and 5): the cube in the
//! corner from CF1, the peg in the hole, the L-block on the slot and the prism on the table, and
//! planning (graph → plan → setpoints) for every fixture task.

use std::hint::black_box;

use cfplan::contact::ContactScene;
use cfplan::graph::{GraphOptions, Seed, generate};
use cfplan::model::Polyhedron;
use cfplan::se3::Pose;
use cfplan::task::{PlanningTask, run_planning};
use criterion::{Criterion, criterion_group, criterion_main};

fn model(name: &str) -> Polyhedron {
    let text = cfplan::task::BUILTIN_MODELS
        .iter()
        .find(|(n, _)| *n == name)
        .unwrap()
        .1;
    Polyhedron::from_json_str(text).unwrap()
}

/// The bench's prism: the regular `n`-gon (circumradius 0.125 m) extruded 0.25 m
/// ([`cfplan::model::regular_prism`]).
fn ngon_prism(n: usize) -> Polyhedron {
    cfplan::model::regular_prism(n, 0.125, 0.25).expect("a valid prism")
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("graph");
    g.sample_size(10);
    let cube = ContactScene::new(model("cube_0.25"), model("corner")).unwrap();
    let in_corner = Pose::translation(0.125, 0.125, 0.125);
    g.bench_function("cube_corner", |b| {
        b.iter(|| {
            let graph = generate(
                &cube,
                &[Seed::Pose(in_corner)],
                &GraphOptions::default(),
                &mut |_| {},
            )
            .unwrap();
            black_box(graph.node_count())
        })
    });
    let peg = ContactScene::new(model("peg_square"), model("block_with_hole")).unwrap();
    let inserted = Pose::translation(-0.001, -0.001, -0.05);
    g.bench_function("peg_in_hole", |b| {
        b.iter(|| {
            let graph = generate(
                &peg,
                &[Seed::Pose(inserted)],
                &GraphOptions::default(),
                &mut |_| {},
            )
            .unwrap();
            black_box(graph.node_count())
        })
    });
    // The small fixtures, seeded as the graph tests seed them (`small_fixture`).
    let small = GraphOptions {
        max_nodes: 300,
        ..GraphOptions::default()
    };
    for (name, moving, fixed, seed) in [
        (
            "l_block_slot",
            "l_block",
            "slot",
            Pose::translation(-0.1, -0.05, 0.0),
        ),
        (
            "prism_table",
            "prism",
            "table",
            Pose::translation(0.0, 0.0, 0.0),
        ),
    ] {
        let scene = ContactScene::new(model(moving), model(fixed)).unwrap();
        g.bench_function(name, |b| {
            b.iter(|| {
                let graph = generate(&scene, &[Seed::Pose(seed)], &small, &mut |_| {}).unwrap();
                black_box(graph.node_count())
            })
        });
    }
    g.finish();

    // The n-gon prism seated in the corner (bottom on the floor, a side on each wall): how the
    // cost grows with the face count.
    let mut prisms = c.benchmark_group("graph/prism_corner");
    prisms.sample_size(10);
    for n in [4usize, 8, 12, 24, 48] {
        let scene = ContactScene::new(ngon_prism(n), model("corner")).unwrap();
        let apothem = 0.125 * (std::f64::consts::PI / n as f64).cos();
        let seated = Pose::translation(apothem, apothem, 0.125);
        prisms.bench_function(format!("{n}"), |b| {
            b.iter(|| {
                let graph = generate(
                    &scene,
                    &[Seed::Pose(seated)],
                    &GraphOptions::default(),
                    &mut |_| {},
                )
                .unwrap();
                black_box(graph.node_count())
            })
        });
    }
    prisms.finish();

    let mut p = c.benchmark_group("plan");
    p.sample_size(10);
    for (name, text) in [
        ("cube_corner", include_str!("../fixtures/cube_corner.json")),
        (
            "cube_corner_table1",
            include_str!("../fixtures/cube_corner_table1.json"),
        ),
        ("peg_in_hole", include_str!("../fixtures/peg_in_hole.json")),
        (
            "l_block_slot",
            include_str!("../fixtures/l_block_slot.json"),
        ),
    ] {
        let task: PlanningTask = serde_json::from_str(text).unwrap();
        p.bench_function(name, |b| {
            b.iter(|| {
                black_box(
                    run_planning(&task, &|_| None, &mut |_, _| {})
                        .unwrap()
                        .path
                        .poses
                        .len(),
                )
            })
        });
    }
    p.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
