//! The C API (`toppath::capi`, `include/toppath.h`) called directly: results equal the Rust
//! scenario API's, and every misuse (NULL pointers, non-UTF-8 strings, too small buffers,
//! wrong sizes, indices out of range, calls out of order, invalid option values) returns its
//! own code and sets the thread's last error message.

#[path = "common/capi_outcome.rs"]
mod capi_outcome;
mod common;

use std::ffi::{c_char, CStr, CString};
use std::ptr;

use capi_outcome::assert_fails;
use toppath::capi::*;
use toppath::scenario::{RobotStatus, Scenario};

/// A small free-space scenario: the UR5-class arm along a joint line, N = 20.
const UR5: &str = r#"version = 1
[[robots]]
name = "ur5"
builtin = "ur5"
path.joint_line = { start = [0.0, -1.2, 1.2, -1.5, -1.5, 0.0],
                    end   = [1.0, -1.0, 1.0, -1.5, -1.5, 0.5] }
[problem]
intervals = 20 # N
"#;

/// Frees the handle at the end of a test.
struct Handle(*mut ToppathProblem);

impl Drop for Handle {
    fn drop(&mut self) {
        unsafe { toppath_problem_destroy(self.0) }
    }
}

/// A handle that a test moves to another thread.
struct SendHandle(Handle);
unsafe impl Send for SendHandle {}

fn c(text: &str) -> CString {
    CString::new(text).unwrap()
}

fn last_error() -> String {
    unsafe {
        let n = toppath_last_error_message(ptr::null_mut(), 0);
        let mut buffer = vec![0u8; n + 1];
        assert_eq!(
            toppath_last_error_message(buffer.as_mut_ptr().cast(), buffer.len()),
            n
        );
        CStr::from_bytes_until_nul(&buffer)
            .unwrap()
            .to_str()
            .unwrap()
            .to_string()
    }
}

fn from_string(text: &str) -> Handle {
    let text = c(text);
    let dir = c(common::repo().to_str().unwrap());
    let label = c("ur5.toml");
    let mut p = ptr::null_mut();
    let code =
        unsafe { toppath_problem_from_string(text.as_ptr(), dir.as_ptr(), label.as_ptr(), &mut p) };
    assert_eq!(code, ToppathCode::Ok, "{}", last_error());
    assert!(!p.is_null());
    Handle(p)
}

fn from_file(relative: &str) -> Handle {
    let path = c(common::repo_path(relative).to_str().unwrap());
    let mut p = ptr::null_mut();
    let code = unsafe { toppath_problem_from_file(path.as_ptr(), &mut p) };
    assert_eq!(code, ToppathCode::Ok, "{}", last_error());
    Handle(p)
}

fn solve(h: &Handle) {
    let code = unsafe { toppath_solve(h.0) };
    assert_eq!(code, ToppathCode::Ok, "{}", last_error());
}

fn duration(h: &Handle, robot: usize) -> f64 {
    let mut t = 0.0;
    let code = unsafe { toppath_robot_duration(h.0, robot, &mut t) };
    assert_eq!(code, ToppathCode::Ok, "{}", last_error());
    t
}

fn status(h: &Handle) -> ToppathStatus {
    let mut s = ToppathStatus::SolverFailed;
    assert_eq!(
        unsafe { toppath_status(h.0, &mut s) },
        ToppathCode::Ok,
        "{}",
        last_error()
    );
    s
}

fn robot_status(h: &Handle, robot: usize) -> ToppathStatus {
    let mut s = ToppathStatus::SolverFailed;
    let code = unsafe { toppath_robot_status(h.0, robot, &mut s) };
    assert_eq!(code, ToppathCode::Ok, "{}", last_error());
    s
}

/// Robot `robot`'s samples at `rate`: `(t, s, sdot, q, qdot, qddot, tau)`.
#[allow(clippy::type_complexity)]
fn samples(
    h: &Handle,
    robot: usize,
    rate: f64,
) -> (
    Vec<f64>,
    Vec<f64>,
    Vec<f64>,
    Vec<f64>,
    Vec<f64>,
    Vec<f64>,
    Vec<f64>,
) {
    let (mut n, mut dof) = (0, 0);
    unsafe {
        assert_eq!(
            toppath_sample_count(h.0, robot, rate, &mut n),
            ToppathCode::Ok
        );
        assert_eq!(toppath_robot_dof(h.0, robot, &mut dof), ToppathCode::Ok);
    }
    let (mut t, mut s, mut sdot) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let joint = || vec![0.0; n * dof];
    let (mut q, mut qd, mut qdd, mut tau) = (joint(), joint(), joint(), joint());
    let code = unsafe {
        toppath_sample(
            h.0,
            robot,
            rate,
            n,
            dof,
            t.as_mut_ptr(),
            s.as_mut_ptr(),
            sdot.as_mut_ptr(),
            q.as_mut_ptr(),
            qd.as_mut_ptr(),
            qdd.as_mut_ptr(),
            tau.as_mut_ptr(),
        )
    };
    assert_eq!(code, ToppathCode::Ok, "{}", last_error());
    (t, s, sdot, q, qd, qdd, tau)
}

