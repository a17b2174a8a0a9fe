//! [`Recogniser`]: a discrete Bayesian (HMM forward) filter over candidate CFs, with the
//! consistency tests ([`super::consistency`]) as its measurement model.
//!
//! The hidden state is the active CF, one of the candidates. Per tick the belief `b` (kept as
//! log-probabilities) is propagated through the transition matrix `A` and weighted by each
//! candidate's likelihood `L_j`:
//!
//! ```text
//!   log b'_j = log Σ_i exp(log b_i + log A_ij) + log L_j,   then normalised
//! ```
//!
//! `A` comes from the arcs given (the contact state graph's, or the planned path's consecutive
//! CFs), both ways: from CF `i` the filter stays with [`RecognitionConfig::stay`], moves along
//! each arc with an equal share of the rest, and jumps to any other candidate with
//! [`RecognitionConfig::jump`] (so an unplanned change, e.g. a push that breaks a contact, is
//! still followed). The recognised CF is the most probable one.

use nalgebra::Point3;

use super::RecognitionError;
use super::consistency::{Candidate, Consistency, ConsistencyConfig};
use super::measurement::Measurement;
use crate::contact::ContactFormation;
use crate::model::Polyhedron;
use crate::se3::{Frame, Pose, Twist, Wrench};

/// The filter's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecognitionConfig {
    /// The consistency tests' noise levels.
    pub consistency: ConsistencyConfig,
    /// Probability per update of staying in the same CF. Default 0.95.
    pub stay: f64,
    /// Probability per update of a jump to a candidate with no arc from the current one.
    /// Default 1e-4.
    pub jump: f64,
}

impl Default for RecognitionConfig {
    fn default() -> Self {
        Self {
            consistency: ConsistencyConfig::default(),
            stay: 0.95,
            jump: 1e-4,
        }
    }
}

/// The transition matrix `A` of the filter, sparse: from candidate `i` the filter stays with
/// `stay_i`, moves to each neighbour (an arc) with `arc_i`, and to any other candidate with
/// `jump_i` (each row normalised). The prediction `Σ_i b_i A_ij` is then
/// `K − b_j jump_j + b_j stay_j + Σ_{i ∈ N(j)} b_i (arc_i − jump_i)`, `K = Σ_i b_i jump_i`:
/// linear in the candidates and arcs, so a whole contact state graph (hundreds of CFs) is
/// filtered at the control rate.
#[derive(Debug, Clone)]
struct Transitions {
    stay: Vec<f64>,
    arc: Vec<f64>,
    jump: Vec<f64>,
    /// The neighbours of `j` are `neighbours[offsets[j]..offsets[j + 1]]` (no repeats).
    offsets: Vec<usize>,
    neighbours: Vec<usize>,
}

impl Transitions {
    fn new(
        n: usize,
        arcs: &[(usize, usize)],
        config: &RecognitionConfig,
    ) -> Result<Self, RecognitionError> {
        let mut lists: Vec<Vec<usize>> = vec![Vec::new(); n];
        for &(a, b) in arcs {
            if a >= n || b >= n {
                return Err(RecognitionError::BadTransition {
                    from: a,
                    to: b,
                    count: n,
                });
            }
            if a != b {
                lists[a].push(b);
                lists[b].push(a);
            }
        }
        let (mut stay, mut arc, mut jump) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut offsets = Vec::with_capacity(n + 1);
        let mut neighbours = Vec::new();
        offsets.push(0);
        for (i, l) in lists.iter_mut().enumerate() {
            l.sort_unstable();
            l.dedup();
            let degree = l.len();
            let moves = if degree > 0 { 1.0 - config.stay } else { 0.0 };
            let total = config.stay + moves + config.jump * (n - 1 - degree) as f64;
            stay[i] = config.stay / total;
            arc[i] = if degree > 0 {
                moves / degree as f64 / total
            } else {
                0.0
            };
            jump[i] = config.jump / total;
            neighbours.extend_from_slice(l);
            offsets.push(neighbours.len());
        }
        Ok(Self {
            stay,
            arc,
            jump,
            offsets,
            neighbours,
        })
    }

    /// `out_j = log Σ_i exp(log_b_i) A_ij`, with `weights` as scratch. Allocates nothing.
    fn predict(&self, log_b: &[f64], weights: &mut [f64], out: &mut [f64]) {
        let m = log_b.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if !m.is_finite() {
            out.fill(m);
            return;
        }
        let mut k = 0.0;
        for (i, (w, &b)) in weights.iter_mut().zip(log_b).enumerate() {
            *w = (b - m).exp();
            k += *w * self.jump[i];
        }
        for (j, o) in out.iter_mut().enumerate() {
            let mut s = k + weights[j] * (self.stay[j] - self.jump[j]);
            for &i in &self.neighbours[self.offsets[j]..self.offsets[j + 1]] {
                s += weights[i] * (self.arc[i] - self.jump[i]);
            }
            *o = s.max(0.0).ln() + m;
        }
    }

