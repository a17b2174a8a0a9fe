use nalgebra::{DMatrix, DVector, Isometry3, Translation3, UnitQuaternion};
use proptest::prelude::*;

use super::*;
use crate::contact::ElementaryContact;
use crate::control::weighted_pinv::masked;

const ENV: Frame = Frame::Environment;

fn controller() -> HybridController {
    HybridController::new(ControllerGains::default(), &crate::sim::eq56_stiffness()).unwrap()
}

fn setpoint(pose: Pose, twist: Twist, wrench: Wrench, subspaces: Subspaces) -> Setpoint {
    Setpoint {
        seq: 0,
        time: 0.0,
        segment: 0,
        cf_index: 0,
        pose,
        twist,
        wrench,
        subspaces,
        guard: None,
        settle: None,
        blend: None,
    }
}

/// Subspaces with `W` = the first `h` columns of `g` and `T` their reciprocal complement (raw
/// coordinate orthogonal complement), in the environment frame at `r`.
fn subspaces_from(g: &Matrix6, h: usize, r: Point3<f64>) -> Subspaces {
    let w = masked(g, h);
    let mut svd = w.svd(true, false);
    svd.sort_by_singular_values();
    let u = svd.u.unwrap();
    let mut t = Matrix6::zeros();
    for j in h..6 {
        t.set_column(j - h, &u.column(j));
    }
    Subspaces {
        wrench_basis: w,
        twist_basis: t,
        dim_wrench: h,
        frame: ENV,
        ref_point: r,
    }
}

/// A strictly diagonally dominant (hence invertible, also in every leading block) matrix.
fn dominant(entries: &[f64; 36], scale: f64) -> Matrix6 {
    Matrix6::from_fn(|i, j| {
        if i == j {
            4.0 * scale
        } else {
            0.5 * entries[6 * i + j] * scale
        }
    })
}

fn cube_floor_subspaces(r: Point3<f64>) -> Subspaces {
    // Cube of edge 0.25 m resting on the floor z = 0, centre at r: four corner ECs, normal +z.
    let ecs: Vec<_> = [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)]
        .iter()
        .map(|&(sx, sy)| {
            ElementaryContact::new(
                Point3::new(r.x + 0.125 * sx, r.y + 0.125 * sy, 0.0),
                Vector3::z(),
            )
            .unwrap()
        })
        .collect();
    // The CTG's normalisation for l_w = 0.14 m (C = diag(I, I/l_w²), L = diag(I, I/l_w)).
    let l = Matrix6::from_diagonal(&Vector6::new(
        1.0,
        1.0,
        1.0,
        1.0 / 0.14,
        1.0 / 0.14,
        1.0 / 0.14,
    ));
    Subspaces::from_contacts(
        &ecs,
        r,
        &l,
        crate::task_generator::DEFAULT_SINGULAR_VALUE_THRESHOLD,
    )
}

fn v6(a: [f64; 6]) -> Vector6 {
    Vector6::from_row_slice(&a)
}

fn assert_close(a: &Vector6, b: &Vector6, tol: f64) {
    let scale = 1.0 + a.norm().max(b.norm());
    assert!((a - b).norm() <= tol * scale, "{a} vs {b}");
}

/// Least-squares residual of `v` against the first `k` columns of `basis`, relative to |v|.
fn ls_residual(basis: &Matrix6, k: usize, v: &Vector6) -> f64 {
    if k == 0 {
        return v.norm();
    }
    let a = DMatrix::from_fn(6, k, |i, j| basis[(i, j)]);
    let b = DVector::from_column_slice(v.as_slice());
    let x = a.clone().svd(true, true).solve(&b, 1e-14).unwrap();
    (a * x - b).norm() / v.norm().max(1e-300)
}

fn sample_subspaces() -> Subspaces {
    let g = Matrix6::from_fn(|i, j| {
        ((i * 7 + j * 3) as f64 * 0.37).sin() + if i == j { 1.5 } else { 0.0 }
    });
    subspaces_from(&g, 3, Point3::new(0.1, -0.2, 0.3))
}

