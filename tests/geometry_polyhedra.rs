//! Constructors of `ConvexPolyhedron`: the H-form invariants (unit outward normals, every vertex
//! inside, every face carrying a facet, the vertex centroid strictly inside), the sizes of boxes,
//! tubes, spheres, URDF primitives and hulls, the rejection of degenerate input with the
//! specific `GeometryError` (whose message names the offending input), and placement
//! (`transformed`, `world_halfspaces`) against transforming the vertices.
//!
//! Reference values are exact geometry: the 12 tangent planes at the icosahedron's vertex
//! directions make a dodecahedron, whose circumradius over inradius is
//! `tan(π/5) tan(π/3) = 1.2584086` (`R/r = tan(π/p) tan(π/q)` for the Platonic solid
//! `{p, q} = {5, 3}`); the prism sizes follow from `r cos(π/k)` (inscribed) and `r / cos(π/k)`
//! (circumscribed).

mod common;

use common::Rng;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use num_dual::Dual64;
use std::f64::consts::PI;
use toppath::geometry::{distance, ConvexPolyhedron, GeometryError, PrimitiveResolution};
use toppath::robot::{collision_polyhedron, CollisionGeometryError};
use toppath::spatial::Pose;

/// Tolerance of the face tests (m): vertices on faces, vertices inside.
const FACE_TOL: f64 = 1e-9;

fn random_unit(rng: &mut Rng) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        );
        let n = v.norm();
        if n > 0.1 && n <= 1.0 {
            return v / n;
        }
    }
}

fn random_pose(rng: &mut Rng, spread: f64) -> Pose<f64> {
    let q = nalgebra::Quaternion::new(
        rng.uniform(-1.0, 1.0),
        rng.uniform(-1.0, 1.0),
        rng.uniform(-1.0, 1.0),
        rng.uniform(-1.0, 1.0),
    );
    let r = UnitQuaternion::from_quaternion(q);
    Pose::new(
        *r.to_rotation_matrix().matrix(),
        Vector3::new(
            rng.uniform(-spread, spread),
            rng.uniform(-spread, spread),
            rng.uniform(-spread, spread),
        ),
    )
}

/// The documented invariants of every constructor, with the name of the case on failure.
fn assert_invariants(p: &ConvexPolyhedron, what: &str) {
    let (normals, offsets, vertices) = (p.normals(), p.offsets(), p.vertices());
    assert_eq!(normals.len(), offsets.len(), "{what}: normals vs offsets");
    assert_eq!(normals.len(), p.num_faces(), "{what}: num_faces");
    assert!(p.num_faces() >= 4, "{what}: {} faces", p.num_faces());
    assert!(vertices.len() >= 4, "{what}: {} vertices", vertices.len());
    for (i, n) in normals.iter().enumerate() {
        assert!(
            (n.norm() - 1.0).abs() <= 1e-12,
            "{what}: normal {i} has length {}",
            n.norm()
        );
    }
    for (j, v) in vertices.iter().enumerate() {
        let mut on = 0;
        for (i, (n, b)) in normals.iter().zip(offsets).enumerate() {
            let slack = b - n.dot(v);
            assert!(
                slack >= -FACE_TOL,
                "{what}: vertex {j} violates face {i} by {:e}",
                -slack
            );
            if slack.abs() <= FACE_TOL {
                on += 1;
            }
        }
        assert!(on >= 3, "{what}: vertex {j} lies on {on} faces only");
    }
    for (i, (n, b)) in normals.iter().zip(offsets).enumerate() {
        let on = vertices
            .iter()
            .filter(|v| (n.dot(v) - b).abs() <= FACE_TOL)
            .count();
        assert!(on >= 3, "{what}: face {i} carries {on} vertices");
    }
    // Outward: the vertex centroid is strictly inside every face.
    let c = p.vertex_centroid();
    let expected = vertices.iter().sum::<Vector3<f64>>() / vertices.len() as f64;
    assert!((c - expected).norm() <= 1e-15, "{what}: vertex_centroid");
    for (i, (n, b)) in normals.iter().zip(offsets).enumerate() {
        assert!(
            b - n.dot(&c) > 1e-6,
            "{what}: centroid not strictly inside face {i} (slack {:e})",
            b - n.dot(&c)
        );
    }
}

/// Distance of `x` from the line through `p0` with unit direction `u`.
fn axis_distance(x: &Vector3<f64>, p0: &Vector3<f64>, u: &Vector3<f64>) -> f64 {
    let d = x - p0;
    (d - u * u.dot(&d)).norm()
}

/// Two unit vectors orthogonal to the unit `u` and to each other.
fn orthonormal_basis(u: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let e1 = u.cross(&Vector3::new(0.3, -0.7, 0.2)).normalize();
    (e1, u.cross(&e1))
}

