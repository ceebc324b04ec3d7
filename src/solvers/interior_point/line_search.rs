//! Ipopt's filter line search with one second-order correction.

use super::kkt::Kkt;
use super::state::{State, Stop};
use super::step::primal_fraction_to_boundary;

const GAMMA_THETA: f64 = 1e-5;
const GAMMA_PHI: f64 = 1e-8;
const DELTA: f64 = 1.0;
const S_THETA: f64 = 1.1;
const S_PHI: f64 = 2.3;
const ETA_PHI: f64 = 1e-8;
const GAMMA_ALPHA: f64 = 0.05;

/// What the line search needs of the step.
pub(super) struct LineSearchInput<'d> {
    pub(super) dw: &'d [f64],
    pub(super) grad_phi: &'d [f64],
    /// The first block of the Newton system's right-hand side, `−(∇φ_μ + Aᵀy)`.
    pub(super) rhs_w: &'d [f64],
    pub(super) alpha_max: f64,
    pub(super) tau: f64,
    pub(super) mu: f64,
    pub(super) theta_max: f64,
    pub(super) theta_min: f64,
}

/// An accepted trial point.
pub(super) struct Trial {
    pub(super) w: Vec<f64>,
    pub(super) f: f64,
    pub(super) g: Vec<f64>,
    /// The step changed nothing beyond round-off (taken whole, without a test).
    pub(super) tiny: bool,
    /// The first trial point of the search (the step cut only by the fraction to the
    /// boundary, or its second-order correction).
    pub(super) first: bool,
    /// The filter accepted it (`false` only for the watchdog's tentative steps).
    pub(super) acceptable: bool,
}

/// What a trial point is judged against: `(θ, φ_μ)` of a point and the slope `∇φ_μᵀd` of its
/// direction.
#[derive(Clone, Copy)]
pub(super) struct Reference {
    pub(super) theta: f64,
    pub(super) phi: f64,
    pub(super) slope: f64,
}

impl Reference {
    /// The reference of the current point with residual `c` and the direction of `step`.
    pub(super) fn of(s: &State<'_>, step: &LineSearchInput<'_>, c: &[f64]) -> Self {
        Self {
            theta: c.iter().map(|v| v.abs()).sum::<f64>(),
            phi: s.barrier(s.f, &s.w, step.mu).unwrap_or(f64::INFINITY),
            slope: step.grad_phi.iter().zip(step.dw).map(|(a, b)| a * b).sum(),
        }
    }
}

/// How the line search tries its step sizes.
#[derive(Clone, Copy)]
pub(super) enum Search {
    /// Ipopt's backtracking from the largest step, with its second-order correction; from
    /// the point where a watchdog procedure started, once it gave up (`restored`), without
    /// the correction (the factorisation is that of the point it left) and, when it failed
    /// its trials, from half the largest step (`skip_first`). A `tiny` step ([`is_tiny`] of
    /// the direction at the point) is taken whole.
    Backtrack {
        tiny: bool,
        restored: bool,
        skip_first: bool,
    },
    /// A watchdog trial: the largest step only, judged against the point where the procedure
    /// started (its reference and its largest step size `alpha_test`); the step is returned
    /// even when the filter rejects it (tentative, `acceptable = false`), `None` only when
    /// the functions cannot be evaluated there.
    Watchdog {
        reference: Reference,
        alpha_test: f64,
    },
}

/// Whether the primal step `dw` changes nothing beyond round-off.
pub(super) fn is_tiny(s: &State<'_>, dw: &[f64]) -> bool {
    (0..s.nw()).all(|k| dw[k].abs() <= 1e-15 * (1.0 + s.w[k].abs()))
}

/// Ipopt's filter line search with one second-order correction; returns the step size, the
/// trials and the accepted point (`None` when the step size falls below its minimum).
pub(super) fn line_search(
    s: &mut State<'_>,
    kkt: &mut Kkt,
    step: &LineSearchInput<'_>,
    c: &[f64],
    filter: &mut Vec<(f64, f64)>,
    search: Search,
) -> Result<(f64, usize, Option<Trial>), Stop> {
    let (n, m, nw) = (s.n, s.m, s.nw());
    let (watchdog, reference) = match search {
        Search::Watchdog {
            reference,
            alpha_test,
        } => (Some(alpha_test), reference),
        Search::Backtrack { .. } => (None, Reference::of(s, step, c)),
    };
    let Reference { theta, phi, slope } = reference;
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
    let mut alpha = step.alpha_max;
    let (mut tiny, mut correct) = (false, true);
    if let Search::Backtrack {
        tiny: whole,
        restored,
        skip_first,
    } = search
    {
        // A step that changes nothing (converged to round-off) is taken whole.
        tiny = whole;
        correct = !restored;
        if skip_first {
            alpha *= 0.5;
        }
    }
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
                let alpha_test = watchdog.unwrap_or(alpha);
                let ok = tiny
                    || acceptable(
                        (theta, phi),
                        (theta_t, phi_t),
                        alpha_test,
                        slope,
                        step,
                        filter,
                    );
                if ok || watchdog.is_some() {
                    return Ok((
                        alpha,
                        trials,
                        Some(Trial {
                            w,
                            f,
                            g: g.clone(),
                            tiny,
                            first: trials == 1,
                            acceptable: ok,
                        }),
                    ));
                }
                // One second-order correction at the first trial when θ grew.
                if correct && !soc_done && alpha == step.alpha_max && theta_t >= theta {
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
        if watchdog.is_some() {
            return Ok((alpha, trials, None));
        }
        alpha *= 0.5;
        if alpha < alpha_min {
            return Ok((alpha, trials, None));
        }
    }
}

/// The acceptance test of the filter line search; on an h-type acceptance the filter grows.
pub(super) fn acceptable(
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
pub(super) struct Correction<'c> {
    /// `c(w)` at the current point.
    pub(super) c: &'c [f64],
    /// `c(w + α d)` at the rejected trial.
    pub(super) trial_c: &'c [f64],
    pub(super) alpha: f64,
    /// `(θ, φ)` at the current point.
    pub(super) current: (f64, f64),
    pub(super) slope: f64,
}

/// Ipopt's second-order correction: the step `d_soc` of the same Newton matrix with the
/// constraint residual `α c(w) + c(w + α d)`, cut by the fraction to the boundary, tried once.
pub(super) fn second_order_correction(
    s: &mut State<'_>,
    kkt: &mut Kkt,
    step: &LineSearchInput<'_>,
    soc: &Correction<'_>,
    filter: &mut Vec<(f64, f64)>,
) -> Result<Option<(f64, Trial)>, Stop> {
    let (n, m, nw) = (s.n, s.m, s.nw());
    let mut rhs = step.rhs_w.to_vec();
    rhs.extend((0..m).map(|i| -(soc.alpha * soc.c[i] + soc.trial_c[i])));
    if !kkt.solve_step(&mut rhs, true, &mut s.timing.linear_solves) {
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
        return Ok(Some((
            alpha,
            Trial {
                w,
                f,
                g,
                tiny: false,
                first: true,
                acceptable: true,
            },
        )));
    }
    Ok(None)
}
