//! Matching the features of two models of one solid by geometry, and renumbering one like the
//! other.
//!
//! Feature ids follow the order of a model's vertices and face loops (see
//! [`Polyhedron`]), so the same solid written by two programs — a JSON model and its STL
//! export, a CAD mesh and the model a task was planned with — numbers its features differently
//! and carries no face names in a mesh. A plan's contact formations name the features of the
//! model it was planned with; the executor recognises contacts on the model it simulates, so
//! the two must agree. [`FeatureMatch::between`] finds which feature of a reference model each
//! feature of a model is:
//!
//! * **vertices** by position: the nearest reference vertex within `tol · size` (the
//!   reference's size), kept only if the two are each other's nearest;
//! * **faces** by their vertices (the matched vertex set of the face loop equals a reference
//!   face's), else by plane (unit normals within 1e-6, offsets within the tolerance) when
//!   exactly one reference face lies in that plane;
//! * **edges** by their two matched end vertices.
//!
//! [`Polyhedron::relabelled_like`] renumbers a model so that every matched feature takes its
//! reference id, each matched face starts its loop at the reference loop's first vertex and
//! takes the reference face's name. When the two are the same solid (every feature matched,
//! same counts) the result has the reference's ids and names throughout — edges included, as
//! they are numbered from the face loops. Features without a counterpart keep their relative
//! order in the ids left over.

use std::collections::{BTreeMap, HashMap};

use nalgebra::Point3;

use super::error::ModelError;
use super::feature::FeatureId;
use super::polyhedron::Polyhedron;

/// Unit normals of one plane differ by less than this (Euclidean).
const SAME_NORMAL: f64 = 1e-6;

/// Which reference feature each feature of a model is (see the [module docs](self)).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FeatureMatch {
    /// Model vertex `i` → reference vertex.
    pub vertex: Vec<Option<usize>>,
    /// Model edge `i` → reference edge.
    pub edge: Vec<Option<usize>>,
    /// Model face `i` → reference face.
    pub face: Vec<Option<usize>>,
    /// Whether the reference has exactly as many vertices, edges and faces.
    same_counts: bool,
}

impl FeatureMatch {
    /// Matches the features of `model` to those of `reference` by geometry, positions within
    /// `tol` times the reference's size (1e-6 suits an `f32` mesh of the same solid).
    pub fn between(model: &Polyhedron, reference: &Polyhedron, tol: f64) -> Self {
        let tol = tol * reference.size();
        let vertex = match_vertices(model, reference, tol);
        let face = match_faces(model, reference, &vertex, tol);
        let edge = model
            .edges()
            .iter()
            .map(|e| {
                let [a, b] = e.vertices();
                reference.edge_between(vertex[a]?, vertex[b]?)
            })
            .collect();
        let same_counts = model.vertices().len() == reference.vertices().len()
            && model.edges().len() == reference.edges().len()
            && model.faces().len() == reference.faces().len();
        FeatureMatch {
            vertex,
            edge,
            face,
            same_counts,
        }
    }

    /// The reference feature of a model feature, if it has one.
    pub fn map(&self, id: FeatureId) -> Option<FeatureId> {
        let slot = match id {
            FeatureId::Vertex(i) => self.vertex.get(i).map(|v| v.map(FeatureId::Vertex)),
            FeatureId::Edge(i) => self.edge.get(i).map(|e| e.map(FeatureId::Edge)),
            FeatureId::Face(i) => self.face.get(i).map(|f| f.map(FeatureId::Face)),
        };
        slot.flatten()
    }

    /// Whether every feature of the model has a counterpart and the counts agree: the two are
    /// the same solid, feature for feature.
    pub fn is_complete(&self) -> bool {
        self.same_counts
            && self.vertex.iter().all(Option::is_some)
            && self.edge.iter().all(Option::is_some)
            && self.face.iter().all(Option::is_some)
    }

    /// Matched features (faces, edges, vertices) out of the model's.
    pub fn matched(&self) -> ([usize; 3], [usize; 3]) {
        let count = |v: &[Option<usize>]| v.iter().filter(|x| x.is_some()).count();
        (
            [count(&self.face), count(&self.edge), count(&self.vertex)],
            [self.face.len(), self.edge.len(), self.vertex.len()],
        )
    }

