//! [`SimWorld`]: the arm, the mount, the object, the environment and the sensor, stepped
//! together — the plant the executor's hybrid controller closes its loop around.
//!
//! # Frames
//!
//! * The **environment frame** ([`Frame::Environment`]) is the task frame: environment polyhedron
//!   coordinates, object poses, commands and every output are in it.
//! * The **robot base** sits at `B` (its pose in the environment). The arm reports the flange
//!   pose `F_b` in its base frame, so the flange in the environment is `F = B·F_b`.
//! * The object's nominal pose is `N = F·G` ([`Mount::offset`]); its actual pose `X` comes from
//!   the [quasi-static contact solve](super::contact).
//!
//! # A tick ([`SimWorld::step`])
//!
//! 1. The command is a twist **for the object**, in the environment frame, reduced to any
//!    point. The flange is rigidly offset from the nominal object pose, so the same rigid-body
//!    motion (the same screw) moves both: the command is only re-expressed in the base frame
//!    (`Twist::expressed_in` with `B⁻¹`) and handed to the arm, which resolves it at its own
//!    flange. The mount's deflection is deliberately *not* compensated: a real controller can
//!    only move the flange, and the deflection is what the wrench loop works through.
//! 2. The arm integrates its ideal joint velocity loops for `dt` ([`SimulatedArm::step_twist`]).
//! 3. The object pose is solved for the new flange pose, starting from the previous pose. If
//!    the nominal pose moved by more than half the solver's candidate margin (translation plus
//!    rotation times the object's radius), the tick is split into up to [`MAX_SUBSTEPS`]
//!    sub-steps along the screw between the old and new nominal poses, so a fast motion cannot
//!    jump over a contact.
//! 4. The sensor low-passes the mount's wrench (read as environment on object) and the
//!    differentiated object pose.
//!
//! ```
//! use cfplan::model::Polyhedron;
//! use cfplan::se3::{Frame, Pose, Twist};
//! use cfplan::sim::{SimConfig, SimWorld};
//! use nalgebra::{Point3, Translation3, UnitQuaternion, Vector3};
//!
//! let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/models/");
//! let cube = Polyhedron::load(format!("{dir}cube_0.25.json")).unwrap();
//! let table = Polyhedron::load(format!("{dir}table.json")).unwrap();
//! // The cube 1 mm above the table top.
//! let x0 = Pose::from_parts(Translation3::new(0.0, 0.0, 0.126), UnitQuaternion::identity());
//! let mut world = SimWorld::with_object_at(&cube, &table, x0, &SimConfig::default()).unwrap();
//! // Lower the object at 1 cm/s for 0.2 s: 1 mm of travel to the table, 1 mm into the mount.
//! let down = Twist::new(-Vector3::z() * 0.01, Vector3::zeros(), Frame::Environment, Point3::origin());
//! for _ in 0..200 {
//!     world.step(&down, 1e-3).unwrap();
//! }
//! let still = Twist::zero(Frame::Environment, Point3::origin());
//! let mut out = world.step(&still, 1e-3).unwrap();
//! for _ in 0..100 {
//!     out = world.step(&still, 1e-3).unwrap();
//! }
//! assert!(out.penetration < 1e-6);
//! assert!((out.measured_wrench.force.z - 50.0).abs() < 1.0); // K·1 mm, pushing up
//! ```

use nalgebra::{Point3, Translation3, Vector3};

use super::arm::SimulatedArm;
use super::contact::{ActiveContact, ContactSolverConfig, QuasiStaticContact};
use super::mount::{Mount, MountError, body_to_environment};
use super::sensor::{SensorConfig, WrenchSensor};
use super::velocity_resolution::ResolveError;
use crate::control::ControllerGains;
use crate::model::Polyhedron;
use crate::se3::{Frame, FrameChange, FrameError, Matrix6, Pose, Twist, Vector6, Wrench, exp, log};

