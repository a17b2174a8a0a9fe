//! [`plan`]: the whole compliant path through the named CFs.

use std::time::{Duration, Instant};

use petgraph::graph::NodeIndex;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use super::manifold::{StepLimits, plan_in_cf};
use super::sequence::cf_sequence;
use crate::contact::ContactFormation;
use crate::graph::{ContactOracle, ContactStateGraph};
use crate::se3::{Pose, PoseJson, pose_distance};

/// Tuning of [`plan`].
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerOptions {
    /// Δtrans and Δrot.
    pub steps: StepLimits,
    /// Seed of every random choice.
    pub seed: u64,
    /// Time budget for the whole plan.
    pub time_budget: Duration,
    /// Samples of the PRM within one CF when the straight connection fails.
    pub prm_samples: usize,
}

impl Default for PlannerOptions {
    fn default() -> Self {
        Self {
            steps: StepLimits::default(),
            seed: 0,
            time_budget: Duration::from_secs(30),
            prm_samples: 200,
        }
    }
}

/// Why no path was planned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// A CF the user named is not a node of the contact state graph.
    #[error(
        "{role} contact formation {cf} is not in the contact state graph (infeasible, or not \
         reachable by relaxation from the graph's seeds)"
    )]
    NotInGraph {
        /// "start", "via 2", "goal".
        role: String,
        /// The CF's label.
        cf: String,
    },
    /// Two consecutive named CFs are not connected in the graph.
    #[error("no sequence of adjacent contact formations leads from {from} to {to}")]
    Unreachable {
        /// Label of the CF the leg starts at.
        from: String,
        /// Label of the CF it should reach.
        to: String,
    },
    /// The start or goal pose is not in its CF.
    #[error("the {role} pose is classified as {found}, not as the {role} contact formation {cf}")]
    PoseNotInCf {
        /// "start" or "goal".
        role: &'static str,
        /// What the pose is.
        found: String,
        /// What it should be.
        cf: String,
    },
    /// The graph has no evidence for a transition (should not happen for generated graphs).
    #[error("no transition motion from {from} to {to} in the graph")]
    NoTransition {
        /// From.
        from: String,
        /// To.
        to: String,
    },
    /// No compliant motion within a CF was found in the budget.
    #[error(
        "no compliant motion found within contact formation {cf} in the time budget; raise \
         the budget or the PRM sample count"
    )]
    NoMotionInCf {
        /// The CF's label.
        cf: String,
    },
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

/// Plans a compliant path from `start` through `vias` (in order) to `goal` over `graph`.
///
/// Starts at `start_pose` (checked to be in `start`) or the start CF's witness; ends at
/// `goal_pose` if given, else at the first pose reached in the goal CF. Transitions between
/// consecutive CFs follow the adjacency evidence of the graph's arcs; motions within a CF come
/// from [`plan_in_cf`].
#[allow(clippy::too_many_arguments)]
pub fn plan(
    oracle: &dyn ContactOracle,
    graph: &ContactStateGraph,
    start: &ContactFormation,
    vias: &[ContactFormation],
    goal: &ContactFormation,
    start_pose: Option<&Pose>,
    goal_pose: Option<&Pose>,
    options: &PlannerOptions,
) -> Result<CompliantPath, PlanError> {
    let deadline = Instant::now() + options.time_budget;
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
    let nodes = cf_sequence(graph, s, &via_nodes, g_node).map_err(|leg| {
        let stops: Vec<&ContactFormation> = std::iter::once(start)
            .chain(vias.iter())
            .chain(std::iter::once(goal))
            .collect();
        PlanError::Unreachable {
            from: label(stops[leg]),
            to: label(stops[leg + 1]),
        }
    })?;
    let g = graph.graph();
    let sequence: Vec<ContactFormation> = nodes.iter().map(|&n| g[n].cf.clone()).collect();

    let check_pose = |role: &'static str, x: &Pose, cf: &ContactFormation| {
        let found = oracle.classify(x);
        if found.as_ref() == Some(cf) {
            Ok(())
        } else {
            Err(PlanError::PoseNotInCf {
                role,
                found: found.map_or("a penetrating or degenerate pose".into(), |f| label(&f)),
                cf: label(cf),
            })
        }
    };
    let mut current = match start_pose {
        Some(x) => {
            check_pose("start", x, start)?;
            *x
        }
        None => g[s].witness,
    };
    if let Some(x) = goal_pose {
        check_pose("goal", x, goal)?;
    }

    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    let mut poses = vec![current];
    let mut cf_of_pose = vec![0];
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
        if oracle.classify(&evidence[0]).as_ref() != Some(&sequence[j]) {
            evidence.reverse();
        }
        let entry = evidence[0];
        let within = plan_in_cf(
            oracle,
            &sequence[j],
            &current,
            &entry,
            &options.steps,
            options.prm_samples,
            &mut rng,
            deadline,
        )
        .ok_or_else(|| PlanError::NoMotionInCf {
            cf: label(&sequence[j]),
        })?;
        for x in within {
            if pose_distance(&x, poses.last().unwrap()) != (0.0, 0.0) {
                poses.push(x);
                cf_of_pose.push(j);
            }
        }
        for x in &evidence[1..] {
            let class = if oracle.classify(x).as_ref() == Some(&sequence[j]) {
                j
            } else {
                j + 1
            };
            poses.push(*x);
            cf_of_pose.push(class);
        }
        current = *evidence.last().unwrap();
    }
    if let Some(goal_x) = goal_pose {
        let last = sequence.len() - 1;
        let within = plan_in_cf(
            oracle,
            goal,
            &current,
            goal_x,
            &options.steps,
            options.prm_samples,
            &mut rng,
            deadline,
        )
        .ok_or_else(|| PlanError::NoMotionInCf { cf: label(goal) })?;
        for x in within {
            poses.push(x);
            cf_of_pose.push(last);
        }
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
        nodes,
        poses,
        cf_of_pose,
        bounds,
    })
}
