//! Mesh clean-up for imported models: weld duplicate vertices, merge coplanar adjacent faces
//! back into polygonal faces, remove the vertices this leaves in the middle of straight
//! boundaries, and drop unused vertices.
//!
//! Mesh formats (STL always, OBJ and OFF usually) store a solid as triangles, but the contact
//! model needs the solid's real faces: a cube has 6 faces, not 12 triangles, and a face-face
//! contact is a contact with the whole square.
//!
//! **Merging.** Faces are visited in input order; each unassigned face seeds a *region* in the
//! seed's plane. The region grows by adjacent faces (across an edge used by exactly two faces in
//! opposite directions) whose vertices all lie within `coplanarity · size` of the *region's*
//! plane, fitted to all its faces so far, and only while every vertex of the grown region stays
//! within that distance of the refitted plane (so a finely tessellated curved surface cannot
//! drift into one non-planar face, and a thin seed triangle, whose own plane `f32` noise tilts,
//! does not split a large face). A face is added only if the region stays a
//! topological disk, i.e. its boundary stays **one simple loop**: the face must meet the region's
//! boundary in one contiguous chain of edges and touch it nowhere else. So an annulus (the top
//! of a block with a through-hole) can never close into a ring: it ends up as two or more
//! simple polygons in one plane, joined by *flat* edges. The merged face's loop starts at the
//! first boundary vertex of its seed triangle; merged faces keep the order of their seeds.
//!
//! **Straight vertices.** Merging can leave a vertex in the middle of a straight boundary (a
//! triangulation that split an edge). Such a vertex is removed only when it belongs to exactly
//! two faces and is straight in both: then the edge on each side is the same geometric segment,
//! and removing it from both faces keeps the mesh watertight. A straight vertex that a third
//! face also uses (a T-junction, or the end of a flat edge) is kept, so no crack opens.
//!
//! **Welding** is exact: vertices with bit-identical coordinates (after `f32 → f64`
//! conversion, `-0.0 = 0.0`) become one. Consecutive repeats in a face loop are collapsed and
//! faces left with fewer than three vertices (zero-area slivers) are dropped.

use std::collections::{HashMap, HashSet};

use nalgebra::{Point3, Unit, Vector3};

use super::data::PolyhedronData;
use super::geometry::{self, Aabb};

fn points_of(data: &PolyhedronData) -> Vec<Point3<f64>> {
    data.vertices.iter().map(|&c| Point3::from(c)).collect()
}

fn size_of(points: &[Point3<f64>]) -> f64 {
    Aabb::of_points(points).diagonal()
}

/// Welds bit-identical vertices and drops faces that collapse below three vertices.
/// Out-of-range indices are kept as they are (validation reports them).
pub fn weld(data: &PolyhedronData) -> PolyhedronData {
    let mut index: HashMap<[u64; 3], usize> = HashMap::new();
    let mut vertices = Vec::new();
    let remap: Vec<usize> = data
        .vertices
        .iter()
        .map(|c| {
            let key = c.map(|x| if x == 0.0 { 0u64 } else { x.to_bits() });
            *index.entry(key).or_insert_with(|| {
                vertices.push(*c);
                vertices.len() - 1
            })
        })
        .collect();
    let n_old = data.vertices.len();
    let faces = data
        .faces
        .iter()
        .filter_map(|lp| {
            let mut out: Vec<usize> = Vec::with_capacity(lp.len());
            for &i in lp {
                let j = if i < n_old {
                    remap[i]
                } else {
                    i - n_old + vertices.len()
                };
                if out.last() != Some(&j) {
                    out.push(j);
                }
            }
            while out.len() > 1 && out.first() == out.last() {
                out.pop();
            }
            (out.len() >= 3).then_some(out)
        })
        .collect();
    PolyhedronData {
        vertices,
        faces,
        face_names: data.face_names.clone(),
    }
}

/// A face's plane (unit normal, offset), if it has a non-degenerate one.
fn plane(points: &[Point3<f64>], lp: &[usize]) -> Option<(Unit<Vector3<f64>>, f64)> {
    if lp.len() < 3 || lp.iter().any(|&i| i >= points.len()) {
        return None;
    }
    let distinct: HashSet<usize> = lp.iter().copied().collect();
    if distinct.len() != lp.len() {
        return None; // a repeated vertex: leave the face for validation to report
    }
    let pts: Vec<Point3<f64>> = lp.iter().map(|&i| points[i]).collect();
    let n = Unit::try_new(geometry::newell(&pts), 0.0)?;
    let d = n.dot(&pts[0].coords);
    Some((n, d))
}

