//! Does the manipulated object penetrate the environment? (DESIGN.md §3: a pose is
//! CF-compliant only when "nothing penetrates".)
//!
//! Contact planning lives *on* the boundary of free space: the poses of interest have faces
//! lying on faces, edges on faces, vertices on faces. A useful penetration test must therefore
//! say **no** for touching — however large the touching area — and **yes** as soon as the two
//! interiors overlap by more than a length tolerance `tol`. Generic collision queries (which
//! report touching as contact) and convex-only penetration depths do not answer that
//! question for non-convex solids, so it is answered here from the polyhedra's features.
//!
//! # Method
//!
//! A [`PenetrationSolid`] is a closed, outward-oriented polyhedron (possibly non-convex, with
//! possibly non-convex faces). The test of A against B (all of A's features mapped into B's
//! frame) checks *test points of A* for lying deeper than `tol` inside B:
//!
//! 1. **vertices** of A;
//! 2. **edge pieces**: every edge of A is split where it crosses the plane of a face of B
//!    whose bounding box meets the edge's (found through B's BVH); between two consecutive
//!    split points the edge cannot cross B's surface, so it is entirely inside, outside or on
//!    B's surface, and its midpoint decides which;
//! 3. **wedge probes**: for an edge piece that lies *on* B's surface, the points a short
//!    distance into each of the two faces of A adjacent to the edge (kept inside the face
//!    polygon). This catches overlaps whose edges all lie on the other solid's faces, such as
//!    two equally thick bars crossing like a "+" (each bar's edges lie in the other's top and
//!    bottom faces);
//! 4. **face probes**: one point per face of A, `2·tol` behind an interior point of the face.
//!    This catches coincident solids (every edge of A on an edge of B).
//!
//! and symmetrically B's test points against A. The depth of a point inside B is its distance
//! to B's surface when it is inside (parry's point projection on an oriented tri-mesh with
//! pseudo-normals), 0 otherwise.
//!
//! **Soundness.** Every test point lies in A (on its boundary or, for face probes, just
//! inside). If such a point is deeper than `tol` inside B, a ball around it of radius `tol`
//! lies in B and meets A's interior: the interiors overlap. So a "yes" is never a touching
//! contact (provided the solids are thicker than `2·tol`, which face probes assume).
//!
//! **Completeness.** If the interiors of two polyhedra overlap, the overlap's closure is a
//! polyhedron whose edges lie on edges of A, edges of B, or face-face intersection lines; its
//! vertices lie on ∂A ∩ ∂B or are vertices of A or B. Follow an edge of the overlap: it is
//! made of pieces of edges of A inside cl(B), pieces of edges of B inside cl(A), and
//! face-face lines, which end on an edge of A or B. So some edge of A or B has a piece inside
//! the closure of the other solid. If that piece lies in the other's *interior*, test 2 finds
//! it (deeper than `tol` when the overlap is thicker than `tol` there); if it lies on the other's
//! surface, the overlap leaves it through one of the edge's two adjacent faces, which test 3
//! probes; if it lies on the other's edges (coincident features everywhere), test 4 probes
//! behind the faces. A vertex of A inside B is found by test 1.
//!
//! **Tolerance semantics.** `tol` (m) is the depth that is still called touching: a pose where
//! A sinks ≤ `tol` into B is *not* penetrating, so contact poses computed to within `tol` pass.
//! The reported [`Penetration::depth`] is the largest depth found among the test points — a
//! lower bound of the true penetration depth, exact for the common cases (a vertex, edge or
//! face pushed straight into a face).
//!
//! **Known gaps.** The depth is a lower bound, not the minimal translational distance. Probes
//! 3–4 sample the overlap at a few points: an overlap bounded entirely by coplanar and
//! coincident features may be missed if it avoids every probe (in practice this needs two
//! solids sharing faces *and* overlapping, which a planner's poses never reach from a
//! non-penetrating start). Solids thinner than `2·tol` can give false face-probe positives.
//!
//! **Cost.** O((E_A + E_B)·k·log F) with k the number of nearby faces per edge, thanks to the
//! BVH; see the timing test (`timing_for_meshes_with_hundreds_of_faces`).

