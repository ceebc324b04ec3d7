//! Resource names as files: `package://` through given folders and `ROS_PACKAGE_PATH` (a
//! folder named like the package, or a `package.xml` that declares it), `file://`, relative and
//! absolute names, and the errors that name the package and every folder looked in; then the
//! same through a scenario file (`package_dirs`) and the CLI (`ROS_PACKAGE_PATH`, the check's
//! report of each mesh and of a name that leaves its package).

use std::path::{Path, PathBuf};
use std::process::Command;

use toppath::mesh::{PackagePaths, ResolveError};
use toppath::scenario::{MeshOwner, Scenario};

/// A package tree in a temporary folder:
/// `share/plain_pkg/meshes/link.obj` (found by its folder name) and
/// `src/folder_name/package.xml` declaring `declared_pkg`, with `meshes/link.obj`.
struct Tree(PathBuf);

impl Tree {
    fn new(tag: &str) -> Self {
        let root =
            std::env::temp_dir().join(format!("toppath-packages-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        let link = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/meshes/link.obj");
        for dir in ["share/plain_pkg/meshes", "src/folder_name/meshes"] {
            std::fs::create_dir_all(root.join(dir)).unwrap();
            std::fs::copy(&link, root.join(dir).join("link.obj")).unwrap();
        }
        std::fs::write(
            root.join("src/folder_name/package.xml"),
            "<?xml version=\"1.0\"?>\n<package format=\"3\">\n  <name> declared_pkg </name>\n  \
             <version>1.0.0</version>\n</package>\n",
        )
        .unwrap();
        std::fs::write(
            root.join("share/outside.obj"),
            std::fs::read(&link).unwrap(),
        )
        .unwrap();
        Self(root)
    }

    fn at(&self, rel: &str) -> PathBuf {
        self.0.join(rel)
    }
}

impl Drop for Tree {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

#[test]
fn packages_are_found_by_folder_name_and_by_package_xml() {
    let tree = Tree::new("find");
    let paths = PackagePaths::new(vec![tree.at("share"), tree.at("src")]);
    let plain = paths
        .resolve("package://plain_pkg/meshes/link.obj", None)
        .unwrap();
    assert_eq!(plain.path, tree.at("share/plain_pkg/meshes/link.obj"));
    assert!(!plain.outside_package());
    let declared = paths
        .resolve("package://declared_pkg/meshes/link.obj", None)
        .unwrap();
    assert_eq!(declared.path, tree.at("src/folder_name/meshes/link.obj"));
    // a search folder that is the package itself
    let itself = PackagePaths::new(vec![tree.at("src/folder_name")]);
    assert_eq!(
        itself.find_package("declared_pkg"),
        Some(tree.at("src/folder_name"))
    );
}

#[test]
fn ros_package_path_comes_after_the_given_folders() {
    let tree = Tree::new("ros");
    let value = format!(
        "{}::{}",
        tree.at("src").display(),
        tree.at("share").display()
    );
    let from_ros = PackagePaths::new(vec![]).with_ros_package_path_value(&value);
    assert_eq!(
        from_ros.folders().cloned().collect::<Vec<_>>(),
        vec![tree.at("src"), tree.at("share")],
        "empty entries are skipped"
    );
    assert!(from_ros
        .resolve("package://plain_pkg/meshes/link.obj", None)
        .is_ok());
    // the given folder wins over ROS_PACKAGE_PATH
    std::fs::create_dir_all(tree.at("given/plain_pkg/meshes")).unwrap();
    std::fs::copy(
        tree.at("share/plain_pkg/meshes/link.obj"),
        tree.at("given/plain_pkg/meshes/link.obj"),
    )
    .unwrap();
    let both = PackagePaths::new(vec![tree.at("given")]).with_ros_package_path_value(&value);
    let r = both
        .resolve("package://plain_pkg/meshes/link.obj", None)
        .unwrap();
    assert_eq!(r.path, tree.at("given/plain_pkg/meshes/link.obj"));
}

#[test]
fn a_missing_package_names_the_package_and_every_folder_looked_in() {
    let tree = Tree::new("missing");
    let paths = PackagePaths::new(vec![tree.at("share")])
        .with_ros_package_path_value(&tree.at("src").display().to_string());
    let e = paths
        .resolve("package://no_such_pkg/meshes/link.stl", None)
        .unwrap_err();
    match &e {
        ResolveError::PackageNotFound {
            package, looked_in, ..
        } => {
            assert_eq!(package, "no_such_pkg");
            assert_eq!(looked_in, &vec![tree.at("share"), tree.at("src")]);
        }
        other => panic!("{other:?}"),
    }
    let message = e.to_string();
    for needle in [
        "no_such_pkg",
        &tree.at("share").display().to_string(),
        &tree.at("src").display().to_string(),
        "ROS_PACKAGE_PATH",
        "package_dirs",
    ] {
        assert!(message.contains(needle), "`{needle}` missing in: {message}");
    }
    let none = PackagePaths::new(vec![]).resolve("package://p/x.stl", None);
    assert!(none
        .unwrap_err()
        .to_string()
        .contains("ROS_PACKAGE_PATH is not set"));
}

#[test]
fn file_names_relative_absolute_and_their_errors() {
    let tree = Tree::new("files");
    let paths = PackagePaths::new(vec![]);
    let base = tree.at("share/plain_pkg");
    let rel = paths.resolve("meshes/link.obj", Some(&base)).unwrap();
    assert_eq!(rel.path, tree.at("share/plain_pkg/meshes/link.obj"));
    assert_eq!(rel.package, None);
    let dotted = paths
        .resolve("./meshes/../meshes/link.obj", Some(&base))
        .unwrap();
    assert_eq!(dotted.path, rel.path, "lexically normalised");
    let absolute = tree.at("share/plain_pkg/meshes/link.obj");
    let uri = format!("file://{}", absolute.display());
    assert_eq!(paths.resolve(&uri, None).unwrap().path, absolute);
    assert_eq!(
        paths
            .resolve(&absolute.display().to_string(), None)
            .unwrap()
            .path,
        absolute
    );
    assert!(matches!(
        paths.resolve("meshes/link.obj", None),
        Err(ResolveError::NoBaseFolder { .. })
    ));
    assert!(matches!(
        paths.resolve("https://example.com/link.stl", Some(&base)),
        Err(ResolveError::Unsupported { .. })
    ));
    assert!(matches!(
        paths.resolve("", Some(&base)),
        Err(ResolveError::Unsupported { .. })
    ));
    assert!(matches!(
        paths.resolve("package://plain_pkg", Some(&base)),
        Err(ResolveError::Unsupported { .. })
    ));
    match paths.resolve("meshes/nothing.stl", Some(&base)) {
        Err(e @ ResolveError::Missing { .. }) => assert!(e.to_string().contains("nothing.stl")),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_name_that_climbs_out_of_its_package_is_flagged() {
    let tree = Tree::new("outside");
    let paths = PackagePaths::new(vec![tree.at("share")]);
    let r = paths
        .resolve("package://plain_pkg/../outside.obj", None)
        .unwrap();
    assert_eq!(r.path, tree.at("share/outside.obj"));
    assert!(r.outside_package());
}

/// A scenario with the builtin Panda whose end effector carries the link mesh (by
/// `package://`), and a mesh obstacle given by a relative path.
fn mesh_scenario(package_dirs: &str, body_file: &str) -> String {
    format!(
        r#"version = 1
{package_dirs}
[[robots]]
name = "panda"
builtin = "panda"
path.joint_line.start = [-0.9, 0.2, 0.0, -1.8, 0.0, 2.0, 0.785]
path.joint_line.end   = [ 0.9, 0.2, 0.0, -1.8, 0.0, 2.0, 0.785]

[[robots.bodies]]
name = "mesh link"
frame = "panda_link7"
shape.mesh = {{ file = "{body_file}", max_faces = 12, scale = [0.5, 0.5, 0.5] }}

[[obstacles]]
name = "mesh block"
shape.mesh = {{ file = "share/plain_pkg/meshes/link.obj", max_faces = 8, pose = {{ xyz = [0.0, 0.0, -0.1] }} }}
motion.static = {{ xyz = [0.3, -0.6, 0.1] }}

[problem]
intervals = 20
"#
    )
}

#[test]
fn scenario_package_dirs_resolve_meshes_of_bodies_and_obstacles() {
    let tree = Tree::new("scenario");
    let text = mesh_scenario(
        "package_dirs = [\"src\"]",
        "package://declared_pkg/meshes/link.obj",
    );
    let scenario = Scenario::from_str(&text, &tree.0, "meshes.toml").unwrap();
    let meshes = scenario.meshes();
    assert_eq!(meshes.len(), 2);
    assert_eq!(
        meshes[0].owner,
        MeshOwner::RobotBody {
            robot: "panda".into(),
            body: "mesh link".into(),
            frame: "panda_link7".into()
        }
    );
    assert_eq!(
        meshes[0].summary.file.path,
        tree.at("src/folder_name/meshes/link.obj")
    );
    assert!(meshes[0].summary.faces <= 12);
    assert_eq!(meshes[0].summary.scale.x, 0.5);
    assert_eq!(
        meshes[1].owner,
        MeshOwner::Obstacle {
            name: "mesh block".into()
        }
    );
    assert!(meshes[1].summary.faces <= 8);
    assert!((meshes[1].origin.translation.z + 0.1).abs() < 1e-15);
    let body = &scenario.robots()[0].bodies()[0];
    assert!(body.parts()[0].num_faces() <= 12);
    // half the link's size: the body's vertices reach at most 0.5 * 0.31 m from the frame
    let reach = body.parts()[0]
        .vertices()
        .iter()
        .map(|v| v.norm())
        .fold(0.0, f64::max);
    assert!(reach < 0.5 * 0.32 + 0.02, "reach {reach}");
}

#[test]
fn scenario_mesh_errors_point_at_the_field() {
    let tree = Tree::new("scenario-errors");
    let text = mesh_scenario("", "package://declared_pkg/meshes/link.obj");
    let e = Scenario::from_str(&text, &tree.0, "meshes.toml").unwrap_err();
    let message = e.to_string();
    assert!(
        message.contains("robots[0].bodies[0].shape.mesh.file"),
        "{message}"
    );
    assert!(message.contains("declared_pkg"), "{message}");
    let text = mesh_scenario("package_dirs = [\"nowhere\"]", "x.obj");
    let message = Scenario::from_str(&text, &tree.0, "m.toml")
        .unwrap_err()
        .to_string();
    assert!(message.contains("package_dirs[0]"), "{message}");
    assert!(message.contains("is not a folder"), "{message}");
    let text = mesh_scenario("", "share/plain_pkg/meshes/link.obj")
        .replace("max_faces = 12", "max_faces = 3");
    let message = Scenario::from_str(&text, &tree.0, "m.toml")
        .unwrap_err()
        .to_string();
    assert!(message.contains("shape.mesh.max_faces"), "{message}");
}

fn toppath_check(dir: &Path, scenario: &str, ros_package_path: Option<&Path>) -> (i32, String) {
    let file = dir.join("scenario.toml");
    std::fs::write(&file, scenario).unwrap();
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_toppath"));
    cmd.arg("check").arg(&file).env_remove("ROS_PACKAGE_PATH");
    if let Some(p) = ros_package_path {
        cmd.env("ROS_PACKAGE_PATH", p);
    }
    let out = cmd.output().unwrap();
    let text =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    (out.status.code().unwrap_or(-1), text)
}

#[test]
fn the_cli_resolves_through_ros_package_path_and_reports_each_mesh() {
    let tree = Tree::new("cli");
    let scenario = mesh_scenario("", "package://declared_pkg/meshes/link.obj");
    let (code, text) = toppath_check(&tree.0, &scenario, None);
    assert_eq!(code, 2, "no package folder: invalid scenario\n{text}");
    assert!(text.contains("package `declared_pkg` not found"), "{text}");
    let (code, text) = toppath_check(&tree.0, &scenario, Some(&tree.at("src")));
    assert_eq!(code, 0, "{text}");
    assert!(text.contains("meshes (2):"), "{text}");
    assert!(
        text.contains(
            &tree
                .at("src/folder_name/meshes/link.obj")
                .display()
                .to_string()
        ),
        "{text}"
    );
    assert!(!text.contains("WARNING"), "{text}");
    let climbing = mesh_scenario("", "package://plain_pkg/../outside.obj");
    let (code, text) = toppath_check(&tree.0, &climbing, Some(&tree.at("share")));
    assert_eq!(code, 0, "{text}");
    assert!(
        text.contains("WARNING: outside its package's folder"),
        "{text}"
    );
}
