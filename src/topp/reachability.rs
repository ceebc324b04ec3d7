//! A native solver of the discretised problem (5) by reachability analysis (the idea of
//! TOPP-RA, Pham & Pham, IEEE T-RO 2018): a backward pass computes the controllable sets, a
//! greedy forward pass picks the fastest admissible speed at every node. No external solver,
//! `O(N · rows per interval)` time, no allocation per stage.
//!
//! # The discrete problem
//!
//! Exactly the problem the Ipopt transcription solves ([`super::build_free_space_nlp`]): the same
//! grid, the same canonical rows [`LoweredLimits::rows`] and node bounds
//! `0 ≤ b_k ≤ b_max,k`, the same boundary speeds. With `a_k = (b_{k+1} − b_k) / (2Δs_k)`
//! substituted, every row of interval `k` is a pair of half-planes in `(x, y) = (b_k, b_{k+1})`:
//!
//! ```text
//! lower − γ ≤ c_lo x + c_hi y ≤ upper − γ,   c_lo = β_lo − α/(2Δs_k),  c_hi = β_hi + α/(2Δs_k)
//! ```
//!
//! so interval `k` admits the convex polygon `P_k` of `(b_k, b_{k+1})` pairs.
//!
//! # Backward pass: controllable sets
//!
//! `K_N = {ṡ_N²}` and `K_k = {x ∈ [0, b_max,k] : ∃ y ∈ K_{k+1}, (x, y) ∈ P_k}`, the speeds at
//! `s_k` from which the end speed can still be reached within the limits. `K_{k+1}` is an interval
//! `[lo, hi]`, so `K_k` is the projection onto `x` of the polygon `P_k ∩ {lo ≤ y ≤ hi}`: a
//! two-variable LP (minimise and maximise `x`), solved exactly by clipping the box
//! `[0, b_max,k] × [lo, hi]` with each half-plane (Sutherland–Hodgman on a convex polygon) and
//! taking the extreme vertices. An empty polygon means that no speed at `s_k` can be continued to
//! the end: [`ToppError::NotControllable`] names that `s`. A start speed outside `K_0` is a
//! [`ToppError::BoundarySpeed`] that gives the controllable range.
//!
//! # Forward pass: greedy
//!
//! From `b_0 = ṡ_0²`, `b_{k+1} = U_k(b_k) = max {y ∈ K_{k+1} : (b_k, y) ∈ P_k}`, the largest
//! speed that keeps the end reachable; with `x = b_k` fixed every half-plane is a bound on `y`,
//! so this is a minimum over the rows.
//!
//! # Why greedy is optimal here, and how it is verified
//!
//! `T = Σ 2Δs_k / (√b_k + √b_{k+1})` decreases in every `b_k`. If every `U_k` is nondecreasing
//! on `[min K_k, b_k]`, the greedy profile dominates every feasible profile `b'` node by node
//! (induction: `b'_k ≤ b_k` gives `b'_{k+1} ≤ U_k(b'_k) ≤ U_k(b_k) = b_{k+1}`), hence it is the
//! optimum of the discrete problem, not only an approximation. `U_k` is concave and piecewise
//! linear (a minimum of lines), so it is nondecreasing left of `b_k` iff one of the pieces active
//! at `b_k` has slope `≥ 0`: either `b_{k+1}` sits at the top of `K_{k+1}` or at a velocity bound
//! (slope 0), or at a row whose `y`-bound grows with `x` (`c_lo c_hi ≤ 0`, true for torque and
//! acceleration rows whenever `|β| Δs` is small against `|α|`, i.e. on fine grids). The forward
//! pass checks this at every node and reports it in [`ReachabilityProfile::optimality`];
//! the backend ([`super::FreeSpaceBackend::Reachability`]) returns [`SolveStatus::Optimal`] only when it holds at every
//! node and [`SolveStatus::Acceptable`] otherwise (the profile is then feasible and checked, but
//! a slower speed at the reported node might allow a faster next one; midpoint speed rows
//! `(b_k + b_{k+1})/2 ≤ b_max` of curved paths are the typical cause). On box_conveyor the
//! certificate holds at N = 50, 200 and 1000, the greedy profile lies above Ipopt's and
//! Clarabel's at every node, and `T` agrees with Ipopt's to about 1e-11 relative (Ipopt stops at
//! `tol = 1e-9`; tests/free_space_backends.rs).
//!
//! # Discretisation, compared with toppra
//!
//! toppra's TOPP-RA solves a different discretisation of the same continuous problem: with its
//! collocation scheme the constraints of stage `i` hold at the grid point `s_i` for
//! `(u_i, x_i)` only, while this crate enforces every limit at both ends and the midpoint of each
//! interval of constant `a_k`, with `b` interpolated linearly ([`super::transcription`]): the
//! rows at `s_{k+1}` with `(a_k, b_{k+1})` are the ones toppra does not have. Both converge to
//! the continuous optimum as `N` grows; on the same grid the durations differ by that
//! discretisation, not by the solver. On box_conveyor (`m`, `c`, `g` constant along the path)
//! toppra's `T` on the same `N + 1` grid points is 2e-8 relative below this crate's at
//! N = 50, 200 and 1000 (tools/toppra_timing.py, BENCHMARKS.md); on paths whose dynamics vary
//! along `s` the difference is of the order of the discretisation error itself. This module
//! solves this crate's discretisation, so that its `T` equals the Ipopt transcription's on the
//! same grid.

