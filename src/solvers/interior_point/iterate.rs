//! The iterations: optimality test, barrier update, the Newton system, the line search and
//! the step.

// The iterate lives in parallel arrays (w, its bounds, z_L, z_U, the step): loops over their
// index read as the formulas do, where zipping four or five iterators would not.
#![allow(clippy::needless_range_loop)]

use std::time::Instant;

use super::barrier::{Barrier, Progress};
use super::kkt::{initial_multipliers, record_kkt, Kkt};
use super::restoration::{restore, RestorationStart};
use super::state::{inf_norm, State, Stop};
use super::step::{newton_directions, newton_step, NewtonStep};
use super::watchdog::{Direction, Watchdog};
use super::{BarrierUpdate, InteriorPointOptions};
use crate::nlp::{Control, IterationRecord, SolveMonitor, SolveStatus};

/// Ipopt's acceptable level (`acceptable_tol`): an optimality error at most this, in
/// [`ACCEPTABLE_ITERATIONS`] iterations in a row (Ipopt's `acceptable_iter`), ends the solve as
/// [`SolveStatus::Acceptable`]. Ipopt's other acceptable tolerances (constraint violation and
/// complementarity 1e-2, dual infeasibility 1e10) hold there already (the optimality error
/// bounds them on the scaled problem). Where the last digits do not settle — a degenerate
/// optimum whose Newton steps need an inertia correction each iteration and, with it, grow to
/// 1e-3 and back — the iterations stop instead of running on: a two_robots case of the seeded
/// suite (215) spent 340 of its 398 first-round iterations there, the objective fixed to nine
/// digits, where Ipopt took 61 (BENCHMARKS.md §21).
const ACCEPTABLE_TOLERANCE: f64 = 1e-6;

/// See [`ACCEPTABLE_TOLERANCE`].
const ACCEPTABLE_ITERATIONS: usize = 15;

/// Restoration phases one solve may start: the next ends it as
/// [`SolveStatus::NumericalFailure`] (`Restoration_Repeated`), for a caller's fallback to take
/// over. Each restoration of the seeded suite's five-times-and-more solves (3 of its 465 native
/// solves) reached a feasible point from which the iterations went back to the same nearly
/// feasible stationary point, and every one of them ended without a solution (locally
/// infeasible, a failed step, or after all 1000 iterations of a round: case 164, whose fallback
/// then declares the round infeasible in 56); solves with at most three ended optimal but two
/// (BENCHMARKS.md §21). Ipopt has no such limit.
const MAX_RESTORATIONS: usize = 4;

