//! Everything a C API caller reads after a solve, as bits: the scenario's status, per robot the
//! status, `T`, iterations, minimum clearance and the seven sampled arrays at 1 kHz, and the
//! result JSON without its wall-time fields. Two outcomes are equal only when every `f64` has
//! the same bits (compared through `to_bits`, so `NaN`s and signed zeros count too).
//!
//! Used by `tests/capi_threads.rs` and `examples/bench_threads.rs` (through `#[path]`): one
//! definition of "the same result" for the test and the benchmark; `tests/capi_replan.rs` takes
//! its handle and last error, and it and `tests/capi.rs` its `assert_fails`.

#![allow(dead_code)] // each user takes part of it

use std::ffi::{CStr, CString};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::ptr;

use toppath::capi::*;

/// The sampling rate of the compared trajectories (Hz).
pub const RATE_HZ: f64 = 1000.0;

/// The JSON fields that hold wall times (src/scenario/output.rs: the scenario's
/// `total_seconds`, each robot's `timings.solve_seconds` and `timings.total_seconds`, each
/// collision round's `solve_seconds`). Their values are replaced by `0` in the text before
/// outcomes are compared; every other byte of the JSON is compared. The text, not a parsed
/// value, is compared because serde_json prints the shortest string that reads back as the
/// same `f64` (so equal text is equal bits) but parses without the `float_roundtrip` feature
/// only to within an ulp.
pub const WALL_TIME_FIELDS: [&str; 2] = ["total_seconds", "solve_seconds"];

/// A handle that frees itself (`.0` is the raw handle for the C calls).
pub struct Handle(pub *mut ToppathProblem);

// SAFETY: the C API allows moving a handle to another thread (not sharing it: `Handle` is not
// `Sync`, and every method takes `&mut self` or `&self` on the owning thread).
unsafe impl Send for Handle {}

impl Drop for Handle {
    fn drop(&mut self) {
        unsafe { toppath_problem_destroy(self.0) }
    }
}

/// This thread's last error message.
pub fn last_error() -> String {
    unsafe {
        let n = toppath_last_error_message(ptr::null_mut(), 0);
        let mut buffer = vec![0u8; n + 1];
        toppath_last_error_message(buffer.as_mut_ptr().cast(), buffer.len());
        CStr::from_bytes_until_nul(&buffer)
            .unwrap()
            .to_string_lossy()
            .into_owned()
    }
}

/// Panics with the call's name and this thread's last error unless `code` is OK.
#[track_caller]
fn ok(code: ToppathCode, call: &str) {
    assert_eq!(code, ToppathCode::Ok, "{call}: {}", last_error());
}

/// `relative` under the repository root.
pub fn scenario_path(relative: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(relative)
}

impl Handle {
    /// `toppath_problem_from_file` on `relative` (from the repository root).
    pub fn open(relative: &str) -> Handle {
        let path = CString::new(scenario_path(relative).to_str().unwrap()).unwrap();
        let mut p = ptr::null_mut();
        ok(
            unsafe { toppath_problem_from_file(path.as_ptr(), &mut p) },
            "toppath_problem_from_file",
        );
        Handle(p)
    }

    /// `toppath_solve`.
    pub fn solve(&mut self) {
        ok(unsafe { toppath_solve(self.0) }, "toppath_solve");
    }

    /// The outcome of the last solve, read through the C API.
    pub fn outcome(&self) -> Outcome {
        let h = self.0;
        let mut status = ToppathStatus::SolverFailed;
        let mut count = 0;
        unsafe {
            ok(toppath_status(h, &mut status), "toppath_status");
            ok(toppath_robot_count(h, &mut count), "toppath_robot_count");
        }
        let robots = (0..count).map(|r| self.robot(r)).collect();
        let mut length = 0;
        ok(
            unsafe { toppath_result_json(h, ptr::null_mut(), 0, &mut length) },
            "toppath_result_json (length)",
        );
        let mut buffer = vec![0u8; length + 1];
        ok(
            unsafe {
                toppath_result_json(h, buffer.as_mut_ptr().cast(), buffer.len(), &mut length)
            },
            "toppath_result_json",
        );
        let text = CStr::from_bytes_until_nul(&buffer)
            .unwrap()
            .to_str()
            .unwrap();
        Outcome {
            status: status as i32,
            robots,
            json: mask_wall_times(text),
        }
    }

