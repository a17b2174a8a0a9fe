//! Tests of the penetration test: touching is not penetration, overlaps are found with their
//! depth, for convex and non-convex solids.

use super::*;
use nalgebra::{Translation3, UnitQuaternion};

const TOL: f64 = 1e-6;

/// A box `[lo, hi]` with 8 vertices and 6 CCW (outward) quads.
fn cuboid(lo: [f64; 3], hi: [f64; 3]) -> PenetrationSolid {
    let v = |x: usize, y: usize, z: usize| {
        Point3::new([lo[0], hi[0]][x], [lo[1], hi[1]][y], [lo[2], hi[2]][z])
    };
    let vertices = vec![
        v(0, 0, 0),
        v(1, 0, 0),
        v(1, 1, 0),
        v(0, 1, 0),
        v(0, 0, 1),
        v(1, 0, 1),
        v(1, 1, 1),
        v(0, 1, 1),
    ];
    let faces = vec![
        vec![0, 3, 2, 1], // bottom, −z
        vec![4, 5, 6, 7], // top, +z
        vec![0, 1, 5, 4], // −y
        vec![1, 2, 6, 5], // +x
        vec![2, 3, 7, 6], // +y
        vec![3, 0, 4, 7], // −x
    ];
    PenetrationSolid::new(vertices, &faces).unwrap()
}

/// A union of grid cells: `filled(i, j, k)` says whether cell
/// `[xs[i], xs[i+1]] × [ys[j], ys[j+1]] × [zs[k], zs[k+1]]` is solid. Emits one outward
/// quad per cell face between a solid and an empty cell (closed and oriented by
/// construction; the caller avoids edge-only contacts between cells).
fn grid_solid(axes: [&[f64]; 3], filled: impl Fn(usize, usize, usize) -> bool) -> PenetrationSolid {
    let n = [axes[0].len() - 1, axes[1].len() - 1, axes[2].len() - 1];
    let is = |c: [isize; 3]| {
        (0..3).all(|k| c[k] >= 0 && (c[k] as usize) < n[k])
            && filled(c[0] as usize, c[1] as usize, c[2] as usize)
    };
    let mut vertices = Vec::new();
    let mut index: HashMap<[usize; 3], usize> = HashMap::new();
    let mut vid = |g: [usize; 3], vertices: &mut Vec<Point3<f64>>| {
        *index.entry(g).or_insert_with(|| {
            vertices.push(Point3::new(axes[0][g[0]], axes[1][g[1]], axes[2][g[2]]));
            vertices.len() - 1
        })
    };
    let mut faces = Vec::new();
    for i in 0..n[0] {
        for j in 0..n[1] {
            for k in 0..n[2] {
                let c = [i as isize, j as isize, k as isize];
                if !is(c) {
                    continue;
                }
                for a in 0..3 {
                    for side in [0usize, 1] {
                        let mut nb = c;
                        nb[a] += if side == 1 { 1 } else { -1 };
                        if is(nb) {
                            continue;
                        }
                        let (b, cc) = ((a + 1) % 3, (a + 2) % 3);
                        let corner = |u: usize, w: usize| {
                            let mut g = [i, j, k];
                            g[a] += side;
                            g[b] += u;
                            g[cc] += w;
                            g
                        };
                        let mut quad = vec![corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)];
                        if side == 0 {
                            quad.reverse();
                        }
                        faces.push(quad.into_iter().map(|g| vid(g, &mut vertices)).collect());
                    }
                }
            }
        }
    }
    PenetrationSolid::new(vertices, &faces).unwrap()
}

fn at(x: f64, y: f64, z: f64) -> Pose {
    Pose::from_parts(Translation3::new(x, y, z), UnitQuaternion::identity())
}

fn id() -> Pose {
    Pose::identity()
}

/// A 0.1 m cube with its bottom face at z = 0, centred in x and y.
fn cube() -> PenetrationSolid {
    cuboid([-0.05, -0.05, 0.0], [0.05, 0.05, 0.1])
}

fn slab() -> PenetrationSolid {
    cuboid([-1.0, -1.0, -0.1], [1.0, 1.0, 0.0])
}

