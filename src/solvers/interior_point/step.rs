//! A Newton step at one barrier parameter, the fraction-to-boundary rule and the
//! complementarity measures the barrier update reads.

// The iterate lives in parallel arrays (w, its bounds, z_L, z_U, the step): loops over their
// index read as the formulas do, where zipping four or five iterators would not.
#![allow(clippy::needless_range_loop)]

use super::kkt::Kkt;
use super::state::{State, Stop};
use crate::nlp::SolveStatus;

/// A Newton step of the barrier problem at one `μ`.
#[derive(Clone)]
pub(super) struct NewtonStep {
    pub(super) dw: Vec<f64>,
    pub(super) dy: Vec<f64>,
    pub(super) dzl: Vec<f64>,
    pub(super) dzu: Vec<f64>,
    /// `∇φ_μ` at the current point.
    pub(super) grad_phi: Vec<f64>,
    /// `−(∇φ_μ + Aᵀy)`, the first block of the right-hand side.
    pub(super) rhs_w: Vec<f64>,
}

impl NewtonStep {
    /// The largest primal and dual step sizes that keep a fraction `tau` of the distance to
    /// the bounds.
    pub(super) fn fraction_to_boundary(&self, s: &State<'_>, tau: f64) -> (f64, f64) {
        let alpha_p = primal_fraction_to_boundary(s, &self.dw, tau);
        (
            alpha_p,
            dual_fraction_to_boundary(s, (&self.dzl, &self.dzu), tau),
        )
    }
}

/// The largest step `α ≤ 1` along the bound multipliers' steps `(dzl, dzu)` that keeps a
/// fraction `tau` of every multiplier.
pub(super) fn dual_fraction_to_boundary(
    s: &State<'_>,
    (dzl, dzu): (&[f64], &[f64]),
    tau: f64,
) -> f64 {
    let mut alpha: f64 = 1.0;
    for k in 0..s.nw() {
        if dzl[k] < 0.0 {
            alpha = alpha.min(-tau * s.zl[k] / dzl[k]);
        }
        if dzu[k] < 0.0 {
            alpha = alpha.min(-tau * s.zu[k] / dzu[k]);
        }
    }
    alpha
}

/// The bound multipliers' steps for the primal step `dw`: `μ/d − ζ z − (z/d) dw` at lower and
/// `μ/d − ζ z + (z/d) dw` at upper bounds (`d` the distance), 0 at infinite bounds; `(μ, ζ)`
/// is `(μ, 1)` for a Newton step and `(1, 0)` for the centring direction.
pub(super) fn bound_multiplier_steps(
    s: &State<'_>,
    dw: &[f64],
    (mu, zeta): (f64, f64),
) -> (Vec<f64>, Vec<f64>) {
    let nw = s.nw();
    let (mut dzl, mut dzu) = (vec![0.0; nw], vec![0.0; nw]);
    for k in 0..nw {
        if s.lower[k].is_finite() {
            let d = s.w[k] - s.lower[k];
            dzl[k] = mu / d - zeta * s.zl[k] - s.zl[k] / d * dw[k];
        }
        if s.upper[k].is_finite() {
            let d = s.upper[k] - s.w[k];
            dzu[k] = mu / d - zeta * s.zu[k] + s.zu[k] / d * dw[k];
        }
    }
    (dzl, dzu)
}

