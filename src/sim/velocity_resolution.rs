//! From a commanded flange twist to joint velocities: damped least squares, then limits.
//!
//! The hybrid controller (paper §5) outputs a control twist `t_c`; a velocity-controlled arm
//! needs joint velocities. Away from singularities the answer is `q̇ = J⁻¹ t_c`. Near a
//! singularity `J⁻¹` blows up, so [`VelocityResolver`] uses *damped least squares*
//! (Nakamura & Hanafusa 1986, Wampler 1986): with the SVD `J = U Σ Vᵀ`,
//!
//! ```text
//!   q̇ = Σ_i  σ_i / (σ_i² + λ²) · v_i (u_iᵀ t)
//! ```
//!
//! which minimises `|J q̇ − t|² + λ² |q̇|²`. The damping is zero while the smallest singular value
//! `σ_min` is above a threshold `ε`, and grows smoothly as it drops below it (Maciejewski &
//! Klein 1988): `λ² = λ_max² (1 − (σ_min/ε)²)`. So far from singularities the result is the exact
//! inverse (`J q̇ = t`), and at a singularity every gain is bounded by `1 / (2λ_max)`.
//!
//! Then the joint velocity limits are enforced by *uniform scaling*: if some `|q̇_i|` exceeds its
//! limit, the whole vector is multiplied by `s = min_i (limit_i / |q̇_i|) < 1`. The flange then
//! moves along the commanded twist, only slower — clipping joints one by one would bend the
//! motion off the commanded direction, which a contact task cannot afford.
//!
//! The input is a typed [`Twist`]: it must be expressed in [`Frame::RobotBase`] (a twist in
//! another frame is an error, not silently misread), and it is reduced to the flange origin
//! before solving, since that is the point the Jacobian's linear rows refer to. Everything is on
//! the stack (`Matrix6` and its SVD), so a call allocates nothing.
//!
//! ```
//! use cfplan::se3::{Frame, Twist};
//! use cfplan::sim::{Kuka361, VelocityResolver};
//! use nalgebra::Vector3;
//!
//! let arm = Kuka361::default();
//! let q = Kuka361::start_configuration();
//! let flange = arm.forward(&q).translation.vector.into();
//! // 1 cm/s downwards at the flange, expressed in the robot base frame.
//! let t = Twist::new(Vector3::new(0.0, 0.0, -0.01), Vector3::zeros(), Frame::RobotBase, flange);
//! let r = VelocityResolver::default().resolve_at(&arm, &q, &t).unwrap();
//! assert_eq!(r.scale, 1.0);
//! assert_eq!(r.damping, 0.0);
//! ```

use nalgebra::{Point3, Vector3};

use super::kuka361::{JOINTS, Kuka361};
use crate::se3::{Frame, Matrix6, Twist, Vector6};

/// Tuning of the damped least-squares solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DlsParams {
    /// `ε`: below this smallest singular value of `J`, damping is switched on.
    pub sigma_threshold: f64,
    /// `λ_max`: the damping reached at an exact singularity.
    pub max_damping: f64,
}

impl Default for DlsParams {
    fn default() -> Self {
        Self {
            sigma_threshold: 0.05,
            max_damping: 0.05,
        }
    }
}

/// Why a twist could not be turned into joint velocities.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum ResolveError {
    /// The twist is expressed in another frame than the robot base frame.
    #[error(
        "control twist is expressed in {got:?}, but the arm resolves twists in {expected:?}; \
         re-express it first (Twist::expressed_in)"
    )]
    FrameMismatch {
        /// The frame required.
        expected: Frame,
        /// The frame the twist came in.
        got: Frame,
    },
    /// An input (twist, reference point, joint position or velocity, time step) is NaN or
    /// infinite.
    #[error("non-finite {what}; refusing to command the arm")]
    NonFinite {
        /// Which input.
        what: &'static str,
    },
}

/// The joint velocities for one control twist, with what was done to get them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resolution {
    /// Joint velocities (rad/s), within the limits.
    pub qdot: [f64; JOINTS],
    /// The uniform factor applied for the velocity limits (`1` when none was hit).
    pub scale: f64,
    /// The damping `λ` used (`0` away from singularities).
    pub damping: f64,
    /// The smallest singular value of `J`.
    pub sigma_min: f64,
}

