//! `cfplan serve`: runs the HTTP service (https with `--tls-cert/--tls-key`) until Ctrl-C (or
//! SIGTERM).

use std::net::SocketAddr;
use std::path::PathBuf;
use std::time::Duration;

use cfplan::model::ModelLimits;
use cfplan::server::{ConnectionLimits, Server, ServerConfig};
use cfplan::task::TaskLimits;
use cfplan::tls::ServerTls;

/// Options of `cfplan serve`.
#[derive(Debug, clap::Args)]
pub struct ServeArgs {
    /// Address to listen on.
    #[arg(long, default_value = "127.0.0.1:8080")]
    addr: SocketAddr,
    /// The database: a SQLite file (created when missing), or a PostgreSQL URL
    /// (`postgres://user@host/db`, migrated on start) that several replicas share.
    #[arg(long, env = "CFPLAN_DB", default_value = "cfplan.db")]
    db: PathBuf,
    /// On PostgreSQL: seconds a claimed task stays this replica's without a heartbeat (it is
    /// renewed every third of it); a dead replica's tasks are taken over after it.
    #[arg(long, default_value_t = 10.0)]
    lease: f64,
    /// Tasks run concurrently.
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u16).range(1..))]
    workers: u16,
    /// Tasks that may wait for a worker before submissions get 429.
    #[arg(long, default_value_t = 64)]
    queue: usize,
    /// Largest request body (bytes).
    #[arg(long, default_value_t = 16 << 20)]
    body_limit: usize,
    /// Time budget of one task (seconds).
    #[arg(long, default_value_t = 60.0)]
    task_budget: f64,
    /// Most vertices of a posted model.
    #[arg(long, default_value_t = ModelLimits::default().max_vertices)]
    max_model_vertices: usize,
    /// Most faces of a posted model.
    #[arg(long, default_value_t = ModelLimits::default().max_faces)]
    max_model_faces: usize,
    /// Highest setpoint rate a task may ask for (Hz); faster tasks get 422.
    #[arg(long, default_value_t = TaskLimits::default().max_rate_hz)]
    max_rate: f64,
    /// Most setpoints of one task; a task that would stream more fails with 422.
    #[arg(long, default_value_t = TaskLimits::default().max_setpoints)]
    max_setpoints: u64,
    /// Seconds a client may take to send a request's head (line and headers).
    #[arg(long, default_value_t = ConnectionLimits::default().header_read_timeout.as_secs_f64())]
    header_read_timeout: f64,
    /// Seconds a connection may stay without any byte moving (idle keep-alive included).
    #[arg(long, default_value_t = ConnectionLimits::default().idle_timeout.as_secs_f64())]
    idle_timeout: f64,
    /// Seconds a response may wait for its reader to take a byte before it is dropped.
    #[arg(long, default_value_t = ConnectionLimits::default().stalled_write_timeout.as_secs_f64())]
    stalled_write_timeout: f64,
    /// Connections served at once; more wait to be accepted.
    #[arg(long, default_value_t = ConnectionLimits::default().max_connections as u64,
          value_parser = clap::value_parser!(u64).range(1..))]
    max_connections: u64,
    /// Seconds a running execution may send nothing before it becomes `abandoned`.
    #[arg(long, default_value_t = 120.0)]
    execution_timeout: f64,
    /// Serve https with this PEM certificate chain (leaf first; needs --tls-key). Without it
    /// the server speaks plain http.
    #[arg(long, value_name = "PEM", requires = "tls_key")]
    tls_cert: Option<PathBuf>,
    /// The PEM private key (PKCS#8, PKCS#1 or SEC1) of --tls-cert.
    #[arg(long, value_name = "PEM", requires = "tls_cert")]
    tls_key: Option<PathBuf>,
}

/// A positive number of seconds as a [`Duration`], or the flag's error.
fn positive_seconds(flag: &str, s: f64) -> Result<Duration, String> {
    Duration::try_from_secs_f64(s)
        .ok()
        .filter(|d| !d.is_zero())
        .ok_or_else(|| format!("--{flag} must be a positive number of seconds"))
}

/// Starts the server and serves until interrupted. `CFPLAN_TOKEN`, when set, is the bearer
/// token mutating requests need; `RUST_LOG` sets the log filter (default `info`).
pub fn run(args: ServeArgs) -> Result<(), Box<dyn std::error::Error>> {
    // Colour codes only for a person at a terminal: a container's log collector or a file
    // gets plain text.
    tracing_subscriber::fmt()
        .with_ansi(std::io::IsTerminal::is_terminal(&std::io::stdout()))
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info")),
        )
        .init();
    let task_budget = positive_seconds("task-budget", args.task_budget)?;
    let connections = ConnectionLimits {
        header_read_timeout: positive_seconds("header-read-timeout", args.header_read_timeout)?,
        idle_timeout: positive_seconds("idle-timeout", args.idle_timeout)?,
        stalled_write_timeout: positive_seconds(
            "stalled-write-timeout",
            args.stalled_write_timeout,
        )?,
        max_connections: usize::try_from(args.max_connections)?,
    };
    if !(args.max_rate.is_finite() && args.max_rate > 0.0) {
        return Err("--max-rate must be a positive number of Hz".into());
    }
    let tls = match (&args.tls_cert, &args.tls_key) {
        (Some(cert), Some(key)) => Some(ServerTls::from_pem_files(cert, key)?),
        _ => None,
    };
    let config = ServerConfig {
        tls,
        addr: args.addr,
        db: args.db,
        workers: usize::from(args.workers),
        queue: args.queue,
        body_limit: args.body_limit,
        task_budget,
        max_rate_hz: args.max_rate,
        max_setpoints: args.max_setpoints,
        connections,
        execution_timeout: positive_seconds("execution-timeout", args.execution_timeout)?,
        lease: positive_seconds("lease", args.lease)?,
        token: std::env::var("CFPLAN_TOKEN").ok().filter(|t| !t.is_empty()),
        model_limits: ModelLimits {
            max_vertices: args.max_model_vertices,
            max_faces: args.max_model_faces,
            ..ModelLimits::default()
        },
        ..ServerConfig::default()
    };
    let runtime = tokio::runtime::Runtime::new()?;
    runtime.block_on(async move {
        let server = Server::bind(config).await?;
        say!(
            "cfplan serving on {} (docs at {}/docs)",
            server.url(),
            server.url()
        )?;
        server.run_until(shutdown_signal()).await?;
        Ok(())
    })
}

async fn shutdown_signal() {
    let ctrl_c = async {
        let _ = tokio::signal::ctrl_c().await;
    };
    #[cfg(unix)]
    let term = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut s) => {
                s.recv().await;
            }
            Err(_) => std::future::pending::<()>().await,
        }
    };
    #[cfg(not(unix))]
    let term = std::future::pending::<()>();
    tokio::select! {
        _ = ctrl_c => {},
        _ = term => {},
    }
}