/// Points on the surface of the cylinder of `radius` around `p0 → p1`: lateral surface and both
/// cap disks (boundary and interior rings).
fn cylinder_surface(p0: &Vector3<f64>, p1: &Vector3<f64>, radius: f64) -> Vec<Vector3<f64>> {
    let u = (p1 - p0).normalize();
    let (e1, e2) = orthonormal_basis(&u);
    let mut pts = Vec::new();
    let steps = 720;
    for a in 0..steps {
        let th = 2.0 * PI * a as f64 / steps as f64;
        let radial = e1 * th.cos() + e2 * th.sin();
        for s in 0..=10 {
            let along = s as f64 / 10.0;
            pts.push(p0 + (p1 - p0) * along + radial * radius);
        }
        for ring in 1..5 {
            let rr = radius * ring as f64 / 5.0;
            pts.push(p0 + radial * rr);
            pts.push(p1 + radial * rr);
        }
    }
    pts
}

/// `n` nearly uniform unit directions (Fibonacci sphere).
fn fibonacci_sphere(n: usize) -> Vec<Vector3<f64>> {
    let golden = PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|i| {
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let r = (1.0 - z * z).sqrt();
            let th = golden * i as f64;
            Vector3::new(r * th.cos(), r * th.sin(), z)
        })
        .collect()
}

fn max_violation(p: &ConvexPolyhedron, x: &Vector3<f64>) -> f64 {
    p.normals()
        .iter()
        .zip(p.offsets())
        .map(|(n, b)| n.dot(x) - b)
        .fold(f64::NEG_INFINITY, f64::max)
}

// ---------------------------------------------------------------------------------------------
// Boxes

#[test]
fn cuboid_has_six_faces_eight_vertices_in_the_documented_order() {
    let h = Vector3::new(0.3, 0.2, 0.1);
    let b = ConvexPolyhedron::cuboid(h).unwrap();
    assert_invariants(&b, "cuboid");
    assert_eq!(b.num_faces(), 6);
    assert_eq!(b.vertices().len(), 8);
    let expected = [
        Vector3::x(),
        Vector3::y(),
        Vector3::z(),
        -Vector3::x(),
        -Vector3::y(),
        -Vector3::z(),
    ];
    for (i, e) in expected.iter().enumerate() {
        assert_eq!(b.normals()[i], *e, "face {i}");
        assert_eq!(b.offsets()[i], h[i % 3], "offset {i}");
    }
    // Every sign combination of the half extents is a vertex.
    for sx in [-1.0, 1.0] {
        for sy in [-1.0, 1.0] {
            for sz in [-1.0, 1.0] {
                let c = Vector3::new(sx * h.x, sy * h.y, sz * h.z);
                assert!(b.vertices().iter().any(|v| (v - c).norm() == 0.0));
            }
        }
    }
    assert!(b.contains(&Vector3::new(0.3, -0.2, 0.1), 1e-12));
    assert!(!b.contains(&Vector3::new(0.3 + 1e-9, 0.0, 0.0), 1e-12));
    assert!((b.circumradius(&Vector3::zeros()) - h.norm()).abs() <= 1e-15);
    assert_eq!(b.halfspaces().normals, b.normals());
}

#[test]
fn urdf_box_takes_full_edge_lengths() {
    let b = ConvexPolyhedron::urdf_box([0.4, 0.6, 0.2]).unwrap();
    assert_invariants(&b, "urdf box");
    assert_eq!(&b.offsets()[..3], &[0.2, 0.3, 0.1]);
    let g = urdf_rs::Geometry::Box {
        size: urdf_rs::Vec3([0.4, 0.6, 0.2]),
    };
    let from = collision_polyhedron(&g, &PrimitiveResolution::default()).unwrap();
    assert_eq!(from.offsets(), b.offsets());
    assert_eq!(from.normals(), b.normals());
}

// ---------------------------------------------------------------------------------------------
// Tubes

#[test]
fn tube_along_z_has_vertices_on_the_circle_and_caps_at_the_ends() {
    let p0 = Vector3::new(0.1, -0.2, 0.3);
    let p1 = p0 + Vector3::new(0.0, 0.0, 0.4);
    let (r, k) = (0.05, 8);
    let t = ConvexPolyhedron::tube(p0, p1, r, k).unwrap();
    assert_invariants(&t, "tube z");
    assert_eq!(t.num_faces(), k + 2);
    assert_eq!(t.vertices().len(), 2 * k);
    let u = Vector3::z();
    // First lateral normal is +x for an axis along +z; normal j at angle 2πj/k.
    for j in 0..k {
        let th = 2.0 * PI * j as f64 / k as f64;
        let n = Vector3::new(th.cos(), th.sin(), 0.0);
        assert!((t.normals()[j] - n).norm() <= 1e-15, "lateral normal {j}");
        // Lateral faces at the apothem r cos(π/k) from the axis.
        let apothem = t.offsets()[j] - n.dot(&p0);
        assert!((apothem - r * (PI / k as f64).cos()).abs() <= 1e-15);
    }
    assert!((t.normals()[0] - Vector3::x()).norm() <= 1e-15);
    // Caps exactly at the segment ends: through p1 (normal +u), then through p0 (normal −u).
    assert_eq!(t.normals()[k], u);
    assert_eq!(t.offsets()[k], u.dot(&p1));
    assert_eq!(t.normals()[k + 1], -u);
    assert_eq!(t.offsets()[k + 1], -u.dot(&p0));
    // Vertices: the cross-section at p0 then at p1, all ON the circle of radius r.
    for (i, v) in t.vertices().iter().enumerate() {
        assert!(
            (axis_distance(v, &p0, &u) - r).abs() <= 1e-15,
            "vertex {i} at {} from the axis",
            axis_distance(v, &p0, &u)
        );
        let end = if i < k { p0 } else { p1 };
        assert!((v.z - end.z).abs() <= 1e-15, "vertex {i} not on its cap");
    }
}

