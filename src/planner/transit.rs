//! Free-space transit by *lift, carry, lower*: the motion a person makes to bring a part from
//! one place to another over an obstacle (a peg from the block's top into its hole).
//!
//! The PRM of [`plan_in_cf`](super::manifold::plan_in_cf) samples around the geodesic between
//! the two poses; in free space it almost never lands inside a narrow passage such as a hole
//! with 1 mm clearance, whose entrance is a sliver of SE(3). A passage of that kind is entered
//! along its axis, and the axis of a prismatic hole, slot or groove is parallel to the normal
//! of a face of the environment (the face the hole is cut into). So, for each distinct outward
//! face normal `d` of the fixed model (environment frame), and lift heights `h` growing up to
//! the height at which the object clears the whole environment along `d`:
//!
//! `a → a + h·d` (pure translation), `a + h·d → b + h·d` (geodesic, projected: free space), `b + h·d → b`
//! (pure translation),
//!
//! each leg checked pose by pose with the local planner ([`connect`]: every pose classified as
//! free space, i.e. no contact within the scene's tolerance and no penetration, consecutive
//! poses within Δtrans and Δrot) and every pose at least [`transit_clearance`] away from the
//! environment. The directions are taken in order of that full-clearance height (lowest first;
//! ties by face index), so the result is deterministic and depends only on the geometry: the
//! same in every frame and unit. Nothing is special to a peg: the normals come from the model.

use super::manifold::{WithinCf, connect};
use crate::contact::Constraints;
use crate::graph::ContactOracle;
use crate::se3::Pose;
use nalgebra::{Translation3, Unit, Vector3};

/// The clearance every pose of a transit keeps from the environment (m): the graph's robust
/// margin ([`crate::graph::witness::required_margin`]), a fraction of the object's size, so
/// that the transit is not a graze the executor's tracking error turns into a contact.
pub fn transit_clearance(oracle: &dyn ContactOracle) -> f64 {
    crate::graph::witness::required_margin(oracle)
}

/// Fractions of the object's size tried as lift heights before the full-clearance height.
const LIFT_FRACTIONS: [f64; 4] = [0.25, 0.5, 1.0, 2.0];

/// The distinct outward unit normals of the fixed model's faces (environment frame), with the
/// height along each at which the object at both `a` and `b` is wholly beyond the environment
/// (plus the clearance): sorted by that height, then by face index.
fn directions(
    oracle: &dyn ContactOracle,
    a: &Pose,
    b: &Pose,
) -> Vec<(Unit<Vector3<f64>>, f64, usize)> {
    let (moving, fixed) = (oracle.moving(), oracle.fixed());
    let clearance = transit_clearance(oracle);
    let mut out: Vec<(Unit<Vector3<f64>>, f64, usize)> = Vec::new();
    for (i, face) in fixed.faces().iter().enumerate() {
        let d = face.normal();
        if out.iter().any(|(e, _, _)| e.dot(&d) > 1.0 - 1e-9) {
            continue;
        }
        let top = (0..fixed.vertices().len())
            .map(|v| d.dot(&fixed.position(v).coords))
            .fold(f64::NEG_INFINITY, f64::max);
        let low = |x: &Pose| {
            (0..moving.vertices().len())
                .map(|v| d.dot(&(x * moving.position(v)).coords))
                .fold(f64::INFINITY, f64::min)
        };
        let height = (top - low(a)).max(top - low(b)).max(0.0) + 2.0 * clearance;
        out.push((d, height, i));
    }
    out.sort_by(|x, y| x.1.total_cmp(&y.1).then(x.2.cmp(&y.2)));
    out
}

/// `x` translated by `v` in the environment frame.
fn shifted(x: &Pose, v: &Vector3<f64>) -> Pose {
    Translation3::from(*v) * x
}

/// Whether every pose keeps `clearance` from the environment.
fn clear(oracle: &dyn ContactOracle, poses: &[Pose], clearance: f64) -> bool {
    poses.iter().all(|x| {
        oracle
            .touching_within(x, clearance)
            .is_some_and(|cf| cf.is_free())
    })
}

