//! Grid independence: on a fine grid, Algorithm I first solves on a coarse uniform grid and
//! starts the fine rounds from the certified coarse motion.
//!
//! Within an interval of constant path acceleration `b = ṡ²` is linear in `s`, so the coarse
//! motion evaluated at the fine nodes is the same motion (exactly, where every coarse node is a
//! fine node), which the coarse certification checked on the same fine time grid. The fine
//! rounds start from it; where they certify nothing shorter, the coarse motion itself,
//! certified again on the fine grid, is the answer. So a finer grid never answers worse than
//! the coarse one: box_conveyor row 1 at N = 500 and 1000 answers T = 1.557235 s (the
//! 50-interval optimum, where the fine rounds end at a worse local solution) and at N = 200 its
//! own optimum, 1.556487 s, where it answered 1.5696 s (the delayed free-space motion) before
//! (BENCHMARKS.md §13).

use crate::nlp::{NlpSolver, SolveMonitor};
use crate::topp::{check_times, FreeSpaceProblem, GridSpec, Timing};

use super::clearance::clears_within;
use super::error::CollisionError;
use super::rounds::Seed;
use super::scene::CollisionScene;
use super::settings::CollisionSettings;
use super::solution::StrategyReport;
use super::solve::solve_collision_prepared;
use super::start::{PriorMotion, StartTiming};

/// A motion known before the rounds: what the coarse solve spent (a strategy of the fine solve's
/// report) and, when it certified a motion (or a motion was given), the fine start from it.
#[derive(Default)]
pub(crate) struct PriorStart {
    /// The coarse solve's report (`None` for a given motion, which took no solve).
    pub report: Option<StrategyReport>,
    pub start: Option<StartTiming>,
    /// What a given motion's solve leaves its rounds (nothing for a coarse grid's motion).
    pub seed: Seed,
}

/// The coarse solve on `settings.coarse_grid` uniform intervals and the start of the fine rounds
/// from its certified motion; `None` without a coarse grid, for a fine grid of at most twice
/// as many intervals, or when the coarse free-space step fails. `scene` is the whole scene (the coarse solve
/// splits it again), `moving` its moving pairs, which the start must keep clear of on the fine
/// time grid of `problem`.
///
/// # Errors
/// As [`super::solve_collision_prepared`].
pub(crate) fn coarse_start(
    solver: &dyn NlpSolver,
    problem: &FreeSpaceProblem,
    (scene, moving): (&CollisionScene, &CollisionScene),
    settings: &CollisionSettings,
    monitor: &mut dyn SolveMonitor,
) -> Result<Option<PriorStart>, CollisionError> {
    let Some(intervals) = settings
        .coarse_grid
        .filter(|_| starts_from_coarse_grid(problem.grid().intervals(), settings.coarse_grid))
    else {
        return Ok(None);
    };
    let mut coarse = settings.clone();
    coarse.free_space.grid = GridSpec::Uniform(intervals);
    coarse.coarse_grid = None;
    let coarse_problem = FreeSpaceProblem::new(
        problem.model(),
        problem.path(),
        problem.limits(),
        &coarse.free_space,
    )?;
    let free = coarse_problem.solve()?;
    if !free.status.is_success() {
        return Ok(None);
    }
    let solution =
        solve_collision_prepared(solver, &coarse_problem, &free, scene, &coarse, monitor)?;
    let report = StrategyReport::of(
        format!("coarse solve on {intervals} intervals"),
        false,
        &solution,
    );
    if !solution.is_certified() {
        return Ok(Some(PriorStart {
            report: Some(report),
            start: None,
            seed: Seed::default(),
        }));
    }
    let start = prior_start(
        problem,
        moving,
        settings,
        &solution.timing,
        PriorMotion::CoarseGrid(intervals),
    )?;
    Ok(Some(PriorStart {
        report: Some(report),
        start: Some(start),
        seed: Seed::default(),
    }))
}

/// A grid of `intervals` starts from the certified motion of the coarse grid `coarse_grid`
/// (intervals), which stays the answer when its own rounds certify nothing shorter: with a
/// coarse grid, for a grid of more than twice as many intervals.
pub(crate) fn starts_from_coarse_grid(intervals: usize, coarse_grid: Option<usize>) -> bool {
    coarse_grid.is_some_and(|c| intervals > 2 * c)
}

/// The start of the rounds from a motion known before the solve (`motion`, a timing of the same
/// path on any grid: a coarse grid's certified motion or a given one, e.g. the previous plan of
/// a re-plan), on the grid of `problem`, with whether it keeps every clearance of `moving` on the
/// fine time grid (then it is a candidate answer as it is).
///
/// # Errors
/// As [`super::scan_clearance`]; a motion that cannot be put on the grid (zero speed at both ends of
/// an interval) is [`CollisionError::FreeSpace`].
pub(crate) fn prior_start(
    problem: &FreeSpaceProblem,
    moving: &CollisionScene,
    settings: &CollisionSettings,
    motion: &Timing,
    prior: PriorMotion,
) -> Result<StartTiming, CollisionError> {
    let timing = refined(motion, problem)?;
    let times = check_times(&timing, &settings.free_space.check);
    let tolerance = settings.clearance_tolerance;
    let clear = clears_within(
        problem.model(),
        problem.path(),
        &timing,
        moving,
        (&times, tolerance),
    )?;
    Ok(StartTiming {
        delay: timing.t[0],
        timing,
        slowdown: f64::NAN,
        pause: None,
        clear,
        prior: Some(prior),
    })
}

/// The motion of `coarse` on the grid of `problem`: `b` interpolated linearly in `s` (exact
/// within each coarse interval), the start delay kept.
fn refined(coarse: &Timing, problem: &FreeSpaceProblem) -> Result<Timing, CollisionError> {
    let b: Vec<f64> = problem
        .grid()
        .nodes()
        .iter()
        .map(|&s| {
            let k = coarse
                .s
                .partition_point(|&x| x <= s)
                .clamp(1, coarse.s.len() - 1)
                - 1;
            let (s0, s1) = (coarse.s[k], coarse.s[k + 1]);
            let u = ((s - s0) / (s1 - s0)).clamp(0.0, 1.0);
            coarse.b[k] + u * (coarse.b[k + 1] - coarse.b[k])
        })
        .collect();
    Ok(Timing::new(problem.grid(), &b)?.delayed(coarse.t[0])?)
}
