//! Tests of the model stage: fixtures, importers, topology, every validation error, and
//! invariance under rigid motion.

use std::path::PathBuf;

use approx::assert_relative_eq;
use nalgebra::{Point3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;

use super::*;
use crate::se3::Pose;

fn fixture_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("fixtures/models")
        .join(name)
}

fn fixture(name: &str) -> Polyhedron {
    Polyhedron::load(fixture_path(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn counts(p: &Polyhedron) -> (usize, usize, usize) {
    (p.vertices().len(), p.edges().len(), p.faces().len())
}

fn convexity_counts(p: &Polyhedron) -> (usize, usize, usize) {
    (
        p.count_edges(Convexity::Convex),
        p.count_edges(Convexity::Concave),
        p.count_edges(Convexity::Flat),
    )
}

/// Triangulates every face (a raw mesh as an exporter would write it).
fn triangulate(data: &PolyhedronData) -> PolyhedronData {
    let p = Polyhedron::from_data(data.clone(), &ModelOptions::for_import()).unwrap();
    PolyhedronData {
        vertices: data.vertices.clone(),
        faces: p.triangles().into_iter().map(|t| t.to_vec()).collect(),
        face_names: Default::default(),
    }
}

fn cube_data() -> PolyhedronData {
    fixture("cube_0.25.json").to_data()
}

fn err(data: PolyhedronData) -> ModelError {
    Polyhedron::new(data).expect_err("model should be rejected")
}

/// Checks the structural invariants every polyhedron must satisfy.
fn check_invariants(p: &Polyhedron) {
    for (f, face) in p.faces().iter().enumerate() {
        let m = face.vertices().len();
        assert_eq!(face.edges().len(), m);
        assert_relative_eq!(face.normal().norm(), 1.0, epsilon = 1e-12);
        for i in 0..m {
            let e = &p.edges()[face.edges()[i]];
            let (a, b) = (face.vertices()[i], face.vertices()[(i + 1) % m]);
            // The first face traverses the edge forwards, the second backwards.
            if e.faces()[0] == f {
                assert_eq!(e.vertices(), [a, b]);
            } else {
                assert_eq!(e.faces()[1], f);
                assert_eq!(e.vertices(), [b, a]);
            }
            assert!(p.vertices()[a].faces().contains(&f));
            assert!(face.signed_distance(&p.position(a)).abs() < 1e-9 * p.size().max(1.0) * 1e3);
        }
    }
    for (e, edge) in p.edges().iter().enumerate() {
        for v in edge.vertices() {
            assert!(p.vertices()[v].edges().contains(&e));
        }
        assert_ne!(edge.faces()[0], edge.faces()[1]);
    }
    // Euler characteristic: V − E + F = 2 · (shells) − 2 · (genus); at least sane parity.
    let (v, e, f) = counts(p);
    assert_eq!((v as i64 - e as i64 + f as i64) % 2, 0);
    let sum_area: f64 = p.faces().iter().map(|f| f.area()).sum();
    assert!(sum_area > 0.0 && p.volume() > 0.0);
}

#[test]
fn all_json_fixtures_load_and_validate() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fixtures/models");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) == Some("json") {
            let p = Polyhedron::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            check_invariants(&p);
            // Round trip through the JSON form.
            let json = serde_json::to_string(&p).unwrap();
            let back: Polyhedron = serde_json::from_str(&json).unwrap();
            assert_eq!(back, p);
            n += 1;
        }
    }
    assert!(n >= 8, "expected at least 8 JSON fixtures, found {n}");
}

#[test]
fn cube_geometry_and_topology() {
    let c = fixture("cube_0.25.json");
    assert_eq!(counts(&c), (8, 12, 6));
    assert_eq!(convexity_counts(&c), (12, 0, 0));
    assert!(c.is_convex());
    assert_relative_eq!(c.volume(), 0.25f64.powi(3), epsilon = 1e-15);
    assert_relative_eq!(c.centroid(), Point3::origin(), epsilon = 1e-15);
    assert_relative_eq!(c.size(), 0.25 * 3f64.sqrt(), epsilon = 1e-15);
    for f in c.faces() {
        assert_relative_eq!(f.area(), 0.0625, epsilon = 1e-15);
        assert_relative_eq!(f.offset(), 0.125, epsilon = 1e-15);
        assert_relative_eq!(
            f.centroid().coords,
            f.normal().into_inner() * 0.125,
            epsilon = 1e-15
        );
    }
    for e in c.edges() {
        assert_relative_eq!(
            e.dihedral_angle(),
            std::f64::consts::FRAC_PI_2,
            epsilon = 1e-12
        );
    }
    let top = c.feature("top").unwrap();
    assert_eq!(top, FeatureId::Face(1));
    assert_relative_eq!(
        c.faces()[1].normal().into_inner(),
        Vector3::z(),
        epsilon = 1e-15
    );
    assert_eq!(c.shells().len(), 1);
    let bb = c.bounding_box();
    assert_relative_eq!(bb.extents(), Vector3::repeat(0.25), epsilon = 1e-15);
}

