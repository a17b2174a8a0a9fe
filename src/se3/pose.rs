//! [`Pose`] and its JSON form.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use serde::{Deserialize, Serialize};

/// The pose `X = [R p; 0 1]` of one frame relative to another (paper eq 1).
///
/// A pose of the manipulated object is the object frame relative to the environment frame:
/// `X * q_object = q_environment` for a point `q`.
pub type Pose = Isometry3<f64>;

/// Tolerance on `|q| − 1` accepted for an orientation quaternion read from JSON.
pub const QUATERNION_NORM_TOLERANCE: f64 = 1e-6;

/// The JSON form of a [`Pose`]: `{"position":[x,y,z],"orientation":{"x":qx,"y":qy,"z":qz,"w":qw}}`
/// (the quaternion as ROS geometry_msgs writes it).
///
/// The position stays a `[x, y, z]` array, as every other 3-vector of the API (`linear`,
/// `angular`, `force`, `torque`, `ref_point`); the quaternion is an object because its order is
/// the one that differs between libraries (scalar first in Eigen and nalgebra, last in ROS).
/// Reading also accepts the earlier array form `"orientation":[qx,qy,qz,qw]`; writing always
/// gives the object form.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PoseJson {
    /// `p` (m).
    pub position: [f64; 3],
    /// `[qx, qy, qz, qw]` (vector part first, scalar last), unit norm; JSON `{x, y, z, w}`.
    #[serde(with = "super::quaternion_json")]
    pub orientation: [f64; 4],
}

/// Why a [`PoseJson`] is not a pose.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PoseJsonError {
    /// A coordinate is NaN or infinite.
    #[error("pose has a non-finite coordinate: position {position:?}, orientation {orientation:?}")]
    NonFinite {
        /// The position as given.
        position: [f64; 3],
        /// The orientation as given.
        orientation: [f64; 4],
    },
    /// The quaternion is not of unit norm.
    #[error(
        "orientation quaternion [qx, qy, qz, qw] = {orientation:?} has norm {norm}, not 1 \
         (tolerance {QUATERNION_NORM_TOLERANCE}); normalise it"
    )]
    NotUnit {
        /// The orientation as given.
        orientation: [f64; 4],
        /// Its norm.
        norm: f64,
    },
}

impl PoseJson {
    /// Checks finiteness and unit norm, then builds the pose (renormalising the quaternion to
    /// machine precision).
    pub fn to_pose(&self) -> Result<Pose, PoseJsonError> {
        let [x, y, z] = self.position;
        let [qx, qy, qz, qw] = self.orientation;
        if !self
            .position
            .iter()
            .chain(self.orientation.iter())
            .all(|c| c.is_finite())
        {
            return Err(PoseJsonError::NonFinite {
                position: self.position,
                orientation: self.orientation,
            });
        }
        let q = Quaternion::new(qw, qx, qy, qz);
        let norm = q.norm();
        if (norm - 1.0).abs() > QUATERNION_NORM_TOLERANCE {
            return Err(PoseJsonError::NotUnit {
                orientation: self.orientation,
                norm,
            });
        }
        Ok(Isometry3::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_quaternion(q),
        ))
    }
}

impl From<&Pose> for PoseJson {
    fn from(x: &Pose) -> Self {
        let p = x.translation.vector;
        let q = x.rotation.as_ref();
        Self {
            position: [p.x, p.y, p.z],
            orientation: [q.i, q.j, q.k, q.w],
        }
    }
}

/// The translational (m) and rotational (rad) distance between two poses: `|p_b − p_a|` and the
/// angle of `R_aᵀ R_b`. These are the quantities bounded by the planner's step sizes
/// Δtrans and Δrot (eqs 43–44) and reported as the robustness bound of §6.2.
pub fn pose_distance(a: &Pose, b: &Pose) -> (f64, f64) {
    let dp = (b.translation.vector - a.translation.vector).norm();
    let dr = a.rotation.angle_to(&b.rotation);
    (dp, dr)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_1_SQRT_2;

    #[test]
    fn json_round_trip() {
        let j = PoseJson {
            position: [0.1, -0.2, 0.3],
            orientation: [0.0, 0.0, FRAC_1_SQRT_2, FRAC_1_SQRT_2],
        };
        let x = j.to_pose().unwrap();
        let back = PoseJson::from(&x);
        for (a, b) in back.orientation.iter().zip(j.orientation.iter()) {
            assert!((a - b).abs() < 1e-15);
        }
        let text = serde_json::to_string(&j).unwrap();
        assert_eq!(
            text,
            r#"{"position":[0.1,-0.2,0.3],"orientation":{"x":0.0,"y":0.0,"z":0.7071067811865476,"w":0.7071067811865476}}"#
        );
        assert_eq!(serde_json::from_str::<PoseJson>(&text).unwrap(), j);
    }

    #[test]
    fn the_earlier_array_form_of_the_quaternion_is_still_read() {
        let old = r#"{"position":[1,2,3],"orientation":[0.0,0.6,0.0,0.8]}"#;
        let new = r#"{"position":[1,2,3],"orientation":{"w":0.8,"x":0.0,"y":0.6,"z":0.0}}"#;
        let a: PoseJson = serde_json::from_str(old).unwrap();
        let b: PoseJson = serde_json::from_str(new).unwrap();
        assert_eq!(a, b);
        assert_eq!(a.orientation, [0.0, 0.6, 0.0, 0.8]);
    }

    #[test]
    fn a_malformed_quaternion_is_refused_with_the_expected_form() {
        for bad in [
            r#"{"position":[0,0,0],"orientation":[0,0,1]}"#,
            r#"{"position":[0,0,0],"orientation":[0,0,0,1,0]}"#,
            r#"{"position":[0,0,0],"orientation":{"x":0,"y":0,"z":0}}"#,
            r#"{"position":[0,0,0],"orientation":{"x":0,"y":0,"z":0,"w":1,"q":2}}"#,
            r#"{"position":[0,0,0],"orientation":{"x":0,"y":0,"z":0,"w":1,"w":1}}"#,
            r#"{"position":[0,0,0],"orientation":"0 0 0 1"}"#,
        ] {
            let e = serde_json::from_str::<PoseJson>(bad)
                .unwrap_err()
                .to_string();
            assert!(e.contains("{x, y, z, w}"), "{bad}: {e}");
        }
    }

    #[test]
    fn rejects_non_unit_and_non_finite() {
        let bad = PoseJson {
            position: [0.0; 3],
            orientation: [0.0, 0.0, 0.0, 2.0],
        };
        assert!(matches!(bad.to_pose(), Err(PoseJsonError::NotUnit { .. })));
        let nan = PoseJson {
            position: [f64::NAN, 0.0, 0.0],
            orientation: [0.0, 0.0, 0.0, 1.0],
        };
        assert!(matches!(
            nan.to_pose(),
            Err(PoseJsonError::NonFinite { .. })
        ));
    }
}

/// `#[serde(with = "crate::se3::pose_serde")]` for a [`Pose`] field in its [`PoseJson`] form
/// (checked for finiteness and unit norm on the way in).
pub mod pose_serde {
    use super::{Pose, PoseJson};
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// Writes the pose as [`PoseJson`].
    pub fn serialize<S: Serializer>(x: &Pose, s: S) -> Result<S::Ok, S::Error> {
        PoseJson::from(x).serialize(s)
    }

    /// Reads a [`PoseJson`] and checks it.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Pose, D::Error> {
        PoseJson::deserialize(d)?
            .to_pose()
            .map_err(serde::de::Error::custom)
    }
}
