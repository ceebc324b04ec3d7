//! The URDF loader: extracts the chain from a base link to a tip link, lumps fixed and locked
//! subtrees into the moving bodies and validates everything the algorithms rely on.
//!
//! Size: slightly over 600 lines; one concept (URDF to an immutable model, with every check it
//! needs), kept in one file so that each check sits next to the field it validates.

use super::error::ModelError;
use super::model::{Body, Frame, FrameId, FrameParent, Joint, JointKind, JointLimits, RobotModel};
use super::raw_xml::{self, RawDocument};
use crate::spatial::{axis_rotation, rpy_matrix, Inertia, Pose};
use nalgebra::{Matrix3, Vector3};
use std::collections::{HashMap, HashSet};
use std::path::Path;

/// Overrides of some limits of one joint; `None` keeps the value of the description.
/// Units as in [`JointLimits`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LimitOverride {
    /// Lower position limit.
    pub lower: Option<f64>,
    /// Upper position limit.
    pub upper: Option<f64>,
    /// Velocity limit.
    pub velocity: Option<f64>,
    /// Effort limit.
    pub effort: Option<f64>,
}

/// What to extract from a URDF description and how to place it.
///
/// Defaults: no joint locked explicitly (movable joints outside the chain are locked at 0),
/// no limit overridden, base link at the world origin, gravity `(0, 0, -9.81)` m/s².
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfOptions {
    base: String,
    tip: String,
    locked: Vec<(String, f64)>,
    overrides: Vec<(String, LimitOverride)>,
    base_pose: Pose<f64>,
    gravity: Vector3<f64>,
}

impl UrdfOptions {
    /// The chain from link `base` (fixed in the world) to link `tip`.
    pub fn new(base: impl Into<String>, tip: impl Into<String>) -> Self {
        Self {
            base: base.into(),
            tip: tip.into(),
            locked: Vec::new(),
            overrides: Vec::new(),
            base_pose: Pose::identity(),
            gravity: Vector3::new(0.0, 0.0, -9.81),
        }
    }

    /// Locks joint `joint` at `value` (rad or m). A movable joint outside the chain is locked at
    /// 0 unless given here; a chain joint given here is removed from the chain (treated as
    /// fixed at `value`).
    pub fn lock(mut self, joint: impl Into<String>, value: f64) -> Self {
        self.locked.push((joint.into(), value));
        self
    }

    /// Overrides some limits of joint `joint` (applied before validation, so an override can
    /// supply a limit the description lacks).
    pub fn limit_override(mut self, joint: impl Into<String>, limits: LimitOverride) -> Self {
        self.overrides.push((joint.into(), limits));
        self
    }

    /// Places the base link in the world.
    pub fn base_pose(mut self, pose: Pose<f64>) -> Self {
        self.base_pose = pose;
        self
    }

    /// Sets the gravity acceleration in world coordinates (m/s²).
    pub fn gravity(mut self, gravity: Vector3<f64>) -> Self {
        self.gravity = gravity;
        self
    }
}

impl RobotModel {
    /// Loads the chain described by `options` from the URDF file at `path`.
    ///
    /// Mesh references (`package://...`) are never opened: toppath needs no meshes.
    ///
    /// # Errors
    /// Every [`ModelError`] variant; each names the file and the link, joint or value.
    pub fn from_urdf_file(
        path: impl AsRef<Path>,
        options: &UrdfOptions,
    ) -> Result<RobotModel, ModelError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ModelError::Read {
            file: file.clone(),
            reason: e.to_string(),
        })?;
        load(&text, &file, options)
    }

    /// Loads the chain described by `options` from URDF text (errors name the file `<string>`).
    ///
    /// # Errors
    /// As [`RobotModel::from_urdf_file`].
    pub fn from_urdf_str(text: &str, options: &UrdfOptions) -> Result<RobotModel, ModelError> {
        load(text, "<string>", options)
    }
}

fn check_finite(file: &str, element: &str, field: &str, values: &[f64]) -> Result<(), ModelError> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(&value) => Err(ModelError::NonFinite {
            file: file.into(),
            element: element.into(),
            field: field.into(),
            value,
        }),
        None => Ok(()),
    }
}

