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
//! correction per iteration (when the full step raises the infeasibility); the monotone Fiacco–McCormick barrier update; gradient-based
//! scaling of objective and rows as Ipopt's default. It has no restoration phase: when the
//! line search cannot make progress it ends with [`SolveStatus::NumericalFailure`] (a caller
//! may then fall back to Ipopt, which has one).

// The iterate lives in parallel arrays (w, its bounds, z_L, z_U, the step): loops over their
// index read as the formulas do, where zipping four or five iterators would not.
#![allow(clippy::needless_range_loop)]

use std::time::Instant;

use crate::nlp::{
    BackendStatus, CallbackTime, Control, EvalError, EvalKind, IterationRecord, Multipliers, Nlp,
    NlpSolution, NlpSolver, SolveError, SolveMonitor, SolveStatus, SolveTiming, StartPoint,
    Workspace,
};
use crate::solvers::kkt::{KktError, KktFactorization};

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
    /// How the barrier parameter falls. Default [`BarrierUpdate::Adaptive`].
    pub barrier: BarrierUpdate,
}

/// The barrier parameter's update.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum BarrierUpdate {
    /// Fiacco–McCormick: `μ` falls (`μ ← min(0.2 μ, μ^1.5)`) when the barrier problem is
    /// solved to `10 μ`.
    Monotone,
    /// LOQO's rule each iteration (Vanderbei & Shanno 1999: `μ = σ · average complementarity`,
    /// `σ = 0.1 min(0.05 (1 − ξ)/ξ, 2)³`, `ξ` the smallest product over the average),
    /// safeguarded as Ipopt's adaptive strategy: when the optimality error stops falling (not
    /// below 0.9999 times the largest of its last 4 values), monotone updates until the
    /// barrier problem is solved, then the rule again. Measured on box_conveyor row 1 (one
    /// run): 215 iterations, against 308 monotone and 535 with Mehrotra's probing (Ipopt's
    /// `mu_oracle probing`, tried and not kept).
    Adaptive,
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
            barrier: BarrierUpdate::Adaptive,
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

// Ipopt's constants (Wächter & Biegler 2006, Table 1 and Ipopt's defaults).
const KAPPA_EPS: f64 = 10.0;
const KAPPA_MU: f64 = 0.2;
const THETA_MU: f64 = 1.5;
const TAU_MIN: f64 = 0.99;
const KAPPA_SIGMA: f64 = 1e10;
const GAMMA_THETA: f64 = 1e-5;
const GAMMA_PHI: f64 = 1e-8;
const DELTA: f64 = 1.0;
const S_THETA: f64 = 1.1;
const S_PHI: f64 = 2.3;
const ETA_PHI: f64 = 1e-8;
const GAMMA_ALPHA: f64 = 0.05;
const S_MAX: f64 = 100.0;
const DELTA_W_INIT: f64 = 1e-4;
const DELTA_W_MAX: f64 = 1e40;
/// Optimality errors the adaptive update compares against (Ipopt's
/// `adaptive_mu_kkterror_red_iters`).
const REFERENCES: usize = 4;

/// Why a solve stopped inside the iteration.
enum Stop {
    Done(SolveStatus, &'static str),
    Eval(EvalError),
}

impl From<EvalError> for Stop {
    fn from(e: EvalError) -> Self {
        Stop::Eval(e)
    }
}

/// The scaled problem and the iterate.
struct State<'a> {
    nlp: &'a Nlp,
    ws: Workspace,
    n: usize,
    m: usize,
    /// Slack index of each row (`None` for equality rows).
    slack_of: Vec<Option<usize>>,
    /// Row of each slack.
    row_of_slack: Vec<usize>,
    obj_scale: f64,
    row_scale: Vec<f64>,
    /// Scaled right-hand side of equality rows.
    eq_value: Vec<f64>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    /// Variables with equal bounds: kept at their value, outside the Newton steps (Ipopt's
    /// `make_parameter`).
    fixed: Vec<bool>,
    // iterate
    w: Vec<f64>,
    y: Vec<f64>,
    zl: Vec<f64>,
    zu: Vec<f64>,
    // evaluations at w
    f: f64,
    grad: Vec<f64>,
    g: Vec<f64>,
    jac: Vec<f64>,
    timing: SolveTiming,
    started: Instant,
}

impl<'a> State<'a> {
    fn nw(&self) -> usize {
        self.w.len()
    }

    fn timed<T>(&mut self, kind: EvalKind, eval: impl FnOnce(&Nlp, &mut Workspace) -> T) -> T {
        let started = Instant::now();
        let out = eval(self.nlp, &mut self.ws);
        self.timing.record(kind, started.elapsed());
        out
    }

    /// Scaled objective and constraints at `x` into `(f, g)`.
    fn values(&mut self, x: &[f64], g: &mut [f64]) -> Result<f64, EvalError> {
        let f = self.timed(EvalKind::Objective, |nlp, ws| nlp.objective(x, ws))?;
        self.timed(EvalKind::Constraints, |nlp, ws| nlp.constraints(x, g, ws))?;
        for (gi, s) in g.iter_mut().zip(&self.row_scale) {
            *gi *= s;
        }
        Ok(self.obj_scale * f)
    }

