//! [`CompliantTask`]: the Compliant Task Generator proper (§4.2–4.3) and its setpoint stream.
//!
//! Construction does the per-segment work once — the twist of eq 13 and its scaling (eqs
//! 14–16), the desired wrench (eqs 19–24) and the subspaces (eqs 25–29) — so memory is
//! proportional to the number of poses, not to the number of ticks. The ticks themselves are
//! produced on demand by [`CompliantTask::setpoints`] (an iterator) or
//! [`CompliantTask::setpoint`] (random access, for resuming a stream at a sequence number).
//! Producing one tick is one SE(3) exponential (eq 17) and a few rotations.
//!
//! Timing: segment `i` covers `log(X_i⁻¹ X_{i+1})` along its screw with the smooth profile of
//! [`super::profile`] in `(15/8)/s_t` seconds (the profile's peak twist has energy `E_kin`),
//! or longer where the closed-loop time law needs it. Ticks are at `t_k = k / rate`; after the last tick
//! before the end comes one final tick that holds `X_n` with zero twist.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::manifold::{Manifold, holds_tolerance, keeps_contacts, path_size};
use super::primitives::{
    approach_primitives, end_primitives, is_degenerate, join, split, validate_path,
};
use super::profile::{self, BlendFrom, JerkBound, blend_transitions};
use super::time_law::{
    CfContacts, ClosedLoop, Guard, PRELOAD_FACTOR, Preload, Settle, settle_spans,
};
use super::{Norms, PathPoint, Setpoint, Subspaces, TaskGeneratorError};
use crate::cancel::CancelToken;
use crate::contact::{EdgeEdgeLines, PrincipalContact};
use crate::se3::{self, Frame, Pose, Twist, Vector6, Wrench};

/// The most setpoints one task may have, whatever the caller's own limit: a count beyond it
/// (2^53, the last integer an `f64` tick time holds exactly) means a path or a rate far
/// outside any task's.
pub const MAX_SETPOINTS: u64 = 1 << 53;

/// The largest rotation (rad) of a segment that counts as a translation for
/// [`GeneratorConfig::pure_force_approach`].
const TRANSLATION_ANGLE: f64 = 1e-6;

/// Settings of the generator that are not norms or magnitudes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GeneratorConfig {
    /// Control rate (Hz); the paper's controller ran at 100 Hz.
    pub rate_hz: f64,
    /// Relative singular value threshold ε of eq 29 on the normalised `W_CF`.
    pub singular_value_threshold: f64,
    /// The force error (N, in `W`) under which a CF's wrench counts as settled: each CF lasts
    /// long enough to settle to it, and its end carries a [`Settle`] condition with it.
    /// Default 1 N.
    pub settle_tolerance: f64,
    /// The controller and plant the time law assumes ([`ClosedLoop`], the paper's by default).
    pub closed_loop: ClosedLoop,
    /// The longest window (s) over which the controller's strategies blend at a CF
    /// transition (a [`Blend`](super::Blend) on the new CF's first setpoints; at most half
    /// the CF's planned time; 0: no blend). Default 0.2.
    pub blend_s: f64,
    /// The shortest a motion segment lasts (s): it bounds the profile's acceleration and jerk
    /// on short segments (a segment of length `L` would otherwise last `∝ L` and its jerk grow
    /// like `1/L²`). With it, the jerk of a pure translation is at most
    /// `32 · v_peak / min_segment_s²` (see [`super::profile`]). Default 0.5.
    pub min_segment_s: f64,
    /// How a transition that makes a contact is executed. `true` (default): as a guarded move,
    /// the way people do it — the motion to the contact is pose-controlled in the CF it leaves
    /// (that CF's subspaces and desired wrench: the approach direction lies in its `T`, so
    /// the orientation the new contact needs is held by the pose loop and the contact lands
    /// flat, at zero speed), and a guarded *press* segment at the contact pose then switches
    /// to the new CF's subspaces and wrench. `false`: the paper's single segment with the new
    /// CF's subspaces, whose force loop closes the gap (and, through the mount's compliance,
    /// also turns the object by the torque part of `w_d` before it touches). The guarded move
    /// is used where the object comes from free space (and the motion keeps every contact of
    /// the CF it leaves: it then lies in that CF's manifold). From a CF in contact, the mount's
    /// deflection under that CF's wrench carries the object ahead of its pose setpoint, so it
    /// would touch before the approach ends; those transitions, and any that lifts a contact
    /// (a face tipping onto an edge), are the single segment.
    pub pose_controlled_approach: bool,
    /// How a transition from a CF in contact closes the gap to a new contact. `true`
    /// (default): the contact-making segment's force loop pushes each new contact as a pure
    /// force along its normal through the reference point (its `W` holds the CF's contacts and
    /// those normals, not the torques the new contacts will carry), so the object translates
    /// onto the contact and the pose loop holds its orientation; a rest at the contact pose
    /// with the new CF's subspaces and wrench follows, blended from the approach's. `false`:
    /// the paper's single segment with the new CF's subspaces, whose force loop also turns the
    /// object by the torque part of `w_d` (the force acts at the new contact, not at the
    /// reference point) before it touches: a peg tilts on its way to a hole's second wall.
    /// Only for transitions that keep every contact of the CF they leave and are translations
    /// (a rotation onto a new contact keeps the single segment).
    pub pure_force_approach: bool,
}