fn check_not_nan(file: &str, element: &str, field: &str, value: f64) -> Result<(), ModelError> {
    if value.is_nan() {
        return Err(ModelError::NonFinite {
            file: file.into(),
            element: element.into(),
            field: field.into(),
            value,
        });
    }
    Ok(())
}

/// Checks that the raw document has the elements and attributes urdf-rs would default silently
/// or reject with a generic message.
fn check_raw(file: &str, raw: &RawDocument) -> Result<(), ModelError> {
    for name in &raw.link_names {
        let l = &raw.links[name];
        if l.inertial && !(l.mass && l.inertia) {
            let what = if l.mass { "<inertia>" } else { "<mass>" };
            return Err(ModelError::NonPhysicalInertia {
                file: file.into(),
                link: name.clone(),
                reason: format!("its <inertial> has no {what} element"),
            });
        }
    }
    for name in &raw.joint_names {
        let j = &raw.joints[name];
        if j.limit && !j.limit_attributes.contains("velocity") {
            return Err(ModelError::MissingLimit {
                file: file.into(),
                joint: name.clone(),
                what: "velocity attribute on <limit>".into(),
            });
        }
    }
    Ok(())
}

fn joint_type_name(t: &urdf_rs::JointType) -> &'static str {
    match t {
        urdf_rs::JointType::Revolute => "revolute",
        urdf_rs::JointType::Continuous => "continuous",
        urdf_rs::JointType::Prismatic => "prismatic",
        urdf_rs::JointType::Fixed => "fixed",
        urdf_rs::JointType::Floating => "floating",
        urdf_rs::JointType::Planar => "planar",
        urdf_rs::JointType::Spherical => "spherical",
    }
}

fn movable_kind(t: &urdf_rs::JointType) -> Option<JointKind> {
    match t {
        urdf_rs::JointType::Revolute => Some(JointKind::Revolute),
        urdf_rs::JointType::Continuous => Some(JointKind::Continuous),
        urdf_rs::JointType::Prismatic => Some(JointKind::Prismatic),
        _ => None,
    }
}

fn joint_motion(kind: JointKind, axis: &Vector3<f64>, value: f64) -> Pose<f64> {
    match kind {
        JointKind::Revolute | JointKind::Continuous => {
            Pose::new(axis_rotation(axis, value), Vector3::zeros())
        }
        JointKind::Prismatic => Pose::from_translation(axis * value),
    }
}

fn origin_pose(o: &urdf_rs::Pose) -> Pose<f64> {
    Pose::new(rpy_matrix(*o.rpy), Vector3::from(*o.xyz))
}

/// The link's inertia in the link frame.
fn link_inertia(l: &urdf_rs::Link) -> Inertia<f64> {
    let i = &l.inertial.inertia;
    let local = Matrix3::new(
        i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
    );
    let r = rpy_matrix(*l.inertial.origin.rpy);
    Inertia {
        mass: l.inertial.mass.value,
        com: Vector3::from(*l.inertial.origin.xyz),
        inertia: r * local * r.transpose(),
    }
}

