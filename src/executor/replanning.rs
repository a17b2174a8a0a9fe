//! Online replanning in the control loop (issue 15): when to replan ([`ReplanPolicy`],
//! `Triggers`), what to ask for (`replan_request`: the recognised CF, the estimated pose
//! projected onto it, the estimated fixed-model pose), and the [`Replanner`] that answers with
//! the new plan's stream, which the loop switches to without stopping the arm.
//!
//! The three triggers, each at most once per [`ReplanPolicy::min_interval_s`]:
//! - **deviation**: the CF recognised from the measurements is neither the planned one nor
//!   one of its neighbours on the planned path for [`ReplanPolicy::deviation_s`];
//! - **guard timeout**: a guarded transition waited its whole `max_wait_s`;
//! - **wrench limit approached**: the measured force passed
//!   [`ReplanPolicy::wrench_fraction`] of the wrench limit.
//!
//! The new plan's CFs are appended to the run's planned CFs (its setpoints' `cf_index` are
//! shifted by the count before it), so that the run summary covers both and its goal is the
//! new plan's.

use std::sync::mpsc::RecvTimeoutError;
use std::time::Instant;

use super::planned::PlannedCf;
use super::source::{Clock, EventSource, StreamEvent};
use crate::api::{ReplanReason, ReplanRequest};
use crate::contact::{
    Classification, Constraints, ContactFormation, ContactScene, ProjectionOptions, classify,
    project, touching_formation_with,
};
use crate::se3::{Pose, PoseJson};

/// When the executor replans. Only a loop given a [`Replanner`] replans.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReplanPolicy {
    /// Replanning on (`--no-replan` turns it off). Default on.
    pub enabled: bool,
    /// How long (s, simulated) the recognised CF may be off the plan before a replan.
    /// Default 0.5.
    pub deviation_s: f64,
    /// The fraction of the wrench limit at which a replan is asked for. Default 0.8.
    pub wrench_fraction: f64,
    /// Most replans per run. Default 4.
    pub max_replans: usize,
    /// Least time (s, simulated) between two replans (and from the start to the first).
    /// Default 2.
    pub min_interval_s: f64,
    /// Outside real time, the new plan is switched to this long (s, simulated) after the
    /// request — the loop waits for the planner at that tick when it is slower — so that a
    /// run is reproducible with the same seed whatever the planner's wall-clock time. In real
    /// time the loop switches as soon as the answer is there. Default 0.5.
    pub latency_s: f64,
}

impl Default for ReplanPolicy {
    fn default() -> Self {
        Self {
            enabled: true,
            deviation_s: 0.5,
            wrench_fraction: 0.8,
            max_replans: 4,
            min_interval_s: 2.0,
            latency_s: 0.5,
        }
    }
}

/// A new plan: its task, its planned CFs and its setpoint stream (from its first setpoint).
pub struct NewPlan {
    /// The new task's id.
    pub task_id: String,
    /// Its planned CFs, in path order.
    pub planned: Vec<PlannedCf>,
    /// Its setpoints.
    pub source: Box<dyn EventSource + Send>,
}

impl std::fmt::Debug for NewPlan {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("NewPlan")
            .field("task_id", &self.task_id)
            .field("planned", &self.planned.len())
            .finish_non_exhaustive()
    }
}

/// Answers a replan request with a new plan (the server: `POST /v1/executions/{id}/replan`,
/// then the new task's stream; a test: the pipeline in process). The loop calls it on a
/// thread of its own, so that the control loop keeps ticking while the plan is made.
pub trait Replanner: Send {
    /// The plan from `request`'s CF and pose to the task's goal; the error says why there is
    /// none (the run goes on with the plan it has).
    fn replan(&mut self, request: &ReplanRequest) -> Result<NewPlan, String>;
}

/// How many refused replans a run tolerates per allowed replan (then it stops asking).
pub const REFUSALS_PER_REPLAN: usize = 5;

/// The deviation, guard and wrench triggers. See the [module docs](self).
#[derive(Debug, Default)]
pub(crate) struct Triggers {
    off_plan_since: Option<f64>,
    last: Option<f64>,
    count: usize,
    refusals: usize,
    guard_timeouts_seen: u64,
}

/// What the loop knows at the end of a tick, for [`Triggers::check`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct TickState<'a> {
    /// Simulated time (s).
    pub t: f64,
    /// The CF recognised from the measurements.
    pub recognised: Option<&'a ContactFormation>,
    /// The run's planned CFs (every plan's).
    pub planned: &'a [PlannedCf],
    /// The first planned CF of the plan being followed.
    pub plan_start: usize,
    /// The planned CF of the setpoint in use.
    pub current_cf: usize,
    /// |f| measured (N).
    pub force: f64,
    /// The wrench limit (N).
    pub limit: f64,
    /// Guard timeouts so far.
    pub guard_timeouts: u64,
}

