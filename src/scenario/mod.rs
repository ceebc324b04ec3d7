//! Scenario files: a whole problem (robots, paths, limits, bodies, obstacles, settings and
//! outputs) in one versioned TOML document, validated completely before anything is solved.
//!
//! Data flow: [`Scenario::from_path`] / [`Scenario::from_str`] read the text ([`file`](mod@file) is the
//! format), check every value and build the models, paths, bodies and obstacles; errors name
//! the file, line, column and field ([`ScenarioError`]). The setters ([`Scenario::set_intervals`],
//! [`Scenario::set_eps`], ...) change a setting afterwards with the check the file's value gets
//! ([`ScenarioSetting`]). [`Scenario::solve`] solves every robot
//! in priority order (a robot whose motion another robot's obstacle follows is solved first):
//! free space ([`crate::topp::solve_free_space`]) when no obstacle concerns the robot,
//! Algorithm I ([`crate::collision::solve_collision_with`]) otherwise, reporting progress as
//! [`ProgressEvent`]s. The [`ScenarioResult`] holds per robot the status, `T`, iterations,
//! timings, clearances and the limit check with everything needed to sample the motion, and
//! [`ScenarioResult::write_outputs`] writes CSV, JSON and SVG files.
//!
//! # Example
//! ```
//! use std::path::Path;
//! use toppath::scenario::Scenario;
//! let text = r#"
//! version = 1
//! [[robots]]
//! name = "ur5"
//! builtin = "ur5"
//! path.joint_line.start = [0.0, -1.2, 1.2, -1.5, -1.5, 0.0]
//! path.joint_line.end   = [1.0, -1.0, 1.0, -1.5, -1.5, 0.5]
//! [problem]
//! intervals = 40
//! "#;
//! let scenario = Scenario::from_str(text, Path::new("."), "example.toml").unwrap();
//! let result = scenario.solve(&mut |_event| {}).unwrap();
//! assert!(result.is_certified());
//! assert!(result.robots[0].duration > 0.0);
//! ```
//!
//! Semantic checks made before solving, each naming its field: versions, robot and body names,
//! exactly one robot description, URDF files and links (base, tip, frames), joint names of
//! limits and locked joints, vector sizes against the chain, positive sizes, finite numbers,
//! joint paths inside the position limits, Cartesian paths reachable, obstacle shapes (tube
//! length, box extents, hull volume), motions (rotation, increasing times), `robot = "..."`
//! references (known robot, no cycle), `N ≥ 2`, `eps ≥ 0`, solver and output options.
//! Infeasible limits (gravity above the torque limit on the path) are found by
//! [`Scenario::solve`] and [`Scenario::check`] before any NLP is solved.

mod check;
mod error;
pub mod file;
mod output;
mod progress;
mod resolve;
mod result;
mod scene;
mod settings;
mod solve;
mod solve_error;

use std::path::Path;
use std::sync::Arc;

pub use check::{PairIntervals, RobotCheck, ScenarioCheck};
pub use error::{ErrorClass, Location, ScenarioError};
pub use output::{
    motion_file_name, uncertified_motion_file_name, OutputError, UncertifiedMotions, WrittenOutputs,
};
pub use progress::{format_ranges, Phase, ProgressEvent};
pub use result::{RobotResult, RobotStatus, SampleError, ScenarioResult};
pub use settings::{free_space_backend_for, ScenarioSetting};

use crate::collision::CollisionSettings;
use crate::geometry::RobotBody;
use crate::mesh::MeshSummary;
use crate::path::{CartesianPath, GeometricPath, JointLine, JointSpline, PathError, PathPoint};
use crate::robot::RobotModel;
use crate::spatial::Pose;
use crate::topp::{FreeSpaceSettings, Limits};

use resolve::{ObstacleSpec, PairOverride};

/// The name of a scenario without a `name` key: the file name without extension, with every
/// character that a scenario name may not have (see the `name` key) replaced by `_` and cut
/// to the longest name, or `scenario` when nothing usable is left (e.g. `..toml`).
fn default_name(file: &Path) -> String {
    let stem = file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name: String = stem
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.') {
                c
            } else {
                '_'
            }
        })
        .take(resolve::MAX_NAME_LEN)
        .collect();
    if resolve::name_problem(&name, true).is_none() {
        name
    } else {
        "scenario".to_string()
    }
}

