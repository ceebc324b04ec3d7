//! The lower level, for free-space work (like toppra's quick start): a robot, a joint path,
//! limits, `solve_free_space`, the check.

use std::path::PathBuf;

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use toppath::algorithm::{frame_pose, rnea, RobotData};

use toppath::algorithm::AttachedFrame;
use toppath::path::{
    CartesianPath, CartesianSettings, EndCondition, GeometricPath, JointLine, JointSpline,
    OrientationMode, Parametrisation,
};
use toppath::robot::{builtin, ModelError, RobotModel, UrdfOptions};
use toppath::solvers::clarabel::ClarabelOptions;
use toppath::spatial::Pose;
use toppath::topp::{
    controller_times, FreeSpaceBackend, FreeSpaceSettings, JointState, Limits, MotionEvaluator,
    ToppError,
};

use crate::{arrays, Infeasible, InvalidInput, NotCertified, SolverFailed};

/// The exception of a free-space error: bad input, a problem without solution, a solver
/// that cannot run.
pub(crate) fn topp_error(e: ToppError) -> PyErr {
    let message = e.to_string();
    match e {
        ToppError::InvalidSetting { .. } | ToppError::Evaluation { .. } | ToppError::Nlp(_) => {
            InvalidInput::new_err(message)
        }
        ToppError::BoundarySpeed { .. }
        | ToppError::GravityExceedsTorque { .. }
        | ToppError::PointInadmissible { .. }
        | ToppError::NotControllable { .. } => Infeasible::new_err(message),
        ToppError::NotSolved { .. } | ToppError::Solver(_) => SolverFailed::new_err(message),
    }
}

fn model_error(e: ModelError) -> PyErr {
    InvalidInput::new_err(e.to_string())
}

/// A finite 1-D array of length `n` (or any length when `n` is `None`), named in errors.
fn finite_vector(what: &str, values: &[f64], n: Option<usize>) -> PyResult<Vec<f64>> {
    if let Some(n) = n.filter(|&n| n != values.len()) {
        return Err(InvalidInput::new_err(format!(
            "{what}: {} values, expected {n} (one per joint)",
            values.len()
        )));
    }
    if let Some((i, v)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(InvalidInput::new_err(format!(
            "{what}[{i}] = {v}: must be a finite number"
        )));
    }
    Ok(values.to_vec())
}

/// A rigid placement from a 4×4 homogeneous transform (rotation block orthonormal within 1e-6,
/// last row `0 0 0 1`), named in errors.
fn pose(what: &str, matrix: &PyReadonlyArray2<'_, f64>) -> PyResult<Pose<f64>> {
    let m = matrix.as_array();
    if m.shape() != [4, 4] {
        return Err(InvalidInput::new_err(format!(
            "{what}: shape {:?}, expected a 4x4 homogeneous transform",
            m.shape()
        )));
    }
    if let Some(v) = m.iter().find(|v| !v.is_finite()) {
        return Err(InvalidInput::new_err(format!(
            "{what}: {v} is not a finite number"
        )));
    }
    let rotation = nalgebra::Matrix3::from_fn(|i, j| m[[i, j]]);
    let translation = nalgebra::Vector3::new(m[[0, 3]], m[[1, 3]], m[[2, 3]]);
    let orthonormal = (rotation.transpose() * rotation - nalgebra::Matrix3::identity()).norm();
    let last_row = [m[[3, 0]], m[[3, 1]], m[[3, 2]], m[[3, 3]]];
    if orthonormal > 1e-6 || rotation.determinant() < 0.0 || last_row != [0.0, 0.0, 0.0, 1.0] {
        return Err(InvalidInput::new_err(format!(
            "{what}: not a rigid transform (rotation block not orthonormal with determinant 1, or \
             last row not 0 0 0 1)"
        )));
    }
    Ok(Pose::new(rotation, translation))
}

