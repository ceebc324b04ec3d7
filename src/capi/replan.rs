//! Online re-planning (`toppath::replan`) on a solved handle: obstacle estimates in, a
//! certified plan out, with its status, and the plan sampled at the controller's times.
//!
//! Every function here needs a successful `toppath_solve` first (the re-plans start from the
//! scenes of the solved scenario; otherwise `TOPPATH_CODE_NOT_SOLVED`); `toppath_solve` and the
//! option setters discard the plans, the estimates stay.

use std::ffi::c_char;

use super::last_error::{guard, CapiError};
use super::online::EstimateArgs;
use super::problem::Problem;
use super::{
    copy_string, out_arg, problem_mut, problem_ref, str_arg, ToppathCode, ToppathProblem,
    ToppathReplanStatus,
};
use crate::replan::{ExecutedState, Plan, ReplanStatus, UnsafeReport};

/// Where a re-plan found that even braking is unsafe (`toppath_replan_unsafe_report`): the
/// closest approach of the braking motion, or of the rest after it, to an obstacle.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToppathUnsafeReport {
    /// When, on the scenario's clock (s).
    pub t: f64,
    /// Path parameter there (0 to 1).
    pub s: f64,
    /// The pair's distance there (m; negative: penetration depth); NaN when the limits rule
    /// out braking (no pair).
    pub distance: f64,
    /// The distance the pair must keep (m: the scenario's `eps` plus the estimate's margin);
    /// NaN when the limits rule out braking.
    pub eps: f64,
}

/// The 3 values at `ptr`.
///
/// # Safety
/// `ptr` is NULL or valid for reads of 3 `double`s.
unsafe fn vector_arg(ptr: *const f64, argument: &str) -> Result<[f64; 3], CapiError> {
    if ptr.is_null() {
        return Err(CapiError::null(argument));
    }
    let mut v = [0.0; 3];
    v.copy_from_slice(std::slice::from_raw_parts(ptr, 3));
    Ok(v)
}

/// From now on, re-plans predict that obstacle `obstacle_name` (the file's `obstacles[].name`)
/// moves at the constant velocity `velocity` (m/s, world, 3 values) through `position` (m,
/// world, 3 values: the obstacle frame's origin) at time `time` (s, the scenario's clock:
/// `t = 0` at the start of the solved motion), keeping the orientation the scenario gives it
/// at `time`; every pair with it must keep `eps + margin` (m; `margin >= 0` is added to the
/// scenario's `eps` of the pair, not to an earlier estimate's). A new estimate of an obstacle
/// replaces the old one; the estimates apply to `toppath_replan` only (`toppath_solve` solves
/// the file's motions) and survive `toppath_solve` and the option setters.
///
/// The obstacles that can be estimated are those with a shape of their own in the scenes of
/// the last solve (not the obstacles that follow another robot's solved motion).
///
/// Returns `TOPPATH_CODE_OK`; `TOPPATH_CODE_INVALID_ARGUMENT` (an unknown name: the message
/// lists the scenario's obstacles; a non-finite value; a negative margin), and then nothing
/// changes; `TOPPATH_CODE_NOT_SOLVED` (no successful `toppath_solve`);
/// `TOPPATH_CODE_NULL_POINTER`, `TOPPATH_CODE_INVALID_UTF8`.
///
/// # Safety
/// `problem` is NULL or a live handle; `obstacle_name` is NULL or a NUL-terminated string;
/// `position` and `velocity` are NULL or valid for reads of 3 `double`s.
#[no_mangle]
pub unsafe extern "C" fn toppath_set_obstacle_estimate(
    problem: *mut ToppathProblem,
    obstacle_name: *const c_char,
    position: *const f64,
    velocity: *const f64,
    time: f64,
    margin: f64,
) -> ToppathCode {
    guard("toppath_set_obstacle_estimate", || {
        let p = problem_mut(problem)?;
        let obstacle = str_arg(obstacle_name, "obstacle_name")?;
        let position = vector_arg(position, "position")?;
        let velocity = vector_arg(velocity, "velocity")?;
        p.set_obstacle_estimate(&EstimateArgs {
            obstacle,
            position,
            velocity,
            time,
            margin,
        })
    })
}

