//! [`QuasiStaticContact`]: where the object ends up when its mount pushes it against a rigid
//! environment.
//!
//! # The model
//!
//! The robot drives the flange; the object hangs on a stiff spring (the [`Mount`](super::Mount))
//! and the environment is rigid. With the mount's stiffness of eq 56 the spring–object system
//! has its natural frequencies far above the 30 Hz the sensor passes, so cfplan treats the
//! object as *massless and in equilibrium at every tick* (DESIGN.md §11, last paragraph):
//!
//! ```text
//!   X = N·exp(δ),   δ = argmin ½ (δ − δ_free)ᵀ H (δ − δ_free)   s.t.  g_i(X) ≥ 0  for all i
//! ```
//!
//! with `N = F·G` the nominal (unloaded) object pose, `δ` the mount deflection in object body
//! coordinates, `H = K_c + D/Δt` (stiffness plus the implicit damping term; `H = K_c` and
//! `δ_free = 0` without damping) and `g_i` the gap functions of the candidate contacts below.
//! The Lagrange multiplier `λ_i ≥ 0` of constraint `i` is the normal force (N) the environment
//! puts on the object there, so the **true contact wrench** is `Σ λ_i [u_i; c_i × u_i]` (body
//! coordinates), which equals minus the mount's wrench at equilibrium.
//!
//! # Candidate contacts and gaps
//!
//! A contact is a point `c` of the object (object coordinates) with a unit normal `u` (object
//! coordinates) along which the environment pushes, and a gap `g` (m, positive when apart):
//!
//! * **vertex–face**: an object vertex `a` over an environment face `n·x = d`:
//!   `g = n·(X a) − d`, `c = a`, `u = Rᵀ n`; only if `X a` projects inside the face polygon;
//! * **face–vertex**: an environment vertex `q` under an object face `n_A·x = d_A`:
//!   `g = n_A·(X⁻¹ q) − d_A`, `c = X⁻¹ q`, `u = −n_A`; only if `X⁻¹ q` projects inside the face;
//! * **edge–edge**: two *convex* edges whose closest points lie strictly inside both segments,
//!   `g = m·(P_A − P_B)` with `m ∥ e_A × e_B` chosen so that `m` lies in the environment edge's
//!   normal cone and `−m` in the object edge's; `c = X⁻¹ P_A`, `u = Rᵀ m`.
//!
//! Faces against faces and edges against faces need no own type: they are the sets of the
//! vertex contacts at their corners. Only pairs with `|g|` below the
//! [margin](ContactSolverConfig::margin) are candidates, so a vertex far behind a face of a
//! non-convex environment is not mistaken for a contact.
//!
//! For a body perturbation `ε` (`X → X exp(ε)`) every gap changes by `[u; c × u]·ε` to first
//! order — the wrench of a unit force `u` at `c`. With `ε = J_r(δ_k)(δ − δ_k)` the constraint is
//! linear in `δ` around the current iterate `δ_k`.
//!
//! # The solver
//!
//! Each call linearises the gaps at the start pose (last tick's object pose, feasible), solves
//! the small QP, and re-linearises at the result until the deflection stops changing (at most
//! [`relinearisations`](ContactSolverConfig::relinearisations) times; a sequential-QP
//! iteration, two or three linearisations on an ordinary tick).
//!
//! * **Frictionless** (the default): with `H = L Lᵀ` and `δ = δ_free + L⁻ᵀ y` the QP becomes
//!   `min ½|y|²` subject to `c_i·y ≥ r_i` — the projection of the origin onto a polyhedron in
//!   ℝ⁶ — solved *exactly* by the Goldfarb–Idnani dual active-set method: start from the
//!   unconstrained minimum, add the most violated constraint, drop active constraints whose
//!   multiplier would turn negative. The active normals stay linearly independent (at most six),
//!   so the heavily redundant contact sets of face contacts (a cube flat in a corner has about
//!   fifteen candidate points for three constraints) cost nothing extra and the result does not
//!   depend on convergence tolerances. Among equivalent force distributions it picks one with at
//!   most six loaded points; the total wrench is unique.
//! * **With friction**: projected Gauss–Seidel on the dual (one multiplier per row, updated in
//!   turn, normal rows clamped at zero, friction rows at `±μ λ_n`, the primal kept as
//!   `δ = δ_free + H⁻¹ Σ λ_i a_i`), at most [`max_sweeps`](ContactSolverConfig::max_sweeps)
//!   sweeps. It converges linearly, slowly for badly conditioned redundant contact sets.
//!
//! Both are deterministic (fixed iteration order) and allocation-free after the buffers have
//! grown to the largest candidate set (they are kept between calls).
//!
//! # Limits
//!
//! No dynamics: no inertia, no impacts, no bouncing — the object is where the spring's energy is
//! smallest. Friction is off by default: contact forces are then normal, so a tangential mount
//! deflection slides the object freely (sticking is ignored). With
//! [`friction`](ContactSolverConfig::friction) `μ > 0` each contact gets two tangential rows
//! whose multipliers are clamped to `±μ λ_n` (box-friction Gauss–Seidel: a pyramid, not the
//! exact cone, and static friction re-anchored every tick at the start pose).
//!
//! Contacts are found only within the margin of the start pose, so one call must not move the
//! nominal pose by more than about the margin ([`SimWorld`](super::SimWorld) sub-steps faster
//! ticks). Edges that are concave or flat never make edge–edge contacts (their faces' vertex
//! contacts do). Candidate search is brute force over all feature pairs (fine for models of
//! tens of features; a broad phase would be needed for large meshes). The constraints are the
//! *linearised* gaps, re-linearised to convergence, so the final penetration is at rounding
//! level (≈10⁻¹³ m in the tests) unless the linearisation budget runs out.

