//! Benchmark of the NLP layer inside Ipopt solves of about 5,000 variables: time per callback
//! type and the share of the whole solve spent in our callbacks (median of repeated solves).
//!
//! `cargo run --release --example bench_nlp_callbacks [-- --repeats R]`

use toppath::nlp::test_problems::{double_integrator, extended_rosenbrock, pendulum_swing_up};
use toppath::nlp::{CallbackTime, Nlp, NlpSolution, NlpSolver};
use toppath::solvers::ipopt::{IpoptOptions, IpoptSolver};

#[path = "support/mod.rs"]
mod support;
use support::median;

fn per_call_us(c: &CallbackTime) -> f64 {
    if c.calls == 0 {
        0.0
    } else {
        1e6 * c.seconds / c.calls as f64
    }
}

fn main() {
    let repeats = support::repeats(7);
    let problems: Vec<(&str, Nlp)> = vec![
        ("pendulum swing-up N=1666", pendulum_swing_up(1666)),
        ("double integrator N=1666", double_integrator(1666)),
        ("ext. Rosenbrock n=5000", extended_rosenbrock(2500)),
    ];
    let solver = IpoptSolver::new(IpoptOptions::default()).expect("default options are valid");
    println!(
        "Ipopt {} solves per problem, medians; per-call times in microseconds",
        repeats
    );
    println!(
        "{:<26} {:>6} {:>5} {:>5} {:>9} {:>9} {:>8} {:>8} {:>8} {:>8} {:>8} {:>7}",
        "problem",
        "n",
        "m",
        "iter",
        "total ms",
        "cb ms",
        "f us",
        "grad us",
        "g us",
        "jac us",
        "hess us",
        "cb %"
    );
    for (name, nlp) in &problems {
        let runs: Vec<NlpSolution> = (0..repeats)
            .map(|_| solver.solve(nlp).unwrap_or_else(|e| panic!("{name}: {e}")))
            .collect();
        let status = runs[0].status;
        let med = |f: &dyn Fn(&NlpSolution) -> f64| median(runs.iter().map(f).collect());
        let total = med(&|s| s.timing.total_seconds);
        let cb = med(&|s| s.timing.callback_seconds);
        println!(
            "{:<26} {:>6} {:>5} {:>5} {:>9.2} {:>9.2} {:>8.1} {:>8.1} {:>8.1} {:>8.1} {:>8.1} {:>6.1}%  {:?}",
            name,
            nlp.num_variables(),
            nlp.num_constraints(),
            runs[0].iterations,
            1e3 * total,
            1e3 * cb,
            med(&|s| per_call_us(&s.timing.objective)),
            med(&|s| per_call_us(&s.timing.gradient)),
            med(&|s| per_call_us(&s.timing.constraints)),
            med(&|s| per_call_us(&s.timing.jacobian)),
            med(&|s| per_call_us(&s.timing.hessian)),
            100.0 * med(&|s| s.timing.callback_seconds / s.timing.total_seconds),
            status,
        );
    }
}