impl Default for GeneratorConfig {
    fn default() -> Self {
        Self {
            rate_hz: 100.0,
            singular_value_threshold: super::DEFAULT_SINGULAR_VALUE_THRESHOLD,
            settle_tolerance: 1.0,
            closed_loop: ClosedLoop::default(),
            blend_s: 0.2,
            min_segment_s: 0.5,
            pose_controlled_approach: true,
            pure_force_approach: true,
        }
    }
}

/// One segment `X_i → X_{i+1}` of the path with everything that is constant along it.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// `i`.
    pub index: usize,
    /// `t_i` (s).
    pub start_time: f64,
    /// `t_{i+1} − t_i` (s), positive: a pair `X_i = X_{i+1}` (up to rounding) makes no
    /// segment (only a path with no motion at all has one still segment of zero duration).
    pub duration: f64,
    /// `X_i`.
    pub start_pose: Pose,
    /// `X_{i+1}`.
    pub end_pose: Pose,
    /// The segment's mean twist in body coordinates: `log(X_i⁻¹ X_{i+1}) / (t_{i+1} − t_i)`,
    /// expressed in the object frame and reduced to the object's origin (eqs 13–14). The
    /// ticks follow it with the smooth profile of [`super::profile`]: `t_d = body_twist ·
    /// s'(u)`, peaking at `15/8` of it mid-segment.
    pub body_twist: Vector6,
    /// `1 / (t_{i+1} − t_i)`: `s_t / (15/8)` (eq 16 with `t_{i+1} − t_i = 1` in eq 13, the
    /// profile's peak at `E_kin`) unless the closed-loop time law made the segment longer
    /// (then smaller); 0 for a rest.
    pub twist_scale: f64,
    /// The contact formation used (that of `X_{i+1}`).
    pub cf_index: usize,
    /// The number `p` of elementary contacts at `X_{i+1}`.
    pub contact_count: usize,
    /// `E'_pot = dim(W) · E_pot` (eq 24).
    pub scaled_potential_energy: f64,
    /// `w_d` (eq 21), task frame, at the reference point of `X_{i+1}`.
    pub desired_wrench: Wrench,
    /// True when the unit wrenches cancel (e.g. two opposite faces pinched), so that no
    /// direction `w_i` exists and `w_d` is zero although `dim(W) > 0`.
    pub wrench_cancelled: bool,
    /// `W` and `T` at `X_{i+1}`.
    pub subspaces: Subspaces,
    /// The guard of a segment that makes a contact (the first of a CF that adds one).
    pub guard: Option<Guard>,
    /// The settle condition of a CF's last segment.
    pub settle: Option<Settle>,
    /// At a CF's first setpoints: the previous CF the controller's strategies blend from.
    pub blend_from: Option<BlendFrom>,
    /// Whether this is a CF's rest: no motion, at `X_{i+1}` of the segment it follows (same
    /// `index`), so that the wrench settles (see [`super::time_law`]).
    pub rest: bool,
    /// Whether this is a pose-controlled approach to the next CF's new contact: the last
    /// segment of its CF (with that CF's subspaces and wrench), ending at the contact pose with
    /// zero speed; the next CF's guarded press follows it
    /// ([`GeneratorConfig::pose_controlled_approach`]). A CF's rest and settle condition come
    /// before its approach, not after it.
    pub approach: bool,
    /// Whether this segment's first setpoints blend from the previous segment's primitives
    /// although both are in one CF: the rest after a pure-force approach
    /// ([`GeneratorConfig::pure_force_approach`]), whose subspaces and wrench are the CF's own.
    pub blend_within: bool,
    /// The wrench feedforward of its first setpoints, if it starts in contact with a step of
    /// its desired wrench ([`Preload`]).
    pub preload: Option<Preload>,
    /// Body-frame velocity of the reference point, `v + ω × o` (precomputed for the ticks).
    reference_velocity_body: Vector3<f64>,
    /// The contacts of both ends its interpolated poses are projected onto
    /// ([`super::manifold`]).
    manifold: Manifold,
}

