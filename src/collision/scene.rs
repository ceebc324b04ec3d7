//! The collision scene: robot bodies, obstacles and the pairs of convex parts to keep apart.

use crate::algorithm::{attached_frame_pose, RobotData};
use crate::geometry::{ConvexPolyhedron, Motion, Obstacle, RobotBody};
use crate::robot::RobotModel;
use crate::spatial::Pose;

use super::error::CollisionError;

/// One pair of convex parts: part `body_part` of robot body `body` and part `obstacle_part` of
/// obstacle `obstacle`, to be kept at least `eps` apart (m).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PairSpec {
    /// Index into [`CollisionScene::bodies`].
    pub body: usize,
    /// Index of the convex part within the body.
    pub body_part: usize,
    /// Index into [`CollisionScene::obstacles`].
    pub obstacle: usize,
    /// Index of the convex part within the obstacle.
    pub obstacle_part: usize,
    /// Minimal distance (m).
    pub eps: f64,
    /// `body[part] – obstacle[part]`, for reports.
    pub name: String,
}

/// Robot bodies (attached to the robot's frames) and obstacles (moving in time), with the pairs
/// the problem keeps apart. Built validated ([`CollisionScene::new`],
/// [`CollisionScene::all_pairs`]): every pair names an existing body, obstacle and parts and has
/// a distance `ε ≥ 0`.
#[derive(Debug, Clone)]
pub struct CollisionScene {
    bodies: Vec<RobotBody>,
    obstacles: Vec<Obstacle>,
    pairs: Vec<PairSpec>,
}

impl CollisionScene {
    /// The scene of `bodies`, `obstacles` and `pairs` (which may be empty: a robot without
    /// obstacles), checked.
    ///
    /// # Errors
    /// [`CollisionError::InvalidSetting`] naming the pair and field: an index out of range or
    /// an `ε` that is not a finite distance ≥ 0.
    pub fn new(
        bodies: Vec<RobotBody>,
        obstacles: Vec<Obstacle>,
        pairs: Vec<PairSpec>,
    ) -> Result<Self, CollisionError> {
        let scene = Self {
            bodies,
            obstacles,
            pairs,
        };
        for (k, p) in scene.pairs.iter().enumerate() {
            scene.check_pair(k, p)?;
        }
        Ok(scene)
    }

    /// Every part of every body against every part of every obstacle, all at distance `eps`.
    ///
    /// # Errors
    /// As [`CollisionScene::new`] (an invalid `eps`).
    pub fn all_pairs(
        bodies: Vec<RobotBody>,
        obstacles: Vec<Obstacle>,
        eps: f64,
    ) -> Result<Self, CollisionError> {
        let mut pairs = Vec::new();
        for (i, body) in bodies.iter().enumerate() {
            for (ip, _) in body.parts().iter().enumerate() {
                for (j, obstacle) in obstacles.iter().enumerate() {
                    for (jp, _) in obstacle.parts().iter().enumerate() {
                        pairs.push(PairSpec {
                            body: i,
                            body_part: ip,
                            obstacle: j,
                            obstacle_part: jp,
                            eps,
                            name: format!("{}[{ip}] – {}[{jp}]", body.name(), obstacle.name()),
                        });
                    }
                }
            }
        }
        Self::new(bodies, obstacles, pairs)
    }

