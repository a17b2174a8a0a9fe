//! STL (ASCII or binary, detected by `stl_io`): a triangle soup whose bit-identical corners
//! `stl_io` already joins. The facet normals in the file are ignored; orientation comes from the
//! vertex order (counter-clockwise seen from outside, as the format requires).
//!
//! STL stores `f32`. Each coordinate is read as the `f64` of its shortest decimal form
//! ([`widen`]): a CAD model drawn with `0.6` is written as the `f32` nearest to 0.6 and read
//! back as `0.6`, not as `0.60000002384…`. The value stays within half an `f32` ulp of what
//! the file holds, and a model whose coordinates have at most ~7 significant digits (most CAD
//! dimensions) reads back exactly as drawn. Other coordinates (a hexagon's, a part in a
//! generic pose) keep their `f32` rounding, which leaves the faces planar only to ~1e-8 of
//! the size; the importer then snaps each vertex back onto its face planes
//! ([`snap`](super::super::snap)). Renumbered like the exact model
//! ([`Polyhedron::relabelled_like`](super::super::Polyhedron::relabelled_like)), an STL export
//! gives the same contact state graph (tests/meshes.rs).

use super::super::data::PolyhedronData;
use super::super::error::ModelError;
use super::super::limits::ModelOptions;

/// An `f32` coordinate as the `f64` nearest to its shortest decimal form (`0.6f32` → `0.6`):
/// Rust writes a float as the shortest decimal that reads back to the same value, so the result
/// is within half an `f32` ulp of `c` (plus the `f64` rounding of that decimal).
pub fn widen(c: f32) -> f64 {
    c.to_string().parse().unwrap_or(f64::from(c))
}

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
            .map(|v| [widen(v.0[0]), widen(v.0[1]), widen(v.0[2])])
            .collect(),
        faces: mesh.faces.iter().map(|t| t.vertices.to_vec()).collect(),
        face_names: Default::default(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_f32_coordinate_reads_as_its_shortest_decimal() {
        assert_eq!(widen(0.6), 0.6);
        assert_eq!(widen(0.125), 0.125);
        assert_eq!(widen(-1.0e-3), -1.0e-3);
        assert_ne!(f64::from(0.6f32), 0.6);
        // Any f32: the widened value is within half an f32 ulp of it.
        let mut x = 0x3f80_0001_u32;
        for _ in 0..10_000 {
            x = x.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            let c = f32::from_bits(x);
            let next = f32::from_bits(x.wrapping_add(1));
            if c.is_finite() && next.is_finite() {
                let ulp = (f64::from(next) - f64::from(c)).abs();
                let off = (widen(c) - f64::from(c)).abs();
                assert!(
                    off <= 0.5 * ulp * (1.0 + 1e-6),
                    "{c:e}: {off:e} > ulp {ulp:e} / 2"
                );
            }
        }
    }
}
