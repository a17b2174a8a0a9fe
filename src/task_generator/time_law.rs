//! The closed-loop time law and the stream's holds: how long an approach and a CF must last
//! for the hybrid controller (gains `K_w`, mount stiffness `K_c`, contact stiffness) to follow,
//! and the [`Guard`] and [`Settle`] conditions the stream states for a conforming executor.
//!
//! # The model
//!
//! In `W` the controller commands `t = K_w · C_c · (w_d − w_m)` (eqs 36–39, `C_c = K_c⁻¹`).
//!
//! * **Approach.** Before a new contact touches, `w_m` has no component along it, so the
//!   contact point closes its gap at `u = |n · (v + ω × (p − o))|` with `(v, ω) = K_w C_c w_d`
//!   (at the object origin `o`, task frame). A segment that starts a gap `d` away from a contact
//!   of its end pose lasts at least [`ClosedLoop::approach_margin`]` · d / u`.
//! * **Settling.** In contact, the force error decays like `exp(−λ t)` with
//!   `λ = K_w · k_e / (k_c + k_e)` (mount `k_c` and contact `k_e` in series). From an initial
//!   error `e_0` (the change of the desired force at the CF's start) to the tolerance `ε` it
//!   takes `ln(e_0/ε)/λ`, and then [`ClosedLoop::settle_dwell_s`] under `ε`. A CF lasts at least
//!   that long after its contact is made (its first segment's end when that segment approaches
//!   a contact, its start otherwise); when its motion is shorter, the stream rests at the CF's
//!   last pose for the difference (a *rest* segment: zero twist, the CF's wrench).
//! * **Tracking.** After the settling window `w` the RMS of that decaying error over the rest
//!   of the CF should stay within `ρ·|w_d|` ([`ClosedLoop::rms_target`]): the CF lasts at least
//!   `w + e_0² e^{−2λw} / (2λ ρ² |w_d|²)` after its contact ([`ClosedLoop::tracking_time`]).

use super::Segment;
use nalgebra::{Matrix3, Point3, Vector3};
use serde::{Deserialize, Serialize};

use crate::contact::{ElementaryContact, PrincipalContact};
use crate::se3::{Pose, Vector6, Wrench};

/// The most principal contacts a [`Guard`] names (a CF with more cannot be guarded:
/// [`TaskGeneratorError::TooManyPrincipalContacts`](super::TaskGeneratorError)).
pub const MAX_GUARD_CONTACTS: usize = 8;

/// A gap (m) below which an elementary contact counts as already touching.
pub const TOUCHING_GAP: f64 = 1e-6;

/// What the time law assumes about the controller and the plant (defaults: the paper's).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ClosedLoop {
    /// `K_w` (1/s) of the hybrid controller (paper 3, eq 54).
    pub k_wrench: f64,
    /// Diagonal of the mount stiffness `K_c` (N/m ×3, N·m/rad ×3; object body coordinates at
    /// the object origin; paper eq 56: `50·10³ ×3, 10³ ×3`).
    pub mount_stiffness: [f64; 6],
    /// Stiffness of a contact (N/m), in series with the mount. Default 10⁶ N/m.
    pub contact_stiffness: f64,
    /// An approach lasts this many times the force loop's closing time (≥ 1). Default 1.5.
    pub approach_margin: f64,
    /// How long (s) the force error must stay under the tolerance to count as settled.
    /// Default 0.25.
    pub settle_dwell_s: f64,
    /// A guard or settle condition is waited for at most this many times its expected time
    /// (plus one second) before the executor goes on. Default 2.
    pub wait_factor: f64,
    /// The settling window (s) after a CF's contact that its tracking figure leaves out.
    /// Default 0.3.
    pub settle_window_s: f64,
    /// The RMS wrench error in `W` after the window, as a fraction of `|w_d|`, that a CF should
    /// stay within: it lasts long enough for its initial transient to average down to it.
    /// Default 0.04.
    pub rms_target: f64,
    /// The longest a CF is made to last for that (s). Default 12.
    pub max_tracking_s: f64,
}

impl Default for ClosedLoop {
    fn default() -> Self {
        Self {
            k_wrench: 3.0,
            mount_stiffness: [50e3, 50e3, 50e3, 1e3, 1e3, 1e3],
            contact_stiffness: 1e6,
            approach_margin: 1.5,
            settle_dwell_s: 0.25,
            wait_factor: 2.0,
            settle_window_s: 0.3,
            rms_target: 0.04,
            max_tracking_s: 12.0,
        }
    }
}

