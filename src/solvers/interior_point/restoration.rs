//! The feasibility restoration phase (Wächter & Biegler 2006, §3.3): when the filter line
//! search finds no acceptable step size, the iteration minimises the constraint violation
//! instead, close to where it stopped, until a point is found that the filter accepts.
//!
//! The restoration problem, on the scaled problem's variables `w` (with their bounds):
//!
//! `min ρ Σ (p + n) + ζ/2 ‖D_R (w − w_R)‖²  s.t.  c(w) − p + n = 0,  p, n ≥ 0`
//!
//! with Ipopt's constants: `ρ = 1000`, `ζ = √μ_R`, `D_R = diag(min(1, 1/|w_R|))`, `w_R` the
//! point where the line search failed and `μ_R = max(μ, ‖c(w_R)‖∞)`. It is solved by the same
//! primal-dual interior-point iteration: `p` and `n` start at Ipopt's closed form (eq. 33 of
//! the paper: the minimiser of the barrier problem in `p, n` for fixed `w`), and they are
//! eliminated from each Newton system, which then has the pattern of the original one
//! (Ipopt's `RestoAugSystemSolver`): the Hessian of the constraints (no objective) plus
//! `ζ D_R²` in the first block and `−(Σ_p⁻¹ + Σ_n⁻¹)` on the constraint diagonal. Its barrier
//! parameter falls by Fiacco–McCormick; its steps are accepted by a filter line search of
//! its own (no second-order correction).
//!
//! The phase ends when the original problem's infeasibility fell below `0.9` times its value at
//! `w_R` and the original filter accepts the point; the multipliers of the restoration
//! problem's constraints become the original ones (Ipopt's default), and bound multipliers
//! above 1000 are reset to 1 (Ipopt's `bound_mult_reset_threshold`). It fails, as Ipopt's does,
//! when it converges without reducing the infeasibility (a point of local infeasibility) or
//! runs out of iterations.

// The iterate lives in parallel arrays (w, its bounds, z_L, z_U, p, n, the step): loops over
// their index read as the formulas do.
#![allow(clippy::needless_range_loop)]

use std::time::Instant;

use super::barrier::{monotone_decrease, KAPPA_EPS, TAU_MIN};
use super::kkt::{record_kkt, Kkt};
use super::line_search::{acceptable, LineSearchInput};
use super::state::{clamped_multiplier, inf_norm, State, Stop};
use super::step::{bound_multiplier_steps, dual_fraction_to_boundary, primal_fraction_to_boundary};
use super::InteriorPointOptions;
use crate::nlp::{Control, IterationRecord, SolveMonitor, SolveStatus};

/// Ipopt's `resto_penalty_parameter`.
const RHO: f64 = 1000.0;
/// Ipopt's `required_infeasibility_reduction`.
const KAPPA_RESTO: f64 = 0.9;
/// Ipopt's `bound_mult_reset_threshold`.
const BOUND_MULT_RESET: f64 = 1000.0;
/// The smallest step size before the restoration's own line search gives up.
const ALPHA_MIN: f64 = 1e-12;

/// Where the restoration phase starts and what it must reach.
pub(super) struct RestorationStart<'f> {
    /// The barrier parameter of the original problem.
    pub(super) mu: f64,
    /// The original problem's filter (augmented with the current point on entry).
    pub(super) filter: &'f mut Vec<(f64, f64)>,
    /// The original problem's `θ_max` (points above it are never accepted).
    pub(super) theta_max: f64,
}

/// The restoration iterate beyond `w`: the elastic variables and their multipliers.
struct Elastic {
    p: Vec<f64>,
    n: Vec<f64>,
    zp: Vec<f64>,
    zn: Vec<f64>,
}

