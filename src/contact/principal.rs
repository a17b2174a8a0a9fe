//! Principal contacts (PCs): which feature of the manipulated object touches which feature of
//! the environment (paper §2.1, Fig. 1).
//!
//! A PC pairs a *feature* (face, edge or vertex) of the moving object A with a feature of the
//! fixed environment B. Its [`PcKind`] is written moving-first: `edge-face` means an edge of A
//! lies on a face of B, `face-edge` a face of A lies on an edge of B. Of the nine pairings six
//! are non-degenerate and supported:
//!
//! | kind | equations ([`PcKind::equations`]) |
//! |---|---|
//! | face-face | 3 |
//! | face-edge, edge-face | 2 |
//! | face-vertex, vertex-face, edge-edge | 1 |
//!
//! The three degenerate ones (vertex-vertex, vertex-edge, edge-vertex) are rejected with
//! [`ContactError::DegenerateKind`].
//!
//! ## Forms
//!
//! * JSON: `{"kind": "face-face", "moving": "F3", "fixed": "F0"}`. [`PrincipalContact`]
//!   deserialises only feature ids and checks that they match the kind; to accept face names
//!   (`"fixed": "floor"`) read a [`PrincipalContactSpec`] and [`PrincipalContact::resolve`] it
//!   against the two models.
//! * Text: [`Display`](std::fmt::Display) gives `face-face(F3,F0)`; [`PrincipalContact::label`]
//!   uses face names (`face-face(F3,floor)`); [`PrincipalContactSpec`] parses either back
//!   (`str::parse`, spaces allowed).
//! * Order: PCs sort by kind (in the order of [`PcKind::ALL`]), then moving, then fixed
//!   feature, which makes the canonical order of a
//!   [`ContactFormation`](super::ContactFormation).

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::model::{FeatureId, Polyhedron};

use super::error::{ContactError, Side, feature_kind_name};

pub use super::kind::PcKind;

impl PcKind {
    /// The kind of a contact between a feature of these two kinds, or the typed reason why
    /// there is none (a degenerate pairing).
    pub fn of_features(moving: FeatureId, fixed: FeatureId) -> Result<PcKind, ContactError> {
        use FeatureId::{Edge as E, Face as F, Vertex as V};
        Ok(match (moving, fixed) {
            (F(_), F(_)) => PcKind::FaceFace,
            (F(_), E(_)) => PcKind::FaceEdge,
            (E(_), F(_)) => PcKind::EdgeFace,
            (F(_), V(_)) => PcKind::FaceVertex,
            (V(_), F(_)) => PcKind::VertexFace,
            (E(_), E(_)) => PcKind::EdgeEdge,
            (V(_), V(_)) => {
                return Err(ContactError::DegenerateKind {
                    kind: "vertex-vertex",
                });
            }
            (V(_), E(_)) => {
                return Err(ContactError::DegenerateKind {
                    kind: "vertex-edge",
                });
            }
            (E(_), V(_)) => {
                return Err(ContactError::DegenerateKind {
                    kind: "edge-vertex",
                });
            }
        })
    }

    /// Checks that `feature` on `side` has the dimension this kind needs there.
    fn check(self, side: Side, feature: FeatureId) -> Result<(), ContactError> {
        let (a, b) = self.dimensions();
        let need = if side == Side::Moving { a } else { b };
        if feature.dimension() == need {
            return Ok(());
        }
        Err(ContactError::FeatureMismatch {
            side,
            feature,
            found: feature_kind_name(feature),
            kind: self,
            expected: ["vertex", "edge", "face"][need],
        })
    }
}

impl FromStr for PcKind {
    type Err = ContactError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        if let Some(k) = PcKind::ALL.iter().find(|k| k.as_str() == s) {
            return Ok(*k);
        }
        match s {
            "vertex-vertex" => Err(ContactError::DegenerateKind {
                kind: "vertex-vertex",
            }),
            "vertex-edge" => Err(ContactError::DegenerateKind {
                kind: "vertex-edge",
            }),
            "edge-vertex" => Err(ContactError::DegenerateKind {
                kind: "edge-vertex",
            }),
            _ => Err(ContactError::UnknownKind {
                kind: s.to_string(),
            }),
        }
    }
}

impl Serialize for PcKind {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

impl<'de> Deserialize<'de> for PcKind {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

/// A principal contact as written by a user: kind and two feature strings, each a feature id
/// (`"F3"`, `"E7"`, `"V0"`) or a face name of its model (`"floor"`). Not yet checked; turn it
/// into a [`PrincipalContact`] with [`PrincipalContact::resolve`].
///
/// Parses from `kind(moving,fixed)` text, e.g. `"edge-face(E2, floor)"`.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PrincipalContactSpec {
    /// `"face-face"`, `"edge-face"`, ….
    pub kind: String,
    /// The feature of the moving object.
    pub moving: String,
    /// The feature of the environment.
    pub fixed: String,
}

impl FromStr for PrincipalContactSpec {
    type Err = ContactError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let err = || ContactError::Syntax {
            input: s.to_string(),
        };
        let t = s.trim();
        let open = t.find('(').ok_or_else(err)?;
        let inner = t[open + 1..].strip_suffix(')').ok_or_else(err)?;
        let (a, b) = inner.split_once(',').ok_or_else(err)?;
        let (kind, a, b) = (t[..open].trim(), a.trim(), b.trim());
        if kind.is_empty() || a.is_empty() || b.is_empty() || b.contains([',', '(', ')']) {
            return Err(err());
        }
        Ok(PrincipalContactSpec {
            kind: kind.to_string(),
            moving: a.to_string(),
            fixed: b.to_string(),
        })
    }
}

