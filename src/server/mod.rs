//! The HTTP service: a thin layer over the library (parsing, job control, mapping errors).
//!
//! - [`Server::bind`] opens the database, re-queues unfinished tasks, starts the workers and
//!   serves the router on the configured address (port 0 picks a free one); it returns the
//!   bound address and a handle to stop the server.
//! - `routes/` holds one file per resource (tasks, setpoints, events, models, health),
//!   [`problem`] the RFC 9457 error shape, [`store`] the persistence (SQLite, or PostgreSQL shared by replicas), [`jobs`]
//!   the bounded worker pool, [`openapi`] the OpenAPI 3.1 document.
//!
//! Restart recovery: tasks are persisted with their JSON spec and state. On start, every task
//! left `running` is set back to `queued` — at most [`MAX_RETRIES`] times, after which it
//! fails — and every queued task is enqueued again (beyond the queue limit if need be). A
//! succeeded planning task's path document and graph are stored with it; setpoints are
//! rebuilt on demand from the task's path document — its spec's (explicit path) or the stored
//! one (planning) — never by planning again.

// Handlers return `Result<_, Problem>`; a problem is ~150 bytes and only built on the error
// path, so boxing it would buy nothing.
#![allow(clippy::result_large_err)]

mod fault;
pub mod jobs;
mod listener;
pub mod openapi;
pub mod problem;
mod routes;
pub mod store;
mod submit;
mod viewer;
pub mod views;

pub use crate::api::{ExecutionFinish, ExecutionView, TelemetryAccepted};
pub use listener::ConnectionLimits;

use std::collections::HashMap;
use std::net::SocketAddr;
use std::ops::Deref;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use axum::extract::{DefaultBodyLimit, Request, State};
use axum::http::Method;
use axum::middleware::{self, Next};
use axum::response::{IntoResponse, Response};
use tokio::net::TcpListener;
use tokio::sync::{broadcast, oneshot};
use tokio::task::JoinHandle;
use tower_http::catch_panic::CatchPanicLayer;
use tower_http::trace::TraceLayer;
use utoipa_swagger_ui::SwaggerUi;

use crate::cancel::CancelToken;
use crate::model::ModelLimits;
use crate::task::{PathDocument, TaskKind, TaskSpec};
use crate::task_generator::CompliantTask;
use jobs::Jobs;
use problem::Problem;
use store::{Store, StoreError, TaskStatus};
use views::TaskEvent;

/// How the server runs.
#[derive(Debug, Clone)]
pub struct ServerConfig {
    /// Address to listen on (default `127.0.0.1:8080`; port 0 picks a free port).
    pub addr: SocketAddr,
    /// The database: a SQLite file (default `cfplan.db` in the working directory) or a
    /// PostgreSQL URL (`postgres://user@host/db`) shared by replicas.
    pub db: PathBuf,
    /// Number of workers running tasks concurrently (default 2). 0 runs nothing (tests).
    pub workers: usize,
    /// Number of tasks that may wait for a worker before `POST /v1/tasks` answers 429.
    pub queue: usize,
    /// Largest accepted request body in bytes (default 16 MiB).
    pub body_limit: usize,
    /// Time budget of one task (default 60 s).
    pub task_budget: Duration,
    /// When set, mutating requests need `Authorization: Bearer <token>`.
    pub token: Option<String>,
    /// Size limits of posted models.
    pub model_limits: ModelLimits,
    /// Results kept in memory (older ones are rebuilt from the database when asked).
    pub cache_entries: usize,
    /// Highest setpoint rate a task may ask for (Hz, default 10 kHz).
    pub max_rate_hz: f64,
    /// Most setpoints of one task (default 10 million).
    pub max_setpoints: u64,
    /// Timeouts and the connection limit of the listener.
    pub connections: ConnectionLimits,
    /// A running execution whose executor sends nothing (no telemetry, no finish) for this
    /// long becomes `abandoned` (default 120 s).
    pub execution_timeout: Duration,
    /// When set, the server speaks https only, with this certificate and key
    /// (`cfplan serve --tls-cert/--tls-key`); otherwise plain http.
    pub tls: Option<crate::tls::ServerTls>,
    /// On PostgreSQL: how long a claimed task stays this replica's without a heartbeat
    /// (default 10 s; renewed every third of it). A dead replica's tasks are re-claimed by
    /// another once their lease expired.
    pub lease: Duration,
}

