//! The safe side of online re-planning through the C API ([`crate::replan`]): the obstacle
//! estimates set on a handle and, per robot, the plan being executed and the outcome of the
//! last re-plan. No raw pointer reaches this module.
//!
//! The scene of a re-plan is the robot's scene of the last solve (its obstacles on the
//! scenario's clock, `t = 0` at the start of the solved motion), with the motion of every
//! estimated obstacle replaced by its constant-velocity estimate and the `ε` of its pairs grown
//! by the estimate's margin ([`CollisionScene::with_obstacle_estimate`], applied to the solved
//! scene each time, so margins never add up over calls).

use nalgebra::Vector3;

use super::codes::{ToppathCode, ToppathReplanStatus};
use super::last_error::CapiError;
use crate::collision::{CollisionError, CollisionScene};
use crate::geometry::{Motion, Obstacle};
use crate::path::GeometricPath;
use crate::replan::{ExecutedState, Plan, ReplanError, ReplanSettings, ReplanStatus, Replanner};
use crate::scenario::{RobotResult, RobotStatus, Scenario, ScenarioResult};
use crate::spatial::Pose;
use crate::topp::{JointState, MotionEvaluator, ToppError};

/// The estimate of one obstacle's motion, set by `toppath_set_obstacle_estimate`.
#[derive(Debug, Clone)]
struct ObstacleEstimate {
    /// The obstacle's name in the scenario.
    name: String,
    /// Its predicted motion on the scenario's clock.
    motion: Motion,
    /// Growth of the `ε` of every pair with it (m, ≥ 0), relative to the scenario's `ε`.
    margin: f64,
}

/// The re-planning state of one robot.
#[derive(Debug, Clone, Default)]
struct RobotPlans {
    /// The plan being executed: the latest certified one (`Replanned` or `Stopping`); the
    /// warm start of the next re-plan.
    current: Option<Plan>,
    /// The latest re-plan when it was `Unsafe` (it hands out no motion, so `current` stays).
    last_unsafe: Option<Plan>,
}

impl RobotPlans {
    /// The outcome of the latest re-plan.
    fn last(&self) -> Option<&Plan> {
        self.last_unsafe.as_ref().or(self.current.as_ref())
    }
}

/// The estimates and plans of a `ToppathProblem`.
#[derive(Debug, Clone, Default)]
pub(crate) struct Online {
    /// One per obstacle name (a new estimate of an obstacle replaces the old one).
    estimates: Vec<ObstacleEstimate>,
    /// Per robot (file order); empty until the first re-plan after a solve.
    robots: Vec<RobotPlans>,
}

/// The arguments of `toppath_set_obstacle_estimate`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct EstimateArgs<'a> {
    /// Obstacle name (the file's `obstacles[].name`).
    pub obstacle: &'a str,
    /// Position of the obstacle frame's origin at `time` (m, world).
    pub position: [f64; 3],
    /// Its constant velocity (m/s, world).
    pub velocity: [f64; 3],
    /// The time of `position` (s, scenario clock).
    pub time: f64,
    /// Growth of the pairs' `ε` (m, ≥ 0).
    pub margin: f64,
}

fn invalid(message: String) -> CapiError {
    CapiError::new(ToppathCode::InvalidArgument, message)
}

/// `true` for an obstacle of a solved scene that is another robot's body along its solved
/// motion (named `ROBOT/BODY`; the file's obstacle names have no `/`).
fn follows_a_robot(name: &str) -> bool {
    name.contains('/')
}

/// The obstacles with a given shape and motion in the solved scenes, in order of first
/// appearance (an obstacle is in the scene of every robot that avoids it).
fn given_obstacles(result: &ScenarioResult) -> Vec<&Obstacle> {
    let mut out: Vec<&Obstacle> = Vec::new();
    for r in &result.robots {
        for o in r.scene().obstacles() {
            if !follows_a_robot(o.name()) && !out.iter().any(|known| known.name() == o.name()) {
                out.push(o);
            }
        }
    }
    out
}

