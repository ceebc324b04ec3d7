//! Obstacle motions: the forward-mode AD derivatives of `Motion::pose_at` (first with `Dual64`,
//! second with `HyperDual64`) and of the world H-form `world_halfspaces` of a moving obstacle,
//! against central finite differences (h = 1e-6) and against the closed forms of each motion;
//! waypoint interpolation (exact at the waypoints, slerp along the shorter arc, constant outside
//! the time range); and the rejection of invalid waypoints and velocities.
//!
//! Second derivatives are compared with central differences of the AD first derivatives (a
//! second difference of values with h = 1e-6 would carry round-off of ε/h² ≈ 1e-4).
//!
//! Two tests hold properties that the crate once missed (rotations re-orthonormalised on
//! storage; a NaN time giving a NaN pose); their docs say what went wrong and how it is fixed.
//! `Motion::shifted` is checked for every kind of motion.

mod common;

use common::Rng;
use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use num_dual::{Dual64, HyperDual64};
use toppath::geometry::{ConvexPolyhedron, GeometryError, Motion, Obstacle, Waypoints};
use toppath::spatial::Pose;

const H: f64 = 1e-6;
/// Central differences with h = 1e-6 on values of order 1: truncation h² f''' ≈ 1e-12 plus
/// round-off ε/h ≈ 1e-10.
const FD_TOL: f64 = 1e-8;

fn skew(w: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0)
}

fn rotation(axis: Vector3<f64>, angle: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&Unit::new_normalize(axis), angle).matrix()
}

/// The rotation angle of `R` (rad, in [0, π]).
fn angle_of(r: &Matrix3<f64>) -> f64 {
    ((r.trace() - 1.0) / 2.0).clamp(-1.0, 1.0).acos()
}

/// Value and first-derivative parts of a pose in `Dual64`.
struct PoseDerivatives {
    r: Matrix3<f64>,
    p: Vector3<f64>,
    dr: Matrix3<f64>,
    dp: Vector3<f64>,
}

fn first(m: &Motion, t: f64) -> PoseDerivatives {
    let x: Pose<Dual64> = m.pose_at(Dual64::from(t).derivative());
    PoseDerivatives {
        r: x.rotation.map(|v| v.re),
        p: x.translation.map(|v| v.re),
        dr: x.rotation.map(|v| v.eps),
        dp: x.translation.map(|v| v.eps),
    }
}

/// `(d²R/dt², d²p/dt²)` by hyper-dual numbers, after checking that both first-derivative parts
/// equal the `Dual64` derivative.
fn second(m: &Motion, t: f64) -> (Matrix3<f64>, Vector3<f64>) {
    let x: Pose<HyperDual64> = m.pose_at(HyperDual64::from_re(t).derivative1().derivative2());
    let d = first(m, t);
    assert!((x.rotation.map(|v| v.eps1) - d.dr).norm() <= 1e-14);
    assert!((x.rotation.map(|v| v.eps2) - d.dr).norm() <= 1e-14);
    assert!((x.translation.map(|v| v.eps1) - d.dp).norm() <= 1e-14);
    assert!((x.rotation.map(|v| v.re) - d.r).norm() <= 1e-15);
    (
        x.rotation.map(|v| v.eps1eps2),
        x.translation.map(|v| v.eps1eps2),
    )
}

/// Worst AD-vs-FD errors `(first, second)` of `m` at `t`.
fn fd_errors(m: &Motion, t: f64) -> (f64, f64) {
    let (a, b) = (m.pose_at(t + H), m.pose_at(t - H));
    let fd_r = (a.rotation - b.rotation) / (2.0 * H);
    let fd_p = (a.translation - b.translation) / (2.0 * H);
    let d = first(m, t);
    let value = m.pose_at(t);
    // Value parts agree to round-off (nalgebra multiplies f64 matrices in another order).
    assert!(
        (d.r - value.rotation).amax() <= 1e-15,
        "Dual64 value part at t = {t}"
    );
    assert!(
        (d.p - value.translation).amax() <= 1e-15,
        "Dual64 value part at t = {t}"
    );
    let e1 = (d.dr - fd_r).amax().max((d.dp - fd_p).amax());
    let (da, db) = (first(m, t + H), first(m, t - H));
    let fd2_r = (da.dr - db.dr) / (2.0 * H);
    let fd2_p = (da.dp - db.dp) / (2.0 * H);
    let (d2r, d2p) = second(m, t);
    let e2 = (d2r - fd2_r).amax().max((d2p - fd2_p).amax());
    (e1, e2)
}

