//! The equality constraints a contact formation puts on the pose, with analytic Jacobians
//! (DESIGN §11).
//!
//! The pose `X = (R, p)` is the manipulated object A's frame relative to the environment B's
//! frame; feature coordinates are in their own body's frame (A's in A's, B's in B's). Each PC
//! contributes [`PcKind::equations`] scalar residuals, all of them *lengths in metres*:
//!
//! | PC | residual rows |
//! |---|---|
//! | vertex-face (v of A on plane `n·x = d` of B) | `n·(R v + p) − d` |
//! | face-vertex (q of B on plane `n_A·x = d_A` of A) | `n_A·(Rᵀ(q − p)) − d_A` |
//! | edge-edge (line `a + s u` of A, `b + s w` of B) | `(R a + p − b)·ĉ`, `ĉ = (R u × w)/‖R u × w‖` |
//! | edge-face | vertex-face for both end points of the edge |
//! | face-edge | face-vertex for both end points of the edge |
//! | face-face | vertex-face for three vertices of A's face (the *max-area triple*) |
//!
//! ## Perturbation convention
//!
//! Jacobian columns are `δ = [δp; δθ]`, a perturbation **in the environment frame about the
//! object's origin** ([`perturb`]): `X ⊕ δ = (p + δp, exp([δθ]×) R)`. A point `R v + p` of A then
//! moves by `δp + δθ × R v`. This is neither `X·exp(ξ)` (body) nor `exp(ξ)·X` (spatial, which
//! rotates about the environment origin): it is the twist `[v; ω]` of the object reduced to
//! its own origin, expressed in the environment frame — the task frame's default (DESIGN §2).
//!
//! The rows' Jacobians (with `m = R n_A`, `g` the vector from the fixed to the moving point):
//!
//! * vertex-face: `[nᵀ, (R v × n)ᵀ]`
//! * face-vertex: `[−mᵀ, (m × (q − p))ᵀ]`
//! * edge-edge: `[ĉᵀ, (R a × ĉ + R u × (w × (g − r ĉ)) / ‖c‖)ᵀ]` with `r` the residual.
//!
//! ## Assumptions, and what is *not* checked here
//!
//! * **Edge-edge needs non-parallel edges.** The common normal `ĉ` is undefined for parallel
//!   lines; when `‖R u × w‖ <` [`PARALLEL_SIN_TOLERANCE`] evaluation fails with
//!   [`ContactError::ParallelEdges`]. Normalising by `‖c‖` makes the residual the signed
//!   distance between the two lines (comparable with the other rows).
//! * **Face-face: three point equations fix the plane but not its side.** Three
//!   non-collinear vertices of A's face on B's plane put A's face *in* the plane, which is
//!   satisfied both with the outward normals anti-parallel (real contact) and parallel (A's face
//!   lies in the plane but A is on B's material side). The equations cannot tell these apart
//!   (both are regular solutions); check [`Constraints::wrong_side_face_faces`]. The triple is
//!   the vertex triple of the face loop spanning the largest triangle (the first in
//!   lexicographic loop order on ties), the best-conditioned choice for convex faces and
//!   deterministic for all.
//! * Inequalities (contact point inside the face, no penetration) are not part of this module.
//!
//! ## Rank and manifold dimension
//!
//! The CF manifold has dimension `6 − rank J` ([`Constraints::manifold_dimension`]). Rotation
//! columns are in metres per radian, translation columns are unitless, so before the rank is
//! taken the rotation columns are divided by the characteristic length `L` (the moving
//! object's [`size`](Polyhedron::size)), i.e. `δθ` is measured as an arc length `L δθ`.
//! Singular values come from the symmetric eigenproblem of the 6×6 Gram matrix `Jᵀ J`
//! ([`crate::linalg::left_singular_vectors`]), not from nalgebra's SVD, which returns wrong
//! factors on rank-deficient matrices (nalgebra #1072, #1172).

use std::ops::Range;