#[test]
fn measured_equals_desired_gives_the_m_weighted_projection_of_t_d() {
    let s = sample_subspaces();
    let r = s.ref_point;
    let x_d = Isometry3::from_parts(
        Translation3::new(0.1, -0.2, 0.3),
        UnitQuaternion::from_euler_angles(0.2, -0.1, 0.4),
    );
    // t_d given at another point: the controller must reduce it to r first.
    let t_d = Twist::new(
        Vector3::new(0.01, -0.02, 0.005),
        Vector3::new(0.01, 0.02, -0.03),
        ENV,
        Point3::new(1.0, 0.0, 0.0),
    );
    let w_d = Wrench::new(
        Vector3::new(1.0, 2.0, 30.0),
        Vector3::new(0.5, -0.2, 0.1),
        ENV,
        Point3::new(0.0, 1.0, 0.0),
    );
    let mut c = controller();
    let out = c.step(&setpoint(x_d, t_d, w_d, s), &x_d, &w_d).unwrap();

    // Reference: normal equations, T u with u = (Tᵀ M T)⁻¹ Tᵀ M t_d.
    let m = ControllerGains::default().inertia_weight;
    let t3 = s.twist_basis.fixed_columns::<3>(0).into_owned();
    let td = t_d.reduced_to(r).to_vector();
    let u = (t3.transpose() * m * t3).try_inverse().unwrap() * t3.transpose() * m * td;
    assert_close(&out.twist.to_vector(), &(t3 * u), 1e-10);
    assert_eq!(out.twist.frame, ENV);
    assert_eq!(out.twist.ref_point, r);
    assert!(out.wrench_part.to_vector().norm() < 1e-12);
    assert!(out.pose_error.to_vector().norm() < 1e-12);
    assert!(out.wrench_error_in_w.to_vector().norm() < 1e-12);
    // A twist already in T passes unchanged.
    let in_t = Twist::from_vector(&(t3 * Vector3::new(0.3, -0.1, 0.2)), ENV, r);
    let out = c.step(&setpoint(x_d, in_t, w_d, s), &x_d, &w_d).unwrap();
    assert_close(&out.twist.to_vector(), &in_t.to_vector(), 1e-10);
    assert_eq!(c.operator_updates(), 1);
}

#[test]
fn the_wrench_loop_acts_only_in_span_of_c_w_and_ignores_errors_it_cannot_see() {
    let s = sample_subspaces();
    let mut c = controller();
    let cc = c.weights().compliance;
    let x = Pose::identity();
    let zero_t = Twist::zero(ENV, s.ref_point);
    let w_d = Wrench::zero(ENV, s.ref_point);
    let cw = cc * s.wrench_basis;
    for k in 0..20 {
        let e = v6([
            (k as f64 * 1.3).sin() * 10.0,
            (k as f64 * 2.1).cos() * 10.0,
            (k as f64 * 0.7).sin() * 30.0,
            (k as f64 * 1.9).cos(),
            (k as f64 * 0.3).sin(),
            (k as f64 * 2.9).cos(),
        ]);
        // w_m = −e so that w_d − w_m = e.
        let w_m = Wrench::from_vector(&(-e), ENV, s.ref_point);
        let out = c.step(&setpoint(x, zero_t, w_d, s), &x, &w_m).unwrap();
        let tw = out.wrench_part.to_vector();
        assert!(tw.norm() > 0.0);
        assert!(
            ls_residual(&cw, s.dim_wrench, &tw) < 1e-9,
            "t_c^w outside span(C_c W)"
        );
        assert!(
            ls_residual(
                &s.wrench_basis,
                s.dim_wrench,
                &out.wrench_error_in_w.to_vector()
            ) < 1e-9
        );
        assert!(out.twist_part.to_vector().norm() < 1e-15);

        // Remove the part of e the wrench loop sees: e' with Wᵀ C_c e' = 0 → no motion.
        let w3 = s.wrench_basis.fixed_columns::<3>(0).into_owned();
        let a = (w3.transpose() * cc * w3).try_inverse().unwrap() * w3.transpose() * cc * e;
        let unseen = e - w3 * a;
        assert!((w3.transpose() * cc * unseen).norm() < 1e-9 * e.norm());
        let w_m = Wrench::from_vector(&(-unseen), ENV, s.ref_point);
        let out = c.step(&setpoint(x, zero_t, w_d, s), &x, &w_m).unwrap();
        assert!(out.wrench_part.to_vector().norm() < 1e-12 * (1.0 + tw.norm()));
        assert!(out.wrench_error_in_w.to_vector().norm() < 1e-9 * unseen.norm());
    }
}

