//! Motion within one contact formation: the local planner and a PRM on the CF manifold.
//!
//! The *local planner* [`connect`] interpolates two poses of a CF along the SE(3) geodesic
//! (`X_a · exp(s · log(X_a⁻¹ X_b))`), projects every intermediate pose onto the CF's
//! constraints (Newton, as OMPL's ProjectedStateSpace), and accepts the motion only if every
//! pose is classified as exactly that CF and consecutive poses are within the step limits
//! Δtrans and Δrot (eqs 43–44). When the straight connection fails, [`plan_in_cf`] builds a
//! probabilistic roadmap on the manifold — seeded samples around and between the two poses,
//! projected and validated, joined to their nearest neighbours by the local planner — and
//! searches it.

use std::time::Instant;

use petgraph::algo::astar;
use petgraph::graph::{NodeIndex, UnGraph};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

use crate::cancel::CancelToken;
use crate::contact::{Constraints, ContactFormation, ProjectionOptions, project};
use crate::graph::ContactOracle;
use crate::se3::{self, Pose, Vector6, pose_distance};

/// The planner's step sizes: the largest translation and rotation between consecutive poses.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepLimits {
    /// Δtrans (m); the paper uses 3 cm (eq 43).
    pub translation: f64,
    /// Δrot (rad); the paper uses 5° (eq 44).
    pub rotation: f64,
}

impl Default for StepLimits {
    fn default() -> Self {
        Self {
            translation: 0.03,
            rotation: 5f64.to_radians(),
        }
    }
}

/// The most poses one call of [`connect`] interpolates: a motion that would need more (step
/// limits absurdly small for the distance) is not attempted, instead of allocating for it.
pub const MAX_POSES_PER_MOTION: usize = 1 << 20;

impl StepLimits {
    /// True when both limits are positive and finite (the only limits the planner can use).
    pub fn is_valid(&self) -> bool {
        [self.translation, self.rotation]
            .iter()
            .all(|x| x.is_finite() && *x > 0.0)
    }

    /// True when `a → b` is within both limits.
    pub fn admits(&self, a: &Pose, b: &Pose) -> bool {
        let (dp, dr) = pose_distance(a, b);
        dp <= self.translation * (1.0 + 1e-9) && dr <= self.rotation * (1.0 + 1e-9)
    }
}

/// When the planner's work within a CF stops early: at its deadline (the plan's time budget),
/// or when its token is cancelled. Checked once per projected pose, so a cancelled plan stops
/// within microseconds of work.
#[derive(Debug, Clone)]
pub struct Stop {
    /// The time budget's end.
    pub deadline: Instant,
    /// The caller's cancellation.
    pub cancel: CancelToken,
}

impl Stop {
    /// Why to stop now, if so: [`InCfFailure::Cancelled`] before [`InCfFailure::Deadline`].
    pub fn reached(&self) -> Option<InCfFailure> {
        if self.cancel.is_cancelled() {
            Some(InCfFailure::Cancelled)
        } else if Instant::now() >= self.deadline {
            Some(InCfFailure::Deadline)
        } else {
            None
        }
    }
}

/// What every motion within one CF is planned against: the geometry, the CF, the step limits
/// and when to stop. The parameter object of [`connect`], [`plan_in_cf`] and [`shortcut`].
#[derive(Clone, Copy)]
pub struct WithinCf<'a> {
    /// The contact model (classification, models, object size).
    pub oracle: &'a dyn ContactOracle,
    /// The CF every pose of the motion must classify as.
    pub cf: &'a ContactFormation,
    /// Δtrans and Δrot between consecutive poses.
    pub limits: &'a StepLimits,
    /// When to give up early.
    pub stop: &'a Stop,
}

impl WithinCf<'_> {
    /// True when the step `prev → x` keeps to the limits and `x` classifies as the CF.
    fn admits(&self, prev: &Pose, x: &Pose) -> bool {
        self.limits.admits(prev, x) && self.oracle.classify(x).as_ref() == Some(self.cf)
    }
}

