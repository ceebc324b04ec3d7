//! A native primal-dual interior-point method for any [`Nlp`]: toppath's own solver beside
//! Ipopt, in pure Rust (no global lock: solves in different threads run in parallel).
//!
//! The method follows Wächter & Biegler (Math. Prog. 106, 2006), Ipopt's algorithm, in a lean
//! form: inequality rows get slacks (`g(x) − s = 0`, `g_L ≤ s ≤ g_U`); a logarithmic barrier on
//! every finite bound with primal-dual bound multipliers; Newton steps on the barrier problem's
//! optimality conditions through the augmented system, factored by
//! [`crate::solvers::kkt::KktFactorization`] with Ipopt's inertia correction
//! (`δ_w`, `δ_c`); the fraction-to-boundary rule; a filter line search (Ipopt's switching
//! condition, Armijo on the barrier function, the filter on `(θ, φ)`) with one second-order
//! correction per iteration (when the full step raises the infeasibility) and Ipopt's watchdog
//! procedure against runs of shortened steps (`watchdog.rs`); Ipopt's adaptive
//! barrier update (the quality-function oracle, safeguarded by the objective–constraint filter,
//! `barrier.rs`); gradient-based scaling of objective and rows as Ipopt's default;
//! least-squares start multipliers; Ipopt's feasibility restoration phase when the line
//! search finds no acceptable step (`restoration.rs`). A restoration that fails ends the solve
//! with [`SolveStatus::NumericalFailure`] (`Restoration_Failed`) or, when it converges without
//! reducing the infeasibility, [`SolveStatus::Infeasible`]; a caller may then fall back to
//! Ipopt ([`crate::solvers::fallback`]). FATROP, the structured solver this one is compared
//! with, has no restoration phase.
//!
//! | file | what |
//! |---|---|
//! | `mod.rs` | options, the solver and its [`NlpSolver`] entry (the solution unscaled) |
//! | `state.rs` | the scaled problem and the iterate, residuals, barrier, optimality error, start |
//! | `kkt.rs` | the augmented system, inertia correction, least-squares multipliers |
//! | `step.rs` | the Newton step, fraction to the boundary, complementarity |
//! | `barrier.rs` | the barrier parameter: quality function, LOQO, monotone |
//! | `iterate.rs` | the iterations |
//! | `line_search.rs` | the filter line search and the second-order correction |
//! | `watchdog.rs` | the watchdog procedure: full steps after ten shortened ones in a row |
//! | `restoration.rs` | the feasibility restoration phase |

mod barrier;
mod iterate;
mod kkt;
mod line_search;
mod restoration;
mod state;
mod step;
mod watchdog;

use std::time::Instant;

use crate::nlp::{
    BackendStatus, Multipliers, Nlp, NlpSolution, NlpSolver, SolveError, SolveMonitor, SolveStatus,
    StartPoint,
};

use iterate::iterate;
use state::{initial_state, Stop};

/// Name of the backend in statuses and messages.
const NAME: &str = "native";

/// Options of [`InteriorPointSolver`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct InteriorPointOptions {
    /// Convergence tolerance on the scaled optimality error (Ipopt's `tol`). Default 1e-8.
    pub tolerance: f64,
    /// Most iterations. Default 3000.
    pub max_iterations: usize,
    /// Initial barrier parameter. Default 0.1.
    pub mu_init: f64,
    /// Smallest barrier parameter. Default 1e-11 (with `tolerance` 1e-8, the update stops at
    /// `tolerance / 10` anyway).
    pub mu_min: f64,
    /// Relative push of the start into the bounds (Ipopt's `bound_push` and `bound_frac`).
    /// Default 0.01.
    pub bound_push: f64,
    /// Largest gradient entry after scaling (Ipopt's `nlp_scaling_max_gradient`); 0 turns the
    /// scaling off. Default 100.
    pub scaling_max_gradient: f64,
    /// Wall-time limit of one solve (s); the solve then ends with [`SolveStatus::TimeLimit`].
    /// Default `None`.
    pub max_seconds: Option<f64>,
    /// How the barrier parameter falls. Default [`BarrierUpdate::QualityFunction`].
    pub barrier: BarrierUpdate,
    /// Start from the multipliers of the [`StartPoint`] where it has them (a warm start, e.g.
    /// from the solution of a neighbouring problem) instead of least-squares constraint
    /// multipliers and unit bound multipliers. The primal start and the bound multipliers are
    /// then pushed into the interior by `warm_start_push` (relative, as `bound_push`); a start
    /// without multipliers is a cold start. Default `false`.
    pub warm_start: bool,
    /// With `warm_start`: the push of the primal start into its bounds and the smallest bound
    /// multiplier. Default 1e-6.
    pub warm_start_push: f64,
}