#[test]
fn pose_error_along_t_is_fed_back_with_k_x_and_along_w_is_not() {
    let s = subspaces_from(
        &Matrix6::from_fn(|i, j| {
            ((i * 5 + j * 11) as f64 * 0.29).cos() + if i == j { 2.0 } else { 0.0 }
        }),
        2,
        Point3::origin(),
    );
    let mut c = controller();
    let k_x = c.gains().k_pose;
    let m = c.weights().inertia;
    let x_d = Pose::identity();
    let zero_t = Twist::zero(ENV, s.ref_point);
    let w = Wrench::zero(ENV, s.ref_point);
    let eps = 1e-3;
    // Along T: X_m = exp(−ε τ) X_d, so log(X_m⁻¹ X_d) = ε τ and Ad_{X_m} τ = τ.
    let tau = s.twist_basis * v6([0.3, -0.5, 0.2, 0.7, 0.0, 0.0]);
    let x_m = crate::se3::exp(&(-tau * eps));
    let out = c.step(&setpoint(x_d, zero_t, w, s), &x_m, &w).unwrap();
    assert_close(&out.pose_error.to_vector(), &(tau * eps), 1e-12);
    assert_close(&out.twist.to_vector(), &(tau * (eps * k_x)), 1e-12);
    // Along W (the M_c-orthogonal complement of T is M_c⁻¹ span(W)): nothing.
    let delta = m.try_inverse().unwrap() * s.wrench_basis * v6([1.0, -2.0, 0.0, 0.0, 0.0, 0.0]);
    let x_m = crate::se3::exp(&(-delta * eps));
    let out = c.step(&setpoint(x_d, zero_t, w, s), &x_m, &w).unwrap();
    assert!(out.pose_error.to_vector().norm() > 0.5 * eps * delta.norm());
    assert!(out.twist.to_vector().norm() < 1e-12);
}

#[test]
fn inputs_in_another_frame_or_not_finite_are_refused() {
    let s = sample_subspaces();
    let x = Pose::identity();
    let t = Twist::zero(ENV, s.ref_point);
    let w = Wrench::zero(ENV, s.ref_point);
    let mut c = controller();
    let sp = setpoint(x, t, w, s);
    let mut bad = sp;
    bad.twist.frame = Frame::Object;
    assert!(matches!(
        c.step(&bad, &x, &w),
        Err(ControlError::WrongFrame {
            quantity: "setpoint twist",
            found: Frame::Object
        })
    ));
    let mut bad = sp;
    bad.subspaces.frame = Frame::Flange;
    assert!(matches!(
        c.step(&bad, &x, &w),
        Err(ControlError::WrongFrame { .. })
    ));
    let mut w_sensor = w;
    w_sensor.frame = Frame::Sensor;
    assert!(matches!(
        c.step(&sp, &x, &w_sensor),
        Err(ControlError::WrongFrame {
            quantity: "measured wrench",
            ..
        })
    ));
    let mut w_nan = w;
    w_nan.force.x = f64::NAN;
    assert!(matches!(
        c.step(&sp, &x, &w_nan),
        Err(ControlError::NonFinite { .. })
    ));
    let x_inf = Isometry3::translation(f64::INFINITY, 0.0, 0.0);
    assert!(matches!(
        c.step(&sp, &x_inf, &w),
        Err(ControlError::NonFinite {
            quantity: "measured pose"
        })
    ));
    let mut bad = sp;
    bad.subspaces.twist_basis[(0, 0)] = f64::NAN;
    assert!(matches!(
        c.step(&bad, &x, &w),
        Err(ControlError::NonFinite { .. })
    ));
    let mut bad = sp;
    bad.subspaces.dim_wrench = 7;
    assert!(matches!(
        c.step(&bad, &x, &w),
        Err(ControlError::InvalidDimension { dim_wrench: 7 })
    ));
    // Redundant twist basis.
    let mut bad = sp;
    let c0 = bad.subspaces.twist_basis.column(0).into_owned();
    bad.subspaces.twist_basis.set_column(1, &c0);
    assert!(matches!(
        c.step(&bad, &x, &w),
        Err(ControlError::DegenerateSubspaces { rank_twist: 2, .. })
    ));
    // W not reciprocal to T.
    let mut bad = sp;
    let t0 = bad.subspaces.twist_basis.column(0).into_owned();
    bad.subspaces.wrench_basis.set_column(0, &t0);
    assert!(matches!(
        c.step(&bad, &x, &w),
        Err(ControlError::NotReciprocal { .. })
    ));
    // Nothing was cached by the failures; a good setpoint still works.
    assert_eq!(c.operator_updates(), 0);
    c.step(&sp, &x, &w).unwrap();
    c.step(&sp, &x, &w).unwrap();
    assert_eq!(c.operator_updates(), 1);
}

