//! [`plan`]: the whole compliant path through the named CFs.

use std::time::{Duration, Instant};

use petgraph::graph::NodeIndex;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use super::families::{describe, family};
use super::manifold::{EndDirections, InCfFailure, Stop, WithinCf, plan_in_cf, shortcut};
use super::options::PlannerOptions;
pub use super::plan_error::PlanError;
use super::sequence::cf_sequence;
use super::transition::{Leg, approach_pose, local_transition, pose_miss};
use crate::contact::ContactFormation;
use crate::graph::{ContactOracle, ContactStateGraph};
use crate::se3::{Pose, PoseJson, pose_distance};

/// Two poses closer than this times the object's size (translation + size · rotation) are
/// the same pose of the path.
pub const SAME_POSE_RELATIVE: f64 = 1e-10;

/// Progress of [`plan`]: reported once the CF sequence is known (`done = 0`) and after the
/// motion within each CF of it is planned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PlanProgress {
    /// CFs of the sequence whose motion is planned.
    pub done: usize,
    /// CFs in the sequence.
    pub total: usize,
}

/// The §6.2 robustness bound of a transition: the distance between the last pose of the less
/// constrained CF and the first pose of the more constrained one.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TransitionBound {
    /// Index in the CF sequence of the CF left.
    pub from: usize,
    /// Index in the CF sequence of the CF entered.
    pub to: usize,
    /// Translational distance (m).
    pub translation: f64,
    /// Rotational distance (rad).
    pub rotation: f64,
}

/// A planned compliant path: poses `X_1..X_n`, the CF of each, the CF sequence.
#[derive(Debug, Clone, PartialEq)]
pub struct CompliantPath {
    /// The CF sequence, in path order (consecutive CFs are adjacent in the graph).
    pub sequence: Vec<ContactFormation>,
    /// The graph node of each CF of `sequence`.
    pub nodes: Vec<NodeIndex>,
    /// The poses.
    pub poses: Vec<Pose>,
    /// For each pose, the index of its CF in `sequence`.
    pub cf_of_pose: Vec<usize>,
    /// The robustness bound of every transition into a more constrained CF.
    pub bounds: Vec<TransitionBound>,
}

impl CompliantPath {
    /// The poses as JSON.
    pub fn poses_json(&self) -> Vec<PoseJson> {
        self.poses.iter().map(PoseJson::from).collect()
    }
}

/// What [`plan`] is asked for: the CFs to pass through and, optionally, the poses to start
/// and end at (all in the task frame, the fixed model's frame).
#[derive(Debug, Clone, Copy)]
pub struct PlanRequest<'a> {
    /// The CF the path starts in.
    pub start: &'a ContactFormation,
    /// CFs to pass through, in order.
    pub vias: &'a [ContactFormation],
    /// The CF the path ends in.
    pub goal: &'a ContactFormation,
    /// The first pose (checked to be in `start`); else the start CF's clearest robust pose
    /// ([`plan`]).
    pub start_pose: Option<&'a Pose>,
    /// The last pose (checked to be in `goal`); else the first pose reached in the goal CF.
    pub goal_pose: Option<&'a Pose>,
}

