//! The collision scene: robot bodies, obstacles and the pairs of convex parts to keep apart.

use crate::algorithm::{attached_frame_pose, RobotData};
use crate::geometry::{ConvexPolyhedron, Obstacle, RobotBody};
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
/// the problem keeps apart.
#[derive(Debug, Clone)]
pub struct CollisionScene {
    /// The robot's collision bodies.
    pub bodies: Vec<RobotBody>,
    /// The obstacles.
    pub obstacles: Vec<Obstacle>,
    /// The pairs of convex parts (see [`CollisionScene::all_pairs`]).
    pub pairs: Vec<PairSpec>,
}

impl CollisionScene {
    /// Every part of every body against every part of every obstacle, all at distance `eps`.
    pub fn all_pairs(bodies: Vec<RobotBody>, obstacles: Vec<Obstacle>, eps: f64) -> Self {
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
        Self {
            bodies,
            obstacles,
            pairs,
        }
    }

    /// Checks indices and distances; messages name the pair.
    pub fn validate(&self, model: &RobotModel) -> Result<(), CollisionError> {
        if self.pairs.is_empty() {
            return Err(CollisionError::InvalidSetting {
                field: "scene.pairs".to_string(),
                reason: "no pair to keep apart; add bodies and obstacles".to_string(),
            });
        }
        for (k, p) in self.pairs.iter().enumerate() {
            let field = |f: &str| format!("scene.pairs[{k}].{f}");
            let body = self
                .bodies
                .get(p.body)
                .ok_or_else(|| CollisionError::InvalidSetting {
                    field: field("body"),
                    reason: format!(
                        "{} is not a body index ({} bodies)",
                        p.body,
                        self.bodies.len()
                    ),
                })?;
            if p.body_part >= body.parts().len() {
                return Err(CollisionError::InvalidSetting {
                    field: field("body_part"),
                    reason: format!("body '{}' has {} parts", body.name(), body.parts().len()),
                });
            }
            if body.frame().frame.0 >= model.frames().len() {
                return Err(CollisionError::InvalidSetting {
                    field: format!("bodies[{}].frame", p.body),
                    reason: format!(
                        "frame {} does not exist in robot '{}'",
                        body.frame().frame.0,
                        model.name()
                    ),
                });
            }
            let obstacle =
                self.obstacles
                    .get(p.obstacle)
                    .ok_or_else(|| CollisionError::InvalidSetting {
                        field: field("obstacle"),
                        reason: format!(
                            "{} is not an obstacle index ({} obstacles)",
                            p.obstacle,
                            self.obstacles.len()
                        ),
                    })?;
            if p.obstacle_part >= obstacle.parts().len() {
                return Err(CollisionError::InvalidSetting {
                    field: field("obstacle_part"),
                    reason: format!(
                        "obstacle '{}' has {} parts",
                        obstacle.name(),
                        obstacle.parts().len()
                    ),
                });
            }
            if !(p.eps.is_finite() && p.eps >= 0.0) {
                return Err(CollisionError::InvalidSetting {
                    field: field("eps"),
                    reason: format!("{} must be a distance >= 0 m", p.eps),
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
            .map(|b| {
                attached_frame_pose(model, data, q, b.frame())
                    .map_err(|e| CollisionError::Evaluation(e.to_string()))
            })
            .collect()
    }
}
