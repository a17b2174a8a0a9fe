//! [`OffsetEstimator`]: the least-squares fit of the fixed model's pose to contact samples.

use nalgebra::{Matrix6, SymmetricEigen, Translation3, UnitQuaternion, Vector3, Vector6};

use crate::contact::{Constraints, ContactError, ContactFormation};
use crate::model::Polyhedron;
use crate::se3::Pose;

/// Why an estimate could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EstimationError {
    /// A CF's features are not in the models.
    #[error("CF {index}: {source}")]
    Candidate {
        /// The CF's index.
        index: usize,
        /// Why its constraints could not be built.
        source: ContactError,
    },
    /// A sample names a CF that does not exist.
    #[error("sample CF {0} is not one of the estimator's CFs")]
    UnknownCf(usize),
    /// No sample with a contact has been added.
    #[error("no contact sample to estimate from")]
    NoSamples,
    /// A sample's pose is not finite.
    #[error("a sample pose is not finite")]
    NonFinite,
}

/// The fitted offset of the fixed model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OffsetEstimate {
    /// `E`: the fixed model's pose in the environment frame.
    pub pose: Pose,
    /// `t_E` (m).
    pub translation: Vector3<f64>,
    /// The rotation vector of `R_E` (degrees), about the fixed model's frame origin.
    pub rotation_deg: Vector3<f64>,
    /// RMS contact residual (m) at the estimate.
    pub rms_residual: f64,
    /// RMS contact residual (m) at the nominal pose (`E = I`).
    pub rms_residual_nominal: f64,
    /// How many of the six offset directions the samples fix (rank of the normal equations).
    pub observable: usize,
    /// The samples used.
    pub samples: usize,
}

/// `E(ξ)`: translation `ξ[0..3]` (m), rotation vector `ξ[3..6]` (rad).
fn pose_of(xi: &Vector6<f64>) -> Pose {
    Pose::from_parts(
        Translation3::new(xi[0], xi[1], xi[2]),
        UnitQuaternion::from_scaled_axis(Vector3::new(xi[3], xi[4], xi[5])),
    )
}

/// Collects contact samples (CF, object pose) and fits the fixed model's pose. The sample
/// buffer is allocated once ([`with_capacity`](Self::with_capacity)); when it is full, new
/// samples replace old ones in a ring.
#[derive(Debug, Clone)]
pub struct OffsetEstimator {
    constraints: Vec<Constraints>,
    samples: Vec<(usize, Pose)>,
    capacity: usize,
    next: usize,
    length: f64,
}

