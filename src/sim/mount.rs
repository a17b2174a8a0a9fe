//! [`Mount`]: the flexible mounting part between the robot's flange and the manipulated object.
//!
//! The paper's set-up (§7.1) puts a compliant part between the flange and the object, so that
//! a position error of the velocity-controlled robot turns into a moderate contact force
//! instead of a crash. cfplan models it as a **6-DOF linear spring** of stiffness `K_c`
//! (6×6, symmetric positive definite; the default is eq 56,
//! `diag(50·10³ N/m ×3, 10³ N·m/rad ×3)`, [`eq56_stiffness`]). The plant knows no controller: a
//! controller that needs the mount's compliance reads it from [`Mount::stiffness`].
//!
//! # Geometry
//!
//! * `F` — the flange pose in the environment frame.
//! * `G` — the *nominal offset*: the object's pose relative to the flange when the spring is
//!   unloaded. The unloaded ("nominal") object pose is `N = F·G`.
//! * `X` — the actual object pose (environment frame). The spring's **deflection** is the body
//!   twist `δ = log(N⁻¹ X) = [δp; δθ]`, in the object's own frame at the object's reference
//!   point (its origin). It is small (about a millimetre or a milliradian per 50 N or 1 N·m).
//!
//! # Wrench and sign
//!
//! The spring stores `E = ½ δᵀ K_c δ`; `K_c` acts on `δ` in object body coordinates at the
//! object's origin (with the isotropic default the frame does not matter, the point does). The
//! wrench that **the mount (flange side) exerts on the object** is minus the energy's gradient
//! for a body perturbation `X → X exp(ε)` of the object,
//! `w_s = −J_r(δ)⁻ᵀ (K_c δ + D δ̇)` (body coordinates, object origin; `J_r` the SE(3) right
//! Jacobian, `≈ I` for these small deflections; `D` an optional damping, zero by default), which
//! [`Mount::spring_wrench`] re-expresses in the environment frame, still reduced to the object
//! origin. If the object is pushed up by 1 mm from its nominal pose, `δp = +1 mm ẑ` and the
//! mount pulls it down with 50 N. By Newton's third law the object pushes the flange with
//! `−w_s`. Using the exact gradient makes the mount wrench equal minus the contact wrench of
//! the [quasi-static solve](super::contact) to solver precision, not only to `O(|δ|)`.

use nalgebra::linalg::Cholesky;
use nalgebra::{Point3, Vector3};

use crate::se3::{Frame, Matrix6, Pose, Vector6, Wrench, log, right_jacobian};

/// Why a [`Mount`] was rejected.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum MountError {
    /// The stiffness is not finite, not symmetric or not positive definite.
    #[error("mount stiffness must be a finite symmetric positive definite 6×6 matrix")]
    BadStiffness,
    /// The damping is not finite, not symmetric or not positive semi-definite.
    #[error("mount damping must be a finite symmetric positive semi-definite 6×6 matrix")]
    BadDamping,
    /// The nominal offset has a non-finite coordinate.
    #[error("mount offset is not finite")]
    BadOffset,
}

/// A 6-DOF spring (with optional damping) joining the flange to the object. See the
/// [module docs](self) for the frames and the sign.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mount {
    stiffness: Matrix6,
    damping: Matrix6,
    offset: Pose,
}

/// The stiffness `K_c` of the paper's flexible mount (eq 56, printed there as `C_c`):
/// `diag(50·10³ N/m ×3, 10³ N·m/rad ×3)`, object body coordinates at the object origin. This is
/// the one place the number is written; DESIGN.md §6 explains why it is a stiffness.
pub fn eq56_stiffness() -> Matrix6 {
    Matrix6::from_diagonal(&Vector6::new(50e3, 50e3, 50e3, 1e3, 1e3, 1e3))
}

fn symmetric_finite(m: &Matrix6) -> bool {
    m.iter().all(|x| x.is_finite()) && (m - m.transpose()).amax() <= 1e-9 * (1.0 + m.amax())
}

impl Mount {
    /// A mount of stiffness `stiffness` (`K_c`, SPD, body coordinates at the object origin),
    /// no damping, and nominal offset `offset` (`G`, the object pose in the flange frame when
    /// unloaded).
    pub fn new(stiffness: Matrix6, offset: Pose) -> Result<Self, MountError> {
        if !symmetric_finite(&stiffness) || Cholesky::new(stiffness).is_none() {
            return Err(MountError::BadStiffness);
        }
        let finite = offset.translation.vector.iter().all(|x| x.is_finite())
            && offset.rotation.coords.iter().all(|x| x.is_finite());
        if !finite {
            return Err(MountError::BadOffset);
        }
        Ok(Self {
            stiffness,
            damping: Matrix6::zeros(),
            offset,
        })
    }

    /// A mount of the paper's stiffness ([`eq56_stiffness`]), no damping, and nominal offset
    /// `offset`.
    pub fn paper(offset: Pose) -> Result<Self, MountError> {
        Self::new(eq56_stiffness(), offset)
    }

