//! Known optima through the NLP layer and the Ipopt backend.

use toppath::nlp::test_problems::{
    double_integrator, double_integrator_optimum, extended_rosenbrock, hs040, hs040_solution,
    hs071, HS071_OPTIMUM,
};
use toppath::nlp::{BackendStatus, NlpSolver, SolveStatus, StartPoint};
use toppath::solvers::ipopt::{HessianMode, IpoptOptions, IpoptSolver, IpoptStatus};

fn solver(hessian: HessianMode) -> IpoptSolver {
    IpoptSolver::new(IpoptOptions {
        hessian,
        ..IpoptOptions::default()
    })
    .unwrap()
}

#[test]
fn hs071_exact_hessian_reaches_literature_optimum() {
    let sol = solver(HessianMode::Exact).solve(&hs071()).unwrap();
    assert_eq!(sol.status, SolveStatus::Optimal);
    assert_eq!(
        sol.backend_status,
        BackendStatus {
            backend: "Ipopt",
            code: 0,
            name: "Solve_Succeeded"
        }
    );
    assert_eq!(
        IpoptStatus::from_backend_status(&sol.backend_status),
        Some(IpoptStatus::SolveSucceeded)
    );
    assert_eq!(
        solver(HessianMode::Exact).name(),
        sol.backend_status.backend
    );
    // Literature value has 9 significant digits.
    assert!(
        (sol.objective - HS071_OPTIMUM).abs() < 1e-6,
        "f = {}",
        sol.objective
    );
    let expected = [1.0, 4.742_999_4, 3.821_150_3, 1.379_408_2];
    for (x, e) in sol.x.iter().zip(expected) {
        assert!((x - e).abs() < 1e-5, "x = {:?}", sol.x);
    }
    // Constraint values returned, active constraints at their bounds.
    assert!((sol.constraints[0] - 25.0).abs() < 1e-6);
    assert!((sol.constraints[1] - 40.0).abs() < 1e-6);
    // The log has one record per iteration, starting at 0.
    assert_eq!(sol.log.len(), sol.iterations + 1);
    assert_eq!(sol.log[0].iteration, 0);
    assert!(sol.log.last().unwrap().primal_infeasibility < 1e-8);
    // x0 sits at its lower bound: positive lower-bound multiplier, and Ipopt's sign convention.
    assert!(sol.multipliers.lower_bounds[0] > 0.1);
    assert!(sol.timing.total_seconds >= sol.timing.callback_seconds);
    assert!(sol.timing.hessian.calls > 0);
}

#[test]
fn hs071_limited_memory_reaches_literature_optimum() {
    let sol = solver(HessianMode::LimitedMemory).solve(&hs071()).unwrap();
    assert_eq!(sol.status, SolveStatus::Optimal);
    assert!(
        (sol.objective - HS071_OPTIMUM).abs() < 1e-6,
        "f = {}",
        sol.objective
    );
    assert_eq!(
        sol.timing.hessian.calls, 0,
        "L-BFGS must not call the Hessian"
    );
}

#[test]
fn hs040_equality_constrained_optimum() {
    let sol = solver(HessianMode::Exact).solve(&hs040()).unwrap();
    assert_eq!(sol.status, SolveStatus::Optimal);
    assert!((sol.objective + 0.25).abs() < 1e-6, "f = {}", sol.objective);
    for (x, e) in sol.x.iter().zip(hs040_solution()) {
        assert!((x - e).abs() < 1e-6, "x = {:?}", sol.x);
    }
}

#[test]
fn extended_rosenbrock_5000_variables() {
    let nlp = extended_rosenbrock(2500);
    assert_eq!(nlp.num_variables(), 5000);
    // Block-diagonal Hessian: 3 lower-triangle entries per pair.
    assert_eq!(nlp.hessian_nnz(), 3 * 2500);
    let sol = solver(HessianMode::Exact).solve(&nlp).unwrap();
    assert_eq!(sol.status, SolveStatus::Optimal);
    assert!(sol.objective.abs() < 1e-6, "f = {}", sol.objective);
    assert!(sol.x.iter().all(|x| (x - 1.0).abs() < 1e-6));
}

#[test]
fn double_integrator_matches_closed_form_optimum() {
    let intervals = 2000;
    let nlp = double_integrator(intervals);
    assert_eq!(nlp.num_variables(), 3 * intervals + 2);
    let reference = double_integrator_optimum(intervals);
    // The discrete optimum tends to the continuous one, 12.
    assert!((reference - 12.0).abs() < 1e-3, "reference {reference}");
    let sol = solver(HessianMode::Exact).solve(&nlp).unwrap();
    assert_eq!(sol.status, SolveStatus::Optimal);
    assert!(
        ((sol.objective - reference) / reference).abs() < 1e-6,
        "f = {}, reference {reference}",
        sol.objective
    );
    // u(t) ≈ 6 − 12 t at the interval midpoints.
    let u = &nlp.variable_groups()[2];
    for k in [0, intervals / 2, intervals - 1] {
        let t = (k as f64 + 0.5) / intervals as f64;
        assert!((sol.x[u.at(k)] - (6.0 - 12.0 * t)).abs() < 1e-2);
    }
}

#[test]
fn warm_start_from_a_solution_converges_at_once() {
    let nlp = hs071();
    let first = solver(HessianMode::Exact).solve(&nlp).unwrap();
    // A warm start only pays with a small initial barrier parameter.
    let warm = IpoptSolver::new(IpoptOptions {
        warm_start: true,
        mu_init: Some(1e-9),
        ..IpoptOptions::default()
    })
    .unwrap();
    let start = StartPoint {
        x: Some(first.x.clone()),
        multipliers: Some(first.multipliers.clone()),
    };
    let sol = warm
        .solve_monitored(&nlp, &start, &mut toppath::nlp::NoMonitor)
        .unwrap();
    assert_eq!(sol.status, SolveStatus::Optimal);
    assert!(
        sol.iterations <= 3 && sol.iterations < first.iterations,
        "warm start took {} iterations, cold start {}",
        sol.iterations,
        first.iterations
    );
    assert!((sol.objective - HS071_OPTIMUM).abs() < 1e-6);
}
