//! Closed-loop feedback in the executor (issue 15): the CF is recognised from what a real
//! controller measures ([`crate::recognition`]), not from the simulated true pose; the true-pose
//! classification ([`crate::contact::classify`]) is kept only as the simulator's ground truth,
//! to score the recogniser.
//!
//! Per tick the executor estimates the object pose from the kinematic pose `N = F·G` and the
//! filtered wrench through the mount's compliance ([`estimate_pose`]) and updates a
//! [`Recogniser`] over the task's contact state graph ([`ExecutorConfig::recognition_graph`],
//! its arcs the transitions) with the planned CFs and free space (the planned path's
//! consecutive CFs are arcs too; without the graph, they are the only candidates).
//!
//! [`ExecutorConfig::recognition_graph`]: super::ExecutorConfig::recognition_graph The run summary's [`RecognitionReport`] gives, per true CF, the fraction of
//! ticks where the recognised CF was the true one, counted from [`RECOGNITION_GRACE`] after the
//! true CF started, and the latency of each transition.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::planned::PlannedCf;
use super::refit::{Grid, RunningRefit, SAMPLE_PERIOD};
use crate::contact::{ContactFormation, ContactScene};
use crate::estimation::{OffsetEstimate, OffsetEstimator, Trim};
use crate::recognition::{
    CandidateGraph, Measurement, Recogniser, RecognitionConfig, estimate_pose,
};
use crate::se3::{Matrix6, Pose};
use crate::sim::SimOutput;

/// Ticks in the first this-many seconds (simulated) of a true CF are not scored: the filtered
/// wrench needs that long to show a contact change (issue 15's counting rule).
pub const RECOGNITION_GRACE: f64 = 0.1;

/// Recognition accuracy for one true CF.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CfRecognition {
    /// The CF's label.
    pub label: String,
    /// Whether it is one of the planned CFs.
    pub planned: bool,
    /// Ticks scored (in it for at least [`RECOGNITION_GRACE`]).
    pub ticks: u64,
    /// Of those, ticks where the recognised CF was the true one.
    pub correct: u64,
    /// `correct / ticks` (NaN-free: 0 when no tick was scored).
    pub accuracy: f64,
}

/// A contact sample is taken only while the recognised CF's probability is above this. Not
/// near 1: with the whole contact state graph as candidates, a CF and the coarser CFs it
/// contains (an edge of a face on the same face) often explain the data alike and share the
/// belief, and every one of them is a valid set of contacts for the estimate.
pub const SAMPLE_CERTAINTY: f64 = 0.6;

/// At most this many contact samples are kept for the offset estimate (a ring).
pub const MAX_SAMPLES: usize = 4000;

/// The fixed model's offset as estimated from the run's contact data ([`crate::estimation`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EstimatedOffset {
    /// Translation (m), environment frame.
    pub translation: [f64; 3],
    /// Rotation vector (degrees) about the fixed model's frame origin.
    pub rotation_deg: [f64; 3],
    /// RMS contact residual (m) at the estimate.
    pub rms_residual: f64,
    /// RMS contact residual (m) with the nominal model.
    pub rms_residual_nominal: f64,
    /// How many of the six offset directions the contact data fixes.
    pub observable: usize,
    /// The samples used.
    pub samples: usize,
}

/// One change of the true CF, and how long the recogniser took to follow it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TransitionLatency {
    /// The CF entered.
    pub to_cf: String,
    /// When (s, simulated) the true CF changed.
    pub t: f64,
    /// Time (s) until the recogniser first reported it; `None` if it never did while the CF
    /// lasted.
    pub latency: Option<f64>,
}

/// How well the recogniser did over a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RecognitionReport {
    /// The candidate CFs, in path order (free space last when not planned).
    pub candidates: Vec<String>,
    /// Per true CF (in order of first appearance), the accuracy.
    pub per_cf: Vec<CfRecognition>,
    /// Over all scored ticks.
    pub overall_accuracy: f64,
    /// Every change of the true CF that lasted at least [`RECOGNITION_GRACE`] (short-lived
    /// flickers are left out).
    pub transitions: Vec<TransitionLatency>,
    /// When (s, simulated) each running offset refit was asked for: on a grid of simulated
    /// time (every 0.25 s until a refit is accepted, then every 1 s), whatever the control
    /// rate.
    #[serde(default)]
    pub refits: Vec<f64>,
}

/// Contact samples needed before the fitted fixed-model pose is used for a replan.
pub const MIN_CORRECTION_SAMPLES: usize = 100;

/// The full fit made for a replan request uses at most about this many of the samples (every
/// k-th), trimmed of outliers.
pub const CORRECTION_SAMPLES: usize = 1000;

/// Contact samples needed before the running estimate is refitted.
pub const MIN_RUNNING_SAMPLES: usize = 20;

