//! Algorithm I's steps 4–7 from each collision-free start in turn: the collision intervals of
//! the start, the solve–certify rounds from it and certification, until a motion is certified;
//! when no round certifies one, the shortest start that keeps every clearance is itself the
//! answer (it keeps the limits too: a slowed free-space motion mixes the free-space torques
//! with the holding torques, a delayed one holds still first, and a paused one is a
//! time-optimal profile within the limits). When no start clears, the barrier proof of
//! [`super::barrier`] is decided before any NLP; when no solve certifies, the free-space motion
//! itself is one more start where it passes the obstacle first.

use crate::nlp::{NlpSolver, SolveMonitor, SolveStatus};
use crate::topp::{FreeSpaceProblem, Timing};

use super::barrier::blocking_barrier;
use super::certify::Certifier;
use super::clearance::ClearanceEvaluator;
use super::coarse::{wait_moments, PriorStart};
use super::error::CollisionError;
use super::intervals::{collision_ranges_except, everywhere, CriticalRanges};
use super::lazy_scan::LazyScan;
use super::rounds::{solve_rounds, RoundsOutcome, Seed};
use super::scene::CollisionScene;
use super::settings::CollisionSettings;
use super::solution::{CollisionSolution, CollisionStatus, StrategyReport};
use super::start::{PriorMotion, StartFamily, StartTiming};

/// How the endings of Algorithm I's later steps become solutions.
pub(crate) struct Answers<'c, 'a> {
    /// The certifier of the rounds from a start, with its collision intervals.
    pub certifier: &'c dyn Fn(&StartTiming, Vec<CriticalRanges>) -> Certifier<'a>,
    /// The `CannotBeAvoided` answer with a proof (a sentence).
    pub blocked: &'c dyn Fn(String) -> Result<CollisionSolution, CollisionError>,
}

/// Solves from the motion known before the rounds first (`prior`: a given motion, or the
/// certified motion of the coarse grid, [`super::coarse`]; when it is a given motion and its
/// rounds certify, that is the answer), then from the start of every family of
/// [`StartFamily::of`] in turn (after a certified motion or a clear start, only from a start
/// shorter than it); a moved wait's rounds constrain its moment from the first
/// ([`super::coarse::wait_moments`]). When no family clears, the answer is `blocked(proof)` if
/// the obstacles block every motion ([`blocking_barrier`] up to [`BARRIER_HORIZON`] times the
/// free-space duration), else the rounds run from the slow start
/// of [`StartFamily::Slowed`]. While no solve has certified a motion, the free-space motion
/// itself is the start to solve from where it passes the obstacle before the obstacle's closest
/// approach ([`passes_first`]). (Rounds with every node constrained from the shortest clear
/// start, tried as a further strategy on the seeded suite of BENCHMARKS.md §9, certified no
/// shorter motion in the 5 cases that reached it and tripled their solve time: not kept.) The
/// best ending is kept
/// ([`better`]); the shortest clear start as it is replaces it when it is shorter or nothing
/// was certified. The iterations and solve time are the totals over the strategies;
/// `strategies` lists them.
///
/// # Errors
/// As [`super::solve_collision_with`].
pub(crate) fn solve_from_starts<'a>(
    solver: &dyn NlpSolver,
    problem: &FreeSpaceProblem,
    moving: &CollisionScene,
    settings: &CollisionSettings,
    (free_scan, prior): (&LazyScan, Option<PriorStart>),
    answers: Answers<'_, 'a>,
    monitor: &mut dyn SolveMonitor,
) -> Result<CollisionSolution, CollisionError> {
    let free = free_scan.timing();
    let PriorStart {
        report,
        start: prior_start,
        also_clear,
        seed,
    } = prior.unwrap_or_default();
    let mut attempts = Attempts {
        solver,
        problem,
        moving,
        settings,
        free,
        certifier: answers.certifier,
        monitor,
        best: None,
        strategies: report.into_iter().collect(),
        starts: Vec::new(),
        seed,
    };
    if let Some(start) = prior_start {
        let given = start.prior == Some(PriorMotion::Given);
        attempts.run(start)?;
        if given && attempts.solve_certified() {
            // A given motion (the previous plan of a re-plan) is close to the optimum: the
            // rounds from it are the answer, without the other families' searches.
            return attempts.finish();
        }
    }
    if let Some(coarse) = also_clear {
        // The rounds from the moved wait certified nothing shorter than the coarse motion
        // (panda_meshes at N = 200: 1.592663 s against 1.591130 s): the rounds from the
        // coarse motion itself too (1.590350 s there).
        if attempts.limit() < coarse.timing.duration() {
            attempts.starts.push(coarse);
        } else {
            attempts.run(coarse)?;
        }
    }
    for family in StartFamily::of(settings) {
        if attempts.best.is_some() && attempts.monitor.stop_requested() {
            // Out of time (a re-plan's budget): the best ending so far.
            return attempts.finish();
        }
        let limit = attempts.limit();
        if let Some(start) = family.start(problem, moving, free_scan, settings, limit)? {
            attempts.run(start)?;
        }
    }
    if attempts.starts.is_empty() {
        // No family clears: a proof that none can, or a slow timing for the solver to try.
        let horizon = BARRIER_HORIZON * free.duration();
        if let Some(proof) = blocking_barrier(problem, moving, settings, horizon)? {
            return (answers.blocked)(proof);
        }
        let slowed =
            StartFamily::Slowed.start(problem, moving, free_scan, settings, f64::INFINITY)?;
        attempts.run(slowed.expect("the slow start has no duration limit"))?;
    }
    if !attempts.solve_certified()
        && !attempts.monitor.stop_requested()
        && passes_first(problem, moving, free_scan)?
    {
        attempts.run(StartTiming::free_space(free))?;
    }
    attempts.finish()
}

