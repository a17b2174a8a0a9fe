//! Fixture models shared by the contact tests.

use crate::model::Polyhedron;

/// The 0.25 m cube, origin at its centre (faces bottom F0, top F1, side_ny F2, side_px F3,
/// side_py F4, side_nx F5).
pub fn cube() -> Polyhedron {
    Polyhedron::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/fixtures/models/cube_0.25.json"
    ))
    .expect("cube fixture")
}

/// The corner: floor z = 0, wall_x x = 0, wall_y y = 0, free space x, y, z > 0.
pub fn corner() -> Polyhedron {
    Polyhedron::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/fixtures/models/corner.json"
    ))
    .expect("corner fixture")
}
