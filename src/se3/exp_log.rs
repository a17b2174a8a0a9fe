//! The exponential and logarithm of SE(3) in `[v; ω]` coordinates, `hat`/`vee` and the adjoint.

use nalgebra::{Isometry3, Matrix4, Translation3, Vector3};

use super::so3;
use super::{Matrix6, Pose, Vector6};

/// `exp(ξ)` for `ξ = [v; ω]`: the pose reached from the identity by following the constant body
/// twist `ξ` for unit time, `R = exp([ω×])`, `p = J_l(ω) v` (paper eq 17 with `t − t_i = 1`).
///
/// Closed form; the coefficients switch to their Taylor series below 10⁻² rad, so it is exact
/// to rounding at every angle.
pub fn exp(xi: &Vector6) -> Pose {
    let v = Vector3::new(xi[0], xi[1], xi[2]);
    let w = Vector3::new(xi[3], xi[4], xi[5]);
    let (b, c) = so3::jl_coefficients(w.norm());
    let wxv = w.cross(&v);
    let p = v + wxv * b + w.cross(&wxv) * c;
    Isometry3::from_parts(Translation3::from(p), so3::exp(&w))
}

/// `log(X)`: the body twist `ξ = [v; ω]` with `exp(ξ) = X` and `|ω| ≤ π` (paper eq 13).
///
/// `ω = log(R)` through the quaternion; `v = J_l(ω)⁻¹ p`. Stable near zero and near π.
pub fn log(x: &Pose) -> Vector6 {
    let w = so3::log(&x.rotation);
    let p = x.translation.vector;
    let d = so3::jl_inverse_coefficient(w.norm());
    let wxp = w.cross(&p);
    let v = p - wxp * 0.5 + w.cross(&wxp) * d;
    Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
}

/// `ξ^ = [[ω×] v; 0 0]`: the 4×4 matrix of the Lie algebra se(3) (paper eq 13's left side).
pub fn hat(xi: &Vector6) -> Matrix4<f64> {
    let w = so3::hat(&Vector3::new(xi[3], xi[4], xi[5]));
    let mut m = Matrix4::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
    m[(0, 3)] = xi[0];
    m[(1, 3)] = xi[1];
    m[(2, 3)] = xi[2];
    m
}

/// The inverse of [`hat`]: reads `[v; ω]` from a 4×4 se(3) matrix.
pub fn vee(m: &Matrix4<f64>) -> Vector6 {
    let w = so3::vee(&m.fixed_view::<3, 3>(0, 0).into_owned());
    Vector6::new(m[(0, 3)], m[(1, 3)], m[(2, 3)], w.x, w.y, w.z)
}

/// The adjoint `Ad_X = [[R, [p×]R], [0, R]]` of `X = (R, p)` acting on twist coordinates
/// `[v; ω]`.
///
/// If `ξ` is a twist expressed in frame B and reduced to B's origin, and `X` is the pose of B in
/// frame A, then `Ad_X ξ` is the same twist expressed in A and reduced to A's origin. It also
/// satisfies `X exp(ξ) X⁻¹ = exp(Ad_X ξ)`.
pub fn adjoint(x: &Pose) -> Matrix6 {
    block_triangular(x, (0, 3))
}

/// The co-adjoint `Ad_X⁻ᵀ = [[R, 0], [[p×]R, R]]` acting on wrench coordinates `[f; τ]`.
///
/// If `w` is a wrench expressed in frame B and reduced to B's origin, and `X` is the pose of B
/// in A, then `coadjoint(X) · w` is the same wrench expressed in A and reduced to A's origin.
/// With [`adjoint`] it keeps the pairing: `(Ad⁻ᵀ w)·(Ad ξ) = w·ξ`.
pub fn coadjoint(x: &Pose) -> Matrix6 {
    block_triangular(x, (3, 0))
}

