//! The re-plan call: the rest of the path from the executed state, Algorithm I under a budget,
//! and the certified stop when no certified motion to the end is found.

use std::time::{Duration, Instant};

use thiserror::Error;

use crate::collision::{
    scan_at_rest, scan_clearance, solve_collision_prepared, solve_collision_warm, CollisionError,
    CollisionScene, ConstrainedPoint, WarmStart,
};
use crate::nlp::{Deadline, NlpSolver, NoMonitor, SolveMonitor};
use crate::path::GeometricPath;
use crate::robot::RobotModel;
use crate::topp::{
    braking_profile, check_times, check_trajectory, controller_times, FreeSpaceProblem,
    FreeSpaceSettings, GridSpec, Limits, Timing, ToppError,
};

use super::intervals::{carried_ranges, searched_ranges, CarriedRanges};
use super::plan::{ExecutedState, Plan, ReplanStatus, UnsafeReport};
use super::segment::PathSegment;
use super::settings::ReplanSettings;

/// Why a re-plan could not run (a motion that cannot be certified is a status of the plan,
/// not an error).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ReplanError {
    /// A setting is out of range; `field` names it.
    #[error("invalid re-plan setting {field}: {reason}")]
    InvalidSetting {
        /// The field, e.g. `budget_seconds`.
        field: String,
        /// What is wrong and what to do.
        reason: String,
    },
    /// The executed state is out of range; `field` names it.
    #[error("invalid executed state {field}: {reason}")]
    InvalidState {
        /// `t`, `s` or `sdot`.
        field: &'static str,
        /// What is wrong and what to do.
        reason: String,
    },
    /// The collision problem could not be set up or solved.
    #[error(transparent)]
    Collision(#[from] CollisionError),
    /// The free-space part (sampling, limits, checks) failed.
    #[error(transparent)]
    FreeSpace(#[from] ToppError),
}

/// Re-plans the rest of one robot's path against updated obstacle predictions (see the module
/// documentation of [`super`]). Holds the robot, the whole path, its limits, the settings and
/// the collision solver, built once.
pub struct Replanner<'a> {
    model: &'a RobotModel,
    path: &'a dyn GeometricPath,
    limits: &'a Limits,
    settings: ReplanSettings,
    solver: Box<dyn NlpSolver>,
}

/// What the attempt to plan to the end gave.
enum ToEnd {
    /// A certified plan.
    Plan(Box<Plan>),
    /// None, and why (for the stop's message); the iterations spent; whether Algorithm I ran
    /// (then it already judged the previous plan's rest, its first start, and found it not
    /// clear, or it had none to use).
    None {
        why: String,
        iterations: usize,
        solved: bool,
    },
}

impl<'a> Replanner<'a> {
    /// A re-planner of `path` (the whole path, `s ∈ [0, 1]`) for `model` under `limits`.
    ///
    /// # Errors
    /// Invalid settings or limits, a solver that cannot be built.
    pub fn new(
        model: &'a RobotModel,
        path: &'a dyn GeometricPath,
        limits: &'a Limits,
        settings: ReplanSettings,
    ) -> Result<Self, ReplanError> {
        settings.validate()?;
        limits.validate(model.dof())?;
        let solver = settings
            .collision
            .backend
            .solver()
            .map_err(CollisionError::from)?;
        Ok(Self {
            model,
            path,
            limits,
            settings,
            solver,
        })
    }

    /// The settings.
    pub fn settings(&self) -> &ReplanSettings {
        &self.settings
    }

