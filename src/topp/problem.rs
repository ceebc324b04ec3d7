//! The discretised problem (5) of one robot, built once: the grid, the path samples, the
//! lowered limits and the admissibility checks. Every free-space backend and the collision
//! problem (13) start from it, so that they see exactly the same grid, rows and bounds, and the
//! path is sampled once.

use std::time::Instant;

use super::error::ToppError;
use super::feasibility::check_admissible_named;
use super::grid::Grid;
use super::limits::Limits;
use super::lowering::lower_limits;
use super::rows::LoweredLimits;
use super::samples::PathSamples;
use super::sampling::sample_path;
use super::settings::FreeSpaceSettings;
use crate::path::GeometricPath;
use crate::robot::RobotModel;

/// One robot's path, limits and settings discretised for problem (5).
///
/// Built by [`FreeSpaceProblem::new`], which checks the inputs once; solved by
/// [`FreeSpaceProblem::solve`] (the backend of `settings.backend`) or
/// [`FreeSpaceProblem::solve_with`] (any NLP solver).
pub struct FreeSpaceProblem<'a> {
    model: &'a RobotModel,
    path: &'a dyn GeometricPath,
    limits: &'a Limits,
    settings: &'a FreeSpaceSettings,
    grid: Grid,
    samples: PathSamples,
    lowered: LoweredLimits,
    prepare_seconds: f64,
}

impl<'a> FreeSpaceProblem<'a> {
    /// Validates the inputs, builds the grid, samples the path (`q, q', q''` and the path
    /// dynamics at the nodes and interval midpoints), lowers the limits and checks that every
    /// grid point and both boundary speeds are admissible.
    ///
    /// # Errors
    /// [`ToppError::InvalidSetting`] (settings, limits, a robot without movable joint),
    /// [`ToppError::Evaluation`] (the path), [`ToppError::GravityExceedsTorque`],
    /// [`ToppError::PointInadmissible`], [`ToppError::BoundarySpeed`].
    pub fn new(
        model: &'a RobotModel,
        path: &'a dyn GeometricPath,
        limits: &'a Limits,
        settings: &'a FreeSpaceSettings,
    ) -> Result<Self, ToppError> {
        let started = Instant::now();
        if model.dof() == 0 {
            return Err(ToppError::InvalidSetting {
                field: "robot".to_string(),
                reason: format!("robot '{}' has no movable joint", model.name()),
            });
        }
        limits.validate(model.dof())?;
        settings.validate()?;
        let grid = settings.grid.build()?;
        let samples = sample_path(model, path, &grid, limits)?;
        let lowered = lower_limits(&grid, &samples, limits);
        check_admissible_named(
            model,
            &grid,
            &lowered,
            settings.start_speed,
            settings.end_speed,
        )?;
        Ok(Self {
            model,
            path,
            limits,
            settings,
            grid,
            samples,
            lowered,
            prepare_seconds: started.elapsed().as_secs_f64(),
        })
    }

    /// The robot.
    pub fn model(&self) -> &'a RobotModel {
        self.model
    }

    /// The path.
    pub fn path(&self) -> &'a dyn GeometricPath {
        self.path
    }

    /// The limits.
    pub fn limits(&self) -> &'a Limits {
        self.limits
    }

    /// The settings it was built with.
    pub fn settings(&self) -> &'a FreeSpaceSettings {
        self.settings
    }

    /// The grid in `s` (`N` intervals).
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The path samples at the `N + 1` nodes and `N` midpoints.
    pub fn samples(&self) -> &PathSamples {
        &self.samples
    }

    /// The limits lowered onto the grid (canonical rows and node bounds of `b`).
    pub fn lowered(&self) -> &LoweredLimits {
        &self.lowered
    }

    /// Path speed at `s = 0` (1/s).
    pub fn start_speed(&self) -> f64 {
        self.settings.start_speed
    }

    /// Path speed at `s = 1` (1/s).
    pub fn end_speed(&self) -> f64 {
        self.settings.end_speed
    }

    /// Wall time of [`FreeSpaceProblem::new`] (s).
    pub fn prepare_seconds(&self) -> f64 {
        self.prepare_seconds
    }

    /// `Σ_k Σ_i (τ_ik / τ_max,i)² Δt_k` of `timing` (a timing on this grid), with the torques at
    /// the interval midpoints from the samples (s).
    pub fn energy_of(&self, timing: &super::Timing) -> f64 {
        let dof = self.model.dof();
        let scale: Vec<f64> = (0..dof)
            .map(|i| {
                self.limits.torque_lower[i]
                    .abs()
                    .max(self.limits.torque_upper[i].abs())
            })
            .collect();
        let mut energy = 0.0;
        for (k, p) in self.samples.midpoints.iter().enumerate() {
            let b_mid = 0.5 * (timing.b[k] + timing.b[k + 1]);
            let dt = timing.t[k + 1] - timing.t[k];
            for (i, scale) in scale.iter().enumerate() {
                let tau = p.m[i] * timing.a[k] + p.c[i] * b_mid + p.g[i];
                energy += (tau / scale).powi(2) * dt;
            }
        }
        energy
    }
}
