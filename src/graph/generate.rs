//! [`generate`]: the contact state graph by relaxation from locally most constrained CFs.

use std::collections::{BTreeMap, VecDeque};
use std::time::{Duration, Instant};

use petgraph::graph::{NodeIndex, UnGraph};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use super::ContactOracle;
use super::relaxation::{RelaxationOptions, candidates, is_relaxation_of, is_relaxation_with};
use super::witness::{
    RelaxFrom, SearchOptions, Transition, arc_from_child, find_witness, relax_into,
    spread_witnesses, witness_margin,
};
use crate::cancel::CancelToken;
use crate::contact::{Constraints, ContactFormation, ElementaryContact};
use crate::se3::Pose;

/// Where generation starts: a locally most constrained CF, given by a pose or by name.
#[derive(Debug, Clone, PartialEq)]
pub enum Seed {
    /// A pose; its CF is what the oracle classifies it as.
    Pose(Pose),
    /// A CF, with an optional pose near it to start the witness search from.
    Formation(ContactFormation, Option<Pose>),
}

/// Limits and tuning of [`generate`], and a planning task's `graph` settings: one type, its
/// defaults written once ([`GraphOptions::default`]). The JSON form carries `seed`,
/// `max_nodes`, `max_duration_s` and `max_simultaneous_relaxations` (each may be left out;
/// unknown fields are refused); the other fields keep their defaults there.
///
/// The time limit stays the number of seconds the task gave
/// ([`max_duration_s`](Self::max_duration_s)), so that a value no [`Duration`] holds is still
/// read and then refused where the task is checked, naming its setting.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GraphOptions {
    /// Seed of every random choice (same seed, same graph).
    pub seed: u64,
    /// Stop (and mark the graph partial) at this many nodes.
    pub max_nodes: usize,
    /// Stop (and mark the graph partial) after this long (s); see
    /// [`max_duration`](Self::max_duration).
    pub max_duration_s: f64,
    /// The largest number of PCs relaxed by one motion.
    pub max_simultaneous_relaxations: usize,
    /// Keep the free-space CF (no contact) as a node. Not part of the JSON form.
    #[serde(skip)]
    pub include_free_space: bool,
    /// Witness search tuning. Not part of the JSON form.
    #[serde(skip)]
    pub search: SearchOptions,
    /// The region explored, as a fraction of the oracle's length `L`: every witness (and every
    /// pose a node is expanded from) has its translation within `reach · L` of a seed's. Not
    /// part of the JSON form.
    #[serde(skip)]
    pub reach: f64,
    /// Starting poses tried for a seed CF given without a usable pose. Not part of the JSON
    /// form.
    #[serde(skip)]
    pub seed_tries: usize,
    /// Checked before every seed and every relaxation candidate: once cancelled, generation
    /// stops with [`GraphError::Cancelled`]. Not part of the JSON form.
    #[serde(skip)]
    pub cancel: CancelToken,
}

impl Default for GraphOptions {
    fn default() -> Self {
        Self {
            seed: 0,
            max_nodes: 5000,
            max_duration_s: 60.0,
            max_simultaneous_relaxations: 3,
            include_free_space: true,
            search: SearchOptions::default(),
            reach: 1.0,
            seed_tries: 64,
            cancel: CancelToken::default(),
        }
    }
}

impl GraphOptions {
    /// The time limit as a [`Duration`], saturating: negative or NaN is no time at all,
    /// beyond what a [`Duration`] holds is [`Duration::MAX`] (no limit). A task refuses the
    /// latter before generation ([`Duration::try_from_secs_f64`]).
    pub fn max_duration(&self) -> Duration {
        Duration::try_from_secs_f64(self.max_duration_s.max(0.0)).unwrap_or(Duration::MAX)
    }
}

