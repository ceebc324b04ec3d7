//! Obstacles: given shapes with their motions, or the bodies of another robot along its solved
//! motion; which robots avoid each; and the order the robots are solved in.

use std::collections::HashSet;

use nalgebra::Vector3;

use super::{finite, list, Resolver, R};
use crate::geometry::{GeometryError, Motion, Obstacle};
use crate::scenario::file::{MotionEntry, ObstacleEntry};
use crate::scenario::{MeshOwner, ScenarioError, ScenarioRobot};
use crate::spatial::Pose;

/// An obstacle entry after validation.
#[derive(Debug, Clone)]
pub(crate) struct ObstacleSpec {
    pub name: String,
    pub source: ObstacleSource,
    /// Per robot: whether that robot avoids it.
    pub applies_to: Vec<bool>,
}

#[derive(Debug, Clone)]
pub(crate) enum ObstacleSource {
    /// A shape with a motion.
    Given(Obstacle),
    /// Bodies of another robot along its solved motion.
    Robot { robot: usize, bodies: Vec<usize> },
}

/// The index of the robot named `name`.
fn robot_index(robots: &[ScenarioRobot], name: &str) -> Option<usize> {
    robots.iter().position(|r| r.name == name)
}

/// The robot names, for messages.
fn robot_names(robots: &[ScenarioRobot]) -> String {
    list(robots.iter().map(|r| r.name.as_str()))
}

