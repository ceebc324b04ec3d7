//! The C API: scenario files solved from C and C++ (`include/toppath.h`, generated from this
//! module by cbindgen).
//!
//! # Model
//! A `ToppathProblem` is an opaque handle to one validated scenario (see
//! [`crate::scenario`]), the options set on it and the result of its last solve:
//!
//! 1. create it from a file (`toppath_problem_from_file`) or a string
//!    (`toppath_problem_from_string`, with the folder that relative URDF paths start from);
//! 2. optionally set options (`toppath_set_intervals`, `toppath_set_eps`,
//!    `toppath_set_gamma_t`, `toppath_set_gamma_e`, `toppath_set_max_iterations`,
//!    `toppath_set_print_level`): each overrides the file's value and is validated at once;
//!    setting any option discards the results of an earlier solve;
//! 3. `toppath_solve`;
//! 4. read the status (`toppath_status`, `toppath_robot_status`), per robot `T`
//!    (`toppath_robot_duration`), the minimum clearance, the iterations, the trajectory sampled
//!    at a rate (`toppath_sample_count`, `toppath_sample`) and the whole result as JSON
//!    (`toppath_result_json`);
//! 5. `toppath_problem_destroy`.
//!
//! Robots are addressed by index, in file order, `0 <= robot < toppath_robot_count`.
//!
//! # Return codes and errors
//! Every function that can fail returns a `ToppathCode` (`int32_t`): `TOPPATH_CODE_OK` (0) or
//! a failure code, and writes its outputs only on success (documented exceptions:
//! `toppath_robot_duration` and the string copies). A solve that ends without certification
//! is *not* a failure: `toppath_solve` returns `TOPPATH_CODE_OK` and the status says how it
//! ended. NULL pointers, strings that are not UTF-8, buffers that are too small, sizes that do
//! not match, robot indices out of range, results read before a successful solve and invalid
//! option values each have their own code.
//!
//! A failing call also records a message for the calling thread (`"function: reason"`): the
//! last error is **thread-local**, read with `toppath_last_error_message` (an
//! `snprintf`-style, length-taking copy) and `toppath_last_error_code`; successful calls leave
//! it unchanged, and `toppath_clear_last_error` forgets it.
//!
//! No panic crosses the boundary: every body runs under `catch_unwind`, and a panic becomes
//! `TOPPATH_CODE_INTERNAL` with the panic's message.
//!
//! # Threads
//! A handle may be moved to another thread, and different handles may be used from different
//! threads at the same time, but **one handle must not be used from two threads at once**
//! (no call on it may overlap another call on it). Solves are serialised process-wide by the
//! Ipopt backend (Ipopt's MUMPS solver keeps global state): two handles solving at once take
//! turns. The last error is per thread: read it on the thread whose call failed.
//!
//! # Strings and buffers
//! Strings passed in are NUL-terminated UTF-8. Strings handed out (`toppath_robot_name`,
//! `toppath_result_json`) are copied into the caller's buffer `buffer` of `buffer_len` bytes
//! with a NUL; `*length` receives the string's length in bytes without the NUL. A call with
//! `buffer = NULL` and `buffer_len = 0` only asks for the length. Trajectory arrays are
//! row-major: sample `i`, joint `j` at `[i * joints + j]`.
//!
//! Size: over 800 lines because every exported function carries its C documentation (the
//! header is generated from it); the bodies are thin wrappers over `problem.rs`. Splitting
//! by group (create, options, results, errors) is a candidate issue.

mod codes;
mod last_error;
mod problem;

use std::ffi::{c_char, c_int, CStr};
use std::path::Path;

pub use codes::{ToppathCode, ToppathStatus};
use last_error::{guard, CapiError};
use problem::{Problem, ScenarioOption};

/// An opaque handle: a validated scenario, its options and the result of its last solve.
/// Create it with `toppath_problem_from_file` or `toppath_problem_from_string`, free it with
/// `toppath_problem_destroy`.
pub struct ToppathProblem {
    inner: Problem,
}

// ------------------------------------------------------------------------------------------
// Argument checks at the boundary (the only place raw pointers are read).

/// The string at `ptr`, which must be NUL-terminated UTF-8.
///
/// # Safety
/// `ptr` is NULL or points to a NUL-terminated string valid for the call.
unsafe fn str_arg<'a>(ptr: *const c_char, argument: &str) -> Result<&'a str, CapiError> {
    if ptr.is_null() {
        return Err(CapiError::null(argument));
    }
    CStr::from_ptr(ptr).to_str().map_err(|e| {
        CapiError::new(
            ToppathCode::InvalidUtf8,
            format!("`{argument}` is not valid UTF-8 ({e})"),
        )
    })
}

