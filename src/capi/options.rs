//! The option setters. Each is validated at once by the scenario's setter (the check the
//! file's value gets); on failure (TOPPATH_CODE_INVALID_ARGUMENT) the handle keeps its
//! settings and results.

use std::ffi::c_int;

use super::last_error::guard;
use super::problem::ScenarioOption;
use super::{problem_mut, ToppathCode, ToppathProblem, ToppathSolver};

/// Sets a scenario option (the shared body of the setters).
///
/// # Safety
/// As [`problem_mut`].
unsafe fn set_option(
    function: &str,
    problem: *mut ToppathProblem,
    option: ScenarioOption,
) -> ToppathCode {
    guard(function, || problem_mut(problem)?.set_option(option))
}

/// Sets the number of path intervals `N` (the file's `problem.intervals`; 2 to 100000) of
/// every solve. Discards earlier results.
///
/// Returns `TOPPATH_CODE_OK`, `TOPPATH_CODE_INVALID_ARGUMENT` (out of range),
/// `TOPPATH_CODE_NULL_POINTER`.
///
/// # Safety
/// `problem` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn toppath_set_intervals(
    problem: *mut ToppathProblem,
    intervals: usize,
) -> ToppathCode {
    set_option(
        "toppath_set_intervals",
        problem,
        ScenarioOption::Intervals(intervals),
    )
}

/// Sets the default minimal distance `eps` (m, >= 0) of every body–obstacle pair (the file's
/// `problem.eps`; pairs listed in `problem.pairs` keep their own). Discards earlier results.
///
/// Returns as `toppath_set_intervals`.
///
/// # Safety
/// `problem` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn toppath_set_eps(problem: *mut ToppathProblem, eps: f64) -> ToppathCode {
    set_option("toppath_set_eps", problem, ScenarioOption::Eps(eps))
}

/// Sets the weight `gamma_t` (>= 0) of the cumulative time in the collision objective (the
/// file's `problem.gamma_t`). Discards earlier results.
///
/// Returns as `toppath_set_intervals`.
///
/// # Safety
/// `problem` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn toppath_set_gamma_t(
    problem: *mut ToppathProblem,
    gamma_t: f64,
) -> ToppathCode {
    set_option(
        "toppath_set_gamma_t",
        problem,
        ScenarioOption::GammaT(gamma_t),
    )
}

/// Sets the weight `gamma_e` (>= 0) of the energy in the collision objective (the file's
/// `problem.gamma_e`). Discards earlier results.
///
/// Returns as `toppath_set_intervals`.
///
/// # Safety
/// `problem` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn toppath_set_gamma_e(
    problem: *mut ToppathProblem,
    gamma_e: f64,
) -> ToppathCode {
    set_option(
        "toppath_set_gamma_e",
        problem,
        ScenarioOption::GammaE(gamma_e),
    )
}

/// Sets Ipopt's iteration limit `max_iter` (1 to 1000000) of every solve (the file's
/// `solver.max_iterations`). Discards earlier results.
///
/// Returns as `toppath_set_intervals`.
///
/// # Safety
/// `problem` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn toppath_set_max_iterations(
    problem: *mut ToppathProblem,
    max_iterations: usize,
) -> ToppathCode {
    set_option(
        "toppath_set_max_iterations",
        problem,
        ScenarioOption::MaxIterations(max_iterations),
    )
}

/// Sets Ipopt's `print_level` (0 silent to 12; Ipopt's log goes to standard output) of every
/// solve. Discards earlier results.
///
/// Returns as `toppath_set_intervals`.
///
/// # Safety
/// `problem` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn toppath_set_print_level(
    problem: *mut ToppathProblem,
    print_level: c_int,
) -> ToppathCode {
    let option = ScenarioOption::PrintLevel(i64::from(print_level));
    set_option("toppath_set_print_level", problem, option)
}

/// Sets the solver of the collision problems (the file's `solver.backend`):
/// `TOPPATH_SOLVER_IPOPT`, `TOPPATH_SOLVER_NATIVE` (toppath's interior-point method) or
/// `TOPPATH_SOLVER_NATIVE_THEN_IPOPT` (Ipopt where the native method fails; the default), keeping
/// the iteration and time limits. The free-space problems of robots without pairs follow it
/// (Ipopt; the native reachability analysis; the reachability analysis where it proves its
/// profile optimal, else Ipopt). Discards earlier results.
///
/// Returns `TOPPATH_CODE_OK`, `TOPPATH_CODE_INVALID_ARGUMENT` (another value),
/// `TOPPATH_CODE_NULL_POINTER`.
///
/// # Safety
/// `problem` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn toppath_set_solver(
    problem: *mut ToppathProblem,
    solver: i32,
) -> ToppathCode {
    guard("toppath_set_solver", || {
        let backend = match solver {
            s if s == ToppathSolver::Ipopt as i32 => ToppathSolver::Ipopt,
            s if s == ToppathSolver::Native as i32 => ToppathSolver::Native,
            s if s == ToppathSolver::NativeThenIpopt as i32 => ToppathSolver::NativeThenIpopt,
            other => {
                return Err(super::last_error::CapiError::new(
                    ToppathCode::InvalidArgument,
                    format!(
                        "solver {other}: give TOPPATH_SOLVER_IPOPT (0), TOPPATH_SOLVER_NATIVE (1) \
                         or TOPPATH_SOLVER_NATIVE_THEN_IPOPT (2)"
                    ),
                ))
            }
        };
        problem_mut(problem)?.set_option(ScenarioOption::Solver(backend))
    })
}