/// Two solves of the same problem agree to round-off. The free-space solves order MUMPS's
/// KKT systems with SCOTCH (`IpoptOptions::with_nested_dissection`), which is multi-threaded
/// and not bit-reproducible in general (bit-identical in every measured free-space run, but
/// not guaranteed); a plumbing error (wrong robot, setting or field) differs by far more.
fn assert_same_solve(c_api: f64, rust_api: f64) {
    assert!(
        (c_api - rust_api).abs() <= 1e-12 * rust_api.abs().max(1e-3),
        "C API {c_api} vs Rust API {rust_api}"
    );
}

#[test]
fn a_free_space_solve_gives_the_rust_api_result_and_samples() {
    let h = from_string(UR5);
    solve(&h);
    let reference = Scenario::from_str(UR5, &common::repo(), "ur5.toml")
        .unwrap()
        .solve(&mut |_| {})
        .unwrap();
    let r = &reference.robots[0];
    assert_eq!(r.status, RobotStatus::Certified);
    assert_eq!(status(&h), ToppathStatus::Certified);
    assert_eq!(robot_status(&h, 0), ToppathStatus::Certified);
    // The same NLP, solved the same way.
    assert_same_solve(duration(&h, 0), r.duration);
    let (mut iterations, mut clearance) = (0, 0.0);
    unsafe {
        assert_eq!(
            toppath_robot_iterations(h.0, 0, &mut iterations),
            ToppathCode::Ok
        );
        assert_eq!(
            toppath_robot_min_clearance(h.0, 0, &mut clearance),
            ToppathCode::Ok
        );
    }
    assert_eq!(iterations, r.iterations);
    assert_eq!(clearance, f64::INFINITY, "no pairs");

    // The samples are RobotResult::sample's, row-major.
    let rate = 250.0;
    let expected = r.sample(rate).unwrap();
    let (t, s, sdot, q, qd, qdd, tau) = samples(&h, 0, rate);
    assert_eq!(t.len(), expected.len());
    let dof = 6;
    let close = |a: &[f64], b: &[f64], what: &str, i: usize| {
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(b) {
            assert!(
                (x - y).abs() <= 1e-9 * y.abs().max(1.0),
                "{what} at sample {i}: {x} vs {y}"
            );
        }
    };
    for (i, e) in expected.iter().enumerate() {
        close(
            &[t[i], s[i], sdot[i]],
            &[e.path.t, e.path.s, e.path.sdot],
            "t, s, sdot",
            i,
        );
        let row = i * dof..(i + 1) * dof;
        close(&q[row.clone()], e.q.as_slice(), "q", i);
        close(&qd[row.clone()], e.qdot.as_slice(), "qdot", i);
        close(&qdd[row.clone()], e.qddot.as_slice(), "qddot", i);
        close(&tau[row], e.tau.as_slice(), "tau", i);
    }
    assert_same_solve(t[t.len() - 1], r.duration);

    // The JSON is the scenario result's.
    let mut length = 0;
    unsafe {
        assert_eq!(
            toppath_result_json(h.0, ptr::null_mut(), 0, &mut length),
            ToppathCode::Ok
        );
    }
    let mut buffer = vec![0u8; length + 1];
    let code =
        unsafe { toppath_result_json(h.0, buffer.as_mut_ptr().cast(), buffer.len(), &mut length) };
    assert_eq!(code, ToppathCode::Ok);
    let json: serde_json::Value =
        serde_json::from_slice(&buffer[..length]).expect("the copy is JSON");
    assert_eq!(json["robots"][0]["T"], serde_json::json!(duration(&h, 0)));
    assert_eq!(json["certified"], true);
}

