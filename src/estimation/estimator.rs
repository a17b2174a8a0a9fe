//! [`OffsetEstimator`]: the least-squares fit of the fixed model's pose to contact samples.

use std::sync::Arc;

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
    /// The samples used (after trimming, for a [trimmed](Trim) fit).
    pub samples: usize,
    /// The samples a [trimmed](Trim) fit left out as outliers (0 for a plain fit).
    pub rejected: usize,
}

/// How a trimmed fit ([`OffsetEstimator::estimate_trimmed`], [`OffsetEstimator::refine_trimmed`])
/// rejects outliers: samples whose CF was misrecognised (a face-face contact that was really an
/// edge on the face, say) do not lie on their CF's manifold for any pose of the model, and one
/// such sample in ten pulls a plain least-squares fit millimetres off.
///
/// After a least-squares fit on the samples kept so far, a sample is kept when its residual
/// (the RMS of its rows, m) is at most `max(floor, factor × s, shrink × r_max)`, `s` the robust
/// scale of the kept samples' residuals (1.4826 × their median) and `r_max` the largest of
/// them; then the fit is redone, warm-started, on the samples kept, for at most `rounds` rounds
/// or until the kept set no longer changes. The shrinking threshold (graduated trimming)
/// matters when the outliers share their CF with good samples that alone fix some direction
/// (a misrecognised contact with a wall): the fit pulled by them leaves those good samples off
/// too, so a sample is rejected only when it is well above the worst of the rest, round by
/// round, as the fit comes back to the good samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trim {
    /// Rounds of rejection and refit. Default 8.
    pub rounds: usize,
    /// Threshold in robust scales. Default 3.
    pub factor: f64,
    /// Threshold as a fraction of the largest residual kept. Default 0.5.
    pub shrink: f64,
    /// Least threshold (m): a sample this close to its manifold is never rejected.
    /// Default 0.2 mm.
    pub floor: f64,
}