/// The path of a robot of a scenario: one of the path kinds of [`crate::path`].
#[derive(Debug, Clone, PartialEq)]
pub enum ScenarioPath {
    /// `path.joint_line`.
    JointLine(JointLine),
    /// `path.joint_spline`.
    JointSpline(JointSpline),
    /// `path.cartesian_line` or `path.cartesian_polyline`.
    Cartesian(CartesianPath),
}

impl GeometricPath<f64> for ScenarioPath {
    fn dof(&self) -> usize {
        match self {
            ScenarioPath::JointLine(p) => GeometricPath::<f64>::dof(p),
            ScenarioPath::JointSpline(p) => GeometricPath::<f64>::dof(p),
            ScenarioPath::Cartesian(p) => GeometricPath::<f64>::dof(p),
        }
    }

    fn evaluate_into(&self, s: f64, out: &mut PathPoint<f64>) -> Result<(), PathError> {
        match self {
            ScenarioPath::JointLine(p) => p.evaluate_into(s, out),
            ScenarioPath::JointSpline(p) => p.evaluate_into(s, out),
            ScenarioPath::Cartesian(p) => p.evaluate_into(s, out),
        }
    }

    fn joint_travel(&self, s_a: f64, s_b: f64) -> Option<Vec<f64>> {
        match self {
            ScenarioPath::JointLine(p) => GeometricPath::<f64>::joint_travel(p, s_a, s_b),
            ScenarioPath::JointSpline(p) => GeometricPath::<f64>::joint_travel(p, s_a, s_b),
            ScenarioPath::Cartesian(p) => GeometricPath::<f64>::joint_travel(p, s_a, s_b),
        }
    }
}

/// Who carries a mesh of a scenario.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum MeshOwner {
    /// A robot body (a `shape.mesh`, or a `<mesh>` of its link's URDF collision elements).
    RobotBody {
        /// The robot's name.
        robot: String,
        /// The body's name.
        body: String,
        /// The frame (link) it is attached to.
        frame: String,
    },
    /// An obstacle's `shape.mesh`.
    Obstacle {
        /// The obstacle's name.
        name: String,
    },
}

/// A mesh file that became a collision polyhedron of a scenario: for reports (`toppath
/// check`) and for independent checks against the mesh itself.
#[derive(Debug, Clone)]
pub struct MeshUse {
    /// The scenario field that names it (`robots[0].bodies[1].shape`, `obstacles[0].shape`).
    pub field: String,
    /// The body or obstacle it belongs to.
    pub owner: MeshOwner,
    /// Placement of the mesh's coordinates in the owner's frame (`pose`, or the URDF
    /// collision element's `<origin>`).
    pub origin: Pose<f64>,
    /// The file, its scale, the polyhedron's face count and its excess over the mesh's hull.
    pub summary: MeshSummary,
}

impl std::fmt::Display for MeshUse {
    /// One line: owner, name, file, triangles, faces and excess; a warning when a
    /// `package://` name leaves its package's folder.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let m = &self.summary;
        match &self.owner {
            MeshOwner::RobotBody { robot, body, frame } => {
                write!(f, "robot `{robot}` body `{body}` ({frame})")?
            }
            MeshOwner::Obstacle { name } => write!(f, "obstacle `{name}`")?,
        }
        write!(
            f,
            ": {} -> {}: {} triangles, hull {} faces -> {} faces, Hausdorff {:.2} mm, volume \
             +{:.1} %",
            m.name,
            m.file.path.display(),
            m.triangles,
            m.hull_faces,
            m.faces,
            m.hausdorff * 1e3,
            m.volume_excess * 1e2
        )?;
        if let Some((root, true)) = &m.file.package {
            write!(
                f,
                " (WARNING: outside its package's folder {})",
                root.display()
            )?;
        }
        Ok(())
    }
}

/// One robot of a validated scenario.
#[derive(Debug, Clone)]
pub struct ScenarioRobot {
    name: String,
    model: Arc<RobotModel>,
    path: Arc<ScenarioPath>,
    limits: Limits,
    bodies: Vec<RobotBody>,
}

