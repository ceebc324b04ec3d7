//! Paths: joint lines and splines (checked inside the position limits) and Cartesian lines and
//! polylines (followed by inverse kinematics).

use nalgebra::DVector;

use super::{finite, list, Resolver, R};
use crate::algorithm::AttachedFrame;
use crate::path::{
    CartesianPath, CartesianSettings, EndCondition, GeometricPath, JointLine, JointSpline,
    OrientationMode, Parametrisation, PathError,
};
use crate::robot::RobotModel;
use crate::scenario::file::{
    EndConditionEntry, OrientationEntry, ParametrisationEntry, PathEntry, PoseEntry,
};
use crate::scenario::ScenarioPath;
use crate::spatial::Pose;

/// Joint paths are checked inside the position limits at this many steps of `s`.
const LIMIT_CHECK_STEPS: usize = 200;

/// A Cartesian path entry: the key of its kind and its fields, poses already checked.
struct CartesianEntry<'e> {
    key: &'e str,
    frame: &'e str,
    offset: &'e PoseEntry,
    poses: Vec<Pose<f64>>,
    seed: &'e [f64],
    orientation: OrientationEntry,
}

impl Resolver<'_> {
    /// A joint vector at `field`: one finite value per joint of the chain.
    fn joint_vector(&self, field: &str, v: &[f64], model: &RobotModel) -> R<Vec<f64>> {
        if v.len() != model.dof() {
            return Err(self.invalid(
                field,
                format!(
                    "has {} values, expected {} (one per joint of the chain: {})",
                    v.len(),
                    model.dof(),
                    list(model.joint_names())
                ),
            ));
        }
        if let Some(x) = finite(v) {
            return Err(self.invalid(field, format!("{x} is not a finite number")));
        }
        Ok(v.to_vec())
    }

    pub(super) fn path(&self, i: usize, p: &PathEntry, model: &RobotModel) -> R<ScenarioPath> {
        let at = |f: &str| format!("robots[{i}].path.{f}");
        let path = match p {
            PathEntry::JointLine { start, end } => {
                let a = self.joint_vector(&at("joint_line.start"), start, model)?;
                let b = self.joint_vector(&at("joint_line.end"), end, model)?;
                ScenarioPath::JointLine(
                    JointLine::new(&a, &b)
                        .map_err(|e| self.invalid(&at("joint_line.end"), e.to_string()))?,
                )
            }
            PathEntry::JointSpline {
                waypoints,
                parametrisation,
                end_condition,
            } => self.joint_spline(i, waypoints, *parametrisation, *end_condition, model)?,
            PathEntry::CartesianLine {
                frame,
                offset,
                start,
                end,
                seed,
                orientation,
            } => {
                let key = "cartesian_line";
                let poses = vec![
                    self.pose(&at(&format!("{key}.start")), start)?,
                    self.pose(&at(&format!("{key}.end")), end)?,
                ];
                let entry = CartesianEntry {
                    key,
                    frame,
                    offset,
                    poses,
                    seed,
                    orientation: *orientation,
                };
                self.cartesian(i, &entry, model)?
            }
            PathEntry::CartesianPolyline {
                frame,
                offset,
                poses,
                seed,
                orientation,
            } => {
                let entry = CartesianEntry {
                    key: "cartesian_polyline",
                    frame,
                    offset,
                    poses: self.polyline_poses(i, poses)?,
                    seed,
                    orientation: *orientation,
                };
                self.cartesian(i, &entry, model)?
            }
        };
        // Joint paths must stay inside the position limits (Cartesian paths are checked by IK).
        if !matches!(path, ScenarioPath::Cartesian(_)) {
            self.inside_position_limits(i, &path, model)?;
        }
        Ok(path)
    }

    fn joint_spline(
        &self,
        i: usize,
        waypoints: &[Vec<f64>],
        parametrisation: ParametrisationEntry,
        end_condition: EndConditionEntry,
        model: &RobotModel,
    ) -> R<ScenarioPath> {
        let field = format!("robots[{i}].path.joint_spline.waypoints");
        if waypoints.len() < 2 {
            return Err(self.invalid(
                &field,
                format!("{} waypoints given, at least 2 are needed", waypoints.len()),
            ));
        }
        let w = waypoints
            .iter()
            .enumerate()
            .map(|(k, w)| {
                self.joint_vector(&format!("{field}[{k}]"), w, model)
                    .map(DVector::from_vec)
            })
            .collect::<R<Vec<_>>>()?;
        let param = match parametrisation {
            ParametrisationEntry::ChordLength => Parametrisation::ChordLength,
            ParametrisationEntry::Uniform => Parametrisation::Uniform,
        };
        let end = match end_condition {
            EndConditionEntry::NotAKnot => EndCondition::NotAKnot,
            EndConditionEntry::Natural => EndCondition::Natural,
        };
        let spline = JointSpline::through(&w, param, end).map_err(|e| {
            let f = match e {
                PathError::DuplicateWaypoint { index, .. } => format!("{field}[{index}]"),
                _ => field.clone(),
            };
            self.invalid(&f, e.to_string())
        })?;
        Ok(ScenarioPath::JointSpline(spline))
    }

    /// The poses of a `cartesian_polyline`: at least 2, each finite.
    fn polyline_poses(&self, i: usize, poses: &[PoseEntry]) -> R<Vec<Pose<f64>>> {
        let at = |f: &str| format!("robots[{i}].path.cartesian_polyline.{f}");
        if poses.len() < 2 {
            return Err(self.invalid(
                &at("poses"),
                format!("{} poses given, at least 2 are needed", poses.len()),
            ));
        }
        poses
            .iter()
            .enumerate()
            .map(|(k, p)| self.pose(&at(&format!("poses[{k}]")), p))
            .collect()
    }

    /// Robot `i`'s joint path `path` stays inside the joint position limits (1e-12 slack).
    fn inside_position_limits(&self, i: usize, path: &ScenarioPath, model: &RobotModel) -> R<()> {
        for k in 0..=LIMIT_CHECK_STEPS {
            let s = k as f64 / LIMIT_CHECK_STEPS as f64;
            let q = GeometricPath::<f64>::evaluate(path, s)
                .map_err(|e| self.invalid(&format!("robots[{i}].path"), e.to_string()))?
                .q;
            for (j, joint) in model.joints().iter().enumerate() {
                let l = joint.limits();
                if q[j] < l.lower - 1e-12 || q[j] > l.upper + 1e-12 {
                    return Err(self.invalid(
                        &format!("robots[{i}].path"),
                        format!(
                            "joint `{}` leaves its position limits [{}, {}] at s = {s:.3} \
                             (q = {:.4}); change the path or override limits.position",
                            joint.name(),
                            l.lower,
                            l.upper,
                            q[j]
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    fn cartesian(&self, i: usize, c: &CartesianEntry<'_>, model: &RobotModel) -> R<ScenarioPath> {
        let key = c.key;
        let at = |f: &str| format!("robots[{i}].path.{key}.{f}");
        let frame = c.frame;
        let id = model.frame_id(frame).ok_or_else(|| {
            self.invalid(
                &at("frame"),
                format!(
                    "no frame `{frame}` in the model; frames are {}",
                    list(model.frames().iter().map(|f| f.name()))
                ),
            )
        })?;
        let offset = self.pose(&at("offset"), c.offset)?;
        let seed = self.joint_vector(&at("seed"), c.seed, model)?;
        let mode = match c.orientation {
            OrientationEntry::Fixed => OrientationMode::Fixed,
            OrientationEntry::Interpolated => OrientationMode::Interpolated,
        };
        CartesianPath::polyline(
            model,
            &AttachedFrame::with_offset(id, offset),
            &c.poses,
            mode,
            &seed,
            &CartesianSettings::default(),
        )
        .map(ScenarioPath::Cartesian)
        .map_err(|e| {
            let field = match e {
                PathError::Dimension { .. } | PathError::NonFinite { .. } => at("seed"),
                _ => format!("robots[{i}].path.{key}"),
            };
            self.invalid(
                &field,
                format!("the Cartesian path cannot be followed: {e}"),
            )
        })
    }
}
