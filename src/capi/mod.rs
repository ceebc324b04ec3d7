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
//! # Online re-planning
//! After a successful solve, a controller re-plans a robot every cycle ([`crate::replan`]):
//!
//! 1. `toppath_set_obstacle_estimate`: an obstacle's predicted constant-velocity motion (a
//!    position at a time and a velocity) and the margin its pairs keep on top of `eps`;
//! 2. `toppath_replan` from the state the robot will have when the new plan takes over
//!    (time, `s`, `sdot`), under a wall-time budget: a status `ToppathReplanStatus`
//!    (`REPLANNED`: a certified motion to the end; `STOPPING`: the certified braking to rest;
//!    `UNSAFE`: no motion, with `toppath_replan_unsafe_report`); the robot's current plan
//!    in the handle is the warm start and is replaced by a certified new plan;
//! 3. the current plan: `toppath_plan_sample` at a time (path and joint state),
//!    `toppath_plan_end_time`, `toppath_plan_certified_until`, `toppath_plan_worst_margin`;
//!    the latest re-plan: `toppath_replan_iterations`, `toppath_replan_seconds`,
//!    `toppath_replan_message`.
//!
//! Times are on the scenario's clock (`t = 0` at the start of the solved motion, the clock
//! of the obstacles' motions). The re-plans start from the robot's scene of the solve, so
//! `toppath_solve` comes first; it and the option setters discard the plans (the estimates
//! stay). A robot that avoids another robot's solved motion cannot be re-planned.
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

mod codes;
mod last_error;
mod online;
mod problem;

// The groups of exported functions, declared in the header's order (cbindgen keeps the order
// of the modules; rustfmt would sort adjacent declarations, so each stands alone).
mod handle;

mod options;

mod solve;

mod results;

mod replan;

mod errors;

use std::ffi::{c_char, CStr};

pub use codes::{ToppathCode, ToppathReplanStatus, ToppathSolver, ToppathStatus};
pub use errors::*;
pub use handle::*;
use last_error::CapiError;
pub use options::*;
use problem::Problem;
pub use replan::*;
pub use results::*;
pub use solve::*;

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
