//! The solver interface: one trait that every backend implements, and the backend-neutral
//! result types (status, solution, multipliers, iteration log, timing).

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use super::error::EvalKind;
use super::problem::Nlp;

/// Where a solve starts: primal point and, for warm starts, multipliers.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StartPoint {
    /// Initial primal point (length `n`); `None` uses [`Nlp::initial_point`].
    pub x: Option<Vec<f64>>,
    /// Initial multipliers; used by backends when their warm-start option is on.
    pub multipliers: Option<Multipliers>,
}

impl StartPoint {
    /// The primal start for `nlp`: `x`, or [`Nlp::initial_point`], checked once for every
    /// backend.
    ///
    /// # Errors
    /// [`SolveError::InvalidStart`] for a wrong length or a non-finite value (named).
    pub fn primal(&self, nlp: &Nlp) -> Result<Vec<f64>, SolveError> {
        let n = nlp.num_variables();
        let x = match &self.x {
            Some(x) if x.len() != n => {
                return Err(SolveError::InvalidStart(format!(
                    "x has length {}, the problem has {n} variables",
                    x.len()
                )))
            }
            Some(x) => x.clone(),
            None => nlp.initial_point().to_vec(),
        };
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(SolveError::InvalidStart(format!(
                "x[{i}] ({}) is {}",
                nlp.variable_label(i),
                x[i]
            )));
        }
        Ok(x)
    }

    /// The multipliers of a warm start for `nlp`, when given: lengths `m`, `n`, `n` and
    /// every value finite.
    ///
    /// # Errors
    /// [`SolveError::InvalidStart`] giving the lengths, or the first non-finite value.
    pub fn checked_multipliers(&self, nlp: &Nlp) -> Result<Option<&Multipliers>, SolveError> {
        let Some(given) = &self.multipliers else {
            return Ok(None);
        };
        let (n, m) = (nlp.num_variables(), nlp.num_constraints());
        let lengths = (
            given.constraints.len(),
            given.lower_bounds.len(),
            given.upper_bounds.len(),
        );
        if lengths != (m, n, n) {
            return Err(SolveError::InvalidStart(format!(
                "multipliers have lengths {}/{}/{}, expected m = {m} and n = {n}",
                lengths.0, lengths.1, lengths.2
            )));
        }
        let all = given
            .constraints
            .iter()
            .chain(&given.lower_bounds)
            .chain(&given.upper_bounds);
        if let Some(v) = all.clone().find(|v| !v.is_finite()) {
            return Err(SolveError::InvalidStart(format!(
                "multiplier {v} is not finite"
            )));
        }
        Ok(Some(given))
    }
}

/// Lagrange multipliers of a solution (Ipopt's sign convention: the Lagrangian is
/// `f + λᵀg - z_Lᵀ(x - x_L) + z_Uᵀ(x - x_U)` with `z_L, z_U ≥ 0`).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct Multipliers {
    /// Constraint multipliers `λ`, length `m`.
    pub constraints: Vec<f64>,
    /// Lower-bound multipliers `z_L ≥ 0`, length `n`.
    pub lower_bounds: Vec<f64>,
    /// Upper-bound multipliers `z_U ≥ 0`, length `n`.
    pub upper_bounds: Vec<f64>,
}

/// How a solve ended, in backend-neutral terms.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub enum SolveStatus {
    /// Converged to the requested tolerance.
    Optimal,
    /// Converged to the backend's looser "acceptable" tolerance.
    Acceptable,
    /// The problem was found (locally) infeasible.
    Infeasible,
    /// The iterates diverged (unbounded problem or bad scaling).
    Diverging,
    /// The iteration limit was reached.
    IterationLimit,
    /// The time limit was reached.
    TimeLimit,
    /// The caller stopped the solve through a [`SolveMonitor`].
    Cancelled,
    /// The backend failed numerically (restoration failure, step computation error, too small
    /// search direction, invalid numbers).
    NumericalFailure,
    /// The problem or options were rejected by the backend, or it failed internally.
    BackendError,
}

impl SolveStatus {
    /// `true` for [`SolveStatus::Optimal`] and [`SolveStatus::Acceptable`].
    pub fn is_success(self) -> bool {
        matches!(self, SolveStatus::Optimal | SolveStatus::Acceptable)
    }
}

