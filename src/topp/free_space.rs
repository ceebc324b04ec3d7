//! Solving the free-space problem (5) end to end: sampling, checks, transcription, solve,
//! timing, independent check.

use super::check::{check_trajectory, CheckReport, CheckSettings};
use super::error::ToppError;
use super::feasibility::{check_admissible, start_profile};
use super::grid::Grid;
use super::limits::Limits;
use super::sampling::sample_path;
use super::trajectory::Timing;
use super::transcription::{build_free_space_nlp, lower_limits};
use crate::nlp::{
    Multipliers, NlpSolver, NoMonitor, SolveMonitor, SolveStatus, SolveTiming, StartPoint,
};
use crate::path::GeometricPath;
use crate::robot::RobotModel;
use crate::solvers::ipopt::{IpoptOptions, IpoptSolver, OptionValue};

/// How the path parameter is discretised.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub enum GridSpec {
    /// `N` equal intervals.
    Uniform(usize),
    /// Given nodes from 0 to 1, strictly increasing.
    Nodes(Vec<f64>),
}

/// Settings of the free-space problem. Every field documents its default.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeSpaceSettings {
    /// The grid. Default `GridSpec::Uniform(100)`.
    pub grid: GridSpec,
    /// Path speed `ṡ` at `s = 0` (1/s). Default 0 (start at rest).
    pub start_speed: f64,
    /// Path speed `ṡ` at `s = 1` (1/s). Default 0 (end at rest).
    pub end_speed: f64,
    /// Ipopt options. Default: [`FreeSpaceSettings::default_ipopt`].
    pub ipopt: IpoptOptions,
    /// The checker's sampling. Default 1 kHz and 10 samples per interval.
    pub check: CheckSettings,
    /// Largest relative limit violation the checker accepts for a certified motion.
    /// Default `1e-4`.
    pub tolerance: f64,
}

impl FreeSpaceSettings {
    /// Ipopt options tuned for problem (5), which is convex: Mehrotra's predictor-corrector
    /// (`mehrotra_algorithm = yes`, 8–10 iterations for N = 50…1000 instead of 14–21),
    /// `tol = 1e-9`, `bound_relax_factor = 0` (iterates stay inside `b ≥ 0`), adaptive barrier
    /// update, no automatic NLP scaling (the transcription scales
    /// rows and objective itself; Ipopt's gradient-based scaling made it stop 7e-6 short of the
    /// optimum at N = 1000), and MUMPS without its own matrix scaling
    /// (`mumps_scaling = 0`, `mumps_permuting_scaling = 0`; the rows are already scaled to O(1),
    /// and MUMPS's scaling cost more than half of each iteration at N = 1000, measured with
    /// `examples/bench_free_space.rs`).
    pub fn default_ipopt() -> IpoptOptions {
        IpoptOptions {
            tolerance: 1e-9,
            bound_relax_factor: 0.0,
            mu_strategy: crate::solvers::ipopt::MuStrategy::Adaptive,
            ..IpoptOptions::default()
        }
        .with_option("nlp_scaling_method", OptionValue::Str("none".to_string()))
        .with_option("mehrotra_algorithm", OptionValue::Str("yes".to_string()))
        .with_option("mumps_scaling", OptionValue::Int(0))
        .with_option("mumps_permuting_scaling", OptionValue::Int(0))
    }

    /// `N` uniform intervals, other fields default.
    pub fn with_intervals(intervals: usize) -> Self {
        Self {
            grid: GridSpec::Uniform(intervals),
            ..Self::default()
        }
    }
}

impl Default for FreeSpaceSettings {
    fn default() -> Self {
        Self {
            grid: GridSpec::Uniform(100),
            start_speed: 0.0,
            end_speed: 0.0,
            ipopt: Self::default_ipopt(),
            check: CheckSettings::default(),
            tolerance: 1e-4,
        }
    }
}

/// The solution of problem (5): the timing on the grid, the solver's outcome and the checker's
/// report.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FreeSpaceSolution {
    /// Solver status.
    pub status: SolveStatus,
    /// Motion time `T` (s), from the timing.
    pub duration: f64,
    /// Grid values `s_k`, `b_k`, `a_k`, `t_k`.
    pub timing: Timing,
    /// Torques `m a_k + c b_mid + g` at the interval midpoints (`N` rows of `n`), N m.
    pub midpoint_torques: Vec<Vec<f64>>,
    /// Solver iterations.
    pub iterations: usize,
    /// Time of the solver call and of our callbacks (s).
    pub solve_timing: SolveTiming,
    /// Wall time of the whole pipeline (sampling, checks, solve, check) in seconds.
    pub total_seconds: f64,
    /// NLP multipliers (in the order of the NLP's variables and rows).
    pub multipliers: Multipliers,
    /// The independent check of the motion.
    pub check: CheckReport,
    /// The tolerance the check was judged with.
    pub tolerance: f64,
}

impl FreeSpaceSolution {
    /// `true` when the solver succeeded and the checker found no violation above the tolerance:
    /// only then is the motion safe to use.
    pub fn is_certified(&self) -> bool {
        self.status.is_success() && self.check.holds(self.tolerance)
    }
}

/// Solves problem (5) with Ipopt (see [`solve_free_space_with`]).
pub fn solve_free_space(
    model: &RobotModel,
    path: &dyn GeometricPath,
    limits: &Limits,
    settings: &FreeSpaceSettings,
) -> Result<FreeSpaceSolution, ToppError> {
    let solver = IpoptSolver::new(settings.ipopt.clone())?;
    solve_free_space_with(&solver, model, path, limits, settings, &mut NoMonitor)
}

/// Solves problem (5) with any NLP solver: validates the inputs, samples the path, checks that
/// every grid point and the boundary speeds are admissible, transcribes, solves from a feasible
/// start and checks the resulting motion independently.
pub fn solve_free_space_with(
    solver: &dyn NlpSolver,
    model: &RobotModel,
    path: &dyn GeometricPath,
    limits: &Limits,
    settings: &FreeSpaceSettings,
    monitor: &mut dyn SolveMonitor,
) -> Result<FreeSpaceSolution, ToppError> {
    let started = std::time::Instant::now();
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
    check_admissible(&grid, &lowered, settings.start_speed, settings.end_speed).map_err(
        |e| match e {
            ToppError::GravityExceedsTorque {
                s,
                joint,
                lower,
                upper,
                gravity_torque,
                ..
            } => {
                let joint_name = model.joints()[joint].name().to_string();
                ToppError::GravityExceedsTorque {
                    s,
                    joint,
                    joint_name,
                    gravity_torque,
                    lower,
                    upper,
                }
            }
            other => other,
        },
    )?;
    let b_start = start_profile(&grid, &lowered, settings.start_speed, settings.end_speed);
    let problem = build_free_space_nlp(
        &grid,
        &lowered,
        settings.start_speed,
        settings.end_speed,
        &b_start,
    )?;
    let solution = solver.solve_monitored(&problem.nlp, &StartPoint::default(), monitor)?;

    let b: Vec<f64> = problem.b.indices().map(|i| solution.x[i]).collect();
    let timing = Timing::new(&grid, &b)?;
    let midpoint_torques = samples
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
        status: solution.status,
        duration: timing.duration(),
        timing,
        midpoint_torques,
        iterations: solution.iterations,
        solve_timing: solution.timing,
        total_seconds: started.elapsed().as_secs_f64(),
        multipliers: solution.multipliers,
        check,
        tolerance: settings.tolerance,
    })
}
