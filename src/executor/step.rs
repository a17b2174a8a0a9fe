//! `Plant`: the per-tick step of the control loop — the hybrid controller on the last
//! measurement, one simulation step with the commanded twist, the wrench limit, CF recognition
//! and the tick's [`TelemetryRecord`]. It does no I/O and reads no clock: what the stream
//! decided for the tick comes in as a `TickInput`.

use nalgebra::Point3;

use super::config::{ExecError, ExecutorConfig};
use super::feedback::Feedback;
use super::planned::PlannedCf;
use super::telemetry::{TelemetryCf, TelemetryRecord};
use crate::contact::{ContactScene, classify};
use crate::control::HybridController;
use crate::se3::{Frame, Twist, Wrench};
use crate::sim::{SimOutput, SimWorld};
use crate::task_generator::Setpoint;

/// What the stream side decided for one tick.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TickInput<'a> {
    /// Tick number, 0-based.
    pub tick: u64,
    /// The setpoint in use (its sequence number, CF and subspaces go into the record).
    pub current: &'a Setpoint,
    /// What the controller tracks this tick: `current` at the stream clock, or held.
    pub setpoint: Setpoint,
    /// Whether a hold holds the setpoint.
    pub held: bool,
    /// Whether the arm is commanded zero twist (watchdog, lost connection).
    pub stopped: bool,
    /// Whether the stream is connected.
    pub connected: bool,
}

/// The controller and the simulated world it drives.
#[derive(Debug)]
pub(crate) struct Plant<'a> {
    scene: &'a ContactScene,
    /// The run's planned CFs (every plan's, after a replan).
    planned: Vec<PlannedCf>,
    controller: HybridController,
    world: SimWorld,
    meas: SimOutput,
    dt: f64,
    wrench_limit: f64,
    push: Option<super::config::Push>,
    recognise_every: u64,
    feedback: Feedback,
    /// `E⁻¹`: the simulated fixed model's frame from the environment's (identity unless
    /// [`crate::sim::SimConfig::fixed_offset`] is set), for the ground-truth classification.
    truth_frame: crate::se3::Pose,
}

impl<'a> Plant<'a> {
    /// The world of `config.sim` with the object at `first`'s pose (or at
    /// `config.start_pose`, a resumed run's), one still tick of `dt` (s)
    /// run, and a controller with `config.gains` working through the simulated mount's `K_c`.
    pub(crate) fn new(
        scene: &'a ContactScene,
        planned: &'a [PlannedCf],
        config: &ExecutorConfig,
        first: &Setpoint,
        dt: f64,
    ) -> Result<Self, ExecError> {
        let mut world = SimWorld::with_object_at(
            scene.moving(),
            scene.fixed(),
            config.start_pose.unwrap_or(first.pose),
            &config.sim,
        )?;
        let controller = HybridController::new(config.gains, world.mount().stiffness())
            .map_err(|e| ExecError::Config(e.to_string()))?;
        let meas = world.step(&Twist::zero(Frame::Environment, Point3::origin()), dt)?;
        let feedback = Feedback::new(
            scene,
            planned,
            world.mount().stiffness(),
            config.recognition_graph.as_deref(),
        );
        Ok(Self {
            feedback,
            truth_frame: config.sim.fixed_offset.pose().inverse(),
            scene,
            planned: planned.to_vec(),
            controller,
            world,
            meas,
            dt,
            wrench_limit: config.wrench_limit,
            push: config.push,
            recognise_every: config.recognise_every.max(1),
        })
    }

    /// The recogniser from measurements and its scoring ([`super::feedback`]).
    pub(crate) fn feedback(&self) -> &Feedback {
        &self.feedback
    }

    /// Takes a new plan: `planned` (the run's CFs, the new plan's from `from` on) for the
    /// matching and the recogniser, which tests against the fixed model at `fixed_pose`.
    pub(crate) fn extend_plan(
        &mut self,
        planned: &[PlannedCf],
        from: usize,
        fixed_pose: Option<&crate::se3::Pose>,
    ) {
        self.planned = planned.to_vec();
        self.feedback
            .extend_plan(self.scene, planned, from, fixed_pose);
    }

