//! Ipopt's watchdog procedure (Chamberlain, Powell, Lemaréchal & Pedersen 1982, as Ipopt's
//! backtracking line search applies it with `watchdog_shortened_iter_trigger = 10` and
//! `watchdog_trial_iter_max = 3`): after ten iterations in a row at one barrier parameter whose
//! steps the line search shortened, the largest steps are taken for up to three iterations
//! even where the filter rejects them; the procedure succeeds when one of them is acceptable
//! against the point where it started, and otherwise the iterate returns to that point and
//! backtracks along its direction from half the largest step.
//!
//! It breaks the stalls in which the filter lets a point near a corner of the feasible set
//! move only by tiny steps: box_conveyor (γ_t = 0) on 51 nearly uniform nodes took 240
//! iterations in its first round, 3.8e-5 of primal infeasibility left and steps of 2⁻⁹ for
//! more than 200 of them, where Ipopt (which has the procedure) took 16 (BENCHMARKS.md §21).

use super::kkt::Kkt;
use super::line_search::{is_tiny, line_search, LineSearchInput, Reference, Search, Trial};
use super::state::{State, Stop};
use super::step::NewtonStep;

/// Shortened steps in a row that start the procedure (Ipopt's
/// `watchdog_shortened_iter_trigger`).
const SHORTENED_TRIGGER: usize = 10;

/// Tentative steps before the procedure gives up (Ipopt's `watchdog_trial_iter_max`).
const TRIAL_MAX: usize = 3;

/// A Newton step with the step sizes the fraction to the boundary allows.
#[derive(Clone)]
pub(super) struct Direction {
    pub(super) step: NewtonStep,
    /// Largest primal step size.
    pub(super) alpha_max: f64,
    /// Dual step size of the bound multipliers.
    pub(super) alpha_z: f64,
    pub(super) tau: f64,
    pub(super) mu: f64,
}

impl Direction {
    fn input(&self, (theta_max, theta_min): (f64, f64)) -> LineSearchInput<'_> {
        LineSearchInput {
            dw: &self.step.dw,
            grad_phi: &self.step.grad_phi,
            rhs_w: &self.step.rhs_w,
            alpha_max: self.alpha_max,
            tau: self.tau,
            mu: self.mu,
            theta_max,
            theta_min,
        }
    }
}

/// The point where the procedure started, its residual and its direction.
struct Start {
    w: Vec<f64>,
    y: Vec<f64>,
    zl: Vec<f64>,
    zu: Vec<f64>,
    f: f64,
    grad: Vec<f64>,
    g: Vec<f64>,
    jac: Vec<f64>,
    c: Vec<f64>,
    direction: Direction,
    reference: Reference,
    /// Tentative steps taken since.
    trials: usize,
}

/// The procedure's state across iterations.
pub(super) struct Watchdog {
    shortened: usize,
    last_mu: f64,
    start: Option<Box<Start>>,
}

impl Watchdog {
    pub(super) fn new() -> Self {
        Self {
            shortened: 0,
            last_mu: f64::NAN,
            start: None,
        }
    }

    /// The line search of this iteration along `direction` from the current point of `s`
    /// with residual `c`: as [`line_search`], within the procedure where it applies. When the
    /// procedure gives up, `s`, `c` and `direction` are those of its starting point again.
    /// Returns the step size, the trials and the accepted point.
    pub(super) fn search(
        &mut self,
        (s, kkt): (&mut State<'_>, &mut Kkt),
        (direction, c): (&mut Direction, &mut Vec<f64>),
        filter: &mut Vec<(f64, f64)>,
        theta_bounds: (f64, f64),
    ) -> Result<(f64, usize, Option<Trial>), Stop> {
        // A new barrier parameter ends the procedure where it is (Ipopt resets its counters).
        if direction.mu != self.last_mu {
            self.last_mu = direction.mu;
            self.shortened = 0;
            self.start = None;
        }
        let tiny = is_tiny(s, &direction.step.dw);
        if tiny && self.start.is_some() {
            self.give_up(s, direction, c);
            let input = direction.input(theta_bounds);
            let search = Search::Backtrack {
                tiny: is_tiny(s, &direction.step.dw),
                restored: true,
                skip_first: false,
            };
            return self.counted(line_search(s, kkt, &input, c, filter, search)?);
        }
        if !tiny && self.start.is_none() && self.shortened >= SHORTENED_TRIGGER {
            let reference = Reference::of(s, &direction.input(theta_bounds), c);
            self.start = Some(Box::new(Start {
                w: s.w.clone(),
                y: s.y.clone(),
                zl: s.zl.clone(),
                zu: s.zu.clone(),
                f: s.f,
                grad: s.grad.clone(),
                g: s.g.clone(),
                jac: s.jac.clone(),
                c: c.clone(),
                direction: direction.clone(),
                reference,
                trials: 0,
            }));
        }
        let Some(start) = &mut self.start else {
            let input = direction.input(theta_bounds);
            let search = Search::Backtrack {
                tiny,
                restored: false,
                skip_first: false,
            };
            return self.counted(line_search(s, kkt, &input, c, filter, search)?);
        };
        let search = Search::Watchdog {
            reference: start.reference,
            alpha_test: start.direction.alpha_max,
        };
        let input = direction.input(theta_bounds);
        let (alpha, trials, trial) = line_search(s, kkt, &input, c, filter, search)?;
        match trial {
            Some(trial) if trial.acceptable => {
                self.start = None;
                self.counted((alpha, trials, Some(trial)))
            }
            Some(trial) if start.trials < TRIAL_MAX => {
                start.trials += 1;
                self.counted((alpha, trials, Some(trial)))
            }
            _ => {
                self.give_up(s, direction, c);
                let input = direction.input(theta_bounds);
                let search = Search::Backtrack {
                    tiny: is_tiny(s, &direction.step.dw),
                    restored: true,
                    skip_first: true,
                };
                let (alpha, more, trial) = line_search(s, kkt, &input, c, filter, search)?;
                self.counted((alpha, trials + more, trial))
            }
        }
    }

    /// Counts a shortened step (or resets the count for a full one).
    fn counted(
        &mut self,
        result: (f64, usize, Option<Trial>),
    ) -> Result<(f64, usize, Option<Trial>), Stop> {
        match &result.2 {
            Some(trial) if trial.first => self.shortened = 0,
            Some(_) => self.shortened += 1,
            None => {}
        }
        Ok(result)
    }

    /// Ends the procedure at its starting point: the iterate, its evaluations, its residual
    /// and its direction are restored.
    fn give_up(&mut self, s: &mut State<'_>, direction: &mut Direction, c: &mut Vec<f64>) {
        self.shortened = 0;
        if let Some(start) = self.start.take() {
            let start = *start;
            (s.w, s.y, s.zl, s.zu) = (start.w, start.y, start.zl, start.zu);
            (s.f, s.grad, s.g, s.jac) = (start.f, start.grad, start.g, start.jac);
            s.refresh_aty();
            *c = start.c;
            *direction = start.direction;
        }
    }
}
