//! Benchmark of the free-space problem (5) on the box_conveyor path: median over repeated solves
//! for N = 50 … 1000, Ipopt iterations and time per iteration.
//!
//! `cargo run --release --example bench_free_space [-- --repeats R]`

use toppath::experiments::box_conveyor;
use toppath::topp::{solve_free_space, FreeSpaceSettings};

#[path = "support/mod.rs"]
mod support;
use support::median;

fn main() {
    let repeats = support::repeats(9);
    let model = match box_conveyor::robot() {
        Ok(m) => m,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2)
        }
    };
    let path = box_conveyor::path();
    let limits = box_conveyor::limits(&model);
    println!("box_conveyor free space (problem 5), Ipopt, median of {repeats} solves");
    println!(
        "{:>6} {:>10} {:>6} {:>12} {:>12} {:>12} {:>14} {:>10}",
        "N", "T [s]", "iter", "solve [ms]", "ms/iter", "Ipopt [ms]", "pipeline [ms]", "certified"
    );
    for n in [50, 100, 200, 500, 1000] {
        let settings = FreeSpaceSettings::with_intervals(n);
        let runs: Vec<_> = (0..repeats)
            .map(|_| {
                solve_free_space(&model, &path, &limits, &settings)
                    .unwrap_or_else(|e| panic!("N = {n}: {e}"))
            })
            .collect();
        let solve = median(runs.iter().map(|r| r.solve_timing.total_seconds).collect());
        let backend = median(
            runs.iter()
                .map(|r| r.solve_timing.backend_seconds)
                .collect(),
        );
        let pipeline = median(runs.iter().map(|r| r.total_seconds).collect());
        let iterations = runs[0].iterations;
        println!(
            "{:>6} {:>10.6} {:>6} {:>12.2} {:>12.3} {:>12.2} {:>14.2} {:>10}",
            n,
            runs[0].duration,
            iterations,
            1e3 * solve,
            1e3 * solve / iterations.max(1) as f64,
            1e3 * backend,
            1e3 * pipeline,
            runs.iter().all(|r| r.is_certified())
        );
    }
}
