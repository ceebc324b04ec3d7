//! Geometric paths: derivatives against finite differences, continuity, interpolation, the
//! Cartesian line within 1e-6 m of the line at 1,000 samples, and the errors.

mod common;

use common::{project_panda, rel_err, repo_path, Rng};
use nalgebra::{DVector, Vector3};
use num_dual::Dual64;
use toppath::algorithm::{frame_pose, AttachedFrame, RobotData};
use toppath::path::{
    CartesianPath, CartesianSettings, EndCondition, GeometricPath, JointLine, JointSpline,
    OrientationMode, Parametrisation, PathError,
};
use toppath::robot::{LimitOverride, RobotModel, UrdfOptions};
use toppath::spatial::Pose;

const QA: [f64; 7] = [-0.9, 0.2, 0.0, -1.8, 0.0, 2.0, 0.785];
const QB: [f64; 7] = [0.9, 0.2, 0.0, -1.8, 0.0, 2.0, 0.785];

/// Max relative error of q' and q'' against central differences at `m` random s.
fn fd_check(path: &dyn GeometricPath, m: usize, seed: u64) -> (f64, f64) {
    let mut rng = Rng(seed);
    let h = 1e-5;
    let (mut e1, mut e2) = (0.0f64, 0.0f64);
    for _ in 0..m {
        let s = rng.uniform(h, 1.0 - h);
        let p = path.evaluate(s).unwrap();
        let pp = path.evaluate(s + h).unwrap();
        let pm = path.evaluate(s - h).unwrap();
        let d1 = (&pp.q - &pm.q) / (2.0 * h);
        let d2 = (&pp.dq - &pm.dq) / (2.0 * h);
        e1 = e1.max(rel_err(p.dq.as_slice(), d1.as_slice()));
        e2 = e2.max(rel_err(p.ddq.as_slice(), d2.as_slice()));
    }
    (e1, e2)
}

fn waypoints() -> Vec<DVector<f64>> {
    vec![
        DVector::from_column_slice(&QA),
        DVector::from_column_slice(&[-0.3, 0.4, 0.2, -1.6, 0.1, 1.8, 0.5]),
        DVector::from_column_slice(&[0.2, 0.1, -0.1, -2.0, -0.2, 2.2, 0.9]),
        DVector::from_column_slice(&[0.5, 0.3, 0.0, -1.7, 0.0, 2.1, 0.7]),
        DVector::from_column_slice(&QB),
    ]
}

#[test]
fn joint_line_derivatives_and_errors() {
    let line = JointLine::new(&QA, &QB).unwrap();
    let p = GeometricPath::<f64>::evaluate(&line, 0.25).unwrap();
    assert!((p.q[0] - (-0.45)).abs() < 1e-15);
    assert_eq!(p.dq[0], 1.8);
    assert!(p.ddq.iter().all(|&x| x == 0.0));
    let (e1, _) = fd_check(&line, 20, 1);
    assert!(e1 < 1e-9);
    assert_eq!(JointLine::new(&QA, &QA).unwrap_err(), PathError::ZeroLength);
    assert!(matches!(
        JointLine::new(&QA, &QB[..6]).unwrap_err(),
        PathError::Dimension { .. }
    ));
    assert!(matches!(
        GeometricPath::<f64>::evaluate(&line, 1.5).unwrap_err(),
        PathError::OutOfRange { s } if s == 1.5
    ));
    assert!(GeometricPath::<f64>::evaluate(&line, f64::NAN).is_err());
}

#[test]
fn spline_interpolates_is_c2_and_its_derivatives_match_finite_differences() {
    for param in [Parametrisation::ChordLength, Parametrisation::Uniform] {
        for end in [EndCondition::Natural, EndCondition::NotAKnot] {
            let w = waypoints();
            let sp = JointSpline::through(&w, param, end).unwrap();
            for (k, &t) in sp.knots().iter().enumerate() {
                let p = GeometricPath::<f64>::evaluate(&sp, t).unwrap();
                assert!((&p.q - &w[k]).amax() < 1e-13, "{param:?} {end:?} knot {k}");
            }
            // C2 at interior knots: one-sided limits agree.
            for &t in &sp.knots()[1..sp.knots().len() - 1] {
                let l = GeometricPath::<f64>::evaluate(&sp, t - 1e-9).unwrap();
                let r = GeometricPath::<f64>::evaluate(&sp, t + 1e-9).unwrap();
                assert!((&l.dq - &r.dq).amax() < 1e-6);
                assert!((&l.ddq - &r.ddq).amax() < 1e-5);
            }
            if end == EndCondition::Natural {
                let p0 = GeometricPath::<f64>::evaluate(&sp, 0.0).unwrap();
                assert!(p0.ddq.amax() < 1e-12);
            }
            let (e1, e2) = fd_check(&sp, 200, 2);
            assert!(e1 < 1e-7 && e2 < 1e-6, "{param:?} {end:?}: {e1:e} {e2:e}");
        }
    }
}

