//! The two-robot scenario (Debrouwere et al. 2013, section V-B, made concrete): two of the
//! project's Franka Pandas face each other and follow intersecting joint-space straight lines;
//! the robot with priority moves time-optimally in free space, the other one avoids its known
//! motion in time (Algorithm I).
//!
//! All figures in SI units (m, s, rad), world frame z up, gravity 9.81 m/s² along −z.
//!
//! Robots (chain `panda_link0` → `panda_link7`, fingers locked at 0, URDF torque and velocity
//! limits, see [`super::box_conveyor`]):
//! - robot A: base at the world origin ([`base_pose`]`(Robot::A)` = identity);
//! - robot B: base at [`BASE_B`] = (1.2, 0, 0), rotated by [`BASE_B_YAW`] = π about z, so the
//!   two face each other along the x axis.
//!
//! Paths: both robots follow the same joint line in their own base frame,
//! `q(s) = Q_START + s (Q_END − Q_START)` from [`Q_START`] = (−0.9, 0.2, 0, −1.8, 0, 2.0,
//! 0.785) to [`Q_END`] = (0.9, 0.2, 0, −1.8, 0, 2.0, 0.785), rest to rest (the box-conveyor
//! path). Only joint 1 moves: each end effector (origin of `panda_link7`) sweeps a horizontal arc
//! of radius 0.615 m about its own base axis at height 0.542 m, pointing down; A's from
//! (0.382, −0.482) through (0.615, 0) to (0.382, 0.482), B's (rotated by π) from
//! (0.818, 0.482) through (0.585, 0) to (0.818, −0.482). The two arcs cross at x = 0.6,
//! y = ±0.135, and at s = 0.5 both end effectors are on the x axis, 0.03 m apart.
//!
//! Why they collide: the paths and the dynamics are the same (B's base is rotated about the
//! gravity axis only), so the two free-space motions (T = 0.8752 s each at N = 50) are the same
//! in time and meet head on at mid-motion: the end-effector tubes overlap by 0.062 m (fine-grid
//! clearance −0.0621 m). With priority A, B waits before the crossing (around s = 0.22, where
//! A's end effector passes 0.0227 m from B's at t ≈ 0.67 s) and follows A through it:
//! T_B = 1.3336 s. The scene is symmetric under the exchange of the robots (the rotation by π
//! about the vertical axis through (0.6, 0, 0)), so both priority orders give the same times,
//! as the paper notes for its example.
//!
//! Collision bodies, two per robot (the paper's "upper arms and end effectors"), 8 lateral
//! faces each plus two caps ([`ConvexPolyhedron::tube`], cross-section vertices on the circle):
//! - the arm tube, on `panda_link4` (the link from the elbow, joint 4, to the wrist where the
//!   axes of joints 5 and 6 meet; the Panda's long link that reaches towards the other robot):
//!   from [`ARM_START`] = (−0.0825, 0, 0) to [`ARM_END`] = (−0.0825, 0.384, 0) in that frame
//!   (along the joint-5 axis up to the origin of `panda_link5`), radius [`ARM_RADIUS`] = 0.06;
//! - the end-effector tube, on `panda_link7`: from its origin to 0.2 m along its +z (over
//!   flange and hand), radius [`EE_RADIUS`] = 0.05.
//!
//! The follower's scene has 4 pairs (each of its bodies against each of the leader's bodies)
//! at [`EPS`] = 0.02 m. The leader's bodies are obstacles whose motion is
//! [`Motion::sampled`]: the forward kinematics of the body frames at `q(s(t))` along the
//! leader's free-space timing at [`SAMPLE_RATE_HZ`] = 1 kHz (and at `t = T`), linearly
//! interpolated in between, held at the final pose after the leader stops (a
//! [`crate::geometry::Waypoints`] motion is constant after its last time). Grid: [`INTERVALS`]
//! = 50 path intervals for both robots.
//!
//! Collision intervals ([`collision_settings`]): the library's default margin, 0.05 m. The
//! follower does not pass the crossing when its free-space timing would (there both robots
//! reach it together, s = 0.4–0.6): it waits earlier on its path, at s ≈ 0.22, where the
//! leader's end effector sweeps past it at 0.02 m. The interval search therefore looks at each
//! coarse s against the leader at every time the follower may pass s, from its free-space
//! time to its (3.25× slower) collision-free start time, not only at the free-space time;
//! 88 of the 204 (pair, node) combinations are constrained. (Measured before the window, with
//! only the free-space time: margin 0.1 → Ipopt's iteration limit in round 5, clearance
//! −0.071 m; only margins of 0.35–0.5 m worked.)