#[test]
fn tube_invariants_hold_for_random_axes_and_face_counts() {
    let mut rng = Rng(11);
    for case in 0..60 {
        let p0 = Vector3::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        );
        let u = if case == 0 {
            Vector3::x() // the |u_x| > 0.9 branch: reference direction +y
        } else {
            random_unit(&mut rng)
        };
        let len = rng.uniform(0.01, 1.0);
        let p1 = p0 + u * len;
        let r = rng.uniform(0.005, 0.3);
        let k = 3 + (rng.next_u64() % 14) as usize;
        for (name, t) in [
            ("tube", ConvexPolyhedron::tube(p0, p1, r, k).unwrap()),
            (
                "tube_circumscribed",
                ConvexPolyhedron::tube_circumscribed(p0, p1, r, k).unwrap(),
            ),
        ] {
            let what = format!("{name} case {case} (k = {k})");
            assert_invariants(&t, &what);
            assert_eq!(t.num_faces(), k + 2, "{what}");
            assert_eq!(t.vertices().len(), 2 * k, "{what}");
            let corner = if name == "tube" {
                r
            } else {
                r / (PI / k as f64).cos()
            };
            for v in t.vertices() {
                assert!(
                    (axis_distance(v, &p0, &u) - corner).abs() <= 1e-12,
                    "{what}"
                );
                let s = u.dot(&(v - p0));
                assert!(s.abs() <= 1e-12 || (s - len).abs() <= 1e-12, "{what}");
            }
            // Lateral normals orthogonal to the axis; the first is the reference direction.
            let base = if u.x.abs() > 0.9 {
                Vector3::y()
            } else {
                Vector3::x()
            };
            let e1 = (base - u * u.dot(&base)).normalize();
            assert!((t.normals()[0] - e1).norm() <= 1e-12, "{what}");
            for n in &t.normals()[..k] {
                assert!(n.dot(&u).abs() <= 1e-12, "{what}");
            }
            assert!((t.normals()[k] - u).norm() <= 1e-12, "{what}");
            assert!((t.offsets()[k] - u.dot(&p1)).abs() <= 1e-12, "{what}");
            assert!((t.normals()[k + 1] + u).norm() <= 1e-12, "{what}");
            assert!((t.offsets()[k + 1] + u.dot(&p0)).abs() <= 1e-12, "{what}");
        }
    }
}

#[test]
fn tube_along_x_uses_y_as_reference_direction() {
    let t = ConvexPolyhedron::tube(Vector3::zeros(), Vector3::new(0.5, 0.0, 0.0), 0.1, 6).unwrap();
    assert!((t.normals()[0] - Vector3::y()).norm() <= 1e-15);
}

#[test]
fn tube_circumscribed_contains_the_cylinder_and_touches_every_lateral_face() {
    let mut rng = Rng(12);
    for case in 0..20 {
        let p0 = Vector3::new(
            rng.uniform(-0.5, 0.5),
            rng.uniform(-0.5, 0.5),
            rng.uniform(-0.5, 0.5),
        );
        let p1 = p0 + random_unit(&mut rng) * rng.uniform(0.05, 0.8);
        let r = rng.uniform(0.01, 0.2);
        let k = 3 + case % 10;
        let t = ConvexPolyhedron::tube_circumscribed(p0, p1, r, k).unwrap();
        let pts = cylinder_surface(&p0, &p1, r);
        let worst = pts
            .iter()
            .map(|x| max_violation(&t, x))
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(
            worst <= 1e-12,
            "case {case}: a cylinder point is {worst:e} m outside"
        );
        // Tangent: every lateral face is at exactly r from the axis.
        for j in 0..k {
            let n = t.normals()[j];
            assert!(
                (t.offsets()[j] - n.dot(&p0) - r).abs() <= 1e-14,
                "case {case}"
            );
        }
    }
}

#[test]
fn inscribed_tube_does_not_contain_the_cylinder_by_the_documented_amount() {
    // The inscribed prism misses the cylinder between two vertices by r (1 − cos(π/k)).
    let (r, k) = (0.05, 8);
    let p0 = Vector3::zeros();
    let p1 = Vector3::new(0.0, 0.0, 0.3);
    let t = ConvexPolyhedron::tube(p0, p1, r, k).unwrap();
    let worst = cylinder_surface(&p0, &p1, r)
        .iter()
        .map(|x| max_violation(&t, x))
        .fold(f64::NEG_INFINITY, f64::max);
    // Sampled every 0.5°, so the sampled worst is within r (1 − cos 0.25°) ≈ 5e-7 m below.
    let expected = r * (1.0 - (PI / k as f64).cos());
    assert!(
        worst <= expected + 1e-12 && worst >= expected - 1e-6,
        "worst {worst:e}, expected {expected:e}"
    );
}

