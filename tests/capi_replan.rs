//! Online re-planning through the C API (`toppath_set_obstacle_estimate`, `toppath_replan`,
//! `toppath_plan_*`, `toppath_replan_*`), called directly: from rest with the scenario's own
//! obstacle motion it gives the Rust `Replanner`'s plan, a mid-path re-plan continues the
//! motion, an unsafe re-plan reports the pair and keeps the current plan, and every bad input
//! returns its code with a message naming the argument.

#[path = "common/capi_outcome.rs"]
mod capi_outcome;
mod common;

use std::ffi::{c_char, CStr, CString};
use std::ptr;

use capi_outcome::{assert_fails, last_error, Handle};
use toppath::algorithm::{attached_frame_pose, RobotData};
use toppath::capi::*;
use toppath::path::GeometricPath;
use toppath::replan::{ExecutedState, ReplanSettings, ReplanStatus, Replanner};
use toppath::scenario::Scenario;
use toppath::topp::{solve_free_space, FreeSpaceSettings, MotionEvaluator};

const BOX_CONVEYOR: &str = "scenarios/box_conveyor.toml";
/// The file's box: centre at t = 0 (m) and velocity (m/s).
const BOX_START: [f64; 3] = [0.2, 0.15, 0.3];
const BOX_VELOCITY: [f64; 3] = [0.5, 0.0, 0.0];
/// The file's `problem.eps` (m).
const EPS: f64 = 0.01;
/// The Panda's joints.
const DOF: usize = 7;

fn c(text: &str) -> CString {
    CString::new(text).unwrap()
}

#[track_caller]
fn assert_ok(code: ToppathCode) {
    assert_eq!(code, ToppathCode::Ok, "{}", last_error());
}

fn solved(relative: &str) -> Handle {
    let mut h = Handle::open(relative);
    h.solve();
    h
}

fn set_estimate(
    h: &Handle,
    name: &str,
    position: [f64; 3],
    velocity: [f64; 3],
    time: f64,
    margin: f64,
) -> ToppathCode {
    let name = c(name);
    unsafe {
        toppath_set_obstacle_estimate(
            h.0,
            name.as_ptr(),
            position.as_ptr(),
            velocity.as_ptr(),
            time,
            margin,
        )
    }
}

fn replan(h: &Handle, t: f64, s: f64, sdot: f64) -> ToppathReplanStatus {
    let mut status = ToppathReplanStatus::Unsafe;
    assert_ok(unsafe { toppath_replan(h.0, 0, t, s, sdot, f64::INFINITY, &mut status) });
    status
}

fn end_time(h: &Handle) -> f64 {
    let mut t = f64::NAN;
    assert_ok(unsafe { toppath_plan_end_time(h.0, 0, &mut t) });
    t
}

/// `(s, sdot, sddot, q)` of the current plan at `t`.
fn sample(h: &Handle, t: f64) -> (f64, f64, f64, Vec<f64>) {
    let (mut s, mut sdot, mut sddot) = (f64::NAN, f64::NAN, f64::NAN);
    let mut q = vec![f64::NAN; DOF];
    let (mut qdot, mut qddot, mut tau) = (
        vec![f64::NAN; DOF],
        vec![f64::NAN; DOF],
        vec![f64::NAN; DOF],
    );
    assert_ok(unsafe {
        toppath_plan_sample(
            h.0,
            0,
            t,
            DOF,
            &mut s,
            &mut sdot,
            &mut sddot,
            q.as_mut_ptr(),
            qdot.as_mut_ptr(),
            qddot.as_mut_ptr(),
            tau.as_mut_ptr(),
        )
    });
    assert!(qdot.iter().chain(&qddot).chain(&tau).all(|v| v.is_finite()));
    (s, sdot, sddot, q)
}

