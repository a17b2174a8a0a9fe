//! The telemetry uplink: sends the run's telemetry records to
//! `POST /v1/executions/{id}/telemetry` on a thread of its own, and keeps what cannot be sent
//! through a server outage in a bounded buffer.
//!
//! - The control loop hands over records in batches ([`Uplink::push`]) and never waits on the
//!   network.
//! - The thread keeps the records not yet acknowledged by the server in tick order, in a
//!   buffer of at most [`UplinkConfig::capacity`] records. When a POST fails in transit (no
//!   connection, a timeout, a 5xx or 429 answer) the records stay in the buffer and are sent
//!   again, oldest first, after a backoff (doubling from 100 ms to 2 s), on a fresh
//!   connection; the records of a run therefore reach the server in order once it is back.
//! - **Overflow**: when the buffer is full, the *oldest* records are dropped (the newest
//!   telemetry is the most useful to whoever watches the run); they are counted in
//!   [`Delivery::dropped`], which the executor reports in its summary and to the server.
//! - A POST refused with a 4xx other than 429 (a bad record, an unknown execution) is not sent
//!   again: its records count as [`Delivery::refused`].
//! - A resent batch is harmless: the server stores one record per `tick` (a resent tick
//!   replaces the earlier record), so a batch whose answer was lost and that is sent again
//!   leaves no duplicate.
//! - When the run is over ([`Uplink::finish`]) the thread keeps trying for
//!   [`UplinkConfig::flush_timeout`]; what is still not sent then counts as
//!   [`Delivery::unsent`].
//!
//! After each acknowledged batch the thread calls the `on_ack` hook with the last record the
//! server holds (the executor's checkpoint uses it, see [`super::checkpoint`]).

use std::collections::VecDeque;
use std::sync::mpsc::{self, RecvTimeoutError, TryRecvError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use super::retry::{Access, http_client};
use super::telemetry::TelemetryRecord;

/// Records per POST.
pub const BATCH: usize = 500;

/// How the uplink buffers and gives up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UplinkConfig {
    /// Most records kept while they cannot be sent (oldest dropped beyond it). Default
    /// 30 000: five minutes of telemetry at 100 Hz, about 25 MB.
    pub capacity: usize,
    /// How long the uplink keeps trying to send what is left once the run is over. Default
    /// 30 s.
    pub flush_timeout: Duration,
    /// The longest pause between two attempts during an outage. Default 2 s.
    pub max_backoff: Duration,
    /// The timeout of one POST. Default 10 s.
    pub request_timeout: Duration,
}

impl Default for UplinkConfig {
    fn default() -> Self {
        Self {
            capacity: 30_000,
            flush_timeout: Duration::from_secs(30),
            max_backoff: Duration::from_secs(2),
            request_timeout: Duration::from_secs(10),
        }
    }
}

/// What became of a run's telemetry. Reported in the executor's summary (`telemetry` in
/// `summary.json`) and in the summary sent with `POST /v1/executions/{id}/finish`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Delivery {
    /// Records the server acknowledged.
    pub sent: u64,
    /// Records dropped, oldest first, because the buffer was full during an outage.
    pub dropped: u64,
    /// Records the server refused (a 4xx answer other than 429); not sent again.
    pub refused: u64,
    /// Records still not sent when the uplink gave up ([`UplinkConfig::flush_timeout`]).
    pub unsent: u64,
    /// The buffer's bound (records).
    pub capacity: u64,
    /// The most records the buffer held at once.
    pub peak_buffered: u64,
    /// POSTs that failed in transit and were sent again.
    pub failed_attempts: u64,
}

impl Delivery {
    /// Whether every record reached the server.
    pub fn complete(&self) -> bool {
        self.dropped == 0 && self.refused == 0 && self.unsent == 0
    }
}

/// The control loop's end of the uplink.
#[derive(Debug)]
pub struct Uplink {
    tx: Option<mpsc::Sender<Vec<TelemetryRecord>>>,
    thread: Option<JoinHandle<Result<Delivery, String>>>,
}

/// Called with the last record the server acknowledged, after each acknowledged batch.
pub type AckHook = Box<dyn FnMut(&TelemetryRecord) + Send>;

