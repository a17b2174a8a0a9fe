//! The simulated robot: Kuka 361 kinematics with ideal joint velocity loops (paper §7.1).
//!
//! The paper executes its compliant motions on a Kuka 361, a six-joint industrial arm that is
//! commanded in joint velocities: the hybrid controller produces a control twist of the flange,
//! and the joint velocities follow "from the twist through the manipulator Jacobian". This
//! module is that arm in software, in three layers that can be used on their own:
//!
//! 1. [`kuka361`] — *geometry*. [`Kuka361::forward`] maps joint positions `q` to the flange
//!    pose in the robot base frame, and [`Kuka361::jacobian`] maps joint velocities `q̇` to the
//!    flange twist `t = [v; ω]`, **expressed in the robot base frame and reduced to the flange
//!    origin**. The module docs there give the axes, the zero configuration and a sketch.
//! 2. [`velocity_resolution`] — *the inverse*. [`VelocityResolver`] turns a control
//!    [`Twist`](crate::se3::Twist) into joint velocities by damped least squares (exact away
//!    from singularities, bounded at them), then scales the result uniformly into the joint
//!    velocity limits, so the flange still moves along the commanded twist.
//! 3. [`arm`] — *the robot*. [`SimulatedArm`] holds `q`, applies limited joint velocities for a
//!    time step, and reports the flange pose and twist as a sensor would.
//!
//! A control tick, end to end:
//!
//! ```
//! use cfplan::se3::{Frame, Twist};
//! use cfplan::sim::SimulatedArm;
//! use nalgebra::Vector3;
//!
//! let mut arm = SimulatedArm::default();
//! let flange = arm.flange_origin();
//! // Rotate slowly about the vertical through the flange, expressed in the base frame.
//! let t = Twist::new(Vector3::zeros(), Vector3::new(0.0, 0.0, 0.1), Frame::RobotBase, flange);
//! let r = arm.step_twist(&t, 0.01).unwrap();
//! assert!(r.qdot.iter().all(|v| v.abs() <= 1.0)); // within the 1 rad/s limits
//! let measured = arm.flange_twist();               // J(q) q̇, at the new flange origin
//! assert!((measured.angular.z - 0.1).abs() < 1e-3);
//! ```
//!
//! Frames matter: the arm only accepts twists in [`Frame::RobotBase`](crate::se3::Frame). A
//! twist from the task (environment) frame must be re-expressed with
//! [`Twist::expressed_in`](crate::se3::Twist::expressed_in) and the base's pose in the
//! environment first; passing it unconverted is a [`ResolveError::FrameMismatch`], not a
//! silently wrong motion. Nothing in a step allocates: all matrices are fixed-size `6×6`.
//!
//! # Contact and sensing
//!
//! Four more layers turn the arm into the plant the executor controls (issue 7, item 3):
//!
//! 4. [`mount`] — the flexible mounting part: a 6-DOF spring `K_c` (eq 56) between the flange
//!    and the object, [`Mount`].
//! 5. [`contact`] — [`QuasiStaticContact`]: each tick the object pose minimises the mount's
//!    spring energy subject to non-penetration with the rigid environment (a small projected
//!    Gauss–Seidel QP over vertex–face, face–vertex and edge–edge contact points).
//! 6. [`sensor`] — [`WrenchSensor`]: the 30 Hz low-pass and optional seeded noise on the wrench
//!    (**environment on object**) and on the differentiated-pose twist.
//! 7. [`world`] — [`SimWorld`]: all of it stepped together from an object twist command.

pub mod arm;
pub mod contact;
pub mod kuka361;
pub mod mount;
pub mod sensor;
pub mod velocity_resolution;
pub mod world;

pub use arm::SimulatedArm;
pub use contact::{
    ActiveContact, ContactKind, ContactSolution, ContactSolverConfig, QuasiStaticContact,
};
pub use kuka361::{ChainState, JOINTS, Kuka361, Kuka361Params};
pub use mount::{Mount, MountError, eq56_stiffness};
pub use sensor::{SensorConfig, WrenchSensor, low_pass_alpha};
pub use velocity_resolution::{
    DlsParams, Resolution, ResolveError, VelocityResolver, scale_to_limits, twist_of,
};
pub use world::{FixedOffset, MAX_SUBSTEPS, OffsetError, SimConfig, SimError, SimOutput, SimWorld};
