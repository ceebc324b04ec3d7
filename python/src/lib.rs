//! Python bindings of toppath: `toppath._toppath`, re-exported by `python/toppath/__init__.py`.
//!
//! Scenarios (`Scenario.from_file`, `from_string`, option setters, `solve`) and their results
//! (`status`, `duration`, `iterations`, `min_clearance`, `result_json`, `sample(rate_hz)` as
//! NumPy arrays). Every error of the Rust API becomes an exception of one class per cause, with
//! the same message (file:line for scenario errors). Solves release the GIL: solves from several
//! Python threads run as the Rust API runs them (Ipopt solves take turns process-wide).

mod free_space;

use std::path::PathBuf;
use std::sync::Arc;

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use toppath::nlp::SolveStatus;
use toppath::scenario::{
    self, ErrorClass, RobotStatus, SampleError, ScenarioError, UncertifiedMotions,
};
use toppath::solvers::clarabel::ClarabelOptions;
use toppath::topp::{FreeSpaceBackend, JointState};

create_exception!(
    _toppath,
    Error,
    PyException,
    "Base class of every toppath error."
);
create_exception!(
    _toppath,
    InvalidInput,
    Error,
    "A scenario file or value is unreadable, malformed or inconsistent (the message names the \
     file, line and field)."
);
create_exception!(
    _toppath,
    Infeasible,
    Error,
    "The problem has no solution, found before any solve (e.g. gravity needs more torque than \
     a joint has)."
);
create_exception!(_toppath, SolverFailed, Error, "A solver could not run.");
create_exception!(
    _toppath,
    OutputError,
    Error,
    "An output could not be made or written."
);
create_exception!(
    _toppath,
    NotCertified,
    Error,
    "A motion that is not certified was asked for as a result (use sample_uncertified to \
     inspect it)."
);

/// The exception of a scenario error: its class, its message.
fn scenario_error(e: ScenarioError) -> PyErr {
    let message = e.to_string();
    match e.class() {
        ErrorClass::Input => InvalidInput::new_err(message),
        ErrorClass::Infeasible => Infeasible::new_err(message),
        ErrorClass::Solver => SolverFailed::new_err(message),
        ErrorClass::Output => OutputError::new_err(message),
    }
}

fn sample_error(e: SampleError) -> PyErr {
    match e {
        SampleError::NotCertified { .. } | SampleError::NoMotion { .. } => {
            NotCertified::new_err(e.to_string())
        }
        SampleError::Evaluation(e) => free_space::topp_error(e),
    }
}

/// How the solve of one robot ended.
#[pyclass(eq, eq_int, frozen, module = "toppath")]
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// Solved, and the independent fine-grid check certifies every limit and clearance.
    Certified,
    /// Solved, but a limit or clearance falls short on the fine grid, or no certified motion
    /// was found.
    NotCertified,
    /// Proven: no motion avoids an obstacle (the message states the proof).
    CannotBeAvoided,
    /// The solver ended without a solution (`RobotResult.solver_status` says how).
    SolverFailed,
    /// Not solved: a robot whose motion it must avoid was not certified.
    Skipped,
}

#[pymethods]
impl Status {
    /// The status's name, e.g. `"Certified"` (as in `result.json`).
    #[getter]
    fn name(&self) -> &'static str {
        match self {
            Status::Certified => "Certified",
            Status::NotCertified => "NotCertified",
            Status::CannotBeAvoided => "CannotBeAvoided",
            Status::SolverFailed => "SolverFailed",
            Status::Skipped => "Skipped",
        }
    }

    fn __str__(&self) -> &'static str {
        self.name()
    }
}

impl From<RobotStatus> for Status {
    fn from(status: RobotStatus) -> Self {
        match status {
            RobotStatus::Certified => Status::Certified,
            RobotStatus::NotCertified => Status::NotCertified,
            RobotStatus::CannotBeAvoided => Status::CannotBeAvoided,
            RobotStatus::SolverFailed(_) => Status::SolverFailed,
            RobotStatus::Skipped => Status::Skipped,
        }
    }
}

/// A validated scenario: robots, paths, limits, obstacles and settings.
#[pyclass(module = "toppath")]
pub struct Scenario {
    inner: scenario::Scenario,
}

