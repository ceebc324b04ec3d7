//! `toppath check`: a scenario's problems validated and Algorithm I's first steps (free space,
//! collision-free start, intervals) run without the collision solve.

use super::error::ScenarioError;
use super::progress::{ranges_summary, PairRanges, Phase, ProgressEvent};
use super::resolve::ObstacleSource;
use super::{Scenario, ScenarioRobot};
use crate::collision::{
    collision_free_start, collision_ranges, split_at_rest, ClearanceEvaluator, CollisionError,
    CollisionScene,
};
use crate::topp::{FreeSpaceProblem, Timing};

type R<T> = Result<T, ScenarioError>;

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

impl Scenario {
    /// The intervals phase of robot `r` (in [`Scenario::check`]): the collision-free start
    /// and the interval search of Algorithm I from the free-space `timing`, between progress
    /// events. Returns the pairs' intervals and the start's slowdown (NaN when no slowdown up to
    /// 8× clears).
    fn intervals_phase(
        &self,
        r: usize,
        problem: &FreeSpaceProblem,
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
            .pair_intervals(robot, problem, scene, timing)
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
        problem: &FreeSpaceProblem,
        scene: &CollisionScene,
        timing: &Timing,
    ) -> Result<(Vec<PairIntervals>, f64), CollisionError> {
        let path = problem.path();
        let settings = &self.collision;
        let check = &settings.free_space.check;
        let split = split_at_rest(problem, scene, settings)?;
        let moving = &split.moving_scene;
        let (ranges, slowdown) = if moving.pairs().is_empty() {
            (split.full_ranges(Vec::new()), 1.0)
        } else {
            let (start, slowdown) =
                match collision_free_start(&robot.model, path, moving, timing, check)? {
                    Some((start, factor)) => (start, factor),
                    None => (timing.clone(), f64::NAN),
                };
            let ranges = collision_ranges(&robot.model, path, moving, settings, timing, &start)?;
            (split.full_ranges(ranges), slowdown)
        };
        let c = settings.coarse_intervals;
        let mut evaluator = ClearanceEvaluator::new(&robot.model, path, scene);
        let mut min_distance = vec![f64::INFINITY; scene.pairs().len()];
        let mut distances = Vec::new();
        for j in 0..=c {
            let s = j as f64 / c as f64;
            evaluator.distances_at(timing, timing.time_at_s(s), &mut distances)?;
            for (m, &d) in min_distance.iter_mut().zip(&distances) {
                *m = m.min(d);
            }
        }
        let intervals = scene
            .pairs()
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
        let problems = self.prepare()?;
        let mut timings: Vec<Option<Timing>> = vec![None; self.robots.len()];
        let mut robots = Vec::new();
        for &r in &self.order {
            let robot = &self.robots[r];
            let name = robot.name.clone();
            let problem = &problems[r];
            let free = self.free_space_phase(r, problem, progress)?;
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
            let (intervals, start_slowdown) = if scene.pairs().is_empty() {
                (Vec::new(), f64::NAN)
            } else {
                self.intervals_phase(r, problem, &scene, &free.timing, progress)?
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
                    .obstacles()
                    .iter()
                    .map(|o| o.name().to_string())
                    .collect(),
                pairs: scene
                    .pairs()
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