impl ServerConfig {
    /// The limits every task is held to at submit: the rate and setpoint limits and, for
    /// its time settings, the task budget.
    pub fn task_limits(&self) -> crate::task::TaskLimits {
        crate::task::TaskLimits {
            max_rate_hz: self.max_rate_hz,
            max_setpoints: self.max_setpoints,
            max_duration_s: self.task_budget.as_secs_f64(),
        }
    }
}

impl Default for ServerConfig {
    fn default() -> Self {
        Self {
            addr: SocketAddr::from(([127, 0, 0, 1], 8080)),
            db: PathBuf::from("cfplan.db"),
            workers: 2,
            queue: 64,
            body_limit: 16 << 20,
            task_budget: Duration::from_secs(60),
            token: None,
            model_limits: ModelLimits::default(),
            cache_entries: 32,
            max_rate_hz: crate::task::TaskLimits::default().max_rate_hz,
            max_setpoints: crate::task::TaskLimits::default().max_setpoints,
            connections: ConnectionLimits::default(),
            execution_timeout: Duration::from_secs(120),
            tls: None,
            lease: Duration::from_secs(10),
        }
    }
}

/// Why the server could not start or stop cleanly.
#[derive(Debug, thiserror::Error)]
pub enum ServerError {
    /// Binding or serving failed.
    #[error("network: {0}")]
    Io(#[from] std::io::Error),
    /// The database could not be opened or read.
    #[error("database: {0}")]
    Store(#[from] StoreError),
}

/// The shared state of the handlers and workers.
#[derive(Debug, Clone)]
pub struct AppState(Arc<Inner>);

/// What [`AppState`] holds.
#[derive(Debug)]
pub struct Inner {
    store: Store,
    jobs: Jobs,
    config: ServerConfig,
    events: broadcast::Sender<TaskEvent>,
    cache: Mutex<HashMap<String, Arc<CompliantTask>>>,
}

impl AppState {
    /// A stored model by id, for tasks that name models by id (`None`: not stored, or not
    /// readable — the built-in models are tried next).
    pub fn stored_model(&self, id: &str) -> Option<crate::model::PolyhedronData> {
        let row = self.store.model(id).ok().flatten()?;
        serde_json::from_str(&row.spec).ok()
    }
}

impl Deref for AppState {
    type Target = Inner;
    fn deref(&self) -> &Inner {
        &self.0
    }
}

impl AppState {
    fn new(store: Store, config: ServerConfig) -> Self {
        let (events, _) = broadcast::channel(1024);
        let shared = store.is_shared();
        Self(Arc::new(Inner {
            store,
            jobs: Jobs::new(config.queue, shared),
            config,
            events,
            cache: Mutex::new(HashMap::new()),
        }))
    }

    fn emit(&self, id: &str, status: TaskStatus, progress: f64) {
        let event = TaskEvent {
            id: id.to_owned(),
            status,
            progress,
        };
        self.jobs.emitted(&event);
        // To the other replicas (on a shared database), then to this one's streams.
        self.store.publish(&event);
        // No receiver is fine: nobody is watching.
        let _ = self.events.send(event);
    }

    fn lock_cache(&self) -> std::sync::MutexGuard<'_, HashMap<String, Arc<CompliantTask>>> {
        self.cache.lock().unwrap_or_else(|p| p.into_inner())
    }

    fn cache_put(&self, id: &str, ctg: Arc<CompliantTask>) {
        let mut cache = self.lock_cache();
        if cache.len() >= self.config.cache_entries.max(1)
            && let Some(k) = cache.keys().next().cloned()
        {
            cache.remove(&k);
        }
        cache.insert(id.to_owned(), ctg);
    }

    fn cache_remove(&self, id: &str) {
        self.lock_cache().remove(id);
    }

    /// The generated task `id`: from the cache, or rebuilt from its path document
    /// ([`path_document`](Self::path_document)) by the same [`TaskSpec::build_generator`]
    /// the worker used.
    async fn result(&self, id: &str) -> Result<Arc<CompliantTask>, Problem> {
        let row = self.task_row(id)?;
        if row.status != TaskStatus::Succeeded {
            return Err(Problem::conflict(format!(
                "task {id} is {}; its setpoints exist once it has succeeded (poll GET /v1/tasks/{id} or watch /v1/tasks/{id}/events)",
                row.status.as_str()
            )));
        }
        if let Some(ctg) = self.lock_cache().get(id).cloned() {
            return Ok(ctg);
        }
        let state = self.clone();
        let ctg = tokio::task::spawn_blocking(move || {
            let (spec, document) = state.path_document(&row, "setpoints")?;
            spec.build_generator(&document, &CancelToken::default())
                .map_err(|e| {
                    Problem::internal(format!(
                        "the stored task no longer generates ({e}); was it stored by another version?"
                    ))
                })
        })
        .await
        .map_err(|e| Problem::internal(format!("regenerating the setpoints failed: {e}")))??;
        let ctg = Arc::new(ctg);
        self.cache_put(id, ctg.clone());
        Ok(ctg)
    }

    /// The form of the stored task `row`: its `kind` column, or (rows stored before the
    /// column existed) its spec's.
    fn task_kind(&self, row: &store::TaskRow) -> Result<TaskKind, Problem> {
        match row.kind.as_deref().and_then(TaskKind::parse) {
            Some(kind) => Ok(kind),
            None => Ok(parse_stored(&row.spec)?.kind()),
        }
    }

    /// The stored task `row` and its path document: an explicit path's from its spec, a
    /// planning task's as stored with its success (`what` names the thing asked for in the
    /// 409 of a planning task that has not succeeded).
    fn path_document(
        &self,
        row: &store::TaskRow,
        what: &str,
    ) -> Result<(TaskSpec, PathDocument), Problem> {
        let spec = parse_stored(&row.spec)?;
        let document = match &spec {
            TaskSpec::Planning(_) => {
                let id = &row.id;
                if row.status != TaskStatus::Succeeded {
                    return Err(Problem::conflict(format!(
                        "task {id} is {}; its {what} exists once it has succeeded (poll GET /v1/tasks/{id} or watch /v1/tasks/{id}/events)",
                        row.status.as_str()
                    )));
                }
                let text = self.stored_path(id)?;
                PathDocument::from_json(&text).map_err(|e| {
                    Problem::internal(format!("the stored path no longer parses ({e})"))
                })?
            }
            TaskSpec::ExplicitPath(t) => t.document().map_err(|e| {
                Problem::internal(format!("the stored task no longer generates ({e})"))
            })?,
        };
        Ok((spec, document))
    }

    /// The stored path document (JSON) of the succeeded planning task `id`.
    fn stored_path(&self, id: &str) -> Result<String, Problem> {
        self.store
            .result_path(id)?
            .ok_or_else(|| {
                Problem::internal(format!(
                    "task {id} succeeded but its planned path is not in the database; submit the task again"
                ))
            })
    }

    fn task_row(&self, id: &str) -> Result<store::TaskRow, Problem> {
        self.store.task(id)?.ok_or_else(|| unknown_task(id))
    }
}

/// A stored task's spec, parsed (it was checked when it was accepted).
fn parse_stored(text: &str) -> Result<TaskSpec, Problem> {
    TaskSpec::from_json(text)
        .map_err(|e| Problem::internal(format!("the stored task no longer parses ({e})")))
}

fn unknown_task(id: &str) -> Problem {
    Problem::not_found(format!(
        "no task with id {id}; list tasks with GET /v1/tasks"
    ))
}

/// How many times a task that was running when the process stopped or died is run again;
/// interrupted once more, it fails (so that a task that crashes the process cannot keep the
/// server from coming up).
pub const MAX_RETRIES: u32 = 3;

/// The problem of a task interrupted `interruptions` times, more than [`MAX_RETRIES`].
fn interrupted_problem(interruptions: u32) -> Problem {
    Problem::new(
        axum::http::StatusCode::INTERNAL_SERVER_ERROR,
        "interrupted",
        "The task was interrupted too often",
        format!(
            "the server stopped or crashed {interruptions} times while this task ran (it was retried {MAX_RETRIES} times); it is not retried again. If it crashes the server, please report it with the task"
        ),
    )
}

/// Fails the tasks restart recovery gave up on, each with a problem saying why.
fn give_up(store: &Store, tasks: &[(String, u32)]) -> Result<(), StoreError> {
    for (id, interruptions) in tasks {
        let p = interrupted_problem(*interruptions);
        if store.transition(
            id,
            &[TaskStatus::Running],
            TaskStatus::Failed,
            1.0,
            Some(&views::problem_json(&p)),
            None,
        )? {
            tracing::error!(task = %id, interruptions, "task failed: interrupted too often");
        }
    }
    Ok(())
}

/// Marks silent executions `abandoned` ([`ServerConfig::execution_timeout`]), checking a few
/// times per timeout (at least every 5 s).
fn spawn_execution_sweeper(state: &AppState) -> JoinHandle<()> {
    let state = state.clone();
    let timeout = state.config.execution_timeout;
    let every = (timeout / 4).clamp(Duration::from_millis(50), Duration::from_secs(5));
    tokio::spawn(async move {
        let mut tick = tokio::time::interval(every);
        tick.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Delay);
        loop {
            tick.tick().await;
            let st = state.clone();
            match tokio::task::spawn_blocking(move || st.store.abandon_silent_executions(timeout))
                .await
            {
                Ok(Ok(ids)) => {
                    for id in ids {
                        tracing::warn!(execution = %id, ?timeout, "execution abandoned: its executor went silent");
                    }
                }
                Ok(Err(e)) => tracing::error!(error = %e, "sweeping silent executions failed"),
                Err(e) => tracing::error!(error = %e, "the execution sweeper stopped unexpectedly"),
            }
        }
    })
}

