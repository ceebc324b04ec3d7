//! Solver benchmarks on box_conveyor (results in BENCHMARKS.md):
//!
//! 1. the free-space problem (5) at N = 50, 200, 1000 per backend (Ipopt with the free-space
//!    defaults, Clarabel, native reachability), medians of repeated runs; for the native solver
//!    also the split into setup (sampling, lowering, admissibility) and the two passes, beside
//!    toppra's setup and solve from `tests/fixtures/toppra_timing.json`
//!    (`python3 tools/toppra_timing.py`) when that file exists;
//! 2. the collision problem (13) by Algorithm I with each cold-start Ipopt preset
//!    (`solve_collision` passes no multipliers, so the warm-start presets cannot run);
//! 3. the collision problem with the default options at N = 50, 100, 200, 400: time,
//!    iterations and time per iteration.
//!
//! `cargo run --release --example bench_solvers [-- --repeats R] [--collision-repeats R]`

use std::time::Instant;

use toppath::collision::{solve_collision, CollisionBackend, CollisionSettings, CollisionSolution};
use toppath::experiments::box_conveyor;
use toppath::solvers::clarabel::ClarabelOptions;
use toppath::solvers::ipopt::IpoptPreset;
use toppath::topp::{
    check_admissible, lower_limits, reachability_profile, sample_path, solve_free_space,
    FreeSpaceBackend, FreeSpaceSettings, FreeSpaceSolution, Grid, Timing,
};

#[path = "support/mod.rs"]
mod support;
use support::{count_arg, median};

