//! The per-segment primitives the contacts fix and the path checks of the generator: the
//! subspaces and desired wrench of a segment's end (eqs 19–29), the validation of a path's
//! poses and contacts, and the relative test that drops segments of zero length.

use nalgebra::{Point3, Vector3};

use super::{GeneratorConfig, Norms, PathPoint, Subspaces, TaskGeneratorError};
use crate::se3::{Frame, Pose, Vector6, Wrench};

/// Tolerance on `|n| − 1` for an elementary contact's normal.
const NORMAL_TOLERANCE: f64 = 1e-6;

/// The primitives the contacts of `b` fix (§4.3), at the reference point of `b.pose`: the
/// subspaces (eqs 25–29) and `w_d`, `E'_pot` and whether the unit wrenches cancelled
/// ([`desired_wrench`]).
pub(super) fn end_primitives(
    b: &PathPoint,
    norms: &Norms,
    config: &GeneratorConfig,
) -> (Subspaces, (Wrench, f64, bool)) {
    let r_end = b.pose * norms.reference_point;
    let subspaces = Subspaces::from_contacts(
        &b.contacts,
        r_end,
        &norms.compliance_cholesky,
        config.singular_value_threshold,
    );
    let wrench = desired_wrench(&b.contacts, r_end, subspaces.dim_wrench, norms);
    (subspaces, wrench)
}

/// `w_d` of eqs 20–24 at `ref_point`, `E'_pot`, and whether the unit wrenches cancelled.
pub(super) fn desired_wrench(
    contacts: &[crate::contact::ElementaryContact],
    ref_point: Point3<f64>,
    dim_wrench: usize,
    norms: &Norms,
) -> (Wrench, f64, bool) {
    desired_wrench_of(
        contacts
            .iter()
            .map(|ec| ec.unit_wrench(ref_point).to_vector()),
        ref_point,
        dim_wrench,
        norms,
    )
}

/// [`desired_wrench`] from unit wrenches `[f; τ]` (environment frame, at `ref_point`) that are
/// not all an elementary contact's: eq 20's sum of them, scaled by eq 23 to `E'_pot`.
pub(super) fn desired_wrench_of(
    unit_wrenches: impl Iterator<Item = Vector6>,
    ref_point: Point3<f64>,
    dim_wrench: usize,
    norms: &Norms,
) -> (Wrench, f64, bool) {
    let mut sum = Vector6::zeros();
    let mut parts = 0.0;
    for w in unit_wrenches {
        parts += w.dot(&(norms.compliance * w));
        sum += w; // eq 20
    }
    let e_pot = dim_wrench as f64 * norms.potential_energy; // eq 24
    let q = sum.dot(&(norms.compliance * sum));
    let zero = Wrench::zero(Frame::Environment, ref_point);
    if dim_wrench == 0 {
        return (zero, e_pot, false);
    }
    if q <= 1e-18 * parts {
        return (zero, e_pot, true);
    }
    let s_w = (2.0 * e_pot / q).sqrt(); // eq 23
    (
        Wrench::from_vector(&(sum * s_w), Frame::Environment, ref_point),
        e_pot,
        false,
    )
}

pub(super) fn validate_path(path: &[PathPoint]) -> Result<(), TaskGeneratorError> {
    for (index, p) in path.iter().enumerate() {
        let h = p.pose.to_homogeneous();
        if !h.iter().all(|x| x.is_finite()) {
            return Err(TaskGeneratorError::NonFinitePose { index });
        }
        for (k, ec) in p.contacts.iter().enumerate() {
            let invalid = |reason: String| TaskGeneratorError::InvalidContact {
                pose: index,
                contact: k,
                reason,
            };
            if !ec
                .point
                .iter()
                .chain(ec.normal.iter())
                .all(|x| x.is_finite())
            {
                return Err(invalid("non-finite point or normal".into()));
            }
            let norm = ec.normal.norm();
            if (norm - 1.0).abs() > NORMAL_TOLERANCE {
                return Err(invalid(format!("normal has length {norm}, not 1")));
            }
        }
    }
    Ok(())
}

/// Relative size below which a segment's motion is a rounding error of its poses' coordinates.
pub(super) const DEGENERATE_RELATIVE: f64 = 1e-9;

/// Whether the unit-time body twist `(v_b, w_b)` from `start` is zero up to rounding: its
/// translation within [`DEGENERATE_RELATIVE`] of the pose's scale (its distance from the origin
/// plus the twist length `l_t`, so that a path far from the origin is judged by its own
/// coordinates' precision), and its rotation within [`DEGENERATE_RELATIVE`] rad.
pub(super) fn is_degenerate(
    v_b: &Vector3<f64>,
    w_b: &Vector3<f64>,
    start: &Pose,
    twist_length: f64,
) -> bool {
    let scale = start.translation.vector.norm() + twist_length;
    v_b.norm() <= DEGENERATE_RELATIVE * scale && w_b.norm() <= DEGENERATE_RELATIVE
}

pub(super) fn split(xi: &Vector6) -> (Vector3<f64>, Vector3<f64>) {
    (
        Vector3::new(xi[0], xi[1], xi[2]),
        Vector3::new(xi[3], xi[4], xi[5]),
    )
}

pub(super) fn join(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector6 {
    Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
}

/// The primitives of a segment `a → b` that makes new contacts from a CF in contact, when its
/// force loop closes the gap ([`GeneratorConfig::pure_force_approach`]): those of `b`
/// ([`end_primitives`]), except that each elementary contact of `b` that does not yet hold at
/// `a` (its gap at `a` above `gap_tolerance`) pushes as a pure force along its normal through
/// the reference point, `[n; 0]`, instead of through its contact point. `W` then holds `a`'s
/// contact directions and the new contacts' normals as forces, and no torque the new contacts
/// would carry: the force loop drives the object straight onto them while its orientation stays
/// in `T`, held by the pose loop (a contact point's torque, with no contact yet to balance it,
/// would turn the object through the mount's compliance before it touches). `None` when no
/// contact of `b` is new.
pub(super) fn approach_primitives(
    a: &PathPoint,
    b: &PathPoint,
    norms: &Norms,
    config: &GeneratorConfig,
    gap_tolerance: f64,
) -> Option<(Subspaces, (Wrench, f64, bool))> {
    let r_end = b.pose * norms.reference_point;
    let back = a.pose * b.pose.inverse();
    let is_new = |ec: &crate::contact::ElementaryContact| {
        ec.normal.dot(&((back * ec.point) - ec.point)) > gap_tolerance
    };
    if !b.contacts.iter().any(is_new) {
        return None;
    }
    let unit = |ec: &crate::contact::ElementaryContact| {
        if is_new(ec) {
            let n = ec.normal.into_inner();
            Vector6::new(n.x, n.y, n.z, 0.0, 0.0, 0.0)
        } else {
            ec.unit_wrench(r_end).to_vector()
        }
    };
    let subspaces = Subspaces::from_unit_wrenches(
        b.contacts.iter().map(unit),
        r_end,
        &norms.compliance_cholesky,
        config.singular_value_threshold,
    );
    let wrench = desired_wrench_of(
        b.contacts.iter().map(unit),
        r_end,
        subspaces.dim_wrench,
        norms,
    );
    Some((subspaces, wrench))
}
