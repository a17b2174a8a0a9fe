//! Where an assembly task's planning time goes (issue 13): for each task of
//! [`cfplan::task::ASSEMBLY_TASKS`] (or those named), the wall time of the graph of its seeds,
//! of the bridge search between the start and goal families, and of the whole pipeline
//! (`plan_path`, which generates the graph again, bridges it and plans), with the counts.
//!
//! ```text
//! cargo run --release --example assembly_stages -- 16gon_peg_top_to_hole
//! ```

use std::time::Instant;

use cfplan::contact::ContactScene;
use cfplan::graph::bridge::{BridgeOptions, contact_family, find_bridges};
use cfplan::graph::generate;
use cfplan::task::{ASSEMBLY_TASKS, PlanningTask, plan_path};

fn main() {
    let wanted: Vec<String> = std::env::args().skip(1).collect();
    for (name, text) in ASSEMBLY_TASKS {
        if !wanted.is_empty() && !wanted.iter().any(|w| w == name) {
            continue;
        }
        let task: PlanningTask = serde_json::from_str(text).expect("a valid fixture task");
        let (m, f) = task.resolve_models(&|_| None).expect("built-in models");
        let scene = ContactScene::new(m, f).expect("a valid scene");
        let resolved = task.resolve_in(&scene).expect("valid CFs and poses");
        let options = task.graph_options().expect("valid options");
        let t = Instant::now();
        let graph = generate(&scene, &resolved.seeds, &options, &mut |_| {}).expect("a graph");
        let t_graph = t.elapsed().as_secs_f64();
        let (a, b) = (graph.node(&resolved.start), graph.node(&resolved.goal));
        let t = Instant::now();
        let (joined, bridges) = match (a, b) {
            (Some(a), Some(b)) if !contact_family(&graph, a).contains(&b) => {
                let found = find_bridges(
                    &scene,
                    &graph,
                    a,
                    b,
                    &BridgeOptions::default(),
                    options.seed,
                    &options.cancel,
                );
                (false, found.len())
            }
            _ => (true, 0),
        };
        let t_bridge = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let planned = plan_path(&task, &|_| None, &Default::default(), &mut |_, _| {});
        let t_all = t.elapsed().as_secs_f64();
        println!(
            "{name}: graph {} nodes {:.0} ms; families joined before: {joined}, bridges {bridges} \
             ({:.0} ms); whole pipeline {:.0} ms: {}",
            graph.graph().node_count(),
            t_graph * 1e3,
            t_bridge * 1e3,
            t_all * 1e3,
            match &planned {
                Ok(p) => format!("{} poses", p.path.poses.len()),
                Err(e) => format!("error: {e}"),
            }
        );
    }
}
