//! `cfplan execute`: runs the executor against a server's task.

use std::path::{Path, PathBuf};

use cfplan::contact::ContactScene;
use cfplan::executor::client::FollowConfig;
use cfplan::executor::{
    Access, Checkpoint, Client, ClientError, ExecutorConfig, ModelOverrides, ResumeError, execute,
    execute_checkpointed, plots, resume,
};
use cfplan::model::{Polyhedron, PolyhedronData};
use cfplan::task::BUILTIN_MODELS;
use cfplan::tls::TrustedRoots;

/// Arguments of `cfplan execute`.
#[derive(Debug, clap::Args)]
pub struct ExecuteArgs {
    /// The server, e.g. http://127.0.0.1:8080, or https://host:8443 for a server started with
    /// --tls-cert/--tls-key (its certificate checked against the system's roots and --ca-cert).
    #[arg(long)]
    pub server: String,
    /// A PEM file of CA certificates trusted besides the system's roots, for an https server
    /// whose certificate a private CA signed (default: this process's `CFPLAN_CA_CERT`).
    #[arg(long, env = "CFPLAN_CA_CERT", value_name = "PEM")]
    pub ca_cert: Option<PathBuf>,
    /// The bearer token of a server started with `CFPLAN_TOKEN` (default: this process's
    /// `CFPLAN_TOKEN`).
    #[arg(long, env = "CFPLAN_TOKEN", hide_env_values = true)]
    pub token: Option<String>,
    /// The task id (a succeeded task). Not needed with --resume (the checkpoint names it).
    #[arg(long, required_unless_present = "resume")]
    pub task: Option<String>,
    /// Continue execution EXECUTION_ID after this executor's own crash, from the checkpoint
    /// in --out (required): the run goes on after the last telemetry record the server holds,
    /// with the simulated object restored at that record's measured pose. The checkpoint's
    /// settings (rate, real time, wrench limit, settle hold, models) are used.
    #[arg(
        long,
        value_name = "EXECUTION_ID",
        requires = "out",
        conflicts_with = "task"
    )]
    pub resume: Option<String>,
    /// Control rate (Hz).
    #[arg(long, default_value_t = 100.0)]
    pub rate: f64,
    /// Hold the rate in wall-clock time (otherwise as fast as possible).
    #[arg(long)]
    pub realtime: bool,
    /// Folder for the summary, telemetry and plots, and for the checkpoint (`checkpoint.json`,
    /// kept up to date while the run goes on) that --resume continues from.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override of the moving model simulated: a built-in name or a model file (.json, or a
    /// mesh in metres: .obj, .stl, .off). By
    /// default the task's own model, as the server serves it (GET /v1/tasks/{id}/models). An
    /// explicit-path task carries no models: then this defaults to cube_0.25 (with a note).
    #[arg(long)]
    pub moving: Option<String>,
    /// Override of the fixed model simulated (as --moving; for an explicit-path task it
    /// defaults to corner).
    #[arg(long)]
    pub fixed: Option<String>,
    /// Largest measured force (N) before the run is aborted.
    #[arg(long, default_value_t = 500.0)]
    pub wrench_limit: f64,
    /// Simulate the fixed model off its nominal pose: DX,DY,DZ (m), RX,RY,RZ (degrees, a
    /// rotation vector about the fixed model's frame origin), e.g. 0.010,-0.008,0.004,0,0,5.
    #[arg(long, allow_hyphen_values = true)]
    pub perturb_fixed: Option<cfplan::sim::FixedOffset>,
    /// Turn the feedback to the planner off: never replan (the open loop, for comparison).
    #[arg(long)]
    pub no_replan: bool,
}

/// A built-in model by name, or a model file: `.json`, or a mesh (`.obj`, `.stl` ASCII or
/// binary, `.off`; in metres), read by [`Polyhedron::load`].
pub fn load_model(name: &str) -> Result<Polyhedron, Box<dyn std::error::Error>> {
    if let Some((_, text)) = BUILTIN_MODELS.iter().find(|(n, _)| *n == name) {
        let data: PolyhedronData = serde_json::from_str(text)?;
        return Ok(Polyhedron::new(data)?);
    }
    if !Path::new(name).is_file() {
        let builtin: Vec<&str> = BUILTIN_MODELS.iter().map(|(n, _)| *n).collect();
        return Err(format!(
            "{name} is neither a built-in model ({}) nor a model file (.json, .obj, .stl, .off)",
            builtin.join(", ")
        )
        .into());
    }
    Ok(Polyhedron::load(name)?)
}

/// The models used for an explicit-path task, which carries none, when not given.
const FALLBACK_MODELS: (&str, &str) = ("cube_0.25", "corner");