#[test]
fn free_space_and_full_constraint() {
    let r = Point3::new(0.0, 0.0, 1.0);
    let mut c = controller();
    let x = Pose::identity();
    let t_d = Twist::new(
        Vector3::new(0.01, 0.0, 0.0),
        Vector3::new(0.0, 0.0, 0.02),
        ENV,
        r,
    );
    let w0 = Wrench::zero(ENV, r);
    let out = c
        .step(&setpoint(x, t_d, w0, Subspaces::free(ENV, r)), &x, &w0)
        .unwrap();
    let expected = t_d.to_vector() + out.pose_error.to_vector() * c.gains().k_pose;
    assert_close(&out.twist.to_vector(), &expected, 1e-14);
    // dim W = 6: the wrench loop drives all six directions, t_c = −K_w C_c (w_d − w_m).
    let full = Subspaces {
        wrench_basis: Matrix6::identity(),
        twist_basis: Matrix6::zeros(),
        dim_wrench: 6,
        frame: ENV,
        ref_point: r,
    };
    let w_d = Wrench::new(
        Vector3::new(0.0, 0.0, 10.0),
        Vector3::new(1.0, 0.0, 0.0),
        ENV,
        r,
    );
    let out = c.step(&setpoint(x, t_d, w_d, full), &x, &w0).unwrap();
    let expected = -c.weights().compliance * w_d.to_vector() * c.gains().k_wrench;
    assert_close(&out.twist.to_vector(), &expected, 1e-14);
    assert!(out.twist_part.to_vector().norm() < 1e-15);
}

/// The quasi-static cube-on-floor plant: the flange carries the cube through the mount spring
/// K_c; on the floor the cube is held flat at z = h and the floor's wrench balances the spring.
struct CubeOnFloor {
    /// Where the cube would be without contact (the flange's image of the object).
    flange: Pose,
    stiffness: Matrix6,
    half: f64,
}

impl CubeOnFloor {
    /// The object pose and the wrench the floor exerts on it (environment frame, at the cube's
    /// centre), and whether it touches.
    fn measure(&self) -> (Pose, Wrench, bool) {
        let p = self.flange.translation.vector;
        let rv = self.flange.rotation.scaled_axis();
        if p.z >= self.half {
            let c = Point3::from(p);
            return (self.flange, Wrench::zero(ENV, c), false);
        }
        let (_, _, yaw) = self.flange.rotation.euler_angles();
        let object = Isometry3::from_parts(
            Translation3::new(p.x, p.y, self.half),
            UnitQuaternion::from_euler_angles(0.0, 0.0, yaw),
        );
        // Object minus flange in the constrained directions (small angles).
        let d = v6([0.0, 0.0, self.half - p.z, -rv.x, -rv.y, 0.0]);
        let w = self.stiffness * d;
        let centre = Point3::new(p.x, p.y, self.half);
        let wrench = Wrench::from_vector(&w, ENV, centre);
        // The face contact model holds only with the centre of pressure inside the face.
        assert!(w[3].abs() <= self.half * w[2] && w[4].abs() <= self.half * w[2]);
        (object, wrench, true)
    }

    /// Moves the flange by the object twist `t` (environment frame) for `dt`.
    fn apply(&mut self, t: &Twist, dt: f64) {
        let spatial = t.reduced_to(Point3::origin()).to_vector();
        self.flange = crate::se3::exp(&(spatial * dt)) * self.flange;
    }
}

