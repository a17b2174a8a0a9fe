//! [`SimulatedArm`]: a Kuka 361 with ideal joint velocity loops.
//!
//! The paper's robot is velocity controlled: the controller sends joint velocities and the
//! drives track them (§7.1). The simulation takes that literally — each joint follows its
//! command instantly, limited to its maximum speed — so the only state is the joint position
//! `q`, integrated explicitly: `q ← q + q̇ dt`. At 100 Hz–1 kHz with `|q̇| ≤ 1 rad/s` the Euler
//! error per tick is far below the mount's compliance.
//!
//! A tick of the executor is:
//!
//! ```
//! use cfplan::se3::{Frame, Twist};
//! use cfplan::sim::SimulatedArm;
//! use nalgebra::Vector3;
//!
//! let mut arm = SimulatedArm::default(); // at the usual start configuration
//! let start = arm.flange_pose();
//! // Control twist from the hybrid controller, re-expressed in the robot base frame.
//! let t = Twist::new(
//!     Vector3::new(0.0, 0.0, -0.02),
//!     Vector3::zeros(),
//!     Frame::RobotBase,
//!     start.translation.vector.into(),
//! );
//! for _ in 0..100 {
//!     arm.step_twist(&t, 1e-3).unwrap(); // resolve, limit, integrate
//! }
//! let dz = arm.flange_pose().translation.z - start.translation.z;
//! assert!((dz + 0.002).abs() < 1e-6); // 2 cm/s for 0.1 s
//! ```

use nalgebra::Point3;

use super::kuka361::{JOINTS, Kuka361};
use super::velocity_resolution::{
    Resolution, ResolveError, VelocityResolver, scale_to_limits, sigma_min_of_gram, twist_of,
};
use crate::se3::{Frame, Pose, Twist, log};

/// A simulated velocity-controlled Kuka 361: joint positions driven by ideal velocity loops.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulatedArm {
    /// Geometry and velocity limits.
    model: Kuka361,
    /// Twist → joint velocities, used by [`SimulatedArm::step_twist`].
    resolver: VelocityResolver,
    /// Joint positions (rad).
    q: [f64; JOINTS],
    /// Joint velocities applied in the last step (rad/s).
    qdot: [f64; JOINTS],
}

impl Default for SimulatedArm {
    /// The default model at [`Kuka361::start_configuration`], at rest.
    fn default() -> Self {
        Self::new(Kuka361::default(), Kuka361::start_configuration())
    }
}

impl SimulatedArm {
    /// An arm of `model` at rest at configuration `q`.
    pub fn new(model: Kuka361, q: [f64; JOINTS]) -> Self {
        Self {
            model,
            resolver: VelocityResolver::default(),
            q,
            qdot: [0.0; JOINTS],
        }
    }

    /// The same arm with another velocity resolver.
    pub fn with_resolver(mut self, resolver: VelocityResolver) -> Self {
        self.resolver = resolver;
        self
    }

    /// The kinematic model.
    pub fn model(&self) -> &Kuka361 {
        &self.model
    }

    /// The joint positions (rad).
    pub fn q(&self) -> &[f64; JOINTS] {
        &self.q
    }

    /// The joint velocities applied in the last step (rad/s).
    pub fn qdot(&self) -> &[f64; JOINTS] {
        &self.qdot
    }

    /// Moves the arm to `q` and stops it.
    pub fn set_q(&mut self, q: [f64; JOINTS]) {
        self.q = q;
        self.qdot = [0.0; JOINTS];
    }

    /// Applies the joint velocity command `qdot_cmd` for `dt` seconds.
    ///
    /// The command is limited by uniform scaling (direction preserved) to the model's velocity
    /// limits, then integrated. Returns the velocities actually applied. A non-finite command
    /// or a negative or non-finite `dt` is rejected and leaves the arm unchanged.
    pub fn step(
        &mut self,
        qdot_cmd: &[f64; JOINTS],
        dt: f64,
    ) -> Result<[f64; JOINTS], ResolveError> {
        if !qdot_cmd.iter().all(|v| v.is_finite()) {
            return Err(ResolveError::NonFinite {
                what: "joint velocity command",
            });
        }
        if !(dt.is_finite() && dt >= 0.0) {
            return Err(ResolveError::NonFinite { what: "time step" });
        }
        let (qdot, _) = scale_to_limits(qdot_cmd, &self.model.params.qdot_max);
        for (q, v) in self.q.iter_mut().zip(&qdot) {
            *q += v * dt;
        }
        self.qdot = qdot;
        Ok(qdot)
    }