/// Merges coplanar adjacent faces into simple polygons (see the module docs). Face names are
/// dropped (face indices change).
pub fn merge_coplanar(data: &PolyhedronData, coplanarity: f64) -> PolyhedronData {
    let points = points_of(data);
    let tol = coplanarity * size_of(&points);
    let faces = &data.faces;
    let nf = faces.len();
    let planes: Vec<_> = faces.iter().map(|lp| plane(&points, lp)).collect();
    // Directed half-edge -> faces using it.
    let mut half: HashMap<(usize, usize), Vec<usize>> = HashMap::new();
    for (f, lp) in faces.iter().enumerate() {
        for i in 0..lp.len() {
            half.entry((lp[i], lp[(i + 1) % lp.len()]))
                .or_default()
                .push(f);
        }
    }
    // The face across half-edge (a, b), if the edge is a clean two-face edge.
    let across = |a: usize, b: usize| -> Option<usize> {
        match (half.get(&(a, b)), half.get(&(b, a))) {
            (Some(x), Some(y)) if x.len() == 1 && y.len() == 1 => Some(y[0]),
            _ => None,
        }
    };
    let mut assigned = vec![false; nf];
    let mut out_faces = Vec::new();
    for seed in 0..nf {
        if assigned[seed] {
            continue;
        }
        assigned[seed] = true;
        let lp = &faces[seed];
        let Some((n, d)) = planes[seed] else {
            out_faces.push(lp.clone());
            continue;
        };
        let mut region = RegionPlane::new(&points, lp, n, d);
        let mut next: HashMap<usize, usize> = HashMap::new();
        for i in 0..lp.len() {
            next.insert(lp[i], lp[(i + 1) % lp.len()]);
        }
        let mut verts: HashSet<usize> = lp.iter().copied().collect();
        let mut members = vec![seed];
        loop {
            let mut candidates: Vec<usize> = next
                .iter()
                .filter_map(|(&a, &b)| across(a, b))
                .filter(|&g| !assigned[g] && planes[g].is_some_and(|(ng, _)| ng.dot(&n) > 0.0))
                .collect();
            candidates.sort_unstable();
            candidates.dedup();
            let mut changed = false;
            for g in candidates {
                if assigned[g] {
                    continue;
                }
                let Some(grown) = region.with(&points, &faces[g], &verts, tol) else {
                    continue;
                };
                if try_add(&mut next, &mut verts, &faces[g]) {
                    region = grown;
                    assigned[g] = true;
                    members.push(g);
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
        match boundary_loop(&next, lp) {
            Some(loop_) => out_faces.push(loop_),
            // Cannot happen for a disk; keep the pieces unmerged rather than guess.
            None => out_faces.extend(members.iter().map(|&g| faces[g].clone())),
        }
    }
    PolyhedronData {
        vertices: data.vertices.clone(),
        faces: out_faces,
        face_names: Default::default(),
    }
}

/// The plane of a growing region: fitted to all of its faces (the sum of their Newell area
/// vectors, the mean offset of their vertices), not just the seed's. A thin seed triangle's
/// own plane is tilted by the `f32` noise of its corners (~1e-6 rad for a 16-gon's ear), enough
/// to push the far side of a large face out of the tolerance; the fitted plane is not.
#[derive(Clone)]
struct RegionPlane {
    area: Vector3<f64>,
    n: Unit<Vector3<f64>>,
    d: f64,
}

impl RegionPlane {
    fn new(points: &[Point3<f64>], lp: &[usize], n: Unit<Vector3<f64>>, d: f64) -> Self {
        let pts: Vec<Point3<f64>> = lp.iter().map(|&i| points[i]).collect();
        Self {
            area: geometry::newell(&pts),
            n,
            d,
        }
    }

    /// The region's plane with face `f` added, if every vertex of `f` is within `tol` of the
    /// current plane and every vertex of the grown region (`verts` and `f`'s) within `tol` of
    /// the refitted one: so a merged face is planar to `tol` against its own plane, and a
    /// finely tessellated curved surface still cannot drift into one face.
    fn with(
        &self,
        points: &[Point3<f64>],
        f: &[usize],
        verts: &HashSet<usize>,
        tol: f64,
    ) -> Option<Self> {
        let off = |n: &Unit<Vector3<f64>>, d: f64, i: usize| (n.dot(&points[i].coords) - d).abs();
        if f.iter().any(|&i| off(&self.n, self.d, i) > tol) {
            return None;
        }
        let pts: Vec<Point3<f64>> = f.iter().map(|&i| points[i]).collect();
        let area = self.area + geometry::newell(&pts);
        let n = Unit::try_new(area, 0.0)?;
        // The grown region's vertices: the region's and f's new ones (f's loop is simple).
        let fresh = || f.iter().copied().filter(|i| !verts.contains(i));
        let count = verts.len() + fresh().count();
        let d = verts
            .iter()
            .copied()
            .chain(fresh())
            .map(|i| n.dot(&points[i].coords))
            .sum::<f64>()
            / count as f64;
        verts
            .iter()
            .copied()
            .chain(fresh())
            .all(|i| off(&n, d, i) <= tol)
            .then_some(Self { area, n, d })
    }
}

/// Walks the region boundary from the first vertex of the seed loop that lies on it; `None`
/// if the boundary is not one closed loop through every boundary vertex.
fn boundary_loop(next: &HashMap<usize, usize>, seed: &[usize]) -> Option<Vec<usize>> {
    let start = seed.iter().copied().find(|v| next.contains_key(v))?;
    let mut out = vec![start];
    let mut v = *next.get(&start)?;
    while v != start {
        if out.len() >= next.len() {
            return None;
        }
        out.push(v);
        v = *next.get(&v)?;
    }
    (out.len() == next.len()).then_some(out)
}

/// Adds face loop `f` to the disk-shaped region with boundary `next` (vertex → next boundary
/// vertex) if the union is still a disk; returns whether it was added.
fn try_add(next: &mut HashMap<usize, usize>, verts: &mut HashSet<usize>, f: &[usize]) -> bool {
    let m = f.len();
    // shared[i]: the region's boundary has f[i+1] -> f[i], the reverse of f's edge i.
    let shared: Vec<bool> = (0..m)
        .map(|i| next.get(&f[(i + 1) % m]) == Some(&f[i]))
        .collect();
    let r = shared.iter().filter(|&&s| s).count();
    if r == 0 || r == m {
        return false;
    }
    let starts: Vec<usize> = (0..m)
        .filter(|&i| shared[i] && !shared[(i + m - 1) % m])
        .collect();
    if starts.len() != 1 {
        return false;
    }
    let s0 = starts[0];
    // Vertices of f not on the shared chain must be new to the region.
    if (r + 1..m).any(|k| verts.contains(&f[(s0 + k) % m])) {
        return false;
    }
    for i in 0..m {
        if shared[i] {
            next.remove(&f[(i + 1) % m]);
        }
    }
    for i in 0..m {
        if !shared[i] {
            next.insert(f[i], f[(i + 1) % m]);
        }
    }
    verts.extend(f.iter().copied());
    true
}

/// Removes vertices that lie in the middle of a straight boundary in both of exactly two faces
/// (see the module docs); `collinearity` is relative to the model size.
pub fn remove_straight_vertices(data: &PolyhedronData, collinearity: f64) -> PolyhedronData {
    let points = points_of(data);
    let tol = collinearity * size_of(&points);
    let mut faces = data.faces.clone();
    let mut faces_of: HashMap<usize, Vec<usize>> = HashMap::new();
    for (f, lp) in faces.iter().enumerate() {
        for &v in lp {
            faces_of.entry(v).or_default().push(f);
        }
    }
    let straight = |lp: &[usize], v: usize| -> Option<usize> {
        let m = lp.len();
        let i = lp.iter().position(|&x| x == v)?;
        let (u, w) = (lp[(i + m - 1) % m], lp[(i + 1) % m]);
        let (pu, pv, pw) = (*points.get(u)?, *points.get(v)?, *points.get(w)?);
        let uw = pw - pu;
        let len = uw.norm();
        if len == 0.0 {
            return None;
        }
        let dist = (pv - pu).cross(&uw).norm() / len;
        (m > 3 && dist <= tol && (pv - pu).dot(&(pw - pv)) > 0.0).then_some(i)
    };
    let mut vs: Vec<usize> = faces_of.keys().copied().collect();
    vs.sort_unstable();
    loop {
        let mut changed = false;
        for &v in &vs {
            let Some(fs) = faces_of.get(&v) else { continue };
            if fs.len() != 2 {
                continue;
            }
            let (f, g) = (fs[0], fs[1]);
            if let (Some(i), Some(j)) = (straight(&faces[f], v), straight(&faces[g], v)) {
                faces[f].remove(i);
                faces[g].remove(j);
                faces_of.remove(&v);
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    PolyhedronData {
        vertices: data.vertices.clone(),
        faces,
        face_names: data.face_names.clone(),
    }
}

/// Drops vertices no face uses and renumbers the rest, keeping their order. Out-of-range
/// indices are left for validation to report (renumbered past the kept vertices).
pub fn remove_unused_vertices(data: &PolyhedronData) -> PolyhedronData {
    let n = data.vertices.len();
    let mut used = vec![false; n];
    for &i in data.faces.iter().flatten() {
        if i < n {
            used[i] = true;
        }
    }
    let mut remap = vec![usize::MAX; n];
    let mut vertices = Vec::new();
    for i in 0..n {
        if used[i] {
            remap[i] = vertices.len();
            vertices.push(data.vertices[i]);
        }
    }
    let kept = vertices.len();
    let faces = data
        .faces
        .iter()
        .map(|lp| {
            lp.iter()
                .map(|&i| if i < n { remap[i] } else { i - n + kept })
                .collect()
        })
        .collect();
    PolyhedronData {
        vertices,
        faces,
        face_names: data.face_names.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn data(faces: Vec<Vec<usize>>) -> PolyhedronData {
        PolyhedronData {
            vertices: vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0], // V1: on the straight segment V0–V2
                [2.0, 0.0, 0.0],
                [2.0, 1.0, 0.0],
                [0.0, 1.0, 0.0],
                [1.0, -1.0, 0.0],
                [1.0, -2.0, 1.0],
            ],
            faces,
            face_names: Default::default(),
        }
    }

    #[test]
    fn straight_vertex_of_two_faces_is_removed() {
        let d = data(vec![vec![0, 1, 2, 3, 4], vec![2, 1, 0, 5]]);
        let out = remove_straight_vertices(&d, 1e-9);
        assert_eq!(out.faces, vec![vec![0, 2, 3, 4], vec![2, 0, 5]]);
    }

    #[test]
    fn straight_vertex_used_by_a_third_face_is_kept() {
        // A third face ends at V1 (a T-junction): removing V1 would open a crack.
        let d = data(vec![vec![0, 1, 2, 3, 4], vec![2, 1, 0, 5], vec![1, 6, 5]]);
        let out = remove_straight_vertices(&d, 1e-9);
        assert_eq!(out.faces, d.faces);
    }

    #[test]
    fn weld_joins_identical_points_and_drops_slivers() {
        let d = PolyhedronData {
            vertices: vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [-0.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
            ],
            faces: vec![vec![0, 1, 3], vec![2, 1, 0]],
            face_names: Default::default(),
        };
        let w = weld(&d);
        assert_eq!(w.vertices.len(), 3);
        assert_eq!(w.faces, vec![vec![0, 1, 2]]);
    }

    #[test]
    fn annulus_is_not_merged_into_a_ring() {
        // A square ring of 8 triangles in z = 0 (outer 0..3, inner 4..7).
        let s = |h: f64| [[-h, -h, 0.0], [h, -h, 0.0], [h, h, 0.0], [-h, h, 0.0]];
        let mut vertices = s(2.0).to_vec();
        vertices.extend(s(1.0));
        let mut faces = Vec::new();
        for k in 0..4 {
            let l = (k + 1) % 4;
            faces.push(vec![k, l, 4 + l]);
            faces.push(vec![k, 4 + l, 4 + k]);
        }
        let d = PolyhedronData {
            vertices,
            faces,
            face_names: Default::default(),
        };
        let m = merge_coplanar(&d, 1e-9);
        assert!(m.faces.len() >= 2, "a ring is not a simple loop");
        let total: usize = m.faces.iter().map(|f| f.len()).sum();
        // Each piece is a simple loop: no vertex repeated within a face.
        for f in &m.faces {
            let mut g = f.clone();
            g.sort_unstable();
            g.dedup();
            assert_eq!(g.len(), f.len());
        }
        assert!(total >= 8);
    }
}
