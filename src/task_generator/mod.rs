//! The Compliant Task Generator (paper §4): from a compliant path (poses `X_1..X_n` and the
//! contact formation of each) and a user's norms and magnitudes, the time-stamped controller
//! primitives `X_d`, `t_d`, `w_d`, `W`, `T` for every control tick.

mod setpoint;
mod subspaces;

pub use setpoint::Setpoint;
pub use subspaces::{DEFAULT_SINGULAR_VALUE_THRESHOLD, Subspaces};
