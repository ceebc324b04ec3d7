//! Robots: the model (a builtin or a URDF file, the chain, base pose, gravity, locked joints,
//! position limit overrides) and the limits of the path problem.

use std::sync::Arc;

use nalgebra::Vector3;

use super::{finite, list, Resolver, R};
use crate::mesh::ResolveError;
use crate::robot::{
    builtin, JointRole, LimitOverride, LinkRole, ModelElement, ModelError, RobotModel, UrdfOptions,
};
use crate::scenario::file::{Builtin, RobotEntry};
use crate::scenario::{ScenarioError, ScenarioRobot};
use crate::topp::Limits;

/// The URDF text of a robot, the label its errors use, the default chain of a builtin, and the
/// folder of the URDF file (where relative mesh names start; none for a builtin).
pub(super) struct UrdfSource {
    pub(super) text: String,
    label: String,
    default_chain: Option<(&'static str, &'static str)>,
    pub(super) dir: Option<std::path::PathBuf>,
    /// The document as urdf-rs reads it, parsed once for every body's `<collision>` elements.
    document: std::cell::OnceCell<Result<urdf_rs::Robot, String>>,
}

impl UrdfSource {
    /// The parsed document (parsed at the first call), or urdf-rs's reason.
    pub(super) fn document(&self) -> Result<&urdf_rs::Robot, &str> {
        self.document
            .get_or_init(|| urdf_rs::read_from_string(&self.text).map_err(|e| e.to_string()))
            .as_ref()
            .map_err(String::as_str)
    }
}

impl Resolver<'_> {
    /// A model error of robot `i` at the field that caused it, `<string>` replaced by `label`.
    fn model_error(&self, i: usize, e: ModelError, label: &str) -> ScenarioError {
        let at = |f: &str| format!("robots[{i}].{f}");
        let field = match &e {
            ModelError::Read { .. } => at("urdf"),
            ModelError::UnknownLink {
                role: LinkRole::Base,
                ..
            } => at("base_link"),
            ModelError::UnknownLink {
                role: LinkRole::Tip,
                ..
            } => at("tip_link"),
            ModelError::TipNotBelowBase { .. } | ModelError::NoMovingJoint { .. } => at("tip_link"),
            ModelError::UnknownJoint {
                role: JointRole::Locked,
                ..
            } => at("locked_joints"),
            ModelError::UnknownJoint {
                role: JointRole::LimitOverride,
                ..
            } => at("limits.position"),
            ModelError::NonFinite {
                element: ModelElement::Options,
                ..
            } => at("base_pose"),
            ModelError::NonFinite {
                element: ModelElement::LockedJoint(_),
                ..
            } => at("locked_joints"),
            _ => at("urdf"),
        };
        let field = if field.ends_with(".urdf") && self.src.span_of(&field) == (0..0) {
            at("builtin")
        } else {
            field
        };
        self.invalid(&field, e.to_string().replacen("<string>", label, 1))
    }

    pub(super) fn robot(&self, i: usize, r: &RobotEntry) -> R<ScenarioRobot> {
        let source = self.urdf_source(i, r)?;
        let options = self.urdf_options(i, r, source.default_chain)?;
        let model = RobotModel::from_urdf_str(&source.text, &options)
            .map_err(|e| self.model_error(i, e, &source.label))?;
        let limits = self.limits(i, r, &model)?;
        let path = self.path(i, &r.path, &model)?;
        let bodies = self.bodies(i, r, &model, &source)?;
        Ok(ScenarioRobot {
            name: r.name.clone(),
            model: Arc::new(model),
            path: Arc::new(path),
            limits,
            bodies,
        })
    }

    /// Exactly one of `builtin` and `urdf`; a URDF file is read relative to the scenario.
    fn urdf_source(&self, i: usize, r: &RobotEntry) -> R<UrdfSource> {
        match (&r.builtin, &r.urdf) {
            (Some(_), Some(_)) | (None, None) => Err(self.invalid(
                &format!("robots[{i}]"),
                format!(
                    "robot `{}`: give exactly one of `builtin` (\"panda\" or \"ur5\") and \
                     `urdf` (a file relative to the scenario)",
                    r.name
                ),
            )),
            (Some(Builtin::Panda), None) => Ok(UrdfSource {
                text: builtin::PANDA_URDF.to_string(),
                label: "builtin panda".to_string(),
                default_chain: Some(("panda_link0", "panda_link7")),
                dir: None,
                document: Default::default(),
            }),
            (Some(Builtin::Ur5), None) => Ok(UrdfSource {
                text: builtin::UR5_URDF.to_string(),
                label: "builtin ur5".to_string(),
                default_chain: Some(("base_link", "tool0")),
                dir: None,
                document: Default::default(),
            }),
            (None, Some(file)) => {
                let field = format!("robots[{i}].urdf");
                let path = match self.packages.resolve(file, Some(self.base_dir)) {
                    Ok(resolved) => resolved.path,
                    Err(ResolveError::Missing { path, .. }) => path,
                    Err(e) => return Err(self.invalid(&field, e.to_string())),
                };
                let text = std::fs::read_to_string(&path).map_err(|e| {
                    self.invalid(
                        &field,
                        format!("cannot read the URDF file {}: {e}", path.display()),
                    )
                })?;
                Ok(UrdfSource {
                    text,
                    label: path.display().to_string(),
                    default_chain: None,
                    dir: path.parent().map(|d| d.to_path_buf()),
                    document: Default::default(),
                })
            }
        }
    }

    /// The chain (the file's links or the builtin's), base pose, gravity, locked joints and
    /// position limit overrides of robot `i`.
    fn urdf_options(
        &self,
        i: usize,
        r: &RobotEntry,
        default_chain: Option<(&str, &str)>,
    ) -> R<UrdfOptions> {
        let at = |f: &str| format!("robots[{i}].{f}");
        // `key` names the link in the file, `role` in the message.
        let link = |given: &Option<String>, default: Option<&str>, key: &str, role: &str| match (
            given, default,
        ) {
            (Some(l), _) => Ok(l.clone()),
            (None, Some(l)) => Ok(l.to_string()),
            (None, None) => Err(self.invalid(
                &format!("robots[{i}]"),
                format!("missing `{key}`: a robot from a URDF file needs its {role} link"),
            )),
        };
        let base = link(
            &r.base_link,
            default_chain.map(|c| c.0),
            "base_link",
            "base",
        )?;
        let tip = link(&r.tip_link, default_chain.map(|c| c.1), "tip_link", "tip")?;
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
        Ok(options)
    }

    pub(super) fn joint_index(&self, field: &str, model: &RobotModel, joint: &str) -> R<usize> {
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

    /// The model's limits with the file's torque, velocity, scale, acceleration and Cartesian
    /// speed entries applied.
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
            limits = limits.with_acceleration(&self.acceleration(i, r, model)?);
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

    /// One acceleration limit per joint: the named ones, the others `acceleration_default`.
    fn acceleration(&self, i: usize, r: &RobotEntry, model: &RobotModel) -> R<Vec<f64>> {
        let at = |f: &str| format!("robots[{i}].limits.{f}");
        let l = &r.limits;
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
        Ok(values)
    }
}
