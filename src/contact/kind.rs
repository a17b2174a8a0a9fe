//! [`PcKind`]: the six non-degenerate kinds of principal contact (paper §2.1, Fig. 1), with
//! their dimensions and equation counts. Parsing (which can fail with a
//! [`ContactError`](super::ContactError)) lives with [`PrincipalContact`](super::PrincipalContact)
//! in [`principal`](super::principal), so this module depends on nothing else in `contact`.

use std::fmt;

/// The kind of a non-degenerate principal contact, moving-object feature first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum PcKind {
    /// A face of the moving object against a face of the environment (3 equations).
    FaceFace,
    /// A face of the moving object against an edge of the environment (2).
    FaceEdge,
    /// An edge of the moving object against a face of the environment (2).
    EdgeFace,
    /// A face of the moving object against a vertex of the environment (1).
    FaceVertex,
    /// A vertex of the moving object against a face of the environment (1).
    VertexFace,
    /// An edge of the moving object against an edge of the environment, crossing (1).
    EdgeEdge,
}

impl PcKind {
    /// The six kinds, in canonical order.
    pub const ALL: [PcKind; 6] = [
        PcKind::FaceFace,
        PcKind::FaceEdge,
        PcKind::EdgeFace,
        PcKind::FaceVertex,
        PcKind::VertexFace,
        PcKind::EdgeEdge,
    ];

    /// The string form: `"face-face"`, `"edge-face"`, ….
    pub fn as_str(self) -> &'static str {
        match self {
            PcKind::FaceFace => "face-face",
            PcKind::FaceEdge => "face-edge",
            PcKind::EdgeFace => "edge-face",
            PcKind::FaceVertex => "face-vertex",
            PcKind::VertexFace => "vertex-face",
            PcKind::EdgeEdge => "edge-edge",
        }
    }

    /// The feature dimensions `(moving, fixed)`: 2 face, 1 edge, 0 vertex.
    pub fn dimensions(self) -> (usize, usize) {
        match self {
            PcKind::FaceFace => (2, 2),
            PcKind::FaceEdge => (2, 1),
            PcKind::EdgeFace => (1, 2),
            PcKind::FaceVertex => (2, 0),
            PcKind::VertexFace => (0, 2),
            PcKind::EdgeEdge => (1, 1),
        }
    }

    /// The number of scalar equality constraints the PC puts on the pose (DESIGN §11):
    /// `dim(moving) + dim(fixed) − 1`.
    pub fn equations(self) -> usize {
        let (a, b) = self.dimensions();
        a + b - 1
    }
}

impl fmt::Display for PcKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}
