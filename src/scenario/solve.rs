//! Solving a scenario: robots in priority order, free space or Algorithm I, progress events.
//!
//! Size: over 900 lines (check, solve and the progress summaries); the summaries and the
//! per-robot phases move apart in issue 12's pipeline redesign, left for it.

use std::sync::Arc;
use std::time::Instant;

use super::error::{ScenarioError, Source};
use super::resolve::ObstacleSource;
use super::result::{RobotResult, RobotStatus, ScenarioResult};
use super::{Scenario, ScenarioPath, ScenarioRobot};
use crate::algorithm::RobotData;
use crate::collision::{
    collision_free_start, collision_ranges, energy_of, solve_collision_with, split_at_rest,
    ClearanceEvaluator, CollisionError, CollisionScene, CollisionSolution, CollisionStatus,
    CriticalRanges, PairSpec, WorkEstimate,
};
use crate::geometry::{Motion, Obstacle};
use crate::nlp::{Control, IterationRecord, SolveError};
use crate::path::{GeometricPath, PathPoint};
use crate::solvers::ipopt::IpoptSolver;
use crate::topp::{
    check_admissible_named, controller_times, lower_limits, sample_path, solve_free_space,
    FreeSpaceSolution, Grid, GridSpec, Timing, ToppError,
};

/// A phase of the solve of one robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Phase {
    /// The free-space problem (5): the reference timing.
    FreeSpace,
    /// Algorithm I's collision-free start and interval search from the free-space timing: the
    /// critical pairs and `s`-intervals ([`Scenario::check`]; `solve` reports them with the
    /// collision solve, which runs the same search).
    Intervals,
    /// The collision problem (13), all solve–certify rounds (iteration events come from here).
    CollisionSolve,
    /// The fine-grid certification of the final motion (clearances and limits).
    Certification,
}

impl std::fmt::Display for Phase {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Phase::FreeSpace => "free space",
            Phase::Intervals => "intervals",
            Phase::CollisionSolve => "collision solve",
            Phase::Certification => "certification",
        })
    }
}

/// Progress of [`Scenario::solve`] and [`Scenario::check`].
#[derive(Debug, Clone, PartialEq)]
pub enum ProgressEvent {
    /// A phase of a robot starts.
    Started {
        /// The robot.
        robot: String,
        /// The phase.
        phase: Phase,
    },
    /// A phase of a robot ended; `summary` is one line of text (e.g. `T = 0.8752 s, 10
    /// iterations`).
    Finished {
        /// The robot.
        robot: String,
        /// The phase.
        phase: Phase,
        /// What came out.
        summary: String,
    },
    /// One Ipopt iteration of the collision solve.
    Iteration {
        /// The robot.
        robot: String,
        /// Solve–certify round, from 1.
        round: usize,
        /// Ipopt's iteration record.
        record: IterationRecord,
    },
}

/// Algorithm I's collision intervals of one pair (steps 2–3), as the collision solve finds
/// them.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PairIntervals {
    /// The pair's name (`body[part] – obstacle[part]`).
    pub pair: String,
    /// Its minimal distance `ε` (m).
    pub eps: f64,
    /// The smallest distance at the coarse points at the free-space timing (m; negative: the
    /// motion without avoidance collides); for a pair at rest, over the fine grid in `s`.
    pub min_distance: f64,
    /// The `s`-intervals where the pair is critical and the collision solve constrains it,
    /// merged; empty when never critical and for a pair at rest:
    /// [`crate::collision::collision_ranges`] between the free-space and the collision-free
    /// start timings, the same search the solve runs.
    pub ranges: Vec<(f64, f64)>,
    /// The pair's obstacle is at rest: its distance does not depend on the timing and is
    /// decided before any NLP; `min_distance` is then its smallest distance over the path
    /// ([`crate::collision::split_at_rest`]).
    pub at_rest: bool,
    /// A pair at rest that comes closer than `ε` minus the certification tolerance: the
    /// obstacle cannot be avoided (the solve answers `CannotBeAvoided`).
    pub unavoidable: bool,
}