impl Default for Trim {
    fn default() -> Self {
        Self {
            rounds: 8,
            factor: 3.0,
            shrink: 0.5,
            floor: 2e-4,
        }
    }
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
    /// Shared with the [`subsample`](Self::subsample)s handed to a refit thread.
    constraints: Arc<Vec<Constraints>>,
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
            constraints: Arc::new(constraints),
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
        let added = more
            .iter()
            .enumerate()
            .map(|(k, f)| {
                Constraints::new(f, moving, fixed).map_err(|source| EstimationError::Candidate {
                    index: first + k,
                    source,
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Arc::make_mut(&mut self.constraints).extend(added);
        Ok(())
    }

    /// An estimator with every k-th of the samples (at most about `max_samples`) and the same
    /// CFs (shared, not copied): what a refit on another thread needs, cheap to make on the
    /// control thread.
    pub fn subsample(&self, max_samples: usize) -> Self {
        let stride = self.samples.len().div_ceil(max_samples.max(1)).max(1);
        let samples: Vec<(usize, Pose)> = self.samples.iter().step_by(stride).copied().collect();
        Self {
            constraints: Arc::clone(&self.constraints),
            capacity: samples.len().max(1),
            next: 0,
            samples,
            length: self.length,
        }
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

    /// The samples of a fit: every `stride`-th, those `keep` keeps (all without a mask; the
    /// mask is over the strided samples).
    fn used<'a>(
        &'a self,
        stride: usize,
        keep: Option<&'a [bool]>,
    ) -> impl Iterator<Item = &'a (usize, Pose)> + 'a {
        self.samples
            .iter()
            .step_by(stride.max(1))
            .enumerate()
            .filter(move |(k, _)| keep.is_none_or(|m| m.get(*k).copied().unwrap_or(false)))
            .map(|(_, s)| s)
    }

    /// The stacked residuals at `E(xi)` of the samples used ([`used`](Self::used)), their
    /// squared sum and count; failing rows (parallel edges) are zero.
    fn cost(
        &self,
        xi: &Vector6<f64>,
        stride: usize,
        keep: Option<&[bool]>,
        out: Option<&mut Vec<f64>>,
    ) -> (f64, usize) {
        let inv = pose_of(xi).inverse();
        let mut sum = 0.0;
        let mut n = 0;
        let mut out = out;
        if let Some(o) = out.as_deref_mut() {
            o.clear();
        }
        for (cf, x) in self.used(stride, keep) {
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

    /// Each strided sample's residual (the RMS of its rows, m) at `E(xi)`; a sample whose rows
    /// cannot be evaluated counts as infinitely far.
    fn sample_residuals(&self, xi: &Vector6<f64>, stride: usize) -> Vec<f64> {
        let inv = pose_of(xi).inverse();
        self.samples
            .iter()
            .step_by(stride.max(1))
            .map(|(cf, x)| match self.constraints[*cf].residual(&(inv * x)) {
                Ok(r) if !r.is_empty() => (r.norm_squared() / r.len() as f64).sqrt(),
                Ok(_) => 0.0,
                Err(_) => f64::INFINITY,
            })
            .collect()
    }

    /// Fits `E` by Levenberg–Marquardt from the nominal pose (at most `iterations` steps).
    pub fn estimate(&self, iterations: usize) -> Result<OffsetEstimate, EstimationError> {
        self.fit(Vector6::zeros(), iterations, 1, None)
    }

    /// [`estimate`](Self::estimate) robust to samples of misrecognised CFs: a fit trimmed of
    /// outliers as `trim` says (at most `iterations` steps per round).
    pub fn estimate_trimmed(
        &self,
        iterations: usize,
        trim: &Trim,
    ) -> Result<OffsetEstimate, EstimationError> {
        self.trimmed(Vector6::zeros(), iterations, 1, trim)
    }

    /// [`refine`](Self::refine) trimmed of outliers as `trim` says.
    pub fn refine_trimmed(
        &self,
        from: &Pose,
        iterations: usize,
        max_samples: usize,
        trim: &Trim,
    ) -> Result<OffsetEstimate, EstimationError> {
        let (xi, stride) = self.start_of(from, max_samples)?;
        self.trimmed(xi, iterations, stride, trim)
    }

    /// The trimmed fit: see [`Trim`].
    fn trimmed(
        &self,
        start: Vector6<f64>,
        iterations: usize,
        stride: usize,
        trim: &Trim,
    ) -> Result<OffsetEstimate, EstimationError> {
        let (mut e, mut xi) = self.fit_xi(start, iterations, stride, None)?;
        let total = self.samples.len().div_ceil(stride.max(1));
        let mut keep: Vec<bool> = vec![true; total];
        for _ in 0..trim.rounds {
            let r = self.sample_residuals(&xi, stride);
            let mut kept: Vec<f64> = r
                .iter()
                .zip(&keep)
                .filter(|(v, k)| **k && v.is_finite())
                .map(|(v, _)| *v)
                .collect();
            if kept.is_empty() {
                break;
            }
            kept.sort_unstable_by(f64::total_cmp);
            let scale = 1.4826 * kept[kept.len() / 2];
            let worst = kept[kept.len() - 1];
            let threshold = (trim.factor * scale)
                .max(trim.shrink * worst)
                .max(trim.floor);
            let next: Vec<bool> = r.iter().map(|v| *v <= threshold).collect();
            if next == keep {
                break;
            }
            if !next.iter().any(|k| *k) {
                break;
            }
            keep = next;
            (e, xi) = self.fit_xi(xi, iterations, stride, Some(&keep))?;
        }
        let used = keep.iter().filter(|k| **k).count();
        e.samples = used;
        e.rejected = total - used;
        Ok(e)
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
        let (xi, stride) = self.start_of(from, max_samples)?;
        self.fit(xi, iterations, stride, None)
    }

    /// The parameters of the fixed-model pose `from` and the stride that keeps at most about
    /// `max_samples` samples.
    fn start_of(
        &self,
        from: &Pose,
        max_samples: usize,
    ) -> Result<(Vector6<f64>, usize), EstimationError> {
        let t = from.translation.vector;
        let r = from.rotation.scaled_axis();
        let xi = Vector6::new(t.x, t.y, t.z, r.x, r.y, r.z);
        if !xi.iter().all(|x| x.is_finite()) {
            return Err(EstimationError::NonFinite);
        }
        let stride = self.samples.len().div_ceil(max_samples.max(1)).max(1);
        Ok((xi, stride))
    }

    /// Levenberg–Marquardt from `start` on every `stride`-th sample that `keep` keeps.
    fn fit(
        &self,
        start: Vector6<f64>,
        iterations: usize,
        stride: usize,
        keep: Option<&[bool]>,
    ) -> Result<OffsetEstimate, EstimationError> {
        self.fit_xi(start, iterations, stride, keep).map(|(e, _)| e)
    }

    /// [`fit`](Self::fit), with the parameters reached.
    fn fit_xi(
        &self,
        start: Vector6<f64>,
        iterations: usize,
        stride: usize,
        keep: Option<&[bool]>,
    ) -> Result<(OffsetEstimate, Vector6<f64>), EstimationError> {
        if self.used(stride, keep).next().is_none() {
            return Err(EstimationError::NoSamples);
        }
        let l = self.length;
        // Rotation parameters are scaled by L so both halves are in metres.
        let scale = Vector6::new(1.0, 1.0, 1.0, 1.0 / l, 1.0 / l, 1.0 / l);
        let (nominal, rows) = self.cost(&Vector6::zeros(), stride, keep, None);
        let mut xi = start;
        let mut cost = if start == Vector6::zeros() {
            nominal
        } else {
            self.cost(&xi, stride, keep, None).0
        };
        let mut r0 = Vec::with_capacity(rows);
        let mut rp = Vec::with_capacity(rows);
        let mut rm = Vec::with_capacity(rows);
        let mut lambda = 1e-3;
        let mut observable = 0;
        let h = 1e-6;
        for _ in 0..iterations.max(1) {
            self.cost(&xi, stride, keep, Some(&mut r0));
            // J (rows × 6) by central differences, accumulated into JᵀJ and Jᵀr directly.
            let mut jtj = Matrix6::zeros();
            let mut jtr = Vector6::zeros();
            let mut cols: Vec<Vec<f64>> = Vec::with_capacity(6);
            for c in 0..6 {
                let mut d = Vector6::zeros();
                d[c] = h * scale[c];
                self.cost(&(xi + d), stride, keep, Some(&mut rp));
                self.cost(&(xi - d), stride, keep, Some(&mut rm));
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
                let (c, _) = self.cost(&candidate, stride, keep, None);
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
        let e = OffsetEstimate {
            pose,
            translation: pose.translation.vector,
            rotation_deg: Vector3::new(xi[3], xi[4], xi[5]).map(f64::to_degrees),
            rms_residual: rms(cost),
            rms_residual_nominal: rms(nominal),
            observable,
            samples: self.used(stride, keep).count(),
            rejected: 0,
        };
        Ok((e, xi))
    }
}
