//! Interpolation that stays on the contact manifold (issue 13 item 4).
//!
//! Between two planned poses a segment follows its screw `X_i · exp(ξ s(u))`
//! ([`super::profile`]). The screw keeps the contacts exactly only for special motions (a pure
//! translation, a rotation about a fixed contact axis); a roll about an edge that also slides,
//! say, lifts or sinks the edge's ends between the planned poses (by up to tens of µm for the
//! planner's steps). So every interpolated pose is projected back onto the contacts that hold
//! at *both* ends of its segment.
//!
//! # The rows
//!
//! Each edge-edge principal contact of `X_{i+1}`'s contact formation whose lines are known
//! ([`EdgeEdgeLines`], from the path document of a planned path) gives one row, the
//! contact's own constraint ([`EdgeEdgeLines::evaluate`], the row
//! [`Constraints`](crate::contact::Constraints) stacks for it): the signed distance of the two
//! edges' lines along their common normal `R u × w` (its sign follows that normal, not
//! "apart": the row is an equality), kept when it holds at both ends.
//!
//! Each elementary contact `(c, n)` of `X_{i+1}` (environment frame, `n` from the environment
//! towards the object) gives at most one scalar row, a signed separation (positive: apart):
//!
//! | row | kept when | residual at pose `X = (R, p)` |
//! |---|---|---|
//! | *body point on environment plane* (the EC of an object vertex, edge or face on an environment face) | the object point `q = X_{i+1}⁻¹ c` is on the plane `(n, c)` at `X_i` too | `n·(X q) − n·c` |
//! | *environment point on body plane* (an environment vertex or edge on an object face) | the environment point `c` is on the object plane `(R_{i+1}ᵀ n, q)` at `X_i` too | `m·q − m·(X⁻¹ c)`, `m = R_{i+1}ᵀ n` |
//!
//! "Holds at `X_i`" is within the scene's distance tolerance, `1e-6` of the path's size
//! (the largest distance of a contact point from the object's reference point). A face-face
//! EC passes both tests and gets the first row. A contact the segment makes (absent at `X_i`)
//! or breaks (absent at `X_{i+1}`) gives no row: an approach is not projected onto the contact
//! it is approaching. The EC of an edge-edge contact passes neither test (its point slides
//! along both edges) and gives no row of its own: an edge-edge contact is projected only
//! through its lines, so **an explicit path's edge-edge contacts (no lines) are not
//! projected**. At most [`MAX_ROWS`] rows per segment, the edge-edge rows first, then the
//! ECs' in their order.
//!
//! # The projection (per tick, allocation-free)
//!
//! Every EC row's gradient is the unit wrench of its contact: `j = [a; (x − r) × a]` for a
//! perturbation `δ = [δv; δθ]` in the environment frame about the reference point `r = X o`
//! (`a` the current normal, `x` the current contact point); an edge-edge row's is its
//! constraint's Jacobian moved from the object's origin `p` to `r` (`[a; b + (p − r) × a]`),
//! and the row is left out of a tick where the edges are parallel. Two Gauss–Newton steps on
//! the rows' residuals minus their planned values, interpolated between the ends (`(1 − s) r(X_i) + s
//! r(X_{i+1})`, so that the correction is zero at both planned poses and continuous), each the
//! least-norm step in the metric `|δv|² + L²|δθ|²` (`L` the path's size): a fixed-size 6×6
//! normal matrix, damped by `1e-12` of its trace (the rows of a face-face contact are
//! redundant), solved by Cholesky on the stack. The pose becomes `X ⊕ δ`:
//! `R' = exp(δθ) R`, `r' = r + δv`.
//!
//! The twist is made consistent with the corrected pose: the profile's twist is projected onto
//! the rows' tangent space (least-norm in the same metric), with the rate at which the
//! interpolated planned residuals change. Planned poses (`u = 0`) are never corrected. The
//! correction is second order in the segment's step (µm for mm-scale steps) and smooth in `u`,
//! so the stated jerk bound ([`super::profile`]) still holds (tested by `smooth_tests`).
//!
//! Cost: about 1750 instructions per projected tick with two rows (callgrind on the
//! `task_generator_projection` bench, against about 870 for the rest of a tick), and no heap
//! allocation (asserted by that bench with a counting allocator).

use nalgebra::{Matrix6, Point3, Vector3, Vector6};

use super::PathPoint;
use crate::contact::EdgeEdgeLines;
use crate::se3::{Pose, so3};

/// The most rows a segment projects onto (further ECs are ignored).
pub const MAX_ROWS: usize = 16;

/// A contact holds at a planned pose within this fraction of the path's size (the scene's
/// relative distance tolerance).
const HOLDS_RELATIVE: f64 = 1e-6;

/// Damping of the normal matrix, relative to its trace.
const DAMPING_RELATIVE: f64 = 1e-12;