/// `` `a`, `b` `` for messages.
fn quoted_list<'a>(names: impl Iterator<Item = &'a str>) -> String {
    names
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

impl Online {
    /// Forgets every plan (a new solve or an option change); the estimates stay.
    pub fn discard_plans(&mut self) {
        self.robots.clear();
    }

    /// Checks and keeps the estimate `args` of an obstacle of the solved `result`; it replaces
    /// an earlier estimate of the same obstacle. On error nothing changes.
    pub fn set_estimate(
        &mut self,
        result: &ScenarioResult,
        args: &EstimateArgs,
    ) -> Result<(), CapiError> {
        let obstacles = given_obstacles(result);
        let Some(obstacle) = obstacles.iter().find(|o| o.name() == args.obstacle) else {
            let known = if obstacles.is_empty() {
                "the scenario has no obstacle with a shape of its own (obstacles that follow \
                 another robot's solved motion cannot be estimated)"
                    .to_string()
            } else {
                format!(
                    "the scenario's obstacles are {}",
                    quoted_list(obstacles.iter().map(|o| o.name()))
                )
            };
            return Err(invalid(format!(
                "`obstacle_name` = `{}` is not an obstacle of the scenario: {known}",
                args.obstacle
            )));
        };
        for (argument, values) in [("position", args.position), ("velocity", args.velocity)] {
            if let Some(i) = values.iter().position(|v| !v.is_finite()) {
                return Err(invalid(format!(
                    "`{argument}[{i}]` = {} must be a finite number",
                    values[i]
                )));
            }
        }
        if !args.time.is_finite() {
            return Err(invalid(format!(
                "`time` = {} s must be a finite time",
                args.time
            )));
        }
        if !(args.margin.is_finite() && args.margin >= 0.0) {
            return Err(invalid(format!(
                "`margin` = {} m must be a finite distance >= 0 (it is added to the scenario's \
                 eps of every pair with the obstacle)",
                args.margin
            )));
        }
        let velocity = Vector3::from(args.velocity);
        let at_zero = Vector3::from(args.position) - velocity * args.time;
        let rotation = obstacle.motion().pose_at(args.time).rotation;
        let motion =
            Motion::constant_velocity(Pose::new(rotation, at_zero), velocity, Vector3::zeros())
                .map_err(|e| invalid(format!("the estimate of `{}`: {e}", args.obstacle)))?;
        let estimate = ObstacleEstimate {
            name: args.obstacle.to_string(),
            motion,
            margin: args.margin,
        };
        match self.estimates.iter_mut().find(|e| e.name == args.obstacle) {
            Some(old) => *old = estimate,
            None => self.estimates.push(estimate),
        }
        Ok(())
    }

    /// The scene of robot `robot` (of the solved `result`) with the estimates.
    fn scene(&self, result: &ScenarioResult, robot: usize) -> Result<CollisionScene, CapiError> {
        let r = &result.robots[robot];
        let followed: Vec<&str> = r
            .scene()
            .obstacles()
            .iter()
            .map(|o| o.name())
            .filter(|n| follows_a_robot(n))
            .collect();
        if r.status == RobotStatus::Skipped || !followed.is_empty() {
            let what = if followed.is_empty() {
                format!("it was skipped ({})", r.message)
            } else {
                format!("it avoids {}", quoted_list(followed.into_iter()))
            };
            return Err(invalid(format!(
                "robot {robot} (`{}`) cannot be re-planned: {what}, and re-planning a robot \
                 against other robots' solved motions is not supported (those robots may be \
                 re-planned themselves); robots whose obstacles have shapes and motions of their \
                 own can be",
                r.name
            )));
        }
        if r.scene().pairs().is_empty() {
            return Err(invalid(format!(
                "robot {robot} (`{}`) cannot be re-planned: it avoids no obstacle (no pair of a \
                 body and an obstacle), so there is nothing to re-plan for; its solved motion \
                 (toppath_sample) stays valid",
                r.name
            )));
        }
        let mut scene = (**r.scene()).clone();
        for e in &self.estimates {
            if let Some(k) = scene.obstacles().iter().position(|o| o.name() == e.name) {
                scene = scene
                    .with_obstacle_estimate(k, e.motion.clone(), e.margin)
                    .map_err(|e| collision_error(&e))?;
            }
        }
        Ok(scene)
    }

    /// Re-plans robot `robot` of the solved `scenario` (`result`) from `state` under
    /// `budget_seconds`, warm-started from its current plan; keeps the new plan (the current
    /// one when certified) and returns its status. On error nothing changes.
    pub fn replan(
        &mut self,
        scenario: &Scenario,
        result: &ScenarioResult,
        robot: usize,
        state: ExecutedState,
        budget_seconds: f64,
    ) -> Result<ToppathReplanStatus, CapiError> {
        if budget_seconds.is_nan() || budget_seconds <= 0.0 {
            return Err(invalid(format!(
                "`budget_seconds` = {budget_seconds} must be a time > 0 s (INFINITY for no \
                 budget)"
            )));
        }
        let scene = self.scene(result, robot)?;
        let r: &RobotResult = &result.robots[robot];
        let path: &dyn GeometricPath = &**r.path();
        let settings = ReplanSettings {
            budget_seconds,
            ..ReplanSettings::from_collision(scenario.collision_settings().clone())
        };
        let limits = scenario.robots()[robot].limits();
        let replanner = Replanner::new(r.model(), path, limits, settings).map_err(replan_error)?;
        let previous = self.robots.get(robot).and_then(|p| p.current.as_ref());
        let plan = replanner
            .replan(state, &scene, previous)
            .map_err(replan_error)?;
        let status = replan_status(&plan.status);
        if self.robots.len() < result.robots.len() {
            self.robots
                .resize_with(result.robots.len(), RobotPlans::default);
        }
        let plans = &mut self.robots[robot];
        if plan.is_certified() {
            plans.current = Some(plan);
            plans.last_unsafe = None;
        } else {
            plans.last_unsafe = Some(plan);
        }
        Ok(status)
    }

    /// The plan robot `robot` executes: its latest certified re-plan.
    pub fn current(&self, robot: usize) -> Result<&Plan, CapiError> {
        let plans = self.robots.get(robot);
        match plans.and_then(|p| p.current.as_ref()) {
            Some(plan) => Ok(plan),
            None if plans.is_some_and(|p| p.last_unsafe.is_some()) => Err(CapiError::new(
                ToppathCode::NoMotion,
                format!(
                    "robot {robot} has no plan to execute: its only re-plans since the solve were \
                     unsafe (no motion is handed out; see toppath_replan_unsafe_report)"
                ),
            )),
            None => Err(no_replan(robot)),
        }
    }

    /// The outcome of robot `robot`'s latest re-plan.
    pub fn last(&self, robot: usize) -> Result<&Plan, CapiError> {
        self.robots
            .get(robot)
            .and_then(RobotPlans::last)
            .ok_or_else(|| no_replan(robot))
    }

    /// The current plan of robot `robot` at time `t` (s, scenario clock, not before the plan's
    /// start): path state and joint state.
    pub fn sample(
        &self,
        result: &ScenarioResult,
        robot: usize,
        t: f64,
    ) -> Result<JointState, CapiError> {
        let plan = self.current(robot)?;
        if !t.is_finite() {
            return Err(invalid(format!("`t` = {t} s must be a finite time")));
        }
        if t < plan.start.t {
            return Err(invalid(format!(
                "`t` = {t} s is before the start of robot {robot}'s plan at {} s: a plan \
                 takes over at the time it was re-planned from; sample what the robot executes \
                 until then before toppath_replan replaces it",
                plan.start.t
            )));
        }
        let r = &result.robots[robot];
        let path: &dyn GeometricPath = &**r.path();
        MotionEvaluator::new(r.model(), path)
            .joint_state(plan.state_at(t))
            .map_err(|e| CapiError::new(ToppathCode::Evaluation, e.to_string()))
    }
}

fn no_replan(robot: usize) -> CapiError {
    CapiError::new(
        ToppathCode::NotSolved,
        format!(
            "robot {robot} has no plan yet: call toppath_replan first (toppath_solve and the \
             option setters discard the plans)"
        ),
    )
}

/// The C status of a plan.
pub(crate) fn replan_status(status: &ReplanStatus) -> ToppathReplanStatus {
    match status {
        ReplanStatus::Replanned => ToppathReplanStatus::Replanned,
        ReplanStatus::Stopping => ToppathReplanStatus::Stopping,
        ReplanStatus::Unsafe(_) => ToppathReplanStatus::Unsafe,
    }
}

/// A re-plan error as a C API error: invalid states and settings name the argument.
fn replan_error(e: ReplanError) -> CapiError {
    match e {
        ReplanError::InvalidState { field, reason } => invalid(format!("`{field}`: {reason}")),
        ReplanError::InvalidSetting { field, reason } => invalid(format!("`{field}`: {reason}")),
        ReplanError::Collision(e) => collision_error(&e),
        ReplanError::FreeSpace(e) => topp_error(&e),
    }
}

fn collision_error(e: &CollisionError) -> CapiError {
    match e {
        CollisionError::FreeSpace(e) => topp_error(e),
        CollisionError::InvalidSetting { .. } => invalid(e.to_string()),
        CollisionError::Path { .. } => CapiError::new(ToppathCode::Evaluation, e.to_string()),
        _ => CapiError::new(ToppathCode::SolverFailed, e.to_string()),
    }
}

fn topp_error(e: &ToppError) -> CapiError {
    let code = match e {
        ToppError::GravityExceedsTorque { .. }
        | ToppError::PointInadmissible { .. }
        | ToppError::BoundarySpeed { .. }
        | ToppError::NotControllable { .. } => ToppathCode::Infeasible,
        ToppError::InvalidSetting { .. } => ToppathCode::InvalidArgument,
        ToppError::Evaluation { .. } => ToppathCode::Evaluation,
        _ => ToppathCode::SolverFailed,
    };
    CapiError::new(code, e.to_string())
}