impl ClosedLoop {
    /// Checks every value is positive and finite (the margin ≥ 1).
    pub(crate) fn validate(&self) -> Result<(), &'static str> {
        let ok = |x: f64| x.is_finite() && x > 0.0;
        if !ok(self.k_wrench) {
            return Err("closed_loop.k_wrench");
        }
        if !self.mount_stiffness.iter().all(|&k| ok(k)) {
            return Err("closed_loop.mount_stiffness");
        }
        if !ok(self.contact_stiffness) {
            return Err("closed_loop.contact_stiffness");
        }
        if !(self.approach_margin.is_finite() && self.approach_margin >= 1.0) {
            return Err("closed_loop.approach_margin");
        }
        if !(self.settle_dwell_s.is_finite() && self.settle_dwell_s >= 0.0) {
            return Err("closed_loop.settle_dwell_s");
        }
        if !(self.wait_factor.is_finite() && self.wait_factor >= 1.0) {
            return Err("closed_loop.wait_factor");
        }
        if !(self.settle_window_s.is_finite() && self.settle_window_s >= 0.0) {
            return Err("closed_loop.settle_window_s");
        }
        if !ok(self.rms_target) {
            return Err("closed_loop.rms_target");
        }
        if !(self.max_tracking_s.is_finite() && self.max_tracking_s >= 0.0) {
            return Err("closed_loop.max_tracking_s");
        }
        Ok(())
    }

    /// The expected approach of the motion `start → end` under force control toward the
    /// contacts `contacts` of `end` with desired wrench `w_d`: the largest gap (m) and the time
    /// (s) the force loop takes to close it (`None` when every contact already touches, or the
    /// loop does not move toward the contact that does not).
    pub(crate) fn approach(
        &self,
        start: &Pose,
        end: &Pose,
        contacts: &[ElementaryContact],
        w_d: &Wrench,
    ) -> Option<(f64, f64)> {
        let o = end * Point3::origin();
        let w = w_d.reduced_to(o);
        let r = end.rotation.to_rotation_matrix();
        let c = |k: usize| {
            Matrix3::from_diagonal(&Vector3::new(
                1.0 / self.mount_stiffness[k],
                1.0 / self.mount_stiffness[k + 1],
                1.0 / self.mount_stiffness[k + 2],
            ))
        };
        let (rm, rt) = (r.matrix(), r.matrix().transpose());
        let v = rm * c(0) * rt * w.force * self.k_wrench;
        let omega = rm * c(3) * rt * w.torque * self.k_wrench;
        let back = start * end.inverse();
        let mut worst: Option<(f64, f64)> = None;
        for ec in contacts {
            let gap = ec.normal.dot(&((back * ec.point) - ec.point));
            if gap <= TOUCHING_GAP {
                continue;
            }
            let speed = ec.normal.dot(&(v + omega.cross(&(ec.point - o)))).abs();
            if speed <= 1e-12 {
                continue;
            }
            let t = gap / speed;
            if worst.is_none_or(|(_, tw)| t > tw) {
                worst = Some((gap, t));
            }
        }
        worst
    }

    /// `λ` (1/s): the rate at which a force error in contact decays.
    pub(crate) fn settle_rate(&self) -> f64 {
        let k_c =
            (self.mount_stiffness[0] + self.mount_stiffness[1] + self.mount_stiffness[2]) / 3.0;
        self.k_wrench * self.contact_stiffness / (k_c + self.contact_stiffness)
    }

    /// The expected time (s) for a force error `e0` (N) to settle under `tolerance` (N) and
    /// stay there for the dwell.
    pub(crate) fn settle_time(&self, e0: f64, tolerance: f64) -> f64 {
        let decay = if e0 > tolerance {
            (e0 / tolerance).ln() / self.settle_rate()
        } else {
            0.0
        };
        decay + self.settle_dwell_s
    }

    /// How long (s) after its contact a CF whose desired wrench `|w_d|` steps by `step` must
    /// last for the RMS of the decaying error `step · exp(−λ t)` over the rest of the CF after
    /// the settling window to be within [`rms_target`](Self::rms_target)` · |w_d|`: the window
    /// plus `step² e^{−2λw} / (2λ ρ² |w_d|²)`, at most the window plus
    /// [`max_tracking_s`](Self::max_tracking_s) (0 when `w_d` vanishes).
    pub(crate) fn tracking_time(&self, step: f64, w_d: f64) -> f64 {
        if w_d <= 0.0 || step <= 0.0 {
            return 0.0;
        }
        let (lambda, w, rho) = (self.settle_rate(), self.settle_window_s, self.rms_target);
        let tail = step * step * (-2.0 * lambda * w).exp() / (2.0 * lambda * rho * rho * w_d * w_d);
        w + tail.min(self.max_tracking_s)
    }

    /// How long (s) a [`Preload`] of `factor` (> 1) times a wrench step lasts for the force
    /// loop to bring the contact wrench to the step's end: the first-order model
    /// `ḟ = λ α(t) (f_cmd − f)` from `f = 0` with `f_cmd = factor`, where `α` is the blend
    /// weight `s(t / window)` (1 when `window` is 0), reaches 1 when `λ ∫α = ln(factor /
    /// (factor − 1))`. (`∫₀ᵘ s = 2.5u⁴ − 3u⁵ + u⁶`, `½` at `u = 1`.)
    pub(crate) fn preload_time(&self, factor: f64, window: f64) -> f64 {
        let need = (factor / (factor - 1.0)).ln() / self.settle_rate();
        if window <= 0.0 || need >= 0.5 * window {
            return need + 0.5 * window;
        }
        let integral = |u: f64| window * u.powi(4) * (2.5 - 3.0 * u + u * u);
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if integral(mid) < need {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        hi * window
    }

    /// How long (s) an executor waits for a condition expected to take `expected` s.
    pub(crate) fn max_wait(&self, expected: f64) -> f64 {
        self.wait_factor * expected + 1.0
    }
}

