//! Surviving the executor's own crash: a checkpoint file, and `resume`.
//!
//! While it runs, the executor keeps `checkpoint.json` in its output folder
//! ([`CHECKPOINT_FILE`]): the execution and task ids, the server, the run's settings, and the
//! last telemetry record the server acknowledged (rewritten, atomically, after each
//! acknowledged batch; see [`super::uplink`]). After a crash (`kill -9`, power loss),
//! [`resume`] reads it back and continues the same execution:
//!
//! - **Where**: the server's telemetry of the execution is authoritative. The run continues
//!   after the last record of its contiguous prefix (ticks `0..=k`); the checkpoint's own
//!   record is used only when the server holds none beyond it, so that the telemetry stays
//!   one sequence without gaps or duplicates. Records the crashed process had not yet
//!   delivered are lost with it, and are re-run.
//! - **The stream**: resumed with `?from=SEQ` at the setpoint record `k` used, so the stream
//!   clock restarts at that setpoint's time.
//! - **The simulated arm**: restored from record `k`: the object is placed at its measured
//!   pose (`pose`, environment frame, object reference point), the arm is solved for that
//!   pose with an undeflected mount, at rest; the wrench sensor's filter, the controller and
//!   the holds start afresh. The contact force therefore rebuilds over the wrench loop's time
//!   constant (about 1/K_w) after a resume: a real arm would likewise restart from standstill
//!   after a controller crash. Ticks and simulated time continue from record `k` (tick
//!   `k + 1`, time `t_k + dt`).
//! - **The summary** covers the whole run: every record, before and after the restart, is
//!   replayed through the report ([`resumed_summary`]).
//!
//! A finished execution (succeeded or failed) is not resumed ([`ResumeError::Finished`]); an
//! `abandoned` one is (the server marks an execution abandoned when its executor is silent,
//! which a crash makes it; the finish sets its final status).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::client::{Client, ClientError, Executed, FollowConfig, Start, run_execution};
use super::config::ExecutorConfig;
use super::planned::PlannedCf;
use super::replan::ReplanLog;
use super::report::{ReportBuilder, RunSummary};
use super::telemetry::TelemetryRecord;
use super::uplink::AckHook;
use crate::api::{ExecutionStatus, ExecutionView};
use crate::contact::ContactScene;

/// The checkpoint's file name in the executor's output folder.
pub const CHECKPOINT_FILE: &str = "checkpoint.json";

/// The checkpoint's format version.
pub const CHECKPOINT_VERSION: u32 = 1;

/// What the executor needs to continue after its own crash. The bearer token is never
/// written (give it again with `--token` / `CFPLAN_TOKEN`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// [`CHECKPOINT_VERSION`].
    pub version: u32,
    /// The execution id.
    pub execution: String,
    /// The task id.
    pub task: String,
    /// The server's base URL.
    pub server: String,
    /// The run's settings.
    pub settings: RunSettings,
    /// The last record the server acknowledged (`None` before the first batch).
    pub last_acknowledged: Option<TelemetryRecord>,
    /// The tasks the run was replanned to, in order (none: it follows `task`). Its setpoints'
    /// planned CFs are numbered on from the plans before it, as in the telemetry, so a resume
    /// follows the stream of the plan the last record was on.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub replanned: Vec<String>,
}

/// The settings of a run that a resume must take over unchanged.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSettings {
    /// Control rate (Hz).
    pub rate_hz: f64,
    /// Real-time pacing.
    pub realtime: bool,
    /// Wrench limit (N).
    pub wrench_limit: f64,
    /// The simulated fixed model's offset from its nominal pose (`--perturb-fixed`):
    /// translation (m) and rotation vector (degrees), environment frame.
    #[serde(default)]
    pub fixed_offset: Option<[[f64; 3]; 2]>,
    /// Where the simulated robot stands (environment frame, m), see
    /// [`super::workspace_centre`].
    pub workspace_centre: Option<[f64; 3]>,
    /// The moving model override (a built-in name or a file), if one was given.
    pub moving: Option<String>,
    /// The fixed model override, if one was given.
    pub fixed: Option<String>,
}

