//! [`Polyhedron`]: a validated solid with its faces, edges, vertices and queries on them.

use std::collections::{BTreeMap, HashMap};

use nalgebra::{Point3, Unit, Vector3};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::data::PolyhedronData;
use super::error::ModelError;
use super::feature::FeatureId;
use super::geometry::{self, Aabb};
use super::limits::ModelOptions;
use super::topology::{self, Convexity, Edge, Face, Vertex};
use super::validate;
use crate::se3::Pose;

/// A closed, outward-oriented polyhedral solid (one or more disjoint shells) with its boundary
/// representation. Only [`Polyhedron::from_data`] and the loaders make one, so every
/// `Polyhedron` has passed every check in [`validate`].
///
/// Feature numbering (deterministic, see [`topology`]): faces in input order,
/// edges in order of first appearance walking the faces, vertices in input order.
#[derive(Debug, Clone, PartialEq)]
pub struct Polyhedron {
    vertices: Vec<Vertex>,
    edges: Vec<Edge>,
    faces: Vec<Face>,
    names: BTreeMap<String, usize>,
    shells: Vec<Vec<usize>>,
    volume: f64,
    centroid: Point3<f64>,
    aabb: Aabb,
    size: f64,
    options: ModelOptions,
}

impl Polyhedron {
    /// Validates `data` with default [`ModelOptions`] and builds the polyhedron.
    pub fn new(data: PolyhedronData) -> Result<Polyhedron, ModelError> {
        Self::from_data(data, &ModelOptions::default())
    }

    /// Validates `data` (see [`validate`] for the checks, in order) and builds
    /// the polyhedron: face planes, edges with their faces and convexity, vertex incidences,
    /// shells, volume and centroid.
    pub fn from_data(
        data: PolyhedronData,
        options: &ModelOptions,
    ) -> Result<Polyhedron, ModelError> {
        let tol = &options.tolerances;
        let points = validate::check_input(&data, &options.limits)?;
        let names = validate::check_names(&data)?;
        let aabb = Aabb::of_points(&points);
        let size = aabb.diagonal();
        let geoms = validate::face_geometry(&points, &data.faces, size, tol)?;
        let table = topology::number_edges(&data.faces);
        validate::check_edge_topology(&table)?;
        validate::check_vertex_fans(&data.faces, &table, points.len())?;
        validate::check_folds(&table, &geoms, tol)?;
        let shells = validate::shells(&table, data.faces.len());
        let (volume, centroid) = validate::check_shells(&points, &data.faces, &shells, size, tol)?;

        let edges: Vec<Edge> = table
            .vertices
            .iter()
            .zip(&table.uses)
            .map(|(&[a, b], uses)| {
                let faces = [uses[0].face, uses[1].face];
                let d = Unit::new_normalize(points[b] - points[a]);
                let (convexity, dihedral_angle) = topology::classify(
                    &geoms[faces[0]].normal,
                    &geoms[faces[1]].normal,
                    &d,
                    tol.flat_angle,
                );
                Edge {
                    vertices: [a, b],
                    faces,
                    convexity,
                    dihedral_angle,
                }
            })
            .collect();
        let mut vertices: Vec<Vertex> = points
            .iter()
            .map(|&position| Vertex {
                position,
                edges: Vec::new(),
                faces: Vec::new(),
            })
            .collect();
        for (e, edge) in edges.iter().enumerate() {
            for v in edge.vertices {
                vertices[v].edges.push(e);
            }
        }
        for (f, lp) in data.faces.iter().enumerate() {
            for &v in lp {
                vertices[v].faces.push(f);
            }
        }
        for v in &mut vertices {
            v.edges.sort_unstable();
        }
        let faces: Vec<Face> = data
            .faces
            .into_iter()
            .zip(table.face_edges)
            .zip(geoms)
            .zip(names)
            .map(|(((vertices, edges), g), name)| Face {
                vertices,
                edges,
                normal: g.normal,
                offset: g.offset,
                area: g.area,
                centroid: g.centroid,
                name,
            })
            .collect();
        Ok(Polyhedron {
            vertices,
            edges,
            faces,
            names: data.face_names,
            shells,
            volume,
            centroid,
            aabb,
            size,
            options: *options,
        })
    }

    /// Parses and validates a model in the JSON form of [`PolyhedronData`], default options.
    pub fn from_json_str(json: &str) -> Result<Polyhedron, ModelError> {
        Self::from_json_str_with(json, &ModelOptions::default())
    }

