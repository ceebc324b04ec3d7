//! Algorithm I, as the list of its steps. Each step lives in its own file:
//!
//! 1. the free-space solution of problem (5) on the collision grid, taken from the caller
//!    ([`crate::topp::FreeSpaceProblem`], built once per robot), or its motion alone, whose limit
//!    check then runs only where it becomes the answer;
//! 2. the pairs whose obstacle is at rest, decided once before any NLP ([`super::at_rest`]),
//!    and the moving obstacles that every motion meets at its start or end
//!    ([`super::unavoidable`]);
//! 3. the free-space motion as the answer when it keeps every clearance (no NLP);
//! 4. the collision-free starts ([`super::start`]), tried in turn ([`super::strategies`]);
//!    when none clears, a barrier in the plane of path position and time may prove that no
//!    motion avoids the obstacles ([`super::barrier`]);
//! 5. the collision intervals ([`super::intervals`]);
//! 6. the solve–certify rounds with tightening ([`super::rounds`], [`super::tightening`]);
//! 7. certification on the fine time grid ([`super::certify`]).

use std::time::Instant;

use crate::nlp::{NamedMultipliers, NlpSolver, NoMonitor, SolveMonitor};
use crate::path::GeometricPath;
use crate::robot::RobotModel;
use crate::topp::{
    check_times, CheckReport, FreeSpaceMotion, FreeSpaceProblem, FreeSpaceSolution, Limits, Timing,
};

use super::at_rest::{split_at_rest, AtRestSplit};
use super::certify::{limit_check, Certifier, FreeStep};
use super::coarse::{coarse_start, prior_start, PriorStart};
use super::error::CollisionError;
use super::intervals::CriticalRanges;
use super::lazy_scan::LazyScan;
use super::rounds::{RoundsOutcome, Seed};
use super::scene::CollisionScene;
use super::settings::CollisionSettings;
use super::solution::{CollisionSolution, CollisionStatus, ConstrainedPoint};
use super::start::{PriorMotion, StartTiming};
use super::strategies::{solve_from_starts, Answers};
use super::unavoidable::unavoidable_moving_pair;
use super::work::{SolveBasis, WorkEstimate};

/// Solves problem (13) by Algorithm I with the backend of `settings` (see
/// [`solve_collision_prepared`]): prepares the problem and solves its free-space step first.
///
/// # Errors
/// As [`solve_collision_with`].
pub fn solve_collision(
    model: &RobotModel,
    path: &dyn GeometricPath,
    limits: &Limits,
    scene: &CollisionScene,
    settings: &CollisionSettings,
) -> Result<CollisionSolution, CollisionError> {
    let solver = settings.backend.solver()?;
    solve_collision_with(
        solver.as_ref(),
        model,
        path,
        limits,
        scene,
        settings,
        &mut NoMonitor,
    )
}

/// Algorithm I with any NLP solver: builds the discretised problem of `settings.free_space`
/// once, solves its free-space step with `settings.free_space.backend`, then Algorithm I as
/// [`solve_collision_prepared`] does, from the free-space motion alone: its limit check runs
/// only where it becomes the answer (no check for a motion that is not handed out).
///
/// # Errors
/// Invalid settings or scene ([`CollisionError::InvalidSetting`]), infeasible limits
/// ([`CollisionError::FreeSpace`]), a problem too large ([`CollisionError::TooMuchWork`]), a
/// solver that cannot run. An uncertified motion is a status, not an error.
pub fn solve_collision_with(
    solver: &dyn NlpSolver,
    model: &RobotModel,
    path: &dyn GeometricPath,
    limits: &Limits,
    scene: &CollisionScene,
    settings: &CollisionSettings,
    monitor: &mut dyn SolveMonitor,
) -> Result<CollisionSolution, CollisionError> {
    let started = Instant::now();
    settings.validate()?;
    scene.check_for(model)?;
    check_work(scene, model, settings)?;
    let problem = FreeSpaceProblem::new(model, path, limits, &settings.free_space)?;
    // The motion alone: it is checked only where it becomes the answer.
    let free = problem.solve_motion()?;
    check_free_space(&problem, &free)?;
    let free = FreeStep {
        motion: &free,
        check: None,
        started,
    };
    algorithm_one(solver, &problem, &free, scene, settings, None, monitor)
}

