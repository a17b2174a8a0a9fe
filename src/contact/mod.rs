//! Contact primitives between the manipulated object and the environment (paper §2.1).
//!
//! * [`ElementaryContact`]: a point contact with a normal, the lowest-level description of a
//!   contact formation (Fig. 2), and the input of the Compliant Task Generator.
//! * [`area`]: the contacting area of each principal contact and the ECs on its boundary.

pub mod area;
mod elementary;

pub use area::{AreaError, AreaShape, ContactArea};
pub use elementary::ElementaryContact;