#[test]
fn chord_length_knots_are_proportional_to_joint_distances() {
    let w = waypoints();
    let sp = JointSpline::through(&w, Parametrisation::ChordLength, EndCondition::Natural).unwrap();
    let chords: Vec<f64> = (1..w.len()).map(|i| (&w[i] - &w[i - 1]).norm()).collect();
    let total: f64 = chords.iter().sum();
    assert!((sp.knots()[1] - chords[0] / total).abs() < 1e-15);
}

#[test]
fn not_a_knot_reproduces_a_cubic() {
    let f = |t: f64| 0.3 - 1.2 * t + 2.0 * t * t - 0.7 * t * t * t;
    let knots = [0.0, 0.15, 0.4, 0.7, 1.0];
    let w: Vec<DVector<f64>> = knots
        .iter()
        .map(|&t| DVector::from_element(1, f(t)))
        .collect();
    let sp = JointSpline::with_knots(&knots, &w, EndCondition::NotAKnot).unwrap();
    for i in 0..=50 {
        let t = i as f64 / 50.0;
        let p = GeometricPath::<f64>::evaluate(&sp, t).unwrap();
        assert!((p.q[0] - f(t)).abs() < 1e-14);
        assert!((p.ddq[0] - (4.0 - 4.2 * t)).abs() < 1e-12);
    }
}

#[test]
fn a_dual_parameter_differentiates_the_spline() {
    let sp = JointSpline::through(
        &waypoints(),
        Parametrisation::ChordLength,
        EndCondition::NotAKnot,
    )
    .unwrap();
    let s = 0.37;
    let p = GeometricPath::<f64>::evaluate(&sp, s).unwrap();
    let d = GeometricPath::<Dual64>::evaluate(&sp, Dual64::new(s, 1.0)).unwrap();
    for i in 0..7 {
        assert!((d.q[i].re - p.q[i]).abs() < 1e-15);
        assert!((d.q[i].eps - p.dq[i]).abs() < 1e-12);
        assert!((d.dq[i].eps - p.ddq[i]).abs() < 1e-12);
    }
}

#[test]
fn degenerate_waypoints_are_rejected() {
    let mut w = waypoints();
    w.insert(2, w[1].clone());
    let e =
        JointSpline::through(&w, Parametrisation::ChordLength, EndCondition::Natural).unwrap_err();
    assert!(
        matches!(e, PathError::DuplicateWaypoint { index: 2, .. }),
        "{e:?}"
    );
    let same = vec![w[0].clone(), w[0].clone(), w[0].clone()];
    let e =
        JointSpline::through(&same, Parametrisation::Uniform, EndCondition::Natural).unwrap_err();
    assert_eq!(e, PathError::ZeroLength);
    let e =
        JointSpline::through(&w[..1], Parametrisation::Uniform, EndCondition::Natural).unwrap_err();
    assert!(matches!(
        e,
        PathError::TooFewWaypoints { got: 1, needed: 2 }
    ));
    let mut bad = waypoints();
    bad[3][2] = f64::NAN;
    let e =
        JointSpline::through(&bad, Parametrisation::Uniform, EndCondition::Natural).unwrap_err();
    assert!(matches!(e, PathError::NonFinite { index: 3, .. }));
    let e = JointSpline::with_knots(
        &[0.0, 0.5, 0.5, 0.7, 1.0],
        &waypoints(),
        EndCondition::Natural,
    )
    .unwrap_err();
    assert!(matches!(e, PathError::BadKnots { index: 2, .. }));
}

fn tcp(model: &RobotModel) -> AttachedFrame {
    AttachedFrame::at(model.frame_id("panda_hand_tcp").unwrap())
}

