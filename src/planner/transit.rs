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
fn directions(oracle: &dyn ContactOracle, a: &Pose, b: &Pose) -> Vec<(Unit<Vector3<f64>>, f64)> {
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
    out.into_iter().map(|(d, h, _)| (d, h)).collect()
}

/// `x` translated by `v` in the environment frame.
fn shifted(x: &Pose, v: &Vector3<f64>) -> Pose {
    Translation3::from(*v) * x
}

/// Whether every pose keeps [`transit_clearance`] from the environment.
fn clear(oracle: &dyn ContactOracle, poses: &[Pose], clearance: f64) -> bool {
    poses.iter().all(|x| {
        oracle
            .touching_within(x, clearance)
            .is_some_and(|cf| cf.is_free())
    })
}

/// A lift–carry–lower motion from `a` to `b` in free space (poses after `a`, up to and
/// including `b`; module docs), or `None` when no direction and height give one (or
/// `within.stop` is reached). `within.cf` must be free space (`constraints` its empty set).
pub fn lift_carry_lower(
    within: &WithinCf<'_>,
    constraints: &Constraints,
    a: &Pose,
    b: &Pose,
) -> Option<Vec<Pose>> {
    if !within.cf.is_free() {
        return None;
    }
    let oracle = within.oracle;
    let length = oracle.length();
    let clearance = transit_clearance(oracle);
    for (d, full) in directions(oracle, a, b) {
        let mut heights: Vec<f64> = LIFT_FRACTIONS
            .iter()
            .map(|f| f * length)
            .filter(|h| *h < full)
            .collect();
        heights.push(full);
        for h in heights {
            if within.stop.reached().is_some() {
                return None;
            }
            let v = d.into_inner() * h;
            let (a_up, b_up) = (shifted(a, &v), shifted(b, &v));
            let Some(lift) = connect(within, constraints, a, &a_up) else {
                continue;
            };
            if !clear(oracle, &lift, clearance) {
                continue;
            }
            let Some(lower) = connect(within, constraints, &b_up, b) else {
                continue;
            };
            if !clear(oracle, &lower[..lower.len() - 1], clearance) {
                continue;
            }
            let Some(carry) = connect(within, constraints, &a_up, &b_up) else {
                continue;
            };
            if !clear(oracle, &carry, clearance) {
                continue;
            }
            let mut out = lift;
            out.extend(carry);
            out.extend(lower);
            return Some(out);
        }
    }
    None
}