fn constant_velocity() -> (Motion, Pose<f64>, Vector3<f64>, Vector3<f64>) {
    let start = Pose::new(
        rotation(Vector3::new(0.3, -1.0, 0.4), 0.9),
        Vector3::new(0.2, 0.15, 0.3),
    );
    let v = Vector3::new(0.5, -0.2, 0.1);
    let w = Vector3::new(0.4, 1.3, -0.7);
    (Motion::constant_velocity(start, v, w).unwrap(), start, v, w)
}

/// Four waypoints; the rotation from pose 1 to pose 2 is 3.6 rad about an axis, i.e. the shorter
/// arc is 2π − 3.6 = 2.68 rad about the opposite axis.
fn waypoints() -> (Vec<f64>, Vec<Pose<f64>>) {
    let times = vec![0.0, 0.8, 2.0, 3.5];
    let r0 = rotation(Vector3::new(1.0, 0.2, -0.3), 0.4);
    let r1 = r0 * rotation(Vector3::new(0.0, 1.0, 0.5), 1.1);
    let r2 = r1 * rotation(Vector3::new(-0.4, 0.3, 1.0), 3.6);
    let r3 = r2 * rotation(Vector3::new(0.2, -1.0, 0.1), 0.05);
    let poses = vec![
        Pose::new(r0, Vector3::new(0.0, 0.0, 0.1)),
        Pose::new(r1, Vector3::new(0.4, -0.1, 0.3)),
        Pose::new(r2, Vector3::new(0.5, 0.6, 0.2)),
        Pose::new(r3, Vector3::new(-0.2, 0.6, 0.0)),
    ];
    (times, poses)
}

#[test]
fn static_motion_has_zero_derivatives() {
    let pose = Pose::new(
        rotation(Vector3::new(1.0, 2.0, 3.0), 0.7),
        Vector3::new(1.0, -2.0, 0.5),
    );
    let m = Motion::Static(pose);
    for t in [-3.0, 0.0, 0.25, 10.0] {
        let d = first(&m, t);
        assert_eq!(d.r, pose.rotation);
        assert_eq!(d.p, pose.translation);
        assert_eq!(d.dr, Matrix3::zeros());
        assert_eq!(d.dp, Vector3::zeros());
        let (d2r, d2p) = second(&m, t);
        assert_eq!(d2r, Matrix3::zeros());
        assert_eq!(d2p, Vector3::zeros());
    }
}

#[test]
fn constant_velocity_derivatives_match_finite_differences_and_closed_forms() {
    let (m, start, v, w) = constant_velocity();
    let wx = skew(&w);
    let (mut e1, mut e2) = (0.0f64, 0.0f64);
    for t in [-0.7, 0.0, 0.3, 1.1, 2.5, 4.0] {
        let (a, b) = fd_errors(&m, t);
        assert!(a <= FD_TOL, "t = {t}: first derivative vs FD {a:e}");
        assert!(b <= FD_TOL, "t = {t}: second derivative vs FD {b:e}");
        e1 = e1.max(a);
        e2 = e2.max(b);
        // Closed forms: r = r₀ + v t, R = exp([ω]× t) R₀, Ṙ = [ω]× R, R̈ = [ω]×² R.
        let d = first(&m, t);
        let expected_r = rotation(w, w.norm() * t) * start.rotation;
        assert!((d.r - expected_r).norm() <= 1e-14, "t = {t}");
        assert!(
            (d.p - (start.translation + v * t)).norm() <= 1e-15,
            "t = {t}"
        );
        assert!((d.dr - wx * d.r).norm() <= 1e-14, "t = {t}");
        assert!((d.dp - v).norm() <= 1e-15, "t = {t}");
        let (d2r, d2p) = second(&m, t);
        assert!((d2r - wx * wx * d.r).norm() <= 1e-13, "t = {t}");
        assert_eq!(d2p, Vector3::zeros());
        // The rotation stays orthonormal and Rᵀ Ṙ is skew.
        assert!((d.r.transpose() * d.r - Matrix3::identity()).norm() <= 1e-14);
        let s = d.r.transpose() * d.dr;
        assert!((s + s.transpose()).norm() <= 1e-14, "t = {t}");
    }
    eprintln!("constant velocity: max |AD − FD| first {e1:e}, second {e2:e}");
    // Zero angular velocity: the rotation is constant.
    let m = Motion::constant_velocity(start, v, Vector3::zeros()).unwrap();
    let d = first(&m, 1.5);
    assert!((d.r - start.rotation).amax() <= 1e-15);
    assert_eq!(d.dr, Matrix3::zeros());
}

