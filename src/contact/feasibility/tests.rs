//! Feasibility and classification tests on every fixture pair, including the seeded property
//! test of issue 3 ("a random pose projected onto a feasible CF is classified as exactly that
//! CF, with no penetration").

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use proptest::strategy::{Strategy, ValueTree};
use proptest::test_runner::TestRunner;

use super::*;
use crate::contact::classify::classify;
use crate::contact::constraint::perturb;
use crate::contact::constraint::tests::table_1;
use crate::contact::projection::{ProjectionOptions, project};
use crate::model::Polyhedron;
use crate::se3::Vector6;

const H: f64 = 0.125;

fn model(name: &str) -> Polyhedron {
    Polyhedron::load(format!(
        "{}/fixtures/models/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap_or_else(|e| panic!("fixture {name}: {e}"))
}

fn scene(moving: &str, fixed: &str) -> ContactScene {
    ContactScene::new(model(moving), model(fixed)).unwrap()
}

fn pose(p: [f64; 3], rot: UnitQuaternion<f64>) -> Pose {
    Isometry3::from_parts(Translation3::new(p[0], p[1], p[2]), rot)
}

fn id() -> UnitQuaternion<f64> {
    UnitQuaternion::identity()
}

fn cf(s: &ContactScene, text: &str) -> ContactFormation {
    ContactFormation::parse(text, s.moving(), s.fixed()).unwrap_or_else(|e| panic!("{text}: {e}"))
}

/// A known compliant pose of a CF and the perturbation amplitudes (m, rad) that keep the
/// projected poses in the same CF most of the time.
struct Case {
    cf: ContactFormation,
    pose: Pose,
    amp_p: f64,
    amp_r: f64,
}

fn cube_corner_cases(s: &ContactScene) -> Vec<Case> {
    let mut cases: Vec<Case> = table_1()
        .into_iter()
        .map(|(cf, pose, _)| Case {
            cf,
            pose,
            amp_p: 0.01,
            amp_r: 0.05,
        })
        .collect();
    // Vertex-face: balanced on a corner.
    let (rot, v) = balanced_on_corner(s);
    cases.push(Case {
        cf: cf(s, &format!("{{vertex-face(V{},floor)}}", v.unwrap())),
        pose: pose([0.5, 0.5, H * 3f64.sqrt()], rot),
        amp_p: 0.01,
        amp_r: 0.05,
    });
    cases
}

fn peg_hole_cases(s: &ContactScene) -> Vec<Case> {
    let peg = s.moving();
    let tilt = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -20f64.to_radians());
    let edge = peg
        .edge_between_faces(
            peg.face_by_name("bottom").unwrap(),
            peg.face_by_name("side_nx").unwrap(),
        )
        .unwrap();
    let low = Vector3::new(0.06, 0.0, 0.0) - tilt * Vector3::new(-0.025, 0.0, 0.0);
    vec![
        // Inserted, one side on a hole wall.
        Case {
            cf: cf(s, "{face-face(side_px,hole_px)}"),
            pose: pose([0.001, 0.0, -0.05], id()),
            amp_p: 3e-4,
            amp_r: 3e-3,
        },
        // Inserted into the hole's corner: two sides on two walls.
        Case {
            cf: cf(
                s,
                "{face-face(side_px,hole_px), face-face(side_py,hole_py)}",
            ),
            pose: pose([0.001, 0.001, -0.05], id()),
            amp_p: 3e-4,
            amp_r: 3e-3,
        },
        // On the rim: the bottom face half over the hole, on one trapezoid of the top.
        Case {
            cf: cf(s, "{face-face(bottom,top_px)}"),
            pose: pose([0.04, 0.0, 0.0], id()),
            amp_p: 2e-4,
            amp_r: 2e-3,
        },
        // Tilted on a bottom edge, on the top next to the hole.
        Case {
            cf: cf(s, &format!("{{edge-face(E{edge},top_px)}}")),
            pose: pose([low.x, low.y, low.z], tilt),
            amp_p: 3e-3,
            amp_r: 0.02,
        },
    ]
}

fn l_block_slot_cases(s: &ContactScene) -> Vec<Case> {
    let stand = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -90f64.to_radians());
    vec![
        // Lying on the top, spanning the groove.
        Case {
            cf: cf(s, "{face-face(bottom,top_px), face-face(bottom,top_nx)}"),
            pose: pose([-0.1, -0.1, 0.0], id()),
            amp_p: 0.01,
            amp_r: 0.05,
        },
        // One arm standing on its end in the groove.
        Case {
            cf: cf(s, "{face-face(end_py,slot_floor)}"),
            pose: pose([-0.025, 0.0, 0.15], stand),
            amp_p: 2e-4,
            amp_r: 2e-3,
        },
        // ... and leaning on a groove wall.
        Case {
            cf: cf(
                s,
                "{face-face(end_py,slot_floor), face-face(inner_px,slot_wall_px)}",
            ),
            pose: pose([-0.024, 0.0, 0.15], stand),
            amp_p: 4e-4,
            amp_r: 4e-3,
        },
    ]
}

