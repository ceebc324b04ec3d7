//! The projected dynamics reproduce the inverse dynamics along a path:
//! `m(s) s̈ + c(s) ṡ² + g(s) = RNEA(q(s), q'(s) ṡ, q''(s) ṡ² + q'(s) s̈)` at random
//! `(s, ṡ, s̈)` to 1e-10, on a joint line, a joint spline and a Cartesian line.

mod common;

use common::{project_panda, rel_err, Rng};
use nalgebra::{DVector, Vector3};
use num_dual::Dual64;
use toppath::algorithm::{frame_pose, rnea, AttachedFrame, RobotData};
use toppath::path::{
    CartesianPath, CartesianSettings, EndCondition, GeometricPath, JointLine, JointSpline,
    OrientationMode, Parametrisation,
};
use toppath::path_dynamics::{
    path_dynamics_at, path_dynamics_on_grid, DynamicsError, PathDynamicsGrid,
};

const QA: [f64; 7] = [-0.9, 0.2, 0.0, -1.8, 0.0, 2.0, 0.785];
const QB: [f64; 7] = [0.9, 0.2, 0.0, -1.8, 0.0, 2.0, 0.785];

fn paths(model: &toppath::robot::RobotModel) -> Vec<Box<dyn GeometricPath>> {
    let line = JointLine::new(&QA, &QB).unwrap();
    let spline = JointSpline::through(
        &[
            DVector::from_column_slice(&QA),
            DVector::from_column_slice(&[-0.2, 0.5, 0.3, -1.5, 0.2, 1.7, 0.4]),
            DVector::from_column_slice(&[0.4, 0.1, -0.2, -2.1, -0.1, 2.3, 1.0]),
            DVector::from_column_slice(&QB),
        ],
        Parametrisation::ChordLength,
        EndCondition::NotAKnot,
    )
    .unwrap();
    let frame = AttachedFrame::at(model.frame_id("panda_hand_tcp").unwrap());
    let mut data = RobotData::new(model);
    let start = frame_pose(model, &mut data, &QA, frame.frame).unwrap();
    let mut end = start;
    end.translation += Vector3::new(0.0, 0.3, -0.1);
    let cart = CartesianPath::line(
        model,
        &frame,
        &start,
        &end,
        OrientationMode::Fixed,
        &QA,
        &CartesianSettings::default(),
    )
    .unwrap();
    vec![Box::new(line), Box::new(spline), Box::new(cart)]
}

#[test]
fn projected_dynamics_reproduce_rnea_along_the_path() {
    let model = project_panda();
    let mut data = RobotData::new(&model);
    let mut rng = Rng(99);
    let mut worst = 0.0f64;
    for path in paths(&model) {
        for _ in 0..200 {
            let (s, sd, sdd) = (
                rng.uniform(0.0, 1.0),
                rng.uniform(0.0, 3.0),
                rng.uniform(-5.0, 5.0),
            );
            let d = path_dynamics_at(&model, &mut data, path.as_ref(), s).unwrap();
            let tau_proj = d.torque(sdd, sd * sd);
            let p = path.evaluate(s).unwrap();
            let qd = &p.dq * sd;
            let qdd = &p.ddq * (sd * sd) + &p.dq * sdd;
            let tau = rnea(
                &model,
                &mut data,
                p.q.as_slice(),
                qd.as_slice(),
                qdd.as_slice(),
            )
            .unwrap();
            worst = worst.max(rel_err(tau_proj.as_slice(), tau.as_slice()));
        }
    }
    println!("m sdd + c sd^2 + g vs RNEA: max relative error {worst:.2e}");
    assert!(worst < 1e-10, "{worst:e}");
}

#[test]
fn the_grid_matches_single_evaluations() {
    let model = project_panda();
    let mut data = RobotData::new(&model);
    let line = JointLine::new(&QA, &QB).unwrap();
    let mut grid = PathDynamicsGrid::midpoints(7, 50);
    path_dynamics_on_grid(&model, &mut data, &line, &mut grid).unwrap();
    assert_eq!(grid.len(), 50);
    assert!((grid.s()[0] - 0.01).abs() < 1e-15);
    for k in [0, 17, 49] {
        let d = path_dynamics_at(&model, &mut data, &line, grid.s()[k]).unwrap();
        assert_eq!(grid.m().column(k), d.m);
        assert_eq!(grid.c().column(k), d.c);
        assert_eq!(grid.g().column(k), d.g);
        assert_eq!(grid.torque(k, 0.3, 0.7), d.torque(0.3, 0.7));
    }
    // Wrong sizes are reported, not panicked on.
    let mut small = PathDynamicsGrid::midpoints(6, 10);
    assert!(matches!(
        path_dynamics_on_grid(&model, &mut data, &line, &mut small),
        Err(DynamicsError::Grid { .. })
    ));
    let short = JointLine::new(&QA[..6], &QB[..6]).unwrap();
    assert!(matches!(
        path_dynamics_at(&model, &mut data, &short, 0.5),
        Err(DynamicsError::PathSize { path: 6, model: 7 })
    ));
    assert!(PathDynamicsGrid::new(7, vec![0.5, 1.2]).is_err());
}

#[test]
fn a_dual_parameter_differentiates_the_projected_dynamics() {
    let model = project_panda();
    let spline = JointSpline::through(
        &[
            DVector::from_column_slice(&QA),
            DVector::from_column_slice(&[-0.2, 0.5, 0.3, -1.5, 0.2, 1.7, 0.4]),
            DVector::from_column_slice(&QB),
        ],
        Parametrisation::ChordLength,
        EndCondition::Natural,
    )
    .unwrap();
    let mut dd = RobotData::<Dual64>::new(&model);
    let mut df = RobotData::<f64>::new(&model);
    let s = 0.42;
    let d = path_dynamics_at(&model, &mut dd, &spline, Dual64::new(s, 1.0)).unwrap();
    let h = 1e-6;
    let p = path_dynamics_at(&model, &mut df, &spline, s + h).unwrap();
    let m = path_dynamics_at(&model, &mut df, &spline, s - h).unwrap();
    for (dual, (plus, minus)) in [
        (&d.m, (&p.m, &m.m)),
        (&d.c, (&p.c, &m.c)),
        (&d.g, (&p.g, &m.g)),
    ] {
        let ad: Vec<f64> = dual.iter().map(|x| x.eps).collect();
        let fd: Vec<f64> = (plus - minus).iter().map(|x| x / (2.0 * h)).collect();
        assert!(rel_err(&ad, &fd) < 1e-6);
    }
}
