//! The broken-scenario suite: every file in tests/scenarios_broken/ is broken in one way and
//! must be rejected with its specific message (file, line, column, field path and reason), by
//! the library and by `toppath solve` with the right exit code, never with a panic and never
//! leaving a file in the output folder. A property test feeds mutated and random text to the
//! reader.

mod common;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;
use std::process::Command;

use proptest::prelude::*;
use toppath::scenario::{ErrorClass, Scenario, ScenarioError};

/// One broken file: exit code, location (0 = none), field path, message fragment.
struct Case {
    file: &'static str,
    code: i32,
    line: usize,
    column: usize,
    field: &'static str,
    fragment: &'static str,
}

const fn case(
    file: &'static str,
    code: i32,
    line: usize,
    column: usize,
    field: &'static str,
    fragment: &'static str,
) -> Case {
    Case {
        file,
        code,
        line,
        column,
        field,
        fragment,
    }
}

/// Exit codes of `toppath`.
const INPUT: i32 = 2;
const INFEASIBLE: i32 = 3;

const CASES: &[Case] = &[
    // TOML syntax.
    case(
        "syntax_unclosed_inline_table",
        INPUT,
        15,
        1,
        "",
        "expected `,`",
    ),
    case(
        "syntax_bad_number",
        INPUT,
        21,
        13,
        "",
        "string values must be quoted",
    ),
    case("syntax_duplicate_key", INPUT, 17, 1, "", "duplicate key"),
    case("syntax_missing_equals", INPUT, 6, 9, "", "expected `=`"),
    case(
        "not_utf8",
        INPUT,
        0,
        0,
        "",
        "stream did not contain valid UTF-8",
    ),
    // Types, unknown and missing fields.
    case(
        "type_string_for_number",
        INPUT,
        22,
        7,
        "problem.eps",
        "invalid type: string \"small\", expected f64",
    ),
    case(
        "type_short_vector",
        INPUT,
        13,
        23,
        "robots[0].bodies[0].shape.tube.from",
        "invalid length 2, expected an array of length 3",
    ),
    case(
        "type_bool_for_table",
        INPUT,
        3,
        11,
        "problem",
        "invalid type: boolean `true`, expected a table of problem settings",
    ),
    case(
        "unknown_field_top",
        INPUT,
        3,
        1,
        "colour",
        "unknown field `colour`",
    ),
    case(
        "unknown_field_robot",
        INPUT,
        7,
        1,
        "robots[0].base_lnk",
        "unknown field `base_lnk`",
    ),
    case(
        "unknown_field_motion",
        INPUT,
        18,
        66,
        "obstacles[0].motion.constant_velocity.velocity",
        "unexpected keys in table: velocity",
    ),
    case(
        "unknown_path_kind",
        INPUT,
        7,
        6,
        "robots[0].path.joint_curve",
        "unknown variant `joint_curve`",
    ),
    case(
        "unknown_builtin",
        INPUT,
        6,
        11,
        "robots[0].builtin",
        "unknown variant `kuka`, expected `panda` or `ur5`",
    ),
    case("missing_robots", INPUT, 1, 1, "", "missing field `robots`"),
    case(
        "missing_path",
        INPUT,
        4,
        1,
        "robots[0]",
        "missing field `path`",
    ),
    case(
        "missing_version",
        INPUT,
        1,
        1,
        "",
        "missing field `version`",
    ),
    case(
        "bad_version",
        INPUT,
        2,
        11,
        "version",
        "version 2 is not supported",
    ),
    // Robots.
    case(
        "missing_urdf_file",
        INPUT,
        6,
        8,
        "robots[0].urdf",
        "cannot read the URDF file",
    ),
    case(
        "both_builtin_and_urdf",
        INPUT,
        4,
        1,
        "robots[0]",
        "give exactly one of `builtin`",
    ),
    case(
        "unknown_tip_link",
        INPUT,
        7,
        12,
        "robots[0].tip_link",
        "link `panda_link9` (the tip link) is not a link",
    ),
    case(
        "tip_not_below_base",
        INPUT,
        8,
        12,
        "robots[0].tip_link",
        "tip link `panda_link3` is not below base link `panda_link7`",
    ),
    case(
        "duplicate_robot_name",
        INPUT,
        16,
        8,
        "robots[1].name",
        "robot name `panda` is used twice",
    ),
    case(
        "unknown_limit_joint",
        INPUT,
        7,
        34,
        "robots[0].limits.torque.panda_joint9",
        "no joint `panda_joint9` in the chain",
    ),
    case(
        "wrong_joint_count",
        INPUT,
        7,
        29,
        "robots[0].path.joint_line.start",
        "has 6 values, expected 7",
    ),
    case(
        "path_outside_position_limits",
        INPUT,
        7,
        1,
        "robots[0].path",
        "joint `panda_joint4` leaves its position limits",
    ),
    case(
        "unreachable_cartesian_line",
        INPUT,
        8,
        1,
        "robots[0].path.cartesian_line",
        "IK residual too large",
    ),
    // Bodies and obstacles.
    case(
        "unknown_body_frame",
        INPUT,
        12,
        9,
        "robots[0].bodies[0].frame",
        "no frame `gripper` in the model",
    ),
    case(
        "zero_length_tube",
        INPUT,
        13,
        45,
        "robots[0].bodies[0].shape.tube.to",
        "has length 0 m",
    ),
    case(
        "tube_length_overflow",
        INPUT,
        14,
        23,
        "robots[0].bodies[0].shape.tube.from",
        "tube length |p1 − p0| is inf, not a finite number",
    ),
    case(
        "negative_radius",
        INPUT,
        13,
        71,
        "robots[0].bodies[0].shape.tube.radius",
        "tube radius is -0.05",
    ),
    case(
        "urdf_collision_without_collision",
        INPUT,
        13,
        24,
        "robots[0].bodies[0].shape.urdf_collision",
        "has no <collision> element",
    ),
    case(
        "flat_hull",
        INPUT,
        17,
        25,
        "obstacles[0].shape.hull.points",
        "spans no volume",
    ),
    case(
        "obstacle_without_shape",
        INPUT,
        15,
        1,
        "obstacles[0]",
        "has neither `shape` nor `robot`",
    ),
    case(
        "waypoint_times_not_increasing",
        INPUT,
        18,
        41,
        "obstacles[0].motion.waypoints.times[2]",
        "times must be strictly increasing",
    ),
    case(
        "unknown_robot_reference",
        INPUT,
        25,
        9,
        "obstacles[1].robot",
        "no robot named `C`",
    ),
    case(
        "robot_obstacle_with_shape",
        INPUT,
        19,
        1,
        "obstacles[0].shape",
        "remove `shape`",
    ),
    case(
        "priority_cycle",
        INPUT,
        28,
        9,
        "obstacles[0].robot",
        "the priorities form a cycle",
    ),
    // Settings.
    case(
        "intervals_below_two",
        INPUT,
        21,
        13,
        "problem.intervals",
        "N = 1: at least 2 path intervals",
    ),
    case(
        "negative_eps",
        INPUT,
        22,
        7,
        "problem.eps",
        "eps -0.01 must be a finite number >= 0",
    ),
    case(
        "negative_pair_eps",
        INPUT,
        22,
        51,
        "problem.pairs[0].eps",
        "eps -0.5 must be",
    ),
    case(
        "zero_output_rate",
        INPUT,
        24,
        11,
        "output.rate_hz",
        "rate 0 must be a finite number > 0",
    ),
    case(
        "bad_print_level",
        INPUT,
        24,
        15,
        "solver.print_level",
        "20 must be between 0 and 12",
    ),
    // Well formed, but the problem has no solution (found before any NLP is solved).
    case(
        "infeasible_torque_below_gravity",
        INFEASIBLE,
        7,
        34,
        "robots[0].limits.torque.panda_joint2",
        "gravity alone needs",
    ),
];

