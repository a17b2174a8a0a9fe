//! Shared helpers of the server integration tests: start a real server on an ephemeral port
//! with a temporary database, talk to it over HTTP.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;

use cfplan::server::{Server, ServerConfig};
use serde_json::Value;

/// The demonstration task (explicit path).
pub const FIXTURE: &str = include_str!("../../fixtures/cube_corner_demonstration.json");
/// A valid model.
pub const CUBE: &str = include_str!("../../fixtures/models/cube_0.25.json");

/// A fresh temporary folder (removed by [`TempDir`]'s drop).
pub struct TempDir(pub PathBuf);

impl TempDir {
    pub fn new() -> Self {
        static N: AtomicUsize = AtomicUsize::new(0);
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.subsec_nanos())
            .unwrap_or(0);
        let dir = std::env::temp_dir().join(format!(
            "cfplan-test-{}-{}-{nanos}",
            std::process::id(),
            N.fetch_add(1, Ordering::SeqCst)
        ));
        std::fs::create_dir_all(&dir).expect("temp dir");
        Self(dir)
    }

    pub fn db(&self) -> PathBuf {
        self.0.join("cfplan.db")
    }

    pub fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A config on 127.0.0.1:0 with the database at `db`.
pub fn config(db: PathBuf) -> ServerConfig {
    ServerConfig {
        addr: "127.0.0.1:0".parse().unwrap(),
        db,
        workers: 2,
        queue: 16,
        ..ServerConfig::default()
    }
}

/// A running server and a client for it.
pub struct TestServer {
    pub server: Server,
    pub url: String,
    pub http: reqwest::Client,
}

impl TestServer {
    pub async fn start(config: ServerConfig) -> Self {
        let server = Server::bind(config).await.expect("server starts");
        let url = server.url();
        Self {
            server,
            url,
            http: reqwest::Client::new(),
        }
    }

    pub async fn stop(self) {
        self.server.shutdown().await.expect("clean shutdown");
    }

    pub fn at(&self, path: &str) -> String {
        format!("{}{path}", self.url)
    }

    pub async fn get(&self, path: &str) -> reqwest::Response {
        self.http.get(self.at(path)).send().await.expect("GET")
    }

    pub async fn post_json(&self, path: &str, body: &str) -> reqwest::Response {
        self.http
            .post(self.at(path))
            .header("content-type", "application/json")
            .body(body.to_owned())
            .send()
            .await
            .expect("POST")
    }

    /// `DELETE path`.
    pub async fn delete(&self, path: &str) -> reqwest::Response {
        self.http
            .delete(self.at(path))
            .send()
            .await
            .expect("DELETE")
    }

    /// `GET path` as JSON (any status).
    pub async fn get_json(&self, path: &str) -> Value {
        self.get(path).await.json().await.expect("a JSON body")
    }

    /// Posts `body` as JSON with `Authorization: authorization`.
    pub async fn post_json_as(
        &self,
        path: &str,
        authorization: &str,
        body: &str,
    ) -> reqwest::Response {
        self.http
            .post(self.at(path))
            .header("content-type", "application/json")
            .header("authorization", authorization)
            .body(body.to_owned())
            .send()
            .await
            .expect("POST")
    }

    /// Posts the task of `case` and checks that it is refused as the case says.
    pub async fn assert_refused(&self, case: &Refused) {
        let r = self.post_json("/v1/tasks", &case.body).await;
        let status = r.status().as_u16();
        assert_eq!(status, case.status, "{}: status", case.name);
        let p = problem(r, case.status).await;
        if let Some(kind) = case.kind {
            assert_eq!(
                p["type"],
                format!("urn:cfplan:problem:{kind}"),
                "{}: {p}",
                case.name
            );
        }
        if let Some(pointer) = case.pointer {
            assert_eq!(p["errors"][0]["pointer"], pointer, "{}: {p}", case.name);
        }
        assert!(
            p["detail"].as_str().unwrap().contains(case.detail_has),
            "{}: the detail lacks {:?}: {p}",
            case.name,
            case.detail_has
        );
    }

