//! The PostgreSQL backend: several replicas on one database.
//!
//! - Driver: `tokio-postgres` with a `deadpool-postgres` pool. The [`Store`](super::Store)
//!   interface is synchronous (its SQLite twin is, and every caller is written for it), so
//!   this backend owns a small tokio runtime of its own for the driver's I/O and each call
//!   waits for its statement's answer on a channel — the way a caller waited for SQLite's
//!   mutex. The statements are short (one round trip or a short transaction each).
//! - Schema: `migrations/NNNN_*.sql`, embedded, applied in order under an advisory lock (so
//!   replicas starting together migrate once) and recorded in `schema_version`. Hand-written
//!   rather than `refinery`: refinery's rusqlite support pins rusqlite versions of its own,
//!   which would clash with ours over the bundled `sqlite3` link, and a list of files and one
//!   table is all either backend needs.
//! - Queue ([`claim`](Postgres::claim)): `SELECT … FOR UPDATE SKIP LOCKED` of the oldest
//!   queued task, or of a running one whose lease expired; the lease (replica id, expiry,
//!   heartbeat) is extended by the worker's heartbeat.
//! - Events: `NOTIFY cfplan_events` with the change (and its origin replica) as JSON, sent in
//!   order by one task; `NOTIFY cfplan_queue` on insert, with the task and its origin replica
//!   as JSON ([`queue_payload`]). Each replica `LISTEN`s on one dedicated connection
//!   (reconnecting when it drops) and hands the other replicas' notices to the server.

use std::future::Future;
use std::sync::Mutex;
use std::time::Duration;

use deadpool_postgres::{Manager, ManagerConfig, Pool, RecyclingMethod};
use futures_util::StreamExt;
use tokio::sync::mpsc;
use tokio_postgres::{AsyncMessage, NoTls};

use super::{Notice, StoreError, TaskEvent};

mod executions;
mod tasks;

/// The migrations, in order: (version, SQL).
const MIGRATIONS: &[(i32, &str)] = &[(1, include_str!("migrations/0001_schema.sql"))];

/// The advisory lock that serialises migrations between replicas.
const MIGRATION_LOCK: i64 = 0x6366_706c_616e;

/// The channel of task events.
const EVENTS: &str = "cfplan_events";
/// The channel that says a task was queued.
const QUEUE: &str = "cfplan_queue";

/// A PostgreSQL database shared by replicas.
pub struct Postgres {
    runtime: Option<tokio::runtime::Runtime>,
    pool: Pool,
    replica: String,
    notices: Mutex<Option<mpsc::UnboundedReceiver<Notice>>>,
    outbox: mpsc::UnboundedSender<String>,
}

impl std::fmt::Debug for Postgres {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Postgres")
            .field("replica", &self.replica)
            .field("pool", &self.pool.status())
            .finish_non_exhaustive()
    }
}

/// The event payload of `NOTIFY cfplan_events`.
#[derive(serde::Serialize, serde::Deserialize)]
struct EventPayload {
    origin: String,
    #[serde(flatten)]
    event: TaskEvent,
}

/// The `NOTIFY cfplan_events` payload of `event` sent by replica `origin`.
fn event_payload(origin: &str, event: &TaskEvent) -> Option<String> {
    serde_json::to_string(&EventPayload {
        origin: origin.to_owned(),
        event: event.clone(),
    })
    .ok()
}

/// The payload of `NOTIFY cfplan_queue`.
#[derive(serde::Serialize, serde::Deserialize)]
struct QueuePayload {
    origin: String,
    id: String,
}

/// The `NOTIFY cfplan_queue` payload saying that replica `origin` queued task `id`.
fn queue_payload(origin: &str, id: &str) -> String {
    serde_json::json!({ "origin": origin, "id": id }).to_string()
}

