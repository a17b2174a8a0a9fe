//! # cfplan — compliant motion planning and execution between polyhedra
//!
//! cfplan implements Meeussen, Staffetti, Bruyninckx, Xiao & De Schutter, *Integration of
//! planning and execution in force controlled compliant motion*, Robotics and Autonomous
//! Systems 56 (2008) 437–450. Equation numbers in the docs refer to that paper.
//!
//! The pipeline, and the module that holds each stage:
//!
//! | stage | module | paper |
//! |---|---|---|
//! | poses, twists, wrenches; exp/log, adjoint | [`se3`] | §3.2, eqs 1–3, 13, 17 |
//! | the geometry kernel: boxes, polygons, triangulation, planes, lines, segments | [`geometry`] | — |
//! | polyhedral models, topology, validation, import | [`model`] | §2.1 |
//! | principal contacts, contact formations, elementary contacts | [`contact`] | §2.1, Figs 1–2 |
//! | the contact state graph: generation by relaxation, witnesses, exports | [`graph`] | §2.2 |
//! | compliant path planning: CF sequence, manifold PRM, transitions | [`planner`] | §3.1, §6.2 |
//! | norms, magnitudes and the Compliant Task Generator | [`task_generator`] | §4, eqs 4–30 |
//! | the hybrid force/velocity controller | [`control`] | §5, eqs 31–41 |
//! | the simulated plant: Kuka 361 arm, mount, contact, sensor | [`sim`] | §7.1 |
//! | the executor: stream follower, control loop, telemetry, plots | [`executor`] | §5, §7 |
//! | task descriptions (JSON), the path document and the one `build_generator` | [`task`] | §3.1, §8.2.1 |
//! | cooperative cancellation of long stages | [`cancel`] | — |
//! | the wire types the server emits and the executor reads (serde only) | [`api`] | — |
//! | the HTTP service (axum, OpenAPI, SQLite) | [`server`] | — |
//! | TLS (rustls with ring): the server's certificate, the client's trusted roots | [`tls`] | — |
//!
//! Every stage is a plain library module; the `cfplan` binary is a thin command-line layer on
//! top. Conventions (fixed once, used everywhere): SI units and `f64`; twists `[v; ω]` and
//! wrenches `[f; τ]` that carry the frame they are expressed in and the point they are reduced
//! to; the task frame is the environment frame; a pose is the manipulated object's frame
//! relative to the environment frame.

pub mod api;
pub mod cancel;
pub mod contact;
pub mod control;
pub mod estimation;
pub mod executor;
pub mod geometry;
pub mod graph;
pub mod linalg;
pub mod model;
pub mod planner;
pub mod recognition;
pub mod se3;
pub mod server;
pub mod sim;
pub mod task;
pub mod task_generator;
pub mod tls;
