//! The convex hull of a point cloud as a [`ConvexPolyhedron`]: parry builds the hull
//! triangles, coplanar triangles are merged into one face, and the faces go through the
//! half-space intersection for the vertices.

use nalgebra::{Matrix3, Vector3};

use super::checks::{finite_vec, size_scale};
use super::{ConvexPolyhedron, REL_TOL};
use crate::geometry::parry_bridge;
use crate::geometry::GeometryError;

impl ConvexPolyhedron {
    /// The convex hull of `points` (m), computed by parry; coplanar hull triangles are merged
    /// into one face, points inside faces or edges are dropped from the vertices.
    ///
    /// # Errors
    /// Fewer than 4 points ([`GeometryError::TooFewPoints`]), non-finite coordinates, points in
    /// one plane or on one line ([`GeometryError::Flat`]: smallest singular value of the centred
    /// points below `1e-9` times the largest), or a parry failure.
    pub fn convex_hull(points: &[Vector3<f64>]) -> Result<Self, GeometryError> {
        let planes = HullPlanes::of(points)?;
        Self::from_unit_halfspaces(planes.normals, planes.offsets, "convex hull")
    }
}

/// The facet planes of the convex hull of a point cloud: parry's hull triangles with coplanar
/// ones merged, every offset the exact support value `max_p n·p` over the hull points (so every
/// input point satisfies every plane in floating point).
pub(super) struct HullPlanes {
    /// The hull's vertices (m): the input points parry kept.
    pub points: Vec<Vector3<f64>>,
    /// Unit outward normals, one per facet.
    pub normals: Vec<Vector3<f64>>,
    /// Offsets (m), one per facet.
    pub offsets: Vec<f64>,
}

impl HullPlanes {
    /// The planes of the hull of `points`, with the checks of
    /// [`ConvexPolyhedron::convex_hull`].
    pub(super) fn of(points: &[Vector3<f64>]) -> Result<Self, GeometryError> {
        if points.len() < 4 {
            return Err(GeometryError::TooFewPoints { got: points.len() });
        }
        for (i, p) in points.iter().enumerate() {
            finite_vec(&format!("point {i}"), p)?;
        }
        let thickness = point_thickness(points);
        let spread = points
            .iter()
            .map(|p| (p - points[0]).norm())
            .fold(0.0, f64::max);
        if thickness.is_nan() || thickness <= 1e-9 * spread {
            return Err(GeometryError::Flat {
                what: "convex hull".into(),
                thickness,
            });
        }
        let (hull_points, triangles) = parry_bridge::convex_hull(points)?;
        let centroid = hull_points.iter().sum::<Vector3<f64>>() / hull_points.len() as f64;
        let scale = size_scale(hull_points.iter().map(|p| p.norm()));
        let tol = REL_TOL * scale;
        // Planes of the hull triangles, merged when coplanar.
        let mut normals: Vec<Vector3<f64>> = Vec::new();
        let mut offsets: Vec<f64> = Vec::new();
        for tri in &triangles {
            let [a, b, c] = tri.map(|i| hull_points[i as usize]);
            let cross = (b - a).cross(&(c - a));
            let area2 = cross.norm();
            if area2 <= 1e-14 * scale * scale {
                continue; // a sliver triangle: its plane is ill-defined and covered by others
            }
            let mut n = cross / area2;
            if n.dot(&(a - centroid)) < 0.0 {
                n = -n;
            }
            let off = n.dot(&a);
            let known = normals
                .iter()
                .zip(&offsets)
                .any(|(m, o)| (m - n).norm() < 1e-7 && (o - off).abs() < 1e2 * tol);
            if !known {
                normals.push(n);
                offsets.push(off);
            }
        }
        // Make every hull point satisfy every plane exactly (merging may move a plane by ~tol).
        for (n, b) in normals.iter().zip(offsets.iter_mut()) {
            *b = support(&hull_points, n);
        }
        Ok(Self {
            points: hull_points,
            normals,
            offsets,
        })
    }
}

/// The support value `max_p n·p` of `points` in direction `n` (m for unit `n`).
pub(super) fn support(points: &[Vector3<f64>], n: &Vector3<f64>) -> f64 {
    points
        .iter()
        .map(|p| n.dot(p))
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Smallest singular value of the centred point cloud divided by `sqrt(n)` (m): the RMS
/// thickness in the thinnest direction.
fn point_thickness(points: &[Vector3<f64>]) -> f64 {
    let eig = covariance(points).symmetric_eigenvalues();
    eig.min().max(0.0).sqrt()
}

/// The covariance `Σ (p − c)(p − c)ᵀ / n` of the points about their centroid `c` (m²).
pub(super) fn covariance(points: &[Vector3<f64>]) -> Matrix3<f64> {
    let n = points.len() as f64;
    let c = points.iter().sum::<Vector3<f64>>() / n;
    let mut cov = Matrix3::zeros();
    for p in points {
        let d = p - c;
        cov += d * d.transpose();
    }
    cov / n
}
