//! The intersection of half-spaces as a [`ConvexPolyhedron`]: vertex enumeration by triples of
//! planes, duplicates merged, redundant faces dropped, emptiness, unboundedness and flatness
//! detected.

use nalgebra::Vector3;

use super::checks::{finite, finite_vec, size_scale};
use super::{ConvexPolyhedron, REL_TOL};
use crate::geometry::GeometryError;

impl ConvexPolyhedron {
    /// The polyhedron `{x : nᵢ·x ≤ offsets[i]}`; normals need not be unit (each row is scaled
    /// to a unit normal together with its offset). The vertices are enumerated (intersections of
    /// three planes that satisfy all half-spaces); duplicate half-spaces are merged and
    /// redundant ones (touching the polyhedron in fewer than 3 vertices) are dropped, so the
    /// returned faces may be fewer than the inputs (their order is kept).
    ///
    /// Cost `O(m⁴)` for `m` half-spaces: meant for up to a few hundred faces.
    ///
    /// # Errors
    /// Length mismatch, fewer than 4 half-spaces, a zero or non-finite normal, a non-finite
    /// offset; [`GeometryError::Empty`], [`GeometryError::Unbounded`], [`GeometryError::Flat`].
    pub fn from_halfspaces(
        normals: &[Vector3<f64>],
        offsets: &[f64],
    ) -> Result<Self, GeometryError> {
        if normals.len() != offsets.len() {
            return Err(GeometryError::LengthMismatch {
                what: "normals against offsets".into(),
                left: normals.len(),
                right: offsets.len(),
            });
        }
        if normals.len() < 4 {
            return Err(GeometryError::TooFewFaces {
                what: "from_halfspaces".into(),
                got: normals.len(),
                min: 4,
            });
        }
        let mut unit = Vec::with_capacity(normals.len());
        let mut offs = Vec::with_capacity(normals.len());
        for (i, (n, b)) in normals.iter().zip(offsets).enumerate() {
            finite_vec(&format!("normal {i}"), n)?;
            finite(&format!("offset {i}"), *b)?;
            let len = n.norm();
            if len < 1e-12 {
                return Err(GeometryError::ZeroNormal { index: i });
            }
            unit.push(n / len);
            offs.push(b / len);
        }
        Self::from_unit_halfspaces(unit, offs, "from_halfspaces")
    }

    /// Core of [`ConvexPolyhedron::from_halfspaces`] for checked unit normals.
    pub(super) fn from_unit_halfspaces(
        normals: Vec<Vector3<f64>>,
        offsets: Vec<f64>,
        what: &str,
    ) -> Result<Self, GeometryError> {
        let m = normals.len();
        let scale = size_scale(offsets.iter().copied());
        let tol = REL_TOL * scale;
        // Merge duplicates (same unit normal and offset).
        let mut planes: Vec<(Vector3<f64>, f64)> = Vec::with_capacity(m + 6);
        for (n, b) in normals.iter().zip(&offsets) {
            if !planes
                .iter()
                .any(|(q, c)| (q - n).norm() < 1e-12 && (c - b).abs() < tol)
            {
                planes.push((*n, *b));
            }
        }
        let own = planes.len();
        // An artificial box far away detects unboundedness: a bounded polyhedron never
        // touches it.
        let big = 1e6 * scale;
        for sign in [1.0, -1.0] {
            for i in 0..3 {
                let mut n = Vector3::zeros();
                n[i] = sign;
                planes.push((n, big));
            }
        }
        let vertices = enumerate_vertices(&planes, tol);
        if vertices.is_empty() {
            return Err(GeometryError::Empty { faces: m });
        }
        let extent = vertices.iter().map(|v| v.amax()).fold(0.0, f64::max);
        if extent > 0.5 * big {
            return Err(GeometryError::Unbounded { faces: m, extent });
        }
        planes.truncate(own);
        // Keep faces that carry a 2-D facet (at least 3 vertices).
        let vtol = 10.0 * tol;
        let (normals, offsets): (Vec<_>, Vec<_>) = planes
            .into_iter()
            .filter(|(n, b)| {
                vertices
                    .iter()
                    .filter(|v| (n.dot(v) - b).abs() <= vtol)
                    .count()
                    >= 3
            })
            .unzip();
        let centroid = vertices.iter().sum::<Vector3<f64>>() / vertices.len() as f64;
        let thickness = normals
            .iter()
            .zip(&offsets)
            .map(|(n, b)| b - n.dot(&centroid))
            .fold(f64::INFINITY, f64::min);
        if normals.len() < 4 || thickness.is_nan() || thickness <= 1e3 * tol {
            return Err(GeometryError::Flat {
                what: what.into(),
                thickness: thickness.max(0.0),
            });
        }
        Self::assemble(normals, offsets, vertices)
    }
}

/// Every intersection point of three planes that satisfies all planes within `tol`,
/// deduplicated.
fn enumerate_vertices(planes: &[(Vector3<f64>, f64)], tol: f64) -> Vec<Vector3<f64>> {
    let m = planes.len();
    let mut out: Vec<Vector3<f64>> = Vec::new();
    for i in 0..m {
        for j in i + 1..m {
            let nij = planes[i].0.cross(&planes[j].0);
            if nij.norm() < 1e-10 {
                continue;
            }
            for k in j + 1..m {
                let det = nij.dot(&planes[k].0);
                if det.abs() < 1e-10 {
                    continue;
                }
                let (ni, bi) = planes[i];
                let (nj, bj) = planes[j];
                let (nk, bk) = planes[k];
                // Cramer's rule in vector form.
                let x = (nj.cross(&nk) * bi + nk.cross(&ni) * bj + nij * bk) / det;
                if planes.iter().all(|(n, b)| n.dot(&x) <= b + tol)
                    && !out.iter().any(|v| (v - x).norm() <= 10.0 * tol)
                {
                    out.push(x);
                }
            }
        }
    }
    out
}