/// The running estimate is used (by the recogniser) only when its RMS contact residual is
/// below this (m): a fit of samples from misrecognised CFs is not. Measured on the paper task
/// with the noisy sensor: 0.013 mm with the right CFs' samples; 0.4 mm and growing with
/// samples of a face-face contact that was really an edge on the face (the large offset).
pub const RUNNING_FIT_RMS: f64 = 2e-4;

/// The recogniser's pose gate (m) once the running estimate is used: a candidate whose
/// contacts are farther than this from the estimated pose, against the corrected model, is
/// gated out ([`Recogniser::set_gate`]); widened to [`GATE_RMS_FACTOR`] × the fit's RMS
/// residual when that is larger.
pub const GATE_MIN: f64 = 3e-3;

/// See [`GATE_MIN`].
pub const GATE_RMS_FACTOR: f64 = 4.0;

/// The recogniser over `candidates`, starting on `initial` (`None`, logged, when
/// it cannot be built).
fn recogniser(
    scene: &ContactScene,
    candidates: &CandidateGraph,
    initial: Option<usize>,
) -> Option<Recogniser> {
    if candidates.formations.is_empty() {
        return None;
    }
    Recogniser::new(
        &candidates.formations,
        &candidates.arcs,
        scene.moving(),
        scene.fixed(),
        initial,
        RecognitionConfig::default(),
    )
    .map_err(|e| tracing::warn!(error = %e, "CF recognition off"))
    .ok()
}

/// The truth segment being scored.
#[derive(Debug, Clone)]
struct Segment {
    cf: ContactFormation,
    label: String,
    since: f64,
    latency: Option<f64>,
    /// Whether it is a transition (not the run's first CF).
    transition: bool,
}

/// The recogniser and its scoring. See the [module docs](self).
#[derive(Debug)]
pub(crate) struct Feedback {
    recogniser: Option<Recogniser>,
    compliance: Matrix6,
    planned_labels: Vec<String>,
    segment: Option<Segment>,
    scores: BTreeMap<String, (u64, u64)>,
    order: Vec<String>,
    transitions: Vec<TransitionLatency>,
    estimator: Option<OffsetEstimator>,
    /// When contact samples are taken (simulated time, [`SAMPLE_PERIOD`]).
    sampling: Grid,
    /// The running refit's schedule and the refit in flight ([`super::refit`]).
    refit: RunningRefit,
    /// The candidates and the arcs between them (kept to extend them on a replan).
    candidates: CandidateGraph,
    /// The object pose estimated from the last measurement.
    last_pose: Option<Pose>,
    /// The running estimate of the fixed model's pose the recogniser tests against, and the
    /// pose gate it sets (`None`: the nominal model, no gate).
    running: Option<(Pose, f64)>,
}

impl Feedback {
    /// A recogniser over the candidates `graph` (the task's contact state graph; `None`: none)
    /// together with the planned CFs of `planned` (and free space) in `scene`, for a mount of
    /// stiffness `stiffness` (`K_c`). Without formations (free-text labels) or with a singular
    /// stiffness there is nothing to recognise: the report is then `None`.
    pub(crate) fn new(
        scene: &ContactScene,
        planned: &[PlannedCf],
        stiffness: &Matrix6,
        graph: Option<&CandidateGraph>,
    ) -> Self {
        let typed: Vec<&ContactFormation> = planned
            .iter()
            .filter_map(|p| p.formation.as_ref())
            .collect();
        let mut candidates = graph.cloned().unwrap_or_default();
        if typed.is_empty() {
            candidates = CandidateGraph::default();
        } else if candidates.formations.is_empty() {
            candidates = CandidateGraph::from_parts(Vec::new(), Vec::new());
        }
        let path = candidates.add_path(typed.iter().copied());
        let initial = path.first().copied();
        let estimator = OffsetEstimator::with_capacity(
            &candidates.formations,
            scene.moving(),
            scene.fixed(),
            MAX_SAMPLES,
        )
        .ok();
        let compliance = stiffness.try_inverse();
        let recogniser = compliance.and_then(|_| recogniser(scene, &candidates, initial));
        Self {
            candidates,
            last_pose: None,
            running: None,
            recogniser,
            compliance: compliance.unwrap_or_else(Matrix6::zeros),
            planned_labels: planned.iter().map(|p| p.label.clone()).collect(),
            segment: None,
            scores: BTreeMap::new(),
            order: Vec::new(),
            transitions: Vec::new(),
            estimator,
            sampling: Grid::new(),
            refit: RunningRefit::new(),
        }
    }