impl Resolver<'_> {
    fn motion(&self, field: &str, m: &Option<MotionEntry>) -> R<Motion> {
        let Some(m) = m else {
            return Ok(Motion::Static(Pose::identity()));
        };
        let geometry =
            |sub: &str, e: GeometryError| self.invalid(&format!("{field}.{sub}"), e.to_string());
        match m {
            MotionEntry::Static(p) => Ok(Motion::Static(self.pose(&format!("{field}.static"), p)?)),
            MotionEntry::ConstantVelocity {
                start,
                linear,
                angular,
            } => {
                let start = self.pose(&format!("{field}.constant_velocity.start"), start)?;
                for (key, v) in [("linear", linear), ("angular", angular)] {
                    if let Some(x) = finite(v) {
                        return Err(self.invalid(
                            &format!("{field}.constant_velocity.{key}"),
                            format!("{x} is not a finite number"),
                        ));
                    }
                }
                Motion::constant_velocity(start, Vector3::from(*linear), Vector3::from(*angular))
                    .map_err(|e| geometry("constant_velocity", e))
            }
            MotionEntry::Waypoints { times, poses } => {
                let poses = poses
                    .iter()
                    .enumerate()
                    .map(|(k, p)| self.pose(&format!("{field}.waypoints.poses[{k}]"), p))
                    .collect::<R<Vec<_>>>()?;
                Motion::waypoints(times.clone(), poses).map_err(|e| {
                    let sub = match &e {
                        GeometryError::TimesNotIncreasing { index, .. } => {
                            format!("waypoints.times[{index}]")
                        }
                        GeometryError::LengthMismatch { .. } => "waypoints.poses".to_string(),
                        _ => "waypoints.times".to_string(),
                    };
                    geometry(&sub, e)
                })
            }
        }
    }

    pub(super) fn obstacles(
        &self,
        entries: &[ObstacleEntry],
        robots: &[ScenarioRobot],
    ) -> R<Vec<ObstacleSpec>> {
        let mut names = HashSet::new();
        let mut out = Vec::with_capacity(entries.len());
        for (j, o) in entries.iter().enumerate() {
            self.entry_name(
                &format!("obstacles[{j}].name"),
                "obstacle",
                &o.name,
                &mut names,
                "",
            )?;
            let (source, own) = match &o.robot {
                Some(name) => {
                    let (r, bodies) = self.robot_obstacle(j, o, name, robots)?;
                    (ObstacleSource::Robot { robot: r, bodies }, Some(r))
                }
                None => (ObstacleSource::Given(self.given_obstacle(j, o)?), None),
            };
            let applies_to = self.applies_to(j, o, own, robots)?;
            let concerned = applies_to
                .iter()
                .zip(robots)
                .any(|(&applies, r)| applies && !r.bodies.is_empty());
            if !concerned {
                // Nothing would avoid it: say so instead of ignoring the entry.
                return Err(self.concerns_no_robot(j, o, own, robots));
            }
            out.push(ObstacleSpec {
                name: o.name.clone(),
                source,
                applies_to,
            });
        }
        Ok(out)
    }

    /// Obstacle `j` that is robot `name`'s motion: the robot and the selected bodies.
    fn robot_obstacle(
        &self,
        j: usize,
        o: &ObstacleEntry,
        name: &str,
        robots: &[ScenarioRobot],
    ) -> R<(usize, Vec<usize>)> {
        let at = |f: &str| format!("obstacles[{j}].{f}");
        if o.shape.is_some() {
            return Err(self.invalid(
                &at("shape"),
                "an obstacle with `robot` takes its shapes from that robot's bodies; \
                 remove `shape`",
            ));
        }
        if o.motion.is_some() {
            return Err(self.invalid(
                &at("motion"),
                "an obstacle with `robot` moves with that robot's solved trajectory; \
                 remove `motion`",
            ));
        }
        let r = robot_index(robots, name).ok_or_else(|| {
            self.invalid(
                &at("robot"),
                format!(
                    "no robot named `{name}`; the robots are {}",
                    robot_names(robots)
                ),
            )
        })?;
        let all = &robots[r].bodies;
        if all.is_empty() {
            return Err(self.invalid(
                &at("robot"),
                format!("robot `{name}` has no bodies to avoid; add [[robots.bodies]] to it"),
            ));
        }
        let Some(selected) = &o.bodies else {
            return Ok((r, (0..all.len()).collect()));
        };
        if selected.is_empty() {
            return Err(self.invalid(&at("bodies"), "names no body"));
        }
        let bodies = selected
            .iter()
            .enumerate()
            .map(|(k, b)| {
                all.iter().position(|x| x.name() == b).ok_or_else(|| {
                    self.invalid(
                        &at(&format!("bodies[{k}]")),
                        format!(
                            "robot `{name}` has no body `{b}`; its bodies are {}",
                            list(all.iter().map(|x| x.name()))
                        ),
                    )
                })
            })
            .collect::<R<Vec<_>>>()?;
        Ok((r, bodies))
    }

    /// Obstacle `j` given by its shape and motion.
    fn given_obstacle(&self, j: usize, o: &ObstacleEntry) -> R<Obstacle> {
        let at = |f: &str| format!("obstacles[{j}].{f}");
        if o.bodies.is_some() {
            return Err(self.invalid(
                &at("bodies"),
                "`bodies` selects bodies of a `robot` obstacle; this obstacle has none",
            ));
        }
        let shape = o.shape.as_ref().ok_or_else(|| {
            self.invalid(
                &format!("obstacles[{j}]"),
                format!(
                    "obstacle `{}` has neither `shape` nor `robot`; give one",
                    o.name
                ),
            )
        })?;
        let owner = MeshOwner::Obstacle {
            name: o.name.clone(),
        };
        let part = self.shape(&at("shape"), shape, &owner)?;
        let motion = self.motion(&at("motion"), &o.motion)?;
        Obstacle::new(&o.name, vec![part], motion)
            .map_err(|e| self.invalid(&format!("obstacles[{j}]"), e.to_string()))
    }

    /// Per robot: whether it avoids obstacle `j` (the motion of robot `own`, if any).
    fn applies_to(
        &self,
        j: usize,
        o: &ObstacleEntry,
        own: Option<usize>,
        robots: &[ScenarioRobot],
    ) -> R<Vec<bool>> {
        let Some(names) = &o.applies_to else {
            return Ok((0..robots.len()).map(|r| Some(r) != own).collect());
        };
        let mut flags = vec![false; robots.len()];
        for (k, n) in names.iter().enumerate() {
            let field = format!("obstacles[{j}].applies_to[{k}]");
            let r = robot_index(robots, n).ok_or_else(|| {
                self.invalid(
                    &field,
                    format!(
                        "no robot named `{n}`; the robots are {}",
                        robot_names(robots)
                    ),
                )
            })?;
            if Some(r) == own {
                return Err(self.invalid(
                    &field,
                    format!(
                        "robot `{n}` cannot avoid its own motion (self-collision is \
                         not supported yet); name another robot"
                    ),
                ));
            }
            if robots[r].bodies.is_empty() {
                return Err(self.invalid(
                    &field,
                    format!(
                        "robot `{n}` has no bodies, so it cannot avoid obstacle `{}`",
                        o.name
                    ),
                ));
            }
            flags[r] = true;
        }
        Ok(flags)
    }

    /// The error of obstacle `j` that no robot with bodies avoids.
    fn concerns_no_robot(
        &self,
        j: usize,
        o: &ObstacleEntry,
        own: Option<usize>,
        robots: &[ScenarioRobot],
    ) -> ScenarioError {
        match own {
            Some(r) => self.invalid(
                &format!("obstacles[{j}].robot"),
                format!(
                    "obstacle `{}` is robot `{}`'s own motion and no other robot with \
                     bodies avoids it: a robot cannot be its own obstacle \
                     (self-collision is not supported yet); remove the obstacle or add \
                     the robot that must avoid `{}`",
                    o.name, robots[r].name, robots[r].name
                ),
            ),
            None => self.invalid(
                &format!("obstacles[{j}]"),
                format!(
                    "obstacle `{}` concerns no robot: no robot has collision bodies to \
                     keep away from it; add [[robots.bodies]] or remove the obstacle",
                    o.name
                ),
            ),
        }
    }

    /// Priority order: a robot whose motion is an obstacle of another is solved before it.
    pub(super) fn order(
        &self,
        obstacles: &[ObstacleSpec],
        robots: &[ScenarioRobot],
    ) -> R<Vec<usize>> {
        let n = robots.len();
        // before[a][b]: a must be solved before b.
        let mut before = vec![vec![false; n]; n];
        for o in obstacles {
            if let ObstacleSource::Robot { robot, .. } = o.source {
                for (b, &applies) in o.applies_to.iter().enumerate() {
                    if applies && !robots[b].bodies.is_empty() {
                        before[robot][b] = true;
                    }
                }
            }
        }
        let mut done = vec![false; n];
        let mut order = Vec::with_capacity(n);
        while order.len() < n {
            let next = (0..n).find(|&b| !done[b] && (0..n).all(|a| done[a] || !before[a][b]));
            let Some(b) = next else {
                return Err(self.priority_cycle(obstacles, robots, &before, &done));
            };
            done[b] = true;
            order.push(b);
        }
        Ok(order)
    }

    /// The error of priorities that form a cycle: it names the first robot obstacle on it.
    fn priority_cycle(
        &self,
        obstacles: &[ObstacleSpec],
        robots: &[ScenarioRobot],
        before: &[Vec<bool>],
        done: &[bool],
    ) -> ScenarioError {
        let (j, a, b) = obstacles
            .iter()
            .enumerate()
            .find_map(|(j, o)| match o.source {
                ObstacleSource::Robot { robot, .. } if !done[robot] => o
                    .applies_to
                    .iter()
                    .enumerate()
                    .find(|&(b, &f)| f && !done[b] && before[robot][b])
                    .map(|(b, _)| (j, robot, b)),
                _ => None,
            })
            .unwrap_or((0, 0, 0));
        self.invalid(
            &format!("obstacles[{j}].robot"),
            format!(
                "robot `{}` would avoid the solved motion of `{}`, which itself waits \
                 (directly or through other robots) for `{}`: the priorities form a \
                 cycle; restrict `applies_to` so that one robot is solved first",
                robots[b].name, robots[a].name, robots[b].name
            ),
        )
    }
}
