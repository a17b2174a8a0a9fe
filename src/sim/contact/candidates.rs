//! Candidate geometry of the quasi-static contact solver: the two bodies' vertices, faces and
//! convex edges, and the candidate contacts (vertex–face, face–vertex, edge–edge) within the
//! margin at a pose, with their gaps (see the [module docs](super)).

use nalgebra::{Matrix3, Point2, Point3, Vector3};

use super::ContactKind;
use crate::geometry::{PARALLEL_SINE, PlaneFrame, closest_points_of_lines, locate_in_polygon};
use crate::model::topology::Convexity;
use crate::model::{FeatureId, Polyhedron};
use crate::se3::Pose;

/// A face, precomputed for gap and inside tests.
#[derive(Debug, Clone)]
struct FaceGeom {
    normal: Vector3<f64>,
    offset: f64,
    /// 2-D coordinates in the face's plane, at its first vertex.
    frame: PlaneFrame,
    /// The face loop in `frame` coordinates.
    polygon: Vec<Point2<f64>>,
}

impl FaceGeom {
    /// Whether the projection of `p` onto the plane lies in the polygon or within `tol` of it.
    fn contains_projection(&self, p: &Point3<f64>, tol: f64) -> bool {
        locate_in_polygon(&self.frame.to2(p), self.polygon.iter().copied()).within(tol)
    }

    /// The gap (m) of `p` over the face when it is within `±margin` and projects inside the
    /// face polygon (within `tol`).
    fn gap_over(&self, p: &Point3<f64>, margin: f64, tol: f64) -> Option<f64> {
        let g = self.normal.dot(&p.coords) - self.offset;
        (g.abs() < margin && self.contains_projection(p, tol)).then_some(g)
    }
}

/// A convex edge with its two face normals.
#[derive(Debug, Clone, Copy)]
struct EdgeGeom {
    index: usize,
    a: Point3<f64>,
    b: Point3<f64>,
    n0: Vector3<f64>,
    n1: Vector3<f64>,
}

/// An edge whose two face normals have `1 − (n₀·n₁)² ≤ FLAT_EDGE_SINE2` (the squared sine of
/// the angle between them) has no normal cone of its own (dimensionless).
const FLAT_EDGE_SINE2: f64 = 1e-12;

/// How far (in units of the unit normals) a direction may lie outside an edge's normal cone
/// and still count as in it.
const CONE_SLACK: f64 = 1e-9;

/// Whether `m` (perpendicular to the edge) lies in the cone spanned by the edge's face normals.
fn in_normal_cone(m: &Vector3<f64>, n0: &Vector3<f64>, n1: &Vector3<f64>) -> bool {
    let c = n0.dot(n1);
    let s = 1.0 - c * c;
    if s <= FLAT_EDGE_SINE2 {
        return false;
    }
    let (m0, m1) = (m.dot(n0), m.dot(n1));
    let alpha = (m0 - c * m1) / s;
    let beta = (m1 - c * m0) / s;
    alpha >= -CONE_SLACK && beta >= -CONE_SLACK
}

/// A polyhedron's vertices, faces and convex edges in the form the solver needs.
#[derive(Debug, Clone)]
pub(super) struct Geometry {
    pub(super) vertices: Vec<Point3<f64>>,
    faces: Vec<FaceGeom>,
    edges: Vec<EdgeGeom>,
}

impl Geometry {
    pub(super) fn new(p: &Polyhedron) -> Self {
        let vertices: Vec<_> = (0..p.vertices().len()).map(|v| p.position(v)).collect();
        let faces = p
            .faces()
            .iter()
            .map(|f| {
                let normal = f.normal().into_inner();
                let frame = PlaneFrame::new(vertices[f.vertices()[0]], &f.normal());
                let polygon = f
                    .vertices()
                    .iter()
                    .map(|&v| frame.to2(&vertices[v]))
                    .collect();
                FaceGeom {
                    normal,
                    offset: f.offset(),
                    frame,
                    polygon,
                }
            })
            .collect();
        let edges = p
            .edges()
            .iter()
            .enumerate()
            .filter(|(_, e)| e.convexity() == Convexity::Convex)
            .map(|(index, e)| {
                let [v0, v1] = e.vertices();
                let [f0, f1] = e.faces();
                EdgeGeom {
                    index,
                    a: vertices[v0],
                    b: vertices[v1],
                    n0: p.faces()[f0].normal().into_inner(),
                    n1: p.faces()[f1].normal().into_inner(),
                }
            })
            .collect();
        Self {
            vertices,
            faces,
            edges,
        }
    }
}