    /// One tick: recognise from `out`'s measurements (kinematic pose, filtered wrench and
    /// twist; not its true pose), and score against `truth` (the CF at the true pose, when it
    /// was classified this tick, with its label).
    pub(crate) fn observe(&mut self, out: &SimOutput, truth: Option<(&ContactFormation, &str)>) {
        let Some(rec) = &mut self.recogniser else {
            return;
        };
        let m = Measurement {
            pose: estimate_pose(&out.nominal_pose, &out.measured_wrench, &self.compliance),
            wrench: out.measured_wrench,
            twist: out.measured_twist,
        };
        self.last_pose = Some(m.pose);
        let Ok(i) = rec.update(&m) else { return };
        let t = out.time;
        if self.sampling.due(t, SAMPLE_PERIOD)
            && rec.probability(i) > SAMPLE_CERTAINTY
            && let Some(est) = &mut self.estimator
        {
            let _ = est.add(i, &m.pose);
        }
        // The refit asked for REFIT_LATENCY ago is applied now; a new one may start (off this
        // thread, on the simulated-time schedule of `super::refit`).
        if let Some(answer) = self.refit.take_answer(t) {
            let accepted = answer.is_ok_and(|e| self.apply_refit(&e));
            self.refit.set_accepted(t, accepted);
        }
        if let Some(est) = &self.estimator {
            let from = self.running.map_or_else(Pose::identity, |(p, _)| p);
            self.refit.maybe_start(t, est, &from, MIN_RUNNING_SAMPLES);
        }
        let Some((cf, label)) = truth else { return };
        if self.segment.as_ref().is_none_or(|s| &s.cf != cf) {
            if let Some(old) = self.segment.take() {
                self.close(old, t);
            }
            self.segment = Some(Segment {
                cf: cf.clone(),
                label: label.to_owned(),
                since: t,
                latency: None,
                transition: !self.order.is_empty(),
            });
            if !self.scores.contains_key(label) {
                self.scores.insert(label.to_owned(), (0, 0));
                self.order.push(label.to_owned());
            }
        }
        let right = self
            .recogniser
            .as_ref()
            .is_some_and(|r| r.candidate(i).formation() == cf);
        let Some(seg) = &mut self.segment else { return };
        if right && seg.latency.is_none() {
            seg.latency = Some(t - seg.since);
        }
        if t - seg.since >= RECOGNITION_GRACE - 1e-9
            && let Some(s) = self.scores.get_mut(label)
        {
            s.0 += 1;
            s.1 += u64::from(right);
        }
    }

    /// Applies the running refit `e` (warm-started, trimmed, on a subsample; made on the
    /// refit thread): when it fits the contact samples well ([`RUNNING_FIT_RMS`]) and better
    /// than the nominal model, the recogniser tests against the fixed model there, with the
    /// pose gate ([`GATE_MIN`]) on; when it no longer fits, the recogniser is back on the
    /// nominal model, ungated. Returns whether it was accepted.
    fn apply_refit(&mut self, e: &OffsetEstimate) -> bool {
        let Some(rec) = &mut self.recogniser else {
            return false;
        };
        tracing::debug!(
            rejected = e.rejected,
            rms = e.rms_residual,
            nominal = e.rms_residual_nominal,
            observable = e.observable,
            samples = e.samples,
            translation = ?e.translation,
            rotation_deg = ?e.rotation_deg,
            "running offset refit"
        );
        if !(e.rms_residual < RUNNING_FIT_RMS && e.rms_residual <= e.rms_residual_nominal) {
            // The samples no longer fit one pose of the model (a CF misrecognised): back to the
            // nominal model without a gate, rather than gate every candidate out against a
            // model fitted to wrong contacts.
            if self.running.take().is_some() {
                rec.set_fixed_pose(&Pose::identity());
                rec.set_gate(f64::INFINITY);
                tracing::info!(
                    rms = e.rms_residual,
                    "the contact samples no longer fit: the recogniser is back on the nominal model"
                );
            }
            return false;
        }
        let gate = GATE_MIN.max(GATE_RMS_FACTOR * e.rms_residual);
        rec.set_fixed_pose(&e.pose);
        rec.set_gate(gate);
        if self.running.is_none() {
            tracing::info!(
                translation = ?e.translation,
                rotation_deg = ?e.rotation_deg,
                rms = e.rms_residual,
                samples = e.samples,
                observable = e.observable,
                "the recogniser tests against the fitted fixed model from now on"
            );
        }
        self.running = Some((e.pose, gate));
        true
    }

    /// The running estimate of the fixed model's pose the recogniser tests against (`None`:
    /// the nominal model). It may leave directions no contact has fixed yet at their nominal
    /// value.
    pub(crate) fn running_fixed_pose(&self) -> Option<Pose> {
        self.running.map(|(p, _)| p)
    }

    /// Ends the truth segment `seg` at time `t`: a transition that lasted long enough is kept.
    fn close(&mut self, seg: Segment, t: f64) {
        if seg.transition && t - seg.since >= RECOGNITION_GRACE - 1e-9 {
            self.transitions.push(TransitionLatency {
                to_cf: seg.label,
                t: seg.since,
                latency: seg.latency,
            });
        }
    }

