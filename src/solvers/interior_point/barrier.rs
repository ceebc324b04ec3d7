//! The barrier parameter: Ipopt's adaptive strategy (Nocedal, Wächter & Waltz, "Adaptive
//! barrier update strategies for nonlinear interior methods", SIAM J. Optim. 19, 2009) with
//! its quality-function oracle and its objective–constraint filter as the safeguard; LOQO's
//! rule; and monotone Fiacco–McCormick updates.
//!
//! The quality function: the Newton step is affine in `μ`, `d(μ) = d_aff + μ d_cen`, so two
//! solves with one factorisation give every step; for `σ` (with `μ = σ · average
//! complementarity`) the step is cut by the fraction to the boundary and the function is the
//! sum of the squared dual infeasibility, primal infeasibility and complementarity that the
//! linear model predicts after the step, each divided by its dimension (Ipopt's defaults:
//! 2-norm squared, no centrality or balancing term). A golden-section search over `σ`
//! (at most 8 sections, relative tolerance 0.01) picks the `σ` of least predicted error, in
//! `[σ_min, 1)` or `[1, σ_max]` as the slope at 1 says.

// The iterate lives in parallel arrays (w, its bounds, z_L, z_U, the step): loops over their
// index read as the formulas do, where zipping four or five iterators would not.
#![allow(clippy::needless_range_loop)]

use super::state::State;
use super::step::{average_complementarity, complementarity_spread, NewtonStep};
use super::BarrierUpdate;

pub(super) const KAPPA_EPS: f64 = 10.0;
const KAPPA_MU: f64 = 0.2;
const THETA_MU: f64 = 1.5;
pub(super) const TAU_MIN: f64 = 0.99;
/// Optimality errors the LOQO rule's safeguard compares against (Ipopt's
/// `adaptive_mu_kkterror_red_iters`).
const REFERENCES: usize = 4;
/// `μ` on leaving the free mode, relative to the average complementarity (Ipopt's
/// `adaptive_mu_monotone_init_factor`).
const MONOTONE_INIT_FACTOR: f64 = 0.8;
/// Ipopt's `sigma_min`, `sigma_max`, `quality_function_max_section_steps`,
/// `quality_function_section_sigma_tol`, `mu_max_fact`, `filter_margin_fact`,
/// `filter_max_margin`.
const SIGMA_MIN: f64 = 1e-6;
const SIGMA_MAX: f64 = 100.0;
const SECTION_STEPS: usize = 8;
const SIGMA_TOL: f64 = 0.01;
const MU_MAX_FACTOR: f64 = 1000.0;
const FILTER_MARGIN_FACTOR: f64 = 1e-5;
const FILTER_MAX_MARGIN: f64 = 1.0;

/// What the barrier update knows of the current iterate.
pub(super) struct Progress {
    /// The optimality error of the original problem (at `μ = 0`).
    pub(super) error: f64,
    /// The scaled objective.
    pub(super) objective: f64,
    /// The constraint violation `‖c‖₁`.
    pub(super) violation: f64,
    /// The last step changed nothing (round-off).
    pub(super) tiny_step: bool,
}

/// The barrier parameter and the mode of its update.
pub(super) struct Barrier {
    kind: BarrierUpdate,
    /// The barrier parameter of the next step.
    pub(super) mu: f64,
    /// Free mode (the oracle or LOQO's rule chooses `μ` each iteration) or fixed mode
    /// (monotone decreases).
    free: bool,
    /// The smallest `μ`.
    floor: f64,
    /// The largest `μ` (the quality function: 1000 times the first average complementarity).
    ceiling: f64,
    /// The LOQO safeguard's recent optimality errors.
    references: Vec<f64>,
    /// The quality function's safeguard: `(f, θ)` of the points accepted in free mode.
    accepted: Vec<(f64, f64)>,
}

impl Barrier {
    pub(super) fn new(kind: BarrierUpdate, mu_init: f64, floor: f64, s: &State<'_>) -> Self {
        let bounded = (0..s.nw()).any(|k| s.lower[k].is_finite() || s.upper[k].is_finite());
        // Without a barrier term μ only sets the regularisation: Ipopt takes its smallest.
        let (kind, mu) = if bounded {
            (kind, mu_init)
        } else {
            (BarrierUpdate::Monotone, floor)
        };
        let ceiling = match kind {
            BarrierUpdate::QualityFunction => {
                (MU_MAX_FACTOR * average_complementarity(s)).max(floor)
            }
            _ => 1e5,
        };
        Self {
            kind,
            mu,
            free: kind != BarrierUpdate::Monotone,
            floor,
            ceiling,
            references: Vec::with_capacity(REFERENCES),
            accepted: Vec::new(),
        }
    }

