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
