//! [`PathPoint`]: the compliant planner's output primitives (§3.1), the generator's input.

use serde::{Deserialize, Serialize};

use crate::contact::ElementaryContact;
use crate::se3::Pose;

/// One pose `X_i` of a compliant path with the contact formation it complies with.
///
/// `contacts` are the elementary contacts of that contact formation *at this pose* (their
/// number depends on the pose, Fig. 2), expressed in the environment frame. The generator uses
/// the contacts of `X_{i+1}` for the motion `X_i → X_{i+1}` (§4.3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PathPoint {
    /// `X_i`: the object's pose in the environment frame.
    #[serde(with = "crate::se3::pose_serde")]
    pub pose: Pose,
    /// Index of the pose's contact formation in the path's CF sequence.
    pub cf_index: usize,
    /// The elementary contacts of that CF at `pose`.
    pub contacts: Vec<ElementaryContact>,
}
