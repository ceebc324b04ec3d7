//! Free-space time-optimal path following (problem 5) on the box_conveyor path, against toppra
//! and with the independent checker.

use std::sync::OnceLock;

use toppath::experiments::box_conveyor;
use toppath::nlp::SolveStatus;
use toppath::path::JointLine;
use toppath::robot::RobotModel;
use toppath::topp::{
    check_trajectory, solve_free_space, FreeSpaceSettings, FreeSpaceSolution, Grid, GridSpec,
    Limits, Timing, ToppError,
};

fn model() -> &'static RobotModel {
    static MODEL: OnceLock<RobotModel> = OnceLock::new();
    MODEL.get_or_init(|| box_conveyor::robot().expect("the project's Panda loads"))
}

fn solve(limits: &Limits, settings: &FreeSpaceSettings) -> Result<FreeSpaceSolution, ToppError> {
    solve_free_space(model(), &box_conveyor::path(), limits, settings)
}

/// toppra's duration on the same problem (tools/toppra_reference.py, 1000 grid points).
fn toppra_duration() -> f64 {
    let text = include_str!("fixtures/toppra_box_conveyor.json");
    let v: serde_json::Value = serde_json::from_str(text).unwrap();
    v["duration"].as_f64().unwrap()
}

#[test]
fn matches_toppra_within_0_2_percent_at_n_400_and_certifies() {
    let limits = box_conveyor::limits(model());
    let sol = solve(&limits, &FreeSpaceSettings::with_intervals(400)).unwrap();
    assert_eq!(sol.status, SolveStatus::Optimal);
    let reference = toppra_duration();
    let rel = (sol.duration - reference).abs() / reference;
    assert!(
        rel < 2e-3,
        "T = {} s, toppra {reference} s, relative difference {rel:.2e}",
        sol.duration
    );
    // The checker at 1 kHz and 10 samples per interval finds nothing beyond 1e-4.
    assert!(sol.check.max_violation() <= 1e-4, "{:#?}", sol.check);
    assert!(sol.is_certified());
    // Time-optimal: some limit is active (within 1e-3 of a torque or velocity limit).
    assert!(sol.check.torque.relative_excess > -1e-3 || sol.check.velocity.relative_excess > -1e-3);
    assert!(sol.check.samples >= 400 * 10);
}

#[test]
fn matches_toppra_within_1_percent_at_n_50_and_certifies() {
    let limits = box_conveyor::limits(model());
    let sol = solve(&limits, &FreeSpaceSettings::with_intervals(50)).unwrap();
    assert_eq!(sol.status, SolveStatus::Optimal);
    let reference = toppra_duration();
    let rel = (sol.duration - reference).abs() / reference;
    assert!(
        rel < 1e-2,
        "T = {} s, toppra {reference} s, relative difference {rel:.2e}",
        sol.duration
    );
    assert!(sol.check.max_violation() <= 1e-4, "{:#?}", sol.check);
    // Grid values are consistent: b_{k+1} − b_k = 2 a_k Δs and t increases to T.
    let t = &sol.timing;
    for k in 0..50 {
        assert!((t.b[k + 1] - t.b[k] - 2.0 * t.a[k] * (t.s[k + 1] - t.s[k])).abs() < 1e-12);
        assert!(t.t[k + 1] > t.t[k]);
    }
    assert_eq!(t.b[0], 0.0);
    assert_eq!(t.b[50], 0.0);
    assert_eq!(sol.midpoint_torques.len(), 50);
}

#[test]
fn a_perturbed_trajectory_is_flagged_by_the_checker() {
    let limits = box_conveyor::limits(model());
    let sol = solve(&limits, &FreeSpaceSettings::with_intervals(50)).unwrap();
    let grid = Grid::uniform(50).unwrap();
    // 3 % faster everywhere: over the velocity limit where it was active, and torques grow.
    let faster: Vec<f64> = sol.timing.b.iter().map(|b| b * 1.03).collect();
    let timing = Timing::new(&grid, &faster).unwrap();
    let report = check_trajectory(
        model(),
        &box_conveyor::path(),
        &timing,
        &limits,
        &Default::default(),
    )
    .unwrap();
    assert!(report.max_violation() > 1e-2, "{report:#?}");
    // One node pushed up by 10 %: a local torque or velocity spike.
    let mut bumped = sol.timing.b.clone();
    bumped[25] *= 1.1;
    let timing = Timing::new(&grid, &bumped).unwrap();
    let report = check_trajectory(
        model(),
        &box_conveyor::path(),
        &timing,
        &limits,
        &Default::default(),
    )
    .unwrap();
    assert!(report.max_violation() > 1e-3, "{report:#?}");
}