    /// One full kinematic tick: resolves the control twist `t` (in the robot base frame, any
    /// reference point) at the current configuration, then [`step`](Self::step)s with it.
    pub fn step_twist(&mut self, t: &Twist, dt: f64) -> Result<Resolution, ResolveError> {
        let r = self.resolver.resolve_at(&self.model, &self.q, t)?;
        self.step(&r.qdot, dt)?;
        Ok(r)
    }

    /// The flange pose in the robot base frame.
    pub fn flange_pose(&self) -> Pose {
        self.model.forward(&self.q)
    }

    /// The flange twist `J(q) q̇` of the last applied velocities, at the current configuration:
    /// expressed in the robot base frame, reduced to the flange origin.
    pub fn flange_twist(&self) -> Twist {
        let c = self.model.chain(&self.q);
        twist_of(&c.jacobian(), &c.flange_origin, &self.qdot)
    }

    /// The flange origin in the robot base frame.
    pub fn flange_origin(&self) -> Point3<f64> {
        self.model.chain(&self.q).flange_origin
    }

    /// The smallest singular value of `J(q)` at the current configuration: how far the arm is
    /// from a singularity (0 at one). Units mix m and rad, so compare it with the resolver's
    /// [`sigma_threshold`](super::velocity_resolution::DlsParams::sigma_threshold).
    pub fn sigma_min(&self) -> f64 {
        let j = self.model.jacobian(&self.q);
        sigma_min_of_gram(&(j * j.transpose()))
    }

