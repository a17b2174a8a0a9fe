//! [`Wrench`]: a force screw `[f; τ]` with its frame and reference point.

use nalgebra::{Point3, Vector3};

use super::frame::same_frame;
use super::screw::screw_vector;
use super::{Frame, FrameError, Twist};

screw_vector! {
    /// A force and a moment acting on a body, `w = [f; τ]` (paper eq 2).
    ///
    /// `torque` is the moment about `ref_point`; both vectors are expressed in `frame` and
    /// `ref_point` is given in `frame`'s coordinates. Moving the reference point changes `τ`
    /// (`τ_p = τ_r + (r − p) × f`). Which body exerts it on which is a convention of the user of the
    /// type; cfplan's contact wrenches are *exerted by the environment on the manipulated object*
    /// (paper eq 19: the unit force points from the environment towards the object).
    pub struct Wrench {
        /// `f` (N).
        force,
        /// `τ` (N·m), the moment about `ref_point`.
        torque,
    }
    coordinates = "[f; τ]";
}

impl Wrench {
    /// The wrench of a pure force `f` whose line of action passes through `point`, reduced to
    /// `ref_point` (paper eq 19 with `f` the contact normal: `[n; (c − r) × n]`).
    pub fn from_force_at(
        force: Vector3<f64>,
        point: Point3<f64>,
        frame: Frame,
        ref_point: Point3<f64>,
    ) -> Self {
        Self::new(force, (point - ref_point).cross(&force), frame, ref_point)
    }

    /// The same wrench with its moment taken about `p` (coordinates in `frame`).
    pub fn reduced_to(&self, p: Point3<f64>) -> Self {
        Self {
            torque: self.torque + (self.ref_point - p).cross(&self.force),
            ref_point: p,
            ..*self
        }
    }

    /// The power `w · t = f·v + τ·ω` (W) of this wrench on the motion `t` (the pairing behind
    /// reciprocity, eq 30). The twist is reduced to this wrench's point first; both must be
    /// expressed in the same frame.
    pub fn power(&self, t: &Twist) -> Result<f64, FrameError> {
        same_frame(self.frame, t.frame)?;
        let t = t.reduced_to(self.ref_point);
        Ok(self.force.dot(&t.linear) + self.torque.dot(&t.angular))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::se3::exp_log::tests::pose;
    use crate::se3::{FrameChange, coadjoint};
    use proptest::prelude::*;

    #[test]
    fn force_through_the_reference_point_has_no_moment() {
        let p = Point3::new(0.1, 0.2, 0.3);
        let w = Wrench::from_force_at(Vector3::z(), p, Frame::Environment, p);
        assert_eq!(w.torque, Vector3::zeros());
        // Reduced to a point 1 m along x, a unit force along z has moment (0, −1, 0) ... about
        // that point: r − p = (−1, 0, 0), (−1,0,0) × (0,0,1) = (0, 1, 0).
        let moved = w.reduced_to(p + Vector3::x());
        assert!((moved.torque - Vector3::new(0.0, 1.0, 0.0)).norm() < 1e-15);
    }

    proptest! {
        #[test]
        fn change_of_frame_agrees_with_the_coadjoint(
            x in pose(1.0),
            f in proptest::array::uniform3(-5.0f64..5.0),
            t in proptest::array::uniform3(-5.0f64..5.0),
        ) {
            let w = Wrench::new(f.into(), t.into(), Frame::Sensor, Point3::origin());
            let change = FrameChange::new(Frame::Sensor, Frame::Flange, x);
            let moved = w.expressed_in(&change).unwrap().reduced_to(Point3::origin());
            let expected = coadjoint(&x) * w.to_vector();
            prop_assert!((moved.to_vector() - expected).norm() < 1e-11);
        }
    }
}
