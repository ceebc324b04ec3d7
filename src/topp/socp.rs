//! Problem (5) as a second-order cone program (Verscheure et al., IEEE TAC 2009), solved with
//! Clarabel ([`crate::solvers::clarabel`]); no Ipopt involved.
//!
//! On the grid, rows and bounds of the Ipopt transcription ([`super::build_free_space_nlp`]),
//! with `a_k = (b_{k+1} − b_k)/(2Δs_k)` substituted, the variables are `b_k` and `c_k` at the
//! free nodes `k = 1 … N−1` and `d_k` on the intervals `k = 0 … N−1`:
//!
//! ```text
//! minimise    N Σ_k 2Δs_k d_k                 (N·T, O(1) coefficients)
//! subject to  c_k² ≤ b_k                      ‖(2c_k, b_k − 1)‖ ≤ b_k + 1         (c_k ≤ √b_k)
//!             d_k (c_k + c_{k+1}) ≥ 1          ‖(2, d_k − e_k)‖ ≤ d_k + e_k,  e_k = c_k + c_{k+1}
//!             lower − γ ≤ c_lo b_k + c_hi b_{k+1} ≤ upper − γ        (every canonical row)
//!             0 ≤ b_k ≤ b_max,k
//! ```
//!
//! Both products are rotated second-order cones written as 3-dimensional Lorentz cones. At the
//! optimum `c_k = √b_k` and `d_k = 1 / (√b_k + √b_{k+1})`, so the objective is the exact time
//! `T` of the NLP. The boundary nodes are constants (`b = ṡ²`, `c = ṡ`) and not variables: a
//! fixed `b_0 = 0` would pin `c_0` to the tip of its cone, where no strictly feasible point
//! exists. Rows are scaled by their limit magnitude, as in [`super::add_limit_rows`].

use std::time::Instant;

use super::error::ToppError;
use super::grid::Grid;
use super::problem::FreeSpaceProblem;
use super::reachability::reachability_profile;
use super::rows::LoweredLimits;
use super::solution::{BackendOutcome, NodeValues};
use crate::nlp::{Multipliers, SolveStatus, SolveTiming};
use crate::solvers::clarabel::{solve_conic, ClarabelOptions, Cone, ConicProblem, ConicSolution};

/// Where the variables of the SOCP are.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeSpaceSocp {
    /// The conic program.
    pub problem: ConicProblem,
    /// `b` at the `N + 1` nodes: a variable index, or the fixed value of a boundary node.
    pub b: Vec<NodeValue>,
}

/// A node value of the SOCP: free (a variable) or fixed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NodeValue {
    /// Index of the variable.
    Variable(usize),
    /// A constant.
    Fixed(f64),
}

impl FreeSpaceSocp {
    /// `b_0 … b_N` read from a solution point `x`.
    pub fn node_values(&self, x: &[f64]) -> Vec<f64> {
        self.b
            .iter()
            .map(|v| match *v {
                NodeValue::Variable(i) => x[i],
                NodeValue::Fixed(b) => b,
            })
            .collect()
    }
}

/// Rows of one cone block under construction.
#[derive(Default)]
struct Rows {
    a: Vec<(usize, usize, f64)>,
    h: Vec<f64>,
}

impl Rows {
    /// Adds the row `h − Σ coef·x ∈ cone` (coefficients as in `h − A x`, i.e. `A = coef`).
    fn push(&mut self, terms: &[(usize, f64)], h: f64) {
        let row = self.h.len();
        self.a.extend(
            terms
                .iter()
                .filter(|t| t.1 != 0.0)
                .map(|&(j, v)| (row, j, v)),
        );
        self.h.push(h);
    }
}