impl RunSettings {
    /// The settings of `config`, with the model overrides.
    pub fn of(config: &ExecutorConfig, moving: Option<String>, fixed: Option<String>) -> Self {
        Self {
            rate_hz: config.rate_hz,
            realtime: config.realtime,
            wrench_limit: config.wrench_limit,
            fixed_offset: (config.sim.fixed_offset != crate::sim::FixedOffset::default()).then(
                || {
                    let o = &config.sim.fixed_offset;
                    [o.translation.into(), o.rotation_deg.into()]
                },
            ),
            workspace_centre: config.sim.workspace_centre.map(|p| [p.x, p.y, p.z]),
            moving,
            fixed,
        }
    }

    /// `base` with these settings.
    pub fn apply(&self, base: &ExecutorConfig) -> ExecutorConfig {
        let mut c = base.clone();
        c.rate_hz = self.rate_hz;
        c.realtime = self.realtime;
        c.wrench_limit = self.wrench_limit;
        if let Some([t, r]) = self.fixed_offset {
            c.sim.fixed_offset = crate::sim::FixedOffset {
                translation: t.into(),
                rotation_deg: r.into(),
            };
        }
        c.sim.workspace_centre = self
            .workspace_centre
            .map(|[x, y, z]| nalgebra::Point3::new(x, y, z));
        c
    }
}

/// Why a run cannot be checkpointed or resumed.
#[derive(Debug, thiserror::Error)]
pub enum ResumeError {
    /// The checkpoint file cannot be read or written.
    #[error("checkpoint {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The checkpoint file is not a checkpoint.
    #[error("checkpoint {path} is not valid: {reason}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// The checkpoint is of another execution.
    #[error("checkpoint {path} is of execution {found}, not {wanted}")]
    OtherExecution {
        /// The file.
        path: PathBuf,
        /// Its execution.
        found: String,
        /// The one asked for.
        wanted: String,
    },
    /// The execution has already finished.
    #[error("execution {execution} is already {status}; there is nothing to resume")]
    Finished {
        /// The execution id.
        execution: String,
        /// Its status.
        status: String,
    },
    /// The server could not be asked.
    #[error(transparent)]
    Client(#[from] ClientError),
}

impl Checkpoint {
    /// The checkpoint in folder `dir`.
    pub fn path_in(dir: &Path) -> PathBuf {
        dir.join(CHECKPOINT_FILE)
    }

    /// Reads the checkpoint at `path`.
    pub fn read(path: &Path) -> Result<Self, ResumeError> {
        let text = std::fs::read_to_string(path).map_err(|source| ResumeError::Io {
            path: path.to_owned(),
            source,
        })?;
        let c: Self = serde_json::from_str(&text).map_err(|e| ResumeError::Invalid {
            path: path.to_owned(),
            reason: e.to_string(),
        })?;
        if c.version != CHECKPOINT_VERSION {
            return Err(ResumeError::Invalid {
                path: path.to_owned(),
                reason: format!(
                    "version {} (this executor reads {CHECKPOINT_VERSION})",
                    c.version
                ),
            });
        }
        Ok(c)
    }

    /// Writes the checkpoint to `path` atomically (a temporary file renamed over it), so that
    /// a crash leaves either the old or the new checkpoint.
    pub fn write(&self, path: &Path) -> Result<(), ResumeError> {
        let io = |source| ResumeError::Io {
            path: path.to_owned(),
            source,
        };
        let text = serde_json::to_vec_pretty(self).map_err(|e| ResumeError::Invalid {
            path: path.to_owned(),
            reason: e.to_string(),
        })?;
        let tmp = path.with_extension("json.tmp");
        std::fs::write(&tmp, text).map_err(io)?;
        std::fs::rename(&tmp, path).map_err(io)
    }

    /// A hook for the uplink that rewrites this checkpoint at `path` with each acknowledged
    /// record and the tasks the run has been replanned to so far (`replanned`, which the
    /// replanner appends to); a failed write is logged and the run goes on.
    pub fn ack_hook(&self, path: PathBuf, replanned: ReplanLog) -> AckHook {
        let mut c = self.clone();
        Box::new(move |r: &TelemetryRecord| {
            c.last_acknowledged = Some(r.clone());
            c.replanned.clone_from(
                &replanned
                    .lock()
                    .unwrap_or_else(std::sync::PoisonError::into_inner),
            );
            if let Err(e) = c.write(&path) {
                tracing::warn!(error = %e, "checkpoint not written");
            }
        })
    }
}

/// The models a run simulates instead of the task's own (built-in names or files), as the
/// checkpoint keeps them for a resume.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ModelOverrides {
    /// The moving model.
    pub moving: Option<String>,
    /// The fixed model.
    pub fixed: Option<String>,
}

