//! Degenerate contacts: the touching pairs outside the six supported principal-contact kinds
//! (vertex-vertex, vertex-edge, edge-vertex, parallel edges), which
//! [`classify`](crate::contact::classify()) reports and [`SceneError::Degenerate`] names.
//!
//! [`SceneError::Degenerate`]: crate::contact::SceneError::Degenerate

use std::fmt;

use crate::model::FeatureId;

/// A degenerate kind of contact, outside the six supported principal-contact kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum DegenerateKind {
    /// A vertex of the object on a vertex of the environment.
    VertexVertex,
    /// A vertex of the object on the interior of an environment edge.
    VertexEdge,
    /// An environment vertex on the interior of an object edge.
    EdgeVertex,
    /// Two parallel edges touching along a segment.
    ParallelEdges,
}

impl DegenerateKind {
    /// `"vertex-vertex"`, `"vertex-edge"`, `"edge-vertex"` or `"parallel edge-edge"`.
    pub fn as_str(self) -> &'static str {
        match self {
            DegenerateKind::VertexVertex => "vertex-vertex",
            DegenerateKind::VertexEdge => "vertex-edge",
            DegenerateKind::EdgeVertex => "edge-vertex",
            DegenerateKind::ParallelEdges => "parallel edge-edge",
        }
    }
}

/// A degenerate contact found at a pose: its kind and the two features.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct DegenerateContact {
    /// The kind.
    pub kind: DegenerateKind,
    /// The object's feature.
    pub moving: FeatureId,
    /// The environment's feature.
    pub fixed: FeatureId,
}

impl fmt::Display for DegenerateContact {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}({},{})", self.kind.as_str(), self.moving, self.fixed)
    }
}