/// The problem behind `handle`.
///
/// # Safety
/// `handle` is NULL or a live handle not used by another thread during the call.
unsafe fn problem_ref<'a>(handle: *const ToppathProblem) -> Result<&'a Problem, CapiError> {
    handle
        .as_ref()
        .map(|h| &h.inner)
        .ok_or_else(|| CapiError::null("problem"))
}

/// The problem behind `handle`, mutably.
///
/// # Safety
/// As [`problem_ref`].
unsafe fn problem_mut<'a>(handle: *mut ToppathProblem) -> Result<&'a mut Problem, CapiError> {
    handle
        .as_mut()
        .map(|h| &mut h.inner)
        .ok_or_else(|| CapiError::null("problem"))
}

/// The output `ptr`.
///
/// # Safety
/// `ptr` is NULL or valid for writes of a `T`.
unsafe fn out_arg<'a, T>(ptr: *mut T, argument: &str) -> Result<&'a mut T, CapiError> {
    ptr.as_mut().ok_or_else(|| CapiError::null(argument))
}

/// Copies `text` with a NUL into `buffer` (`buffer_len` bytes) and its length into `length`;
/// `buffer = NULL`, `buffer_len = 0` only writes the length.
///
/// # Safety
/// `buffer` is NULL or valid for writes of `buffer_len` bytes; `length` is NULL or valid.
unsafe fn copy_string(
    text: &str,
    buffer: *mut c_char,
    buffer_len: usize,
    length: *mut usize,
) -> Result<(), CapiError> {
    let length = out_arg(length, "length")?;
    if buffer.is_null() && buffer_len > 0 {
        return Err(CapiError::null("buffer"));
    }
    *length = text.len();
    if buffer.is_null() {
        return Ok(());
    }
    if buffer_len < text.len() + 1 {
        if buffer_len > 0 {
            *buffer = 0;
        }
        return Err(CapiError::new(
            ToppathCode::BufferTooSmall,
            format!(
                "the buffer of {buffer_len} bytes is too small: {} bytes are needed (the text \
                 and its NUL)",
                text.len() + 1
            ),
        ));
    }
    std::ptr::copy_nonoverlapping(text.as_ptr(), buffer.cast::<u8>(), text.len());
    *buffer.add(text.len()) = 0;
    Ok(())
}

/// Moves `problem` into a new handle written to `out_problem`.
fn hand_out(problem: Problem, out_problem: &mut *mut ToppathProblem) {
    *out_problem = Box::into_raw(Box::new(ToppathProblem { inner: problem }));
}

// ------------------------------------------------------------------------------------------
// Creation and destruction.

/// Reads and validates the scenario file `path` (UTF-8; relative paths inside the file, such
/// as URDF files, are relative to the file's folder) and writes a new handle to
/// `*out_problem`.
///
/// Returns `TOPPATH_CODE_OK`; `TOPPATH_CODE_INVALID_INPUT` when the file cannot be read or is
/// not a valid scenario (the message gives file:line:column, the field and the reason);
/// `TOPPATH_CODE_NULL_POINTER`, `TOPPATH_CODE_INVALID_UTF8`. On failure `*out_problem` is set
/// to NULL (when `out_problem` is not NULL).
///
/// # Safety
/// `path` is NULL or a NUL-terminated string; `out_problem` is NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn toppath_problem_from_file(
    path: *const c_char,
    out_problem: *mut *mut ToppathProblem,
) -> ToppathCode {
    guard("toppath_problem_from_file", || {
        let out = out_arg(out_problem, "out_problem")?;
        *out = std::ptr::null_mut();
        let path = str_arg(path, "path")?;
        hand_out(Problem::from_file(Path::new(path))?, out);
        Ok(())
    })
}

