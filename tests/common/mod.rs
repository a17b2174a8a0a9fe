//! Shared helpers of the server integration tests: start a real server on an ephemeral port
//! with a temporary database, talk to it over HTTP.

#![allow(dead_code)]

pub mod acceptance;
pub mod planned_run;
pub mod postgres;
pub mod serve;

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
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

/// The lease of the servers under test on PostgreSQL: short, so that a task of a killed
/// server is taken over by its restart within seconds (on SQLite a restart recovers at once).
pub const PG_LEASE: Duration = Duration::from_secs(2);

/// The database of a server under test at `db` (a file path): the path itself, or — with
/// `CFPLAN_TEST_BACKEND=postgres` — the URL of a PostgreSQL database named after it (the same
/// path gives the same database, so a restart finds its data).
pub fn database(db: &Path) -> PathBuf {
    if postgres::selected() {
        PathBuf::from(postgres::database_for(db))
    } else {
        db.to_owned()
    }
}

/// `cfplan serve`'s arguments for the database at `db` ([`database`]): `--db`, and on
/// PostgreSQL the short lease [`PG_LEASE`].
pub fn serve_db_args(db: &Path) -> Vec<std::ffi::OsString> {
    let mut args = vec!["--db".into(), database(db).into_os_string()];
    if postgres::selected() {
        args.extend(["--lease".into(), PG_LEASE.as_secs().to_string().into()]);
    }
    args
}

/// A config on 127.0.0.1:0 with the database at `db` — or, with
/// `CFPLAN_TEST_BACKEND=postgres`, in a PostgreSQL database named after `db` ([`database`])
/// with a short lease ([`PG_LEASE`]).
pub fn config(db: PathBuf) -> ServerConfig {
    let lease = if postgres::selected() {
        PG_LEASE
    } else {
        ServerConfig::default().lease
    };
    ServerConfig {
        addr: "127.0.0.1:0".parse().unwrap(),
        db: database(&db),
        workers: 2,
        queue: 16,
        lease,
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

    /// `GET path`; the answer is checked against the OpenAPI document ([`conforming`]).
    pub async fn get(&self, path: &str) -> reqwest::Response {
        conforming(
            "get",
            path,
            self.http.get(self.at(path)).send().await.expect("GET"),
        )
        .await
    }

    /// `POST path` with a JSON body; the answer is checked against the OpenAPI document.
    pub async fn post_json(&self, path: &str, body: &str) -> reqwest::Response {
        let r = self
            .http
            .post(self.at(path))
            .header("content-type", "application/json")
            .body(body.to_owned())
            .send()
            .await
            .expect("POST");
        conforming("post", path, r).await
    }

    /// `DELETE path`; the answer is checked against the OpenAPI document.
    pub async fn delete(&self, path: &str) -> reqwest::Response {
        let r = self
            .http
            .delete(self.at(path))
            .send()
            .await
            .expect("DELETE");
        conforming("delete", path, r).await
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
        let r = self
            .http
            .post(self.at(path))
            .header("content-type", "application/json")
            .header("authorization", authorization)
            .body(body.to_owned())
            .send()
            .await
            .expect("POST");
        conforming("post", path, r).await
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

/// Reads a server-sent events body to its end and returns the JSON data of each event; each
/// frame (`event: status`, `data: …`) is checked against the document's `StatusEventFrame`.
pub async fn sse_data(r: reqwest::Response) -> Vec<Value> {
    assert_eq!(r.headers()["content-type"], "text/event-stream");
    let text = r.text().await.expect("events body");
    let frame = validator("#/components/schemas/StatusEventFrame");
    let content = validator("#/components/schemas/TaskEvent");
    let mut data = Vec::new();
    for block in text.split("\n\n").filter(|b| !b.trim().is_empty()) {
        let mut event = None;
        let mut raw = None;
        for line in block.lines() {
            if let Some(e) = line.strip_prefix("event: ") {
                event = Some(e.to_owned());
            } else if let Some(d) = line.strip_prefix("data: ") {
                raw = Some(d.to_owned());
            } else {
                assert!(
                    line.starts_with(':'),
                    "an SSE line the document does not name: {line:?}"
                );
            }
        }
        let Some(raw) = raw else { continue };
        let v = serde_json::json!({"event": event, "data": raw});
        assert_valid(&frame, &v, "an SSE frame of /v1/tasks/{id}/events");
        // The data's `contentSchema` (an annotation in JSON Schema, so checked here).
        let payload: Value = serde_json::from_str(&raw).expect("event data is JSON");
        assert_valid(&content, &payload, "the data of an SSE frame");
        data.push(payload);
    }
    data
}

/// The OpenAPI document the server serves (default limits), as JSON.
pub fn spec() -> &'static Value {
    static SPEC: OnceLock<Value> = OnceLock::new();
    SPEC.get_or_init(|| {
        serde_json::from_str(&cfplan::server::openapi::spec_json()).expect("the spec is JSON")
    })
}

/// A JSON Schema validator (draft 2020-12, formats asserted) for the schema at `pointer`
/// (`#/…`) of the OpenAPI document, its `$ref`s resolved in the document; compiled once.
pub fn validator(pointer: &str) -> Arc<jsonschema::Validator> {
    let schema = spec()
        .pointer(&pointer[1..])
        .unwrap_or_else(|| panic!("the document has {pointer}"));
    validator_of(pointer, schema)
}

/// A validator for `schema` (a schema of the OpenAPI document, found at `pointer`), its
/// `$ref`s resolved in the document's components; compiled once per pointer.
pub fn validator_of(pointer: &str, schema: &Value) -> Arc<jsonschema::Validator> {
    static CACHE: OnceLock<Mutex<HashMap<String, Arc<jsonschema::Validator>>>> = OnceLock::new();
    let cache = CACHE.get_or_init(Default::default);
    if let Some(v) = cache.lock().unwrap().get(pointer) {
        return v.clone();
    }
    let root = serde_json::json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "components": spec()["components"],
        "allOf": [schema],
    });
    let v = Arc::new(
        jsonschema::options()
            .with_draft(jsonschema::Draft::Draft202012)
            .should_validate_formats(true)
            .build(&root)
            .unwrap_or_else(|e| panic!("the schema at {pointer} compiles: {e}")),
    );
    cache.lock().unwrap().insert(pointer.to_owned(), v.clone());
    v
}