/// A serial robot: kinematics, inertias and joint limits of a chain.
#[pyclass(frozen, module = "toppath")]
pub struct Robot {
    pub(crate) model: RobotModel,
}

#[pymethods]
impl Robot {
    /// The chain from link `base` (fixed in the world) to link `tip` of the URDF file `path`.
    #[staticmethod]
    fn from_urdf(py: Python<'_>, path: PathBuf, base: &str, tip: &str) -> PyResult<Self> {
        let options = UrdfOptions::new(base, tip);
        let model = py
            .allow_threads(|| RobotModel::from_urdf_file(&path, &options))
            .map_err(model_error)?;
        Ok(Self { model })
    }

    /// The built-in Franka Emika Panda (7 joints, `panda_link0` to `panda_link7`).
    #[staticmethod]
    fn panda() -> PyResult<Self> {
        Ok(Self {
            model: builtin::panda().map_err(model_error)?,
        })
    }

    /// The built-in UR5 (6 joints, `base_link` to `tool0`).
    #[staticmethod]
    fn ur5() -> PyResult<Self> {
        Ok(Self {
            model: builtin::ur5().map_err(model_error)?,
        })
    }

    /// The robot's name.
    #[getter]
    fn name(&self) -> &str {
        self.model.name()
    }

    /// Number of joints.
    #[getter]
    fn dof(&self) -> usize {
        self.model.dof()
    }

    /// Joint torques `tau = M(q) qdd + C(q, qd) qd + g(q)` (N m or N) by the recursive
    /// Newton–Euler algorithm, for `q`, `qd`, `qdd` (one value per joint each).
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray1<'_, f64>,
        qd: PyReadonlyArray1<'_, f64>,
        qdd: PyReadonlyArray1<'_, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let n = Some(self.model.dof());
        let q = finite_vector("q", q.as_slice()?, n)?;
        let qd = finite_vector("qd", qd.as_slice()?, n)?;
        let qdd = finite_vector("qdd", qdd.as_slice()?, n)?;
        let mut data = RobotData::new(&self.model);
        let tau = rnea(&self.model, &mut data, &q, &qd, &qdd)
            .map_err(|e| InvalidInput::new_err(e.to_string()))?;
        Ok(tau.as_slice().to_vec().into_pyarray(py))
    }

    /// The world placement of frame `frame` (a link or joint frame) at configuration `q`: a
    /// 4×4 homogeneous transform (m).
    fn frame_pose<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray1<'_, f64>,
        frame: &str,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = finite_vector("q", q.as_slice()?, Some(self.model.dof()))?;
        let id = self.model.frame_id(frame).ok_or_else(|| {
            InvalidInput::new_err(format!(
                "frame = {frame:?}: robot '{}' has no such frame",
                self.model.name()
            ))
        })?;
        let mut data = RobotData::new(&self.model);
        let p = frame_pose(&self.model, &mut data, &q, id)
            .map_err(|e| InvalidInput::new_err(e.to_string()))?;
        let mut m = Array2::<f64>::eye(4);
        for i in 0..3 {
            for j in 0..3 {
                m[[i, j]] = p.rotation[(i, j)];
            }
            m[[i, 3]] = p.translation[i];
        }
        Ok(m.into_pyarray(py))
    }

    /// The joint names, base to tip.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.model
            .joint_names()
            .into_iter()
            .map(str::to_string)
            .collect()
    }
}

/// A geometric path in joint space, `s` in `[0, 1]`.
#[pyclass(frozen, module = "toppath")]
pub struct JointPath {
    path: PathKind,
}

enum PathKind {
    Line(JointLine),
    Spline(JointSpline),
    Cartesian(CartesianPath),
}

impl JointPath {
    pub(crate) fn geometric(&self) -> &dyn GeometricPath {
        match &self.path {
            PathKind::Line(p) => p,
            PathKind::Spline(p) => p,
            PathKind::Cartesian(p) => p,
        }
    }
}

