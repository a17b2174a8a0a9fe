//! The intersection of two simple polygons (convex or not), as boundary loops.
//!
//! Each polygon is triangulated ([`triangulate`]); every pair of triangles whose bounding
//! boxes overlap is intersected with Sutherland–Hodgman clipping (exact for a convex clip
//! polygon). The convex pieces tile the intersection with disjoint interiors, so the boundary of
//! their union follows by *edge cancellation*: after merging vertices within `tol` and splitting
//! every piece edge at the vertices lying on it (T-junctions), each interior edge occurs once in
//! each direction and cancels; the remaining directed edges chain into the boundary loops
//! (counter-clockwise outer loops, clockwise holes). Finally duplicate and collinear boundary
//! points are removed and slivers thinner than `tol` dropped. The scheme has no special cases
//! for coincident edges or vertices, which are the *normal* situation in contact (faces sharing
//! edges exactly).

use nalgebra::Point2;

use super::polygon::{clean_loop_indices, cross2, signed_area};
use super::segment::point_segment_distance;
use super::triangulate::triangulate;

/// Sutherland–Hodgman: `subject` clipped by the convex counter-clockwise polygon `clip`.
fn clip_convex(subject: &[Point2<f64>], clip: &[Point2<f64>]) -> Vec<Point2<f64>> {
    let mut out = subject.to_vec();
    for i in 0..clip.len() {
        if out.is_empty() {
            break;
        }
        let (a, b) = (clip[i], clip[(i + 1) % clip.len()]);
        let e = b - a;
        let side = |p: &Point2<f64>| cross2(&e, &(p - a));
        let input = std::mem::take(&mut out);
        for j in 0..input.len() {
            let (p, q) = (input[j], input[(j + 1) % input.len()]);
            let (sp, sq) = (side(&p), side(&q));
            if sp >= 0.0 {
                out.push(p);
            }
            if (sp >= 0.0) != (sq >= 0.0) {
                let t = sp / (sp - sq);
                out.push(p + (q - p) * t);
            }
        }
    }
    out
}

/// The 2-D bounding box `(lo, hi)` of the points.
fn bbox(p: &[Point2<f64>]) -> (Point2<f64>, Point2<f64>) {
    let mut lo = Point2::new(f64::INFINITY, f64::INFINITY);
    let mut hi = Point2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
    for q in p {
        lo = Point2::new(lo.x.min(q.x), lo.y.min(q.y));
        hi = Point2::new(hi.x.max(q.x), hi.y.max(q.y));
    }
    (lo, hi)
}

/// The intersection of two simple counter-clockwise 2-D polygons (possibly non-convex) as
/// boundary loops: counter-clockwise loops bound material, clockwise loops are holes. `tol`
/// (m) merges vertices, drops collinear boundary points and discards slivers thinner than it,
/// so polygons that only share an edge or a corner give no loop.
pub fn intersect_polygons(a: &[Point2<f64>], b: &[Point2<f64>], tol: f64) -> Vec<Vec<Point2<f64>>> {
    let ta = triangulate(a);
    let tb = triangulate(b);
    let mut pieces: Vec<Vec<Point2<f64>>> = Vec::new();
    for t1 in &ta {
        let p1: Vec<Point2<f64>> = t1.iter().map(|&i| a[i]).collect();
        let (lo1, hi1) = bbox(&p1);
        for t2 in &tb {
            let p2: Vec<Point2<f64>> = t2.iter().map(|&i| b[i]).collect();
            let (lo2, hi2) = bbox(&p2);
            if lo1.x > hi2.x || lo2.x > hi1.x || lo1.y > hi2.y || lo2.y > hi1.y {
                continue;
            }
            let piece = clip_convex(&p1, &p2);
            if piece.len() >= 3 && signed_area(&piece) > 0.0 {
                pieces.push(piece);
            }
        }
    }
    union_boundary(&pieces, tol)
}

/// Index of `p` in `verts`, merging with an existing vertex within `tol`.
fn vertex_id(verts: &mut Vec<Point2<f64>>, p: Point2<f64>, tol: f64) -> usize {
    if let Some(i) = verts.iter().position(|q| (q - p).norm() <= tol) {
        return i;
    }
    verts.push(p);
    verts.len() - 1
}

