//! [`PathDocument`]: the one input of the setpoint generator, and [`build_generator`].
//!
//! Whatever form a task is posted in, it becomes a path document — poses, and for each pose
//! the index of its CF, the CF's label and (planned paths) its typed principal contacts — and
//! the document alone (with the task's magnitudes and rate) makes the setpoints. The CLI, the
//! server's workers, its setpoint route after a restart and the executor-facing routes all go
//! this way, so they give the same setpoints. A stored document reads back to the very same
//! `f64`s: serde_json's `float_roundtrip` writes and reads them exactly, and a stored
//! quaternion is never renormalised on the way back ([`PathDocument::from_json`]).

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use serde::{Deserialize, Deserializer, Serialize};

use super::TaskError;
use crate::cancel::CancelToken;
use crate::contact::{EdgeEdgeLines, ElementaryContact, PrincipalContact};
use crate::se3::{Pose, PoseJson};
use crate::task_generator::{CompliantTask, GeneratorConfig, MagnitudeSpec, PathPoint};

/// A compliant path as the generator takes it: the poses with their CF index and elementary
/// contacts, a label per CF, and for a planned path each CF's principal contacts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(from = "StoredDocument")]
pub struct PathDocument {
    /// A label per contact formation, indexed by `PathPoint::cf_index` (an explicit path's
    /// labels as given, possibly empty).
    pub contact_formations: Vec<String>,
    /// Each contact formation as typed principal contacts `{kind, moving, fixed}`, indexed
    /// like `contact_formations` (planned paths; `None` for an explicit path, whose CFs are
    /// only labelled).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub principal_contacts: Option<Vec<Vec<PrincipalContact>>>,
    /// For each contact formation (indexed like `contact_formations`), the lines of its
    /// edge-edge principal contacts (in its PC order), onto which the generator projects the
    /// interpolated poses ([`crate::task_generator`]'s `manifold`). Planned paths; `None` for
    /// an explicit path and for a document stored before it was written (their edge-edge
    /// contacts are not projected).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub edge_edge_lines: Option<Vec<Vec<EdgeEdgeLines>>>,
    /// `X_1..X_n` with their contact formations and elementary contacts.
    pub path: Vec<PathPoint>,
}

impl PathDocument {
    /// The document as JSON text (every `f64` written so that it reads back exactly).
    pub fn to_json(&self) -> Result<String, serde_json::Error> {
        serde_json::to_string(self)
    }

    /// Reads a document written by [`to_json`](Self::to_json): the poses come back bit for
    /// bit (the quaternion is checked for unit norm within
    /// the `PoseJson` tolerance but not
    /// renormalised).
    pub fn from_json(text: &str) -> Result<Self, TaskError> {
        Ok(serde_json::from_str(text)?)
    }

    /// The label of contact formation `cf_index` (or `CF<k>` when none is given).
    pub fn label(&self, cf_index: usize) -> String {
        Self::label_of(&self.contact_formations, cf_index)
    }

    /// Label `cf_index` of `labels` (or `CF<k>` when none is given).
    pub(super) fn label_of(labels: &[String], cf_index: usize) -> String {
        labels
            .get(cf_index)
            .filter(|s| !s.is_empty())
            .cloned()
            .unwrap_or_else(|| format!("CF{}", cf_index + 1))
    }

    /// A label per contact formation (at least one), as [`label`](Self::label) gives them.
    pub fn labels(&self) -> Vec<String> {
        (0..self.contact_formations.len().max(1))
            .map(|i| self.label(i))
            .collect()
    }

    /// Checks that every `cf_index` names a listed contact formation (when any are listed).
    pub fn check_cf_indices(&self) -> Result<(), TaskError> {
        Self::check_cf_indices_of(&self.contact_formations, &self.path)
    }

    pub(super) fn check_cf_indices_of(
        labels: &[String],
        path: &[PathPoint],
    ) -> Result<(), TaskError> {
        let count = labels.len();
        if count == 0 {
            return Ok(());
        }
        match path.iter().enumerate().find(|(_, p)| p.cf_index >= count) {
            Some((pose, p)) => Err(TaskError::UnknownContactFormation {
                pose,
                cf_index: p.cf_index,
                count,
            }),
            None => Ok(()),
        }
    }
}

/// The setpoint generator of a path document with a task's magnitudes and generator settings:
/// the single place every road from a task to its setpoints goes through. `cancel` stops the
/// setup ([`TaskGeneratorError::Cancelled`](crate::task_generator::TaskGeneratorError)).
pub fn build_generator(
    document: &PathDocument,
    magnitudes: &MagnitudeSpec,
    config: &GeneratorConfig,
    cancel: &CancelToken,
) -> Result<CompliantTask, TaskError> {
    document.check_cf_indices()?;
    let norms = magnitudes.resolve()?;
    Ok(CompliantTask::with_formations(
        &document.path,
        document.principal_contacts.as_deref(),
        document.edge_edge_lines.as_deref(),
        &norms,
        config,
        cancel,
    )?)
}