/// Plans a compliant path from `request.start` through `request.vias` (in order) to
/// `request.goal` over `graph`.
///
/// The CF sequence comes from [`cf_sequence`] (cheapest under the one-new-contact-at-a-time
/// transition cost). **Contact first:** when that sequence crosses free space but the graph
/// also joins the CFs by contact (e.g. through the contact-making transitions of
/// [`crate::graph::bridge`]), the cheapest sequence that stays in contact is planned first,
/// as a person threads a narrow passage guided by its walls; the cheapest sequence is planned
/// only if that fails within its sample and step counts (running out of time there is
/// [`PlanError::OutOfTime`], so the choice never depends on the clock). The path starts at
/// `start_pose` (checked to be in `start`) or else at the start CF's robust pose with the
/// largest clearance of the features not in contact (the node's witness and
/// [`START_CANDIDATES`] seeded spread poses; a later one replaces an earlier one only with
/// 10 % more clearance), and ends at `goal_pose` if given, else at the first pose reached in
/// the goal CF. Transitions between consecutive CFs are made near the current pose where possible
/// (`local_transition`: a projection onto the new contact, or a relaxing step of
/// `options.release_step`), else they follow the adjacency evidence of the graph's arc;
/// motions within a CF come from [`plan_in_cf`] and are then shortened by [`shortcut`]
/// (`options.shortcut_iterations`). A transition into a more constrained CF is entered from
/// a pose `options.approach_gap` away from the first pose of the new CF (§6.2: the
/// geometric uncertainty the execution tolerates is that distance; DESIGN §12: the new contact
/// is approached under force control, so the gap should be a few millimetres).
///
/// `progress` hears a [`PlanProgress`] once the sequence is known and after each CF's motion.
/// The whole call keeps to `options.time_budget_s` ([`PlanError::OutOfTime`]).
pub fn plan(
    oracle: &dyn ContactOracle,
    graph: &ContactStateGraph,
    request: &PlanRequest<'_>,
    options: &PlannerOptions,
    progress: &mut dyn FnMut(PlanProgress),
) -> Result<CompliantPath, PlanError> {
    let PlanRequest {
        start,
        vias,
        goal,
        start_pose,
        goal_pose,
    } = *request;
    if !options.steps.is_valid() {
        return Err(PlanError::InvalidSteps {
            translation: options.steps.translation,
            rotation: options.steps.rotation,
        });
    }
    // A budget beyond what the clock can represent is no budget.
    let now = Instant::now();
    let stop = Stop {
        deadline: now
            .checked_add(options.time_budget())
            .unwrap_or_else(|| now + Duration::from_secs(1 << 32)),
        cancel: options.cancel.clone(),
    };
    let label = |cf: &ContactFormation| cf.label(oracle.moving(), oracle.fixed());
    let lookup = |role: String, cf: &ContactFormation| {
        graph.node(cf).ok_or_else(|| PlanError::NotInGraph {
            role,
            cf: label(cf),
        })
    };
    let s = lookup("start".into(), start)?;
    let via_nodes = vias
        .iter()
        .enumerate()
        .map(|(i, v)| lookup(format!("via {}", i + 1), v))
        .collect::<Result<Vec<_>, _>>()?;
    let g_node = lookup("goal".into(), goal)?;
    let unreachable = |leg: usize| {
        let stops: Vec<&ContactFormation> = std::iter::once(start)
            .chain(vias.iter())
            .chain(std::iter::once(goal))
            .collect();
        let (a, b) = (
            graph.node(stops[leg]).unwrap_or(s),
            graph.node(stops[leg + 1]).unwrap_or(g_node),
        );
        PlanError::Unreachable {
            from: label(stops[leg]),
            to: label(stops[leg + 1]),
            from_family: describe(oracle, graph, &family(graph, a)),
            to_family: describe(oracle, graph, &family(graph, b)),
        }
    };
    let (m, f) = (oracle.moving(), oracle.fixed());
    let nodes = cf_sequence(graph, m, f, s, &via_nodes, g_node, false).map_err(unreachable)?;
    let g = graph.graph();
    let check_pose = |role: &'static str, x: &Pose, cf: &ContactFormation| {
        let found = oracle.classify(x);
        if found.as_ref() == Some(cf) {
            Ok(())
        } else {
            let (miss_m, miss_rad, failing) = pose_miss(oracle, x, cf, found.as_ref());
            Err(PlanError::PoseNotInCf {
                role,
                found: found
                    .as_ref()
                    .map_or("a penetrating or degenerate pose".into(), &label),
                cf: label(cf),
                miss_m,
                miss_rad,
                failing,
            })
        }
    };
    let first = match start_pose {
        Some(x) => {
            check_pose("start", x, start)?;
            *x
        }
        None => clearest_witness(oracle, graph, s, options.seed),
    };
    if let Some(x) = goal_pose {
        check_pose("goal", x, goal)?;
    }
    // The contact path first (what people do: the contacts guide the motion through a
    // narrow passage); the cheapest sequence (which may cross free space) if the contact path
    // is not found. Its limits are counts (PRM samples, steps), never the clock, so which of
    // the two is planned does not depend on the machine's load: running out of time in the
    // contact path is an error, not a reason to try the other.
    let crosses_free = |seq: &[NodeIndex]| seq.iter().any(|&n| g[n].cf.is_free());
    if crosses_free(&nodes)
        && !start.is_free()
        && !goal.is_free()
        && let Ok(contact) = cf_sequence(graph, m, f, s, &via_nodes, g_node, true)
        && !crosses_free(&contact)
    {
        match follow(
            oracle, graph, &contact, first, goal_pose, options, &stop, progress,
        ) {
            Ok(path) => return Ok(path),
            Err(e @ (PlanError::Cancelled | PlanError::OutOfTime { .. })) => return Err(e),
            Err(_) => {}
        }
    }
    follow(
        oracle, graph, &nodes, first, goal_pose, options, &stop, progress,
    )
}