/// Gauss–Newton steps per tick.
const STEPS: usize = 2;

/// The geometry of one row.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Geometry {
    /// `point` (object frame) on the plane `normal·x = offset` (environment frame).
    BodyPointOnEnvironmentPlane {
        point: Point3<f64>,
        normal: Vector3<f64>,
        offset: f64,
    },
    /// `point` (environment frame) on the plane `normal·x = offset` (object frame).
    EnvironmentPointOnBodyPlane {
        point: Point3<f64>,
        normal: Vector3<f64>,
        offset: f64,
    },
    /// The lines of an edge-edge PC meet ([`EdgeEdgeLines::evaluate`]).
    EdgeEdge(EdgeEdgeLines),
}

/// One scalar row (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Row {
    geometry: Geometry,
    /// The residual at `X_i`.
    at_start: f64,
    /// The residual at `X_{i+1}`.
    at_end: f64,
}

const EMPTY_ROW: Row = Row {
    geometry: Geometry::BodyPointOnEnvironmentPlane {
        point: Point3::new(0.0, 0.0, 0.0),
        normal: Vector3::new(0.0, 0.0, 0.0),
        offset: 0.0,
    },
    at_start: 0.0,
    at_end: 0.0,
};

impl Row {
    fn new(geometry: Geometry) -> Self {
        Self {
            geometry,
            ..EMPTY_ROW
        }
    }

    /// The residual at `pose` and its gradient `[a; b]` for a perturbation `[δv; δθ]` in the
    /// environment frame about the point `r` (environment frame); `None` where the row is
    /// undefined (an edge-edge row at parallel edges).
    fn evaluate(&self, pose: &Pose, r: &Point3<f64>) -> Option<(f64, Vector3<f64>, Vector3<f64>)> {
        match self.geometry {
            Geometry::BodyPointOnEnvironmentPlane {
                point,
                normal,
                offset,
            } => {
                let x = pose * point;
                Some((
                    normal.dot(&x.coords) - offset,
                    normal,
                    (x - r).cross(&normal),
                ))
            }
            Geometry::EnvironmentPointOnBodyPlane {
                point,
                normal,
                offset,
            } => {
                let local = pose.inverse_transform_point(&point);
                let a = pose.rotation * normal;
                Some((offset - normal.dot(&local.coords), a, (point - r).cross(&a)))
            }
            Geometry::EdgeEdge(lines) => {
                // The Jacobian is about the object's origin `p`: about `r` its rotation part
                // gains `(p − r) × a`.
                let (residual, j) = lines.evaluate(pose)?;
                let a = Vector3::new(j[0], j[1], j[2]);
                let about_origin = Vector3::new(j[3], j[4], j[5]);
                let p = pose.translation.vector;
                Some((residual, a, about_origin + (p - r.coords).cross(&a)))
            }
        }
    }

    fn residual(&self, pose: &Pose) -> Option<f64> {
        self.evaluate(pose, &Point3::origin()).map(|e| e.0)
    }
}

/// The contact rows of one segment and the metric length of its steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Manifold {
    rows: [Row; MAX_ROWS],
    count: usize,
    /// `L` (m): the metric's length, the path's size.
    length: f64,
}

impl Default for Manifold {
    fn default() -> Self {
        Self::EMPTY
    }
}

/// The size of a path: the largest distance of a contact point from the object's reference
/// point (`o`, object frame) over all its poses; `fallback` when no contact is away from it.
pub(super) fn path_size(path: &[PathPoint], o: &Point3<f64>, fallback: f64) -> f64 {
    let size = path
        .iter()
        .flat_map(|p| {
            let r = p.pose * *o;
            p.contacts.iter().map(move |ec| (ec.point - r).norm())
        })
        .fold(0.0f64, f64::max);
    if size > 0.0 { size } else { fallback }
}

/// The two readings of each elementary contact of `p` (a body point on the environment's
/// plane, an environment point on the body's plane), built at `p`'s pose.
fn contact_geometries(p: &PathPoint) -> impl Iterator<Item = [Geometry; 2]> + '_ {
    p.contacts.iter().map(|ec| {
        let n = ec.normal.into_inner();
        let q = p.pose.inverse_transform_point(&ec.point);
        let m_body = p.pose.rotation.inverse_transform_vector(&n);
        [
            Geometry::BodyPointOnEnvironmentPlane {
                point: q,
                normal: n,
                offset: n.dot(&ec.point.coords),
            },
            Geometry::EnvironmentPointOnBodyPlane {
                point: ec.point,
                normal: m_body,
                offset: m_body.dot(&q.coords),
            },
        ]
    })
}

/// The distance (m) under which an elementary contact counts as holding on a path of `size`
/// (see [`keeps_contacts`]).
pub(super) fn holds_tolerance(size: f64) -> f64 {
    HOLDS_RELATIVE * size
}

