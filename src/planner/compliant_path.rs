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
    /// The first pose (checked to be in `start`); else the start CF's witness.
    pub start_pose: Option<&'a Pose>,
    /// The last pose (checked to be in `goal`); else the first pose reached in the goal CF.
    pub goal_pose: Option<&'a Pose>,
}

/// Plans a compliant path from `request.start` through `request.vias` (in order) to
/// `request.goal` over `graph`.
///
/// The CF sequence comes from [`cf_sequence`] (cheapest under the one-new-contact-at-a-time
/// transition cost). The path starts at `start_pose` (checked to be in `start`) or the start
/// CF's witness and ends at `goal_pose` if given, else at the first pose reached in the goal
/// CF. Transitions between consecutive CFs are made near the current pose where possible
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
    let nodes = cf_sequence(
        graph,
        oracle.moving(),
        oracle.fixed(),
        s,
        &via_nodes,
        g_node,
    )
    .map_err(|leg| {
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
    })?;
    let g = graph.graph();
    let sequence: Vec<ContactFormation> = nodes.iter().map(|&n| g[n].cf.clone()).collect();
    let total = sequence.len();
    progress(PlanProgress { done: 0, total });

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
            transit: super::families::transit_words(oracle, transit),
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
            stop: &stop,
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
            stop: &stop,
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
        nodes,
        poses,
        cf_of_pose,
        bounds,
    })
}

/// How far `x` is from `cf` (translation, rotation to its Newton projection onto the CF's
/// equations; NaN when that does not converge) and which contact fails, in words
/// ([`PlanError::PoseNotInCf`]); `found` is the CF `x` is classified as, if any.
fn pose_miss(
    oracle: &dyn ContactOracle,
    x: &Pose,
    cf: &ContactFormation,
    found: Option<&ContactFormation>,
) -> (f64, f64, String) {
    use crate::contact::{Constraints, ProjectionOptions, project};
    let (moving, fixed) = (oracle.moving(), oracle.fixed());
    let Ok(constraints) = Constraints::new(cf, moving, fixed) else {
        return (
            f64::NAN,
            f64::NAN,
            "the contact formation's equations cannot be built".into(),
        );
    };
    let (miss_m, miss_rad) = project(&constraints, x, &ProjectionOptions::default())
        .map_or((f64::NAN, f64::NAN), |p| pose_distance(x, &p.pose));
    // The PC whose rows the pose misses most.
    let worst = constraints.residual(x).ok().and_then(|r| {
        cf.iter()
            .filter_map(|pc| {
                let rows = constraints.rows_of(pc)?;
                let off = rows.map(|i| r[i].abs()).fold(0.0, f64::max);
                Some((off, pc))
            })
            .max_by(|a, b| a.0.total_cmp(&b.0))
    });
    let tolerance = 1e-6 * oracle.length();
    let failing = match (worst, found) {
        (Some((off, pc)), _) if off > tolerance => {
            format!("contact {} is off by {off:.3e} m", pc.label(moving, fixed))
        }
        (_, Some(f)) => {
            let extra: Vec<String> = f
                .iter()
                .filter(|pc| !cf.contains(pc))
                .map(|pc| pc.label(moving, fixed))
                .collect();
            let missing: Vec<String> = cf
                .iter()
                .filter(|pc| !f.contains(pc))
                .map(|pc| pc.label(moving, fixed))
                .collect();
            match (extra.is_empty(), missing.is_empty()) {
                (false, _) => format!("the pose also makes contact {}", extra.join(", ")),
                (true, false) => format!(
                    "contact {} holds its equations but not within both features (its \
                     contact lies outside a face or past an edge's end)",
                    missing.join(", ")
                ),
                (true, true) => "the classification differs".into(),
            }
        }
        (_, None) => "the object penetrates the environment or touches it degenerately \
                      (vertex-vertex, vertex-edge)"
            .into(),
    };
    (miss_m, miss_rad, failing)
}

/// One transition of [`plan`]'s CF sequence: from CF_j (`cfs.0`) to CF_{j+1} (`cfs.1`), with
/// the geometry, the settings and when to stop. The parameter object of [`local_transition`].
struct Leg<'a> {
    oracle: &'a dyn ContactOracle,
    cfs: (&'a ContactFormation, &'a ContactFormation),
    options: &'a PlannerOptions,
    stop: &'a Stop,
}

