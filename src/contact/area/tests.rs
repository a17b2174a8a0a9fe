//! Tests of the contacting areas (Fig. 2 counts, non-convex faces, degenerate inputs).

use super::*;

const TOL: f64 = 1e-9;

fn up() -> Unit<Vector3<f64>> {
    Vector3::z_axis()
}

/// A loop in the plane z = 0 from (x, y) pairs, in the given order.
fn poly(xy: &[(f64, f64)]) -> Vec<Point3<f64>> {
    xy.iter().map(|&(x, y)| Point3::new(x, y, 0.0)).collect()
}

/// Axis-aligned rectangle in z = 0, CCW about +z (an environment face seen from above).
fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<Point3<f64>> {
    poly(&[(x0, y0), (x1, y0), (x1, y1), (x0, y1)])
}

/// The same rectangle CW about +z: a moving object's bottom face (outward normal −z).
fn rect_down(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<Point3<f64>> {
    let mut r = rect(x0, y0, x1, y1);
    r.reverse();
    r
}

/// The L-shaped face [0,2]² minus the notch (1,2]×(1,2], CCW about +z.
fn l_face() -> Vec<Point3<f64>> {
    poly(&crate::geometry::test_shapes::L_XY)
}

/// The face-face area of two faces in the plane z = 0, fixed normal +z.
fn overlap(moving: Vec<Point3<f64>>, fixed: Vec<Point3<f64>>) -> ContactArea {
    face_face_area(&moving, &fixed, &up(), TOL).unwrap()
}

fn has_point(a: &ContactArea, x: f64, y: f64) -> bool {
    a.ecs
        .iter()
        .any(|ec| (ec.point - Point3::new(x, y, 0.0)).norm() < 1e-9)
}

/// Asserts that every `(x, y)` of `points` (in z = 0) is one of the area's EC points.
fn assert_has_points(a: &ContactArea, points: &[(f64, f64)]) {
    for &(x, y) in points {
        assert!(has_point(a, x, y), "no EC at ({x}, {y}): {:?}", a.ecs);
    }
}

fn normals_are(a: &ContactArea, n: Vector3<f64>) -> bool {
    a.ecs
        .iter()
        .all(|ec| (ec.normal.into_inner() - n).norm() < 1e-12)
}

/// Fig. 2: a square face of the object over a fixed face; the overlap is a triangle.
#[test]
fn fig2_three_ecs_triangle_overlap() {
    let fixed = poly(&[(0.0, 0.0), (2.0, 0.0), (0.0, 2.0)]);
    let a = overlap(rect_down(0.0, 0.0, 3.0, 3.0), fixed);
    assert_eq!(a.ecs.len(), 3);
    assert!((a.area() - 2.0).abs() < 1e-12);
    assert!(normals_are(&a, Vector3::z()));
}

/// Fig. 2: the square over a big square, offset: the overlap is a square → 4 ECs.
#[test]
fn fig2_four_ecs_square_offset_overlap() {
    let a = overlap(rect_down(1.0, 1.0, 3.0, 3.0), rect(0.0, 0.0, 2.0, 2.0));
    assert_eq!(a.ecs.len(), 4);
    assert!((a.area() - 1.0).abs() < 1e-12);
    assert_has_points(&a, &[(1.0, 1.0), (2.0, 1.0), (2.0, 2.0), (1.0, 2.0)]);
}

/// Fig. 2: a square face standing on its corner (|x| + |y| <= 1) under a wide moving
/// face [-2, 2]×[-0.5, 0.5]: the overlap is a hexagon with vertices (±1, 0), (±0.5, ±0.5).
#[test]
fn fig2_six_ecs_hexagon_overlap() {
    let diamond = poly(&[(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)]);
    let a = face_face_area(&rect_down(-2.0, -0.5, 2.0, 0.5), &diamond, &up(), TOL).unwrap();
    assert_eq!(a.ecs.len(), 6, "{:?}", a.shape);
    assert_has_points(
        &a,
        &[
            (1.0, 0.0),
            (0.5, 0.5),
            (-0.5, 0.5),
            (-1.0, 0.0),
            (-0.5, -0.5),
            (0.5, -0.5),
        ],
    );
    assert!((a.area() - 1.5).abs() < 1e-12);
    // Sanity check of the counting: a centred square [-0.75, 0.75]² gives an octagon.
    let a = face_face_area(&rect_down(-0.75, -0.75, 0.75, 0.75), &diamond, &up(), TOL).unwrap();
    assert_eq!(a.ecs.len(), 8);
}

/// The same offset-squares overlap in a tilted plane: 4 ECs on the plane, area 1.
#[test]
fn face_face_in_a_tilted_plane() {
    let rot = nalgebra::UnitQuaternion::from_euler_angles(0.3, -0.7, 1.1);
    let shift = Vector3::new(0.2, -0.4, 1.5);
    let map =
        |f: Vec<Point3<f64>>| -> Vec<Point3<f64>> { f.iter().map(|p| rot * p + shift).collect() };
    let n = Unit::new_normalize(rot * Vector3::z());
    let a = face_face_area(
        &map(rect_down(1.0, 1.0, 3.0, 3.0)),
        &map(rect(0.0, 0.0, 2.0, 2.0)),
        &n,
        TOL,
    )
    .unwrap();
    assert_eq!(a.ecs.len(), 4);
    assert!((a.area() - 1.0).abs() < 1e-12);
    let origin = rot * Point3::origin() + shift;
    for ec in &a.ecs {
        assert!((ec.point - origin).dot(&n).abs() < 1e-12);
        assert!((ec.normal.into_inner() - n.into_inner()).norm() < 1e-12);
    }
    let expected = rot * Point3::new(2.0, 2.0, 0.0) + shift;
    assert!(a.ecs.iter().any(|ec| (ec.point - expected).norm() < 1e-9));
}

#[test]
fn smaller_face_inside_bigger_face_gives_its_vertices() {
    let a = overlap(rect_down(1.0, 1.0, 2.0, 3.0), rect(0.0, 0.0, 4.0, 4.0));
    assert_eq!(a.ecs.len(), 4);
    assert_has_points(&a, &[(1.0, 1.0), (2.0, 1.0), (2.0, 3.0), (1.0, 3.0)]);
    // And the other way round: the fixed face is the small one.
    let a = overlap(rect_down(0.0, 0.0, 4.0, 4.0), rect(1.0, 1.0, 2.0, 3.0));
    assert_eq!(a.ecs.len(), 4);
}

#[test]
fn identical_faces_share_all_vertices() {
    let a = overlap(rect_down(0.0, 0.0, 1.0, 1.0), rect(0.0, 0.0, 1.0, 1.0));
    assert_eq!(a.ecs.len(), 4);
    assert!((a.area() - 1.0).abs() < 1e-12);
}

/// L-shaped fixed face, a square moving face [0.5,1.5]² covering the notch's corner:
/// the overlap is [0.5,1.5]² minus (1,1.5]²: an L hexagon with vertices
/// (0.5,0.5) (1.5,0.5) (1.5,1) (1,1) (1,1.5) (0.5,1.5) → 6 ECs.
#[test]
fn non_convex_l_face_with_square_over_the_notch() {
    let a = face_face_area(&rect_down(0.5, 0.5, 1.5, 1.5), &l_face(), &up(), TOL).unwrap();
    assert_eq!(a.ecs.len(), 6, "{:?}", a.shape);
    assert_has_points(
        &a,
        &[
            (0.5, 0.5),
            (1.5, 0.5),
            (1.5, 1.0),
            (1.0, 1.0),
            (1.0, 1.5),
            (0.5, 1.5),
        ],
    );
    assert!((a.area() - 0.75).abs() < 1e-12);
    // A wide moving face spanning both arms of the L across the notch: [0.5, 2]×[0.5, 2]
    // overlaps in (0.5..2)×(0.5..1) ∪ (0.5..1)×(0.5..2): again one L hexagon.
    let a = face_face_area(&rect_down(0.5, 0.5, 2.0, 2.0), &l_face(), &up(), TOL).unwrap();
    assert_eq!(a.ecs.len(), 6);
    assert!((a.area() - (1.5 * 0.5 + 0.5 * 1.0)).abs() < 1e-12);
}

/// A U-shaped moving face over a square: the overlap splits into two disjoint squares.
#[test]
fn non_convex_overlap_can_split_into_two_polygons() {
    let u_face = {
        let mut u = poly(&[
            (0.0, 0.0),
            (3.0, 0.0),
            (3.0, 3.0),
            (2.0, 3.0),
            (2.0, 1.0),
            (1.0, 1.0),
            (1.0, 3.0),
            (0.0, 3.0),
        ]);
        u.reverse();
        u
    };
    let a = face_face_area(&u_face, &rect(0.0, 2.0, 3.0, 4.0), &up(), TOL).unwrap();
    let AreaShape::Polygons(loops) = &a.shape else {
        panic!("expected polygons")
    };
    assert_eq!(loops.len(), 2);
    assert_eq!(a.ecs.len(), 8);
    assert!((a.area() - 2.0).abs() < 1e-12);
}

#[test]
fn no_overlap_and_corner_touch_are_empty() {
    let fixed = rect(0.0, 0.0, 1.0, 1.0);
    let far = face_face_area(&rect_down(2.0, 2.0, 3.0, 3.0), &fixed, &up(), TOL).unwrap();
    assert!(far.is_empty() && far.ecs.is_empty());
    let corner = face_face_area(&rect_down(1.0, 1.0, 2.0, 2.0), &fixed, &up(), TOL).unwrap();
    assert!(corner.is_empty());
    let side = face_face_area(&rect_down(1.0, 0.0, 2.0, 1.0), &fixed, &up(), TOL).unwrap();
    assert!(side.is_empty());
    assert_eq!(side.area(), 0.0);
}

#[test]
fn degenerate_inputs_are_errors_not_panics() {
    let fixed = rect(0.0, 0.0, 1.0, 1.0);
    let line = poly(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)]);
    assert_eq!(
        face_face_area(&line, &fixed, &up(), TOL),
        Err(AreaError::DegeneratePolygon)
    );
    assert!(face_face_area(&[], &fixed, &up(), TOL).is_err());
    assert!(face_face_area(&fixed, &fixed, &up(), f64::NAN).is_err());
    let p = Point3::origin();
    assert_eq!(
        edge_face_area((p, p), &fixed, &up(), TOL),
        Err(AreaError::DegenerateEdge)
    );
}

