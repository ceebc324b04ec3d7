//! The scenario file format, version 1: the TOML document as typed data.
//!
//! Every table rejects unknown keys. Units: metres, radians, seconds, N m (N for prismatic
//! joints), rad/s, rad/s². Joint vectors (`start`, `end`, `waypoints`, `seed`) list the chain's
//! movable joints from base to tip; per-joint tables (`limits.torque`, `locked_joints`, ...) are
//! keyed by joint name. Poses are `{ xyz = [x, y, z], rpy = [roll, pitch, yaw] }` (URDF
//! convention `R = Rz(yaw) Ry(pitch) Rx(roll)`), both optional (default 0).
//!
//! Choices of one kind among several are tables with exactly one key naming the kind, e.g.
//! `path.joint_line = { start = [...], end = [...] }` or
//! `[obstacles.motion.constant_velocity]`.
//!
//! ```toml
//! version = 1
//!
//! [[robots]]
//! name = "panda"
//! builtin = "panda"                 # or urdf = "robots/panda.urdf" (relative to this file)
//! path.joint_line.start = [-0.9, 0.2, 0.0, -1.8, 0.0, 2.0, 0.785]
//! path.joint_line.end   = [ 0.9, 0.2, 0.0, -1.8, 0.0, 2.0, 0.785]
//!
//! [[robots.bodies]]
//! name = "tube"
//! frame = "panda_link7"
//! shape.tube = { from = [0.0, 0.0, 0.0], to = [0.0, 0.0, 0.2], radius = 0.05, faces = 8 }
//!
//! [[obstacles]]
//! name = "box"
//! shape.box = { half_extents = [0.1, 0.1, 0.1] }
//! motion.constant_velocity = { start = { xyz = [0.2, 0.15, 0.3] }, linear = [0.5, 0.0, 0.0] }
//!
//! [problem]
//! intervals = 50
//! eps = 0.01
//! ```

use std::collections::BTreeMap;

use serde::Deserialize;

use crate::collision::CollisionSettings;

/// The only version this reader accepts.
pub const VERSION: i64 = 1;

/// The whole document.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a scenario document")]
pub struct ScenarioFile {
    /// Format version; must be 1.
    pub version: i64,
    /// A name for reports and the CLI's default output folder `out/NAME`: 1 to 64 ASCII
    /// letters, digits, `_`, `-` and `.`, not `.` or `..` (so it can name no other folder).
    /// Default: the file name without extension.
    #[serde(default)]
    pub name: Option<String>,
    /// Free text.
    #[serde(default)]
    pub description: Option<String>,
    /// Folders where `package://NAME/...` names of URDF files and meshes are looked up
    /// (relative to this file), before those of the `ROS_PACKAGE_PATH` environment variable.
    #[serde(default)]
    pub package_dirs: Vec<String>,
    /// The robots (at least one).
    pub robots: Vec<RobotEntry>,
    /// Obstacles: shapes with a motion, or the solved motion of another robot.
    #[serde(default)]
    pub obstacles: Vec<ObstacleEntry>,
    /// Problem settings (all optional).
    #[serde(default)]
    pub problem: ProblemEntry,
    /// Solver options (all optional).
    #[serde(default)]
    pub solver: SolverEntry,
    /// What `toppath solve` writes (all optional).
    #[serde(default)]
    pub output: OutputEntry,
}

/// A builtin robot description.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Builtin {
    /// The project's Franka Emika Panda (`robots/panda.urdf`), default chain
    /// `panda_link0` → `panda_link7`.
    Panda,
    /// The project's 6-dof UR5-class arm (`robots/ur5.urdf`), default chain `base_link` →
    /// `tool0`.
    Ur5,
}

/// A pose `{ xyz, rpy }` (m, rad).
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a pose table { xyz, rpy }")]
pub struct PoseEntry {
    /// Translation (m). Default `[0, 0, 0]`.
    #[serde(default)]
    pub xyz: [f64; 3],
    /// Roll, pitch, yaw (rad). Default `[0, 0, 0]`.
    #[serde(default)]
    pub rpy: [f64; 3],
}

