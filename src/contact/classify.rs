//! Classification: which contact formation holds at a pose (paper §2.1; DESIGN.md §3).
//!
//! [`classify`] answers "in which CF is the object at pose `X`?" in three steps.
//!
//! **1. Touching pairs.** Every pair (feature `a` of the object A, feature `b` of the
//! environment B) is tested for touching *through the relative interiors* of both features:
//! there must be contact points that are interior to `a` and interior to `b`. With the scene's
//! distance tolerance `ε` and angle tolerance `α` ([`ContactScene`]):
//!
//! | pair            | test                                                                                   |
//! |-----------------|----------------------------------------------------------------------------------------|
//! | face-face       | normals facing each other, every vertex of `a` within `ε` of `b`'s plane (so the normals are anti-parallel to within about `2ε / width`), the two polygons overlap with positive area (pieces thinner than `ε` discarded) |
//! | edge-face       | both end points within `ε` of the face's plane, a piece of the edge longer than `ε` lies inside the face, away (> `ε`) from its boundary |
//! | vertex-face     | the vertex within `ε` of the plane, inside the polygon and farther than `ε` from its boundary |
//! | edge-edge       | not parallel (`sin` of the angle > `α`), the lines within `ε`, the crossing farther than `ε` from all four end points |
//! | face-edge, face-vertex | as edge-face, vertex-face with the roles swapped                                 |
//! | vertex-vertex   | within `ε` (degenerate)                                                                |
//! | vertex-edge, edge-vertex | within `ε` of the segment, farther than `ε` from its end points (degenerate)   |
//! | parallel edges  | collinear within `ε`, overlapping over more than `ε` (degenerate: neither edge-edge nor one of the six kinds) |
//!
//! The angle tolerance `α` only decides when two edges are parallel. It defaults to `1e-6` rad,
//! matching the relative distance tolerance `1e-6·L`: nearly parallel edges (`sin ≤ α`) that
//! touch are then within about `α·L ≈ ε` of each other along their overlap, so they are
//! reported as a degenerate parallel contact rather than missed.
//!
//! "Boundary" means the boundary made of *feature* edges: flat edges (between coplanar faces
//! of a split face) are not features and a point on them is interior to both faces (see
//! [`scene`](crate::contact::scene)).
//!
//! **2. Boundary-element rule.** A principal contact joins elements that are not boundary
//! elements of other contacting elements (paper §2.1). When a cube's bottom face lies on the
//! floor, the bottom's four edges and four vertices also touch the floor, and the floor's edges
//! may touch the cube's edges; only face-face(bottom, floor) is a PC. Implemented as: with
//! `cl(x)` the feature `x` together with its transitive boundary (a face's edges and vertices,
//! an edge's end vertices), a touching pair `(a, b)` is **dropped** when there is another
//! touching pair `(a', b')` with `a ∈ cl(a')`, `b ∈ cl(b')` and `dim a' + dim b' > dim a +
//! dim b` (the last condition is automatic except across flat edges, below). So a vertex-face pair is dropped when an edge or face containing the
//! vertex touches the same face; an edge-edge crossing of two edges of faces in face-face
//! contact is dropped; a face's edge lying on a face is an edge-face PC only when neither face
//! next to the edge is in face contact with that face. The pairs are tested through interiors
//! (step 1), so a vertex touching an edge's interior is a vertex-edge pair, never an edge-edge
//! or vertex-face pair.
//!
//! *Flat edges.* For a face, `cl` is taken over its whole planar region: the closures of all
//! faces joined to it by chains of flat edges. So a peg's bottom edge lying exactly on the flat
//! edge between two coplanar top pieces, while the bottom face rests on one of them, is
//! absorbed by that face-face PC; but a face resting *across* two coplanar pieces keeps one
//! face-face PC with each (same dimension: neither absorbs the other).
//!
//! **3. Degenerate contacts.** Surviving vertex-vertex, vertex-edge, edge-vertex and
//! parallel-edge pairs are not principal contacts of the six supported kinds; they are listed in
//! [`Classification::degenerate`] (never silently dropped or turned into something else), and
//! [`Classification::regular`] turns them into an error.
//!
//! The penetration test of the scene is run as well ([`Classification::penetration`]): a pose
//! with penetration has no CF in the paper's sense, but its touching set is still reported.

mod broad_phase;
mod pairs;
mod result;
mod rule;

use crate::se3::Pose;

use super::formation::ContactFormation;
use super::principal::PrincipalContact;
use super::scene::{ContactScene, SceneError, check_pose};

pub use super::degenerate::{DegenerateContact, DegenerateKind};
pub(crate) use broad_phase::FeatureBoxes;
use broad_phase::{TouchClass, touching_pairs_scene, with_scratch};
pub(crate) use pairs::{edge_edge, edge_on_face, face_on_face, vertex_on_face};
pub use result::{Classification, PcFailure};
use rule::reduce_into;

/// The CF at `pose` (see the module docs). Fails only on a non-finite pose.
pub fn classify(scene: &ContactScene, pose: &Pose) -> Result<Classification, SceneError> {
    let (cf, degenerate) = touching_formation(scene, pose)?;
    Ok(Classification {
        cf,
        degenerate,
        penetration: scene.penetration(pose),
    })
}

/// Steps 1–3 of [`classify`] without the penetration test (which costs about as much as the
/// rest): the PCs that hold at `pose` and the degenerate contacts (sorted). For callers that
/// only need the penetration test when the CF is one they want. Fails only on a non-finite
/// pose.
pub fn touching_formation(
    scene: &ContactScene,
    pose: &Pose,
) -> Result<(ContactFormation, Vec<DegenerateContact>), SceneError> {
    touching_formation_with(
        scene,
        pose,
        scene.distance_tolerance(),
        scene.angle_tolerance(),
    )
}

/// [`touching_formation`] with the distance tolerance `tol` (m) and the angle tolerance `angle`
/// (rad) given instead of the scene's. With a tolerance larger than the scene's it answers
/// "which CF holds if every pair closer than `tol` counts as touching?": a pose is a *robust*
/// pose of its CF when the answer is still that CF at a tolerance well above the scene's (every
/// pair not in the CF is clear by more than `tol`, every PC touches through interiors farther
/// than `tol` from their boundaries). Fails only on a non-finite pose.
pub fn touching_formation_with(
    scene: &ContactScene,
    pose: &Pose,
    tol: f64,
    angle: f64,
) -> Result<(ContactFormation, Vec<DegenerateContact>), SceneError> {
    check_pose(pose)?;
    let b = scene.fixed_placed();
    with_scratch(|scratch| {
        touching_pairs_scene(
            scene.moving(),
            pose,
            &b,
            scene.fixed_boxes(),
            scene.closures(),
            tol,
            angle,
            scratch,
        );
        let (cl_a, cl_b) = scene.closures();
        reduce_into(cl_a, cl_b, &scratch.touches, &mut scratch.kept);
        let mut pcs = Vec::with_capacity(scratch.kept.len());
        let mut degenerate = Vec::new();
        for t in &scratch.kept {
            match t.class {
                TouchClass::Pc(kind) => pcs.push(PrincipalContact::new(kind, t.moving, t.fixed)?),
                TouchClass::Degenerate(kind) => degenerate.push(DegenerateContact {
                    kind,
                    moving: t.moving,
                    fixed: t.fixed,
                }),
            }
        }
        degenerate.sort();
        Ok((ContactFormation::new(pcs), degenerate))
    })
}

#[cfg(test)]
mod tests;
