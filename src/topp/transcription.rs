//! Transcription of the free-space problem (5) into an NLP.
//!
//! Variables on a grid of `N` intervals: `b_k = ṡ²(s_k)` at the nodes; the path acceleration
//! `a_k = s̈` is constant on interval `k` and follows from `b_{k+1} − b_k = 2 a_k Δs_k`, so it is
//! eliminated. Constraints:
//!
//! - every limit lowered to the canonical form `lower ≤ α a_k + β b(s) + γ ≤ upper` at three
//!   points of each interval: `s_k`, the midpoint and `s_{k+1}`, with `b(s)` the linear
//!   interpolation of `b_k` and `b_{k+1}` (exact, since `b' = 2a` is constant on the interval):
//!   torques (`α = m`, `β = c`, `γ = g`), accelerations (`α = q'`, `β = q''`, `γ = 0`). All
//!   constraints are linear rows: no AD is spent on them;
//! - velocity limits `b ≤ min_i (v_i / |q'_i|)²` (and Cartesian speed limits
//!   `b ≤ (v_max / ‖J q'‖)²`) as bounds at the nodes, and as rows at midpoints where the node
//!   bounds do not imply them;
//! - `b_0`, `b_N` fixed to the squared boundary speeds.
//!
//! Rows implied by the other rows of the same point are dropped exactly before transcription
//! (see [`super::presolve`]); they cannot change the feasible set.
//!
//! Objective: `T = Σ_k 2 Δs_k / (√b_k + √b_{k+1})`, the exact time of an interval of constant
//! acceleration, convex in `b` (Verscheure et al. 2009); all constraints are linear in `b`.
//!
//! Why three points per interval: torques only at the midpoints are not a guarantee between
//! grid points, where the robot actually is. With the nodes included the torque is enforced at
//! both ends and the middle of each interval of constant acceleration; what remains between them
//! is second order in `Δs` and is measured by the independent checker
//! ([`super::check_trajectory`]) on every result.

use super::error::ToppError;
use super::grid::Grid;
use super::rows::{LimitKind, LoweredLimits};
use crate::nlp::{Block, Group, Nlp, NlpBuilder};
use crate::scalar::Scalar;

/// The NLP of problem (5) and where its variables are.
pub struct FreeSpaceNlp {
    /// The problem.
    pub nlp: Nlp,
    /// `b_0 … b_N` (the only variables: `a_k` is eliminated).
    pub b: Group,
}

/// `2 Δs / (√b_k + √b_{k+1})`, the exact time of one interval of constant acceleration.
/// A node whose `b` is fixed enters as the constant `√b` (`fixed_lo`/`fixed_hi`), so that
/// `√b` is never differentiated at a fixed `b = 0`.
struct IntervalTime {
    ds: f64,
    /// Objective scaling: the NLP minimises `weight · T`.
    weight: f64,
    fixed_lo: Option<f64>,
    fixed_hi: Option<f64>,
}

impl Block for IntervalTime {
    fn num_inputs(&self) -> usize {
        2 - usize::from(self.fixed_lo.is_some()) - usize::from(self.fixed_hi.is_some())
    }
    fn num_outputs(&self) -> usize {
        1
    }
    fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
        let mut inputs = x.iter();
        let mut speed = |fixed: Option<f64>| match fixed {
            Some(e) => S::cst(e),
            None => inputs.next().expect("one input per free node").sqrt(),
        };
        let (lo, hi) = (speed(self.fixed_lo), speed(self.fixed_hi));
        out[0] = (lo + hi).recip() * (2.0 * self.ds * self.weight);
    }
}

