//! The checks that turn a [`PolyhedronData`] into a trustworthy solid, in the order they run.
//!
//! 1. **Input**: at least one face; vertex/face counts within [`ModelLimits`]; finite, bounded
//!    coordinates; every face has ≥ 3 vertices, indices in range, no vertex twice; every vertex
//!    used.
//! 2. **Names**: each name refers to an existing face, is not empty, does not parse as a
//!    [`FeatureId`], and no face has two names.
//! 3. **Faces**: each face has a well-defined plane (not degenerate/collinear), all its vertices
//!    lie on that plane within [`Tolerances::planarity`]`· size`, and its boundary is simple (does
//!    not cross or touch itself).
//! 4. **Edges**: each edge is used by exactly two faces (else the mesh is *open* or
//!    *non-manifold*), in opposite directions (else the orientation is *inconsistent*), and its
//!    faces are not back to back (*folded*).
//! 5. **Vertices**: the faces around each vertex form one fan (no two solids touching at a
//!    point).
//! 6. **Shells** (connected components of faces): each encloses a positive volume; a negative
//!    one means the faces are listed clockwise (inward orientation). Cavities (an inward shell
//!    inside another) are therefore not supported.
//!
//! `size` is the diagonal of the model's bounding box; all tolerances are relative to it.

use std::collections::HashMap;

use nalgebra::{Point3, Unit, Vector3};

use super::data::PolyhedronData;
use super::error::ModelError;
use super::feature::FeatureId;
use super::geometry;
use super::limits::{ModelLimits, Tolerances};
use super::topology::EdgeTable;

/// Step 1: structural checks of the raw input; returns the vertex positions.
pub(crate) fn check_input(
    data: &PolyhedronData,
    limits: &ModelLimits,
) -> Result<Vec<Point3<f64>>, ModelError> {
    if data.vertices.len() > limits.max_vertices {
        return Err(ModelError::TooManyVertices {
            count: data.vertices.len(),
            max: limits.max_vertices,
        });
    }
    if data.faces.len() > limits.max_faces {
        return Err(ModelError::TooManyFaces {
            count: data.faces.len(),
            max: limits.max_faces,
        });
    }
    if data.faces.is_empty() {
        return Err(ModelError::Empty);
    }
    let mut points = Vec::with_capacity(data.vertices.len());
    for (v, c) in data.vertices.iter().enumerate() {
        if c.iter().any(|x| !x.is_finite()) {
            return Err(ModelError::NonFiniteCoordinate {
                vertex: v,
                coordinates: *c,
            });
        }
        if c.iter().any(|x| x.abs() > limits.max_abs_coordinate) {
            return Err(ModelError::CoordinateTooLarge {
                vertex: v,
                coordinates: *c,
                max: limits.max_abs_coordinate,
            });
        }
        points.push(Point3::new(c[0], c[1], c[2]));
    }
    let n = data.vertices.len();
    let mut used = vec![false; n];
    let mut seen_in: Vec<usize> = vec![usize::MAX; n];
    for (f, lp) in data.faces.iter().enumerate() {
        if lp.len() < 3 {
            return Err(ModelError::TooFewFaceVertices {
                face: f,
                count: lp.len(),
            });
        }
        if lp.len() > limits.max_face_vertices {
            return Err(ModelError::FaceTooLarge {
                face: f,
                count: lp.len(),
                max: limits.max_face_vertices,
            });
        }
        for &i in lp {
            if i >= n {
                return Err(ModelError::VertexIndexOutOfRange {
                    face: f,
                    index: i,
                    vertex_count: n,
                });
            }
            if seen_in[i] == f {
                return Err(ModelError::RepeatedFaceVertex { face: f, vertex: i });
            }
            seen_in[i] = f;
            used[i] = true;
        }
    }
    if let Some(v) = used.iter().position(|u| !u) {
        return Err(ModelError::UnusedVertex { vertex: v });
    }
    Ok(points)
}

/// Step 2: face names; returns one optional name per face.
pub(crate) fn check_names(data: &PolyhedronData) -> Result<Vec<Option<String>>, ModelError> {
    let mut names: Vec<Option<String>> = vec![None; data.faces.len()];
    for (name, &f) in &data.face_names {
        if f >= data.faces.len() {
            return Err(ModelError::FaceNameOutOfRange {
                name: name.clone(),
                face: f,
                face_count: data.faces.len(),
            });
        }
        if name.trim().is_empty() {
            return Err(ModelError::InvalidFaceName {
                name: name.clone(),
                reason: "a name must contain a non-blank character".into(),
            });
        }
        if name.parse::<FeatureId>().is_ok() {
            return Err(ModelError::InvalidFaceName {
                name: name.clone(),
                reason: "it reads as a feature id (F<n>, E<n>, V<n>); choose a descriptive name"
                    .into(),
            });
        }
        if let Some(first) = &names[f] {
            return Err(ModelError::DuplicateFaceName {
                face: f,
                first: first.clone(),
                second: name.clone(),
            });
        }
        names[f] = Some(name.clone());
    }
    Ok(names)
}

