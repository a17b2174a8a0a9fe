//! [`ControllerGains`]: the feedback constants and the inertia weighting of the hybrid
//! controller (paper §6.5.3, §7.2 eqs 53–55), and [`compliance`], the weighting of the wrench
//! projection that comes from the plant (eq 56).
//!
//! Both weighting matrices are understood at the controller's *working point* (the object
//! reference point the setpoint's subspaces are reduced to) and expressed in the task
//! (environment) frame, like every twist and wrench the controller combines (footnote 3).
//!
//! Eq 56 prints the matrix called `C_c` with units N/m and N·m/rad: a *stiffness*, the stiffness
//! `K_c` of the flexible mount. Eq 39 needs a *compliance* (m/N) to turn a rate of wrench change
//! into a velocity. cfplan therefore takes the printed numbers as the mount's stiffness and uses
//! `C_c = K_c⁻¹` ([`compliance`]) wherever the paper writes `C_c` (DESIGN.md §6). `K_c` is a
//! property of the plant, not a tuning knob: it is not part of [`ControllerGains`] but given to
//! [`HybridController::new`](super::HybridController::new) next to them (the executor reads it
//! from the simulated mount, [`crate::sim::Mount::stiffness`]; the paper's value is
//! [`crate::sim::eq56_stiffness`]).
//!
//! # JSON form
//!
//! ```json
//! {"k_pose": 0.05, "k_wrench": 3.0,
//!  "inertia_weight": [[3.6,0,0,0,0,0], …six rows…]}
//! ```
//!
//! A matrix is written as six rows of six numbers (row-major). On input a plain array of six
//! numbers is accepted as a shortcut for a diagonal matrix. Missing fields take the paper's
//! values; unknown fields (such as a `mount_stiffness`, which belongs to the plant) are refused.

use nalgebra::linalg::Cholesky;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::se3::{Matrix6, Vector6};

/// Feedback gains and weights of the [`HybridController`](super::HybridController).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ControllerGains {
    /// `K_X` (1/s): proportional pose feedback in the twist space `T` (eq 32; paper 0.05, eq 53).
    pub k_pose: f64,
    /// `K_w` (1/s): proportional wrench feedback in the wrench space `W` (eq 36; paper 3.0,
    /// eq 54).
    pub k_wrench: f64,
    /// `M_c`: the inertia (kg, kg·m²) weighting the twist projection (eq 35; paper
    /// `diag(3.6 I, 1.9 I)`, eq 55). Symmetric positive definite.
    #[serde(serialize_with = "ser_matrix", deserialize_with = "de_matrix")]
    pub inertia_weight: Matrix6,
}

impl Default for ControllerGains {
    /// The values of the paper's cube-corner experiment (§7.2, eqs 53–55).
    fn default() -> Self {
        Self {
            k_pose: 0.05,
            k_wrench: 3.0,
            inertia_weight: Matrix6::from_diagonal(&Vector6::new(3.6, 3.6, 3.6, 1.9, 1.9, 1.9)),
        }
    }
}

/// Which gain or matrix a [`GainsError`] is about.
pub type GainName = &'static str;

/// Why a [`ControllerGains`] value cannot be used.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum GainsError {
    /// A scalar gain is NaN or infinite.
    #[error("gain {name} is not finite ({value})")]
    NonFiniteGain {
        /// The field name.
        name: GainName,
        /// The offending value.
        value: f64,
    },
    /// A scalar gain is negative (it would turn the feedback loop into positive feedback).
    #[error("gain {name} = {value} is negative; feedback gains must be ≥ 0")]
    NegativeGain {
        /// The field name.
        name: GainName,
        /// The offending value.
        value: f64,
    },
    /// A weighting matrix has a NaN or infinite entry.
    #[error("matrix {name} has a non-finite entry")]
    NonFiniteMatrix {
        /// The field name.
        name: GainName,
    },
    /// A weighting matrix is not symmetric.
    #[error("matrix {name} is not symmetric (largest asymmetry {asymmetry:e})")]
    NotSymmetric {
        /// The field name.
        name: GainName,
        /// `max |A_ij − A_ji|`.
        asymmetry: f64,
    },
    /// A weighting matrix is symmetric but not positive definite (Cholesky failed).
    #[error("matrix {name} is not positive definite; an inertia or stiffness must be SPD")]
    NotPositiveDefinite {
        /// The field name.
        name: GainName,
    },
}

/// `C_c = K_c⁻¹`: the compliance (m/N, rad/(N·m)) of a mount of stiffness `stiffness`, which
/// weights the wrench projection (eq 37) and maps a rate of wrench change to a velocity (eq 39).
///
/// Computed through the Cholesky factor of `K_c`; if `K_c` is not SPD (see
/// [`validate_stiffness`]) every entry is NaN.
pub fn compliance(stiffness: &Matrix6) -> Matrix6 {
    Cholesky::new(*stiffness)
        .map(|c| c.inverse())
        .unwrap_or_else(|| Matrix6::from_element(f64::NAN))
}

/// Checks that a mount stiffness `K_c` is finite, symmetric and positive definite (errors name
/// it `mount_stiffness`).
pub fn validate_stiffness(stiffness: &Matrix6) -> Result<(), GainsError> {
    check_spd("mount_stiffness", stiffness)
}

