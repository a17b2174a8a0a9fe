//! [`PlannedCf`]: a planned contact formation as the executor knows it, and how a recognised CF
//! is matched against it.

use crate::api::CfSummary;
use crate::contact::{ContactFormation, ContactScene};

/// A planned CF as the executor knows it (from the task's summary).
#[derive(Debug, Clone)]
pub struct PlannedCf {
    /// The label the task gives it.
    pub label: String,
    /// `dim W`.
    pub dim_wrench: usize,
    /// `dim T`.
    pub dim_twist: usize,
    /// The CF itself when the label parses against the models (planned tasks); explicit-path
    /// tasks with free-text labels are matched by their number of PCs (` + `-separated parts).
    pub formation: Option<ContactFormation>,
    /// The number of PCs.
    pub pc_count: usize,
}

impl PlannedCf {
    /// From a label, resolving it against the scene if it is in the `{kind(a,b), …}` form.
    pub fn new(label: &str, dim_wrench: usize, dim_twist: usize, scene: &ContactScene) -> Self {
        let formation = ContactFormation::parse(label, scene.moving(), scene.fixed()).ok();
        let pc_count = match &formation {
            Some(f) => f.len(),
            None if label.trim().is_empty() || label.starts_with("CF") => 0,
            None => label.split(" + ").count(),
        };
        Self {
            label: label.to_owned(),
            dim_wrench,
            dim_twist,
            formation,
            pc_count,
        }
    }

    /// Whether `achieved` is this CF.
    pub fn matches(&self, achieved: &ContactFormation) -> bool {
        match &self.formation {
            Some(f) => f == achieved,
            None => self.pc_count == achieved.len(),
        }
    }
}

impl PlannedCf {
    /// The planned CF of a task summary's entry: the CF itself when the summary carries its
    /// typed principal contacts (planning tasks), else — an explicit path's CFs are only
    /// labelled — the CF matched by its label against the scene, or by its number of PCs.
    pub fn from_summary(cf: &CfSummary, scene: &ContactScene) -> Self {
        let (dim_wrench, dim_twist) = (cf.dim_wrench as usize, cf.dim_twist as usize);
        match cf.formation() {
            Some(formation) => Self {
                label: cf.label.clone(),
                dim_wrench,
                dim_twist,
                pc_count: formation.len(),
                formation: Some(formation),
            },
            None => Self::new(&cf.label, dim_wrench, dim_twist, scene),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::{PcKind, PrincipalContact};
    use crate::model::{FeatureId, Polyhedron};

    fn scene() -> ContactScene {
        let model = |name: &str| {
            let text = crate::task::BUILTIN_MODELS
                .iter()
                .find(|(n, _)| *n == name)
                .unwrap()
                .1;
            Polyhedron::new(serde_json::from_str(text).unwrap()).unwrap()
        };
        ContactScene::new(model("cube_0.25"), model("corner")).unwrap()
    }

    fn summary(label: &str, pcs: Option<Vec<PrincipalContact>>) -> CfSummary {
        CfSummary {
            cf_index: 0,
            label: label.to_owned(),
            principal_contacts: Vec::new(),
            pcs,
            dim_wrench: 3,
            dim_twist: 3,
            segment_count: 1,
            start_time: 0.0,
            duration: 1.0,
            rest_s: 0.0,
            expected_settle_s: None,
            settle_max_wait_s: None,
            guard: None,
        }
    }

    /// A summary's typed principal contacts are the planned CF, whatever its label says.
    #[test]
    fn a_typed_cf_is_taken_as_it_is_not_parsed_from_its_label() {
        let scene = scene();
        let pc = PrincipalContact::new(PcKind::FaceFace, FeatureId::Face(0), FeatureId::Face(0))
            .unwrap();
        let planned = PlannedCf::from_summary(&summary("not a label", Some(vec![pc])), &scene);
        let cf = ContactFormation::new([pc]);
        assert_eq!(planned.formation.as_ref(), Some(&cf));
        assert_eq!(planned.pc_count, 1);
        assert!(planned.matches(&cf));
        // Free space is a typed CF too (no PCs), not an unknown one.
        let free = PlannedCf::from_summary(&summary("{}", Some(Vec::new())), &scene);
        assert_eq!(free.formation, Some(ContactFormation::free()));
    }

    /// An explicit path's CFs carry only labels: they are matched by their number of PCs.
    #[test]
    fn an_untyped_cf_falls_back_to_its_label() {
        let planned = PlannedCf::from_summary(
            &summary("face-face with floor + face-face with wall_x", None),
            &scene(),
        );
        assert_eq!(planned.formation, None);
        assert_eq!(planned.pc_count, 2);
    }
}
