//! The relaxation lattice of principal contacts (DESIGN.md §11) and the candidate CFs of a
//! node.
//!
//! One PC relaxes to a less constrained PC on a boundary element of one of its features, or is
//! removed:
//!
//! | PC | relaxes to |
//! |---|---|
//! | face-face(f_A, f_B) | edge-face(e, f_B) for e an edge of f_A; face-edge(f_A, e) for e an edge of f_B |
//! | edge-face(e_A, f_B) | vertex-face(v, f_B) for v an end of e_A; edge-edge(e_A, e) for e an edge of f_B |
//! | face-edge(f_A, e_B) | face-vertex(f_A, v) for v an end of e_B; edge-edge(e, e_B) for e an edge of f_A |
//! | vertex-face, face-vertex, edge-edge | nothing (the PC is removed) |
//!
//! Edges between two coplanar faces ([`Convexity::Flat`], where the model split a face with a
//! hole into simple polygons) are not geometric edges and never appear in a relaxation.
//!
//! A single motion can relax several PCs at once (yawing the cube in the corner turns both wall
//! face-face contacts into edge-face contacts together), so the candidates of a CF are all
//! combinations of relaxing any non-empty subset of its PCs — up to a configurable subset size.

use nalgebra::Point3;

use super::ContactOracle;
use crate::contact::{ContactFormation, ElementaryContact, PcKind, PrincipalContact};
use crate::model::{Convexity, FeatureId, Polyhedron};
use crate::se3::Pose;

/// The less constrained replacements of `pc`, each `Some(pc')`, plus `None` for removal.
pub fn relaxations(
    pc: &PrincipalContact,
    moving: &Polyhedron,
    fixed: &Polyhedron,
) -> Vec<Option<PrincipalContact>> {
    let mut out = vec![None];
    let edges_of_face = |model: &Polyhedron, f: usize| -> Vec<usize> {
        model.faces()[f]
            .edges()
            .iter()
            .copied()
            .filter(|&e| model.edges()[e].convexity() != Convexity::Flat)
            .collect()
    };
    let ends = |model: &Polyhedron, e: usize| model.edges()[e].vertices();
    let mut push = |kind, a, b| {
        if let Ok(p) = PrincipalContact::new(kind, a, b) {
            out.push(Some(p));
        }
    };
    use FeatureId::{Edge, Face, Vertex};
    match (pc.kind(), pc.moving(), pc.fixed()) {
        (PcKind::FaceFace, Face(fa), Face(fb)) => {
            for e in edges_of_face(moving, fa) {
                push(PcKind::EdgeFace, Edge(e), Face(fb));
            }
            for e in edges_of_face(fixed, fb) {
                push(PcKind::FaceEdge, Face(fa), Edge(e));
            }
        }
        (PcKind::EdgeFace, Edge(ea), Face(fb)) => {
            for v in ends(moving, ea) {
                push(PcKind::VertexFace, Vertex(v), Face(fb));
            }
            for e in edges_of_face(fixed, fb) {
                push(PcKind::EdgeEdge, Edge(ea), Edge(e));
            }
        }
        (PcKind::FaceEdge, Face(fa), Edge(eb)) => {
            for v in ends(fixed, eb) {
                push(PcKind::FaceVertex, Face(fa), Vertex(v));
            }
            for e in edges_of_face(moving, fa) {
                push(PcKind::EdgeEdge, Edge(e), Edge(eb));
            }
        }
        _ => {}
    }
    out
}

/// Whether `child` is a relaxation of `parent` by one motion: every PC of `parent` kept,
/// replaced by one of its [`relaxations`] or removed, at most `max_subset` of them changed, and
/// `child` not `parent` itself.
pub fn is_relaxation_of(
    child: &ContactFormation,
    parent: &ContactFormation,
    moving: &Polyhedron,
    fixed: &Polyhedron,
    max_subset: usize,
) -> bool {
    is_relaxation_with(
        child,
        &RelaxationOptions::new(parent, moving, fixed),
        max_subset,
    )
}

/// A parent CF's PCs with the [`relaxations`] of each, computed once for testing many
/// children ([`is_relaxation_with`]).
pub struct RelaxationOptions {
    kept: Vec<PrincipalContact>,
    options: Vec<Vec<Option<PrincipalContact>>>,
}

impl RelaxationOptions {
    /// The options of `parent`'s PCs.
    pub fn new(parent: &ContactFormation, moving: &Polyhedron, fixed: &Polyhedron) -> Self {
        let kept: Vec<PrincipalContact> = parent.iter().copied().collect();
        let options = kept
            .iter()
            .map(|pc| relaxations(pc, moving, fixed))
            .collect();
        Self { kept, options }
    }
}

