//! A stray `ipopt.opt` in the working directory must not change a run. This is its own test
//! binary because it changes the process's working directory.

use toppath::nlp::test_problems::{hs071, HS071_OPTIMUM};
use toppath::nlp::{NlpSolver, SolveStatus};
use toppath::solvers::ipopt::{IpoptOptions, IpoptSolver};

#[test]
fn stray_ipopt_opt_is_ignored() {
    let dir = std::env::temp_dir().join(format!("toppath-optfile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // Were this file read, the solve would stop after one iteration.
    std::fs::write(dir.join("ipopt.opt"), "max_iter 1\nprint_level 12\n").unwrap();
    std::env::set_current_dir(&dir).unwrap();
    let sol = IpoptSolver::new(IpoptOptions::default())
        .unwrap()
        .solve(&hs071())
        .unwrap();
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(sol.status, SolveStatus::Optimal);
    assert!(sol.iterations > 1);
    assert!((sol.objective - HS071_OPTIMUM).abs() < 1e-6);
}