#[test]
fn edge_numbering_follows_first_appearance() {
    let c = fixture("cube_0.25.json");
    // F0's edges are E0..E3 in loop order.
    assert_eq!(c.faces()[0].edges(), &[0, 1, 2, 3]);
    let mut seen = 0;
    for f in c.faces() {
        for &e in f.edges() {
            assert!(e <= seen, "edge E{e} appears before E{seen}");
            if e == seen {
                seen += 1;
            }
        }
    }
    assert_eq!(seen, 12);
}

#[test]
fn adjacency_queries() {
    let c = fixture("cube_0.25.json");
    let top = 1;
    let nb = c.face_neighbours(top);
    assert_eq!(nb.len(), 4);
    assert!(!nb.contains(&0) && !nb.contains(&top));
    let e = c.edge_between_faces(top, nb[0]).unwrap();
    assert_eq!(c.edges()[e].other_face(top), Some(nb[0]));
    let [a, b] = c.edges()[e].vertices();
    assert_eq!(c.edge_between(a, b), Some(e));
    assert_eq!(c.edge_between(b, a), Some(e));
    assert_eq!(c.edge_between_faces(0, 1), None);
    assert_relative_eq!(c.edge_length(e), 0.25, epsilon = 1e-15);
    let bd = c.boundary(FeatureId::Face(top));
    assert_eq!(bd.len(), 8);
    assert!(bd.contains(&FeatureId::Edge(e)) && bd.contains(&FeatureId::Vertex(a)));
    assert_eq!(
        c.boundary(FeatureId::Edge(e)),
        vec![FeatureId::Vertex(a), FeatureId::Vertex(b)]
    );
    assert!(c.boundary(FeatureId::Vertex(0)).is_empty());
    let cob = c.coboundary(FeatureId::Vertex(a));
    assert_eq!(cob.len(), 6, "a cube vertex has 3 edges and 3 faces");
    assert!(c.incident(FeatureId::Face(top), FeatureId::Vertex(a)));
    assert!(c.incident(FeatureId::Vertex(b), FeatureId::Edge(e)));
    assert!(!c.incident(FeatureId::Face(0), FeatureId::Face(1)));
    assert_eq!(c.features().count(), 26);
    assert_eq!(c.feature_label(FeatureId::Face(top)), "top");
    assert_eq!(c.edge_index().len(), 12);
}

#[test]
fn edges_and_vertices_named_by_their_faces() {
    let c = fixture("cube_0.25.json");
    // Every edge and vertex of the fully named cube has a label of face names that
    // resolves back to it.
    for id in c.features() {
        let label = c.feature_label(id);
        assert!(
            !label.starts_with('E') && !label.starts_with('V'),
            "{id}: {label}"
        );
        assert_eq!(c.feature(&label), Ok(id), "{label}");
    }
    let FeatureId::Edge(e) = c.feature("bottom/side_px").unwrap() else {
        panic!("an edge")
    };
    let [a, b] = c.edge_points(e);
    assert_relative_eq!(a.x, 0.125);
    assert_relative_eq!(b.z, -0.125);
    assert_eq!(c.feature("side_px/bottom"), c.feature("bottom/side_px"));
    let v = c.feature("bottom/side_px/side_py").unwrap();
    assert_eq!(c.feature("side_py/side_px/bottom"), Ok(v));
    // Clear errors: opposite faces, a face that does not exist, an edge among the parts.
    for bad in [
        "bottom/top",
        "bottom/nope",
        "bottom/E3",
        "bottom/side_px/side_nx",
    ] {
        let err = c.feature(bad).unwrap_err().to_string();
        assert!(
            err.contains(bad.split('/').next().unwrap()) || err.contains("nope"),
            "{err}"
        );
    }
    // A model without names keeps ids.
    let corner = fixture("corner.json");
    let unnamed = corner.edges().iter().position(|e| {
        e.faces()
            .iter()
            .any(|&f| corner.faces()[f].name().is_none())
    });
    if let Some(e) = unnamed {
        assert_eq!(corner.feature_label(FeatureId::Edge(e)), format!("E{e}"));
    }
}

