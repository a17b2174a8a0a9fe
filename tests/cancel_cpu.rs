//! Cancellation and the time budget stop the work: a planning task made slow on purpose (tiny
//! planner steps) keeps a worker busy; once it is cancelled, or once it runs out of the
//! server's time budget, the server process stops using CPU within 100 ms.
//!
//! The server runs as a child process (`cfplan serve`), and the test reads the child's own
//! CPU time (`/proc/PID/stat`, utime + stime), which other load on the machine does not add
//! to: a busy machine only slows the child down.

#![cfg(target_os = "linux")]

mod common;

use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

/// Clock ticks per second of `/proc/PID/stat` (USER_HZ, 100 on every Linux ABI).
const TICKS_PER_S: f64 = 100.0;

/// CPU time the process may use in the second after its work stopped (idle workers, the
/// runtime's timers, a health request).
const IDLE_CPU: Duration = Duration::from_millis(100);

struct ServerProcess {
    child: Child,
    url: String,
    dir: PathBuf,
}

impl ServerProcess {
    /// Starts `cfplan serve` on a free port with a fresh database and one worker.
    fn start(name: &str, extra: &[&str]) -> Self {
        let dir = std::env::temp_dir().join(format!("cfplan-cancel-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let mut child = Command::new(env!("CARGO_BIN_EXE_cfplan"))
            .args(["serve", "--addr", "127.0.0.1:0", "--workers", "1"])
            .args(common::serve_db_args(&dir.join("cfplan.db")))
            .args(extra)
            .env("RUST_LOG", "warn")
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("cfplan serve starts");
        // The first line naming a URL gives the address; the rest of the output is drained (a
        // closed pipe would fail the child's writes).
        let stdout = BufReader::new(child.stdout.take().unwrap());
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            for line in stdout.lines().map_while(Result::ok) {
                if let Some(url) = line.split_whitespace().find(|w| w.starts_with("http://")) {
                    let _ = tx.send(url.to_owned());
                }
            }
        });
        let url = rx
            .recv_timeout(Duration::from_secs(60))
            .expect("cfplan serve printed its address");
        Self { child, url, dir }
    }

    /// The child's CPU time so far (user + system).
    fn cpu(&self) -> Duration {
        let stat = std::fs::read_to_string(format!("/proc/{}/stat", self.child.id())).unwrap();
        // Fields after the command name (which is in parentheses and may contain spaces):
        // state is field 3, utime field 14, stime field 15.
        let rest = &stat[stat.rfind(')').unwrap() + 1..];
        let f: Vec<&str> = rest.split_whitespace().collect();
        let ticks: u64 = f[11].parse::<u64>().unwrap() + f[12].parse::<u64>().unwrap();
        Duration::from_secs_f64(ticks as f64 / TICKS_PER_S)
    }

    /// CPU time used during the next `window`.
    async fn cpu_during(&self, window: Duration) -> Duration {
        let before = self.cpu();
        tokio::time::sleep(window).await;
        self.cpu().saturating_sub(before)
    }
}

impl Drop for ServerProcess {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// The cube-corner task with planner steps of 0.3 mm and 0.3 mrad (a few times the smallest
/// steps the server accepts): its planning stage takes several seconds of CPU.
fn slow_task() -> String {
    let mut t: Value = serde_json::from_str(include_str!("../fixtures/cube_corner.json")).unwrap();
    t["planner"]["steps"] = serde_json::json!({"translation": 3e-4, "rotation": 3e-4});
    t.to_string()
}

async fn submit(http: &reqwest::Client, url: &str, body: &str) -> String {
    let r = http
        .post(format!("{url}/v1/tasks"))
        .header("content-type", "application/json")
        .body(body.to_owned())
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 202);
    r.json::<Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_owned()
}

async fn task(http: &reqwest::Client, url: &str, id: &str) -> Value {
    http.get(format!("{url}/v1/tasks/{id}"))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap()
}

/// Polls task `id` until `done` holds for it (at most `limit`).
async fn wait_for(
    http: &reqwest::Client,
    url: &str,
    id: &str,
    limit: Duration,
    done: impl Fn(&Value) -> bool,
) -> Value {
    let started = Instant::now();
    loop {
        let t = task(http, url, id).await;
        if done(&t) {
            return t;
        }
        assert!(started.elapsed() < limit, "task {id} stuck at {t}");
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_cancelled_task_stops_using_cpu_within_100_ms() {
    let server = ServerProcess::start("cancel", &[]);
    cfplan::tls::install_crypto_provider(); // reqwest is built without a provider
    let http = reqwest::Client::new();
    let url = &server.url;
    let id = submit(&http, url, &slow_task()).await;
    // In the planning stage (0.7 onwards), which never looked at the cancel flag before.
    wait_for(&http, url, &id, Duration::from_secs(60), |t| {
        t["status"] == "running" && t["progress"].as_f64().unwrap_or(0.0) >= 0.7
    })
    .await;
    let busy = server.cpu_during(Duration::from_millis(500)).await;
    assert!(
        busy >= Duration::from_millis(50),
        "the slow task does not keep the server busy ({busy:?} of CPU in 0.5 s)"
    );
    let r = http
        .delete(format!("{url}/v1/tasks/{id}"))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    tokio::time::sleep(Duration::from_millis(100)).await;
    let after = server.cpu_during(Duration::from_secs(1)).await;
    assert!(
        after <= IDLE_CPU,
        "the server used {after:?} of CPU in the second after the cancel (busy before: {busy:?})"
    );
    assert_eq!(task(&http, url, &id).await["status"], "cancelled");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_task_over_its_time_budget_stops_using_cpu_within_100_ms() {
    let server = ServerProcess::start("budget", &["--task-budget", "2"]);
    cfplan::tls::install_crypto_provider(); // reqwest is built without a provider
    let http = reqwest::Client::new();
    let url = &server.url;
    let id = submit(&http, url, &slow_task()).await;
    let t = wait_for(&http, url, &id, Duration::from_secs(60), |t| {
        t["status"] != "queued" && t["status"] != "running"
    })
    .await;
    assert_eq!(t["status"], "failed", "{t}");
    assert_eq!(
        t["error"]["type"], "urn:cfplan:problem:time-budget-exceeded",
        "{t}"
    );
    tokio::time::sleep(Duration::from_millis(100)).await;
    let after = server.cpu_during(Duration::from_secs(1)).await;
    assert!(
        after <= IDLE_CPU,
        "the server used {after:?} of CPU in the second after the budget ran out"
    );
}