/// One robot: its description, chain, placement, limits, path and collision bodies.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a robot table")]
pub struct RobotEntry {
    /// Unique name (1 to 64 ASCII letters, digits, `_`, `-`; it names the output files).
    pub name: String,
    /// A builtin description; give exactly one of `builtin` and `urdf`.
    #[serde(default)]
    pub builtin: Option<Builtin>,
    /// A URDF file: a path relative to the scenario file's folder, or a `package://` or
    /// `file://` name.
    #[serde(default)]
    pub urdf: Option<String>,
    /// The base link (fixed in the world). Default for builtins: their chain's base.
    #[serde(default)]
    pub base_link: Option<String>,
    /// The tip link. Default for builtins: their chain's tip.
    #[serde(default)]
    pub tip_link: Option<String>,
    /// Placement of the base link in the world. Default identity.
    #[serde(default)]
    pub base_pose: PoseEntry,
    /// Gravity in world coordinates (m/s²). Default `[0, 0, -9.81]`.
    #[serde(default)]
    pub gravity: Option<[f64; 3]>,
    /// Joints held at a value (rad or m): removed from the chain.
    #[serde(default)]
    pub locked_joints: BTreeMap<String, f64>,
    /// Limit overrides (default: the description's torques and velocities).
    #[serde(default)]
    pub limits: LimitsEntry,
    /// The geometric path.
    pub path: PathEntry,
    /// Collision bodies attached to the robot's frames.
    #[serde(default)]
    pub bodies: Vec<BodyEntry>,
}

/// Limit overrides of one robot.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table of limit overrides")]
pub struct LimitsEntry {
    /// Multiplies every torque limit (after `torque`). Default 1.
    #[serde(default)]
    pub torque_scale: Option<f64>,
    /// Multiplies every velocity limit (after `velocity`). Default 1.
    #[serde(default)]
    pub velocity_scale: Option<f64>,
    /// Symmetric torque limits `|τ| ≤ value` per joint name (N m or N).
    #[serde(default)]
    pub torque: BTreeMap<String, f64>,
    /// Velocity limits per joint name (rad/s or m/s).
    #[serde(default)]
    pub velocity: BTreeMap<String, f64>,
    /// Symmetric acceleration limits per joint name (rad/s² or m/s²); joints not named get
    /// `acceleration_default`, which is then required.
    #[serde(default)]
    pub acceleration: BTreeMap<String, f64>,
    /// Acceleration limit of every joint not named in `acceleration`. Default: none (no
    /// acceleration limits unless `acceleration` names every joint).
    #[serde(default)]
    pub acceleration_default: Option<f64>,
    /// Position limits `[lower, upper]` per joint name (rad or m), replacing the description's.
    #[serde(default)]
    pub position: BTreeMap<String, [f64; 2]>,
    /// Cartesian speed limits of frames.
    #[serde(default)]
    pub cartesian_speed: Vec<CartesianSpeedEntry>,
}

/// `‖v_frame‖ ≤ max_speed`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table { frame, max_speed }")]
pub struct CartesianSpeedEntry {
    /// A link of the robot.
    pub frame: String,
    /// Largest linear speed of the frame origin (m/s).
    pub max_speed: f64,
}

/// How knots of a joint spline are spaced.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ParametrisationEntry {
    /// Proportional to the joint-space distance between waypoints (default).
    #[default]
    ChordLength,
    /// Equal steps.
    Uniform,
}

/// End conditions of a joint spline.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EndConditionEntry {
    /// Continuous third derivative at the second and second-to-last knots (default).
    #[default]
    NotAKnot,
    /// Zero second derivative at both ends.
    Natural,
}

/// Orientation of a Cartesian path.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OrientationEntry {
    /// The first pose's orientation throughout (default).
    #[default]
    Fixed,
    /// Slerp between consecutive poses.
    Interpolated,
}