/// One linearised candidate contact.
#[derive(Debug, Clone, Copy)]
pub(super) struct Candidate {
    pub(super) kind: ContactKind,
    pub(super) object: FeatureId,
    pub(super) environment: FeatureId,
    /// Contact point, object coordinates.
    pub(super) c: Vector3<f64>,
    /// Normal (environment pushes object along it), object coordinates.
    pub(super) u: Vector3<f64>,
    pub(super) gap: f64,
}

/// Fills `out` with every pair of `object` (at pose `x`) and `environment` whose gap is
/// within `±margin` (m); `tol` (m) is the boundary tolerance of the inside tests.
pub(super) fn collect(
    object: &Geometry,
    environment: &Geometry,
    x: &Pose,
    margin: f64,
    tol: f64,
    out: &mut Vec<Candidate>,
) {
    let r = x.rotation;
    let rt: Matrix3<f64> = r.to_rotation_matrix().into_inner().transpose();
    let xinv = x.inverse();
    out.clear();
    use FeatureId::{Face, Vertex};
    // Object vertices on environment faces (gap in the environment frame).
    for (vi, a) in object.vertices.iter().enumerate() {
        let p = x * a;
        for (fi, f) in environment.faces.iter().enumerate() {
            if let Some(gap) = f.gap_over(&p, margin, tol) {
                let (c, u) = (a.coords, rt * f.normal);
                let kind = ContactKind::VertexFace;
                out.push(Candidate {
                    kind,
                    object: Vertex(vi),
                    environment: Face(fi),
                    c,
                    u,
                    gap,
                });
            }
        }
    }
    // Environment vertices on object faces (gap in the object frame).
    for (vi, q) in environment.vertices.iter().enumerate() {
        let aq = xinv * q;
        for (fi, f) in object.faces.iter().enumerate() {
            if let Some(gap) = f.gap_over(&aq, margin, tol) {
                let (c, u) = (aq.coords, -f.normal);
                let kind = ContactKind::FaceVertex;
                out.push(Candidate {
                    kind,
                    object: Face(fi),
                    environment: Vertex(vi),
                    c,
                    u,
                    gap,
                });
            }
        }
    }
    // Convex edges against convex edges.
    for ea in &object.edges {
        let a0 = x * ea.a;
        let ua = r * (ea.b - ea.a);
        let (na0, na1) = (r * ea.n0, r * ea.n1);
        for eb in &environment.edges {
            let wb = eb.b - eb.a;
            let Some(pair) = closest_points_of_lines(&a0, &ua, &eb.a, &wb, PARALLEL_SINE) else {
                continue;
            };
            let (m, mn, s, t) = (pair.cross, pair.cross_norm, pair.s, pair.t);
            let (aa, ee) = (ua.dot(&ua), wb.dot(&wb));
            let (sa, tb) = (tol / aa.sqrt(), tol / ee.sqrt());
            if !(s > sa && s < 1.0 - sa && t > tb && t < 1.0 - tb) {
                continue;
            }
            let mut m = m / mn;
            if !(in_normal_cone(&m, &eb.n0, &eb.n1) && in_normal_cone(&(-m), &na0, &na1)) {
                m = -m;
                if !(in_normal_cone(&m, &eb.n0, &eb.n1) && in_normal_cone(&(-m), &na0, &na1)) {
                    continue;
                }
            }
            let pa = a0 + ua * s;
            let pb = eb.a + wb * t;
            let g = m.dot(&(pa - pb));
            if g.abs() < margin {
                out.push(Candidate {
                    kind: ContactKind::EdgeEdge,
                    object: FeatureId::Edge(ea.index),
                    environment: FeatureId::Edge(eb.index),
                    c: (xinv * pa).coords,
                    u: rt * m,
                    gap: g,
                });
            }
        }
    }
}