/// The iterations; `Ok((status, name))` when they end normally.
pub(super) fn iterate(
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
    if !s.warm {
        initial_multipliers(s, &mut kkt);
    }
    let floor = (options.tolerance / 10.0).max(options.mu_min);
    let mut barrier = Barrier::new(options.barrier, options.mu_init, floor, s);
    let mut tiny_step = false;
    let mut c = vec![0.0; m];
    s.residual_into(&s.w, &s.g, &mut c);
    let theta0 = c.iter().map(|v| v.abs()).sum::<f64>();
    let theta_max = 1e4 * theta0.max(1.0);
    let theta_min = 1e-4 * theta0.max(1.0);
    let mut filter: Vec<(f64, f64)> = Vec::new();
    let mut watchdog = Watchdog::new();
    let mut hess = vec![0.0; s.nlp.hessian_nnz()];
    let mut record = IterationRecord {
        iteration: 0,
        objective: s.f / s.obj_scale,
        primal_infeasibility: 0.0,
        dual_infeasibility: 0.0,
        mu: barrier.mu,
        step_norm: 0.0,
        regularization: 0.0,
        alpha_dual: 0.0,
        alpha_primal: 0.0,
        line_search_trials: 0,
        restoration: false,
    };
    let (mut lambda, mut sigma) = (Vec::new(), Vec::new());
    // Iterations in a row at the acceptable level (the restoration phase's not counted).
    let mut acceptable_run = 0;
    let mut restorations = 0;
    loop {
        // Restoration iterations are iterations too (they are in the log).
        let iteration = log.len();
        s.refresh_aty();
        s.residual_into(&s.w, &s.g, &mut c);
        let (err, primal, dual) = s.error(&c, 0.0);
        record.iteration = iteration;
        record.objective = s.f / s.obj_scale;
        record.primal_infeasibility = primal;
        record.dual_infeasibility = dual;
        record.mu = barrier.mu;
        log.push(record);
        if monitor.on_iteration(&record) == Control::Stop {
            return Ok((SolveStatus::Cancelled, "Cancelled"));
        }
        if err <= options.tolerance {
            return Ok((SolveStatus::Optimal, "Solve_Succeeded"));
        }
        acceptable_run = if err <= ACCEPTABLE_TOLERANCE.max(options.tolerance) {
            acceptable_run + 1
        } else {
            0
        };
        if acceptable_run >= ACCEPTABLE_ITERATIONS {
            return Ok((SolveStatus::Acceptable, "Solved_To_Acceptable_Level"));
        }
        if let Some(limit) = s.limit_reached(iteration, options) {
            return Ok(limit);
        }
        let progress = Progress {
            error: err,
            objective: s.f,
            violation: c.iter().map(|v| v.abs()).sum(),
            tiny_step,
        };
        if barrier.update(s, &c, &progress) {
            filter.clear();
        }
        // The Newton system.
        s.hessian_into(s.obj_scale, &mut lambda, &mut hess)?;
        sigma.clear();
        sigma.resize(nw, 0.0);
        s.add_bound_sigma(&mut sigma);
        kkt.fill(s, &hess, &sigma);
        let kkt_started = Instant::now();
        let delta_w = kkt.factor_corrected(nw, m, barrier.mu);
        record_kkt(&mut s.timing.linear_factorizations, kkt_started);
        let Some(delta_w) = delta_w else {
            return Err(Stop::Done(
                SolveStatus::NumericalFailure,
                "Error_In_Step_Computation",
            ));
        };
        let tau = barrier.tau(err);
        let step = match barrier.oracle() {
            Some(BarrierUpdate::QualityFunction) => {
                // (the update above cleared the filter: every free iteration has a new μ)
                let (aff, cen) = newton_directions(s, &mut kkt, &c)?;
                barrier.quality_function(s, &aff, &cen, &c, tau)
            }
            Some(BarrierUpdate::Loqo) => {
                if barrier.loqo(s) {
                    filter.clear();
                }
                newton_step(s, &mut kkt, barrier.mu, &c)?
            }
            _ => newton_step(s, &mut kkt, barrier.mu, &c)?,
        };
        let (alpha_max, alpha_z) = step.fraction_to_boundary(s, tau);
        let mut direction = Direction {
            step,
            alpha_max,
            alpha_z,
            tau,
            mu: barrier.mu,
        };
        let (alpha, trials, accepted) = watchdog.search(
            (s, &mut kkt),
            (&mut direction, &mut c),
            &mut filter,
            (theta_max, theta_min),
        )?;
        let Direction {
            step: NewtonStep {
                dy, dzl, dzu, dw, ..
            },
            alpha_z,
            mu,
            ..
        } = direction;
        let Some(trial) = accepted else {
            // No acceptable step: the feasibility restoration phase, unless the point is
            // feasible already (then it cannot lower the infeasibility; Ipopt fails there too).
            if inf_norm(&c) <= options.tolerance {
                return Err(Stop::Done(
                    SolveStatus::NumericalFailure,
                    "Search_Direction_Becomes_Too_Small",
                ));
            }
            restorations += 1;
            if restorations > MAX_RESTORATIONS {
                return Err(Stop::Done(
                    SolveStatus::NumericalFailure,
                    "Restoration_Repeated",
                ));
            }
            let start = RestorationStart {
                mu,
                filter: &mut filter,
                theta_max,
            };
            restore(s, &mut kkt, start, options, monitor, log)?;
            watchdog = Watchdog::new();
            acceptable_run = 0;
            tiny_step = false;
            (record.step_norm, record.alpha_primal, record.alpha_dual) = (0.0, 0.0, 0.0);
            (record.regularization, record.line_search_trials) = (0.0, 0);
            continue;
        };
        // Take the step.
        tiny_step = trial.tiny;
        s.w = trial.w;
        s.f = trial.f;
        s.g = trial.g;
        for i in 0..m {
            s.y[i] += alpha * dy[i];
        }
        s.step_bound_multipliers(alpha_z, (&dzl, &dzu), mu);
        s.derivatives()?;
        record.step_norm = alpha * inf_norm(&dw);
        record.regularization = delta_w;
        record.alpha_primal = alpha;
        record.alpha_dual = alpha_z;
        record.line_search_trials = trials;
    }
}