use std::time::Instant;

use super::error::ToppError;
use super::grid::Grid;
use super::problem::FreeSpaceProblem;
use super::rows::LoweredLimits;
use super::solution::{BackendOutcome, NodeValues};
use crate::nlp::{Multipliers, SolveStatus, SolveTiming};

/// Relative tolerance of the geometric tests (a vertex within it of a half-plane is inside).
pub(super) const TOL: f64 = 1e-12;
/// A half-plane whose normalised `y` coefficient is below this bounds `x` only.
pub(super) const NY_EPS: f64 = 1e-13;
/// Largest slope magnitude still read as "flat" by the optimality certificate.
const SLOPE_TOL: f64 = 1e-9;
/// Relative distance within which a bound counts as active in the certificate.
const ACTIVE_TOL: f64 = 1e-9;

/// Whether the greedy profile is proven optimal for the discretised problem (see the module
/// documentation).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum GreedyOptimality {
    /// At every node the greedy choice bounds every other feasible profile: the profile is the
    /// optimum of the discretised problem.
    Certified,
    /// At node `node` (`s`) the bound that fixed `b_{node+1}` falls with `b_node`, so a slower
    /// speed at `s` might allow a faster one after it: the profile is feasible, its optimality
    /// is not certified.
    NotCertified {
        /// The first such node.
        node: usize,
        /// Its path parameter.
        s: f64,
    },
}

/// The result of the two passes on a lowered problem.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ReachabilityProfile {
    /// `b_k = ṡ²` of the greedy forward pass at the `N + 1` nodes (1/s²).
    pub b: Vec<f64>,
    /// Controllable sets `K_k = [lo, hi]` of `b_k` at the `N + 1` nodes (1/s²).
    pub controllable: Vec<(f64, f64)>,
    /// Whether the profile is certified optimal.
    pub optimality: GreedyOptimality,
}

/// `nx x + ny y ≤ r` in `(x, y) = (b_k, b_{k+1})`, normalised to `max(|nx|, |ny|) = 1`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Plane {
    pub(super) nx: f64,
    pub(super) ny: f64,
    pub(super) r: f64,
}

impl Plane {
    fn new(nx: f64, ny: f64, r: f64) -> Option<Self> {
        let scale = nx.abs().max(ny.abs());
        (scale > 0.0 && scale.is_finite() && r.is_finite()).then(|| Self {
            nx: nx / scale,
            ny: ny / scale,
            r: r / scale,
        })
    }
    pub(super) fn excess(&self, (x, y): (f64, f64)) -> f64 {
        self.nx * x + self.ny * y - self.r
    }
    pub(super) fn tol(&self, (x, y): (f64, f64)) -> f64 {
        TOL * (1.0 + self.r.abs() + (self.nx * x).abs() + (self.ny * y).abs())
    }
}

