//! Results, after a successful `toppath_solve` (otherwise TOPPATH_CODE_NOT_SOLVED): status,
//! `T`, iterations, clearance, the sampled trajectory and the whole result as JSON.

use std::ffi::c_char;

use super::last_error::{guard, CapiError};
use super::problem;
use super::{copy_string, out_arg, problem_ref, ToppathCode, ToppathProblem, ToppathStatus};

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

/// Writes the solver iterations of robot `robot`'s final motion (all collision rounds, or the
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