#[test]
fn waypoint_derivatives_match_finite_differences_away_from_the_kinks() {
    let (times, poses) = waypoints();
    let m = Motion::waypoints(times.clone(), poses.clone()).unwrap();
    let (mut e1, mut e2, mut n) = (0.0f64, 0.0f64, 0);
    for i in 0..times.len() - 1 {
        let (t0, t1) = (times[i], times[i + 1]);
        let (rel_axis, rel_angle) = {
            let rel = Rotation3::from_matrix_unchecked(
                poses[i].rotation.transpose() * poses[i + 1].rotation,
            );
            let (a, th) = rel.axis_angle().unwrap();
            (a.into_inner(), th)
        };
        assert!(rel_angle <= std::f64::consts::PI);
        if i == 1 {
            assert!((rel_angle - (2.0 * std::f64::consts::PI - 3.6)).abs() <= 1e-12);
        }
        // Angular velocity in the frame of pose i: axis · angle / duration.
        let omega_local = rel_axis * (rel_angle / (t1 - t0));
        for u in [0.05, 0.2, 0.37, 0.5, 0.81, 0.95] {
            let t = t0 + u * (t1 - t0);
            let (a, b) = fd_errors(&m, t);
            assert!(a <= FD_TOL, "segment {i}, u = {u}: first vs FD {a:e}");
            assert!(b <= FD_TOL, "segment {i}, u = {u}: second vs FD {b:e}");
            e1 = e1.max(a);
            e2 = e2.max(b);
            n += 1;
            // Closed forms: linear position, constant body angular velocity.
            let d = first(&m, t);
            let v = (poses[i + 1].translation - poses[i].translation) / (t1 - t0);
            assert!((d.dp - v).norm() <= 1e-13, "segment {i}");
            assert!(
                (d.dr - d.r * skew(&omega_local)).norm() <= 1e-12,
                "segment {i}"
            );
            let (d2r, d2p) = second(&m, t);
            let wx = skew(&omega_local);
            assert!((d2r - d.r * wx * wx).norm() <= 1e-11, "segment {i}");
            assert!(d2p.norm() <= 1e-14, "segment {i}");
            // Slerp: the angle from pose i grows linearly, along the shorter arc (≤ π).
            let from_start = angle_of(&(poses[i].rotation.transpose() * d.r));
            let to_end = angle_of(&(d.r.transpose() * poses[i + 1].rotation));
            assert!(
                (from_start - u * rel_angle).abs() <= 1e-9,
                "segment {i}, u = {u}"
            );
            assert!(
                (to_end - (1.0 - u) * rel_angle).abs() <= 1e-9,
                "segment {i}"
            );
            assert!((d.r.transpose() * d.r - Matrix3::identity()).norm() <= 1e-14);
        }
    }
    eprintln!("waypoints: {n} times; max |AD − FD| first {e1:e}, second {e2:e}");
}

