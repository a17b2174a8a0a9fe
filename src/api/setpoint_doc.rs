//! The OpenAPI documentation of a setpoint and its parts: pose, twist, wrench, subspaces,
//! principal contacts, and the guard and settle conditions (the JSON of the library's
//! [`Setpoint`](crate::task_generator::Setpoint)).

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// One setpoint (the documentation of the library's `Setpoint` JSON): desired pose, twist,
/// wrench and the force/velocity subspaces of one controller tick, and the holds the stream
/// states. Everything is expressed in the task (environment) frame; each screw carries its
/// reference point.
///
/// **Clock semantics.** `t` is the planned time. A conforming executor takes each setpoint
/// when its stream clock reaches `t`, except while a hold is open: at the end of a segment
/// whose setpoints carry a `guard` (the object not yet in `guard.until_cf`), and at the end of
/// a CF whose last setpoints carry a `settle` (the force error in W not yet under
/// `settle.tolerance` for `settle.dwell_s`), it tracks the last setpoint with zero twist and
/// holds the stream clock, until the condition holds or `max_wait_s` has passed. Everything
/// after shifts by the hold. `seq` is the stream index: `?from=SEQ` resumes at the same
/// setpoint whatever the holds were.
///
/// **Smoothness.** Within a segment the pose follows the segment's screw with the
/// minimum-jerk profile `s(u) = 10u³ − 15u⁴ + 6u⁵`: `twist` is zero at every planned pose and
/// continuous, with bounded jerk; at a CF transition the first setpoints carry a `blend`.
#[derive(Debug, Serialize, Deserialize, ToSchema)]
#[schema(as = Setpoint)]
pub struct SetpointDoc {
    /// `stamp`: the planned time `t` (s); `frame_id`: the task frame the pose, twist, wrench
    /// and subspaces are expressed in (`environment`).
    pub header: crate::se3::Header,
    /// Sequence number, 0-based.
    pub seq: u64,
    /// Time since the start (s).
    pub t: f64,
    /// Path segment index `i` (the segment `X_i → X_{i+1}`).
    pub segment: u64,
    /// Contact formation index (that of `X_{i+1}`).
    pub cf: u64,
    /// Desired pose `X_d` (eq 17): the object frame in the task frame.
    pub pose: PoseDoc,
    /// Desired twist `t_d` (eq 14), reduced to the object's reference point at `X_d`.
    pub twist: TwistDoc,
    /// Desired wrench `w_d` (eq 21), exerted by the environment on the object, reduced to the
    /// object's reference point at the segment's end pose. Where a segment starts in contact
    /// with a step of `w_d` (the stream's first segment from its unloaded start, a guarded
    /// press), its first setpoints carry a preload instead, `w_prev + 3 (w_d − w_prev)`, for
    /// the time the force loop of the time law's closed loop (`K_w`, the stiffnesses, the
    /// blend) takes to bring the contact wrench to `w_d`; then `w_d`.
    pub wrench: WrenchDoc,
    /// Subspaces `W` and `T` (eqs 25–29).
    pub subspaces: SubspacesDoc,
    /// On every setpoint of a segment that makes a contact (absent otherwise). A contact is
    /// made by a *guarded move* from free space: the
    /// CF's first segment is a pose-controlled approach that carries the previous CF's
    /// subspaces and wrench (so the approach direction is in its `T` and the orientation is
    /// held by the pose loop) and ends at the contact pose with zero twist; the guarded *press*
    /// follows, at that pose with zero twist and the new CF's subspaces and wrench, and its
    /// force loop builds the contact wrench. From a CF in contact (by a translation that keeps
    /// its contacts), the contact-making segment is guarded and its force loop closes the gap:
    /// its `W` holds the CF's contact directions and each new contact's normal as a pure force
    /// through the reference point (not the torques the new contacts will carry, so the
    /// object does not turn before it touches), and a rest at the contact pose with the new
    /// CF's own subspaces and wrench follows, with a `blend` from the approach's. Other
    /// transitions from a contact are one guarded segment with the new CF's subspaces.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub guard: Option<GuardDoc>,
    /// On every setpoint of a CF's last segment (absent otherwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settle: Option<SettleDoc>,
    /// On a CF's first setpoints (its first `min(blend_s, D_CF/2)` seconds, counted from the
    /// press after a pose-controlled approach), and on the first setpoints of the rest after a
    /// pure-force approach (from the approach's strategy); absent otherwise: blend the
    /// previous strategy into this one's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub blend: Option<BlendDoc>,
}

