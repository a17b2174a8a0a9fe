//! `cfplan plan TASK.json`: runs the pipeline a task needs (graph → plan → task generator for
//! a planning task, the task generator alone for an explicit path) and prints a summary.

use std::path::Path;

use cfplan::task::{TaskSpec, run_planning};

use super::summary;

pub fn run(task_path: &Path, setpoints: Option<&Path>) -> Result<(), Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(task_path)
        .map_err(|e| format!("cannot read {}: {e}", task_path.display()))?;
    let (ctg, labels) = match TaskSpec::from_json(&text)? {
        TaskSpec::ExplicitPath(task) => {
            let ctg = task.generate()?;
            let labels = (0..task.contact_formations.len().max(1))
                .map(|i| task.cf_label(i))
                .collect();
            (ctg, labels)
        }
        TaskSpec::Planning(task) => {
            let outcome = run_planning(&task, &|_| None, &mut super::progress_printer())?;
            println!(
                "contact state graph: {} nodes, {} arcs{}; path: {} poses through {} CFs",
                outcome.graph.node_count(),
                outcome.graph.arc_count(),
                if outcome.graph.is_partial() {
                    " (partial)"
                } else {
                    ""
                },
                outcome.path.poses.len(),
                outcome.path.sequence.len()
            );
            for b in &outcome.path.bounds {
                println!(
                    "  robustness bound CF{} → CF{}: {:.4} m, {:.3}°",
                    b.from + 1,
                    b.to + 1,
                    b.translation,
                    b.rotation.to_degrees()
                );
            }
            (outcome.compliant, outcome.labels)
        }
        _ => return Err("unsupported task form".into()),
    };
    print!("{}", summary::table_with_labels(&labels, &ctg));
    if let Some(out) = setpoints {
        let n = summary::write_ndjson(&ctg, out)?;
        println!("wrote {n} setpoints to {}", out.display());
    }
    Ok(())
}