use nalgebra::{DMatrix, DVector, Isometry3, Translation3, Vector3};
use serde::{Deserialize, Serialize};

use crate::model::{FeatureId, Polyhedron};
use crate::se3::{Matrix6, Pose, Vector6, so3};

use super::error::ContactError;
use super::formation::ContactFormation;
use super::principal::{PcKind, PrincipalContact};

/// Below this `‖R u × w‖` (unit directions) two edges count as parallel.
pub const PARALLEL_SIN_TOLERANCE: f64 = 1e-6;

/// Relative singular-value threshold for the rank of the (scaled) constraint Jacobian.
pub const RANK_TOLERANCE: f64 = 1e-6;

/// `X ⊕ δ`: moves `pose` by `δ = [δp; δθ]`, expressed in the environment frame about the
/// object's origin: `p' = p + δp`, `R' = exp([δθ]×) R`.
pub fn perturb(pose: &Pose, delta: &Vector6) -> Pose {
    let dp = Vector3::new(delta[0], delta[1], delta[2]);
    let dth = Vector3::new(delta[3], delta[4], delta[5]);
    Isometry3::from_parts(
        Translation3::from(pose.translation.vector + dp),
        so3::exp(&dth) * pose.rotation,
    )
}

/// One scalar constraint.
#[derive(Debug, Clone, PartialEq)]
enum Row {
    /// Point `v` of A (A frame) on plane `n·x = d` of B.
    PointOnPlane {
        v: Vector3<f64>,
        n: Vector3<f64>,
        d: f64,
    },
    /// Point `q` of B (B frame) on plane `n·x = d` of A (A frame).
    PlaneOnPoint {
        n: Vector3<f64>,
        d: f64,
        q: Vector3<f64>,
    },
    /// Line `a + s u` of A meets line `b + s w` of B (unit `u`, `w`).
    LineLine {
        lines: EdgeEdgeLines,
        pc: PrincipalContact,
    },
}

/// The two lines of an edge-edge PC: the moving edge's line `a + s u` (object frame) and the
/// fixed edge's line `b + s w` (environment frame), unit `u` and `w`. Its one constraint row,
/// the signed distance of the lines along their common normal, is [`EdgeEdgeLines::evaluate`]
/// (the row [`Constraints`] stacks for the PC), so other users of the edge-edge contact — the
/// task generator's projection onto a segment's contacts — evaluate the same function.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EdgeEdgeLines {
    /// `a`: a point of the moving edge's line (its first end point), object frame (m).
    pub moving_point: Vector3<f64>,
    /// `u`: the moving edge's unit direction, object frame.
    pub moving_direction: Vector3<f64>,
    /// `b`: a point of the fixed edge's line (its first end point), environment frame (m).
    pub fixed_point: Vector3<f64>,
    /// `w`: the fixed edge's unit direction, environment frame.
    pub fixed_direction: Vector3<f64>,
}

impl EdgeEdgeLines {
    /// The lines of `pc` when it is an edge-edge PC of `moving` against `fixed` (`None` for
    /// another kind or a feature index outside the models).
    pub fn of(pc: &PrincipalContact, moving: &Polyhedron, fixed: &Polyhedron) -> Option<Self> {
        pc.check_against(moving, fixed).ok()?;
        let (mi, fi) = (pc.moving().index(), pc.fixed().index());
        (pc.kind() == PcKind::EdgeEdge).then(|| Self {
            moving_point: moving.edge_points(mi)[0].coords,
            moving_direction: moving.edge_direction(mi).into_inner(),
            fixed_point: fixed.edge_points(fi)[0].coords,
            fixed_direction: fixed.edge_direction(fi).into_inner(),
        })
    }

    /// `‖R u × w‖` at `pose`: the sine of the angle between the two edges.
    pub fn sin_angle(&self, pose: &Pose) -> f64 {
        (pose.rotation * self.moving_direction)
            .cross(&self.fixed_direction)
            .norm()
    }

