//! Free algorithms over a [`RobotModel`](crate::robot::RobotModel) and a workspace
//! [`RobotData`], generic over the [`Scalar`](crate::scalar::Scalar) (f64 or num-dual numbers).
//!
//! | function | computes |
//! |---|---|
//! | [`forward_kinematics`] | world placement of every body |
//! | [`frame_poses`], [`frame_pose`], [`attached_frame_pose`] | world placement of named frames and of frames at an offset |
//! | [`frame_jacobian`] | 6×n Jacobian of a (possibly offset) frame, world-aligned |
//! | [`rnea`], [`rnea_without_gravity`] | inverse dynamics τ(q, q̇, q̈) by recursive Newton–Euler |
//! | [`mass_matrix`] | joint-space mass matrix M(q) by the composite rigid body algorithm |
//!
//! Input sizes are checked once at the entry of each function ([`AlgorithmError`]); results are
//! returned as borrows of the workspace, so nothing is allocated after [`RobotData::new`].

mod crba;
mod data;
mod kinematics;
mod rnea;

pub use crba::mass_matrix;
pub use data::{AlgorithmError, RobotData};
pub(crate) use kinematics::update_placements;
pub use kinematics::{
    attached_frame_pose, forward_kinematics, frame_jacobian, frame_pose, frame_poses, AttachedFrame,
};
pub use rnea::{rnea, rnea_without_gravity};
pub(crate) use rnea::{rnea_passes, Gravity};
