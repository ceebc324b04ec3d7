//! Solves Hock–Schittkowski problem 71 through the NLP layer and Ipopt, printing the iteration
//! table from the intermediate callback and the result.
//!
//! `cargo run --release --example hs071`

use toppath::nlp::test_problems::{hs071, HS071_OPTIMUM};
use toppath::nlp::{Control, IterationRecord, NlpSolver, StartPoint};
use toppath::solvers::ipopt::{IpoptOptions, IpoptSolver};

fn main() {
    let nlp = hs071();
    println!(
        "Hock–Schittkowski 71: {} variables, {} constraints",
        nlp.num_variables(),
        nlp.num_constraints()
    );
    println!(
        "{:>4} {:>14} {:>10} {:>10} {:>8} {:>9} {:>9} phase",
        "iter", "objective", "inf_pr", "inf_du", "lg(mu)", "alpha_du", "alpha_pr"
    );
    let mut print = |r: &IterationRecord| {
        println!(
            "{:>4} {:>14.7e} {:>10.2e} {:>10.2e} {:>8.1} {:>9.2e} {:>9.2e} {}",
            r.iteration,
            r.objective,
            r.primal_infeasibility,
            r.dual_infeasibility,
            r.mu.log10(),
            r.alpha_dual,
            r.alpha_primal,
            if r.restoration { "restoration" } else { "" }
        );
        Control::Continue
    };
    let solver = match IpoptSolver::new(IpoptOptions::default()) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    };
    match solver.solve_monitored(&nlp, &StartPoint::default(), &mut print) {
        Ok(sol) => {
            println!();
            println!("status      {:?} ({:?})", sol.status, sol.backend_status);
            println!("iterations  {}", sol.iterations);
            println!(
                "f*          {:.7}  (literature: {HS071_OPTIMUM})",
                sol.objective
            );
            println!("x*          {:?}", sol.x);
            let t = sol.timing;
            println!(
                "time        {:.3} ms total, {:.3} ms in Ipopt, {:.3} ms in callbacks",
                1e3 * t.total_seconds,
                1e3 * t.backend_seconds,
                1e3 * t.callback_seconds
            );
            if !sol.status.is_success() {
                std::process::exit(1);
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}
