//! `cfplan graph TASK.json [--format json|dot]`: the contact state graph of a planning task.

use std::path::Path;

use cfplan::contact::ContactScene;
use cfplan::graph::{export, generate};
use cfplan::task::{PlanningTask, TaskSpec, graph_seeds};

/// Output format of the graph.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Nodes with their PCs, dim(W), dim(T) and witness pose; arcs with their evidence.
    Json,
    /// Graphviz DOT with one box per CF.
    Dot,
}

pub fn run(
    task_path: &Path,
    format: Format,
    out: Option<&Path>,
) -> Result<(), Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(task_path)
        .map_err(|e| format!("cannot read {}: {e}", task_path.display()))?;
    // `{"file": …}` models are read relative to the task file.
    let spec =
        TaskSpec::from_json(&text)?.with_model_dir(task_path.parent().unwrap_or(Path::new("")));
    let TaskSpec::Planning(task) = spec else {
        return Err("an explicit-path task has no contact state graph; give a planning task (models + start/goal)".into());
    };
    let task: &PlanningTask = &task;
    let (moving, fixed) = task.resolve_models(&|_| None)?;
    let scene = ContactScene::new(moving, fixed)?;
    let (start, vias, goal) = task.resolve_formations(scene.moving(), scene.fixed())?;
    let seeds = graph_seeds(&start, &vias, &goal, None, None);
    let options = task.graph_options()?;
    let mut last = 0;
    let g = generate(&scene, &seeds, &options, &mut |p| {
        if p.nodes >= last + 25 {
            eprintln!(
                "  {} nodes, {} arcs, {} queued, {:.2} s",
                p.nodes, p.arcs, p.queued, p.elapsed_s
            );
            last = p.nodes;
        }
    })?;
    eprintln!(
        "contact state graph: {} nodes, {} arcs in {:.2} s{}",
        g.node_count(),
        g.arc_count(),
        g.elapsed().as_secs_f64(),
        if g.is_partial() {
            " (partial: a limit was reached)"
        } else {
            ""
        }
    );
    let text = match format {
        Format::Json => serde_json::to_string_pretty(&export::to_json(&g, &scene))?,
        Format::Dot => export::to_dot(&g, &scene),
    };
    match out {
        Some(path) => std::fs::write(path, text)
            .map_err(|e| format!("cannot write the graph to {}: {e}", path.display()))?,
        None => say!("{text}")?,
    }
    Ok(())
}
