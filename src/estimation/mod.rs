//! Estimation of the fixed model's pose offset from contact data (issue 15, deliverable 3;
//! paper ref [10]).
//!
//! While a CF is recognised, the object's (estimated) pose `X_k` lies on that CF's manifold for
//! the fixed model **where it really is**. With the fixed model at `E` (vertices `q ↦ E·q`), the
//! constraints of CF `c_k` hold at the object pose relative to the model, `E⁻¹ X_k`:
//! `r_{c_k}(E⁻¹ X_k) = 0`. [`OffsetEstimator`] collects such samples and solves
//!
//! ```text
//!   min_E  Σ_k ‖r_{c_k}(E⁻¹ X_k)‖²
//! ```
//!
//! by Levenberg–Marquardt over `E = (t, exp([θ]×))` (translation and rotation vector, about the
//! environment origin = the fixed model's frame origin). The Jacobian is by central differences
//! of the analytic residuals; the damping keeps directions no sample constrains (e.g. a slide
//! along a wall) at the nominal value, and [`OffsetEstimate::observable`] says how many of the
//! six directions the data fixes.

mod estimator;

pub use estimator::{EstimationError, OffsetEstimate, OffsetEstimator, Trim};

#[cfg(test)]
mod tests;