    /// The object pose measured last (environment frame, the object's reference point): what
    /// the controller compares its setpoint's pose with.
    pub(crate) fn measured_pose(&self) -> crate::se3::Pose {
        self.meas.measured_pose
    }

    /// Simulated time (s) of the last measurement.
    pub(crate) fn time(&self) -> f64 {
        self.meas.time
    }

    /// One tick: control on the last measurement, one simulation step, the wrench limit (the
    /// arm is stopped and the run aborted above it), recognition (every tick while held,
    /// otherwise every `recognise_every`-th), and the record.
    pub(crate) fn step(&mut self, input: TickInput<'_>) -> Result<TelemetryRecord, ExecError> {
        let TickInput {
            tick,
            current,
            setpoint,
            held,
            stopped,
            connected,
        } = input;
        let out = self.controller.step(
            &setpoint,
            &self.meas.measured_pose,
            &self.meas.measured_wrench,
        )?;
        let zero = Twist::zero(Frame::Environment, out.twist.ref_point);
        let command = if stopped { zero } else { out.twist };
        let meas = match self.push.filter(|p| {
            let t = self.meas.time;
            t >= p.t && t < p.t + p.duration
        }) {
            // The push moves the flange on top of the command (the record keeps the command).
            Some(p) => {
                let at = Point3::from(self.meas.measured_pose.translation.vector);
                let total = command.reduced_to(at).to_vector()
                    + crate::se3::Vector6::from_row_slice(&p.twist);
                let pushed = Twist::from_vector(&total, Frame::Environment, at);
                self.world.step(&pushed, self.dt)?
            }
            None => self.world.step(&command, self.dt)?,
        };
        self.meas = meas;

        let force = meas.measured_wrench.force.norm();
        if force > self.wrench_limit {
            let _ = self.world.step(&zero, self.dt);
            return Err(ExecError::WrenchLimit {
                force,
                limit: self.wrench_limit,
                t: meas.time,
                seq: current.seq,
            });
        }

        let (achieved, matches) = if held || tick.is_multiple_of(self.recognise_every) {
            // The true CF is between the object and the fixed model where it really is.
            let c = classify(self.scene, &(self.truth_frame * meas.measured_pose))?;
            let m = self.planned.get(current.cf_index).map(|p| p.matches(&c.cf));
            let label = c.cf.label(self.scene.moving(), self.scene.fixed());
            // The true-pose CF is only the ground truth the measurement-based recogniser is
            // scored against.
            self.feedback.observe(&meas, Some((&c.cf, &label)));
            let cf_index = match m {
                Some(true) => Some(current.cf_index),
                _ => self
                    .planned
                    .iter()
                    .position(|p| p.formation.as_ref() == Some(&c.cf)),
            };
            let achieved = TelemetryCf {
                cf_index,
                label,
                pcs: Some(c.cf),
            };
            (Some(achieved), m)
        } else {
            self.feedback.observe(&meas, None);
            (None, None)
        };
        let planned_cf = match self.planned.get(current.cf_index) {
            Some(p) => TelemetryCf {
                cf_index: Some(current.cf_index),
                label: p.label.clone(),
                pcs: p.formation.clone(),
            },
            None => TelemetryCf {
                cf_index: Some(current.cf_index),
                label: String::new(),
                pcs: None,
            },
        };

        let r = current.subspaces.ref_point;
        let w_d = current.wrench.reduced_to(r);
        let e_w = out.wrench_error_in_w.reduced_to(r);
        let in_w = Wrench::from_vector(&(w_d.to_vector() - e_w.to_vector()), w_d.frame, r);
        Ok(TelemetryRecord {
            header: crate::se3::Header::task(meas.time),
            tick,
            seq: current.seq,
            t: meas.time,
            setpoint_t: setpoint.time,
            planned_cf,
            achieved_cf: achieved,
            achieved_matches: matches,
            pose: meas.measured_pose,
            twist: meas.measured_twist.reduced_to(r),
            wrench: meas.measured_wrench.reduced_to(r),
            desired_wrench: w_d,
            wrench_in_w: in_w,
            wrench_error_in_w: e_w,
            desired_twist: setpoint.twist.reduced_to(r),
            pose_error: out.pose_error,
            command,
            penetration: meas.penetration,
            contact_count: meas.contact_count,
            stopped,
            guarded: held,
            connected,
        })
    }
}
