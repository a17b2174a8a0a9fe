//! Axis-aligned bounding boxes and their overlap, with an optional margin.

use nalgebra::{Point3, Vector3};

/// An axis-aligned bounding box `[min, max]` (closed: a box meets a box it touches).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    /// Minimum corner.
    pub min: Point3<f64>,
    /// Maximum corner.
    pub max: Point3<f64>,
}

impl Aabb {
    /// The empty box (`min = +∞`, `max = −∞`): it meets no finite box, and
    /// [`include`](Self::include) of a point gives that point's box.
    pub const EMPTY: Aabb = Aabb {
        min: Point3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY),
        max: Point3::new(f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY),
    };

    /// The bounding box of a non-empty set of points (a degenerate box at the origin if empty).
    #[inline]
    pub fn of_points<'a>(points: impl IntoIterator<Item = &'a Point3<f64>>) -> Aabb {
        let mut it = points.into_iter();
        let Some(first) = it.next() else {
            return Aabb {
                min: Point3::origin(),
                max: Point3::origin(),
            };
        };
        let mut b = Aabb {
            min: *first,
            max: *first,
        };
        for p in it {
            b.include(p);
        }
        b
    }

    /// Grows the box to contain `p`.
    #[inline]
    pub fn include(&mut self, p: &Point3<f64>) {
        self.min = self.min.inf(p);
        self.max = self.max.sup(p);
    }

    /// The box grown by `margin` (m) on every side.
    #[inline]
    pub fn grown(&self, margin: f64) -> Aabb {
        let m = Vector3::repeat(margin);
        Aabb {
            min: self.min - m,
            max: self.max + m,
        }
    }

    /// Whether the two closed boxes meet (touching counts, as parry's `Aabb::intersects`).
    /// A NaN coordinate meets everything, so that the exact tests behind a broad phase decide.
    #[inline]
    pub fn intersects(&self, other: &Aabb) -> bool {
        (0..3).all(|k| !(self.min[k] > other.max[k] || other.min[k] > self.max[k]))
    }

    /// Whether the boxes, **each** grown by `margin` (m), meet (so they are within `2·margin`
    /// of each other along every axis). A NaN coordinate meets everything.
    #[inline]
    pub fn near(&self, other: &Aabb, margin: f64) -> bool {
        (0..3).all(|k| {
            !(self.min[k] - margin > other.max[k] + margin
                || other.min[k] - margin > self.max[k] + margin)
        })
    }

    /// Whether the closed box contains `p` (a NaN coordinate is contained).
    #[inline]
    pub fn contains(&self, p: &Point3<f64>) -> bool {
        (0..3).all(|k| !(p[k] < self.min[k] || p[k] > self.max[k]))
    }

    /// `max − min`.
    #[inline]
    pub fn extents(&self) -> Vector3<f64> {
        self.max - self.min
    }

    /// The centre of the box.
    #[inline]
    pub fn center(&self) -> Point3<f64> {
        nalgebra::center(&self.min, &self.max)
    }

    /// Length of the diagonal.
    #[inline]
    pub fn diagonal(&self) -> f64 {
        self.extents().norm()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit() -> Aabb {
        Aabb::of_points(&[Point3::origin(), Point3::new(1.0, 1.0, 1.0)])
    }

    #[test]
    fn touching_boxes_meet_and_separated_ones_do_not() {
        let a = unit();
        let touching = Aabb::of_points(&[Point3::new(1.0, 0.0, 0.0), Point3::new(2.0, 1.0, 1.0)]);
        let apart = Aabb::of_points(&[Point3::new(1.1, 0.0, 0.0), Point3::new(2.0, 1.0, 1.0)]);
        assert!(a.intersects(&touching) && touching.intersects(&a));
        assert!(!a.intersects(&apart));
        // Each grown by 0.05 closes the 0.1 gap; by 0.04 it does not.
        assert!(a.near(&apart, 0.05));
        assert!(!a.near(&apart, 0.04));
        assert!(a.grown(0.1).intersects(&apart));
    }

    #[test]
    fn empty_box_meets_nothing_and_grows_to_a_point() {
        let mut e = Aabb::EMPTY;
        assert!(!e.intersects(&unit()) && !unit().intersects(&e));
        let p = Point3::new(0.5, -2.0, 3.0);
        e.include(&p);
        assert_eq!(e, Aabb { min: p, max: p });
        assert_eq!(Aabb::of_points(&[]), Aabb::of_points(&[Point3::origin()]));
    }

    #[test]
    fn contains_center_and_extents() {
        let a = unit();
        assert!(a.contains(&Point3::new(1.0, 0.5, 0.0)));
        assert!(!a.contains(&Point3::new(1.0 + 1e-12, 0.5, 0.0)));
        assert_eq!(a.center(), Point3::new(0.5, 0.5, 0.5));
        assert_eq!(a.diagonal(), 3f64.sqrt());
        let nan = Point3::new(f64::NAN, 0.0, 0.0);
        assert!(a.contains(&nan) && a.intersects(&Aabb { min: nan, max: nan }));
    }
}