/// A running server.
#[derive(Debug)]
pub struct Server {
    addr: SocketAddr,
    shutdown: Option<oneshot::Sender<()>>,
    serve: JoinHandle<std::io::Result<()>>,
    workers: Vec<JoinHandle<()>>,
    /// The handlers' and workers' state (the store, the running tasks' cancel signals).
    state: AppState,
    /// Whether it speaks https.
    tls: bool,
}

impl Server {
    /// Opens the database, recovers unfinished tasks, starts the workers and listens.
    pub async fn bind(config: ServerConfig) -> Result<Server, ServerError> {
        // Before any reqwest client of this process is built (the tests' and benches').
        crate::tls::install_crypto_provider();
        let store = Store::open(&config.db)?;
        let recovered = store.recover(MAX_RETRIES)?;
        give_up(&store, &recovered.given_up)?;
        let state = AppState::new(store, config.clone());
        for id in recovered.requeued {
            state.jobs.push_recovered(id);
        }
        let mut workers = jobs::spawn_workers(&state, config.workers);
        workers.push(spawn_execution_sweeper(&state));
        let app = app(state.clone());
        let listener = TcpListener::bind(config.addr).await?;
        let addr = listener.local_addr()?;
        let (tx, rx) = oneshot::channel::<()>();
        let tls = config.tls.clone();
        let https = tls.is_some();
        let serve = tokio::spawn(async move {
            listener::serve(listener, app, config.connections, tls, rx).await
        });
        let db = if store::is_postgres_url(&config.db) {
            "postgres".to_owned() // the URL may hold a password
        } else {
            config.db.display().to_string()
        };
        tracing::info!(%addr, db = %db, workers = config.workers, "cfplan serving");
        Ok(Server {
            addr,
            shutdown: Some(tx),
            serve,
            workers,
            state,
            tls: https,
        })
    }

