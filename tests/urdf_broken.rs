//! The malformed-URDF suite: every file in tests/urdf_broken/ is broken in one way and must be
//! rejected with its specific error (naming the link, joint or value), never with a panic.

mod common;

use std::panic::{catch_unwind, AssertUnwindSafe};
use toppath::robot::{JointRole, LinkRole, ModelElement, ModelError, RobotModel, UrdfOptions};

fn load(file: &str, base: &str, tip: &str) -> Result<RobotModel, ModelError> {
    let path = common::repo_path(&format!("tests/urdf_broken/{file}"));
    let options = UrdfOptions::new(base, tip);
    catch_unwind(AssertUnwindSafe(|| {
        RobotModel::from_urdf_file(&path, &options)
    }))
    .unwrap_or_else(|_| panic!("loading {file} panicked"))
}

fn err(file: &str) -> ModelError {
    match load(file, "base", "l2") {
        Ok(_) => panic!("{file} loaded although it is broken"),
        Err(e) => {
            let msg = e.to_string();
            assert!(msg.contains(file), "the message must name the file: {msg}");
            println!("{file}: {msg}");
            e
        }
    }
}

#[test]
fn the_reference_file_is_valid() {
    let m = load("valid_reference.urdf", "base", "l2").expect("the reference loads");
    assert_eq!(m.dof(), 2);
}

#[test]
fn every_broken_file_gets_its_specific_error() {
    use ModelError as E;
    let mut checked = 0;
    let mut case = |file: &str, ok: &dyn Fn(&ModelError) -> bool| {
        let e = err(file);
        assert!(ok(&e), "{file}: unexpected error {e:?}");
        checked += 1;
    };
    case(
        "missing_inertial.urdf",
        &|e| matches!(e, E::MissingInertial { link, joint, .. } if link == "l2" && joint == "j2"),
    );
    case(
        "zero_mass.urdf",
        &|e| matches!(e, E::NonPhysicalInertia { link, reason, .. } if link == "l2" && reason.contains("mass 0")),
    );
    case(
        "negative_mass.urdf",
        &|e| matches!(e, E::NonPhysicalInertia { link, reason, .. } if link == "l2" && reason.contains("negative")),
    );
    case(
        "inertia_not_positive_definite.urdf",
        &|e| matches!(e, E::NonPhysicalInertia { link, reason, .. } if link == "l2" && reason.contains("principal moment")),
    );
    case(
        "inertia_triangle.urdf",
        &|e| matches!(e, E::NonPhysicalInertia { link, reason, .. } if link == "l2" && reason.contains("triangle")),
    );
    case(
        "inertial_without_mass.urdf",
        &|e| matches!(e, E::NonPhysicalInertia { link, reason, .. } if link == "l2" && reason.contains("<mass>")),
    );
    case(
        "missing_limit.urdf",
        &|e| matches!(e, E::MissingLimit { joint, what, .. } if joint == "j2" && what.contains("<limit>")),
    );
    case(
        "missing_effort.urdf",
        &|e| matches!(e, E::MissingLimit { joint, what, .. } if joint == "j2" && what.contains("effort")),
    );
    case(
        "missing_velocity.urdf",
        &|e| matches!(e, E::MissingLimit { joint, what, .. } if joint == "j2" && what.contains("velocity")),
    );
    case(
        "missing_position_limits.urdf",
        &|e| matches!(e, E::MissingLimit { joint, what, .. } if joint == "j2" && what.contains("lower")),
    );
    case(
        "inverted_limits.urdf",
        &|e| matches!(e, E::InvalidLimit { joint, reason, .. } if joint == "j2" && reason.contains("above")),
    );
    case(
        "zero_velocity_limit.urdf",
        &|e| matches!(e, E::InvalidLimit { joint, reason, .. } if joint == "j2" && reason.contains("velocity")),
    );
    case(
        "unknown_parent_link.urdf",
        &|e| matches!(e, E::UnknownLink { link, role, .. } if link == "l9" && *role == LinkRole::ParentOf("j2".into())),
    );
    case(
        "two_parents.urdf",
        &|e| matches!(e, E::Loop { link, detail, .. } if link == "l2" && detail.contains("j3")),
    );
    case(
        "cycle.urdf",
        &|e| matches!(e, E::Loop { link, .. } if link == "l3" || link == "l4"),
    );
    case(
        "disconnected_link.urdf",
        &|e| matches!(e, E::Disconnected { link, root, .. } if link == "orphan" && root == "base"),
    );
    case(
        "nan_origin.urdf",
        &|e| matches!(e, E::NonFinite { element, field, value, .. } if *element == ModelElement::Joint("j2".into()) && field == "origin xyz" && value.is_nan()),
    );
    case(
        "infinite_inertia.urdf",
        &|e| matches!(e, E::NonFinite { element, field, value, .. } if *element == ModelElement::Link("l2".into()) && field == "inertia" && value.is_infinite()),
    );
    case(
        "zero_axis.urdf",
        &|e| matches!(e, E::BadAxis { joint, .. } if joint == "j2"),
    );
    case(
        "floating_joint.urdf",
        &|e| matches!(e, E::UnsupportedJoint { joint, kind, .. } if joint == "j2" && kind == "floating"),
    );
    case(
        "duplicate_link.urdf",
        &|e| matches!(e, E::DuplicateName { kind: "link", name, .. } if name == "l1"),
    );
    case("truncated_xml.urdf", &|e| matches!(e, E::Parse { .. }));
    case(
        "not_a_robot.urdf",
        &|e| matches!(e, E::Parse { reason, .. } if reason.contains("<robot>")),
    );
    assert!(checked >= 10);
    println!("{checked} broken files rejected with their specific errors");
}

