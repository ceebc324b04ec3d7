//! Outputs go only where the user chose, and no interface hands out an uncertified motion
//! unless the caller asks for it:
//! - a scenario `name` (the default output folder `out/NAME`) and robot names (file names) are
//!   plain names: traversal attempts (relative, absolute, `..` inside, NUL, very long) are
//!   rejected at their field before anything is solved or written;
//! - an uncertified motion is never `ROBOT.csv`: the CLI writes it only with
//!   `--keep-uncertified`, as `ROBOT.uncertified.csv`, and removes an earlier run's
//!   `ROBOT.csv`; `RobotResult::sample` and `toppath_sample` refuse it with their own error and
//!   code, the `_uncertified` variants give it;
//! - an obstacle that would be silently ignored (a robot as its own obstacle, an obstacle no
//!   robot can avoid) is rejected; progress lines never show NaN;
//! - an output that cannot be written is a typed `OutputError` naming the path, with the
//!   operating system's error as its source (CLI exit code 1), and leaves nothing behind.

mod common;

use std::ffi::CString;
use std::path::Path;
use std::process::{Command, Output};
use std::ptr;

use toppath::capi::*;
use toppath::scenario::{
    OutputError, ProgressEvent, RobotStatus, SampleError, Scenario, ScenarioError,
    UncertifiedMotions,
};

fn toppath_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_toppath"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the toppath binary runs")
}

/// The box_conveyor scenario text with `name = ...` replaced by `name_line` (TOML).
fn box_conveyor_named(name_line: &str) -> String {
    let text = std::fs::read_to_string(common::repo_path("scenarios/box_conveyor.toml")).unwrap();
    text.replace("name = \"box_conveyor\"", name_line)
}

