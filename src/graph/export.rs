//! Exports of the contact state graph: JSON and Graphviz DOT.

use std::fmt::Write as _;

use petgraph::visit::EdgeRef;
use serde::Serialize;

use super::ContactStateGraph;
use super::oracle::ContactOracle;
use crate::se3::PoseJson;

/// The guarantee of a generated graph, as the JSON states it.
pub const GUARANTEE: &str = "Every node has a robust witness: a pose Newton-projected onto its CF's \
constraints, classified as exactly that CF, with every feature pair not in the CF clear by at \
least max(100 x the classification tolerance, 1e-4 x the object's size) (witness_margin). Every \
arc has evidence: a motion between robust poses of its two CFs through poses of those two CFs \
only. Each node is expanded from its witness and from robust poses spread over its manifold, \
relaxing up to max_simultaneous_relaxations PCs in one motion; CFs whose witnesses lie farther \
than reach x the object's size from every seed are not explored. Pairs of nodes not yet adjacent, \
one a relaxation of the other, are then searched from the child's poses (closing pass). Unless \
partial, this is the \
relaxation closure of the seeds found by that sampling; completeness is tested against a \
brute-force enumeration on the cube-in-corner scene.";

/// The JSON form of a graph: nodes (id, label, PCs, dims, witness) and arcs (ends, evidence).
#[derive(Debug, Clone, Serialize)]
pub struct GraphJson {
    /// True when a limit stopped generation early.
    pub partial: bool,
    /// What the node and arc sets are guaranteed to be ([`GUARANTEE`]).
    pub guarantee: &'static str,
    /// The nodes in index order.
    pub nodes: Vec<NodeJson>,
    /// The arcs.
    pub arcs: Vec<ArcJson>,
}

/// One node of [`GraphJson`].
#[derive(Debug, Clone, Serialize)]
pub struct NodeJson {
    /// Node index.
    pub id: usize,
    /// The CF with face names where the models give them.
    pub label: String,
    /// The principal contacts, feature ids.
    pub principal_contacts: Vec<crate::contact::PrincipalContact>,
    /// `dim(W)`.
    pub dim_wrench: usize,
    /// `dim(T)`.
    pub dim_twist: usize,
    /// A robust pose of exactly this CF.
    pub witness: PoseJson,
    /// The witness's clearance (m): every feature pair not in the CF is farther apart than
    /// this, every PC touches at least this far inside its features (capped at `0.05 L`).
    pub witness_margin: f64,
}

/// One arc of [`GraphJson`].
#[derive(Debug, Clone, Serialize)]
pub struct ArcJson {
    /// One end.
    pub from: usize,
    /// The other end.
    pub to: usize,
    /// The poses of the evidence motion.
    pub evidence: Vec<PoseJson>,
}

/// The graph as [`GraphJson`].
pub fn to_json(graph: &ContactStateGraph, oracle: &dyn ContactOracle) -> GraphJson {
    let g = graph.graph();
    GraphJson {
        partial: graph.is_partial(),
        guarantee: GUARANTEE,
        nodes: graph
            .nodes()
            .map(|(i, n)| NodeJson {
                id: i.index(),
                label: n.cf.label(oracle.moving(), oracle.fixed()),
                principal_contacts: n.cf.iter().copied().collect(),
                dim_wrench: n.dim_wrench(),
                dim_twist: n.dim_twist,
                witness: PoseJson::from(&n.witness),
                witness_margin: n.witness_margin,
            })
            .collect(),
        arcs: g
            .edge_references()
            .map(|e| ArcJson {
                from: e.source().index(),
                to: e.target().index(),
                evidence: e.weight().evidence.clone(),
            })
            .collect(),
    }
}

/// The graph in Graphviz DOT, one node per CF labelled with its PCs and dim(W)/dim(T).
pub fn to_dot(graph: &ContactStateGraph, oracle: &dyn ContactOracle) -> String {
    let mut s = String::from("graph contact_states {\n  node [shape=box, fontsize=10];\n");
    for (i, n) in graph.nodes() {
        let pcs: Vec<String> =
            n.cf.iter()
                .map(|pc| pc.label(oracle.moving(), oracle.fixed()))
                .collect();
        let body = if pcs.is_empty() {
            "free space".to_string()
        } else {
            pcs.join("\\n")
        };
        let _ = writeln!(
            s,
            "  n{} [label=\"{}\\n{}/{}\"];",
            i.index(),
            body.replace('"', "'"),
            n.dim_wrench(),
            n.dim_twist
        );
    }
    for e in graph.graph().edge_references() {
        let _ = writeln!(s, "  n{} -- n{};", e.source().index(), e.target().index());
    }
    s.push_str("}\n");
    s
}
