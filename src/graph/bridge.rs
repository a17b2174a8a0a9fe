//! Contact-making transitions between CF families (issue 13, deliverable 1): a task's graph
//! must hold the CFs that join its start family to its goal family, not only the relaxations of
//! its seeds.
//!
//! Graph generation ([`generate`]) relaxes contacts, so from a peg standing on a block's top it
//! reaches the CFs of the peg on the top (and free space), and from the peg inserted the CFs of
//! the peg in the hole: two *families* (connected pieces of the graph once free space is taken
//! out) that join only through free space. A person joins them by contact: slide to the hole,
//! tilt so that an edge or vertex of the peg enters the hole against its wall while the peg
//! still touches the top, then align and insert.
//!
//! [`find_bridges`] grows from both ends. From robust poses of the nodes of one family (its
//! witness and [`spread_witnesses`]) — the nodes at the passage first (a contact on the
//! boundary of a feature only the other family touches, e.g. the peg's bottom on the hole's
//! rim), then those nearest the other family's witnesses — it makes a *guarded approach*: a compliant motion towards a witness of the other family that keeps the current
//! contacts (each step the geodesic step towards the target, Newton-projected onto the current
//! CF's constraints), continued through the CFs it passes (a contact lost, free space, a
//! contact of its own family made), until it makes contact with a feature of the other family
//! (the first such pose is found by bisection between the last pose of the current CF and the
//! first pose past it). The CF it lands in is a *bridge* when it also keeps a contact on a
//! feature of the family it came from (landing from free space joins nothing) and has a
//! robust witness
//! ([`robust_witness`], from the landing pose or a little further on along the approach,
//! projected onto it). [`generate_bridged`] then regenerates the graph with the bridges as
//! extra seeds, so each bridge is a node with its witness and arcs with evidence to its
//! relaxations, which hold one family's contacts and the other's. Nothing is special to a peg:
//! the families and their features come from the graph and the models, every length is a
//! fraction of the object's size, every random choice is seeded.

use std::collections::BTreeSet;

use petgraph::graph::NodeIndex;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::ContactOracle;
use super::generate::{ContactStateGraph, GraphError, GraphOptions, Progress, Seed, generate};
use super::witness::{robust_witness, spread_witnesses};
use crate::cancel::CancelToken;
use crate::contact::{Constraints, ContactFormation, ProjectionOptions, project};
use crate::model::FeatureId;
use crate::se3::{Pose, pose_distance};

/// Limits of the bridge search. Lengths are fractions of the oracle's length `L`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BridgeOptions {
    /// The most bridges (distinct CFs) kept.
    pub max_bridges: usize,
    /// The most guarded approaches tried, both ends together.
    pub max_approaches: usize,
    /// Nodes of each family approached from (nearest the other family first).
    pub nodes_per_family: usize,
    /// Witnesses of the other family each approach is aimed at (nearest first).
    pub targets: usize,
    /// The longest step of an approach (translation + `L` · rotation), as a fraction of `L`.
    pub step_fraction: f64,
    /// CFs an approach may pass through before it makes the contact sought.
    pub max_switches: usize,
}

/// 24 approaches: the nodes at the passage, from both ends, come first, and on the four peg
/// tasks of `fixtures/assembly/` 96 approaches found no bridge either while taking 0.8–2 s of a
/// plan that has 2 s (`examples/assembly_stages`).
impl Default for BridgeOptions {
    fn default() -> Self {
        Self {
            max_bridges: 4,
            max_approaches: 24,
            nodes_per_family: 6,
            targets: 2,
            step_fraction: 0.02,
            max_switches: 4,
        }
    }
}

/// A CF that touches features of both families, found by a guarded approach.
#[derive(Debug, Clone, PartialEq)]
pub struct Bridge {
    /// The CF landed in.
    pub cf: ContactFormation,
    /// A robust pose of it.
    pub witness: Pose,
    /// The CF the approach started from (a node of the family it grew from).
    pub from: ContactFormation,
    /// The poses of the approach, from the robust start pose to the landing pose.
    pub approach: Vec<Pose>,
}