#[test]
fn wrong_options_are_reported() {
    use ModelError as E;
    let e = load("valid_reference.urdf", "basis", "l2").unwrap_err();
    assert!(
        matches!(&e, E::UnknownLink { link, role, .. } if link == "basis" && *role == LinkRole::Base)
    );
    assert!(
        e.to_string().contains("link `basis` (the base link)"),
        "{e}"
    );
    let e = load("valid_reference.urdf", "l2", "l1").unwrap_err();
    assert!(matches!(&e, E::TipNotBelowBase { base, tip, .. } if base == "l2" && tip == "l1"));
    let e = load("valid_reference.urdf", "l2", "l2").unwrap_err();
    assert!(matches!(&e, E::NoMovingJoint { .. }));
    let e = load("does_not_exist.urdf", "base", "l2").unwrap_err();
    assert!(matches!(&e, E::Read { file, .. } if file.ends_with("does_not_exist.urdf")));
    let path = common::repo_path("tests/urdf_broken/valid_reference.urdf");
    let e = RobotModel::from_urdf_file(&path, &UrdfOptions::new("base", "l2").lock("j7", 0.0))
        .unwrap_err();
    assert!(
        matches!(&e, E::UnknownJoint { joint, role, .. } if joint == "j7" && *role == JointRole::Locked)
    );
    assert!(e.to_string().contains("named in the locked joints"), "{e}");
    let e = RobotModel::from_urdf_file(
        &path,
        &UrdfOptions::new("base", "l2").gravity(nalgebra::Vector3::new(0.0, f64::NAN, 0.0)),
    )
    .unwrap_err();
    assert!(
        matches!(&e, E::NonFinite { element, field, .. } if *element == ModelElement::Options && field == "gravity")
    );
    assert!(
        e.to_string()
            .contains("the options has the non-finite value NaN in gravity"),
        "{e}"
    );
}

#[test]
fn roles_and_elements_read_as_before() {
    // The messages of the typed roles and elements are the texts the errors always had.
    assert_eq!(LinkRole::Base.to_string(), "the base link");
    assert_eq!(LinkRole::Tip.to_string(), "the tip link");
    assert_eq!(
        LinkRole::ParentOf("j2".into()).to_string(),
        "the parent of joint `j2`"
    );
    assert_eq!(
        LinkRole::ChildOf("j2".into()).to_string(),
        "the child of joint `j2`"
    );
    assert_eq!(JointRole::Locked.to_string(), "locked joints");
    assert_eq!(JointRole::LimitOverride.to_string(), "limit overrides");
    assert_eq!(ModelElement::Link("l2".into()).to_string(), "link `l2`");
    assert_eq!(ModelElement::Joint("j2".into()).to_string(), "joint `j2`");
    assert_eq!(ModelElement::Options.to_string(), "the options");
    assert_eq!(
        ModelElement::LockedJoint("j1".into()).to_string(),
        "locked joint `j1`"
    );
    let path = common::repo_path("tests/urdf_broken/valid_reference.urdf");
    let e = RobotModel::from_urdf_file(
        &path,
        &UrdfOptions::new("base", "l2").limit_override("j9", Default::default()),
    )
    .unwrap_err();
    assert!(
        matches!(
            &e,
            ModelError::UnknownJoint {
                role: JointRole::LimitOverride,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(
        e.to_string()
            .ends_with("joint `j9` named in the limit overrides does not exist in the description"),
        "{e}"
    );
}

#[test]
fn a_missing_limit_can_be_supplied_by_an_override() {
    let path = common::repo_path("tests/urdf_broken/missing_effort.urdf");
    let m = RobotModel::from_urdf_file(
        &path,
        &UrdfOptions::new("base", "l2").limit_override(
            "j2",
            toppath::robot::LimitOverride {
                effort: Some(5.0),
                ..Default::default()
            },
        ),
    )
    .expect("the override supplies the effort limit");
    assert_eq!(m.joints()[1].limits().effort, 5.0);
}