#[test]
fn box_conveyor_through_the_c_api_is_the_rust_api_result() {
    let h = from_file("scenarios/box_conveyor.toml");
    solve(&h);
    let reference = Scenario::from_path(&common::repo_path("scenarios/box_conveyor.toml"))
        .unwrap()
        .solve(&mut |_| {})
        .unwrap();
    let r = reference.robot("panda").unwrap();
    assert_eq!(status(&h), ToppathStatus::Certified);
    assert_same_solve(duration(&h, 0), r.duration);
    let mut clearance = 0.0;
    unsafe {
        assert_eq!(
            toppath_robot_min_clearance(h.0, 0, &mut clearance),
            ToppathCode::Ok
        );
    }
    assert_same_solve(clearance, r.min_clearance());
    assert!(clearance >= 0.01 - 1e-4, "{clearance}");
    // The README's figure: T = 1.5579 s.
    assert!((r.duration - 1.5579).abs() < 1e-3, "{}", r.duration);
}

#[test]
fn options_are_validated_and_applied_and_discard_results() {
    let h = from_string(UR5);
    let invalid = ToppathCode::InvalidArgument;
    unsafe {
        assert_fails(
            toppath_set_intervals(h.0, 1),
            invalid,
            "toppath_set_intervals",
            &["problem.intervals: N = 1"],
        );
        assert_fails(
            toppath_set_intervals(h.0, 100_001),
            invalid,
            "toppath_set_intervals",
            &["at most 100000"],
        );
        assert_fails(
            toppath_set_intervals(h.0, usize::MAX),
            invalid,
            "toppath_set_intervals",
            &["too large"],
        );
        assert_fails(
            toppath_set_eps(h.0, -0.01),
            invalid,
            "toppath_set_eps",
            &["problem.eps"],
        );
        assert_fails(
            toppath_set_eps(h.0, f64::NAN),
            invalid,
            "toppath_set_eps",
            &["problem.eps"],
        );
        assert_fails(
            toppath_set_gamma_t(h.0, -1.0),
            invalid,
            "toppath_set_gamma_t",
            &["problem.gamma_t"],
        );
        assert_fails(
            toppath_set_gamma_e(h.0, f64::INFINITY),
            invalid,
            "toppath_set_gamma_e",
            &["problem.gamma_e"],
        );
        assert_fails(
            toppath_set_max_iterations(h.0, 0),
            invalid,
            "toppath_set_max_iterations",
            &["solver.max_iterations"],
        );
        assert_fails(
            toppath_set_print_level(h.0, 13),
            invalid,
            "toppath_set_print_level",
            &["between 0 and 12"],
        );
        assert_fails(
            toppath_set_print_level(h.0, -1),
            invalid,
            "toppath_set_print_level",
            &["between 0 and 12"],
        );
        assert_fails(
            toppath_set_solver(h.0, 3),
            invalid,
            "toppath_set_solver",
            &["TOPPATH_SOLVER_NATIVE"],
        );
    }
    // Nothing changed: the solve is that of the file (N = 20).
    solve(&h);
    let solve_text = |text: &str| {
        Scenario::from_str(text, &common::repo(), "ur5.toml")
            .unwrap()
            .solve(&mut |_| {})
            .unwrap()
            .robots[0]
            .clone()
    };
    assert_same_solve(duration(&h, 0), solve_text(UR5).duration);

    // A valid option discards the result; the next solve uses it.
    unsafe {
        assert_eq!(toppath_set_intervals(h.0, 30), ToppathCode::Ok);
        assert_eq!(toppath_set_eps(h.0, 0.02), ToppathCode::Ok);
        assert_eq!(toppath_set_gamma_t(h.0, 0.5), ToppathCode::Ok);
        assert_eq!(toppath_set_gamma_e(h.0, 1e-6), ToppathCode::Ok);
        assert_eq!(toppath_set_print_level(h.0, 0), ToppathCode::Ok);
        let mut s = ToppathStatus::Certified;
        assert_fails(
            toppath_status(h.0, &mut s),
            ToppathCode::NotSolved,
            "toppath_status",
            &["call toppath_solve first"],
        );
        // The iteration limit is Ipopt's (the free-space robot's solver with Ipopt as the
        // solver): 3 iterations stop the solve without a solution.
        assert_eq!(toppath_set_solver(h.0, 0), ToppathCode::Ok);
        assert_eq!(toppath_set_max_iterations(h.0, 3), ToppathCode::Ok);
    }
    solve(&h);
    assert_eq!(status(&h), ToppathStatus::SolverFailed);
    unsafe {
        assert_eq!(toppath_set_max_iterations(h.0, 3000), ToppathCode::Ok);
        // Back to the file's solver (native, then Ipopt).
        assert_eq!(toppath_set_solver(h.0, 2), ToppathCode::Ok);
    }
    solve(&h);
    let n30 = solve_text(&UR5.replace("intervals = 20", "intervals = 30"));
    assert_same_solve(duration(&h, 0), n30.duration);
    assert_ne!(n30.duration, solve_text(UR5).duration);
}