    /// Gradient and Jacobian at the current `w` (scaled).
    fn derivatives(&mut self) -> Result<(), EvalError> {
        let (n, x) = (self.n, self.w[..self.n].to_vec());
        let mut grad = std::mem::take(&mut self.grad);
        let mut jac = std::mem::take(&mut self.jac);
        self.timed(EvalKind::Gradient, |nlp, ws| {
            nlp.gradient(&x, &mut grad[..n], ws)
        })?;
        self.timed(EvalKind::Jacobian, |nlp, ws| {
            nlp.jacobian_values(&x, &mut jac, ws)
        })?;
        for v in grad.iter_mut() {
            *v *= self.obj_scale;
        }
        for (v, &r) in jac.iter_mut().zip(self.nlp.jacobian_rows()) {
            *v *= self.row_scale[r];
        }
        self.grad = grad;
        self.jac = jac;
        Ok(())
    }

    /// `c(w)`: scaled `g(x)` minus the slack or the equality's value.
    fn residual_into(&self, w: &[f64], g: &[f64], c: &mut [f64]) {
        for i in 0..self.m {
            c[i] = g[i]
                - match self.slack_of[i] {
                    Some(k) => w[self.n + k],
                    None => self.eq_value[i],
                };
        }
    }

    /// The barrier function `φ_μ(w)` for objective value `f`; `None` outside the bounds.
    fn barrier(&self, f: f64, w: &[f64], mu: f64) -> Option<f64> {
        let mut phi = f;
        for k in 0..w.len() {
            if self.lower[k].is_finite() {
                let d = w[k] - self.lower[k];
                if d <= 0.0 {
                    return None;
                }
                phi -= mu * d.ln();
            }
            if self.upper[k].is_finite() {
                let d = self.upper[k] - w[k];
                if d <= 0.0 {
                    return None;
                }
                phi -= mu * d.ln();
            }
        }
        Some(phi)
    }

    /// `Aᵀ y` (length `nw`) for the Jacobian of `c` in `w`.
    fn jac_t_y(&self, y: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.nw()];
        let (rows, cols) = (self.nlp.jacobian_rows(), self.nlp.jacobian_cols());
        for ((&r, &c), &v) in rows.iter().zip(cols).zip(&self.jac) {
            out[c] += v * y[r];
        }
        for (k, &i) in self.row_of_slack.iter().enumerate() {
            out[self.n + k] -= y[i];
        }
        out
    }

    /// The gradient of the Lagrangian in `w`, `∇f + Aᵀy − z_L + z_U` (0 for fixed variables).
    fn lagrangian_gradient(&self) -> Vec<f64> {
        let mut l = self.jac_t_y(&self.y);
        for k in 0..self.nw() {
            let gf = if k < self.n { self.grad[k] } else { 0.0 };
            l[k] += gf - self.zl[k] + self.zu[k];
            if k < self.n && self.fixed[k] {
                l[k] = 0.0;
            }
        }
        l
    }

    /// The optimality error of the barrier problem at `mu` (0 for the original problem).
    fn error(&self, c: &[f64], mu: f64) -> (f64, f64, f64) {
        let dual = inf_norm(&self.lagrangian_gradient());
        let primal = inf_norm(c);
        let mut compl: f64 = 0.0;
        let (mut z_sum, mut z_count) = (0.0, 0usize);
        for k in 0..self.nw() {
            if self.lower[k].is_finite() {
                compl = compl.max(((self.w[k] - self.lower[k]) * self.zl[k] - mu).abs());
                z_sum += self.zl[k].abs();
                z_count += 1;
            }
            if self.upper[k].is_finite() {
                compl = compl.max(((self.upper[k] - self.w[k]) * self.zu[k] - mu).abs());
                z_sum += self.zu[k].abs();
                z_count += 1;
            }
        }
        let y_sum: f64 = self.y.iter().map(|v| v.abs()).sum();
        let s_d = ((y_sum + z_sum) / (self.m + z_count).max(1) as f64).max(S_MAX) / S_MAX;
        let s_c = (z_sum / z_count.max(1) as f64).max(S_MAX) / S_MAX;
        let err = (dual / s_d).max(primal).max(compl / s_c);
        (err, primal, dual)
    }
}

fn inf_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// A start `v` pushed into `[l, u]` (Ipopt's `bound_push` / `bound_frac` rule).
fn push_inside(v: f64, l: f64, u: f64, push: f64) -> f64 {
    let mut v = v;
    if l.is_finite() && u.is_finite() {
        let pl = (push * l.abs().max(1.0)).min(push * (u - l));
        let pu = (push * u.abs().max(1.0)).min(push * (u - l));
        v = v.max(l + pl).min(u - pu);
    } else if l.is_finite() {
        v = v.max(l + push * l.abs().max(1.0));
    } else if u.is_finite() {
        v = v.min(u - push * u.abs().max(1.0));
    }
    v
}

