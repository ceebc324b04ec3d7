//! The scaled problem and the iterate: slacks, scaling, bounds, evaluations, residuals, the
//! barrier function and the optimality error; the start pushed into the bounds.

// The iterate lives in parallel arrays (w, its bounds, z_L, z_U, the step): loops over their
// index read as the formulas do, where zipping four or five iterators would not.
#![allow(clippy::needless_range_loop)]

use std::time::Instant;

use super::InteriorPointOptions;
use crate::nlp::{
    EvalError, EvalKind, Nlp, SolveError, SolveStatus, SolveTiming, StartPoint, Workspace,
};

/// Scale of the optimality error's dual and complementarity parts (Ipopt's `s_max`).
const S_MAX: f64 = 100.0;

/// Ipopt's `kappa_sigma`: a bound multiplier stays within this factor of `μ / distance`.
const KAPPA_SIGMA: f64 = 1e10;

/// `z` kept within a factor [`KAPPA_SIGMA`] of `μ / d` (`d` the distance to its bound).
pub(super) fn clamped_multiplier(z: f64, d: f64, mu: f64) -> f64 {
    z.clamp(mu / (KAPPA_SIGMA * d), KAPPA_SIGMA * mu / d)
}

/// Why a solve stopped inside the iteration.
pub(super) enum Stop {
    Done(SolveStatus, &'static str),
    Eval(EvalError),
}

impl From<EvalError> for Stop {
    fn from(e: EvalError) -> Self {
        Stop::Eval(e)
    }
}

/// The scaled problem and the iterate.
pub(super) struct State<'a> {
    pub(super) nlp: &'a Nlp,
    pub(super) ws: Workspace,
    pub(super) n: usize,
    pub(super) m: usize,
    /// Slack index of each row (`None` for equality rows).
    pub(super) slack_of: Vec<Option<usize>>,
    /// Row of each slack.
    pub(super) row_of_slack: Vec<usize>,
    pub(super) obj_scale: f64,
    pub(super) row_scale: Vec<f64>,
    /// Scaled right-hand side of equality rows.
    pub(super) eq_value: Vec<f64>,
    pub(super) lower: Vec<f64>,
    pub(super) upper: Vec<f64>,
    /// Variables with equal bounds: kept at their value, outside the Newton steps (Ipopt's
    /// `make_parameter`).
    pub(super) fixed: Vec<bool>,
    // iterate
    pub(super) w: Vec<f64>,
    pub(super) y: Vec<f64>,
    pub(super) zl: Vec<f64>,
    pub(super) zu: Vec<f64>,
    /// The multipliers came from the start (a warm start).
    pub(super) warm: bool,
    // evaluations at w
    pub(super) f: f64,
    pub(super) grad: Vec<f64>,
    pub(super) g: Vec<f64>,
    pub(super) jac: Vec<f64>,
    /// `Aᵀy` (length `nw`) for the Jacobian `jac` and the multipliers `y`: set by
    /// [`State::refresh_aty`], which the iteration calls at its top, after the step changed
    /// both (read by the optimality error, the barrier update and the Newton step).
    pub(super) aty: Vec<f64>,
    pub(super) timing: SolveTiming,
    pub(super) started: Instant,
}

impl<'a> State<'a> {
    pub(super) fn nw(&self) -> usize {
        self.w.len()
    }

    pub(super) fn timed<T>(
        &mut self,
        kind: EvalKind,
        eval: impl FnOnce(&Nlp, &mut Workspace) -> T,
    ) -> T {
        let started = Instant::now();
        let out = eval(self.nlp, &mut self.ws);
        self.timing.record(kind, started.elapsed());
        out
    }

    /// Scaled objective and constraints at `x` into `(f, g)`.
    pub(super) fn values(&mut self, x: &[f64], g: &mut [f64]) -> Result<f64, EvalError> {
        let f = self.timed(EvalKind::Objective, |nlp, ws| nlp.objective(x, ws))?;
        self.timed(EvalKind::Constraints, |nlp, ws| nlp.constraints(x, g, ws))?;
        for (gi, s) in g.iter_mut().zip(&self.row_scale) {
            *gi *= s;
        }
        Ok(self.obj_scale * f)
    }