    /// The robot's collision bodies.
    pub fn bodies(&self) -> &[RobotBody] {
        &self.bodies
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// The pairs of convex parts.
    pub fn pairs(&self) -> &[PairSpec] {
        &self.pairs
    }

    fn check_pair(&self, k: usize, p: &PairSpec) -> Result<(), CollisionError> {
        let invalid = |f: &str, reason: String| CollisionError::InvalidSetting {
            field: format!("scene.pairs[{k}].{f}"),
            reason,
        };
        let body = self.bodies.get(p.body).ok_or_else(|| {
            invalid(
                "body",
                format!(
                    "{} is not a body index ({} bodies)",
                    p.body,
                    self.bodies.len()
                ),
            )
        })?;
        if p.body_part >= body.parts().len() {
            return Err(invalid(
                "body_part",
                format!("body '{}' has {} parts", body.name(), body.parts().len()),
            ));
        }
        let obstacle = self.obstacles.get(p.obstacle).ok_or_else(|| {
            invalid(
                "obstacle",
                format!(
                    "{} is not an obstacle index ({} obstacles)",
                    p.obstacle,
                    self.obstacles.len()
                ),
            )
        })?;
        if p.obstacle_part >= obstacle.parts().len() {
            return Err(invalid(
                "obstacle_part",
                format!(
                    "obstacle '{}' has {} parts",
                    obstacle.name(),
                    obstacle.parts().len()
                ),
            ));
        }
        if !(p.eps.is_finite() && p.eps >= 0.0) {
            return Err(invalid(
                "eps",
                format!("{} must be a distance >= 0 m", p.eps),
            ));
        }
        Ok(())
    }

    /// Checks what the scene alone cannot: that it has a pair to keep apart and that every
    /// body's frame exists in `model` (the robot it is solved for).
    ///
    /// # Errors
    /// [`CollisionError::InvalidSetting`] naming the field.
    pub fn check_for(&self, model: &RobotModel) -> Result<(), CollisionError> {
        if self.pairs.is_empty() {
            return Err(CollisionError::InvalidSetting {
                field: "scene.pairs".to_string(),
                reason: "no pair to keep apart; add bodies and obstacles".to_string(),
            });
        }
        for (i, body) in self.bodies.iter().enumerate() {
            if body.frame().frame.0 >= model.frames().len() {
                return Err(CollisionError::InvalidSetting {
                    field: format!("bodies[{i}].frame"),
                    reason: format!(
                        "frame {} does not exist in robot '{}'",
                        body.frame().frame.0,
                        model.name()
                    ),
                });
            }
        }
        Ok(())
    }

    /// The same bodies and obstacles with only the pairs `keep` (indices into
    /// [`CollisionScene::pairs`], in that order).
    pub fn with_pairs(&self, keep: &[usize]) -> CollisionScene {
        CollisionScene {
            bodies: self.bodies.clone(),
            obstacles: self.obstacles.clone(),
            pairs: keep.iter().map(|&i| self.pairs[i].clone()).collect(),
        }
    }

    /// The same scene on a clock that starts `dt` seconds later: every obstacle at time `t`
    /// is where it was at `t + dt` ([`crate::geometry::Motion::shifted`]).
    pub fn shifted(&self, dt: f64) -> CollisionScene {
        CollisionScene {
            bodies: self.bodies.clone(),
            obstacles: self
                .obstacles
                .iter()
                .map(|o| o.with_motion(o.motion().shifted(dt)))
                .collect(),
            pairs: self.pairs.clone(),
        }
    }

    /// The same scene with obstacle `obstacle` following `motion` and every pair of it kept
    /// `margin` (m) further apart: `ε + margin`, the obstacle grown by a ball of radius
    /// `margin` (e.g. the uncertainty of an estimated motion, [`crate::replan::Estimate`]).
    ///
    /// # Errors
    /// [`CollisionError::InvalidSetting`] for an obstacle index out of range or a margin that
    /// is not a finite distance ≥ 0.
    pub fn with_obstacle_estimate(
        &self,
        obstacle: usize,
        motion: Motion,
        margin: f64,
    ) -> Result<CollisionScene, CollisionError> {
        let invalid = |field: &str, reason: String| CollisionError::InvalidSetting {
            field: field.to_string(),
            reason,
        };
        let Some(old) = self.obstacles.get(obstacle) else {
            return Err(invalid(
                "obstacle",
                format!(
                    "{obstacle} is not an obstacle index ({} obstacles)",
                    self.obstacles.len()
                ),
            ));
        };
        if !(margin.is_finite() && margin >= 0.0) {
            return Err(invalid(
                "margin",
                format!("{margin} must be a finite distance >= 0 m"),
            ));
        }
        let mut scene = self.clone();
        scene.obstacles[obstacle] = old.with_motion(motion);
        for p in scene.pairs.iter_mut().filter(|p| p.obstacle == obstacle) {
            p.eps += margin;
        }
        Ok(scene)
    }

    /// The robot part of pair `p`.
    pub fn robot_part(&self, p: &PairSpec) -> &ConvexPolyhedron {
        &self.bodies[p.body].parts()[p.body_part]
    }

    /// The obstacle part of pair `p`.
    pub fn obstacle_part(&self, p: &PairSpec) -> &ConvexPolyhedron {
        &self.obstacles[p.obstacle].parts()[p.obstacle_part]
    }

    /// World pose of every body at configuration `q` (one per body).
    pub fn body_poses(
        &self,
        model: &RobotModel,
        data: &mut RobotData<f64>,
        q: &[f64],
    ) -> Result<Vec<Pose<f64>>, CollisionError> {
        self.bodies
            .iter()
            .map(|b| Ok(attached_frame_pose(model, data, q, b.frame())?))
            .collect()
    }
}
