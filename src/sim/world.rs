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
//! # Geometric uncertainty
//!
//! [`SimConfig::fixed_offset`] places the simulated fixed model off its nominal pose
//! ([`FixedOffset`]: a rigid motion about the fixed model's frame origin). The contact solve
//! then runs against the moved model, while everything the controller is given (the task, the
//! planned poses, the scene it classifies in) still assumes the nominal one.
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
use super::mount::{Mount, MountError, body_to_environment, eq56_stiffness};
use super::sensor::{SensorConfig, WrenchSensor};
use super::velocity_resolution::ResolveError;
use crate::model::Polyhedron;
use crate::se3::{Frame, FrameChange, FrameError, Matrix6, Pose, Twist, Vector6, Wrench, exp, log};

pub mod offset;
pub use offset::{FixedOffset, OffsetError};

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
    /// The fixed model moved by [`SimConfig::fixed_offset`] is not a valid model any more
    /// (only possible for a model at the edge of the validation tolerances).
    #[error("the fixed model moved by the configured offset does not validate")]
    BadFixedOffset,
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
    /// `K_c` ([`eq56_stiffness`] by default), object body coordinates at the object origin.
    /// The controller's `C_c = K_c⁻¹` comes from here (through [`SimWorld::mount`]).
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
    /// Where the simulated fixed model really is relative to its nominal pose (none by
    /// default). See [Geometric uncertainty](self#geometric-uncertainty).
    pub fixed_offset: FixedOffset,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            mount_stiffness: eq56_stiffness(),
            mount_damping: Matrix6::zeros(),
            mount_length: 0.15,
            sensor: SensorConfig::default(),
            solver: ContactSolverConfig::default(),
            workspace_centre: None,
            fixed_offset: FixedOffset::default(),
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
    /// the orientation that makes `F·G = x0` at the start configuration. The environment is
    /// simulated moved by [`SimConfig::fixed_offset`].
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
        let moved;
        let environment = if config.fixed_offset.is_zero() {
            environment
        } else {
            moved = environment
                .transformed(&config.fixed_offset.pose())
                .map_err(|_| SimError::BadFixedOffset)?;
            &moved
        };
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
mod tests;