#[test]
fn cartesian_line_stays_on_the_line() {
    let model = project_panda();
    let frame = tcp(&model);
    let mut data = RobotData::new(&model);
    let start = frame_pose(&model, &mut data, &QA, frame.frame).unwrap();
    let mut end = start;
    end.translation += Vector3::new(0.05, 0.3, 0.1);
    let path = CartesianPath::line(
        &model,
        &frame,
        &start,
        &end,
        OrientationMode::Fixed,
        &QA,
        &CartesianSettings::default(),
    )
    .unwrap();
    let a = start.translation;
    let u = (end.translation - a).normalize();
    let (mut dist, mut rot, mut along_err) = (0.0f64, 0.0f64, 0.0f64);
    let len = (end.translation - a).norm();
    for i in 0..1000 {
        let s = (i as f64 + 0.5) / 1000.0;
        let p = GeometricPath::<f64>::evaluate(&path, s).unwrap();
        let pose = frame_pose(&model, &mut data, p.q.as_slice(), frame.frame).unwrap();
        let d = pose.translation - a;
        dist = dist.max((d - u * d.dot(&u)).norm());
        along_err = along_err.max((d.dot(&u) - s * len).abs());
        rot = rot.max((pose.rotation - start.rotation).amax());
    }
    println!(
        "Cartesian line: {} intervals, max distance from the line {dist:.2e} m at 1000 samples, \
         max error along the line {along_err:.2e} m, orientation {rot:.2e}",
        path.intervals()
    );
    assert!(dist < 1e-6, "{dist:e}");
    assert!(along_err < 1e-6);
    assert!(rot < 1e-6);
    let (e1, e2) = fd_check(&path, 100, 3);
    assert!(e1 < 1e-6 && e2 < 1e-4, "{e1:e} {e2:e}");
}

#[test]
fn cartesian_polyline_with_interpolated_orientation_follows_its_target() {
    let model = project_panda();
    let frame = AttachedFrame::with_offset(
        model.frame_id("panda_link7").unwrap(),
        Pose::from_translation(Vector3::new(0.0, 0.0, 0.2)),
    );
    let mut data = RobotData::new(&model);
    let p0 = toppath::algorithm::attached_frame_pose(&model, &mut data, &QA, &frame).unwrap();
    let turn = |rpy: [f64; 3], dx: [f64; 3]| {
        let r = Pose::<f64>::from_xyz_rpy([0.0; 3], rpy);
        Pose::new(r.rotation * p0.rotation, p0.translation + Vector3::from(dx))
    };
    let poses = [
        p0,
        turn([0.0, 0.0, 0.3], [0.0, 0.2, 0.0]),
        turn([0.2, 0.0, 0.3], [0.1, 0.3, 0.1]),
    ];
    let path = CartesianPath::polyline(
        &model,
        &frame,
        &poses,
        OrientationMode::Interpolated,
        &QA,
        &CartesianSettings::default(),
    )
    .unwrap();
    let mut worst = 0.0f64;
    for i in 0..=1000 {
        let s = i as f64 / 1000.0;
        let p = GeometricPath::<f64>::evaluate(&path, s).unwrap();
        let pose =
            toppath::algorithm::attached_frame_pose(&model, &mut data, p.q.as_slice(), &frame)
                .unwrap();
        let t = path.target(s);
        worst = worst.max((pose.translation - t.translation).norm());
        worst = worst.max((pose.rotation - t.rotation).amax());
    }
    println!(
        "Cartesian polyline: {} intervals, max deviation {worst:.2e}",
        path.intervals()
    );
    assert!(worst < 1e-6, "{worst:e}");
}

#[test]
fn an_unreachable_line_gives_the_ik_error() {
    let model = RobotModel::from_urdf_file(
        repo_path("../shared/robots/ur5_robot.urdf"),
        &UrdfOptions::new("base_link", "wrist_3_link"),
    )
    .unwrap();
    let frame = AttachedFrame::at(model.frame_id("tool0").unwrap());
    let seed = [0.3, -1.2, 1.4, -1.6, -1.5, 0.2];
    let mut data = RobotData::new(&model);
    let start = frame_pose(&model, &mut data, &seed, frame.frame).unwrap();
    let mut end = start;
    end.translation = Vector3::new(2.5, 1.5, 0.5); // UR5 reach is about 0.85 m
    let e = CartesianPath::line(
        &model,
        &frame,
        &start,
        &end,
        OrientationMode::Fixed,
        &seed,
        &CartesianSettings::default(),
    )
    .unwrap_err();
    println!("{e}");
    match e {
        PathError::IkResidual {
            s, position_error, ..
        } => {
            assert!(s > 0.0 && s <= 1.0);
            assert!(position_error > 1e-6);
            // The part before s is reachable: the distance to the base grows along the line.
            let before = (start.translation + (end.translation - start.translation) * s).norm();
            assert!(before > 0.8, "failed at {before} m from the base");
        }
        other => panic!("expected the IK error, got {other:?}"),
    }
}