use std::collections::HashMap;

use nalgebra::{Point2, Point3, Unit, Vector3};
use thiserror::Error;

use crate::contact::parry_adapter::OrientedMesh;
use crate::geometry::{
    Aabb, PlaneFrame, clean_loop_indices, is_finite_isometry, locate_in_polygon, newell,
    point_in_polygon, triangulate,
};
use crate::se3::Pose;

/// Why a [`PenetrationSolid`] could not be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SolidError {
    /// A coordinate is not finite.
    #[error("non-finite vertex coordinate")]
    NonFinite,
    /// A face refers to a vertex index that does not exist.
    #[error("face {face} refers to vertex {index}, but there are only {count} vertices")]
    BadIndex {
        /// The face.
        face: usize,
        /// The bad vertex index.
        index: usize,
        /// How many vertices there are.
        count: usize,
    },
    /// A face has fewer than three non-collinear vertices.
    #[error("face {0} is degenerate (fewer than three non-collinear vertices)")]
    DegenerateFace(usize),
    /// The faces do not form a closed, consistently oriented 2-manifold: the directed edge
    /// `(from, to)` is not matched by exactly one `(to, from)` in another face.
    #[error("the mesh is not closed and consistently oriented at edge ({from}, {to})")]
    NotClosed {
        /// Edge start vertex.
        from: usize,
        /// Edge end vertex.
        to: usize,
    },
    /// The faces are oriented inwards (negative enclosed volume).
    #[error("the faces are oriented inwards (clockwise seen from outside)")]
    InwardOriented,
    /// The triangle mesh could not be built by parry.
    #[error("triangle mesh: {0}")]
    Mesh(String),
}

/// One face: its plane and its polygon in 2-D plane coordinates (for "is this point in the
/// face" tests).
#[derive(Debug, Clone)]
struct FaceData {
    normal: Unit<Vector3<f64>>,
    offset: f64,
    frame: PlaneFrame,
    polygon: Vec<Point2<f64>>,
}

/// A closed, outward-oriented, possibly non-convex polyhedron prepared for
/// [`penetration_depth`]: its faces' planes and polygons, its unique edges with their two
/// adjacent faces, per-face probe points and a parry triangle mesh (faces triangulated by ear
/// clipping) with a BVH, all in the solid's own frame.
#[derive(Debug, Clone)]
pub struct PenetrationSolid {
    vertices: Vec<Point3<f64>>,
    faces: Vec<FaceData>,
    /// Unique edges `(v0, v1, left face, right face)`.
    edges: Vec<(usize, usize, usize, usize)>,
    /// An interior point of each face.
    face_points: Vec<Point3<f64>>,
    /// Face of each triangle of `mesh`.
    triangle_face: Vec<usize>,
    mesh: OrientedMesh,
    /// The bounding box of the vertices.
    bounds: Aabb,
    /// Whether the solid is convex (every vertex behind or on every face's plane): the depth
    /// of a point is then the smallest of its distances behind the face planes, with no mesh
    /// query.
    convex: bool,
}

