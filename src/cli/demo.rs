//! `cfplan demo`: the built-in example end to end, runnable on a fresh machine with no
//! arguments. Starts an in-process server on 127.0.0.1:0 with a temporary database, submits
//! the embedded cube-corner planning task (fixtures/cube_corner.json), waits for it, runs the
//! executor against it in-process, prints a Table 1-like summary and writes SVG plots like the
//! paper's Figs 10–12 into the output folder.

use std::path::Path;
use std::time::{Duration, Instant};

use cfplan::contact::ContactScene;
use cfplan::executor::client::FollowConfig;
use cfplan::executor::{Client, ExecutorConfig, execute};
use cfplan::server::{Server, ServerConfig};
use cfplan::sim::FixedOffset;

use super::execute::write_outputs;

/// The embedded default task.
const DEMO_TASK: &str = include_str!("../../fixtures/cube_corner.json");

/// Runs the demo, simulating the fixed model moved by `perturb_fixed` (`--perturb-fixed`).
pub fn run(out: &Path, perturb_fixed: FixedOffset) -> Result<(), Box<dyn std::error::Error>> {
    let started = Instant::now();
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()?;
    let db = std::env::temp_dir().join(format!("cfplan-demo-{}.db", std::process::id()));
    let _ = std::fs::remove_file(&db);
    let server = rt.block_on(Server::bind(ServerConfig {
        addr: ([127, 0, 0, 1], 0).into(),
        db: db.clone(),
        ..ServerConfig::default()
    }))?;
    let url = server.url();
    println!("cfplan demo: server on {url} (database {})", db.display());

    let result = (|| -> Result<(), Box<dyn std::error::Error>> {
        let client = Client::new(&url)?;
        let task = client.submit(DEMO_TASK)?;
        let status = client.wait_task(&task, Duration::from_secs(60))?;
        if status != "succeeded" {
            return Err(format!("task {task} {status}").into());
        }
        println!(
            "task {task} planned in {:.1} s",
            started.elapsed().as_secs_f64()
        );
        // The executor simulates the models the server planned with.
        let (moving, fixed) = client.task_models(&task)?;
        let scene = ContactScene::new(moving, fixed)?;
        let run = execute(
            &client,
            &task,
            &scene,
            &ExecutorConfig::default().with_fixed_offset(perturb_fixed),
            FollowConfig::default(),
        )?;
        println!("execution {}:", run.execution);
        print!("{}", run.summary.table());
        write_outputs(out, &run.summary, &run.records)?;
        if let Some(e) = &run.finish_error {
            return Err(format!("the run could not be reported to the server: {e}").into());
        }
        let summary = run.summary;
        if !summary.all_reached {
            println!("note: not every planned CF was reached (see the table above)");
        }
        Ok(())
    })();
    rt.block_on(server.shutdown())?;
    let _ = std::fs::remove_file(&db);
    println!("demo finished in {:.1} s", started.elapsed().as_secs_f64());
    result
}