#[test]
fn a_joint_limit_crossing_is_reported_with_s_and_joint() {
    let model = RobotModel::from_urdf_file(
        repo_path("robots/panda.urdf"),
        &UrdfOptions::new("panda_link0", "panda_link7").limit_override(
            "panda_joint1",
            LimitOverride {
                lower: Some(-0.95),
                upper: Some(-0.85),
                ..Default::default()
            },
        ),
    )
    .unwrap();
    let frame = tcp(&model);
    let mut data = RobotData::new(&model);
    let start = frame_pose(&model, &mut data, &QA, frame.frame).unwrap();
    let mut end = start;
    end.translation += Vector3::new(0.0, 0.4, 0.0);
    let e = CartesianPath::line(
        &model,
        &frame,
        &start,
        &end,
        OrientationMode::Fixed,
        &QA,
        &CartesianSettings::default(),
    )
    .unwrap_err();
    println!("{e}");
    assert!(
        matches!(&e, PathError::JointLimit { s, joint, .. } if joint == "panda_joint1" && *s > 0.0 && *s < 1.0),
        "{e:?}"
    );
}

#[test]
fn cartesian_errors_name_the_problem() {
    let model = project_panda();
    let frame = tcp(&model);
    let mut data = RobotData::new(&model);
    let start = frame_pose(&model, &mut data, &QA, frame.frame).unwrap();
    let settings = CartesianSettings::default();
    let e = CartesianPath::line(
        &model,
        &frame,
        &start,
        &start,
        OrientationMode::Fixed,
        &QA,
        &settings,
    )
    .unwrap_err();
    assert_eq!(e, PathError::ZeroLength);
    let mut end = start;
    end.translation.x += 0.1;
    let e = CartesianPath::polyline(
        &model,
        &frame,
        &[start, end, end],
        OrientationMode::Fixed,
        &QA,
        &settings,
    )
    .unwrap_err();
    assert!(matches!(e, PathError::DuplicateWaypoint { index: 2, .. }));
    let e = CartesianPath::line(
        &model,
        &frame,
        &start,
        &end,
        OrientationMode::Fixed,
        &QA[..6],
        &settings,
    )
    .unwrap_err();
    assert!(matches!(
        e,
        PathError::Dimension {
            argument: "seed",
            ..
        }
    ));
    let bad = CartesianSettings {
        tolerance: -1.0,
        ..settings
    };
    let e = CartesianPath::line(
        &model,
        &frame,
        &start,
        &end,
        OrientationMode::Fixed,
        &QA,
        &bad,
    )
    .unwrap_err();
    assert!(matches!(
        e,
        PathError::InvalidSetting {
            name: "tolerance",
            ..
        }
    ));
}

/// `joint_travel` bounds how far every joint moves between any two path positions of an
/// interval (the barrier proof relies on it): checked on 400 random intervals of the line
/// (exact there) and of the spline, against 200 samples of each interval.
#[test]
fn joint_travel_bounds_every_move_inside_an_interval() {
    let line = JointLine::new(&QA, &QB).unwrap();
    let spline = JointSpline::through(
        &waypoints(),
        Parametrisation::ChordLength,
        EndCondition::Natural,
    )
    .unwrap();
    let mut rng = Rng(7);
    for path in [&line as &dyn GeometricPath, &spline] {
        let mut tightest = 0.0_f64;
        for _ in 0..400 {
            let s_a = rng.uniform(0.0, 1.0);
            let s_b = (s_a + rng.uniform(0.0, 0.2)).min(1.0);
            let travel = path
                .joint_travel(s_a, s_b)
                .expect("joint paths bound their travel");
            let samples: Vec<DVector<f64>> = (0..=200)
                .map(|k| {
                    path.evaluate(s_a + (s_b - s_a) * k as f64 / 200.0)
                        .unwrap()
                        .q
                })
                .collect();
            for i in 0..path.dof() {
                let (lo, hi) = samples
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |m, q| {
                        (m.0.min(q[i]), m.1.max(q[i]))
                    });
                assert!(
                    hi - lo <= travel[i] + 1e-12,
                    "joint {i}: {} > {}",
                    hi - lo,
                    travel[i]
                );
                if travel[i] > 1e-9 {
                    tightest = tightest.max((hi - lo) / travel[i]);
                }
            }
        }
        // Not vacuous: the bound is nearly reached (exact for the line).
        assert!(tightest > 0.9, "the bound is loose everywhere ({tightest})");
    }
}