impl PenetrationSolid {
    /// Builds a solid from vertices and polygon faces (vertex index loops, counter-clockwise
    /// seen from outside). Faces may be non-convex; the polyhedron must be closed, every edge
    /// shared by exactly two faces with opposite directions.
    pub fn new(vertices: Vec<Point3<f64>>, faces: &[Vec<usize>]) -> Result<Self, SolidError> {
        if !vertices.iter().all(|p| p.iter().all(|x| x.is_finite())) {
            return Err(SolidError::NonFinite);
        }
        let count = vertices.len();
        let mut directed: HashMap<(usize, usize), usize> = HashMap::new();
        for (f, face) in faces.iter().enumerate() {
            if face.len() < 3 {
                return Err(SolidError::DegenerateFace(f));
            }
            for k in 0..face.len() {
                let (i, j) = (face[k], face[(k + 1) % face.len()]);
                if let Some(&index) = [i, j].iter().find(|&&x| x >= count) {
                    return Err(SolidError::BadIndex {
                        face: f,
                        index,
                        count,
                    });
                }
                if directed.insert((i, j), f).is_some() {
                    return Err(SolidError::NotClosed { from: i, to: j });
                }
            }
        }
        if faces.is_empty() {
            return Err(SolidError::Mesh("no faces".into()));
        }
        let mut edges = Vec::new();
        for (&(i, j), &f) in &directed {
            let Some(&g) = directed.get(&(j, i)) else {
                return Err(SolidError::NotClosed { from: i, to: j });
            };
            if i < j {
                edges.push((i, j, f, g));
            }
        }
        edges.sort_unstable();

        let mut face_data = Vec::with_capacity(faces.len());
        let mut face_points = Vec::with_capacity(faces.len());
        let mut triangles = Vec::new();
        let mut triangle_face = Vec::new();
        let mut volume6 = 0.0;
        for (f, face) in faces.iter().enumerate() {
            let pts: Vec<Point3<f64>> = face.iter().map(|&i| vertices[i]).collect();
            let normal =
                Unit::try_new(newell(&pts), 1e-300).ok_or(SolidError::DegenerateFace(f))?;
            let frame = PlaneFrame::new(pts[0], &normal);
            let polygon = frame.project(&pts);
            let scale = pts.iter().map(|p| (p - pts[0]).norm()).fold(0.0, f64::max);
            if clean_loop_indices(&polygon, 1e-12 * scale).len() < 3 {
                return Err(SolidError::DegenerateFace(f));
            }
            let tris = triangulate(&polygon);
            let mut best = (f64::NEG_INFINITY, pts[0]);
            for t in &tris {
                let (a, b, c) = (pts[t[0]], pts[t[1]], pts[t[2]]);
                let area = (b - a).cross(&(c - a)).norm();
                if area > best.0 {
                    best = (area, Point3::from((a.coords + b.coords + c.coords) / 3.0));
                }
                volume6 += a.coords.dot(&b.coords.cross(&c.coords));
                triangles.push([face[t[0]] as u32, face[t[1]] as u32, face[t[2]] as u32]);
                triangle_face.push(f);
            }
            face_points.push(best.1);
            let offset = normal.dot(&pts[0].coords);
            face_data.push(FaceData {
                normal,
                offset,
                frame,
                polygon,
            });
        }
        if volume6 <= 0.0 {
            return Err(SolidError::InwardOriented);
        }
        let mesh = OrientedMesh::new(&vertices, triangles).map_err(SolidError::Mesh)?;
        let bounds = Aabb::of_points(&vertices);
        let size = (bounds.max - bounds.min).norm();
        let convex = face_data.iter().all(|f| {
            vertices
                .iter()
                .all(|v| f.normal.dot(&v.coords) - f.offset <= 1e-12 * size)
        });
        Ok(Self {
            vertices,
            faces: face_data,
            edges,
            face_points,
            triangle_face,
            mesh,
            bounds,
            convex,
        })
    }

    /// The solid's vertices (own frame).
    pub fn vertices(&self) -> &[Point3<f64>] {
        &self.vertices
    }

    /// Number of faces.
    pub fn face_count(&self) -> usize {
        self.faces.len()
    }

    /// Number of (undirected) edges.
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }

    /// How deep `p` (own frame) lies inside the solid (0 outside or on the surface).
    pub fn depth_of(&self, p: &Point3<f64>) -> f64 {
        if self.convex {
            // Inside a convex polyhedron the nearest surface point lies on the nearest face
            // plane (the same distance the mesh projection gives, without its BVH search).
            let depth = self
                .faces
                .iter()
                .map(|f| f.offset - f.normal.dot(&p.coords))
                .fold(f64::INFINITY, f64::min);
            return depth.max(0.0);
        }
        self.mesh.depth_inside(p)
    }

    /// The faces whose planes an edge piece must be split at: those with a triangle whose
    /// bounding box meets `[lo, hi]`, sorted, into `out` (`triangles` is a buffer).
    fn faces_near_into(
        &self,
        lo: &Point3<f64>,
        hi: &Point3<f64>,
        triangles: &mut Vec<u32>,
        out: &mut Vec<usize>,
    ) {
        self.mesh.triangles_near_into(lo, hi, triangles);
        out.clear();
        out.extend(
            triangles
                .iter()
                .filter_map(|&t| self.triangle_face.get(t as usize).copied()),
        );
        out.sort_unstable();
        out.dedup();
    }
}

