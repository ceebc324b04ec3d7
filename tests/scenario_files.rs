//! The shipped scenario files load; `toppath solve` on scenarios/box_conveyor.toml gives the
//! same T, status and clearance as the Rust API on src/experiments/box_conveyor.rs; the outputs
//! exist and parse (JSON, CSV, well-formed SVG); the free-space scenarios and a two-robot
//! priority file solve and certify.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

use toppath::collision::{solve_collision, CollisionSettings, CollisionSolution};
use toppath::experiments::box_conveyor;
use toppath::geometry::distance;
use toppath::scenario::{RobotStatus, Scenario, UncertifiedMotions};

fn scenario(name: &str) -> PathBuf {
    common::repo_path(&format!("scenarios/{name}"))
}

fn toppath(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_toppath"))
        .args(args)
        .current_dir(common::repo())
        .output()
        .expect("the toppath binary runs")
}

/// One `toppath solve scenarios/box_conveyor.toml -o DIR --quiet` for all tests.
/// The folder is cargo's per-target scratch space, emptied first.
fn box_conveyor_run() -> &'static (PathBuf, Output) {
    static RUN: OnceLock<(PathBuf, Output)> = OnceLock::new();
    RUN.get_or_init(|| {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("scenario_files_box_conveyor");
        let _ = std::fs::remove_dir_all(&dir);
        let out = toppath(&[
            "solve",
            "scenarios/box_conveyor.toml",
            "-o",
            dir.to_str().unwrap(),
            "--quiet",
        ]);
        (dir, out)
    })
}

/// The Rust API on the built-in scenario with the same settings as the file (Table I row 1).
fn rust_reference() -> &'static CollisionSolution {
    static SOLUTION: OnceLock<CollisionSolution> = OnceLock::new();
    SOLUTION.get_or_init(|| {
        let model = box_conveyor::robot().unwrap();
        let settings = CollisionSettings {
            gamma_t: 1.0,
            gamma_e: 0.0,
            ..CollisionSettings::with_intervals(box_conveyor::INTERVALS)
        };
        solve_collision(
            &model,
            &box_conveyor::path(),
            &box_conveyor::limits(&model),
            &box_conveyor::scene(&model).unwrap(),
            &settings,
        )
        .unwrap()
    })
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn scenarios_and_results_can_move_between_threads() {
    fn send_sync<T: Send + Sync>() {}
    send_sync::<Scenario>();
    send_sync::<toppath::scenario::ScenarioResult>();
    send_sync::<toppath::scenario::ScenarioError>();
}

#[test]
fn the_shipped_scenarios_load() {
    let cases = [
        ("box_conveyor.toml", 7, 1, 1),
        ("free_space_cartesian.toml", 7, 0, 0),
        ("ur5_free_space.toml", 6, 0, 0),
    ];
    for (file, dof, bodies, obstacles) in cases {
        let s = Scenario::from_path(&scenario(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert_eq!(s.robots().len(), 1, "{file}");
        let r = &s.robots()[0];
        assert_eq!(r.model().dof(), dof, "{file}");
        assert_eq!(r.bodies().len(), bodies, "{file}");
        let check_obstacles = s
            .check(&mut |_| {})
            .unwrap_or_else(|e| panic!("{file}: {e}"));
        assert_eq!(
            check_obstacles.robots[0].obstacles.len(),
            obstacles,
            "{file}"
        );
        assert!(check_obstacles.robots[0].free_space_certified, "{file}");
    }
    // Every .toml under scenarios/ is one of the above or at least loads.
    for entry in std::fs::read_dir(common::repo_path("scenarios")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            Scenario::from_path(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        }
    }
}

#[test]
fn box_conveyor_file_matches_the_rust_scenario() {
    // Same model, path, limits, bodies and obstacles as src/experiments/box_conveyor.rs.
    let s = Scenario::from_path(&scenario("box_conveyor.toml")).unwrap();
    let model = box_conveyor::robot().unwrap();
    let r = &s.robots()[0];
    assert_eq!(**r.model(), model);
    assert_eq!(r.limits(), &box_conveyor::limits(&model));
    assert_eq!(s.eps(), box_conveyor::EPS);
    let reference = box_conveyor::scene(&model).unwrap();
    let tube = &r.bodies()[0].parts()[0];
    assert_eq!(tube.normals(), reference.bodies()[0].parts()[0].normals());
    assert_eq!(tube.offsets(), reference.bodies()[0].parts()[0].offsets());
    assert_eq!(
        s.collision_settings().free_space.grid,
        toppath::topp::GridSpec::Uniform(box_conveyor::INTERVALS)
    );
}

#[test]
fn toppath_solve_on_box_conveyor_gives_the_rust_api_result() {
    let (dir, out) = box_conveyor_run();
    assert_eq!(
        out.status.code(),
        Some(0),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stdout.is_empty(), "--quiet prints nothing on stdout");
    assert!(out.stderr.is_empty(), "--quiet prints only errors");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("result.json")).unwrap()).unwrap();
    let robot = &json["robots"][0];
    let reference = rust_reference();
    assert!(reference.is_certified());
    assert_eq!(robot["status"], "Certified");
    assert_eq!(json["certified"], true);
    let t = robot["T"].as_f64().unwrap();
    assert!(
        rel(t, reference.duration) < 1e-9,
        "T {t} against {}",
        reference.duration
    );
    let clearance = robot["min_clearance"].as_f64().unwrap();
    assert!(
        rel(clearance, reference.min_clearance()) < 1e-9,
        "clearance {clearance} against {}",
        reference.min_clearance()
    );
    assert_eq!(
        robot["iterations"].as_u64().unwrap() as usize,
        reference.iterations
    );
    assert!((t - 1.558).abs() < 2e-3, "T = {t} (README: about 1.558 s)");
}

