//! The URDF loader: extracts the chain from a base link to a tip link, lumps fixed and locked
//! subtrees into the moving bodies and validates everything the algorithms rely on.
//!
//! The loader reads as its steps: what urdf-rs hides ([`super::raw_xml`]), the document,
//! unique names and the link tree ([`super::urdf_tree`]), finite numbers and joint limits
//! ([`super::urdf_values`]), then the walk of the base's subtree that builds frames, joints
//! and lumped bodies (this file).

use super::error::{JointRole, ModelError};
use super::model::{Body, Frame, FrameId, FrameParent, Joint, JointKind, RobotModel};
use super::raw_xml::{self, RawDocument};
use super::urdf_tree::{Names, Tree};
use super::urdf_values::{self, chain_limits};
use crate::spatial::{axis_rotation, rpy_matrix, Inertia, Pose};
use nalgebra::{Matrix3, Vector3};
use std::collections::{HashMap, HashSet};
use std::path::Path;

/// Overrides of some limits of one joint; `None` keeps the value of the description.
/// Units as in [`JointLimits`](super::JointLimits).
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
    pub(super) base: String,
    pub(super) tip: String,
    pub(super) locked: Vec<(String, f64)>,
    pub(super) overrides: Vec<(String, LimitOverride)>,
    pub(super) base_pose: Pose<f64>,
    pub(super) gravity: Vector3<f64>,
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
    raw_xml::check_present(file, &raw)?;
    let robot = urdf_rs::read_from_string(text).map_err(|e| parse_err(e.to_string()))?;
    let names = Names::of(file, &robot)?;
    urdf_values::check_document(file, &robot)?;
    urdf_values::check_options(file, options)?;
    let tree = Tree::of(file, &robot, &names)?;
    let (base, tip) = tree.base_and_tip(file, &robot, &names, (&options.base, &options.tip))?;
    let chain: HashSet<usize> = tree
        .chain(file, &robot, &names, (base, tip))?
        .into_iter()
        .collect();
    let joint_options = JointOptions::of(file, options, &names)?;
    let mut walk = Walk {
        file,
        robot: &robot,
        raw: &raw,
        names: &names,
        chain: &chain,
        options: &joint_options,
        frames: Vec::new(),
        joints: Vec::new(),
        bodies: Vec::new(),
    };
    walk.subtree(&tree, base)?;
    let Walk {
        frames,
        joints,
        bodies,
        ..
    } = walk;
    if joints.is_empty() {
        return Err(ModelError::NoMovingJoint {
            file: file.into(),
            base: options.base.clone(),
            tip: options.tip.clone(),
        });
    }
    let bodies = check_bodies(file, bodies)?;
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

/// The locked values and limit overrides of the options, by joint name (each a joint of the
/// document).
struct JointOptions<'o> {
    locked: HashMap<&'o str, f64>,
    overrides: HashMap<&'o str, LimitOverride>,
}

impl<'o> JointOptions<'o> {
    /// # Errors
    /// [`ModelError::UnknownJoint`].
    fn of(file: &str, options: &'o UrdfOptions, names: &Names<'_>) -> Result<Self, ModelError> {
        let unknown = |joint: &str, role: JointRole| ModelError::UnknownJoint {
            file: file.into(),
            joint: joint.to_string(),
            role,
        };
        let mut locked = HashMap::new();
        for (name, v) in &options.locked {
            if !names.joints.contains_key(name.as_str()) {
                return Err(unknown(name, JointRole::Locked));
            }
            locked.insert(name.as_str(), *v);
        }
        let mut overrides = HashMap::new();
        for (name, o) in &options.overrides {
            if !names.joints.contains_key(name.as_str()) {
                return Err(unknown(name, JointRole::LimitOverride));
            }
            overrides.insert(name.as_str(), *o);
        }
        Ok(Self { locked, overrides })
    }
}

/// A moving body being built: the body, whether one of its links has an `<inertial>`, and
/// the joint that moves it.
struct BodyInProgress {
    body: Body,
    has_inertial: bool,
    joint: String,
}

/// The walk of the base's subtree: frames, chain joints and bodies with lumped inertias.
struct Walk<'w> {
    file: &'w str,
    robot: &'w urdf_rs::Robot,
    raw: &'w RawDocument,
    names: &'w Names<'w>,
    chain: &'w HashSet<usize>,
    options: &'w JointOptions<'w>,
    frames: Vec<Frame>,
    joints: Vec<Joint>,
    bodies: Vec<BodyInProgress>,
}

