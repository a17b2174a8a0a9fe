//! Interpolation stays on the manifold (issue 13 item 4): planned rolls about an edge and
//! slides, and hand-built paths whose screw interpolation really leaves the manifold (a prism
//! tipping about its edge while the edge slides across the table; an edge crossing the
//! table's rim while it tilts, turns and slides along both edges). Every setpoint pose is
//! checked against the real geometry — each principal contact that holds at both ends of its
//! segment holds at the pose within `1e-6` of the object's size, and no pose penetrates deeper
//! than that — and for the hand-built paths the same check on the uncorrected screw poses must
//! fail (both asserted, so the tests can fail).

use super::*;
use crate::cancel::CancelToken;
use nalgebra::{Matrix3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::cancel::CancelToken as Cancel;
use crate::contact::{
    Constraints, ContactFormation, ContactScene, EdgeEdgeLines, elementary_contacts,
};
use crate::model::{Polyhedron, PolyhedronData};
use crate::se3::{self, Pose};
use crate::task::{ASSEMBLY_TASKS, PlanningTask, build_generator, plan_path};

fn model(id: &str) -> Option<PolyhedronData> {
    let text = match id {
        "vgroove" => include_str!("../../fixtures/models/vgroove.json"),
        "tetra" => include_str!("../../fixtures/models/tetra.json"),
        "prism" => include_str!("../../fixtures/models/prism.json"),
        "table" => include_str!("../../fixtures/models/table.json"),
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

impl std::fmt::Display for Report {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} of {} off by > 1e-6·size (worst residual {:.2e} m, deepest {:.2e} m)",
            self.off, self.poses, self.worst_residual, self.deepest
        )
    }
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

/// The report of `task`'s setpoint poses and that of the uncorrected screw poses at the same
/// ticks (printed under `name`).
fn reports(
    name: &str,
    scene: &ContactScene,
    sequence: &[ContactFormation],
    path: &[PathPoint],
    task: &CompliantTask,
) -> (Report, Report) {
    let corrected = check(scene, sequence, path, task, &|sp| Some(sp.pose));
    let segments = task.segments();
    let screw = check(scene, sequence, path, task, &|sp| {
        let s = segments
            .iter()
            .rev()
            .find(|s| s.start_time <= sp.time && s.index == sp.segment)?;
        let u = (sp.time - s.start_time) / s.duration;
        (!s.rest && u > 0.0 && u < 1.0)
            .then(|| s.start_pose * se3::exp(&(s.body_twist * (s.duration * profile::position(u)))))
    });
    let labels: Vec<String> = sequence
        .iter()
        .map(|cf| cf.label(scene.moving(), scene.fixed()))
        .collect();
    eprintln!(
        "{name}: CFs {}; setpoints: {corrected}; screw interpolation: {screw}",
        labels.join(" -> ")
    );
    (corrected, screw)
}

/// Plans `text`, streams it, and returns the [`reports`].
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
    let (path, sequence) = (&planned.document.path, &planned.path.sequence);
    reports(name, &planned.scene, sequence, path, &task)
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

/// The projected stream is still smooth (issue 14 item 3): its jerk (second differences of
/// the twist) stays within the bound the generator states for the screws.
fn assert_smooth(name: &str, task: &CompliantTask) {
    let bound = task.jerk_bound();
    let (linear, angular, _) = super::smooth_tests::measured_jerk(task);
    eprintln!("{name}: jerk {linear:.3e} m/s³, {angular:.3e} rad/s³; bound {bound:?}");
    assert!(
        linear <= bound.linear * (1.0 + 1e-6),
        "{name}: {linear} > {bound:?}"
    );
    assert!(
        angular <= bound.angular * (1.0 + 1e-6),
        "{name}: {angular} > {bound:?}"
    );
}

/// A scene of two fixture models.
fn scene(moving: &str, fixed: &str) -> ContactScene {
    let load = |id| Polyhedron::new(model(id).unwrap()).unwrap();
    ContactScene::new(load(moving), load(fixed)).unwrap()
}

/// The generator over a hand-built path: `(pose, cf_index)`s of `sequence`, with the ECs of
/// the real geometry and, when `with_lines`, the CFs' edge-edge lines.
fn hand_built(
    scene: &ContactScene,
    sequence: &[ContactFormation],
    poses: &[(Pose, usize)],
    with_lines: bool,
) -> (Vec<PathPoint>, CompliantTask) {
    let path: Vec<PathPoint> = poses
        .iter()
        .map(|&(pose, cf_index)| PathPoint {
            pose,
            cf_index,
            contacts: elementary_contacts(scene, &sequence[cf_index], &pose).unwrap(),
        })
        .collect();
    let (m, f) = (scene.moving(), scene.fixed());
    let formations: Vec<Vec<_>> = sequence
        .iter()
        .map(|cf| cf.iter().copied().collect())
        .collect();
    let lines: Vec<Vec<EdgeEdgeLines>> = sequence
        .iter()
        .map(|cf| {
            cf.iter()
                .filter_map(|pc| EdgeEdgeLines::of(pc, m, f))
                .collect()
        })
        .collect();
    let norms: MagnitudeSpec = serde_json::from_str(
        r#"{"indirect": {"force": 10.0, "torque": 0.5, "speed": 0.01, "angular_speed": 0.05}}"#,
    )
    .unwrap();
    let task = CompliantTask::with_formations(
        &path,
        Some(&formations),
        with_lines.then_some(&lines[..]),
        &norms.resolve().unwrap(),
        &GeneratorConfig::default(),
        &Cancel::default(),
    )
    .unwrap();
    (path, task)
}

fn cf(scene: &ContactScene, text: &str) -> ContactFormation {
    ContactFormation::parse(text, scene.moving(), scene.fixed()).unwrap()
}

#[test]
fn a_prism_tipping_while_its_edge_slides_across_the_table_does_not_sink_into_it() {
    // The prism's bottom/back edge lies along y through the object's origin. Tipped by θ
    // about it (bottom face up, towards the back face) while the edge slides by d across the
    // table (x): each step's screw turns about an axis parallel to the edge but above the
    // table, so the edge's interpolated poses arc down into the table between the planned ones.
    let scene = scene("prism", "table");
    let sequence = [
        cf(&scene, "{face-face(bottom,top)}"),
        cf(&scene, "{edge-face(bottom/back,top)}"),
    ];
    let poses: Vec<(Pose, usize)> = (0..=8)
        .map(|j| {
            let (theta, d) = (f64::from(j) * 5f64.to_radians(), f64::from(j) * 0.01);
            let tip = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -theta);
            (
                Pose::from_parts(Translation3::new(d, 0.0, 0.0), tip),
                usize::from(j > 0),
            )
        })
        .collect();
    let (path, task) = hand_built(&scene, &sequence, &poses, true);
    let (corrected, screw) = reports("prism tipping and sliding", &scene, &sequence, &path, &task);
    let tol = 1e-6 * scene.moving().size();
    assert!(corrected.poses > 100, "{corrected}");
    assert!(screw.deepest > tol, "the screw does not sink: {screw}");
    assert!(corrected.deepest <= tol, "{corrected}");
    assert_eq!(corrected.off, 0, "{corrected}");
    assert_smooth("prism tipping and sliding", &task);
}

