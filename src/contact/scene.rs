//! [`ContactScene`]: the two bodies of a contact problem, prepared once, with the tolerances
//! that decide when a principal contact *holds* (paper §2.1; DESIGN.md §3, §11).
//!
//! A scene holds the manipulated object A (a [`Polyhedron`] in its own, the *object*, frame)
//! and the environment B (a [`Polyhedron`] in the *environment* frame), their
//! [`PenetrationSolid`]s (built once, reused for every pose) and a [`SceneTolerances`]. Every
//! pose-dependent question of the contact model is asked of a scene and a pose
//! `X = (R, p)` of the object relative to the environment:
//!
//! * [`classify`](crate::contact::classify::classify): which contact formation holds at `X`?
//! * [`check_compliance`](crate::contact::feasibility::check_compliance): is `X` compliant
//!   with a given CF (equalities, inequalities, no penetration, nothing else touching)?
//! * [`elementary_contacts`](crate::contact::elementary_contacts::elementary_contacts): the ECs
//!   of a CF at `X`, for the task generator.
//!
//! ```
//! use cfplan::contact::{ContactFormation, ContactScene, classify, elementary_contacts};
//! use cfplan::model::Polyhedron;
//! use nalgebra::{Isometry3, Translation3, UnitQuaternion};
//!
//! let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/models");
//! let cube = Polyhedron::load(format!("{dir}/cube_0.25.json")).unwrap();
//! let corner = Polyhedron::load(format!("{dir}/corner.json")).unwrap();
//! let scene = ContactScene::new(cube, corner).unwrap();
//! // The cube resting on the floor: its bottom's edges and vertices touch the floor too, but
//! // the boundary-element rule leaves one face-face PC.
//! let x = Isometry3::from_parts(Translation3::new(0.5, 0.5, 0.125), UnitQuaternion::identity());
//! let c = classify(&scene, &x).unwrap();
//! let want = ContactFormation::parse("{face-face(bottom,floor)}", scene.moving(), scene.fixed())
//!     .unwrap();
//! assert!(c.is_exactly(&want));
//! // One EC per corner of the contact square.
//! assert_eq!(elementary_contacts(&scene, &c.cf, &x).unwrap().len(), 4);
//! ```
//!
//! # Tolerances
//!
//! Contact poses are computed by Newton projection to about `1e-10·L`, so the tests must
//! accept a tiny gap or overlap and still call it contact. The default tolerances are
//!
//! | tolerance    | default                 | meaning                                                |
//! |--------------|-------------------------|--------------------------------------------------------|
//! | distance     | `1e-6 · L`              | two points / a point and a plane closer than this touch |
//! | angle        | `1e-6` rad              | edges closer to parallel than this are parallel (face-face coplanarity is decided by the distance tolerance on the face's vertices, see [`classify`](mod@crate::contact::classify)) |
//! | penetration  | `1e-6 · L`              | a depth up to this is touching, not penetration        |
//!
//! with `L` the moving object's size ([`Polyhedron::size`], its bounding-box diagonal). They are
//! given *relative* to `L` so that a millimetre peg and a metre-sized box behave alike.
//!
//! # Flat edges
//!
//! A planar region with a hole is modelled as several coplanar faces joined by edges of
//! [`Convexity::Flat`] (the block with a hole). Such an edge is
//! not a geometric feature of the solid — the surface is smooth across it — so the contact model
//! treats flat edges as **non-features**: they never take part in a principal contact, and a
//! point on a flat edge counts as *interior* to both faces it separates. A vertex all of whose
//! edges are flat is likewise not a feature. Consequently a face (or an edge, or a vertex)
//! resting across two coplanar faces gives one principal contact with *each* of them, which is
//! consistent with their (identical) contact constraints.

use std::borrow::Cow;

use nalgebra::{Point3, Unit, Vector3};
use thiserror::Error;

use crate::geometry::is_finite_isometry;
use crate::model::{Convexity, FeatureId, Polyhedron};
use crate::se3::Pose;

