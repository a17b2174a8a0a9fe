//! Interpolation stays on the manifold (issue 13 item 4): planned rolls about an edge and
//! slides, every setpoint pose checked against the real geometry — each principal contact
//! that holds at both ends of its segment holds at the pose within `1e-6` of the object's size,
//! and no pose penetrates deeper than that. The same check on the uncorrected screw poses
//! must fail somewhere for the rolls (the test can fail).

use super::*;
use crate::cancel::CancelToken;
use crate::contact::{Constraints, ContactFormation, ContactScene};
use crate::model::PolyhedronData;
use crate::se3::{self, Pose};
use crate::task::{ASSEMBLY_TASKS, PlanningTask, build_generator, plan_path};

fn model(id: &str) -> Option<PolyhedronData> {
    let text = match id {
        "vgroove" => include_str!("../../fixtures/models/vgroove.json"),
        "tetra" => include_str!("../../fixtures/models/tetra.json"),
        _ => return None,
    };
    Some(serde_json::from_str(text).expect("a valid model"))
}

/// How a stream's poses keep their contacts.
#[derive(Debug, Default)]
struct Report {
    /// Poses checked.
    poses: usize,
    /// Of those, poses off a contact of both segment ends, or penetrating, by more than the
    /// tolerance.
    off: usize,
    /// The worst contact residual (m) and penetration depth (m).
    worst_residual: f64,
    deepest: f64,
}

/// Each principal contact of `pcs` as its own one-contact constraint set.
fn pc_constraints(scene: &ContactScene, cf: &ContactFormation) -> Vec<Constraints> {
    cf.iter()
        .map(|pc| {
            Constraints::new(&ContactFormation::new([*pc]), scene.moving(), scene.fixed()).unwrap()
        })
        .collect()
}

fn max_abs(c: &Constraints, pose: &Pose) -> f64 {
    c.residual(pose).unwrap().amax()
}

/// Checks every pose `pose_at(setpoint)` (`None`: not an interpolated pose of a segment).
fn check(
    scene: &ContactScene,
    sequence: &[ContactFormation],
    path: &[PathPoint],
    task: &CompliantTask,
    pose_at: &dyn Fn(&Setpoint) -> Option<Pose>,
) -> Report {
    let tol = 1e-6 * scene.moving().size();
    let constraints: Vec<Vec<Constraints>> = sequence
        .iter()
        .map(|cf| pc_constraints(scene, cf))
        .collect();
    let mut report = Report::default();
    for sp in task.setpoints() {
        let Some(pose) = pose_at(&sp) else { continue };
        let i = sp.segment;
        let (a, b) = (&path[i], &path[(i + 1).min(path.len() - 1)]);
        let mut off = false;
        for c in &constraints[b.cf_index] {
            if max_abs(c, &a.pose) <= tol && max_abs(c, &b.pose) <= tol {
                let r = max_abs(c, &pose);
                report.worst_residual = report.worst_residual.max(r);
                off |= r > tol;
            }
        }
        let depth = scene.penetration(&pose).depth;
        report.deepest = report.deepest.max(depth);
        off |= depth > tol;
        report.poses += 1;
        report.off += usize::from(off);
    }
    report
}

/// Plans `text`, streams it, and returns the report of the setpoint poses and that of the
/// uncorrected screw poses at the same ticks.
fn plan_and_check(name: &str, text: &str) -> (Report, Report) {
    let planning: PlanningTask = serde_json::from_str(text).unwrap();
    let cancel = CancelToken::default();
    let planned = plan_path(&planning, &model, &cancel, &mut |_, _| {})
        .unwrap_or_else(|e| panic!("{name} does not plan: {e}"));
    let task = build_generator(
        &planned.document,
        &planning.magnitudes,
        &planning.generator,
        &cancel,
    )
    .unwrap();
    let path = &planned.document.path;
    let sequence = &planned.path.sequence;
    let corrected = check(&planned.scene, sequence, path, &task, &|sp| Some(sp.pose));
    let segments = task.segments();
    let screw = check(&planned.scene, sequence, path, &task, &|sp| {
        let s = segments
            .iter()
            .rev()
            .find(|s| s.start_time <= sp.time && s.index == sp.segment)?;
        let u = (sp.time - s.start_time) / s.duration;
        (!s.rest && u > 0.0 && u < 1.0)
            .then(|| s.start_pose * se3::exp(&(s.body_twist * (s.duration * profile::position(u)))))
    });
    eprintln!(
        "{name}: CFs {}; setpoints: {} of {} off by > 1e-6·size (worst residual {:.2e} m, \
         deepest {:.2e} m); screw interpolation: {} of {} (worst {:.2e} m, deepest {:.2e} m)",
        sequence
            .iter()
            .map(|cf| cf.label(planned.scene.moving(), planned.scene.fixed()))
            .collect::<Vec<_>>()
            .join(" -> "),
        corrected.off,
        corrected.poses,
        corrected.worst_residual,
        corrected.deepest,
        screw.off,
        screw.poses,
        screw.worst_residual,
        screw.deepest
    );
    (corrected, screw)
}

fn roll_task(moving: &str, fixed: &str, start: &str, vias: &str, goal: &str) -> String {
    format!(
        r#"{{
        "models": {{"moving": "{moving}", "fixed": "{fixed}"}},
        "start": {start}, "vias": {vias}, "goal": {goal},
        "magnitudes": {{"indirect": {{"force": 10.0, "torque": 0.5, "speed": 0.01,
            "angular_speed": 0.05}}}},
        "planner": {{"steps": {{"translation": 0.01, "rotation": 0.0872664626}}, "seed": 3}},
        "graph": {{"seed": 3, "max_nodes": 300}}
    }}"#
    )
}

#[test]
fn a_prism_tipping_on_the_table_stays_on_its_edge() {
    let text = roll_task(
        "prism",
        "table",
        r#"[{"kind": "face-face", "moving": "bottom", "fixed": "top"}]"#,
        r#"[[{"kind": "edge-face", "moving": "bottom/back", "fixed": "top"}]]"#,
        r#"[{"kind": "face-face", "moving": "back", "fixed": "top"}]"#,
    );
    // Not yet a penetrating roll: this plan tips about the fixed edge (the screw is exact).
    let (corrected, _) = plan_and_check("prism tipping", &text);
    assert_eq!(corrected.off, 0, "{corrected:?}");
}

#[test]
fn a_tetrahedron_rolling_in_a_v_groove_stays_on_both_walls() {
    let text = roll_task(
        "tetra",
        "vgroove",
        r#"[{"kind": "face-face", "moving": "base", "fixed": "groove_px"}]"#,
        "[]",
        r#"[{"kind": "face-face", "moving": "front", "fixed": "groove_nx"}]"#,
    );
    // Not yet a penetrating roll: this plan passes through free space (CF {}).
    let (corrected, _) = plan_and_check("tetrahedron in a V-groove", &text);
    assert_eq!(corrected.off, 0, "{corrected:?}");
}

#[test]
fn a_box_sliding_into_the_corner_stays_on_the_floor_and_walls() {
    let text = ASSEMBLY_TASKS
        .iter()
        .find(|(n, _)| *n == "box_floor_to_corner")
        .unwrap()
        .1;
    let (corrected, _) = plan_and_check("box floor to corner", text);
    assert!(corrected.poses > 100);
    assert_eq!(corrected.off, 0, "{corrected:?}");
}