/// The start CF's robust pose with the largest clearance of the features not in contact
/// ([`witness_margin`](crate::graph::witness::witness_margin)): among the node's witness and
/// up to [`START_CANDIDATES`] robust poses spread over its manifold (seeded by `seed`), the
/// first whose margin exceeds every earlier one's by 10 %.
fn clearest_witness(
    oracle: &dyn ContactOracle,
    graph: &ContactStateGraph,
    n: NodeIndex,
    seed: u64,
) -> Pose {
    use crate::graph::witness::{spread_witnesses, witness_margin};
    let node = &graph.graph()[n];
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(2);
    // The witness's margin measured here, not the one stored with the node: a graph whose
    // poses were mapped into another frame or unit keeps the stored value in the old unit.
    let mut best = (
        witness_margin(oracle, &node.cf, &node.witness),
        node.witness,
    );
    for x in spread_witnesses(
        oracle,
        &node.cf,
        &node.witness,
        &mut rng,
        START_CANDIDATES,
        0.3,
        &[node.witness],
        oracle.length(),
    ) {
        let margin = witness_margin(oracle, &node.cf, &x);
        // A clear gain only (margins are found to 3 %), so that the choice is the same in
        // every frame.
        if margin > 1.1 * best.0 {
            best = (margin, x);
        }
    }
    best.1
}

/// Robust poses spread over the start CF besides its witness, among which the default start
/// pose is the clearest ([`clearest_witness`]).
pub const START_CANDIDATES: usize = 8;