/// Why no graph could be generated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GraphError {
    /// The generation was cancelled through [`GraphOptions::cancel`].
    #[error("the contact state graph generation was cancelled")]
    Cancelled,
    /// No seeds were given.
    #[error("graph generation needs at least one seed (a pose or a contact formation)")]
    NoSeeds,
    /// A seed pose penetrates or is in a degenerate contact.
    #[error(
        "seed {index}: the pose is not in any valid contact formation (the bodies penetrate or \
         touch in a degenerate way); give a CF-compliant pose"
    )]
    SeedPoseInvalid {
        /// Index of the seed.
        index: usize,
    },
    /// No pose could be found for a seed CF.
    #[error(
        "seed {index}: no pose found for contact formation {cf}; it may be infeasible, or give a \
         pose near it"
    )]
    SeedInfeasible {
        /// Index of the seed.
        index: usize,
        /// The CF (display form).
        cf: String,
    },
}

/// A node: a feasible CF with its witness.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CfNode {
    /// The contact formation.
    pub cf: ContactFormation,
    /// A robust pose of `cf` ([`super::witness::robust_witness`]): classified as exactly `cf`,
    /// every other feature pair clear by at least [`witness_margin`](Self::witness_margin).
    #[serde(with = "crate::se3::pose_serde")]
    pub witness: Pose,
    /// The clearance of the witness (m, [`super::witness::witness_margin`]): the largest
    /// distance tolerance at which it still touches as exactly `cf` (capped at `0.05 L`).
    pub witness_margin: f64,
    /// `dim(T) = 6 − rank` of the constraint Jacobian at the witness.
    pub dim_twist: usize,
}

impl CfNode {
    /// `dim(W) = 6 − dim(T)`.
    pub fn dim_wrench(&self) -> usize {
        6 - self.dim_twist
    }
}

/// An arc: evidence that the two CFs are adjacent.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CfArc {
    /// The poses of a compliant motion between the two witnesses' CFs, in the direction it
    /// was found (from the node with the smaller index when generated by relaxation).
    pub evidence: Vec<crate::se3::PoseJson>,
}

/// Progress of a running generation, for callbacks.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Progress {
    /// Nodes so far.
    pub nodes: usize,
    /// Arcs so far.
    pub arcs: usize,
    /// Nodes whose relaxations are not yet explored.
    pub queued: usize,
    /// Seconds since the start.
    pub elapsed_s: f64,
}

/// The contact state graph (paper §2.2): nodes are feasible CFs, arcs adjacency.
#[derive(Debug, Clone)]
pub struct ContactStateGraph {
    graph: UnGraph<CfNode, CfArc>,
    index: BTreeMap<ContactFormation, NodeIndex>,
    partial: bool,
    elapsed: Duration,
}

impl ContactStateGraph {
    /// The petgraph graph.
    pub fn graph(&self) -> &UnGraph<CfNode, CfArc> {
        &self.graph
    }

    /// The node of `cf`, if it is in the graph.
    pub fn node(&self, cf: &ContactFormation) -> Option<NodeIndex> {
        self.index.get(cf).copied()
    }

    /// True when generation stopped at a limit before exploring every node.
    pub fn is_partial(&self) -> bool {
        self.partial
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.graph.node_count()
    }

    /// Number of arcs.
    pub fn arc_count(&self) -> usize {
        self.graph.edge_count()
    }

    /// How long generation took.
    pub fn elapsed(&self) -> Duration {
        self.elapsed
    }

    /// The nodes in index order.
    pub fn nodes(&self) -> impl Iterator<Item = (NodeIndex, &CfNode)> {
        self.graph.node_indices().map(move |i| (i, &self.graph[i]))
    }
}