use nalgebra::{Matrix3, Point3, Vector3};

use super::mount::body_to_environment;
use crate::model::topology::Convexity;
use crate::model::{FeatureId, Polyhedron};
use crate::se3::{Matrix6, Pose, Vector6, Wrench, exp, right_jacobian};

/// Tuning of [`QuasiStaticContact`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactSolverConfig {
    /// Pairs whose gap is within `±margin` (m) of the linearisation pose are candidates.
    pub margin: f64,
    /// At most how many times the gaps are linearised and the QP solved per call (≥ 1); a call
    /// stops earlier once an iteration moves the deflection by less than 10⁻¹² (m, rad).
    /// Ordinary ticks take two or three; large jumps of the nominal pose take more.
    pub relinearisations: usize,
    /// Maximum steps of the active-set method (frictionless) or Gauss–Seidel sweeps (with
    /// friction) per QP.
    pub max_sweeps: usize,
    /// A QP is solved when no sweep changes any constraint value by more than this (m).
    pub tolerance: f64,
    /// A point within this distance (m) of a face polygon counts as inside it, an edge–edge
    /// closest point this far inside a segment counts as inside it.
    pub boundary_tolerance: f64,
    /// A candidate at the solution with a gap at most this (m) is reported as active.
    pub contact_tolerance: f64,
    /// Coulomb friction coefficient `μ` (0 = frictionless, the default). With `μ > 0` every
    /// contact also resists the slip of the object's material point since the start pose with a
    /// tangential force bounded by `μ` times its normal force: it sticks while the mount's
    /// tangential pull is inside the friction cone and slides to the cone's boundary otherwise.
    pub friction: f64,
}

impl Default for ContactSolverConfig {
    fn default() -> Self {
        Self {
            margin: 5e-3,
            relinearisations: 8,
            max_sweeps: 500,
            tolerance: 1e-12,
            boundary_tolerance: 1e-9,
            contact_tolerance: 1e-6,
            friction: 0.0,
        }
    }
}

/// The kind of a contact point: which body gives the point and which the plane.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactKind {
    /// An object vertex on an environment face.
    VertexFace,
    /// An environment vertex on an object face.
    FaceVertex,
    /// An object edge crossing an environment edge.
    EdgeEdge,
}

/// One contact point of the solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActiveContact {
    /// Vertex–face, face–vertex or edge–edge.
    pub kind: ContactKind,
    /// The object's feature (a vertex, face or edge of the object model).
    pub object: FeatureId,
    /// The environment's feature.
    pub environment: FeatureId,
    /// The contact point, environment frame.
    pub point: Point3<f64>,
    /// The unit normal along which the environment pushes the object, environment frame.
    pub normal: Vector3<f64>,
    /// The gap (m) at the solution: ≥ 0 apart from solver tolerance.
    pub gap: f64,
    /// The normal force (N) the environment exerts here, `≥ 0`.
    pub force: f64,
    /// The friction force (N, environment frame, perpendicular to `normal`) the environment
    /// exerts here; zero unless [`ContactSolverConfig::friction`] is set.
    pub friction: Vector3<f64>,
}

/// The result of [`QuasiStaticContact::solve`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactSolution {
    /// The object pose `X = N exp(δ)` (environment frame).
    pub pose: Pose,
    /// The mount deflection `δ` (object body coordinates, object origin).
    pub deflection: Vector6,
    /// The deepest penetration (m, ≥ 0): minus the smallest gap among the candidates at `pose`.
    pub penetration: f64,
    /// The wrench the **environment exerts on the object**, from the contact forces:
    /// [`Frame::Environment`](crate::se3::Frame::Environment), reduced to the object origin.
    pub contact_wrench: Wrench,
    /// Active-set steps (frictionless) or Gauss–Seidel sweeps (friction) used in total.
    pub sweeps: usize,
    /// Linearisations used (≤ [`ContactSolverConfig::relinearisations`]).
    pub linearisations: usize,
}

/// A face, precomputed for gap and inside tests.
#[derive(Debug, Clone)]
struct FaceGeom {
    normal: Vector3<f64>,
    offset: f64,
    origin: Point3<f64>,
    e1: Vector3<f64>,
    e2: Vector3<f64>,
    polygon: Vec<[f64; 2]>,
}

