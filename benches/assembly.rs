//! Planning the assembly tasks of issue 13 (`fixtures/assembly/`): graph → compliant path →
//! setpoints for each, the figure the issue bounds at 2 s per task.

use std::hint::black_box;

use cfplan::task::{ASSEMBLY_TASKS, PlanningTask, run_planning};
use criterion::{Criterion, criterion_group, criterion_main};

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("assembly");
    g.sample_size(10);
    for (name, text) in ASSEMBLY_TASKS {
        let task: PlanningTask = serde_json::from_str(text).unwrap();
        // A task that does not plan yet (hex 0.2 mm, tests/assembly.rs says why) is named,
        // not timed.
        if let Err(e) = run_planning(&task, &|_| None, &mut |_, _| {}) {
            eprintln!("assembly/{name}: does not plan, not timed: {e}");
            continue;
        }
        g.bench_function(*name, |b| {
            b.iter(|| black_box(run_planning(&task, &|_| None, &mut |_, _| {}).unwrap()))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
