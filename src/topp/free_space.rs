//! Solving the free-space problem (5): one front over every backend
//! ([`FreeSpaceBackend`]), the NLP path (Ipopt or any [`NlpSolver`]) and the Ipopt warm start.
//!
//! Every backend starts from the same [`FreeSpaceProblem`] (sampling, lowering and the
//! admissibility checks, done once) and ends in its node values, which
//! [`FreeSpaceSolution::from_node_values`] makes the solution (timing, midpoint torques, the
//! independent check) or, for Algorithm I, `FreeSpaceMotion::from_node_values` the motion alone.

use std::time::Instant;

use super::error::ToppError;
use super::feasibility::start_profile;
use super::limits::Limits;
use super::problem::FreeSpaceProblem;
use super::reachability::{
    greedy_profile, reachability_node_values, reachability_profile, solve_by_reachability,
    GreedyOptimality,
};
use super::settings::{FreeSpaceBackend, FreeSpaceSettings};
use super::socp::solve_by_socp;
use super::solution::{BackendOutcome, FreeSpaceMotion, FreeSpaceSolution, NodeValues};
use super::transcription::{build_free_space_nlp, FreeSpaceNlp};
use crate::nlp::{NlpSolution, NlpSolver, NoMonitor, SolveMonitor, StartPoint};
use crate::path::GeometricPath;
use crate::robot::RobotModel;
use crate::solvers::ipopt::IpoptSolver;

/// Solves problem (5) with `settings.backend`: [`FreeSpaceProblem::new`], then
/// [`FreeSpaceProblem::solve`].
///
/// # Example
/// ```
/// use toppath::experiments::box_conveyor;
/// use toppath::topp::{solve_free_space, FreeSpaceBackend, FreeSpaceSettings};
///
/// let model = box_conveyor::robot().unwrap();
/// let limits = box_conveyor::limits(&model);
/// let settings = FreeSpaceSettings::with_intervals(200).with_backend(FreeSpaceBackend::Reachability);
/// let sol = solve_free_space(&model, &box_conveyor::path(), &limits, &settings).unwrap();
/// assert!(sol.is_certified());
/// assert!((sol.duration - 0.8736).abs() < 2e-3);
/// ```
///
/// # Errors
/// Those of [`FreeSpaceProblem::new`] and [`FreeSpaceProblem::solve`].
pub fn solve_free_space(
    model: &RobotModel,
    path: &dyn GeometricPath,
    limits: &Limits,
    settings: &FreeSpaceSettings,
) -> Result<FreeSpaceSolution, ToppError> {
    FreeSpaceProblem::new(model, path, limits, settings)?.solve()
}

/// Solves problem (5) with any NLP solver (`settings.backend` is not used):
/// [`FreeSpaceProblem::new`], then [`FreeSpaceProblem::solve_with`].
///
/// # Errors
/// Those of [`FreeSpaceProblem::new`] and [`FreeSpaceProblem::solve_with`].
pub fn solve_free_space_with(
    solver: &dyn NlpSolver,
    model: &RobotModel,
    path: &dyn GeometricPath,
    limits: &Limits,
    settings: &FreeSpaceSettings,
    monitor: &mut dyn SolveMonitor,
) -> Result<FreeSpaceSolution, ToppError> {
    FreeSpaceProblem::new(model, path, limits, settings)?.solve_with(solver, monitor)
}

