//! The Hock–Schittkowski suite (`toppath::nlp::hock_schittkowski`) on the native interior-point
//! solver and Ipopt, both with default options: one Markdown row per problem with its size
//! (`n` variables, `m` constraint rows), literature optimum `f*` and, per solver, iterations,
//! wall time of the solve and `|f − f*|`, medians over the repeats. A solve that does not end
//! `Optimal` is marked `✗` and listed under the table.
//!
//! `cargo run --release --example bench_nlp_suite [-- --repeats R]` (default 5)

use std::process::ExitCode;
use std::time::Instant;

use toppath::nlp::hock_schittkowski::{problems, HsProblem};
use toppath::nlp::{NlpSolver, SolveStatus};
use toppath::solvers::interior_point::{InteriorPointOptions, InteriorPointSolver};
use toppath::solvers::ipopt::{IpoptOptions, IpoptSolver};

#[path = "support/mod.rs"]
mod support;
use support::{loadavg, machine, median};

fn main() -> ExitCode {
    support::main_with(run)
}

/// Medians of one solver's runs on one problem, and the statuses that were not `Optimal`.
struct Summary {
    iterations: f64,
    ms: f64,
    error: f64,
    failures: Vec<SolveStatus>,
}

fn bench(solver: &dyn NlpSolver, problem: &HsProblem, repeats: usize) -> Result<Summary, String> {
    let mut iterations = Vec::with_capacity(repeats);
    let mut ms = Vec::with_capacity(repeats);
    let mut error = Vec::with_capacity(repeats);
    let mut failures = Vec::new();
    for _ in 0..repeats {
        let start = Instant::now();
        let solution = solver
            .solve(&problem.nlp)
            .map_err(|e| format!("{}, {}: {e}", problem.name, solver.name()))?;
        ms.push(start.elapsed().as_secs_f64() * 1e3);
        iterations.push(solution.iterations as f64);
        error.push((solution.objective - problem.optimum).abs());
        if solution.status != SolveStatus::Optimal && !failures.contains(&solution.status) {
            failures.push(solution.status);
        }
    }
    Ok(Summary {
        iterations: median(iterations),
        ms: median(ms),
        error: median(error),
        failures,
    })
}

/// The three cells of a solver: iterations (`✗` when a run was not `Optimal`), ms, `|f − f*|`.
fn cells(s: &Summary) -> String {
    let mark = if s.failures.is_empty() { "" } else { " ✗" };
    format!("{}{mark} | {:.3} | {:.1e}", s.iterations, s.ms, s.error)
}

fn run() -> Result<ExitCode, String> {
    let repeats = support::repeats(5);
    let native = InteriorPointSolver::new(InteriorPointOptions::default())
        .map_err(|e| format!("native options: {e}"))?;
    let ipopt =
        IpoptSolver::new(IpoptOptions::default()).map_err(|e| format!("Ipopt options: {e}"))?;
    println!(
        "machine: {}; load average at start {}; medians of {repeats} runs",
        machine(),
        loadavg()
    );
    println!();
    println!(
        "| problem | n | m | f* | native it | native ms | native abs(f − f*) | Ipopt it | Ipopt ms | Ipopt abs(f − f*) |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    let mut notes = Vec::new();
    let (mut native_ms, mut ipopt_ms) = (0.0, 0.0);
    for problem in problems() {
        let ours = bench(&native, &problem, repeats)?;
        let reference = bench(&ipopt, &problem, repeats)?;
        println!(
            "| {} | {} | {} | {} | {} | {} |",
            problem.name,
            problem.nlp.num_variables(),
            problem.nlp.num_constraints(),
            problem.optimum,
            cells(&ours),
            cells(&reference)
        );
        native_ms += ours.ms;
        ipopt_ms += reference.ms;
        for (label, s) in [("native", &ours), ("Ipopt", &reference)] {
            if !s.failures.is_empty() {
                notes.push(format!("{} {label}: {:?}", problem.name, s.failures));
            }
        }
    }
    println!();
    println!("sum of the medians: native {native_ms:.3} ms, Ipopt {ipopt_ms:.3} ms");
    for note in &notes {
        println!("✗ not Optimal: {note}");
    }
    Ok(ExitCode::SUCCESS)
}