fn load(text: &str, file: &str, options: &UrdfOptions) -> Result<RobotModel, ModelError> {
    let parse_err = |reason: String| ModelError::Parse {
        file: file.into(),
        reason,
    };
    let raw = raw_xml::inspect(text).map_err(|e| parse_err(format!("XML: {e}")))?;
    check_raw(file, &raw)?;
    let robot = urdf_rs::read_from_string(text).map_err(|e| parse_err(e.to_string()))?;

    // Names are unique.
    let mut link_index: HashMap<&str, usize> = HashMap::new();
    for (i, l) in robot.links.iter().enumerate() {
        if link_index.insert(l.name.as_str(), i).is_some() {
            return Err(ModelError::DuplicateName {
                file: file.into(),
                kind: "link",
                name: l.name.clone(),
            });
        }
    }
    let mut joint_index: HashMap<&str, usize> = HashMap::new();
    for (i, j) in robot.joints.iter().enumerate() {
        if joint_index.insert(j.name.as_str(), i).is_some() {
            return Err(ModelError::DuplicateName {
                file: file.into(),
                kind: "joint",
                name: j.name.clone(),
            });
        }
    }

    // Finite numbers everywhere.
    for l in &robot.links {
        let el = format!("link `{}`", l.name);
        let i = &l.inertial;
        check_finite(file, &el, "inertial origin xyz", &i.origin.xyz[..])?;
        check_finite(file, &el, "inertial origin rpy", &i.origin.rpy[..])?;
        check_finite(file, &el, "mass", &[i.mass.value])?;
        let t = &i.inertia;
        check_finite(
            file,
            &el,
            "inertia",
            &[t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz],
        )?;
    }
    for j in &robot.joints {
        let el = format!("joint `{}`", j.name);
        check_finite(file, &el, "origin xyz", &j.origin.xyz[..])?;
        check_finite(file, &el, "origin rpy", &j.origin.rpy[..])?;
        check_finite(file, &el, "axis", &j.axis.xyz[..])?;
        let lim = &j.limit;
        for (field, v) in [
            ("limit lower", lim.lower),
            ("limit upper", lim.upper),
            ("limit velocity", lim.velocity),
            ("limit effort", lim.effort),
        ] {
            check_not_nan(file, &el, field, v)?;
        }
    }
    let el = "the options".to_string();
    check_finite(file, &el, "gravity", options.gravity.as_slice())?;
    check_finite(
        file,
        &el,
        "base pose rotation",
        options.base_pose.rotation.as_slice(),
    )?;
    check_finite(
        file,
        &el,
        "base pose translation",
        options.base_pose.translation.as_slice(),
    )?;
    for (name, v) in &options.locked {
        check_finite(file, &format!("locked joint `{name}`"), "value", &[*v])?;
    }

    // Tree structure: parent joint of every link.
    let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
    for (ji, j) in robot.joints.iter().enumerate() {
        for (role, name) in [("parent", &j.parent.link), ("child", &j.child.link)] {
            if !link_index.contains_key(name.as_str()) {
                return Err(ModelError::UnknownLink {
                    file: file.into(),
                    link: name.clone(),
                    role: format!("the {role} of joint `{}`", j.name),
                });
            }
        }
        let c = link_index[j.child.link.as_str()];
        if let Some(other) = parent_joint[c] {
            return Err(ModelError::Loop {
                file: file.into(),
                link: j.child.link.clone(),
                detail: format!(
                    "it is the child of both `{}` and `{}`",
                    robot.joints[other].name, j.name
                ),
            });
        }
        parent_joint[c] = Some(ji);
    }
    let parent_link =
        |l: usize| parent_joint[l].map(|j| link_index[robot.joints[j].parent.link.as_str()]);
    // Roots, with cycle detection.
    let n_links = robot.links.len();
    let mut root_of = vec![usize::MAX; n_links];
    for start in 0..n_links {
        let mut l = start;
        let mut steps = 0;
        while let Some(p) = parent_link(l) {
            l = p;
            steps += 1;
            if steps > n_links {
                let j = parent_joint[start].map_or(String::new(), |j| robot.joints[j].name.clone());
                return Err(ModelError::Loop {
                    file: file.into(),
                    link: robot.links[start].name.clone(),
                    detail: format!(
                        "following parent joints from joint `{j}` never reaches a root"
                    ),
                });
            }
        }
        root_of[start] = l;
    }
    let base = *link_index
        .get(options.base.as_str())
        .ok_or_else(|| ModelError::UnknownLink {
            file: file.into(),
            link: options.base.clone(),
            role: "the base link".into(),
        })?;
    let tip = *link_index
        .get(options.tip.as_str())
        .ok_or_else(|| ModelError::UnknownLink {
            file: file.into(),
            link: options.tip.clone(),
            role: "the tip link".into(),
        })?;
    let root = root_of[base];
    if let Some(other) = (0..n_links).find(|&l| root_of[l] != root) {
        return Err(ModelError::Disconnected {
            file: file.into(),
            link: robot.links[root_of[other]].name.clone(),
            root: robot.links[root].name.clone(),
        });
    }

    // The chain: joints from the base down to the tip.
    let mut chain: Vec<usize> = Vec::new();
    let mut l = tip;
    while l != base {
        match parent_joint[l] {
            Some(j) => {
                chain.push(j);
                l = link_index[robot.joints[j].parent.link.as_str()];
            }
            None => {
                return Err(ModelError::TipNotBelowBase {
                    file: file.into(),
                    base: options.base.clone(),
                    tip: options.tip.clone(),
                })
            }
        }
    }
    chain.reverse();
    let chain_set: HashSet<usize> = chain.iter().copied().collect();

    // Option names exist.
    let mut locked: HashMap<&str, f64> = HashMap::new();
    for (name, v) in &options.locked {
        if !joint_index.contains_key(name.as_str()) {
            return Err(ModelError::UnknownJoint {
                file: file.into(),
                joint: name.clone(),
                role: "locked joints".into(),
            });
        }
        locked.insert(name.as_str(), *v);
    }
    let mut overrides: HashMap<&str, LimitOverride> = HashMap::new();
    for (name, o) in &options.overrides {
        if !joint_index.contains_key(name.as_str()) {
            return Err(ModelError::UnknownJoint {
                file: file.into(),
                joint: name.clone(),
                role: "limit overrides".into(),
            });
        }
        overrides.insert(name.as_str(), *o);
    }

    // Children of every link.
    let mut child_joints: Vec<Vec<usize>> = vec![Vec::new(); n_links];
    for (ji, j) in robot.joints.iter().enumerate() {
        child_joints[link_index[j.parent.link.as_str()]].push(ji);
    }

    // Walk the subtree of the base: frames, joints, lumped inertias.
    let mut frames: Vec<Frame> = Vec::new();
    let mut joints: Vec<Joint> = Vec::new();
    let mut bodies: Vec<Body> = Vec::new();
    let mut body_has_inertial: Vec<bool> = Vec::new();
    let mut body_joint_name: Vec<String> = Vec::new();
    let mut stack: Vec<(usize, FrameParent, Pose<f64>)> =
        vec![(base, FrameParent::Base, Pose::identity())];
    while let Some((li, parent, placement)) = stack.pop() {
        let link = &robot.links[li];
        frames.push(Frame {
            name: link.name.clone(),
            parent,
            placement,
        });
        if raw.links.get(&link.name).is_some_and(|r| r.inertial) {
            let inertia = link_inertia(link);
            inertia
                .check_physical(false)
                .map_err(|reason| ModelError::NonPhysicalInertia {
                    file: file.into(),
                    link: link.name.clone(),
                    reason,
                })?;
            if let FrameParent::Body(b) = parent {
                bodies[b].inertia = bodies[b].inertia.add(&inertia.transformed(&placement));
                body_has_inertial[b] = true;
                if bodies[b].link != link.name {
                    bodies[b].lumped.push(link.name.clone());
                }
            }
        }
        // Push children in reverse so that they are visited in document order.
        for &ji in child_joints[li].iter().rev() {
            let j = &robot.joints[ji];
            let child = link_index[j.child.link.as_str()];
            let origin = origin_pose(&j.origin);
            let kind = match &j.joint_type {
                urdf_rs::JointType::Fixed => None,
                t => match movable_kind(t) {
                    Some(k) => Some(k),
                    None => {
                        return Err(ModelError::UnsupportedJoint {
                            file: file.into(),
                            joint: j.name.clone(),
                            kind: joint_type_name(t).into(),
                        })
                    }
                },
            };
            let Some(kind) = kind else {
                stack.push((child, parent, placement.compose(&origin)));
                continue;
            };
            let axis_raw = Vector3::from(*j.axis.xyz);
            let norm = axis_raw.norm();
            if norm < 1e-12 {
                return Err(ModelError::BadAxis {
                    file: file.into(),
                    joint: j.name.clone(),
                    axis: *j.axis.xyz,
                });
            }
            let axis = axis_raw / norm;
            let lock = locked.get(j.name.as_str()).copied();
            if chain_set.contains(&ji) && lock.is_none() {
                let limits = chain_limits(file, j, kind, &raw, overrides.get(j.name.as_str()))?;
                joints.push(Joint {
                    name: j.name.clone(),
                    kind,
                    placement: placement.compose(&origin),
                    axis,
                    limits,
                });
                let b = bodies.len();
                bodies.push(Body {
                    link: j.child.link.clone(),
                    inertia: Inertia::zero(),
                    lumped: vec![j.child.link.clone()],
                });
                body_has_inertial.push(false);
                body_joint_name.push(j.name.clone());
                stack.push((child, FrameParent::Body(b), Pose::identity()));
            } else {
                let value = lock.unwrap_or(0.0);
                let motion = joint_motion(kind, &axis, value);
                stack.push((child, parent, placement.compose(&origin).compose(&motion)));
            }
        }
    }
    if joints.is_empty() {
        return Err(ModelError::NoMovingJoint {
            file: file.into(),
            base: options.base.clone(),
            tip: options.tip.clone(),
        });
    }
    for (b, body) in bodies.iter().enumerate() {
        if !body_has_inertial[b] {
            return Err(ModelError::MissingInertial {
                file: file.into(),
                link: body.link.clone(),
                joint: body_joint_name[b].clone(),
            });
        }
        body.inertia
            .check_physical(true)
            .map_err(|reason| ModelError::NonPhysicalInertia {
                file: file.into(),
                link: body.link.clone(),
                reason: if body.lumped.len() > 1 {
                    format!("{reason} (lumped with {})", body.lumped[1..].join(", "))
                } else {
                    reason
                },
            })?;
    }
    let tip_frame = FrameId(
        frames
            .iter()
            .position(|f| f.name == options.tip)
            .unwrap_or_default(),
    );
    Ok(RobotModel {
        name: robot.name.clone(),
        source: file.into(),
        base_link: options.base.clone(),
        tip_link: options.tip.clone(),
        joints,
        bodies,
        frames,
        tip_frame,
        base_pose: options.base_pose,
        gravity: options.gravity,
    })
}

