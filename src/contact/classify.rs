//! Classification: which contact formation holds at a pose (paper §2.1; DESIGN.md §3).
//!
//! [`classify`] answers "in which CF is the object at pose `X`?" in three steps.
//!
//! **1. Touching pairs.** Every pair (feature `a` of the object A, feature `b` of the
//! environment B) is tested for touching *through the relative interiors* of both features:
//! there must be contact points that are interior to `a` and interior to `b`. With the scene's
//! distance tolerance `ε` and angle tolerance `α` ([`ContactScene`]):
//!
//! | pair            | test                                                                                   |
//! |-----------------|----------------------------------------------------------------------------------------|
//! | face-face       | normals facing each other, every vertex of `a` within `ε` of `b`'s plane (so the normals are anti-parallel to within about `2ε / width`), the two polygons overlap with positive area (pieces thinner than `ε` discarded) |
//! | edge-face       | both end points within `ε` of the face's plane, a piece of the edge longer than `ε` lies inside the face, away (> `ε`) from its boundary |
//! | vertex-face     | the vertex within `ε` of the plane, inside the polygon and farther than `ε` from its boundary |
//! | edge-edge       | not parallel (`sin` of the angle > `α`), the lines within `ε`, the crossing farther than `ε` from all four end points |
//! | face-edge, face-vertex | as edge-face, vertex-face with the roles swapped                                 |
//! | vertex-vertex   | within `ε` (degenerate)                                                                |
//! | vertex-edge, edge-vertex | within `ε` of the segment, farther than `ε` from its end points (degenerate)   |
//! | parallel edges  | collinear within `ε`, overlapping over more than `ε` (degenerate: neither edge-edge nor one of the six kinds) |
//!
//! The angle tolerance `α` only decides when two edges are parallel. It defaults to `1e-6` rad,
//! matching the relative distance tolerance `1e-6·L`: nearly parallel edges (`sin ≤ α`) that
//! touch are then within about `α·L ≈ ε` of each other along their overlap, so they are
//! reported as a degenerate parallel contact rather than missed.
//!
//! "Boundary" means the boundary made of *feature* edges: flat edges (between coplanar faces
//! of a split face) are not features and a point on them is interior to both faces (see
//! [`scene`](crate::contact::scene)).
//!
//! **2. Boundary-element rule.** A principal contact joins elements that are not boundary
//! elements of other contacting elements (paper §2.1). When a cube's bottom face lies on the
//! floor, the bottom's four edges and four vertices also touch the floor, and the floor's edges
//! may touch the cube's edges; only face-face(bottom, floor) is a PC. Implemented as: with
//! `cl(x)` the feature `x` together with its transitive boundary (a face's edges and vertices,
//! an edge's end vertices), a touching pair `(a, b)` is **dropped** when there is another
//! touching pair `(a', b')` with `a ∈ cl(a')`, `b ∈ cl(b')` and `dim a' + dim b' > dim a +
//! dim b` (the last condition is automatic except across flat edges, below). So a vertex-face pair is dropped when an edge or face containing the
//! vertex touches the same face; an edge-edge crossing of two edges of faces in face-face
//! contact is dropped; a face's edge lying on a face is an edge-face PC only when neither face
//! next to the edge is in face contact with that face. The pairs are tested through interiors
//! (step 1), so a vertex touching an edge's interior is a vertex-edge pair, never an edge-edge
//! or vertex-face pair.
//!
//! *Flat edges.* For a face, `cl` is taken over its whole planar region: the closures of all
//! faces joined to it by chains of flat edges. So a peg's bottom edge lying exactly on the flat
//! edge between two coplanar top pieces, while the bottom face rests on one of them, is
//! absorbed by that face-face PC; but a face resting *across* two coplanar pieces keeps one
//! face-face PC with each (same dimension: neither absorbs the other).
//!
//! **3. Degenerate contacts.** Surviving vertex-vertex, vertex-edge, edge-vertex and
//! parallel-edge pairs are not principal contacts of the six supported kinds; they are listed in
//! [`Classification::degenerate`] (never silently dropped or turned into something else), and
//! [`Classification::regular`] turns them into an error.
//!
//! The penetration test of the scene is run as well ([`Classification::penetration`]): a pose
//! with penetration has no CF in the paper's sense, but its touching set is still reported.

use std::fmt;

use nalgebra::{Point3, Unit, Vector3};

use crate::model::FeatureId;
use crate::se3::Pose;

use super::area::{edge_face_area, face_face_area};
use super::formation::ContactFormation;
use super::penetration::Penetration;
use super::principal::{PcKind, PrincipalContact};
use super::scene::{
    Closures, ContactScene, Placed, SceneError, check_pose, is_contact_edge, is_contact_vertex,
};

