//! The solution of problem (5), assembled the same way for every backend: the timing of the
//! node values, the midpoint torques and the independent check.

use std::time::Instant;

use super::check::{check_trajectory, CheckReport};
use super::error::ToppError;
use super::problem::FreeSpaceProblem;
use super::trajectory::Timing;
use crate::nlp::{Multipliers, SolveStatus, SolveTiming};

/// The solution of problem (5): the timing on the grid, the solver's outcome and the checker's
/// report.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FreeSpaceSolution {
    /// Solver status.
    pub status: SolveStatus,
    /// The backend that solved it (`ipopt`, `clarabel`, `reachability`, or another NLP
    /// solver's name).
    pub backend: &'static str,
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
    /// Wall time of the whole pipeline (preparing the problem, solve, check) in seconds.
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

    /// The motion of the solution (without its torques and check).
    pub(crate) fn motion(&self) -> FreeSpaceMotion {
        FreeSpaceMotion {
            status: self.status,
            backend: self.backend,
            duration: self.duration,
            timing: self.timing.clone(),
            iterations: self.iterations,
            solve_timing: self.solve_timing,
        }
    }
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

/// What a backend found for problem (5): the node values `b` on the problem's grid, what it
/// reports besides, and when it started. [`FreeSpaceSolution::from_node_values`] makes the
/// solution of it (checked), [`FreeSpaceMotion::from_node_values`] only the motion.
pub(crate) struct NodeValues {
    pub b: Vec<f64>,
    pub outcome: BackendOutcome,
    pub started: Instant,
}

/// The motion of problem (5) as Algorithm I starts from it: the timing and how it was solved,
/// without the midpoint torques and the independent check. The collision solve checks the
/// motion it returns, which is this one only where it already keeps every clearance; checking
/// it beforehand is work the answer does not need (box_conveyor: 1.2 ms of a certified
/// pipeline of 16 to 27 ms, BENCHMARKS.md §22).
#[derive(Debug, Clone)]
pub(crate) struct FreeSpaceMotion {
    pub status: SolveStatus,
    pub backend: &'static str,
    /// Motion time `T` (s).
    pub duration: f64,
    pub timing: Timing,
    pub iterations: usize,
    /// Time of the solver call and of our callbacks (s).
    pub solve_timing: SolveTiming,
}

impl FreeSpaceMotion {
    /// The motion of `values` on `problem`'s grid (see [`motion_timing`]); every free-space
    /// solve, checked or not, is counted here.
    pub(crate) fn from_node_values(
        problem: &FreeSpaceProblem,
        values: &NodeValues,
    ) -> Result<FreeSpaceMotion, ToppError> {
        crate::work_counts::count_free_space_solve();
        let outcome = &values.outcome;
        let timing = motion_timing(problem, &values.b, outcome)?;
        Ok(FreeSpaceMotion {
            status: outcome.status,
            backend: outcome.backend,
            duration: timing.duration(),
            timing,
            iterations: outcome.iterations,
            solve_timing: outcome.timing,
        })
    }
}

/// The timing of the node values `b` of `problem`'s grid: a failed solve whose values are no
/// timing, or one too long to check at the controller rate, is [`ToppError::NotSolved`].
fn motion_timing(
    problem: &FreeSpaceProblem,
    b: &[f64],
    outcome: &BackendOutcome,
) -> Result<Timing, ToppError> {
    let rate_hz = problem.settings().check.rate_hz;
    let timing = match Timing::new(problem.grid(), b) {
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
    let checkable = timing.duration() * rate_hz <= FAILED_SAMPLE_BUDGET;
    if !outcome.status.is_success() && !checkable {
        return Err(ToppError::NotSolved {
            backend: outcome.backend,
            status: outcome.status,
            reason: format!(
                "its iterate lasts T = {:.4e} s, not checked at {rate_hz} Hz",
                timing.duration(),
            ),
        });
    }
    Ok(timing)
}

impl FreeSpaceSolution {
    /// The timing of the node values of `values` on `problem`'s grid, the midpoint torques and
    /// the independent check, as a solution.
    pub(crate) fn from_node_values(
        problem: &FreeSpaceProblem,
        values: NodeValues,
    ) -> Result<FreeSpaceSolution, ToppError> {
        let settings = problem.settings();
        let FreeSpaceMotion {
            status,
            backend,
            duration,
            timing,
            iterations,
            solve_timing,
        } = FreeSpaceMotion::from_node_values(problem, &values)?;
        let dof = problem.model().dof();
        let midpoint_torques = problem
            .samples()
            .midpoints
            .iter()
            .enumerate()
            .map(|(k, p)| {
                let b_mid = 0.5 * (timing.b[k] + timing.b[k + 1]);
                (0..dof)
                    .map(|i| p.m[i] * timing.a[k] + p.c[i] * b_mid + p.g[i])
                    .collect()
            })
            .collect();
        let check = check_trajectory(
            problem.model(),
            problem.path(),
            &timing,
            problem.limits(),
            &settings.check,
        )?;
        Ok(FreeSpaceSolution {
            status,
            backend,
            duration,
            timing,
            midpoint_torques,
            iterations,
            solve_timing,
            total_seconds: problem.prepare_seconds() + values.started.elapsed().as_secs_f64(),
            multipliers: values.outcome.multipliers,
            check,
            tolerance: settings.tolerance,
        })
    }
}
