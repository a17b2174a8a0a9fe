//! [`ModelLimits`] (how big a model may be) and [`Tolerances`] (how exact it must be).
//!
//! Every tolerance is *relative*: it is multiplied by the model's characteristic size (the
//! diagonal of its bounding box, [`Polyhedron::size`](super::Polyhedron::size)), so a model in
//! millimetres-sized metres and one of several metres are judged alike. The defaults suit models
//! written by hand or by a CAD exporter in `f64`; meshes stored in `f32` (STL) carry ~1e-7
//! relative noise, and mesh files are often written with 6–7 significant digits (OBJ, OFF from
//! CAD), which is why the importers use
//! [`Tolerances::for_import`].

/// Size limits a model must respect; they bound the work any later stage does on it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelLimits {
    /// Maximum number of vertices (after welding/merging). Default 10 000.
    pub max_vertices: usize,
    /// Maximum number of faces (after merging). Default 20 000.
    pub max_faces: usize,
    /// Maximum number of vertices of one face. Default 1 000.
    pub max_face_vertices: usize,
    /// Maximum absolute value of any coordinate, in metres. Default 1e4.
    pub max_abs_coordinate: f64,
    /// Maximum size in bytes of a file or text to parse. Default 64 MiB.
    pub max_input_bytes: usize,
}

impl Default for ModelLimits {
    fn default() -> Self {
        Self {
            max_vertices: 10_000,
            max_faces: 20_000,
            max_face_vertices: 1_000,
            max_abs_coordinate: 1e4,
            max_input_bytes: 64 << 20,
        }
    }
}

/// Geometric tolerances, each relative to the model's characteristic size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// A face is non-planar when a vertex is farther than `planarity · size` from its plane.
    /// Default 1e-9.
    pub planarity: f64,
    /// A face is degenerate (collinear) when twice its area divided by its perimeter — about
    /// its width — is below `degeneracy · size`. Default 1e-9.
    pub degeneracy: f64,
    /// Importers merge two adjacent faces when every vertex of one is within
    /// `coplanarity · size` of the other's plane. Default 1e-9 (1e-6 for imports).
    pub coplanarity: f64,
    /// An edge is *flat* when the sine of the angle between its faces' normals is below this
    /// (absolute, radians). Default 1e-9 (1e-6 for imports).
    pub flat_angle: f64,
    /// A shell has zero volume when `|volume| ≤ volume · size³`. Default 1e-12.
    pub volume: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self {
            planarity: 1e-9,
            degeneracy: 1e-9,
            coplanarity: 1e-9,
            flat_angle: 1e-9,
            volume: 1e-12,
        }
    }
}

impl Tolerances {
    /// Tolerances for meshes (STL's `f32`, OBJ/OFF written to a few digits): planarity, coplanarity and
    /// flatness loosened to 1e-6 so that merged triangles of one CAD face count as one plane.
    pub fn for_import() -> Self {
        Self {
            planarity: 1e-6,
            coplanarity: 1e-6,
            flat_angle: 1e-6,
            ..Self::default()
        }
    }
}

/// Limits and tolerances used when building a [`Polyhedron`](super::Polyhedron).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ModelOptions {
    /// Size limits.
    pub limits: ModelLimits,
    /// Geometric tolerances.
    pub tolerances: Tolerances,
}

impl ModelOptions {
    /// Default limits with [`Tolerances::for_import`].
    pub fn for_import() -> Self {
        Self {
            limits: ModelLimits::default(),
            tolerances: Tolerances::for_import(),
        }
    }
}