    /// Gradient and Jacobian at the current `w` (scaled).
    pub(super) fn derivatives(&mut self) -> Result<(), EvalError> {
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
    pub(super) fn residual_into(&self, w: &[f64], g: &[f64], c: &mut [f64]) {
        for i in 0..self.m {
            c[i] = g[i]
                - match self.slack_of[i] {
                    Some(k) => w[self.n + k],
                    None => self.eq_value[i],
                };
        }
    }

    /// The barrier function `φ_μ(w)` for objective value `f`; `None` outside the bounds.
    pub(super) fn barrier(&self, f: f64, w: &[f64], mu: f64) -> Option<f64> {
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

    /// The Hessian of the scaled Lagrangian at the current `w`, `obj_factor ∇²f + Σ y_i ∇²c_i`
    /// (the multipliers unscaled into `lambda`, a work vector), into `hess`.
    pub(super) fn hessian_into(
        &mut self,
        obj_factor: f64,
        lambda: &mut Vec<f64>,
        hess: &mut [f64],
    ) -> Result<(), EvalError> {
        lambda.clear();
        lambda.extend(self.y.iter().zip(&self.row_scale).map(|(y, r)| y * r));
        let started = Instant::now();
        let x = &self.w[..self.n];
        let out = self
            .nlp
            .hessian_values(x, obj_factor, lambda, hess, &mut self.ws);
        self.timing.record(EvalKind::Hessian, started.elapsed());
        out
    }

    /// Adds the bound terms `z_L / (w − l) + z_U / (u − w)` of the Newton system's diagonal
    /// to `sigma` (length `nw`).
    pub(super) fn add_bound_sigma(&self, sigma: &mut [f64]) {
        for k in 0..self.nw() {
            if self.lower[k].is_finite() {
                sigma[k] += self.zl[k] / (self.w[k] - self.lower[k]);
            }
            if self.upper[k].is_finite() {
                sigma[k] += self.zu[k] / (self.upper[k] - self.w[k]);
            }
        }
    }

    /// Adds the barrier terms' gradient, `−μ / (w − l) + μ / (u − w)`, to `grad`.
    pub(super) fn add_barrier_gradient(&self, mu: f64, grad: &mut [f64]) {
        for k in 0..self.nw() {
            if self.lower[k].is_finite() {
                grad[k] -= mu / (self.w[k] - self.lower[k]);
            }
            if self.upper[k].is_finite() {
                grad[k] += mu / (self.upper[k] - self.w[k]);
            }
        }
    }

    /// The first block of the Newton system's right-hand side, `−(∇φ + Aᵀy)` (0 for fixed
    /// variables), for the barrier function's gradient `grad_phi`.
    pub(super) fn newton_rhs_w(&self, grad_phi: &[f64]) -> Vec<f64> {
        (0..self.nw())
            .map(|k| {
                if k < self.n && self.fixed[k] {
                    0.0
                } else {
                    -(grad_phi[k] + self.aty[k])
                }
            })
            .collect()
    }

    /// Moves the bound multipliers by `alpha` along `(dzl, dzu)`, each kept within
    /// [`clamped_multiplier`]'s band around `μ / distance`.
    pub(super) fn step_bound_multipliers(
        &mut self,
        alpha: f64,
        (dzl, dzu): (&[f64], &[f64]),
        mu: f64,
    ) {
        for k in 0..self.nw() {
            if self.lower[k].is_finite() {
                let d = self.w[k] - self.lower[k];
                self.zl[k] = clamped_multiplier(self.zl[k] + alpha * dzl[k], d, mu);
            }
            if self.upper[k].is_finite() {
                let d = self.upper[k] - self.w[k];
                self.zu[k] = clamped_multiplier(self.zu[k] + alpha * dzu[k], d, mu);
            }
        }
    }

    /// The iteration or time limit of `options`, when reached at `iteration`.
    pub(super) fn limit_reached(
        &self,
        iteration: usize,
        options: &InteriorPointOptions,
    ) -> Option<(SolveStatus, &'static str)> {
        if iteration >= options.max_iterations {
            return Some((SolveStatus::IterationLimit, "Maximum_Iterations_Exceeded"));
        }
        options
            .max_seconds
            .is_some_and(|t| self.started.elapsed().as_secs_f64() > t)
            .then_some((SolveStatus::TimeLimit, "Maximum_CpuTime_Exceeded"))
    }

    /// Sets [`State::aty`] to `Aᵀ y` for the current Jacobian (of `c` in `w`) and `y`.
    pub(super) fn refresh_aty(&mut self) {
        let out = &mut self.aty;
        out.clear();
        out.resize(self.w.len(), 0.0);
        let (rows, cols) = (self.nlp.jacobian_rows(), self.nlp.jacobian_cols());
        for ((&r, &c), &v) in rows.iter().zip(cols).zip(&self.jac) {
            out[c] += v * self.y[r];
        }
        for (k, &i) in self.row_of_slack.iter().enumerate() {
            out[self.n + k] -= self.y[i];
        }
    }

    /// The gradient of the Lagrangian in `w`, `∇f + Aᵀy − z_L + z_U` (0 for fixed variables),
    /// with `Aᵀy` from [`State::aty`].
    pub(super) fn lagrangian_gradient(&self) -> Vec<f64> {
        let mut l = self.aty.clone();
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
    pub(super) fn error(&self, c: &[f64], mu: f64) -> (f64, f64, f64) {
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

pub(super) fn inf_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// A start `v` pushed into `[l, u]` (Ipopt's `bound_push` / `bound_frac` rule).
pub(super) fn push_inside(v: f64, l: f64, u: f64, push: f64) -> f64 {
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

/// The scaled problem and the start pushed into the bounds.
pub(super) fn initial_state<'a>(
    nlp: &'a Nlp,
    start: &StartPoint,
    options: &InteriorPointOptions,
) -> Result<State<'a>, SolveError> {
    let (n, m) = (nlp.num_variables(), nlp.num_constraints());
    let mut x = start.primal(nlp)?;
    let warm = if options.warm_start {
        start.checked_multipliers(nlp)?
    } else {
        None
    };
    let push = if warm.is_some() {
        options.warm_start_push
    } else {
        options.bound_push
    };
    let (xl, xu) = (nlp.variable_lower(), nlp.variable_upper());
    let fixed: Vec<bool> = (0..n).map(|k| xl[k] == xu[k]).collect();
    for k in 0..n {
        x[k] = if fixed[k] {
            xl[k]
        } else {
            push_inside(x[k], xl[k], xu[k], push)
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
        w.push(push_inside(g[i] * row_scale[i], l, u, push));
    }
    let eq_value = (0..m).map(|i| gl[i] * row_scale[i]).collect();
    let nw = n + ns;
    let mut zl: Vec<f64> = (0..nw)
        .map(|k| if lower[k].is_finite() { 1.0 } else { 0.0 })
        .collect();
    let mut zu: Vec<f64> = (0..nw)
        .map(|k| if upper[k].is_finite() { 1.0 } else { 0.0 })
        .collect();
    let mut y = vec![0.0; m];
    if let Some(mult) = warm {
        // Scaled as the problem: y = λ σ_f / σ_i, z = z σ_f; a slack's bound multipliers
        // carry its row's multiplier (z_U − z_L = y).
        for i in 0..m {
            y[i] = mult.constraints[i] * obj_scale / row_scale[i];
        }
        let smallest = options.warm_start_push;
        for k in 0..nw {
            let (l, u) = if k < n {
                (
                    mult.lower_bounds[k] * obj_scale,
                    mult.upper_bounds[k] * obj_scale,
                )
            } else {
                let yi = y[row_of_slack[k - n]];
                ((-yi).max(0.0), yi.max(0.0))
            };
            if lower[k].is_finite() {
                zl[k] = l.max(smallest);
            }
            if upper[k].is_finite() {
                zu[k] = u.max(smallest);
            }
        }
    }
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
        y,
        zl,
        zu,
        warm: warm.is_some(),
        f: 0.0,
        grad: vec![0.0; n],
        g: vec![0.0; m],
        aty: Vec::new(),
        jac,
        timing: SolveTiming::default(),
        started: Instant::now(),
    })
}
