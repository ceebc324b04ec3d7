//! Lowering the limits onto a grid: torques, accelerations and speeds at three points of every
//! interval (`s_k`, the midpoint and `s_{k+1}`) as canonical rows ([`super::IntervalRow`]), and
//! the speed bounds at the nodes; rows implied by the others at the same point are dropped
//! ([`super::presolve`]). See [`super::transcription`] for why three points per interval.

use super::grid::Grid;
use super::limits::Limits;
use super::presolve::essential_rows;
use super::rows::{IntervalRow, LimitKind, LoweredLimits};
use super::samples::{PathSamples, PointSample};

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
