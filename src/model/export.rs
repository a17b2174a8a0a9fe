//! Writing a model as a mesh file: OBJ and OFF with its polygonal faces, STL (ASCII or
//! binary) as triangles ([`Polyhedron::face_triangles`]). What these write,
//! [`import`](super::import) reads back to the same solid: the vertices in the same order,
//! every face counter-clockwise seen from outside. OBJ and OFF write each coordinate in
//! Rust's shortest round-trip form, so the `f64`s come back exactly (both readers keep `f64`);
//! STL stores `f32` (the format's own precision). Face names are not written (none of
//! the formats has a portable place for them).

use std::fmt::Write as _;

use super::polyhedron::Polyhedron;

/// The model as Wavefront OBJ: `v x y z` per vertex, `f i j k …` (1-based) per face.
pub fn to_obj(model: &Polyhedron) -> String {
    let mut out = String::from("# cfplan model (metres)\n");
    for v in model.vertices() {
        let p = v.position();
        let _ = writeln!(out, "v {} {} {}", p.x, p.y, p.z);
    }
    for f in model.faces() {
        out.push('f');
        for i in f.vertices() {
            let _ = write!(out, " {}", i + 1);
        }
        out.push('\n');
    }
    out
}

/// The model as OFF: the header, the counts, a line per vertex, `k i₁ … i_k` per face.
pub fn to_off(model: &Polyhedron) -> String {
    let mut out = String::from("OFF\n# cfplan model (metres)\n");
    let _ = writeln!(
        out,
        "{} {} {}",
        model.vertices().len(),
        model.faces().len(),
        model.edges().len()
    );
    for v in model.vertices() {
        let p = v.position();
        let _ = writeln!(out, "{} {} {}", p.x, p.y, p.z);
    }
    for f in model.faces() {
        let _ = write!(out, "{}", f.vertices().len());
        for i in f.vertices() {
            let _ = write!(out, " {i}");
        }
        out.push('\n');
    }
    out
}

/// Each face's triangles with the face's outward normal, as `f32` corners.
fn stl_triangles(model: &Polyhedron) -> Vec<([f32; 3], [[f32; 3]; 3])> {
    let corner = |i: usize| model.position(i).coords.map(|c| c as f32).into();
    let mut out = Vec::new();
    for (f, face) in model.faces().iter().enumerate() {
        let n: [f32; 3] = face.normal().into_inner().map(|c| c as f32).into();
        for [a, b, c] in model.face_triangles(f) {
            out.push((n, [corner(a), corner(b), corner(c)]));
        }
    }
    out
}

/// The model as ASCII STL (`solid … endsolid`).
pub fn to_stl_ascii(model: &Polyhedron) -> String {
    let mut out = String::from("solid cfplan\n");
    for (n, corners) in stl_triangles(model) {
        let _ = writeln!(out, "  facet normal {:e} {:e} {:e}", n[0], n[1], n[2]);
        out.push_str("    outer loop\n");
        for c in corners {
            let _ = writeln!(out, "      vertex {:e} {:e} {:e}", c[0], c[1], c[2]);
        }
        out.push_str("    endloop\n  endfacet\n");
    }
    out.push_str("endsolid cfplan\n");
    out
}

/// The model as binary STL: an 80-byte header, the triangle count, 50 bytes per triangle
/// (normal, three corners, a zero attribute word), little-endian.
pub fn to_stl_binary(model: &Polyhedron) -> Vec<u8> {
    let triangles = stl_triangles(model);
    let mut out = Vec::with_capacity(84 + 50 * triangles.len());
    let mut header = [b' '; 80];
    header[..20].copy_from_slice(b"cfplan model, metres");
    out.extend_from_slice(&header);
    out.extend_from_slice(
        &u32::try_from(triangles.len())
            .unwrap_or(u32::MAX)
            .to_le_bytes(),
    );
    for (n, corners) in triangles {
        for x in n.iter().chain(corners.iter().flatten()) {
            out.extend_from_slice(&x.to_le_bytes());
        }
        out.extend_from_slice(&0u16.to_le_bytes());
    }
    out
}
