//! Convex polyhedra in H-form `{x : aᵢ·x ≤ bᵢ}` (unit outward normals `aᵢ`, offsets `bᵢ` in m)
//! together with their vertices.
//!
//! The H-form is what the dual collision constraints of eq. (12) use (one multiplier per face);
//! the vertices are what GJK distances (through parry) and plots use. Every constructor checks
//! its input and returns a [`GeometryError`] for degenerate input (non-finite, non-positive
//! sizes, flat, empty, unbounded, too few faces).
//!
//! Placing a polyhedron given in frame `{p}` at rotation `R` and translation `r` gives
//! `A_w = A_p Rᵀ` and `b_w = b_p + A_w r` (paper eq. 8): row by row `n_w = R n`,
//! `b_w = b + n_w·r` ([`ConvexPolyhedron::world_halfspaces`]).
//!
//! | file | what |
//! |---|---|
//! | `mod.rs` | the type, its invariants, queries and H-form transforms |
//! | `primitives.rs` | boxes, tubes (inscribed and circumscribed prisms), spheres, cylinders and capsules from plain sizes; [`PrimitiveResolution`] |
//! | `convex_hull.rs` | [`ConvexPolyhedron::convex_hull`] of points (parry), coplanar triangles merged into faces |
//! | `bounding.rs` | [`ConvexPolyhedron::bounding`]: at most a given number of faces around a point cloud (a mesh), with its Hausdorff and volume excess |
//! | `halfspace_intersection.rs` | [`ConvexPolyhedron::from_halfspaces`]: vertex enumeration, redundant faces dropped |
//! | `checks.rs` | input checks shared by the constructors (finite, positive) |

mod bounding;
mod checks;
mod convex_hull;
mod halfspace_intersection;
mod primitives;

pub use bounding::BoundingPolyhedron;
pub use primitives::PrimitiveResolution;

use super::error::GeometryError;
use super::parry_bridge::ParryHull;
use crate::scalar::Scalar;
use crate::spatial::Pose;
use nalgebra::Vector3;

/// Relative tolerance of the vertex enumeration and of the face tests, times the size scale
/// `max(1 m, max |bᵢ|)`.
const REL_TOL: f64 = 1e-9;

/// A bounded convex polyhedron with non-empty interior, in H-form with its vertices.
///
/// Invariants (established by every constructor): normals have unit length and point outward;
/// every vertex `v` satisfies `A v ≤ b + tol` and lies on at least 3 faces; every face carries at
/// least 3 vertices (no redundant half-spaces); the centroid of the vertices is strictly inside.
#[derive(Clone, Debug)]
pub struct ConvexPolyhedron {
    normals: Vec<Vector3<f64>>,
    offsets: Vec<f64>,
    vertices: Vec<Vector3<f64>>,
    hull: ParryHull,
}

/// The world H-form of a placed polyhedron: `m` unit normals and `m` offsets (m).
#[derive(Clone, Debug, PartialEq)]
pub struct HalfSpaces {
    /// Unit outward normals (the rows of `A`), length `m`.
    pub normals: Vec<Vector3<f64>>,
    /// Offsets `b` (m), length `m`.
    pub offsets: Vec<f64>,
}

impl HalfSpaces {
    /// Number of half-spaces `m`.
    pub fn len(&self) -> usize {
        self.normals.len()
    }

    /// `true` when there is no half-space.
    pub fn is_empty(&self) -> bool {
        self.normals.is_empty()
    }