#[test]
fn waypoint_motion_hits_every_waypoint_and_is_constant_outside() {
    let (times, poses) = waypoints();
    let w = Waypoints::new(times.clone(), poses.clone()).unwrap();
    assert_eq!(w.times(), times.as_slice());
    let m = Motion::Waypoints(w.clone());
    for (i, (t, p)) in times.iter().zip(w.poses()).enumerate() {
        // Exactly the stored (re-orthonormalised) pose, within round-off of the input.
        let at: Pose<f64> = m.pose_at(*t);
        assert_eq!(at, *p, "waypoint {i}");
        assert!(
            (at.rotation - poses[i].rotation).norm() <= 1e-15,
            "waypoint {i}"
        );
        assert_eq!(at.translation, poses[i].translation, "waypoint {i}");
        // Continuous: just before the waypoint the pose is as close.
        if i > 0 {
            let before = m.pose_at(t - 1e-9);
            assert!(
                (before.rotation - p.rotation).norm() <= 1e-8,
                "waypoint {i}"
            );
            assert!(
                (before.translation - p.translation).norm() <= 1e-8,
                "waypoint {i}"
            );
        }
    }
    for t in [-100.0, -1.0, -1e-12] {
        let d = first(&m, t);
        assert_eq!(d.r, w.poses()[0].rotation);
        assert_eq!(d.p, w.poses()[0].translation);
        assert_eq!(
            (d.dr, d.dp),
            (Matrix3::zeros(), Vector3::zeros()),
            "t = {t}"
        );
    }
    for t in [3.5 + 1e-12, 4.0, 1e3] {
        let d = first(&m, t);
        assert_eq!(d.r, w.poses()[3].rotation);
        assert_eq!(d.p, w.poses()[3].translation);
        assert_eq!(
            (d.dr, d.dp),
            (Matrix3::zeros(), Vector3::zeros()),
            "t = {t}"
        );
    }
    // One waypoint: static.
    let one = Motion::waypoints(vec![1.0], vec![poses[2]]).unwrap();
    for t in [0.0, 1.0, 5.0] {
        let d = first(&one, t);
        assert!((d.r - poses[2].rotation).norm() <= 1e-15);
        assert_eq!(d.dr, Matrix3::zeros());
    }
    // Dense samples interpolate the same way.
    let sampled = Motion::sampled(times.clone(), poses.clone()).unwrap();
    for t in [0.3, 1.7, 3.0] {
        assert_eq!(sampled.pose_at(t), m.pose_at(t));
    }
    // An almost orthonormal rotation (within the accepted 1e-6) is accepted, stored close to the
    // input and no less orthonormal than it (that it is re-orthonormalised exactly, as documented,
    // is `waypoint_rotations_are_reorthonormalised_on_storage`).
    let mut r = poses[1].rotation;
    r[(0, 1)] += 1e-8;
    let input_error = (r.transpose() * r - Matrix3::identity()).norm();
    let w = Waypoints::new(
        vec![0.0, 1.0],
        vec![poses[0], Pose::new(r, Vector3::zeros())],
    )
    .unwrap();
    let stored = w.poses()[1].rotation;
    assert!((stored.transpose() * stored - Matrix3::identity()).norm() <= input_error);
    assert!((stored - r).norm() <= 1e-7);
}

/// `check_pose` (src/geometry/motion.rs) documents that it returns the pose "with an exactly
/// orthonormalised rotation", and `Waypoints::new` that rotations are "re-orthonormalised on
/// storage". nalgebra's `UnitQuaternion::from_rotation_matrix` assumes an orthonormal input and
/// wraps its (non-unit) result with `new_unchecked`, so the stored rotation keeps an
/// orthonormality error of about 0.13 times the input's: 2e-9 for a 1e-8 perturbation, 1e-7 at
/// the accepted limit 1e-6, and world normals `R n` of obstacles at such waypoints are not unit
/// (|n| − 1 ≈ 3e-8). Fixed: `check_pose` normalises the quaternion
/// (`UnitQuaternion::new_normalize(q.into_inner())`).
#[test]
fn waypoint_rotations_are_reorthonormalised_on_storage() {
    let base = rotation(Vector3::new(0.3, 1.0, -0.2), 1.1);
    for perturbation in [1e-10, 1e-8, 5e-7] {
        let mut r = base;
        r[(0, 1)] += perturbation;
        let w = Waypoints::new(vec![0.0], vec![Pose::new(r, Vector3::zeros())]).unwrap();
        let stored = w.poses()[0].rotation;
        let error = (stored.transpose() * stored - Matrix3::identity()).norm();
        assert!(
            error <= 1e-14,
            "input perturbed by {perturbation:e}: stored |RᵀR − I| = {error:e}"
        );
        let cv = Motion::constant_velocity(
            Pose::new(r, Vector3::zeros()),
            Vector3::zeros(),
            Vector3::zeros(),
        )
        .unwrap();
        let start = cv.pose_at(0.0).rotation;
        let error = (start.transpose() * start - Matrix3::identity()).norm();
        assert!(
            error <= 1e-14,
            "constant-velocity start: |RᵀR − I| = {error:e}"
        );
    }
}

