//! The HTTP side of the executor: the setpoint stream follower (NDJSON, resumed with
//! `?from=SEQ` after a dropped connection, a bounded number of reconnect attempts), the
//! execution record and the telemetry batches.
//!
//! Each network part runs on its own thread with a current-thread tokio runtime, so the
//! control loop never waits on the network: the follower feeds a bounded channel (back
//! pressure on the stream), the telemetry sender drains one.

use std::sync::mpsc::{self, Receiver, SyncSender};
use std::thread::JoinHandle;
use std::time::Duration;

use futures_util::StreamExt;
use serde::Deserialize;

pub use super::client_error::ClientError;
pub use super::executed::{Executed, summary_document};
use super::replanning::Replanner;
use super::report::RunSummary;
use super::retry::{Access, Retry, http_client, send_with_retries};
use super::run::{ExecutorConfig, PlannedCf, StreamEvent, run_loop_replanning};
use super::source::WallClock;
use super::telemetry::TelemetryRecord;
use super::uplink::{AckHook, BATCH, Delivery, Uplink, UplinkConfig};
use super::workspace::workspace_centre;
use crate::api::{
    Created, ExecutionFinish, ExecutionStatus, ExecutionView, PathView, Setpoint, TaskModelsView,
    TaskStatus, TaskView,
};
use crate::contact::ContactScene;
use crate::model::{Polyhedron, PolyhedronData};

/// Stream follower settings.
#[derive(Debug, Clone, Copy)]
pub struct FollowConfig {
    /// Consecutive failed (re)connections before giving up.
    pub max_reconnects: u32,
    /// Delay before the first reconnect; grows linearly with the attempt.
    pub reconnect_delay: Duration,
    /// Setpoints buffered ahead of the control loop.
    pub buffer: usize,
    /// How telemetry is buffered across an outage ([`super::uplink`]).
    pub uplink: UplinkConfig,
}

impl Default for FollowConfig {
    fn default() -> Self {
        Self {
            max_reconnects: 10,
            reconnect_delay: Duration::from_millis(100),
            buffer: 1024,
            uplink: UplinkConfig::default(),
        }
    }
}

/// A blocking client of the cfplan server.
#[derive(Debug)]
pub struct Client {
    base: String,
    pub(super) access: Access,
    http: reqwest::Client,
    rt: tokio::runtime::Runtime,
}

/// The problem type of an error answer (all the client reads of it).
#[derive(Deserialize)]
pub(super) struct ProblemBody {
    #[serde(rename = "type")]
    pub(super) kind: String,
}

async fn check(r: reqwest::Response) -> Result<reqwest::Response, ClientError> {
    if r.status().is_success() {
        Ok(r)
    } else {
        let status = r.status().as_u16();
        let body = r.text().await.unwrap_or_default();
        Err(ClientError::Status { status, body })
    }
}

impl Client {
    /// A client of the server at `base` (e.g. `http://127.0.0.1:8080`). Must not be called
    /// from inside a tokio runtime (it owns one).
    pub fn new(base: &str) -> Result<Self, ClientError> {
        Self::with_token(base, None)
    }

    /// [`new`](Self::new), sending `Authorization: Bearer <token>` with every request when
    /// `token` is given (a server started with `CFPLAN_TOKEN` needs it for changes).
    pub fn with_token(base: &str, token: Option<String>) -> Result<Self, ClientError> {
        Self::with_access(
            base,
            Access {
                token,
                ..Access::default()
            },
        )
    }

    /// [`new`](Self::new) with `access`: the bearer token, and for an `https://` server the
    /// private CAs trusted besides the system's roots.
    pub fn with_access(base: &str, access: Access) -> Result<Self, ClientError> {
        let rt = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()?;
        Ok(Self {
            base: base.trim_end_matches('/').to_owned(),
            http: http_client(&access)?,
            access,
            rt,
        })
    }