/// The half-planes of every interval, stored flat: interval `k` owns
/// `planes[offsets[k]..offsets[k + 1]]`.
pub(super) struct StagePlanes {
    planes: Vec<Plane>,
    offsets: Vec<usize>,
}

impl StagePlanes {
    pub(super) fn new(grid: &Grid, lowered: &LoweredLimits) -> Self {
        let n = grid.intervals();
        // Two half-planes per row at most; counting sort by interval (rows of
        // `lower_limits` are already in interval order, a user's need not be).
        let mut counts = vec![0usize; n + 1];
        for row in &lowered.rows {
            counts[row.interval + 1] += 2;
        }
        for k in 0..n {
            counts[k + 1] += counts[k];
        }
        let mut fill = counts.clone();
        let mut slots: Vec<Option<Plane>> = vec![None; counts[n]];
        for row in &lowered.rows {
            let k = row.interval;
            let da = row.alpha / (2.0 * grid.step(k));
            let (c_lo, c_hi) = (row.beta_lo - da, row.beta_hi + da);
            if c_lo == 0.0 && c_hi == 0.0 {
                continue; // constant rows are checked before solving
            }
            if row.upper.is_finite() {
                slots[fill[k]] = Plane::new(c_lo, c_hi, row.upper - row.gamma);
            }
            if row.lower.is_finite() {
                slots[fill[k] + 1] = Plane::new(-c_lo, -c_hi, row.gamma - row.lower);
            }
            fill[k] += 2;
        }
        let mut planes = Vec::with_capacity(slots.len());
        let mut offsets = Vec::with_capacity(n + 1);
        for k in 0..n {
            offsets.push(planes.len());
            planes.extend(slots[counts[k]..counts[k + 1]].iter().flatten());
        }
        offsets.push(planes.len());
        Self { planes, offsets }
    }

    pub(super) fn stage(&self, k: usize) -> &[Plane] {
        &self.planes[self.offsets[k]..self.offsets[k + 1]]
    }
}

/// Two vertex buffers reused by every stage.
struct Clipper {
    poly: Vec<(f64, f64)>,
    next: Vec<(f64, f64)>,
}

impl Clipper {
    fn with_capacity(capacity: usize) -> Self {
        Self {
            poly: Vec::with_capacity(capacity),
            next: Vec::with_capacity(capacity),
        }
    }

    /// The `x` range of `[0, x_cap] × [y_lo, y_hi] ∩ planes`, `None` when empty.
    fn x_range(
        &mut self,
        x_cap: f64,
        (y_lo, y_hi): (f64, f64),
        planes: &[Plane],
    ) -> Option<(f64, f64)> {
        self.poly.clear();
        self.poly
            .extend_from_slice(&[(0.0, y_lo), (x_cap, y_lo), (x_cap, y_hi), (0.0, y_hi)]);
        for h in planes {
            self.next.clear();
            let m = self.poly.len();
            for i in 0..m {
                let (p, q) = (self.poly[i], self.poly[(i + 1) % m]);
                let (ep, eq) = (h.excess(p), h.excess(q));
                let (p_in, q_in) = (ep <= h.tol(p), eq <= h.tol(q));
                if p_in {
                    self.next.push(p);
                }
                // A crossing strictly between p and q (a vertex within the tolerance band is
                // its own crossing point).
                if (p_in && !q_in && ep < 0.0) || (!p_in && q_in && eq < 0.0) {
                    let t = ep / (ep - eq);
                    self.next
                        .push((p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1)));
                }
            }
            std::mem::swap(&mut self.poly, &mut self.next);
            if self.poly.is_empty() {
                return None;
            }
        }
        let lo = self.poly.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
        let hi = self
            .poly
            .iter()
            .map(|p| p.0)
            .fold(f64::NEG_INFINITY, f64::max);
        Some((lo.max(0.0), hi.min(x_cap)))
    }
}