/// The poses after `a` up to and including `b` of a CF-compliant motion from `a` to `b` in
/// `within.cf` (whose equations are `constraints`), or `None` when the projected geodesic
/// leaves the CF or cannot keep to the step limits, or `within.stop` is reached on the way.
pub fn connect(
    within: &WithinCf<'_>,
    constraints: &Constraints,
    a: &Pose,
    b: &Pose,
) -> Option<Vec<Pose>> {
    let (limits, stop) = (within.limits, within.stop);
    let (dp, dr) = pose_distance(a, b);
    let xi = se3::log(&(a.inverse() * b));
    let base = (dp / limits.translation)
        .max(dr / limits.rotation)
        .ceil()
        .max(1.0);
    // Invalid limits give NaN; limits tiny for the distance give more poses than any motion
    // needs: neither is attempted (the caller validates limits; this is a second line).
    if base.is_nan() || base > (MAX_POSES_PER_MOTION / 4) as f64 {
        return None;
    }
    let base = base as usize;
    // Projection can stretch a step; refine twice before giving up.
    for n in [base, base * 2, base * 4] {
        let mut poses = Vec::with_capacity(n);
        let mut prev = *a;
        let mut ok = true;
        for k in 1..=n {
            if stop.reached().is_some() {
                return None;
            }
            let x = if k == n {
                *b
            } else {
                let raw = a * se3::exp(&(xi * (k as f64 / n as f64)));
                match project(constraints, &raw, &ProjectionOptions::default()) {
                    Ok(p) => p.pose,
                    Err(_) => {
                        ok = false;
                        break;
                    }
                }
            };
            if !within.admits(&prev, &x)
                || (within.cf.is_free()
                    && !super::transit::segment_is_free(
                        within.oracle,
                        &prev,
                        &x,
                        super::transit::MAX_CHECKS_PER_STEP,
                        0.0,
                    ))
            {
                ok = false;
                break;
            }
            poses.push(x);
            prev = x;
        }
        if ok {
            return Some(poses);
        }
    }
    None
}

/// `pose` moved by the unit-free draw `unit = [u; w]` (each component in [−1, 1]), drawn
/// *frame-free*: in the object's own frame, about its origin, a translation `spread · u` (m)
/// and a rotation `spread / length · w` (rad, i.e. an arc of `spread` at the object's size
/// `length`): `pose · (Trans(spread · u) · Rot(exp(spread / length · w)))`.
///
/// A rigid transform `T` of the environment maps the result for `pose` to `T ·` the result,
/// and a scale `s` of the whole scene (with `spread` and `length` scaled by `s`) scales its
/// translation by `s` and leaves its rotation alone: the same seed draws the transformed
/// sample (the covariance the planner promises, unlike a draw along the environment's axes).
pub fn perturb_in_object_frame(pose: &Pose, unit: &Vector6, spread: f64, length: f64) -> Pose {
    let dp = nalgebra::Vector3::new(unit[0], unit[1], unit[2]) * spread;
    let dth = nalgebra::Vector3::new(unit[3], unit[4], unit[5]) * (spread / length);
    pose * nalgebra::Isometry3::from_parts(
        nalgebra::Translation3::from(dp),
        crate::se3::so3::exp(&dth),
    )
}

/// Why [`plan_in_cf`] found no motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InCfFailure {
    /// The deadline passed first.
    Deadline,
    /// The caller cancelled the plan.
    Cancelled,
    /// All PRM samples were used without joining the two poses.
    Exhausted {
        /// The smallest distance (m; translation + object size · rotation) between a pose of
        /// the roadmap reached from the motion's first pose and one of the roadmap reached
        /// from its last: how far apart the two pieces stayed.
        gap: f64,
        /// Poses in the roadmap.
        roadmap: usize,
        /// Samples that did not project onto the CF or were classified as another CF (the
        /// motion they stood for would leave the CF: another contact, or penetration).
        rejected: usize,
        /// In free space: how the lift–carry–lower transit failed
        /// ([`super::transit::lift_carry_lower`]).
        transit: Option<super::transit::TransitMiss>,
    },
    /// The CF's constraints cannot be built (e.g. parallel edges of an edge-edge PC).
    Constraints,
}

