//! Finiteness of rigid transforms.

use nalgebra::Isometry3;

/// Whether every coordinate of the rigid transform (translation and unit quaternion) is
/// finite. A pose with a NaN or infinite coordinate cannot be placed, so queries refuse it.
#[inline]
pub fn is_finite_isometry(x: &Isometry3<f64>) -> bool {
    x.translation.vector.iter().all(|v| v.is_finite())
        && x.rotation.coords.iter().all(|v| v.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};

    #[test]
    fn nan_and_infinite_coordinates_are_not_finite() {
        assert!(is_finite_isometry(&Isometry3::identity()));
        let at = |x: f64| {
            Isometry3::from_parts(Translation3::new(x, 0.0, 0.0), UnitQuaternion::identity())
        };
        assert!(!is_finite_isometry(&at(f64::NAN)));
        assert!(!is_finite_isometry(&at(f64::INFINITY)));
    }
}