use super::area::AreaError;
use super::classify::FeatureBoxes;
use super::degenerate::DegenerateContact;
use super::error::{ContactError, Side};
use super::penetration::{PenetrationSolid, SolidError};
use super::principal::PrincipalContact;

/// The tolerances of a scene, relative where noted to the moving object's size `L`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneTolerances {
    /// Distance tolerance as a fraction of `L` (default `1e-6`).
    pub relative_distance: f64,
    /// Angle tolerance (rad) below which two edges count as parallel (default `1e-6`).
    pub angle: f64,
    /// Penetration depth still counted as touching, as a fraction of `L` (default `1e-6`).
    pub relative_penetration: f64,
}

impl Default for SceneTolerances {
    fn default() -> Self {
        SceneTolerances {
            relative_distance: 1e-6,
            angle: 1e-6,
            relative_penetration: 1e-6,
        }
    }
}

/// Why a scene could not be built or a pose-dependent contact query failed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SceneError {
    /// A body could not be prepared for the penetration test.
    #[error("the {side} body cannot be used for penetration tests: {source}")]
    Solid {
        /// Which body.
        side: Side,
        /// The reason.
        source: SolidError,
    },
    /// A tolerance is not finite and positive (or, for the angle, not below π/2).
    #[error("tolerance {name} = {value} must be finite and positive")]
    InvalidTolerance {
        /// The field of [`SceneTolerances`].
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// The pose has a NaN or infinite coordinate.
    #[error("the pose has a non-finite coordinate")]
    NonFinitePose,
    /// A principal contact or CF does not fit the scene's models.
    #[error(transparent)]
    Contact(#[from] ContactError),
    /// The contacting area of a PC could not be computed.
    #[error("contacting area of {pc}: {source}")]
    Area {
        /// The principal contact.
        pc: PrincipalContact,
        /// The reason.
        source: AreaError,
    },
    /// A PC whose elementary contacts were asked for does not hold at the pose: its
    /// contacting area is empty.
    #[error("{pc} does not hold at this pose: its contacting area is empty")]
    EmptyArea {
        /// The principal contact.
        pc: PrincipalContact,
    },
    /// The pose has a degenerate contact (vertex-vertex, vertex-edge, edge-vertex, or two
    /// parallel edges touching along a segment), which the contact model does not support.
    #[error("degenerate contact at this pose: {}", list(.0))]
    Degenerate(Vec<DegenerateContact>),
}

fn list(d: &[DegenerateContact]) -> String {
    d.iter()
        .map(|d| d.to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// The [`region_closure`] of every feature of a model, computed once (the boundary-element
/// rule asks for them at every classification).
#[derive(Debug, Clone)]
pub(crate) struct Closures {
    faces: Vec<Vec<FeatureId>>,
    edges: Vec<Vec<FeatureId>>,
    vertices: Vec<Vec<FeatureId>>,
}

impl Closures {
    fn new(m: &Polyhedron) -> Self {
        let all = |n: usize, id: fn(usize) -> FeatureId| -> Vec<Vec<FeatureId>> {
            (0..n).map(|i| region_closure(m, id(i))).collect()
        };
        Closures {
            faces: all(m.faces().len(), FeatureId::Face),
            edges: all(m.edges().len(), FeatureId::Edge),
            vertices: all(m.vertices().len(), FeatureId::Vertex),
        }
    }

    /// The region closure of `id` (empty for an id outside the model).
    pub(crate) fn of(&self, id: FeatureId) -> &[FeatureId] {
        let list = match id {
            FeatureId::Face(i) => self.faces.get(i),
            FeatureId::Edge(i) => self.edges.get(i),
            FeatureId::Vertex(i) => self.vertices.get(i),
        };
        list.map_or(&[], |l| l.as_slice())
    }
}

/// The moving object and the environment of a contact problem, prepared for pose queries.
#[derive(Debug, Clone)]
pub struct ContactScene {
    moving: Polyhedron,
    fixed: Polyhedron,
    closures: (Closures, Closures),
    moving_solid: PenetrationSolid,
    fixed_solid: PenetrationSolid,
    tolerances: SceneTolerances,
    distance: f64,
    penetration: f64,
    /// The environment's features in its own frame (positions, normals, plane offsets) and
    /// their bounding boxes: the same at every pose, so computed once.
    fixed_features: FixedFeatures,
}

/// The environment's placement at the identity and its feature boxes, computed once per scene.
#[derive(Debug, Clone)]
struct FixedFeatures {
    pos: Vec<Point3<f64>>,
    normal: Vec<Unit<Vector3<f64>>>,
    offset: Vec<f64>,
    boxes: FeatureBoxes,
}

impl FixedFeatures {
    fn new(fixed: &Polyhedron) -> Self {
        let placed = Placed::new(fixed, &Pose::identity());
        let boxes = FeatureBoxes::new(&placed);
        FixedFeatures {
            pos: placed.pos.into_owned(),
            normal: placed.normal.into_owned(),
            offset: placed.offset.into_owned(),
            boxes,
        }
    }
}

fn solid_of(m: &Polyhedron, side: Side) -> Result<PenetrationSolid, SceneError> {
    let vertices = (0..m.vertices().len()).map(|v| m.position(v)).collect();
    let faces: Vec<Vec<usize>> = m.faces().iter().map(|f| f.vertices().to_vec()).collect();
    PenetrationSolid::new(vertices, &faces).map_err(|source| SceneError::Solid { side, source })
}

impl ContactScene {
    /// A scene with the default [`SceneTolerances`].
    pub fn new(moving: Polyhedron, fixed: Polyhedron) -> Result<Self, SceneError> {
        Self::with_tolerances(moving, fixed, SceneTolerances::default())
    }

    /// A scene with the given tolerances (each must be finite and positive; the angle below
    /// π/2).
    pub fn with_tolerances(
        moving: Polyhedron,
        fixed: Polyhedron,
        tolerances: SceneTolerances,
    ) -> Result<Self, SceneError> {
        let checks = [
            ("relative_distance", tolerances.relative_distance, f64::MAX),
            ("angle", tolerances.angle, std::f64::consts::FRAC_PI_2),
            (
                "relative_penetration",
                tolerances.relative_penetration,
                f64::MAX,
            ),
        ];
        for (name, value, max) in checks {
            if !(value.is_finite() && value > 0.0 && value < max) {
                return Err(SceneError::InvalidTolerance { name, value });
            }
        }
        let moving_solid = solid_of(&moving, Side::Moving)?;
        let fixed_solid = solid_of(&fixed, Side::Fixed)?;
        let size = moving.size();
        let size = if size.is_finite() && size > 0.0 {
            size
        } else {
            1.0
        };
        Ok(ContactScene {
            closures: (Closures::new(&moving), Closures::new(&fixed)),
            fixed_features: FixedFeatures::new(&fixed),
            distance: tolerances.relative_distance * size,
            penetration: tolerances.relative_penetration * size,
            moving,
            fixed,
            moving_solid,
            fixed_solid,
            tolerances,
        })
    }

    /// The manipulated object A (object frame).
    pub fn moving(&self) -> &Polyhedron {
        &self.moving
    }

    /// The environment B (environment frame).
    pub fn fixed(&self) -> &Polyhedron {
        &self.fixed
    }

    /// The region closures of the moving object's and the environment's features.
    pub(crate) fn closures(&self) -> (&Closures, &Closures) {
        (&self.closures.0, &self.closures.1)
    }

    /// The environment's features placed in its own frame (computed once, borrowed).
    pub(crate) fn fixed_placed(&self) -> Placed<'_> {
        let f = &self.fixed_features;
        Placed {
            model: &self.fixed,
            pos: Cow::Borrowed(&f.pos),
            normal: Cow::Borrowed(&f.normal),
            offset: Cow::Borrowed(&f.offset),
        }
    }

    /// The bounding boxes of the environment's features (computed once).
    pub(crate) fn fixed_boxes(&self) -> &FeatureBoxes {
        &self.fixed_features.boxes
    }

    /// The moving object's penetration solid.
    pub fn moving_solid(&self) -> &PenetrationSolid {
        &self.moving_solid
    }

    /// The environment's penetration solid.
    pub fn fixed_solid(&self) -> &PenetrationSolid {
        &self.fixed_solid
    }

    /// The tolerances as given.
    pub fn tolerances(&self) -> &SceneTolerances {
        &self.tolerances
    }

    /// The absolute distance tolerance (m).
    pub fn distance_tolerance(&self) -> f64 {
        self.distance
    }

    /// The angle tolerance (rad).
    pub fn angle_tolerance(&self) -> f64 {
        self.tolerances.angle
    }

    /// The absolute penetration tolerance (m).
    pub fn penetration_tolerance(&self) -> f64 {
        self.penetration
    }

    /// Whether the object at `pose` penetrates the environment (see
    /// [`penetration_depth`](crate::contact::penetration_depth)).
    pub fn penetration(&self, pose: &Pose) -> super::penetration::Penetration {
        super::penetration::penetration_depth(
            &self.moving_solid,
            pose,
            &self.fixed_solid,
            &Pose::identity(),
            self.penetration,
        )
    }

    /// Whether the object at `pose` penetrates the environment: the same answer as
    /// [`penetration`](Self::penetration)`(pose).penetrates`, with less work (see
    /// [`penetrates`](crate::contact::penetrates)).
    pub fn penetrates(&self, pose: &Pose) -> bool {
        super::penetration::penetrates(
            &self.moving_solid,
            pose,
            &self.fixed_solid,
            &Pose::identity(),
            self.penetration,
        )
    }
}

/// Fails on a pose with a non-finite coordinate.
pub(crate) fn check_pose(pose: &Pose) -> Result<(), SceneError> {
    is_finite_isometry(pose)
        .then_some(())
        .ok_or(SceneError::NonFinitePose)
}

/// One body's features placed in the environment frame. The environment's (at the identity)
/// is computed once per scene and borrowed ([`ContactScene::fixed_placed`]); the moving
/// object's is computed per pose.
#[derive(Debug, Clone)]
pub(crate) struct Placed<'a> {
    pub model: &'a Polyhedron,
    pub pos: Cow<'a, [Point3<f64>]>,
    pub normal: Cow<'a, [Unit<Vector3<f64>>]>,
    pub offset: Cow<'a, [f64]>,
}

impl<'a> Placed<'a> {
    /// `model` mapped through `pose`.
    pub fn new(model: &'a Polyhedron, pose: &Pose) -> Self {
        let (mut pos, mut normal, mut offset) = (Vec::new(), Vec::new(), Vec::new());
        Self::fill(model, pose, &mut pos, &mut normal, &mut offset);
        Placed {
            model,
            pos: Cow::Owned(pos),
            normal: Cow::Owned(normal),
            offset: Cow::Owned(offset),
        }
    }

    /// The vertex positions, face normals and plane offsets of `model` mapped through `pose`,
    /// into the given buffers (cleared first; they keep their allocations): [`Placed::new`]
    /// without allocating, for a caller that reuses its buffers from pose to pose.
    pub fn fill(
        model: &Polyhedron,
        pose: &Pose,
        pos: &mut Vec<Point3<f64>>,
        normal: &mut Vec<Unit<Vector3<f64>>>,
        offset: &mut Vec<f64>,
    ) {
        pos.clear();
        pos.extend((0..model.vertices().len()).map(|v| pose * model.position(v)));
        normal.clear();
        normal.extend(
            model
                .faces()
                .iter()
                .map(|f| Unit::new_unchecked(pose.rotation * f.normal().into_inner())),
        );
        offset.clear();
        offset.extend(
            model
                .faces()
                .iter()
                .zip(normal.iter())
                .map(|(f, n)| n.dot(&pos[f.vertices()[0]].coords)),
        );
    }

    /// The face's loop.
    pub fn face_points(&self, f: usize) -> Vec<Point3<f64>> {
        self.model.faces()[f]
            .vertices()
            .iter()
            .map(|&v| self.pos[v])
            .collect()
    }

    /// The edge's end points.
    pub fn edge_points(&self, e: usize) -> (Point3<f64>, Point3<f64>) {
        let [a, b] = self.model.edges()[e].vertices();
        (self.pos[a], self.pos[b])
    }

    /// Signed distance of `p` from face `f`'s plane (positive outside).
    pub fn plane_distance(&self, f: usize, p: &Point3<f64>) -> f64 {
        self.normal[f].dot(&p.coords) - self.offset[f]
    }

    /// Sum of the outward normals of the edge's two faces.
    pub fn edge_hint(&self, e: usize) -> Vector3<f64> {
        let [f, g] = self.model.edges()[e].faces();
        self.normal[f].into_inner() + self.normal[g].into_inner()
    }
}

/// Whether an edge is a contact feature (not [`Convexity::Flat`]).
pub(crate) fn is_contact_edge(m: &Polyhedron, e: usize) -> bool {
    m.edges()[e].convexity() != Convexity::Flat
}

/// Whether a vertex is a contact feature (some incident edge is not flat).
pub(crate) fn is_contact_vertex(m: &Polyhedron, v: usize) -> bool {
    m.vertices()[v]
        .edges()
        .iter()
        .any(|&e| is_contact_edge(m, e))
}

/// The feature and everything on its boundary, transitively (a face's edges and vertices, an
/// edge's vertices).
pub(crate) fn closure(m: &Polyhedron, id: FeatureId) -> Vec<FeatureId> {
    let mut out = vec![id];
    let mut k = 0;
    while k < out.len() {
        for b in m.boundary(out[k]) {
            if !out.contains(&b) {
                out.push(b);
            }
        }
        k += 1;
    }
    out
}

/// The closure of a feature *across flat edges*: for a face, the closures of all faces
/// connected to it through chains of flat edges (the whole planar region it is a piece of);
/// for an edge or vertex, its [`closure`].
pub(crate) fn region_closure(m: &Polyhedron, id: FeatureId) -> Vec<FeatureId> {
    let FeatureId::Face(f0) = id else {
        return closure(m, id);
    };
    let mut faces = vec![f0];
    let mut k = 0;
    while k < faces.len() {
        for &e in m.faces()[faces[k]].edges() {
            if is_contact_edge(m, e) {
                continue;
            }
            if let Some(g) = m.edges()[e].other_face(faces[k])
                && !faces.contains(&g)
            {
                faces.push(g);
            }
        }
        k += 1;
    }
    let mut out = Vec::new();
    for f in faces {
        for x in closure(m, FeatureId::Face(f)) {
            if !out.contains(&x) {
                out.push(x);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::test_models::{corner, cube};

    #[test]
    fn tolerances_are_relative_to_the_moving_size() {
        let s = ContactScene::new(cube(), corner()).unwrap();
        let l = cube().size();
        assert!((s.distance_tolerance() - 1e-6 * l).abs() < 1e-18);
        assert!((s.penetration_tolerance() - 1e-6 * l).abs() < 1e-18);
        assert_eq!(s.angle_tolerance(), 1e-6);
    }

    #[test]
    fn bad_tolerances_are_rejected() {
        for (t, name) in [
            (
                SceneTolerances {
                    relative_distance: f64::NAN,
                    ..Default::default()
                },
                "relative_distance",
            ),
            (
                SceneTolerances {
                    angle: 2.0,
                    ..Default::default()
                },
                "angle",
            ),
            (
                SceneTolerances {
                    relative_penetration: -1.0,
                    ..Default::default()
                },
                "relative_penetration",
            ),
        ] {
            match ContactScene::with_tolerances(cube(), corner(), t) {
                Err(SceneError::InvalidTolerance { name: n, .. }) => assert_eq!(n, name),
                other => panic!("{other:?}"),
            }
        }
    }

    #[test]
    fn closure_of_a_face_has_its_edges_and_vertices() {
        let c = cube();
        let cl = closure(&c, FeatureId::Face(0));
        assert_eq!(cl.len(), 1 + 4 + 4);
    }
}
