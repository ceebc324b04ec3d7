//! Solving a scenario, one way per robot in priority order: the prepared problem (built once,
//! [`FreeSpaceProblem`]), its free-space solve (once), then the answer: the free-space motion
//! for a robot without pairs (checked), Algorithm I for the others (from the free-space motion,
//! which it checks only where it is the answer; see `crate::collision::solve_collision_prepared`).

use std::sync::Arc;
use std::time::Instant;

use super::error::ScenarioError;
use super::progress::{
    certification_summary, collision_solve_summary, free_space_motion_summary, free_space_summary,
};
use super::progress::{Phase, ProgressEvent};
use super::resolve::ObstacleSource;
use super::result::{RobotResult, RobotStatus, ScenarioResult};
use super::Scenario;
use crate::collision::{solve_collision_from_motion, CollisionScene, CollisionStatus};
use crate::nlp::{Control, IterationRecord};
use crate::topp::{
    CheckReport, FreeSpaceMotion, FreeSpaceProblem, FreeSpaceSolution, Timing, ToppError,
};

type R<T> = Result<T, ScenarioError>;

impl Scenario {
    /// The discretised problem of every robot, built once (path sampled, limits lowered,
    /// gravity and boundary speeds checked at every grid point), after the estimated work of
    /// every collision problem was checked against the limit: robots with obstacles get
    /// Algorithm I's settings (its free-space step is native), the others the free-space
    /// settings (Ipopt by default).
    pub(super) fn prepare(&self) -> R<Vec<FreeSpaceProblem<'_>>> {
        let n = self.free_space.grid.intervals();
        for r in 0..self.robots.len() {
            if let Some(estimate) = self.work_estimate(r, n) {
                let collision = &self.collision;
                estimate
                    .check(&collision.work_limit, collision.backend.max_iterations())
                    .map_err(|e| {
                        self.source().invalid(
                            "problem.intervals",
                            format!(
                                "robot `{}`: {e} (solver.max_seconds, solver.max_iterations)",
                                self.robots[r].name
                            ),
                        )
                    })?;
            }
        }
        (0..self.robots.len())
            .map(|r| {
                let robot = &self.robots[r];
                let settings = if self.has_obstacles(r) {
                    &self.collision.free_space
                } else {
                    &self.free_space
                };
                FreeSpaceProblem::new(&robot.model, &*robot.path, &robot.limits, settings)
                    .map_err(|e| self.topp_error(r, e))
            })
            .collect()
    }

    /// The free-space solve of robot `r`'s `problem` (its motion checked), between its progress
    /// events.
    pub(super) fn free_space_phase(
        &self,
        r: usize,
        problem: &FreeSpaceProblem,
        progress: &mut dyn FnMut(&ProgressEvent),
    ) -> R<FreeSpaceSolution> {
        self.free_space_events(r, progress, || problem.solve(), free_space_summary)
    }

    /// The free-space solve of robot `r`'s `problem` as Algorithm I starts from it (the motion
    /// alone), between its progress events.
    fn free_space_motion_phase(
        &self,
        r: usize,
        problem: &FreeSpaceProblem,
        progress: &mut dyn FnMut(&ProgressEvent),
    ) -> R<FreeSpaceMotion> {
        self.free_space_events(
            r,
            progress,
            || problem.solve_motion(),
            free_space_motion_summary,
        )
    }

    /// `solve` between robot `r`'s free-space progress events, with the `summary` of its result.
    fn free_space_events<T>(
        &self,
        r: usize,
        progress: &mut dyn FnMut(&ProgressEvent),
        solve: impl FnOnce() -> Result<T, ToppError>,
        summary: fn(&T) -> String,
    ) -> R<T> {
        let robot = &self.robots[r].name;
        progress(&ProgressEvent::Started {
            robot: robot.clone(),
            phase: Phase::FreeSpace,
        });
        let free = solve().map_err(|e| self.topp_error(r, e))?;
        progress(&ProgressEvent::Finished {
            robot: robot.clone(),
            phase: Phase::FreeSpace,
            summary: summary(&free),
        });
        Ok(free)
    }

    /// Solves every robot in priority order and certifies each motion.
    ///
    /// A robot without pairs (no bodies, or no obstacle that applies to it) gets the free-space
    /// solve; the others get Algorithm I with the scene's pairs. A robot whose obstacle is the
    /// motion of a robot that was not certified is [`RobotStatus::Skipped`]. An uncertified
    /// outcome is a status of the result, not an error.
    ///
    /// # Errors
    /// [`ScenarioError::Infeasible`] (found before any NLP is solved, for every robot),
    /// [`ScenarioError::Solver`] when a solver cannot run.
    pub fn solve(&self, progress: &mut dyn FnMut(&ProgressEvent)) -> R<ScenarioResult> {
        let started = Instant::now();
        let problems = self.prepare()?;
        let mut timings: Vec<Option<Timing>> = vec![None; self.robots.len()];
        let mut results: Vec<Option<RobotResult>> = vec![None; self.robots.len()];
        for &r in &self.order {
            let result = self.solve_robot(r, &problems[r], &timings, progress)?;
            if result.is_certified() {
                timings[r] = Some(result.timing.clone());
            }
            results[r] = Some(result);
        }
        Ok(ScenarioResult {
            name: self.name.clone(),
            file: self.file.clone(),
            robots: results
                .into_iter()
                .map(|r| r.expect("every robot is solved"))
                .collect(),
            solve_order: self.order.clone(),
            total_seconds: started.elapsed().as_secs_f64(),
            output: self.output.clone(),
            eps: self.eps,
        })
    }

    /// Robot `r`: its free-space solve, then skipped, the free-space answer or Algorithm I.
    fn solve_robot(
        &self,
        r: usize,
        problem: &FreeSpaceProblem,
        timings: &[Option<Timing>],
        progress: &mut dyn FnMut(&ProgressEvent),
    ) -> R<RobotResult> {
        let started = Instant::now();
        let mut result = if let Some(message) = self.blocked(r, timings) {
            let free = self.free_space_phase(r, problem, progress)?;
            let scene = CollisionScene::new(self.robots[r].bodies.clone(), Vec::new(), Vec::new())
                .map_err(|e| self.collision_error(r, e))?;
            let (motion, check) = (free.motion(), free.check);
            let status = (RobotStatus::Skipped, message);
            self.free_space_result((r, problem), (&motion, check), scene, status)
        } else {
            let scene = self.scene_for(r, timings)?;
            if scene.pairs().is_empty() {
                let free = self.free_space_phase(r, problem, progress)?;
                self.certification_phase(r, progress, |s| {
                    s.free_space_answer(r, problem, &free, scene)
                })
            } else {
                let free = self.free_space_motion_phase(r, problem, progress)?;
                self.collision_phase(r, problem, &free, scene, progress)?
            }
        };
        result.total_seconds = started.elapsed().as_secs_f64();
        Ok(result)
    }

    /// Why robot `r` is not solved: a robot whose motion is an obstacle here is not certified.
    fn blocked(&self, r: usize, timings: &[Option<Timing>]) -> Option<String> {
        let robot = &self.robots[r];
        let blocked: Vec<String> = self
            .obstacles
            .iter()
            .filter(|o| o.applies_to[r] && !robot.bodies.is_empty())
            .filter_map(|o| match o.source {
                ObstacleSource::Robot { robot: src, .. } if timings[src].is_none() => {
                    Some(format!("`{}`", self.robots[src].name))
                }
                _ => None,
            })
            .collect();
        (!blocked.is_empty()).then(|| {
            format!(
                "not solved: the motion of {} that it must avoid is not certified",
                blocked.join(", ")
            )
        })
    }

    /// The result of robot `r` with the free-space motion, before anything else is known, with
    /// the limit check `check` of the motion it reports.
    fn free_space_result(
        &self,
        (r, problem): (usize, &FreeSpaceProblem),
        (free, check): (&FreeSpaceMotion, CheckReport),
        scene: CollisionScene,
        (status, message): (RobotStatus, String),
    ) -> RobotResult {
        let robot = &self.robots[r];
        RobotResult {
            name: robot.name.clone(),
            status,
            message,
            collision_problem: !scene.pairs().is_empty(),
            duration: f64::NAN,
            energy: f64::NAN,
            iterations: 0,
            free_space_duration: free.duration,
            free_space_iterations: free.iterations,
            solve_seconds: free.solve_timing.total_seconds,
            total_seconds: 0.0,
            rounds: Vec::new(),
            strategies: Vec::new(),
            start_delay: free.timing.start_delay(),
            clearances: Vec::new(),
            limits: problem.limits().clone(),
            check,
            timing: free.timing.clone(),
            free_space_timing: free.timing.clone(),
            model: robot.model.clone(),
            path: robot.path.clone(),
            scene: Arc::new(scene),
        }
    }

    /// A robot without pairs: the free-space motion is the answer, certified by its limit check.
    fn free_space_answer(
        &self,
        r: usize,
        problem: &FreeSpaceProblem,
        free: &FreeSpaceSolution,
        scene: CollisionScene,
    ) -> RobotResult {
        let (status, message) = if free.is_certified() {
            (RobotStatus::Certified, String::new())
        } else if free.status.is_success() {
            (
                RobotStatus::NotCertified,
                format!(
                    "a limit is exceeded by {:.2e} (relative) on the fine grid",
                    free.check.max_violation()
                ),
            )
        } else {
            (
                RobotStatus::SolverFailed(free.status),
                format!("{} ended with {:?}", free.backend, free.status),
            )
        };
        let (motion, check) = (free.motion(), free.check.clone());
        let mut result =
            self.free_space_result((r, problem), (&motion, check), scene, (status, message));
        result.duration = free.duration;
        result.energy = problem.energy_of(&free.timing);
        result.iterations = free.iterations;
        result
    }

    /// `finish` between the certification phase's progress events of robot `r`.
    fn certification_phase(
        &self,
        r: usize,
        progress: &mut dyn FnMut(&ProgressEvent),
        finish: impl FnOnce(&Self) -> RobotResult,
    ) -> RobotResult {
        let robot = self.robots[r].name.clone();
        progress(&ProgressEvent::Started {
            robot: robot.clone(),
            phase: Phase::Certification,
        });
        let result = finish(self);
        progress(&ProgressEvent::Finished {
            robot,
            phase: Phase::Certification,
            summary: certification_summary(&result),
        });
        result
    }

    /// Algorithm I for robot `r` on its prepared `problem` and free-space motion.
    fn collision_phase(
        &self,
        r: usize,
        problem: &FreeSpaceProblem,
        free: &FreeSpaceMotion,
        scene: CollisionScene,
        progress: &mut dyn FnMut(&ProgressEvent),
    ) -> R<RobotResult> {
        let name = self.robots[r].name.clone();
        progress(&ProgressEvent::Started {
            robot: name.clone(),
            phase: Phase::CollisionSolve,
        });
        let solver = self
            .collision
            .backend
            .solver()
            .map_err(|e| self.solver_error(r, e))?;
        let mut round = 0;
        let mut monitor = |record: &IterationRecord| {
            if record.iteration == 0 {
                round += 1;
            }
            progress(&ProgressEvent::Iteration {
                robot: name.clone(),
                round,
                record: *record,
            });
            Control::Continue
        };
        let solution = solve_collision_from_motion(
            solver.as_ref(),
            problem,
            free,
            &scene,
            &self.collision,
            &mut monitor,
        )
        .map_err(|e| self.collision_error(r, e))?;
        progress(&ProgressEvent::Finished {
            robot: name,
            phase: Phase::CollisionSolve,
            summary: collision_solve_summary(&solution, &scene),
        });
        let status = match solution.status {
            CollisionStatus::Certified => RobotStatus::Certified,
            CollisionStatus::NotCertified => RobotStatus::NotCertified,
            CollisionStatus::CannotBeAvoided => RobotStatus::CannotBeAvoided,
            CollisionStatus::SolverFailed(s) => RobotStatus::SolverFailed(s),
        };
        Ok(self.certification_phase(r, progress, |s| {
            let status = (status, solution.message.clone());
            let mut result =
                s.free_space_result((r, problem), (free, solution.check), scene, status);
            result.collision_problem = true;
            result.duration = solution.duration;
            result.energy = solution.energy;
            result.iterations = solution.iterations;
            result.solve_seconds = solution.solve_seconds;
            result.rounds = solution.rounds;
            result.strategies = solution.strategies;
            result.start_delay = solution.timing.start_delay();
            result.clearances = solution.clearances;
            result.timing = solution.timing;
            result
        }))
    }
}