/// A checked principal contact: a kind and one feature of each body whose dimensions match it.
///
/// Construct with [`PrincipalContact::new`] (ids), [`PrincipalContact::from_features`] (kind
/// inferred) or [`PrincipalContact::resolve`] (names, checked against the models). The fields
/// are private so a value always satisfies the kind/feature match; that it also exists in a
/// particular model is checked where models are at hand
/// ([`PrincipalContact::check_against`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(try_from = "RawPc")]
pub struct PrincipalContact {
    kind: PcKind,
    moving: FeatureId,
    fixed: FeatureId,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPc {
    kind: PcKind,
    moving: FeatureId,
    fixed: FeatureId,
}

impl TryFrom<RawPc> for PrincipalContact {
    type Error = ContactError;
    fn try_from(r: RawPc) -> Result<Self, Self::Error> {
        PrincipalContact::new(r.kind, r.moving, r.fixed)
    }
}

impl PrincipalContact {
    /// A PC of `kind` between `moving` (feature of the manipulated object) and `fixed`
    /// (feature of the environment); a feature of the wrong kind is a
    /// [`ContactError::FeatureMismatch`].
    pub fn new(kind: PcKind, moving: FeatureId, fixed: FeatureId) -> Result<Self, ContactError> {
        kind.check(Side::Moving, moving)?;
        kind.check(Side::Fixed, fixed)?;
        Ok(PrincipalContact {
            kind,
            moving,
            fixed,
        })
    }

    /// The PC between two features, its kind inferred; degenerate pairings are rejected.
    pub fn from_features(moving: FeatureId, fixed: FeatureId) -> Result<Self, ContactError> {
        Ok(PrincipalContact {
            kind: PcKind::of_features(moving, fixed)?,
            moving,
            fixed,
        })
    }

    /// Resolves a user's spec against the moving and fixed models: parses the kind, looks up
    /// each feature (id or face name) in its own model and checks the features match the kind.
    pub fn resolve(
        spec: &PrincipalContactSpec,
        moving: &Polyhedron,
        fixed: &Polyhedron,
    ) -> Result<Self, ContactError> {
        let kind: PcKind = spec.kind.trim().parse()?;
        let lookup = |model: &Polyhedron, name: &str, side: Side| {
            model
                .feature(name.trim())
                .map_err(|source| ContactError::UnknownFeature { side, source })
        };
        let m = lookup(moving, &spec.moving, Side::Moving)?;
        let f = lookup(fixed, &spec.fixed, Side::Fixed)?;
        PrincipalContact::new(kind, m, f)
    }

    /// Checks that both features exist in the given models.
    pub fn check_against(
        &self,
        moving: &Polyhedron,
        fixed: &Polyhedron,
    ) -> Result<(), ContactError> {
        if !moving.contains(self.moving) {
            return Err(ContactError::FeatureOutOfRange {
                side: Side::Moving,
                feature: self.moving,
            });
        }
        if !fixed.contains(self.fixed) {
            return Err(ContactError::FeatureOutOfRange {
                side: Side::Fixed,
                feature: self.fixed,
            });
        }
        Ok(())
    }

    /// The kind.
    pub fn kind(&self) -> PcKind {
        self.kind
    }

    /// The feature of the manipulated object.
    pub fn moving(&self) -> FeatureId {
        self.moving
    }

    /// The feature of the environment.
    pub fn fixed(&self) -> FeatureId {
        self.fixed
    }

    /// The number of scalar equality constraints ([`PcKind::equations`]).
    pub fn equations(&self) -> usize {
        self.kind.equations()
    }

    /// The text form with face names where the models have them: `face-face(F3,floor)`.
    pub fn label(&self, moving: &Polyhedron, fixed: &Polyhedron) -> String {
        format!(
            "{}({},{})",
            self.kind,
            moving.feature_label(self.moving),
            fixed.feature_label(self.fixed)
        )
    }

    /// The spec that resolves back to this PC (feature ids, no names).
    pub fn to_spec(&self) -> PrincipalContactSpec {
        PrincipalContactSpec {
            kind: self.kind.to_string(),
            moving: self.moving.to_string(),
            fixed: self.fixed.to_string(),
        }
    }
}

impl fmt::Display for PrincipalContact {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}({},{})", self.kind, self.moving, self.fixed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::test_models::{corner, cube};