#[pymethods]
impl JointPath {
    /// The straight line from `start` to `end` (rad or m, one value per joint).
    #[staticmethod]
    fn line(start: PyReadonlyArray1<'_, f64>, end: PyReadonlyArray1<'_, f64>) -> PyResult<Self> {
        let start = finite_vector("start", start.as_slice()?, None)?;
        let end = finite_vector("end", end.as_slice()?, Some(start.len()))?;
        let line = JointLine::new(&start, &end)
            .map_err(|e| InvalidInput::new_err(format!("joint line: {e}")))?;
        Ok(Self {
            path: PathKind::Line(line),
        })
    }

    /// The C² cubic spline through `waypoints` (shape (waypoints, dof), at least 2), knots by
    /// chord length, natural ends.
    #[staticmethod]
    fn spline(waypoints: PyReadonlyArray2<'_, f64>) -> PyResult<Self> {
        let array = waypoints.as_array();
        let points = array
            .rows()
            .into_iter()
            .enumerate()
            .map(|(i, row)| {
                let values: Vec<f64> = row.iter().copied().collect();
                finite_vector(&format!("waypoints[{i}]"), &values, None)
                    .map(nalgebra::DVector::from_vec)
            })
            .collect::<PyResult<Vec<_>>>()?;
        let spline =
            JointSpline::through(&points, Parametrisation::ChordLength, EndCondition::Natural)
                .map_err(|e| InvalidInput::new_err(format!("joint spline: {e}")))?;
        Ok(Self {
            path: PathKind::Spline(spline),
        })
    }

    /// The straight line of frame `frame` of `robot` (a link or joint frame, with an optional
    /// `offset`, a 4×4 homogeneous transform in that frame) between the world placements
    /// `start` and `end` (4×4 homogeneous transforms; m), through inverse kinematics from the
    /// configuration `seed`. `orientation` is `"interpolated"` (slerp from start to end, the
    /// default) or `"fixed"` (the start's throughout). The joint path is a spline refined until
    /// it stays within 1e-7 m and rad of the line.
    #[staticmethod]
    #[pyo3(signature = (robot, frame, start, end, seed, orientation = "interpolated", offset = None))]
    #[allow(clippy::too_many_arguments)] // the Python signature, with defaults
    fn cartesian_line(
        py: Python<'_>,
        robot: &Robot,
        frame: &str,
        start: PyReadonlyArray2<'_, f64>,
        end: PyReadonlyArray2<'_, f64>,
        seed: PyReadonlyArray1<'_, f64>,
        orientation: &str,
        offset: Option<PyReadonlyArray2<'_, f64>>,
    ) -> PyResult<Self> {
        let model = &robot.model;
        let id = model.frame_id(frame).ok_or_else(|| {
            InvalidInput::new_err(format!(
                "frame = {frame:?}: robot '{}' has no such frame",
                model.name()
            ))
        })?;
        let attached = match offset {
            Some(offset) => AttachedFrame::with_offset(id, pose("offset", &offset)?),
            None => AttachedFrame::at(id),
        };
        let (start, end) = (pose("start", &start)?, pose("end", &end)?);
        let seed = finite_vector("seed", seed.as_slice()?, Some(model.dof()))?;
        let mode = match orientation {
            "interpolated" => OrientationMode::Interpolated,
            "fixed" => OrientationMode::Fixed,
            other => {
                return Err(InvalidInput::new_err(format!(
                    "orientation = {other:?}: use \"interpolated\" or \"fixed\""
                )))
            }
        };
        let settings = CartesianSettings::default();
        let path = py
            .allow_threads(|| {
                CartesianPath::line(model, &attached, &start, &end, mode, &seed, &settings)
            })
            .map_err(|e| InvalidInput::new_err(format!("cartesian line: {e}")))?;
        Ok(Self {
            path: PathKind::Cartesian(path),
        })
    }

    /// Number of joints.
    #[getter]
    fn dof(&self) -> usize {
        self.geometric().dof()
    }

