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

use crate::contact::area::{PlaneFrame, clean_loop_indices, ear_clip, newell};
use crate::contact::parry_adapter::OrientedMesh;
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
    lo: Point3<f64>,
    hi: Point3<f64>,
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
            let tris = ear_clip(&polygon, &(0..pts.len()).collect::<Vec<_>>());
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
        let (lo, hi) = bounds(vertices.iter());
        Ok(Self {
            vertices,
            faces: face_data,
            edges,
            face_points,
            triangle_face,
            mesh,
            lo,
            hi,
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
        self.mesh.depth_inside(p)
    }

    /// The faces whose planes an edge piece must be split at: those with a triangle whose
    /// bounding box meets `[lo, hi]`.
    fn faces_near(&self, lo: &Point3<f64>, hi: &Point3<f64>) -> Vec<usize> {
        let mut out: Vec<usize> = self
            .mesh
            .triangles_near(lo, hi)
            .into_iter()
            .filter_map(|t| self.triangle_face.get(t as usize).copied())
            .collect();
        out.sort_unstable();
        out.dedup();
        out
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
    let finite = |p: &Pose| {
        p.translation.vector.iter().all(|x| x.is_finite())
            && p.rotation.coords.iter().all(|x| x.is_finite())
    };
    if !(tol.is_finite() && finite(pose_a) && finite(pose_b)) {
        return unknown;
    }
    let tol = tol.max(0.0);
    let a_in_b = pose_b.inverse() * pose_a;
    let b_in_a = a_in_b.inverse();
    let (d1, w1) = one_way(a, &a_in_b, b, tol);
    let (d2, w2) = one_way(b, &b_in_a, a, tol);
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

fn bounds<'a>(pts: impl Iterator<Item = &'a Point3<f64>>) -> (Point3<f64>, Point3<f64>) {
    let mut lo = Point3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY);
    let mut hi = Point3::new(f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
    for p in pts {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    (lo, hi)
}

fn boxes_meet(lo1: &Point3<f64>, hi1: &Point3<f64>, lo2: &Point3<f64>, hi2: &Point3<f64>) -> bool {
    (0..3).all(|k| lo1[k] <= hi2[k] && lo2[k] <= hi1[k])
}

/// Whether the 2-D point is inside the polygon (crossing number; boundary either way).
fn inside_polygon(p: &Point2<f64>, poly: &[Point2<f64>]) -> bool {
    let mut inside = false;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x) {
            inside = !inside;
        }
    }
    inside
}