/// The barrier parameter's update (`barrier.rs`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum BarrierUpdate {
    /// Fiacco–McCormick: `μ` falls (`μ ← min(0.2 μ, μ^1.5)`) when the barrier problem is
    /// solved to `10 μ`.
    Monotone,
    /// LOQO's rule each iteration (Vanderbei & Shanno 1999: `μ = σ · average complementarity`,
    /// `σ = 0.1 min(0.05 (1 − ξ)/ξ, 2)³`, `ξ` the smallest product over the average),
    /// safeguarded on the optimality error (Ipopt's `kkt-error` globalisation): when it stops
    /// falling (not below 0.9999 times the largest of its last 4 values), monotone updates
    /// until the barrier problem is solved, then the rule again.
    Loqo,
    /// Ipopt's default adaptive strategy: each iteration the `μ` whose step minimises a
    /// quality function (the predicted optimality error after the step; Nocedal, Wächter &
    /// Waltz 2009), with the affine and centring directions from one factorisation;
    /// safeguarded by a filter on objective and constraint violation of the accepted points
    /// (Ipopt's `obj-constr-filter`), with monotone updates while no point is acceptable.
    QualityFunction,
}

impl Default for InteriorPointOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-8,
            max_iterations: 3000,
            mu_init: 0.1,
            mu_min: 1e-11,
            bound_push: 0.01,
            scaling_max_gradient: 100.0,
            max_seconds: None,
            barrier: BarrierUpdate::QualityFunction,
            warm_start: false,
            warm_start_push: 1e-6,
        }
    }
}

impl InteriorPointOptions {
    /// Checks every option.
    ///
    /// # Errors
    /// [`SolveError::InvalidOption`] naming the option.
    pub fn validate(&self) -> Result<(), SolveError> {
        let bad = |name: &str, value: f64, reason: &str| {
            Err(SolveError::InvalidOption {
                name: name.to_string(),
                value: value.to_string(),
                reason: reason.to_string(),
            })
        };
        if !(self.tolerance > 0.0 && self.tolerance.is_finite()) {
            return bad("tolerance", self.tolerance, "must be a positive number");
        }
        if self.max_iterations == 0 {
            return bad("max_iterations", 0.0, "must be at least 1");
        }
        if !(self.mu_init > 0.0 && self.mu_init.is_finite()) {
            return bad("mu_init", self.mu_init, "must be a positive number");
        }
        if !(self.mu_min > 0.0 && self.mu_min <= self.mu_init) {
            return bad(
                "mu_min",
                self.mu_min,
                "must be positive and at most mu_init",
            );
        }
        if !(self.bound_push > 0.0 && self.bound_push < 0.5) {
            return bad("bound_push", self.bound_push, "must be in (0, 0.5)");
        }
        if !(self.warm_start_push > 0.0 && self.warm_start_push < 0.5) {
            return bad(
                "warm_start_push",
                self.warm_start_push,
                "must be in (0, 0.5)",
            );
        }
        if let Some(t) = self.max_seconds {
            if t.is_nan() || t <= 0.0 {
                return bad("max_seconds", t, "must be a positive number of seconds");
            }
        }
        if !(self.scaling_max_gradient >= 0.0 && self.scaling_max_gradient.is_finite()) {
            return bad(
                "scaling_max_gradient",
                self.scaling_max_gradient,
                "must be a non-negative number",
            );
        }
        Ok(())
    }
}