/// Whether the motion `a → b` keeps every elementary contact of `a` (each still holds at
/// `b`, to [`HOLDS_RELATIVE`] of `size`): `b`'s CF then only adds contacts to `a`'s, and the
/// motion lies in `a`'s manifold, so `a`'s subspaces can carry it (a pose-controlled
/// approach). A motion that lifts a contact (a face tipping onto its edge) does not.
pub(super) fn keeps_contacts(a: &PathPoint, b: &PathPoint, size: f64) -> bool {
    let tol = HOLDS_RELATIVE * size;
    contact_geometries(a).all(|readings| {
        readings.into_iter().any(|geometry| {
            Row::new(geometry)
                .residual(&b.pose)
                .is_some_and(|r| r.abs() <= tol)
        })
    })
}

impl Manifold {
    /// No rows: the pose is not corrected.
    pub(super) const EMPTY: Self = Self {
        rows: [EMPTY_ROW; MAX_ROWS],
        count: 0,
        length: 1.0,
    };

    /// The rows of the segment `a → b` (see the module docs); `size` from [`path_size`],
    /// `lines` the edge-edge lines of `b`'s contact formation.
    pub(super) fn between(
        a: &PathPoint,
        b: &PathPoint,
        size: f64,
        lines: &[EdgeEdgeLines],
    ) -> Self {
        let mut m = Self {
            length: size,
            ..Self::EMPTY
        };
        let tol = HOLDS_RELATIVE * size;
        let ec_rows = contact_geometries(b);
        let line_rows = lines
            .iter()
            .map(|l| [Geometry::EdgeEdge(*l), Geometry::EdgeEdge(*l)]);
        for candidates in line_rows.chain(ec_rows) {
            if m.count == MAX_ROWS {
                break;
            }
            let kept = candidates.into_iter().find_map(|geometry| {
                let row = Row::new(geometry);
                let (at_start, at_end) = (row.residual(&a.pose)?, row.residual(&b.pose)?);
                (at_start.abs() <= tol && at_end.abs() <= tol).then_some(Row {
                    at_start,
                    at_end,
                    ..row
                })
            });
            if let Some(row) = kept {
                m.rows[m.count] = row;
                m.count += 1;
            }
        }
        m
    }

    /// Projects the interpolated `pose` (at profile position `s`, rate `ds_dt` = `ds/dt`,
    /// 1/s) and its twist (`linear` at `pose * o`, `angular`, environment frame) onto the rows:
    /// returns the corrected pose and twist (linear at the corrected pose's reference point).
    pub(super) fn project(
        &self,
        pose: Pose,
        o: &Point3<f64>,
        s: f64,
        ds_dt: f64,
        linear: Vector3<f64>,
        angular: Vector3<f64>,
    ) -> (Pose, Vector3<f64>, Vector3<f64>) {
        if self.count == 0 {
            return (pose, linear, angular);
        }
        let rows = &self.rows[..self.count];
        let l = self.length;
        let twist = Vector6::new(
            linear.x,
            linear.y,
            linear.z,
            l * angular.x,
            l * angular.y,
            l * angular.z,
        );
        let mut pose = pose;
        let mut tangent = twist;
        for step in 0..STEPS {
            let r = pose * *o;
            let mut normal = Matrix6::zeros();
            let mut gradient = Vector6::zeros();
            let mut rate = Vector6::zeros();
            for row in rows {
                let Some((residual, a, b)) = row.evaluate(&pose, &r) else {
                    continue;
                };
                let target = row.at_start + s * (row.at_end - row.at_start);
                let j = Vector6::new(a.x, a.y, a.z, b.x / l, b.y / l, b.z / l);
                normal.ger(1.0, &j, &j, 1.0);
                gradient += j * (residual - target);
                if step + 1 == STEPS {
                    let target_rate = ds_dt * (row.at_end - row.at_start);
                    rate += j * (j.dot(&twist) - target_rate);
                }
            }
            let damping = DAMPING_RELATIVE * normal.trace();
            normal += Matrix6::identity() * damping;
            let Some(cholesky) = normal.cholesky() else {
                return (pose, linear, angular);
            };
            let delta = -cholesky.solve(&gradient);
            if step + 1 == STEPS {
                tangent = twist - cholesky.solve(&rate);
            }
            let dv = Vector3::new(delta[0], delta[1], delta[2]);
            let dth = Vector3::new(delta[3], delta[4], delta[5]) / l;
            let turn = so3::exp(&dth);
            let rotation = turn * pose.rotation;
            // The reference point moves by δv; the origin turns about it.
            let origin = r + dv + turn * (pose.translation.vector - r.coords);
            pose = Pose::from_parts(origin.coords.into(), rotation);
        }
        (
            pose,
            Vector3::new(tangent[0], tangent[1], tangent[2]),
            Vector3::new(tangent[3], tangent[4], tangent[5]) / l,
        )
    }
}
