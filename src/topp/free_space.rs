//! Solving the free-space problem (5) end to end: sampling, checks, transcription, solve,
//! timing, independent check.

use super::check::{CheckReport, CheckSettings};
use super::error::ToppError;
use super::feasibility::start_profile;
use super::limits::Limits;
use super::pipeline;
use super::reachability::reachability_profile;
use super::trajectory::Timing;
use super::transcription::build_free_space_nlp;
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
    /// optimum at N = 1000), and MUMPS tuned for banded systems
    /// ([`IpoptOptions::with_lean_mumps`], [`IpoptOptions::with_nested_dissection`]: no matrix
    /// scaling, no unneeded refinement, nested-dissection ordering; 3.5x faster per iteration
    /// at N = 1000, measured with `examples/bench_free_space.rs`).
    pub fn default_ipopt() -> IpoptOptions {
        IpoptOptions {
            tolerance: 1e-9,
            bound_relax_factor: 0.0,
            mu_strategy: crate::solvers::ipopt::MuStrategy::Adaptive,
            ..IpoptOptions::default()
        }
        .with_option("nlp_scaling_method", OptionValue::Str("none".to_string()))
        .with_option("mehrotra_algorithm", OptionValue::Str("yes".to_string()))
        .with_lean_mumps()
        .with_nested_dissection()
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
/// every grid point and the boundary speeds are admissible and that the limits admit a motion
/// ([`super::reachability_profile`]: an infeasible problem is [`ToppError::NotControllable`] or
/// [`ToppError::BoundarySpeed`] before any solve), transcribes, solves from a feasible start and
/// checks the resulting motion independently.
pub fn solve_free_space_with(
    solver: &dyn NlpSolver,
    model: &RobotModel,
    path: &dyn GeometricPath,
    limits: &Limits,
    settings: &FreeSpaceSettings,
    monitor: &mut dyn SolveMonitor,
) -> Result<FreeSpaceSolution, ToppError> {
    let prepared = pipeline::prepare(model, path, limits, settings, std::time::Instant::now())?;
    let (grid, lowered) = (&prepared.grid, &prepared.lowered);
    // Whether the limits admit a motion at all: the reachability analysis's backward pass
    // (linear in N, exact on these rows, 0.3 ms at N = 1000) names the node where the
    // controllable set empties or the start speeds that can be continued, where Ipopt would
    // run to its iteration limit on an infeasible problem.
    reachability_profile(grid, lowered, settings.start_speed, settings.end_speed)?;
    let b_start = start_profile(grid, lowered, settings.start_speed, settings.end_speed);
    let problem = build_free_space_nlp(
        grid,
        lowered,
        settings.start_speed,
        settings.end_speed,
        &b_start,
    )?;
    let solution = solver.solve_monitored(&problem.nlp, &StartPoint::default(), monitor)?;
    let b: Vec<f64> = problem.b.indices().map(|i| solution.x[i]).collect();
    let outcome = pipeline::BackendOutcome {
        backend: "Ipopt",
        status: solution.status,
        iterations: solution.iterations,
        timing: solution.timing,
        multipliers: solution.multipliers,
    };
    pipeline::finish(model, path, limits, settings, &prepared, &b, outcome)
}