impl Segment {
    /// A rest of `duration` (s) at the end of `self`.
    pub(super) fn rest_after(&self, duration: f64) -> Self {
        Self {
            start_time: self.start_time + self.duration,
            duration,
            start_pose: self.end_pose,
            body_twist: Vector6::zeros(),
            twist_scale: 0.0,
            guard: None,
            settle: None,
            rest: true,
            approach: false,
            blend_within: false,
            preload: None,
            reference_velocity_body: Vector3::zeros(),
            manifold: Manifold::EMPTY,
            ..self.clone()
        }
    }

    /// A rest of `duration` (s) at the start of `self` (its primitives, no motion): the rest
    /// of a CF whose only segment is an [`approach`](Self::approach).
    pub(super) fn rest_before(&self, duration: f64) -> Self {
        let mut rest = self.rest_after(duration);
        rest.start_time = self.start_time;
        rest.start_pose = self.start_pose;
        rest.end_pose = self.start_pose;
        rest
    }
}

/// A compliant task: the path turned into controller primitives, ready to stream.
#[derive(Debug, Clone, PartialEq)]
pub struct CompliantTask {
    segments: Vec<Segment>,
    /// The contact formation of `X_1` and its `dim(W)`: the state the motion starts from.
    initial_cf: (usize, usize),
    norms: Norms,
    config: GeneratorConfig,
    duration: f64,
    setpoint_count: u64,
}

/// The time a contact formation is held along the path, for summaries: its planned time, the
/// rest it includes, the expected settle time and the guard limits.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CfSpan {
    /// The contact formation's index.
    pub cf_index: usize,
    /// `dim(W)` in that span (of its last segment).
    pub dim_wrench: usize,
    /// First segment of the span.
    pub first_segment: usize,
    /// Number of segments.
    pub segment_count: usize,
    /// Start time (s).
    pub start_time: f64,
    /// Planned duration (s), its rest included.
    pub duration: f64,
    /// Of that, the rest at its last pose for the wrench to settle (s).
    pub rest_s: f64,
    /// The guard of its first segment, when it makes a contact: the limits a conforming
    /// executor holds to.
    pub guard: Option<Guard>,
    /// The settle condition at its end (the expected settle time in `expected_s`).
    pub settle: Option<Settle>,
}

impl CompliantTask {
    /// Runs the generator over `path` (eqs 12–29).
    pub fn new(
        path: &[PathPoint],
        norms: &Norms,
        config: &GeneratorConfig,
    ) -> Result<Self, TaskGeneratorError> {
        Self::with_cancel(path, norms, config, &CancelToken::default())
    }

    /// [`new`](Self::new), checking `cancel` once per segment: once it is cancelled, the setup
    /// stops with [`TaskGeneratorError::Cancelled`].
    pub fn with_cancel(
        path: &[PathPoint],
        norms: &Norms,
        config: &GeneratorConfig,
        cancel: &CancelToken,
    ) -> Result<Self, TaskGeneratorError> {
        Self::with_formations(path, None, None, norms, config, cancel)
    }

