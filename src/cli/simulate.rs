//! `cfplan simulate TASK.json`: plans, streams and executes any task in process, the way the
//! demo does for its embedded task. It starts a server on 127.0.0.1:0 with a database in a
//! temporary folder, submits the task over HTTP, follows its setpoint stream with the executor
//! against the simulated Kuka 361 and contact, prints the summary and writes the summary,
//! telemetry and plots into `--out`. The temporary folder is removed on every exit path,
//! including a closed stdout.
//!
//! Models: a task's `{"file": "peg.stl", "units": "mm"}` model references are read relative to
//! the task file and uploaded to the in-process server (`POST /v1/models?units=…`, so they are
//! imported exactly as an upload is), then named by the stored model's id. `--moving` /
//! `--fixed` replace the model the executor simulates, as in `cfplan execute` (a built-in name
//! or a model file: .json, .obj, .stl, .off); an explicit-path task, which carries no models,
//! is simulated with them (by default the cube in the corner).

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use cfplan::api::{TaskStatus, TaskView};
use cfplan::executor::client::FollowConfig;
use cfplan::executor::{Client, ExecutorConfig, execute};
use cfplan::server::{Server, ServerConfig};
use cfplan::sim::FixedOffset;

use super::execute::{task_scene, write_outputs};
use super::output::check_out_dir;
use super::progress::StageProgress;

/// Arguments of `cfplan simulate`.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// The task (JSON: a planning task such as fixtures/cube_corner.json, or an explicit path).
    pub task: PathBuf,
    /// Setpoint and control rate (Hz); replaces the task's `generator.rate_hz`. Default: the
    /// task's own rate.
    #[arg(long)]
    pub rate: Option<f64>,
    /// Hold the control rate in wall-clock time (otherwise as fast as possible).
    #[arg(long)]
    pub realtime: bool,
    /// Folder for the summary (summary.json), telemetry (telemetry.ndjson) and SVG plots.
    #[arg(long, default_value = "cfplan-out")]
    pub out: PathBuf,
    /// Largest measured force (N) before the run is aborted.
    #[arg(long, default_value_t = 500.0)]
    pub wrench_limit: f64,
    /// Simulate the fixed model off its nominal pose: DX,DY,DZ (m), RX,RY,RZ (degrees, a
    /// rotation vector about the fixed model's frame origin), e.g. 0.003,-0.002,0.001,0,0,1.
    #[arg(long, allow_hyphen_values = true)]
    pub perturb_fixed: Option<FixedOffset>,
    /// Turn the feedback to the planner off: never replan (the open loop, for comparison).
    #[arg(long)]
    pub no_replan: bool,
    /// Override of the moving model simulated: a built-in name or a model file (.json, .obj,
    /// .stl, .off; metres), as `cfplan execute --moving`.
    #[arg(long)]
    pub moving: Option<String>,
    /// Override of the fixed model simulated (as --moving; an explicit-path task's default is
    /// `corner`).
    #[arg(long)]
    pub fixed: Option<String>,
}

/// How [`simulate`] runs a task.
#[derive(Debug, Clone)]
pub struct SimulateOptions {
    /// Control rate override (Hz); `None` follows the task's setpoint rate.
    pub rate: Option<f64>,
    /// Wall-clock pacing.
    pub realtime: bool,
    /// Output folder.
    pub out: PathBuf,
    /// Force limit (N).
    pub wrench_limit: f64,
    /// Where the simulated fixed model is, relative to its nominal pose.
    pub perturb_fixed: FixedOffset,
    /// Whether the executor replans (off: `--no-replan`).
    pub replan: bool,
    /// The folder `{"file": …}` model references are read from (the task file's); `None`
    /// refuses them (an embedded task).
    pub model_dir: Option<PathBuf>,
    /// The simulated moving model instead of the task's (`--moving`).
    pub moving: Option<String>,
    /// The simulated fixed model instead of the task's (`--fixed`).
    pub fixed: Option<String>,
}

/// How long planning may take before `simulate` gives up waiting.
const PLAN_WAIT: Duration = Duration::from_secs(600);