/// The blend of the controller's strategies at a CF transition (the library's
/// `task_generator::Blend`, paper ref [11]). A conforming controller commands
/// `t_c = weight · t_c(setpoint's subspaces, wrench) + (1 − weight) · t_c(blend's subspaces,
/// wrench)`, both by the hybrid control law with the setpoint's pose and twist and the same
/// measurements. `weight` rises smoothly from 0 at the CF's start to 1 at the window's end
/// (`s(u) = 10u³ − 15u⁴ + 6u⁵`), so the commanded twist does not step at the transition.
#[derive(Debug, Serialize, Deserialize, ToSchema)]
pub struct BlendDoc {
    /// Weight `α` of the setpoint's own subspaces and wrench.
    #[schema(minimum = 0, maximum = 1)]
    pub weight: f64,
    /// The previous CF's `W` and `T` (at its own reference point).
    pub subspaces: SubspacesDoc,
    /// The previous CF's desired wrench `w_d` (at its own reference point).
    pub wrench: WrenchDoc,
}

/// A pose `X = [R p; 0 1]` (paper eq 1) as JSON: the object frame relative to the task
/// (environment) frame. The position is an array like every 3-vector of the API; the
/// orientation is a ROS geometry_msgs quaternion `{x, y, z, w}`.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[schema(as = Pose)]
pub struct PoseDoc {
    /// Position `p = [x, y, z]` (m) of the object frame's origin, task frame.
    #[schema(min_items = 3, max_items = 3)]
    pub position: [f64; 3],
    /// Orientation `R` as a unit quaternion.
    pub orientation: QuaternionDoc,
}

/// A unit quaternion `x i + y j + z k + w` (ROS geometry_msgs/Quaternion); its norm must be 1
/// within 1e-6.
///
/// No other member is accepted (`additionalProperties: false`), as the pose reader refuses one.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(as = Quaternion)]
pub struct QuaternionDoc {
    /// `x`: the `i` component of the vector part.
    pub x: f64,
    /// `y`: the `j` component.
    pub y: f64,
    /// `z`: the `k` component.
    pub z: f64,
    /// `w`: the scalar part.
    pub w: f64,
}

/// A pose as a request may give it: as [`PoseDoc`] (`Pose`), or with the orientation in the
/// earlier array form `[qx, qy, qz, qw]` (still accepted; responses always use the object).
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[schema(as = PoseInput)]
pub struct PoseInputDoc {
    /// Position `p = [x, y, z]` (m) of the object frame's origin, task frame.
    #[schema(min_items = 3, max_items = 3)]
    pub position: [f64; 3],
    /// Orientation `R` as a unit quaternion: `{x, y, z, w}`, or `[qx, qy, qz, qw]` (vector part
    /// first, scalar last).
    pub orientation: QuaternionInputDoc,
}

/// A unit quaternion as a request may give it: `{x, y, z, w}` (the `Quaternion` schema), or
/// the earlier array `[qx, qy, qz, qw]` (vector part first, scalar last).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(untagged)]
pub enum QuaternionInputDoc {
    /// `{x, y, z, w}` (ROS geometry_msgs/Quaternion).
    Object(QuaternionDoc),
    /// `[qx, qy, qz, qw]`.
    Array([f64; 4]),
}

impl utoipa::PartialSchema for QuaternionInputDoc {
    fn schema() -> utoipa::openapi::RefOr<utoipa::openapi::schema::Schema> {
        use utoipa::openapi::schema::{
            ArrayBuilder, ObjectBuilder, OneOfBuilder, Ref, Schema, Type,
        };
        let one_of = OneOfBuilder::new()
            .item(Ref::from_schema_name("Quaternion"))
            .item(
                ArrayBuilder::new()
                    .items(ObjectBuilder::new().schema_type(Type::Number))
                    .min_items(Some(4))
                    .max_items(Some(4))
                    .description(Some(
                        "`[qx, qy, qz, qw]`: vector part first, scalar last (the earlier form, \
                         still accepted)",
                    )),
            )
            .description(Some(
                "A unit quaternion (norm 1 within 1e-6): `{x, y, z, w}`, or the array \
                 `[qx, qy, qz, qw]`.",
            ))
            .build();
        Schema::OneOf(one_of).into()
    }
}

impl ToSchema for QuaternionInputDoc {
    fn name() -> std::borrow::Cow<'static, str> {
        "QuaternionInput".into()
    }
}

/// A twist `t = [v; ω]` (paper eq 3) with its frame and reference point.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[schema(as = Twist)]
pub struct TwistDoc {
    /// `v` (m/s): the velocity of the body point at `ref_point`, in `frame`.
    #[schema(min_items = 3, max_items = 3)]
    pub linear: [f64; 3],
    /// `ω` (rad/s), in `frame`.
    #[schema(min_items = 3, max_items = 3)]
    pub angular: [f64; 3],
    /// The frame both vectors and `ref_point` are expressed in.
    pub frame: crate::se3::Frame,
    /// The reference point `[x, y, z]` (m), in `frame` coordinates.
    #[schema(min_items = 3, max_items = 3)]
    pub ref_point: [f64; 3],
}

