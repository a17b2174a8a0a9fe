//! [`TelemetryRecord`]: what the executor reports for each control tick.

use serde::{Deserialize, Serialize};

use crate::contact::ContactFormation;
use crate::se3::{Header, Pose, Twist, Wrench};

/// One control tick, in the same layout as a setpoint: a ROS-style `Header` (`stamp` = `t`,
/// `frame_id` = the task frame), the pose as `{position, orientation: {x, y, z, w}}`, twists
/// as `{linear, angular, frame, ref_point}` and wrenches as `{force, torque, frame, ref_point}`
/// (environment on object). The measured and desired twists and wrenches are reduced to the
/// setpoint's working point (`subspaces.ref_point`), each carrying it.
///
/// `cfplan execute` posts these (every field) to `POST /v1/executions/{id}/telemetry`, and
/// `GET /v1/executions/{id}/telemetry` serves the records as posted (OpenAPI schema
/// `TelemetryRecord`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct TelemetryRecord {
    /// `stamp` = `t` (simulated time, s), `frame_id` = the task frame.
    pub header: Header,
    /// Tick number, 0-based, unique in the run (a held setpoint repeats `seq`, not `tick`).
    pub tick: u64,
    /// Sequence number of the setpoint used.
    pub seq: u64,
    /// Simulated time (s).
    pub t: f64,
    /// The setpoint's time (s): lags `t` while a setpoint is held.
    pub setpoint_t: f64,
    /// The planned CF (the setpoint's `cf`), typed.
    pub planned_cf: TelemetryCf,
    /// The CF recognised at the simulated pose, in the same form; `None` on ticks where
    /// recognition was not run (it is throttled: `ExecutorConfig::recognise_every`).
    pub achieved_cf: Option<TelemetryCf>,
    /// Whether the recognised CF is the planned one (when recognition ran).
    pub achieved_matches: Option<bool>,
    /// Measured object pose (the object frame in the task frame).
    #[serde(with = "crate::se3::pose_serde")]
    #[schema(value_type = crate::api::PoseDoc)]
    pub pose: Pose,
    /// Measured twist.
    #[schema(value_type = crate::api::TwistDoc)]
    pub twist: Twist,
    /// Measured wrench.
    #[schema(value_type = crate::api::WrenchDoc)]
    pub wrench: Wrench,
    /// Desired wrench `w_d`.
    #[schema(value_type = crate::api::WrenchDoc)]
    pub desired_wrench: Wrench,
    /// Measured wrench projected in `W` (`w_d − P_W (w_d − w_m)`).
    #[schema(value_type = crate::api::WrenchDoc)]
    pub wrench_in_w: Wrench,
    /// `P_W (w_d − w_m)`.
    #[schema(value_type = crate::api::WrenchDoc)]
    pub wrench_error_in_w: Wrench,
    /// Desired twist `t_d`.
    #[schema(value_type = crate::api::TwistDoc)]
    pub desired_twist: Twist,
    /// Pose error `t_Δ` (eq 34).
    #[schema(value_type = crate::api::TwistDoc)]
    pub pose_error: Twist,
    /// The commanded twist.
    #[schema(value_type = crate::api::TwistDoc)]
    pub command: Twist,
    /// Deepest penetration of the simulated contact (m).
    pub penetration: f64,
    /// Active contact points in the simulation.
    pub contact_count: usize,
    /// The arm was stopped this tick (watchdog or lost connection).
    pub stopped: bool,
    /// A guarded transition held the setpoint this tick.
    pub guarded: bool,
    /// The setpoint stream was connected.
    pub connected: bool,
}

impl TelemetryRecord {
    /// The index of the planned CF in the task's `contact_formations` (every record the
    /// executor writes has it; 0 for a record without one).
    pub fn planned_index(&self) -> usize {
        self.planned_cf.cf_index.unwrap_or_default()
    }
}

/// A contact formation in a telemetry record, typed as in the task summary's CFs
/// (`CfSummary`): its index among the task's CFs, its label and its principal contacts
/// `{kind, moving, fixed}` with feature ids.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct TelemetryCf {
    /// Index into the task's `contact_formations`: always for `planned_cf`; for `achieved_cf`
    /// the planned CF it is (the current one first), `null` when it is none of them.
    pub cf_index: Option<usize>,
    /// Its label (principal contacts with face names, or an explicit path's free text).
    pub label: String,
    /// Its principal contacts; `null` for an explicit path's CF known only by its label.
    #[schema(value_type = Option<Vec<crate::api::PrincipalContactDoc>>)]
    pub pcs: Option<ContactFormation>,
}

/// A record of tick `tick` (setpoint `tick`, at `0.01 tick` s), at rest at the identity pose.
#[cfg(test)]
pub(crate) fn test_record(tick: u64) -> TelemetryRecord {
    let zero = Twist::zero(crate::se3::Frame::Environment, nalgebra::Point3::origin());
    let rest = Wrench::zero(crate::se3::Frame::Environment, nalgebra::Point3::origin());
    TelemetryRecord {
        header: Header::task(tick as f64 * 0.01),
        tick,
        seq: tick,
        t: tick as f64 * 0.01,
        setpoint_t: tick as f64 * 0.01,
        planned_cf: TelemetryCf {
            cf_index: Some(0),
            label: String::new(),
            pcs: None,
        },
        achieved_cf: None,
        achieved_matches: None,
        pose: Pose::identity(),
        twist: zero,
        wrench: rest,
        desired_wrench: rest,
        wrench_in_w: rest,
        wrench_error_in_w: rest,
        desired_twist: zero,
        pose_error: zero,
        command: zero,
        penetration: 0.0,
        contact_count: 0,
        stopped: false,
        guarded: false,
        connected: true,
    }
}