/// A degenerate kind of contact, outside the six supported principal-contact kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum DegenerateKind {
    /// A vertex of the object on a vertex of the environment.
    VertexVertex,
    /// A vertex of the object on the interior of an environment edge.
    VertexEdge,
    /// An environment vertex on the interior of an object edge.
    EdgeVertex,
    /// Two parallel edges touching along a segment.
    ParallelEdges,
}

impl DegenerateKind {
    /// `"vertex-vertex"`, `"vertex-edge"`, `"edge-vertex"` or `"parallel edge-edge"`.
    pub fn as_str(self) -> &'static str {
        match self {
            DegenerateKind::VertexVertex => "vertex-vertex",
            DegenerateKind::VertexEdge => "vertex-edge",
            DegenerateKind::EdgeVertex => "edge-vertex",
            DegenerateKind::ParallelEdges => "parallel edge-edge",
        }
    }
}

/// A degenerate contact found at a pose: its kind and the two features.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct DegenerateContact {
    /// The kind.
    pub kind: DegenerateKind,
    /// The object's feature.
    pub moving: FeatureId,
    /// The environment's feature.
    pub fixed: FeatureId,
}

impl fmt::Display for DegenerateContact {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}({},{})", self.kind.as_str(), self.moving, self.fixed)
    }
}

/// Why a pair of features does not touch in the sense of a principal contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PcFailure {
    /// A point that must lie on a plane is this far (m, signed) from it.
    OffPlane {
        /// The signed distance.
        distance: f64,
    },
    /// The face normals are this far (rad) from anti-parallel.
    NotAntiParallel {
        /// The angle between one normal and the negated other.
        angle: f64,
    },
    /// The vertex lies outside the face polygon.
    OutsideFace,
    /// The vertex lies on the face's boundary (a lower, degenerate or different contact).
    OnFaceBoundary,
    /// The edge or face does not overlap the face in a region of positive measure interior to
    /// it.
    NoOverlap,
    /// The two edges are parallel (no crossing point).
    ParallelEdges,
    /// The lines of the two edges are this far apart (m).
    EdgesApart {
        /// The distance between the lines.
        distance: f64,
    },
    /// The crossing of the two edges is not strictly inside both segments.
    CrossingOutside,
    /// A feature is a flat edge or a vertex with only flat edges (not a contact feature).
    NotAFeature,
}

impl fmt::Display for PcFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PcFailure::OffPlane { distance } => {
                write!(f, "a point is {distance:.3e} m off the plane")
            }
            PcFailure::NotAntiParallel { angle } => {
                write!(f, "the face normals are {angle:.3e} rad from anti-parallel")
            }
            PcFailure::OutsideFace => f.write_str("the vertex is outside the face"),
            PcFailure::OnFaceBoundary => f.write_str("the vertex is on the face's boundary"),
            PcFailure::NoOverlap => f.write_str("no overlap of positive measure"),
            PcFailure::ParallelEdges => f.write_str("the edges are parallel"),
            PcFailure::EdgesApart { distance } => write!(f, "the edges are {distance:.3e} m apart"),
            PcFailure::CrossingOutside => {
                f.write_str("the edges' crossing is not strictly inside both edges")
            }
            PcFailure::NotAFeature => f.write_str("a flat edge is not a contact feature"),
        }
    }
}

/// The contact formation that holds at a pose, with the degenerate contacts and penetration.
#[derive(Debug, Clone, PartialEq)]
pub struct Classification {
    /// The principal contacts that hold (after the boundary-element rule).
    pub cf: ContactFormation,
    /// Degenerate contacts that survived the boundary-element rule (empty for a regular pose).
    pub degenerate: Vec<DegenerateContact>,
    /// The penetration test at the pose.
    pub penetration: Penetration,
}

impl Classification {
    /// Whether some degenerate contact holds.
    pub fn is_degenerate(&self) -> bool {
        !self.degenerate.is_empty()
    }

    /// Whether the object penetrates the environment.
    pub fn penetrates(&self) -> bool {
        self.penetration.penetrates
    }

    /// Whether the pose is exactly in `cf`: the same PCs, no degenerate contact, no
    /// penetration.
    pub fn is_exactly(&self, cf: &ContactFormation) -> bool {
        &self.cf == cf && !self.is_degenerate() && !self.penetrates()
    }

    /// The CF, or [`SceneError::Degenerate`] naming the degenerate contacts.
    pub fn regular(&self) -> Result<&ContactFormation, SceneError> {
        if self.degenerate.is_empty() {
            Ok(&self.cf)
        } else {
            Err(SceneError::Degenerate(self.degenerate.clone()))
        }
    }
}

/// The CF at `pose` (see the module docs). Fails only on a non-finite pose.
pub fn classify(scene: &ContactScene, pose: &Pose) -> Result<Classification, SceneError> {
    let (cf, degenerate) = touching_formation(scene, pose)?;
    Ok(Classification {
        cf,
        degenerate,
        penetration: scene.penetration(pose),
    })
}

