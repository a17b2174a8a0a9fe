//! Contact primitives between the manipulated object and the environment (paper §2.1).
//!
//! * [`ElementaryContact`]: a point contact with a normal, the lowest-level description of a
//!   contact formation (Fig. 2), and the input of the Compliant Task Generator.

mod elementary;

pub use elementary::ElementaryContact;