#[test]
fn null_pointers_are_rejected() {
    let null = ToppathCode::NullPointer;
    let nul = ptr::null_mut();
    let (mut n, mut x, mut s) = (0usize, 0.0, ToppathStatus::Certified);
    let path = c("scenarios/box_conveyor.toml");
    let mut p = ptr::null_mut();
    let mut buffer = [0 as c_char; 16];
    unsafe {
        assert_fails(
            toppath_problem_from_file(ptr::null(), &mut p),
            null,
            "toppath_problem_from_file",
            &["`path` is NULL"],
        );
        assert_fails(
            toppath_problem_from_file(path.as_ptr(), ptr::null_mut()),
            null,
            "toppath_problem_from_file",
            &["`out_problem`"],
        );
        assert_fails(
            toppath_problem_from_string(ptr::null(), ptr::null(), ptr::null(), &mut p),
            null,
            "toppath_problem_from_string",
            &["`text`"],
        );
        assert_fails(
            toppath_problem_from_string(path.as_ptr(), ptr::null(), ptr::null(), ptr::null_mut()),
            null,
            "toppath_problem_from_string",
            &["`out_problem`"],
        );
        toppath_problem_destroy(nul);
        let h = "`problem` is NULL";
        assert_fails(
            toppath_set_intervals(nul, 20),
            null,
            "toppath_set_intervals",
            &[h],
        );
        assert_fails(toppath_set_eps(nul, 0.01), null, "toppath_set_eps", &[h]);
        assert_fails(
            toppath_set_gamma_t(nul, 0.0),
            null,
            "toppath_set_gamma_t",
            &[h],
        );
        assert_fails(
            toppath_set_gamma_e(nul, 0.0),
            null,
            "toppath_set_gamma_e",
            &[h],
        );
        assert_fails(
            toppath_set_max_iterations(nul, 10),
            null,
            "toppath_set_max_iterations",
            &[h],
        );
        assert_fails(
            toppath_set_print_level(nul, 0),
            null,
            "toppath_set_print_level",
            &[h],
        );
        assert_fails(toppath_solve(nul), null, "toppath_solve", &[h]);
        assert_fails(
            toppath_robot_count(nul, &mut n),
            null,
            "toppath_robot_count",
            &[h],
        );
        assert_fails(
            toppath_robot_dof(nul, 0, &mut n),
            null,
            "toppath_robot_dof",
            &[h],
        );
        assert_fails(
            toppath_robot_name(nul, 0, buffer.as_mut_ptr(), 16, &mut n),
            null,
            "toppath_robot_name",
            &[h],
        );
        assert_fails(toppath_status(nul, &mut s), null, "toppath_status", &[h]);
        assert_fails(
            toppath_robot_status(nul, 0, &mut s),
            null,
            "toppath_robot_status",
            &[h],
        );
        assert_fails(
            toppath_robot_duration(nul, 0, &mut x),
            null,
            "toppath_robot_duration",
            &[h],
        );
        assert_fails(
            toppath_robot_iterations(nul, 0, &mut n),
            null,
            "toppath_robot_iterations",
            &[h],
        );
        assert_fails(
            toppath_robot_min_clearance(nul, 0, &mut x),
            null,
            "toppath_robot_min_clearance",
            &[h],
        );
        assert_fails(
            toppath_sample_count(nul, 0, 1000.0, &mut n),
            null,
            "toppath_sample_count",
            &[h],
        );
        assert_fails(
            toppath_sample(
                nul,
                0,
                1000.0,
                1,
                6,
                &mut x,
                nul.cast(),
                nul.cast(),
                nul.cast(),
                nul.cast(),
                nul.cast(),
                nul.cast(),
            ),
            null,
            "toppath_sample",
            &[h],
        );
        assert_fails(
            toppath_result_json(nul, buffer.as_mut_ptr(), 16, &mut n),
            null,
            "toppath_result_json",
            &[h],
        );
    }
    // NULL outputs of a live handle, solved.
    let h = from_string(UR5);
    solve(&h);
    unsafe {
        assert_fails(
            toppath_robot_count(h.0, ptr::null_mut()),
            null,
            "toppath_robot_count",
            &["`count`"],
        );
        assert_fails(
            toppath_robot_dof(h.0, 0, ptr::null_mut()),
            null,
            "toppath_robot_dof",
            &["`dof`"],
        );
        assert_fails(
            toppath_robot_name(h.0, 0, buffer.as_mut_ptr(), 16, ptr::null_mut()),
            null,
            "toppath_robot_name",
            &["`length`"],
        );
        assert_fails(
            toppath_robot_name(h.0, 0, ptr::null_mut(), 16, &mut n),
            null,
            "toppath_robot_name",
            &["`buffer`"],
        );
        assert_fails(
            toppath_status(h.0, ptr::null_mut()),
            null,
            "toppath_status",
            &["`status`"],
        );
        assert_fails(
            toppath_robot_status(h.0, 0, ptr::null_mut()),
            null,
            "toppath_robot_status",
            &["`status`"],
        );
        assert_fails(
            toppath_robot_duration(h.0, 0, ptr::null_mut()),
            null,
            "toppath_robot_duration",
            &["`duration`"],
        );
        assert_fails(
            toppath_robot_iterations(h.0, 0, ptr::null_mut()),
            null,
            "toppath_robot_iterations",
            &["`iterations`"],
        );
        assert_fails(
            toppath_robot_min_clearance(h.0, 0, ptr::null_mut()),
            null,
            "toppath_robot_min_clearance",
            &["`clearance`"],
        );
        assert_fails(
            toppath_sample_count(h.0, 0, 1000.0, ptr::null_mut()),
            null,
            "toppath_sample_count",
            &["`count`"],
        );
        assert_fails(
            toppath_result_json(h.0, buffer.as_mut_ptr(), 16, ptr::null_mut()),
            null,
            "toppath_result_json",
            &["`length`"],
        );
    }
}