#[test]
fn feature_lookup_by_id_and_name() {
    let corner = fixture("corner.json");
    for (name, n) in [
        ("floor", Vector3::z()),
        ("wall_x", Vector3::x()),
        ("wall_y", Vector3::y()),
    ] {
        let FeatureId::Face(f) = corner.feature(name).unwrap() else {
            panic!("{name} is not a face");
        };
        let face = &corner.faces()[f];
        assert_relative_eq!(face.normal().into_inner(), n, epsilon = 1e-15);
        assert_relative_eq!(face.offset(), 0.0, epsilon = 1e-15);
        assert_eq!(face.name(), Some(name));
    }
    assert_eq!(corner.feature("E20").unwrap(), FeatureId::Edge(20));
    assert_eq!(corner.feature("V13").unwrap(), FeatureId::Vertex(13));
    for bad in ["E21", "F9", "V14", "ceiling", "f0", ""] {
        let e = corner.feature(bad).unwrap_err();
        assert!(matches!(e, ModelError::UnknownFeature { .. }), "{bad}: {e}");
    }
    let msg = corner.feature("ceiling").unwrap_err().to_string();
    assert!(
        msg.contains("floor"),
        "message should list the names: {msg}"
    );
}

#[test]
fn mesh_imports_of_the_cube_match_its_json() {
    let json = fixture("cube_0.25.json");
    let mut normals: Vec<[i64; 3]> = json
        .faces()
        .iter()
        .map(|f| f.normal().into_inner().map(|x| x.round() as i64).into())
        .collect();
    normals.sort();
    for name in ["cube_0.25.obj", "cube_0.25.stl", "cube_0.25.off"] {
        let p = fixture(name);
        assert_eq!(counts(&p), (8, 12, 6), "{name}");
        assert_eq!(convexity_counts(&p), (12, 0, 0), "{name}");
        assert_relative_eq!(p.volume(), json.volume(), epsilon = 1e-12);
        let mut n: Vec<[i64; 3]> = p
            .faces()
            .iter()
            .map(|f| f.normal().into_inner().map(|x| x.round() as i64).into())
            .collect();
        n.sort();
        assert_eq!(n, normals, "{name}");
        for f in p.faces() {
            assert_eq!(f.vertices().len(), 4, "{name}: merged faces are squares");
        }
        check_invariants(&p);
    }
}

#[test]
fn binary_stl_import() {
    let json = fixture("cube_0.25.json");
    let tri = triangulate(&json.to_data());
    let v = |i: usize| {
        let c = tri.vertices[i];
        stl_io::Vertex::new([c[0] as f32, c[1] as f32, c[2] as f32])
    };
    let triangles: Vec<stl_io::Triangle> = tri
        .faces
        .iter()
        .map(|f| stl_io::Triangle {
            normal: stl_io::Normal::new([0.0, 0.0, 0.0]),
            vertices: [v(f[0]), v(f[1]), v(f[2])],
        })
        .collect();
    let mut bytes = Vec::new();
    stl_io::write_stl(&mut bytes, triangles.iter()).unwrap();
    let p = import::from_stl_bytes(&bytes, &ModelOptions::for_import()).unwrap();
    assert_eq!(counts(&p), (8, 12, 6));
    assert_relative_eq!(p.volume(), json.volume(), epsilon = 1e-12);
}

