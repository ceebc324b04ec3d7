//! The result of a collision solve: status, timing, per-round reports and the certification.

use crate::nlp::{NamedMultipliers, SolveStatus};
use crate::topp::{CheckReport, Timing};

use super::clearance::PairClearance;
use super::intervals::CriticalRanges;

/// How a collision solve ended.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub enum CollisionStatus {
    /// The fine check certifies every clearance and limit. The solver converged, or the message
    /// says that it did not and the motion may not be time-optimal.
    Certified,
    /// The solver failed in a round (its status is attached).
    SolverFailed(SolveStatus),
    /// The rounds ran out before the fine check certified the motion.
    NotCertified,
    /// No timing keeps a pair apart: an obstacle at rest comes closer than `ε` to the path.
    CannotBeAvoided,
}

/// One solve–certify round.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RoundReport {
    /// The solver's status.
    pub status: SolveStatus,
    /// The backend that produced the round's solution (`Ipopt`, `native`).
    pub backend: &'static str,
    /// Iterations.
    pub iterations: usize,
    /// Solve wall time (s).
    pub solve_seconds: f64,
    /// Of it in our NLP callbacks (s). Not in result.json (which keeps its wall times to
    /// `solve_seconds` and `total_seconds`).
    #[serde(skip)]
    pub callback_seconds: f64,
    /// Of it in factorising and solving the Newton systems (s), when toppath's linear solver
    /// does that (0 with MUMPS: unmeasured, inside the solver). Not in result.json.
    #[serde(skip)]
    pub linear_solver_seconds: f64,
    /// Number of constrained (pair, node) and (pair, interior point) combinations.
    pub active_constraints: usize,
    /// Smallest margin `distance − ε` on the fine grid after the round (m).
    pub worst_margin: f64,
}

impl std::fmt::Display for RoundReport {
    /// One line: status, iterations, solve time, constraints and the worst margin.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{:?}, {} iterations, {:.1} ms, {} constrained (pair, point)s, worst margin {:+.2e} m",
            self.status,
            self.iterations,
            1e3 * self.solve_seconds,
            self.active_constraints,
            self.worst_margin
        )
    }
}

/// The result of [`super::solve_collision`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CollisionSolution {
    /// How it ended.
    pub status: CollisionStatus,
    /// What is missing when not certified (pair, where, by how much); for a certified motion,
    /// empty, or why it may not be time-optimal (a solve that did not converge).
    pub message: String,
    /// Motion time `T` (s).
    pub duration: f64,
    /// Energy `Σ_k Σ_i (τ_ik / τ_max,i)² Δt_k` at the interval midpoints (s).
    pub energy: f64,
    /// The timing (grid values).
    pub timing: Timing,
    /// Free-space time `T` of the same grid and limits (s).
    pub free_space_duration: f64,
    /// Iterations over all rounds of every start tried (collision solves only).
    pub iterations: usize,
    /// Iterations of the free-space solve (0 with the native default, which does not iterate).
    pub free_space_iterations: usize,
    /// Wall time of the collision solves of every start tried (s).
    pub solve_seconds: f64,
    /// Wall time of the whole solve from the call on (s): with [`super::solve_collision`] and
    /// [`super::solve_collision_with`] the problem's preparation and free-space step included,
    /// with a prepared problem ([`super::solve_collision_prepared`]) everything after it (the
    /// free-space solution's own time is its `total_seconds`).
    pub total_seconds: f64,
    /// Per round, from the start of the returned motion.
    pub rounds: Vec<RoundReport>,
    /// Smallest clearance of each pair on the fine grid, and where.
    pub clearances: Vec<PairClearance>,
    /// The limit check of the final motion.
    pub check: CheckReport,
    /// Slowdown factor of the collision-free start timing (1 = the free-space timing, also
    /// when every obstacle is at rest and no collision solve ran; NaN when no solve ran for
    /// another reason, or for a cold start).
    pub start_slowdown: f64,
    /// How long the start timing of the returned motion waits at rest at `s = 0` (s; 0 for a
    /// start that moves at once).
    pub start_delay: f64,
    /// The pause of the start timing of the returned motion on the way, when it has one
    /// ([`super::collision_free_pause`]).
    pub start_pause: Option<StartPause>,
    /// Every start the rounds were run from, in the order tried, with its outcome (empty when
    /// no collision solve ran).
    pub strategies: Vec<StrategyReport>,
    /// Per pair: where the interval search found it critical, i.e. where the first round
    /// constrained it ([`super::collision_ranges`]; `[(0, 1)]` for every moving pair without
    /// intervals; no range for a pair at rest, [`CriticalRanges::at_rest`]; empty when the
    /// search did not run).
    pub intervals: Vec<CriticalRanges>,
    /// Where the last round of the returned motion's solve constrained each moving pair (empty
    /// when no solve produced it). Not in result.json.
    #[serde(skip)]
    pub constrained: Vec<ConstrainedPoint>,
    /// The certifying round's multipliers by group name, for a neighbouring problem's warm start
    /// ([`super::WarmStart`]; `None` when no solve produced the motion). Not in result.json.
    #[serde(skip)]
    pub multipliers: Option<NamedMultipliers>,
}