/// A transition from CF_j (`leg.cfs.0`) to CF_{j+1} (`leg.cfs.1`) made near `current` instead of at
/// the graph's evidence (which sits wherever graph generation found the arc, often far from
/// where the path is, so the motion within CF_j would cross it witness to witness):
///
/// * into a more constrained CF: `current` projected onto CF_{j+1}'s constraints (the new
///   contact made by the shortest motion), entered from the pose `options.approach_gap`
///   from it on the line back through `current` (halved down to `current` itself when that
///   pose is not in CF_j), which `current` must reach by a straight compliant motion;
/// * into a less constrained CF: the evidence's relaxing step `evidence[k−1] → evidence[k]`
///   (body frame) applied at `current`, scaled up to `options.release_step` (halved down to the
///   evidence's own step), projected onto CF_{j+1}; else a [`separating_step`].
///
/// Each pose is checked to classify as its CF and the steps to keep to the limits; `None`
/// when no candidate passes (the caller then uses the evidence).
fn local_transition(
    leg: &Leg<'_>,
    current: &Pose,
    evidence: &[Pose],
    k: usize,
    more_constrained: bool,
) -> Option<Vec<Pose>> {
    use crate::contact::{Constraints, ProjectionOptions, project};
    let Leg {
        oracle,
        cfs: (here, next),
        options,
        stop,
    } = *leg;
    let (moving, fixed) = (oracle.moving(), oracle.fixed());
    let next_c = Constraints::new(next, moving, fixed).ok()?;
    let proj = ProjectionOptions::default();
    let in_cf = |x: &Pose, cf: &ContactFormation| oracle.classify(x).as_ref() == Some(cf);
    if more_constrained {
        let y = project(&next_c, current, &proj).ok()?.pose;
        if !in_cf(&y, next) {
            return None;
        }
        let length = oracle.length();
        let (dp, dr) = pose_distance(&y, current);
        let unit = dp + length * dr;
        if unit <= 0.0 {
            return None;
        }
        let here_c = Constraints::new(here, moving, fixed).ok()?;
        let dir = crate::se3::log(&(y.inverse() * current));
        // s > 1 continues past `current`, away from the contact, when it is nearer than the
        // gap; then halve towards `current` (s = 1), or below it when the gap is shorter.
        let first = options.approach_gap / unit;
        let mut tries = vec![first];
        let mut s = first;
        for _ in 0..3 {
            s *= 0.5;
            if first > 1.0 && s <= 1.0 {
                break;
            }
            tries.push(s);
        }
        if first > 1.0 {
            tries.push(1.0);
        }
        tries.into_iter().find_map(|s| {
            let x = if s == 1.0 {
                *current
            } else {
                project(&here_c, &(y * crate::se3::exp(&(dir * s))), &proj)
                    .ok()?
                    .pose
            };
            (in_cf(&x, here)
                && options.steps.admits(&x, &y)
                && super::manifold::connect(
                    &WithinCf {
                        oracle,
                        cf: here,
                        limits: &options.steps,
                        stop,
                    },
                    &here_c,
                    current,
                    &x,
                )
                .is_some())
            .then(|| vec![x, y])
        })
    } else {
        if k == 0 || k >= evidence.len() {
            return None;
        }
        let delta = crate::se3::log(&(evidence[k - 1].inverse() * evidence[k]));
        // Aim for a release of `release_step` (a step that barely clears the contact may not
        // release it under the mount's compliance, DESIGN §12), then smaller.
        let (dp, dr) = pose_distance(&evidence[k - 1], &evidence[k]);
        let unit = dp + oracle.length() * dr;
        let first = if unit > 0.0 {
            (options.release_step / unit).max(1.0)
        } else {
            1.0
        };
        let from_evidence = [first, first / 2.0, first / 4.0, 1.0]
            .into_iter()
            .filter(|&s| s >= 1.0)
            .find_map(|s| {
                let raw = current * crate::se3::exp(&(delta * s));
                let y = project(&next_c, &raw, &proj).ok()?.pose;
                (in_cf(&y, next) && options.steps.admits(current, &y)).then(|| vec![*current, y])
            });
        from_evidence.or_else(|| separating_step(oracle, here, next, current, options))
    }
}