    /// The server's base URL.
    pub fn base(&self) -> &str {
        &self.base
    }

    /// `GET {path}`, the answer parsed as JSON.
    pub(super) fn get_json<T: serde::de::DeserializeOwned>(
        &self,
        path: &str,
    ) -> Result<T, ClientError> {
        self.rt.block_on(async {
            let url = format!("{}{path}", self.base);
            let r = send_with_retries(|| self.http.get(&url), Retry::Always).await?;
            Ok(check(r).await?.json().await?)
        })
    }

    /// `POST {path}` with a JSON body (none when `body` is `None`), the answer parsed as JSON
    /// (`()` ignores it).
    pub(super) fn post_json<T: serde::de::DeserializeOwned>(
        &self,
        path: &str,
        body: Option<String>,
        retry: Retry,
    ) -> Result<Option<T>, ClientError> {
        self.rt.block_on(async {
            let url = format!("{}{path}", self.base);
            let request = || {
                let req = self.http.post(&url);
                match &body {
                    Some(b) => req
                        .header("content-type", "application/json")
                        .body(b.clone()),
                    None => req,
                }
            };
            let r = check(send_with_retries(request, retry).await?).await?;
            let text = r.text().await?;
            if text.trim().is_empty() {
                return Ok(None);
            }
            serde_json::from_str(&text)
                .map(Some)
                .map_err(|e| ClientError::Task(format!("unexpected answer from {path}: {e}")))
        })
    }

    /// The planned CFs of a succeeded task and its rate, from `GET /v1/tasks/{id}`. The
    /// summary gives each CF as typed principal contacts (planning tasks) or by the label the
    /// task gives (explicit paths); see [`PlannedCf::from_summary`].
    pub fn planned(
        &self,
        task: &str,
        scene: &ContactScene,
    ) -> Result<(Vec<PlannedCf>, f64), ClientError> {
        let t: TaskView = self.get_json(&format!("/v1/tasks/{task}"))?;
        let s = t
            .summary
            .filter(|_| t.status == TaskStatus::Succeeded)
            .ok_or_else(|| {
                ClientError::Task(format!(
                    "task {task} is {}, not succeeded",
                    t.status.as_str()
                ))
            })?;
        let mut cfs = s.contact_formations;
        cfs.sort_by_key(|c| c.cf_index);
        let planned = cfs
            .iter()
            .map(|c| PlannedCf::from_summary(c, scene))
            .collect();
        Ok((planned, s.rate_hz))
    }

    /// The moving and the fixed model of task `task` as the server resolved them
    /// (`GET /v1/tasks/{id}/models`), validated. An explicit-path task, which carries no
    /// models, gives [`ClientError::NoModels`].
    pub fn task_models(&self, task: &str) -> Result<(Polyhedron, Polyhedron), ClientError> {
        let m: TaskModelsView = match self.get_json(&format!("/v1/tasks/{task}/models")) {
            Err(ClientError::Status { status: 404, body })
                if serde_json::from_str::<ProblemBody>(&body)
                    .is_ok_and(|p| p.kind == "urn:cfplan:problem:no-models") =>
            {
                return Err(ClientError::NoModels {
                    task: task.to_owned(),
                });
            }
            other => other?,
        };
        let build = |role: &str, data: PolyhedronData| {
            Polyhedron::new(data).map_err(|e| {
                ClientError::Task(format!(
                    "the server's {role} model of task {task} is invalid: {e}"
                ))
            })
        };
        Ok((build("moving", m.moving)?, build("fixed", m.fixed)?))
    }

    /// The poses of task `task`'s path (`GET /v1/tasks/{id}/path`).
    pub fn path_poses(&self, task: &str) -> Result<Vec<crate::se3::Pose>, ClientError> {
        let p: PathView = self.get_json(&format!("/v1/tasks/{task}/path"))?;
        Ok(p.path.into_iter().map(|p| p.pose).collect())
    }

