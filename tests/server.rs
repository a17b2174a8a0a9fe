//! The HTTP service against a real server on an ephemeral port over real HTTP: the happy path
//! for the fixture, every error kind, limits, auth, cancellation, restart persistence.

mod common;

use std::time::Duration;

use cfplan::server::store::{Store, TaskStatus};
use common::{
    CUBE, FIXTURE, Refused, TempDir, TestServer, config, problem, sse_data, succeeded, with,
};
use futures_util::StreamExt;
use serde_json::Value;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_server_is_healthy() {
    let dir = TempDir::new();
    let s = TestServer::start(config(dir.db())).await;
    assert_eq!(s.get_json("/healthz").await["status"], "ok");
    s.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_fixture_task_succeeds_with_table_1s_subspace_dimensions() {
    let (_dir, s, _id, task) = succeeded(FIXTURE).await;
    assert_eq!(task["progress"], 1.0);
    let cfs = task["summary"]["contact_formations"].as_array().unwrap();
    let dims = |key: &str| -> Vec<u64> { cfs.iter().map(|c| c[key].as_u64().unwrap()).collect() };
    assert_eq!(dims("dim_wrench"), vec![6, 5, 3, 2, 3]);
    assert_eq!(dims("dim_twist"), vec![0, 1, 3, 4, 3]);
    assert_eq!(cfs[3]["label"], "edge-face with floor");
    s.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_summary_gives_the_norms_and_the_setpoint_count() {
    let (_dir, s, _id, task) = succeeded(FIXTURE).await;
    let summary = &task["summary"];
    let norms = &summary["norms"];
    for k in [
        "kinetic_energy",
        "potential_energy",
        "twist_length",
        "wrench_length",
    ] {
        assert!(norms[k].as_f64().unwrap() > 0.0, "{k}");
    }
    assert_eq!(norms["inertia"].as_array().unwrap().len(), 6);
    assert_eq!(norms["compliance"][5].as_array().unwrap().len(), 6);
    assert!(summary["setpoint_count"].as_u64().unwrap() > 100);
    assert!(summary["duration"].as_f64().unwrap() > 0.0);
    s.stop().await;
}

/// The whole NDJSON stream of a succeeded task, read as a stream, and its count.
async fn ndjson_lines(s: &TestServer, id: &str, task: &Value) -> (Vec<String>, u64) {
    let count = task["summary"]["setpoint_count"].as_u64().unwrap();
    let r = s.get(&format!("/v1/tasks/{id}/setpoints")).await;
    assert_eq!(r.status(), 200);
    assert_eq!(r.headers()["content-type"], "application/x-ndjson");
    assert_eq!(r.headers()["x-setpoint-count"], count.to_string().as_str());
    let mut body = Vec::new();
    let mut chunks = r.bytes_stream();
    while let Some(chunk) = chunks.next().await {
        body.extend_from_slice(&chunk.unwrap());
    }
    let text = String::from_utf8(body).unwrap();
    (text.lines().map(str::to_owned).collect(), count)
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_setpoints_stream_as_ndjson_one_per_line_in_order() {
    let (_dir, s, id, task) = succeeded(FIXTURE).await;
    let (lines, count) = ndjson_lines(&s, &id, &task).await;
    assert_eq!(lines.len() as u64, count);
    for (i, line) in lines.iter().enumerate().step_by(97) {
        let sp: Value = serde_json::from_str(line).unwrap();
        assert_eq!(sp["seq"], i as u64);
        assert!(sp["t"].is_number());
    }
    s.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_resumed_stream_is_the_full_streams_tail() {
    let (_dir, s, id, task) = succeeded(FIXTURE).await;
    let (lines, count) = ndjson_lines(&s, &id, &task).await;
    let from = count - 10;
    let tail = s
        .get(&format!("/v1/tasks/{id}/setpoints?from={from}"))
        .await
        .text()
        .await
        .unwrap();
    let tail: Vec<&str> = tail.lines().collect();
    assert_eq!(tail, lines[from as usize..].to_vec());
    let past = s
        .get(&format!("/v1/tasks/{id}/setpoints?from={}", count + 5))
        .await
        .text()
        .await
        .unwrap();
    assert!(past.is_empty());
    s.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_setpoints_page_as_json_by_offset_or_accept() {
    let (_dir, s, id, task) = succeeded(FIXTURE).await;
    let (lines, count) = ndjson_lines(&s, &id, &task).await;
    let page = s
        .get_json(&format!("/v1/tasks/{id}/setpoints?offset=5&limit=3"))
        .await;
    assert_eq!(page["total"], count);
    assert_eq!(page["offset"], 5);
    let seqs: Vec<u64> = page["items"]
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i["seq"].as_u64().unwrap())
        .collect();
    assert_eq!(seqs, vec![5, 6, 7]);
    assert_eq!(
        serde_json::to_string(&page["items"][0]).unwrap(),
        serde_json::to_string(&serde_json::from_str::<Value>(&lines[5]).unwrap()).unwrap()
    );
    let r = s
        .http
        .get(s.at(&format!("/v1/tasks/{id}/setpoints")))
        .header("accept", "application/json")
        .send()
        .await
        .unwrap();
    assert_eq!(r.headers()["content-type"], "application/json");
    let page: Value = r.json().await.unwrap();
    assert_eq!(
        page["items"].as_array().unwrap().len() as u64,
        count.min(1000)
    );
    s.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_explicit_path_task_serves_its_path_as_posted_and_no_graph() {
    let (_dir, s, id, _task) = succeeded(FIXTURE).await;
    let path = s.get_json(&format!("/v1/tasks/{id}/path")).await;
    let fixture: Value = serde_json::from_str(FIXTURE).unwrap();
    assert_eq!(
        path["path"].as_array().unwrap().len(),
        fixture["path"].as_array().unwrap().len()
    );
    assert_eq!(path["contact_formations"], fixture["contact_formations"]);
    let p = problem(s.get(&format!("/v1/tasks/{id}/graph")).await, 404).await;
    assert!(
        p["detail"]
            .as_str()
            .unwrap()
            .contains("explicit-path tasks skip graph generation")
    );
    s.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_task_is_listed_and_its_events_end_with_its_final_state() {
    let (_dir, s, id, _task) = succeeded(FIXTURE).await;
    let list = s.get_json("/v1/tasks?offset=0&limit=10").await;
    assert_eq!(list["total"], 1);
    assert_eq!(list["items"][0]["id"], id.as_str());
    let r = s.get(&format!("/v1/tasks/{id}/events")).await;
    assert_eq!(r.headers()["content-type"], "text/event-stream");
    let events = r.text().await.unwrap(); // ends: the task is final
    assert!(events.contains("event: status"), "{events}");
    assert!(events.contains("\"succeeded\""), "{events}");
    s.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_server_serves_its_openapi_document_and_docs() {
    let dir = TempDir::new();
    let s = TestServer::start(config(dir.db())).await;
    assert_eq!(s.get_json("/openapi.json").await["openapi"], "3.1.0");
    assert_eq!(s.get("/docs/").await.status(), 200);
    s.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_finished_task_deletes() {
    let (_dir, s, id, _task) = succeeded(FIXTURE).await;
    assert_eq!(s.delete(&format!("/v1/tasks/{id}")).await.status(), 204);
    problem(s.get(&format!("/v1/tasks/{id}")).await, 404).await;
    s.stop().await;
}

/// The planning fixture with the rocket-fast settings of the limit cases.
const PEG: &str = include_str!("../fixtures/peg_in_hole.json");
const CUBE_CORNER: &str = include_str!("../fixtures/cube_corner.json");

/// Every task body the server refuses at submit, with what its problem must say.
fn refused_bodies() -> Vec<Refused> {
    use serde_json::json;
    let row = |name, body: String, status, kind, pointer, detail_has| Refused {
        name,
        body,
        status,
        kind,
        pointer,
        detail_has,
    };
    let limit = |name, text: &str, pointer: &'static str, value: Value| {
        row(
            name,
            with(text, pointer, value),
            422,
            Some("setting-out-of-range"),
            Some(pointer),
            pointer,
        )
    };
    let force =
        |value: &str| FIXTURE.replacen("\"force\": 25.0", &format!("\"force\": {value}"), 1);
    vec![
        row(
            "not JSON",
            "{\"name\": ".into(),
            400,
            Some("malformed-json"),
            None,
            "line 1",
        ),
        row(
            "too large",
            format!("{{\"pad\": \"{}\"}}", "x".repeat(100 << 10)),
            413,
            None,
            None,
            "--body-limit",
        ),
        row(
            "NaN",
            force("NaN"),
            422,
            Some("non-finite-number"),
            None,
            "finite",
        ),
        row(
            "1e999",
            force("1e999"),
            422,
            Some("non-finite-number"),
            None,
            "finite",
        ),
        row(
            "negative force",
            force("-1.0"),
            422,
            Some("invalid-magnitudes"),
            Some("/magnitudes"),
            "",
        ),
        row(
            "unknown cf_index",
            with(FIXTURE, "/path/3/cf_index", 99.into()),
            422,
            None,
            Some("/path/3/cf_index"),
            "",
        ),
        row(
            "unknown field",
            with(FIXTURE, "/colour", "red".into()),
            422,
            Some("invalid-task"),
            None,
            "colour",
        ),
        row(
            "empty magnitudes",
            r#"{"magnitudes": {}, "path": []}"#.into(),
            422,
            Some("invalid-task"),
            Some("/magnitudes"),
            "",
        ),
        row(
            "unknown form",
            r#"{"hello": 1}"#.into(),
            422,
            Some("invalid-task"),
            None,
            "hello",
        ),
        row(
            "not an object",
            "[]".into(),
            422,
            Some("invalid-task"),
            None,
            "",
        ),
        row(
            "malformed planning task",
            r#"{"models": {"a": "m1"}, "start": "CF1", "goal": "CF2"}"#.into(),
            422,
            Some("invalid-task"),
            None,
            "moving",
        ),
        row(
            "unknown model",
            with(CUBE_CORNER, "/models/fixed", "no_such_model".into()),
            422,
            Some("invalid-task-models"),
            None,
            "no_such_model",
        ),
        row(
            "unknown feature",
            with(CUBE_CORNER, "/goal/0/fixed", "ceiling".into()),
            422,
            Some("invalid-task-models"),
            None,
            "ceiling",
        ),
        row(
            "a zero quaternion",
            with(
                CUBE_CORNER,
                "/start_pose",
                json!({"position": [0.0, 0.0, 0.125], "orientation": [0.0, 0.0, 0.0, 0.0]}),
            ),
            422,
            Some("invalid-geometry"),
            None,
            "",
        ),
        row(
            "NaN in a pose",
            with(FIXTURE, "/path/2/pose/position/0", "__nan__".into())
                .replace("\"__nan__\"", "NaN"),
            422,
            Some("non-finite-number"),
            None,
            "",
        ),
        row(
            "an open inline model names its role",
            with(CUBE_CORNER, "/models/moving", open_cube()),
            422,
            None,
            None,
            "moving model",
        ),
        row(
            "an open inline model says it is open",
            with(CUBE_CORNER, "/models/moving", open_cube()),
            422,
            None,
            None,
            "open",
        ),
        // Issue 16: settings that took the service down or panicked a worker.
        limit(
            "a translation step of 1e-12",
            PEG,
            "/planner/steps/translation",
            json!(1e-12),
        ),
        limit(
            "a rotation step of 1e-12",
            PEG,
            "/planner/steps/rotation",
            json!(1e-12),
        ),
        limit(
            "a translation step of 0",
            PEG,
            "/planner/steps/translation",
            json!(0.0),
        ),
        limit(
            "a graph duration of 1e20",
            PEG,
            "/graph/max_duration_s",
            json!(1e20),
        ),
        limit(
            "a graph duration of 1e308",
            PEG,
            "/graph/max_duration_s",
            json!(1e308),
        ),
        limit(
            "a planner budget of 1e300",
            PEG,
            "/planner/time_budget_s",
            json!(1e300),
        ),
        limit(
            "a rate of 1e308",
            FIXTURE,
            "/generator/rate_hz",
            json!(1e308),
        ),
        limit("a rate of 1e7", FIXTURE, "/generator/rate_hz", json!(1e7)),
        limit(
            "a coordinate of 1e308",
            FIXTURE,
            "/path/2/pose/position/1",
            json!(1e308),
        ),
        row(
            "a start pose far off the scene",
            with(
                CUBE_CORNER,
                "/start_pose",
                json!({"position": [1e6, 0.0, 0.0], "orientation": [0.0, 0.0, 0.0, 1.0]}),
            ),
            422,
            Some("setting-out-of-range"),
            Some("/start_pose/position/0"),
            "scene radii",
        ),
    ]
    .into_iter()
    .collect()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_refused_task_gets_a_problem_that_names_what_to_fix() {
    let dir = TempDir::new();
    let mut cfg = config(dir.db());
    cfg.body_limit = 64 << 10;
    let s = TestServer::start(cfg).await;
    for case in refused_bodies() {
        s.assert_refused(&case).await;
    }
    s.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_body_not_sent_as_json_is_415() {
    let dir = TempDir::new();
    let s = TestServer::start(config(dir.db())).await;
    for content_type in [Some("text/plain"), None] {
        let mut r = s.http.post(s.at("/v1/tasks")).body(FIXTURE);
        if let Some(ct) = content_type {
            r = r.header("content-type", ct);
        }
        let p = problem(r.send().await.unwrap(), 415).await;
        assert!(
            p["detail"].as_str().unwrap().contains("application/json"),
            "{p}"
        );
    }
    s.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_server_limits_are_its_flags() {
    let dir = TempDir::new();
    let mut cfg = config(dir.db());
    cfg.max_rate_hz = 50.0;
    let s = TestServer::start(cfg).await;
    s.assert_refused(&Refused {
        name: "a rate over --max-rate",
        body: FIXTURE.to_owned(), // 100 Hz
        status: 422,
        kind: Some("setting-out-of-range"),
        pointer: Some("/generator/rate_hz"),
        detail_has: "--max-rate",
    })
    .await;
    let spec = s.get_json("/openapi.json").await;
    assert_eq!(
        spec["components"]["schemas"]["GeneratorSettings"]["properties"]["rate_hz"]["maximum"],
        50.0
    );
    s.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_task_over_the_setpoint_limit_fails_before_streaming() {
    let dir = TempDir::new();
    let mut cfg = config(dir.db());
    cfg.max_setpoints = 10;
    let s = TestServer::start(cfg).await;
    let id = s.submit(FIXTURE).await;
    let t = s.wait_final(&id).await;
    assert_eq!(t["status"], "failed", "{t}");
    assert_eq!(
        t["error"]["type"], "urn:cfplan:problem:too-many-setpoints",
        "{t}"
    );
    assert_eq!(
        t["error"]["errors"][0]["pointer"], "/generator/rate_hz",
        "{t}"
    );
    s.stop().await;
}

/// A path the generator rejects (one pose: no motion) passes the submit check and fails the
/// task, with the problem recorded; it has no setpoints.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_path_the_generator_rejects_fails_the_task() {
    let dir = TempDir::new();
    let s = TestServer::start(config(dir.db())).await;
    let fixture: Value = serde_json::from_str(FIXTURE).unwrap();
    let one_pose = with(
        FIXTURE,
        "/path",
        Value::Array(vec![fixture["path"][0].clone()]),
    );
    let id = s.submit(&one_pose).await;
    let t = s.wait_final(&id).await;
    assert_eq!(t["status"], "failed", "{t}");
    assert_eq!(t["error"]["status"], 422);
    problem(s.get(&format!("/v1/tasks/{id}/setpoints")).await, 409).await;
    s.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_invalid_model_is_refused_naming_the_element() {
    let dir = TempDir::new();
    let s = TestServer::start(config(dir.db())).await;
    let broken = CUBE.replacen("[3, 2, 1, 0]", "[3, 2, 1, 99]", 1);
    let p = problem(s.post_json("/v1/models", &broken).await, 422).await;
    let detail = p["detail"].as_str().unwrap();
    assert!(detail.contains("F0") && detail.contains("99"), "{detail}");
    problem(s.post_json("/v1/models", "{\"vertices\": [").await, 400).await;
    s.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_posted_model_round_trips() {
    let dir = TempDir::new();
    let s = TestServer::start(config(dir.db())).await;
    let r = s.post_json("/v1/models?name=cube", CUBE).await;
    assert_eq!(r.status(), 201);
    let id = r.json::<Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_owned();
    let m = s.get_json(&format!("/v1/models/{id}")).await;
    assert_eq!(
        (&m["faces"], &m["edges"], &m["vertices"], &m["name"]),
        (
            &Value::from(6),
            &Value::from(12),
            &Value::from(8),
            &Value::from("cube")
        )
    );
    s.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn unknown_ids_routes_methods_and_queries_are_problems() {
    let dir = TempDir::new();
    let s = TestServer::start(config(dir.db())).await;
    for path in [
        "/v1/tasks/t404",
        "/v1/tasks/t404/setpoints",
        "/v1/tasks/t404/events",
        "/v1/tasks/t404/path",
        "/v1/tasks/t404/graph",
        "/v1/models/m404",
        "/nowhere",
    ] {
        problem(s.get(path).await, 404).await;
    }
    problem(s.delete("/v1/tasks/t404").await, 404).await;
    problem(s.http.put(s.at("/v1/tasks")).send().await.unwrap(), 405).await;
    problem(s.get("/v1/tasks?limit=many").await, 400).await;
    s.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_token_guards_mutating_routes() {
    let dir = TempDir::new();
    let mut cfg = config(dir.db());
    cfg.token = Some("s3cret".into());
    let s = TestServer::start(cfg).await;
    let r = s.post_json("/v1/tasks", FIXTURE).await;
    assert_eq!(r.headers()["www-authenticate"], "Bearer");
    problem(r, 401).await;
    let r = s
        .http
        .post(s.at("/v1/tasks"))
        .header("content-type", "application/json")
        .header("authorization", "Bearer wrong")
        .body(FIXTURE)
        .send()
        .await
        .unwrap();
    problem(r, 401).await;
    problem(s.delete("/v1/tasks/t1").await, 401).await;
    let r = s
        .http
        .post(s.at("/v1/tasks"))
        .header("content-type", "application/json")
        .header("authorization", "Bearer s3cret")
        .body(FIXTURE)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 202);
    assert_eq!(s.get("/v1/tasks").await.status(), 200); // reading needs no token
    s.stop().await;
}

/// RFC 9110 §11.1: the scheme name is case-insensitive.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_bearer_scheme_is_case_insensitive() {
    let dir = TempDir::new();
    let mut cfg = config(dir.db());
    cfg.token = Some("s3cret".into());
    let s = TestServer::start(cfg).await;
    for scheme in ["bearer", "BEARER", "Bearer"] {
        let r = s
            .post_json_as("/v1/tasks", &format!("{scheme} s3cret"), FIXTURE)
            .await;
        assert_eq!(r.status(), 202, "{scheme}");
    }
    s.stop().await;
}

/// A server whose one queue place holds the fixture task (no workers: it stays queued).
async fn one_queued_task() -> (TempDir, TestServer, String) {
    let dir = TempDir::new();
    let mut cfg = config(dir.db());
    cfg.workers = 0; // nothing runs: tasks stay queued
    cfg.queue = 1;
    let s = TestServer::start(cfg).await;
    let id = s.submit(FIXTURE).await;
    (dir, s, id)
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_full_queue_answers_429_with_retry_after() {
    let (_dir, s, _id) = one_queued_task().await;
    let r = s.post_json("/v1/tasks", FIXTURE).await;
    assert_eq!(r.headers()["retry-after"], "5");
    let p = problem(r, 429).await;
    assert!(p["detail"].as_str().unwrap().contains("--queue"));
    s.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_queued_task_has_no_setpoints_yet() {
    let (_dir, s, id) = one_queued_task().await;
    assert_eq!(
        s.get_json(&format!("/v1/tasks/{id}")).await["status"],
        "queued"
    );
    problem(s.get(&format!("/v1/tasks/{id}/setpoints")).await, 409).await;
    s.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_queued_task_cancels_while_watched_and_frees_its_place() {
    let (_dir, s, id) = one_queued_task().await;
    // Watch the events live while the task is cancelled.
    let watch = s.get(&format!("/v1/tasks/{id}/events")).await;
    let mut events = watch.bytes_stream();
    let first = String::from_utf8(events.next().await.unwrap().unwrap().to_vec()).unwrap();
    assert!(first.contains("\"queued\""), "{first}");
    let r = s.delete(&format!("/v1/tasks/{id}")).await;
    assert_eq!(r.status(), 200);
    let mut rest = String::new();
    while let Some(chunk) = events.next().await {
        rest.push_str(std::str::from_utf8(&chunk.unwrap()).unwrap());
    }
    assert!(rest.contains("\"cancelled\""), "{rest}");
    assert_eq!(r.json::<Value>().await.unwrap()["status"], "cancelled");
    // Its place in the queue is free again.
    s.submit(FIXTURE).await;
    s.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_cancelled_task_shows_it_in_its_events_and_then_deletes() {
    let (_dir, s, id) = one_queued_task().await;
    assert_eq!(s.delete(&format!("/v1/tasks/{id}")).await.status(), 200);
    let events = s
        .get(&format!("/v1/tasks/{id}/events"))
        .await
        .text()
        .await
        .unwrap();
    assert!(events.contains("\"cancelled\""), "{events}");
    // Deleting a cancelled (final) task removes it.
    assert_eq!(s.delete(&format!("/v1/tasks/{id}")).await.status(), 204);
    problem(s.get(&format!("/v1/tasks/{id}")).await, 404).await;
    s.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_running_task_cancels() {
    let (dir, s, _id) = one_queued_task().await;
    // Marked running in the database: the fixture runs too fast to catch.
    let store = Store::open(&config(dir.db()).db).unwrap();
    store.insert_task("trunning", "running", FIXTURE).unwrap();
    store.set_status("trunning", TaskStatus::Running).unwrap();
    let r = s.delete("/v1/tasks/trunning").await;
    assert_eq!(r.status(), 200);
    assert_eq!(r.json::<Value>().await.unwrap()["status"], "cancelled");
    assert_eq!(
        store.task("trunning").unwrap().unwrap().status,
        TaskStatus::Cancelled
    );
    s.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_time_budget_fails_a_task_that_takes_too_long() {
    let dir = TempDir::new();
    let mut cfg = config(dir.db());
    cfg.task_budget = Duration::from_nanos(1);
    let s = TestServer::start(cfg).await;
    let id = s.submit(FIXTURE).await;
    let t = s.wait_final(&id).await;
    assert_eq!(t["status"], "failed", "{t}");
    assert_eq!(
        t["error"]["type"],
        "urn:cfplan:problem:time-budget-exceeded"
    );
    s.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_restart_loses_nothing_and_leaves_nothing_running() {
    let dir = TempDir::new();

    // A task that succeeded, and one left queued by a server without workers.
    let s = TestServer::start(config(dir.db())).await;
    let done = s.submit(FIXTURE).await;
    let before = s.wait_final(&done).await;
    assert_eq!(before["status"], "succeeded");
    let full = s
        .get(&format!("/v1/tasks/{done}/setpoints"))
        .await
        .text()
        .await
        .unwrap();
    s.stop().await;
    let mut idle = config(dir.db());
    idle.workers = 0;
    let s = TestServer::start(idle).await;
    let waiting = s.submit(FIXTURE).await;
    s.stop().await;

    // A task the database says is running, as after a crash.
    let crashed = {
        let store = Store::open(&config(dir.db()).db).unwrap();
        store.insert_task("tcrashed", "crashed", FIXTURE).unwrap();
        assert!(store.set_status("tcrashed", TaskStatus::Running).unwrap());
        "tcrashed".to_owned()
    };

    let s = TestServer::start(config(dir.db())).await;
    let after: Value = s.get_json(&format!("/v1/tasks/{done}")).await;
    assert_eq!(after["status"], "succeeded");
    assert_eq!(after["summary"], before["summary"]);
    // Regenerated from the stored spec: the same stream.
    let again = s
        .get(&format!("/v1/tasks/{done}/setpoints"))
        .await
        .text()
        .await
        .unwrap();
    assert_eq!(again, full);
    for id in [&waiting, &crashed] {
        let t = s.wait_final(id).await;
        assert_eq!(t["status"], "succeeded", "{id}: {t}");
    }
    let list: Value = s.get_json("/v1/tasks").await;
    assert_eq!(list["total"], 3);
    assert!(
        list["items"]
            .as_array()
            .unwrap()
            .iter()
            .all(|t| t["status"] != "running" && t["status"] != "queued")
    );
    s.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn model_limits_apply_to_posted_models() {
    let dir = TempDir::new();
    let mut cfg = config(dir.db());
    cfg.model_limits.max_faces = 4;
    let s = TestServer::start(cfg).await;
    let p = problem(s.post_json("/v1/models", CUBE).await, 413).await;
    assert_eq!(p["type"], "urn:cfplan:problem:model-too-large");
    assert!(p["detail"].as_str().unwrap().contains("max_faces"), "{p}");
    // An inline model of a task is held to the same limits.
    let mut task: Value =
        serde_json::from_str(include_str!("../fixtures/cube_corner.json")).unwrap();
    task["models"]["moving"] = serde_json::from_str(CUBE).unwrap();
    let p = problem(s.post_json("/v1/tasks", &task.to_string()).await, 413).await;
    assert_eq!(p["type"], "urn:cfplan:problem:model-too-large");
    assert_eq!(p["errors"][0]["pointer"], "/models/moving", "{p}");
    s.stop().await;
    // The model's size in bytes, below the body limit.
    let mut cfg = config(dir.db());
    cfg.model_limits.max_input_bytes = 200;
    let s = TestServer::start(cfg).await;
    let p = problem(s.post_json("/v1/models", CUBE).await, 413).await;
    assert_eq!(p["type"], "urn:cfplan:problem:model-too-large");
    assert!(p["detail"].as_str().unwrap().contains("200 bytes"), "{p}");
    s.stop().await;
}

/// A planning task whose moving model is a model stored with `POST /v1/models`: the pipeline
/// runs on the server (graph → plan → setpoints), and the path and the graph (JSON and DOT)
/// are served.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn planning_task_with_a_stored_model_runs_and_serves_its_graph_and_path() {
    let dir = TempDir::new();
    let s = TestServer::start(config(dir.db())).await;
    let r = s.post_json("/v1/models?name=cube", CUBE).await;
    assert_eq!(r.status(), 201);
    let model: Value = r.json().await.unwrap();
    let model_id = model["id"].as_str().unwrap().to_owned();

    let mut task: Value =
        serde_json::from_str(include_str!("../fixtures/cube_corner_table1.json")).unwrap();
    task["models"]["moving"] = model_id.clone().into();
    let id = s.submit(&task.to_string()).await;
    let done = s.wait_final(&id).await;
    assert_eq!(done["status"], "succeeded", "{done}");
    let dims: Vec<u64> = done["summary"]["contact_formations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["dim_wrench"].as_u64().unwrap())
        .collect();
    assert_eq!(dims, vec![6, 5, 4, 2, 3, 2, 4, 2, 3]);
    // CFs are labelled by their principal contacts with face names.
    let first = done["summary"]["contact_formations"][0]["label"]
        .as_str()
        .unwrap();
    assert!(first.contains("face-face(bottom,floor)"), "{first}");

    let path: Value = s.get_json(&format!("/v1/tasks/{id}/path")).await;
    assert_eq!(path["contact_formations"].as_array().unwrap().len(), 9);
    assert!(path["path"].as_array().unwrap().len() > 9);
    let graph: Value = s.get_json(&format!("/v1/tasks/{id}/graph")).await;
    assert!(
        graph["nodes"].as_array().unwrap().len() > 100,
        "{}",
        graph["nodes"]
    );
    let dot = s
        .get(&format!("/v1/tasks/{id}/graph?format=dot"))
        .await
        .text()
        .await
        .unwrap();
    assert!(dot.starts_with("graph contact_states {"), "{dot}");
    let robustness = done["summary"]["robustness"].as_array().unwrap();
    assert!(!robustness.is_empty(), "{done}");
    let setpoints = s
        .get(&format!("/v1/tasks/{id}/setpoints"))
        .await
        .text()
        .await
        .unwrap();
    assert_eq!(
        setpoints.lines().count() as u64,
        done["summary"]["setpoint_count"].as_u64().unwrap()
    );

    // An unknown stored-model id is still a clear 422.
    task["models"]["moving"] = "m_no_such".into();
    let p = problem(s.post_json("/v1/tasks", &task.to_string()).await, 422).await;
    assert!(p["detail"].as_str().unwrap().contains("m_no_such"), "{p}");
    s.stop().await;

    // After a restart the path, graph and setpoints come from the database, not from planning
    // again: with the task's model id broken in its stored spec, planning would fail.
    if common::postgres::selected() {
        let url = config(dir.db()).db.to_str().unwrap().to_owned();
        let name = url.split('?').next().unwrap().rsplit('/').next().unwrap();
        common::postgres::shared()
            .unwrap()
            .execute(
                name,
                &format!(
                    "UPDATE tasks SET spec = jsonb_set(spec::jsonb, '{{models,moving}}', '\"m_gone\"')::text WHERE id = '{id}'"
                ),
            )
            .unwrap();
    } else {
        let db = rusqlite::Connection::open(dir.db()).unwrap();
        let n = db
            .execute(
                "UPDATE tasks SET spec = json_set(spec, '$.models.moving', 'm_gone') WHERE id = ?1",
                [&id],
            )
            .unwrap();
        assert_eq!(n, 1);
    }
    let s = TestServer::start(config(dir.db())).await;
    let again: Value = s.get_json(&format!("/v1/tasks/{id}")).await;
    assert_eq!(again["summary"], done["summary"]);
    let path_again: Value = s.get_json(&format!("/v1/tasks/{id}/path")).await;
    assert_eq!(path_again, path);
    let graph_again: Value = s.get_json(&format!("/v1/tasks/{id}/graph")).await;
    assert_eq!(graph_again, graph);
    let dot_again = s
        .get(&format!("/v1/tasks/{id}/graph?format=dot"))
        .await
        .text()
        .await
        .unwrap();
    assert_eq!(dot_again, dot);
    let r = s.get(&format!("/v1/tasks/{id}/setpoints")).await;
    assert_eq!(r.status(), 200);
    assert_eq!(
        r.text().await.unwrap(),
        setpoints,
        "the same stream after a restart"
    );
    // Deleting the task deletes its result.
    let r = s.delete(&format!("/v1/tasks/{id}")).await;
    assert_eq!(r.status(), 204);
    let store = Store::open(&config(dir.db()).db).unwrap();
    assert_eq!(store.result_path(&id).unwrap(), None);
    s.stop().await;
}

/// The planning fixtures (the explicit-path one and the stored-model Table 1 one have their
/// own tests) over HTTP: it succeeds with a Table 1 summary, robustness bounds, its path and
/// graph; the progress seen on the events stream and on GET moves between 0 and 1.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn every_planning_fixture_plans_with_its_progress_shown() {
    let dir = TempDir::new();
    let s = TestServer::start(config(dir.db())).await;
    let fixtures = [
        ("cube_corner", include_str!("../fixtures/cube_corner.json")),
        ("peg_in_hole", include_str!("../fixtures/peg_in_hole.json")),
        (
            "l_block_slot",
            include_str!("../fixtures/l_block_slot.json"),
        ),
    ];
    let mut ids = Vec::new();
    for (name, text) in fixtures {
        ids.push((name, s.submit(text).await));
    }
    // The first one is being planned now: watch it with events and with polling.
    let watched = ids[0].1.clone();
    let events = s.get(&format!("/v1/tasks/{watched}/events")).await;
    let poll = {
        let (http, url) = (s.http.clone(), s.at(&format!("/v1/tasks/{watched}")));
        tokio::spawn(async move {
            let mut seen = Vec::new();
            loop {
                let v: Value = http.get(&url).send().await.unwrap().json().await.unwrap();
                let status = v["status"].as_str().unwrap().to_owned();
                seen.push((status.clone(), v["progress"].as_f64().unwrap()));
                if status != "queued" && status != "running" {
                    return seen;
                }
                tokio::time::sleep(Duration::from_millis(5)).await;
            }
        })
    };
    let events = sse_data(events).await;
    let progress: Vec<f64> = events
        .iter()
        .map(|e| e["progress"].as_f64().unwrap())
        .collect();
    assert!(
        progress.windows(2).all(|w| w[0] <= w[1]),
        "progress went back: {progress:?}"
    );
    let between = events
        .iter()
        .filter(|e| e["status"] == "running")
        .map(|e| e["progress"].as_f64().unwrap())
        .filter(|p| *p > 0.05 && *p < 1.0)
        .count();
    assert!(between >= 3, "too few progress events: {events:?}");
    assert_eq!(events.last().unwrap()["status"], "succeeded");
    assert_eq!(progress.last(), Some(&1.0));
    let polled = poll.await.unwrap();
    assert!(
        polled
            .iter()
            .any(|(st, p)| st == "running" && *p > 0.05 && *p < 1.0),
        "GET never showed intermediate progress: {polled:?}"
    );

    for (name, id) in &ids {
        let t = s.wait_final(id).await;
        assert_eq!(t["status"], "succeeded", "{name}: {t}");
        assert_eq!(t["progress"], 1.0);
        let summary = &t["summary"];
        let cfs = summary["contact_formations"].as_array().unwrap();
        assert!(cfs.len() >= 2, "{name}: {summary}");
        for cf in cfs {
            assert_eq!(
                cf["dim_wrench"].as_u64().unwrap() + cf["dim_twist"].as_u64().unwrap(),
                6,
                "{name}: {cf}"
            );
            let pcs = cf["principal_contacts"].as_array().unwrap();
            let label = cf["label"].as_str().unwrap();
            for pc in pcs {
                assert!(label.contains(pc.as_str().unwrap()), "{name}: {cf}");
            }
            // Free space has none; every other CF has some.
            assert_eq!(pcs.is_empty(), label == "{}", "{name}: {cf}");
            assert!(cf["duration"].as_f64().unwrap() >= 0.0);
        }
        for k in [
            "kinetic_energy",
            "potential_energy",
            "twist_length",
            "wrench_length",
        ] {
            assert!(summary["norms"][k].as_f64().unwrap() > 0.0, "{name}: {k}");
        }
        assert_eq!(summary["norms"]["inertia"].as_array().unwrap().len(), 6);
        assert_eq!(summary["norms"]["compliance"].as_array().unwrap().len(), 6);
        for b in summary["robustness"].as_array().unwrap() {
            assert!(
                b["to"].as_u64().unwrap() == b["from"].as_u64().unwrap() + 1,
                "{b}"
            );
            assert!(b["translation"].as_f64().unwrap() >= 0.0);
        }

        let path: Value = s.get_json(&format!("/v1/tasks/{id}/path")).await;
        let labels = path["contact_formations"].as_array().unwrap();
        assert_eq!(labels.len(), cfs.len(), "{name}");
        assert_eq!(labels[0], cfs[0]["label"], "{name}");
        let poses = path["path"].as_array().unwrap();
        assert!(poses.len() > cfs.len(), "{name}");
        assert_eq!(poses.last().unwrap()["cf_index"], cfs.len() as u64 - 1);

        let r = s.get(&format!("/v1/tasks/{id}/graph")).await;
        assert_eq!(r.headers()["content-type"], "application/json");
        let graph: Value = r.json().await.unwrap();
        assert!(
            graph["nodes"].as_array().unwrap().len() >= cfs.len(),
            "{name}"
        );
        let r = s.get(&format!("/v1/tasks/{id}/graph?format=dot")).await;
        assert_eq!(r.headers()["content-type"], "text/vnd.graphviz");
        assert!(
            r.text()
                .await
                .unwrap()
                .starts_with("graph contact_states {")
        );

        let count = summary["setpoint_count"].as_u64().unwrap();
        let stream = s
            .get(&format!("/v1/tasks/{id}/setpoints?from={}", count - 3))
            .await
            .text()
            .await
            .unwrap();
        let seqs: Vec<u64> = stream
            .lines()
            .map(|l| {
                serde_json::from_str::<Value>(l).unwrap()["seq"]
                    .as_u64()
                    .unwrap()
            })
            .collect();
        assert_eq!(seqs, vec![count - 3, count - 2, count - 1], "{name}");
    }
    let cube = s.wait_final(&ids[0].1).await;
    assert_eq!(
        cube["summary"]["contact_formations"][0]["principal_contacts"],
        serde_json::json!([
            "face-face(bottom,floor)",
            "face-face(side_ny,wall_y)",
            "face-face(side_nx,wall_x)"
        ]),
        "{cube}"
    );
    assert!(
        !cube["summary"]["robustness"].as_array().unwrap().is_empty(),
        "the cube-corner path enters more constrained CFs: {cube}"
    );
    problem(
        s.get(&format!("/v1/tasks/{}/graph?format=xml", ids[0].1))
            .await,
        400,
    )
    .await;
    s.stop().await;
}

/// The planner's typed errors, found by a worker, fail the task with a 422 problem that names
/// the CF; geometry errors found up front are answered 422 at once.
/// Two faces of the cube on the floor at once: infeasible, found when the graph is built.
fn infeasible_start() -> String {
    with(
        CUBE_CORNER,
        "/start",
        serde_json::json!([
            {"kind": "face-face", "moving": "bottom", "fixed": "floor"},
            {"kind": "face-face", "moving": "top", "fixed": "floor"}
        ]),
    )
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_infeasible_contact_formation_fails_the_task_at_its_pointer() {
    let dir = TempDir::new();
    let s = TestServer::start(config(dir.db())).await;
    let id = s.submit(&infeasible_start()).await;
    let t = s.wait_final(&id).await;
    assert_eq!(t["status"], "failed", "{t}");
    let e = &t["error"];
    assert_eq!(e["status"], 422);
    assert_eq!(e["type"], "urn:cfplan:problem:infeasible-contact-formation");
    assert_eq!(e["errors"][0]["pointer"], "/start");
    assert!(
        e["detail"]
            .as_str()
            .unwrap()
            .contains("face-face(top,floor)"),
        "{e}"
    );
    s.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_failed_planning_task_has_no_path_graph_or_setpoints() {
    let dir = TempDir::new();
    let s = TestServer::start(config(dir.db())).await;
    let id = s.submit(&infeasible_start()).await;
    assert_eq!(s.wait_final(&id).await["status"], "failed");
    for what in ["path", "graph", "setpoints"] {
        problem(s.get(&format!("/v1/tasks/{id}/{what}")).await, 409).await;
    }
    s.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_graph_cut_to_its_seeds_fails_as_an_unreachable_goal() {
    let dir = TempDir::new();
    let s = TestServer::start(config(dir.db())).await;
    let cut = with(CUBE_CORNER, "/graph", serde_json::json!({"max_nodes": 4}));
    let id = s.submit(&cut).await;
    let t = s.wait_final(&id).await;
    assert_eq!(t["status"], "failed", "{t}");
    assert_eq!(t["error"]["type"], "urn:cfplan:problem:unreachable-goal");
    assert!(
        t["error"]["detail"].as_str().unwrap().contains("max_nodes"),
        "{t}"
    );
    s.stop().await;
}

/// The cube model without one face (and its name): an open mesh.
fn open_cube() -> Value {
    let mut open: Value = serde_json::from_str(CUBE).unwrap();
    open["faces"].as_array_mut().unwrap().pop();
    open["face_names"]
        .as_object_mut()
        .unwrap()
        .remove("side_nx");
    open
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_open_mesh_is_refused_as_a_model() {
    let dir = TempDir::new();
    let s = TestServer::start(config(dir.db())).await;
    let p = problem(
        s.post_json("/v1/models", &open_cube().to_string()).await,
        422,
    )
    .await;
    assert_eq!(p["type"], "urn:cfplan:problem:invalid-model");
    assert!(p["detail"].as_str().unwrap().contains("open"), "{p}");
    s.stop().await;
}

/// A task cancelled while a worker plans it: DELETE answers the cancelled task at once, the
/// worker is free for the next task, and the late result is discarded.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_running_planning_task_cancels_and_frees_its_worker() {
    let dir = TempDir::new();
    let mut cfg = config(dir.db());
    cfg.workers = 1;
    let s = TestServer::start(cfg).await;
    let id = s.submit(include_str!("../fixtures/cube_corner.json")).await;
    let mut running = false;
    for _ in 0..2000 {
        let v: Value = s.get_json(&format!("/v1/tasks/{id}")).await;
        if v["status"] == "running" {
            running = true;
            break;
        }
        tokio::time::sleep(Duration::from_millis(5)).await;
    }
    assert!(running, "the task never ran");
    let watch = s.get(&format!("/v1/tasks/{id}/events")).await;
    let r = s.delete(&format!("/v1/tasks/{id}")).await;
    assert_eq!(r.status(), 200);
    assert_eq!(r.json::<Value>().await.unwrap()["status"], "cancelled");
    let events = sse_data(watch).await;
    assert_eq!(events.last().unwrap()["status"], "cancelled", "{events:?}");
    // The only worker takes the next task although the cancelled planning still runs.
    let next = s.submit(FIXTURE).await;
    let t = s.wait_final(&next).await;
    assert_eq!(t["status"], "succeeded");
    let t: Value = s.get_json(&format!("/v1/tasks/{id}")).await;
    assert_eq!(t["status"], "cancelled");
    problem(s.get(&format!("/v1/tasks/{id}/setpoints")).await, 409).await;
    s.stop().await;
}

/// `cfplan serve` itself: with only a free port asked for, in an empty working directory, it
/// creates its database there, listens on loopback, and takes its token from `CFPLAN_TOKEN`.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_serve_command_runs_with_its_defaults() {
    // The defaults themselves: loopback, port 8080, a database file in the working directory.
    let defaults = cfplan::server::ServerConfig::default();
    assert_eq!(defaults.addr.to_string(), "127.0.0.1:8080");
    assert_eq!(defaults.db, std::path::PathBuf::from("cfplan.db"));
    let help = std::process::Command::new(env!("CARGO_BIN_EXE_cfplan"))
        .args(["serve", "--help"])
        .output()
        .unwrap();
    let help = String::from_utf8_lossy(&help.stdout);
    assert!(help.contains("[default: 127.0.0.1:8080]"), "{help}");
    assert!(help.contains("[default: cfplan.db]"), "{help}");

    let dir = TempDir::new();
    let mut child = common::serve::ServeChild::spawn(
        common::serve::serve_command()
            .current_dir(dir.path())
            .env("CFPLAN_TOKEN", "t0ken"),
    );
    let url = child.url().expect("the server listens");
    let result = async {
        assert!(url.starts_with("http://127.0.0.1:"), "{url}");
        cfplan::tls::install_crypto_provider(); // reqwest is built without a provider
        let http = reqwest::Client::new();
        let health = http.get(format!("{url}/healthz")).send().await.unwrap();
        assert_eq!(health.status(), 200);
        let r = http
            .post(format!("{url}/v1/tasks"))
            .header("content-type", "application/json")
            .body(FIXTURE)
            .send()
            .await
            .unwrap();
        problem(r, 401).await;
        let r = http
            .post(format!("{url}/v1/tasks"))
            .header("content-type", "application/json")
            .header("authorization", "Bearer t0ken")
            .body(FIXTURE)
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 202);
        assert!(dir.path().join("cfplan.db").exists());
    };
    tokio::time::timeout(Duration::from_secs(30), result)
        .await
        .expect("the server answered in time");
    drop(child);
}

/// `data` with every vertex coordinate doubled (exact in floating point): a valid model that
/// differs from every built-in one, so that an answer can only match it by serving it.
fn doubled(data: &str) -> Value {
    let mut v: Value = serde_json::from_str(data).unwrap();
    for vertex in v["vertices"].as_array_mut().unwrap() {
        for c in vertex.as_array_mut().unwrap() {
            *c = (c.as_f64().unwrap() * 2.0).into();
        }
    }
    v
}

fn model_data(v: &Value) -> cfplan::model::PolyhedronData {
    serde_json::from_value(v.clone()).expect("a model's JSON form")
}

/// `GET /v1/tasks/{id}/models` serves the models a planning task names, however it names
/// them: by built-in name, by stored model id, inline. They are there while the task waits
/// (no worker runs here), and the executor's client reads them back as polyhedra.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_planning_task_serves_the_models_it_names() {
    let dir = TempDir::new();
    let s = TestServer::start(cfplan::server::ServerConfig {
        workers: 0,
        ..config(dir.db())
    })
    .await;
    let builtin = |name: &str| -> Value {
        let text = cfplan::task::BUILTIN_MODELS
            .iter()
            .find(|(n, _)| *n == name)
            .unwrap()
            .1;
        serde_json::from_str(text).unwrap()
    };
    let base: Value = serde_json::from_str(include_str!("../fixtures/cube_corner.json")).unwrap();
    let models = |id: String| {
        let s = &s;
        async move {
            let r = s.get(&format!("/v1/tasks/{id}/models")).await;
            assert_eq!(r.status(), 200);
            assert_eq!(r.headers()["content-type"], "application/json");
            let v: Value = r.json().await.unwrap();
            (model_data(&v["moving"]), model_data(&v["fixed"]))
        }
    };

    // By built-in name.
    let by_name = s.submit(&base.to_string()).await;
    let (moving, fixed) = models(by_name.clone()).await;
    assert_eq!(moving, model_data(&builtin("cube_0.25")));
    assert_eq!(fixed, model_data(&builtin("corner")));

    // By stored id (a cube twice the built-in one) and inline (a corner twice the built-in).
    let stored = doubled(CUBE);
    let r = s.post_json("/v1/models", &stored.to_string()).await;
    assert_eq!(r.status(), 201);
    let model_id = r.json::<Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_owned();
    let inline = doubled(&builtin("corner").to_string());
    let mut task = base.clone();
    task["models"]["moving"] = model_id.into();
    task["models"]["fixed"] = inline.clone();
    let by_id_and_inline = s.submit(&task.to_string()).await;
    let (moving, fixed) = models(by_id_and_inline.clone()).await;
    assert_eq!(moving, model_data(&stored));
    assert_eq!(fixed, model_data(&inline));
    assert_ne!(moving, model_data(&builtin("cube_0.25")));

    // The executor's client: the same models, as polyhedra; an explicit-path task has none.
    let explicit = s.submit(FIXTURE).await;
    let url = s.url.clone();
    let (stored_back, inline_back, none) = tokio::task::spawn_blocking(move || {
        let c = cfplan::executor::Client::new(&url).unwrap();
        let (m, f) = c.task_models(&by_id_and_inline).unwrap();
        (m.to_data(), f.to_data(), c.task_models(&explicit))
    })
    .await
    .unwrap();
    assert_eq!(stored_back, model_data(&stored));
    assert_eq!(inline_back, model_data(&inline));
    assert!(
        matches!(none, Err(cfplan::executor::ClientError::NoModels { .. })),
        "{none:?}"
    );
    s.stop().await;
}

/// An explicit-path task carries no models: 404 `no-models`, told apart from an unknown task
/// (404 `not-found`).
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn task_models_of_an_explicit_path_or_an_unknown_task_are_404_problems() {
    let dir = TempDir::new();
    let s = TestServer::start(cfplan::server::ServerConfig {
        workers: 0,
        ..config(dir.db())
    })
    .await;
    let id = s.submit(FIXTURE).await;
    let p = problem(s.get(&format!("/v1/tasks/{id}/models")).await, 404).await;
    assert_eq!(p["type"], "urn:cfplan:problem:no-models");
    assert!(p["detail"].as_str().unwrap().contains(&id), "{p}");
    assert!(
        p["detail"].as_str().unwrap().contains("explicit-path"),
        "{p}"
    );
    let p = problem(s.get("/v1/tasks/t_no_such/models").await, 404).await;
    assert_eq!(p["type"], "urn:cfplan:problem:not-found");
    assert!(p["detail"].as_str().unwrap().contains("t_no_such"), "{p}");
    s.stop().await;
}

/// The telemetry body is required (at least one record) and the finish summary is an
/// `ExecutionSummary`, as the OpenAPI document says: an empty batch, a summary of the wrong
/// shape and a finish with a state only the server sets are refused with 400; a summary with
/// `null` for an undefined RMS (what the executor sends for a CF without samples) is taken.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn telemetry_and_finish_bodies_are_checked_as_documented() {
    let (_dir, s, task, _) = succeeded(FIXTURE).await;
    let r = s
        .post_json(&format!("/v1/tasks/{task}/executions"), "")
        .await;
    assert_eq!(r.status(), 201);
    let e = r.json::<Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_owned();
    let telemetry = format!("/v1/executions/{e}/telemetry");
    for empty in ["", "\n\n", "[]", " [ ] "] {
        let p = problem(s.post_json(&telemetry, empty).await, 400).await;
        assert!(
            p["detail"]
                .as_str()
                .unwrap()
                .contains("no telemetry record"),
            "{empty:?}: {p}"
        );
    }
    let r = s
        .post_json(&telemetry, r#"[{"tick": 0}, {"tick": 1, "t": 0.01}]"#)
        .await;
    assert_eq!(r.status(), 200);
    assert_eq!(r.json::<Value>().await.unwrap()["accepted"], 2);

    let finish = format!("/v1/executions/{e}/finish");
    for bad in [
        r#"{"status": "running"}"#,
        r#"{"status": "abandoned"}"#,
        r#"{"status": "succeeded", "summary": [1]}"#,
        r#"{"status": "succeeded", "summary": {"ticks": "many"}}"#,
        r#"{"status": "succeeded", "summary": {"cfs": [{"achieved": [["CF1"]]}]}}"#,
    ] {
        problem(s.post_json(&finish, bad).await, 400).await;
    }
    let summary = serde_json::json!({"cfs": [{"cf_index": 0, "label": "CF1", "dim_wrench": 3,
        "dim_twist": 3, "time_in_cf": 1.5, "achieved": [["CF1", 1.0]], "reached": true,
        "match_fraction": 1.0, "rms_force_error_w": 0.5, "rms_torque_error_w": 0.1,
        "rms_force_error_w_settled": null, "rms_torque_error_w_settled": null,
        "max_penetration": 1e-4, "guard_hold": null, "guard_timed_out": false}],
        "ticks": 150, "sim_time": 1.5, "wall_time": 0.2, "stopped_ticks": 0,
        "guarded_ticks": 0, "achieved_sequence": ["CF1"], "transients": [],
        "sequence_as_planned": true, "max_penetration": 1e-4, "max_force": 30.0,
        "all_reached": true});
    let body = serde_json::json!({"status": "succeeded", "summary": summary}).to_string();
    let r = s.post_json(&finish, &body).await;
    assert_eq!(r.status(), 200);
    let v: Value = r.json().await.unwrap();
    assert_eq!(v["status"], "succeeded");
    assert_eq!(v["summary"], summary);
    s.stop().await;
}
