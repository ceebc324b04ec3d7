//! From the typed document to a validated [`Scenario`]: every check that can be made before
//! solving, each error at its field.
//!
//! Size: over 1300 lines, one resolver method per table of the format. Splitting it by table
//! (robots, bodies and shapes, obstacles, problem and solver) is part of issue 12's redesign
//! (settings checked once, in one place) and is left for it.

use std::collections::HashSet;
use std::path::Path;
use std::sync::Arc;

use nalgebra::Vector3;

use super::error::{ScenarioError, Source};
use super::file::{
    self, BodyEntry, Builtin, MotionEntry, ObstacleEntry, PathEntry, PoseEntry, RobotEntry,
    ScenarioFile, ShapeEntry,
};
use super::{OutputSettings, Scenario, ScenarioPath, ScenarioRobot};
use crate::algorithm::AttachedFrame;
use crate::collision::{CollisionBackend, CollisionSettings};
use crate::geometry::{
    ConvexPolyhedron, GeometryError, Motion, Obstacle, PrimitiveResolution, RobotBody,
};
use crate::path::{
    CartesianPath, CartesianSettings, EndCondition, GeometricPath, JointLine, JointSpline,
    OrientationMode, Parametrisation, PathError,
};
use crate::robot::{builtin, LimitOverride, ModelError, RobotModel, UrdfOptions};
use crate::spatial::Pose;
use crate::topp::{FreeSpaceBackend, FreeSpaceSettings, GridSpec, Limits};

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

/// A per-pair minimal distance.
#[derive(Debug, Clone)]
pub(crate) struct PairOverride {
    pub robot: usize,
    pub body: usize,
    pub obstacle: usize,
    pub eps: f64,
}

type R<T> = Result<T, ScenarioError>;

/// Largest number of lateral faces of a tube or cylinder. The hull of a k-face prism costs
/// about k² (parry's convex hull of 2k cocircular points: 0.75 s at k = 1000, 45 ms at 256),
/// and 256 faces already approximate the cylinder to 7.5e-5 of its radius.
const MAX_FACES: usize = 256;

pub(crate) fn resolve(text: &str, base_dir: &Path, file: &str, default_name: &str) -> R<Scenario> {
    let src = Source::new(text, file);
    // 1. Syntax, and the version before anything that a later version may have changed.
    if let Err(e) = toml::de::DeTable::parse(text) {
        return Err(src.parse_error(&e));
    }
    let version = src.doc.as_ref().and_then(|d| {
        d.get_ref()
            .get("version")
            .map(|v| v.get_ref().as_integer().map(|i| i.as_str().to_string()))
    });
    if let Some(Some(v)) = version {
        if v.parse::<i64>().ok() != Some(file::VERSION) {
            return Err(src.invalid(
                "version",
                format!(
                    "version {v} is not supported: this toppath reads scenario files of version {}",
                    file::VERSION
                ),
            ));
        }
    }
    // 2. Types, unknown and missing fields.
    let doc: ScenarioFile = toml::from_str(text).map_err(|e| src.parse_error(&e))?;
    // 3. Values.
    Resolver {
        src: &src,
        base_dir,
    }
    .scenario(doc, default_name)
}

struct Resolver<'a> {
    src: &'a Source<'a>,
    base_dir: &'a Path,
}

fn finite(values: &[f64]) -> Option<f64> {
    values.iter().copied().find(|v| !v.is_finite())
}

fn pose_of(p: &PoseEntry) -> Pose<f64> {
    if p.rpy == [0.0; 3] {
        Pose::from_translation(Vector3::from(p.xyz))
    } else {
        Pose::from_xyz_rpy(p.xyz, p.rpy)
    }
}

/// Longest robot or scenario name (bytes; every allowed character is one byte): names become
/// file and folder names, which file systems limit to 255 bytes with the suffixes added.
pub(crate) const MAX_NAME_LEN: usize = 64;

/// Why `name` cannot name an output file (robot names: `ROBOT.csv`) or, with `dots`, an output
/// folder (the scenario name: `out/NAME`), if it cannot. Allowed: ASCII letters, digits, `_`,
/// `-` (and `.` with `dots`, but not `.` or `..` alone), 1 to [`MAX_NAME_LEN`] characters; so
/// no separator, no NUL, no absolute path and no parent folder can come from a file's content.
pub(crate) fn name_problem(name: &str, dots: bool) -> Option<String> {
    let shown: String = name
        .chars()
        .take(MAX_NAME_LEN)
        .flat_map(char::escape_debug)
        .collect();
    let shown = if name.chars().count() > MAX_NAME_LEN {
        format!("{shown}…")
    } else {
        shown
    };
    let allowed = if dots {
        "letters, digits, `_`, `-` and `.`"
    } else {
        "letters, digits, `_` and `-`"
    };
    if name.is_empty() {
        return Some(format!(
            "name is empty: give 1 to {MAX_NAME_LEN} characters"
        ));
    }
    if name.len() > MAX_NAME_LEN {
        return Some(format!(
            "name `{shown}` has {} bytes; at most {MAX_NAME_LEN} are allowed",
            name.len()
        ));
    }
    if let Some(c) = name
        .chars()
        .find(|&c| !(c.is_ascii_alphanumeric() || c == '_' || c == '-' || (dots && c == '.')))
    {
        return Some(format!(
            "name `{shown}` contains {}: use only {allowed}",
            match c {
                '/' | '\\' => format!("the path separator `{c}`"),
                '\0' => "a NUL character".to_string(),
                c => format!("`{}`", c.escape_debug()),
            }
        ));
    }
    if name == "." || name == ".." {
        return Some(format!(
            "name `{name}` would name the folder itself or its parent: use a name with \
             letters or digits"
        ));
    }
    None
}