    /// The residual `(R a + p − b)·ĉ`, `ĉ = (R u × w)/‖R u × w‖` (m), and its Jacobian row
    /// `[δp; δθ]` in the [`perturb`] convention (environment frame, about the object's
    /// origin), at `pose`. `None` when the edges are parallel (`‖R u × w‖ <`
    /// [`PARALLEL_SIN_TOLERANCE`]) or their angle is not finite (a NaN rotation).
    /// Allocation-free.
    pub fn evaluate(&self, pose: &Pose) -> Option<(f64, [f64; 6])> {
        let rot = pose.rotation;
        let p = pose.translation.vector;
        let (w, b) = (&self.fixed_direction, &self.fixed_point);
        let ra = rot * self.moving_point;
        let ru = rot * self.moving_direction;
        let c = ru.cross(w);
        let s = c.norm();
        if s.is_nan() || s < PARALLEL_SIN_TOLERANCE {
            return None;
        }
        let ch = c / s;
        let g = ra + p - b;
        let r = g.dot(&ch);
        let jr = ra.cross(&ch) + ru.cross(&w.cross(&(g - r * ch))) / s;
        Some((r, [ch.x, ch.y, ch.z, jr.x, jr.y, jr.z]))
    }
}

impl Row {
    /// Residual and Jacobian row `[δp; δθ]` at `pose`.
    fn eval(&self, pose: &Pose) -> Result<(f64, [f64; 6]), ContactError> {
        let rot = pose.rotation;
        let p = pose.translation.vector;
        let pack = |t: Vector3<f64>, r: Vector3<f64>| [t.x, t.y, t.z, r.x, r.y, r.z];
        Ok(match self {
            Row::PointOnPlane { v, n, d } => {
                let rv = rot * v;
                (n.dot(&(rv + p)) - d, pack(*n, rv.cross(n)))
            }
            Row::PlaneOnPoint { n, d, q } => {
                let m = rot * n;
                let g = q - p;
                (m.dot(&g) - d, pack(-m, m.cross(&g)))
            }
            Row::LineLine { lines, pc } => {
                lines
                    .evaluate(pose)
                    .ok_or_else(|| ContactError::ParallelEdges {
                        moving: pc.moving(),
                        fixed: pc.fixed(),
                        sin_angle: lines.sin_angle(pose),
                    })?
            }
        })
    }
}

/// Where one PC's rows sit in the stacked system, and its face-face orientation data.
#[derive(Debug, Clone, PartialEq)]
struct PcRows {
    pc: PrincipalContact,
    rows: Range<usize>,
    /// Face-face only: outward normals of A's face (A frame) and B's face.
    normals: Option<(Vector3<f64>, Vector3<f64>)>,
}

/// The stacked equality constraints of a contact formation, ready to evaluate at any pose.
///
/// Built once from the CF and the two models (the geometry is copied out, so the models need
/// not outlive it); rows are in the CF's canonical PC order, each PC's rows contiguous
/// ([`Constraints::rows_of`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Constraints {
    formation: ContactFormation,
    rows: Vec<Row>,
    pcs: Vec<PcRows>,
    length: f64,
}

/// The indices of three vertices of `face` spanning the largest triangle (first in loop order
/// on ties).
fn max_area_triple(model: &Polyhedron, face: usize) -> [usize; 3] {
    let vs = model.faces()[face].vertices();
    let pos: Vec<Vector3<f64>> = vs.iter().map(|&v| model.position(v).coords).collect();
    let mut best = [0, 1, 2];
    let mut best_area = -1.0;
    let n = pos.len();
    for i in 0..n {
        for j in i + 1..n {
            for k in j + 1..n {
                let area = (pos[j] - pos[i]).cross(&(pos[k] - pos[i])).norm();
                if area > best_area {
                    best_area = area;
                    best = [i, j, k];
                }
            }
        }
    }
    best.map(|i| vs[i])
}

