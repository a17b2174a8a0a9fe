//! [`ModelError`]: everything that can be wrong with a polyhedral model, as a typed error.
//!
//! Each variant names the offending face (`F…`), edge (`E…`, or its two end vertices when the
//! edge cannot be numbered yet) or vertex (`V…`) and says what is wrong, so that the message can
//! be acted on without a debugger. Indices are the ones of the input the error was found in: for
//! a JSON model, positions in its `vertices` / `faces` arrays; for an imported mesh, the vertex
//! and face numbering *after* welding and coplanar merging (the numbering of the model you would
//! get).

use std::path::PathBuf;

/// Why a polyhedral model could not be read or built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// The file could not be read.
    #[error("cannot read model file {path}: {message}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's message.
        message: String,
    },
    /// The file extension does not name a supported format.
    #[error("cannot tell the model format of {path}: use the extension .json, .obj, .stl or .off")]
    UnknownFormat {
        /// The file.
        path: PathBuf,
    },
    /// The text is not a model in the given format (syntax error).
    #[error("{format} parse error{}: {message}", line.map(|l| format!(" at line {l}")).unwrap_or_default())]
    Parse {
        /// `"JSON"`, `"OBJ"`, `"STL"` or `"OFF"`.
        format: &'static str,
        /// The 1-based line, when known.
        line: Option<usize>,
        /// What the parser did not accept.
        message: String,
    },
    /// The input is larger than [`ModelLimits::max_input_bytes`](super::ModelLimits).
    #[error("model input is {bytes} bytes, more than the limit of {max} bytes")]
    InputTooLarge {
        /// Size of the input.
        bytes: usize,
        /// The limit.
        max: usize,
    },
    /// More vertices than [`ModelLimits::max_vertices`](super::ModelLimits).
    #[error(
        "model has {count} vertices, more than the limit of {max}; simplify the mesh or raise ModelLimits::max_vertices"
    )]
    TooManyVertices {
        /// Number of vertices.
        count: usize,
        /// The limit.
        max: usize,
    },
    /// More faces than [`ModelLimits::max_faces`](super::ModelLimits).
    #[error(
        "model has {count} faces, more than the limit of {max}; simplify the mesh or raise ModelLimits::max_faces"
    )]
    TooManyFaces {
        /// Number of faces.
        count: usize,
        /// The limit.
        max: usize,
    },
    /// A face has more vertices than [`ModelLimits::max_face_vertices`](super::ModelLimits).
    #[error("face F{face} has {count} vertices, more than the limit of {max}")]
    FaceTooLarge {
        /// The face.
        face: usize,
        /// Its number of vertices.
        count: usize,
        /// The limit.
        max: usize,
    },
    /// The model has no faces at all.
    #[error("model has no faces")]
    Empty,
    /// A vertex coordinate is NaN or infinite.
    #[error("vertex V{vertex} has a non-finite coordinate {coordinates:?}")]
    NonFiniteCoordinate {
        /// The vertex.
        vertex: usize,
        /// Its coordinates as given.
        coordinates: [f64; 3],
    },
    /// A vertex coordinate exceeds [`ModelLimits::max_abs_coordinate`](super::ModelLimits).
    #[error(
        "vertex V{vertex} at {coordinates:?} lies farther than {max} m from the origin along an axis; models are in metres"
    )]
    CoordinateTooLarge {
        /// The vertex.
        vertex: usize,
        /// Its coordinates.
        coordinates: [f64; 3],
        /// The limit (m).
        max: f64,
    },
    /// A face lists fewer than three vertices.
    #[error("face F{face} has {count} vertices; a face needs at least 3")]
    TooFewFaceVertices {
        /// The face.
        face: usize,
        /// Its number of vertices.
        count: usize,
    },
    /// A face refers to a vertex that does not exist.
    #[error("face F{face} refers to vertex index {index}, but the model has only {vertex_count} vertices (V0..V{})", vertex_count.saturating_sub(1))]
    VertexIndexOutOfRange {
        /// The face.
        face: usize,
        /// The bad index.
        index: usize,
        /// Number of vertices in the model.
        vertex_count: usize,
    },
    /// A face visits the same vertex twice.
    #[error(
        "face F{face} visits vertex V{vertex} more than once; a face boundary must be a simple loop"
    )]
    RepeatedFaceVertex {
        /// The face.
        face: usize,
        /// The repeated vertex.
        vertex: usize,
    },
    /// A vertex is not used by any face.
    #[error("vertex V{vertex} is not used by any face; remove it")]
    UnusedVertex {
        /// The vertex.
        vertex: usize,
    },
    /// A face's vertices are (nearly) collinear: it has no well-defined plane.
    #[error(
        "face F{face} is degenerate: its vertices are collinear or it has (almost) no area ({area:e} m²)"
    )]
    DegenerateFace {
        /// The face.
        face: usize,
        /// Its area.
        area: f64,
    },
    /// A face's vertices do not lie in one plane.
    #[error(
        "face F{face} is not planar: vertex V{vertex} is {distance:e} m from the face's best plane (tolerance {tolerance:e} m)"
    )]
    NonPlanarFace {
        /// The face.
        face: usize,
        /// The vertex farthest from the plane.
        vertex: usize,
        /// Its distance from the plane.
        distance: f64,
        /// The tolerance used.
        tolerance: f64,
    },
    /// A face's boundary crosses or touches itself.
    #[error("face F{face} is self-intersecting: its boundary edges V{}–V{} and V{}–V{} meet", edges[0].0, edges[0].1, edges[1].0, edges[1].1)]
    SelfIntersectingFace {
        /// The face.
        face: usize,
        /// The two boundary edges (as vertex pairs) that meet.
        edges: [(usize, usize); 2],
    },
    /// An edge is used by only one face: the surface has a hole.
    #[error("the mesh is open: edge E{edge} (V{}–V{}) of face F{face} has no neighbouring face", vertices[0], vertices[1])]
    OpenEdge {
        /// The edge.
        edge: usize,
        /// Its end vertices.
        vertices: [usize; 2],
        /// The only face using it.
        face: usize,
    },
    /// An edge is used by more than two faces.
    #[error("edge E{edge} (V{}–V{}) is non-manifold: it is used by {} faces {faces:?}; each edge must join exactly two faces", vertices[0], vertices[1], faces.len())]
    NonManifoldEdge {
        /// The edge.
        edge: usize,
        /// Its end vertices.
        vertices: [usize; 2],
        /// All faces using it.
        faces: Vec<usize>,
    },
    /// Two faces traverse their common edge in the same direction.
    #[error("faces F{} and F{} have inconsistent orientation: both traverse edge E{edge} from V{} to V{}; list every face counter-clockwise seen from outside", faces[0], faces[1], vertices[0], vertices[1])]
    InconsistentOrientation {
        /// The edge.
        edge: usize,
        /// Its end vertices, in the direction both faces use.
        vertices: [usize; 2],
        /// The two faces.
        faces: [usize; 2],
    },
    /// Two faces meet back to back at an edge (a zero-thickness fin).
    #[error("faces F{} and F{} fold back onto each other at edge E{edge} (V{}–V{}): the solid has zero thickness there", faces[0], faces[1], vertices[0], vertices[1])]
    FoldedEdge {
        /// The edge.
        edge: usize,
        /// Its end vertices.
        vertices: [usize; 2],
        /// The two faces.
        faces: [usize; 2],
    },
    /// The faces around a vertex do not form a single fan (e.g. two solids touching at a point).
    #[error("vertex V{vertex} is non-manifold: its faces form {fans} separate fans instead of one")]
    NonManifoldVertex {
        /// The vertex.
        vertex: usize,
        /// How many fans its faces form.
        fans: usize,
    },
    /// A closed shell encloses negative volume: its faces are listed clockwise.
    #[error(
        "shell {shell} (containing face F{face}) is oriented inward (signed volume {volume:e} m³); list faces counter-clockwise seen from outside, i.e. reverse every face"
    )]
    InwardOrientation {
        /// Index of the shell (connected component of faces), in order of its first face.
        shell: usize,
        /// Its first face.
        face: usize,
        /// Its signed volume.
        volume: f64,
    },
    /// A closed shell encloses (almost) no volume.
    #[error("shell {shell} (containing face F{face}) encloses no volume ({volume:e} m³)")]
    ZeroVolume {
        /// Index of the shell.
        shell: usize,
        /// Its first face.
        face: usize,
        /// Its signed volume.
        volume: f64,
    },
    /// A face name refers to a face that does not exist.
    #[error(
        "face name {name:?} refers to face index {face}, but the model has only {face_count} faces"
    )]
    FaceNameOutOfRange {
        /// The name.
        name: String,
        /// The bad face index.
        face: usize,
        /// Number of faces.
        face_count: usize,
    },
    /// A face name is not acceptable.
    #[error("face name {name:?} is invalid: {reason}")]
    InvalidFaceName {
        /// The name.
        name: String,
        /// Why.
        reason: String,
    },
    /// One face was given two names.
    #[error(
        "face F{face} has two names, {first:?} and {second:?}; give each face at most one name"
    )]
    DuplicateFaceName {
        /// The face.
        face: usize,
        /// One name.
        first: String,
        /// The other name.
        second: String,
    },
    /// A feature id or name does not name a feature of this model.
    #[error("unknown feature {query:?}: {reason}")]
    UnknownFeature {
        /// What was asked for.
        query: String,
        /// Why it is not a feature (out of range, unknown name, …), with the valid choices.
        reason: String,
    },
}