    /// The free mode's oracle chooses `μ` for this iteration after the factorisation.
    pub(super) fn oracle(&self) -> Option<BarrierUpdate> {
        self.free.then_some(self.kind)
    }

    /// The fraction-to-boundary parameter of this iteration.
    pub(super) fn tau(&self, error: f64) -> f64 {
        if self.free && self.kind == BarrierUpdate::QualityFunction {
            TAU_MIN.max(1.0 - error)
        } else {
            TAU_MIN.max(1.0 - self.mu)
        }
    }

    /// The update at the start of an iteration: the safeguard of the free mode, the switch
    /// between the modes and the monotone decreases. Returns `true` when the line search's
    /// filter must be cleared (a new barrier problem).
    pub(super) fn update(&mut self, s: &State<'_>, c: &[f64], progress: &Progress) -> bool {
        match self.kind {
            BarrierUpdate::Monotone => self.decrease(s, c, progress, true),
            BarrierUpdate::Loqo => self.update_loqo(s, c, progress),
            BarrierUpdate::QualityFunction => self.update_quality(s, c, progress),
        }
    }

    /// Fiacco–McCormick: `μ ← max(floor, min(0.2 μ, μ^1.5))` while the barrier problem is
    /// solved to `10 μ` (once, or repeatedly with `repeat`).
    fn decrease(&mut self, s: &State<'_>, c: &[f64], progress: &Progress, repeat: bool) -> bool {
        let mut error = s.error(c, self.mu).0;
        let mut changed = false;
        while self.mu > self.floor && (error <= KAPPA_EPS * self.mu || progress.tiny_step) {
            self.mu = monotone_decrease(self.mu, self.floor);
            changed = true;
            if !repeat || progress.tiny_step {
                break;
            }
            error = s.error(c, self.mu).0;
        }
        changed
    }

    /// LOQO's rule with the safeguard on the optimality error (Ipopt's `kkt-error`
    /// globalisation): when the error is not below 0.9999 times the largest of its last 4
    /// values, monotone updates until the barrier problem is solved, then free again.
    fn update_loqo(&mut self, s: &State<'_>, c: &[f64], progress: &Progress) -> bool {
        if self.free {
            let reference = self
                .references
                .iter()
                .fold(f64::NEG_INFINITY, |a: f64, b| a.max(*b));
            if self.references.len() == REFERENCES && progress.error > 0.9999 * reference {
                self.free = false;
                self.mu = self
                    .floor
                    .max(MONOTONE_INIT_FACTOR * average_complementarity(s));
                return true;
            }
            if self.references.len() == REFERENCES {
                self.references.remove(0);
            }
            self.references.push(progress.error);
            return false;
        }
        let changed = self.decrease(s, c, progress, true);
        if changed {
            self.free = true;
            self.references.clear();
        }
        changed
    }

    /// Ipopt's default adaptive strategy: in free mode the point must be acceptable to the
    /// filter of the points accepted before (objective and constraint violation, with a
    /// margin); if it is not (or the step was tiny), fixed mode from `0.8 ·` average
    /// complementarity, whose monotone decreases go on until a point is acceptable again.
    fn update_quality(&mut self, s: &State<'_>, c: &[f64], progress: &Progress) -> bool {
        let margin = FILTER_MARGIN_FACTOR * progress.error.min(FILTER_MAX_MARGIN);
        let (f, theta) = (progress.objective + margin, progress.violation + margin);
        let acceptable = self.accepted.iter().all(|&(fj, tj)| f < fj || theta < tj);
        let sufficient = acceptable && !progress.tiny_step;
        if self.free {
            if sufficient {
                self.remember(progress);
                return true;
            }
            self.free = false;
            self.mu =
                (MONOTONE_INIT_FACTOR * average_complementarity(s)).clamp(self.floor, self.ceiling);
            return true;
        }
        if sufficient {
            self.free = true;
            self.remember(progress);
            return true;
        }
        self.decrease(s, c, progress, false)
    }

    fn remember(&mut self, progress: &Progress) {
        let entry = (progress.objective, progress.violation);
        self.accepted
            .retain(|&(fj, tj)| !(fj >= entry.0 && tj >= entry.1));
        self.accepted.push(entry);
    }