/// Runs the restoration phase from the current point of `s`; on success `s` holds the
/// restored point (its evaluations and derivatives), with multipliers for the original
/// problem. Each restoration iteration is logged and counts as an iteration.
pub(super) fn restore(
    s: &mut State<'_>,
    kkt: &mut Kkt,
    start: RestorationStart<'_>,
    options: &InteriorPointOptions,
    monitor: &mut dyn SolveMonitor,
    log: &mut Vec<IterationRecord>,
) -> Result<(), Stop> {
    let (n, m, nw) = (s.n, s.m, s.nw());
    let mut c = vec![0.0; m];
    s.residual_into(&s.w, &s.g, &mut c);
    let theta_r = l1(&c);
    let phi_r = s.barrier(s.f, &s.w, start.mu).unwrap_or(f64::INFINITY);
    start.filter.push((theta_r, phi_r));
    let w_r = s.w.clone();
    let d_r: Vec<f64> = w_r.iter().map(|v| 1.0f64.min(1.0 / v.abs())).collect();
    let mut mu = start.mu.max(inf_norm(&c));
    let floor = (options.tolerance / 10.0).max(options.mu_min);
    let mut el = Elastic::start(&c, mu);
    for k in 0..nw {
        s.zl[k] = s.zl[k].min(RHO);
        s.zu[k] = s.zu[k].min(RHO);
    }
    s.y.iter_mut().for_each(|y| *y = 0.0);
    let mut filter: Vec<(f64, f64)> = Vec::new();
    let mut hess = vec![0.0; s.nlp.hessian_nnz()];
    let (mut lambda, mut sigma): (Vec<f64>, Vec<f64>) = (Vec::new(), Vec::new());
    let proximity = |w: &[f64], zeta: f64| -> (f64, Vec<f64>) {
        // ζ/2 ‖D_R (w − w_R)‖² and its gradient ζ D_R² (w − w_R), with ζ = √μ (Ipopt's
        // `RestoIpoptNLP`: `eta_factor` 1, `eta_mu_exponent` 0.5)
        let grad: Vec<f64> = (0..nw)
            .map(|k| zeta * d_r[k] * d_r[k] * (w[k] - w_r[k]))
            .collect();
        let value = (0..nw)
            .map(|k| 0.5 * zeta * (d_r[k] * (w[k] - w_r[k])).powi(2))
            .sum();
        (value, grad)
    };
    for steps in 0usize.. {
        let iteration = log.len();
        s.refresh_aty();
        s.residual_into(&s.w, &s.g, &mut c);
        let (_, mut grad_psi) = proximity(&s.w, mu.sqrt());
        let error = el.error(s, &c, &grad_psi, 0.0);
        let record = IterationRecord {
            iteration,
            objective: s.f / s.obj_scale,
            primal_infeasibility: inf_norm(&c),
            dual_infeasibility: error,
            mu,
            step_norm: 0.0,
            regularization: 0.0,
            alpha_dual: 0.0,
            alpha_primal: 0.0,
            line_search_trials: 0,
            restoration: true,
        };
        log.push(record);
        if monitor.on_iteration(&record) == Control::Stop {
            return Err(Stop::Done(SolveStatus::Cancelled, "Cancelled"));
        }
        if let Some((status, name)) = s.limit_reached(iteration, options) {
            return Err(Stop::Done(status, name));
        }
        // Back to the original problem once it is less infeasible and its filter accepts.
        if steps > 0 {
            let theta = l1(&c);
            let phi = s.barrier(s.f, &s.w, start.mu).unwrap_or(f64::INFINITY);
            let dominated = start
                .filter
                .iter()
                .any(|&(tj, pj)| theta >= tj && phi >= pj);
            if theta <= KAPPA_RESTO * theta_r && theta <= start.theta_max && !dominated {
                finish(s);
                return Ok(());
            }
        }
        if error <= options.tolerance && mu <= floor {
            // Converged on the restoration problem without reducing the infeasibility.
            return Err(Stop::Done(
                SolveStatus::Infeasible,
                "Infeasible_Problem_Detected",
            ));
        }
        // Fiacco–McCormick on the restoration problem.
        while el.error(s, &c, &grad_psi, mu) <= KAPPA_EPS * mu && mu > floor {
            mu = monotone_decrease(mu, floor);
            grad_psi = proximity(&s.w, mu.sqrt()).1;
            filter.clear();
        }
        let zeta = mu.sqrt();
        // The Newton system: the constraints' Hessian (no objective) and the proximity term.
        s.hessian_into(0.0, &mut lambda, &mut hess)?;
        sigma.clear();
        sigma.extend(d_r.iter().map(|d| zeta * d * d));
        s.add_bound_sigma(&mut sigma);
        let (sigma_p, sigma_n): (Vec<f64>, Vec<f64>) = (0..m)
            .map(|i| (el.zp[i] / el.p[i], el.zn[i] / el.n[i]))
            .unzip();
        let elastic_diagonal: Vec<f64> = (0..m)
            .map(|i| 1.0 / sigma_p[i] + 1.0 / sigma_n[i])
            .collect();
        kkt.fill(s, &hess, &sigma);
        let started = Instant::now();
        let delta_w = kkt.factor_corrected_with(nw, m, mu, &elastic_diagonal);
        record_kkt(&mut s.timing.linear_factorizations, started);
        let Some(delta_w) = delta_w else {
            return Err(Stop::Done(
                SolveStatus::NumericalFailure,
                "Restoration_Failed",
            ));
        };
        // The right-hand side with p and n eliminated.
        let r_p: Vec<f64> = (0..m).map(|i| RHO - s.y[i] - mu / el.p[i]).collect();
        let r_n: Vec<f64> = (0..m).map(|i| RHO + s.y[i] - mu / el.n[i]).collect();
        let mut grad_phi = grad_psi;
        s.add_barrier_gradient(mu, &mut grad_phi);
        let mut rhs = s.newton_rhs_w(&grad_phi);
        rhs.extend(
            (0..m).map(|i| -(c[i] - el.p[i] + el.n[i]) - r_p[i] / sigma_p[i] + r_n[i] / sigma_n[i]),
        );
        if !kkt.solve_step(&mut rhs, true, &mut s.timing.linear_solves) {
            return Err(Stop::Done(
                SolveStatus::NumericalFailure,
                "Restoration_Failed",
            ));
        }
        let dy = rhs.split_off(nw);
        let dw = rhs;
        let dp: Vec<f64> = (0..m).map(|i| (dy[i] - r_p[i]) / sigma_p[i]).collect();
        let dn: Vec<f64> = (0..m).map(|i| (-dy[i] - r_n[i]) / sigma_n[i]).collect();
        let step = Step {
            dw,
            dp,
            dn,
            dy,
            grad_phi,
        };
        let tau = (1.0 - mu).max(TAU_MIN);
        let (alpha_max, alpha_z, dz) = step.fractions(s, &el, mu, tau);
        // The restoration problem's constraint violation θ and barrier function φ at `w`
        // (with its constraint values `g`) and `(p, n)`; `None` outside the bounds.
        let measure = |s: &State<'_>, w: &[f64], g: &[f64], (p, q): (&[f64], &[f64])| {
            let mut ct = vec![0.0; m];
            s.residual_into(w, g, &mut ct);
            let theta: f64 = (0..m).map(|i| (ct[i] - p[i] + q[i]).abs()).sum();
            let elastic = RHO * (p.iter().sum::<f64>() + q.iter().sum::<f64>());
            let mut phi = s.barrier(elastic + proximity(w, zeta).0, w, mu)?;
            for i in 0..m {
                if p[i] <= 0.0 || q[i] <= 0.0 {
                    return None;
                }
                phi -= mu * (p[i].ln() + q[i].ln());
            }
            Some((theta, phi))
        };
        // The restoration problem's filter line search.
        let merit = |s: &mut State<'_>, w: &[f64], pq: (&[f64], &[f64]), g: &mut [f64]| {
            let f = s.values(&w[..n], g).ok()?;
            measure(s, w, g, pq).map(|(theta, phi)| (f, theta, phi))
        };
        // θ and φ of the current point from its evaluations (taken when it was accepted).
        let Some((theta, phi)) = measure(s, &s.w, &s.g, (&el.p, &el.n)) else {
            return Err(Stop::Done(
                SolveStatus::NumericalFailure,
                "Restoration_Failed",
            ));
        };
        let mut g = vec![0.0; m];
        let slope = step.slope(&el, mu);
        let input = LineSearchInput {
            dw: &step.dw,
            grad_phi: &step.grad_phi,
            rhs_w: &[],
            alpha_max,
            tau,
            mu,
            theta_max: f64::INFINITY,
            theta_min: 1e-4 * theta.max(1.0),
        };
        let mut alpha = alpha_max;
        let mut trials = 0;
        let accepted = loop {
            trials += 1;
            let w: Vec<f64> = (0..nw).map(|k| s.w[k] + alpha * step.dw[k]).collect();
            let p: Vec<f64> = (0..m).map(|i| el.p[i] + alpha * step.dp[i]).collect();
            let q: Vec<f64> = (0..m).map(|i| el.n[i] + alpha * step.dn[i]).collect();
            if let Some((f, theta_t, phi_t)) = merit(s, &w, (&p, &q), &mut g) {
                if acceptable(
                    (theta, phi),
                    (theta_t, phi_t),
                    alpha,
                    slope,
                    &input,
                    &mut filter,
                ) {
                    break Some((w, p, q, f));
                }
            }
            alpha *= 0.5;
            if alpha < ALPHA_MIN {
                break None;
            }
        };
        let Some((w, p, q, f)) = accepted else {
            return Err(Stop::Done(
                SolveStatus::NumericalFailure,
                "Restoration_Failed",
            ));
        };
        s.w = w;
        s.f = f;
        s.g.copy_from_slice(&g);
        el.p = p;
        el.n = q;
        for i in 0..m {
            s.y[i] += alpha * step.dy[i];
        }
        s.step_bound_multipliers(alpha_z, (&dz.zl, &dz.zu), mu);
        for i in 0..m {
            el.zp[i] = clamped_multiplier(el.zp[i] + alpha_z * dz.zp[i], el.p[i], mu);
            el.zn[i] = clamped_multiplier(el.zn[i] + alpha_z * dz.zn[i], el.n[i], mu);
        }
        s.derivatives()?;
        if let Some(last) = log.last_mut() {
            last.step_norm = alpha * inf_norm(&step.dw);
            last.regularization = delta_w;
            last.alpha_primal = alpha;
            last.alpha_dual = alpha_z;
            last.line_search_trials = trials;
        }
    }
    unreachable!("the restoration's iterations end by returning")
}

