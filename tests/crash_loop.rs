//! No crash loops: a task that aborts the process whenever it runs is retried
//! `cfplan::server::MAX_RETRIES` times, then fails, and the server comes up.
//!
//! The abort comes from the server's test hook (src/server/fault.rs, in every build, inert
//! unless armed): a worker calls `std::process::abort()` for the task named by
//! `CFPLAN_FAULT_ABORT_TASK`.

mod common;

use std::time::Duration;

use common::serve::{ServeChild, serve_command};
use common::{FIXTURE, TempDir};
use serde_json::Value;

const CRASHING: &str = "crashes-the-server";

/// `cfplan serve` on a free port with the database in `dir`, aborting for [`CRASHING`].
fn serve(dir: &TempDir) -> ServeChild {
    ServeChild::spawn(
        serve_command()
            .args(common::serve_db_args(&dir.db()))
            .env("CFPLAN_FAULT_ABORT_TASK", CRASHING),
    )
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
    let url = first.url().expect("the first server listens");
    let _ = http
        .post(format!("{url}/v1/tasks"))
        .header("content-type", "application/json")
        .body(task.to_string())
        .send()
        .await;
    assert!(!first.exit().success());

    // Each retry dies again.
    for retry in 1..=cfplan::server::MAX_RETRIES {
        let mut again = serve(&dir);
        let status = again.exit();
        assert!(!status.success(), "retry {retry} did not crash: {status}");
    }

    // The next start gives the task up: it answers, and the task is failed with the reason.
    let mut last = serve(&dir);
    let url = last
        .url()
        .unwrap_or_else(|| panic!("the server does not come up: {}", last.exit()));
    // On SQLite the start itself gives the task up; on PostgreSQL the next claim does, once
    // the dead server's lease expired (tests/common's short lease).
    let answers = async {
        let health = http.get(format!("{url}/healthz")).send().await.unwrap();
        assert_eq!(health.status(), 200);
        loop {
            let page: Value = http
                .get(format!("{url}/v1/tasks"))
                .send()
                .await
                .unwrap()
                .json()
                .await
                .unwrap();
            assert_eq!(page["total"], 1, "{page}");
            let t = page["items"][0].clone();
            if t["status"] != "running" || !common::postgres::selected() {
                break t;
            }
            tokio::time::sleep(Duration::from_millis(100)).await;
        }
    };
    let t = tokio::time::timeout(Duration::from_secs(30), answers)
        .await
        .expect("the server answered in time");
    drop(last);
    assert_eq!(t["status"], "failed", "{t}");
    assert_eq!(t["error"]["type"], "urn:cfplan:problem:interrupted", "{t}");
}