/// Validates the scenario `text` and writes a new handle to `*out_problem`.
///
/// `base_dir`: the folder that relative paths in the text (URDF files) start from; NULL means
/// the current directory. `file_label`: the file name that error messages and reports use, and
/// whose stem is the scenario's default name; NULL means `"<string>"`.
///
/// Returns as `toppath_problem_from_file`.
///
/// # Safety
/// `text`, `base_dir` and `file_label` are NULL or NUL-terminated strings; `out_problem` is
/// NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn toppath_problem_from_string(
    text: *const c_char,
    base_dir: *const c_char,
    file_label: *const c_char,
    out_problem: *mut *mut ToppathProblem,
) -> ToppathCode {
    guard("toppath_problem_from_string", || {
        let out = out_arg(out_problem, "out_problem")?;
        *out = std::ptr::null_mut();
        let text = str_arg(text, "text")?;
        let base_dir = if base_dir.is_null() {
            "."
        } else {
            str_arg(base_dir, "base_dir")?
        };
        let label = if file_label.is_null() {
            "<string>"
        } else {
            str_arg(file_label, "file_label")?
        };
        let problem = Problem::from_text(text, Path::new(base_dir), label)?;
        hand_out(problem, out);
        Ok(())
    })
}

/// Frees `problem` and everything it holds. NULL is allowed (nothing happens).
///
/// # Safety
/// `problem` is NULL or a handle from `toppath_problem_from_*` that was not destroyed yet; it
/// must not be used afterwards.
#[no_mangle]
pub unsafe extern "C" fn toppath_problem_destroy(problem: *mut ToppathProblem) {
    if problem.is_null() {
        return;
    }
    let _ = guard("toppath_problem_destroy", || {
        drop(Box::from_raw(problem));
        Ok(())
    });
}

// ------------------------------------------------------------------------------------------
// Options. Each is validated at once by the scenario's setter (the check the file's value
// gets); on failure (TOPPATH_CODE_INVALID_ARGUMENT) the handle keeps its settings and results.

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

// ------------------------------------------------------------------------------------------
// Solve.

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

// ------------------------------------------------------------------------------------------
// The scenario (available from creation on).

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

// ------------------------------------------------------------------------------------------
// Results (after a successful toppath_solve; otherwise TOPPATH_CODE_NOT_SOLVED).

/// Writes how the scenario's solve ended to `*status` (see `ToppathStatus`: the most severe
/// robot status, or the class of the error `toppath_solve` returned).
///
/// Returns `TOPPATH_CODE_OK`, `TOPPATH_CODE_NOT_SOLVED` (no `toppath_solve` since creation or
/// the last option change), `TOPPATH_CODE_NULL_POINTER`.
///
/// # Safety
/// `problem` is NULL or a live handle; `status` is NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn toppath_status(
    problem: *const ToppathProblem,
    status: *mut ToppathStatus,
) -> ToppathCode {
    guard("toppath_status", || {
        let p = problem_ref(problem)?;
        let out = out_arg(status, "status")?;
        *out = p.status()?;
        Ok(())
    })
}

/// Writes how the solve of robot `robot` ended to `*status`.
///
/// Returns `TOPPATH_CODE_OK`, `TOPPATH_CODE_NOT_SOLVED`, `TOPPATH_CODE_INDEX_OUT_OF_RANGE`,
/// `TOPPATH_CODE_NULL_POINTER`.
///
/// # Safety
/// `problem` is NULL or a live handle; `status` is NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn toppath_robot_status(
    problem: *const ToppathProblem,
    robot: usize,
    status: *mut ToppathStatus,
) -> ToppathCode {
    guard("toppath_robot_status", || {
        let p = problem_ref(problem)?;
        let out = out_arg(status, "status")?;
        *out = problem::status_of(p.robot_result(robot)?);
        Ok(())
    })
}

/// Writes the motion time `T` (s) of robot `robot` to `*duration`.
///
/// Returns `TOPPATH_CODE_OK`; `TOPPATH_CODE_NO_MOTION` when the robot has no motion (cannot be
/// avoided, skipped), and then `*duration` is NaN; `TOPPATH_CODE_NOT_SOLVED`,
/// `TOPPATH_CODE_INDEX_OUT_OF_RANGE`, `TOPPATH_CODE_NULL_POINTER`.
///
/// # Safety
/// `problem` is NULL or a live handle; `duration` is NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn toppath_robot_duration(
    problem: *const ToppathProblem,
    robot: usize,
    duration: *mut f64,
) -> ToppathCode {
    guard("toppath_robot_duration", || {
        let p = problem_ref(problem)?;
        let out = out_arg(duration, "duration")?;
        let r = p.robot_result(robot)?;
        *out = f64::NAN;
        p.motion(robot)?;
        *out = r.duration;
        Ok(())
    })
}

