//! Closest points of two lines.

use nalgebra::{Point3, Vector3};

/// The numerical parallelism guard (dimensionless): two directions `d`, `e` count as parallel
/// for [`closest_points_of_lines`] when `|d × e| ≤ PARALLEL_SINE · |d| |e|`, i.e. when the sine
/// of their angle is at most `1e-9`. Below it the closest points are ill-conditioned (they move
/// by about `distance / sine` for a change of the distance). Callers with a *semantic* angle
/// tolerance (the contact scene's, which decides when two touching edges are a degenerate
/// parallel contact) pass their own, larger sine instead.
pub const PARALLEL_SINE: f64 = 1e-9;

/// The closest points of the lines `p + s·d` and `q + t·e`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinePair {
    /// `d × e` (not normalised): its direction is the common normal of the two lines.
    pub cross: Vector3<f64>,
    /// `|d × e|`.
    pub cross_norm: f64,
    /// Parameter of the closest point on the first line, in units of `|d|`
    /// (`s = 1` is `p + d`; with a unit `d`, `s` is the arc length from `p`).
    pub s: f64,
    /// Parameter of the closest point on the second line, in units of `|e|`.
    pub t: f64,
}

impl LinePair {
    /// The unit common normal `(d × e) / |d × e|`.
    #[inline]
    pub fn normal(&self) -> Vector3<f64> {
        self.cross / self.cross_norm
    }
}

/// The closest points of the lines `p + s·d` and `q + t·e`, or `None` when the lines are
/// parallel: `|d × e| ≤ min_sine · |d| |e|` (pass [`PARALLEL_SINE`] unless the caller has its
/// own angle tolerance). Neither direction needs to be a unit vector; a zero direction is
/// parallel to everything.
#[inline]
pub fn closest_points_of_lines(
    p: &Point3<f64>,
    d: &Vector3<f64>,
    q: &Point3<f64>,
    e: &Vector3<f64>,
    min_sine: f64,
) -> Option<LinePair> {
    let cross = d.cross(e);
    let cross_norm = cross.norm();
    if cross_norm.is_nan() || cross_norm <= min_sine * d.norm() * e.norm() {
        return None;
    }
    let r = p - q;
    let (aa, bb, ee) = (d.dot(d), d.dot(e), e.dot(e));
    let (cc, ff) = (d.dot(&r), e.dot(&r));
    let den = aa * ee - bb * bb;
    Some(LinePair {
        cross,
        cross_norm,
        s: (bb * ff - cc * ee) / den,
        t: (aa * ff - bb * cc) / den,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn skew_lines_and_parallel_lines() {
        let p = Point3::new(0.0, 0.0, 1.0);
        let q = Point3::new(-1.0, 0.0, 0.0);
        let pair =
            closest_points_of_lines(&p, &Vector3::y(), &q, &(2.0 * Vector3::x()), PARALLEL_SINE)
                .unwrap();
        assert_eq!((pair.s, pair.t), (0.0, 0.5));
        assert_eq!(pair.normal(), -Vector3::z());
        assert!(closest_points_of_lines(&p, &Vector3::x(), &q, &Vector3::x(), 0.0).is_none());
        let nearly = Vector3::new(1.0, 1e-10, 0.0);
        assert!(closest_points_of_lines(&p, &Vector3::x(), &q, &nearly, PARALLEL_SINE).is_none());
        assert!(closest_points_of_lines(&p, &Vector3::x(), &q, &nearly, 0.0).is_some());
        assert!(closest_points_of_lines(&p, &Vector3::zeros(), &q, &Vector3::x(), 0.0).is_none());
    }

    proptest! {
        /// The segment between the closest points is perpendicular to both lines.
        #[test]
        fn connecting_segment_is_perpendicular_to_both(
            p in prop::array::uniform3(-1.0f64..1.0), d in prop::array::uniform3(-1.0f64..1.0),
            q in prop::array::uniform3(-1.0f64..1.0), e in prop::array::uniform3(-1.0f64..1.0),
        ) {
            let (p, q) = (Point3::from(p), Point3::from(q));
            let (d, e) = (Vector3::from(d), Vector3::from(e));
            prop_assume!(d.norm() > 0.1 && e.norm() > 0.1);
            prop_assume!(d.cross(&e).norm() > 0.05 * d.norm() * e.norm());
            let pair = closest_points_of_lines(&p, &d, &q, &e, PARALLEL_SINE).unwrap();
            let w = (p + d * pair.s) - (q + e * pair.t);
            prop_assert!(w.dot(&d).abs() < 1e-9 && w.dot(&e).abs() < 1e-9);
            prop_assert!((w.norm() - (p - q).dot(&pair.normal()).abs()).abs() < 1e-9);
        }
    }
}