/// A relaxing step from `current` (in `here`) into the less constrained `next`: the
/// least-squares motion `δ = J⁺ e` (J: the constraint Jacobian of `here`, `[δp; δθ]` as
/// in [`crate::contact::perturb`]) that keeps the rows of PCs `here` and `next` share at first
/// order and moves the rows of the released PCs by `e = ±1` (the residual is a signed
/// distance, positive when separated, for all kinds but edge-edge, hence both signs),
/// scaled to `options.release_step` (and a third and a tenth of it), projected onto `next`.
fn separating_step(
    oracle: &dyn ContactOracle,
    here: &ContactFormation,
    next: &ContactFormation,
    current: &Pose,
    options: &PlannerOptions,
) -> Option<Vec<Pose>> {
    use crate::contact::{Constraints, ProjectionOptions, perturb, project};
    let (moving, fixed) = (oracle.moving(), oracle.fixed());
    let here_c = Constraints::new(here, moving, fixed).ok()?;
    let next_c = Constraints::new(next, moving, fixed).ok()?;
    let jac = here_c.jacobian(current).ok()?;
    let mut e = nalgebra::DVector::zeros(here_c.len());
    for pc in here.iter().filter(|pc| !next.contains(pc)) {
        for r in here_c.rows_of(pc)? {
            e[r] = 1.0;
        }
    }
    // Least squares in the scaled metric (rotation as an arc at the object's size), so that
    // the step does not depend on the unit of length.
    let length = oracle.length();
    let mut scaled = jac.clone();
    for c in 3..6 {
        scaled.column_mut(c).scale_mut(1.0 / length);
    }
    let pinv = scaled.pseudo_inverse(1e-9).ok()?;
    let mut d = pinv * e;
    for c in 3..6 {
        d[c] /= length;
    }
    let size = d.rows(0, 3).norm() + length * d.rows(3, 3).norm();
    if size <= 1e-12 {
        return None;
    }
    let unit = crate::se3::Vector6::from_iterator(d.iter().map(|x| x / size));
    let proj = ProjectionOptions::default();
    for sign in [1.0, -1.0] {
        for scale in [1.0, 1.0 / 3.0, 0.1] {
            let step = unit * (sign * scale * options.release_step);
            let Ok(y) = project(&next_c, &perturb(current, &step), &proj) else {
                continue;
            };
            if oracle.classify(&y.pose).as_ref() == Some(next)
                && options.steps.admits(current, &y.pose)
            {
                return Some(vec![*current, y.pose]);
            }
        }
    }
    None
}

/// The last pose in the less constrained CF `cf` before the transition evidence enters the
/// more constrained one at `evidence[k]`: the evidence's separating motion
/// `evidence[k] → evidence[k − 1]` continued (and projected onto `cf`) until the pose is
/// `options.approach_gap` (translation + size · rotation) from `evidence[k]`, or as far
/// as it stays in `cf` and one step (Δtrans, Δrot) from `evidence[k]`. `None` when not even
/// `evidence[k − 1]` qualifies.
fn approach_pose(
    oracle: &dyn ContactOracle,
    cf: &ContactFormation,
    evidence: &[Pose],
    k: usize,
    options: &PlannerOptions,
) -> Option<Pose> {
    let contact = evidence[k];
    let dir = EndDirections::twist(&contact, &evidence[k - 1])?;
    let constraints = crate::contact::Constraints::new(cf, oracle.moving(), oracle.fixed()).ok()?;
    let length = oracle.length();
    let metric = |x: &Pose| {
        let (dp, dr) = pose_distance(x, &contact);
        dp + length * dr
    };
    let unit = metric(&evidence[k - 1]);
    if unit <= 0.0 {
        return None;
    }
    let ok =
        |x: &Pose| options.steps.admits(x, &contact) && oracle.classify(x).as_ref() == Some(cf);
    // Shrink the gap until the pose is valid; fall back to the evidence pose itself.
    let mut s = (options.approach_gap / unit).max(1.0);
    while s > 1.0 {
        let raw = contact * crate::se3::exp(&(dir * s));
        if let Ok(p) = crate::contact::project(
            &constraints,
            &raw,
            &crate::contact::ProjectionOptions::default(),
        ) && ok(&p.pose)
        {
            return Some(p.pose);
        }
        s = (s * 0.7).max(1.0);
        if s == 1.0 {
            break;
        }
    }
    ok(&evidence[k - 1]).then_some(evidence[k - 1])
}