/// The original problem's bound multipliers after the restoration: reset to 1 where the
/// restoration left them above [`BOUND_MULT_RESET`] (Ipopt's rule); the constraint
/// multipliers stay the restoration's.
fn finish(s: &mut State<'_>) {
    let largest = s.zl.iter().chain(&s.zu).fold(0.0f64, |a, &z| a.max(z));
    if largest > BOUND_MULT_RESET {
        for k in 0..s.nw() {
            if s.lower[k].is_finite() {
                s.zl[k] = 1.0;
            }
            if s.upper[k].is_finite() {
                s.zu[k] = 1.0;
            }
        }
    }
    s.refresh_aty();
}

fn l1(v: &[f64]) -> f64 {
    v.iter().map(|x| x.abs()).sum()
}

/// A Newton step of the restoration problem.
struct Step {
    dw: Vec<f64>,
    dp: Vec<f64>,
    dn: Vec<f64>,
    dy: Vec<f64>,
    /// The gradient of the restoration barrier function in `w`.
    grad_phi: Vec<f64>,
}

/// The steps of the bound multipliers.
struct BoundSteps {
    zl: Vec<f64>,
    zu: Vec<f64>,
    zp: Vec<f64>,
    zn: Vec<f64>,
}

impl Elastic {
    /// Ipopt's start of `p` and `n` for the residual `c` at barrier parameter `mu` (the
    /// minimiser of `ρ (p + n) − μ (ln p + ln n)` subject to `p − n = c`), and `z = μ / p`.
    fn start(c: &[f64], mu: f64) -> Self {
        let (mut p, mut n) = (Vec::with_capacity(c.len()), Vec::with_capacity(c.len()));
        for &ci in c {
            let a = (mu - RHO * ci) / (2.0 * RHO);
            let ni = a + (a * a + mu * ci / (2.0 * RHO)).sqrt();
            n.push(ni);
            p.push(ci + ni);
        }
        let zp = p.iter().map(|v| mu / v).collect();
        let zn = n.iter().map(|v| mu / v).collect();
        Self { p, n, zp, zn }
    }

