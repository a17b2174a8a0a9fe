//! The high-level search: the CF sequence from the start CF through the via CFs to the goal.

use std::collections::VecDeque;

use petgraph::graph::NodeIndex;

use crate::graph::ContactStateGraph;

/// The shortest (fewest arcs) node sequence `start → vias… → goal`, or the index of the leg
/// (0 = start to the first via or the goal) that has no path.
pub fn cf_sequence(
    graph: &ContactStateGraph,
    start: NodeIndex,
    vias: &[NodeIndex],
    goal: NodeIndex,
) -> Result<Vec<NodeIndex>, usize> {
    let mut stops = vec![start];
    stops.extend_from_slice(vias);
    stops.push(goal);
    let mut seq = vec![start];
    for (leg, pair) in stops.windows(2).enumerate() {
        let path = shortest(graph, pair[0], pair[1]).ok_or(leg)?;
        seq.extend_from_slice(&path[1..]);
    }
    Ok(seq)
}

/// Breadth-first shortest path in the undirected graph (deterministic: neighbours in index
/// order).
fn shortest(graph: &ContactStateGraph, a: NodeIndex, b: NodeIndex) -> Option<Vec<NodeIndex>> {
    let g = graph.graph();
    let mut prev = vec![None; g.node_count()];
    let mut seen = vec![false; g.node_count()];
    let mut queue = VecDeque::from([a]);
    seen[a.index()] = true;
    while let Some(n) = queue.pop_front() {
        if n == b {
            let mut path = vec![b];
            let mut cur = b;
            while let Some(p) = prev[cur.index()] {
                path.push(p);
                cur = p;
            }
            path.reverse();
            return Some(path);
        }
        let mut next: Vec<NodeIndex> = g.neighbors(n).collect();
        next.sort();
        for m in next {
            if !seen[m.index()] {
                seen[m.index()] = true;
                prev[m.index()] = Some(n);
                queue.push_back(m);
            }
        }
    }
    None
}
