//! Projection of a pose onto a contact formation's manifold by Newton steps (DESIGN §5).
//!
//! As in OMPL's `ProjectedStateSpace` (Kingston, Moll & Kavraki), a pose `X` is pulled onto
//! the implicit manifold `r(X) = 0` of a CF's [`Constraints`] by Gauss–Newton steps with the
//! Jacobian's pseudo-inverse:
//!
//! ```text
//! repeat:  r = r(X);  if ‖r‖∞ < tol: done
//!          δ = −J⁺ r   (minimum-norm least-squares step)
//!          X ← X ⊕ δ   (crate::contact::perturb: p += δp, R ← exp(δθ) R)
//! ```
//!
//! **Scaling.** "Minimum norm" needs a metric on `δ = [δp; δθ]`, and metres and radians do not
//! compare. The step minimises `‖δp‖² + L²‖δθ‖²` with `L` the moving object's characteristic
//! length ([`Constraints::length`], its bounding-box diagonal): a rotation is counted by the
//! distance a point at distance `L` from the origin moves. Concretely `J_s = J·diag(1,1,1,1/L,
//! 1/L,1/L)`, `δ_s = −J_s⁺ r`, `δ = diag(1,1,1,1/L,1/L,1/L)·δ_s`.
//!
//! **Pseudo-inverse.** `J` is often rank deficient (several PCs constraining the same
//! direction, e.g. edge-face + face-face on one face), and nalgebra's SVD returns wrong factors
//! then (issues #1072, #1172). So `J_s⁺ r = Σ_{σ_i > τσ_1} v_i (v_iᵀ J_sᵀ r)/σ_i²` is taken from
//! the eigenvectors `v_i` and eigenvalues `σ_i²` of the 6×6 Gram matrix `J_sᵀ J_s`.
//!
//! **Step limit.** A step is shortened (as a whole, keeping its direction) so that `‖δp‖ ≤ L`
//! and `‖δθ‖ ≤` [`ProjectionOptions::max_rotation_step`]; this keeps Newton from jumping to a
//! far branch of the manifold when started far from it.
//!
//! **Result.** [`project`] returns the converged [`Projection`] (pose, `‖r‖∞`, iteration
//! count; a pose already on the manifold converges in 0 iterations and is returned unchanged),
//! or [`ProjectionError::NotConverged`] with the best residual reached. Face-face orientation
//! (anti-parallel normals) and inequalities are not checked: see
//! [`Constraints::wrong_side_face_faces`].
//!
//! ## Example
//!
//! ```
//! use cfplan::contact::{Constraints, ContactFormation, ProjectionOptions, project};
//! use cfplan::model::Polyhedron;
//! use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
//!
//! let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/models");
//! let cube = Polyhedron::load(format!("{dir}/cube_0.25.json")).unwrap();
//! let corner = Polyhedron::load(format!("{dir}/corner.json")).unwrap();
//! let cf = ContactFormation::parse(
//!     "{face-face(bottom,floor), face-face(side_nx,wall_x)}", &cube, &corner).unwrap();
//! let c = Constraints::new(&cf, &cube, &corner).unwrap();
//! // A pose a few cm and degrees off: projected onto the 1-dimensional manifold (slide along y).
//! let start = Isometry3::from_parts(
//!     Translation3::new(0.15, 0.5, 0.1),
//!     UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.05),
//! );
//! let p = project(&c, &start, &ProjectionOptions::default()).unwrap();
//! assert!(c.residual(&p.pose).unwrap().amax() < 1e-10);
//! assert_eq!(c.manifold_dimension(&p.pose).unwrap(), 1);
//! ```

use nalgebra::{DMatrix, DVector};

use crate::se3::{Pose, Vector6};

use super::constraint::{Constraints, RANK_TOLERANCE, perturb, scaled_gram_svd};
use super::error::ContactError;

/// Tuning of [`project`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProjectionOptions {
    /// Converged when `‖r‖∞ < relative_tolerance · L` (m; `L` = [`Constraints::length`]).
    pub relative_tolerance: f64,
    /// The most Newton steps taken.
    pub max_iterations: usize,
    /// Relative singular-value threshold of the pseudo-inverse.
    pub rank_tolerance: f64,
    /// The largest rotation of one step (rad).
    pub max_rotation_step: f64,
}

impl Default for ProjectionOptions {
    /// `1e-10` relative tolerance, 50 iterations, [`RANK_TOLERANCE`], 0.5 rad steps.
    fn default() -> Self {
        ProjectionOptions {
            relative_tolerance: 1e-10,
            max_iterations: 50,
            rank_tolerance: RANK_TOLERANCE,
            max_rotation_step: 0.5,
        }
    }
}

