//! The hardest braking along a discretised path: from a speed at the start of the grid, the
//! smallest admissible speed at every next node until the robot is at rest (the stop of a
//! re-plan, [`crate::replan`]). The same discretisation and half-planes as the reachability
//! analysis ([`super::reachability`]).

use super::grid::Grid;
use super::reachability::{StagePlanes, NY_EPS, TOL};
use super::rows::LoweredLimits;

/// Where the hardest braking of [`braking_profile`] cannot go on.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct BrakingInfeasible {
    /// The node at which no admissible next speed exists.
    pub node: usize,
    /// Its path parameter.
    pub s: f64,
    /// `b` there (1/s²).
    pub b: f64,
}

/// The hardest braking along the grid from `b_start = ṡ₀²` at `s_0`: at every node the smallest
/// admissible `b_{k+1}` of interval `k`'s rows and node bounds (the same discretisation as
/// [`super::reachability_profile`]: `a_k` constant per interval, every limit at both ends and the
/// midpoint), until `b_{k+1} = 0` is admissible: the robot is at rest at node `k + 1`.
///
/// With `x = b_k` fixed every half-plane of `P_k` bounds `y = b_{k+1}`, so the smallest
/// admissible `y` is a maximum over the rows (`L_k(x)`, convex and piecewise linear). Where every
/// `L_k` is nondecreasing (true for torque and acceleration rows on fine grids, as for the
/// forward pass of [`super::reachability_profile`]), the greedy profile lies below every other
/// admissible one node by node, so it stops at the first node any braking can.
///
/// Returns `b` at nodes `0 ..= stop` (the last one 0), or where no admissible next speed
/// exists ([`BrakingInfeasible`]: `b_start` above what the limits can brake from, or the end of
/// the grid reached still moving).
pub fn braking_profile(
    grid: &Grid,
    lowered: &LoweredLimits,
    b_start: f64,
) -> Result<Vec<f64>, BrakingInfeasible> {
    let n = grid.intervals();
    let stages = StagePlanes::new(grid, lowered);
    let mut b = vec![b_start.max(0.0)];
    let infeasible = |k: usize, x: f64| BrakingInfeasible {
        node: k,
        s: grid.nodes()[k],
        b: x,
    };
    for k in 0..n {
        let x = b[k];
        if x == 0.0 {
            return Ok(b);
        }
        let cap = lowered.b_max[k + 1];
        let (mut y_lo, mut y_hi) = (0.0_f64, if cap.is_finite() { cap } else { f64::INFINITY });
        for h in stages.stage(k) {
            let bound = (h.r - h.nx * x) / h.ny;
            if h.ny > NY_EPS {
                y_hi = y_hi.min(bound);
            } else if h.ny < -NY_EPS {
                y_lo = y_lo.max(bound);
            } else if h.excess((x, 0.0)) > h.tol((x, 0.0)) {
                return Err(infeasible(k, x));
            }
        }
        if y_lo > y_hi + TOL * (1.0 + y_hi.abs()) {
            return Err(infeasible(k, x));
        }
        b.push(y_lo.min(y_hi).max(0.0));
    }
    if b[n] > 0.0 {
        return Err(infeasible(n, b[n]));
    }
    Ok(b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::topp::reachability::tests::double_integrator;

    #[test]
    fn the_hardest_braking_of_a_double_integrator_stops_at_b0_over_2a() {
        // |s̈| ≤ 1 from b_0 = 0.5: b = 0.5 − 2 s, at rest at s = 0.25 (a node of the grid).
        let (grid, lowered) = double_integrator(100, 1.0, 10.0);
        let b = braking_profile(&grid, &lowered, 0.5).unwrap();
        assert_eq!(b.len(), 26);
        for (k, &bk) in b.iter().enumerate() {
            let exact = (0.5 - 2.0 * grid.nodes()[k]).max(0.0);
            assert!((bk - exact).abs() < 1e-12, "b[{k}] = {bk}");
        }
        // Too fast to stop before the end of the path.
        let at = braking_profile(&grid, &lowered, 3.0).unwrap_err();
        assert_eq!(at.node, 100);
        // Above the node bound: no admissible speed after the first node.
        let (grid, lowered) = double_integrator(10, 1.0, 0.1);
        assert_eq!(braking_profile(&grid, &lowered, 1.0).unwrap_err().node, 0);
    }
}
