//! The accept loop: every connection is bounded in time and in number.
//!
//! `axum::serve` has no timeouts and no connection limit, so a slowloris client (headers sent
//! a byte at a time), an idle keep-alive connection or a stream reader that stopped reading
//! would hold a socket and a task for good. This loop serves the same router through
//! hyper-util's connection builder and adds, per [`ConnectionLimits`]:
//!
//! - a **header-read timeout** (hyper's own: the request head must arrive within it);
//! - an **idle timeout**: a connection with no byte read or written for that long is closed
//!   (keep-alive connections between requests, and any request that stalls);
//! - a **stalled-write timeout**: a response whose reader takes no byte for that long is
//!   dropped (a setpoint stream nobody reads);
//! - a **connection limit**: beyond it, new connections wait in the kernel's accept backlog
//!   until one closes;
//! - optionally **TLS** ([`ServerTls`], tokio-rustls): the handshake is bounded by the
//!   header-read timeout, and the clocks below watch the bytes on the wire, under TLS.
//!
//! The last two are enforced by [`WatchedIo`], a thin wrapper around the socket that tracks
//! when bytes last moved; the SSE route sends a keep-alive comment every 15 s, so an open
//! event stream is never idle.

use std::future::Future;
use std::io;
use std::pin::Pin;
use std::sync::Arc;
use std::task::{Context, Poll};
use std::time::Duration;

use hyper_util::rt::{TokioExecutor, TokioIo, TokioTimer};
use hyper_util::server::conn::auto::Builder;
use hyper_util::server::graceful::GracefulShutdown;
use hyper_util::service::TowerToHyperService;
use tokio::io::{AsyncRead, AsyncWrite, AsyncWriteExt, ReadBuf};
use tokio::net::{TcpListener, TcpStream};
use tokio::sync::{Semaphore, oneshot};
use tokio::time::{Instant, Sleep, sleep_until};
use tokio_rustls::TlsAcceptor;

use crate::tls::ServerTls;

/// How long and how many connections the server keeps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConnectionLimits {
    /// The request head (request line and headers) must arrive within this (default 10 s).
    pub header_read_timeout: Duration,
    /// A connection on which no byte moves for this long is closed (default 60 s).
    pub idle_timeout: Duration,
    /// A response whose reader takes no byte for this long is dropped (default 60 s).
    pub stalled_write_timeout: Duration,
    /// Connections served at once; more wait to be accepted (default 1024).
    pub max_connections: usize,
}

impl Default for ConnectionLimits {
    fn default() -> Self {
        Self {
            header_read_timeout: Duration::from_secs(10),
            idle_timeout: Duration::from_secs(60),
            stalled_write_timeout: Duration::from_secs(60),
            max_connections: 1024,
        }
    }
}

/// Serves `app` on `listener` under `limits` until `shutdown` fires; then stops accepting
/// and waits for the open connections to finish (the caller bounds that wait). With `tls`,
/// every connection is https: the TLS handshake must finish within the header-read timeout,
/// and a plain-HTTP request is answered with a plain 400 naming the mistake.
pub async fn serve(
    listener: TcpListener,
    app: axum::Router,
    limits: ConnectionLimits,
    tls: Option<ServerTls>,
    shutdown: oneshot::Receiver<()>,
) -> io::Result<()> {
    let mut builder = Builder::new(TokioExecutor::new());
    builder
        .http1()
        .timer(TokioTimer::new())
        .header_read_timeout(limits.header_read_timeout);
    builder.http2().timer(TokioTimer::new());
    let acceptor = tls.map(|t| TlsAcceptor::from(t.config()));
    let permits = Arc::new(Semaphore::new(limits.max_connections.max(1)));
    let graceful = GracefulShutdown::new();
    tokio::pin!(shutdown);
    loop {
        // A permit first: beyond the limit, connections wait in the accept backlog.
        let permit = tokio::select! {
            _ = &mut shutdown => break,
            p = permits.clone().acquire_owned() => p.expect("the semaphore is never closed"),
        };
        let (stream, peer) = tokio::select! {
            _ = &mut shutdown => break,
            accepted = listener.accept() => match accepted {
                Ok(a) => a,
                Err(e) => {
                    // Out of file descriptors and the like: back off instead of spinning.
                    tracing::warn!(error = %e, "accept failed");
                    tokio::time::sleep(Duration::from_millis(50)).await;
                    continue;
                }
            },
        };
        let service = TowerToHyperService::new(app.clone());
        let builder = builder.clone();
        let watcher = graceful.watcher();
        let acceptor = acceptor.clone();
        tokio::spawn(async move {
            let result = match acceptor {
                None => {
                    let io = TokioIo::new(WatchedIo::new(stream, &limits));
                    let connection = builder.serve_connection_with_upgrades(io, service);
                    watcher.watch(connection).await
                }
                Some(acceptor) => match tls_handshake(&acceptor, stream, &limits).await {
                    Ok(tls) => {
                        let connection =
                            builder.serve_connection_with_upgrades(TokioIo::new(tls), service);
                        watcher.watch(connection).await
                    }
                    Err(e) => Err(e.into()),
                },
            };
            if let Err(e) = result {
                tracing::debug!(%peer, error = %e, "connection closed with an error");
            }
            drop(permit);
        });
    }
    drop(listener);
    graceful.shutdown().await;
    Ok(())
}