    /// A certified motion from `state` against `scene` (obstacle motions on the obstacles'
    /// clock, `ε` grown by the prediction's uncertainty where it is one), warm-started from
    /// `previous` (the plan being executed, when there is one). Never hands out an uncertified
    /// motion: a plan to the end ([`ReplanStatus::Replanned`]), else the certified stop
    /// ([`ReplanStatus::Stopping`]), else [`ReplanStatus::Unsafe`] without motion.
    ///
    /// # Errors
    /// An invalid state or scene, a path or robot that cannot be evaluated, a problem too large.
    pub fn replan(
        &self,
        state: ExecutedState,
        scene: &CollisionScene,
        previous: Option<&Plan>,
    ) -> Result<Plan, ReplanError> {
        let started = Instant::now();
        check_state(&state)?;
        scene.check_for(self.model)?;
        let segment = PathSegment::new(self.path, state.s);
        let local = scene.shifted(state.t);
        let mut free_space = self.settings.collision.free_space.clone();
        free_space.grid = GridSpec::Uniform(self.intervals_from(state.s));
        free_space.start_speed = state.sdot / segment.length();
        let solve_budget =
            (self.settings.budget_seconds - self.settings.stop_reserve_seconds).max(0.0);
        let mut deadline = (self.settings.budget_seconds.is_finite())
            .then(|| Deadline(started + Duration::from_secs_f64(solve_budget)));
        let monitor: &mut dyn SolveMonitor = match deadline.as_mut() {
            Some(d) => d,
            None => &mut NoMonitor,
        };
        let problem = FreeSpaceProblem::new(self.model, &segment, self.limits, &free_space);
        let to_end = match &problem {
            Ok(problem) => self.plan_to_end(
                problem,
                (scene, &local),
                &state,
                previous,
                &segment,
                monitor,
            )?,
            Err(e) if unreachable_end(e) => ToEnd::None {
                why: e.to_string(),
                iterations: 0,
                solved: false,
            },
            Err(e) => return Err(e.clone().into()),
        };
        let (why, iterations, solved) = match to_end {
            ToEnd::Plan(mut plan) => {
                plan.seconds = started.elapsed().as_secs_f64();
                return Ok(*plan);
            }
            ToEnd::None {
                why,
                iterations,
                solved,
            } => (why, iterations, solved),
        };
        let previous = previous.filter(|_| !solved);
        if let Some(mut plan) = self.previous_if_clear(previous, &state, &segment, &local)? {
            plan.message = format!("the previous plan, still clear ({why})");
            plan.iterations = iterations;
            plan.seconds = started.elapsed().as_secs_f64();
            return Ok(plan);
        }
        // Where the end cannot be reached from this speed, the grid and rows of the same
        // segment from rest give the braking.
        let at_rest = FreeSpaceSettings {
            start_speed: 0.0,
            ..free_space.clone()
        };
        let rows_from_rest;
        let rows = match &problem {
            Ok(problem) => problem,
            Err(_) => {
                rows_from_rest =
                    FreeSpaceProblem::new(self.model, &segment, self.limits, &at_rest)?;
                &rows_from_rest
            }
        };
        let mut stop = self.stop(rows, &segment, &local, &state)?;
        stop.message = why;
        stop.iterations = iterations;
        stop.seconds = started.elapsed().as_secs_f64();
        Ok(stop)
    }

    /// The rest of `previous` (a plan to the end that `state` lies on) when it keeps every
    /// clearance of the new prediction `local` on the fine time grid: still a certified motion
    /// to the end (its limits were checked when it was planned), the answer where Algorithm I
    /// could not run (a rest of the path too short to plan on). Where it ran, it started from
    /// this motion and would have answered with it, were it clear.
    fn previous_if_clear(
        &self,
        previous: Option<&Plan>,
        state: &ExecutedState,
        segment: &PathSegment,
        local: &CollisionScene,
    ) -> Result<Option<Plan>, ReplanError> {
        let Some(previous) = previous.filter(|p| p.status == ReplanStatus::Replanned) else {
            return Ok(None);
        };
        let Some(timing) = previous.timing.as_ref() else {
            return Ok(None);
        };
        let on_it = previous.state_at(state.t);
        if (on_it.s - state.s).abs() > 1e-12 || (on_it.sdot - state.sdot).abs() > 1e-9 {
            return Ok(None);
        }
        let Some(rest) = segment.from_path_timing(timing, state.t - previous.start.t) else {
            return Ok(None);
        };
        let check = &self.settings.collision.free_space.check;
        let scan = scan_clearance(
            self.model,
            segment,
            &rest,
            local,
            &check_times(&rest, check),
        )?;
        let worst = scan.worst_margin();
        if worst < -self.settings.collision.clearance_tolerance {
            return Ok(None);
        }
        Ok(Some(Plan {
            status: ReplanStatus::Replanned,
            start: *state,
            certified_until: state.t + rest.duration(),
            timing: Some(segment.to_path_timing(&rest)),
            worst_margin: worst,
            iterations: 0,
            seconds: 0.0,
            message: String::new(),
            constrained: previous.constrained.clone(),
            multipliers: previous.multipliers.clone(),
            intervals: previous.intervals.clone(),
        }))
    }

