//! The executor (paper §5, §7.1; DESIGN §8, §12): follows a task's setpoint stream from the
//! server, runs the hybrid controller each tick against the simulated Kuka 361 with its mount,
//! wrench sensor and contact ([`crate::sim::SimWorld`]), recognises the CF at the simulated pose
//! and reports telemetry back to the server.
//!
//! - [`client`]: the HTTP side (the NDJSON stream follower with resume, telemetry batches,
//!   execution records);
//! - [`run`]: the control loop, in three parts: the stream [`cursor`], the [`holds`] (guarded
//!   transitions, the end-of-CF hold) and the per-tick [`step`], with
//!   the [`watchdog`] and the wrench limit; [`config`]: its settings and errors; [`source`]: the
//!   event source and the clock it waits on; [`settle`]: when a wrench error has settled;
//!   [`planned`]: the planned CFs;
//! - [`telemetry`]: the per-tick record; [`report`]: the run summary (Table 1-like);
//!   [`plots`]: SVG plots like the paper's Figs 10–12;
//! - [`uplink`]: telemetry buffered (bounded) across a server outage; [`checkpoint`]: the
//!   checkpoint file and `resume` after the executor's own crash;
//! - [`workspace`]: where the simulated robot stands (centred on the planned path);
//! - [`feedback`]: CF recognition from the measurements, scored against the true-pose CF;
//!   `refit`: the running offset refit, paced by simulated time, off the control thread;
//!   [`replan`]: asking the server for a plan from where the run really is; `task_graph`: the
//!   task's contact state graph as the recogniser's candidates.

pub mod checkpoint;
pub mod client;
mod client_error;
pub mod config;
pub mod cursor;
mod executed;
pub mod feedback;
pub mod holds;
pub mod planned;
pub mod plots;
mod refit;
pub mod replan;
pub mod replanning;
pub mod report;
mod retry;
pub mod run;
pub mod settle;
pub mod source;
pub mod step;
mod task_graph;
pub mod telemetry;
pub mod uplink;
pub mod watchdog;
pub mod workspace;

pub use checkpoint::{Checkpoint, ModelOverrides, ResumeError, execute_checkpointed, resume};
pub use client::{Client, ClientError, Executed, execute, execute_created, summary_document};
pub use config::{ExecError, ExecutorConfig, Push};
pub use feedback::{
    CfRecognition, EstimatedOffset, RECOGNITION_GRACE, RecognitionReport, TransitionLatency,
};
pub use planned::PlannedCf;
pub use replan::ReplanEvent;
pub use replanning::{NewPlan, ReplanPolicy, Replanner};
pub use report::{CfReport, RunSummary};
pub use retry::Access;
pub use run::{run_loop, run_loop_replanning, run_loop_with};
pub use settle::{SETTLED_DWELL, SettleTracker};
pub use source::{Clock, EventSource, StreamEvent, WallClock};
pub use telemetry::{TelemetryCf, TelemetryRecord};
pub use uplink::{Delivery, Uplink, UplinkConfig};
pub use watchdog::Watchdog;
pub use workspace::workspace_centre;
