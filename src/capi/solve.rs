//! Solving, and the robots of the scenario (available from creation on).

use std::ffi::c_char;

use super::last_error::guard;
use super::{copy_string, out_arg, problem_mut, problem_ref, ToppathCode, ToppathProblem};

/// Solves every robot in priority order (free space, or Algorithm I against its obstacles)
/// and certifies each motion on the fine grid. Blocks until done; solves of all handles of the
/// process take turns.
///
/// Returns `TOPPATH_CODE_OK` when every robot got a status, certified or not (read it with
/// `toppath_status`); `TOPPATH_CODE_INFEASIBLE` when a robot's problem has no solution, found
/// before solving; `TOPPATH_CODE_SOLVER_FAILED` when a solver cannot run;
/// `TOPPATH_CODE_NULL_POINTER`. After a failure `toppath_status` gives the class of the
/// failure and there are no results.
///
/// # Safety
/// `problem` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn toppath_solve(problem: *mut ToppathProblem) -> ToppathCode {
    guard("toppath_solve", || problem_mut(problem)?.solve())
}

/// Writes the number of robots of the scenario to `*count`.
///
/// # Safety
/// `problem` is NULL or a live handle; `count` is NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn toppath_robot_count(
    problem: *const ToppathProblem,
    count: *mut usize,
) -> ToppathCode {
    guard("toppath_robot_count", || {
        let p = problem_ref(problem)?;
        *out_arg(count, "count")? = p.robot_count();
        Ok(())
    })
}

/// Writes the number of joints (degrees of freedom) of robot `robot` to `*dof`: the row
/// length of the joint arrays of `toppath_sample`.
///
/// Returns `TOPPATH_CODE_OK`, `TOPPATH_CODE_INDEX_OUT_OF_RANGE`, `TOPPATH_CODE_NULL_POINTER`.
///
/// # Safety
/// `problem` is NULL or a live handle; `dof` is NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn toppath_robot_dof(
    problem: *const ToppathProblem,
    robot: usize,
    dof: *mut usize,
) -> ToppathCode {
    guard("toppath_robot_dof", || {
        let p = problem_ref(problem)?;
        let out = out_arg(dof, "dof")?;
        *out = p.robot_dof(robot)?;
        Ok(())
    })
}

/// Copies the name of robot `robot` (UTF-8) into `buffer` (see "Strings and buffers" in the
/// module documentation: `*length` gets the length without the NUL; NULL and 0 only ask for
/// it).
///
/// Returns `TOPPATH_CODE_OK`, `TOPPATH_CODE_BUFFER_TOO_SMALL` (then `*length` is set and the
/// buffer holds an empty string), `TOPPATH_CODE_INDEX_OUT_OF_RANGE`,
/// `TOPPATH_CODE_NULL_POINTER`.
///
/// # Safety
/// `problem` is NULL or a live handle; `buffer` is NULL or valid for writes of `buffer_len`
/// bytes; `length` is NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn toppath_robot_name(
    problem: *const ToppathProblem,
    robot: usize,
    buffer: *mut c_char,
    buffer_len: usize,
    length: *mut usize,
) -> ToppathCode {
    guard("toppath_robot_name", || {
        let p = problem_ref(problem)?;
        copy_string(p.robot_name(robot)?, buffer, buffer_len, length)
    })
}
