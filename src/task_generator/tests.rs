//! Tests of the generator against the paper's equations and Table 1.

use approx::assert_relative_eq;
use nalgebra::{Point3, Translation3, UnitQuaternion, Vector3};

use super::test_support::*;
use super::*;
use crate::contact::ElementaryContact;
use crate::se3::{self, Pose, pose_distance};

fn norms() -> Norms {
    MagnitudeSpec::paper_cube_corner().resolve().unwrap()
}

fn subspaces_at(pose: &Pose) -> Subspaces {
    let n = norms();
    Subspaces::from_contacts(
        &cube_corner_contacts(pose),
        pose * n.reference_point,
        &n.compliance_cholesky,
        DEFAULT_SINGULAR_VALUE_THRESHOLD,
    )
}

/// Table 1 at the level of elementary contacts: the dimensions of W and T for each PC kind of
/// the cube-corner experiment, from hand-built contacts at real poses.
#[test]
fn table_1_dimensions_from_elementary_contacts() {
    let x1 = in_corner();
    // CF1: 3×face-face.
    assert_eq!(cube_corner_contacts(&x1).len(), 12);
    assert_eq!(subspaces_at(&x1).dim_wrench, 6);
    // CF2: 2×face-face (slid away from wall y).
    let x2 = Translation3::new(0.0, 0.03, 0.0) * x1;
    assert_eq!(cube_corner_contacts(&x2).len(), 8);
    assert_eq!(subspaces_at(&x2).dim_wrench, 5);
    // CF5 / CF9: 1×face-face (floor only).
    let x5 = Translation3::new(0.03, 0.03, 0.0) * x1;
    assert_eq!(subspaces_at(&x5).dim_wrench, 3);
    // CF4 / CF6 / CF8: 1×edge-face: tilted about a bottom edge away from the walls.
    let pivot = Point3::new(0.28, 0.0, 0.0);
    let x4 = rotated_about(&x5, Vector3::y(), 4f64.to_radians(), pivot);
    assert_eq!(cube_corner_contacts(&x4).len(), 2);
    assert_eq!(subspaces_at(&x4).dim_wrench, 2);
    // CF3 / CF7: 2×edge-face: yawed about the floor normal in the corner, both walls touch
    // the cube at a vertical edge each... that is edge-face twice with a face-face on the
    // floor; instead tilt about the floor-wall_x corner line so one bottom edge is on the
    // floor and one top edge leans on wall x.
    let a = 10f64.to_radians();
    // Rotate the cube about y by −a around its bottom edge at x = 0 (the edge touching both
    // floor and wall x), then lift so that that edge is on the floor and slide it away from
    // wall x until the upper left edge touches wall x.
    let r = UnitQuaternion::from_scaled_axis(Vector3::y() * -a);
    let lowest_x = cube_vertices()
        .iter()
        .map(|v| (r * v).x)
        .fold(f64::INFINITY, f64::min);
    let lowest_z = cube_vertices()
        .iter()
        .map(|v| (r * v).z)
        .fold(f64::INFINITY, f64::min);
    let x3 = Pose::from_parts(Translation3::new(-lowest_x, 0.1, -lowest_z), r);
    let ecs = cube_corner_contacts(&x3);
    assert_eq!(ecs.len(), 4, "{ecs:?}");
    assert_eq!(subspaces_at(&x3).dim_wrench, 4);
    // Free space.
    let free = Translation3::new(0.1, 0.1, 0.1) * x1;
    assert_eq!(subspaces_at(&free).dim_wrench, 0);
    assert_eq!(subspaces_at(&free).dim_twist(), 6);
}

#[test]
fn wrench_and_twist_spaces_are_reciprocal_and_span_the_contacts() {
    for point in sample_path() {
        let n = norms();
        let r = point.pose * n.reference_point;
        let s = Subspaces::from_contacts(&point.contacts, r, &n.compliance_cholesky, 1e-6);
        // Eq 30: Wᵀ T = 0.
        for w in s.wrench_directions() {
            for t in s.twist_directions() {
                assert!(w.dot(&t).abs() < 1e-10, "{w} · {t}");
            }
        }
        // Every unit wrench lies in span(W): no work on any twist of T.
        for ec in &point.contacts {
            let w = ec.unit_wrench(r).to_vector();
            for t in s.twist_directions() {
                assert!(w.dot(&t).abs() < 1e-10);
            }
        }
    }
}