/// Re-plans robot `robot` from the executed state — time `t` (s, the scenario's clock), path
/// parameter `s` (in `[0, 1)`) and path speed `sdot` (1/s, >= 0): where the robot will be
/// when the new plan takes over — against its scene of the last solve with the obstacle
/// estimates set so far, with the scenario's collision settings (grid spacing, solver,
/// tolerances), under the wall-time budget `budget_seconds` (s, > 0; `INFINITY` for none),
/// warm-started from the robot's current plan. Writes how it ended to `*status`. Blocks until
/// done (at most about the budget: the collision solve stops at its first iteration after
/// it, and the call answers with the best certified motion it has).
///
/// `TOPPATH_REPLAN_STATUS_REPLANNED` and `TOPPATH_REPLAN_STATUS_STOPPING`: the new plan,
/// certified against the prediction, becomes the robot's current plan (read by
/// `toppath_plan_*`; its time starts at `t`). `TOPPATH_REPLAN_STATUS_UNSAFE`: no motion is
/// handed out and the current plan stays the previous one (see
/// `toppath_replan_unsafe_report`). A controller samples what the robot executes until `t`
/// from the current plan *before* this call replaces it. Re-planning is supported for robots
/// that avoid obstacles with shapes and motions of their own; a robot that avoids another
/// robot's solved motion, or no obstacle at all, is refused.
///
/// Returns `TOPPATH_CODE_OK` for every status; `TOPPATH_CODE_INVALID_ARGUMENT` (`t` not
/// finite, `s` outside `[0, 1)`, `sdot` negative or not finite, `budget_seconds` not > 0, a
/// robot that avoids another robot's motion or nothing), and then nothing changes;
/// `TOPPATH_CODE_NOT_SOLVED` (no successful `toppath_solve`);
/// `TOPPATH_CODE_INDEX_OUT_OF_RANGE`; `TOPPATH_CODE_INFEASIBLE`, `TOPPATH_CODE_SOLVER_FAILED`,
/// `TOPPATH_CODE_EVALUATION` (the problem could not be set up or solved);
/// `TOPPATH_CODE_NULL_POINTER`.
///
/// # Safety
/// `problem` is NULL or a live handle; `status` is NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn toppath_replan(
    problem: *mut ToppathProblem,
    robot: usize,
    t: f64,
    s: f64,
    sdot: f64,
    budget_seconds: f64,
    status: *mut ToppathReplanStatus,
) -> ToppathCode {
    guard("toppath_replan", || {
        let p = problem_mut(problem)?;
        let out = out_arg(status, "status")?;
        *out = p.replan(robot, ExecutedState { t, s, sdot }, budget_seconds)?;
        Ok(())
    })
}

/// Which plan of a robot a getter reads.
type PlanOf = for<'p> fn(&'p Problem, usize) -> Result<&'p Plan, CapiError>;

/// Writes a number of robot `robot`'s plan `which` (its current plan, [`Problem::current_plan`],
/// or its latest re-plan, [`Problem::last_replan`]; `value` of it) to `*out`.
///
/// # Safety
/// As [`problem_ref`] and [`out_arg`].
unsafe fn write_plan_value<T>(
    function: &str,
    (problem, robot, which): (*const ToppathProblem, usize, PlanOf),
    out: *mut T,
    argument: &str,
    value: impl FnOnce(&Plan) -> T,
) -> ToppathCode {
    guard(function, || {
        let p = problem_ref(problem)?;
        let out = out_arg(out, argument)?;
        *out = value(which(p, robot)?);
        Ok(())
    })
}

/// Writes the time (s, scenario clock) at which robot `robot`'s current plan ends to
/// `*end_time`: its arrival at `s = 1` (`TOPPATH_REPLAN_STATUS_REPLANNED`) or at rest
/// (`TOPPATH_REPLAN_STATUS_STOPPING`).
///
/// Returns `TOPPATH_CODE_OK`; `TOPPATH_CODE_NOT_SOLVED` (no re-plan of the robot since the
/// last solve); `TOPPATH_CODE_NO_MOTION` (its only re-plans were unsafe);
/// `TOPPATH_CODE_INDEX_OUT_OF_RANGE`, `TOPPATH_CODE_NULL_POINTER`.
///
/// # Safety
/// `problem` is NULL or a live handle; `end_time` is NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn toppath_plan_end_time(
    problem: *const ToppathProblem,
    robot: usize,
    end_time: *mut f64,
) -> ToppathCode {
    let f = "toppath_plan_end_time";
    write_plan_value(
        f,
        (problem, robot, Problem::current_plan),
        end_time,
        "end_time",
        Plan::end_time,
    )
}

/// Writes until when (s, scenario clock) robot `robot`'s current plan is certified against the
/// prediction to `*certified_until`: its arrival for a plan to the end, the end of the wait at
/// rest (1 s after the stop) for a stop.
///
/// Returns as `toppath_plan_end_time`.
///
/// # Safety
/// `problem` is NULL or a live handle; `certified_until` is NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn toppath_plan_certified_until(
    problem: *const ToppathProblem,
    robot: usize,
    certified_until: *mut f64,
) -> ToppathCode {
    let f = "toppath_plan_certified_until";
    write_plan_value(
        f,
        (problem, robot, Problem::current_plan),
        certified_until,
        "certified_until",
        |p| p.certified_until,
    )
}