    fn robot(&self, r: usize) -> RobotOutcome {
        let h = self.0;
        let (mut status, mut duration, mut iterations, mut clearance) =
            (ToppathStatus::SolverFailed, 0.0, 0, 0.0);
        let (mut n, mut dof) = (0, 0);
        unsafe {
            ok(
                toppath_robot_status(h, r, &mut status),
                "toppath_robot_status",
            );
            ok(
                toppath_robot_duration(h, r, &mut duration),
                "toppath_robot_duration",
            );
            ok(
                toppath_robot_iterations(h, r, &mut iterations),
                "toppath_robot_iterations",
            );
            ok(
                toppath_robot_min_clearance(h, r, &mut clearance),
                "toppath_robot_min_clearance",
            );
            ok(
                toppath_sample_count(h, r, RATE_HZ, &mut n),
                "toppath_sample_count",
            );
            ok(toppath_robot_dof(h, r, &mut dof), "toppath_robot_dof");
        }
        let mut arrays: [Vec<f64>; 7] =
            std::array::from_fn(|k| vec![0.0; if k < 3 { n } else { n * dof }]);
        let [t, s, sdot, q, qdot, qddot, tau] = &mut arrays;
        ok(
            unsafe {
                toppath_sample(
                    h,
                    r,
                    RATE_HZ,
                    n,
                    dof,
                    t.as_mut_ptr(),
                    s.as_mut_ptr(),
                    sdot.as_mut_ptr(),
                    q.as_mut_ptr(),
                    qdot.as_mut_ptr(),
                    qddot.as_mut_ptr(),
                    tau.as_mut_ptr(),
                )
            },
            "toppath_sample",
        );
        RobotOutcome {
            status: status as i32,
            duration: duration.to_bits(),
            iterations,
            min_clearance: clearance.to_bits(),
            samples: arrays.map(|a| a.iter().map(|x| x.to_bits()).collect()),
        }
    }
}

/// `json` (serde_json's compact text) with the value of every [`WALL_TIME_FIELDS`] key
/// replaced by `0`.
pub fn mask_wall_times(json: &str) -> String {
    let mut text = json.to_string();
    for field in WALL_TIME_FIELDS {
        let key = format!("\"{field}\":");
        let mut from = 0;
        while let Some(at) = text[from..].find(&key) {
            let start = from + at + key.len();
            let len = text[start..]
                .find(|c: char| !(c.is_ascii_alphanumeric() || "+-.".contains(c)))
                .unwrap_or(text.len() - start);
            text.replace_range(start..start + len, "0");
            from = start + 1;
        }
    }
    text
}

/// One robot's results, every `f64` as its bits.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RobotOutcome {
    pub status: i32,
    pub duration: u64,
    pub iterations: usize,
    pub min_clearance: u64,
    /// `t`, `s`, `sdot`, `q`, `qdot`, `qddot`, `tau` of `toppath_sample` at [`RATE_HZ`].
    pub samples: [Vec<u64>; 7],
}

/// The names of [`RobotOutcome::samples`].
const SAMPLE_NAMES: [&str; 7] = ["t", "s", "sdot", "q", "qdot", "qddot", "tau"];

/// A whole solve's results.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Outcome {
    pub status: i32,
    pub robots: Vec<RobotOutcome>,
    /// `toppath_result_json` with the wall-time fields masked ([`mask_wall_times`]).
    pub json: String,
}