#[test]
fn urdf_cylinder_is_a_centred_circumscribed_prism_along_z() {
    let (r, l, k) = (0.04, 0.3, 12);
    let c = ConvexPolyhedron::urdf_cylinder(r, l, k).unwrap();
    assert_invariants(&c, "urdf cylinder");
    assert_eq!(c.num_faces(), k + 2);
    assert_eq!(c.normals()[k], Vector3::z());
    assert!((c.offsets()[k] - 0.5 * l).abs() <= 1e-15);
    assert!((c.offsets()[k + 1] - 0.5 * l).abs() <= 1e-15);
    for j in 0..k {
        assert!((c.offsets()[j] - r).abs() <= 1e-15);
    }
    let p0 = Vector3::new(0.0, 0.0, -0.5 * l);
    let p1 = Vector3::new(0.0, 0.0, 0.5 * l);
    assert!(cylinder_surface(&p0, &p1, r)
        .iter()
        .all(|x| c.contains(x, 1e-12)));
    let g = urdf_rs::Geometry::Cylinder {
        radius: r,
        length: l,
    };
    let res = PrimitiveResolution {
        cylinder_faces: k,
        sphere_subdivisions: 0,
    };
    let from = collision_polyhedron(&g, &res).unwrap();
    assert_eq!(from.offsets(), c.offsets());
    // The default resolution: 8 lateral faces.
    let default = collision_polyhedron(&g, &PrimitiveResolution::default());
    assert_eq!(default.unwrap().num_faces(), 10);
}

// ---------------------------------------------------------------------------------------------
// Spheres and capsules

#[test]
fn sphere_circumscribed_contains_the_ball_with_the_documented_face_counts() {
    let r = 0.07;
    let dirs = fibonacci_sphere(4000);
    // (level, faces, circumradius / radius, what the doc table of `sphere_circumscribed` says).
    // Level 0 is the dodecahedron (module docs). Levels 1 and 2: an independent numpy
    // enumeration of the vertices of `{x : dᵢ·x ≤ 1}` over the icosphere directions `dᵢ`
    // (intersections of the three tangent planes of every icosphere triangle that satisfy all
    // planes) gives 1.0704663 and 1.0180739; the doc table's "measured" 1.0887 and 1.0232 are
    // too large (conservative, so the documented bound on the over-approximation still holds).
    for (level, faces, rho, documented) in [
        (0u8, 12, 1.258_408_6, 1.2584),
        (1, 42, 1.070_466_3, 1.0887),
        (2, 162, 1.018_073_9, 1.0232),
    ] {
        let s = ConvexPolyhedron::sphere_circumscribed(r, level).unwrap();
        let what = format!("sphere level {level}");
        assert_invariants(&s, &what);
        assert_eq!(s.num_faces(), faces, "{what}");
        // Tangent planes: every face is at exactly r from the centre.
        assert!(s.offsets().iter().all(|b| (b - r).abs() <= 1e-15), "{what}");
        let worst = dirs
            .iter()
            .map(|d| max_violation(&s, &(d * r)))
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(worst <= 1e-12, "{what}: sphere point {worst:e} m outside");
        let ratio = s.circumradius(&Vector3::zeros()) / r;
        assert!(
            (ratio - rho).abs() <= 1e-6,
            "{what}: circumradius / radius = {ratio}, expected {rho}"
        );
        assert!(
            ratio <= documented + 1e-4,
            "{what}: above the documented bound"
        );
        let via_urdf = ConvexPolyhedron::urdf_sphere(r, level).unwrap();
        assert_eq!(via_urdf.offsets(), s.offsets());
    }
    let g = urdf_rs::Geometry::Sphere { radius: r };
    let s = collision_polyhedron(&g, &PrimitiveResolution::default()).unwrap();
    assert_eq!(s.num_faces(), 42);
}

#[test]
fn urdf_capsule_contains_the_capsule() {
    let (r, l) = (0.05, 0.2);
    for level in 0..=2u8 {
        let c = ConvexPolyhedron::urdf_capsule(r, l, level).unwrap();
        let what = format!("capsule level {level}");
        assert_invariants(&c, &what);
        let mut worst = f64::NEG_INFINITY;
        for d in fibonacci_sphere(1500) {
            // Both hemispherical ends and the cylinder in between.
            let z = if d.z >= 0.0 { 0.5 * l } else { -0.5 * l };
            worst = worst.max(max_violation(&c, &(d * r + Vector3::new(0.0, 0.0, z))));
            let side = Vector3::new(d.x, d.y, 0.0).normalize() * r;
            let z = d.z * 0.5 * l;
            worst = worst.max(max_violation(&c, &(side + Vector3::new(0.0, 0.0, z))));
        }
        assert!(worst <= 1e-12, "{what}: capsule point {worst:e} m outside");
        // Its extent along z is the two circumscribed spheres.
        let ball = ConvexPolyhedron::sphere_circumscribed(r, level).unwrap();
        let ztop = ball.vertices().iter().map(|v| v.z).fold(0.0, f64::max) + 0.5 * l;
        let zmax = c.vertices().iter().map(|v| v.z).fold(f64::MIN, f64::max);
        assert!((zmax - ztop).abs() <= 1e-12, "{what}: top at {zmax}");
    }
    let g = urdf_rs::Geometry::Capsule {
        radius: r,
        length: l,
    };
    let from = collision_polyhedron(&g, &PrimitiveResolution::default()).unwrap();
    let direct = ConvexPolyhedron::urdf_capsule(r, l, 1).unwrap();
    assert_eq!(from.num_faces(), direct.num_faces());
}

