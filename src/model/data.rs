//! [`PolyhedronData`]: the plain, serialisable form of a model (the JSON file format).
//!
//! ```json
//! {
//!   "vertices": [[0,0,0], [1,0,0], [1,1,0], [0,1,0], …],
//!   "faces":    [[0,3,2,1], …],
//!   "face_names": {"floor": 0, "wall_x": 3}
//! }
//! ```
//!
//! * `vertices`: positions in metres, in the body's own frame. Their order fixes the vertex
//!   ids `V0, V1, …`; every vertex must be used by some face.
//! * `faces`: one simple polygon per face, as a loop of vertex indices listed
//!   **counter-clockwise seen from outside** the solid (right-hand rule: the thumb is the
//!   outward normal). Their order fixes the face ids `F0, F1, …`. A face may be non-convex but
//!   not have holes: a face with a hole is written as several simple faces in one plane (see the
//!   [module docs](super)).
//! * `face_names` (optional): a map from a human name to a face index. Names are unique (they are
//!   map keys), each face has at most one, and a name may not itself look like a feature id
//!   (`F3`, `E1`, `V0`) or be empty.
//!
//! Unknown keys are rejected, so a misspelt `face_names` is an error, not silently ignored.
//! Several disjoint closed shells in one file form one body (e.g. an environment of several
//! blocks).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// A model as written in a file: vertex positions, face loops and optional face names. Not yet
/// validated; [`Polyhedron::from_data`](super::Polyhedron::from_data) checks and builds it.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(
    description = "A polyhedral model: vertex positions (m), face loops (vertex indices counter-clockwise seen from outside) and optional face names (name to face index).",
    example = json!({
    "vertices": [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
    "faces": [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
    "face_names": {"bottom": 0}
}))]
pub struct PolyhedronData {
    /// Vertex positions `[x, y, z]` (m).
    pub vertices: Vec<[f64; 3]>,
    /// Face loops: vertex indices counter-clockwise seen from outside.
    pub faces: Vec<Vec<usize>>,
    /// Optional face names: name → face index.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    #[schema(nullable = false)]
    pub face_names: BTreeMap<String, usize>,
}