    /// Intervals of a re-plan grid from `s₀`: the original spacing, at least the minimum.
    fn intervals_from(&self, s0: f64) -> usize {
        let n = self.settings.collision.free_space.grid.intervals() as f64;
        ((n * (1.0 - s0) - 1e-9).ceil() as usize).max(self.settings.min_intervals)
    }

    /// Algorithm I on the segment, from the rest of `previous` first.
    fn plan_to_end(
        &self,
        problem: &FreeSpaceProblem,
        (scene, local): (&CollisionScene, &CollisionScene),
        state: &ExecutedState,
        previous: Option<&Plan>,
        segment: &PathSegment,
        monitor: &mut dyn SolveMonitor,
    ) -> Result<ToEnd, ReplanError> {
        let free = match problem.solve() {
            Ok(free) if free.status.is_success() => free,
            Ok(free) => {
                return Ok(ToEnd::None {
                    why: format!("the free-space problem ended {:?}", free.status),
                    iterations: 0,
                    solved: false,
                })
            }
            Err(e) if unreachable_end(&e) => {
                return Ok(ToEnd::None {
                    why: e.to_string(),
                    iterations: 0,
                    solved: false,
                })
            }
            Err(e) => return Err(e.into()),
        };
        let mut settings = self.settings.collision.clone();
        settings.free_space = problem.settings().clone();
        let warm = previous
            .filter(|p| p.status == ReplanStatus::Replanned)
            .and_then(|p| segment.from_path_timing(p.timing.as_ref()?, state.t - p.start.t));
        let solver = self.solver.as_ref();
        let mut carried = Vec::new();
        let solution = match (&warm, previous) {
            (Some(warm), Some(previous)) => {
                // The places the previous plan's solve constrained, on the segment.
                let constrained: Vec<ConstrainedPoint> = previous
                    .constrained
                    .iter()
                    .filter(|c| c.s >= state.s)
                    .map(|c| ConstrainedPoint {
                        pair: c.pair,
                        s: segment.sigma_of(c.s),
                    })
                    .collect();
                let ranges = if self.settings.carry_intervals {
                    carried_ranges(self.model, scene, (previous, state, segment), &settings)
                } else {
                    CarriedRanges::none(scene.pairs().len())
                };
                carried = ranges.records;
                let warm = WarmStart {
                    timing: warm,
                    constrained: &constrained,
                    multipliers: previous.multipliers.as_ref(),
                    intervals: &ranges.on_segment,
                };
                solve_collision_warm(solver, problem, &free, local, &settings, warm, monitor)?
            }
            _ => solve_collision_prepared(solver, problem, &free, local, &settings, monitor)?,
        };
        if !solution.is_certified() {
            return Ok(ToEnd::None {
                why: format!(
                    "no certified motion to the end ({:?}): {}",
                    solution.status, solution.message
                ),
                iterations: solution.iterations,
                solved: true,
            });
        }
        // The records serve only the next re-plan's carrying (each clones the obstacles' motions).
        let intervals = if self.settings.carry_intervals {
            searched_ranges(scene, &solution, segment, carried, settings.use_intervals)
        } else {
            Vec::new()
        };
        Ok(ToEnd::Plan(Box::new(Plan {
            intervals,
            status: ReplanStatus::Replanned,
            start: *state,
            certified_until: state.t + solution.duration,
            timing: Some(segment.to_path_timing(&solution.timing)),
            worst_margin: solution.worst_margin(),
            iterations: solution.iterations,
            seconds: 0.0,
            constrained: solution
                .constrained
                .iter()
                .map(|c| ConstrainedPoint {
                    pair: c.pair,
                    s: segment.s_of(c.s),
                })
                .collect(),
            message: solution.message,
            multipliers: solution.multipliers,
        })))
    }