    #[test]
    fn kinds_round_trip_and_count_equations() {
        for k in PcKind::ALL {
            assert_eq!(k.as_str().parse::<PcKind>().unwrap(), k);
            let json = serde_json::to_string(&k).unwrap();
            assert_eq!(json, format!("\"{}\"", k.as_str()));
        }
        let eqs: Vec<usize> = PcKind::ALL.iter().map(|k| k.equations()).collect();
        assert_eq!(eqs, vec![3, 2, 2, 1, 1, 1]);
    }

    #[test]
    fn degenerate_and_unknown_kinds_are_rejected() {
        for d in ["vertex-vertex", "vertex-edge", "edge-vertex"] {
            let e = d.parse::<PcKind>().unwrap_err();
            assert!(matches!(e, ContactError::DegenerateKind { .. }), "{e}");
            assert!(e.to_string().contains("out of scope"), "{e}");
        }
        assert!(matches!(
            "face-fac".parse::<PcKind>(),
            Err(ContactError::UnknownKind { .. })
        ));
        let e = PrincipalContact::from_features(FeatureId::Vertex(0), FeatureId::Edge(1));
        assert!(matches!(
            e,
            Err(ContactError::DegenerateKind {
                kind: "vertex-edge"
            })
        ));
    }

    #[test]
    fn json_form_and_names() {
        let (a, b) = (cube(), corner());
        let pc: PrincipalContact =
            serde_json::from_str(r#"{"kind": "face-face", "moving": "F3", "fixed": "F0"}"#)
                .unwrap();
        assert_eq!(pc.to_string(), "face-face(F3,F0)");
        assert_eq!(pc.label(&a, &b), "face-face(side_px,floor)");
        assert_eq!(
            serde_json::to_string(&pc).unwrap(),
            r#"{"kind":"face-face","moving":"F3","fixed":"F0"}"#
        );
        let spec: PrincipalContactSpec =
            serde_json::from_str(r#"{"kind": "edge-face", "moving": "E3", "fixed": "floor"}"#)
                .unwrap();
        let pc = PrincipalContact::resolve(&spec, &a, &b).unwrap();
        assert_eq!(pc.fixed(), FeatureId::Face(0));
        assert_eq!(pc.moving(), FeatureId::Edge(3));
        let parsed: PrincipalContactSpec = " face-face( bottom , wall_x ) ".parse().unwrap();
        let pc = PrincipalContact::resolve(&parsed, &a, &b).unwrap();
        assert_eq!(pc.to_string(), "face-face(F0,F1)");
        // Names are not accepted by plain deserialisation (no models there).
        assert!(
            serde_json::from_str::<PrincipalContact>(
                r#"{"kind": "face-face", "moving": "F3", "fixed": "floor"}"#
            )
            .is_err()
        );
    }

    #[test]
    fn mismatched_and_unknown_features_give_clear_errors() {
        let (a, b) = (cube(), corner());
        let resolve = |kind: &str, moving: &str, fixed: &str| {
            let spec = PrincipalContactSpec {
                kind: kind.into(),
                moving: moving.into(),
                fixed: fixed.into(),
            };
            PrincipalContact::resolve(&spec, &a, &b).unwrap_err()
        };
        let e = resolve("face-face", "E3", "floor");
        assert_eq!(
            e.to_string(),
            "moving feature E3 is an edge, but a face-face contact needs a face"
        );
        let e = resolve("vertex-face", "V1", "E0");
        assert_eq!(
            e.to_string(),
            "fixed feature E0 is an edge, but a vertex-face contact needs a face"
        );
        let e = resolve("vertex-face", "V99", "floor");
        assert!(
            matches!(
                e,
                ContactError::UnknownFeature {
                    side: Side::Moving,
                    ..
                }
            ),
            "{e}"
        );
        let e = resolve("vertex-face", "V1", "ceiling");
        assert!(e.to_string().starts_with("fixed feature"), "{e}");
        assert!(e.to_string().contains("wall_x"), "{e}");
        for bad in [
            "face-face",
            "face-face(F1)",
            "face-face(F1,F2",
            "(F1,F2)",
            "ff(F1,F2,F3)",
        ] {
            assert!(bad.parse::<PrincipalContactSpec>().is_err(), "{bad}");
        }
    }

    #[test]
    fn ordering_is_kind_then_features() {
        let mut v = [
            PrincipalContact::from_features(FeatureId::Edge(2), FeatureId::Face(1)).unwrap(),
            PrincipalContact::from_features(FeatureId::Face(3), FeatureId::Face(0)).unwrap(),
            PrincipalContact::from_features(FeatureId::Face(1), FeatureId::Face(0)).unwrap(),
        ];
        v.sort();
        let s: Vec<String> = v.iter().map(|p| p.to_string()).collect();
        assert_eq!(
            s,
            ["face-face(F1,F0)", "face-face(F3,F0)", "edge-face(E2,F1)"]
        );
    }
}
