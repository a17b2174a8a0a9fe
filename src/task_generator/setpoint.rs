//! [`Setpoint`]: one tick of the hybrid controller's task specification (§3.2).

use serde::{Deserialize, Serialize, Serializer};

use super::{Blend, Guard, Settle, Subspaces};
use crate::se3::{Header, Pose, PoseJson, Twist, Wrench};

/// The controller primitives for one control tick (paper §3.2, Fig. 4): desired pose `X_d`,
/// twist `t_d`, wrench `w_d` and the subspaces `W`, `T`.
///
/// Frames and points: everything is expressed in the task (environment) frame. `twist` is
/// reduced to the object's reference point at the desired pose `X_d`; `wrench` and `subspaces`
/// are reduced to the object's reference point at the end pose `X_{i+1}` of the segment, where
/// the contact information was taken (§4.3). Each carries its point, so a consumer reduces them
/// to one common point before combining them (the controller does).
///
/// # Clock semantics
///
/// `t` is the *planned* time of the tick. A conforming executor keeps a stream clock that
/// advances with its control period and takes each setpoint when the clock reaches its `t`,
/// except while a hold is open: when the clock reaches the end of a segment that carries a
/// [`Guard`] (the object not yet in its CF) or of a CF's last segment that carries a
/// [`Settle`] (the wrench error not yet settled), the executor tracks that last setpoint
/// [`held`](Setpoint::held) and the stream clock stands still, until the condition holds or
/// its `max_wait_s` has passed. Everything after shifts by the hold: setpoint `k` is taken at
/// `t_k` plus the sum of the holds before it. `seq` numbers the stream's setpoints and does not
/// depend on the holds (resuming with `?from=SEQ` gives the same setpoints).
///
/// # JSON
///
/// The JSON form starts with a ROS-style [`Header`] `{stamp, frame_id}`, derived from the
/// setpoint: `stamp` is the planned time `t` and `frame_id` the task frame (`environment`).
/// It is written but not read back (the time is `t`).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
pub struct Setpoint {
    /// Sequence number, 0-based, one per tick.
    pub seq: u64,
    /// Time since the start of the task (s).
    #[serde(rename = "t")]
    pub time: f64,
    /// Index `i` of the path segment `X_i → X_{i+1}` this tick lies on.
    pub segment: usize,
    /// Index of the contact formation whose contact information is used (that of `X_{i+1}`).
    #[serde(rename = "cf")]
    pub cf_index: usize,
    /// `X_d` (eq 17): desired object pose in the environment frame.
    #[serde(with = "crate::se3::pose_serde")]
    pub pose: Pose,
    /// `t_d` (eq 14).
    pub twist: Twist,
    /// `w_d` (eq 21): the wrench the environment should exert on the object.
    pub wrench: Wrench,
    /// `W` and `T` (eqs 25–29).
    pub subspaces: Subspaces,
    /// Present on every setpoint of a segment that makes a contact: at the segment's end a
    /// conforming executor holds the stream clock until the object is in the guard's CF (at
    /// most `max_wait_s`). See [`Guard`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub guard: Option<Guard>,
    /// Present on every setpoint of a CF's last segment: at its end a conforming executor holds
    /// the stream clock until the wrench error in `W` has settled (at most `max_wait_s`). See
    /// [`Settle`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settle: Option<Settle>,
    /// Present on a CF's first setpoints (its first `min(blend_s, D_CF/2)` seconds): the
    /// previous CF's subspaces and wrench and the weight of this setpoint's own, for a
    /// conforming controller to blend the two strategies. See [`Blend`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub blend: Option<Blend>,
}