/// How many times a wrench step a [`Preload`] commands.
pub const PRELOAD_FACTOR: f64 = 3.0;

/// The wrench feedforward of a segment that starts in contact with a step of its desired
/// wrench (a guarded press after a pose-controlled approach, the start CF's rest): for its
/// first `duration_s` it commands `w_prev + PRELOAD_FACTOR · (w_d − w_prev)` instead of `w_d`,
/// so that the first-order force loop reaches `w_d` in that time
/// ([`ClosedLoop::preload_time`]) rather than approaching it exponentially (with the paper's
/// gains an unaided step still has 42 % of its error 0.3 s later).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Preload {
    /// The commanded wrench, at the segment's reference point.
    pub wrench: Wrench,
    /// How long (s) from the segment's start (0 until the generator fixes it).
    pub duration_s: f64,
}

impl Preload {
    /// The preload of the step `from → to` (both reduced to `to`'s point).
    pub fn of_step(from: &Wrench, to: &Wrench) -> Self {
        let from = from.reduced_to(to.ref_point).to_vector();
        let cmd = from + (to.to_vector() - from) * PRELOAD_FACTOR;
        Self {
            wrench: Wrench::from_vector(&cmd, to.frame, to.ref_point),
            duration_s: 0.0,
        }
    }
}

/// The principal contacts of a CF, stored inline (at most [`MAX_GUARD_CONTACTS`]) so that a
/// setpoint stays `Copy` and its generation allocation-free. JSON: a list of principal
/// contacts `{kind, moving, fixed}` (empty when the task's CFs are only labelled).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct CfContacts {
    len: u8,
    pcs: [Option<PrincipalContact>; MAX_GUARD_CONTACTS],
}

impl CfContacts {
    /// The contacts of `pcs`, or `None` when there are more than [`MAX_GUARD_CONTACTS`].
    pub fn new(pcs: &[PrincipalContact]) -> Option<Self> {
        if pcs.len() > MAX_GUARD_CONTACTS {
            return None;
        }
        let mut s = Self::default();
        for (slot, pc) in s.pcs.iter_mut().zip(pcs) {
            *slot = Some(*pc);
        }
        s.len = pcs.len() as u8;
        Some(s)
    }

    /// The principal contacts, in order.
    pub fn iter(&self) -> impl Iterator<Item = PrincipalContact> + '_ {
        self.pcs[..self.len as usize].iter().flatten().copied()
    }

    /// Their number.
    pub fn len(&self) -> usize {
        self.len as usize
    }

    /// Whether none are named (a task whose CFs are only labelled).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

impl Serialize for CfContacts {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.iter())
    }
}

impl<'de> Deserialize<'de> for CfContacts {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = Vec::<PrincipalContact>::deserialize(d)?;
        Self::new(&v).ok_or_else(|| {
            serde::de::Error::custom(format!(
                "a guard names at most {MAX_GUARD_CONTACTS} principal contacts, got {}",
                v.len()
            ))
        })
    }
}

