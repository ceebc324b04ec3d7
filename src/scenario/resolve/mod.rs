//! From the typed document to a validated [`Scenario`]: every check that can be made before
//! solving, each error at its field.
//!
//! One file per part of the format: [`names`] (scenario, robot, body and obstacle names),
//! [`robot`] (the model from URDF or a builtin, and the limits), [`path`] (joint and Cartesian
//! paths), [`shape`] (shapes and robot bodies, URDF collision elements), [`obstacle`]
//! (obstacles, motions, the solve order) and [`problem`] (the `[problem]` and `[solver]`
//! tables into settings, and the per-pair distances). This file holds the entry, the
//! document-wide steps and the helpers every part uses.

mod names;
mod obstacle;
mod path;
mod problem;
mod robot;
mod shape;

use std::cell::RefCell;
use std::path::Path;

use nalgebra::Vector3;
use serde::Deserialize;

use super::error::{ScenarioError, Source};
use super::file::{self, PoseEntry, ScenarioFile};
use super::settings::check;
use super::{MeshUse, OutputSettings, Scenario};
use crate::mesh::PackagePaths;
use crate::spatial::Pose;
use crate::topp::CheckSettings;

pub(crate) use names::{name_problem, MAX_NAME_LEN};
pub(crate) use obstacle::{ObstacleSource, ObstacleSpec};
pub(crate) use problem::PairOverride;

type R<T> = Result<T, ScenarioError>;

/// Reads scenario `text` (labelled `file`; relative URDF paths start at `base_dir`) into a
/// validated [`Scenario`], named `default_name` unless the file names it. The text is parsed
/// once: the same tree gives the spans of errors and the typed document.
pub(crate) fn resolve(text: &str, base_dir: &Path, file: &str, default_name: &str) -> R<Scenario> {
    // 1. Syntax, and the version before anything that a later version may have changed.
    let tree =
        toml::de::DeTable::parse(text).map_err(|e| Source::unparsed(text, file).parse_error(&e))?;
    let src = Source::with_doc(text, file, tree.clone());
    check_version(&src)?;
    // 2. Types, unknown and missing fields.
    let doc = ScenarioFile::deserialize(toml::de::Deserializer::from(tree))
        .map_err(|e| src.parse_error(&e))?;
    // 3. Values.
    let packages = package_paths(&src, base_dir, &doc.package_dirs)?;
    Resolver {
        src: &src,
        base_dir,
        packages,
        meshes: RefCell::default(),
    }
    .scenario(doc, default_name)
}

/// The scenario's `package_dirs` (relative to its folder; each must be a folder), then the
/// folders of `ROS_PACKAGE_PATH`.
fn package_paths(src: &Source<'_>, base_dir: &Path, dirs: &[String]) -> R<PackagePaths> {
    let mut given = Vec::with_capacity(dirs.len());
    for (i, d) in dirs.iter().enumerate() {
        let dir = base_dir.join(d);
        if !dir.is_dir() {
            return Err(src.invalid(
                &format!("package_dirs[{i}]"),
                format!(
                    "{} is not a folder (package_dirs are relative to the scenario's folder)",
                    dir.display()
                ),
            ));
        }
        given.push(dir);
    }
    Ok(PackagePaths::new(given).with_ros_package_path())
}

/// The file's `version`, if written, must be the one this toppath reads.
fn check_version(src: &Source<'_>) -> R<()> {
    let version = src.doc.as_ref().and_then(|d| {
        d.get_ref()
            .get("version")
            .map(|v| v.get_ref().as_integer().map(|i| i.as_str().to_string()))
    });
    if let Some(Some(v)) = version {
        if v.parse::<i64>().ok() != Some(file::VERSION) {
            return Err(src.invalid(
                "version",
                format!(
                    "version {v} is not supported: this toppath reads scenario files of version {}",
                    file::VERSION
                ),
            ));
        }
    }
    Ok(())
}

