//! The setpoint stream over loopback HTTP: `GET /v1/tasks/{id}/setpoints` (NDJSON, generated
//! and serialised on the fly, chunked) against a bare axum route that streams the same bytes,
//! prepared in advance, in chunks of the same size. Both report setpoints/s; their ratio is
//! what the service's streaming costs over the transport.

use std::convert::Infallible;
use std::time::Duration;

use axum::Router;
use axum::body::Body;
use axum::routing::get;
use bytes::Bytes;
use cfplan::server::{Server, ServerConfig};
use cfplan::task::ExplicitPathTask;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use futures_util::StreamExt;

const DEMO: &str = include_str!("../fixtures/cube_corner_demonstration.json");
/// Setpoints per chunk, as the service sends them.
const CHUNK: usize = 256;

async fn drain(client: &reqwest::Client, url: &str) -> usize {
    let r = client.get(url).send().await.unwrap();
    let mut n = 0;
    let mut body = r.bytes_stream();
    while let Some(chunk) = body.next().await {
        n += chunk.unwrap().iter().filter(|&&b| b == b'\n').count();
    }
    n
}

fn bench(c: &mut Criterion) {
    let rt = tokio::runtime::Runtime::new().unwrap();
    // A long task: the demonstration path at 5 kHz (~96 000 setpoints).
    let mut task: serde_json::Value = serde_json::from_str(DEMO).unwrap();
    task["generator"]["rate_hz"] = 5000.0.into();
    let task_text = task.to_string();
    let ctg = ExplicitPathTask::from_json(&task_text)
        .unwrap()
        .generate()
        .unwrap();
    let count = ctg.setpoint_count();

    // The same bytes, prepared once, for the bare route.
    let lines: Vec<Vec<u8>> = ctg
        .setpoints()
        .map(|sp| {
            let mut v = serde_json::to_vec(&sp).unwrap();
            v.push(b'\n');
            v
        })
        .collect();
    let chunks: Vec<Bytes> = lines
        .chunks(CHUNK)
        .map(|c| Bytes::from(c.concat()))
        .collect();

    let dir = std::env::temp_dir().join(format!("cfplan-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    cfplan::tls::install_crypto_provider(); // reqwest is built without a provider
    let client = reqwest::Client::new();
    let (server, service_url, bare_url, bare) = rt.block_on(async {
        let server = Server::bind(ServerConfig {
            addr: "127.0.0.1:0".parse().unwrap(),
            db: dir.join("bench.db"),
            ..ServerConfig::default()
        })
        .await
        .unwrap();
        let r = client
            .post(format!("{}/v1/tasks", server.url()))
            .header("content-type", "application/json")
            .body(task_text.clone())
            .send()
            .await
            .unwrap();
        let id = r.json::<serde_json::Value>().await.unwrap()["id"]
            .as_str()
            .unwrap()
            .to_owned();
        loop {
            let t: serde_json::Value = client
                .get(format!("{}/v1/tasks/{id}", server.url()))
                .send()
                .await
                .unwrap()
                .json()
                .await
                .unwrap();
            if t["status"] == "succeeded" {
                break;
            }
            tokio::time::sleep(Duration::from_millis(5)).await;
        }
        let service_url = format!("{}/v1/tasks/{id}/setpoints", server.url());

        let app = Router::new().route(
            "/bytes",
            get(move || {
                let chunks = chunks.clone();
                async move {
                    Body::from_stream(futures_util::stream::iter(
                        chunks.into_iter().map(Ok::<_, Infallible>),
                    ))
                }
            }),
        );
        let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
        let bare_url = format!("http://{}/bytes", listener.local_addr().unwrap());
        let bare = tokio::spawn(async move { axum::serve(listener, app).await });
        (server, service_url, bare_url, bare)
    });
    assert_eq!(rt.block_on(drain(&client, &service_url)) as u64, count);
    assert_eq!(rt.block_on(drain(&client, &bare_url)) as u64, count);

    let mut g = c.benchmark_group("setpoint_stream_loopback");
    g.throughput(Throughput::Elements(count));
    g.sample_size(20);
    g.bench_function("service_ndjson", |b| {
        b.iter(|| rt.block_on(drain(&client, &service_url)))
    });
    g.bench_function("bare_axum_same_bytes", |b| {
        b.iter(|| rt.block_on(drain(&client, &bare_url)))
    });
    g.finish();

    bare.abort();
    rt.block_on(server.shutdown()).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, bench);
criterion_main!(benches);
