//! Polyhedra of primitive shapes from plain sizes (m): boxes, tubes as inscribed or
//! circumscribed prisms, and circumscribed spheres, cylinders and capsules (the curved shapes
//! with the numbers of faces of a [`PrimitiveResolution`]).

use std::f64::consts::PI;

use nalgebra::Vector3;

use super::checks::{finite_vec, positive};
use super::ConvexPolyhedron;
use crate::geometry::GeometryError;

/// Numbers of faces of the polyhedra that stand for curved primitives (cylinders, spheres,
/// capsules), e.g. those of a URDF `<collision>` element.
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
        let points: Vec<_> = ball
            .vertices()
            .iter()
            .flat_map(|v| [v + h, v - h])
            .collect();
        Self::convex_hull(&points)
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

/// The first lateral normal of a tube with unit axis `u` (see [`ConvexPolyhedron::tube`]).
fn reference_direction(u: &Vector3<f64>) -> Vector3<f64> {
    let base = if u.x.abs() > 0.9 {
        Vector3::y()
    } else {
        Vector3::x()
    };
    (base - u * u.dot(&base)).normalize()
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