/// The validation of one document: the text (for error locations), the folder of its files,
/// the search folders of `package://` names, and the meshes read so far.
struct Resolver<'a> {
    src: &'a Source<'a>,
    base_dir: &'a Path,
    packages: PackagePaths,
    meshes: RefCell<Vec<MeshUse>>,
}

/// The first value of `values` that is NaN or infinite.
fn finite(values: &[f64]) -> Option<f64> {
    values.iter().copied().find(|v| !v.is_finite())
}

fn pose_of(p: &PoseEntry) -> Pose<f64> {
    if p.rpy == [0.0; 3] {
        Pose::from_translation(Vector3::from(p.xyz))
    } else {
        Pose::from_xyz_rpy(p.xyz, p.rpy)
    }
}

/// `names` quoted and separated by commas, for "... are `a`, `b`" messages.
fn list(names: impl IntoIterator<Item = impl AsRef<str>>) -> String {
    names
        .into_iter()
        .map(|n| format!("`{}`", n.as_ref()))
        .collect::<Vec<_>>()
        .join(", ")
}

impl Resolver<'_> {
    fn invalid(&self, field: &str, message: impl Into<String>) -> ScenarioError {
        self.src.invalid(field, message)
    }

    fn pose(&self, field: &str, p: &PoseEntry) -> R<Pose<f64>> {
        if let Some(v) = finite(&p.xyz).or(finite(&p.rpy)) {
            return Err(self.invalid(field, format!("{v} is not a finite number")));
        }
        Ok(pose_of(p))
    }

    fn positive(&self, field: &str, v: f64, what: &str) -> R<f64> {
        check::positive(v, what).map_err(|reason| self.invalid(field, reason))
    }

    fn non_negative(&self, field: &str, v: f64, what: &str) -> R<f64> {
        check::non_negative(v, what).map_err(|reason| self.invalid(field, reason))
    }

    fn scenario(&self, doc: ScenarioFile, default_name: &str) -> R<Scenario> {
        if doc.robots.is_empty() {
            return Err(self.invalid(
                "robots",
                "the scenario has no robot; add a [[robots]] entry",
            ));
        }
        self.scenario_and_robot_names(&doc)?;
        let robots = doc
            .robots
            .iter()
            .enumerate()
            .map(|(i, r)| self.robot(i, r))
            .collect::<R<Vec<_>>>()?;
        let obstacles = self.obstacles(&doc.obstacles, &robots)?;
        let order = self.order(&obstacles, &robots)?;
        let (eps, mut collision, mut free_space, pairs) =
            self.problem(&doc.problem, &doc.solver, &robots, &obstacles)?;
        let output = self.output(&doc.output)?;
        // Every row of a motion's CSV is a sample of its checks (limits and clearances): they
        // sample at the output rate where it is finer than their 1 kHz.
        let rate_hz = output.rate_hz.max(CheckSettings::default().rate_hz);
        collision.free_space.check.rate_hz = rate_hz;
        free_space.check.rate_hz = rate_hz;
        Ok(Scenario {
            name: doc.name.clone().unwrap_or_else(|| default_name.to_string()),
            file: self.src.file.to_string(),
            text: self.src.text.to_string(),
            robots,
            obstacles,
            pairs,
            order,
            eps,
            collision,
            free_space,
            output,
            meshes: self.meshes.take(),
        })
    }

    fn output(&self, o: &file::OutputEntry) -> R<OutputSettings> {
        let rate_hz = self.positive("output.rate_hz", o.rate_hz, "rate")?;
        if rate_hz > 100_000.0 {
            return Err(self.invalid(
                "output.rate_hz",
                format!("{rate_hz} Hz is above the largest supported rate 100000 Hz"),
            ));
        }
        if !(2..=12).contains(&o.scene_instants) {
            return Err(self.invalid(
                "output.scene_instants",
                format!("{} must be between 2 and 12", o.scene_instants),
            ));
        }
        Ok(OutputSettings {
            rate_hz,
            trajectory_csv: o.trajectory_csv,
            result_json: o.result_json,
            plots: o.plots,
            scene: o.scene,
            scene_instants: o.scene_instants as usize,
        })
    }
}