    /// Inverse kinematics by Newton steps on the flange error: moves the configuration (not
    /// the joint velocities) until the flange pose is `target` (robot base frame).
    ///
    /// Each iteration turns the body error `ξ = log(F⁻¹ T)` into a base-frame twist at the
    /// flange origin and resolves it with the damped least-squares resolver for a unit time
    /// step, so a path through a singularity is damped rather than divergent, and the velocity
    /// limits (1 rad/s) bound each step to 1 rad. Stops when `|ξ_v| + |ξ_ω|` is below
    /// `tolerance` or after `max_iterations`; returns the final error. The configuration keeps
    /// its branch (elbow, wrist) because it starts from the current one.
    pub fn move_to(
        &mut self,
        target: &Pose,
        tolerance: f64,
        max_iterations: usize,
    ) -> Result<f64, ResolveError> {
        let mut error = f64::INFINITY;
        for _ in 0..=max_iterations {
            let f = self.flange_pose();
            let xi = log(&(f.inverse() * target));
            let v = f.rotation * xi.fixed_rows::<3>(0).into_owned();
            let w = f.rotation * xi.fixed_rows::<3>(3).into_owned();
            error = v.norm() + w.norm();
            if error <= tolerance {
                break;
            }
            let t = Twist::new(v, w, Frame::RobotBase, f.translation.vector.into());
            // Already within the velocity limits: at most 1 rad per step.
            let step = self.resolver.resolve_at(&self.model, &self.q, &t)?.qdot;
            for (q, d) in self.q.iter_mut().zip(&step) {
                *q += d;
            }
        }
        self.qdot = [0.0; JOINTS];
        Ok(error)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::se3::{Frame, Vector6, exp, log};
    use nalgebra::Vector3;

    #[test]
    fn step_integrates_limited_velocities() {
        let mut arm = SimulatedArm::default();
        let q0 = *arm.q();
        let applied = arm.step(&[4.0, -2.0, 0.0, 0.0, 1.0, 0.5], 0.01).unwrap();
        assert_eq!(applied, [1.0, -0.5, 0.0, 0.0, 0.25, 0.125]);
        for i in 0..JOINTS {
            assert!((arm.q()[i] - q0[i] - applied[i] * 0.01).abs() < 1e-15);
        }
        assert!(arm.step(&[f64::NAN; JOINTS], 0.01).is_err());
        assert!(arm.step(&[0.0; JOINTS], -1.0).is_err());
        assert_eq!(arm.qdot(), &applied);
    }

    #[test]
    fn flange_twist_is_the_jacobian_times_the_applied_velocities() {
        let mut arm = SimulatedArm::default();
        let qdot = [0.1, -0.2, 0.3, 0.05, -0.1, 0.2];
        arm.step(&qdot, 0.0).unwrap();
        let t = arm.flange_twist();
        assert_eq!(t.frame, Frame::RobotBase);
        assert!((t.ref_point - arm.flange_origin()).norm() < 1e-15);
        let h = 1e-6;
        let x0 = arm.flange_pose();
        arm.step(&qdot, h).unwrap();
        let body = log(&(x0.inverse() * arm.flange_pose())) / h;
        let r = x0.rotation;
        let v = r * Vector3::new(body[0], body[1], body[2]);
        let w = r * Vector3::new(body[3], body[4], body[5]);
        assert!((v - t.linear).norm() < 1e-5 && (w - t.angular).norm() < 1e-5);
    }

    #[test]
    fn a_constant_twist_moves_the_flange_along_its_screw() {
        // Closed loop: each tick the fixed spatial twist is reduced to the current flange
        // origin, resolved and integrated. The flange must follow exp(T ξ_s) X0, ξ_s being the
        // twist reduced to the base origin (a spatial twist, left-multiplied).
        let mut arm = SimulatedArm::default();
        let x0 = arm.flange_pose();
        let p0: Point3<f64> = x0.translation.vector.into();
        let t = Twist::new(
            Vector3::new(0.02, -0.01, -0.03),
            Vector3::new(0.05, -0.1, 0.08),
            Frame::RobotBase,
            p0,
        );
        let (dt, n) = (1e-3, 500);
        for _ in 0..n {
            let r = arm.step_twist(&t, dt).unwrap();
            assert_eq!(r.scale, 1.0);
            assert_eq!(r.damping, 0.0);
        }
        let xi_s: Vector6 = t.reduced_to(Point3::origin()).to_vector() * (dt * n as f64);
        let expected = exp(&xi_s) * x0;
        let err = log(&(expected.inverse() * arm.flange_pose()));
        assert!(err.fixed_rows::<3>(0).norm() < 2e-5, "position error {err}");
        assert!(
            err.fixed_rows::<3>(3).norm() < 2e-5,
            "orientation error {err}"
        );
        // And it really moved: about 2 cm and 3 degrees.
        let moved = log(&(x0.inverse() * arm.flange_pose()));
        assert!(moved.fixed_rows::<3>(3).norm() > 0.05);
    }

    #[test]
    fn twist_in_the_wrong_frame_does_not_move_the_arm() {
        let mut arm = SimulatedArm::default();
        let q0 = *arm.q();
        let t = Twist::zero(Frame::Flange, Point3::origin());
        assert!(matches!(
            arm.step_twist(&t, 0.01),
            Err(ResolveError::FrameMismatch { .. })
        ));
        assert_eq!(arm.q(), &q0);
    }

    #[test]
    fn move_to_reaches_a_nearby_flange_pose_and_keeps_the_branch() {
        let mut arm = SimulatedArm::default();
        let start = arm.flange_pose();
        let xi = Vector6::new(0.1, -0.15, 0.05, 0.2, -0.1, 0.3);
        let target = start * exp(&xi);
        let error = arm.move_to(&target, 1e-12, 100).unwrap();
        assert!(error < 1e-12, "error {error}");
        let reached = arm.flange_pose();
        assert!(log(&(reached.inverse() * target)).norm() < 1e-11);
        assert_eq!(arm.qdot(), &[0.0; JOINTS]);
        // The same elbow and wrist branch: no joint moved by more than a radian.
        let q0 = Kuka361::start_configuration();
        assert!(arm.q().iter().zip(&q0).all(|(a, b)| (a - b).abs() < 1.0));
        assert!(arm.sigma_min() > 0.05);
        // Out of reach: the error stays large.
        let far = Pose::translation(3.0, 0.0, 0.0) * start;
        assert!(arm.move_to(&far, 1e-12, 50).unwrap() > 0.1);
    }
}
