//! Spatial value types shared by the robot model and the algorithms: rigid placements
//! ([`Pose`]) and rigid-body inertias ([`Inertia`]), both generic over the [`Scalar`].
//!
//! Conventions (the same as URDF and Pinocchio):
//! - a [`Pose`] `X = (R, p)` of frame `{b}` in frame `{a}` maps coordinates in `{b}` to
//!   coordinates in `{a}`: `x_a = R x_b + p`; `R` is a 3×3 rotation matrix, `p` is in metres;
//! - an [`Inertia`] is a mass (kg), a centre of mass (m) and a rotational inertia about the centre
//!   of mass (kg m²), all expressed in the coordinates of the frame it is attached to.

mod inertia;
mod pose;

pub use inertia::Inertia;
pub use pose::{axis_rotation, rpy_matrix, Pose};

use crate::scalar::Scalar;
use nalgebra::Vector3;

/// Lifts an `f64` vector into a vector of scalars with zero derivative parts.
pub fn lift3<S: Scalar>(v: &Vector3<f64>) -> Vector3<S> {
    Vector3::new(S::cst(v.x), S::cst(v.y), S::cst(v.z))
}