    /// Parses and validates a model in the JSON form of [`PolyhedronData`].
    pub fn from_json_str_with(
        json: &str,
        options: &ModelOptions,
    ) -> Result<Polyhedron, ModelError> {
        if json.len() > options.limits.max_input_bytes {
            return Err(ModelError::InputTooLarge {
                bytes: json.len(),
                max: options.limits.max_input_bytes,
            });
        }
        let data: PolyhedronData = serde_json::from_str(json).map_err(|e| ModelError::Parse {
            format: "JSON",
            line: Some(e.line()),
            message: e.to_string(),
        })?;
        Self::from_data(data, options)
    }

    /// The plain form (vertices, face loops, names), which [`Polyhedron::from_data`] accepts
    /// back.
    pub fn to_data(&self) -> PolyhedronData {
        PolyhedronData {
            vertices: self
                .vertices
                .iter()
                .map(|v| v.position.coords.into())
                .collect(),
            faces: self.faces.iter().map(|f| f.vertices.clone()).collect(),
            face_names: self.names.clone(),
        }
    }

    /// The model moved rigidly by `pose` (vertices `p ↦ pose · p`); same topology and ids.
    pub fn transformed(&self, pose: &Pose) -> Result<Polyhedron, ModelError> {
        let mut data = self.to_data();
        for v in &mut data.vertices {
            let p = pose * Point3::from(*v);
            *v = p.coords.into();
        }
        Self::from_data(data, &self.options)
    }

    /// The options the model was validated with.
    pub fn options(&self) -> &ModelOptions {
        &self.options
    }

    /// All vertices, indexed by vertex id.
    pub fn vertices(&self) -> &[Vertex] {
        &self.vertices
    }

    /// All edges, indexed by edge id.
    pub fn edges(&self) -> &[Edge] {
        &self.edges
    }

    /// All faces, indexed by face id.
    pub fn faces(&self) -> &[Face] {
        &self.faces
    }

    /// Position of vertex `v`. Panics if `v` is out of range, like slice indexing.
    pub fn position(&self, v: usize) -> Point3<f64> {
        self.vertices[v].position
    }

    /// The corner points of face `f` in loop order. Panics if `f` is out of range.
    pub fn face_points(&self, f: usize) -> Vec<Point3<f64>> {
        self.faces[f]
            .vertices
            .iter()
            .map(|&v| self.position(v))
            .collect()
    }

    /// The end points of edge `e`, in its direction. Panics if `e` is out of range.
    pub fn edge_points(&self, e: usize) -> [Point3<f64>; 2] {
        let [a, b] = self.edges[e].vertices;
        [self.position(a), self.position(b)]
    }

    /// The unit direction of edge `e` (from its first to its second vertex).
    pub fn edge_direction(&self, e: usize) -> Unit<Vector3<f64>> {
        let [a, b] = self.edge_points(e);
        Unit::new_normalize(b - a)
    }

    /// Length of edge `e`.
    pub fn edge_length(&self, e: usize) -> f64 {
        let [a, b] = self.edge_points(e);
        (b - a).norm()
    }

    /// The faces across each edge of face `f`, in loop order.
    pub fn face_neighbours(&self, f: usize) -> Vec<usize> {
        self.faces[f]
            .edges
            .iter()
            .filter_map(|&e| self.edges[e].other_face(f))
            .collect()
    }

    /// The edge joining vertices `a` and `b`, if any.
    pub fn edge_between(&self, a: usize, b: usize) -> Option<usize> {
        let v = self.vertices.get(a)?;
        v.edges
            .iter()
            .copied()
            .find(|&e| self.edges[e].other_vertex(a) == Some(b))
    }

    /// The edge shared by faces `f` and `g`, if any (the first, should they share several).
    pub fn edge_between_faces(&self, f: usize, g: usize) -> Option<usize> {
        self.faces
            .get(f)?
            .edges
            .iter()
            .copied()
            .find(|&e| self.edges[e].other_face(f) == Some(g))
    }

    /// Face `f` split into triangles (vertex ids, counter-clockwise seen from outside), by ear
    /// clipping. Panics if `f` is out of range.
    pub fn face_triangles(&self, f: usize) -> Vec<[usize; 3]> {
        let face = &self.faces[f];
        geometry::triangulate_polygon(&self.face_points(f), &face.normal)
            .into_iter()
            .map(|t| t.map(|k| face.vertices[k]))
            .collect()
    }

    /// The whole surface as triangles (vertex ids, outward), face by face — e.g. for a
    /// tri-mesh collision shape.
    pub fn triangles(&self) -> Vec<[usize; 3]> {
        (0..self.faces.len())
            .flat_map(|f| self.face_triangles(f))
            .collect()
    }