/// Writes the smallest margin `distance - (eps + margin)` (m) of robot `robot`'s current plan
/// over its pairs, on the fine time grid against the prediction, to `*worst_margin`
/// (`+INFINITY` without pairs).
///
/// Returns as `toppath_plan_end_time`.
///
/// # Safety
/// `problem` is NULL or a live handle; `worst_margin` is NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn toppath_plan_worst_margin(
    problem: *const ToppathProblem,
    robot: usize,
    worst_margin: *mut f64,
) -> ToppathCode {
    let f = "toppath_plan_worst_margin";
    write_plan_value(
        f,
        (problem, robot, Problem::current_plan),
        worst_margin,
        "worst_margin",
        |p| p.worst_margin,
    )
}

/// Evaluates robot `robot`'s current plan at time `t` (s, scenario clock, not before the
/// plan's start; after its end the robot rests where the plan ends): `*s` (path parameter),
/// `*sdot` (1/s), `*sddot` (1/s²), and `joints` values each of `q` (rad or m), `qdot` (rad/s
/// or m/s), `qddot` (rad/s² or m/s²) and `tau` (N m or N, from inverse dynamics), as
/// `toppath_sample` computes them. `joints` must equal `toppath_robot_dof`. Any output may be
/// NULL to skip it.
///
/// Returns `TOPPATH_CODE_OK`; `TOPPATH_CODE_INVALID_ARGUMENT` (`t` not finite or before the
/// plan's start); `TOPPATH_CODE_SIZE_MISMATCH` (`joints` is not the robot's dof);
/// `TOPPATH_CODE_EVALUATION` (the path cannot be evaluated there); nothing is written on
/// failure; and as `toppath_plan_end_time`.
///
/// # Safety
/// `problem` is NULL or a live handle; `s`, `sdot` and `sddot` are NULL or valid for writes of
/// one `double`; `q`, `qdot`, `qddot` and `tau` are NULL or valid for writes of `joints`
/// `double`s; no two overlap.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn toppath_plan_sample(
    problem: *const ToppathProblem,
    robot: usize,
    t: f64,
    joints: usize,
    s: *mut f64,
    sdot: *mut f64,
    sddot: *mut f64,
    q: *mut f64,
    qdot: *mut f64,
    qddot: *mut f64,
    tau: *mut f64,
) -> ToppathCode {
    guard("toppath_plan_sample", || {
        let p = problem_ref(problem)?;
        p.current_plan(robot)?;
        let dof = p.robot_dof(robot)?;
        if joints != dof {
            return Err(CapiError::new(
                ToppathCode::SizeMismatch,
                format!("joints = {joints}, but robot {robot} has {dof} joints"),
            ));
        }
        let state = p.plan_sample(robot, t)?;
        for (ptr, value) in
            [s, sdot, sddot]
                .into_iter()
                .zip([state.path.s, state.path.sdot, state.path.sddot])
        {
            if let Some(out) = ptr.as_mut() {
                *out = value;
            }
        }
        for (ptr, row) in
            [q, qdot, qddot, tau]
                .into_iter()
                .zip([&state.q, &state.qdot, &state.qddot, &state.tau])
        {
            if !ptr.is_null() {
                // SAFETY: the caller guarantees `joints` writable doubles; `joints == dof`.
                std::slice::from_raw_parts_mut(ptr, joints).copy_from_slice(row.as_slice());
            }
        }
        Ok(())
    })
}

/// Writes the solver iterations of robot `robot`'s latest re-plan (the collision solves'; 0
/// when the free-space motion was clear or no solve ran) to `*iterations`; the latest re-plan
/// is the last `toppath_replan` of the robot, unsafe or not.
///
/// Returns `TOPPATH_CODE_OK`; `TOPPATH_CODE_NOT_SOLVED` (no re-plan of the robot since the
/// last solve); `TOPPATH_CODE_INDEX_OUT_OF_RANGE`, `TOPPATH_CODE_NULL_POINTER`.
///
/// # Safety
/// `problem` is NULL or a live handle; `iterations` is NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn toppath_replan_iterations(
    problem: *const ToppathProblem,
    robot: usize,
    iterations: *mut usize,
) -> ToppathCode {
    let f = "toppath_replan_iterations";
    write_plan_value(
        f,
        (problem, robot, Problem::last_replan),
        iterations,
        "iterations",
        |p| p.iterations,
    )
}