#[test]
fn urdf_mesh_needs_mesh_options_with_a_hint() {
    let g = urdf_rs::Geometry::Mesh {
        filename: "package://arm/link1.stl".into(),
        scale: None,
    };
    let err = collision_polyhedron(&g, &PrimitiveResolution::default()).unwrap_err();
    assert!(matches!(err, CollisionGeometryError::Mesh { .. }));
    let msg = err.to_string();
    assert!(msg.contains("link1.stl"), "{msg}");
    assert!(msg.contains("collision_shape"), "{msg}");
}

// ---------------------------------------------------------------------------------------------
// Convex hulls and half-spaces

#[test]
fn convex_hull_of_random_points_contains_them_and_keeps_only_input_vertices() {
    let mut rng = Rng(13);
    let mut total_vertices = 0;
    for case in 0..80 {
        let n = 4 + (rng.next_u64() % 40) as usize;
        let scale = rng.uniform(0.05, 2.0);
        let centre = Vector3::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), 0.0);
        let pts: Vec<Vector3<f64>> = (0..n)
            .map(|_| {
                centre
                    + Vector3::new(
                        rng.uniform(-scale, scale),
                        rng.uniform(-scale, scale),
                        rng.uniform(-scale, scale),
                    )
            })
            .collect();
        let h = ConvexPolyhedron::convex_hull(&pts).unwrap();
        let what = format!("hull case {case} ({n} points)");
        assert_invariants(&h, &what);
        for (i, p) in pts.iter().enumerate() {
            assert!(h.contains(p, 1e-9), "{what}: point {i} outside");
        }
        for (j, v) in h.vertices().iter().enumerate() {
            let nearest = pts.iter().map(|p| (p - v).norm()).fold(f64::MAX, f64::min);
            assert!(
                nearest <= 1e-9,
                "{what}: vertex {j} is {nearest:e} m from every input point"
            );
        }
        total_vertices += h.vertices().len();
    }
    assert!(total_vertices > 80 * 4);
}

#[test]
fn convex_hull_merges_coplanar_triangles_and_drops_non_extreme_points() {
    // Cube corners, plus the centre, face centres and edge midpoints: a cube of 6 faces.
    let mut pts = Vec::new();
    for x in [-1.0, 0.0, 1.0] {
        for y in [-1.0, 0.0, 1.0] {
            for z in [-1.0, 0.0, 1.0] {
                pts.push(Vector3::new(x, y, z) * 0.25);
            }
        }
    }
    let h = ConvexPolyhedron::convex_hull(&pts).unwrap();
    assert_invariants(&h, "cube hull");
    assert_eq!(h.num_faces(), 6);
    assert_eq!(h.vertices().len(), 8);
    assert!(h.offsets().iter().all(|b| (b - 0.25).abs() <= 1e-15));
}

#[test]
fn from_halfspaces_scales_normals_and_drops_duplicate_and_redundant_faces() {
    let normals = [
        Vector3::new(2.0, 0.0, 0.0),
        Vector3::new(0.0, 1.0, 0.0),
        Vector3::new(0.0, 0.0, 1.0),
        Vector3::new(-1.0, 0.0, 0.0),
        Vector3::new(0.0, -3.0, 0.0),
        Vector3::new(0.0, 0.0, -1.0),
        Vector3::new(1.0, 0.0, 0.0), // duplicate of face 0 after scaling
        Vector3::new(1.0, 1.0, 0.0), // redundant: x + y ≤ 5 never touches
        Vector3::new(1.0, 1.0, 1.0), // touches the corner only (1 vertex)
    ];
    let offsets = [0.2, 0.1, 0.1, 0.1, 0.3, 0.1, 0.1, 5.0, 0.3];
    let p = ConvexPolyhedron::from_halfspaces(&normals, &offsets).unwrap();
    assert_invariants(&p, "from_halfspaces");
    assert_eq!(p.num_faces(), 6, "normals {:?}", p.normals());
    assert_eq!(p.vertices().len(), 8);
    assert_eq!(p.normals()[0], Vector3::x());
    assert!((p.offsets()[0] - 0.1).abs() <= 1e-15);
    assert!((p.offsets()[4] - 0.1).abs() <= 1e-15);
    // The order of the kept faces is the input order.
    assert_eq!(p.normals()[4], -Vector3::y());
}

// ---------------------------------------------------------------------------------------------
// Rejected input

