//! Planar polygons: Newell normal, perimeter, centroid, signed area, loop cleaning, and where a
//! point lies relative to a polygon (crossing number and distance to the boundary).
//!
//! Newell's method sums `(yᵢ − yᵢ₊₁)(zᵢ + zᵢ₊₁)` and its cyclic variants over the boundary; the
//! result is twice the vector area of the polygon. It is exact for planar polygons of any shape
//! (convex or not) and gives the least-squares plane normal for slightly non-planar ones.

use nalgebra::{Point2, Point3, Vector2, Vector3};

use super::segment::point_segment_distance;

/// Twice the vector area of the closed polygon `points` (Newell's method). Its direction is the
/// normal about which the loop is counter-clockwise. The points are taken relative to the first
/// one, which keeps the sums well conditioned far from the origin.
pub fn newell(points: &[Point3<f64>]) -> Vector3<f64> {
    let mut n = Vector3::zeros();
    let Some(&o) = points.first() else {
        return n;
    };
    for i in 0..points.len() {
        let a = points[i] - o;
        let b = points[(i + 1) % points.len()] - o;
        n += a.cross(&b);
    }
    n
}

/// Perimeter of the closed polygon.
pub fn perimeter(points: &[Point3<f64>]) -> f64 {
    (0..points.len())
        .map(|i| (points[(i + 1) % points.len()] - points[i]).norm())
        .sum()
}

/// Area centroid of a planar polygon with unit normal `n` (fan of signed triangles from the
/// first vertex; correct for non-convex simple polygons). The first vertex for a polygon of
/// zero area.
pub fn polygon_centroid(points: &[Point3<f64>], n: &Vector3<f64>) -> Point3<f64> {
    let o = points[0];
    let mut acc = Vector3::zeros();
    let mut total = 0.0;
    for i in 1..points.len() - 1 {
        let a = points[i] - o;
        let b = points[i + 1] - o;
        let w = 0.5 * a.cross(&b).dot(n);
        acc += w * (a + b) / 3.0;
        total += w;
    }
    if total.abs() > 0.0 {
        o + acc / total
    } else {
        o
    }
}

/// The 2-D cross product `a.x b.y − a.y b.x`.
#[inline]
pub fn cross2(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// The signed area of a 2-D loop (positive when counter-clockwise).
#[inline]
pub fn signed_area(p: &[Point2<f64>]) -> f64 {
    let mut s = 0.0;
    for i in 0..p.len() {
        let (a, b) = (p[i], p[(i + 1) % p.len()]);
        s += a.x * b.y - a.y * b.x;
    }
    s / 2.0
}

/// Indices of `pts` that survive removing consecutive duplicates and (nearly) collinear
/// vertices of the loop: a vertex goes when it is within `tol` (m) of its predecessor or of its
/// neighbours' chord line. Empty when fewer than three vertices survive.
pub fn clean_loop_indices(pts: &[Point2<f64>], tol: f64) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..pts.len()).collect();
    let mut changed = true;
    while changed && idx.len() >= 3 {
        changed = false;
        let n = idx.len();
        for k in 0..n {
            let prev = pts[idx[(k + n - 1) % n]];
            let cur = pts[idx[k]];
            let next = pts[idx[(k + 1) % n]];
            let chord = next - prev;
            let len = chord.norm();
            let off = if len <= tol {
                (cur - prev).norm()
            } else {
                cross2(&chord, &(cur - prev)).abs() / len
            };
            if (cur - prev).norm() <= tol || off <= tol {
                idx.remove(k);
                changed = true;
                break;
            }
        }
    }
    if idx.len() < 3 { Vec::new() } else { idx }
}

/// Whether the horizontal ray from `p` towards `+x` crosses the edge `[a, b]` (half-open in
/// `y`, so a vertex on the ray is counted once).
#[inline]
fn ray_crosses(p: &Point2<f64>, a: &Point2<f64>, b: &Point2<f64>) -> bool {
    (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x)
}

/// Whether the 2-D point is inside the closed loop `poly` by the crossing-number (even–odd)
/// rule. A point on the boundary may go either way; use [`locate_in_polygon`] with a tolerance
/// where that matters.
#[inline]
pub fn point_in_polygon(p: &Point2<f64>, poly: &[Point2<f64>]) -> bool {
    let n = poly.len();
    let mut inside = false;
    for i in 0..n {
        if ray_crosses(p, &poly[i], &poly[(i + 1) % n]) {
            inside = !inside;
        }
    }
    inside
}

/// Where a point lies relative to a polygon: the crossing-number answer and the distance to the
/// boundary, from one pass over the edges.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolygonLocation {
    /// Inside by the crossing-number rule (either way on the boundary).
    pub inside: bool,
    /// The distance (m) from the point to the nearest boundary edge (`+∞` for no edges).
    pub boundary_distance: f64,
}