/// A place where a collision solve constrained a pair: a node or an interior point of its last
/// round. A re-plan starts its rounds with the same places constrained ([`crate::replan`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ConstrainedPoint {
    /// Index into the scene's pairs.
    pub pair: usize,
    /// Path parameter.
    pub s: f64,
}

/// A pause on the way: the motion brakes to a crawl on the grid interval that starts at `s`
/// and takes `seconds` to cross it, then resumes ([`super::collision_free_pause`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct StartPause {
    /// Path parameter where the crawl starts (the grid node), in `[0, 1)`.
    pub s: f64,
    /// Time the crawl across its grid interval takes (s).
    pub seconds: f64,
}

/// One start the rounds were run from, and how it ended.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StrategyReport {
    /// The start, e.g. `"free-space motion 1.50x slower"`.
    pub start: String,
    /// The start itself keeps every clearance on the fine grid.
    pub start_clear: bool,
    /// How the rounds from it ended, after certification.
    pub status: CollisionStatus,
    /// Why, when not certified.
    pub message: String,
    /// Rounds spent on it.
    pub rounds: usize,
    /// Iterations spent on it.
    pub iterations: usize,
    /// Solve wall time spent on it (s).
    pub solve_seconds: f64,
    /// Motion time of its final timing (s).
    pub duration: f64,
    /// Smallest margin `distance − ε` over the pairs of its final motion (m).
    pub worst_margin: f64,
}

impl StrategyReport {
    /// The report of the solve of `solution` from the start described by `start`
    /// (`start_clear`: that start keeps every clearance itself).
    pub(crate) fn of(start: String, start_clear: bool, solution: &CollisionSolution) -> Self {
        Self {
            start,
            start_clear,
            status: solution.status.clone(),
            message: solution.message.clone(),
            rounds: solution.rounds.len(),
            iterations: solution.iterations,
            solve_seconds: solution.solve_seconds,
            duration: solution.duration,
            worst_margin: solution.worst_margin(),
        }
    }
}

impl CollisionSolution {
    /// The smallest margin `distance − ε` over all pairs (m; `+∞` without pairs).
    pub fn worst_margin(&self) -> f64 {
        self.clearances
            .iter()
            .map(|c| c.min_distance - c.eps)
            .fold(f64::INFINITY, f64::min)
    }

    /// `true` only when certified: the solver succeeded and every clearance and limit holds on
    /// the fine grid.
    pub fn is_certified(&self) -> bool {
        self.status == CollisionStatus::Certified
    }

    /// The smallest clearance over all pairs (m).
    pub fn min_clearance(&self) -> f64 {
        self.clearances
            .iter()
            .map(|c| c.min_distance)
            .fold(f64::INFINITY, f64::min)
    }
}
