//! `distance` (parry GJK/EPA) against coal 3.0.3: the 48 reference pairs of
//! `tests/fixtures/coal_distances.json`, written by `tools/coal_fixtures.py` (PyPI `coal` 3.0.3,
//! seed 20130506; re-running the script reproduces the file to 1e-15): boxes and convex hulls of
//! random points at random poses, 22 apart and 26 overlapping.
//!
//! Tolerances: distance of separated pairs 1e-6 m, penetration depth 1e-4 m (both EPAs are
//! iterative approximations); our witness points lie on the boundary of their shape (1e-6 m) and
//! are `|d|` apart; for separated pairs they are the (generically unique) closest points that
//! coal found. Independent of coal, moving the second body by the depth plus `δ` along the normal
//! leaves them `δ` apart.

mod common;

use common::repo_path;
use nalgebra::{Matrix3, Vector3};
use serde::Deserialize;
use toppath::geometry::{distance, ConvexPolyhedron, Separation};
use toppath::spatial::Pose;

#[derive(Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
enum Shape {
    Box { half_extents: [f64; 3] },
    Hull { points: Vec<[f64; 3]> },
}

#[derive(Deserialize)]
struct Placement {
    /// Row-major 3×3.
    rotation: [f64; 9],
    translation: [f64; 3],
}

#[derive(Deserialize)]
struct Case {
    shape_a: Shape,
    pose_a: Placement,
    shape_b: Shape,
    pose_b: Placement,
    distance: f64,
    nearest_a: [f64; 3],
    nearest_b: [f64; 3],
}

#[derive(Deserialize)]
struct Fixture {
    source: String,
    cases: Vec<Case>,
}

const SEPARATED_TOL: f64 = 1e-6;
const DEPTH_TOL: f64 = 1e-4;
const WITNESS_TOL: f64 = 1e-6;

fn polyhedron(s: &Shape) -> ConvexPolyhedron {
    match s {
        Shape::Box { half_extents } => {
            ConvexPolyhedron::cuboid(Vector3::from(*half_extents)).unwrap()
        }
        Shape::Hull { points } => {
            let pts: Vec<_> = points.iter().map(|p| Vector3::from(*p)).collect();
            ConvexPolyhedron::convex_hull(&pts).unwrap()
        }
    }
}

fn pose(p: &Placement) -> Pose<f64> {
    Pose::new(
        Matrix3::from_row_slice(&p.rotation),
        Vector3::from(p.translation),
    )
}

fn load() -> Fixture {
    let text = std::fs::read_to_string(repo_path("tests/fixtures/coal_distances.json"))
        .expect("tests/fixtures/coal_distances.json is committed");
    serde_json::from_str(&text).expect("the coal fixture parses")
}

/// A loaded case: both polyhedra placed in the world.
struct Placed {
    a: ConvexPolyhedron,
    b: ConvexPolyhedron,
    pa: Pose<f64>,
    pb: Pose<f64>,
}

fn place(c: &Case) -> Placed {
    Placed {
        a: polyhedron(&c.shape_a),
        b: polyhedron(&c.shape_b),
        pa: pose(&c.pose_a),
        pb: pose(&c.pose_b),
    }
}

/// `max_i (aᵢ·x − bᵢ)` of `p` placed at `pose`: 0 on the boundary, negative inside.
fn boundary_offset(p: &ConvexPolyhedron, pose: &Pose<f64>, x: &Vector3<f64>) -> f64 {
    p.halfspaces_at(pose).max_violation(x)
}

fn shift(pose: &Pose<f64>, by: Vector3<f64>) -> Pose<f64> {
    Pose::new(pose.rotation, pose.translation + by)
}

#[test]
fn fixture_is_the_documented_coal_set() {
    let fx = load();
    assert!(fx.source.contains("coal 3.0.3"), "{}", fx.source);
    assert!(fx.source.contains("seed 20130506"), "{}", fx.source);
    assert_eq!(fx.cases.len(), 48);
    let apart = fx.cases.iter().filter(|c| c.distance > 0.0).count();
    assert_eq!(apart, 22);
    for (i, c) in fx.cases.iter().enumerate() {
        for p in [&c.pose_a, &c.pose_b] {
            let r = Matrix3::from_row_slice(&p.rotation);
            let err = (r.transpose() * r - Matrix3::identity()).norm();
            assert!(err <= 1e-12 && r.determinant() > 0.0, "case {i}: rotation");
        }
        // coal's own witnesses are |d| apart.
        let gap = (Vector3::from(c.nearest_b) - Vector3::from(c.nearest_a)).norm();
        assert!(
            (gap - c.distance.abs()).abs() <= 1e-9,
            "case {i}: coal witnesses"
        );
    }
}