#[pymethods]
impl Scenario {
    /// Reads and validates the scenario file at `path` (TOML; relative paths inside it are
    /// relative to its folder). Raises `InvalidInput` naming the file, line and field.
    #[staticmethod]
    fn from_file(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let inner = py
            .allow_threads(|| scenario::Scenario::from_path(&path))
            .map_err(scenario_error)?;
        Ok(Self { inner })
    }

    /// Validates scenario `text`; relative file names in it are relative to `base_dir` (default
    /// the working directory) and errors name `file_label`.
    #[staticmethod]
    #[pyo3(signature = (text, base_dir = None, file_label = "<string>"))]
    fn from_string(
        py: Python<'_>,
        text: &str,
        base_dir: Option<PathBuf>,
        file_label: &str,
    ) -> PyResult<Self> {
        let base = base_dir.unwrap_or_else(|| PathBuf::from("."));
        let inner = py
            .allow_threads(|| scenario::Scenario::from_str(text, &base, file_label))
            .map_err(scenario_error)?;
        Ok(Self { inner })
    }

    /// The scenario's name.
    #[getter]
    fn name(&self) -> &str {
        self.inner.name()
    }

    /// The robots' names, in file order.
    #[getter]
    fn robots(&self) -> Vec<String> {
        self.inner
            .robots()
            .iter()
            .map(|r| r.name().to_string())
            .collect()
    }

    /// Sets the number of grid intervals `N` of every robot (`problem.intervals`).
    fn set_intervals(&mut self, intervals: usize) -> PyResult<()> {
        self.inner.set_intervals(intervals).map_err(scenario_error)
    }

    /// Sets the clearance `eps` of every pair (m, `problem.eps`).
    fn set_eps(&mut self, eps: f64) -> PyResult<()> {
        self.inner.set_eps(eps).map_err(scenario_error)
    }

    /// Sets the time weight `gamma_t` (`problem.gamma_t`).
    fn set_gamma_t(&mut self, gamma_t: f64) -> PyResult<()> {
        self.inner.set_gamma_t(gamma_t).map_err(scenario_error)
    }

    /// Sets the energy weight `gamma_e` (`problem.gamma_e`).
    fn set_gamma_e(&mut self, gamma_e: f64) -> PyResult<()> {
        self.inner.set_gamma_e(gamma_e).map_err(scenario_error)
    }

    /// Sets the iteration limit of every solve (`solver.max_iterations`).
    fn set_max_iterations(&mut self, max_iterations: usize) -> PyResult<()> {
        self.inner
            .set_max_iterations(max_iterations)
            .map_err(scenario_error)
    }

    /// Solves every robot in priority order and certifies each motion on the fine grid. The
    /// GIL is released meanwhile. `solver` chooses the backend of the free-space problems of
    /// robots without collision pairs: `"ipopt"` (with the file's `[solver]` options),
    /// `"reachability"` or `"clarabel"`; by default the one that goes with the file's
    /// `solver.backend` (the reachability analysis where it proves its profile optimal, else
    /// Ipopt, for the default `"native_then_ipopt"`); collision problems go to
    /// `solver.backend`. Raises `InvalidInput` (unknown solver), `Infeasible` or
    /// `SolverFailed`; an uncertified motion is a status, not an exception.
    #[pyo3(signature = (solver = None))]
    fn solve(&self, py: Python<'_>, solver: Option<&str>) -> PyResult<ScenarioResult> {
        let mut scenario = self.inner.clone();
        match solver {
            None => {}
            Some("ipopt") => {
                let options = scenario
                    .free_space_settings()
                    .backend
                    .ipopt_options()
                    .cloned()
                    .unwrap_or_else(FreeSpaceBackend::default_ipopt);
                scenario.set_free_space_backend(FreeSpaceBackend::Ipopt(options));
            }
            Some("reachability") => scenario.set_free_space_backend(FreeSpaceBackend::Reachability),
            Some("clarabel") => scenario
                .set_free_space_backend(FreeSpaceBackend::Clarabel(ClarabelOptions::default())),
            Some(other) => {
                return Err(InvalidInput::new_err(format!(
                    "solver = {other:?}: use \"ipopt\", \"reachability\" or \"clarabel\""
                )))
            }
        }
        let inner = py
            .allow_threads(|| scenario.solve(&mut |_| {}))
            .map_err(scenario_error)?;
        Ok(ScenarioResult {
            inner: Arc::new(inner),
        })
    }
}