    /// LOQO's rule (Vanderbei & Shanno 1999): the spread of the complementarity products sets
    /// the centring, `σ = 0.1 min(0.05 (1 − ξ)/ξ, 2)³`, `ξ` = smallest / average; returns
    /// `true` when `μ` changed.
    pub(super) fn loqo(&mut self, s: &State<'_>) -> bool {
        let (average, smallest) = complementarity_spread(s);
        let xi = (smallest / average.max(f64::MIN_POSITIVE)).clamp(1e-300, 1.0);
        let sigma = 0.1 * (0.05 * (1.0 - xi) / xi).min(2.0).powi(3);
        let proposed = (sigma * average).clamp(self.floor, self.ceiling);
        let changed = proposed != self.mu;
        self.mu = proposed;
        changed
    }

    /// The quality-function oracle: sets `μ` and returns the step at it from the affine step
    /// `aff` (`μ = 0`) and the centring direction `cen` (per unit of `μ`).
    pub(super) fn quality_function(
        &mut self,
        s: &State<'_>,
        aff: &NewtonStep,
        cen: &NewtonStep,
        c: &[f64],
        tau: f64,
    ) -> NewtonStep {
        let average = average_complementarity(s);
        let model = QualityModel::new(s, aff, cen, c, tau);
        let q = |sigma: f64| model.value(sigma * average);
        let one_minus = 1.0 - SIGMA_TOL.max(1e-4);
        let (q1, q1_minus) = (q(1.0), q(one_minus));
        let sigma = if q1_minus > q1 {
            let up = SIGMA_MAX.min(self.ceiling / average);
            if 1.0 >= up {
                up
            } else {
                golden_section(&q, (1.0, Some(q1)), (up, None))
            }
        } else {
            let lo = SIGMA_MIN.max(self.floor / average);
            let up = lo.max(one_minus).min(self.ceiling / average);
            if lo >= up {
                lo
            } else {
                golden_section(&q, (lo, None), (up, Some(q1_minus)))
            }
        };
        self.mu = (sigma * average).clamp(self.floor, self.ceiling);
        aff.combined(cen, self.mu)
    }
}

/// Fiacco–McCormick's next barrier parameter, `max(floor, min(0.2 μ, μ^1.5))`.
pub(super) fn monotone_decrease(mu: f64, floor: f64) -> f64 {
    floor.max((KAPPA_MU * mu).min(mu.powf(THETA_MU)))
}

/// What the quality function reads: the current residual norms and the bound slacks,
/// multipliers and their steps.
///
/// The fraction to the boundary at `μ` is `min(1, τ / max_i r_i(μ))` over the bounds whose
/// slack (multiplier) the step decreases, with `r_i(μ) = −(d_aff,i + μ d_cen,i) / x_i`: linear
/// in `μ`, so its two coefficients are divided out once per oracle call, and each of the
/// golden section's evaluations is a multiply–add and a maximum per bound (one division per
/// bound and evaluation before: BENCHMARKS.md §15).
struct QualityModel {
    dual_sq: f64,
    primal_sq: f64,
    n_dual: f64,
    n_primal: f64,
    n_compl: f64,
    tau: f64,
    /// Per finite bound: slack, its affine and centring steps, multiplier, its steps.
    bounds: Vec<[f64; 6]>,
    /// Per finite bound, `r(μ) = r0 + μ r1` for the slack and for the multiplier.
    slack_ratio: Ratios,
    multiplier_ratio: Ratios,
}

/// The coefficients of the linear ratios `r_i(μ) = r0_i + μ r1_i`, one per bound.
struct Ratios {
    r0: Vec<f64>,
    r1: Vec<f64>,
}

impl Ratios {
    /// The ratios `−(aff + μ cen) / x` of `(x, aff, cen)` for each bound.
    fn of(bounds: &[[f64; 6]], (x, aff, cen): (usize, usize, usize)) -> Self {
        Self {
            r0: bounds.iter().map(|b| -b[aff] / b[x]).collect(),
            r1: bounds.iter().map(|b| -b[cen] / b[x]).collect(),
        }
    }

    /// The fraction to the boundary at `mu`: `min(1, tau / max_i r_i(mu))`.
    fn fraction(&self, mu: f64, tau: f64) -> f64 {
        let mut lanes = [0.0f64; LANES];
        let (r0, r1) = (self.r0.chunks_exact(LANES), self.r1.chunks_exact(LANES));
        let rest =
            (r0.remainder().iter().zip(r1.remainder())).fold(0.0f64, |m, (a, b)| m.max(a + mu * b));
        for (a, b) in r0.zip(r1) {
            for l in 0..LANES {
                let r = a[l] + mu * b[l];
                lanes[l] = if r > lanes[l] { r } else { lanes[l] };
            }
        }
        let largest = lanes.iter().fold(rest, |m, &r| m.max(r));
        if largest > tau {
            tau / largest
        } else {
            1.0
        }
    }
}

