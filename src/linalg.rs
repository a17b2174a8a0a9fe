//! Small dense linear algebra on 6×6 matrices that the pipeline needs and nalgebra does not
//! give reliably.
//!
//! nalgebra's `SVD` can return factors that do not recompose the input when a singular value
//! is (close to) zero — dimforge/nalgebra issues #1072 and #1172; we hit it on the unit-wrench
//! matrix of a single face-face contact, which is rank deficient by construction. Rank
//! deficiency is the normal case here (that is what separates `W` from `T`), so the singular
//! vectors are taken from the symmetric eigenproblem of the Gram matrix `A Aᵀ` instead: its
//! eigenvectors are `A`'s left singular vectors and its eigenvalues their squared singular
//! values. Squaring costs precision only below `√ε_machine · s_1 ≈ 10⁻⁸ s_1`, far under the
//! thresholds used on top (10⁻⁶ relative).

use crate::se3::{Matrix6, Vector6};

/// The smallest relative singular value threshold that is meaningful through the Gram matrix.
pub const MIN_RELATIVE_TOLERANCE: f64 = 1e-7;

/// The left singular vectors and singular values of the 6×p matrix whose Gram matrix
/// `A Aᵀ` is `gram`, sorted by decreasing singular value.
///
/// Column `j` of the returned matrix is the `j`-th left singular vector; the vector holds the
/// singular values `s_1 ≥ … ≥ s_6 ≥ 0`. Allocation-free.
pub fn left_singular_vectors(gram: &Matrix6) -> (Matrix6, Vector6) {
    let eig = gram.symmetric_eigen();
    let mut order = [0usize, 1, 2, 3, 4, 5];
    order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    let mut u = Matrix6::zeros();
    let mut s = Vector6::zeros();
    for (j, &k) in order.iter().enumerate() {
        u.set_column(j, &eig.eigenvectors.column(k));
        s[j] = eig.eigenvalues[k].max(0.0).sqrt();
    }
    (u, s)
}

/// The pseudo-inverse of `a` with singular values at or below `rel_tol · s_1` treated as zero,
/// through [`left_singular_vectors`] of `a aᵀ`: `a⁺ = aᵀ U S⁻² Uᵀ` restricted to the kept
/// directions. Tolerances below [`MIN_RELATIVE_TOLERANCE`] are raised to it (smaller singular
/// values are lost in the rounding of the Gram matrix). Allocation-free.
pub fn pseudo_inverse(a: &Matrix6, rel_tol: f64) -> Matrix6 {
    pseudo_inverse_with_rank(a, rel_tol).0
}

/// [`pseudo_inverse`] and the numerical rank (the number of singular values kept).
pub fn pseudo_inverse_with_rank(a: &Matrix6, rel_tol: f64) -> (Matrix6, usize) {
    let (u, s) = left_singular_vectors(&(a * a.transpose()));
    let cut = rel_tol.max(MIN_RELATIVE_TOLERANCE) * s[0];
    let mut inner = Matrix6::zeros();
    let mut rank = 0;
    for j in 0..6 {
        if s[j] > cut && s[j] > 0.0 {
            let uj = u.column(j);
            inner += uj * uj.transpose() / (s[j] * s[j]);
            rank += 1;
        }
    }
    (a.transpose() * inner, rank)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The normalised unit-wrench matrix of one face-face contact (4 coplanar ECs, rank 3) on
    /// which nalgebra's SVD fails to recompose (error ≈ 0.25).
    fn face_face_matrix() -> Matrix6 {
        let l = 1.0 / 0.14;
        let n = nalgebra::Vector3::new(0.0, -0.4978, 0.8673).normalize();
        let mut m = Matrix6::zeros();
        for (k, (x, y)) in [
            (-0.125, -0.125),
            (0.125, -0.125),
            (0.125, 0.125),
            (-0.125, 0.125),
        ]
        .iter()
        .enumerate()
        {
            let c = nalgebra::Vector3::new(*x, y * 0.8673, -0.125 - y * 0.4978);
            let tau = c.cross(&n) * l;
            m.set_column(k, &Vector6::new(n.x, n.y, n.z, tau.x, tau.y, tau.z));
        }
        m
    }

    #[test]
    fn singular_vectors_of_a_rank_deficient_matrix() {
        let a = face_face_matrix();
        let (u, s) = left_singular_vectors(&(a * a.transpose()));
        assert!((u.transpose() * u - Matrix6::identity()).norm() < 1e-12);
        assert!(s[2] > 1e-3 * s[0] && s[3] < 1e-7 * s[0], "{s}");
        // U S Uᵀ spans the columns: projecting a onto the first three vectors keeps it.
        let u3 = u.fixed_columns::<3>(0);
        let proj = u3 * u3.transpose() * a;
        assert!((proj - a).norm() < 1e-9);
    }

    #[test]
    fn pseudo_inverse_satisfies_the_penrose_conditions() {
        let a = face_face_matrix();
        let p = pseudo_inverse(&a, 1e-9);
        assert!((a * p * a - a).norm() < 1e-9);
        assert!((p * a * p - p).norm() < 1e-9 * p.norm());
        assert!(((a * p).transpose() - a * p).norm() < 1e-9);
        assert!(((p * a).transpose() - p * a).norm() < 1e-9);
    }
}
