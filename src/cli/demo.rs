//! `cfplan demo`: the built-in example end to end, runnable on a fresh machine with no
//! arguments. It is [`simulate`](super::simulate) on an embedded task: the planned
//! cube-corner task (fixtures/cube_corner.json), or with `--table1` the paper's Table 1 task
//! (fixtures/cube_corner_table1.json). It prints a Table 1-like summary and writes the
//! summary, the telemetry and SVG plots like the paper's Figs 10–12 into the output folder.

use std::path::Path;

use cfplan::sim::FixedOffset;

use super::simulate::{SimulateOptions, simulate};

/// The embedded default task.
const DEMO_TASK: &str = include_str!("../../fixtures/cube_corner.json");

/// The embedded Table 1 task.
const TABLE1_TASK: &str = include_str!("../../fixtures/cube_corner_table1.json");

/// Runs the demo; the simulated fixed model is moved by `perturb_fixed` (`--perturb-fixed`);
/// the executor replans unless `replan` is false (`--no-replan`).
pub fn run(
    out: &Path,
    table1: bool,
    perturb_fixed: FixedOffset,
    replan: bool,
) -> Result<(), Box<dyn std::error::Error>> {
    let (task, label) = if table1 {
        (TABLE1_TASK, "the Table 1 cube-corner task (embedded)")
    } else {
        (DEMO_TASK, "the cube-corner demo task (embedded)")
    };
    simulate(
        task,
        label,
        &SimulateOptions {
            rate: None,
            realtime: false,
            out: out.to_path_buf(),
            wrench_limit: 500.0,
            perturb_fixed,
            replan,
            model_dir: None,
            moving: None,
            fixed: None,
        },
    )
}