/// The first byte of every TLS connection: a handshake record.
const TLS_HANDSHAKE_RECORD: u8 = 0x16;

/// What a plain-HTTP request to the https port gets (then the connection is closed): an
/// RFC 9457 problem telling the client to use https.
fn plain_http_answer() -> Vec<u8> {
    let body = r#"{"type":"urn:cfplan:problem:https-required","title":"This port serves https","status":400,"detail":"the server on this port speaks TLS: use an https:// URL instead of http://"}"#;
    format!(
        "HTTP/1.1 400 Bad Request\r\ncontent-type: application/problem+json\r\n\
         connection: close\r\ncontent-length: {}\r\n\r\n{body}",
        body.len()
    )
    .into_bytes()
}

/// The TLS side of a new connection, watched like a plain one ([`WatchedIo`] under the TLS
/// layer, so the idle and stalled-write clocks count bytes on the wire). The handshake must
/// finish within the header-read timeout. A client that speaks plain HTTP instead gets
/// [`plain_http_answer`] and an error here.
async fn tls_handshake(
    acceptor: &TlsAcceptor,
    stream: TcpStream,
    limits: &ConnectionLimits,
) -> io::Result<tokio_rustls::server::TlsStream<WatchedIo>> {
    let deadline = limits.header_read_timeout;
    let timed_out = |_| io::Error::new(io::ErrorKind::TimedOut, "TLS handshake timed out");
    let mut first = [0u8; 1];
    let n = tokio::time::timeout(deadline, stream.peek(&mut first))
        .await
        .map_err(timed_out)??;
    if n == 1 && first[0] != TLS_HANDSHAKE_RECORD {
        let mut stream = stream;
        let answer = async {
            stream.write_all(&plain_http_answer()).await?;
            stream.shutdown().await
        };
        let _ = tokio::time::timeout(deadline, answer).await;
        return Err(io::Error::new(
            io::ErrorKind::InvalidData,
            "a plain-HTTP request on the https port (answered 400)",
        ));
    }
    tokio::time::timeout(deadline, acceptor.accept(WatchedIo::new(stream, limits)))
        .await
        .map_err(timed_out)?
}

/// A socket that fails with [`io::ErrorKind::TimedOut`] when no byte has moved for the idle
/// timeout, or a write has waited for the reader longer than the stalled-write timeout.
///
/// The clocks are lazy, because this sits on the setpoint stream's hot path: a byte moved
/// only records the time (no timer is touched per write); the idle timer, when it fires,
/// checks that time and re-arms itself if bytes moved meanwhile; the stalled-write timer is
/// armed only when a write has to wait.
#[derive(Debug)]
pub struct WatchedIo {
    inner: TcpStream,
    idle_timeout: Duration,
    stalled_write_timeout: Duration,
    /// When bytes last moved.
    last_moved: Instant,
    /// Fires at the earliest time the connection may have been idle for the idle timeout.
    idle: Pin<Box<Sleep>>,
    /// Fires when the waiting write has waited for the stalled-write timeout.
    stalled: Pin<Box<Sleep>>,
    /// Whether a write is waiting (so `stalled` is armed).
    write_waiting: bool,
}

