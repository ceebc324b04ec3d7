//! The long run of the seeded avoidance suite (tests/support/avoidance_cases.rs, whose first
//! cases are tests/collision_suite.rs): `--cases` boxes of varied sizes, speeds and crossing
//! times around the box_conveyor path, two boxes at once, a box at rest beside a moving one,
//! and two robots on varied paths.
//! Prints the counts by outcome and kind, the median and worst solve times and iterations, and
//! every case that violates a criterion (certified but short of `ε − 1e-4 m` at 1 kHz or over a
//! limit; not certified although a clear start exists; a solver's infeasibility as the answer);
//! exit code 1 when one does.
//!
//! `cargo run --release --example bench_avoidance -- [--cases N (240)] [--seed S (2013)]
//! [--linear-solver mumps|ldlt] [--backend ipopt|native|native-then-ipopt]` (the collision
//! solver: the default native method with Ipopt as its fallback, Ipopt alone, or the native
//! method alone; Ipopt with the given linear solver, the LDLᵀ by default)

use std::collections::BTreeMap;
use std::process::ExitCode;

#[path = "support/mod.rs"]
mod support;
use support::{loadavg, machine, median, parse_value};

#[path = "../tests/support/avoidance_cases.rs"]
mod avoidance_cases;
use avoidance_cases::{status_name, Outcome, Suite};
use toppath::collision::{CollisionBackend, CollisionStatus};
use toppath::solvers::ipopt::LinearSolver;

const USAGE: &str = "bench_avoidance [--cases N (240)] [--seed S (2013)] \
                     [--linear-solver mumps|ldlt (ldlt)] \
                     [--backend ipopt|native|native-then-ipopt (native-then-ipopt)]";

fn main() -> ExitCode {
    support::main_with(run)
}

fn run() -> Result<ExitCode, String> {
    let (mut cases, mut seed, mut linear_solver) = (240_usize, 2013_u64, LinearSolver::Ldlt);
    let mut backend = CollisionBackend::native_then_ipopt();
    let mut args = std::env::args().skip(1);
    while let Some(flag) = args.next() {
        let value = args
            .next()
            .ok_or(format!("{flag} needs a value (usage: {USAGE})"))?;
        match flag.as_str() {
            "--cases" => cases = parse_value("--cases", &value, "a number of cases")?,
            "--seed" => seed = parse_value("--seed", &value, "a seed")?,
            "--linear-solver" => {
                linear_solver = match value.as_str() {
                    "mumps" => LinearSolver::Mumps,
                    "ldlt" => LinearSolver::Ldlt,
                    _ => return Err(format!("--linear-solver {value}: mumps or ldlt")),
                }
            }
            "--backend" => {
                backend = match value.as_str() {
                    "ipopt" => CollisionBackend::ipopt(),
                    "native" => CollisionBackend::native(),
                    "native-then-ipopt" => CollisionBackend::native_then_ipopt(),
                    _ => {
                        return Err(format!(
                            "--backend {value}: ipopt, native or native-then-ipopt"
                        ))
                    }
                }
            }
            _ => return Err(format!("unknown argument '{flag}' (usage: {USAGE})")),
        }
    }
    println!(
        "machine: {}; load average at start {}; {cases} cases, seed {seed}",
        machine(),
        loadavg()
    );
    let mut suite = Suite::new();
    if let Some(options) = backend.ipopt_options_mut() {
        options.linear_solver = linear_solver;
    }
    println!(
        "collision solver: {} (Ipopt's linear solver {linear_solver:?})",
        backend.name()
    );
    suite.settings.backend = backend;
    let outcomes: Vec<Outcome> = (0..cases).map(|i| suite.run(suite.case(seed, i))).collect();
    let mut counts: BTreeMap<(String, String), usize> = BTreeMap::new();
    for o in &outcomes {
        let kind = format!("{:?}", o.case.kind);
        *counts.entry((status_name(&o.status), kind)).or_default() += 1;
    }
    println!("\n| outcome | kind | cases |\n|---|---|---:|");
    for ((status, kind), n) in &counts {
        println!("| {status} | {kind} | {n} |");
    }
    // The proofs of CannotBeAvoided, by the sentence each states.
    let proofs = [
        ("an obstacle at rest too close to the path", "is at rest"),
        (
            "at the start configuration at t = 0",
            "at t = 0 the obstacle",
        ),
        ("resting at the end before any motion arrives", "rests"),
        ("a barrier in the plane of s and t", "enclose the start"),
    ];
    println!("\n| proof of CannotBeAvoided | cases | median time (s) |\n|---|---:|---:|");
    for (proof, phrase) in proofs {
        let times: Vec<f64> = outcomes
            .iter()
            .filter(|o| o.status == CollisionStatus::CannotBeAvoided && o.message.contains(phrase))
            .map(|o| o.seconds)
            .collect();
        let n = times.len();
        let time = if n > 0 {
            format!("{:.3}", median(times))
        } else {
            "-".into()
        };
        println!("| {proof} | {n} | {time} |");
    }
    let clear = outcomes.iter().filter(|o| o.clear_start).count();
    let certified: Vec<&Outcome> = outcomes
        .iter()
        .filter(|o| o.clearance_1khz.is_finite())
        .collect();
    println!(
        "\n{clear} cases have a clear start; {} certified, all re-checked at 1 kHz (smallest \
         margin distance - eps {:+.2e} m)",
        certified.len(),
        certified
            .iter()
            .map(|o| o.clearance_1khz)
            .fold(f64::INFINITY, f64::min)
    );
    let seconds: Vec<f64> = outcomes.iter().map(|o| o.seconds).collect();
    let iterations: Vec<f64> = outcomes.iter().map(|o| o.iterations as f64).collect();
    let worst = outcomes
        .iter()
        .max_by(|a, b| a.seconds.total_cmp(&b.seconds))
        .ok_or("no cases")?;
    println!(
        "solve time: median {:.3} s, worst {:.3} s (case {}); iterations: median {}, worst {}",
        median(seconds),
        worst.seconds,
        worst.case.index,
        median(iterations.clone()),
        iterations.iter().cloned().fold(0.0, f64::max)
    );
    for o in outcomes
        .iter()
        .filter(|o| o.status == CollisionStatus::NotCertified)
    {
        println!(
            "not certified: case {} ({:?}, boxes {:?}): {}",
            o.case.index, o.case.kind, o.case.boxes, o.message
        );
    }
    let violating: Vec<&Outcome> = outcomes
        .iter()
        .filter(|o| !o.violations.is_empty())
        .collect();
    for o in &violating {
        println!(
            "VIOLATION case {} ({:?}, boxes {:?}): {} — {}: {}",
            o.case.index,
            o.case.kind,
            o.case.boxes,
            o.violations.join("; "),
            status_name(&o.status),
            o.message
        );
    }
    println!(
        "{} violations; load average at end {}",
        violating.len(),
        loadavg()
    );
    Ok(if violating.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}
