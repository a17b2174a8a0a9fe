//! Contacting areas of principal contacts and the elementary contacts on their boundary
//! (paper §2.1, Fig. 2; DESIGN.md §3).
//!
//! A principal contact (PC) pairs one feature of the manipulated object with one feature of the
//! environment. Its *contacting area* is the set of points the two features share:
//!
//! | PC              | contacting area                                   | ECs                      |
//! |-----------------|---------------------------------------------------|--------------------------|
//! | face-face       | intersection of two coplanar polygons (polygons)  | one per boundary vertex  |
//! | edge-face       | the part of the edge inside the face (segments)   | one per segment end      |
//! | face-edge       | the part of the edge inside the face (segments)   | one per segment end      |
//! | vertex-face     | the vertex (point)                                | one                      |
//! | face-vertex     | the vertex (point)                                | one                      |
//! | edge-edge       | the crossing point of the two edges (point)       | one                      |
//!
//! An elementary contact (EC) sits at every boundary point of the area, all with the same
//! normal, oriented **from the environment towards the manipulated object**. The same face-face
//! PC therefore yields 3, 4, 6 … ECs depending on how the two faces overlap (Fig. 2).
//!
//! # Conventions
//!
//! * Every input is in the **environment frame**: the caller first maps the moving object's
//!   features through its pose. Faces are polygon loops, counter-clockwise seen from outside
//!   their own body (so CCW about their outward normal). They may be *non-convex* simple
//!   polygons (an L-shaped face is fine); holes are not part of a face.
//! * `tol` is a length tolerance (m): points closer than `tol` are merged, boundary points
//!   whose distance to the line through their neighbours is below `tol` are dropped
//!   (collinear), a point within `tol` of a polygon's boundary counts as on it, and pieces
//!   thinner than `tol` (an overlap that degenerates to a segment or a point) are discarded, so
//!   two faces touching only along an edge or at a corner give an *empty* face-face area.
//!
//! # How face-face intersection is computed
//!
//! Both faces are projected into 2-D coordinates of the fixed face's plane. Each is
//! triangulated by ear clipping (which handles non-convex simple polygons); every pair of
//! triangles whose bounding boxes overlap is intersected with Sutherland–Hodgman clipping
//! (exact for convex clip polygons). The convex pieces tile the intersection with disjoint
//! interiors, so the boundary of their union is obtained by *edge cancellation*: after
//! merging vertices within `tol` and splitting every piece edge at the vertices lying on it
//! (T-junctions), each interior edge occurs once in each direction and cancels; the remaining
//! directed edges chain into the boundary loops (counter-clockwise outer loops about the fixed
//! normal, clockwise holes). Finally duplicate and collinear boundary points are removed.
//! This was written by hand rather than pulling in `geo`/`i_overlay`: those crates are not
//! available offline here, the faces involved have a handful of vertices, and the
//! triangle-clip-and-cancel scheme has no special cases for coincident edges or vertices, which
//! are the *normal* situation in contact (faces sharing edges exactly).

use nalgebra::{Point2, Point3, Unit, Vector2, Vector3};
use thiserror::Error;

use crate::contact::ElementaryContact;

/// Why a contacting area could not be computed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum AreaError {
    /// A polygon has fewer than three distinct, non-collinear vertices.
    #[error("degenerate polygon: fewer than three non-collinear vertices (within tolerance)")]
    DegeneratePolygon,
    /// A segment has (nearly) zero length.
    #[error("degenerate edge: its end points coincide (within tolerance)")]
    DegenerateEdge,
    /// An input coordinate, normal or the tolerance is not finite, or a normal is zero.
    #[error("non-finite input, zero normal or invalid tolerance")]
    InvalidInput,
    /// Edge-edge contact between parallel edges (that is an edge-face-like degenerate PC).
    #[error("edge-edge contact between parallel edges has no crossing point")]
    ParallelEdges,
    /// The edge-edge normal is perpendicular to the orientation hint, so its sign is unknown.
    #[error("the orientation hint is perpendicular to the edge-edge normal")]
    AmbiguousOrientation,
}

/// The shape of a contacting area, in the environment frame.
#[derive(Debug, Clone, PartialEq)]
pub enum AreaShape {
    /// The features do not share a region of the PC's dimension (no overlap, or the overlap
    /// degenerated below the tolerance).
    Empty,
    /// A point (vertex-face, face-vertex, edge-edge).
    Point(Point3<f64>),
    /// One or more disjoint segments (edge-face, face-edge; a non-convex face can cut an
    /// edge into several pieces).
    Segments(Vec<[Point3<f64>; 2]>),
    /// One or more boundary loops (face-face). Loops counter-clockwise about the area's normal
    /// bound material; clockwise loops are holes.
    Polygons(Vec<Vec<Point3<f64>>>),
}

/// The contacting area of one principal contact and its elementary contacts.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactArea {
    /// The area's geometry (environment frame).
    pub shape: AreaShape,
    /// The contact normal shared by all ECs, from environment towards the manipulated object.
    pub normal: Unit<Vector3<f64>>,
    /// One EC per boundary point of the area (deduplicated, collinear points removed).
    pub ecs: Vec<ElementaryContact>,
}

impl ContactArea {
    fn empty(normal: Unit<Vector3<f64>>) -> Self {
        Self {
            shape: AreaShape::Empty,
            normal,
            ecs: Vec::new(),
        }
    }

