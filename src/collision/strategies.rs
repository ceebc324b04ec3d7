//! Algorithm I's steps 4–7 from each collision-free start in turn: the collision intervals of
//! the start, the solve–certify rounds from it and certification, until a motion is certified;
//! when no round certifies one, the shortest start that keeps every clearance is itself the
//! answer (it keeps the limits too: a slowed free-space motion mixes the free-space torques
//! with the holding torques, and a delayed one holds still first).

use crate::nlp::{NlpSolver, SolveMonitor, SolveStatus};
use crate::topp::{FreeSpaceProblem, Timing};

use super::barrier::blocking_barrier;
use super::certify::Certifier;
use super::clearance::ClearanceScan;
use super::error::CollisionError;
use super::intervals::{collision_ranges, everywhere, CriticalRanges};
use super::rounds::{solve_rounds, RoundsOutcome};
use super::scene::CollisionScene;
use super::settings::CollisionSettings;
use super::solution::{CollisionSolution, CollisionStatus, StrategyReport};
use super::start::{StartFamily, StartTiming};

/// How the endings of Algorithm I's later steps become solutions.
pub(crate) struct Answers<'c, 'a> {
    /// The certifier of the rounds from a start, with its collision intervals.
    pub certifier: &'c dyn Fn(&StartTiming, Vec<CriticalRanges>) -> Certifier<'a>,
    /// The `CannotBeAvoided` answer with a proof (a sentence).
    pub blocked: &'c dyn Fn(String) -> CollisionSolution,
}

/// Solves from the start of every family of [`StartFamily::of`] in turn (after a certified
/// motion or a clear start, only from a start shorter than it; when no family clears, the answer is
/// `blocked(proof)` if the obstacles block every motion ([`blocking_barrier`] up to
/// [`BARRIER_HORIZON`] times the free-space duration), else the rounds run from the slow start
/// of [`StartFamily::Slowed`]), keeps the best ending ([`better`]), then takes the shortest clear
/// start as it is instead when it is shorter or nothing was certified.
/// The iterations and solve time are the totals over the starts tried; `strategies` lists
/// them.
///
/// # Errors
/// As [`super::solve_collision_with`].
pub(crate) fn solve_from_starts<'a>(
    solver: &dyn NlpSolver,
    problem: &FreeSpaceProblem,
    moving: &CollisionScene,
    settings: &CollisionSettings,
    (free, free_scan): (&Timing, &ClearanceScan),
    answers: Answers<'_, 'a>,
    monitor: &mut dyn SolveMonitor,
) -> Result<CollisionSolution, CollisionError> {
    let Answers { certifier, blocked } = answers;
    let (model, path) = (problem.model(), problem.path());
    // Collision intervals on a coarse grid in s: where a robot body at q(s) comes within
    // ε + margin of the obstacle at any time the motion may pass s. No timing passes s earlier
    // than the time-optimal free-space one, and the solution starts from the start timing and
    // speeds up from there, so the times that matter lie between the two (widened a little);
    // certification catches the rare solution that leaves the window.
    let intervals_of = |start: &StartTiming| {
        if settings.use_intervals {
            collision_ranges(model, path, moving, settings, free, &start.timing)
        } else {
            Ok(everywhere(moving))
        }
    };
    let mut best: Option<CollisionSolution> = None;
    let mut strategies = Vec::new();
    let mut clear_starts = Vec::new();
    let mut families = StartFamily::of(settings);
    let mut next = 0;
    while next < families.len() {
        let family = families[next];
        next += 1;
        // After a certified motion or a clear start (itself a certified answer, as it is),
        // only a start that is shorter still can improve on it.
        let limit = best
            .iter()
            .filter(|b| b.is_certified())
            .map(|b| b.duration)
            .chain(
                clear_starts
                    .iter()
                    .map(|s: &StartTiming| s.timing.duration()),
            )
            .fold(f64::INFINITY, f64::min);
        let Some(start) = family.start(problem, moving, (free, free_scan), settings, limit)? else {
            // No family clears: a proof that none can, or a slow timing for the solver to try.
            let tried = best.is_some() || !clear_starts.is_empty();
            if next == families.len() && !tried && family != StartFamily::Slowed {
                let horizon = BARRIER_HORIZON * free.duration();
                if let Some(proof) = blocking_barrier(problem, moving, settings, horizon)? {
                    return Ok(blocked(proof));
                }
                families.push(StartFamily::Slowed);
            }
            continue;
        };
        let intervals = intervals_of(&start)?;
        let outcome = solve_rounds(
            solver,
            problem,
            moving,
            settings,
            start.timing.clone(),
            &intervals,
            monitor,
        )?;
        let solution = safe_is_certified(
            certifier(&start, intervals).certify(outcome, None)?,
            settings,
        );
        strategies.push(report(start.describe(), &start, &solution));
        if best.as_ref().is_none_or(|b| better(&solution, b)) {
            best = Some(solution);
        }
        if start.clear {
            clear_starts.push(start);
        }
    }
    let mut best = best.expect("a start is always tried: the slow one when no family clears");
    let shortest_clear = clear_starts
        .iter()
        .min_by(|a, b| a.timing.duration().total_cmp(&b.timing.duration()));
    if let Some(start) = shortest_clear {
        if !best.is_certified() || start.timing.duration() < best.duration {
            let as_it_is = certifier(start, intervals_of(start)?).certify(unsolved(start), None)?;
            strategies.push(report(
                format!("{}, as it is (no solve)", start.describe()),
                start,
                &as_it_is,
            ));
            if as_it_is.is_certified() {
                best = keep_totals(as_it_is, &best);
            }
        }
    }
    let (iterations, solve_seconds) = strategies.iter().fold((0, 0.0), |(i, t), s| {
        (i + s.iterations, t + s.solve_seconds)
    });
    best.iterations = iterations;
    best.solve_seconds = solve_seconds;
    best.strategies = strategies;
    Ok(without_unproven_infeasibility(best))
}

