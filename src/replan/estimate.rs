//! A constant-velocity estimate of an obstacle's motion from noisy position measurements, with
//! the uncertainty of its prediction (for the closed loop of `examples/online_box.rs`).
//!
//! # The model
//! Per world axis, the obstacle's position is `p(t) = p_r + v (t − t_r)` (`t_r` the latest
//! measurement time) and each measurement is `z_i = p(t_i) + n_i` with independent Gaussian
//! noise `n_i ~ N(0, σ²)`. The estimate is the least-squares fit over the last `W` measurements
//! (a sliding window, so that a change of speed is forgotten after `W` samples) with a Gaussian
//! prior `v ~ N(v₀, σ_v²)` on the velocity (the first estimate, `σ_v` per axis: a box on a
//! conveyor is known to move along it; the prior also makes one measurement enough): the normal
//! equations `J x = r` of `x = (p_r, v)` with `J = Σ h_i h_iᵀ / σ² + diag(0, 1/σ_v²)`,
//! `h_i = (1, t_i − t_r)`, and the posterior covariance `J⁻¹`. The predicted position at `t` has variance `h(t)ᵀ J⁻¹ h(t)` per axis, `h(t) =
//! (1, t − t_r)`; [`Estimate::margin`] is `k` standard deviations of the predicted position's
//! norm, `k √(Σ_axes h(t)ᵀ J_a⁻¹ h(t))`, the largest over a time span (at one of its ends: the
//! variance is convex in `t`). Growing the obstacle by that margin
//! ([`crate::collision::CollisionScene::with_obstacle_estimate`]) keeps the true obstacle
//! inside the grown one with high probability (3 σ per axis: 99.7 %) while it moves at
//! constant velocity; accelerations are not in the model.

use std::collections::VecDeque;

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

use crate::geometry::{GeometryError, Motion};
use crate::spatial::Pose;

use super::replanner::ReplanError;

/// A sliding-window least-squares estimator of a constant-velocity motion (see the module
/// documentation).
#[derive(Debug, Clone)]
pub struct ConstantVelocityEstimator {
    window: usize,
    noise_std: f64,
    prior_velocity: Vector3<f64>,
    prior_velocity_std: Vector3<f64>,
    measurements: VecDeque<(f64, Vector3<f64>)>,
}

impl ConstantVelocityEstimator {
    /// An estimator over the last `window` measurements (at least 1) with measurement noise
    /// `noise_std` (m, > 0, per axis) and the prior velocity `prior_velocity` (m/s, world) of
    /// standard deviations `prior_velocity_std` (m/s, > 0, per world axis).
    ///
    /// # Errors
    /// [`ReplanError::InvalidSetting`] naming the argument.
    pub fn new(
        window: usize,
        noise_std: f64,
        prior_velocity: Vector3<f64>,
        prior_velocity_std: Vector3<f64>,
    ) -> Result<Self, ReplanError> {
        let invalid = |field: &str, reason: String| ReplanError::InvalidSetting {
            field: format!("estimator.{field}"),
            reason,
        };
        if window < 1 {
            return Err(invalid("window", "must be at least 1 measurement".into()));
        }
        let stds = std::iter::once(("noise_std", noise_std)).chain(
            prior_velocity_std
                .iter()
                .map(|v| ("prior_velocity_std", *v)),
        );
        for (field, v) in stds {
            if !(v.is_finite() && v > 0.0) {
                return Err(invalid(field, format!("{v} must be a finite number > 0")));
            }
        }
        if prior_velocity.iter().any(|v| !v.is_finite()) {
            return Err(invalid(
                "prior_velocity",
                format!("{prior_velocity:?} must be finite"),
            ));
        }
        Ok(Self {
            window,
            noise_std,
            prior_velocity,
            prior_velocity_std,
            measurements: VecDeque::with_capacity(window + 1),
        })
    }

    /// Adds the position `position` (m, world) measured at time `t` (s, after the previous
    /// measurement); the oldest measurement leaves a full window.
    ///
    /// # Errors
    /// [`ReplanError::InvalidSetting`] for a non-finite value or a time not after the last one.
    pub fn add_measurement(&mut self, t: f64, position: Vector3<f64>) -> Result<(), ReplanError> {
        let invalid = |reason: String| ReplanError::InvalidSetting {
            field: "measurement".to_string(),
            reason,
        };
        if !t.is_finite() || position.iter().any(|v| !v.is_finite()) {
            return Err(invalid(format!(
                "time {t} s and position {position:?} must be finite"
            )));
        }
        if let Some(&(last, _)) = self.measurements.back() {
            if t <= last {
                return Err(invalid(format!(
                    "time {t} s is not after the previous measurement's {last} s"
                )));
            }
        }
        self.measurements.push_back((t, position));
        if self.measurements.len() > self.window {
            self.measurements.pop_front();
        }
        Ok(())
    }

