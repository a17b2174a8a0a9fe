//! Object File Format (OFF), parsed by hand:
//!
//! ```text
//! OFF
//! # comment
//! <vertex count> <face count> <edge count (ignored)>
//! x y z                 (one line per vertex)
//! k i₁ … i_k [colour]   (one line per face; anything after the k indices is ignored)
//! ```
//!
//! The counts may follow `OFF` on its own line. `#` starts a comment; blank lines are skipped.
//! Counts are checked against the limits before anything is allocated.

use super::super::data::PolyhedronData;
use super::super::error::ModelError;
use super::super::limits::ModelOptions;

fn err(line: usize, message: impl Into<String>) -> ModelError {
    ModelError::Parse {
        format: "OFF",
        line: Some(line),
        message: message.into(),
    }
}

/// Parses OFF text into a raw mesh (not yet merged or validated).
pub fn parse_off(text: &str, options: &ModelOptions) -> Result<PolyhedronData, ModelError> {
    super::check_size(text.len(), options)?;
    // Tokenised non-empty lines with their 1-based numbers.
    let mut lines = text.lines().enumerate().filter_map(|(i, l)| {
        let l = l.split('#').next().unwrap_or("").trim();
        (!l.is_empty()).then(|| (i + 1, l.split_whitespace().collect::<Vec<_>>()))
    });
    let (n0, first) = lines
        .next()
        .ok_or_else(|| err(1, "empty file; expected the OFF header"))?;
    if first[0] != "OFF" {
        return Err(err(
            n0,
            format!("expected the header \"OFF\", found {:?}", first[0]),
        ));
    }
    let (nc, counts) = if first.len() > 1 {
        (n0, first[1..].to_vec())
    } else {
        lines
            .next()
            .ok_or_else(|| err(n0, "missing the counts line \"<vertices> <faces> <edges>\""))?
    };
    let count = |k: usize, what: &str| -> Result<usize, ModelError> {
        counts
            .get(k)
            .ok_or_else(|| err(nc, format!("missing the {what} count")))?
            .parse::<usize>()
            .map_err(|_| {
                err(
                    nc,
                    format!(
                        "the {what} count {:?} is not a non-negative integer",
                        counts[k]
                    ),
                )
            })
    };
    let nv = count(0, "vertex")?;
    let nf = count(1, "face")?;
    if nv > options.limits.max_vertices {
        return Err(ModelError::TooManyVertices {
            count: nv,
            max: options.limits.max_vertices,
        });
    }
    if nf > 4 * options.limits.max_faces {
        return Err(ModelError::TooManyFaces {
            count: nf,
            max: options.limits.max_faces,
        });
    }
    let mut data = PolyhedronData {
        vertices: Vec::with_capacity(nv),
        faces: Vec::with_capacity(nf),
        face_names: Default::default(),
    };
    // The error for a file that stops after `what` (reported at its last line).
    let ends_early = |what: String| err(text.lines().count(), format!("file ends after {what}"));
    for v in 0..nv {
        let (n, toks) = lines
            .next()
            .ok_or_else(|| ends_early(format!("{v} of {nv} vertices")))?;
        if toks.len() < 3 {
            return Err(err(n, format!("vertex {v} needs three coordinates")));
        }
        let mut c = [0.0; 3];
        for (k, t) in toks[..3].iter().enumerate() {
            c[k] = t
                .parse::<f64>()
                .map_err(|_| err(n, format!("vertex {v}: {t:?} is not a number")))?;
        }
        data.vertices.push(c);
    }
    for f in 0..nf {
        let (n, toks) = lines
            .next()
            .ok_or_else(|| ends_early(format!("{f} of {nf} faces")))?;
        let k: usize = toks[0].parse().map_err(|_| {
            err(
                n,
                format!("face {f}: vertex count {:?} is not an integer", toks[0]),
            )
        })?;
        if k > options.limits.max_face_vertices {
            return Err(ModelError::FaceTooLarge {
                face: f,
                count: k,
                max: options.limits.max_face_vertices,
            });
        }
        if toks.len() < k + 1 {
            return Err(err(
                n,
                format!(
                    "face {f} announces {k} vertices but lists {}",
                    toks.len() - 1
                ),
            ));
        }
        let idx = toks[1..=k]
            .iter()
            .map(|t| {
                t.parse::<usize>()
                    .map_err(|_| err(n, format!("face {f}: {t:?} is not a vertex index")))
            })
            .collect::<Result<Vec<_>, _>>()?;
        data.faces.push(idx);
    }
    Ok(data)
}
