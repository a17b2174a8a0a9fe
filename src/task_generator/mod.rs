//! The Compliant Task Generator (paper §4): from a compliant path (poses `X_1..X_n` and the
//! contact formation of each, [`PathPoint`]) and a user's norms and magnitudes
//! ([`MagnitudeSpec`]), the time-stamped controller primitives `X_d`, `t_d`, `w_d`, `W`, `T`
//! for every control tick ([`Setpoint`]), streamed by [`CompliantTask::setpoints`].
//!
//! | file | what | paper |
//! |---|---|---|
//! | `norms.rs` | direct and indirect norm/magnitude specs | §4.1, eqs 4–11 |
//! | `path.rs` | the planner primitives the generator consumes | §3.1 |
//! | `subspaces.rs` | `W` and `T` from the elementary contacts | §4.3, eqs 25–30 |
//! | `generator.rs` | twist, pose, wrench per segment; the tick stream | §4.2, eqs 12–24 |
//! | `primitives.rs` | a segment end's subspaces and wrench; path checks; zero-length segments | §4.3 |
//! | `manifold.rs` | interpolated poses projected back onto the contacts of both segment ends | issue 13 |
//! | `profile.rs` | smooth motion: the quintic profile, the jerk bound, the blend at CF transitions | §6.4 |
//! | `time_law.rs` | durations from the closed loop; guards and settle conditions | §6.4 |
//! | `ndjson.rs` | the stream as NDJSON, each segment's guard and settle rendered once | — |
//! | `setpoint.rs` | the controller primitives of one tick | §3.2 |

mod error;
mod generator;
mod manifold;
mod ndjson;
mod norms;
mod path;
mod primitives;
pub mod profile;
mod setpoint;
mod subspaces;
pub mod time_law;

pub use error::TaskGeneratorError;
pub use generator::{CfSpan, CompliantTask, GeneratorConfig, MAX_SETPOINTS, Segment, Setpoints};
pub use norms::{DirectSpec, IndirectSpec, MagnitudeSpec, NormError, Norms};
pub use path::PathPoint;
pub use profile::{Blend, JerkBound};
pub use setpoint::Setpoint;
pub use subspaces::{DEFAULT_SINGULAR_VALUE_THRESHOLD, Subspaces};
pub use time_law::{CfContacts, ClosedLoop, Guard, MAX_GUARD_CONTACTS, Settle};

#[cfg(test)]
mod invariance_tests;
#[cfg(test)]
mod manifold_tests;
#[cfg(test)]
mod smooth_tests;
#[cfg(test)]
mod test_support;
#[cfg(test)]
mod tests;
