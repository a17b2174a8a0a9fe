//! [`HybridController`]: one tick of the hybrid force/velocity controller (paper §5, eqs 31–41).
//!
//! See the [module docs](super) for the equations and the wrench sign convention.

use nalgebra::{Point3, Vector3};

use super::gains::{ControllerGains, GainsError, compliance, validate_stiffness};
use super::weighted_pinv::{SubspaceOperators, Weights};
use crate::se3::{Frame, Matrix6, Pose, Twist, Vector6, Wrench, log};
use crate::task_generator::{Setpoint, Subspaces};

/// Relative tolerance of the reciprocity check `|w_i · t_j| ≤ tol · |w_i| |t_j|` (eq 30) made
/// when new subspaces arrive.
pub const RECIPROCITY_TOLERANCE: f64 = 1e-6;

/// The result of one controller tick. Every twist and wrench here is expressed in the
/// environment (task) frame and reduced to the working point, the setpoint's
/// `subspaces.ref_point`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlOutput {
    /// `t_c = t_c^t + t_c^w` (eq 40): the twist to command to a velocity-controlled robot, for
    /// the manipulated object.
    pub twist: Twist,
    /// `t_c^t = P_T (t_d + K_X t_Δ)` (eqs 31, 32, 38): the part in the twist space `T`.
    pub twist_part: Twist,
    /// `t_c^w = −K_w Q_W (w_d − w_m)` (eqs 36, 39 with cfplan's sign): the part that changes the
    /// contact wrench through the mount compliance.
    pub wrench_part: Twist,
    /// `P_W (w_d − w_m)`: the wrench error the wrench loop acts on (its `C_c`-weighted projection
    /// onto `span(W)`), for telemetry (paper Fig. 10 plots the measured wrench projected the same
    /// way).
    pub wrench_error_in_w: Wrench,
    /// `t_Δ` (eqs 33–34): the body twist `log(X_m⁻¹ X_d)` that would carry the measured pose onto
    /// the desired one in unit time, re-expressed in the environment frame at the working point.
    /// Its whole value is reported; only `P_T t_Δ` is fed back.
    pub pose_error: Twist,
}

/// Why a controller tick was refused. The controller's state (its cached subspaces) is left as
/// it was.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ControlError {
    /// An input is not expressed in the task (environment) frame.
    #[error(
        "{quantity} is expressed in {found:?}, the controller needs the environment (task) frame"
    )]
    WrongFrame {
        /// Which input.
        quantity: &'static str,
        /// The frame it came in.
        found: Frame,
    },
    /// An input has a NaN or infinite coordinate.
    #[error("{quantity} is not finite")]
    NonFinite {
        /// Which input.
        quantity: &'static str,
    },
    /// A blend's weight is not a number in `[0, 1]`.
    #[error("the blend weight must be in [0, 1], got {weight}")]
    InvalidBlendWeight {
        /// The weight given.
        weight: f64,
    },
    /// `dim_wrench` is larger than 6.
    #[error("subspaces declare dim(W) = {dim_wrench}, at most 6 is possible")]
    InvalidDimension {
        /// The declared `dim(W)`.
        dim_wrench: usize,
    },
    /// A basis does not have the rank its declared dimension says (linearly dependent or zero
    /// columns).
    #[error(
        "subspaces declare dim(W) = {dim_wrench}, dim(T) = {}, but the bases have rank {rank_wrench} and {rank_twist}",
        6 - dim_wrench
    )]
    DegenerateSubspaces {
        /// The declared `dim(W)`.
        dim_wrench: usize,
        /// Numerical rank of the wrench basis.
        rank_wrench: usize,
        /// Numerical rank of the twist basis.
        rank_twist: usize,
    },
    /// A wrench basis vector does work on a twist basis vector (eq 30 violated).
    #[error(
        "subspaces are not reciprocal: W column {wrench_column} · T column {twist_column} has relative size {relative:e}"
    )]
    NotReciprocal {
        /// The column of `W`.
        wrench_column: usize,
        /// The column of `T`.
        twist_column: usize,
        /// `|w · t| / (|w| |t|)`.
        relative: f64,
    },
}