    /// Whether the map is the identity (each matched feature has the same id) and complete.
    pub fn is_identity(&self) -> bool {
        let same = |v: &[Option<usize>]| v.iter().enumerate().all(|(i, x)| *x == Some(i));
        self.is_complete() && same(&self.vertex) && same(&self.edge) && same(&self.face)
    }
}

/// Points sorted by x, with their ids.
fn sorted_by_x(model: &Polyhedron) -> Vec<(f64, usize)> {
    let mut by_x: Vec<(f64, usize)> = (0..model.vertices().len())
        .map(|j| (model.position(j).x, j))
        .collect();
    by_x.sort_by(|a, b| a.0.total_cmp(&b.0));
    by_x
}

/// The vertex of `model` (its vertices `by_x`, [`sorted_by_x`]) nearest to `p`, within `tol`.
fn nearest(p: &Point3<f64>, model: &Polyhedron, by_x: &[(f64, usize)], tol: f64) -> Option<usize> {
    let lo = by_x.partition_point(|(x, _)| *x < p.x - tol);
    by_x[lo..]
        .iter()
        .take_while(|(x, _)| *x <= p.x + tol)
        .map(|&(_, j)| (nalgebra::distance(p, &model.position(j)), j))
        .filter(|(d, _)| *d <= tol)
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, j)| j)
}

/// Mutual nearest vertices within `tol` (absolute).
fn match_vertices(model: &Polyhedron, reference: &Polyhedron, tol: f64) -> Vec<Option<usize>> {
    let (ref_x, model_x) = (sorted_by_x(reference), sorted_by_x(model));
    (0..model.vertices().len())
        .map(|i| {
            let j = nearest(&model.position(i), reference, &ref_x, tol)?;
            (nearest(&reference.position(j), model, &model_x, tol) == Some(i)).then_some(j)
        })
        .collect()
}

fn match_faces(
    model: &Polyhedron,
    reference: &Polyhedron,
    vertex: &[Option<usize>],
    tol: f64,
) -> Vec<Option<usize>> {
    let key = |vs: &mut Vec<usize>| {
        vs.sort_unstable();
        vs.clone()
    };
    let by_vertices: HashMap<Vec<usize>, usize> = reference
        .faces()
        .iter()
        .enumerate()
        .map(|(f, face)| (key(&mut face.vertices().to_vec()), f))
        .collect();
    let mut taken = vec![false; reference.faces().len()];
    let mut out: Vec<Option<usize>> = model
        .faces()
        .iter()
        .map(|face| {
            let mut mapped: Vec<usize> = face
                .vertices()
                .iter()
                .map(|&v| vertex[v])
                .collect::<Option<_>>()?;
            let f = *by_vertices.get(&key(&mut mapped))?;
            taken[f] = true;
            Some(f)
        })
        .collect();
    for (g, face) in model.faces().iter().enumerate() {
        if out[g].is_some() {
            continue;
        }
        let n = face.normal();
        let same_plane: Vec<usize> = reference
            .faces()
            .iter()
            .enumerate()
            .filter(|(_, r)| {
                (r.normal().into_inner() - n.into_inner()).norm() < SAME_NORMAL
                    && (r.offset() - face.offset()).abs() <= tol
            })
            .map(|(f, _)| f)
            .collect();
        if let [f] = same_plane[..]
            && !taken[f]
        {
            taken[f] = true;
            out[g] = Some(f);
        }
    }
    out
}

/// A permutation of `0..n` that sends `i` to `wanted[i]` where that slot is free (first come,
/// first served) and the rest, in order, to the slots left.
fn permutation(n: usize, wanted: &[Option<usize>]) -> Vec<usize> {
    let mut slot = vec![usize::MAX; n];
    let mut used = vec![false; n];
    for (i, w) in wanted.iter().enumerate() {
        if let Some(w) = *w
            && w < n
            && !used[w]
        {
            slot[i] = w;
            used[w] = true;
        }
    }
    let mut free = (0..n).filter(|&s| !used[s]);
    for s in &mut slot {
        if *s == usize::MAX {
            *s = free.next().unwrap_or(0);
        }
    }
    slot
}

