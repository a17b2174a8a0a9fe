//! The whole pipeline for a [`PlanningTask`]: models → contact state graph → compliant path →
//! elementary contacts per pose → Compliant Task Generator.

use super::{PathDocument, PlanningTask, TaskError, build_generator};
use crate::cancel::CancelToken;
use crate::contact::{ContactFormation, ContactScene, EdgeEdgeLines, elementary_contacts};
use crate::graph::bridge::{BridgeOptions, generate_bridged};
use crate::graph::{ContactStateGraph, GraphOptions, Seed};
use crate::model::PolyhedronData;
use crate::planner::{CompliantPath, PlanRequest, PlannerOptions, plan};
use crate::se3::Pose;
use crate::task_generator::{CompliantTask, PathPoint};

/// What planning a task produced, up to its path document.
#[derive(Debug)]
pub struct PlannedPath {
    /// The two models with their contact model.
    pub scene: ContactScene,
    /// The contact state graph.
    pub graph: ContactStateGraph,
    /// The planned path.
    pub path: CompliantPath,
    /// The principal contacts of each CF of the path's sequence as text with face names.
    pub pc_labels: Vec<Vec<String>>,
    /// The generator's input: the poses with their CF index and elementary contacts, a label
    /// and the typed principal contacts per CF.
    pub document: PathDocument,
}

/// Everything a planning task produced, its setpoint generator included.
#[derive(Debug)]
pub struct PlanOutcome {
    /// The two models with their contact model.
    pub scene: ContactScene,
    /// The contact state graph.
    pub graph: ContactStateGraph,
    /// The planned path.
    pub path: CompliantPath,
    /// The generator's input.
    pub document: PathDocument,
    /// The setpoint generator, built from `document` ([`build_generator`]).
    pub compliant: CompliantTask,
}

/// The seeds of a task's contact state graph: every named CF (with the start and goal poses
/// as hints), so that each is a node if it is feasible at all.
pub fn graph_seeds(
    start: &ContactFormation,
    vias: &[ContactFormation],
    goal: &ContactFormation,
    start_pose: Option<Pose>,
    goal_pose: Option<Pose>,
) -> Vec<Seed> {
    let mut seeds = vec![Seed::Formation(start.clone(), start_pose)];
    seeds.extend(vias.iter().map(|v| Seed::Formation(v.clone(), None)));
    seeds.push(Seed::Formation(goal.clone(), goal_pose));
    seeds
}

/// A task's CFs and poses resolved against its scene, with the graph's seeds made from them
/// ([`PlanningTask::resolve_in`]).
#[derive(Debug, Clone)]
pub struct ResolvedTask {
    /// The start CF.
    pub start: ContactFormation,
    /// The via CFs, in order.
    pub vias: Vec<ContactFormation>,
    /// The goal CF.
    pub goal: ContactFormation,
    /// The start pose, if the task gives one.
    pub start_pose: Option<Pose>,
    /// The goal pose, if the task gives one.
    pub goal_pose: Option<Pose>,
    /// The contact state graph's seeds ([`graph_seeds`]).
    pub seeds: Vec<Seed>,
}

impl PlanningTask {
    /// Resolves the task's CFs against `scene`'s models and its poses, and makes the graph's
    /// seeds from them: what graph generation needs before the planner runs.
    pub fn resolve_in(&self, scene: &ContactScene) -> Result<ResolvedTask, TaskError> {
        let (start, vias, goal) = self.resolve_formations(scene.moving(), scene.fixed())?;
        let start_pose = self.start_pose.map(|p| p.to_pose()).transpose()?;
        let goal_pose = self.goal_pose.map(|p| p.to_pose()).transpose()?;
        let seeds = graph_seeds(&start, &vias, &goal, start_pose, goal_pose);
        Ok(ResolvedTask {
            start,
            vias,
            goal,
            start_pose,
            goal_pose,
            seeds,
        })
    }
}