impl WatchedIo {
    /// Watches `inner` with the timeouts of `limits`.
    pub fn new(inner: TcpStream, limits: &ConnectionLimits) -> Self {
        let now = Instant::now();
        Self {
            inner,
            idle_timeout: limits.idle_timeout,
            stalled_write_timeout: limits.stalled_write_timeout,
            last_moved: now,
            idle: Box::pin(sleep_until(now + limits.idle_timeout)),
            stalled: Box::pin(sleep_until(now + limits.stalled_write_timeout)),
            write_waiting: false,
        }
    }

    /// `Err(TimedOut)` when no byte has moved for the idle timeout (registers the waker
    /// otherwise).
    fn poll_idle(&mut self, cx: &mut Context<'_>) -> io::Result<()> {
        while self.idle.as_mut().poll(cx).is_ready() {
            let due = self.last_moved + self.idle_timeout;
            if due <= Instant::now() {
                return Err(io::Error::new(
                    io::ErrorKind::TimedOut,
                    "connection idle for longer than the idle timeout",
                ));
            }
            // Bytes moved since the timer was set: set it again from then.
            self.idle.as_mut().reset(due);
        }
        Ok(())
    }
}

impl AsyncRead for WatchedIo {
    fn poll_read(
        self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &mut ReadBuf<'_>,
    ) -> Poll<io::Result<()>> {
        let this = self.get_mut();
        let before = buf.filled().len();
        match Pin::new(&mut this.inner).poll_read(cx, buf) {
            Poll::Ready(Ok(())) => {
                if buf.filled().len() > before {
                    this.last_moved = Instant::now();
                }
                Poll::Ready(Ok(()))
            }
            Poll::Ready(Err(e)) => Poll::Ready(Err(e)),
            Poll::Pending => {
                this.poll_idle(cx)?;
                Poll::Pending
            }
        }
    }
}

impl WatchedIo {
    /// What a write `result` means for the clocks: bytes taken restart both; a write left
    /// pending arms the stalled-write clock, and fails once it has run out.
    fn after_write(
        &mut self,
        cx: &mut Context<'_>,
        result: Poll<io::Result<usize>>,
    ) -> Poll<io::Result<usize>> {
        match result {
            Poll::Ready(r) => {
                if matches!(r, Ok(n) if n > 0) {
                    self.write_waiting = false;
                    self.last_moved = Instant::now();
                }
                Poll::Ready(r)
            }
            Poll::Pending => {
                if !self.write_waiting {
                    self.write_waiting = true;
                    let due = Instant::now() + self.stalled_write_timeout;
                    self.stalled.as_mut().reset(due);
                }
                if self.stalled.as_mut().poll(cx).is_ready() {
                    return Poll::Ready(Err(io::Error::new(
                        io::ErrorKind::TimedOut,
                        "the reader took no byte for longer than the stalled-write timeout",
                    )));
                }
                Poll::Pending
            }
        }
    }
}

impl AsyncWrite for WatchedIo {
    fn poll_write(
        self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        data: &[u8],
    ) -> Poll<io::Result<usize>> {
        let this = self.get_mut();
        let result = Pin::new(&mut this.inner).poll_write(cx, data);
        this.after_write(cx, result)
    }

    fn poll_write_vectored(
        self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        bufs: &[io::IoSlice<'_>],
    ) -> Poll<io::Result<usize>> {
        let this = self.get_mut();
        let result = Pin::new(&mut this.inner).poll_write_vectored(cx, bufs);
        this.after_write(cx, result)
    }

    fn is_write_vectored(&self) -> bool {
        self.inner.is_write_vectored()
    }

    fn poll_flush(self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        Pin::new(&mut self.get_mut().inner).poll_flush(cx)
    }

    fn poll_shutdown(self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        Pin::new(&mut self.get_mut().inner).poll_shutdown(cx)
    }
}
