//! The boundary representation: [`Face`], [`Edge`], [`Vertex`] and the [`Convexity`] of an edge.
//!
//! A polyhedron's surface is a closed, oriented 2-manifold made of planar faces. Each face is a
//! loop of vertices listed counter-clockwise seen from outside; an *edge* is an unordered pair
//! of vertices that are consecutive in some face loop, and in a valid model exactly two faces
//! share it, traversing it in opposite directions. This module holds those elements and the
//! rules that number them:
//!
//! * faces `F0, F1, …` in input order;
//! * edges `E0, E1, …` in order of first appearance when walking the face loops in face order
//!   (face 0's edges from its first vertex on, then face 1's new edges, …). An edge's
//!   [`vertices`](Edge::vertices) are in the direction of that first traversal, and its first
//!   face is the face that made that traversal: `faces()[0]` traverses `vertices()[0] → [1]`,
//!   `faces()[1]` the other way;
//! * vertices `V0, V1, …` in input order.
//!
//! The dihedral [`Convexity`] of an edge follows from its faces' outward normals `n₀, n₁` and
//! its direction `d` (as traversed by its first face): `(n₀ × n₁)·d > 0` is convex (a ridge,
//! material angle < π), `< 0` concave (a valley, > π), and parallel normals make a flat edge
//! (two coplanar faces, such as the pieces of a face with a hole).

use nalgebra::{Point3, Unit, Vector3};

/// Whether the solid is locally convex at an edge.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "snake_case")]
pub enum Convexity {
    /// A ridge: the material angle is below π.
    Convex,
    /// A valley (re-entrant edge): the material angle is above π.
    Concave,
    /// The two faces are coplanar: the material angle is π.
    Flat,
}

/// A planar face: a simple polygon with its plane.
#[derive(Debug, Clone, PartialEq)]
pub struct Face {
    pub(crate) vertices: Vec<usize>,
    pub(crate) edges: Vec<usize>,
    pub(crate) normal: Unit<Vector3<f64>>,
    pub(crate) offset: f64,
    pub(crate) area: f64,
    pub(crate) centroid: Point3<f64>,
    pub(crate) name: Option<String>,
}

impl Face {
    /// The boundary loop, counter-clockwise seen from outside (along [`normal`](Self::normal)).
    pub fn vertices(&self) -> &[usize] {
        &self.vertices
    }

    /// The boundary edges in loop order: `edges()[i]` joins `vertices()[i]` and
    /// `vertices()[i + 1]` (cyclically).
    pub fn edges(&self) -> &[usize] {
        &self.edges
    }

    /// The outward unit normal `n`.
    pub fn normal(&self) -> Unit<Vector3<f64>> {
        self.normal
    }

    /// The plane offset `d`: the face's plane is `n·x = d`.
    pub fn offset(&self) -> f64 {
        self.offset
    }

    /// Signed distance `n·p − d` of a point from the face's plane (positive outside).
    pub fn signed_distance(&self, p: &Point3<f64>) -> f64 {
        self.normal.dot(&p.coords) - self.offset
    }

    /// Area (m²).
    pub fn area(&self) -> f64 {
        self.area
    }

    /// Area centroid.
    pub fn centroid(&self) -> Point3<f64> {
        self.centroid
    }

    /// The face's human name, if the model gave it one.
    pub fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }
}

/// An edge: two end vertices shared by exactly two faces.
#[derive(Debug, Clone, PartialEq)]
pub struct Edge {
    pub(crate) vertices: [usize; 2],
    pub(crate) faces: [usize; 2],
    pub(crate) convexity: Convexity,
    pub(crate) dihedral_angle: f64,
}

impl Edge {
    /// End vertices, in the direction the first face traverses the edge.
    pub fn vertices(&self) -> [usize; 2] {
        self.vertices
    }

    /// The two adjacent faces: `faces()[0]` traverses `vertices()[0] → vertices()[1]`,
    /// `faces()[1]` the reverse.
    pub fn faces(&self) -> [usize; 2] {
        self.faces
    }

