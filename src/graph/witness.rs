//! Witness poses and adjacency evidence.
//!
//! A CF is a node only with a *witness*: a pose that the oracle classifies as exactly that CF.
//! An arc CF → CF' is kept only with *evidence*: a short motion from the witness of CF to a
//! witness of CF' through poses classified as CF or CF' only (the paper's definition of
//! adjacency, §2.2).
//!
//! [`relax_into`] looks for both at once. From a CF-compliant pose X, the less constrained CF'
//! still holds at X (its equality constraints are implied by CF's), so the search moves along
//! the tangent space of CF' — the null space of its constraint Jacobian — a small step, projects
//! back onto CF' (Newton, [`crate::contact::project`]) and asks the oracle. The directions are
//! systematic first, each at every step length: the shortest tangent motion that separates, to
//! first order, every elementary contact of CF that CF' does not keep closed (a small QP on the
//! ECs' gap rates — it depends on the contact geometry only, so symmetric situations get
//! symmetric motions), then the least-squares opening of CF's constraint rows; then seeded
//! random tangent directions at the first step length.
//! [`find_witness`] finds a first pose of a CF named by the user, from scratch.
//!
//! **Robust witnesses.** Every witness and every end of an evidence motion is a *robust* pose
//! of its CF ([`robust_witness`]): Newton-projected onto the CF's own constraints (residual
//! below `1e-10·L`), classified as exactly that CF, and still exactly that CF when every pair
//! of features closer than [`required_margin`] — `max(100 ε, 1e-4 L)` with `ε` the
//! classification tolerance and `L` the oracle's length — counts as touching. So every feature
//! pair that is not a PC of the CF is clear by at least that margin, and every PC touches
//! through interiors at least that far from their boundaries: the pose lies in the relative
//! interior of the CF's manifold, not in a sliver next to another CF. [`spread_witnesses`]
//! samples further robust poses over a CF's manifold, from which a node is expanded too.

use nalgebra::{DMatrix, DVector, Unit, UnitQuaternion, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::ContactOracle;
use crate::contact::constraint::scaled_gram_svd;
use crate::contact::{
    Constraints, ContactFormation, ElementaryContact, PcKind, ProjectionOptions, perturb, project,
};
use crate::model::FeatureId;
use crate::se3::{Pose, Vector6};

/// Relative threshold separating the constraint Jacobian's null space from its range.
const NULL_TOLERANCE: f64 = 1e-6;

/// A motion from one CF into another.
#[derive(Debug, Clone, PartialEq)]
pub struct Transition {
    /// The CF reached (the target, or another CF met on the way).
    pub cf: ContactFormation,
    /// The pose reached: a witness of `cf`.
    pub witness: Pose,
    /// The poses of the motion, from the start pose to `witness`; each is classified as the
    /// start CF or `cf`.
    pub evidence: Vec<Pose>,
}

/// Tuning of the witness search. Every length is a fraction of the oracle's length `L`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchOptions {
    /// Random tangent directions tried after the least-squares one (at the first step length
    /// only).
    pub random_directions: usize,
    /// Step lengths as fractions of the oracle's length (the translation of the step, or the
    /// arc length `L·θ` of its rotation).
    pub step_fractions: [f64; 3],
    /// Poses of evidence per transition (besides its two ends).
    pub evidence_steps: usize,
    /// Robust poses sampled over a node's manifold ([`spread_witnesses`]) besides its witness;
    /// the node is expanded from each.
    pub spread_witnesses: usize,
    /// The longest sampling move over a node's manifold, as a fraction of `L`.
    pub spread_fraction: f64,
}

impl Default for SearchOptions {
    fn default() -> Self {
        Self {
            random_directions: 3,
            step_fractions: [0.004, 0.02, 0.08],
            evidence_steps: 3,
            spread_witnesses: 6,
            spread_fraction: 0.3,
        }
    }
}

/// The clearance (m) a robust witness needs: `max(100 ε, 1e-4 L)`, with `ε` the oracle's
/// distance tolerance and `L` its length.
pub fn required_margin(oracle: &dyn ContactOracle) -> f64 {
    (100.0 * oracle.distance_tolerance()).max(1e-4 * oracle.length())
}

/// The largest margin [`witness_margin`] reports, as a fraction of `L`.
const MARGIN_CAP: f64 = 0.05;