#[test]
fn edge_crossing_a_square_gives_two_ecs() {
    let e = (Point3::new(-1.0, 0.5, 0.0), Point3::new(2.0, 0.5, 0.0));
    let a = edge_face_area(e, &rect(0.0, 0.0, 1.0, 1.0), &up(), TOL).unwrap();
    assert_eq!(a.ecs.len(), 2);
    assert!(has_point(&a, 0.0, 0.5) && has_point(&a, 1.0, 0.5));
    assert!((a.length() - 1.0).abs() < 1e-12);
    assert!(normals_are(&a, Vector3::z()));
    // An edge inside the face keeps its own end points.
    let e = (Point3::new(0.2, 0.5, 0.0), Point3::new(0.7, 0.5, 0.0));
    let a = edge_face_area(e, &rect(0.0, 0.0, 1.0, 1.0), &up(), TOL).unwrap();
    assert!(has_point(&a, 0.2, 0.5) && has_point(&a, 0.7, 0.5));
}

#[test]
fn edge_across_the_l_notch_gives_two_segments() {
    // The line x + y = 2.5 crosses both arms of the L: it enters the upper arm at
    // (0.5, 2), leaves it at (1, 1.5) into the notch, re-enters the right arm at (1.5, 1)
    // and leaves at (2, 0.5): two sub-segments, four ECs.
    let e = (Point3::new(-0.5, 3.0, 0.0), Point3::new(3.0, -0.5, 0.0));
    let a = edge_face_area(e, &l_face(), &up(), TOL).unwrap();
    let AreaShape::Segments(segs) = &a.shape else {
        panic!("expected segments")
    };
    assert_eq!(segs.len(), 2);
    assert_eq!(a.ecs.len(), 4);
    assert_has_points(&a, &[(0.5, 2.0), (1.0, 1.5), (1.5, 1.0), (2.0, 0.5)]);
}

