//! The browser viewer (`GET /viewer`) in headless Chromium against a live server: a real
//! planned task and an execution of it. The page must draw the scene (its canvas is not
//! blank), list the summary's CFs in its timeline, draw the whole graph with the path on it,
//! plot the execution, and log no error. A screenshot is kept at
//! `target/viewer-screenshot.png`.
//!
//! Needs Node with `playwright-core` and Chromium, which `.ci/run` installs
//! (`CFPLAN_NODE_MODULES`, default `target/ci-node/node_modules`; `CFPLAN_CHROMIUM`, default
//! `chromium` on PATH). Without them the test fails and says what is missing: it never skips.

mod common;

use std::path::PathBuf;
use std::process::Command;
use std::time::Duration;

use cfplan::contact::ContactScene;
use cfplan::executor::client::FollowConfig;
use cfplan::executor::{Client, ExecutorConfig, execute};
use cfplan::server::{Server, ServerConfig};
use serde_json::Value;

const TASK: &str = include_str!("../fixtures/cube_corner.json");

fn node_modules() -> PathBuf {
    std::env::var_os("CFPLAN_NODE_MODULES")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/ci-node/node_modules")
        })
}

#[test]
fn the_viewer_shows_a_planned_task_and_its_execution_in_a_browser() {
    let modules = node_modules();
    assert!(
        modules.join("playwright-core").is_dir(),
        "playwright-core is not installed in {} (run .ci/run, or `npm install --prefix target/ci-node playwright-core`, or set CFPLAN_NODE_MODULES)",
        modules.display()
    );
    let dir = std::env::temp_dir().join(format!("cfplan-viewer-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let rt = tokio::runtime::Runtime::new().unwrap();
    let server = rt
        .block_on(Server::bind(ServerConfig {
            addr: "127.0.0.1:0".parse().unwrap(),
            db: common::database(&dir.join("cfplan.db")),
            ..ServerConfig::default()
        }))
        .unwrap();
    let url = server.url();
    let client = Client::new(&url).unwrap();
    let task = client.submit(TASK).unwrap();
    assert_eq!(
        client.wait_task(&task, Duration::from_secs(120)).unwrap(),
        "succeeded"
    );
    let view = client.task(&task).unwrap();
    let summary = view.summary.unwrap();
    let (moving, fixed) = client.task_models(&task).unwrap();
    let scene = ContactScene::new(moving, fixed).unwrap();
    let run = execute(
        &client,
        &task,
        &scene,
        &ExecutorConfig::default(),
        FollowConfig::default(),
    )
    .unwrap();
    let graph: Value = reqwest::blocking_get_json(&format!("{url}/v1/tasks/{task}/graph"));
    let path: Value = reqwest::blocking_get_json(&format!("{url}/v1/tasks/{task}/path"));

    let screenshot = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/viewer-screenshot.png");
    let page = format!("{url}/viewer?task={task}&execution={}", run.execution);
    let out = Command::new("node")
        .arg(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/viewer/check.cjs"))
        .arg(&page)
        .arg(&screenshot)
        .env("NODE_PATH", &modules)
        .output()
        .expect("node runs (install Node.js)");
    rt.block_on(server.shutdown()).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "the browser check failed (is Chromium installed? CFPLAN_CHROMIUM): {stderr}"
    );
    let found: Value = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stdout)));
    eprintln!("{found:#}");

    assert_eq!(found["errors"], serde_json::json!([]), "{found:#}");
    assert_eq!(found["error_panel"], Value::Null);
    assert_eq!(found["state"]["error"], Value::Null);
    // The scene is drawn: many colours (shading, two models, the path), and a good part of the
    // canvas differs from the background.
    let scene = &found["scene"];
    assert!(scene["colours"].as_u64().unwrap() >= 16, "{scene}");
    assert!(
        scene["differing_fraction"].as_f64().unwrap() > 0.05,
        "{scene}"
    );
    // The timeline lists the summary's CFs, in order, with their dims.
    let timeline = found["timeline"].as_array().unwrap();
    assert_eq!(timeline.len(), summary.contact_formations.len());
    for (item, cf) in timeline.iter().zip(&summary.contact_formations) {
        let text = item["text"].as_str().unwrap();
        assert_eq!(item["cf_index"].as_u64(), Some(cf.cf_index));
        assert!(text.contains(&format!("CF{}", cf.cf_index + 1)), "{text}");
        assert!(text.contains(&cf.label), "{text} lacks {}", cf.label);
        assert!(
            text.contains(&format!("W{}/T{}", cf.dim_wrench, cf.dim_twist)),
            "{text}"
        );
    }
    // The whole graph, with every CF of the path on it.
    let nodes = graph["nodes"].as_array().unwrap().len();
    assert_eq!(found["graph_nodes"].as_u64().unwrap() as usize, nodes);
    let distinct_path_cfs: std::collections::BTreeSet<_> = summary
        .contact_formations
        .iter()
        .map(|c| c.label.clone())
        .collect();
    assert_eq!(
        found["graph_path_nodes"].as_u64().unwrap() as usize,
        distinct_path_cfs.len()
    );
    // The execution: every telemetry record read, the wrench plot drawn.
    assert_eq!(
        found["state"]["execution"]["records"].as_u64().unwrap() as usize,
        run.records.len()
    );
    // Each plot read its values from the records' layout: the force of `wrench_in_w` and of
    // `desired_wrench` (3 + 3 per record), the planned CF's index on every record, the achieved
    // CF's where recognition ran.
    let execution = &found["state"]["execution"];
    assert_eq!(
        execution["wrench_values"].as_u64().unwrap() as usize,
        6 * run.records.len(),
        "{execution}"
    );
    assert_eq!(
        execution["planned_cf_values"].as_u64().unwrap() as usize,
        run.records.len(),
        "{execution}"
    );
    let recognised = run
        .records
        .iter()
        .filter(|r| r.achieved_cf.is_some())
        .count();
    assert!(recognised > 0);
    assert_eq!(
        execution["achieved_cf_values"].as_u64().unwrap() as usize,
        recognised,
        "{execution}"
    );
    // Every pose of the path read as a unit quaternion {x, y, z, w}.
    let poses = path["path"].as_array().unwrap().len();
    assert!(poses > 2);
    assert_eq!(
        found["state"]["path"]["poses"].as_u64().unwrap() as usize,
        poses
    );
    assert_eq!(
        found["state"]["path"]["unit_quaternions"].as_u64().unwrap() as usize,
        poses
    );
    let plot = &found["wrench_plot"];
    assert!(
        plot["differing_fraction"].as_f64().unwrap() > 0.01,
        "{plot}"
    );
    assert!(screenshot.is_file());
}

/// A small blocking GET for the test's own reads (the executor's client does the rest).
mod reqwest {
    pub fn blocking_get_json(url: &str) -> serde_json::Value {
        cfplan::tls::install_crypto_provider(); // reqwest is built without a provider
        let rt = tokio::runtime::Runtime::new().unwrap();
        rt.block_on(async {
            ::reqwest::get(url)
                .await
                .expect("GET")
                .json()
                .await
                .expect("JSON")
        })
    }
}