/// One iteration as the backend reports it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct IterationRecord {
    /// Iteration number (0 is the starting point).
    pub iteration: usize,
    /// Objective value (of the original problem, unscaled).
    pub objective: f64,
    /// Primal infeasibility (max constraint violation).
    pub primal_infeasibility: f64,
    /// Dual infeasibility (max gradient-of-Lagrangian entry).
    pub dual_infeasibility: f64,
    /// Barrier parameter `μ`.
    pub mu: f64,
    /// Infinity norm of the primal step.
    pub step_norm: f64,
    /// Hessian regularisation added (`δ_w`), 0 when none.
    pub regularization: f64,
    /// Dual step size.
    pub alpha_dual: f64,
    /// Primal step size.
    pub alpha_primal: f64,
    /// Number of line-search trials.
    pub line_search_trials: usize,
    /// `true` while in the restoration phase.
    pub restoration: bool,
}

/// What to do after an iteration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    /// Keep iterating.
    Continue,
    /// Stop the solve; it ends with [`SolveStatus::Cancelled`].
    Stop,
}

/// Observes iterations and may stop a solve.
pub trait SolveMonitor {
    /// Called once per iteration (also for iteration 0).
    fn on_iteration(&mut self, record: &IterationRecord) -> Control;

    /// Whether the caller wants the work to stop between solves as well (a cancelled token, a
    /// passed deadline): algorithms that run several solves (Algorithm I's starts and rounds)
    /// ask before the next one. Default `false`.
    fn stop_requested(&mut self) -> bool {
        false
    }
}

/// A monitor that does nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoMonitor;

impl SolveMonitor for NoMonitor {
    fn on_iteration(&mut self, _record: &IterationRecord) -> Control {
        Control::Continue
    }
}

/// A cancellation flag that another thread can set; as a monitor it stops the solve at the next
/// iteration after [`CancelToken::cancel`].
#[derive(Debug, Clone, Default)]
pub struct CancelToken(Arc<AtomicBool>);

impl CancelToken {
    /// A token that is not cancelled.
    pub fn new() -> Self {
        Self::default()
    }
    /// Requests cancellation.
    pub fn cancel(&self) {
        self.0.store(true, Ordering::SeqCst)
    }
    /// `true` once [`CancelToken::cancel`] was called.
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::SeqCst)
    }
}

impl SolveMonitor for CancelToken {
    fn on_iteration(&mut self, _record: &IterationRecord) -> Control {
        if self.is_cancelled() {
            Control::Stop
        } else {
            Control::Continue
        }
    }

    fn stop_requested(&mut self) -> bool {
        self.is_cancelled()
    }
}

/// A wall-clock deadline; as a monitor it stops the solve at the first iteration after it
/// (a time budget: [`crate::replan::ReplanSettings::budget_seconds`]).
#[derive(Debug, Clone, Copy)]
pub struct Deadline(pub std::time::Instant);

impl Deadline {
    /// `true` once the deadline has passed.
    pub fn has_passed(&self) -> bool {
        std::time::Instant::now() >= self.0
    }
}

impl SolveMonitor for Deadline {
    fn on_iteration(&mut self, _record: &IterationRecord) -> Control {
        if self.has_passed() {
            Control::Stop
        } else {
            Control::Continue
        }
    }

    fn stop_requested(&mut self) -> bool {
        self.has_passed()
    }
}

impl<F: FnMut(&IterationRecord) -> Control> SolveMonitor for F {
    fn on_iteration(&mut self, record: &IterationRecord) -> Control {
        self(record)
    }
}

/// Count and total wall time of one kind of callback.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct CallbackTime {
    /// Number of calls.
    pub calls: usize,
    /// Total wall time in these calls (s).
    pub seconds: f64,
}

/// Where the time of a solve went.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct SolveTiming {
    /// Wall time of the whole solve (s).
    pub total_seconds: f64,
    /// Wall time inside the backend itself: total minus callbacks (s).
    pub backend_seconds: f64,
    /// Wall time in our evaluation callbacks (s), the sum of the five below.
    pub callback_seconds: f64,
    /// Objective evaluations.
    pub objective: CallbackTime,
    /// Gradient evaluations.
    pub gradient: CallbackTime,
    /// Constraint evaluations.
    pub constraints: CallbackTime,
    /// Jacobian evaluations (values and structure).
    pub jacobian: CallbackTime,
    /// Hessian evaluations (values and structure).
    pub hessian: CallbackTime,
    /// Factorisations of the backend's Newton systems, when toppath's own linear solver does
    /// them ([`crate::solvers::kkt`]); no calls otherwise (the time is then inside
    /// `backend_seconds`, unmeasured).
    pub linear_factorizations: CallbackTime,
    /// Solves with those factorisations (each with its iterative refinement).
    pub linear_solves: CallbackTime,
}

