//! The result types of classification: [`Classification`] and [`PcFailure`].

use std::fmt;

use crate::contact::degenerate::DegenerateContact;
use crate::contact::formation::ContactFormation;
use crate::contact::penetration::Penetration;
use crate::contact::scene::SceneError;

/// Why a pair of features does not touch in the sense of a principal contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PcFailure {
    /// A point that must lie on a plane is this far (m, signed) from it.
    OffPlane {
        /// The signed distance.
        distance: f64,
    },
    /// The face normals are this far (rad) from anti-parallel.
    NotAntiParallel {
        /// The angle between one normal and the negated other.
        angle: f64,
    },
    /// The vertex lies outside the face polygon.
    OutsideFace,
    /// The vertex lies on the face's boundary (a lower, degenerate or different contact).
    OnFaceBoundary,
    /// The edge or face does not overlap the face in a region of positive measure interior to
    /// it.
    NoOverlap,
    /// The two edges are parallel (no crossing point).
    ParallelEdges,
    /// The lines of the two edges are this far apart (m).
    EdgesApart {
        /// The distance between the lines.
        distance: f64,
    },
    /// The crossing of the two edges is not strictly inside both segments.
    CrossingOutside,
    /// A feature is a flat edge or a vertex with only flat edges (not a contact feature).
    NotAFeature,
}

impl fmt::Display for PcFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PcFailure::OffPlane { distance } => {
                write!(f, "a point is {distance:.3e} m off the plane")
            }
            PcFailure::NotAntiParallel { angle } => {
                write!(f, "the face normals are {angle:.3e} rad from anti-parallel")
            }
            PcFailure::OutsideFace => f.write_str("the vertex is outside the face"),
            PcFailure::OnFaceBoundary => f.write_str("the vertex is on the face's boundary"),
            PcFailure::NoOverlap => f.write_str("no overlap of positive measure"),
            PcFailure::ParallelEdges => f.write_str("the edges are parallel"),
            PcFailure::EdgesApart { distance } => write!(f, "the edges are {distance:.3e} m apart"),
            PcFailure::CrossingOutside => {
                f.write_str("the edges' crossing is not strictly inside both edges")
            }
            PcFailure::NotAFeature => f.write_str("a flat edge is not a contact feature"),
        }
    }
}

/// The contact formation that holds at a pose, with the degenerate contacts and penetration.
#[derive(Debug, Clone, PartialEq)]
pub struct Classification {
    /// The principal contacts that hold (after the boundary-element rule).
    pub cf: ContactFormation,
    /// Degenerate contacts that survived the boundary-element rule (empty for a regular pose).
    pub degenerate: Vec<DegenerateContact>,
    /// The penetration test at the pose.
    pub penetration: Penetration,
}

impl Classification {
    /// Whether some degenerate contact holds.
    pub fn is_degenerate(&self) -> bool {
        !self.degenerate.is_empty()
    }

    /// Whether the object penetrates the environment.
    pub fn penetrates(&self) -> bool {
        self.penetration.penetrates
    }

    /// Whether the pose is exactly in `cf`: the same PCs, no degenerate contact, no
    /// penetration.
    pub fn is_exactly(&self, cf: &ContactFormation) -> bool {
        &self.cf == cf && !self.is_degenerate() && !self.penetrates()
    }

    /// The CF, or [`SceneError::Degenerate`] naming the degenerate contacts.
    pub fn regular(&self) -> Result<&ContactFormation, SceneError> {
        if self.degenerate.is_empty() {
            Ok(&self.cf)
        } else {
            Err(SceneError::Degenerate(self.degenerate.clone()))
        }
    }
}