    /// The area (m²) of a polygonal contacting area (holes subtracted); 0 otherwise.
    pub fn area(&self) -> f64 {
        match &self.shape {
            AreaShape::Polygons(loops) => loops
                .iter()
                .map(|l| newell(l).dot(&self.normal) / 2.0)
                .sum(),
            _ => 0.0,
        }
    }

    /// The total length (m) of a segment contacting area; 0 otherwise.
    pub fn length(&self) -> f64 {
        match &self.shape {
            AreaShape::Segments(segs) => segs.iter().map(|[a, b]| (b - a).norm()).sum(),
            _ => 0.0,
        }
    }

    /// Whether the features share nothing (no EC).
    pub fn is_empty(&self) -> bool {
        matches!(self.shape, AreaShape::Empty)
    }
}

/// Face-face PC: the intersection of a face of the manipulated object with a coplanar face of
/// the environment (opposite outward normals), with one EC per boundary vertex, all with
/// normal `fixed_normal` (the environment face's outward normal).
///
/// Both faces may be non-convex simple polygons. Coplanarity is the caller's guarantee; the
/// moving face is projected onto the fixed face's plane. Overlaps thinner than `tol` give an
/// [`AreaShape::Empty`] area.
pub fn face_face_area(
    moving_face: &[Point3<f64>],
    fixed_face: &[Point3<f64>],
    fixed_normal: &Unit<Vector3<f64>>,
    tol: f64,
) -> Result<ContactArea, AreaError> {
    check_tol(tol)?;
    check_normal(fixed_normal)?;
    check_points(moving_face)?;
    check_points(fixed_face)?;
    let frame = PlaneFrame::new(fixed_face[0], fixed_normal);
    let a = ccw_clean(&frame.project(moving_face), tol)?;
    let b = ccw_clean(&frame.project(fixed_face), tol)?;
    let loops = intersect_polygons_2d(&a, &b, tol);
    if loops.is_empty() {
        return Ok(ContactArea::empty(*fixed_normal));
    }
    let mut ec_points: Vec<Point3<f64>> = Vec::new();
    let loops3: Vec<Vec<Point3<f64>>> = loops
        .iter()
        .map(|l| l.iter().map(|p| frame.lift(p)).collect())
        .collect();
    for p in loops3.iter().flatten() {
        push_unique(&mut ec_points, *p, tol);
    }
    Ok(ContactArea {
        shape: AreaShape::Polygons(loops3),
        normal: *fixed_normal,
        ecs: make_ecs(&ec_points, fixed_normal),
    })
}

/// Edge-face PC: the part of an edge of the manipulated object that lies inside a face of the
/// environment (the edge lies in the face plane — the caller's guarantee). A non-convex face
/// can cut the edge into several sub-segments; one EC sits at each sub-segment end, normal
/// `fixed_normal`.
pub fn edge_face_area(
    edge: (Point3<f64>, Point3<f64>),
    fixed_face: &[Point3<f64>],
    fixed_normal: &Unit<Vector3<f64>>,
    tol: f64,
) -> Result<ContactArea, AreaError> {
    segment_in_face(edge, fixed_face, fixed_normal, *fixed_normal, tol)
}

/// Face-edge PC: the part of an edge of the environment that lies inside a face of the
/// manipulated object. The EC normal is `−moving_normal` (the object's face looks at the
/// environment's edge, so environment → object is against the object face's outward normal).
pub fn face_edge_area(
    moving_face: &[Point3<f64>],
    moving_normal: &Unit<Vector3<f64>>,
    fixed_edge: (Point3<f64>, Point3<f64>),
    tol: f64,
) -> Result<ContactArea, AreaError> {
    segment_in_face(fixed_edge, moving_face, moving_normal, -*moving_normal, tol)
}

/// Vertex-face PC: one EC at the object's vertex with the environment face's outward normal.
/// (Whether the vertex lies inside the face is the PC classifier's concern.)
pub fn vertex_face_ec(
    vertex: Point3<f64>,
    fixed_normal: &Unit<Vector3<f64>>,
) -> Result<ContactArea, AreaError> {
    point_area(vertex, fixed_normal.into_inner())
}

/// Face-vertex PC: one EC at the environment's vertex with normal `−moving_normal` (the
/// negated outward normal of the object's face).
pub fn face_vertex_ec(
    fixed_vertex: Point3<f64>,
    moving_normal: &Unit<Vector3<f64>>,
) -> Result<ContactArea, AreaError> {
    point_area(fixed_vertex, -moving_normal.into_inner())
}