    /// The same mount with viscous damping `damping` (`D`, symmetric positive semi-definite,
    /// N·s/m and N·m·s/rad, body coordinates at the object origin).
    pub fn with_damping(mut self, damping: Matrix6) -> Result<Self, MountError> {
        let psd = Cholesky::new(damping + Matrix6::identity() * 1e-12 * (1.0 + damping.amax()));
        if !symmetric_finite(&damping) || psd.is_none() {
            return Err(MountError::BadDamping);
        }
        self.damping = damping;
        Ok(self)
    }

    /// `K_c`.
    pub fn stiffness(&self) -> &Matrix6 {
        &self.stiffness
    }

    /// `D` (zero unless set with [`with_damping`](Self::with_damping)).
    pub fn damping(&self) -> &Matrix6 {
        &self.damping
    }

    /// `G`: the object's pose in the flange frame when the spring is unloaded.
    pub fn offset(&self) -> &Pose {
        &self.offset
    }

    /// `N = F·G`: where the object would be, for flange pose `flange` (environment frame), with
    /// an unloaded spring.
    pub fn nominal_pose(&self, flange: &Pose) -> Pose {
        flange * self.offset
    }

    /// `δ = log((F·G)⁻¹ X)`: the deflection of object pose `object` from the nominal pose for
    /// flange pose `flange` (body coordinates of the object, at its origin).
    pub fn deflection(&self, flange: &Pose, object: &Pose) -> Vector6 {
        log(&(self.nominal_pose(flange).inverse() * object))
    }

    /// `½ δᵀ K_c δ` (J) for a deflection `delta`.
    pub fn energy(&self, delta: &Vector6) -> f64 {
        0.5 * delta.dot(&(self.stiffness * delta))
    }

    /// `−J_r(δ)⁻ᵀ (K_c δ + D δ̇)` in body coordinates at the object origin: the wrench the mount
    /// exerts on the object, for deflection `delta` and deflection rate `delta_rate` (units of δ
    /// per second).
    pub fn body_wrench(&self, delta: &Vector6, delta_rate: &Vector6) -> Vector6 {
        let g = self.stiffness * delta + self.damping * delta_rate;
        match right_jacobian(delta).transpose().try_inverse() {
            Some(m) => -(m * g),
            None => -g,
        }
    }

    /// The wrench the mount exerts **on the object** at pose `object`, for flange pose `flange`
    /// and deflection rate `delta_rate`: expressed in [`Frame::Environment`], reduced to the
    /// object origin.
    pub fn spring_wrench(&self, flange: &Pose, object: &Pose, delta_rate: &Vector6) -> Wrench {
        let delta = self.deflection(flange, object);
        body_to_environment(object, &self.body_wrench(&delta, delta_rate))
    }
}

/// Re-expresses a wrench `[f; τ]` given in the body coordinates of `pose` at its origin in the
/// environment frame, reduced to the same point (the pose's origin).
pub(crate) fn body_to_environment(pose: &Pose, w: &Vector6) -> Wrench {
    let r = pose.rotation;
    Wrench::new(
        r * Vector3::new(w[0], w[1], w[2]),
        r * Vector3::new(w[3], w[4], w[5]),
        Frame::Environment,
        Point3::from(pose.translation.vector),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::se3::exp;
    use nalgebra::{Translation3, UnitQuaternion};

    #[test]
    fn pushing_the_object_up_makes_the_mount_pull_it_down() {
        let g = Pose::from_parts(Translation3::new(0.0, 0.0, 0.2), UnitQuaternion::identity());
        let m = Mount::paper(g).unwrap();
        let f = Pose::from_parts(
            Translation3::new(0.3, 0.1, 0.5),
            UnitQuaternion::from_euler_angles(3.0, 0.2, -0.4),
        );
        let n = m.nominal_pose(&f);
        // 1 mm along +z of the environment.
        let x = Pose::from_parts(
            Translation3::new(0.0, 0.0, 1e-3),
            UnitQuaternion::identity(),
        ) * n;
        let w = m.spring_wrench(&f, &x, &Vector6::zeros());
        assert!((w.force - Vector3::new(0.0, 0.0, -50.0)).norm() < 1e-9);
        assert!(w.torque.norm() < 1e-9);
        assert_eq!(w.ref_point, Point3::from(x.translation.vector));
        assert!((m.energy(&m.deflection(&f, &x)) - 0.025).abs() < 1e-12);
    }

    #[test]
    fn a_small_rotation_gives_the_restoring_torque() {
        let m = Mount::paper(Pose::identity()).unwrap();
        let d = Vector6::new(0.0, 0.0, 0.0, 2e-3, 0.0, 0.0);
        let x = exp(&d);
        let w = m.spring_wrench(&Pose::identity(), &x, &Vector6::zeros());
        // J_r⁻ᵀ only couples rotation into rotation here (no translation), and ω is its own
        // eigenvector, so the torque is exactly −K_r δθ.
        assert!((w.torque - Vector3::new(-2.0, 0.0, 0.0)).norm() < 1e-9);
    }

    #[test]
    fn bad_matrices_are_rejected() {
        let mut k = eq56_stiffness();
        k[(0, 0)] = -1.0;
        assert_eq!(
            Mount::new(k, Pose::identity()),
            Err(MountError::BadStiffness)
        );
        let m = Mount::new(Matrix6::identity(), Pose::identity()).unwrap();
        assert!(m.with_damping(-Matrix6::identity()).is_err());
        assert!(m.with_damping(Matrix6::identity()).is_ok());
    }
}
