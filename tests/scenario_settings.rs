//! The validated setters of `Scenario` (used by the C API's options) against the scenario file:
//! each setter gives the settings that editing the value in the TOML text and resolving it
//! again gives, the same solve, and the same check as the file's value (a value out of range
//! is refused with the reason the file's value gets, naming the field, and changes nothing).

mod common;

use toppath::scenario::{ErrorClass, Scenario, ScenarioError, ScenarioSetting};

fn read(relative: &str) -> String {
    std::fs::read_to_string(common::repo_path(relative)).unwrap()
}

fn resolve(text: &str, folder: &str) -> Scenario {
    Scenario::from_str(text, &common::repo_path(folder), "edited.toml").unwrap()
}

/// `text` with line `old` (whole line) replaced by `new`, checked to occur once.
fn edit_line(text: &str, old: &str, new: &str) -> String {
    assert_eq!(
        text.lines().filter(|l| *l == old).count(),
        1,
        "`{old}` must be one line of the scenario"
    );
    text.lines()
        .map(|l| if l == old { new } else { l })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

/// Every settings accessor of the two scenarios agrees.
fn assert_same_settings(set: &Scenario, edited: &Scenario, what: &str) {
    assert_eq!(
        set.collision_settings(),
        edited.collision_settings(),
        "{what}: collision settings"
    );
    assert_eq!(
        set.free_space_settings(),
        edited.free_space_settings(),
        "{what}: free-space settings"
    );
    assert_eq!(set.eps(), edited.eps(), "{what}: eps");
    assert_eq!(set.output(), edited.output(), "{what}: output");
}

const BOX_CONVEYOR: &str = "scenarios/box_conveyor.toml";

#[test]
fn each_setter_equals_editing_the_file() {
    let text = read(BOX_CONVEYOR);
    let base = Scenario::from_str(&text, &common::repo_path("scenarios"), "edited.toml").unwrap();
    // (what, the setter applied, the edited file)
    type Setter = fn(&mut Scenario) -> Result<(), ScenarioError>;
    let solver = |key: &str| format!("{text}\n[solver]\n{key}\n");
    let cases: Vec<(&str, Setter, String)> = vec![
        (
            "intervals",
            |s| s.set_intervals(37),
            edit_line(&text, "intervals = 50", "intervals = 37"),
        ),
        (
            "eps",
            |s| s.set_eps(0.025),
            edit_line(&text, "eps = 0.01", "eps = 0.025"),
        ),
        (
            "gamma_t",
            |s| s.set_gamma_t(0.5),
            edit_line(&text, "gamma_t = 1.0", "gamma_t = 0.5"),
        ),
        (
            "gamma_e",
            |s| s.set_gamma_e(1e-3),
            edit_line(&text, "gamma_e = 0.0", "gamma_e = 1e-3"),
        ),
        (
            "max_iterations",
            |s| s.set_max_iterations(77),
            solver("max_iterations = 77"),
        ),
        (
            "print_level",
            |s| s.set_print_level(3),
            solver("print_level = 3"),
        ),
    ];
    for (what, setter, edited) in cases {
        let mut set = base.clone();
        setter(&mut set).unwrap();
        let edited = resolve(&edited, "scenarios");
        assert_same_settings(&set, &edited, what);
        assert_ne!(
            (set.collision_settings(), set.eps()),
            (base.collision_settings(), base.eps()),
            "{what}: the setter must change something"
        );
    }
}

#[test]
fn the_setters_solve_box_conveyor_as_the_edited_file() {
    let text = read(BOX_CONVEYOR);
    let mut set = resolve(&text, "scenarios");
    set.set_intervals(30).unwrap();
    set.set_eps(0.02).unwrap();
    set.set_gamma_t(0.5).unwrap();
    set.set_gamma_e(1e-6).unwrap();
    set.set_max_iterations(2000).unwrap();
    set.set_print_level(0).unwrap();
    let mut edited = edit_line(&text, "intervals = 50", "intervals = 30");
    edited = edit_line(&edited, "eps = 0.01", "eps = 0.02");
    edited = edit_line(&edited, "gamma_t = 1.0", "gamma_t = 0.5");
    edited = edit_line(&edited, "gamma_e = 0.0", "gamma_e = 1e-6");
    edited.push_str("\n[solver]\nmax_iterations = 2000\nprint_level = 0\n");
    let edited = resolve(&edited, "scenarios");
    assert_same_settings(&set, &edited, "all setters");
    let a = set.solve(&mut |_| {}).unwrap();
    let b = edited.solve(&mut |_| {}).unwrap();
    assert!(a.is_certified() && b.is_certified());
    for (ra, rb) in a.robots.iter().zip(&b.robots) {
        assert_eq!(ra.status, rb.status);
        assert_eq!(ra.duration.to_bits(), rb.duration.to_bits(), "T");
        assert_eq!(ra.iterations, rb.iterations);
        assert_eq!(ra.min_clearance().to_bits(), rb.min_clearance().to_bits());
    }
}

#[test]
fn set_eps_keeps_the_pairs_with_their_own_eps() {
    // two_link_post: the pair l2–post has eps = 0.02 in problem.pairs; the others take
    // problem.eps.
    let folder = "tests/scenario_files";
    let text = read(&format!("{folder}/two_link_post.toml"));
    let mut set = resolve(&text, folder);
    set.set_eps(0.03).unwrap();
    let edited = resolve(&edit_line(&text, "eps = 0.01", "eps = 0.03"), folder);
    assert_same_settings(&set, &edited, "eps");
    let pairs = |s: &Scenario| s.check(&mut |_| {}).unwrap().robots[0].pairs.clone();
    let (from_setter, from_file) = (pairs(&set), pairs(&edited));
    assert_eq!(from_setter, from_file);
    // Pair names are `BODY[part] – OBSTACLE[part]`.
    assert_eq!(from_setter.len(), 6, "{from_setter:?}");
    for (name, eps) in &from_setter {
        let own = name.starts_with("l2[") && name.contains("post");
        assert_eq!(*eps, if own { 0.02 } else { 0.03 }, "{name}");
    }
}

/// The reason of a file error (`Invalid` at the value's line) or of a setter error.
fn reason(e: &ScenarioError) -> &str {
    match e {
        ScenarioError::Invalid { message, .. } => message,
        ScenarioError::InvalidValue { reason, .. } => reason,
        other => panic!("not a value error: {other:?}"),
    }
}

#[test]
fn a_value_out_of_range_is_refused_as_in_the_file() {
    let text = read(BOX_CONVEYOR);
    let base = resolve(&text, "scenarios");
    type Setter = fn(&mut Scenario) -> Result<(), ScenarioError>;
    let solver = |key: &str| format!("{text}\n[solver]\n{key}\n");
    let cases: Vec<(ScenarioSetting, Setter, String)> = vec![
        (
            ScenarioSetting::Intervals,
            |s| s.set_intervals(1),
            edit_line(&text, "intervals = 50", "intervals = 1"),
        ),
        (
            ScenarioSetting::Intervals,
            |s| s.set_intervals(100_001),
            edit_line(&text, "intervals = 50", "intervals = 100001"),
        ),
        (
            ScenarioSetting::Eps,
            |s| s.set_eps(-0.01),
            edit_line(&text, "eps = 0.01", "eps = -0.01"),
        ),
        (
            ScenarioSetting::Eps,
            |s| s.set_eps(f64::NAN),
            edit_line(&text, "eps = 0.01", "eps = nan"),
        ),
        (
            ScenarioSetting::GammaT,
            |s| s.set_gamma_t(-1.0),
            edit_line(&text, "gamma_t = 1.0", "gamma_t = -1.0"),
        ),
        (
            ScenarioSetting::GammaE,
            |s| s.set_gamma_e(f64::INFINITY),
            edit_line(&text, "gamma_e = 0.0", "gamma_e = inf"),
        ),
        (
            ScenarioSetting::MaxIterations,
            |s| s.set_max_iterations(0),
            solver("max_iterations = 0"),
        ),
        (
            ScenarioSetting::PrintLevel,
            |s| s.set_print_level(13),
            solver("print_level = 13"),
        ),
        (
            ScenarioSetting::PrintLevel,
            |s| s.set_print_level(-1),
            solver("print_level = -1"),
        ),
    ];
    for (setting, setter, edited) in cases {
        let mut set = base.clone();
        let from_setter = setter(&mut set).unwrap_err();
        let from_file = Scenario::from_str(&edited, &common::repo_path("scenarios"), "edited.toml")
            .unwrap_err();
        assert!(
            matches!(&from_setter, ScenarioError::InvalidValue { setting: s, .. } if *s == setting),
            "{from_setter:?}"
        );
        assert_eq!(from_setter.class(), ErrorClass::Input);
        assert_eq!(from_setter.field(), Some(setting.field()));
        assert_eq!(from_setter.location(), None, "a caller's value has no line");
        assert_eq!(from_file.field(), Some(setting.field()));
        assert!(from_file.location().unwrap().line > 1, "{from_file}");
        assert_eq!(reason(&from_setter), reason(&from_file), "{setting}");
        assert_eq!(
            from_setter.to_string(),
            format!("{}: {}", setting.field(), reason(&from_file))
        );
        // Nothing changed.
        assert_same_settings(&set, &base, "refused");
    }
    // A size_t beyond the file's integers is refused with its own value.
    let mut set = base.clone();
    let e = set.set_intervals(usize::MAX).unwrap_err();
    assert!(
        e.to_string()
            .contains(&format!("N = {} is too large", usize::MAX)),
        "{e}"
    );
}