/// Writes the Ipopt iterations of robot `robot`'s final motion (all collision rounds, or the
/// free-space solve) to `*iterations`.
///
/// Returns `TOPPATH_CODE_OK`, `TOPPATH_CODE_NOT_SOLVED`, `TOPPATH_CODE_INDEX_OUT_OF_RANGE`,
/// `TOPPATH_CODE_NULL_POINTER`.
///
/// # Safety
/// `problem` is NULL or a live handle; `iterations` is NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn toppath_robot_iterations(
    problem: *const ToppathProblem,
    robot: usize,
    iterations: *mut usize,
) -> ToppathCode {
    guard("toppath_robot_iterations", || {
        let p = problem_ref(problem)?;
        let out = out_arg(iterations, "iterations")?;
        *out = p.robot_result(robot)?.iterations;
        Ok(())
    })
}

/// Writes the smallest clearance (m) over all body–obstacle pairs of robot `robot`, on the
/// fine certification grid, to `*clearance`; `+INFINITY` when the robot has no pairs (a
/// free-space problem).
///
/// Returns `TOPPATH_CODE_OK`, `TOPPATH_CODE_NO_MOTION`, `TOPPATH_CODE_NOT_SOLVED`,
/// `TOPPATH_CODE_INDEX_OUT_OF_RANGE`, `TOPPATH_CODE_NULL_POINTER`.
///
/// # Safety
/// `problem` is NULL or a live handle; `clearance` is NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn toppath_robot_min_clearance(
    problem: *const ToppathProblem,
    robot: usize,
    clearance: *mut f64,
) -> ToppathCode {
    guard("toppath_robot_min_clearance", || {
        let p = problem_ref(problem)?;
        let out = out_arg(clearance, "clearance")?;
        *out = p.motion(robot)?.min_clearance();
        Ok(())
    })
}

/// Writes the number of samples of robot `robot`'s motion at `rate_hz` to `*count`: the times
/// `0, 1/rate_hz, 2/rate_hz, ...` up to `T`, and `T` itself (at most 10^7 samples).
///
/// Returns `TOPPATH_CODE_OK`, `TOPPATH_CODE_INVALID_ARGUMENT` (rate not positive and finite, or
/// too many samples), `TOPPATH_CODE_NO_MOTION`, `TOPPATH_CODE_NOT_SOLVED`,
/// `TOPPATH_CODE_INDEX_OUT_OF_RANGE`, `TOPPATH_CODE_NULL_POINTER`.
///
/// # Safety
/// `problem` is NULL or a live handle; `count` is NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn toppath_sample_count(
    problem: *const ToppathProblem,
    robot: usize,
    rate_hz: f64,
    count: *mut usize,
) -> ToppathCode {
    guard("toppath_sample_count", || {
        let p = problem_ref(problem)?;
        let out = out_arg(count, "count")?;
        *out = p.sample_count(robot, rate_hz)?;
        Ok(())
    })
}

/// Samples robot `robot`'s certified motion at `rate_hz` (the times of `toppath_sample_count`)
/// into the caller's arrays.
///
/// `samples`: the number of rows every array has room for, at least `toppath_sample_count`
/// (rows past the count are left untouched). `joints`: the row length of the joint arrays,
/// which must equal `toppath_robot_dof`. `t` (s), `s` (path parameter, 0 to 1) and `sdot`
/// (1/s) hold `samples` values; `q` (rad or m), `qdot` (rad/s or m/s), `qddot` (rad/s² or
/// m/s²) and `tau` (N m or N, from inverse dynamics) hold `samples * joints` values,
/// row-major: sample `i`, joint `j` at `[i * joints + j]`. Any array may be NULL to skip it.
///
/// Returns `TOPPATH_CODE_OK`; `TOPPATH_CODE_NOT_CERTIFIED` (the motion is not certified:
/// status `TOPPATH_STATUS_NOT_CERTIFIED` or `TOPPATH_STATUS_SOLVER_FAILED`; it may violate a
/// limit or a clearance and is not handed out, nothing is written; see
/// `toppath_sample_uncertified`); `TOPPATH_CODE_BUFFER_TOO_SMALL` (`samples` below the count;
/// nothing written); `TOPPATH_CODE_SIZE_MISMATCH` (`joints` is not the robot's dof, or
/// `samples * joints` overflows); `TOPPATH_CODE_EVALUATION` (the path cannot be evaluated at
/// a sample; the arrays are then partly written); and as `toppath_sample_count`.
///
/// # Safety
/// `problem` is NULL or a live handle; every array that is not NULL is valid for writes of
/// the number of `double`s given above and does not overlap another.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn toppath_sample(
    problem: *const ToppathProblem,
    robot: usize,
    rate_hz: f64,
    samples: usize,
    joints: usize,
    t: *mut f64,
    s: *mut f64,
    sdot: *mut f64,
    q: *mut f64,
    qdot: *mut f64,
    qddot: *mut f64,
    tau: *mut f64,
) -> ToppathCode {
    guard("toppath_sample", || {
        let request = SampleRequest {
            robot,
            rate_hz,
            allow_uncertified: false,
            samples,
            joints,
        };
        // SAFETY: forwarded with the caller's guarantees.
        unsafe { sample_into(problem, &request, [t, s, sdot], [q, qdot, qddot, tau]) }
    })
}