fn message(err: &GeometryError) -> String {
    err.to_string()
}

#[test]
fn degenerate_boxes_and_tubes_are_rejected_naming_the_input() {
    let e = ConvexPolyhedron::cuboid(Vector3::new(0.1, 0.0, 0.1)).unwrap_err();
    assert_eq!(
        e,
        GeometryError::NonPositive {
            what: "half extent y".into(),
            value: 0.0
        }
    );
    assert!(
        message(&e).contains("half extent y is 0"),
        "{}",
        message(&e)
    );
    let e = ConvexPolyhedron::cuboid(Vector3::new(0.1, 0.1, -0.5)).unwrap_err();
    assert!(
        message(&e).contains("half extent z is -0.5"),
        "{}",
        message(&e)
    );
    let e = ConvexPolyhedron::cuboid(Vector3::new(f64::NAN, 0.1, 0.1)).unwrap_err();
    assert!(matches!(e, GeometryError::NonFinite { ref what, value }
            if what == "half extent x" && value.is_nan()));
    assert!(
        message(&e).contains("half extent x is NaN"),
        "{}",
        message(&e)
    );
    let e = ConvexPolyhedron::urdf_box([0.2, f64::INFINITY, 0.2]).unwrap_err();
    assert!(
        message(&e).contains("half extent y is inf"),
        "{}",
        message(&e)
    );

    let (p0, p1) = (Vector3::zeros(), Vector3::new(0.0, 0.0, 0.2));
    for build in [ConvexPolyhedron::tube, ConvexPolyhedron::tube_circumscribed] {
        let e = build(p0, p1, 0.0, 8).unwrap_err();
        assert_eq!(
            e,
            GeometryError::NonPositive {
                what: "tube radius".into(),
                value: 0.0
            }
        );
        assert!(message(&e).contains("tube radius is 0"), "{}", message(&e));
        let e = build(p0, p1, f64::NAN, 8).unwrap_err();
        assert!(matches!(e, GeometryError::NonFinite { .. }), "{e:?}");
        let e = build(p0, p0 + Vector3::new(1e-10, 0.0, 0.0), 0.05, 8).unwrap_err();
        assert!(
            matches!(e, GeometryError::ZeroLength { length } if (length - 1e-10).abs() < 1e-20),
            "{e:?}"
        );
        assert!(
            message(&e).contains("length 0.0000000001 m"),
            "{}",
            message(&e)
        );
        let e = build(p0, p1, 0.05, 2).unwrap_err();
        assert!(
            matches!(e, GeometryError::TooFewFaces { got: 2, min: 3, .. }),
            "{e:?}"
        );
        assert!(message(&e).contains("2 faces requested"), "{}", message(&e));
        assert!(message(&e).contains("lateral faces"), "{}", message(&e));
        let e = build(Vector3::new(0.0, f64::INFINITY, 0.0), p1, 0.05, 8).unwrap_err();
        assert!(
            message(&e).contains("tube end p0 (y) is inf"),
            "{}",
            message(&e)
        );
    }
    let e = ConvexPolyhedron::urdf_cylinder(0.05, 0.0, 8).unwrap_err();
    assert!(
        message(&e).contains("cylinder length is 0"),
        "{}",
        message(&e)
    );
    let e = ConvexPolyhedron::urdf_capsule(0.05, -1.0, 1).unwrap_err();
    assert!(
        message(&e).contains("capsule length is -1"),
        "{}",
        message(&e)
    );
}

#[test]
fn degenerate_spheres_are_rejected() {
    let e = ConvexPolyhedron::sphere_circumscribed(0.0, 1).unwrap_err();
    assert!(
        message(&e).contains("sphere radius is 0"),
        "{}",
        message(&e)
    );
    let e = ConvexPolyhedron::sphere_circumscribed(0.1, 3).unwrap_err();
    assert_eq!(e, GeometryError::TooManySubdivisions { got: 3, max: 2 });
    assert!(message(&e).contains("level 3"), "{}", message(&e));
    let e = ConvexPolyhedron::urdf_sphere(-0.1, 0).unwrap_err();
    assert!(matches!(e, GeometryError::NonPositive { .. }), "{e:?}");
}

