//! Collision bodies: robot bodies (unions of convex polyhedra attached to a robot frame) and
//! obstacles (unions of convex polyhedra with a motion in time).

use std::sync::Arc;

use super::error::GeometryError;
use super::motion::Motion;
use super::polyhedron::ConvexPolyhedron;
use crate::algorithm::{attached_frame_pose, AlgorithmError, AttachedFrame, RobotData};
use crate::robot::RobotModel;
use crate::scalar::Scalar;
use crate::spatial::Pose;

/// A named union of convex polyhedra rigidly attached to a robot frame.
///
/// The parts are given in the coordinates of the attached frame (the named frame composed with
/// the offset), so the world placement of part `j` at configuration `q` is
/// [`RobotBody::pose`]`(q)` and its world H-form is
/// [`ConvexPolyhedron::world_halfspaces`] at that pose.
#[derive(Clone, Debug)]
pub struct RobotBody {
    name: String,
    frame: AttachedFrame,
    parts: Vec<ConvexPolyhedron>,
}

impl RobotBody {
    /// A body on `frame` (a frame id and an offset pose) made of `parts`.
    ///
    /// # Errors
    /// [`GeometryError::NoParts`] for an empty union.
    pub fn new(
        name: &str,
        frame: AttachedFrame,
        parts: Vec<ConvexPolyhedron>,
    ) -> Result<Self, GeometryError> {
        if parts.is_empty() {
            return Err(GeometryError::NoParts {
                what: "robot body",
                name: name.into(),
            });
        }
        Ok(Self {
            name: name.into(),
            frame,
            parts,
        })
    }

    /// A body on the model frame named `frame_name` (a link or a fixed frame) at `offset` in
    /// it.
    ///
    /// # Errors
    /// [`GeometryError::UnknownFrame`] if the model has no such frame;
    /// [`GeometryError::NoParts`] for an empty union.
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector3;
    /// use toppath::geometry::{ConvexPolyhedron, RobotBody};
    /// use toppath::spatial::Pose;
    /// let panda = toppath::robot::builtin::panda().unwrap();
    /// let tube = ConvexPolyhedron::tube(Vector3::zeros(), Vector3::new(0.0, 0.0, 0.2), 0.05, 8)
    ///     .unwrap();
    /// let body = RobotBody::on_frame(&panda, "end effector", "panda_link7", Pose::identity(),
    ///                                vec![tube]).unwrap();
    /// assert_eq!(body.parts()[0].num_faces(), 10);
    /// ```
    pub fn on_frame(
        model: &RobotModel,
        name: &str,
        frame_name: &str,
        offset: Pose<f64>,
        parts: Vec<ConvexPolyhedron>,
    ) -> Result<Self, GeometryError> {
        let id = model
            .frame_id(frame_name)
            .ok_or_else(|| GeometryError::UnknownFrame {
                body: name.into(),
                frame: frame_name.into(),
            })?;
        Self::new(name, AttachedFrame::with_offset(id, offset), parts)
    }

    /// The body's name (for diagnostics).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The frame the parts are expressed in.
    pub fn frame(&self) -> &AttachedFrame {
        &self.frame
    }

    /// The convex parts, in the attached frame.
    pub fn parts(&self) -> &[ConvexPolyhedron] {
        &self.parts
    }

    /// World placement of the attached frame at configuration `q` (size `n`), by forward
    /// kinematics.
    ///
    /// # Errors
    /// [`AlgorithmError`] for a wrong size of `q` or a workspace of another model.
    pub fn pose<S: Scalar>(
        &self,
        model: &RobotModel,
        data: &mut RobotData<S>,
        q: &[S],
    ) -> Result<Pose<S>, AlgorithmError> {
        attached_frame_pose(model, data, q, &self.frame)
    }
}

/// A named union of convex polyhedra (in the obstacle frame) moving with a [`Motion`].
#[derive(Clone, Debug)]
pub struct Obstacle {
    name: String,
    parts: Vec<ConvexPolyhedron>,
    /// Shared: every constraint of problem (13) on this obstacle holds it, and a sampled
    /// motion (another robot's link at the controller rate) is thousands of poses.
    motion: Arc<Motion>,
}

impl Obstacle {
    /// An obstacle made of `parts` (in its own frame) whose frame follows `motion`.
    ///
    /// # Errors
    /// [`GeometryError::NoParts`] for an empty union.
    pub fn new(
        name: &str,
        parts: Vec<ConvexPolyhedron>,
        motion: Motion,
    ) -> Result<Self, GeometryError> {
        if parts.is_empty() {
            return Err(GeometryError::NoParts {
                what: "obstacle",
                name: name.into(),
            });
        }
        Ok(Self {
            name: name.into(),
            parts,
            motion: Arc::new(motion),
        })
    }

    /// The obstacle's name (for diagnostics).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The convex parts, in the obstacle frame.
    pub fn parts(&self) -> &[ConvexPolyhedron] {
        &self.parts
    }

    /// The motion of the obstacle frame.
    pub fn motion(&self) -> &Motion {
        &self.motion
    }

    /// The motion of the obstacle frame, shared (no copy).
    pub fn shared_motion(&self) -> Arc<Motion> {
        Arc::clone(&self.motion)
    }

    /// The same obstacle following `motion` instead (e.g. an updated estimate).
    pub fn with_motion(&self, motion: Motion) -> Obstacle {
        Obstacle {
            name: self.name.clone(),
            parts: self.parts.clone(),
            motion: Arc::new(motion),
        }
    }

    /// World placement of the obstacle frame at time `t` (s); see [`Motion::pose_at`].
    pub fn pose_at<S: Scalar>(&self, t: S) -> Pose<S> {
        self.motion.pose_at(t)
    }
}
