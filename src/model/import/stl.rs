//! STL (ASCII or binary, detected by `stl_io`): a triangle soup whose bit-identical corners
//! `stl_io` already joins. The facet normals in the file are ignored; orientation comes from the
//! vertex order (counter-clockwise seen from outside, as the format requires).

use super::super::data::PolyhedronData;
use super::super::error::ModelError;
use super::super::limits::ModelOptions;

/// Parses STL bytes into a raw triangle mesh (not yet merged or validated).
pub fn parse_stl(bytes: &[u8], options: &ModelOptions) -> Result<PolyhedronData, ModelError> {
    super::check_size(bytes.len(), options)?;
    let mut cursor = std::io::Cursor::new(bytes);
    let mesh = stl_io::read_stl(&mut cursor).map_err(|e| ModelError::Parse {
        format: "STL",
        line: None,
        message: e.to_string(),
    })?;
    // Merging needs the triangles; the merged model is checked against the limits afterwards,
    // but refuse absurd triangle counts early.
    if mesh.faces.len() > 4 * options.limits.max_faces {
        return Err(ModelError::TooManyFaces {
            count: mesh.faces.len(),
            max: options.limits.max_faces,
        });
    }
    Ok(PolyhedronData {
        vertices: mesh
            .vertices
            .iter()
            .map(|v| [f64::from(v.0[0]), f64::from(v.0[1]), f64::from(v.0[2])])
            .collect(),
        faces: mesh.faces.iter().map(|t| t.vertices.to_vec()).collect(),
        face_names: Default::default(),
    })
}
