//! Contact formations (CFs): the set of principal contacts that hold at once (paper §2.1).
//!
//! A [`ContactFormation`] is a *set*: the order in which PCs are listed does not matter and a
//! repeated PC counts once. It is stored as a `BTreeSet`, so it is always in canonical order
//! (the order of [`PrincipalContact`]), and derives `Ord` and `Hash`, so it can key the nodes
//! of the contact state graph. The empty CF is free space.
//!
//! * Display: `{face-face(F3,F0), edge-face(E2,F1)}`; free space is `{}`.
//! * JSON: a list of PCs, `[{"kind":"face-face","moving":"F3","fixed":"F0"}, …]`, in
//!   canonical order; reading accepts any order and duplicates. Face names need the models:
//!   [`ContactFormation::resolve`] or [`ContactFormation::parse`].

use std::collections::BTreeSet;
use std::fmt;

use serde::{Deserialize, Serialize};

use crate::model::Polyhedron;

use super::error::ContactError;
use super::principal::{PrincipalContact, PrincipalContactSpec};

/// A canonical, deduplicated set of principal contacts.
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(transparent)]
pub struct ContactFormation {
    pcs: BTreeSet<PrincipalContact>,
}

impl ContactFormation {
    /// Free space: no contact.
    pub fn free() -> Self {
        Self::default()
    }

    /// The CF of these PCs (sorted, duplicates dropped).
    pub fn new(pcs: impl IntoIterator<Item = PrincipalContact>) -> Self {
        ContactFormation {
            pcs: pcs.into_iter().collect(),
        }
    }

    /// Resolves user specs (feature ids or face names) against the models.
    pub fn resolve<'a>(
        specs: impl IntoIterator<Item = &'a PrincipalContactSpec>,
        moving: &Polyhedron,
        fixed: &Polyhedron,
    ) -> Result<Self, ContactError> {
        specs
            .into_iter()
            .map(|s| PrincipalContact::resolve(s, moving, fixed))
            .collect::<Result<BTreeSet<_>, _>>()
            .map(|pcs| ContactFormation { pcs })
    }

    /// Parses the text form `{kind(a,b), kind(c,d)}` (braces optional, names allowed) and
    /// resolves it against the models. `{}` or an empty string is free space.
    pub fn parse(
        text: &str,
        moving: &Polyhedron,
        fixed: &Polyhedron,
    ) -> Result<Self, ContactError> {
        let t = text.trim();
        let t = t
            .strip_prefix('{')
            .and_then(|t| t.strip_suffix('}'))
            .unwrap_or(t)
            .trim();
        let mut specs = Vec::new();
        let mut rest = t;
        while !rest.is_empty() {
            let close = rest.find(')').ok_or_else(|| ContactError::Syntax {
                input: rest.to_string(),
            })?;
            specs.push(rest[..=close].parse::<PrincipalContactSpec>()?);
            rest = rest[close + 1..].trim_start();
            if let Some(r) = rest.strip_prefix(',') {
                rest = r.trim_start();
                if rest.is_empty() {
                    return Err(ContactError::Syntax {
                        input: text.to_string(),
                    });
                }
            } else if !rest.is_empty() {
                return Err(ContactError::Syntax {
                    input: text.to_string(),
                });
            }
        }
        Self::resolve(&specs, moving, fixed)
    }

    /// Whether this is free space (no PC).
    pub fn is_free(&self) -> bool {
        self.pcs.is_empty()
    }

    /// The number of PCs.
    pub fn len(&self) -> usize {
        self.pcs.len()
    }

    /// Whether there is no PC (same as [`is_free`](Self::is_free)).
    pub fn is_empty(&self) -> bool {
        self.pcs.is_empty()
    }

    /// The PCs in canonical order.
    pub fn iter(&self) -> impl Iterator<Item = &PrincipalContact> + '_ {
        self.pcs.iter()
    }

    /// Whether `pc` is one of the PCs.
    pub fn contains(&self, pc: &PrincipalContact) -> bool {
        self.pcs.contains(pc)
    }

    /// This CF with `pc` added.
    pub fn with(&self, pc: PrincipalContact) -> Self {
        let mut c = self.clone();
        c.pcs.insert(pc);
        c
    }

    /// This CF with `pc` removed.
    pub fn without(&self, pc: &PrincipalContact) -> Self {
        let mut c = self.clone();
        c.pcs.remove(pc);
        c
    }

    /// The number of scalar equality constraints of all PCs together (the rows of the
    /// constraint Jacobian). It bounds the rank from above; the manifold dimension is
    /// `6 − rank`, see [`Constraints::manifold_dimension`](super::Constraints::manifold_dimension).
    pub fn dim_constraints(&self) -> usize {
        self.pcs.iter().map(|p| p.equations()).sum()
    }

    /// Checks that every PC's features exist in the models.
    pub fn check_against(
        &self,
        moving: &Polyhedron,
        fixed: &Polyhedron,
    ) -> Result<(), ContactError> {
        self.pcs
            .iter()
            .try_for_each(|p| p.check_against(moving, fixed))
    }

    /// The text form with face names: `{face-face(bottom,floor), edge-face(bottom/side_ny,wall_x)}`.
    pub fn label(&self, moving: &Polyhedron, fixed: &Polyhedron) -> String {
        let parts: Vec<String> = self.pcs.iter().map(|p| p.label(moving, fixed)).collect();
        format!("{{{}}}", parts.join(", "))
    }
}