/// The geometric path `q(s)`, `s ∈ [0, 1]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum PathEntry {
    /// Straight line in joint space.
    JointLine {
        /// `q(0)` (one value per chain joint).
        start: Vec<f64>,
        /// `q(1)`.
        end: Vec<f64>,
    },
    /// C² cubic spline through joint waypoints.
    JointSpline {
        /// At least 2 waypoints, each with one value per chain joint.
        waypoints: Vec<Vec<f64>>,
        /// Knot spacing. Default `chord_length`.
        #[serde(default)]
        parametrisation: ParametrisationEntry,
        /// End conditions. Default `not_a_knot`.
        #[serde(default)]
        end_condition: EndConditionEntry,
    },
    /// Straight line of a frame in Cartesian space (world coordinates), by IK from `seed`.
    CartesianLine {
        /// The link whose frame follows the line.
        frame: String,
        /// Tool offset in that frame. Default identity.
        #[serde(default)]
        offset: PoseEntry,
        /// Start pose of the frame in the world.
        start: PoseEntry,
        /// End pose of the frame in the world.
        end: PoseEntry,
        /// IK seed near the start (one value per chain joint).
        seed: Vec<f64>,
        /// Default `fixed`.
        #[serde(default)]
        orientation: OrientationEntry,
    },
    /// Polyline of a frame through poses in Cartesian space, by IK from `seed`.
    CartesianPolyline {
        /// The link whose frame follows the polyline.
        frame: String,
        /// Tool offset in that frame. Default identity.
        #[serde(default)]
        offset: PoseEntry,
        /// At least 2 poses in the world.
        poses: Vec<PoseEntry>,
        /// IK seed near the first pose.
        seed: Vec<f64>,
        /// Default `fixed`.
        #[serde(default)]
        orientation: OrientationEntry,
    },
}

fn default_faces() -> usize {
    8
}

fn default_subdivisions() -> u8 {
    1
}

/// The default face budget of a mesh's polyhedron (BENCHMARKS.md §11: solve time against the
/// excess over the mesh hull).
pub const DEFAULT_MESH_FACES: usize = 16;

fn default_mesh_faces() -> usize {
    DEFAULT_MESH_FACES
}

fn unit_scale() -> [f64; 3] {
    [1.0; 3]
}

/// A convex shape in the coordinates of its frame (robot frame or obstacle frame).
#[derive(Debug, Clone, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ShapeEntry {
    /// A prism around the segment `from → to`.
    Tube {
        /// One end (m).
        from: [f64; 3],
        /// The other end (m).
        to: [f64; 3],
        /// Radius (m): the cross-section's vertices lie on it (inscribed prism) unless
        /// `circumscribed`.
        radius: f64,
        /// Lateral faces (3 to 256). Default 8.
        #[serde(default = "default_faces")]
        faces: usize,
        /// Faces at `radius` from the axis, so the prism contains the cylinder. Default false.
        #[serde(default)]
        circumscribed: bool,
    },
    /// A box.
    Box {
        /// Half extents (m, > 0).
        half_extents: [f64; 3],
        /// Placement of the box centre in the frame. Default identity.
        #[serde(default)]
        pose: PoseEntry,
    },
    /// A polyhedron circumscribed about a sphere.
    Sphere {
        /// Radius (m).
        radius: f64,
        /// Centre in the frame (m). Default origin.
        #[serde(default)]
        center: [f64; 3],
        /// Icosphere subdivisions 0, 1 or 2 (12, 42, 162 faces). Default 1.
        #[serde(default = "default_subdivisions")]
        subdivisions: u8,
    },
    /// The convex hull of points (m).
    Hull {
        /// At least 4 points, not in one plane.
        points: Vec<[f64; 3]>,
    },
    /// A mesh file (STL, OBJ, COLLADA), bounded by a polyhedron with at most `max_faces`
    /// faces that contains every vertex.
    Mesh {
        /// The file: relative to the scenario file, or a `package://` or `file://` name.
        file: String,
        /// Scale per axis applied to the vertices (the file's units to m). Default 1.
        #[serde(default = "unit_scale")]
        scale: [f64; 3],
        /// Most faces of the polyhedron (4 to 128). Default 16.
        #[serde(default = "default_mesh_faces")]
        max_faces: usize,
        /// Placement of the mesh in the frame. Default identity.
        #[serde(default)]
        pose: PoseEntry,
    },
    /// The `<collision>` elements of the body's link in the robot's URDF (robot bodies only):
    /// boxes exactly, cylinders, spheres and capsules circumscribed, meshes bounded by
    /// polyhedra of at most `max_faces` faces.
    UrdfCollision {
        /// Lateral faces of cylinders (3 to 256). Default 8.
        #[serde(default = "default_faces")]
        cylinder_faces: usize,
        /// Sphere subdivisions. Default 1.
        #[serde(default = "default_subdivisions")]
        sphere_subdivisions: u8,
        /// Most faces of a mesh's polyhedron (4 to 128). Default 16.
        #[serde(default = "default_mesh_faces")]
        max_faces: usize,
    },
}