#[test]
fn cube_resting_on_a_slab_does_not_penetrate() {
    let p = penetration_depth(&cube(), &id(), &slab(), &id(), TOL);
    assert!(!p.penetrates, "{p:?}");
    // Also resting rotated about the vertical and near the slab's edge.
    let yawed = Pose::from_parts(
        Translation3::new(0.9, 0.3, 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.4),
    );
    assert!(!penetration_depth(&cube(), &yawed, &slab(), &id(), TOL).penetrates);
    // Lifted clear.
    assert!(!penetration_depth(&cube(), &at(0.0, 0.0, 0.01), &slab(), &id(), TOL).penetrates);
}

#[test]
fn cube_lowered_one_millimetre_penetrates_one_millimetre() {
    let p = penetration_depth(&cube(), &at(0.0, 0.0, -1e-3), &slab(), &id(), TOL);
    assert!(p.penetrates);
    assert!((p.depth - 1e-3).abs() < 1e-9, "{p:?}");
    let w = p.witness.unwrap();
    assert!(w.z <= 0.0 && w.z >= -1e-3 - 1e-12);
    // Within the tolerance: still touching.
    let p = penetration_depth(&cube(), &at(0.0, 0.0, -0.5 * TOL), &slab(), &id(), TOL);
    assert!(!p.penetrates);
}

#[test]
fn tilted_cube_resting_on_an_edge() {
    // Rotated 30° about y, lifted so its lowest edge lies on the slab's top face.
    let rot = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 30f64.to_radians());
    let c = cube();
    let lowest = c
        .vertices()
        .iter()
        .map(|v| (rot * v).z)
        .fold(f64::INFINITY, f64::min);
    let pose = Pose::from_parts(Translation3::new(0.0, 0.0, -lowest), rot);
    assert!(!penetration_depth(&c, &pose, &slab(), &id(), TOL).penetrates);
    let sunk = Pose::from_parts(Translation3::new(0.0, 0.0, -lowest - 2e-3), rot);
    let p = penetration_depth(&c, &sunk, &slab(), &id(), TOL);
    assert!(p.penetrates);
    assert!((p.depth - 2e-3).abs() < 1e-9, "{p:?}");
}

/// Floor z ∈ [−1, 0] and two walls x ∈ [−1, 0], y ∈ [−1, 0] up to z = 1: a 2 m cube minus
/// the octant x, y, z > 0, i.e. a concave corner at the origin.
fn corner() -> PenetrationSolid {
    let ax: &[f64] = &[-1.0, 0.0, 1.0];
    grid_solid([ax, ax, ax], |i, j, k| k == 0 || i == 0 || j == 0)
}

#[test]
fn cube_in_a_concave_corner_touching_three_walls() {
    let c = cuboid([0.0; 3], [0.1; 3]);
    let env = corner();
    assert!(!penetration_depth(&c, &id(), &env, &id(), TOL).penetrates);
    let p = penetration_depth(&c, &at(-5e-4, 0.0, 0.0), &env, &id(), TOL);
    assert!(p.penetrates);
    assert!((p.depth - 5e-4).abs() < 1e-9, "{p:?}");
}

/// An L-shaped block by hand: profile [0,2]² minus the notch (1,2]², extruded over
/// z ∈ [0, 1]; its top and bottom faces are non-convex L polygons.
fn l_block() -> PenetrationSolid {
    let xy = crate::geometry::test_shapes::L_XY;
    let mut vertices: Vec<Point3<f64>> = xy.iter().map(|&(x, y)| Point3::new(x, y, 0.0)).collect();
    vertices.extend(xy.iter().map(|&(x, y)| Point3::new(x, y, 1.0)));
    let mut faces = vec![vec![5, 4, 3, 2, 1, 0], vec![6, 7, 8, 9, 10, 11]];
    for k in 0..6 {
        let k1 = (k + 1) % 6;
        faces.push(vec![k, k1, k1 + 6, k + 6]);
    }
    PenetrationSolid::new(vertices, &faces).unwrap()
}

#[test]
fn cube_in_the_notch_of_an_l_block() {
    let c = cuboid([0.0; 3], [0.5; 3]);
    let l = l_block();
    // Touching both notch faces (x = 1 and y = 1).
    assert!(!penetration_depth(&c, &at(1.0, 1.0, 0.25), &l, &id(), TOL).penetrates);
    // Overlapping the notch by 1 mm.
    let p = penetration_depth(&c, &at(1.0 - 1e-3, 1.0, 0.25), &l, &id(), TOL);
    assert!(p.penetrates);
    assert!((p.depth - 1e-3).abs() < 1e-9, "{p:?}");
    let p = penetration_depth(&c, &at(1.0, 1.0 - 1e-3, 0.25), &l, &id(), TOL);
    assert!(p.penetrates);
    // Symmetric roles give the same answer.
    let p = penetration_depth(&l, &id(), &c, &at(1.0 - 1e-3, 1.0, 0.25), TOL);
    assert!(p.penetrates);
}

