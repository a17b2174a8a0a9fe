//! The consistency tests of one candidate CF (refs [10], [16]) as a log-likelihood.
//!
//! For a candidate with constraint rows `r(X)` and Jacobian `J(X)` ([`Constraints`]; row `i`
//! is the unit contact wrench `[n_i; (c_i − p) × n_i]` of its elementary contact, reduced to the
//! object origin `p`), evaluated in the **fixed model's frame**:
//!
//! * **wrench**: the measured wrench `w` (environment on object) should lie in the wrench space
//!   `span Jᵀ`: with torques scaled by `1/L` (`L` the moving object's size, so every coordinate
//!   is in newtons), `λ = J_s G⁺ w_s` (`G = J_sᵀ J_s`, 6×6) is the minimum-norm decomposition
//!   into contact forces and `‖w_s − J_sᵀ λ‖` the part no contact of the candidate explains;
//! * **compression**: each principal contact carries a compressive force (the sum of its rows'
//!   `λ`, edge-edge by magnitude, its normal's sign being arbitrary) of at least
//!   [`ConsistencyConfig::min_contact_force`] — a candidate with a contact too many is told
//!   apart from the CF it contains;
//! * **twist**: the measured twist `t` keeps the contacts: `J t ≈ 0`;
//! * **pose**: the estimated pose is near the candidate's manifold: small residuals `r`.
//!
//! The pose and twist terms are capped ([`ConsistencyConfig::cap`]): with the fixed model off
//! its believed pose, geometry may be millimetres off, and the wrench then decides.

use std::ops::Range;

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use super::measurement::Measurement;
use crate::contact::{Constraints, ContactError, ContactFormation, PcKind};
use crate::model::Polyhedron;
use crate::se3::{Matrix6, Vector6};

/// The noise levels and thresholds of the tests.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConsistencyConfig {
    /// Standard deviation (m) of a contact residual at an active contact (pose estimate and
    /// model error). Default 1.5 mm.
    pub gap_sigma: f64,
    /// Absolute standard deviation (N) of the wrench outside the wrench space (sensor noise,
    /// friction-free model error). Default 1.5 N.
    pub force_sigma: f64,
    /// Relative part of that standard deviation (fraction of `|w_s|`): normals that are off by
    /// a model error leave a residual proportional to the force. Default 0.08.
    pub relative_force_sigma: f64,
    /// The least compressive force (N) a principal contact of the candidate must carry.
    /// Default 3 N.
    pub min_contact_force: f64,
    /// Standard deviation (m/s) of the contact distance rate `J t`. Default 5 mm/s.
    pub twist_sigma: f64,
    /// Largest penalty (in squared standard deviations) of one pose or twist term. Default 16.
    pub cap: f64,
}

impl Default for ConsistencyConfig {
    fn default() -> Self {
        Self {
            gap_sigma: 1.5e-3,
            force_sigma: 1.5,
            relative_force_sigma: 0.08,
            min_contact_force: 3.0,
            twist_sigma: 5e-3,
            cap: 16.0,
        }
    }
}

impl ConsistencyConfig {
    /// Checks that every setting is finite and positive.
    pub fn validate(&self) -> Result<(), &'static str> {
        let ok = |x: f64| x.is_finite() && x > 0.0;
        for (v, name) in [
            (self.gap_sigma, "gap_sigma"),
            (self.force_sigma, "force_sigma"),
            (self.twist_sigma, "twist_sigma"),
            (self.cap, "cap"),
        ] {
            if !ok(v) {
                return Err(name);
            }
        }
        if !(self.relative_force_sigma.is_finite() && self.relative_force_sigma >= 0.0) {
            return Err("relative_force_sigma");
        }
        if !(self.min_contact_force.is_finite() && self.min_contact_force >= 0.0) {
            return Err("min_contact_force");
        }
        Ok(())
    }
}

/// The outcome of the tests for one candidate at one tick.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Consistency {
    /// The log-likelihood (up to a constant shared by all candidates).
    pub log_likelihood: f64,
    /// `‖w_s − J_sᵀ λ‖` (N, torques scaled by `1/L`): the wrench no contact explains.
    pub wrench_residual: f64,
    /// The largest contact residual `|r_i|` (m).
    pub max_gap: f64,
    /// The smallest compressive force (N) on a principal contact (infinite for free space).
    pub min_pc_force: f64,
    /// The largest contact distance rate `|(J t)_i|` (m/s).
    pub max_rate: f64,
}

/// One candidate CF with its constraints and the buffers its tests reuse every tick.
#[derive(Debug, Clone)]
pub struct Candidate {
    formation: ContactFormation,
    label: String,
    constraints: Constraints,
    /// Per PC: its rows, and whether its normal's sign is arbitrary (edge-edge).
    pcs: Vec<(Range<usize>, bool)>,
    residual: DVector<f64>,
    jacobian: DMatrix<f64>,
    lambda: DVector<f64>,
}

