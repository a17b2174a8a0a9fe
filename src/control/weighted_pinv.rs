//! Weighted pseudo-inverses (paper eqs 35, 37) and the basis-independent operators built from
//! them.
//!
//! # Why weighted
//!
//! A twist space `T = span(t_1 … t_k)` has no natural "orthogonal projection": twists mix m/s and
//! rad/s, so the Euclidean norm of their coordinates depends on units and on the reference point.
//! The paper (§5.1, §6.3.2) projects with a *physical* norm instead: the kinetic energy
//! `½ tᵀ M_c t` of an inertia `M_c` for twists, the potential energy `½ wᵀ C_c w` of a compliance
//! `C_c` for wrenches. The coordinates `u` of the best approximation `T u ≈ t` in that norm are
//!
//! ```text
//! u = T^{†M} t,   T^{†M} = (Tᵀ M T)⁻¹ Tᵀ M                                    (35, 37)
//! ```
//!
//! # How it is computed
//!
//! With `S = M^{1/2}` (the symmetric square root, `M = S S`), `Tᵀ M T = (S T)ᵀ (S T)`, so
//! `T^{†M} = (S T)⁺ S` with `⁺` the Moore–Penrose pseudo-inverse. That is computed through the
//! SVD of the 6×6 matrix `S T` (as the paper says, §5.1; the singular vectors come from the
//! symmetric eigenproblem of `(S T)(S T)ᵀ`, see [`crate::linalg`]), with a relative rank
//! threshold [`RANK_TOLERANCE`]. Bases are held in fixed-size [`Matrix6`]s whose unused columns are zero;
//! the zero columns get zero rows in the pseudo-inverse, so the result has the same layout and no
//! heap allocation happens anywhere in this module.
//!
//! # What the controller actually needs
//!
//! The coordinates `u` depend on the basis chosen for `T`; the twist `T u` does not (§6.3.2). The
//! controller therefore only uses the 6×6 operators
//!
//! * `P_T = T T^{†M_c} = T (Tᵀ M_c T)⁻¹ Tᵀ M_c`, the `M_c`-orthogonal projector onto `span(T)`
//!   (eqs 31, 32, 38: `t_c^t = P_T (t_d + K_X t_Δ)`);
//! * `P_W = W W^{†C_c}`, the `C_c`-orthogonal projector onto `span(W)` (the part of a wrench error
//!   the wrench loop acts on, reported as telemetry);
//! * `Q_W = C_c W W^{†C_c} = C_c W (Wᵀ C_c W)⁻¹ Wᵀ C_c`, which maps a wrench error to the twist
//!   that changes the wrench by that error through the compliance (eqs 36, 39:
//!   `t_c^w = −K_w Q_W (w_d − w_m)`, sign discussed in [the module docs](super)).
//!
//! They are computed once per change of the subspaces ([`SubspaceOperators::new`]) and cached by
//! the controller. Because they come from the pseudo-inverse of `S T`, they stay correct
//! projectors even when a basis has redundant columns (`S T (S T)⁺` is the orthogonal projector
//! onto the range of `S T` whatever its rank); [`SubspaceOperators`] reports the ranks so that a
//! caller can reject a basis whose rank disagrees with its declared dimension.

use nalgebra::SymmetricEigen;

use crate::se3::Matrix6;

/// Relative threshold below which a singular value is treated as zero: `σ_i ≤ RANK_TOLERANCE ·
/// σ_max`.
pub const RANK_TOLERANCE: f64 = crate::linalg::MIN_RELATIVE_TOLERANCE;

/// The symmetric positive definite square root `S` with `S S = m`, or `None` when `m` has a
/// non-positive or non-finite eigenvalue. `m` is assumed symmetric (only its lower triangle is
/// read).
pub fn spd_sqrt(m: &Matrix6) -> Option<Matrix6> {
    if !m.iter().all(|x| x.is_finite()) {
        return None;
    }
    let eig = SymmetricEigen::new(*m);
    if eig.eigenvalues.iter().any(|&l| l.is_nan() || l <= 0.0) {
        return None;
    }
    let sqrt = eig.eigenvalues.map(f64::sqrt);
    Some(eig.eigenvectors * Matrix6::from_diagonal(&sqrt) * eig.eigenvectors.transpose())
}