/// The hybrid force/velocity controller of paper §5.
///
/// It holds the gains and, between ticks, the weighted pseudo-inverses and projectors of the last
/// subspaces it saw; they are recomputed (a few 6×6 SVDs) only when a setpoint brings different
/// subspaces, so a steady tick is a handful of fixed-size mat-vecs and allocates nothing.
#[derive(Debug, Clone)]
pub struct HybridController {
    gains: ControllerGains,
    mount_stiffness: Matrix6,
    weights: Weights,
    cached: Option<Subspaces>,
    ops: SubspaceOperators,
    /// The subspaces a [`Blend`](crate::task_generator::Blend) blends from, and their operators.
    cached_blend: Option<Subspaces>,
    ops_blend: SubspaceOperators,
    updates: u64,
}

impl HybridController {
    /// A controller with `gains` (after [`ControllerGains::validate`]) working through a mount
    /// of stiffness `mount_stiffness` (`K_c`, body coordinates at the object origin, after
    /// [`validate_stiffness`]; its inverse is the `C_c` of eqs 37 and 39). `K_c` belongs to the
    /// plant: take it from the mount the controller acts through.
    pub fn new(gains: ControllerGains, mount_stiffness: &Matrix6) -> Result<Self, GainsError> {
        gains.validate()?;
        validate_stiffness(mount_stiffness)?;
        let weights = Weights::new(&gains.inertia_weight, &compliance(mount_stiffness)).ok_or(
            GainsError::NotPositiveDefinite {
                name: "mount_stiffness",
            },
        )?;
        let zero = Matrix6::zeros();
        let none = SubspaceOperators {
            twist_pinv: zero,
            twist_projector: zero,
            wrench_pinv: zero,
            wrench_projector: zero,
            wrench_to_twist: zero,
            rank_twist: 0,
            rank_wrench: 0,
        };
        Ok(Self {
            gains,
            mount_stiffness: *mount_stiffness,
            weights,
            cached: None,
            ops: none,
            cached_blend: None,
            ops_blend: none,
            updates: 0,
        })
    }

    /// The gains in use.
    pub fn gains(&self) -> &ControllerGains {
        &self.gains
    }

    /// `K_c`, the stiffness of the mount the controller works through.
    pub fn mount_stiffness(&self) -> &Matrix6 {
        &self.mount_stiffness
    }

    /// The weights `M_c`, `C_c` and their square roots.
    pub fn weights(&self) -> &Weights {
        &self.weights
    }

    /// The operators of the cached subspaces, `None` before the first successful tick.
    pub fn operators(&self) -> Option<(&Subspaces, &SubspaceOperators)> {
        self.cached.as_ref().map(|s| (s, &self.ops))
    }

    /// How many times the operators were recomputed (once per change of subspaces).
    pub fn operator_updates(&self) -> u64 {
        self.updates
    }