#[test]
fn degenerate_point_sets_are_rejected() {
    let e = ConvexPolyhedron::convex_hull(&[]).unwrap_err();
    assert_eq!(e, GeometryError::TooFewPoints { got: 0 });
    assert!(message(&e).contains("0 points"), "{}", message(&e));
    let three = [Vector3::zeros(), Vector3::x(), Vector3::y()];
    let e = ConvexPolyhedron::convex_hull(&three).unwrap_err();
    assert_eq!(e, GeometryError::TooFewPoints { got: 3 });
    // Coplanar points: a tilted square grid.
    let rot = Matrix3::from_columns(&[
        Vector3::new(1.0, 1.0, 0.0).normalize(),
        Vector3::new(-1.0, 1.0, 1.0).normalize(),
        Vector3::new(1.0, -1.0, 2.0).normalize(),
    ]);
    let flat: Vec<_> = (0..16)
        .map(|i| rot * Vector3::new((i % 4) as f64 * 0.1, (i / 4) as f64 * 0.1, 0.0))
        .collect();
    let e = ConvexPolyhedron::convex_hull(&flat).unwrap_err();
    assert!(
        matches!(e, GeometryError::Flat { ref what, .. } if what == "convex hull"),
        "{e:?}"
    );
    assert!(
        message(&e).contains("convex hull spans no volume"),
        "{}",
        message(&e)
    );
    // Collinear points.
    let line: Vec<_> = (0..6)
        .map(|i| Vector3::new(1.0, 2.0, 3.0) * i as f64)
        .collect();
    let e = ConvexPolyhedron::convex_hull(&line).unwrap_err();
    assert!(matches!(e, GeometryError::Flat { .. }), "{e:?}");
    // A NaN coordinate names the point and the axis.
    let mut pts: Vec<_> = (0..8)
        .map(|i| Vector3::new((i & 1) as f64, ((i >> 1) & 1) as f64, (i >> 2) as f64))
        .collect();
    pts[5].y = f64::NAN;
    let e = ConvexPolyhedron::convex_hull(&pts).unwrap_err();
    assert!(
        matches!(e, GeometryError::NonFinite { ref what, .. } if what == "point 5 (y)"),
        "{e:?}"
    );
    assert!(
        message(&e).contains("point 5 (y) is NaN"),
        "{}",
        message(&e)
    );
}

/// The six faces of the box `[-1, 1]³`.
fn unit_box_faces() -> (Vec<Vector3<f64>>, Vec<f64>) {
    let normals = vec![
        Vector3::x(),
        Vector3::y(),
        Vector3::z(),
        -Vector3::x(),
        -Vector3::y(),
        -Vector3::z(),
    ];
    (normals, vec![1.0; 6])
}

#[test]
fn degenerate_halfspaces_are_rejected() {
    let (mut n, mut b) = unit_box_faces();
    // Unbounded: without the −z face.
    let e = ConvexPolyhedron::from_halfspaces(&n[..5], &b[..5]).unwrap_err();
    assert!(
        matches!(e, GeometryError::Unbounded { faces: 5, .. }),
        "{e:?}"
    );
    assert!(message(&e).contains("5 half-spaces"), "{}", message(&e));
    assert!(message(&e).contains("bounded region"), "{}", message(&e));
    // Empty: x ≥ 2 on top of the box.
    n.push(-Vector3::x());
    b.push(-2.0);
    let e = ConvexPolyhedron::from_halfspaces(&n, &b).unwrap_err();
    assert_eq!(e, GeometryError::Empty { faces: 7 });
    assert!(
        message(&e).contains("7 half-spaces have no common point"),
        "{}",
        message(&e)
    );
    // Flat: 0 ≤ x ≤ 0 leaves a square.
    let (n, mut b) = unit_box_faces();
    b[0] = 0.0;
    b[3] = 0.0;
    let e = ConvexPolyhedron::from_halfspaces(&n, &b).unwrap_err();
    assert!(
        matches!(e, GeometryError::Flat { ref what, .. } if what == "from_halfspaces"),
        "{e:?}"
    );
    // Length mismatch, too few, zero normal, non-finite entries.
    let (n, b) = unit_box_faces();
    let e = ConvexPolyhedron::from_halfspaces(&n, &b[..4]).unwrap_err();
    assert_eq!(
        e,
        GeometryError::LengthMismatch {
            what: "normals against offsets".into(),
            left: 6,
            right: 4
        }
    );
    assert!(message(&e).contains("6 against 4"), "{}", message(&e));
    let e = ConvexPolyhedron::from_halfspaces(&n[..3], &b[..3]).unwrap_err();
    assert!(
        matches!(e, GeometryError::TooFewFaces { got: 3, min: 4, .. }),
        "{e:?}"
    );
    let mut nz = n.clone();
    nz[2] = Vector3::zeros();
    let e = ConvexPolyhedron::from_halfspaces(&nz, &b).unwrap_err();
    assert_eq!(e, GeometryError::ZeroNormal { index: 2 });
    assert!(
        message(&e).contains("normal 2 is (0, 0, 0)"),
        "{}",
        message(&e)
    );
    let mut bn = b.clone();
    bn[4] = f64::NAN;
    let e = ConvexPolyhedron::from_halfspaces(&n, &bn).unwrap_err();
    assert!(message(&e).contains("offset 4 is NaN"), "{}", message(&e));
    let mut nn = n.clone();
    nn[1].z = f64::NEG_INFINITY;
    let e = ConvexPolyhedron::from_halfspaces(&nn, &b).unwrap_err();
    assert!(
        message(&e).contains("normal 1 (z) is -inf"),
        "{}",
        message(&e)
    );
}

// ---------------------------------------------------------------------------------------------
// Placement