/// toppra's (setup, solve, total) medians in ms for `n` intervals, if the fixture exists.
fn toppra_timing(n: usize) -> Option<(f64, f64, f64)> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/toppra_timing.json"
    );
    let text = std::fs::read_to_string(path).ok()?;
    let json: serde_json::Value = serde_json::from_str(&text).ok()?;
    let run = json["runs"]
        .as_array()?
        .iter()
        .find(|r| r["intervals"].as_u64() == Some(n as u64))?;
    Some((
        run["setup_ms"].as_f64()?,
        run["solve_ms"].as_f64()?,
        run["total_ms"].as_f64()?,
    ))
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let repeats = count_arg(&args, "--repeats", 21);
    let collision_repeats = count_arg(&args, "--collision-repeats", 3);
    let model = box_conveyor::robot().unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(2)
    });
    let path = box_conveyor::path();
    let limits = box_conveyor::limits(&model);

    println!("1. free space (problem 5), box_conveyor, median of {repeats} runs");
    println!(
        "{:>5}  {:<13} {:<9} {:>5} {:>10} {:>9} {:>13} {:>11}",
        "N", "backend", "status", "iter", "solve[ms]", "ms/iter", "pipeline[ms]", "T [s]"
    );
    let backends = [
        FreeSpaceBackend::ipopt(),
        FreeSpaceBackend::Clarabel(ClarabelOptions::default()),
        FreeSpaceBackend::Reachability,
    ];
    for n in [50, 200, 1000] {
        let settings = FreeSpaceSettings::with_intervals(n);
        for backend in &backends {
            let runs: Vec<FreeSpaceSolution> = (0..repeats)
                .map(|_| {
                    solve_free_space(
                        &model,
                        &path,
                        &limits,
                        &settings.clone().with_backend(backend.clone()),
                    )
                    .unwrap_or_else(|e| panic!("{} at N = {n}: {e}", backend.name()))
                })
                .collect();
            let solve = median(runs.iter().map(|r| r.solve_timing.total_seconds).collect());
            let pipeline = median(runs.iter().map(|r| r.total_seconds).collect());
            let first = &runs[0];
            let (iter, per) = if first.iterations == 0 {
                ("-".to_string(), "-".to_string())
            } else {
                (
                    first.iterations.to_string(),
                    format!("{:.3}", 1e3 * solve / first.iterations as f64),
                )
            };
            println!(
                "{:>5}  {:<13} {:<9} {:>5} {:>10.3} {:>9} {:>13.1} {:>11.7}",
                n,
                backend.name(),
                format!("{:?}", first.status),
                iter,
                1e3 * solve,
                per,
                1e3 * pipeline,
                first.duration
            );
        }
    }

    println!();
    println!("   native solver split beside toppra (tools/toppra_timing.py), median of {repeats}");
    println!(
        "{:>5}  {:>10} {:>10} {:>10} {:>10} {:>11} {:>11} {:>11} {:>9} {:>9}",
        "N",
        "sample[ms]",
        "lower[ms]",
        "admit[ms]",
        "passes[ms]",
        "native[ms]",
        "toppra set",
        "toppra sol",
        "solve x",
        "total x"
    );
    for n in [50, 200, 1000] {
        let mut phases = vec![Vec::new(); 4];
        for _ in 0..repeats {
            let t0 = Instant::now();
            let grid = Grid::uniform(n).unwrap();
            let samples = sample_path(&model, &path, &grid, &limits).unwrap();
            let t1 = Instant::now();
            let lowered = lower_limits(&grid, &samples, &limits);
            let t2 = Instant::now();
            check_admissible(&grid, &lowered, 0.0, 0.0).unwrap();
            let t3 = Instant::now();
            let profile = reachability_profile(&grid, &lowered, 0.0, 0.0).unwrap();
            let timing = Timing::new(&grid, &profile.b).unwrap();
            let t4 = Instant::now();
            std::hint::black_box(timing.duration());
            for (slot, (a, b)) in phases
                .iter_mut()
                .zip([(t0, t1), (t1, t2), (t2, t3), (t3, t4)])
            {
                slot.push(1e3 * (b - a).as_secs_f64());
            }
        }
        let m: Vec<f64> = phases.into_iter().map(median).collect();
        let native = m.iter().sum::<f64>();
        match toppra_timing(n) {
            Some((setup, solve, total)) => println!(
                "{:>5}  {:>10.3} {:>10.3} {:>10.3} {:>10.3} {:>11.3} {:>11.2} {:>11.2} {:>9.0} {:>9.1}",
                n,
                m[0],
                m[1],
                m[2],
                m[3],
                native,
                setup,
                solve,
                solve / m[3],
                total / native
            ),
            None => println!(
                "{:>5}  {:>10.3} {:>10.3} {:>10.3} {:>10.3} {:>11.3}   (no tests/fixtures/toppra_timing.json)",
                n, m[0], m[1], m[2], m[3], native
            ),
        }
    }

    let scene = box_conveyor::scene(&model).unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(2)
    });
    let collision = |settings: &CollisionSettings| -> Result<Vec<CollisionSolution>, String> {
        (0..collision_repeats)
            .map(|_| {
                solve_collision(&model, &path, &limits, &scene, settings).map_err(|e| e.to_string())
            })
            .collect()
    };
    println!();
    println!(
        "2. collision (problem 13, Algorithm I), N = {}, gamma_t = 0, per Ipopt preset, median of {collision_repeats}",
        box_conveyor::INTERVALS
    );
    println!(
        "{:<25} {:<14} {:>6} {:>6} {:>10} {:>9} {:>13} {:>10} {:>15}",
        "preset",
        "status",
        "rounds",
        "iter",
        "solve[ms]",
        "ms/iter",
        "pipeline[ms]",
        "T [s]",
        "clearance [mm]"
    );
    for preset in IpoptPreset::ALL.into_iter().filter(|p| !p.warm_start()) {
        let settings = CollisionSettings {
            backend: CollisionBackend::Ipopt(preset.apply(CollisionBackend::default_ipopt())),
            ..CollisionSettings::default()
        };
        match collision(&settings) {
            Ok(runs) => {
                let first = &runs[0];
                let solve = median(runs.iter().map(|r| r.solve_seconds).collect());
                let pipeline = median(runs.iter().map(|r| r.total_seconds).collect());
                println!(
                    "{:<25} {:<14} {:>6} {:>6} {:>10.1} {:>9.3} {:>13.1} {:>10.6} {:>15.3}",
                    preset.name(),
                    format!("{:?}", first.status),
                    first.rounds.len(),
                    first.iterations,
                    1e3 * solve,
                    1e3 * solve / first.iterations.max(1) as f64,
                    1e3 * pipeline,
                    first.duration,
                    1e3 * first.min_clearance()
                );
            }
            Err(e) => println!("{:<25} error: {e}", preset.name()),
        }
    }

    println!();
    println!(
        "3. collision scaling, default options (exact-adaptive), gamma_t = 0, median of {collision_repeats}"
    );
    println!(
        "{:>5}  {:<14} {:>6} {:>6} {:>10} {:>9} {:>13} {:>14} {:>10}",
        "N",
        "status",
        "rounds",
        "iter",
        "solve[ms]",
        "ms/iter",
        "ms/iter/N",
        "pipeline[ms]",
        "T [s]"
    );
    for n in [50, 100, 200, 400] {
        let settings = CollisionSettings {
            ..CollisionSettings::with_intervals(n)
        };
        match collision(&settings) {
            Ok(runs) => {
                let first = &runs[0];
                let solve = median(runs.iter().map(|r| r.solve_seconds).collect());
                let pipeline = median(runs.iter().map(|r| r.total_seconds).collect());
                let per = 1e3 * solve / first.iterations.max(1) as f64;
                println!(
                    "{:>5}  {:<14} {:>6} {:>6} {:>10.1} {:>9.3} {:>13.5} {:>14.1} {:>10.6}",
                    n,
                    format!("{:?}", first.status),
                    first.rounds.len(),
                    first.iterations,
                    1e3 * solve,
                    per,
                    per / n as f64,
                    1e3 * pipeline,
                    first.duration
                );
            }
            Err(e) => println!("{n:>5}  error: {e}"),
        }
    }
}
