//! [`Measurement`]: what a real controller knows at a tick, and [`estimate_pose`], the object
//! pose it can infer from the kinematics and the wrench through the mount's compliance.

use nalgebra::{Point3, Vector3};

use crate::se3::{Matrix6, Pose, Twist, Vector6, Wrench, exp, right_jacobian};

/// One tick's measurements, all in the environment frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// The estimated object pose (e.g. [`estimate_pose`]), environment frame.
    pub pose: Pose,
    /// The filtered wrench the **environment exerts on the object** (any reference point).
    pub wrench: Wrench,
    /// The measured object twist (any reference point).
    pub twist: Twist,
}

impl Measurement {
    /// Whether every coordinate is finite.
    pub fn is_finite(&self) -> bool {
        self.wrench.is_finite()
            && self.twist.is_finite()
            && self.pose.translation.vector.iter().all(|x| x.is_finite())
            && self.pose.rotation.coords.iter().all(|x| x.is_finite())
    }
}

/// `X̂ = N·exp(δ)`, `δ = C_c w_b`: the object pose estimated from the nominal (kinematic) pose
/// `nominal` (`N = F·G`, environment frame) and the measured wrench `wrench` (environment on
/// object), through the mount's compliance `compliance` (`C_c = K_c⁻¹`, object body coordinates
/// at the object origin). At quasi-static equilibrium the spring balances the contact wrench,
/// so its deflection solves `K_c δ = J_r(δ)ᵀ w_b` (the mount's law, [`crate::sim::Mount`]) with
/// `w_b` the contact wrench in body coordinates at the object origin. Three fixed-point passes
/// from `δ = 0` (the deflection is millimetres: each pass gains orders of magnitude).
pub fn estimate_pose(nominal: &Pose, wrench: &Wrench, compliance: &Matrix6) -> Pose {
    let mut x = *nominal;
    let mut delta = Vector6::zeros();
    for _ in 0..3 {
        let at = wrench.reduced_to(Point3::from(x.translation.vector));
        let rt = x.rotation.inverse();
        let f: Vector3<f64> = rt * at.force;
        let t: Vector3<f64> = rt * at.torque;
        let wb = Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z);
        delta = compliance * (right_jacobian(&delta).transpose() * wb);
        x = nominal * exp(&delta);
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::se3::Frame;
    use crate::sim::{Mount, eq56_stiffness};
    use nalgebra::{Translation3, UnitQuaternion};

    #[test]
    fn the_estimate_inverts_the_mount_spring() {
        // A deflected object: the spring's wrench on it, negated, is the contact wrench; the
        // estimate from the flange and that wrench recovers the pose to well under a micrometre.
        let g = Pose::from_parts(
            Translation3::new(0.0, 0.0, 0.15),
            UnitQuaternion::identity(),
        );
        let m = Mount::paper(g).unwrap();
        let flange = Pose::from_parts(
            Translation3::new(0.4, 0.1, 0.3),
            UnitQuaternion::from_euler_angles(0.3, -0.2, 1.0),
        );
        let n = m.nominal_pose(&flange);
        let x = n * exp(&Vector6::new(0.001, -0.0005, 0.002, 0.01, -0.02, 0.005));
        let contact = m.spring_wrench(&flange, &x, &Vector6::zeros()).scaled(-1.0);
        // Reported at some other reference point: the estimate does not care.
        let w = contact.reduced_to(Point3::new(1.0, 2.0, 3.0));
        let est = estimate_pose(&n, &w, &eq56_stiffness().try_inverse().unwrap());
        let (dp, dr) = crate::se3::pose_distance(&est, &x);
        assert!(dp < 2e-6 && dr < 1e-4, "{dp} {dr}");
        // Without the deflection correction the nominal pose is millimetres off.
        let (dn, _) = crate::se3::pose_distance(&n, &x);
        assert!(dn > 1e-3);
        assert_eq!(w.frame, Frame::Environment);
    }
}
