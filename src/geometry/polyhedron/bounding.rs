//! A polyhedron with at most a given number of faces that contains a point cloud: the
//! conservative body of a collision mesh (each face of a body costs one dual variable per grid
//! node in problem (13), so a mesh hull of hundreds of facets is reduced to a budget).
//!
//! Outward construction, by greedy cuts of the largest excess: start from the box over the
//! cloud's principal axes (a tetrahedron for a budget of 4 or 5 faces); then, while the budget
//! allows, take the polyhedron's vertex farthest from the hull and add the supporting plane of
//! the hull orthogonal to the segment from that vertex to its nearest hull point. Every face is
//! a supporting plane of the hull, with its offset the exact support value `max_p n·p`, so every
//! point of the cloud lies inside in floating point and every face touches the hull. The excess
//! is measured, not estimated: the Hausdorff distance between polyhedron and hull is the largest
//! distance of a polyhedron vertex from the hull (the distance to a convex set is convex, so its
//! maximum over the polyhedron is at a vertex).
//!
//! Written here because no Rust crate offers bounded-face outer approximations (parry's convex
//! decomposition splits shapes; it does not bound one hull by few planes).

use nalgebra::{Matrix3, Vector3};

use super::checks::size_scale;
use super::convex_hull::{covariance, support, HullPlanes};
use super::{ConvexPolyhedron, REL_TOL};
use crate::geometry::parry_bridge::ParryHull;
use crate::geometry::GeometryError;

/// Fewest faces of a bounded polyhedron.
const MIN_FACES: usize = 4;

/// A polyhedron that contains a point cloud, with what it adds to the cloud's convex hull.
#[derive(Clone, Debug)]
pub struct BoundingPolyhedron {
    /// The polyhedron: at most the requested number of faces, every input point inside
    /// (`aᵢ·p ≤ bᵢ` exactly in floating point), every face a supporting plane of the hull.
    pub polyhedron: ConvexPolyhedron,
    /// Number of facets of the cloud's exact convex hull (coplanar triangles merged).
    pub hull_faces: usize,
    /// Hausdorff distance between the polyhedron and the hull (m): no point of the polyhedron
    /// is farther than this from the hull; 0 when the hull itself fits the budget.
    pub hausdorff: f64,
    /// `volume(polyhedron) / volume(hull) − 1` (dimensionless, ≥ 0).
    pub volume_excess: f64,
}

impl ConvexPolyhedron {
    /// A convex polyhedron with at most `max_faces` faces that contains every point of
    /// `points` (m): the hull itself when it has at most `max_faces` facets, otherwise the
    /// greedy outward construction of this module.
    ///
    /// # Errors
    /// `max_faces` below 4 ([`GeometryError::TooFewFaces`]); the errors of
    /// [`ConvexPolyhedron::convex_hull`] (fewer than 4 points, non-finite, flat).
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector3;
    /// use toppath::geometry::ConvexPolyhedron;
    ///
    /// // 400 points on a sphere of radius 0.1 m: its hull has hundreds of facets
    /// let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    /// let points: Vec<Vector3<f64>> = (0..400)
    ///     .map(|i| {
    ///         let z = 1.0 - 2.0 * (i as f64 + 0.5) / 400.0;
    ///         let r = (1.0 - z * z).sqrt();
    ///         let a = golden * i as f64;
    ///         0.1 * Vector3::new(r * a.cos(), r * a.sin(), z)
    ///     })
    ///     .collect();
    /// let body = ConvexPolyhedron::bounding(&points, 16).unwrap();
    /// assert!(body.polyhedron.num_faces() <= 16);
    /// assert!(points.iter().all(|p| body.polyhedron.contains(p, 0.0)));
    /// assert!(body.hausdorff < 0.05);
    /// ```
    pub fn bounding(
        points: &[Vector3<f64>],
        max_faces: usize,
    ) -> Result<BoundingPolyhedron, GeometryError> {
        if max_faces < MIN_FACES {
            return Err(GeometryError::TooFewFaces {
                what: "bounding polyhedron".into(),
                got: max_faces,
                min: MIN_FACES,
            });
        }
        let planes = HullPlanes::of(points)?;
        let hull_faces = planes.normals.len();
        if hull_faces <= max_faces {
            let polyhedron =
                Self::from_unit_halfspaces(planes.normals, planes.offsets, "convex hull")?;
            return Ok(BoundingPolyhedron {
                hull_faces: polyhedron.num_faces(),
                polyhedron,
                hausdorff: 0.0,
                volume_excess: 0.0,
            });
        }
        let hull = ParryHull::from_vertices(&planes.points)?;
        let mut cuts = Cuts::start(&planes.points, &hull, max_faces);
        while cuts.faces() < max_faces && cuts.cut_worst(&planes.points, &hull) {}
        let (normals, offsets) = cuts.active_planes();
        let polyhedron = Self::from_unit_halfspaces(normals, offsets, "bounding polyhedron")?;
        let hausdorff = polyhedron
            .vertices()
            .iter()
            .map(|v| (v - hull.nearest_point(v)).norm())
            .fold(0.0, f64::max);
        let volume = ParryHull::from_vertices(polyhedron.vertices())?.volume();
        Ok(BoundingPolyhedron {
            polyhedron,
            hull_faces,
            hausdorff,
            volume_excess: (volume / hull.volume() - 1.0).max(0.0),
        })
    }
}

