//! Reading models from files: JSON (exact faces) and the mesh formats OBJ, STL and OFF.
//!
//! A JSON model ([`PolyhedronData`]) is taken as written: its faces are the faces. A mesh file
//! is usually triangulated, so [`from_mesh`] cleans it up first (see [`merge`]):
//! weld bit-identical vertices → merge coplanar adjacent faces into simple polygons → remove
//! straight vertices shared by exactly two faces → drop unused vertices (→ for STL, whose
//! coordinates are `f32`, snap the vertices onto their face planes: [`from_f32_mesh`],
//! [`snap`](super::snap)); then it validates the
//! result with [`Tolerances::for_import`](super::Tolerances::for_import)-style tolerances (the
//! formats store `f32`). Imported meshes carry no face names.
//!
//! Each format parser ([`obj`], [`stl`], [`off`]) only turns text or bytes into raw
//! [`PolyhedronData`]; every syntax error is a [`ModelError::Parse`].

pub mod obj;
pub mod off;
pub mod stl;

use std::path::Path;

use super::data::PolyhedronData;
use super::error::ModelError;
use super::limits::ModelOptions;
use super::merge;
use super::polyhedron::Polyhedron;
use super::units::LengthUnit;

/// The essence of a media type (RFC 9110 §8.3.1): `type/subtype`, lower-cased, without
/// parameters such as `; charset=utf-8`. The one parser of `Content-Type` values: the model
/// upload and the server's JSON body extractor both use it.
pub fn media_type_essence(content_type: &str) -> String {
    content_type
        .split(';')
        .next()
        .unwrap_or("")
        .trim()
        .to_ascii_lowercase()
}

/// Whether a media type is JSON: `application/json` or any structured `+json` type
/// (parameters ignored).
pub fn is_json_media_type(content_type: &str) -> bool {
    let essence = media_type_essence(content_type);
    essence == "application/json" || essence.ends_with("+json")
}

/// Cleans up a raw mesh (weld, merge coplanar faces, remove straight and unused vertices) and
/// validates it with `options`.
pub fn from_mesh(raw: &PolyhedronData, options: &ModelOptions) -> Result<Polyhedron, ModelError> {
    Polyhedron::from_data(clean_up(raw, options), options)
}

/// [`from_mesh`] for a mesh stored in `f32` (STL): after the clean-up each vertex is snapped
/// onto the planes of its faces ([`snap::snap_to_planes`](super::snap::snap_to_planes)), so
/// the faces are planar again and meet in their edges as the solid's did.
pub fn from_f32_mesh(
    raw: &PolyhedronData,
    options: &ModelOptions,
) -> Result<Polyhedron, ModelError> {
    let clean = clean_up(raw, options);
    let (snapped, _) = super::snap::snap_to_planes(&clean, options.tolerances.flat_angle);
    Polyhedron::from_data(snapped, options)
}

fn clean_up(raw: &PolyhedronData, options: &ModelOptions) -> PolyhedronData {
    let welded = merge::weld(raw);
    let merged = merge::merge_coplanar(&welded, options.tolerances.coplanarity);
    let straight = merge::remove_straight_vertices(&merged, options.tolerances.planarity);
    merge::remove_unused_vertices(&straight)
}

impl Polyhedron {
    /// Loads a model file, choosing the format by extension: `.json` (exact faces, validated as
    /// given), or `.obj`, `.stl`, `.off` (meshes: welded and coplanar-merged, see
    /// [`import`](super::import)). Defined here, with the readers, so that
    /// [`polyhedron`](super::polyhedron) does not depend on [`import`](self).
    pub fn load(path: impl AsRef<Path>) -> Result<Polyhedron, ModelError> {
        load(path.as_ref())
    }
}

/// Reads a file by extension (`.json`, `.obj`, `.stl`, `.off`, case-insensitive) with default
/// options: [`ModelOptions::default`] for JSON, [`ModelOptions::for_import`] for meshes.
pub fn load(path: &Path) -> Result<Polyhedron, ModelError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    let options = if ext == "json" {
        ModelOptions::default()
    } else {
        ModelOptions::for_import()
    };
    load_with(path, &options)
}

/// Reads a file by extension with the given options.
pub fn load_with(path: &Path, options: &ModelOptions) -> Result<Polyhedron, ModelError> {
    load_in(path, options, LengthUnit::M)
}

/// Reads a file by extension with the given options, its coordinates in `unit`.
pub fn load_in(
    path: &Path,
    options: &ModelOptions,
    unit: LengthUnit,
) -> Result<Polyhedron, ModelError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    if ModelFormat::from_extension(&ext).is_none() {
        return Err(ModelError::UnknownFormat {
            path: path.to_path_buf(),
        });
    }
    let io = |e: std::io::Error| ModelError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let len = std::fs::metadata(path).map_err(io)?.len();
    let max = options.limits.max_input_bytes;
    if len > max as u64 {
        return Err(ModelError::InputTooLarge {
            bytes: usize::try_from(len).unwrap_or(usize::MAX),
            max,
        });
    }
    let bytes = std::fs::read(path).map_err(io)?;
    let format = ModelFormat::from_extension(&ext).ok_or_else(|| ModelError::UnknownFormat {
        path: path.to_path_buf(),
    })?;
    parse(format, &bytes, options, unit)
}