#[test]
fn world_halfspaces_of_a_moving_obstacle_differentiate_in_time() {
    let tube =
        ConvexPolyhedron::tube(Vector3::zeros(), Vector3::new(0.1, 0.0, 0.4), 0.05, 8).unwrap();
    let mut rng = Rng(5);
    let pts: Vec<_> = (0..10)
        .map(|_| {
            Vector3::new(
                rng.uniform(-0.2, 0.2),
                rng.uniform(-0.2, 0.2),
                rng.uniform(-0.2, 0.2),
            )
        })
        .collect();
    let hull = ConvexPolyhedron::convex_hull(&pts).unwrap();
    let (cv, _, v, w) = constant_velocity();
    let (times, poses) = waypoints();
    let wp = Motion::waypoints(times, poses).unwrap();
    let (mut e1, mut e2) = (0.0f64, 0.0f64);
    for (motion_name, motion, ts) in [
        ("constant velocity", cv, vec![0.0, 0.4, 1.3, 3.0]),
        ("waypoints", wp, vec![0.3, 1.1, 2.6, 3.2]),
    ] {
        for (shape_name, shape) in [("tube", &tube), ("hull", &hull)] {
            let obstacle = Obstacle::new("moving", vec![shape.clone()], motion.clone()).unwrap();
            let m = shape.num_faces();
            for &t in &ts {
                let what = format!("{shape_name} on {motion_name} at t = {t}");
                assert_eq!(obstacle.pose_at(t), motion.pose_at(t), "{what}");
                let pd: Pose<Dual64> = obstacle.pose_at(Dual64::from(t).derivative());
                let mut nd = vec![Vector3::zeros(); m];
                let mut bd = vec![Dual64::from(0.0); m];
                shape.world_halfspaces(&pd, &mut nd, &mut bd);
                let ph: Pose<HyperDual64> =
                    obstacle.pose_at(HyperDual64::from_re(t).derivative1().derivative2());
                let mut nh = vec![Vector3::zeros(); m];
                let mut bh = vec![HyperDual64::from(0.0); m];
                shape.world_halfspaces(&ph, &mut nh, &mut bh);
                let (hp, hm) = (
                    shape.halfspaces_at(&obstacle.pose_at(t + H)),
                    shape.halfspaces_at(&obstacle.pose_at(t - H)),
                );
                let now = shape.halfspaces_at(&obstacle.pose_at(t));
                // Derivatives of the Dual64 H-form one step either side, for the second.
                let dual_at = |s: f64| {
                    let p: Pose<Dual64> = obstacle.pose_at(Dual64::from(s).derivative());
                    let mut n = vec![Vector3::zeros(); m];
                    let mut b = vec![Dual64::from(0.0); m];
                    shape.world_halfspaces(&p, &mut n, &mut b);
                    (n, b)
                };
                let (np, bp) = dual_at(t + H);
                let (nm, bm) = dual_at(t - H);
                for i in 0..m {
                    assert!(
                        (nd[i].map(|x| x.re) - now.normals[i]).amax() <= 1e-15,
                        "{what}"
                    );
                    assert!((bd[i].re - now.offsets[i]).abs() <= 1e-15, "{what}");
                    let fd_n = (hp.normals[i] - hm.normals[i]) / (2.0 * H);
                    let fd_b = (hp.offsets[i] - hm.offsets[i]) / (2.0 * H);
                    let dn = nd[i].map(|x| x.eps);
                    let a = (dn - fd_n).amax().max((bd[i].eps - fd_b).abs());
                    assert!(a <= FD_TOL, "{what}: face {i} first derivative vs FD {a:e}");
                    let fd2_n = (np[i] - nm[i]).map(|x| x.eps) / (2.0 * H);
                    let fd2_b = (bp[i].eps - bm[i].eps) / (2.0 * H);
                    let d2n = nh[i].map(|x| x.eps1eps2);
                    let b = (d2n - fd2_n).amax().max((bh[i].eps1eps2 - fd2_b).abs());
                    assert!(
                        b <= FD_TOL,
                        "{what}: face {i} second derivative vs FD {b:e}"
                    );
                    assert!((nh[i].map(|x| x.eps1) - dn).norm() <= 1e-14, "{what}");
                    e1 = e1.max(a);
                    e2 = e2.max(b);
                    if motion_name == "constant velocity" {
                        // ṅ_w = ω × n_w, ḃ_w = ṅ_w·r + n_w·v (b_w = b + n_w·r).
                        let pose = obstacle.pose_at(t);
                        let nw = now.normals[i];
                        let ndot = w.cross(&nw);
                        assert!((dn - ndot).norm() <= 1e-14, "{what}");
                        let bdot = ndot.dot(&pose.translation) + nw.dot(&v);
                        assert!((bd[i].eps - bdot).abs() <= 1e-14, "{what}");
                    }
                }
            }
        }
    }
    eprintln!("world H-form: max |AD − FD| first {e1:e}, second {e2:e}");
}