#[test]
fn bars_crossing_like_a_plus_penetrate_without_vertex_containment() {
    // Thicker B: A's edges pierce B's side faces.
    let a = cuboid([-1.0, -0.1, -0.1], [1.0, 0.1, 0.1]);
    let b = cuboid([-0.1, -1.0, -0.2], [0.1, 1.0, 0.2]);
    let p = penetration_depth(&a, &id(), &b, &id(), TOL);
    assert!(p.penetrates);
    assert!((p.depth - 0.1).abs() < 1e-9, "{p:?}");
    // Equally thick: every edge of each bar lies in the other's top or bottom face; the
    // wedge probes find the overlap.
    let b = cuboid([-0.1, -1.0, -0.1], [0.1, 1.0, 0.1]);
    let p = penetration_depth(&a, &id(), &b, &id(), TOL);
    assert!(p.penetrates, "{p:?}");
    // Coincident solids.
    assert!(penetration_depth(&b, &id(), &b, &id(), TOL).penetrates);
}

/// A 1 m block with a square through-hole [−0.2, 0.2]² along z, z ∈ [0, 1].
fn holed_block() -> PenetrationSolid {
    let xs: &[f64] = &[-0.5, -0.2, 0.2, 0.5];
    let zs: &[f64] = &[0.0, 1.0];
    grid_solid([xs, xs, zs], |i, j, _| !(i == 1 && j == 1))
}

#[test]
fn peg_in_a_hole() {
    let block = holed_block();
    // 1 mm clearance on every side: a 0.398 m peg, 2 m long, through the hole.
    let peg = cuboid([-0.199, -0.199, -0.5], [0.199, 0.199, 1.5]);
    assert!(!penetration_depth(&peg, &id(), &block, &id(), TOL).penetrates);
    // Pushed against one side of the hole: still touching.
    assert!(!penetration_depth(&peg, &at(1e-3, 0.0, 0.0), &block, &id(), TOL).penetrates);
    // Offset 2 mm sideways: 1 mm into the hole's wall.
    let p = penetration_depth(&peg, &at(2e-3, 0.0, 0.0), &block, &id(), TOL);
    assert!(p.penetrates);
    assert!((p.depth - 1e-3).abs() < 1e-9, "{p:?}");
}

#[test]
fn rejects_open_or_inverted_meshes() {
    let c = cube();
    let verts = c.vertices().to_vec();
    let faces = vec![vec![0, 3, 2, 1], vec![4, 5, 6, 7]];
    assert!(matches!(
        PenetrationSolid::new(verts.clone(), &faces),
        Err(SolidError::NotClosed { .. })
    ));
    let inverted: Vec<Vec<usize>> = [
        [0, 3, 2, 1],
        [4, 5, 6, 7],
        [0, 1, 5, 4],
        [1, 2, 6, 5],
        [2, 3, 7, 6],
        [3, 0, 4, 7],
    ]
    .iter()
    .map(|f| f.iter().rev().copied().collect())
    .collect();
    assert_eq!(
        PenetrationSolid::new(verts.clone(), &inverted).unwrap_err(),
        SolidError::InwardOriented
    );
    assert!(matches!(
        PenetrationSolid::new(verts, &[vec![0, 1, 99]]),
        Err(SolidError::BadIndex { .. })
    ));
    assert!(PenetrationSolid::new(vec![], &[]).is_err());
    // A NaN pose is not a panic, and it is never reported as free.
    let nan = at(f64::NAN, 0.0, 0.0);
    let p = penetration_depth(&c, &nan, &slab(), &id(), TOL);
    assert!(p.penetrates && p.depth.is_infinite());
}

