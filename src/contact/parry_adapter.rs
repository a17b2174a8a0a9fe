//! The one place that talks to `parry3d-f64` (DESIGN.md §10): parry ≥ 0.26 uses glam types,
//! the rest of cfplan speaks nalgebra. Everything here converts at the boundary.
//!
//! Only two parry services are used by the penetration test:
//! * an *oriented* triangle mesh ([`TriMeshFlags::ORIENTED`]), whose vertex/edge/face
//!   pseudo-normals make point projection report reliably whether a point is inside a closed,
//!   outward-oriented (possibly non-convex) mesh, together with the distance to its surface;
//! * the mesh's bounding-volume hierarchy, to find the triangles near a segment.

use nalgebra::Point3;
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::math::Vector;
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::{TriMesh, TriMeshFlags};

fn to_parry(p: &Point3<f64>) -> Vector {
    Vector::new(p.x, p.y, p.z)
}

/// A closed, outward-oriented triangle mesh with inside/outside point queries.
#[derive(Clone)]
pub(crate) struct OrientedMesh {
    mesh: TriMesh,
}

impl std::fmt::Debug for OrientedMesh {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("OrientedMesh")
            .field("triangles", &self.mesh.indices().len())
            .finish()
    }
}

impl OrientedMesh {
    /// Builds the mesh (local coordinates). `Err` carries parry's reason (e.g. no triangles).
    pub(crate) fn new(vertices: &[Point3<f64>], triangles: Vec<[u32; 3]>) -> Result<Self, String> {
        let verts = vertices.iter().map(to_parry).collect();
        TriMesh::with_flags(verts, triangles, TriMeshFlags::ORIENTED)
            .map(|mesh| Self { mesh })
            .map_err(|e| e.to_string())
    }

    /// How deep `p` (local coordinates) lies inside the solid: its distance to the surface when
    /// inside, 0 when outside or on the surface.
    pub(crate) fn depth_inside(&self, p: &Point3<f64>) -> f64 {
        let q = to_parry(p);
        let proj = self.mesh.project_local_point(q, false);
        if proj.is_inside {
            (proj.point - q).length()
        } else {
            0.0
        }
    }

    /// Indices of the triangles whose bounding boxes meet the box `[lo, hi]` (local
    /// coordinates), through the mesh's BVH.
    /// The triangles are written into `out` (cleared first), which keeps its allocation.
    pub(crate) fn triangles_near_into(
        &self,
        lo: &Point3<f64>,
        hi: &Point3<f64>,
        out: &mut Vec<u32>,
    ) {
        let aabb = Aabb::new(to_parry(lo), to_parry(hi));
        out.clear();
        out.extend(self.mesh.bvh().intersect_aabb(&aabb));
    }
}