    /// One control tick: the command twist `t_c` for the setpoint `setpoint`, the measured object
    /// pose `measured_pose` (`X_m`, object in environment frame) and the measured contact wrench
    /// `measured_wrench` (`w_m`, the wrench the **environment exerts on the object**, environment
    /// frame, any reference point).
    ///
    /// All inputs are reduced to the working point `r = setpoint.subspaces.ref_point`; the
    /// setpoint's twist, wrench and subspaces and the measured wrench must be expressed in
    /// [`Frame::Environment`] and finite.
    ///
    /// **Blend.** When the setpoint carries a [`Blend`](crate::task_generator::Blend) of weight
    /// `α` (a CF's first setpoints), every output twist is `α · (this setpoint's strategy) +
    /// (1 − α) · (the blend's strategy)`, the latter being eqs 31–41 with the blend's subspaces
    /// and wrench (at their own reference point, then reduced to `r`) and the same `X_d`, `t_d`,
    /// `X_m`, `w_m`. `wrench_error_in_w` stays that of the setpoint's own `W`. Both sets of
    /// operators are cached, so a blending tick allocates nothing either.
    pub fn step(
        &mut self,
        setpoint: &Setpoint,
        measured_pose: &Pose,
        measured_wrench: &Wrench,
    ) -> Result<ControlOutput, ControlError> {
        check_frame("setpoint twist", setpoint.twist.frame)?;
        check_frame("setpoint wrench", setpoint.wrench.frame)?;
        check_frame("setpoint subspaces", setpoint.subspaces.frame)?;
        check_frame("measured wrench", measured_wrench.frame)?;
        check_finite("setpoint pose", pose_is_finite(&setpoint.pose))?;
        check_finite("setpoint twist", setpoint.twist.is_finite())?;
        check_finite("setpoint wrench", setpoint.wrench.is_finite())?;
        check_finite("measured pose", pose_is_finite(measured_pose))?;
        check_finite("measured wrench", measured_wrench.is_finite())?;
        if let Some(b) = &setpoint.blend {
            check_frame("blend subspaces", b.subspaces.frame)?;
            check_frame("blend wrench", b.wrench.frame)?;
            check_finite("blend wrench", b.wrench.is_finite())?;
            if !(0.0..=1.0).contains(&b.weight) {
                return Err(ControlError::InvalidBlendWeight { weight: b.weight });
            }
            if !same_subspaces(self.cached_blend.as_ref(), &b.subspaces) {
                let ops = if same_subspaces(self.cached.as_ref(), &b.subspaces) {
                    self.ops
                } else {
                    self.compute_operators(&b.subspaces)?
                };
                self.ops_blend = ops;
                self.cached_blend = Some(b.subspaces);
            }
        }
        if !same_subspaces(self.cached.as_ref(), &setpoint.subspaces) {
            let ops = if same_subspaces(self.cached_blend.as_ref(), &setpoint.subspaces) {
                self.ops_blend
            } else {
                self.compute_operators(&setpoint.subspaces)?
            };
            self.ops = ops;
            self.cached = Some(setpoint.subspaces);
        }

        let r = setpoint.subspaces.ref_point;
        let frame = Frame::Environment;

        // t_d at the working point (eq 31's input).
        let t_d = setpoint.twist.reduced_to(r).to_vector();

        // t_Δ (eq 34, X_n read as X_m): a body twist of the measured frame at its origin, so
        // rotate it into the environment frame, place it at X_m's origin and move it to r.
        let xi = log(&(measured_pose.inverse() * setpoint.pose));
        let rot = measured_pose.rotation;
        let pose_error = Twist::new(
            rot * Vector3::new(xi[0], xi[1], xi[2]),
            rot * Vector3::new(xi[3], xi[4], xi[5]),
            frame,
            Point3::from(measured_pose.translation.vector),
        )
        .reduced_to(r);

        let (mut tt, mut tw, e_w) = self.strategy(
            &self.ops,
            r,
            t_d,
            &pose_error,
            &setpoint.wrench,
            measured_wrench,
        );
        if let Some(b) = &setpoint.blend {
            // The previous CF's strategy at its own point, its twists then moved to r.
            let rb = b.subspaces.ref_point;
            let t_d_b = setpoint.twist.reduced_to(rb).to_vector();
            let (ttb, twb, _) = self.strategy(
                &self.ops_blend,
                rb,
                t_d_b,
                &pose_error,
                &b.wrench,
                measured_wrench,
            );
            let at_r = |v: &Vector6| Twist::from_vector(v, frame, rb).reduced_to(r).to_vector();
            let a = b.weight;
            tt = tt * a + at_r(&ttb) * (1.0 - a);
            tw = tw * a + at_r(&twb) * (1.0 - a);
        }

        Ok(ControlOutput {
            twist: Twist::from_vector(&(tt + tw), frame, r),
            twist_part: Twist::from_vector(&tt, frame, r),
            wrench_part: Twist::from_vector(&tw, frame, r),
            wrench_error_in_w: Wrench::from_vector(&e_w, frame, r),
            pose_error,
        })
    }

    /// One strategy (eqs 31–41) at the point `r` its operators `ops` are for: `t_c^t`, `t_c^w`
    /// and `P_W (w_d − w_m)`, all at `r`. `t_d` is the desired twist at `r`.
    fn strategy(
        &self,
        ops: &SubspaceOperators,
        r: Point3<f64>,
        t_d: Vector6,
        pose_error: &Twist,
        w_d: &Wrench,
        w_m: &Wrench,
    ) -> (Vector6, Vector6, Vector6) {
        // w_d − w_m at the working point (eq 36's input).
        let e: Vector6 = w_d.reduced_to(r).to_vector() - w_m.reduced_to(r).to_vector();
        // eqs 31, 32, 38: t_c^t = T (u_t + u_X) = P_T (t_d + K_X t_Δ).
        let tt =
            ops.twist_projector * (t_d + pose_error.reduced_to(r).to_vector() * self.gains.k_pose);
        // eqs 36, 39 with the sign for w = "environment on object":
        // t_c^w = −C_c W u_w = −K_w Q_W (w_d − w_m).
        let tw = ops.wrench_to_twist * e * (-self.gains.k_wrench);
        (tt, tw, ops.wrench_projector * e)
    }

