//! The projected dynamics of a robot on a path: `τ(s) = m(s) s̈ + c(s) ṡ² + g(s)`.
//!
//! With `q̇ = q'(s) ṡ` and `q̈ = q''(s) ṡ² + q'(s) s̈`, the inverse dynamics
//! `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)` becomes linear in `(s̈, ṡ²)` with
//! `m = M(q) q'`, `c = M(q) q'' + C(q, q') q'`, `g = g(q)`, computed by three RNEA passes that
//! share one forward-kinematics pass:
//! `m = RNEA(q, 0, q', no gravity)`, `c = RNEA(q, q', q'', no gravity)`,
//! `g = RNEA(q, 0, 0, gravity)`.
//!
//! [`path_dynamics_at`] evaluates them at one `s` (any scalar); [`path_dynamics_on_grid`] fills
//! preallocated storage ([`PathDynamicsGrid`]) at many `s`, e.g. the interval midpoints
//! `s_k = (k + 1/2) / N` where the TOPP transcription evaluates torques.

use crate::algorithm::{rnea_passes, update_placements, AlgorithmError, Gravity, RobotData};
use crate::path::{GeometricPath, PathError, PathPoint};
use crate::robot::RobotModel;
use crate::scalar::Scalar;
use nalgebra::{DMatrix, DVector};
use thiserror::Error;

