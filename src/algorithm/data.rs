//! The workspace of the algorithms and their input errors.

use crate::robot::RobotModel;
use crate::scalar::Scalar;
use crate::spatial::{Inertia, Pose};
use nalgebra::{DMatrix, DVector, Dyn, OMatrix, Vector3, U6};
use thiserror::Error;

/// A wrong input of an algorithm: nothing was computed.
#[derive(Debug, Error, Clone, PartialEq, Eq)]
pub enum AlgorithmError {
    /// A vector has the wrong length.
    #[error("{argument} has length {got}, the model has {expected} joints")]
    Dimension {
        /// Which argument (`"q"`, `"v"`, `"a"`, ...).
        argument: &'static str,
        /// The number of joints of the model.
        expected: usize,
        /// The given length.
        got: usize,
    },
    /// The workspace was built for another model.
    #[error("the workspace was built for a model with {data} joints and {data_frames} frames, this model has {model} joints and {model_frames} frames; build it with RobotData::new(&model)")]
    WorkspaceMismatch {
        /// Joints of the workspace.
        data: usize,
        /// Frames of the workspace.
        data_frames: usize,
        /// Joints of the model.
        model: usize,
        /// Frames of the model.
        model_frames: usize,
    },
    /// A frame id that does not belong to the model.
    #[error("frame id {id} does not exist, the model has {count} frames")]
    UnknownFrame {
        /// The id.
        id: usize,
        /// Number of frames of the model.
        count: usize,
    },
}

/// Preallocated workspace of the algorithms for one model and one scalar type `S`.
///
/// Build it once with [`RobotData::new`] and pass it to every algorithm; it holds no result
/// that an algorithm reads from a previous call (every function recomputes from its inputs).
#[derive(Clone, Debug)]
pub struct RobotData<S: Scalar> {
    pub(crate) dof: usize,
    pub(crate) n_frames: usize,
    /// Body `i` in its parent (body `i - 1` or the base).
    pub(crate) local: Vec<Pose<S>>,
    /// Body `i` in the world.
    pub(crate) world: Vec<Pose<S>>,
    /// Every frame in the world.
    pub(crate) frames: Vec<Pose<S>>,
    /// Body spatial velocity (angular, linear at the body origin), body coordinates.
    pub(crate) omega: Vec<Vector3<S>>,
    pub(crate) vel: Vec<Vector3<S>>,
    /// Body spatial acceleration, body coordinates.
    pub(crate) acc_w: Vec<Vector3<S>>,
    pub(crate) acc_v: Vec<Vector3<S>>,
    /// Body spatial force (moment at the body origin, force), body coordinates.
    pub(crate) f_n: Vec<Vector3<S>>,
    pub(crate) f_f: Vec<Vector3<S>>,
    /// Composite inertias (CRBA).
    pub(crate) composite: Vec<Inertia<S>>,
    pub(crate) tau: DVector<S>,
    pub(crate) mass: DMatrix<S>,
    pub(crate) jacobian: OMatrix<S, U6, Dyn>,
    /// Lifted body inertias (so dual-number runs do not convert them at every call).
    pub(crate) inertias: Vec<Inertia<S>>,
}

impl<S: Scalar> RobotData<S> {
    /// Allocates the workspace for `model`.
    pub fn new(model: &RobotModel) -> Self {
        let n = model.dof();
        let z = vec![Vector3::zeros(); n];
        Self {
            dof: n,
            n_frames: model.frames().len(),
            local: vec![Pose::identity(); n],
            world: vec![Pose::identity(); n],
            frames: vec![Pose::identity(); model.frames().len()],
            omega: z.clone(),
            vel: z.clone(),
            acc_w: z.clone(),
            acc_v: z.clone(),
            f_n: z.clone(),
            f_f: z,
            composite: vec![Inertia::zero(); n],
            tau: DVector::zeros(n),
            mass: DMatrix::zeros(n, n),
            jacobian: OMatrix::<S, U6, Dyn>::zeros(n),
            inertias: model.bodies().iter().map(|b| b.inertia().cast()).collect(),
        }
    }

    /// Checks that this workspace belongs to `model`.
    pub(crate) fn check_model(&self, model: &RobotModel) -> Result<(), AlgorithmError> {
        if self.dof != model.dof() || self.n_frames != model.frames().len() {
            return Err(AlgorithmError::WorkspaceMismatch {
                data: self.dof,
                data_frames: self.n_frames,
                model: model.dof(),
                model_frames: model.frames().len(),
            });
        }
        Ok(())
    }
}

/// Checks the model/workspace pair and the length of every joint vector.
pub(crate) fn check_inputs<S: Scalar>(
    model: &RobotModel,
    data: &RobotData<S>,
    vectors: &[(&'static str, usize)],
) -> Result<(), AlgorithmError> {
    data.check_model(model)?;
    for &(argument, got) in vectors {
        if got != model.dof() {
            return Err(AlgorithmError::Dimension {
                argument,
                expected: model.dof(),
                got,
            });
        }
    }
    Ok(())
}
