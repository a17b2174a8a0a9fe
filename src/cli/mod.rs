//! Subcommands of the `cfplan` binary. Each parses its arguments, calls the library and prints.

mod demo;
pub mod execute;
mod graph;
mod plan;
mod serve;
mod summary;

use std::path::PathBuf;

use clap::{Parser, Subcommand};

/// Plans force-controlled compliant motion between polyhedra and turns it into hybrid
/// force/velocity controller setpoints (Meeussen et al., RAS 56, 2008).
#[derive(Debug, Parser)]
#[command(name = "cfplan", version, about)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Runs the built-in cube-corner example end to end (in-process server, planning, executor
    /// against the simulated Kuka 361) and prints a Table 1-like summary.
    Demo {
        /// Folder for the outputs (summary JSON, telemetry NDJSON, SVG plots).
        #[arg(long, default_value = "cfplan-out")]
        out: PathBuf,
        /// Simulate the fixed model off its nominal pose: DX,DY,DZ (m), RX,RY,RZ (degrees, a
        /// rotation vector about the fixed model's frame origin), e.g. 0.003,-0.002,0.001,0,0,1.
        #[arg(long, allow_hyphen_values = true)]
        perturb_fixed: Option<cfplan::sim::FixedOffset>,
    },
    /// Generates the contact state graph of a planning task and writes it (JSON or DOT).
    Graph {
        /// The task (JSON; see fixtures/cube_corner.json).
        task: PathBuf,
        /// Output format.
        #[arg(long, value_enum, default_value_t = graph::Format::Json)]
        format: graph::Format,
        /// Write to this file instead of standard output.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Plans a task (graph → path → setpoints; or only setpoints for an explicit path) and
    /// prints a Table 1-like summary.
    Plan {
        /// The task (JSON; see fixtures/cube_corner_demonstration.json).
        task: PathBuf,
        /// Also write every setpoint, one JSON object per line, to this file.
        #[arg(long)]
        setpoints: Option<PathBuf>,
    },
    /// Serves the HTTP API (tasks, setpoint streams, models; OpenAPI at /openapi.json, docs at
    /// /docs). `CFPLAN_TOKEN` set: mutating requests need `Authorization: Bearer <token>`.
    Serve(serve::ServeArgs),
    /// Executes a server's task: follows its setpoint stream, runs the hybrid controller against
    /// the simulated arm and contact, reports telemetry to the server.
    Execute(execute::ExecuteArgs),
    /// Prints the OpenAPI 3.1 document of the HTTP API (`cfplan openapi > openapi/openapi.json`).
    Openapi,
}

/// Runs the parsed command.
pub fn run(cli: Cli) -> Result<(), Box<dyn std::error::Error>> {
    match cli.command {
        Command::Demo { out, perturb_fixed } => demo::run(&out, perturb_fixed.unwrap_or_default()),
        Command::Plan { task, setpoints } => plan::run(&task, setpoints.as_deref()),
        Command::Graph { task, format, out } => graph::run(&task, format, out.as_deref()),
        Command::Serve(args) => serve::run(args),
        Command::Execute(args) => execute::run(args),
        Command::Openapi => {
            print!("{}", cfplan::server::openapi::spec_json());
            Ok(())
        }
    }
}

/// A progress callback that prints each pipeline stage once, with the elapsed time.
pub fn progress_printer() -> impl FnMut(&str, f64) {
    let started = std::time::Instant::now();
    let mut last = String::new();
    move |stage: &str, _fraction: f64| {
        if stage != last {
            eprintln!("  [{:>6.2} s] {stage}", started.elapsed().as_secs_f64());
            last = stage.to_string();
        }
    }
}