impl Uplink {
    /// Starts the uplink thread for `POST {base}/v1/executions/{execution}/telemetry`.
    pub fn start(
        base: &str,
        execution: &str,
        access: &Access,
        config: UplinkConfig,
        on_ack: Option<AckHook>,
    ) -> Self {
        let (tx, rx) = mpsc::channel::<Vec<TelemetryRecord>>();
        let url = format!(
            "{}/v1/executions/{execution}/telemetry",
            base.trim_end_matches('/')
        );
        let access = access.clone();
        let thread = std::thread::spawn(move || {
            let rt = tokio::runtime::Builder::new_current_thread()
                .enable_all()
                .build()
                .map_err(|e| e.to_string())?;
            let http = http_client(&access).map_err(|e| e.to_string())?;
            let post = |body: Vec<u8>| {
                rt.block_on(async {
                    let r = http
                        .post(&url)
                        .header("content-type", "application/x-ndjson")
                        .timeout(config.request_timeout)
                        .body(body)
                        .send()
                        .await;
                    match r {
                        Ok(r) if r.status().is_success() => Ok(()),
                        Ok(r) if r.status().as_u16() == 429 || r.status().is_server_error() => Err(
                            PostError::Transient(format!("server answered {}", r.status())),
                        ),
                        Ok(r) => {
                            let status = r.status();
                            let body = r.text().await.unwrap_or_default();
                            Err(PostError::Refused(format!(
                                "server answered {status}: {body}"
                            )))
                        }
                        Err(e) => Err(PostError::Transient(e.to_string())),
                    }
                })
            };
            Ok(drain(rx, config, post, on_ack))
        });
        Self {
            tx: Some(tx),
            thread: Some(thread),
        }
    }

    /// Hands a batch of records (in tick order) to the uplink; never blocks.
    pub fn push(&self, batch: Vec<TelemetryRecord>) {
        if let Some(tx) = &self.tx
            && !batch.is_empty()
        {
            let _ = tx.send(batch);
        }
    }

    /// Ends the run's telemetry: waits until everything is sent, or until
    /// [`UplinkConfig::flush_timeout`] has passed, and says what became of the records.
    pub fn finish(mut self) -> Result<Delivery, String> {
        self.tx = None;
        match self.thread.take() {
            Some(t) => t
                .join()
                .unwrap_or_else(|_| Err("the telemetry thread panicked".into())),
            None => Err("the uplink was already finished".into()),
        }
    }
}

/// Why one POST failed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum PostError {
    /// In transit (connection, timeout, 5xx, 429): sent again later.
    Transient(String),
    /// Refused (4xx): not sent again.
    Refused(String),
}

