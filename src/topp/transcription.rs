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
use super::limits::Limits;
use super::presolve::essential_rows;
use super::samples::{PathSamples, PointSample};
use crate::nlp::{Block, Group, Nlp, NlpBuilder};
use crate::scalar::Scalar;

/// What a canonical row limits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub enum LimitKind {
    /// A joint torque.
    Torque,
    /// A joint velocity.
    Velocity,
    /// A joint acceleration.
    Acceleration,
    /// The Cartesian speed of a frame (index into [`Limits::cartesian_speed`]).
    CartesianSpeed,
}

impl std::fmt::Display for LimitKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            LimitKind::Torque => "torque",
            LimitKind::Velocity => "velocity",
            LimitKind::Acceleration => "acceleration",
            LimitKind::CartesianSpeed => "Cartesian speed",
        })
    }
}

/// `lower ≤ α a_k + β_lo b_k + β_hi b_{k+1} + γ ≤ upper` on interval `k`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntervalRow {
    /// Interval index `k`.
    pub interval: usize,
    /// Path parameter of the point the row is evaluated at.
    pub s: f64,
    /// What the row limits.
    pub kind: LimitKind,
    /// Joint index (or Cartesian limit index).
    pub index: usize,
    /// Coefficient of `a_k`.
    pub alpha: f64,
    /// Coefficient of `b_k`.
    pub beta_lo: f64,
    /// Coefficient of `b_{k+1}`.
    pub beta_hi: f64,
    /// Constant term.
    pub gamma: f64,
    /// Lower limit.
    pub lower: f64,
    /// Upper limit.
    pub upper: f64,
}

/// All limits lowered onto the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct LoweredLimits {
    /// Canonical rows (torque, acceleration, midpoint speed rows).
    pub rows: Vec<IntervalRow>,
    /// Upper bound on `b` at each node (from velocity and Cartesian speed limits), `N + 1`.
    pub b_max: Vec<f64>,
}

/// Largest `b = ṡ²` allowed by the velocity and Cartesian speed limits at one point.
fn b_max_at(p: &PointSample, limits: &Limits) -> f64 {
    let mut b = f64::INFINITY;
    for (i, &v) in limits.velocity.iter().enumerate() {
        let d = p.dq[i].abs();
        if d > 0.0 {
            b = b.min((v / d).powi(2));
        }
    }
    for (c, &gain) in limits.cartesian_speed.iter().zip(&p.frame_speed_gain) {
        if gain > 0.0 {
            b = b.min((c.max_speed / gain).powi(2));
        }
    }
    b
}

/// Lowers every limit onto the grid (see the module documentation).
pub fn lower_limits(grid: &Grid, samples: &PathSamples, limits: &Limits) -> LoweredLimits {
    let n = grid.intervals();
    let b_max: Vec<f64> = samples.nodes.iter().map(|p| b_max_at(p, limits)).collect();
    let mut rows = Vec::new();
    let mut point_rows: Vec<IntervalRow> = Vec::new();
    for k in 0..n {
        let points = [
            (&samples.nodes[k], 0.0),
            (&samples.midpoints[k], 0.5),
            (&samples.nodes[k + 1], 1.0),
        ];
        for (p, w) in points {
            point_rows.clear();
            let mut push = |kind, index, alpha: f64, beta: f64, gamma, lower, upper| {
                point_rows.push(IntervalRow {
                    interval: k,
                    s: p.s,
                    kind,
                    index,
                    alpha,
                    beta_lo: (1.0 - w) * beta,
                    beta_hi: w * beta,
                    gamma,
                    lower,
                    upper,
                })
            };
            for i in 0..limits.dof() {
                push(
                    LimitKind::Torque,
                    i,
                    p.m[i],
                    p.c[i],
                    p.g[i],
                    limits.torque_lower[i],
                    limits.torque_upper[i],
                );
            }
            if let Some((lo, hi)) = &limits.acceleration {
                for i in 0..limits.dof() {
                    if p.dq[i] != 0.0 || p.ddq[i] != 0.0 {
                        push(
                            LimitKind::Acceleration,
                            i,
                            p.dq[i],
                            p.ddq[i],
                            0.0,
                            lo[i],
                            hi[i],
                        );
                    }
                }
            }
            // The range of b at this point implied by the node bounds alone.
            let b_range_top = if w == 0.0 {
                b_max[k]
            } else if w == 1.0 {
                b_max[k + 1]
            } else {
                0.5 * (b_max[k] + b_max[k + 1])
            };
            if w == 0.5 {
                // Speed at the midpoint: b_mid ≤ b_max(mid); needed only where the node bounds
                // do not already imply it.
                let mid = b_max_at(p, limits);
                if mid.is_finite() && mid < b_range_top {
                    push(
                        LimitKind::Velocity,
                        0,
                        0.0,
                        1.0,
                        0.0,
                        f64::NEG_INFINITY,
                        mid,
                    );
                }
            }
            let candidates: Vec<&IntervalRow> = point_rows.iter().collect();
            for i in essential_rows(&candidates, 0.0, b_range_top) {
                rows.push(point_rows[i]);
            }
        }
    }
    LoweredLimits { rows, b_max }
}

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