/// The largest step `α ≤ 1` along `d` that keeps a fraction `tau` of every distance to a
/// bound.
pub(super) fn primal_fraction_to_boundary(s: &State<'_>, d: &[f64], tau: f64) -> f64 {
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
pub(super) fn complementarity_spread(s: &State<'_>) -> (f64, f64) {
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
pub(super) fn average_complementarity(s: &State<'_>) -> f64 {
    complementarity_spread(s).0
}

/// The Newton step at `mu` with the factorisation in `kkt`.
pub(super) fn newton_step(
    s: &mut State<'_>,
    kkt: &mut Kkt,
    mu: f64,
    c: &[f64],
) -> Result<NewtonStep, Stop> {
    step_at(s, kkt, mu, c, Refine::Yes)
}

/// The Newton step at `mu`, refined or not.
fn step_at(
    s: &mut State<'_>,
    kkt: &mut Kkt,
    mu: f64,
    c: &[f64],
    refine: Refine,
) -> Result<NewtonStep, Stop> {
    let mut grad_phi = s.grad.clone();
    grad_phi.resize(s.nw(), 0.0);
    s.add_barrier_gradient(mu, &mut grad_phi);
    let rhs_w = s.newton_rhs_w(&grad_phi);
    let rhs_c: Vec<f64> = c.iter().map(|v| -v).collect();
    solve(s, kkt, grad_phi, rhs_w, &rhs_c, (mu, 1.0), refine)
}

/// The affine step (`μ = 0`) and the centring direction (the step's derivative in `μ`): the
/// step at any `μ` is `aff + μ cen` ([`NewtonStep::combined`]). Two solves with one
/// factorisation.
pub(super) fn newton_directions(
    s: &mut State<'_>,
    kkt: &mut Kkt,
    c: &[f64],
) -> Result<(NewtonStep, NewtonStep), Stop> {
    let (n, nw, m) = (s.n, s.nw(), s.m);
    let mut rhs_w = vec![0.0; nw];
    for k in 0..nw {
        if k < n && s.fixed[k] {
            continue;
        }
        if s.lower[k].is_finite() {
            rhs_w[k] += 1.0 / (s.w[k] - s.lower[k]);
        }
        if s.upper[k].is_finite() {
            rhs_w[k] -= 1.0 / (s.upper[k] - s.w[k]);
        }
    }
    let grad_phi = rhs_w.iter().map(|v| -v).collect();
    let cen = solve(
        s,
        kkt,
        grad_phi,
        rhs_w,
        &vec![0.0; m],
        (1.0, 0.0),
        Refine::No,
    )?;
    let aff = step_at(s, kkt, 0.0, c, Refine::No)?;
    Ok((aff, cen))
}

impl NewtonStep {
    /// `self + mu · cen`, field by field.
    pub(super) fn combined(&self, cen: &NewtonStep, mu: f64) -> NewtonStep {
        let add = |a: &[f64], b: &[f64]| -> Vec<f64> {
            a.iter().zip(b).map(|(x, y)| x + mu * y).collect()
        };
        NewtonStep {
            dw: add(&self.dw, &cen.dw),
            dy: add(&self.dy, &cen.dy),
            dzl: add(&self.dzl, &cen.dzl),
            dzu: add(&self.dzu, &cen.dzu),
            grad_phi: add(&self.grad_phi, &cen.grad_phi),
            rhs_w: add(&self.rhs_w, &cen.rhs_w),
        }
    }
}

/// Whether a solve refines its solution iteratively.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Refine {
    Yes,
    /// One substitution (the barrier oracle's directions, as Ipopt's `allow_inexact`).
    No,
}

/// Solves the augmented system for `(rhs_w, rhs_c)`; the bound multipliers' steps follow as
/// `dz = μ/d − ζ z − (z/d) dw` with `(μ, ζ) = terms` (ζ = 0 for the centring direction).
fn solve(
    s: &mut State<'_>,
    kkt: &mut Kkt,
    grad_phi: Vec<f64>,
    rhs_w: Vec<f64>,
    rhs_c: &[f64],
    (mu, zeta): (f64, f64),
    refine: Refine,
) -> Result<NewtonStep, Stop> {
    let nw = s.nw();
    let mut rhs = Vec::with_capacity(nw + rhs_c.len());
    rhs.extend_from_slice(&rhs_w);
    rhs.extend_from_slice(rhs_c);
    if !kkt.solve_step(&mut rhs, refine == Refine::Yes, &mut s.timing.linear_solves) {
        return Err(Stop::Done(
            SolveStatus::NumericalFailure,
            "Error_In_Step_Computation",
        ));
    }
    let dy = rhs.split_off(nw);
    let dw = rhs;
    let (dzl, dzu) = bound_multiplier_steps(s, &dw, (mu, zeta));
    Ok(NewtonStep {
        dw,
        dy,
        dzl,
        dzu,
        grad_phi,
        rhs_w,
    })
}