fn list(names: impl IntoIterator<Item = impl AsRef<str>>) -> String {
    names
        .into_iter()
        .map(|n| format!("`{}`", n.as_ref()))
        .collect::<Vec<_>>()
        .join(", ")
}

impl Resolver<'_> {
    fn invalid(&self, field: &str, message: impl Into<String>) -> ScenarioError {
        self.src.invalid(field, message)
    }

    fn pose(&self, field: &str, p: &PoseEntry) -> R<Pose<f64>> {
        if let Some(v) = finite(&p.xyz).or(finite(&p.rpy)) {
            return Err(self.invalid(field, format!("{v} is not a finite number")));
        }
        Ok(pose_of(p))
    }

    fn positive(&self, field: &str, v: f64, what: &str) -> R<f64> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.invalid(field, format!("{what} {v} must be a finite number > 0")))
        }
    }

    fn non_negative(&self, field: &str, v: f64, what: &str) -> R<f64> {
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(self.invalid(field, format!("{what} {v} must be a finite number >= 0")))
        }
    }

    fn scenario(&self, doc: ScenarioFile, default_name: &str) -> R<Scenario> {
        if doc.robots.is_empty() {
            return Err(self.invalid(
                "robots",
                "the scenario has no robot; add a [[robots]] entry",
            ));
        }
        if let Some(name) = &doc.name {
            if let Some(problem) = name_problem(name, true) {
                return Err(self.invalid(
                    "name",
                    format!(
                        "scenario {problem} (the scenario name is the default output folder \
                         out/NAME, so it must be one plain folder name)"
                    ),
                ));
            }
        }
        let mut seen = HashSet::new();
        for (i, r) in doc.robots.iter().enumerate() {
            let field = format!("robots[{i}].name");
            if let Some(problem) = name_problem(&r.name, false) {
                return Err(self.invalid(
                    &field,
                    format!("robot {problem} (the robot name names its output files)"),
                ));
            }
            if !seen.insert(r.name.clone()) {
                return Err(self.invalid(&field, format!("robot name `{}` is used twice", r.name)));
            }
        }
        let robots = doc
            .robots
            .iter()
            .enumerate()
            .map(|(i, r)| self.robot(i, r))
            .collect::<R<Vec<_>>>()?;
        let obstacles = self.obstacles(&doc.obstacles, &robots)?;
        let order = self.order(&obstacles, &robots)?;
        let (eps, collision, free_space, pairs) =
            self.problem(&doc.problem, &doc.solver, &robots, &obstacles)?;
        let output = self.output(&doc.output)?;
        Ok(Scenario {
            name: doc.name.clone().unwrap_or_else(|| default_name.to_string()),
            file: self.src.file.to_string(),
            text: self.src.text.to_string(),
            robots,
            obstacles,
            pairs,
            order,
            eps,
            collision,
            free_space,
            output,
        })
    }

    // ---------------------------------------------------------------- robots

    fn model_error(&self, i: usize, e: ModelError, label: &str) -> ScenarioError {
        let at = |f: &str| format!("robots[{i}].{f}");
        let field = match &e {
            ModelError::Read { .. } => at("urdf"),
            ModelError::UnknownLink { role, .. } if role == "the base link" => at("base_link"),
            ModelError::UnknownLink { role, .. } if role == "the tip link" => at("tip_link"),
            ModelError::TipNotBelowBase { .. } | ModelError::NoMovingJoint { .. } => at("tip_link"),
            ModelError::UnknownJoint { role, .. } if role == "locked joints" => at("locked_joints"),
            ModelError::UnknownJoint { .. } => at("limits.position"),
            ModelError::NonFinite { element, .. } if element == "the options" => at("base_pose"),
            ModelError::NonFinite { element, .. } if element.starts_with("locked joint") => {
                at("locked_joints")
            }
            _ => at("urdf"),
        };
        let field = if field.ends_with(".urdf") && self.src.span_of(&field) == (0..0) {
            at("builtin")
        } else {
            field
        };
        self.invalid(&field, e.to_string().replacen("<string>", label, 1))
    }

    fn robot(&self, i: usize, r: &RobotEntry) -> R<ScenarioRobot> {
        let at = |f: &str| format!("robots[{i}].{f}");
        let (text, label, default_chain) = match (&r.builtin, &r.urdf) {
            (Some(_), Some(_)) | (None, None) => {
                return Err(self.invalid(
                    &format!("robots[{i}]"),
                    format!(
                        "robot `{}`: give exactly one of `builtin` (\"panda\" or \"ur5\") and \
                         `urdf` (a file relative to the scenario)",
                        r.name
                    ),
                ))
            }
            (Some(Builtin::Panda), None) => (
                builtin::PANDA_URDF.to_string(),
                "builtin panda".to_string(),
                Some(("panda_link0", "panda_link7")),
            ),
            (Some(Builtin::Ur5), None) => (
                builtin::UR5_URDF.to_string(),
                "builtin ur5".to_string(),
                Some(("base_link", "tool0")),
            ),
            (None, Some(file)) => {
                let path = self.base_dir.join(file);
                let text = std::fs::read_to_string(&path).map_err(|e| {
                    self.invalid(
                        &at("urdf"),
                        format!("cannot read the URDF file {}: {e}", path.display()),
                    )
                })?;
                (text, path.display().to_string(), None)
            }
        };
        let base = match (&r.base_link, default_chain) {
            (Some(b), _) => b.clone(),
            (None, Some((b, _))) => b.to_string(),
            (None, None) => {
                return Err(self.invalid(
                    &format!("robots[{i}]"),
                    "missing `base_link`: a robot from a URDF file needs its base link",
                ))
            }
        };
        let tip = match (&r.tip_link, default_chain) {
            (Some(t), _) => t.clone(),
            (None, Some((_, t))) => t.to_string(),
            (None, None) => {
                return Err(self.invalid(
                    &format!("robots[{i}]"),
                    "missing `tip_link`: a robot from a URDF file needs its tip link",
                ))
            }
        };
        let base_pose = self.pose(&at("base_pose"), &r.base_pose)?;
        let mut options = UrdfOptions::new(base, tip).base_pose(base_pose);
        if let Some(g) = r.gravity {
            if let Some(v) = finite(&g) {
                return Err(self.invalid(&at("gravity"), format!("{v} is not a finite number")));
            }
            options = options.gravity(Vector3::from(g));
        }
        for (joint, value) in &r.locked_joints {
            if !value.is_finite() {
                return Err(self.invalid(
                    &at(&format!("locked_joints.{joint}")),
                    format!("{value} is not a finite number"),
                ));
            }
            options = options.lock(joint.clone(), *value);
        }
        for (joint, [lower, upper]) in &r.limits.position {
            let field = at(&format!("limits.position.{joint}"));
            if !(lower.is_finite() && upper.is_finite() && lower < upper) {
                return Err(self.invalid(
                    &field,
                    format!("[{lower}, {upper}] must be finite with lower < upper"),
                ));
            }
            options = options.limit_override(
                joint.clone(),
                LimitOverride {
                    lower: Some(*lower),
                    upper: Some(*upper),
                    ..LimitOverride::default()
                },
            );
        }
        let model = RobotModel::from_urdf_str(&text, &options)
            .map_err(|e| self.model_error(i, e, &label))?;
        let limits = self.limits(i, r, &model)?;
        let path = self.path(i, &r.path, &model)?;
        let bodies = self.bodies(i, &r.bodies, &model, &text)?;
        Ok(ScenarioRobot {
            name: r.name.clone(),
            model: Arc::new(model),
            path: Arc::new(path),
            limits,
            bodies,
        })
    }

    fn joint_index(&self, field: &str, model: &RobotModel, joint: &str) -> R<usize> {
        model
            .joint_names()
            .iter()
            .position(|n| *n == joint)
            .ok_or_else(|| {
                self.invalid(
                    field,
                    format!(
                        "no joint `{joint}` in the chain `{}` → `{}`; its joints are {}",
                        model.base_link(),
                        model.tip_link(),
                        list(model.joint_names())
                    ),
                )
            })
    }

    fn limits(&self, i: usize, r: &RobotEntry, model: &RobotModel) -> R<Limits> {
        let at = |f: &str| format!("robots[{i}].limits.{f}");
        let l = &r.limits;
        let mut limits = Limits::from_model(model);
        for (joint, v) in &l.torque {
            let field = at(&format!("torque.{joint}"));
            let j = self.joint_index(&field, model, joint)?;
            let v = self.positive(&field, *v, "torque limit")?;
            limits.torque_lower[j] = -v;
            limits.torque_upper[j] = v;
        }
        for (joint, v) in &l.velocity {
            let field = at(&format!("velocity.{joint}"));
            let j = self.joint_index(&field, model, joint)?;
            limits.velocity[j] = self.positive(&field, *v, "velocity limit")?;
        }
        if let Some(f) = l.torque_scale {
            limits = limits.scale_torque(self.positive(&at("torque_scale"), f, "factor")?);
        }
        if let Some(f) = l.velocity_scale {
            limits = limits.scale_velocity(self.positive(&at("velocity_scale"), f, "factor")?);
        }
        if !l.acceleration.is_empty() || l.acceleration_default.is_some() {
            let default = match l.acceleration_default {
                Some(v) => Some(self.positive(&at("acceleration_default"), v, "acceleration")?),
                None => None,
            };
            let mut values = vec![f64::NAN; model.dof()];
            for (joint, v) in &l.acceleration {
                let field = at(&format!("acceleration.{joint}"));
                let j = self.joint_index(&field, model, joint)?;
                values[j] = self.positive(&field, *v, "acceleration limit")?;
            }
            for (j, v) in values.iter_mut().enumerate() {
                if v.is_nan() {
                    *v = default.ok_or_else(|| {
                        self.invalid(
                            &at("acceleration"),
                            format!(
                                "no acceleration limit for joint `{}`: name every joint or give \
                                 `acceleration_default`",
                                model.joints()[j].name()
                            ),
                        )
                    })?;
                }
            }
            limits = limits.with_acceleration(&values);
        }
        for (k, c) in l.cartesian_speed.iter().enumerate() {
            let field = at(&format!("cartesian_speed[{k}]"));
            if model.frame_id(&c.frame).is_none() {
                return Err(self.invalid(
                    &format!("{field}.frame"),
                    format!(
                        "no frame `{}` in robot `{}`; frames are {}",
                        c.frame,
                        r.name,
                        list(model.frames().iter().map(|f| f.name()))
                    ),
                ));
            }
            let v = self.positive(&format!("{field}.max_speed"), c.max_speed, "speed")?;
            limits = limits.with_cartesian_speed(&c.frame, v);
        }
        Ok(limits)
    }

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

    fn path(&self, i: usize, p: &PathEntry, model: &RobotModel) -> R<ScenarioPath> {
        let at = |f: &str| format!("robots[{i}].path.{f}");
        let path_error = |field: &str, e: PathError| self.invalid(field, e.to_string());
        let path = match p {
            PathEntry::JointLine { start, end } => {
                let a = self.joint_vector(&at("joint_line.start"), start, model)?;
                let b = self.joint_vector(&at("joint_line.end"), end, model)?;
                ScenarioPath::JointLine(
                    JointLine::new(&a, &b).map_err(|e| path_error(&at("joint_line.end"), e))?,
                )
            }
            PathEntry::JointSpline {
                waypoints,
                parametrisation,
                end_condition,
            } => {
                let field = at("joint_spline.waypoints");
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
                            .map(nalgebra::DVector::from_vec)
                    })
                    .collect::<R<Vec<_>>>()?;
                let param = match parametrisation {
                    file::ParametrisationEntry::ChordLength => Parametrisation::ChordLength,
                    file::ParametrisationEntry::Uniform => Parametrisation::Uniform,
                };
                let end = match end_condition {
                    file::EndConditionEntry::NotAKnot => EndCondition::NotAKnot,
                    file::EndConditionEntry::Natural => EndCondition::Natural,
                };
                ScenarioPath::JointSpline(JointSpline::through(&w, param, end).map_err(|e| {
                    let f = match e {
                        PathError::DuplicateWaypoint { index, .. } => format!("{field}[{index}]"),
                        _ => field.clone(),
                    };
                    path_error(&f, e)
                })?)
            }
            PathEntry::CartesianLine {
                frame,
                offset,
                start,
                end,
                seed,
                orientation,
            } => {
                let key = "cartesian_line";
                let poses = [
                    self.pose(&at(&format!("{key}.start")), start)?,
                    self.pose(&at(&format!("{key}.end")), end)?,
                ];
                self.cartesian(i, key, frame, offset, &poses, seed, *orientation, model)?
            }
            PathEntry::CartesianPolyline {
                frame,
                offset,
                poses,
                seed,
                orientation,
            } => {
                let key = "cartesian_polyline";
                if poses.len() < 2 {
                    return Err(self.invalid(
                        &at(&format!("{key}.poses")),
                        format!("{} poses given, at least 2 are needed", poses.len()),
                    ));
                }
                let poses = poses
                    .iter()
                    .enumerate()
                    .map(|(k, p)| self.pose(&at(&format!("{key}.poses[{k}]")), p))
                    .collect::<R<Vec<_>>>()?;
                self.cartesian(i, key, frame, offset, &poses, seed, *orientation, model)?
            }
        };
        // Joint paths must stay inside the position limits (Cartesian paths are checked by IK).
        if !matches!(path, ScenarioPath::Cartesian(_)) {
            const SAMPLES: usize = 200;
            for k in 0..=SAMPLES {
                let s = k as f64 / SAMPLES as f64;
                let q = GeometricPath::<f64>::evaluate(&path, s)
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
        }
        Ok(path)
    }

    #[allow(clippy::too_many_arguments)]
    fn cartesian(
        &self,
        i: usize,
        key: &str,
        frame: &str,
        offset: &PoseEntry,
        poses: &[Pose<f64>],
        seed: &[f64],
        orientation: file::OrientationEntry,
        model: &RobotModel,
    ) -> R<ScenarioPath> {
        let at = |f: &str| format!("robots[{i}].path.{key}.{f}");
        let id = model.frame_id(frame).ok_or_else(|| {
            self.invalid(
                &at("frame"),
                format!(
                    "no frame `{frame}` in the model; frames are {}",
                    list(model.frames().iter().map(|f| f.name()))
                ),
            )
        })?;
        let offset = self.pose(&at("offset"), offset)?;
        let seed = self.joint_vector(&at("seed"), seed, model)?;
        let mode = match orientation {
            file::OrientationEntry::Fixed => OrientationMode::Fixed,
            file::OrientationEntry::Interpolated => OrientationMode::Interpolated,
        };
        CartesianPath::polyline(
            model,
            &AttachedFrame::with_offset(id, offset),
            poses,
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

    // ---------------------------------------------------------------- shapes

    fn shape(&self, field: &str, shape: &ShapeEntry) -> R<ConvexPolyhedron> {
        let geometry =
            |sub: &str, e: GeometryError| self.invalid(&format!("{field}.{sub}"), e.to_string());
        match shape {
            ShapeEntry::Tube {
                from,
                to,
                radius,
                faces,
                circumscribed,
            } => {
                let sub = |e: &GeometryError| match e {
                    GeometryError::ZeroLength { .. } => "tube.to",
                    GeometryError::TooFewFaces { .. } => "tube.faces",
                    GeometryError::NonPositive { .. } => "tube.radius",
                    GeometryError::NonFinite { what, .. } if what.contains("p0") => "tube.from",
                    GeometryError::NonFinite { what, .. } if what.contains("p1") => "tube.to",
                    GeometryError::NonFinite { .. } => "tube.radius",
                    _ => "tube",
                };
                if *faces > MAX_FACES {
                    return Err(self.invalid(
                        &format!("{field}.tube.faces"),
                        format!("{faces} lateral faces: at most {MAX_FACES} are supported"),
                    ));
                }
                let (p0, p1) = (Vector3::from(*from), Vector3::from(*to));
                let made = if *circumscribed {
                    ConvexPolyhedron::tube_circumscribed(p0, p1, *radius, *faces)
                } else {
                    ConvexPolyhedron::tube(p0, p1, *radius, *faces)
                };
                made.map_err(|e| geometry(sub(&e), e))
            }
            ShapeEntry::Box { half_extents, pose } => {
                let cube = ConvexPolyhedron::cuboid(Vector3::from(*half_extents))
                    .map_err(|e| geometry("box.half_extents", e))?;
                let pose = self.pose(&format!("{field}.box.pose"), pose)?;
                Ok(if pose == Pose::identity() {
                    cube
                } else {
                    cube.transformed(&pose)
                })
            }
            ShapeEntry::Sphere {
                radius,
                center,
                subdivisions,
            } => {
                let ball = ConvexPolyhedron::sphere_circumscribed(*radius, *subdivisions).map_err(
                    |e| {
                        let sub = match e {
                            GeometryError::TooManySubdivisions { .. } => "sphere.subdivisions",
                            _ => "sphere.radius",
                        };
                        geometry(sub, e)
                    },
                )?;
                if let Some(v) = finite(center) {
                    return Err(self.invalid(
                        &format!("{field}.sphere.center"),
                        format!("{v} is not a finite number"),
                    ));
                }
                Ok(if *center == [0.0; 3] {
                    ball
                } else {
                    ball.transformed(&Pose::from_translation(Vector3::from(*center)))
                })
            }
            ShapeEntry::Hull { points } => {
                let points: Vec<Vector3<f64>> = points.iter().map(|p| Vector3::from(*p)).collect();
                ConvexPolyhedron::convex_hull(&points).map_err(|e| geometry("hull.points", e))
            }
            ShapeEntry::UrdfCollision { .. } => Err(self.invalid(
                &format!("{field}.urdf_collision"),
                "`urdf_collision` is only for robot bodies (it reads the link's <collision> \
                 elements)",
            )),
        }
    }

    fn bodies(
        &self,
        i: usize,
        entries: &[BodyEntry],
        model: &RobotModel,
        urdf_text: &str,
    ) -> R<Vec<RobotBody>> {
        let mut names = HashSet::new();
        let mut bodies = Vec::with_capacity(entries.len());
        for (j, b) in entries.iter().enumerate() {
            let at = |f: &str| format!("robots[{i}].bodies[{j}].{f}");
            if b.name.is_empty() || b.name.contains('/') {
                return Err(self.invalid(
                    &at("name"),
                    format!("body name `{}` must be non-empty and without `/`", b.name),
                ));
            }
            if !names.insert(b.name.clone()) {
                return Err(self.invalid(
                    &at("name"),
                    format!("body name `{}` is used twice in this robot", b.name),
                ));
            }
            if model.frame_id(&b.frame).is_none() {
                return Err(self.invalid(
                    &at("frame"),
                    format!(
                        "no frame `{}` in the model (chain `{}` → `{}`); frames are {}",
                        b.frame,
                        model.base_link(),
                        model.tip_link(),
                        list(model.frames().iter().map(|f| f.name()))
                    ),
                ));
            }
            let parts = match &b.shape {
                ShapeEntry::UrdfCollision {
                    cylinder_faces,
                    sphere_subdivisions,
                } if *cylinder_faces > MAX_FACES => {
                    return Err(self.invalid(
                        &at("shape.urdf_collision.cylinder_faces"),
                        format!(
                            "{cylinder_faces} lateral faces: at most {MAX_FACES} are supported"
                        ),
                    ))
                }
                ShapeEntry::UrdfCollision {
                    cylinder_faces,
                    sphere_subdivisions,
                } => self.urdf_collision(
                    &at("shape.urdf_collision"),
                    urdf_text,
                    &b.frame,
                    &PrimitiveResolution {
                        cylinder_faces: *cylinder_faces,
                        sphere_subdivisions: *sphere_subdivisions,
                    },
                )?,
                shape => vec![self.shape(&at("shape"), shape)?],
            };
            bodies.push(
                RobotBody::on_frame(model, &b.name, &b.frame, Pose::identity(), parts)
                    .map_err(|e| self.invalid(&at("frame"), e.to_string()))?,
            );
        }
        Ok(bodies)
    }

    /// The `<collision>` elements of `link` as polyhedra in the link frame.
    fn urdf_collision(
        &self,
        field: &str,
        urdf_text: &str,
        link: &str,
        resolution: &PrimitiveResolution,
    ) -> R<Vec<ConvexPolyhedron>> {
        let robot = urdf_rs::read_from_string(urdf_text)
            .map_err(|e| self.invalid(field, format!("the URDF cannot be read: {e}")))?;
        let l = robot
            .links
            .iter()
            .find(|l| l.name == link)
            .ok_or_else(|| self.invalid(field, format!("no link `{link}` in the URDF")))?;
        if l.collision.is_empty() {
            return Err(self.invalid(
                field,
                format!(
                    "link `{link}` has no <collision> element in the robot's URDF; describe the \
                     body with a tube, box, sphere or hull instead"
                ),
            ));
        }
        l.collision
            .iter()
            .map(|c| {
                let poly = crate::robot::collision_polyhedron(&c.geometry, resolution)
                    .map_err(|e| self.invalid(field, format!("link `{link}`: {e}")))?;
                let origin = Pose::from_xyz_rpy(*c.origin.xyz, *c.origin.rpy);
                Ok(if origin == Pose::identity() {
                    poly
                } else {
                    poly.transformed(&origin)
                })
            })
            .collect()
    }

    // ---------------------------------------------------------------- obstacles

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

    fn obstacles(
        &self,
        entries: &[ObstacleEntry],
        robots: &[ScenarioRobot],
    ) -> R<Vec<ObstacleSpec>> {
        let robot_index = |name: &str| robots.iter().position(|r| r.name == name);
        let robot_names = || list(robots.iter().map(|r| r.name.as_str()));
        let mut names = HashSet::new();
        let mut out = Vec::with_capacity(entries.len());
        for (j, o) in entries.iter().enumerate() {
            let at = |f: &str| format!("obstacles[{j}].{f}");
            if o.name.is_empty() || o.name.contains('/') {
                return Err(self.invalid(
                    &at("name"),
                    format!(
                        "obstacle name `{}` must be non-empty and without `/`",
                        o.name
                    ),
                ));
            }
            if !names.insert(o.name.clone()) {
                return Err(self.invalid(
                    &at("name"),
                    format!("obstacle name `{}` is used twice", o.name),
                ));
            }
            let (source, own) = match &o.robot {
                Some(name) => {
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
                    let r = robot_index(name).ok_or_else(|| {
                        self.invalid(
                            &at("robot"),
                            format!("no robot named `{name}`; the robots are {}", robot_names()),
                        )
                    })?;
                    let all = &robots[r].bodies;
                    if all.is_empty() {
                        return Err(self.invalid(
                            &at("robot"),
                            format!(
                                "robot `{name}` has no bodies to avoid; add [[robots.bodies]] to it"
                            ),
                        ));
                    }
                    let bodies = match &o.bodies {
                        None => (0..all.len()).collect(),
                        Some(selected) => {
                            if selected.is_empty() {
                                return Err(self.invalid(&at("bodies"), "names no body"));
                            }
                            selected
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
                                .collect::<R<Vec<_>>>()?
                        }
                    };
                    (ObstacleSource::Robot { robot: r, bodies }, Some(r))
                }
                None => {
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
                    let part = self.shape(&at("shape"), shape)?;
                    let motion = self.motion(&at("motion"), &o.motion)?;
                    let obstacle = Obstacle::new(&o.name, vec![part], motion)
                        .map_err(|e| self.invalid(&format!("obstacles[{j}]"), e.to_string()))?;
                    (ObstacleSource::Given(obstacle), None)
                }
            };
            let applies_to = match &o.applies_to {
                None => (0..robots.len()).map(|r| Some(r) != own).collect(),
                Some(names) => {
                    let mut flags = vec![false; robots.len()];
                    for (k, n) in names.iter().enumerate() {
                        let field = at(&format!("applies_to[{k}]"));
                        let r = robot_index(n).ok_or_else(|| {
                            self.invalid(
                                &field,
                                format!("no robot named `{n}`; the robots are {}", robot_names()),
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
                    flags
                }
            };
            let concerned = applies_to
                .iter()
                .zip(robots)
                .any(|(&applies, r)| applies && !r.bodies.is_empty());
            if !concerned {
                // Nothing would avoid it: say so instead of ignoring the entry.
                return Err(match own {
                    Some(r) => self.invalid(
                        &at("robot"),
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
                });
            }
            out.push(ObstacleSpec {
                name: o.name.clone(),
                source,
                applies_to,
            });
        }
        Ok(out)
    }

    /// Priority order: a robot whose motion is an obstacle of another is solved before it.
    fn order(&self, obstacles: &[ObstacleSpec], robots: &[ScenarioRobot]) -> R<Vec<usize>> {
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
            match next {
                Some(b) => {
                    done[b] = true;
                    order.push(b);
                }
                None => {
                    // A cycle: name the first robot obstacle on it.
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
                    return Err(self.invalid(
                        &format!("obstacles[{j}].robot"),
                        format!(
                            "robot `{}` would avoid the solved motion of `{}`, which itself waits \
                             (directly or through other robots) for `{}`: the priorities form a \
                             cycle; restrict `applies_to` so that one robot is solved first",
                            robots[b].name, robots[a].name, robots[b].name
                        ),
                    ));
                }
            }
        }
        Ok(order)
    }

    // ---------------------------------------------------------------- settings

    #[allow(clippy::type_complexity)]
    fn problem(
        &self,
        p: &file::ProblemEntry,
        s: &file::SolverEntry,
        robots: &[ScenarioRobot],
        obstacles: &[ObstacleSpec],
    ) -> R<(f64, CollisionSettings, FreeSpaceSettings, Vec<PairOverride>)> {
        let at = |f: &str| format!("problem.{f}");
        if p.intervals < 2 {
            return Err(self.invalid(
                &at("intervals"),
                format!("N = {}: at least 2 path intervals are needed", p.intervals),
            ));
        }
        if p.intervals > 100_000 {
            return Err(self.invalid(
                &at("intervals"),
                format!("N = {} is too large (at most 100000)", p.intervals),
            ));
        }
        let eps = self.non_negative(&at("eps"), p.eps, "eps")?;
        let gamma_t = self.non_negative(&at("gamma_t"), p.gamma_t, "weight")?;
        let gamma_e = self.non_negative(&at("gamma_e"), p.gamma_e, "weight")?;
        let start_speed = self.non_negative(&at("start_speed"), p.start_speed, "speed")?;
        let end_speed = self.non_negative(&at("end_speed"), p.end_speed, "speed")?;
        if p.coarse_intervals < 1 || p.coarse_intervals > 10_000 {
            return Err(self.invalid(
                &at("coarse_intervals"),
                format!("{} must be between 1 and 10000", p.coarse_intervals),
            ));
        }
        let margin = self.non_negative(&at("interval_margin"), p.interval_margin, "margin")?;
        let clearance_tolerance = self.non_negative(
            &at("clearance_tolerance"),
            p.clearance_tolerance,
            "tolerance",
        )?;
        let limit_tolerance =
            self.non_negative(&at("limit_tolerance"), p.limit_tolerance, "tolerance")?;
        if p.max_rounds < 1 || p.max_rounds > 100 {
            return Err(self.invalid(
                &at("max_rounds"),
                format!("{} must be between 1 and 100", p.max_rounds),
            ));
        }
        let grid = GridSpec::Uniform(p.intervals as usize);
        let mut free_space = FreeSpaceSettings {
            grid,
            start_speed,
            end_speed,
            tolerance: limit_tolerance,
            ..FreeSpaceSettings::default()
        };
        // Algorithm I's free-space step: the same problem, solved natively.
        let mut collision = CollisionSettings {
            free_space: FreeSpaceSettings {
                backend: FreeSpaceBackend::Reachability,
                ..free_space.clone()
            },
            gamma_t,
            gamma_e,
            use_intervals: p.use_intervals,
            coarse_intervals: p.coarse_intervals as usize,
            interval_margin: margin,
            clearance_tolerance,
            max_rounds: p.max_rounds as usize,
            ..CollisionSettings::default()
        };
        let mut collision_ipopt = CollisionBackend::default_ipopt();
        let mut free_space_ipopt = FreeSpaceBackend::default_ipopt();
        if let Some(m) = s.max_iterations {
            if !(1..=1_000_000).contains(&m) {
                return Err(self.invalid(
                    "solver.max_iterations",
                    format!("{m} must be between 1 and 1000000"),
                ));
            }
            collision_ipopt.max_iterations = m as usize;
            free_space_ipopt.max_iterations = m as usize;
        }
        if let Some(t) = s.tolerance {
            let t = self.positive("solver.tolerance", t, "tolerance")?;
            collision_ipopt.tolerance = t;
            free_space_ipopt.tolerance = t;
        }
        if let Some(seconds) = s.max_seconds {
            let seconds = self.positive("solver.max_seconds", seconds, "time limit")?;
            collision.work_limit.max_seconds = seconds;
        }
        collision_ipopt.max_cpu_seconds = Some(collision.work_limit.max_seconds);
        if let Some(l) = s.print_level {
            if !(0..=12).contains(&l) {
                return Err(self.invalid(
                    "solver.print_level",
                    format!("{l} must be between 0 and 12"),
                ));
            }
            collision_ipopt.print_level = l as u8;
            free_space_ipopt.print_level = l as u8;
        }
        collision.backend = CollisionBackend::Ipopt(collision_ipopt);
        free_space.backend = FreeSpaceBackend::Ipopt(free_space_ipopt);
        let mut pairs = Vec::new();
        for (k, e) in p.pairs.iter().enumerate() {
            let at = |f: &str| format!("problem.pairs[{k}].{f}");
            let eps = self.non_negative(&at("eps"), e.eps, "eps")?;
            let candidates: Vec<usize> = match &e.robot {
                Some(name) => {
                    vec![robots.iter().position(|r| &r.name == name).ok_or_else(|| {
                        self.invalid(
                            &at("robot"),
                            format!(
                                "no robot named `{name}`; the robots are {}",
                                list(robots.iter().map(|r| r.name.as_str()))
                            ),
                        )
                    })?]
                }
                None => (0..robots.len()).collect(),
            };
            let obstacle = obstacles
                .iter()
                .position(|o| o.name == e.obstacle)
                .ok_or_else(|| {
                    self.invalid(
                        &at("obstacle"),
                        format!(
                            "no obstacle named `{}`; the obstacles are {}",
                            e.obstacle,
                            list(obstacles.iter().map(|o| o.name.as_str()))
                        ),
                    )
                })?;
            let mut matched = false;
            for r in candidates {
                if let Some(body) = robots[r].bodies.iter().position(|b| b.name() == e.body) {
                    if !obstacles[obstacle].applies_to[r] {
                        if e.robot.is_some() {
                            return Err(self.invalid(
                                &at("obstacle"),
                                format!(
                                    "obstacle `{}` does not apply to robot `{}`",
                                    e.obstacle, robots[r].name
                                ),
                            ));
                        }
                        continue;
                    }
                    matched = true;
                    pairs.push(PairOverride {
                        robot: r,
                        body,
                        obstacle,
                        eps,
                    });
                }
            }
            if !matched {
                return Err(self.invalid(
                    &at("body"),
                    format!(
                        "no robot that avoids obstacle `{}` has a body `{}`",
                        e.obstacle, e.body
                    ),
                ));
            }
        }
        Ok((eps, collision, free_space, pairs))
    }

    fn output(&self, o: &file::OutputEntry) -> R<OutputSettings> {
        let rate_hz = self.positive("output.rate_hz", o.rate_hz, "rate")?;
        if rate_hz > 100_000.0 {
            return Err(self.invalid(
                "output.rate_hz",
                format!("{rate_hz} Hz is above the largest supported rate 100000 Hz"),
            ));
        }
        if !(2..=12).contains(&o.scene_instants) {
            return Err(self.invalid(
                "output.scene_instants",
                format!("{} must be between 2 and 12", o.scene_instants),
            ));
        }
        Ok(OutputSettings {
            rate_hz,
            trajectory_csv: o.trajectory_csv,
            result_json: o.result_json,
            plots: o.plots,
            scene: o.scene,
            scene_instants: o.scene_instants as usize,
        })
    }
}