fn poses3() -> Vec<Pose<f64>> {
    waypoints().1[..3].to_vec()
}

#[test]
fn invalid_waypoints_are_rejected_with_the_offending_value() {
    let e = Waypoints::new(vec![0.0, 1.0, 1.0], poses3()).unwrap_err();
    assert_eq!(
        e,
        GeometryError::TimesNotIncreasing {
            index: 2,
            previous: 1.0,
            value: 1.0
        }
    );
    assert_eq!(
        e.to_string(),
        "waypoint time 2 is 1 s, not after time 1 (1 s): times must be strictly increasing"
    );
    let e = Waypoints::new(vec![0.0, 2.0, 1.5], poses3()).unwrap_err();
    assert!(
        matches!(e, GeometryError::TimesNotIncreasing { index: 2, .. }),
        "{e:?}"
    );
    assert!(e.to_string().contains("time 2 is 1.5 s"), "{e}");
    let e = Waypoints::new(vec![3.0, 1.0, 2.0], poses3()).unwrap_err();
    assert!(
        e.to_string()
            .contains("time 1 is 1 s, not after time 0 (3 s)"),
        "{e}"
    );

    let e = Waypoints::new(vec![0.0, 1.0, 2.0], poses3()[..2].to_vec()).unwrap_err();
    assert_eq!(
        e,
        GeometryError::LengthMismatch {
            what: "waypoint times against poses".into(),
            left: 3,
            right: 2
        }
    );
    assert!(e.to_string().contains("3 against 2"), "{e}");
    let e = Motion::waypoints(vec![], vec![]).unwrap_err();
    assert_eq!(e, GeometryError::NoWaypoints);
    assert!(e.to_string().contains("at least 1 waypoint"), "{e}");

    let e = Waypoints::new(vec![0.0, f64::NAN, 2.0], poses3()).unwrap_err();
    assert!(
        matches!(e, GeometryError::NonFinite { ref what, value }
            if what == "waypoint time 1" && value.is_nan()),
        "{e:?}"
    );
    assert!(e.to_string().contains("waypoint time 1 is NaN"), "{e}");
    let e = Motion::sampled(vec![0.0, 1.0, f64::INFINITY], poses3()).unwrap_err();
    assert!(e.to_string().contains("waypoint time 2 is inf"), "{e}");

    let mut bad = poses3();
    bad[1].translation.y = f64::NAN;
    let e = Waypoints::new(vec![0.0, 1.0, 2.0], bad).unwrap_err();
    assert!(
        matches!(e, GeometryError::NonFinite { ref what, .. } if what == "waypoint pose 1"),
        "{e:?}"
    );
    let mut bad = poses3();
    bad[0].rotation *= 1.1;
    let e = Waypoints::new(vec![0.0, 1.0, 2.0], bad).unwrap_err();
    assert!(
        matches!(e, GeometryError::NotARotation { ref what, .. } if what == "waypoint pose 0"),
        "{e:?}"
    );
    assert!(e.to_string().contains("waypoint pose 0"), "{e}");
    let mut bad = poses3();
    bad[2].rotation = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0));
    let e = Waypoints::new(vec![0.0, 1.0, 2.0], bad).unwrap_err();
    assert!(
        matches!(e, GeometryError::NotARotation { det, .. } if det == -1.0),
        "{e:?}"
    );
    assert!(e.to_string().contains("det = -1"), "{e}");
}