/// The result of solving a scenario.
#[pyclass(frozen, module = "toppath")]
pub struct ScenarioResult {
    inner: Arc<scenario::ScenarioResult>,
}

#[pymethods]
impl ScenarioResult {
    /// Per robot, in file order.
    #[getter]
    fn robots(&self) -> Vec<RobotResult> {
        (0..self.inner.robots.len())
            .map(|index| RobotResult {
                result: Arc::clone(&self.inner),
                index,
            })
            .collect()
    }

    /// The robot named `name`; raises `KeyError` when there is none.
    fn robot(&self, name: &str) -> PyResult<RobotResult> {
        let index = self
            .inner
            .robots
            .iter()
            .position(|r| r.name == name)
            .ok_or_else(|| pyo3::exceptions::PyKeyError::new_err(name.to_string()))?;
        Ok(RobotResult {
            result: Arc::clone(&self.inner),
            index,
        })
    }

    /// `True` when every robot is certified.
    #[getter]
    fn certified(&self) -> bool {
        self.inner.is_certified()
    }

    /// The content of `result.json` (a JSON string).
    fn to_json(&self) -> String {
        self.inner.to_json().to_string()
    }

    /// Writes the outputs into `directory` (created if missing): `result.json`, each
    /// certified motion as `ROBOT.csv` (an uncertified one as `ROBOT.uncertified.csv` only with
    /// `uncertified=True`) and the plots, each file complete or not at all. Returns the paths
    /// written. Raises `OutputError` naming the file or folder.
    #[pyo3(signature = (directory, uncertified = false))]
    fn write(
        &self,
        py: Python<'_>,
        directory: PathBuf,
        uncertified: bool,
    ) -> PyResult<Vec<PathBuf>> {
        let mode = if uncertified {
            UncertifiedMotions::WriteMarked
        } else {
            UncertifiedMotions::Omit
        };
        let written = py
            .allow_threads(|| self.inner.write_outputs(&directory, mode))
            .map_err(|e| OutputError::new_err(e.to_string()))?;
        Ok(written.written)
    }
}

/// The result of one robot.
#[pyclass(frozen, module = "toppath")]
pub struct RobotResult {
    result: Arc<scenario::ScenarioResult>,
    index: usize,
}

impl RobotResult {
    fn get(&self) -> &scenario::RobotResult {
        &self.result.robots[self.index]
    }
}

#[pymethods]
impl RobotResult {
    /// The robot's name.
    #[getter]
    fn name(&self) -> &str {
        &self.get().name
    }

    /// How the solve ended.
    #[getter]
    fn status(&self) -> Status {
        self.get().status.into()
    }

    /// The solver's status when `status` is `SolverFailed` (e.g. `"IterationLimit"`), else
    /// `None`.
    #[getter]
    fn solver_status(&self) -> Option<String> {
        match self.get().status {
            RobotStatus::SolverFailed(s) => Some(solve_status_name(s)),
            _ => None,
        }
    }

    /// What is missing when not certified, or the proof of `CannotBeAvoided`; empty otherwise.
    #[getter]
    fn message(&self) -> &str {
        &self.get().message
    }

    /// Motion time `T` (s); NaN when there is no motion.
    #[getter]
    fn duration(&self) -> f64 {
        self.get().duration
    }

    /// Energy `sum_k sum_i (tau_ik / tau_max,i)^2 dt_k` (s); NaN when there is no motion.
    #[getter]
    fn energy(&self) -> f64 {
        self.get().energy
    }

    /// Solver iterations of the motion (all collision rounds, or the free-space solve).
    #[getter]
    fn iterations(&self) -> usize {
        self.get().iterations
    }

    /// Free-space `T` on the same grid and limits (s).
    #[getter]
    fn free_space_duration(&self) -> f64 {
        self.get().free_space_duration
    }