impl FaceGeom {
    /// Whether the projection of `p` onto the plane lies in the polygon or within `tol` of it.
    fn contains_projection(&self, p: &Point3<f64>, tol: f64) -> bool {
        let d = p - self.origin;
        let (x, y) = (d.dot(&self.e1), d.dot(&self.e2));
        let n = self.polygon.len();
        let mut inside = false;
        let mut near = f64::INFINITY;
        for i in 0..n {
            let [x0, y0] = self.polygon[i];
            let [x1, y1] = self.polygon[(i + 1) % n];
            if (y0 > y) != (y1 > y) && x < x0 + (y - y0) * (x1 - x0) / (y1 - y0) {
                inside = !inside;
            }
            let (ex, ey) = (x1 - x0, y1 - y0);
            let len2 = ex * ex + ey * ey;
            let t = if len2 > 0.0 {
                (((x - x0) * ex + (y - y0) * ey) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let (dx, dy) = (x - x0 - t * ex, y - y0 - t * ey);
            near = near.min((dx * dx + dy * dy).sqrt());
        }
        inside || near <= tol
    }
}

/// A convex edge with its two face normals.
#[derive(Debug, Clone, Copy)]
struct EdgeGeom {
    index: usize,
    a: Point3<f64>,
    b: Point3<f64>,
    n0: Vector3<f64>,
    n1: Vector3<f64>,
}

/// Whether `m` (perpendicular to the edge) lies in the cone spanned by the edge's face normals.
fn in_normal_cone(m: &Vector3<f64>, n0: &Vector3<f64>, n1: &Vector3<f64>) -> bool {
    let c = n0.dot(n1);
    let s = 1.0 - c * c;
    if s <= 1e-12 {
        return false;
    }
    let (m0, m1) = (m.dot(n0), m.dot(n1));
    let alpha = (m0 - c * m1) / s;
    let beta = (m1 - c * m0) / s;
    alpha >= -1e-9 && beta >= -1e-9
}

/// A polyhedron's vertices, faces and convex edges in the form the solver needs.
#[derive(Debug, Clone)]
struct Geometry {
    vertices: Vec<Point3<f64>>,
    faces: Vec<FaceGeom>,
    edges: Vec<EdgeGeom>,
}

impl Geometry {
    fn new(p: &Polyhedron) -> Self {
        let vertices: Vec<_> = (0..p.vertices().len()).map(|v| p.position(v)).collect();
        let faces = p
            .faces()
            .iter()
            .map(|f| {
                let normal = f.normal().into_inner();
                let origin = vertices[f.vertices()[0]];
                let seed = if normal.x.abs() < 0.9 {
                    Vector3::x()
                } else {
                    Vector3::y()
                };
                let e1 = normal.cross(&seed).normalize();
                let e2 = normal.cross(&e1);
                let polygon = f
                    .vertices()
                    .iter()
                    .map(|&v| {
                        let d = vertices[v] - origin;
                        [d.dot(&e1), d.dot(&e2)]
                    })
                    .collect();
                FaceGeom {
                    normal,
                    offset: f.offset(),
                    origin,
                    e1,
                    e2,
                    polygon,
                }
            })
            .collect();
        let edges = p
            .edges()
            .iter()
            .enumerate()
            .filter(|(_, e)| e.convexity() == Convexity::Convex)
            .map(|(index, e)| {
                let [v0, v1] = e.vertices();
                let [f0, f1] = e.faces();
                EdgeGeom {
                    index,
                    a: vertices[v0],
                    b: vertices[v1],
                    n0: p.faces()[f0].normal().into_inner(),
                    n1: p.faces()[f1].normal().into_inner(),
                }
            })
            .collect();
        Self {
            vertices,
            faces,
            edges,
        }
    }
}

/// One linearised candidate contact.
#[derive(Debug, Clone, Copy)]
struct Candidate {
    kind: ContactKind,
    object: FeatureId,
    environment: FeatureId,
    /// Contact point, object coordinates.
    c: Vector3<f64>,
    /// Normal (environment pushes object along it), object coordinates.
    u: Vector3<f64>,
    gap: f64,
}

/// `[u; c × u]`: the body wrench of a unit force along `u` at the point `c`, which is also the
/// gradient of a gap (or slip) along `u` at `c` for a body perturbation.
fn unit_wrench(c: &Vector3<f64>, u: &Vector3<f64>) -> Vector6 {
    let m = c.cross(u);
    Vector6::new(u.x, u.y, u.z, m.x, m.y, m.z)
}

/// Two unit tangents completing the unit normal `u` to a right-handed orthonormal basis.
fn tangents(u: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let seed = if u.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let t1 = u.cross(&seed).normalize();
    (t1, u.cross(&t1))
}

/// Per-candidate QP data.
#[derive(Debug, Clone, Copy)]
struct Row {
    candidate: usize,
    /// The force direction of this row in object coordinates: the normal, or a tangent.
    direction: Vector3<f64>,
    /// For a friction row, the index of its contact's normal row.
    friction_of: Option<usize>,
    /// The constraint `a·δ ≥ b` (or `=` for a friction row).
    a: Vector6,
    hinv_a: Vector6,
    diag: f64,
    b: f64,
    /// The same constraint whitened, `c·y ≥ r` with `δ = δ_free + L⁻ᵀ y`, `H = L Lᵀ`.
    c: Vector6,
    r: f64,
    lambda: f64,
}

/// The Goldfarb–Idnani dual active-set method for `min ½|y|²` subject to `c_i·y ≥ r_i` (the
/// whitened QP). It starts at the unconstrained minimum `y = 0` and adds the most violated
/// constraint, dropping active ones whose multiplier would turn negative, so the active
/// normals stay linearly independent (at most six) however redundant the contact set is.
/// Exact up to rounding; stops after `max_steps` steps. Writes the multipliers into the rows
/// and returns `y` and the number of steps.
fn active_set(rows: &mut [Row], tol: f64, max_steps: usize) -> (Vector6, usize) {
    let mut y = Vector6::zeros();
    let mut act = [0usize; 6];
    let mut lam = [0.0f64; 6];
    let mut n = 0;
    let mut q = [Vector6::zeros(); 6];
    let mut rr = Matrix6::zeros();
    let mut steps = 0;
    'outer: loop {
        let mut p = usize::MAX;
        let mut worst = -tol;
        for (i, r) in rows.iter().enumerate() {
            let s = r.c.dot(&y) - r.r;
            if s < worst && !act[..n].contains(&i) {
                worst = s;
                p = i;
            }
        }
        if p == usize::MAX {
            break;
        }
        let cp = rows[p].c;
        let mut lp = 0.0;
        loop {
            steps += 1;
            if steps > max_steps {
                break 'outer;
            }
            // Primal direction z (c_p off the active span) and dual direction d (R d = Qᵀ c_p).
            let mut qc = [0.0; 6];
            let mut z = cp;
            for j in 0..n {
                qc[j] = q[j].dot(&cp);
                z -= q[j] * qc[j];
            }
            let mut d = [0.0; 6];
            for j in (0..n).rev() {
                let mut s = qc[j];
                for k in j + 1..n {
                    s -= rr[(j, k)] * d[k];
                }
                d[j] = s / rr[(j, j)];
            }
            let mut t1 = f64::INFINITY;
            let mut block = usize::MAX;
            for j in 0..n {
                if d[j] > 1e-14 {
                    let t = lam[j] / d[j];
                    if t < t1 {
                        t1 = t;
                        block = j;
                    }
                }
            }
            let independent = n < 6 && z.norm() > 1e-9 * cp.norm();
            let t2 = if independent {
                -(cp.dot(&y) - rows[p].r) / z.dot(&cp)
            } else {
                f64::INFINITY
            };
            if !t1.is_finite() && !t2.is_finite() {
                break 'outer; // infeasible: the constraints contradict each other
            }
            let t = t1.min(t2);
            if t2.is_finite() {
                y += z * t;
            }
            for j in 0..n {
                lam[j] -= t * d[j];
            }
            lp += t;
            if t2 <= t1 {
                act[n] = p;
                lam[n] = lp;
                n += 1;
                factor(rows, &act[..n], &mut q, &mut rr);
                continue 'outer;
            }
            for j in block..n - 1 {
                act[j] = act[j + 1];
                lam[j] = lam[j + 1];
            }
            n -= 1;
            factor(rows, &act[..n], &mut q, &mut rr);
        }
    }
    for r in rows.iter_mut() {
        r.lambda = 0.0;
    }
    for j in 0..n {
        rows[act[j]].lambda = lam[j].max(0.0);
    }
    (y, steps)
}

/// Gram–Schmidt `N = Q R` of the active normals (columns `c_i`, `i ∈ act`).
fn factor(rows: &[Row], act: &[usize], q: &mut [Vector6; 6], rr: &mut Matrix6) {
    *rr = Matrix6::zeros();
    for (j, &i) in act.iter().enumerate() {
        let mut v = rows[i].c;
        for k in 0..j {
            // Twice, for orthogonality to rounding (classical Gram–Schmidt with reorthogonalisation).
            let h = q[k].dot(&v);
            v -= q[k] * h;
            rr[(k, j)] = h;
        }
        for k in 0..j {
            let h = q[k].dot(&v);
            v -= q[k] * h;
            rr[(k, j)] += h;
        }
        let norm = v.norm();
        rr[(j, j)] = norm;
        q[j] = if norm > 0.0 { v / norm } else { v };
    }
}

/// The quasi-static contact solver for one object against one rigid environment. See the
/// [module docs](self) for the model.
#[derive(Debug, Clone)]
pub struct QuasiStaticContact {
    object: Geometry,
    environment: Geometry,
    config: ContactSolverConfig,
    candidates: Vec<Candidate>,
    rows: Vec<Row>,
    /// The last QP's forces by feature pair: normal (N) and friction (object coordinates).
    forces: Vec<(ContactKind, FeatureId, FeatureId, f64, Vector3<f64>)>,
    active: Vec<ActiveContact>,
}

impl QuasiStaticContact {
    /// A solver for `object` (coordinates in its own frame) against `environment` (coordinates
    /// in the environment frame, which is also the frame of every pose here).
    pub fn new(object: &Polyhedron, environment: &Polyhedron, config: ContactSolverConfig) -> Self {
        Self {
            object: Geometry::new(object),
            environment: Geometry::new(environment),
            config,
            candidates: Vec::new(),
            rows: Vec::new(),
            forces: Vec::new(),
            active: Vec::new(),
        }
    }

