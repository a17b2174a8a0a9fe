//! Where to put the simulated robot: the centre of the planned motion.
//!
//! A path of several CFs can carry the object tens of centimetres from its start pose. A base
//! placed for the start pose alone may then stretch the arm into its elbow singularity near the
//! far end, where damped least squares can no longer realise the commanded twist and the wrench
//! loop loses control of the contact. The executor therefore centres the arm's workspace on the
//! planned path ([`crate::sim::SimConfig::workspace_centre`]).

use nalgebra::Point3;

use crate::se3::Pose;

/// The middle of the axis-aligned box around the positions of `poses` (environment frame):
/// the point whose largest distance per axis to any planned position is smallest. `None`
/// for no poses.
pub fn workspace_centre<'a>(poses: impl IntoIterator<Item = &'a Pose>) -> Option<Point3<f64>> {
    let mut it = poses.into_iter();
    let first = it.next()?.translation.vector;
    let (lo, hi) = it.fold((first, first), |(lo, hi), p| {
        let v = p.translation.vector;
        (lo.inf(&v), hi.sup(&v))
    });
    Some(Point3::from((lo + hi) / 2.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centre_of_the_box_around_the_positions() {
        let poses = [
            Pose::translation(0.0, 1.0, 0.0),
            Pose::translation(2.0, -1.0, 0.5),
            Pose::translation(1.0, 0.0, 3.0),
            Pose::translation(1.9, 0.9, 0.1),
        ];
        let c = workspace_centre(&poses).unwrap();
        assert!((c - Point3::new(1.0, 0.0, 1.5)).norm() < 1e-15);
        assert_eq!(workspace_centre(&[]), None);
    }
}
