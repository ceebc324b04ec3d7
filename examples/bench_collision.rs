//! Benchmark of Algorithm I on the box_conveyor scenario: the whole certified pipeline
//! (free-space solve, collision intervals, collision-free start, collision solves,
//! certification at 1 kHz) per Table I case and for the all-nodes variant; medians over
//! repeated runs, Ipopt iterations and time per iteration; and the two_robots follower (priority
//! A, with and without intervals; the leader's free-space solve and sampling not counted).
//!
//! `cargo run --release --example bench_collision [-- --repeats R]`

use toppath::collision::{solve_collision, CollisionSettings, CollisionSolution};
use toppath::experiments::{box_conveyor, two_robots};

use std::process::ExitCode;

#[path = "support/mod.rs"]
mod support;
use support::median;

fn main() -> ExitCode {
    support::main_with(run)
}

fn run() -> Result<ExitCode, String> {
    let repeats = support::repeats(7);
    let model = box_conveyor::robot().map_err(|e| e.to_string())?;
    let path = box_conveyor::path();
    let limits = box_conveyor::limits(&model);
    let scene = box_conveyor::scene(&model).map_err(|e| e.to_string())?;
    println!(
        "box_conveyor collision pipeline (Algorithm I), N = {}, Ipopt + MUMPS, median of {repeats} runs",
        box_conveyor::INTERVALS
    );
    println!(
        "{:<26} {:>6} {:>6} {:>7} {:>11} {:>9} {:>13} {:>10}",
        "case", "rounds", "iter", "fs iter", "solve [ms]", "ms/iter", "pipeline [ms]", "certified"
    );
    let cases = [
        ("gamma_t = 1 (Table I row 1)", 1.0, 0.0, true),
        ("gamma_t = 0", 0.0, 0.0, true),
        ("gamma_E = 1e-4", 0.0, 1e-4, true),
        ("gamma_t = 1, all nodes", 1.0, 0.0, false),
    ];
    for (name, gamma_t, gamma_e, use_intervals) in cases {
        let settings = CollisionSettings {
            gamma_t,
            gamma_e,
            use_intervals,
            ..CollisionSettings::default()
        };
        let runs: Vec<CollisionSolution> = (0..repeats)
            .map(|_| {
                solve_collision(&model, &path, &limits, &scene, &settings)
                    .map_err(|e| format!("{name}: {e}"))
            })
            .collect::<Result<_, _>>()?;
        print_row(name, &runs);
    }
    for use_intervals in [true, false] {
        let variant = two_robots::Variant {
            priority: two_robots::Robot::A,
            use_intervals,
        };
        let settings = two_robots::collision_settings(&variant);
        let runs: Vec<CollisionSolution> = (0..repeats)
            .map(|_| {
                two_robots::solve_variant(variant, &settings)
                    .map(|outcome| outcome.solution)
                    .map_err(|e| format!("two_robots: {e}"))
            })
            .collect::<Result<_, _>>()?;
        let name = if use_intervals {
            "two_robots B, intervals"
        } else {
            "two_robots B, all nodes"
        };
        print_row(name, &runs);
    }
    Ok(ExitCode::SUCCESS)
}

/// One table row: rounds, iterations and free-space iterations of the first run ("native" for
/// the default free-space step, which has none), median solve and pipeline times.
fn print_row(name: &str, runs: &[CollisionSolution]) {
    let solve = median(runs.iter().map(|r| r.solve_seconds).collect());
    let pipeline = median(runs.iter().map(|r| r.total_seconds).collect());
    let first = &runs[0];
    // The free-space step's Ipopt iterations; the native default has none.
    let free_space_iterations = match first.free_space_iterations {
        0 => "native".to_string(),
        n => n.to_string(),
    };
    println!(
        "{:<26} {:>6} {:>6} {:>7} {:>11.1} {:>9.2} {:>13.1} {:>10}",
        name,
        first.rounds.len(),
        first.iterations,
        free_space_iterations,
        1e3 * solve,
        1e3 * solve / first.iterations.max(1) as f64,
        1e3 * pipeline,
        runs.iter().all(|r| r.is_certified())
    );
}
