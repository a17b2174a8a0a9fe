//! [`FixedOffset`]: where the simulated fixed model really is, relative to its nominal pose —
//! the geometric uncertainty the planner does not know about (issue 15, `--perturb-fixed`).
//!
//! The offset is a rigid motion `E` of the fixed model **about its own frame origin** (which is
//! the environment frame's origin: nominally the fixed model's coordinates are environment
//! coordinates): a vertex `q` of the fixed model lies at `E·q = R_E q + t_E` in the simulated
//! world. The rotation is given as a rotation vector (axis × angle, degrees); a rotation about
//! one axis is just that axis' component, e.g. `(0, 0, 5)` is 5° about `z`.

use std::str::FromStr;

use nalgebra::{Translation3, UnitQuaternion, Vector3};

use crate::se3::Pose;

/// Why a [`FixedOffset`] was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OffsetError {
    /// Not six comma-separated numbers.
    #[error("expected six comma-separated numbers DX,DY,DZ,RX,RY,RZ (metres, degrees), got {0:?}")]
    Format(String),
    /// A coordinate is NaN or infinite.
    #[error("the offset has a non-finite coordinate")]
    NonFinite,
    /// The offset is implausibly large for a perturbation (more than 1 m or 180°).
    #[error("offset too large: {translation:.3} m, {rotation_deg:.1}° (limits 1 m, 180°)")]
    TooLarge {
        /// |t| (m).
        translation: f64,
        /// Rotation angle (degrees).
        rotation_deg: f64,
    },
}

/// A rigid offset of the simulated fixed model from its nominal pose. See the
/// [module docs](self).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FixedOffset {
    /// `t_E` (m), environment frame.
    pub translation: Vector3<f64>,
    /// The rotation vector of `R_E` (degrees), environment frame, about the fixed model's frame
    /// origin.
    pub rotation_deg: Vector3<f64>,
}

impl FixedOffset {
    /// The offset by `translation` (m) and rotation vector `rotation_deg` (degrees), checked:
    /// finite, at most 1 m and 180°.
    pub fn new(translation: Vector3<f64>, rotation_deg: Vector3<f64>) -> Result<Self, OffsetError> {
        if !(translation.iter().all(|x| x.is_finite())
            && rotation_deg.iter().all(|x| x.is_finite()))
        {
            return Err(OffsetError::NonFinite);
        }
        if translation.norm() > 1.0 || rotation_deg.norm() > 180.0 {
            return Err(OffsetError::TooLarge {
                translation: translation.norm(),
                rotation_deg: rotation_deg.norm(),
            });
        }
        Ok(Self {
            translation,
            rotation_deg,
        })
    }

    /// The same offset, from its pose `E` (fixed model frame → environment).
    pub fn from_pose(pose: &Pose) -> Self {
        Self {
            translation: pose.translation.vector,
            rotation_deg: pose.rotation.scaled_axis().map(f64::to_degrees),
        }
    }

    /// Whether there is no offset at all.
    pub fn is_zero(&self) -> bool {
        self.translation == Vector3::zeros() && self.rotation_deg == Vector3::zeros()
    }

    /// `E`: the pose of the real fixed model in the environment frame (vertices `q ↦ E·q`).
    pub fn pose(&self) -> Pose {
        Pose::from_parts(
            Translation3::from(self.translation),
            UnitQuaternion::from_scaled_axis(self.rotation_deg.map(f64::to_radians)),
        )
    }
}

impl FromStr for FixedOffset {
    type Err = OffsetError;

    /// `DX,DY,DZ,RX,RY,RZ`: metres, then the rotation vector in degrees.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let parts: Result<Vec<f64>, _> = s.split(',').map(|p| p.trim().parse::<f64>()).collect();
        match parts {
            Ok(v) if v.len() == 6 => Self::new(
                Vector3::new(v[0], v[1], v[2]),
                Vector3::new(v[3], v[4], v[5]),
            ),
            _ => Err(OffsetError::Format(s.to_owned())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point3;

    #[test]
    fn parses_metres_and_degrees_about_the_origin() {
        let o: FixedOffset = "0.010,-0.008,0.004,0,0,5".parse().unwrap();
        let e = o.pose();
        // The origin moves by the translation only; x̂ turns by 5° about z.
        assert!((e * Point3::origin() - Point3::new(0.010, -0.008, 0.004)).norm() < 1e-15);
        let x = e.rotation * Vector3::x();
        assert!((x.y.atan2(x.x).to_degrees() - 5.0).abs() < 1e-12);
        let back = FixedOffset::from_pose(&e);
        assert!((back.rotation_deg - o.rotation_deg).norm() < 1e-12);
        assert!((back.translation - o.translation).norm() < 1e-15);
    }

    #[test]
    fn bad_offsets_are_typed_errors() {
        assert!(matches!(
            "1,2,3".parse::<FixedOffset>(),
            Err(OffsetError::Format(_))
        ));
        assert!(matches!(
            "0,0,0,0,0,x".parse::<FixedOffset>(),
            Err(OffsetError::Format(_))
        ));
        assert!(matches!(
            "NaN,0,0,0,0,0".parse::<FixedOffset>(),
            Err(OffsetError::NonFinite)
        ));
        assert!(matches!(
            "2,0,0,0,0,0".parse::<FixedOffset>(),
            Err(OffsetError::TooLarge { .. })
        ));
        assert!(FixedOffset::default().is_zero());
    }
}