    /// [`with_cancel`](Self::with_cancel) with each CF's principal contacts (indexed by
    /// `PathPoint::cf_index`; `None` when the CFs are only labelled): a guard then names the
    /// contacts it waits for, and a transition makes a contact when it adds a principal contact
    /// (without them: when `dim W` grows, or a contact of the end pose starts away from it).
    /// `edge_lines` (indexed like `formations`): the lines of each CF's edge-edge principal
    /// contacts, onto which the interpolated poses are projected too ([`super::manifold`];
    /// `None`, or a CF missing: its edge-edge contacts are not projected).
    pub fn with_formations(
        path: &[PathPoint],
        formations: Option<&[Vec<PrincipalContact>]>,
        edge_lines: Option<&[Vec<EdgeEdgeLines>]>,
        norms: &Norms,
        config: &GeneratorConfig,
        cancel: &CancelToken,
    ) -> Result<Self, TaskGeneratorError> {
        if path.len() < 2 {
            return Err(TaskGeneratorError::TooFewPoses { count: path.len() });
        }
        if !(config.rate_hz.is_finite() && config.rate_hz > 0.0) {
            return Err(TaskGeneratorError::InvalidRate {
                rate: config.rate_hz,
            });
        }
        let eps = config.singular_value_threshold;
        if !(eps > 0.0 && eps < 1.0) {
            return Err(TaskGeneratorError::InvalidThreshold { threshold: eps });
        }
        let tol = config.settle_tolerance;
        if !(tol.is_finite() && tol > 0.0) {
            return Err(TaskGeneratorError::InvalidSettleTolerance { tolerance: tol });
        }
        for (field, value) in [
            ("blend_s", config.blend_s),
            ("min_segment_s", config.min_segment_s),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(TaskGeneratorError::InvalidProfile { field, value });
            }
        }
        let law = &config.closed_loop;
        law.validate()
            .map_err(|field| TaskGeneratorError::InvalidClosedLoop { field })?;
        validate_path(path)?;
        let contacts_of = |cf_index: usize| -> Result<CfContacts, TaskGeneratorError> {
            let pcs = formations.and_then(|f| f.get(cf_index));
            let pcs = pcs.map_or(&[][..], |p| p.as_slice());
            CfContacts::new(pcs).ok_or(TaskGeneratorError::TooManyPrincipalContacts {
                cf_index,
                count: pcs.len(),
            })
        };