impl Triggers {
    /// Whether to replan now, and why.
    pub(crate) fn check(
        &mut self,
        policy: &ReplanPolicy,
        s: TickState<'_>,
    ) -> Option<ReplanReason> {
        let reason = self.reason(policy, &s)?;
        let allowed = policy.enabled
            && self.count < policy.max_replans
            && self.refusals < REFUSALS_PER_REPLAN * policy.max_replans.max(1)
            && s.t - self.last.unwrap_or(0.0) >= policy.min_interval_s;
        allowed.then(|| {
            self.count += 1;
            self.last = Some(s.t);
            self.off_plan_since = None;
            reason
        })
    }

    /// The replan asked for last was not made (refused, or nothing to plan from): it does
    /// not count against [`ReplanPolicy::max_replans`], but against the refusals allowed
    /// ([`REFUSALS_PER_REPLAN`] per replan).
    pub(crate) fn refused(&mut self) {
        self.count = self.count.saturating_sub(1);
        self.refusals += 1;
    }

    fn reason(&mut self, policy: &ReplanPolicy, s: &TickState<'_>) -> Option<ReplanReason> {
        if s.guard_timeouts > self.guard_timeouts_seen {
            self.guard_timeouts_seen = s.guard_timeouts;
            return Some(ReplanReason::GuardTimeout);
        }
        if s.force >= policy.wrench_fraction * s.limit {
            return Some(ReplanReason::WrenchLimit);
        }
        // The planned CF in use and its neighbours on the plan being followed (no allocation:
        // this runs every tick).
        let Some(r) = s.recognised else {
            self.off_plan_since = None;
            return None;
        };
        let (mut untyped, mut on_plan) = (false, false);
        let near = [
            s.current_cf.checked_sub(1),
            Some(s.current_cf),
            Some(s.current_cf + 1),
        ];
        for i in near.into_iter().flatten().filter(|&i| i >= s.plan_start) {
            match s.planned.get(i).map(|p| p.formation.as_ref()) {
                Some(Some(f)) => on_plan |= f == r,
                Some(None) => untyped = true,
                None => {}
            }
        }
        // Without typed planned CFs there is nothing to compare with.
        if untyped || on_plan {
            self.off_plan_since = None;
            return None;
        }
        let since = *self.off_plan_since.get_or_insert(s.t);
        (s.t - since >= policy.deviation_s).then_some(ReplanReason::Deviation)
    }
}

/// Why no replan request could be made from where the run is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum NoRequest {
    /// The recognised CF is free space: there is nothing to plan from.
    FreeSpace,
    /// The pose cannot be brought onto the recognised CF (its features are not in the
    /// models, or the projection does not converge).
    NotOnCf,
    /// On the recognised CF the object penetrates the fixed model as believed: the model
    /// (nominal, or the estimate so far) does not fit where the run is.
    Penetrating,
}

/// How many times [`replan_request`] widens the CF it projects onto by the contacts the
/// projected pose penetrates.
pub const STEP_OUT_ROUNDS: usize = 3;

/// The request for a replan at `t` for `reason`: the recognised CF `cf`, the estimated object
/// pose `pose` projected onto it (against the fixed model at `fixed_pose`, the estimated one,
/// or the nominal), typed by feature ids. The projected pose is classified against the same
/// model, as the server will: when it touches as another CF (a contact the recogniser has not
/// seen yet, say), the request plans from the CF found.
///
/// When the projected pose penetrates the believed model (the model is off where the run is:
/// the estimate fixes only some directions yet, or a CF was misrecognised), the pose is
/// **stepped out**: the pairs closer than the penetration depth (the contacts it penetrates,
/// found by [`touching_formation_with`] at that tolerance) are added to the CF, and the pose is
/// projected onto the wider CF, which brings each penetrating feature back onto the surface
/// it sank into; at most [`STEP_OUT_ROUNDS`] times. Only a start that still penetrates then
/// has no request ([`NoRequest::Penetrating`]) — the server would refuse it. Returns the
/// request and the CF it plans from.
pub(crate) fn replan_request(
    scene: &ContactScene,
    cf: &ContactFormation,
    pose: &Pose,
    fixed_pose: Option<&Pose>,
    reason: ReplanReason,
    t: f64,
) -> Result<(ReplanRequest, ContactFormation), NoRequest> {
    if cf.is_free() {
        return Err(NoRequest::FreeSpace);
    }
    let moved;
    let believed = match fixed_pose {
        Some(e) => {
            let fixed = scene
                .fixed()
                .transformed(e)
                .map_err(|_| NoRequest::NotOnCf)?;
            moved =
                ContactScene::new(scene.moving().clone(), fixed).map_err(|_| NoRequest::NotOnCf)?;
            &moved
        }
        None => scene,
    };
    let (on, found) = clear_start(believed, cf, pose)?;
    let cf = if found.is_exactly(cf) { cf } else { &found.cf };
    if cf.is_free() {
        return Err(NoRequest::FreeSpace);
    }
    let request = ReplanRequest {
        cf: cf.iter().map(|pc| pc.to_spec()).collect(),
        pose: PoseJson::from(&on),
        fixed_pose: fixed_pose.map(PoseJson::from),
        reason: Some(reason),
        t: Some(t),
    };
    Ok((request, cf.clone()))
}

