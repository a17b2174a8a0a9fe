//! The executor: watchdog on a stalling stream and the stream timeout (on a simulated clock),
//! the wrench limit, resume after a dropped connection, the closed loop of the controller and
//! the simulated plant, and an end-to-end run of the demonstration fixture against the real
//! server.

mod common;

use std::cell::Cell;
use std::collections::VecDeque;
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::{Duration, Instant};

use cfplan::contact::{ContactScene, ElementaryContact};
use cfplan::control::{ControllerGains, HybridController, compliance};
use cfplan::executor::client::FollowConfig;
use cfplan::executor::{
    Clock, EventSource, ExecError, ExecutorConfig, PlannedCf, StreamEvent, execute, run_loop,
    run_loop_with,
};
use cfplan::model::{Polyhedron, PolyhedronData};
use cfplan::se3::{Frame, Pose, Twist, Wrench};
use cfplan::server::{Server, ServerConfig};
use cfplan::sim::{SimConfig, SimWorld};
use cfplan::task::{BUILTIN_MODELS, TaskSpec};
use cfplan::task_generator::{Setpoint, Subspaces};
use nalgebra::{Point3, Translation3, UnitQuaternion, Vector3};

const DEMO: &str = include_str!("../fixtures/cube_corner_demonstration.json");

fn model(name: &str) -> Polyhedron {
    let text = BUILTIN_MODELS.iter().find(|(n, _)| *n == name).unwrap().1;
    Polyhedron::new(serde_json::from_str::<PolyhedronData>(text).unwrap()).unwrap()
}

fn scene() -> ContactScene {
    ContactScene::new(model("cube_0.25"), model("corner")).unwrap()
}

fn setpoints() -> Vec<Setpoint> {
    TaskSpec::from_json(DEMO)
        .unwrap()
        .generate()
        .unwrap()
        .setpoints()
        .collect()
}

/// A simulated wall clock: it moves only when the loop waits.
struct ManualClock(Cell<Instant>);

impl ManualClock {
    fn new() -> Self {
        Self(Cell::new(Instant::now()))
    }
}

impl Clock for ManualClock {
    fn now(&self) -> Instant {
        self.0.get()
    }

    fn sleep_until(&self, deadline: Instant) {
        if deadline > self.0.get() {
            self.0.set(deadline);
        }
    }
}

/// A scripted stream: each event becomes available at its offset from `start` on the clock;
/// waiting for a later one advances the clock to the wait's end.
struct Scripted {
    start: Instant,
    events: VecDeque<(Duration, StreamEvent)>,
}

impl Scripted {
    fn new(clock: &ManualClock, events: impl IntoIterator<Item = (Duration, StreamEvent)>) -> Self {
        Self {
            start: clock.now(),
            events: events.into_iter().collect(),
        }
    }
}

impl EventSource for Scripted {
    fn next_event(
        &mut self,
        until: Instant,
        clock: &dyn Clock,
    ) -> Result<StreamEvent, RecvTimeoutError> {
        match self.events.front() {
            Some((at, _)) if self.start + *at <= until => {
                clock.sleep_until(self.start + *at);
                Ok(self.events.pop_front().unwrap().1)
            }
            Some(_) => {
                clock.sleep_until(until);
                Err(RecvTimeoutError::Timeout)
            }
            None => Err(RecvTimeoutError::Disconnected),
        }
    }
}

fn event(sp: &Setpoint) -> StreamEvent {
    StreamEvent::Setpoint(Box::new(*sp))
}