    /// The hardest braking from `state` along the segment, then the rest for the horizon, both
    /// checked (limits and clearances on the fine time grid); [`ReplanStatus::Unsafe`] when a
    /// check fails.
    fn stop(
        &self,
        problem: &FreeSpaceProblem,
        segment: &PathSegment,
        local: &CollisionScene,
        state: &ExecutedState,
    ) -> Result<Plan, ReplanError> {
        let check = &self.settings.collision.free_space.check;
        let tolerance = self.settings.collision.clearance_tolerance;
        let unsafe_plan = |report: UnsafeReport| Plan {
            status: ReplanStatus::Unsafe(report),
            start: *state,
            timing: None,
            certified_until: state.t,
            worst_margin: f64::NAN,
            iterations: 0,
            seconds: 0.0,
            message: String::new(),
            constrained: Vec::new(),
            multipliers: None,
            intervals: Vec::new(),
        };
        let braking = if state.sdot > 0.0 {
            let timing = match self.braking(problem, segment, state)? {
                Ok(timing) => timing,
                Err(s) => {
                    return Ok(unsafe_plan(UnsafeReport {
                        pair: String::new(),
                        t: state.t,
                        s,
                        distance: f64::NAN,
                        eps: f64::NAN,
                        reason: format!(
                            "the limits cannot brake from sdot = {:.4} 1/s at s = {:.4}: no \
                             admissible speed after s = {s:.4}",
                            state.sdot, state.s
                        ),
                    }))
                }
            };
            let report = check_trajectory(self.model, self.path, &timing, self.limits, check)?;
            if !report.holds(self.settings.collision.free_space.tolerance) {
                return Ok(unsafe_plan(UnsafeReport {
                    pair: String::new(),
                    t: state.t,
                    s: state.s,
                    distance: f64::NAN,
                    eps: f64::NAN,
                    reason: format!(
                        "the braking exceeds a limit by {:.2e} (relative)",
                        report.max_violation()
                    ),
                }));
            }
            Some(timing)
        } else {
            None
        };
        let mut worst = f64::INFINITY;
        if let Some(timing) = &braking {
            let times = check_times(timing, check);
            let scan = scan_clearance(self.model, self.path, timing, local, &times)?;
            if let Some(c) = scan
                .pairs
                .iter()
                .min_by(|a, b| (a.min_distance - a.eps).total_cmp(&(b.min_distance - b.eps)))
            {
                worst = c.min_distance - c.eps;
                if worst < -tolerance {
                    return Ok(unsafe_plan(UnsafeReport {
                        pair: c.name.clone(),
                        t: state.t + c.t,
                        s: c.s,
                        distance: c.min_distance,
                        eps: c.eps,
                        reason: format!(
                            "even the hardest braking comes {:.4} m from the obstacle (needs {} \
                             m)",
                            c.min_distance, c.eps
                        ),
                    }));
                }
            }
        }
        // The rest at the stop, on the controller grid of the horizon.
        let (t_rest, s_rest) = braking
            .as_ref()
            .map_or((0.0, state.s), |t| (t.duration(), t.s[t.s.len() - 1]));
        let horizon = self.settings.rest_horizon;
        let times: Vec<f64> = controller_times(horizon, check.rate_hz)
            .into_iter()
            .map(|dt| t_rest + dt)
            .collect();
        let rest = scan_at_rest(self.model, self.path, local, s_rest, &times)?;
        for c in &rest {
            worst = worst.min(c.min_distance - c.eps);
            if c.min_distance - c.eps < -tolerance {
                return Ok(unsafe_plan(UnsafeReport {
                    pair: c.name.clone(),
                    t: state.t + c.t,
                    s: s_rest,
                    distance: c.min_distance,
                    eps: c.eps,
                    reason: format!(
                        "the obstacle reaches the robot at rest after braking: {:.4} m (needs {} \
                         m) {:.3} s after the stop",
                        c.min_distance,
                        c.eps,
                        c.t - t_rest
                    ),
                }));
            }
        }
        Ok(Plan {
            status: ReplanStatus::Stopping,
            start: *state,
            certified_until: state.t + t_rest + horizon,
            timing: braking,
            worst_margin: worst,
            iterations: 0,
            seconds: 0.0,
            message: String::new(),
            constrained: Vec::new(),
            multipliers: None,
            intervals: Vec::new(),
        })
    }