/// Edge-edge PC: one EC at the crossing of the two edges' lines (the midpoint of their
/// closest points, which coincide when the edges touch), with normal along
/// `u_moving × u_fixed`.
///
/// **Orientation rule:** the normal is signed so that `normal · fixed_outward_hint > 0`, where
/// `fixed_outward_hint` is any vector pointing from the environment body's interior outwards
/// near the fixed edge — the sum of the outward normals of the two faces adjacent to the fixed
/// edge is the natural choice (for a convex edge it lies strictly inside the edge's outward
/// normal cone, so it is never perpendicular to a contact normal that separates the bodies).
/// Fails with [`AreaError::ParallelEdges`] for (nearly) parallel edges and with
/// [`AreaError::AmbiguousOrientation`] when the hint is perpendicular to the normal.
pub fn edge_edge_ec(
    moving_edge: (Point3<f64>, Point3<f64>),
    fixed_edge: (Point3<f64>, Point3<f64>),
    fixed_outward_hint: &Vector3<f64>,
) -> Result<ContactArea, AreaError> {
    let pts = [moving_edge.0, moving_edge.1, fixed_edge.0, fixed_edge.1];
    check_points(&pts)?;
    if !fixed_outward_hint.iter().all(|x| x.is_finite()) {
        return Err(AreaError::InvalidInput);
    }
    let d1 = moving_edge.1 - moving_edge.0;
    let d2 = fixed_edge.1 - fixed_edge.0;
    let (l1, l2) = (d1.norm(), d2.norm());
    if l1 == 0.0 || l2 == 0.0 {
        return Err(AreaError::DegenerateEdge);
    }
    let (u, w) = (d1 / l1, d2 / l2);
    let cross = u.cross(&w);
    let s = cross.norm();
    if s < 1e-9 {
        return Err(AreaError::ParallelEdges);
    }
    let mut n = cross / s;
    let h = fixed_outward_hint.norm();
    let dot = n.dot(fixed_outward_hint);
    if h == 0.0 || dot.abs() <= 1e-9 * h {
        return Err(AreaError::AmbiguousOrientation);
    }
    if dot < 0.0 {
        n = -n;
    }
    // Closest points of the two lines a + s u and b + t w.
    let r = moving_edge.0 - fixed_edge.0;
    let b = u.dot(&w);
    let (d, e) = (u.dot(&r), w.dot(&r));
    let denom = 1.0 - b * b;
    let sp = (b * e - d) / denom;
    let tp = (e - b * d) / denom;
    let p1 = moving_edge.0 + u * sp;
    let p2 = fixed_edge.0 + w * tp;
    let c = Point3::from((p1.coords + p2.coords) / 2.0);
    point_area(c, n)
}

// ---------------------------------------------------------------------------------------------
// Helpers shared with the penetration module.
// ---------------------------------------------------------------------------------------------

/// An orthonormal 2-D frame `(u, v)` in a plane with normal `n`, `v = n × u`, so polygons that
/// are counter-clockwise about `n` have positive 2-D signed area.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PlaneFrame {
    origin: Point3<f64>,
    u: Vector3<f64>,
    v: Vector3<f64>,
}

impl PlaneFrame {
    pub(crate) fn new(origin: Point3<f64>, n: &Unit<Vector3<f64>>) -> Self {
        let a = if n.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let u = n.cross(&a).normalize();
        let v = n.cross(&u);
        Self { origin, u, v }
    }
    fn to2(&self, p: &Point3<f64>) -> Point2<f64> {
        let d = p - self.origin;
        Point2::new(d.dot(&self.u), d.dot(&self.v))
    }
    pub(crate) fn project(&self, pts: &[Point3<f64>]) -> Vec<Point2<f64>> {
        pts.iter().map(|p| self.to2(p)).collect()
    }
    fn lift(&self, p: &Point2<f64>) -> Point3<f64> {
        self.origin + self.u * p.x + self.v * p.y
    }
}

/// Newell's vector of a loop: twice its vector area (its direction is the CCW normal).
pub(crate) fn newell(pts: &[Point3<f64>]) -> Vector3<f64> {
    let mut n = Vector3::zeros();
    for i in 0..pts.len() {
        let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
        n += a.coords.cross(&b.coords);
    }
    n
}

fn signed_area(p: &[Point2<f64>]) -> f64 {
    let mut s = 0.0;
    for i in 0..p.len() {
        let (a, b) = (p[i], p[(i + 1) % p.len()]);
        s += a.x * b.y - a.y * b.x;
    }
    s / 2.0
}