    /// Checks `s` and computes its operators (counted in [`operator_updates`](Self::operator_updates)).
    fn compute_operators(&mut self, s: &Subspaces) -> Result<SubspaceOperators, ControlError> {
        if s.dim_wrench > 6 {
            return Err(ControlError::InvalidDimension {
                dim_wrench: s.dim_wrench,
            });
        }
        let finite = [
            s.wrench_basis.as_slice(),
            s.twist_basis.as_slice(),
            s.ref_point.coords.as_slice(),
        ]
        .iter()
        .all(|part| part.iter().all(|x| x.is_finite()));
        check_finite("setpoint subspaces", finite)?;
        let ops =
            SubspaceOperators::new(&s.wrench_basis, &s.twist_basis, s.dim_wrench, &self.weights);
        if ops.rank_wrench != s.dim_wrench || ops.rank_twist != 6 - s.dim_wrench {
            return Err(ControlError::DegenerateSubspaces {
                dim_wrench: s.dim_wrench,
                rank_wrench: ops.rank_wrench,
                rank_twist: ops.rank_twist,
            });
        }
        for i in 0..s.dim_wrench {
            let w = s.wrench_basis.column(i);
            for j in 0..6 - s.dim_wrench {
                let t = s.twist_basis.column(j);
                let relative = w.dot(&t).abs() / (w.norm() * t.norm());
                if relative > RECIPROCITY_TOLERANCE {
                    return Err(ControlError::NotReciprocal {
                        wrench_column: i,
                        twist_column: j,
                        relative,
                    });
                }
            }
        }
        self.updates += 1;
        Ok(ops)
    }
}

/// Whether `cached` holds exactly the subspaces `s`, bit for bit: the test that decides whether
/// the cached operators may be reused. It runs on every tick, so it is written to vectorise (an
/// OR of the XORed bit patterns over the 75 coordinates, no early exit), where the derived
/// `PartialEq` compares element by element through nalgebra's iterators and took half of a
/// steady tick. Bitwise equality implies `==`; the one difference (`-0.0` against `0.0`) only
/// costs a recomputation, and NaN never reaches here (the subspaces are checked finite before
/// they are cached).
#[inline]
fn same_subspaces(cached: Option<&Subspaces>, s: &Subspaces) -> bool {
    let Some(c) = cached else {
        return false;
    };
    // Fixed trip counts over arrays: no bounds checks, so the loops vectorise.
    fn bits<const N: usize>(a: &[f64], b: &[f64]) -> u64 {
        let (Ok(a), Ok(b)) = (<&[f64; N]>::try_from(a), <&[f64; N]>::try_from(b)) else {
            return 1;
        };
        let mut acc = 0u64;
        for i in 0..N {
            acc |= a[i].to_bits() ^ b[i].to_bits();
        }
        acc
    }
    c.dim_wrench == s.dim_wrench
        && c.frame == s.frame
        && (bits::<36>(c.wrench_basis.as_slice(), s.wrench_basis.as_slice())
            | bits::<36>(c.twist_basis.as_slice(), s.twist_basis.as_slice())
            | bits::<3>(c.ref_point.coords.as_slice(), s.ref_point.coords.as_slice()))
            == 0
}

fn check_frame(quantity: &'static str, found: Frame) -> Result<(), ControlError> {
    if found == Frame::Environment {
        Ok(())
    } else {
        Err(ControlError::WrongFrame { quantity, found })
    }
}

fn check_finite(quantity: &'static str, finite: bool) -> Result<(), ControlError> {
    if finite {
        Ok(())
    } else {
        Err(ControlError::NonFinite { quantity })
    }
}

fn pose_is_finite(x: &Pose) -> bool {
    x.translation.vector.iter().all(|v| v.is_finite())
        && x.rotation.coords.iter().all(|v| v.is_finite())
}

#[cfg(test)]
mod tests;