/// `toppath_sample` for any motion, certified or not: the caller opts in to a motion that may
/// violate a limit or a clearance (status `TOPPATH_STATUS_NOT_CERTIFIED` or
/// `TOPPATH_STATUS_SOLVER_FAILED`), to plot or diagnose it; never send it to a robot without a
/// check of your own. Same arguments and codes as `toppath_sample`, except that it never
/// returns `TOPPATH_CODE_NOT_CERTIFIED`.
///
/// # Safety
/// As `toppath_sample`.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn toppath_sample_uncertified(
    problem: *const ToppathProblem,
    robot: usize,
    rate_hz: f64,
    samples: usize,
    joints: usize,
    t: *mut f64,
    s: *mut f64,
    sdot: *mut f64,
    q: *mut f64,
    qdot: *mut f64,
    qddot: *mut f64,
    tau: *mut f64,
) -> ToppathCode {
    guard("toppath_sample_uncertified", || {
        let request = SampleRequest {
            robot,
            rate_hz,
            allow_uncertified: true,
            samples,
            joints,
        };
        // SAFETY: forwarded with the caller's guarantees.
        unsafe { sample_into(problem, &request, [t, s, sdot], [q, qdot, qddot, tau]) }
    })
}

/// The scalar arguments of `toppath_sample` and `toppath_sample_uncertified`.
struct SampleRequest {
    robot: usize,
    rate_hz: f64,
    allow_uncertified: bool,
    samples: usize,
    joints: usize,
}

/// The body of `toppath_sample` and `toppath_sample_uncertified`: `path_arrays` are `t`, `s`,
/// `sdot`; `joint_arrays` are `q`, `qdot`, `qddot`, `tau`.
///
/// # Safety
/// As `toppath_sample`.
unsafe fn sample_into(
    problem: *const ToppathProblem,
    request: &SampleRequest,
    path_arrays: [*mut f64; 3],
    joint_arrays: [*mut f64; 4],
) -> Result<(), CapiError> {
    let &SampleRequest {
        robot,
        rate_hz,
        allow_uncertified,
        samples,
        joints,
    } = request;
    // SAFETY: the caller guarantees `problem` is NULL or a live handle.
    let p = unsafe { problem_ref(problem) }?;
    p.sampleable_motion(robot, allow_uncertified)?;
    let count = p.sample_count(robot, rate_hz)?;
    let dof = p.robot_dof(robot)?;
    if joints != dof {
        return Err(CapiError::new(
            ToppathCode::SizeMismatch,
            format!("joints = {joints}, but robot {robot} has {dof} joints"),
        ));
    }
    let joint_len = samples.checked_mul(joints).ok_or_else(|| {
        CapiError::new(
            ToppathCode::SizeMismatch,
            format!("samples * joints = {samples} * {joints} overflows size_t"),
        )
    })?;
    if samples < count {
        return Err(CapiError::new(
            ToppathCode::BufferTooSmall,
            format!(
                "samples = {samples} rows are too few: the motion has {count} samples at \
                 {rate_hz} Hz (see toppath_sample_count)"
            ),
        ));
    }
    // SAFETY: the caller guarantees each non-NULL array holds the documented length.
    let slice = |ptr: *mut f64, len: usize| {
        (!ptr.is_null()).then(|| unsafe { std::slice::from_raw_parts_mut(ptr, len) })
    };
    let mut path_arrays = path_arrays.map(|a| slice(a, samples));
    let mut joint_arrays = joint_arrays.map(|a| slice(a, joint_len));
    p.for_each_sample(robot, rate_hz, allow_uncertified, |i, state| {
        let values = [state.path.t, state.path.s, state.path.sdot];
        for (array, value) in path_arrays.iter_mut().zip(values) {
            if let Some(a) = array {
                a[i] = value;
            }
        }
        let rows = [&state.q, &state.qdot, &state.qddot, &state.tau];
        for (array, row) in joint_arrays.iter_mut().zip(rows) {
            if let Some(a) = array {
                a[i * joints..(i + 1) * joints].copy_from_slice(row.as_slice());
            }
        }
    })
}