/// The rotation that puts the moving cube's body diagonal vertical with its corner
/// `(−H, −H, −H)` lowest, and that corner's vertex id.
fn balanced_on_corner(s: &ContactScene) -> (UnitQuaternion<f64>, Option<usize>) {
    let diag = Vector3::new(-1.0, -1.0, -1.0).normalize();
    let rot = UnitQuaternion::rotation_between(&diag, &-Vector3::z()).unwrap();
    let v = s
        .moving()
        .vertices()
        .iter()
        .position(|v| (v.position().coords - Vector3::new(-H, -H, -H)).norm() < 1e-12);
    (rot, v)
}

/// A case with the perturbation amplitudes of the single-PC checks (1 cm, 0.05 rad).
fn small_case(cf: ContactFormation, pose: Pose) -> Case {
    Case {
        cf,
        pose,
        amp_p: 0.01,
        amp_r: 0.05,
    }
}

/// The edge between the two named faces of `m`.
fn named_edge(m: &Polyhedron, f: &str, g: &str) -> usize {
    m.edge_between_faces(m.face_by_name(f).unwrap(), m.face_by_name(g).unwrap())
        .unwrap()
}

fn prism_table_cases(s: &ContactScene) -> Vec<Case> {
    let edge = named_edge(s.moving(), "bottom", "slope");
    let tilt = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 20f64.to_radians());
    let at = Vector3::new(0.1, 0.0, 0.0) - tilt * Vector3::new(0.1, 0.0, 0.0);
    vec![
        Case {
            cf: cf(s, "{face-face(bottom,top)}"),
            pose: pose([0.0, 0.0, 0.0], id()),
            amp_p: 0.01,
            amp_r: 0.05,
        },
        Case {
            cf: cf(s, "{face-face(slope,top)}"),
            pose: pose(
                [0.0, 0.0, 0.1 / 2f64.sqrt()],
                UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 135f64.to_radians()),
            ),
            amp_p: 0.01,
            amp_r: 0.05,
        },
        Case {
            cf: cf(s, "{face-face(back,top)}"),
            pose: pose(
                [0.0, 0.0, 0.0],
                UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -90f64.to_radians()),
            ),
            amp_p: 0.01,
            amp_r: 0.05,
        },
        Case {
            cf: cf(s, &format!("{{edge-face(E{edge},top)}}")),
            pose: pose([at.x, at.y, at.z], tilt),
            amp_p: 0.01,
            amp_r: 0.05,
        },
    ]
}

/// For each case: the known pose is compliant; 32 seeded random perturbations are projected
/// onto the CF, and of those that converge and pass the inequality checks (not the
/// classification), every one classifies as exactly the CF without penetration. At least 75 %
/// of the starts must give such a pose.
fn property(s: &ContactScene, cases: &[Case]) {
    const N: usize = 32;
    let mut runner = TestRunner::deterministic();
    let strategy = proptest::array::uniform6(-1.0f64..1.0);
    let options = ProjectionOptions::default();
    for case in cases {
        let v = check_compliance(s, &case.cf, &case.pose).unwrap();
        assert!(
            v.is_empty(),
            "{}: the known pose is not compliant: {v:?}",
            case.cf
        );
        let c = Constraints::new(&case.cf, s.moving(), s.fixed()).unwrap();
        let mut feasible = 0;
        for _ in 0..N {
            let d = strategy.new_tree(&mut runner).unwrap().current();
            let delta = Vector6::new(
                case.amp_p * d[0],
                case.amp_p * d[1],
                case.amp_p * d[2],
                case.amp_r * d[3],
                case.amp_r * d[4],
                case.amp_r * d[5],
            );
            let start = perturb(&case.pose, &delta);
            let Ok(p) = project(&c, &start, &options) else {
                continue;
            };
            if !inequality_violations(s, &case.cf, &p.pose)
                .unwrap()
                .is_empty()
            {
                continue;
            }
            feasible += 1;
            let class = classify(s, &p.pose).unwrap();
            assert!(
                class.is_exactly(&case.cf),
                "{}: projected pose {:?} classified as {} (degenerate {:?}, penetration {:?})",
                case.cf,
                p.pose,
                class.cf,
                class.degenerate,
                class.penetration
            );
            assert!(is_compliant(s, &case.cf, &p.pose).unwrap());
        }
        assert!(
            feasible * 4 >= N * 3,
            "{}: only {feasible}/{N} projected poses were feasible",
            case.cf
        );
    }
}