#[test]
fn desired_twist_has_the_kinetic_energy_and_wrench_the_scaled_potential_energy() {
    let n = norms();
    let task = CompliantTask::new(&sample_path(), &n, &GeneratorConfig::default()).unwrap();
    let last = task.setpoint_count() - 1;
    // Peak kinetic energy per segment: E_kin is the energy of the profile's peak (mid-segment)
    // unless the closed-loop time law slowed the segment down (an approach) or the CF rests to
    // settle (zero twist); it is never exceeded.
    let mut peak = vec![0.0f64; task.segments().len() + 1];
    for sp in task.setpoints().filter(|s| s.seq < last) {
        let e_kin = n.kinetic_energy_of(&sp.twist.to_vector());
        assert!(e_kin <= n.kinetic_energy * (1.0 + 1e-9), "{e_kin}");
        peak[sp.segment] = peak[sp.segment].max(e_kin);
        // Eq 24: E'_pot = dim(W) E_pot (a preload, from the unloaded start, commands
        // PRELOAD_FACTOR times w_d: its square times the energy).
        let preloaded = task.segments().iter().any(|s| {
            s.preload
                .is_some_and(|p| sp.time >= s.start_time && sp.time - s.start_time < p.duration_s)
        });
        let factor = if preloaded {
            time_law::PRELOAD_FACTOR.powi(2)
        } else {
            1.0
        };
        let e_pot = n.potential_energy_of(&sp.wrench.to_vector());
        assert_relative_eq!(
            e_pot,
            factor * sp.dim_wrench() as f64 * n.potential_energy,
            max_relative = 1e-9
        );
        // The twist is reduced to the reference point at X_d; the wrench and the subspaces
        // to the reference point at X_{i+1}.
        assert!((sp.twist.ref_point - sp.pose * n.reference_point).norm() < 1e-12);
        assert_eq!(sp.wrench.ref_point, sp.subspaces.ref_point);
    }
    // (The tick nearest mid-segment is within half a tick of the peak.)
    let at_full_energy = peak
        .iter()
        .filter(|&&e| e >= n.kinetic_energy * (1.0 - 1e-2))
        .count();
    assert!(at_full_energy >= 3, "{peak:?}");
}

#[test]
fn desired_wrench_lies_in_the_wrench_space_and_pushes_the_object_away() {
    let task = CompliantTask::new(&sample_path(), &norms(), &GeneratorConfig::default()).unwrap();
    for s in task.segments() {
        let w = s.desired_wrench.to_vector();
        for t in s.subspaces.twist_directions() {
            assert!(w.dot(&t).abs() < 1e-8 * w.norm());
        }
        // Every contact here has the floor among its normals: the net force is upward.
        assert!(s.desired_wrench.force.z > 0.0);
    }
}

#[test]
fn desired_pose_follows_the_path() {
    let path = sample_path();
    let task = CompliantTask::new(&path, &norms(), &GeneratorConfig::default()).unwrap();
    // Eq 17 integrates the twist of eq 13: at the end of each segment X_d = X_{i+1}.
    for s in task.segments() {
        let end = s.start_pose * se3::exp(&(s.body_twist * s.duration));
        let (dp, dr) = pose_distance(&end, &s.end_pose);
        assert!(dp < 1e-12 && dr < 1e-12);
    }
    // The stream starts at X_1, ends holding X_n, and moves at most |t_d|·dt per tick.
    let sps: Vec<_> = task.setpoints().collect();
    assert_eq!(sps.len() as u64, task.setpoint_count());
    assert_eq!(sps[0].pose, path[0].pose);
    let final_sp = sps.last().unwrap();
    assert_eq!(final_sp.pose, path.last().unwrap().pose);
    assert_eq!(final_sp.twist.to_vector(), se3::Vector6::zeros());
    let dt = 1.0 / task.config().rate_hz;
    let vmax = norms().pure_translation_speed() * 1.5;
    for pair in sps.windows(2) {
        assert_relative_eq!(pair[1].time - pair[0].time, dt, max_relative = 1e-9);
        let (dp, _) = pose_distance(&pair[0].pose, &pair[1].pose);
        assert!(dp <= vmax * dt, "{dp} at seq {}", pair[0].seq);
    }
    // The CF index of a tick is that of the segment's end pose (§4.3), after the start CF's
    // rest at X_1.
    let moving_from = task.segments().iter().find(|s| !s.rest).unwrap().start_time;
    for sp in sps.iter().filter(|s| s.time >= moving_from) {
        assert_eq!(sp.cf_index, path[sp.segment + 1].cf_index);
    }
}

