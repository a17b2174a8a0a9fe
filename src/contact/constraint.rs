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
        a: Vector3<f64>,
        u: Vector3<f64>,
        b: Vector3<f64>,
        w: Vector3<f64>,
        pc: PrincipalContact,
    },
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
            Row::LineLine { a, u, b, w, pc } => {
                let ra = rot * a;
                let ru = rot * u;
                let c = ru.cross(w);
                let s = c.norm();
                if s.is_nan() || s < PARALLEL_SIN_TOLERANCE {
                    return Err(ContactError::ParallelEdges {
                        moving: pc.moving(),
                        fixed: pc.fixed(),
                        sin_angle: s,
                    });
                }
                let ch = c / s;
                let g = ra + p - b;
                let r = g.dot(&ch);
                let jr = ra.cross(&ch) + ru.cross(&w.cross(&(g - r * ch))) / s;
                (r, pack(ch, jr))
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
                    a: moving.edge_points(mi)[0].coords,
                    u: moving.edge_direction(mi).into_inner(),
                    b: fixed.edge_points(fi)[0].coords,
                    w: fixed.edge_direction(fi).into_inner(),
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
    let ok = pose.translation.vector.iter().all(|x| x.is_finite())
        && pose.rotation.coords.iter().all(|x| x.is_finite());
    if ok {
        Ok(())
    } else {
        Err(ContactError::NonFinitePose)
    }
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
