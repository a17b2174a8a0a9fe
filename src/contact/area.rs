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
//! Both faces are projected into 2-D coordinates of the fixed face's plane
//! ([`PlaneFrame`]), cleaned of duplicate and collinear points, and intersected by the kernel's
//! [`intersect_polygons`] (ear clipping, convex clipping, edge cancellation; see
//! [`geometry::overlay`](crate::geometry::overlay)). This was written by hand rather than pulling
//! in `geo`/`i_overlay`: those crates are not available offline here, the faces involved have a
//! handful of vertices, and the triangle-clip-and-cancel scheme has no special cases for
//! coincident edges or vertices, which are the *normal* situation in contact (faces sharing
//! edges exactly).

use nalgebra::{Point2, Point3, Unit, Vector3};
use thiserror::Error;

use crate::contact::ElementaryContact;
use crate::geometry::polygon::cross2;
use crate::geometry::{
    PARALLEL_SINE, PlaneFrame, clean_loop_indices, closest_points_of_lines, intersect_polygons,
    locate_in_polygon, newell, signed_area,
};

/// The edge-edge normal's sign is ambiguous when the orientation hint is this close to
/// perpendicular to it: `|n·h| ≤ HINT_COSINE·|h|` (dimensionless).
const HINT_COSINE: f64 = 1e-9;

/// An edge of a face and a segment in the face's plane cross at a point only when the sine of
/// their angle exceeds this (dimensionless); otherwise they are treated as parallel.
const CROSSING_SINE: f64 = 1e-12;

/// A crossing counts as on a face edge when its parameter along the edge is in
/// `[−CROSSING_SLACK, 1 + CROSSING_SLACK]` (a fraction of the edge's length).
const CROSSING_SLACK: f64 = 1e-12;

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
    let loops = intersect_polygons(&a, &b, tol);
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
    let Some(pair) = closest_points_of_lines(&moving_edge.0, &u, &fixed_edge.0, &w, PARALLEL_SINE)
    else {
        return Err(AreaError::ParallelEdges);
    };
    let mut n = pair.normal();
    let h = fixed_outward_hint.norm();
    let dot = n.dot(fixed_outward_hint);
    if h == 0.0 || dot.abs() <= HINT_COSINE * h {
        return Err(AreaError::AmbiguousOrientation);
    }
    if dot < 0.0 {
        n = -n;
    }
    let p1 = moving_edge.0 + u * pair.s;
    let p2 = fixed_edge.0 + w * pair.t;
    let c = Point3::from((p1.coords + p2.coords) / 2.0);
    point_area(c, n)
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
        if den.abs() > CROSSING_SINE * d.norm() * e.norm() {
            let t = cross2(&(p - a), &e) / den;
            let s = cross2(&(p - a), &d) / den;
            if (-CROSSING_SLACK..=1.0 + CROSSING_SLACK).contains(&s) {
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
        if locate_in_polygon(&mid, poly.iter().copied()).within(tol) {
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
mod tests;