/// Runs the backward and forward passes on a lowered problem (rows and node bounds of
/// [`super::lower_limits`]) with boundary speeds `sdot_start`, `sdot_end` (1/s).
///
/// The grid points and boundary speeds should have passed [`super::check_admissible`]; this
/// function then only fails when the limits cannot be met along the path:
/// [`ToppError::NotControllable`] at the first node (from the end) whose controllable set is
/// empty, or [`ToppError::BoundarySpeed`] when the start speed lies outside `K_0`.
pub fn reachability_profile(
    grid: &Grid,
    lowered: &LoweredLimits,
    sdot_start: f64,
    sdot_end: f64,
) -> Result<ReachabilityProfile, ToppError> {
    let n = grid.intervals();
    if lowered.b_max.len() != n + 1 {
        return Err(ToppError::InvalidSetting {
            field: "lowered.b_max".to_string(),
            reason: format!("{} values for {} nodes", lowered.b_max.len(), n + 1),
        });
    }
    if let Some(row) = lowered.rows.iter().find(|r| r.interval >= n) {
        return Err(ToppError::InvalidSetting {
            field: "lowered.rows".to_string(),
            reason: format!("a row names interval {}, the grid has {n}", row.interval),
        });
    }
    for (which, sdot) in [("start", sdot_start), ("end", sdot_end)] {
        if !(sdot.is_finite() && sdot >= 0.0) {
            return Err(ToppError::BoundarySpeed {
                which,
                sdot,
                reason: "must be a finite number >= 0 (the path is followed forward)".to_string(),
            });
        }
    }
    let (b_start, b_end) = (sdot_start * sdot_start, sdot_end * sdot_end);
    let stages = StagePlanes::new(grid, lowered);
    // Without a finite speed bound, b is capped far above every finite one (the polygon
    // arithmetic needs a finite box).
    let finite_top = lowered
        .b_max
        .iter()
        .copied()
        .filter(|b| b.is_finite())
        .fold(b_start.max(b_end).max(1.0), f64::max);
    let cap = |k: usize| {
        let b = lowered.b_max[k];
        if b.is_finite() {
            b.max(0.0)
        } else {
            1e6 * finite_top
        }
    };
    let widest = (0..n).map(|k| stages.stage(k).len()).max().unwrap_or(0);
    let mut clipper = Clipper::with_capacity(widest + 8);

    // Backward pass.
    let mut controllable = vec![(0.0, 0.0); n + 1];
    controllable[n] = (b_end, b_end);
    for k in (0..n).rev() {
        let next = controllable[k + 1];
        match clipper.x_range(cap(k), next, stages.stage(k)) {
            Some(range) => controllable[k] = range,
            None => {
                return Err(ToppError::NotControllable {
                    s: grid.nodes()[k],
                    node: k,
                    next_range: (next.0.max(0.0).sqrt(), next.1.max(0.0).sqrt()),
                })
            }
        }
    }
    let (lo0, hi0) = controllable[0];
    let slack0 = TOL * (1.0 + hi0.abs());
    if b_start < lo0 - slack0 || b_start > hi0 + slack0 {
        return Err(ToppError::BoundarySpeed {
            which: "start",
            sdot: sdot_start,
            reason: format!(
                "cannot be continued to the end speed {sdot_end} 1/s within the limits; the \
                 start speeds that can are {:.6} .. {:.6} 1/s",
                lo0.max(0.0).sqrt(),
                hi0.max(0.0).sqrt()
            ),
        });
    }

    // Forward pass.
    let mut b = vec![0.0; n + 1];
    b[0] = b_start;
    let mut optimality = GreedyOptimality::Certified;
    for k in 0..n {
        let x = b[k];
        let (mut y_lo, mut y_hi) = controllable[k + 1];
        let top = y_hi;
        for h in stages.stage(k) {
            if h.ny > NY_EPS {
                y_hi = y_hi.min((h.r - h.nx * x) / h.ny);
            } else if h.ny < -NY_EPS {
                y_lo = y_lo.max((h.r - h.nx * x) / h.ny);
            }
        }
        let y = y_hi.max(y_lo).max(0.0);
        b[k + 1] = y;
        // Certificate: is a nondecreasing piece of U_k active at x (only needed where a
        // feasible profile could be slower at node k)?
        let x_lo = controllable[k].0;
        if k > 0
            && x > x_lo + ACTIVE_TOL * (1.0 + x.abs())
            && optimality == GreedyOptimality::Certified
        {
            let near = |v: f64| v - y <= ACTIVE_TOL * (1.0 + y.abs());
            let flat_top = near(top);
            let rising = stages.stage(k).iter().any(|h| {
                h.ny > NY_EPS && near((h.r - h.nx * x) / h.ny) && -h.nx / h.ny >= -SLOPE_TOL
            });
            if !(flat_top || rising) {
                optimality = GreedyOptimality::NotCertified {
                    node: k,
                    s: grid.nodes()[k],
                };
            }
        }
    }
    b[n] = b_end;
    Ok(ReachabilityProfile {
        b,
        controllable,
        optimality,
    })
}

