//! Grid independence (src/collision/coarse.rs): a fine grid starts from the certified motion of
//! the coarse one and never answers a longer motion than it.

use toppath::collision::{
    solve_collision, CollisionBackend, CollisionError, CollisionSettings, CollisionSolution,
};
use toppath::experiments::box_conveyor;

fn solve(settings: &CollisionSettings) -> Result<CollisionSolution, CollisionError> {
    let model = box_conveyor::robot().unwrap();
    let path = box_conveyor::path();
    let limits = box_conveyor::limits(&model);
    let scene = box_conveyor::scene(&model).unwrap();
    solve_collision(&model, &path, &limits, &scene, settings)
}

/// Table I row 1 (γ_t = 1) on `intervals`, natively.
fn row_1(intervals: usize, coarse_grid: Option<usize>) -> CollisionSolution {
    solve(&CollisionSettings {
        gamma_t: 1.0,
        coarse_grid,
        backend: CollisionBackend::native(),
        ..CollisionSettings::with_intervals(intervals)
    })
    .unwrap()
}

#[test]
fn a_fine_grid_answers_no_longer_than_the_coarse_one() {
    let coarse = row_1(50, Some(50));
    assert!(coarse.is_certified());
    // at most twice as many intervals: no coarse solve
    assert!(!coarse.strategies[0].start.starts_with("coarse"));
    let fine = row_1(200, Some(50));
    assert!(fine.is_certified(), "{}", fine.message);
    assert_eq!(fine.strategies[0].start, "coarse solve on 50 intervals");
    assert_eq!(fine.strategies[0].duration, coarse.duration);
    // The fine rounds from the coarse motion converge: N = 200 answers its own optimum,
    // 1.556470 s, shorter than the coarse 1.557235 s. The robot waits for the box inside one
    // interval, where the shortfall is a moment of the box's motion: tightening constrains that
    // moment (a point on the time clock, src/collision/tightening.rs) and the second round
    // certifies (with points at fixed places of the path only, six rounds and 1.556487 s).
    assert!(
        fine.duration < coarse.duration * (1.0 - 1e-4),
        "N = 200: T = {} against the coarse {}",
        fine.duration,
        coarse.duration
    );
    assert!(fine.strategies[1].rounds <= 2, "{:?}", fine.strategies[1]);
    // the coarse solve's iterations count in the total
    let spent: usize = fine.strategies.iter().map(|s| s.iterations).sum();
    assert_eq!(fine.iterations, spent);
    assert!(fine.iterations >= coarse.iterations);
    // without it, the rounds from the slowed free-space motion reach the same optimum
    let alone = row_1(200, None);
    assert!(alone.is_certified());
    assert!(
        (alone.duration - fine.duration).abs() <= 1e-6 * fine.duration,
        "{} against {}",
        alone.duration,
        fine.duration
    );
}

/// With γ_t > 0 the optimum waits for the box as far along the path as keeps clear, finer than
/// the coarse grid can place it: the rounds start from the coarse motion with its wait moved
/// to a fine interval (src/collision/coarse.rs) and certify the fine optimum.
#[test]
fn the_coarse_wait_is_moved_to_the_fine_grid() {
    let coarse = row_1(50, Some(50));
    let fine = row_1(500, Some(50));
    assert!(fine.is_certified(), "{}", fine.message);
    let moved = &fine.strategies[1];
    assert!(
        moved.start.contains("its wait moved to s = 0.49"),
        "{}",
        moved.start
    );
    assert!(moved.start_clear);
    // N = 500's own optimum, 1.556354 s, against the coarse 1.557235 s.
    assert!(
        fine.duration < coarse.duration * (1.0 - 5e-4),
        "N = 500: T = {} against the coarse {}",
        fine.duration,
        coarse.duration
    );
    // One round: the wait's moment is constrained from the first (src/collision/coarse.rs
    // wait_moments); 83 iterations with the coarse solve's 44 (127 with 66 while problem (13)
    // bounded b below; 260 in two rounds without the moment, 408 from the coarse motion itself).
    assert_eq!(moved.rounds, 1, "{moved:?}");
    assert!(fine.iterations <= 160, "{} iterations", fine.iterations);
    // With γ_t = 0 the place of the wait does not change T: the coarse motion is the start.
    let row_2 = solve(&CollisionSettings {
        coarse_grid: Some(50),
        backend: CollisionBackend::native(),
        ..CollisionSettings::with_intervals(500)
    })
    .unwrap();
    assert!(row_2.is_certified());
    assert_eq!(
        row_2.strategies[1].start,
        "certified motion of the 50-interval grid"
    );
}