/// Steps 1–3 of [`classify`] without the penetration test (which costs about as much as the
/// rest): the PCs that hold at `pose` and the degenerate contacts (sorted). For callers that
/// only need the penetration test when the CF is one they want. Fails only on a non-finite
/// pose.
pub fn touching_formation(
    scene: &ContactScene,
    pose: &Pose,
) -> Result<(ContactFormation, Vec<DegenerateContact>), SceneError> {
    check_pose(pose)?;
    let a = Placed::new(scene.moving(), pose);
    let b = Placed::new(scene.fixed(), &Pose::identity());
    let pairs = touching_pairs(&a, &b, scene.distance_tolerance(), scene.angle_tolerance());
    let (cl_a, cl_b) = scene.closures();
    let kept = reduce(cl_a, cl_b, &pairs);
    let mut pcs = Vec::new();
    let mut degenerate = Vec::new();
    for t in kept {
        match t.class {
            TouchClass::Pc(kind) => pcs.push(PrincipalContact::new(kind, t.moving, t.fixed)?),
            TouchClass::Degenerate(kind) => degenerate.push(DegenerateContact {
                kind,
                moving: t.moving,
                fixed: t.fixed,
            }),
        }
    }
    degenerate.sort();
    Ok((ContactFormation::new(pcs), degenerate))
}

/// What a touching pair is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum TouchClass {
    Pc(PcKind),
    Degenerate(DegenerateKind),
}

/// A touching pair of features.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Touch {
    pub moving: FeatureId,
    pub fixed: FeatureId,
    pub class: TouchClass,
}

/// An axis-aligned box, for the broad phase of [`touching_pairs`].
#[derive(Debug, Clone, Copy)]
struct Aabb {
    lo: Point3<f64>,
    hi: Point3<f64>,
}

impl Aabb {
    const EMPTY: Aabb = Aabb {
        lo: Point3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY),
        hi: Point3::new(f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY),
    };

    fn of(points: impl IntoIterator<Item = Point3<f64>>) -> Aabb {
        points.into_iter().fold(Aabb::EMPTY, |b, p| Aabb {
            lo: b.lo.inf(&p),
            hi: b.hi.sup(&p),
        })
    }

    /// Whether the boxes, each grown by `margin`, meet (a NaN coordinate meets everything, so
    /// that the exact tests decide).
    fn near(&self, o: &Aabb, margin: f64) -> bool {
        (0..3).all(|k| {
            !(self.lo[k] - margin > o.hi[k] + margin || o.lo[k] - margin > self.hi[k] + margin)
        })
    }
}

/// The bounding boxes of a placed body's contact vertices, contact edges and faces (`None` for
/// the non-features, which are never tested), and of the whole body.
struct FeatureBoxes {
    vertices: Vec<Option<Aabb>>,
    edges: Vec<Option<Aabb>>,
    faces: Vec<Aabb>,
    all: Aabb,
}

impl FeatureBoxes {
    fn new(p: &Placed) -> Self {
        let m = p.model;
        let vertices: Vec<Option<Aabb>> = (0..m.vertices().len())
            .map(|v| is_contact_vertex(m, v).then(|| Aabb::of([p.pos[v]])))
            .collect();
        let edges = (0..m.edges().len())
            .map(|e| {
                is_contact_edge(m, e).then(|| {
                    let (a, b) = p.edge_points(e);
                    Aabb::of([a, b])
                })
            })
            .collect();
        let faces = m
            .faces()
            .iter()
            .map(|f| Aabb::of(f.vertices().iter().map(|&v| p.pos[v])))
            .collect();
        let all = Aabb::of(p.pos.iter().copied());
        FeatureBoxes {
            vertices,
            edges,
            faces,
            all,
        }
    }

    /// The features whose boxes come within `margin` of `other` (indices; non-features left
    /// out).
    fn near(&self, other: &Aabb, margin: f64) -> (Vec<usize>, Vec<usize>, Vec<usize>) {
        let pick = |boxes: &[Option<Aabb>]| -> Vec<usize> {
            boxes
                .iter()
                .enumerate()
                .filter(|(_, b)| b.is_some_and(|b| b.near(other, margin)))
                .map(|(i, _)| i)
                .collect()
        };
        let faces = self
            .faces
            .iter()
            .enumerate()
            .filter(|(_, b)| b.near(other, margin))
            .map(|(i, _)| i)
            .collect();
        (pick(&self.vertices), pick(&self.edges), faces)
    }
}