    /// The CF recognised at the last measurement (`None` when recognition is off).
    pub(crate) fn recognised(&self) -> Option<&ContactFormation> {
        let rec = self.recogniser.as_ref()?;
        Some(rec.candidate(rec.recognised()).formation())
    }

    /// The object pose estimated from the last measurement.
    pub(crate) fn last_pose(&self) -> Option<Pose> {
        self.last_pose
    }

    /// The fixed model's pose `E` fitted to the contact samples so far, when the samples fix
    /// all six directions and fit better than the nominal model (else `None`: plan with the
    /// nominal model).
    pub(crate) fn fixed_correction(&self) -> Option<Pose> {
        let e = self
            .estimator
            .as_ref()?
            .subsample(CORRECTION_SAMPLES)
            .estimate_trimmed(30, &Trim::default())
            .ok()?;
        (e.observable == 6
            && e.samples >= MIN_CORRECTION_SAMPLES
            && e.rms_residual < e.rms_residual_nominal)
            .then_some(e.pose)
    }

    /// Takes a new plan: its CFs (`planned`, the run's CFs of every plan, the new plan's from
    /// `from` on) become candidates too, with arcs along the new plan and from the CF
    /// recognised now to its first; the recogniser keeps its belief on the CF recognised now
    /// and tests against the fixed model at `fixed_pose` (the corrected model the new plan was
    /// made with). The scores and the contact samples are kept.
    pub(crate) fn extend_plan(
        &mut self,
        scene: &ContactScene,
        planned: &[PlannedCf],
        from: usize,
        fixed_pose: Option<&Pose>,
    ) {
        let Some(rec) = &self.recogniser else { return };
        let now = rec.recognised();
        let before = self.candidates.formations.len();
        let new_path: Vec<&ContactFormation> = std::iter::once(&self.candidates.formations[now])
            .chain(
                planned[from.min(planned.len())..]
                    .iter()
                    .filter_map(|p| p.formation.as_ref()),
            )
            .collect();
        let mut grown = self.candidates.clone();
        grown.add_path(new_path);
        self.candidates = grown;
        self.planned_labels = planned.iter().map(|p| p.label.clone()).collect();
        if let Some(est) = &mut self.estimator
            && est
                .extend(
                    &self.candidates.formations[before..],
                    scene.moving(),
                    scene.fixed(),
                )
                .is_err()
        {
            self.estimator = None;
        }
        if let Some(mut r) = recogniser(scene, &self.candidates, Some(now)) {
            if let Some((e, gate)) = self.running {
                r.set_fixed_pose(&e);
                r.set_gate(gate);
            }
            if let Some(e) = fixed_pose {
                r.set_fixed_pose(e);
            }
            self.recogniser = Some(r);
        }
    }

    /// The fixed model's offset fitted to the contact samples so far (`None` without samples).
    pub(crate) fn estimated_offset(&self) -> Option<EstimatedOffset> {
        let e = self
            .estimator
            .as_ref()?
            .estimate_trimmed(30, &Trim::default())
            .ok()?;
        Some(EstimatedOffset {
            translation: e.translation.into(),
            rotation_deg: e.rotation_deg.into(),
            rms_residual: e.rms_residual,
            rms_residual_nominal: e.rms_residual_nominal,
            observable: e.observable,
            samples: e.samples,
        })
    }

    /// The report so far (`None` when recognition is off).
    pub(crate) fn report(&self) -> Option<RecognitionReport> {
        let rec = self.recogniser.as_ref()?;
        let mut transitions = self.transitions.clone();
        if let Some(seg) = &self.segment
            && seg.transition
        {
            transitions.push(TransitionLatency {
                to_cf: seg.label.clone(),
                t: seg.since,
                latency: seg.latency,
            });
        }
        let per_cf: Vec<CfRecognition> = self
            .order
            .iter()
            .map(|label| {
                let (ticks, correct) = self.scores[label];
                CfRecognition {
                    label: label.clone(),
                    planned: self.planned_labels.contains(label),
                    ticks,
                    correct,
                    accuracy: if ticks == 0 {
                        0.0
                    } else {
                        correct as f64 / ticks as f64
                    },
                }
            })
            .collect();
        let (n, c) = per_cf
            .iter()
            .fold((0, 0), |(n, c), r| (n + r.ticks, c + r.correct));
        Some(RecognitionReport {
            candidates: (0..rec.len())
                .map(|i| rec.candidate(i).label().to_owned())
                .collect(),
            per_cf,
            overall_accuracy: if n == 0 { 0.0 } else { c as f64 / n as f64 },
            transitions,
            refits: self.refit.requests().to_vec(),
        })
    }
}
