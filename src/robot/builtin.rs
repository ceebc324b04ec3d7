//! The robot descriptions shipped with toppath (the files under `robots/`, embedded at build
//! time so that no file has to be found at run time).

use super::{ModelError, RobotModel, UrdfOptions};

/// The project's Franka Emika Panda description (`robots/panda.urdf`).
pub const PANDA_URDF: &str = include_str!("../../robots/panda.urdf");

/// The project's 6-dof UR5-class arm description (`robots/ur5.urdf`).
pub const UR5_URDF: &str = include_str!("../../robots/ur5.urdf");

/// The Panda's 7-dof chain `panda_link0` → `panda_link7` (fingers locked at 0, everything below
/// link 7 lumped into it), base at the world origin, gravity 9.81 m/s² along −z.
pub fn panda() -> Result<RobotModel, ModelError> {
    panda_with(&UrdfOptions::new("panda_link0", "panda_link7"))
}

/// The Panda with other options (base pose, limits, gravity, chain).
pub fn panda_with(options: &UrdfOptions) -> Result<RobotModel, ModelError> {
    RobotModel::from_urdf_str(PANDA_URDF, options)
}

/// The UR5-class arm's 6-dof chain `base_link` → `tool0`, base at the world origin.
pub fn ur5() -> Result<RobotModel, ModelError> {
    RobotModel::from_urdf_str(UR5_URDF, &UrdfOptions::new("base_link", "tool0"))
}