/// The plane and measures of one face.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FaceGeometry {
    pub normal: Unit<Vector3<f64>>,
    pub offset: f64,
    pub area: f64,
    pub centroid: Point3<f64>,
}

/// Step 3: plane, planarity and simplicity of every face.
pub(crate) fn face_geometry(
    points: &[Point3<f64>],
    faces: &[Vec<usize>],
    size: f64,
    tol: &Tolerances,
) -> Result<Vec<FaceGeometry>, ModelError> {
    let mut out = Vec::with_capacity(faces.len());
    for (f, lp) in faces.iter().enumerate() {
        let pts: Vec<Point3<f64>> = lp.iter().map(|&i| points[i]).collect();
        let nv = geometry::newell(&pts);
        let area = 0.5 * nv.norm();
        let perimeter = geometry::perimeter(&pts);
        let width = if perimeter > 0.0 {
            2.0 * area / perimeter
        } else {
            0.0
        };
        if width.is_nan() || width <= tol.degeneracy * size {
            return Err(ModelError::DegenerateFace { face: f, area });
        }
        let normal = Unit::new_normalize(nv);
        let mean = pts.iter().fold(Vector3::zeros(), |a, p| a + p.coords) / pts.len() as f64;
        let offset = normal.dot(&mean);
        let tolerance = tol.planarity * size;
        let (worst, distance) = pts
            .iter()
            .enumerate()
            .map(|(k, p)| (k, (normal.dot(&p.coords) - offset).abs()))
            .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
        if distance > tolerance {
            return Err(ModelError::NonPlanarFace {
                face: f,
                vertex: lp[worst],
                distance,
                tolerance,
            });
        }
        if let Some((i, j)) =
            geometry::self_intersection(&pts, &normal, tolerance.max(f64::EPSILON * size))
        {
            let m = lp.len();
            return Err(ModelError::SelfIntersectingFace {
                face: f,
                edges: [(lp[i], lp[(i + 1) % m]), (lp[j], lp[(j + 1) % m])],
            });
        }
        let centroid = geometry::polygon_centroid(&pts, &normal);
        out.push(FaceGeometry {
            normal,
            offset,
            area,
            centroid,
        });
    }
    Ok(out)
}

/// Step 4a: every edge joins exactly two faces traversing it in opposite directions.
pub(crate) fn check_edge_topology(table: &EdgeTable) -> Result<(), ModelError> {
    for (e, uses) in table.uses.iter().enumerate() {
        let vertices = table.vertices[e];
        match uses.len() {
            1 => {
                return Err(ModelError::OpenEdge {
                    edge: e,
                    vertices,
                    face: uses[0].face,
                });
            }
            2 => {
                if uses[0].forward == uses[1].forward {
                    let v = if uses[0].forward {
                        vertices
                    } else {
                        [vertices[1], vertices[0]]
                    };
                    return Err(ModelError::InconsistentOrientation {
                        edge: e,
                        vertices: v,
                        faces: [uses[0].face, uses[1].face],
                    });
                }
            }
            _ => {
                return Err(ModelError::NonManifoldEdge {
                    edge: e,
                    vertices,
                    faces: uses.iter().map(|u| u.face).collect(),
                });
            }
        }
    }
    Ok(())
}

/// Step 4b: no edge's faces are back to back.
pub(crate) fn check_folds(
    table: &EdgeTable,
    geoms: &[FaceGeometry],
    tol: &Tolerances,
) -> Result<(), ModelError> {
    for (e, uses) in table.uses.iter().enumerate() {
        let (f0, f1) = (uses[0].face, uses[1].face);
        let (n0, n1) = (geoms[f0].normal, geoms[f1].normal);
        if n0.dot(&n1) < 0.0 && n0.cross(&n1).norm() <= tol.flat_angle {
            return Err(ModelError::FoldedEdge {
                edge: e,
                vertices: table.vertices[e],
                faces: [f0, f1],
            });
        }
    }
    Ok(())
}