pub fn run(args: SimulateArgs) -> Result<(), Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(&args.task)
        .map_err(|e| format!("cannot read {}: {e}", args.task.display()))?;
    let text = match args.rate {
        Some(rate) => with_rate(&text, rate)
            .map_err(|e| format!("{}: cannot set the rate: {e}", args.task.display()))?,
        None => text,
    };
    simulate(
        &text,
        &args.task.display().to_string(),
        &SimulateOptions {
            rate: args.rate,
            realtime: args.realtime,
            out: args.out,
            wrench_limit: args.wrench_limit,
            perturb_fixed: args.perturb_fixed.unwrap_or_default(),
            replan: !args.no_replan,
            model_dir: Some(
                args.task
                    .parent()
                    .map_or_else(|| PathBuf::from("."), Path::to_path_buf),
            ),
            moving: args.moving,
            fixed: args.fixed,
        },
    )
}

/// The task JSON with each `{"file": …, "units": …}` model of `models` uploaded to the server
/// at `url` (`POST /v1/models?units=…`, the format from the file's extension) and replaced by
/// the stored model's id. Files are relative to `dir`; without `dir` a file reference is an
/// error. A task without file references is returned as it is.
async fn upload_file_models(
    url: &str,
    task_json: &str,
    dir: Option<&Path>,
) -> Result<String, Box<dyn std::error::Error>> {
    use cfplan::model::import::ModelFormat;
    use cfplan::task::ModelFile;
    let mut task: serde_json::Value = match serde_json::from_str(task_json) {
        Ok(v) => v,
        // Not JSON: the server says what is wrong with it.
        Err(_) => return Ok(task_json.to_owned()),
    };
    let mut changed = false;
    for side in ["moving", "fixed"] {
        let Some(slot) = task.pointer_mut(&format!("/models/{side}")) else {
            continue;
        };
        if slot.get("file").is_none() {
            continue;
        }
        let file: ModelFile = serde_json::from_value(slot.clone())
            .map_err(|e| format!("models.{side}: not a model file reference ({e})"))?;
        let dir = dir.ok_or_else(|| {
            format!("models.{side}: a file reference needs a task file to be relative to")
        })?;
        let path = dir.join(&file.file);
        let format = path
            .extension()
            .and_then(|e| e.to_str())
            .and_then(ModelFormat::from_extension)
            .ok_or_else(|| {
                format!(
                    "models.{side}: {} is not a model file (.json, .obj, .stl, .off)",
                    path.display()
                )
            })?;
        let bytes =
            std::fs::read(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        let media_type = ModelFormat::ALL
            .iter()
            .find(|(f, _, _)| *f == format)
            .map_or("application/octet-stream", |(_, _, types)| types[0]);
        let r = reqwest::Client::new()
            .post(format!("{url}/v1/models?units={}", file.units))
            .header(reqwest::header::CONTENT_TYPE, media_type)
            .body(bytes)
            .send()
            .await?;
        let status = r.status();
        let body: serde_json::Value = r.json().await?;
        let Some(id) = body.get("id").and_then(|id| id.as_str()) else {
            let why = body.get("detail").and_then(|d| d.as_str()).unwrap_or("");
            return Err(format!("{} was refused ({status}): {why}", path.display()).into());
        };
        *slot = serde_json::Value::String(id.to_owned());
        changed = true;
    }
    Ok(if changed {
        serde_json::to_string(&task)?
    } else {
        task_json.to_owned()
    })
}

/// The task JSON with `generator.rate_hz` set to `rate` (the server's limits still apply).
fn with_rate(task_json: &str, rate: f64) -> Result<String, Box<dyn std::error::Error>> {
    let mut v: serde_json::Value = serde_json::from_str(task_json)?;
    let obj = v.as_object_mut().ok_or("the task is not a JSON object")?;
    let generator = obj
        .entry("generator")
        .or_insert_with(|| serde_json::json!({}));
    let generator = generator
        .as_object_mut()
        .ok_or("the task's `generator` is not an object")?;
    generator.insert("rate_hz".into(), serde_json::json!(rate));
    Ok(serde_json::to_string(&v)?)
}

/// A folder in the system's temporary directory, removed with its contents on drop.
struct TempFolder(PathBuf);

impl TempFolder {
    fn new(prefix: &str) -> std::io::Result<Self> {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.subsec_nanos())
            .unwrap_or_default();
        let dir = std::env::temp_dir().join(format!("{prefix}-{}-{nanos}", std::process::id()));
        std::fs::create_dir_all(&dir)?;
        Ok(Self(dir))
    }
}

