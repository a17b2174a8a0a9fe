//! Norms and magnitudes for the desired twist and wrench (paper §4.1, eqs 4–11).
//!
//! There is no natural norm on twists or wrenches (§4), so the user gives one: an inertia `M`
//! for twists and a compliance `C` for wrenches, together with an energy for each, so that the
//! desired twist and wrench satisfy `t_dᵀ M t_d / 2 = E_kin` (eq 4) and
//! `w_dᵀ C w_d / 2 = E_pot` (eq 5; scaled by the contact strength in eq 24).
//!
//! Two ways to say it, both in [`MagnitudeSpec`]:
//! * **direct** (§4.1.1): `M`, `C`, `E_kin`, `E_pot` as numbers;
//! * **indirect** (§4.1.2): the speed `v̄`, angular speed `ω̄`, force `f̄` and torque `τ̄` at a
//!   reference point, from which `l_t = v̄/ω̄`, `M = m·diag(I, l_t² I)`, `E_kin = v̄² m`
//!   (eqs 6–8) and `l_w = τ̄/f̄`, `C = c·diag(I, I/l_w²)`, `E_pot = f̄² c` (eqs 9–11), with the
//!   unit mass `m` (1 kg) and unit compliance `c` (1 m/N).
//!
//! Both matrices are expressed in the task frame and reduced to the reference point, a point
//! fixed on the manipulated object (footnote 3: whatever is combined with them must be too).
//!
//! Note on speeds (DESIGN.md §6): with eq 4's factor ½ and eq 8's `E_kin = v̄² m`, a pure
//! translation runs at `√2·v̄`, not `v̄`. We keep the paper's equations;
//! [`Norms::pure_translation_speed`] and [`Norms::pure_rotation_speed`] report what results.

use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use crate::se3::Matrix6;

/// The user's specification of the twist and wrench norms and magnitudes (§4.1).
///
/// JSON: `{"indirect": {"force": 25, "torque": 3.5, "speed": 0.018, "angular_speed": 0.025}}`
/// or `{"direct": {"inertia": [[…6]…6], "compliance": [[…6]…6], "kinetic_energy": …,
/// "potential_energy": …}}`; both take an optional `reference_point` (object frame, m).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum MagnitudeSpec {
    /// §4.1.2: magnitudes of the twist and wrench components at the reference point.
    Indirect(IndirectSpec),
    /// §4.1.1: the inertia, the compliance and the two energies.
    Direct(Box<DirectSpec>),
}

/// Indirect specification (eqs 6–11).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IndirectSpec {
    /// `f̄` (N), eq 45.
    pub force: f64,
    /// `τ̄` (N·m) at the reference point, eq 46.
    pub torque: f64,
    /// `v̄` (m/s) of the reference point, eq 47.
    pub speed: f64,
    /// `ω̄` (rad/s), eq 48.
    pub angular_speed: f64,
    /// `m` of eq 6 (default 1 kg). Only the unit matters: it cancels out of every setpoint.
    #[serde(default = "one")]
    pub mass: f64,
    /// `c` of eq 9 (default 1 m/N). Give 1000 when lengths are in millimetres.
    #[serde(default = "one")]
    pub compliance: f64,
    /// The reference point on the object, object frame (default: the object's origin).
    #[serde(default)]
    pub reference_point: [f64; 3],
}

/// Direct specification (§4.1.1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DirectSpec {
    /// `M`: symmetric positive definite 6×6 inertia (kg, kg·m, kg·m² blocks).
    pub inertia: [[f64; 6]; 6],
    /// `C`: symmetric positive definite 6×6 compliance (m/N, 1/N, 1/(N·m) blocks).
    pub compliance: [[f64; 6]; 6],
    /// `E_kin` (J).
    pub kinetic_energy: f64,
    /// `E_pot` (J), per wrench-controlled direction (eq 24).
    pub potential_energy: f64,
    /// The reference point on the object, object frame (default: the object's origin).
    #[serde(default)]
    pub reference_point: [f64; 3],
}

fn one() -> f64 {
    1.0
}