/// A string of the C API: ask for the length, then copy.
fn string(f: impl Fn(*mut c_char, usize, *mut usize) -> ToppathCode) -> String {
    let mut length = 0;
    assert_ok(f(ptr::null_mut(), 0, &mut length));
    let mut buffer = vec![0u8; length + 1];
    assert_ok(f(buffer.as_mut_ptr().cast(), buffer.len(), &mut length));
    CStr::from_bytes_until_nul(&buffer)
        .unwrap()
        .to_str()
        .unwrap()
        .to_string()
}

#[test]
fn a_replan_from_rest_is_the_rust_replanners_and_a_mid_path_replan_continues_it() {
    // The Rust reference: the Replanner of the scenario's robot, settings and solved scene.
    let scenario = Scenario::from_path(&common::repo_path(BOX_CONVEYOR)).unwrap();
    let result = scenario.solve(&mut |_| {}).unwrap();
    let robot = &scenario.robots()[0];
    let path: &dyn GeometricPath = &**robot.path();
    let settings = ReplanSettings {
        collision: scenario.collision_settings().clone(),
        ..ReplanSettings::default()
    };
    let replanner = Replanner::new(robot.model(), path, robot.limits(), settings).unwrap();
    let reference = replanner
        .replan(
            ExecutedState::at_rest(0.0, 0.0),
            result.robots[0].scene(),
            None,
        )
        .unwrap();
    assert_eq!(
        reference.status,
        ReplanStatus::Replanned,
        "{}",
        reference.message
    );

    // The C API, with the file's own box motion as the estimate (no margin).
    let h = solved(BOX_CONVEYOR);
    assert_ok(set_estimate(&h, "box", BOX_START, BOX_VELOCITY, 0.0, 0.0));
    assert_eq!(replan(&h, 0.0, 0.0, 0.0), ToppathReplanStatus::Replanned);
    let t_end = end_time(&h);
    assert!(
        (t_end - reference.end_time()).abs() <= 1e-9 * reference.end_time(),
        "C API T = {t_end}, Replanner T = {}",
        reference.end_time()
    );
    // And the offline solve's T (tests/replan.rs: the same problem from the start).
    let mut offline = f64::NAN;
    assert_ok(unsafe { toppath_robot_duration(h.0, 0, &mut offline) });
    assert!(
        (t_end - offline).abs() <= 1e-6 * offline,
        "{t_end} vs {offline}"
    );
    let (mut certified_until, mut worst, mut seconds, mut iterations) = (0.0, 0.0, 0.0, 0);
    assert_ok(unsafe { toppath_plan_certified_until(h.0, 0, &mut certified_until) });
    assert_ok(unsafe { toppath_plan_worst_margin(h.0, 0, &mut worst) });
    assert_ok(unsafe { toppath_replan_seconds(h.0, 0, &mut seconds) });
    assert_ok(unsafe { toppath_replan_iterations(h.0, 0, &mut iterations) });
    assert!((certified_until - reference.certified_until).abs() <= 1e-9 * t_end);
    assert_eq!(iterations, reference.iterations);
    assert!(worst >= -1e-4, "worst margin {worst}");
    assert!(seconds > 0.0 && seconds.is_finite());

    // Samples: the Rust evaluation of the same plan; at rest at both ends.
    let mut evaluator = MotionEvaluator::new(robot.model(), path);
    for t in [0.0, 0.3 * t_end, 0.77 * t_end] {
        let (s, sdot, sddot, q) = sample(&h, t);
        let expected = evaluator.joint_state(reference.state_at(t)).unwrap();
        assert!(
            (s - expected.path.s).abs() <= 1e-9,
            "{s} vs {}",
            expected.path.s
        );
        assert!((sdot - expected.path.sdot).abs() <= 1e-9 * expected.path.sdot.max(1.0));
        assert!((sddot - expected.path.sddot).abs() <= 1e-9 * expected.path.sddot.abs().max(1.0));
        assert!(common::rel_err(&q, expected.q.as_slice()) <= 1e-9);
    }
    let (s, sdot, _, _) = sample(&h, 0.0);
    assert_eq!((s, sdot), (0.0, 0.0));
    let (s, sdot, sddot, _) = sample(&h, t_end + 1.0);
    assert_eq!((s, sdot, sddot), (1.0, 0.0, 0.0));

    // A re-plan from the moving state at 40 % of T: continuous in s and sdot where it takes
    // over, certified to the end (warm-started from the plan before).
    let t0 = 0.4 * t_end;
    let (s0, sdot0, _, _) = sample(&h, t0);
    assert!(sdot0 > 0.0);
    assert_eq!(replan(&h, t0, s0, sdot0), ToppathReplanStatus::Replanned);
    let (s, sdot, _, _) = sample(&h, t0);
    assert!((s - s0).abs() < 1e-12, "{s} vs {s0}");
    assert!(
        (sdot - sdot0).abs() < 1e-9 * sdot0.max(1.0),
        "{sdot} vs {sdot0}"
    );
    let t_new = end_time(&h);
    assert!(t_new <= t_end + 5e-3, "arrives {t_new} against {t_end}");
    let (s, sdot, _, _) = sample(&h, t_new + 1.0);
    assert_eq!((s, sdot), (1.0, 0.0));
    // The new plan starts at t0: before it there is nothing to sample.
    let code = unsafe {
        toppath_plan_sample(
            h.0,
            0,
            t0 - 0.01,
            DOF,
            ptr::null_mut(),
            ptr::null_mut(),
            ptr::null_mut(),
            ptr::null_mut(),
            ptr::null_mut(),
            ptr::null_mut(),
            ptr::null_mut(),
        )
    };
    assert_fails(
        code,
        ToppathCode::InvalidArgument,
        "toppath_plan_sample",
        &["`t` = ", "before the start"],
    );
    // Not unsafe: no report.
    let mut report = ToppathUnsafeReport {
        t: 0.0,
        s: 0.0,
        distance: 0.0,
        eps: 0.0,
    };
    assert_fails(
        unsafe { toppath_replan_unsafe_report(h.0, 0, &mut report) },
        ToppathCode::InvalidArgument,
        "toppath_replan_unsafe_report",
        &["TOPPATH_REPLAN_STATUS_REPLANNED, not unsafe"],
    );
}