/// All pairs touching through their interiors (step 1 of the module docs).
///
/// **Broad phase.** Every touching relation puts a point of one feature within `tol` of the
/// other feature (a vertex within `tol` of a plane and inside the face's polygon or within
/// `tol` of its boundary, an edge piece inside a face, two segments within `tol`, …), so the two
/// features' bounding boxes, each grown by `2·tol`, meet. Only such pairs reach the exact tests;
/// the others cannot touch, so the answer is the same as testing every pair.
pub(crate) fn touching_pairs(a: &Placed, b: &Placed, tol: f64, angle: f64) -> Vec<Touch> {
    touching_pairs_within(a, b, tol, angle, 2.0 * tol)
}

/// [`touching_pairs`] with the broad phase's box margin given (`f64::INFINITY` tests every
/// pair).
fn touching_pairs_within(a: &Placed, b: &Placed, tol: f64, angle: f64, margin: f64) -> Vec<Touch> {
    let mut out = Vec::new();
    let mut push = |m: FeatureId, f: FeatureId, class: TouchClass| {
        out.push(Touch {
            moving: m,
            fixed: f,
            class,
        })
    };
    let (boxes_a, boxes_b) = (FeatureBoxes::new(a), FeatureBoxes::new(b));
    // Features of each body near the other body at all.
    let (verts_a, edges_a, faces_a) = boxes_a.near(&boxes_b.all, margin);
    let (verts_b, edges_b, faces_b) = boxes_b.near(&boxes_a.all, margin);
    let vb = |v: usize, bx: &FeatureBoxes| bx.vertices[v].unwrap_or(Aabb::EMPTY);
    let eb = |e: usize, bx: &FeatureBoxes| bx.edges[e].unwrap_or(Aabb::EMPTY);
    use DegenerateKind as D;
    use FeatureId::{Edge, Face, Vertex};
    use TouchClass::{Degenerate, Pc};
    for &v in &verts_a {
        let p = a.pos[v];
        let bv = vb(v, &boxes_a);
        for &g in &faces_b {
            if bv.near(&boxes_b.faces[g], margin) && vertex_on_face(&p, b, g, tol).is_ok() {
                push(Vertex(v), Face(g), Pc(PcKind::VertexFace));
            }
        }
        for &e in &edges_b {
            if bv.near(&eb(e, &boxes_b), margin) && vertex_on_edge(&p, b.edge_points(e), tol) {
                push(Vertex(v), Edge(e), Degenerate(D::VertexEdge));
            }
        }
        for &q in &verts_b {
            if (p - b.pos[q]).norm() <= tol {
                push(Vertex(v), Vertex(q), Degenerate(D::VertexVertex));
            }
        }
    }
    for &q in &verts_b {
        let p = b.pos[q];
        let bq = vb(q, &boxes_b);
        for &f in &faces_a {
            if bq.near(&boxes_a.faces[f], margin) && vertex_on_face(&p, a, f, tol).is_ok() {
                push(Face(f), Vertex(q), Pc(PcKind::FaceVertex));
            }
        }
        for &e in &edges_a {
            if bq.near(&eb(e, &boxes_a), margin) && vertex_on_edge(&p, a.edge_points(e), tol) {
                push(Edge(e), Vertex(q), Degenerate(D::EdgeVertex));
            }
        }
    }
    for &ea in &edges_a {
        let sa = a.edge_points(ea);
        let ba = eb(ea, &boxes_a);
        for &g in &faces_b {
            if ba.near(&boxes_b.faces[g], margin) && edge_on_face(sa, b, g, tol).is_ok() {
                push(Edge(ea), Face(g), Pc(PcKind::EdgeFace));
            }
        }
        for &e in &edges_b {
            if !ba.near(&eb(e, &boxes_b), margin) {
                continue;
            }
            let sb = b.edge_points(e);
            match edge_edge(sa, sb, tol, angle) {
                Ok(()) => push(Edge(ea), Edge(e), Pc(PcKind::EdgeEdge)),
                Err(PcFailure::ParallelEdges) if parallel_edges_touch(sa, sb, tol) => {
                    push(Edge(ea), Edge(e), Degenerate(D::ParallelEdges))
                }
                Err(_) => {}
            }
        }
    }
    for &e in &edges_b {
        let sb = b.edge_points(e);
        let be = eb(e, &boxes_b);
        for &f in &faces_a {
            if be.near(&boxes_a.faces[f], margin) && edge_on_face(sb, a, f, tol).is_ok() {
                push(Face(f), Edge(e), Pc(PcKind::FaceEdge));
            }
        }
    }
    for &f in &faces_a {
        for &g in &faces_b {
            if boxes_a.faces[f].near(&boxes_b.faces[g], margin)
                && face_on_face(a, f, b, g, tol).is_ok()
            {
                push(Face(f), Face(g), Pc(PcKind::FaceFace));
            }
        }
    }
    out
}

