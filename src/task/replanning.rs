//! [`PlanningTask::replanned`]: the task that plans from where an execution really is — the
//! CF recognised from the measurements and the current pose, against the fixed model where it
//! was estimated to be — to the original task's goal (issue 15, replanning online).

use crate::contact::{ContactFormation, ContactScene, PrincipalContactSpec, classify};
use crate::se3::{Pose, PoseJson};

use super::{ModelPair, ModelRef, PlanningTask, ResolveError, TaskError};
use crate::model::PolyhedronData;

/// Where a replan starts.
#[derive(Debug, Clone)]
pub struct ReplanStart {
    /// The recognised CF (of the task's models).
    pub cf: Vec<PrincipalContactSpec>,
    /// The object's pose now, task frame (the nominal fixed model's frame).
    pub pose: Pose,
    /// The pose `E` of the real fixed model in the nominal frame (vertices `q ↦ E·q`); `None`:
    /// the nominal model.
    pub fixed_pose: Option<Pose>,
}

/// Why a task cannot be replanned from a [`ReplanStart`].
#[derive(Debug, thiserror::Error)]
pub enum ReplanError {
    /// The models or the CF cannot be resolved, or the moved fixed model is not a model.
    #[error(transparent)]
    Task(#[from] TaskError),
    /// The pose is not in the CF it is said to be in.
    #[error(
        "the pose is not in the recognised contact formation {cf}: at that pose the object is in {found}"
    )]
    PoseNotInCf {
        /// The CF given (its label).
        cf: String,
        /// What the pose classifies as (label, or why none).
        found: String,
    },
}

impl PlanningTask {
    /// This task, replanned from `from`: its start is the recognised CF at the current pose,
    /// no vias (they were planned from the old start), the same goal; with a corrected fixed
    /// pose the fixed model is moved by it (given inline) and the goal pose, if any, moves
    /// with the model. Everything else (magnitudes, settings, seeds) is kept, so the same
    /// replan gives the same plan. The pose must be in the CF (classified against the moved
    /// model): a [`ReplanError::PoseNotInCf`] otherwise. Returns the new task and the CF's
    /// label.
    pub fn replanned(
        &self,
        from: &ReplanStart,
        lookup: &dyn Fn(&str) -> Option<PolyhedronData>,
    ) -> Result<(PlanningTask, String), ReplanError> {
        let (moving, fixed) = self.resolve_models(lookup).map_err(TaskError::from)?;
        let (fixed_ref, fixed) = match &from.fixed_pose {
            Some(e) => {
                let moved = fixed
                    .transformed(e)
                    .map_err(|source| ResolveError::InvalidModel {
                        role: "fixed",
                        source,
                    })
                    .map_err(TaskError::from)?;
                (ModelRef::Inline(moved.to_data()), moved)
            }
            None => (self.models.fixed.clone(), fixed),
        };
        let scene = ContactScene::new(moving, fixed).map_err(TaskError::from)?;
        let (m, f) = (scene.moving(), scene.fixed());
        let cf = ContactFormation::resolve(from.cf.iter(), m, f)
            .map_err(|source| ResolveError::Contact {
                role: "recognised".into(),
                source,
            })
            .map_err(TaskError::from)?;
        let label = cf.label(m, f);
        let found = classify(&scene, &from.pose).map_err(TaskError::from)?;
        if !found.is_exactly(&cf) {
            let found = if found.penetrates() {
                "a penetrating pose".to_owned()
            } else {
                found.cf.label(m, f)
            };
            return Err(ReplanError::PoseNotInCf { cf: label, found });
        }
        let goal_pose = match (&self.goal_pose, &from.fixed_pose) {
            (Some(g), Some(e)) => {
                Some(PoseJson::from(&(e * g.to_pose().map_err(TaskError::from)?)))
            }
            (g, _) => *g,
        };
        let task = PlanningTask {
            name: format!("{} (replanned from {label})", self.name),
            models: ModelPair {
                moving: self.models.moving.clone(),
                fixed: fixed_ref,
            },
            start: from.cf.clone(),
            start_pose: Some(PoseJson::from(&from.pose)),
            vias: Vec::new(),
            goal_pose,
            ..self.clone()
        };
        Ok((task, label))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::FixedOffset;
    use crate::task::TaskSpec;

    fn paper_task() -> PlanningTask {
        match TaskSpec::from_json(include_str!("../../fixtures/cube_corner.json")).unwrap() {
            TaskSpec::Planning(t) => *t,
            _ => unreachable!("the paper task plans"),
        }
    }

    /// The cube's pose in CF1 (3×face-face) of the corner moved by `e`: the nominal pose
    /// (the cube 0.25 m, origin at its centre, in the corner) carried by the model's move.
    fn in_the_corner(e: &Pose) -> Pose {
        let nominal = Pose::translation(0.125, 0.125, 0.125);
        e * nominal
    }

    #[test]
    fn a_replan_starts_at_the_recognised_cf_and_keeps_the_goal() {
        let t = paper_task();
        let e = FixedOffset::new([0.003, -0.002, 0.001].into(), [0.0, 0.0, 1.0].into())
            .unwrap()
            .pose();
        let from = ReplanStart {
            cf: t.start.clone(),
            pose: in_the_corner(&e),
            fixed_pose: Some(e),
        };
        let (r, label) = t.replanned(&from, &|_| None).unwrap();
        assert_eq!(r.start, t.start);
        assert_eq!(r.goal, t.goal);
        assert!(r.vias.is_empty());
        assert!(label.contains("floor"), "{label}");
        // The fixed model is the corner moved by E, inline.
        let ModelRef::Inline(d) = &r.models.fixed else {
            panic!("the moved corner is inline")
        };
        let (_, corner) = t.resolve_models(&|_| None).unwrap();
        let q = corner.to_data().vertices[1];
        let moved = e * nalgebra::Point3::from(q);
        assert!((nalgebra::Point3::from(d.vertices[1]) - moved).norm() < 1e-12);
        // The replanned task is a valid task of its own.
        TaskSpec::Planning(Box::new(r)).check().unwrap();
    }

    #[test]
    fn a_pose_off_the_recognised_cf_is_refused() {
        let t = paper_task();
        let e = FixedOffset::new([0.010, -0.008, 0.004].into(), [0.0, 0.0, 5.0].into())
            .unwrap()
            .pose();
        // In the nominal corner, but the corner is elsewhere: not 3×face-face with it.
        let from = ReplanStart {
            cf: t.start.clone(),
            pose: in_the_corner(&Pose::identity()),
            fixed_pose: Some(e),
        };
        match t.replanned(&from, &|_| None) {
            Err(ReplanError::PoseNotInCf { cf, found }) => assert_ne!(cf, found),
            other => panic!("expected PoseNotInCf, got {other:?}"),
        }
        // Without the correction the same pose is in the CF.
        let nominal = ReplanStart {
            fixed_pose: None,
            ..from
        };
        t.replanned(&nominal, &|_| None).unwrap();
    }
}