fn cross2(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Distance from `p` to the segment `[a, b]`.
fn dist_point_segment(p: &Point2<f64>, a: &Point2<f64>, b: &Point2<f64>) -> f64 {
    let d = b - a;
    let l2 = d.norm_squared();
    let t = if l2 > 0.0 {
        ((p - a).dot(&d) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + d * t)).norm()
}

/// Indices of `pts` that survive removing consecutive duplicates and (nearly) collinear
/// vertices: a vertex goes when it is within `tol` of its neighbours' chord line.
pub(crate) fn clean_loop_indices(pts: &[Point2<f64>], tol: f64) -> Vec<usize> {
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

/// Cleans a 2-D loop and orients it counter-clockwise.
fn ccw_clean(pts: &[Point2<f64>], tol: f64) -> Result<Vec<Point2<f64>>, AreaError> {
    let idx = clean_loop_indices(pts, tol);
    if idx.len() < 3 {
        return Err(AreaError::DegeneratePolygon);
    }
    let mut out: Vec<Point2<f64>> = idx.iter().map(|&i| pts[i]).collect();
    if signed_area(&out) < 0.0 {
        out.reverse();
    }
    Ok(out)
}

fn point_in_triangle(p: &Point2<f64>, a: &Point2<f64>, b: &Point2<f64>, c: &Point2<f64>) -> bool {
    let d1 = cross2(&(b - a), &(p - a));
    let d2 = cross2(&(c - b), &(p - b));
    let d3 = cross2(&(a - c), &(p - c));
    d1 >= 0.0 && d2 >= 0.0 && d3 >= 0.0
}

/// Ear-clipping triangulation of a simple 2-D polygon given by `idx` into `pts`, either
/// orientation. Returns triangles (indices into `pts`) counter-clockwise in 2-D. Never panics:
/// if no valid ear exists (a self-intersecting or numerically degenerate input), the most
/// convex vertex is clipped so the loop still terminates.
pub(crate) fn ear_clip(pts: &[Point2<f64>], idx: &[usize]) -> Vec<[usize; 3]> {
    let mut ring: Vec<usize> = idx.to_vec();
    let loop_pts: Vec<Point2<f64>> = ring.iter().map(|&i| pts[i]).collect();
    if signed_area(&loop_pts) < 0.0 {
        ring.reverse();
    }
    let mut tris = Vec::with_capacity(ring.len().saturating_sub(2));
    while ring.len() > 3 {
        let n = ring.len();
        let mut best: Option<(usize, f64)> = None;
        let mut ear = None;
        for k in 0..n {
            let (ia, ib, ic) = (ring[(k + n - 1) % n], ring[k], ring[(k + 1) % n]);
            let (a, b, c) = (pts[ia], pts[ib], pts[ic]);
            let turn = cross2(&(b - a), &(c - b));
            if best.is_none_or(|(_, t)| turn > t) {
                best = Some((k, turn));
            }
            if turn <= 0.0 {
                continue;
            }
            let blocked = ring.iter().any(|&j| {
                j != ia
                    && j != ib
                    && j != ic
                    && pts[j] != a
                    && pts[j] != b
                    && pts[j] != c
                    && point_in_triangle(&pts[j], &a, &b, &c)
            });
            if !blocked {
                ear = Some(k);
                break;
            }
        }
        let Some(k) = ear.or(best.map(|(k, _)| k)) else {
            break;
        };
        let n = ring.len();
        tris.push([ring[(k + n - 1) % n], ring[k], ring[(k + 1) % n]]);
        ring.remove(k);
    }
    if ring.len() == 3 {
        tris.push([ring[0], ring[1], ring[2]]);
    }
    tris
}

/// Sutherland–Hodgman: `subject` clipped by the convex CCW polygon `clip`.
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

fn bbox(p: &[Point2<f64>]) -> (Point2<f64>, Point2<f64>) {
    let mut lo = Point2::new(f64::INFINITY, f64::INFINITY);
    let mut hi = Point2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
    for q in p {
        lo = Point2::new(lo.x.min(q.x), lo.y.min(q.y));
        hi = Point2::new(hi.x.max(q.x), hi.y.max(q.y));
    }
    (lo, hi)
}

/// Intersection of two simple CCW polygons (possibly non-convex) as boundary loops.
fn intersect_polygons_2d(a: &[Point2<f64>], b: &[Point2<f64>], tol: f64) -> Vec<Vec<Point2<f64>>> {
    let ta = ear_clip(a, &(0..a.len()).collect::<Vec<_>>());
    let tb = ear_clip(b, &(0..b.len()).collect::<Vec<_>>());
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

/// Boundary loops of the union of CCW convex pieces with pairwise disjoint interiors.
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
                (t > 0.0 && t < 1.0 && dist_point_segment(&verts[k], &a, &b) <= tol)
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

/// Whether `p` is inside the 2-D polygon or within `tol` of its boundary.
fn point_in_polygon_tol(p: &Point2<f64>, poly: &[Point2<f64>], tol: f64) -> bool {
    let n = poly.len();
    if (0..n).any(|i| dist_point_segment(p, &poly[i], &poly[(i + 1) % n]) <= tol) {
        return true;
    }
    let mut inside = false;
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if p.x < x {
                inside = !inside;
            }
        }
    }
    inside
}

fn segment_in_face(
    edge: (Point3<f64>, Point3<f64>),
    face: &[Point3<f64>],
    face_normal: &Unit<Vector3<f64>>,
    ec_normal: Unit<Vector3<f64>>,
    tol: f64,
) -> Result<ContactArea, AreaError> {
    check_tol(tol)?;
    check_normal(face_normal)?;
    check_points(face)?;
    check_points(&[edge.0, edge.1])?;
    let len = (edge.1 - edge.0).norm();
    if len <= tol {
        return Err(AreaError::DegenerateEdge);
    }
    let frame = PlaneFrame::new(face[0], face_normal);
    let poly = ccw_clean(&frame.project(face), tol)?;
    let (a, b) = (frame.to2(&edge.0), frame.to2(&edge.1));
    let d = b - a;
    let l2 = d.norm_squared();
    let mut ts = vec![0.0, 1.0];
    let n = poly.len();
    for i in 0..n {
        let (p, q) = (poly[i], poly[(i + 1) % n]);
        let e = q - p;
        let den = cross2(&d, &e);
        if den.abs() > 1e-12 * d.norm() * e.norm() {
            let t = cross2(&(p - a), &e) / den;
            let s = cross2(&(p - a), &d) / den;
            if (-1e-12..=1.0 + 1e-12).contains(&s) {
                ts.push(t);
            }
        } else {
            // Parallel: the edge's end points split the segment where they project onto it.
            ts.push((p - a).dot(&d) / l2);
            ts.push((q - a).dot(&d) / l2);
        }
    }
    let mut ts: Vec<f64> = ts.into_iter().filter(|t| (0.0..=1.0).contains(t)).collect();
    ts.sort_by(f64::total_cmp);
    let tol_t = tol / len;
    let mut intervals: Vec<(f64, f64)> = Vec::new();
    for w in ts.windows(2) {
        let (t0, t1) = (w[0], w[1]);
        if t1 - t0 <= 0.0 {
            continue;
        }
        let mid = a + d * ((t0 + t1) / 2.0);
        if point_in_polygon_tol(&mid, &poly, tol) {
            match intervals.last_mut() {
                Some(last) if t0 - last.1 <= tol_t => last.1 = t1,
                _ => intervals.push((t0, t1)),
            }
        }
    }
    intervals.retain(|(t0, t1)| t1 - t0 > tol_t);
    if intervals.is_empty() {
        return Ok(ContactArea::empty(ec_normal));
    }
    let at = |t: f64| edge.0 + (edge.1 - edge.0) * t;
    let segs: Vec<[Point3<f64>; 2]> = intervals.iter().map(|&(t0, t1)| [at(t0), at(t1)]).collect();
    let mut pts = Vec::new();
    for s in &segs {
        push_unique(&mut pts, s[0], tol);
        push_unique(&mut pts, s[1], tol);
    }
    Ok(ContactArea {
        shape: AreaShape::Segments(segs),
        normal: ec_normal,
        ecs: make_ecs(&pts, &ec_normal),
    })
}

fn point_area(p: Point3<f64>, n: Vector3<f64>) -> Result<ContactArea, AreaError> {
    let ec = ElementaryContact::new(p, n).ok_or(AreaError::InvalidInput)?;
    Ok(ContactArea {
        shape: AreaShape::Point(p),
        normal: ec.normal,
        ecs: vec![ec],
    })
}

fn push_unique(pts: &mut Vec<Point3<f64>>, p: Point3<f64>, tol: f64) {
    if !pts.iter().any(|q| (q - p).norm() <= tol) {
        pts.push(p);
    }
}

fn make_ecs(pts: &[Point3<f64>], n: &Unit<Vector3<f64>>) -> Vec<ElementaryContact> {
    pts.iter()
        .map(|&point| ElementaryContact { point, normal: *n })
        .collect()
}

fn check_tol(tol: f64) -> Result<(), AreaError> {
    if tol.is_finite() && tol >= 0.0 {
        Ok(())
    } else {
        Err(AreaError::InvalidInput)
    }
}

fn check_normal(n: &Unit<Vector3<f64>>) -> Result<(), AreaError> {
    if n.iter().all(|x| x.is_finite()) && (n.norm() - 1.0).abs() < 1e-6 {
        Ok(())
    } else {
        Err(AreaError::InvalidInput)
    }
}

fn check_points(p: &[Point3<f64>]) -> Result<(), AreaError> {
    if p.is_empty() {
        return Err(AreaError::DegeneratePolygon);
    }
    if p.iter().all(|q| q.iter().all(|x| x.is_finite())) {
        Ok(())
    } else {
        Err(AreaError::InvalidInput)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TOL: f64 = 1e-9;

    fn up() -> Unit<Vector3<f64>> {
        Vector3::z_axis()
    }

    /// A loop in the plane z = 0 from (x, y) pairs, in the given order.
    fn poly(xy: &[(f64, f64)]) -> Vec<Point3<f64>> {
        xy.iter().map(|&(x, y)| Point3::new(x, y, 0.0)).collect()
    }

    /// Axis-aligned rectangle in z = 0, CCW about +z (an environment face seen from above).
    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<Point3<f64>> {
        poly(&[(x0, y0), (x1, y0), (x1, y1), (x0, y1)])
    }

    /// The same rectangle CW about +z: a moving object's bottom face (outward normal −z).
    fn rect_down(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<Point3<f64>> {
        let mut r = rect(x0, y0, x1, y1);
        r.reverse();
        r
    }

    /// The L-shaped face [0,2]² minus the notch (1,2]×(1,2], CCW about +z.
    fn l_face() -> Vec<Point3<f64>> {
        poly(&[
            (0.0, 0.0),
            (2.0, 0.0),
            (2.0, 1.0),
            (1.0, 1.0),
            (1.0, 2.0),
            (0.0, 2.0),
        ])
    }

    fn has_point(a: &ContactArea, x: f64, y: f64) -> bool {
        a.ecs
            .iter()
            .any(|ec| (ec.point - Point3::new(x, y, 0.0)).norm() < 1e-9)
    }

    fn normals_are(a: &ContactArea, n: Vector3<f64>) -> bool {
        a.ecs
            .iter()
            .all(|ec| (ec.normal.into_inner() - n).norm() < 1e-12)
    }

    /// Fig. 2: a square face of the object over a fixed face; the overlap is a triangle.
    #[test]
    fn fig2_three_ecs_triangle_overlap() {
        let fixed = poly(&[(0.0, 0.0), (2.0, 0.0), (0.0, 2.0)]);
        let moving = rect_down(0.0, 0.0, 3.0, 3.0);
        let a = face_face_area(&moving, &fixed, &up(), TOL).unwrap();
        assert_eq!(a.ecs.len(), 3);
        assert!((a.area() - 2.0).abs() < 1e-12);
        assert!(normals_are(&a, Vector3::z()));
    }

    /// Fig. 2: the square over a big square, offset: the overlap is a square → 4 ECs.
    #[test]
    fn fig2_four_ecs_square_offset_overlap() {
        let fixed = rect(0.0, 0.0, 2.0, 2.0);
        let moving = rect_down(1.0, 1.0, 3.0, 3.0);
        let a = face_face_area(&moving, &fixed, &up(), TOL).unwrap();
        assert_eq!(a.ecs.len(), 4);
        assert!((a.area() - 1.0).abs() < 1e-12);
        for (x, y) in [(1.0, 1.0), (2.0, 1.0), (2.0, 2.0), (1.0, 2.0)] {
            assert!(has_point(&a, x, y));
        }
    }

    /// Fig. 2: a square face standing on its corner (|x| + |y| <= 1) under a wide moving
    /// face [-2, 2]×[-0.5, 0.5]: the overlap is a hexagon with vertices (±1, 0), (±0.5, ±0.5).
    #[test]
    fn fig2_six_ecs_hexagon_overlap() {
        let diamond = poly(&[(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)]);
        let a = face_face_area(&rect_down(-2.0, -0.5, 2.0, 0.5), &diamond, &up(), TOL).unwrap();
        assert_eq!(a.ecs.len(), 6, "{:?}", a.shape);
        for (x, y) in [
            (1.0, 0.0),
            (0.5, 0.5),
            (-0.5, 0.5),
            (-1.0, 0.0),
            (-0.5, -0.5),
            (0.5, -0.5),
        ] {
            assert!(has_point(&a, x, y));
        }
        assert!((a.area() - 1.5).abs() < 1e-12);
        // Sanity check of the counting: a centred square [-0.75, 0.75]² gives an octagon.
        let a = face_face_area(&rect_down(-0.75, -0.75, 0.75, 0.75), &diamond, &up(), TOL).unwrap();
        assert_eq!(a.ecs.len(), 8);
    }

    /// The same offset-squares overlap in a tilted plane: 4 ECs on the plane, area 1.
    #[test]
    fn face_face_in_a_tilted_plane() {
        let rot = nalgebra::UnitQuaternion::from_euler_angles(0.3, -0.7, 1.1);
        let shift = Vector3::new(0.2, -0.4, 1.5);
        let map = |f: Vec<Point3<f64>>| -> Vec<Point3<f64>> {
            f.iter().map(|p| rot * p + shift).collect()
        };
        let n = Unit::new_normalize(rot * Vector3::z());
        let a = face_face_area(
            &map(rect_down(1.0, 1.0, 3.0, 3.0)),
            &map(rect(0.0, 0.0, 2.0, 2.0)),
            &n,
            TOL,
        )
        .unwrap();
        assert_eq!(a.ecs.len(), 4);
        assert!((a.area() - 1.0).abs() < 1e-12);
        let origin = rot * Point3::origin() + shift;
        for ec in &a.ecs {
            assert!((ec.point - origin).dot(&n).abs() < 1e-12);
            assert!((ec.normal.into_inner() - n.into_inner()).norm() < 1e-12);
        }
        let expected = rot * Point3::new(2.0, 2.0, 0.0) + shift;
        assert!(a.ecs.iter().any(|ec| (ec.point - expected).norm() < 1e-9));
    }

    #[test]
    fn smaller_face_inside_bigger_face_gives_its_vertices() {
        let fixed = rect(0.0, 0.0, 4.0, 4.0);
        let moving = rect_down(1.0, 1.0, 2.0, 3.0);
        let a = face_face_area(&moving, &fixed, &up(), TOL).unwrap();
        assert_eq!(a.ecs.len(), 4);
        for (x, y) in [(1.0, 1.0), (2.0, 1.0), (2.0, 3.0), (1.0, 3.0)] {
            assert!(has_point(&a, x, y));
        }
        // And the other way round: the fixed face is the small one.
        let a = face_face_area(
            &rect_down(0.0, 0.0, 4.0, 4.0),
            &rect(1.0, 1.0, 2.0, 3.0),
            &up(),
            TOL,
        )
        .unwrap();
        assert_eq!(a.ecs.len(), 4);
    }

    #[test]
    fn identical_faces_share_all_vertices() {
        let a = face_face_area(
            &rect_down(0.0, 0.0, 1.0, 1.0),
            &rect(0.0, 0.0, 1.0, 1.0),
            &up(),
            TOL,
        )
        .unwrap();
        assert_eq!(a.ecs.len(), 4);
        assert!((a.area() - 1.0).abs() < 1e-12);
    }

    /// L-shaped fixed face, a square moving face [0.5,1.5]² covering the notch's corner:
    /// the overlap is [0.5,1.5]² minus (1,1.5]²: an L hexagon with vertices
    /// (0.5,0.5) (1.5,0.5) (1.5,1) (1,1) (1,1.5) (0.5,1.5) → 6 ECs.
    #[test]
    fn non_convex_l_face_with_square_over_the_notch() {
        let a = face_face_area(&rect_down(0.5, 0.5, 1.5, 1.5), &l_face(), &up(), TOL).unwrap();
        assert_eq!(a.ecs.len(), 6, "{:?}", a.shape);
        for (x, y) in [
            (0.5, 0.5),
            (1.5, 0.5),
            (1.5, 1.0),
            (1.0, 1.0),
            (1.0, 1.5),
            (0.5, 1.5),
        ] {
            assert!(has_point(&a, x, y));
        }
        assert!((a.area() - 0.75).abs() < 1e-12);
        // A wide moving face spanning both arms of the L across the notch: [0.5, 2]×[0.5, 2]
        // overlaps in (0.5..2)×(0.5..1) ∪ (0.5..1)×(0.5..2): again one L hexagon.
        let a = face_face_area(&rect_down(0.5, 0.5, 2.0, 2.0), &l_face(), &up(), TOL).unwrap();
        assert_eq!(a.ecs.len(), 6);
        assert!((a.area() - (1.5 * 0.5 + 0.5 * 1.0)).abs() < 1e-12);
    }

    /// A U-shaped moving face over a square: the overlap splits into two disjoint squares.
    #[test]
    fn non_convex_overlap_can_split_into_two_polygons() {
        let u_face = {
            let mut u = poly(&[
                (0.0, 0.0),
                (3.0, 0.0),
                (3.0, 3.0),
                (2.0, 3.0),
                (2.0, 1.0),
                (1.0, 1.0),
                (1.0, 3.0),
                (0.0, 3.0),
            ]);
            u.reverse();
            u
        };
        let a = face_face_area(&u_face, &rect(0.0, 2.0, 3.0, 4.0), &up(), TOL).unwrap();
        let AreaShape::Polygons(loops) = &a.shape else {
            panic!("expected polygons")
        };
        assert_eq!(loops.len(), 2);
        assert_eq!(a.ecs.len(), 8);
        assert!((a.area() - 2.0).abs() < 1e-12);
    }

    #[test]
    fn no_overlap_and_corner_touch_are_empty() {
        let fixed = rect(0.0, 0.0, 1.0, 1.0);
        let far = face_face_area(&rect_down(2.0, 2.0, 3.0, 3.0), &fixed, &up(), TOL).unwrap();
        assert!(far.is_empty() && far.ecs.is_empty());
        let corner = face_face_area(&rect_down(1.0, 1.0, 2.0, 2.0), &fixed, &up(), TOL).unwrap();
        assert!(corner.is_empty());
        let side = face_face_area(&rect_down(1.0, 0.0, 2.0, 1.0), &fixed, &up(), TOL).unwrap();
        assert!(side.is_empty());
        assert_eq!(side.area(), 0.0);
    }

    #[test]
    fn degenerate_inputs_are_errors_not_panics() {
        let fixed = rect(0.0, 0.0, 1.0, 1.0);
        let line = poly(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)]);
        assert_eq!(
            face_face_area(&line, &fixed, &up(), TOL),
            Err(AreaError::DegeneratePolygon)
        );
        assert!(face_face_area(&[], &fixed, &up(), TOL).is_err());
        assert!(face_face_area(&fixed, &fixed, &up(), f64::NAN).is_err());
        let p = Point3::origin();
        assert_eq!(
            edge_face_area((p, p), &fixed, &up(), TOL),
            Err(AreaError::DegenerateEdge)
        );
    }

    #[test]
    fn edge_crossing_a_square_gives_two_ecs() {
        let e = (Point3::new(-1.0, 0.5, 0.0), Point3::new(2.0, 0.5, 0.0));
        let a = edge_face_area(e, &rect(0.0, 0.0, 1.0, 1.0), &up(), TOL).unwrap();
        assert_eq!(a.ecs.len(), 2);
        assert!(has_point(&a, 0.0, 0.5) && has_point(&a, 1.0, 0.5));
        assert!((a.length() - 1.0).abs() < 1e-12);
        assert!(normals_are(&a, Vector3::z()));
        // An edge inside the face keeps its own end points.
        let e = (Point3::new(0.2, 0.5, 0.0), Point3::new(0.7, 0.5, 0.0));
        let a = edge_face_area(e, &rect(0.0, 0.0, 1.0, 1.0), &up(), TOL).unwrap();
        assert!(has_point(&a, 0.2, 0.5) && has_point(&a, 0.7, 0.5));
    }

    #[test]
    fn edge_across_the_l_notch_gives_two_segments() {
        // The line x + y = 2.5 crosses both arms of the L: it enters the upper arm at
        // (0.5, 2), leaves it at (1, 1.5) into the notch, re-enters the right arm at (1.5, 1)
        // and leaves at (2, 0.5): two sub-segments, four ECs.
        let e = (Point3::new(-0.5, 3.0, 0.0), Point3::new(3.0, -0.5, 0.0));
        let a = edge_face_area(e, &l_face(), &up(), TOL).unwrap();
        let AreaShape::Segments(segs) = &a.shape else {
            panic!("expected segments")
        };
        assert_eq!(segs.len(), 2);
        assert_eq!(a.ecs.len(), 4);
        for (x, y) in [(0.5, 2.0), (1.0, 1.5), (1.5, 1.0), (2.0, 0.5)] {
            assert!(has_point(&a, x, y), "missing ({x}, {y})");
        }
    }

    #[test]
    fn edge_along_the_face_boundary_is_in_contact() {
        let e = (Point3::new(-1.0, 0.0, 0.0), Point3::new(0.5, 0.0, 0.0));
        let a = edge_face_area(e, &rect(0.0, 0.0, 1.0, 1.0), &up(), TOL).unwrap();
        assert_eq!(a.ecs.len(), 2);
        assert!((a.length() - 0.5).abs() < 1e-12);
        // Touching only at a corner point → empty.
        let e = (Point3::new(-1.0, 1.0, 0.0), Point3::new(0.0, 2.0, 0.0));
        let a = edge_face_area(e, &rect(0.0, 0.0, 1.0, 1.0), &up(), TOL).unwrap();
        assert!(a.is_empty());
    }

    #[test]
    fn face_edge_uses_the_negated_moving_normal() {
        // The object's bottom face (outward −z) at z = 0 over an environment edge.
        let face = rect_down(0.0, 0.0, 1.0, 1.0);
        let n = -Vector3::z_axis();
        let e = (Point3::new(0.5, -1.0, 0.0), Point3::new(0.5, 3.0, 0.0));
        let a = face_edge_area(&face, &n, e, TOL).unwrap();
        assert_eq!(a.ecs.len(), 2);
        assert!(normals_are(&a, Vector3::z()));
        assert!(has_point(&a, 0.5, 0.0) && has_point(&a, 0.5, 1.0));
    }

    #[test]
    fn point_contacts() {
        let v = Point3::new(1.0, 2.0, 0.0);
        let a = vertex_face_ec(v, &up()).unwrap();
        assert_eq!(a.ecs.len(), 1);
        assert_eq!(a.ecs[0].normal.into_inner(), Vector3::z());
        let a = face_vertex_ec(v, &(-Vector3::z_axis())).unwrap();
        assert_eq!(a.ecs[0].normal.into_inner(), Vector3::z());
        assert_eq!(a.shape, AreaShape::Point(v));
    }

    #[test]
    fn edge_edge_normal_follows_the_hint() {
        // Fixed edge: the top ridge of a wedge along x at z = 0 (adjacent face normals
        // (0, ±1, 1)/√2 sum to +z). Moving edge along y, 1e-12 above.
        let fixed = (Point3::new(-1.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0));
        let moving = (Point3::new(0.25, -1.0, 0.0), Point3::new(0.25, 1.0, 0.0));
        let hint = Vector3::new(0.0, 1.0, 1.0) + Vector3::new(0.0, -1.0, 1.0);
        let a = edge_edge_ec(moving, fixed, &hint).unwrap();
        assert_eq!(a.ecs.len(), 1);
        assert!((a.ecs[0].normal.into_inner() - Vector3::z()).norm() < 1e-12);
        assert!((a.ecs[0].point - Point3::new(0.25, 0.0, 0.0)).norm() < 1e-12);
        // Swapping the moving edge's direction flips u × w, but the hint restores +z.
        let a = edge_edge_ec((moving.1, moving.0), fixed, &hint).unwrap();
        assert!((a.ecs[0].normal.into_inner() - Vector3::z()).norm() < 1e-12);
        // A hint pointing down orients the normal down.
        let a = edge_edge_ec(moving, fixed, &-hint).unwrap();
        assert!((a.ecs[0].normal.into_inner() + Vector3::z()).norm() < 1e-12);
        // Skew edges: the EC is at the midpoint of the closest points.
        let lifted = (
            Point3::new(0.25, -1.0, 0.002),
            Point3::new(0.25, 1.0, 0.002),
        );
        let a = edge_edge_ec(lifted, fixed, &hint).unwrap();
        assert!((a.ecs[0].point - Point3::new(0.25, 0.0, 0.001)).norm() < 1e-12);
    }

    #[test]
    fn edge_edge_degenerate_cases() {
        let fixed = (Point3::new(-1.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0));
        let parallel = (Point3::new(-1.0, 0.0, 1.0), Point3::new(1.0, 0.0, 1.0));
        assert_eq!(
            edge_edge_ec(parallel, fixed, &Vector3::z()),
            Err(AreaError::ParallelEdges)
        );
        let moving = (Point3::new(0.0, -1.0, 0.0), Point3::new(0.0, 1.0, 0.0));
        assert_eq!(
            edge_edge_ec(moving, fixed, &Vector3::x()),
            Err(AreaError::AmbiguousOrientation)
        );
        let p = Point3::origin();
        assert_eq!(
            edge_edge_ec((p, p), fixed, &Vector3::z()),
            Err(AreaError::DegenerateEdge)
        );
    }

    #[test]
    fn ear_clip_handles_an_l_and_collinear_points() {
        let l: Vec<Point2<f64>> = l_face().iter().map(|p| Point2::new(p.x, p.y)).collect();
        let tris = ear_clip(&l, &(0..l.len()).collect::<Vec<_>>());
        assert_eq!(tris.len(), 4);
        let area: f64 = tris
            .iter()
            .map(|t| signed_area(&[l[t[0]], l[t[1]], l[t[2]]]))
            .sum();
        assert!((area - 3.0).abs() < 1e-12);
        // A square with a midpoint on one side.
        let sq = [
            Point2::new(0.0, 0.0),
            Point2::new(0.5, 0.0),
            Point2::new(1.0, 0.0),
            Point2::new(1.0, 1.0),
            Point2::new(0.0, 1.0),
        ];
        let tris = ear_clip(&sq, &[0, 1, 2, 3, 4]);
        let area: f64 = tris
            .iter()
            .map(|t| signed_area(&[sq[t[0]], sq[t[1]], sq[t[2]]]))
            .sum();
        assert!((area - 1.0).abs() < 1e-12);
        assert!(
            tris.iter()
                .all(|t| signed_area(&[sq[t[0]], sq[t[1]], sq[t[2]]]) > 0.0)
        );
    }
}