/// Writes the wall time (s) of robot `robot`'s latest re-plan (the whole `toppath_replan`
/// call but the argument checks) to `*seconds`.
///
/// Returns as `toppath_replan_iterations`.
///
/// # Safety
/// `problem` is NULL or a live handle; `seconds` is NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn toppath_replan_seconds(
    problem: *const ToppathProblem,
    robot: usize,
    seconds: *mut f64,
) -> ToppathCode {
    let f = "toppath_replan_seconds";
    write_plan_value(
        f,
        (problem, robot, Problem::last_replan),
        seconds,
        "seconds",
        |p| p.seconds,
    )
}

/// The message of a re-plan: why it is unsafe, and why no motion to the end was found.
fn message_of(plan: &Plan) -> String {
    match &plan.status {
        ReplanStatus::Unsafe(report) if plan.message.is_empty() => report.reason.clone(),
        ReplanStatus::Unsafe(report) => format!("{}; {}", report.reason, plan.message),
        _ => plan.message.clone(),
    }
}

/// Copies what happened in robot `robot`'s latest re-plan (UTF-8, for logs) into `buffer`, as
/// `toppath_robot_name` does: the collision solve's message for
/// `TOPPATH_REPLAN_STATUS_REPLANNED`; why no motion to the end was found for
/// `TOPPATH_REPLAN_STATUS_STOPPING`; for `TOPPATH_REPLAN_STATUS_UNSAFE` why even braking is
/// unsafe, then that.
///
/// Returns `TOPPATH_CODE_OK`, `TOPPATH_CODE_BUFFER_TOO_SMALL`, and as
/// `toppath_replan_iterations`.
///
/// # Safety
/// `problem` is NULL or a live handle; `buffer` is NULL or valid for writes of `buffer_len`
/// bytes; `length` is NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn toppath_replan_message(
    problem: *const ToppathProblem,
    robot: usize,
    buffer: *mut c_char,
    buffer_len: usize,
    length: *mut usize,
) -> ToppathCode {
    guard("toppath_replan_message", || {
        let p = problem_ref(problem)?;
        let message = message_of(p.last_replan(robot)?);
        copy_string(&message, buffer, buffer_len, length)
    })
}

/// The report of robot `robot`'s latest re-plan, which must be unsafe.
fn unsafe_report(plan: &Plan, robot: usize) -> Result<&UnsafeReport, CapiError> {
    match &plan.status {
        ReplanStatus::Unsafe(report) => Ok(report),
        other => Err(CapiError::new(
            ToppathCode::InvalidArgument,
            format!(
                "robot {robot}'s latest re-plan is {}, not unsafe: it has no unsafe report",
                super::online::replan_status(other).name().to_string_lossy()
            ),
        )),
    }
}

/// Writes where robot `robot`'s latest re-plan found that even braking is unsafe to `*report`
/// (time, path parameter, distance and the distance to keep; the pair's name is
/// `toppath_replan_unsafe_pair`, the reason `toppath_replan_message`).
///
/// Returns `TOPPATH_CODE_OK`; `TOPPATH_CODE_INVALID_ARGUMENT` (the latest re-plan is not
/// `TOPPATH_REPLAN_STATUS_UNSAFE`); and as `toppath_replan_iterations`.
///
/// # Safety
/// `problem` is NULL or a live handle; `report` is NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn toppath_replan_unsafe_report(
    problem: *const ToppathProblem,
    robot: usize,
    report: *mut ToppathUnsafeReport,
) -> ToppathCode {
    guard("toppath_replan_unsafe_report", || {
        let p = problem_ref(problem)?;
        let out = out_arg(report, "report")?;
        let r = unsafe_report(p.last_replan(robot)?, robot)?;
        *out = ToppathUnsafeReport {
            t: r.t,
            s: r.s,
            distance: r.distance,
            eps: r.eps,
        };
        Ok(())
    })
}

/// Copies the name of the pair (`body[part] – obstacle[part]`, UTF-8) that robot `robot`'s
/// latest, unsafe, re-plan found too close into `buffer`, as `toppath_robot_name` does; empty
/// when the limits rule out braking.
///
/// Returns as `toppath_replan_unsafe_report`, and `TOPPATH_CODE_BUFFER_TOO_SMALL`.
///
/// # Safety
/// `problem` is NULL or a live handle; `buffer` is NULL or valid for writes of `buffer_len`
/// bytes; `length` is NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn toppath_replan_unsafe_pair(
    problem: *const ToppathProblem,
    robot: usize,
    buffer: *mut c_char,
    buffer_len: usize,
    length: *mut usize,
) -> ToppathCode {
    guard("toppath_replan_unsafe_pair", || {
        let p = problem_ref(problem)?;
        let r = unsafe_report(p.last_replan(robot)?, robot)?;
        copy_string(&r.pair, buffer, buffer_len, length)
    })
}