/// What [`Scenario::check`] found for one robot.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RobotCheck {
    /// The robot.
    pub name: String,
    /// Number of movable joints.
    pub dof: usize,
    /// The chain's joint names, base to tip.
    pub joints: Vec<String>,
    /// The base and tip links.
    pub chain: (String, String),
    /// Body names.
    pub bodies: Vec<String>,
    /// Names of the obstacles it avoids (`ROBOT/BODY` for other robots' bodies).
    pub obstacles: Vec<String>,
    /// Pair names with their `ε` (m).
    pub pairs: Vec<(String, f64)>,
    /// Free-space `T` (s).
    pub free_space_duration: f64,
    /// Free-space iterations.
    pub free_space_iterations: usize,
    /// Whether the free-space motion is certified (limits).
    pub free_space_certified: bool,
    /// Per pair: the coarse-grid intervals at the free-space timing.
    pub intervals: Vec<PairIntervals>,
    /// The collision-free start's slowdown of the free-space timing (Algorithm I's first
    /// collision solve starts there; NaN when no slowdown up to 8× clears, or without pairs).
    pub start_slowdown: f64,
    /// `true` when another robot's motion is an obstacle here and that robot itself avoids
    /// obstacles: `check` takes its free-space timing, not the timing its collision solve
    /// would give.
    pub approximate: bool,
}

/// The result of [`Scenario::check`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ScenarioCheck {
    /// Per robot, in solve order.
    pub robots: Vec<RobotCheck>,
}

type R<T> = Result<T, ScenarioError>;

/// Rate at which another robot's motion is sampled into an obstacle motion (Hz).
const OBSTACLE_RATE_HZ: f64 = 1000.0;

