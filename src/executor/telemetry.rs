//! [`TelemetryRecord`]: what the executor reports for each control tick.

use serde::{Deserialize, Serialize};

use crate::se3::Pose;

/// One control tick. Vectors are 6-vectors in the environment frame at the setpoint's working
/// point (`subspaces.ref_point`): wrenches `[fx, fy, fz, τx, τy, τz]` (environment on object),
/// twists `[vx, vy, vz, ωx, ωy, ωz]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TelemetryRecord {
    /// Tick number, 0-based, unique in the run (a held setpoint repeats `seq`, not `tick`).
    pub tick: u64,
    /// Sequence number of the setpoint used.
    pub seq: u64,
    /// Simulated time (s).
    pub t: f64,
    /// The setpoint's time (s): lags `t` while a setpoint is held.
    pub setpoint_t: f64,
    /// Index of the planned CF (the setpoint's `cf`).
    pub planned_cf: usize,
    /// The CF recognised at the simulated pose, as `{kind(a,b), …}`; `None` on ticks where
    /// recognition was not run (it is throttled, see [`super::ExecutorConfig::recognise_every`]).
    pub achieved_cf: Option<String>,
    /// Whether the recognised CF is the planned one (when recognition ran).
    pub achieved_matches: Option<bool>,
    /// Measured object pose.
    #[serde(with = "crate::se3::pose_serde")]
    pub pose: Pose,
    /// Measured twist.
    pub twist: [f64; 6],
    /// Measured wrench.
    pub wrench: [f64; 6],
    /// Desired wrench `w_d`.
    pub desired_wrench: [f64; 6],
    /// Measured wrench projected in `W` (`w_d − P_W (w_d − w_m)`).
    pub wrench_in_w: [f64; 6],
    /// `P_W (w_d − w_m)`.
    pub wrench_error_in_w: [f64; 6],
    /// Desired twist `t_d`.
    pub desired_twist: [f64; 6],
    /// Pose error `t_Δ`.
    pub pose_error: [f64; 6],
    /// The commanded twist.
    pub command: [f64; 6],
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

pub(crate) fn arr(v: &nalgebra::Vector6<f64>) -> [f64; 6] {
    [v[0], v[1], v[2], v[3], v[4], v[5]]
}

/// A record of tick `tick` (setpoint `tick`, at `0.01 tick` s), at rest at the identity pose.
#[cfg(test)]
pub(crate) fn test_record(tick: u64) -> TelemetryRecord {
    TelemetryRecord {
        tick,
        seq: tick,
        t: tick as f64 * 0.01,
        setpoint_t: tick as f64 * 0.01,
        planned_cf: 0,
        achieved_cf: None,
        achieved_matches: None,
        pose: Pose::identity(),
        twist: [0.0; 6],
        wrench: [0.0; 6],
        desired_wrench: [0.0; 6],
        wrench_in_w: [0.0; 6],
        wrench_error_in_w: [0.0; 6],
        desired_twist: [0.0; 6],
        pose_error: [0.0; 6],
        command: [0.0; 6],
        penetration: 0.0,
        contact_count: 0,
        stopped: false,
        guarded: false,
        connected: true,
    }
}