#[test]
fn non_zero_boundary_speeds() {
    let limits = box_conveyor::limits(model());
    let rest = solve(&limits, &FreeSpaceSettings::with_intervals(100)).unwrap();
    let settings = FreeSpaceSettings {
        start_speed: 0.6,
        end_speed: 0.4,
        ..FreeSpaceSettings::with_intervals(100)
    };
    let sol = solve(&limits, &settings).unwrap();
    assert_eq!(sol.status, SolveStatus::Optimal);
    assert!((sol.timing.b[0] - 0.36).abs() < 1e-12 && (sol.timing.b[100] - 0.16).abs() < 1e-12);
    assert!(
        sol.duration < rest.duration,
        "{} vs {}",
        sol.duration,
        rest.duration
    );
    assert!(sol.is_certified(), "{:#?}", sol.check);
}

#[test]
fn boundary_speed_above_the_velocity_limit_is_an_error() {
    let limits = box_conveyor::limits(model());
    // Joint 1 moves 1.8 rad over the path at ≤ 2.175 rad/s: ṡ ≤ 1.208 1/s.
    let settings = FreeSpaceSettings {
        start_speed: 1.5,
        ..FreeSpaceSettings::with_intervals(50)
    };
    let err = solve(&limits, &settings).unwrap_err();
    assert!(
        matches!(err, ToppError::BoundarySpeed { which: "start", .. }),
        "{err}"
    );
    assert!(err.to_string().contains("1.20"), "{err}");
    let settings = FreeSpaceSettings {
        end_speed: -0.1,
        ..FreeSpaceSettings::with_intervals(50)
    };
    assert!(matches!(
        solve(&limits, &settings).unwrap_err(),
        ToppError::BoundarySpeed { which: "end", .. }
    ));
}

#[test]
fn acceleration_limits_are_respected_and_cost_time() {
    let free = box_conveyor::limits(model());
    let limits = free.clone().with_acceleration(&[3.0; 7]);
    let base = solve(&free, &FreeSpaceSettings::with_intervals(100)).unwrap();
    let sol = solve(&limits, &FreeSpaceSettings::with_intervals(100)).unwrap();
    assert_eq!(sol.status, SolveStatus::Optimal);
    let acc = sol.check.acceleration.expect("acceleration is checked");
    assert!(acc.violation() <= 1e-4, "{acc:?}");
    // The limit binds: the worst sample sits on it, and the motion is slower.
    assert!(acc.relative_excess > -1e-3, "{acc:?}");
    assert!(
        sol.duration > base.duration * 1.01,
        "{} vs {}",
        sol.duration,
        base.duration
    );
    assert!(sol.is_certified());
}

#[test]
fn asymmetric_torque_limits() {
    // Joint 1 turns about the vertical axis (no gravity torque); allow only 20 N m of braking.
    let limits = box_conveyor::limits(model())
        .with_torque(0, -20.0, 87.0)
        .unwrap();
    let symmetric = solve(
        &box_conveyor::limits(model()),
        &FreeSpaceSettings::with_intervals(100),
    )
    .unwrap();
    let sol = solve(&limits, &FreeSpaceSettings::with_intervals(100)).unwrap();
    assert_eq!(sol.status, SolveStatus::Optimal);
    assert!(sol.is_certified(), "{:#?}", sol.check);
    assert!(sol.duration > symmetric.duration);
    // The braking limit is reached: the smallest midpoint torque of joint 1 is -20 N m.
    let min_tau1 = sol
        .midpoint_torques
        .iter()
        .map(|t| t[0])
        .fold(f64::INFINITY, f64::min);
    let max_tau1 = sol
        .midpoint_torques
        .iter()
        .map(|t| t[0])
        .fold(f64::NEG_INFINITY, f64::max);
    assert!((min_tau1 + 20.0).abs() < 0.05, "min tau_1 = {min_tau1}");
    assert!(
        max_tau1 > 20.5,
        "max tau_1 = {max_tau1}: acceleration should use more than 20 N m"
    );
}

#[test]
fn a_path_infeasible_under_gravity_is_reported_with_s_and_joint() {
    // Joint 2 (shoulder) holds the arm against gravity: 5 N m cannot.
    let limits = box_conveyor::limits(model())
        .with_torque(1, -5.0, 5.0)
        .unwrap();
    let err = solve(&limits, &FreeSpaceSettings::with_intervals(50)).unwrap_err();
    match &err {
        ToppError::GravityExceedsTorque {
            s,
            joint,
            gravity_torque,
            ..
        } => {
            assert_eq!(*joint, 1);
            assert!((0.0..=1.0).contains(s));
            assert!(gravity_torque.abs() > 5.0);
        }
        other => panic!("unexpected {other}"),
    }
    assert!(
        err.to_string().contains("'panda_joint2' (index 1)"),
        "{err}"
    );
}

