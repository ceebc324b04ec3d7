//! The box-on-a-conveyor scenario (Debrouwere et al. 2013, section V-A, made concrete):
//! the project's Franka Panda (chain `panda_link0` → `panda_link7`, fingers locked at 0) moves
//! along a joint-space straight line from [`QA`] to [`QB`], rest to rest, under its URDF torque
//! and velocity limits and gravity 9.81 m/s² along −z.

use crate::path::JointLine;
use crate::robot::{builtin, ModelError, RobotModel};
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
