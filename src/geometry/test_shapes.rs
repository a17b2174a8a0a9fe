//! Shapes shared by the geometry tests of the kernel, the model and the contact model.

use nalgebra::Point2;

/// The L: `[0,2]² minus the notch (1,2]×(1,2]`, counter-clockwise (area 3, centroid
/// `(5/6, 5/6)`).
pub(crate) const L_XY: [(f64, f64); 6] = [
    (0.0, 0.0),
    (2.0, 0.0),
    (2.0, 1.0),
    (1.0, 1.0),
    (1.0, 2.0),
    (0.0, 2.0),
];

/// [`L_XY`] as 2-D points.
pub(crate) fn l_shape() -> Vec<Point2<f64>> {
    L_XY.iter().map(|&(x, y)| Point2::new(x, y)).collect()
}
