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
//! Size: over 600 lines; one type with its constructors (box, tube, hull, prism) and its
//! H-form transforms. A split into `polyhedron/{shapes, transform}.rs` is a candidate issue.

use super::error::GeometryError;
use super::parry_bridge::{self, ParryHull};
use crate::scalar::Scalar;
use crate::spatial::Pose;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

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

/// Numbers of faces used when URDF primitives are turned into polyhedra.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PrimitiveResolution {
    /// Lateral faces of a cylinder's circumscribed prism (default 8, at least 3).
    pub cylinder_faces: usize,
    /// Subdivision level of the icosphere whose tangent planes circumscribe a sphere
    /// (default 1 = 42 faces; 0 = 12 faces, 2 = 162 faces). See
    /// [`ConvexPolyhedron::sphere_circumscribed`].
    pub sphere_subdivisions: u8,
}

impl Default for PrimitiveResolution {
    fn default() -> Self {
        Self {
            cylinder_faces: 8,
            sphere_subdivisions: 1,
        }
    }
}

impl ConvexPolyhedron {
    /// Axis-aligned box centred at the origin with half extents `(hx, hy, hz)` (m, all > 0).
    ///
    /// Faces in the order `+x, +y, +z, −x, −y, −z` (`A = [I; −I]`, `b = [h; h]`); 8 vertices.
    ///
    /// # Errors
    /// [`GeometryError::NonFinite`] or [`GeometryError::NonPositive`] for a bad half extent.
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector3;
    /// use toppath::geometry::ConvexPolyhedron;
    /// let cube = ConvexPolyhedron::cuboid(Vector3::new(0.1, 0.1, 0.1)).unwrap();
    /// assert_eq!(cube.num_faces(), 6);
    /// assert_eq!(cube.vertices().len(), 8);
    /// assert!(cube.contains(&Vector3::new(0.1, -0.1, 0.05), 1e-12));
    /// ```
    pub fn cuboid(half_extents: Vector3<f64>) -> Result<Self, GeometryError> {
        for (axis, h) in ["x", "y", "z"].iter().zip(half_extents.iter()) {
            positive(&format!("half extent {axis}"), *h)?;
        }
        let mut normals = Vec::with_capacity(6);
        let mut offsets = Vec::with_capacity(6);
        for sign in [1.0, -1.0] {
            for i in 0..3 {
                let mut n = Vector3::zeros();
                n[i] = sign;
                normals.push(n);
                offsets.push(half_extents[i]);
            }
        }
        let mut vertices = Vec::with_capacity(8);
        for sx in [-1.0, 1.0] {
            for sy in [-1.0, 1.0] {
                for sz in [-1.0, 1.0] {
                    vertices.push(Vector3::new(
                        sx * half_extents.x,
                        sy * half_extents.y,
                        sz * half_extents.z,
                    ));
                }
            }
        }
        Self::assemble(normals, offsets, vertices)
    }

    /// Right prism around the segment `p0 → p1` (m) whose `lateral_faces` cross-section vertices
    /// lie ON the circle of `radius` (m): the prism is INSCRIBED in the radius-`radius` cylinder,
    /// its lateral faces are `radius·cos(π/k)` from the axis (k = `lateral_faces`), so points of
    /// the cylinder between two vertices lie outside it (by up to `radius·(1 − cos(π/k))`).
    /// This is the tube of the box-conveyor scenario (8 vertices on radius 0.05 m). For a prism
    /// that contains the whole cylinder use [`ConvexPolyhedron::tube_circumscribed`].
    ///
    /// Faces, in order: the `k` lateral faces, normal `j` at angle `2πj/k` about the axis from
    /// the reference direction (see below), then the end cap through `p1` (normal along
    /// `p1 − p0`), then the end cap through `p0`. The caps lie exactly at `p0` and `p1`.
    /// `2k` vertices: the cross-section at `p0`, then at `p1`, each at angles
    /// `2πj/k ± π/k` from the reference direction.
    ///
    /// Reference direction: the component of the frame's `+x` axis orthogonal to the axis
    /// `u = (p1 − p0)/|p1 − p0|`, normalised; when the axis is within about 25° of `±x`
    /// (`|u_x| > 0.9`), the component of `+y` is used instead. For a tube along `+z` the first
    /// lateral normal is therefore `+x`.
    ///
    /// # Errors
    /// Non-finite points or radius, `radius ≤ 0`, `|p1 − p0| < 1e-9` m
    /// ([`GeometryError::ZeroLength`]), `lateral_faces < 3` ([`GeometryError::TooFewFaces`]).
    pub fn tube(
        p0: Vector3<f64>,
        p1: Vector3<f64>,
        radius: f64,
        lateral_faces: usize,
    ) -> Result<Self, GeometryError> {
        positive("tube radius", radius)?;
        let k = check_lateral_faces("tube", lateral_faces)?;
        Self::prism(p0, p1, radius * (PI / k as f64).cos(), lateral_faces)
    }