impl PolygonLocation {
    /// Inside, or within `tol` (m) of the boundary.
    #[inline]
    pub fn within(&self, tol: f64) -> bool {
        self.inside || self.boundary_distance <= tol
    }
}

/// [`PolygonLocation`] of `p` for the closed loop whose vertices `ring` yields in order (an
/// iterator, so the caller can project the vertices on the fly without allocating).
#[inline]
pub fn locate_in_polygon(
    p: &Point2<f64>,
    ring: impl IntoIterator<Item = Point2<f64>>,
) -> PolygonLocation {
    let mut it = ring.into_iter();
    let mut out = PolygonLocation {
        inside: false,
        boundary_distance: f64::INFINITY,
    };
    let Some(first) = it.next() else {
        return out;
    };
    let mut edge = |a: &Point2<f64>, b: &Point2<f64>| {
        if ray_crosses(p, a, b) {
            out.inside = !out.inside;
        }
        out.boundary_distance = out.boundary_distance.min(point_segment_distance(p, a, b));
    };
    let mut prev = first;
    for q in it {
        edge(&prev, &q);
        prev = q;
    }
    edge(&prev, &first);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::test_shapes::l_shape;
    use nalgebra::{Rotation2, Vector2};
    use proptest::prelude::*;

    fn square() -> Vec<Point3<f64>> {
        vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(1.0, 1.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
        ]
    }

    #[test]
    fn newell_of_unit_square_is_twice_area_along_z() {
        let n = newell(&square());
        assert!((n - Vector3::new(0.0, 0.0, 2.0)).norm() < 1e-15);
        assert_eq!(perimeter(&square()), 4.0);
        assert_eq!(newell(&[]), Vector3::zeros());
    }

    #[test]
    fn centroid_of_non_convex_l() {
        let pts: Vec<Point3<f64>> = l_shape()
            .iter()
            .map(|p| Point3::new(p.x, p.y, 0.0))
            .collect();
        let c = polygon_centroid(&pts, &Vector3::z());
        assert!((c - Point3::new(5.0 / 6.0, 5.0 / 6.0, 0.0)).norm() < 1e-12);
        assert_eq!(signed_area(&l_shape()), 3.0);
    }

    #[test]
    fn cleaning_drops_duplicates_and_collinear_points() {
        let pts = [
            Point2::new(0.0, 0.0),
            Point2::new(0.0, 0.0),
            Point2::new(0.5, 1e-12),
            Point2::new(1.0, 0.0),
            Point2::new(1.0, 1.0),
        ];
        assert_eq!(clean_loop_indices(&pts, 1e-9), vec![1, 3, 4]);
        let line = [
            Point2::new(0.0, 0.0),
            Point2::new(1.0, 0.0),
            Point2::new(2.0, 0.0),
        ];
        assert!(clean_loop_indices(&line, 1e-9).is_empty());
    }

    #[test]
    fn the_notch_of_the_l_is_outside() {
        let l = l_shape();
        assert!(point_in_polygon(&Point2::new(0.5, 1.5), &l));
        assert!(!point_in_polygon(&Point2::new(1.5, 1.5), &l));
        let at = |x, y| locate_in_polygon(&Point2::new(x, y), l.iter().copied());
        assert_eq!(at(1.5, 1.5).boundary_distance, 0.5);
        assert!(!at(1.5, 1.5).within(0.4) && at(1.5, 1.5).within(0.5));
        assert!(at(0.5, 0.5).inside);
        assert!(at(2.0 + 1e-10, 0.5).within(1e-9) && !at(2.0 + 1e-10, 0.5).inside);
        assert!(!locate_in_polygon(&Point2::origin(), []).within(1.0));
    }

    proptest! {
        /// Inside/outside does not change under a rigid motion of point and polygon together
        /// (points kept away from the boundary, where either answer is allowed).
        #[test]
        fn point_in_polygon_is_invariant_under_rigid_motion(
            x in -0.5f64..2.5, y in -0.5f64..2.5,
            angle in -3.2f64..3.2, tx in -10.0f64..10.0, ty in -10.0f64..10.0,
        ) {
            let l = l_shape();
            let p = Point2::new(x, y);
            let loc = locate_in_polygon(&p, l.iter().copied());
            prop_assume!(loc.boundary_distance > 1e-6);
            let rot = Rotation2::new(angle);
            let t = Vector2::new(tx, ty);
            let moved: Vec<Point2<f64>> = l.iter().map(|q| rot * q + t).collect();
            prop_assert_eq!(point_in_polygon(&(rot * p + t), &moved), loc.inside);
            let moved_loc = locate_in_polygon(&(rot * p + t), moved.iter().copied());
            prop_assert!((moved_loc.boundary_distance - loc.boundary_distance).abs() < 1e-9);
            prop_assert_eq!(point_in_polygon(&p, &l), loc.inside);
        }
    }
}
