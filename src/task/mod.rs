//! Task descriptions as users write them (the JSON of `fixtures/*.json` and of the HTTP API).
//!
//! Today one form exists, [`ExplicitPathTask`]: a compliant path given pose by pose with the
//! contact formation and elementary contacts of each pose — for instance recorded from a human
//! demonstration (paper §8.2.1) — so that only the Compliant Task Generator runs. Tasks that
//! name models and start/via/goal contact formations join when the planner does.

mod explicit_path;
mod spec;

pub use explicit_path::{ExplicitPathTask, TaskError};
pub use spec::TaskSpec;
