//! The simulated 6-axis wrench sensor and the measured twist: first-order low-pass plus optional
//! seeded Gaussian noise (paper §7.1: "30 Hz low-pass filtering of measured wrench and twist").
//!
//! # The filter
//!
//! A first-order low-pass `τ ẏ = x − y` with `τ = 1/(2π f_c)`, discretised *exactly* for a
//! piecewise-constant input over a tick of length `Δt`:
//!
//! ```text
//!   y ← y + α (x − y),   α = 1 − exp(−2π f_c Δt)
//! ```
//!
//! so the step response reaches `1 − e⁻¹ ≈ 63 %` after `τ` (5.3 ms at 30 Hz) whatever the tick
//! rate. The state starts at zero (a tared sensor at rest). Each 6-vector is filtered as a
//! wrench or twist **reduced to the current object origin**: the previous filtered value is
//! first moved to the new reference point, so the filter never mixes reference points.
//!
//! # Noise
//!
//! Optional zero-mean Gaussian noise, independent per axis, is added to the *filtered* output
//! (so the output's standard deviation is exactly the configured one). It comes from a
//! [`ChaCha8Rng`] seeded from [`SensorConfig::seed`]: two sensors with the same seed and the
//! same inputs produce bit-identical outputs.
//!
//! # Sign
//!
//! [`WrenchSensor`] reports the wrench **the environment exerts on the object** (DESIGN.md §12),
//! in the environment frame at the object origin, the convention every contact wrench in cfplan
//! follows (a controller reads it as its measured `w_m`). Physically the sensor
//! sits between flange and mount and feels the spring; at quasi-static equilibrium the spring
//! holds the contact wrench, so the reading is `−(mount wrench on the object)`.

use nalgebra::Point3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::se3::{Frame, Pose, Twist, Vector6, Wrench, log};

/// The sensor's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorConfig {
    /// Cut-off frequency `f_c` (Hz) of the low-pass on both the wrench and the twist.
    pub cutoff_hz: f64,
    /// Standard deviation of the noise on each force axis (N).
    pub force_noise: f64,
    /// Standard deviation of the noise on each torque axis (N·m).
    pub torque_noise: f64,
    /// Standard deviation of the noise on each linear velocity axis (m/s).
    pub linear_noise: f64,
    /// Standard deviation of the noise on each angular velocity axis (rad/s).
    pub angular_noise: f64,
    /// Seed of the noise generator.
    pub seed: u64,
}

impl Default for SensorConfig {
    /// 30 Hz, no noise, seed 0.
    fn default() -> Self {
        Self {
            cutoff_hz: 30.0,
            force_noise: 0.0,
            torque_noise: 0.0,
            linear_noise: 0.0,
            angular_noise: 0.0,
            seed: 0,
        }
    }
}

/// `α = 1 − exp(−2π f_c Δt)`: the exact blending factor of a first-order low-pass of cut-off
/// `cutoff_hz` for a tick of `dt` seconds (1 for an infinite or non-positive cut-off, i.e. no
/// filtering; 0 for `dt = 0`).
pub fn low_pass_alpha(cutoff_hz: f64, dt: f64) -> f64 {
    if !(cutoff_hz.is_finite() && cutoff_hz > 0.0) {
        return 1.0;
    }
    if !(dt.is_finite() && dt > 0.0) {
        return 0.0;
    }
    1.0 - (-2.0 * std::f64::consts::PI * cutoff_hz * dt).exp()
}

/// One standard normal sample by Box–Muller from two uniforms.
fn standard_normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>(); // (0, 1]
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// The simulated wrench sensor plus the differentiated-pose twist measurement.
#[derive(Debug, Clone)]
pub struct WrenchSensor {
    config: SensorConfig,
    rng: ChaCha8Rng,
    wrench: Option<Wrench>,
    twist: Option<Twist>,
    last_pose: Option<Pose>,
}

impl WrenchSensor {
    /// A sensor at rest (filter states zero) with `config`.
    pub fn new(config: SensorConfig) -> Self {
        Self {
            config,
            rng: ChaCha8Rng::seed_from_u64(config.seed),
            wrench: None,
            twist: None,
            last_pose: None,
        }
    }

    /// The settings.
    pub fn config(&self) -> &SensorConfig {
        &self.config
    }

    /// Resets the filter states to zero, forgets the last pose and reseeds the noise.
    pub fn reset(&mut self) {
        *self = Self::new(self.config);
    }

    fn noise(&mut self, std_lin: f64, std_ang: f64) -> Vector6 {
        let mut n = Vector6::zeros();
        if std_lin > 0.0 || std_ang > 0.0 {
            for i in 0..6 {
                let s = if i < 3 { std_lin } else { std_ang };
                n[i] = s * standard_normal(&mut self.rng);
            }
        }
        n
    }

    /// Filters the true wrench `raw` (environment on object, environment frame; any reference
    /// point — it is reduced to `ref_point`, the object origin) over a tick of `dt` and returns
    /// the reading at `ref_point`.
    pub fn measure_wrench(&mut self, raw: &Wrench, ref_point: Point3<f64>, dt: f64) -> Wrench {
        let x = raw.reduced_to(ref_point).to_vector();
        let alpha = low_pass_alpha(self.config.cutoff_hz, dt);
        let prev = self
            .wrench
            .map_or(Vector6::zeros(), |w| w.reduced_to(ref_point).to_vector());
        let y = prev + (x - prev) * alpha;
        let filtered = Wrench::from_vector(&y, Frame::Environment, ref_point);
        self.wrench = Some(filtered);
        let n = self.noise(self.config.force_noise, self.config.torque_noise);
        Wrench::from_vector(&(y + n), Frame::Environment, ref_point)
    }