    /// The address the server listens on.
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// `http://<addr>`, or `https://<addr>` with TLS.
    pub fn url(&self) -> String {
        let scheme = if self.tls { "https" } else { "http" };
        format!("{scheme}://{}", self.addr)
    }

    /// Stops accepting connections and stops the workers; hands the tasks they were running
    /// back to the queue at once ([`Store::release`]: on PostgreSQL another replica takes them
    /// over without waiting for their leases to expire; on SQLite the next start runs them),
    /// without counting an interruption; then waits up to 5 s for open connections (streams
    /// are cut after that).
    pub async fn shutdown(mut self) -> Result<(), ServerError> {
        if let Some(tx) = self.shutdown.take() {
            let _ = tx.send(());
        }
        for w in &self.workers {
            w.abort();
        }
        for w in self.workers.drain(..) {
            let _ = w.await;
        }
        // The runs of the aborted workers stop too (their CPU work checks the token).
        self.state.jobs.cancel_running();
        let state = self.state.clone();
        match tokio::task::spawn_blocking(move || state.store.release()).await {
            Ok(Ok(ids)) => {
                for id in ids {
                    tracing::info!(task = %id, "shutting down: task handed back to the queue");
                    // To this process's streams; the store told the other replicas.
                    let _ = self.state.events.send(TaskEvent {
                        id,
                        status: TaskStatus::Queued,
                        progress: 0.0,
                    });
                }
            }
            Ok(Err(e)) => tracing::error!(
                error = %e,
                "shutting down: the running tasks could not be handed back (they are taken over once their leases expire, or at the next start)"
            ),
            Err(e) => tracing::error!(error = %e, "shutting down: releasing the tasks stopped"),
        }
        match tokio::time::timeout(Duration::from_secs(5), &mut self.serve).await {
            Ok(Ok(r)) => r.map_err(ServerError::from),
            Ok(Err(_)) => Ok(()),
            Err(_) => {
                self.serve.abort();
                Ok(())
            }
        }
    }