/// `[[R, ·], [·, R]]` with `[p×]R` in the off-diagonal 3×3 block starting at `(row, col)`
/// (`(0, 3)`: the adjoint; `(3, 0)`: the co-adjoint) and zeros in the other one.
fn block_triangular(x: &Pose, (row, col): (usize, usize)) -> Matrix6 {
    let r = x.rotation.to_rotation_matrix().into_inner();
    let px = so3::hat(&x.translation.vector);
    let mut ad = Matrix6::zeros();
    ad.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    ad.fixed_view_mut::<3, 3>(row, col).copy_from(&(px * r));
    ad.fixed_view_mut::<3, 3>(3, 3).copy_from(&r);
    ad
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;
    use proptest::prelude::*;

    /// A random rotation vector: a direction drawn in the cube `[-1, 1]³` (`fallback` when it
    /// is nearly zero) times an angle in `[0, max_angle)`.
    pub(crate) fn rotation_vector(
        max_angle: f64,
        fallback: Vector3<f64>,
    ) -> impl Strategy<Value = Vector3<f64>> {
        (proptest::array::uniform3(-1.0f64..1.0), 0.0..max_angle).prop_map(move |(axis, angle)| {
            let a = Vector3::from(axis);
            let a = if a.norm() < 1e-3 {
                fallback
            } else {
                a.normalize()
            };
            a * angle
        })
    }

    /// A random twist with `|ω| < max_w` and `|v|` up to `max_v` per axis.
    pub(crate) fn twist_coords(max_v: f64, max_w: f64) -> impl Strategy<Value = Vector6> {
        (
            proptest::array::uniform3(-max_v..max_v),
            rotation_vector(max_w, Vector3::x()),
        )
            .prop_map(|(v, w)| Vector6::new(v[0], v[1], v[2], w.x, w.y, w.z))
    }

    /// A random pose with rotation angle up to π and translation up to `max_p` per axis.
    pub(crate) fn pose(max_p: f64) -> impl Strategy<Value = Pose> {
        (
            proptest::array::uniform3(-max_p..max_p),
            proptest::array::uniform4(-1.0f64..1.0),
        )
            .prop_map(|(p, q)| {
                let q = nalgebra::Quaternion::new(q[3], q[0], q[1], q[2]);
                let q = if q.norm() < 1e-3 {
                    UnitQuaternion::identity()
                } else {
                    UnitQuaternion::from_quaternion(q)
                };
                Isometry3::from_parts(Translation3::new(p[0], p[1], p[2]), q)
            })
    }

    fn matrix_exp(m: &Matrix4<f64>) -> Matrix4<f64> {
        // Scaling and squaring with a long Taylor series: slow but independent of our formula.
        let mut a = *m / 1024.0;
        let mut term = Matrix4::identity();
        let mut sum = Matrix4::identity();
        for k in 1..30 {
            term = term * a / k as f64;
            sum += term;
        }
        a = sum;
        for _ in 0..10 {
            a = a * a;
        }
        a
    }

    #[test]
    fn exp_matches_the_matrix_exponential() {
        let xi = Vector6::new(0.3, -0.2, 0.9, 1.1, -0.4, 2.2);
        let ours = exp(&xi).to_homogeneous();
        let reference = matrix_exp(&hat(&xi));
        assert!((ours - reference).norm() < 1e-10, "{ours} vs {reference}");
    }

    #[test]
    fn exp_of_pure_translation_and_zero() {
        let xi = Vector6::new(1.0, 2.0, 3.0, 0.0, 0.0, 0.0);
        let x = exp(&xi);
        assert_eq!(x.translation.vector, Vector3::new(1.0, 2.0, 3.0));
        assert_eq!(log(&Pose::identity()), Vector6::zeros());
    }

    #[test]
    fn log_is_stable_at_half_turn() {
        let x = Isometry3::from_parts(
            Translation3::new(0.2, -0.1, 0.5),
            UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.0, std::f64::consts::PI)),
        );
        let back = exp(&log(&x));
        assert!((back.to_homogeneous() - x.to_homogeneous()).norm() < 1e-12);
    }

    proptest! {
        #[test]
        fn exp_log_round_trip(x in pose(2.0)) {
            let back = exp(&log(&x));
            prop_assert!((back.to_homogeneous() - x.to_homogeneous()).norm() < 1e-10);
        }

        #[test]
        fn log_exp_round_trip(xi in twist_coords(2.0, std::f64::consts::PI - 1e-3)) {
            let back = log(&exp(&xi));
            prop_assert!((back - xi).norm() < 1e-9 * (1.0 + xi.norm()), "{} vs {}", back, xi);
        }

        #[test]
        fn hat_vee_round_trip(xi in twist_coords(2.0, 3.0)) {
            prop_assert_eq!(vee(&hat(&xi)), xi);
        }

        #[test]
        fn adjoint_conjugates_exp(x in pose(1.0), xi in twist_coords(1.0, 2.0)) {
            let lhs = x * exp(&xi) * x.inverse();
            let rhs = exp(&(adjoint(&x) * xi));
            prop_assert!((lhs.to_homogeneous() - rhs.to_homogeneous()).norm() < 1e-9);
        }

        #[test]
        fn coadjoint_keeps_the_pairing(
            x in pose(1.0), xi in twist_coords(1.0, 2.0), w in twist_coords(5.0, 3.0)
        ) {
            let before = w.dot(&xi);
            let after = (coadjoint(&x) * w).dot(&(adjoint(&x) * xi));
            prop_assert!((before - after).abs() < 1e-9 * (1.0 + before.abs()));
        }
    }
}