/// The path along the CF sequence `nodes` from `first` (a pose of its first CF), ending at
/// `goal_pose` if given (else the first pose reached in the last CF), within `stop`.
#[allow(clippy::too_many_arguments)]
fn follow(
    oracle: &dyn ContactOracle,
    graph: &ContactStateGraph,
    nodes: &[NodeIndex],
    first: Pose,
    goal_pose: Option<&Pose>,
    options: &PlannerOptions,
    stop: &Stop,
    progress: &mut dyn FnMut(PlanProgress),
) -> Result<CompliantPath, PlanError> {
    let label = |cf: &ContactFormation| cf.label(oracle.moving(), oracle.fixed());
    let g = graph.graph();
    let sequence: Vec<ContactFormation> = nodes.iter().map(|&n| g[n].cf.clone()).collect();
    let total = sequence.len();
    progress(PlanProgress { done: 0, total });
    let mut current = first;
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    // A separate stream for shortcutting, so turning it off leaves the PRM's samples alone.
    let mut shortcut_rng = ChaCha8Rng::seed_from_u64(options.seed);
    shortcut_rng.set_stream(1);
    let out_of_time = |j: usize| PlanError::OutOfTime {
        budget_s: options.time_budget().as_secs_f64(),
        cf: label(&sequence[j]),
        done: j,
        total,
    };
    let in_cf = |j: usize, e: InCfFailure| match e {
        InCfFailure::Deadline => out_of_time(j),
        InCfFailure::Cancelled => PlanError::Cancelled,
        InCfFailure::Exhausted {
            gap,
            roadmap,
            rejected,
            transit,
        } => PlanError::NoMotionInCf {
            transit: super::families::transit_words(oracle, transit).into(),
            families: if sequence[j].is_free() {
                super::families::free_space_families(
                    oracle,
                    graph,
                    nodes[0],
                    nodes[nodes.len() - 1],
                )
                .into()
            } else {
                Box::default()
            },
            cf: label(&sequence[j]),
            leg: format!(
                "from {} to {}",
                if j == 0 {
                    "the start pose".to_string()
                } else {
                    format!("the transition from {}", label(&sequence[j - 1]))
                },
                if j + 1 < total {
                    format!("the transition into {}", label(&sequence[j + 1]))
                } else {
                    "the goal pose".to_string()
                }
            ),
            samples: options.prm_samples,
            gap,
            roadmap,
            rejected,
        },
        InCfFailure::Constraints => PlanError::BadConstraints {
            cf: label(&sequence[j]),
        },
    };
    let mut poses = vec![current];
    let mut cf_of_pose = vec![0];
    // The departure direction at `current`: continuing the transition that entered the CF.
    let mut leave: Option<crate::se3::Vector6> = None;
    let mut motion_within = |j: usize,
                             from: &Pose,
                             to: &Pose,
                             ends: &EndDirections,
                             rng: &mut ChaCha8Rng,
                             shortcut_rng: &mut ChaCha8Rng|
     -> Result<Vec<Pose>, PlanError> {
        if let Some(why) = stop.reached() {
            return Err(in_cf(j, why));
        }
        let within_cf = WithinCf {
            oracle,
            cf: &sequence[j],
            limits: &options.steps,
            stop,
        };
        let within = plan_in_cf(&within_cf, from, to, ends, options.prm_samples, rng)
            .map_err(|e| in_cf(j, e))?;
        let mut with_start = vec![*from];
        with_start.extend(within);
        let short = shortcut(
            &within_cf,
            with_start,
            options.shortcut_iterations,
            shortcut_rng,
        );
        progress(PlanProgress { done: j + 1, total });
        Ok(short[1..].to_vec())
    };
    for j in 0..nodes.len() - 1 {
        let (a, b) = (nodes[j], nodes[j + 1]);
        let edge = g.find_edge(a, b).ok_or_else(|| PlanError::NoTransition {
            from: label(&sequence[j]),
            to: label(&sequence[j + 1]),
        })?;
        // Orient the evidence from CF_j to CF_{j+1}.
        let mut evidence: Vec<Pose> = g[edge]
            .evidence
            .iter()
            .filter_map(|p| p.to_pose().ok())
            .collect();
        if evidence.is_empty() {
            return Err(PlanError::NoTransition {
                from: label(&sequence[j]),
                to: label(&sequence[j + 1]),
            });
        }
        if oracle.classify(&evidence[0]).as_ref() != Some(&sequence[j]) {
            evidence.reverse();
        }
        // `k`: the first evidence pose in CF_{j+1}.
        let k = evidence
            .iter()
            .position(|x| oracle.classify(x).as_ref() == Some(&sequence[j + 1]))
            .unwrap_or(evidence.len())
            .max(1);
        let more_constrained = g[b].dim_twist < g[a].dim_twist;
        let mut transition: Vec<Pose> = evidence.clone();
        let leg = Leg {
            oracle,
            cfs: (&sequence[j], &sequence[j + 1]),
            options,
            stop,
        };
        if let Some(local) = local_transition(&leg, &current, &evidence, k, more_constrained) {
            transition = local;
        } else if more_constrained
            && k < evidence.len()
            && let Some(x) = approach_pose(oracle, &sequence[j], &evidence, k, options)
        {
            transition = std::iter::once(x)
                .chain(evidence[k..].iter().copied())
                .collect();
        }
        let entry = transition[0];
        let retreat = transition
            .get(1)
            .and_then(|next| EndDirections::twist(next, &entry));
        let ends = EndDirections { leave, retreat };
        let within = motion_within(j, &current, &entry, &ends, &mut rng, &mut shortcut_rng)?;
        for x in within {
            // A repeat of the last pose (the motion to an entry already reached) is dropped;
            // "the same" to a relative tolerance, as the rotation angle of two equal poses
            // is not exactly zero in every frame.
            let (dp, dr) = pose_distance(&x, poses.last().unwrap());
            if dp + oracle.length() * dr > SAME_POSE_RELATIVE * oracle.length() {
                poses.push(x);
                cf_of_pose.push(j);
            }
        }
        for x in &transition[1..] {
            let class = if oracle.classify(x).as_ref() == Some(&sequence[j]) {
                j
            } else {
                j + 1
            };
            poses.push(*x);
            cf_of_pose.push(class);
        }
        current = *transition.last().unwrap();
        leave = (transition.len() >= 2)
            .then(|| EndDirections::twist(&transition[transition.len() - 2], &current))
            .flatten();
    }
    let last = sequence.len() - 1;
    if let Some(goal_x) = goal_pose {
        let ends = EndDirections {
            leave,
            retreat: None,
        };
        let within = motion_within(last, &current, goal_x, &ends, &mut rng, &mut shortcut_rng)?;
        for x in within {
            poses.push(x);
            cf_of_pose.push(last);
        }
    } else {
        progress(PlanProgress { done: total, total });
    }

    let mut bounds = Vec::new();
    for i in 1..poses.len() {
        let (ja, jb) = (cf_of_pose[i - 1], cf_of_pose[i]);
        if ja != jb && g[nodes[jb]].dim_twist < g[nodes[ja]].dim_twist {
            let (translation, rotation) = pose_distance(&poses[i - 1], &poses[i]);
            bounds.push(TransitionBound {
                from: ja,
                to: jb,
                translation,
                rotation,
            });
        }
    }
    Ok(CompliantPath {
        sequence,
        nodes: nodes.to_vec(),
        poses,
        cf_of_pose,
        bounds,
    })
}
