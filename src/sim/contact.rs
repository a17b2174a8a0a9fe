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

mod candidates;
mod solver;

use nalgebra::{Point3, Vector3};

use super::mount::body_to_environment;
use crate::model::{FeatureId, Polyhedron};
use crate::se3::{Matrix6, Pose, Vector6, Wrench, exp, right_jacobian};
use candidates::{Candidate, Geometry, collect};
use solver::{Row, active_set, gauss_seidel, tangents, unit_wrench};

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
        self.collect_at(pose);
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
            self.collect_at(&x);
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
                let (d, n) = gauss_seidel(
                    &mut self.rows,
                    delta_free,
                    mu,
                    self.config.max_sweeps,
                    self.config.tolerance,
                );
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
        self.collect_at(pose);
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
    fn collect_at(&mut self, x: &Pose) {
        collect(
            &self.object,
            &self.environment,
            x,
            self.config.margin,
            self.config.boundary_tolerance,
            &mut self.candidates,
        );
    }
}

#[cfg(test)]
mod tests;