/// Issue 13's grid independence: N = 1000 certifies its own optimum in one fine round, in at
/// most twice the iterations of N = 50 (44 there; 84 here, 44 of them the coarse solve's).
#[test]
fn a_thousand_intervals_take_at_most_twice_the_iterations_of_fifty() {
    let coarse = row_1(50, Some(50));
    let fine = row_1(1000, Some(50));
    assert!(fine.is_certified(), "{}", fine.message);
    // N = 1000's own optimum, 1.556402 s, against the coarse 1.557235 s.
    assert!(
        fine.duration < coarse.duration * (1.0 - 5e-4),
        "N = 1000: T = {} against the coarse {}",
        fine.duration,
        coarse.duration
    );
    assert_eq!(fine.strategies[1].rounds, 1, "{:?}", fine.strategies[1]);
    assert!(
        fine.iterations <= 2 * coarse.iterations,
        "{} iterations against {} at N = 50",
        fine.iterations,
        coarse.iterations
    );
}

#[test]
fn a_coarse_grid_of_one_interval_is_refused_by_name() {
    let err = solve(&CollisionSettings {
        coarse_grid: Some(1),
        ..CollisionSettings::with_intervals(200)
    })
    .unwrap_err();
    assert!(err.to_string().contains("coarse_grid"), "{err}");
}

/// A fine grid that does not hold the configured coarse grid's nodes starts from the nearest
/// one whose nodes it holds (N = 120 from 40 instead of 50), whose motion is the same motion on
/// it, and answers no longer than it, and no longer than the 50-interval grid's 1.557235 s.
/// From the 50-interval grid the refined motion lost the coarse wait at a coarse node inside a
/// fine interval, and N = 120 answered 1.5674 s in 1384 iterations; from 40 with shortfalls
/// beside a node on the path clock, 1.5594 s (BENCHMARKS.md §20).
#[test]
fn a_grid_that_is_no_multiple_of_the_coarse_one_starts_from_a_nested_one() {
    let fine = row_1(120, Some(50));
    assert!(fine.is_certified(), "{}", fine.message);
    assert_eq!(fine.strategies[0].start, "coarse solve on 40 intervals");
    assert!(
        fine.duration <= fine.strategies[0].duration,
        "{} against the coarse {}",
        fine.duration,
        fine.strategies[0].duration
    );
    assert!(fine.duration < 1.557, "N = 120: T = {}", fine.duration);
}

/// The grid N = 101 starts from its own 51 nodes nearest to the 50 uniform intervals' (one
/// interval of 3/101 in the middle, the others 2/101). With γ_t = 0 on those nodes, the native
/// method stalled in its first round before Ipopt's watchdog procedure was in it
/// (src/solvers/interior_point/watchdog.rs): 240 iterations, more than 200 of them steps of
/// 2⁻⁹ with 3.8e-5 of primal infeasibility left, 287 in both rounds; Ipopt takes 27 (16 + 11)
/// to the same motion, the native method now 37 (26 + 11).
#[test]
fn a_stalled_line_search_is_broken_by_the_watchdog() {
    let fine = 101;
    let nodes: Vec<f64> = (0..=50)
        .map(|j| (j as f64 * fine as f64 / 50.0).round() / fine as f64)
        .collect();
    let solve_with = |backend: CollisionBackend| {
        let mut settings = CollisionSettings {
            gamma_t: 0.0,
            coarse_grid: None,
            backend,
            ..CollisionSettings::default()
        };
        settings.free_space.grid = toppath::topp::GridSpec::Nodes(nodes.clone());
        solve(&settings).unwrap()
    };
    let native = solve_with(CollisionBackend::native());
    let ipopt = solve_with(CollisionBackend::ipopt());
    assert!(native.is_certified() && ipopt.is_certified());
    assert!(
        (native.duration - ipopt.duration).abs() <= 1e-6 * ipopt.duration,
        "{} against Ipopt's {}",
        native.duration,
        ipopt.duration
    );
    assert!(
        native.iterations <= 60,
        "{} iterations (Ipopt {})",
        native.iterations,
        ipopt.iterations
    );
}
