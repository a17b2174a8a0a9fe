//! Subcommands of the `cfplan` binary. Each parses its arguments, calls the library and prints.

/// `println!` that returns an `io::Result` instead of panicking on a closed stdout (see
/// [`output::line`]); use it as `say!(...)?`.
macro_rules! say {
    () => {
        $crate::cli::output::line(format_args!(""))
    };
    ($($arg:tt)*) => {
        $crate::cli::output::line(format_args!($($arg)*))
    };
}

mod demo;
pub mod execute;
mod graph;
pub mod output;
mod plan;
mod progress;
mod serve;
mod simulate;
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
        /// Run the paper's Table 1 task (fixtures/cube_corner_table1.json: the CF sequence of
        /// Table 1 given as vias) instead of the planned cube-corner task.
        #[arg(long)]
        table1: bool,
        /// Simulate the fixed model off its nominal pose: DX,DY,DZ (m), RX,RY,RZ (degrees, a
        /// rotation vector about the fixed model's frame origin), e.g. 0.003,-0.002,0.001,0,0,1.
        #[arg(long, allow_hyphen_values = true)]
        perturb_fixed: Option<cfplan::sim::FixedOffset>,
        /// Turn the feedback to the planner off: never replan (the open loop, for comparison).
        #[arg(long)]
        no_replan: bool,
    },
    /// Plans, streams and executes any task in process, as `demo` does for its embedded one:
    /// an in-process server on 127.0.0.1 with a temporary database, the executor against the
    /// simulated Kuka 361, the summary, telemetry and plots written to --out.
    Simulate(simulate::SimulateArgs),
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
        /// Print the result as one JSON object (graph size, CF sequence, per-CF spans,
        /// setpoint count, norms) instead of the table.
        #[arg(long)]
        json: bool,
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
        Command::Demo {
            out,
            table1,
            perturb_fixed,
            no_replan,
        } => demo::run(&out, table1, perturb_fixed.unwrap_or_default(), !no_replan),
        Command::Simulate(args) => simulate::run(args),
        Command::Plan {
            task,
            setpoints,
            json,
        } => plan::run(&task, setpoints.as_deref(), json),
        Command::Graph { task, format, out } => graph::run(&task, format, out.as_deref()),
        Command::Serve(args) => serve::run(args),
        Command::Execute(args) => execute::run(args),
        Command::Openapi => Ok(output::text(&cfplan::server::openapi::spec_json())?),
    }
}