/// The boundary-element rule (step 2 of the module docs), with the scene's precomputed region
/// closures of each body's features.
pub(crate) fn reduce(cl_a: &Closures, cl_b: &Closures, pairs: &[Touch]) -> Vec<Touch> {
    pairs
        .iter()
        .filter(|p| {
            !pairs.iter().any(|q| {
                q.moving.dimension() + q.fixed.dimension()
                    > p.moving.dimension() + p.fixed.dimension()
                    && cl_a.of(q.moving).contains(&p.moving)
                    && cl_b.of(q.fixed).contains(&p.fixed)
            })
        })
        .copied()
        .collect()
}

// ---------------------------------------------------------------------------------------------
// Pair tests, shared with the feasibility checks.
// ---------------------------------------------------------------------------------------------

/// Where a point of a face's plane lies relative to the face.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Location {
    Outside,
    Boundary,
    Interior,
}

fn basis(n: &Unit<Vector3<f64>>) -> (Vector3<f64>, Vector3<f64>) {
    let a = if n.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let u = n.cross(&a).normalize();
    let v = n.cross(&u);
    (u, v)
}

fn segment_distance_2d(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (cx, cy) = (a.0 + t * dx - p.0, a.1 + t * dy - p.1);
    (cx * cx + cy * cy).sqrt()
}

/// Where `p` (projected on the plane of face `f` of `body`) lies: outside the closed polygon,
/// within `tol` of a *feature* boundary edge, or interior (flat edges are interior).
pub(crate) fn face_location(p: &Point3<f64>, body: &Placed, f: usize, tol: f64) -> Location {
    let n = body.normal[f];
    let (u, v) = basis(&n);
    let to2 = |q: &Point3<f64>| (q.coords.dot(&u), q.coords.dot(&v));
    let loop_ = body.model.faces()[f].vertices();
    let p2 = to2(p);
    let k = loop_.len();
    let mut near = f64::INFINITY;
    let mut inside = false;
    for i in 0..k {
        let (a, b) = (to2(&body.pos[loop_[i]]), to2(&body.pos[loop_[(i + 1) % k]]));
        near = near.min(segment_distance_2d(p2, a, b));
        if (a.1 > p2.1) != (b.1 > p2.1) {
            let x = a.0 + (p2.1 - a.1) / (b.1 - a.1) * (b.0 - a.0);
            if x > p2.0 {
                inside = !inside;
            }
        }
    }
    if !(inside || near <= tol) {
        return Location::Outside;
    }
    let feature_near = body.model.faces()[f]
        .edges()
        .iter()
        .filter(|&&e| is_contact_edge(body.model, e))
        .map(|&e| {
            let (a, b) = body.edge_points(e);
            segment_distance_2d(p2, to2(&a), to2(&b))
        })
        .fold(f64::INFINITY, f64::min);
    if feature_near <= tol {
        Location::Boundary
    } else {
        Location::Interior
    }
}

/// A vertex on the interior of a face: within `tol` of its plane and interior to its polygon.
pub(crate) fn vertex_on_face(
    p: &Point3<f64>,
    body: &Placed,
    f: usize,
    tol: f64,
) -> Result<(), PcFailure> {
    let d = body.plane_distance(f, p);
    if d.abs() > tol || d.is_nan() {
        return Err(PcFailure::OffPlane { distance: d });
    }
    match face_location(p, body, f, tol) {
        Location::Interior => Ok(()),
        Location::Boundary => Err(PcFailure::OnFaceBoundary),
        Location::Outside => Err(PcFailure::OutsideFace),
    }
}

/// A vertex on the interior of a segment (farther than `tol` from its end points).
fn vertex_on_edge(p: &Point3<f64>, (a, b): (Point3<f64>, Point3<f64>), tol: f64) -> bool {
    let d = b - a;
    let l = d.norm();
    if l <= 2.0 * tol {
        return false;
    }
    let u = d / l;
    let t = (p - a).dot(&u);
    t > tol && t < l - tol && (p - (a + u * t)).norm() <= tol
}

/// An edge on a face: both end points within `tol` of the plane and a piece longer than `tol`
/// inside the face, interior to it.
pub(crate) fn edge_on_face(
    (a, b): (Point3<f64>, Point3<f64>),
    body: &Placed,
    f: usize,
    tol: f64,
) -> Result<(), PcFailure> {
    for p in [a, b] {
        let d = body.plane_distance(f, &p);
        if d.abs() > tol || d.is_nan() {
            return Err(PcFailure::OffPlane { distance: d });
        }
    }
    let area = edge_face_area((a, b), &body.face_points(f), &body.normal[f], tol)
        .map_err(|_| PcFailure::NoOverlap)?;
    let pieces = match area.shape {
        super::area::AreaShape::Segments(s) => s,
        _ => return Err(PcFailure::NoOverlap),
    };
    for [p, q] in pieces {
        if (q - p).norm() <= tol {
            continue;
        }
        for s in [0.25, 0.5, 0.75] {
            let m = p + (q - p) * s;
            if face_location(&m, body, f, tol) == Location::Interior {
                return Ok(());
            }
        }
    }
    Err(PcFailure::NoOverlap)
}

