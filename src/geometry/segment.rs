//! The distance from a point to a segment.

use nalgebra::Point;

/// The distance from `p` to the closed segment `[a, b]` (in 2-D or 3-D); the distance to `a`
/// when the segment has zero length.
#[inline]
pub fn point_segment_distance<const D: usize>(
    p: &Point<f64, D>,
    a: &Point<f64, D>,
    b: &Point<f64, D>,
) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * t)).norm()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Point2, Point3};

    #[test]
    fn distance_to_interior_ends_and_degenerate_segments() {
        let (a, b) = (Point2::new(0.0, 0.0), Point2::new(2.0, 0.0));
        assert_eq!(point_segment_distance(&Point2::new(1.0, 3.0), &a, &b), 3.0);
        assert_eq!(point_segment_distance(&Point2::new(-3.0, 4.0), &a, &b), 5.0);
        assert_eq!(point_segment_distance(&Point2::new(5.0, 4.0), &a, &b), 5.0);
        assert_eq!(point_segment_distance(&Point2::new(3.0, 4.0), &a, &a), 5.0);
        let (a3, b3) = (Point3::new(0.0, 0.0, 0.0), Point3::new(0.0, 0.0, 1.0));
        assert_eq!(
            point_segment_distance(&Point3::new(0.0, 2.0, 0.5), &a3, &b3),
            2.0
        );
    }
}