/// Generates the contact state graph reachable from `seeds` by relaxing contact constraints.
///
/// **What the graph is complete for.** Starting from the seeds' CFs, each node is expanded
/// from its witness and from up to [`SearchOptions::spread_witnesses`] robust poses spread over
/// its manifold (seeded moves along its free twist directions, each pushed as far as it stays
/// robust, within [`GraphOptions::reach`] of a seed). From each such pose every candidate
/// relaxation — up to `max_simultaneous_relaxations` PCs relaxed at once, per the lattice of
/// [`super::relaxation`], whose features touch at that pose — is searched (systematic
/// directions at three step lengths, then seeded random ones). A CF becomes a node only with a
/// robust witness ([`super::witness::robust_witness`]), an arc only with evidence: a motion
/// from a robust pose of the parent to a robust pose of the child through poses of those two
/// CFs only. CFs met on the way that are relaxations of the node are added with their evidence
/// too; a motion that makes a new contact is not followed. A closing pass then searches every
/// pair of nodes not yet adjacent, one a relaxation of the other, from the child's expansion
/// poses (projected onto the parent's constraints, [`arc_from_child`]). So the graph is the relaxation
/// closure of the seeds as far as this sampling reaches it; on the cube in the corner it is
/// exactly the closure of a brute-force enumeration (tested). CFs not reachable from the seeds
/// by relaxation (e.g. contacts on the far side of the environment) are not generated — give
/// more seeds for them. Deterministic for a given `options.seed`; every length is a fraction
/// of the oracle's length, so the graph does not depend on the unit or the frame.
pub fn generate(
    oracle: &dyn ContactOracle,
    seeds: &[Seed],
    options: &GraphOptions,
    progress: &mut dyn FnMut(&Progress),
) -> Result<ContactStateGraph, GraphError> {
    let max_duration = options.max_duration();
    let started = Instant::now();
    if seeds.is_empty() {
        return Err(GraphError::NoSeeds);
    }
    let mut g = ContactStateGraph {
        graph: UnGraph::default(),
        index: BTreeMap::new(),
        partial: false,
        elapsed: Duration::ZERO,
    };
    let mut queue = VecDeque::new();
    // A seed CF without a findable pose is skipped (it may still be reached by relaxation from
    // another seed); generation fails only when no seed gives a node.
    let mut first_error = None;
    for (index, seed) in seeds.iter().enumerate() {
        if options.cancel.is_cancelled() {
            return Err(GraphError::Cancelled);
        }
        let mut rng = ChaCha8Rng::seed_from_u64(mix(options.seed, index as u64, u64::MAX));
        let found = match seed {
            // A seed pose's CF; the witness is a robust pose of it (the seed itself when it is
            // one, else one found from it).
            Seed::Pose(x) => oracle
                .classify(x)
                .ok_or(GraphError::SeedPoseInvalid { index })
                .and_then(|cf| {
                    find_witness(oracle, &cf, Some(x), &mut rng, options.seed_tries)
                        .map(|w| (cf.clone(), w))
                        .ok_or_else(|| GraphError::SeedInfeasible {
                            index,
                            cf: cf.label(oracle.moving(), oracle.fixed()),
                        })
                }),
            Seed::Formation(cf, hint) => {
                find_witness(oracle, cf, hint.as_ref(), &mut rng, options.seed_tries)
                    .map(|w| (cf.clone(), w))
                    .ok_or_else(|| GraphError::SeedInfeasible {
                        index,
                        cf: cf.label(oracle.moving(), oracle.fixed()),
                    })
            }
        };
        match found {
            Ok((cf, witness)) => {
                if let (n, true) = add_node(&mut g, oracle, cf, witness) {
                    queue.push_back(n);
                }
            }
            Err(e) => {
                first_error.get_or_insert(e);
            }
        }
    }
    if g.graph.node_count() == 0 {
        return Err(first_error.unwrap_or(GraphError::NoSeeds));
    }

    let mut report = |g: &ContactStateGraph, queued: usize| {
        progress(&Progress {
            nodes: g.graph.node_count(),
            arcs: g.graph.edge_count(),
            queued,
            elapsed_s: started.elapsed().as_secs_f64(),
        })
    };
    report(&g, queue.len());

    let anchors: Vec<Pose> = g.graph.node_weights().map(|n| n.witness).collect();
    let reach = options.reach * oracle.length();
    // The poses each node was expanded from (by node index), for the closing pass.
    let mut expanded: Vec<Vec<Pose>> = Vec::new();
    'explore: while let Some(n) = queue.pop_front() {
        let (cf, root) = (g.graph[n].cf.clone(), g.graph[n].witness);
        // The node is expanded from its witness and from robust poses spread over its manifold.
        let mut rng = ChaCha8Rng::seed_from_u64(mix(options.seed, n.index() as u64, u64::MAX - 1));
        let mut starts = vec![root];
        starts.extend(spread_witnesses(
            oracle,
            &cf,
            &root,
            &mut rng,
            options.search.spread_witnesses,
            options.search.spread_fraction,
            &anchors,
            reach,
        ));
        if expanded.len() <= n.index() {
            expanded.resize(n.index() + 1, Vec::new());
        }
        expanded[n.index()].clone_from(&starts);
        for (j, witness) in starts.iter().enumerate() {
            let witness = *witness;
            let by_pc = oracle.elementary_contacts(&cf, &witness);
            let list = candidates(
                &cf,
                oracle,
                &witness,
                by_pc.as_deref(),
                options.max_simultaneous_relaxations,
            );
            let ecs: Vec<ElementaryContact> = by_pc
                .iter()
                .flatten()
                .flat_map(|(_, list)| list.iter().copied())
                .collect();
            for (k, target) in list.iter().enumerate() {
                if options.cancel.is_cancelled() {
                    return Err(GraphError::Cancelled);
                }
                if g.graph.node_count() >= options.max_nodes || started.elapsed() >= max_duration {
                    g.partial = true;
                    break 'explore;
                }
                if target.is_free() && !options.include_free_space {
                    continue;
                }
                // A CF already adjacent to the node needs nothing more; any other candidate
                // (a node already or not) gets the full search, so that an arc is not missed
                // only because its child was found first from elsewhere.
                let known = g.index.get(target).copied();
                if known.is_some_and(|m| g.graph.contains_edge(n, m)) {
                    continue;
                }
                let search = options.search;
                let mut rng = ChaCha8Rng::seed_from_u64(mix(
                    options.seed,
                    n.index() as u64,
                    ((j as u64) << 32) | k as u64,
                ));
                let mut others: Vec<Transition> = Vec::new();
                let from = RelaxFrom {
                    cf: &cf,
                    pose: &witness,
                    ecs: &ecs,
                };
                let found = relax_into(
                    oracle,
                    from,
                    target,
                    &mut rng,
                    &search,
                    &|c| g.index.get(c).is_some_and(|&m| g.graph.contains_edge(n, m)),
                    &mut others,
                );
                for t in found.into_iter().chain(others) {
                    if t.cf.is_free() && !options.include_free_space {
                        continue;
                    }
                    // Only relaxations of the node are its children (a motion that makes a
                    // new contact on the way is not a relaxation).
                    if &t.cf != target
                        && !is_relaxation_of(
                            &t.cf,
                            &cf,
                            oracle.moving(),
                            oracle.fixed(),
                            options.max_simultaneous_relaxations,
                        )
                    {
                        continue;
                    }
                    let outside = !anchors.iter().any(|a| {
                        (t.witness.translation.vector - a.translation.vector).norm() <= reach
                    });
                    if outside && !g.index.contains_key(&t.cf) {
                        continue;
                    }
                    let (m, new) = add_node(&mut g, oracle, t.cf.clone(), t.witness);
                    if new {
                        queue.push_back(m);
                    }
                    if !g.graph.contains_edge(n, m) {
                        g.graph.add_edge(
                            n,
                            m,
                            CfArc {
                                evidence: t
                                    .evidence
                                    .iter()
                                    .map(crate::se3::PoseJson::from)
                                    .collect(),
                            },
                        );
                    }
                }
            }
        }
        report(&g, queue.len());
    }
    if !g.partial {
        close_arcs(&mut g, oracle, options, &expanded, started)?;
    }
    g.elapsed = started.elapsed();
    report(&g, queue.len());
    Ok(g)
}

