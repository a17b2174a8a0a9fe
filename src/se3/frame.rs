//! Named coordinate frames and changes between them.

use serde::{Deserialize, Serialize};

use super::Pose;

/// A coordinate frame that a twist or wrench can be expressed in.
///
/// cfplan's task frame is [`Frame::Environment`]: setpoints, desired and measured twists and
/// wrenches are expressed there unless a type says otherwise.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum Frame {
    /// The fixed environment (the corner, the block with the hole): the task frame.
    Environment,
    /// The manipulated object's own frame (moves with the object).
    Object,
    /// The robot's base frame.
    RobotBase,
    /// The robot's flange (end of the last link).
    Flange,
    /// The wrench sensor's frame.
    Sensor,
}

/// The pose of frame `from` relative to frame `to`: what is needed to re-express a twist or a
/// wrench given in `from` in `to` coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameChange {
    /// The frame the quantities are expressed in now.
    pub from: Frame,
    /// The frame they will be expressed in.
    pub to: Frame,
    /// The pose of `from` in `to`: maps `from` coordinates of a point to `to` coordinates.
    pub pose: Pose,
}

impl FrameChange {
    /// The change with the pose of `from` in `to`.
    pub fn new(from: Frame, to: Frame, pose: Pose) -> Self {
        Self { from, to, pose }
    }

    /// The change back from `to` to `from`.
    pub fn inverse(&self) -> Self {
        Self {
            from: self.to,
            to: self.from,
            pose: self.pose.inverse(),
        }
    }
}

/// Raised when quantities in different frames are combined.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum FrameError {
    /// Two operands of one operation are expressed in different frames.
    #[error("frame mismatch: {left:?} combined with {right:?}; re-express one of them first")]
    Mismatch {
        /// The frame of the left operand.
        left: Frame,
        /// The frame of the right operand.
        right: Frame,
    },
}

pub(crate) fn same_frame(left: Frame, right: Frame) -> Result<(), FrameError> {
    if left == right {
        Ok(())
    } else {
        Err(FrameError::Mismatch { left, right })
    }
}