/// A small well-formedness check of an SVG document with the XML parser urdf-rs uses.
fn assert_svg(path: &Path) {
    let text = std::fs::read_to_string(path).unwrap();
    let root: xml::Element = text
        .parse()
        .unwrap_or_else(|e| panic!("{} is not well-formed XML: {e:?}", path.display()));
    assert_eq!(root.name, "svg", "{}", path.display());
    assert!(text.trim_end().ends_with("</svg>"), "{}", path.display());
    assert!(!text.contains("NaN"), "{}", path.display());
    fn count(e: &xml::Element) -> usize {
        1 + e
            .children
            .iter()
            .map(|c| match c {
                xml::Xml::ElementNode(el) => count(el),
                _ => 0,
            })
            .sum::<usize>()
    }
    assert!(count(&root) > 10, "{} draws almost nothing", path.display());
}

#[test]
fn the_outputs_exist_and_parse() {
    let (dir, out) = box_conveyor_run();
    assert_eq!(out.status.code(), Some(0));
    let d = dir.as_path();
    for name in [
        "result.json",
        "panda.csv",
        "panda_sdot.svg",
        "panda_torques.svg",
        "panda_clearance.svg",
        "scene.svg",
    ] {
        assert!(d.join(name).is_file(), "{name} is missing");
    }
    // No temporary file is left.
    for entry in std::fs::read_dir(d).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.starts_with('.'), "temporary file {name} left behind");
    }
    // JSON: the fields the README promises.
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("result.json")).unwrap()).unwrap();
    let robot = &json["robots"][0];
    for key in [
        "status",
        "T",
        "iterations",
        "timings",
        "min_clearance",
        "clearances",
        "worst_limit_excess",
        "limits",
        "solver",
        "free_space",
    ] {
        assert!(!robot[key].is_null(), "result.json lacks robots[0].{key}");
    }
    assert!(robot["worst_limit_excess"].as_f64().unwrap() <= 1e-4);
    assert_eq!(robot["clearances"][0]["eps"].as_f64(), Some(0.01));
    assert!(robot["timings"]["total_seconds"].as_f64().unwrap() > 0.0);
    let t = robot["T"].as_f64().unwrap();
    // CSV: header with units, one row per 1 ms tick (and the end), 3 + 4 n columns.
    let csv = std::fs::read_to_string(d.join("panda.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.len(), 3 + 4 * 7);
    assert_eq!(header[0], "t [s]");
    assert_eq!(header[3], "q_panda_joint1 [rad]");
    assert_eq!(header[3 + 21], "tau_panda_joint1 [N m]");
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    let ticks = (t * 1000.0).floor() as usize + 1;
    assert!(
        rows.len() == ticks || rows.len() == ticks + 1,
        "{} rows",
        rows.len()
    );
    assert!(rows.iter().all(|r| r.len() == header.len()));
    assert!(rows.windows(2).all(|w| w[1][0] > w[0][0]));
    assert!((rows.last().unwrap()[0] - t).abs() < 1e-6);
    assert!((rows.last().unwrap()[1] - 1.0).abs() < 1e-9);
    for name in [
        "panda_sdot.svg",
        "panda_torques.svg",
        "panda_clearance.svg",
        "scene.svg",
    ] {
        assert_svg(&d.join(name));
    }
}

#[test]
fn toppath_check_prints_the_model_and_the_intervals() {
    let out = toppath(&["check", "scenarios/box_conveyor.toml"]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("7 dof"), "{text}");
    assert!(text.contains("pairs: 1"), "{text}");
    assert!(text.contains("free space: T = 0.8751"), "{text}");
    assert!(text.contains("collision intervals"), "{text}");
    assert!(text.contains("s in [0.40, 0.90]"), "{text}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("[panda] free space"), "{err}");
}

/// `toppath … | head`: standard output and error closed before the program writes to them.
/// The solve still finishes, writes its files and reports through the exit code; no panic
/// (exit code 101).
#[test]
fn toppath_survives_closed_output_pipes() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("scenario_files_closed_pipes");
    let _ = std::fs::remove_dir_all(&dir);
    for args in [
        vec!["check", "scenarios/ur5_free_space.toml"],
        vec![
            "solve",
            "scenarios/ur5_free_space.toml",
            "-o",
            dir.to_str().unwrap(),
        ],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_toppath"))
            .args(&args)
            .current_dir(common::repo())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .expect("the toppath binary runs");
        // Close the reading ends: every write of the child fails with a broken pipe.
        drop(child.stdout.take());
        drop(child.stderr.take());
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(0), "toppath {args:?}");
    }
    assert!(dir.join("result.json").is_file());
}

