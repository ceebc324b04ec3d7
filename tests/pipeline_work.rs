//! Each piece of work of a scenario solve is done once: per robot, the path is sampled once
//! (`topp::sample_path`: the path and its dynamics at every node and midpoint) and problem (5)
//! is solved once, whether the robot gets the free-space answer or Algorithm I. Counted with
//! `toppath::work_counts` on this thread, around `Scenario::solve` and `Scenario::check`.

mod common;

use toppath::scenario::Scenario;
use toppath::work_counts::{counts, WorkCounts};

fn work_of(file: &str, check: bool) -> (WorkCounts, usize) {
    let scenario = Scenario::from_path(&common::repo_path(file)).unwrap();
    let robots = scenario.robots().len();
    let before = counts();
    if check {
        scenario.check(&mut |_| {}).unwrap();
    } else {
        let result = scenario.solve(&mut |_| {}).unwrap();
        assert!(result.robots.iter().all(|r| r.is_certified()), "{file}");
    }
    (counts() - before, robots)
}

#[test]
fn a_scenario_solve_samples_each_path_once_and_solves_each_free_space_problem_once() {
    // box_conveyor: one robot with a moving obstacle (Algorithm I); two_robots: A in free
    // space, B avoiding A's motion; ur5_free_space: no obstacle.
    for file in [
        "scenarios/box_conveyor.toml",
        "scenarios/two_robots.toml",
        "scenarios/ur5_free_space.toml",
    ] {
        let (work, robots) = work_of(file, false);
        assert_eq!(
            work,
            WorkCounts {
                path_samplings: robots,
                free_space_solves: robots,
            },
            "{file}"
        );
    }
}

#[test]
fn a_scenario_check_does_the_same_work_once() {
    for file in ["scenarios/box_conveyor.toml", "scenarios/two_robots.toml"] {
        let (work, robots) = work_of(file, true);
        assert_eq!(
            work,
            WorkCounts {
                path_samplings: robots,
                free_space_solves: robots,
            },
            "{file}"
        );
    }
}