/// Algorithm I on a prepared problem: `problem` (built with `settings.free_space`) and its
/// free-space solution `free` are taken as they are, not recomputed.
///
/// # Errors
/// As [`solve_collision_with`]; [`CollisionError::FreeSpaceNotSolved`] when `free` is not a
/// solution, [`CollisionError::InvalidSetting`] when `problem` was built with other settings.
pub fn solve_collision_prepared(
    solver: &dyn NlpSolver,
    problem: &FreeSpaceProblem,
    free: &FreeSpaceSolution,
    scene: &CollisionScene,
    settings: &CollisionSettings,
    monitor: &mut dyn SolveMonitor,
) -> Result<CollisionSolution, CollisionError> {
    let step = (&free.motion(), Some(&free.check));
    solve_prepared(solver, problem, step, scene, settings, None, monitor)
}

/// Every prepared entry ([`solve_collision_prepared`], [`solve_collision_warm`],
/// [`solve_collision_from_motion`]): the inputs checked, then Algorithm I from the free-space
/// `motion` with its limit `check` where the caller has one.
fn solve_prepared(
    solver: &dyn NlpSolver,
    problem: &FreeSpaceProblem,
    (motion, check): (&FreeSpaceMotion, Option<&CheckReport>),
    scene: &CollisionScene,
    settings: &CollisionSettings,
    warm: Option<WarmStart>,
    monitor: &mut dyn SolveMonitor,
) -> Result<CollisionSolution, CollisionError> {
    check_inputs(problem, motion, scene, settings)?;
    let free = FreeStep {
        motion,
        check,
        started: Instant::now(),
    };
    algorithm_one(solver, problem, &free, scene, settings, warm, monitor)
}

/// [`solve_collision_prepared`] from the motion of the free-space step alone (checked only
/// where it becomes the answer).
///
/// # Errors
/// As [`solve_collision_prepared`].
pub(crate) fn solve_collision_from_motion(
    solver: &dyn NlpSolver,
    problem: &FreeSpaceProblem,
    free: &FreeSpaceMotion,
    scene: &CollisionScene,
    settings: &CollisionSettings,
    monitor: &mut dyn SolveMonitor,
) -> Result<CollisionSolution, CollisionError> {
    solve_prepared(
        solver,
        problem,
        (free, None),
        scene,
        settings,
        None,
        monitor,
    )
}

/// Algorithm I on a prepared problem whose rounds start first from `warm`, a motion of the same
/// path known before the solve (any grid on `[0, 1]`, e.g. the previous plan of a re-plan,
/// [`crate::replan`]), put on the problem's grid (`b` interpolated linearly in `s`) instead
/// of a coarse grid's motion, with the pairs also constrained where the solve of the motion
/// constrained them, and its multipliers as the first round's (see [`WarmStart`]).
/// Where `warm` keeps every clearance it is a candidate answer as it is; when the rounds from it
/// certify a motion, that is the answer, else the other starts of Algorithm I are tried as in
/// [`solve_collision_prepared`].
///
/// # Errors
/// As [`solve_collision_prepared`].
pub fn solve_collision_warm(
    solver: &dyn NlpSolver,
    problem: &FreeSpaceProblem,
    free: &FreeSpaceSolution,
    scene: &CollisionScene,
    settings: &CollisionSettings,
    warm: WarmStart,
    monitor: &mut dyn SolveMonitor,
) -> Result<CollisionSolution, CollisionError> {
    let step = (&free.motion(), Some(&free.check));
    solve_prepared(solver, problem, step, scene, settings, Some(warm), monitor)
}

/// What [`solve_collision_warm`] starts from: a motion known before the solve, and what its own
/// solve left (the places it constrained, its multipliers).
#[derive(Debug, Clone, Copy)]
pub struct WarmStart<'w> {
    /// The motion (a timing of the problem's path, any grid on `[0, 1]`).
    pub timing: &'w Timing,
    /// Where its solve constrained the pairs ([`CollisionSolution::constrained`], in the
    /// problem's `s`).
    pub constrained: &'w [ConstrainedPoint],
    /// Its solve's last multipliers by group name ([`CollisionSolution::multipliers`]); the
    /// first round starts from them where the solver's warm-start option is on.
    pub multipliers: Option<&'w NamedMultipliers>,
    /// Per pair of the scene, the collision intervals (in the problem's `s`) known to still
    /// apply, which the rounds from this motion take instead of searching (`None`: searched;
    /// an empty slice: every pair searched).
    pub intervals: &'w [Option<CriticalRanges>],
}

