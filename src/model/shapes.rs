//! Parametric solids built in code (the benches' and examples' n-gon prisms).

use super::{ModelError, Polyhedron, PolyhedronData};

/// A right prism over the regular `n`-gon of circumradius `circumradius` (m), `height` (m)
/// tall, centred at its origin with its axis along z. The polygon's vertices are at the angles
/// `(2k + 1)·π/n`, so when `n` is a multiple of 4 two side faces face −x and −y (a corner's
/// walls). Faces: the bottom (0), the top (1), then the sides in order. `n < 3` or a
/// non-positive size is a [`ModelError`] from validation.
pub fn regular_prism(n: usize, circumradius: f64, height: f64) -> Result<Polyhedron, ModelError> {
    let angle = |k: usize| (2 * k + 1) as f64 * std::f64::consts::PI / n.max(1) as f64;
    let mut vertices = Vec::with_capacity(2 * n);
    for z in [-height / 2.0, height / 2.0] {
        for k in 0..n {
            let a = angle(k);
            vertices.push([circumradius * a.cos(), circumradius * a.sin(), z]);
        }
    }
    let mut faces = vec![(0..n).rev().collect::<Vec<_>>(), (n..2 * n).collect()];
    for k in 0..n {
        let k1 = (k + 1) % n;
        faces.push(vec![k, k1, n + k1, n + k]);
    }
    Polyhedron::new(PolyhedronData {
        vertices,
        faces,
        face_names: Default::default(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_regular_prism_has_the_counts_and_volume_of_its_n_gon() {
        for n in [3usize, 4, 8, 24] {
            let p = regular_prism(n, 0.125, 0.25).unwrap();
            assert_eq!(p.faces().len(), n + 2, "n = {n}");
            assert_eq!(p.vertices().len(), 2 * n);
            let area = 0.5 * n as f64 * 0.125f64.powi(2) * (std::f64::consts::TAU / n as f64).sin();
            assert!(
                (p.volume() - area * 0.25).abs() < 1e-12,
                "n = {n}: {}",
                p.volume()
            );
        }
        assert!(regular_prism(2, 0.125, 0.25).is_err());
        assert!(regular_prism(8, 0.125, 0.0).is_err());
    }
}