/// Builds the SOCP of problem (5) on `grid` with the rows and bounds of `lowered` and boundary
/// speeds `sdot_start`, `sdot_end` (1/s).
pub fn build_free_space_socp(
    grid: &Grid,
    lowered: &LoweredLimits,
    sdot_start: f64,
    sdot_end: f64,
) -> Result<FreeSpaceSocp, ToppError> {
    let n = grid.intervals();
    if lowered.b_max.len() != n + 1 {
        return Err(ToppError::InvalidSetting {
            field: "lowered.b_max".to_string(),
            reason: format!("{} values for {} nodes", lowered.b_max.len(), n + 1),
        });
    }
    // Variables: b_1..b_{N−1}, c_1..c_{N−1}, d_0..d_{N−1}.
    let free = n - 1;
    let b_var = |k: usize| k - 1;
    let c_var = |k: usize| free + k - 1;
    let d_var = |k: usize| 2 * free + k;
    let num_variables = 2 * free + n;
    let fixed = |k: usize| -> Option<f64> {
        if k == 0 {
            Some(sdot_start)
        } else if k == n {
            Some(sdot_end)
        } else {
            None
        }
    };
    let b_nodes: Vec<NodeValue> = (0..=n)
        .map(|k| match fixed(k) {
            Some(v) => NodeValue::Fixed(v * v),
            None => NodeValue::Variable(b_var(k)),
        })
        .collect();

    // The program minimises N·T (as the NLP does): O(1) objective coefficients took 15
    // instead of 17 Clarabel iterations at N = 1000.
    let mut q = vec![0.0; num_variables];
    for k in 0..n {
        q[d_var(k)] = 2.0 * grid.step(k) * n as f64;
    }

    // Nonnegative rows: node bounds, then the canonical rows. `b_k ≥ 0` needs no row: the cone
    // of `c_k² ≤ b_k` implies it.
    let mut lin = Rows::default();
    for k in 1..n {
        let cap = lowered.b_max[k];
        if cap.is_finite() {
            lin.push(&[(b_var(k), 1.0)], cap); // b_k ≤ b_max
        }
    }
    for row in &lowered.rows {
        let k = row.interval;
        if k >= n {
            return Err(ToppError::InvalidSetting {
                field: "lowered.rows".to_string(),
                reason: format!("a row names interval {k}, the grid has {n}"),
            });
        }
        let scale = [row.lower, row.upper]
            .iter()
            .filter(|v| v.is_finite())
            .map(|v| v.abs())
            .fold(0.0, f64::max)
            .max(1e-9);
        let da = row.alpha / (2.0 * grid.step(k));
        let (c_lo, c_hi) = ((row.beta_lo - da) / scale, (row.beta_hi + da) / scale);
        // Σ coef·b with fixed nodes moved to the constant.
        let mut terms = Vec::with_capacity(2);
        let mut constant = 0.0;
        for (node, coef) in [(k, c_lo), (k + 1, c_hi)] {
            match b_nodes[node] {
                NodeValue::Variable(i) => terms.push((i, coef)),
                NodeValue::Fixed(b) => constant += coef * b,
            }
        }
        if terms.iter().all(|t| t.1 == 0.0) {
            continue; // constant rows are checked before solving
        }
        if row.upper.is_finite() {
            // Σ coef·b ≤ (upper − γ)/scale − constant
            lin.push(&terms, (row.upper - row.gamma) / scale - constant);
        }
        if row.lower.is_finite() {
            let neg: Vec<(usize, f64)> = terms.iter().map(|&(i, v)| (i, -v)).collect();
            lin.push(&neg, constant - (row.lower - row.gamma) / scale);
        }
    }

    // Second-order cones, three rows each.
    let mut soc = Rows::default();
    let mut cones = vec![Cone::Nonnegative(lin.h.len())];
    for k in 1..n {
        // (b + 1, 2c, b − 1): h − A x with A rows (−b), (−2c), (−b).
        soc.push(&[(b_var(k), -1.0)], 1.0);
        soc.push(&[(c_var(k), -2.0)], 0.0);
        soc.push(&[(b_var(k), -1.0)], -1.0);
        cones.push(Cone::SecondOrder(3));
    }
    for k in 0..n {
        // e = c_k + c_{k+1}: variables or the constant ṡ of a boundary node.
        let mut e_terms = Vec::with_capacity(2);
        let mut e_const = 0.0;
        for node in [k, k + 1] {
            match fixed(node) {
                Some(v) => e_const += v,
                None => e_terms.push((c_var(node), 1.0)),
            }
        }
        // (d + e, 2, d − e)
        let mut plus = vec![(d_var(k), -1.0)];
        plus.extend(e_terms.iter().map(|&(i, v)| (i, -v)));
        soc.push(&plus, e_const);
        soc.push(&[], 2.0);
        let mut minus = vec![(d_var(k), -1.0)];
        minus.extend(e_terms.iter().copied());
        soc.push(&minus, -e_const);
        cones.push(Cone::SecondOrder(3));
    }
    let offset = lin.h.len();
    let mut a = lin.a;
    a.extend(soc.a.into_iter().map(|(i, j, v)| (i + offset, j, v)));
    let mut h = lin.h;
    h.extend(soc.h);
    Ok(FreeSpaceSocp {
        problem: ConicProblem {
            num_variables,
            q,
            a,
            h,
            cones,
        },
        b: b_nodes,
    })
}

/// Solves `problem` as an SOCP with Clarabel ([`build_free_space_socp`], [`solve_conic`]), for
/// [`super::FreeSpaceBackend::Clarabel`].
///
/// When Clarabel certifies infeasibility, the error is the reachability analysis's
/// ([`ToppError::NotControllable`] naming the node, or [`ToppError::BoundarySpeed`]); a failed
/// solve whose iterate is no checkable motion is [`ToppError::NotSolved`].
///
/// The result's `status` is Clarabel's, mapped ([`crate::nlp::SolveStatus`]); `iterations` are
/// Clarabel's interior-point iterations, `solve_timing` holds the wall time of Clarabel's setup
/// and solve (as `backend_seconds`), `multipliers` are empty (the conic duals belong to other
/// rows than the NLP's).
pub(crate) fn solve_by_socp(
    problem: &FreeSpaceProblem,
    options: &ClarabelOptions,
) -> Result<NodeValues, ToppError> {
    let started = Instant::now();
    let (grid, lowered) = (problem.grid(), problem.lowered());
    let (start_speed, end_speed) = (problem.start_speed(), problem.end_speed());
    let socp = build_free_space_socp(grid, lowered, start_speed, end_speed)?;
    let solution: ConicSolution = solve_conic(&socp.problem, options)?;
    if solution.status == SolveStatus::Infeasible {
        // Clarabel's certificate says that, not where: the reachability analysis of the same
        // rows names the first node from which the end cannot be reached.
        reachability_profile(grid, lowered, start_speed, end_speed)?;
        return Err(ToppError::NotSolved {
            backend: "clarabel",
            status: solution.status,
            reason: format!(
                "Clarabel reports {} but the reachability analysis of the same rows finds a \
                 feasible profile; tighten ClarabelOptions::tolerance",
                solution.clarabel_status
            ),
        });
    }
    let b = socp.node_values(&solution.x);
    let outcome = BackendOutcome {
        backend: "clarabel",
        status: solution.status,
        iterations: solution.iterations,
        timing: SolveTiming {
            total_seconds: solution.seconds,
            backend_seconds: solution.seconds,
            ..SolveTiming::default()
        },
        multipliers: Multipliers::default(),
    };
    Ok(NodeValues {
        b,
        outcome,
        started,
    })
}