/// Runs the pipeline up to the path document: models → graph → plan → elementary contacts
/// per pose. `lookup` resolves model ids before the built-in models (e.g. the server's
/// store); `cancel` stops the graph generation and the planner within milliseconds (a typed
/// `Cancelled` error, [`TaskError::is_cancelled`]); `progress` hears each stage's name and a
/// fraction of the whole.
pub fn plan_path(
    task: &PlanningTask,
    lookup: &dyn Fn(&str) -> Option<PolyhedronData>,
    cancel: &CancelToken,
    progress: &mut dyn FnMut(&str, f64),
) -> Result<PlannedPath, TaskError> {
    // The fraction reported never decreases: the graph may be generated twice (bridged) and
    // the planner may try the contact path before the cheapest one; each pass restarts its
    // own count, which the caller hears as a hold, not a step back.
    let mut reached = 0.0_f64;
    let mut progress = |stage: &str, f: f64| {
        reached = reached.max(f);
        progress(stage, reached)
    };
    progress("models", 0.0);
    task.magnitudes.resolve()?;
    let (moving, fixed) = task.resolve_models(lookup)?;
    let scene = ContactScene::new(moving, fixed)?;
    let ResolvedTask {
        start,
        vias,
        goal,
        start_pose,
        goal_pose,
        seeds,
    } = task.resolve_in(&scene)?;
    let options = GraphOptions {
        cancel: cancel.clone(),
        ..task.graph_options()?
    };
    progress("graph", 0.05);
    // Generated, then bridged by contact when the start and goal families join only
    // through free space (issue 13; `graph::bridge`).
    let (graph, _bridges) = generate_bridged(
        &scene,
        &seeds,
        (&start, &goal),
        &options,
        &BridgeOptions::default(),
        &mut |p| {
            progress(
                "graph",
                0.05 + 0.6 * (p.nodes as f64 / (p.nodes + p.queued).max(1) as f64),
            );
        },
    )?;

    progress("plan", 0.7);
    let planner = PlannerOptions {
        cancel: cancel.clone(),
        ..task.planner_options()?
    };
    let request = PlanRequest {
        start: &start,
        vias: &vias,
        goal: &goal,
        start_pose: start_pose.as_ref(),
        goal_pose: goal_pose.as_ref(),
    };
    let path = plan(&scene, &graph, &request, &planner, &mut |p| {
        progress("plan", 0.7 + 0.2 * p.done as f64 / p.total.max(1) as f64)
    })?;

    progress("task generator", 0.9);
    let points = path
        .poses
        .iter()
        .zip(&path.cf_of_pose)
        .enumerate()
        .map(|(i, (pose, &j))| {
            if cancel.is_cancelled() {
                return Err(TaskError::Plan(crate::planner::PlanError::Cancelled));
            }
            let contacts = elementary_contacts(&scene, &path.sequence[j], pose)
                .map_err(|source| TaskError::Contacts { pose: i, source })?;
            Ok(PathPoint {
                pose: *pose,
                cf_index: j,
                contacts,
            })
        })
        .collect::<Result<Vec<_>, TaskError>>()?;
    let (m, f) = (scene.moving(), scene.fixed());
    let document = PathDocument {
        contact_formations: path.sequence.iter().map(|cf| cf.label(m, f)).collect(),
        principal_contacts: Some(
            path.sequence
                .iter()
                .map(|cf| cf.iter().copied().collect())
                .collect(),
        ),
        edge_edge_lines: Some(
            path.sequence
                .iter()
                .map(|cf| {
                    cf.iter()
                        .filter_map(|pc| EdgeEdgeLines::of(pc, m, f))
                        .collect()
                })
                .collect(),
        ),
        path: points,
    };
    let pc_labels = path
        .sequence
        .iter()
        .map(|cf| cf.iter().map(|pc| pc.label(m, f)).collect())
        .collect();
    Ok(PlannedPath {
        scene,
        graph,
        path,
        pc_labels,
        document,
    })
}