/// Algorithm I's steps on checked inputs.
fn algorithm_one(
    solver: &dyn NlpSolver,
    problem: &FreeSpaceProblem,
    free: &FreeStep,
    scene: &CollisionScene,
    settings: &CollisionSettings,
    warm: Option<WarmStart>,
    monitor: &mut dyn SolveMonitor,
) -> Result<CollisionSolution, CollisionError> {
    let started = free.started;
    // Step 2: pairs whose obstacle is at rest, decided on a fine grid in s, once; they never
    // enter the NLP.
    let split = split_at_rest(problem, scene, settings)?;
    if let Some((i, c)) = split.unavoidable {
        let p = &scene.pairs()[i];
        let message = format!(
            "pair {} cannot be avoided: the obstacle is at rest and {:.5} m from the robot at \
             s = {:.4} (needs eps = {} m) whatever the timing; change the path, the obstacle or \
             eps",
            p.name, c.min_distance, c.s, p.eps
        );
        return cannot_be_avoided(problem, free, settings, message, started);
    }
    let moving = &split.moving_scene;
    // Step 2b: a moving obstacle that every motion meets at its start or its end.
    if let Some(proof) = unavoidable_moving_pair(problem, moving, settings, free.motion.duration)? {
        let i = split.moving[proof.pair];
        let p = &scene.pairs()[i];
        let message = format!(
            "pair {} cannot be avoided: {}; change the path, the obstacle or eps",
            p.name, proof.reason
        );
        return cannot_be_avoided(problem, free, settings, message, started);
    }
    let certifier = |start: &StartTiming, intervals: Vec<CriticalRanges>| Certifier {
        problem,
        scene,
        split: &split,
        settings,
        free,
        start_slowdown: start.slowdown,
        start_delay: start.delay,
        start_pause: start.pause,
        intervals: split.full_ranges(intervals),
        started,
    };
    // Step 3: the free-space motion's clearances, measured once (the answer when they hold;
    // where they fail, the place of the pause family's start).
    let timing = &free.motion.timing;
    let free_start = StartTiming::free_space(timing);
    let times = check_times(timing, &settings.free_space.check);
    let free_scan = LazyScan::new(problem.model(), problem.path(), timing, moving, times);
    let free_certifier = certifier(&free_start, unsearched(moving));
    if let Some(answer) = free_space_answer(&free_certifier, &split, &free_scan)? {
        return Ok(answer);
    }
    // Steps 4–7, from the given motion first, else from the certified motion of a coarse grid
    // on a fine one.
    let prior = match warm {
        Some(warm) => Some(PriorStart {
            report: None,
            also_clear: None,
            start: Some(prior_start(
                problem,
                moving,
                settings,
                warm.timing,
                PriorMotion::Given,
            )?),
            seed: Seed {
                // The places of moving pairs, as indices of the moving scene.
                points: warm
                    .constrained
                    .iter()
                    .filter_map(|c| {
                        let pair = split.moving.binary_search(&c.pair).ok()?;
                        Some((pair, c.s))
                    })
                    .collect(),
                moments: Vec::new(),
                multipliers: warm.multipliers.cloned(),
                intervals: if warm.intervals.len() == scene.pairs().len() {
                    split
                        .moving
                        .iter()
                        .map(|&i| warm.intervals[i].clone())
                        .collect()
                } else {
                    Vec::new()
                },
            },
        }),
        None => coarse_start(solver, problem, (scene, moving), settings, monitor)?,
    };
    let mut solution = solve_from_starts(
        solver,
        problem,
        moving,
        settings,
        (&free_scan, prior),
        Answers {
            certifier: &certifier,
            blocked: &|proof| {
                let message = format!(
                    "the moving obstacles cannot be avoided: {proof}; change the path, the \
                     obstacles or eps"
                );
                cannot_be_avoided(problem, free, settings, message, started)
            },
        },
        monitor,
    )?;
    // The later families' start searches run after a certified answer: all of it counts.
    solution.total_seconds = started.elapsed().as_secs_f64();
    Ok(solution)
}