#[test]
fn edge_along_the_face_boundary_is_in_contact() {
    let e = (Point3::new(-1.0, 0.0, 0.0), Point3::new(0.5, 0.0, 0.0));
    let a = edge_face_area(e, &rect(0.0, 0.0, 1.0, 1.0), &up(), TOL).unwrap();
    assert_eq!(a.ecs.len(), 2);
    assert!((a.length() - 0.5).abs() < 1e-12);
    // Touching only at a corner point → empty.
    let e = (Point3::new(-1.0, 1.0, 0.0), Point3::new(0.0, 2.0, 0.0));
    let a = edge_face_area(e, &rect(0.0, 0.0, 1.0, 1.0), &up(), TOL).unwrap();
    assert!(a.is_empty());
}

#[test]
fn face_edge_uses_the_negated_moving_normal() {
    // The object's bottom face (outward −z) at z = 0 over an environment edge.
    let face = rect_down(0.0, 0.0, 1.0, 1.0);
    let n = -Vector3::z_axis();
    let e = (Point3::new(0.5, -1.0, 0.0), Point3::new(0.5, 3.0, 0.0));
    let a = face_edge_area(&face, &n, e, TOL).unwrap();
    assert_eq!(a.ecs.len(), 2);
    assert!(normals_are(&a, Vector3::z()));
    assert!(has_point(&a, 0.5, 0.0) && has_point(&a, 0.5, 1.0));
}

