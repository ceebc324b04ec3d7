//! The Hock–Schittkowski suite (src/nlp/hock_schittkowski.rs): the native interior-point solver
//! and Ipopt, each with default options, must solve every problem to its literature optimum and
//! agree with each other.

use toppath::nlp::hock_schittkowski::problems;
use toppath::nlp::{NlpSolution, NlpSolver, SolveStatus};
use toppath::solvers::interior_point::{InteriorPointOptions, InteriorPointSolver};
use toppath::solvers::ipopt::{IpoptOptions, IpoptSolver};

/// Relative tolerance on the objective against the literature optimum (`× max(1, |f*|)`); every
/// optimum of the suite is given to at least 8 significant digits.
const OPTIMUM_TOLERANCE: f64 = 1e-6;

/// Relative tolerance between the two solvers' objectives (`× max(1, |f*|)`).
const AGREEMENT_TOLERANCE: f64 = 1e-6;

fn check(
    solver: &str,
    name: &str,
    solution: &NlpSolution,
    optimum: f64,
    failures: &mut Vec<String>,
) {
    let scale = optimum.abs().max(1.0);
    if solution.status != SolveStatus::Optimal {
        failures.push(format!(
            "{name}: {solver} ended {:?} ({}) after {} iterations",
            solution.status, solution.backend_status.name, solution.iterations
        ));
    } else if (solution.objective - optimum).abs() > OPTIMUM_TOLERANCE * scale {
        failures.push(format!(
            "{name}: {solver} f = {:.12e}, literature f* = {optimum:.12e}",
            solution.objective
        ));
    }
}

#[test]
fn both_solvers_reach_the_literature_optima() {
    let native = InteriorPointSolver::new(InteriorPointOptions::default()).unwrap();
    let ipopt = IpoptSolver::new(IpoptOptions::default()).unwrap();
    let suite = problems();
    assert!(suite.len() >= 22, "{} problems", suite.len());
    let mut failures = Vec::new();
    for problem in &suite {
        let name = problem.name;
        let ours = native.solve(&problem.nlp).unwrap();
        let reference = ipopt.solve(&problem.nlp).unwrap();
        println!(
            "{name}: native {:?} {} it f = {:.12e}; Ipopt {:?} {} it f = {:.12e}; f* = {:.12e}",
            ours.status,
            ours.iterations,
            ours.objective,
            reference.status,
            reference.iterations,
            reference.objective,
            problem.optimum
        );
        check("Ipopt", name, &reference, problem.optimum, &mut failures);
        check("native", name, &ours, problem.optimum, &mut failures);
        let scale = problem.optimum.abs().max(1.0);
        if (ours.objective - reference.objective).abs() > AGREEMENT_TOLERANCE * scale {
            failures.push(format!(
                "{name}: native f = {:.12e} against Ipopt's {:.12e}",
                ours.objective, reference.objective
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn names_are_unique_and_problems_are_small() {
    let suite = problems();
    let mut names: Vec<&str> = suite.iter().map(|p| p.name).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), suite.len());
    for p in &suite {
        assert!(p.name.starts_with("hs") && p.name.len() == 5, "{}", p.name);
        assert!(p.nlp.num_variables() <= 10, "{}", p.name);
        assert!(p.optimum.is_finite(), "{}", p.name);
    }
}

/// HS27 from `x⁰ = (2, 2, 2)`: the filter line search stalls near `x = (1, 1, ·)`, where the
/// objective is 0 but the equality `x1 + x3² + 1 = 0` (which needs `x1 ≤ −1`) is violated by
/// 2. Without a restoration phase the native method ended there (`NumericalFailure` after 54
/// iterations); with it, it must pass through restoration iterations and reach the literature
/// optimum `f* = 0.04` at `(−1, 1, 0)` (Ipopt: 58 iterations).
#[test]
fn the_native_restoration_phase_solves_hs027() {
    let problem = problems()
        .into_iter()
        .find(|p| p.name == "hs027")
        .expect("hs027 is in the suite");
    let native = InteriorPointSolver::new(InteriorPointOptions::default()).unwrap();
    let solution = native.solve(&problem.nlp).unwrap();
    let restoration = solution.log.iter().filter(|r| r.restoration).count();
    assert!(
        restoration > 0,
        "no restoration iteration in {:?}",
        solution.log
    );
    assert_eq!(solution.status, SolveStatus::Optimal, "{solution:?}");
    assert!(
        (solution.objective - 0.04).abs() < 1e-8,
        "f = {}",
        solution.objective
    );
    for (x, expected) in solution.x.iter().zip([-1.0, 1.0, 0.0]) {
        assert!((x - expected).abs() < 1e-4, "x = {:?}", solution.x);
    }
}