/// The centre of the end-effector tube's frame at path parameter `s` (m, world).
fn tube_at(scenario: &Scenario, s: f64) -> [f64; 3] {
    let robot = &scenario.robots()[0];
    let q = robot.path().evaluate(s).unwrap().q;
    let mut data = RobotData::new(robot.model());
    let frame = robot.bodies()[0].frame();
    let p = attached_frame_pose(robot.model(), &mut data, q.as_slice(), frame)
        .unwrap()
        .translation;
    [p.x, p.y, p.z]
}

#[test]
fn an_unsafe_replan_reports_the_pair_and_keeps_the_current_plan() {
    let scenario = Scenario::from_path(&common::repo_path(BOX_CONVEYOR)).unwrap();
    let robot = &scenario.robots()[0];
    // Moving at the free-space speed at s = 0.3 (tests/replan.rs's case).
    let free = solve_free_space(
        robot.model(),
        &**robot.path(),
        robot.limits(),
        &FreeSpaceSettings::with_intervals(50),
    )
    .unwrap();
    let at = free.timing.state_at(free.timing.time_at_s(0.3));
    let h = solved(BOX_CONVEYOR);
    let mut status = ToppathReplanStatus::Replanned;
    // The box parked far away: a certified plan.
    assert_ok(set_estimate(&h, "box", [3.0, 3.0, 3.0], [0.0; 3], 0.0, 0.0));
    assert_eq!(
        replan(&h, 0.0, 0.3, at.sdot),
        ToppathReplanStatus::Replanned
    );
    let t_current = end_time(&h);
    // The box parked just ahead of the tube: even the hardest braking hits it. The margin
    // is added to the file's eps once, however often it is set.
    let centre = tube_at(&scenario, 0.33);
    assert_ok(set_estimate(&h, "box", centre, [0.0; 3], 0.0, 0.005));
    assert_ok(set_estimate(&h, "box", centre, [0.0; 3], 0.0, 0.005));
    assert_ok(unsafe { toppath_replan(h.0, 0, 0.0, 0.3, at.sdot, f64::INFINITY, &mut status) });
    assert_eq!(status, ToppathReplanStatus::Unsafe);
    let mut report = ToppathUnsafeReport {
        t: f64::NAN,
        s: f64::NAN,
        distance: f64::NAN,
        eps: f64::NAN,
    };
    assert_ok(unsafe { toppath_replan_unsafe_report(h.0, 0, &mut report) });
    assert_eq!(report.eps, EPS + 0.005);
    assert!(report.distance < report.eps, "{report:?}");
    assert!(report.t >= 0.0 && report.s >= 0.3, "{report:?}");
    let pair = string(|b, n, l| unsafe { toppath_replan_unsafe_pair(h.0, 0, b, n, l) });
    assert!(pair.contains("box"), "{pair}");
    let message = string(|b, n, l| unsafe { toppath_replan_message(h.0, 0, b, n, l) });
    assert!(message.contains("braking"), "{message}");
    let mut seconds = f64::NAN;
    assert_ok(unsafe { toppath_replan_seconds(h.0, 0, &mut seconds) });
    assert!(seconds > 0.0);
    // No motion is handed out: the current plan is still the one before.
    assert_eq!(end_time(&h), t_current);
    let (s, _, _, _) = sample(&h, 0.0);
    assert!((s - 0.3).abs() < 1e-12, "{s}");

    // Without a certified plan before, there is nothing to execute.
    let fresh = solved(BOX_CONVEYOR);
    assert_ok(set_estimate(&fresh, "box", centre, [0.0; 3], 0.0, 0.0));
    assert_eq!(
        replan(&fresh, 0.0, 0.3, at.sdot),
        ToppathReplanStatus::Unsafe
    );
    let mut t = 0.0;
    assert_fails(
        unsafe { toppath_plan_end_time(fresh.0, 0, &mut t) },
        ToppathCode::NoMotion,
        "toppath_plan_end_time",
        &["robot 0 has no plan to execute", "unsafe"],
    );
    assert_ok(unsafe { toppath_replan_unsafe_report(fresh.0, 0, &mut report) });
    assert_eq!(report.eps, EPS);
}