/// Why a [`MagnitudeSpec`] cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NormError {
    /// A magnitude is zero or negative.
    #[error("{name} must be positive, got {value}")]
    NonPositive {
        /// Which field.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// A magnitude or matrix entry is NaN or infinite.
    #[error("{name} must be finite, got {value}")]
    NonFinite {
        /// Which field.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A matrix is not symmetric.
    #[error("{name} must be symmetric: entry ({row},{col}) = {a} but ({col},{row}) = {b}")]
    NotSymmetric {
        /// Which matrix.
        name: &'static str,
        /// Row of the offending entry.
        row: usize,
        /// Column of the offending entry.
        col: usize,
        /// `m[row][col]`.
        a: f64,
        /// `m[col][row]`.
        b: f64,
    },
    /// A matrix is symmetric but not positive definite.
    #[error(
        "{name} must be positive definite (a norm gives every non-zero twist or wrench a \
         positive energy); its Cholesky factorisation failed"
    )]
    NotPositiveDefinite {
        /// Which matrix.
        name: &'static str,
    },
}

/// Resolved norms and magnitudes, ready for the task generator.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Norms {
    /// `M` (eq 6 or direct), task frame, at the reference point.
    pub inertia: Matrix6,
    /// `C` (eq 9 or direct), task frame, at the reference point.
    pub compliance: Matrix6,
    /// `E_kin` (J), eq 8.
    pub kinetic_energy: f64,
    /// `E_pot` (J), eq 11: per wrench-controlled direction (`E'_pot = dim(W)·E_pot`, eq 24).
    pub potential_energy: f64,
    /// `l_t` (m), eq 7; for a direct spec `√(tr M_ωω / tr M_vv)`.
    pub twist_length: f64,
    /// `l_w` (m), eq 10; for a direct spec `√(tr C_ff / tr C_ττ)`.
    pub wrench_length: f64,
    /// The reference point on the object, object frame.
    pub reference_point: Point3<f64>,
    /// `L` with `C = L Lᵀ`: normalises wrench coordinates for the SVD (§6.3.3).
    #[serde(skip)]
    pub(crate) compliance_cholesky: Matrix6,
}

impl MagnitudeSpec {
    /// The paper's cube-corner values (eqs 45–48): f̄ = 25 N, τ̄ = 3.5 N·m, v̄ = 0.018 m/s,
    /// ω̄ = 0.025 rad/s, at the object's origin.
    pub fn paper_cube_corner() -> Self {
        Self::Indirect(IndirectSpec {
            force: 25.0,
            torque: 3.5,
            speed: 0.018,
            angular_speed: 0.025,
            mass: 1.0,
            compliance: 1.0,
            reference_point: [0.0; 3],
        })
    }

    /// Validates the specification and derives `M`, `C`, `E_kin`, `E_pot`.
    pub fn resolve(&self) -> Result<Norms, NormError> {
        match self {
            Self::Indirect(s) => s.resolve(),
            Self::Direct(s) => s.resolve(),
        }
    }
}

impl IndirectSpec {
    fn resolve(&self) -> Result<Norms, NormError> {
        let f = positive("force", self.force)?;
        let tau = positive("torque", self.torque)?;
        let v = positive("speed", self.speed)?;
        let w = positive("angular_speed", self.angular_speed)?;
        let m = positive("mass", self.mass)?;
        let c = positive("compliance", self.compliance)?;
        let reference_point = finite_point(self.reference_point)?;
        let l_t = v / w; // eq 7
        let l_w = tau / f; // eq 10
        let inertia = Matrix6::from_diagonal(&block_diagonal(m, m * l_t * l_t)); // eq 6
        let compliance = Matrix6::from_diagonal(&block_diagonal(c, c / (l_w * l_w))); // eq 9
        Norms::new(
            inertia,
            compliance,
            v * v * m, // eq 8
            f * f * c, // eq 11
            reference_point,
        )
    }
}

impl DirectSpec {
    fn resolve(&self) -> Result<Norms, NormError> {
        let inertia = symmetric_matrix("inertia", &self.inertia)?;
        let compliance = symmetric_matrix("compliance", &self.compliance)?;
        let e_kin = positive("kinetic_energy", self.kinetic_energy)?;
        let e_pot = positive("potential_energy", self.potential_energy)?;
        Norms::new(
            inertia,
            compliance,
            e_kin,
            e_pot,
            finite_point(self.reference_point)?,
        )
    }
}