/// A guarded segment: its motion makes a contact, which the force loop closes.
///
/// **Clock semantics.** Every setpoint of the segment carries the same guard. When the stream
/// clock reaches the segment's end (the next setpoint carries no guard or another one, or the
/// stream ends) and the object has not been in `until_cf` since the segment began, a
/// conforming executor *holds*: it keeps tracking the segment's last setpoint with zero twist
/// ([`Setpoint::held`](super::Setpoint::held)) and does not advance the stream clock, until
/// the object is in `until_cf` or `max_wait_s` has passed (then it goes on, and should report
/// the timeout). Every later setpoint is taken that much later than its `t`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Guard {
    /// The CF index the segment enters (that of the setpoints' `cf`).
    pub cf: usize,
    /// That CF's principal contacts (empty when the task's CFs are only labelled: then `cf`
    /// names it).
    pub until_cf: CfContacts,
    /// The longest hold (s) at the segment's end.
    pub max_wait_s: f64,
    /// The speed (m/s) at which the force loop is expected to close the gap (the slowest of
    /// the new elementary contacts; 0 when the time law could not predict it).
    pub approach_speed: f64,
    /// The largest gap (m) at the segment's start between a contact of its end pose and the
    /// environment (0 for the press of a pose-controlled approach, which ends at the contact;
    /// its `approach_speed` is then the force loop's for a gap the approach's tracking left).
    pub gap: f64,
}

/// The end of a contact formation: the wrench must settle before the stream moves on.
///
/// **Clock semantics.** Every setpoint of a CF's last segment carries it. When the stream clock
/// reaches that segment's end (the next setpoint is of another CF, or the stream ends) a
/// conforming executor holds (as for a [`Guard`]) until the force part of the wrench error in
/// `W`, `|P_W (w_d − w_m)|_force`, has stayed under `tolerance` for `dwell_s`, or for at most
/// `max_wait_s`; every later setpoint shifts by the hold.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Settle {
    /// The force error (N) in `W` under which the wrench counts as settled.
    pub tolerance: f64,
    /// How long (s) it must stay under the tolerance.
    pub dwell_s: f64,
    /// The longest hold (s).
    pub max_wait_s: f64,
    /// The time (s) the time law expects the wrench to take to settle, dwell included, from
    /// the CF's contact (already allowed for in the CF's planned time).
    pub expected_s: f64,
}

