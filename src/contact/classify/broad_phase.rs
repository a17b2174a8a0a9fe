//! Step 1 of classification: every pair of features touching through their interiors, with a
//! bounding-box broad phase in front of the exact [pair tests](super::pairs).

use std::borrow::Cow;
use std::cell::RefCell;

use nalgebra::{Point3, Unit, Vector3};

use crate::contact::degenerate::DegenerateKind;
use crate::contact::principal::PcKind;
use crate::contact::scene::{Closures, Placed, is_contact_edge, is_contact_vertex};
use crate::geometry::Aabb;
use crate::model::{FeatureId, Polyhedron};
use crate::se3::Pose;

use super::pairs::{
    edge_edge, edge_on_face, faces_touch, parallel_edges_touch, vertex_on_edge, vertex_on_face,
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

impl Default for FeatureBoxes {
    fn default() -> Self {
        FeatureBoxes {
            vertices: Vec::new(),
            edges: Vec::new(),
            faces: Vec::new(),
            all: Aabb::EMPTY,
        }
    }
}

impl FeatureBoxes {
    /// The boxes of `p`'s features.
    pub(crate) fn new(p: &Placed) -> Self {
        let mut boxes = FeatureBoxes::default();
        boxes.fill(p);
        boxes
    }

    /// The boxes of `p`'s features, in place (the buffers keep their allocations).
    fn fill(&mut self, p: &Placed) {
        let m = p.model;
        self.vertices.clear();
        self.vertices.extend(
            (0..m.vertices().len())
                .map(|v| is_contact_vertex(m, v).then(|| Aabb::of_points([&p.pos[v]]))),
        );
        self.edges.clear();
        self.edges.extend((0..m.edges().len()).map(|e| {
            is_contact_edge(m, e).then(|| {
                let (a, b) = p.edge_points(e);
                Aabb::of_points([&a, &b])
            })
        }));
        self.faces.clear();
        self.faces.extend(
            m.faces()
                .iter()
                .map(|f| Aabb::of_points(f.vertices().iter().map(|&v| &p.pos[v]))),
        );
        self.all = Aabb::of_points(p.pos.iter());
    }

    /// The features whose boxes come within `margin` of `other` (indices; non-features left
    /// out), into `out`.
    fn near_into(&self, other: &Aabb, margin: f64, out: &mut NearLists) {
        let pick = |boxes: &[Option<Aabb>], out: &mut Vec<usize>| {
            out.clear();
            out.extend(
                boxes
                    .iter()
                    .enumerate()
                    .filter(|(_, b)| b.is_some_and(|b| b.near(other, margin)))
                    .map(|(i, _)| i),
            );
        };
        pick(&self.vertices, &mut out.vertices);
        pick(&self.edges, &mut out.edges);
        out.faces.clear();
        out.faces.extend(
            self.faces
                .iter()
                .enumerate()
                .filter(|(_, b)| b.near(other, margin))
                .map(|(i, _)| i),
        );
    }
}

/// Indices of one body's features near the other body (and a buffer for their boxes).
#[derive(Debug, Clone, Default)]
struct NearLists {
    vertices: Vec<usize>,
    edges: Vec<usize>,
    faces: Vec<usize>,
    boxes: Vec<Aabb>,
}

/// The per-thread buffers of classification's step 1 for the moving body: its placed features
/// and their boxes, both bodies' near lists, and the touching pairs found. Reused from pose
/// to pose, so that the pair search allocates nothing once the buffers have grown.
#[derive(Debug, Default)]
pub(crate) struct PairScratch {
    pos: Vec<Point3<f64>>,
    normal: Vec<Unit<Vector3<f64>>>,
    offset: Vec<f64>,
    boxes: FeatureBoxes,
    near_a: NearLists,
    near_b: NearLists,
    /// The touching pairs of the last search.
    pub touches: Vec<Touch>,
    /// The pairs kept by the boundary-element rule (filled by the caller).
    pub kept: Vec<Touch>,
}

thread_local! {
    static SCRATCH: RefCell<PairScratch> = RefCell::new(PairScratch::default());
}

/// Runs `f` with this thread's [`PairScratch`] (a fresh one if it is already in use, e.g. by
/// a caller up the stack).
pub(crate) fn with_scratch<R>(f: impl FnOnce(&mut PairScratch) -> R) -> R {
    SCRATCH.with(|s| match s.try_borrow_mut() {
        Ok(mut s) => f(&mut s),
        Err(_) => f(&mut PairScratch::default()),
    })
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

/// The pairs touching between the moving `model` at `pose` and the environment `b` (with its
/// boxes `boxes_b`, computed once per scene), into `scratch.touches`, leaving out pairs that
/// the boundary-element rule would drop because a pair of higher dimension already found
/// absorbs them (see [`touching_pairs`]; `closures` are the two bodies' region closures).
///
/// **Absorbed pairs.** The pairs are searched by decreasing dimension (face-face, then
/// edge-face and face-edge, then edge-edge, vertex-face and face-vertex, then the degenerate
/// ones), and a pair `(a, b)` is not tested when a touching pair `(a', b')` found before has
/// `a ∈ cl(a')`, `b ∈ cl(b')` and a higher dimension: the rule drops `(a, b)`, and whatever
/// `(a, b)` would drop, `(a', b')` drops too (closures are transitive). So the rule's answer on
/// the shorter list is the same, and an edge lying on the floor under a face resting there
/// costs no edge-face test.
#[allow(clippy::too_many_arguments)]
pub(crate) fn touching_pairs_scene(
    model: &Polyhedron,
    pose: &Pose,
    b: &Placed,
    boxes_b: &FeatureBoxes,
    closures: (&Closures, &Closures),
    tol: f64,
    angle: f64,
    scratch: &mut PairScratch,
) {
    let PairScratch {
        pos,
        normal,
        offset,
        boxes,
        near_a,
        near_b,
        touches,
        ..
    } = scratch;
    Placed::fill(model, pose, pos, normal, offset);
    let a = Placed {
        model,
        pos: Cow::Borrowed(pos),
        normal: Cow::Borrowed(normal),
        offset: Cow::Borrowed(offset),
    };
    boxes.fill(&a);
    let bodies = Bodies {
        a: &a,
        boxes_a: boxes,
        b,
        boxes_b,
        closures: Some(closures),
    };
    pair_search(&bodies, tol, angle, 2.0 * tol, near_a, near_b, touches);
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
    let (boxes_a, boxes_b) = (FeatureBoxes::new(a), FeatureBoxes::new(b));
    let bodies = Bodies {
        a,
        boxes_a: &boxes_a,
        b,
        boxes_b: &boxes_b,
        closures: None,
    };
    let (mut near_a, mut near_b) = (NearLists::default(), NearLists::default());
    let mut out = Vec::new();
    pair_search(
        &bodies,
        tol,
        angle,
        margin,
        &mut near_a,
        &mut near_b,
        &mut out,
    );
    out
}

/// The two placed bodies of a pair search with their boxes, and the region closures when
/// absorbed pairs are to be skipped.
struct Bodies<'x> {
    a: &'x Placed<'x>,
    boxes_a: &'x FeatureBoxes,
    b: &'x Placed<'x>,
    boxes_b: &'x FeatureBoxes,
    closures: Option<(&'x Closures, &'x Closures)>,
}

/// Whether a pair found in `found` absorbs `(m, f)` (boundary-element rule; never without
/// closures).
fn absorbed(
    closures: Option<(&Closures, &Closures)>,
    found: &[Touch],
    m: FeatureId,
    f: FeatureId,
) -> bool {
    let Some((cl_a, cl_b)) = closures else {
        return false;
    };
    let dim = m.dimension() + f.dimension();
    found.iter().any(|q| {
        q.moving.dimension() + q.fixed.dimension() > dim
            && cl_a.of(q.moving).contains(&m)
            && cl_b.of(q.fixed).contains(&f)
    })
}

/// The pair search (step 1), by decreasing pair dimension, into `out` (cleared first).
#[allow(clippy::too_many_arguments)]
fn pair_search(
    bodies: &Bodies,
    tol: f64,
    angle: f64,
    margin: f64,
    na: &mut NearLists,
    nb: &mut NearLists,
    out: &mut Vec<Touch>,
) {
    let &Bodies {
        a,
        boxes_a,
        b,
        boxes_b,
        closures,
    } = bodies;
    out.clear();
    // Features of each body near the other body at all.
    boxes_a.near_into(&boxes_b.all, margin, na);
    boxes_b.near_into(&boxes_a.all, margin, nb);
    let vbox = |boxes: &FeatureBoxes, v: usize| boxes.vertices[v].unwrap_or(Aabb::EMPTY);
    let ebox = |boxes: &FeatureBoxes, e: usize| boxes.edges[e].unwrap_or(Aabb::EMPTY);
    // Then only the moving body's features near one of the environment's near features: a
    // pair passes the box test only then, so the pairs tested are the same, and the loops
    // below run over the few moving features that come near the environment's surface. The
    // faces' boxes first: they contain their edges' and vertices' boxes, so the `any` below
    // usually stops at its first few tests (the answer does not depend on the order).
    nb.boxes.clear();
    nb.boxes.extend(nb.faces.iter().map(|&g| boxes_b.faces[g]));
    nb.boxes.extend(nb.edges.iter().map(|&e| ebox(boxes_b, e)));
    nb.boxes
        .extend(nb.vertices.iter().map(|&v| vbox(boxes_b, v)));
    let near_b = |bx: &Aabb| nb.boxes.iter().any(|c| bx.near(c, margin));
    na.vertices.retain(|&v| near_b(&vbox(boxes_a, v)));
    na.edges.retain(|&e| near_b(&ebox(boxes_a, e)));
    na.faces.retain(|&f| near_b(&boxes_a.faces[f]));
    let nb: &NearLists = nb;
    use DegenerateKind as D;
    use FeatureId::{Edge, Face, Vertex};
    use TouchClass::{Degenerate, Pc};
    // Tests (m, f) when its boxes are near and no pair found so far absorbs it; records it
    // with `class` when `touches` says so.
    let consider = |out: &mut Vec<Touch>,
                    (m, bm): (FeatureId, Aabb),
                    (f, bf): (FeatureId, Aabb),
                    touches: &dyn Fn() -> Option<TouchClass>| {
        if bm.near(&bf, margin)
            && !absorbed(closures, out, m, f)
            && let Some(class) = touches()
        {
            out.push(Touch {
                moving: m,
                fixed: f,
                class,
            });
        }
    };
    // Dimension 4: face-face.
    for &f in &na.faces {
        for &g in &nb.faces {
            consider(
                out,
                (Face(f), boxes_a.faces[f]),
                (Face(g), boxes_b.faces[g]),
                &|| faces_touch(a, f, b, g, tol).then_some(Pc(PcKind::FaceFace)),
            );
        }
    }
    // Dimension 3: edge-face, face-edge.
    for &e in &na.edges {
        let s = a.edge_points(e);
        for &g in &nb.faces {
            consider(
                out,
                (Edge(e), ebox(boxes_a, e)),
                (Face(g), boxes_b.faces[g]),
                &|| {
                    edge_on_face(s, b, g, tol)
                        .is_ok()
                        .then_some(Pc(PcKind::EdgeFace))
                },
            );
        }
    }
    for &e in &nb.edges {
        let s = b.edge_points(e);
        for &f in &na.faces {
            consider(
                out,
                (Face(f), boxes_a.faces[f]),
                (Edge(e), ebox(boxes_b, e)),
                &|| {
                    edge_on_face(s, a, f, tol)
                        .is_ok()
                        .then_some(Pc(PcKind::FaceEdge))
                },
            );
        }
    }
    // Dimension 2: edge-edge (or touching parallel edges), vertex-face, face-vertex.
    for &ea in &na.edges {
        let sa = a.edge_points(ea);
        for &e in &nb.edges {
            let sb = b.edge_points(e);
            consider(
                out,
                (Edge(ea), ebox(boxes_a, ea)),
                (Edge(e), ebox(boxes_b, e)),
                &|| match edge_edge(sa, sb, tol, angle) {
                    Ok(()) => Some(Pc(PcKind::EdgeEdge)),
                    Err(PcFailure::ParallelEdges) if parallel_edges_touch(sa, sb, tol) => {
                        Some(Degenerate(D::ParallelEdges))
                    }
                    Err(_) => None,
                },
            );
        }
    }
    for &v in &na.vertices {
        let p = a.pos[v];
        for &g in &nb.faces {
            consider(
                out,
                (Vertex(v), vbox(boxes_a, v)),
                (Face(g), boxes_b.faces[g]),
                &|| {
                    vertex_on_face(&p, b, g, tol)
                        .is_ok()
                        .then_some(Pc(PcKind::VertexFace))
                },
            );
        }
    }
    for &q in &nb.vertices {
        let p = b.pos[q];
        for &f in &na.faces {
            consider(
                out,
                (Face(f), boxes_a.faces[f]),
                (Vertex(q), vbox(boxes_b, q)),
                &|| {
                    vertex_on_face(&p, a, f, tol)
                        .is_ok()
                        .then_some(Pc(PcKind::FaceVertex))
                },
            );
        }
    }
    // Dimension 1: vertex-edge, edge-vertex.
    for &v in &na.vertices {
        let p = a.pos[v];
        for &e in &nb.edges {
            consider(
                out,
                (Vertex(v), vbox(boxes_a, v)),
                (Edge(e), ebox(boxes_b, e)),
                &|| vertex_on_edge(&p, b.edge_points(e), tol).then_some(Degenerate(D::VertexEdge)),
            );
        }
    }
    for &q in &nb.vertices {
        let p = b.pos[q];
        for &e in &na.edges {
            consider(
                out,
                (Edge(e), ebox(boxes_a, e)),
                (Vertex(q), vbox(boxes_b, q)),
                &|| vertex_on_edge(&p, a.edge_points(e), tol).then_some(Degenerate(D::EdgeVertex)),
            );
        }
    }
    // Dimension 0: vertex-vertex.
    for &v in &na.vertices {
        let p = a.pos[v];
        for &q in &nb.vertices {
            consider(
                out,
                (Vertex(v), vbox(boxes_a, v)),
                (Vertex(q), vbox(boxes_b, q)),
                &|| ((p - b.pos[q]).norm() <= tol).then_some(Degenerate(D::VertexVertex)),
            );
        }
    }
}