/// The answer of [`penetration_depth`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Penetration {
    /// Whether the interiors overlap by more than the tolerance.
    pub penetrates: bool,
    /// The largest depth (m) found among the test points (a lower bound of the penetration
    /// depth; may be positive but ≤ `tol` for a touching pose).
    pub depth: f64,
    /// The deepest test point, in the frame the poses are expressed in (the environment
    /// frame), when any test point had a positive depth.
    pub witness: Option<Point3<f64>>,
}

/// Whether solids `a` at `pose_a` and `b` at `pose_b` (both relative to a common frame, the
/// environment's) penetrate by more than `tol` (see the module docs for the method and the
/// tolerance semantics). Touching — coplanar faces, an edge on a face, a vertex on a face —
/// is not penetration. A non-finite pose or tolerance cannot be shown free of penetration, so
/// it is reported as penetrating with infinite depth and no witness: a validity check built on
/// this function rejects it instead of accepting a NaN pose.
pub fn penetration_depth(
    a: &PenetrationSolid,
    pose_a: &Pose,
    b: &PenetrationSolid,
    pose_b: &Pose,
    tol: f64,
) -> Penetration {
    let unknown = Penetration {
        penetrates: true,
        depth: f64::INFINITY,
        witness: None,
    };
    if !(tol.is_finite() && is_finite_isometry(pose_a) && is_finite_isometry(pose_b)) {
        return unknown;
    }
    let tol = tol.max(0.0);
    let a_in_b = pose_b.inverse() * pose_a;
    let b_in_a = a_in_b.inverse();
    let (d1, w1) = one_way(a, &a_in_b, b, tol, Query::Deepest);
    let (d2, w2) = one_way(b, &b_in_a, a, tol, Query::Deepest);
    let (depth, witness) = if d1 >= d2 {
        (d1, w1.map(|p| pose_b * p))
    } else {
        (d2, w2.map(|p| pose_a * p))
    };
    Penetration {
        penetrates: depth > tol,
        depth,
        witness: if depth > 0.0 { witness } else { None },
    }
}

/// Whether solids `a` at `pose_a` and `b` at `pose_b` penetrate by more than `tol`: the same
/// answer as [`penetration_depth`]`(..).penetrates`, found with less work. The same test points
/// are examined, but the search stops at the first one deeper than `tol`, and for a non-convex
/// solid with few faces a point is not projected onto its mesh when it lies within `tol` of a
/// face (within `tol` of its plane and inside its polygon: its depth is at most its distance
/// to that face) or is certainly outside (in front of a face, with a straight line to that
/// face's interior that no other face comes near). A non-finite pose or tolerance counts as
/// penetrating.
pub fn penetrates(
    a: &PenetrationSolid,
    pose_a: &Pose,
    b: &PenetrationSolid,
    pose_b: &Pose,
    tol: f64,
) -> bool {
    if !(tol.is_finite() && is_finite_isometry(pose_a) && is_finite_isometry(pose_b)) {
        return true;
    }
    let tol = tol.max(0.0);
    let a_in_b = pose_b.inverse() * pose_a;
    one_way(a, &a_in_b, b, tol, Query::Exceeds).0 > tol
        || one_way(b, &a_in_b.inverse(), a, tol, Query::Exceeds).0 > tol
}

/// What [`one_way`] looks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Query {
    /// The deepest test point.
    Deepest,
    /// Any test point deeper than `tol` (the search stops there; points within `tol` of a
    /// face of the other solid are skipped).
    Exceeds,
}

/// Per-thread buffers of [`one_way`], reused from call to call.
#[derive(Default)]
struct Scratch {
    verts: Vec<Point3<f64>>,
    ts: Vec<f64>,
    triangles: Vec<u32>,
    faces: Vec<usize>,
}

thread_local! {
    static SCRATCH: std::cell::RefCell<Scratch> = std::cell::RefCell::new(Scratch::default());
}