/// A vertex of the polyhedron being cut, with its distance from the hull (m).
struct Corner {
    at: Vector3<f64>,
    excess: f64,
}

/// The polyhedron of the greedy construction: its planes and its vertices, kept up to date
/// incrementally (a new plane keeps the vertices it does not cut and adds its intersections
/// with pairs of the other planes: `O(m³)` per cut instead of a full enumeration).
struct Cuts {
    normals: Vec<Vector3<f64>>,
    offsets: Vec<f64>,
    corners: Vec<Corner>,
    tol: f64,
}

impl Cuts {
    /// The box over the principal axes of `points`, or for a budget below its 6 faces the
    /// tetrahedron with normals `(±1, ±1, ±1)/√3` (an even number of minus signs) in those axes.
    fn start(points: &[Vector3<f64>], hull: &ParryHull, max_faces: usize) -> Self {
        let axes = principal_axes(points);
        let scale = size_scale(points.iter().map(|p| p.norm()));
        let mut cuts = Self {
            normals: Vec::new(),
            offsets: Vec::new(),
            corners: Vec::new(),
            tol: REL_TOL * scale,
        };
        let directions: Vec<Vector3<f64>> = if max_faces >= 6 {
            axes.column_iter()
                .flat_map(|a| [a.into_owned(), -a.into_owned()])
                .collect()
        } else {
            [
                [1.0, 1.0, 1.0],
                [1.0, -1.0, -1.0],
                [-1.0, 1.0, -1.0],
                [-1.0, -1.0, 1.0],
            ]
            .iter()
            .map(|d| axes * Vector3::from(*d) / 3f64.sqrt())
            .collect()
        };
        for n in directions {
            cuts.offsets.push(support(points, &n));
            cuts.normals.push(n);
        }
        cuts.enumerate(hull);
        cuts
    }

    /// Number of planes that carry a facet (at least 3 vertices on them).
    fn faces(&self) -> usize {
        (0..self.normals.len())
            .filter(|&i| self.on_plane(i) >= 3)
            .count()
    }

    fn on_plane(&self, i: usize) -> usize {
        let vtol = 10.0 * self.tol;
        self.corners
            .iter()
            .filter(|c| (self.normals[i].dot(&c.at) - self.offsets[i]).abs() <= vtol)
            .count()
    }

    /// The planes that carry a facet.
    fn active_planes(&self) -> (Vec<Vector3<f64>>, Vec<f64>) {
        (0..self.normals.len())
            .filter(|&i| self.on_plane(i) >= 3)
            .map(|i| (self.normals[i], self.offsets[i]))
            .unzip()
    }

    /// Every vertex of the current planes, by triples (the start only: 4 or 6 planes).
    fn enumerate(&mut self, hull: &ParryHull) {
        let m = self.normals.len();
        for i in 0..m {
            for j in i + 1..m {
                for k in j + 1..m {
                    self.add_corner(i, j, k, hull);
                }
            }
        }
    }

    /// The intersection of planes `i`, `j`, `k`, kept when it satisfies every plane and is new.
    fn add_corner(&mut self, i: usize, j: usize, k: usize, hull: &ParryHull) {
        let (ni, nj, nk) = (self.normals[i], self.normals[j], self.normals[k]);
        let nij = ni.cross(&nj);
        let det = nij.dot(&nk);
        if nij.norm() < 1e-10 || det.abs() < 1e-10 {
            return;
        }
        // Cramer's rule in vector form.
        let x = (nj.cross(&nk) * self.offsets[i]
            + nk.cross(&ni) * self.offsets[j]
            + nij * self.offsets[k])
            / det;
        let inside = self
            .normals
            .iter()
            .zip(&self.offsets)
            .all(|(n, b)| n.dot(&x) <= b + self.tol);
        let known = self
            .corners
            .iter()
            .any(|c| (c.at - x).norm() <= 10.0 * self.tol);
        if inside && !known {
            let excess = (x - hull.nearest_point(&x)).norm();
            self.corners.push(Corner { at: x, excess });
        }
    }

    /// Cuts off the vertex farthest from the hull by the hull's supporting plane orthogonal to
    /// its nearest-point segment; `false` when every vertex is on the hull already.
    fn cut_worst(&mut self, points: &[Vector3<f64>], hull: &ParryHull) -> bool {
        let Some(worst) = self
            .corners
            .iter()
            .max_by(|a, b| a.excess.total_cmp(&b.excess))
        else {
            return false;
        };
        if worst.excess <= 1e3 * self.tol {
            return false;
        }
        let n = (worst.at - hull.nearest_point(&worst.at)) / worst.excess;
        let b = support(points, &n);
        let m = self.normals.len();
        self.normals.push(n);
        self.offsets.push(b);
        let tol = self.tol;
        self.corners.retain(|c| n.dot(&c.at) <= b + tol);
        for i in 0..m {
            for j in i + 1..m {
                self.add_corner(i, j, m, hull);
            }
        }
        true
    }
}

/// The eigenvectors of the covariance of `points` (columns, orthonormal).
fn principal_axes(points: &[Vector3<f64>]) -> Matrix3<f64> {
    covariance(points).symmetric_eigen().eigenvectors
}
