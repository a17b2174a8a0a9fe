//! The left and right Jacobians of SE(3): the derivative of [`exp`](super::exp).
//!
//! With `ξ = [ρ; φ]` (translation first, as everywhere in cfplan),
//! `exp(ξ + δ) ≈ exp(J_l(ξ) δ) · exp(ξ)` and `exp(ξ + δ) ≈ exp(ξ) · exp(J_r(ξ) δ)`,
//! `J_l(ξ) = [[J(φ), Q(ρ, φ)], [0, J(φ)]]` with `J` the SO(3) left Jacobian and `Q` from
//! Barfoot, *State Estimation for Robotics* (2017), eq 7.86; `J_r(ξ) = J_l(−ξ)`.
//! The planner uses them to linearise contact constraints along a twist.

use nalgebra::{Matrix3, Vector3};

use super::so3::{self, hat};
use super::{Matrix6, Vector6};

/// Below this angle (rad) the coefficients of `Q` use their Taylor series.
const SMALL: f64 = 5e-2;

/// The left Jacobian of SE(3): `exp(ξ + δ) ≈ exp(J_l(ξ) δ) · exp(ξ)`.
pub fn left_jacobian(xi: &Vector6) -> Matrix6 {
    let rho = Vector3::new(xi[0], xi[1], xi[2]);
    let phi = Vector3::new(xi[3], xi[4], xi[5]);
    let j = so3::left_jacobian(&phi);
    let q = q_block(&rho, &phi);
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&j);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&q);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(&j);
    m
}

/// The right Jacobian of SE(3): `exp(ξ + δ) ≈ exp(ξ) · exp(J_r(ξ) δ)`; equals `J_l(−ξ)`.
pub fn right_jacobian(xi: &Vector6) -> Matrix6 {
    left_jacobian(&(-xi))
}

/// Barfoot's `Q(ρ, φ)`, the coupling block of the SE(3) left Jacobian.
fn q_block(rho: &Vector3<f64>, phi: &Vector3<f64>) -> Matrix3<f64> {
    let theta = phi.norm();
    let t2 = theta * theta;
    // a = (θ − sin θ)/θ³, b = (1 − θ²/2 − cos θ)/θ⁴, c = (θ − sin θ − θ³/6)/θ⁵
    let (a, b, c) = if theta < SMALL {
        (
            1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0,
            -1.0 / 24.0 + t2 / 720.0 - t2 * t2 / 40320.0,
            -1.0 / 120.0 + t2 / 5040.0 - t2 * t2 / 362880.0,
        )
    } else {
        let (s, co) = theta.sin_cos();
        (
            (theta - s) / (t2 * theta),
            (1.0 - t2 / 2.0 - co) / (t2 * t2),
            (theta - s - t2 * theta / 6.0) / (t2 * t2 * theta),
        )
    };
    let r = hat(rho);
    let p = hat(phi);
    let pr = p * r;
    let rp = r * p;
    let prp = pr * p;
    r * 0.5 + (pr + rp + prp) * a
        - (p * pr + rp * p - prp * 3.0) * b
        - (prp * p + p * prp) * (0.5 * (b - 3.0 * c))
}

#[cfg(test)]
mod tests {
    use super::super::exp_log::tests::twist_coords;
    use super::super::{exp, log};
    use super::*;
    use proptest::prelude::*;

    fn numeric_right_jacobian(xi: &Vector6) -> Matrix6 {
        let h = 1e-6;
        let x = exp(xi);
        let mut m = Matrix6::zeros();
        for i in 0..6 {
            let mut d = Vector6::zeros();
            d[i] = h;
            let plus = log(&(x.inverse() * exp(&(xi + d))));
            let minus = log(&(x.inverse() * exp(&(xi - d))));
            m.set_column(i, &((plus - minus) / (2.0 * h)));
        }
        m
    }

    #[test]
    fn jacobian_at_zero_is_identity() {
        assert!((left_jacobian(&Vector6::zeros()) - Matrix6::identity()).norm() < 1e-15);
    }

    #[test]
    fn small_angle_branch_agrees_with_the_closed_form() {
        let rho = Vector3::new(0.4, -0.3, 0.8);
        let axis = Vector3::new(0.2, 0.9, -0.1).normalize();
        let below = q_block(&rho, &(axis * SMALL * (1.0 - 1e-9)));
        let above = q_block(&rho, &(axis * SMALL * (1.0 + 1e-9)));
        assert!((below - above).norm() < 1e-8, "{below} vs {above}");
    }

    proptest! {
        #[test]
        fn exp_derivative_matches_finite_differences(xi in twist_coords(1.0, 2.5)) {
            let numeric = numeric_right_jacobian(&xi);
            let analytic = right_jacobian(&xi);
            prop_assert!((numeric - analytic).norm() < 1e-6, "{} vs {}", numeric, analytic);
        }

        #[test]
        fn left_and_right_jacobians_are_related_by_the_adjoint(xi in twist_coords(1.0, 2.5)) {
            // J_l(ξ) = Ad_exp(ξ) · J_r(ξ)
            let lhs = left_jacobian(&xi);
            let rhs = super::super::adjoint(&exp(&xi)) * right_jacobian(&xi);
            prop_assert!((lhs - rhs).norm() < 1e-9);
        }
    }
}
