//! The listener's limits over raw TCP on 127.0.0.1: a slowloris client, an idle keep-alive
//! connection, a stream nobody reads, and the connection limit. Each limit is set short
//! here, and each test also checks the connection is still open just before the limit.

mod common;

use std::time::{Duration, Instant};

use cfplan::server::ConnectionLimits;
use common::{FIXTURE, TempDir, TestServer, config, with};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::{TcpSocket, TcpStream};

/// A server with `limits` (the rest as the other integration tests have it).
async fn server(dir: &TempDir, limits: ConnectionLimits) -> TestServer {
    TestServer::start(cfplan::server::ServerConfig {
        connections: limits,
        ..config(dir.db())
    })
    .await
}

/// Long limits, but for those a test shortens.
fn long() -> ConnectionLimits {
    ConnectionLimits {
        header_read_timeout: Duration::from_secs(30),
        idle_timeout: Duration::from_secs(30),
        stalled_write_timeout: Duration::from_secs(30),
        max_connections: 64,
    }
}

fn addr(s: &TestServer) -> std::net::SocketAddr {
    s.server.addr()
}

/// Reads until the peer closes or `within` passes; `Some(elapsed)` when it closed (EOF or a
/// reset), `None` when it was still open at the end.
async fn closed_within(stream: &mut TcpStream, within: Duration) -> Option<Duration> {
    let started = Instant::now();
    let mut buf = [0u8; 4096];
    loop {
        let left = within.checked_sub(started.elapsed())?;
        match tokio::time::timeout(left, stream.read(&mut buf)).await {
            Err(_) => return None,
            Ok(Ok(0) | Err(_)) => return Some(started.elapsed()),
            Ok(Ok(_)) => continue,
        }
    }
}

/// Reads one whole `GET /healthz` answer (its body is small and has a content length).
async fn read_healthz_answer(stream: &mut TcpStream) -> String {
    let mut got = Vec::new();
    let mut buf = [0u8; 4096];
    while !String::from_utf8_lossy(&got).contains("\"status\"") {
        let n = stream.read(&mut buf).await.expect("read");
        assert!(
            n > 0,
            "closed before the answer: {:?}",
            String::from_utf8_lossy(&got)
        );
        got.extend_from_slice(&buf[..n]);
    }
    String::from_utf8_lossy(&got).into_owned()
}

const HEALTHZ: &[u8] = b"GET /healthz HTTP/1.1\r\nHost: t\r\n\r\n";

#[tokio::test]
async fn a_client_that_sends_its_headers_slowly_is_cut_off_at_the_header_read_timeout() {
    let dir = TempDir::new();
    let s = server(
        &dir,
        ConnectionLimits {
            header_read_timeout: Duration::from_millis(600),
            ..long()
        },
    )
    .await;
    let mut stream = TcpStream::connect(addr(&s)).await.unwrap();
    stream
        .write_all(b"GET /healthz HTTP/1.1\r\n")
        .await
        .unwrap();
    // A header line every 100 ms: each byte keeps the idle clock fresh, only the header
    // timeout can end it.
    let (mut rd, mut wr) = stream.into_split();
    let trickle = tokio::spawn(async move {
        for i in 0..100 {
            if wr
                .write_all(format!("X-{i}: a\r\n").as_bytes())
                .await
                .is_err()
            {
                return;
            }
            tokio::time::sleep(Duration::from_millis(100)).await;
        }
    });
    let started = Instant::now();
    let mut buf = [0u8; 1024];
    let closed = loop {
        match tokio::time::timeout(Duration::from_secs(5), rd.read(&mut buf)).await {
            Err(_) => break None,
            Ok(Ok(0) | Err(_)) => break Some(started.elapsed()),
            Ok(Ok(_)) => continue,
        }
    };
    trickle.abort();
    let closed = closed.expect("a slowloris client is cut off");
    assert!(
        closed >= Duration::from_millis(400) && closed < Duration::from_secs(3),
        "cut off after {closed:?}, with a 0.6 s header-read timeout"
    );
    s.stop().await;
}