impl Polyhedron {
    /// This model renumbered like `reference` (see [`relabel`](self)): each feature matched
    /// by geometry (positions within `tol` times the reference's size) takes its reference id,
    /// a matched face also its name. Returns the renumbered model and the match of *its*
    /// features to the reference's ([`FeatureMatch::is_identity`] when the two are the same
    /// solid). Validated again with this model's options.
    pub fn relabelled_like(
        &self,
        reference: &Polyhedron,
        tol: f64,
    ) -> Result<(Polyhedron, FeatureMatch), ModelError> {
        let m = FeatureMatch::between(self, reference, tol);
        let vertex_slot = permutation(self.vertices().len(), &m.vertex);
        let face_slot = permutation(self.faces().len(), &m.face);
        let mut data = self.to_data();
        let mut vertices = data.vertices.clone();
        for (i, &s) in vertex_slot.iter().enumerate() {
            vertices[s] = data.vertices[i];
        }
        let mut faces = vec![Vec::new(); data.faces.len()];
        for (g, &s) in face_slot.iter().enumerate() {
            let mut lp: Vec<usize> = data.faces[g].iter().map(|&v| vertex_slot[v]).collect();
            if let Some(f) = m.face[g]
                && let Some(&first) = reference.faces()[f].vertices().first()
                && let Some(at) = lp.iter().position(|&v| v == first)
            {
                lp.rotate_left(at);
            }
            faces[s] = lp;
        }
        let mut names = BTreeMap::new();
        for (g, &s) in face_slot.iter().enumerate() {
            if let Some(name) = m.face[g].and_then(|f| reference.faces()[f].name()) {
                names.insert(name.to_owned(), s);
            }
        }
        for (name, &g) in &data.face_names {
            if m.face[g].is_none() && !names.contains_key(name) {
                names.insert(name.clone(), face_slot[g]);
            }
        }
        data.vertices = vertices;
        data.faces = faces;
        data.face_names = names;
        let relabelled = Polyhedron::from_data(data, self.options())?;
        let m = FeatureMatch::between(&relabelled, reference, tol);
        Ok((relabelled, m))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::PolyhedronData;

    fn cube() -> Polyhedron {
        Polyhedron::from_json_str(include_str!("../../fixtures/models/cube_0.25.json")).unwrap()
    }

    /// The cube with its vertices in reverse order, its faces rotated and each loop started
    /// elsewhere, and no names.
    fn shuffled(model: &Polyhedron) -> Polyhedron {
        let data = model.to_data();
        let n = data.vertices.len();
        let vertices = data.vertices.iter().rev().copied().collect();
        let mut faces: Vec<Vec<usize>> = data
            .faces
            .iter()
            .map(|lp| {
                let mut lp: Vec<usize> = lp.iter().map(|&v| n - 1 - v).collect();
                lp.rotate_left(1);
                lp
            })
            .collect();
        faces.rotate_left(2);
        Polyhedron::new(PolyhedronData {
            vertices,
            faces,
            face_names: Default::default(),
        })
        .unwrap()
    }

    /// A renumbered, unnamed copy of the cube comes back with the cube's ids, loops and names.
    #[test]
    fn a_renumbered_copy_takes_the_reference_ids_and_names() {
        let cube = cube();
        let copy = shuffled(&cube);
        let before = FeatureMatch::between(&copy, &cube, 1e-6);
        assert!(before.is_complete() && !before.is_identity());
        let (back, m) = copy.relabelled_like(&cube, 1e-6).unwrap();
        assert!(m.is_identity(), "{m:?}");
        assert_eq!(back.to_data(), cube.to_data());
        assert_eq!(
            back.feature_label(FeatureId::Face(0)),
            cube.feature_label(FeatureId::Face(0))
        );
    }

    /// A different solid (the cube moved by 1 cm along each axis) matches nothing and keeps its own numbering.
    #[test]
    fn a_different_solid_is_not_matched() {
        let cube = cube();
        let mut data = cube.to_data();
        for v in &mut data.vertices {
            *v = v.map(|c| c + 0.01);
        }
        let moved = Polyhedron::new(data).unwrap();
        let m = FeatureMatch::between(&moved, &cube, 1e-6);
        assert_eq!(m.matched().0, [0, 0, 0]);
        let (same, _) = moved.relabelled_like(&cube, 1e-6).unwrap();
        assert_eq!(same.to_data().vertices, moved.to_data().vertices);
    }
}