use std::f64::consts::PI;

use nalgebra::Vector3;

use crate::algorithm::{attached_frame_pose, AlgorithmError, RobotData};
use crate::collision::{
    solve_collision, ClearanceEvaluator, CollisionError, CollisionScene, CollisionSettings,
    CollisionSolution,
};
use crate::geometry::{ConvexPolyhedron, GeometryError, Motion, Obstacle, RobotBody};
use crate::path::{GeometricPath, JointLine, PathError, PathPoint};
use crate::robot::{builtin, ModelError, RobotModel, UrdfOptions};
use crate::spatial::Pose;
use crate::topp::{
    check_times, controller_times, solve_free_space, CheckSettings, FreeSpaceBackend,
    FreeSpaceSettings, FreeSpaceSolution, Limits, Timing, ToppError,
};

/// Start configuration of both robots, in their own base frames (rad).
pub const Q_START: [f64; 7] = [-0.9, 0.2, 0.0, -1.8, 0.0, 2.0, 0.785];
/// End configuration of both robots, in their own base frames (rad).
pub const Q_END: [f64; 7] = [0.9, 0.2, 0.0, -1.8, 0.0, 2.0, 0.785];
/// Position of robot B's base in the world (m).
pub const BASE_B: [f64; 3] = [1.2, 0.0, 0.0];
/// Rotation of robot B's base about the world z axis (rad).
pub const BASE_B_YAW: f64 = PI;

/// Start of the arm tube's axis in `panda_link4` (m).
pub const ARM_START: [f64; 3] = [-0.0825, 0.0, 0.0];
/// End of the arm tube's axis in `panda_link4` (m): the origin of `panda_link5`, the wrist.
pub const ARM_END: [f64; 3] = [-0.0825, 0.384, 0.0];
/// Radius of the arm tube's cross-section circle (m).
pub const ARM_RADIUS: f64 = 0.06;
/// Length of the end-effector tube along `+z` of `panda_link7` (m).
pub const EE_LENGTH: f64 = 0.2;
/// Radius of the end-effector tube's cross-section circle (m).
pub const EE_RADIUS: f64 = 0.05;
/// Lateral faces of every tube.
pub const TUBE_FACES: usize = 8;
/// Minimal distance between the follower's bodies and the leader's (m).
pub const EPS: f64 = 0.02;
/// Path intervals of both robots' problems.
pub const INTERVALS: usize = 50;
/// Margin of the collision intervals (m, [`CollisionSettings::interval_margin`], the library's
/// default): a pair is constrained near the coarse nodes where it comes closer than
/// `EPS + INTERVAL_MARGIN` (see the module documentation).
pub const INTERVAL_MARGIN: f64 = 0.05;
/// Rate at which the leader's body poses are sampled for the follower's obstacles (Hz).
pub const SAMPLE_RATE_HZ: f64 = 1000.0;

/// One of the two robots.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub enum Robot {
    /// The robot at the world origin.
    A,
    /// The robot at [`BASE_B`], facing A.
    B,
}

impl Robot {
    /// The other robot.
    pub fn other(self) -> Robot {
        match self {
            Robot::A => Robot::B,
            Robot::B => Robot::A,
        }
    }

    /// `"A"` or `"B"`.
    pub fn label(self) -> &'static str {
        match self {
            Robot::A => "A",
            Robot::B => "B",
        }
    }
}

