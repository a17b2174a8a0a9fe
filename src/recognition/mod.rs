//! CF recognition from measurements (issue 15, deliverable 1; paper §8.2.2, refs [10], [16]).
//!
//! A real controller does not know the object's true pose; it has the robot's kinematics, the
//! filtered wrench sensor and the measured twist. This module decides which contact formation
//! of a set of candidates (the task's CFs) is active from exactly those:
//!
//! 1. [`measurement`]: the **estimated object pose** `X̂ = N·exp(C_c·w_b)` — the kinematic
//!    (nominal) pose `N = F·G` corrected by the mount's deflection under the measured wrench
//!    (`C_c = K_c⁻¹`), and the measured wrench and twist, all in the environment frame;
//! 2. [`consistency`]: per candidate CF, the **consistency tests** of refs [10], [16] as a
//!    log-likelihood: the measured wrench lies in the CF's wrench space (the row space of its
//!    constraint Jacobian, [`crate::contact::Constraints`]) with a compressive force on every
//!    principal contact, the measured twist lies in its twist space (it does not change the
//!    contact distances), and the estimated pose is near its manifold (small residuals);
//! 3. [`hmm`]: a discrete **Bayesian filter** (an HMM forward filter) over the candidates, whose
//!    transitions are the graph's arcs ([`candidates`]: the task's whole contact state graph,
//!    or, without it, the planned path's consecutive CFs) plus a small probability of any other
//!    jump, so an unplanned contact change is recovered.
//!
//! The candidates' geometry is evaluated against the fixed model **at its believed pose**
//! ([`Recogniser::set_fixed_pose`]): the nominal one at first, the estimate of
//! [`crate::estimation`] once there is one.
//!
//! Everything is set up once ([`Recogniser::new`]); [`Recogniser::update`] allocates nothing.

pub mod candidates;
pub mod consistency;
pub mod hmm;
pub mod measurement;

pub use candidates::CandidateGraph;
pub use consistency::{Candidate, Consistency, ConsistencyConfig};
pub use hmm::{Recogniser, RecognitionConfig};
pub use measurement::{Measurement, estimate_pose};

/// Why a recogniser could not be built or updated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RecognitionError {
    /// There is no candidate CF.
    #[error("no candidate contact formation to recognise")]
    NoCandidates,
    /// A candidate's features are not in the models.
    #[error("candidate {index}: {source}")]
    Candidate {
        /// The candidate's index.
        index: usize,
        /// Why its constraints could not be built.
        source: crate::contact::ContactError,
    },
    /// A setting is out of range.
    #[error("recognition setting {0} must be finite and positive")]
    BadConfig(&'static str),
    /// A measurement has a NaN or infinite coordinate.
    #[error("the measurement is not finite")]
    NonFiniteMeasurement,
    /// A transition names a candidate that does not exist.
    #[error("transition {from} → {to} names a candidate out of 0..{count}")]
    BadTransition {
        /// From.
        from: usize,
        /// To.
        to: usize,
        /// The number of candidates.
        count: usize,
    },
}

#[cfg(test)]
mod tests;