#[test]
fn bad_inputs_are_refused_with_their_code_and_the_argument_named() {
    let h = Handle::open(BOX_CONVEYOR);
    let mut status = ToppathReplanStatus::Replanned;
    let mut value = 0.0;
    let mut count = 0usize;
    // Before a solve.
    assert_fails(
        set_estimate(&h, "box", BOX_START, BOX_VELOCITY, 0.0, 0.0),
        ToppathCode::NotSolved,
        "toppath_set_obstacle_estimate",
        &["toppath_solve"],
    );
    assert_fails(
        unsafe { toppath_replan(h.0, 0, 0.0, 0.0, 0.0, f64::INFINITY, &mut status) },
        ToppathCode::NotSolved,
        "toppath_replan",
        &["toppath_solve"],
    );
    assert_ok(unsafe { toppath_solve(h.0) });

    // No plan yet.
    assert_fails(
        unsafe { toppath_plan_end_time(h.0, 0, &mut value) },
        ToppathCode::NotSolved,
        "toppath_plan_end_time",
        &["robot 0 has no plan yet", "toppath_replan"],
    );
    assert_fails(
        unsafe { toppath_replan_iterations(h.0, 0, &mut count) },
        ToppathCode::NotSolved,
        "toppath_replan_iterations",
        &["toppath_replan first"],
    );

    // toppath_set_obstacle_estimate.
    let name = c("box");
    let v = [0.5, 0.0, 0.0];
    assert_fails(
        set_estimate(&h, "crate", BOX_START, BOX_VELOCITY, 0.0, 0.0),
        ToppathCode::InvalidArgument,
        "toppath_set_obstacle_estimate",
        &["`obstacle_name` = `crate`", "obstacles are `box`"],
    );
    let f = "toppath_set_obstacle_estimate";
    let (n, vp) = (name.as_ptr(), v.as_ptr());
    assert_fails(
        unsafe { toppath_set_obstacle_estimate(ptr::null_mut(), n, vp, vp, 0.0, 0.0) },
        ToppathCode::NullPointer,
        f,
        &["`problem` is NULL"],
    );
    assert_fails(
        unsafe { toppath_set_obstacle_estimate(h.0, ptr::null(), vp, vp, 0.0, 0.0) },
        ToppathCode::NullPointer,
        f,
        &["`obstacle_name` is NULL"],
    );
    assert_fails(
        unsafe { toppath_set_obstacle_estimate(h.0, n, ptr::null(), vp, 0.0, 0.0) },
        ToppathCode::NullPointer,
        f,
        &["`position` is NULL"],
    );
    assert_fails(
        unsafe { toppath_set_obstacle_estimate(h.0, n, vp, ptr::null(), 0.0, 0.0) },
        ToppathCode::NullPointer,
        f,
        &["`velocity` is NULL"],
    );
    for (position, velocity, time, margin, argument) in [
        ([0.2, f64::NAN, 0.3], v, 0.0, 0.0, "`position[1]` = NaN"),
        (
            BOX_START,
            [0.5, 0.0, f64::INFINITY],
            0.0,
            0.0,
            "`velocity[2]` = inf",
        ),
        (BOX_START, v, f64::NAN, 0.0, "`time` = NaN"),
        (BOX_START, v, 0.0, -0.01, "`margin` = -0.01"),
        (BOX_START, v, 0.0, f64::INFINITY, "`margin` = inf"),
    ] {
        assert_fails(
            set_estimate(&h, "box", position, velocity, time, margin),
            ToppathCode::InvalidArgument,
            "toppath_set_obstacle_estimate",
            &[argument],
        );
    }

    // toppath_replan.
    for (t, s, sdot, budget, argument) in [
        (0.0, 1.0, 0.0, f64::INFINITY, "`s`: 1 must lie in [0, 1)"),
        (
            0.0,
            -0.1,
            0.0,
            f64::INFINITY,
            "`s`: -0.1 must lie in [0, 1)",
        ),
        (0.0, f64::NAN, 0.0, f64::INFINITY, "`s`: NaN"),
        (f64::NAN, 0.0, 0.0, f64::INFINITY, "`t`: NaN"),
        (0.0, 0.0, -1.0, f64::INFINITY, "`sdot`: -1"),
        (0.0, 0.0, 0.0, 0.0, "`budget_seconds` = 0"),
        (0.0, 0.0, 0.0, f64::NAN, "`budget_seconds` = NaN"),
    ] {
        assert_fails(
            unsafe { toppath_replan(h.0, 0, t, s, sdot, budget, &mut status) },
            ToppathCode::InvalidArgument,
            "toppath_replan",
            &[argument],
        );
    }
    assert_fails(
        unsafe { toppath_replan(h.0, 0, 0.0, 0.0, 0.0, 1.0, ptr::null_mut()) },
        ToppathCode::NullPointer,
        "toppath_replan",
        &["`status` is NULL"],
    );
    assert_fails(
        unsafe { toppath_replan(ptr::null_mut(), 0, 0.0, 0.0, 0.0, 1.0, &mut status) },
        ToppathCode::NullPointer,
        "toppath_replan",
        &["`problem` is NULL"],
    );
    assert_fails(
        unsafe { toppath_replan(h.0, 1, 0.0, 0.0, 0.0, 1.0, &mut status) },
        ToppathCode::IndexOutOfRange,
        "toppath_replan",
        &["robot index 1", "1 robot(s)"],
    );

    // A plan, then the accessors' misuse.
    assert_eq!(replan(&h, 0.0, 0.0, 0.0), ToppathReplanStatus::Replanned);
    assert_fails(
        unsafe { toppath_plan_end_time(h.0, 0, ptr::null_mut()) },
        ToppathCode::NullPointer,
        "toppath_plan_end_time",
        &["`end_time` is NULL"],
    );
    assert_fails(
        unsafe { toppath_plan_certified_until(h.0, 2, &mut value) },
        ToppathCode::IndexOutOfRange,
        "toppath_plan_certified_until",
        &["robot index 2"],
    );
    let mut q = [0.0; DOF];
    let no = ptr::null_mut();
    assert_fails(
        unsafe { toppath_plan_sample(h.0, 0, 0.1, 6, no, no, no, q.as_mut_ptr(), no, no, no) },
        ToppathCode::SizeMismatch,
        "toppath_plan_sample",
        &["joints = 6", "7 joints"],
    );
    assert_fails(
        unsafe {
            toppath_plan_sample(
                h.0,
                0,
                f64::NAN,
                DOF,
                no,
                no,
                no,
                q.as_mut_ptr(),
                no,
                no,
                no,
            )
        },
        ToppathCode::InvalidArgument,
        "toppath_plan_sample",
        &["`t` = NaN"],
    );
    assert_eq!(q, [0.0; DOF], "nothing is written on failure");
    assert_ok(unsafe {
        toppath_plan_sample(h.0, 0, 0.1, DOF, no, no, no, q.as_mut_ptr(), no, no, no)
    });
    assert!(q.iter().any(|v| *v != 0.0));
    let mut length = 0;
    let mut small = [0 as c_char; 1];
    assert_eq!(
        unsafe { toppath_replan_message(h.0, 0, small.as_mut_ptr(), 1, &mut length) },
        if length == 0 {
            ToppathCode::Ok
        } else {
            ToppathCode::BufferTooSmall
        }
    );

    // An option change discards the plans (and the solve); the estimates need a solve again.
    assert_ok(unsafe { toppath_set_intervals(h.0, 40) });
    assert_fails(
        unsafe { toppath_plan_end_time(h.0, 0, &mut value) },
        ToppathCode::NotSolved,
        "toppath_plan_end_time",
        &["no plan yet"],
    );
    assert_fails(
        set_estimate(&h, "box", BOX_START, BOX_VELOCITY, 0.0, 0.0),
        ToppathCode::NotSolved,
        "toppath_set_obstacle_estimate",
        &["toppath_solve"],
    );

    // The status names.
    let name_of = |s: i32| {
        unsafe { CStr::from_ptr(toppath_replan_status_name(s)) }
            .to_str()
            .unwrap()
            .to_string()
    };
    assert_eq!(name_of(0), "TOPPATH_REPLAN_STATUS_REPLANNED");
    assert_eq!(
        name_of(ToppathReplanStatus::Stopping as i32),
        "TOPPATH_REPLAN_STATUS_STOPPING"
    );
    assert_eq!(name_of(2), "TOPPATH_REPLAN_STATUS_UNSAFE");
    assert_eq!(name_of(3), "unknown");
}

#[test]
fn robots_that_avoid_another_robots_motion_or_nothing_are_refused() {
    let h = solved("scenarios/two_robots.toml");
    let mut status = ToppathReplanStatus::Unsafe;
    assert_fails(
        unsafe { toppath_replan(h.0, 1, 0.0, 0.0, 0.0, f64::INFINITY, &mut status) },
        ToppathCode::InvalidArgument,
        "toppath_replan",
        &[
            "robot 1 (`B`) cannot be re-planned",
            "`A/arm`",
            "not supported",
        ],
    );
    assert_fails(
        set_estimate(&h, "robot A", [0.0; 3], [0.0; 3], 0.0, 0.0),
        ToppathCode::InvalidArgument,
        "toppath_set_obstacle_estimate",
        &[
            "`obstacle_name` = `robot A`",
            "no obstacle with a shape of its own",
        ],
    );
    // A avoids nothing: there is nothing to re-plan for.
    assert_fails(
        unsafe { toppath_replan(h.0, 0, 0.0, 0.0, 0.0, f64::INFINITY, &mut status) },
        ToppathCode::InvalidArgument,
        "toppath_replan",
        &["robot 0 (`A`) cannot be re-planned: it avoids no obstacle"],
    );
}
