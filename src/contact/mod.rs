//! Contact primitives between the manipulated object and the environment (paper §2.1).
//!
//! * [`ElementaryContact`]: a point contact with a normal, the lowest-level description of a
//!   contact formation (Fig. 2), and the input of the Compliant Task Generator.
//! * [`PrincipalContact`] and [`PcKind`] ([`kind`]): which feature of the manipulated object
//!   touches which feature of the environment (Fig. 1); [`ContactFormation`]: a canonical set
//!   of PCs; [`degenerate`]: the touching pairs outside the six kinds.
//! * [`Constraints`]: the equality constraints a CF puts on the pose, with analytic Jacobians;
//!   [`project`] moves a pose onto a CF's manifold (Newton steps, as OMPL's ProjectedStateSpace).
//! * [`area`]: the contacting area of each principal contact and the ECs on its boundary.
//! * [`penetration`]: whether two (possibly non-convex) polyhedra overlap by more than a
//!   tolerance, touching excluded (the only user of parry, through `parry_adapter`).
//! * [`scene`]: a [`ContactScene`] — the two bodies prepared once, with the tolerances that
//!   decide when a contact holds.
//! * [`classify`](mod@classify): the CF at a pose (touching pairs reduced by the
//!   boundary-element rule; degenerate contacts and penetration reported).
//!
//! The polygon and line primitives underneath (triangulation, polygon intersection,
//! point-in-polygon, plane frames, closest points of lines, bounding boxes) are the geometry
//! kernel's, [`crate::geometry`].
//! * [`feasibility`]: the inequality checks that make a PC real, and CF compliance of a pose.
//! * [`elementary_contacts`](mod@elementary_contacts): the ECs of a CF at a pose, from the real
//!   geometry (Fig. 2), for the task generator.

pub mod area;
pub mod classify;
pub mod constraint;
pub mod degenerate;
mod elementary;
pub mod elementary_contacts;
pub mod error;
pub mod feasibility;
pub mod formation;
pub mod kind;
mod parry_adapter;
pub mod penetration;
pub mod principal;
pub mod projection;
pub mod scene;
#[cfg(test)]
mod test_models;

pub use area::{AreaError, AreaShape, ContactArea};
pub use classify::{
    Classification, DegenerateContact, DegenerateKind, PcFailure, classify, touching_formation,
    touching_formation_with,
};
pub use constraint::{Constraints, EdgeEdgeLines, perturb};
pub use elementary::ElementaryContact;
pub use elementary_contacts::{contact_areas, elementary_contacts};
pub use error::{ContactError, Side};
pub use feasibility::{Violation, check_compliance, inequality_violations, is_compliant};
pub use formation::ContactFormation;
pub use penetration::{Penetration, PenetrationSolid, SolidError, penetrates, penetration_depth};
pub use principal::{PcKind, PrincipalContact, PrincipalContactSpec};
pub use projection::{Projection, ProjectionError, ProjectionOptions, project};
pub use scene::{ContactScene, SceneError, SceneTolerances};