    /// Waits until task `task` is finished (polling); returns its status (`queued` or
    /// `running` when `timeout` passed first).
    pub fn wait_task(&self, task: &str, timeout: Duration) -> Result<TaskStatus, ClientError> {
        let start = std::time::Instant::now();
        loop {
            let t: TaskView = self.get_json(&format!("/v1/tasks/{task}"))?;
            if t.status.is_terminal() || start.elapsed() > timeout {
                return Ok(t.status);
            }
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    /// `GET /v1/tasks/{id}`: the task's status, progress, problem and summary.
    pub fn task(&self, task: &str) -> Result<TaskView, ClientError> {
        self.get_json(&format!("/v1/tasks/{task}"))
    }

    /// `POST /v1/tasks` with a task's JSON; returns its id.
    pub fn submit(&self, task_json: &str) -> Result<String, ClientError> {
        let c: Option<Created> =
            self.post_json("/v1/tasks", Some(task_json.to_owned()), Retry::UnsentOnly)?;
        c.map(|c| c.id)
            .ok_or_else(|| ClientError::Task("POST /v1/tasks answered no id".into()))
    }

    /// `POST /v1/tasks/{id}/executions`; returns the execution id.
    pub fn create_execution(&self, task: &str) -> Result<String, ClientError> {
        let c: Option<Created> = self.post_json(
            &format!("/v1/tasks/{task}/executions"),
            None,
            Retry::UnsentOnly,
        )?;
        c.map(|c| c.id)
            .ok_or_else(|| ClientError::Task("POST …/executions answered no id".into()))
    }

    /// `POST /v1/executions/{id}/finish`.
    pub fn finish(
        &self,
        execution: &str,
        error: Option<&str>,
        summary: Option<&RunSummary>,
    ) -> Result<(), ClientError> {
        let summary = summary
            .map(serde_json::to_value)
            .transpose()
            .map_err(|e| ClientError::Task(format!("the run summary is not JSON: {e}")))?;
        self.finish_document(execution, error, summary)
    }

    /// `POST /v1/executions/{id}/finish` with the summary as a JSON document (e.g.
    /// [`summary_document`]: the summary with the telemetry's delivery).
    pub fn finish_document(
        &self,
        execution: &str,
        error: Option<&str>,
        summary: Option<serde_json::Value>,
    ) -> Result<(), ClientError> {
        let body = ExecutionFinish {
            status: if error.is_some() {
                ExecutionStatus::Failed
            } else {
                ExecutionStatus::Succeeded
            },
            error: error.map(str::to_owned),
            summary,
        };
        let body = serde_json::to_string(&body)
            .map_err(|e| ClientError::Task(format!("the finish body is not JSON: {e}")))?;
        self.post_json::<serde_json::Value>(
            &format!("/v1/executions/{execution}/finish"),
            Some(body),
            // Finishing twice stores the same status and summary.
            Retry::Always,
        )
        .map(|_| ())
    }

    /// `GET /v1/executions/{id}`.
    pub fn execution(&self, execution: &str) -> Result<ExecutionView, ClientError> {
        self.get_json(&format!("/v1/executions/{execution}"))
    }

    /// `GET /v1/executions/{id}/telemetry`, parsed.
    pub fn telemetry(&self, execution: &str) -> Result<Vec<TelemetryRecord>, ClientError> {
        let text = self.rt.block_on(async {
            let url = format!("{}/v1/executions/{execution}/telemetry", self.base);
            let r = send_with_retries(|| self.http.get(&url), Retry::Always).await?;
            Ok::<_, ClientError>(check(r).await?.text().await?)
        })?;
        text.lines()
            .filter(|l| !l.trim().is_empty())
            .map(|l| serde_json::from_str(l).map_err(|e| ClientError::Task(e.to_string())))
            .collect()
    }
}

/// Follows `GET {base}/v1/tasks/{task}/setpoints?from=SEQ` on a thread of its own and sends
/// each setpoint, in order and once, to the returned channel. A dropped connection (or a
/// stream that ends before `X-Setpoint-Count` setpoints) sends
/// [`StreamEvent::Disconnected`] and is resumed from the next sequence number; after
/// `max_reconnects` consecutive failures it sends [`StreamEvent::Failed`].
pub fn follow(
    base: &str,
    task: &str,
    token: Option<&str>,
    config: FollowConfig,
) -> (Receiver<StreamEvent>, JoinHandle<()>) {
    let access = Access {
        token: token.map(str::to_owned),
        ..Access::default()
    };
    follow_from(base, task, &access, config, 0)
}

/// [`follow`] from setpoint `from` on (`?from=SEQ`): a resumed run's stream.
pub fn follow_from(
    base: &str,
    task: &str,
    access: &Access,
    config: FollowConfig,
    from: u64,
) -> (Receiver<StreamEvent>, JoinHandle<()>) {
    let access = access.clone();
    let (tx, rx) = mpsc::sync_channel(config.buffer.max(1));
    let url = format!("{}/v1/tasks/{task}/setpoints", base.trim_end_matches('/'));
    let h = std::thread::spawn(move || {
        let rt = match tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
        {
            Ok(rt) => rt,
            Err(e) => {
                let _ = tx.send(StreamEvent::Failed(format!("runtime: {e}")));
                return;
            }
        };
        let http = match http_client(&access) {
            Ok(http) => http,
            Err(e) => {
                let _ = tx.send(StreamEvent::Failed(e.to_string()));
                return;
            }
        };
        rt.block_on(follow_async(http, url, tx, config, from));
    });
    (rx, h)
}

async fn follow_async(
    http: reqwest::Client,
    url: String,
    tx: SyncSender<StreamEvent>,
    config: FollowConfig,
    from: u64,
) {
    let mut next: u64 = from;
    let mut total: Option<u64> = None;
    let mut failures: u32 = 0;
    let mut lost = false;
    loop {
        let why = match http
            .get(format!("{url}?from={next}"))
            .header("accept", "application/x-ndjson")
            .send()
            .await
        {
            Ok(r) if r.status().is_success() => {
                if let Some(n) = r
                    .headers()
                    .get("x-setpoint-count")
                    .and_then(|v| v.to_str().ok())
                    .and_then(|v| v.parse().ok())
                {
                    total = Some(n);
                }
                if lost {
                    lost = false;
                    if tx.send(StreamEvent::Reconnected).is_err() {
                        return;
                    }
                }
                let mut body = r.bytes_stream();
                let mut buf: Vec<u8> = Vec::new();
                let mut why = String::from("the stream ended early");
                while let Some(chunk) = body.next().await {
                    let chunk = match chunk {
                        Ok(c) => c,
                        Err(e) => {
                            why = e.to_string();
                            break;
                        }
                    };
                    buf.extend_from_slice(&chunk);
                    while let Some(nl) = buf.iter().position(|b| *b == b'\n') {
                        let line: Vec<u8> = buf.drain(..=nl).collect();
                        if line.iter().all(|b| b.is_ascii_whitespace()) {
                            continue;
                        }
                        match serde_json::from_slice::<Setpoint>(&line) {
                            Ok(sp) if sp.seq == next => {
                                next += 1;
                                failures = 0;
                                if tx.send(StreamEvent::Setpoint(Box::new(sp))).is_err() {
                                    return;
                                }
                            }
                            Ok(_) => {}
                            Err(e) => {
                                let _ = tx.send(StreamEvent::Failed(format!(
                                    "setpoint {next} is not valid: {e}"
                                )));
                                return;
                            }
                        }
                    }
                }
                if total.is_some_and(|t| next >= t) {
                    let _ = tx.send(StreamEvent::End);
                    return;
                }
                why
            }
            Ok(r) if r.status().is_client_error() => {
                let status = r.status();
                let body = r.text().await.unwrap_or_default();
                let _ = tx.send(StreamEvent::Failed(format!(
                    "server answered {status}: {body}"
                )));
                return;
            }
            Ok(r) => format!("server answered {}", r.status()),
            Err(e) => e.to_string(),
        };
        failures += 1;
        if failures > config.max_reconnects {
            let _ = tx.send(StreamEvent::Failed(format!(
                "gave up after {} reconnect attempts at setpoint {next}: {why}",
                config.max_reconnects
            )));
            return;
        }
        if !lost {
            lost = true;
            if tx.send(StreamEvent::Disconnected(why)).is_err() {
                return;
            }
        }
        tokio::time::sleep(config.reconnect_delay * failures).await;
    }
}

/// How often (wall clock) the records of a run are handed to the uplink even when a batch is
/// not full: the server sees a real-time run at least this often (telemetry is the executor's
/// sign of life).
const FLUSH_EVERY: Duration = Duration::from_millis(250);

/// The whole executor: creates an execution of `task` on the server at `base`, follows the
/// setpoint stream, runs the loop ([`run_loop_replanning`]) against a simulated world built from `scene`,
/// sends telemetry through the [`Uplink`] (buffered across a server outage), and finishes the
/// execution with its summary (or its error). Returns the execution id, the summary and every
/// telemetry record; a run whose finish cannot be delivered is still returned, with
/// [`Executed::finish_error`] saying why.
pub fn execute(
    client: &Client,
    task: &str,
    scene: &ContactScene,
    config: &ExecutorConfig,
    follow_config: FollowConfig,
) -> Result<Executed, ClientError> {
    let (planned, config) = prepare_run(client, task, scene, config)?;
    let execution = client.create_execution(task)?;
    run_execution(
        client,
        task,
        execution,
        scene,
        &planned,
        &config,
        follow_config,
        Start::default(),
        None,
    )
}

/// What every run of `task` needs before its first tick: the planned CFs, and `config` with
/// replanning off for an explicit-path task and the simulated robot stood in the middle of the
/// planned motion (unless it says where).
pub(crate) fn prepare_run(
    client: &Client,
    task: &str,
    scene: &ContactScene,
    config: &ExecutorConfig,
) -> Result<(Vec<PlannedCf>, ExecutorConfig), ClientError> {
    let (planned, _rate) = client.planned(task, scene)?;
    let mut config = config.clone();
    // An explicit-path task has no contact state graph and is not replanned (the server would
    // answer 409). The graph is not made the recogniser's candidates here: under the small
    // offset of the corner it recognises the start CF on 90 % of its ticks, the planned CFs on
    // 100 % (tests/feedback.rs, measured in session 7).
    if client.recognition_graph(task)?.is_none() {
        config.replan.enabled = false;
    }
    if config.sim.workspace_centre.is_none() {
        config.sim.workspace_centre = workspace_centre(&client.path_poses(task)?);
    }
    Ok((planned, config))
}

/// [`execute`] for an execution of `task` already created
/// ([`Client::create_execution`]), run from its start.
pub fn execute_created(
    client: &Client,
    task: &str,
    execution: &str,
    scene: &ContactScene,
    config: &ExecutorConfig,
    follow_config: FollowConfig,
) -> Result<Executed, ClientError> {
    let (planned, config) = prepare_run(client, task, scene, config)?;
    run_execution(
        client,
        task,
        execution.to_owned(),
        scene,
        &planned,
        &config,
        follow_config,
        Start::default(),
        None,
    )
}

/// Where a run starts in its stream and its telemetry: at the beginning, or (a resumed run)
/// after the records the server already holds.
#[derive(Debug, Default)]
pub(crate) struct Start {
    /// The first setpoint to follow.
    pub from_seq: u64,
    /// The records of the run so far (ticks `0..tick0`), for the summary and the files.
    pub prefix: Vec<TelemetryRecord>,
    /// Added to the loop's tick numbers and simulated times, so that the run's telemetry is
    /// one sequence.
    pub tick0: u64,
    /// The simulated time (s) the first record of this run must have (the last record's
    /// before the restart plus one period); `None` from the start.
    pub t_first: Option<f64>,
    /// The planned CFs of the plans before the task followed (a resumed run that had been
    /// replanned): added to its setpoints' `cf_index`.
    pub cf_offset: usize,
    /// The tasks the run was replanned to so far; the replanner appends to it.
    pub replanned: super::replan::ReplanLog,
}

/// Runs execution `execution` of `task` from `start`: follows the stream, runs the loop,
/// sends the telemetry, finishes the execution. `on_ack` is told each record the server
/// acknowledged (the checkpoint).
#[allow(clippy::too_many_arguments)]
pub(crate) fn run_execution(
    client: &Client,
    task: &str,
    execution: String,
    scene: &ContactScene,
    planned: &[PlannedCf],
    config: &ExecutorConfig,
    follow_config: FollowConfig,
    start: Start,
    on_ack: Option<AckHook>,
) -> Result<Executed, ClientError> {
    let (base, access) = (client.base(), &client.access);
    let (events, follower) = follow_from(base, task, access, follow_config, start.from_seq);
    let mut events = super::replanning::ShiftedSource {
        inner: Box::new(events),
        offset: start.cf_offset,
    };
    let uplink = Uplink::start(base, &execution, access, follow_config.uplink, on_ack);
    let resumed = !start.prefix.is_empty();
    let mut all = start.prefix;
    let tick0 = start.tick0;
    // The loop's simulated clock starts afresh: shift it to continue the run's.
    let mut t_shift: Option<f64> = start.t_first.is_none().then_some(0.0);
    let mut batch = Vec::with_capacity(BATCH);
    let mut flushed = std::time::Instant::now();
    let mut replanner = super::replan::ServerReplanner::new(
        client,
        &execution,
        scene,
        follow_config,
        start.replanned.clone(),
    );
    let replanning = config
        .replan
        .enabled
        .then_some(&mut replanner as &mut dyn Replanner);
    let result = run_loop_replanning(
        &mut events,
        &WallClock,
        scene,
        planned,
        config,
        replanning,
        &mut |mut r| {
            r.tick += tick0;
            let shift = *t_shift.get_or_insert_with(|| start.t_first.unwrap_or(r.t) - r.t);
            r.t += shift;
            batch.push(r.clone());
            all.push(r);
            if batch.len() >= BATCH || flushed.elapsed() >= FLUSH_EVERY {
                uplink.push(std::mem::replace(&mut batch, Vec::with_capacity(BATCH)));
                flushed = std::time::Instant::now();
            }
        },
    );
    uplink.push(batch);
    drop(events);
    let delivery = uplink.finish().unwrap_or_else(|e| {
        tracing::warn!(error = %e, "the telemetry uplink failed");
        Delivery {
            unsent: all.len() as u64,
            ..Delivery::default()
        }
    });
    let _ = follower.join();
    replanner.join();
    if !delivery.complete() {
        tracing::warn!(?delivery, "some telemetry was not stored");
    }
    match result {
        Ok(summary) => {
            // A resumed run's summary covers the whole run: every record, before and after
            // the restart.
            let summary = if resumed {
                super::checkpoint::resumed_summary(planned, config, &all, &summary)
            } else {
                summary
            };
            let finish_error = client
                .finish_document(
                    &execution,
                    None,
                    Some(summary_document(&summary, &delivery)),
                )
                .err()
                .map(|e| e.to_string());
            Ok(Executed {
                execution,
                summary,
                records: all,
                finish_error,
                delivery,
            })
        }
        Err(source) => {
            let _ = client.finish_document(&execution, Some(&source.to_string()), None);
            Err(ClientError::Run { execution, source })
        }
    }
}