/// The augmented system's pattern and the slots of its parts.
struct Kkt {
    factor: KktFactorization,
    values: Vec<f64>,
    /// Hessian and Jacobian entries that touch a fixed variable (kept at 0).
    hess_fixed: Vec<bool>,
    jac_fixed: Vec<bool>,
    hess_end: usize,
    diag_end: usize,
    jac_end: usize,
    slack_end: usize,
    delta_w_last: f64,
}

impl Kkt {
    fn new(s: &State<'_>) -> Result<Self, KktError> {
        let (n, nw, m) = (s.n, s.nw(), s.m);
        let nlp = s.nlp;
        let mut entries: Vec<(usize, usize)> = nlp
            .hessian_rows()
            .iter()
            .zip(nlp.hessian_cols())
            .map(|(&r, &c)| (r, c))
            .collect();
        let hess_end = entries.len();
        entries.extend((0..nw).map(|k| (k, k)));
        let diag_end = entries.len();
        entries.extend(
            nlp.jacobian_rows()
                .iter()
                .zip(nlp.jacobian_cols())
                .map(|(&r, &c)| (nw + r, c)),
        );
        let jac_end = entries.len();
        entries.extend(
            s.row_of_slack
                .iter()
                .enumerate()
                .map(|(k, &i)| (nw + i, n + k)),
        );
        let slack_end = entries.len();
        entries.extend((0..m).map(|i| (nw + i, nw + i)));
        let fixed = |k: usize| k < n && s.fixed[k];
        Ok(Self {
            factor: KktFactorization::analyse(nw + m, &entries)?,
            values: vec![0.0; entries.len()],
            hess_fixed: nlp
                .hessian_rows()
                .iter()
                .zip(nlp.hessian_cols())
                .map(|(&r, &c)| fixed(r) || fixed(c))
                .collect(),
            jac_fixed: nlp.jacobian_cols().iter().map(|&c| fixed(c)).collect(),
            hess_end,
            diag_end,
            jac_end,
            slack_end,
            delta_w_last: 0.0,
        })
    }

    /// Fills the values for Hessian `hess`, the diagonal `sigma` and the Jacobian of `s`.
    fn fill(&mut self, s: &State<'_>, hess: &[f64], sigma: &[f64]) {
        for (k, (v, &h)) in self.values[..self.hess_end]
            .iter_mut()
            .zip(hess)
            .enumerate()
        {
            *v = if self.hess_fixed[k] { 0.0 } else { h };
        }
        self.values[self.hess_end..self.diag_end].copy_from_slice(sigma);
        for k in 0..s.n {
            if s.fixed[k] {
                self.values[self.hess_end + k] = 1.0;
            }
        }
        let jac = &mut self.values[self.diag_end..self.jac_end];
        for (k, (v, &j)) in jac.iter_mut().zip(&s.jac).enumerate() {
            *v = if self.jac_fixed[k] { 0.0 } else { j };
        }
        self.values[self.jac_end..self.slack_end].fill(-1.0);
    }