/// The clearance (m) of the free pose `x`, up to `cap`: the largest tolerance at which it
/// touches nothing (bisection to 3 % between the scene's distance tolerance and `cap`; 0
/// when it touches at the scene's tolerance).
pub fn clearance_of(oracle: &dyn ContactOracle, x: &Pose, cap: f64) -> f64 {
    let free = |t: f64| oracle.touching_within(x, t).is_some_and(|cf| cf.is_free());
    let mut lo = oracle.distance_tolerance();
    let mut hi = cap;
    if free(hi) {
        return hi;
    }
    if !free(lo) {
        return 0.0;
    }
    while hi / lo > 1.03 {
        let mid = (lo * hi).sqrt();
        if free(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// Whether the whole geodesic `x · exp(s · log(x⁻¹ y))`, `s ∈ [0, 1]` — the curve the task
/// generator interpolates setpoints on (eq 17) — is free of contact and penetration, proven by
/// conservative advancement: at a pose of clearance `c` (m, [`clearance_of`]) every point of
/// the object may move by `c` without touching, and a step `Δs` of the geodesic with body twist
/// `ξ = [v; ω]` moves no point by more than `Δs (|v| + |ω| R)`, `R` the largest distance of
/// an object vertex from its origin. So every pose between the checked ones, hence every
/// setpoint at any rate, is collision-free. False when a checked pose touches within the
/// scene's tolerance or closer than `min_clearance` (m), or after `max_checks` checks.
pub fn segment_is_free(
    oracle: &dyn ContactOracle,
    x: &Pose,
    y: &Pose,
    max_checks: usize,
    min_clearance: f64,
) -> bool {
    segment_clearance(oracle, x, y, max_checks, min_clearance).free
}

/// What [`segment_clearance`] found along a geodesic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentCheck {
    /// Whether the whole geodesic is proven free ([`segment_is_free`]).
    pub free: bool,
    /// The smallest clearance (m) met at the checked poses (up to the clearance the proof
    /// needed there), the first at which the proof stopped when it failed.
    pub smallest: f64,
    /// Where along the geodesic (0 at `x`, 1 at `y`) the smallest clearance was met.
    pub at: f64,
}

/// [`segment_is_free`], with the smallest clearance met on the way and where.
pub fn segment_clearance(
    oracle: &dyn ContactOracle,
    x: &Pose,
    y: &Pose,
    max_checks: usize,
    min_clearance: f64,
) -> SegmentCheck {
    let moving = oracle.moving();
    let radius = (0..moving.vertices().len())
        .map(|v| moving.position(v).coords.norm())
        .fold(0.0, f64::max);
    let xi = crate::se3::log(&(x.inverse() * y));
    let sweep = xi.fixed_rows::<3>(0).norm() + xi.fixed_rows::<3>(3).norm() * radius;
    let floor = (2.0 * oracle.distance_tolerance()).max(min_clearance);
    let mut s = 0.0;
    let mut out = SegmentCheck {
        free: false,
        smallest: f64::INFINITY,
        at: 0.0,
    };
    for _ in 0..max_checks {
        let at = x * crate::se3::exp(&(xi * s));
        let left = (1.0 - s) * sweep;
        let c = clearance_of(oracle, &at, left.max(floor));
        if c < out.smallest {
            (out.smallest, out.at) = (c, s);
        }
        if c < floor {
            return out;
        }
        if c >= left {
            out.free = true;
            return out;
        }
        s += c / sweep;
    }
    out
}

/// The most clearance checks [`segment_is_free`] makes for one step of a free-space motion.
pub const MAX_CHECKS_PER_STEP: usize = 4096;

/// A straight translation from `base` along `d`, proven free ([`segment_is_free`]) up to a
/// height: the lift and lower legs for growing heights share it, so each stretch is proven
/// once.
struct Straight {
    base: Pose,
    d: Unit<Vector3<f64>>,
    proven: f64,
    blocked: bool,
    /// The smallest clearance met so far (m) and the height (m) it was met at.
    smallest: (f64, f64),
}

impl Straight {
    fn new(base: &Pose, d: Unit<Vector3<f64>>) -> Self {
        Self {
            base: *base,
            d,
            proven: 0.0,
            blocked: false,
            smallest: (f64::INFINITY, 0.0),
        }
    }

    /// Whether the translation up to height `h` is free, every checked pose at least
    /// `min_clearance` clear.
    fn prove(&mut self, oracle: &dyn ContactOracle, h: f64, checks: usize, min: f64) -> bool {
        if self.blocked {
            return false;
        }
        if h > self.proven {
            let from = shifted(&self.base, &(self.d.into_inner() * self.proven));
            let to = shifted(&self.base, &(self.d.into_inner() * h));
            let check = segment_clearance(oracle, &from, &to, checks, min);
            if check.smallest < self.smallest.0 {
                self.smallest = (check.smallest, self.proven + check.at * (h - self.proven));
            }
            if !check.free {
                self.blocked = true;
                return false;
            }
            self.proven = h;
        }
        true
    }
}

/// The poses after `from` up to and including `to` on their geodesic, at steps within
/// `limits` (a proven-free straight leg needs no projection: free space has no equations).
fn line_poses(from: &Pose, to: &Pose, limits: &super::manifold::StepLimits) -> Vec<Pose> {
    let (dp, dr) = crate::se3::pose_distance(from, to);
    let n = (dp / limits.translation)
        .max(dr / limits.rotation)
        .ceil()
        .clamp(1.0, 1e6) as usize;
    let xi = crate::se3::log(&(from.inverse() * to));
    (1..=n)
        .map(|k| {
            if k == n {
                *to
            } else {
                from * crate::se3::exp(&(xi * (k as f64 / n as f64)))
            }
        })
        .collect()
}

/// Why [`lift_carry_lower`] found no motion: the attempt that came furthest (for errors that
/// say what blocks the passage, issue 13 deliverable 5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TransitMiss {
    /// Directions (distinct face normals of the environment) tried.
    pub directions: usize,
    /// The face of the environment whose normal the furthest attempt lifted along.
    pub face: usize,
    /// The leg of that attempt that failed: "lift", "lower" or "carry".
    pub leg: &'static str,
    /// The clearance (m, up to [`transit_clearance`]) of the leg's first and last poses.
    pub end_clearance: (f64, f64),
    /// The smallest clearance (m) met along the failing leg (not only at its ends), and the
    /// height (m) above the leg's end pose where it was met (for the carry leg: its lift
    /// height, the clearance NaN when the local planner refused the carry before any
    /// clearance was measured).
    pub smallest: (f64, f64),
}

/// A lift–carry–lower motion from `a` to `b` in free space (poses after `a`, up to and
/// including `b`; module docs), or what blocked it (`None` inside when `within.stop` was
/// reached or `within.cf` is not free space). `constraints` are the CF's (empty).
pub fn lift_carry_lower(
    within: &WithinCf<'_>,
    constraints: &Constraints,
    a: &Pose,
    b: &Pose,
) -> Result<Vec<Pose>, Option<TransitMiss>> {
    if !within.cf.is_free() {
        return Err(None);
    }
    let oracle = within.oracle;
    let length = oracle.length();
    let clearance = transit_clearance(oracle);
    // The legs next to an end need not be clearer than that end is (a pose in a hole of
    // 0.2 mm clearance next to its wall): the clearance honoured near it is (half) the
    // end's own, up to [`transit_clearance`]; the carry keeps the full clearance.
    let (clear_a, clear_b) = (
        clearance_of(oracle, a, clearance),
        clearance_of(oracle, b, clearance),
    );
    // Half of it: the clearance is found to 3 % and a pose next to the wall of a 0.2 mm
    // passage varies by a few µm along it.
    let (near_a, near_b) = (0.5 * clear_a, 0.5 * clear_b);
    let all = directions(oracle, a, b);
    let mut best: Option<(usize, TransitMiss)> = None;
    let mut note = |stage: usize, face: usize, leg: &'static str, smallest: (f64, f64)| {
        if best.is_none_or(|(s, _)| stage > s) {
            best = Some((
                stage,
                TransitMiss {
                    directions: all.len(),
                    face,
                    leg,
                    end_clearance: (clear_a, clear_b),
                    smallest,
                },
            ));
        }
    };
    let steps = *within.limits;
    let checks = MAX_CHECKS_PER_STEP * 64;
    for &(d, full, face) in &all {
        let mut heights: Vec<f64> = LIFT_FRACTIONS
            .iter()
            .map(|f| f * length)
            .filter(|h| *h < full)
            .collect();
        heights.push(full);
        let (mut up_a, mut up_b) = (Straight::new(a, d), Straight::new(b, d));
        for h in heights {
            if within.stop.reached().is_some() {
                return Err(None);
            }
            if !up_a.prove(oracle, h, checks, near_a) {
                note(0, face, "lift", up_a.smallest);
                break;
            }
            if !up_b.prove(oracle, h, checks, near_b) {
                note(1, face, "lower", up_b.smallest);
                break;
            }
            let v = d.into_inner() * h;
            let (a_up, b_up) = (shifted(a, &v), shifted(b, &v));
            let carry = match connect(within, constraints, &a_up, &b_up) {
                Some(carry) if clear(oracle, &carry, clearance) => carry,
                Some(carry) => {
                    let smallest = carry
                        .iter()
                        .map(|x| clearance_of(oracle, x, clearance))
                        .fold(f64::INFINITY, f64::min);
                    note(2, face, "carry", (smallest, h));
                    continue;
                }
                None => {
                    note(2, face, "carry", (f64::NAN, h));
                    continue;
                }
            };
            let mut out = line_poses(a, &a_up, &steps);
            out.extend(carry);
            out.extend(line_poses(&b_up, b, &steps));
            return Ok(out);
        }
    }
    Err(best.map(|(_, m)| m))
}