fn dir() -> std::path::PathBuf {
    common::repo_path("tests/scenarios_broken")
}

/// The library's error for `file`: validation, then (for a valid file) the solve, which must
/// fail before any NLP.
fn library_error(file: &str) -> ScenarioError {
    let path = dir().join(format!("{file}.toml"));
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        Scenario::from_path(&path).and_then(|s| s.solve(&mut |_| {}).map(|_| ()))
    }))
    .unwrap_or_else(|_| panic!("{file}: the library panicked"));
    match outcome {
        Ok(()) => panic!("{file}: accepted and solved although it is broken"),
        Err(e) => e,
    }
}

#[test]
fn there_are_at_least_25_broken_files_and_each_has_a_case() {
    let mut files: Vec<String> = std::fs::read_dir(dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    files.sort();
    assert!(files.len() >= 25, "{} broken files", files.len());
    for f in &files {
        assert!(
            CASES.iter().any(|c| c.file == f),
            "tests/scenarios_broken/{f}.toml has no expected message"
        );
    }
    assert_eq!(files.len(), CASES.len(), "a case without its file");
}

#[test]
fn the_library_rejects_each_file_with_its_location_field_and_reason() {
    for c in CASES {
        let e = library_error(c.file);
        let text = e.to_string();
        println!("{}: {text}", c.file);
        assert!(text.contains(c.fragment), "{}: {text}", c.file);
        assert!(
            text.contains(&format!("{}.toml", c.file)),
            "{}: {text}",
            c.file
        );
        assert_eq!(e.exit_code(), c.code, "{}: {text}", c.file);
        let expected_class = if c.code == INFEASIBLE {
            ErrorClass::Infeasible
        } else {
            ErrorClass::Input
        };
        assert_eq!(e.class(), expected_class, "{}", c.file);
        if c.line > 0 {
            let loc = e
                .location()
                .unwrap_or_else(|| panic!("{}: no location", c.file));
            assert_eq!(
                (loc.line, loc.column),
                (c.line, c.column),
                "{}: {text}",
                c.file
            );
            assert_eq!(e.field(), Some(c.field), "{}: {text}", c.file);
        } else {
            assert!(matches!(e, ScenarioError::Read { .. }), "{}: {e:?}", c.file);
        }
    }
}

#[test]
fn the_cli_exits_with_the_code_and_message_and_writes_nothing() {
    let out_root = tempfile::tempdir().unwrap();
    for c in CASES {
        let out_dir = out_root.path().join(c.file);
        let output = Command::new(env!("CARGO_BIN_EXE_toppath"))
            .arg("solve")
            .arg(format!("{}.toml", c.file))
            .arg("-o")
            .arg(&out_dir)
            .current_dir(dir())
            .output()
            .expect("toppath runs");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(c.code), "{}: {stderr}", c.file);
        assert!(!stderr.contains("panicked"), "{}: {stderr}", c.file);
        assert!(stderr.contains(c.fragment), "{}: {stderr}", c.file);
        if c.line > 0 {
            let location = format!("{}.toml:{}:{}: ", c.file, c.line, c.column);
            assert!(stderr.contains(&location), "{}: {stderr}", c.file);
            if !c.field.is_empty() {
                assert!(
                    stderr.contains(&format!("{location}{}: ", c.field)),
                    "{}: {stderr}",
                    c.file
                );
            }
        }
        let left: Vec<_> = std::fs::read_dir(&out_dir)
            .map(|d| d.map(|e| e.unwrap().file_name()).collect())
            .unwrap_or_default();
        assert!(left.is_empty(), "{}: files left in -o: {left:?}", c.file);
        // `toppath check` gives the same code.
        let check = Command::new(env!("CARGO_BIN_EXE_toppath"))
            .args(["check", "--quiet"])
            .arg(format!("{}.toml", c.file))
            .current_dir(dir())
            .output()
            .expect("toppath runs");
        assert_eq!(check.status.code(), Some(c.code), "check {}", c.file);
    }
}

