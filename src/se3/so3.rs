//! The rotation group SO(3): `hat`, `vee`, `exp`, `log` and the left Jacobian.
//!
//! Rotations are held as `nalgebra::UnitQuaternion<f64>`; the logarithm goes through the
//! quaternion (`θ = 2·atan2(|q_v|, q_w)`), which is well conditioned at every angle, including
//! near zero and near π where the matrix formula `acos((tr R − 1)/2)` loses all precision.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Below this angle (rad) the trigonometric coefficients use their Taylor series.
pub(crate) const SMALL_ANGLE: f64 = 1e-2;

/// `[ω×]`: the skew-symmetric matrix with `hat(ω) · x = ω × x`.
pub fn hat(omega: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(
        0.0, -omega.z, omega.y, //
        omega.z, 0.0, -omega.x, //
        -omega.y, omega.x, 0.0,
    )
}

/// The inverse of [`hat`]: reads `ω` back from a skew-symmetric matrix (the antisymmetric
/// part of any matrix).
pub fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        0.5 * (m[(2, 1)] - m[(1, 2)]),
        0.5 * (m[(0, 2)] - m[(2, 0)]),
        0.5 * (m[(1, 0)] - m[(0, 1)]),
    )
}

/// `exp([ω×])`: the rotation by angle `|ω|` about `ω/|ω|` (Rodrigues), as a unit quaternion.
pub fn exp(omega: &Vector3<f64>) -> UnitQuaternion<f64> {
    let theta = omega.norm();
    let half = 0.5 * theta;
    // sin(θ/2)/θ, with its Taylor series ½ − θ²/48 + θ⁴/3840 near zero.
    let k = if theta < SMALL_ANGLE {
        let t2 = theta * theta;
        0.5 - t2 / 48.0 + t2 * t2 / 3840.0
    } else {
        half.sin() / theta
    };
    UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(
        half.cos(),
        k * omega.x,
        k * omega.y,
        k * omega.z,
    ))
}

/// `log(R)`: the rotation vector `ω` with `exp(ω) = R` and `|ω| ≤ π`.
///
/// At exactly π both `ω` and `−ω` are logarithms; the one with `q_w ≥ 0` is returned.
pub fn log(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    let q = q.as_ref();
    // Pick the quaternion in the hemisphere w ≥ 0 so that θ ∈ [0, π].
    let (w, v) = if q.w < 0.0 {
        (-q.w, -q.imag())
    } else {
        (q.w, q.imag())
    };
    let n = v.norm();
    // θ = 2·atan2(n, w); factor = θ / n, with Taylor series 2/w·(1 − n²/(3w²)) for small n.
    let factor = if n < SMALL_ANGLE * 0.5 {
        let r = n * n / (w * w);
        2.0 / w * (1.0 - r / 3.0 + r * r / 5.0)
    } else {
        2.0 * n.atan2(w) / n
    };
    v * factor
}

/// The left Jacobian of SO(3), `J_l(ω) = I + (1−cos θ)/θ² [ω×] + (θ−sin θ)/θ³ [ω×]²`.
///
/// It relates a perturbation of the rotation vector to a perturbation of the rotation on the
/// left: `exp(ω + δ) ≈ exp(J_l(ω) δ) · exp(ω)`. It is also the matrix that maps the body
/// translational velocity parameter of an SE(3) logarithm to the translation (see
/// [`crate::se3::exp`]).
pub fn left_jacobian(omega: &Vector3<f64>) -> Matrix3<f64> {
    let (b, c) = jl_coefficients(omega.norm());
    let k = hat(omega);
    Matrix3::identity() + k * b + k * k * c
}

/// `J_l(ω)⁻¹ = I − ½[ω×] + (1/θ² − cot(θ/2)/(2θ)) [ω×]²`, well defined for `θ < 2π`.
pub fn left_jacobian_inverse(omega: &Vector3<f64>) -> Matrix3<f64> {
    let d = jl_inverse_coefficient(omega.norm());
    let k = hat(omega);
    Matrix3::identity() - k * 0.5 + k * k * d
}

/// The coefficients `B = (1−cos θ)/θ²` and `C = (θ−sin θ)/θ³` of the left Jacobian.
#[inline]
pub(crate) fn jl_coefficients(theta: f64) -> (f64, f64) {
    // B = ½·(sin(θ/2)/(θ/2))² is exact and free of cancellation at every angle.
    let half = 0.5 * theta;
    let sinc_half = if half < SMALL_ANGLE {
        1.0 - half * half / 6.0
    } else {
        half.sin() / half
    };
    let b = 0.5 * sinc_half * sinc_half;
    let c = if theta < SMALL_ANGLE {
        let t2 = theta * theta;
        1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0
    } else {
        (theta - theta.sin()) / (theta * theta * theta)
    };
    (b, c)
}

