//! The collision scene of each robot of a scenario: its bodies against the obstacles that
//! apply to it, other robots' certified motions sampled into moving obstacles.

use super::error::ScenarioError;
use super::resolve::ObstacleSource;
use super::Scenario;
use crate::algorithm::RobotData;
use crate::collision::{CollisionScene, PairSpec, SolveBasis, WorkEstimate};
use crate::geometry::{Motion, Obstacle};
use crate::path::{GeometricPath, PathPoint};
use crate::topp::{controller_times, Timing};

type R<T> = Result<T, ScenarioError>;

/// Rate at which another robot's motion is sampled into an obstacle motion (Hz).
const OBSTACLE_RATE_HZ: f64 = 1000.0;

impl Scenario {
    /// `true` when some obstacle concerns robot `r` (it has bodies and an obstacle applies).
    pub(super) fn has_obstacles(&self, r: usize) -> bool {
        !self.robots[r].bodies.is_empty() && self.obstacles.iter().any(|o| o.applies_to[r])
    }

    /// The estimated work of robot `r`'s collision problem (13), with every pair whose
    /// obstacle moves (another robot's motion counts as moving), or `None` without obstacles.
    pub(super) fn work_estimate(&self, r: usize, intervals: usize) -> Option<WorkEstimate> {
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
        let basis = SolveBasis::of(&self.collision);
        Some(WorkEstimate::for_pairs(
            faces,
            intervals,
            robot.model.dof(),
            basis,
        ))
    }

    /// The obstacles that follow robot `source`'s motion `timing`: one per selected body,
    /// sampled at 1 kHz.
    pub(super) fn sampled_obstacles(
        &self,
        source: usize,
        bodies: &[usize],
        timing: &Timing,
    ) -> R<Vec<Obstacle>> {
        let robot = &self.robots[source];
        let path: &dyn GeometricPath = &*robot.path;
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
    pub(super) fn scene_for(&self, r: usize, timings: &[Option<Timing>]) -> R<CollisionScene> {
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
        CollisionScene::new(robot.bodies.clone(), obstacles, pairs)
            .map_err(|e| self.collision_error(r, e))
    }
}