/// One test per fixture scene: `name: moving on fixed with cases;` runs [`property`] on the
/// scene's cases.
macro_rules! property_tests {
    ($($name:ident: $moving:literal on $fixed:literal with $cases:ident;)*) => {$(
        #[test]
        fn $name() {
            let s = scene($moving, $fixed);
            property(&s, &$cases(&s));
        }
    )*};
}

property_tests! {
    property_cube_corner: "cube_0.25" on "corner" with cube_corner_cases;
    property_peg_in_hole: "peg_square" on "block_with_hole" with peg_hole_cases;
    property_l_block_in_slot: "l_block" on "slot" with l_block_slot_cases;
    property_prism_on_table: "prism" on "table" with prism_table_cases;
}

#[test]
fn wrong_side_face_face_is_rejected() {
    let s = scene("cube_0.25", "corner");
    let c = cf(&s, "{face-face(top,floor)}");
    // The top face in the floor plane with the cube below the floor.
    let x = pose([0.5, 0.5, -H], id());
    let v = inequality_violations(&s, &c, &x).unwrap();
    assert!(
        v.iter().any(|v| matches!(
            v,
            Violation::Inequality {
                failure: PcFailure::NotAntiParallel { .. },
                ..
            }
        )),
        "{v:?}"
    );
    assert!(v.iter().any(|v| matches!(v, Violation::Penetration { .. })));
}

#[test]
fn equality_violation_is_reported() {
    let s = scene("cube_0.25", "corner");
    let c = cf(&s, "{face-face(bottom,floor)}");
    let v = check_compliance(&s, &c, &pose([0.5, 0.5, H + 0.01], id())).unwrap();
    assert!(
        v.iter().any(
            |v| matches!(v, Violation::Equality { residual, .. } if (residual - 0.01).abs() < 1e-9)
        ),
        "{v:?}"
    );
    assert!(v.iter().any(|v| matches!(
        v,
        Violation::OtherContacts { classified, .. } if classified.is_free()
    )));
}

#[test]
fn vertex_on_the_face_boundary_is_not_vertex_face() {
    // The cube balanced on a corner placed on the floor's concave edge with wall_x would
    // penetrate; use a fixed cube: the lowest vertex on the fixed top face's edge.
    let s = ContactScene::new(model("cube_0.25"), model("cube_0.25")).unwrap();
    let (rot, v) = balanced_on_corner(&s);
    let v = v.unwrap();
    let c = cf(&s, &format!("{{vertex-face(V{v},top)}}"));
    let inside = pose([0.0, 0.0, H + H * 3f64.sqrt()], rot);
    assert!(is_compliant(&s, &c, &inside).unwrap());
    let on_edge = pose([H, 0.0, H + H * 3f64.sqrt()], rot);
    let v = check_compliance(&s, &c, &on_edge).unwrap();
    assert!(
        v.iter().any(|v| matches!(
            v,
            Violation::Inequality {
                failure: PcFailure::OnFaceBoundary,
                ..
            }
        )),
        "{v:?}"
    );
    assert!(v.iter().any(|v| matches!(
        v,
        Violation::OtherContacts { degenerate, .. } if !degenerate.is_empty()
    )));
}

#[test]
fn penetration_is_a_violation() {
    let s = scene("cube_0.25", "corner");
    let c = cf(&s, "{face-face(bottom,floor)}");
    let x = pose([0.01, 0.5, H], id()); // through wall_x
    let v = inequality_violations(&s, &c, &x).unwrap();
    assert!(
        v.iter()
            .any(|v| matches!(v, Violation::Penetration { depth } if *depth > 0.1)),
        "{v:?}"
    );
    assert!(classify(&s, &x).unwrap().penetrates());
}

#[test]
fn extra_contact_is_a_violation() {
    let s = scene("cube_0.25", "corner");
    // In the corner, only one of the three face-face PCs asked for.
    let c = cf(&s, "{face-face(bottom,floor)}");
    let v = check_compliance(&s, &c, &pose([H, H, H], id())).unwrap();
    assert_eq!(v.len(), 1, "{v:?}");
    assert!(matches!(&v[0], Violation::OtherContacts { classified, .. } if classified.len() == 3));
}