#[test]
fn l_block_has_one_concave_edge() {
    let l = fixture("l_block.json");
    assert_eq!(counts(&l), (12, 18, 8));
    assert_eq!(convexity_counts(&l), (17, 1, 0));
    assert!(!l.is_convex());
    let concave = l
        .edges()
        .iter()
        .find(|e| e.convexity() == Convexity::Concave)
        .unwrap();
    assert_relative_eq!(
        concave.dihedral_angle(),
        1.5 * std::f64::consts::PI,
        epsilon = 1e-12
    );
    let faces = concave.faces().map(|f| l.faces()[f].name().unwrap());
    assert!(faces.contains(&"inner_px") && faces.contains(&"inner_py"));
    // Area of the L (0.2·0.05 + 0.05·0.15) times the height 0.1.
    assert_relative_eq!(l.volume(), (0.01 + 0.0075) * 0.1, epsilon = 1e-15);
    // Triangulated, it merges back to the same solid.
    let m = import::from_mesh(&triangulate(&l.to_data()), &ModelOptions::for_import()).unwrap();
    assert_eq!(counts(&m), (12, 18, 8));
    assert_eq!(convexity_counts(&m), (17, 1, 0));
}

#[test]
fn block_with_hole_topology() {
    let b = fixture("block_with_hole.json");
    assert_eq!(counts(&b), (16, 32, 16));
    assert_eq!(convexity_counts(&b), (20, 4, 8));
    let (v, e, f) = counts(&b);
    assert_eq!(v as i64 - e as i64 + f as i64, 0, "genus 1");
    assert_relative_eq!(b.volume(), (0.04 - 0.052 * 0.052) * 0.1, epsilon = 1e-15);
    let hole = &b.faces()[b.face_by_name("hole_px").unwrap()];
    assert_relative_eq!(hole.normal().into_inner(), -Vector3::x(), epsilon = 1e-15);
    assert_relative_eq!(hole.offset(), -0.026, epsilon = 1e-15);
    // Triangulated and re-merged: the annuli cannot close into rings, so they stay split into
    // simple pieces joined by flat edges; the solid is the same.
    let m = import::from_mesh(&triangulate(&b.to_data()), &ModelOptions::for_import()).unwrap();
    check_invariants(&m);
    assert_relative_eq!(m.volume(), b.volume(), epsilon = 1e-12);
    assert_eq!(m.count_edges(Convexity::Concave), 4);
    assert_eq!(m.count_edges(Convexity::Convex), 20);
    assert!(m.count_edges(Convexity::Flat) >= 4);
    let (v, e, f) = counts(&m);
    assert_eq!(v, 16);
    assert_eq!(v as i64 - e as i64 + f as i64, 0);
    let up = m.faces().iter().filter(|f| f.normal().z > 0.5).count();
    assert!(
        (2..=8).contains(&up),
        "top annulus split into {up} simple faces"
    );
}

#[test]
fn environment_and_object_fixtures() {
    let corner = fixture("corner.json");
    assert_eq!(counts(&corner), (14, 21, 9));
    assert_eq!(convexity_counts(&corner), (18, 3, 0));
    assert_relative_eq!(corner.volume(), 1.1f64.powi(3) - 1.0, epsilon = 1e-12);
    let slot = fixture("slot.json");
    assert_eq!(counts(&slot), (16, 24, 10));
    assert_eq!(convexity_counts(&slot), (22, 2, 0));
    let floor = &slot.faces()[slot.face_by_name("slot_floor").unwrap()];
    assert_relative_eq!(floor.normal().into_inner(), Vector3::z(), epsilon = 1e-15);
    assert_relative_eq!(floor.offset(), -0.05, epsilon = 1e-15);
    let prism = fixture("prism.json");
    assert_eq!(counts(&prism), (6, 9, 5));
    assert!(prism.is_convex());
    assert_relative_eq!(prism.volume(), 0.005 * 0.1, epsilon = 1e-15);
    let peg = fixture("peg_square.json");
    assert_relative_eq!(peg.volume(), 0.05 * 0.05 * 0.15, epsilon = 1e-15);
    assert_relative_eq!(
        peg.centroid(),
        Point3::new(0.0, 0.0, 0.075),
        epsilon = 1e-15
    );
    let table = fixture("table.json");
    let top = &table.faces()[table.face_by_name("top").unwrap()];
    assert_relative_eq!(top.offset(), 0.0, epsilon = 1e-15);
    assert_relative_eq!(top.area(), 1.0, epsilon = 1e-15);
}

