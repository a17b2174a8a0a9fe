//! Several replicas on one PostgreSQL (issue 18): a replica killed half-way through 50 tasks
//! loses none and runs none twice; a setpoint stream started from it resumes, byte for byte,
//! from another; another replica's event stream shows the progress of a task one plans; a
//! replica stopped cleanly (SIGTERM) hands its running task over at once, not after its lease;
//! a cancel on one replica stops the run on another.
//!
//! Against a throwaway PostgreSQL of the test's own (`tests/common/postgres.rs`); skipped
//! with a message when PostgreSQL is absent, unless `CFPLAN_REQUIRE_POSTGRES` is set.

mod common;

use std::io::BufRead;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use common::postgres::PgServer;
use common::{FIXTURE, TestServer, config, sse_data};
use serde_json::Value;

/// `cfplan serve` on a free port on database `db`, with `workers` workers, a 1 s lease and
/// every task held 60 ms before it runs (the test-only delay), so that 50 tasks take a few
/// seconds on one worker.
fn serve(db: &str, workers: u16) -> Child {
    serve_with(db, workers, 1, Some(60))
}

/// `cfplan serve` on a free port on database `db`, with `workers` workers, a lease of
/// `lease_s` seconds and, if given, every task held `delay_ms` before it runs.
fn serve_with(db: &str, workers: u16, lease_s: u32, delay_ms: Option<u64>) -> Child {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_cfplan"));
    cmd.args(["serve", "--addr", "127.0.0.1:0", "--lease"])
        .arg(lease_s.to_string())
        .arg("--workers")
        .arg(workers.to_string())
        .args(["--db", db])
        .env("RUST_LOG", "warn")
        .stdout(Stdio::piped())
        .stderr(Stdio::null());
    if let Some(ms) = delay_ms {
        cmd.env("CFPLAN_FAULT_DELAY_MS", ms.to_string());
    }
    cmd.spawn().expect("cfplan serve starts")
}

/// The URL the server prints once it listens (its output read to the end by a thread).
fn url_of(child: &mut Child) -> String {
    let stdout = child.stdout.take().expect("stdout");
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        for line in std::io::BufReader::new(stdout).lines() {
            let Ok(line) = line else { break };
            if let Some(url) = line.split_whitespace().find(|w| w.starts_with("http://")) {
                let _ = tx.send(url.to_owned());
            }
        }
    });
    rx.recv_timeout(Duration::from_secs(30))
        .expect("the server listens")
}

/// The JSON document at `url`.
async fn json_at(http: &reqwest::Client, url: &str) -> Value {
    http.get(url).send().await.unwrap().json().await.unwrap()
}

/// The statuses of all tasks on the server at `url`, by id.
async fn statuses(http: &reqwest::Client, url: &str) -> Vec<(String, String)> {
    let page = json_at(http, &format!("{url}/v1/tasks?limit=100")).await;
    page["items"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| {
            (
                t["id"].as_str().unwrap().to_owned(),
                t["status"].as_str().unwrap().to_owned(),
            )
        })
        .collect()
}

/// The first `lines` lines of the NDJSON setpoint stream of task `id` at `url`, as bytes,
/// read without reading the rest (the stream is then dropped).
async fn stream_head(http: &reqwest::Client, url: &str, id: &str, lines: usize) -> Vec<u8> {
    let mut r = http
        .get(format!("{url}/v1/tasks/{id}/setpoints"))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    let mut head = Vec::new();
    while head.iter().filter(|b| **b == b'\n').count() < lines {
        let chunk = r.chunk().await.unwrap().expect("the stream ended early");
        head.extend_from_slice(&chunk);
    }
    let end = head
        .iter()
        .enumerate()
        .filter(|(_, b)| **b == b'\n')
        .nth(lines - 1)
        .map(|(i, _)| i + 1)
        .unwrap();
    head.truncate(end);
    head
}