/// The first 50 setpoints at once, the next 70 after a 150 ms stall, then the end; run on the
/// simulated clock.
fn stalled_run() -> (
    cfplan::executor::RunSummary,
    Vec<cfplan::executor::TelemetryRecord>,
) {
    let sps = setpoints();
    let stall = Duration::from_millis(150);
    let clock = ManualClock::new();
    let mut source = Scripted::new(
        &clock,
        sps[..50]
            .iter()
            .map(|sp| (Duration::ZERO, event(sp)))
            .chain(sps[50..120].iter().map(|sp| (stall, event(sp))))
            .chain([(stall, StreamEvent::End)]),
    );
    let mut records = Vec::new();
    let config = ExecutorConfig {
        fast_wait: Duration::from_millis(10),
        ..ExecutorConfig::default()
    };
    let s = run_loop_with(&mut source, &clock, &scene(), &[], &config, &mut |r| {
        records.push(r)
    })
    .unwrap();
    (s, records)
}

#[test]
fn watchdog_stops_the_arm_when_the_stream_stalls() {
    let (s, records) = stalled_run();
    assert!(s.stopped_ticks >= 5, "stopped ticks {}", s.stopped_ticks);
    // The first two late ticks reuse the last setpoint; from the third on the command is zero.
    let first_stop = records.iter().position(|r| r.stopped).unwrap();
    assert!(
        records[first_stop]
            .command
            .to_vector()
            .iter()
            .all(|c| *c == 0.0)
    );
    let late: Vec<_> = records
        .iter()
        .filter(|r| r.seq == records[first_stop].seq)
        .collect();
    assert!(late.len() >= 3 + 2, "{}", late.len());
    assert!(!late[1].stopped && !late[2].stopped && late[3].stopped);
    assert!(!records.last().unwrap().stopped);
}

/// On the simulated clock a stall is a number of waits, not a race with a thread: in 150 ms of
/// 10 ms waits, 14 time out (the 15th ends as the setpoints arrive) and are late ticks, of
/// which the watchdog lets 2 through.
#[test]
fn a_stall_on_the_simulated_clock_gives_the_same_ticks_every_time() {
    let (a, ra) = stalled_run();
    let (b, rb) = stalled_run();
    assert_eq!(ra, rb);
    assert_eq!(a.stopped_ticks, b.stopped_ticks);
    assert_eq!(a.stopped_ticks, 14 - 2);
}

/// A connected stream that stops sending aborts the run after `stream_timeout` (30 s of wall
/// clock by default; simulated here, so the test takes no time).
#[test]
fn a_stream_that_stops_sending_aborts_after_the_stream_timeout() {
    let sps = setpoints();
    let clock = ManualClock::new();
    let mut source = Scripted::new(
        &clock,
        sps[..20]
            .iter()
            .map(|sp| (Duration::ZERO, event(sp)))
            .chain([(Duration::from_secs(3600), StreamEvent::End)]),
    );
    let config = ExecutorConfig::default();
    let start = clock.now();
    let err = run_loop_with(&mut source, &clock, &scene(), &[], &config, &mut |_| {}).unwrap_err();
    assert!(
        matches!(&err, ExecError::Stream(m) if m.contains("no setpoint after 19")),
        "{err}"
    );
    let waited = clock.now() - start;
    assert!(
        waited > config.stream_timeout && waited < config.stream_timeout + Duration::from_secs(1),
        "{waited:?}"
    );
}

/// In real time the loop keeps the tick schedule: on the simulated clock the run's wall time is
/// its ticks times the period, exactly.
#[test]
fn realtime_mode_sleeps_to_each_tick_deadline() {
    let sps = setpoints();
    let clock = ManualClock::new();
    let mut source = Scripted::new(
        &clock,
        sps[..100]
            .iter()
            .map(|sp| (Duration::ZERO, event(sp)))
            .chain([(Duration::ZERO, StreamEvent::End)]),
    );
    let config = ExecutorConfig {
        realtime: true,
        ..ExecutorConfig::default()
    };
    let s = run_loop_with(&mut source, &clock, &scene(), &[], &config, &mut |_| {}).unwrap();
    assert!(s.ticks >= 99, "{}", s.ticks);
    assert!(
        (s.wall_time - s.ticks as f64 / config.rate_hz).abs() < 1e-9,
        "{} s for {} ticks",
        s.wall_time,
        s.ticks
    );
}