impl OffsetEstimator {
    /// An estimator for samples in the CFs `formations` between `moving` and `fixed` (the
    /// fixed model in its own coordinates), keeping at most `capacity` samples.
    pub fn with_capacity(
        formations: &[ContactFormation],
        moving: &Polyhedron,
        fixed: &Polyhedron,
        capacity: usize,
    ) -> Result<Self, EstimationError> {
        let constraints = formations
            .iter()
            .enumerate()
            .map(|(index, f)| {
                Constraints::new(f, moving, fixed)
                    .map_err(|source| EstimationError::Candidate { index, source })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let length = constraints.first().map_or(1.0, Constraints::length);
        Ok(Self {
            constraints,
            samples: Vec::with_capacity(capacity.max(1)),
            capacity: capacity.max(1),
            next: 0,
            length,
        })
    }

    /// Adds the CFs `more` after the estimator's own (their indices follow on); the samples
    /// are kept.
    pub fn extend(
        &mut self,
        more: &[ContactFormation],
        moving: &Polyhedron,
        fixed: &Polyhedron,
    ) -> Result<(), EstimationError> {
        let first = self.constraints.len();
        for (k, f) in more.iter().enumerate() {
            let c = Constraints::new(f, moving, fixed).map_err(|source| {
                EstimationError::Candidate {
                    index: first + k,
                    source,
                }
            })?;
            self.constraints.push(c);
        }
        Ok(())
    }

    /// The samples held.
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Whether no sample is held.
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// Adds the sample "the object was at `pose` (environment frame) in CF `cf`". Samples in
    /// free space carry no information and are ignored. Allocates nothing once the buffer is
    /// full (or within its capacity).
    pub fn add(&mut self, cf: usize, pose: &Pose) -> Result<(), EstimationError> {
        let c = self
            .constraints
            .get(cf)
            .ok_or(EstimationError::UnknownCf(cf))?;
        if !(pose.translation.vector.iter().all(|x| x.is_finite())
            && pose.rotation.coords.iter().all(|x| x.is_finite()))
        {
            return Err(EstimationError::NonFinite);
        }
        if c.is_empty() {
            return Ok(());
        }
        if self.samples.len() < self.capacity {
            self.samples.push((cf, *pose));
        } else {
            self.samples[self.next] = (cf, *pose);
            self.next = (self.next + 1) % self.capacity;
        }
        Ok(())
    }

    /// The stacked residuals at `E(xi)` of every `stride`-th sample, their squared sum and
    /// count; failing rows (parallel edges) are skipped.
    fn cost(&self, xi: &Vector6<f64>, stride: usize, out: Option<&mut Vec<f64>>) -> (f64, usize) {
        let inv = pose_of(xi).inverse();
        let mut sum = 0.0;
        let mut n = 0;
        let mut out = out;
        if let Some(o) = out.as_deref_mut() {
            o.clear();
        }
        for (cf, x) in self.samples.iter().step_by(stride.max(1)) {
            let local = inv * x;
            match self.constraints[*cf].residual(&local) {
                Ok(r) => {
                    for v in r.iter() {
                        sum += v * v;
                        n += 1;
                        if let Some(o) = out.as_deref_mut() {
                            o.push(*v);
                        }
                    }
                }
                Err(_) => {
                    // Keep the row count stable for the Jacobian: a zero row.
                    for _ in 0..self.constraints[*cf].len() {
                        n += 1;
                        if let Some(o) = out.as_deref_mut() {
                            o.push(0.0);
                        }
                    }
                }
            }
        }
        (sum, n)
    }

    /// Fits `E` by Levenberg–Marquardt from the nominal pose (at most `iterations` steps).
    pub fn estimate(&self, iterations: usize) -> Result<OffsetEstimate, EstimationError> {
        self.fit(Vector6::zeros(), iterations, 1)
    }

    /// [`estimate`](Self::estimate) warm-started from the fixed-model pose `from` (a previous
    /// estimate, environment frame) and on at most about `max_samples` of the samples (every
    /// k-th): the cheap refit a running estimate needs. Its
    /// [`rms_residual_nominal`](OffsetEstimate::rms_residual_nominal) is still the nominal
    /// model's, on the same samples.
    pub fn refine(
        &self,
        from: &Pose,
        iterations: usize,
        max_samples: usize,
    ) -> Result<OffsetEstimate, EstimationError> {
        let t = from.translation.vector;
        let r = from.rotation.scaled_axis();
        let xi = Vector6::new(t.x, t.y, t.z, r.x, r.y, r.z);
        if !xi.iter().all(|x| x.is_finite()) {
            return Err(EstimationError::NonFinite);
        }
        let stride = self.samples.len().div_ceil(max_samples.max(1)).max(1);
        self.fit(xi, iterations, stride)
    }

    /// Levenberg–Marquardt from `start` on every `stride`-th sample.
    fn fit(
        &self,
        start: Vector6<f64>,
        iterations: usize,
        stride: usize,
    ) -> Result<OffsetEstimate, EstimationError> {
        if self.samples.is_empty() {
            return Err(EstimationError::NoSamples);
        }
        let l = self.length;
        // Rotation parameters are scaled by L so both halves are in metres.
        let scale = Vector6::new(1.0, 1.0, 1.0, 1.0 / l, 1.0 / l, 1.0 / l);
        let (nominal, rows) = self.cost(&Vector6::zeros(), stride, None);
        let mut xi = start;
        let mut cost = if start == Vector6::zeros() {
            nominal
        } else {
            self.cost(&xi, stride, None).0
        };
        let mut r0 = Vec::with_capacity(rows);
        let mut rp = Vec::with_capacity(rows);
        let mut rm = Vec::with_capacity(rows);
        let mut lambda = 1e-3;
        let mut observable = 0;
        let h = 1e-6;
        for _ in 0..iterations.max(1) {
            self.cost(&xi, stride, Some(&mut r0));
            // J (rows × 6) by central differences, accumulated into JᵀJ and Jᵀr directly.
            let mut jtj = Matrix6::zeros();
            let mut jtr = Vector6::zeros();
            let mut cols: Vec<Vec<f64>> = Vec::with_capacity(6);
            for c in 0..6 {
                let mut d = Vector6::zeros();
                d[c] = h * scale[c];
                self.cost(&(xi + d), stride, Some(&mut rp));
                self.cost(&(xi - d), stride, Some(&mut rm));
                cols.push(
                    rp.iter()
                        .zip(&rm)
                        .map(|(a, b)| (a - b) / (2.0 * h))
                        .collect(),
                );
            }
            for a in 0..6 {
                for b in a..6 {
                    let v: f64 = cols[a].iter().zip(&cols[b]).map(|(x, y)| x * y).sum();
                    jtj[(a, b)] = v;
                    jtj[(b, a)] = v;
                }
                jtr[a] = cols[a].iter().zip(&r0).map(|(x, y)| x * y).sum();
            }
            let eig = SymmetricEigen::new(jtj);
            let top = eig.eigenvalues.max().max(1e-300);
            observable = eig.eigenvalues.iter().filter(|&&e| e > 1e-8 * top).count();
            let mut improved = false;
            for _ in 0..10 {
                let damped = jtj + Matrix6::identity() * (lambda * top);
                let Some(step) = damped.cholesky().map(|c| c.solve(&(-jtr))) else {
                    lambda *= 10.0;
                    continue;
                };
                // Parameters are in scaled units: ξ = ξ_s ∘ scale.
                let candidate = xi + step.component_mul(&scale);
                let (c, _) = self.cost(&candidate, stride, None);
                if c < cost {
                    xi = candidate;
                    let gain = cost - c;
                    cost = c;
                    lambda = (lambda * 0.3).max(1e-12);
                    improved = gain > 1e-18 * rows as f64;
                    break;
                }
                lambda *= 10.0;
            }
            if !improved {
                break;
            }
        }
        let pose = pose_of(&xi);
        let rms = |s: f64| (s / rows.max(1) as f64).sqrt();
        Ok(OffsetEstimate {
            pose,
            translation: pose.translation.vector,
            rotation_deg: Vector3::new(xi[3], xi[4], xi[5]).map(f64::to_degrees),
            rms_residual: rms(cost),
            rms_residual_nominal: rms(nominal),
            observable,
            samples: self.samples.len().div_ceil(stride.max(1)),
        })
    }
}
