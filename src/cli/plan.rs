//! `cfplan plan TASK.json`: runs the pipeline a task needs (graph → plan → task generator for
//! a planning task, the task generator alone for an explicit path) and prints a summary.
//!
//! It takes the one road ([`TaskSpec::plan`] → [`TaskSpec::build_generator`]) the server's
//! workers take, so `--setpoints` writes exactly the server's stream.

use std::path::Path;

use cfplan::cancel::CancelToken;
use cfplan::task::{Planned, TaskSpec};

use super::summary;

pub fn run(task_path: &Path, setpoints: Option<&Path>) -> Result<(), Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(task_path)
        .map_err(|e| format!("cannot read {}: {e}", task_path.display()))?;
    let spec = TaskSpec::from_json(&text)?;
    let cancel = CancelToken::default();
    let planned = spec.plan(&|_| None, &cancel, &mut super::progress_printer())?;
    if let Planned::Planning(p) = &planned {
        println!(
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
        );
        for b in &p.path.bounds {
            println!(
                "  robustness bound CF{} → CF{}: {:.4} m, {:.3}°",
                b.from + 1,
                b.to + 1,
                b.translation,
                b.rotation.to_degrees()
            );
        }
    }
    let document = planned.document();
    let ctg = spec.build_generator(document, &cancel)?;
    print!("{}", summary::table_with_labels(&document.labels(), &ctg));
    if let Some(out) = setpoints {
        let n = summary::write_ndjson(&ctg, out)?;
        println!("wrote {n} setpoints to {}", out.display());
    }
    Ok(())
}