/// Why the scenario could not be built or solved (a solver outcome is a status in the
/// solution, not an error).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// The robot description was rejected.
    #[error("robot model: {0}")]
    Model(#[from] ModelError),
    /// A body or obstacle was rejected.
    #[error("geometry: {0}")]
    Geometry(#[from] GeometryError),
    /// The path could not be evaluated.
    #[error("path: {0}")]
    Path(#[from] PathError),
    /// Forward kinematics failed.
    #[error("kinematics: {0}")]
    Kinematics(#[from] AlgorithmError),
    /// The free-space problem failed or was not solved.
    #[error("free space: {0}")]
    FreeSpace(#[from] ToppError),
    /// The collision problem was rejected.
    #[error("collision: {0}")]
    Collision(#[from] CollisionError),
    /// The leader's free-space solve did not succeed, so it has no motion to avoid.
    #[error("the free-space motion of robot {robot} (leader) was not solved: {status}")]
    LeaderNotSolved {
        /// The leader.
        robot: &'static str,
        /// Its solver status.
        status: String,
    },
}

/// World placement of a robot's base: the origin for A; [`BASE_B`] rotated by [`BASE_B_YAW`]
/// about z for B.
pub fn base_pose(robot: Robot) -> Pose<f64> {
    match robot {
        Robot::A => Pose::identity(),
        Robot::B => Pose::from_xyz_rpy(BASE_B, [0.0, 0.0, BASE_B_YAW]),
    }
}

/// The robot's model: the project's Panda at [`base_pose`].
pub fn robot(robot: Robot) -> Result<RobotModel, ModelError> {
    builtin::panda_with(&UrdfOptions::new("panda_link0", "panda_link7").base_pose(base_pose(robot)))
}

/// The path of either robot (in joint space, so the same for both):
/// `q(s) = Q_START + s (Q_END − Q_START)`.
pub fn path(_robot: Robot) -> JointLine {
    JointLine::new(&Q_START, &Q_END).expect("Q_START and Q_END are finite and distinct")
}

/// Torque limits `±effort` and velocity limits of the URDF.
pub fn limits(model: &RobotModel) -> Limits {
    Limits::from_model(model)
}

/// The arm tube of `robot` (named e.g. `"A arm"`) on `panda_link4`, from [`ARM_START`] to
/// [`ARM_END`], radius [`ARM_RADIUS`].
pub fn arm(robot: Robot, model: &RobotModel) -> Result<RobotBody, GeometryError> {
    let tube = ConvexPolyhedron::tube(
        Vector3::from(ARM_START),
        Vector3::from(ARM_END),
        ARM_RADIUS,
        TUBE_FACES,
    )?;
    RobotBody::on_frame(
        model,
        &format!("{} arm", robot.label()),
        "panda_link4",
        Pose::identity(),
        vec![tube],
    )
}

/// The end-effector tube of `robot` (named e.g. `"A end effector"`) on `panda_link7`, from its
/// origin to [`EE_LENGTH`] along `+z`, radius [`EE_RADIUS`].
pub fn end_effector(robot: Robot, model: &RobotModel) -> Result<RobotBody, GeometryError> {
    let tube = ConvexPolyhedron::tube(
        Vector3::zeros(),
        Vector3::new(0.0, 0.0, EE_LENGTH),
        EE_RADIUS,
        TUBE_FACES,
    )?;
    RobotBody::on_frame(
        model,
        &format!("{} end effector", robot.label()),
        "panda_link7",
        Pose::identity(),
        vec![tube],
    )
}

/// The two collision bodies of `robot` on its `model`: `[arm, end effector]`.
pub fn bodies(robot: Robot, model: &RobotModel) -> Result<Vec<RobotBody>, GeometryError> {
    Ok(vec![arm(robot, model)?, end_effector(robot, model)?])
}

/// World placements of robot bodies sampled along a timed motion.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledPoses {
    /// Sample times (s), from 0 to `T`.
    pub times: Vec<f64>,
    /// Per body, the placement of its frame at every time.
    pub poses: Vec<Vec<Pose<f64>>>,
}

/// The world placements of `bodies` (attached to `model`) along `timing` of `path`, sampled at
/// `rate_hz` from 0 to `T` (the end included).
pub fn sample_body_poses(
    model: &RobotModel,
    path: &dyn GeometricPath,
    timing: &Timing,
    bodies: &[RobotBody],
    rate_hz: f64,
) -> Result<SampledPoses, ScenarioError> {
    let times = controller_times(timing.duration(), rate_hz);
    let mut data = RobotData::new(model);
    let mut point = PathPoint::zeros(model.dof());
    let mut poses = vec![Vec::with_capacity(times.len()); bodies.len()];
    for &t in &times {
        path.evaluate_into(timing.state_at(t).s, &mut point)?;
        for (body, out) in bodies.iter().zip(poses.iter_mut()) {
            out.push(attached_frame_pose(
                model,
                &mut data,
                point.q.as_slice(),
                body.frame(),
            )?);
        }
    }
    Ok(SampledPoses { times, poses })
}

/// The leader's bodies as obstacles moving with its timed motion: each body's parts, placed by
/// [`Motion::sampled`] at the body-frame poses of [`sample_body_poses`] (held at the final pose
/// after `T`), named like the bodies (e.g. `"A arm"`).
pub fn leader_obstacles(
    leader: Robot,
    model: &RobotModel,
    path: &dyn GeometricPath,
    timing: &Timing,
    rate_hz: f64,
) -> Result<Vec<Obstacle>, ScenarioError> {
    let bodies = bodies(leader, model)?;
    let samples = sample_body_poses(model, path, timing, &bodies, rate_hz)?;
    bodies
        .iter()
        .zip(samples.poses)
        .map(|(body, poses)| {
            let motion = Motion::sampled(samples.times.clone(), poses)?;
            Ok(Obstacle::new(body.name(), body.parts().to_vec(), motion)?)
        })
        .collect()
}

/// The follower's scene: its two bodies against the leader's two moving bodies, 4 pairs at
/// [`EPS`].
pub fn scene(
    follower: Robot,
    follower_model: &RobotModel,
    leader_model: &RobotModel,
    leader_timing: &Timing,
) -> Result<CollisionScene, ScenarioError> {
    let leader = follower.other();
    let obstacles = leader_obstacles(
        leader,
        leader_model,
        &path(leader),
        leader_timing,
        SAMPLE_RATE_HZ,
    )?;
    Ok(CollisionScene::all_pairs(
        bodies(follower, follower_model)?,
        obstacles,
        EPS,
    )?)
}

/// The distances of every pair at one time of a motion.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ClearanceSample {
    /// Time (s).
    pub t: f64,
    /// The follower's path parameter there.
    pub s: f64,
    /// Distance of each pair of the scene, in its order (m, negative: penetration depth).
    pub distances: Vec<f64>,
}

/// Distances of every pair of `scene` vs time along `timing` of `path`, on the fine check grid
/// of `check` (the certification's grid).
pub fn clearance_curves(
    model: &RobotModel,
    path: &dyn GeometricPath,
    scene: &CollisionScene,
    timing: &Timing,
    check: &CheckSettings,
) -> Result<Vec<ClearanceSample>, ScenarioError> {
    let mut evaluator = ClearanceEvaluator::new(model, path, scene);
    let mut distances = Vec::with_capacity(scene.pairs().len());
    let mut rows = Vec::new();
    for t in check_times(timing, check) {
        let state = evaluator.distances_at(timing, t, &mut distances)?;
        rows.push(ClearanceSample {
            t: state.t,
            s: state.s,
            distances: distances.clone(),
        });
    }
    Ok(rows)
}

/// One variant of the experiment: who has priority, and whether Algorithm I uses collision
/// intervals.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct Variant {
    /// The robot that moves in free space; the other one avoids it.
    pub priority: Robot,
    /// [`CollisionSettings::use_intervals`].
    pub use_intervals: bool,
}

impl Variant {
    /// The four variants: priority A with and without intervals, then priority B likewise.
    pub const ALL: [Variant; 4] = [
        Variant {
            priority: Robot::A,
            use_intervals: true,
        },
        Variant {
            priority: Robot::A,
            use_intervals: false,
        },
        Variant {
            priority: Robot::B,
            use_intervals: true,
        },
        Variant {
            priority: Robot::B,
            use_intervals: false,
        },
    ];

    /// The robot that avoids.
    pub fn follower(&self) -> Robot {
        self.priority.other()
    }
}

/// Everything one variant computes.
#[derive(Debug, Clone)]
pub struct VariantOutcome {
    /// What was solved.
    pub variant: Variant,
    /// The leader's model.
    pub leader_model: RobotModel,
    /// The follower's model.
    pub follower_model: RobotModel,
    /// The leader's free-space solution (its motion, which the follower avoids).
    pub leader: FreeSpaceSolution,
    /// The follower's own free-space solution (what it would do alone).
    pub follower_free: FreeSpaceSolution,
    /// The follower's scene.
    pub scene: CollisionScene,
    /// The follower's smallest clearance on the fine grid when both move in free space (m,
    /// negative: penetration depth).
    pub free_space_min_clearance: f64,
    /// Algorithm I for the follower.
    pub solution: CollisionSolution,
}

impl VariantOutcome {
    /// Motion time of `robot` (s): free space if it leads, with avoidance otherwise.
    pub fn duration_of(&self, robot: Robot) -> f64 {
        if robot == self.variant.priority {
            self.leader.duration
        } else {
            self.solution.duration
        }
    }
}

/// The collision settings of a variant: [`INTERVALS`] uniform intervals, `γ_t = γ_E = 0`, the
/// variant's choice of intervals with [`INTERVAL_MARGIN`], every other field at its default.
pub fn collision_settings(variant: &Variant) -> CollisionSettings {
    CollisionSettings {
        use_intervals: variant.use_intervals,
        interval_margin: INTERVAL_MARGIN,
        ..CollisionSettings::with_intervals(INTERVALS)
    }
}

/// Solves one variant: the leader in free space, its bodies sampled into obstacles, the
/// follower by Algorithm I with `settings` (see [`collision_settings`]).
pub fn solve_variant(
    variant: Variant,
    settings: &CollisionSettings,
) -> Result<VariantOutcome, ScenarioError> {
    let (leader, follower) = (variant.priority, variant.follower());
    let leader_model = robot(leader)?;
    let follower_model = robot(follower)?;
    // As the scenario file solves robots without pairs by default: the reachability profile
    // where it is provably optimal (it is here), else Ipopt.
    let free_settings = FreeSpaceSettings::with_intervals(INTERVALS).with_backend(
        FreeSpaceBackend::ReachabilityThenIpopt(FreeSpaceBackend::default_ipopt()),
    );
    let leader_free = solve_free_space(
        &leader_model,
        &path(leader),
        &limits(&leader_model),
        &free_settings,
    )?;
    if !leader_free.status.is_success() {
        return Err(ScenarioError::LeaderNotSolved {
            robot: leader.label(),
            status: format!("{:?}", leader_free.status),
        });
    }
    let follower_path = path(follower);
    let follower_limits = limits(&follower_model);
    let follower_free = solve_free_space(
        &follower_model,
        &follower_path,
        &follower_limits,
        &free_settings,
    )?;
    let scene = scene(
        follower,
        &follower_model,
        &leader_model,
        &leader_free.timing,
    )?;
    let free_space_min_clearance = clearance_curves(
        &follower_model,
        &follower_path,
        &scene,
        &follower_free.timing,
        &settings.free_space.check,
    )?
    .iter()
    .flat_map(|c| c.distances.iter().copied())
    .fold(f64::INFINITY, f64::min);
    let solution = solve_collision(
        &follower_model,
        &follower_path,
        &follower_limits,
        &scene,
        settings,
    )?;
    Ok(VariantOutcome {
        variant,
        leader_model,
        follower_model,
        leader: leader_free,
        follower_free,
        scene,
        free_space_min_clearance,
        solution,
    })
}