impl Candidate {
    /// The candidate `formation` between `moving` and `fixed` (the fixed model in its own
    /// coordinates).
    pub fn new(
        formation: &ContactFormation,
        moving: &Polyhedron,
        fixed: &Polyhedron,
    ) -> Result<Self, ContactError> {
        let constraints = Constraints::new(formation, moving, fixed)?;
        let pcs = formation
            .iter()
            .filter_map(|pc| {
                let rows = constraints.rows_of(pc)?;
                Some((rows, pc.kind() == PcKind::EdgeEdge))
            })
            .collect();
        let k = constraints.len();
        Ok(Self {
            label: formation.label(moving, fixed),
            formation: formation.clone(),
            constraints,
            pcs,
            residual: DVector::zeros(k),
            jacobian: DMatrix::zeros(k, 6),
            lambda: DVector::zeros(k),
        })
    }

    /// The CF.
    pub fn formation(&self) -> &ContactFormation {
        &self.formation
    }

    /// Its label.
    pub fn label(&self) -> &str {
        &self.label
    }

    /// Runs the tests on `m`, whose pose, wrench and twist are **in the fixed model's frame**
    /// (see [`super::Recogniser`] for the change of frame). Allocates nothing.
    pub fn evaluate(
        &mut self,
        m: &Measurement,
        config: &ConsistencyConfig,
    ) -> Result<Consistency, ContactError> {
        let p = nalgebra::Point3::from(m.pose.translation.vector);
        let w = m.wrench.reduced_to(p);
        let t = m.twist.reduced_to(p);
        let inv_l = 1.0 / self.constraints.length();
        let ws = Vector6::new(
            w.force.x,
            w.force.y,
            w.force.z,
            w.torque.x * inv_l,
            w.torque.y * inv_l,
            w.torque.z * inv_l,
        );
        let tv = t.to_vector();
        let sigma_w2 =
            config.force_sigma.powi(2) + (config.relative_force_sigma * ws.norm()).powi(2);
        if self.constraints.is_empty() {
            let r = ws.norm();
            return Ok(Consistency {
                log_likelihood: -0.5 * r * r / sigma_w2,
                wrench_residual: r,
                max_gap: 0.0,
                min_pc_force: f64::INFINITY,
                max_rate: 0.0,
            });
        }
        self.constraints
            .evaluate_into(&m.pose, &mut self.residual, &mut self.jacobian)?;
        let k = self.residual.len();
        // Scale the rotation columns: J_s = J · diag(1, 1, 1, 1/L, 1/L, 1/L).
        for i in 0..k {
            for c in 3..6 {
                self.jacobian[(i, c)] *= inv_l;
            }
        }
        let mut g = Matrix6::zeros();
        for i in 0..k {
            for a in 0..6 {
                for b in 0..6 {
                    g[(a, b)] += self.jacobian[(i, a)] * self.jacobian[(i, b)];
                }
            }
        }
        let eig = SymmetricEigen::new(g);
        let top = eig.eigenvalues.max().max(0.0);
        let mut g_pinv_w = Vector6::zeros();
        for (j, &ev) in eig.eigenvalues.iter().enumerate() {
            if ev > 1e-9 * top && ev > 0.0 {
                let v = eig.eigenvectors.column(j);
                g_pinv_w += v * (v.dot(&ws) / ev);
            }
        }
        // λ = J_s G⁺ w_s; explained = J_sᵀ λ.
        let mut explained = Vector6::zeros();
        let mut gap2 = 0.0;
        let mut rate2 = 0.0;
        let (mut max_gap, mut max_rate) = (0.0_f64, 0.0_f64);
        for i in 0..k {
            let mut l = 0.0;
            let mut rate = 0.0;
            for c in 0..6 {
                l += self.jacobian[(i, c)] * g_pinv_w[c];
                // Unscale the rotation columns for the rate J t.
                let jc = if c < 3 {
                    self.jacobian[(i, c)]
                } else {
                    self.jacobian[(i, c)] / inv_l
                };
                rate += jc * tv[c];
            }
            self.lambda[i] = l;
            for c in 0..6 {
                explained[c] += self.jacobian[(i, c)] * l;
            }
            let r = self.residual[i];
            max_gap = max_gap.max(r.abs());
            max_rate = max_rate.max(rate.abs());
            gap2 += ((r / config.gap_sigma).powi(2)).min(config.cap);
            rate2 += ((rate / config.twist_sigma).powi(2)).min(config.cap);
        }
        let wres = (ws - explained).norm();
        let mut force2 = 0.0;
        let mut min_pc_force = f64::INFINITY;
        for (rows, unsigned) in &self.pcs {
            let mut f: f64 = rows.clone().map(|i| self.lambda[i]).sum();
            if *unsigned {
                f = f.abs();
            }
            min_pc_force = min_pc_force.min(f);
            if f < config.min_contact_force {
                force2 += ((config.min_contact_force - f) / config.force_sigma).powi(2);
            }
        }
        Ok(Consistency {
            log_likelihood: -0.5 * (wres * wres / sigma_w2 + force2 + gap2 + rate2),
            wrench_residual: wres,
            max_gap,
            min_pc_force,
            max_rate,
        })
    }
}