/// A model file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelFormat {
    /// [`PolyhedronData`] as JSON: exact faces, validated as given.
    Json,
    /// Wavefront OBJ (`v`, `f`).
    Obj,
    /// STL, ASCII or binary.
    Stl,
    /// Object File Format.
    Off,
}

impl ModelFormat {
    /// Every format with its file extension and the media types it is posted with (the first
    /// is the one documented; `POST /v1/models` takes each).
    pub const ALL: [(ModelFormat, &'static str, &'static [&'static str]); 4] = [
        (ModelFormat::Json, "json", &["application/json"]),
        (ModelFormat::Obj, "obj", &["model/obj", "text/plain"]),
        (
            ModelFormat::Stl,
            "stl",
            &[
                "model/stl",
                "model/x.stl-binary",
                "model/x.stl-ascii",
                "application/sla",
            ],
        ),
        (ModelFormat::Off, "off", &["model/x-off", "application/off"]),
    ];

    /// The format of a file extension (`json`, `obj`, `stl`, `off`; case-insensitive).
    pub fn from_extension(ext: &str) -> Option<Self> {
        Self::ALL
            .iter()
            .find(|(_, e, _)| e.eq_ignore_ascii_case(ext))
            .map(|(f, _, _)| *f)
    }

    /// The format of a media type's essence (parameters such as `; charset=utf-8` ignored;
    /// any `+json` type is JSON).
    pub fn from_media_type(content_type: &str) -> Option<Self> {
        if is_json_media_type(content_type) {
            return Some(ModelFormat::Json);
        }
        let essence = media_type_essence(content_type);
        Self::ALL
            .iter()
            .find(|(_, _, types)| types.contains(&essence.as_str()))
            .map(|(f, _, _)| *f)
    }

    /// The media types `POST /v1/models` accepts, for error messages.
    pub fn media_types() -> String {
        Self::ALL
            .iter()
            .flat_map(|(_, _, t)| t.iter().copied())
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The default options of the format: [`ModelOptions::default`] for JSON (exact),
    /// [`ModelOptions::for_import`] for the meshes (`f32` noise).
    pub fn default_options(self) -> ModelOptions {
        match self {
            ModelFormat::Json => ModelOptions::default(),
            _ => ModelOptions::for_import(),
        }
    }
}

/// Parses a model of `format` from `bytes` whose coordinates are in `unit` (scaled to metres
/// before the mesh is cleaned up and validated with `options`).
pub fn parse(
    format: ModelFormat,
    bytes: &[u8],
    options: &ModelOptions,
    unit: LengthUnit,
) -> Result<Polyhedron, ModelError> {
    check_size(bytes.len(), options)?;
    let text = || {
        std::str::from_utf8(bytes).map_err(|e| ModelError::Parse {
            format: "text",
            line: None,
            message: format!("the model is not UTF-8 text: {e}"),
        })
    };
    match format {
        ModelFormat::Json => {
            let data: PolyhedronData =
                serde_json::from_str(text()?).map_err(|e| ModelError::Parse {
                    format: "JSON",
                    line: Some(e.line()),
                    message: e.to_string(),
                })?;
            Polyhedron::from_data(unit.to_metres(data), options)
        }
        ModelFormat::Obj => from_mesh(&unit.to_metres(obj::parse_obj(text()?, options)?), options),
        ModelFormat::Off => from_mesh(&unit.to_metres(off::parse_off(text()?, options)?), options),
        ModelFormat::Stl => {
            from_f32_mesh(&unit.to_metres(stl::parse_stl(bytes, options)?), options)
        }
    }
}

/// Parses OBJ text and builds the polyhedron ([`from_mesh`]).
pub fn from_obj_str(text: &str, options: &ModelOptions) -> Result<Polyhedron, ModelError> {
    from_mesh(&obj::parse_obj(text, options)?, options)
}

/// Parses ASCII or binary STL and builds the polyhedron ([`from_f32_mesh`]: snapped onto its
/// face planes).
pub fn from_stl_bytes(bytes: &[u8], options: &ModelOptions) -> Result<Polyhedron, ModelError> {
    from_f32_mesh(&stl::parse_stl(bytes, options)?, options)
}

/// Parses OFF text and builds the polyhedron ([`from_mesh`]).
pub fn from_off_str(text: &str, options: &ModelOptions) -> Result<Polyhedron, ModelError> {
    from_mesh(&off::parse_off(text, options)?, options)
}

fn check_size(len: usize, options: &ModelOptions) -> Result<(), ModelError> {
    if len > options.limits.max_input_bytes {
        return Err(ModelError::InputTooLarge {
            bytes: len,
            max: options.limits.max_input_bytes,
        });
    }
    Ok(())
}

#[cfg(test)]
mod media_type_tests {
    use super::*;

    #[test]
    fn media_types_are_read_by_their_essence() {
        assert_eq!(
            media_type_essence(" Model/STL ; charset=binary"),
            "model/stl"
        );
        for json in [
            "application/json",
            "Application/JSON; charset=utf-8",
            "application/problem+json",
        ] {
            assert!(is_json_media_type(json), "{json}");
            assert_eq!(ModelFormat::from_media_type(json), Some(ModelFormat::Json));
        }
        for other in ["", "text/json-ish", "application/jsonl", "model/obj"] {
            assert!(!is_json_media_type(other), "{other}");
        }
        assert_eq!(
            ModelFormat::from_media_type("model/x-off; a=b"),
            Some(ModelFormat::Off)
        );
        assert_eq!(ModelFormat::from_media_type("image/png"), None);
    }
}