async fn bytes(http: &reqwest::Client, url: &str) -> Vec<u8> {
    let r = http.get(url).send().await.unwrap();
    assert_eq!(r.status(), 200, "{url}");
    r.bytes().await.unwrap().to_vec()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn fifty_tasks_survive_a_replica_killed_half_way_each_run_to_success_once() {
    let Some(pg) = PgServer::start() else { return };
    let db = pg.database("scale");
    cfplan::tls::install_crypto_provider(); // reqwest is built without a provider
    let http = reqwest::Client::new();

    let mut a = serve(&db, 1);
    let url_a = url_of(&mut a);
    let mut task: Value = serde_json::from_str(FIXTURE).unwrap();
    for i in 0..50 {
        task["name"] = format!("task-{i:02}").into();
        let r = http
            .post(format!("{url_a}/v1/tasks"))
            .header("content-type", "application/json")
            .body(task.to_string())
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 202, "{}", r.text().await.unwrap_or_default());
    }
    // Half-way (at least 10 done, not all): a stream from A, then kill -9 A.
    let started = Instant::now();
    let first_done = loop {
        let done: Vec<String> = statuses(&http, &url_a)
            .await
            .into_iter()
            .filter(|(_, s)| s == "succeeded")
            .map(|(id, _)| id)
            .collect();
        if done.len() >= 10 {
            break done[0].clone();
        }
        assert!(started.elapsed() < Duration::from_secs(60), "A is too slow");
        tokio::time::sleep(Duration::from_millis(20)).await;
    };
    const HEAD: usize = 250;
    let head_from_a = stream_head(&http, &url_a, &first_done, HEAD).await;
    a.kill().expect("kill -9 A");
    a.wait().unwrap();
    let before: Vec<(String, String)> = pg
        .query(&pg_name(&db), "SELECT id, status FROM tasks ORDER BY seq")
        .into_iter()
        .map(|r| (r[0].clone().unwrap(), r[1].clone().unwrap()))
        .collect();
    let done_by_a: Vec<&String> = before
        .iter()
        .filter(|(_, s)| s == "succeeded")
        .map(|(id, _)| id)
        .collect();
    assert_eq!(before.len(), 50);
    assert!(
        done_by_a.len() < 50,
        "A finished everything before it was killed"
    );

    // B takes over: the queued tasks and, once its lease expired, the one A was running.
    let mut b = serve(&db, 2);
    let url_b = url_of(&mut b);
    let started = Instant::now();
    loop {
        let all = statuses(&http, &url_b).await;
        assert_eq!(all.len(), 50, "a task was lost");
        if all.iter().all(|(_, s)| s == "succeeded") {
            break;
        }
        assert!(
            all.iter().all(|(_, s)| s != "failed" && s != "cancelled"),
            "{all:?}"
        );
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "B did not finish: {all:?}"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    // Each run either was cut short by the kill (an interruption) or ran to success: one
    // success per task. What A had finished was not run again.
    let rows = pg.query(
        &pg_name(&db),
        "SELECT id, attempts, interruptions FROM tasks ORDER BY seq",
    );
    let mut interrupted = 0;
    for r in &rows {
        let id = r[0].as_deref().unwrap();
        let attempts: u32 = r[1].as_deref().unwrap().parse().unwrap();
        let interruptions: u32 = r[2].as_deref().unwrap().parse().unwrap();
        assert_eq!(
            attempts,
            interruptions + 1,
            "task {id} ran to success more than once"
        );
        if done_by_a.iter().any(|d| *d == id) {
            assert_eq!(attempts, 1, "task {id}, finished by A, ran again");
        }
        interrupted += interruptions;
    }
    assert!(
        interrupted <= 1,
        "A had one worker: at most one run was cut short"
    );

    // The stream started from A resumes from B at the next sequence number, byte for byte.
    let whole_from_b = bytes(&http, &format!("{url_b}/v1/tasks/{first_done}/setpoints")).await;
    let rest_from_b = bytes(
        &http,
        &format!("{url_b}/v1/tasks/{first_done}/setpoints?from={HEAD}"),
    )
    .await;
    assert!(!rest_from_b.is_empty());
    assert_eq!([head_from_a, rest_from_b].concat(), whole_from_b);
    b.kill().unwrap();
    b.wait().unwrap();
}

/// The database name of a URL made by [`PgServer::database`].
fn pg_name(url: &str) -> String {
    let path = url.split('?').next().unwrap();
    path.rsplit('/').next().unwrap().to_owned()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn replica_b_streams_the_progress_of_a_task_replica_a_plans_and_serves_its_result() {
    let Some(pg) = PgServer::start() else { return };
    let db = pg.database("events");
    let mut on_a = config("unused".into());
    on_a.db = db.clone().into();
    on_a.workers = 1;
    let mut on_b = on_a.clone();
    on_b.workers = 0; // B plans nothing: whatever it shows comes through the database
    let a = TestServer::start(on_a).await;
    let b = TestServer::start(on_b).await;
    let planning = include_str!("../fixtures/cube_corner.json");
    let id = a.submit(planning).await;
    let events = sse_data(b.get(&format!("/v1/tasks/{id}/events")).await).await;
    let last = events.last().expect("events");
    assert_eq!(last["status"], "succeeded", "{events:?}");
    assert!(
        events.iter().any(|e| e["status"] == "running"
            && e["progress"].as_f64().is_some_and(|p| p > 0.0 && p < 1.0)),
        "B showed no progress of the planning: {events:?}"
    );
    // Any replica serves any task: the stored graph and the same setpoints, byte for byte.
    for path in [
        format!("/v1/tasks/{id}/setpoints"),
        format!("/v1/tasks/{id}/path"),
        format!("/v1/tasks/{id}/graph"),
    ] {
        let from_a = bytes(&a.http, &a.at(&path)).await;
        let from_b = bytes(&b.http, &b.at(&path)).await;
        assert!(from_a == from_b, "{path} differs between the replicas");
    }
    b.stop().await;
    a.stop().await;
}

/// The status of task `id` on the server at `url`.
async fn status_of(http: &reqwest::Client, url: &str, id: &str) -> String {
    let t = json_at(http, &format!("{url}/v1/tasks/{id}")).await;
    t["status"].as_str().unwrap().to_owned()
}

/// Submits `body` to the server at `url` and waits (up to 30 s) until the task runs there;
/// its id.
async fn submit_running(http: &reqwest::Client, url: &str, body: &str) -> String {
    let r = http
        .post(format!("{url}/v1/tasks"))
        .header("content-type", "application/json")
        .body(body.to_owned())
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 202);
    let id = r.json::<Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_owned();
    let started = Instant::now();
    while status_of(http, url, &id).await != "running" {
        assert!(
            started.elapsed() < Duration::from_secs(30),
            "{url} never ran {id}"
        );
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    id
}

/// Waits up to `limit` for `child` to exit; its exit status, or `None` if it still runs.
fn wait_exit(child: &mut Child, limit: Duration) -> Option<std::process::ExitStatus> {
    let started = Instant::now();
    while started.elapsed() < limit {
        if let Some(status) = child.try_wait().unwrap() {
            return Some(status);
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    None
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_replica_stopped_by_sigterm_hands_its_task_over_long_before_its_lease_expires() {
    let Some(pg) = PgServer::start() else { return };
    let db = pg.database("release");
    cfplan::tls::install_crypto_provider(); // reqwest is built without a provider
    let http = reqwest::Client::new();
    const LEASE_S: u32 = 30;

    // A claims the task and holds it (the test-only delay: 10 min before it runs).
    let mut a = serve_with(&db, 1, LEASE_S, Some(600_000));
    let url_a = url_of(&mut a);
    let id = submit_running(&http, &url_a, FIXTURE).await;
    // B is up (idle) before A is stopped, so that only the hand-over is timed.
    let mut b = serve_with(&db, 1, LEASE_S, None);
    let url_b = url_of(&mut b);
    assert_eq!(status_of(&http, &url_b, &id).await, "running");

    // SIGTERM: A shuts down cleanly, giving its lease up.
    let stopped = Instant::now();
    // SAFETY: kill has no memory preconditions; the pid is our child's.
    let sent = unsafe { libc::kill(a.id() as libc::pid_t, libc::SIGTERM) };
    assert_eq!(sent, 0, "SIGTERM to A");
    let exit = wait_exit(&mut a, Duration::from_secs(15)).expect("A stops on SIGTERM");
    assert!(exit.success(), "A exited with {exit}");
    loop {
        let s = status_of(&http, &url_b, &id).await;
        if s == "succeeded" {
            break;
        }
        assert!(s == "queued" || s == "running", "the task became {s}");
        assert!(
            stopped.elapsed() < Duration::from_secs(u64::from(LEASE_S) / 3),
            "B has not finished the task {:?} after SIGTERM to A (lease {LEASE_S} s)",
            stopped.elapsed()
        );
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    let handed_over = stopped.elapsed();
    // Two claims (A's, B's), and A's stop counted no interruption.
    let rows = pg.query(
        &pg_name(&db),
        &format!("SELECT attempts, interruptions, status FROM tasks WHERE id = '{id}'"),
    );
    let row: Vec<&str> = rows[0].iter().map(|c| c.as_deref().unwrap()).collect();
    assert_eq!(row, ["2", "0", "succeeded"], "after {handed_over:?}");
    eprintln!(
        "handed over and finished by B {handed_over:?} after SIGTERM to A (lease {LEASE_S} s)"
    );
    b.kill().unwrap();
    b.wait().unwrap();
}

#[cfg(target_os = "linux")]
/// The CPU time (user + system) process `pid` has used so far (`/proc/PID/stat`; other load
/// on the machine does not add to it).
fn cpu_time(pid: u32) -> Duration {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap();
    // After the command name (in parentheses): utime and stime are the 12th and 13th fields.
    let fields: Vec<u64> = stat[stat.rfind(')').unwrap() + 1..]
        .split_whitespace()
        .skip(11)
        .take(2)
        .map(|f| f.parse().unwrap())
        .collect();
    Duration::from_secs_f64((fields[0] + fields[1]) as f64 / 100.0) // USER_HZ ticks
}

#[cfg(target_os = "linux")]
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_cancel_on_replica_b_stops_the_run_on_replica_a_through_the_database() {
    let Some(pg) = PgServer::start() else { return };
    let db = pg.database("cancel");
    cfplan::tls::install_crypto_provider(); // reqwest is built without a provider
    let http = reqwest::Client::new();
    // A plans; B, started once A holds the task, only answers. A's lease (30 s) is renewed
    // every 10 s, so what stops A's run within the second is the cancel's NOTIFY, not a lost
    // lease.
    let mut a = serve_with(&db, 1, 30, None);
    let url_a = url_of(&mut a);
    // The cube-corner task with tiny planner steps: several seconds of planning CPU.
    let mut slow: Value =
        serde_json::from_str(include_str!("../fixtures/cube_corner.json")).unwrap();
    slow["planner"]["steps"] = serde_json::json!({"translation": 3e-4, "rotation": 3e-4});
    let id = submit_running(&http, &url_a, &slow.to_string()).await;
    let mut b = serve_with(&db, 1, 30, None);
    let url_b = url_of(&mut b);
    // Seen from B: A is in the planning stage (0.7 onwards).
    let started = Instant::now();
    loop {
        let t = json_at(&http, &format!("{url_b}/v1/tasks/{id}")).await;
        if t["status"] == "running" && t["progress"].as_f64().unwrap_or(0.0) >= 0.7 {
            break;
        }
        assert!(t["status"] == "queued" || t["status"] == "running", "{t}");
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "A is too slow: {t}"
        );
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    let before = cpu_time(a.id());
    tokio::time::sleep(Duration::from_millis(500)).await;
    let busy = cpu_time(a.id()) - before;
    assert!(
        busy >= Duration::from_millis(50),
        "the slow task does not keep A busy ({busy:?} of CPU in 0.5 s)"
    );
    let r = http
        .delete(format!("{url_b}/v1/tasks/{id}"))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    tokio::time::sleep(Duration::from_millis(200)).await;
    let before = cpu_time(a.id());
    tokio::time::sleep(Duration::from_secs(1)).await;
    let after = cpu_time(a.id()) - before;
    // Idle, A still polls the queue once a second and listens.
    assert!(
        after <= Duration::from_millis(150),
        "A used {after:?} of CPU in the second after the cancel on B (busy before: {busy:?})"
    );
    for url in [&url_a, &url_b] {
        let t = json_at(&http, &format!("{url}/v1/tasks/{id}")).await;
        assert_eq!(t["status"], "cancelled", "{url}: {t}");
    }
    for mut child in [a, b] {
        child.kill().unwrap();
        child.wait().unwrap();
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_task_whose_lease_expired_once_too_often_is_failed_by_the_next_claim() {
    let Some(pg) = PgServer::start() else { return };
    let db = pg.database("giveup");
    cfplan::tls::install_crypto_provider(); // reqwest is built without a provider
    let http = reqwest::Client::new();
    // A holds the task (the test-only delay) and is killed; the task's runs were cut short
    // three times already (MAX_RETRIES) and its lease is over.
    let mut a = serve_with(&db, 1, 30, Some(600_000));
    let url_a = url_of(&mut a);
    let id = submit_running(&http, &url_a, FIXTURE).await;
    a.kill().unwrap();
    a.wait().unwrap();
    pg.execute(
        &pg_name(&db),
        &format!(
            "UPDATE tasks SET interruptions = 3, lease_until = now() - interval '1 second'
             WHERE id = '{id}'"
        ),
    )
    .unwrap();
    // B's first claim counts the fourth interruption and fails the task instead of running it.
    let mut b = serve_with(&db, 1, 30, None);
    let url_b = url_of(&mut b);
    let started = Instant::now();
    let t = loop {
        let t = json_at(&http, &format!("{url_b}/v1/tasks/{id}")).await;
        if t["status"] != "running" {
            break t;
        }
        assert!(
            started.elapsed() < Duration::from_secs(10),
            "B did not claim it: {t}"
        );
        tokio::time::sleep(Duration::from_millis(20)).await;
    };
    assert_eq!(t["status"], "failed", "{t}");
    assert_eq!(t["error"]["type"], "urn:cfplan:problem:interrupted", "{t}");
    let rows = pg.query(
        &pg_name(&db),
        &format!("SELECT attempts, interruptions, worker IS NULL FROM tasks WHERE id = '{id}'"),
    );
    let row: Vec<&str> = rows[0].iter().map(|c| c.as_deref().unwrap()).collect();
    assert_eq!(row, ["1", "4", "t"], "attempts, interruptions, no worker");
    b.kill().unwrap();
    b.wait().unwrap();
}
