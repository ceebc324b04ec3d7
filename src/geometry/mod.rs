//! Collision geometry: convex polyhedra in H-form with their vertices, robot bodies and moving
//! obstacles made of them, GJK distances (parry) and the dual certificates of eq. (12).
//!
//! | item | file | what |
//! |---|---|---|
//! | [`ConvexPolyhedron`], [`HalfSpaces`] | `polyhedron/mod.rs` | `{x : A x ≤ b}` with unit outward normals and vertices; world H-form `A_w = A Rᵀ`, `b_w = b + A_w r` generic over the scalar |
//! | [`PrimitiveResolution`] | `polyhedron/primitives.rs` | box, tubes, circumscribed spheres, cylinders and capsules from plain sizes |
//! | | `polyhedron/convex_hull.rs`, `polyhedron/halfspace_intersection.rs` | hulls of points, intersections of half-spaces |
//! | [`BoundingPolyhedron`] | `polyhedron/bounding.rs` | at most `k` faces containing a point cloud (collision meshes), with its excess |
//! | [`RobotBody`], [`Obstacle`] | `body.rs` | unions of polyhedra on a robot frame, or with a motion |
//! | [`Motion`], [`Waypoints`] | `motion.rs` | obstacle placement in time, generic over the scalar (AD in `t`) |
//! | [`distance`], [`Separation`], [`union_distance`] | `distance.rs` | signed distance by GJK/EPA |
//! | [`separating_duals`], [`dual_residuals`], [`DualCertificate`] | `duals.rs` | `λ, μ` of eq. (12) from a GJK witness; residuals of the five constraints |
//! | [`GeometryError`] | `error.rs` | why an input was rejected |
//!
//! Units: metres for lengths, radians for angles, seconds for times. parry (and its glam math
//! types) is only seen in `parry_bridge.rs`. No URDF type is seen here: a URDF `<collision>`
//! element becomes a polyhedron in [`crate::robot::collision_polyhedron`].

mod body;
mod distance;
mod duals;
mod error;
mod motion;
mod parry_bridge;
mod polyhedron;

pub use body::{Obstacle, RobotBody};
pub use distance::{distance, union_distance, Separation, UnionSeparation};
pub use duals::{
    dual_residuals, separating_duals, separating_duals_placed, DualCertificate, DualResiduals,
};
pub use error::GeometryError;
pub use motion::{Motion, Waypoints};
pub use polyhedron::{BoundingPolyhedron, ConvexPolyhedron, HalfSpaces, PrimitiveResolution};