    /// Right prism around the segment `p0 → p1` (m) whose `lateral_faces` faces are at distance
    /// `radius` (m) from the axis: it is CIRCUMSCRIBED about the radius-`radius` cylinder, so the
    /// true cylinder (and capsule-free tube) is inside; its cross-section vertices lie at
    /// `radius / cos(π/k)` from the axis. This is the tube the issue asks for when the robot
    /// link must be covered. Face order, vertex order and reference direction as in
    /// [`ConvexPolyhedron::tube`].
    ///
    /// # Errors
    /// As [`ConvexPolyhedron::tube`].
    pub fn tube_circumscribed(
        p0: Vector3<f64>,
        p1: Vector3<f64>,
        radius: f64,
        lateral_faces: usize,
    ) -> Result<Self, GeometryError> {
        positive("tube radius", radius)?;
        check_lateral_faces("circumscribed tube", lateral_faces)?;
        Self::prism(p0, p1, radius, lateral_faces)
    }

    /// The prism of `k` lateral faces at distance `apothem` from the axis `p0 → p1`.
    fn prism(
        p0: Vector3<f64>,
        p1: Vector3<f64>,
        apothem: f64,
        k: usize,
    ) -> Result<Self, GeometryError> {
        finite_vec("tube end p0", &p0)?;
        finite_vec("tube end p1", &p1)?;
        let axis = p1 - p0;
        let length = axis.norm();
        // Finite ends can be too far apart for f64 (|p1 − p0| overflows): no unit axis.
        if !length.is_finite() {
            return Err(GeometryError::NonFinite {
                what: "tube length |p1 − p0|".to_string(),
                value: length,
            });
        }
        if length < 1e-9 {
            return Err(GeometryError::ZeroLength { length });
        }
        let u = axis / length;
        let e1 = reference_direction(&u);
        let e2 = u.cross(&e1);
        let half = PI / k as f64;
        let corner = apothem / half.cos();
        let mut normals = Vec::with_capacity(k + 2);
        let mut offsets = Vec::with_capacity(k + 2);
        for j in 0..k {
            let theta = 2.0 * half * j as f64;
            let n = e1 * theta.cos() + e2 * theta.sin();
            normals.push(n);
            offsets.push(apothem + n.dot(&p0));
        }
        normals.push(u);
        offsets.push(u.dot(&p1));
        normals.push(-u);
        offsets.push(-u.dot(&p0));
        let mut vertices = Vec::with_capacity(2 * k);
        for end in [p0, p1] {
            for j in 0..k {
                let theta = 2.0 * half * j as f64 + half;
                vertices.push(end + (e1 * theta.cos() + e2 * theta.sin()) * corner);
            }
        }
        Self::assemble(normals, offsets, vertices)
    }

    /// A polyhedron circumscribed about the sphere of `radius` (m) centred at the origin: the
    /// tangent planes at the vertex directions of an icosphere (an icosahedron whose triangles
    /// are split in four `subdivisions` times, new vertices pushed onto the sphere).
    ///
    /// | `subdivisions` | faces | vertices farthest from the centre at |
    /// |---|---|---|
    /// | 0 | 12 (dodecahedron) | 1.2584 `radius` |
    /// | 1 | 42 | 1.0705 `radius` (measured) |
    /// | 2 | 162 | 1.0181 `radius` (measured) |
    ///
    /// The ball is inside; the over-approximation is at most the last column minus 1 (the
    /// maximal distance from the sphere to the polyhedron boundary is `(ρ − 1)·radius`).
    /// Use [`ConvexPolyhedron::circumradius`] for the exact figure of a given polyhedron.
    ///
    /// # Errors
    /// Bad radius, or `subdivisions > 2` ([`GeometryError::TooManySubdivisions`]).
    pub fn sphere_circumscribed(radius: f64, subdivisions: u8) -> Result<Self, GeometryError> {
        positive("sphere radius", radius)?;
        if subdivisions > 2 {
            return Err(GeometryError::TooManySubdivisions {
                got: subdivisions,
                max: 2,
            });
        }
        let directions = icosphere_directions(subdivisions);
        let offsets = vec![radius; directions.len()];
        Self::from_halfspaces(&directions, &offsets)
    }

