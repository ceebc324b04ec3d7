//! Throughput of the C API from several threads: box_conveyor.toml and two_robots.toml solved
//! serially (median of R runs each), then by T threads, each with its own handles, K solves of
//! each scenario (alternating; threads start on different scenarios). A unit of work is
//! `toppath_solve` plus reading every result (statuses, `T`, iterations, clearance, the seven
//! arrays of `toppath_sample` at 1 kHz, `toppath_result_json`), as in tests/capi_threads.rs;
//! every threaded result is compared bit for bit with the serial one.
//!
//! Ipopt solves are serialised process-wide (MUMPS is not thread-safe), so the expected
//! speedup is about 1: only the work outside Ipopt (scenario checks, the native free-space and
//! clearance phases, sampling, the fine-grid certification, the JSON) can overlap.
//!
//! `cargo run --release --example bench_threads [-- --threads T] [--solves K] [--repeats R]`
//! (defaults 4, 25, 5)

#[path = "../tests/common/capi_outcome.rs"]
mod capi_outcome;
#[path = "support/mod.rs"]
mod support;

use std::process::ExitCode;
use std::sync::{Arc, Barrier};
use std::time::Instant;

use capi_outcome::{Handle, Outcome};
use support::{count_arg, median};

const SCENARIOS: [&str; 2] = ["scenarios/box_conveyor.toml", "scenarios/two_robots.toml"];

fn main() -> ExitCode {
    support::main_with(run)
}

fn run() -> Result<ExitCode, String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let threads = count_arg(&args, "--threads", 4);
    let solves = count_arg(&args, "--solves", 25);
    let repeats = count_arg(&args, "--repeats", 5);
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    println!(
        "machine: {}, {cores} cores available; load average at start {}",
        support::machine(),
        support::loadavg()
    );

    // Serial: a fresh handle per run, the solve and the reads timed.
    let mut references = Vec::new();
    let mut serial_medians = Vec::new();
    for scenario in SCENARIOS {
        let mut times = Vec::new();
        let mut reference: Option<Outcome> = None;
        for _ in 0..repeats {
            let mut h = Handle::open(scenario);
            let start = Instant::now();
            h.solve();
            let outcome = h.outcome();
            times.push(start.elapsed().as_secs_f64());
            match &reference {
                None => reference = Some(outcome),
                Some(r) => {
                    if let Some(d) = outcome.differences(r) {
                        return Err(format!("{scenario}: two serial solves differ:\n{d}"));
                    }
                }
            }
        }
        serial_medians.push(median(times));
        references.push(reference.expect("repeats >= 1"));
    }

    // Threaded: every thread opens its handles, waits for the others, then solves.
    let references = Arc::new(references);
    let barrier = Arc::new(Barrier::new(threads + 1));
    let workers: Vec<_> = (0..threads)
        .map(|t| {
            let (references, barrier) = (Arc::clone(&references), Arc::clone(&barrier));
            std::thread::spawn(move || {
                let mut handles: Vec<Handle> = SCENARIOS.iter().map(|s| Handle::open(s)).collect();
                barrier.wait();
                let mut differing = 0;
                for _ in 0..solves {
                    for k in 0..SCENARIOS.len() {
                        let k = (k + t) % SCENARIOS.len();
                        handles[k].solve();
                        if let Some(d) = handles[k].outcome().differences(&references[k]) {
                            eprintln!("thread {t}, {}:\n{d}", SCENARIOS[k]);
                            differing += 1;
                        }
                    }
                }
                differing
            })
        })
        .collect();
    barrier.wait();
    let start = Instant::now();
    let mut differing = 0;
    for w in workers {
        differing += w
            .join()
            .map_err(|_| "a solving thread panicked".to_string())?;
    }
    let wall = start.elapsed().as_secs_f64();
    let load_after = support::loadavg();

    let total = threads * solves * SCENARIOS.len();
    let serial_equivalent: f64 = serial_medians
        .iter()
        .map(|m| m * (threads * solves) as f64)
        .sum();
    println!("\n| scenario | serial solve, median of {repeats} [s] | serial solves/s |");
    println!("|---|---:|---:|");
    for (scenario, m) in SCENARIOS.iter().zip(&serial_medians) {
        println!("| {scenario} | {m:.3} | {:.2} |", 1.0 / m);
    }
    println!(
        "\n| threads x solves per scenario | solves | wall [s] | solves/s | serial time of the same solves [s] | speedup | results equal to serial |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|");
    println!(
        "| {threads} x {solves} (x {} scenarios) | {total} | {wall:.2} | {:.2} | {serial_equivalent:.2} | {:.2} | {} of {total} |",
        SCENARIOS.len(),
        total as f64 / wall,
        serial_equivalent / wall,
        total - differing
    );
    println!("\nload average at the end {load_after}");
    Ok(if differing == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}