/// Why the projected dynamics could not be evaluated.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum DynamicsError {
    /// The robot algorithms rejected an input (sizes, workspace).
    #[error(transparent)]
    Algorithm(#[from] AlgorithmError),
    /// The path could not be evaluated (e.g. `s` outside `[0, 1]`).
    #[error(transparent)]
    Path(#[from] PathError),
    /// The path has another number of joints than the model.
    #[error("the path has {path} joints, the model has {model}")]
    PathSize {
        /// Joints of the path.
        path: usize,
        /// Joints of the model.
        model: usize,
    },
    /// The grid storage does not fit the model or holds a bad parameter.
    #[error("grid: {reason}")]
    Grid {
        /// What is wrong.
        reason: String,
    },
}

/// `m(s)`, `c(s)`, `g(s)` at one path parameter (each size `n`; N m or N per unit of `s̈`, of
/// `ṡ²`, and absolute).
#[derive(Clone, Debug, PartialEq)]
pub struct PathDynamics<S: Scalar> {
    /// `m = M(q) q'`.
    pub m: DVector<S>,
    /// `c = M(q) q'' + C(q, q') q'`.
    pub c: DVector<S>,
    /// `g = g(q)`.
    pub g: DVector<S>,
}

impl<S: Scalar> PathDynamics<S> {
    /// Zero storage for `n` joints.
    pub fn zeros(n: usize) -> Self {
        Self {
            m: DVector::zeros(n),
            c: DVector::zeros(n),
            g: DVector::zeros(n),
        }
    }

    /// The torques `τ = m a + c b + g` for `a = s̈` and `b = ṡ²`.
    pub fn torque(&self, a: S, b: S) -> DVector<S> {
        &self.m * a + &self.c * b + &self.g
    }
}

/// `m`, `c`, `g` from the joint-space point `q`, `q'`, `q''` (each size `n`), written into `out`.
///
/// # Errors
/// [`AlgorithmError`] if a vector (or `out`) has the wrong size or `data` belongs to another
/// model.
pub fn projected_dynamics_into<S: Scalar>(
    model: &RobotModel,
    data: &mut RobotData<S>,
    q: &[S],
    dq: &[S],
    ddq: &[S],
    out: &mut PathDynamics<S>,
) -> Result<(), AlgorithmError> {
    data.check_model(model)?;
    let n = model.dof();
    for (argument, got) in [
        ("q", q.len()),
        ("dq", dq.len()),
        ("ddq", ddq.len()),
        ("out.m", out.m.len()),
        ("out.c", out.c.len()),
        ("out.g", out.g.len()),
    ] {
        if got != n {
            return Err(AlgorithmError::Dimension {
                argument,
                expected: n,
                got,
            });
        }
    }
    update_placements(model, data, q);
    rnea_passes(model, data, None, Some(dq), Gravity::Zero);
    out.m.copy_from(&data.tau);
    rnea_passes(model, data, Some(dq), Some(ddq), Gravity::Zero);
    out.c.copy_from(&data.tau);
    rnea_passes(model, data, None, None, Gravity::Model);
    out.g.copy_from(&data.tau);
    Ok(())
}

/// As [`projected_dynamics_into`], in new storage.
///
/// # Errors
/// As [`projected_dynamics_into`].
pub fn projected_dynamics<S: Scalar>(
    model: &RobotModel,
    data: &mut RobotData<S>,
    q: &[S],
    dq: &[S],
    ddq: &[S],
) -> Result<PathDynamics<S>, AlgorithmError> {
    let mut out = PathDynamics::zeros(model.dof());
    projected_dynamics_into(model, data, q, dq, ddq, &mut out)?;
    Ok(out)
}

/// `m(s)`, `c(s)`, `g(s)` of `path` at `s ∈ [0, 1]` (any scalar: a dual `s` carries
/// derivatives through the path and the dynamics).
///
/// # Errors
/// [`DynamicsError::PathSize`], [`DynamicsError::Path`] (e.g. `s` outside `[0, 1]`),
/// [`DynamicsError::Algorithm`].
pub fn path_dynamics_at<S: Scalar, P: GeometricPath<S> + ?Sized>(
    model: &RobotModel,
    data: &mut RobotData<S>,
    path: &P,
    s: S,
) -> Result<PathDynamics<S>, DynamicsError> {
    if path.dof() != model.dof() {
        return Err(DynamicsError::PathSize {
            path: path.dof(),
            model: model.dof(),
        });
    }
    let p = path.evaluate(s)?;
    Ok(projected_dynamics(
        model,
        data,
        p.q.as_slice(),
        p.dq.as_slice(),
        p.ddq.as_slice(),
    )?)
}

/// Preallocated `m`, `c`, `g` on a grid of path parameters: column `k` of [`Self::m`],
/// [`Self::c`], [`Self::g`] (each n × K) belongs to `s_k` = [`Self::s`]`[k]`.
#[derive(Clone, Debug, PartialEq)]
pub struct PathDynamicsGrid {
    s: Vec<f64>,
    m: DMatrix<f64>,
    c: DMatrix<f64>,
    g: DMatrix<f64>,
    point: PathPoint<f64>,
    scratch: PathDynamics<f64>,
}

impl PathDynamicsGrid {
    /// Storage for `dof` joints at the parameters `s` (each finite, in `[0, 1]`).
    ///
    /// # Errors
    /// [`DynamicsError::Grid`] for a parameter outside `[0, 1]`.
    pub fn new(dof: usize, s: Vec<f64>) -> Result<Self, DynamicsError> {
        if let Some((k, v)) = s
            .iter()
            .enumerate()
            .find(|(_, v)| !(0.0..=1.0).contains(*v))
        {
            return Err(DynamicsError::Grid {
                reason: format!("s[{k}] = {v} is outside [0, 1]"),
            });
        }
        let k = s.len();
        Ok(Self {
            s,
            m: DMatrix::zeros(dof, k),
            c: DMatrix::zeros(dof, k),
            g: DMatrix::zeros(dof, k),
            point: PathPoint::zeros(dof),
            scratch: PathDynamics::zeros(dof),
        })
    }

    /// Storage at the midpoints `s_k = (k + 1/2) / intervals`, `k = 0 .. intervals - 1`, of the
    /// uniform grid with `intervals` intervals.
    pub fn midpoints(dof: usize, intervals: usize) -> Self {
        let s = (0..intervals)
            .map(|k| (k as f64 + 0.5) / intervals as f64)
            .collect();
        Self::new(dof, s).expect("midpoints lie in (0, 1)")
    }

    /// The parameters `s_k`.
    pub fn s(&self) -> &[f64] {
        &self.s
    }
    /// Number of grid points `K`.
    pub fn len(&self) -> usize {
        self.s.len()
    }
    /// Whether the grid has no point.
    pub fn is_empty(&self) -> bool {
        self.s.is_empty()
    }
    /// `m(s_k)` as columns (n × K).
    pub fn m(&self) -> &DMatrix<f64> {
        &self.m
    }
    /// `c(s_k)` as columns (n × K).
    pub fn c(&self) -> &DMatrix<f64> {
        &self.c
    }
    /// `g(s_k)` as columns (n × K).
    pub fn g(&self) -> &DMatrix<f64> {
        &self.g
    }
    /// The torques `m(s_k) a + c(s_k) b + g(s_k)` at grid point `k < K`.
    pub fn torque(&self, k: usize, a: f64, b: f64) -> DVector<f64> {
        self.m.column(k) * a + self.c.column(k) * b + self.g.column(k)
    }
}

/// Fills `grid` with `m`, `c`, `g` of `path` at every grid parameter; allocates nothing.
///
/// # Errors
/// [`DynamicsError::PathSize`], [`DynamicsError::Grid`] (storage for another number of
/// joints), [`DynamicsError::Path`], [`DynamicsError::Algorithm`].
pub fn path_dynamics_on_grid<P: GeometricPath<f64> + ?Sized>(
    model: &RobotModel,
    data: &mut RobotData<f64>,
    path: &P,
    grid: &mut PathDynamicsGrid,
) -> Result<(), DynamicsError> {
    let n = model.dof();
    if path.dof() != n {
        return Err(DynamicsError::PathSize {
            path: path.dof(),
            model: n,
        });
    }
    if grid.m.nrows() != n {
        return Err(DynamicsError::Grid {
            reason: format!(
                "the storage is for {} joints, the model has {n}",
                grid.m.nrows()
            ),
        });
    }
    for k in 0..grid.s.len() {
        path.evaluate_into(grid.s[k], &mut grid.point)?;
        projected_dynamics_into(
            model,
            data,
            grid.point.q.as_slice(),
            grid.point.dq.as_slice(),
            grid.point.ddq.as_slice(),
            &mut grid.scratch,
        )?;
        grid.m.set_column(k, &grid.scratch.m);
        grid.c.set_column(k, &grid.scratch.c);
        grid.g.set_column(k, &grid.scratch.g);
    }
    Ok(())
}
