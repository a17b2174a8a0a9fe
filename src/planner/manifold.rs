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

use crate::contact::{Constraints, ContactFormation, ProjectionOptions, perturb, project};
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

impl StepLimits {
    /// True when `a → b` is within both limits.
    pub fn admits(&self, a: &Pose, b: &Pose) -> bool {
        let (dp, dr) = pose_distance(a, b);
        dp <= self.translation * (1.0 + 1e-9) && dr <= self.rotation * (1.0 + 1e-9)
    }
}

/// The poses after `a` up to and including `b` of a CF-compliant motion from `a` to `b`, or
/// `None` when the projected geodesic leaves the CF or cannot keep to the step limits.
pub fn connect(
    oracle: &dyn ContactOracle,
    constraints: &Constraints,
    cf: &ContactFormation,
    a: &Pose,
    b: &Pose,
    limits: &StepLimits,
) -> Option<Vec<Pose>> {
    let (dp, dr) = pose_distance(a, b);
    let xi = se3::log(&(a.inverse() * b));
    let base = (dp / limits.translation)
        .max(dr / limits.rotation)
        .ceil()
        .max(1.0) as usize;
    // Projection can stretch a step; refine twice before giving up.
    for n in [base, base * 2, base * 4] {
        let mut poses = Vec::with_capacity(n);
        let mut prev = *a;
        let mut ok = true;
        for k in 1..=n {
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
            if !limits.admits(&prev, &x) || oracle.classify(&x).as_ref() != Some(cf) {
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

/// A CF-compliant motion from `a` to `b` (poses after `a`, up to and including `b`): the
/// straight connection if it works, else a PRM on the manifold with up to `samples` samples,
/// stopping at `deadline`.
#[allow(clippy::too_many_arguments)]
pub fn plan_in_cf(
    oracle: &dyn ContactOracle,
    cf: &ContactFormation,
    a: &Pose,
    b: &Pose,
    limits: &StepLimits,
    samples: usize,
    rng: &mut ChaCha8Rng,
    deadline: Instant,
) -> Option<Vec<Pose>> {
    let constraints = Constraints::new(cf, oracle.moving(), oracle.fixed()).ok()?;
    if let Some(p) = connect(oracle, &constraints, cf, a, b, limits) {
        return Some(p);
    }
    let length = oracle.length();
    let metric = |x: &Pose, y: &Pose| {
        let (dp, dr) = pose_distance(x, y);
        dp + length * dr
    };
    let spread = metric(a, b).max(limits.translation);
    let mut roadmap: UnGraph<Pose, f64> = UnGraph::default();
    let na = roadmap.add_node(*a);
    let nb = roadmap.add_node(*b);
    let xi = se3::log(&(a.inverse() * b));
    let k_nearest = 8;
    for _ in 0..samples {
        if Instant::now() >= deadline {
            return None;
        }
        // A point along the geodesic, perturbed by up to the a–b distance.
        let s: f64 = rng.random_range(-0.25..1.25);
        let around = a * se3::exp(&(xi * s));
        let delta = Vector6::from_fn(|i, _| {
            let r: f64 = rng.random_range(-1.0..1.0);
            if i < 3 {
                r * spread
            } else {
                r * spread / length
            }
        });
        let Ok(p) = project(
            &constraints,
            &perturb(&around, &delta),
            &ProjectionOptions::default(),
        ) else {
            continue;
        };
        if oracle.classify(&p.pose).as_ref() != Some(cf) {
            continue;
        }
        let n = roadmap.add_node(p.pose);
        let mut near: Vec<(f64, NodeIndex)> = roadmap
            .node_indices()
            .filter(|&m| m != n)
            .map(|m| (metric(&roadmap[m], &p.pose), m))
            .collect();
        near.sort_by(|x, y| x.0.total_cmp(&y.0));
        for &(d, m) in near.iter().take(k_nearest) {
            if connect(oracle, &constraints, cf, &roadmap[m], &p.pose, limits).is_some() {
                roadmap.add_edge(m, n, d);
            }
        }
        if let Some((_, route)) = astar(
            &roadmap,
            na,
            |x| x == nb,
            |e| *e.weight(),
            |x| metric(&roadmap[x], b),
        ) {
            // Re-create the fine motion along the route.
            let mut out = Vec::new();
            for pair in route.windows(2) {
                let seg = connect(
                    oracle,
                    &constraints,
                    cf,
                    &roadmap[pair[0]],
                    &roadmap[pair[1]],
                    limits,
                )?;
                out.extend(seg);
            }
            return Some(out);
        }
    }
    None
}