/// A pose on the manifold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projection {
    /// The projected pose.
    pub pose: Pose,
    /// `‖r‖∞` at [`pose`](Self::pose) (m), below the tolerance.
    pub residual: f64,
    /// The Newton steps taken (0 when the start was already on the manifold).
    pub iterations: usize,
}

/// Why [`project`] gave no pose on the manifold.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProjectionError {
    /// The iteration cap was reached, or the steps stalled, above the tolerance — typically a
    /// geometrically impossible CF, or a start too far from the manifold.
    #[error(
        "projection did not converge: residual {residual:.3e} m after {iterations} iterations \
         (tolerance {tolerance:.3e} m)"
    )]
    NotConverged {
        /// The smallest `‖r‖∞` reached (m).
        residual: f64,
        /// The steps taken.
        iterations: usize,
        /// The tolerance asked for (m).
        tolerance: f64,
        /// The pose with the smallest residual.
        best: Pose,
    },
    /// The constraints could not be evaluated (parallel edges of an edge-edge PC, a
    /// non-finite pose).
    #[error("projection failed: {0}")]
    Constraint(#[from] ContactError),
}

/// Projects `start` onto the manifold of `constraints` by Newton steps with the scaled
/// pseudo-inverse (see the module docs).
pub fn project(
    constraints: &Constraints,
    start: &Pose,
    options: &ProjectionOptions,
) -> Result<Projection, ProjectionError> {
    let length = constraints.length();
    let tolerance = options.relative_tolerance * length;
    let max_rot = if options.max_rotation_step > 0.0 {
        options.max_rotation_step
    } else {
        0.5
    };
    let mut pose = *start;
    let mut r = DVector::zeros(0);
    let mut j = DMatrix::zeros(0, 6);
    let mut best = (f64::INFINITY, pose);
    let mut iterations = 0;
    loop {
        constraints.evaluate_into(&pose, &mut r, &mut j)?;
        let norm = r.amax();
        if !norm.is_finite() {
            break;
        }
        if norm < best.0 {
            best = (norm, pose);
        }
        if norm < tolerance {
            return Ok(Projection {
                pose,
                residual: norm,
                iterations,
            });
        }
        if iterations >= options.max_iterations {
            break;
        }
        // J_sᵀ r, with J_s = J S.
        let (v, s) = scaled_gram_svd(&j, length);
        let mut jtr = Vector6::zeros();
        for c in 0..6 {
            let sc = if c < 3 { 1.0 } else { 1.0 / length };
            jtr[c] = sc * j.column(c).dot(&r);
        }
        let cut = options.rank_tolerance * s[0];
        let mut step = Vector6::zeros();
        for i in 0..6 {
            if s[i] > cut && s[i] > 0.0 {
                let vi = v.column(i);
                step -= vi * (vi.dot(&jtr) / (s[i] * s[i]));
            }
        }
        for c in 3..6 {
            step[c] /= length;
        }
        let dp = step.fixed_rows::<3>(0).norm();
        let dth = step.fixed_rows::<3>(3).norm();
        let shrink = (length / dp).min(max_rot / dth).min(1.0);
        if !shrink.is_finite()
            || !step.iter().all(|x| x.is_finite())
            || dp + dth * length <= f64::EPSILON * length
        {
            break; // no step: stalled (e.g. inconsistent equations at a least-squares point)
        }
        pose = perturb(&pose, &(step * shrink));
        iterations += 1;
    }
    Err(ProjectionError::NotConverged {
        residual: best.0,
        iterations,
        tolerance,
        best: best.1,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::ContactFormation;
    use crate::contact::constraint::tests::table_1;
    use crate::contact::test_models::{corner, cube};
    use crate::se3::pose_distance;
    use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
    use proptest::prelude::*;

    #[test]
    fn compliant_poses_project_in_zero_iterations() {
        let (a, b) = (cube(), corner());
        for (cf, x, _) in table_1() {
            let c = Constraints::new(&cf, &a, &b).unwrap();
            let p = project(&c, &x, &ProjectionOptions::default()).unwrap();
            assert_eq!(p.iterations, 0, "{cf}");
            assert_eq!(p.pose, x, "{cf}");
        }
    }

    #[test]
    fn impossible_formation_reports_not_converged() {
        let (a, b) = (cube(), corner());
        let cf = ContactFormation::parse("{face-face(top,floor), face-face(bottom,floor)}", &a, &b)
            .unwrap();
        let c = Constraints::new(&cf, &a, &b).unwrap();
        let start = Isometry3::from_parts(
            Translation3::new(0.5, 0.5, 0.3),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.2),
        );
        match project(&c, &start, &ProjectionOptions::default()) {
            Err(ProjectionError::NotConverged { residual, .. }) => {
                assert!(residual > 0.1, "residual {residual}");
            }
            other => panic!("expected NotConverged, got {other:?}"),
        }
    }

    #[test]
    fn non_finite_start_is_an_error() {
        let (a, b) = (cube(), corner());
        let cf = ContactFormation::parse("{face-face(bottom,floor)}", &a, &b).unwrap();
        let c = Constraints::new(&cf, &a, &b).unwrap();
        let mut x = Pose::identity();
        x.translation.vector.z = f64::INFINITY;
        assert!(matches!(
            project(&c, &x, &ProjectionOptions::default()),
            Err(ProjectionError::Constraint(ContactError::NonFinitePose))
        ));
    }

    #[test]
    fn step_is_minimum_norm() {
        // Off the floor by 1 cm and shifted sideways: the projection moves only along z (the
        // free directions x, y and the yaw are left alone), in one step.
        let (a, b) = (cube(), corner());
        let cf = ContactFormation::parse("{face-face(bottom,floor)}", &a, &b).unwrap();
        let c = Constraints::new(&cf, &a, &b).unwrap();
        let start = Isometry3::from_parts(
            Translation3::new(0.53, 0.48, 0.135),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.3),
        );
        let p = project(&c, &start, &ProjectionOptions::default()).unwrap();
        assert_eq!(p.iterations, 1);
        let t = p.pose.translation.vector;
        assert!((t - Vector3::new(0.53, 0.48, 0.125)).amax() < 1e-12, "{t}");
        assert!(p.pose.rotation.angle_to(&start.rotation) < 1e-12);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Poses a few cm and degrees off a Table 1 configuration project back onto its
        /// manifold, close to where they started, with the cube on the right side of its faces.
        #[test]
        fn perturbed_poses_project_onto_every_table_1_manifold(
            which in 0usize..5,
            dp in prop::array::uniform3(-0.04f64..0.04),
            dth in prop::array::uniform3(-6f64..6.0),
        ) {
            let (a, b) = (cube(), corner());
            let (cf, x0, _) = table_1().swap_remove(which);
            let c = Constraints::new(&cf, &a, &b).unwrap();
            let d = Vector6::new(
                dp[0], dp[1], dp[2],
                dth[0].to_radians(), dth[1].to_radians(), dth[2].to_radians(),
            );
            let start = perturb(&x0, &d);
            let opts = ProjectionOptions::default();
            let p = project(&c, &start, &opts).unwrap();
            let tol = opts.relative_tolerance * c.length();
            prop_assert!(p.residual < tol);
            prop_assert!(c.residual(&p.pose).unwrap().amax() < tol);
            prop_assert!(p.iterations <= 10, "{} iterations", p.iterations);
            prop_assert!(c.wrong_side_face_faces(&p.pose).is_empty());
            let (dt, dr) = pose_distance(&start, &p.pose);
            prop_assert!(dt < 0.15 && dr < 0.3, "moved {dt} m, {dr} rad");
        }

        /// A single PC of any kind is reached from random poses anywhere near the corner
        /// (edge-edge may instead meet its parallel singularity, which is a typed error).
        #[test]
        fn single_pcs_project_from_random_poses(
            kind in prop::sample::select(crate::contact::PcKind::ALL.to_vec()),
            i in 0usize..64, k in 0usize..64,
            p in prop::array::uniform3(-1.0f64..1.0),
            w in prop::array::uniform3(-2.0f64..2.0),
        ) {
            let (a, b) = (cube(), corner());
            let pick = |m: &crate::model::Polyhedron, dim: usize, i: usize| match dim {
                2 => crate::model::FeatureId::Face(i % m.faces().len()),
                1 => crate::model::FeatureId::Edge(i % m.edges().len()),
                _ => crate::model::FeatureId::Vertex(i % m.vertices().len()),
            };
            let (da, db) = kind.dimensions();
            let pc = crate::contact::PrincipalContact::new(kind, pick(&a, da, i), pick(&b, db, k))
                .unwrap();
            let c = Constraints::new(&ContactFormation::new([pc]), &a, &b).unwrap();
            let start = Isometry3::from_parts(
                Translation3::new(p[0], p[1], p[2]),
                crate::se3::so3::exp(&Vector3::new(w[0], w[1], w[2])),
            );
            match project(&c, &start, &ProjectionOptions::default()) {
                Ok(r) => prop_assert!(c.residual(&r.pose).unwrap().amax() < 1e-10 * c.length()),
                Err(ProjectionError::Constraint(ContactError::ParallelEdges { .. }))
                    if kind == crate::contact::PcKind::EdgeEdge => {}
                Err(e) => prop_assert!(false, "{pc}: {e}"),
            }
        }
    }
}
