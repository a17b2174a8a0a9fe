//! [`Kuka361`]: forward kinematics and the geometric Jacobian of a ZXXDWH arm.
//!
//! # The chain
//!
//! The robot base frame ([`Frame::RobotBase`]) has its origin on the floor, on the axis of
//! joint 1, with `z` up. At `q1 = 0` the arm works in the base `y–z` plane and "in front of the
//! robot" is `+y` (the convention of the Orocos ZXXDWH code this model is derived from).
//!
//! | joint | name | axis at the zero configuration | through the point |
//! |---|---|---|---|
//! | 1 | Z, base rotation | `+z` | base origin |
//! | 2 | X, shoulder | `−x` (horizontal) | shoulder `S = (0, 0, L1)` |
//! | 3 | X, elbow | `−x` (horizontal) | elbow `E = S + L2·z` |
//! | 4 | D, forearm roll | `+z` (along the forearm) | wrist point `W = E + L3·z` |
//! | 5 | W, hand bend | `a5 = (−cos 60°, sin 60°, 0)`, ⟂ forearm | `W` |
//! | 6 | H, flange roll | `+z` (along the hand) | `H = W + e·a5` |
//!
//! The flange frame ([`Frame::Flange`]) sits at `F = H + L6·z_hand` with its `z` axis the
//! outward flange normal (the tool direction) and its `x`, `y` axes carried along by the chain;
//! at `q = 0` it is parallel to the base frame. Positive `q2`, `q3` lean the arm forward (`+y`),
//! positive `q5` bends the hand about `a5` by the right-hand rule.
//!
//! ```text
//!   zero configuration (front view)        start configuration (side view, x out of the page)
//!
//!        z6 ^                                 z ^               W (0.61, 1.71)
//!           |                                   |        L3  __--o
//!         F o                                   |    E o__--      \  L6: tool axis 40° from
//!           | L6                                |      |           o F (0.69, 1.62)
//!         W o  axes 4 (z), 5 (a5) and 6 (z)     |   L2 |             \   the vertical,
//!           |                                   |    S o              v  pointing down/forward
//!        L3 |                                   |      |
//!         E o  axis 3 (−x)                      |   L1 |
//!        L2 |                                   |      |
//!         S o  axis 2 (−x)                      +------#-----------------------> y (front)
//!        L1 |                                        base
//!           |  axis 1 (z)
//!   ________#________  base origin, z up, y = front
//! ```
//!
//! # Why this wrist, and what is simplified
//!
//! The facts available (Orocos OCL `hardware/kuka`) name the arm ZXXDWH with an "offset" wrist
//! and give only `L1, L2, L3, L6`. The Kuka 361 hand is a roll–bend–roll ("D W H") wrist whose
//! joint zeros are not aligned with the arm plane: the usual start configuration
//! `q = (0, 0, 1.2426, 1.0373, 1.197, −1.0373)` has `q4 = −q6 ≈ 60°`, i.e. a roll of the hand
//! that is undone by the flange roll. This model makes that concrete: at `q4 = 0` the bend axis
//! `a5` is the arm-plane normal `−x` turned by `−60°` about the forearm, so `q4 ≈ +60°` brings
//! it (almost) back parallel to joints 2 and 3, the hand then bends in the arm plane by `q5`,
//! and `q6 = −q4` restores the flange's roll. With the start configuration the flange is
//! ≈ 0.69 m in front of the robot at 1.62 m height, its tool axis pointing down and forward,
//! ≈ 40° from the vertical (see [`Kuka361::start_configuration`] for the numbers).
//!
//! **Simplification:** with the default parameters the wrist offset `e` ([`Kuka361Params::e`])
//! is zero, so axes 4, 5, 6 meet at `W` and the wrist is kinematically spherical, with the
//! flange `L6` beyond the wrist centre — the same position structure as the Orocos model, where
//! the wrist point depends on `q1..q3` only. A non-zero `e` offsets the flange-roll axis from
//! the bend axis' intersection with the forearm along `a5`, which makes the wrist truly
//! non-spherical; the forward kinematics and Jacobian below are written for the general case
//! and are tested with `e ≠ 0` too.
//!
//! # The Jacobian
//!
//! [`Kuka361::jacobian`] returns `J(q)` with `t = J(q) q̇`, where `t = [v; ω]` is the flange
//! twist *expressed in the robot base frame* and *reduced to the flange origin*: rows 0–2 are
//! `v` (the velocity of the flange origin, m/s), rows 3–5 are `ω` (rad/s). Column `i` is
//! `[z_i × (F − p_i); z_i]` for joint axis `z_i` through point `p_i` (both in base
//! coordinates), the usual geometric Jacobian of a revolute chain.

