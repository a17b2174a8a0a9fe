//! The executor survives outages, against the real `cfplan` binary on 127.0.0.1:
//! - the server is killed (`kill -9`) and restarted in the middle of a run: the telemetry of
//!   the outage is buffered and sent when the server is back, and the server ends up with
//!   every record of the run, once, in tick order;
//! - the executor itself is killed (`kill -9`) in the middle of a run: `cfplan execute
//!   --resume` continues the execution from its checkpoint, and the execution succeeds with
//!   one continuous telemetry sequence.

mod common;

use std::net::TcpListener;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use cfplan::api::{ExecutionStatus, TaskStatus};
use cfplan::contact::ContactScene;
use cfplan::executor::client::FollowConfig;
use cfplan::executor::{Client, ExecutorConfig, TelemetryRecord, execute_created};
use cfplan::model::Polyhedron;
use cfplan::task::BUILTIN_MODELS;

const FIXTURE: &str = include_str!("../fixtures/cube_corner_demonstration.json");

/// A fresh temporary folder, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(name: &str) -> Self {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.subsec_nanos())
            .unwrap_or(0);
        let dir = std::env::temp_dir().join(format!(
            "cfplan-outage-{name}-{}-{nanos}",
            std::process::id()
        ));
        std::fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A `cfplan` process, killed (SIGKILL) on drop.
struct Proc(Child);