impl FromIterator<PrincipalContact> for ContactFormation {
    fn from_iter<I: IntoIterator<Item = PrincipalContact>>(iter: I) -> Self {
        Self::new(iter)
    }
}

impl<'a> IntoIterator for &'a ContactFormation {
    type Item = &'a PrincipalContact;
    type IntoIter = std::collections::btree_set::Iter<'a, PrincipalContact>;
    fn into_iter(self) -> Self::IntoIter {
        self.pcs.iter()
    }
}

impl fmt::Display for ContactFormation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("{")?;
        for (i, pc) in self.pcs.iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            write!(f, "{pc}")?;
        }
        f.write_str("}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::test_models::{corner, cube};
    use crate::model::FeatureId;

    #[test]
    fn canonical_display_json_and_dedup() {
        let (a, b) = (cube(), corner());
        let cf = ContactFormation::parse(
            "{edge-face(E2,F1), face-face(F3,floor), face-face(F3,F0)}",
            &a,
            &b,
        )
        .unwrap();
        assert_eq!(cf.to_string(), "{face-face(F3,F0), edge-face(E2,F1)}");
        assert_eq!(cf.len(), 2);
        assert_eq!(cf.dim_constraints(), 5);
        assert_eq!(
            cf.label(&a, &b),
            "{face-face(side_px,floor), edge-face(bottom/side_ny,wall_x)}"
        );
        let json = serde_json::to_string(&cf).unwrap();
        assert_eq!(
            json,
            r#"[{"kind":"face-face","moving":"F3","fixed":"F0"},{"kind":"edge-face","moving":"E2","fixed":"F1"}]"#
        );
        let back: ContactFormation = serde_json::from_str(
            r#"[{"kind":"edge-face","moving":"E2","fixed":"F1"},{"kind":"face-face","moving":"F3","fixed":"F0"},{"kind":"face-face","moving":"F3","fixed":"F0"}]"#,
        )
        .unwrap();
        assert_eq!(back, cf);
        let free = ContactFormation::parse("{}", &a, &b).unwrap();
        assert!(free.is_free());
        assert_eq!(free.to_string(), "{}");
        assert_eq!(free.dim_constraints(), 0);
        assert_eq!(serde_json::to_string(&free).unwrap(), "[]");
    }

    #[test]
    fn with_without_and_errors() {
        let (a, b) = (cube(), corner());
        let pc = PrincipalContact::from_features(FeatureId::Vertex(1), FeatureId::Face(0)).unwrap();
        let cf = ContactFormation::free().with(pc);
        assert!(cf.contains(&pc));
        assert!(cf.without(&pc).is_free());
        for bad in [
            "{face-face(F0,floor),}",
            "{face-face(F0,floor) x}",
            "{face-face(F0",
        ] {
            assert!(ContactFormation::parse(bad, &a, &b).is_err(), "{bad}");
        }
        let e = ContactFormation::parse("{vertex-edge(V0,E0)}", &a, &b).unwrap_err();
        assert!(matches!(e, ContactError::DegenerateKind { .. }));
        let far =
            PrincipalContact::from_features(FeatureId::Vertex(100), FeatureId::Face(0)).unwrap();
        assert!(ContactFormation::new([far]).check_against(&a, &b).is_err());
    }
}