/// How the motion within a CF continues the transitions at its ends: the body twist (per
/// unit, in the frame of the pose) that carries `a` further away from the CF it was entered
/// from, and the one that carries `b` away from the CF the motion leaves to. Either may be
/// `None` (the path's start or goal pose).
///
/// In free space these are the directions in which the graph's transition evidence separated
/// the bodies; following them first gives the roadmap poses with clearance, which is what
/// makes a narrow passage at either end (an arm of the L-block in its 1 mm-clearance groove)
/// reachable: the PRM's samples around the geodesic almost never land inside it.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EndDirections {
    /// Departure direction at `a`.
    pub leave: Option<Vector6>,
    /// Retreat direction at `b` (the reverse of the final approach).
    pub retreat: Option<Vector6>,
}

impl EndDirections {
    /// The body twist from `from` to `to` (`log(from⁻¹ to)`), or `None` when they coincide.
    pub fn twist(from: &Pose, to: &Pose) -> Option<Vector6> {
        let xi = se3::log(&(from.inverse() * to));
        (xi.norm() > 1e-12).then_some(xi)
    }
}

/// The poses reached from `from` by repeating the body twist `dir` (scaled to a step within
/// the limits), each projected onto the CF and classified as it, until one is not or the
/// travelled distance (translation + `length` · rotation) reaches `max_travel`.
fn extend(
    within: &WithinCf<'_>,
    constraints: &Constraints,
    from: &Pose,
    dir: &Vector6,
    length: f64,
    max_travel: f64,
) -> Vec<Pose> {
    let (limits, stop) = (within.limits, within.stop);
    let (v, w) = (dir.fixed_rows::<3>(0).norm(), dir.fixed_rows::<3>(3).norm());
    let scale = 0.9
        * (if v > 1e-12 {
            limits.translation / v
        } else {
            f64::INFINITY
        })
        .min(if w > 1e-12 {
            limits.rotation / w
        } else {
            f64::INFINITY
        });
    if !scale.is_finite() {
        return Vec::new();
    }
    let step = se3::exp(&(dir * scale));
    let mut out = Vec::new();
    let mut x = *from;
    let mut travelled = 0.0;
    while travelled < max_travel && stop.reached().is_none() {
        let Ok(p) = project(constraints, &(x * step), &ProjectionOptions::default()) else {
            break;
        };
        if !within.admits(&x, &p.pose) {
            break;
        }
        let (dp, dr) = pose_distance(&x, &p.pose);
        if dp + length * dr < 1e-9 {
            break;
        }
        travelled += dp + length * dr;
        x = p.pose;
        out.push(x);
    }
    out
}

