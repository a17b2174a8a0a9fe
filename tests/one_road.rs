//! One road from a task to its setpoints: for every fixture task, the file
//! `cfplan plan --setpoints` writes and the server's NDJSON stream are byte-identical, and stay
//! so after a server restart (when the stream is rebuilt from the stored path document).

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use cfplan::server::Server;
use common::config;
use serde_json::Value;

/// The fixture tasks: every `fixtures/*.json` (the models are in `fixtures/models/`).
fn fixture_tasks() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures");
    let mut tasks: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    tasks.sort();
    assert!(tasks.len() >= 5, "{tasks:?}");
    tasks
}

/// What `cfplan plan TASK --setpoints OUT` writes.
fn cli_setpoints(task: &Path, out: &Path) -> Vec<u8> {
    let status = Command::new(env!("CARGO_BIN_EXE_cfplan"))
        .arg("plan")
        .arg(task)
        .arg("--setpoints")
        .arg(out)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .unwrap();
    assert!(status.success(), "cfplan plan {}", task.display());
    std::fs::read(out).unwrap()
}

async fn stream(http: &reqwest::Client, url: &str, id: &str) -> Vec<u8> {
    let r = http
        .get(format!("{url}/v1/tasks/{id}/setpoints"))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    r.bytes().await.unwrap().to_vec()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn cli_file_and_http_stream_are_byte_identical_also_after_a_restart() {
    let dir = std::env::temp_dir().join(format!("cfplan-one-road-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let db = dir.join("cfplan.db");
    cfplan::tls::install_crypto_provider(); // reqwest is built without a provider
    let http = reqwest::Client::new();

    // Submit every fixture, then plan each with the CLI while the server works.
    let server = Server::bind(config(db.clone())).await.unwrap();
    let url = server.url();
    let mut ids = Vec::new();
    for task in fixture_tasks() {
        let r = http
            .post(format!("{url}/v1/tasks"))
            .header("content-type", "application/json")
            .body(std::fs::read_to_string(&task).unwrap())
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 202, "{}", task.display());
        let id = r.json::<Value>().await.unwrap()["id"]
            .as_str()
            .unwrap()
            .to_owned();
        ids.push((task, id));
    }
    let mut files = Vec::new();
    for (task, _) in &ids {
        let (task, out) = (task.clone(), dir.join(format!("{}.ndjson", files.len())));
        files.push(
            tokio::task::spawn_blocking(move || cli_setpoints(&task, &out))
                .await
                .unwrap(),
        );
    }
    for ((task, id), file) in ids.iter().zip(&files) {
        let started = Instant::now();
        loop {
            let t: Value = http
                .get(format!("{url}/v1/tasks/{id}"))
                .send()
                .await
                .unwrap()
                .json()
                .await
                .unwrap();
            if t["status"] == "succeeded" {
                break;
            }
            assert!(
                t["status"] == "queued" || t["status"] == "running",
                "{}: {t}",
                task.display()
            );
            assert!(
                started.elapsed() < Duration::from_secs(300),
                "{}",
                task.display()
            );
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
        assert!(!file.is_empty());
        assert!(
            stream(&http, &url, id).await == *file,
            "{}: the HTTP stream differs from `cfplan plan --setpoints`",
            task.display()
        );
    }
    server.shutdown().await.unwrap();

    // A new process would start with an empty cache: the stream is rebuilt from the database.
    let server = Server::bind(config(db)).await.unwrap();
    let url = server.url();
    for ((task, id), file) in ids.iter().zip(&files) {
        assert!(
            stream(&http, &url, id).await == *file,
            "{}: after a restart, the HTTP stream differs from `cfplan plan --setpoints`",
            task.display()
        );
    }
    server.shutdown().await.unwrap();
    let _ = std::fs::remove_dir_all(&dir);
}
