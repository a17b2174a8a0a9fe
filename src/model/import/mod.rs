//! Reading models from files: JSON (exact faces) and the mesh formats OBJ, STL and OFF.
//!
//! A JSON model ([`PolyhedronData`]) is taken as written: its faces are the faces. A mesh file
//! is usually triangulated, so [`from_mesh`] cleans it up first (see [`merge`]):
//! weld bit-identical vertices → merge coplanar adjacent faces into simple polygons → remove
//! straight vertices shared by exactly two faces → drop unused vertices; then it validates the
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

/// Cleans up a raw mesh (weld, merge coplanar faces, remove straight and unused vertices) and
/// validates it with `options`.
pub fn from_mesh(raw: &PolyhedronData, options: &ModelOptions) -> Result<Polyhedron, ModelError> {
    let welded = merge::weld(raw);
    let merged = merge::merge_coplanar(&welded, options.tolerances.coplanarity);
    let straight = merge::remove_straight_vertices(&merged, options.tolerances.planarity);
    let clean = merge::remove_unused_vertices(&straight);
    Polyhedron::from_data(clean, options)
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
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    if !matches!(ext.as_str(), "json" | "obj" | "stl" | "off") {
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
    let text = || {
        String::from_utf8(bytes.clone()).map_err(|e| ModelError::Parse {
            format: "text",
            line: None,
            message: format!("{} is not UTF-8: {e}", path.display()),
        })
    };
    match ext.as_str() {
        "json" => Polyhedron::from_json_str_with(&text()?, options),
        "obj" => from_mesh(&obj::parse_obj(&text()?, options)?, options),
        "off" => from_mesh(&off::parse_off(&text()?, options)?, options),
        _ => from_mesh(&stl::parse_stl(&bytes, options)?, options),
    }
}

/// Parses OBJ text and builds the polyhedron ([`from_mesh`]).
pub fn from_obj_str(text: &str, options: &ModelOptions) -> Result<Polyhedron, ModelError> {
    from_mesh(&obj::parse_obj(text, options)?, options)
}

/// Parses ASCII or binary STL and builds the polyhedron ([`from_mesh`]).
pub fn from_stl_bytes(bytes: &[u8], options: &ModelOptions) -> Result<Polyhedron, ModelError> {
    from_mesh(&stl::parse_stl(bytes, options)?, options)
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
