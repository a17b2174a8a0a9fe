//! No crash loops: a task that aborts the process whenever it runs is retried
//! `cfplan::server::MAX_RETRIES` times, then fails, and the server comes up.
//!
//! The abort comes from the test-only hook of the `fault-injection` feature (a worker calls
//! `std::process::abort()` for the task named by `CFPLAN_FAULT_ABORT_TASK`); the package's
//! dev-dependency on itself turns the feature on for every `cargo test` build, so the `cfplan`
//! binary this test runs has the hook.

mod common;

use std::io::BufRead;
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

use common::{FIXTURE, TempDir};
use serde_json::Value;

const CRASHING: &str = "crashes-the-server";

/// `cfplan serve` on a free port with the database in `dir`, aborting for [`CRASHING`].
fn serve(dir: &TempDir) -> Child {
    Command::new(env!("CARGO_BIN_EXE_cfplan"))
        .args(["serve", "--addr", "127.0.0.1:0", "--db"])
        .arg(dir.db())
        .env("CFPLAN_FAULT_ABORT_TASK", CRASHING)
        .env("RUST_LOG", "warn")
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("cfplan serve starts")
}

/// The URL the server prints once it listens; `None` when it died first. Its output (logs
/// come first) is read to the end by a thread, so that no later write finds a closed pipe.
fn url_of(child: &mut Child) -> Option<String> {
    let stdout = child.stdout.take()?;
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        for line in std::io::BufReader::new(stdout).lines() {
            let Ok(line) = line else { break };
            if let Some(url) = line.split_whitespace().find(|w| w.starts_with("http://")) {
                let _ = tx.send(url.to_owned());
            }
        }
    });
    rx.recv_timeout(Duration::from_secs(30)).ok()
}

/// Waits (30 s at most) for the process to end by itself.
fn exit_of(child: &mut Child) -> ExitStatus {
    let started = Instant::now();
    while started.elapsed() < Duration::from_secs(30) {
        if let Some(status) = child.try_wait().expect("wait") {
            return status;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let _ = child.kill();
    panic!("the server did not crash within 30 s");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_task_that_crashes_the_server_fails_after_its_retries_and_the_server_comes_up() {
    let dir = TempDir::new();
    let mut task: Value = serde_json::from_str(FIXTURE).unwrap();
    task["name"] = CRASHING.into();
    cfplan::tls::install_crypto_provider(); // reqwest is built without a provider
    let http = reqwest::Client::new();

    // The first run takes the task and dies running it (the answer may be lost with it).
    let mut first = serve(&dir);
    let url = url_of(&mut first).expect("the first server listens");
    let _ = http
        .post(format!("{url}/v1/tasks"))
        .header("content-type", "application/json")
        .body(task.to_string())
        .send()
        .await;
    assert!(!exit_of(&mut first).success());

    // Each retry dies again.
    for retry in 1..=cfplan::server::MAX_RETRIES {
        let mut again = serve(&dir);
        let status = exit_of(&mut again);
        assert!(!status.success(), "retry {retry} did not crash: {status}");
    }

    // The next start gives the task up: it answers, and the task is failed with the reason.
    let mut last = serve(&dir);
    let url = url_of(&mut last)
        .unwrap_or_else(|| panic!("the server does not come up: {}", exit_of(&mut last)));
    let answers = async {
        let health = http.get(format!("{url}/healthz")).send().await.unwrap();
        assert_eq!(health.status(), 200);
        let page: Value = http
            .get(format!("{url}/v1/tasks"))
            .send()
            .await
            .unwrap()
            .json()
            .await
            .unwrap();
        assert_eq!(page["total"], 1, "{page}");
        page["items"][0].clone()
    };
    let t = tokio::time::timeout(Duration::from_secs(30), answers)
        .await
        .expect("the server answered in time");
    let _ = last.kill();
    let _ = last.wait();
    assert_eq!(t["status"], "failed", "{t}");
    assert_eq!(t["error"]["type"], "urn:cfplan:problem:interrupted", "{t}");
}