#[tokio::test]
async fn an_idle_keep_alive_connection_is_closed_at_the_idle_timeout() {
    let dir = TempDir::new();
    let s = server(
        &dir,
        ConnectionLimits {
            idle_timeout: Duration::from_millis(800),
            ..long()
        },
    )
    .await;
    let mut stream = TcpStream::connect(addr(&s)).await.unwrap();
    stream.write_all(HEALTHZ).await.unwrap();
    assert!(
        read_healthz_answer(&mut stream)
            .await
            .starts_with("HTTP/1.1 200")
    );
    // Open at 0.4 s, closed by 2 s.
    assert_eq!(
        closed_within(&mut stream, Duration::from_millis(400)).await,
        None
    );
    assert!(
        closed_within(&mut stream, Duration::from_secs(2))
            .await
            .is_some(),
        "an idle connection stays open past the idle timeout"
    );
    s.stop().await;
}

#[tokio::test]
async fn a_setpoint_stream_nobody_reads_is_dropped_at_the_stalled_write_timeout() {
    let dir = TempDir::new();
    let s = server(
        &dir,
        ConnectionLimits {
            stalled_write_timeout: Duration::from_millis(800),
            ..long()
        },
    )
    .await;
    // The demonstration at 10 kHz: ~100 MB of NDJSON, far more than socket buffers hold.
    let task = with(FIXTURE, "/generator/rate_hz", serde_json::json!(10000.0));
    let id = s.submit(&task).await;
    let done = s.wait_final(&id).await;
    assert_eq!(done["status"], "succeeded", "{done}");
    let count = done["summary"]["setpoint_count"].as_u64().unwrap();

    let socket = TcpSocket::new_v4().unwrap();
    socket.set_recv_buffer_size(4096).unwrap();
    let mut stream = socket.connect(addr(&s)).await.unwrap();
    stream
        .write_all(format!("GET /v1/tasks/{id}/setpoints HTTP/1.1\r\nHost: t\r\n\r\n").as_bytes())
        .await
        .unwrap();
    // Read nothing for 2 s (the server's writes stall after the buffers fill) ...
    tokio::time::sleep(Duration::from_secs(2)).await;
    // ... then everything that is left: the stream must have been cut short.
    let mut seen = 0u64;
    let mut buf = vec![0u8; 1 << 16];
    let mut tail: Vec<u8> = Vec::new();
    let ended = tokio::time::timeout(Duration::from_secs(60), async {
        loop {
            match stream.read(&mut buf).await {
                Ok(0) | Err(_) => break,
                Ok(n) => {
                    tail.extend_from_slice(&buf[..n]);
                    let text = String::from_utf8_lossy(&tail);
                    seen += text.matches("\"seq\"").count() as u64;
                    let keep = tail.len().saturating_sub(16);
                    tail.drain(..keep);
                }
            }
        }
    })
    .await;
    assert!(ended.is_ok(), "the stream was neither finished nor dropped");
    assert!(
        seen > 0 && seen < count,
        "read {seen} of {count} setpoints: a stalled reader's stream must be dropped"
    );
    s.stop().await;
}

#[tokio::test]
async fn connections_beyond_the_limit_wait_until_one_closes() {
    let dir = TempDir::new();
    let s = server(
        &dir,
        ConnectionLimits {
            max_connections: 1,
            ..long()
        },
    )
    .await;
    let holder = TcpStream::connect(addr(&s)).await.unwrap();
    // Let the server accept the holder first.
    tokio::time::sleep(Duration::from_millis(100)).await;
    let mut waiting = TcpStream::connect(addr(&s)).await.unwrap();
    waiting.write_all(HEALTHZ).await.unwrap();
    let mut buf = [0u8; 64];
    assert!(
        tokio::time::timeout(Duration::from_millis(500), waiting.read(&mut buf))
            .await
            .is_err(),
        "a connection beyond the limit was served"
    );
    drop(holder);
    let answer = tokio::time::timeout(Duration::from_secs(3), read_healthz_answer(&mut waiting))
        .await
        .expect("served once the holder closed");
    assert!(answer.starts_with("HTTP/1.1 200"), "{answer}");
    s.stop().await;
}