impl Norms {
    /// Norms from matrices and energies; checks that both matrices are positive definite.
    pub fn new(
        inertia: Matrix6,
        compliance: Matrix6,
        kinetic_energy: f64,
        potential_energy: f64,
        reference_point: Point3<f64>,
    ) -> Result<Self, NormError> {
        positive("kinetic_energy", kinetic_energy)?;
        positive("potential_energy", potential_energy)?;
        if inertia.cholesky().is_none() {
            return Err(NormError::NotPositiveDefinite { name: "inertia" });
        }
        let compliance_cholesky = compliance
            .cholesky()
            .ok_or(NormError::NotPositiveDefinite { name: "compliance" })?
            .l();
        Ok(Self {
            inertia,
            compliance,
            kinetic_energy,
            potential_energy,
            twist_length: (inertia.trace_block(3) / inertia.trace_block(0)).sqrt(),
            wrench_length: (compliance.trace_block(0) / compliance.trace_block(3)).sqrt(),
            reference_point,
            compliance_cholesky,
        })
    }

    /// `tᵀ M t / 2` (eq 4) for twist coordinates at the reference point in the task frame.
    pub fn kinetic_energy_of(&self, t: &crate::se3::Vector6) -> f64 {
        0.5 * t.dot(&(self.inertia * t))
    }

    /// `wᵀ C w / 2` (eq 5) for wrench coordinates at the reference point in the task frame.
    pub fn potential_energy_of(&self, w: &crate::se3::Vector6) -> f64 {
        0.5 * w.dot(&(self.compliance * w))
    }

    /// The speed (m/s) of the reference point when the desired twist is a pure translation:
    /// `√(2 E_kin / M_vv)` (= √2·v̄ for the indirect spec).
    pub fn pure_translation_speed(&self) -> f64 {
        (2.0 * self.kinetic_energy / (self.inertia.trace_block(0) / 3.0)).sqrt()
    }

    /// The angular speed (rad/s) when the desired twist is a pure rotation about the
    /// reference point: `√(2 E_kin / M_ωω)` (= √2·ω̄ for the indirect spec).
    pub fn pure_rotation_speed(&self) -> f64 {
        (2.0 * self.kinetic_energy / (self.inertia.trace_block(3) / 3.0)).sqrt()
    }
}

trait TraceBlock {
    fn trace_block(&self, k: usize) -> f64;
}

impl TraceBlock for Matrix6 {
    fn trace_block(&self, k: usize) -> f64 {
        self[(k, k)] + self[(k + 1, k + 1)] + self[(k + 2, k + 2)]
    }
}

fn block_diagonal(a: f64, b: f64) -> crate::se3::Vector6 {
    crate::se3::Vector6::new(a, a, a, b, b, b)
}

fn positive(name: &'static str, value: f64) -> Result<f64, NormError> {
    if !value.is_finite() {
        Err(NormError::NonFinite { name, value })
    } else if value <= 0.0 {
        Err(NormError::NonPositive { name, value })
    } else {
        Ok(value)
    }
}

fn finite_point(p: [f64; 3]) -> Result<Point3<f64>, NormError> {
    for value in p {
        if !value.is_finite() {
            return Err(NormError::NonFinite {
                name: "reference_point",
                value,
            });
        }
    }
    Ok(Point3::from(p))
}

