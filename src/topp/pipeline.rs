//! The steps every free-space backend shares: before the solve (validation, grid, sampling,
//! lowering, admissibility) and after it (timing, midpoint torques, the independent check).
//!
//! [`super::solve_free_space_with`] (Ipopt and any [`crate::nlp::NlpSolver`]), the native
//! ([`super::reachability`]) and the conic ([`super::socp`]) backends all use these helpers, so
//! that every backend sees exactly the same grid, rows and bounds and is judged by the same
//! checker.

use std::time::Instant;

use super::check::check_trajectory;
use super::error::ToppError;
use super::feasibility::check_admissible_named;
use super::free_space::{FreeSpaceSettings, FreeSpaceSolution, GridSpec};
use super::grid::Grid;
use super::limits::Limits;
use super::samples::PathSamples;
use super::sampling::sample_path;
use super::trajectory::Timing;
use super::transcription::{lower_limits, LoweredLimits};
use crate::nlp::{Multipliers, SolveStatus, SolveTiming};
use crate::path::GeometricPath;
use crate::robot::RobotModel;

/// The discretised problem (5), ready for a backend.
pub(crate) struct Prepared {
    /// When the backend's pipeline started (for `FreeSpaceSolution::total_seconds`).
    pub started: Instant,
    pub grid: Grid,
    pub samples: PathSamples,
    pub lowered: LoweredLimits,
}

/// Validates the inputs, builds the grid, samples the path, lowers the limits and checks that
/// every grid point and both boundary speeds are admissible (the checks of
/// [`super::solve_free_space_with`], with the same errors).
pub(crate) fn prepare(
    model: &RobotModel,
    path: &dyn GeometricPath,
    limits: &Limits,
    settings: &FreeSpaceSettings,
    started: Instant,
) -> Result<Prepared, ToppError> {
    if model.dof() == 0 {
        return Err(ToppError::InvalidSetting {
            field: "robot".to_string(),
            reason: format!("robot '{}' has no movable joint", model.name()),
        });
    }
    limits.validate(model.dof())?;
    if !(settings.tolerance.is_finite() && settings.tolerance >= 0.0) {
        return Err(ToppError::InvalidSetting {
            field: "tolerance".to_string(),
            reason: format!("{} must be a number >= 0", settings.tolerance),
        });
    }
    let grid = match &settings.grid {
        GridSpec::Uniform(n) => Grid::uniform(*n)?,
        GridSpec::Nodes(nodes) => Grid::from_nodes(nodes.clone())?,
    };
    let samples = sample_path(model, path, &grid, limits)?;
    let lowered = lower_limits(&grid, &samples, limits);
    check_admissible_named(
        model,
        &grid,
        &lowered,
        settings.start_speed,
        settings.end_speed,
    )?;
    Ok(Prepared {
        started,
        grid,
        samples,
        lowered,
    })
}

/// What a backend reports besides the node values `b`.
pub(crate) struct BackendOutcome {
    pub backend: &'static str,
    pub status: SolveStatus,
    pub iterations: usize,
    pub timing: SolveTiming,
    pub multipliers: Multipliers,
}

/// Most checker samples spent on the iterate of a backend that did not succeed: beyond it the
/// "motion" (hours long, from an infeasibility certificate or an iteration limit) is refused with
/// [`ToppError::NotSolved`] instead of being sampled at the controller rate.
const FAILED_SAMPLE_BUDGET: f64 = 1e6;

/// The timing of `b`, the midpoint torques and the independent check, as a solution.
pub(crate) fn finish(
    model: &RobotModel,
    path: &dyn GeometricPath,
    limits: &Limits,
    settings: &FreeSpaceSettings,
    prepared: &Prepared,
    b: &[f64],
    outcome: BackendOutcome,
) -> Result<FreeSpaceSolution, ToppError> {
    let timing = match Timing::new(&prepared.grid, b) {
        Ok(t) => t,
        Err(e) if !outcome.status.is_success() => {
            return Err(ToppError::NotSolved {
                backend: outcome.backend,
                status: outcome.status,
                reason: format!("its node values are not a timing ({e})"),
            })
        }
        Err(e) => return Err(e),
    };
    // NaN-safe: a NaN duration is not checkable either.
    let checkable = timing.duration() * settings.check.rate_hz <= FAILED_SAMPLE_BUDGET;
    if !outcome.status.is_success() && !checkable {
        return Err(ToppError::NotSolved {
            backend: outcome.backend,
            status: outcome.status,
            reason: format!(
                "its iterate lasts T = {:.4e} s, not checked at {} Hz",
                timing.duration(),
                settings.check.rate_hz
            ),
        });
    }
    let midpoint_torques = prepared
        .samples
        .midpoints
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let b_mid = 0.5 * (timing.b[k] + timing.b[k + 1]);
            (0..model.dof())
                .map(|i| p.m[i] * timing.a[k] + p.c[i] * b_mid + p.g[i])
                .collect()
        })
        .collect();
    let check = check_trajectory(model, path, &timing, limits, &settings.check)?;
    Ok(FreeSpaceSolution {
        status: outcome.status,
        duration: timing.duration(),
        timing,
        midpoint_torques,
        iterations: outcome.iterations,
        solve_timing: outcome.timing,
        total_seconds: prepared.started.elapsed().as_secs_f64(),
        multipliers: outcome.multipliers,
        check,
        tolerance: settings.tolerance,
    })
}