    /// Factors with Ipopt's inertia correction; returns `δ_w`, or `None` when no regularisation
    /// gives the right inertia.
    fn factor_corrected(&mut self, nw: usize, m: usize, mu: f64) -> Option<f64> {
        let base: Vec<f64> = self.values[self.hess_end..self.diag_end].to_vec();
        let attempt = |kkt: &mut Self, dw: f64, dc: f64| -> Result<bool, ()> {
            for (v, b) in kkt.values[kkt.hess_end..kkt.diag_end].iter_mut().zip(&base) {
                *v = b + dw;
            }
            kkt.values[kkt.slack_end..].fill(-dc);
            match kkt.factor.factor(&kkt.values) {
                Ok(inertia) => Ok(inertia.positive == nw && inertia.negative == m),
                Err(KktError::Singular) => Err(()),
                Err(_) => Err(()),
            }
        };
        let mut delta_c = 0.0;
        match attempt(self, 0.0, 0.0) {
            Ok(true) => return Some(0.0),
            Ok(false) => {}
            Err(()) => {
                delta_c = 1e-8 * mu.powf(0.25);
                if let Ok(true) = attempt(self, 0.0, delta_c) {
                    return Some(0.0);
                }
            }
        }
        let mut delta_w = if self.delta_w_last == 0.0 {
            DELTA_W_INIT
        } else {
            (self.delta_w_last / 3.0).max(1e-20)
        };
        let growth = if self.delta_w_last == 0.0 { 100.0 } else { 8.0 };
        while delta_w <= DELTA_W_MAX {
            match attempt(self, delta_w, delta_c) {
                Ok(true) => {
                    self.delta_w_last = delta_w;
                    return Some(delta_w);
                }
                Ok(false) => {}
                Err(()) => delta_c = delta_c.max(1e-8 * mu.powf(0.25)),
            }
            delta_w *= growth;
        }
        None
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
        let aty = s.jac_t_y(&s.y);
        for k in (0..s.n).filter(|&k| s.fixed[k]) {
            let r = (s.grad[k] + aty[k]) / s.obj_scale;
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
        SolveStatus::Cancelled => 5,
        _ => -100,
    }
}

/// The scaled problem and the start pushed into the bounds.
fn initial_state<'a>(
    nlp: &'a Nlp,
    start: &StartPoint,
    options: &InteriorPointOptions,
) -> Result<State<'a>, SolveError> {
    let (n, m) = (nlp.num_variables(), nlp.num_constraints());
    let mut x = match &start.x {
        Some(x) if x.len() != n => {
            return Err(SolveError::InvalidStart(format!(
                "{} values for {n} variables",
                x.len()
            )))
        }
        Some(x) => x.clone(),
        None => nlp.initial_point().to_vec(),
    };
    if let Some(v) = x.iter().find(|v| !v.is_finite()) {
        return Err(SolveError::InvalidStart(format!("{v} is not finite")));
    }
    let (xl, xu) = (nlp.variable_lower(), nlp.variable_upper());
    let fixed: Vec<bool> = (0..n).map(|k| xl[k] == xu[k]).collect();
    for k in 0..n {
        x[k] = if fixed[k] {
            xl[k]
        } else {
            push_inside(x[k], xl[k], xu[k], options.bound_push)
        };
    }
    let (gl, gu) = (nlp.constraint_lower(), nlp.constraint_upper());
    let mut slack_of = vec![None; m];
    let mut row_of_slack = Vec::new();
    for i in 0..m {
        if gl[i] != gu[i] {
            slack_of[i] = Some(row_of_slack.len());
            row_of_slack.push(i);
        }
    }
    let mut ws = nlp.workspace();
    let eval_err = |e: EvalError| SolveError::CallbackFailed {
        callback: e.kind.to_string(),
        reason: e.to_string(),
        iterations: 0,
    };
    // Gradient-based scaling at the start (Ipopt's default).
    let mut grad = vec![0.0; n];
    nlp.gradient(&x, &mut grad, &mut ws).map_err(eval_err)?;
    let mut jac = vec![0.0; nlp.jacobian_nnz()];
    nlp.jacobian_values(&x, &mut jac, &mut ws)
        .map_err(eval_err)?;
    let cap = options.scaling_max_gradient;
    let scale_of = |largest: f64| {
        if cap > 0.0 && largest > cap {
            cap / largest
        } else {
            1.0
        }
    };
    let obj_scale = scale_of(inf_norm(&grad));
    let mut row_max = vec![0.0f64; m];
    for (&r, &v) in nlp.jacobian_rows().iter().zip(&jac) {
        row_max[r] = row_max[r].max(v.abs());
    }
    let row_scale: Vec<f64> = row_max.iter().map(|&r| scale_of(r)).collect();
    let mut g = vec![0.0; m];
    nlp.constraints(&x, &mut g, &mut ws).map_err(eval_err)?;
    let ns = row_of_slack.len();
    let mut lower: Vec<f64> = (0..n)
        .map(|k| if fixed[k] { f64::NEG_INFINITY } else { xl[k] })
        .collect();
    let mut upper: Vec<f64> = (0..n)
        .map(|k| if fixed[k] { f64::INFINITY } else { xu[k] })
        .collect();
    let mut w = x;
    for &i in &row_of_slack {
        let (l, u) = (gl[i] * row_scale[i], gu[i] * row_scale[i]);
        lower.push(l);
        upper.push(u);
        w.push(push_inside(g[i] * row_scale[i], l, u, options.bound_push));
    }
    let eq_value = (0..m).map(|i| gl[i] * row_scale[i]).collect();
    let nw = n + ns;
    let zl = (0..nw)
        .map(|k| if lower[k].is_finite() { 1.0 } else { 0.0 })
        .collect();
    let zu = (0..nw)
        .map(|k| if upper[k].is_finite() { 1.0 } else { 0.0 })
        .collect();
    Ok(State {
        nlp,
        ws,
        n,
        m,
        slack_of,
        row_of_slack,
        obj_scale,
        row_scale,
        eq_value,
        lower,
        upper,
        fixed,
        w,
        y: vec![0.0; m],
        zl,
        zu,
        f: 0.0,
        grad: vec![0.0; n],
        g: vec![0.0; m],
        jac,
        timing: SolveTiming::default(),
        started: Instant::now(),
    })
}

