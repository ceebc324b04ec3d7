//! The augmented system of the Newton steps: its pattern (built once), its values per
//! iteration, Ipopt's inertia correction, and the least-squares start multipliers.

use std::time::Instant;

use super::state::{inf_norm, State};
use crate::nlp::CallbackTime;
use crate::solvers::kkt::{KktError, KktFactorization};

const DELTA_W_INIT: f64 = 1e-4;
const DELTA_W_MAX: f64 = 1e40;

/// The augmented system's pattern and the slots of its parts.
pub(super) struct Kkt {
    pub(super) factor: KktFactorization,
    pub(super) values: Vec<f64>,
    /// Hessian and Jacobian entries that touch a fixed variable (kept at 0).
    pub(super) hess_fixed: Vec<bool>,
    pub(super) jac_fixed: Vec<bool>,
    pub(super) hess_end: usize,
    pub(super) diag_end: usize,
    pub(super) jac_end: usize,
    pub(super) slack_end: usize,
    pub(super) delta_w_last: f64,
    /// The diagonal before regularisation, kept while `factor_corrected` tries `δ_w`s.
    base: Vec<f64>,
}

impl Kkt {
    pub(super) fn new(s: &State<'_>) -> Result<Self, KktError> {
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
            base: Vec::new(),
        })
    }

    /// Fills the values for Hessian `hess`, the diagonal `sigma` and the Jacobian of `s`.
    pub(super) fn fill(&mut self, s: &State<'_>, hess: &[f64], sigma: &[f64]) {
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
    pub(super) fn factor_corrected(&mut self, nw: usize, m: usize, mu: f64) -> Option<f64> {
        self.factor_corrected_with(nw, m, mu, &[])
    }

    /// As [`Kkt::factor_corrected`], with `−constraint_diagonal[i] − δ_c` on the constraint
    /// rows' diagonal (the restoration phase's eliminated elastic variables); an empty slice
    /// is zeros.
    pub(super) fn factor_corrected_with(
        &mut self,
        nw: usize,
        m: usize,
        mu: f64,
        constraint_diagonal: &[f64],
    ) -> Option<f64> {
        self.base.clear();
        self.base
            .extend_from_slice(&self.values[self.hess_end..self.diag_end]);
        let attempt = |kkt: &mut Self, dw: f64, dc: f64| -> Result<bool, ()> {
            let diagonal = &mut kkt.values[kkt.hess_end..kkt.diag_end];
            for (v, b) in diagonal.iter_mut().zip(&kkt.base) {
                *v = b + dw;
            }
            let rows = &mut kkt.values[kkt.slack_end..];
            if constraint_diagonal.is_empty() {
                rows.fill(-dc);
            } else {
                for (v, d) in rows.iter_mut().zip(constraint_diagonal) {
                    *v = -d - dc;
                }
            }
            match kkt.factor.factor(&kkt.values) {
                Ok(inertia) => Ok(inertia.positive == nw && inertia.negative == m),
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

impl Kkt {
    /// Solves the augmented system with the last factorisation in place (`rhs` in, the step
    /// out), refined iteratively or not, the time recorded in `timing`; `false` when the solve
    /// failed or gave a non-finite number.
    pub(super) fn solve_step(
        &mut self,
        rhs: &mut [f64],
        refine: bool,
        timing: &mut CallbackTime,
    ) -> bool {
        let started = Instant::now();
        let solved = if refine {
            self.factor.solve(rhs)
        } else {
            self.factor.solve_unrefined(rhs)
        };
        record_kkt(timing, started);
        solved.is_ok() && rhs.iter().all(|v| v.is_finite())
    }
}

/// Ipopt's least-squares start of the constraint multipliers: `y` of
/// `[I Aᵀ; A 0] (d, y) = (−(∇f − z_L + z_U), 0)`, kept only when `‖y‖∞ ≤ 1000` (Ipopt's
/// `constr_mult_init_max`; otherwise `y = 0`).
pub(super) fn initial_multipliers(s: &mut State<'_>, kkt: &mut Kkt) {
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

pub(super) fn record_kkt(slot: &mut CallbackTime, started: Instant) {
    slot.calls += 1;
    slot.seconds += started.elapsed().as_secs_f64();
}