/// Step 5: the faces around every vertex form a single fan. Requires step 4a.
pub(crate) fn check_vertex_fans(
    faces: &[Vec<usize>],
    table: &EdgeTable,
    vertex_count: usize,
) -> Result<(), ModelError> {
    // For each vertex, map face -> the next face around the vertex (across the face's edge
    // leaving the vertex). In a closed oriented manifold this is a permutation of the faces at
    // the vertex; one cycle means one fan.
    let mut next: Vec<HashMap<usize, usize>> = vec![HashMap::new(); vertex_count];
    for (f, lp) in faces.iter().enumerate() {
        for i in 0..lp.len() {
            let e = table.face_edges[f][i];
            let uses = &table.uses[e];
            let g = if uses[0].face == f {
                uses[1].face
            } else {
                uses[0].face
            };
            next[lp[i]].insert(f, g);
        }
    }
    for (v, map) in next.iter().enumerate() {
        let mut visited: HashMap<usize, bool> = map.keys().map(|&k| (k, false)).collect();
        let mut starts: Vec<usize> = map.keys().copied().collect();
        starts.sort_unstable();
        let mut fans = 0;
        for s in starts {
            if visited[&s] {
                continue;
            }
            fans += 1;
            let mut f = s;
            while let Some(flag) = visited.get_mut(&f) {
                if *flag {
                    break;
                }
                *flag = true;
                match map.get(&f) {
                    Some(&g) => f = g,
                    None => break,
                }
            }
        }
        if fans > 1 {
            return Err(ModelError::NonManifoldVertex { vertex: v, fans });
        }
    }
    Ok(())
}

/// Connected components of faces joined by edges, each ascending, ordered by first face.
pub(crate) fn shells(table: &EdgeTable, face_count: usize) -> Vec<Vec<usize>> {
    let mut parent: Vec<usize> = (0..face_count).collect();
    fn find(p: &mut [usize], mut x: usize) -> usize {
        while p[x] != x {
            p[x] = p[p[x]];
            x = p[x];
        }
        x
    }
    for uses in &table.uses {
        for w in uses.windows(2) {
            let (a, b) = (find(&mut parent, w[0].face), find(&mut parent, w[1].face));
            if a != b {
                parent[a.max(b)] = a.min(b);
            }
        }
    }
    let mut out: Vec<Vec<usize>> = Vec::new();
    let mut shell_of: HashMap<usize, usize> = HashMap::new();
    for f in 0..face_count {
        let r = find(&mut parent, f);
        let s = *shell_of.entry(r).or_insert_with(|| {
            out.push(Vec::new());
            out.len() - 1
        });
        out[s].push(f);
    }
    out
}

/// Signed volume and volume-weighted centroid sum of a set of faces (fan tetrahedra from `r`).
pub(crate) fn signed_volume(
    points: &[Point3<f64>],
    faces: &[Vec<usize>],
    shell: &[usize],
    r: Point3<f64>,
) -> (f64, Vector3<f64>) {
    let mut vol = 0.0;
    let mut moment = Vector3::zeros();
    for &f in shell {
        let lp = &faces[f];
        let a = points[lp[0]];
        for k in 1..lp.len() - 1 {
            let (b, c) = (points[lp[k]], points[lp[k + 1]]);
            let v = (a - r).dot(&(b - r).cross(&(c - r))) / 6.0;
            vol += v;
            moment += v * (r.coords + a.coords + b.coords + c.coords) / 4.0;
        }
    }
    (vol, moment)
}

/// Step 6: every shell encloses a positive volume. Returns total volume and centroid.
pub(crate) fn check_shells(
    points: &[Point3<f64>],
    faces: &[Vec<usize>],
    shells: &[Vec<usize>],
    size: f64,
    tol: &Tolerances,
) -> Result<(f64, Point3<f64>), ModelError> {
    let mut total = 0.0;
    let mut moment = Vector3::zeros();
    for (s, shell) in shells.iter().enumerate() {
        let r = points[faces[shell[0]][0]];
        let (vol, m) = signed_volume(points, faces, shell, r);
        if vol.abs() <= tol.volume * size.powi(3) {
            return Err(ModelError::ZeroVolume {
                shell: s,
                face: shell[0],
                volume: vol,
            });
        }
        if vol < 0.0 {
            return Err(ModelError::InwardOrientation {
                shell: s,
                face: shell[0],
                volume: vol,
            });
        }
        total += vol;
        moment += m;
    }
    Ok((total, Point3::from(moment / total)))
}
