//! Snapping an `f32` mesh back onto its face planes.
//!
//! STL stores every coordinate as an `f32`, so a vertex of a CAD solid whose coordinates are
//! not short decimals (a hexagon's `0.01443375673`) moves by up to half an `f32` ulp (~3e-8 of
//! its size) in each coordinate, independently of its neighbours: the merged faces are then
//! only planar to ~1e-8 of the size, and their edges no longer meet exactly. [`snap_to_planes`]
//! undoes most of that:
//!
//! 1. **Planes.** Each face's plane is fitted from its vertices: the Newell normal (the loop's
//!    area vector, robust for near-planar polygons) and the mean offset of its vertices.
//!    Adjacent faces in one plane (joined by *flat* edges, as the pieces of an annulus) form one
//!    *planar region* and share one plane, fitted from all their vertices.
//! 2. **Vertices.** Each vertex is moved to the point nearest to it on all the planes of its
//!    regions, in the least-squares sense: the correction `δ` minimises `Σ (nᵢ·(p+δ) − dᵢ)²`,
//!    solved in the eigenbasis of `Σ nᵢnᵢᵀ`. Where three or more independent planes meet this
//!    is their intersection point; along a direction the planes do not fix (a vertex in the
//!    middle of a straight edge is fixed by two planes only; nearly parallel planes are not
//!    independent: eigenvalue below [`INDEPENDENT`]) the vertex stays where it is, so an
//!    ill-conditioned intersection cannot throw it far.
//!
//! A vertex already on its planes to rounding (within [`KEEP`] · size) is left bit for bit as
//! it is, so a mesh whose coordinates are exact (short decimals, read back exactly by the STL
//! reader's widening) comes through unchanged. A vertex whose correction would exceed
//! [`MAX_MOVE`] · size is left too (its faces are not the near-planar faces snapping is for;
//! validation judges them). The algorithm only uses the face loops, so it works for any closed
//! polyhedral mesh; it does not change the topology.

use std::collections::HashMap;

use nalgebra::{Matrix3, Point3, SymmetricEigen, Vector3};

use super::data::PolyhedronData;
use super::geometry::{Aabb, newell};

/// A vertex within `KEEP · size` of all its planes is not moved (rounding, not noise).
pub const KEEP: f64 = 1e-14;

/// The largest correction applied, relative to the size; a vertex farther from its planes is
/// left where it is.
pub const MAX_MOVE: f64 = 1e-5;

/// An eigenvalue of `Σ nᵢnᵢᵀ` (unit normals) below this marks a direction the planes do not fix
/// (`1 − cos θ` for two planes at angle θ: 1e-4 is θ ≈ 0.8°).
pub const INDEPENDENT: f64 = 1e-4;

/// What [`snap_to_planes`] did, for logs and tests.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SnapReport {
    /// Vertices moved.
    pub moved: usize,
    /// The largest move (m).
    pub max_move: f64,
    /// The largest distance of a vertex from its planar region's fitted plane, before (m).
    pub residual_before: f64,
    /// The same after snapping, measured against planes fitted anew (m).
    pub residual_after: f64,
}

/// One fitted plane per planar region and the region of each face.
struct Regions {
    /// Unit normal and offset (`n·x = d`) of each region.
    planes: Vec<(Vector3<f64>, f64)>,
    /// The region of each face (`None`: a degenerate face, no normal).
    of_face: Vec<Option<usize>>,
}

