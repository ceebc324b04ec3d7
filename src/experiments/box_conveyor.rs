//! The box-on-a-conveyor scenario (Debrouwere et al. 2013, section V-A, made concrete):
//! the project's Franka Panda (chain `panda_link0` → `panda_link7`, fingers locked at 0) moves
//! along a joint-space straight line from [`QA`] to [`QB`], rest to rest, under its URDF torque
//! and velocity limits and gravity 9.81 m/s² along −z.

use nalgebra::Vector3;

use crate::collision::{CollisionError, CollisionScene};
use crate::geometry::{ConvexPolyhedron, GeometryError, Motion, Obstacle, RobotBody};
use crate::path::JointLine;
use crate::robot::{builtin, ModelError, RobotModel};
use crate::spatial::Pose;
use crate::topp::Limits;

/// Start configuration (rad).
pub const QA: [f64; 7] = [-0.9, 0.2, 0.0, -1.8, 0.0, 2.0, 0.785];
/// End configuration (rad).
pub const QB: [f64; 7] = [0.9, 0.2, 0.0, -1.8, 0.0, 2.0, 0.785];

/// The robot: the project's Panda description.
pub fn robot() -> Result<RobotModel, ModelError> {
    builtin::panda()
}

/// The path `q(s) = QA + s (QB − QA)`.
pub fn path() -> JointLine {
    JointLine::new(&QA, &QB).expect("QA and QB are finite and distinct")
}

/// Torque limits `±effort` and velocity limits of the URDF.
pub fn limits(model: &RobotModel) -> Limits {
    Limits::from_model(model)
}

/// Radius of the end-effector tube's cross-section circle (m); its 8 vertices lie on it.
pub const TUBE_RADIUS: f64 = 0.05;
/// Length of the end-effector tube along `+z` of `panda_link7` (m).
pub const TUBE_LENGTH: f64 = 0.2;
/// Half-size of the box (m).
pub const BOX_HALF_SIZE: f64 = 0.1;
/// Centre of the box at `t = 0` (m).
pub const BOX_START: [f64; 3] = [0.2, 0.15, 0.3];
/// Velocity of the conveyor (m/s).
pub const BOX_VELOCITY: [f64; 3] = [0.5, 0.0, 0.0];
/// Minimal distance between the tube and the box (m).
pub const EPS: f64 = 0.01;
/// Path intervals of the scenario.
pub const INTERVALS: usize = 50;

/// The end-effector tube: from the origin of `panda_link7` to 0.2 m along its `+z`, 8 lateral
/// faces with vertices on a circle of radius 0.05 m (first face normal `+x`), two end caps.
pub fn end_effector(model: &RobotModel) -> Result<RobotBody, GeometryError> {
    let tube = ConvexPolyhedron::tube(
        Vector3::zeros(),
        Vector3::new(0.0, 0.0, TUBE_LENGTH),
        TUBE_RADIUS,
        8,
    )?;
    RobotBody::on_frame(
        model,
        "end-effector tube",
        "panda_link7",
        Pose::identity(),
        vec![tube],
    )
}

/// The box on the conveyor: an axis-aligned cube of half-size 0.1 m whose centre moves as
/// `(0.2, 0.15, 0.3) + (0.5, 0, 0) t`.
pub fn conveyor_box() -> Result<Obstacle, GeometryError> {
    let cube = ConvexPolyhedron::cuboid(Vector3::repeat(BOX_HALF_SIZE))?;
    let motion = Motion::constant_velocity(
        Pose::from_translation(Vector3::from(BOX_START)),
        Vector3::from(BOX_VELOCITY),
        Vector3::zeros(),
    )?;
    Obstacle::new("box", vec![cube], motion)
}

/// The scene: the tube against the box at [`EPS`].
pub fn scene(model: &RobotModel) -> Result<CollisionScene, CollisionError> {
    CollisionScene::all_pairs(vec![end_effector(model)?], vec![conveyor_box()?], EPS)
}
