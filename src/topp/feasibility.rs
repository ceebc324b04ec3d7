//! Checks before solving: is each grid point admissible at all, and are the boundary speeds?
//!
//! At one point the limits are half-planes `lower − γ ≤ α a + β b ≤ upper − γ` in
//! `(a, b) = (s̈, ṡ²)` with `0 ≤ b ≤ b_max`. The set of admissible `a` for a given `b` is an
//! interval `[max_i L_i(b), min_j U_j(b)]` whose ends are linear in `b`; its width is concave
//! and piecewise linear in `b`, so it is largest at a breakpoint (a crossing of two `L` or two `U`
//! lines) or at an end of the `b` range. Checking those candidates decides feasibility exactly.

use super::error::ToppError;
use super::grid::Grid;
use super::rows::{IntervalRow, LimitKind, LoweredLimits};

/// A half-plane `lo ≤ α a + β b ≤ hi` at one point.
#[derive(Debug, Clone, Copy)]
struct HalfPlanes {
    alpha: f64,
    beta: f64,
    lo: f64,
    hi: f64,
}

/// Width `min U(b) − max L(b)` of the admissible `a` interval at `b` (−∞ if a row without `a`
/// excludes this `b`).
fn width(rows: &[HalfPlanes], b: f64) -> f64 {
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for r in rows {
        let (l, u) = (r.lo - r.beta * b, r.hi - r.beta * b);
        if r.alpha == 0.0 {
            if l > 1e-12 * (1.0 + l.abs()) || u < -1e-12 * (1.0 + u.abs()) {
                return f64::NEG_INFINITY;
            }
        } else if r.alpha > 0.0 {
            lo = lo.max(l / r.alpha);
            hi = hi.min(u / r.alpha);
        } else {
            lo = lo.max(u / r.alpha);
            hi = hi.min(l / r.alpha);
        }
    }
    hi - lo
}

/// Is there `(a, b)` with `b ∈ [b_lo, b_hi]` satisfying every row?
fn admissible(rows: &[HalfPlanes], b_lo: f64, b_hi: f64) -> bool {
    let tol = -1e-9;
    let b_hi_finite = if b_hi.is_finite() {
        b_hi
    } else {
        b_lo.max(1.0) * 1e6
    };
    let mut candidates = vec![b_lo, b_hi_finite];
    // Lines a = (bound − β b) / α for every finite bound.
    let lines: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| r.alpha != 0.0)
        .flat_map(|r| {
            [r.lo, r.hi]
                .into_iter()
                .filter(|v| v.is_finite())
                .map(move |v| (v / r.alpha, -r.beta / r.alpha))
        })
        .collect();
    for (i, &(c1, s1)) in lines.iter().enumerate() {
        for &(c2, s2) in &lines[i + 1..] {
            if s1 != s2 {
                let b = (c2 - c1) / (s1 - s2);
                if b > b_lo && b < b_hi_finite {
                    candidates.push(b);
                }
            }
        }
    }
    candidates.into_iter().any(|b| width(rows, b) >= tol)
}

fn half_planes(rows: &[&IntervalRow]) -> Vec<HalfPlanes> {
    rows.iter()
        .map(|r| HalfPlanes {
            alpha: r.alpha,
            beta: r.beta_lo + r.beta_hi,
            lo: r.lower - r.gamma,
            hi: r.upper - r.gamma,
        })
        .collect()
}

/// [`check_admissible`], with the name of the joint (from `model`) in a gravity error, which
/// `check_admissible` can only give by index.
pub(crate) fn check_admissible_named(
    model: &crate::robot::RobotModel,
    grid: &Grid,
    lowered: &LoweredLimits,
    sdot_start: f64,
    sdot_end: f64,
) -> Result<(), ToppError> {
    check_admissible(grid, lowered, sdot_start, sdot_end).map_err(|e| match e {
        ToppError::GravityExceedsTorque {
            s,
            joint,
            lower,
            upper,
            gravity_torque,
            ..
        } => ToppError::GravityExceedsTorque {
            s,
            joint,
            joint_name: model.joints()[joint].name().to_string(),
            gravity_torque,
            lower,
            upper,
        },
        other => other,
    })
}

