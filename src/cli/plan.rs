//! `cfplan plan TASK.json`: runs the pipeline a task needs (graph → plan → task generator for
//! a planning task, the task generator alone for an explicit path) and prints a summary: the
//! Table 1-like table, or with `--json` one JSON object for scripts.
//!
//! It takes the one road ([`TaskSpec::plan`] → [`TaskSpec::build_generator`]) the server's
//! workers take, so `--setpoints` writes exactly the server's stream.

use std::path::Path;

use cfplan::cancel::CancelToken;
use cfplan::task::{PathDocument, Planned, TaskSpec};
use cfplan::task_generator::CompliantTask;
use serde_json::json;

use super::progress::StageProgress;
use super::summary;

pub fn run(
    task_path: &Path,
    setpoints: Option<&Path>,
    as_json: bool,
) -> Result<(), Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(task_path)
        .map_err(|e| format!("cannot read {}: {e}", task_path.display()))?;
    // `{"file": …}` models are read relative to the task file.
    let spec =
        TaskSpec::from_json(&text)?.with_model_dir(task_path.parent().unwrap_or(Path::new("")));
    let cancel = CancelToken::default();
    let planned = {
        let mut progress = StageProgress::new();
        spec.plan(&|_| None, &cancel, &mut progress.callback())?
    };
    let document = planned.document();
    let ctg = spec.build_generator(document, &cancel)?;
    let written = match setpoints {
        Some(out) => Some(
            summary::write_ndjson(&ctg, out)
                .map_err(|e| format!("cannot write the setpoints to {}: {e}", out.display()))?,
        ),
        None => None,
    };
    if as_json {
        let mut v = json_summary(&planned, document, &ctg);
        if let (Some(out), Some(n)) = (setpoints, written) {
            v["setpoints_file"] = json!({ "path": out.display().to_string(), "count": n });
        }
        say!("{}", serde_json::to_string_pretty(&v)?)?;
        return Ok(());
    }
    if let Planned::Planning(p) = &planned {
        say!(
            "contact state graph: {} nodes, {} arcs{}; path: {} poses through {} CFs",
            p.graph.node_count(),
            p.graph.arc_count(),
            if p.graph.is_partial() {
                " (partial)"
            } else {
                ""
            },
            p.path.poses.len(),
            p.path.sequence.len()
        )?;
        for b in &p.path.bounds {
            say!(
                "  robustness bound CF{} → CF{}: {:.4} m, {:.3}°",
                b.from + 1,
                b.to + 1,
                b.translation,
                b.rotation.to_degrees()
            )?;
        }
    }
    super::output::text(&summary::table_with_labels(&document.labels(), &ctg))?;
    if let (Some(out), Some(n)) = (setpoints, written) {
        say!("wrote {n} setpoints to {}", out.display())?;
    }
    Ok(())
}

/// The machine-readable form of what the table shows.
fn json_summary(
    planned: &Planned,
    document: &PathDocument,
    ctg: &CompliantTask,
) -> serde_json::Value {
    let labels = document.labels();
    let n = ctg.norms();
    let cfs: Vec<_> = ctg
        .cf_spans()
        .iter()
        .map(|span| {
            json!({
                "cf_index": span.cf_index,
                "label": labels.get(span.cf_index),
                "dim_wrench": span.dim_wrench,
                "dim_twist": 6 - span.dim_wrench,
                "segments": span.segment_count,
                "start_time_s": span.start_time,
                "duration_s": span.duration,
                "rest_s": span.rest_s,
                "expected_settle_s": span.settle.map(|x| x.expected_s),
                "settle_max_wait_s": span.settle.map(|x| x.max_wait_s),
                "guard": span.guard.map(|g| json!({
                    "max_wait_s": g.max_wait_s,
                    "approach_speed_m_s": g.approach_speed,
                    "gap_m": g.gap,
                })),
            })
        })
        .collect();
    let mut v = json!({
        "kind": match planned {
            Planned::Planning(_) => "planning",
            Planned::Explicit(_) => "explicit-path",
        },
        "contact_formations": cfs,
        "setpoints": {
            "count": ctg.setpoint_count(),
            "rate_hz": ctg.config().rate_hz,
            "duration_s": ctg.duration(),
        },
        "norms": {
            "twist_length_m": n.twist_length,
            "wrench_length_m": n.wrench_length,
            "kinetic_energy_j": n.kinetic_energy,
            "potential_energy_j": n.potential_energy,
            "pure_translation_speed_m_s": n.pure_translation_speed(),
            "pure_rotation_speed_rad_s": n.pure_rotation_speed(),
        },
    });
    if let Planned::Planning(p) = planned {
        v["graph"] = json!({
            "nodes": p.graph.node_count(),
            "arcs": p.graph.arc_count(),
            "partial": p.graph.is_partial(),
        });
        v["path"] = json!({
            "poses": p.path.poses.len(),
            "contact_formations": p.path.sequence.len(),
            "robustness_bounds": p.path.bounds.iter().map(|b| json!({
                "from_cf_index": b.from,
                "to_cf_index": b.to,
                "translation_m": b.translation,
                "rotation_rad": b.rotation,
            })).collect::<Vec<_>>(),
        });
    }
    v
}