#[test]
fn wrench_limit_aborts_the_run() {
    let sps = setpoints();
    let (tx, rx) = mpsc::sync_channel(8192);
    for sp in sps.iter().take(300) {
        tx.send(StreamEvent::Setpoint(Box::new(*sp))).unwrap();
    }
    tx.send(StreamEvent::End).unwrap();
    let config = ExecutorConfig {
        wrench_limit: 5.0,
        ..ExecutorConfig::default()
    };
    let err = run_loop(&rx, &scene(), &[], &config, &mut |_| {}).unwrap_err();
    assert!(matches!(err, ExecError::WrenchLimit { .. }), "{err}");
    assert!(err.to_string().contains("wrench limit"), "{err}");
}

/// A server that serves the first `cut` setpoints and then drops the connection; the resumed
/// request (`?from=cut`) gets the rest.
#[test]
fn stream_resumes_after_a_dropped_connection() {
    use axum::extract::Query;
    use axum::response::IntoResponse;
    use std::collections::HashMap;
    use std::sync::{Arc, Mutex};

    let sps = setpoints();
    let total = sps.len() as u64;
    let lines: Arc<Vec<String>> = Arc::new(
        sps.iter()
            .map(|s| serde_json::to_string(s).unwrap() + "\n")
            .collect(),
    );
    let froms = Arc::new(Mutex::new(Vec::<u64>::new()));
    let cut = 200usize;
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(1)
        .enable_all()
        .build()
        .unwrap();
    let (l2, f2) = (lines.clone(), froms.clone());
    let app = axum::Router::new().route(
        "/v1/tasks/{id}/setpoints",
        axum::routing::get(move |Query(q): Query<HashMap<String, u64>>| {
            let lines = l2.clone();
            let froms = f2.clone();
            async move {
                let from = q.get("from").copied().unwrap_or(0) as usize;
                let first = {
                    let mut f = froms.lock().unwrap();
                    f.push(from as u64);
                    f.len() == 1
                };
                // The first connection drops after `cut` lines; later ones serve the rest.
                let end = if first { cut } else { lines.len() };
                let chunks: Vec<Result<bytes::Bytes, std::io::Error>> = lines[from..end]
                    .iter()
                    .map(|l| Ok(bytes::Bytes::from(l.clone())))
                    .chain(
                        std::iter::once(Err(std::io::Error::other("dropped")))
                            .filter(|_| end < lines.len()),
                    )
                    .collect();
                let mut r = axum::body::Body::from_stream(futures_util::stream::iter(chunks))
                    .into_response();
                r.headers_mut().insert("x-setpoint-count", total.into());
                r
            }
        }),
    );
    let listener = rt
        .block_on(tokio::net::TcpListener::bind("127.0.0.1:0"))
        .unwrap();
    let addr = listener.local_addr().unwrap();
    rt.spawn(async move { axum::serve(listener, app).await });

    let (rx, h) = cfplan::executor::client::follow(
        &format!("http://{addr}"),
        "t1",
        None,
        FollowConfig {
            reconnect_delay: Duration::from_millis(20),
            ..FollowConfig::default()
        },
    );
    let mut records = Vec::new();
    let s = run_loop(&rx, &scene(), &[], &ExecutorConfig::default(), &mut |r| {
        records.push(r)
    })
    .unwrap();
    h.join().unwrap();
    let froms = froms.lock().unwrap().clone();
    // One reconnect, resuming at the first setpoint not received (the client may not have
    // read every line sent before the drop).
    assert_eq!(froms.len(), 2, "{froms:?}");
    assert_eq!(froms[0], 0);
    assert!(froms[1] > 0 && froms[1] <= cut as u64, "{froms:?}");
    // Every setpoint was used once, in order.
    let mut seqs: Vec<u64> = records.iter().map(|r| r.seq).collect();
    seqs.dedup();
    assert_eq!(seqs, (1..total).collect::<Vec<_>>());
    assert!(s.ticks >= total - 1);
    rt.shutdown_background();
}