impl Drop for Proc {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// A port that was free a moment ago (the server is restarted on the same one).
fn free_port() -> u16 {
    TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

/// `cfplan serve` on `port` with the database in `dir`; returns once `/healthz` answers.
fn serve(dir: &Path, port: u16) -> Proc {
    let child = Command::new(env!("CARGO_BIN_EXE_cfplan"))
        .args(["serve", "--addr", &format!("127.0.0.1:{port}")])
        .args(common::serve_db_args(&dir.join("cfplan.db")))
        .env("RUST_LOG", "warn")
        .env_remove("CFPLAN_TOKEN")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("cfplan serve starts");
    let p = Proc(child);
    let started = Instant::now();
    while std::net::TcpStream::connect(("127.0.0.1", port)).is_err() {
        assert!(
            started.elapsed() < Duration::from_secs(30),
            "the server does not listen"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    p
}

fn model(name: &str) -> Polyhedron {
    let text = BUILTIN_MODELS.iter().find(|(n, _)| *n == name).unwrap().1;
    Polyhedron::new(serde_json::from_str(text).unwrap()).unwrap()
}

/// A succeeded demonstration task on the server at `url`.
fn succeeded_task(client: &Client) -> String {
    let task = client.submit(FIXTURE).unwrap();
    assert_eq!(
        client.wait_task(&task, Duration::from_secs(60)).unwrap(),
        TaskStatus::Succeeded
    );
    task
}

/// Waits until the server holds at least `n` telemetry records of `execution`.
fn wait_for_records(client: &Client, execution: &str, n: usize, what: &str) {
    let started = Instant::now();
    loop {
        if client.telemetry(execution).map(|r| r.len()).unwrap_or(0) >= n {
            return;
        }
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "{what}: fewer than {n} records after 60 s"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// The ticks of `records`.
fn ticks(records: &[TelemetryRecord]) -> Vec<u64> {
    records.iter().map(|r| r.tick).collect()
}

#[test]
fn telemetry_sent_during_a_server_restart_reaches_the_server() {
    let dir = TempDir::new("restart");
    let port = free_port();
    let url = format!("http://127.0.0.1:{port}");
    let mut server = serve(&dir.0, port);
    let client = Client::new(&url).unwrap();
    let task = succeeded_task(&client);
    let scene = ContactScene::new(model("cube_0.25"), model("corner")).unwrap();

    // The executor runs in real time, so the outage falls in the middle of its run.
    let execution = client.create_execution(&task).unwrap();
    let run = {
        let (url, task, execution) = (url.clone(), task.clone(), execution.clone());
        std::thread::spawn(move || {
            let client = Client::new(&url).unwrap();
            let config = ExecutorConfig {
                realtime: true,
                ..ExecutorConfig::default()
            };
            // Few setpoints ahead, so that the outage cuts the stream too.
            let follow = FollowConfig {
                buffer: 8,
                ..FollowConfig::default()
            };
            execute_created(&client, &task, &execution, &scene, &config, follow)
        })
    };
    // Some telemetry has arrived: kill the server, keep it down for 4 s (longer than the
    // retries of one request, ~3 s, so a batch that was only retried would be lost), restart
    // it.
    wait_for_records(&client, &execution, 200, "before the outage");
    drop(server);
    std::thread::sleep(Duration::from_secs(4));
    server = serve(&dir.0, port);

    let executed = run.join().unwrap().expect("the run survives the outage");
    assert_eq!(executed.execution, execution);
    assert!(
        executed.finish_error.is_none(),
        "{:?}",
        executed.finish_error
    );
    // The outage happened during the run, and the uplink held the records of the outage
    // (4 s at 100 Hz) until the server was back. (Whether the stream itself was cut depends
    // on how much of it the sockets' buffers held when the server died.)
    let d = executed.delivery;
    assert!(d.failed_attempts >= 1, "{d:?}");
    assert!(d.peak_buffered >= 300, "{d:?}");
    assert!(d.complete(), "{d:?}");
    assert_eq!(d.sent, executed.records.len() as u64);

    // The server holds every record of the run, once, in order, as the executor made it.
    let stored = client.telemetry(&execution).unwrap();
    assert_eq!(
        ticks(&stored),
        (0..executed.records.len() as u64).collect::<Vec<_>>()
    );
    // The same records (the pose goes through its quaternion form, so compare the rest).
    let key = |r: &TelemetryRecord| (r.tick, r.seq, r.t, r.setpoint_t, r.wrench, r.connected);
    let differ = stored
        .iter()
        .zip(&executed.records)
        .find(|(a, b)| key(a) != key(b));
    assert!(
        differ.is_none(),
        "{:?}",
        differ.map(|(a, b)| (key(a), key(b)))
    );
    assert_eq!(
        client.execution(&execution).unwrap().status,
        ExecutionStatus::Succeeded
    );
    // The summary the server stores says what became of the telemetry.
    let summary = client.execution(&execution).unwrap().summary.unwrap();
    assert_eq!(summary["telemetry"]["sent"], d.sent);
    assert_eq!(summary["telemetry"]["dropped"], 0);
    drop(server);
}

#[test]
fn a_killed_executor_resumes_its_execution_with_one_continuous_telemetry() {
    let dir = TempDir::new("resume");
    let port = free_port();
    let url = format!("http://127.0.0.1:{port}");
    let _server = serve(&dir.0, port);
    let client = Client::new(&url).unwrap();
    let task = succeeded_task(&client);
    let out = dir.0.join("out");
    let cfplan = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_cfplan"))
            .args(["execute", "--server", &url, "--out"])
            .arg(&out)
            .args(args)
            .env("RUST_LOG", "warn")
            .env_remove("CFPLAN_TOKEN")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("cfplan execute starts")
    };

    // A real-time run, killed (SIGKILL) once the server holds some of its telemetry.
    let mut first = Proc(cfplan(&["--task", &task, "--realtime"]));
    let checkpoint = cfplan::executor::checkpoint::Checkpoint::path_in(&out);
    let started = Instant::now();
    let execution = loop {
        if let Ok(c) = cfplan::executor::Checkpoint::read(&checkpoint)
            && c.last_acknowledged.is_some()
        {
            break c.execution;
        }
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "no checkpoint with an acknowledged record"
        );
        std::thread::sleep(Duration::from_millis(20));
    };
    wait_for_records(&client, &execution, 500, "before the crash");
    first.0.kill().unwrap();
    first.0.wait().unwrap();
    let before = client.telemetry(&execution).unwrap();
    assert_eq!(
        client.execution(&execution).unwrap().status,
        ExecutionStatus::Running
    );

    // The resumed executor takes the rest of the run from the checkpoint.
    let status = Proc(cfplan(&["--resume", &execution])).0.wait().unwrap();
    assert!(status.success(), "the resumed run failed: {status}");
    let view = client.execution(&execution).unwrap();
    assert_eq!(view.status, ExecutionStatus::Succeeded, "{:?}", view.error);

    // One continuous telemetry sequence: every tick once, simulated time increasing by one
    // period, the setpoints in order, and the records of before the crash kept as they were.
    let all = client.telemetry(&execution).unwrap();
    assert_eq!(ticks(&all), (0..all.len() as u64).collect::<Vec<_>>());
    assert!(
        all.len() > before.len() + 100,
        "{} {}",
        all.len(),
        before.len()
    );
    for w in all.windows(2) {
        assert!(
            (w[1].t - w[0].t - 0.01).abs() < 1e-6,
            "simulated time jumps at tick {}: {} → {}",
            w[1].tick,
            w[0].t,
            w[1].t
        );
        assert!(
            w[1].seq >= w[0].seq,
            "setpoints go back at tick {}",
            w[1].tick
        );
    }
    for (a, b) in before.iter().zip(&all) {
        assert_eq!((a.tick, a.seq, a.t), (b.tick, b.seq, b.t));
    }
    // The run reached the end of the stream, and its summary covers the whole run.
    let summary = view.summary.unwrap();
    assert_eq!(summary["ticks"], all.len() as u64);
    assert_eq!(summary["telemetry"]["dropped"], 0);
    // The local record is the whole run too.
    let local = std::fs::read_to_string(out.join("telemetry.ndjson")).unwrap();
    assert_eq!(local.lines().count(), all.len());

    // A finished execution is not resumed again.
    let again = Proc(cfplan(&["--resume", &execution])).0.wait().unwrap();
    assert!(!again.success());
}

/// Issue 15 and a crash: an execution that was replanned and then lost its executor resumes
/// on the **replanned** task. A run of the paper task is replanned once, at once (the wrench
/// trigger at 5 % of the limit); a second execution of the same task is then given the
/// checkpoint that run would have left had it crashed right after switching: its last
/// acknowledged record on the new plan, and the replanned task. `resume` follows the new
/// task's stream from that record's setpoint (every record after it is on the new plan's
/// CFs), and the execution reaches the goal and succeeds.
#[test]
fn an_execution_resumed_after_a_replan_goes_on_with_the_replanned_task() {
    use cfplan::executor::checkpoint::{CHECKPOINT_VERSION, Checkpoint, RunSettings};
    use cfplan::executor::{ReplanPolicy, execute, resume, workspace_centre};

    let dir = TempDir::new("replan-resume");
    let port = free_port();
    let url = format!("http://127.0.0.1:{port}");
    let _server = serve(&dir.0, port);
    let client = Client::new(&url).unwrap();
    let task = client
        .submit(include_str!("../fixtures/cube_corner.json"))
        .unwrap();
    assert_eq!(
        client.wait_task(&task, Duration::from_secs(120)).unwrap(),
        TaskStatus::Succeeded
    );
    let scene = ContactScene::new(model("cube_0.25"), model("corner")).unwrap();
    let mut config = ExecutorConfig::default();
    config.sim.workspace_centre = workspace_centre(&client.path_poses(&task).unwrap());
    let planned_first = client.planned(&task, &scene).unwrap().0.len();

    // The run replanned once.
    let replanning = ExecutorConfig {
        replan: ReplanPolicy {
            wrench_fraction: 0.05,
            max_replans: 1,
            ..ReplanPolicy::default()
        },
        ..config.clone()
    };
    let first = execute(&client, &task, &scene, &replanning, FollowConfig::default()).unwrap();
    let [replan] = first.summary.replans.as_slice() else {
        panic!("one replan expected: {:?}", first.summary.replans)
    };
    let replanned = replan.task_id.clone().expect("the replan was answered");
    let switch = first
        .records
        .iter()
        .find(|r| r.planned_index() >= planned_first)
        .expect("a record on the new plan")
        .clone();

    // Its crash right after the switch, as a checkpoint of a fresh execution.
    let execution = client.create_execution(&task).unwrap();
    let mut last = switch.clone();
    last.tick = 0;
    let checkpoint = Checkpoint {
        version: CHECKPOINT_VERSION,
        execution: execution.clone(),
        task: task.clone(),
        server: url.clone(),
        settings: RunSettings::of(&config, None, None),
        last_acknowledged: Some(last),
        replanned: vec![replanned.clone()],
    };
    let path = Checkpoint::path_in(&dir.0);
    checkpoint.write(&path).unwrap();
    // Without replanning of its own: what it follows is what the checkpoint says.
    let base = config.clone().with_replanning(false);
    let resumed = resume(
        &client,
        &checkpoint,
        &path,
        &scene,
        &base,
        FollowConfig::default(),
    )
    .unwrap();
    let after: Vec<&TelemetryRecord> = resumed.records.iter().filter(|r| r.tick > 0).collect();
    assert!(
        after.len() > 100,
        "{} records after the resume",
        after.len()
    );
    assert!(
        after.iter().all(|r| r.planned_index() >= planned_first),
        "a record after the resume is on the first plan"
    );
    assert!(
        after[0].seq >= switch.seq,
        "{} < {}",
        after[0].seq,
        switch.seq
    );
    assert!(resumed.summary.goal_reached, "{}", resumed.summary.table());
    let view = client.execution(&execution).unwrap();
    assert_eq!(view.status, ExecutionStatus::Succeeded, "{:?}", view.error);
    // The checkpoint still names the replanned task.
    assert_eq!(Checkpoint::read(&path).unwrap().replanned, vec![replanned]);
}