#[test]
fn invalid_constant_velocities_are_rejected() {
    let (_, start, v, w) = constant_velocity();
    let e = Motion::constant_velocity(start, Vector3::new(0.0, f64::NAN, 0.0), w).unwrap_err();
    assert!(
        matches!(e, GeometryError::NonFinite { ref what, .. } if what == "linear velocity"),
        "{e:?}"
    );
    assert!(e.to_string().contains("linear velocity is NaN"), "{e}");
    let e = Motion::constant_velocity(start, v, Vector3::new(f64::INFINITY, 0.0, 0.0)).unwrap_err();
    assert!(e.to_string().contains("angular velocity is inf"), "{e}");
    let skewed = Pose::new(start.rotation * 0.5, start.translation);
    let e = Motion::constant_velocity(skewed, v, w).unwrap_err();
    assert!(
        matches!(e, GeometryError::NotARotation { ref what, .. }
            if what == "constant-velocity start pose"),
        "{e:?}"
    );
}

/// `Waypoints::pose_at` at a NaN time: no comparison holds, so `partition_point` would return 0
/// and the segment index `0 − 1` would overflow, while `ConstantVelocity` propagates the NaN into
/// the pose. A NaN time can reach it from an NLP iterate, and the NLP layer would then report a
/// callback panic instead of a non-finite value. Fixed: a NaN time gives a NaN pose.
#[test]
fn waypoint_pose_at_nan_time_propagates_nan() {
    let (times, poses) = waypoints();
    let m = Motion::waypoints(times, poses).unwrap();
    let cv = constant_velocity().0;
    assert!(cv.pose_at(f64::NAN).translation.iter().all(|x| x.is_nan()));
    let at = std::panic::catch_unwind(|| m.pose_at(f64::NAN));
    let pose = at.expect("pose_at(NaN) must not panic");
    assert!(pose.translation.iter().any(|x| x.is_nan()), "{pose:?}");
}

/// `speed_bound` bounds how fast every point within the radius moves: over 1 ms steps of a
/// constant velocity with rotation and of waypoints with a turn, no vertex of a box (radius
/// √3 · 0.1 m) moves farther than the bound times the step.
#[test]
fn speed_bound_covers_every_point_of_the_part() {
    let cube = ConvexPolyhedron::cuboid(Vector3::repeat(0.1)).unwrap();
    let radius = 0.1 * 3.0_f64.sqrt();
    let turn = Rotation3::from_axis_angle(&Unit::new_normalize(Vector3::new(1.0, 2.0, 0.5)), 1.2);
    let motions = [
        Motion::constant_velocity(
            Pose::from_translation(Vector3::new(0.3, 0.0, 0.2)),
            Vector3::new(0.4, -0.1, 0.2),
            Vector3::new(0.0, 1.5, -0.7),
        )
        .unwrap(),
        Motion::waypoints(
            vec![0.0, 0.5, 1.5],
            vec![
                Pose::identity(),
                Pose::new(*turn.matrix(), Vector3::new(0.2, 0.0, 0.0)),
                Pose::new(*turn.matrix(), Vector3::new(0.2, 0.3, -0.1)),
            ],
        )
        .unwrap(),
    ];
    for motion in &motions {
        let mut tightest = 0.0_f64;
        for k in 0..2000 {
            let (t_a, t_b) = (k as f64 * 1e-3, (k + 1) as f64 * 1e-3);
            let bound = motion.speed_bound(t_a, t_b, radius) * (t_b - t_a);
            let (a, b) = (motion.pose_at(t_a), motion.pose_at(t_b));
            let moved = cube
                .vertices()
                .iter()
                .map(|v| (b.transform_point(v) - a.transform_point(v)).norm())
                .fold(0.0, f64::max);
            assert!(moved <= bound + 1e-12, "t = {t_a}: moved {moved} > {bound}");
            if bound > 0.0 {
                tightest = tightest.max(moved / bound);
            }
        }
        assert!(tightest > 0.5, "the bound is loose everywhere ({tightest})");
    }
    assert_eq!(
        Motion::Static(Pose::identity()).speed_bound(0.0, 1.0, radius),
        0.0
    );
}