    /// The restoration problem's optimality error at barrier parameter `mu` (unscaled max
    /// of the dual, primal and complementarity residuals).
    fn error(&self, s: &State<'_>, c: &[f64], grad_psi: &[f64], mu: f64) -> f64 {
        let mut err: f64 = 0.0;
        for k in 0..s.nw() {
            if k < s.n && s.fixed[k] {
                continue;
            }
            err = err.max((grad_psi[k] + s.aty[k] - s.zl[k] + s.zu[k]).abs());
            if s.lower[k].is_finite() {
                err = err.max(((s.w[k] - s.lower[k]) * s.zl[k] - mu).abs());
            }
            if s.upper[k].is_finite() {
                err = err.max(((s.upper[k] - s.w[k]) * s.zu[k] - mu).abs());
            }
        }
        for i in 0..s.m {
            err = err
                .max((RHO - s.y[i] - self.zp[i]).abs())
                .max((RHO + s.y[i] - self.zn[i]).abs())
                .max((c[i] - self.p[i] + self.n[i]).abs())
                .max((self.p[i] * self.zp[i] - mu).abs())
                .max((self.n[i] * self.zn[i] - mu).abs());
        }
        err
    }
}

impl Step {
    /// The largest primal and dual step sizes within a fraction `tau` of the bounds, and the
    /// bound multipliers' steps.
    fn fractions(&self, s: &State<'_>, el: &Elastic, mu: f64, tau: f64) -> (f64, f64, BoundSteps) {
        let m = s.m;
        let mut alpha_p = primal_fraction_to_boundary(s, &self.dw, tau);
        let cut = |alpha: &mut f64, value: f64, step: f64| {
            if step < 0.0 {
                *alpha = alpha.min(-tau * value / step);
            }
        };
        let (zl, zu) = bound_multiplier_steps(s, &self.dw, (mu, 1.0));
        let mut dz = BoundSteps {
            zl,
            zu,
            zp: vec![0.0; m],
            zn: vec![0.0; m],
        };
        for i in 0..m {
            cut(&mut alpha_p, el.p[i], self.dp[i]);
            cut(&mut alpha_p, el.n[i], self.dn[i]);
            dz.zp[i] = mu / el.p[i] - el.zp[i] - el.zp[i] / el.p[i] * self.dp[i];
            dz.zn[i] = mu / el.n[i] - el.zn[i] - el.zn[i] / el.n[i] * self.dn[i];
        }
        let mut alpha_z = dual_fraction_to_boundary(s, (&dz.zl, &dz.zu), tau);
        for i in 0..m {
            cut(&mut alpha_z, el.zp[i], dz.zp[i]);
            cut(&mut alpha_z, el.zn[i], dz.zn[i]);
        }
        (alpha_p, alpha_z, dz)
    }

    /// The directional derivative of the restoration barrier function along the step.
    fn slope(&self, el: &Elastic, mu: f64) -> f64 {
        let in_w: f64 = self.grad_phi.iter().zip(&self.dw).map(|(a, b)| a * b).sum();
        let in_pn: f64 = (0..el.p.len())
            .map(|i| (RHO - mu / el.p[i]) * self.dp[i] + (RHO - mu / el.n[i]) * self.dn[i])
            .sum();
        in_w + in_pn
    }
}
