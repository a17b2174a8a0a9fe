//! Wavefront OBJ through `tobj`: `v` positions and `f` polygons of every object/group, joined
//! into one mesh (vertices shared between groups are welded later). Materials, texture
//! coordinates, normals, points and lines are ignored. Coordinates are read as `f64` (`tobj`'s
//! `use_f64`), so a written `0.6` is `0.6`.

use super::super::data::PolyhedronData;
use super::super::error::ModelError;
use super::super::limits::ModelOptions;

/// Parses OBJ text into a raw mesh (not yet merged or validated).
pub fn parse_obj(text: &str, options: &ModelOptions) -> Result<PolyhedronData, ModelError> {
    super::check_size(text.len(), options)?;
    let load = tobj::LoadOptions {
        triangulate: false,
        single_index: false,
        ignore_points: true,
        ignore_lines: true,
    };
    let mut reader = std::io::BufReader::new(text.as_bytes());
    let (models, _) =
        tobj::load_obj_buf(&mut reader, &load, |_| Err(tobj::LoadError::OpenFileFailed)).map_err(
            |e| ModelError::Parse {
                format: "OBJ",
                line: None,
                message: e.to_string(),
            },
        )?;
    let mut data = PolyhedronData::default();
    for model in &models {
        let mesh = &model.mesh;
        let base = data.vertices.len();
        for c in mesh.positions.chunks_exact(3) {
            data.vertices.push([c[0], c[1], c[2]]);
        }
        let arities: Vec<usize> = if mesh.face_arities.is_empty() {
            vec![3; mesh.indices.len() / 3]
        } else {
            mesh.face_arities.iter().map(|&a| a as usize).collect()
        };
        let mut k = 0;
        for a in arities {
            let Some(idx) = mesh.indices.get(k..k + a) else {
                return Err(ModelError::Parse {
                    format: "OBJ",
                    line: None,
                    message: format!("object {:?}: face index list is truncated", model.name),
                });
            };
            data.faces
                .push(idx.iter().map(|&i| base + i as usize).collect());
            k += a;
        }
        if data.vertices.len() > 4 * options.limits.max_vertices
            || data.faces.len() > 4 * options.limits.max_faces
        {
            return Err(ModelError::TooManyFaces {
                count: data.faces.len(),
                max: options.limits.max_faces,
            });
        }
    }
    Ok(data)
}
