//! The transitions of [`plan`](super::plan) between consecutive CFs of the sequence, made
//! near the current pose ([`local_transition`]) or entered from an approach pose
//! ([`approach_pose`]), and how far a given pose misses its CF ([`pose_miss`]).

use super::manifold::{EndDirections, Stop, WithinCf};
use super::options::PlannerOptions;
use crate::contact::ContactFormation;
use crate::graph::ContactOracle;
use crate::se3::{Pose, pose_distance};

/// How far `x` is from `cf` (translation, rotation to its Newton projection onto the CF's
/// equations; NaN when that does not converge) and which contact fails, in words
/// ([`PlanError::PoseNotInCf`]); `found` is the CF `x` is classified as, if any.
pub(super) fn pose_miss(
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
pub(super) struct Leg<'a> {
    pub(super) oracle: &'a dyn ContactOracle,
    pub(super) cfs: (&'a ContactFormation, &'a ContactFormation),
    pub(super) options: &'a PlannerOptions,
    pub(super) stop: &'a Stop,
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
pub(super) fn local_transition(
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
pub(super) fn approach_pose(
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
