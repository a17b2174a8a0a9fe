//! [`Header`]: the `{stamp, frame_id}` every setpoint and telemetry record carries, in the
//! style of ROS `std_msgs/Header` (as in `geometry_msgs/PoseStamped`, `TwistStamped`,
//! `WrenchStamped`).

use serde::{Deserialize, Serialize};

use super::Frame;

/// When a record holds and in which frame its pose, twists and wrenches are expressed.
///
/// * `stamp` (s): the record's time since the start of its task. For a setpoint it is the
///   *planned* time `t` (the setpoint's own `t`; an executor that holds the stream takes it
///   later, see the setpoint's clock semantics). For a telemetry record it is the simulated
///   (or measured) time of the tick, the record's `t`.
/// * `frame_id`: the frame the record's pose is relative to and its twists and wrenches are
///   expressed in (cfplan's task frame, [`Frame::Environment`]); the reference point of each
///   twist and wrench is carried by the screw itself (`ref_point`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct Header {
    /// The record's time (s) since the start of the task.
    pub stamp: f64,
    /// The frame the record is expressed in.
    pub frame_id: Frame,
}

impl Header {
    /// A header at `stamp` in the task frame.
    pub fn task(stamp: f64) -> Self {
        Self {
            stamp,
            frame_id: Frame::Environment,
        }
    }
}