    /// Axis-aligned box of full edge lengths `size` (m), centred at the origin: URDF
    /// `<box size="x y z"/>`.
    ///
    /// # Errors
    /// As [`ConvexPolyhedron::cuboid`].
    pub fn urdf_box(size: [f64; 3]) -> Result<Self, GeometryError> {
        Self::cuboid(Vector3::from(size) * 0.5)
    }

    /// URDF `<cylinder radius length/>` (m): along `z`, centred at the origin, as a prism of
    /// `faces` lateral faces circumscribed about the cylinder
    /// ([`ConvexPolyhedron::tube_circumscribed`] from `−length/2 z` to `+length/2 z`).
    ///
    /// # Errors
    /// As [`ConvexPolyhedron::tube_circumscribed`]; `length ≤ 0` gives
    /// [`GeometryError::NonPositive`].
    pub fn urdf_cylinder(radius: f64, length: f64, faces: usize) -> Result<Self, GeometryError> {
        positive("cylinder length", length)?;
        let h = Vector3::new(0.0, 0.0, 0.5 * length);
        Self::tube_circumscribed(-h, h, radius, faces)
    }

    /// URDF `<sphere radius/>` (m) as [`ConvexPolyhedron::sphere_circumscribed`].
    ///
    /// # Errors
    /// As [`ConvexPolyhedron::sphere_circumscribed`].
    pub fn urdf_sphere(radius: f64, subdivisions: u8) -> Result<Self, GeometryError> {
        Self::sphere_circumscribed(radius, subdivisions)
    }

    /// URDF `<capsule radius length/>` (m, along `z`, centred): the convex hull of two
    /// circumscribed spheres ([`ConvexPolyhedron::sphere_circumscribed`]) at `±length/2 z`,
    /// which contains the capsule (the hull of the two balls).
    ///
    /// # Errors
    /// Bad radius or length, or a sphere error.
    pub fn urdf_capsule(radius: f64, length: f64, subdivisions: u8) -> Result<Self, GeometryError> {
        positive("capsule length", length)?;
        let ball = Self::sphere_circumscribed(radius, subdivisions)?;
        let h = Vector3::new(0.0, 0.0, 0.5 * length);
        let points: Vec<_> = ball.vertices.iter().flat_map(|v| [v + h, v - h]).collect();
        Self::convex_hull(&points)
    }

    /// A URDF collision geometry as a polyhedron in its own frame (the `<origin>` of the
    /// `<collision>` element is not applied: pass it as the body's offset pose). Box exactly;
    /// cylinder, sphere and capsule circumscribed, with the numbers of faces of `resolution`.
    ///
    /// # Errors
    /// [`GeometryError::UnsupportedGeometry`] for `<mesh>` (load the mesh's vertices and use
    /// [`ConvexPolyhedron::convex_hull`]); otherwise the errors of the primitive constructors.
    pub fn from_urdf_geometry(
        geometry: &urdf_rs::Geometry,
        resolution: &PrimitiveResolution,
    ) -> Result<Self, GeometryError> {
        match geometry {
            urdf_rs::Geometry::Box { size } => Self::urdf_box(size.0),
            urdf_rs::Geometry::Cylinder { radius, length } => {
                Self::urdf_cylinder(*radius, *length, resolution.cylinder_faces)
            }
            urdf_rs::Geometry::Sphere { radius } => {
                Self::urdf_sphere(*radius, resolution.sphere_subdivisions)
            }
            urdf_rs::Geometry::Capsule { radius, length } => {
                Self::urdf_capsule(*radius, *length, resolution.sphere_subdivisions)
            }
            urdf_rs::Geometry::Mesh { filename, .. } => Err(GeometryError::UnsupportedGeometry {
                kind: format!("mesh ({filename})"),
                hint: "meshes are not loaded here; read the mesh vertices and build \
                       ConvexPolyhedron::convex_hull of them"
                    .into(),
            }),
        }
    }

