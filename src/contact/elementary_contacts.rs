//! Elementary contacts of a contact formation at a pose, from the real geometry (paper §2.1,
//! Fig. 2; DESIGN.md §3).
//!
//! For each principal contact of the CF the moving feature is mapped into the environment
//! frame through the pose and its contacting area is computed by [`crate::contact::area`]:
//!
//! | PC          | area                                        | ECs                 | normal (environment → object) |
//! |-------------|---------------------------------------------|---------------------|-------------------------------|
//! | face-face   | overlap polygon(s) of the two faces         | one per corner      | fixed face's outward normal   |
//! | edge-face   | the part(s) of the edge inside the face     | one per segment end | fixed face's outward normal   |
//! | face-edge   | the part(s) of the fixed edge inside the face | one per segment end | −(object face's outward normal) |
//! | vertex-face | the vertex                                  | one                 | fixed face's outward normal   |
//! | face-vertex | the fixed vertex                            | one                 | −(object face's outward normal) |
//! | edge-edge   | the crossing point                          | one                 | ± `u × w`, signed by the fixed edge's outward hint (sum of its two faces' normals) |
//!
//! The same face-face PC therefore gives 3, 4, 6 … ECs at different poses, as in Fig. 2. The
//! ECs of all PCs are concatenated in the CF's canonical order; they feed
//! [`Subspaces::from_contacts`](crate::task_generator::Subspaces::from_contacts), whose rank is
//! `dim(W)`.
//!
//! A PC whose area is empty at the pose (it does not hold there) is an error
//! ([`SceneError::EmptyArea`]), not an empty list: an EC set missing a PC's contribution would
//! silently give the task generator the wrong wrench space. Beyond that, the pose is *not*
//! checked for compliance with the CF (anti-parallel faces, strict interiors, penetration,
//! other contacts): do that with
//! [`check_compliance`](crate::contact::feasibility::check_compliance) where it matters.

use crate::se3::Pose;

use super::area::{
    ContactArea, edge_edge_ec, edge_face_area, face_edge_area, face_face_area, face_vertex_ec,
    vertex_face_ec,
};
use super::elementary::ElementaryContact;
use super::formation::ContactFormation;
use super::principal::{PcKind, PrincipalContact};
use super::scene::{ContactScene, Placed, SceneError, check_pose};

/// The contacting area of every PC of `cf` at `pose`, in the CF's canonical order
/// (environment frame).
///
/// Fails on a non-finite pose, on features not in the scene's models, and when a PC's area is
/// empty or cannot be computed.
pub fn contact_areas(
    scene: &ContactScene,
    cf: &ContactFormation,
    pose: &Pose,
) -> Result<Vec<(PrincipalContact, ContactArea)>, SceneError> {
    check_pose(pose)?;
    cf.check_against(scene.moving(), scene.fixed())?;
    let a = Placed::new(scene.moving(), pose);
    let b = scene.fixed_placed();
    let tol = scene.distance_tolerance();
    let mut out = Vec::with_capacity(cf.len());
    for pc in cf {
        let (m, f) = (pc.moving().index(), pc.fixed().index());
        let area = match pc.kind() {
            PcKind::FaceFace => {
                face_face_area(&a.face_points(m), &b.face_points(f), &b.normal[f], tol)
            }
            PcKind::EdgeFace => {
                edge_face_area(a.edge_points(m), &b.face_points(f), &b.normal[f], tol)
            }
            PcKind::FaceEdge => {
                face_edge_area(&a.face_points(m), &a.normal[m], b.edge_points(f), tol)
            }
            PcKind::VertexFace => vertex_face_ec(a.pos[m], &b.normal[f]),
            PcKind::FaceVertex => face_vertex_ec(b.pos[f], &a.normal[m]),
            PcKind::EdgeEdge => edge_edge_ec(a.edge_points(m), b.edge_points(f), &b.edge_hint(f)),
        }
        .map_err(|source| SceneError::Area { pc: *pc, source })?;
        if area.is_empty() || area.ecs.is_empty() {
            return Err(SceneError::EmptyArea { pc: *pc });
        }
        out.push((*pc, area));
    }
    Ok(out)
}