#[test]
fn random_access_and_resume_agree_with_the_stream() {
    let task = CompliantTask::new(&sample_path(), &norms(), &GeneratorConfig::default()).unwrap();
    let all: Vec<_> = task.setpoints().collect();
    for k in [0, 1, 17, all.len() as u64 / 2, all.len() as u64 - 1] {
        assert_eq!(task.setpoint(k).as_ref(), all.get(k as usize));
        let resumed: Vec<_> = task.setpoints_from(k).collect();
        assert_eq!(&resumed[..], &all[k as usize..]);
    }
    assert_eq!(task.setpoint(all.len() as u64), None);
    assert_eq!(task.setpoints_from(u64::MAX).count(), 0);
}

#[test]
fn durations_follow_from_the_kinetic_energy() {
    // A pure translation of 3 cm whose profile peaks at √2·v̄ takes (15/8) · 0.03 / (√2 · 0.018) s.
    let x1 = Translation3::new(0.3, 0.3, H) * UnitQuaternion::identity();
    let x2 = Translation3::new(0.33, 0.3, H) * UnitQuaternion::identity();
    let path: Vec<_> = [x1, x2]
        .iter()
        .map(|p| PathPoint {
            pose: *p,
            cf_index: 0,
            contacts: cube_corner_contacts(p),
        })
        .collect();
    let task = CompliantTask::new(&path, &norms(), &GeneratorConfig::default()).unwrap();
    let motion = task.segments()[0].duration;
    assert_relative_eq!(
        motion,
        15.0 / 8.0 * 0.03 / (2f64.sqrt() * 0.018),
        max_relative = 1e-12
    );
    // The CF then rests for whatever its wrench needs beyond the motion to settle.
    let spans = task.cf_spans();
    let settle = spans[0].settle.unwrap();
    assert!(task.duration() >= motion.max(settle.expected_s) - 1e-12);
    assert_relative_eq!(
        task.duration(),
        motion + spans[0].rest_s,
        max_relative = 1e-12
    );
    assert_eq!(
        task.setpoint_count(),
        (task.duration() * 100.0).ceil() as u64 + 1
    );
    let spans = task.cf_spans();
    assert_eq!(spans.len(), 1);
    assert_eq!(spans[0].dim_wrench, 3);
}

#[test]
fn repeated_poses_make_no_segment() {
    let mut path = sample_path();
    let dup = path[2].clone();
    path.insert(2, dup);
    let task = CompliantTask::new(&path, &norms(), &GeneratorConfig::default()).unwrap();
    assert!(task.segments().iter().all(|s| s.index != 2));
    assert!(task.segments().iter().all(|s| s.duration > 0.0));
    assert!(task.setpoints().all(|s| s.segment != 2));
    assert!(
        task.setpoints()
            .all(|s| s.twist.is_finite() && s.wrench.is_finite())
    );
}

/// A first pose repeated up to rounding (as a planner's projection leaves it: a zero-length
/// first segment of 10⁻³¹ s once made tick 0 carry that segment's full-energy twist) makes no
/// segment: the stream is the one of the path without the repeat, tick 0 included.
#[test]
fn a_pose_repeated_up_to_rounding_makes_no_stray_twist() {
    let path = sample_path();
    let mut noisy = path.clone();
    let mut dup = path[0].clone();
    dup.pose = Translation3::new(3e-17, -2e-17, 0.0)
        * UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 1e-16, 0.0))
        * dup.pose;
    noisy.insert(1, dup);
    let config = GeneratorConfig::default();
    let clean = CompliantTask::new(&path, &norms(), &config).unwrap();
    let task = CompliantTask::new(&noisy, &norms(), &config).unwrap();
    assert_eq!(task.segments().len(), clean.segments().len());
    assert!(task.segments().iter().all(|s| s.duration > 1e-3));
    let (a, b) = (task.setpoint(0).unwrap(), clean.setpoint(0).unwrap());
    assert_relative_eq!(a.twist.to_vector(), b.twist.to_vector(), epsilon = 1e-12);
    // Tick 0 is at rest: the start CF (3×face-face) has an empty T.
    assert_eq!(a.subspaces.dim_wrench, 6);
    assert_eq!(a.twist.to_vector(), se3::Vector6::zeros());
    assert_eq!(task.setpoint_count(), clean.setpoint_count());
}

/// A path whose poses all coincide still streams (one still tick), it does not panic.
#[test]
fn a_path_without_motion_streams_one_still_tick() {
    let p = sample_path();
    let path = vec![p[0].clone(), p[0].clone()];
    let task = CompliantTask::new(&path, &norms(), &GeneratorConfig::default()).unwrap();
    let sps: Vec<_> = task.setpoints().collect();
    assert!(!sps.is_empty());
    assert!(sps.iter().all(|s| s.twist.to_vector().norm() == 0.0));
}