/// The notice of a `cfplan_queue` payload; `None` for this replica's own. A payload that is
/// not [`QueuePayload`] JSON is a bare task id (of a replica that did not say its origin).
fn queue_notice(payload: &str, replica: &str) -> Option<Notice> {
    match serde_json::from_str::<QueuePayload>(payload) {
        Ok(p) if p.origin == replica => None,
        Ok(p) => Some(Notice::Queued {
            origin: Some(p.origin),
            id: p.id,
        }),
        Err(_) => Some(Notice::Queued {
            origin: None,
            id: payload.to_owned(),
        }),
    }
}

impl Postgres {
    /// Connects to `url` (`postgres://user@host/db`, or with `?host=/socket/dir`), applies
    /// the migrations and starts listening.
    pub fn connect(url: &str) -> Result<Self, StoreError> {
        let config: tokio_postgres::Config = url
            .parse()
            .map_err(|e| StoreError::Settings(format!("{e} (in the --db URL)")))?;
        let runtime = tokio::runtime::Builder::new_multi_thread()
            .worker_threads(1)
            .thread_name("cfplan-postgres")
            .enable_all()
            .build()
            .map_err(|e| StoreError::Settings(format!("starting the database runtime: {e}")))?;
        let manager = Manager::from_config(
            config.clone(),
            NoTls,
            ManagerConfig {
                recycling_method: RecyclingMethod::Fast,
            },
        );
        let pool = Pool::builder(manager)
            .max_size(8)
            .runtime(deadpool_postgres::Runtime::Tokio1)
            .wait_timeout(Some(Duration::from_secs(10)))
            .create_timeout(Some(Duration::from_secs(10)))
            .build()
            .map_err(|e| StoreError::Settings(e.to_string()))?;
        let (outbox, outgoing) = mpsc::unbounded_channel();
        let (notices_tx, notices) = mpsc::unbounded_channel();
        let store = Self {
            runtime: Some(runtime),
            pool,
            replica: format!("r{:016x}", rand::random::<u64>()),
            notices: Mutex::new(Some(notices)),
            outbox,
        };
        let pool = store.pool.clone();
        store.run(async move { migrate(&pool).await })?;
        let rt = store.rt();
        rt.spawn(send_notifications(store.pool.clone(), outgoing));
        rt.spawn(listen(config, store.replica.clone(), notices_tx));
        Ok(store)
    }

    fn rt(&self) -> &tokio::runtime::Handle {
        self.runtime
            .as_ref()
            .map(|r| r.handle())
            .expect("the runtime lives as long as the store")
    }

    /// Runs `work` on the backend's runtime and waits for its answer (from any thread, in or
    /// out of another runtime).
    fn run<T, F>(&self, work: F) -> Result<T, StoreError>
    where
        T: Send + 'static,
        F: Future<Output = Result<T, StoreError>> + Send + 'static,
    {
        let (tx, rx) = std::sync::mpsc::sync_channel(1);
        self.rt().spawn(async move {
            let _ = tx.send(work.await);
        });
        rx.recv().map_err(|_| StoreError::Closed)?
    }

    /// This replica's id: the worker id of its leases.
    pub fn replica(&self) -> &str {
        &self.replica
    }

    /// Sends `event` to every replica (`NOTIFY`), after the ones sent before it.
    pub fn publish(&self, event: &TaskEvent) {
        if let Some(text) = event_payload(&self.replica, event) {
            let _ = self.outbox.send(text);
        }
    }

    /// The notices this replica listens to, once.
    pub fn notices(&self) -> Option<mpsc::UnboundedReceiver<Notice>> {
        self.notices
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .take()
    }
}

impl Drop for Postgres {
    fn drop(&mut self) {
        // Dropping a runtime blocks; the store may be dropped inside another runtime.
        if let Some(rt) = self.runtime.take() {
            rt.shutdown_background();
        }
    }
}