impl FreeSpaceProblem<'_> {
    /// Solves the problem with the backend of its settings.
    ///
    /// # Errors
    /// [`ToppError::NotControllable`] or [`ToppError::BoundarySpeed`] when the limits admit no
    /// motion (found by the reachability analysis before any solve), [`ToppError::Solver`] when
    /// the solver cannot run, [`ToppError::NotSolved`] when it ends without a checkable motion.
    pub fn solve(&self) -> Result<FreeSpaceSolution, ToppError> {
        FreeSpaceSolution::from_node_values(self, self.node_values()?)
    }

    /// As [`FreeSpaceProblem::solve`], the motion alone: Algorithm I checks the motion it
    /// returns, and this one only where it is the answer.
    ///
    /// # Errors
    /// As [`FreeSpaceProblem::solve`].
    pub(crate) fn solve_motion(&self) -> Result<FreeSpaceMotion, ToppError> {
        FreeSpaceMotion::from_node_values(self, &self.node_values()?)
    }

    /// The node values of the backend of the settings.
    fn node_values(&self) -> Result<NodeValues, ToppError> {
        match &self.settings().backend {
            FreeSpaceBackend::Ipopt(options) => {
                let solver = IpoptSolver::new(options.clone())?;
                self.node_values_with(&solver, &mut NoMonitor)
            }
            FreeSpaceBackend::Clarabel(options) => solve_by_socp(self, options),
            FreeSpaceBackend::Reachability => solve_by_reachability(self),
            FreeSpaceBackend::ReachabilityThenIpopt(options) => {
                // Decided on the profile, before its check: Ipopt's solution is checked instead.
                let (profile, started) = greedy_profile(self)?;
                if profile.optimality == GreedyOptimality::Certified {
                    return Ok(reachability_node_values(profile, started));
                }
                let solver = IpoptSolver::new(options.clone())?;
                self.node_values_with(&solver, &mut NoMonitor)
            }
        }
    }

    /// Solves the NLP of problem (5) with `solver` from a feasible start
    /// ([`start_profile`]), after the reachability analysis's backward pass has confirmed that
    /// the limits admit a motion (linear in N, exact on these rows, 0.3 ms at N = 1000: it
    /// names the node where the controllable set empties, where Ipopt would run to its
    /// iteration limit on an infeasible problem).
    ///
    /// # Errors
    /// As [`FreeSpaceProblem::solve`].
    pub fn solve_with(
        &self,
        solver: &dyn NlpSolver,
        monitor: &mut dyn SolveMonitor,
    ) -> Result<FreeSpaceSolution, ToppError> {
        FreeSpaceSolution::from_node_values(self, self.node_values_with(solver, monitor)?)
    }

    /// The node values of [`FreeSpaceProblem::solve_with`].
    fn node_values_with(
        &self,
        solver: &dyn NlpSolver,
        monitor: &mut dyn SolveMonitor,
    ) -> Result<NodeValues, ToppError> {
        let started = Instant::now();
        let (grid, lowered) = (self.grid(), self.lowered());
        let (start_speed, end_speed) = (self.start_speed(), self.end_speed());
        reachability_profile(grid, lowered, start_speed, end_speed)?;
        let b_start = start_profile(grid, lowered, start_speed, end_speed);
        let problem = build_free_space_nlp(grid, lowered, start_speed, end_speed, &b_start)?;
        let solution = solver.solve_monitored(&problem.nlp, &StartPoint::default(), monitor)?;
        let (b, outcome) = node_values(solver, &problem, solution);
        Ok(NodeValues {
            b,
            outcome,
            started,
        })
    }
}

/// Solves problem (5) with Ipopt (`settings.backend` must be [`FreeSpaceBackend::Ipopt`]) from a
/// previous solution: its node values `b` as the start point and, when the options'
/// `warm_start` is on, its multipliers (`warm_start_init_point = yes`).
///
/// `previous` must come from an Ipopt solve of a problem with the same NLP structure: the same
/// grid and the same rows (e.g. other boundary speeds, or limits changed so little that the
/// presolve keeps the same rows); otherwise Ipopt's start point is rejected with a
/// [`crate::nlp::SolveError::InvalidStart`] that gives the sizes. Without `warm_start` only the
/// primal point is used (the multipliers start from Ipopt's defaults).
///
/// # Errors
/// [`ToppError::InvalidSetting`] for another backend or a previous solution on another grid;
/// otherwise as [`FreeSpaceProblem::solve`].
pub fn solve_free_space_warm(
    model: &RobotModel,
    path: &dyn GeometricPath,
    limits: &Limits,
    settings: &FreeSpaceSettings,
    previous: &FreeSpaceSolution,
) -> Result<FreeSpaceSolution, ToppError> {
    let Some(options) = settings.backend.ipopt_options() else {
        return Err(ToppError::InvalidSetting {
            field: "backend".to_string(),
            reason: format!(
                "a warm start needs the Ipopt backend, not {}",
                settings.backend.name()
            ),
        });
    };
    let solver = IpoptSolver::new(options.clone())?;
    let problem = FreeSpaceProblem::new(model, path, limits, settings)?;
    let started = Instant::now();
    let n = problem.grid().intervals();
    if previous.timing.b.len() != n + 1 {
        return Err(ToppError::InvalidSetting {
            field: "previous".to_string(),
            reason: format!(
                "the previous solution has {} nodes, this grid {}",
                previous.timing.b.len(),
                n + 1
            ),
        });
    }
    // build_free_space_nlp clamps the start into (0, b_max] and sets the fixed boundary nodes.
    let nlp = build_free_space_nlp(
        problem.grid(),
        problem.lowered(),
        problem.start_speed(),
        problem.end_speed(),
        &previous.timing.b,
    )?;
    let start = StartPoint {
        x: Some(nlp.nlp.initial_point().to_vec()),
        multipliers: options.warm_start.then(|| previous.multipliers.clone()),
    };
    let solution = solver.solve_monitored(&nlp.nlp, &start, &mut NoMonitor)?;
    let (b, outcome) = node_values(&solver, &nlp, solution);
    FreeSpaceSolution::from_node_values(
        &problem,
        NodeValues {
            b,
            outcome,
            started,
        },
    )
}

/// The node values `b` of an NLP solution of problem (5) and what the solver reports.
fn node_values(
    solver: &dyn NlpSolver,
    nlp: &FreeSpaceNlp,
    solution: NlpSolution,
) -> (Vec<f64>, BackendOutcome) {
    let b = nlp.b.indices().map(|i| solution.x[i]).collect();
    let outcome = BackendOutcome {
        backend: solver.name(),
        status: solution.status,
        iterations: solution.iterations,
        timing: solution.timing,
        multipliers: solution.multipliers,
    };
    (b, outcome)
}