/// [`super::execute`] with a checkpoint: creates the execution, writes `checkpoint.json` at
/// `checkpoint` (with the model overrides `models`) before the first tick and after each
/// acknowledged telemetry batch, and runs it.
pub fn execute_checkpointed(
    client: &Client,
    task: &str,
    scene: &ContactScene,
    config: &ExecutorConfig,
    follow_config: FollowConfig,
    checkpoint: &Path,
    models: ModelOverrides,
) -> Result<Executed, ResumeError> {
    let (planned, config) = super::client::prepare_run(client, task, scene, config)?;
    let execution = client.create_execution(task)?;
    let c = Checkpoint {
        version: CHECKPOINT_VERSION,
        execution: execution.clone(),
        task: task.to_owned(),
        server: client.base().to_owned(),
        settings: RunSettings::of(&config, models.moving, models.fixed),
        last_acknowledged: None,
        replanned: Vec::new(),
    };
    c.write(checkpoint)?;
    let start = Start::default();
    let hook = c.ack_hook(checkpoint.to_owned(), start.replanned.clone());
    Ok(run_execution(
        client,
        task,
        execution,
        scene,
        &planned,
        &config,
        follow_config,
        start,
        Some(hook),
    )?)
}

/// The contiguous prefix `0..=k` of `records` (sorted by tick, deduplicated): a run's
/// telemetry up to its first gap.
pub fn contiguous_prefix(mut records: Vec<TelemetryRecord>) -> Vec<TelemetryRecord> {
    records.sort_by_key(|r| r.tick);
    records.dedup_by_key(|r| r.tick);
    let n = records
        .iter()
        .enumerate()
        .take_while(|(i, r)| r.tick == *i as u64)
        .count();
    records.truncate(n);
    records
}

/// Continues the execution of checkpoint `checkpoint` (read from `path`, which keeps being
/// updated) after the executor's crash; see the [module docs](self) for what "continue"
/// means. `scene` is the scene the run simulates (built from the checkpoint's task and model
/// overrides), `base` the executor settings the checkpoint's [`RunSettings`] are applied to.
pub fn resume(
    client: &Client,
    checkpoint: &Checkpoint,
    path: &Path,
    scene: &ContactScene,
    base: &ExecutorConfig,
    follow_config: FollowConfig,
) -> Result<Executed, ResumeError> {
    let execution = &checkpoint.execution;
    let view: ExecutionView = client.execution(execution)?;
    if matches!(
        view.status,
        ExecutionStatus::Succeeded | ExecutionStatus::Failed
    ) {
        return Err(ResumeError::Finished {
            execution: execution.clone(),
            status: view.status.as_str().to_owned(),
        });
    }
    let mut config = checkpoint.settings.apply(base);
    // An explicit-path task is not replanned (see `prepare_run`).
    if client.recognition_graph(&checkpoint.task)?.is_none() {
        config.replan.enabled = false;
    }
    let mut prefix = contiguous_prefix(client.telemetry(execution)?);
    // The checkpoint's record extends the server's prefix only when it directly follows it
    // (the server restarted with an older database, say).
    if let Some(r) = &checkpoint.last_acknowledged
        && r.tick == prefix.len() as u64
    {
        prefix.push(r.clone());
    }
    // The plans of the run (the task's, then each replan's), their CFs numbered on; the run
    // goes on with the plan of the last record (a replan answered after it is dropped).
    let chain = ReplanChain::of(client, checkpoint, scene, prefix.last())?;
    let replanned = ReplanLog::new(std::sync::Mutex::new(chain.replanned));
    let start = match prefix.last() {
        Some(last) => {
            config.start_pose = Some(last.pose);
            Start {
                from_seq: last.seq,
                tick0: last.tick + 1,
                t_first: Some(last.t + 1.0 / config.rate_hz),
                prefix,
                cf_offset: chain.cf_offset,
                replanned,
            }
        }
        None => Start {
            replanned,
            cf_offset: chain.cf_offset,
            ..Start::default()
        },
    };
    let planned = chain.planned;
    tracing::info!(
        execution,
        from_tick = start.tick0,
        from_seq = start.from_seq,
        "resuming the execution"
    );
    let hook = checkpoint.ack_hook(path.to_owned(), start.replanned.clone());
    Ok(run_execution(
        client,
        &chain.task,
        execution.clone(),
        scene,
        &planned,
        &config,
        follow_config,
        start,
        Some(hook),
    )?)
}