use nalgebra::{Point3, Rotation3, Translation3, UnitQuaternion, Vector3};

use crate::se3::{Frame, Matrix6, Pose};

/// Number of joints.
pub const JOINTS: usize = 6;

/// Geometric parameters of the Kuka 361 model (m) and its joint velocity limits (rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kuka361Params {
    /// Height of the shoulder (joint 2 axis) above the base origin.
    pub l1: f64,
    /// Upper arm: shoulder to elbow.
    pub l2: f64,
    /// Forearm: elbow to wrist point `W`.
    pub l3: f64,
    /// Hand: from the flange-roll axis' foot `H` to the flange origin, along the hand axis.
    pub l6: f64,
    /// Wrist offset `e`: distance of the flange-roll axis (joint 6) from `W`, along the bend
    /// axis `a5`. Zero (the default) makes the wrist axes meet at `W`.
    pub e: f64,
    /// Angle (rad) by which the bend axis at `q4 = 0` is turned about the forearm from the
    /// arm-plane normal `−x` (default `−π/3`; see the module docs).
    pub hand_zero_angle: f64,
    /// Joint velocity limits `|q̇_i| ≤ qdot_max[i]` (rad/s).
    pub qdot_max: [f64; JOINTS],
}

impl Default for Kuka361Params {
    fn default() -> Self {
        Self {
            l1: 1.020,
            l2: 0.480,
            l3: 0.645,
            l6: 0.120,
            e: 0.0,
            hand_zero_angle: -std::f64::consts::FRAC_PI_3,
            qdot_max: [1.0; JOINTS],
        }
    }
}

/// The joint axes and the flange of one configuration, all in base coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChainState {
    /// Unit direction of each joint axis.
    pub axes: [Vector3<f64>; JOINTS],
    /// A point on each joint axis.
    pub points: [Point3<f64>; JOINTS],
    /// Orientation of the flange frame.
    pub flange_rotation: Rotation3<f64>,
    /// Origin of the flange frame.
    pub flange_origin: Point3<f64>,
}

impl ChainState {
    /// The flange pose in the base frame.
    pub fn flange_pose(&self) -> Pose {
        Pose::from_parts(
            Translation3::from(self.flange_origin.coords),
            UnitQuaternion::from_rotation_matrix(&self.flange_rotation),
        )
    }

    /// The geometric Jacobian (see the module docs for its frame, point and row order).
    pub fn jacobian(&self) -> Matrix6 {
        let mut j = Matrix6::zeros();
        for i in 0..JOINTS {
            let z = self.axes[i];
            let v = z.cross(&(self.flange_origin - self.points[i]));
            j[(0, i)] = v.x;
            j[(1, i)] = v.y;
            j[(2, i)] = v.z;
            j[(3, i)] = z.x;
            j[(4, i)] = z.y;
            j[(5, i)] = z.z;
        }
        j
    }
}

/// The Kuka 361 kinematic model (see the module docs for axes, zero pose and frames).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Kuka361 {
    /// Geometry and limits.
    pub params: Kuka361Params,
}

/// Rotation by `angle` about the unit vector `axis` (Rodrigues, no normalisation).
fn rot(axis: &Vector3<f64>, angle: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&nalgebra::Unit::new_unchecked(*axis), angle)
}

impl Kuka361 {
    /// The model with the given parameters.
    pub fn new(params: Kuka361Params) -> Self {
        Self { params }
    }

    /// The frame the poses and twists of this model are expressed in.
    pub const BASE_FRAME: Frame = Frame::RobotBase;

