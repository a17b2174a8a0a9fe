//! The geometry kernel: the small computational-geometry primitives that the model
//! ([`crate::model`]), the contact model ([`crate::contact`]) and the simulator
//! ([`crate::sim`]) share, one implementation each (a file per query, in the style of parry).
//!
//! | query | module |
//! |---|---|
//! | axis-aligned bounding boxes and their overlap | [`aabb`] |
//! | Newell normal, perimeter, centroid, signed area, loop cleaning of polygons | [`polygon`] |
//! | point-in-polygon (crossing number) and distance to a polygon's boundary | [`polygon`] |
//! | triangulation of simple polygons by ear clipping | [`triangulate`](mod@triangulate) |
//! | the intersection of two simple polygons as boundary loops | [`overlay`] |
//! | an orthonormal basis of a plane, 2-D coordinates in it | [`plane`] |
//! | closest points of two lines | [`lines`] |
//! | the distance from a point to a segment | [`segment`] |
//! | finiteness of a rigid transform (a pose) | [`finite`] |
//!
//! # Conventions
//!
//! * `f64`, SI units (m). Every function works in whatever single frame its inputs share; the
//!   caller maps features into a common frame first (the environment frame in the contact
//!   model).
//! * Points are [`nalgebra`] points. [`parry3d_f64`] (which speaks glam types) is used only in
//!   `contact::parry_adapter` for its oriented tri-mesh; these primitives are small enough that
//!   converting to parry's types would cost more than computing them here. The box overlap test
//!   has parry's `Aabb::intersects` semantics (closed boxes: touching boxes meet).
//! * Thresholds are **named** and **relative to a scale the caller gives**: a length tolerance
//!   is passed in metres by the caller (usually `1e-6·L` for a model of size `L`), a purely
//!   numerical guard is a named dimensionless constant multiplied by the natural scale of the
//!   query (the squared size of a polygon for an ear's turn, the product of the direction
//!   lengths for a cross product): [`triangulate::EAR_TURN`], [`lines::PARALLEL_SINE`].
//! * Nothing here allocates in a per-point query: the point-in-polygon and distance tests take
//!   the polygon as an iterator of vertices, so a caller can feed projected points without
//!   collecting them.

pub mod aabb;
pub mod finite;
pub mod lines;
pub mod overlay;
pub mod plane;
pub mod polygon;
pub mod segment;
pub mod triangulate;

#[cfg(test)]
pub(crate) mod test_shapes;

pub use aabb::Aabb;
pub use finite::is_finite_isometry;
pub use lines::{LinePair, PARALLEL_SINE, closest_points_of_lines};
pub use overlay::intersect_polygons;
pub use plane::{PlaneFrame, plane_basis};
pub use polygon::{
    PolygonLocation, clean_loop_indices, locate_in_polygon, newell, perimeter, point_in_polygon,
    polygon_centroid, signed_area,
};
pub use segment::point_segment_distance;
pub use triangulate::{EAR_TURN, triangulate};