/// At most this many faces are scanned for [`Query::Exceeds`]'s near-face skip (a larger
/// solid's points go straight to its mesh).
const NEAR_FACE_SCAN: usize = 64;

impl PenetrationSolid {
    /// Whether the depth of `p` (own frame) is known to be at most `tol` without a mesh query:
    /// `p` lies on a face or is certainly outside, as below. Only for a non-convex solid with
    /// few faces (false otherwise: nothing known). The faces' plane distances are computed
    /// once for both tests (into a stack buffer: no allocation).
    fn depth_within(&self, p: &Point3<f64>, tol: f64) -> bool {
        if self.convex || self.faces.len() > NEAR_FACE_SCAN {
            return false;
        }
        let mut side = [0.0_f64; NEAR_FACE_SCAN];
        for (s, f) in side.iter_mut().zip(&self.faces) {
            *s = f.normal.dot(&p.coords) - f.offset;
        }
        let side = &side[..self.faces.len()];
        self.on_a_face(p, side, tol) || self.outside_by_face(p, side, tol)
    }

    /// Whether `p` (own frame, `side[i]` its signed distance to face `i`'s plane) lies within
    /// `tol` of the plane of some face and inside that face's polygon: then its distance to
    /// the surface, and so its depth, is at most `tol`.
    fn on_a_face(&self, p: &Point3<f64>, side: &[f64], tol: f64) -> bool {
        self.faces
            .iter()
            .zip(side)
            .any(|(f, s)| s.abs() <= tol && point_in_polygon(&f.frame.to2(p), &f.polygon))
    }

    /// Whether `p` (own frame, `side[i]` its signed distance to face `i`'s plane) is certainly
    /// outside the solid (depth 0). Of the faces that `p` lies in front of by more than `tol`
    /// with its foot `q` on the face's plane inside the polygon and farther than `tol` from its
    /// boundary, the nearest one `g` is taken; `p` is outside when every other face's plane is
    /// farther than `tol` from the whole segment `p q`, on one side. Then the segment meets no
    /// other face, meets `g` only at `q`, an interior point of `g` with no other face near it,
    /// and the points just in front of `q` are outside: so is `p`.
    fn outside_by_face(&self, p: &Point3<f64>, side: &[f64], tol: f64) -> bool {
        // The faces `p` is in front of by more than `tol`, nearest first (ties by index): the
        // first whose foot passes the polygon test is the nearest passing face (the one a scan
        // in index order keeping strictly nearer ones finds), usually after one polygon test.
        let mut candidates = [(0.0_f64, 0_usize); NEAR_FACE_SCAN];
        let mut count = 0;
        for (i, &s) in side.iter().enumerate() {
            if s > tol {
                candidates[count] = (s, i);
                count += 1;
            }
        }
        let candidates = &mut candidates[..count];
        candidates.sort_unstable_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
        let Some(&(s, i)) = candidates.iter().find(|&&(s, i)| {
            let g = &self.faces[i];
            let q = p - g.normal.into_inner() * s;
            let at = locate_in_polygon(&g.frame.to2(&q), g.polygon.iter().copied());
            at.inside && at.boundary_distance > tol
        }) else {
            return false;
        };
        let q = p - self.faces[i].normal.into_inner() * s;
        self.faces
            .iter()
            .zip(side)
            .enumerate()
            .all(|(k, (h, &sp))| {
                let sq = h.normal.dot(&q.coords) - h.offset;
                k == i || (sp > tol && sq > tol) || (sp < -tol && sq < -tol)
            })
    }
}

/// The deepest test point of `a` (mapped into `b`'s frame by `a_in_b`) inside `b`, in `b`'s
/// frame; with [`Query::Exceeds`], the first one deeper than `tol` (or a depth ≤ `tol` when
/// there is none).
fn one_way(
    a: &PenetrationSolid,
    a_in_b: &Pose,
    b: &PenetrationSolid,
    tol: f64,
    query: Query,
) -> (f64, Option<Point3<f64>>) {
    SCRATCH.with(|s| {
        let mut s = s.borrow_mut();
        let Scratch {
            verts,
            ts,
            triangles,
            faces,
        } = &mut *s;
        one_way_with(a, a_in_b, b, tol, query, verts, ts, triangles, faces)
    })
}