#[test]
fn several_shells_form_one_environment() {
    let a = cube_data();
    let mut data = a.clone();
    let n = a.vertices.len();
    data.vertices
        .extend(a.vertices.iter().map(|c| [c[0] + 1.0, c[1], c[2]]));
    data.faces.extend(
        a.faces
            .iter()
            .map(|f| f.iter().map(|i| i + n).collect::<Vec<_>>()),
    );
    let p = Polyhedron::new(data).unwrap();
    assert_eq!(p.shells().len(), 2);
    assert_eq!(counts(&p), (16, 24, 12));
    assert_relative_eq!(p.volume(), 2.0 * 0.25f64.powi(3), epsilon = 1e-15);
    assert_relative_eq!(p.centroid(), Point3::new(0.5, 0.0, 0.0), epsilon = 1e-12);
    assert!(!p.is_convex());
}

#[test]
fn merge_removes_straight_vertices_of_split_edges() {
    // A cube whose edge V0–V1 carries a midpoint shared by its two faces.
    let mut data = cube_data();
    data.face_names.clear();
    let (a, b) = (data.faces[0][0], data.faces[0][1]);
    let m = data.vertices.len();
    let (pa, pb) = (data.vertices[a], data.vertices[b]);
    data.vertices.push([
        (pa[0] + pb[0]) / 2.0,
        (pa[1] + pb[1]) / 2.0,
        (pa[2] + pb[2]) / 2.0,
    ]);
    for f in &mut data.faces {
        let k = f.len();
        for i in 0..k {
            let (u, w) = (f[i], f[(i + 1) % k]);
            if (u, w) == (a, b) || (u, w) == (b, a) {
                f.insert(i + 1, m);
                break;
            }
        }
    }
    // As given, the midpoint is a legal (straight) vertex.
    let raw = Polyhedron::new(data.clone()).unwrap();
    assert_eq!(counts(&raw), (9, 13, 6));
    // Imported, it is removed.
    let p = import::from_mesh(&triangulate(&data), &ModelOptions::for_import()).unwrap();
    assert_eq!(counts(&p), (8, 12, 6));
}

#[test]
fn polygonal_mesh_imports_unchanged() {
    // A mesh that already has polygonal faces (an OBJ with n-gons) has nothing to merge.
    let l = fixture("l_block.json").to_data();
    let p = import::from_mesh(&l, &ModelOptions::for_import()).unwrap();
    assert_eq!(
        counts(&p),
        (12, 18, 8),
        "nothing to merge in an exact L-block"
    );
}

// ---- every validation error ----------------------------------------------------------

#[test]
fn error_non_finite_coordinate() {
    let mut d = cube_data();
    d.vertices[3][1] = f64::NAN;
    assert!(matches!(
        err(d),
        ModelError::NonFiniteCoordinate { vertex: 3, .. }
    ));
}

#[test]
fn error_coordinate_too_large() {
    let mut d = cube_data();
    d.vertices[2][0] = 1e9;
    assert!(matches!(
        err(d),
        ModelError::CoordinateTooLarge { vertex: 2, .. }
    ));
}

#[test]
fn error_too_few_face_vertices() {
    let mut d = cube_data();
    d.faces[4] = vec![0, 1];
    assert_eq!(err(d), ModelError::TooFewFaceVertices { face: 4, count: 2 });
}

#[test]
fn error_vertex_index_out_of_range() {
    let mut d = cube_data();
    d.faces[2][1] = 99;
    let e = err(d);
    assert_eq!(
        e,
        ModelError::VertexIndexOutOfRange {
            face: 2,
            index: 99,
            vertex_count: 8
        }
    );
    assert!(e.to_string().contains("V0..V7"));
}

#[test]
fn error_repeated_face_vertex() {
    let mut d = cube_data();
    let v = d.faces[1][0];
    d.faces[1][2] = v;
    assert_eq!(
        err(d),
        ModelError::RepeatedFaceVertex { face: 1, vertex: v }
    );
}

#[test]
fn error_unused_vertex() {
    let mut d = cube_data();
    d.vertices.push([5.0, 5.0, 5.0]);
    assert_eq!(err(d), ModelError::UnusedVertex { vertex: 8 });
}

#[test]
fn error_degenerate_face() {
    let d = PolyhedronData {
        vertices: vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]],
        faces: vec![vec![0, 1, 2]],
        ..Default::default()
    };
    assert!(matches!(err(d), ModelError::DegenerateFace { face: 0, .. }));
}