#[test]
fn strings_must_be_utf8() {
    let bad = CString::new(vec![b'a', 0xff, 0xfe]).unwrap();
    let good = c(UR5);
    let mut p = ptr::null_mut();
    let utf8 = ToppathCode::InvalidUtf8;
    unsafe {
        assert_fails(
            toppath_problem_from_file(bad.as_ptr(), &mut p),
            utf8,
            "toppath_problem_from_file",
            &["`path` is not valid UTF-8"],
        );
        assert_fails(
            toppath_problem_from_string(bad.as_ptr(), ptr::null(), ptr::null(), &mut p),
            utf8,
            "toppath_problem_from_string",
            &["`text`"],
        );
        assert_fails(
            toppath_problem_from_string(good.as_ptr(), bad.as_ptr(), ptr::null(), &mut p),
            utf8,
            "toppath_problem_from_string",
            &["`base_dir`"],
        );
        assert_fails(
            toppath_problem_from_string(good.as_ptr(), ptr::null(), bad.as_ptr(), &mut p),
            utf8,
            "toppath_problem_from_string",
            &["`file_label`"],
        );
    }
    assert!(p.is_null());
}

#[test]
fn unreadable_and_invalid_scenarios_are_invalid_input() {
    let dangling = ptr::NonNull::<ToppathProblem>::dangling().as_ptr();
    let mut p = dangling;
    let missing = c("no/such/dir/scenario.toml");
    let input = ToppathCode::InvalidInput;
    unsafe {
        assert_fails(
            toppath_problem_from_file(missing.as_ptr(), &mut p),
            input,
            "toppath_problem_from_file",
            &["cannot read the scenario file no/such/dir/scenario.toml"],
        );
    }
    assert!(p.is_null(), "a failed creation writes NULL");
    let bad_n = c(&UR5.replace("intervals = 20", "intervals = 1"));
    let label = c("bad.toml");
    p = dangling;
    unsafe {
        assert_fails(
            toppath_problem_from_string(bad_n.as_ptr(), ptr::null(), label.as_ptr(), &mut p),
            input,
            "toppath_problem_from_string",
            &["bad.toml:8:13: problem.intervals: N = 1"],
        );
    }
    assert!(p.is_null());
    let syntax = c("version = 1\n[problem\n");
    unsafe {
        assert_fails(
            toppath_problem_from_string(syntax.as_ptr(), ptr::null(), ptr::null(), &mut p),
            input,
            "toppath_problem_from_string",
            &["<string>:2:"],
        );
    }
    // A file that is not UTF-8 is unreadable input, not a string argument error.
    let not_utf8 = c(common::repo_path("tests/scenarios_broken/not_utf8.toml")
        .to_str()
        .unwrap());
    unsafe {
        assert_fails(
            toppath_problem_from_file(not_utf8.as_ptr(), &mut p),
            input,
            "toppath_problem_from_file",
            &["cannot read the scenario file"],
        );
    }
}

