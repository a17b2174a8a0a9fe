//! Hand-built contact situations for the generator's tests: a 0.25 m cube against the three
//! perpendicular faces of a corner (floor z = 0, walls x = 0 and y = 0), the paper's
//! experiment (§7.2). Test-only; the real elementary contacts come from the contact model.

use nalgebra::{Point3, Translation3, UnitQuaternion, Vector3};

use super::PathPoint;
use crate::contact::ElementaryContact;
use crate::se3::Pose;

/// Half the cube's edge (m).
pub(crate) const H: f64 = 0.125;

/// The eight vertices of the cube in its own frame (origin at its centre).
pub(crate) fn cube_vertices() -> [Point3<f64>; 8] {
    let mut v = [Point3::origin(); 8];
    for (k, p) in v.iter_mut().enumerate() {
        let s = |bit: usize| if k & (1 << bit) != 0 { H } else { -H };
        *p = Point3::new(s(0), s(1), s(2));
    }
    v
}

/// The corner's three planes as (normal into free space, offset).
fn corner_planes() -> [Vector3<f64>; 3] {
    [Vector3::z(), Vector3::x(), Vector3::y()]
}

/// The elementary contacts of the cube at `pose` against the corner: one EC at each cube
/// vertex that lies on a corner plane (within 1 µm), with that plane's normal. For a convex
/// object against unbounded planes, those vertices are exactly the boundary points of each
/// contacting area (a vertex, an edge's two ends, a face's four corners).
pub(crate) fn cube_corner_contacts(pose: &Pose) -> Vec<ElementaryContact> {
    let mut ecs = Vec::new();
    for n in corner_planes() {
        for v in cube_vertices() {
            let p = pose * v;
            if p.coords.dot(&n).abs() < 1e-6 {
                ecs.push(ElementaryContact::new(p, n).unwrap());
            }
        }
    }
    ecs
}

/// The cube resting in the corner, touching all three faces (Table 1's CF1).
pub(crate) fn in_corner() -> Pose {
    Pose::from_parts(Translation3::new(H, H, H), UnitQuaternion::identity())
}

/// The cube rotated by `angle` about the environment axis `axis` through the point `pivot`,
/// starting from `base`.
pub(crate) fn rotated_about(
    base: &Pose,
    axis: Vector3<f64>,
    angle: f64,
    pivot: Point3<f64>,
) -> Pose {
    let r = UnitQuaternion::from_scaled_axis(axis.normalize() * angle);
    let to_pivot = Translation3::from(pivot.coords);
    to_pivot * r * to_pivot.inverse() * base
}

/// A short path through several Table 1 contact kinds, with hand-built contacts:
/// 3×face-face → (slide away from wall y) 2×face-face → (tilt about the floor-wall_x edge)
/// 1×face-face with floor plus edge contact … and a few sliding steps.
pub(crate) fn sample_path() -> Vec<PathPoint> {
    let x1 = in_corner();
    let x2 = Translation3::new(0.0, 0.02, 0.0) * x1; // leave wall y: 2×face-face
    let x3 = Translation3::new(0.0, 0.05, 0.0) * x1;
    let x4 = Translation3::new(0.02, 0.05, 0.0) * x1; // leave wall x: 1×face-face (floor)
    // Tilt about the cube's bottom edge at x = 0.02 + 0.25 (far from wall x): edge-face.
    let pivot = Point3::new(0.27, 0.0, 0.0);
    let x5 = rotated_about(&x4, Vector3::y(), 3f64.to_radians(), pivot);
    let x6 = Translation3::new(0.0, 0.03, 0.0) * x5;
    [x1, x2, x3, x4, x5, x6]
        .iter()
        .enumerate()
        .map(|(i, pose)| PathPoint {
            pose: *pose,
            cf_index: [0, 1, 1, 2, 3, 3][i],
            contacts: cube_corner_contacts(pose),
        })
        .collect()
}
