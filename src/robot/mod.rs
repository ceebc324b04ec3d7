//! The robot model: an immutable description of the kinematic chain from a base link to a tip
//! link, and its URDF loader.
//!
//! - [`RobotModel`]: joints (placements, axes, limits), bodies (lumped inertias), named frames
//!   (every URDF link below the base), the base placement in the world and gravity;
//! - [`UrdfOptions`]: which chain to extract, locked joints, limit overrides, base pose, gravity;
//! - [`ModelError`]: why a description was rejected (file, link, joint, value and what to do);
//! - [`collision_shape`], [`collision_polyhedron`]: a URDF `<collision>` geometry (meshes too,
//!   through [`crate::mesh`]) as a convex polyhedron (the
//!   geometry module never sees URDF).
//!
//! The algorithms that evaluate the model live in [`crate::algorithm`]; they never see URDF.

pub mod builtin;
mod collision_geometry;
mod error;
mod model;
mod raw_xml;
mod urdf;
mod urdf_tree;
mod urdf_values;

pub use collision_geometry::{
    collision_polyhedron, collision_shape, CollisionGeometryError, CollisionShape, MeshOptions,
};
pub use error::{JointRole, LinkRole, ModelElement, ModelError};
pub use model::{Body, Frame, FrameId, FrameParent, Joint, JointKind, JointLimits, RobotModel};
pub use urdf::{LimitOverride, UrdfOptions};
