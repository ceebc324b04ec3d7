//! Every backend on the same problems: the box_conveyor free-space problem (5) at N = 50, 200,
//! 1000 through each Ipopt preset, Clarabel (SOCP) and the native reachability analysis, then
//! the collision problem (13) by Algorithm I with each Ipopt preset.
//!
//! `cargo run --release --example solver_swap [-- --repeats R] [--collision-repeats R]
//! [--no-collision]`
//!
//! Columns: status, iterations (the native solver is two passes, shown as `-`), median solve
//! time over the repeats (the solver alone: Ipopt or Clarabel call, or the two passes), median
//! pipeline time (sampling, lowering, checks, solve and the 1 kHz independent check), `T`, its
//! relative difference to the default Ipopt configuration on the same grid, and the checker's
//! worst relative limit violation (0 when every limit holds).
//!
//! Warm-start presets re-solve from the solution of the same grid with start speed 0.1 1/s
//! (same NLP structure), with its primal point and multipliers. `solve_collision` passes no
//! multipliers to Ipopt, so the warm-start presets cannot run there; the table says so.

use toppath::collision::{solve_collision, CollisionBackend, CollisionSettings, CollisionSolution};
use toppath::experiments::box_conveyor;
use toppath::solvers::clarabel::ClarabelOptions;
use toppath::solvers::ipopt::IpoptPreset;
use toppath::topp::{
    solve_free_space, solve_free_space_warm, FreeSpaceBackend, FreeSpaceSettings,
    FreeSpaceSolution, ToppError,
};

#[path = "support/mod.rs"]
mod support;
use support::{count_arg, median};

/// One free-space configuration: how to run it.
enum Run {
    Preset(IpoptPreset),
    Backend(FreeSpaceBackend),
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let repeats = count_arg(&args, "--repeats", 5);
    let collision_repeats = count_arg(&args, "--collision-repeats", 3);
    let model = box_conveyor::robot().unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(2)
    });
    let path = box_conveyor::path();
    let limits = box_conveyor::limits(&model);

    println!("box_conveyor free space (problem 5), median of {repeats} runs");
    println!(
        "{:>5}  {:<13} {:<29} {:<10} {:>5} {:>10} {:>13} {:>11} {:>10} {:>10}",
        "N",
        "backend",
        "preset",
        "status",
        "iter",
        "solve[ms]",
        "pipeline[ms]",
        "T [s]",
        "dT/T",
        "violation"
    );
    let mut runs: Vec<(String, Run)> = IpoptPreset::ALL
        .into_iter()
        .map(|p| ("ipopt".to_string(), Run::Preset(p)))
        .collect();
    runs.push((
        "clarabel".to_string(),
        Run::Backend(FreeSpaceBackend::Clarabel(ClarabelOptions::default())),
    ));
    runs.push((
        "reachability".to_string(),
        Run::Backend(FreeSpaceBackend::Reachability),
    ));
    for n in [50, 200, 1000] {
        let settings = FreeSpaceSettings::with_intervals(n);
        let reference = solve_free_space(&model, &path, &limits, &settings)
            .unwrap_or_else(|e| panic!("N = {n}: {e}"))
            .duration;
        for (backend, run) in &runs {
            let solve_once = || -> Result<FreeSpaceSolution, ToppError> {
                match run {
                    Run::Preset(p) => {
                        let s = FreeSpaceSettings {
                            backend: FreeSpaceBackend::Ipopt(
                                p.apply(FreeSpaceBackend::default_ipopt()),
                            ),
                            ..settings.clone()
                        };
                        if p.warm_start() {
                            let other = FreeSpaceSettings {
                                start_speed: 0.1,
                                backend: FreeSpaceBackend::Ipopt(FreeSpaceBackend::default_ipopt()),
                                ..settings.clone()
                            };
                            let previous = solve_free_space(&model, &path, &limits, &other)?;
                            solve_free_space_warm(&model, &path, &limits, &s, &previous)
                        } else {
                            solve_free_space(&model, &path, &limits, &s)
                        }
                    }
                    Run::Backend(b) => solve_free_space(
                        &model,
                        &path,
                        &limits,
                        &settings.clone().with_backend(b.clone()),
                    ),
                }
            };
            let preset = match run {
                Run::Preset(p) => p.name().to_string(),
                Run::Backend(FreeSpaceBackend::Clarabel(o)) => format!("tol {:.0e}", o.tolerance),
                Run::Backend(_) => "-".to_string(),
            };
            let results: Result<Vec<FreeSpaceSolution>, ToppError> =
                (0..repeats).map(|_| solve_once()).collect();
            match results {
                Ok(results) => {
                    let first = &results[0];
                    let solve = median(
                        results
                            .iter()
                            .map(|r| r.solve_timing.total_seconds)
                            .collect(),
                    );
                    let pipeline = median(results.iter().map(|r| r.total_seconds).collect());
                    let iterations = if backend == "reachability" {
                        "-".to_string()
                    } else {
                        first.iterations.to_string()
                    };
                    println!(
                        "{:>5}  {:<13} {:<29} {:<10} {:>5} {:>10.3} {:>13.1} {:>11.7} {:>10.1e} {:>10.1e}",
                        n,
                        backend,
                        preset,
                        format!("{:?}", first.status),
                        iterations,
                        1e3 * solve,
                        1e3 * pipeline,
                        first.duration,
                        (first.duration - reference) / reference,
                        first.check.max_violation()
                    );
                }
                Err(e) => println!("{n:>5}  {backend:<13} {preset:<29} error: {e}"),
            }
        }
    }

    if args.iter().any(|a| a == "--no-collision") {
        return;
    }
    let scene = box_conveyor::scene(&model).unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(2)
    });
    println!();
    println!(
        "box_conveyor collision (problem 13, Algorithm I), N = {}, gamma_t = 0, median of {collision_repeats} runs",
        box_conveyor::INTERVALS
    );
    println!(
        "{:<29} {:<14} {:>6} {:>11} {:>13} {:>10} {:>15} {:>10}",
        "preset",
        "status",
        "iter",
        "solve[ms]",
        "pipeline[ms]",
        "T [s]",
        "clearance [mm]",
        "certified"
    );
    for preset in IpoptPreset::ALL {
        let settings = CollisionSettings {
            backend: CollisionBackend::Ipopt(preset.apply(CollisionBackend::default_ipopt())),
            ..CollisionSettings::default()
        };
        let results: Result<Vec<CollisionSolution>, _> = (0..collision_repeats)
            .map(|_| solve_collision(&model, &path, &limits, &scene, &settings))
            .collect();
        match results {
            Ok(results) => {
                let first = &results[0];
                let solve = median(results.iter().map(|r| r.solve_seconds).collect());
                let pipeline = median(results.iter().map(|r| r.total_seconds).collect());
                println!(
                    "{:<29} {:<14} {:>6} {:>11.1} {:>13.1} {:>10.6} {:>15.3} {:>10}",
                    preset.name(),
                    format!("{:?}", first.status),
                    first.iterations,
                    1e3 * solve,
                    1e3 * pipeline,
                    first.duration,
                    1e3 * first.min_clearance(),
                    first.is_certified()
                );
            }
            Err(e) => println!("{:<29} error: {e}", preset.name()),
        }
    }
}
