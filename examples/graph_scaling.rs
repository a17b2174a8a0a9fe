//! Graph generation cost against the face count (issue 12), for profiling and instruction
//! counts: the cube in the corner (`cube`) or the n-gon prism seated in the corner (`N`, the
//! scene of the `graph/prism_corner/N` bench), generated once with the default options.
//! Prints the node and arc counts, the wall time, how often each oracle question was asked, and
//! a fingerprint of the node and arc sets (a hash of the sorted CF labels and label pairs): a
//! change that must not alter the graph must not alter it.
//!
//! ```text
//! cargo run --release --example graph_scaling -- cube 8 24
//! perf stat -e instructions target/release/examples/graph_scaling 8
//! ```

use std::cell::Cell;
use std::time::Instant;

use cfplan::contact::{ContactFormation, ContactScene, ElementaryContact, PrincipalContact};
use cfplan::graph::{ContactOracle, GraphOptions, Seed, generate};
use cfplan::model::Polyhedron;
use cfplan::se3::Pose;

fn model(name: &str) -> Polyhedron {
    let text = cfplan::task::BUILTIN_MODELS
        .iter()
        .find(|(n, _)| *n == name)
        .expect("a builtin model")
        .1;
    Polyhedron::from_json_str(text).expect("a valid builtin model")
}

/// The bench's prism: the regular `n`-gon (circumradius 0.125 m) extruded 0.25 m
/// ([`cfplan::model::regular_prism`]).
fn ngon_prism(n: usize) -> Polyhedron {
    cfplan::model::regular_prism(n, 0.125, 0.25).expect("a valid prism")
}

/// The scene's answers, with a count of each question.
struct Counting<'a> {
    scene: &'a ContactScene,
    classify: Cell<usize>,
    touching: Cell<usize>,
    ecs: Cell<usize>,
}

impl ContactOracle for Counting<'_> {
    fn moving(&self) -> &Polyhedron {
        self.scene.moving()
    }
    fn fixed(&self) -> &Polyhedron {
        self.scene.fixed()
    }
    fn classify(&self, pose: &Pose) -> Option<ContactFormation> {
        self.classify.set(self.classify.get() + 1);
        ContactOracle::classify(self.scene, pose)
    }
    fn classify_where(
        &self,
        pose: &Pose,
        wanted: &dyn Fn(&ContactFormation) -> bool,
    ) -> Option<ContactFormation> {
        self.classify.set(self.classify.get() + 1);
        self.scene.classify_where(pose, wanted)
    }
    fn distance_tolerance(&self) -> f64 {
        ContactOracle::distance_tolerance(self.scene)
    }
    fn touching_within(&self, pose: &Pose, tolerance: f64) -> Option<ContactFormation> {
        self.touching.set(self.touching.get() + 1);
        self.scene.touching_within(pose, tolerance)
    }
    fn elementary_contacts(
        &self,
        cf: &ContactFormation,
        pose: &Pose,
    ) -> Option<Vec<(PrincipalContact, Vec<ElementaryContact>)>> {
        self.ecs.set(self.ecs.get() + 1);
        ContactOracle::elementary_contacts(self.scene, cf, pose)
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let args = if args.is_empty() {
        vec!["cube".to_string(), "8".to_string()]
    } else {
        args
    };
    for arg in args {
        let (scene, seed) = if arg == "cube" {
            let scene = ContactScene::new(model("cube_0.25"), model("corner"));
            (scene, Pose::translation(0.125, 0.125, 0.125))
        } else {
            let n: usize = arg.parse().expect("`cube` or a face count");
            let apothem = 0.125 * (std::f64::consts::PI / n as f64).cos();
            let scene = ContactScene::new(ngon_prism(n), model("corner"));
            (scene, Pose::translation(apothem, apothem, 0.125))
        };
        let scene = scene.expect("a valid scene");
        let oracle = Counting {
            scene: &scene,
            classify: Cell::new(0),
            touching: Cell::new(0),
            ecs: Cell::new(0),
        };
        let started = Instant::now();
        // No time limit: under valgrind the default minute would cut the larger graphs short.
        let options = GraphOptions {
            max_duration_s: 1e6,
            ..GraphOptions::default()
        };
        let graph = generate(&oracle, &[Seed::Pose(seed)], &options, &mut |_| {}).expect("a graph");
        let elapsed = started.elapsed().as_secs_f64();
        let nodes = graph.node_count();
        let fingerprint = fingerprint(&graph, scene.moving(), scene.fixed());
        println!(
            "{arg}: {nodes} nodes, {} arcs{}, {:.3} s ({:.2} ms/node); classify {} touching_within {} ecs {} (per node {:.0} / {:.0}); graph fingerprint {fingerprint:016x}",
            graph.arc_count(),
            if graph.is_partial() { " (partial)" } else { "" },
            elapsed,
            1e3 * elapsed / nodes as f64,
            oracle.classify.get(),
            oracle.touching.get(),
            oracle.ecs.get(),
            oracle.classify.get() as f64 / nodes as f64,
            oracle.touching.get() as f64 / nodes as f64,
        );
    }
}

/// A hash of the graph's node set (labels) and arc set (label pairs), each sorted: equal for
/// graphs that are the same node for node and arc for arc, whatever their node order.
fn fingerprint(graph: &cfplan::graph::ContactStateGraph, a: &Polyhedron, b: &Polyhedron) -> u64 {
    use std::hash::{DefaultHasher, Hash, Hasher};
    let g = graph.graph();
    let label = |i: petgraph::graph::NodeIndex| g[i].cf.label(a, b);
    let mut nodes: Vec<String> = g.node_indices().map(label).collect();
    nodes.sort();
    let mut arcs: Vec<(String, String)> = g
        .edge_indices()
        .map(|e| {
            let (x, y) = g.edge_endpoints(e).expect("an arc's ends");
            let (x, y) = (label(x), label(y));
            if x < y { (x, y) } else { (y, x) }
        })
        .collect();
    arcs.sort();
    let mut h = DefaultHasher::new();
    nodes.hash(&mut h);
    arcs.hash(&mut h);
    h.finish()
}