#[test]
fn timing_for_meshes_with_hundreds_of_faces() {
    // A 12×12 "egg crate" floor (alternating cell heights): several hundred faces.
    let xs: Vec<f64> = (0..=12).map(|i| i as f64 * 0.1).collect();
    let zs: &[f64] = &[-0.1, 0.0, 0.05];
    let floor = grid_solid([&xs, &xs, zs], |i, j, k| {
        k == 0 || (i + j) % 2 == 0 && i % 2 == 0
    });
    // Pegs: isolated 0.1 m cubes standing in the gaps between the crate's blocks.
    let pegs = grid_solid([&xs[..7], &xs[..7], &[0.0, 0.05][..]], |i, j, _| {
        i % 2 == 1 && j % 2 == 1
    });
    assert!(floor.face_count() > 300, "{}", floor.face_count());
    let start = std::time::Instant::now();
    let n = 20;
    let mut hits = 0;
    for k in 0..n {
        let pose = at(0.0, 0.0, 1e-3 * (k % 2) as f64);
        if penetration_depth(&pegs, &pose, &floor, &id(), TOL).penetrates {
            hits += 1;
        }
    }
    let per_query = start.elapsed() / n;
    eprintln!(
        "penetration_depth: {} + {} faces, {:?} per query",
        floor.face_count(),
        pegs.face_count(),
        per_query
    );
    assert_eq!(hits, 0);
    let p = penetration_depth(&pegs, &at(0.0, 0.0, -1e-3), &floor, &id(), TOL);
    assert!(p.penetrates);
}

/// [`penetrates`] (early exit, near-face skip) answers as [`penetration_depth`] does, on seeded
/// random poses around touching ones: a cube in the concave corner, in the L-block's notch
/// and in the hole, each shifted and turned by amounts from below the tolerance to millimetres.
#[test]
fn the_boolean_test_agrees_with_the_depth() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
    let cases = [
        (cuboid([0.0; 3], [0.1; 3]), corner(), at(0.0, 0.0, 0.0)),
        (cuboid([0.0; 3], [0.5; 3]), l_block(), at(1.0, 1.0, 0.25)),
        (
            cuboid([-0.199, -0.199, -0.5], [0.199, 0.199, 1.5]),
            holed_block(),
            at(1e-3, 0.0, 0.0),
        ),
    ];
    let (mut yes, mut no) = (0, 0);
    for (a, b, touching) in &cases {
        for k in 0..300 {
            let scale = [0.0, 0.3 * TOL, 3.0 * TOL, 1e-4, 3e-3][k % 5];
            let mut r = || rng.random_range(-1.0..1.0) * scale;
            let shift = Translation3::new(r(), r(), r());
            let turn = UnitQuaternion::from_scaled_axis(Vector3::new(r(), r(), r()));
            let pose = Pose::from_parts(shift, turn) * touching;
            let want = penetration_depth(a, &pose, b, &id(), TOL).penetrates;
            assert_eq!(penetrates(a, &pose, b, &id(), TOL), want, "{pose:?}");
            assert_eq!(
                penetrates(b, &id(), a, &pose, TOL),
                penetration_depth(b, &id(), a, &pose, TOL).penetrates
            );
            if want {
                yes += 1;
            } else {
                no += 1;
            }
        }
    }
    // Both answers occur often.
    assert!(yes > 200 && no > 200, "{yes} penetrating, {no} not");
    assert!(penetrates(
        &cube(),
        &at(f64::NAN, 0.0, 0.0),
        &slab(),
        &id(),
        TOL
    ));
}

/// The same on the fixture scene (the cube and the 9-face corner, where points in the corner's
/// cavity are shown outside without the mesh): seeded poses around the seated one and
/// anywhere in the cavity, touching, clear and penetrating.
#[test]
fn the_boolean_test_agrees_with_the_depth_in_the_fixture_corner() {
    use crate::contact::ContactScene;
    use crate::contact::test_models::{corner as corner_model, cube as cube_model};
    use rand::{Rng, SeedableRng};
    let scene = ContactScene::new(cube_model(), corner_model()).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(21);
    let (mut yes, mut no) = (0, 0);
    for k in 0..600 {
        let scale = [0.0, 1e-7, 1e-6, 1e-4, 3e-3, 0.1][k % 6];
        let mut r = || rng.random_range(-1.0..1.0) * scale;
        let shift = Translation3::new(0.125 + r(), 0.125 + r(), 0.125 + r());
        let turn = UnitQuaternion::from_scaled_axis(Vector3::new(r(), r(), r()));
        let pose = Pose::from_parts(shift, turn);
        let want = scene.penetration(&pose).penetrates;
        assert_eq!(scene.penetrates(&pose), want, "{pose:?}");
        if want {
            yes += 1;
        } else {
            no += 1;
        }
    }
    assert!(yes > 100 && no > 100, "{yes} penetrating, {no} not");
}