/// The elementary contacts of `cf` at `pose` (environment frame, normals from environment to
/// object): one per boundary point of each PC's contacting area (see the module docs).
pub fn elementary_contacts(
    scene: &ContactScene,
    cf: &ContactFormation,
    pose: &Pose,
) -> Result<Vec<ElementaryContact>, SceneError> {
    Ok(contact_areas(scene, cf, pose)?
        .into_iter()
        .flat_map(|(_, area)| area.ecs)
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::classify::classify;
    use crate::contact::constraint::Constraints;
    use crate::contact::constraint::tests::table_1;
    use crate::contact::test_models::{corner, cube};
    use crate::model::Polyhedron;
    use crate::task_generator::{MagnitudeSpec, Subspaces};
    use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

    const H: f64 = 0.125;

    fn pose(p: [f64; 3], rot: UnitQuaternion<f64>) -> Pose {
        Isometry3::from_parts(Translation3::new(p[0], p[1], p[2]), rot)
    }

    fn peg() -> Polyhedron {
        Polyhedron::load(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/fixtures/models/peg_square.json"
        ))
        .unwrap()
    }

    /// Table 1 from real geometry: dim(W)/dim(T) = 6/0, 5/1, 4/2, 3/3, 2/4 from the ECs, equal
    /// to the manifold dimension of the constraints (DESIGN §11), and each pose classifies as
    /// its CF.
    #[test]
    fn table_1_dimensions_from_elementary_contacts() {
        let s = ContactScene::new(cube(), corner()).unwrap();
        let norms = MagnitudeSpec::paper_cube_corner().resolve().unwrap();
        let mut seen = Vec::new();
        for (cf, x, dim_t) in table_1() {
            let ecs = elementary_contacts(&s, &cf, &x).unwrap();
            let r = Point3::from(x.translation.vector);
            let sub = Subspaces::from_contacts(&ecs, r, &norms.compliance_cholesky, 1e-6);
            assert_eq!(sub.dim_twist(), dim_t, "{cf}: {} ECs", ecs.len());
            assert_eq!(sub.dim_wrench, 6 - dim_t, "{cf}");
            let c = Constraints::new(&cf, s.moving(), s.fixed()).unwrap();
            assert_eq!(c.manifold_dimension(&x).unwrap(), dim_t, "{cf}");
            let class = classify(&s, &x).unwrap();
            assert!(class.is_exactly(&cf), "{cf}: classified {}", class.cf);
            for ec in &ecs {
                assert!(ec.normal.dot(&Vector3::new(1.0, 1.0, 1.0)) > 0.0, "{ec:?}");
            }
            seen.push((sub.dim_wrench, dim_t));
        }
        assert_eq!(seen, vec![(6, 0), (5, 1), (4, 2), (3, 3), (2, 4)]);
    }

    #[test]
    fn cube_on_floor_has_four_ecs_with_the_floor_normal() {
        let s = ContactScene::new(cube(), corner()).unwrap();
        let cf =
            ContactFormation::parse("{face-face(bottom,floor)}", s.moving(), s.fixed()).unwrap();
        let ecs =
            elementary_contacts(&s, &cf, &pose([0.5, 0.5, H], UnitQuaternion::identity())).unwrap();
        assert_eq!(ecs.len(), 4);
        for ec in ecs {
            assert!((ec.normal.into_inner() - Vector3::z()).norm() < 1e-12);
            assert!(ec.point.z.abs() < 1e-12);
        }
    }

    /// Fig. 2: the moving cube's bottom face on the fixed peg's 0.05 m square top face gives a
    /// triangle (3 ECs), a square (4) or a hexagon (6) depending on the pose.
    #[test]
    fn fig_2_three_four_six_ecs_from_one_face_face() {
        let s = ContactScene::new(cube(), peg()).unwrap();
        let cf = ContactFormation::parse("{face-face(bottom,top)}", s.moving(), s.fixed()).unwrap();
        let sq = 0.025; // half the peg's top face
        let z = 0.15 + H;
        let yaw45 = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 45f64.to_radians());
        let diag = H * 2f64.sqrt(); // the yawed square's half-diagonal
        // Square: the big face covers the small one.
        let square = pose([0.01, -0.02, z], UnitQuaternion::identity());
        // Triangle: the yawed square's lower-left edge x + y = 1.5 sq cuts the corner (sq, sq).
        let c0 = (1.5 * sq + diag) / 2.0;
        let triangle = pose([c0, c0, z], yaw45);
        // Hexagon: the yawed square's left apex at x = −1.5 sq cuts two corners.
        let hexagon = pose([diag - 1.5 * sq, 0.0, z], yaw45);
        for (x, n) in [(triangle, 3), (square, 4), (hexagon, 6)] {
            let ecs = elementary_contacts(&s, &cf, &x).unwrap();
            assert_eq!(ecs.len(), n, "{ecs:?}");
            for ec in &ecs {
                assert!((ec.normal.into_inner() - Vector3::z()).norm() < 1e-12);
                assert!((ec.point.z - 0.15).abs() < 1e-12);
            }
            let class = classify(&s, &x).unwrap();
            assert!(class.is_exactly(&cf), "{}", class.cf);
        }
    }

    #[test]
    fn a_pc_that_does_not_hold_is_an_error() {
        let s = ContactScene::new(cube(), corner()).unwrap();
        let cf =
            ContactFormation::parse("{face-face(bottom,floor)}", s.moving(), s.fixed()).unwrap();
        // Bottom face in the floor plane but outside the floor (x < 0, behind wall_x).
        let x = pose([-0.5, 0.5, H], UnitQuaternion::identity());
        assert!(matches!(
            elementary_contacts(&s, &cf, &x),
            Err(SceneError::EmptyArea { .. })
        ));
        let nan = pose([f64::NAN, 0.0, 0.0], UnitQuaternion::identity());
        assert_eq!(
            elementary_contacts(&s, &cf, &nan),
            Err(SceneError::NonFinitePose)
        );
    }

    #[test]
    fn edge_edge_normal_points_from_the_environment_to_the_object() {
        let s = ContactScene::new(cube(), cube()).unwrap();
        let phi = 20f64.to_radians();
        let rot = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), phi)
            * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 45f64.to_radians());
        let mid = rot * Vector3::new(0.0, -H, -H);
        let p = Vector3::new(H, 0.0, H) - mid;
        let x = pose([p.x, p.y, p.z], rot);
        let cf = classify(&s, &x).unwrap().cf;
        let ecs = elementary_contacts(&s, &cf, &x).unwrap();
        assert_eq!(ecs.len(), 1);
        assert!((ecs[0].point - Point3::new(H, 0.0, H)).norm() < 1e-9);
        // Towards the object: the object's centre is on the positive side.
        assert!(ecs[0].normal.dot(&(p - Vector3::new(H, 0.0, H))) > 0.0);
    }
}