        let lines_of = |cf_index: usize| -> &[EdgeEdgeLines] {
            edge_lines
                .and_then(|l| l.get(cf_index))
                .map_or(&[][..], |l| l.as_slice())
        };
        // The speed (m/s) at which the force loop closes an approach's gap (0: not predicted).
        let closing_speed = |approach: Option<(f64, f64)>| {
            approach.map_or(0.0, |(gap, t)| if t > 0.0 { gap / t } else { 0.0 })
        };
        // The guard of a segment into `cf_index` whose force loop closes `approach` = (gap,
        // closing time), if predicted.
        let guard_of = |cf_index: usize, approach: Option<(f64, f64)>| {
            let (gap, t) = approach.unwrap_or((0.0, 0.0));
            Ok::<_, TaskGeneratorError>(Guard {
                cf: cf_index,
                until_cf: contacts_of(cf_index)?,
                max_wait_s: law.max_wait(t),
                approach_speed: closing_speed(approach),
                gap,
            })
        };
        // A motion segment's duration: its E_kin-limited time, at least the margin times the
        // force loop's closing time of its approach, at least the shortest segment.
        let timed = |e_kin_s: f64, approach: Option<(f64, f64)>| {
            approach
                .map_or(e_kin_s, |(_, t)| e_kin_s.max(law.approach_margin * t))
                .max(config.min_segment_s)
        };
        let o = norms.reference_point.coords;
        let size = path_size(path, &norms.reference_point, norms.twist_length);
        let mut segments = Vec::with_capacity(path.len() - 1);
        let mut start_time = 0.0;
        // The CF and dim W the motion is in before each segment.
        let mut previous_cf = path[0].cf_index;
        let mut previous_dim = None;
        for (i, pair) in path.windows(2).enumerate() {
            if cancel.is_cancelled() {
                return Err(TaskGeneratorError::Cancelled);
            }
            let (a, b) = (&pair[0], &pair[1]);
            let relative = a.pose.inverse() * b.pose;
            let angle = relative.rotation.angle();
            if angle > std::f64::consts::PI - 1e-6 {
                return Err(TaskGeneratorError::StepTooLarge {
                    index: i,
                    angle_deg: angle.to_degrees(),
                });
            }
            // Eq 13 with unit time: the body twist that reaches X_{i+1} from X_i in 1 s.
            let xi = se3::log(&relative);
            let (v_b, w_b) = split(&xi);
            // Eq 16 needs t_i at the reference point in the task frame (footnote 3).
            let t_task = join(
                &(a.pose.rotation * (v_b + w_b.cross(&o))),
                &(a.pose.rotation * w_b),
            );
            if is_degenerate(&v_b, &w_b, &a.pose, norms.twist_length) {
                // X_i = X_{i+1} up to rounding: no motion, no segment (its duration would be
                // a rounding error and its scaled twist a stray setpoint).
                continue;
            }
            let energy = norms.kinetic_energy_of(&t_task);
            // Eq 16: s_t, so the E_kin-limited duration is 1/s_t; the twist of eq 14 is then
            // `xi / duration` (smaller when the time law makes the segment longer).
            let s_t = (norms.kinetic_energy / energy).sqrt();
            // The smooth profile peaks at 15/8 of the mean twist: E_kin is its peak's energy.
            let duration = profile::PEAK_RATE / s_t;

            // Eqs 19–29 from the contacts of X_{i+1} (§4.3).
            let (subspaces, (desired_wrench, scaled_potential_energy, wrench_cancelled)) =
                end_primitives(b, norms, config);

            // The closed loop's time law: an approach lasts long enough for the force loop to
            // close its gap; a transition that makes a contact is guarded.
            let approach = law.approach(&a.pose, &b.pose, &b.contacts, &desired_wrench);
            let duration = timed(duration, approach);
            let entering = segments.is_empty() && b.cf_index != previous_cf
                || segments
                    .last()
                    .is_some_and(|s: &Segment| s.cf_index != b.cf_index);
            let previous_dim = previous_dim.get_or_insert_with(|| {
                Subspaces::from_contacts(
                    &a.contacts,
                    a.pose * norms.reference_point,
                    &norms.compliance_cholesky,
                    config.singular_value_threshold,
                )
                .dim_wrench
            });
            let makes_contact = entering
                && (approach.is_some()
                    || match formations {
                        Some(f) => {
                            let before = f.get(previous_cf).map_or(&[][..], |p| p.as_slice());
                            f.get(b.cf_index)
                                .is_some_and(|now| now.iter().any(|pc| !before.contains(pc)))
                        }
                        None => subspaces.dim_wrench > *previous_dim,
                    });
            // A guarded move from free space. (From a contact, the mount's deflection under
            // the CF's wrench carries the object ahead of its pose setpoint, so it would touch
            // before the approach ends: those transitions keep the single segment.)
            let from_free_space = a.contacts.is_empty();
            if makes_contact
                && config.pose_controlled_approach
                && from_free_space
                && keeps_contacts(a, b, size)
            {
                // A guarded move: the pose-controlled approach in the CF it leaves, then the
                // guarded press at the contact pose in the new CF.
                let (a_subspaces, (a_wrench, a_potential, a_cancelled)) =
                    end_primitives(a, norms, config);
                let approach_s = profile::PEAK_RATE / s_t;
                let approach_s = approach_s.max(config.min_segment_s);
                let scale = 1.0 / approach_s;
                segments.push(Segment {
                    index: i,
                    start_time,
                    duration: approach_s,
                    start_pose: a.pose,
                    end_pose: b.pose,
                    body_twist: xi * scale,
                    twist_scale: scale,
                    cf_index: previous_cf,
                    contact_count: a.contacts.len(),
                    scaled_potential_energy: a_potential,
                    desired_wrench: a_wrench,
                    wrench_cancelled: a_cancelled,
                    subspaces: a_subspaces,
                    guard: None,
                    settle: None,
                    blend_from: None,
                    rest: false,
                    approach: true,
                    blend_within: false,
                    preload: None,
                    reference_velocity_body: (v_b + w_b.cross(&o)) * scale,
                    manifold: Manifold::between(a, b, size, lines_of(b.cf_index)),
                });
                start_time += approach_s;
                // The press: no motion; the force loop builds the new CF's wrench (and closes
                // whatever gap the pose loop's tracking left, at the loop's speed).
                let press_s = config.min_segment_s.max(config.blend_s);
                segments.push(Segment {
                    index: i,
                    start_time,
                    duration: press_s,
                    start_pose: b.pose,
                    end_pose: b.pose,
                    body_twist: Vector6::zeros(),
                    twist_scale: 0.0,
                    cf_index: b.cf_index,
                    contact_count: b.contacts.len(),
                    scaled_potential_energy,
                    desired_wrench,
                    wrench_cancelled,
                    subspaces,
                    guard: Some(Guard {
                        cf: b.cf_index,
                        until_cf: contacts_of(b.cf_index)?,
                        max_wait_s: law.max_wait(press_s),
                        approach_speed: closing_speed(approach),
                        gap: 0.0,
                    }),
                    settle: None,
                    blend_from: None,
                    rest: false,
                    approach: false,
                    blend_within: false,
                    // It starts at the contact, with the new CF's whole wrench to build.
                    preload: Some(Preload::of_step(&a_wrench, &desired_wrench)),
                    reference_velocity_body: Vector3::zeros(),
                    manifold: Manifold::EMPTY,
                });
                start_time += press_s;
                *previous_dim = subspaces.dim_wrench;
                previous_cf = b.cf_index;
                continue;
            }
            let pure_force = makes_contact
                && config.pure_force_approach
                && !from_free_space
                && angle <= TRANSLATION_ANGLE
                && keeps_contacts(a, b, size);
            if let Some((f_subspaces, (f_wrench, f_potential, f_cancelled))) = pure_force
                .then(|| approach_primitives(a, b, norms, config, holds_tolerance(size)))
                .flatten()
            {
                // The new contacts pushed as pure forces through the reference point: the
                // force loop translates the object onto them; the rest after it switches to
                // the CF's own subspaces and wrench, blended.
                let approach = law.approach(&a.pose, &b.pose, &b.contacts, &f_wrench);
                let duration = timed(profile::PEAK_RATE / s_t, approach);
                let scale = 1.0 / duration;
                let motion = Segment {
                    index: i,
                    start_time,
                    duration,
                    start_pose: a.pose,
                    end_pose: b.pose,
                    body_twist: xi * scale,
                    twist_scale: scale,
                    cf_index: b.cf_index,
                    contact_count: b.contacts.len(),
                    scaled_potential_energy: f_potential,
                    desired_wrench: f_wrench,
                    wrench_cancelled: f_cancelled,
                    subspaces: f_subspaces,
                    guard: Some(guard_of(b.cf_index, approach)?),
                    settle: None,
                    blend_from: None,
                    rest: false,
                    approach: false,
                    blend_within: false,
                    preload: None,
                    reference_velocity_body: (v_b + w_b.cross(&o)) * scale,
                    manifold: Manifold::between(a, b, size, lines_of(b.cf_index)),
                };
                let rest = Segment {
                    scaled_potential_energy,
                    desired_wrench,
                    wrench_cancelled,
                    subspaces,
                    guard: None,
                    blend_within: true,
                    preload: None,
                    ..motion.rest_after(config.min_segment_s.max(config.blend_s))
                };
                start_time += motion.duration + rest.duration;
                segments.push(motion);
                segments.push(rest);
                *previous_dim = subspaces.dim_wrench;
                previous_cf = b.cf_index;
                continue;
            }
            let guard = if makes_contact {
                Some(guard_of(b.cf_index, approach)?)
            } else {
                None
            };
            *previous_dim = subspaces.dim_wrench;
            previous_cf = b.cf_index;
            let scale = if duration > 0.0 { 1.0 / duration } else { 0.0 };

            segments.push(Segment {
                index: i,
                start_time,
                duration,
                start_pose: a.pose,
                end_pose: b.pose,
                body_twist: xi * scale,
                twist_scale: scale,
                cf_index: b.cf_index,
                contact_count: b.contacts.len(),
                scaled_potential_energy,
                desired_wrench,
                wrench_cancelled,
                subspaces,
                guard,
                settle: None,
                blend_from: None,
                rest: false,
                approach: false,
                blend_within: false,
                preload: None,
                reference_velocity_body: (v_b + w_b.cross(&o)) * scale,
                manifold: Manifold::between(a, b, size, lines_of(b.cf_index)),
            });
            start_time += duration;
        }

