//! Executions whose executor goes silent become `abandoned`; telemetry keeps one alive.

mod common;

use std::time::Duration;

use common::{FIXTURE, TempDir, TestServer, config};

/// A server whose executions are abandoned after 1 s of silence, and a succeeded task on it.
async fn server_with_task(dir: &TempDir) -> (TestServer, String) {
    let s = TestServer::start(cfplan::server::ServerConfig {
        execution_timeout: Duration::from_secs(1),
        ..config(dir.db())
    })
    .await;
    let task = s.submit(FIXTURE).await;
    let done = s.wait_final(&task).await;
    assert_eq!(done["status"], "succeeded", "{done}");
    (s, task)
}

async fn new_execution(s: &TestServer, task: &str) -> String {
    let r = s
        .post_json(&format!("/v1/tasks/{task}/executions"), "")
        .await;
    assert_eq!(r.status(), 201);
    let v: serde_json::Value = r.json().await.unwrap();
    v["id"].as_str().unwrap().to_owned()
}

async fn status(s: &TestServer, execution: &str) -> String {
    s.get_json(&format!("/v1/executions/{execution}")).await["status"]
        .as_str()
        .unwrap()
        .to_owned()
}

#[tokio::test]
async fn an_execution_that_sends_nothing_becomes_abandoned() {
    let dir = TempDir::new();
    let (s, task) = server_with_task(&dir).await;
    let e = new_execution(&s, &task).await;
    assert_eq!(status(&s, &e).await, "running");
    tokio::time::sleep(Duration::from_millis(2500)).await;
    assert_eq!(status(&s, &e).await, "abandoned");
    s.stop().await;
}

#[tokio::test]
async fn telemetry_keeps_an_execution_running() {
    let dir = TempDir::new();
    let (s, task) = server_with_task(&dir).await;
    let e = new_execution(&s, &task).await;
    for tick in 0..10 {
        let r = s
            .http
            .post(s.at(&format!("/v1/executions/{e}/telemetry")))
            .header("content-type", "application/x-ndjson")
            .body(format!("{{\"tick\":{tick}}}\n"))
            .send()
            .await
            .unwrap();
        assert!(r.status().is_success(), "{}", r.status());
        tokio::time::sleep(Duration::from_millis(250)).await;
    }
    assert_eq!(status(&s, &e).await, "running");
    s.stop().await;
}