#[test]
fn flat_edges_are_not_contact_features() {
    let s = scene("peg_square", "block_with_hole");
    // The peg's bottom across the flat edge between top_px and top_py: one face-face PC with
    // each trapezoid, no edge-edge or face-edge with the flat edge.
    let c = classify(&s, &pose([0.06, 0.06, 0.0], id())).unwrap();
    assert_eq!(
        c.cf,
        cf(&s, "{face-face(bottom,top_px), face-face(bottom,top_py)}")
    );
    assert!(!c.is_degenerate() && !c.penetrates());
    // The peg yawed 45° on top_px with its bottom/side_py edge lying exactly on that flat edge
    // (the diagonal y = x): absorbed by face-face(bottom, top_px) — no edge-face with top_py.
    let yaw = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 45f64.to_radians());
    let r = 0.025 * 2f64.sqrt();
    let x = pose([0.06 + r / 2.0, 0.06 - r / 2.0, 0.0], yaw);
    let c = classify(&s, &x).unwrap();
    assert!(
        c.is_exactly(&cf(&s, "{face-face(bottom,top_px)}")),
        "{}",
        c.cf
    );
    // Tilted about that edge (bottom lifted), the edge alone on the flat edge touches both
    // pieces: one edge-face PC with each, as a face across them has one face-face with each.
    let e = s.moving().edge_between_faces(0, 4).unwrap();
    let axis = Unit::new_normalize(yaw * Vector3::x());
    let tilt = UnitQuaternion::from_axis_angle(&axis, -0.3) * yaw;
    let on_edge = Vector3::new(0.06, 0.06, 0.0) - tilt * Vector3::new(0.0, 0.025, 0.0);
    let c = classify(&s, &pose([on_edge.x, on_edge.y, on_edge.z], tilt)).unwrap();
    assert!(
        c.is_exactly(&cf(
            &s,
            &format!("{{edge-face(E{e},top_px), edge-face(E{e},top_py)}}")
        )),
        "{} {:?} {:?}",
        c.cf,
        c.degenerate,
        c.penetration
    );
    // A PC naming a flat edge never holds.
    let b = s.fixed();
    let flat = (0..b.edges().len())
        .find(|&e| b.edges()[e].convexity() == crate::model::Convexity::Flat)
        .unwrap();
    let e = s
        .moving()
        .edge_between_faces(0, 3)
        .expect("peg bottom/side_px edge");
    let pc = cf(&s, &format!("{{edge-edge(E{e},E{flat})}}"));
    let v = inequality_violations(&s, &pc, &pose([0.06, 0.06, 0.0], id())).unwrap();
    assert!(v.iter().any(|v| matches!(
        v,
        Violation::Inequality {
            failure: PcFailure::NotAFeature,
            ..
        }
    )));
}

#[test]
fn peg_inserted_and_on_the_rim_classify() {
    let s = scene("peg_square", "block_with_hole");
    // Centred in the hole, touching nothing.
    let c = classify(&s, &pose([0.0, 0.0, -0.05], id())).unwrap();
    assert!(c.is_exactly(&ContactFormation::free()), "{}", c.cf);
    // Resting on the bottom of the hole is impossible (through-hole): the peg's bottom face at
    // the block's bottom plane touches nothing.
    let c = classify(&s, &pose([0.0, 0.0, -0.1], id())).unwrap();
    assert!(c.cf.is_free(), "{}", c.cf);
    // Off-centre on the rim across the hole's corner: two trapezoids.
    let c = classify(&s, &pose([0.03, 0.03, 0.0], id())).unwrap();
    assert_eq!(
        c.cf,
        cf(&s, "{face-face(bottom,top_px), face-face(bottom,top_py)}"),
        "{}",
        c.cf
    );
}

#[test]
fn bad_cf_is_an_error() {
    let s = scene("cube_0.25", "corner");
    let bogus = ContactFormation::new([crate::contact::PrincipalContact::new(
        crate::contact::PcKind::FaceFace,
        FeatureId::Face(99),
        FeatureId::Face(0),
    )
    .unwrap()]);
    assert!(matches!(
        check_compliance(&s, &bogus, &Pose::identity()),
        Err(SceneError::Contact(_))
    ));
    let nan = pose([0.0, f64::INFINITY, 0.0], id());
    assert_eq!(
        is_compliant(&s, &ContactFormation::free(), &nan),
        Err(SceneError::NonFinitePose)
    );
}

