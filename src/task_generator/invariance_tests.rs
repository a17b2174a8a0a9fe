//! Invariance of the generator (§6.3): a rigid motion of the whole problem, or a change of
//! length unit, leaves the physics of every setpoint unchanged.

use nalgebra::{DMatrix, Isometry3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;

use super::test_support::sample_path;
use super::*;
use crate::contact::ElementaryContact;
use crate::se3::strategies::rotation_vector;
use crate::se3::{Matrix6, Pose, Vector6, pose_distance};

fn paper_spec(length_unit: f64) -> MagnitudeSpec {
    // The same physical specification with lengths counted in units of `length_unit` metres:
    // speeds and torques scale by 1/length_unit, the unit compliance c = 1 m/N too.
    MagnitudeSpec::Indirect(IndirectSpec {
        force: 25.0,
        torque: 3.5 / length_unit,
        speed: 0.018 / length_unit,
        angular_speed: 0.025,
        mass: 1.0,
        compliance: 1.0 / length_unit,
        reference_point: [0.0; 3],
    })
}

/// The orthogonal projector onto the span of the first `dim` columns of `basis`.
fn span_projector(basis: &Matrix6, dim: usize) -> Matrix6 {
    if dim == 0 {
        return Matrix6::zeros();
    }
    let b = DMatrix::from_fn(6, dim, |i, j| basis[(i, j)]);
    let p = &b * (b.transpose() * &b).try_inverse().unwrap() * b.transpose();
    Matrix6::from_fn(|i, j| p[(i, j)])
}

fn block_rotation(g: &Pose) -> Matrix6 {
    let r = g.rotation.to_rotation_matrix().into_inner();
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(&r);
    m
}

fn moved_path(path: &[PathPoint], g: &Pose) -> Vec<PathPoint> {
    path.iter()
        .map(|p| PathPoint {
            pose: g * p.pose,
            cf_index: p.cf_index,
            contacts: p
                .contacts
                .iter()
                .map(|ec| ElementaryContact::new(g * ec.point, g.rotation * *ec.normal).unwrap())
                .collect(),
        })
        .collect()
}

fn scaled_path(path: &[PathPoint], k: f64) -> Vec<PathPoint> {
    path.iter()
        .map(|p| {
            let mut pose = p.pose;
            pose.translation.vector *= k;
            PathPoint {
                pose,
                cf_index: p.cf_index,
                contacts: p
                    .contacts
                    .iter()
                    .map(|ec| {
                        ElementaryContact::new((ec.point.coords * k).into(), *ec.normal).unwrap()
                    })
                    .collect(),
            }
        })
        .collect()
}

fn rigid_motion() -> impl Strategy<Value = Pose> {
    (
        proptest::array::uniform3(-5.0f64..5.0),
        rotation_vector(3.1, Vector3::z()),
    )
        .prop_map(|(p, w)| {
            Isometry3::from_parts(
                Translation3::new(p[0], p[1], p[2]),
                UnitQuaternion::from_scaled_axis(w),
            )
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn a_rigid_motion_of_the_whole_problem_changes_nothing_physical(g in rigid_motion()) {
        let path = sample_path();
        let norms = paper_spec(1.0).resolve().unwrap();
        let cfg = GeneratorConfig::default();
        let a = CompliantTask::new(&path, &norms, &cfg).unwrap();
        let b = CompliantTask::new(&moved_path(&path, &g), &norms, &cfg).unwrap();
        prop_assert_eq!(a.setpoint_count(), b.setpoint_count());
        prop_assert!((a.duration() - b.duration()).abs() < 1e-9 * a.duration());
        let rot = block_rotation(&g);
        for (sa, sb) in a.setpoints().zip(b.setpoints()) {
            // Mapped back, the desired pose, twist and wrench are the same.
            let (dp, dr) = pose_distance(&(g * sa.pose), &sb.pose);
            prop_assert!(dp < 1e-9 && dr < 1e-9);
            prop_assert!((rot * sa.twist.to_vector() - sb.twist.to_vector()).norm() < 1e-9);
            let fa = rot * sa.wrench.to_vector();
            prop_assert!((fa - sb.wrench.to_vector()).norm() < 1e-7 * (1.0 + fa.norm()));
            // Energies and dimensions are invariant.
            let ea = norms.kinetic_energy_of(&sa.twist.to_vector());
            let eb = norms.kinetic_energy_of(&sb.twist.to_vector());
            prop_assert!((ea - eb).abs() < 1e-9 * ea.max(1e-30));
            let pa = norms.potential_energy_of(&sa.wrench.to_vector());
            let pb = norms.potential_energy_of(&sb.wrench.to_vector());
            prop_assert!((pa - pb).abs() < 1e-7 * pa.max(1.0));
            prop_assert_eq!(sa.dim_wrench(), sb.dim_wrench());
            // The subspaces are the same subspaces (possibly other bases).
            let h = sa.dim_wrench();
            let wa = rot * span_projector(&sa.subspaces.wrench_basis, h) * rot.transpose();
            let wb = span_projector(&sb.subspaces.wrench_basis, h);
            prop_assert!((wa - wb).norm() < 1e-7);
            let ta = rot * span_projector(&sa.subspaces.twist_basis, 6 - h) * rot.transpose();
            let tb = span_projector(&sb.subspaces.twist_basis, 6 - h);
            prop_assert!((ta - tb).norm() < 1e-7);
        }
    }
}

#[test]
fn millimetres_and_inches_give_the_same_physical_setpoints() {
    let path = sample_path();
    let cfg = GeneratorConfig::default();
    let metres = CompliantTask::new(&path, &paper_spec(1.0).resolve().unwrap(), &cfg).unwrap();
    for unit in [1e-3, 0.0254] {
        let k = 1.0 / unit; // numbers in the new unit per metre
        let norms = paper_spec(unit).resolve().unwrap();
        // The time law's stiffnesses in the new unit: N/unit, N·unit/rad.
        let mut cfg_k = cfg;
        let m = &mut cfg_k.closed_loop.mount_stiffness;
        for (i, x) in m.iter_mut().enumerate() {
            *x *= if i < 3 { 1.0 / k } else { k };
        }
        cfg_k.closed_loop.contact_stiffness /= k;
        let other = CompliantTask::new(&scaled_path(&path, k), &norms, &cfg_k).unwrap();
        assert_eq!(metres.setpoint_count(), other.setpoint_count());
        assert!((metres.duration() - other.duration()).abs() < 1e-9 * metres.duration());
        // Lengths back to metres: [v; ω] → [v/k; ω], [f; τ] → [f; τ/k].
        let to_si = Matrix6::from_diagonal(&Vector6::new(1.0 / k, 1.0 / k, 1.0 / k, 1.0, 1.0, 1.0));
        let to_si_wrench =
            Matrix6::from_diagonal(&Vector6::new(1.0, 1.0, 1.0, 1.0 / k, 1.0 / k, 1.0 / k));
        let mn = metres.norms();
        for (sa, sb) in metres.setpoints().zip(other.setpoints()) {
            let mut xb = sb.pose;
            xb.translation.vector /= k;
            let (dp, dr) = pose_distance(&sa.pose, &xb);
            assert!(dp < 1e-12 && dr < 1e-9, "{dp} {dr}");
            let tb = to_si * sb.twist.to_vector();
            assert!((sa.twist.to_vector() - tb).norm() < 1e-12);
            let wb = to_si_wrench * sb.wrench.to_vector();
            assert!(
                (sa.wrench.to_vector() - wb).norm() < 1e-9 * sa.wrench.to_vector().norm().max(1.0)
            );
            assert_eq!(sa.dim_wrench(), sb.dim_wrench());
            // E_kin in kg·unit²/s² and E'_pot in N·unit convert back to the same joules.
            let ea = mn.kinetic_energy_of(&sa.twist.to_vector());
            let eb = other.norms().kinetic_energy_of(&sb.twist.to_vector()) / (k * k);
            assert!((ea - eb).abs() < 1e-9 * ea.max(1e-30));
            let pa = mn.potential_energy_of(&sa.wrench.to_vector());
            let pb = other.norms().potential_energy_of(&sb.wrench.to_vector()) / k;
            assert!((pa - pb).abs() < 1e-7 * pa.max(1.0));
        }
    }
}