#[test]
fn demonstration_fixture_end_to_end_against_the_server() {
    let dir = std::env::temp_dir().join(format!("cfplan-exec-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .unwrap();
    let server = rt
        .block_on(Server::bind(ServerConfig {
            addr: ([127, 0, 0, 1], 0).into(),
            db: common::database(&dir.join("t.db")),
            // Every change the executor makes (submit, execution, telemetry, finish) must
            // carry the token.
            token: Some("s3cret".into()),
            ..ServerConfig::default()
        }))
        .unwrap();
    let url = server.url();
    let client = cfplan::executor::Client::with_token(&url, Some("s3cret".into())).unwrap();
    let task = client.submit(DEMO).unwrap();
    let anonymous = cfplan::executor::Client::new(&url).unwrap();
    assert!(matches!(
        anonymous.create_execution(&task),
        Err(cfplan::executor::ClientError::Status { status: 401, .. })
    ));
    assert_eq!(
        client.wait_task(&task, Duration::from_secs(30)).unwrap(),
        "succeeded"
    );
    let scene = scene();
    let run = execute(
        &client,
        &task,
        &scene,
        &ExecutorConfig::default(),
        FollowConfig::default(),
    )
    .unwrap();
    assert_eq!(run.finish_error, None);
    let (execution, summary, records) = (run.execution, run.summary, run.records);
    // PC counts of the planned CFs: 3, 2, 1, 1 (edge-face), 1.
    let planned: Vec<PlannedCf> = client.planned(&task, &scene).unwrap().0;
    assert_eq!(
        planned.iter().map(|p| p.pc_count).collect::<Vec<_>>(),
        vec![3, 2, 1, 1, 1]
    );
    eprintln!("{}", summary.table());
    eprintln!("achieved: {:?}", summary.achieved_sequence);
    assert!(summary.cfs.iter().all(|c| c.reached), "{}", summary.table());
    // The stream states its guards and settle conditions; held setpoints (if the stream's
    // timing did not suffice) feed no twist forward.
    assert!(records.iter().any(|r| r.guarded) || summary.guarded_ticks == 0);
    assert!(
        records
            .iter()
            .filter(|r| r.guarded)
            .all(|r| r.desired_twist.to_vector() == cfplan::se3::Vector6::zeros())
    );
    assert!(
        summary.max_penetration < 2e-3,
        "penetration {}",
        summary.max_penetration
    );
    // The server stored the run.
    let stored = client.telemetry(&execution).unwrap();
    assert_eq!(stored.len(), records.len());
    rt.block_on(server.shutdown()).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
}

/// Plans `task_json` once (without the server, the robot centred on the path as the client
/// does) and runs its stream at each control rate in `rates` (Hz), with no
/// holds but those the stream states.
fn plan_and_execute_at(task_json: &str, rates: &[f64]) -> Vec<cfplan::executor::RunSummary> {
    let stream = common::planned_run::PlannedStream::of(task_json);
    rates
        .iter()
        .map(|&rate| {
            let s = stream.run(&stream.config(rate)).unwrap();
            eprintln!("{rate} Hz:\n{}", s.table());
            // Every planned CF has ticks of its own.
            assert_eq!(s.cfs.len(), stream.planned.len());
            s
        })
        .collect()
}

/// The acceptance figures of a cube-corner run: every planned CF reached in the planned order,
/// the wrench in W tracked after settling, the contact force bounded, no penetration.
fn assert_tracked(s: &cfplan::executor::RunSummary) {
    assert!(s.all_reached, "{}", s.table());
    assert!(
        s.sequence_as_planned,
        "{:?}\n{}",
        s.achieved_sequence,
        s.table()
    );
    for c in &s.cfs {
        assert!(
            c.rms_force_error_w_settled < 2.5,
            "CF{}: settled force error {} N\n{}",
            c.cf_index + 1,
            c.rms_force_error_w_settled,
            s.table()
        );
    }
    assert!(s.max_force < 200.0, "max force {} N", s.max_force);
    assert!(
        s.max_penetration < 1e-3,
        "penetration {}",
        s.max_penetration
    );
}

/// The whole Table 1 task (nine CFs, a slide and several tilts) planned, generated and executed.
/// This failed when the simulated robot was placed for the start pose only (the motion
/// stretched its elbow into the singularity and the force ran away) and when held setpoints
/// kept their feed-forward twist.
#[test]
fn table1_task_executes_through_every_cf_with_the_wrench_tracked() {
    let rates = [100.0, 1000.0];
    let runs = plan_and_execute_at(include_str!("../fixtures/cube_corner_table1.json"), &rates);
    for (s, rate) in runs.iter().zip(rates) {
        assert_eq!(s.cfs.len(), 9);
        assert_tracked(s);
        common::acceptance::assert_accepted(s, &format!("{rate} Hz"));
    }
}

/// The demo's task (§7.2: CF1 → CF4 → CF7 → CF9 with planner-chosen CFs between), at 100 Hz
/// and at 1 kHz.
#[test]
fn cube_corner_task_executes_as_planned() {
    let rates = [100.0, 1000.0];
    let runs = plan_and_execute_at(include_str!("../fixtures/cube_corner.json"), &rates);
    for (s, rate) in runs.iter().zip(rates) {
        assert_tracked(s);
        common::acceptance::assert_accepted(s, &format!("{rate} Hz"));
    }
}

/// The control rate is independent of the stream's: the 100 Hz demonstration run at 1 kHz (and
/// at 250 Hz) takes the same simulated time and achieves the same CF sequence as at 100 Hz.
/// (When setpoints were taken one per tick, 1 kHz played the task ten times too fast; when the
/// stream clock could not pass a setpoint before its successor was taken, it stalled for ever.)
#[test]
fn control_rate_differs_from_the_stream_rate() {
    let sps = setpoints();
    let run = |rate: f64| {
        let (tx, rx) = mpsc::sync_channel(sps.len() + 1);
        for sp in &sps {
            tx.send(StreamEvent::Setpoint(Box::new(*sp))).unwrap();
        }
        tx.send(StreamEvent::End).unwrap();
        let config = ExecutorConfig {
            rate_hz: rate,
            stream_timeout: Duration::from_secs(5),
            ..ExecutorConfig::default()
        };
        run_loop(&rx, &scene(), &[], &config, &mut |_| {}).unwrap()
    };
    let base = run(100.0);
    for rate in [250.0, 1000.0] {
        let s = run(rate);
        assert!(
            (s.sim_time - base.sim_time).abs() < 0.05 * base.sim_time,
            "{rate} Hz: {} s simulated, {} s at 100 Hz",
            s.sim_time,
            base.sim_time
        );
        assert!(s.ticks as f64 > 0.9 * base.ticks as f64 * rate / 100.0);
        assert_eq!(s.achieved_sequence, base.achieved_sequence, "{rate} Hz");
    }
}

fn fixture_model(name: &str) -> Polyhedron {
    Polyhedron::load(format!(
        "{}/fixtures/models/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn at(x: f64, y: f64, z: f64) -> Pose {
    Pose::from_parts(Translation3::new(x, y, z), UnitQuaternion::identity())
}

/// DESIGN.md §12: the cube pressed onto a floor through the mount converges to the desired
/// normal force with the paper's controller and does not run away from the floor.
#[test]
fn closed_loop_hybrid_control_presses_the_cube_with_the_desired_force() {
    closed_loop(1e-3);
    closed_loop(1e-2);
}

fn closed_loop(dt: f64) {
    let mut w = SimWorld::with_object_at(
        &fixture_model("cube_0.25"),
        &fixture_model("table"),
        at(0.0, 0.0, 0.1255),
        &SimConfig::default(),
    )
    .unwrap();
    // The controller's K_c is the simulated mount's.
    let mut ctrl =
        HybridController::new(ControllerGains::default(), w.mount().stiffness()).unwrap();
    let l = compliance(w.mount().stiffness()).cholesky().unwrap().l();
    let centre = Point3::new(0.0, 0.0, 0.125);
    let contacts: Vec<ElementaryContact> = [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)]
        .iter()
        .map(|&(sx, sy)| {
            ElementaryContact::new(Point3::new(0.125 * sx, 0.125 * sy, 0.0), Vector3::z()).unwrap()
        })
        .collect();
    let subspaces = Subspaces::from_contacts(&contacts, centre, &l, 1e-6);
    assert_eq!(subspaces.dim_wrench, 3);
    let desired = 30.0;
    let setpoint = Setpoint {
        seq: 0,
        time: 0.0,
        segment: 0,
        cf_index: 0,
        pose: at(0.0, 0.0, 0.125),
        twist: Twist::zero(Frame::Environment, centre),
        wrench: Wrench::new(
            Vector3::z() * desired,
            Vector3::zeros(),
            Frame::Environment,
            centre,
        ),
        subspaces,
        guard: None,
        settle: None,
        blend: None,
    };
    let mut out = w
        .step(&Twist::zero(Frame::Environment, centre), dt)
        .unwrap();
    let mut worst: f64 = 0.0;
    let mut min_late = f64::INFINITY;
    let ticks = (4.0 / dt).round() as usize;
    let mut first_contact = None;
    for k in 0..ticks {
        let c = ctrl
            .step(&setpoint, &out.measured_pose, &out.measured_wrench)
            .unwrap();
        out = w.step(&c.twist, dt).unwrap();
        worst = worst.max(out.penetration);
        if first_contact.is_none() && out.contact_count > 0 {
            first_contact = Some(out.time);
        }
        if k >= ticks * 3 / 4 {
            min_late = min_late.min(out.measured_wrench.force.z);
        }
    }
    let f = out.measured_wrench.force;
    eprintln!(
        "closed loop dt={dt}: contact at {:?} s, f={f:?}, min over last s {min_late}, penetration {worst:e}",
        first_contact
    );
    assert!((f.z - desired).abs() < 0.3, "{f:?}");
    assert!(f.xy().norm() < 0.1, "{f:?}");
    assert!(min_late > desired - 1.0, "force dropped to {min_late}");
    assert!(worst < 1e-9);
    let p = out.measured_pose.translation.vector;
    assert!(p.xy().norm() < 1e-4 && (p.z - 0.125).abs() < 1e-8, "{p:?}");
}

#[test]
fn a_request_made_while_the_server_is_down_is_retried_until_it_is_back() {
    // A free port, with no server on it yet.
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let dir = std::env::temp_dir().join(format!("cfplan-exec-retry-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let db = common::database(&dir.join("t.db"));
    // The server comes up 0.5 s after the request was first sent, and stays until `done`.
    let (done, stop) = mpsc::channel::<()>();
    let server = std::thread::spawn(move || {
        std::thread::sleep(Duration::from_millis(500));
        let rt = tokio::runtime::Builder::new_multi_thread()
            .worker_threads(1)
            .enable_all()
            .build()
            .unwrap();
        let s = rt
            .block_on(Server::bind(ServerConfig {
                addr: ([127, 0, 0, 1], port).into(),
                db,
                ..ServerConfig::default()
            }))
            .unwrap();
        let _ = stop.recv_timeout(Duration::from_secs(30));
        rt.block_on(s.shutdown()).unwrap();
    });
    let client = cfplan::executor::Client::new(&format!("http://127.0.0.1:{port}")).unwrap();
    // The answer comes from the server (404: no such execution), not from the refused
    // connection.
    match client.telemetry("no-such-execution") {
        Err(cfplan::executor::ClientError::Status { status: 404, .. }) => {}
        other => panic!("expected the server's 404 after retries, got {other:?}"),
    }
    done.send(()).unwrap();
    server.join().unwrap();
    let _ = std::fs::remove_dir_all(&dir);
}