    /// Convex, concave or flat.
    pub fn convexity(&self) -> Convexity {
        self.convexity
    }

    /// The material (interior) dihedral angle in `(0, 2π)`: π/2 at a cube's edge, 3π/2 at an
    /// L-block's inner corner, π at a flat edge.
    pub fn dihedral_angle(&self) -> f64 {
        self.dihedral_angle
    }

    /// The face across this edge from `face`, or `None` if `face` is not adjacent to it.
    pub fn other_face(&self, face: usize) -> Option<usize> {
        match self.faces {
            [a, b] if a == face => Some(b),
            [a, b] if b == face => Some(a),
            _ => None,
        }
    }

    /// The other end vertex, or `None` if `vertex` is not an end of this edge.
    pub fn other_vertex(&self, vertex: usize) -> Option<usize> {
        match self.vertices {
            [a, b] if a == vertex => Some(b),
            [a, b] if b == vertex => Some(a),
            _ => None,
        }
    }
}

/// A vertex with the edges and faces that meet at it.
#[derive(Debug, Clone, PartialEq)]
pub struct Vertex {
    pub(crate) position: Point3<f64>,
    pub(crate) edges: Vec<usize>,
    pub(crate) faces: Vec<usize>,
}

impl Vertex {
    /// Position in the body frame.
    pub fn position(&self) -> Point3<f64> {
        self.position
    }

    /// Incident edges, ascending.
    pub fn edges(&self) -> &[usize] {
        &self.edges
    }

    /// Incident faces, ascending.
    pub fn faces(&self) -> &[usize] {
        &self.faces
    }
}

/// One traversal of an edge by a face.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct EdgeUse {
    pub face: usize,
    /// Same direction as the edge's first traversal.
    pub forward: bool,
}

/// Edges numbered by first appearance, with every traversal of each.
pub(crate) struct EdgeTable {
    /// End vertices in first-traversal direction.
    pub vertices: Vec<[usize; 2]>,
    /// All traversals, in face order.
    pub uses: Vec<Vec<EdgeUse>>,
    /// Per face, per loop position, the edge id.
    pub face_edges: Vec<Vec<usize>>,
}

/// Numbers the edges of the face loops (see the module docs for the rule).
pub(crate) fn number_edges(faces: &[Vec<usize>]) -> EdgeTable {
    let mut index = std::collections::HashMap::new();
    let mut table = EdgeTable {
        vertices: Vec::new(),
        uses: Vec::new(),
        face_edges: Vec::with_capacity(faces.len()),
    };
    for (f, lp) in faces.iter().enumerate() {
        let mut fe = Vec::with_capacity(lp.len());
        for i in 0..lp.len() {
            let (a, b) = (lp[i], lp[(i + 1) % lp.len()]);
            let key = (a.min(b), a.max(b));
            let e = *index.entry(key).or_insert_with(|| {
                table.vertices.push([a, b]);
                table.uses.push(Vec::new());
                table.vertices.len() - 1
            });
            let forward = table.vertices[e][0] == a;
            table.uses[e].push(EdgeUse { face: f, forward });
            fe.push(e);
        }
        table.face_edges.push(fe);
    }
    table
}

/// Classifies an edge with first-face normal `n0`, second-face normal `n1` and direction `d`
/// (first traversal); returns the convexity and the material dihedral angle.
pub(crate) fn classify(
    n0: &Vector3<f64>,
    n1: &Vector3<f64>,
    d: &Unit<Vector3<f64>>,
    flat_angle: f64,
) -> (Convexity, f64) {
    let cross = n0.cross(n1);
    let s = cross.dot(d);
    let c = n0.dot(n1);
    let angle = std::f64::consts::PI - s.atan2(c);
    let convexity = if cross.norm() <= flat_angle && c > 0.0 {
        Convexity::Flat
    } else if s > 0.0 {
        Convexity::Convex
    } else {
        Convexity::Concave
    };
    (convexity, angle)
}
