//! Step 1 of classification: every pair of features touching through their interiors, with a
//! bounding-box broad phase in front of the exact [pair tests](super::pairs).

use crate::contact::degenerate::DegenerateKind;
use crate::contact::principal::PcKind;
use crate::contact::scene::{Placed, is_contact_edge, is_contact_vertex};
use crate::geometry::Aabb;
use crate::model::FeatureId;

use super::pairs::{
    edge_edge, edge_on_face, face_on_face, parallel_edges_touch, vertex_on_edge, vertex_on_face,
};
use super::result::PcFailure;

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
            .map(|v| is_contact_vertex(m, v).then(|| Aabb::of_points([&p.pos[v]])))
            .collect();
        let edges = (0..m.edges().len())
            .map(|e| {
                is_contact_edge(m, e).then(|| {
                    let (a, b) = p.edge_points(e);
                    Aabb::of_points([&a, &b])
                })
            })
            .collect();
        let faces = m
            .faces()
            .iter()
            .map(|f| Aabb::of_points(f.vertices().iter().map(|&v| &p.pos[v])))
            .collect();
        let all = Aabb::of_points(&p.pos);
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
pub(super) fn touching_pairs_within(
    a: &Placed,
    b: &Placed,
    tol: f64,
    angle: f64,
    margin: f64,
) -> Vec<Touch> {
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