/// The JSON of a [`Setpoint`], borrowed: its fields in order, after the derived header.
#[derive(Serialize)]
struct SetpointJson<'a> {
    header: Header,
    seq: u64,
    t: f64,
    segment: usize,
    cf: usize,
    pose: PoseJson,
    twist: &'a Twist,
    wrench: &'a Wrench,
    subspaces: &'a Subspaces,
    #[serde(skip_serializing_if = "Option::is_none")]
    guard: Option<&'a Guard>,
    #[serde(skip_serializing_if = "Option::is_none")]
    settle: Option<&'a Settle>,
    #[serde(skip_serializing_if = "Option::is_none")]
    blend: Option<&'a Blend>,
}

impl Serialize for Setpoint {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        SetpointJson {
            header: self.header(),
            seq: self.seq,
            t: self.time,
            segment: self.segment,
            cf: self.cf_index,
            pose: PoseJson::from(&self.pose),
            twist: &self.twist,
            wrench: &self.wrench,
            subspaces: &self.subspaces,
            guard: self.guard.as_ref(),
            settle: self.settle.as_ref(),
            blend: self.blend.as_ref(),
        }
        .serialize(s)
    }
}

impl Setpoint {
    /// The ROS-style header: `stamp` = the planned time `t`, `frame_id` = the task frame the
    /// pose, twist, wrench and subspaces are expressed in.
    pub fn header(&self) -> Header {
        Header::task(self.time)
    }

    /// `dim(W)` of this tick.
    pub fn dim_wrench(&self) -> usize {
        self.subspaces.dim_wrench
    }

    /// The setpoint carried forward to time `t` along its own twist (eq 17,
    /// `X_d(t) = X_i · exp(t_d (t − t_i))`, written here with `t_d` in the task frame:
    /// `X_d(t) = exp(t_d⁰ (t − t_i)) · X_i`, `t_d⁰` being `t_d` reduced to the frame's origin).
    /// Wrench and subspaces are unchanged. For an executor running faster than the stream: the
    /// stream's own twist varies along the smooth profile, so the pose carried forward is
    /// within `|Δt_d| · dt` of the next setpoint's.
    pub fn at(&self, t: f64) -> Self {
        let dt = t - self.time;
        if dt == 0.0 {
            return *self;
        }
        let xi = self
            .twist
            .reduced_to(nalgebra::Point3::origin())
            .to_vector()
            * dt;
        Self {
            time: t,
            pose: crate::se3::exp(&xi) * self.pose,
            ..*self
        }
    }

    /// The same setpoint held still: pose `X_d`, wrench `w_d` and subspaces unchanged, desired
    /// twist `t_d` zero (same frame and reference point). An executor that holds a setpoint
    /// beyond its time (a guarded transition waiting for a contact, a wait for the wrench to
    /// settle) must use this: repeating the setpoint as it is would keep feeding its `t_d`
    /// forward (eq 31) while `X_d` stands still, and drive the object on past the planned pose.
    pub fn held(&self) -> Self {
        Self {
            twist: Twist::zero(self.twist.frame, self.twist.ref_point),
            ..*self
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::se3::Frame;
    use nalgebra::{Point3, Vector3};

    #[test]
    fn a_held_setpoint_keeps_everything_but_the_twist() {
        let r = Point3::new(0.1, 0.2, 0.3);
        let sp = Setpoint {
            seq: 7,
            time: 0.07,
            segment: 2,
            cf_index: 1,
            pose: Pose::translation(0.1, 0.2, 0.3),
            twist: Twist::new(Vector3::x(), Vector3::y(), Frame::Environment, r),
            wrench: Wrench::new(Vector3::z(), Vector3::x(), Frame::Environment, r),
            subspaces: Subspaces::free(Frame::Environment, r),
            guard: None,
            settle: None,
            blend: None,
        };
        let held = sp.held();
        assert_eq!(held.twist.to_vector(), crate::se3::Vector6::zeros());
        assert_eq!(
            (held.twist.frame, held.twist.ref_point),
            (sp.twist.frame, r)
        );
        assert_eq!(
            Setpoint {
                twist: sp.twist,
                ..held
            },
            sp
        );
    }
}
