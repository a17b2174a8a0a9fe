//! Triangulation of a simple polygon by ear clipping.

use nalgebra::Point2;

/// The smallest turn of an ear, relative to the polygon's size: a vertex `b` between `a` and
/// `c` is an ear tip only when `(b − a) × (c − a)` (twice the ear's area, signed by the loop's
/// orientation) exceeds `EAR_TURN` times twice the polygon's area. So collinear and numerically
/// straight boundary vertices are never the tip of an ear, and no triangle is degenerate.
pub const EAR_TURN: f64 = 1e-12;

fn orient(a: &Point2<f64>, b: &Point2<f64>, c: &Point2<f64>) -> f64 {
    (b - a).perp(&(c - a))
}

/// Triangulates the simple 2-D polygon `p` (either orientation, convex or not, collinear
/// vertices allowed) by ear clipping. Returns `p.len() − 2` triangles as index triples into
/// `p`, each with the loop's own orientation (counter-clockwise for a counter-clockwise loop).
///
/// Never panics and always terminates: if no valid ear exists (a self-intersecting or
/// numerically degenerate input), the most convex vertex is clipped instead. `O(m³)` in the
/// worst case, fine for the face sizes of contact models.
pub fn triangulate(p: &[Point2<f64>]) -> Vec<[usize; 3]> {
    let m = p.len();
    if m < 3 {
        return Vec::new();
    }
    let area2: f64 = (0..m)
        .map(|i| p[i].coords.perp(&p[(i + 1) % m].coords))
        .sum();
    let sign = if area2 >= 0.0 { 1.0 } else { -1.0 };
    let min_turn = EAR_TURN * area2.abs();
    let mut ring: Vec<usize> = (0..m).collect();
    let mut out = Vec::with_capacity(m - 2);
    while ring.len() > 3 {
        let k = ring.len();
        let mut best: Option<(usize, f64)> = None;
        let mut ear = None;
        for i in 0..k {
            let (a, b, c) = (ring[(i + k - 1) % k], ring[i], ring[(i + 1) % k]);
            let turn = sign * orient(&p[a], &p[b], &p[c]);
            if best.is_none_or(|(_, t)| turn > t) {
                best = Some((i, turn));
            }
            if turn <= min_turn {
                continue;
            }
            let blocked = ring.iter().any(|&q| {
                q != a
                    && q != b
                    && q != c
                    && p[q] != p[a]
                    && p[q] != p[b]
                    && p[q] != p[c]
                    && sign * orient(&p[a], &p[b], &p[q]) >= 0.0
                    && sign * orient(&p[b], &p[c], &p[q]) >= 0.0
                    && sign * orient(&p[c], &p[a], &p[q]) >= 0.0
            });
            if !blocked {
                ear = Some(i);
                break;
            }
        }
        let Some(i) = ear.or(best.map(|(i, _)| i)) else {
            break;
        };
        out.push([ring[(i + k - 1) % k], ring[i], ring[(i + 1) % k]]);
        ring.remove(i);
    }
    out.push([ring[0], ring[1], ring[2]]);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::polygon::signed_area;
    use crate::geometry::test_shapes::l_shape;
    use proptest::prelude::*;

    fn pts(xy: &[(f64, f64)]) -> Vec<Point2<f64>> {
        xy.iter().map(|&(x, y)| Point2::new(x, y)).collect()
    }

    fn tri_area(p: &[Point2<f64>], t: &[usize; 3]) -> f64 {
        signed_area(&[p[t[0]], p[t[1]], p[t[2]]])
    }

    #[test]
    fn l_shape_in_both_orientations() {
        let l = l_shape();
        let tris = triangulate(&l);
        assert_eq!(tris.len(), 4);
        let area: f64 = tris.iter().map(|t| tri_area(&l, t)).sum();
        assert!((area - 3.0).abs() < 1e-12);
        assert!(tris.iter().all(|t| tri_area(&l, t) > 1e-12));
        let rev: Vec<_> = l.iter().rev().copied().collect();
        let tris = triangulate(&rev);
        assert!(tris.iter().all(|t| tri_area(&rev, t) < -1e-12));
    }

    #[test]
    fn collinear_vertices_are_never_ear_tips() {
        let sq = pts(&[(0.0, 0.0), (0.5, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]);
        let tris = triangulate(&sq);
        assert_eq!(tris.len(), 3);
        let area: f64 = tris.iter().map(|t| tri_area(&sq, t)).sum();
        assert!((area - 1.0).abs() < 1e-12);
        assert!(tris.iter().all(|t| tri_area(&sq, t) > 0.0));
        assert!(triangulate(&sq[..2]).is_empty());
    }

    #[test]
    fn a_bowtie_still_terminates() {
        let bow = pts(&[(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)]);
        assert_eq!(triangulate(&bow).len(), 2);
    }

    proptest! {
        /// Star-shaped polygons (random radii around the origin): the triangles tile the
        /// polygon, so their areas sum to the polygon's area and each has the loop's
        /// orientation.
        #[test]
        fn triangle_areas_sum_to_the_polygon_area(
            radii in prop::collection::vec(0.2f64..2.0, 3..24),
            clockwise in any::<bool>(),
        ) {
            let n = radii.len();
            let mut poly: Vec<Point2<f64>> = radii
                .iter()
                .enumerate()
                .map(|(i, r)| {
                    let a = std::f64::consts::TAU * i as f64 / n as f64;
                    Point2::new(r * a.cos(), r * a.sin())
                })
                .collect();
            if clockwise {
                poly.reverse();
            }
            let tris = triangulate(&poly);
            prop_assert_eq!(tris.len(), n - 2);
            let total: f64 = tris.iter().map(|t| tri_area(&poly, t)).sum();
            let want = signed_area(&poly);
            prop_assert!((total - want).abs() < 1e-9 * want.abs(), "{} vs {}", total, want);
            for t in &tris {
                prop_assert!(tri_area(&poly, t) * want >= 0.0);
            }
        }
    }
}
