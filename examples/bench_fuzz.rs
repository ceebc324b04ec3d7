//! The long run of the scenario fuzzer (the mutator and criteria of
//! tests/support/scenario_fuzz.rs, whose quick run is tests/scenario_fuzz.rs): `--inputs`
//! seeded mutations of every shipped and test scenario through `Scenario::from_str` and the C
//! API's `toppath_problem_from_string`, then `--solves` cheap valid mutations solved and their
//! certified robots re-checked at 1 kHz. Prints the classes, failures, the slowest input, the
//! median time per input, the throughput and the machine's load; exit code 1 when an input
//! fails a criterion. Failing inputs are written to target/scenario_fuzz/.
//!
//! `cargo run --release --example bench_fuzz -- [--inputs N] [--seed S] [--threads K] [--solves M]
//! [--longest-string BYTES]`

use std::process::ExitCode;
use std::time::Instant;

#[path = "support/mod.rs"]
mod support;
use support::{median, parse_flags, parse_value};

#[path = "../tests/support/scenario_fuzz.rs"]
mod scenario_fuzz;
use scenario_fuzz::Class;

const USAGE: &str = "bench_fuzz [--inputs N (1000000)] [--seed S (1)] [--threads K (2)] \
                     [--solves M (8)] [--longest-string BYTES (1048576)]";

fn main() -> ExitCode {
    support::main_with(run)
}

fn run() -> Result<ExitCode, String> {
    let flags = parse_flags(
        USAGE,
        &[
            "--inputs",
            "--seed",
            "--threads",
            "--solves",
            "--longest-string",
        ],
    )?;
    let number = |i: usize, name: &str, default: u64| -> Result<u64, String> {
        flags[i].as_deref().map_or(Ok(default), |v| {
            parse_value(name, v, "a non-negative integer")
        })
    };
    let inputs = number(0, "--inputs", 1_000_000)?;
    let run_seed = number(1, "--seed", 1)?;
    let threads = number(2, "--threads", 2)?.max(1) as usize;
    let max_solves = number(3, "--solves", 8)? as usize;
    let longest_string = number(4, "--longest-string", 1 << 20)? as usize;
    scenario_fuzz::set_longest_string(longest_string);
    let seeds = scenario_fuzz::seeds();
    let load_before = support::loadavg();
    println!(
        "scenario fuzz: {inputs} inputs from {} seeds, run seed {run_seed}, {threads} threads, \
         strings up to {longest_string} bytes",
        seeds.len()
    );
    let start = Instant::now();
    // Blocks of 50 000 inputs, each with a progress line (a long run is hours on a busy machine).
    let block = 50_000;
    let mut tally = scenario_fuzz::Tally::default();
    for first in (0..inputs).step_by(block as usize) {
        tally.merge(scenario_fuzz::run(
            &seeds,
            run_seed,
            first..(first + block).min(inputs),
            threads,
        ));
        eprintln!(
            "progress: {} inputs, {} valid, {} failed, slowest {:.1} ms, {:.0} s, load {}",
            tally.inputs,
            tally.count(Class::Valid),
            tally.failed,
            tally.slowest.0.as_secs_f64() * 1e3,
            start.elapsed().as_secs_f64(),
            support::loadavg()
        );
    }
    let seconds = start.elapsed().as_secs_f64();
    let load_after = support::loadavg();
    let selection = scenario_fuzz::solve_selection(&tally, max_solves);
    let solves = scenario_fuzz::run_solves(&seeds, run_seed, &selection);

    let share = |n: u64| 100.0 * n as f64 / tally.inputs.max(1) as f64;
    println!("{:<34} {:>10} {:>8}", "", "inputs", "share");
    let rows = [
        ("valid", tally.count(Class::Valid)),
        ("rejected: parse", tally.count(Class::Parse)),
        ("rejected: invalid", tally.count(Class::Invalid)),
        ("rejected: infeasible", tally.count(Class::Infeasible)),
        ("rejected: read", tally.count(Class::Read)),
        ("rejected: solver/output (wrong)", tally.count(Class::Other)),
        ("panics", tally.count(Class::Panic)),
        ("not UTF-8 for the C API", tally.not_utf8),
        ("failed a criterion", tally.failed),
    ];
    for (name, n) in rows {
        println!("{name:<34} {n:>10} {:>7.2}%", share(n));
    }
    let slowest = &tally.slowest;
    println!(
        "{:<34} {:>10.1}   (input {} from {}: {})",
        "slowest call [ms]",
        slowest.0.as_secs_f64() * 1e3,
        slowest.1,
        slowest.2,
        slowest.3.join("; ")
    );
    let micros: Vec<f64> = tally.micros.iter().map(|&m| f64::from(m)).collect();
    let max_micros = micros.iter().copied().fold(0.0, f64::max);
    println!(
        "{:<34} {:>10.1}   (largest {:.1} ms)",
        "median per input [µs]",
        median(micros),
        max_micros / 1e3
    );
    println!(
        "{:<34} {:>10.0}   ({seconds:.1} s wall)",
        "inputs/s",
        tally.inputs as f64 / seconds
    );
    println!(
        "{:<34} {load_before} -> {load_after}",
        "load average (1, 5, 15 min)"
    );
    println!(
        "{:<34} {:>10}   (certified robots re-checked {}, other statuses {}, errors {}, slowest {:.2} s)",
        "solved",
        solves.solved,
        solves.certified,
        solves.other,
        solves.errors,
        solves.slowest.0
    );
    for f in &tally.failures {
        println!("FAILED {}", scenario_fuzz::describe(f));
    }
    if tally.failed as usize > tally.failures.len() {
        println!(
            "... and {} more",
            tally.failed as usize - tally.failures.len()
        );
    }
    for (index, seed, what) in &solves.failures {
        println!("SOLVE FAILED input {index} from {seed}: {what}");
    }
    Ok(if tally.failed == 0 && solves.failures.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}
