//! The exact geometric tests of one pair of features (step 1 of classification), shared with
//! the feasibility checks. Every test works in the environment frame on [`Placed`] bodies and
//! takes the scene's distance tolerance `tol` (m).

use nalgebra::Point3;

use crate::contact::area::{AreaShape, edge_face_area, face_face_area};
use crate::contact::scene::{Placed, is_contact_edge};
use crate::geometry::{
    PlaneFrame, closest_points_of_lines, locate_in_polygon, point_segment_distance,
};

use super::result::PcFailure;

/// Where a point of a face's plane lies relative to the face.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Location {
    Outside,
    Boundary,
    Interior,
}

/// Where `p` (projected on the plane of face `f` of `body`) lies: outside the closed polygon,
/// within `tol` of a *feature* boundary edge, or interior (flat edges are interior).
pub(crate) fn face_location(p: &Point3<f64>, body: &Placed, f: usize, tol: f64) -> Location {
    // Plane coordinates about the environment origin (the projection is along the normal, so
    // the origin of the 2-D frame does not matter).
    let frame = PlaneFrame::new(Point3::origin(), &body.normal[f]);
    let p2 = frame.to2(p);
    let face = &body.model.faces()[f];
    let ring = face.vertices().iter().map(|&v| frame.to2(&body.pos[v]));
    if !locate_in_polygon(&p2, ring).within(tol) {
        return Location::Outside;
    }
    let feature_near = face
        .edges()
        .iter()
        .filter(|&&e| is_contact_edge(body.model, e))
        .map(|&e| {
            let (a, b) = body.edge_points(e);
            point_segment_distance(&p2, &frame.to2(&a), &frame.to2(&b))
        })
        .fold(f64::INFINITY, f64::min);
    if feature_near <= tol {
        Location::Boundary
    } else {
        Location::Interior
    }
}

/// A vertex on the interior of a face: within `tol` of its plane and interior to its polygon.
pub(crate) fn vertex_on_face(
    p: &Point3<f64>,
    body: &Placed,
    f: usize,
    tol: f64,
) -> Result<(), PcFailure> {
    let d = body.plane_distance(f, p);
    if d.abs() > tol || d.is_nan() {
        return Err(PcFailure::OffPlane { distance: d });
    }
    match face_location(p, body, f, tol) {
        Location::Interior => Ok(()),
        Location::Boundary => Err(PcFailure::OnFaceBoundary),
        Location::Outside => Err(PcFailure::OutsideFace),
    }
}

/// A vertex on the interior of a segment (farther than `tol` from its end points).
pub(crate) fn vertex_on_edge(
    p: &Point3<f64>,
    (a, b): (Point3<f64>, Point3<f64>),
    tol: f64,
) -> bool {
    let d = b - a;
    let l = d.norm();
    if l <= 2.0 * tol {
        return false;
    }
    let u = d / l;
    let t = (p - a).dot(&u);
    t > tol && t < l - tol && (p - (a + u * t)).norm() <= tol
}

/// An edge on a face: both end points within `tol` of the plane and a piece longer than `tol`
/// inside the face, interior to it.
pub(crate) fn edge_on_face(
    (a, b): (Point3<f64>, Point3<f64>),
    body: &Placed,
    f: usize,
    tol: f64,
) -> Result<(), PcFailure> {
    for p in [a, b] {
        let d = body.plane_distance(f, &p);
        if d.abs() > tol || d.is_nan() {
            return Err(PcFailure::OffPlane { distance: d });
        }
    }
    let area = edge_face_area((a, b), &body.face_points(f), &body.normal[f], tol)
        .map_err(|_| PcFailure::NoOverlap)?;
    let pieces = match area.shape {
        AreaShape::Segments(s) => s,
        _ => return Err(PcFailure::NoOverlap),
    };
    for [p, q] in pieces {
        if (q - p).norm() <= tol {
            continue;
        }
        for s in [0.25, 0.5, 0.75] {
            let m = p + (q - p) * s;
            if face_location(&m, body, f, tol) == Location::Interior {
                return Ok(());
            }
        }
    }
    Err(PcFailure::NoOverlap)
}