/// `pose` Newton-projected onto `constraints` (the constraints of `cf`), if the projection is a
/// robust pose of `cf` (module docs): classified as exactly `cf` (no penetration, no
/// degenerate contact) and still exactly `cf` at the tolerance [`required_margin`].
pub fn robust_witness(
    oracle: &dyn ContactOracle,
    cf: &ContactFormation,
    constraints: &Constraints,
    pose: &Pose,
) -> Option<Pose> {
    let p = if constraints.is_empty() {
        *pose
    } else {
        project(constraints, pose, &ProjectionOptions::default())
            .ok()?
            .pose
    };
    is_robust(oracle, cf, &p).then_some(p)
}

/// Whether `pose` (already on `cf`'s manifold) is a robust pose of `cf`.
fn is_robust(oracle: &dyn ContactOracle, cf: &ContactFormation, pose: &Pose) -> bool {
    oracle
        .touching_within(pose, required_margin(oracle))
        .is_some_and(|c| &c == cf)
        && oracle.classify_where(pose, &|c| c == cf).is_some()
}

/// The clearance (m) of a robust pose of `cf`: the largest tolerance at which `pose` still
/// touches as exactly `cf` (to within 3 %, found by bisection between [`required_margin`] and
/// `0.05 L`, the largest value reported).
pub fn witness_margin(oracle: &dyn ContactOracle, cf: &ContactFormation, pose: &Pose) -> f64 {
    let holds = |t: f64| oracle.touching_within(pose, t).is_some_and(|c| &c == cf);
    let (mut lo, mut hi) = (required_margin(oracle), MARGIN_CAP * oracle.length());
    if holds(hi) {
        return hi;
    }
    while hi / lo > 1.03 {
        let mid = (lo * hi).sqrt();
        if holds(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// Up to `count` robust poses of `cf` spread over its manifold around `pose` (a robust pose of
/// it): moves along seeded random directions of the manifold's tangent space, projected back
/// onto it, each pushed as far as it stays robust (doubling the step up to
/// `spread_fraction · L`: towards the extremes of the contacting areas). A pose is kept when it
/// is robust, its translation within `reach` (m) of one of `anchors`' translations, and it is
/// not within `0.01 L` of a pose already kept.
#[allow(clippy::too_many_arguments)]
pub fn spread_witnesses(
    oracle: &dyn ContactOracle,
    cf: &ContactFormation,
    pose: &Pose,
    rng: &mut ChaCha8Rng,
    count: usize,
    spread_fraction: f64,
    anchors: &[Pose],
    reach: f64,
) -> Vec<Pose> {
    let (moving, fixed) = (oracle.moving(), oracle.fixed());
    let length = oracle.length();
    let mut out: Vec<Pose> = Vec::with_capacity(count);
    let Ok(constraints) = Constraints::new(cf, moving, fixed) else {
        return out;
    };
    let Some(null) = tangent_basis(&constraints, pose, length) else {
        return out;
    };
    if null.ncols() == 0 || count == 0 {
        return out;
    }
    let near_anchor = |x: &Pose| {
        anchors
            .iter()
            .any(|a| (x.translation.vector - a.translation.vector).norm() <= reach)
    };
    let apart = |x: &Pose, kept: &[Pose]| {
        kept.iter().chain(std::iter::once(pose)).all(|k| {
            let dp = (x.translation.vector - k.translation.vector).norm();
            let dr = x.rotation.angle_to(&k.rotation) * length;
            dp + dr > 0.01 * length
        })
    };
    for _ in 0..count * 2 {
        if out.len() >= count {
            break;
        }
        let d = random_tangent(&null, pose, rng);
        if d.norm() < 1e-9 {
            continue;
        }
        let d = unscale(&d.normalize(), length);
        let mut best = None;
        let mut step = 0.03 * length;
        while step <= spread_fraction * length * 1.0001 {
            match robust_witness(oracle, cf, &constraints, &perturb(pose, &(d * step))) {
                Some(x) if near_anchor(&x) => best = Some(x),
                _ => break,
            }
            step *= 2.0;
        }
        if let Some(x) = best
            && apart(&x, &out)
        {
            out.push(x);
        }
    }
    out
}

/// Where a relaxation starts: a CF, a pose of it, and its elementary contacts there.
#[derive(Debug, Clone, Copy)]
pub struct RelaxFrom<'a> {
    /// The CF relaxed.
    pub cf: &'a ContactFormation,
    /// A pose of `cf` (its witness).
    pub pose: &'a Pose,
    /// The elementary contacts of `cf` at `pose` (they decide which motions open which
    /// contacts; may be empty).
    pub ecs: &'a [ElementaryContact],
}

/// Looks for a motion from `from.pose` (a pose of `from.cf`) into `target`, a relaxation of
/// `from.cf`.
///
/// Returns the transition into `target` if one is found. Transitions into *other* CFs met on
/// the way (a pose that is neither `from` nor `target` but a valid CF) are pushed onto `others`
/// — they are real adjacencies too — unless `known` says that adjacency is already established
/// (such a landing is then not followed up: no penetration test, no evidence).
pub fn relax_into(
    oracle: &dyn ContactOracle,
    from: RelaxFrom<'_>,
    target: &ContactFormation,
    rng: &mut ChaCha8Rng,
    options: &SearchOptions,
    known: &dyn Fn(&ContactFormation) -> bool,
    others: &mut Vec<Transition>,
) -> Option<Transition> {
    let RelaxFrom {
        cf: from,
        pose: start,
        ecs,
    } = from;
    let (moving, fixed) = (oracle.moving(), oracle.fixed());
    let length = oracle.length();
    let child = Constraints::new(target, moving, fixed).ok()?;
    let parent = Constraints::new(from, moving, fixed).ok()?;
    let null = tangent_basis(&child, start, length)?;
    if null.ncols() == 0 {
        return None;
    }
    let margin = required_margin(oracle);
    // Systematic directions first, each at every step length: the shortest tangent motion that
    // separates every elementary contact of `from` not kept by `target` (a small QP on the
    // first-order gaps), then the least-squares opening of `from`'s constraint rows.
    let mut directions: Vec<DVector<f64>> = Vec::with_capacity(options.random_directions + 2);
    let mut systematic = 0;
    let separating = separating_direction(ecs, start, &null, length);
    // The first-order filter: when no tangent motion of the target separates the ECs that it
    // does not keep closed (to first order), the target is not searched from this pose.
    // Measured on the cube in the corner (4235 searches, 1742 of them filtered): none of the
    // filtered searches ever reached the target or another CF; the graph is the same, node
    // for node and arc for arc (the brute-force oracle test), and so are the prism graphs
    // (n = 4, 8).
    if separating.is_none() && !ecs.is_empty() {
        return None;
    }
    for d in [separating, opening_direction(&parent, start, &null)]
        .into_iter()
        .flatten()
    {
        if directions.iter().all(|e| e.dot(&d) < 1.0 - 1e-9) {
            directions.push(d);
            systematic += 1;
        }
    }
    for _ in 0..options.random_directions {
        let d = random_tangent(&null, start, rng);
        if d.norm() > 1e-9 {
            directions.push(d.normalize());
        }
    }
    for (i, d) in directions.iter().enumerate() {
        // Systematic directions are tried at every step length, random ones at the first two.
        let fractions = if i < systematic {
            &options.step_fractions[..]
        } else {
            &options.step_fractions[..2]
        };
        for &fraction in fractions {
            let step = length * fraction;
            let delta = unscale(d, length) * step;
            let Ok(p) = project(
                &child,
                &perturb(start, &delta),
                &ProjectionOptions::default(),
            ) else {
                continue;
            };
            // A landing counts only at a robust pose of the CF reached. The projection is
            // already on the target's manifold (projecting it again is the identity), so a
            // target landing is robust when it still touches as the target at the margin:
            // checked here, before the oracle's penetration test, so that the pose is
            // classified once (the same answer as `robust_witness` after the landing).
            let wanted = |c: &ContactFormation| {
                if c == target {
                    oracle
                        .touching_within(&p.pose, margin)
                        .is_some_and(|r| &r == c)
                } else {
                    c != from && !known(c) && !others.iter().any(|o| &o.cf == c)
                }
            };
            let Some(reached) = oracle.classify_where(&p.pose, &wanted) else {
                continue;
            };
            let (end, constraints) = if &reached == target {
                (p.pose, None)
            } else {
                let c = Constraints::new(&reached, moving, fixed).ok();
                let along = c.as_ref().unwrap_or(&child);
                let Some(end) = robust_witness(oracle, &reached, along, &p.pose) else {
                    continue;
                };
                (end, c)
            };
            let along = constraints.as_ref().unwrap_or(&child);
            let motion = Motion {
                start,
                delta: &delta,
                along,
                end: Some(end),
            };
            let Some(evidence) = evidence(oracle, from, &reached, &motion, options.evidence_steps)
            else {
                continue;
            };
            let t = Transition {
                cf: reached.clone(),
                witness: end,
                evidence,
            };
            if &reached == target {
                return Some(t);
            }
            others.push(t);
        }
    }
    None
}

/// An arc found from the child's side (the closing pass of [`super::generate`]): `child_pose`,
/// a robust pose of `child` (a relaxation of `parent`), projected onto `parent`'s constraints.
/// When that projection is a robust pose of `parent` within `max_length` (m, as `‖δp‖ + L·‖δθ‖`)
/// of `child_pose`, the straight motion from it back to `child_pose` along `child`'s manifold
/// is checked like any evidence ([`relax_into`]'s): the poses from the parent's robust pose to
/// the child's, each classified as one of the two CFs.
pub fn arc_from_child(
    oracle: &dyn ContactOracle,
    parent: &ContactFormation,
    child: &ContactFormation,
    child_pose: &Pose,
    max_length: f64,
    steps: usize,
) -> Option<Vec<Pose>> {
    let (moving, fixed) = (oracle.moving(), oracle.fixed());
    let length = oracle.length();
    let along = Constraints::new(child, moving, fixed).ok()?;
    let on_parent = Constraints::new(parent, moving, fixed).ok()?;
    let start = robust_witness(oracle, parent, &on_parent, child_pose)?;
    let dp = child_pose.translation.vector - start.translation.vector;
    let dth = (child_pose.rotation * start.rotation.inverse()).scaled_axis();
    if dp.norm() + length * dth.norm() > max_length {
        return None;
    }
    let delta = Vector6::new(dp.x, dp.y, dp.z, dth.x, dth.y, dth.z);
    let motion = Motion {
        start: &start,
        delta: &delta,
        along: &along,
        end: Some(*child_pose),
    };
    evidence(oracle, parent, child, &motion, steps)
}

/// A motion of the evidence: `start ⊕ s·delta` for `s` in `[0, 1]`, projected onto `along`;
/// `end`, when given, is its last pose, already known.
struct Motion<'a> {
    start: &'a Pose,
    delta: &'a Vector6,
    along: &'a Constraints,
    end: Option<Pose>,
}

/// The poses `start ⊕ (k/n)·delta` of `motion`, projected onto `along`, for k = 0..=n, if each
/// is classified as `from` or `to` (and the last as `to`). `end`, when given, is the last pose,
/// already known to be `to`'s (the projection of `start ⊕ delta` onto `along`).
fn evidence(
    oracle: &dyn ContactOracle,
    from: &ContactFormation,
    to: &ContactFormation,
    motion: &Motion<'_>,
    steps: usize,
) -> Option<Vec<Pose>> {
    let &Motion {
        start,
        delta,
        along,
        end,
    } = motion;
    let n = steps + 1;
    let mut poses = vec![*start];
    for k in 1..=n {
        if k == n
            && let Some(x) = end
        {
            poses.push(x);
            break;
        }
        let x = perturb(start, &(delta * (k as f64 / n as f64)));
        let x = project(along, &x, &ProjectionOptions::default()).ok()?.pose;
        oracle.classify_where(&x, &|cf| cf == to || (k < n && cf == from))?;
        poses.push(x);
    }
    Some(poses)
}

/// An orthonormal basis (in scaled coordinates `[δp; L·δθ]`) of the tangent space of the
/// manifold of `constraints` at `pose`; `None` when the constraints cannot be evaluated.
fn tangent_basis(constraints: &Constraints, pose: &Pose, length: f64) -> Option<DMatrix<f64>> {
    if constraints.is_empty() {
        return Some(DMatrix::identity(6, 6));
    }
    let j = constraints.jacobian(pose).ok()?;
    let (v, s) = scaled_gram_svd(&j, length);
    let cut = NULL_TOLERANCE * s[0].max(f64::MIN_POSITIVE);
    let cols: Vec<usize> = (0..6).filter(|&k| s[k] <= cut).collect();
    Some(DMatrix::from_fn(6, cols.len(), |r, c| v[(r, cols[c])]))
}

/// The tangent direction that opens every constraint row of `parent` not already fixed by the
/// tangent space: least squares of `G N z = 1` over the rows that move.
fn opening_direction(
    parent: &Constraints,
    pose: &Pose,
    null: &DMatrix<f64>,
) -> Option<DVector<f64>> {
    let g = parent.jacobian(pose).ok()?;
    let length = parent.length();
    // G in scaled coordinates: rotation columns times L.
    let gs = DMatrix::from_fn(g.nrows(), 6, |r, c| {
        g[(r, c)] * if c < 3 { 1.0 } else { length }
    });
    let a = &gs * null;
    let rows: Vec<usize> = (0..a.nrows()).filter(|&r| a.row(r).norm() > 1e-9).collect();
    if rows.is_empty() {
        return None;
    }
    let a = DMatrix::from_fn(rows.len(), a.ncols(), |r, c| a[(rows[r], c)]);
    let b = DVector::from_element(rows.len(), 1.0);
    // Minimum-norm least squares via the normal equations (a has ≤ 6 columns).
    let ata = a.transpose() * &a;
    let k = ata.nrows();
    let mut m6 = crate::se3::Matrix6::zeros();
    m6.view_mut((0, 0), (k, k)).copy_from(&ata);
    let pinv = crate::linalg::pseudo_inverse(&m6, 1e-9);
    let rhs = a.transpose() * b;
    let z = DVector::from_fn(k, |r, _| (0..k).map(|c| pinv[(r, c)] * rhs[c]).sum::<f64>());
    let d = null * z;
    (d.norm() > 1e-12).then(|| d.normalize())
}

/// The shortest tangent direction (scaled coordinates) that separates, to first order, every
/// elementary contact whose gap the tangent space of the target can change: with the EC's
/// first-order gap rate `g_k(δ) = n_k·(δp + δθ × (c_k − p))` (the unit wrench of eq 19 reduced
/// to the object's origin `p`, paired with the perturbation of [`perturb`]) and `a_k` its row
/// in the tangent basis `N`, the minimum-norm `z` with `a_k·z ≥ 1` for every EC with `a_k ≠ 0`
/// (the ECs with `a_k = 0` are kept closed by the target's constraints). Solved by Hildreth's
/// dual coordinate ascent; `None` when no EC moves or no tangent motion separates them all (to
/// first order).
///
/// Unlike [`opening_direction`] this depends only on the geometry of the contacts, not on which
/// vertices a constraint row happens to use, so symmetric contact situations get symmetric
/// directions.
fn separating_direction(
    ecs: &[ElementaryContact],
    pose: &Pose,
    null: &DMatrix<f64>,
    length: f64,
) -> Option<DVector<f64>> {
    let p = pose.translation.vector;
    let k = null.ncols();
    let mut rows: Vec<DVector<f64>> = Vec::with_capacity(ecs.len());
    for ec in ecs {
        let n = ec.normal.into_inner();
        let m = (ec.point.coords - p).cross(&n) / length;
        let r = [n.x, n.y, n.z, m.x, m.y, m.z];
        let a = DVector::from_fn(k, |c, _| (0..6).map(|i| r[i] * null[(i, c)]).sum::<f64>());
        let scale = r.iter().map(|x| x * x).sum::<f64>().sqrt();
        if a.norm() > 1e-6 * scale {
            rows.push(a);
        }
    }
    if rows.is_empty() {
        return None;
    }
    let norms: Vec<f64> = rows.iter().map(|a| a.norm_squared()).collect();
    let mut lambda = vec![0.0; rows.len()];
    let mut z = DVector::zeros(k);
    for _ in 0..400 {
        let mut change: f64 = 0.0;
        for (i, a) in rows.iter().enumerate() {
            let step = ((1.0 - a.dot(&z)) / norms[i]).max(-lambda[i]);
            if step != 0.0 {
                lambda[i] += step;
                z.axpy(step, a, 1.0);
                change = change.max(step.abs() * norms[i].sqrt());
            }
        }
        if change < 1e-12 * (1.0 + z.norm()) {
            break;
        }
    }
    if rows.iter().any(|a| a.dot(&z) < 0.5) {
        return None;
    }
    let d = null * z;
    (d.norm() > 1e-12).then(|| d.normalize())
}

/// A seeded random tangent direction (scaled coordinates, not normalised) that does not depend
/// on the frame or the unit: a random `[δp; L·δθ]` drawn in the object's frame, rotated into the
/// environment frame by `pose`'s rotation and projected onto the tangent space spanned by the
/// orthonormal columns of `null` (`N Nᵀ r`: the same for any basis of that space, so the graph
/// is the same under a rigid transform of the scene, where the basis the SVD picks is not).
fn random_tangent(null: &DMatrix<f64>, pose: &Pose, rng: &mut ChaCha8Rng) -> DVector<f64> {
    let r = Vector6::from_fn(|_, _| rng.random_range(-1.0..1.0));
    let p = pose.rotation * Vector3::new(r[0], r[1], r[2]);
    let t = pose.rotation * Vector3::new(r[3], r[4], r[5]);
    let w = DVector::from_column_slice(&[p.x, p.y, p.z, t.x, t.y, t.z]);
    null * (null.transpose() * w)
}

/// Scaled `[δp; L·δθ]` back to `[δp; δθ]`.
fn unscale(d: &DVector<f64>, length: f64) -> Vector6 {
    Vector6::new(
        d[0],
        d[1],
        d[2],
        d[3] / length,
        d[4] / length,
        d[5] / length,
    )
}

/// Finds a robust pose of `cf` ([`robust_witness`]), from scratch (for a CF named by the user without
/// a pose). Starting poses put the first face-face (else any) PC's moving feature on its fixed
/// feature with the faces' normals opposed, at several yaws, then random ones; each is projected
/// onto `cf` and classified.
pub fn find_witness(
    oracle: &dyn ContactOracle,
    cf: &ContactFormation,
    hint: Option<&Pose>,
    rng: &mut ChaCha8Rng,
    tries: usize,
) -> Option<Pose> {
    let (moving, fixed) = (oracle.moving(), oracle.fixed());
    let constraints = Constraints::new(cf, moving, fixed).ok()?;
    let check = |x: &Pose| robust_witness(oracle, cf, &constraints, x);
    if let Some(x) = hint.and_then(&check) {
        return Some(x);
    }
    let anchor = cf
        .iter()
        .find(|pc| pc.kind() == PcKind::FaceFace)
        .or_else(|| cf.iter().next());
    let point_of = |model: &crate::model::Polyhedron, f: FeatureId| match f {
        FeatureId::Face(i) => model.faces()[i].centroid(),
        FeatureId::Edge(e) => {
            let [a, b] = model.edge_points(e);
            nalgebra::center(&a, &b)
        }
        FeatureId::Vertex(v) => model.position(v),
    };
    for k in 0..tries {
        let rotation = match anchor {
            Some(pc) => match (pc.moving(), pc.fixed()) {
                (FeatureId::Face(a), FeatureId::Face(b)) => {
                    let na = moving.faces()[a].normal();
                    let nb = fixed.faces()[b].normal();
                    let align = UnitQuaternion::rotation_between(&na, &(-nb.into_inner()))
                        .unwrap_or_else(|| {
                            UnitQuaternion::from_axis_angle(
                                &any_perpendicular(&na),
                                std::f64::consts::PI,
                            )
                        });
                    let yaw = if k < 8 {
                        k as f64 * std::f64::consts::FRAC_PI_4
                    } else {
                        rng.random_range(0.0..std::f64::consts::TAU)
                    };
                    UnitQuaternion::from_axis_angle(&nb, yaw) * align
                }
                _ => random_rotation(rng),
            },
            None => random_rotation(rng),
        };
        let translation = match anchor {
            Some(pc) => {
                point_of(fixed, pc.fixed()).coords - rotation * point_of(moving, pc.moving()).coords
            }
            None => fixed.centroid().coords,
        };
        let x = Pose::from_parts(translation.into(), rotation);
        if let Some(w) = check(&x) {
            return Some(w);
        }
    }
    None
}

fn any_perpendicular(n: &Unit<Vector3<f64>>) -> Unit<Vector3<f64>> {
    Unit::new_unchecked(crate::geometry::plane_basis(n).0)
}

fn random_rotation(rng: &mut ChaCha8Rng) -> UnitQuaternion<f64> {
    let q = nalgebra::Quaternion::new(
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
    );
    if q.norm() < 1e-6 {
        UnitQuaternion::identity()
    } else {
        UnitQuaternion::from_quaternion(q)
    }
}
