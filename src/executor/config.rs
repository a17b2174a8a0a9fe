//! [`ExecutorConfig`]: how the executor runs; [`ExecError`]: why a run stopped early.

use std::time::Duration;

use crate::control::ControllerGains;
use crate::sim::SimConfig;

/// How the executor runs.
#[derive(Debug, Clone)]
pub struct ExecutorConfig {
    /// Control rate (Hz); default 100 (the paper's). `None` in the CLI means the task's rate.
    pub rate_hz: f64,
    /// Hold the rate in wall-clock time (sleep to each tick's deadline); otherwise as fast as
    /// possible.
    pub realtime: bool,
    /// Largest measured contact force (N) before the run is aborted. Default 500.
    pub wrench_limit: f64,
    /// Late ticks tolerated before the watchdog stops the arm. Default 2.
    pub watchdog_ticks: u32,
    /// In fast mode, how long a tick waits for its setpoint before it counts as late.
    /// Default 10 ms.
    pub fast_wait: Duration,
    /// Run CF recognition every n-th tick (and every tick while a hold holds). Default 1:
    /// every tick.
    pub recognise_every: u64,
    /// Longest wait for the stream's first setpoint, for a lost stream to come back, and for a
    /// connected stream that has stopped sending (wall clock); then the run is aborted.
    pub stream_timeout: Duration,
    /// The simulated world, with the mount's stiffness `K_c`.
    pub sim: SimConfig,
    /// The controller's gains. Its `C_c = K_c⁻¹` is not among them: the executor takes `K_c`
    /// from the simulated mount ([`SimConfig::mount_stiffness`]), so the two cannot disagree.
    pub gains: ControllerGains,
    /// Time after a CF is entered that is left out of its "settled" RMS figures (s). Default 1.
    pub settle_time: f64,
    /// The wrench error (N, force part projected in W) below which the run summary counts a
    /// CF as settled (its "settled" RMS figures; the loop's holds use the stream's own
    /// [`Settle`](crate::task_generator::Settle) tolerance). Default 1 N.
    pub settle_tolerance: f64,
    /// Where the simulated object starts (environment frame, the object's reference point):
    /// `None` (the default) places it at the first setpoint's pose; a resumed run
    /// ([`super::checkpoint`]) places it at the last measured pose before the crash.
    pub start_pose: Option<crate::se3::Pose>,
    /// When to replan ([`super::replanning`]); only a loop given a replanner replans.
    pub replan: super::replanning::ReplanPolicy,
    /// An unplanned push during the run (none by default): a test of the recovery.
    pub push: Option<Push>,
    /// The CFs the recogniser chooses from: the task's contact state graph (its nodes and
    /// arcs), shared. `None`: the planned CFs and free space only.
    pub recognition_graph: Option<std::sync::Arc<crate::recognition::CandidateGraph>>,
}

/// An unplanned push: from `t` for `duration` (s, simulated) the flange is moved by `twist`
/// on top of the commanded motion — what a wrench pulse on the object does through the
/// mount's stiffness — and the controller is not told.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Push {
    /// Start (s, simulated).
    pub t: f64,
    /// Length (s).
    pub duration: f64,
    /// `[v; ω]` (m/s, rad/s), environment frame, at the object's origin.
    pub twist: [f64; 6],
}

impl Default for ExecutorConfig {
    fn default() -> Self {
        Self {
            rate_hz: 100.0,
            realtime: false,
            wrench_limit: 500.0,
            watchdog_ticks: 2,
            fast_wait: Duration::from_millis(10),
            recognise_every: 1,
            stream_timeout: Duration::from_secs(30),
            sim: SimConfig::default(),
            gains: ControllerGains::default(),
            settle_time: 1.0,
            settle_tolerance: 1.0,
            start_pose: None,
            replan: super::replanning::ReplanPolicy::default(),
            push: None,
            recognition_graph: None,
        }
    }
}

impl ExecutorConfig {
    /// The same configuration with the simulated fixed model moved by `offset`
    /// ([`SimConfig::fixed_offset`]).
    pub fn with_fixed_offset(mut self, offset: crate::sim::FixedOffset) -> Self {
        self.sim.fixed_offset = offset;
        self
    }

    /// The same configuration with replanning on or off ([`ReplanPolicy::enabled`]).
    ///
    /// [`ReplanPolicy::enabled`]: super::replanning::ReplanPolicy::enabled
    pub fn with_replanning(mut self, on: bool) -> Self {
        self.replan.enabled = on;
        self
    }
}

/// Why a run stopped early.
#[derive(Debug, thiserror::Error)]
pub enum ExecError {
    /// The measured force exceeded the limit.
    #[error(
        "wrench limit: measured force {force:.1} N exceeds the limit of {limit:.1} N at t = {t:.3} s (setpoint {seq}); the arm was stopped"
    )]
    WrenchLimit {
        /// |f| measured (N).
        force: f64,
        /// The limit (N).
        limit: f64,
        /// Simulated time (s).
        t: f64,
        /// Setpoint sequence number.
        seq: u64,
    },
    /// The setpoint stream failed for good.
    #[error("setpoint stream: {0}; the arm was stopped")]
    Stream(String),
    /// The controller refused a tick.
    #[error("controller: {0}")]
    Control(#[from] crate::control::ControlError),
    /// The simulation refused a tick.
    #[error("simulation: {0}")]
    Sim(#[from] crate::sim::SimError),
    /// The scene could not classify a pose.
    #[error("CF recognition: {0}")]
    Scene(#[from] crate::contact::SceneError),
    /// Bad configuration.
    #[error("configuration: {0}")]
    Config(String),
}