impl Constraints {
    /// The constraints of `cf` between `moving` (the manipulated object A) and `fixed` (the
    /// environment B). Fails when a feature does not exist in its model.
    pub fn new(
        cf: &ContactFormation,
        moving: &Polyhedron,
        fixed: &Polyhedron,
    ) -> Result<Self, ContactError> {
        cf.check_against(moving, fixed)?;
        let mut rows = Vec::with_capacity(cf.dim_constraints());
        let mut pcs = Vec::with_capacity(cf.len());
        let plane = |m: &Polyhedron, f: FeatureId| {
            let face = &m.faces()[f.index()];
            (face.normal().into_inner(), face.offset())
        };
        for pc in cf {
            let start = rows.len();
            let (mi, fi) = (pc.moving().index(), pc.fixed().index());
            let mut normals = None;
            match pc.kind() {
                PcKind::VertexFace | PcKind::EdgeFace | PcKind::FaceFace => {
                    let (n, d) = plane(fixed, pc.fixed());
                    let points: Vec<usize> = match pc.kind() {
                        PcKind::VertexFace => vec![mi],
                        PcKind::EdgeFace => moving.edges()[mi].vertices().to_vec(),
                        _ => {
                            normals = Some((plane(moving, pc.moving()).0, n));
                            max_area_triple(moving, mi).to_vec()
                        }
                    };
                    rows.extend(points.into_iter().map(|v| Row::PointOnPlane {
                        v: moving.position(v).coords,
                        n,
                        d,
                    }));
                }
                PcKind::FaceVertex | PcKind::FaceEdge => {
                    let (n, d) = plane(moving, pc.moving());
                    let points: Vec<usize> = if pc.kind() == PcKind::FaceVertex {
                        vec![fi]
                    } else {
                        fixed.edges()[fi].vertices().to_vec()
                    };
                    rows.extend(points.into_iter().map(|q| Row::PlaneOnPoint {
                        n,
                        d,
                        q: fixed.position(q).coords,
                    }));
                }
                PcKind::EdgeEdge => rows.push(Row::LineLine {
                    // Checked against the models above: `of` cannot miss.
                    lines: EdgeEdgeLines::of(pc, moving, fixed).ok_or(
                        ContactError::FeatureOutOfRange {
                            side: super::error::Side::Moving,
                            feature: pc.moving(),
                        },
                    )?,
                    pc: *pc,
                }),
            }
            pcs.push(PcRows {
                pc: *pc,
                rows: start..rows.len(),
                normals,
            });
        }
        let length = moving.size();
        Ok(Constraints {
            formation: cf.clone(),
            rows,
            pcs,
            length: if length.is_finite() && length > 0.0 {
                length
            } else {
                1.0
            },
        })
    }

    /// The contact formation.
    pub fn formation(&self) -> &ContactFormation {
        &self.formation
    }

    /// The number of scalar constraints (`cf.dim_constraints()`).
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether there are no constraints (free space).
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// The characteristic length `L` (m) that scales rotation against translation.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// The rows of `pc` in the stacked residual, if it is one of the CF's PCs.
    pub fn rows_of(&self, pc: &PrincipalContact) -> Option<Range<usize>> {
        self.pcs
            .iter()
            .find(|r| r.pc == *pc)
            .map(|r| r.rows.clone())
    }

    /// Evaluates residual and Jacobian at `pose` into the given buffers (resized as needed, so
    /// a loop can reuse them without allocating).
    pub fn evaluate_into(
        &self,
        pose: &Pose,
        residual: &mut DVector<f64>,
        jacobian: &mut DMatrix<f64>,
    ) -> Result<(), ContactError> {
        check_pose(pose)?;
        let k = self.rows.len();
        if residual.len() != k {
            *residual = DVector::zeros(k);
        }
        if jacobian.shape() != (k, 6) {
            *jacobian = DMatrix::zeros(k, 6);
        }
        for (i, row) in self.rows.iter().enumerate() {
            let (r, j) = row.eval(pose)?;
            residual[i] = r;
            for (c, x) in j.iter().enumerate() {
                jacobian[(i, c)] = *x;
            }
        }
        Ok(())
    }