/// A motion from `a` to `b` compliant with `within.cf` (poses after `a`, up to and including
/// `b`): the straight connection if it works, else a PRM on the manifold with up to `samples`
/// samples, stopping when `within.stop` is reached.
///
/// The roadmap starts with two chains: `a` followed along `ends.leave` and `b` along
/// `ends.retreat` (each up to the object's size, [`ContactOracle::length`]), joined pairwise
/// where the local planner can; then samples around the geodesic from `a` to `b`, each
/// joined to its nearest roadmap poses, until A* finds a route from `a` to `b`.
pub fn plan_in_cf(
    within: &WithinCf<'_>,
    a: &Pose,
    b: &Pose,
    ends: &EndDirections,
    samples: usize,
    rng: &mut ChaCha8Rng,
) -> Result<Vec<Pose>, InCfFailure> {
    let WithinCf {
        oracle,
        cf,
        limits,
        stop,
    } = *within;
    let constraints = Constraints::new(cf, oracle.moving(), oracle.fixed())
        .map_err(|_| InCfFailure::Constraints)?;
    if let Some(p) = connect(within, &constraints, a, b) {
        return Ok(p);
    }
    // In free space, first the motion a person makes over an obstacle (issue 13).
    let transit = match super::transit::lift_carry_lower(within, &constraints, a, b) {
        Ok(p) => return Ok(p),
        Err(miss) => miss,
    };
    let length = oracle.length();
    let metric = |x: &Pose, y: &Pose| {
        let (dp, dr) = pose_distance(x, y);
        dp + length * dr
    };
    let spread = metric(a, b).max(limits.translation);
    let mut roadmap: UnGraph<Pose, f64> = UnGraph::default();
    let na = roadmap.add_node(*a);
    let nb = roadmap.add_node(*b);
    // The chains: consecutive poses are single valid steps.
    let chain = |start: NodeIndex, dir: Option<Vector6>, roadmap: &mut UnGraph<Pose, f64>| {
        let mut nodes = vec![start];
        if let Some(dir) = dir {
            let from = roadmap[start];
            for x in extend(within, &constraints, &from, &dir, length, length) {
                let prev = *nodes.last().unwrap();
                let n = roadmap.add_node(x);
                let d = metric(&roadmap[prev], &x);
                roadmap.add_edge(prev, n, d);
                nodes.push(n);
            }
        }
        nodes
    };
    let chain_a = chain(na, ends.leave, &mut roadmap);
    let chain_b = chain(nb, ends.retreat, &mut roadmap);
    // Join the chains at a few points (quarters and tips), nearest pairs first.
    let picks = |c: &[NodeIndex]| -> Vec<NodeIndex> {
        let mut v: Vec<NodeIndex> = (1..=4).map(|q| c[(c.len() - 1) * q / 4]).collect();
        v.dedup();
        v
    };
    let mut pairs: Vec<(f64, NodeIndex, NodeIndex)> = Vec::new();
    if chain_a.len() > 1 || chain_b.len() > 1 {
        for &i in &picks(&chain_a) {
            for &j in &picks(&chain_b) {
                pairs.push((metric(&roadmap[i], &roadmap[j]), i, j));
            }
        }
    }
    pairs.sort_by(|x, y| x.0.total_cmp(&y.0));
    let route = |roadmap: &UnGraph<Pose, f64>| {
        astar(
            roadmap,
            na,
            |x| x == nb,
            |e| *e.weight(),
            |x| metric(&roadmap[x], b),
        )
        .map(|(_, r)| r)
    };
    let mut found = None;
    for (d, i, j) in pairs {
        if let Some(why) = stop.reached() {
            return Err(why);
        }
        if connect(within, &constraints, &roadmap[i], &roadmap[j]).is_some() {
            roadmap.add_edge(i, j, d);
            found = route(&roadmap);
            break;
        }
    }
    let xi = se3::log(&(a.inverse() * b));
    let k_nearest = 8;
    let mut left = samples;
    let mut rejected = 0;
    while found.is_none() && left > 0 {
        left -= 1;
        if let Some(why) = stop.reached() {
            return Err(why);
        }
        // A point along the geodesic, perturbed by up to the a–b distance.
        let s: f64 = rng.random_range(-0.25..1.25);
        let around = a * se3::exp(&(xi * s));
        let delta = Vector6::from_fn(|_, _| rng.random_range(-1.0..1.0));
        let Ok(p) = project(
            &constraints,
            &perturb_in_object_frame(&around, &delta, spread, length),
            &ProjectionOptions::default(),
        ) else {
            rejected += 1;
            continue;
        };
        if oracle.classify(&p.pose).as_ref() != Some(cf) {
            rejected += 1;
            continue;
        }
        let n = roadmap.add_node(p.pose);
        let mut near: Vec<(f64, NodeIndex)> = roadmap
            .node_indices()
            .filter(|&m| m != n)
            .map(|m| (metric(&roadmap[m], &p.pose), m))
            .collect();
        near.sort_by(|x, y| x.0.total_cmp(&y.0));
        let mut joined = false;
        for &(d, m) in near.iter().take(k_nearest) {
            if connect(within, &constraints, &roadmap[m], &p.pose).is_some() {
                roadmap.add_edge(m, n, d);
                joined = true;
            }
        }
        if joined {
            found = route(&roadmap);
        }
    }
    let exhausted = |roadmap: &UnGraph<Pose, f64>| InCfFailure::Exhausted {
        gap: component_gap(roadmap, na, nb, &metric),
        roadmap: roadmap.node_count(),
        rejected,
        transit,
    };
    let route = found.ok_or_else(|| stop.reached().unwrap_or_else(|| exhausted(&roadmap)))?;
    // Re-create the fine motion along the route.
    let mut out = Vec::new();
    for pair in route.windows(2) {
        let seg = connect(within, &constraints, &roadmap[pair[0]], &roadmap[pair[1]])
            .ok_or_else(|| stop.reached().unwrap_or_else(|| exhausted(&roadmap)))?;
        out.extend(seg);
    }
    Ok(out)
}