/// The limits of a chain joint: from the description, overridden, validated.
fn chain_limits(
    file: &str,
    j: &urdf_rs::Joint,
    kind: JointKind,
    raw: &RawDocument,
    ov: Option<&LimitOverride>,
) -> Result<JointLimits, ModelError> {
    let ov = ov.copied().unwrap_or_default();
    let rj = raw.joints.get(&j.name);
    let has = |attr: &str| rj.is_some_and(|r| r.limit && r.limit_attributes.contains(attr));
    let missing = |what: &str| ModelError::MissingLimit {
        file: file.into(),
        joint: j.name.clone(),
        what: what.into(),
    };
    let pick = |attr: &str, written: f64, over: Option<f64>| -> Option<f64> {
        over.or(if has(attr) { Some(written) } else { None })
    };
    let (lower, upper) = match kind {
        JointKind::Continuous => (
            ov.lower.unwrap_or(f64::NEG_INFINITY),
            ov.upper.unwrap_or(f64::INFINITY),
        ),
        JointKind::Revolute | JointKind::Prismatic => {
            let lower = pick("lower", j.limit.lower, ov.lower);
            let upper = pick("upper", j.limit.upper, ov.upper);
            match (lower, upper) {
                (Some(l), Some(u)) => (l, u),
                _ if !rj.is_some_and(|r| r.limit) && ov == LimitOverride::default() => {
                    return Err(missing("<limit> element"))
                }
                (None, _) => return Err(missing("lower position limit")),
                (_, None) => return Err(missing("upper position limit")),
            }
        }
    };
    let velocity =
        pick("velocity", j.limit.velocity, ov.velocity).ok_or_else(|| missing("velocity limit"))?;
    let effort =
        pick("effort", j.limit.effort, ov.effort).ok_or_else(|| missing("effort limit"))?;
    let el = format!("joint `{}`", j.name);
    for (field, v) in [
        ("lower limit", lower),
        ("upper limit", upper),
        ("velocity limit", velocity),
        ("effort limit", effort),
    ] {
        check_not_nan(file, &el, field, v)?;
    }
    let invalid = |reason: String| ModelError::InvalidLimit {
        file: file.into(),
        joint: j.name.clone(),
        reason,
    };
    if lower > upper {
        return Err(invalid(format!("lower {lower} is above upper {upper}")));
    }
    if velocity <= 0.0 {
        return Err(invalid(format!(
            "velocity limit {velocity} is not positive"
        )));
    }
    if effort <= 0.0 {
        return Err(invalid(format!("effort limit {effort} is not positive")));
    }
    Ok(JointLimits {
        lower,
        upper,
        velocity,
        effort,
    })
}