/// Why a tick or a construction was refused. A refused tick leaves the world unchanged.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The command is not in the environment frame.
    #[error(transparent)]
    Frame(#[from] FrameError),
    /// The arm could not resolve or apply the command.
    #[error(transparent)]
    Resolve(#[from] ResolveError),
    /// The mount's parameters are invalid.
    #[error(transparent)]
    Mount(#[from] MountError),
    /// The time step is not a finite positive number.
    #[error("time step {0} s is not finite and positive")]
    BadTimeStep(f64),
    /// The command has a NaN or infinite coordinate.
    #[error("command twist is not finite")]
    NonFiniteCommand,
    /// The start pose is out of the arm's reach from a base centred on the workspace centre.
    #[error(
        "the start pose is {distance:.3} m from the workspace centre and the arm cannot reach it \
         (flange error {error:.2e} after inverse kinematics); move the workspace centre closer"
    )]
    Unreachable {
        /// Distance (m) between the start position and the workspace centre.
        distance: f64,
        /// The remaining flange error (m + rad).
        error: f64,
    },
}

/// Everything [`SimWorld::with_object_at`] needs besides the geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimConfig {
    /// `K_c` (eq 56 by default), object body coordinates at the object origin.
    pub mount_stiffness: Matrix6,
    /// Mount damping `D` (zero by default).
    pub mount_damping: Matrix6,
    /// Distance (m) from the flange origin to the object origin along the flange's `z` axis.
    pub mount_length: f64,
    /// The sensor.
    pub sensor: SensorConfig,
    /// The contact solver.
    pub solver: ContactSolverConfig,
    /// Where to centre the robot's workspace (environment frame), e.g. the centroid of the
    /// planned path's positions. `None`: the object's start position. See
    /// [`SimWorld::with_object_at`].
    pub workspace_centre: Option<Point3<f64>>,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            mount_stiffness: ControllerGains::default().mount_stiffness,
            mount_damping: Matrix6::zeros(),
            mount_length: 0.15,
            sensor: SensorConfig::default(),
            solver: ContactSolverConfig::default(),
            workspace_centre: None,
        }
    }
}

/// What one tick reports. Twists and wrenches are in [`Frame::Environment`], reduced to the
/// object origin of `measured_pose`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimOutput {
    /// Simulated time after the tick (s).
    pub time: f64,
    /// The object's pose `X` after the contact solve (exact; no noise).
    pub measured_pose: Pose,
    /// `N = F·G`: the object pose the robot's kinematics would report (mount deflection not
    /// included).
    pub nominal_pose: Pose,
    /// The low-passed (and, if configured, noisy) twist from the differentiated object pose.
    pub measured_twist: Twist,
    /// The sensor reading: the low-passed (noisy) wrench the **environment exerts on the
    /// object**.
    pub measured_wrench: Wrench,
    /// The unfiltered contact wrench, environment on object, from the contact forces.
    pub true_wrench: Wrench,
    /// The deepest penetration (m, ≥ 0) at `measured_pose`.
    pub penetration: f64,
    /// How many contact points are active; the points are [`SimWorld::active_contacts`].
    pub contact_count: usize,
}

/// The simulated plant. See the [module docs](self).
#[derive(Debug, Clone)]
pub struct SimWorld {
    arm: SimulatedArm,
    base: Pose,
    mount: Mount,
    contact: QuasiStaticContact,
    sensor: WrenchSensor,
    object_pose: Pose,
    deflection: Vector6,
    last_nominal: Pose,
    time: f64,
}

/// The most sub-steps [`SimWorld::step`] splits one tick into.
pub const MAX_SUBSTEPS: usize = 64;

impl SimWorld {
    /// A world from its parts: `arm` (at its current configuration), the robot base pose `base`
    /// in the environment, the `mount`, the `object` (own coordinates) and the `environment`
    /// (environment coordinates). The object starts at its nominal pose; if that penetrates,
    /// the first tick pushes it out.
    pub fn new(
        arm: SimulatedArm,
        base: Pose,
        mount: Mount,
        object: &Polyhedron,
        environment: &Polyhedron,
        sensor: SensorConfig,
        solver: ContactSolverConfig,
    ) -> Self {
        let object_pose = mount.nominal_pose(&(base * arm.flange_pose()));
        Self {
            arm,
            base,
            mount,
            contact: QuasiStaticContact::new(object, environment, solver),
            sensor: WrenchSensor::new(sensor),
            object_pose,
            deflection: Vector6::zeros(),
            last_nominal: object_pose,
            time: 0.0,
        }
    }