/// Damped least-squares velocity resolution with uniform velocity-limit scaling.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct VelocityResolver {
    /// DLS tuning.
    pub params: DlsParams,
}

/// Scales `qdot` uniformly so that `|qdot_i| ≤ limits[i]`; returns the scaled vector and the
/// factor (`1` when already within the limits). Direction is preserved.
pub fn scale_to_limits(qdot: &[f64; JOINTS], limits: &[f64; JOINTS]) -> ([f64; JOINTS], f64) {
    let mut scale = 1.0f64;
    for (v, l) in qdot.iter().zip(limits) {
        let a = v.abs();
        if a > *l {
            scale = scale.min(l / a);
        }
    }
    if scale < 1.0 {
        (qdot.map(|v| v * scale), scale)
    } else {
        (*qdot, 1.0)
    }
}

impl VelocityResolver {
    /// A resolver with the given tuning.
    pub fn new(params: DlsParams) -> Self {
        Self { params }
    }

    /// The damping `λ` for a smallest singular value `sigma_min`.
    pub fn damping_for(&self, sigma_min: f64) -> f64 {
        let eps = self.params.sigma_threshold;
        if sigma_min >= eps {
            0.0
        } else {
            let r = sigma_min / eps;
            self.params.max_damping * (1.0 - r * r).sqrt()
        }
    }

    /// Resolves `twist` with the Jacobian `jacobian` of a chain whose flange origin is
    /// `flange_origin` (both in the robot base frame), under `limits` (rad/s).
    ///
    /// `twist` must be expressed in [`Frame::RobotBase`]; it may be reduced to any point, it is
    /// reduced to `flange_origin` here.
    pub fn resolve(
        &self,
        jacobian: &Matrix6,
        flange_origin: &Point3<f64>,
        twist: &Twist,
        limits: &[f64; JOINTS],
    ) -> Result<Resolution, ResolveError> {
        if twist.frame != Frame::RobotBase {
            return Err(ResolveError::FrameMismatch {
                expected: Frame::RobotBase,
                got: twist.frame,
            });
        }
        if !twist.is_finite() {
            return Err(ResolveError::NonFinite { what: "twist" });
        }
        if !flange_origin.iter().all(|c| c.is_finite()) || !jacobian.iter().all(|c| c.is_finite()) {
            return Err(ResolveError::NonFinite {
                what: "arm configuration",
            });
        }
        let t: Vector6 = twist.reduced_to(*flange_origin).to_vector();

        // σ_min from the eigenvalues of J Jᵀ (= σ²); then the damped least-squares solution
        // q̇ = Jᵀ (J Jᵀ + λ² I)⁻¹ t = V diag(σ/(σ²+λ²)) Uᵀ t by Cholesky. nalgebra's SVD is
        // not used: it can fail to recompose near singular matrices (see `crate::linalg`).
        let gram = jacobian * jacobian.transpose();
        let sigma_min = sigma_min_of_gram(&gram);
        let lambda = self.damping_for(sigma_min);
        let damped = gram + Matrix6::identity() * (lambda * lambda);
        let raw = match damped.cholesky() {
            Some(ch) => jacobian.tr_mul(&ch.solve(&t)),
            // Only when J is exactly singular and no damping applies: nothing sensible to do.
            None => Vector6::zeros(),
        };
        let raw: [f64; JOINTS] = raw.into();
        let (qdot, scale) = scale_to_limits(&raw, limits);
        Ok(Resolution {
            qdot,
            scale,
            damping: lambda,
            sigma_min,
        })
    }

    /// Resolves `twist` for `arm` at configuration `q` (computes `J(q)` and the flange origin).
    pub fn resolve_at(
        &self,
        arm: &Kuka361,
        q: &[f64; JOINTS],
        twist: &Twist,
    ) -> Result<Resolution, ResolveError> {
        if !q.iter().all(|c| c.is_finite()) {
            return Err(ResolveError::NonFinite {
                what: "joint position",
            });
        }
        let chain = arm.chain(q);
        self.resolve(
            &chain.jacobian(),
            &chain.flange_origin,
            twist,
            &arm.params.qdot_max,
        )
    }
}

