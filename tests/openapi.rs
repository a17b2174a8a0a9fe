//! The committed OpenAPI document matches the code, and a client generated from it works.

mod common;

use std::path::PathBuf;
use std::process::Command;

use common::{FIXTURE, TempDir, TestServer, config};

fn committed_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("openapi/openapi.json")
}

/// Fails when `openapi/openapi.json` is not what the code generates. Regenerate it with
/// `cargo run --release -- openapi > openapi/openapi.json`, or run this test with
/// `CFPLAN_UPDATE_OPENAPI=1`.
#[test]
fn committed_openapi_matches_the_code() {
    let generated = cfplan::server::openapi::spec_json();
    let path = committed_path();
    if std::env::var_os("CFPLAN_UPDATE_OPENAPI").is_some() {
        std::fs::write(&path, &generated).unwrap();
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "openapi/openapi.json differs from the API the code serves. Regenerate it with\n\
         \n    cargo run --release -- openapi > openapi/openapi.json\n\n\
         (or CFPLAN_UPDATE_OPENAPI=1 cargo test --release --test openapi) and commit it."
    );
    let spec: serde_json::Value = serde_json::from_str(&generated).unwrap();
    assert_eq!(spec["openapi"], "3.1.0");
    assert!(spec["info"]["license"]["name"].is_string());
    // Every response has a description, every error is a problem.
    for (path, item) in spec["paths"].as_object().unwrap() {
        for (method, op) in item.as_object().unwrap() {
            for (code, resp) in op["responses"].as_object().unwrap() {
                assert!(resp["description"].is_string(), "{method} {path} {code}");
                if code.starts_with('4') || code.starts_with('5') {
                    assert!(
                        resp["content"]["application/problem+json"].is_object(),
                        "{method} {path} {code} is not documented as problem+json"
                    );
                }
            }
        }
    }
}

const CLIENT_SCRIPT: &str = r#"
import json, sys, time
sys.path.insert(0, sys.argv[1])
from cfplan_client import Client
from cfplan_client.api.tasks import create_task, get_task
from cfplan_client.api.setpoints import get_setpoints
from cfplan_client.models import TaskBody, TaskStatus

client = Client(base_url=sys.argv[2], raise_on_unexpected_status=True)
with open(sys.argv[3]) as f:
    body = TaskBody.from_dict(json.load(f))
created = create_task.sync_detailed(client=client, body=body)
assert created.status_code == 202, created
task_id = created.parsed.id
for _ in range(500):
    task = get_task.sync(task_id, client=client)
    if task.status in (TaskStatus.SUCCEEDED, TaskStatus.FAILED, TaskStatus.CANCELLED):
        break
    time.sleep(0.01)
assert task.status == TaskStatus.SUCCEEDED, task
dims = [cf.dim_wrench for cf in task.summary.contact_formations]
assert dims == [6, 5, 3, 2, 3], dims
count = task.summary.setpoint_count
seen = 0
while seen < count:
    page = get_setpoints.sync(task_id, client=client, offset=seen, limit=500)
    assert page.total == count
    assert page.items[0].seq == seen
    seen += len(page.items)
assert seen == count
print("python client ok:", task_id, count, "setpoints")
"#;

/// How to run openapi-python-client here: its script, or the module through `python3 -m`
/// (a pip install whose script folder is not on `PATH`); `None` when neither runs.
fn client_generator() -> Option<Command> {
    let runs = |mut c: Command| {
        c.arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
    };
    if runs(Command::new("openapi-python-client")) {
        return Some(Command::new("openapi-python-client"));
    }
    let module = || {
        let mut c = Command::new("python3");
        c.args(["-m", "openapi_python_client"]);
        c
    };
    runs(module()).then(module)
}

/// Generates a Python client with openapi-python-client and uses it against the live server:
/// POST the fixture task, poll it, read all setpoints page by page. Fails (never skips) when
/// the generator is missing, saying how to install it; `.ci/run` installs it.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_generated_python_client_drives_the_server() {
    let Some(mut generator) = client_generator() else {
        panic!(
            "openapi-python-client is not installed, and this test needs it. Install it with\n\n    \
             python3 -m pip install openapi-python-client httpx attrs python-dateutil\n\n\
             (what .ci/run does), then run the tests again."
        );
    };
    let dir = TempDir::new();
    let out = dir.path().join("pkg").join("cfplan_client");
    std::fs::create_dir_all(out.parent().unwrap()).unwrap();
    let generated = generator
        .arg("generate")
        .arg("--path")
        .arg(committed_path())
        .arg("--output-path")
        .arg(&out)
        .args(["--meta", "none", "--overwrite"])
        .output()
        .expect("run openapi-python-client");
    assert!(
        generated.status.success(),
        "openapi-python-client failed:\n{}\n{}",
        String::from_utf8_lossy(&generated.stdout),
        String::from_utf8_lossy(&generated.stderr)
    );
    let fixture = dir.path().join("task.json");
    std::fs::write(&fixture, FIXTURE).unwrap();
    let script = dir.path().join("drive.py");
    std::fs::write(&script, CLIENT_SCRIPT).unwrap();

    let s = TestServer::start(config(dir.db())).await;
    let url = s.url.clone();
    let pkg = dir.path().join("pkg");
    let run = tokio::task::spawn_blocking(move || {
        Command::new("python3")
            .arg(&script)
            .arg(&pkg)
            .arg(&url)
            .arg(&fixture)
            .output()
            .expect("run python3")
    })
    .await
    .unwrap();
    s.stop().await;
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "the generated client failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(stdout.contains("python client ok"), "{stdout}");
}