    /// The stacked residual at `pose` (metres; zero on the CF's manifold).
    pub fn residual(&self, pose: &Pose) -> Result<DVector<f64>, ContactError> {
        check_pose(pose)?;
        let mut r = DVector::zeros(self.rows.len());
        for (i, row) in self.rows.iter().enumerate() {
            r[i] = row.eval(pose)?.0;
        }
        Ok(r)
    }

    /// The Jacobian of [`residual`](Self::residual) at `pose`: `len() × 6`, columns `[δp; δθ]`
    /// in the [`perturb`] convention.
    pub fn jacobian(&self, pose: &Pose) -> Result<DMatrix<f64>, ContactError> {
        let mut r = DVector::zeros(0);
        let mut j = DMatrix::zeros(0, 6);
        self.evaluate_into(pose, &mut r, &mut j)?;
        Ok(j)
    }

    /// The numerical rank of the Jacobian at `pose` (rotation columns scaled by `1/L`,
    /// relative tolerance [`RANK_TOLERANCE`]).
    pub fn rank(&self, pose: &Pose) -> Result<usize, ContactError> {
        let j = self.jacobian(pose)?;
        let (_, s) = scaled_gram_svd(&j, self.length);
        Ok(rank_of(&s, RANK_TOLERANCE))
    }

    /// `6 − rank J`: the dimension of the CF's manifold at `pose` (paper Table 1's `dim(T)`).
    pub fn manifold_dimension(&self, pose: &Pose) -> Result<usize, ContactError> {
        Ok(6 - self.rank(pose)?)
    }

    /// The face-face PCs whose outward normals are *not* anti-parallel at `pose`
    /// (`(R n_A)·n_B ≥ 0`): their three point equations may hold with A on the wrong side.
    pub fn wrong_side_face_faces(&self, pose: &Pose) -> Vec<PrincipalContact> {
        self.pcs
            .iter()
            .filter_map(|r| {
                let (na, nb) = r.normals?;
                let c = (pose.rotation * na).dot(&nb);
                (c.is_nan() || c >= 0.0).then_some(r.pc)
            })
            .collect()
    }
}

fn check_pose(pose: &Pose) -> Result<(), ContactError> {
    crate::geometry::is_finite_isometry(pose)
        .then_some(())
        .ok_or(ContactError::NonFinitePose)
}

/// Right singular vectors (columns) and singular values (descending) of `J S`, with
/// `S = diag(1, 1, 1, 1/L, 1/L, 1/L)`, through the eigenproblem of the 6×6 Gram matrix.
pub(crate) fn scaled_gram_svd(j: &DMatrix<f64>, length: f64) -> (Matrix6, Vector6) {
    let mut gram = Matrix6::zeros();
    let scale = |c: usize| if c < 3 { 1.0 } else { 1.0 / length };
    for a in 0..6 {
        for b in 0..6 {
            let mut sum = 0.0;
            for i in 0..j.nrows() {
                sum += j[(i, a)] * j[(i, b)];
            }
            gram[(a, b)] = sum * scale(a) * scale(b);
        }
    }
    crate::linalg::left_singular_vectors(&gram)
}

