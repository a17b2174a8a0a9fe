//! Small polygon geometry used to validate faces: Newell normals, area and centroid of a planar
//! (possibly non-convex) polygon, a self-intersection test, and the axis-aligned bounding box.
//!
//! Newell's method sums `(yᵢ − yᵢ₊₁)(zᵢ + zᵢ₊₁)` and its cyclic variants over the boundary; the
//! result is twice the vector area of the polygon. It is exact for planar polygons of any shape
//! (convex or not) and gives the least-squares plane normal for slightly non-planar ones, which
//! is what the planarity check needs.

use nalgebra::{Point2, Point3, Vector3};

/// Twice the vector area of the closed polygon `points` (Newell's method). Its direction is the
/// normal for which the loop is counter-clockwise.
pub(crate) fn newell(points: &[Point3<f64>]) -> Vector3<f64> {
    let mut n = Vector3::zeros();
    // Subtract the first point to keep the sums well conditioned far from the origin.
    let o = points[0];
    for i in 0..points.len() {
        let a = points[i] - o;
        let b = points[(i + 1) % points.len()] - o;
        n += a.cross(&b);
    }
    n
}

/// Perimeter of the closed polygon.
pub(crate) fn perimeter(points: &[Point3<f64>]) -> f64 {
    (0..points.len())
        .map(|i| (points[(i + 1) % points.len()] - points[i]).norm())
        .sum()
}

/// Area centroid of a planar polygon with unit normal `n` (fan of signed triangles from the
/// first vertex; correct for non-convex simple polygons).
pub(crate) fn polygon_centroid(points: &[Point3<f64>], n: &Vector3<f64>) -> Point3<f64> {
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

fn point_segment_distance(p: &Point2<f64>, a: &Point2<f64>, b: &Point2<f64>) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * t)).norm()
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

/// Triangulates a simple planar polygon with normal `n` by ear clipping; returns triangles
/// as index triples into `points`, counter-clockwise about `n`. Collinear boundary vertices are
/// never the tip of an ear, so no triangle is degenerate. `O(m³)` in the worst case, fine for
/// the face sizes [`ModelLimits`](super::ModelLimits) allows.
pub(crate) fn triangulate_polygon(points: &[Point3<f64>], n: &Vector3<f64>) -> Vec<[usize; 3]> {
    let p = project(points, n);
    let m = p.len();
    let area2: f64 = (0..m)
        .map(|i| p[i].coords.perp(&p[(i + 1) % m].coords))
        .sum();
    let sign = if area2 >= 0.0 { 1.0 } else { -1.0 };
    let scale = area2.abs().max(f64::MIN_POSITIVE);
    let mut idx: Vec<usize> = (0..m).collect();
    let mut out = Vec::with_capacity(m.saturating_sub(2));
    while idx.len() > 3 {
        let k = idx.len();
        let ear = (0..k).find(|&i| {
            let (a, b, c) = (idx[(i + k - 1) % k], idx[i], idx[(i + 1) % k]);
            if sign * orient(&p[a], &p[b], &p[c]) <= 1e-12 * scale {
                return false;
            }
            idx.iter().all(|&q| {
                if q == a || q == b || q == c || p[q] == p[a] || p[q] == p[b] || p[q] == p[c] {
                    return true;
                }
                let inside = sign * orient(&p[a], &p[b], &p[q]) >= 0.0
                    && sign * orient(&p[b], &p[c], &p[q]) >= 0.0
                    && sign * orient(&p[c], &p[a], &p[q]) >= 0.0;
                !inside
            })
        });
        match ear {
            Some(i) => {
                out.push([idx[(i + k - 1) % k], idx[i], idx[(i + 1) % k]]);
                idx.remove(i);
            }
            None => {
                // Numerically hopeless remainder: fan it (never reached for valid faces).
                for j in 1..k - 1 {
                    out.push([idx[0], idx[j], idx[j + 1]]);
                }
                return out;
            }
        }
    }
    out.push([idx[0], idx[1], idx[2]]);
    out
}

/// An axis-aligned bounding box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    /// Minimum corner.
    pub min: Point3<f64>,
    /// Maximum corner.
    pub max: Point3<f64>,
}

impl Aabb {
    /// The bounding box of a non-empty set of points (a degenerate box at the origin if empty).
    pub fn of_points<'a>(points: impl IntoIterator<Item = &'a Point3<f64>>) -> Aabb {
        let mut it = points.into_iter();
        let Some(first) = it.next() else {
            return Aabb {
                min: Point3::origin(),
                max: Point3::origin(),
            };
        };
        let (mut min, mut max) = (*first, *first);
        for p in it {
            min = min.inf(p);
            max = max.sup(p);
        }
        Aabb { min, max }
    }

    /// `max − min`.
    pub fn extents(&self) -> Vector3<f64> {
        self.max - self.min
    }

    /// The centre of the box.
    pub fn center(&self) -> Point3<f64> {
        nalgebra::center(&self.min, &self.max)
    }

    /// Length of the diagonal.
    pub fn diagonal(&self) -> f64 {
        self.extents().norm()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
    }

    #[test]
    fn centroid_of_non_convex_l() {
        // L: unit square [0,2]x[0,1] plus [0,1]x[1,2]; centroid (5/6, 5/6).
        let pts: Vec<Point3<f64>> = [(0., 0.), (2., 0.), (2., 1.), (1., 1.), (1., 2.), (0., 2.)]
            .iter()
            .map(|&(x, y)| Point3::new(x, y, 0.0))
            .collect();
        let c = polygon_centroid(&pts, &Vector3::z());
        assert!((c - Point3::new(5.0 / 6.0, 5.0 / 6.0, 0.0)).norm() < 1e-12);
        assert!(self_intersection(&pts, &Vector3::z(), 1e-9).is_none());
        let tris = triangulate_polygon(&pts, &Vector3::z());
        assert_eq!(tris.len(), 4);
        let area: f64 = tris
            .iter()
            .map(|t| 0.5 * (pts[t[1]] - pts[t[0]]).cross(&(pts[t[2]] - pts[t[0]])).z)
            .sum();
        assert!((area - 3.0).abs() < 1e-12);
        // Every triangle is counter-clockwise and non-degenerate.
        for t in &tris {
            assert!((pts[t[1]] - pts[t[0]]).cross(&(pts[t[2]] - pts[t[0]])).z > 1e-12);
        }
        // Seen from below (normal −z, loop reversed) it still works.
        let rev: Vec<_> = pts.iter().rev().copied().collect();
        let tris = triangulate_polygon(&rev, &-Vector3::z());
        for t in &tris {
            assert!((rev[t[1]] - rev[t[0]]).cross(&(rev[t[2]] - rev[t[0]])).z < -1e-12);
        }
    }

    #[test]
    fn bowtie_self_intersects() {
        let mut pts = square();
        pts.swap(2, 3);
        assert!(self_intersection(&pts, &Vector3::z(), 1e-9).is_some());
    }
}