/// [`one_way`] with its buffers.
#[allow(clippy::too_many_arguments)]
fn one_way_with(
    a: &PenetrationSolid,
    a_in_b: &Pose,
    b: &PenetrationSolid,
    tol: f64,
    query: Query,
    verts: &mut Vec<Point3<f64>>,
    ts: &mut Vec<f64>,
    triangles: &mut Vec<u32>,
    faces: &mut Vec<usize>,
) -> (f64, Option<Point3<f64>>) {
    verts.clear();
    verts.extend(a.vertices.iter().map(|v| a_in_b * v));
    let margin = Vector3::repeat(tol);
    let b_box = b.bounds.grown(tol);
    if !Aabb::of_points(verts.iter()).intersects(&b_box) {
        return (0.0, None);
    }
    let stop = query == Query::Exceeds;
    let mut best = (0.0, None);
    let test = |p: Point3<f64>, best: &mut (f64, Option<Point3<f64>>)| -> f64 {
        if !b_box.contains(&p) || (stop && b.depth_within(&p, tol)) {
            return 0.0;
        }
        let d = b.depth_of(&p);
        if d > best.0 {
            *best = (d, Some(p));
        }
        d
    };
    // 1. Vertices.
    for v in verts.iter() {
        if test(*v, &mut best) > tol && stop {
            return best;
        }
    }
    // 2–3. Edge pieces and wedge probes.
    for &(i, j, f_left, f_right) in &a.edges {
        let (p0, p1) = (verts[i], verts[j]);
        let piece_box = Aabb::of_points([&p0, &p1]);
        if !piece_box.intersects(&b_box) {
            continue;
        }
        let len = (p1 - p0).norm();
        ts.clear();
        ts.extend([0.0, 1.0]);
        b.faces_near_into(
            &(piece_box.min - margin),
            &(piece_box.max + margin),
            triangles,
            faces,
        );
        for &f in faces.iter() {
            let face = &b.faces[f];
            let s0 = face.normal.dot(&p0.coords) - face.offset;
            let s1 = face.normal.dot(&p1.coords) - face.offset;
            let eps = 1e-12 * (1.0 + face.offset.abs());
            if (s0 > eps && s1 < -eps) || (s0 < -eps && s1 > eps) {
                ts.push(s0 / (s0 - s1));
            }
        }
        ts.sort_by(f64::total_cmp);
        for w in ts.windows(2) {
            let piece = (w[1] - w[0]) * len;
            if piece <= 0.0 {
                continue;
            }
            let mid = p0 + (p1 - p0) * ((w[0] + w[1]) / 2.0);
            let d = test(mid, &mut best);
            if d > tol && stop {
                return best;
            }
            if d > tol || piece <= tol {
                continue;
            }
            // The piece is on (or just outside) B's surface: probe into A's adjacent faces.
            let mid_a = a_in_b.inverse_transform_point(&mid);
            let edge_dir = (a.vertices[j] - a.vertices[i]) / len;
            for f in [f_left, f_right] {
                let face = &a.faces[f];
                let into = face.normal.cross(&edge_dir);
                // Pointing into face f: the edge runs CCW around f for f_left (i → j) and CW
                // for f_right; `n × e` points into the face for a CCW edge.
                let into = if f == f_left { into } else { -into };
                let mut h = piece / 2.0;
                for _ in 0..8 {
                    let q = mid_a + into * h;
                    if point_in_polygon(&face.frame.to2(&q), &face.polygon) {
                        if test(a_in_b * q, &mut best) > tol && stop {
                            return best;
                        }
                        break;
                    }
                    h /= 4.0;
                }
            }
        }
    }
    // 4. Face probes, 2·tol behind a point of each face.
    if tol > 0.0 {
        for (face, p) in a.faces.iter().zip(&a.face_points) {
            let d = test(
                a_in_b * (p - face.normal.into_inner() * (2.0 * tol)),
                &mut best,
            );
            if d > tol && stop {
                return best;
            }
        }
    }
    best
}

#[cfg(test)]
mod tests;
