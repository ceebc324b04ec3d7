//! One front for every free-space backend, and the Ipopt warm start from a previous solution.

use std::time::Instant;

use super::error::ToppError;
use super::free_space::{solve_free_space, FreeSpaceSettings, FreeSpaceSolution};
use super::limits::Limits;
use super::pipeline::{finish, prepare, BackendOutcome};
use super::reachability::solve_free_space_reachability;
use super::socp::solve_free_space_socp;
use super::transcription::build_free_space_nlp;
use crate::nlp::{NlpSolver, NoMonitor, StartPoint};
use crate::path::GeometricPath;
use crate::robot::RobotModel;
use crate::solvers::clarabel::ClarabelOptions;
use crate::solvers::ipopt::IpoptSolver;

/// Which solver runs problem (5). All three see the same grid, rows, bounds and boundary speeds
/// and are judged by the same checker, so their `T` can be compared on one grid.
#[derive(Debug, Clone, PartialEq)]
pub enum FreeSpaceBackend {
    /// Ipopt on the NLP of [`super::build_free_space_nlp`], with `FreeSpaceSettings::ipopt`
    /// ([`solve_free_space`]).
    Ipopt,
    /// Clarabel on the SOCP of [`super::socp`] ([`super::solve_free_space_socp`]).
    Clarabel(ClarabelOptions),
    /// The native reachability analysis of [`super::reachability`]
    /// ([`super::solve_free_space_reachability`]); no external solver.
    Reachability,
}

impl FreeSpaceBackend {
    /// A short name for tables: `ipopt`, `clarabel`, `reachability`.
    pub fn name(&self) -> &'static str {
        match self {
            FreeSpaceBackend::Ipopt => "ipopt",
            FreeSpaceBackend::Clarabel(_) => "clarabel",
            FreeSpaceBackend::Reachability => "reachability",
        }
    }
}

/// Solves problem (5) with `backend`.
pub fn solve_free_space_by(
    backend: &FreeSpaceBackend,
    model: &RobotModel,
    path: &dyn GeometricPath,
    limits: &Limits,
    settings: &FreeSpaceSettings,
) -> Result<FreeSpaceSolution, ToppError> {
    match backend {
        FreeSpaceBackend::Ipopt => solve_free_space(model, path, limits, settings),
        FreeSpaceBackend::Clarabel(options) => {
            solve_free_space_socp(model, path, limits, settings, options)
        }
        FreeSpaceBackend::Reachability => {
            solve_free_space_reachability(model, path, limits, settings)
        }
    }
}

/// Solves problem (5) with Ipopt from a previous solution: its node values `b` as the start
/// point and, when `settings.ipopt.warm_start` is on, its multipliers
/// (`warm_start_init_point = yes`).
///
/// `previous` must come from an Ipopt solve of a problem with the same NLP structure: the same
/// grid and the same rows (e.g. other boundary speeds, or limits changed so little that the
/// presolve keeps the same rows); otherwise Ipopt's start point is rejected with a
/// [`crate::nlp::SolveError::InvalidStart`] that gives the sizes. Without `warm_start` only the
/// primal point is used (the multipliers start from Ipopt's defaults).
pub fn solve_free_space_warm(
    model: &RobotModel,
    path: &dyn GeometricPath,
    limits: &Limits,
    settings: &FreeSpaceSettings,
    previous: &FreeSpaceSolution,
) -> Result<FreeSpaceSolution, ToppError> {
    let started = Instant::now();
    let solver = IpoptSolver::new(settings.ipopt.clone())?;
    let prepared = prepare(model, path, limits, settings, started)?;
    let n = prepared.grid.intervals();
    let b_start = if previous.timing.b.len() == n + 1 {
        previous.timing.b.clone()
    } else {
        return Err(ToppError::InvalidSetting {
            field: "previous".to_string(),
            reason: format!(
                "the previous solution has {} nodes, this grid {}",
                previous.timing.b.len(),
                n + 1
            ),
        });
    };
    // build_free_space_nlp clamps the start into (0, b_max] and sets the fixed boundary nodes.
    let problem = build_free_space_nlp(
        &prepared.grid,
        &prepared.lowered,
        settings.start_speed,
        settings.end_speed,
        &b_start,
    )?;
    let start = StartPoint {
        x: Some(problem.nlp.initial_point().to_vec()),
        multipliers: settings
            .ipopt
            .warm_start
            .then(|| previous.multipliers.clone()),
    };
    let solution = solver.solve_monitored(&problem.nlp, &start, &mut NoMonitor)?;
    let b: Vec<f64> = problem.b.indices().map(|i| solution.x[i]).collect();
    let outcome = BackendOutcome {
        backend: "ipopt",
        status: solution.status,
        iterations: solution.iterations,
        timing: solution.timing,
        multipliers: solution.multipliers,
    };
    finish(model, path, limits, settings, &prepared, &b, outcome)
}