/// The native interior-point solver ([`NlpSolver`]).
#[derive(Debug, Clone)]
pub struct InteriorPointSolver {
    options: InteriorPointOptions,
}

impl InteriorPointSolver {
    /// A solver with checked `options`.
    ///
    /// # Errors
    /// [`SolveError::InvalidOption`].
    pub fn new(options: InteriorPointOptions) -> Result<Self, SolveError> {
        options.validate()?;
        Ok(Self { options })
    }

    /// The options.
    pub fn options(&self) -> &InteriorPointOptions {
        &self.options
    }
}

impl NlpSolver for InteriorPointSolver {
    fn name(&self) -> &'static str {
        NAME
    }

    fn solve_monitored(
        &self,
        nlp: &Nlp,
        start: &StartPoint,
        monitor: &mut dyn SolveMonitor,
    ) -> Result<NlpSolution, SolveError> {
        let started = Instant::now();
        let mut s = initial_state(nlp, start, &self.options)?;
        let mut log = Vec::new();
        let outcome = iterate(&mut s, &self.options, monitor, &mut log);
        let (status, code_name) = match outcome {
            Ok(done) => done,
            Err(Stop::Done(status, name)) => (status, name),
            Err(Stop::Eval(e)) => {
                return Err(SolveError::CallbackFailed {
                    callback: e.kind.to_string(),
                    reason: e.to_string(),
                    iterations: log.len().saturating_sub(1),
                })
            }
        };
        let x = s.w[..s.n].to_vec();
        let mut g = vec![0.0; s.m];
        let ws = &mut s.ws;
        let objective = nlp.objective(&x, ws).unwrap_or(f64::NAN);
        if nlp.constraints(&x, &mut g, ws).is_err() {
            g.fill(f64::NAN);
        }
        let mut multipliers = Multipliers {
            constraints: (0..s.m)
                .map(|i| s.y[i] * s.row_scale[i] / s.obj_scale)
                .collect(),
            lower_bounds: s.zl[..s.n].iter().map(|z| z / s.obj_scale).collect(),
            upper_bounds: s.zu[..s.n].iter().map(|z| z / s.obj_scale).collect(),
        };
        // A fixed variable's bound multiplier is what the Lagrangian's gradient leaves.
        s.refresh_aty();
        for k in (0..s.n).filter(|&k| s.fixed[k]) {
            let r = (s.grad[k] + s.aty[k]) / s.obj_scale;
            multipliers.lower_bounds[k] = r.max(0.0);
            multipliers.upper_bounds[k] = (-r).max(0.0);
        }
        let mut timing = s.timing;
        timing.total_seconds = started.elapsed().as_secs_f64();
        timing.backend_seconds = (timing.total_seconds - timing.callback_seconds).max(0.0);
        Ok(NlpSolution {
            status,
            backend_status: BackendStatus {
                backend: NAME,
                code: status_code(status),
                name: code_name,
            },
            x,
            objective,
            constraints: g,
            multipliers,
            iterations: log.len().saturating_sub(1),
            log,
            timing,
        })
    }
}

fn status_code(status: SolveStatus) -> i32 {
    match status {
        SolveStatus::Optimal => 0,
        SolveStatus::Acceptable => 1,
        SolveStatus::IterationLimit => -1,
        SolveStatus::TimeLimit => -4,
        SolveStatus::NumericalFailure => -2,
        SolveStatus::Infeasible => 2,
        SolveStatus::Cancelled => 5,
        _ => -100,
    }
}