/// Where an object's edge crosses the environment's edge `rim` ([`crossing`]).
struct Crossing {
    /// The tilt (rad) of the plane the moving edge lies in about the rim, from the rim's
    /// bisecting plane.
    tilt: f64,
    /// The turn (rad) of the moving edge in that plane, from perpendicular to the rim.
    turn: f64,
    /// The crossing point's distance (m) from the moving edge's midpoint, along it.
    along: f64,
    /// The crossing point's distance (m) from the rim's midpoint, along it.
    on_rim: f64,
}

/// The pose of `scene`'s moving object whose edge `edge` crosses the environment's edge
/// `rim` as `at` says: the object lies on the far side of the (tilted) plane through the
/// rim, so only the two edges touch.
fn crossing(scene: &ContactScene, edge: usize, rim: usize, at: &Crossing) -> Pose {
    let Crossing {
        tilt,
        turn,
        along,
        on_rim,
    } = *at;
    let (m, f) = (scene.moving(), scene.fixed());
    let outward = |p: &Polyhedron, e: usize| {
        let [a, b] = p.edges()[e].faces();
        (p.faces()[a].normal().into_inner() + p.faces()[b].normal().into_inner()).normalize()
    };
    let (u, h) = (m.edge_direction(edge).into_inner(), outward(m, edge));
    let (w, t) = (f.edge_direction(rim).into_inner(), outward(f, rim));
    // The moving edge's direction in the bisecting plane, perpendicular to the rim.
    let d = w.cross(&t);
    let body = Matrix3::from_columns(&[u, h, u.cross(&h)]);
    let env = Matrix3::from_columns(&[d, -t, d.cross(&-t)]);
    let base = Rotation3::from_matrix_unchecked(env * body.transpose());
    let rotation = UnitQuaternion::from_axis_angle(&Unit::new_normalize(w), tilt)
        * UnitQuaternion::from_axis_angle(&Unit::new_normalize(t), turn)
        * UnitQuaternion::from_rotation_matrix(&base);
    let [a, b] = m.edge_points(edge);
    let mid = (a.coords + b.coords) / 2.0 + u * along;
    let [r0, r1] = f.edge_points(rim);
    let c = (r0.coords + r1.coords) / 2.0 + w * on_rim;
    Pose::from_parts((c - rotation * mid).into(), rotation)
}