    /// The convex hull of `points` (m), computed by parry; coplanar hull triangles are merged
    /// into one face, points inside faces or edges are dropped from the vertices.
    ///
    /// # Errors
    /// Fewer than 4 points ([`GeometryError::TooFewPoints`]), non-finite coordinates, points in
    /// one plane or on one line ([`GeometryError::Flat`]: smallest singular value of the centred
    /// points below `1e-9` times the largest), or a parry failure.
    pub fn convex_hull(points: &[Vector3<f64>]) -> Result<Self, GeometryError> {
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
            *b = hull_points
                .iter()
                .map(|p| n.dot(p))
                .fold(f64::NEG_INFINITY, f64::max);
        }
        Self::from_unit_halfspaces(normals, offsets, "convex hull")
    }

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
    fn from_unit_halfspaces(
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

fn finite(what: &str, value: f64) -> Result<(), GeometryError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(GeometryError::NonFinite {
            what: what.into(),
            value,
        })
    }
}

fn finite_vec(what: &str, v: &Vector3<f64>) -> Result<(), GeometryError> {
    for (axis, x) in ["x", "y", "z"].iter().zip(v.iter()) {
        finite(&format!("{what} ({axis})"), *x)?;
    }
    Ok(())
}

fn positive(what: &str, value: f64) -> Result<(), GeometryError> {
    finite(what, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(GeometryError::NonPositive {
            what: what.into(),
            value,
        })
    }
}

fn check_lateral_faces(what: &str, k: usize) -> Result<usize, GeometryError> {
    if k < 3 {
        Err(GeometryError::TooFewFaces {
            what: format!("{what} lateral faces"),
            got: k,
            min: 3,
        })
    } else {
        Ok(k)
    }
}

/// `max(1, max |x|)` over the given sizes.
fn size_scale(values: impl Iterator<Item = f64>) -> f64 {
    values.map(f64::abs).fold(1.0, f64::max)
}

/// The first lateral normal of a tube with unit axis `u` (see [`ConvexPolyhedron::tube`]).
fn reference_direction(u: &Vector3<f64>) -> Vector3<f64> {
    let base = if u.x.abs() > 0.9 {
        Vector3::y()
    } else {
        Vector3::x()
    };
    (base - u * u.dot(&base)).normalize()
}

/// Smallest singular value of the centred point cloud divided by `sqrt(n)` (m): the RMS
/// thickness in the thinnest direction.
fn point_thickness(points: &[Vector3<f64>]) -> f64 {
    let n = points.len() as f64;
    let c = points.iter().sum::<Vector3<f64>>() / n;
    let mut cov = Matrix3::zeros();
    for p in points {
        let d = p - c;
        cov += d * d.transpose();
    }
    let eig = (cov / n).symmetric_eigenvalues();
    eig.min().max(0.0).sqrt()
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

/// Unit vertex directions of the icosphere of the given subdivision level
/// (12, 42, 162 directions for levels 0, 1, 2).
fn icosphere_directions(level: u8) -> Vec<Vector3<f64>> {
    let phi = (1.0 + 5f64.sqrt()) / 2.0;
    let mut verts: Vec<Vector3<f64>> = [
        (-1.0, phi, 0.0),
        (1.0, phi, 0.0),
        (-1.0, -phi, 0.0),
        (1.0, -phi, 0.0),
        (0.0, -1.0, phi),
        (0.0, 1.0, phi),
        (0.0, -1.0, -phi),
        (0.0, 1.0, -phi),
        (phi, 0.0, -1.0),
        (phi, 0.0, 1.0),
        (-phi, 0.0, -1.0),
        (-phi, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| Vector3::new(x, y, z).normalize())
    .collect();
    let mut faces: Vec<[usize; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..level {
        let mut midpoint = std::collections::HashMap::new();
        let mut next = Vec::with_capacity(faces.len() * 4);
        let mut mid = |a: usize, b: usize, verts: &mut Vec<Vector3<f64>>| -> usize {
            *midpoint.entry((a.min(b), a.max(b))).or_insert_with(|| {
                verts.push(((verts[a] + verts[b]) * 0.5).normalize());
                verts.len() - 1
            })
        };
        for [a, b, c] in faces {
            let ab = mid(a, b, &mut verts);
            let bc = mid(b, c, &mut verts);
            let ca = mid(c, a, &mut verts);
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        faces = next;
    }
    verts
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn icosphere_direction_counts() {
        assert_eq!(icosphere_directions(0).len(), 12);
        assert_eq!(icosphere_directions(1).len(), 42);
        assert_eq!(icosphere_directions(2).len(), 162);
    }

    #[test]
    fn tube_reference_direction_is_x_for_z_axis() {
        let d = reference_direction(&Vector3::z());
        assert!((d - Vector3::x()).norm() < 1e-15);
        let d = reference_direction(&Vector3::x());
        assert!((d - Vector3::y()).norm() < 1e-15);
    }
}
