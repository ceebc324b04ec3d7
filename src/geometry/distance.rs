//! Distances between placed convex polyhedra, by parry's GJK (EPA when they overlap): used for
//! pre-computation (collision intervals), warm starts of the dual variables and verification.

use super::parry_bridge;
use super::polyhedron::ConvexPolyhedron;
use crate::spatial::Pose;
use nalgebra::Vector3;

/// The signed distance between two convex bodies and its witnesses, in world coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Separation {
    /// Euclidean distance (m) when the bodies are apart; minus the penetration depth (m) when
    /// they overlap (the shortest translation of `b` along `normal` that separates them).
    pub distance: f64,
    /// Witness point on body `a` (m, world).
    pub point_a: Vector3<f64>,
    /// Witness point on body `b` (m, world).
    pub point_b: Vector3<f64>,
    /// Unit normal from `a` towards `b`: the separating direction, `point_b − point_a =
    /// distance · normal` when apart.
    pub normal: Vector3<f64>,
}

/// Signed distance between polyhedron `a` placed at `pose_a` and `b` placed at `pose_b` (rigid
/// poses in the world).
///
/// Behaviour: separated bodies give the GJK distance and closest points; overlapping bodies
/// give EPA's penetration depth as a negative distance, with points on each boundary; touching
/// bodies give 0. If parry gives no answer (degenerate numerics), the distance is reported as
/// 0 with the normal along the centroid difference, which callers treat as a contact.
///
/// # Example
/// ```
/// use nalgebra::Vector3;
/// use toppath::geometry::{distance, ConvexPolyhedron};
/// use toppath::spatial::Pose;
/// let cube = ConvexPolyhedron::cuboid(Vector3::new(0.5, 0.5, 0.5)).unwrap();
/// let far = Pose::from_translation(Vector3::new(3.0, 0.0, 0.0));
/// let s = distance(&cube, &Pose::identity(), &cube, &far);
/// assert!((s.distance - 2.0).abs() < 1e-9);
/// assert!((s.normal - Vector3::x()).norm() < 1e-9);
/// let near = Pose::from_translation(Vector3::new(0.8, 0.0, 0.0));
/// assert!((distance(&cube, &Pose::identity(), &cube, &near).distance + 0.2).abs() < 1e-6);
/// ```
pub fn distance(
    a: &ConvexPolyhedron,
    pose_a: &Pose<f64>,
    b: &ConvexPolyhedron,
    pose_b: &Pose<f64>,
) -> Separation {
    match parry_bridge::contact(a.hull(), pose_a, b.hull(), pose_b) {
        Some(c) => Separation {
            distance: c.distance,
            point_a: c.point_a,
            point_b: c.point_b,
            normal: c.normal.try_normalize(0.0).unwrap_or_else(Vector3::x),
        },
        None => {
            let ca = pose_a.transform_point(&a.vertex_centroid());
            let cb = pose_b.transform_point(&b.vertex_centroid());
            Separation {
                distance: 0.0,
                point_a: ca,
                point_b: cb,
                normal: (cb - ca).try_normalize(0.0).unwrap_or_else(Vector3::x),
            }
        }
    }
}

/// The closest pair of parts of two unions of polyhedra.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnionSeparation {
    /// Index of the part of the first union.
    pub part_a: usize,
    /// Index of the part of the second union.
    pub part_b: usize,
    /// Their separation (the smallest signed distance over all part pairs).
    pub separation: Separation,
}

/// The smallest signed distance between any part of `a` (placed at `pose_a`) and any part of
/// `b` (at `pose_b`); `None` if a union is empty.
pub fn union_distance(
    a: &[ConvexPolyhedron],
    pose_a: &Pose<f64>,
    b: &[ConvexPolyhedron],
    pose_b: &Pose<f64>,
) -> Option<UnionSeparation> {
    let mut best: Option<UnionSeparation> = None;
    for (i, pa) in a.iter().enumerate() {
        for (j, pb) in b.iter().enumerate() {
            let s = distance(pa, pose_a, pb, pose_b);
            if best.is_none_or(|x| s.distance < x.separation.distance) {
                best = Some(UnionSeparation {
                    part_a: i,
                    part_b: j,
                    separation: s,
                });
            }
        }
    }
    best
}