/// The plans a resumed run has followed: the checkpoint's task, then each task it was
/// replanned to, up to the one its last record was on.
struct ReplanChain {
    /// The task whose stream the run goes on with.
    task: String,
    /// The replanned tasks up to it.
    replanned: Vec<String>,
    /// Every plan's planned CFs up to it, in order.
    planned: Vec<PlannedCf>,
    /// The planned CFs before its own.
    cf_offset: usize,
}

impl ReplanChain {
    fn of(
        client: &Client,
        checkpoint: &Checkpoint,
        scene: &ContactScene,
        last: Option<&TelemetryRecord>,
    ) -> Result<Self, ResumeError> {
        let mut chain = Self {
            task: checkpoint.task.clone(),
            replanned: Vec::new(),
            planned: client.planned(&checkpoint.task, scene)?.0,
            cf_offset: 0,
        };
        for task in &checkpoint.replanned {
            let from = chain.planned.len();
            // The last record is on an earlier plan: this replan was never followed.
            if last.is_none_or(|r| r.planned_index() < from) {
                break;
            }
            chain.planned.extend(client.planned(task, scene)?.0);
            chain.replanned.push(task.clone());
            chain.task.clone_from(task);
            chain.cf_offset = from;
        }
        Ok(chain)
    }
}

/// The summary of a resumed run: every record of the run (before and after the restart)
/// replayed through the report; the guarded holds of the part after the restart are taken
/// from `after` (the loop's own summary of that part), and its wall time.
pub(crate) fn resumed_summary(
    planned: &[PlannedCf],
    config: &ExecutorConfig,
    records: &[TelemetryRecord],
    after: &RunSummary,
) -> RunSummary {
    let dt = 1.0 / config.rate_hz;
    let mut report = ReportBuilder::new(planned, config.settle_time, config.settle_tolerance);
    for r in records {
        report.record(r, dt);
    }
    for cf in &after.cfs {
        if let Some(hold) = cf.guard_hold {
            if cf.guard_timed_out {
                report.guard_timeout(cf.cf_index, hold);
            } else {
                report.guard_held(cf.cf_index, hold);
            }
        }
    }
    report.finish(after.wall_time)
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::executor::telemetry::test_record as record;

    #[test]
    fn the_prefix_ends_at_the_first_gap_and_holds_each_tick_once() {
        let ticks = [3, 0, 1, 1, 2, 5, 6];
        let p = contiguous_prefix(ticks.iter().map(|t| record(*t)).collect());
        assert_eq!(p.iter().map(|r| r.tick).collect::<Vec<_>>(), [0, 1, 2, 3]);
        assert!(contiguous_prefix(vec![record(1)]).is_empty());
    }

    #[test]
    fn a_checkpoint_round_trips_through_its_file_and_refuses_other_versions() {
        let dir = std::env::temp_dir().join(format!("cfplan-ckpt-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = Checkpoint::path_in(&dir);
        let c = Checkpoint {
            version: CHECKPOINT_VERSION,
            execution: "e1".into(),
            task: "t1".into(),
            server: "http://127.0.0.1:1".into(),
            settings: RunSettings::of(&ExecutorConfig::default(), Some("cube_0.25".into()), None),
            last_acknowledged: Some(record(7)),
            replanned: vec!["t2".into()],
        };
        c.write(&path).unwrap();
        assert_eq!(Checkpoint::read(&path).unwrap(), c);
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        v["version"] = 99.into();
        std::fs::write(&path, v.to_string()).unwrap();
        assert!(matches!(
            Checkpoint::read(&path),
            Err(ResumeError::Invalid { .. })
        ));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
