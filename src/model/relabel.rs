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
//! A planar region that one model splits into several faces (joined by *flat* edges) may be
//! split differently in the other: a mesh stores triangles, and its importer merges them
//! back into simple faces of its own choosing (see [`merge`](super::merge)), so the annulus
//! around a through-hole comes back as, say, two faces where the JSON model has four
//! trapezoids. The split is not part of the solid, only of its description, so
//! [`Polyhedron::relabelled_like`] first **re-splits like the reference**: a region of flat-joined
//! faces whose boundary (its non-flat edges, by matched vertices) is exactly the boundary of a
//! reference region, and which uses exactly the reference region's vertices, takes the
//! reference region's faces. A region that differs in anything else keeps its own faces.
//!
//! [`Polyhedron::relabelled_like`] then renumbers a model so that every matched feature takes its
//! reference id, each matched face starts its loop at the reference loop's first vertex and
//! takes the reference face's name. When the two are the same solid (every feature matched,
//! same counts) the result has the reference's ids and names throughout — edges included, as
//! they are numbered from the face loops. Features without a counterpart keep their relative
//! order in the ids left over.

use std::collections::{BTreeMap, BTreeSet, HashMap};

use nalgebra::Point3;

use super::data::PolyhedronData;
use super::error::ModelError;
use super::feature::FeatureId;
use super::polyhedron::Polyhedron;
use super::topology::Convexity;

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

/// The faces of `model` in planar regions: the connected components of faces joined by flat
/// edges, each listed in face order, the regions in the order of their first faces.
fn flat_regions(model: &Polyhedron) -> Vec<Vec<usize>> {
    let n = model.faces().len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut f: usize) -> usize {
        while parent[f] != f {
            parent[f] = parent[parent[f]];
            f = parent[f];
        }
        f
    }
    for e in model.edges() {
        if e.convexity() == Convexity::Flat {
            let [a, b] = e.faces();
            let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
            parent[ra.max(rb)] = ra.min(rb);
        }
    }
    let mut regions: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for f in 0..n {
        let r = root(&mut parent, f);
        regions.entry(r).or_default().push(f);
    }
    regions.into_values().collect()
}

/// A planar region's boundary (its non-flat edges, as vertex pairs) and the vertices its
/// faces use.
type RegionKey = (BTreeSet<[usize; 2]>, BTreeSet<usize>);

/// The [`RegionKey`] of the region `faces` of `model`, vertices through `map` (`None` if a
/// vertex has no image).
fn region_key(
    model: &Polyhedron,
    faces: &[usize],
    map: &dyn Fn(usize) -> Option<usize>,
) -> Option<RegionKey> {
    let mut boundary = BTreeSet::new();
    let mut used = BTreeSet::new();
    for &f in faces {
        for &v in model.faces()[f].vertices() {
            used.insert(map(v)?);
        }
        for &e in model.faces()[f].edges() {
            let edge = &model.edges()[e];
            if edge.convexity() != Convexity::Flat {
                let [a, b] = edge.vertices();
                let (a, b) = (map(a)?, map(b)?);
                boundary.insert([a.min(b), a.max(b)]);
            }
        }
    }
    Some((boundary, used))
}

/// `model`'s data with each planar region that the reference splits differently, on the same
/// boundary and vertices, split like the reference (see the [module docs](self)); `None` when
/// no region changes.
fn resplit_like(
    model: &Polyhedron,
    reference: &Polyhedron,
    vertex: &[Option<usize>],
) -> Option<PolyhedronData> {
    let inverse: HashMap<usize, usize> = vertex
        .iter()
        .enumerate()
        .filter_map(|(i, r)| r.map(|r| (r, i)))
        .collect();
    let reference_regions: HashMap<RegionKey, Vec<usize>> = flat_regions(reference)
        .into_iter()
        .filter_map(|faces| Some((region_key(reference, &faces, &|v| Some(v))?, faces)))
        .collect();
    let face_set = |p: &Polyhedron, faces: &[usize], map: &dyn Fn(usize) -> Option<usize>| {
        faces
            .iter()
            .map(|&f| {
                p.faces()[f]
                    .vertices()
                    .iter()
                    .map(|&v| map(v))
                    .collect::<Option<BTreeSet<usize>>>()
            })
            .collect::<Option<BTreeSet<_>>>()
    };
    let data = model.to_data();
    // Model face → the faces (model vertex ids) its region is replaced with, on its first face.
    let mut replace: HashMap<usize, Vec<Vec<usize>>> = HashMap::new();
    let mut dropped = vec![false; data.faces.len()];
    for faces in flat_regions(model) {
        let to_reference = |v: usize| vertex[v];
        let Some(key) = region_key(model, &faces, &to_reference) else {
            continue;
        };
        let Some(theirs) = reference_regions.get(&key) else {
            continue;
        };
        if face_set(model, &faces, &to_reference) == face_set(reference, theirs, &|v| Some(v)) {
            continue; // split alike already
        }
        let Some(loops) = theirs
            .iter()
            .map(|&f| {
                reference.faces()[f]
                    .vertices()
                    .iter()
                    .map(|v| inverse.get(v).copied())
                    .collect::<Option<Vec<usize>>>()
            })
            .collect::<Option<Vec<_>>>()
        else {
            continue;
        };
        for &f in &faces {
            dropped[f] = true;
        }
        replace.insert(faces[0], loops);
    }
    if replace.is_empty() {
        return None;
    }
    let mut out = data.clone();
    out.faces.clear();
    let mut new_index = vec![None; data.faces.len()];
    for (f, lp) in data.faces.iter().enumerate() {
        if let Some(loops) = replace.remove(&f) {
            out.faces.extend(loops);
        } else if !dropped[f] {
            new_index[f] = Some(out.faces.len());
            out.faces.push(lp.clone());
        }
    }
    out.face_names = data
        .face_names
        .iter()
        .filter_map(|(name, &f)| Some((name.clone(), new_index[f]?)))
        .collect();
    Some(out)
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
        let first = FeatureMatch::between(self, reference, tol);
        let resplit = match resplit_like(self, reference, &first.vertex) {
            Some(data) => Some(Polyhedron::from_data(data, self.options())?),
            None => None,
        };
        let this = resplit.as_ref().unwrap_or(self);
        let m = match &resplit {
            Some(p) => FeatureMatch::between(p, reference, tol),
            None => first,
        };
        let vertex_slot = permutation(this.vertices().len(), &m.vertex);
        let face_slot = permutation(this.faces().len(), &m.face);
        let mut data = this.to_data();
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