impl Outcome {
    /// `None` when `self` and `other` are equal bit for bit; otherwise every difference, by
    /// field (a JSON difference names its path, e.g. `robots[0].free_space.T`, which tells
    /// the phase: free space, collision rounds, check).
    pub fn differences(&self, other: &Outcome) -> Option<String> {
        let mut d = String::new();
        if self.status != other.status {
            let _ = writeln!(d, "status {} vs {}", self.status, other.status);
        }
        if self.robots.len() != other.robots.len() {
            let _ = writeln!(d, "{} vs {} robots", self.robots.len(), other.robots.len());
        }
        for (r, (a, b)) in self.robots.iter().zip(&other.robots).enumerate() {
            let bits = |x: u64| f64::from_bits(x);
            if a.status != b.status {
                let _ = writeln!(d, "robot {r}: status {} vs {}", a.status, b.status);
            }
            if a.duration != b.duration {
                let (x, y) = (bits(a.duration), bits(b.duration));
                let _ = writeln!(d, "robot {r}: T {x:e} vs {y:e} (diff {:e})", x - y);
            }
            if a.iterations != b.iterations {
                let _ = writeln!(
                    d,
                    "robot {r}: iterations {} vs {}",
                    a.iterations, b.iterations
                );
            }
            if a.min_clearance != b.min_clearance {
                let (x, y) = (bits(a.min_clearance), bits(b.min_clearance));
                let _ = writeln!(d, "robot {r}: min clearance {x:e} vs {y:e}");
            }
            for (k, name) in SAMPLE_NAMES.iter().enumerate() {
                let (x, y) = (&a.samples[k], &b.samples[k]);
                if x.len() != y.len() {
                    let _ = writeln!(d, "robot {r}: {name} has {} vs {} values", x.len(), y.len());
                } else if let Some(i) = x.iter().zip(y).position(|(p, q)| p != q) {
                    let n = x.iter().zip(y).filter(|(p, q)| p != q).count();
                    let _ = writeln!(
                        d,
                        "robot {r}: {name} differs at {n} of {} values, first [{i}]: {:e} vs {:e}",
                        x.len(),
                        bits(x[i]),
                        bits(y[i])
                    );
                }
            }
        }
        if self.json != other.json {
            let parse = |t: &str| serde_json::from_str::<serde_json::Value>(t).unwrap();
            let (a, b) = (parse(&self.json), parse(&other.json));
            let before = d.len();
            json_differences("", &a, &b, &mut d);
            if d.len() == before {
                let _ = writeln!(d, "json: texts differ in the last digits of a number");
            }
        }
        (!d.is_empty()).then_some(d)
    }
}

/// Appends the paths where `a` and `b` differ (at most 20 lines).
fn json_differences(path: &str, a: &serde_json::Value, b: &serde_json::Value, d: &mut String) {
    use serde_json::Value;
    if a == b || d.lines().count() >= 20 {
        return;
    }
    match (a, b) {
        (Value::Object(x), Value::Object(y)) if x.len() == y.len() => {
            for (key, value) in x {
                match y.get(key) {
                    Some(other) => json_differences(&format!("{path}.{key}"), value, other, d),
                    None => {
                        let _ = writeln!(d, "json {path}: key {key} missing");
                    }
                }
            }
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => {
            for (i, (p, q)) in x.iter().zip(y).enumerate() {
                json_differences(&format!("{path}[{i}]"), p, q, d);
            }
        }
        _ => {
            let _ = writeln!(d, "json {path}: {a} vs {b}");
        }
    }
}

/// Asserts that `code` is `expected` and that the last error starts with `function: ` and
/// contains every fragment.
#[track_caller]
pub fn assert_fails(code: ToppathCode, expected: ToppathCode, function: &str, fragments: &[&str]) {
    assert_eq!(code, expected, "{}", last_error());
    assert_eq!(toppath_last_error_code(), expected);
    let message = last_error();
    assert!(
        message.starts_with(&format!("{function}: ")),
        "`{message}` should start with `{function}: `"
    );
    for fragment in fragments {
        assert!(
            message.contains(fragment),
            "`{message}` should contain `{fragment}`"
        );
    }
}