#[test]
fn separated_distances_and_witnesses_match_coal() {
    let fx = load();
    let (mut n, mut max_d, mut max_w, mut max_on) = (0, 0.0f64, 0.0f64, 0.0f64);
    for (i, c) in fx
        .cases
        .iter()
        .enumerate()
        .filter(|(_, c)| c.distance > 0.0)
    {
        let p = place(c);
        let s = distance(&p.a, &p.pa, &p.b, &p.pb);
        let err = (s.distance - c.distance).abs();
        assert!(
            err <= SEPARATED_TOL,
            "case {i}: d = {} vs coal {}",
            s.distance,
            c.distance
        );
        check_witnesses(i, &p, &s);
        // For separated bodies: point_b − point_a = d · normal.
        let dv = s.point_b - s.point_a;
        assert!(
            (dv - s.normal * s.distance).norm() <= WITNESS_TOL,
            "case {i}"
        );
        // The closest points coal found (unique for these generic poses).
        let wa = (s.point_a - Vector3::from(c.nearest_a)).norm();
        let wb = (s.point_b - Vector3::from(c.nearest_b)).norm();
        assert!(
            wa.max(wb) <= 1e-5,
            "case {i}: witnesses {wa:e}, {wb:e} from coal's"
        );
        // coal's points lie on our shapes too (the fixture means what we read it as).
        for (x, shape, pose) in [(c.nearest_a, &p.a, &p.pa), (c.nearest_b, &p.b, &p.pb)] {
            let off = boundary_offset(shape, pose, &Vector3::from(x));
            assert!(off.abs() <= WITNESS_TOL, "case {i}: coal point {off:e} off");
            max_on = max_on.max(off.abs());
        }
        // Symmetry.
        let r = distance(&p.b, &p.pb, &p.a, &p.pa);
        assert!(
            (r.distance - s.distance).abs() <= 1e-9,
            "case {i}: asymmetric"
        );
        assert!((r.normal + s.normal).norm() <= 1e-6, "case {i}: normal");
        n += 1;
        max_d = max_d.max(err);
        max_w = max_w.max(wa.max(wb));
    }
    eprintln!(
        "separated: {n} cases; max |d − d_coal| {max_d:e} m, max witness − coal's {max_w:e} m, \
         coal's witnesses off our boundary by at most {max_on:e} m"
    );
    assert_eq!(n, 22);
}

#[test]
fn penetration_depths_match_coal_and_the_depth_separates() {
    let fx = load();
    let (mut n, mut max_d, mut max_sep) = (0, 0.0f64, 0.0f64);
    let delta = 1e-3;
    for (i, c) in fx
        .cases
        .iter()
        .enumerate()
        .filter(|(_, c)| c.distance <= 0.0)
    {
        let p = place(c);
        let s = distance(&p.a, &p.pa, &p.b, &p.pb);
        assert!(
            s.distance < 0.0,
            "case {i}: overlap reported as {}",
            s.distance
        );
        let err = (s.distance - c.distance).abs();
        assert!(
            err <= DEPTH_TOL,
            "case {i}: depth {} vs coal {}",
            -s.distance,
            -c.distance
        );
        check_witnesses(i, &p, &s);
        // Moving b by (depth + δ) along the normal (from a towards b) leaves them δ apart: the
        // depth is the shortest separating translation, and the normal its direction.
        let moved = shift(&p.pb, s.normal * (-s.distance + delta));
        let after = distance(&p.a, &p.pa, &p.b, &moved).distance;
        assert!(
            (after - delta).abs() <= 1e-6,
            "case {i}: after moving by depth + δ the distance is {after:e}, not δ"
        );
        // Moving by the depth − δ leaves an overlap of δ.
        if -s.distance > 2.0 * delta {
            let short = shift(&p.pb, s.normal * (-s.distance - delta));
            let after = distance(&p.a, &p.pa, &p.b, &short).distance;
            assert!(
                (after + delta).abs() <= 1e-6,
                "case {i}: after moving by depth − δ the distance is {after:e}, not −δ"
            );
            max_sep = max_sep.max((after + delta).abs());
        }
        n += 1;
        max_d = max_d.max(err);
        max_sep = max_sep.max((after - delta).abs());
    }
    eprintln!(
        "overlapping: {n} cases; max |depth − coal's| {max_d:e} m, max |d(moved by depth ± δ) ∓ δ| \
         {max_sep:e} m"
    );
    assert_eq!(n, 26);
}

/// Our witnesses are on the boundary of their shape and `|d|` apart.
fn check_witnesses(i: usize, p: &Placed, s: &Separation) {
    let oa = boundary_offset(&p.a, &p.pa, &s.point_a);
    let ob = boundary_offset(&p.b, &p.pb, &s.point_b);
    assert!(
        oa.abs() <= WITNESS_TOL,
        "case {i}: point_a {oa:e} off shape a"
    );
    assert!(
        ob.abs() <= WITNESS_TOL,
        "case {i}: point_b {ob:e} off shape b"
    );
    let gap = (s.point_b - s.point_a).norm();
    assert!(
        (gap - s.distance.abs()).abs() <= WITNESS_TOL,
        "case {i}: witnesses {gap} apart, |d| = {}",
        s.distance.abs()
    );
    assert!((s.normal.norm() - 1.0).abs() <= 1e-12, "case {i}: normal");
}
