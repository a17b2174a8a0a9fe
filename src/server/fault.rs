//! Fault injection for the tests, armed only by environment variables: a worker aborts the
//! whole process when it starts a task whose name is the value of `CFPLAN_FAULT_ABORT_TASK`,
//! as an allocation failure or a crash in the library would (tests/crash_loop.rs: a task that
//! kills the process is given up after its retries and the server comes up), and waits
//! `CFPLAN_FAULT_DELAY_MS` before each task (tests/scale_out.rs). With neither variable set,
//! which is how the server is meant to run, the hooks do nothing (one `getenv` per task).
//!
//! The hooks are compiled into every build, not behind a cargo feature: a feature turned on
//! only for the tests (through a dev-dependency of the package on itself) made `cargo test`
//! build the library and the binary with another feature set than `cargo build`, so the
//! README's second command recompiled cfplan (issue 17 item 7). Do not set these variables
//! on a production server.

/// The environment variable naming the task (by its `name`) whose worker aborts.
pub const ABORT_TASK_VAR: &str = "CFPLAN_FAULT_ABORT_TASK";

/// Aborts the process when the posted task `spec` is named by [`ABORT_TASK_VAR`].
pub fn abort_if_asked(spec: &str) {
    let Some(target) = std::env::var_os(ABORT_TASK_VAR) else {
        return;
    };
    let name = serde_json::from_str::<serde_json::Value>(spec)
        .ok()
        .and_then(|v| v.get("name").and_then(|n| n.as_str()).map(str::to_owned));
    if name.is_some_and(|n| *target == *n) {
        tracing::error!(task = ?target, "fault injection: aborting the process");
        std::process::abort();
    }
}

/// The environment variable holding a delay (milliseconds) every worker waits before it runs
/// a task: makes a run of tasks last long enough for a test to kill a replica half-way.
pub const DELAY_MS_VAR: &str = "CFPLAN_FAULT_DELAY_MS";

/// Waits [`DELAY_MS_VAR`] milliseconds, when set.
pub async fn delay_if_asked() {
    let ms = std::env::var(DELAY_MS_VAR)
        .ok()
        .and_then(|v| v.parse::<u64>().ok());
    if let Some(ms) = ms {
        tokio::time::sleep(std::time::Duration::from_millis(ms)).await;
    }
}