fn symmetric_matrix(name: &'static str, rows: &[[f64; 6]; 6]) -> Result<Matrix6, NormError> {
    let mut m = Matrix6::zeros();
    for (i, row) in rows.iter().enumerate() {
        for (j, &value) in row.iter().enumerate() {
            if !value.is_finite() {
                return Err(NormError::NonFinite { name, value });
            }
            m[(i, j)] = value;
        }
    }
    for i in 0..6 {
        for j in (i + 1)..6 {
            let (a, b) = (m[(i, j)], m[(j, i)]);
            if (a - b).abs() > 1e-12 * (a.abs() + b.abs()).max(f64::MIN_POSITIVE) {
                return Err(NormError::NotSymmetric {
                    name,
                    row: i,
                    col: j,
                    a,
                    b,
                });
            }
        }
    }
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn paper_section_7_2_values() {
        let n = MagnitudeSpec::paper_cube_corner().resolve().unwrap();
        // l_t = v̄/ω̄ = 0.018/0.025 = 0.72 m (eqs 7, 49)
        assert_relative_eq!(n.twist_length, 0.72, max_relative = 1e-12);
        // E_kin = v̄² m = 0.324e-3 J (eq 51)
        assert_relative_eq!(n.kinetic_energy, 0.324e-3, max_relative = 1e-12);
        // E_pot = f̄² c = 625 J (eq 52, which prints it as E'_pot; see DESIGN.md §6)
        assert_relative_eq!(n.potential_energy, 625.0, max_relative = 1e-12);
        // M = diag(I, 0.72² I) kg (eq 49)
        for k in 0..3 {
            assert_relative_eq!(n.inertia[(k, k)], 1.0);
            assert_relative_eq!(n.inertia[(k + 3, k + 3)], 0.72 * 0.72, max_relative = 1e-12);
        }
        // C = diag(I, I/l_w²) with l_w = τ̄/f̄ = 0.14 m, 1/l_w² ≈ 51.02 m⁻² — not eq 50's
        // printed 1/7.07² (DESIGN.md §6).
        assert_relative_eq!(n.wrench_length, 0.14, max_relative = 1e-12);
        for k in 0..3 {
            assert_relative_eq!(n.compliance[(k, k)], 1.0);
            assert_relative_eq!(
                n.compliance[(k + 3, k + 3)],
                1.0 / (0.14 * 0.14),
                max_relative = 1e-12
            );
        }
        assert!((n.compliance[(3, 3)] - 1.0 / (7.07 * 7.07)).abs() > 1.0);
        assert_eq!(
            n.inertia - Matrix6::from_diagonal(&n.inertia.diagonal()),
            Matrix6::zeros()
        );
    }

    #[test]
    fn resulting_speeds_are_root_two_times_the_spec() {
        let n = MagnitudeSpec::paper_cube_corner().resolve().unwrap();
        assert_relative_eq!(
            n.pure_translation_speed(),
            0.018 * 2f64.sqrt(),
            max_relative = 1e-12
        );
        assert_relative_eq!(
            n.pure_rotation_speed(),
            0.025 * 2f64.sqrt(),
            max_relative = 1e-12
        );
    }

    #[test]
    fn rejects_bad_magnitudes() {
        let base = match MagnitudeSpec::paper_cube_corner() {
            MagnitudeSpec::Indirect(s) => s,
            _ => unreachable!(),
        };
        let cases = [
            (
                IndirectSpec {
                    force: 0.0,
                    ..base.clone()
                },
                "force",
            ),
            (
                IndirectSpec {
                    torque: -1.0,
                    ..base.clone()
                },
                "torque",
            ),
            (
                IndirectSpec {
                    speed: f64::NAN,
                    ..base.clone()
                },
                "speed",
            ),
            (
                IndirectSpec {
                    angular_speed: f64::INFINITY,
                    ..base.clone()
                },
                "angular_speed",
            ),
        ];
        for (spec, field) in cases {
            let err = MagnitudeSpec::Indirect(spec).resolve().unwrap_err();
            assert!(err.to_string().contains(field), "{err}");
        }
    }

    #[test]
    fn rejects_non_spd_and_asymmetric_matrices() {
        let mut inertia = [[0.0; 6]; 6];
        let mut compliance = [[0.0; 6]; 6];
        for k in 0..6 {
            inertia[k][k] = 1.0;
            compliance[k][k] = 1.0;
        }
        let good = DirectSpec {
            inertia,
            compliance,
            kinetic_energy: 1.0,
            potential_energy: 1.0,
            reference_point: [0.0; 3],
        };
        assert!(
            MagnitudeSpec::Direct(Box::new(good.clone()))
                .resolve()
                .is_ok()
        );

        let mut not_pd = good.clone();
        not_pd.compliance[4][4] = -2.0;
        assert_eq!(
            MagnitudeSpec::Direct(Box::new(not_pd))
                .resolve()
                .unwrap_err(),
            NormError::NotPositiveDefinite { name: "compliance" }
        );

        let mut asym = good.clone();
        asym.inertia[0][1] = 0.5;
        assert!(matches!(
            MagnitudeSpec::Direct(Box::new(asym)).resolve().unwrap_err(),
            NormError::NotSymmetric {
                name: "inertia",
                row: 0,
                col: 1,
                ..
            }
        ));

        let mut nan = good;
        nan.inertia[2][2] = f64::NAN;
        assert!(matches!(
            MagnitudeSpec::Direct(Box::new(nan)).resolve().unwrap_err(),
            NormError::NonFinite {
                name: "inertia",
                ..
            }
        ));
    }

    #[test]
    fn json_forms() {
        let spec: MagnitudeSpec = serde_json::from_str(
            r#"{"indirect": {"force": 25, "torque": 3.5, "speed": 0.018, "angular_speed": 0.025}}"#,
        )
        .unwrap();
        assert_eq!(spec, MagnitudeSpec::paper_cube_corner());
        let unknown = serde_json::from_str::<MagnitudeSpec>(
            r#"{"indirect": {"force": 25, "torque": 3.5, "speed": 0.018, "angualr_speed": 0.025}}"#,
        );
        assert!(unknown.is_err());
    }
}