    /// Posts a task, expects 202, returns its id.
    pub async fn submit(&self, body: &str) -> String {
        let r = self.post_json("/v1/tasks", body).await;
        assert_eq!(r.status(), 202, "{}", r.text().await.unwrap_or_default());
        let location = r.headers()["location"].to_str().unwrap().to_owned();
        let v: Value = r.json().await.unwrap();
        let id = v["id"].as_str().unwrap().to_owned();
        assert_eq!(location, format!("/v1/tasks/{id}"));
        id
    }

    /// Polls the task until it reaches a final state (60 s at most: the machine may be busy).
    pub async fn wait_final(&self, id: &str) -> Value {
        for _ in 0..6000 {
            let v: Value = self
                .get(&format!("/v1/tasks/{id}"))
                .await
                .json()
                .await
                .unwrap();
            if matches!(
                v["status"].as_str(),
                Some("succeeded" | "failed" | "cancelled")
            ) {
                return v;
            }
            tokio::time::sleep(Duration::from_millis(10)).await;
        }
        panic!("task {id} did not finish");
    }
}

/// A server with the task `body` submitted and succeeded: the folder (keep it alive), the
/// server, the task's id and its final view.
pub async fn succeeded(body: &str) -> (TempDir, TestServer, String, Value) {
    let dir = TempDir::new();
    let s = TestServer::start(config(dir.db())).await;
    let id = s.submit(body).await;
    let task = s.wait_final(&id).await;
    assert_eq!(task["status"], "succeeded", "{task}");
    (dir, s, id, task)
}

/// Reads a server-sent events body to its end and returns the JSON data of each event.
pub async fn sse_data(r: reqwest::Response) -> Vec<Value> {
    assert_eq!(r.headers()["content-type"], "text/event-stream");
    let text = r.text().await.expect("events body");
    text.lines()
        .filter_map(|l| l.strip_prefix("data: "))
        .map(|d| serde_json::from_str(d).expect("event data is JSON"))
        .collect()
}

/// Asserts that `r` is a problem+json with `status`, returns the problem.
pub async fn problem(r: reqwest::Response, status: u16) -> Value {
    assert_eq!(r.status().as_u16(), status, "status of {}", r.url());
    let ct = r
        .headers()
        .get("content-type")
        .map(|v| v.to_str().unwrap().to_owned())
        .unwrap_or_default();
    assert_eq!(
        ct,
        "application/problem+json",
        "content type of {}",
        r.url()
    );
    let v: Value = r.json().await.expect("problem JSON");
    assert_eq!(v["status"], status);
    for field in ["type", "title", "detail"] {
        assert!(v[field].is_string(), "problem lacks {field}: {v}");
    }
    v
}

/// A task body the server refuses, and how: one row of a table-driven test.
pub struct Refused {
    /// What the row checks.
    pub name: &'static str,
    /// The body posted.
    pub body: String,
    /// The answer's status.
    pub status: u16,
    /// The problem's kind (`urn:cfplan:problem:<kind>`), when the row checks it.
    pub kind: Option<&'static str>,
    /// The first error's JSON pointer, when the row checks it.
    pub pointer: Option<&'static str>,
    /// Text the detail must contain (`""`: any).
    pub detail_has: &'static str,
}

/// `text` (a JSON object) with the value at `pointer` set to `value` (the last key is added
/// when missing).
pub fn with(text: &str, pointer: &str, value: Value) -> String {
    let mut v: Value = serde_json::from_str(text).expect("JSON");
    let (parent, key) = pointer.rsplit_once('/').expect("a pointer");
    match v.pointer_mut(parent).expect("the parent exists") {
        Value::Array(a) => a[key.parse::<usize>().expect("an index")] = value,
        other => {
            other
                .as_object_mut()
                .expect("an object")
                .insert(key.to_owned(), value);
        }
    }
    v.to_string()
}
