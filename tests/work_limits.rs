//! Problems out of reach are refused up front, with the estimate and what to change, instead
//! of running for minutes and then failing: box_conveyor at N = 5000 with Ipopt (measured: the
//! iteration limit after minutes before the estimate existed), at N = 20 000 with the native
//! method, a tube with 256 faces against the box at N = 2000 (KKT blocks of 285 rows per node).
//! Problems within the limit are untouched: box_conveyor at N = 5000 with the native method
//! (certified in 83 s, BENCHMARKS.md §17).

mod common;

use std::time::Instant;

use toppath::collision::{
    solve_collision, CollisionError, CollisionSettings, SolveBasis, SolverSpeed, WorkEstimate,
    WorkLimit,
};
use toppath::experiments::box_conveyor;
use toppath::scenario::{Scenario, ScenarioError};

fn box_conveyor_text() -> String {
    std::fs::read_to_string(common::repo_path("scenarios/box_conveyor.toml")).unwrap()
}

/// The basis of the shipped scenarios' solves with `speed`: the 50-interval coarse grid.
fn basis(speed: SolverSpeed) -> SolveBasis {
    SolveBasis {
        speed,
        coarse_grid: Some(50),
    }
}

#[test]
fn box_conveyor_at_n_5000_with_ipopt_is_refused_before_anything_is_solved() {
    let text = box_conveyor_text()
        .replace("intervals = 50", "intervals = 5000")
        .replace("[output]", "[solver]\nbackend = \"ipopt\"\n\n[output]");
    let s = Scenario::from_str(&text, &common::repo(), "big.toml").unwrap();
    let started = Instant::now();
    let e = s.solve(&mut |_| {}).unwrap_err();
    assert!(started.elapsed().as_secs_f64() < 5.0, "refused up front");
    assert!(matches!(e, ScenarioError::Invalid { .. }), "{e:?}");
    let message = e.to_string();
    for fragment in [
        "big.toml:27:",
        "problem.intervals",
        "robot `panda`",
        "N = 5000 with 1 moving pair(s)",
        "estimated",
        "use N <=",
        "solver.max_seconds, solver.max_iterations",
    ] {
        assert!(message.contains(fragment), "{fragment}: {message}");
    }
    // `toppath check` refuses it the same way.
    assert_eq!(s.check(&mut |_| {}).unwrap_err(), e);
    // The suggested grid fits; one interval more does not.
    let model = box_conveyor::robot().unwrap();
    let scene = box_conveyor::scene(&model).unwrap();
    let limit = WorkLimit::default();
    let ipopt = basis(SolverSpeed::Ipopt);
    let estimate = WorkEstimate::of(&scene, 5000, model.dof(), ipopt);
    let largest = estimate.largest_intervals(&limit, 1000);
    assert!((100..5000).contains(&largest), "{largest}");
    assert!(
        message.contains(&format!("use N <= {largest}")),
        "{message}"
    );
    assert!(WorkEstimate::of(&scene, largest, model.dof(), ipopt)
        .check(&limit, 1000)
        .is_ok());
    assert!(WorkEstimate::of(&scene, largest + 1, model.dof(), ipopt)
        .check(&limit, 1000)
        .is_err());
    // A larger time limit lets it through the estimate.
    let patient = text.replace(
        "backend = \"ipopt\"",
        "backend = \"ipopt\"\nmax_seconds = 1e5",
    );
    let s = Scenario::from_str(&patient, &common::repo(), "big.toml").unwrap();
    assert_eq!(s.collision_settings().work_limit.max_seconds, 1e5);
    assert_eq!(
        s.collision_settings()
            .backend
            .ipopt_options()
            .unwrap()
            .max_cpu_seconds,
        Some(1e5)
    );
}

#[test]
fn the_rust_api_refuses_too_much_work_with_the_estimate() {
    let model = box_conveyor::robot().unwrap();
    let settings = CollisionSettings {
        ..CollisionSettings::with_intervals(20_000)
    };
    let started = Instant::now();
    let e = solve_collision(
        &model,
        &box_conveyor::path(),
        &box_conveyor::limits(&model),
        &box_conveyor::scene(&model).unwrap(),
        &settings,
    )
    .unwrap_err();
    assert!(started.elapsed().as_secs_f64() < 5.0);
    let CollisionError::TooMuchWork(refused) = &e else {
        panic!("{e:?}");
    };
    assert_eq!(refused.estimate.intervals, 20_000);
    assert_eq!(refused.estimate.moving_pairs, 1);
    assert!(refused.largest_intervals > 50 && refused.largest_intervals < 20_000);
}

#[test]
fn a_256_face_tube_is_refused_for_its_memory_and_time() {
    let text = box_conveyor_text()
        .replace("faces = 8", "faces = 256")
        .replace("intervals = 50", "intervals = 2000");
    let s = Scenario::from_str(&text, &common::repo(), "faces.toml").unwrap();
    let message = s.solve(&mut |_| {}).unwrap_err().to_string();
    assert!(
        message.contains("problem.intervals") && message.contains("GiB"),
        "{message}"
    );
}

#[test]
fn the_shipped_scenarios_are_within_the_limit() {
    for name in ["box_conveyor.toml", "two_robots.toml"] {
        let s = Scenario::from_path(&common::repo_path(&format!("scenarios/{name}"))).unwrap();
        s.check(&mut |_| {})
            .unwrap_or_else(|e| panic!("{name}: {e}"));
    }
    let model = box_conveyor::robot().unwrap();
    let scene = box_conveyor::scene(&model).unwrap();
    for n in [50, 1000] {
        for speed in [SolverSpeed::Ipopt, SolverSpeed::Native] {
            let estimate = WorkEstimate::of(&scene, n, model.dof(), basis(speed));
            estimate
                .check(&WorkLimit::default(), 1000)
                .unwrap_or_else(|e| panic!("N = {n}, {speed:?}: {e}"));
        }
    }
}

/// The native method's estimate (the default backend) lets box_conveyor at N = 5000 through:
/// measured 1503 iterations and 83 s, certified, where Ipopt's estimate says 17 minutes.
/// Without the coarse grid to fall back on, its first round (estimated above the iteration
/// limit) would fail late: refused.
#[test]
fn the_native_estimate_lets_n_5000_through_and_refuses_n_20000() {
    let text = box_conveyor_text().replace("intervals = 50", "intervals = 5000");
    let s = Scenario::from_str(&text, &common::repo(), "big.toml").unwrap();
    assert_eq!(
        SolveBasis::of(s.collision_settings()),
        basis(SolverSpeed::Native)
    );
    let model = box_conveyor::robot().unwrap();
    let scene = box_conveyor::scene(&model).unwrap();
    let (limit, native) = (WorkLimit::default(), basis(SolverSpeed::Native));
    let estimate = WorkEstimate::of(&scene, 5000, model.dof(), native);
    assert!(
        estimate.check(&limit, 1000).is_ok(),
        "{}",
        estimate.summary()
    );
    assert!(
        (60.0..300.0).contains(&estimate.seconds),
        "{}",
        estimate.summary()
    );
    assert!(estimate.first_round_iterations > 1000.0);
    let alone = SolveBasis {
        coarse_grid: None,
        ..native
    };
    assert!(WorkEstimate::of(&scene, 5000, model.dof(), alone)
        .check(&limit, 1000)
        .is_err());
    let refused = WorkEstimate::of(&scene, 20_000, model.dof(), native);
    let e = refused.check(&limit, 1000).unwrap_err();
    assert!((5000..20_000).contains(&e.largest_intervals), "{e}");
}