    /// A world with the default Kuka 361, placed so that the object starts, unloaded, at `x0`
    /// (environment frame).
    ///
    /// The base is upright (its rotation is the identity: `z` up like the environment's) and
    /// translated so that the usual start configuration holds the object at the workspace
    /// centre ([`SimConfig::workspace_centre`], with `x0`'s orientation; `x0` itself when
    /// unset). The arm then moves to `x0` by inverse kinematics. Centring the base on the
    /// planned motion rather than on its first pose keeps the arm away from the stretched-elbow
    /// singularity at the far end of a long path: the paper leaves singular configurations out
    /// of scope (footnote 5), so the simulated robot is placed like a real cell would be. The
    /// mount offset `G` puts the object `config.mount_length` along the flange's `z` axis, with
    /// the orientation that makes `F·G = x0` at the start configuration.
    pub fn with_object_at(
        object: &Polyhedron,
        environment: &Polyhedron,
        x0: Pose,
        config: &SimConfig,
    ) -> Result<Self, SimError> {
        let mut arm = SimulatedArm::default();
        let fb = arm.flange_pose();
        let g = Pose::from_parts(
            Translation3::from(Vector3::z() * config.mount_length),
            fb.rotation.inverse() * x0.rotation,
        );
        let mount = Mount::new(config.mount_stiffness, g)?.with_damping(config.mount_damping)?;
        let centre = config.workspace_centre.map_or(x0, |c| {
            Pose::from_parts(Translation3::from(c.coords), x0.rotation)
        });
        // B·F_b·G = centre, with B's rotation the identity by the choice of G's rotation.
        let b = centre * g.inverse() * fb.inverse();
        let base = Pose::from_parts(b.translation, nalgebra::UnitQuaternion::identity());
        if config.workspace_centre.is_some() {
            let target = base.inverse() * x0 * g.inverse();
            let error = arm.move_to(&target, 1e-12, 200)?;
            if error > 1e-9 {
                return Err(SimError::Unreachable {
                    distance: (centre.translation.vector - x0.translation.vector).norm(),
                    error,
                });
            }
        }
        let mut world = Self::new(
            arm,
            base,
            mount,
            object,
            environment,
            config.sensor,
            config.solver,
        );
        world.object_pose = x0;
        world.last_nominal = x0;
        Ok(world)
    }

