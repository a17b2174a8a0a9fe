//! [`ContactOracle`]: what graph generation needs to know about the two bodies.

use crate::contact::ContactFormation;
use crate::model::Polyhedron;
use crate::se3::Pose;

/// The geometric questions graph generation (and the planner) asks.
///
/// The contact model answers them ([`crate::contact`]); tests may answer them with a simpler
/// model. A pose is the moving object's frame relative to the fixed environment's frame.
pub trait ContactOracle {
    /// The manipulated object, in its own frame.
    fn moving(&self) -> &Polyhedron;

    /// The environment, in its own (the task) frame.
    fn fixed(&self) -> &Polyhedron;

    /// The contact formation that holds at `pose`: the principal contacts within tolerance,
    /// after the boundary-element rule. `None` when the bodies penetrate or the contact is
    /// degenerate (vertex-vertex, vertex-edge, edge-vertex), i.e. the pose is no CF's.
    fn classify(&self, pose: &Pose) -> Option<ContactFormation>;

    /// A length that sets the scale of motions (m): the moving object's size by default.
    fn length(&self) -> f64 {
        self.moving().size()
    }
}
