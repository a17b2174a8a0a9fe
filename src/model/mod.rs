//! Polyhedral models: faces, edges, vertices, validation and import (paper §2.1).
//!
//! The paper's contact model is built from the *features* of two polyhedra — their faces,
//! edges and vertices — so this module turns a description of a solid into a checked boundary
//! representation with deterministic feature ids:
//!
//! ```text
//! JSON ──────────────────────────────► PolyhedronData ──validate──► Polyhedron
//! OBJ / STL / OFF ──parse──► raw mesh ──weld, merge coplanar (STL: snap)──┘   (faces, edges, vertices)
//! ```
//!
//! * [`PolyhedronData`] is the file form (`vertices`, `faces` as counter-clockwise loops seen
//!   from outside, optional `face_names`); see [`data`] for the exact JSON.
//! * [`Polyhedron`] is the validated solid. Each [`Face`] has its outward unit normal `n` and
//!   offset `d` (plane `n·x = d`), its boundary loop and edges, area and centroid; each [`Edge`]
//!   its two end vertices, its two faces and its [`Convexity`]; each [`Vertex`] its incident
//!   edges and faces. Features are named by [`FeatureId`] (`F3`, `E7`, `V0`), or a face by its
//!   name through [`Polyhedron::feature`].
//! * [`validate`] lists every check, and [`ModelError`] has one variant per problem, naming the
//!   offending element. [`ModelLimits`] bounds the size and [`Tolerances`] the accuracy.
//! * [`import`] reads OBJ, STL (ASCII/binary) and OFF, and [`merge`] explains how triangles are
//!   merged back into polygonal faces, and [`snap`] how an STL's `f32` vertices are put back
//!   onto their face planes; [`export`] writes the three formats; [`LengthUnit`] scales a file
//!   written in mm, cm or inches to metres.
//! * [`relabel`] matches the features of two models of one solid by geometry and renumbers
//!   one like the other ([`Polyhedron::relabelled_like`]): a mesh export of a planned model
//!   gets the plan's feature ids and face names back.
//!
//! ## Decisions
//!
//! **Faces are simple polygons** (one boundary loop, convex or not, no holes). A planar region
//! with a hole — the top of a block with a through-hole is an annulus — is represented by
//! several simple faces in the same plane, joined by edges classified [`Convexity::Flat`]. The
//! fixtures split an annulus into four convex trapezoids; the importer's merge produces whatever
//! simple pieces its disk-growing rule yields. Consumers that want "the whole planar region"
//! can join faces across flat edges; consumers that need convex faces (contact polygons) get
//! simple, mostly convex pieces.
//!
//! **An environment is one `Polyhedron`**, which may consist of several disjoint closed shells
//! ([`Polyhedron::shells`]), each outward oriented. Feature ids run over all shells. Cavities
//! (inward shells) are rejected.
//!
//! **Non-convex solids are fine**: faces may be non-convex polygons (an L-block's side), edges
//! may be concave. The contact model's non-penetration test will need a convex decomposition
//! or a tri-mesh of such a solid; that is not done here.

pub mod data;
pub mod error;
pub mod export;
pub mod feature;
pub mod geometry;
pub mod import;
pub mod limits;
pub mod merge;
pub mod polyhedron;
pub mod relabel;
pub mod shapes;
pub mod snap;
pub mod topology;
pub mod units;
pub mod validate;

#[cfg(test)]
mod tests;

pub use data::PolyhedronData;
pub use error::ModelError;
pub use feature::{FeatureId, ParseFeatureIdError};
pub use geometry::Aabb;
pub use import::ModelFormat;
pub use limits::{ModelLimits, ModelOptions, Tolerances};
pub use polyhedron::Polyhedron;
pub use relabel::FeatureMatch;
pub use shapes::regular_prism;
pub use topology::{Convexity, Edge, Face, Vertex};
pub use units::LengthUnit;