/// Every file and folder below `dir`, relative, sorted.
fn tree(dir: &Path) -> Vec<String> {
    fn walk(root: &Path, dir: &Path, out: &mut Vec<String>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            out.push(path.strip_prefix(root).unwrap().display().to_string());
            if path.is_dir() {
                walk(root, &path, out);
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out);
    out.sort();
    out
}

#[test]
fn scenario_names_that_would_leave_the_output_folder_are_rejected_at_their_field() {
    let long = "n".repeat(300);
    let cases: [(&str, &str); 9] = [
        (r#"name = "../../x""#, "the path separator `/`"),
        (r#"name = "/tmp/x""#, "the path separator `/`"),
        (r#"name = "a/../b""#, "the path separator `/`"),
        (r#"name = "..""#, "its parent"),
        (r#"name = ".""#, "the folder itself"),
        (r#"name = "a\u0000b""#, "a NUL character"),
        (r#"name = "a\\b""#, "path separator"),
        (r#"name = """#, "name is empty"),
        (&format!(r#"name = "{long}""#), "at most 64"),
    ];
    for (line, fragment) in cases {
        let text = box_conveyor_named(line);
        let e = Scenario::from_str(&text, &common::repo(), "named.toml").unwrap_err();
        let message = e.to_string();
        // The name is on line 6 of box_conveyor.toml.
        assert!(
            message.starts_with("named.toml:6:") && message.contains(": name: scenario name"),
            "{line}: {message}"
        );
        assert!(message.contains(fragment), "{line}: {message}");
        assert!(matches!(e, ScenarioError::Invalid { .. }), "{line}: {e:?}");
        assert_eq!(e.exit_code(), 2);
    }
    // Plain names with dots are fine.
    let text = box_conveyor_named(r#"name = "box_conveyor.v2-final""#);
    let s = Scenario::from_str(&text, &common::repo(), "named.toml").unwrap();
    assert_eq!(s.name(), "box_conveyor.v2-final");
}

#[test]
fn toppath_solve_writes_nothing_anywhere_for_a_traversal_name() {
    let root = tempfile::tempdir().unwrap();
    let work = root.path().join("a").join("b");
    std::fs::create_dir_all(&work).unwrap();
    let absolute = root.path().join("escaped");
    for name in [
        "../../x".to_string(),
        format!("{}", absolute.display()),
        "x/../../y".to_string(),
    ] {
        let text = box_conveyor_named(&format!("name = {name:?}"));
        // The builtin robot needs no file next to the scenario.
        std::fs::write(work.join("s.toml"), text).unwrap();
        let out = toppath_in(&work, &["solve", "s.toml", "--quiet"]);
        assert_eq!(out.status.code(), Some(2), "{name}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains("s.toml:6:"), "{name}: {stderr}");
        assert_eq!(tree(root.path()), ["a", "a/b", "a/b/s.toml"], "{name}");
    }
}

#[test]
fn robot_names_are_plain_and_bounded() {
    for (name, fragment) in [
        ("../panda", "contains `.`"),
        ("pa/nda", "path separator"),
        (&"r".repeat(65)[..], "at most 64"),
    ] {
        let text = box_conveyor_named("").replace("name = \"panda\"", &format!("name = {name:?}"));
        let e = Scenario::from_str(&text, &common::repo(), "robot.toml").unwrap_err();
        let message = e.to_string();
        assert!(
            message.contains("robots[0].name: robot name") && message.contains(fragment),
            "{name}: {message}"
        );
    }
}

#[test]
fn the_default_name_of_a_file_is_a_plain_folder_name() {
    let text = box_conveyor_named("");
    for (label, expected) in [
        ("my scenario (v2).toml", "my_scenario__v2_"),
        ("..toml", "scenario"),
        ("dir/box.toml", "box"),
    ] {
        let s = Scenario::from_str(&text, &common::repo(), label).unwrap();
        assert_eq!(s.name(), expected, "{label}");
    }
}

/// box_conveyor with the box crawling (2 cm/s) where the free-space motion passes, so that no
/// slowed or delayed free-space motion keeps clear of it, and 3 Ipopt iterations: the
/// collision solve stops at the iteration limit, status `SolverFailed`, with a motion that is
/// not certified.
fn uncertified_text() -> String {
    let text = box_conveyor_named(r#"name = "uncertified""#).replace(
        "start = { xyz = [0.2, 0.15, 0.3] }, linear = [0.5, 0.0, 0.0]",
        "start = { xyz = [0.5, 0.15, 0.3] }, linear = [0.02, 0.0, 0.0]",
    );
    assert!(
        text.contains("linear = [0.02, 0.0, 0.0]"),
        "box_conveyor.toml changed"
    );
    text + "\n[solver]\nmax_iterations = 3\n"
}

#[test]
fn the_cli_never_writes_an_uncertified_motion_under_the_certified_name() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("u.toml"), uncertified_text()).unwrap();
    // A certified motion of an earlier run sits in the output folder.
    let out_dir = dir.path().join("out");
    std::fs::create_dir_all(&out_dir).unwrap();
    std::fs::write(out_dir.join("panda.csv"), "t,s\n0,0\n").unwrap();

    let out = toppath_in(dir.path(), &["solve", "u.toml", "-o", "out"]);
    assert_eq!(out.status.code(), Some(4), "{out:?}");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("--keep-uncertified"), "{stderr}");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("removed"), "{stdout}");
    let files = tree(&out_dir);
    assert!(!files.iter().any(|f| f.ends_with(".csv")), "{files:?}");
    for f in [
        "result.json",
        "scene.svg",
        "panda_sdot.svg",
        "panda_torques.svg",
    ] {
        assert!(files.iter().any(|x| x == f), "{f} missing: {files:?}");
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("result.json")).unwrap())
            .unwrap();
    assert_eq!(json["robots"][0]["certified"], false);
    assert!(json["robots"][0]["message"]
        .as_str()
        .unwrap()
        .contains("IterationLimit"));

    // Asked for, it is written under the marked name only.
    let out = toppath_in(
        dir.path(),
        &[
            "solve",
            "u.toml",
            "-o",
            "out",
            "--keep-uncertified",
            "--quiet",
        ],
    );
    assert_eq!(out.status.code(), Some(4));
    let files = tree(&out_dir);
    let csv: Vec<&String> = files.iter().filter(|f| f.ends_with(".csv")).collect();
    assert_eq!(csv, ["panda.uncertified.csv"]);
    let text = std::fs::read_to_string(out_dir.join("panda.uncertified.csv")).unwrap();
    assert!(text.lines().count() > 100);
}

#[test]
fn an_output_folder_that_cannot_be_created_is_an_output_error_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("a_file"), "").unwrap();
    std::fs::write(dir.path().join("u.toml"), uncertified_text()).unwrap();
    let s = Scenario::from_str(&uncertified_text(), &common::repo(), "u.toml").unwrap();
    let result = s.solve(&mut |_| {}).unwrap();
    let out = dir.path().join("a_file").join("out");
    let e = result
        .write_outputs(&out, UncertifiedMotions::Omit)
        .unwrap_err();
    assert!(matches!(e, OutputError::CreateFolder { .. }), "{e:?}");
    let message = e.to_string();
    assert!(
        message.starts_with("cannot create the output folder ")
            && message.contains(&out.display().to_string()),
        "{message}"
    );
    let source = std::error::Error::source(&e).expect("the I/O error is the source");
    assert!(
        source.downcast_ref::<std::io::Error>().is_some(),
        "{source:?}"
    );
    assert_eq!(e.exit_code(), 1);
    // The CLI prints it and exits with 1; nothing is written.
    let cli = toppath_in(
        dir.path(),
        &["solve", "u.toml", "-o", "a_file/out", "--quiet"],
    );
    assert_eq!(cli.status.code(), Some(1), "{cli:?}");
    let stderr = String::from_utf8_lossy(&cli.stderr);
    assert!(
        stderr.contains("error: cannot create the output folder a_file/out: "),
        "{stderr}"
    );
    assert_eq!(tree(dir.path()), ["a_file", "u.toml"]);
}

#[test]
fn the_rust_api_refuses_to_sample_an_uncertified_motion_unless_asked() {
    let s = Scenario::from_str(&uncertified_text(), &common::repo(), "u.toml").unwrap();
    let result = s.solve(&mut |_| {}).unwrap();
    let r = &result.robots[0];
    assert!(
        matches!(r.status, RobotStatus::SolverFailed(_)),
        "{:?}",
        r.status
    );
    assert!(r.has_motion());
    let e = r.sample(1000.0).unwrap_err();
    assert!(matches!(e, SampleError::NotCertified { .. }), "{e:?}");
    assert!(e.to_string().contains("not certified"), "{e}");
    assert!(matches!(
        r.joint_state_at(0.1),
        Err(SampleError::NotCertified { .. })
    ));
    let states = r.sample_uncertified(1000.0).unwrap();
    assert_eq!(states.len(), (r.duration * 1000.0).floor() as usize + 2);
    assert!(r.joint_state_at_uncertified(0.1).is_ok());
    // Files: no motion by default, the marked name on request.
    let names = |uncertified| -> Vec<String> {
        result
            .render_outputs(uncertified)
            .unwrap()
            .into_iter()
            .map(|(name, _)| name)
            .filter(|n| n.ends_with(".csv"))
            .collect()
    };
    assert!(names(UncertifiedMotions::Omit).is_empty());
    assert_eq!(
        names(UncertifiedMotions::WriteMarked),
        ["panda.uncertified.csv"]
    );
}

#[test]
fn the_c_api_refuses_to_sample_an_uncertified_motion_unless_asked() {
    let text = CString::new(uncertified_text()).unwrap();
    let base = CString::new(common::repo().to_str().unwrap()).unwrap();
    let label = CString::new("u.toml").unwrap();
    unsafe {
        let mut p: *mut ToppathProblem = ptr::null_mut();
        assert_eq!(
            toppath_problem_from_string(text.as_ptr(), base.as_ptr(), label.as_ptr(), &mut p),
            ToppathCode::Ok
        );
        assert_eq!(toppath_solve(p), ToppathCode::Ok);
        let mut status = ToppathStatus::Certified;
        assert_eq!(toppath_robot_status(p, 0, &mut status), ToppathCode::Ok);
        assert_eq!(status, ToppathStatus::SolverFailed);
        let mut n = 0usize;
        assert_eq!(toppath_sample_count(p, 0, 1000.0, &mut n), ToppathCode::Ok);
        let mut t = vec![f64::NAN; n];
        let mut q = vec![f64::NAN; n * 7];
        // `toppath_sample` and `toppath_sample_uncertified` take the same arguments.
        type Sample = unsafe extern "C" fn(
            *const ToppathProblem,
            usize,
            f64,
            usize,
            usize,
            *mut f64,
            *mut f64,
            *mut f64,
            *mut f64,
            *mut f64,
            *mut f64,
            *mut f64,
        ) -> ToppathCode;
        let sample = |f: Sample, t: &mut [f64], q: &mut [f64]| {
            let none = ptr::null_mut();
            f(
                p,
                0,
                1000.0,
                n,
                7,
                t.as_mut_ptr(),
                none,
                none,
                q.as_mut_ptr(),
                none,
                none,
                none,
            )
        };
        assert_eq!(
            sample(toppath_sample, &mut t, &mut q),
            ToppathCode::NotCertified
        );
        assert_eq!(toppath_last_error_code(), ToppathCode::NotCertified);
        assert!(t.iter().chain(&q).all(|x| x.is_nan()), "nothing written");
        assert_eq!(
            sample(toppath_sample_uncertified, &mut t, &mut q),
            ToppathCode::Ok
        );
        assert_eq!(t[0], 0.0);
        assert!(t.iter().chain(&q).all(|x| x.is_finite()));
        assert_eq!(
            std::ffi::CStr::from_ptr(toppath_code_name(ToppathCode::NotCertified as i32))
                .to_str()
                .unwrap(),
            "TOPPATH_CODE_NOT_CERTIFIED"
        );
        toppath_problem_destroy(p);
    }
}

#[test]
fn a_robot_cannot_be_its_own_obstacle() {
    let one_robot = box_conveyor_named("").replace(
        "[[obstacles]]\nname = \"box\"\nshape.box = { half_extents = [0.1, 0.1, 0.1] }\n\
         motion.constant_velocity = { start = { xyz = [0.2, 0.15, 0.3] }, linear = [0.5, 0.0, 0.0] }",
        "[[obstacles]]\nname = \"itself\"\nrobot = \"panda\"",
    );
    assert!(one_robot.contains("robot = \"panda\""));
    let e = Scenario::from_str(&one_robot, &common::repo(), "self.toml").unwrap_err();
    let message = e.to_string();
    assert!(
        message.contains("obstacles[0].robot") && message.contains("its own obstacle"),
        "{message}"
    );
    let explicit = one_robot.replace(
        "robot = \"panda\"",
        "robot = \"panda\"\napplies_to = [\"panda\"]",
    );
    let message = Scenario::from_str(&explicit, &common::repo(), "self.toml")
        .unwrap_err()
        .to_string();
    assert!(
        message.contains("obstacles[0].applies_to[0]") && message.contains("self-collision"),
        "{message}"
    );
    // An obstacle that no robot can avoid (no robot has bodies) is not silently dropped.
    let start = one_robot.find("[[robots.bodies]]").unwrap();
    let end = one_robot.find("[[obstacles]]").unwrap();
    let no_bodies = box_conveyor_named("");
    let no_bodies = no_bodies.replace(&one_robot[start..end], "");
    let message = Scenario::from_str(&no_bodies, &common::repo(), "nobodies.toml")
        .unwrap_err()
        .to_string();
    assert!(
        message.contains("obstacles[0]") && message.contains("concerns no robot"),
        "{message}"
    );
}

/// Every progress summary of a solve, as the CLI prints them.
fn summaries(s: &Scenario) -> Vec<String> {
    let mut lines = Vec::new();
    let _ = s.solve(&mut |e| {
        if let ProgressEvent::Finished { summary, .. } = e {
            lines.push(summary.clone());
        }
    });
    lines
}

#[test]
fn progress_lines_never_show_nan_or_empty_lists() {
    let unavoidable = Scenario::from_path(&common::repo_path(
        "tests/scenario_files/skipped_behind_unavoidable.toml",
    ))
    .unwrap();
    let uncertified = Scenario::from_str(&uncertified_text(), &common::repo(), "u.toml").unwrap();
    for s in [unavoidable, uncertified] {
        let lines = summaries(&s);
        assert!(lines.len() >= 2, "{lines:?}");
        for line in &lines {
            let lower = line.to_lowercase();
            assert!(
                !lower.contains("nan") && !lower.contains("inf ") && !line.contains("[]"),
                "{line}"
            );
            assert!(!line.ends_with(": ") && !line.contains("; ;"), "{line}");
        }
    }
}
