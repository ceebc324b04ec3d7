//! Geometric paths `q(s)`, `s ∈ [0, 1]`, with the derivatives `q' = dq/ds` and `q'' = d²q/ds²`
//! that the projected dynamics need.
//!
//! - [`GeometricPath`]: the small interface every path implements (toppra's geometric path);
//! - [`JointLine`]: the straight line `q(s) = q_a + s (q_b - q_a)` in joint space;
//! - [`JointSpline`]: a C² cubic spline through joint waypoints ([`Parametrisation`],
//!   [`EndCondition`]);
//! - [`CartesianPath`]: a straight line or polyline of a frame in Cartesian space, turned into
//!   joints by damped least-squares inverse kinematics and splined ([`OrientationMode`],
//!   [`CartesianSettings`], [`IkSettings`]).
//!
//! Paths are evaluated generic over the scalar: `s` may be a dual number, so `q(s)` carries its
//! derivatives with respect to whatever `s` depends on.

mod cartesian;
mod error;
mod joint_line;
mod spline;

pub use cartesian::{CartesianPath, CartesianSettings, IkSettings, OrientationMode};
pub use error::PathError;
pub use joint_line::JointLine;
pub use spline::{EndCondition, JointSpline, Parametrisation};

use crate::scalar::Scalar;
use nalgebra::DVector;

/// `q`, `q'`, `q''` at one path parameter (each of size `n`; rad or m, per unit of `s`).
#[derive(Clone, Debug, PartialEq)]
pub struct PathPoint<S: Scalar> {
    /// Joint positions `q(s)`.
    pub q: DVector<S>,
    /// First derivative `q'(s) = dq/ds`.
    pub dq: DVector<S>,
    /// Second derivative `q''(s) = d²q/ds²`.
    pub ddq: DVector<S>,
}

impl<S: Scalar> PathPoint<S> {
    /// A zero point of `n` joints (storage for [`GeometricPath::evaluate_into`]).
    pub fn zeros(n: usize) -> Self {
        Self {
            q: DVector::zeros(n),
            dq: DVector::zeros(n),
            ddq: DVector::zeros(n),
        }
    }
}

/// A geometric path in joint space, parametrised by `s ∈ [0, 1]`. A path is shared between
/// threads (`Sync`): [`crate::topp::check_trajectory`] measures a long motion in two halves at
/// once.
pub trait GeometricPath<S: Scalar = f64>: Sync {
    /// Number of joints `n`.
    fn dof(&self) -> usize;

    /// Writes `q(s)`, `q'(s)`, `q''(s)` into `out` (whose vectors must have size `n`).
    ///
    /// # Errors
    /// [`PathError::OutOfRange`] if `s` is not a finite number in `[0, 1]`,
    /// [`PathError::Dimension`] if `out` has the wrong size.
    fn evaluate_into(&self, s: S, out: &mut PathPoint<S>) -> Result<(), PathError>;

    /// Per joint, an upper bound on `|q_i(s) − q_i(s')|` for all `s, s'` in `[s_a, s_b]`
    /// (`0 ≤ s_a ≤ s_b ≤ 1`; rad or m, size `n`), or `None` when the path cannot bound its
    /// travel between samples (the default). Proofs over a continuum of path positions need it
    /// ([`crate::collision`]'s barrier proof).
    fn joint_travel(&self, s_a: f64, s_b: f64) -> Option<Vec<f64>> {
        let _ = (s_a, s_b);
        None
    }

    /// `q(s)`, `q'(s)`, `q''(s)` in new storage.
    ///
    /// # Errors
    /// As [`GeometricPath::evaluate_into`].
    fn evaluate(&self, s: S) -> Result<PathPoint<S>, PathError> {
        let mut out = PathPoint::zeros(self.dof());
        self.evaluate_into(s, &mut out)?;
        Ok(out)
    }
}

/// Checks `s ∈ [0, 1]` and the size of the output point.
pub(crate) fn check_eval<S: Scalar>(s: S, n: usize, out: &PathPoint<S>) -> Result<(), PathError> {
    let v = s.value();
    if !(0.0..=1.0).contains(&v) {
        return Err(PathError::OutOfRange { s: v });
    }
    for (argument, got) in [
        ("out.q", out.q.len()),
        ("out.dq", out.dq.len()),
        ("out.ddq", out.ddq.len()),
    ] {
        if got != n {
            return Err(PathError::Dimension {
                argument,
                expected: n,
                got,
            });
        }
    }
    Ok(())
}
