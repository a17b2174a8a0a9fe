//! Smooth motion (paper §6.4): the velocity profile within a segment, the bound it puts on the
//! setpoint jerk, and the blend of the controller's strategies across a CF transition.
//!
//! # Within a CF: a quintic time law per segment
//!
//! Segment `i` follows its screw `X_d(t) = X_i · exp(ξ_i · s(u))`, `u = (t − t_i)/D_i`, with the
//! minimum-jerk polynomial `s(u) = 10u³ − 15u⁴ + 6u⁵` ([`position`]): `s(0) = 0`, `s(1) = 1`,
//! and `s'`, `s''` vanish at both ends. So the poses are the planned ones at every `t_i`, the
//! twist `t_d = ξ_i · s'(u)/D_i` ([`rate`]) and its derivative are continuous through them (both
//! are zero at each planned pose), and the motion between two planned poses stays on the same
//! screw as eq 17's constant twist. Its peak `s' = 15/8` ([`PEAK_RATE`]) is at mid-segment: a
//! segment lasts `15/8` times the `E_kin`-limited time of eq 16, so that `E_kin` stays the bound
//! on the twist's kinetic energy (it is reached at mid-segment).
//!
//! # The jerk bound
//!
//! Along a screw `ξ = (v, ω)` (body coordinates, `θ = |ω|`), the velocity of the reference
//! point `o` is `R(t) c · s'/D` with `c = v + ω × o`, and the angular velocity is `R_i ω s'/D`
//! (constant direction). Differentiating twice gives the jerk bound of a segment
//! ([`JerkBound::of_segment`]):
//!
//! ```text
//! |d²ω/dt²| ≤ θ · 60 / D³
//! |d²v/dt²| ≤ |c| / D³ · (60 + 3 θ · (15/8)(10/√3) + θ² (15/8)³)
//! ```
//!
//! (`60`, `10/√3` and `15/8` are the maxima of `|s'''|`, `|s''|` and `|s'|`.) The task's bound
//! is the largest over its segments ([`CompliantTask::jerk_bound`](super::CompliantTask::jerk_bound)).
//! Rests and holds have zero twist, and the final tick is at rest, so the bound holds over the
//! whole stream, holds included.
//!
//! # Across a CF transition: the strategies blend
//!
//! When the stream enters a new CF, its `W`, `T` and `w_d` change in one tick. Following the
//! paper's ref [11] (weighting the strategies of the two CFs), the first setpoints of the new
//! CF carry a [`Blend`]: the previous CF's subspaces and desired wrench and the weight `α` of
//! the new CF's strategy, rising from 0 to 1 over the window `min(blend_s, D_CF / 2)` as
//! `α = s((t − t_CF)/window)` (the same smooth polynomial). A conforming controller commands
//! `t_c = α · t_c(new) + (1 − α) · t_c(previous)`, each strategy being eqs 31–41 with its own
//! subspaces and `w_d` and the same `X_d`, `t_d` and measurements
//! ([`HybridController::step`](crate::control::HybridController::step)).

use serde::{Deserialize, Serialize};

use super::Subspaces;
use crate::se3::Wrench;

/// The peak of `s'(u)` (at `u = ½`).
pub const PEAK_RATE: f64 = 15.0 / 8.0;
/// The peak of `|s''(u)|` (at `u = ½ ∓ √3/6`): `10/√3`.
pub const PEAK_ACCELERATION: f64 = 5.773_502_691_896_258;
/// The peak of `|s'''(u)|` (at `u = 0` and `u = 1`).
pub const PEAK_JERK: f64 = 60.0;

/// `s(u) = 10u³ − 15u⁴ + 6u⁵` for `u` clamped to `[0, 1]`.
pub fn position(u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    u * u * u * (10.0 + u * (-15.0 + 6.0 * u))
}

/// `s'(u) = 30u²(1 − u)²` for `u` clamped to `[0, 1]`.
pub fn rate(u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    let v = u * (1.0 - u);
    30.0 * v * v
}

/// A bound on the setpoint jerk: the second time derivative of `t_d` (the linear part at the
/// object's reference point, the angular part), in the task frame.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct JerkBound {
    /// m/s³.
    pub linear: f64,
    /// rad/s³.
    pub angular: f64,
}

impl JerkBound {
    /// The bound of a segment of duration `duration` (s) along a screw whose reference point
    /// moves `reference_travel` (m, `|v + ω × o|` of the unit-time body twist) while it turns
    /// `angle` (rad); zero for a rest.
    pub fn of_segment(reference_travel: f64, angle: f64, duration: f64) -> Self {
        if duration <= 0.0 {
            return Self::default();
        }
        let d3 = duration * duration * duration;
        let coupling = 3.0 * angle * PEAK_RATE * PEAK_ACCELERATION
            + angle * angle * PEAK_RATE * PEAK_RATE * PEAK_RATE;
        Self {
            linear: reference_travel / d3 * (PEAK_JERK + coupling),
            angular: angle * PEAK_JERK / d3,
        }
    }

    /// The larger of two bounds, component by component.
    pub fn max(self, other: Self) -> Self {
        Self {
            linear: self.linear.max(other.linear),
            angular: self.angular.max(other.angular),
        }
    }
}