/// A collision body of a robot.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a body table { name, frame, shape }")]
pub struct BodyEntry {
    /// Unique name within the robot.
    pub name: String,
    /// The link (frame) it is attached to.
    pub frame: String,
    /// Its shape in that frame.
    pub shape: ShapeEntry,
}

/// The motion of an obstacle frame in time (`t = 0` when every robot starts).
#[derive(Debug, Clone, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum MotionEntry {
    /// Fixed at a pose.
    Static(PoseEntry),
    /// `r(t) = r₀ + v t`, `R(t) = exp([ω]× t) R₀` (world axes).
    ConstantVelocity {
        /// Pose at `t = 0`.
        #[serde(default)]
        start: PoseEntry,
        /// Linear velocity `v` (m/s). Default 0.
        #[serde(default)]
        linear: [f64; 3],
        /// Angular velocity `ω` (rad/s). Default 0.
        #[serde(default)]
        angular: [f64; 3],
    },
    /// Through poses at strictly increasing times (linear position, slerp orientation,
    /// constant outside the time range).
    Waypoints {
        /// Times (s).
        times: Vec<f64>,
        /// One pose per time.
        poses: Vec<PoseEntry>,
    },
}

/// An obstacle: a shape with a motion, or (with `robot`) the bodies of another robot of the
/// file moving along its solved trajectory (that robot is solved first and sampled at 1 kHz).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, expecting = "an obstacle table")]
pub struct ObstacleEntry {
    /// Unique name among the obstacles.
    pub name: String,
    /// The shape in the obstacle frame (not with `robot`).
    #[serde(default)]
    pub shape: Option<ShapeEntry>,
    /// The motion (not with `robot`). Default: static at the world origin.
    #[serde(default)]
    pub motion: Option<MotionEntry>,
    /// Another robot of the file whose solved motion this obstacle is.
    #[serde(default)]
    pub robot: Option<String>,
    /// With `robot`: which of its bodies (default all).
    #[serde(default)]
    pub bodies: Option<Vec<String>>,
    /// The robots that avoid this obstacle. Default: every robot (but its own with `robot`).
    #[serde(default)]
    pub applies_to: Option<Vec<String>>,
}

/// A minimal distance for some pairs, overriding `problem.eps`.
#[derive(Debug, Clone, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a table { robot, body, obstacle, eps }"
)]
pub struct PairEntry {
    /// The robot (default: every robot with that body).
    #[serde(default)]
    pub robot: Option<String>,
    /// A body of the robot.
    pub body: String,
    /// An obstacle entry name.
    pub obstacle: String,
    /// Minimal distance (m, >= 0).
    pub eps: f64,
}

/// Problem settings; defaults are those of [`CollisionSettings::default`] (and `eps = 0.01`).
#[derive(Debug, Clone, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a table of problem settings",
    default
)]
pub struct ProblemEntry {
    /// Number of path intervals `N` (>= 2). Default 50.
    pub intervals: i64,
    /// Minimal distance of every pair (m, >= 0). Default 0.01.
    pub eps: f64,
    /// Weight of the cumulative time. Default 0.
    pub gamma_t: f64,
    /// Weight of the energy. Default 0.
    #[serde(alias = "gamma_E")]
    pub gamma_e: f64,
    /// Path speed at `s = 0` (1/s). Default 0.
    pub start_speed: f64,
    /// Path speed at `s = 1` (1/s). Default 0.
    pub end_speed: f64,
    /// Constrain pairs only near where they come close (Algorithm I). Default true.
    pub use_intervals: bool,
    /// Coarse grid of the interval search. Default 10.
    pub coarse_intervals: i64,
    /// Margin of the interval search (m). Default 0.05 ([`CollisionSettings::interval_margin`]).
    pub interval_margin: f64,
    /// Certification tolerance on clearances (m). Default 1e-4.
    pub clearance_tolerance: f64,
    /// Largest accepted relative limit violation. Default 1e-4.
    pub limit_tolerance: f64,
    /// Largest number of solve–certify rounds. Default 8.
    pub max_rounds: i64,
    /// Intervals of the coarse solve that starts a grid of more than twice as many
    /// ([`CollisionSettings::coarse_grid`]); 0 for none. Default 50.
    pub coarse_grid: i64,
    /// Per-pair minimal distances.
    pub pairs: Vec<PairEntry>,
}

