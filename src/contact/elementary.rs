//! [`ElementaryContact`]: one point contact with its normal.

use nalgebra::{Point3, Unit, Vector3};
use serde::{Deserialize, Serialize};

use crate::se3::{Frame, Wrench};

/// An elementary contact (EC): a contact point and a unit contact normal (paper §2.1, Fig. 2).
///
/// Both are expressed in the environment (task) frame at the pose the EC was computed for. The
/// normal points *from the environment towards the manipulated object*, so a positive
/// multiple of the EC's unit wrench (eq 19) is a force the environment can exert on the object.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ElementaryContact {
    /// The contact point `c_k` (m), environment frame.
    pub point: Point3<f64>,
    /// The unit normal `n_k`, environment frame, from environment towards object.
    pub normal: Unit<Vector3<f64>>,
}

impl ElementaryContact {
    /// An EC at `point` with normal direction `normal` (normalised here).
    ///
    /// Returns `None` when `normal` is zero or not finite, or `point` is not finite.
    pub fn new(point: Point3<f64>, normal: Vector3<f64>) -> Option<Self> {
        if !point.iter().chain(normal.iter()).all(|x| x.is_finite()) {
            return None;
        }
        Unit::try_new(normal, 1e-12).map(|normal| Self { point, normal })
    }

    /// The EC's unit wrench `w_unit = [n; (c − r) × n]` (eq 19) in the environment frame,
    /// reduced to `ref_point`: a unit force along the normal through the contact point.
    pub fn unit_wrench(&self, ref_point: Point3<f64>) -> Wrench {
        Wrench::from_force_at(
            self.normal.into_inner(),
            self.point,
            Frame::Environment,
            ref_point,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_wrench_of_a_floor_contact() {
        let ec = ElementaryContact::new(Point3::new(0.125, 0.0, 0.0), Vector3::z()).unwrap();
        let w = ec.unit_wrench(Point3::new(0.0, 0.0, 0.125));
        assert_eq!(w.force, Vector3::z());
        // (c − r) × n = (0.125, 0, −0.125) × (0, 0, 1) = (0, −0.125, 0)
        assert!((w.torque - Vector3::new(0.0, -0.125, 0.0)).norm() < 1e-15);
    }

    #[test]
    fn rejects_degenerate_normals() {
        assert!(ElementaryContact::new(Point3::origin(), Vector3::zeros()).is_none());
        assert!(
            ElementaryContact::new(Point3::origin(), Vector3::new(f64::NAN, 0.0, 1.0)).is_none()
        );
    }
}