/// The strategies tried so far and what they need.
struct Attempts<'r, 'a> {
    solver: &'r dyn NlpSolver,
    problem: &'r FreeSpaceProblem<'r>,
    moving: &'r CollisionScene,
    settings: &'r CollisionSettings,
    free: &'r Timing,
    certifier: &'r dyn Fn(&StartTiming, Vec<CriticalRanges>) -> Certifier<'a>,
    monitor: &'r mut dyn SolveMonitor,
    /// The best ending so far.
    best: Option<CollisionSolution>,
    strategies: Vec<StrategyReport>,
    /// Every start the rounds ran from.
    starts: Vec<StartTiming>,
    /// What a given motion's solve leaves the rounds from that motion.
    seed: Seed,
}

impl Attempts<'_, '_> {
    /// After a certified motion or a clear start (itself a certified answer, as it is), only a
    /// start that is shorter still can improve on it: the shortest of them (s).
    fn limit(&self) -> f64 {
        self.best
            .iter()
            .filter(|b| b.is_certified())
            .map(|b| b.duration)
            .chain(self.clear_starts().map(|s| s.timing.duration()))
            .fold(f64::INFINITY, f64::min)
    }

    fn clear_starts(&self) -> impl Iterator<Item = &StartTiming> {
        self.starts.iter().filter(|s| s.clear)
    }

    /// A solve (not a start as it is) certified a motion.
    fn solve_certified(&self) -> bool {
        self.best.as_ref().is_some_and(|b| b.is_certified())
    }

    /// The collision intervals of `start` (every node without `settings.use_intervals`).
    ///
    /// Where a robot body at q(s) comes within ε + margin of the obstacle at any time the
    /// motion may pass s: no timing passes s earlier than the time-optimal free-space one, and
    /// the solution starts from the start timing and speeds up from there, so the times that
    /// matter lie between the two (widened a little); certification catches the rare solution
    /// that leaves the window.
    fn intervals(&self, start: &StartTiming) -> Result<Vec<CriticalRanges>, CollisionError> {
        let (model, path) = (self.problem.model(), self.problem.path());
        if !self.settings.use_intervals {
            return Ok(everywhere(self.moving));
        }
        // A given motion's pairs whose previous intervals still apply are not searched again.
        let given = start.prior == Some(PriorMotion::Given);
        let known: &[Option<CriticalRanges>] = match &self.seed.intervals {
            k if given && k.len() == self.moving.pairs().len() => k,
            _ => &[],
        };
        collision_ranges_except(
            model,
            path,
            self.moving,
            self.settings,
            (self.free, &start.timing),
            known,
        )
    }