/// The checks of a prepared solve, once: settings, scene against the robot, the problem built
/// with these settings, a solved free-space step, and the work estimate.
fn check_inputs(
    problem: &FreeSpaceProblem,
    free: &FreeSpaceMotion,
    scene: &CollisionScene,
    settings: &CollisionSettings,
) -> Result<(), CollisionError> {
    settings.validate()?;
    scene.check_for(problem.model())?;
    if problem.settings().grid != settings.free_space.grid
        || problem.start_speed() != settings.free_space.start_speed
        || problem.end_speed() != settings.free_space.end_speed
    {
        return Err(CollisionError::InvalidSetting {
            field: "free_space".to_string(),
            reason: "the prepared problem was built with another grid or other boundary speeds \
                     than the collision settings; build it from settings.free_space"
                .to_string(),
        });
    }
    check_free_space(problem, free)?;
    check_work(scene, problem.model(), settings)
}

/// `free` is a solution of `problem`.
fn check_free_space(
    problem: &FreeSpaceProblem,
    free: &FreeSpaceMotion,
) -> Result<(), CollisionError> {
    if !free.status.is_success() || free.timing.b.len() != problem.grid().nodes().len() {
        return Err(CollisionError::FreeSpaceNotSolved {
            backend: free.backend,
            status: free.status,
        });
    }
    Ok(())
}

/// A problem (13) out of reach is refused before anything is solved.
fn check_work(
    scene: &CollisionScene,
    model: &RobotModel,
    settings: &CollisionSettings,
) -> Result<(), CollisionError> {
    Ok(WorkEstimate::of(
        scene,
        settings.free_space.grid.intervals(),
        model.dof(),
        SolveBasis::of(settings),
    )
    .check(&settings.work_limit, settings.backend.max_iterations())?)
}

/// Every moving pair of `scene`, not searched (no range).
fn unsearched(scene: &CollisionScene) -> Vec<CriticalRanges> {
    vec![CriticalRanges::unsearched(Vec::new()); scene.pairs().len()]
}

/// Step 3: the free-space motion is the answer when it keeps every clearance: every obstacle
/// is at rest (and clear), or the moving ones never come close. It is optimal for (13) when
/// γ_E = 0: the time-optimal profile reaches every s as early as possible, so it minimises T
/// and T_cum together; with an energy term the solve is still needed. Where a moving pair falls
/// short, the scan stops there (the whole scan is left to the start families that need it).
fn free_space_answer(
    certifier: &Certifier,
    split: &AtRestSplit,
    moving_scan: &LazyScan,
) -> Result<Option<CollisionSolution>, CollisionError> {
    let all_at_rest = split.moving.is_empty();
    if !(all_at_rest || certifier.settings.gamma_e == 0.0) {
        return Ok(None);
    }
    let tolerance = certifier.settings.clearance_tolerance;
    if !(all_at_rest || moving_scan.clears_within(tolerance)?) {
        return Ok(None);
    }
    let free = certifier.free;
    let outcome = RoundsOutcome {
        status: CollisionStatus::Certified,
        message: String::new(),
        timing: free.motion.timing.clone(),
        scan: Some(moving_scan.get()?.clone()),
        iterations: 0,
        solve_seconds: 0.0,
        rounds: Vec::new(),
        constrained: Vec::new(),
        multipliers: None,
    };
    let candidate = certifier.certify(outcome, free.check)?;
    let clear = candidate
        .clearances
        .iter()
        .all(|c| c.min_distance >= c.eps - tolerance);
    Ok((all_at_rest || (clear && candidate.is_certified())).then_some(candidate))
}

/// The answer with a proof (`message`) that no motion avoids an obstacle: the free-space motion
/// with its limit check.
///
/// # Errors
/// As [`limit_check`].
fn cannot_be_avoided(
    problem: &FreeSpaceProblem,
    free: &FreeStep,
    settings: &CollisionSettings,
    message: String,
    started: Instant,
) -> Result<CollisionSolution, CollisionError> {
    let check = limit_check(problem, settings, &free.motion.timing, free.check)?;
    let free = free.motion;
    Ok(CollisionSolution {
        status: CollisionStatus::CannotBeAvoided,
        message,
        duration: f64::NAN,
        energy: f64::NAN,
        timing: free.timing.clone(),
        free_space_duration: free.duration,
        iterations: 0,
        free_space_iterations: free.iterations,
        solve_seconds: 0.0,
        total_seconds: started.elapsed().as_secs_f64(),
        rounds: Vec::new(),
        clearances: Vec::new(),
        check,
        start_slowdown: f64::NAN,
        start_delay: 0.0,
        start_pause: None,
        strategies: Vec::new(),
        intervals: Vec::new(),
        constrained: Vec::new(),
        multipliers: None,
    })
}