#[test]
fn an_edge_crossing_the_table_rim_stays_on_it_while_it_tilts_turns_and_slides() {
    let scene = scene("prism", "table");
    let (m, f) = (scene.moving(), scene.fixed());
    let name = |p: &Polyhedron, a: &str, b: &str| {
        let face = |n: &str| p.face_names()[n];
        p.edge_between_faces(face(a), face(b)).unwrap()
    };
    let (edge, rim) = (name(m, "bottom", "back"), name(f, "top", "side_px"));
    let sequence = [cf(&scene, &format!("{{edge-edge(E{edge},E{rim})}}"))];
    let poses: Vec<(Pose, usize)> = (0..=7)
        .map(|j| {
            let k = f64::from(j);
            let tilt = (-20.0 + 5.0 * k).to_radians();
            let turn = (4.0 * k).to_radians();
            let at = Crossing {
                tilt,
                turn,
                along: -0.02 + 0.005 * k,
                on_rim: 0.01 * k,
            };
            (crossing(&scene, edge, rim, &at), 0)
        })
        .collect();
    let tol = 1e-6 * m.size();
    let (path, task) = hand_built(&scene, &sequence, &poses, true);
    let (corrected, screw) = reports("edge across the rim", &scene, &sequence, &path, &task);
    assert!(corrected.poses > 100, "{corrected}");
    assert!(
        screw.worst_residual > tol,
        "the screw keeps the edges: {screw}"
    );
    assert!(corrected.worst_residual <= tol, "{corrected}");
    assert!(corrected.deepest <= tol, "{corrected}");
    assert_eq!(corrected.off, 0, "{corrected}");
    assert_smooth("edge across the rim", &task);
    // Without the lines the edge-edge contact is not projected: its screw error stays.
    let (path, task) = hand_built(&scene, &sequence, &poses, false);
    let (unprojected, _) = reports(
        "edge across the rim, no lines",
        &scene,
        &sequence,
        &path,
        &task,
    );
    assert!(unprojected.worst_residual > tol, "{unprojected}");
}