/// Checks every evaluation point, and the boundary speeds at `s = 0` and `s = 1`.
pub fn check_admissible(
    grid: &Grid,
    lowered: &LoweredLimits,
    sdot_start: f64,
    sdot_end: f64,
) -> Result<(), ToppError> {
    let n = grid.intervals();
    for (which, sdot, node) in [("start", sdot_start, 0), ("end", sdot_end, n)] {
        if !(sdot.is_finite() && sdot >= 0.0) {
            return Err(ToppError::BoundarySpeed {
                which,
                sdot,
                reason: "must be a finite number >= 0 (the path is followed forward)".to_string(),
            });
        }
        let cap = lowered.b_max[node];
        if sdot * sdot > cap * (1.0 + 1e-12) {
            return Err(ToppError::BoundarySpeed {
                which,
                sdot,
                reason: format!(
                    "exceeds the velocity limits at s = {}: the largest admissible path speed there is {:.6} 1/s",
                    grid.nodes()[node],
                    cap.sqrt()
                ),
            });
        }
    }
    // Group the rows by (interval, point).
    let mut start = 0;
    let rows = &lowered.rows;
    while start < rows.len() {
        let (k, s) = (rows[start].interval, rows[start].s);
        let mut end = start;
        while end < rows.len() && rows[end].interval == k && rows[end].s == s {
            end += 1;
        }
        let group: Vec<&IntervalRow> = rows[start..end].iter().collect();
        let planes = half_planes(&group);
        let node = if s == grid.nodes()[k] {
            Some(k)
        } else if s == grid.nodes()[k + 1] {
            Some(k + 1)
        } else {
            None
        };
        let (b_lo, b_hi) = match node {
            Some(0) => (sdot_start * sdot_start, sdot_start * sdot_start),
            Some(j) if j == n => (sdot_end * sdot_end, sdot_end * sdot_end),
            Some(j) => (0.0, lowered.b_max[j]),
            None => (0.0, 0.5 * (lowered.b_max[k] + lowered.b_max[k + 1])),
        };
        if !admissible(&planes, b_lo, b_hi) {
            if let Some(r) = group
                .iter()
                .find(|r| r.kind == LimitKind::Torque && (r.gamma > r.upper || r.gamma < r.lower))
            {
                return Err(ToppError::GravityExceedsTorque {
                    s,
                    joint: r.index,
                    joint_name: String::new(),
                    gravity_torque: r.gamma,
                    lower: r.lower,
                    upper: r.upper,
                });
            }
            if node == Some(0) || node == Some(n) {
                let (which, sdot) = if node == Some(0) {
                    ("start", sdot_start)
                } else {
                    ("end", sdot_end)
                };
                return Err(ToppError::BoundarySpeed {
                    which,
                    sdot,
                    reason: format!(
                        "no acceleration satisfies the torque/acceleration limits at s = {s} with this speed"
                    ),
                });
            }
            return Err(ToppError::PointInadmissible { s });
        }
        start = end;
    }
    Ok(())
}

/// A start point `b_k = b_0 (1 − s) + b_N s + β sin²(π s)` with the largest `β` (halved) that
/// keeps every row satisfied where the boundary interpolation alone satisfies it.
pub fn start_profile(
    grid: &Grid,
    lowered: &LoweredLimits,
    sdot_start: f64,
    sdot_end: f64,
) -> Vec<f64> {
    let (b0, bn) = (sdot_start * sdot_start, sdot_end * sdot_end);
    let s = grid.nodes();
    let base: Vec<f64> = s.iter().map(|&s| b0 * (1.0 - s) + bn * s).collect();
    let bump: Vec<f64> = s
        .iter()
        .map(|&s| (std::f64::consts::PI * s).sin().powi(2))
        .collect();
    let a_of = |b: &[f64], k: usize| (b[k + 1] - b[k]) / (2.0 * grid.step(k));
    let mut beta = f64::INFINITY;
    for (k, (&cap, (&b, &phi))) in lowered.b_max.iter().zip(base.iter().zip(&bump)).enumerate() {
        if phi > 0.0 && cap.is_finite() && k > 0 && k < s.len() - 1 {
            beta = beta.min(((cap - b) / phi).max(0.0));
        }
    }
    for r in &lowered.rows {
        let k = r.interval;
        let value = |b: &[f64]| r.alpha * a_of(b, k) + r.beta_lo * b[k] + r.beta_hi * b[k + 1];
        let r0 = value(&base) + r.gamma;
        let r1 = value(&bump);
        if r0 < r.lower || r0 > r.upper || r1 == 0.0 {
            continue;
        }
        let room = if r1 > 0.0 {
            (r.upper - r0) / r1
        } else {
            (r.lower - r0) / r1
        };
        beta = beta.min(room.max(0.0));
    }
    let beta = if beta.is_finite() { 0.5 * beta } else { 1.0 };
    base.iter()
        .zip(&bump)
        .map(|(b, phi)| b + beta * phi)
        .collect()
}