/// Boundary loops of the union of counter-clockwise convex pieces with pairwise disjoint
/// interiors.
fn union_boundary(pieces: &[Vec<Point2<f64>>], tol: f64) -> Vec<Vec<Point2<f64>>> {
    let mut verts: Vec<Point2<f64>> = Vec::new();
    let mut raw_edges: Vec<(usize, usize)> = Vec::new();
    for piece in pieces {
        let ids: Vec<usize> = piece
            .iter()
            .map(|p| vertex_id(&mut verts, *p, tol))
            .collect();
        for k in 0..ids.len() {
            let (i, j) = (ids[k], ids[(k + 1) % ids.len()]);
            if i != j {
                raw_edges.push((i, j));
            }
        }
    }
    // Split at T-junctions: every vertex lying on an edge's interior.
    let mut edges: Vec<(usize, usize)> = Vec::new();
    for &(i, j) in &raw_edges {
        let (a, b) = (verts[i], verts[j]);
        let d = b - a;
        let l2 = d.norm_squared();
        let mut on: Vec<(f64, usize)> = (0..verts.len())
            .filter(|&k| k != i && k != j)
            .filter_map(|k| {
                let t = (verts[k] - a).dot(&d) / l2;
                (t > 0.0 && t < 1.0 && point_segment_distance(&verts[k], &a, &b) <= tol)
                    .then_some((t, k))
            })
            .collect();
        on.sort_by(|x, y| x.0.total_cmp(&y.0));
        let mut prev = i;
        for (_, k) in on {
            edges.push((prev, k));
            prev = k;
        }
        edges.push((prev, j));
    }
    // Cancel opposite pairs.
    let mut alive = vec![true; edges.len()];
    for e in 0..edges.len() {
        if !alive[e] {
            continue;
        }
        let (i, j) = edges[e];
        if let Some(f) = (0..edges.len()).find(|&f| alive[f] && f != e && edges[f] == (j, i)) {
            alive[e] = false;
            alive[f] = false;
        }
    }
    // Chain the remaining directed edges into loops.
    let mut loops = Vec::new();
    for start in 0..edges.len() {
        if !alive[start] {
            continue;
        }
        alive[start] = false;
        let mut ring = vec![edges[start].0];
        let mut cur = edges[start].1;
        let mut guard = 0;
        while cur != ring[0] && guard <= edges.len() {
            guard += 1;
            ring.push(cur);
            match (0..edges.len()).find(|&f| alive[f] && edges[f].0 == cur) {
                Some(f) => {
                    alive[f] = false;
                    cur = edges[f].1;
                }
                None => break,
            }
        }
        let pts: Vec<Point2<f64>> = ring.iter().map(|&i| verts[i]).collect();
        let idx = clean_loop_indices(&pts, tol);
        if idx.len() < 3 {
            continue;
        }
        let clean: Vec<Point2<f64>> = idx.iter().map(|&i| pts[i]).collect();
        let (lo, hi) = bbox(&clean);
        let extent = (hi - lo).norm();
        // Discard slivers thinner than tol.
        if signed_area(&clean).abs() <= tol * extent {
            continue;
        }
        loops.push(clean);
    }
    loops
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<Point2<f64>> {
        vec![
            Point2::new(x0, y0),
            Point2::new(x1, y0),
            Point2::new(x1, y1),
            Point2::new(x0, y1),
        ]
    }

    fn total_area(loops: &[Vec<Point2<f64>>]) -> f64 {
        loops.iter().map(|l| signed_area(l)).sum()
    }

    #[test]
    fn overlapping_squares_give_one_square() {
        let loops = intersect_polygons(&rect(0.0, 0.0, 2.0, 2.0), &rect(1.0, 1.0, 3.0, 3.0), 1e-9);
        assert_eq!(loops.len(), 1);
        assert_eq!(loops[0].len(), 4);
        assert!((total_area(&loops) - 1.0).abs() < 1e-12);
        // Sharing only an edge: nothing.
        let touch = intersect_polygons(&rect(0.0, 0.0, 1.0, 1.0), &rect(1.0, 0.0, 2.0, 1.0), 1e-9);
        assert!(touch.is_empty());
    }

    proptest! {
        /// Two axis-aligned rectangles: the intersection's area is the product of the overlaps
        /// of their sides.
        #[test]
        fn rectangle_overlap_area(
            a in prop::array::uniform4(-1.0f64..1.0), b in prop::array::uniform4(-1.0f64..1.0),
        ) {
            let r = |v: [f64; 4]| (v[0].min(v[1]), v[2].min(v[3]), v[0].max(v[1]), v[2].max(v[3]));
            let (ra, rb) = (r(a), r(b));
            prop_assume!(ra.2 - ra.0 > 1e-3 && ra.3 - ra.1 > 1e-3);
            prop_assume!(rb.2 - rb.0 > 1e-3 && rb.3 - rb.1 > 1e-3);
            let ox = (ra.2.min(rb.2) - ra.0.max(rb.0)).max(0.0);
            let oy = (ra.3.min(rb.3) - ra.1.max(rb.1)).max(0.0);
            prop_assume!(ox == 0.0 || ox > 1e-6);
            prop_assume!(oy == 0.0 || oy > 1e-6);
            let loops = intersect_polygons(
                &rect(ra.0, ra.1, ra.2, ra.3),
                &rect(rb.0, rb.1, rb.2, rb.3),
                1e-12,
            );
            prop_assert!((total_area(&loops) - ox * oy).abs() < 1e-9);
        }
    }
}
