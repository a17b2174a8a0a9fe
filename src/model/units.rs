//! [`LengthUnit`]: the unit a model file's coordinates are written in. Models are kept in
//! metres; a CAD export in millimetres is read with `"units": "mm"` (a task's model reference)
//! or `?units=mm` (`POST /v1/models`), and its coordinates are scaled to metres before the
//! mesh is welded, merged and validated.

use serde::{Deserialize, Serialize};

use super::data::PolyhedronData;

/// The length unit of a model's coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(rename_all = "lowercase")]
pub enum LengthUnit {
    /// Metres (the library's unit; no scaling).
    #[default]
    M,
    /// Centimetres (× 0.01).
    Cm,
    /// Millimetres (× 0.001).
    Mm,
    /// Inches (× 0.0254).
    In,
}

impl LengthUnit {
    /// Every unit with its name, as written in JSON and in `?units=`.
    pub const ALL: [(LengthUnit, &'static str); 4] = [
        (LengthUnit::M, "m"),
        (LengthUnit::Cm, "cm"),
        (LengthUnit::Mm, "mm"),
        (LengthUnit::In, "in"),
    ];

    /// Metres per unit.
    pub fn metres(self) -> f64 {
        match self {
            LengthUnit::M => 1.0,
            LengthUnit::Cm => 0.01,
            LengthUnit::Mm => 0.001,
            LengthUnit::In => 0.0254,
        }
    }

    /// The unit's name (`m`, `cm`, `mm`, `in`).
    pub fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(u, _)| *u == self)
            .map(|(_, n)| *n)
            .unwrap_or("m")
    }

    /// `data` with its coordinates converted from this unit to metres (unchanged for metres).
    pub fn to_metres(self, mut data: PolyhedronData) -> PolyhedronData {
        if self != LengthUnit::M {
            let k = self.metres();
            for v in &mut data.vertices {
                *v = v.map(|c| c * k);
            }
        }
        data
    }
}

impl std::str::FromStr for LengthUnit {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL
            .iter()
            .find(|(_, n)| n.eq_ignore_ascii_case(s.trim()))
            .map(|(u, _)| *u)
            .ok_or_else(|| format!("unknown length unit {s:?}; use m, cm, mm or in"))
    }
}

impl std::fmt::Display for LengthUnit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