    /// The largest distance (m) of an object vertex from the object origin.
    pub fn object_radius(&self) -> f64 {
        self.object
            .vertices
            .iter()
            .map(|v| v.coords.norm())
            .fold(0.0, f64::max)
    }

    /// The tuning.
    pub fn config(&self) -> &ContactSolverConfig {
        &self.config
    }

    /// The contacts of the last [`solve`](Self::solve): every candidate with gap at most
    /// [`contact_tolerance`](ContactSolverConfig::contact_tolerance) at the solution, with its
    /// force (zero for a contact that touches without load).
    pub fn active_contacts(&self) -> &[ActiveContact] {
        &self.active
    }

    /// The smallest gap (m) over all candidates within the margin at `pose`, or `+∞` when there
    /// are none. Negative means penetration.
    pub fn min_gap(&mut self, pose: &Pose) -> f64 {
        self.collect(pose);
        self.candidates
            .iter()
            .map(|c| c.gap)
            .fold(f64::INFINITY, f64::min)
    }

    /// Solves for the object pose: minimises `½ (δ − δ_free)ᵀ H (δ − δ_free)` over the
    /// deflection `δ` (object pose `N exp(δ)`, `nominal` = `N`) subject to non-penetration,
    /// starting from the feasible pose `start` (normally the previous tick's pose). `hessian`
    /// must be SPD (the mount's `K_c`, plus `D/Δt` with damping); if it is not, the unconstrained
    /// part falls back to the identity metric.
    pub fn solve(
        &mut self,
        nominal: &Pose,
        start: &Pose,
        hessian: &Matrix6,
        delta_free: &Vector6,
    ) -> ContactSolution {
        let (hinv, linv) = match hessian.cholesky() {
            Some(c) => (
                c.inverse(),
                c.l().try_inverse().unwrap_or_else(Matrix6::identity),
            ),
            None => (Matrix6::identity(), Matrix6::identity()),
        };
        let mut delta = crate::se3::log(&(nominal.inverse() * start));
        let mut sweeps = 0;
        let mut linearisations = 0;
        let mut body_wrench = Vector6::zeros();
        self.rows.clear();
        let mu = self.config.friction.max(0.0);
        for _ in 0..self.config.relinearisations.max(1) {
            linearisations += 1;
            let x = nominal * exp(&delta);
            self.collect(&x);
            let jr = right_jacobian(&delta);
            let rot = x.rotation;
            self.rows.clear();
            for (i, c) in self.candidates.iter().enumerate() {
                let normal_row = self.rows.len();
                let a = jr.transpose() * unit_wrench(&c.c, &c.u);
                let hinv_a = hinv * a;
                let diag = a.dot(&hinv_a);
                if diag <= 1e-300 {
                    continue;
                }
                self.rows.push(Row {
                    candidate: i,
                    direction: c.u,
                    friction_of: None,
                    a,
                    hinv_a,
                    diag,
                    b: a.dot(&delta) - c.gap,
                    c: Vector6::zeros(),
                    r: 0.0,
                    lambda: 0.0,
                });
                if mu > 0.0 {
                    // Slip of the object's material point at the contact since the start pose.
                    let slip = x * Point3::from(c.c) - start * Point3::from(c.c);
                    let (t1, t2) = tangents(&c.u);
                    for t in [t1, t2] {
                        let a = jr.transpose() * unit_wrench(&c.c, &t);
                        let hinv_a = hinv * a;
                        let diag = a.dot(&hinv_a);
                        self.rows.push(Row {
                            candidate: i,
                            direction: t,
                            friction_of: Some(normal_row),
                            a,
                            hinv_a,
                            diag,
                            b: a.dot(&delta) - (rot * t).dot(&slip),
                            c: Vector6::zeros(),
                            r: 0.0,
                            lambda: 0.0,
                        });
                    }
                }
            }
            let d = if mu > 0.0 {
                let (d, n) = self.gauss_seidel(delta_free, mu);
                sweeps += n;
                d
            } else {
                for r in self.rows.iter_mut() {
                    r.c = linv * r.a;
                    r.r = r.b - r.a.dot(delta_free);
                }
                let (y, n) = active_set(
                    &mut self.rows,
                    self.config.tolerance,
                    self.config.max_sweeps,
                );
                sweeps += n;
                delta_free + linv.transpose() * y
            };
            let converged = (d - delta).norm() <= 1e-12;
            delta = d;
            // The contact force's body wrench with the unit-force wrenches of this linearisation.
            body_wrench = Vector6::zeros();
            for r in &self.rows {
                body_wrench +=
                    unit_wrench(&self.candidates[r.candidate].c, &r.direction) * r.lambda;
            }
            if converged {
                break;
            }
        }
        let pose = nominal * exp(&delta);
        self.report(&pose);
        let penetration = self.candidates.iter().map(|c| -c.gap).fold(0.0, f64::max);
        ContactSolution {
            pose,
            deflection: delta,
            penetration,
            contact_wrench: body_to_environment(&pose, &body_wrench),
            sweeps,
            linearisations,
        }
    }

