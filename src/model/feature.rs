//! [`FeatureId`]: the deterministic name of a face, edge or vertex (`F3`, `E7`, `V0`).
//!
//! Contact formations are sets of principal contacts between *features* (paper §2.1), so
//! features need stable, printable names. The numbering is fixed by the model (see
//! [`Polyhedron`](super::Polyhedron) for the rules) and the string form is canonical: a capital
//! letter followed by a decimal index without leading zeros. That string form is also the serde
//! form, so a `FeatureId` in JSON is simply `"F3"`.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// A face, edge or vertex of one polyhedron, by index.
///
/// Ordered faces first, then edges, then vertices, each by index, so sets of features sort in
/// a canonical order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum FeatureId {
    /// Face `F<i>`.
    Face(usize),
    /// Edge `E<i>`.
    Edge(usize),
    /// Vertex `V<i>`.
    Vertex(usize),
}

impl FeatureId {
    /// The index within its kind.
    pub fn index(self) -> usize {
        match self {
            FeatureId::Face(i) | FeatureId::Edge(i) | FeatureId::Vertex(i) => i,
        }
    }

    /// The dimension of the feature: 2 for a face, 1 for an edge, 0 for a vertex.
    pub fn dimension(self) -> usize {
        match self {
            FeatureId::Face(_) => 2,
            FeatureId::Edge(_) => 1,
            FeatureId::Vertex(_) => 0,
        }
    }

    /// The one-letter prefix of the string form: `'F'`, `'E'` or `'V'`.
    pub fn prefix(self) -> char {
        match self {
            FeatureId::Face(_) => 'F',
            FeatureId::Edge(_) => 'E',
            FeatureId::Vertex(_) => 'V',
        }
    }
}

impl fmt::Display for FeatureId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}{}", self.prefix(), self.index())
    }
}

/// Why a string is not a [`FeatureId`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "{input:?} is not a feature id: expected F<n>, E<n> or V<n> with a decimal n without leading zeros (e.g. F3, E7, V0)"
)]
pub struct ParseFeatureIdError {
    /// The text that was parsed.
    pub input: String,
}

impl FromStr for FeatureId {
    type Err = ParseFeatureIdError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let err = || ParseFeatureIdError {
            input: s.to_string(),
        };
        let mut chars = s.chars();
        let kind = chars.next().ok_or_else(err)?;
        let digits = chars.as_str();
        let canonical = !digits.is_empty()
            && digits.bytes().all(|b| b.is_ascii_digit())
            && (digits == "0" || !digits.starts_with('0'));
        if !canonical {
            return Err(err());
        }
        let index: usize = digits.parse().map_err(|_| err())?;
        match kind {
            'F' => Ok(FeatureId::Face(index)),
            'E' => Ok(FeatureId::Edge(index)),
            'V' => Ok(FeatureId::Vertex(index)),
            _ => Err(err()),
        }
    }
}

impl Serialize for FeatureId {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for FeatureId {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let s = String::deserialize(deserializer)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_and_parse_round_trip() {
        for id in [FeatureId::Face(3), FeatureId::Edge(7), FeatureId::Vertex(0)] {
            let s = id.to_string();
            assert_eq!(s.parse::<FeatureId>().unwrap(), id);
        }
        assert_eq!(FeatureId::Face(3).to_string(), "F3");
        assert_eq!(FeatureId::Edge(17).to_string(), "E17");
    }

    #[test]
    fn rejects_non_canonical_forms() {
        for bad in [
            "", "F", "f3", "F03", "F-1", "F+1", "X2", "F3a", " F3", "E 1", "V1.0",
        ] {
            assert!(bad.parse::<FeatureId>().is_err(), "{bad:?} accepted");
        }
        assert!("F0".parse::<FeatureId>().is_ok());
    }

    #[test]
    fn serde_uses_the_string_form() {
        let json = serde_json::to_string(&vec![FeatureId::Face(1), FeatureId::Vertex(2)]).unwrap();
        assert_eq!(json, r#"["F1","V2"]"#);
        let back: Vec<FeatureId> = serde_json::from_str(&json).unwrap();
        assert_eq!(back, vec![FeatureId::Face(1), FeatureId::Vertex(2)]);
        assert!(serde_json::from_str::<FeatureId>("\"Q1\"").is_err());
    }

    #[test]
    fn ordering_is_faces_edges_vertices() {
        let mut v = vec![
            FeatureId::Vertex(0),
            FeatureId::Edge(5),
            FeatureId::Face(9),
            FeatureId::Face(1),
        ];
        v.sort();
        assert_eq!(
            v,
            vec![
                FeatureId::Face(1),
                FeatureId::Face(9),
                FeatureId::Edge(5),
                FeatureId::Vertex(0)
            ]
        );
    }
}