    /// The usual start configuration `q = (0, 0, 1.2426, 1.0373, 1.197, −1.0373)` (rad).
    ///
    /// With the default parameters it puts the flange at `p ≈ (0.001, 0.688, 1.616)` m in the
    /// base frame, tool axis `z_F ≈ (0.009, 0.646, −0.764)` (≈ 40° from straight down, tilted
    /// forward); the wrist point is at `(0, 0.611, 1.708)`. The test
    /// `start_configuration_is_a_working_pose` checks these numbers.
    pub fn start_configuration() -> [f64; JOINTS] {
        [0.0, 0.0, 1.2426, 1.0373, 1.197, -1.0373]
    }

    /// The bend axis `a5` at `q4 = 0`, in forearm coordinates (`z` along the forearm).
    pub fn bend_axis_at_zero(&self) -> Vector3<f64> {
        let a = self.params.hand_zero_angle;
        Vector3::new(-a.cos(), -a.sin(), 0.0)
    }

    /// Joint axes, axis points and flange frame for configuration `q` (all in the base frame).
    pub fn chain(&self, q: &[f64; JOINTS]) -> ChainState {
        let p = &self.params;
        let z = Vector3::z();
        let mx = -Vector3::x();
        let a5 = self.bend_axis_at_zero();

        let r1 = rot(&z, q[0]);
        let shoulder = Point3::new(0.0, 0.0, p.l1);
        let r2 = r1 * rot(&mx, q[1]);
        let elbow = shoulder + r2 * (z * p.l2);
        let r3 = r2 * rot(&mx, q[2]);
        let wrist = elbow + r3 * (z * p.l3);
        let r4 = r3 * rot(&z, q[3]);
        let a5_base = r4 * a5;
        let r5 = r4 * rot(&a5, q[4]);
        let foot6 = wrist + a5_base * p.e;
        let z6 = r5 * z;
        let flange_origin = foot6 + z6 * p.l6;
        let r6 = r5 * rot(&z, q[5]);

        ChainState {
            axes: [z, r1 * mx, r2 * mx, r3 * z, a5_base, z6],
            points: [Point3::origin(), shoulder, elbow, wrist, wrist, foot6],
            flange_rotation: r6,
            flange_origin,
        }
    }

    /// The flange pose in the robot base frame at configuration `q`.
    pub fn forward(&self, q: &[f64; JOINTS]) -> Pose {
        self.chain(q).flange_pose()
    }

    /// `J(q)`: joint velocities → flange twist `[v; ω]` expressed in the base frame, reduced to
    /// the flange origin.
    pub fn jacobian(&self, q: &[f64; JOINTS]) -> Matrix6 {
        self.chain(q).jacobian()
    }