impl ScenarioRobot {
    /// The robot's name in the file.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The robot model (chain, base pose, gravity).
    pub fn model(&self) -> &Arc<RobotModel> {
        &self.model
    }
    /// The geometric path (size `n` = the model's dof).
    pub fn path(&self) -> &Arc<ScenarioPath> {
        &self.path
    }
    /// The limits after overrides.
    pub fn limits(&self) -> &Limits {
        &self.limits
    }
    /// The collision bodies.
    pub fn bodies(&self) -> &[RobotBody] {
        &self.bodies
    }
}

/// What `toppath solve` writes (the file's `[output]` table, validated).
#[derive(Debug, Clone, PartialEq)]
pub struct OutputSettings {
    /// Controller rate of the trajectory CSV (Hz). Default 1000.
    pub rate_hz: f64,
    /// Per robot `ROBOT.csv`. Default true.
    pub trajectory_csv: bool,
    /// `result.json`. Default true.
    pub result_json: bool,
    /// Per robot `ROBOT_sdot.svg`, `ROBOT_torques.svg`, `ROBOT_clearance.svg`. Default true.
    pub plots: bool,
    /// `scene.svg`. Default true.
    pub scene: bool,
    /// Instants drawn in `scene.svg`. Default 5.
    pub scene_instants: usize,
}

/// A validated scenario: models, paths, limits, bodies, obstacles and settings, ready to solve.
#[derive(Debug, Clone)]
pub struct Scenario {
    name: String,
    file: String,
    text: String,
    robots: Vec<ScenarioRobot>,
    obstacles: Vec<ObstacleSpec>,
    pairs: Vec<PairOverride>,
    order: Vec<usize>,
    eps: f64,
    collision: CollisionSettings,
    free_space: FreeSpaceSettings,
    output: OutputSettings,
    meshes: Vec<MeshUse>,
}

impl Scenario {
    /// Reads and validates the scenario file at `path` (relative paths inside it are relative
    /// to its folder; errors name `path` as given).
    ///
    /// # Errors
    /// [`ScenarioError::Read`], [`ScenarioError::Parse`], [`ScenarioError::Invalid`].
    pub fn from_path(path: &Path) -> Result<Scenario, ScenarioError> {
        let label = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Read {
            file: label.clone(),
            reason: e.to_string(),
        })?;
        let base_dir = path.parent().unwrap_or(Path::new("."));
        resolve::resolve(&text, base_dir, &label, &default_name(path))
    }

    /// Validates scenario `text`; relative file names in it (URDF files) are relative to
    /// `base_dir`, and errors name the file `file_label`.
    ///
    /// # Errors
    /// [`ScenarioError::Parse`] (TOML syntax, types, unknown or missing fields),
    /// [`ScenarioError::Invalid`] (values, including a URDF file that cannot be read, reported
    /// at its `urdf` field).
    pub fn from_str(
        text: &str,
        base_dir: &Path,
        file_label: &str,
    ) -> Result<Scenario, ScenarioError> {
        resolve::resolve(
            text,
            base_dir,
            file_label,
            &default_name(Path::new(file_label)),
        )
    }

    /// The scenario's name: the file's `name` (ASCII letters, digits, `_`, `-`, `.`; not `.` or
    /// `..`; at most 64 characters: it is the CLI's default output folder `out/NAME`), or the
    /// file name without extension with other characters replaced by `_`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The file label errors and reports use.
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The robots, in file order.
    pub fn robots(&self) -> &[ScenarioRobot] {
        &self.robots
    }

    /// Robot indices in the order they are solved (priority first).
    pub fn solve_order(&self) -> &[usize] {
        &self.order
    }

    /// The default minimal distance of every pair (m).
    pub fn eps(&self) -> f64 {
        self.eps
    }

    /// The settings of collision solves (grid, weights, speeds, intervals, Ipopt).
    pub fn collision_settings(&self) -> &CollisionSettings {
        &self.collision
    }

    /// The settings of free-space solves (grid, speeds, Ipopt).
    pub fn free_space_settings(&self) -> &FreeSpaceSettings {
        &self.free_space
    }

    /// The output settings.
    pub fn output(&self) -> &OutputSettings {
        &self.output
    }

    /// Every mesh file read for a collision body or obstacle, in file order.
    pub fn meshes(&self) -> &[MeshUse] {
        &self.meshes
    }

    // The validated setters (`set_intervals`, `set_eps`, `set_gamma_t`, `set_gamma_e`,
    // `set_max_iterations`, `set_print_level`) are in settings.rs, next to their checks.
}