#[test]
fn non_uniform_grid_gives_the_same_time() {
    let limits = box_conveyor::limits(model());
    // Dense near the ends, coarse in the middle.
    let nodes: Vec<f64> = (0..=120)
        .map(|k| 0.5 - 0.5 * (std::f64::consts::PI * k as f64 / 120.0).cos())
        .collect();
    let settings = FreeSpaceSettings {
        grid: GridSpec::Nodes(nodes),
        ..FreeSpaceSettings::default()
    };
    let sol = solve(&limits, &settings).unwrap();
    assert_eq!(sol.status, SolveStatus::Optimal);
    let reference = toppra_duration();
    assert!(
        (sol.duration - reference).abs() / reference < 5e-3,
        "T = {}",
        sol.duration
    );
    assert!(sol.check.max_violation() <= 1e-4);
}

#[test]
fn invalid_settings_name_the_field() {
    let limits = box_conveyor::limits(model());
    let err = solve(&limits, &FreeSpaceSettings::with_intervals(1)).unwrap_err();
    assert!(err.to_string().contains("intervals"), "{err}");
    let settings = FreeSpaceSettings {
        grid: GridSpec::Nodes(vec![0.0, 0.6, 0.5, 1.0]),
        ..Default::default()
    };
    assert!(solve(&limits, &settings)
        .unwrap_err()
        .to_string()
        .contains("grid.nodes"));
    let bad = Limits {
        velocity: vec![1.0; 6],
        ..limits.clone()
    };
    assert!(solve(&bad, &FreeSpaceSettings::with_intervals(10))
        .unwrap_err()
        .to_string()
        .contains("limits.velocity"));
    let bad = limits.clone().with_torque(3, 5.0, -5.0).unwrap();
    assert!(solve(&bad, &FreeSpaceSettings::with_intervals(10))
        .unwrap_err()
        .to_string()
        .contains("limits.torque[3]"));
    let short = JointLine::new(&[0.0; 6], &[1.0; 6]).unwrap();
    let err = solve_free_space(
        model(),
        &short,
        &limits,
        &FreeSpaceSettings::with_intervals(10),
    )
    .unwrap_err();
    assert!(err.to_string().contains("6 joints"), "{err}");
}

#[test]
fn cartesian_speed_limit_of_the_flange_is_respected() {
    let free = solve(
        &box_conveyor::limits(model()),
        &FreeSpaceSettings::with_intervals(100),
    )
    .unwrap();
    let limits = box_conveyor::limits(model()).with_cartesian_speed("panda_link7", 0.4);
    let sol = solve(&limits, &FreeSpaceSettings::with_intervals(100)).unwrap();
    assert_eq!(sol.status, SolveStatus::Optimal);
    let speed = sol.check.cartesian_speed[0];
    assert!(speed.violation() <= 1e-4, "{speed:?}");
    assert!(
        speed.relative_excess > -1e-3,
        "the speed limit binds: {speed:?}"
    );
    assert!(
        sol.duration > free.duration * 1.05,
        "{} vs {}",
        sol.duration,
        free.duration
    );
    assert!(sol.is_certified());
    // An unknown frame is named in the error.
    let bad = box_conveyor::limits(model()).with_cartesian_speed("no_such_link", 0.4);
    let err = solve(&bad, &FreeSpaceSettings::with_intervals(20)).unwrap_err();
    assert!(err.to_string().contains("no_such_link"), "{err}");
}

#[test]
fn csv_at_the_controller_rate_and_json_of_the_solution() {
    use toppath::topp::{write_csv, MotionEvaluator};
    let sol = solve(
        &box_conveyor::limits(model()),
        &FreeSpaceSettings::with_intervals(50),
    )
    .unwrap();
    let path = box_conveyor::path();
    let mut evaluator = MotionEvaluator::new(model(), &path);
    let mut csv = Vec::new();
    write_csv(&mut csv, &sol.timing, &mut evaluator, 1000.0).unwrap();
    let text = String::from_utf8(csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.len(), 3 + 4 * 7);
    assert_eq!(header[0], "t [s]");
    assert_eq!(header[3], "q_panda_joint1 [rad]");
    assert_eq!(header[3 + 21], "tau_panda_joint1 [N m]");
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    // One row per millisecond, the end included.
    assert_eq!(
        rows.len(),
        (sol.duration * 1000.0).floor() as usize
            + 1
            + usize::from(sol.duration * 1000.0 % 1.0 > 1e-9)
    );
    assert!((rows[1][0] - 0.001).abs() < 1e-12);
    let last = rows.last().unwrap();
    assert!((last[0] - sol.duration).abs() < 1e-6 && (last[1] - 1.0).abs() < 1e-9);
    // Positions follow the path: q1 goes from -0.9 to 0.9.
    assert!((rows[0][3] + 0.9).abs() < 1e-9 && (last[3] - 0.9).abs() < 1e-6);
    let json = serde_json::to_value(&sol).unwrap();
    assert!(json["timing"]["b"].as_array().unwrap().len() == 51);
    assert!(json["check"]["torque"]["relative_excess"].is_number());
}