/// The deepest test point of `a` (mapped into `b`'s frame by `a_in_b`) inside `b`, in `b`'s
/// frame.
fn one_way(
    a: &PenetrationSolid,
    a_in_b: &Pose,
    b: &PenetrationSolid,
    tol: f64,
) -> (f64, Option<Point3<f64>>) {
    let verts: Vec<Point3<f64>> = a.vertices.iter().map(|v| a_in_b * v).collect();
    let (alo, ahi) = bounds(verts.iter());
    let margin = Vector3::repeat(tol);
    let (blo, bhi) = (b.lo - margin, b.hi + margin);
    if !boxes_meet(&alo, &ahi, &blo, &bhi) {
        return (0.0, None);
    }
    let mut best = (0.0, None);
    let test = |p: Point3<f64>, best: &mut (f64, Option<Point3<f64>>)| -> f64 {
        if !boxes_meet(&p, &p, &blo, &bhi) {
            return 0.0;
        }
        let d = b.depth_of(&p);
        if d > best.0 {
            *best = (d, Some(p));
        }
        d
    };
    // 1. Vertices.
    for v in &verts {
        test(*v, &mut best);
    }
    // 2–3. Edge pieces and wedge probes.
    let mut ts: Vec<f64> = Vec::new();
    for &(i, j, f_left, f_right) in &a.edges {
        let (p0, p1) = (verts[i], verts[j]);
        let (slo, shi) = bounds([p0, p1].iter());
        if !boxes_meet(&slo, &shi, &blo, &bhi) {
            continue;
        }
        let len = (p1 - p0).norm();
        ts.clear();
        ts.extend([0.0, 1.0]);
        for f in b.faces_near(&(slo - margin), &(shi + margin)) {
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
            if test(mid, &mut best) > tol || piece <= tol {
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
                    if inside_polygon(&face.frame.project(&[q])[0], &face.polygon) {
                        test(a_in_b * q, &mut best);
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
            test(
                a_in_b * (p - face.normal.into_inner() * (2.0 * tol)),
                &mut best,
            );
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};

    const TOL: f64 = 1e-6;

    /// A box `[lo, hi]` with 8 vertices and 6 CCW (outward) quads.
    fn cuboid(lo: [f64; 3], hi: [f64; 3]) -> PenetrationSolid {
        let v = |x: usize, y: usize, z: usize| {
            Point3::new([lo[0], hi[0]][x], [lo[1], hi[1]][y], [lo[2], hi[2]][z])
        };
        let vertices = vec![
            v(0, 0, 0),
            v(1, 0, 0),
            v(1, 1, 0),
            v(0, 1, 0),
            v(0, 0, 1),
            v(1, 0, 1),
            v(1, 1, 1),
            v(0, 1, 1),
        ];
        let faces = vec![
            vec![0, 3, 2, 1], // bottom, −z
            vec![4, 5, 6, 7], // top, +z
            vec![0, 1, 5, 4], // −y
            vec![1, 2, 6, 5], // +x
            vec![2, 3, 7, 6], // +y
            vec![3, 0, 4, 7], // −x
        ];
        PenetrationSolid::new(vertices, &faces).unwrap()
    }

    /// A union of grid cells: `filled(i, j, k)` says whether cell
    /// `[xs[i], xs[i+1]] × [ys[j], ys[j+1]] × [zs[k], zs[k+1]]` is solid. Emits one outward
    /// quad per cell face between a solid and an empty cell (closed and oriented by
    /// construction; the caller avoids edge-only contacts between cells).
    fn grid_solid(
        axes: [&[f64]; 3],
        filled: impl Fn(usize, usize, usize) -> bool,
    ) -> PenetrationSolid {
        let n = [axes[0].len() - 1, axes[1].len() - 1, axes[2].len() - 1];
        let is = |c: [isize; 3]| {
            (0..3).all(|k| c[k] >= 0 && (c[k] as usize) < n[k])
                && filled(c[0] as usize, c[1] as usize, c[2] as usize)
        };
        let mut vertices = Vec::new();
        let mut index: HashMap<[usize; 3], usize> = HashMap::new();
        let mut vid = |g: [usize; 3], vertices: &mut Vec<Point3<f64>>| {
            *index.entry(g).or_insert_with(|| {
                vertices.push(Point3::new(axes[0][g[0]], axes[1][g[1]], axes[2][g[2]]));
                vertices.len() - 1
            })
        };
        let mut faces = Vec::new();
        for i in 0..n[0] {
            for j in 0..n[1] {
                for k in 0..n[2] {
                    let c = [i as isize, j as isize, k as isize];
                    if !is(c) {
                        continue;
                    }
                    for a in 0..3 {
                        for side in [0usize, 1] {
                            let mut nb = c;
                            nb[a] += if side == 1 { 1 } else { -1 };
                            if is(nb) {
                                continue;
                            }
                            let (b, cc) = ((a + 1) % 3, (a + 2) % 3);
                            let corner = |u: usize, w: usize| {
                                let mut g = [i, j, k];
                                g[a] += side;
                                g[b] += u;
                                g[cc] += w;
                                g
                            };
                            let mut quad =
                                vec![corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)];
                            if side == 0 {
                                quad.reverse();
                            }
                            faces.push(quad.into_iter().map(|g| vid(g, &mut vertices)).collect());
                        }
                    }
                }
            }
        }
        PenetrationSolid::new(vertices, &faces).unwrap()
    }

    fn at(x: f64, y: f64, z: f64) -> Pose {
        Pose::from_parts(Translation3::new(x, y, z), UnitQuaternion::identity())
    }

    fn id() -> Pose {
        Pose::identity()
    }

    /// A 0.1 m cube with its bottom face at z = 0, centred in x and y.
    fn cube() -> PenetrationSolid {
        cuboid([-0.05, -0.05, 0.0], [0.05, 0.05, 0.1])
    }

    fn slab() -> PenetrationSolid {
        cuboid([-1.0, -1.0, -0.1], [1.0, 1.0, 0.0])
    }

    #[test]
    fn cube_resting_on_a_slab_does_not_penetrate() {
        let p = penetration_depth(&cube(), &id(), &slab(), &id(), TOL);
        assert!(!p.penetrates, "{p:?}");
        // Also resting rotated about the vertical and near the slab's edge.
        let yawed = Pose::from_parts(
            Translation3::new(0.9, 0.3, 0.0),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.4),
        );
        assert!(!penetration_depth(&cube(), &yawed, &slab(), &id(), TOL).penetrates);
        // Lifted clear.
        assert!(!penetration_depth(&cube(), &at(0.0, 0.0, 0.01), &slab(), &id(), TOL).penetrates);
    }

    #[test]
    fn cube_lowered_one_millimetre_penetrates_one_millimetre() {
        let p = penetration_depth(&cube(), &at(0.0, 0.0, -1e-3), &slab(), &id(), TOL);
        assert!(p.penetrates);
        assert!((p.depth - 1e-3).abs() < 1e-9, "{p:?}");
        let w = p.witness.unwrap();
        assert!(w.z <= 0.0 && w.z >= -1e-3 - 1e-12);
        // Within the tolerance: still touching.
        let p = penetration_depth(&cube(), &at(0.0, 0.0, -0.5 * TOL), &slab(), &id(), TOL);
        assert!(!p.penetrates);
    }

    #[test]
    fn tilted_cube_resting_on_an_edge() {
        // Rotated 30° about y, lifted so its lowest edge lies on the slab's top face.
        let rot = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 30f64.to_radians());
        let c = cube();
        let lowest = c
            .vertices()
            .iter()
            .map(|v| (rot * v).z)
            .fold(f64::INFINITY, f64::min);
        let pose = Pose::from_parts(Translation3::new(0.0, 0.0, -lowest), rot);
        assert!(!penetration_depth(&c, &pose, &slab(), &id(), TOL).penetrates);
        let sunk = Pose::from_parts(Translation3::new(0.0, 0.0, -lowest - 2e-3), rot);
        let p = penetration_depth(&c, &sunk, &slab(), &id(), TOL);
        assert!(p.penetrates);
        assert!((p.depth - 2e-3).abs() < 1e-9, "{p:?}");
    }

    /// Floor z ∈ [−1, 0] and two walls x ∈ [−1, 0], y ∈ [−1, 0] up to z = 1: a 2 m cube minus
    /// the octant x, y, z > 0, i.e. a concave corner at the origin.
    fn corner() -> PenetrationSolid {
        let ax: &[f64] = &[-1.0, 0.0, 1.0];
        grid_solid([ax, ax, ax], |i, j, k| k == 0 || i == 0 || j == 0)
    }

    #[test]
    fn cube_in_a_concave_corner_touching_three_walls() {
        let c = cuboid([0.0; 3], [0.1; 3]);
        let env = corner();
        assert!(!penetration_depth(&c, &id(), &env, &id(), TOL).penetrates);
        let p = penetration_depth(&c, &at(-5e-4, 0.0, 0.0), &env, &id(), TOL);
        assert!(p.penetrates);
        assert!((p.depth - 5e-4).abs() < 1e-9, "{p:?}");
    }

    /// An L-shaped block by hand: profile [0,2]² minus the notch (1,2]², extruded over
    /// z ∈ [0, 1]; its top and bottom faces are non-convex L polygons.
    fn l_block() -> PenetrationSolid {
        let xy = [
            (0.0, 0.0),
            (2.0, 0.0),
            (2.0, 1.0),
            (1.0, 1.0),
            (1.0, 2.0),
            (0.0, 2.0),
        ];
        let mut vertices: Vec<Point3<f64>> =
            xy.iter().map(|&(x, y)| Point3::new(x, y, 0.0)).collect();
        vertices.extend(xy.iter().map(|&(x, y)| Point3::new(x, y, 1.0)));
        let mut faces = vec![vec![5, 4, 3, 2, 1, 0], vec![6, 7, 8, 9, 10, 11]];
        for k in 0..6 {
            let k1 = (k + 1) % 6;
            faces.push(vec![k, k1, k1 + 6, k + 6]);
        }
        PenetrationSolid::new(vertices, &faces).unwrap()
    }

    #[test]
    fn cube_in_the_notch_of_an_l_block() {
        let c = cuboid([0.0; 3], [0.5; 3]);
        let l = l_block();
        // Touching both notch faces (x = 1 and y = 1).
        assert!(!penetration_depth(&c, &at(1.0, 1.0, 0.25), &l, &id(), TOL).penetrates);
        // Overlapping the notch by 1 mm.
        let p = penetration_depth(&c, &at(1.0 - 1e-3, 1.0, 0.25), &l, &id(), TOL);
        assert!(p.penetrates);
        assert!((p.depth - 1e-3).abs() < 1e-9, "{p:?}");
        let p = penetration_depth(&c, &at(1.0, 1.0 - 1e-3, 0.25), &l, &id(), TOL);
        assert!(p.penetrates);
        // Symmetric roles give the same answer.
        let p = penetration_depth(&l, &id(), &c, &at(1.0 - 1e-3, 1.0, 0.25), TOL);
        assert!(p.penetrates);
    }

    #[test]
    fn bars_crossing_like_a_plus_penetrate_without_vertex_containment() {
        // Thicker B: A's edges pierce B's side faces.
        let a = cuboid([-1.0, -0.1, -0.1], [1.0, 0.1, 0.1]);
        let b = cuboid([-0.1, -1.0, -0.2], [0.1, 1.0, 0.2]);
        let p = penetration_depth(&a, &id(), &b, &id(), TOL);
        assert!(p.penetrates);
        assert!((p.depth - 0.1).abs() < 1e-9, "{p:?}");
        // Equally thick: every edge of each bar lies in the other's top or bottom face; the
        // wedge probes find the overlap.
        let b = cuboid([-0.1, -1.0, -0.1], [0.1, 1.0, 0.1]);
        let p = penetration_depth(&a, &id(), &b, &id(), TOL);
        assert!(p.penetrates, "{p:?}");
        // Coincident solids.
        assert!(penetration_depth(&b, &id(), &b, &id(), TOL).penetrates);
    }

    /// A 1 m block with a square through-hole [−0.2, 0.2]² along z, z ∈ [0, 1].
    fn holed_block() -> PenetrationSolid {
        let xs: &[f64] = &[-0.5, -0.2, 0.2, 0.5];
        let zs: &[f64] = &[0.0, 1.0];
        grid_solid([xs, xs, zs], |i, j, _| !(i == 1 && j == 1))
    }

    #[test]
    fn peg_in_a_hole() {
        let block = holed_block();
        // 1 mm clearance on every side: a 0.398 m peg, 2 m long, through the hole.
        let peg = cuboid([-0.199, -0.199, -0.5], [0.199, 0.199, 1.5]);
        assert!(!penetration_depth(&peg, &id(), &block, &id(), TOL).penetrates);
        // Pushed against one side of the hole: still touching.
        assert!(!penetration_depth(&peg, &at(1e-3, 0.0, 0.0), &block, &id(), TOL).penetrates);
        // Offset 2 mm sideways: 1 mm into the hole's wall.
        let p = penetration_depth(&peg, &at(2e-3, 0.0, 0.0), &block, &id(), TOL);
        assert!(p.penetrates);
        assert!((p.depth - 1e-3).abs() < 1e-9, "{p:?}");
    }

    #[test]
    fn rejects_open_or_inverted_meshes() {
        let c = cube();
        let verts = c.vertices().to_vec();
        let faces = vec![vec![0, 3, 2, 1], vec![4, 5, 6, 7]];
        assert!(matches!(
            PenetrationSolid::new(verts.clone(), &faces),
            Err(SolidError::NotClosed { .. })
        ));
        let inverted: Vec<Vec<usize>> = [
            [0, 3, 2, 1],
            [4, 5, 6, 7],
            [0, 1, 5, 4],
            [1, 2, 6, 5],
            [2, 3, 7, 6],
            [3, 0, 4, 7],
        ]
        .iter()
        .map(|f| f.iter().rev().copied().collect())
        .collect();
        assert_eq!(
            PenetrationSolid::new(verts.clone(), &inverted).unwrap_err(),
            SolidError::InwardOriented
        );
        assert!(matches!(
            PenetrationSolid::new(verts, &[vec![0, 1, 99]]),
            Err(SolidError::BadIndex { .. })
        ));
        assert!(PenetrationSolid::new(vec![], &[]).is_err());
        // A NaN pose is not a panic, and it is never reported as free.
        let nan = at(f64::NAN, 0.0, 0.0);
        let p = penetration_depth(&c, &nan, &slab(), &id(), TOL);
        assert!(p.penetrates && p.depth.is_infinite());
    }

    #[test]
    fn timing_for_meshes_with_hundreds_of_faces() {
        // A 12×12 "egg crate" floor (alternating cell heights): several hundred faces.
        let xs: Vec<f64> = (0..=12).map(|i| i as f64 * 0.1).collect();
        let zs: &[f64] = &[-0.1, 0.0, 0.05];
        let floor = grid_solid([&xs, &xs, zs], |i, j, k| {
            k == 0 || (i + j) % 2 == 0 && i % 2 == 0
        });
        // Pegs: isolated 0.1 m cubes standing in the gaps between the crate's blocks.
        let pegs = grid_solid([&xs[..7], &xs[..7], &[0.0, 0.05][..]], |i, j, _| {
            i % 2 == 1 && j % 2 == 1
        });
        assert!(floor.face_count() > 300, "{}", floor.face_count());
        let start = std::time::Instant::now();
        let n = 20;
        let mut hits = 0;
        for k in 0..n {
            let pose = at(0.0, 0.0, 1e-3 * (k % 2) as f64);
            if penetration_depth(&pegs, &pose, &floor, &id(), TOL).penetrates {
                hits += 1;
            }
        }
        let per_query = start.elapsed() / n;
        eprintln!(
            "penetration_depth: {} + {} faces, {:?} per query",
            floor.face_count(),
            pegs.face_count(),
            per_query
        );
        assert_eq!(hits, 0);
        let p = penetration_depth(&pegs, &at(0.0, 0.0, -1e-3), &floor, &id(), TOL);
        assert!(p.penetrates);
    }
}