#[test]
fn opposing_contacts_cancel_to_a_zero_wrench() {
    // A block pinched between two parallel walls: x, and rotations about y and z are
    // constrained (dim W = 3), but Σ w_unit = 0.
    let p = Pose::identity();
    let ecs: Vec<_> = [(-1.0, 1.0), (1.0, -1.0)]
        .iter()
        .flat_map(|&(x, nx)| {
            [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                .iter()
                .map(move |&(y, z)| {
                    ElementaryContact::new(Point3::new(x, y, z), Vector3::new(nx, 0.0, 0.0))
                        .unwrap()
                })
                .collect::<Vec<_>>()
        })
        .collect();
    let path = vec![
        PathPoint {
            pose: p,
            cf_index: 0,
            contacts: ecs.clone(),
        },
        PathPoint {
            pose: Translation3::new(0.0, 0.01, 0.0) * p,
            cf_index: 0,
            contacts: ecs,
        },
    ];
    let task = CompliantTask::new(&path, &norms(), &GeneratorConfig::default()).unwrap();
    let s = &task.segments()[0];
    assert_eq!(s.subspaces.dim_wrench, 3);
    assert!(s.wrench_cancelled);
    assert_eq!(s.desired_wrench.to_vector(), se3::Vector6::zeros());
}

#[test]
fn invalid_inputs_are_typed_errors() {
    let n = norms();
    let cfg = GeneratorConfig::default();
    let path = sample_path();
    assert_eq!(
        CompliantTask::new(&path[..1], &n, &cfg).unwrap_err(),
        TaskGeneratorError::TooFewPoses { count: 1 }
    );
    type Expect = fn(&TaskGeneratorError) -> bool;
    let bad_configs: [(GeneratorConfig, Expect); 2] = [
        (
            GeneratorConfig {
                rate_hz: 0.0,
                ..cfg
            },
            |e| matches!(e, TaskGeneratorError::InvalidRate { .. }),
        ),
        (
            GeneratorConfig {
                singular_value_threshold: 2.0,
                ..cfg
            },
            |e| matches!(e, TaskGeneratorError::InvalidThreshold { .. }),
        ),
    ];
    for (bad, expected) in bad_configs {
        let e = CompliantTask::new(&path, &n, &bad).unwrap_err();
        assert!(expected(&e), "{bad:?}: {e:?}");
    }
    let mut flipped = path.clone();
    flipped[1].pose =
        flipped[0].pose * UnitQuaternion::from_scaled_axis(Vector3::z() * std::f64::consts::PI);
    assert!(matches!(
        CompliantTask::new(&flipped, &n, &cfg),
        Err(TaskGeneratorError::StepTooLarge { index: 0, .. })
    ));
    let mut nan = path.clone();
    nan[3].pose.translation.x = f64::NAN;
    assert_eq!(
        CompliantTask::new(&nan, &n, &cfg).unwrap_err(),
        TaskGeneratorError::NonFinitePose { index: 3 }
    );
    // A contact normal that is not unit (as JSON input can give).
    let mut bad_ec = path;
    let json = r#"{"point": [0.0, 0.0, 0.0], "normal": [0.0, 0.0, 2.0]}"#;
    bad_ec[1].contacts[0] = serde_json::from_str(json).unwrap();
    assert!(matches!(
        CompliantTask::new(&bad_ec, &n, &cfg),
        Err(TaskGeneratorError::InvalidContact {
            pose: 1,
            contact: 0,
            ..
        })
    ));
}

#[test]
fn setpoint_json_round_trip() {
    let task = CompliantTask::new(&sample_path(), &norms(), &GeneratorConfig::default()).unwrap();
    let sp = task.setpoint(42).unwrap();
    let text = serde_json::to_string(&sp).unwrap();
    assert!(
        text.starts_with(r#"{"header":{"stamp":0.42,"frame_id":"environment"},"seq":42,"t":0.42,"#),
        "{text}"
    );
    // The pose's quaternion is the object {x, y, z, w} (ROS geometry_msgs).
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let q = &json["pose"]["orientation"];
    let norm = ["x", "y", "z", "w"]
        .iter()
        .map(|k| q[k].as_f64().unwrap().powi(2))
        .sum::<f64>();
    assert!((norm - 1.0).abs() < 1e-12, "{json}");
    let back: Setpoint = serde_json::from_str(&text).unwrap();
    assert_eq!(back.seq, sp.seq);
    assert_eq!(back.subspaces.dim_wrench, sp.subspaces.dim_wrench);
    let (dp, dr) = pose_distance(&back.pose, &sp.pose);
    assert!(dp < 1e-15 && dr < 1e-7);
    assert!((back.subspaces.wrench_basis - sp.subspaces.wrench_basis).norm() < 1e-12);
}

#[test]
fn a_setpoint_carried_forward_lands_on_the_next_setpoint_of_its_segment() {
    // Eq 17 from one setpoint to the next within a segment, with the twist held: `Setpoint::at`
    // must land on the generator's own next pose up to the profile's change of twist over the
    // tick (what an executor running faster than the stream relies on).
    let task = CompliantTask::new(&sample_path(), &norms(), &GeneratorConfig::default()).unwrap();
    let sps: Vec<_> = task.setpoints().collect();
    let mut checked = 0;
    for w in sps.windows(2) {
        // (The last setpoint is the path's end pose, at rest: not on the segment's screw.)
        let last = w[1].seq + 1 == task.setpoint_count();
        let rest_starts = w[0].settle != w[1].settle;
        if w[0].segment != w[1].segment
            || w[0].twist.to_vector().norm() == 0.0
            || last
            || rest_starts
        {
            continue;
        }
        let carried = w[0].at(w[1].time);
        assert!((carried.time - w[1].time).abs() < 1e-15);
        let d = crate::se3::log(&(carried.pose.inverse() * w[1].pose));
        // The profile's twist changes along the segment: the constant-twist carry is off by
        // about that change over the tick.
        let p = w[0].pose * nalgebra::Point3::origin();
        let dt = w[1].time - w[0].time;
        let change =
            (w[1].twist.reduced_to(p).to_vector() - w[0].twist.reduced_to(p).to_vector()).norm();
        // (Around the profile's peak the twist rises and falls within the tick: the jerk
        // bound covers that.)
        let j = task.jerk_bound();
        let curvature = (j.linear + j.angular) * dt.powi(3);
        assert!(
            d.norm() <= change * dt + curvature + 1e-12,
            "seq {}: {d}",
            w[0].seq
        );
        checked += 1;
    }
    assert!(checked > 10, "{checked}");
}

/// The cube 2.4 mm above the floor (free space, CF 0), then on it (CF 1): one approach.
fn approach_path(gap: f64) -> Vec<PathPoint> {
    let above = Translation3::new(0.3, 0.3, H + gap) * UnitQuaternion::identity();
    let on = Translation3::new(0.3, 0.3, H) * UnitQuaternion::identity();
    vec![
        PathPoint {
            pose: above,
            cf_index: 0,
            contacts: Vec::new(),
        },
        PathPoint {
            pose: on,
            cf_index: 1,
            contacts: cube_corner_contacts(&on),
        },
    ]
}

/// The guarded move (the default): the cube 2.4 mm above the floor moves down under pose
/// control with free space's subspaces (no wrench, no rotation), ends on the floor at zero
/// speed, and then presses under the guard with the floor CF's subspaces (blended in from
/// the press on); free space settles before its approach, not after it.
#[test]
fn a_contact_is_made_by_a_pose_controlled_approach_then_a_guarded_press() {
    let gap = 2.4e-3;
    let config = GeneratorConfig::default();
    let path = approach_path(gap);
    let task = CompliantTask::new(&path, &norms(), &config).unwrap();
    let segs = task.segments();
    assert_eq!(segs.len(), 4, "{segs:#?}");
    // The free CF's rest and settle condition come first.
    let (rest0, approach, press, rest1) = (&segs[0], &segs[1], &segs[2], &segs[3]);
    assert!(rest0.rest && rest0.cf_index == 0 && rest0.settle.is_some());
    assert_eq!(rest0.end_pose, path[0].pose);
    // The approach (free space's last segment): its (empty) W, zero wrench, ending on the
    // floor.
    assert!(approach.approach && !approach.rest && approach.cf_index == 0);
    assert_eq!(approach.subspaces.dim_wrench, 0);
    assert_eq!(approach.desired_wrench.to_vector().norm(), 0.0);
    assert!(approach.guard.is_none() && approach.settle.is_none());
    assert_eq!(approach.end_pose, path[1].pose);
    assert!(approach.duration >= config.min_segment_s - 1e-12);
    // The press: no motion, the floor CF's W and wrench, guarded; the force loop's speed is
    // there for a residual gap, the planned gap at its start is zero.
    assert!(press.cf_index == 1 && !press.approach && !press.rest);
    assert_eq!(press.start_pose, path[1].pose);
    assert_eq!(press.body_twist.norm(), 0.0);
    assert_eq!(press.subspaces.dim_wrench, 3);
    let g = press.guard.expect("the press is guarded");
    assert_eq!(g.gap, 0.0);
    let f = press.desired_wrench.force.norm();
    assert!(f > 0.0);
    let u = config.closed_loop.k_wrench * f / 50e3;
    assert_relative_eq!(g.approach_speed, u, max_relative = 1e-9);
    assert!(g.max_wait_s > press.duration);
    assert!(rest1.rest && rest1.settle.is_some() && rest1.cf_index == 1);
    assert!(approach.blend_from.is_none());
    let blend = press.blend_from.unwrap();
    assert_eq!(blend.start_s, press.start_time);
    // The press starts at the contact with the floor's whole wrench to build: a preload of
    // three times it, for the time the blended force loop takes to bring the contact to w_d,
    // which ends within the settling window.
    let preload = press.preload.expect("the press is preloaded");
    assert_relative_eq!(
        preload.wrench.to_vector(),
        press.desired_wrench.to_vector() * time_law::PRELOAD_FACTOR,
        epsilon = 1e-12
    );
    assert_relative_eq!(
        preload.duration_s,
        config
            .closed_loop
            .preload_time(time_law::PRELOAD_FACTOR, blend.window_s),
        epsilon = 1e-12
    );
    assert!(preload.duration_s > blend.window_s && preload.duration_s < press.duration);
    assert!(preload.duration_s < config.closed_loop.settle_window_s);
    assert!(rest1.preload.is_none() && approach.preload.is_none());
    // On the wire: the approach moves straight down without turning and names no guard;
    // the press's setpoints carry the guard and zero twist.
    let mut moved = 0;
    for sp in task.setpoints() {
        let t = sp.time;
        if t >= approach.start_time && t < press.start_time - 1e-9 {
            assert!(sp.guard.is_none(), "seq {}", sp.seq);
            assert_eq!(
                sp.pose.rotation,
                UnitQuaternion::identity(),
                "seq {}",
                sp.seq
            );
            assert!(sp.twist.angular.norm() < 1e-15, "seq {}", sp.seq);
            assert!(sp.twist.linear.x.abs() + sp.twist.linear.y.abs() < 1e-15);
            moved += usize::from(sp.twist.linear.z < 0.0);
        } else if t >= press.start_time && t < rest1.start_time - 1e-9 {
            assert_eq!(sp.guard, Some(g), "seq {}", sp.seq);
            assert_eq!(sp.twist.to_vector().norm(), 0.0);
            let expected = if t - press.start_time < preload.duration_s {
                preload.wrench
            } else {
                press.desired_wrench
            };
            assert_eq!(sp.wrench, expected, "seq {}", sp.seq);
        }
    }
    assert!(moved > 10, "{moved}");
    let span = task
        .cf_spans()
        .into_iter()
        .find(|sp| sp.cf_index == 1)
        .unwrap();
    assert_eq!(span.guard, Some(g));
}

/// The issue's CF7 with the paper's single contact-making segment
/// (`pose_controlled_approach: false`): a contact 2.4 mm away was planned for 0.1 s (E_kin
/// alone), while the paper's force loop (K_w = 3 s⁻¹ through a 50 kN/m mount) closes it at
/// about 2 mm/s. The approach lasts the margin times the loop's closing time, is guarded, and
/// the CF rests until its wrench is expected to have settled.
#[test]
fn a_force_loop_approach_lasts_long_enough_for_the_loop_and_is_guarded() {
    let gap = 2.4e-3;
    let config = GeneratorConfig {
        pose_controlled_approach: false,
        ..GeneratorConfig::default()
    };
    let task = CompliantTask::new(&approach_path(gap), &norms(), &config).unwrap();
    // The start CF (free space) rests first: nothing to settle but the dwell.
    let start = &task.segments()[0];
    assert!(start.rest && start.guard.is_none() && start.cf_index == 0);
    assert_relative_eq!(start.duration, config.closed_loop.settle_dwell_s);
    let s = &task.segments()[1];
    let g = s.guard.expect("a contact-making segment is guarded");
    assert_relative_eq!(g.gap, gap, max_relative = 1e-9);
    let f = s.desired_wrench.force.norm();
    let u = config.closed_loop.k_wrench * f / 50e3;
    assert_relative_eq!(g.approach_speed, u, max_relative = 1e-9);
    assert_relative_eq!(
        s.duration,
        config.closed_loop.approach_margin * gap / u,
        max_relative = 1e-9
    );
    // E_kin alone gave gap / (√2 v̄) ≈ 0.09 s.
    let e_kin_only = gap / norms().pure_translation_speed();
    assert!(
        s.duration > 5.0 * e_kin_only,
        "{} vs {e_kin_only}",
        s.duration
    );
    assert!(g.max_wait_s > s.duration / config.closed_loop.approach_margin);
    assert_eq!(g.cf, 1);
    assert!(g.until_cf.is_empty());
    // The rest after it: at the end pose, zero twist, the CF's settle condition.
    let rest = &task.segments()[2];
    assert!(rest.rest && rest.guard.is_none());
    let settle = rest.settle.unwrap();
    // At least the expected settle time after the contact (and the tracking time).
    assert!(rest.duration >= settle.expected_s - 1e-9);
    assert_eq!(settle.tolerance, config.settle_tolerance);
    // On the wire: every setpoint of the approach carries the guard, every one of the rest
    // (and the final one) the settle condition.
    for sp in task.setpoints().filter(|sp| sp.time >= s.start_time) {
        if sp.time < s.start_time + s.duration - 1e-9 {
            assert_eq!(sp.guard, Some(g), "seq {}", sp.seq);
            assert!(sp.settle.is_none());
        } else {
            assert!(sp.guard.is_none(), "seq {}", sp.seq);
            assert_eq!(sp.settle, Some(settle));
            assert_eq!(sp.twist.to_vector().norm(), 0.0);
        }
    }
    let spans = task.cf_spans();
    let span = spans.iter().find(|sp| sp.cf_index == 1).unwrap();
    assert_eq!(span.guard, Some(g));
    assert_relative_eq!(span.rest_s, rest.duration);
}

#[test]
fn a_guard_names_the_typed_principal_contacts_and_goes_on_the_wire() {
    use crate::contact::{PcKind, PrincipalContact};
    use crate::model::FeatureId;
    let pc =
        PrincipalContact::new(PcKind::FaceFace, FeatureId::Face(4), FeatureId::Face(0)).unwrap();
    let formations = vec![Vec::new(), vec![pc]];
    let task = CompliantTask::with_formations(
        &approach_path(1e-3),
        Some(&formations),
        None,
        &norms(),
        &GeneratorConfig::default(),
        &crate::cancel::CancelToken::default(),
    )
    .unwrap();
    let sp = task.setpoints().find(|s| s.guard.is_some()).unwrap();
    let g = sp.guard.unwrap();
    assert_eq!(g.until_cf.iter().collect::<Vec<_>>(), vec![pc]);
    let json = serde_json::to_value(sp).unwrap();
    assert_eq!(json["guard"]["until_cf"][0]["kind"], "face-face", "{json}");
    assert!(json["guard"]["max_wait_s"].as_f64().unwrap() > 0.0);
    assert!(json.get("settle").is_none());
    let back: Setpoint = serde_json::from_value(json).unwrap();
    assert_eq!(back, sp);
    // The last setpoint carries the settle condition.
    let last = task.setpoint(task.setpoint_count() - 1).unwrap();
    let json = serde_json::to_value(last).unwrap();
    assert!(
        json["settle"]["tolerance"].as_f64().unwrap() > 0.0,
        "{json}"
    );
}

/// A CF that only leaves a contact (sliding away from a wall) is not guarded; a CF whose
/// motion is shorter than its settle time rests for the difference.
#[test]
fn leaving_a_contact_is_not_guarded_and_every_cf_lasts_its_settle_time() {
    let config = GeneratorConfig::default();
    let task = CompliantTask::new(&sample_path(), &norms(), &config).unwrap();
    for span in task.cf_spans().iter().filter(|s| s.segment_count > 0) {
        let settle = span.settle.expect("every CF ends with a settle condition");
        assert!(span.duration >= settle.expected_s - 1e-9, "{span:?}");
    }
    // x1 → x2 leaves wall y: no guard.
    assert!(task.segments()[0].guard.is_none());
}

#[test]
fn bad_time_law_settings_are_typed_errors() {
    let path = sample_path();
    let bad = GeneratorConfig {
        settle_tolerance: 0.0,
        ..GeneratorConfig::default()
    };
    assert!(matches!(
        CompliantTask::new(&path, &norms(), &bad),
        Err(TaskGeneratorError::InvalidSettleTolerance { .. })
    ));
    let bad = GeneratorConfig {
        closed_loop: ClosedLoop {
            k_wrench: f64::NAN,
            ..ClosedLoop::default()
        },
        ..GeneratorConfig::default()
    };
    assert!(matches!(
        CompliantTask::new(&path, &norms(), &bad),
        Err(TaskGeneratorError::InvalidClosedLoop {
            field: "closed_loop.k_wrench"
        })
    ));
}

/// `w`'s projection onto `s`'s `W` in the wrench norm `C`: `Σ_j W_j (W_jᵀ C w)` (the bases are
/// `C`-orthonormal).
fn projected_onto_w(
    s: &Subspaces,
    c: &crate::se3::Matrix6,
    w: &crate::se3::Vector6,
) -> crate::se3::Vector6 {
    s.wrench_directions()
        .map(|wj| wj * wj.dot(&(c * w)))
        .fold(crate::se3::Vector6::zeros(), |a, b| a + b)
}

/// From a CF in contact (the cube on the floor, 2.4 mm from wall x) to one more contact by a
/// translation: the guarded segment's force loop pushes the wall's contact as a pure force
/// through the reference point (its `W`: the floor's directions and that force, not the
/// wall's torques, so the loop does not turn the cube before it touches), then a rest at the
/// contact with the CF's own subspaces and wrench, blended from the approach's.
#[test]
fn a_contact_made_from_a_contact_is_approached_by_a_pure_force_then_rests_in_the_cf() {
    let gap = 2.4e-3;
    let on_floor = |dx: f64| Translation3::new(H + dx, H + 0.02, H) * UnitQuaternion::identity();
    let path: Vec<PathPoint> = [(on_floor(gap), 0), (on_floor(0.0), 1)]
        .iter()
        .map(|(pose, cf)| PathPoint {
            pose: *pose,
            cf_index: *cf,
            contacts: cube_corner_contacts(pose),
        })
        .collect();
    assert_eq!((path[0].contacts.len(), path[1].contacts.len()), (4, 8));
    let config = GeneratorConfig::default();
    let n = norms();
    let task = CompliantTask::new(&path, &n, &config).unwrap();
    let segs = task.segments();
    let k = segs
        .iter()
        .position(|s| s.cf_index == 1)
        .expect("a segment in the two-contact CF");
    let (approach, rest) = (&segs[k], &segs[k + 1]);
    let g = approach
        .guard
        .expect("the contact-making segment is guarded");
    assert_relative_eq!(g.gap, gap, max_relative = 1e-9);
    assert!(approach.twist_scale > 0.0 && !approach.rest && !approach.approach);
    // W: the floor's three directions and the wall's normal as a pure force.
    assert_eq!(approach.subspaces.dim_wrench, 4);
    let pure = crate::se3::Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let r = path[1].pose * n.reference_point;
    for w in path[0]
        .contacts
        .iter()
        .map(|ec| ec.unit_wrench(r).to_vector())
        .chain([pure])
    {
        let p = projected_onto_w(&approach.subspaces, &n.compliance, &w);
        assert_relative_eq!(p, w, epsilon = 1e-9 * w.norm());
    }
    // The wall's own unit wrenches carry torques the approach leaves to the pose loop.
    let wall = path[1]
        .contacts
        .iter()
        .find(|ec| ec.normal.x > 0.5)
        .unwrap();
    let w = wall.unit_wrench(r).to_vector();
    assert!((projected_onto_w(&approach.subspaces, &n.compliance, &w) - w).norm() > 1e-3);
    // The approach's desired wrench lies in its W (the floor's and the pure force's sum).
    let w = approach.desired_wrench.to_vector();
    assert_relative_eq!(
        projected_onto_w(&approach.subspaces, &n.compliance, &w),
        w,
        epsilon = 1e-9 * w.norm()
    );
    assert!(w[0] > 0.0, "it pushes towards the wall: {w}");
    // The rest: no motion, the CF's own 5-dimensional W and wrench, blended from the approach.
    assert!(rest.rest && rest.blend_within && rest.cf_index == 1 && rest.guard.is_none());
    assert_eq!(rest.subspaces.dim_wrench, 5);
    assert_eq!(rest.start_pose, path[1].pose);
    let b = rest.blend_from.expect("the rest blends from the approach");
    assert_eq!(b.start_s, rest.start_time);
    assert_eq!(b.subspaces, approach.subspaces);
    assert_eq!(b.wrench, approach.desired_wrench);
    // With the switch off: the paper's single segment with the CF's own subspaces.
    let single = CompliantTask::new(
        &path,
        &n,
        &GeneratorConfig {
            pure_force_approach: false,
            ..config
        },
    )
    .unwrap();
    let s = single.segments().iter().find(|s| s.cf_index == 1).unwrap();
    assert_eq!(s.subspaces.dim_wrench, 5);
    assert!(s.guard.is_some() && !single.segments().iter().any(|s| s.blend_within));
}
