//! [`ContactError`]: why a principal contact, contact formation or constraint set is rejected.
//!
//! Every variant names the offending feature, kind or side so that a message read from a task
//! file points straight at the problem (`moving feature E3 is an edge, but a face-face contact
//! needs a face`).

use std::fmt;

use crate::model::{FeatureId, ModelError};

use super::kind::PcKind;

/// Which body a feature belongs to: the manipulated (moving) object A or the fixed environment B.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Side {
    /// The manipulated object (first element of a PC kind).
    Moving,
    /// The environment (second element of a PC kind).
    Fixed,
}

impl fmt::Display for Side {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Side::Moving => "moving",
            Side::Fixed => "fixed",
        })
    }
}

/// The name of a feature kind as used in messages: `"face"`, `"edge"` or `"vertex"`.
pub fn feature_kind_name(id: FeatureId) -> &'static str {
    match id {
        FeatureId::Face(_) => "face",
        FeatureId::Edge(_) => "edge",
        FeatureId::Vertex(_) => "vertex",
    }
}

/// Why a principal contact, contact formation or constraint set is rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ContactError {
    /// The kind string is not one of the six principal-contact kinds.
    #[error(
        "{kind:?} is not a principal-contact kind: expected one of face-face, face-edge, \
         edge-face, face-vertex, vertex-face, edge-edge"
    )]
    UnknownKind {
        /// The text given.
        kind: String,
    },
    /// A degenerate principal contact (vertex-vertex, vertex-edge, edge-vertex).
    #[error(
        "{kind} principal contacts are degenerate and out of scope (paper §2.1); only face-face, \
         face-edge, edge-face, face-vertex, vertex-face and edge-edge are supported"
    )]
    DegenerateKind {
        /// `"vertex-vertex"`, `"vertex-edge"` or `"edge-vertex"`.
        kind: &'static str,
    },
    /// A feature string does not name a feature of its model.
    #[error("{side} feature: {source}")]
    UnknownFeature {
        /// The model the feature was looked up in.
        side: Side,
        /// The model's explanation (lists what exists).
        source: ModelError,
    },
    /// A feature is of the wrong kind for the PC kind.
    #[error(
        "{side} feature {feature} is {article} {found}, but a {kind} contact needs {expected_article} {expected}",
        article = article(found), expected_article = article(expected)
    )]
    FeatureMismatch {
        /// The body of the feature.
        side: Side,
        /// The feature given.
        feature: FeatureId,
        /// What it is (`"edge"`).
        found: &'static str,
        /// The PC kind asked for.
        kind: PcKind,
        /// What the kind needs on that side (`"face"`).
        expected: &'static str,
    },
    /// A feature id is out of range for its model (a PC built from ids, checked against models).
    #[error("{side} feature {feature} does not exist in the {side} model")]
    FeatureOutOfRange {
        /// The body of the feature.
        side: Side,
        /// The feature given.
        feature: FeatureId,
    },
    /// Edge-edge constraint evaluated where the two edges are (nearly) parallel: the common
    /// normal, and with it the constraint `(R a + p − b)·(R u × w) = 0`, is undefined there.
    #[error(
        "edge-edge({moving},{fixed}): the edges are parallel (|sin angle| = {sin_angle:.3e}); the \
         edge-edge constraint is only defined for non-parallel edges"
    )]
    ParallelEdges {
        /// The moving edge.
        moving: FeatureId,
        /// The fixed edge.
        fixed: FeatureId,
        /// `|R u × w|` for unit edge directions.
        sin_angle: f64,
    },
    /// The pose has a NaN or infinite coordinate.
    #[error("the pose has a non-finite coordinate")]
    NonFinitePose,
    /// The text is not a principal contact `kind(moving,fixed)`.
    #[error(
        "{input:?} is not a principal contact: expected kind(moving,fixed), e.g. face-face(F3,floor)"
    )]
    Syntax {
        /// The text given.
        input: String,
    },
}

fn article(word: &str) -> &'static str {
    if word.starts_with(['a', 'e', 'i', 'o', 'u']) {
        "an"
    } else {
        "a"
    }
}