/// The closing pass: for every pair of nodes not yet adjacent whose second is a relaxation of
/// the first (at most `max_simultaneous_relaxations` PCs changed), the arc is searched from the
/// child's side ([`arc_from_child`]) from each pose the child was expanded from, within the
/// longest relaxation step (× 1.25) of the parent's manifold. A relaxing motion that the
/// forward search missed from the parent's poses (a thin region of the parent's manifold next
/// to other contacts) is found this way when the child's robust poses lie near the parent.
fn close_arcs(
    g: &mut ContactStateGraph,
    oracle: &dyn ContactOracle,
    options: &GraphOptions,
    expanded: &[Vec<Pose>],
    started: Instant,
) -> Result<(), GraphError> {
    let (moving, fixed) = (oracle.moving(), oracle.fixed());
    let longest = options
        .search
        .step_fractions
        .iter()
        .fold(0.0, |a: f64, &b| a.max(b));
    let max_length = 1.25 * longest * oracle.length();
    let nodes: Vec<NodeIndex> = g.graph.node_indices().collect();
    for &n in &nodes {
        let parent = g.graph[n].cf.clone();
        let relax = RelaxationOptions::new(&parent, moving, fixed);
        for &m in &nodes {
            if m == n || g.graph.contains_edge(n, m) {
                continue;
            }
            let child = &g.graph[m].cf;
            if (child.is_free() && !options.include_free_space)
                || !is_relaxation_with(child, &relax, options.max_simultaneous_relaxations)
            {
                continue;
            }
            if options.cancel.is_cancelled() {
                return Err(GraphError::Cancelled);
            }
            if started.elapsed() >= options.max_duration() {
                g.partial = true;
                return Ok(());
            }
            let child = child.clone();
            let poses = expanded.get(m.index()).map_or(&[][..], |p| p.as_slice());
            let found = poses.iter().find_map(|x| {
                arc_from_child(
                    oracle,
                    &parent,
                    &child,
                    x,
                    max_length,
                    options.search.evidence_steps,
                )
            });
            if let Some(evidence) = found {
                g.graph.add_edge(
                    n,
                    m,
                    CfArc {
                        evidence: evidence.iter().map(crate::se3::PoseJson::from).collect(),
                    },
                );
            }
        }
    }
    Ok(())
}