    /// Projected Gauss–Seidel on the dual, with the friction rows boxed by `±μ λ_n`. Returns the
    /// deflection and the sweeps used.
    fn gauss_seidel(&mut self, delta_free: &Vector6, mu: f64) -> (Vector6, usize) {
        let mut d = *delta_free;
        let mut sweeps = 0;
        for r in self.rows.iter_mut() {
            r.lambda = 0.0;
        }
        for _ in 0..self.config.max_sweeps {
            sweeps += 1;
            let mut change: f64 = 0.0;
            for k in 0..self.rows.len() {
                let (lo, hi) = match self.rows[k].friction_of {
                    None => (0.0, f64::INFINITY),
                    Some(n) => {
                        let bound = mu * self.rows[n].lambda;
                        (-bound, bound)
                    }
                };
                let r = &mut self.rows[k];
                let residual = r.b - r.a.dot(&d);
                let new = (r.lambda + residual / r.diag).clamp(lo, hi);
                let step = new - r.lambda;
                if step != 0.0 {
                    d += r.hinv_a * step;
                    r.lambda = new;
                    change = change.max((step * r.diag).abs());
                }
            }
            if change <= self.config.tolerance {
                break;
            }
        }
        (d, sweeps)
    }

    /// Re-collects the candidates at the final pose and fills the active contact list, with the
    /// forces of the last QP matched by feature pair.
    fn report(&mut self, pose: &Pose) {
        self.forces.clear();
        for r in &self.rows {
            let c = &self.candidates[r.candidate];
            let (normal, tangential) = match r.friction_of {
                None => (r.lambda, Vector3::zeros()),
                Some(_) => (0.0, r.direction * r.lambda),
            };
            match self.forces.last_mut() {
                Some(f) if r.friction_of.is_some() => f.4 += tangential,
                _ => self
                    .forces
                    .push((c.kind, c.object, c.environment, normal, tangential)),
            }
        }
        self.active.clear();
        self.collect(pose);
        let r = pose.rotation;
        for c in &self.candidates {
            if c.gap > self.config.contact_tolerance {
                continue;
            }
            let (force, friction) = self
                .forces
                .iter()
                .find(|f| f.0 == c.kind && f.1 == c.object && f.2 == c.environment)
                .map_or((0.0, Vector3::zeros()), |f| (f.3, r * f.4));
            self.active.push(ActiveContact {
                kind: c.kind,
                object: c.object,
                environment: c.environment,
                point: pose * Point3::from(c.c),
                normal: r * c.u,
                gap: c.gap,
                force,
                friction,
            });
        }
    }