/// `pose` projected onto `cf` in `scene`, stepped out of what it penetrates (see
/// [`replan_request`]), and its classification there.
fn clear_start(
    scene: &ContactScene,
    cf: &ContactFormation,
    pose: &Pose,
) -> Result<(Pose, Classification), NoRequest> {
    let onto = |cf: &ContactFormation, from: &Pose| -> Option<(Pose, Classification)> {
        let constraints = Constraints::new(cf, scene.moving(), scene.fixed()).ok()?;
        let on = project(&constraints, from, &ProjectionOptions::default()).ok()?;
        let found = classify(scene, &on.pose).ok()?;
        Some((on.pose, found))
    };
    let (mut at, mut found) = onto(cf, pose).ok_or(NoRequest::NotOnCf)?;
    let mut wide = cf.clone();
    for _ in 0..STEP_OUT_ROUNDS {
        if !found.penetrates() {
            return Ok((at, found));
        }
        // The contacts it penetrates: the pairs within the depth (and a margin).
        let tol = found.penetration.depth + 2.0 * scene.distance_tolerance();
        let Ok((within, _)) = touching_formation_with(scene, &at, tol, scene.angle_tolerance())
        else {
            break;
        };
        // The PCs found, with the CF's own that they do not already cover; else the PCs
        // found alone (a PC of the CF may have become part of a larger one).
        let mut union = within.clone();
        for pc in wide.iter() {
            if !union.contains(pc) {
                union = union.with(*pc);
            }
        }
        let Some((next_at, next_found)) = [union, within]
            .into_iter()
            .filter(|c| c != &wide && !c.is_free())
            .find_map(|c| onto(&c, &at).map(|r| (c, r)))
            .map(|(c, r)| {
                wide = c;
                r
            })
        else {
            break;
        };
        tracing::debug!(
            depth = found.penetration.depth,
            after = next_found.penetration.depth,
            cf = %wide.label(scene.moving(), scene.fixed()),
            "the replan start stepped out of the believed model"
        );
        (at, found) = (next_at, next_found);
    }
    if found.penetrates() {
        Err(NoRequest::Penetrating)
    } else {
        Ok((at, found))
    }
}

/// A new plan's stream with its setpoints' `cf_index` shifted by `offset` (the planned CFs
/// of the plans before it).
pub(crate) struct ShiftedSource {
    /// The new plan's stream.
    pub inner: Box<dyn EventSource + Send>,
    /// Added to every setpoint's `cf_index`.
    pub offset: usize,
}