    /// The estimate from the measurements in the window, `None` before the first one.
    pub fn estimate(&self) -> Option<Estimate> {
        let &(t_r, _) = self.measurements.back()?;
        let w = 1.0 / (self.noise_std * self.noise_std);
        let mut data = Matrix2::zeros();
        for &(t, _) in &self.measurements {
            let h = Vector2::new(1.0, t - t_r);
            data += h * h.transpose() * w;
        }
        let mut position = Vector3::zeros();
        let mut velocity = Vector3::zeros();
        let mut covariance = [Matrix2::zeros(); 3];
        for axis in 0..3 {
            let prior = 1.0 / self.prior_velocity_std[axis].powi(2);
            let mut information = data;
            information[(1, 1)] += prior;
            // J is positive definite: one measurement fixes p_r, the prior fixes v.
            covariance[axis] = information
                .try_inverse()
                .expect("the information matrix is positive definite");
            let mut rhs = Vector2::new(0.0, self.prior_velocity[axis] * prior);
            for &(t, z) in &self.measurements {
                rhs += Vector2::new(1.0, t - t_r) * (z[axis] * w);
            }
            let x = covariance[axis] * rhs;
            position[axis] = x[0];
            velocity[axis] = x[1];
        }
        Some(Estimate {
            time: t_r,
            position,
            velocity,
            covariance,
        })
    }
}

/// A constant-velocity estimate: position at [`Estimate::time`], velocity, and the posterior
/// covariance of `(position, velocity)` per world axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// Time of the latest measurement (s).
    pub time: f64,
    /// Estimated position then (m, world).
    pub position: Vector3<f64>,
    /// Estimated velocity (m/s, world).
    pub velocity: Vector3<f64>,
    /// Covariance of `(position, velocity)` per world axis (m², m²/s, m²/s²).
    pub covariance: [Matrix2<f64>; 3],
}

impl Estimate {
    /// The predicted position at time `t` (m, world).
    pub fn position_at(&self, t: f64) -> Vector3<f64> {
        self.position + self.velocity * (t - self.time)
    }

    /// Standard deviation of the norm of the predicted position error at `t` (m):
    /// `√(Σ_axes h(t)ᵀ P_a h(t))`.
    pub fn position_std_at(&self, t: f64) -> f64 {
        let h = Vector2::new(1.0, t - self.time);
        self.covariance
            .iter()
            .map(|p| (h.transpose() * p * h)[(0, 0)])
            .sum::<f64>()
            .max(0.0)
            .sqrt()
    }

    /// `sigmas` standard deviations of the predicted position over `[t_from, t_to]` (m, the
    /// largest, at one of the ends).
    pub fn margin(&self, t_from: f64, t_to: f64, sigmas: f64) -> f64 {
        sigmas * self.position_std_at(t_from).max(self.position_std_at(t_to))
    }

    /// Whether the estimate cannot tell the obstacle from one at rest: every velocity
    /// component within `sigmas` of its standard deviations of zero. An obstacle predicted at
    /// rest ([`Motion::Static`] at [`Estimate::position_at`]) is decided before any NLP
    /// ([`crate::collision::rest_clearances`]), and a margin of as many standard deviations
    /// covers the creep the estimate allows over its horizon.
    pub fn at_rest(&self, sigmas: f64) -> bool {
        (0..3).all(|a| self.velocity[a].abs() <= sigmas * self.covariance[a][(1, 1)].sqrt())
    }

    /// The predicted motion of a frame with orientation `rotation` (constant; the estimate
    /// has no angular velocity), on the obstacles' clock.
    ///
    /// # Errors
    /// As [`Motion::constant_velocity`] (a rotation that is not one).
    pub fn motion(&self, rotation: Matrix3<f64>) -> Result<Motion, GeometryError> {
        Motion::constant_velocity(
            Pose::new(rotation, self.position_at(0.0)),
            self.velocity,
            Vector3::zeros(),
        )
    }
}