/// A wrench `w = [f; τ]` (paper eq 2) with its frame and reference point.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[schema(as = Wrench)]
pub struct WrenchDoc {
    /// `f` (N), in `frame`.
    #[schema(min_items = 3, max_items = 3)]
    pub force: [f64; 3],
    /// `τ` (N·m), the moment about `ref_point`, in `frame`.
    #[schema(min_items = 3, max_items = 3)]
    pub torque: [f64; 3],
    /// The frame both vectors and `ref_point` are expressed in.
    pub frame: crate::se3::Frame,
    /// The reference point `[x, y, z]` (m), in `frame` coordinates.
    #[schema(min_items = 3, max_items = 3)]
    pub ref_point: [f64; 3],
}

/// The wrench-controlled subspace `W` and the twist-controlled subspace `T` (eqs 25–30):
/// `dim_wrench` wrench directions `[f; τ]` and `dim_twist = 6 − dim_wrench` twist directions
/// `[v; ω]`, expressed in `frame` and reduced to `ref_point`.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[schema(as = Subspaces)]
pub struct SubspacesDoc {
    /// `h = dim W`, the contact strength (eq 24).
    #[schema(minimum = 0, maximum = 6)]
    pub dim_wrench: u64,
    /// `dim T = 6 − dim W`.
    #[schema(minimum = 0, maximum = 6)]
    pub dim_twist: u64,
    /// The frame of both bases and of `ref_point`.
    pub frame: crate::se3::Frame,
    /// The reference point `[x, y, z]` (m) both bases are reduced to, in `frame` coordinates.
    #[schema(min_items = 3, max_items = 3)]
    pub ref_point: [f64; 3],
    /// The basis of `W`: `dim_wrench` wrenches `[fx, fy, fz, τx, τy, τz]`.
    #[schema(value_type = Vec<[f64; 6]>, max_items = 6)]
    pub wrench_basis: Vec<[f64; 6]>,
    /// The basis of `T`: `dim_twist` twists `[vx, vy, vz, ωx, ωy, ωz]`.
    #[schema(value_type = Vec<[f64; 6]>, max_items = 6)]
    pub twist_basis: Vec<[f64; 6]>,
}

/// A principal contact `{kind, moving, fixed}` with feature ids (`F3`, `E7`, `V0`).
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[schema(as = PrincipalContact)]
pub struct PrincipalContactDoc {
    /// The kind: the features' dimensions, moving first (`face-face`, `edge-face`,
    /// `vertex-face`, `face-edge`, `edge-edge`, `face-vertex`).
    #[schema(example = "face-face")]
    pub kind: String,
    /// A feature id of the manipulated object (`F<n>`, `E<n>`, `V<n>`).
    #[schema(pattern = "^[FEV](0|[1-9][0-9]*)$")]
    pub moving: String,
    /// A feature id of the environment.
    #[schema(pattern = "^[FEV](0|[1-9][0-9]*)$")]
    pub fixed: String,
}

/// A guarded segment (the library's `task_generator::Guard`): at its end, hold the stream
/// clock until the object is in `until_cf`, at most `max_wait_s`.
#[derive(Debug, Serialize, Deserialize, ToSchema)]
pub struct GuardDoc {
    /// Index of the CF the segment enters.
    pub cf: u64,
    /// That CF's principal contacts `{kind, moving, fixed}` (empty when the task's CFs are
    /// only labelled; then `cf` names it).
    pub until_cf: Vec<PrincipalContactDoc>,
    /// Longest hold at the segment's end (s).
    pub max_wait_s: f64,
    /// Expected speed (m/s) at which the force loop closes the gap (0: not predicted).
    pub approach_speed: f64,
    /// Largest gap (m) to the new contact at the segment's start (0 for a press: its
    /// approach ended at the contact).
    pub gap: f64,
}

/// The end of a CF (the library's `task_generator::Settle`): hold the stream clock until the
/// force error in W has stayed under `tolerance` for `dwell_s`, at most `max_wait_s`.
#[derive(Debug, Serialize, Deserialize, ToSchema)]
pub struct SettleDoc {
    /// Force error (N, in W) under which the wrench counts as settled.
    pub tolerance: f64,
    /// How long (s) it must stay under the tolerance.
    pub dwell_s: f64,
    /// Longest hold (s).
    pub max_wait_s: f64,
    /// Settle time (s) the time law expects from the CF's contact, dwell included.
    pub expected_s: f64,
}