    /// The largest violation `max_i (aᵢ·x − bᵢ)` (m); `≤ 0` inside.
    pub fn max_violation(&self, x: &Vector3<f64>) -> f64 {
        self.normals
            .iter()
            .zip(&self.offsets)
            .map(|(n, b)| n.dot(x) - b)
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

impl ConvexPolyhedron {
    /// Final step of every constructor: attach the parry shape of the vertices.
    fn assemble(
        normals: Vec<Vector3<f64>>,
        offsets: Vec<f64>,
        vertices: Vec<Vector3<f64>>,
    ) -> Result<Self, GeometryError> {
        debug_assert_eq!(normals.len(), offsets.len());
        debug_assert!(normals.iter().all(|n| (n.norm() - 1.0).abs() < 1e-12));
        let hull = ParryHull::from_vertices(&vertices)?;
        Ok(Self {
            normals,
            offsets,
            vertices,
            hull,
        })
    }

    /// Unit outward face normals (the rows of `A`), length [`ConvexPolyhedron::num_faces`].
    pub fn normals(&self) -> &[Vector3<f64>] {
        &self.normals
    }

    /// Face offsets `b` (m), length [`ConvexPolyhedron::num_faces`].
    pub fn offsets(&self) -> &[f64] {
        &self.offsets
    }

    /// Vertices (m).
    pub fn vertices(&self) -> &[Vector3<f64>] {
        &self.vertices
    }

    /// Number of faces `m` (rows of `A`; the number of dual multipliers of this body in eq. 12).
    pub fn num_faces(&self) -> usize {
        self.normals.len()
    }

    /// The centroid of the vertices (m), a point strictly inside.
    pub fn vertex_centroid(&self) -> Vector3<f64> {
        self.vertices.iter().sum::<Vector3<f64>>() / self.vertices.len() as f64
    }

    /// The largest distance of a vertex from `centre` (m).
    pub fn circumradius(&self, centre: &Vector3<f64>) -> f64 {
        self.vertices
            .iter()
            .map(|v| (v - centre).norm())
            .fold(0.0, f64::max)
    }

    /// `true` when `aᵢ·x ≤ bᵢ + tol` for every face (`tol` in m).
    pub fn contains(&self, point: &Vector3<f64>, tol: f64) -> bool {
        self.normals
            .iter()
            .zip(&self.offsets)
            .all(|(n, b)| n.dot(point) <= b + tol)
    }

    /// This polyhedron moved by `pose` (its coordinates mapped by `x ↦ R x + r`; `pose` must be
    /// rigid: an orthonormal rotation).
    pub fn transformed(&self, pose: &Pose<f64>) -> Self {
        let hs = self.halfspaces_at(pose);
        let vertices: Vec<_> = self
            .vertices
            .iter()
            .map(|v| pose.transform_point(v))
            .collect();
        let hull = self.hull.placed(pose);
        Self {
            normals: hs.normals,
            offsets: hs.offsets,
            vertices,
            hull,
        }
    }

    /// The H-form of this polyhedron placed at `pose` (world), generic over the scalar so that
    /// derivatives with respect to whatever `pose` depends on (time, through an obstacle's
    /// [`Motion`](super::Motion)) come from AD: `n_w = R n`, `b_w = b + n_w·r`, i.e.
    /// `A_w = A Rᵀ`, `b_w = b + A_w r`.
    ///
    /// `normals_out` and `offsets_out` must both have length [`ConvexPolyhedron::num_faces`].
    ///
    /// # Panics
    /// If an output slice has another length (a programming error, like
    /// `copy_from_slice`).
    pub fn world_halfspaces<S: Scalar>(
        &self,
        pose: &Pose<S>,
        normals_out: &mut [Vector3<S>],
        offsets_out: &mut [S],
    ) {
        assert_eq!(
            normals_out.len(),
            self.num_faces(),
            "world_halfspaces: normals_out has the wrong length"
        );
        assert_eq!(
            offsets_out.len(),
            self.num_faces(),
            "world_halfspaces: offsets_out has the wrong length"
        );
        for (i, (n, b)) in self.normals.iter().zip(&self.offsets).enumerate() {
            let nw = pose.rotation * Vector3::new(S::cst(n.x), S::cst(n.y), S::cst(n.z));
            offsets_out[i] = S::cst(*b) + nw.dot(&pose.translation);
            normals_out[i] = nw;
        }
    }

    /// [`ConvexPolyhedron::world_halfspaces`] in `f64`, allocated.
    pub fn halfspaces_at(&self, pose: &Pose<f64>) -> HalfSpaces {
        let mut normals = vec![Vector3::zeros(); self.num_faces()];
        let mut offsets = vec![0.0; self.num_faces()];
        self.world_halfspaces(pose, &mut normals, &mut offsets);
        HalfSpaces { normals, offsets }
    }

    /// The H-form in its own frame.
    pub fn halfspaces(&self) -> HalfSpaces {
        HalfSpaces {
            normals: self.normals.clone(),
            offsets: self.offsets.clone(),
        }
    }

    /// parry's shape of the vertices (for the distance queries).
    pub(crate) fn hull(&self) -> &ParryHull {
        &self.hull
    }
}