/// The coefficient `D = 1/θ² − cot(θ/2)/(2θ)` of `J_l⁻¹` (→ 1/12 at zero, 1/π² at π).
#[inline]
pub(crate) fn jl_inverse_coefficient(theta: f64) -> f64 {
    if theta < SMALL_ANGLE {
        let t2 = theta * theta;
        1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0
    } else {
        let half = 0.5 * theta;
        (1.0 - half * half.cos() / half.sin()) / (theta * theta)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    fn vec3(max: f64) -> impl Strategy<Value = Vector3<f64>> {
        (-max..max, -max..max, -max..max).prop_map(|(x, y, z)| Vector3::new(x, y, z))
    }

    #[test]
    fn hat_vee_round_trip_and_cross_product() {
        let w = Vector3::new(0.3, -1.2, 2.0);
        let x = Vector3::new(-0.7, 0.1, 0.4);
        assert_relative_eq!(vee(&hat(&w)), w);
        assert_relative_eq!(hat(&w) * x, w.cross(&x), epsilon = 1e-15);
    }

    #[test]
    fn exp_matches_nalgebra_rotation() {
        for w in [
            Vector3::new(0.3, -1.2, 2.0),
            Vector3::new(1e-9, 0.0, 0.0),
            Vector3::new(0.0, 0.0, 3.1),
        ] {
            let ours = exp(&w);
            let theirs = UnitQuaternion::from_scaled_axis(w);
            assert!(ours.angle_to(&theirs) < 1e-12, "{w:?}");
        }
    }

    #[test]
    fn log_is_stable_near_pi() {
        for eps in [0.0, 1e-12, 1e-8, 1e-5] {
            let axis = Vector3::new(1.0, 2.0, -2.0).normalize();
            let w = axis * (std::f64::consts::PI - eps);
            let back = log(&exp(&w));
            assert_relative_eq!(back, w, epsilon = 1e-9);
        }
    }

    #[test]
    fn log_is_stable_near_zero() {
        for theta in [0.0, 1e-15, 1e-9, 1e-4, 5e-3, 2e-2] {
            let w = Vector3::new(0.6, 0.0, -0.8) * theta;
            assert_relative_eq!(log(&exp(&w)), w, epsilon = 1e-15, max_relative = 1e-12);
        }
    }

    #[test]
    fn jacobian_coefficients_are_continuous_at_the_taylor_switch() {
        let below = SMALL_ANGLE * (1.0 - 1e-9);
        let above = SMALL_ANGLE * (1.0 + 1e-9);
        let (b0, c0) = jl_coefficients(below);
        let (b1, c1) = jl_coefficients(above);
        assert_relative_eq!(b0, b1, max_relative = 1e-9);
        assert_relative_eq!(c0, c1, max_relative = 1e-7);
        assert_relative_eq!(
            jl_inverse_coefficient(below),
            jl_inverse_coefficient(above),
            max_relative = 1e-7
        );
    }

    proptest! {
        #[test]
        fn log_exp_round_trip(w in vec3(1.8)) {
            prop_assume!(w.norm() < std::f64::consts::PI - 1e-6);
            let back = log(&exp(&w));
            prop_assert!((back - w).norm() < 1e-12 * (1.0 + w.norm()));
        }

        #[test]
        fn left_jacobian_inverse_is_inverse(w in vec3(1.8)) {
            prop_assume!(w.norm() < 3.0);
            let prod = left_jacobian(&w) * left_jacobian_inverse(&w);
            prop_assert!((prod - Matrix3::identity()).norm() < 1e-10);
        }

        #[test]
        fn left_jacobian_matches_finite_differences(w in vec3(1.5), d in vec3(1.0)) {
            // exp(ω + h δ) ≈ exp(h J_l(ω) δ) · exp(ω)
            let h = 1e-6;
            let lhs = exp(&(w + d * h)) * exp(&w).inverse();
            let numeric = log(&lhs) / h;
            let analytic = left_jacobian(&w) * d;
            prop_assert!((numeric - analytic).norm() < 1e-5 * (1.0 + d.norm()));
        }
    }
}