/// The uplink's loop, with the POST injected (unit tests use a scripted one): takes batches
/// from `rx` into the bounded buffer, sends the oldest [`BATCH`] records at a time, keeps them
/// through transient failures, and returns once `rx` is closed and the buffer is empty (or the
/// flush timeout has passed).
pub(crate) fn drain(
    rx: mpsc::Receiver<Vec<TelemetryRecord>>,
    config: UplinkConfig,
    mut post: impl FnMut(Vec<u8>) -> Result<(), PostError>,
    mut on_ack: Option<AckHook>,
) -> Delivery {
    let capacity = config.capacity.max(1);
    let mut d = Delivery {
        capacity: capacity as u64,
        ..Delivery::default()
    };
    let mut pending: VecDeque<TelemetryRecord> = VecDeque::with_capacity(capacity.min(4 * BATCH));
    let mut closed = false;
    let mut closed_at: Option<Instant> = None;
    // When the next attempt may be made (after a failure), and the pause after the next one.
    let mut retry_at: Option<Instant> = None;
    let first_pause = Duration::from_millis(100).min(config.max_backoff);
    let mut pause = first_pause;
    let mut body = Vec::with_capacity(BATCH * 1024);
    let take = |batch: Vec<TelemetryRecord>, pending: &mut VecDeque<_>, d: &mut Delivery| {
        for r in batch {
            if pending.len() >= capacity {
                pending.pop_front();
                d.dropped += 1;
            }
            pending.push_back(r);
        }
        d.peak_buffered = d.peak_buffered.max(pending.len() as u64);
    };
    loop {
        // Take what has come: wait when there is nothing to send or while backing off.
        if !closed {
            let now = Instant::now();
            let got = match retry_at.filter(|t| *t > now) {
                _ if pending.is_empty() => rx.recv().map_err(|_| RecvTimeoutError::Disconnected),
                Some(t) => rx.recv_timeout(t - now),
                None => Err(RecvTimeoutError::Timeout),
            };
            match got {
                Ok(b) => take(b, &mut pending, &mut d),
                Err(RecvTimeoutError::Disconnected) => closed = true,
                Err(RecvTimeoutError::Timeout) => {}
            }
            loop {
                match rx.try_recv() {
                    Ok(b) => take(b, &mut pending, &mut d),
                    Err(TryRecvError::Disconnected) => {
                        closed = true;
                        break;
                    }
                    Err(TryRecvError::Empty) => break,
                }
            }
        }
        if closed {
            let since = *closed_at.get_or_insert_with(Instant::now);
            if pending.is_empty() {
                break;
            }
            let now = Instant::now();
            let deadline = since + config.flush_timeout;
            if now >= deadline {
                break;
            }
            if let Some(t) = retry_at.filter(|t| *t > now) {
                std::thread::sleep(t.min(deadline) - now);
                continue;
            }
        } else if pending.is_empty() || retry_at.is_some_and(|t| t > Instant::now()) {
            continue;
        }

        let n = pending.len().min(BATCH);
        body.clear();
        for r in pending.range(..n) {
            if serde_json::to_writer(&mut body, r).is_ok() {
                body.push(b'\n');
            }
        }
        match post(body.clone()) {
            Ok(()) => {
                if let Some(hook) = on_ack.as_mut() {
                    hook(&pending[n - 1]);
                }
                pending.drain(..n);
                d.sent += n as u64;
                retry_at = None;
                pause = first_pause;
            }
            Err(PostError::Refused(e)) => {
                tracing::warn!(error = %e, records = n, "telemetry batch refused; not sent again");
                pending.drain(..n);
                d.refused += n as u64;
            }
            Err(PostError::Transient(e)) => {
                d.failed_attempts += 1;
                if d.failed_attempts == 1 || retry_at.is_none() {
                    tracing::warn!(error = %e, buffered = pending.len(), "telemetry not delivered; buffering and trying again");
                }
                retry_at = Some(Instant::now() + pause);
                pause = (pause * 2).min(config.max_backoff);
            }
        }
    }
    d.unsent = pending.len() as u64;
    d
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::{Arc, Mutex};

    use crate::executor::telemetry::test_record as record;

    fn ticks(body: &[u8]) -> Vec<u64> {
        body.split(|b| *b == b'\n')
            .filter(|l| !l.is_empty())
            .map(|l| serde_json::from_slice::<TelemetryRecord>(l).unwrap().tick)
            .collect()
    }

    fn quick() -> UplinkConfig {
        UplinkConfig {
            max_backoff: Duration::from_millis(5),
            flush_timeout: Duration::from_secs(5),
            ..UplinkConfig::default()
        }
    }

    /// A server that is down for the first `down` POSTs: every record still arrives, once,
    /// in tick order.
    #[test]
    fn an_outage_delays_records_but_loses_none() {
        let (tx, rx) = mpsc::channel();
        for start in (0..2000).step_by(100) {
            tx.send((start..start + 100).map(record).collect()).unwrap();
        }
        drop(tx);
        let mut got = Vec::new();
        let mut calls = 0;
        let acked = Arc::new(Mutex::new(None));
        let hook_acked = acked.clone();
        let d = drain(
            rx,
            quick(),
            |body| {
                calls += 1;
                if calls <= 7 {
                    return Err(PostError::Transient("down".into()));
                }
                got.extend(ticks(&body));
                Ok(())
            },
            Some(Box::new(move |r| {
                *hook_acked.lock().unwrap() = Some(r.tick)
            })),
        );
        assert_eq!(got, (0..2000).collect::<Vec<_>>());
        assert_eq!(d.sent, 2000);
        assert_eq!(d.failed_attempts, 7);
        assert!(d.complete(), "{d:?}");
        assert_eq!(*acked.lock().unwrap(), Some(1999));
    }

    /// A full buffer drops its oldest records and counts them; the rest arrive in order.
    #[test]
    fn a_full_buffer_drops_the_oldest_records_and_counts_them() {
        let (tx, rx) = mpsc::channel();
        tx.send((0..1000).map(record).collect()).unwrap();
        drop(tx);
        let mut got = Vec::new();
        let mut up = false;
        let d = drain(
            rx,
            UplinkConfig {
                capacity: 300,
                ..quick()
            },
            |body| {
                // Down until every batch has been taken into the buffer.
                if !up {
                    up = true;
                    return Err(PostError::Transient("down".into()));
                }
                got.extend(ticks(&body));
                Ok(())
            },
            None,
        );
        assert_eq!(got, (700..1000).collect::<Vec<_>>());
        assert_eq!(d.dropped, 700);
        assert_eq!(d.peak_buffered, 300);
        assert_eq!(d.sent, 300);
        assert!(!d.complete());
    }

    /// A server that never comes back: the uplink gives up after its flush timeout and counts
    /// what is left.
    #[test]
    fn gives_up_after_the_flush_timeout() {
        let (tx, rx) = mpsc::channel();
        tx.send((0..10).map(record).collect()).unwrap();
        drop(tx);
        let started = Instant::now();
        let d = drain(
            rx,
            UplinkConfig {
                flush_timeout: Duration::from_millis(100),
                ..quick()
            },
            |_| Err(PostError::Transient("down".into())),
            None,
        );
        assert!(started.elapsed() < Duration::from_secs(2));
        assert_eq!(d.unsent, 10);
        assert_eq!(d.sent, 0);
        assert!(d.failed_attempts >= 2);
    }

    /// A refused batch is not sent again.
    #[test]
    fn a_refused_batch_is_not_sent_again() {
        let (tx, rx) = mpsc::channel();
        tx.send((0..(BATCH as u64 + 10)).map(record).collect())
            .unwrap();
        drop(tx);
        let mut calls = 0;
        let d = drain(
            rx,
            quick(),
            |_| {
                calls += 1;
                if calls == 1 {
                    Err(PostError::Refused("400".into()))
                } else {
                    Ok(())
                }
            },
            None,
        );
        assert_eq!(calls, 2);
        assert_eq!(d.refused, BATCH as u64);
        assert_eq!(d.sent, 10);
    }
}