/// The serde form a document is read from (poses read exactly).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StoredDocument {
    contact_formations: Vec<String>,
    #[serde(default)]
    principal_contacts: Option<Vec<Vec<PrincipalContact>>>,
    #[serde(default)]
    edge_edge_lines: Option<Vec<Vec<EdgeEdgeLines>>>,
    path: Vec<StoredPoint>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StoredPoint {
    #[serde(deserialize_with = "exact_pose")]
    pose: Pose,
    cf_index: usize,
    contacts: Vec<ElementaryContact>,
}

impl From<StoredDocument> for PathDocument {
    fn from(d: StoredDocument) -> Self {
        Self {
            contact_formations: d.contact_formations,
            principal_contacts: d.principal_contacts,
            edge_edge_lines: d.edge_edge_lines,
            path: d
                .path
                .into_iter()
                .map(|p| PathPoint {
                    pose: p.pose,
                    cf_index: p.cf_index,
                    contacts: p.contacts,
                })
                .collect(),
        }
    }
}

/// A [`PoseJson`] read without renormalising its quaternion (checked for finiteness and unit
/// norm within the tolerance).
fn exact_pose<'de, D: Deserializer<'de>>(d: D) -> Result<Pose, D::Error> {
    let j = PoseJson::deserialize(d)?;
    // The checks of `to_pose` (finite, unit within tolerance), keeping the exact values.
    j.to_pose().map_err(serde::de::Error::custom)?;
    Ok(exact(&j))
}

fn exact(j: &PoseJson) -> Pose {
    let [x, y, z] = j.position;
    let [qx, qy, qz, qw] = j.orientation;
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::new_unchecked(Quaternion::new(qw, qx, qy, qz)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::{PlanningTask, plan_path};

    /// A planned path written and read back is the same document bit for bit, and so gives
    /// the same setpoints.
    #[test]
    fn a_planned_document_round_trips_exactly() {
        let task: PlanningTask =
            serde_json::from_str(include_str!("../../fixtures/cube_corner.json")).unwrap();
        let planned = plan_path(&task, &|_| None, &CancelToken::default(), &mut |_, _| {}).unwrap();
        let doc = planned.document;
        assert!(doc.principal_contacts.is_some());
        let back = PathDocument::from_json(&doc.to_json().unwrap()).unwrap();
        assert_eq!(back, doc);
        // Bit for bit, not only ==: the quaternions were not renormalised.
        for (a, b) in back.path.iter().zip(&doc.path) {
            let (qa, qb) = (a.pose.rotation.as_ref(), b.pose.rotation.as_ref());
            assert_eq!(qa.coords.map(f64::to_bits), qb.coords.map(f64::to_bits));
        }
        let cancel = CancelToken::default();
        let g = |d: &PathDocument| {
            build_generator(d, &task.magnitudes, &task.generator, &cancel).unwrap()
        };
        let (a, b) = (g(&doc), g(&back));
        assert!(a.setpoints().eq(b.setpoints()));
    }

    /// A document's edge-edge lines read back bit for bit; a document without them (an
    /// explicit path's, or one stored before they were written) reads as `None`.
    #[test]
    fn edge_edge_lines_round_trip_exactly_and_may_be_absent() {
        let third = 1.0f64 / 3.0;
        let line = EdgeEdgeLines {
            moving_point: nalgebra::Vector3::new(third, -0.1, 0.7),
            moving_direction: nalgebra::Vector3::new(1.0, 1.0, 0.0).normalize(),
            fixed_point: nalgebra::Vector3::new(0.5, std::f64::consts::PI, 0.0),
            fixed_direction: nalgebra::Vector3::new(0.0, 3.0, 4.0).normalize(),
        };
        let doc = PathDocument {
            contact_formations: vec!["A".into(), "B".into()],
            principal_contacts: None,
            edge_edge_lines: Some(vec![Vec::new(), vec![line]]),
            path: Vec::new(),
        };
        let text = doc.to_json().unwrap();
        let back = PathDocument::from_json(&text).unwrap();
        let bits = |l: &EdgeEdgeLines| {
            [
                l.moving_point,
                l.moving_direction,
                l.fixed_point,
                l.fixed_direction,
            ]
            .map(|v| v.map(f64::to_bits))
        };
        let lines = back.edge_edge_lines.as_ref().unwrap();
        assert_eq!(bits(&lines[1][0]), bits(&line));
        let old = PathDocument::from_json(r#"{"contact_formations": [], "path": []}"#).unwrap();
        assert_eq!(old.edge_edge_lines, None);
        assert!(!old.to_json().unwrap().contains("edge_edge_lines"));
    }

    #[test]
    fn a_document_with_a_non_unit_quaternion_is_refused() {
        let text = r#"{"contact_formations": [], "path": [{"pose": {"position": [0, 0, 0],
            "orientation": [0, 0, 0, 2]}, "cf_index": 0, "contacts": []}]}"#;
        assert!(matches!(
            PathDocument::from_json(text),
            Err(TaskError::Parse(_))
        ));
    }

    #[test]
    fn a_cancelled_token_stops_the_generator_setup() {
        let task: crate::task::ExplicitPathTask = serde_json::from_str(include_str!(
            "../../fixtures/cube_corner_demonstration.json"
        ))
        .unwrap();
        let doc = task.document().unwrap();
        let cancel = CancelToken::new();
        cancel.cancel();
        let e = build_generator(&doc, &task.magnitudes, &task.generator, &cancel).unwrap_err();
        assert!(e.is_cancelled(), "{e}");
    }
}