#[test]
fn the_free_space_scenarios_solve_and_certify() {
    // The UR5 file through the CLI.
    let dir = tempfile::tempdir().unwrap();
    let out = toppath(&[
        "solve",
        "scenarios/ur5_free_space.toml",
        "-o",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("ur5: Certified"), "{stdout}");
    for name in [
        "ur5.csv",
        "ur5_sdot.svg",
        "ur5_torques.svg",
        "scene.svg",
        "result.json",
    ] {
        assert!(dir.path().join(name).is_file(), "{name}");
    }
    assert!(!dir.path().join("ur5_clearance.svg").exists());
    // The Cartesian file through the library.
    let s = Scenario::from_path(&scenario("free_space_cartesian.toml")).unwrap();
    let result = s.solve(&mut |_| {}).unwrap();
    assert!(result.is_certified());
    let r = &result.robots[0];
    assert!(!r.collision_problem);
    assert!(r.clearances.is_empty());
    // The TCP speed limit of the file is checked and holds.
    assert_eq!(r.check.cartesian_speed.len(), 1);
    assert!(r.check.cartesian_speed[0].relative_excess <= 1e-4);
    assert!(r.duration > 0.3 && r.duration < 3.0, "T = {}", r.duration);
    let dir = tempfile::tempdir().unwrap();
    let written = result
        .write_outputs(dir.path(), UncertifiedMotions::Omit)
        .unwrap();
    assert!(written.written.iter().any(|p| p.ends_with("panda.csv")));
}

#[test]
fn a_two_robot_priority_file_solves_b_around_a() {
    let path = common::repo_path("tests/scenario_files/two_pandas_priority.toml");
    let s = Scenario::from_path(&path).unwrap();
    assert_eq!(s.solve_order(), &[0, 1]);
    let mut iterations = 0;
    let result = s
        .solve(&mut |e| {
            if let toppath::scenario::ProgressEvent::Iteration { robot, .. } = e {
                assert_eq!(robot, "B", "only B has a collision solve");
                iterations += 1;
            }
        })
        .unwrap();
    let (a, b) = (&result.robots[0], &result.robots[1]);
    assert_eq!(a.status, RobotStatus::Certified);
    assert_eq!(b.status, RobotStatus::Certified, "{}", b.message);
    assert!(!a.collision_problem && b.collision_problem);
    assert!(iterations >= b.iterations);
    // A keeps its free-space motion; B gives way.
    assert_eq!(a.duration, a.free_space_duration);
    assert!(b.duration > b.free_space_duration + 1e-3);
    // Independent re-check: the two tubes at the same instants, every 0.5 ms.
    let tube_a = &s.robots()[0].bodies()[0];
    let tube_b = &s.robots()[1].bodies()[0];
    let mut data_a = toppath::algorithm::RobotData::new(a.model());
    let mut data_b = toppath::algorithm::RobotData::new(b.model());
    let t_end = a.duration.max(b.duration);
    let mut worst = f64::INFINITY;
    for k in 0..=(t_end / 5e-4) as usize {
        let t = k as f64 * 5e-4;
        let qa = a.joint_state_at(t).unwrap().q;
        let qb = b.joint_state_at(t).unwrap().q;
        let pa = tube_a.pose(a.model(), &mut data_a, qa.as_slice()).unwrap();
        let pb = tube_b.pose(b.model(), &mut data_b, qb.as_slice()).unwrap();
        let d = distance(&tube_a.parts()[0], &pa, &tube_b.parts()[0], &pb).distance;
        worst = worst.min(d);
    }
    // eps = 0.01 m, certification tolerance 1e-4 m, plus the 1 kHz sampling of A's motion.
    assert!(worst > 0.01 - 2e-4, "tubes come to {worst} m");
    // Without B giving way they would collide: at the free-space timing the pair overlaps.
    let check = s.check(&mut |_| {}).unwrap();
    assert!(check.robots[1].intervals[0].min_distance < 0.0);
}

#[test]
fn urdf_collision_bodies_pair_eps_and_an_unavoidable_post() {
    let path = common::repo_path("tests/scenario_files/two_link_post.toml");
    let s = Scenario::from_path(&path).unwrap();
    let r = &s.robots()[0];
    assert_eq!(r.model().dof(), 2);
    // l1: the URDF cylinder as a prism of 6 lateral faces and 2 caps; l2: a box and a sphere.
    assert_eq!(r.bodies()[0].parts().len(), 1);
    assert_eq!(r.bodies()[0].parts()[0].num_faces(), 8);
    assert_eq!(r.bodies()[1].parts().len(), 2);
    assert_eq!(r.bodies()[1].parts()[0].num_faces(), 6);
    let check = s.check(&mut |_| {}).unwrap();
    let pairs = &check.robots[0].pairs;
    assert_eq!(pairs.len(), 2 * 3);
    for (name, eps) in pairs {
        let expected = if name.starts_with("l2[") && name.contains("post") {
            0.02
        } else {
            0.01
        };
        assert_eq!(*eps, expected, "{name}");
    }
    // The post stands on l2's path: exit code 3, the result and the scene are written.
    let dir = tempfile::tempdir().unwrap();
    let out = toppath(&[
        "solve",
        "tests/scenario_files/two_link_post.toml",
        "-o",
        dir.path().to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(out.status.code(), Some(3));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("cannot be avoided"), "{stderr}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("result.json")).unwrap())
            .unwrap();
    assert_eq!(json["robots"][0]["status"], "CannotBeAvoided");
    assert_eq!(json["exit_code"], 3);
    assert!(json["robots"][0]["T"].is_null());
    assert_svg(&dir.path().join("scene.svg"));
    assert!(!dir.path().join("arm.csv").exists());
}

#[test]
fn the_readme_example_file_is_a_valid_scenario() {
    let readme = std::fs::read_to_string(common::repo_path("README.md")).unwrap();
    let section = readme
        .split("## Scenario files and the CLI")
        .nth(1)
        .expect("README has the scenario section");
    let block = section
        .split("```toml\n")
        .nth(1)
        .and_then(|b| b.split("```").next())
        .expect("the section has a toml block");
    let s =
        Scenario::from_str(block, &common::repo(), "README.md").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.robots()[0].bodies().len(), 1);
    assert_eq!(s.robots()[0].limits().velocity[0], 2.0);
    assert_eq!(s.collision_settings().backend.max_iterations(), 1000);
}

#[test]
fn a_robot_behind_an_uncertified_priority_robot_is_skipped() {
    // A cannot avoid a static post; B, which must avoid A's motion, is not solved.
    let s = Scenario::from_path(&common::repo_path(
        "tests/scenario_files/skipped_behind_unavoidable.toml",
    ))
    .unwrap();
    assert_eq!(s.solve_order(), &[0, 1]);
    let result = s.solve(&mut |_| {}).unwrap();
    assert_eq!(result.robots[0].status, RobotStatus::CannotBeAvoided);
    assert_eq!(result.robots[1].status, RobotStatus::Skipped);
    assert!(
        result.robots[1].message.contains("`A`"),
        "{}",
        result.robots[1].message
    );
    assert!(!result.is_certified());
    assert_eq!(result.exit_code(), 3);
    // Only the result and the scene are written: neither robot has a motion to export.
    let dir = tempfile::tempdir().unwrap();
    let written = result
        .write_outputs(dir.path(), UncertifiedMotions::Omit)
        .unwrap();
    let mut names: Vec<String> = written
        .written
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["result.json", "scene.svg"]);
}

#[test]
fn two_robots_file_gives_the_example_result() {
    use toppath::experiments::two_robots;
    let s = Scenario::from_path(&scenario("two_robots.toml")).unwrap();
    assert_eq!(s.solve_order(), &[0, 1]);
    let result = s.solve(&mut |_| {}).unwrap();
    assert!(result.is_certified());
    let variant = two_robots::Variant {
        priority: two_robots::Robot::A,
        use_intervals: true,
    };
    let example =
        two_robots::solve_variant(variant, &two_robots::collision_settings(&variant)).unwrap();
    let (a, b) = (&result.robots[0], &result.robots[1]);
    let rel = |x: f64, y: f64| (x - y).abs() / y.abs();
    assert!(rel(a.duration, example.leader.duration) < 1e-9);
    assert!(
        rel(b.duration, example.solution.duration) < 1e-9,
        "file T_B = {}, example T_B = {}",
        b.duration,
        example.solution.duration
    );
    assert_eq!(b.iterations, example.solution.iterations);
    assert!(
        (b.min_clearance() - example.solution.min_clearance()).abs() < 1e-9,
        "file {} vs example {}",
        b.min_clearance(),
        example.solution.min_clearance()
    );
    assert!(b.min_clearance() >= two_robots::EPS - 1e-4);
}