/// The Moore–Penrose pseudo-inverse of `a` through its SVD, with singular values at or below
/// `RANK_TOLERANCE · σ_max` dropped, and the numerical rank. The singular vectors come from
/// [`crate::linalg::pseudo_inverse_with_rank`] (not nalgebra's SVD, which fails on exactly the
/// rank-deficient matrices a padded basis gives).
pub fn pseudo_inverse(a: &Matrix6) -> (Matrix6, usize) {
    crate::linalg::pseudo_inverse_with_rank(a, RANK_TOLERANCE)
}

/// A weighted pseudo-inverse `B^{†M} = (Bᵀ M B)⁻¹ Bᵀ M` of a basis `B` whose first `dim`
/// columns are valid, computed as `(S B)⁺ S` with `S = M^{1/2}` (eqs 35, 37).
///
/// Rows `dim..6` of [`Self::pinv`] are zero. Columns of `basis` at or beyond `dim` are ignored
/// (treated as zero).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeightedPinv {
    /// `B^{†M}` (6×6, rows beyond `dim` zero).
    pub pinv: Matrix6,
    /// The numerical rank of `S B` (equals `dim` for a proper basis).
    pub rank: usize,
}

impl WeightedPinv {
    /// `B^{†M}` for `basis` (first `dim` columns) with the weight's square root `weight_sqrt`
    /// ([`spd_sqrt`] of `M`).
    ///
    /// A well-conditioned basis (the normal case) takes a Cholesky fast path on the normal
    /// equations ([`Self::by_normal_equations`]); only a basis that might be rank deficient pays
    /// for the eigen-decomposition. Both give the same operator up to rounding.
    pub fn new(basis: &Matrix6, dim: usize, weight_sqrt: &Matrix6) -> Self {
        let sb = weight_sqrt * masked(basis, dim);
        if let Some(pinv) = Self::by_normal_equations(&sb, dim, weight_sqrt) {
            return Self { pinv, rank: dim };
        }
        let (sb_pinv, rank) = pseudo_inverse(&sb);
        Self {
            pinv: sb_pinv * weight_sqrt,
            rank,
        }
    }

    /// `B^{†M} = G⁻¹ (S B)ᵀ S` with the Gram matrix `G = (S B)ᵀ (S B)` of the first
    /// `dim` columns of `sb = S B`, by Cholesky — or `None` when the columns might not be
    /// independent to the rank threshold, i.e. unless this basis certainly has rank `dim` in
    /// [`pseudo_inverse`]'s sense (`σ_min > RANK_TOLERANCE · σ_max`).
    ///
    /// The certificate needs no eigenvalues: every eigenvalue of `G` is at most `λ_max ≤ tr G`,
    /// so `λ_min ≥ det G / λ_max^{dim−1}` and `λ_min / λ_max ≥ det G / (tr G)^dim`. The fast path
    /// is taken when that bound exceeds `RANK_TOLERANCE²` by a factor of 10⁴ (so rounding in
    /// `G` cannot flip the decision); `det G` is the product of the squared Cholesky pivots.
    /// Fixed-size and allocation-free, like the rest of the module.
    fn by_normal_equations(sb: &Matrix6, dim: usize, weight_sqrt: &Matrix6) -> Option<Matrix6> {
        if dim == 0 {
            return Some(Matrix6::zeros());
        }
        // G padded with the identity beyond `dim`, so one 6×6 factorisation serves every dim.
        let mut g = sb.transpose() * sb;
        for j in dim..6 {
            g.row_mut(j).fill(0.0);
            g.column_mut(j).fill(0.0);
            g[(j, j)] = 1.0;
        }
        let trace: f64 = (0..dim).map(|j| g[(j, j)]).sum();
        if !(trace.is_finite() && trace > 0.0) {
            return None;
        }
        let chol = g.cholesky()?;
        let l = chol.l_dirty();
        let det_over_trace_pow: f64 = (0..dim).map(|j| l[(j, j)] * l[(j, j)] / trace).product();
        if det_over_trace_pow.is_nan()
            || det_over_trace_pow <= 1e4 * RANK_TOLERANCE * RANK_TOLERANCE
        {
            return None;
        }
        // Rows of (S B)ᵀ beyond `dim` are zero, so those rows of the solution are zero too.
        Some(chol.solve(&(sb.transpose() * weight_sqrt)))
    }
}