    /// Fills `candidates` with every pair within the margin at object pose `x`.
    fn collect(&mut self, x: &Pose) {
        let margin = self.config.margin;
        let tol = self.config.boundary_tolerance;
        let r = x.rotation;
        let rt: Matrix3<f64> = r.to_rotation_matrix().into_inner().transpose();
        let xinv = x.inverse();
        self.candidates.clear();
        // Object vertices on environment faces.
        for (vi, a) in self.object.vertices.iter().enumerate() {
            let p = x * a;
            for (fi, f) in self.environment.faces.iter().enumerate() {
                let g = f.normal.dot(&p.coords) - f.offset;
                if g.abs() < margin && f.contains_projection(&p, tol) {
                    self.candidates.push(Candidate {
                        kind: ContactKind::VertexFace,
                        object: FeatureId::Vertex(vi),
                        environment: FeatureId::Face(fi),
                        c: a.coords,
                        u: rt * f.normal,
                        gap: g,
                    });
                }
            }
        }
        // Environment vertices on object faces.
        for (vi, q) in self.environment.vertices.iter().enumerate() {
            let aq = xinv * q;
            for (fi, f) in self.object.faces.iter().enumerate() {
                let g = f.normal.dot(&aq.coords) - f.offset;
                if g.abs() < margin && f.contains_projection(&aq, tol) {
                    self.candidates.push(Candidate {
                        kind: ContactKind::FaceVertex,
                        object: FeatureId::Face(fi),
                        environment: FeatureId::Vertex(vi),
                        c: aq.coords,
                        u: -f.normal,
                        gap: g,
                    });
                }
            }
        }
        // Convex edges against convex edges.
        for ea in &self.object.edges {
            let a0 = x * ea.a;
            let ua = r * (ea.b - ea.a);
            let (na0, na1) = (r * ea.n0, r * ea.n1);
            for eb in &self.environment.edges {
                let wb = eb.b - eb.a;
                let m = ua.cross(&wb);
                let mn = m.norm();
                if mn <= 1e-9 * ua.norm() * wb.norm() {
                    continue;
                }
                let rr = a0 - eb.a;
                let (aa, bb, ee) = (ua.dot(&ua), ua.dot(&wb), wb.dot(&wb));
                let (cc, ff) = (ua.dot(&rr), wb.dot(&rr));
                let den = aa * ee - bb * bb;
                let s = (bb * ff - cc * ee) / den;
                let t = (aa * ff - bb * cc) / den;
                let (sa, tb) = (tol / aa.sqrt(), tol / ee.sqrt());
                if !(s > sa && s < 1.0 - sa && t > tb && t < 1.0 - tb) {
                    continue;
                }
                let mut m = m / mn;
                if !(in_normal_cone(&m, &eb.n0, &eb.n1) && in_normal_cone(&(-m), &na0, &na1)) {
                    m = -m;
                    if !(in_normal_cone(&m, &eb.n0, &eb.n1) && in_normal_cone(&(-m), &na0, &na1)) {
                        continue;
                    }
                }
                let pa = a0 + ua * s;
                let pb = eb.a + wb * t;
                let g = m.dot(&(pa - pb));
                if g.abs() < margin {
                    self.candidates.push(Candidate {
                        kind: ContactKind::EdgeEdge,
                        object: FeatureId::Edge(ea.index),
                        environment: FeatureId::Edge(eb.index),
                        c: (xinv * pa).coords,
                        u: rt * m,
                        gap: g,
                    });
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::{PenetrationSolid, penetration_depth};
    use nalgebra::{Translation3, UnitQuaternion};

    pub(crate) fn model(name: &str) -> Polyhedron {
        Polyhedron::load(format!(
            "{}/fixtures/models/{name}.json",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap()
    }

    fn solid(p: &Polyhedron) -> PenetrationSolid {
        let faces: Vec<Vec<usize>> = p.faces().iter().map(|f| f.vertices().to_vec()).collect();
        PenetrationSolid::new(
            (0..p.vertices().len()).map(|v| p.position(v)).collect(),
            &faces,
        )
        .unwrap()
    }

    fn k() -> Matrix6 {
        crate::sim::eq56_stiffness()
    }

    fn at(x: f64, y: f64, z: f64) -> Pose {
        Pose::from_parts(Translation3::new(x, y, z), UnitQuaternion::identity())
    }

    /// Solves from a start pose `lift` above the nominal one (a feasible start).
    fn solve(env: &str, nominal: Pose, start: Pose) -> (ContactSolution, Vec<ActiveContact>) {
        let cube = model("cube_0.25");
        let e = model(env);
        let mut s = QuasiStaticContact::new(&cube, &e, ContactSolverConfig::default());
        let sol = s.solve(&nominal, &start, &k(), &Vector6::zeros());
        let pen = penetration_depth(
            &solid(&cube),
            &sol.pose,
            &solid(&e),
            &Pose::identity(),
            1e-7,
        );
        assert!(!pen.penetrates, "parry finds penetration {}", pen.depth);
        (sol, s.active_contacts().to_vec())
    }

    #[test]
    fn cube_pressed_1mm_into_the_table_rests_on_it_with_50_newton() {
        let (sol, active) = solve("table", at(0.0, 0.0, 0.124), at(0.0, 0.0, 0.126));
        assert!(sol.penetration < 1e-9, "{}", sol.penetration);
        assert!((sol.pose.translation.z - 0.125).abs() < 1e-9);
        let w = sol.contact_wrench;
        assert!(
            (w.force - Vector3::new(0.0, 0.0, 50.0)).norm() < 1e-6,
            "{:?}",
            w.force
        );
        assert!(w.torque.norm() < 1e-6);
        assert_eq!(w.ref_point, Point3::from(sol.pose.translation.vector));
        // The four bottom vertices on the top face, sharing the load.
        assert_eq!(active.len(), 4);
        assert!(active.iter().all(|c| c.kind == ContactKind::VertexFace));
        let total: f64 = active.iter().map(|c| c.force).sum();
        assert!((total - 50.0).abs() < 1e-6);
    }

    #[test]
    fn released_cube_has_no_contact_force() {
        let (sol, active) = solve("table", at(0.0, 0.0, 0.126), at(0.0, 0.0, 0.1252));
        assert!(sol.contact_wrench.to_vector().norm() < 1e-12);
        assert!(sol.deflection.norm() < 1e-12);
        assert!(active.is_empty());
    }

    #[test]
    fn tilted_cube_on_its_edge_gets_the_edge_force_and_torque() {
        let theta: f64 = 0.1;
        let rot = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), theta);
        let h = 0.125 * (theta.sin() + theta.cos());
        let nominal = Pose::from_parts(Translation3::new(0.0, 0.0, h - 1e-3), rot);
        let start = Pose::from_parts(Translation3::new(0.0, 0.0, h + 1e-3), rot);
        let (sol, active) = solve("table", nominal, start);
        assert!(sol.penetration < 1e-9);
        // Linear prediction: f (1/k_t + r_y²/k_r) = 1 mm with the lever r_y of the edge.
        let r_y = -0.125 * (theta.cos() - theta.sin());
        let f = 1e-3 / (1.0 / 50e3 + r_y * r_y / 1e3);
        let w = sol.contact_wrench;
        assert!((w.force.z / f - 1.0).abs() < 0.02, "{} vs {f}", w.force.z);
        assert!(w.force.xy().norm() < 1e-6);
        // Torque about the object origin of a vertical force on the edge line.
        let lever = active[0].point - Point3::from(sol.pose.translation.vector);
        assert!((w.torque.x - lever.y * w.force.z).abs() < 1e-6 * f);
        assert!(w.torque.x < 0.0);
        assert_eq!(active.len(), 2);
        assert!(active.iter().all(|c| (c.point.z).abs() < 1e-9));
    }

    #[test]
    fn cube_pushed_into_the_corner_touches_three_faces_without_penetration() {
        let c = 0.125;
        let (sol, active) = solve(
            "corner",
            at(c - 1e-3, c - 1e-3, c - 1e-3),
            at(c + 1e-3, c + 1e-3, c + 1e-3),
        );
        assert!(sol.penetration < 1e-9, "{}", sol.penetration);
        let p = sol.pose.translation.vector;
        assert!((p - Vector3::new(c, c, c)).norm() < 1e-9, "{p:?}");
        let w = sol.contact_wrench;
        assert!(
            (w.force - Vector3::new(50.0, 50.0, 50.0)).norm() < 1e-6,
            "{:?}",
            w.force
        );
        assert!(w.torque.norm() < 1e-6);
        let mut faces: Vec<FeatureId> = active
            .iter()
            .filter(|a| a.kind == ContactKind::VertexFace)
            .map(|a| a.environment)
            .collect();
        faces.sort();
        faces.dedup();
        assert_eq!(
            faces,
            vec![FeatureId::Face(0), FeatureId::Face(1), FeatureId::Face(2)]
        );
    }

    #[test]
    fn cube_edge_across_the_table_edge_makes_an_edge_edge_contact() {
        // Cube on one edge (45° about x), that edge along x, hanging over the table's +x side.
        let rot = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_4);
        let h = 0.125 * std::f64::consts::SQRT_2;
        let tilt = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.05);
        let nominal = Pose::from_parts(Translation3::new(0.52, 0.0, h - 1e-3), tilt * rot);
        let start = Pose::from_parts(Translation3::new(0.52, 0.0, h + 0.02), tilt * rot);
        let cube = model("cube_0.25");
        let e = model("table");
        let mut s = QuasiStaticContact::new(&cube, &e, ContactSolverConfig::default());
        // Walk down in 0.5 mm steps so each solve starts within the margin.
        let mut pose = start;
        let mut sol = s.solve(&start, &start, &k(), &Vector6::zeros());
        for i in 1..=60 {
            let z = (h + 0.02 - i as f64 * 5e-4).max(h - 1e-3);
            let n = Pose::from_parts(Translation3::new(0.52, 0.0, z), tilt * rot);
            sol = s.solve(&n, &pose, &k(), &Vector6::zeros());
            pose = sol.pose;
        }
        let _ = nominal;
        assert!(sol.penetration < 1e-8, "{}", sol.penetration);
        let kinds: Vec<ContactKind> = s.active_contacts().iter().map(|c| c.kind).collect();
        assert!(
            kinds.contains(&ContactKind::EdgeEdge),
            "{:?}",
            s.active_contacts()
        );
        let pen = penetration_depth(
            &solid(&cube),
            &sol.pose,
            &solid(&e),
            &Pose::identity(),
            1e-7,
        );
        assert!(!pen.penetrates, "{}", pen.depth);
        assert!(sol.contact_wrench.force.z > 1.0);
    }

    #[test]
    fn coulomb_friction_sticks_inside_the_cone_and_slides_on_its_boundary() {
        let cube = model("cube_0.25");
        let table = model("table");
        let config = ContactSolverConfig {
            friction: 0.5,
            ..ContactSolverConfig::default()
        };
        let mut s = QuasiStaticContact::new(&cube, &table, config);
        let rest = s.solve(
            &at(0.0, 0.0, 0.124),
            &at(0.0, 0.0, 0.126),
            &k(),
            &Vector6::zeros(),
        );
        assert!((rest.contact_wrench.force.z - 50.0).abs() < 1e-6);
        // Flange 0.1 mm to the side: 5 N of pull < μN = 25 N, the cube sticks.
        let stick = s.solve(&at(1e-4, 0.0, 0.124), &rest.pose, &k(), &Vector6::zeros());
        assert!(
            stick.pose.translation.x.abs() < 1e-9,
            "{}",
            stick.pose.translation.x
        );
        let w = stick.contact_wrench;
        assert!((w.force.x + 5.0).abs() < 1e-3, "{:?}", w.force);
        assert!((w.force.z - 50.0).abs() < 1e-3);
        let friction: Vector3<f64> = s.active_contacts().iter().map(|c| c.friction).sum();
        assert!((friction.x + 5.0).abs() < 1e-3);
        // Flange 1 mm to the side: 50 N of pull > 25 N, the cube slides until the pull is μN.
        let slide = s.solve(&at(1e-3, 0.0, 0.124), &stick.pose, &k(), &Vector6::zeros());
        let w = slide.contact_wrench;
        assert!((w.force.x + 25.0).abs() < 0.05, "{:?}", w.force);
        assert!(
            (slide.pose.translation.x - 0.5e-3).abs() < 2e-6,
            "{}",
            slide.pose.translation.x
        );
        assert!(slide.penetration < 1e-9);
        // Without friction the cube follows the flange with no tangential force.
        let mut free = QuasiStaticContact::new(&cube, &table, ContactSolverConfig::default());
        let rest = free.solve(
            &at(0.0, 0.0, 0.124),
            &at(0.0, 0.0, 0.126),
            &k(),
            &Vector6::zeros(),
        );
        let moved = free.solve(&at(1e-3, 0.0, 0.124), &rest.pose, &k(), &Vector6::zeros());
        assert!((moved.pose.translation.x - 1e-3).abs() < 1e-9);
        assert!(moved.contact_wrench.force.x.abs() < 1e-9);
    }

    /// A random walk of the nominal pose around the corner (up to 3 mm into the walls, tilts up
    /// to ~0.1 rad): every solution is free of penetration (ours and parry's check) and in
    /// equilibrium with the mount.
    #[test]
    fn random_walk_in_the_corner_never_penetrates_and_balances_the_mount() {
        use crate::sim::Mount;
        use rand::{Rng, SeedableRng};
        let cube = model("cube_0.25");
        let corner = model("corner");
        let (cs, es) = (solid(&cube), solid(&corner));
        let mut s = QuasiStaticContact::new(&cube, &corner, ContactSolverConfig::default());
        let mount = Mount::new(k(), Pose::identity()).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let base = Vector3::repeat(0.125);
        let mut pose = at(0.13, 0.13, 0.13);
        let mut worst: f64 = 0.0;
        let mut max_contacts = 0;
        let mut max_lin = 0;
        let mut kinds = std::collections::BTreeSet::new();
        for i in 0..400 {
            let phase = i as f64 * 0.05;
            let offset = Vector3::new(phase.sin(), (1.3 * phase).cos(), (0.7 * phase).sin()) * 2e-3
                - Vector3::repeat(1e-3);
            let axis = Vector3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            );
            let rot = UnitQuaternion::from_scaled_axis(axis * 0.06 * (0.3 * phase).sin());
            let nominal = Pose::from_parts(Translation3::from(base + offset), rot);
            let sol = s.solve(&nominal, &pose, &k(), &Vector6::zeros());
            worst = worst.max(sol.penetration);
            let p = penetration_depth(&cs, &sol.pose, &es, &Pose::identity(), 1e-7);
            assert!(
                !p.penetrates,
                "step {i}: parry depth {} witness {:?}, ours {}, sweeps {} lin {}, contacts {:?}, pose {:?}",
                p.depth,
                p.witness,
                sol.penetration,
                sol.sweeps,
                sol.linearisations,
                s.active_contacts().len(),
                sol.pose
            );
            let spring = mount.spring_wrench(&nominal, &sol.pose, &Vector6::zeros());
            let balance = sol.contact_wrench.to_vector() + spring.to_vector();
            assert!(
                balance.norm() < 1e-6 * (1.0 + spring.to_vector().norm()),
                "step {i}: {balance:?}"
            );
            max_contacts = max_contacts.max(s.active_contacts().len());
            kinds.extend(s.active_contacts().iter().map(|c| format!("{:?}", c.kind)));
            max_lin = max_lin.max(sol.linearisations);
            pose = sol.pose;
        }
        assert!(worst < 1e-8, "penetration {worst}");
        assert!(max_contacts >= 3, "{max_contacts}");
        eprintln!(
            "random walk: worst penetration {worst:e}, up to {max_contacts} contacts, kinds {kinds:?}"
        );
    }

    #[test]
    fn an_initially_penetrating_start_is_pushed_out() {
        let (sol, _) = solve("table", at(0.0, 0.0, 0.124), at(0.0, 0.0, 0.123));
        assert!(sol.penetration < 1e-9);
        assert!((sol.pose.translation.z - 0.125).abs() < 1e-9);
    }

    #[test]
    fn solve_is_deterministic() {
        let a = solve("corner", at(0.12, 0.12, 0.12), at(0.127, 0.127, 0.127)).0;
        let b = solve("corner", at(0.12, 0.12, 0.12), at(0.127, 0.127, 0.127)).0;
        assert_eq!(a, b);
    }
}
