//! Limits of the free-space problem, per joint, with defaults from the robot description.

use super::error::ToppError;
use crate::robot::RobotModel;

/// A bound on the Cartesian speed of one frame: `‖v_frame‖ ≤ max_speed`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CartesianSpeedLimit {
    /// Name of the frame (a link or an extra frame of the robot model).
    pub frame: String,
    /// Largest linear speed of the frame origin (m/s).
    pub max_speed: f64,
}

/// Joint limits used by the time-optimal problem (all vectors of length `n` = dof).
///
/// Torques are in N·m (N for prismatic joints), velocities in rad/s (m/s), accelerations in
/// rad/s² (m/s²).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Limits {
    /// Lower torque limits (usually `−effort`).
    pub torque_lower: Vec<f64>,
    /// Upper torque limits (usually `effort`).
    pub torque_upper: Vec<f64>,
    /// Symmetric velocity limits `|q̇_i| ≤ velocity_i`.
    pub velocity: Vec<f64>,
    /// Optional acceleration limits `(lower, upper)`.
    pub acceleration: Option<(Vec<f64>, Vec<f64>)>,
    /// Optional Cartesian speed limits of frames.
    pub cartesian_speed: Vec<CartesianSpeedLimit>,
}

impl Limits {
    /// Symmetric torque limits `±effort` and velocity limits, no acceleration limits.
    pub fn symmetric(effort: &[f64], velocity: &[f64]) -> Self {
        Self {
            torque_lower: effort.iter().map(|e| -e).collect(),
            torque_upper: effort.to_vec(),
            velocity: velocity.to_vec(),
            acceleration: None,
            cartesian_speed: Vec::new(),
        }
    }

    /// The limits of the robot description: torques `±effort`, velocities, no acceleration or
    /// Cartesian limits.
    pub fn from_model(model: &RobotModel) -> Self {
        Self::symmetric(
            model.effort_limits().as_slice(),
            model.velocity_limits().as_slice(),
        )
    }

    /// Number of joints the limits are for.
    pub fn dof(&self) -> usize {
        self.torque_upper.len()
    }

    /// Multiplies every torque limit by `factor` (> 0).
    pub fn scale_torque(mut self, factor: f64) -> Self {
        self.torque_lower.iter_mut().for_each(|v| *v *= factor);
        self.torque_upper.iter_mut().for_each(|v| *v *= factor);
        self
    }

    /// Multiplies every velocity limit by `factor` (> 0).
    pub fn scale_velocity(mut self, factor: f64) -> Self {
        self.velocity.iter_mut().for_each(|v| *v *= factor);
        self
    }

    /// Sets the torque limits of joint `joint` (index in the chain) to `[lower, upper]`.
    pub fn with_torque(mut self, joint: usize, lower: f64, upper: f64) -> Result<Self, ToppError> {
        self.check_joint("torque", joint)?;
        self.torque_lower[joint] = lower;
        self.torque_upper[joint] = upper;
        Ok(self)
    }

    /// Sets the velocity limit of joint `joint`.
    pub fn with_velocity(mut self, joint: usize, velocity: f64) -> Result<Self, ToppError> {
        self.check_joint("velocity", joint)?;
        self.velocity[joint] = velocity;
        Ok(self)
    }

    /// Symmetric acceleration limits `|q̈_i| ≤ acceleration_i` for every joint.
    pub fn with_acceleration(mut self, acceleration: &[f64]) -> Self {
        self.acceleration = Some((
            acceleration.iter().map(|a| -a).collect(),
            acceleration.to_vec(),
        ));
        self
    }

    /// Adds a Cartesian speed limit.
    pub fn with_cartesian_speed(mut self, frame: &str, max_speed: f64) -> Self {
        self.cartesian_speed.push(CartesianSpeedLimit {
            frame: frame.to_string(),
            max_speed,
        });
        self
    }

    fn check_joint(&self, what: &str, joint: usize) -> Result<(), ToppError> {
        if joint >= self.dof() {
            return Err(ToppError::InvalidSetting {
                field: format!("limits.{what}[{joint}]"),
                reason: format!("the robot has {} joints", self.dof()),
            });
        }
        Ok(())
    }

    /// Checks sizes against `dof`, finiteness and ordering; every message names the field.
    pub fn validate(&self, dof: usize) -> Result<(), ToppError> {
        let len = |field: &str, v: &[f64]| {
            if v.len() == dof {
                Ok(())
            } else {
                Err(ToppError::InvalidSetting {
                    field: format!("limits.{field}"),
                    reason: format!("has {} entries, the robot has {dof} joints", v.len()),
                })
            }
        };
        len("torque_lower", &self.torque_lower)?;
        len("torque_upper", &self.torque_upper)?;
        len("velocity", &self.velocity)?;
        for i in 0..dof {
            let (lo, hi) = (self.torque_lower[i], self.torque_upper[i]);
            if lo.is_nan() || hi.is_nan() || lo >= hi {
                return Err(ToppError::InvalidSetting {
                    field: format!("limits.torque[{i}]"),
                    reason: format!("[{lo}, {hi}] is empty or NaN; need lower < upper"),
                });
            }
            let v = self.velocity[i];
            if v.is_nan() || v <= 0.0 {
                return Err(ToppError::InvalidSetting {
                    field: format!("limits.velocity[{i}]"),
                    reason: format!("{v} must be positive (use f64::INFINITY for none)"),
                });
            }
        }
        if let Some((lo, hi)) = &self.acceleration {
            len("acceleration (lower)", lo)?;
            len("acceleration (upper)", hi)?;
            for i in 0..dof {
                if lo[i].is_nan() || hi[i].is_nan() || lo[i] >= hi[i] {
                    return Err(ToppError::InvalidSetting {
                        field: format!("limits.acceleration[{i}]"),
                        reason: format!(
                            "[{}, {}] is empty or NaN; need lower < upper",
                            lo[i], hi[i]
                        ),
                    });
                }
            }
        }
        for (k, c) in self.cartesian_speed.iter().enumerate() {
            if c.max_speed.is_nan() || c.max_speed <= 0.0 {
                return Err(ToppError::InvalidSetting {
                    field: format!("limits.cartesian_speed[{k}].max_speed"),
                    reason: format!("{} must be positive", c.max_speed),
                });
            }
        }
        Ok(())
    }
}