#[test]
fn results_before_a_solve_are_out_of_order_and_indices_are_checked() {
    let h = from_string(UR5);
    // The scenario itself can be read at once.
    let (mut n, mut dof) = (0, 0);
    unsafe {
        assert_eq!(toppath_robot_count(h.0, &mut n), ToppathCode::Ok);
        assert_eq!(toppath_robot_dof(h.0, 0, &mut dof), ToppathCode::Ok);
    }
    assert_eq!((n, dof), (1, 6));
    let not_solved = ToppathCode::NotSolved;
    let first = "call toppath_solve first";
    let (mut x, mut s, mut k) = (0.0, ToppathStatus::Certified, 0usize);
    let mut buffer = [0 as c_char; 64];
    let nul: *mut f64 = ptr::null_mut();
    unsafe {
        assert_fails(
            toppath_status(h.0, &mut s),
            not_solved,
            "toppath_status",
            &[first],
        );
        assert_fails(
            toppath_robot_status(h.0, 0, &mut s),
            not_solved,
            "toppath_robot_status",
            &[first],
        );
        assert_fails(
            toppath_robot_duration(h.0, 0, &mut x),
            not_solved,
            "toppath_robot_duration",
            &[first],
        );
        assert_fails(
            toppath_robot_iterations(h.0, 0, &mut k),
            not_solved,
            "toppath_robot_iterations",
            &[first],
        );
        assert_fails(
            toppath_robot_min_clearance(h.0, 0, &mut x),
            not_solved,
            "toppath_robot_min_clearance",
            &[first],
        );
        assert_fails(
            toppath_sample_count(h.0, 0, 1000.0, &mut k),
            not_solved,
            "toppath_sample_count",
            &[first],
        );
        assert_fails(
            toppath_sample(h.0, 0, 1000.0, 10, 6, &mut x, nul, nul, nul, nul, nul, nul),
            not_solved,
            "toppath_sample",
            &[first],
        );
        assert_fails(
            toppath_result_json(h.0, buffer.as_mut_ptr(), 64, &mut k),
            not_solved,
            "toppath_result_json",
            &[first],
        );
    }
    solve(&h);
    let out_of_range = ToppathCode::IndexOutOfRange;
    let which = "robot index 1 is out of range: the scenario has 1 robot(s)";
    unsafe {
        assert_fails(
            toppath_robot_dof(h.0, 1, &mut k),
            out_of_range,
            "toppath_robot_dof",
            &[which],
        );
        assert_fails(
            toppath_robot_name(h.0, 1, buffer.as_mut_ptr(), 64, &mut k),
            out_of_range,
            "toppath_robot_name",
            &[which],
        );
        assert_fails(
            toppath_robot_status(h.0, 1, &mut s),
            out_of_range,
            "toppath_robot_status",
            &[which],
        );
        assert_fails(
            toppath_robot_duration(h.0, 1, &mut x),
            out_of_range,
            "toppath_robot_duration",
            &[which],
        );
        assert_fails(
            toppath_robot_iterations(h.0, 1, &mut k),
            out_of_range,
            "toppath_robot_iterations",
            &[which],
        );
        assert_fails(
            toppath_robot_min_clearance(h.0, 1, &mut x),
            out_of_range,
            "toppath_robot_min_clearance",
            &[which],
        );
        assert_fails(
            toppath_sample_count(h.0, 1, 1000.0, &mut k),
            out_of_range,
            "toppath_sample_count",
            &[which],
        );
        assert_fails(
            toppath_sample(h.0, 1, 1000.0, 10, 6, &mut x, nul, nul, nul, nul, nul, nul),
            out_of_range,
            "toppath_sample",
            &[which],
        );
    }
}