/// The iterations; `Ok((status, name))` when they end normally.
fn iterate(
    s: &mut State<'_>,
    options: &InteriorPointOptions,
    monitor: &mut dyn SolveMonitor,
    log: &mut Vec<IterationRecord>,
) -> Result<(SolveStatus, &'static str), Stop> {
    let (n, m, nw) = (s.n, s.m, s.nw());
    let x0 = s.w[..n].to_vec();
    let mut g = vec![0.0; m];
    s.f = s.values(&x0, &mut g)?;
    s.g = g;
    s.derivatives()?;
    let mut kkt = Kkt::new(s).map_err(|_| Stop::Done(SolveStatus::BackendError, "kkt"))?;
    initial_multipliers(s, &mut kkt);
    let mut mu = options.mu_init;
    let mut c = vec![0.0; m];
    s.residual_into(&s.w, &s.g, &mut c);
    let theta0 = c.iter().map(|v| v.abs()).sum::<f64>();
    let theta_max = 1e4 * theta0.max(1.0);
    let theta_min = 1e-4 * theta0.max(1.0);
    let mut filter: Vec<(f64, f64)> = Vec::new();
    let mut free_mode = options.barrier == BarrierUpdate::Adaptive;
    let mut references: Vec<f64> = Vec::with_capacity(REFERENCES);
    let mut hess = vec![0.0; s.nlp.hessian_nnz()];
    let mut record = IterationRecord {
        iteration: 0,
        objective: s.f / s.obj_scale,
        primal_infeasibility: 0.0,
        dual_infeasibility: 0.0,
        mu,
        step_norm: 0.0,
        regularization: 0.0,
        alpha_dual: 0.0,
        alpha_primal: 0.0,
        line_search_trials: 0,
        restoration: false,
    };
    for iteration in 0..=options.max_iterations {
        s.residual_into(&s.w, &s.g, &mut c);
        let (err, primal, dual) = s.error(&c, 0.0);
        record.iteration = iteration;
        record.objective = s.f / s.obj_scale;
        record.primal_infeasibility = primal;
        record.dual_infeasibility = dual;
        record.mu = mu;
        log.push(record);
        if monitor.on_iteration(&record) == Control::Stop {
            return Ok((SolveStatus::Cancelled, "Cancelled"));
        }
        if err <= options.tolerance {
            return Ok((SolveStatus::Optimal, "Solve_Succeeded"));
        }
        if iteration == options.max_iterations {
            return Ok((SolveStatus::IterationLimit, "Maximum_Iterations_Exceeded"));
        }
        if options
            .max_seconds
            .is_some_and(|t| s.started.elapsed().as_secs_f64() > t)
        {
            return Ok((SolveStatus::TimeLimit, "Maximum_CpuTime_Exceeded"));
        }
        let floor = (options.tolerance / 10.0).max(options.mu_min);
        if free_mode {
            // Sufficient progress of the optimality error, or monotone updates for a while.
            let reference = references
                .iter()
                .fold(f64::NEG_INFINITY, |a: f64, b| a.max(*b));
            if references.len() == REFERENCES && err > 0.9999 * reference {
                free_mode = false;
                mu = floor.max(0.8 * average_complementarity(s));
                filter.clear();
            } else {
                if references.len() == REFERENCES {
                    references.remove(0);
                }
                references.push(err);
            }
        }
        if !free_mode {
            // Fiacco–McCormick: while the barrier problem is solved well enough.
            while mu > floor && s.error(&c, mu).0 <= KAPPA_EPS * mu {
                mu = floor.max((KAPPA_MU * mu).min(mu.powf(THETA_MU)));
                filter.clear();
                if options.barrier == BarrierUpdate::Adaptive {
                    free_mode = true;
                    references.clear();
                }
            }
        }
        // The Newton system.
        let x = s.w[..n].to_vec();
        let lambda: Vec<f64> = (0..m).map(|i| s.y[i] * s.row_scale[i]).collect();
        let obj_scale = s.obj_scale;
        s.timed(EvalKind::Hessian, |nlp, ws| {
            nlp.hessian_values(&x, obj_scale, &lambda, &mut hess, ws)
        })?;
        let mut sigma = vec![0.0; nw];
        for k in 0..nw {
            if s.lower[k].is_finite() {
                sigma[k] += s.zl[k] / (s.w[k] - s.lower[k]);
            }
            if s.upper[k].is_finite() {
                sigma[k] += s.zu[k] / (s.upper[k] - s.w[k]);
            }
        }
        kkt.fill(s, &hess, &sigma);
        let kkt_started = Instant::now();
        let delta_w = kkt.factor_corrected(nw, m, mu);
        record_kkt(&mut s.timing.linear_factorizations, kkt_started);
        let Some(delta_w) = delta_w else {
            return Err(Stop::Done(
                SolveStatus::NumericalFailure,
                "Error_In_Step_Computation",
            ));
        };
        if free_mode {
            // LOQO's rule (Vanderbei & Shanno 1999): the spread of the complementarity
            // products sets the centring, σ = 0.1 min(0.05 (1 − ξ)/ξ, 2)³, ξ = min / average.
            let (now, smallest) = complementarity_spread(s);
            let xi = (smallest / now.max(f64::MIN_POSITIVE)).clamp(1e-300, 1.0);
            let sigma = 0.1 * (0.05 * (1.0 - xi) / xi).min(2.0).powi(3);
            let proposed = (sigma * now).clamp(floor, 1e5);
            if proposed != mu {
                mu = proposed;
                filter.clear();
            }
        }
        let tau = TAU_MIN.max(1.0 - mu);
        let step = newton_step(s, &mut kkt, mu, &c)?;
        let (alpha_max, alpha_z) = step.fraction_to_boundary(s, tau);
        let NewtonStep {
            dw,
            dy,
            dzl,
            dzu,
            grad_phi,
            rhs_w,
        } = step;
        let step = LineSearchInput {
            dw: &dw,
            grad_phi: &grad_phi,
            rhs_w: &rhs_w,
            alpha_max,
            tau,
            mu,
            theta_max,
            theta_min,
        };
        let (alpha, trials, accepted) = line_search(s, &mut kkt, &step, &c, &mut filter)?;
        let Some(trial) = accepted else {
            return Err(Stop::Done(
                SolveStatus::NumericalFailure,
                "Search_Direction_Becomes_Too_Small",
            ));
        };
        // Take the step.
        s.w = trial.w;
        s.f = trial.f;
        s.g = trial.g;
        for i in 0..m {
            s.y[i] += alpha * dy[i];
        }
        for k in 0..nw {
            if s.lower[k].is_finite() {
                let d = s.w[k] - s.lower[k];
                let z = s.zl[k] + alpha_z * dzl[k];
                s.zl[k] = z.clamp(mu / (KAPPA_SIGMA * d), KAPPA_SIGMA * mu / d);
            }
            if s.upper[k].is_finite() {
                let d = s.upper[k] - s.w[k];
                let z = s.zu[k] + alpha_z * dzu[k];
                s.zu[k] = z.clamp(mu / (KAPPA_SIGMA * d), KAPPA_SIGMA * mu / d);
            }
        }
        s.derivatives()?;
        record.step_norm = alpha * inf_norm(&dw);
        record.regularization = delta_w;
        record.alpha_primal = alpha;
        record.alpha_dual = alpha_z;
        record.line_search_trials = trials;
    }
    Ok((SolveStatus::IterationLimit, "Maximum_Iterations_Exceeded"))
}

