//! Graph generation on the fixtures: witnesses, evidence, Table 1 kinds, symmetry, peg-in-hole.

use std::sync::LazyLock;

use nalgebra::{Translation3, UnitQuaternion};

use super::*;
use crate::contact::{ContactFormation, ContactScene, PcKind};
use crate::model::{FeatureId, Polyhedron};
use crate::se3::Pose;

fn model(name: &str) -> Polyhedron {
    Polyhedron::load(format!(
        "{}/fixtures/models/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

struct Fixture {
    scene: ContactScene,
    graph: ContactStateGraph,
}

/// The graph generated from one seed pose of `moving` against `fixed`.
fn fixture(moving: &str, fixed: &str, x: Pose, options: &GraphOptions) -> Fixture {
    let scene = ContactScene::new(model(moving), model(fixed)).unwrap();
    let graph = generate(&scene, &[Seed::Pose(x)], options, &mut |_| {}).unwrap();
    Fixture { scene, graph }
}

/// The cube in the corner, generated from CF1 (generated once for all tests).
static CUBE_CORNER: LazyLock<Fixture> = LazyLock::new(|| {
    let x = Pose::from_parts(
        Translation3::new(0.125, 0.125, 0.125),
        UnitQuaternion::identity(),
    );
    fixture("cube_0.25", "corner", x, &GraphOptions::default())
});

/// The peg inserted in the hole against two walls (1 mm clearance per side).
static PEG_IN_HOLE: LazyLock<Fixture> = LazyLock::new(|| {
    let x = Pose::translation(-0.001, -0.001, -0.05);
    fixture("peg_square", "block_with_hole", x, &GraphOptions::default())
});

/// The prism on the table and the L-block lying across the slot's groove.
fn small_fixture(moving: &str, fixed: &str, x: Pose) -> Fixture {
    let options = GraphOptions {
        max_nodes: 300,
        ..GraphOptions::default()
    };
    fixture(moving, fixed, x, &options)
}

fn signature(cf: &ContactFormation) -> String {
    let mut kinds: Vec<&str> = cf.iter().map(|p| p.kind().as_str()).collect();
    kinds.sort();
    kinds.join("+")
}

/// Every node's witness is classified as exactly its CF; every arc's evidence starts at one
/// end's CF, ends at the other's and passes only through those two.
fn check_witnesses_and_evidence(f: &Fixture) {
    let g = f.graph.graph();
    assert!(f.graph.node_count() > 1);
    for (_, n) in f.graph.nodes() {
        assert_eq!(
            ContactOracle::classify(&f.scene, &n.witness).as_ref(),
            Some(&n.cf)
        );
    }
    for e in g.edge_indices() {
        let (a, b) = g.edge_endpoints(e).unwrap();
        let (ca, cb) = (&g[a].cf, &g[b].cf);
        let poses: Vec<Pose> = g[e].evidence.iter().map(|p| p.to_pose().unwrap()).collect();
        let classes: Vec<ContactFormation> = poses
            .iter()
            .map(|x| ContactOracle::classify(&f.scene, x).expect("evidence pose is valid"))
            .collect();
        assert!(classes.iter().all(|c| c == ca || c == cb));
        let (first, last) = (&classes[0], classes.last().unwrap());
        assert!((first == ca && last == cb) || (first == cb && last == ca));
    }
}

#[test]
fn cube_corner_graph_holds_every_table_1_kind() {
    let f = &*CUBE_CORNER;
    let kinds: std::collections::BTreeSet<String> =
        f.graph.nodes().map(|(_, n)| signature(&n.cf)).collect();
    for k in [
        "face-face+face-face+face-face",
        "face-face+face-face",
        "edge-face+edge-face",
        "edge-face",
        "face-face",
    ] {
        assert!(kinds.contains(k), "no {k} node");
    }
    assert!(!f.graph.is_partial());
    // dim(W)/dim(T) per kind, from the constraint Jacobian at the witness.
    for (_, n) in f.graph.nodes() {
        let expect = match signature(&n.cf).as_str() {
            "face-face+face-face+face-face" => Some(0),
            "face-face+face-face" => Some(1),
            "edge-face+edge-face" => Some(2),
            "edge-face" => Some(4),
            "face-face" => Some(3),
            _ => None,
        };
        if let Some(t) = expect {
            assert_eq!(n.dim_twist, t, "{}", n.cf);
        }
    }
}

#[test]
fn cube_corner_witnesses_and_evidence_check_out() {
    check_witnesses_and_evidence(&CUBE_CORNER);
}

/// The corner's three-fold symmetry (x → y → z → x, with the cube's faces relabelled the same
/// way) maps every CF of the graph to a CF; the images must be nodes too, and the node counts
/// per PC signature are multiples of three except for the CFs the symmetry fixes.
#[test]
fn cube_corner_graph_is_symmetric_under_the_corners_three_fold_symmetry() {
    let f = &*CUBE_CORNER;
    let p = nalgebra::Matrix3::new(0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    let s = Pose::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(p)),
    );
    let mut missing = Vec::new();
    // Per PC signature: (nodes, nodes fixed by the symmetry).
    let mut counts: std::collections::BTreeMap<String, (usize, usize)> = Default::default();
    for (_, n) in f.graph.nodes() {
        let image = ContactOracle::classify(&f.scene, &(s * n.witness * s.inverse()))
            .expect("the image of a valid pose is valid");
        let entry = counts.entry(signature(&n.cf)).or_default();
        entry.0 += 1;
        if image == n.cf {
            entry.1 += 1;
        }
        if f.graph.node(&image).is_none() {
            missing.push(format!(
                "{} → {}",
                n.cf.label(f.scene.moving(), f.scene.fixed()),
                image.label(f.scene.moving(), f.scene.fixed())
            ));
        }
    }
    assert!(
        missing.is_empty(),
        "{} of {} images missing: {missing:#?}",
        missing.len(),
        f.graph.node_count()
    );
    // The symmetry has order three, so its orbits have one or three CFs.
    for (sig, (nodes, fixed)) in &counts {
        assert_eq!(
            (nodes - fixed) % 3,
            0,
            "{sig}: {nodes} nodes, {fixed} fixed"
        );
    }
    let fixed_points: usize = counts.values().map(|c| c.1).sum();
    assert!(
        fixed_points >= 2,
        "free space and CF1 are fixed by the symmetry"
    );
    // The symmetry fixes no face or edge of the cube, so a fixed CF has a multiple of three PCs.
    for (sig, (_, fixed)) in &counts {
        if *fixed > 0 {
            assert!(
                sig.is_empty() || (sig.matches('+').count() + 1) % 3 == 0,
                "{sig} fixed"
            );
        }
    }
}

#[test]
fn generation_is_deterministic_for_a_seed() {
    let f = &*CUBE_CORNER;
    let again = generate(
        &f.scene,
        &[Seed::Pose(
            f.graph.graph()[petgraph::graph::NodeIndex::new(0)].witness,
        )],
        &GraphOptions::default(),
        &mut |_| {},
    )
    .unwrap();
    let a: Vec<_> = f.graph.nodes().map(|(_, n)| n.cf.clone()).collect();
    let b: Vec<_> = again.nodes().map(|(_, n)| n.cf.clone()).collect();
    assert_eq!(a, b);
    assert_eq!(f.graph.arc_count(), again.arc_count());
}

#[test]
fn limits_stop_generation_with_a_partial_flag() {
    let f = &*CUBE_CORNER;
    let options = GraphOptions {
        max_nodes: 10,
        ..GraphOptions::default()
    };
    let mut calls = 0;
    let g = generate(
        &f.scene,
        &[Seed::Pose(
            f.graph.graph()[petgraph::graph::NodeIndex::new(0)].witness,
        )],
        &options,
        &mut |_| calls += 1,
    )
    .unwrap();
    assert!(g.is_partial());
    assert!(g.node_count() <= 10);
    assert!(calls > 0, "progress was reported");
}

#[test]
fn peg_in_hole_connects_the_inserted_cf_to_single_rim_contacts() {
    let f = &*PEG_IN_HOLE;
    check_witnesses_and_evidence(f);
    let hole = f.scene.fixed();
    let is_rim_edge = |id: FeatureId| match id {
        FeatureId::Edge(e) => {
            let names: Vec<&str> = hole.edges()[e]
                .faces()
                .iter()
                .filter_map(|&fc| hole.faces()[fc].name())
                .collect();
            names.iter().any(|n| n.starts_with("hole_"))
                && names.iter().any(|n| n.starts_with("top_"))
        }
        _ => false,
    };
    let start = f
        .graph
        .node(&f.graph.graph()[petgraph::graph::NodeIndex::new(0)].cf)
        .unwrap();
    let rim: Vec<_> = f
        .graph
        .nodes()
        .filter(|(_, n)| n.cf.len() == 1 && n.cf.iter().all(|pc| is_rim_edge(pc.fixed())))
        .map(|(i, _)| i)
        .collect();
    assert!(!rim.is_empty(), "no single-contact CF at the rim");
    assert!(
        rim.iter()
            .any(|&r| petgraph::algo::has_path_connecting(f.graph.graph(), start, r, None)),
        "the inserted CF does not reach a rim contact"
    );
    assert!(
        f.graph
            .nodes()
            .any(|(_, n)| n.cf.iter().any(|p| p.kind() == PcKind::FaceEdge))
    );
}

#[test]
fn prism_and_l_block_fixtures_produce_graphs() {
    let prism = small_fixture("prism", "table", Pose::translation(0.0, 0.0, 0.0));
    check_witnesses_and_evidence(&prism);
    // The L-block lying across the groove, its bottom on both top faces.
    let l = small_fixture("l_block", "slot", Pose::translation(-0.1, -0.05, 0.0));
    check_witnesses_and_evidence(&l);
}
