//! Compliant path planning (paper §3.1; Ji & Xiao, IJRR 20(6), 2001): a graph search over the
//! contact state graph for the CF sequence through the CFs the user names, then, within each
//! CF, a sampling-based planner on the CF's contact manifold for the poses `X_1..X_n`.
//!
//! * [`sequence`]: start → via CFs (in order) → goal over the graph's arcs (Dijkstra, with
//!   a cost that penalises transitions creating more than one contact at once).
//! * [`manifold`]: the local planner (geodesic interpolation projected onto the manifold,
//!   checked at steps of at most Δtrans and Δrot, eqs 43–44) and a PRM on the manifold when
//!   the straight connection fails, and shortcutting within a CF.
//! * [`compliant_path`]: the whole path. Each transition is made near the current pose
//!   (a new contact approached from `approach_gap`, contacts released by a `release_step`
//!   step), falling back to the graph's adjacency evidence; reports the §6.2 robustness
//!   bound of every transition into a more constrained CF and a [`PlanProgress`] per CF.

pub mod compliant_path;
#[cfg(test)]
mod covariance_tests;
mod families;
pub mod manifold;
mod options;
mod plan_error;
#[cfg(test)]
mod request_tests;
pub mod sequence;
pub mod transit;
mod transition;

pub use compliant_path::{
    CompliantPath, PlanError, PlanProgress, PlanRequest, TransitionBound, plan,
};
pub use manifold::{EndDirections, InCfFailure, StepLimits, Stop, WithinCf, path_length, shortcut};
pub use options::PlannerOptions;