fn find(parent: &mut [usize], mut x: usize) -> usize {
    while parent[x] != x {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    x
}

/// Groups adjacent faces whose normals differ by less than `flat_angle` (sine) into planar
/// regions and fits one plane to each.
fn regions(points: &[Point3<f64>], faces: &[Vec<usize>], flat_angle: f64) -> Regions {
    let n = points.len();
    let area: Vec<Option<Vector3<f64>>> = faces
        .iter()
        .map(|lp| {
            if lp.iter().any(|&i| i >= n) {
                return None;
            }
            let pts: Vec<Point3<f64>> = lp.iter().map(|&i| points[i]).collect();
            let a = newell(&pts);
            (a.norm() > 0.0).then_some(a)
        })
        .collect();
    let mut parent: Vec<usize> = (0..faces.len()).collect();
    let mut by_edge: HashMap<(usize, usize), Vec<usize>> = HashMap::new();
    for (f, lp) in faces.iter().enumerate() {
        for i in 0..lp.len() {
            let (a, b) = (lp[i], lp[(i + 1) % lp.len()]);
            by_edge.entry((a.min(b), a.max(b))).or_default().push(f);
        }
    }
    for fs in by_edge.values() {
        let [f, g] = fs[..] else { continue };
        let (Some(a), Some(b)) = (area[f], area[g]) else {
            continue;
        };
        let (a, b) = (a.normalize(), b.normalize());
        if a.dot(&b) > 0.0 && a.cross(&b).norm() < flat_angle {
            let (rf, rg) = (find(&mut parent, f), find(&mut parent, g));
            parent[rf] = rg;
        }
    }
    let mut index: HashMap<usize, usize> = HashMap::new();
    let mut sums: Vec<(Vector3<f64>, Vec<usize>)> = Vec::new();
    let mut of_face = vec![None; faces.len()];
    for (f, lp) in faces.iter().enumerate() {
        let Some(a) = area[f] else { continue };
        let root = find(&mut parent, f);
        let r = *index.entry(root).or_insert_with(|| {
            sums.push((Vector3::zeros(), Vec::new()));
            sums.len() - 1
        });
        sums[r].0 += a;
        sums[r].1.extend_from_slice(lp);
        of_face[f] = Some(r);
    }
    let planes = sums
        .into_iter()
        .map(|(a, mut vs)| {
            vs.sort_unstable();
            vs.dedup();
            let normal = a.normalize();
            let d = vs
                .iter()
                .map(|&i| normal.dot(&points[i].coords))
                .sum::<f64>()
                / vs.len() as f64;
            (normal, d)
        })
        .collect();
    Regions { planes, of_face }
}

/// The planar regions each vertex lies on (sorted, without repeats).
fn vertex_regions(n: usize, faces: &[Vec<usize>], regions: &Regions) -> Vec<Vec<usize>> {
    let mut out = vec![Vec::new(); n];
    for (lp, r) in faces.iter().zip(&regions.of_face) {
        let Some(r) = *r else { continue };
        for &i in lp {
            if i < n {
                out[i].push(r);
            }
        }
    }
    for rs in &mut out {
        rs.sort_unstable();
        rs.dedup();
    }
    out
}

fn largest_residual(points: &[Point3<f64>], on: &[Vec<usize>], regions: &Regions) -> f64 {
    on.iter()
        .enumerate()
        .flat_map(|(i, rs)| {
            rs.iter().map(move |&r| {
                let (n, d) = regions.planes[r];
                (n.dot(&points[i].coords) - d).abs()
            })
        })
        .fold(0.0, f64::max)
}

/// The least-squares correction of `p` onto `planes`, only along directions they fix.
fn correction(p: &Point3<f64>, planes: &[(Vector3<f64>, f64)]) -> Vector3<f64> {
    let mut a = Matrix3::zeros();
    let mut b = Vector3::zeros();
    for (n, d) in planes {
        a += n * n.transpose();
        b += n * (d - n.dot(&p.coords));
    }
    let eig = SymmetricEigen::new(a);
    let mut delta = Vector3::zeros();
    for k in 0..3 {
        let lambda = eig.eigenvalues[k];
        if lambda > INDEPENDENT {
            let u = eig.eigenvectors.column(k);
            delta += u * (u.dot(&b) / lambda);
        }
    }
    delta
}

/// `data` with each vertex snapped onto the planes of its faces (see the module docs); faces
/// whose normals differ by less than `flat_angle` (sine) across an edge share one plane. The
/// topology, the order of everything and the face names are kept.
pub fn snap_to_planes(data: &PolyhedronData, flat_angle: f64) -> (PolyhedronData, SnapReport) {
    let points: Vec<Point3<f64>> = data.vertices.iter().map(|&c| Point3::from(c)).collect();
    let size = Aabb::of_points(&points).diagonal();
    let mut report = SnapReport::default();
    if points.is_empty() || !size.is_finite() || size <= 0.0 {
        return (data.clone(), report);
    }
    let regions = regions(&points, &data.faces, flat_angle);
    let on = vertex_regions(points.len(), &data.faces, &regions);
    report.residual_before = largest_residual(&points, &on, &regions);
    let mut out = data.clone();
    for (i, rs) in on.iter().enumerate() {
        let planes: Vec<(Vector3<f64>, f64)> = rs.iter().map(|&r| regions.planes[r]).collect();
        let p = points[i];
        let off = planes
            .iter()
            .map(|(n, d)| (n.dot(&p.coords) - d).abs())
            .fold(0.0, f64::max);
        if planes.is_empty() || off <= KEEP * size {
            continue;
        }
        let delta = correction(&p, &planes);
        let step = delta.norm();
        if step == 0.0 || !step.is_finite() || step > MAX_MOVE * size {
            continue;
        }
        out.vertices[i] = (p.coords + delta).into();
        report.moved += 1;
        report.max_move = report.max_move.max(step);
    }
    let snapped: Vec<Point3<f64>> = out.vertices.iter().map(|&c| Point3::from(c)).collect();
    let refit = self::regions(&snapped, &out.faces, flat_angle);
    let on = vertex_regions(snapped.len(), &out.faces, &refit);
    report.residual_after = largest_residual(&snapped, &on, &refit);
    (out, report)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A hexagonal prism (circumradius `r`, height `h`), outward loops.
    fn hex_prism(r: f64, h: f64) -> PolyhedronData {
        let mut vertices = Vec::new();
        for z in [0.0, h] {
            for k in 0..6 {
                let a = std::f64::consts::FRAC_PI_3 * k as f64;
                vertices.push([r * a.cos(), r * a.sin(), z]);
            }
        }
        let mut faces = vec![(0..6).rev().collect::<Vec<_>>(), (6..12).collect()];
        for k in 0..6 {
            let j = (k + 1) % 6;
            faces.push(vec![k, j, j + 6, k + 6]);
        }
        PolyhedronData {
            vertices,
            faces,
            face_names: Default::default(),
        }
    }

    /// Rounding the coordinates of a hexagonal prism in a generic orientation to `f32` leaves
    /// its faces planar only to ~1e-9; snapping brings every vertex back onto its three planes
    /// (to rounding), within an `f32` ulp of the exact vertex, and keeps the topology.
    #[test]
    fn an_f32_hexagonal_prism_is_snapped_back_onto_its_planes() {
        let mut exact = hex_prism(0.0288675134594813, 0.15);
        let turn = nalgebra::Rotation3::from_scaled_axis(Vector3::new(0.3, -0.5, 0.7));
        for v in &mut exact.vertices {
            *v = (turn * Point3::from(*v)).coords.into();
        }
        let mut rounded = exact.clone();
        for v in &mut rounded.vertices {
            *v = v.map(|c| f64::from(c as f32));
        }
        let (snapped, report) = snap_to_planes(&rounded, 1e-6);
        assert_eq!(snapped.faces, rounded.faces);
        assert!(report.moved > 0, "{report:?}");
        assert!(report.residual_before > 1e-10, "{report:?}");
        assert!(report.residual_after < 1e-16, "{report:?}");
        for (s, e) in snapped.vertices.iter().zip(&exact.vertices) {
            for k in 0..3 {
                assert!((s[k] - e[k]).abs() < 1e-8, "{s:?} vs {e:?}");
            }
        }
    }

    /// Exact coordinates (the fixture cube) are kept bit for bit; a vertex far off its planes
    /// (a bent face, not noise) is not moved.
    #[test]
    fn exact_vertices_and_bent_faces_are_left_alone() {
        let cube: PolyhedronData =
            serde_json::from_str(include_str!("../../fixtures/models/cube_0.25.json")).unwrap();
        let (snapped, report) = snap_to_planes(&cube, 1e-6);
        assert_eq!(snapped, cube);
        assert_eq!(report.moved, 0);
        let mut bent = cube.clone();
        bent.vertices[0][2] += 0.01;
        let (snapped, report) = snap_to_planes(&bent, 1e-6);
        assert_eq!(snapped.vertices[0], bent.vertices[0]);
        assert!(report.residual_before > 1e-3);
    }
}