/// Adds `cf` with `witness` unless it is already a node; returns its index and whether it is
/// new.
fn add_node(
    g: &mut ContactStateGraph,
    oracle: &dyn ContactOracle,
    cf: ContactFormation,
    witness: Pose,
) -> (NodeIndex, bool) {
    if let Some(&n) = g.index.get(&cf) {
        return (n, false);
    }
    let dim_twist = Constraints::new(&cf, oracle.moving(), oracle.fixed())
        .and_then(|c| c.manifold_dimension(&witness))
        .unwrap_or(6);
    let witness_margin = witness_margin(oracle, &cf, &witness);
    let n = g.graph.add_node(CfNode {
        cf: cf.clone(),
        witness,
        witness_margin,
        dim_twist,
    });
    g.index.insert(cf, n);
    (n, true)
}

/// A deterministic 64-bit mix of the generation seed and two indices (SplitMix64 finaliser).
fn mix(seed: u64, a: u64, b: u64) -> u64 {
    let mut z =
        seed ^ a.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ b.wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl ContactStateGraph {
    /// The same graph with every witness and every evidence pose mapped by `f` (CFs, arcs
    /// and dimensions unchanged). For a map that is a rigid transform of the environment, or
    /// a rescaling of the whole scene, this is the graph of the transformed scene: the
    /// planner's covariance tests use it (issue 13). Added by the planner (assembly13).
    pub fn map_poses(&self, f: &dyn Fn(&Pose) -> Pose) -> Self {
        let mut out = self.clone();
        for node in out.graph.node_weights_mut() {
            node.witness = f(&node.witness);
        }
        for arc in out.graph.edge_weights_mut() {
            for p in &mut arc.evidence {
                if let Ok(x) = p.to_pose() {
                    *p = crate::se3::PoseJson::from(&f(&x));
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod options_tests {
    use super::GraphOptions;

    /// The JSON form: the four settings at their defaults; the others are not part of it.
    #[test]
    fn the_json_form_is_the_four_settings() {
        assert_eq!(
            serde_json::to_value(GraphOptions::default()).unwrap(),
            serde_json::json!({
                "seed": 0, "max_nodes": 5000, "max_duration_s": 60.0,
                "max_simultaneous_relaxations": 3,
            })
        );
        let parsed: GraphOptions = serde_json::from_str(r#"{"max_nodes": 9}"#).unwrap();
        assert_eq!((parsed.max_nodes, parsed.seed_tries), (9, 64));
        assert!(serde_json::from_str::<GraphOptions>(r#"{"seed_tries": 1}"#).is_err());
        let unbounded = GraphOptions {
            max_duration_s: 1e300,
            ..GraphOptions::default()
        };
        assert_eq!(unbounded.max_duration(), std::time::Duration::MAX);
    }
}
