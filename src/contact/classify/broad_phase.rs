//! Step 1 of classification: every pair of features touching through their interiors, with a
//! bounding-box broad phase in front of the exact [pair tests](super::pairs).

use nalgebra::Point3;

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
#[derive(Debug, Clone)]
pub(crate) struct FeatureBoxes {
    vertices: Vec<Option<Aabb>>,
    edges: Vec<Option<Aabb>>,
    faces: Vec<Aabb>,
    all: Aabb,
}

impl FeatureBoxes {
    /// The boxes of `p`'s features.
    pub(crate) fn new(p: &Placed) -> Self {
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
        let all = Aabb::of_points(p.pos.iter());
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
#[cfg(test)]
pub(crate) fn touching_pairs(a: &Placed, b: &Placed, tol: f64, angle: f64) -> Vec<Touch> {
    touching_pairs_within(a, b, tol, angle, 2.0 * tol)
}

/// [`touching_pairs`] with `b`'s feature boxes given (the environment's, computed once per
/// scene).
pub(crate) fn touching_pairs_with_boxes(
    a: &Placed,
    b: &Placed,
    boxes_b: &FeatureBoxes,
    tol: f64,
    angle: f64,
) -> Vec<Touch> {
    touching_pairs_impl(a, b, Some(boxes_b), tol, angle, 2.0 * tol)
}

/// One body's features that come near the other body at all, with their boxes.
struct Near<'a> {
    body: &'a Placed<'a>,
    boxes: &'a FeatureBoxes,
    vertices: Vec<usize>,
    edges: Vec<usize>,
    faces: Vec<usize>,
}

impl<'a> Near<'a> {
    /// The box of vertex `v` (empty for a non-feature).
    fn vertex_box(&self, v: usize) -> Aabb {
        self.boxes.vertices[v].unwrap_or(Aabb::EMPTY)
    }

    /// The box of edge `e` (empty for a non-feature).
    fn edge_box(&self, e: usize) -> Aabb {
        self.boxes.edges[e].unwrap_or(Aabb::EMPTY)
    }

    /// Calls `hit` with every face of this body whose interior the point `p` (box `bp`) touches,
    /// then with every edge whose interior it touches (faces first, in index order).
    fn point_touches(
        &self,
        p: &Point3<f64>,
        bp: &Aabb,
        tol: f64,
        margin: f64,
        mut hit: impl FnMut(FeatureId),
    ) {
        for &g in &self.faces {
            if bp.near(&self.boxes.faces[g], margin) && vertex_on_face(p, self.body, g, tol).is_ok()
            {
                hit(FeatureId::Face(g));
            }
        }
        for &e in &self.edges {
            if bp.near(&self.edge_box(e), margin)
                && vertex_on_edge(p, self.body.edge_points(e), tol)
            {
                hit(FeatureId::Edge(e));
            }
        }
    }

    /// Calls `hit` with every face of this body that the segment `s` (box `bs`) lies on.
    fn segment_on_faces(
        &self,
        s: (Point3<f64>, Point3<f64>),
        bs: &Aabb,
        tol: f64,
        margin: f64,
        mut hit: impl FnMut(usize),
    ) {
        for &g in &self.faces {
            if bs.near(&self.boxes.faces[g], margin) && edge_on_face(s, self.body, g, tol).is_ok() {
                hit(g);
            }
        }
    }
}

/// [`touching_pairs`] with the broad phase's box margin given (`f64::INFINITY` tests every
/// pair).
#[cfg(test)]
pub(super) fn touching_pairs_within(
    a: &Placed,
    b: &Placed,
    tol: f64,
    angle: f64,
    margin: f64,
) -> Vec<Touch> {
    touching_pairs_impl(a, b, None, tol, angle, margin)
}

/// [`touching_pairs_within`], with `b`'s boxes when already known.
fn touching_pairs_impl(
    a: &Placed,
    b: &Placed,
    known_b: Option<&FeatureBoxes>,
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
    let boxes_a = FeatureBoxes::new(a);
    let own_b;
    let boxes_b = match known_b {
        Some(b) => b,
        None => {
            own_b = FeatureBoxes::new(b);
            &own_b
        }
    };
    // Features of each body near the other body at all.
    fn near<'x>(
        body: &'x Placed<'x>,
        boxes: &'x FeatureBoxes,
        other: &Aabb,
        margin: f64,
    ) -> Near<'x> {
        let (vertices, edges, faces) = boxes.near(other, margin);
        Near {
            body,
            boxes,
            vertices,
            edges,
            faces,
        }
    }
    let (all_a, all_b) = (boxes_a.all, boxes_b.all);
    let na = near(a, &boxes_a, &all_b, margin);
    let nb = near(b, boxes_b, &all_a, margin);
    use DegenerateKind as D;
    use FeatureId::{Edge, Face, Vertex};
    use TouchClass::{Degenerate, Pc};
    for &v in &na.vertices {
        let p = a.pos[v];
        nb.point_touches(&p, &na.vertex_box(v), tol, margin, |f| match f {
            Face(_) => push(Vertex(v), f, Pc(PcKind::VertexFace)),
            _ => push(Vertex(v), f, Degenerate(D::VertexEdge)),
        });
        for &q in &nb.vertices {
            if (p - b.pos[q]).norm() <= tol {
                push(Vertex(v), Vertex(q), Degenerate(D::VertexVertex));
            }
        }
    }
    for &q in &nb.vertices {
        na.point_touches(&b.pos[q], &nb.vertex_box(q), tol, margin, |f| match f {
            Face(_) => push(f, Vertex(q), Pc(PcKind::FaceVertex)),
            _ => push(f, Vertex(q), Degenerate(D::EdgeVertex)),
        });
    }
    for &ea in &na.edges {
        let sa = a.edge_points(ea);
        let ba = na.edge_box(ea);
        nb.segment_on_faces(sa, &ba, tol, margin, |g| {
            push(Edge(ea), Face(g), Pc(PcKind::EdgeFace))
        });
        for &e in &nb.edges {
            if !ba.near(&nb.edge_box(e), margin) {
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
    for &e in &nb.edges {
        na.segment_on_faces(b.edge_points(e), &nb.edge_box(e), tol, margin, |f| {
            push(Face(f), Edge(e), Pc(PcKind::FaceEdge))
        });
    }
    for &f in &na.faces {
        for &g in &nb.faces {
            if na.boxes.faces[f].near(&nb.boxes.faces[g], margin)
                && face_on_face(a, f, b, g, tol).is_ok()
            {
                push(Face(f), Face(g), Pc(PcKind::FaceFace));
            }
        }
    }
    out
}
