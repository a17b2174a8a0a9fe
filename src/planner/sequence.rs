//! The high-level search: the CF sequence from the start CF through the via CFs to the goal.
//!
//! A weighted shortest path over the contact state graph (petgraph's A* with a zero
//! heuristic, i.e. Dijkstra). The cost of an arc depends on its direction, through the
//! principal contacts the transition *creates*: under the hybrid controller a new contact is
//! approached in a force-controlled direction (paper §4.3, DESIGN §12 "approach under force
//! control"), and two or three contacts that must be made at the same instant are fragile —
//! the first one that touches stops the motion the others still need. The paper's Table 1
//! sequence changes one principal contact per transition. So
//!
//! `cost(CF_a → CF_b) = 1 + MULTI_CONTACT_PENALTY · max(0, n_new − 1) + POINT_CONTACT_PENALTY · n_point(CF_b)`
//! ` + MULTI_RELEASE_PENALTY · max(0, n_released − 1) + FREE_SPACE_PENALTY · [CF_b = ∅]`
//!
//! where `n_new` counts the PCs of `CF_b` that are neither a PC of `CF_a` nor a relaxation of
//! one (a PC whose features are the same as, or on the boundary of, the features of a PC of
//! `CF_a`: face-face → edge-face → vertex-face, face-face → face-edge → face-vertex, …; see the
//! relaxation lattice in the graph module). A new PC and an upgrade (edge-face → face-face)
//! both count. Relaxing (or removing) any number of PCs at once costs nothing extra: one
//! motion away from the environment releases several contacts safely, and some CFs are only
//! reachable that way.
//!
//! A second term prefers CFs that the hybrid controller can hold: each point contact
//! (vertex-face, face-vertex, edge-edge) of `CF_b` adds [`POINT_CONTACT_PENALTY`]. Pressing on a
//! single point leaves the rotations about it in the twist space, where only the weak pose
//! feedback (eq 32) holds them against the moment of the contact force on the mount, so the
//! object tips onto a neighbouring edge or face; a simulated run of the cube-corner task lost
//! such CFs. They stay usable when no other route exists. Likewise, entering free space costs
//! [`FREE_SPACE_PENALTY`]: a compliant path should stay in contact, where the contact guides
//! the motion, unless the task needs to leave it.
//!
//! Releasing several contacts at once is cheap but not free: each PC of `CF_a` that the
//! transition relaxes or removes beyond the first adds [`MULTI_RELEASE_PENALTY`]. In execution
//! the contacts of one release do not let go at the same instant, so the object passes through
//! intermediate CFs the plan does not name; one change per transition keeps the achieved
//! sequence the planned one (as in the paper's Table 1).

use petgraph::algo::astar;
use petgraph::graph::NodeIndex;
use petgraph::visit::EdgeRef;

use crate::contact::{ContactFormation, PcKind, PrincipalContact};
use crate::graph::ContactStateGraph;
use crate::model::{FeatureId, Polyhedron};

/// Extra cost of each principal contact a transition creates beyond the first: a transition
/// that makes two contacts at once costs as much as five single-contact transitions.
pub const MULTI_CONTACT_PENALTY: f64 = 4.0;

/// Extra cost of each point contact (vertex-face, face-vertex, edge-edge) in the CF a
/// transition enters (module docs).
pub const POINT_CONTACT_PENALTY: f64 = 2.0;

/// Extra cost of each principal contact a transition releases (relaxes or removes) beyond the
/// first (module docs).
pub const MULTI_RELEASE_PENALTY: f64 = 1.5;

/// Extra cost of a transition into free space (the empty CF).
pub const FREE_SPACE_PENALTY: f64 = 2.0;

/// The extra cost of entering free space in a sequence that avoids it
/// ([`cf_sequence`]'s `avoid_free`): more than any path in contact costs.
pub const AVOID_FREE_COST: f64 = 1e9;

/// Whether feature `sub` is `sup` or on its boundary.
fn within(poly: &Polyhedron, sup: FeatureId, sub: FeatureId) -> bool {
    sup == sub || poly.boundary(sup).contains(&sub)
}

/// Whether `pc` is `of` or a relaxation of it (both features equal to or on the boundary of
/// `of`'s).
fn relaxes(
    pc: &PrincipalContact,
    of: &PrincipalContact,
    moving: &Polyhedron,
    fixed: &Polyhedron,
) -> bool {
    within(moving, of.moving(), pc.moving()) && within(fixed, of.fixed(), pc.fixed())
}

/// The number of principal contacts the transition `from → to` creates: PCs of `to` that are
/// neither in `from` nor a relaxation of one of `from`'s.
pub fn new_contacts(
    from: &ContactFormation,
    to: &ContactFormation,
    moving: &Polyhedron,
    fixed: &Polyhedron,
) -> usize {
    to.iter()
        .filter(|pc| !from.iter().any(|q| relaxes(pc, q, moving, fixed)))
        .count()
}