fn sample_shapes() -> Vec<(&'static str, ConvexPolyhedron)> {
    let mut rng = Rng(14);
    let pts: Vec<_> = (0..12)
        .map(|_| {
            Vector3::new(
                rng.uniform(-0.2, 0.2),
                rng.uniform(-0.2, 0.2),
                rng.uniform(-0.2, 0.2),
            )
        })
        .collect();
    vec![
        (
            "box",
            ConvexPolyhedron::cuboid(Vector3::new(0.2, 0.1, 0.3)).unwrap(),
        ),
        (
            "tube",
            ConvexPolyhedron::tube(Vector3::zeros(), Vector3::new(0.1, 0.2, 0.3), 0.05, 8).unwrap(),
        ),
        ("hull", ConvexPolyhedron::convex_hull(&pts).unwrap()),
        (
            "sphere",
            ConvexPolyhedron::sphere_circumscribed(0.1, 1).unwrap(),
        ),
    ]
}

#[test]
fn transformed_and_world_halfspaces_agree_with_moving_the_vertices() {
    let mut rng = Rng(15);
    for (name, p) in sample_shapes() {
        for case in 0..10 {
            let what = format!("{name} pose {case}");
            let pose = random_pose(&mut rng, 1.0);
            let moved = p.transformed(&pose);
            assert_invariants(&moved, &what);
            assert_eq!(moved.num_faces(), p.num_faces());
            for (v, w) in p.vertices().iter().zip(moved.vertices()) {
                assert!((pose.transform_point(v) - w).norm() <= 1e-15, "{what}");
            }
            let hs = p.halfspaces_at(&pose);
            assert_eq!(hs.len(), p.num_faces());
            assert_eq!(hs.normals, moved.normals(), "{what}");
            assert_eq!(hs.offsets, moved.offsets(), "{what}");
            // Face i of the placed polyhedron carries the placed vertices of face i.
            for i in 0..p.num_faces() {
                let (n, b) = (p.normals()[i], p.offsets()[i]);
                assert!(
                    (hs.normals[i] - pose.rotation * n).norm() <= 1e-15,
                    "{what}"
                );
                for v in p.vertices() {
                    let before = n.dot(v) - b;
                    let after = hs.normals[i].dot(&pose.transform_point(v)) - hs.offsets[i];
                    assert!((before - after).abs() <= 1e-14, "{what}: face {i}");
                }
            }
            // Containment is preserved, inside and outside.
            for _ in 0..50 {
                let x = Vector3::new(
                    rng.uniform(-0.4, 0.4),
                    rng.uniform(-0.4, 0.4),
                    rng.uniform(-0.4, 0.4),
                );
                let y = pose.transform_point(&x);
                let (a, b) = (max_violation(&p, &x), hs.max_violation(&y));
                assert!((a - b).abs() <= 1e-14, "{what}");
                if a.abs() > 1e-12 {
                    assert_eq!(p.contains(&x, 0.0), moved.contains(&y, 0.0), "{what}");
                }
            }
            // The generic form in dual numbers has the same value parts and zero derivatives.
            let dual_pose: Pose<Dual64> = pose.cast();
            let mut nd = vec![Vector3::zeros(); p.num_faces()];
            let mut bd = vec![Dual64::from(0.0); p.num_faces()];
            p.world_halfspaces(&dual_pose, &mut nd, &mut bd);
            for i in 0..p.num_faces() {
                assert_eq!(nd[i].map(|x| x.re), hs.normals[i]);
                assert_eq!(bd[i].re, hs.offsets[i]);
                assert_eq!(bd[i].eps, 0.0);
            }
            // The moved polyhedron's parry shape is placed as well: its distance to a probe at
            // the identity equals the original's at the pose.
            let probe = ConvexPolyhedron::cuboid(Vector3::new(0.05, 0.05, 0.05)).unwrap();
            let probe_pose = random_pose(&mut rng, 1.5);
            let d1 = distance(&moved, &Pose::identity(), &probe, &probe_pose);
            let d2 = distance(&p, &pose, &probe, &probe_pose);
            assert!((d1.distance - d2.distance).abs() <= 1e-9, "{what}");
            // Placing twice composes.
            let pose2 = random_pose(&mut rng, 0.5);
            let twice = moved.transformed(&pose2);
            let once = p.transformed(&pose2.compose(&pose));
            for (a, b) in twice.vertices().iter().zip(once.vertices()) {
                assert!((a - b).norm() <= 1e-14, "{what}");
            }
            for (a, b) in twice.offsets().iter().zip(once.offsets()) {
                assert!((a - b).abs() <= 1e-14, "{what}");
            }
            let d3 = distance(&twice, &Pose::identity(), &probe, &probe_pose);
            let d4 = distance(&once, &Pose::identity(), &probe, &probe_pose);
            assert!((d3.distance - d4.distance).abs() <= 1e-9, "{what}");
        }
    }
}

#[test]
#[should_panic(expected = "normals_out has the wrong length")]
fn world_halfspaces_with_a_short_output_panics() {
    let b = ConvexPolyhedron::cuboid(Vector3::new(0.1, 0.1, 0.1)).unwrap();
    let mut n = vec![Vector3::zeros(); 5];
    let mut o = vec![0.0; 6];
    b.world_halfspaces(&Pose::<f64>::identity(), &mut n, &mut o);
}
