//! `cfplan execute`: runs the executor against a server's task.

use std::path::{Path, PathBuf};

use cfplan::contact::ContactScene;
use cfplan::executor::client::FollowConfig;
use cfplan::executor::{ExecutorConfig, execute, plots};
use cfplan::model::{Polyhedron, PolyhedronData};
use cfplan::task::BUILTIN_MODELS;

/// Arguments of `cfplan execute`.
#[derive(Debug, clap::Args)]
pub struct ExecuteArgs {
    /// The server, e.g. http://127.0.0.1:8080.
    #[arg(long)]
    pub server: String,
    /// The task id (a succeeded task).
    #[arg(long)]
    pub task: String,
    /// Control rate (Hz).
    #[arg(long, default_value_t = 100.0)]
    pub rate: f64,
    /// Hold the rate in wall-clock time (otherwise as fast as possible).
    #[arg(long)]
    pub realtime: bool,
    /// Folder for the summary, telemetry and plots.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The moving model simulated: a built-in name or a model JSON file (the server does not
    /// serve a task's models, so the executor must be told).
    #[arg(long, default_value = "cube_0.25")]
    pub moving: String,
    /// The fixed model simulated.
    #[arg(long, default_value = "corner")]
    pub fixed: String,
    /// Largest measured force (N) before the run is aborted.
    #[arg(long, default_value_t = 500.0)]
    pub wrench_limit: f64,
    /// Longest hold (s, simulated) at the end of each CF until the wrench error in W settles
    /// below 1 N; 0 follows the stream's timing exactly.
    #[arg(long, default_value_t = 2.0)]
    pub settle_hold: f64,
}

/// A built-in model by name, or a model file.
pub fn load_model(name: &str) -> Result<Polyhedron, Box<dyn std::error::Error>> {
    let text = match BUILTIN_MODELS.iter().find(|(n, _)| *n == name) {
        Some((_, t)) => (*t).to_owned(),
        None => std::fs::read_to_string(name)
            .map_err(|e| format!("{name} is neither a built-in model nor a readable file: {e}"))?,
    };
    let data: PolyhedronData = serde_json::from_str(&text)?;
    Ok(Polyhedron::new(data)?)
}

/// Writes the summary (JSON), the telemetry (NDJSON) and the plots into `out`.
pub fn write_outputs(
    out: &Path,
    summary: &cfplan::executor::RunSummary,
    records: &[cfplan::executor::TelemetryRecord],
) -> Result<(), Box<dyn std::error::Error>> {
    std::fs::create_dir_all(out)?;
    std::fs::write(
        out.join("summary.json"),
        serde_json::to_string_pretty(summary)?,
    )?;
    let mut text = String::new();
    for r in records {
        text.push_str(&serde_json::to_string(r)?);
        text.push('\n');
    }
    std::fs::write(out.join("telemetry.ndjson"), text)?;
    for p in plots::write_plots(out, records)? {
        println!("wrote {}", p.display());
    }
    Ok(())
}

pub fn run(args: ExecuteArgs) -> Result<(), Box<dyn std::error::Error>> {
    let scene = ContactScene::new(load_model(&args.moving)?, load_model(&args.fixed)?)?;
    let config = ExecutorConfig {
        rate_hz: args.rate,
        realtime: args.realtime,
        wrench_limit: args.wrench_limit,
        cf_end_hold: args.settle_hold,
        ..ExecutorConfig::default()
    };
    let (execution, summary, records) = execute(
        &args.server,
        &args.task,
        &scene,
        &config,
        FollowConfig::default(),
    )?;
    println!("execution {execution} of task {}", args.task);
    print!("{}", summary.table());
    if let Some(out) = &args.out {
        write_outputs(out, &summary, &records)?;
    }
    Ok(())
}
