//! CF families: the connected pieces of the contact state graph, named for errors that say
//! what to change (issue 13, deliverable 5).

use petgraph::graph::NodeIndex;

use crate::graph::bridge::contact_family;
use crate::graph::{ContactOracle, ContactStateGraph};

/// The most CF labels a family's description lists.
const LISTED: usize = 4;

/// The nodes connected to `from` in `graph` (`from` first, then in index order).
pub fn family(graph: &ContactStateGraph, from: NodeIndex) -> Vec<NodeIndex> {
    let g = graph.graph();
    let mut seen = vec![false; g.node_count()];
    let mut dfs = petgraph::visit::Dfs::new(g, from);
    while let Some(n) = dfs.next(g) {
        seen[n.index()] = true;
    }
    let mut out = vec![from];
    out.extend(g.node_indices().filter(|n| *n != from && seen[n.index()]));
    out
}

/// A family in words: its size and its most constrained CFs (fewest free directions first,
/// at most [`LISTED`] of them), e.g. `3 CFs: {FF(bottom,top)}, {EF(…)}, …`.
pub fn describe(
    oracle: &dyn ContactOracle,
    graph: &ContactStateGraph,
    nodes: &[NodeIndex],
) -> String {
    let g = graph.graph();
    let mut sorted: Vec<NodeIndex> = nodes.to_vec();
    sorted.sort_by_key(|n| (g[*n].dim_twist, n.index()));
    let mut labels: Vec<String> = sorted
        .iter()
        .take(LISTED)
        .map(|n| g[*n].cf.label(oracle.moving(), oracle.fixed()))
        .collect();
    if nodes.len() > LISTED {
        labels.push("…".into());
    }
    format!(
        "{} CF{}: {}",
        nodes.len(),
        if nodes.len() == 1 { "" } else { "s" },
        labels.join(", ")
    )
}

/// A failed free-space transit in words (empty when there was none), for
/// [`PlanError::NoMotionInCf`](super::PlanError::NoMotionInCf).
pub fn transit_words(
    oracle: &dyn ContactOracle,
    miss: Option<super::transit::TransitMiss>,
) -> String {
    let Some(m) = miss else {
        return String::new();
    };
    let face = oracle
        .fixed()
        .faces()
        .get(m.face)
        .and_then(|f| f.name())
        .map_or_else(|| format!("F{}", m.face), str::to_owned);
    let smallest = if m.smallest.0.is_finite() {
        format!(
            "the smallest clearance met along it is {:.3e} m, {:.3e} m from the leg's end",
            m.smallest.0, m.smallest.1
        )
    } else {
        "the local planner refused it before a clearance was measured".into()
    };
    format!(
        "; a lift–carry–lower transit along each of the environment's {} face normals failed \
         (furthest: along the normal of {face}, its {} leg left free space or came closer \
         than the clearance; {smallest}; the leg's ends have a clearance of {:.3e} m and \
         {:.3e} m)",
        m.directions, m.leg, m.end_clearance.0, m.end_clearance.1
    )
}

/// The families (connected by contact, free space taken out: [`contact_family`]) of the first
/// and last CF of a sequence that crosses free space, in words (empty when they are one), for
/// [`PlanError::NoMotionInCf`](super::PlanError::NoMotionInCf).
pub fn free_space_families(
    oracle: &dyn ContactOracle,
    graph: &ContactStateGraph,
    first: NodeIndex,
    last: NodeIndex,
) -> String {
    let g = graph.graph();
    if g[first].cf.is_free() || g[last].cf.is_free() {
        return String::new();
    }
    let a = contact_family(graph, first);
    if a.contains(&last) {
        return String::new();
    }
    let b = contact_family(graph, last);
    let words = |f: &std::collections::BTreeSet<NodeIndex>| {
        describe(oracle, graph, &f.iter().copied().collect::<Vec<_>>())
    };
    format!(
        "; the start's CF family ({}) and the goal's ({}) are joined only through free space, \
         and no contact-making transition between them was found",
        words(&a),
        words(&b)
    )
}
