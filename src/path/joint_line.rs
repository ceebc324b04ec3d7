//! The straight line in joint space.

use super::{check_eval, GeometricPath, PathError, PathPoint};
use crate::scalar::Scalar;
use nalgebra::DVector;

/// `q(s) = q_a + s (q_b - q_a)`: `q' = q_b - q_a`, `q'' = 0`.
#[derive(Clone, Debug, PartialEq)]
pub struct JointLine {
    start: DVector<f64>,
    delta: DVector<f64>,
}

impl JointLine {
    /// The line from `start` to `end` (same size, finite, not equal).
    ///
    /// # Errors
    /// [`PathError::Dimension`], [`PathError::NonFinite`], [`PathError::ZeroLength`].
    pub fn new(start: &[f64], end: &[f64]) -> Result<Self, PathError> {
        if end.len() != start.len() {
            return Err(PathError::Dimension {
                argument: "end",
                expected: start.len(),
                got: end.len(),
            });
        }
        for (what, v) in [("start", start), ("end", end)] {
            if let Some((index, &value)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
                return Err(PathError::NonFinite { what, index, value });
            }
        }
        let start = DVector::from_column_slice(start);
        let delta = DVector::from_column_slice(end) - &start;
        if delta.norm() <= 1e-12 {
            return Err(PathError::ZeroLength);
        }
        Ok(Self { start, delta })
    }

    /// `q(0)`.
    pub fn start(&self) -> &DVector<f64> {
        &self.start
    }

    /// `q(1) - q(0)` (= `q'`).
    pub fn delta(&self) -> &DVector<f64> {
        &self.delta
    }
}

impl<S: Scalar> GeometricPath<S> for JointLine {
    fn dof(&self) -> usize {
        self.start.len()
    }

    fn evaluate_into(&self, s: S, out: &mut PathPoint<S>) -> Result<(), PathError> {
        check_eval(s, self.start.len(), out)?;
        for i in 0..self.start.len() {
            let d = S::cst(self.delta[i]);
            out.q[i] = S::cst(self.start[i]) + d * s;
            out.dq[i] = d;
            out.ddq[i] = S::zero();
        }
        Ok(())
    }

    /// `|q_b,i − q_a,i| (s_b − s_a)`: exact.
    fn joint_travel(&self, s_a: f64, s_b: f64) -> Option<Vec<f64>> {
        Some(self.delta.iter().map(|d| d.abs() * (s_b - s_a)).collect())
    }
}
