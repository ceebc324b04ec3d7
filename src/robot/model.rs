//! The immutable robot model: a serial chain of movable joints with lumped rigid bodies.

use crate::spatial::{Inertia, Pose};
use nalgebra::{DVector, Vector3};

/// The kind of a movable joint of the chain.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis with position limits (rad).
    Revolute,
    /// Rotation about the axis without position limits (rad).
    Continuous,
    /// Translation along the axis (m).
    Prismatic,
}

/// Limits of one joint. Units: rad, rad/s, N m for rotational joints; m, m/s, N for prismatic
/// joints. Unlimited values are `±f64::INFINITY` (positions of continuous joints).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    /// Lower position limit.
    pub lower: f64,
    /// Upper position limit.
    pub upper: f64,
    /// Velocity limit (symmetric, `|q̇| <= velocity`).
    pub velocity: f64,
    /// Effort (torque or force) limit (symmetric, `|τ| <= effort`).
    pub effort: f64,
}

/// One movable joint of the chain. Joint `i` moves body `i` relative to body `i - 1` (or the
/// base for `i = 0`).
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    pub(crate) name: String,
    pub(crate) kind: JointKind,
    pub(crate) placement: Pose<f64>,
    pub(crate) axis: Vector3<f64>,
    pub(crate) limits: JointLimits,
}

impl Joint {
    /// The URDF joint name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The kind of motion.
    pub fn kind(&self) -> JointKind {
        self.kind
    }
    /// Placement of the joint frame in the parent body frame at `q = 0` (fixed joints and
    /// locked joints between the two bodies are folded into it). The joint frame is the frame
    /// of the child body.
    pub fn placement(&self) -> &Pose<f64> {
        &self.placement
    }
    /// The unit joint axis in the joint (child body) frame.
    pub fn axis(&self) -> &Vector3<f64> {
        &self.axis
    }
    /// Position, velocity and effort limits (after overrides).
    pub fn limits(&self) -> &JointLimits {
        &self.limits
    }
}

/// A moving rigid body: the link moved by a joint with everything rigidly attached to it
/// (children through fixed joints and subtrees behind locked joints), lumped into one inertia.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    pub(crate) link: String,
    pub(crate) inertia: Inertia<f64>,
    pub(crate) lumped: Vec<String>,
}

impl Body {
    /// The URDF link whose frame is the body frame.
    pub fn link(&self) -> &str {
        &self.link
    }
    /// The lumped inertia in the body frame.
    pub fn inertia(&self) -> &Inertia<f64> {
        &self.inertia
    }
    /// Every URDF link whose inertia was lumped into this body (the body link first).
    pub fn lumped_links(&self) -> &[String] {
        &self.lumped
    }
}

/// What a frame is attached to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameParent {
    /// The base link (fixed in the world).
    Base,
    /// Body `i` of the chain (moved by joint `i`).
    Body(usize),
}

/// A named frame rigidly attached to the base or to a body: every URDF link below the base
/// link has one, named like the link.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    pub(crate) name: String,
    pub(crate) parent: FrameParent,
    pub(crate) placement: Pose<f64>,
}

impl Frame {
    /// The frame (link) name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// What the frame is attached to.
    pub fn parent(&self) -> FrameParent {
        self.parent
    }
    /// Placement of the frame in its parent's frame (constant).
    pub fn placement(&self) -> &Pose<f64> {
        &self.placement
    }
}

/// Index of a frame in [`RobotModel::frames`]; obtain it with [`RobotModel::frame_id`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct FrameId(pub usize);

/// The constant description of a robot arm: a serial chain of `n` movable joints from a base
/// link (placed in the world by [`RobotModel::base_pose`]) to a tip link.
///
/// A `RobotModel` never changes after it is built; the algorithms in [`crate::algorithm`] take
/// it by reference together with a workspace ([`crate::algorithm::RobotData`]).
#[derive(Clone, Debug, PartialEq)]
pub struct RobotModel {
    pub(crate) name: String,
    pub(crate) source: String,
    pub(crate) base_link: String,
    pub(crate) tip_link: String,
    pub(crate) joints: Vec<Joint>,
    pub(crate) bodies: Vec<Body>,
    pub(crate) frames: Vec<Frame>,
    pub(crate) tip_frame: FrameId,
    pub(crate) base_pose: Pose<f64>,
    pub(crate) gravity: Vector3<f64>,
}

impl RobotModel {
    /// The robot name from the description.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The file the model was loaded from (`<string>` for text).
    pub fn source(&self) -> &str {
        &self.source
    }
    /// The base link (fixed in the world).
    pub fn base_link(&self) -> &str {
        &self.base_link
    }
    /// The tip link (last link of the chain).
    pub fn tip_link(&self) -> &str {
        &self.tip_link
    }
    /// Number of movable joints `n` (the size of `q`, `q̇`, `q̈` and `τ`).
    pub fn dof(&self) -> usize {
        self.joints.len()
    }
    /// The `n` movable joints, base to tip.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }
    /// The `n` moving bodies; body `i` is moved by joint `i`.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }
    /// Every named frame (one per URDF link below the base link, the base link first).
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }
    /// The frame of link `name`, if it is below the base link.
    pub fn frame_id(&self, name: &str) -> Option<FrameId> {
        self.frames.iter().position(|f| f.name == name).map(FrameId)
    }
    /// The frame with this id, if it exists.
    pub fn frame(&self, id: FrameId) -> Option<&Frame> {
        self.frames.get(id.0)
    }
    /// The frame of the tip link.
    pub fn tip_frame(&self) -> FrameId {
        self.tip_frame
    }
    /// Placement of the base link in the world.
    pub fn base_pose(&self) -> &Pose<f64> {
        &self.base_pose
    }
    /// Gravity acceleration in world coordinates (m/s², default `(0, 0, -9.81)`).
    pub fn gravity(&self) -> &Vector3<f64> {
        &self.gravity
    }
    /// The joint names, base to tip.
    pub fn joint_names(&self) -> Vec<&str> {
        self.joints.iter().map(|j| j.name.as_str()).collect()
    }
    /// Lower position limits (size `n`).
    pub fn lower_limits(&self) -> DVector<f64> {
        DVector::from_iterator(self.dof(), self.joints.iter().map(|j| j.limits.lower))
    }
    /// Upper position limits (size `n`).
    pub fn upper_limits(&self) -> DVector<f64> {
        DVector::from_iterator(self.dof(), self.joints.iter().map(|j| j.limits.upper))
    }
    /// Velocity limits (size `n`).
    pub fn velocity_limits(&self) -> DVector<f64> {
        DVector::from_iterator(self.dof(), self.joints.iter().map(|j| j.limits.velocity))
    }
    /// Effort limits (size `n`).
    pub fn effort_limits(&self) -> DVector<f64> {
        DVector::from_iterator(self.dof(), self.joints.iter().map(|j| j.limits.effort))
    }
}