        if segments.is_empty() {
            // No motion at all: one still segment at the last pose, so the stream holds it.
            let b = &path[path.len() - 1];
            let (subspaces, (desired_wrench, scaled_potential_energy, wrench_cancelled)) =
                end_primitives(b, norms, config);
            segments.push(Segment {
                index: path.len() - 2,
                start_time: 0.0,
                duration: 0.0,
                start_pose: b.pose,
                end_pose: b.pose,
                body_twist: Vector6::zeros(),
                twist_scale: 0.0,
                cf_index: b.cf_index,
                contact_count: b.contacts.len(),
                scaled_potential_energy,
                desired_wrench,
                wrench_cancelled,
                subspaces,
                guard: None,
                settle: None,
                blend_from: None,
                rest: false,
                approach: false,
                blend_within: false,
                preload: None,
                reference_velocity_body: Vector3::zeros(),
                manifold: Manifold::EMPTY,
            });
        }
        if segments[0].cf_index != path[0].cf_index {
            // The start CF has no motion of its own (segment 0 already uses the contacts of
            // X_2): it rests at X_1 with its own wrench, so that the wrench builds from the
            // unloaded start before the first transition.
            let a = &path[0];
            let (subspaces, (desired_wrench, scaled_potential_energy, wrench_cancelled)) =
                end_primitives(a, norms, config);
            let start = Segment {
                index: 0,
                start_time: 0.0,
                duration: 0.0,
                start_pose: a.pose,
                end_pose: a.pose,
                cf_index: a.cf_index,
                contact_count: a.contacts.len(),
                scaled_potential_energy,
                desired_wrench,
                wrench_cancelled,
                subspaces,
                ..segments[0].clone()
            }
            .rest_after(0.0);
            segments.insert(0, start);
        }
        if !path[0].contacts.is_empty() {
            // The stream starts in contact, unloaded: the first segment builds its wrench
            // from zero.
            let w = segments[0].desired_wrench;
            segments[0].preload = Some(Preload::of_step(&Wrench::zero(w.frame, w.ref_point), &w));
        }
        let mut segments = settle_spans(segments, law, config.settle_tolerance);
        blend_transitions(&mut segments, config.blend_s);
        for s in &mut segments {
            if let Some(p) = &mut s.preload {
                // The force loop is blended in over the window starting with the segment.
                let window = s
                    .blend_from
                    .filter(|b| b.start_s == s.start_time)
                    .map_or(0.0, |b| b.window_s);
                p.duration_s = law.preload_time(PRELOAD_FACTOR, window).min(s.duration);
            }
        }
        let start_time = segments.last().map_or(0.0, |s| s.start_time + s.duration);
        let initial_cf = (
            path[0].cf_index,
            Subspaces::from_contacts(
                &path[0].contacts,
                path[0].pose * norms.reference_point,
                &norms.compliance_cholesky,
                config.singular_value_threshold,
            )
            .dim_wrench,
        );
        let duration = start_time;
        // Ticks at k/rate while k/rate < duration, then one final tick holding X_n.
        let moving_ticks = (duration * config.rate_hz).ceil();
        if !(moving_ticks >= 0.0 && moving_ticks < MAX_SETPOINTS as f64) {
            return Err(TaskGeneratorError::TooManySetpoints {
                duration_s: duration,
                rate_hz: config.rate_hz,
            });
        }
        let moving_ticks = moving_ticks as u64;
        Ok(Self {
            segments,
            initial_cf,
            norms: norms.clone(),
            config: *config,
            duration,
            setpoint_count: moving_ticks + 1,
        })
    }

    /// The same task with its interpolated poses left on their segments' screws (no
    /// projection onto the contacts, [`super::manifold`]): the baseline that benchmarks and
    /// tests compare the projection against. Every other primitive is unchanged.
    pub fn without_projection(&self) -> Self {
        let mut task = self.clone();
        for s in &mut task.segments {
            s.manifold = Manifold::EMPTY;
        }
        task
    }

    /// The segments, in path order.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// The norms the task was generated with.
    pub fn norms(&self) -> &Norms {
        &self.norms
    }

    /// The generator settings.
    pub fn config(&self) -> &GeneratorConfig {
        &self.config
    }

    /// Total duration of the motion (s).
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Number of setpoints the stream yields (including the final holding tick).
    pub fn setpoint_count(&self) -> u64 {
        self.setpoint_count
    }

    /// The contact formations in path order with the time spent in each (consecutive segments
    /// with the same CF index form one span). The CF of `X_1` comes first, with no segments
    /// and zero duration, when the first segment already moves into another CF (§4.3 uses the
    /// contacts of `X_{i+1}` for segment `i`).
    pub fn cf_spans(&self) -> Vec<CfSpan> {
        let mut spans: Vec<CfSpan> = Vec::new();
        let (cf0, dim0) = self.initial_cf;
        if self.segments.first().is_some_and(|s| s.cf_index != cf0) {
            spans.push(CfSpan {
                cf_index: cf0,
                dim_wrench: dim0,
                first_segment: 0,
                segment_count: 0,
                start_time: 0.0,
                duration: 0.0,
                rest_s: 0.0,
                guard: None,
                settle: None,
            });
        }
        for s in &self.segments {
            let motion = usize::from(!s.rest);
            let rest_s = if s.rest { s.duration } else { 0.0 };
            match spans.last_mut() {
                Some(last) if last.cf_index == s.cf_index => {
                    last.segment_count += motion;
                    last.duration += s.duration;
                    last.rest_s += rest_s;
                    last.dim_wrench = s.subspaces.dim_wrench;
                    last.settle = last.settle.or(s.settle);
                    last.guard = last.guard.or(s.guard);
                }
                _ => spans.push(CfSpan {
                    cf_index: s.cf_index,
                    dim_wrench: s.subspaces.dim_wrench,
                    first_segment: s.index,
                    segment_count: motion,
                    start_time: s.start_time,
                    duration: s.duration,
                    rest_s,
                    guard: s.guard,
                    settle: s.settle,
                }),
            }
        }
        spans
    }

    /// The setpoint with sequence number `seq`, or `None` past the end. `O(log n)`.
    pub fn setpoint(&self, seq: u64) -> Option<Setpoint> {
        if seq >= self.setpoint_count {
            return None;
        }
        let t = seq as f64 / self.config.rate_hz;
        let i = self
            .segments
            .partition_point(|s| s.start_time <= t)
            .saturating_sub(1);
        Some(self.tick(seq, t, i))
    }

    /// The setpoint stream from the first tick.
    pub fn setpoints(&self) -> Setpoints<'_> {
        self.setpoints_from(0)
    }

    /// The setpoint stream from sequence number `seq` on (resuming a stream).
    pub fn setpoints_from(&self, seq: u64) -> Setpoints<'_> {
        let t = seq as f64 / self.config.rate_hz;
        let segment = self
            .segments
            .partition_point(|s| s.start_time <= t)
            .saturating_sub(1);
        Setpoints {
            task: self,
            next: seq.min(self.setpoint_count),
            segment,
        }
    }

    /// Tick `seq` at time `t`, on segment `i` (or the final hold when `seq` is the last).
    fn tick(&self, seq: u64, t: f64, i: usize) -> Setpoint {
        let s = &self.segments[i];
        let o = self.norms.reference_point;
        if seq + 1 == self.setpoint_count {
            let last = self.segments.last().expect("at least one segment");
            return Setpoint {
                seq,
                time: t,
                segment: last.index,
                cf_index: last.cf_index,
                pose: last.end_pose,
                twist: Twist::zero(Frame::Environment, last.end_pose * o),
                wrench: last.desired_wrench,
                subspaces: last.subspaces,
                guard: None,
                settle: last.settle,
                blend: None,
            };
        }
        // Eq 17 along the segment's screw, timed by the smooth profile (see `profile`).
        let u = if s.duration > 0.0 {
            (t - s.start_time) / s.duration
        } else {
            1.0
        };
        let position = profile::position(u);
        let pose = s.start_pose * se3::exp(&(s.body_twist * (s.duration * position)));
        let rotation = pose.rotation;
        let rate = profile::rate(u);
        let angular = Vector3::new(s.body_twist[3], s.body_twist[4], s.body_twist[5]);
        let (linear, angular) = (
            rotation * s.reference_velocity_body * rate,
            rotation * angular * rate,
        );
        // Back onto the contacts of both ends (not at the planned pose itself, u = 0).
        let (pose, linear, angular) = if u > 0.0 && u < 1.0 {
            s.manifold
                .project(pose, &o, position, rate / s.duration, linear, angular)
        } else {
            (pose, linear, angular)
        };
        let twist = Twist::new(linear, angular, Frame::Environment, pose * o);
        Setpoint {
            seq,
            time: t,
            segment: s.index,
            cf_index: s.cf_index,
            pose,
            twist,
            wrench: match s.preload {
                Some(p) if t - s.start_time < p.duration_s => p.wrench,
                _ => s.desired_wrench,
            },
            subspaces: s.subspaces,
            guard: s.guard,
            settle: s.settle,
            blend: s.blend_from.and_then(|b| b.at(t)),
        }
    }

    /// The bound on the setpoint jerk over the whole stream (the largest of its segments'
    /// [`JerkBound::of_segment`]; see [`super::profile`]).
    pub fn jerk_bound(&self) -> JerkBound {
        self.segments.iter().fold(JerkBound::default(), |acc, s| {
            let angular = Vector3::new(s.body_twist[3], s.body_twist[4], s.body_twist[5]);
            acc.max(JerkBound::of_segment(
                s.reference_velocity_body.norm() * s.duration,
                angular.norm() * s.duration,
                s.duration,
            ))
        })
    }
}

/// The stream of setpoints of a [`CompliantTask`], one per tick, computed as they are taken.
#[derive(Debug, Clone)]
pub struct Setpoints<'a> {
    task: &'a CompliantTask,
    next: u64,
    segment: usize,
}

impl Iterator for Setpoints<'_> {
    type Item = Setpoint;

    fn next(&mut self) -> Option<Setpoint> {
        let task = self.task;
        if self.next >= task.setpoint_count {
            return None;
        }
        let seq = self.next;
        let t = seq as f64 / task.config.rate_hz;
        // Ticks move forward in time: advance the segment cursor past finished segments.
        while self.segment + 1 < task.segments.len()
            && task.segments[self.segment + 1].start_time <= t
        {
            self.segment += 1;
        }
        self.next += 1;
        Some(task.tick(seq, t, self.segment))
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let n = (self.task.setpoint_count - self.next) as usize;
        (n, Some(n))
    }
}

impl ExactSizeIterator for Setpoints<'_> {}