impl ControllerGains {
    /// Checks that the gains are finite and non-negative and that `M_c` is symmetric positive
    /// definite.
    pub fn validate(&self) -> Result<(), GainsError> {
        for (name, value) in [("k_pose", self.k_pose), ("k_wrench", self.k_wrench)] {
            if !value.is_finite() {
                return Err(GainsError::NonFiniteGain { name, value });
            }
            if value < 0.0 {
                return Err(GainsError::NegativeGain { name, value });
            }
        }
        check_spd("inertia_weight", &self.inertia_weight)
    }
}

fn check_spd(name: GainName, m: &Matrix6) -> Result<(), GainsError> {
    if !m.iter().all(|x| x.is_finite()) {
        return Err(GainsError::NonFiniteMatrix { name });
    }
    let asymmetry = (m - m.transpose()).amax();
    if asymmetry > 1e-12 * m.amax() {
        return Err(GainsError::NotSymmetric { name, asymmetry });
    }
    if Cholesky::new(*m).is_none() {
        return Err(GainsError::NotPositiveDefinite { name });
    }
    Ok(())
}

fn ser_matrix<S: Serializer>(m: &Matrix6, s: S) -> Result<S::Ok, S::Error> {
    let mut rows = [[0.0; 6]; 6];
    for (i, row) in rows.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = m[(i, j)];
        }
    }
    rows.serialize(s)
}

fn de_matrix<'de, D: Deserializer<'de>>(d: D) -> Result<Matrix6, D::Error> {
    // Transient and on the stack; boxing the larger variant would only add an allocation.
    #[allow(clippy::large_enum_variant)]
    #[derive(Deserialize)]
    #[serde(untagged)]
    enum Repr {
        Full([[f64; 6]; 6]),
        Diagonal([f64; 6]),
    }
    match Repr::deserialize(d).map_err(|_| {
        serde::de::Error::custom(
            "expected a 6×6 matrix as six rows of six numbers, or six numbers for a diagonal",
        )
    })? {
        Repr::Full(rows) => Ok(Matrix6::from_fn(|i, j| rows[i][j])),
        Repr::Diagonal(diag) => Ok(Matrix6::from_diagonal(&Vector6::from_row_slice(&diag))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_papers_and_valid() {
        let g = ControllerGains::default();
        g.validate().unwrap();
        assert_eq!(g.k_pose, 0.05);
        assert_eq!(g.k_wrench, 3.0);
        assert_eq!(g.inertia_weight[(0, 0)], 3.6);
        assert_eq!(g.inertia_weight[(5, 5)], 1.9);
        let k = crate::sim::eq56_stiffness();
        validate_stiffness(&k).unwrap();
        let c = compliance(&k);
        assert!((c[(2, 2)] - 1.0 / 50e3).abs() < 1e-18);
        assert!((c[(4, 4)] - 1.0 / 1e3).abs() < 1e-15);
        assert!((c * k - Matrix6::identity()).amax() < 1e-12);
    }

    #[test]
    fn json_round_trip_and_diagonal_shortcut() {
        let g = ControllerGains::default();
        let s = serde_json::to_string(&g).unwrap();
        let back: ControllerGains = serde_json::from_str(&s).unwrap();
        assert_eq!(back, g);
        let short: ControllerGains = serde_json::from_str(
            r#"{"k_wrench": 2.0, "inertia_weight": [1, 1, 1, 0.5, 0.5, 0.5]}"#,
        )
        .unwrap();
        assert_eq!(short.k_wrench, 2.0);
        assert_eq!(short.k_pose, 0.05);
        assert_eq!(short.inertia_weight[(3, 3)], 0.5);
        assert_eq!(short.inertia_weight[(0, 1)], 0.0);
        assert!(serde_json::from_str::<ControllerGains>(r#"{"inertia_weight": [1, 2]}"#).is_err());
        // The mount's stiffness is the plant's, not a gain.
        let e =
            serde_json::from_str::<ControllerGains>(r#"{"mount_stiffness": [1, 1, 1, 1, 1, 1]}"#)
                .unwrap_err();
        assert!(e.to_string().contains("mount_stiffness"), "{e}");
    }

    #[test]
    fn invalid_gains_are_rejected() {
        let bad = |f: &dyn Fn(&mut ControllerGains)| {
            let mut g = ControllerGains::default();
            f(&mut g);
            g.validate().unwrap_err()
        };
        assert!(matches!(
            bad(&|g| g.k_pose = f64::NAN),
            GainsError::NonFiniteGain { name: "k_pose", .. }
        ));
        assert!(matches!(
            bad(&|g| g.k_wrench = -1.0),
            GainsError::NegativeGain {
                name: "k_wrench",
                ..
            }
        ));
        assert!(matches!(
            bad(&|g| g.inertia_weight[(1, 1)] = f64::INFINITY),
            GainsError::NonFiniteMatrix { .. }
        ));
        assert!(matches!(
            bad(&|g| g.inertia_weight[(0, 1)] = 0.5),
            GainsError::NotSymmetric { .. }
        ));
        assert!(matches!(
            bad(&|g| g.inertia_weight[(4, 4)] = -1.0),
            GainsError::NotPositiveDefinite {
                name: "inertia_weight"
            }
        ));
    }

    #[test]
    fn invalid_stiffness_is_rejected() {
        let mut k = crate::sim::eq56_stiffness();
        k[(4, 4)] = -1.0;
        assert!(matches!(
            validate_stiffness(&k),
            Err(GainsError::NotPositiveDefinite {
                name: "mount_stiffness"
            })
        ));
        k[(4, 4)] = 1e3;
        k[(0, 0)] = 0.0;
        assert!(compliance(&k)[(0, 0)].is_nan());
    }
}