#[test]
fn error_non_planar_face() {
    let mut d = cube_data();
    let v = d.faces[1][0]; // a top vertex
    d.vertices[v][2] += 1e-4;
    let e = err(d);
    assert!(matches!(e, ModelError::NonPlanarFace { .. }), "{e}");
    // A looser tolerance accepts it.
    let mut d = cube_data();
    d.vertices[v][2] += 1e-8;
    let options = ModelOptions {
        tolerances: Tolerances {
            planarity: 1e-6,
            ..Default::default()
        },
        ..Default::default()
    };
    assert!(Polyhedron::from_data(d.clone(), &options).is_ok());
    assert!(matches!(
        Polyhedron::new(d),
        Err(ModelError::NonPlanarFace { .. })
    ));
}

#[test]
fn error_self_intersecting_face() {
    let d = PolyhedronData {
        vertices: vec![
            [0.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],
        ],
        faces: vec![vec![0, 1, 2, 3]],
        ..Default::default()
    };
    assert!(matches!(
        err(d),
        ModelError::SelfIntersectingFace { face: 0, .. }
    ));
}

#[test]
fn error_open_edge() {
    let mut d = cube_data();
    d.face_names.clear();
    d.faces.pop();
    assert!(matches!(err(d), ModelError::OpenEdge { .. }));
}

#[test]
fn error_non_manifold_edge() {
    let mut d = cube_data();
    let (a, b) = (d.faces[0][0], d.faces[0][1]);
    d.vertices.push([0.0, -1.0, -1.0]);
    d.faces.push(vec![a, b, 8]);
    let e = err(d);
    assert!(
        matches!(&e, ModelError::NonManifoldEdge { faces, .. } if faces.len() == 3),
        "{e}"
    );
}

#[test]
fn error_inconsistent_orientation() {
    let mut d = cube_data();
    d.faces[3].reverse();
    let e = err(d);
    assert!(
        matches!(&e, ModelError::InconsistentOrientation { faces, .. } if faces.contains(&3)),
        "{e}"
    );
}

#[test]
fn error_folded_edge() {
    let d = PolyhedronData {
        vertices: vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        faces: vec![vec![0, 1, 2], vec![0, 2, 1]],
        ..Default::default()
    };
    assert!(matches!(err(d), ModelError::FoldedEdge { .. }));
}

fn tetra(offset: [f64; 3]) -> PolyhedronData {
    let o = offset;
    PolyhedronData {
        vertices: vec![
            [o[0], o[1], o[2]],
            [o[0] + 1.0, o[1], o[2]],
            [o[0], o[1] + 1.0, o[2]],
            [o[0], o[1], o[2] + 1.0],
        ],
        faces: vec![vec![0, 2, 1], vec![0, 1, 3], vec![0, 3, 2], vec![1, 2, 3]],
        ..Default::default()
    }
}

#[test]
fn error_non_manifold_vertex() {
    // Two tetrahedra touching at one vertex: `a` in the positive octant, `b` its point
    // reflection through the shared vertex V0 (faces reversed to stay outward).
    let a = tetra([0.0, 0.0, 0.0]);
    assert!(Polyhedron::new(a.clone()).is_ok());
    let b = PolyhedronData {
        vertices: a.vertices.iter().map(|c| [-c[0], -c[1], -c[2]]).collect(),
        faces: a
            .faces
            .iter()
            .map(|f| f.iter().rev().copied().collect())
            .collect(),
        ..Default::default()
    };
    assert!(
        Polyhedron::new(b.clone()).is_ok(),
        "the reflected tetrahedron is valid"
    );
    let mut d = a;
    d.vertices.extend(b.vertices[1..].iter().copied());
    d.faces.extend(b.faces.iter().map(|f| {
        f.iter()
            .map(|&i| if i == 0 { 0 } else { i + 3 })
            .collect::<Vec<_>>()
    }));
    assert_eq!(err(d), ModelError::NonManifoldVertex { vertex: 0, fans: 2 });
}

#[test]
fn error_inward_orientation() {
    let mut d = cube_data();
    for f in &mut d.faces {
        f.reverse();
    }
    assert!(matches!(
        err(d),
        ModelError::InwardOrientation { shell: 0, .. }
    ));
}

#[test]
fn error_zero_volume() {
    // A tetrahedron flattened to 1e-13 m: faces fine, (almost) no volume.
    let mut d = tetra([0.0, 0.0, 0.0]);
    d.vertices[3] = [0.3, 0.3, 1e-13];
    let options = ModelOptions {
        tolerances: Tolerances {
            flat_angle: 0.0,
            ..Default::default()
        },
        ..Default::default()
    };
    let e = Polyhedron::from_data(d, &options).unwrap_err();
    assert!(matches!(e, ModelError::ZeroVolume { shell: 0, .. }), "{e}");
}