/// Runs the whole pipeline: [`plan_path`] (never cancelled), then [`build_generator`] on its
/// document.
pub fn run_planning(
    task: &PlanningTask,
    lookup: &dyn Fn(&str) -> Option<PolyhedronData>,
    progress: &mut dyn FnMut(&str, f64),
) -> Result<PlanOutcome, TaskError> {
    let cancel = CancelToken::default();
    let p = plan_path(task, lookup, &cancel, progress)?;
    let compliant = build_generator(&p.document, &task.magnitudes, &task.generator, &cancel)?;
    progress("done", 1.0);
    Ok(PlanOutcome {
        scene: p.scene,
        graph: p.graph,
        path: p.path,
        document: p.document,
        compliant,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::se3::pose_distance;

    fn run(text: &str) -> PlanOutcome {
        let task: PlanningTask = serde_json::from_str(text).unwrap();
        run_planning(&task, &|_| None, &mut |_, _| {}).unwrap()
    }

    /// Every pose classifies as its CF with no penetration, consecutive poses keep to the
    /// step limits, consecutive CFs are adjacent in the graph.
    pub(super) fn check_path(o: &PlanOutcome, task: &PlanningTask) {
        let g = o.graph.graph();
        for (i, (x, &j)) in o.path.poses.iter().zip(&o.path.cf_of_pose).enumerate() {
            let c = crate::contact::classify(&o.scene, x).unwrap();
            assert!(c.is_exactly(&o.path.sequence[j]), "pose {i}: {:?}", c.cf);
        }
        for (i, pair) in o.path.poses.windows(2).enumerate() {
            let (dp, dr) = pose_distance(&pair[0], &pair[1]);
            assert!(
                dp <= task.planner.steps.translation + 1e-9,
                "step {i}: {dp} m"
            );
            assert!(
                dr <= task.planner.steps.rotation + 1e-9,
                "step {i}: {dr} rad"
            );
        }
        for pair in o.path.nodes.windows(2) {
            assert!(g.contains_edge(pair[0], pair[1]));
        }
    }

    #[test]
    fn cube_corner_table_1_plans_with_the_table_1_dimensions() {
        let text = include_str!("../../fixtures/cube_corner_table1.json");
        let task: PlanningTask = serde_json::from_str(text).unwrap();
        let o = run(text);
        let dims: Vec<(usize, usize)> = o
            .path
            .nodes
            .iter()
            .map(|&n| {
                let node = &o.graph.graph()[n];
                (node.dim_wrench(), node.dim_twist)
            })
            .collect();
        assert_eq!(
            dims,
            vec![
                (6, 0),
                (5, 1),
                (4, 2),
                (2, 4),
                (3, 3),
                (2, 4),
                (4, 2),
                (2, 4),
                (3, 3)
            ]
        );
        // The generator's subspaces agree with the graph's (elementary contacts vs Jacobian).
        let spans = o.compliant.cf_spans();
        let gen_dims: Vec<usize> = spans.iter().map(|s| s.dim_wrench).collect();
        assert_eq!(gen_dims, vec![6, 5, 4, 2, 3, 2, 4, 2, 3]);
        check_path(&o, &task);
    }
}

#[cfg(test)]
mod fixture_tests {
    use super::tests::check_path;
    use super::*;

    fn run(text: &str) -> PlanOutcome {
        let task: PlanningTask = serde_json::from_str(text).unwrap();
        run_planning(&task, &|_| None, &mut |_, _| {}).unwrap()
    }

    #[test]
    fn cube_corner_passes_through_cf1_cf4_cf7_cf9_in_order() {
        let text = include_str!("../../fixtures/cube_corner.json");
        let task: PlanningTask = serde_json::from_str(text).unwrap();
        let o = run(text);
        let (moving, fixed) = (o.scene.moving(), o.scene.fixed());
        let (start, vias, goal) = task.resolve_formations(moving, fixed).unwrap();
        let named = [&start, &vias[0], &vias[1], &goal];
        // The named CFs appear in the sequence in order, with planner-chosen CFs between.
        let mut at = 0;
        for cf in named {
            at += o.path.sequence[at..]
                .iter()
                .position(|c| c == cf)
                .unwrap_or_else(|| panic!("{} missing after {at}", cf.label(moving, fixed)));
        }
        assert_eq!(o.path.sequence.first(), Some(&start));
        assert_eq!(o.path.sequence.last(), Some(&goal));
        assert!(o.path.sequence.len() > 4);
        // Transitions into more constrained CFs report their robustness bound (§6.2).
        assert!(!o.path.bounds.is_empty());
        assert!(o.path.bounds.iter().all(|b| b.translation < 0.03));
        check_path(&o, &task);
    }

    /// Plans `text` and checks what every goal-reaching fixture must hold: the sequence runs
    /// from the start CF to the goal CF, the last pose is exactly the goal CF, every pose and
    /// step checks out, and no transition creates two contacts at once.
    fn plan_to_goal(text: &str) -> (PlanningTask, PlanOutcome) {
        let task: PlanningTask = serde_json::from_str(text).unwrap();
        let o = run(text);
        let (start, _, goal) = task
            .resolve_formations(o.scene.moving(), o.scene.fixed())
            .unwrap();
        assert_eq!(o.path.sequence.first(), Some(&start));
        assert_eq!(o.path.sequence.last(), Some(&goal));
        let last = o.path.poses.last().unwrap();
        assert!(
            crate::contact::classify(&o.scene, last)
                .unwrap()
                .is_exactly(&goal)
        );
        check_path(&o, &task);
        at_most_one_new_contact_per_transition(&o);
        (task, o)
    }

    #[test]
    fn peg_in_hole_reaches_the_inserted_cf() {
        plan_to_goal(include_str!("../../fixtures/peg_in_hole.json"));
    }

    /// Every transition of the sequence creates at most one principal contact (the sequence
    /// search's cost, `planner::sequence`).
    fn at_most_one_new_contact_per_transition(o: &PlanOutcome) {
        let (moving, fixed) = (o.scene.moving(), o.scene.fixed());
        for (i, pair) in o.path.sequence.windows(2).enumerate() {
            let n = crate::planner::sequence::new_contacts(&pair[0], &pair[1], moving, fixed);
            assert!(
                n <= 1,
                "CF{} → CF{} creates {n} contacts: {} → {}",
                i + 1,
                i + 2,
                pair[0].label(moving, fixed),
                pair[1].label(moving, fixed)
            );
        }
    }

    #[test]
    fn cube_corner_sequences_create_one_contact_at_a_time() {
        for text in [
            include_str!("../../fixtures/cube_corner.json"),
            include_str!("../../fixtures/cube_corner_table1.json"),
        ] {
            at_most_one_new_contact_per_transition(&run(text));
        }
    }

    const L_BLOCK: &str = include_str!("../../fixtures/l_block_slot.json");

    /// The free-space leg has to lower one arm into the groove with 1 mm clearance per side:
    /// the roadmap reaches it by continuing the transition evidence's separating motion.
    #[test]
    fn l_block_reaches_its_slot() {
        let (task, o) = plan_to_goal(L_BLOCK);
        // The new contact is approached from the planner's approach gap (§6.2 bound).
        let gap = task.planner.approach_gap;
        for b in &o.path.bounds {
            assert!(b.translation <= gap + 1e-9, "{b:?}");
        }
        // Seeded: the same task plans the same path.
        assert_eq!(run(L_BLOCK).path.poses, o.path.poses);
    }

    #[test]
    fn shortcutting_never_lengthens_and_keeps_every_pose_compliant() {
        let mut total_on = 0.0;
        let mut total_off = 0.0;
        for text in [L_BLOCK, include_str!("../../fixtures/cube_corner.json")] {
            let mut task: PlanningTask = serde_json::from_str(text).unwrap();
            let on = run_planning(&task, &|_| None, &mut |_, _| {}).unwrap();
            task.planner.shortcut_iterations = 0;
            let off = run_planning(&task, &|_| None, &mut |_, _| {}).unwrap();
            // Same CF sequence; compare the length of the motion within each CF.
            assert_eq!(on.path.sequence, off.path.sequence);
            let length = on.scene.moving().size();
            let per_cf = |o: &PlanOutcome, j: usize| {
                let poses: Vec<Pose> = o
                    .path
                    .poses
                    .iter()
                    .zip(&o.path.cf_of_pose)
                    .filter(|(_, c)| **c == j)
                    .map(|(x, _)| *x)
                    .collect();
                crate::planner::path_length(&poses, length)
            };
            for j in 0..on.path.sequence.len() {
                let (a, b) = (per_cf(&on, j), per_cf(&off, j));
                assert!(a <= b + 1e-9, "CF{}: {a} > {b}", j + 1);
                total_on += a;
                total_off += b;
            }
            check_path(&on, &task);
        }
        // And it does shorten something.
        assert!(total_on < total_off, "{total_on} vs {total_off}");
    }

    #[test]
    fn an_exhausted_time_budget_is_a_clear_error() {
        let mut task: PlanningTask = serde_json::from_str(L_BLOCK).unwrap();
        task.planner.time_budget_s = 0.0; // no time at all
        let e = run_planning(&task, &|_| None, &mut |_, _| {}).unwrap_err();
        assert!(
            matches!(
                e,
                TaskError::Plan(crate::planner::PlanError::OutOfTime {
                    done: 0,
                    total: 3..,
                    ..
                })
            ),
            "{e}"
        );
        assert!(e.to_string().contains("time budget"), "{e}");
    }

    /// A token cancelled while the planner works (tiny steps make it slow) stops it within
    /// milliseconds with a typed cancellation: the PRM and the local planner check the token
    /// once per projected pose. (The bound allows for scheduling on a loaded machine.)
    #[test]
    fn a_cancelled_token_stops_the_planner_at_once() {
        let mut task: PlanningTask =
            serde_json::from_str(include_str!("../../fixtures/cube_corner.json")).unwrap();
        task.planner.steps = crate::planner::StepLimits {
            translation: 1e-4,
            rotation: 1e-4,
        };
        let cancel = CancelToken::new();
        let token = cancel.clone();
        let (planning, started) = std::sync::mpsc::channel();
        let worker = std::thread::spawn(move || {
            let r = plan_path(&task, &|_| None, &token, &mut |stage, _| {
                if stage == "plan" {
                    let _ = planning.send(());
                }
            });
            (r, std::time::Instant::now())
        });
        started.recv().unwrap();
        std::thread::sleep(std::time::Duration::from_millis(300));
        let at = std::time::Instant::now();
        cancel.cancel();
        let (r, ended) = worker.join().unwrap();
        let e = r.expect_err("the slow plan finished within 0.3 s");
        assert!(e.is_cancelled(), "{e}");
        let took = ended.duration_since(at);
        assert!(took < std::time::Duration::from_millis(200), "{took:?}");
    }

    #[test]
    fn planning_reports_progress_per_cf() {
        let task: PlanningTask = serde_json::from_str(L_BLOCK).unwrap();
        let mut heard = Vec::new();
        run_planning(&task, &|_| None, &mut |stage, f| {
            heard.push((stage.to_string(), f))
        })
        .unwrap();
        let plan: Vec<f64> = heard
            .iter()
            .filter(|(s, _)| s == "plan")
            .map(|(_, f)| *f)
            .collect();
        // Once before, once at the sequence, once per CF (3 or more: the sequence is the
        // planner's choice over the graph).
        assert!(plan.len() >= 5, "{heard:?}");
        assert!(plan.windows(2).all(|w| w[0] <= w[1]), "{plan:?}");
        assert!(plan.iter().any(|&f| f > 0.7 && f < 0.9), "{plan:?}");
        // From planning on, the fraction only grows (the graph's estimate may dip).
        let from_plan = heard.iter().position(|(s, _)| s == "plan").unwrap();
        assert!(
            heard[from_plan..].windows(2).all(|w| w[0].1 <= w[1].1),
            "{heard:?}"
        );
    }
}