impl Scenario {
    fn source(&self) -> Source<'_> {
        Source::new(&self.text, &self.file)
    }

    /// The error for a free-space failure of robot `r`.
    fn topp_error(&self, r: usize, e: ToppError) -> ScenarioError {
        let robot = &self.robots[r].name;
        match e {
            ToppError::GravityExceedsTorque { ref joint_name, .. } => {
                let src = self.source();
                let field = format!("robots[{r}].limits.torque.{joint_name}");
                let field = if src.span_of(&field) != src.span_of(&format!("robots[{r}]")) {
                    field
                } else {
                    format!("robots[{r}].limits")
                };
                ScenarioError::Infeasible {
                    location: src.location_of(src.span_of(&field).start),
                    field,
                    robot: robot.clone(),
                    message: e.to_string(),
                }
            }
            ToppError::PointInadmissible { .. }
            | ToppError::BoundarySpeed { .. }
            | ToppError::NotControllable { .. } => {
                let src = self.source();
                let field = format!("robots[{r}].limits");
                ScenarioError::Infeasible {
                    location: src.location_of(src.span_of(&field).start),
                    field,
                    robot: robot.clone(),
                    message: e.to_string(),
                }
            }
            ToppError::Solver(e) => self.solver_error(r, e),
            ToppError::Nlp(e) => ScenarioError::Solver {
                robot: robot.clone(),
                message: e.to_string(),
            },
            ToppError::NotSolved { .. } => ScenarioError::Solver {
                robot: robot.clone(),
                message: e.to_string(),
            },
            ToppError::InvalidSetting { .. } | ToppError::Evaluation { .. } => self
                .source()
                .invalid(&format!("robots[{r}]"), e.to_string()),
        }
    }

    fn solver_error(&self, r: usize, e: SolveError) -> ScenarioError {
        ScenarioError::Solver {
            robot: self.robots[r].name.clone(),
            message: e.to_string(),
        }
    }

    fn collision_error(&self, r: usize, e: CollisionError) -> ScenarioError {
        match e {
            CollisionError::FreeSpace(e) => self.topp_error(r, e),
            CollisionError::Solver(e) => self.solver_error(r, e),
            CollisionError::InvalidSetting { .. } => self
                .source()
                .invalid(&format!("robots[{r}]"), e.to_string()),
            other => ScenarioError::Solver {
                robot: self.robots[r].name.clone(),
                message: other.to_string(),
            },
        }
    }

    /// `true` when some obstacle concerns robot `r` (it has bodies and an obstacle applies).
    fn has_obstacles(&self, r: usize) -> bool {
        !self.robots[r].bodies.is_empty() && self.obstacles.iter().any(|o| o.applies_to[r])
    }

    /// The estimated work of robot `r`'s collision problem (13), with every pair whose
    /// obstacle moves (another robot's motion counts as moving), or `None` without obstacles.
    fn work_estimate(&self, r: usize, intervals: usize) -> Option<WorkEstimate> {
        if !self.has_obstacles(r) {
            return None;
        }
        let robot = &self.robots[r];
        let mut faces = Vec::new();
        for o in self.obstacles.iter().filter(|o| o.applies_to[r]) {
            let moving_parts: Vec<usize> = match &o.source {
                ObstacleSource::Given(obstacle) if obstacle.motion().rest_pose().is_some() => {
                    Vec::new()
                }
                ObstacleSource::Given(obstacle) => {
                    obstacle.parts().iter().map(|p| p.num_faces()).collect()
                }
                ObstacleSource::Robot { robot: src, bodies } => bodies
                    .iter()
                    .flat_map(|&b| self.robots[*src].bodies[b].parts())
                    .map(|p| p.num_faces())
                    .collect(),
            };
            for part in robot.bodies.iter().flat_map(|b| b.parts()) {
                faces.extend(moving_parts.iter().map(|&f| (part.num_faces(), f)));
            }
        }
        Some(WorkEstimate::for_pairs(faces, intervals, robot.model.dof()))
    }

    /// Gravity and boundary speeds against the limits at every grid point of every robot, and
    /// the estimated work of every collision problem against the limit.
    fn precheck(&self) -> R<()> {
        let n = match self.free_space.grid {
            GridSpec::Uniform(n) => n,
            GridSpec::Nodes(ref nodes) => nodes.len() - 1,
        };
        for r in 0..self.robots.len() {
            if let Some(estimate) = self.work_estimate(r, n) {
                let collision = &self.collision;
                estimate
                    .check(&collision.work_limit, collision.ipopt.max_iterations)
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
        let grid = Grid::uniform(n).map_err(|e| self.topp_error(0, e))?;
        for (r, robot) in self.robots.iter().enumerate() {
            let path: &ScenarioPath = &robot.path;
            let samples = sample_path(&robot.model, path, &grid, &robot.limits)
                .map_err(|e| self.topp_error(r, e))?;
            let lowered = lower_limits(&grid, &samples, &robot.limits);
            check_admissible_named(
                &robot.model,
                &grid,
                &lowered,
                self.free_space.start_speed,
                self.free_space.end_speed,
            )
            .map_err(|e| self.topp_error(r, e))?;
        }
        Ok(())
    }

    /// The free-space phase of robot `r`: [`Self::free_space`] between its progress events.
    fn free_space_phase(
        &self,
        r: usize,
        progress: &mut dyn FnMut(&ProgressEvent),
    ) -> R<FreeSpaceSolution> {
        let robot = &self.robots[r].name;
        progress(&ProgressEvent::Started {
            robot: robot.clone(),
            phase: Phase::FreeSpace,
        });
        let free = self.free_space(r)?;
        progress(&ProgressEvent::Finished {
            robot: robot.clone(),
            phase: Phase::FreeSpace,
            summary: free_space_summary(&free),
        });
        Ok(free)
    }

    fn free_space(&self, r: usize) -> R<FreeSpaceSolution> {
        let robot = &self.robots[r];
        let path: &ScenarioPath = &robot.path;
        solve_free_space(&robot.model, path, &robot.limits, &self.free_space)
            .map_err(|e| self.topp_error(r, e))
    }

    /// The obstacles that follow robot `source`'s motion `timing`: one per selected body,
    /// sampled at 1 kHz.
    fn sampled_obstacles(
        &self,
        source: usize,
        bodies: &[usize],
        timing: &Timing,
    ) -> R<Vec<Obstacle>> {
        let robot = &self.robots[source];
        let path: &ScenarioPath = &robot.path;
        let times = controller_times(timing.duration(), OBSTACLE_RATE_HZ);
        let mut data = RobotData::new(&robot.model);
        let mut point = PathPoint::zeros(robot.model.dof());
        let mut poses = vec![Vec::with_capacity(times.len()); bodies.len()];
        let fail = |message: String| ScenarioError::Solver {
            robot: robot.name.clone(),
            message,
        };
        for &t in &times {
            let state = timing.state_at(t);
            path.evaluate_into(state.s, &mut point)
                .map_err(|e| fail(e.to_string()))?;
            for (k, &b) in bodies.iter().enumerate() {
                let pose = robot.bodies[b]
                    .pose(&robot.model, &mut data, point.q.as_slice())
                    .map_err(|e| fail(e.to_string()))?;
                poses[k].push(pose);
            }
        }
        bodies
            .iter()
            .zip(poses)
            .map(|(&b, poses)| {
                let body = &robot.bodies[b];
                let motion =
                    Motion::sampled(times.clone(), poses).map_err(|e| fail(e.to_string()))?;
                Obstacle::new(
                    &format!("{}/{}", robot.name, body.name()),
                    body.parts().to_vec(),
                    motion,
                )
                .map_err(|e| fail(e.to_string()))
            })
            .collect()
    }

    /// The collision scene of robot `r`, with other robots' motions from `timings`.
    fn scene_for(&self, r: usize, timings: &[Option<Timing>]) -> R<CollisionScene> {
        let robot = &self.robots[r];
        let mut obstacles = Vec::new();
        let mut entry_of = Vec::new();
        if !robot.bodies.is_empty() {
            for (j, o) in self.obstacles.iter().enumerate() {
                if !o.applies_to[r] {
                    continue;
                }
                match &o.source {
                    ObstacleSource::Given(obstacle) => {
                        obstacles.push(obstacle.clone());
                        entry_of.push(j);
                    }
                    ObstacleSource::Robot { robot: src, bodies } => {
                        let timing =
                            timings[*src]
                                .as_ref()
                                .ok_or_else(|| ScenarioError::Solver {
                                    robot: robot.name.clone(),
                                    message: format!(
                                        "internal: robot `{}` was not solved before it",
                                        self.robots[*src].name
                                    ),
                                })?;
                        for ob in self.sampled_obstacles(*src, bodies, timing)? {
                            obstacles.push(ob);
                            entry_of.push(j);
                        }
                    }
                }
            }
        }
        let mut pairs = Vec::new();
        for (i, body) in robot.bodies.iter().enumerate() {
            for (k, obstacle) in obstacles.iter().enumerate() {
                let eps = self
                    .pairs
                    .iter()
                    .rev()
                    .find(|p| p.robot == r && p.body == i && p.obstacle == entry_of[k])
                    .map_or(self.eps, |p| p.eps);
                for ip in 0..body.parts().len() {
                    for jp in 0..obstacle.parts().len() {
                        pairs.push(PairSpec {
                            body: i,
                            body_part: ip,
                            obstacle: k,
                            obstacle_part: jp,
                            eps,
                            name: format!("{}[{ip}] – {}[{jp}]", body.name(), obstacle.name()),
                        });
                    }
                }
            }
        }
        Ok(CollisionScene {
            bodies: robot.bodies.clone(),
            obstacles,
            pairs,
        })
    }

    /// The intervals phase of robot `r` (in [`Scenario::check`]): the collision-free start
    /// and the interval search of Algorithm I from the free-space `timing`, between progress
    /// events. Returns the pairs' intervals and the start's slowdown (NaN when no slowdown up to
    /// 8× clears).
    fn intervals_phase(
        &self,
        r: usize,
        scene: &CollisionScene,
        timing: &Timing,
        progress: &mut dyn FnMut(&ProgressEvent),
    ) -> R<(Vec<PairIntervals>, f64)> {
        let robot = &self.robots[r];
        progress(&ProgressEvent::Started {
            robot: robot.name.clone(),
            phase: Phase::Intervals,
        });
        let (intervals, slowdown) = self
            .pair_intervals(robot, scene, timing)
            .map_err(|e| self.collision_error(r, e))?;
        progress(&ProgressEvent::Finished {
            robot: robot.name.clone(),
            phase: Phase::Intervals,
            summary: intervals_summary(&intervals, slowdown),
        });
        Ok((intervals, slowdown))
    }

    /// Algorithm I steps 2–3 from the free-space `timing`: the collision-free start
    /// ([`collision_free_start`]), the critical ranges ([`collision_ranges`]) and, per pair,
    /// the smallest distance at the coarse points at `timing`.
    fn pair_intervals(
        &self,
        robot: &ScenarioRobot,
        scene: &CollisionScene,
        timing: &Timing,
    ) -> Result<(Vec<PairIntervals>, f64), CollisionError> {
        let path: &ScenarioPath = &robot.path;
        let settings = &self.collision;
        let grid = Grid::from_nodes(timing.s.clone())?;
        let split = split_at_rest(
            &robot.model,
            path,
            scene,
            &grid,
            &settings.check,
            settings.clearance_tolerance,
        )?;
        let moving = &split.moving_scene;
        let (ranges, slowdown) = if moving.pairs.is_empty() {
            (split.full_ranges(Vec::new()), 1.0)
        } else {
            let (start, slowdown) =
                match collision_free_start(&robot.model, path, moving, timing, &settings.check)? {
                    Some((start, factor)) => (start, factor),
                    None => (timing.clone(), f64::NAN),
                };
            let ranges = collision_ranges(&robot.model, path, moving, settings, timing, &start)?;
            (split.full_ranges(ranges), slowdown)
        };
        let c = settings.coarse_intervals;
        let mut evaluator = ClearanceEvaluator::new(&robot.model, path, scene);
        let mut min_distance = vec![f64::INFINITY; scene.pairs.len()];
        let mut distances = Vec::new();
        for j in 0..=c {
            let s = j as f64 / c as f64;
            evaluator.distances_at(timing, timing.time_at_s(s), &mut distances)?;
            for (m, &d) in min_distance.iter_mut().zip(&distances) {
                *m = m.min(d);
            }
        }
        let intervals = scene
            .pairs
            .iter()
            .zip(ranges)
            .zip(min_distance)
            .map(|((p, r), min_distance)| PairIntervals {
                pair: p.name.clone(),
                eps: p.eps,
                // A pair at rest: its smallest distance over the fine grid in s.
                min_distance: if r.at_rest {
                    r.min_distance
                } else {
                    min_distance
                },
                ranges: r.ranges,
                at_rest: r.at_rest,
                unavoidable: r.at_rest && r.min_distance < p.eps - settings.clearance_tolerance,
            })
            .collect();
        Ok((intervals, slowdown))
    }

    /// Validates the problems against the limits, solves every robot's free-space problem and
    /// runs Algorithm I's collision-free start and interval search from that timing (steps
    /// 1–3, the library's [`collision_free_start`] and [`collision_ranges`], as the solve does),
    /// without the collision solve. Another robot's motion is taken at its free-space timing.
    ///
    /// # Errors
    /// [`ScenarioError::Infeasible`] for limits the path cannot satisfy,
    /// [`ScenarioError::Solver`] when a solver cannot run.
    pub fn check(&self, progress: &mut dyn FnMut(&ProgressEvent)) -> R<ScenarioCheck> {
        self.precheck()?;
        let mut timings: Vec<Option<Timing>> = vec![None; self.robots.len()];
        let mut robots = Vec::new();
        for &r in &self.order {
            let robot = &self.robots[r];
            let name = robot.name.clone();
            let free = self.free_space_phase(r, progress)?;
            timings[r] = Some(free.timing.clone());
            let scene = self.scene_for(r, &timings)?;
            // Another robot's free-space timing is its final one unless it avoids obstacles.
            let approximate = !robot.bodies.is_empty()
                && self.obstacles.iter().any(|o| match o.source {
                    ObstacleSource::Robot { robot: src, .. } => {
                        o.applies_to[r] && self.has_obstacles(src)
                    }
                    ObstacleSource::Given(_) => false,
                });
            let (intervals, start_slowdown) = if scene.pairs.is_empty() {
                (Vec::new(), f64::NAN)
            } else {
                self.intervals_phase(r, &scene, &free.timing, progress)?
            };
            robots.push(RobotCheck {
                name,
                dof: robot.model.dof(),
                joints: robot
                    .model
                    .joint_names()
                    .iter()
                    .map(|s| s.to_string())
                    .collect(),
                chain: (
                    robot.model.base_link().to_string(),
                    robot.model.tip_link().to_string(),
                ),
                bodies: robot.bodies.iter().map(|b| b.name().to_string()).collect(),
                obstacles: scene
                    .obstacles
                    .iter()
                    .map(|o| o.name().to_string())
                    .collect(),
                pairs: scene
                    .pairs
                    .iter()
                    .map(|p| (p.name.clone(), p.eps))
                    .collect(),
                free_space_duration: free.duration,
                free_space_iterations: free.iterations,
                free_space_certified: free.is_certified(),
                intervals,
                start_slowdown,
                approximate,
            });
        }
        Ok(ScenarioCheck { robots })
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
        self.precheck()?;
        let mut timings: Vec<Option<Timing>> = vec![None; self.robots.len()];
        let mut results: Vec<Option<RobotResult>> = vec![None; self.robots.len()];
        for &r in &self.order {
            let result = self.solve_robot(r, &timings, progress)?;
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

    fn solve_robot(
        &self,
        r: usize,
        timings: &[Option<Timing>],
        progress: &mut dyn FnMut(&ProgressEvent),
    ) -> R<RobotResult> {
        let started = Instant::now();
        let robot = &self.robots[r];
        let name = robot.name.clone();
        let path: &ScenarioPath = &robot.path;
        let free = self.free_space_phase(r, progress)?;
        let energy = |timing: &Timing| {
            energy_of(timing, &robot.model, path, &robot.limits)
                .map_err(|e| self.collision_error(r, e))
        };
        // Robots whose motion is an obstacle here must be certified.
        let blocked: Vec<&str> = self
            .obstacles
            .iter()
            .filter(|o| o.applies_to[r] && !robot.bodies.is_empty())
            .filter_map(|o| match o.source {
                ObstacleSource::Robot { robot: src, .. } if timings[src].is_none() => {
                    Some(self.robots[src].name.as_str())
                }
                _ => None,
            })
            .collect();
        let base = |status: RobotStatus, message: String, scene: CollisionScene| RobotResult {
            name: name.clone(),
            status,
            message,
            collision_problem: !scene.pairs.is_empty(),
            duration: f64::NAN,
            energy: f64::NAN,
            iterations: 0,
            free_space_duration: free.duration,
            free_space_iterations: free.iterations,
            solve_seconds: free.solve_timing.total_seconds,
            total_seconds: 0.0,
            rounds: Vec::new(),
            clearances: Vec::new(),
            limits: robot.limits.clone(),
            check: free.check.clone(),
            timing: free.timing.clone(),
            free_space_timing: free.timing.clone(),
            model: robot.model.clone(),
            path: robot.path.clone(),
            scene: Arc::new(scene),
        };
        if !blocked.is_empty() {
            let mut result = base(
                RobotStatus::Skipped,
                format!(
                    "not solved: the motion of {} that it must avoid is not certified",
                    blocked
                        .iter()
                        .map(|b| format!("`{b}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
                CollisionScene {
                    bodies: robot.bodies.clone(),
                    obstacles: Vec::new(),
                    pairs: Vec::new(),
                },
            );
            result.total_seconds = started.elapsed().as_secs_f64();
            return Ok(result);
        }
        let scene = self.scene_for(r, timings)?;
        if scene.pairs.is_empty() {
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
                    format!("Ipopt ended with {:?}", free.status),
                )
            };
            progress(&ProgressEvent::Started {
                robot: name.clone(),
                phase: Phase::Certification,
            });
            let e = energy(&free.timing)?;
            let mut result = base(status, message, scene);
            result.duration = free.duration;
            result.energy = e;
            result.iterations = free.iterations;
            result.total_seconds = started.elapsed().as_secs_f64();
            progress(&ProgressEvent::Finished {
                robot: name.clone(),
                phase: Phase::Certification,
                summary: certification_summary(&result),
            });
            return Ok(result);
        }

        progress(&ProgressEvent::Started {
            robot: name.clone(),
            phase: Phase::CollisionSolve,
        });
        let solver =
            IpoptSolver::new(self.collision.ipopt.clone()).map_err(|e| self.solver_error(r, e))?;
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
        let solution = solve_collision_with(
            &solver,
            &robot.model,
            path,
            &robot.limits,
            &scene,
            &self.collision,
            &mut monitor,
        )
        .map_err(|e| self.collision_error(r, e))?;
        progress(&ProgressEvent::Finished {
            robot: name.clone(),
            phase: Phase::CollisionSolve,
            summary: collision_solve_summary(&solution, &scene),
        });
        progress(&ProgressEvent::Started {
            robot: name.clone(),
            phase: Phase::Certification,
        });
        let status = match solution.status {
            CollisionStatus::Certified => RobotStatus::Certified,
            CollisionStatus::NotCertified => RobotStatus::NotCertified,
            CollisionStatus::CannotBeAvoided => RobotStatus::CannotBeAvoided,
            CollisionStatus::SolverFailed(s) => RobotStatus::SolverFailed(s),
        };
        let result = RobotResult {
            name: name.clone(),
            status,
            message: solution.message.clone(),
            collision_problem: true,
            duration: solution.duration,
            energy: solution.energy,
            iterations: solution.iterations,
            // The free-space phase's solve (reported in its progress event); Algorithm I's own
            // free-space step (native by default) has the same T to round-off.
            free_space_duration: free.duration,
            free_space_iterations: free.iterations,
            solve_seconds: solution.solve_seconds,
            total_seconds: started.elapsed().as_secs_f64(),
            rounds: solution.rounds,
            clearances: solution.clearances,
            limits: robot.limits.clone(),
            check: solution.check,
            timing: solution.timing,
            free_space_timing: free.timing.clone(),
            model: robot.model.clone(),
            path: robot.path.clone(),
            scene: Arc::new(scene),
        };
        progress(&ProgressEvent::Finished {
            robot: name,
            phase: Phase::Certification,
            summary: certification_summary(&result),
        });
        Ok(result)
    }
}

fn free_space_summary(free: &FreeSpaceSolution) -> String {
    format!(
        "T = {:.4} s, {} iterations, {:?}{}",
        free.duration,
        free.iterations,
        free.status,
        if free.is_certified() {
            ", limits certified"
        } else {
            ", limits NOT certified"
        }
    )
}

fn intervals_summary(intervals: &[PairIntervals], start_slowdown: f64) -> String {
    let start = if intervals.iter().all(|p| p.at_rest) {
        "every obstacle is at rest: no collision solve is needed unless one is too close"
            .to_string()
    } else if start_slowdown.is_finite() {
        format!("start {start_slowdown:.2}x slower than free space")
    } else {
        "no collision-free slowdown up to 8x".to_string()
    };
    let parts: Vec<String> = intervals
        .iter()
        .map(|p| format!("{}: min {:+.4} m", p.pair, p.min_distance))
        .collect();
    format!(
        "{start}; at the free-space timing {}; {}",
        parts.join(", "),
        ranges_summary(intervals.iter().map(|p| PairRanges {
            name: &p.pair,
            ranges: &p.ranges,
            at_rest: p.at_rest,
            min_distance: p.min_distance,
        }))
    )
}

/// One line on the collision solve of `solution` for `scene`'s pairs.
fn collision_solve_summary(solution: &CollisionSolution, scene: &CollisionScene) -> String {
    if solution.rounds.is_empty() {
        return match solution.status {
            CollisionStatus::Certified => format!(
                "no collision solve: {}; {}",
                if solution.intervals.iter().all(|c| c.at_rest) {
                    "every obstacle is at rest and clear of the path"
                } else {
                    "the free-space motion keeps every clearance"
                },
                ranges_summary(scene.pairs.iter().zip(&solution.intervals).map(pair_ranges))
            ),
            _ => format!(
                "no collision solve: {:?}: {}",
                solution.status, solution.message
            ),
        };
    }
    let start = if solution.start_slowdown.is_finite() {
        format!(
            "start {:.2}x slower than free space",
            solution.start_slowdown
        )
    } else {
        "cold start at a constant path speed".to_string()
    };
    // Without intervals every moving pair has the range [0, 1]: every node.
    let constrained = ranges_summary(scene.pairs.iter().zip(&solution.intervals).map(pair_ranges));
    format!(
        "{:?}, {} iterations in {} round(s), {:.2} s in Ipopt; {start}; {constrained}",
        solution.status,
        solution.iterations,
        solution.rounds.len(),
        solution.solve_seconds,
    )
}

/// What [`ranges_summary`] says of one pair.
struct PairRanges<'a> {
    name: &'a str,
    ranges: &'a [(f64, f64)],
    at_rest: bool,
    min_distance: f64,
}

fn pair_ranges<'a>((p, c): (&'a PairSpec, &'a CriticalRanges)) -> PairRanges<'a> {
    PairRanges {
        name: &p.name,
        ranges: &c.ranges,
        at_rest: c.at_rest,
        min_distance: c.min_distance,
    }
}

/// `intervals pair: s in [a, b], …; pair: never critical; pair: at rest, …`: where the pairs
/// are constrained.
fn ranges_summary<'a>(pairs: impl Iterator<Item = PairRanges<'a>>) -> String {
    let parts: Vec<String> = pairs
        .map(|p| {
            let ranges = if p.at_rest {
                format!(
                    "at rest, never constrained (min {:.5} m over the path)",
                    p.min_distance
                )
            } else if p.ranges.is_empty() {
                "never critical".to_string()
            } else {
                p.ranges
                    .iter()
                    .map(|(a, b)| format!("s in [{a:.2}, {b:.2}]"))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            format!("{}: {ranges}", p.name)
        })
        .collect();
    if parts.is_empty() {
        "no pair".to_string()
    } else {
        format!("intervals {}", parts.join("; "))
    }
}

fn certification_summary(r: &RobotResult) -> String {
    let mut s = format!("{:?}", r.status);
    if r.duration.is_finite() {
        s.push_str(&format!(", T = {:.4} s", r.duration));
    }
    if !r.clearances.is_empty() {
        s.push_str(&format!(", min clearance {:.5} m", r.min_clearance()));
    }
    s.push_str(&format!(
        ", worst limit excess {:+.2e} (relative)",
        r.worst_limit_excess()
    ));
    if !r.message.is_empty() {
        s.push_str(&format!(" — {}", r.message));
    }
    s
}