/// The cost of the arc `from → to` (module docs).
pub fn transition_cost(
    from: &ContactFormation,
    to: &ContactFormation,
    moving: &Polyhedron,
    fixed: &Polyhedron,
) -> f64 {
    let n = new_contacts(from, to, moving, fixed);
    let released = from
        .iter()
        .filter(|q| !to.iter().any(|pc| pc == *q))
        .count();
    let points = to
        .iter()
        .filter(|pc| {
            matches!(
                pc.kind(),
                PcKind::VertexFace | PcKind::FaceVertex | PcKind::EdgeEdge
            )
        })
        .count();
    let free = if to.is_empty() {
        FREE_SPACE_PENALTY
    } else {
        0.0
    };
    1.0 + MULTI_CONTACT_PENALTY * n.saturating_sub(1) as f64
        + POINT_CONTACT_PENALTY * points as f64
        + MULTI_RELEASE_PENALTY * released.saturating_sub(1) as f64
        + free
}

/// The cheapest node sequence `start → vias… → goal` under [`transition_cost`], or the index
/// of the leg (0 = start to the first via or the goal) that has no path. With `avoid_free`,
/// entering free space costs [`AVOID_FREE_COST`] more: the sequence stays in contact
/// wherever the graph joins the CFs by contact.
pub fn cf_sequence(
    graph: &ContactStateGraph,
    moving: &Polyhedron,
    fixed: &Polyhedron,
    start: NodeIndex,
    vias: &[NodeIndex],
    goal: NodeIndex,
    avoid_free: bool,
) -> Result<Vec<NodeIndex>, usize> {
    let mut stops = vec![start];
    stops.extend_from_slice(vias);
    stops.push(goal);
    let mut seq = vec![start];
    for (leg, pair) in stops.windows(2).enumerate() {
        let path = cheapest(graph, moving, fixed, pair[0], pair[1], avoid_free).ok_or(leg)?;
        seq.extend_from_slice(&path[1..]);
    }
    Ok(seq)
}

/// Dijkstra (A* with a zero heuristic) from `a` to `b`; for an undirected petgraph graph
/// `edges(n)` reports `n` as each edge's source, so the cost sees the arc's direction.
fn cheapest(
    graph: &ContactStateGraph,
    moving: &Polyhedron,
    fixed: &Polyhedron,
    a: NodeIndex,
    b: NodeIndex,
    avoid_free: bool,
) -> Option<Vec<NodeIndex>> {
    let g = graph.graph();
    let extra = |to: &ContactFormation| {
        if avoid_free && to.is_free() {
            AVOID_FREE_COST
        } else {
            0.0
        }
    };
    astar(
        g,
        a,
        |n| n == b,
        |e| {
            let to = &g[e.target()].cf;
            transition_cost(&g[e.source()].cf, to, moving, fixed) + extra(to)
        },
        |_| 0.0,
    )
    .map(|(_, path)| path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::BUILTIN_MODELS;

    fn model(name: &str) -> Polyhedron {
        let text = BUILTIN_MODELS.iter().find(|(n, _)| *n == name).unwrap().1;
        Polyhedron::from_json_str(text).unwrap()
    }

    fn cf(specs: &[&str], moving: &Polyhedron, fixed: &Polyhedron) -> ContactFormation {
        ContactFormation::parse(&specs.join(", "), moving, fixed).unwrap()
    }

    #[test]
    fn new_contacts_count_additions_and_upgrades_not_relaxations() {
        let (cube, corner) = (model("cube_0.25"), model("corner"));
        let ff = cf(&["face-face(bottom,floor)"], &cube, &corner);
        let ef = cf(&["edge-face(bottom/side_nx,floor)"], &cube, &corner);
        let two = cf(
            &["face-face(bottom,floor)", "face-face(side_nx,wall_x)"],
            &cube,
            &corner,
        );
        // Relaxation: nothing new.
        assert_eq!(new_contacts(&ff, &ef, &cube, &corner), 0);
        assert_eq!(new_contacts(&two, &ef, &cube, &corner), 0);
        // Upgrade: one.
        assert_eq!(new_contacts(&ef, &ff, &cube, &corner), 1);
        // Upgrade and a new contact at once: two, and it costs more than two single steps.
        assert_eq!(new_contacts(&ef, &two, &cube, &corner), 2);
        assert!(transition_cost(&ef, &two, &cube, &corner) > 2.0);
        // Releasing one contact costs one step; releasing two at once costs more, but less
        // than making two at once.
        assert_eq!(transition_cost(&ff, &ef, &cube, &corner), 1.0);
        assert_eq!(
            transition_cost(&two, &ef, &cube, &corner),
            1.0 + MULTI_RELEASE_PENALTY
        );
        const { assert!(MULTI_RELEASE_PENALTY < MULTI_CONTACT_PENALTY) };
        // Point contacts and free space cost extra.
        let vf = cf(
            &["vertex-face(bottom/side_ny/side_nx,floor)"],
            &cube,
            &corner,
        );
        assert_eq!(
            transition_cost(&ef, &vf, &cube, &corner),
            1.0 + POINT_CONTACT_PENALTY
        );
        assert_eq!(
            transition_cost(&ff, &ContactFormation::free(), &cube, &corner),
            1.0 + FREE_SPACE_PENALTY
        );
        assert_eq!(
            new_contacts(&ContactFormation::free(), &two, &cube, &corner),
            2
        );
    }
}