    /// The joint velocity limits (rad/s).
    pub fn velocity_limits(&self) -> [f64; JOINTS] {
        self.params.qdot_max
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::se3::{Vector6, log};
    use proptest::prelude::*;

    /// Configurations with the elbow bent and the hand bent, away from the singularities.
    pub(crate) fn regular_q() -> impl Strategy<Value = [f64; JOINTS]> {
        (
            -3.0f64..3.0,
            -0.8f64..0.8,
            0.4f64..2.0,
            -3.0f64..3.0,
            prop_oneof![0.4f64..2.2, -2.2f64..-0.4],
            -3.0f64..3.0,
        )
            .prop_map(|(a, b, c, d, e, f)| [a, b, c, d, e, f])
            .prop_filter("wrist point not above the base axis", |q| {
                let dwh = 0.48 * q[1].sin() + 0.645 * (q[1] + q[2]).sin();
                dwh.abs() > 0.2
            })
    }

    /// The Jacobian by central differences of `forward`, through the body log.
    pub(crate) fn numeric_jacobian(k: &Kuka361, q: &[f64; JOINTS]) -> Matrix6 {
        let h = 1e-6;
        let x = k.forward(q);
        let r = x.rotation;
        let mut j = Matrix6::zeros();
        for i in 0..JOINTS {
            let mut qp = *q;
            let mut qm = *q;
            qp[i] += h;
            qm[i] -= h;
            let d: Vector6 = (log(&(x.inverse() * k.forward(&qp)))
                - log(&(x.inverse() * k.forward(&qm))))
                / (2.0 * h);
            // Body twist (flange frame, flange origin) → base frame, same point.
            let v = r * Vector3::new(d[0], d[1], d[2]);
            let w = r * Vector3::new(d[3], d[4], d[5]);
            for (row, c) in v.iter().chain(w.iter()).enumerate() {
                j[(row, i)] = *c;
            }
        }
        j
    }

    #[test]
    fn zero_configuration_is_the_straight_arm() {
        let k = Kuka361::default();
        let x = k.forward(&[0.0; 6]);
        let p = x.translation.vector;
        assert!((p - Vector3::new(0.0, 0.0, 1.020 + 0.480 + 0.645 + 0.120)).norm() < 1e-12);
        assert!(x.rotation.angle() < 1e-12);
    }

    #[test]
    fn start_configuration_is_a_working_pose() {
        let k = Kuka361::default();
        let q = Kuka361::start_configuration();
        let c = k.chain(&q);
        let x = c.flange_pose();
        let p = x.translation.vector;
        let tool = x.rotation * Vector3::z();
        println!(
            "start flange position {p:?}, tool axis {tool:?}, rotation {:?}",
            x.rotation
        );
        // In front of the robot (+y), near its symmetry plane, below the wrist, above the floor.
        assert!((p.x).abs() < 0.01 && (p.y - 0.688).abs() < 2e-3 && (p.z - 1.616).abs() < 2e-3);
        assert!((c.points[3].coords - Vector3::new(0.0, 0.6106, 1.7076)).norm() < 1e-3);
        // Tool axis pointing down (≈ 40° from the vertical), tilted forward, in the arm plane.
        let from_down = (-tool.z).acos().to_degrees();
        assert!((from_down - 40.2).abs() < 0.5, "{from_down}");
        assert!(tool.y > 0.6 && tool.x.abs() < 0.02);
    }

    #[test]
    fn jacobian_columns_of_the_straight_arm() {
        // At q = 0 joint 2 rotates the whole vertical arm about −x through the shoulder:
        // flange velocity = (−x) × (F − S) = (−x) × (L2+L3+L6) z = (L2+L3+L6) y.
        let k = Kuka361::default();
        let j = k.jacobian(&[0.0; 6]);
        let reach = 0.480 + 0.645 + 0.120;
        assert!((j[(1, 1)] - reach).abs() < 1e-12);
        assert!((j[(3, 1)] + 1.0).abs() < 1e-12);
        // Joints 1, 4 and 6 all turn about the vertical through F: pure rotation, the wrist
        // singularity of the stretched arm.
        for c in [0, 3, 5] {
            assert!(j.fixed_view::<3, 1>(0, c).norm() < 1e-12);
            assert!((j[(5, c)] - 1.0).abs() < 1e-12);
        }
    }

    proptest! {
        #[test]
        fn jacobian_matches_finite_differences(q in regular_q()) {
            let k = Kuka361::default();
            let err = (k.jacobian(&q) - numeric_jacobian(&k, &q)).abs().max();
            prop_assert!(err < 1e-7, "max error {err}");
        }

        #[test]
        fn jacobian_matches_finite_differences_with_an_offset_wrist(q in regular_q()) {
            let k = Kuka361::new(Kuka361Params { e: 0.07, ..Default::default() });
            let err = (k.jacobian(&q) - numeric_jacobian(&k, &q)).abs().max();
            prop_assert!(err < 1e-7, "max error {err}");
        }

        #[test]
        fn offset_wrist_is_not_spherical(q in regular_q()) {
            // With e ≠ 0 the three wrist axes do not meet: the flange-roll axis passes at
            // distance e from the intersection W of axes 4 and 5, and F sits on a rigid lever
            // of length √(e² + L6²) from W.
            let k = Kuka361::new(Kuka361Params { e: 0.07, ..Default::default() });
            let c = k.chain(&q);
            let d = (c.flange_origin - c.points[3]).norm();
            prop_assert!((d - (0.07f64.hypot(0.120))).abs() < 1e-12);
            // Axis 6 misses W by e.
            let w_to_axis6 = (c.points[3] - c.points[5]).cross(&c.axes[5]).norm();
            prop_assert!((w_to_axis6 - 0.07).abs() < 1e-12);
        }
    }
}