#[test]
fn point_contacts() {
    let v = Point3::new(1.0, 2.0, 0.0);
    let a = vertex_face_ec(v, &up()).unwrap();
    assert_eq!(a.ecs.len(), 1);
    assert_eq!(a.ecs[0].normal.into_inner(), Vector3::z());
    let a = face_vertex_ec(v, &(-Vector3::z_axis())).unwrap();
    assert_eq!(a.ecs[0].normal.into_inner(), Vector3::z());
    assert_eq!(a.shape, AreaShape::Point(v));
}

#[test]
fn edge_edge_normal_follows_the_hint() {
    // Fixed edge: the top ridge of a wedge along x at z = 0 (adjacent face normals
    // (0, ±1, 1)/√2 sum to +z). Moving edge along y, 1e-12 above.
    let fixed = (Point3::new(-1.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0));
    let moving = (Point3::new(0.25, -1.0, 0.0), Point3::new(0.25, 1.0, 0.0));
    let hint = Vector3::new(0.0, 1.0, 1.0) + Vector3::new(0.0, -1.0, 1.0);
    let a = edge_edge_ec(moving, fixed, &hint).unwrap();
    assert_eq!(a.ecs.len(), 1);
    assert!((a.ecs[0].normal.into_inner() - Vector3::z()).norm() < 1e-12);
    assert!((a.ecs[0].point - Point3::new(0.25, 0.0, 0.0)).norm() < 1e-12);
    // Swapping the moving edge's direction flips u × w, but the hint restores +z.
    let a = edge_edge_ec((moving.1, moving.0), fixed, &hint).unwrap();
    assert!((a.ecs[0].normal.into_inner() - Vector3::z()).norm() < 1e-12);
    // A hint pointing down orients the normal down.
    let a = edge_edge_ec(moving, fixed, &-hint).unwrap();
    assert!((a.ecs[0].normal.into_inner() + Vector3::z()).norm() < 1e-12);
    // Skew edges: the EC is at the midpoint of the closest points.
    let lifted = (
        Point3::new(0.25, -1.0, 0.002),
        Point3::new(0.25, 1.0, 0.002),
    );
    let a = edge_edge_ec(lifted, fixed, &hint).unwrap();
    assert!((a.ecs[0].point - Point3::new(0.25, 0.0, 0.001)).norm() < 1e-12);
}

#[test]
fn edge_edge_degenerate_cases() {
    let fixed = (Point3::new(-1.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0));
    let parallel = (Point3::new(-1.0, 0.0, 1.0), Point3::new(1.0, 0.0, 1.0));
    assert_eq!(
        edge_edge_ec(parallel, fixed, &Vector3::z()),
        Err(AreaError::ParallelEdges)
    );
    let moving = (Point3::new(0.0, -1.0, 0.0), Point3::new(0.0, 1.0, 0.0));
    assert_eq!(
        edge_edge_ec(moving, fixed, &Vector3::x()),
        Err(AreaError::AmbiguousOrientation)
    );
    let p = Point3::origin();
    assert_eq!(
        edge_edge_ec((p, p), fixed, &Vector3::z()),
        Err(AreaError::DegenerateEdge)
    );
}
