//! Solves from several threads at once: the process-wide lock serialises them (MUMPS is not
//! thread-safe) and every result must be right.

use std::sync::Arc;
use std::thread;

use toppath::nlp::test_problems::{
    double_integrator, double_integrator_optimum, hs040, hs071, HS071_OPTIMUM,
};
use toppath::nlp::{NlpSolver, SolveStatus};
use toppath::solvers::ipopt::{IpoptOptions, IpoptSolver};

#[test]
fn concurrent_solves_are_serialised_and_all_correct() {
    // One NLP shared by all threads (Nlp is Sync), others built per thread.
    let shared = Arc::new(hs071());
    let handles: Vec<_> = (0..6)
        .map(|t| {
            let shared = Arc::clone(&shared);
            thread::spawn(move || {
                let solver = IpoptSolver::new(IpoptOptions::default()).unwrap();
                let mut results = Vec::new();
                for round in 0..4 {
                    let sol = solver.solve(&shared).unwrap();
                    assert_eq!(sol.status, SolveStatus::Optimal, "thread {t} round {round}");
                    results.push((sol.objective - HS071_OPTIMUM).abs());
                    let sol = solver.solve(&hs040()).unwrap();
                    assert_eq!(sol.status, SolveStatus::Optimal);
                    results.push((sol.objective + 0.25).abs());
                    let intervals = 100 + 10 * t;
                    let sol = solver.solve(&double_integrator(intervals)).unwrap();
                    let reference = double_integrator_optimum(intervals);
                    results.push(((sol.objective - reference) / reference).abs());
                }
                results
            })
        })
        .collect();
    for h in handles {
        let errors = h.join().expect("a solving thread panicked");
        assert_eq!(errors.len(), 12);
        for e in errors {
            assert!(e < 1e-6, "error {e}");
        }
    }
}