/// The smallest singular value of `J` from its Gram matrix `J Jᵀ` (its eigenvalues are `σ²`).
pub fn sigma_min_of_gram(gram: &Matrix6) -> f64 {
    gram.symmetric_eigenvalues().min().max(0.0).sqrt()
}

/// `J q̇` as a [`Twist`] in the robot base frame at `flange_origin`.
pub fn twist_of(jacobian: &Matrix6, flange_origin: &Point3<f64>, qdot: &[f64; JOINTS]) -> Twist {
    let t = jacobian * Vector6::from(*qdot);
    Twist::new(
        Vector3::new(t[0], t[1], t[2]),
        Vector3::new(t[3], t[4], t[5]),
        Frame::RobotBase,
        *flange_origin,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::kuka361::tests::regular_q;
    use proptest::prelude::*;

    const NO_LIMITS: [f64; JOINTS] = [f64::INFINITY; JOINTS];

    fn vec6(max: f64) -> impl Strategy<Value = Vector6> {
        proptest::array::uniform6(-max..max).prop_map(Vector6::from)
    }

    fn base_twist(t: &Vector6, at: Point3<f64>) -> Twist {
        Twist::from_vector(t, Frame::RobotBase, at)
    }

    proptest! {
        #[test]
        fn exact_inverse_away_from_singularities(q in regular_q(), t in vec6(0.05)) {
            let arm = Kuka361::default();
            let c = arm.chain(&q);
            let j = c.jacobian();
            prop_assume!(j.svd(false, false).singular_values.min() > 0.06);
            let r = VelocityResolver::default()
                .resolve(&j, &c.flange_origin, &base_twist(&t, c.flange_origin), &NO_LIMITS)
                .unwrap();
            prop_assert_eq!(r.damping, 0.0);
            let back = twist_of(&j, &c.flange_origin, &r.qdot).to_vector();
            prop_assert!((back - t).norm() < 1e-10 * (1.0 + t.norm()), "{back} vs {t}");
        }

        #[test]
        fn twist_at_another_point_is_reduced_to_the_flange(
            q in regular_q(), t in vec6(0.05), p in proptest::array::uniform3(-2.0f64..2.0)
        ) {
            let arm = Kuka361::default();
            let c = arm.chain(&q);
            let at_p = base_twist(&t, Point3::from(p));
            let res = VelocityResolver::default();
            let a = res.resolve_at(&arm, &q, &at_p).unwrap();
            let b = res.resolve_at(&arm, &q, &at_p.reduced_to(c.flange_origin)).unwrap();
            for i in 0..JOINTS {
                prop_assert!((a.qdot[i] - b.qdot[i]).abs() < 1e-9);
            }
        }

        #[test]
        fn limits_hold_and_direction_is_preserved(q in regular_q(), t in vec6(3.0)) {
            let arm = Kuka361::default();
            let c = arm.chain(&q);
            let j = c.jacobian();
            let tw = base_twist(&t, c.flange_origin);
            let res = VelocityResolver::default();
            let free = res.resolve(&j, &c.flange_origin, &tw, &NO_LIMITS).unwrap();
            let lim = res.resolve(&j, &c.flange_origin, &tw, &arm.params.qdot_max).unwrap();
            let max = lim.qdot.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            prop_assert!(max <= 1.0 + 1e-12);
            let free_max = free.qdot.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if free_max > 1.0 {
                prop_assert!((max - 1.0).abs() < 1e-12, "the limiting joint runs at its limit");
                prop_assert!((lim.scale - 1.0 / free_max).abs() < 1e-12);
            } else {
                prop_assert_eq!(lim.scale, 1.0);
            }
            for i in 0..JOINTS {
                prop_assert!((lim.qdot[i] - lim.scale * free.qdot[i]).abs() < 1e-12);
            }
            // The flange moves along the commanded twist, scaled (exact when undamped).
            if free.damping == 0.0 {
                let back = twist_of(&j, &c.flange_origin, &lim.qdot).to_vector();
                prop_assert!((back - t * lim.scale).norm() < 1e-9 * (1.0 + t.norm()));
            }
        }
    }

    #[test]
    fn bounded_at_the_stretched_arm_with_aligned_wrist() {
        // q = 0: arm stretched upwards and joints 1, 4, 6 coaxial — J has rank 4.
        let arm = Kuka361::default();
        let q = [0.0; JOINTS];
        let c = arm.chain(&q);
        let j = c.jacobian();
        let res = VelocityResolver::default();
        let lmax = res.params.max_damping;
        for t in [
            Vector6::new(0.0, 0.0, 0.1, 0.0, 0.0, 0.0), // along the stretched arm
            Vector6::new(0.1, 0.0, 0.0, 0.0, 0.0, 0.0), // sideways
            Vector6::new(0.0, 0.0, 0.0, 0.3, 0.0, 0.3),
            Vector6::new(0.05, -0.02, 0.1, 0.1, 0.2, -0.3),
        ] {
            let r = res
                .resolve(
                    &j,
                    &c.flange_origin,
                    &base_twist(&t, c.flange_origin),
                    &NO_LIMITS,
                )
                .unwrap();
            assert!(r.sigma_min < 1e-9);
            assert!((r.damping - lmax).abs() < 1e-9);
            let n = Vector6::from(r.qdot).norm();
            assert!(
                n.is_finite() && n <= t.norm() / (2.0 * lmax) * (1.0 + 1e-9),
                "{n}"
            );
            // Damped least squares never moves against the command.
            let back = twist_of(&j, &c.flange_origin, &r.qdot).to_vector();
            assert!(back.dot(&t) >= -1e-12);
        }
    }

    #[test]
    fn continuous_when_approaching_a_wrist_singularity() {
        // Hand bend q5 → 0 at the start pose aligns axes 4 and 6.
        let arm = Kuka361::default();
        let res = VelocityResolver::default();
        let mut prev: Option<[f64; JOINTS]> = None;
        for k in 0..=200 {
            let mut q = Kuka361::start_configuration();
            q[4] = 0.2 * (1.0 - k as f64 / 200.0);
            let c = arm.chain(&q);
            let t = base_twist(
                &Vector6::new(0.01, 0.0, 0.0, 0.0, 0.05, 0.0),
                c.flange_origin,
            );
            let r = res.resolve_at(&arm, &q, &t).unwrap();
            assert!(r.qdot.iter().all(|v| v.is_finite() && v.abs() <= 1.0));
            if let Some(p) = prev {
                let jump = (Vector6::from(p) - Vector6::from(r.qdot)).norm();
                assert!(jump < 0.2, "jump {jump} at step {k}");
            }
            prev = Some(r.qdot);
        }
    }

    #[test]
    fn frame_mismatch_and_non_finite_inputs_are_errors() {
        let arm = Kuka361::default();
        let q = Kuka361::start_configuration();
        let res = VelocityResolver::default();
        let t = Twist::zero(Frame::Environment, Point3::origin());
        assert_eq!(
            res.resolve_at(&arm, &q, &t),
            Err(ResolveError::FrameMismatch {
                expected: Frame::RobotBase,
                got: Frame::Environment
            })
        );
        let mut nan = Twist::zero(Frame::RobotBase, Point3::origin());
        nan.linear.y = f64::NAN;
        assert!(matches!(
            res.resolve_at(&arm, &q, &nan),
            Err(ResolveError::NonFinite { .. })
        ));
        let mut bad_q = q;
        bad_q[2] = f64::INFINITY;
        let ok = Twist::zero(Frame::RobotBase, Point3::origin());
        assert!(matches!(
            res.resolve_at(&arm, &bad_q, &ok),
            Err(ResolveError::NonFinite { .. })
        ));
        assert!(res.resolve_at(&arm, &q, &ok).is_ok());
        // The message tells the caller what to do.
        let msg = res.resolve_at(&arm, &q, &t).unwrap_err().to_string();
        assert!(msg.contains("expressed_in"), "{msg}");
    }

    #[test]
    fn damping_grows_smoothly_below_the_threshold() {
        let res = VelocityResolver::default();
        assert_eq!(res.damping_for(0.05), 0.0);
        assert_eq!(res.damping_for(1.0), 0.0);
        assert!((res.damping_for(0.0) - 0.05).abs() < 1e-15);
        let mut last = 0.0;
        for k in (0..50).rev() {
            let d = res.damping_for(k as f64 * 0.001);
            assert!(d >= last);
            last = d;
        }
    }
}