impl Default for ProblemEntry {
    fn default() -> Self {
        let c = CollisionSettings::default();
        Self {
            intervals: 50,
            eps: 0.01,
            gamma_t: c.gamma_t,
            gamma_e: c.gamma_e,
            start_speed: c.free_space.start_speed,
            end_speed: c.free_space.end_speed,
            use_intervals: c.use_intervals,
            coarse_intervals: c.coarse_intervals as i64,
            interval_margin: c.interval_margin,
            clearance_tolerance: c.clearance_tolerance,
            limit_tolerance: c.free_space.tolerance,
            max_rounds: c.max_rounds as i64,
            coarse_grid: c.coarse_grid.map_or(0, |n| n as i64),
            pairs: Vec::new(),
        }
    }
}

/// Ipopt options; unset ones keep the problem's defaults
/// ([`crate::collision::CollisionBackend::default_ipopt`], [`crate::topp::FreeSpaceBackend::default_ipopt`]).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table of solver options")]
pub struct SolverEntry {
    /// `max_iter` (>= 1).
    #[serde(default)]
    pub max_iterations: Option<i64>,
    /// `tol` (> 0).
    #[serde(default)]
    pub tolerance: Option<f64>,
    /// `print_level` 0..=12 (Ipopt's log on standard output).
    #[serde(default)]
    pub print_level: Option<i64>,
    /// The longest a robot's collision solve may take (s, > 0). Default 600. A problem whose
    /// estimate exceeds it (or 4 GiB of memory) is refused before anything is solved, with
    /// the estimate and the largest `N` that fits ([`crate::collision::WorkEstimate`]); each
    /// Ipopt solve is also stopped after this much CPU time (`max_cpu_time`).
    #[serde(default)]
    pub max_seconds: Option<f64>,
    /// Ipopt's linear solver for the Newton systems: `"ldlt"` (toppath's sparse LDLᵀ in MA27's
    /// slot, BENCHMARKS.md §12) or `"mumps"` (Debian's libipopt). Default: `"ldlt"` for the
    /// collision solves, `"mumps"` for a free-space solve by Ipopt.
    #[serde(default)]
    pub linear_solver: Option<LinearSolverEntry>,
    /// The solver of the collision problems (13): `"ipopt"`, `"native"` (toppath's own
    /// interior-point method, BENCHMARKS.md §13) or `"native_then_ipopt"` (Ipopt for each solve
    /// the native method ends without a solution). Default `"native_then_ipopt"`. The
    /// free-space problems (5) of the robots without pairs follow it: Ipopt, the native
    /// reachability analysis, or the reachability analysis where it proves its profile optimal
    /// and Ipopt elsewhere ([`crate::scenario::free_space_backend_for`]).
    #[serde(default)]
    pub backend: Option<BackendEntry>,
}

/// `solver.backend`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BackendEntry {
    /// Ipopt.
    Ipopt,
    /// toppath's interior-point method.
    Native,
    /// toppath's interior-point method, Ipopt where it fails.
    NativeThenIpopt,
}

/// `solver.linear_solver`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LinearSolverEntry {
    /// MUMPS.
    Mumps,
    /// toppath's sparse LDLᵀ.
    Ldlt,
}

/// Outputs of `toppath solve`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a table of output options", default)]
pub struct OutputEntry {
    /// Controller rate of the trajectory CSV (Hz, > 0, at most 100 000). Default 1000. Above
    /// 1000 the limit and clearance checks sample at this rate too, so that every row of the
    /// CSV is a checked sample.
    pub rate_hz: f64,
    /// Per robot `ROBOT.csv`. Default true.
    pub trajectory_csv: bool,
    /// `result.json`. Default true.
    pub result_json: bool,
    /// Per robot `ROBOT_sdot.svg`, `ROBOT_torques.svg`, `ROBOT_clearance.svg`. Default true.
    pub plots: bool,
    /// `scene.svg`. Default true.
    pub scene: bool,
    /// Instants drawn in `scene.svg` (2..=12). Default 5.
    pub scene_instants: i64,
}

impl Default for OutputEntry {
    fn default() -> Self {
        Self {
            rate_hz: 1000.0,
            trajectory_csv: true,
            result_json: true,
            plots: true,
            scene: true,
            scene_instants: 5,
        }
    }
}