/// Builds the NLP of problem (5) with boundary speeds `sdot_start`, `sdot_end` (1/s) and the
/// start point `b_start` (length `N + 1`).
///
/// The only variables are `b_0 … b_N` (`b_0`, `b_N` fixed): `a_k = (b_{k+1} − b_k) / (2Δs_k)` is
/// substituted into every row, which leaves one variable per node and only inequality rows, the
/// smallest KKT system for Ipopt. The objective `Σ 2Δs_k / (√b_k + √b_{k+1})` is evaluated at
/// `b > 0` only: interior nodes stay strictly positive under the barrier
/// (`bound_relax_factor = 0`), fixed nodes enter as constants.
pub fn build_free_space_nlp(
    grid: &Grid,
    lowered: &LoweredLimits,
    sdot_start: f64,
    sdot_end: f64,
    b_start: &[f64],
) -> Result<FreeSpaceNlp, ToppError> {
    let n = grid.intervals();
    let mut builder = NlpBuilder::new();
    let b = builder.add_variables("b", n + 1, 0.0, f64::INFINITY, 0.0)?;
    for (k, (&cap, &b0)) in lowered.b_max.iter().zip(b_start).enumerate() {
        builder.set_variable_bounds(b.at(k), 0.0, cap)?;
        // Strictly inside (0, cap] so that √b is differentiable at the start.
        let floor = 1e-6 * cap.min(1.0);
        builder.set_initial_value(b.at(k), b0.clamp(floor, cap))?;
    }
    for (k, v) in [(0, sdot_start), (n, sdot_end)] {
        builder.set_variable_bounds(b.at(k), v * v, v * v)?;
        builder.set_initial_value(b.at(k), v * v)?;
    }
    for k in 0..n {
        let fixed_lo = (k == 0).then_some(sdot_start);
        let fixed_hi = (k + 1 == n).then_some(sdot_end);
        let mut vars = Vec::with_capacity(2);
        if fixed_lo.is_none() {
            vars.push(b.at(k));
        }
        if fixed_hi.is_none() {
            vars.push(b.at(k + 1));
        }
        // The NLP minimises N·T: the gradient of T with respect to one b_k is O(Δs), which
        // would let Ipopt's dual-infeasibility test stop 5e-5 short of the optimum at N = 1000.
        let block = IntervalTime {
            ds: grid.step(k),
            weight: n as f64,
            fixed_lo,
            fixed_hi,
        };
        builder.add_objective_block("interval_time", block, &vars)?;
    }
    add_limit_rows(&mut builder, grid, lowered, &b)?;
    Ok(FreeSpaceNlp {
        nlp: builder.build()?,
        b,
    })
}

/// Adds every canonical row of `lowered` as a linear row in `b` (group `b`, `N + 1` nodes):
/// `a_k = (b_{k+1} − b_k) / (2Δs_k)` is substituted, rows are scaled to O(1) by their limit
/// magnitude, and constant rows (checked before solving) are skipped.
pub fn add_limit_rows(
    builder: &mut NlpBuilder,
    grid: &Grid,
    lowered: &LoweredLimits,
    b: &Group,
) -> Result<(), ToppError> {
    for row in &lowered.rows {
        // Rows are scaled to O(1) by their limit magnitude.
        let scale = [row.lower, row.upper]
            .iter()
            .filter(|v| v.is_finite())
            .map(|v| v.abs())
            .fold(0.0, f64::max)
            .max(1e-9);
        let k = row.interval;
        // α a_k with a_k = (b_{k+1} − b_k) / (2Δs_k).
        let da = row.alpha / (2.0 * grid.step(k));
        let (c_lo, c_hi) = ((row.beta_lo - da) / scale, (row.beta_hi + da) / scale);
        let mut terms = Vec::with_capacity(2);
        if c_lo != 0.0 {
            terms.push((b.at(k), c_lo));
        }
        if c_hi != 0.0 {
            terms.push((b.at(k + 1), c_hi));
        }
        if terms.is_empty() {
            continue; // constant rows are checked before solving
        }
        let label = match row.kind {
            LimitKind::Torque => "torque",
            LimitKind::Acceleration => "acceleration",
            LimitKind::Velocity | LimitKind::CartesianSpeed => "speed",
        };
        builder.add_linear_constraint(
            label,
            &terms,
            (row.lower - row.gamma) / scale,
            (row.upper - row.gamma) / scale,
        )?;
    }
    Ok(())
}