#[test]
fn sampling_checks_rates_and_buffer_sizes() {
    let h = from_string(UR5);
    solve(&h);
    let t_end = duration(&h, 0);
    let mut count = 0;
    unsafe {
        assert_eq!(
            toppath_sample_count(h.0, 0, 100.0, &mut count),
            ToppathCode::Ok
        )
    };
    assert_eq!(
        count,
        (t_end * 100.0).floor() as usize + 2,
        "T = {t_end} is not a multiple of 10 ms"
    );
    let invalid = ToppathCode::InvalidArgument;
    let mut k = 0;
    unsafe {
        for rate in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert_fails(
                toppath_sample_count(h.0, 0, rate, &mut k),
                invalid,
                "toppath_sample_count",
                &["positive finite"],
            );
        }
        assert_fails(
            toppath_sample_count(h.0, 0, 1e12, &mut k),
            invalid,
            "toppath_sample_count",
            &["exceed the limit of 10000000"],
        );
    }
    let nul: *mut f64 = ptr::null_mut();
    // One row more than needed: the extra row is left as it was.
    let rows = count + 1;
    let mut t = vec![-7.0; rows];
    let mut tau = vec![-7.0; rows * 6];
    let sample = |rows: usize, joints: usize, t: &mut [f64], tau: *mut f64| unsafe {
        toppath_sample(
            h.0,
            0,
            100.0,
            rows,
            joints,
            t.as_mut_ptr(),
            nul,
            nul,
            nul,
            nul,
            nul,
            tau,
        )
    };
    assert_eq!(sample(rows, 6, &mut t, tau.as_mut_ptr()), ToppathCode::Ok);
    assert_eq!(t[0], 0.0);
    assert_eq!(t[count - 1], t_end);
    assert_eq!(t[count], -7.0);
    assert!(tau[..count * 6].iter().all(|v| *v != -7.0));
    assert!(tau[count * 6..].iter().all(|v| *v == -7.0));
    // Too few rows: nothing is written.
    let mut short = vec![-7.0; count - 1];
    assert_fails(
        sample(count - 1, 6, &mut short, nul),
        ToppathCode::BufferTooSmall,
        "toppath_sample",
        &[&format!("the motion has {count} samples")],
    );
    assert!(short.iter().all(|v| *v == -7.0));
    // Wrong row length, and sizes that overflow.
    assert_fails(
        sample(rows, 7, &mut t, nul),
        ToppathCode::SizeMismatch,
        "toppath_sample",
        &["joints = 7, but robot 0 has 6 joints"],
    );
    assert_fails(
        sample(usize::MAX, 6, &mut t, nul),
        ToppathCode::SizeMismatch,
        "toppath_sample",
        &["overflows"],
    );
    // Every array may be NULL.
    assert_eq!(
        unsafe { toppath_sample(h.0, 0, 100.0, count, 6, nul, nul, nul, nul, nul, nul, nul) },
        ToppathCode::Ok
    );
}

#[test]
fn infeasible_unavoidable_and_skipped_robots_are_statuses() {
    // Gravity above a torque limit: found before solving, toppath_solve fails.
    let h = from_file("tests/scenarios_broken/infeasible_torque_below_gravity.toml");
    unsafe {
        assert_fails(
            toppath_solve(h.0),
            ToppathCode::Infeasible,
            "toppath_solve",
            &["robot `panda`"],
        );
    }
    assert_eq!(status(&h), ToppathStatus::Infeasible);
    let mut x = 0.0;
    unsafe {
        assert_fails(
            toppath_robot_duration(h.0, 0, &mut x),
            ToppathCode::NotSolved,
            "toppath_robot_duration",
            &["the last toppath_solve failed"],
        );
    }

    // A static post on the path: solved to a status, without a motion.
    let h = from_file("tests/scenario_files/two_link_post.toml");
    solve(&h);
    assert_eq!(status(&h), ToppathStatus::CannotBeAvoided);
    assert_eq!(robot_status(&h, 0), ToppathStatus::CannotBeAvoided);
    let mut k = 0;
    unsafe {
        assert_fails(
            toppath_robot_duration(h.0, 0, &mut x),
            ToppathCode::NoMotion,
            "toppath_robot_duration",
            &["robot `arm` has no motion: CannotBeAvoided"],
        );
        assert!(x.is_nan(), "no motion: T is NaN");
        assert_fails(
            toppath_robot_min_clearance(h.0, 0, &mut x),
            ToppathCode::NoMotion,
            "toppath_robot_min_clearance",
            &["no motion"],
        );
        assert_fails(
            toppath_sample_count(h.0, 0, 1000.0, &mut k),
            ToppathCode::NoMotion,
            "toppath_sample_count",
            &["no motion"],
        );
        assert_eq!(toppath_robot_iterations(h.0, 0, &mut k), ToppathCode::Ok);
    }

    // The robot behind it is skipped; the scenario's status is the most severe one.
    let h = from_file("tests/scenario_files/skipped_behind_unavoidable.toml");
    solve(&h);
    assert_eq!(robot_status(&h, 0), ToppathStatus::CannotBeAvoided);
    assert_eq!(robot_status(&h, 1), ToppathStatus::Skipped);
    assert_eq!(status(&h), ToppathStatus::CannotBeAvoided);
}