/// Runs the 100 Hz loop; `flip` uses the paper's printed sign t_c^w = +C_c W u_w instead.
fn press_cube(flip: bool, seconds: f64) -> (CubeOnFloor, Vec<(f64, bool)>) {
    let half = 0.125;
    let stiffness = crate::sim::eq56_stiffness();
    let mut c = HybridController::new(ControllerGains::default(), &stiffness).unwrap();
    let r = Point3::new(0.0, 0.0, half);
    let s = cube_floor_subspaces(r);
    assert_eq!(s.dim_wrench, 3);
    let x_d = Isometry3::translation(0.0, 0.0, half);
    let w_d = Wrench::new(Vector3::new(0.0, 0.0, 50.0), Vector3::zeros(), ENV, r);
    let sp = setpoint(x_d, Twist::zero(ENV, r), w_d, s);
    let mut plant = CubeOnFloor {
        // 2 mm above the floor, 1 mm off in x, 10 mrad of yaw.
        flange: Isometry3::from_parts(
            Translation3::new(1e-3, 0.0, half + 2e-3),
            UnitQuaternion::from_euler_angles(0.0, 0.0, 0.01),
        ),
        stiffness,
        half,
    };
    let dt = 0.01;
    let mut log = Vec::new();
    for _ in 0..(seconds / dt).round() as usize {
        let (x_m, w_m, touching) = plant.measure();
        let out = c.step(&sp, &x_m, &w_m).unwrap();
        let t = if flip {
            out.twist_part
                .try_add(&out.wrench_part.scaled(-1.0))
                .unwrap()
        } else {
            out.twist
        };
        plant.apply(&t, dt);
        log.push((w_m.force.z, touching));
    }
    assert_eq!(c.operator_updates(), 1);
    (plant, log)
}

#[test]
fn closed_loop_cube_pressed_on_the_floor_converges_to_the_desired_force() {
    let (plant, log) = press_cube(false, 10.0);
    let (x, w, touching) = plant.measure();
    assert!(touching);
    assert!((w.force.z - 50.0).abs() < 0.5, "normal force {}", w.force.z);
    assert!(w.torque.norm() < 0.05 && w.force.xy().norm() < 1e-9);
    // Once made, the contact is never lost, and the force never overshoots by more than 1%.
    let first = log.iter().position(|&(_, t)| t).expect("contact is made");
    assert!(first < 100, "contact after {first} ticks");
    assert!(log[first..].iter().all(|&(fz, t)| t && fz <= 50.5));
    // The flange went down by the mount deflection 50 N / 50 kN/m = 1 mm, not further.
    assert!((plant.flange.translation.z - (0.125 - 1e-3)).abs() < 2e-5);
    // Pose feedback in T (x, y, yaw) with K_X = 0.05/s: the 1 mm x error decays as e^{−K_X t}.
    let expected = 1e-3 * (-0.05f64 * 10.0).exp();
    assert!(
        (x.translation.x - expected).abs() < 0.02 * expected,
        "x = {}",
        x.translation.x
    );
    let (_, _, yaw) = x.rotation.euler_angles();
    let expected_yaw = 0.01 * (-0.05f64 * 10.0).exp();
    assert!(
        (yaw - expected_yaw).abs() < 0.03 * expected_yaw,
        "yaw = {yaw}"
    );
}

#[test]
fn closed_loop_with_the_papers_printed_sign_runs_away_from_the_floor() {
    let (plant, log) = press_cube(true, 10.0);
    let (_, _, touching) = plant.measure();
    assert!(!touching);
    assert!(log.iter().all(|&(_, t)| !t));
    // It leaves at K_w C_c |w_d| = 3 mm/s.
    assert!(plant.flange.translation.z > 0.125 + 0.02);
}