impl SolveTiming {
    /// Adds one callback call of `kind` that took `elapsed`.
    pub fn record(&mut self, kind: EvalKind, elapsed: Duration) {
        let slot = match kind {
            EvalKind::Objective => &mut self.objective,
            EvalKind::Gradient => &mut self.gradient,
            EvalKind::Constraints => &mut self.constraints,
            EvalKind::Jacobian => &mut self.jacobian,
            EvalKind::Hessian => &mut self.hessian,
        };
        slot.calls += 1;
        slot.seconds += elapsed.as_secs_f64();
        self.callback_seconds += elapsed.as_secs_f64();
    }
}

/// The result of a solve that ran to an end (whatever the status).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct NlpSolution {
    /// Backend-neutral status.
    pub status: SolveStatus,
    /// The backend's own status: its name, code and the code's name.
    pub backend_status: BackendStatus,
    /// Final primal point, length `n`.
    pub x: Vec<f64>,
    /// Objective value at `x`.
    pub objective: f64,
    /// Constraint values at `x`, length `m`.
    pub constraints: Vec<f64>,
    /// Final multipliers.
    pub multipliers: Multipliers,
    /// Number of iterations performed.
    pub iterations: usize,
    /// Per-iteration records, in order.
    pub log: Vec<IterationRecord>,
    /// Time split between the backend and our callbacks.
    pub timing: SolveTiming,
}

/// A backend's own status, as the backend reports it: which backend, its numeric code and its
/// name for the code. The neutral layer names no backend; each backend fills this from its own
/// status type (e.g. Ipopt's `ApplicationReturnStatus`), and converts it back if it wants its
/// typed status again.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub struct BackendStatus {
    /// The backend, as its [`NlpSolver::name`] returns it (e.g. `Ipopt`).
    pub backend: &'static str,
    /// The backend's numeric status code (e.g. `-1`).
    pub code: i32,
    /// The backend's name for the code, as spelled in its documentation
    /// (e.g. `Maximum_Iterations_Exceeded`).
    pub name: &'static str,
}

impl std::fmt::Display for BackendStatus {
    /// `Ipopt status Maximum_Iterations_Exceeded (-1)`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} status {} ({})", self.backend, self.name, self.code)
    }
}

/// A solve that could not run or whose result cannot be trusted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// An option was rejected (by our validation or by the backend).
    #[error("invalid solver option '{name}' = {value}: {reason}")]
    InvalidOption {
        /// Option name.
        name: String,
        /// Value given, as text.
        value: String,
        /// Why it was rejected and what to do.
        reason: String,
    },
    /// The start point has the wrong size or non-finite entries.
    #[error("invalid start point: {0}")]
    InvalidStart(String),
    /// The problem is too large or malformed for the backend.
    #[error("the backend cannot take this problem: {0}")]
    Unsupported(String),
    /// The backend cannot run here (e.g. its system library is not installed).
    #[error("the {backend} backend is not available: {reason}")]
    Unavailable {
        /// The backend (`Ipopt`).
        backend: &'static str,
        /// Why, and what to do.
        reason: String,
    },
    /// One of our callbacks panicked or produced a non-finite value; the solve was stopped.
    #[error("solve failed in the {callback} callback after {iterations} iterations: {reason}")]
    CallbackFailed {
        /// Which callback (`objective`, `constraints`, ..., `intermediate`).
        callback: String,
        /// The panic message or the non-finite value found.
        reason: String,
        /// Iterations performed before the failure.
        iterations: usize,
    },
}

/// A solver backend. Backends take any [`Nlp`] and return a solution with a status.
pub trait NlpSolver {
    /// The backend's name for messages (e.g. `Ipopt`): solver-agnostic code writes
    /// "{name} ended with ..." with it instead of naming a backend. The same text is
    /// [`BackendStatus::backend`] of the backend's solutions.
    fn name(&self) -> &'static str;

    /// Solves `nlp` from `start`, calling `monitor` once per iteration.
    fn solve_monitored(
        &self,
        nlp: &Nlp,
        start: &StartPoint,
        monitor: &mut dyn SolveMonitor,
    ) -> Result<NlpSolution, SolveError>;

    /// Solves `nlp` from its initial point without a monitor.
    fn solve(&self, nlp: &Nlp) -> Result<NlpSolution, SolveError> {
        self.solve_monitored(nlp, &StartPoint::default(), &mut NoMonitor)
    }
}