    /// Number of edges of each convexity.
    pub fn count_edges(&self, convexity: Convexity) -> usize {
        self.edges
            .iter()
            .filter(|e| e.convexity == convexity)
            .count()
    }

    /// Whether the solid is convex: a single shell without concave edges.
    pub fn is_convex(&self) -> bool {
        self.shells.len() == 1 && self.count_edges(Convexity::Concave) == 0
    }

    /// The connected components of the surface (closed shells) as ascending face lists,
    /// ordered by first face. An environment of several disjoint blocks has several.
    pub fn shells(&self) -> &[Vec<usize>] {
        &self.shells
    }

    /// Enclosed volume (m³).
    pub fn volume(&self) -> f64 {
        self.volume
    }

    /// Centroid of the enclosed volume (uniform density).
    pub fn centroid(&self) -> Point3<f64> {
        self.centroid
    }

    /// Axis-aligned bounding box in the body frame.
    pub fn bounding_box(&self) -> Aabb {
        self.aabb
    }

    /// Characteristic size: the diagonal of the bounding box (m). Tolerances scale with it.
    pub fn size(&self) -> f64 {
        self.size
    }

    /// Face names and their face ids.
    pub fn face_names(&self) -> &BTreeMap<String, usize> {
        &self.names
    }

    /// The face called `name`, if any.
    pub fn face_by_name(&self, name: &str) -> Option<usize> {
        self.names.get(name).copied()
    }

    /// Whether `id` names an existing feature of this polyhedron.
    pub fn contains(&self, id: FeatureId) -> bool {
        match id {
            FeatureId::Face(i) => i < self.faces.len(),
            FeatureId::Edge(i) => i < self.edges.len(),
            FeatureId::Vertex(i) => i < self.vertices.len(),
        }
    }