/// [`is_relaxation_of`] with the parent's options computed beforehand.
pub fn is_relaxation_with(
    child: &ContactFormation,
    parent: &RelaxationOptions,
    max_subset: usize,
) -> bool {
    fn assign(
        i: usize,
        options: &[Vec<Option<PrincipalContact>>],
        kept: &[PrincipalContact],
        left: &mut Vec<PrincipalContact>,
        changes: usize,
        max: usize,
    ) -> bool {
        if changes > max {
            return false;
        }
        if i == options.len() {
            return left.is_empty() && changes > 0;
        }
        // Kept unchanged.
        if let Some(k) = left.iter().position(|p| *p == kept[i])
            && {
                let p = left.swap_remove(k);
                let ok = assign(i + 1, options, kept, left, changes, max);
                left.push(p);
                ok
            }
        {
            return true;
        }
        for o in &options[i] {
            let ok = match o {
                None => assign(i + 1, options, kept, left, changes + 1, max),
                Some(r) => match left.iter().position(|p| p == r) {
                    Some(k) => {
                        let p = left.swap_remove(k);
                        let ok = assign(i + 1, options, kept, left, changes + 1, max);
                        left.push(p);
                        ok
                    }
                    None => false,
                },
            };
            if ok {
                return true;
            }
        }
        false
    }
    if child.len() > parent.kept.len() {
        return false;
    }
    let mut left: Vec<PrincipalContact> = child.iter().copied().collect();
    assign(0, &parent.options, &parent.kept, &mut left, 0, max_subset)
}

/// The relaxations of `pc` that a small motion from `pose` can reach: removal, and each
/// replacement whose contacting area is already part of the boundary of `pc`'s contacting
/// area at `pose` — at least one of `points` (the boundary points of `pc`'s area) on the new
/// PC's vertex or edge, two for an edge lying on a face. (A face-face contact can relax to an
/// edge-face contact only on an edge of the moving face that lies on the fixed face, to a
/// face-edge contact only on an edge of the fixed face that runs under the moving face, …)
pub fn local_relaxations(
    pc: &PrincipalContact,
    points: &[Point3<f64>],
    moving: &Polyhedron,
    fixed: &Polyhedron,
    pose: &Pose,
    tol: f64,
) -> Vec<Option<PrincipalContact>> {
    relaxations(pc, moving, fixed)
        .into_iter()
        .filter(|r| {
            let Some(p) = r else { return true };
            let on = |q: &Point3<f64>| {
                on_feature(moving, pose, p.moving(), q, tol)
                    && on_feature(fixed, &Pose::identity(), p.fixed(), q, tol)
            };
            let needed = match p.kind() {
                PcKind::EdgeFace | PcKind::FaceEdge => 2,
                _ => 1,
            };
            points.iter().filter(|q| on(q)).count() >= needed
        })
        .collect()
}