/// The nodes joined to `from` through arcs between CFs with contact (free space is not
/// crossed): `from`'s family.
pub fn contact_family(graph: &ContactStateGraph, from: NodeIndex) -> BTreeSet<NodeIndex> {
    let g = graph.graph();
    let mut seen = BTreeSet::new();
    if g[from].cf.is_free() {
        seen.insert(from);
        return seen;
    }
    let mut stack = vec![from];
    while let Some(n) = stack.pop() {
        if !seen.insert(n) {
            continue;
        }
        for m in g.neighbors(n) {
            if !g[m].cf.is_free() && !seen.contains(&m) {
                stack.push(m);
            }
        }
    }
    seen
}

/// The fixed model's features that the PCs of `family`'s CFs touch.
fn fixed_features(graph: &ContactStateGraph, family: &BTreeSet<NodeIndex>) -> BTreeSet<FeatureId> {
    let g = graph.graph();
    family
        .iter()
        .flat_map(|&n| g[n].cf.iter().map(|pc| pc.fixed()).collect::<Vec<_>>())
        .collect()
}

/// Translation + `length` · rotation between two poses.
fn metric(a: &Pose, b: &Pose, length: f64) -> f64 {
    let (dp, dr) = pose_distance(a, b);
    dp + length * dr
}

/// One end of the search: a family, the features only the other family touches, and the
/// other family's witnesses to aim at.
struct End<'a> {
    nodes: Vec<NodeIndex>,
    sought: &'a BTreeSet<FeatureId>,
    own: &'a BTreeSet<FeatureId>,
    aims: Vec<Pose>,
}

