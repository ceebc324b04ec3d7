//! The one boundary with parry3d-f64: conversions between nalgebra (`Vector3<f64>`,
//! [`Pose<f64>`]) and parry's glam types (`DVec3`, `DQuat`, `DPose3`), parry's convex hull, and
//! its GJK/EPA contact query. Nothing else in the crate names a parry or glam type.

use super::error::GeometryError;
use crate::spatial::Pose;
use nalgebra::{Matrix3, Vector3};
use parry3d_f64::math::{Mat3 as GMat3, Pose as GPose, Rot3 as GQuat, Vector as GVec3};
use parry3d_f64::shape::ConvexPolyhedron as ParryPolyhedron;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Arc;

fn to_glam(v: &Vector3<f64>) -> GVec3 {
    GVec3::new(v.x, v.y, v.z)
}

fn from_glam(v: GVec3) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

fn rotation_to_glam(r: &Matrix3<f64>) -> GQuat {
    let cols = GMat3::from_cols(
        to_glam(&r.column(0).into_owned()),
        to_glam(&r.column(1).into_owned()),
        to_glam(&r.column(2).into_owned()),
    );
    GQuat::from_mat3(&cols).normalize()
}

fn pose_to_glam(p: &Pose<f64>) -> GPose {
    GPose::from_parts(to_glam(&p.translation), rotation_to_glam(&p.rotation))
}

/// parry's convex polyhedron of a [`ConvexPolyhedron`](super::ConvexPolyhedron)'s vertices,
/// shared (cheap to clone), with the rigid placement of those vertices in the polyhedron's
/// frame (identity, except after [`ConvexPolyhedron::transformed`](super::ConvexPolyhedron::transformed)).
#[derive(Clone)]
pub(crate) struct ParryHull {
    shape: Arc<ParryPolyhedron>,
    offset: Pose<f64>,
}

impl std::fmt::Debug for ParryHull {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ParryHull")
            .field("points", &self.shape.points().len())
            .field("offset", &self.offset)
            .finish()
    }
}

impl ParryHull {
    /// parry's polyhedron of the convex hull of `vertices` (m).
    pub(crate) fn from_vertices(vertices: &[Vector3<f64>]) -> Result<Self, GeometryError> {
        let pts: Vec<GVec3> = vertices.iter().map(to_glam).collect();
        let shape = catch_unwind(AssertUnwindSafe(|| ParryPolyhedron::from_convex_hull(&pts)))
            .map_err(|_| GeometryError::HullFailed {
                reason: "parry panicked while building the polyhedron".into(),
            })?
            .ok_or_else(|| GeometryError::HullFailed {
                reason: "parry found no valid convex polyhedron".into(),
            })?;
        Ok(Self {
            shape: Arc::new(shape),
            offset: Pose::identity(),
        })
    }

    /// The point of the solid hull nearest to `point` (both in the hull's frame, m); `point`
    /// itself when it is inside.
    pub(crate) fn nearest_point(&self, point: &Vector3<f64>) -> Vector3<f64> {
        use parry3d_f64::query::PointQuery;
        let projection =
            self.shape
                .project_point(&pose_to_glam(&self.offset), to_glam(point), true);
        from_glam(projection.point)
    }

    /// The hull's volume (m³).
    pub(crate) fn volume(&self) -> f64 {
        use parry3d_f64::shape::Shape;
        self.shape.mass_properties(1.0).mass()
    }

    /// The same shape moved by `pose` (composed with its current offset).
    pub(crate) fn placed(&self, pose: &Pose<f64>) -> Self {
        Self {
            shape: Arc::clone(&self.shape),
            offset: pose.compose(&self.offset),
        }
    }
}

/// Hull points (m) and outward triangles (indices into the points).
pub(crate) type TriangulatedHull = (Vec<Vector3<f64>>, Vec<[u32; 3]>);

/// A GJK/EPA answer in world coordinates.
pub(crate) struct RawContact {
    /// Witness on `a` (m).
    pub point_a: Vector3<f64>,
    /// Witness on `b` (m).
    pub point_b: Vector3<f64>,
    /// Normal from `a` towards `b`.
    pub normal: Vector3<f64>,
    /// Signed distance (m), negative on overlap.
    pub distance: f64,
}

/// The triangulated convex hull of `points` by parry: hull points (m) and outward triangles.
pub(crate) fn convex_hull(points: &[Vector3<f64>]) -> Result<TriangulatedHull, GeometryError> {
    let pts: Vec<GVec3> = points.iter().map(to_glam).collect();
    let result = catch_unwind(AssertUnwindSafe(|| {
        parry3d_f64::transformation::try_convex_hull(&pts)
    }))
    .map_err(|_| GeometryError::HullFailed {
        reason: "parry panicked in its convex hull".into(),
    })?
    .map_err(|e| GeometryError::HullFailed {
        reason: format!("{e:?}"),
    })?;
    let (hull, triangles) = result;
    Ok((hull.into_iter().map(from_glam).collect(), triangles))
}

/// GJK (EPA on overlap) between two placed hulls, in world coordinates; `None` if parry gives
/// no answer.
pub(crate) fn contact(
    a: &ParryHull,
    pose_a: &Pose<f64>,
    b: &ParryHull,
    pose_b: &Pose<f64>,
) -> Option<RawContact> {
    let pa = pose_to_glam(&pose_a.compose(&a.offset));
    let pb = pose_to_glam(&pose_b.compose(&b.offset));
    let c = catch_unwind(AssertUnwindSafe(|| {
        parry3d_f64::query::contact(&pa, a.shape.as_ref(), &pb, b.shape.as_ref(), f64::MAX)
    }))
    .ok()?
    .ok()??;
    Some(RawContact {
        point_a: from_glam(c.point1),
        point_b: from_glam(c.point2),
        normal: from_glam(c.normal1),
        distance: c.dist,
    })
}