    /// `[0, 1]`, the range of `s` (as toppra's geometric paths give it).
    #[getter]
    fn path_interval<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec![0.0, 1.0].into_pyarray(py)
    }

    /// No waypoints to report (toppra's geometric-path interface).
    #[getter]
    fn waypoints(&self) -> Option<Vec<f64>> {
        None
    }

    /// `q` at `s`: `self(s, 0)` (toppra's `eval`).
    fn eval<'py>(&self, py: Python<'py>, s: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.__call__(py, s, 0)
    }

    /// `q'` at `s`: `self(s, 1)` (toppra's `evald`).
    fn evald<'py>(&self, py: Python<'py>, s: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.__call__(py, s, 1)
    }

    /// `q''` at `s`: `self(s, 2)` (toppra's `evaldd`).
    fn evaldd<'py>(&self, py: Python<'py>, s: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.__call__(py, s, 2)
    }

    /// `q(s)` (`order` 0), `q'(s)` (1) or `q''(s)` (2) at `s` (a number: shape (dof,)) or at
    /// each of `s` (an array: shape (len, dof)), as toppra's geometric paths are called, so
    /// that toppra can take this path as it is.
    #[pyo3(signature = (s, order = 0))]
    fn __call__<'py>(
        &self,
        py: Python<'py>,
        s: &Bound<'py, PyAny>,
        order: usize,
    ) -> PyResult<Bound<'py, PyAny>> {
        if order > 2 {
            return Err(InvalidInput::new_err(format!(
                "order = {order}: the path gives q (0), q' (1) and q'' (2)"
            )));
        }
        let path = self.geometric();
        let dof = path.dof();
        let mut point = toppath::path::PathPoint::zeros(dof);
        let mut evaluate = |s: f64| -> PyResult<Vec<f64>> {
            path.evaluate_into(s, &mut point)
                .map_err(|e| InvalidInput::new_err(format!("s = {s}: {e}")))?;
            let v = [&point.q, &point.dq, &point.ddq][order];
            Ok(v.as_slice().to_vec())
        };
        if let Ok(s) = s.extract::<f64>() {
            return Ok(evaluate(s)?.into_pyarray(py).into_any());
        }
        let values: PyReadonlyArray1<'_, f64> = s.extract()?;
        let values = values.as_array();
        let mut data = Vec::with_capacity(values.len() * dof);
        for &s in values.iter() {
            data.extend(evaluate(s)?);
        }
        let array = Array2::from_shape_vec((values.len(), dof), data)
            .map_err(|e| InvalidInput::new_err(format!("path values: {e}")))?;
        Ok(array.into_pyarray(py).into_any())
    }
}

/// Joint limits: torques (N m or N), velocities (rad/s or m/s), optional accelerations.
#[pyclass(name = "Limits", module = "toppath")]
#[derive(Clone)]
pub struct RobotLimits {
    pub(crate) limits: Limits,
}

#[pymethods]
impl RobotLimits {
    /// The limits of the robot's description, with optional overrides: `torque` (symmetric,
    /// `±torque`), `velocity`, `acceleration` (symmetric), each one value per joint.
    #[staticmethod]
    #[pyo3(signature = (robot, torque = None, velocity = None, acceleration = None))]
    fn from_robot(
        robot: &Robot,
        torque: Option<PyReadonlyArray1<'_, f64>>,
        velocity: Option<PyReadonlyArray1<'_, f64>>,
        acceleration: Option<PyReadonlyArray1<'_, f64>>,
    ) -> PyResult<Self> {
        let dof = robot.model.dof();
        let mut limits = Limits::from_model(&robot.model);
        if let Some(torque) = torque {
            let torque = finite_vector("torque", torque.as_slice()?, Some(dof))?;
            limits.torque_lower = torque.iter().map(|t| -t).collect();
            limits.torque_upper = torque;
        }
        if let Some(velocity) = velocity {
            limits.velocity = finite_vector("velocity", velocity.as_slice()?, Some(dof))?;
        }
        if let Some(acceleration) = acceleration {
            let a = finite_vector("acceleration", acceleration.as_slice()?, Some(dof))?;
            limits = limits.with_acceleration(&a);
        }
        limits.validate(dof).map_err(topp_error)?;
        Ok(Self { limits })
    }