impl Drop for TempFolder {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Plans, streams and executes `task_json` (named `label` in messages) in process.
pub fn simulate(
    task_json: &str,
    label: &str,
    options: &SimulateOptions,
) -> Result<(), Box<dyn std::error::Error>> {
    let started = Instant::now();
    check_out_dir(&options.out)?;
    let tmp = TempFolder::new("cfplan-simulate")?;
    let db = tmp.0.join("cfplan.db");
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()?;
    let server = rt.block_on(Server::bind(ServerConfig {
        addr: ([127, 0, 0, 1], 0).into(),
        db: db.clone(),
        ..ServerConfig::default()
    }))?;
    let url = server.url();
    let result = rt
        .block_on(upload_file_models(
            &url,
            task_json,
            options.model_dir.as_deref(),
        ))
        .and_then(|task_json| run_on(&url, &task_json, label, options, started));
    rt.block_on(server.shutdown())?;
    drop(tmp);
    result?;
    say!("finished in {:.1} s", started.elapsed().as_secs_f64())?;
    Ok(())
}

fn run_on(
    url: &str,
    task_json: &str,
    label: &str,
    options: &SimulateOptions,
    started: Instant,
) -> Result<(), Box<dyn std::error::Error>> {
    say!("cfplan: {label} on an in-process server at {url}")?;
    let client = Client::new(url)?;
    let task = client.submit(task_json)?;
    let view = wait_planned(&client, &task)?;
    if view.status != TaskStatus::Succeeded {
        let why = view
            .error
            .as_ref()
            .and_then(|p| p.get("detail").and_then(|d| d.as_str()).map(str::to_owned))
            .or_else(|| view.error.as_ref().map(|p| p.to_string()))
            .unwrap_or_else(|| "no reason given".into());
        return Err(format!("task {task} {}: {why}", view.status.as_str()).into());
    }
    say!(
        "task {task} planned in {:.1} s",
        started.elapsed().as_secs_f64()
    )?;
    // The executor simulates the models the server planned with, unless --moving/--fixed
    // replace them.
    let scene = task_scene(
        &client,
        &task,
        options.moving.as_deref(),
        options.fixed.as_deref(),
    )?;
    // The task's rate, from the view already read (the executor reads the planned CFs).
    let rate = match (options.rate, &view.summary) {
        (Some(r), _) => r,
        (None, Some(s)) => s.rate_hz,
        (None, None) => client.planned(&task, &scene)?.1,
    };
    let config = ExecutorConfig {
        rate_hz: rate,
        realtime: options.realtime,
        wrench_limit: options.wrench_limit,
        ..ExecutorConfig::default()
    }
    .with_fixed_offset(options.perturb_fixed)
    .with_replanning(options.replan);
    let run = execute(&client, &task, &scene, &config, FollowConfig::default())?;
    say!("execution {}:", run.execution)?;
    super::output::text(&run.summary.table())?;
    write_outputs(&options.out, &run.summary, &run.records)?;
    if let Some(e) = &run.finish_error {
        return Err(format!("the run could not be reported to the server: {e}").into());
    }
    if !run.summary.all_reached {
        say!("note: not every planned CF was reached (see the table above)")?;
    }
    Ok(())
}

/// Polls the task until it ends (or [`PLAN_WAIT`] passes), showing its progress.
fn wait_planned(client: &Client, task: &str) -> Result<TaskView, Box<dyn std::error::Error>> {
    let waited = Instant::now();
    let mut progress = StageProgress::new();
    loop {
        let view = client.task(task)?;
        if view.status.is_terminal() {
            return Ok(view);
        }
        if waited.elapsed() > PLAN_WAIT {
            return Err(format!(
                "task {task} still {} after {PLAN_WAIT:?}",
                view.status.as_str()
            )
            .into());
        }
        progress.update(view.status.as_str(), view.progress);
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rate_replaces_the_tasks_generator_rate() {
        let t = with_rate(r#"{"generator": {"rate_hz": 100.0}, "x": 1}"#, 1000.0).unwrap();
        let v: serde_json::Value = serde_json::from_str(&t).unwrap();
        assert_eq!(v["generator"]["rate_hz"], 1000.0);
        assert_eq!(v["x"], 1);
        let t = with_rate(r#"{"path": []}"#, 250.0).unwrap();
        let v: serde_json::Value = serde_json::from_str(&t).unwrap();
        assert_eq!(v["generator"]["rate_hz"], 250.0);
        assert!(with_rate("[]", 1.0).is_err());
    }
}