    /// One tick of `dt` seconds with the object command `command` (see the [module
    /// docs](self)).
    pub fn step(&mut self, command: &Twist, dt: f64) -> Result<SimOutput, SimError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(SimError::BadTimeStep(dt));
        }
        if !command.is_finite() {
            return Err(SimError::NonFiniteCommand);
        }
        let to_base = FrameChange::new(Frame::Environment, Frame::RobotBase, self.base.inverse());
        let t_base = command.expressed_in(&to_base)?;
        self.arm.step_twist(&t_base, dt)?;
        self.time += dt;

        let nominal = self.nominal_pose();
        // A tick that moves the nominal pose by more than half the candidate margin is split
        // into sub-steps along the screw between the two nominal poses, so no contact is jumped.
        let xi = log(&(self.last_nominal.inverse() * nominal));
        let travel = xi.fixed_rows::<3>(0).norm()
            + xi.fixed_rows::<3>(3).norm() * self.contact.object_radius();
        let half_margin = 0.5 * self.contact.config().margin;
        let substeps = if half_margin > 0.0 {
            ((travel / half_margin).ceil() as usize).clamp(1, MAX_SUBSTEPS)
        } else {
            1
        };
        let h_dt = dt / substeps as f64;
        let k = *self.mount.stiffness();
        let d_dt = self.mount.damping() / h_dt;
        let h = k + d_dt;
        let chol = h.cholesky();
        let start_deflection = self.deflection;
        let mut pose = self.object_pose;
        let mut deflection = self.deflection;
        let mut sol = None;
        for i in 1..=substeps {
            let n_i = if i == substeps {
                nominal
            } else {
                self.last_nominal * exp(&(xi * (i as f64 / substeps as f64)))
            };
            let delta_free = chol
                .as_ref()
                .map_or(Vector6::zeros(), |c| c.solve(&(d_dt * deflection)));
            let s = self.contact.solve(&n_i, &pose, &h, &delta_free);
            pose = s.pose;
            deflection = s.deflection;
            sol = Some(s);
        }
        let Some(sol) = sol else {
            return Err(SimError::BadTimeStep(dt));
        };
        self.last_nominal = nominal;
        let rate = (sol.deflection - start_deflection) / dt;
        let on_object = self.mount.body_wrench(&sol.deflection, &rate);
        self.object_pose = sol.pose;
        self.deflection = sol.deflection;

        let here = Point3::from(sol.pose.translation.vector);
        let reading = body_to_environment(&sol.pose, &(-on_object));
        let measured_wrench = self.sensor.measure_wrench(&reading, here, dt);
        let measured_twist = self.sensor.measure_twist(&sol.pose, dt);
        Ok(SimOutput {
            time: self.time,
            measured_pose: sol.pose,
            nominal_pose: nominal,
            measured_twist,
            measured_wrench,
            true_wrench: sol.contact_wrench,
            penetration: sol.penetration,
            contact_count: self.contact.active_contacts().len(),
        })
    }

    /// The contact points of the last tick (empty before the first).
    pub fn active_contacts(&self) -> &[ActiveContact] {
        self.contact.active_contacts()
    }

    /// The arm.
    pub fn arm(&self) -> &SimulatedArm {
        &self.arm
    }

    /// `B`: the robot base pose in the environment.
    pub fn base_pose(&self) -> &Pose {
        &self.base
    }

    /// The mount.
    pub fn mount(&self) -> &Mount {
        &self.mount
    }

    /// `F = B·F_b`: the flange pose in the environment.
    pub fn flange_pose(&self) -> Pose {
        self.base * self.arm.flange_pose()
    }

    /// `N = F·G`: the unloaded object pose for the current flange pose.
    pub fn nominal_pose(&self) -> Pose {
        self.mount.nominal_pose(&self.flange_pose())
    }

    /// The object's pose `X` after the last tick.
    pub fn object_pose(&self) -> &Pose {
        &self.object_pose
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.time
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::ElementaryContact;
    use crate::control::HybridController;
    use crate::task_generator::{Setpoint, Subspaces};
    use nalgebra::UnitQuaternion;

    fn model(name: &str) -> Polyhedron {
        Polyhedron::load(format!(
            "{}/fixtures/models/{name}.json",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap()
    }

    fn at(x: f64, y: f64, z: f64) -> Pose {
        Pose::from_parts(Translation3::new(x, y, z), UnitQuaternion::identity())
    }

    fn twist(v: Vector3<f64>) -> Twist {
        Twist::new(v, Vector3::zeros(), Frame::Environment, Point3::origin())
    }

    /// Runs `ticks` ticks of `command` at 1 kHz and returns the last output.
    fn run(world: &mut SimWorld, command: &Twist, ticks: usize) -> SimOutput {
        let mut out = None;
        for _ in 0..ticks {
            out = Some(world.step(command, 1e-3).unwrap());
        }
        out.unwrap()
    }

    #[test]
    fn the_start_pose_is_where_it_was_asked_and_the_base_is_upright() {
        let x0 = at(0.3, 0.2, 0.4);
        let w = SimWorld::with_object_at(
            &model("cube_0.25"),
            &model("corner"),
            x0,
            &SimConfig::default(),
        )
        .unwrap();
        let n = w.nominal_pose();
        assert!((n.translation.vector - x0.translation.vector).norm() < 1e-12);
        assert!(n.rotation.angle_to(&x0.rotation) < 1e-12);
        assert!(w.base_pose().rotation.angle() < 1e-12);
    }

    #[test]
    fn a_workspace_centre_places_the_base_for_it_and_the_arm_reaches_the_start_pose() {
        let x0 = Pose::from_parts(
            Translation3::new(0.3, 0.2, 0.4),
            UnitQuaternion::from_euler_angles(0.2, -0.1, 0.3),
        );
        let centre = Point3::new(0.5, 0.45, 0.3);
        let config = SimConfig {
            workspace_centre: Some(centre),
            ..SimConfig::default()
        };
        let w =
            SimWorld::with_object_at(&model("cube_0.25"), &model("corner"), x0, &config).unwrap();
        // The object is where it was asked, unloaded …
        let n = w.nominal_pose();
        assert!((n.translation.vector - x0.translation.vector).norm() < 1e-9);
        assert!(n.rotation.angle_to(&x0.rotation) < 1e-9);
        assert!(w.base_pose().rotation.angle() < 1e-12);
        // … and the arm is not where the start configuration would hold it: the start
        // configuration holds the object at the centre.
        let mut at_start = w.arm().clone();
        at_start.set_q(crate::sim::Kuka361::start_configuration());
        let c = w
            .mount()
            .nominal_pose(&(w.base_pose() * at_start.flange_pose()));
        assert!((c.translation.vector - centre.coords).norm() < 1e-12);
        assert!(w.arm().q() != &crate::sim::Kuka361::start_configuration());
        // A centre far out of reach is a clear error.
        let far = SimConfig {
            workspace_centre: Some(Point3::new(5.0, 0.0, 0.0)),
            ..SimConfig::default()
        };
        assert!(matches!(
            SimWorld::with_object_at(&model("cube_0.25"), &model("corner"), x0, &far),
            Err(SimError::Unreachable { .. })
        ));
    }

    #[test]
    fn cube_lowered_onto_the_table_rests_with_50_newton_up_then_releases() {
        let mut w = SimWorld::with_object_at(
            &model("cube_0.25"),
            &model("table"),
            at(0.0, 0.0, 0.126),
            &SimConfig::default(),
        )
        .unwrap();
        let mut worst: f64 = 0.0;
        for _ in 0..200 {
            let o = w.step(&twist(-Vector3::z() * 0.01), 1e-3).unwrap();
            worst = worst.max(o.penetration);
        }
        let o = run(&mut w, &twist(Vector3::zeros()), 200);
        worst = worst.max(o.penetration);
        assert!(worst < 1e-9, "penetration {worst}");
        assert!((o.measured_pose.translation.z - 0.125).abs() < 1e-8);
        // 1 mm into the mount (the arm tracks the command to ~1e-6 relative).
        let f = o.measured_wrench.force;
        assert!((f.z - 50.0).abs() < 0.1, "{f:?}");
        assert!(f.xy().norm() < 0.05);
        // At equilibrium the sensor (mount) and the contact forces agree to solver precision.
        assert!((o.true_wrench.to_vector() - o.measured_wrench.to_vector()).norm() < 1e-6);
        assert_eq!(o.contact_count, 4);
        assert!(o.measured_twist.linear.norm() < 1e-6);
        // Raise by 2 mm: free again, the spring unloads.
        run(&mut w, &twist(Vector3::z() * 0.01), 200);
        let o = run(&mut w, &twist(Vector3::zeros()), 200);
        assert!(o.true_wrench.to_vector().norm() < 1e-12);
        assert!(o.measured_wrench.to_vector().norm() < 1e-6);
        assert_eq!(o.contact_count, 0);
    }

    #[test]
    fn cube_pushed_into_the_corner_gets_three_face_contacts() {
        let c = 0.125;
        let mut w = SimWorld::with_object_at(
            &model("cube_0.25"),
            &model("corner"),
            at(c + 1e-3, c + 1e-3, c + 1e-3),
            &SimConfig::default(),
        )
        .unwrap();
        let mut worst: f64 = 0.0;
        for _ in 0..200 {
            let o = w.step(&twist(-Vector3::repeat(0.01)), 1e-3).unwrap();
            worst = worst.max(o.penetration);
        }
        let o = run(&mut w, &twist(Vector3::zeros()), 300);
        assert!(worst.max(o.penetration) < 1e-9, "{worst}");
        let f = o.measured_wrench.force;
        assert!((f - Vector3::repeat(50.0)).norm() < 0.2, "{f:?}");
        assert!(o.measured_wrench.torque.norm() < 0.05);
        // Geometrically: cube vertices on the floor (F0) and both walls (F1, F2).
        let mut faces: Vec<_> = w
            .active_contacts()
            .iter()
            .filter(|a| a.kind == crate::sim::ContactKind::VertexFace)
            .map(|a| a.environment)
            .collect();
        faces.sort();
        faces.dedup();
        use crate::model::FeatureId::Face;
        assert_eq!(faces, vec![Face(0), Face(1), Face(2)]);
        // The redundant contact set shares the load in some way; per normal it is 50 N.
        let per_normal: Vector3<f64> = w.active_contacts().iter().map(|a| a.normal * a.force).sum();
        assert!(
            (per_normal - Vector3::repeat(50.0)).norm() < 0.2,
            "{per_normal:?}"
        );
    }

    #[test]
    fn lowering_a_tilted_cube_loads_its_lowest_edge() {
        let theta: f64 = 0.1;
        let rot = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), theta);
        let h = 0.125 * (theta.sin() + theta.cos());
        let x0 = Pose::from_parts(Translation3::new(0.0, 0.0, h + 1e-3), rot);
        let mut w = SimWorld::with_object_at(
            &model("cube_0.25"),
            &model("table"),
            x0,
            &SimConfig::default(),
        )
        .unwrap();
        let mut worst: f64 = 0.0;
        for _ in 0..200 {
            worst = worst.max(
                w.step(&twist(-Vector3::z() * 0.01), 1e-3)
                    .unwrap()
                    .penetration,
            );
        }
        let o = run(&mut w, &twist(Vector3::zeros()), 300);
        assert!(worst.max(o.penetration) < 1e-9);
        // The lowest edge's lever arm and the linear prediction f (1/k_t + r_y²/k_r) = 1 mm.
        let r_y = -0.125 * (theta.cos() - theta.sin());
        let f = 1e-3 / (1.0 / 50e3 + r_y * r_y / 1e3);
        let m = o.measured_wrench;
        assert!((m.force.z / f - 1.0).abs() < 0.02, "{} vs {f}", m.force.z);
        assert!(
            (m.torque.x - r_y * m.force.z).abs() < 0.02 * f * r_y.abs(),
            "{:?}",
            m.torque
        );
        assert_eq!(o.contact_count, 2);
        assert!(w.active_contacts().iter().all(|c| c.point.z.abs() < 1e-9));
    }

    #[test]
    fn mount_damping_adds_d_times_the_compression_rate() {
        let k = ControllerGains::default().mount_stiffness;
        let config = SimConfig {
            mount_damping: k * 5e-3, // 5 ms damping time constant
            ..SimConfig::default()
        };
        let mut w = SimWorld::with_object_at(
            &model("cube_0.25"),
            &model("table"),
            at(0.0, 0.0, 0.126),
            &config,
        )
        .unwrap();
        let o = run(&mut w, &twist(-Vector3::z() * 0.01), 200);
        // 1 mm compressed at 1 cm/s: K·1 mm + D·v = 50 N + 2.5 N.
        assert!(
            (o.true_wrench.force.z - 52.5).abs() < 0.05,
            "{:?}",
            o.true_wrench.force
        );
        let o = run(&mut w, &twist(Vector3::zeros()), 1);
        assert!(
            (o.true_wrench.force.z - 50.0).abs() < 0.05,
            "{:?}",
            o.true_wrench.force
        );
        // Lifted off quickly, the free (massless) object's compression relaxes with τ = D/K
        // (the spring and damper cancel): δ_k = δ_{k−1} (D/Δt) / (K + D/Δt) = δ_{k−1}·5/6.
        let o = run(&mut w, &twist(Vector3::z() * 0.1), 20);
        assert_eq!(o.contact_count, 0);
        let ahead = o.measured_pose.translation.z - o.nominal_pose.translation.z;
        assert!(
            ahead > 1e-3 * (5.0f64 / 6.0).powi(20) && ahead < 1e-3 * (5.0f64 / 6.0).powi(15),
            "{ahead}"
        );
        assert!(o.true_wrench.to_vector().norm() < 1e-12);
        let o = run(&mut w, &twist(Vector3::zeros()), 100);
        let lag = o.nominal_pose.translation.z - o.measured_pose.translation.z;
        assert!(lag.abs() < 1e-9, "{lag}");
    }

    #[test]
    fn a_fast_tick_is_sub_stepped_and_does_not_jump_the_contact() {
        // 8 mm above the table (beyond the 5 mm candidate margin), then one 40 Hz tick fast
        // enough to end below the table top.
        let mut w = SimWorld::with_object_at(
            &model("cube_0.25"),
            &model("table"),
            at(0.0, 0.0, 0.133),
            &SimConfig::default(),
        )
        .unwrap();
        let o = w.step(&twist(-Vector3::z() * 1.0), 2.5e-2).unwrap();
        let below = 0.125 - o.nominal_pose.translation.z;
        assert!(
            below > 5e-4,
            "the arm only went {below} m below the table top"
        );
        assert!(o.penetration < 1e-9, "{}", o.penetration);
        assert!((o.measured_pose.translation.z - 0.125).abs() < 1e-9);
        assert!((o.true_wrench.force.z - 50e3 * below).abs() < 1e-3 * 50e3 * below);
    }

    #[test]
    fn the_measured_twist_follows_a_free_motion() {
        let mut w = SimWorld::with_object_at(
            &model("cube_0.25"),
            &model("corner"),
            at(0.3, 0.3, 0.3),
            &SimConfig::default(),
        )
        .unwrap();
        let c = Twist::new(
            Vector3::new(0.01, -0.005, 0.002),
            Vector3::new(0.0, 0.0, 0.05),
            Frame::Environment,
            Point3::new(0.3, 0.3, 0.3),
        );
        let o = run(&mut w, &c, 100);
        let expected = c.reduced_to(Point3::from(o.measured_pose.translation.vector));
        assert!((o.measured_twist.angular - expected.angular).norm() < 1e-5);
        // ~τ·|ω×v| of filter lag at a moving reference point, plus the arm's tracking.
        assert!(
            (o.measured_twist.linear - expected.linear).norm() < 1e-5,
            "{:?}",
            o.measured_twist
        );
        assert_eq!(o.contact_count, 0);
    }

    #[test]
    fn noisy_runs_are_deterministic_for_a_seed() {
        let config = SimConfig {
            sensor: SensorConfig {
                force_noise: 0.3,
                torque_noise: 0.01,
                linear_noise: 1e-4,
                angular_noise: 1e-4,
                seed: 42,
                ..SensorConfig::default()
            },
            ..SimConfig::default()
        };
        let go = |seed: u64| {
            let mut cfg = config;
            cfg.sensor.seed = seed;
            let mut w = SimWorld::with_object_at(
                &model("cube_0.25"),
                &model("table"),
                at(0.0, 0.0, 0.1255),
                &cfg,
            )
            .unwrap();
            (0..300)
                .map(|_| w.step(&twist(-Vector3::z() * 0.01), 1e-3).unwrap())
                .collect::<Vec<_>>()
        };
        let a = go(42);
        assert_eq!(a, go(42));
        assert_ne!(a, go(43));
    }

    #[test]
    fn bad_inputs_are_refused_and_leave_the_world_unchanged() {
        let mut w = SimWorld::with_object_at(
            &model("cube_0.25"),
            &model("table"),
            at(0.0, 0.0, 0.2),
            &SimConfig::default(),
        )
        .unwrap();
        let before = *w.object_pose();
        assert!(matches!(
            w.step(&twist(Vector3::zeros()), 0.0),
            Err(SimError::BadTimeStep(_))
        ));
        let mut t = twist(Vector3::zeros());
        t.frame = Frame::RobotBase;
        assert!(matches!(w.step(&t, 1e-3), Err(SimError::Frame(_))));
        assert!(matches!(
            w.step(&twist(Vector3::new(f64::NAN, 0.0, 0.0)), 1e-3),
            Err(SimError::NonFiniteCommand)
        ));
        assert_eq!(*w.object_pose(), before);
        assert_eq!(w.time(), 0.0);
    }

    /// DESIGN.md §12: the cube pressed onto a floor through the mount converges to the desired
    /// normal force with the paper's controller and does not run away from the floor.
    #[test]
    fn closed_loop_hybrid_control_presses_the_cube_with_the_desired_force() {
        closed_loop(1e-3);
        closed_loop(1e-2);
    }

    fn closed_loop(dt: f64) {
        let gains = ControllerGains::default();
        let mut ctrl = HybridController::new(gains).unwrap();
        let l = gains.compliance_weight().cholesky().unwrap().l();
        let centre = Point3::new(0.0, 0.0, 0.125);
        let contacts: Vec<ElementaryContact> = [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)]
            .iter()
            .map(|&(sx, sy)| {
                ElementaryContact::new(Point3::new(0.125 * sx, 0.125 * sy, 0.0), Vector3::z())
                    .unwrap()
            })
            .collect();
        let subspaces = Subspaces::from_contacts(&contacts, centre, &l, 1e-6);
        assert_eq!(subspaces.dim_wrench, 3);
        let desired = 30.0;
        let setpoint = Setpoint {
            seq: 0,
            time: 0.0,
            segment: 0,
            cf_index: 0,
            pose: at(0.0, 0.0, 0.125),
            twist: Twist::zero(Frame::Environment, centre),
            wrench: Wrench::new(
                Vector3::z() * desired,
                Vector3::zeros(),
                Frame::Environment,
                centre,
            ),
            subspaces,
        };
        let mut w = SimWorld::with_object_at(
            &model("cube_0.25"),
            &model("table"),
            at(0.0, 0.0, 0.1255),
            &SimConfig::default(),
        )
        .unwrap();
        let mut out = w
            .step(&Twist::zero(Frame::Environment, centre), dt)
            .unwrap();
        let mut worst: f64 = 0.0;
        let mut min_late = f64::INFINITY;
        let ticks = (4.0 / dt).round() as usize;
        let mut first_contact = None;
        for k in 0..ticks {
            let c = ctrl
                .step(&setpoint, &out.measured_pose, &out.measured_wrench)
                .unwrap();
            out = w.step(&c.twist, dt).unwrap();
            worst = worst.max(out.penetration);
            if first_contact.is_none() && out.contact_count > 0 {
                first_contact = Some(out.time);
            }
            if k >= ticks * 3 / 4 {
                min_late = min_late.min(out.measured_wrench.force.z);
            }
        }
        let f = out.measured_wrench.force;
        eprintln!(
            "closed loop dt={dt}: contact at {:?} s, f={f:?}, min over last s {min_late}, penetration {worst:e}",
            first_contact
        );
        assert!((f.z - desired).abs() < 0.3, "{f:?}");
        assert!(f.xy().norm() < 0.1, "{f:?}");
        assert!(min_late > desired - 1.0, "force dropped to {min_late}");
        assert!(worst < 1e-9);
        let p = out.measured_pose.translation.vector;
        assert!(p.xy().norm() < 1e-4 && (p.z - 0.125).abs() < 1e-8, "{p:?}");
    }
}