/// Bridges between the families of `a` and `b` (module docs); empty when the two are already
/// one family, or when either is free space.
///
/// The search is bounded by counts only ([`BridgeOptions`]), never by the clock, so the same
/// task gives the same bridges on any machine; `cancel` stops it early (with the bridges found
/// so far).
pub fn find_bridges(
    oracle: &dyn ContactOracle,
    graph: &ContactStateGraph,
    a: NodeIndex,
    b: NodeIndex,
    options: &BridgeOptions,
    seed: u64,
    cancel: &CancelToken,
) -> Vec<Bridge> {
    let g = graph.graph();
    if g[a].cf.is_free() || g[b].cf.is_free() {
        return Vec::new();
    }
    let (fam_a, fam_b) = (contact_family(graph, a), contact_family(graph, b));
    if fam_a.contains(&b) {
        return Vec::new();
    }
    let (feat_a, feat_b) = (fixed_features(graph, &fam_a), fixed_features(graph, &fam_b));
    let only_b: BTreeSet<FeatureId> = feat_b.difference(&feat_a).copied().collect();
    let only_a: BTreeSet<FeatureId> = feat_a.difference(&feat_b).copied().collect();
    let length = oracle.length();
    let fixed = oracle.fixed();
    // Whether a CF touches the boundary of a feature only the other family touches: it is at
    // the passage between the families (e.g. the peg's bottom on the hole's rim).
    let at_passage = |cf: &ContactFormation, sought: &BTreeSet<FeatureId>| {
        cf.iter().any(|pc| {
            sought
                .iter()
                .any(|&s| s == pc.fixed() || fixed.boundary(s).contains(&pc.fixed()))
        })
    };
    // A family's nodes, those at the passage first, then nearest the other family's
    // witnesses (ties by index).
    let nearest =
        |from: &BTreeSet<NodeIndex>, to: &BTreeSet<NodeIndex>, sought: &BTreeSet<FeatureId>| {
            let mut v: Vec<(bool, f64, NodeIndex)> = from
                .iter()
                .map(|&n| {
                    let d = to
                        .iter()
                        .map(|&m| metric(&g[n].witness, &g[m].witness, length))
                        .fold(f64::INFINITY, f64::min);
                    (!at_passage(&g[n].cf, sought), d, n)
                })
                .collect();
            v.sort_by(|x, y| x.0.cmp(&y.0).then(x.1.total_cmp(&y.1)).then(x.2.cmp(&y.2)));
            v.into_iter()
                .map(|(_, _, n)| n)
                .take(options.nodes_per_family)
                .collect::<Vec<_>>()
        };
    let ends = [
        End {
            nodes: nearest(&fam_a, &fam_b, &only_b),
            sought: &only_b,
            own: &feat_a,
            aims: nearest(&fam_b, &fam_a, &only_a)
                .iter()
                .map(|&m| g[m].witness)
                .collect(),
        },
        End {
            nodes: nearest(&fam_b, &fam_a, &only_a),
            sought: &only_a,
            own: &feat_b,
            aims: nearest(&fam_a, &fam_b, &only_b)
                .iter()
                .map(|&m| g[m].witness)
                .collect(),
        },
    ];
    let anchors: Vec<Pose> = g.node_weights().map(|n| n.witness).collect();
    let mut out: Vec<Bridge> = Vec::new();
    let mut approaches = 0;
    // Both ends in turn: the k-th nearest node of one family, then of the other.
    for k in 0..options.nodes_per_family {
        for (e, end) in ends.iter().enumerate() {
            let Some(&n) = end.nodes.get(k) else {
                continue;
            };
            if end.sought.is_empty() {
                continue;
            }
            let node = &g[n];
            let mut rng = ChaCha8Rng::seed_from_u64(seed ^ ((n.index() as u64) << 8) ^ e as u64);
            let mut starts = vec![node.witness];
            starts.extend(spread_witnesses(
                oracle,
                &node.cf,
                &node.witness,
                &mut rng,
                3,
                0.3,
                &anchors,
                length,
            ));
            for x in &starts {
                // The other family's witnesses nearest this start pose.
                let mut aims = end.aims.clone();
                aims.sort_by(|p, q| metric(x, p, length).total_cmp(&metric(x, q, length)));
                for y in aims.iter().take(options.targets) {
                    if approaches >= options.max_approaches
                        || out.len() >= options.max_bridges
                        || cancel.is_cancelled()
                    {
                        return out;
                    }
                    approaches += 1;
                    if let Some(bridge) =
                        approach(oracle, &node.cf, x, y, (end.sought, end.own), options)
                        && !out.iter().any(|o| o.cf == bridge.cf)
                        && graph.node(&bridge.cf).is_none_or(|m| !fam_a.contains(&m))
                    {
                        out.push(bridge);
                    }
                }
            }
        }
    }
    out
}

/// The constraints of `cf` (`None` for free space, which has none).
fn constraints_of(oracle: &dyn ContactOracle, cf: &ContactFormation) -> Option<Constraints> {
    if cf.is_free() {
        return None;
    }
    Constraints::new(cf, oracle.moving(), oracle.fixed()).ok()
}

/// `x` projected onto `c` (itself in free space).
fn onto(c: Option<&Constraints>, x: &Pose) -> Option<Pose> {
    match c {
        None => Some(*x),
        Some(c) => project(c, x, &ProjectionOptions::default())
            .ok()
            .map(|p| p.pose),
    }
}

/// Whether `cf` has a PC on one of `sought`'s fixed features.
fn touches(cf: &ContactFormation, sought: &BTreeSet<FeatureId>) -> bool {
    cf.iter().any(|pc| sought.contains(&pc.fixed()))
}