    /// Upper torque limits (N m or N).
    #[getter]
    fn torque(&self) -> Vec<f64> {
        self.limits.torque_upper.clone()
    }

    /// Velocity limits (rad/s or m/s).
    #[getter]
    fn velocity(&self) -> Vec<f64> {
        self.limits.velocity.clone()
    }
}

/// A solved free-space problem (5): the time-optimal motion along the path within the limits.
#[pyclass(frozen, module = "toppath")]
pub struct FreeSpaceResult {
    model: RobotModel,
    path: Py<JointPath>,
    solution: toppath::topp::FreeSpaceSolution,
}

#[pymethods]
impl FreeSpaceResult {
    /// Motion time `T` (s).
    #[getter]
    fn duration(&self) -> f64 {
        self.solution.duration
    }

    /// The solver's status, e.g. `"Optimal"`.
    #[getter]
    fn status(&self) -> String {
        format!("{:?}", self.solution.status)
    }

    /// The backend that solved it: `"reachability"`, `"ipopt"` or `"clarabel"`.
    #[getter]
    fn backend(&self) -> &str {
        self.solution.backend
    }

    /// Solver iterations (0 for the reachability passes).
    #[getter]
    fn iterations(&self) -> usize {
        self.solution.iterations
    }

    /// Wall time of the solve in Rust (s): preparing the problem, the backend, the check.
    #[getter]
    fn total_seconds(&self) -> f64 {
        self.solution.total_seconds
    }

    /// `True` when the independent check (1 kHz and 10 samples per interval) finds every limit
    /// kept within the tolerance.
    #[getter]
    fn certified(&self) -> bool {
        self.solution.is_certified()
    }

    /// The check: the largest relative excess of each limit kind (negative: margin left).
    fn check<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = &self.solution.check;
        let dict = PyDict::new(py);
        dict.set_item("torque", c.torque.relative_excess)?;
        dict.set_item("velocity", c.velocity.relative_excess)?;
        if let Some(a) = &c.acceleration {
            dict.set_item("acceleration", a.relative_excess)?;
        }
        dict.set_item("max_violation", c.max_violation())?;
        Ok(dict)
    }

    /// Grid nodes `s` and `b = sdot²` at them: a dict of two arrays of `N + 1` values.
    fn grid<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        dict.set_item("s", self.solution.timing.s.clone().into_pyarray(py))?;
        dict.set_item("b", self.solution.timing.b.clone().into_pyarray(py))?;
        dict.set_item("t", self.solution.timing.t.clone().into_pyarray(py))?;
        Ok(dict)
    }

    /// The certified motion sampled at `rate_hz` (Hz), as `RobotResult.sample`; raises
    /// `NotCertified` when the check finds a limit exceeded.
    fn sample<'py>(&self, py: Python<'py>, rate_hz: f64) -> PyResult<Bound<'py, PyDict>> {
        if !self.solution.is_certified() {
            return Err(NotCertified::new_err(format!(
                "the motion exceeds a limit by {:.3e} (relative) on the check's grid; it is not \
                 handed out as a result (sample_uncertified gives it for inspection)",
                self.solution.check.max_violation()
            )));
        }
        self.sample_uncertified(py, rate_hz)
    }

    /// As `sample`, for a motion that is not certified too (for inspection).
    fn sample_uncertified<'py>(
        &self,
        py: Python<'py>,
        rate_hz: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        if !(rate_hz.is_finite() && rate_hz > 0.0) {
            return Err(InvalidInput::new_err(format!(
                "rate_hz = {rate_hz}: must be a positive number"
            )));
        }
        let path = self.path.get();
        let states = py.allow_threads(|| -> Result<Vec<JointState>, ToppError> {
            let mut evaluator = MotionEvaluator::new(&self.model, path.geometric());
            let timing = &self.solution.timing;
            controller_times(timing.duration(), rate_hz)
                .into_iter()
                .map(|t| evaluator.joint_state(timing.state_at(t)))
                .collect()
        });
        arrays(py, &states.map_err(topp_error)?, self.model.dof())
    }
}

