//! The free-space backends on the same discretised problem (box_conveyor): Ipopt (NLP),
//! Clarabel (SOCP) and the native reachability analysis must find the same `T` on the same grid,
//! every trajectory must pass the independent checker, and infeasibility must be explained.

use std::sync::OnceLock;

use toppath::experiments::box_conveyor;
use toppath::nlp::{SolveError, SolveStatus};
use toppath::robot::RobotModel;
use toppath::solvers::clarabel::ClarabelOptions;
use toppath::solvers::ipopt::IpoptPreset;
use toppath::topp::{
    lower_limits, reachability_profile, sample_path, solve_free_space, solve_free_space_warm,
    FreeSpaceBackend, FreeSpaceSettings, FreeSpaceSolution, GreedyOptimality, Grid, Limits,
    ToppError,
};

fn model() -> &'static RobotModel {
    static MODEL: OnceLock<RobotModel> = OnceLock::new();
    MODEL.get_or_init(|| box_conveyor::robot().expect("the project's Panda loads"))
}

fn solve(
    backend: &FreeSpaceBackend,
    limits: &Limits,
    settings: &FreeSpaceSettings,
) -> Result<FreeSpaceSolution, ToppError> {
    let settings = settings.clone().with_backend(backend.clone());
    solve_free_space(model(), &box_conveyor::path(), limits, &settings)
}

/// Same `T` within the required tolerances, every motion certified by the checker, and the
/// greedy profile above the others node by node (it dominates every feasible profile).
fn backends_agree(n: usize) {
    let limits = box_conveyor::limits(model());
    let settings = FreeSpaceSettings::with_intervals(n);
    let ipopt = solve(&FreeSpaceBackend::ipopt(), &limits, &settings).unwrap();
    let socp = solve(
        &FreeSpaceBackend::Clarabel(ClarabelOptions::default()),
        &limits,
        &settings,
    )
    .unwrap();
    let native = solve(&FreeSpaceBackend::Reachability, &limits, &settings).unwrap();
    for (name, sol) in [
        ("ipopt", &ipopt),
        ("clarabel", &socp),
        ("reachability", &native),
    ] {
        assert_eq!(sol.status, SolveStatus::Optimal, "{name} at N = {n}");
        assert!(sol.is_certified(), "{name} at N = {n}: {:#?}", sol.check);
        assert!(
            sol.check.max_violation() <= 1e-4,
            "{name}: {:#?}",
            sol.check
        );
        assert_eq!(sol.timing.b.len(), n + 1);
    }
    let rel = |a: f64| (a - ipopt.duration).abs() / ipopt.duration;
    // Required: 1e-4 (reachability) and 1e-6 (Clarabel). Measured: about 1e-11 and 1e-10; the
    // greedy profile is the exact optimum of the discrete problem, Ipopt stops at tol = 1e-9.
    assert!(
        rel(native.duration) < 1e-8,
        "N = {n}: reachability T = {}, Ipopt {}",
        native.duration,
        ipopt.duration
    );
    assert!(
        rel(socp.duration) < 1e-6,
        "N = {n}: Clarabel T = {}, Ipopt {}",
        socp.duration,
        ipopt.duration
    );
    for k in 0..=n {
        for (name, other) in [("ipopt", &ipopt), ("clarabel", &socp)] {
            assert!(
                native.timing.b[k] >= other.timing.b[k] - 1e-6,
                "N = {n}, node {k}: greedy b = {} below {name}'s {}",
                native.timing.b[k],
                other.timing.b[k]
            );
        }
    }
}

#[test]
fn backends_agree_at_n_50() {
    backends_agree(50);
}

#[test]
fn backends_agree_at_n_200() {
    backends_agree(200);
}

#[test]
fn backends_agree_at_n_1000() {
    backends_agree(1000);
}

#[test]
fn greedy_profile_is_certified_and_inside_the_controllable_sets() {
    let limits = box_conveyor::limits(model());
    for n in [50, 200, 1000] {
        let grid = Grid::uniform(n).unwrap();
        let samples = sample_path(model(), &box_conveyor::path(), &grid, &limits).unwrap();
        let lowered = lower_limits(&grid, &samples, &limits);
        let p = reachability_profile(&grid, &lowered, 0.0, 0.0).unwrap();
        assert_eq!(p.optimality, GreedyOptimality::Certified, "N = {n}");
        for (k, (&b, &(lo, hi))) in p.b.iter().zip(&p.controllable).enumerate() {
            assert!(lo <= hi && b >= lo - 1e-12 && b <= hi + 1e-12, "node {k}");
            assert!(hi <= lowered.b_max[k] + 1e-12);
        }
        assert_eq!((p.b[0], p.b[n]), (0.0, 0.0));
    }
}