#[test]
fn a_missing_scenario_file_and_bad_arguments_exit_with_2() {
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_toppath"))
            .args(args)
            .output()
            .expect("toppath runs")
    };
    let missing = run(&["solve", "no/such/scenario.toml"]);
    assert_eq!(missing.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("cannot read the scenario file"));
    assert_eq!(run(&["solve"]).status.code(), Some(2));
    assert_eq!(run(&["frobnicate", "x.toml"]).status.code(), Some(2));
    let help = run(&["--help"]);
    assert_eq!(help.status.code(), Some(0));
    let text = String::from_utf8_lossy(&help.stdout);
    for code in [
        "0  solve",
        "2  invalid input",
        "3  infeasible",
        "4  solver failure",
    ] {
        assert!(
            text.contains(code),
            "--help lacks exit code `{code}`: {text}"
        );
    }
}

/// The box_conveyor scenario, the base of the mutations.
fn base_text() -> &'static str {
    static TEXT: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    TEXT.get_or_init(|| {
        std::fs::read_to_string(common::repo_path("scenarios/box_conveyor.toml")).unwrap()
    })
}

/// Reading `text` must end in `Ok` or a located error, never a panic.
fn read(text: &str) -> Result<(), TestCaseError> {
    let base = common::repo_path("scenarios");
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        Scenario::from_str(text, Path::new(&base), "mutated.toml")
    }));
    match outcome {
        Err(_) => Err(TestCaseError::fail(format!("panic on:\n{text}"))),
        Ok(Ok(_)) => Ok(()),
        Ok(Err(e)) => {
            let message = e.to_string();
            prop_assert!(!message.is_empty());
            if let Some(loc) = e.location() {
                prop_assert!(loc.line >= 1 && loc.column >= 1);
                prop_assert!(loc.line <= text.lines().count().max(1) + 1, "{message}");
            }
            Ok(())
        }
    }
}