/// The scene the executor simulates for `task`: the task's own models as the server serves
/// them, each replaced by `moving`/`fixed` when given (a built-in name or a model file,
/// renumbered like the planned model by geometry: [`OVERRIDE_MATCH_TOL`]). An
/// explicit-path task has no models on the server: the ones not given default to
/// [`FALLBACK_MODELS`], with a note on stderr.
pub fn task_scene(
    client: &Client,
    task: &str,
    moving: Option<&str>,
    fixed: Option<&str>,
) -> Result<ContactScene, Box<dyn std::error::Error>> {
    let (moving, fixed) = match client.task_models(task) {
        Ok((m, f)) => (
            override_like("moving", moving, m)?,
            override_like("fixed", fixed, f)?,
        ),
        Err(ClientError::NoModels { .. }) => {
            let m = moving.unwrap_or(FALLBACK_MODELS.0);
            let f = fixed.unwrap_or(FALLBACK_MODELS.1);
            if moving.is_none() || fixed.is_none() {
                eprintln!(
                    "note: task {task} is an explicit-path task and carries no models; simulating {m} in {f} (choose with --moving/--fixed)"
                );
            }
            (load_model(m)?, load_model(f)?)
        }
        Err(e) => return Err(e.into()),
    };
    Ok(ContactScene::new(moving, fixed)?)
}

/// How far (relative to the planned model's size) an override's vertex may be from the
/// planned model's to count as the same vertex: an `f32` export (STL) of the planned model is
/// within ~1e-7.
pub const OVERRIDE_MATCH_TOL: f64 = 1e-5;

/// The model simulated for `role`: the `planned` model, or the override `name` renumbered like
/// it by geometry ([`Polyhedron::relabelled_like`]), so that the CFs recognised on the
/// simulated model carry the plan's feature ids and face names (a mesh file numbers its
/// features in its own order and has no names). Features without a counterpart in the planned
/// model keep ids of their own, with a note on stderr.
fn override_like(
    role: &str,
    name: Option<&str>,
    planned: Polyhedron,
) -> Result<Polyhedron, Box<dyn std::error::Error>> {
    let Some(name) = name else {
        return Ok(planned);
    };
    let (model, m) = load_model(name)?.relabelled_like(&planned, OVERRIDE_MATCH_TOL)?;
    if !m.is_complete() {
        let (found, of) = m.matched();
        eprintln!(
            "note: --{role} {name}: {} of {} faces, {} of {} edges and {} of {} vertices are the planned model's (by geometry); the plan's contacts on the others will not be recognised",
            found[0], of[0], found[1], of[1], found[2], of[2]
        );
    }
    Ok(model)
}

/// Writes the summary (JSON), the telemetry (NDJSON) and the plots into `out`.
pub fn write_outputs(
    out: &Path,
    summary: &cfplan::executor::RunSummary,
    records: &[cfplan::executor::TelemetryRecord],
) -> Result<(), Box<dyn std::error::Error>> {
    write_outputs_document(out, &serde_json::to_value(summary)?, records)
}

/// [`write_outputs`] with the summary as a JSON document (e.g. with the telemetry's
/// delivery, [`cfplan::executor::summary_document`]).
pub fn write_outputs_document(
    out: &Path,
    summary: &serde_json::Value,
    records: &[cfplan::executor::TelemetryRecord],
) -> Result<(), Box<dyn std::error::Error>> {
    let written = |path: &Path, e: std::io::Error| format!("cannot write {}: {e}", path.display());
    std::fs::create_dir_all(out).map_err(|e| written(out, e))?;
    let path = out.join("summary.json");
    std::fs::write(&path, serde_json::to_string_pretty(summary)?).map_err(|e| written(&path, e))?;
    say!("wrote {} (the summary above, as JSON)", path.display())?;
    let mut text = String::new();
    for r in records {
        text.push_str(&serde_json::to_string(r)?);
        text.push('\n');
    }
    let path = out.join("telemetry.ndjson");
    std::fs::write(&path, text).map_err(|e| written(&path, e))?;
    say!(
        "wrote {} ({} telemetry records, one JSON object per line)",
        path.display(),
        records.len()
    )?;
    for p in plots::write_plots(out, records)? {
        say!("wrote {}", p.display())?;
    }
    Ok(())
}