/// The time law's second part (see [`super::time_law`]): each CF of `segments` (consecutive
/// segments of one CF index) lasts at least the time its wrench needs to settle from its
/// contact, and the time after which its RMS tracking error is expected within the target
/// ([`ClosedLoop::tracking_time`]), with a rest at its last pose for what its motion lacks;
/// its last segment carries the [`Settle`] condition. Start times are assigned in order.
pub(super) fn settle_spans(
    segments: Vec<Segment>,
    law: &ClosedLoop,
    tolerance: f64,
) -> Vec<Segment> {
    let mut out: Vec<Segment> = Vec::with_capacity(segments.len() + segments.len() / 4 + 1);
    // The desired wrench before the span (the unloaded start first).
    let mut previous: Option<Wrench> = None;
    let mut rest = segments.into_iter().peekable();
    while let Some(first) = rest.next() {
        let cf = first.cf_index;
        let mut span = vec![first];
        while let Some(next) = rest.next_if(|s| s.cf_index == cf) {
            span.push(next);
        }
        let w_d = span[span.len() - 1].desired_wrench;
        let step = match previous {
            Some(p) => w_d.to_vector() - p.reduced_to(w_d.ref_point).to_vector(),
            None => w_d.to_vector(),
        };
        previous = Some(w_d);
        let settle_s = law.settle_time(step.fixed_rows::<3>(0).norm(), tolerance);
        // (Force parts: their size does not depend on the unit of length.)
        let force = |v: &Vector6| v.fixed_rows::<3>(0).norm();
        let expected = settle_s.max(law.tracking_time(force(&step), force(&w_d.to_vector())));
        // The wrench settles from the contact: the end of an approach, the start otherwise.
        let total: f64 = span.iter().map(|s| s.duration).sum();
        // A pose-controlled approach to the next CF ends the span: the rest and the settle
        // condition come before it (after it, the object already touches the next CF).
        let tail = span.pop_if(|s| s.approach);
        let approach_s = tail.as_ref().map_or(0.0, |s| s.duration);
        // The wrench settles from the contact: the end of a contact-making segment with
        // motion (its force loop closes the gap), the start otherwise (a press starts at it).
        let before_contact = match span.first() {
            Some(s) if s.guard.is_some() && s.twist_scale > 0.0 => s.duration,
            _ => 0.0,
        };
        let from_contact = total - approach_s - before_contact;
        let lacking = expected - from_contact;
        let settle = Settle {
            tolerance,
            dwell_s: law.settle_dwell_s,
            max_wait_s: law.max_wait(settle_s),
            expected_s: settle_s,
        };
        match span.last_mut() {
            Some(last) if lacking > 1e-9 && last.rest => last.duration += lacking,
            Some(last) if lacking > 1e-9 => {
                let r = last.rest_after(lacking);
                span.push(r);
            }
            Some(_) => {}
            None => span.extend(tail.as_ref().map(|a| a.rest_before(lacking.max(0.0)))),
        }
        if let Some(last) = span.last_mut() {
            last.settle = Some(settle);
        }
        span.extend(tail);
        for mut s in span {
            s.start_time = out.last().map_or(0.0, |p| p.start_time + p.duration);
            out.push(s);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::se3::Frame;
    use nalgebra::Translation3;

    #[test]
    fn the_paper_loop_closes_a_floor_gap_at_about_two_mm_per_s() {
        let cl = ClosedLoop::default();
        // A floor contact under the object origin, the object 2.4 mm above it, w_d = 35 N up.
        let end = Pose::identity();
        let start = Translation3::new(0.0, 0.0, 2.4e-3) * end;
        let ec = ElementaryContact::new(Point3::new(0.0, 0.0, -0.125), Vector3::z()).unwrap();
        let w = Wrench::new(
            Vector3::new(0.0, 0.0, 35.36),
            Vector3::zeros(),
            Frame::Environment,
            Point3::origin(),
        );
        let (gap, t) = cl.approach(&start, &end, &[ec], &w).unwrap();
        assert!((gap - 2.4e-3).abs() < 1e-12);
        // u = K_w f / k = 3 · 35.36 / 5e4 ≈ 2.1 mm/s.
        let u = gap / t;
        assert!((u - 3.0 * 35.36 / 50e3).abs() < 1e-9, "{u}");
        // Touching already: no approach.
        assert!(cl.approach(&end, &end, &[ec], &w).is_none());
    }

    /// The preload's time against the first-order model it assumes, integrated numerically,
    /// with and without a blend window (short and long enough for the closed form).
    #[test]
    fn a_preload_brings_the_first_order_force_loop_to_the_step_in_its_time() {
        let cl = ClosedLoop::default();
        let s = |u: f64| {
            let u = u.clamp(0.0, 1.0);
            u * u * u * (10.0 - 15.0 * u + 6.0 * u * u)
        };
        for (factor, window) in [(2.0, 0.0), (2.0, 0.2), (3.0, 0.2), (1.2, 2.0), (3.0, 2.0)] {
            let t_pre = cl.preload_time(factor, window);
            let (dt, mut f, mut t) = (1e-5, 0.0, 0.0);
            while t < t_pre {
                let a = if window > 0.0 { s(t / window) } else { 1.0 };
                f += dt * cl.settle_rate() * a * (factor - f);
                t += dt;
            }
            assert!(
                (f - 1.0).abs() < 1e-3,
                "factor {factor}, window {window}: f = {f}"
            );
        }
        // Without a blend: ln 2 / λ.
        assert!((cl.preload_time(2.0, 0.0) - 2f64.ln() / cl.settle_rate()).abs() < 1e-12);
    }

    #[test]
    fn settling_takes_longer_for_a_larger_error_and_a_softer_contact() {
        let cl = ClosedLoop::default();
        let a = cl.settle_time(35.0, 1.0);
        assert!(a > cl.settle_time(5.0, 1.0));
        assert!((cl.settle_time(0.5, 1.0) - cl.settle_dwell_s).abs() < 1e-12);
        let soft = ClosedLoop {
            contact_stiffness: 5e4,
            ..cl
        };
        assert!(soft.settle_time(35.0, 1.0) > a);
        // ln(35)/λ + dwell with λ ≈ 2.86 /s.
        assert!((a - (35f64.ln() / cl.settle_rate() + 0.25)).abs() < 1e-12);
    }

    #[test]
    fn cf_contacts_round_trip_and_refuse_too_many() {
        use crate::contact::PcKind;
        use crate::model::FeatureId;
        let pc = PrincipalContact::new(PcKind::FaceFace, FeatureId::Face(1), FeatureId::Face(2))
            .unwrap();
        let c = CfContacts::new(&[pc, pc]).unwrap();
        let text = serde_json::to_string(&c).unwrap();
        let back: CfContacts = serde_json::from_str(&text).unwrap();
        assert_eq!(back, c);
        assert_eq!(back.len(), 2);
        assert!(CfContacts::new(&[pc; MAX_GUARD_CONTACTS + 1]).is_none());
        let many = serde_json::to_string(&vec![pc; MAX_GUARD_CONTACTS + 1]).unwrap();
        assert!(serde_json::from_str::<CfContacts>(&many).is_err());
    }
}