/// A link to visit: its index, the frame it moves with and its placement in that frame.
type Visit = (usize, FrameParent, Pose<f64>);

impl Walk<'_> {
    /// Visits the subtree of link `base` depth first, children in document order.
    fn subtree(&mut self, tree: &Tree, base: usize) -> Result<(), ModelError> {
        let mut stack: Vec<Visit> = vec![(base, FrameParent::Base, Pose::identity())];
        while let Some((li, parent, placement)) = stack.pop() {
            self.link(li, parent, placement)?;
            // Push children in reverse so that they are visited in document order.
            for &ji in tree.child_joints[li].iter().rev() {
                stack.push(self.child(ji, parent, placement)?);
            }
        }
        Ok(())
    }

    /// Link `li`'s frame, and its inertia lumped into the body it moves with.
    fn link(
        &mut self,
        li: usize,
        parent: FrameParent,
        placement: Pose<f64>,
    ) -> Result<(), ModelError> {
        let link = &self.robot.links[li];
        self.frames.push(Frame {
            name: link.name.clone(),
            parent,
            placement,
        });
        if !self.raw.links.get(&link.name).is_some_and(|r| r.inertial) {
            return Ok(());
        }
        let inertia = link_inertia(link);
        inertia
            .check_physical(false)
            .map_err(|reason| ModelError::NonPhysicalInertia {
                file: self.file.into(),
                link: link.name.clone(),
                reason,
            })?;
        if let FrameParent::Body(b) = parent {
            let b = &mut self.bodies[b];
            b.body.inertia = b.body.inertia.add(&inertia.transformed(&placement));
            b.has_inertial = true;
            if b.body.link != link.name {
                b.body.lumped.push(link.name.clone());
            }
        }
        Ok(())
    }

    /// The child link of joint `ji` (of a link moving with `parent` at `placement`) to visit:
    /// a chain joint starts a new body, a fixed or locked joint moves its child rigidly.
    fn child(
        &mut self,
        ji: usize,
        parent: FrameParent,
        placement: Pose<f64>,
    ) -> Result<Visit, ModelError> {
        let j = &self.robot.joints[ji];
        let child = self.names.links[j.child.link.as_str()];
        let origin = origin_pose(&j.origin);
        let kind = match &j.joint_type {
            urdf_rs::JointType::Fixed => return Ok((child, parent, placement.compose(&origin))),
            t => movable_kind(t).ok_or_else(|| ModelError::UnsupportedJoint {
                file: self.file.into(),
                joint: j.name.clone(),
                kind: joint_type_name(t).into(),
            })?,
        };
        let axis_raw = Vector3::from(*j.axis.xyz);
        let norm = axis_raw.norm();
        if norm < 1e-12 {
            return Err(ModelError::BadAxis {
                file: self.file.into(),
                joint: j.name.clone(),
                axis: *j.axis.xyz,
            });
        }
        let axis = axis_raw / norm;
        let lock = self.options.locked.get(j.name.as_str()).copied();
        if !self.chain.contains(&ji) || lock.is_some() {
            let motion = joint_motion(kind, &axis, lock.unwrap_or(0.0));
            return Ok((child, parent, placement.compose(&origin).compose(&motion)));
        }
        let overrides = self.options.overrides.get(j.name.as_str());
        let limits = chain_limits(self.file, j, kind, self.raw, overrides)?;
        self.joints.push(Joint {
            name: j.name.clone(),
            kind,
            placement: placement.compose(&origin),
            axis,
            limits,
        });
        let b = self.bodies.len();
        self.bodies.push(BodyInProgress {
            body: Body {
                link: j.child.link.clone(),
                inertia: Inertia::zero(),
                lumped: vec![j.child.link.clone()],
            },
            has_inertial: false,
            joint: j.name.clone(),
        });
        Ok((child, FrameParent::Body(b), Pose::identity()))
    }
}

/// Every moving body has an `<inertial>` in one of its links, and a physical lumped inertia.
///
/// # Errors
/// [`ModelError::MissingInertial`], [`ModelError::NonPhysicalInertia`].
fn check_bodies(file: &str, bodies: Vec<BodyInProgress>) -> Result<Vec<Body>, ModelError> {
    for b in &bodies {
        let body = &b.body;
        if !b.has_inertial {
            return Err(ModelError::MissingInertial {
                file: file.into(),
                link: body.link.clone(),
                joint: b.joint.clone(),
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
    Ok(bodies.into_iter().map(|b| b.body).collect())
}
