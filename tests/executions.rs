//! Executions whose executor goes silent become `abandoned`; telemetry keeps one alive; a
//! running execution is replanned from a recognised CF and pose (`POST …/replan`).

mod common;

use std::time::Duration;

use common::{FIXTURE, TempDir, TestServer, config, conforming, problem, succeeded};
use serde_json::{Value, json};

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

/// The paper task's start CF (3×face-face in the corner).
fn corner_cf() -> Value {
    json!([
        {"kind": "face-face", "moving": "bottom", "fixed": "floor"},
        {"kind": "face-face", "moving": "side_nx", "fixed": "wall_x"},
        {"kind": "face-face", "moving": "side_ny", "fixed": "wall_y"}
    ])
}

/// The corner moved by (3, −2, 1) mm and 1° about z, as a pose `E`, and the cube's pose in
/// its corner (the nominal pose, the cube centred 0.125 m from each face, carried by `E`).
fn moved_corner() -> (Value, Value) {
    let half = 0.5_f64.to_radians();
    let (sz, cz) = (half.sin(), half.cos());
    let e = json!({"position": [0.003, -0.002, 0.001], "orientation": [0.0, 0.0, sz, cz]});
    // R_z(1°)·(0.125, 0.125, 0.125) + t.
    let (s1, c1) = (1.0_f64.to_radians().sin(), 1.0_f64.to_radians().cos());
    let x = 0.125 * (c1 - s1) + 0.003;
    let y = 0.125 * (s1 + c1) - 0.002;
    let pose = json!({"position": [x, y, 0.126], "orientation": [0.0, 0.0, sz, cz]});
    (e, pose)
}

async fn post_replan(s: &TestServer, execution: &str, body: &Value) -> reqwest::Response {
    let path = format!("/v1/executions/{execution}/replan");
    let r = s.post_json(&path, &body.to_string()).await;
    conforming("post", &path, r).await
}

/// Issue 15: a running execution of the paper task is replanned from its start CF at a pose
/// in the moved corner; the answer names a queued task (202), the execution's history lists
/// it, and the task plans from that CF against the moved corner to the goal. Refusals: a pose
/// not in the CF (422 `pose-not-in-contact-formation`), a body of the wrong form (422), an
/// unknown execution (404), a finished one (409).
#[tokio::test]
async fn a_running_execution_is_replanned_from_its_recognised_cf() {
    let (_dir, s, task, original) = succeeded(include_str!("../fixtures/cube_corner.json")).await;
    let e = new_execution(&s, &task).await;
    let (fixed_pose, pose) = moved_corner();
    let body = json!({
        "cf": corner_cf(), "pose": pose, "fixed_pose": fixed_pose,
        "reason": "deviation", "t": 12.5
    });
    let r = post_replan(&s, &e, &body).await;
    assert_eq!(r.status(), 202);
    let location = r.headers()["location"].to_str().unwrap().to_owned();
    let created: Value = r.json().await.unwrap();
    let new_task = created["id"].as_str().unwrap().to_owned();
    assert_eq!(location, format!("/v1/tasks/{new_task}"));

    let path = format!("/v1/executions/{e}");
    let view: Value = conforming("get", &path, s.get(&path).await)
        .await
        .json()
        .await
        .unwrap();
    let replans = view["replans"].as_array().unwrap();
    assert_eq!(replans.len(), 1, "{view}");
    assert_eq!(replans[0]["task_id"], new_task.as_str());
    assert_eq!(replans[0]["reason"], "deviation");
    assert_eq!(replans[0]["t"], 12.5);
    assert!(replans[0]["from_cf"].as_str().unwrap().contains("floor"));

    let done = s.wait_final(&new_task).await;
    assert_eq!(done["status"], "succeeded", "{done}");
    let cfs = done["summary"]["contact_formations"].as_array().unwrap();
    // It plans from the original start CF (the same typed PCs) to the original goal.
    let was = original["summary"]["contact_formations"]
        .as_array()
        .unwrap();
    assert_eq!(cfs[0]["pcs"], was[0]["pcs"], "{done}");
    assert_eq!(
        cfs.last().unwrap()["pcs"],
        was.last().unwrap()["pcs"],
        "{done}"
    );
    // It starts where the executor is (the pose sent), in the moved corner.
    let p: Value = s.get_json(&format!("/v1/tasks/{new_task}/path")).await;
    let first = &p["path"][0]["pose"]["position"];
    for (a, b) in first
        .as_array()
        .unwrap()
        .iter()
        .zip(pose["position"].as_array().unwrap())
    {
        assert!(
            (a.as_f64().unwrap() - b.as_f64().unwrap()).abs() < 1e-9,
            "{first} vs {pose}"
        );
    }

    // The nominal pose is not in the CF of the moved corner.
    let nominal = json!({"position": [0.125, 0.125, 0.125], "orientation": [0.0, 0.0, 0.0, 1.0]});
    let off = json!({"cf": corner_cf(), "pose": nominal, "fixed_pose": fixed_pose});
    let p = problem(post_replan(&s, &e, &off).await, 422).await;
    assert_eq!(
        p["type"], "urn:cfplan:problem:pose-not-in-contact-formation",
        "{p}"
    );
    assert_eq!(p["errors"][0]["pointer"], "/pose", "{p}");
    // A CF naming a face the cube does not have.
    let bad_cf =
        json!({"cf": [{"kind": "face-face", "moving": "nope", "fixed": "floor"}], "pose": nominal});
    let p = problem(post_replan(&s, &e, &bad_cf).await, 422).await;
    assert_eq!(p["errors"][0]["pointer"], "/cf", "{p}");
    // Not a replan request.
    problem(post_replan(&s, &e, &json!({"cf": "CF1"})).await, 422).await;
    problem(post_replan(&s, "e-none", &body).await, 404).await;

    let r = s
        .post_json(
            &format!("/v1/executions/{e}/finish"),
            r#"{"status": "succeeded"}"#,
        )
        .await;
    assert_eq!(r.status(), 200);
    let p = problem(post_replan(&s, &e, &body).await, 409).await;
    assert!(p["detail"].as_str().unwrap().contains("succeeded"), "{p}");
    // Still one replan in the history.
    assert_eq!(
        s.get_json(&path).await["replans"].as_array().unwrap().len(),
        1
    );
    s.stop().await;
}