/// Solves the free-space problem (5) of `robot` along `path` within `limits` on `intervals`
/// uniform intervals with `backend` (`"reachability"`, the default, `"ipopt"` or
/// `"clarabel"`), from rest to rest unless `start_speed`/`end_speed` (1/s) say otherwise, with
/// the iterative backends stopped after `max_iterations` (their default otherwise). The GIL is
/// released meanwhile. Raises `InvalidInput`, `Infeasible` (e.g. gravity needs more torque than
/// a joint has) or `SolverFailed` (the backend ended without a solution).
#[pyfunction]
#[pyo3(signature = (robot, path, limits, intervals = 100, backend = "reachability", start_speed = 0.0, end_speed = 0.0, max_iterations = None))]
#[allow(clippy::too_many_arguments)] // the Python signature, with defaults
pub fn solve_free_space(
    py: Python<'_>,
    robot: &Robot,
    path: Py<JointPath>,
    limits: &RobotLimits,
    intervals: usize,
    backend: &str,
    start_speed: f64,
    end_speed: f64,
    max_iterations: Option<u32>,
) -> PyResult<FreeSpaceResult> {
    let backend = backend_of(backend, max_iterations)?;
    if robot.model.dof() != path.get().geometric().dof() {
        return Err(InvalidInput::new_err(format!(
            "the path has {} joints, robot '{}' has {}",
            path.get().geometric().dof(),
            robot.model.name(),
            robot.model.dof()
        )));
    }
    let settings = FreeSpaceSettings {
        start_speed,
        end_speed,
        ..FreeSpaceSettings::with_intervals(intervals).with_backend(backend)
    };
    let geometric = path.get();
    let solution = py
        .allow_threads(|| {
            toppath::topp::solve_free_space(
                &robot.model,
                geometric.geometric(),
                &limits.limits,
                &settings,
            )
        })
        .map_err(topp_error)?;
    if !solution.status.is_success() {
        return Err(SolverFailed::new_err(format!(
            "the {} backend ended without a solution ({:?}) after {} iterations; raise \
             max_iterations or use another backend",
            solution.backend, solution.status, solution.iterations
        )));
    }
    Ok(FreeSpaceResult {
        model: robot.model.clone(),
        path,
        solution,
    })
}

/// The backend named `name`, with an iteration limit for the iterative ones.
fn backend_of(name: &str, max_iterations: Option<u32>) -> PyResult<FreeSpaceBackend> {
    match (name, max_iterations) {
        ("reachability", None) => Ok(FreeSpaceBackend::Reachability),
        ("reachability", Some(_)) => Err(InvalidInput::new_err(
            "max_iterations: the reachability backend does not iterate (two passes); give it \
             for \"ipopt\" or \"clarabel\"",
        )),
        ("ipopt", limit) => {
            let mut backend = FreeSpaceBackend::ipopt();
            if let (Some(options), Some(limit)) = (backend.ipopt_options_mut(), limit) {
                options.max_iterations = limit as usize;
            }
            Ok(backend)
        }
        ("clarabel", limit) => {
            let mut options = ClarabelOptions::default();
            if let Some(limit) = limit {
                options.max_iterations = limit;
            }
            Ok(FreeSpaceBackend::Clarabel(options))
        }
        (other, _) => Err(InvalidInput::new_err(format!(
            "backend = {other:?}: use \"reachability\", \"ipopt\" or \"clarabel\""
        ))),
    }
}