/// Runs `cfplan execute`: a new execution of `--task`, or (`--resume`) the continuation of
/// one after this executor's crash.
pub fn run(args: ExecuteArgs) -> Result<(), Box<dyn std::error::Error>> {
    if let Some(out) = &args.out {
        super::output::check_out_dir(out)?;
    }
    let access = Access {
        token: args.token.clone().filter(|t| !t.is_empty()),
        roots: match &args.ca_cert {
            Some(path) => TrustedRoots::with_ca_file(path)?,
            None => TrustedRoots::system(),
        },
    };
    let client = Client::with_access(&args.server, access)?;
    let base = ExecutorConfig {
        rate_hz: args.rate,
        realtime: args.realtime,
        wrench_limit: args.wrench_limit,
        ..ExecutorConfig::default()
    }
    .with_fixed_offset(args.perturb_fixed.unwrap_or_default())
    .with_replanning(!args.no_replan);
    let (task, run) = match (&args.resume, &args.task) {
        (Some(execution), _) => {
            let out = args.out.as_deref().ok_or("--resume needs --out")?;
            let path = Checkpoint::path_in(out);
            let checkpoint = Checkpoint::read(&path)?;
            if checkpoint.execution != *execution {
                return Err(Box::new(ResumeError::OtherExecution {
                    path,
                    found: checkpoint.execution,
                    wanted: execution.clone(),
                }));
            }
            let scene = task_scene(
                &client,
                &checkpoint.task,
                checkpoint.settings.moving.as_deref(),
                checkpoint.settings.fixed.as_deref(),
            )?;
            eprintln!(
                "resuming execution {execution} of task {} from {}",
                checkpoint.task,
                path.display()
            );
            let run = resume(
                &client,
                &checkpoint,
                &path,
                &scene,
                &base,
                FollowConfig::default(),
            )?;
            (checkpoint.task, run)
        }
        (None, Some(task)) => {
            let scene = task_scene(&client, task, args.moving.as_deref(), args.fixed.as_deref())?;
            let run = match &args.out {
                Some(out) => {
                    std::fs::create_dir_all(out).map_err(|e| {
                        format!("cannot create the --out folder {}: {e}", out.display())
                    })?;
                    execute_checkpointed(
                        &client,
                        task,
                        &scene,
                        &base,
                        FollowConfig::default(),
                        &Checkpoint::path_in(out),
                        ModelOverrides {
                            moving: args.moving.clone(),
                            fixed: args.fixed.clone(),
                        },
                    )?
                }
                None => execute(&client, task, &scene, &base, FollowConfig::default())?,
            };
            (task.clone(), run)
        }
        (None, None) => return Err("give --task (or --resume)".into()),
    };
    say!("execution {} of task {task}", run.execution)?;
    super::output::text(&run.summary.table())?;
    let d = &run.delivery;
    say!(
        "telemetry: {} records sent, {} dropped (buffer of {} full), {} refused, {} unsent",
        d.sent,
        d.dropped,
        d.capacity,
        d.refused,
        d.unsent
    )?;
    if let Some(out) = &args.out {
        write_outputs_document(out, &run.summary_document(), &run.records)?;
    }
    match run.finish_error {
        Some(reason) => Err(Box::new(Unreported {
            execution: run.execution,
            reason,
        })),
        None => Ok(()),
    }
}

/// The run finished (its summary is printed and its files are written), but the server could
/// not be told: `cfplan execute` then exits with [`Unreported::EXIT_CODE`].
#[derive(Debug, thiserror::Error)]
#[error(
    "execution {execution} ran to its end, but the server could not be told ({reason}); the summary above and the --out files are the run's record"
)]
pub struct Unreported {
    /// The execution id.
    pub execution: String,
    /// Why the finish could not be delivered.
    pub reason: String,
}

impl Unreported {
    /// The exit code of a run that finished but could not be reported.
    pub const EXIT_CODE: u8 = 3;
}

#[cfg(test)]
mod tests {
    use super::load_model;

    /// `--moving/--fixed` take a mesh file as well as a built-in name; a name that is neither
    /// is refused with the built-in names listed.
    #[test]
    fn a_model_override_may_be_a_mesh_file() {
        let cube = load_model("cube_0.25").unwrap();
        let path = std::env::temp_dir().join(format!("cfplan-override-{}.stl", std::process::id()));
        std::fs::write(&path, cfplan::model::export::to_stl_binary(&cube)).unwrap();
        let mesh = load_model(path.to_str().unwrap());
        let _ = std::fs::remove_file(&path);
        let mesh = mesh.unwrap();
        let counts =
            |m: &cfplan::model::Polyhedron| (m.vertices().len(), m.edges().len(), m.faces().len());
        assert_eq!(counts(&mesh), counts(&cube));
        assert!((mesh.volume() - cube.volume()).abs() < 1e-12);
        let e = load_model("no_such_model.stl").unwrap_err().to_string();
        assert!(e.contains("cube_0.25") && e.contains(".stl"), "{e}");
    }
}