/// The number of singular values above `rel_tol · s_1` (0 when all vanish).
pub(crate) fn rank_of(s: &Vector6, rel_tol: f64) -> usize {
    let cut = rel_tol * s[0];
    s.iter().filter(|&&x| x > cut && x > 0.0).count()
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::contact::test_models::{corner, cube};
    use nalgebra::UnitQuaternion;
    use proptest::prelude::*;

    /// Half the cube's edge.
    pub const H: f64 = 0.125;

    fn cf(text: &str) -> ContactFormation {
        ContactFormation::parse(text, &cube(), &corner()).unwrap()
    }

    fn pose(p: [f64; 3], rot: UnitQuaternion<f64>) -> Pose {
        Isometry3::from_parts(Translation3::new(p[0], p[1], p[2]), rot)
    }

    /// The cube's bottom edges: (bottom ∩ side_px) and (bottom ∩ side_nx).
    fn bottom_edges() -> (usize, usize) {
        let a = cube();
        (
            a.edge_between_faces(0, 3).unwrap(),
            a.edge_between_faces(0, 5).unwrap(),
        )
    }

    /// Table 1 of the paper for the cube in the corner: (CF, a touching pose, dim T).
    pub fn table_1() -> Vec<(ContactFormation, Pose, usize)> {
        let (e_px, e_nx) = bottom_edges();
        let t = 30f64.to_radians();
        let tilt = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), t);
        let lift = H * (t.cos() + t.sin());
        let id = UnitQuaternion::identity();
        vec![
            (
                cf(
                    "{face-face(bottom,floor), face-face(side_nx,wall_x), face-face(side_ny,wall_y)}",
                ),
                pose([H, H, H], id),
                0,
            ),
            (
                cf("{face-face(bottom,floor), face-face(side_nx,wall_x)}"),
                pose([H, 0.5, H], id),
                1,
            ),
            (
                cf(&format!(
                    "{{edge-face(E{e_px},floor), edge-face(E{e_nx},wall_x)}}"
                )),
                pose([lift, 0.5, lift], tilt),
                2,
            ),
            (cf("{face-face(bottom,floor)}"), pose([0.5, 0.5, H], id), 3),
            (
                cf(&format!("{{edge-face(E{e_px},floor)}}")),
                pose([0.5, 0.5, lift], tilt),
                4,
            ),
        ]
    }

    #[test]
    fn table_1_manifold_dimensions_at_touching_poses() {
        let (a, b) = (cube(), corner());
        for (cf, x, dim) in table_1() {
            let c = Constraints::new(&cf, &a, &b).unwrap();
            let r = c.residual(&x).unwrap();
            assert!(r.amax() < 1e-12, "{cf}: not touching, residual {r}");
            assert_eq!(c.manifold_dimension(&x).unwrap(), dim, "{cf}");
            assert!(c.wrong_side_face_faces(&x).is_empty(), "{cf}");
        }
    }

    #[test]
    fn free_space_has_six_dimensions() {
        let c = Constraints::new(&ContactFormation::free(), &cube(), &corner()).unwrap();
        assert!(c.is_empty());
        assert_eq!(c.manifold_dimension(&Pose::identity()).unwrap(), 6);
    }

    #[test]
    fn face_face_triple_is_max_area_and_wrong_side_is_flagged() {
        let a = cube();
        // A square: any max-area triple is three of its corners; the first in loop order wins.
        let t = max_area_triple(&a, 0);
        assert_eq!(t, [3, 2, 1]);
        let c = Constraints::new(&cf("{face-face(top,floor)}"), &a, &corner()).unwrap();
        // Top face in the floor plane with the cube below the floor: equations hold, side wrong.
        let below = pose([0.5, 0.5, -H], UnitQuaternion::identity());
        assert!(c.residual(&below).unwrap().amax() < 1e-12);
        assert_eq!(c.wrong_side_face_faces(&below).len(), 1);
        let flipped = pose(
            [0.5, 0.5, H],
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI),
        );
        assert!(c.residual(&flipped).unwrap().amax() < 1e-12);
        assert!(c.wrong_side_face_faces(&flipped).is_empty());
    }

    #[test]
    fn parallel_edges_and_bad_poses_are_errors_not_panics() {
        let (a, b) = (cube(), corner());
        // Cube edge E(bottom ∩ side_px) is along y; the corner's floor/wall_x edge is along y.
        let (e_px, _) = bottom_edges();
        let fixed_y = (0..b.edges().len())
            .find(|&e| b.edge_direction(e).y.abs() > 1.0 - 1e-12)
            .unwrap();
        let c =
            Constraints::new(&cf(&format!("{{edge-edge(E{e_px},E{fixed_y})}}")), &a, &b).unwrap();
        let e = c.residual(&Pose::identity()).unwrap_err();
        assert!(matches!(e, ContactError::ParallelEdges { .. }), "{e}");
        let mut nan = Pose::identity();
        nan.translation.vector.x = f64::NAN;
        assert_eq!(c.jacobian(&nan).unwrap_err(), ContactError::NonFinitePose);
    }

    /// A PC of `kind` with features picked by the two indices (modulo the feature counts).
    fn pc_of(kind: PcKind, i: usize, k: usize) -> PrincipalContact {
        let (a, b) = (cube(), corner());
        let pick = |m: &Polyhedron, dim: usize, i: usize| match dim {
            2 => FeatureId::Face(i % m.faces().len()),
            1 => FeatureId::Edge(i % m.edges().len()),
            _ => FeatureId::Vertex(i % m.vertices().len()),
        };
        let (da, db) = kind.dimensions();
        PrincipalContact::new(kind, pick(&a, da, i), pick(&b, db, k)).unwrap()
    }

    fn arb_pose() -> impl Strategy<Value = Pose> {
        (
            prop::array::uniform3(-1.0f64..1.0),
            prop::array::uniform3(-2.0f64..2.0),
        )
            .prop_map(|(p, w)| {
                Isometry3::from_parts(
                    Translation3::new(p[0], p[1], p[2]),
                    so3::exp(&Vector3::new(w[0], w[1], w[2])),
                )
            })
    }

    /// A random single-PC case: its kind, the PC of the cube against the corner, its
    /// constraints and a random pose.
    fn single_pc_case() -> impl Strategy<Value = (PcKind, PrincipalContact, Constraints, Pose)> {
        (
            prop::sample::select(PcKind::ALL.to_vec()),
            0usize..64,
            0usize..64,
            arb_pose(),
        )
            .prop_map(|(kind, i, k, x)| {
                let pc = pc_of(kind, i, k);
                let cf = ContactFormation::new([pc]);
                let c = Constraints::new(&cf, &cube(), &corner()).unwrap();
                (kind, pc, c, x)
            })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        /// Analytic Jacobians match central differences of the residual under `perturb`,
        /// for every kind, at random poses.
        #[test]
        fn jacobians_match_finite_differences((kind, pc, c, x) in single_pc_case()) {
            let j = match c.jacobian(&x) {
                Ok(j) => j,
                Err(ContactError::ParallelEdges { .. }) => return Ok(()),
                Err(e) => panic!("{e}"),
            };
            prop_assert_eq!(j.shape(), (kind.equations(), 6));
            if let Row::LineLine { lines, .. } = &c.rows[0] {
                // Finite differences are inaccurate near the singular parallel configuration.
                prop_assume!(lines.sin_angle(&x) > 0.05);
            }
            let h = 1e-6;
            for col in 0..6 {
                let mut d = Vector6::zeros();
                d[col] = h;
                let fd = (c.residual(&perturb(&x, &d)).unwrap()
                    - c.residual(&perturb(&x, &-d)).unwrap()) / (2.0 * h);
                for row in 0..j.nrows() {
                    let err = (fd[row] - j[(row, col)]).abs();
                    prop_assert!(err < 1e-6 * (1.0 + j[(row, col)].abs()),
                        "{} row {} col {}: analytic {} fd {}", pc, row, col, j[(row, col)], fd[row]);
                }
            }
        }

        /// A single PC removes as many freedoms as it has equations at a generic pose.
        #[test]
        fn single_pc_rank_is_its_equation_count((kind, pc, c, x) in single_pc_case()) {
            if let Ok(dim) = c.manifold_dimension(&x) {
                prop_assert_eq!(dim, 6 - kind.equations(), "{}", pc);
            }
        }
    }
}
