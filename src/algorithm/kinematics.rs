//! Forward kinematics of bodies and frames, and the frame Jacobian.

use super::data::{check_inputs, AlgorithmError, RobotData};
use crate::robot::{FrameId, FrameParent, JointKind, RobotModel};
use crate::scalar::Scalar;
use crate::spatial::{axis_rotation, lift3, Pose};
use nalgebra::{Dyn, OMatrix, Vector3, U6};

/// A frame at a constant offset from a named frame (e.g. a tool centre point or the origin of a
/// collision body): its world placement is `frame ∘ offset`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttachedFrame {
    /// The named frame it is attached to.
    pub frame: FrameId,
    /// Its placement in that frame.
    pub offset: Pose<f64>,
}

impl AttachedFrame {
    /// The named frame itself (identity offset).
    pub fn at(frame: FrameId) -> Self {
        Self {
            frame,
            offset: Pose::identity(),
        }
    }

    /// A frame at `offset` in `frame`.
    pub fn with_offset(frame: FrameId, offset: Pose<f64>) -> Self {
        Self { frame, offset }
    }
}

/// Fills `data.local` (body in parent) and `data.world` (body in world) for `q`; sizes checked
/// by the caller.
pub(crate) fn update_placements<S: Scalar>(model: &RobotModel, data: &mut RobotData<S>, q: &[S]) {
    debug_assert_eq!(q.len(), model.dof());
    let base: Pose<S> = model.base_pose().cast();
    for (i, joint) in model.joints().iter().enumerate() {
        let x: Pose<S> = joint.placement().cast();
        let local = match joint.kind() {
            JointKind::Revolute | JointKind::Continuous => Pose::new(
                x.rotation * axis_rotation(joint.axis(), q[i]),
                x.translation,
            ),
            JointKind::Prismatic => Pose::new(
                x.rotation,
                x.translation + x.rotation * lift3::<S>(joint.axis()) * q[i],
            ),
        };
        let parent = if i == 0 { base } else { data.world[i - 1] };
        data.world[i] = parent.compose(&local);
        data.local[i] = local;
    }
}

fn check_frame(model: &RobotModel, frame: FrameId) -> Result<(), AlgorithmError> {
    if frame.0 >= model.frames().len() {
        return Err(AlgorithmError::UnknownFrame {
            id: frame.0,
            count: model.frames().len(),
        });
    }
    Ok(())
}

/// World placement of a frame from the body placements already in `data.world`.
fn frame_world<S: Scalar>(
    model: &RobotModel,
    data: &RobotData<S>,
    frame: FrameId,
    offset: &Pose<f64>,
) -> Pose<S> {
    let f = &model.frames()[frame.0];
    let parent: Pose<S> = match f.parent() {
        FrameParent::Base => model.base_pose().cast(),
        FrameParent::Body(b) => data.world[b],
    };
    parent.compose(&f.placement().compose(offset).cast())
}

/// World placements of the `n` bodies at configuration `q` (size `n`, rad or m). Body `i` is
/// the frame of the link moved by joint `i`.
///
/// # Errors
/// [`AlgorithmError`] if `q` has the wrong size or `data` belongs to another model.
pub fn forward_kinematics<'d, S: Scalar>(
    model: &RobotModel,
    data: &'d mut RobotData<S>,
    q: &[S],
) -> Result<&'d [Pose<S>], AlgorithmError> {
    check_inputs(model, data, &[("q", q.len())])?;
    update_placements(model, data, q);
    Ok(&data.world)
}

/// World placements of every frame of [`RobotModel::frames`] (one per URDF link below the base)
/// at configuration `q` (size `n`).
///
/// # Errors
/// [`AlgorithmError`] if `q` has the wrong size or `data` belongs to another model.
pub fn frame_poses<'d, S: Scalar>(
    model: &RobotModel,
    data: &'d mut RobotData<S>,
    q: &[S],
) -> Result<&'d [Pose<S>], AlgorithmError> {
    check_inputs(model, data, &[("q", q.len())])?;
    update_placements(model, data, q);
    let identity = Pose::identity();
    for k in 0..model.frames().len() {
        data.frames[k] = frame_world(model, data, FrameId(k), &identity);
    }
    Ok(&data.frames)
}

/// World placement of one named frame at configuration `q` (size `n`).
///
/// # Errors
/// [`AlgorithmError`] for a wrong size, a foreign workspace or an unknown frame id.
pub fn frame_pose<S: Scalar>(
    model: &RobotModel,
    data: &mut RobotData<S>,
    q: &[S],
    frame: FrameId,
) -> Result<Pose<S>, AlgorithmError> {
    attached_frame_pose(model, data, q, &AttachedFrame::at(frame))
}

/// World placement of a frame at an offset from a named frame, at configuration `q` (size `n`).
///
/// # Errors
/// [`AlgorithmError`] for a wrong size, a foreign workspace or an unknown frame id.
pub fn attached_frame_pose<S: Scalar>(
    model: &RobotModel,
    data: &mut RobotData<S>,
    q: &[S],
    frame: &AttachedFrame,
) -> Result<Pose<S>, AlgorithmError> {
    check_inputs(model, data, &[("q", q.len())])?;
    check_frame(model, frame.frame)?;
    update_placements(model, data, q);
    Ok(frame_world(model, data, frame.frame, &frame.offset))
}

/// The 6×n Jacobian of `frame` at configuration `q`, world-aligned: for joint velocities `q̇`,
/// `J q̇ = (ṗ, ω)`, the linear velocity (m/s) of the frame origin (rows 0..3) and the angular
/// velocity (rad/s) of the frame (rows 3..6), both in world coordinates (Pinocchio's
/// `LOCAL_WORLD_ALIGNED`). Columns of joints that do not move the frame are zero.
///
/// # Errors
/// [`AlgorithmError`] for a wrong size, a foreign workspace or an unknown frame id.
pub fn frame_jacobian<'d, S: Scalar>(
    model: &RobotModel,
    data: &'d mut RobotData<S>,
    q: &[S],
    frame: &AttachedFrame,
) -> Result<&'d OMatrix<S, U6, Dyn>, AlgorithmError> {
    check_inputs(model, data, &[("q", q.len())])?;
    check_frame(model, frame.frame)?;
    update_placements(model, data, q);
    let p = frame_world(model, data, frame.frame, &frame.offset).translation;
    let last = match model.frames()[frame.frame.0].parent() {
        FrameParent::Base => 0,
        FrameParent::Body(b) => b + 1,
    };
    data.jacobian.fill(S::zero());
    for (i, joint) in model.joints().iter().enumerate().take(last) {
        let w = &data.world[i];
        let axis: Vector3<S> = w.rotation * lift3::<S>(joint.axis());
        let (lin, ang) = match joint.kind() {
            JointKind::Revolute | JointKind::Continuous => (axis.cross(&(p - w.translation)), axis),
            JointKind::Prismatic => (axis, Vector3::zeros()),
        };
        for r in 0..3 {
            data.jacobian[(r, i)] = lin[r];
            data.jacobian[(r + 3, i)] = ang[r];
        }
    }
    Ok(&data.jacobian)
}