    /// Resolves a feature id (`"F3"`, `"E7"`, `"V0"`), a face name (`"floor"`), or features
    /// named by the faces that meet there — `"bottom/side_px"` for the edge between two faces,
    /// `"bottom/side_px/side_py"` for the vertex common to three or more — to a [`FeatureId`]
    /// of this polyhedron; an unknown name or an out-of-range id is a
    /// [`ModelError::UnknownFeature`] that lists what exists.
    pub fn feature(&self, query: &str) -> Result<FeatureId, ModelError> {
        if query.contains('/') {
            return self.feature_between_faces(query);
        }
        if let Some(f) = self.face_by_name(query) {
            return Ok(FeatureId::Face(f));
        }
        match query.parse::<FeatureId>() {
            Ok(id) if self.contains(id) => Ok(id),
            Ok(id) => Err(ModelError::UnknownFeature {
                query: query.to_string(),
                reason: format!(
                    "{id} is out of range; this model has {} faces, {} edges and {} vertices",
                    self.faces.len(),
                    self.edges.len(),
                    self.vertices.len()
                ),
            }),
            Err(_) => Err(ModelError::UnknownFeature {
                query: query.to_string(),
                reason: if self.names.is_empty() {
                    "not a feature id (F<n>, E<n>, V<n>) and this model has no face names".into()
                } else {
                    format!(
                        "not a feature id (F<n>, E<n>, V<n>) nor a face name; face names are {}",
                        self.names
                            .keys()
                            .map(|k| format!("{k:?}"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                },
            }),
        }
    }

    /// `"a/b"` (the edge between faces a and b) or `"a/b/c…"` (the vertex common to all the
    /// faces) for [`feature`](Self::feature).
    fn feature_between_faces(&self, query: &str) -> Result<FeatureId, ModelError> {
        let unknown = |reason: String| ModelError::UnknownFeature {
            query: query.to_string(),
            reason,
        };
        let mut faces = Vec::new();
        for part in query.split('/') {
            match self.feature(part.trim())? {
                FeatureId::Face(f) => faces.push(f),
                other => {
                    return Err(unknown(format!(
                        "{part:?} is {other}, not a face; name an edge by its two faces and a \
                         vertex by three or more"
                    )));
                }
            }
        }
        match faces.len() {
            2 => self
                .edge_between_faces(faces[0], faces[1])
                .map(FeatureId::Edge)
                .ok_or_else(|| unknown("those two faces do not share an edge".into())),
            n if n >= 3 => {
                let common: Vec<usize> = self.faces[faces[0]]
                    .vertices()
                    .iter()
                    .copied()
                    .filter(|v| {
                        faces[1..]
                            .iter()
                            .all(|&f| self.faces[f].vertices().contains(v))
                    })
                    .collect();
                match common.as_slice() {
                    [v] => Ok(FeatureId::Vertex(*v)),
                    [] => Err(unknown("those faces have no common vertex".into())),
                    _ => Err(unknown("those faces share more than one vertex".into())),
                }
            }
            _ => Err(unknown("name at least two faces".into())),
        }
    }

    /// A feature's display name: the face name if it has one; for an edge whose two faces are
    /// named, `"a/b"`; for a vertex all of whose faces are named, `"a/b/c…"`; else its id
    /// (`"floor"`, `"bottom/side_px"`, `"E3"`). Every label resolves back through
    /// [`feature`](Self::feature).
    pub fn feature_label(&self, id: FeatureId) -> String {
        let name = |f: usize| self.faces.get(f).and_then(|face| face.name.clone());
        let joined = |faces: &[usize]| -> Option<String> {
            let names: Option<Vec<String>> = faces.iter().map(|&f| name(f)).collect();
            names.map(|n| n.join("/"))
        };
        let label = match id {
            FeatureId::Face(f) => name(f),
            FeatureId::Edge(e) => self.edges.get(e).and_then(|edge| joined(&edge.faces())),
            FeatureId::Vertex(v) => self
                .vertices
                .get(v)
                .filter(|vertex| vertex.faces().len() >= 3)
                .and_then(|vertex| joined(vertex.faces())),
        };
        match label {
            Some(l) if self.feature(&l) == Ok(id) => l,
            _ => id.to_string(),
        }
    }

    /// Every feature: faces, then edges, then vertices, each ascending.
    pub fn features(&self) -> impl Iterator<Item = FeatureId> + '_ {
        (0..self.faces.len())
            .map(FeatureId::Face)
            .chain((0..self.edges.len()).map(FeatureId::Edge))
            .chain((0..self.vertices.len()).map(FeatureId::Vertex))
    }

    /// The boundary of a feature: a face's edges (loop order) then its vertices (loop order);
    /// an edge's two vertices; nothing for a vertex. Empty for an id not in the model.
    pub fn boundary(&self, id: FeatureId) -> Vec<FeatureId> {
        use FeatureId::{Edge, Face, Vertex};
        match id {
            Face(f) => self.faces.get(f).map_or_else(Vec::new, |face| {
                ids(&face.edges, Edge, &face.vertices, Vertex)
            }),
            Edge(e) => self
                .edges
                .get(e)
                .map_or_else(Vec::new, |edge| ids(&edge.vertices, Vertex, &[], Vertex)),
            Vertex(_) => Vec::new(),
        }
    }

    /// The features whose boundary contains this one: a vertex's edges then faces; an edge's two
    /// faces; nothing for a face. Empty for an id not in the model.
    pub fn coboundary(&self, id: FeatureId) -> Vec<FeatureId> {
        use FeatureId::{Edge, Face, Vertex};
        match id {
            Vertex(v) => self
                .vertices
                .get(v)
                .map_or_else(Vec::new, |vx| ids(&vx.edges, Edge, &vx.faces, Face)),
            Edge(e) => self
                .edges
                .get(e)
                .map_or_else(Vec::new, |edge| ids(&edge.faces, Face, &[], Face)),
            Face(_) => Vec::new(),
        }
    }

    /// Whether one feature lies on the boundary of the other (a face and its edge or vertex, an
    /// edge and its end vertex).
    pub fn incident(&self, a: FeatureId, b: FeatureId) -> bool {
        self.boundary(a).contains(&b) || self.boundary(b).contains(&a)
    }

    /// A map from each vertex pair `(min, max)` to its edge id.
    pub fn edge_index(&self) -> HashMap<(usize, usize), usize> {
        self.edges
            .iter()
            .enumerate()
            .map(|(e, edge)| {
                let [a, b] = edge.vertices;
                ((a.min(b), a.max(b)), e)
            })
            .collect()
    }
}

impl Serialize for Polyhedron {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.to_data().serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for Polyhedron {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let data = PolyhedronData::deserialize(deserializer)?;
        Polyhedron::new(data).map_err(serde::de::Error::custom)
    }
}

/// The ids of `first` (as `a`) followed by those of `second` (as `b`).
fn ids(
    first: &[usize],
    a: fn(usize) -> FeatureId,
    second: &[usize],
    b: fn(usize) -> FeatureId,
) -> Vec<FeatureId> {
    first
        .iter()
        .map(|&i| a(i))
        .chain(second.iter().map(|&i| b(i)))
        .collect()
}
