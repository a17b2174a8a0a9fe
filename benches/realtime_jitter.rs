//! The executor in `--realtime` at 1 kHz (issue 7): the tick period's median and p99 jitter.
//!
//! Not a criterion benchmark: criterion reports the time an operation takes, and here the
//! figure is the *distribution of the tick period* of the real control loop
//! ([`run_loop`] with `realtime: true`): how late each tick starts against its 1 ms schedule.
//! The loop runs the whole executor tick (controller, simulated arm, mount, contact, sensor,
//! throttled CF recognition, telemetry record) on the cube-corner demonstration generated at
//! 1 kHz, for `CFPLAN_JITTER_TICKS` ticks (default 5000). The step time itself is benchmarked
//! by criterion in `sim_step` and `sim_contact`.
//!
//! Run it with `cargo bench --bench realtime_jitter`.

use std::sync::mpsc;
use std::time::Instant;

use cfplan::contact::ContactScene;
use cfplan::executor::{ExecutorConfig, StreamEvent, run_loop};
use cfplan::model::{Polyhedron, PolyhedronData};
use cfplan::task::{BUILTIN_MODELS, TaskSpec};

const DEMO: &str = include_str!("../fixtures/cube_corner_demonstration.json");

fn model(name: &str) -> Polyhedron {
    let text = BUILTIN_MODELS.iter().find(|(n, _)| *n == name).unwrap().1;
    Polyhedron::new(serde_json::from_str::<PolyhedronData>(text).unwrap()).unwrap()
}

/// The `q`-quantile of sorted `v` (nearest rank).
fn quantile(v: &[f64], q: f64) -> f64 {
    v[((v.len() - 1) as f64 * q).round() as usize]
}

fn main() {
    // `cargo bench` passes `--bench`; `cargo test --benches` passes nothing: run only for the former.
    if !std::env::args().any(|a| a == "--bench") {
        return;
    }
    let ticks: usize = std::env::var("CFPLAN_JITTER_TICKS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(5000);
    let rate = 1000.0;
    let mut spec: serde_json::Value = serde_json::from_str(DEMO).unwrap();
    spec["generator"]["rate_hz"] = rate.into();
    let task = TaskSpec::from_json(&spec.to_string())
        .unwrap()
        .generate()
        .unwrap();
    let scene = ContactScene::new(model("cube_0.25"), model("corner")).unwrap();
    let (tx, rx) = mpsc::sync_channel(ticks + 2);
    for sp in task.setpoints().take(ticks) {
        tx.send(StreamEvent::Setpoint(Box::new(sp))).unwrap();
    }
    tx.send(StreamEvent::End).unwrap();
    let config = ExecutorConfig {
        rate_hz: rate,
        realtime: true,
        ..ExecutorConfig::default()
    };
    let mut stamps = Vec::with_capacity(ticks + 1);
    let summary = run_loop(&rx, &scene, &[], &config, &mut |_| {
        stamps.push(Instant::now())
    })
    .expect("the demonstration runs");
    let period = 1.0 / rate;
    let mut periods: Vec<f64> = stamps
        .windows(2)
        .map(|w| (w[1] - w[0]).as_secs_f64())
        .collect();
    let mut jitter: Vec<f64> = periods.iter().map(|p| (p - period).abs()).collect();
    periods.sort_by(f64::total_cmp);
    jitter.sort_by(f64::total_cmp);
    println!(
        "realtime 1 kHz: {} ticks in {:.3} s wall ({:.3} s simulated)",
        summary.ticks, summary.wall_time, summary.sim_time
    );
    println!(
        "tick period: median {:.1} µs, p1 {:.1} µs, p99 {:.1} µs, max {:.1} µs",
        quantile(&periods, 0.5) * 1e6,
        quantile(&periods, 0.01) * 1e6,
        quantile(&periods, 0.99) * 1e6,
        periods.last().unwrap() * 1e6
    );
    println!(
        "jitter |period − 1 ms|: median {:.1} µs, p99 {:.1} µs, max {:.1} µs",
        quantile(&jitter, 0.5) * 1e6,
        quantile(&jitter, 0.99) * 1e6,
        jitter.last().unwrap() * 1e6
    );
}