/// A Newton step of the barrier problem at one `μ`.
struct NewtonStep {
    dw: Vec<f64>,
    dy: Vec<f64>,
    dzl: Vec<f64>,
    dzu: Vec<f64>,
    /// `∇φ_μ` at the current point.
    grad_phi: Vec<f64>,
    /// `−(∇φ_μ + Aᵀy)`, the first block of the right-hand side.
    rhs_w: Vec<f64>,
}

impl NewtonStep {
    /// The largest primal and dual step sizes that keep a fraction `tau` of the distance to
    /// the bounds.
    fn fraction_to_boundary(&self, s: &State<'_>, tau: f64) -> (f64, f64) {
        let alpha_p = primal_fraction_to_boundary(s, &self.dw, tau);
        let mut alpha_d: f64 = 1.0;
        for k in 0..s.nw() {
            if self.dzl[k] < 0.0 {
                alpha_d = alpha_d.min(-tau * s.zl[k] / self.dzl[k]);
            }
            if self.dzu[k] < 0.0 {
                alpha_d = alpha_d.min(-tau * s.zu[k] / self.dzu[k]);
            }
        }
        (alpha_p, alpha_d)
    }
}

/// The largest step `α ≤ 1` along `d` that keeps a fraction `tau` of every distance to a
/// bound.
fn primal_fraction_to_boundary(s: &State<'_>, d: &[f64], tau: f64) -> f64 {
    let mut alpha: f64 = 1.0;
    for k in 0..s.nw() {
        if s.lower[k].is_finite() && d[k] < 0.0 {
            alpha = alpha.min(-tau * (s.w[k] - s.lower[k]) / d[k]);
        }
        if s.upper[k].is_finite() && d[k] > 0.0 {
            alpha = alpha.min(tau * (s.upper[k] - s.w[k]) / d[k]);
        }
    }
    alpha
}

/// The average and the smallest complementarity product over the finite bounds.
fn complementarity_spread(s: &State<'_>) -> (f64, f64) {
    let (mut sum, mut count, mut smallest) = (0.0, 0usize, f64::INFINITY);
    for k in 0..s.nw() {
        if s.lower[k].is_finite() {
            let p = (s.w[k] - s.lower[k]) * s.zl[k];
            sum += p;
            count += 1;
            smallest = smallest.min(p);
        }
        if s.upper[k].is_finite() {
            let p = (s.upper[k] - s.w[k]) * s.zu[k];
            sum += p;
            count += 1;
            smallest = smallest.min(p);
        }
    }
    (sum / count.max(1) as f64, smallest)
}

/// The average complementarity `(w − l) z_L`, `(u − w) z_U` over the finite bounds.
fn average_complementarity(s: &State<'_>) -> f64 {
    complementarity_spread(s).0
}

