//! The QP solvers of the quasi-static contact model: the Goldfarb–Idnani dual active-set
//! method (frictionless) and projected Gauss–Seidel (with friction), on the rows of the
//! linearised candidate contacts (see the [module docs](super)).

use nalgebra::Vector3;

use crate::geometry::plane_basis;
use crate::se3::{Matrix6, Vector6};

/// `[u; c × u]`: the body wrench of a unit force along `u` at the point `c`, which is also the
/// gradient of a gap (or slip) along `u` at `c` for a body perturbation.
#[inline]
pub(super) fn unit_wrench(c: &Vector3<f64>, u: &Vector3<f64>) -> Vector6 {
    let m = c.cross(u);
    Vector6::new(u.x, u.y, u.z, m.x, m.y, m.z)
}

/// Two unit tangents completing the unit normal `u` to a right-handed orthonormal basis (the
/// kernel's [`plane_basis`]).
#[inline]
pub(super) fn tangents(u: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    plane_basis(u)
}

/// Per-candidate QP data.
#[derive(Debug, Clone, Copy)]
pub(super) struct Row {
    pub(super) candidate: usize,
    /// The force direction of this row in object coordinates: the normal, or a tangent.
    pub(super) direction: Vector3<f64>,
    /// For a friction row, the index of its contact's normal row.
    pub(super) friction_of: Option<usize>,
    /// The constraint `a·δ ≥ b` (or `=` for a friction row).
    pub(super) a: Vector6,
    pub(super) hinv_a: Vector6,
    pub(super) diag: f64,
    pub(super) b: f64,
    /// The same constraint whitened, `c·y ≥ r` with `δ = δ_free + L⁻ᵀ y`, `H = L Lᵀ`.
    pub(super) c: Vector6,
    pub(super) r: f64,
    pub(super) lambda: f64,
}

/// The Goldfarb–Idnani dual active-set method for `min ½|y|²` subject to `c_i·y ≥ r_i` (the
/// whitened QP). It starts at the unconstrained minimum `y = 0` and adds the most violated
/// constraint, dropping active ones whose multiplier would turn negative, so the active
/// normals stay linearly independent (at most six) however redundant the contact set is.
/// Exact up to rounding; stops after `max_steps` steps. Writes the multipliers into the rows
/// and returns `y` and the number of steps.
pub(super) fn active_set(rows: &mut [Row], tol: f64, max_steps: usize) -> (Vector6, usize) {
    let mut y = Vector6::zeros();
    let mut act = [0usize; 6];
    let mut lam = [0.0f64; 6];
    let mut n = 0;
    let mut q = [Vector6::zeros(); 6];
    let mut rr = Matrix6::zeros();
    let mut steps = 0;
    'outer: loop {
        let mut p = usize::MAX;
        let mut worst = -tol;
        for (i, r) in rows.iter().enumerate() {
            let s = r.c.dot(&y) - r.r;
            if s < worst && !act[..n].contains(&i) {
                worst = s;
                p = i;
            }
        }
        if p == usize::MAX {
            break;
        }
        let cp = rows[p].c;
        let mut lp = 0.0;
        loop {
            steps += 1;
            if steps > max_steps {
                break 'outer;
            }
            // Primal direction z (c_p off the active span) and dual direction d (R d = Qᵀ c_p).
            let mut qc = [0.0; 6];
            let mut z = cp;
            for j in 0..n {
                qc[j] = q[j].dot(&cp);
                z -= q[j] * qc[j];
            }
            let mut d = [0.0; 6];
            for j in (0..n).rev() {
                let mut s = qc[j];
                for k in j + 1..n {
                    s -= rr[(j, k)] * d[k];
                }
                d[j] = s / rr[(j, j)];
            }
            let mut t1 = f64::INFINITY;
            let mut block = usize::MAX;
            for j in 0..n {
                if d[j] > 1e-14 {
                    let t = lam[j] / d[j];
                    if t < t1 {
                        t1 = t;
                        block = j;
                    }
                }
            }
            let independent = n < 6 && z.norm() > 1e-9 * cp.norm();
            let t2 = if independent {
                -(cp.dot(&y) - rows[p].r) / z.dot(&cp)
            } else {
                f64::INFINITY
            };
            if !t1.is_finite() && !t2.is_finite() {
                break 'outer; // infeasible: the constraints contradict each other
            }
            let t = t1.min(t2);
            if t2.is_finite() {
                y += z * t;
            }
            for j in 0..n {
                lam[j] -= t * d[j];
            }
            lp += t;
            if t2 <= t1 {
                act[n] = p;
                lam[n] = lp;
                n += 1;
                factor(rows, &act[..n], &mut q, &mut rr);
                continue 'outer;
            }
            for j in block..n - 1 {
                act[j] = act[j + 1];
                lam[j] = lam[j + 1];
            }
            n -= 1;
            factor(rows, &act[..n], &mut q, &mut rr);
        }
    }
    for r in rows.iter_mut() {
        r.lambda = 0.0;
    }
    for j in 0..n {
        rows[act[j]].lambda = lam[j].max(0.0);
    }
    (y, steps)
}

/// Gram–Schmidt `N = Q R` of the active normals (columns `c_i`, `i ∈ act`).
fn factor(rows: &[Row], act: &[usize], q: &mut [Vector6; 6], rr: &mut Matrix6) {
    *rr = Matrix6::zeros();
    for (j, &i) in act.iter().enumerate() {
        let mut v = rows[i].c;
        for k in 0..j {
            // Twice, for orthogonality to rounding (classical Gram–Schmidt with reorthogonalisation).
            let h = q[k].dot(&v);
            v -= q[k] * h;
            rr[(k, j)] = h;
        }
        for k in 0..j {
            let h = q[k].dot(&v);
            v -= q[k] * h;
            rr[(k, j)] += h;
        }
        let norm = v.norm();
        rr[(j, j)] = norm;
        q[j] = if norm > 0.0 { v / norm } else { v };
    }
}

/// Projected Gauss–Seidel on the dual, with the friction rows boxed by `±μ λ_n`: at most
/// `max_sweeps` sweeps, stopping when no sweep changes a constraint value by more than
/// `tolerance` (m). Writes the multipliers into the rows; returns the deflection and the sweeps
/// used.
pub(super) fn gauss_seidel(
    rows: &mut [Row],
    delta_free: &Vector6,
    mu: f64,
    max_sweeps: usize,
    tolerance: f64,
) -> (Vector6, usize) {
    let mut d = *delta_free;
    let mut sweeps = 0;
    for r in rows.iter_mut() {
        r.lambda = 0.0;
    }
    for _ in 0..max_sweeps {
        sweeps += 1;
        let mut change: f64 = 0.0;
        for k in 0..rows.len() {
            let (lo, hi) = match rows[k].friction_of {
                None => (0.0, f64::INFINITY),
                Some(n) => {
                    let bound = mu * rows[n].lambda;
                    (-bound, bound)
                }
            };
            let r = &mut rows[k];
            let residual = r.b - r.a.dot(&d);
            let new = (r.lambda + residual / r.diag).clamp(lo, hi);
            let step = new - r.lambda;
            if step != 0.0 {
                d += r.hinv_a * step;
                r.lambda = new;
                change = change.max((step * r.diag).abs());
            }
        }
        if change <= tolerance {
            break;
        }
    }
    (d, sweeps)
}
