//! The contact state graph (paper §2.2; Xiao & Ji, IJRR 20(7), 2001).
//!
//! Nodes are feasible contact formations, each with a *witness* pose that the contact model
//! classifies as exactly that CF; arcs join adjacent CFs, each with *evidence*: a short
//! compliant motion from one CF into the other through poses of those two CFs only.
//!
//! Generation ([`generate`]) starts from locally most constrained CFs (seeds: a pose, or a CF
//! by name) and relaxes contact constraints ([`relaxation`]): a face-face contact becomes an
//! edge-face or face-edge contact on a boundary edge, an edge contact a vertex or edge-edge
//! contact, and any contact may be removed — several at once, since one motion can relax more
//! than one PC. A candidate is a node only with a *robust* witness found from the parent
//! ([`witness::robust_witness`]: projected exactly onto its constraints, every feature pair not
//! in the CF clear by `max(100 ε, 1e-4 L)`), and an arc only with evidence between robust poses;
//! each node is expanded from its witness and from robust poses spread over its manifold
//! ([`witness::spread_witnesses`]). Every length is a fraction of the object's size, so the
//! graph is the same in any unit and frame. The graph is stored with petgraph and exported as
//! JSON (with each node's witness margin and the guarantee, [`export::GUARANTEE`]) or DOT
//! ([`export`]).
//!
//! The geometry is behind [`ContactOracle`], implemented by the contact model.

pub mod bridge;
#[cfg(test)]
mod brute_force;
pub mod export;
mod generate;
mod oracle;
pub mod relaxation;
pub mod witness;

pub use generate::{
    CfArc, CfNode, ContactStateGraph, GraphError, GraphOptions, Progress, Seed, generate,
};
pub use oracle::ContactOracle;
#[cfg(test)]
mod tests;
