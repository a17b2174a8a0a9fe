//! Is a pose compliant with a contact formation? The inequality checks of DESIGN.md §3/§11.
//!
//! The equality constraints of a CF ([`Constraints`]) only say that the features' *carriers*
//! touch: a vertex on the face's *plane*, an edge on the *line* of the other edge. A PC holds
//! in the real sense only when, in addition (`ε`, `α` the scene's distance and angle
//! tolerances, see [`crate::contact::scene`]):
//!
//! * **face-face**: the outward normals face each other (the equations alone also hold with
//!   the object on the wrong side of the face; with every vertex on the plane within `ε`, facing
//!   normals are anti-parallel to within about `2ε / width`), and the two polygons overlap with
//!   positive area;
//! * **edge-face / face-edge**: the edge overlaps the face in a segment longer than `ε`, away
//!   from the face's boundary;
//! * **vertex-face / face-vertex**: the vertex lies inside the face polygon, farther than `ε`
//!   from its boundary (on the boundary it would be a different, lower or degenerate PC);
//! * **edge-edge**: the edges are not parallel and their crossing lies strictly inside both
//!   segments;
//!
//! and for the CF as a whole the object does not penetrate the environment by more than the
//! penetration tolerance. These are the [`inequality_violations`]. A pose is
//! [*compliant*](check_compliance) with the CF when moreover *no other* contact holds:
//! [`classify`](crate::contact::classify::classify) gives exactly that CF and no degenerate
//! contact. Flat edges (between coplanar faces) are not features: a PC naming one is violated
//! with [`PcFailure::NotAFeature`], and their points count as interior to the faces.

use std::fmt;

use crate::model::FeatureId;
use crate::se3::Pose;

use super::classify::{
    DegenerateContact, PcFailure, classify, edge_edge, edge_on_face, face_on_face, vertex_on_face,
};
use super::constraint::Constraints;
use super::error::ContactError;
use super::formation::ContactFormation;
use super::principal::{PcKind, PrincipalContact};
use super::scene::{
    ContactScene, Placed, SceneError, check_pose, is_contact_edge, is_contact_vertex,
};

/// One reason a pose is not compliant with a CF.
#[derive(Debug, Clone, PartialEq)]
pub enum Violation {
    /// The PC's equality constraints are violated by more than the distance tolerance.
    Equality {
        /// The principal contact.
        pc: PrincipalContact,
        /// The largest absolute residual of its equations (m).
        residual: f64,
    },
    /// An inequality of the PC fails.
    Inequality {
        /// The principal contact.
        pc: PrincipalContact,
        /// What fails.
        failure: PcFailure,
    },
    /// The object penetrates the environment.
    Penetration {
        /// The depth found (m).
        depth: f64,
    },
    /// The pose is in a different contact formation (other PCs hold, or a degenerate contact).
    OtherContacts {
        /// The CF the pose classifies as.
        classified: ContactFormation,
        /// Degenerate contacts at the pose.
        degenerate: Vec<DegenerateContact>,
    },
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Violation::Equality { pc, residual } => {
                write!(f, "{pc}: equality residual {residual:.3e} m")
            }
            Violation::Inequality { pc, failure } => write!(f, "{pc}: {failure}"),
            Violation::Penetration { depth } => write!(f, "penetration by {depth:.3e} m"),
            Violation::OtherContacts {
                classified,
                degenerate,
            } => {
                write!(f, "the pose is in {classified}")?;
                for d in degenerate {
                    write!(f, ", degenerate {d}")?;
                }
                Ok(())
            }
        }
    }
}

/// The inequality check of one PC at placed geometry (equalities included as far as the pair
/// test needs them).
fn pc_inequality(
    a: &Placed,
    b: &Placed,
    pc: &PrincipalContact,
    tol: f64,
    angle: f64,
) -> Result<(), PcFailure> {
    let feature = |m: &crate::model::Polyhedron, id: FeatureId| match id {
        FeatureId::Edge(e) => is_contact_edge(m, e),
        FeatureId::Vertex(v) => is_contact_vertex(m, v),
        FeatureId::Face(_) => true,
    };
    if !feature(a.model, pc.moving()) || !feature(b.model, pc.fixed()) {
        return Err(PcFailure::NotAFeature);
    }
    let (m, f) = (pc.moving().index(), pc.fixed().index());
    match pc.kind() {
        PcKind::FaceFace => face_on_face(a, m, b, f, tol),
        PcKind::EdgeFace => edge_on_face(a.edge_points(m), b, f, tol),
        PcKind::FaceEdge => edge_on_face(b.edge_points(f), a, m, tol),
        PcKind::VertexFace => vertex_on_face(&a.pos[m], b, f, tol),
        PcKind::FaceVertex => vertex_on_face(&b.pos[f], a, m, tol),
        PcKind::EdgeEdge => edge_edge(a.edge_points(m), b.edge_points(f), tol, angle),
    }
}

/// The equality and inequality violations of each PC of `cf` at `pose`, and penetration —
/// everything but "no other contact holds" (see the module docs). Empty when the pose
/// satisfies them all.
///
/// Fails on a non-finite pose and on features not in the scene's models.
pub fn inequality_violations(
    scene: &ContactScene,
    cf: &ContactFormation,
    pose: &Pose,
) -> Result<Vec<Violation>, SceneError> {
    check_pose(pose)?;
    cf.check_against(scene.moving(), scene.fixed())?;
    let a = Placed::new(scene.moving(), pose);
    let b = scene.fixed_placed();
    let (tol, angle) = (scene.distance_tolerance(), scene.angle_tolerance());
    let mut out = Vec::new();
    for pc in cf {
        let single = ContactFormation::new([*pc]);
        let c = Constraints::new(&single, scene.moving(), scene.fixed())?;
        match c.residual(pose) {
            Ok(r) => {
                let residual = r.amax();
                if residual.is_nan() || residual > tol {
                    out.push(Violation::Equality { pc: *pc, residual });
                }
            }
            Err(ContactError::ParallelEdges { .. }) => {}
            Err(e) => return Err(e.into()),
        }
        if let Err(failure) = pc_inequality(&a, &b, pc, tol, angle) {
            out.push(Violation::Inequality { pc: *pc, failure });
        }
    }
    let p = scene.penetration(pose);
    if p.penetrates {
        out.push(Violation::Penetration { depth: p.depth });
    }
    Ok(out)
}

/// Every reason `pose` is not compliant with `cf`: the [`inequality_violations`] and, when the
/// pose classifies differently, [`Violation::OtherContacts`]. Empty when the pose is
/// CF-compliant.
pub fn check_compliance(
    scene: &ContactScene,
    cf: &ContactFormation,
    pose: &Pose,
) -> Result<Vec<Violation>, SceneError> {
    let mut out = inequality_violations(scene, cf, pose)?;
    let c = classify(scene, pose)?;
    if &c.cf != cf || c.is_degenerate() {
        out.push(Violation::OtherContacts {
            classified: c.cf,
            degenerate: c.degenerate,
        });
    }
    Ok(out)
}

/// Whether `pose` is compliant with `cf` (no [`check_compliance`] violation).
pub fn is_compliant(
    scene: &ContactScene,
    cf: &ContactFormation,
    pose: &Pose,
) -> Result<bool, SceneError> {
    Ok(check_compliance(scene, cf, pose)?.is_empty())
}

#[cfg(test)]
mod tests;