/// The smallest `metric` distance between a node connected to `a` and one connected to `b`
/// in `roadmap` (0 when they are connected).
fn component_gap(
    roadmap: &UnGraph<Pose, f64>,
    a: NodeIndex,
    b: NodeIndex,
    metric: &dyn Fn(&Pose, &Pose) -> f64,
) -> f64 {
    let reach = |from: NodeIndex| {
        let mut seen = vec![false; roadmap.node_count()];
        let mut dfs = petgraph::visit::Dfs::new(roadmap, from);
        while let Some(n) = dfs.next(roadmap) {
            seen[n.index()] = true;
        }
        seen
    };
    let (ra, rb) = (reach(a), reach(b));
    let mut gap = f64::INFINITY;
    for i in roadmap.node_indices().filter(|i| ra[i.index()]) {
        for j in roadmap.node_indices().filter(|j| rb[j.index()]) {
            gap = gap.min(metric(&roadmap[i], &roadmap[j]));
        }
    }
    gap
}

/// Shortens a CF-compliant motion `poses` (first and last fixed) by random shortcuts: pick
/// two poses, and if the local planner joins them by a motion shorter (translation +
/// `length` · rotation) than the stretch between them, splice it in. Every pose of the result
/// comes from [`connect`] or the input, so it stays in the CF and within the step limits; the
/// result is never longer than the input. Deterministic for a given `rng` state; stops when
/// `within.stop` is reached.
pub fn shortcut(
    within: &WithinCf<'_>,
    poses: Vec<Pose>,
    iterations: usize,
    rng: &mut ChaCha8Rng,
) -> Vec<Pose> {
    let WithinCf {
        oracle, cf, stop, ..
    } = *within;
    let Ok(constraints) = Constraints::new(cf, oracle.moving(), oracle.fixed()) else {
        return poses;
    };
    let length = oracle.length();
    let metric = |x: &Pose, y: &Pose| {
        let (dp, dr) = pose_distance(x, y);
        dp + length * dr
    };
    let mut poses = poses;
    for _ in 0..iterations {
        if poses.len() < 3 || stop.reached().is_some() {
            break;
        }
        let i = rng.random_range(0..poses.len() - 2);
        let j = rng.random_range(i + 2..poses.len());
        let old: f64 = poses[i..=j].windows(2).map(|w| metric(&w[0], &w[1])).sum();
        if old <= metric(&poses[i], &poses[j]) * (1.0 + 1e-9) {
            continue; // already straight
        }
        let Some(seg) = connect(within, &constraints, &poses[i], &poses[j]) else {
            continue;
        };
        let new: f64 = std::iter::once(&poses[i])
            .chain(&seg)
            .collect::<Vec<_>>()
            .windows(2)
            .map(|w| metric(w[0], w[1]))
            .sum();
        if new < old * (1.0 - 1e-9) {
            poses.splice(i + 1..=j, seg);
        }
    }
    poses
}

/// Total length of a pose sequence: Σ translation + `length` · rotation between consecutive
/// poses (the metric [`plan_in_cf`] and [`shortcut`] minimise).
pub fn path_length(poses: &[Pose], length: f64) -> f64 {
    poses
        .windows(2)
        .map(|w| {
            let (dp, dr) = pose_distance(&w[0], &w[1]);
            dp + length * dr
        })
        .sum()
}
