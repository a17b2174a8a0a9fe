//! Task descriptions as users write them (the JSON of `fixtures/*.json` and of the HTTP API).
//!
//! Two forms:
//! * [`PlanningTask`]: two models and the start / via / goal contact formations; the whole
//!   pipeline runs (contact state graph → compliant path → task generator).
//! * [`ExplicitPathTask`]: a compliant path given pose by pose with the contact formation and
//!   elementary contacts of each pose — for instance recorded from a human demonstration
//!   (paper §8.2.1) — so that only the Compliant Task Generator runs.

//!
//! Either way the task becomes a [`PathDocument`] ([`TaskSpec::plan`]), and the document is the
//! one input of [`build_generator`]: the CLI, the server's workers and its routes all take
//! this road, so they give the same setpoints.

mod document;
mod explicit_path;
pub mod limits;
mod pipeline;
mod planning;
mod replanning;
mod spec;

pub use document::{PathDocument, build_generator};
pub use explicit_path::{ExplicitPathTask, TaskError};
pub use limits::{LimitError, TaskLimits, seconds};
pub use pipeline::{PlanOutcome, PlannedPath, ResolvedTask, graph_seeds, plan_path, run_planning};
pub use planning::{
    ASSEMBLY_TASKS, BUILTIN_MODELS, ModelFile, ModelPair, ModelRef, PlanningTask, ResolveError,
};
pub use replanning::{ReplanError, ReplanStart};
pub use spec::{ModelLookup, Planned, TaskKind, TaskSpec};