#[test]
fn error_limits() {
    let with = |limits: ModelLimits| ModelOptions {
        limits,
        ..Default::default()
    };
    let limits = ModelLimits::default();
    let cases = [
        (
            ModelLimits {
                max_vertices: 7,
                ..limits
            },
            ModelError::TooManyVertices { count: 8, max: 7 },
        ),
        (
            ModelLimits {
                max_faces: 5,
                ..limits
            },
            ModelError::TooManyFaces { count: 6, max: 5 },
        ),
        (
            ModelLimits {
                max_face_vertices: 3,
                ..limits
            },
            ModelError::FaceTooLarge {
                face: 0,
                count: 4,
                max: 3,
            },
        ),
    ];
    for (small, expected) in cases {
        assert_eq!(
            Polyhedron::from_data(cube_data(), &with(small)).unwrap_err(),
            expected
        );
    }
    let small = with(ModelLimits {
        max_input_bytes: 10,
        ..limits
    });
    let json = serde_json::to_string(&cube_data()).unwrap();
    assert!(matches!(
        Polyhedron::from_json_str_with(&json, &small),
        Err(ModelError::InputTooLarge { .. })
    ));
    assert!(matches!(
        import::load_with(&fixture_path("cube_0.25.stl"), &small),
        Err(ModelError::InputTooLarge { .. })
    ));
    assert_eq!(err(PolyhedronData::default()), ModelError::Empty);
}

#[test]
fn error_face_names() {
    let mut d = cube_data();
    d.face_names.insert("lid".into(), 6);
    assert!(matches!(
        err(d),
        ModelError::FaceNameOutOfRange { face: 6, .. }
    ));
    let mut d = cube_data();
    d.face_names.clear();
    d.face_names.insert("F3".into(), 0);
    assert!(matches!(err(d), ModelError::InvalidFaceName { .. }));
    let mut d = cube_data();
    d.face_names.clear();
    d.face_names.insert(" ".into(), 0);
    assert!(matches!(err(d), ModelError::InvalidFaceName { .. }));
    let mut d = cube_data();
    d.face_names.insert("lid".into(), 1);
    assert!(matches!(
        err(d),
        ModelError::DuplicateFaceName { face: 1, .. }
    ));
}

