//! [`TaskGeneratorError`]: why a path cannot be turned into setpoints.

use super::{MAX_GUARD_CONTACTS, MAX_SETPOINTS};

/// Why a path cannot be turned into setpoints.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TaskGeneratorError {
    /// The setup was cancelled ([`CompliantTask::with_cancel`]).
    #[error("the task generator's setup was cancelled")]
    Cancelled,
    /// Fewer than two poses: there is no motion to generate.
    #[error("a compliant path needs at least two poses, got {count}")]
    TooFewPoses {
        /// The number of poses given.
        count: usize,
    },
    /// The rate is not a positive finite number.
    #[error("the setpoint rate must be a positive number of Hz, got {rate}")]
    InvalidRate {
        /// The rate given.
        rate: f64,
    },
    /// The singular value threshold is outside (0, 1).
    #[error("the singular value threshold must lie in (0, 1), got {threshold}")]
    InvalidThreshold {
        /// The threshold given.
        threshold: f64,
    },
    /// The settle tolerance is not a positive finite number of newtons.
    #[error("the settle tolerance must be a positive number of N, got {tolerance}")]
    InvalidSettleTolerance {
        /// The tolerance given.
        tolerance: f64,
    },
    /// A time of the smooth profile (`blend_s`, `min_segment_s`) is not a finite number of
    /// seconds ≥ 0.
    #[error("generator.{field} must be a number of seconds ≥ 0, got {value}")]
    InvalidProfile {
        /// The setting.
        field: &'static str,
        /// The value given.
        value: f64,
    },
    /// A value of the closed-loop time law is out of range.
    #[error(
        "{field} is out of range (gains and stiffnesses positive, margins and factors ≥ 1, \
         the dwell ≥ 0, all finite)"
    )]
    InvalidClosedLoop {
        /// The offending field.
        field: &'static str,
    },
    /// A CF has more principal contacts than a guard can name.
    #[error(
        "contact formation {cf_index} has {count} principal contacts; a guarded transition can \
         name at most {max}",
        max = MAX_GUARD_CONTACTS
    )]
    TooManyPrincipalContacts {
        /// The CF's index.
        cf_index: usize,
        /// Its number of principal contacts.
        count: usize,
    },
    /// A pose has a non-finite entry.
    #[error("pose {index} of the path has a non-finite coordinate")]
    NonFinitePose {
        /// Index of the pose in the path.
        index: usize,
    },
    /// Two consecutive poses are half a turn apart: the interpolating twist is ambiguous.
    #[error(
        "poses {index} and {next} are {angle_deg:.1}° apart; consecutive poses must differ by less \
         than 180° (the planner's Δrot is 5°)",
        next = index + 1
    )]
    StepTooLarge {
        /// Index of the first pose of the segment.
        index: usize,
        /// The rotation angle between the two poses (degrees).
        angle_deg: f64,
    },
    /// The path's duration at the rate gives no countable number of setpoints (non-finite, or
    /// beyond [`MAX_SETPOINTS`]): coordinates or a rate far outside any task's.
    #[error(
        "the path lasts {duration_s} s, which at {rate_hz} Hz is not a usable number of setpoints \
         (at most {max}); check the path's coordinates and the rate",
        max = MAX_SETPOINTS
    )]
    TooManySetpoints {
        /// The path's duration (s).
        duration_s: f64,
        /// The rate (Hz).
        rate_hz: f64,
    },
    /// An elementary contact is not finite or its normal is not unit.
    #[error("elementary contact {contact} of pose {pose}: {reason}")]
    InvalidContact {
        /// Index of the pose.
        pose: usize,
        /// Index of the contact in the pose's list.
        contact: usize,
        /// What is wrong.
        reason: String,
    },
}
