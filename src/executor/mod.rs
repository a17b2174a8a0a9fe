//! The executor (paper §5, §7.1; DESIGN §8, §12): follows a task's setpoint stream from the
//! server, runs the hybrid controller each tick against the simulated Kuka 361 with its mount,
//! wrench sensor and contact ([`crate::sim::SimWorld`]), recognises the CF at the simulated pose
//! and reports telemetry back to the server.
//!
//! - [`client`]: the HTTP side (the NDJSON stream follower with resume, telemetry batches,
//!   execution records);
//! - [`run`]: the control loop, with the [`watchdog`], the wrench limit and guarded
//!   transitions;
//! - [`telemetry`]: the per-tick record; [`report`]: the run summary (Table 1-like);
//!   [`plots`]: SVG plots like the paper's Figs 10–12;
//! - [`workspace`]: where the simulated robot stands (centred on the planned path).

pub mod client;
pub mod plots;
pub mod report;
pub mod run;
pub mod telemetry;
pub mod watchdog;
pub mod workspace;

pub use client::{Client, ClientError, execute};
pub use report::{CfReport, RunSummary};
pub use run::{ExecError, ExecutorConfig, PlannedCf, StreamEvent, run_loop};
pub use telemetry::TelemetryRecord;
pub use watchdog::Watchdog;
pub use workspace::workspace_centre;