/// The Newton step at `mu` with the factorisation in `kkt`.
fn newton_step(s: &mut State<'_>, kkt: &mut Kkt, mu: f64, c: &[f64]) -> Result<NewtonStep, Stop> {
    let (n, nw) = (s.n, s.nw());
    let aty = s.jac_t_y(&s.y);
    let mut grad_phi = vec![0.0; nw];
    for k in 0..nw {
        grad_phi[k] = if k < n { s.grad[k] } else { 0.0 };
        if s.lower[k].is_finite() {
            grad_phi[k] -= mu / (s.w[k] - s.lower[k]);
        }
        if s.upper[k].is_finite() {
            grad_phi[k] += mu / (s.upper[k] - s.w[k]);
        }
    }
    let rhs_w: Vec<f64> = (0..nw)
        .map(|k| {
            if k < n && s.fixed[k] {
                0.0
            } else {
                -(grad_phi[k] + aty[k])
            }
        })
        .collect();
    let mut rhs = rhs_w.clone();
    rhs.extend(c.iter().map(|v| -v));
    let started = Instant::now();
    let solved = kkt.factor.solve(&mut rhs);
    record_kkt(&mut s.timing.linear_solves, started);
    if solved.is_err() || rhs.iter().any(|v| !v.is_finite()) {
        return Err(Stop::Done(
            SolveStatus::NumericalFailure,
            "Error_In_Step_Computation",
        ));
    }
    let dy = rhs.split_off(nw);
    let dw = rhs;
    let mut dzl = vec![0.0; nw];
    let mut dzu = vec![0.0; nw];
    for k in 0..nw {
        if s.lower[k].is_finite() {
            let d = s.w[k] - s.lower[k];
            dzl[k] = mu / d - s.zl[k] - s.zl[k] / d * dw[k];
        }
        if s.upper[k].is_finite() {
            let d = s.upper[k] - s.w[k];
            dzu[k] = mu / d - s.zu[k] + s.zu[k] / d * dw[k];
        }
    }
    Ok(NewtonStep {
        dw,
        dy,
        dzl,
        dzu,
        grad_phi,
        rhs_w,
    })
}

/// Ipopt's least-squares start of the constraint multipliers: `y` of
/// `[I Aᵀ; A 0] (d, y) = (−(∇f − z_L + z_U), 0)`, kept only when `‖y‖∞ ≤ 1000` (Ipopt's
/// `constr_mult_init_max`; otherwise `y = 0`).
fn initial_multipliers(s: &mut State<'_>, kkt: &mut Kkt) {
    let (n, nw, m) = (s.n, s.nw(), s.m);
    if m == 0 {
        return;
    }
    let hess = vec![0.0; kkt.hess_end];
    kkt.fill(s, &hess, &vec![1.0; nw]);
    kkt.values[kkt.slack_end..].fill(0.0);
    let started = Instant::now();
    let factored = kkt.factor.factor(&kkt.values);
    record_kkt(&mut s.timing.linear_factorizations, started);
    if factored.is_err() {
        return;
    }
    let mut rhs: Vec<f64> = (0..nw)
        .map(|k| {
            let gf = if k < n { s.grad[k] } else { 0.0 };
            if k < n && s.fixed[k] {
                0.0
            } else {
                -(gf - s.zl[k] + s.zu[k])
            }
        })
        .collect();
    rhs.extend(std::iter::repeat_n(0.0, m));
    if kkt.factor.solve(&mut rhs).is_ok() {
        let y = &rhs[nw..];
        if y.iter().all(|v| v.is_finite()) && inf_norm(y) <= 1e3 {
            s.y.copy_from_slice(y);
        }
    }
}

fn record_kkt(slot: &mut CallbackTime, started: Instant) {
    slot.calls += 1;
    slot.seconds += started.elapsed().as_secs_f64();
}

/// What the line search needs of the step.
struct LineSearchInput<'d> {
    dw: &'d [f64],
    grad_phi: &'d [f64],
    /// The first block of the Newton system's right-hand side, `−(∇φ_μ + Aᵀy)`.
    rhs_w: &'d [f64],
    alpha_max: f64,
    tau: f64,
    mu: f64,
    theta_max: f64,
    theta_min: f64,
}

/// An accepted trial point.
struct Trial {
    w: Vec<f64>,
    f: f64,
    g: Vec<f64>,
}