/// Joint 2 (`panda_joint3`) needs 0.181 N m against gravity everywhere on this path; with
/// ±0.1 N m the arm must keep decelerating (a < −0.028 1/s²), and with the velocity limits at
/// 10 % the speed at entry cannot be high enough for more than the last 27 % of the path.
fn infeasible_limits() -> Limits {
    box_conveyor::limits(model())
        .with_torque(2, -0.1, 0.1)
        .unwrap()
        .scale_velocity(0.1)
}

#[test]
fn infeasible_path_names_the_node_where_the_controllable_set_empties() {
    let settings = FreeSpaceSettings::with_intervals(100);
    let err = solve(
        &FreeSpaceBackend::Reachability,
        &infeasible_limits(),
        &settings,
    )
    .unwrap_err();
    match &err {
        ToppError::NotControllable {
            s,
            node,
            next_range,
        } => {
            assert_eq!(*node, 73);
            assert!((s - 0.73).abs() < 1e-12);
            // The next node's controllable speeds end at the velocity limit (0.2175 / 1.8).
            assert!((next_range.1 - 0.2175 / 1.8).abs() < 1e-6, "{next_range:?}");
        }
        other => panic!("{other}"),
    }
    let text = err.to_string();
    assert!(
        text.contains("controllable set is empty at s = 0.730000"),
        "{text}"
    );
    // Clarabel certifies infeasibility; the error is the same diagnosis.
    let socp = solve(
        &FreeSpaceBackend::Clarabel(ClarabelOptions::default()),
        &infeasible_limits(),
        &settings,
    )
    .unwrap_err();
    assert_eq!(socp, err);
    // Ipopt is not started on it (it would run to its iteration limit and end NotSolved).
    let ipopt = solve(&FreeSpaceBackend::ipopt(), &infeasible_limits(), &settings).unwrap_err();
    assert_eq!(ipopt, err);
}

#[test]
fn a_start_that_cannot_be_continued_gives_the_controllable_start_speeds() {
    // The same torque limit at full velocity limits: the path can be followed, but only when
    // entered at 0.24 .. 0.44 1/s, not from rest.
    let limits = box_conveyor::limits(model())
        .with_torque(2, -0.1, 0.1)
        .unwrap();
    let settings = FreeSpaceSettings::with_intervals(100);
    let err = solve(&FreeSpaceBackend::Reachability, &limits, &settings).unwrap_err();
    match &err {
        ToppError::BoundarySpeed { which, reason, .. } => {
            assert_eq!(*which, "start");
            assert!(reason.contains("0.236821 .. 0.441187"), "{reason}");
        }
        other => panic!("{other}"),
    }
    assert_eq!(
        solve(&FreeSpaceBackend::ipopt(), &limits, &settings).unwrap_err(),
        err
    );
    let ok = FreeSpaceSettings {
        start_speed: 0.3,
        ..settings
    };
    let sol = solve(&FreeSpaceBackend::Reachability, &limits, &ok).unwrap();
    assert!(sol.is_certified(), "{:#?}", sol.check);
}

#[test]
fn ipopt_warm_start_presets_reuse_a_previous_solution() {
    let limits = box_conveyor::limits(model());
    let path = box_conveyor::path();
    let cold = FreeSpaceSettings::with_intervals(200);
    let reference = solve_free_space(model(), &path, &limits, &cold).unwrap();
    // The previous solve: other start speed, same NLP structure.
    let previous = solve_free_space(
        model(),
        &path,
        &limits,
        &FreeSpaceSettings {
            start_speed: 0.1,
            ..cold.clone()
        },
    )
    .unwrap();
    let warm = FreeSpaceSettings {
        backend: FreeSpaceBackend::Ipopt(
            IpoptPreset::ExactAdaptiveWarm.apply(FreeSpaceBackend::default_ipopt()),
        ),
        ..cold.clone()
    };
    let sol = solve_free_space_warm(model(), &path, &limits, &warm, &previous).unwrap();
    assert_eq!(sol.status, SolveStatus::Optimal);
    assert!(sol.is_certified());
    assert!((sol.duration - reference.duration).abs() < 1e-9 * reference.duration);
    assert!(
        sol.iterations < reference.iterations,
        "warm {} vs cold {} iterations",
        sol.iterations,
        reference.iterations
    );
    // A warm-start preset without multipliers is refused with a reason.
    let err = solve_free_space(model(), &path, &limits, &warm).unwrap_err();
    assert!(
        matches!(err, ToppError::Solver(SolveError::InvalidStart(ref m)) if m.contains("multipliers")),
        "{err}"
    );
}