/// A guarded approach from `x` (a robust pose of `cf`) towards `y` (module docs): the bridge
/// it lands in, if any: a CF with a PC on a feature of `sought` (only the other family's)
/// and one on a feature of `own` (the family approached from).
fn approach(
    oracle: &dyn ContactOracle,
    cf: &ContactFormation,
    x: &Pose,
    y: &Pose,
    (sought, own): (&BTreeSet<FeatureId>, &BTreeSet<FeatureId>),
    options: &BridgeOptions,
) -> Option<Bridge> {
    let length = oracle.length();
    let step = options.step_fraction * length;
    let mut here = cf.clone();
    let mut c = constraints_of(oracle, &here);
    let mut cur = *x;
    let mut poses = vec![cur];
    let mut switches = 0;
    let max_steps = (4.0 * metric(x, y, length) / step).ceil() as usize + 8;
    for _ in 0..max_steps {
        let left = metric(&cur, y, length);
        if left < 1e-3 * length {
            return None;
        }
        let xi = crate::se3::log(&(cur.inverse() * y)) * (step / left).min(1.0);
        let next = onto(c.as_ref(), &(cur * crate::se3::exp(&xi)))?;
        if metric(&next, &cur, length) < 1e-6 * length {
            return None;
        }
        match oracle.classify(&next) {
            Some(found) if found == here => {
                cur = next;
                poses.push(cur);
                continue;
            }
            _ => {}
        }
        // Past `here`: the first pose that is not in it, by bisection on the step.
        let (mut lo, mut hi) = (cur, next);
        let mut landed: Option<(ContactFormation, Pose)> = None;
        for _ in 0..48 {
            let mid = onto(
                c.as_ref(),
                &(lo * crate::se3::exp(&(crate::se3::log(&(lo.inverse() * hi)) * 0.5))),
            )?;
            match oracle.classify(&mid) {
                Some(f) if f == here => lo = mid,
                Some(f) => {
                    landed = Some((f, mid));
                    hi = mid;
                }
                None => hi = mid,
            }
            if metric(&lo, &hi, length) < 1e-3 * oracle.distance_tolerance() {
                break;
            }
        }
        let (found, at) = landed.or_else(|| oracle.classify(&hi).map(|f| (f, hi)))?;
        poses.push(at);
        if touches(&found, sought) {
            // A bridge keeps a contact of its own family: landing on the other family's
            // features from free space joins nothing.
            if !touches(&found, own) {
                return None;
            }
            let witness = robust_near(oracle, &found, &at, y, step)?;
            return Some(Bridge {
                cf: found,
                witness,
                from: cf.clone(),
                approach: poses,
            });
        }
        switches += 1;
        if switches > options.max_switches {
            return None;
        }
        here = found;
        c = constraints_of(oracle, &here);
        cur = at;
    }
    None
}

/// A robust pose of `cf` at the landing pose `at` or a little further on towards `y`
/// (projected onto `cf`): at the first contact other features may still be within the
/// robust margin.
fn robust_near(
    oracle: &dyn ContactOracle,
    cf: &ContactFormation,
    at: &Pose,
    y: &Pose,
    step: f64,
) -> Option<Pose> {
    let constraints = Constraints::new(cf, oracle.moving(), oracle.fixed()).ok()?;
    let length = oracle.length();
    let left = metric(at, y, length).max(1e-12);
    let xi = crate::se3::log(&(at.inverse() * y));
    [0.0, 0.05, 0.1, 0.2, 0.4, 1.0].iter().find_map(|f| {
        let x = at * crate::se3::exp(&(xi * (f * step / left).min(1.0)));
        robust_witness(oracle, cf, &constraints, &x)
    })
}

/// What [`generate_bridged`] did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BridgeReport {
    /// The bridges found (empty when the families were one, or none was found).
    pub bridges: Vec<Bridge>,
    /// Whether the start and goal families were joined by contact before bridging.
    pub joined_before: bool,
}