/// The first `dim` columns of `basis`, the others set to zero.
pub(crate) fn masked(basis: &Matrix6, dim: usize) -> Matrix6 {
    let mut b = *basis;
    for j in dim.min(6)..6 {
        b.column_mut(j).fill(0.0);
    }
    b
}

/// The controller's weights with the square roots the pseudo-inverses need, computed once per
/// set of gains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weights {
    /// `M_c` (twist norm, eq 35).
    pub inertia: Matrix6,
    /// `M_c^{1/2}`.
    pub inertia_sqrt: Matrix6,
    /// `C_c = K_c⁻¹` (wrench norm, eq 37; the compliance of eq 39).
    pub compliance: Matrix6,
    /// `C_c^{1/2}`.
    pub compliance_sqrt: Matrix6,
}

impl Weights {
    /// The weights from `M_c` and `C_c`; `None` unless both are SPD.
    pub fn new(inertia: &Matrix6, compliance: &Matrix6) -> Option<Self> {
        Some(Self {
            inertia: *inertia,
            inertia_sqrt: spd_sqrt(inertia)?,
            compliance: *compliance,
            compliance_sqrt: spd_sqrt(compliance)?,
        })
    }
}

/// The basis-independent 6×6 operators of one pair of subspaces `W`, `T` under the weights
/// `M_c`, `C_c` (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SubspaceOperators {
    /// `T^{†M_c}` (eq 35): twist → coordinates in the given `T` basis.
    pub twist_pinv: Matrix6,
    /// `P_T = T T^{†M_c}`: the `M_c`-orthogonal projector onto `span(T)`.
    pub twist_projector: Matrix6,
    /// `W^{†C_c}` (eq 37): wrench → coordinates in the given `W` basis.
    pub wrench_pinv: Matrix6,
    /// `P_W = W W^{†C_c}`: the `C_c`-orthogonal projector onto `span(W)`.
    pub wrench_projector: Matrix6,
    /// `Q_W = C_c W W^{†C_c}`: wrench error → twist that changes the wrench by it through the
    /// compliance.
    pub wrench_to_twist: Matrix6,
    /// Numerical rank of the `T` basis.
    pub rank_twist: usize,
    /// Numerical rank of the `W` basis.
    pub rank_wrench: usize,
}