/// Face `fa` of `a` on face `fb` of `b`: the normals face each other, every vertex of `fa` is
/// within `tol` of `fb`'s plane (which makes the normals anti-parallel to within about
/// `2·tol / width`), and the polygons overlap with positive area.
///
/// No separate angle tolerance is applied: it would have to be at least the angle the vertex
/// test admits, or a face all of whose vertices touch the plane would fall apart into edge-face
/// contacts of its edges.
pub(crate) fn face_on_face(
    a: &Placed,
    fa: usize,
    b: &Placed,
    fb: usize,
    tol: f64,
) -> Result<(), PcFailure> {
    let c = -a.normal[fa].dot(&b.normal[fb]);
    let dev = c.clamp(-1.0, 1.0).acos();
    if dev.is_nan() || c <= 0.0 {
        return Err(PcFailure::NotAntiParallel { angle: dev });
    }
    let pts = a.face_points(fa);
    for p in &pts {
        let d = b.plane_distance(fb, p);
        if d.abs() > tol || d.is_nan() {
            return Err(PcFailure::OffPlane { distance: d });
        }
    }
    match face_face_area(&pts, &b.face_points(fb), &b.normal[fb], tol) {
        Ok(area) if !area.is_empty() && area.area() > 0.0 => Ok(()),
        _ => Err(PcFailure::NoOverlap),
    }
}

/// Two non-parallel edges crossing within `tol`, strictly inside both.
pub(crate) fn edge_edge(
    (a0, a1): (Point3<f64>, Point3<f64>),
    (b0, b1): (Point3<f64>, Point3<f64>),
    tol: f64,
    angle: f64,
) -> Result<(), PcFailure> {
    let (d1, d2) = (a1 - a0, b1 - b0);
    let (l1, l2) = (d1.norm(), d2.norm());
    if l1 == 0.0 || l2 == 0.0 || !(l1.is_finite() && l2.is_finite()) {
        return Err(PcFailure::NotAFeature);
    }
    let (u, w) = (d1 / l1, d2 / l2);
    let cross = u.cross(&w);
    let s = cross.norm();
    if s <= angle.sin() {
        return Err(PcFailure::ParallelEdges);
    }
    let r = a0 - b0;
    let distance = (r.dot(&cross) / s).abs();
    if distance > tol {
        return Err(PcFailure::EdgesApart { distance });
    }
    let bb = u.dot(&w);
    let (d, e) = (u.dot(&r), w.dot(&r));
    let denom = 1.0 - bb * bb;
    let sp = (bb * e - d) / denom;
    let tp = (e - bb * d) / denom;
    if sp > tol && sp < l1 - tol && tp > tol && tp < l2 - tol {
        Ok(())
    } else {
        Err(PcFailure::CrossingOutside)
    }
}