/// DESIGN §11's consistency check on every fixture case: 6 − rank of the constraint Jacobian
/// (the manifold dimension) equals dim(T) from the elementary contacts.
#[test]
fn manifold_dimension_equals_twist_dimension_from_ecs() {
    use crate::contact::elementary_contacts::elementary_contacts;
    use crate::task_generator::{MagnitudeSpec, Subspaces};
    let norms = MagnitudeSpec::paper_cube_corner().resolve().unwrap();
    let pairs = [
        ("cube_0.25", "corner"),
        ("peg_square", "block_with_hole"),
        ("l_block", "slot"),
        ("prism", "table"),
    ];
    let mut checked = 0;
    for (m, f) in pairs {
        let s = scene(m, f);
        let cases = match m {
            "cube_0.25" => cube_corner_cases(&s),
            "peg_square" => peg_hole_cases(&s),
            "l_block" => l_block_slot_cases(&s),
            _ => prism_table_cases(&s),
        };
        for case in cases {
            let ecs = elementary_contacts(&s, &case.cf, &case.pose).unwrap();
            let r = nalgebra::Point3::from(case.pose.translation.vector);
            let sub = Subspaces::from_contacts(&ecs, r, &norms.compliance_cholesky, 1e-6);
            let c = Constraints::new(&case.cf, s.moving(), s.fixed()).unwrap();
            assert_eq!(
                c.manifold_dimension(&case.pose).unwrap(),
                sub.dim_twist(),
                "{m}/{f} {}: {} ECs",
                case.cf,
                ecs.len()
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 6 + 4 + 3 + 4);
}

/// The kinds not covered above: face-vertex (a cube face on the corner model's outer box
/// corner), face-edge (a cube face on the prism's ridge) and edge-edge (a cube edge across a
/// fixed cube's top edge).
#[test]
fn property_face_vertex_face_edge_edge_edge() {
    // Face-vertex: the box corner (−0.1, −0.1, 1) of the corner model; the cube's bottom face
    // faces it along −(−1, −1, 1).
    let s = scene("cube_0.25", "corner");
    let q = s
        .fixed()
        .vertices()
        .iter()
        .position(|v| (v.position().coords - Vector3::new(-0.1, -0.1, 1.0)).norm() < 1e-12)
        .expect("outer box corner");
    let out = Vector3::new(-1.0, -1.0, 1.0).normalize();
    let rot = UnitQuaternion::rotation_between(&-Vector3::z(), &-out).unwrap();
    let centre = Vector3::new(-0.1, -0.1, 1.0) + out * H;
    let fv = small_case(
        cf(&s, &format!("{{face-vertex(bottom,V{q})}}")),
        pose([centre.x, centre.y, centre.z], rot),
    );
    property(&s, &[fv]);

    // Face-edge: the cube's bottom face lying on the prism's ridge (back ∩ slope).
    let s = ContactScene::new(model("cube_0.25"), model("prism")).unwrap();
    let ridge = named_edge(s.fixed(), "back", "slope");
    let fe = small_case(
        cf(&s, &format!("{{face-edge(bottom,E{ridge})}}")),
        pose([0.0, 0.0, 0.1 + H], id()),
    );
    property(&s, &[fe]);

    // Edge-edge: as in the classification test.
    let s = ContactScene::new(model("cube_0.25"), model("cube_0.25")).unwrap();
    let rot = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 20f64.to_radians())
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 45f64.to_radians());
    let t = Vector3::new(H, 0.0, H) - rot * Vector3::new(0.0, -H, -H);
    let (ea, eb) = (
        s.moving().edge_between_faces(0, 2).unwrap(),
        s.fixed().edge_between_faces(1, 3).unwrap(),
    );
    let ee = small_case(
        cf(&s, &format!("{{edge-edge(E{ea},E{eb})}}")),
        pose([t.x, t.y, t.z], rot),
    );
    property(&s, &[ee]);
}

/// The property test can fail: perturbations of 1 cm on a peg with 1 mm clearance mostly
/// project to penetrating poses, and the minimum feasible fraction catches it.
#[test]
#[should_panic(expected = "projected poses were feasible")]
fn property_test_fails_when_few_poses_are_feasible() {
    let s = scene("peg_square", "block_with_hole");
    let mut cases = peg_hole_cases(&s);
    cases.truncate(1);
    cases[0].amp_p = 0.01;
    cases[0].amp_r = 0.1;
    property(&s, &cases);
}