impl SubspaceOperators {
    /// The operators for the wrench basis `w` (first `dim_wrench` columns) and the twist basis
    /// `t` (first `6 − dim_wrench` columns).
    pub fn new(w: &Matrix6, t: &Matrix6, dim_wrench: usize, weights: &Weights) -> Self {
        let dim_wrench = dim_wrench.min(6);
        let dim_twist = 6 - dim_wrench;
        let wm = masked(w, dim_wrench);
        let tm = masked(t, dim_twist);
        let tp = WeightedPinv::new(&tm, dim_twist, &weights.inertia_sqrt);
        let wp = WeightedPinv::new(&wm, dim_wrench, &weights.compliance_sqrt);
        let wrench_projector = wm * wp.pinv;
        Self {
            twist_pinv: tp.pinv,
            twist_projector: tm * tp.pinv,
            wrench_pinv: wp.pinv,
            wrench_projector,
            wrench_to_twist: weights.compliance * wrench_projector,
            rank_twist: tp.rank,
            rank_wrench: wp.rank,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::se3::Vector6;

    fn some_matrix(seed: u64) -> Matrix6 {
        // A deterministic, well-spread matrix (no RNG needed here).
        Matrix6::from_fn(|i, j| {
            let x = (seed as f64 + 1.0) * (i as f64 * 1.7 + j as f64 * 0.61 + 0.3);
            x.sin() + if i == j { 2.0 } else { 0.0 }
        })
    }

    #[test]
    fn spd_sqrt_squares_back() {
        let a = some_matrix(3);
        let m = a * a.transpose() + Matrix6::identity();
        let s = spd_sqrt(&m).unwrap();
        assert!((s * s - m).amax() < 1e-10 * m.amax());
        assert!((s - s.transpose()).amax() < 1e-12);
        assert!(spd_sqrt(&-m).is_none());
    }

    #[test]
    fn weighted_pinv_matches_the_normal_equations() {
        let a = some_matrix(1);
        let m = a * a.transpose() + Matrix6::identity() * 0.5;
        let s = spd_sqrt(&m).unwrap();
        let b = masked(&some_matrix(2), 3);
        let wp = WeightedPinv::new(&b, 3, &s);
        assert_eq!(wp.rank, 3);
        let b3 = b.fixed_columns::<3>(0).into_owned();
        let normal = (b3.transpose() * m * b3).try_inverse().unwrap() * b3.transpose() * m;
        let got = wp.pinv.fixed_rows::<3>(0).into_owned();
        assert!((got - normal).amax() < 1e-10 * normal.amax());
        assert_eq!(wp.pinv.fixed_rows::<3>(3).amax(), 0.0);
        // B^{†M} B = I on the valid columns.
        let id = wp.pinv * b;
        assert!(
            (id.fixed_view::<3, 3>(0, 0).into_owned() - nalgebra::Matrix3::identity()).amax()
                < 1e-10
        );
    }

    #[test]
    fn the_cholesky_fast_path_agrees_with_the_eigen_path() {
        let a = some_matrix(11);
        let m = a * a.transpose() + Matrix6::identity() * 0.3;
        let s = spd_sqrt(&m).unwrap();
        for dim in 0..=6 {
            for seed in 20..24 {
                let sb = s * masked(&some_matrix(seed), dim);
                let fast = WeightedPinv::by_normal_equations(&sb, dim, &s)
                    .unwrap_or_else(|| panic!("dim {dim}, seed {seed}: no fast path"));
                let (slow, rank) = pseudo_inverse(&sb);
                assert_eq!(rank, dim);
                let slow = slow * s;
                assert!(
                    (fast - slow).amax() <= 1e-9 * slow.amax().max(1.0),
                    "dim {dim}, seed {seed}: {:.3e}",
                    (fast - slow).amax()
                );
            }
        }
        // A rank-deficient basis is left to the eigen path.
        let mut t = masked(&some_matrix(7), 3);
        let c0 = t.column(0).into_owned();
        t.set_column(2, &(c0 * 2.0 + t.column(1) * 1e-9));
        assert!(WeightedPinv::by_normal_equations(&(s * t), 3, &s).is_none());
    }

    #[test]
    fn projector_is_idempotent_and_m_orthogonal() {
        let a = some_matrix(5);
        let m = a * a.transpose() + Matrix6::identity();
        let weights = Weights::new(&m, &m).unwrap();
        let t = masked(&some_matrix(6), 4);
        let ops = SubspaceOperators::new(&Matrix6::zeros(), &t, 2, &weights);
        let p = ops.twist_projector;
        assert!((p * p - p).amax() < 1e-9);
        // M-orthogonal: M P is symmetric.
        let mp = m * p;
        assert!((mp - mp.transpose()).amax() < 1e-9 * mp.amax());
        // The redundant zero-dim W gives zero operators.
        assert_eq!(ops.rank_wrench, 0);
        assert_eq!(ops.wrench_to_twist, Matrix6::zeros());
        let v = Vector6::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0);
        assert_eq!(ops.wrench_projector * v, Vector6::zeros());
    }

    #[test]
    fn redundant_columns_keep_the_projector_and_lower_the_rank() {
        let weights = Weights::new(&Matrix6::identity(), &Matrix6::identity()).unwrap();
        let mut t = masked(&some_matrix(7), 3);
        let good = SubspaceOperators::new(&Matrix6::zeros(), &t, 3, &weights);
        let c0 = t.column(0).into_owned();
        t.set_column(2, &(c0 * 2.0));
        let bad = SubspaceOperators::new(&Matrix6::zeros(), &t, 3, &weights);
        assert_eq!(good.rank_twist, 3);
        assert_eq!(bad.rank_twist, 2);
        let p = bad.twist_projector;
        assert!((p * p - p).amax() < 1e-9);
    }
}