    /// Serves until `signal` completes, then shuts down.
    pub async fn run_until(self, signal: impl Future<Output = ()>) -> Result<(), ServerError> {
        signal.await;
        tracing::info!("shutting down");
        self.shutdown().await
    }
}

/// The whole application: API routes, docs, fallbacks and the layers.
fn app(state: AppState) -> axum::Router {
    let (api, _) = routes::api().split_for_parts();
    let spec = openapi::spec_for(&state.config.task_limits());
    let body_limit = state.config.body_limit;
    api.merge(SwaggerUi::new("/docs").url("/openapi.json", spec))
        .merge(viewer::router())
        .fallback(problem::not_found_fallback)
        .method_not_allowed_fallback(problem::method_not_allowed_fallback)
        .layer(middleware::from_fn_with_state(state.clone(), require_token))
        .layer(DefaultBodyLimit::max(body_limit))
        .layer(middleware::map_response(problem::ensure_problem))
        .layer(CatchPanicLayer::custom(problem::panic_problem))
        .layer(TraceLayer::new_for_http())
        .with_state(state)
}

/// When a token is configured, mutating requests need `Authorization: Bearer <token>`.
async fn require_token(State(state): State<AppState>, req: Request, next: Next) -> Response {
    if let Some(token) = state.config.token.as_deref() {
        let mutating = matches!(
            *req.method(),
            Method::POST | Method::PUT | Method::PATCH | Method::DELETE
        );
        if mutating {
            let given = req
                .headers()
                .get(axum::http::header::AUTHORIZATION)
                .and_then(|v| v.to_str().ok())
                .and_then(bearer_credentials);
            match given {
                Some(g) if constant_time_eq(g.as_bytes(), token.as_bytes()) => {}
                Some(_) => {
                    return Problem::unauthorized(
                        "the bearer token is wrong; use the value of CFPLAN_TOKEN the server was started with",
                    )
                    .into_response();
                }
                None => {
                    return Problem::unauthorized(
                        "this server requires a token for changes: send Authorization: Bearer <CFPLAN_TOKEN>",
                    )
                    .into_response();
                }
            }
        }
    }
    next.run(req).await
}

/// The credentials of a `Bearer` authorization (the scheme name is case-insensitive,
/// RFC 9110 §11.1).
fn bearer_credentials(value: &str) -> Option<&str> {
    let (scheme, credentials) = value.split_once(' ')?;
    scheme
        .eq_ignore_ascii_case("bearer")
        .then(|| credentials.trim_start_matches(' '))
}

fn constant_time_eq(a: &[u8], b: &[u8]) -> bool {
    a.len() == b.len() && a.iter().zip(b).fold(0u8, |acc, (x, y)| acc | (x ^ y)) == 0
}

/// A fresh random id with a one-letter prefix (`t…` tasks, `m…` models).
fn new_id(prefix: char) -> String {
    format!("{prefix}{:016x}", rand::random::<u64>())
}