/// Solves `problem` by reachability analysis ([`reachability_profile`]), for
/// [`super::FreeSpaceBackend::Reachability`].
///
/// The result has `status` [`SolveStatus::Optimal`] when the greedy profile is certified
/// optimal for the discretised problem, [`SolveStatus::Acceptable`] when it is feasible but not
/// certified (see the module documentation), `iterations = 0` (two passes, not an iterative
/// method), `solve_timing` holding the time of the two passes (as `backend_seconds`; there are no
/// callbacks) and empty `multipliers`.
pub(crate) fn solve_by_reachability(problem: &FreeSpaceProblem) -> Result<NodeValues, ToppError> {
    let (profile, started) = greedy_profile(problem)?;
    Ok(reachability_node_values(profile, started))
}

/// The reachability profile of `problem` ([`reachability_profile`]) and when its passes started.
pub(crate) fn greedy_profile(
    problem: &FreeSpaceProblem,
) -> Result<(ReachabilityProfile, Instant), ToppError> {
    let started = Instant::now();
    let profile = reachability_profile(
        problem.grid(),
        problem.lowered(),
        problem.start_speed(),
        problem.end_speed(),
    )?;
    Ok((profile, started))
}

/// The node values of a reachability `profile`, whose passes began at `started`, as
/// [`solve_by_reachability`] describes them.
pub(crate) fn reachability_node_values(
    profile: ReachabilityProfile,
    started: Instant,
) -> NodeValues {
    let seconds = started.elapsed().as_secs_f64();
    let status = match profile.optimality {
        GreedyOptimality::Certified => SolveStatus::Optimal,
        GreedyOptimality::NotCertified { .. } => SolveStatus::Acceptable,
    };
    let outcome = BackendOutcome {
        backend: "reachability",
        status,
        iterations: 0,
        timing: SolveTiming {
            total_seconds: seconds,
            backend_seconds: seconds,
            ..SolveTiming::default()
        },
        multipliers: Multipliers::default(),
    };
    NodeValues {
        b: profile.b,
        outcome,
        started,
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::topp::rows::{IntervalRow, LimitKind};

    /// |a| ≤ a_max on every interval (at the midpoint), b ≤ b_max at the nodes.
    /// `|s̈| ≤ a_max` on `n` uniform intervals, `b ≤ b_max` at every node.
    pub(in crate::topp) fn double_integrator(
        n: usize,
        a_max: f64,
        b_max: f64,
    ) -> (Grid, LoweredLimits) {
        let grid = Grid::uniform(n).unwrap();
        let rows = (0..n)
            .map(|k| IntervalRow {
                interval: k,
                s: grid.midpoint(k),
                kind: LimitKind::Acceleration,
                index: 0,
                alpha: 1.0,
                beta_lo: 0.0,
                beta_hi: 0.0,
                gamma: 0.0,
                lower: -a_max,
                upper: a_max,
            })
            .collect();
        (
            grid,
            LoweredLimits {
                rows,
                b_max: vec![b_max; n + 1],
            },
        )
    }

    #[test]
    fn bang_bang_profile_of_a_double_integrator() {
        // |s̈| ≤ 1 on [0, 1], rest to rest, no speed bound in reach: b = 2 s up to s = 1/2,
        // then b = 2 (1 − s); T = 2 √(1/a) = 2 s.
        let (grid, lowered) = double_integrator(100, 1.0, 10.0);
        let p = reachability_profile(&grid, &lowered, 0.0, 0.0).unwrap();
        assert_eq!(p.optimality, GreedyOptimality::Certified);
        for (k, &s) in grid.nodes().iter().enumerate() {
            let exact = 2.0 * s.min(1.0 - s);
            assert!((p.b[k] - exact).abs() < 1e-12, "b[{k}] = {}", p.b[k]);
            // The controllable set of b_k: every speed from which a full brake stops by s = 1.
            assert!((p.controllable[k].1 - 2.0 * (1.0 - s)).abs() < 1e-12);
            assert_eq!(p.controllable[k].0, 0.0);
        }
        let timing = crate::topp::Timing::new(&grid, &p.b).unwrap();
        assert!((timing.duration() - 2.0).abs() < 1e-12);
    }

    #[test]
    fn speed_cap_makes_a_trapezoid() {
        let (grid, lowered) = double_integrator(100, 1.0, 0.5);
        let p = reachability_profile(&grid, &lowered, 0.0, 0.0).unwrap();
        assert_eq!(p.optimality, GreedyOptimality::Certified);
        for (k, &s) in grid.nodes().iter().enumerate() {
            let exact = (2.0 * s.min(1.0 - s)).min(0.5);
            assert!((p.b[k] - exact).abs() < 1e-12, "b[{k}] = {}", p.b[k]);
        }
    }

    #[test]
    fn an_end_speed_that_cannot_be_reached_from_rest_names_the_start_range() {
        // From rest, |a| ≤ 1 reaches b = 2 at s = 1 at most.
        let (grid, lowered) = double_integrator(10, 1.0, 10.0);
        let err = reachability_profile(&grid, &lowered, 0.0, 2.0).unwrap_err();
        match err {
            ToppError::BoundarySpeed { which, reason, .. } => {
                assert_eq!(which, "start");
                assert!(reason.contains("1.414214 .. 2.449490"), "{reason}");
            }
            other => panic!("{other}"),
        }
        assert!(reachability_profile(&grid, &lowered, 0.0, 1.414).is_ok());
    }

    #[test]
    fn an_impossible_stage_is_reported_at_its_node() {
        // Interval 6 demands a ≤ −3 at b ≤ 0.25: b_6 ≥ b_7 + 0.6 > 0.25.
        let (grid, mut lowered) = double_integrator(10, 1.0, 0.25);
        lowered.rows[6].upper = -3.0;
        lowered.rows[6].lower = -4.0;
        let err = reachability_profile(&grid, &lowered, 0.0, 0.0).unwrap_err();
        match &err {
            ToppError::NotControllable { s, node, .. } => {
                assert_eq!(*node, 6);
                assert!((s - 0.6).abs() < 1e-15);
            }
            other => panic!("{other}"),
        }
        assert!(err.to_string().contains("s = 0.600000"), "{err}");
    }

    #[test]
    fn a_falling_bound_is_not_certified() {
        // A midpoint speed row (b_k + b_{k+1})/2 ≤ 0.3 on interval 5 and a node bound of 0.5:
        // greedy reaches b_5 = 0.5 and must then drop b_6 to 0.1, where b_5 = b_6 = 0.3 would
        // be faster.
        let (grid, mut lowered) = double_integrator(10, 10.0, 0.5);
        lowered.rows.push(IntervalRow {
            interval: 5,
            s: grid.midpoint(5),
            kind: LimitKind::Velocity,
            index: 0,
            alpha: 0.0,
            beta_lo: 0.5,
            beta_hi: 0.5,
            gamma: 0.0,
            lower: f64::NEG_INFINITY,
            upper: 0.3,
        });
        let p = reachability_profile(&grid, &lowered, 0.0, 0.0).unwrap();
        assert!((p.b[5] - 0.5).abs() < 1e-12 && (p.b[6] - 0.1).abs() < 1e-12);
        assert_eq!(
            p.optimality,
            GreedyOptimality::NotCertified { node: 5, s: 0.5 }
        );
    }
}
