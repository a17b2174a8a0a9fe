//! Start and goal poses given with a task (issue 13, deliverable 2): a pose outside its CF is
//! a typed error that says by how much it misses and which contact fails.

use nalgebra::{Translation3, UnitQuaternion, Vector3};

use super::covariance_tests::cube_corner;
use super::{PlanError, PlanRequest, plan};
use crate::se3::Pose;

fn plan_from(start_pose: Option<&Pose>, goal_pose: Option<&Pose>) -> Result<(), PlanError> {
    let fx = cube_corner();
    let (start, vias, goal) = &fx.cfs;
    let request = PlanRequest {
        start,
        vias,
        goal,
        start_pose,
        goal_pose,
    };
    plan(
        &fx.planned.scene,
        &fx.planned.graph,
        &request,
        &fx.task.planner,
        &mut |_| {},
    )
    .map(|_| ())
}

fn start_witness() -> Pose {
    let fx = cube_corner();
    let g = fx.planned.graph.graph();
    g[fx.planned.graph.node(&fx.cfs.0).unwrap()].witness
}

/// Lifted 1 mm off the floor: the floor contact fails by 1 mm, the miss is 1 mm, no rotation.
#[test]
fn a_lifted_start_pose_names_the_floor_contact_and_the_millimetre() {
    let x = Translation3::new(0.0, 0.0, 1e-3) * start_witness();
    let e = plan_from(Some(&x), None).unwrap_err();
    let PlanError::PoseNotInCf {
        role,
        miss_m,
        miss_rad,
        ref failing,
        ..
    } = e
    else {
        panic!("{e}")
    };
    assert_eq!(role, "start");
    assert!((miss_m - 1e-3).abs() < 1e-9, "{miss_m}");
    assert!(miss_rad < 1e-9, "{miss_rad}");
    assert!(
        failing.contains("floor") && failing.contains("1.000e-3"),
        "{e}"
    );
    // The witness itself plans.
    plan_from(Some(&start_witness()), None).unwrap();
}

/// Tilted by 10 mrad about x: the miss has that angle, and the message says which contact.
#[test]
fn a_tilted_goal_pose_reports_its_angle() {
    let fx = cube_corner();
    let g = fx.planned.graph.graph();
    let w = g[fx.planned.graph.node(&fx.cfs.2).unwrap()].witness;
    let tilt = UnitQuaternion::from_scaled_axis(Vector3::new(0.01, 0.0, 0.0));
    let x = Pose::from_parts(w.translation, tilt * w.rotation);
    let e = plan_from(None, Some(&x)).unwrap_err();
    let PlanError::PoseNotInCf {
        role,
        miss_rad,
        ref failing,
        ..
    } = e
    else {
        panic!("{e}")
    };
    assert_eq!(role, "goal");
    assert!(miss_rad > 1e-3 && miss_rad <= 0.0101, "{miss_rad}");
    assert!(
        failing.starts_with("contact ") || failing.contains("penetrates"),
        "{e}"
    );
    assert!(e.to_string().contains("rad away"), "{e}");
}