#[test]
fn error_parse_and_files() {
    assert!(matches!(
        Polyhedron::from_json_str("{"),
        Err(ModelError::Parse { format: "JSON", .. })
    ));
    assert!(matches!(
        Polyhedron::from_json_str(r#"{"vertices": [], "faces": [], "face_name": {}}"#),
        Err(ModelError::Parse { .. })
    ));
    assert!(matches!(
        Polyhedron::from_json_str(r#"{"vertices": [[0,0]], "faces": []}"#),
        Err(ModelError::Parse { .. })
    ));
    assert!(matches!(
        Polyhedron::from_json_str(r#"{"vertices": [], "faces": [[-1, 0, 1]]}"#),
        Err(ModelError::Parse { .. })
    ));
    let o = ModelOptions::for_import();
    for bad in [
        "",
        "OFX\n",
        "OFF\n3\n",
        "OFF\n3 1 0\n0 0 0\n1 0 0\n",
        "OFF\n1 0 0\n0 x 0\n",
        "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n",
    ] {
        assert!(
            matches!(
                import::from_off_str(bad, &o),
                Err(ModelError::Parse { format: "OFF", .. })
            ),
            "{bad:?}"
        );
    }
    assert!(matches!(
        import::from_off_str("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", &o),
        Err(ModelError::VertexIndexOutOfRange { .. })
    ));
    assert!(matches!(
        import::from_off_str("OFF\n99999999 1 0\n", &o),
        Err(ModelError::TooManyVertices { .. })
    ));
    assert!(matches!(
        import::from_stl_bytes(b"solid x\n facet normal oops", &o),
        Err(ModelError::Parse { format: "STL", .. })
    ));
    assert!(import::from_stl_bytes(&[0u8; 7], &o).is_err());
    assert!(import::from_obj_str("v 0 0 0\nv 1 0 0\nf 1 2 9\n", &o).is_err());
    assert!(import::from_obj_str("", &o).is_err());
    assert!(matches!(
        Polyhedron::load("/nonexistent/x.json"),
        Err(ModelError::Io { .. })
    ));
    assert!(matches!(
        Polyhedron::load("model.ply"),
        Err(ModelError::UnknownFormat { .. })
    ));
}

#[test]
fn error_messages_name_the_element() {
    let mut d = cube_data();
    d.faces[3].reverse();
    let msg = err(d).to_string();
    assert!(
        msg.contains("F3") && msg.contains("counter-clockwise"),
        "{msg}"
    );
    let mut d = cube_data();
    d.face_names.clear();
    d.faces.pop();
    let msg = err(d).to_string();
    assert!(
        msg.contains("open") && msg.contains('E') && msg.contains("F"),
        "{msg}"
    );
}

#[test]
fn transformed_keeps_ids_and_moves_planes() {
    let c = fixture("cube_0.25.json");
    let pose = Pose::from_parts(
        Translation3::new(1.0, 2.0, 3.0),
        UnitQuaternion::from_euler_angles(0.0, 0.0, 0.3),
    );
    let t = c.transformed(&pose).unwrap();
    assert_eq!(counts(&t), counts(&c));
    assert_relative_eq!(t.centroid(), Point3::new(1.0, 2.0, 3.0), epsilon = 1e-12);
    let top = &t.faces()[1];
    assert_relative_eq!(top.offset(), 3.125, epsilon = 1e-12);
    assert_eq!(t.feature("top").unwrap(), FeatureId::Face(1));
}

fn arb_pose() -> impl Strategy<Value = Pose> {
    (
        prop::array::uniform3(-2.0f64..2.0),
        prop::array::uniform3(-std::f64::consts::PI..std::f64::consts::PI),
    )
        .prop_map(|(t, r)| {
            Pose::from_parts(
                Translation3::new(t[0], t[1], t[2]),
                UnitQuaternion::from_euler_angles(r[0], r[1], r[2]),
            )
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn rigid_motion_preserves_topology_and_volume(
        pose in arb_pose(),
        which in 0usize..5,
    ) {
        let name = ["cube_0.25.json", "l_block.json", "block_with_hole.json", "corner.json", "slot.json"][which];
        let p = fixture(name);
        let t = p.transformed(&pose).unwrap();
        prop_assert_eq!(counts(&t), counts(&p));
        prop_assert_eq!(convexity_counts(&t), convexity_counts(&p));
        prop_assert!((t.volume() - p.volume()).abs() <= 1e-12 * p.volume().max(1.0));
        let c = pose * p.centroid();
        prop_assert!((t.centroid() - c).norm() < 1e-12);
        for (a, b) in p.faces().iter().zip(t.faces()) {
            prop_assert!((pose * a.normal().into_inner() - b.normal().into_inner()).norm() < 1e-12);
            prop_assert!((a.area() - b.area()).abs() < 1e-12);
        }
        // The triangulated, moved mesh imports back to the same solid.
        let m = import::from_mesh(&triangulate(&t.to_data()), &ModelOptions::for_import()).unwrap();
        prop_assert!((m.volume() - p.volume()).abs() <= 1e-9);
        prop_assert_eq!(m.count_edges(Convexity::Concave), p.count_edges(Convexity::Concave));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Malformed input is an error, never a panic.
    #[test]
    fn parsers_do_not_panic(text in "(OFF|v|f|solid|facet|vertex|[0-9 .\\-\\n])*", bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        let o = ModelOptions::for_import();
        let _ = import::from_off_str(&text, &o);
        let _ = import::from_obj_str(&text, &o);
        let _ = import::from_stl_bytes(text.as_bytes(), &o);
        let _ = import::from_stl_bytes(&bytes, &o);
        let _ = Polyhedron::from_json_str(&text);
    }

    /// Random index soups over the cube's vertices are rejected or accepted, never a panic.
    #[test]
    fn random_faces_do_not_panic(faces in prop::collection::vec(prop::collection::vec(0usize..10, 0..6), 0..12)) {
        let mut d = cube_data();
        d.face_names.clear();
        d.faces = faces;
        let _ = Polyhedron::new(d.clone());
        let _ = import::from_mesh(&d, &ModelOptions::for_import());
    }
}