    /// The hardest braking from `state` (moving) as a timing of the whole path: first on the
    /// re-plan grid of `problem` (its stop is within reach: a braking with constant deceleration
    /// per interval), then, while it stops within two intervals, on [`BRAKING_INTERVALS`]
    /// intervals between the start and that stop (up to [`BRAKING_REFINEMENTS`] times), so that
    /// the robot stops where the limits let it, not at the next node of a coarse grid (which a
    /// moving robot would then creep towards one re-plan after the other). `Err(s)` where the
    /// limits allow no braking.
    fn braking(
        &self,
        problem: &FreeSpaceProblem,
        segment: &PathSegment,
        state: &ExecutedState,
    ) -> Result<Result<Timing, f64>, ReplanError> {
        let grid = problem.grid();
        let b0 = (state.sdot / segment.length()).powi(2);
        let coarse = match braking_profile(grid, problem.lowered(), b0) {
            Ok(b) => Timing::on_nodes(&grid.nodes()[..b.len()], &b)?,
            Err(at) => return Ok(Err(segment.s_of(at.s))),
        };
        let mut braking = segment.to_path_timing(&coarse);
        // Refine while the stop is within the first nodes of its grid (a slow robot stops long
        // before the next node of a coarse grid).
        for _ in 0..BRAKING_REFINEMENTS {
            if braking.intervals() > 2 {
                break;
            }
            match self.finer_braking(state, braking.s[braking.s.len() - 1]) {
                Some(finer) => braking = finer,
                // Where the finer grid's rows rule the braking out, the coarser one (within the
                // limits of its grid, and checked on the fine time grid by the caller).
                None => break,
            }
        }
        Ok(Ok(braking))
    }

    /// The hardest braking from `state` on [`BRAKING_INTERVALS`] intervals between its `s` and
    /// `stop` (where a coarser braking stops), as a timing of the whole path; `None` when that
    /// grid's rows do not let it stop by `stop`.
    fn finer_braking(&self, state: &ExecutedState, stop: f64) -> Option<Timing> {
        let part = PathSegment::between(self.path, state.s, stop);
        let settings = FreeSpaceSettings {
            grid: GridSpec::Uniform(BRAKING_INTERVALS),
            start_speed: state.sdot / part.length(),
            end_speed: 0.0,
            ..self.settings.collision.free_space.clone()
        };
        let fine = FreeSpaceProblem::new(self.model, &part, self.limits, &settings).ok()?;
        let b = braking_profile(fine.grid(), fine.lowered(), settings.start_speed.powi(2)).ok()?;
        let timing = Timing::on_nodes(&fine.grid().nodes()[..b.len()], &b).ok()?;
        Some(part.to_path_timing(&timing))
    }
}

/// The most refinements of the braking grid.
const BRAKING_REFINEMENTS: usize = 4;

/// Intervals of each finer braking grid between the start and the coarser stop.
const BRAKING_INTERVALS: usize = 50;

/// The errors that say the end cannot be reached from the start speed within the limits
/// (then the answer is the stop, not an error).
fn unreachable_end(e: &ToppError) -> bool {
    matches!(
        e,
        ToppError::BoundarySpeed { .. } | ToppError::NotControllable { .. }
    )
}

fn check_state(state: &ExecutedState) -> Result<(), ReplanError> {
    let invalid =
        |field: &'static str, reason: String| Err(ReplanError::InvalidState { field, reason });
    if !state.t.is_finite() {
        return invalid("t", format!("{} s must be a finite time", state.t));
    }
    if !(state.s.is_finite() && (0.0..1.0).contains(&state.s)) {
        return invalid(
            "s",
            format!(
                "{} must lie in [0, 1): the rest of the path must not be empty",
                state.s
            ),
        );
    }
    if !(state.sdot.is_finite() && state.sdot >= 0.0) {
        return invalid(
            "sdot",
            format!("{} 1/s must be a finite path speed >= 0", state.sdot),
        );
    }
    Ok(())
}