    /// The rounds from `start`, certified.
    fn run(&mut self, start: StartTiming) -> Result<(), CollisionError> {
        let intervals = self.intervals(&start)?;
        let moved_wait;
        let none = Seed::default();
        let seed = match start.prior {
            Some(PriorMotion::Given) => &self.seed,
            _ if start.moved_wait().is_some() => {
                moved_wait = Seed {
                    moments: wait_moments(self.problem, self.moving, self.settings, &start)?,
                    ..Seed::default()
                };
                &moved_wait
            }
            _ => &none,
        };
        let outcome = solve_rounds(
            self.solver,
            self.problem,
            (self.moving, self.settings),
            (start.timing.clone(), start.clear),
            (&intervals, seed),
            self.monitor,
        )?;
        let solution = safe_is_certified(
            (self.certifier)(&start, intervals).certify(outcome, None)?,
            self.settings,
        );
        self.strategies
            .push(report(start.describe(), &start, &solution));
        if self.best.as_ref().is_none_or(|b| better(&solution, b)) {
            self.best = Some(solution);
        }
        self.starts.push(start);
        Ok(())
    }

    /// The best ending, or the shortest clear start as it is when it is shorter or nothing was
    /// certified; with the totals and the strategies.
    fn finish(self) -> Result<CollisionSolution, CollisionError> {
        let mut best = self.best.clone().expect("a start was tried");
        let mut strategies = self.strategies.clone();
        let shortest_clear = self
            .clear_starts()
            .min_by(|a, b| a.timing.duration().total_cmp(&b.timing.duration()));
        if let Some(start) = shortest_clear {
            if !best.is_certified() || start.timing.duration() < best.duration {
                let intervals = self.intervals(start)?;
                let as_it_is = (self.certifier)(start, intervals).certify(unsolved(start), None)?;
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
}

/// Whether the free-space motion passes the place where it falls short before the obstacle's
/// closest approach there: at the worst pair's smallest distance (at `t*`, `s*`), a robot that
/// stayed at `s*` would have the obstacle closer still 10 ms later. Then no slower start helps
/// that pair, and the free-space motion itself is the start to solve from.
fn passes_first(
    problem: &FreeSpaceProblem,
    moving: &CollisionScene,
    free_scan: &LazyScan,
) -> Result<bool, CollisionError> {
    let free = free_scan.timing();
    let worst = free_scan
        .get()?
        .pairs
        .iter()
        .filter(|p| p.min_distance < p.eps)
        .min_by(|a, b| (a.min_distance - a.eps).total_cmp(&(b.min_distance - b.eps)));
    let Some(worst) = worst else {
        return Ok(false);
    };
    let mut evaluator = ClearanceEvaluator::new(problem.model(), problem.path(), moving);
    evaluator.place_at(worst.s)?;
    let later = (worst.t + 0.01).min(free.duration() + 1.0);
    Ok(evaluator.pair_distance(worst.pair, later) < worst.min_distance)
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
        constrained: Vec::new(),
        multipliers: None,
    }
}

/// `solution` with the rounds of `solved` (what was tried before it).
fn keep_totals(mut solution: CollisionSolution, solved: &CollisionSolution) -> CollisionSolution {
    solution.rounds.clone_from(&solved.rounds);
    solution
}

fn report(start: String, timing: &StartTiming, solution: &CollisionSolution) -> StrategyReport {
    StrategyReport::of(start, timing.clear, solution)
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