/// Applies the migrations the database has not seen, in one transaction.
async fn migrate(pool: &Pool) -> Result<(), StoreError> {
    let mut client = pool.get().await?;
    let tx = client.transaction().await?;
    tx.execute("SELECT pg_advisory_xact_lock($1)", &[&MIGRATION_LOCK])
        .await?;
    tx.batch_execute(
        "CREATE TABLE IF NOT EXISTS schema_version (
             version INTEGER PRIMARY KEY,
             applied_at TIMESTAMPTZ NOT NULL DEFAULT now())",
    )
    .await?;
    let current: i32 = tx
        .query_one("SELECT COALESCE(MAX(version), 0) FROM schema_version", &[])
        .await?
        .get(0);
    for (version, sql) in MIGRATIONS {
        if *version > current {
            tx.batch_execute(sql).await?;
            tx.execute(
                "INSERT INTO schema_version (version) VALUES ($1)",
                &[version],
            )
            .await?;
            tracing::info!(version, "database migrated");
        }
    }
    tx.commit().await?;
    Ok(())
}

/// Sends the queued `NOTIFY cfplan_events` payloads one after the other (so that replicas see
/// a task's changes in order), retrying a failed one once.
async fn send_notifications(pool: Pool, mut outgoing: mpsc::UnboundedReceiver<String>) {
    while let Some(payload) = outgoing.recv().await {
        for attempt in 0..2 {
            let sent = async {
                let client = pool.get().await?;
                client
                    .execute("SELECT pg_notify($1, $2)", &[&EVENTS, &payload])
                    .await?;
                Ok::<_, StoreError>(())
            }
            .await;
            match sent {
                Ok(()) => break,
                Err(e) if attempt == 1 => {
                    tracing::warn!(error = %e, "an event could not be sent to the other replicas")
                }
                Err(_) => {}
            }
        }
    }
}

/// Listens on the queue and event channels, handing each notice (but this replica's own) to
/// `notices`; reconnects after a second when the connection drops. Says [`Notice::Missed`]
/// after each (re)connection: tasks may have been queued meanwhile.
async fn listen(
    config: tokio_postgres::Config,
    replica: String,
    notices: mpsc::UnboundedSender<Notice>,
) {
    while !notices.is_closed() {
        match config.connect(NoTls).await {
            Ok((client, mut connection)) => {
                let (tx, mut rx) = mpsc::unbounded_channel();
                let pump = tokio::spawn(async move {
                    let mut messages =
                        futures_util::stream::poll_fn(move |cx| connection.poll_message(cx));
                    while let Some(message) = messages.next().await {
                        match message {
                            Ok(AsyncMessage::Notification(n)) => {
                                if tx.send(n).is_err() {
                                    break;
                                }
                            }
                            Ok(_) => {}
                            Err(e) => {
                                tracing::warn!(error = %e, "the database's event connection dropped");
                                break;
                            }
                        }
                    }
                });
                let listening = client
                    .batch_execute(&format!("LISTEN {QUEUE}; LISTEN {EVENTS}"))
                    .await;
                if listening.is_ok() && notices.send(Notice::Missed).is_ok() {
                    while let Some(n) = rx.recv().await {
                        let notice = if n.channel() == QUEUE {
                            match queue_notice(n.payload(), &replica) {
                                Some(notice) => notice,
                                None => continue,
                            }
                        } else {
                            match serde_json::from_str::<EventPayload>(n.payload()) {
                                Ok(p) if p.origin != replica => Notice::Event {
                                    origin: p.origin,
                                    event: p.event,
                                },
                                _ => continue,
                            }
                        };
                        if notices.send(notice).is_err() {
                            break;
                        }
                    }
                }
                pump.abort();
            }
            Err(e) => tracing::warn!(error = %e, "listening to the database failed; retrying"),
        }
        tokio::time::sleep(Duration::from_secs(1)).await;
    }
}

/// `now()` plus `d`, as a SQL parameter (seconds).
fn seconds(d: Duration) -> f64 {
    d.as_secs_f64()
}