    /// `A_ij` (for the tests).
    #[cfg(test)]
    fn probability(&self, i: usize, j: usize) -> f64 {
        if i == j {
            self.stay[i]
        } else if self.neighbours[self.offsets[j]..self.offsets[j + 1]].contains(&i) {
            self.arc[i]
        } else {
            self.jump[i]
        }
    }
}

/// The filter. See the [module docs](self).
#[derive(Debug, Clone)]
pub struct Recogniser {
    candidates: Vec<Candidate>,
    /// The transition matrix, kept sparse: see [`Transitions`].
    transitions: Transitions,
    belief: Vec<f64>,
    scratch: Vec<f64>,
    /// `exp(log b − max)`, per candidate (reused every update).
    weights: Vec<f64>,
    last: Vec<Consistency>,
    config: RecognitionConfig,
    fixed_inverse: Pose,
    /// The pose gate (m): see [`Recogniser::set_gate`].
    gate: f64,
    recognised: usize,
}

fn log_sum_exp(xs: impl Iterator<Item = f64> + Clone) -> f64 {
    let m = xs.clone().fold(f64::NEG_INFINITY, f64::max);
    if !m.is_finite() {
        return m;
    }
    m + xs.map(|x| (x - m).exp()).sum::<f64>().ln()
}

impl Recogniser {
    /// A filter over `formations` (between `moving` and `fixed`, the fixed model in its own
    /// coordinates), with transitions along `arcs` (candidate index pairs, either way) and the
    /// belief starting on `initial` (uniform when `None`).
    pub fn new(
        formations: &[ContactFormation],
        arcs: &[(usize, usize)],
        moving: &Polyhedron,
        fixed: &Polyhedron,
        initial: Option<usize>,
        config: RecognitionConfig,
    ) -> Result<Self, RecognitionError> {
        let n = formations.len();
        if n == 0 {
            return Err(RecognitionError::NoCandidates);
        }
        config
            .consistency
            .validate()
            .map_err(RecognitionError::BadConfig)?;
        if !(config.stay > 0.0 && config.stay < 1.0) {
            return Err(RecognitionError::BadConfig("stay"));
        }
        if !(config.jump > 0.0 && config.jump < 1.0) {
            return Err(RecognitionError::BadConfig("jump"));
        }
        let candidates = formations
            .iter()
            .enumerate()
            .map(|(index, f)| {
                Candidate::new(f, moving, fixed)
                    .map_err(|source| RecognitionError::Candidate { index, source })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let transitions = Transitions::new(n, arcs, &config)?;
        let belief = match initial {
            Some(i) if i < n => (0..n)
                .map(|j| if j == i { 0.0 } else { f64::NEG_INFINITY })
                .collect(),
            _ => vec![-(n as f64).ln(); n],
        };
        Ok(Self {
            recognised: initial.filter(|&i| i < n).unwrap_or(0),
            candidates,
            transitions,
            belief,
            scratch: vec![0.0; n],
            weights: vec![0.0; n],
            last: vec![Consistency::default(); n],
            config,
            fixed_inverse: Pose::identity(),
            gate: f64::INFINITY,
        })
    }

    /// The number of candidates.
    pub fn len(&self) -> usize {
        self.candidates.len()
    }

    /// Whether there are no candidates (never: [`new`](Self::new) refuses that).
    pub fn is_empty(&self) -> bool {
        self.candidates.is_empty()
    }

    /// Candidate `i`.
    pub fn candidate(&self, i: usize) -> &Candidate {
        &self.candidates[i]
    }

    /// Sets the believed pose `E` of the fixed model in the environment frame (vertices
    /// `q ↦ E·q`; identity = nominal): the tests are evaluated against the model there.
    pub fn set_fixed_pose(&mut self, fixed_pose: &Pose) {
        self.fixed_inverse = fixed_pose.inverse();
    }

    /// Sets the **pose gate** `g` (m): a candidate whose largest contact residual at the
    /// estimated pose (against the fixed model at its believed pose) exceeds `g` is penalised
    /// by `½((max_gap − g)/σ_gap)²` on top of its capped pose term — uncapped, so a CF whose
    /// manifold is far from where the object is cannot win on the wrench alone. Infinite (the
    /// default) while the believed pose may be off by an unknown offset; a few millimetres once
    /// it is a fitted estimate ([`crate::estimation`]). NaN or non-positive: no gate.
    pub fn set_gate(&mut self, gate: f64) {
        self.gate = if gate > 0.0 { gate } else { f64::INFINITY };
    }

    /// The pose gate (m), infinite when there is none.
    pub fn gate(&self) -> f64 {
        self.gate
    }

    /// The most probable candidate after the last update (the initial one before any).
    pub fn recognised(&self) -> usize {
        self.recognised
    }

    /// The probability of candidate `i` after the last update.
    pub fn probability(&self, i: usize) -> f64 {
        self.belief.get(i).map_or(0.0, |b| b.exp())
    }

    /// The tests of candidate `i` at the last update.
    pub fn consistency(&self, i: usize) -> Option<&Consistency> {
        self.last.get(i)
    }

    /// One filter step with the measurement `m` (environment frame); returns the recognised
    /// candidate. Allocates nothing.
    pub fn update(&mut self, m: &Measurement) -> Result<usize, RecognitionError> {
        if !m.is_finite() {
            return Err(RecognitionError::NonFiniteMeasurement);
        }
        // Into the fixed model's frame: X' = E⁻¹ X̂, wrench and twist rotated by E⁻¹ and
        // reduced to the object origin.
        let e = &self.fixed_inverse;
        let origin = Point3::from(m.pose.translation.vector);
        let w = m.wrench.reduced_to(origin);
        let t = m.twist.reduced_to(origin);
        let pose = e * m.pose;
        let p = Point3::from(pose.translation.vector);
        let local = Measurement {
            pose,
            wrench: Wrench::new(
                e.rotation * w.force,
                e.rotation * w.torque,
                Frame::Environment,
                p,
            ),
            twist: Twist::new(
                e.rotation * t.linear,
                e.rotation * t.angular,
                Frame::Environment,
                p,
            ),
        };
        let n = self.candidates.len();
        for (j, c) in self.candidates.iter_mut().enumerate() {
            self.last[j] = c
                .evaluate(&local, &self.config.consistency)
                .unwrap_or(Consistency {
                    // A candidate whose constraints cannot be evaluated here (parallel edges of
                    // an edge-edge contact) is not the active CF.
                    log_likelihood: -1e6,
                    ..Consistency::default()
                });
        }
        self.transitions
            .predict(&self.belief, &mut self.weights, &mut self.scratch);
        let sigma = self.config.consistency.gap_sigma;
        for j in 0..n {
            let c = &self.last[j];
            let over = (c.max_gap - self.gate).max(0.0) / sigma;
            self.scratch[j] += c.log_likelihood - 0.5 * over * over;
        }
        let norm = log_sum_exp(self.scratch.iter().copied());
        let mut best = 0;
        for j in 0..n {
            self.belief[j] = if norm.is_finite() {
                self.scratch[j] - norm
            } else {
                -(n as f64).ln()
            };
            if self.belief[j] > self.belief[best] {
                best = j;
            }
        }
        self.recognised = best;
        Ok(best)
    }
}

#[cfg(test)]
mod transition_tests {
    use super::*;

    /// The sparse prediction is the dense product `Σ_i b_i A_ij`, and every row of `A` sums
    /// to one.
    #[test]
    #[allow(clippy::needless_range_loop)] // `j` indexes `out` and the dense column alike
    fn the_sparse_prediction_is_the_dense_product() {
        let n = 7;
        let arcs = [(0, 1), (1, 2), (2, 3), (1, 3), (3, 1), (5, 6), (4, 4)];
        let t = Transitions::new(n, &arcs, &RecognitionConfig::default()).unwrap();
        for i in 0..n {
            let row: f64 = (0..n).map(|j| t.probability(i, j)).sum();
            assert!((row - 1.0).abs() < 1e-12, "row {i}: {row}");
        }
        assert!(t.probability(1, 3) > 100.0 * t.probability(1, 5));
        let b = [0.5, 0.2, 0.1, 0.05, 0.05, 0.06, 0.04];
        let log_b: Vec<f64> = b.iter().map(|x: &f64| x.ln() - 3.0).collect();
        let (mut w, mut out) = (vec![0.0; n], vec![0.0; n]);
        t.predict(&log_b, &mut w, &mut out);
        for j in 0..n {
            let dense: f64 = (0..n).map(|i| b[i] * t.probability(i, j)).sum();
            assert!(
                ((out[j] + 3.0).exp() - dense).abs() < 1e-12,
                "{j}: {} {dense}",
                (out[j] + 3.0).exp()
            );
        }
        assert!(Transitions::new(3, &[(0, 3)], &RecognitionConfig::default()).is_err());
    }
}