/// Copies the whole result as JSON (UTF-8; the content of `toppath solve`'s `result.json`:
/// per robot status, T, energy, iterations, timings, clearances per pair, the limit check,
/// solver rounds, grid values) into `buffer`, as `toppath_robot_name` does.
///
/// Returns `TOPPATH_CODE_OK`, `TOPPATH_CODE_BUFFER_TOO_SMALL`, `TOPPATH_CODE_NOT_SOLVED`,
/// `TOPPATH_CODE_NULL_POINTER`.
///
/// # Safety
/// `problem` is NULL or a live handle; `buffer` is NULL or valid for writes of `buffer_len`
/// bytes; `length` is NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn toppath_result_json(
    problem: *const ToppathProblem,
    buffer: *mut c_char,
    buffer_len: usize,
    length: *mut usize,
) -> ToppathCode {
    guard("toppath_result_json", || {
        let p = problem_ref(problem)?;
        let json = p.result()?.to_json().to_string();
        copy_string(&json, buffer, buffer_len, length)
    })
}

// ------------------------------------------------------------------------------------------
// Errors and names.

/// Copies this thread's last error message (UTF-8, `"function: reason"`; empty when no call
/// failed on this thread since the last `toppath_clear_last_error`) into `buffer` like
/// `snprintf`: at most `buffer_len - 1` bytes, cut at a character boundary, then a NUL.
/// Returns the message's full length in bytes without the NUL, so a result `>= buffer_len`
/// means the copy was cut. `buffer` may be NULL when `buffer_len` is 0. Never fails and never
/// changes the last error.
///
/// # Safety
/// `buffer` is NULL or valid for writes of `buffer_len` bytes.
#[no_mangle]
pub unsafe extern "C" fn toppath_last_error_message(
    buffer: *mut c_char,
    buffer_len: usize,
) -> usize {
    let copy = || {
        last_error::with_last_error_message(|message| {
            if !buffer.is_null() && buffer_len > 0 {
                let mut n = message.len().min(buffer_len - 1);
                while !message.is_char_boundary(n) {
                    n -= 1;
                }
                // SAFETY: `buffer` holds `buffer_len > n` bytes.
                unsafe {
                    std::ptr::copy_nonoverlapping(message.as_ptr(), buffer.cast::<u8>(), n);
                    *buffer.add(n) = 0;
                }
            }
            message.len()
        })
    };
    std::panic::catch_unwind(copy).unwrap_or(0)
}

/// The code of this thread's last failure, `TOPPATH_CODE_OK` when there is none.
#[no_mangle]
pub extern "C" fn toppath_last_error_code() -> ToppathCode {
    std::panic::catch_unwind(last_error::last_error_code).unwrap_or(ToppathCode::Internal)
}

/// Forgets this thread's last error.
#[no_mangle]
pub extern "C" fn toppath_clear_last_error() {
    let _ = std::panic::catch_unwind(last_error::clear_last_error);
}

/// The C name of code `code` (e.g. `"TOPPATH_CODE_NULL_POINTER"`), `"unknown"` for a value
/// that is not a code. The string is static.
#[no_mangle]
pub extern "C" fn toppath_code_name(code: i32) -> *const c_char {
    let name = || ToppathCode::from_i32(code).map_or(c"unknown", ToppathCode::name);
    std::panic::catch_unwind(name)
        .unwrap_or(c"unknown")
        .as_ptr()
}

/// The C name of status `status` (e.g. `"TOPPATH_STATUS_CERTIFIED"`), `"unknown"` for a value
/// that is not a status. The string is static.
#[no_mangle]
pub extern "C" fn toppath_status_name(status: i32) -> *const c_char {
    let name = || ToppathStatus::from_i32(status).map_or(c"unknown", ToppathStatus::name);
    std::panic::catch_unwind(name)
        .unwrap_or(c"unknown")
        .as_ptr()
}

/// The version of the library, e.g. `"0.1.0"`. The string is static.
#[no_mangle]
pub extern "C" fn toppath_version() -> *const c_char {
    // A constant: checked at compile time, nothing here runs code that could panic.
    const VERSION: &CStr =
        match CStr::from_bytes_with_nul(concat!(env!("CARGO_PKG_VERSION"), "\0").as_bytes()) {
            Ok(v) => v,
            Err(_) => panic!("the package version has no NUL"),
        };
    VERSION.as_ptr()
}