    /// The smallest clearance over all pairs on the fine grid (m); `inf` without pairs.
    #[getter]
    fn min_clearance(&self) -> f64 {
        self.get().min_clearance()
    }

    /// This robot's entry of `result.json` (a JSON string).
    #[getter]
    fn result_json(&self) -> String {
        self.get().to_json().to_string()
    }

    /// The certified motion sampled at `rate_hz` (Hz) from 0 to `T`: a dict of NumPy arrays
    /// `t`, `s`, `sdot` (samples,) and `q`, `qdot`, `qddot`, `tau` (samples, dof). Raises
    /// `NotCertified` for a motion that is not certified, `InvalidInput` for a rate that is
    /// not a positive number.
    fn sample<'py>(&self, py: Python<'py>, rate_hz: f64) -> PyResult<Bound<'py, PyDict>> {
        let states = py
            .allow_threads(|| self.get().sample(rate_hz))
            .map_err(sample_error)?;
        arrays(py, &states, self.get().model().dof())
    }

    /// As `sample`, for a motion that is not certified too (for inspection: a limit or a
    /// clearance may be violated).
    fn sample_uncertified<'py>(
        &self,
        py: Python<'py>,
        rate_hz: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let states = py
            .allow_threads(|| self.get().sample_uncertified(rate_hz))
            .map_err(sample_error)?;
        arrays(py, &states, self.get().model().dof())
    }

    fn __repr__(&self) -> String {
        let r = self.get();
        format!(
            "RobotResult(name={:?}, status={:?}, duration={}, iterations={})",
            r.name, r.status, r.duration, r.iterations
        )
    }
}

/// The name of a solver status, e.g. `"IterationLimit"`.
fn solve_status_name(status: SolveStatus) -> String {
    format!("{status:?}")
}

/// The samples as a dict of NumPy arrays (see `RobotResult.sample`).
fn arrays<'py>(py: Python<'py>, states: &[JointState], dof: usize) -> PyResult<Bound<'py, PyDict>> {
    let column = |f: &dyn Fn(&JointState) -> f64| -> Bound<'py, PyArray1<f64>> {
        states.iter().map(f).collect::<Vec<_>>().into_pyarray(py)
    };
    let matrix = |f: &dyn Fn(&JointState) -> &[f64]| -> PyResult<Bound<'py, PyArray2<f64>>> {
        let data: Vec<f64> = states.iter().flat_map(|s| f(s).iter().copied()).collect();
        let array = Array2::from_shape_vec((states.len(), dof), data)
            .map_err(|e| OutputError::new_err(format!("sampled joint arrays: {e}")))?;
        Ok(array.into_pyarray(py))
    };
    let dict = PyDict::new(py);
    dict.set_item("t", column(&|s| s.path.t))?;
    dict.set_item("s", column(&|s| s.path.s))?;
    dict.set_item("sdot", column(&|s| s.path.sdot))?;
    dict.set_item("q", matrix(&|s| s.q.as_slice())?)?;
    dict.set_item("qdot", matrix(&|s| s.qdot.as_slice())?)?;
    dict.set_item("qddot", matrix(&|s| s.qddot.as_slice())?)?;
    dict.set_item("tau", matrix(&|s| s.tau.as_slice())?)?;
    Ok(dict)
}

/// The module `toppath._toppath`.
#[pymodule]
fn _toppath(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_class::<Scenario>()?;
    m.add_class::<ScenarioResult>()?;
    m.add_class::<RobotResult>()?;
    m.add_class::<Status>()?;
    m.add_class::<free_space::Robot>()?;
    m.add_class::<free_space::JointPath>()?;
    m.add_class::<free_space::RobotLimits>()?;
    m.add_class::<free_space::FreeSpaceResult>()?;
    m.add_function(wrap_pyfunction!(free_space::solve_free_space, m)?)?;
    m.add("Error", py.get_type::<Error>())?;
    m.add("InvalidInput", py.get_type::<InvalidInput>())?;
    m.add("Infeasible", py.get_type::<Infeasible>())?;
    m.add("SolverFailed", py.get_type::<SolverFailed>())?;
    m.add("OutputError", py.get_type::<OutputError>())?;
    m.add("NotCertified", py.get_type::<NotCertified>())?;
    Ok(())
}