#[test]
fn string_copies_check_their_buffers() {
    let h = from_string(UR5);
    let mut length = 99;
    unsafe {
        assert_eq!(
            toppath_robot_name(h.0, 0, ptr::null_mut(), 0, &mut length),
            ToppathCode::Ok
        );
    }
    assert_eq!(length, 3);
    let mut exact = [b'x' as c_char; 4];
    unsafe {
        assert_eq!(
            toppath_robot_name(h.0, 0, exact.as_mut_ptr(), 4, &mut length),
            ToppathCode::Ok
        );
        assert_eq!(CStr::from_ptr(exact.as_ptr()).to_str().unwrap(), "ur5");
    }
    let mut small = [b'x' as c_char; 3];
    unsafe {
        assert_fails(
            toppath_robot_name(h.0, 0, small.as_mut_ptr(), 3, &mut length),
            ToppathCode::BufferTooSmall,
            "toppath_robot_name",
            &["4 bytes are needed"],
        );
    }
    assert_eq!(small[0], 0, "a too small buffer holds an empty string");
    assert_eq!(length, 3);
}

#[test]
fn the_last_error_is_per_thread_and_cut_at_character_boundaries() {
    toppath_clear_last_error();
    assert_eq!(toppath_last_error_code(), ToppathCode::Ok);
    assert_eq!(last_error(), "");
    let missing = c("/nonexistent/größe.toml");
    let mut p = ptr::null_mut();
    unsafe { toppath_problem_from_file(missing.as_ptr(), &mut p) };
    let message = last_error();
    assert!(message.contains("größe"), "{message}");
    // Cut inside `ö` (2 bytes): the copy stops before it and stays UTF-8.
    let cut_at = message.find('ö').unwrap() + 1;
    let mut buffer = vec![b'x'; cut_at + 1];
    let full = unsafe { toppath_last_error_message(buffer.as_mut_ptr().cast(), buffer.len()) };
    assert_eq!(full, message.len());
    let copy = CStr::from_bytes_until_nul(&buffer)
        .unwrap()
        .to_str()
        .unwrap();
    assert_eq!(copy, &message[..cut_at - 1]);
    // A buffer of one byte gets the NUL alone.
    let mut one = [b'x' as c_char];
    assert_eq!(
        unsafe { toppath_last_error_message(one.as_mut_ptr(), 1) },
        message.len()
    );
    assert_eq!(one[0], 0);
    // A successful call keeps the message; another thread has its own.
    let h = from_string(UR5);
    drop(h);
    assert_eq!(last_error(), message);
    std::thread::spawn(|| {
        assert_eq!(toppath_last_error_code(), ToppathCode::Ok);
        assert_eq!(last_error(), "");
    })
    .join()
    .unwrap();
    toppath_clear_last_error();
    assert_eq!(last_error(), "");
}

#[test]
fn a_handle_can_be_solved_on_another_thread() {
    // The handle's content may move between threads (the raw pointer itself is not Send).
    fn send<T: Send>() {}
    send::<ToppathProblem>();
    let h = SendHandle(from_string(UR5));
    let h = std::thread::spawn(move || {
        let h = h;
        solve(&h.0);
        h
    })
    .join()
    .unwrap();
    assert_eq!(status(&h.0), ToppathStatus::Certified);
}

#[test]
fn codes_statuses_and_the_version_have_names() {
    let name = |p: *const c_char| unsafe { CStr::from_ptr(p).to_str().unwrap() };
    assert_eq!(name(toppath_code_name(0)), "TOPPATH_CODE_OK");
    assert_eq!(
        name(toppath_code_name(ToppathCode::NotSolved as i32)),
        "TOPPATH_CODE_NOT_SOLVED"
    );
    assert_eq!(
        name(toppath_code_name(ToppathCode::Internal as i32)),
        "TOPPATH_CODE_INTERNAL"
    );
    assert_eq!(name(toppath_code_name(15)), "unknown");
    assert_eq!(name(toppath_code_name(-1)), "unknown");
    assert_eq!(name(toppath_status_name(0)), "TOPPATH_STATUS_CERTIFIED");
    assert_eq!(
        name(toppath_status_name(ToppathStatus::Skipped as i32)),
        "TOPPATH_STATUS_SKIPPED"
    );
    assert_eq!(name(toppath_status_name(7)), "unknown");
    assert_eq!(name(toppath_version()), env!("CARGO_PKG_VERSION"));
}
