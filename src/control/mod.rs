//! The hybrid force/velocity controller (paper §5, eqs 31–41).
//!
//! Each control tick turns one [`Setpoint`](crate::task_generator::Setpoint) — desired pose
//! `X_d`, twist `t_d`, wrench `w_d` and the subspaces `W` (wrench controlled, `h` columns) and
//! `T` (twist controlled, `6 − h` columns) — plus the measured pose `X_m` and contact wrench
//! `w_m` into a twist `t_c` for a velocity-controlled robot. Two proportional loops run side by
//! side, each only in its own subspace:
//!
//! **Twist space `T` (§5.1).** The feed-forward `t_d` and a pose feedback are projected onto `T`
//! with the inertia-weighted pseudo-inverse `T^{†M_c} = (Tᵀ M_c T)⁻¹ Tᵀ M_c` (eq 35):
//!
//! ```text
//! u_t = T^{†M_c} t_d                        (31)
//! u_X = K_X T^{†M_c} t_Δ                    (32)
//! t_Δ ≅ log(X_m⁻¹ X_d)                      (33, 34; the paper's X_n is the measured X_m)
//! t_c^t = T (u_t + u_X)                      (38)
//! ```
//!
//! `log(X_m⁻¹ X_d)` is a *body* twist (expressed in the measured object frame, at its origin);
//! the controller rotates it into the environment frame and reduces it to the working point
//! before projecting. Projecting with `M_c` picks the twist in `T` that is closest in kinetic
//! energy, a physical norm, so the result does not depend on units or on the basis chosen for
//! `T` (§6.3.2): `T (u_t + u_X) = P_T (t_d + K_X t_Δ)` with the projector
//! `P_T = T T^{†M_c}`.
//!
//! **Wrench space `W` (§5.2–5.3).** The wrench error is projected onto `W` with the
//! compliance-weighted pseudo-inverse `W^{†C_c} = (Wᵀ C_c W)⁻¹ Wᵀ C_c` (eq 37), giving the desired
//! rate of wrench change `u_w = K_w W^{†C_c} (w_d − w_m)` (36). A velocity-controlled robot can
//! only change a contact wrench by deforming a compliance — the flexible mount — so the rate is
//! turned into a twist through `C_c` (39). The two parts add up (40, 41).
//!
//! # Sign convention (DESIGN.md §12)
//!
//! In cfplan **every contact wrench — `w_d` in the setpoint and the measured `w_m` — is the wrench
//! the environment exerts on the manipulated object**, expressed in the environment frame (eq
//! 19: the unit forces point from the environment towards the object). Pressing harder into a
//! contact *increases* that wrench, and it is done by moving the object *against* the wrench's
//! direction, into the contact. A positive error `w_d − w_m` (too little contact force) must
//! therefore produce a motion into the contact, so cfplan commands
//!
//! ```text
//! t_c^w = −C_c W u_w = −K_w Q_W (w_d − w_m),   Q_W = C_c W (Wᵀ C_c W)⁻¹ Wᵀ C_c
//! t_c   = t_c^t + t_c^w
//! ```
//!
//! Eq 39 prints `+C_c W u_w`, which is right when wrenches are taken as "object on environment";
//! used with eq 19's sign it is positive feedback and pushes the object away from the contact.
//! Through a mount of stiffness `K_c = C_c⁻¹` the minus sign gives `ẇ_m = K_w P_W (w_d − w_m)`,
//! a first-order convergence at rate `K_w` in `W`. The closed-loop test in
//! `hybrid/tests.rs` (a cube pressed on a floor) shows convergence with this sign and run-away
//! with the printed one.
//!
//! # Units of `C_c`
//!
//! Eq 56 prints `C_c` in N/m and N·m/rad: that is a stiffness. cfplan stores it as the mount
//! stiffness `K_c` of the mount (a property of the plant, given to [`HybridController::new`]
//! next to the gains) and uses `C_c = K_c⁻¹` ([`compliance`]) in eqs 37 and 39 (DESIGN.md §6).
//!
//! # Frames, points and cost
//!
//! Every tick, all inputs are reduced to one *working point*, the setpoint's
//! `subspaces.ref_point` (the object reference point at `X_{i+1}`), and must be expressed in
//! the environment frame; `M_c` and `C_c` are understood at that point in that frame. The output
//! twists are expressed there too. The weighted pseudo-inverses and the projectors `P_T`, `P_W`,
//! `Q_W` ([`SubspaceOperators`]) are computed through the SVD only when the subspaces change;
//! a steady tick is one SE(3) log and three 6×6 mat-vecs, with no heap allocation.
//!
//! ```
//! use cfplan::control::{ControllerGains, HybridController};
//! use cfplan::se3::{Frame, Pose, Twist, Wrench};
//! use cfplan::task_generator::{Setpoint, Subspaces};
//! use nalgebra::Point3;
//!
//! let r = Point3::new(0.0, 0.0, 0.125);
//! let sp = Setpoint {
//!     seq: 0, time: 0.0, segment: 0, cf_index: 0,
//!     pose: Pose::translation(0.0, 0.0, 0.125),
//!     twist: Twist::zero(Frame::Environment, r),
//!     wrench: Wrench::zero(Frame::Environment, r),
//!     subspaces: Subspaces::free(Frame::Environment, r),
//!     guard: None, settle: None, blend: None,
//! };
//! let k_c = cfplan::sim::eq56_stiffness();
//! let mut controller = HybridController::new(ControllerGains::default(), &k_c).unwrap();
//! let out = controller.step(&sp, &sp.pose, &sp.wrench).unwrap();
//! assert_eq!(out.twist.to_vector().norm(), 0.0);
//! ```

mod gains;
mod hybrid;
mod weighted_pinv;

pub use gains::{ControllerGains, GainName, GainsError, compliance, validate_stiffness};
pub use hybrid::{ControlError, ControlOutput, HybridController, RECIPROCITY_TOLERANCE};
pub use weighted_pinv::{
    RANK_TOLERANCE, SubspaceOperators, WeightedPinv, Weights, pseudo_inverse, spd_sqrt,
};