#[derive(Debug, Clone)]
enum Mutation {
    DeleteByte(usize),
    ReplaceByte(usize, u8),
    InsertByte(usize, u8),
    DeleteLine(usize),
    DuplicateLine(usize),
    SwapLines(usize, usize),
    ReplaceNumber(usize, String),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let byte = prop_oneof![
        Just(b'['),
        Just(b']'),
        Just(b'{'),
        Just(b'}'),
        Just(b'='),
        Just(b'"'),
        Just(b','),
        Just(b'.'),
        Just(b'\n'),
        Just(b'-'),
        Just(b'0'),
        any::<u8>(),
    ];
    prop_oneof![
        any::<usize>().prop_map(Mutation::DeleteByte),
        (any::<usize>(), byte.clone()).prop_map(|(i, b)| Mutation::ReplaceByte(i, b)),
        (any::<usize>(), byte).prop_map(|(i, b)| Mutation::InsertByte(i, b)),
        any::<usize>().prop_map(Mutation::DeleteLine),
        any::<usize>().prop_map(Mutation::DuplicateLine),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        (
            any::<usize>(),
            prop_oneof![
                Just("-1".to_string()),
                Just("0".to_string()),
                Just("1e400".to_string()),
                Just("nan".to_string()),
                Just("-inf".to_string()),
                Just("1.5".to_string()),
                Just("99999999999999999999".to_string()),
                Just("\"x\"".to_string()),
                Just("[]".to_string()),
                Just("{}".to_string()),
            ]
        )
            .prop_map(|(i, v)| Mutation::ReplaceNumber(i, v)),
    ]
}

fn apply(text: &str, mutations: &[Mutation]) -> String {
    let mut bytes = text.as_bytes().to_vec();
    for m in mutations {
        let len = bytes.len().max(1);
        let mut lines: Vec<Vec<u8>> = bytes.split(|&b| b == b'\n').map(|l| l.to_vec()).collect();
        let nl = lines.len();
        match m {
            Mutation::DeleteByte(i) if !bytes.is_empty() => {
                bytes.remove(i % len);
            }
            Mutation::ReplaceByte(i, b) if !bytes.is_empty() => bytes[i % len] = *b,
            Mutation::InsertByte(i, b) => bytes.insert(i % (bytes.len() + 1), *b),
            Mutation::DeleteLine(i) => {
                lines.remove(i % nl);
                bytes = lines.join(&b'\n');
            }
            Mutation::DuplicateLine(i) => {
                let l = lines[i % nl].clone();
                lines.insert(i % nl, l);
                bytes = lines.join(&b'\n');
            }
            Mutation::SwapLines(a, b) => {
                lines.swap(a % nl, b % nl);
                bytes = lines.join(&b'\n');
            }
            Mutation::ReplaceNumber(i, v) => {
                // Replace the i-th number-looking token.
                let s = String::from_utf8_lossy(&bytes).into_owned();
                let starts: Vec<usize> = s
                    .char_indices()
                    .filter(|&(k, c)| {
                        c.is_ascii_digit()
                            && !s[..k].ends_with(|p: char| p.is_ascii_alphanumeric() || p == '.')
                    })
                    .map(|(k, _)| k)
                    .collect();
                if !starts.is_empty() {
                    let k = starts[i % starts.len()];
                    let end = s[k..]
                        .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e'))
                        .map_or(s.len(), |e| k + e);
                    bytes = format!("{}{v}{}", &s[..k], &s[end..]).into_bytes();
                }
            }
            _ => {}
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn mutated_box_conveyor_never_panics(mutations in proptest::collection::vec(mutation(), 1..6)) {
        read(&apply(base_text(), &mutations))?;
    }

    #[test]
    fn random_text_never_panics(text in "(\\PC|\\n|\\[|\\]|=|\"|\\{|\\}){0,200}") {
        read(&text)?;
    }

    #[test]
    fn random_lines_of_scenario_keys_never_panic(
        lines in proptest::collection::vec(
            prop_oneof![
                Just("version = 1"),
                Just("[[robots]]"),
                Just("name = \"a\""),
                Just("builtin = \"panda\""),
                Just("builtin = \"ur5\""),
                Just("path.joint_line = { start = [0, 0, 0, -1, 0, 1, 0], end = [1, 0, 0, -1, 0, 1, 0] }"),
                Just("[[robots.bodies]]"),
                Just("frame = \"panda_link7\""),
                Just("shape.box = { half_extents = [0.1, 0.1, 0.1] }"),
                Just("[[obstacles]]"),
                Just("robot = \"a\""),
                Just("motion.static = { xyz = [1, 0, 0] }"),
                Just("[problem]"),
                Just("intervals = 3"),
                Just("eps = 0.0"),
            ],
            0..16,
        )
    ) {
        read(&lines.join("\n"))?;
    }
}