    /// The object twist from the pose `pose` (environment frame) and the previous pose given to
    /// this method, `ξ = log(X_prev⁻¹ X)/dt`, re-expressed in the environment frame and reduced
    /// to `pose`'s origin, then low-passed like the wrench. The first call (no previous pose) and
    /// a zero `dt` see zero motion.
    pub fn measure_twist(&mut self, pose: &Pose, dt: f64) -> Twist {
        let here = Point3::from(pose.translation.vector);
        let raw = match self.last_pose {
            Some(prev) if dt > 0.0 => {
                let xi = log(&(prev.inverse() * pose)) / dt;
                let r = prev.rotation;
                Twist::new(
                    r * xi.fixed_rows::<3>(0).into_owned(),
                    r * xi.fixed_rows::<3>(3).into_owned(),
                    Frame::Environment,
                    Point3::from(prev.translation.vector),
                )
                .reduced_to(here)
            }
            _ => Twist::zero(Frame::Environment, here),
        };
        self.last_pose = Some(*pose);
        let alpha = low_pass_alpha(self.config.cutoff_hz, dt);
        let prev = self
            .twist
            .map_or(Vector6::zeros(), |t| t.reduced_to(here).to_vector());
        let y = prev + (raw.to_vector() - prev) * alpha;
        self.twist = Some(Twist::from_vector(&y, Frame::Environment, here));
        let n = self.noise(self.config.linear_noise, self.config.angular_noise);
        Twist::from_vector(&(y + n), Frame::Environment, here)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion, Vector3};

    fn step_response(dt: f64) -> (f64, f64) {
        let mut s = WrenchSensor::new(SensorConfig::default());
        let raw = Wrench::new(
            Vector3::z() * 50.0,
            Vector3::zeros(),
            Frame::Environment,
            Point3::origin(),
        );
        let tau = 1.0 / (2.0 * std::f64::consts::PI * 30.0);
        let n = (tau / dt).round() as usize;
        let mut y = 0.0;
        for _ in 0..n {
            y = s.measure_wrench(&raw, Point3::origin(), dt).force.z;
        }
        (y / 50.0, n as f64 * dt)
    }

    #[test]
    fn step_response_reaches_63_percent_after_one_time_constant() {
        // An integer number of ticks per τ: exact.
        let tau = 1.0 / (2.0 * std::f64::consts::PI * 30.0);
        let mut s = WrenchSensor::new(SensorConfig::default());
        let raw = Wrench::new(
            Vector3::x(),
            Vector3::zeros(),
            Frame::Environment,
            Point3::origin(),
        );
        let dt = tau / 10.0;
        let mut y = 0.0;
        for _ in 0..10 {
            y = s.measure_wrench(&raw, Point3::origin(), dt).force.x;
        }
        assert!((y - (1.0 - (-1.0f64).exp())).abs() < 1e-12, "{y}");
        // At 1 kHz (τ ≈ 5.3 ticks) the 5-tick value brackets it.
        let (frac, t) = step_response(1e-3);
        let expected = 1.0 - (-t / tau).exp();
        assert!((frac - expected).abs() < 1e-12);
        assert!((frac - 0.632).abs() < 0.05, "{frac}");
    }

    #[test]
    fn noise_has_the_configured_std_and_is_deterministic() {
        let cfg = SensorConfig {
            force_noise: 0.5,
            torque_noise: 0.02,
            seed: 7,
            ..SensorConfig::default()
        };
        let raw = Wrench::zero(Frame::Environment, Point3::origin());
        let run = || {
            let mut s = WrenchSensor::new(cfg);
            (0..20000)
                .map(|_| s.measure_wrench(&raw, Point3::origin(), 1e-3))
                .collect::<Vec<_>>()
        };
        let a = run();
        assert_eq!(a, run());
        let n = a.len() as f64;
        for (axis, std) in [(0, 0.5), (2, 0.5), (4, 0.02)] {
            let xs: Vec<f64> = a.iter().map(|w| w.to_vector()[axis]).collect();
            let mean = xs.iter().sum::<f64>() / n;
            let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
            assert!(mean.abs() < 4.0 * std / n.sqrt(), "axis {axis} mean {mean}");
            assert!(
                (var.sqrt() / std - 1.0).abs() < 0.03,
                "axis {axis} std {}",
                var.sqrt()
            );
        }
    }

    #[test]
    fn twist_of_a_steady_motion_converges_to_it() {
        let mut s = WrenchSensor::new(SensorConfig::default());
        let dt = 1e-3;
        let v = Vector3::new(0.01, -0.02, 0.005);
        let w = Vector3::new(0.0, 0.0, 0.1);
        let mut t = Twist::zero(Frame::Environment, Point3::origin());
        for k in 0..200 {
            let time = k as f64 * dt;
            let pose = Pose::from_parts(
                Translation3::from(v * time),
                UnitQuaternion::from_scaled_axis(w * time),
            );
            t = s.measure_twist(&pose, dt);
        }
        // Filtering a twist whose reference point moves lags the point by about τ, which shows
        // as `ω × v τ` ≈ 1e-5 m/s here.
        let tau = 1.0 / (2.0 * std::f64::consts::PI * 30.0);
        assert!(
            (t.linear - v).norm() < 2.0 * w.cross(&v).norm() * tau,
            "{:?}",
            t.linear
        );
        assert!((t.angular - w).norm() < 1e-6);
    }
}