impl QualityModel {
    fn new(s: &State<'_>, aff: &NewtonStep, cen: &NewtonStep, c: &[f64], tau: f64) -> Self {
        let lagrangian = s.lagrangian_gradient();
        let finite = s
            .lower
            .iter()
            .chain(&s.upper)
            .filter(|b| b.is_finite())
            .count();
        let mut bounds = Vec::with_capacity(finite);
        for k in 0..s.nw() {
            if s.lower[k].is_finite() {
                bounds.push([
                    s.w[k] - s.lower[k],
                    aff.dw[k],
                    cen.dw[k],
                    s.zl[k],
                    aff.dzl[k],
                    cen.dzl[k],
                ]);
            }
            if s.upper[k].is_finite() {
                bounds.push([
                    s.upper[k] - s.w[k],
                    -aff.dw[k],
                    -cen.dw[k],
                    s.zu[k],
                    aff.dzu[k],
                    cen.dzu[k],
                ]);
            }
        }
        let free = (0..s.nw()).filter(|&k| k >= s.n || !s.fixed[k]).count();
        Self {
            dual_sq: lagrangian.iter().map(|v| v * v).sum(),
            primal_sq: c.iter().map(|v| v * v).sum(),
            n_dual: free.max(1) as f64,
            n_primal: s.m.max(1) as f64,
            n_compl: bounds.len().max(1) as f64,
            tau,
            slack_ratio: Ratios::of(&bounds, (0, 1, 2)),
            multiplier_ratio: Ratios::of(&bounds, (3, 4, 5)),
            bounds,
        }
    }

    /// The predicted error after the step at `mu` cut by the fraction to the boundary.
    fn value(&self, mu: f64) -> f64 {
        let alpha_p = self.slack_ratio.fraction(mu, self.tau);
        let alpha_d = self.multiplier_ratio.fraction(mu, self.tau);
        let product = |b: &[f64; 6]| {
            let p = (b[0] + alpha_p * (b[1] + mu * b[2])) * (b[3] + alpha_d * (b[4] + mu * b[5]));
            p * p
        };
        // Four partial sums (independent chains the compiler can pack into vector lanes).
        let mut lanes = [0.0f64; LANES];
        let chunks = self.bounds.chunks_exact(LANES);
        let rest: f64 = chunks.remainder().iter().map(product).sum();
        for chunk in chunks {
            for (lane, b) in lanes.iter_mut().zip(chunk) {
                *lane += product(b);
            }
        }
        let compl = lanes.iter().sum::<f64>() + rest;
        (1.0 - alpha_d).powi(2) * self.dual_sq / self.n_dual
            + (1.0 - alpha_p).powi(2) * self.primal_sq / self.n_primal
            + compl / self.n_compl
    }
}

/// Partial sums and maxima of the quality function's loops.
const LANES: usize = 4;

/// Ipopt's golden-section search for the least `q` on `[lo, up]` (in `σ`, unscaled), with
/// known end values where given; at most [`SECTION_STEPS`] sections.
fn golden_section(
    q: &dyn Fn(f64) -> f64,
    (lo_in, q_lo_in): (f64, Option<f64>),
    (up_in, q_up_in): (f64, Option<f64>),
) -> f64 {
    let g = (3.0 - 5f64.sqrt()) / 2.0;
    let (mut lo, mut up) = (lo_in, up_in);
    let (mut q_lo, mut q_up) = (q_lo_in, q_up_in);
    let mut mid1 = lo + g * (up - lo);
    let mut mid2 = lo + (1.0 - g) * (up - lo);
    let (mut q_mid1, mut q_mid2) = (q(mid1), q(mid2));
    let mut sections = 0;
    while up - lo >= SIGMA_TOL * up && sections < SECTION_STEPS {
        sections += 1;
        if q_mid1 > q_mid2 {
            lo = mid1;
            q_lo = Some(q_mid1);
            mid1 = mid2;
            q_mid1 = q_mid2;
            mid2 = lo + (1.0 - g) * (up - lo);
            q_mid2 = q(mid2);
        } else {
            up = mid2;
            q_up = Some(q_mid2);
            mid2 = mid1;
            q_mid2 = q_mid1;
            mid1 = lo + g * (up - lo);
            q_mid1 = q(mid1);
        }
    }
    let (sigma, best) = if q_mid1 < q_mid2 {
        (mid1, q_mid1)
    } else {
        (mid2, q_mid2)
    };
    // An end of the interval that was never moved is a candidate too.
    let end = if up == up_in {
        Some((up, q_up))
    } else if lo == lo_in {
        Some((lo, q_lo))
    } else {
        None
    };
    match end {
        Some((at, known)) if known.unwrap_or_else(|| q(at)) < best => at,
        _ => sigma,
    }
}
