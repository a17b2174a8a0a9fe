//! Rigid-body motion: poses, twists, wrenches and the Lie-group maps between them.
//!
//! The paper represents a pose as a homogeneous transform `X = [R p; 0 1]` (eq 1), a twist as
//! `t = [v; ω]` (eq 3) and a wrench as `w = [f; τ]` (eq 2). This module fixes how those are held
//! in code:
//!
//! * [`Pose`] is an `nalgebra::Isometry3<f64>`: the pose of one frame relative to another. In
//!   cfplan a bare `Pose` of the manipulated object is always *object frame relative to the
//!   environment (task) frame*.
//! * [`Twist`] and [`Wrench`] carry, besides their six coordinates, the [`Frame`] they are
//!   *expressed in* and the *reference point* they are *reduced to* (its coordinates in that
//!   frame). The velocity `v` of a twist is the velocity of the material point of the moving
//!   body that coincides with the reference point; the torque `τ` of a wrench is the moment about
//!   the reference point. Changing either is explicit: [`Twist::reduced_to`],
//!   [`Twist::expressed_in`], and the same on [`Wrench`] (KDL's `RefPoint` / `changeBase`).
//! * [`so3`] and the functions at the top of this module are the exponential and logarithm maps,
//!   [`hat`]/[`vee`] and the [`adjoint`], named as in Sophus / manif. `se3::exp` and `se3::log`
//!   use *body* coordinates: `X · exp(ξ)` moves `X` by `ξ` expressed in the moved frame, so
//!   `log(X_i⁻¹ X_{i+1})` is the body twist of eq 13.
//!
//! The pairing `w · t = f·v + τ·ω` is plain coordinate dot product once both are expressed in one
//! frame and reduced to one point ([`Wrench::power`]); it is independent of that common choice.

mod exp_log;
mod frame;
mod header;
mod jacobian;
mod pose;
mod quaternion_json;
mod screw;
pub mod so3;
mod twist;
mod wrench;

/// Proptest strategies for poses, twists and rotation vectors (for the tests of other modules).
#[cfg(test)]
pub(crate) use exp_log::tests as strategies;
pub use exp_log::{adjoint, coadjoint, exp, hat, log, vee};
pub use frame::{Frame, FrameChange, FrameError};
pub use header::Header;
pub use jacobian::{left_jacobian, right_jacobian};
pub use pose::{Pose, PoseJson, PoseJsonError, pose_distance, pose_serde};
pub use twist::Twist;
pub use wrench::Wrench;

/// `[v; ω]` or `[f; τ]` coordinates as one column.
pub type Vector6 = nalgebra::Vector6<f64>;
/// A 6×6 matrix over twist or wrench coordinates.
pub type Matrix6 = nalgebra::Matrix6<f64>;