/// The previous CF a segment's setpoints blend from at its CF's start (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlendFrom {
    /// When the CF starts (s, planned time).
    pub start_s: f64,
    /// The blend window (s): `α` reaches 1 at `start_s + window_s`.
    pub window_s: f64,
    /// The previous CF's `W` and `T`.
    pub subspaces: Subspaces,
    /// The previous CF's `w_d`.
    pub wrench: Wrench,
}

impl BlendFrom {
    /// The blend at planned time `t`, `None` once the window has passed.
    pub fn at(&self, t: f64) -> Option<Blend> {
        let u = (t - self.start_s) / self.window_s;
        (u < 1.0).then(|| Blend {
            weight: position(u),
            subspaces: self.subspaces,
            wrench: self.wrench,
        })
    }
}

/// The blend of the controller's strategies at a CF transition (paper ref [11]): present on
/// the setpoints of a CF's first `window` seconds.
///
/// A conforming controller commands the weighted sum `t_c = weight · t_c(own) + (1 − weight)
/// · t_c(blend)`: `own` with this setpoint's subspaces and wrench, `blend` with these, both by
/// eqs 31–41 from the setpoint's `X_d` and `t_d` and the same measurements. Frames and points: `subspaces` and
/// `wrench` are expressed in the task frame and reduced to the object's reference point at the
/// previous CF's last pose (they are the previous CF's primitives unchanged; for the rest
/// after a pure-force approach, the approach's).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Blend {
    /// `α ∈ [0, 1]`: the weight of this setpoint's own strategy.
    pub weight: f64,
    /// The previous CF's `W` and `T`.
    pub subspaces: Subspaces,
    /// The previous CF's `w_d`.
    pub wrench: Wrench,
}

/// Marks the first `min(blend_s, D_CF / 2)` seconds of every CF after the first with the
/// previous CF's subspaces and desired wrench, for the controller to blend from (see
/// [`super::profile`]).
pub(super) fn blend_transitions(segments: &mut [super::Segment], blend_s: f64) {
    let mut k = 1;
    while k < segments.len() {
        let previous = &segments[k - 1];
        if previous.cf_index == segments[k].cf_index {
            k += 1;
            continue;
        }
        let (subspaces, wrench) = (previous.subspaces, previous.desired_wrench);
        k = mark_blend(segments, k, subspaces, wrench, blend_s);
    }
    // Within a CF: the rest after a pure-force approach blends from the approach's primitives
    // (`Segment::blend_within`).
    for k in 1..segments.len() {
        if segments[k].blend_within && segments[k - 1].cf_index == segments[k].cf_index {
            let (subspaces, wrench) = (segments[k - 1].subspaces, segments[k - 1].desired_wrench);
            mark_blend(segments, k, subspaces, wrench, blend_s);
        }
    }
}

/// Marks the first `min(blend_s, D / 2)` seconds from segment `k` on, `D` what is left of its
/// CF, to blend from `subspaces` and `wrench`; returns the index of the CF's end.
fn mark_blend(
    segments: &mut [super::Segment],
    k: usize,
    subspaces: Subspaces,
    wrench: Wrench,
    blend_s: f64,
) -> usize {
    let cf = segments[k].cf_index;
    let end = segments[k..]
        .iter()
        .position(|s| s.cf_index != cf)
        .map_or(segments.len(), |n| k + n);
    let start_s = segments[k].start_time;
    let span: f64 = segments[k..end].iter().map(|s| s.duration).sum();
    let window_s = blend_s.min(0.5 * span);
    if window_s > 0.0 {
        let from = BlendFrom {
            start_s,
            window_s,
            subspaces,
            wrench,
        };
        for s in &mut segments[k..end] {
            if s.start_time < start_s + window_s {
                s.blend_from = Some(from);
            }
        }
    }
    end
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_profile_starts_and_ends_at_rest_and_its_peaks_are_the_stated_ones() {
        assert_eq!(position(0.0), 0.0);
        assert!((position(1.0) - 1.0).abs() < 1e-15);
        assert_eq!(rate(0.0), 0.0);
        assert_eq!(rate(1.0), 0.0);
        let h = 1e-4;
        let (mut v, mut a, mut j) = (0.0f64, 0.0f64, 0.0f64);
        for k in 0..=10_000 {
            let u = k as f64 * 1e-4;
            v = v.max(rate(u));
            // Central differences of s' inside (0, 1).
            if u > h && u < 1.0 - h {
                a = a.max(((rate(u + h) - rate(u - h)) / (2.0 * h)).abs());
                j = j.max(((rate(u + h) - 2.0 * rate(u) + rate(u - h)) / (h * h)).abs());
            }
            // s' is the derivative of s.
            if u > h && u < 1.0 - h {
                let d = (position(u + h) - position(u - h)) / (2.0 * h);
                assert!((d - rate(u)).abs() < 1e-6, "{u}");
            }
        }
        assert!((v - PEAK_RATE).abs() < 1e-9, "{v}");
        assert!((a - PEAK_ACCELERATION).abs() < 1e-4, "{a}");
        assert!(j <= PEAK_JERK && j > PEAK_JERK - 0.1, "{j}");
    }
}
