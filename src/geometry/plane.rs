//! An orthonormal basis of a plane and 2-D coordinates in it.

use nalgebra::{Point2, Point3, Unit, Vector3};

/// Two unit vectors `(u, v)` that complete the unit normal `n` to a right-handed orthonormal
/// basis `(u, v, n)` with `v = n × u`, so a loop counter-clockwise about `n` has positive
/// signed area in `(u, v)` coordinates. `u = n × x̂ / |n × x̂|`, or `n × ŷ` when `n` is within
/// about 26° of `x̂` (`|n_x| ≥ 0.9`), a fixed rule so the basis is a deterministic function of
/// `n`.
#[inline]
pub fn plane_basis(n: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let a = if n.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let u = n.cross(&a).normalize();
    let v = n.cross(&u);
    (u, v)
}

/// 2-D coordinates in a plane: an origin in the plane and the [`plane_basis`] of its normal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneFrame {
    /// The point with 2-D coordinates `(0, 0)`.
    pub origin: Point3<f64>,
    /// First axis (unit, in the plane).
    pub u: Vector3<f64>,
    /// Second axis (unit, in the plane), `n × u`.
    pub v: Vector3<f64>,
}

impl PlaneFrame {
    /// The frame at `origin` of the plane with unit normal `n`.
    #[inline]
    pub fn new(origin: Point3<f64>, n: &Unit<Vector3<f64>>) -> Self {
        let (u, v) = plane_basis(n);
        Self { origin, u, v }
    }

    /// The 2-D coordinates of the orthogonal projection of `p` onto the plane.
    #[inline]
    pub fn to2(&self, p: &Point3<f64>) -> Point2<f64> {
        let d = p - self.origin;
        Point2::new(d.dot(&self.u), d.dot(&self.v))
    }

    /// [`to2`](Self::to2) of every point.
    #[inline]
    pub fn project(&self, pts: &[Point3<f64>]) -> Vec<Point2<f64>> {
        pts.iter().map(|p| self.to2(p)).collect()
    }

    /// The point of the plane with 2-D coordinates `p`.
    #[inline]
    pub fn lift(&self, p: &Point2<f64>) -> Point3<f64> {
        self.origin + self.u * p.x + self.v * p.y
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn basis_is_orthonormal_and_right_handed(
            x in -1.0f64..1.0, y in -1.0f64..1.0, z in -1.0f64..1.0,
        ) {
            let n = Vector3::new(x, y, z);
            prop_assume!(n.norm() > 1e-3);
            let n = n.normalize();
            let (u, v) = plane_basis(&n);
            prop_assert!((u.norm() - 1.0).abs() < 1e-12 && (v.norm() - 1.0).abs() < 1e-12);
            prop_assert!(u.dot(&n).abs() < 1e-12 && v.dot(&n).abs() < 1e-12);
            prop_assert!(u.dot(&v).abs() < 1e-12);
            prop_assert!((u.cross(&v) - n).norm() < 1e-12);
        }

        #[test]
        fn lift_inverts_to2_in_the_plane(a in -5.0f64..5.0, b in -5.0f64..5.0) {
            let n = Unit::new_normalize(Vector3::new(0.3, -0.8, 0.5));
            let f = PlaneFrame::new(Point3::new(1.0, 2.0, 3.0), &n);
            let q = f.to2(&f.lift(&Point2::new(a, b)));
            prop_assert!((q - Point2::new(a, b)).norm() < 1e-12);
        }
    }

    #[test]
    fn normal_along_x_uses_y() {
        let (u, v) = plane_basis(&Vector3::x());
        assert_eq!(u, Vector3::new(0.0, 0.0, 1.0));
        assert_eq!(v, Vector3::new(0.0, -1.0, 0.0));
    }
}