/// Face `fa` of `a` on face `fb` of `b`: the normals face each other, every vertex of `fa` is
/// within `tol` of `fb`'s plane (which makes the normals anti-parallel to within about
/// `2·tol / width`), and the polygons overlap with positive area.
///
/// No separate angle tolerance is applied: it would have to be at least the angle the vertex
/// test admits, or a face all of whose vertices touch the plane would fall apart into edge-face
/// contacts of its edges.
pub(crate) fn face_on_face(
    a: &Placed,
    fa: usize,
    b: &Placed,
    fb: usize,
    tol: f64,
) -> Result<(), PcFailure> {
    let c = -a.normal[fa].dot(&b.normal[fb]);
    if c.is_nan() || c <= 0.0 {
        return Err(PcFailure::NotAntiParallel {
            angle: c.clamp(-1.0, 1.0).acos(),
        });
    }
    faces_overlap(a, fa, b, fb, tol)
}

/// Whether [`face_on_face`] holds, without the failure's details (the pair search asks this
/// of many pairs; the angle of the failure costs an `acos`).
pub(crate) fn faces_touch(a: &Placed, fa: usize, b: &Placed, fb: usize, tol: f64) -> bool {
    -a.normal[fa].dot(&b.normal[fb]) > 0.0 && faces_overlap(a, fa, b, fb, tol).is_ok()
}

/// The rest of [`face_on_face`] once the normals face each other: every vertex of `fa` within
/// `tol` of `fb`'s plane, and the polygons overlapping with positive area.
fn faces_overlap(a: &Placed, fa: usize, b: &Placed, fb: usize, tol: f64) -> Result<(), PcFailure> {
    // The plane test first, without collecting the face's points (most pairs fail it).
    for &v in a.model.faces()[fa].vertices() {
        let d = b.plane_distance(fb, &a.pos[v]);
        if d.abs() > tol || d.is_nan() {
            return Err(PcFailure::OffPlane { distance: d });
        }
    }
    match face_face_area(&a.face_points(fa), &b.face_points(fb), &b.normal[fb], tol) {
        Ok(area) if !area.is_empty() && area.area() > 0.0 => Ok(()),
        _ => Err(PcFailure::NoOverlap),
    }
}

/// Two non-parallel edges crossing within `tol`, strictly inside both.
pub(crate) fn edge_edge(
    (a0, a1): (Point3<f64>, Point3<f64>),
    (b0, b1): (Point3<f64>, Point3<f64>),
    tol: f64,
    angle: f64,
) -> Result<(), PcFailure> {
    let (d1, d2) = (a1 - a0, b1 - b0);
    let (l1, l2) = (d1.norm(), d2.norm());
    if l1 == 0.0 || l2 == 0.0 || !(l1.is_finite() && l2.is_finite()) {
        return Err(PcFailure::NotAFeature);
    }
    let (u, w) = (d1 / l1, d2 / l2);
    // The scene's angle tolerance decides parallelism here (a semantic tolerance: touching
    // parallel edges are a degenerate contact), not the kernel's numerical guard.
    let Some(pair) = closest_points_of_lines(&a0, &u, &b0, &w, angle.sin()) else {
        return Err(PcFailure::ParallelEdges);
    };
    let distance = ((a0 - b0).dot(&pair.cross) / pair.cross_norm).abs();
    if distance > tol {
        return Err(PcFailure::EdgesApart { distance });
    }
    // Unit directions: the parameters are arc lengths from a0 and b0.
    let (sp, tp) = (pair.s, pair.t);
    if sp > tol && sp < l1 - tol && tp > tol && tp < l2 - tol {
        Ok(())
    } else {
        Err(PcFailure::CrossingOutside)
    }
}

/// Two (parallel) edges collinear within `tol` and overlapping over more than `tol`.
pub(crate) fn parallel_edges_touch(
    (a0, a1): (Point3<f64>, Point3<f64>),
    (b0, b1): (Point3<f64>, Point3<f64>),
    tol: f64,
) -> bool {
    let d = a1 - a0;
    let l = d.norm();
    if l == 0.0 {
        return false;
    }
    let u = d / l;
    let along = |p: &Point3<f64>| (p - a0).dot(&u);
    let off = |p: &Point3<f64>| (p - a0 - u * along(p)).norm();
    if off(&b0) > tol || off(&b1) > tol {
        return false;
    }
    let (t0, t1) = (along(&b0), along(&b1));
    let (lo, hi) = (t0.min(t1).max(0.0), t0.max(t1).min(l));
    hi - lo > tol
}