/// Ipopt's filter line search with one second-order correction; returns the step size, the
/// trials and the accepted point (`None` when the step size falls below its minimum).
fn line_search(
    s: &mut State<'_>,
    kkt: &mut Kkt,
    step: &LineSearchInput<'_>,
    c: &[f64],
    filter: &mut Vec<(f64, f64)>,
) -> Result<(f64, usize, Option<Trial>), Stop> {
    let (n, m, nw) = (s.n, s.m, s.nw());
    let theta = c.iter().map(|v| v.abs()).sum::<f64>();
    let phi = s.barrier(s.f, &s.w, step.mu).unwrap_or(f64::INFINITY);
    let slope: f64 = step.grad_phi.iter().zip(step.dw).map(|(a, b)| a * b).sum();
    let alpha_min = if slope < 0.0 {
        GAMMA_ALPHA
            * GAMMA_THETA
                .min(GAMMA_PHI * theta / -slope)
                .min(if theta > 0.0 {
                    DELTA * theta.powf(S_THETA) / (-slope).powf(S_PHI)
                } else {
                    f64::INFINITY
                })
    } else {
        GAMMA_ALPHA * GAMMA_THETA
    };
    // A step that changes nothing (converged to round-off) is taken whole.
    let tiny = (0..nw).all(|k| step.dw[k].abs() <= 1e-15 * (1.0 + s.w[k].abs()));
    let mut alpha = step.alpha_max;
    let mut trials = 0;
    let mut g = vec![0.0; m];
    let mut ct = vec![0.0; m];
    let mut soc_done = false;
    loop {
        trials += 1;
        let w: Vec<f64> = (0..nw).map(|k| s.w[k] + alpha * step.dw[k]).collect();
        let evaluated = s.values(&w[..n], &mut g);
        if let Ok(f) = evaluated {
            s.residual_into(&w, &g, &mut ct);
            let theta_t = ct.iter().map(|v| v.abs()).sum::<f64>();
            if let Some(phi_t) = s.barrier(f, &w, step.mu) {
                let ok =
                    tiny || acceptable((theta, phi), (theta_t, phi_t), alpha, slope, step, filter);
                if ok {
                    return Ok((alpha, trials, Some(Trial { w, f, g: g.clone() })));
                }
                // One second-order correction at the first trial when θ grew.
                if !soc_done && alpha == step.alpha_max && theta_t >= theta {
                    soc_done = true;
                    let soc = Correction {
                        c,
                        trial_c: &ct,
                        alpha,
                        current: (theta, phi),
                        slope,
                    };
                    if let Some((alpha_soc, trial)) =
                        second_order_correction(s, kkt, step, &soc, filter)?
                    {
                        return Ok((alpha_soc, trials + 1, Some(trial)));
                    }
                }
            }
        }
        alpha *= 0.5;
        if alpha < alpha_min {
            return Ok((alpha, trials, None));
        }
    }
}

/// The acceptance test of the filter line search; on an h-type acceptance the filter grows.
fn acceptable(
    (theta, phi): (f64, f64),
    (theta_t, phi_t): (f64, f64),
    alpha: f64,
    slope: f64,
    step: &LineSearchInput<'_>,
    filter: &mut Vec<(f64, f64)>,
) -> bool {
    if theta_t > step.theta_max {
        return false;
    }
    if filter.iter().any(|&(tj, pj)| theta_t >= tj && phi_t >= pj) {
        return false;
    }
    let switching = slope < 0.0
        && alpha * (-slope).powf(S_PHI) > DELTA * theta.powf(S_THETA)
        && theta <= step.theta_min;
    if switching {
        return phi_t <= phi + ETA_PHI * alpha * slope;
    }
    if theta_t <= (1.0 - GAMMA_THETA) * theta || phi_t <= phi - GAMMA_PHI * theta {
        filter.push(((1.0 - GAMMA_THETA) * theta, phi - GAMMA_PHI * theta));
        return true;
    }
    false
}

/// The residuals a second-order correction starts from.
struct Correction<'c> {
    /// `c(w)` at the current point.
    c: &'c [f64],
    /// `c(w + α d)` at the rejected trial.
    trial_c: &'c [f64],
    alpha: f64,
    /// `(θ, φ)` at the current point.
    current: (f64, f64),
    slope: f64,
}

/// Ipopt's second-order correction: the step `d_soc` of the same Newton matrix with the
/// constraint residual `α c(w) + c(w + α d)`, cut by the fraction to the boundary, tried once.
fn second_order_correction(
    s: &mut State<'_>,
    kkt: &mut Kkt,
    step: &LineSearchInput<'_>,
    soc: &Correction<'_>,
    filter: &mut Vec<(f64, f64)>,
) -> Result<Option<(f64, Trial)>, Stop> {
    let (n, m, nw) = (s.n, s.m, s.nw());
    let mut rhs = step.rhs_w.to_vec();
    rhs.extend((0..m).map(|i| -(soc.alpha * soc.c[i] + soc.trial_c[i])));
    let started = Instant::now();
    let solved = kkt.factor.solve(&mut rhs);
    record_kkt(&mut s.timing.linear_solves, started);
    if solved.is_err() || rhs.iter().any(|v| !v.is_finite()) {
        return Ok(None);
    }
    let d = &rhs[..nw];
    let alpha = primal_fraction_to_boundary(s, d, step.tau);
    let w: Vec<f64> = (0..nw).map(|k| s.w[k] + alpha * d[k]).collect();
    let mut g = vec![0.0; m];
    let Ok(f) = s.values(&w[..n], &mut g) else {
        return Ok(None);
    };
    let mut ct = vec![0.0; m];
    s.residual_into(&w, &g, &mut ct);
    let theta_t = ct.iter().map(|v| v.abs()).sum::<f64>();
    let Some(phi_t) = s.barrier(f, &w, step.mu) else {
        return Ok(None);
    };
    if acceptable(
        soc.current,
        (theta_t, phi_t),
        soc.alpha,
        soc.slope,
        step,
        filter,
    ) {
        return Ok(Some((alpha, Trial { w, f, g })));
    }
    Ok(None)
}