/// Panics with every error when `value` does not validate.
pub fn assert_valid(v: &jsonschema::Validator, value: &Value, what: &str) {
    let errors: Vec<String> = v
        .iter_errors(value)
        .map(|e| format!("{} at {}", e, e.instance_path()))
        .collect();
    assert!(
        errors.is_empty(),
        "{what} does not match the OpenAPI document:\n  {}\nvalue: {}",
        errors.join("\n  "),
        truncate(&value.to_string())
    );
}

fn truncate(s: &str) -> String {
    s.chars().take(2000).collect()
}

/// The documented operation for `method` on the concrete `path` (query removed): its JSON
/// pointer `#/paths/<template>/<method>`.
pub fn operation(method: &str, path: &str) -> Option<String> {
    let path = path.split('?').next().unwrap_or(path);
    let segments: Vec<&str> = path.split('/').collect();
    let paths = spec()["paths"].as_object()?;
    paths.iter().find_map(|(template, item)| {
        let t: Vec<&str> = template.split('/').collect();
        let fits = t.len() == segments.len()
            && t.iter()
                .zip(&segments)
                .all(|(a, b)| a == b || (a.starts_with('{') && a.ends_with('}')));
        (fits && item.get(method).is_some()).then(|| {
            let escaped = template.replace('~', "~0").replace('/', "~1");
            format!("#/paths/{escaped}/{method}")
        })
    })
}

/// Checks an answer against the OpenAPI document: its status is documented for the operation
/// (`method`, concrete `path`), its content type is one documented for that status, and its
/// body validates against that schema (each line of NDJSON against the line's schema). An
/// event stream is returned unread (see [`sse_data`]); any other body is read, checked and put
/// back into the returned response.
pub async fn conforming(method: &str, path: &str, r: reqwest::Response) -> reqwest::Response {
    let status = r.status().as_u16();
    let content_type = r
        .headers()
        .get("content-type")
        .and_then(|v| v.to_str().ok())
        .map(|c| c.split(';').next().unwrap_or(c).trim().to_owned());
    let Some(op) = operation(method, path) else {
        // An undocumented route (a fallback): the answer must be a problem.
        if status >= 400 {
            assert_eq!(
                content_type.as_deref(),
                Some("application/problem+json"),
                "{method} {path}"
            );
        }
        return r;
    };
    let responses = spec()
        .pointer(&format!("{}/responses", &op[1..]))
        .unwrap_or_else(|| panic!("{op} has responses"));
    let key = status.to_string();
    assert!(
        responses.get(&key).is_some(),
        "{method} {path} answered {status}, which the OpenAPI document does not list for {op}"
    );
    if content_type.as_deref() == Some("text/event-stream") || status == 204 {
        return r;
    }
    let content = &responses[&key]["content"];
    let Some(ct) = content_type else {
        assert!(
            content.is_null(),
            "{method} {path} {status}: no content type"
        );
        return r;
    };
    assert!(
        content.get(&ct).is_some(),
        "{method} {path} {status}: content type {ct} is not documented ({content})"
    );
    let pointer = format!("{op}/responses/{key}/content/{ct}/schema");
    let v = validator_of(&pointer, &content[&ct]["schema"]);
    let mut builder = axum::http::Response::builder().status(status);
    for (name, value) in r.headers() {
        builder = builder.header(name, value);
    }
    let body = r.bytes().await.expect("the answer's body");
    if ct == "application/x-ndjson" {
        for (i, line) in body.split(|b| *b == b'\n').enumerate() {
            if line.is_empty() {
                continue;
            }
            let value: Value = serde_json::from_slice(line)
                .unwrap_or_else(|e| panic!("{method} {path}: NDJSON line {i} is not JSON: {e}"));
            assert_valid(&v, &value, &format!("{method} {path} {status}, line {i}"));
        }
    } else if ct.ends_with("json") {
        let value: Value = serde_json::from_slice(&body)
            .unwrap_or_else(|e| panic!("{method} {path} {status}: the body is not JSON: {e}"));
        assert_valid(&v, &value, &format!("{method} {path} {status}"));
    }
    reqwest::Response::from(builder.body(body).expect("a response"))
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