fn pose_strategy() -> impl Strategy<Value = Pose> {
    (
        proptest::array::uniform3(-0.5f64..0.5),
        proptest::array::uniform3(-1.0f64..1.0),
    )
        .prop_map(|(p, a)| {
            Isometry3::from_parts(
                Translation3::from(Vector3::from(p)),
                UnitQuaternion::from_scaled_axis(Vector3::from(a)),
            )
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn the_command_does_not_depend_on_the_choice_of_bases(
        g in proptest::array::uniform32(-1.0f64..1.0),
        g_tail in proptest::array::uniform4(-1.0f64..1.0),
        a in proptest::array::uniform32(-1.0f64..1.0),
        b in proptest::array::uniform32(-1.0f64..1.0),
        h in 0usize..=6,
        x_d in pose_strategy(),
        dx in proptest::array::uniform6(-0.05f64..0.05),
        td in proptest::array::uniform6(-0.1f64..0.1),
        wd in proptest::array::uniform6(-50.0f64..50.0),
        wm in proptest::array::uniform6(-50.0f64..50.0),
        r in proptest::array::uniform3(-0.5f64..0.5),
    ) {
        let mut ge = [0.0; 36];
        ge[..32].copy_from_slice(&g);
        ge[32..].copy_from_slice(&g_tail);
        let mut ae = [0.0; 36];
        ae[..32].copy_from_slice(&a);
        let mut be = [0.0; 36];
        be[..32].copy_from_slice(&b);
        let r = Point3::from(r);
        // Mix force/torque scales so raw coordinates are far from orthonormal.
        let scale = Matrix6::from_diagonal(&v6([1.0, 1.0, 1.0, 0.1, 0.1, 0.1]));
        let s1 = subspaces_from(&(scale * dominant(&ge, 1.0)), h, r);
        let mut s2 = s1;
        s2.wrench_basis = masked(&(s1.wrench_basis * dominant(&ae, 1.0)), h);
        s2.twist_basis = masked(&(s1.twist_basis * dominant(&be, 0.3)), 6 - h);
        let x_m = x_d * crate::se3::exp(&v6(dx));
        let t_d = Twist::from_vector(&v6(td), ENV, Point3::origin());
        let w_d = Wrench::from_vector(&v6(wd), ENV, r);
        let w_m = Wrench::from_vector(&v6(wm), ENV, Point3::new(0.2, 0.0, 0.0));
        let o1 = controller().step(&setpoint(x_d, t_d, w_d, s1), &x_m, &w_m).unwrap();
        let o2 = controller().step(&setpoint(x_d, t_d, w_d, s2), &x_m, &w_m).unwrap();
        let close = |a: Vector6, b: Vector6| (a - b).norm() <= 1e-8 * (1e-6 + a.norm().max(b.norm()));
        prop_assert!(close(o1.twist.to_vector(), o2.twist.to_vector()));
        prop_assert!(close(o1.twist_part.to_vector(), o2.twist_part.to_vector()));
        prop_assert!(close(o1.wrench_part.to_vector(), o2.wrench_part.to_vector()));
        prop_assert!(close(o1.wrench_error_in_w.to_vector(), o2.wrench_error_in_w.to_vector()));
    }
}

#[test]
fn pose_error_is_re_expressed_in_the_task_frame_at_the_working_point() {
    // X_m = exp(−ε τ) X_d for a spatial twist τ (environment frame, at the origin): then
    // log(X_m⁻¹ X_d) = ε Ad_{X_d}⁻¹ τ in the body frame, and the controller must report ε τ again
    // once moved to the environment frame, whatever X_d and the working point are.
    let r = Point3::new(0.4, -0.3, 0.2);
    let s = Subspaces::free(ENV, r);
    let x_d = Isometry3::from_parts(
        Translation3::new(0.5, -0.2, 0.3),
        UnitQuaternion::from_euler_angles(0.7, -0.4, 1.2),
    );
    let tau = v6([0.2, -0.1, 0.3, 0.5, -0.7, 0.2]);
    let eps = 1e-2;
    let x_m = crate::se3::exp(&(-tau * eps)) * x_d;
    let z = Wrench::zero(ENV, r);
    let mut c = controller();
    let out = c
        .step(&setpoint(x_d, Twist::zero(ENV, r), z, s), &x_m, &z)
        .unwrap();
    assert_eq!(out.pose_error.ref_point, r);
    let at_origin = out.pose_error.reduced_to(Point3::origin()).to_vector();
    assert_close(&at_origin, &(tau * eps), 1e-12);
}

#[test]
fn too_little_contact_force_moves_the_object_into_the_floor() {
    // w = "environment on object": the floor pushes up (+z). With w_d = 50 N up and nothing
    // measured yet, the object must move down, at K_w · 50 N / 50 kN/m = 3 mm/s.
    let r = Point3::new(0.0, 0.0, 0.125);
    let s = cube_floor_subspaces(r);
    let x = Isometry3::translation(0.0, 0.0, 0.125);
    let w_d = Wrench::new(Vector3::new(0.0, 0.0, 50.0), Vector3::zeros(), ENV, r);
    let mut c = controller();
    let out = c
        .step(
            &setpoint(x, Twist::zero(ENV, r), w_d, s),
            &x,
            &Wrench::zero(ENV, r),
        )
        .unwrap();
    assert_close(
        &out.twist.to_vector(),
        &v6([0.0, 0.0, -3e-3, 0.0, 0.0, 0.0]),
        1e-12,
    );
    assert_close(&out.wrench_error_in_w.to_vector(), &w_d.to_vector(), 1e-9);
}

/// A blended tick (issue 14 item 3, paper ref [11]) commands exactly `α · t_c(new) + (1 − α)
/// · t_c(previous)`, each computed by eqs 31–41 with its own subspaces and wrench (the
/// previous at its own reference point); at α = 0 it is the previous CF's command, and the
/// operators of both are cached (no recomputation on a steady blend).
#[test]
fn a_blended_tick_weights_the_two_strategies() {
    let r_old = Point3::new(0.0, 0.0, 0.125);
    let r_new = Point3::new(0.01, 0.02, 0.125);
    let old_s = cube_floor_subspaces(r_old);
    let new_s = sample_subspaces();
    let new_s = Subspaces {
        ref_point: r_new,
        ..new_s
    };
    let x_d = Isometry3::translation(0.01, 0.02, 0.125);
    let x_m = Translation3::new(0.002, -0.001, 0.0005)
        * UnitQuaternion::from_scaled_axis(Vector3::new(0.003, -0.002, 0.001))
        * x_d;
    let t_d = Twist::new(
        Vector3::new(0.004, -0.002, 0.0),
        Vector3::new(0.0, 0.0, 0.01),
        ENV,
        r_new,
    );
    let w_old = Wrench::new(Vector3::new(0.0, 0.0, 40.0), Vector3::zeros(), ENV, r_old);
    let w_new = Wrench::new(
        Vector3::new(3.0, -2.0, 30.0),
        Vector3::new(0.5, 0.1, -0.2),
        ENV,
        r_new,
    );
    let w_m = Wrench::new(
        Vector3::new(1.0, 0.5, 20.0),
        Vector3::new(0.1, 0.0, 0.0),
        ENV,
        r_old,
    );
    let new_out = controller()
        .step(&setpoint(x_d, t_d, w_new, new_s), &x_m, &w_m)
        .unwrap();
    let old_out = controller()
        .step(&setpoint(x_d, t_d, w_old, old_s), &x_m, &w_m)
        .unwrap();
    let mut c = controller();
    for (k, alpha) in [0.0, 0.25, 0.7, 0.7].into_iter().enumerate() {
        let sp = Setpoint {
            blend: Some(crate::task_generator::Blend {
                weight: alpha,
                subspaces: old_s,
                wrench: w_old,
            }),
            ..setpoint(x_d, t_d, w_new, new_s)
        };
        let out = c.step(&sp, &x_m, &w_m).unwrap();
        let expect = |a: &Twist, b: &Twist| {
            a.reduced_to(r_new).to_vector() * alpha
                + b.reduced_to(r_new).to_vector() * (1.0 - alpha)
        };
        assert_close(
            &out.twist.to_vector(),
            &expect(&new_out.twist, &old_out.twist),
            1e-12,
        );
        assert_close(
            &out.twist_part.to_vector(),
            &expect(&new_out.twist_part, &old_out.twist_part),
            1e-12,
        );
        assert_close(
            &out.wrench_part.to_vector(),
            &expect(&new_out.wrench_part, &old_out.wrench_part),
            1e-12,
        );
        // The error reported is that of the setpoint's own W.
        assert_close(
            &out.wrench_error_in_w.to_vector(),
            &new_out.wrench_error_in_w.to_vector(),
            1e-12,
        );
        assert_eq!(out.twist.ref_point, r_new);
        // Two sets of operators, computed once each.
        assert_eq!(c.operator_updates(), 2, "tick {k}");
    }
    // The blend ends: the next tick uses the cached new operators, no recomputation.
    let out = c
        .step(&setpoint(x_d, t_d, w_new, new_s), &x_m, &w_m)
        .unwrap();
    assert_close(&out.twist.to_vector(), &new_out.twist.to_vector(), 1e-12);
    assert_eq!(c.operator_updates(), 2);
    // A weight outside [0, 1] is refused.
    let bad = Setpoint {
        blend: Some(crate::task_generator::Blend {
            weight: 1.5,
            subspaces: old_s,
            wrench: w_old,
        }),
        ..setpoint(x_d, t_d, w_new, new_s)
    };
    assert!(matches!(
        c.step(&bad, &x_m, &w_m),
        Err(ControlError::InvalidBlendWeight { .. })
    ));
}