/// The segments that `speed_bound` looks at are the ones that meet the interval: on a dense
/// recorded motion (200 segments of varied speed) it equals the largest segment speed over the
/// segments that overlap, for intervals inside, across and outside the recorded times.
#[test]
fn speed_bound_of_dense_waypoints_takes_the_overlapping_segments() {
    let mut rng = Rng(11);
    let times: Vec<f64> = (0..=200).map(|k| 0.01 * k as f64).collect();
    let poses: Vec<Pose<f64>> = times
        .iter()
        .map(|_| {
            Pose::from_translation(Vector3::new(
                rng.uniform(-0.1, 0.1),
                rng.uniform(-0.1, 0.1),
                0.0,
            ))
        })
        .collect();
    let motion = Motion::waypoints(times.clone(), poses.clone()).unwrap();
    for (t_a, t_b) in [
        (0.0, 0.05),
        (0.333, 0.337),
        (1.234, 1.9),
        (-1.0, 0.015),
        (1.995, 3.0),
        (2.5, 3.0),
    ] {
        let expected = (0..200)
            .filter(|&i| times[i] < t_b && times[i + 1] > t_a)
            .map(|i| (poses[i + 1].translation - poses[i].translation).norm() / 0.01)
            .fold(0.0, f64::max);
        let bound = motion.speed_bound(t_a, t_b, 0.0);
        assert!(
            (bound - expected).abs() <= 1e-12 * expected.max(1.0),
            "[{t_a}, {t_b}]: {bound} vs {expected}"
        );
    }
}

/// `shifted(dt).pose_at(t) == pose_at(t + dt)` for every kind of motion (a re-plan's clock).
#[test]
fn a_shifted_motion_is_the_same_motion_on_a_later_clock() {
    let start = Pose::new(
        *Rotation3::from_euler_angles(0.3, -0.2, 0.9).matrix(),
        Vector3::new(0.2, 0.15, 0.3),
    );
    let turning = Motion::constant_velocity(
        start,
        Vector3::new(0.5, -0.1, 0.0),
        Vector3::new(0.0, 0.4, 0.7),
    )
    .unwrap();
    let end = Pose::new(
        *Rotation3::from_euler_angles(-0.5, 0.1, 0.2).matrix(),
        Vector3::new(0.9, 0.0, 0.4),
    );
    let waypoints = Motion::waypoints(vec![0.0, 0.7, 1.5], vec![start, end, start]).unwrap();
    for motion in [Motion::Static(start), turning, waypoints] {
        for dt in [0.0, 0.35, 1.2] {
            let shifted = motion.shifted(dt);
            for t in [-0.5, 0.0, 0.2, 0.9, 2.0] {
                let (a, b) = (shifted.pose_at(t), motion.pose_at(t + dt));
                assert!(
                    (a.translation - b.translation).norm() < 1e-12,
                    "{motion:?} {dt} {t}"
                );
                assert!(
                    (a.rotation - b.rotation).norm() < 1e-12,
                    "{motion:?} {dt} {t}"
                );
            }
        }
    }
}