/// How far in time the barrier proof looks, in free-space durations: past the longest delay the
/// delay family tries (5).
const BARRIER_HORIZON: f64 = 6.0;

/// The start's own timing as the rounds' outcome (certification judges it).
fn unsolved(start: &StartTiming) -> RoundsOutcome {
    RoundsOutcome {
        status: CollisionStatus::Certified,
        message: String::new(),
        timing: start.timing.clone(),
        scan: None,
        iterations: 0,
        solve_seconds: 0.0,
        rounds: Vec::new(),
    }
}

/// `solution` with the rounds of `solved` (what was tried before it).
fn keep_totals(mut solution: CollisionSolution, solved: &CollisionSolution) -> CollisionSolution {
    solution.rounds.clone_from(&solved.rounds);
    solution
}

fn report(start: String, timing: &StartTiming, solution: &CollisionSolution) -> StrategyReport {
    StrategyReport {
        start,
        start_clear: timing.clear,
        status: solution.status.clone(),
        message: solution.message.clone(),
        rounds: solution.rounds.len(),
        iterations: solution.iterations,
        solve_seconds: solution.solve_seconds,
        duration: solution.duration,
        worst_margin: solution.worst_margin(),
    }
}

/// Of two endings, `a` is better than `b`: certified, and then shorter; or else closer to
/// keeping every clearance.
fn better(a: &CollisionSolution, b: &CollisionSolution) -> bool {
    match (a.is_certified(), b.is_certified()) {
        (true, false) => true,
        (false, true) => false,
        (true, true) => a.duration < b.duration,
        (false, false) => a.worst_margin() > b.worst_margin(),
    }
}

/// A motion whose solve did not converge but that keeps every clearance and limit on the fine
/// grid is a safe answer: certified, saying that it may not be time-optimal.
fn safe_is_certified(
    mut solution: CollisionSolution,
    settings: &CollisionSettings,
) -> CollisionSolution {
    let CollisionStatus::SolverFailed(status) = solution.status else {
        return solution;
    };
    let clear = solution
        .clearances
        .iter()
        .all(|c| c.min_distance >= c.eps - settings.clearance_tolerance);
    if clear && solution.check.holds(settings.free_space.tolerance) {
        solution.status = CollisionStatus::Certified;
        solution.message = format!(
            "the solver ended with {status:?}, but the motion keeps every clearance and limit \
             on the fine grid: certified, perhaps not time-optimal"
        );
    }
    solution
}

/// A solver's (local) infeasibility is no proof that the obstacle cannot be avoided: the
/// answer says that no certified motion was found from the starts tried, and what came
/// closest. Only [`CollisionStatus::CannotBeAvoided`] claims that none exists, with its proof.
fn without_unproven_infeasibility(mut solution: CollisionSolution) -> CollisionSolution {
    if solution.status != CollisionStatus::SolverFailed(SolveStatus::Infeasible) {
        return solution;
    }
    let starts: Vec<&str> = solution
        .strategies
        .iter()
        .map(|s| s.start.as_str())
        .collect();
    solution.status = CollisionStatus::NotCertified;
    solution.message = format!(
        "no certified motion found from the starts tried ({}); the solver reported the last \
         problem locally infeasible, which does not prove that no motion exists: {}",
        starts.join(", "),
        solution.message
    );
    solution
}