/// Whether `q` (environment frame) lies on vertex or edge `f` of `model` placed at `pose`.
/// Faces always pass: a relaxation keeps the face of its parent PC, on which all the parent's
/// contact points lie.
fn on_feature(model: &Polyhedron, pose: &Pose, f: FeatureId, q: &Point3<f64>, tol: f64) -> bool {
    match f {
        FeatureId::Face(_) => true,
        FeatureId::Vertex(v) => (pose * model.position(v) - q).norm() <= tol,
        FeatureId::Edge(e) => {
            let [a, b] = model.edge_points(e);
            let (a, b) = (pose * a, pose * b);
            let ab = b - a;
            let s = ((q - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
            (a + ab * s - q).norm() <= tol
        }
    }
}

/// The candidate CFs one relaxing motion can reach from `cf` at `pose`: every CF obtained by
/// relaxing a non-empty subset of at most `max_subset` of its PCs, each in every way of
/// [`local_relaxations`]. In a deterministic order (by subset, then by choice), without
/// duplicates and without `cf`.
///
/// `ecs` are the elementary contacts of `cf` at `pose` ([`ContactOracle::elementary_contacts`]);
/// without them every relaxation of the lattice is a candidate.
pub fn candidates(
    cf: &ContactFormation,
    oracle: &dyn ContactOracle,
    pose: &Pose,
    ecs: Option<&[(PrincipalContact, Vec<ElementaryContact>)]>,
    max_subset: usize,
) -> Vec<ContactFormation> {
    let (moving, fixed) = (oracle.moving(), oracle.fixed());
    let pcs: Vec<PrincipalContact> = cf.iter().copied().collect();
    let tol = 1e-5 * oracle.length();
    let options: Vec<Vec<Option<PrincipalContact>>> = pcs
        .iter()
        .map(
            |pc| match ecs.and_then(|all| all.iter().find(|(p, _)| p == pc)) {
                Some((_, list)) => {
                    let pts: Vec<Point3<f64>> = list.iter().map(|ec| ec.point).collect();
                    local_relaxations(pc, &pts, moving, fixed, pose, tol)
                }
                None => relaxations(pc, moving, fixed),
            },
        )
        .collect();
    let mut out = Vec::new();
    let mut seen = std::collections::BTreeSet::new();
    let n = pcs.len();
    // Subsets by increasing size, so that single relaxations come first.
    let mut masks: Vec<u32> = (1..(1u32 << n.min(20))).collect();
    masks.sort_by_key(|m| (m.count_ones(), *m));
    for mask in masks {
        if mask.count_ones() as usize > max_subset {
            break;
        }
        let chosen: Vec<usize> = (0..n).filter(|i| mask & (1 << i) != 0).collect();
        // Odometer over the choices of the chosen PCs.
        let mut idx = vec![0usize; chosen.len()];
        loop {
            let mut next: Vec<PrincipalContact> = (0..n)
                .filter(|i| mask & (1 << i) == 0)
                .map(|i| pcs[i])
                .collect();
            for (k, &i) in chosen.iter().enumerate() {
                if let Some(p) = options[i][idx[k]] {
                    next.push(p);
                }
            }
            let candidate = ContactFormation::new(next);
            if candidate != *cf && seen.insert(candidate.clone()) {
                out.push(candidate);
            }
            // Advance the odometer.
            let mut k = 0;
            while k < idx.len() {
                idx[k] += 1;
                if idx[k] < options[chosen[k]].len() {
                    break;
                }
                idx[k] = 0;
                k += 1;
            }
            if k == idx.len() {
                break;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn models() -> (Polyhedron, Polyhedron) {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/models/");
        (
            Polyhedron::load(format!("{dir}cube_0.25.json")).unwrap(),
            Polyhedron::load(format!("{dir}corner.json")).unwrap(),
        )
    }

    #[test]
    fn face_face_relaxes_to_eight_edge_contacts_or_removal() {
        let (cube, corner) = models();
        let bottom = cube.feature("bottom").unwrap();
        let floor = corner.feature("floor").unwrap();
        let ff = PrincipalContact::new(PcKind::FaceFace, bottom, floor).unwrap();
        let r = relaxations(&ff, &cube, &corner);
        // Removal, 4 edges of the cube's square face, and the floor's non-flat edges.
        assert!(r[0].is_none());
        let edge_face = r
            .iter()
            .flatten()
            .filter(|p| p.kind() == PcKind::EdgeFace)
            .count();
        assert_eq!(edge_face, 4);
        let face_edge = r
            .iter()
            .flatten()
            .filter(|p| p.kind() == PcKind::FaceEdge)
            .count();
        assert_eq!(
            face_edge,
            corner.faces()[corner.face_by_name("floor").unwrap()]
                .edges()
                .len()
        );
    }

    #[test]
    fn relaxations_of_a_cf_are_recognised() {
        let (cube, corner) = models();
        let pc = |k: PcKind, m: &str, f: &str| {
            PrincipalContact::new(k, cube.feature(m).unwrap(), corner.feature(f).unwrap()).unwrap()
        };
        let ff = pc(PcKind::FaceFace, "bottom", "floor");
        let wall = pc(PcKind::FaceFace, "side_nx", "wall_x");
        let ef = pc(PcKind::EdgeFace, "bottom/side_nx", "floor");
        let vf = pc(PcKind::VertexFace, "bottom/side_nx/side_ny", "floor");
        let parent = ContactFormation::new([ff, wall]);
        let is = |c: &[PrincipalContact], max| {
            is_relaxation_of(
                &ContactFormation::new(c.iter().copied()),
                &parent,
                &cube,
                &corner,
                max,
            )
        };
        assert!(is(&[ef, wall], 1));
        assert!(is(&[wall], 1));
        assert!(is(&[], 2));
        assert!(!is(&[], 1), "two PCs changed");
        assert!(!is(&[ff, wall], 3), "the parent itself");
        assert!(!is(&[vf, wall], 3), "two lattice steps of one PC");
        assert!(!is(&[ff, wall, vf], 3), "a contact added");
    }

    #[test]
    fn candidates_include_simultaneous_relaxations() {
        let (cube, corner) = models();
        let pc = |m: &str, f: &str| {
            PrincipalContact::new(
                PcKind::FaceFace,
                cube.feature(m).unwrap(),
                corner.feature(f).unwrap(),
            )
            .unwrap()
        };
        let cf = ContactFormation::new([pc("bottom", "floor"), pc("side_nx", "wall_x")]);
        let scene = crate::contact::ContactScene::new(cube.clone(), corner.clone()).unwrap();
        let x = Pose::translation(0.125, 0.3, 0.125);
        let ecs = scene.elementary_contacts(&cf, &x);
        let single = candidates(&cf, &scene, &x, ecs.as_deref(), 1);
        let double = candidates(&cf, &scene, &x, ecs.as_deref(), 2);
        assert!(double.len() > single.len());
        // Removing both PCs reaches free space only with simultaneous relaxation.
        assert!(!single.iter().any(|c| c.is_free()));
        assert!(double.iter().any(|c| c.is_free()));
        assert!(double.iter().all(|c| c != &cf));
        // Only local relaxations: a face-edge candidate uses a fixed edge touched by the cube
        // (the corner lines), never the floor's far rim 1 m away.
        for c in &double {
            for p in c.iter().filter(|p| p.kind() == PcKind::FaceEdge) {
                let FeatureId::Edge(e) = p.fixed() else {
                    panic!()
                };
                let [a, b] = corner.edge_points(e);
                assert!(a.coords.norm().min(b.coords.norm()) < 1e-9, "{p}");
            }
        }
        // Deterministic.
        assert_eq!(double, candidates(&cf, &scene, &x, ecs.as_deref(), 2));
    }
}
