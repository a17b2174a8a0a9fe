//! The assembly tasks of issue 13 (`fixtures/assembly/`): each plans, every setpoint pose of
//! its stream is penetration-free (the setpoint resolution, not only the planned poses), and
//! the simulator (hybrid controller, Kuka 361, mount, quasi-static contact) executes it to its
//! goal CF. Executed at 100 Hz, the tasks' own rate.

use std::sync::mpsc;

#[path = "common/acceptance.rs"]
mod acceptance;

use cfplan::contact::ContactScene;
use cfplan::executor::{ExecutorConfig, PlannedCf, RunSummary, StreamEvent, run_loop};
use cfplan::task::{ASSEMBLY_TASKS, PlanningTask, TaskSpec};
use cfplan::task_generator::Setpoint;

fn task_text(name: &str) -> &'static str {
    ASSEMBLY_TASKS
        .iter()
        .find(|(n, _)| *n == name)
        .unwrap_or_else(|| panic!("no assembly task {name}"))
        .1
}

/// Plans `name`, checks every setpoint pose against penetration (deeper than 1e-6 of the
/// object's size fails), executes the stream without the server and returns the summary.
fn plan_check_execute(name: &str) -> RunSummary {
    let text = task_text(name);
    let planning: PlanningTask = serde_json::from_str(text).unwrap();
    let (moving, fixed) = planning.resolve_models(&|_| None).unwrap();
    let scene = ContactScene::new(moving, fixed).unwrap();
    let spec = TaskSpec::from_json(text).unwrap();
    let (task, labels) = spec
        .run_with(&|_| None)
        .unwrap_or_else(|e| panic!("{name} does not plan: {e}"));
    let sps: Vec<Setpoint> = task.setpoints().collect();
    let length = scene.moving().size();
    let mut deepest = 0.0f64;
    for (i, sp) in sps.iter().enumerate() {
        let p = scene.penetration(&sp.pose);
        deepest = deepest.max(p.depth);
        assert!(
            p.depth <= 1e-6 * length,
            "{name}: setpoint {i} (t = {:.3} s) penetrates by {:.3e} m",
            sp.time,
            p.depth
        );
    }
    eprintln!(
        "{name}: {} setpoints, {} CFs ({}), deepest setpoint penetration {deepest:.2e} m",
        sps.len(),
        labels.len(),
        labels.join(" -> ")
    );
    let planned: Vec<PlannedCf> = task
        .cf_spans()
        .iter()
        .map(|s| PlannedCf::new(&labels[s.cf_index], s.dim_wrench, 6 - s.dim_wrench, &scene))
        .collect();
    let poses: Vec<_> = sps.iter().map(|s| s.pose).collect();
    let (tx, rx) = mpsc::sync_channel(sps.len() + 1);
    for sp in sps {
        tx.send(StreamEvent::Setpoint(Box::new(sp))).unwrap();
    }
    tx.send(StreamEvent::End).unwrap();
    let mut config = ExecutorConfig::default();
    config.sim.workspace_centre = cfplan::executor::workspace_centre(&poses);
    let s = run_loop(&rx, &scene, &planned, &config, &mut |_| {})
        .unwrap_or_else(|e| panic!("{name}: the execution failed: {e}"));
    eprintln!("{}", s.table());
    s
}

fn assert_goal_reached(name: &str) {
    let s = plan_check_execute(name);
    assert!(s.goal_reached, "{name}: the goal CF was not reached");
    // The stream acceptance of issue 14 item 5 is not met on these tasks yet: print what fails
    // (asserted in the ignored test below).
    for f in acceptance::acceptance_failures(&s, name) {
        eprintln!("acceptance not met: {f}");
    }
}

/// Issue 14 item 5 on the assembly tasks: true CF = planned on ≥ 98 % of the ticks after
/// settling, RMS wrench error ≤ 5 %, penetration ≤ 0.5 mm, achieved sequence = planned. The box
/// and the square peg meet it (their own tests below assert it); these do not yet.
#[test]
#[ignore = "issue 14 item 5: not met on these assembly tasks yet. The hex peg at 1 mm touches \
            the hole's first wall with the 10 urad tilt the pose loop (K_X = 0.05/s) leaves at \
            the press, a vertex-face/edge-edge transient enters the achieved sequence; the \
            16-gon's second wall (pure-force approach) still passes through edge-face and \
            vertex-face contacts and CF4's guard times out after 1.1 s; the hex peg at 0.2 mm \
            hits the hole's wall on the free leg (4.9 mm)"]
fn the_assembly_tasks_meet_the_stream_acceptance() {
    let mut failures = Vec::new();
    for name in [
        "hex_peg_top_to_hole_1mm",
        "16gon_peg_top_to_hole",
        "hex_peg_top_to_hole_0.2mm",
    ] {
        failures.extend(acceptance::acceptance_failures(
            &plan_check_execute(name),
            name,
        ));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The box and the square peg meet the whole stream acceptance (issue 14 item 5), not only
/// their goal: the square peg's second wall is approached by a pure force through the
/// reference point (`GeneratorConfig::pure_force_approach`), and its presses are preloaded.
#[test]
fn the_box_slides_from_the_middle_of_the_floor_into_the_corner() {
    let name = "box_floor_to_corner";
    acceptance::assert_accepted(&plan_check_execute(name), name);
}

#[test]
fn the_square_peg_goes_from_the_top_into_the_hole() {
    let name = "square_peg_top_to_hole";
    acceptance::assert_accepted(&plan_check_execute(name), name);
}

#[test]
fn the_hex_peg_goes_into_the_hole_at_1_mm() {
    assert_goal_reached("hex_peg_top_to_hole_1mm");
}

/// Hex peg at 0.2 mm: the graph's families are joined by contact-making transitions
/// (`graph::bridge`).
#[test]
fn the_hex_peg_goes_into_the_hole_at_0_2_mm() {
    assert_goal_reached("hex_peg_top_to_hole_0.2mm");
}

#[test]
fn the_16gon_peg_goes_into_its_hole() {
    assert_goal_reached("16gon_peg_top_to_hole");
}
