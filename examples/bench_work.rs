//! The work estimate of problem (13) against measured solves: box_conveyor (Table I row 1) at
//! growing N, one run each, with the estimate's time, iterations and memory
//! ([`toppath::collision::WorkEstimate`]) beside the measured whole pipeline, iterations,
//! rounds, status and the process's peak resident memory; then the estimate alone for grids
//! beyond the limit (refused up front by `solve_collision`). This is the calibration behind the
//! constants of `src/collision/work.rs`.
//!
//! `cargo run --release --example bench_work [-- --from N] [-- --up-to N]` (measured rows from
//! 50 to 1000 by default; the work limit is lifted for them, so N = 5000 runs for many minutes)

use std::process::ExitCode;
use std::time::Instant;

use toppath::collision::{solve_collision, CollisionSettings, SolveBasis, WorkEstimate, WorkLimit};
use toppath::experiments::box_conveyor;

#[path = "support/mod.rs"]
mod support;

fn main() -> ExitCode {
    support::main_with(run)
}

/// The process's peak resident memory (MiB) from /proc/self/status, NaN where unreadable.
fn peak_resident_mib() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse::<f64>().ok())
        })
        .map_or(f64::NAN, |kib| kib / 1024.0)
}

fn run() -> Result<ExitCode, String> {
    let args: Vec<String> = std::env::args().collect();
    let up_to = support::count_arg(&args, "--up-to", 1000);
    let model = box_conveyor::robot().map_err(|e| e.to_string())?;
    let path = box_conveyor::path();
    let limits = box_conveyor::limits(&model);
    let scene = box_conveyor::scene(&model).map_err(|e| e.to_string())?;
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!(
        "box_conveyor (gamma_t = 1), estimate vs one measured run per N; {} cores, load {}",
        std::thread::available_parallelism().map_or(0, |n| n.get()),
        load.split_whitespace()
            .take(3)
            .collect::<Vec<_>>()
            .join(" ")
    );
    println!(
        "{:>6} {:>9} {:>12} {:>9} {:>6} {:>8} {:>6} {:>6} {:>10} {:>12} {:>14}",
        "N",
        "est. [s]",
        "measured [s]",
        "est. iter",
        "iter",
        "est. r1",
        "r1",
        "rounds",
        "est. [MiB]",
        "peak RSS MiB",
        "status"
    );
    let limit = WorkLimit::default();
    let from = support::count_arg(&args, "--from", 1);
    for n in [50, 100, 200, 500, 1000, 1500, 2000, 5000, 10_000, 100_000] {
        if n < from {
            continue;
        }
        let settings = CollisionSettings {
            gamma_t: 1.0,
            work_limit: WorkLimit {
                max_seconds: f64::INFINITY,
                max_memory_bytes: f64::INFINITY,
            },
            ..CollisionSettings::with_intervals(n)
        };
        let basis = SolveBasis::of(&settings);
        let estimate = WorkEstimate::of(&scene, n, model.dof(), basis);
        if n > up_to {
            println!(
                "{n:>6} {:>9.1} {:>12} {:>9.0} {:>6} {:>8.0} {:>6} {:>6} {:>10.1} {:>12} {:>14}",
                estimate.seconds,
                "-",
                estimate.iterations,
                "-",
                estimate.first_round_iterations,
                "-",
                "-",
                estimate.memory_bytes / 1048576.0,
                "-",
                if estimate.check(&limit, 1000).is_ok() {
                    "within limit"
                } else {
                    "refused"
                }
            );
            continue;
        }
        let started = Instant::now();
        let solution = solve_collision(&model, &path, &limits, &scene, &settings)
            .map_err(|e| format!("N = {n}: {e}"))?;
        let status = format!("{:?}", solution.status);
        println!(
            "{n:>6} {:>9.1} {:>12.1} {:>9.0} {:>6} {:>8.0} {:>6} {:>6} {:>10.1} {:>12.1} {status:>14}",
            estimate.seconds,
            started.elapsed().as_secs_f64(),
            estimate.iterations,
            solution.iterations,
            estimate.first_round_iterations,
            solution.rounds.first().map_or(0, |r| r.iterations),
            solution.rounds.len(),
            estimate.memory_bytes / 1048576.0,
            peak_resident_mib(),
        );
    }
    Ok(ExitCode::SUCCESS)
}
