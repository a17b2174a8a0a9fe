//! `cfplan demo`: the built-in example, runnable on a fresh machine with no arguments.
//!
//! Today it runs the part of the pipeline that exists: the Compliant Task Generator over the
//! embedded cube-corner demonstration path (fixtures/cube_corner_demonstration.json), and
//! writes the setpoint stream. Planning from models and the executor join as they land.

use std::path::Path;

use cfplan::task::ExplicitPathTask;

use super::summary;

/// The embedded default task.
const DEMO_TASK: &str = include_str!("../../fixtures/cube_corner_demonstration.json");

pub fn run(out: &Path) -> Result<(), Box<dyn std::error::Error>> {
    let task = ExplicitPathTask::from_json(DEMO_TASK)?;
    println!("cfplan demo: {}", task.name);
    println!("{}\n", task.description);
    let started = std::time::Instant::now();
    let ctg = task.generate()?;
    print!("{}", summary::table(&task, &ctg));
    std::fs::create_dir_all(out)
        .map_err(|e| format!("cannot create output folder {}: {e}", out.display()))?;
    let path = out.join("setpoints.ndjson");
    let n = summary::write_ndjson(&ctg, &path)?;
    println!(
        "\nwrote {n} setpoints to {} in {:.1} ms",
        path.display(),
        started.elapsed().as_secs_f64() * 1e3
    );
    Ok(())
}
