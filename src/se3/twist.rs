//! [`Twist`]: a velocity screw `[v; ω]` with its frame and reference point.

use nalgebra::Point3;

use super::screw::screw_vector;

screw_vector! {
    /// The velocity of a rigid body, `t = [v; ω]` (paper eq 3).
    ///
    /// `angular` is the body's angular velocity ω; `linear` is the velocity `v` of the body's material
    /// point that coincides with `ref_point` at this instant. Both vectors are expressed in `frame`,
    /// and `ref_point` is given in `frame`'s coordinates. Moving the reference point changes `v`
    /// (`v_p = v_r + ω × (p − r)`); the physical motion stays the same.
    pub struct Twist {
        /// `v` (m/s): velocity of the body point at `ref_point`.
        linear,
        /// `ω` (rad/s).
        angular,
    }
    coordinates = "[v; ω]";
}

impl Twist {
    /// The same motion with `v` taken at the point `p` (coordinates in `frame`).
    pub fn reduced_to(&self, p: Point3<f64>) -> Self {
        Self {
            linear: self.linear + self.angular.cross(&(p - self.ref_point)),
            ref_point: p,
            ..*self
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::se3::exp_log::tests::pose;
    use crate::se3::{Frame, FrameChange, FrameError, Wrench, adjoint};
    use nalgebra::Vector3;
    use proptest::prelude::*;

    fn vec3() -> impl Strategy<Value = Vector3<f64>> {
        proptest::array::uniform3(-2.0f64..2.0).prop_map(Vector3::from)
    }

    #[test]
    fn reduce_to_a_point_on_the_axis_of_a_pure_rotation() {
        // Rotation about the z axis through (1, 0, 0): the point (1, 0, 5) does not move.
        let at_origin = Twist::new(
            Vector3::new(0.0, -1.0, 0.0),
            Vector3::z(),
            Frame::Environment,
            Point3::origin(),
        );
        let on_axis = at_origin.reduced_to(Point3::new(1.0, 0.0, 5.0));
        assert!(on_axis.linear.norm() < 1e-15);
    }

    #[test]
    fn adding_in_different_frames_is_an_error() {
        let a = Twist::zero(Frame::Environment, Point3::origin());
        let b = Twist::zero(Frame::Object, Point3::origin());
        assert!(matches!(a.try_add(&b), Err(FrameError::Mismatch { .. })));
        let change = FrameChange::new(Frame::Object, Frame::Environment, Default::default());
        assert!(a.expressed_in(&change).is_err());
    }

    proptest! {
        #[test]
        fn change_of_frame_agrees_with_the_adjoint(
            x in pose(1.0), v in vec3(), w in vec3()
        ) {
            // A twist in B at B's origin, moved to A and reduced to A's origin, equals Ad_X t.
            let t = Twist::new(v, w, Frame::Object, Point3::origin());
            let change = FrameChange::new(Frame::Object, Frame::Environment, x);
            let moved = t.expressed_in(&change).unwrap().reduced_to(Point3::origin());
            let expected = adjoint(&x) * t.to_vector();
            prop_assert!((moved.to_vector() - expected).norm() < 1e-12);
        }

        #[test]
        fn pairing_is_invariant_under_change_of_frame_and_point(
            x in pose(1.0), v in vec3(), w in vec3(), f in vec3(), tau in vec3(),
            r in vec3(), q in vec3()
        ) {
            let t = Twist::new(v, w, Frame::Object, Point3::from(r));
            let wr = Wrench::new(f, tau, Frame::Object, Point3::from(q));
            let before = wr.power(&t).unwrap();
            let change = FrameChange::new(Frame::Object, Frame::Environment, x);
            let t2 = t.expressed_in(&change).unwrap().reduced_to(Point3::new(0.3, 0.1, -2.0));
            let w2 = wr.expressed_in(&change).unwrap();
            let after = w2.power(&t2).unwrap();
            prop_assert!((before - after).abs() < 1e-10 * (1.0 + before.abs()));
        }

        #[test]
        fn round_trip_through_another_frame(x in pose(1.0), v in vec3(), w in vec3()) {
            let t = Twist::new(v, w, Frame::Flange, Point3::new(0.1, 0.2, 0.3));
            let change = FrameChange::new(Frame::Flange, Frame::RobotBase, x);
            let back = t.expressed_in(&change).unwrap().expressed_in(&change.inverse()).unwrap();
            prop_assert!((back.to_vector() - t.to_vector()).norm() < 1e-12);
            prop_assert!((back.ref_point - t.ref_point).norm() < 1e-12);
        }
    }
}