impl EventSource for ShiftedSource {
    fn next_event(
        &mut self,
        until: Instant,
        clock: &dyn Clock,
    ) -> Result<StreamEvent, RecvTimeoutError> {
        let mut e = self.inner.next_event(until, clock)?;
        if let StreamEvent::Setpoint(sp) = &mut e {
            sp.cf_index += self.offset;
        }
        Ok(e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::{PcKind, PrincipalContact};
    use crate::model::FeatureId;

    fn cf(faces: &[usize]) -> ContactFormation {
        ContactFormation::new(faces.iter().map(|&f| {
            PrincipalContact::new(PcKind::FaceFace, FeatureId::Face(f), FeatureId::Face(f)).unwrap()
        }))
    }

    fn planned(f: ContactFormation) -> PlannedCf {
        PlannedCf {
            label: format!("{f:?}"),
            dim_wrench: 3,
            dim_twist: 3,
            pc_count: f.len(),
            formation: Some(f),
        }
    }

    fn state<'a>(t: f64, r: &'a ContactFormation, p: &'a [PlannedCf], cur: usize) -> TickState<'a> {
        TickState {
            t,
            recognised: Some(r),
            planned: p,
            plan_start: 0,
            current_cf: cur,
            force: 10.0,
            limit: 500.0,
            guard_timeouts: 0,
        }
    }

    #[test]
    fn a_deviation_replans_only_after_its_threshold_and_not_next_to_the_plan() {
        let p = vec![
            planned(cf(&[0, 1, 2])),
            planned(cf(&[0, 1])),
            planned(cf(&[1])),
        ];
        let policy = ReplanPolicy::default();
        let mut tr = Triggers::default();
        // The next planned CF is not a deviation.
        for k in 0..300 {
            assert_eq!(
                tr.check(
                    &policy,
                    state(
                        3.0 + k as f64 * 0.01,
                        &p[1].formation.clone().unwrap(),
                        &p,
                        0
                    )
                ),
                None
            );
        }
        let off = cf(&[3]);
        let mut fired = None;
        for k in 0..100 {
            let t = 10.0 + k as f64 * 0.01;
            if let Some(r) = tr.check(&policy, state(t, &off, &p, 0)) {
                fired = Some((t, r));
                break;
            }
        }
        let (t, r) = fired.expect("a replan");
        assert_eq!(r, ReplanReason::Deviation);
        assert!((t - 10.0 - policy.deviation_s).abs() < 0.011, "{t}");
        // Not again within the interval.
        assert_eq!(tr.check(&policy, state(t + 1.0, &off, &p, 0)), None);
        // Off: never.
        let off_policy = ReplanPolicy {
            enabled: false,
            ..policy
        };
        let mut tr = Triggers::default();
        for k in 0..300 {
            assert_eq!(
                tr.check(&off_policy, state(10.0 + k as f64 * 0.01, &off, &p, 0)),
                None
            );
        }
    }

    #[test]
    fn the_wrench_and_guard_triggers_fire_at_once() {
        let p = vec![planned(cf(&[0]))];
        let policy = ReplanPolicy::default();
        let mut tr = Triggers::default();
        let r = p[0].formation.clone().unwrap();
        let s = TickState {
            force: 0.85 * 500.0,
            ..state(5.0, &r, &p, 0)
        };
        assert_eq!(tr.check(&policy, s), Some(ReplanReason::WrenchLimit));
        let s = TickState {
            guard_timeouts: 1,
            ..state(8.0, &r, &p, 0)
        };
        assert_eq!(tr.check(&policy, s), Some(ReplanReason::GuardTimeout));
        // The same timeout is not counted twice.
        let s = TickState {
            guard_timeouts: 1,
            ..state(11.0, &r, &p, 0)
        };
        assert_eq!(tr.check(&policy, s), None);
    }

    /// The cube in the corner (floor z = 0, wall_x x = 0, wall_y y = 0; the cube's frame at
    /// its centre).
    fn corner_scene() -> ContactScene {
        let model = |name: &str| {
            crate::model::Polyhedron::load(format!(
                "{}/fixtures/models/{name}.json",
                env!("CARGO_MANIFEST_DIR")
            ))
            .unwrap()
        };
        ContactScene::new(model("cube_0.25"), model("corner")).unwrap()
    }

    #[test]
    fn a_replan_start_that_penetrates_the_believed_model_is_stepped_out() {
        let scene = corner_scene();
        let h = 0.125;
        let on_floor =
            ContactFormation::parse("{face-face(bottom,floor)}", scene.moving(), scene.fixed())
                .unwrap();
        // On the floor, 5 mm into wall_x: the CF recognised misses the wall contact.
        let pose = Pose::translation(h - 0.005, 0.3, h);
        assert!(scene.penetrates(&pose));
        let (request, from) =
            replan_request(&scene, &on_floor, &pose, None, ReplanReason::Deviation, 1.0)
                .expect("stepped out, not refused");
        let wall = ContactFormation::parse(
            "{face-face(bottom,floor), face-face(side_nx,wall_x)}",
            scene.moving(),
            scene.fixed(),
        )
        .unwrap();
        assert_eq!(from, wall, "{}", from.label(scene.moving(), scene.fixed()));
        let start = request.pose.to_pose().unwrap();
        assert!(!scene.penetrates(&start));
        let p = start.translation.vector;
        assert!((p.x - h).abs() < 1e-6 && (p.z - h).abs() < 1e-6, "{p:?}");
        assert!((p.y - 0.3).abs() < 1e-3, "{p:?}");
        // Clear of the walls, the start is the projection onto the CF, as before.
        let clear = Pose::translation(0.3, 0.3, h + 0.002);
        let (request, from) = replan_request(
            &scene,
            &on_floor,
            &clear,
            None,
            ReplanReason::Deviation,
            1.0,
        )
        .unwrap();
        assert_eq!(from, on_floor);
        let p = request.pose.to_pose().unwrap().translation.vector;
        assert!((p.z - h).abs() < 1e-6 && (p.x - 0.3).abs() < 1e-6, "{p:?}");
        // Free space has nothing to plan from.
        assert_eq!(
            replan_request(
                &scene,
                &ContactFormation::free(),
                &clear,
                None,
                ReplanReason::Deviation,
                1.0
            )
            .map(|_| ()),
            Err(NoRequest::FreeSpace)
        );
    }
}
