//! The face checks of validation that are specific to models: the self-intersection test of a
//! face loop, and the triangulation of a face in 3-D. The primitives underneath (Newell
//! normals, perimeter, centroid, ear clipping, point–segment distance, bounding boxes) are the
//! geometry kernel's ([`crate::geometry`]); they are re-exported here where validation uses
//! them.

use nalgebra::{Point2, Point3, Vector3};

pub use crate::geometry::Aabb;
pub(crate) use crate::geometry::{newell, perimeter, polygon_centroid};
use crate::geometry::{point_segment_distance, triangulate};

/// Projects a planar polygon with normal `n` onto the coordinate plane most orthogonal to it.
pub(crate) fn project(points: &[Point3<f64>], n: &Vector3<f64>) -> Vec<Point2<f64>> {
    let axis = n.iamax();
    let (i, j) = match axis {
        0 => (1, 2),
        1 => (2, 0),
        _ => (0, 1),
    };
    points.iter().map(|p| Point2::new(p[i], p[j])).collect()
}

fn orient(a: &Point2<f64>, b: &Point2<f64>, c: &Point2<f64>) -> f64 {
    (b - a).perp(&(c - a))
}

fn segments_meet(
    a: &Point2<f64>,
    b: &Point2<f64>,
    c: &Point2<f64>,
    d: &Point2<f64>,
    eps: f64,
) -> bool {
    let o1 = orient(a, b, c);
    let o2 = orient(a, b, d);
    let o3 = orient(c, d, a);
    let o4 = orient(c, d, b);
    if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
        return true;
    }
    point_segment_distance(c, a, b) <= eps
        || point_segment_distance(d, a, b) <= eps
        || point_segment_distance(a, c, d) <= eps
        || point_segment_distance(b, c, d) <= eps
}

/// The first pair of boundary edges `(i, j)` (edge `i` runs from point `i` to `i+1`) of the
/// polygon that cross or touch, if any; `eps` is an absolute distance. Adjacent edges only
/// "meet" when the boundary doubles back on itself.
pub(crate) fn self_intersection(
    points: &[Point3<f64>],
    n: &Vector3<f64>,
    eps: f64,
) -> Option<(usize, usize)> {
    let p = project(points, n);
    let m = p.len();
    for i in 0..m {
        let (a, b) = (p[i], p[(i + 1) % m]);
        // Adjacent edge i, i+1: a spike when the next edge runs back along this one.
        let c = p[(i + 2) % m];
        let u = b - a;
        let w = c - b;
        if u.perp(&w).abs() <= eps * (u.norm() + w.norm()) && u.dot(&w) < 0.0 {
            return Some((i, (i + 1) % m));
        }
        for j in i + 2..m {
            if i == 0 && j == m - 1 {
                continue; // adjacent through point 0
            }
            let (c, d) = (p[j], p[(j + 1) % m]);
            if segments_meet(&a, &b, &c, &d, eps) {
                return Some((i, j));
            }
        }
    }
    None
}

/// Triangulates a simple planar polygon with normal `n` (projected onto the coordinate plane
/// most orthogonal to `n`, then [`triangulate`]d); returns triangles as index triples into
/// `points`, counter-clockwise about `n`.
pub(crate) fn triangulate_polygon(points: &[Point3<f64>], n: &Vector3<f64>) -> Vec<[usize; 3]> {
    triangulate(&project(points, n))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn l_shape() -> Vec<Point3<f64>> {
        crate::geometry::test_shapes::L_XY
            .iter()
            .map(|&(x, y)| Point3::new(x, y, 0.0))
            .collect()
    }

    #[test]
    fn l_face_triangles_are_counter_clockwise_about_its_normal() {
        let pts = l_shape();
        assert!(self_intersection(&pts, &Vector3::z(), 1e-9).is_none());
        let tris = triangulate_polygon(&pts, &Vector3::z());
        assert_eq!(tris.len(), 4);
        let area: f64 = tris
            .iter()
            .map(|t| 0.5 * (pts[t[1]] - pts[t[0]]).cross(&(pts[t[2]] - pts[t[0]])).z)
            .sum();
        assert!((area - 3.0).abs() < 1e-12);
        for t in &tris {
            assert!((pts[t[1]] - pts[t[0]]).cross(&(pts[t[2]] - pts[t[0]])).z > 1e-12);
        }
        // Seen from below (normal −z, loop reversed) it still works.
        let rev: Vec<_> = pts.iter().rev().copied().collect();
        let tris = triangulate_polygon(&rev, &-Vector3::z());
        for t in &tris {
            assert!((rev[t[1]] - rev[t[0]]).cross(&(rev[t[2]] - rev[t[0]])).z < -1e-12);
        }
        // A face whose normal's dominant component is negative projects clockwise.
        let down: Vec<_> = pts.iter().map(|p| Point3::new(p.y, p.x, 0.0)).collect();
        let tris = triangulate_polygon(&down, &-Vector3::z());
        for t in &tris {
            assert!(
                (down[t[1]] - down[t[0]])
                    .cross(&(down[t[2]] - down[t[0]]))
                    .z
                    < -1e-12
            );
        }
    }

    #[test]
    fn bowtie_self_intersects() {
        let mut pts: Vec<Point3<f64>> = l_shape()[..4].to_vec();
        pts[3] = Point3::new(0.0, 1.0, 0.0);
        pts[2] = Point3::new(2.0, 1.0, 0.0);
        assert!(self_intersection(&pts, &Vector3::z(), 1e-9).is_none());
        pts.swap(2, 3);
        assert!(self_intersection(&pts, &Vector3::z(), 1e-9).is_some());
    }
}