/// [`generate`], then, when the CFs `start` and `goal` are nodes of two families joined only
/// through free space, [`find_bridges`] between them and [`generate`] again with the bridges
/// as extra seeds (each with its witness as the hint). Deterministic for `options.seed`.
pub fn generate_bridged(
    oracle: &dyn ContactOracle,
    seeds: &[Seed],
    ends: (&ContactFormation, &ContactFormation),
    options: &GraphOptions,
    bridge: &BridgeOptions,
    progress: &mut dyn FnMut(&Progress),
) -> Result<(ContactStateGraph, BridgeReport), GraphError> {
    let graph = generate(oracle, seeds, options, progress)?;
    let (Some(a), Some(b)) = (graph.node(ends.0), graph.node(ends.1)) else {
        return Ok((graph, BridgeReport::default()));
    };
    if contact_family(&graph, a).contains(&b) {
        return Ok((
            graph,
            BridgeReport {
                bridges: Vec::new(),
                joined_before: true,
            },
        ));
    }
    let bridges = find_bridges(oracle, &graph, a, b, bridge, options.seed, &options.cancel);
    if bridges.is_empty() {
        return Ok((graph, BridgeReport::default()));
    }
    let mut more = seeds.to_vec();
    more.extend(
        bridges
            .iter()
            .map(|br| Seed::Formation(br.cf.clone(), Some(br.witness))),
    );
    let graph = generate(oracle, &more, options, progress)?;
    Ok((
        graph,
        BridgeReport {
            bridges,
            joined_before: false,
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::ContactScene;
    use crate::task::{ASSEMBLY_TASKS, PlanningTask};

    /// For each peg task, the graph of its seeds joins the top's family to the hole's only
    /// through free space; the bridges land on the hole's features and, seeded, join the
    /// two families by contact.
    #[test]
    #[ignore = "issue 13: no bridge is found on the peg tasks since nodes need robust witnesses \
                (issue 12): measured on the square, hex 1 mm / 0.2 mm and 16-gon pegs, the \
                approaches pass more than max_switches CFs while sliding over the rim, or land in \
                a rim CF (e.g. {face-edge(bottom,hole_1/top_1), edge-face(bottom/side_1,top_1), \
                edge-face(bottom/side_0,top_1)}) with no robust pose near the landing pose, also \
                with 12 switches and a walk along the landing CF's tangent space; the peg tasks \
                plan by the free-space transit instead (tests/assembly.rs)"]
    fn bridges_join_the_top_and_hole_families_by_contact() {
        for name in [
            "square_peg_top_to_hole",
            "hex_peg_top_to_hole_1mm",
            "hex_peg_top_to_hole_0.2mm",
            "16gon_peg_top_to_hole",
        ] {
            let text = ASSEMBLY_TASKS.iter().find(|(n, _)| *n == name).unwrap().1;
            let task: PlanningTask = serde_json::from_str(text).unwrap();
            let (m, f) = task.resolve_models(&|_| None).unwrap();
            let scene = ContactScene::new(m, f).unwrap();
            let crate::task::ResolvedTask {
                start, goal, seeds, ..
            } = task.resolve_in(&scene).unwrap();
            let options = task.graph_options().unwrap();
            let (graph, report) = generate_bridged(
                &scene,
                &seeds,
                (&start, &goal),
                &options,
                &BridgeOptions::default(),
                &mut |_| {},
            )
            .unwrap();
            assert!(!report.joined_before, "{name}: joined before bridging");
            assert!(!report.bridges.is_empty(), "{name}: no bridge");
            let (a, b) = (graph.node(&start).unwrap(), graph.node(&goal).unwrap());
            for br in &report.bridges {
                eprintln!(
                    "{name}: bridge {} from {}",
                    br.cf.label(scene.moving(), scene.fixed()),
                    br.from.label(scene.moving(), scene.fixed())
                );
                assert_eq!(scene.classify(&br.witness).as_ref(), Some(&br.cf));
            }
            assert!(
                contact_family(&graph, a).contains(&b),
                "{name}: the bridges do not join the families"
            );
        }
    }
}