/// Two (parallel) edges collinear within `tol` and overlapping over more than `tol`.
fn parallel_edges_touch(
    (a0, a1): (Point3<f64>, Point3<f64>),
    (b0, b1): (Point3<f64>, Point3<f64>),
    tol: f64,
) -> bool {
    let d = a1 - a0;
    let l = d.norm();
    if l == 0.0 {
        return false;
    }
    let u = d / l;
    let along = |p: &Point3<f64>| (p - a0).dot(&u);
    let off = |p: &Point3<f64>| (p - a0 - u * along(p)).norm();
    if off(&b0) > tol || off(&b1) > tol {
        return false;
    }
    let (t0, t1) = (along(&b0), along(&b1));
    let (lo, hi) = (t0.min(t1).max(0.0), t0.max(t1).min(l));
    hi - lo > tol
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::test_models::{corner, cube};
    use nalgebra::{Isometry3, Translation3, UnitQuaternion};

    const H: f64 = 0.125;

    fn pose(p: [f64; 3], rot: UnitQuaternion<f64>) -> Pose {
        Isometry3::from_parts(Translation3::new(p[0], p[1], p[2]), rot)
    }

    fn scene() -> ContactScene {
        ContactScene::new(cube(), corner()).unwrap()
    }

    fn cf(s: &ContactScene, text: &str) -> ContactFormation {
        ContactFormation::parse(text, s.moving(), s.fixed()).unwrap()
    }

    #[test]
    fn cube_resting_on_the_floor_is_one_face_face() {
        let s = scene();
        let c = classify(&s, &pose([0.5, 0.5, H], UnitQuaternion::identity())).unwrap();
        assert!(c.is_exactly(&cf(&s, "{face-face(bottom,floor)}")), "{c:?}");
    }

    #[test]
    fn cube_in_the_corner_is_three_face_faces() {
        let s = scene();
        let c = classify(&s, &pose([H, H, H], UnitQuaternion::identity())).unwrap();
        let want = cf(
            &s,
            "{face-face(bottom,floor), face-face(side_nx,wall_x), face-face(side_ny,wall_y)}",
        );
        assert!(c.is_exactly(&want), "{}", c.cf);
    }

    #[test]
    fn free_cube_is_free() {
        let s = scene();
        let c = classify(&s, &pose([0.5, 0.5, 0.5], UnitQuaternion::identity())).unwrap();
        assert!(c.is_exactly(&ContactFormation::free()));
    }

    #[test]
    fn tilted_cube_on_a_bottom_edge_is_one_edge_face() {
        let s = scene();
        let t = 30f64.to_radians();
        let lift = H * (t.cos() + t.sin());
        let x = pose(
            [0.5, 0.5, lift],
            UnitQuaternion::from_axis_angle(&Vector3::y_axis(), t),
        );
        let c = classify(&s, &x).unwrap();
        let e = s.moving().edge_between_faces(0, 3).unwrap();
        assert!(
            c.is_exactly(&cf(&s, &format!("{{edge-face(E{e},floor)}}"))),
            "{}",
            c.cf
        );
    }

    /// The cube balanced on its corner (−H, −H, −H), body diagonal vertical, that corner at
    /// `at`: every other point of the cube is higher.
    fn on_a_vertex(at: [f64; 3]) -> Pose {
        let diag = Vector3::new(-1.0, -1.0, -1.0).normalize();
        let rot = UnitQuaternion::rotation_between(&diag, &-Vector3::z()).unwrap();
        pose([at[0], at[1], at[2] + H * 3f64.sqrt()], rot)
    }

    /// A moving cube over a fixed cube (top face z = H, its edges convex).
    fn two_cubes() -> ContactScene {
        ContactScene::new(cube(), cube()).unwrap()
    }

    #[test]
    fn cube_on_a_vertex_is_one_vertex_face() {
        let s = scene();
        let c = classify(&s, &on_a_vertex([0.5, 0.5, 0.0])).unwrap();
        assert_eq!(c.cf.len(), 1, "{}", c.cf);
        let pc = *c.cf.iter().next().unwrap();
        assert_eq!(pc.kind(), PcKind::VertexFace);
        assert_eq!(pc.fixed(), s.fixed().feature("floor").unwrap());
        assert!(!c.is_degenerate() && !c.penetrates());
    }

    #[test]
    fn edge_edge_crossing() {
        // The moving cube's lowest edge (its faces symmetric about the vertical) tilted by φ
        // about y, crossing the fixed cube's convex top edge x = H, z = H at (H, 0, H).
        let s = two_cubes();
        let phi = 20f64.to_radians();
        let rot = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), phi)
            * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 45f64.to_radians());
        // Midpoint of the edge between bottom (−z) and side_ny (−y), object frame.
        let mid = rot * Vector3::new(0.0, -H, -H);
        let p = Vector3::new(H, 0.0, H) - mid;
        let c = classify(&s, &pose([p.x, p.y, p.z], rot)).unwrap();
        assert_eq!(c.cf.len(), 1, "{} {:?}", c.cf, c.degenerate);
        let pc = *c.cf.iter().next().unwrap();
        assert_eq!(pc.kind(), PcKind::EdgeEdge);
        assert_eq!(
            pc.moving(),
            FeatureId::Edge(s.moving().edge_between_faces(0, 2).unwrap())
        );
        assert_eq!(
            pc.fixed(),
            FeatureId::Edge(s.fixed().edge_between_faces(1, 3).unwrap())
        );
        assert!(!c.penetrates() && !c.is_degenerate(), "{c:?}");
    }

    #[test]
    fn degenerate_contacts_are_reported() {
        let s = two_cubes();
        // The balanced cube's lowest vertex on the interior of the fixed top edge x = H.
        let c = classify(&s, &on_a_vertex([H, 0.0, H])).unwrap();
        assert!(c.cf.is_free(), "{}", c.cf);
        assert_eq!(c.degenerate.len(), 1, "{c:?}");
        assert_eq!(c.degenerate[0].kind, DegenerateKind::VertexEdge);
        assert!(!c.penetrates());
        match c.regular() {
            Err(e @ SceneError::Degenerate(_)) => {
                let msg = e.to_string();
                assert!(
                    msg.contains("degenerate contact at this pose: vertex-edge(V"),
                    "{msg}"
                );
            }
            other => panic!("{other:?}"),
        }
        // ... on the fixed top corner (H, H, H).
        let c = classify(&s, &on_a_vertex([H, H, H])).unwrap();
        assert_eq!(c.degenerate.len(), 1, "{c:?}");
        assert_eq!(c.degenerate[0].kind, DegenerateKind::VertexVertex);
        // A fixed vertex on the interior of a moving edge: the moving cube's lowest edge (as in
        // `edge_edge_crossing`) passing through the fixed top corner (H, H, H).
        let rot = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 20f64.to_radians())
            * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 45f64.to_radians());
        let mid = rot * Vector3::new(0.0, -H, -H);
        let dir = rot * Vector3::x();
        // Put a point of the edge, 0.05 from its midpoint, on the fixed corner (H, H, H).
        let p = Vector3::new(H, H, H) - mid - dir * 0.05;
        let c = classify(&s, &pose([p.x, p.y, p.z], rot)).unwrap();
        assert!(
            c.degenerate
                .iter()
                .any(|d| d.kind == DegenerateKind::EdgeVertex),
            "{c:?}"
        );
        assert!(!c.penetrates());
    }

    #[test]
    fn a_parallel_edge_on_a_ridge_is_degenerate() {
        // The moving cube's lowest edge (faces symmetric, 45° each side) laid along the fixed
        // cube's top edge x = H: two convex edges touching along a segment.
        let s = two_cubes();
        let rot = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 90f64.to_radians())
            * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 45f64.to_radians());
        let mid = rot * Vector3::new(0.0, -H, -H);
        let p = Vector3::new(H, 0.05, H) - mid;
        let c = classify(&s, &pose([p.x, p.y, p.z], rot)).unwrap();
        assert!(c.cf.is_free(), "{}", c.cf);
        assert_eq!(c.degenerate.len(), 1, "{c:?}");
        assert_eq!(c.degenerate[0].kind, DegenerateKind::ParallelEdges);
    }

    #[test]
    fn tolerances_decide_touching() {
        let s = scene();
        let eps = s.distance_tolerance();
        let on_floor = cf(&s, "{face-face(bottom,floor)}");
        let up = |dz: f64| pose([0.5, 0.5, H + dz], UnitQuaternion::identity());
        assert!(classify(&s, &up(0.5 * eps)).unwrap().is_exactly(&on_floor));
        assert!(classify(&s, &up(-0.5 * eps)).unwrap().is_exactly(&on_floor));
        assert!(classify(&s, &up(2.0 * eps)).unwrap().cf.is_free());
        // Tilted by more than the angle tolerance but with every vertex within ε of the floor:
        // still one face-face, not four edge-faces.
        let t = 1.5 * eps / H / 2.0;
        assert!(t > s.angle_tolerance());
        let x = pose(
            [0.5, 0.5, H],
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), t),
        );
        let c = classify(&s, &x).unwrap();
        assert!(c.is_exactly(&on_floor), "{}", c.cf);
    }

    /// The broad phase only skips pairs that cannot touch: at poses with every kind of
    /// contact (and random ones near the corner) the pairs are those of testing every pair.
    #[test]
    fn broad_phase_keeps_every_touching_pair() {
        use rand::{Rng, SeedableRng};
        let (s, cubes) = (scene(), two_cubes());
        let t = 30f64.to_radians();
        let rot = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 20f64.to_radians())
            * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 45f64.to_radians());
        let mid = rot * Vector3::new(0.0, -H, -H);
        let ee = Vector3::new(H, 0.0, H) - mid;
        let mut poses: Vec<(&ContactScene, Pose)> = vec![
            (&s, pose([H, H, H], UnitQuaternion::identity())),
            (&s, pose([0.5, 0.5, H], UnitQuaternion::identity())),
            (
                &s,
                pose(
                    [0.5, 0.5, H * (t.cos() + t.sin())],
                    UnitQuaternion::from_axis_angle(&Vector3::y_axis(), t),
                ),
            ),
            (&s, on_a_vertex([0.5, 0.5, 0.0])),
            (&cubes, pose([ee.x, ee.y, ee.z], rot)),
            (&cubes, on_a_vertex([H, 0.0, H])),
            (&cubes, on_a_vertex([H, H, H])),
        ];
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for _ in 0..200 {
            let p: [f64; 3] = std::array::from_fn(|_| rng.random_range(0.1..0.3));
            let axis = Vector3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            );
            let r = UnitQuaternion::from_scaled_axis(axis * 0.05);
            poses.push((&s, pose(p, r)));
        }
        let mut touching = 0;
        for (sc, x) in poses {
            let a = Placed::new(sc.moving(), &x);
            let b = Placed::new(sc.fixed(), &Pose::identity());
            let (tol, angle) = (sc.distance_tolerance(), sc.angle_tolerance());
            let fast = touching_pairs(&a, &b, tol, angle);
            assert_eq!(
                fast,
                touching_pairs_within(&a, &b, tol, angle, f64::INFINITY)
            );
            touching += usize::from(!fast.is_empty());
        }
        assert!(touching >= 7, "the hand-made poses touch");
    }

    #[test]
    fn non_finite_pose_is_an_error() {
        let s = scene();
        let x = pose([f64::NAN, 0.0, 0.0], UnitQuaternion::identity());
        assert_eq!(classify(&s, &x), Err(SceneError::NonFinitePose));
    }
}
