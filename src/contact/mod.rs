//! Contact primitives between the manipulated object and the environment (paper §2.1).
//!
//! * [`ElementaryContact`]: a point contact with a normal, the lowest-level description of a
//!   contact formation (Fig. 2), and the input of the Compliant Task Generator.
//! * [`area`]: the contacting area of each principal contact and the ECs on its boundary.
//! * [`penetration`]: whether two (possibly non-convex) polyhedra overlap by more than a
//!   tolerance, touching excluded.

pub mod area;
mod elementary;
mod parry_adapter;
pub mod penetration;

pub use area::{AreaError, AreaShape, ContactArea};
pub use elementary::ElementaryContact;
pub use penetration::{Penetration, PenetrationSolid, SolidError, penetration_depth};
