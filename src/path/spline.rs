//! C² cubic splines through joint waypoints.
//!
//! On knot interval `[t_k, t_{k+1}]` of width `h_k`, with waypoints `y_k` and second derivatives
//! `M_k` (per joint),
//! `q(s) = M_k (t_{k+1} - s)³ / (6 h_k) + M_{k+1} (s - t_k)³ / (6 h_k)
//!        + (y_k / h_k - M_k h_k / 6) (t_{k+1} - s) + (y_{k+1} / h_k - M_{k+1} h_k / 6) (s - t_k)`,
//! which is C² for `M` solving the tridiagonal system
//! `h_{k-1} M_{k-1} + 2 (h_{k-1} + h_k) M_k + h_k M_{k+1} = 6 (Δy_k / h_k - Δy_{k-1} / h_{k-1})`
//! closed by the [`EndCondition`].

use super::{check_eval, GeometricPath, PathError, PathPoint};
use crate::scalar::Scalar;
use nalgebra::{DMatrix, DVector};

/// How the knots `t_k` of a spline through waypoints are chosen (all scaled to `[0, 1]`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Parametrisation {
    /// `t_k = k / K`: equal parameter per segment.
    Uniform,
    /// `t_k` proportional to the cumulative Euclidean distance `Σ |y_j - y_{j-1}|` between joint
    /// waypoints (chord length): joint speed is more even along the path; the default.
    ChordLength,
}

/// The two extra conditions that close the spline system.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EndCondition {
    /// `q''(0) = q''(1) = 0`.
    Natural,
    /// The third derivative is continuous at the second and the second-to-last knots (the first
    /// two and the last two pieces are one cubic each); exact for cubic data, fourth-order
    /// accurate at the ends. Needs 4 waypoints; with 3 it is the parabola through them, with 2
    /// the line.
    NotAKnot,
}

/// A C² cubic spline `q(s)`, `s ∈ [0, 1]`, through joint waypoints.
#[derive(Clone, Debug, PartialEq)]
pub struct JointSpline {
    knots: Vec<f64>,
    /// Waypoints, one column per knot (n × (K + 1)).
    values: DMatrix<f64>,
    /// Second derivatives at the knots (n × (K + 1)).
    second: DMatrix<f64>,
}

impl JointSpline {
    /// The spline through `waypoints` (each of size `n`, at least 2) with knots from
    /// `parametrisation`.
    ///
    /// # Errors
    /// [`PathError::TooFewWaypoints`], [`PathError::Dimension`], [`PathError::NonFinite`],
    /// [`PathError::ZeroLength`] (all waypoints equal), [`PathError::DuplicateWaypoint`]
    /// (two consecutive waypoints closer than 1e-12).
    pub fn through(
        waypoints: &[DVector<f64>],
        parametrisation: Parametrisation,
        end: EndCondition,
    ) -> Result<Self, PathError> {
        check_waypoints(waypoints)?;
        let k = waypoints.len() - 1;
        let chords: Vec<f64> = (1..=k)
            .map(|i| (&waypoints[i] - &waypoints[i - 1]).norm())
            .collect();
        let total: f64 = chords.iter().sum();
        if total <= 1e-12 {
            return Err(PathError::ZeroLength);
        }
        if let Some(i) = chords.iter().position(|&c| c <= 1e-12) {
            return Err(PathError::DuplicateWaypoint {
                index: i + 1,
                distance: chords[i],
            });
        }
        let mut knots = vec![0.0; k + 1];
        match parametrisation {
            Parametrisation::Uniform => {
                for (i, t) in knots.iter_mut().enumerate() {
                    *t = i as f64 / k as f64;
                }
            }
            Parametrisation::ChordLength => {
                let mut acc = 0.0;
                for i in 1..=k {
                    acc += chords[i - 1];
                    knots[i] = acc / total;
                }
            }
        }
        knots[k] = 1.0;
        Self::build(knots, waypoints, end)
    }

    /// The spline through `waypoints` at the given `knots` (strictly increasing, first 0, last
    /// 1, one per waypoint).
    ///
    /// # Errors
    /// As [`JointSpline::through`], and [`PathError::BadKnots`].
    pub fn with_knots(
        knots: &[f64],
        waypoints: &[DVector<f64>],
        end: EndCondition,
    ) -> Result<Self, PathError> {
        check_waypoints(waypoints)?;
        if knots.len() != waypoints.len() {
            return Err(PathError::Dimension {
                argument: "knots",
                expected: waypoints.len(),
                got: knots.len(),
            });
        }
        let last = knots.len() - 1;
        for (i, &t) in knots.iter().enumerate() {
            let bad = !t.is_finite()
                || (i == 0 && t != 0.0)
                || (i == last && t != 1.0)
                || (i > 0 && t <= knots[i - 1]);
            if bad {
                return Err(PathError::BadKnots { index: i, value: t });
            }
        }
        Self::build(knots.to_vec(), waypoints, end)
    }

    fn build(
        knots: Vec<f64>,
        waypoints: &[DVector<f64>],
        end: EndCondition,
    ) -> Result<Self, PathError> {
        let n = waypoints[0].len();
        let k = knots.len() - 1;
        let mut values = DMatrix::zeros(n, k + 1);
        for (i, w) in waypoints.iter().enumerate() {
            values.set_column(i, w);
        }
        let second = second_derivatives(&knots, &values, end);
        Ok(Self {
            knots,
            values,
            second,
        })
    }

    /// The knots `t_0 = 0 < ... < t_K = 1`.
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// The waypoints, one column per knot (n × (K + 1)).
    pub fn waypoints(&self) -> &DMatrix<f64> {
        &self.values
    }
}

fn check_waypoints(waypoints: &[DVector<f64>]) -> Result<(), PathError> {
    if waypoints.len() < 2 {
        return Err(PathError::TooFewWaypoints {
            got: waypoints.len(),
            needed: 2,
        });
    }
    let n = waypoints[0].len();
    for (i, w) in waypoints.iter().enumerate() {
        if w.len() != n {
            return Err(PathError::Dimension {
                argument: "waypoint",
                expected: n,
                got: w.len(),
            });
        }
        if let Some(&value) = w.iter().find(|x| !x.is_finite()) {
            return Err(PathError::NonFinite {
                what: "waypoint",
                index: i,
                value,
            });
        }
    }
    Ok(())
}

/// Solves for the knot second derivatives `M` (n × (K + 1)).
fn second_derivatives(t: &[f64], y: &DMatrix<f64>, end: EndCondition) -> DMatrix<f64> {
    let n = y.nrows();
    let k = t.len() - 1;
    let mut m = DMatrix::zeros(n, k + 1);
    if k == 1 {
        return m; // a line
    }
    let h: Vec<f64> = (0..k).map(|i| t[i + 1] - t[i]).collect();
    if k == 2 && end == EndCondition::NotAKnot {
        // The parabola through three points: constant second derivative.
        for r in 0..n {
            let d0 = (y[(r, 1)] - y[(r, 0)]) / h[0];
            let d1 = (y[(r, 2)] - y[(r, 1)]) / h[1];
            let c = 2.0 * (d1 - d0) / (h[0] + h[1]);
            for j in 0..3 {
                m[(r, j)] = c;
            }
        }
        return m;
    }
    // Unknowns M_1..M_{K-1}: tridiagonal rows (sub, diag, sup).
    let size = k - 1;
    let mut sub = vec![0.0; size];
    let mut diag = vec![0.0; size];
    let mut sup = vec![0.0; size];
    for row in 0..size {
        let i = row + 1;
        sub[row] = h[i - 1];
        diag[row] = 2.0 * (h[i - 1] + h[i]);
        sup[row] = h[i];
    }
    if end == EndCondition::NotAKnot {
        // M_0 = ((h0 + h1) M_1 - h0 M_2) / h1 substituted into the first row.
        let (h0, h1) = (h[0], h[1]);
        diag[0] = (h0 + h1) * (h0 + 2.0 * h1) / h1;
        sup[0] = (h1 * h1 - h0 * h0) / h1;
        // M_K = ((h_{K-2} + h_{K-1}) M_{K-1} - h_{K-1} M_{K-2}) / h_{K-2} into the last row.
        let (ha, hb) = (h[k - 2], h[k - 1]);
        diag[size - 1] = (ha + hb) * (2.0 * ha + hb) / ha;
        sub[size - 1] = (ha * ha - hb * hb) / ha;
    }
    // Thomas algorithm, all joints at once (the matrix is diagonally dominant).
    let mut c_prime = vec![0.0; size];
    let mut denom = vec![0.0; size];
    for row in 0..size {
        let d = diag[row]
            - if row > 0 {
                sub[row] * c_prime[row - 1]
            } else {
                0.0
            };
        denom[row] = d;
        c_prime[row] = sup[row] / d;
    }
    for r in 0..n {
        let rhs = |i: usize| {
            6.0 * ((y[(r, i + 1)] - y[(r, i)]) / h[i] - (y[(r, i)] - y[(r, i - 1)]) / h[i - 1])
        };
        let mut d_prime = vec![0.0; size];
        for row in 0..size {
            let prev = if row > 0 {
                sub[row] * d_prime[row - 1]
            } else {
                0.0
            };
            d_prime[row] = (rhs(row + 1) - prev) / denom[row];
        }
        for row in (0..size).rev() {
            let next = if row + 1 < size {
                c_prime[row] * m[(r, row + 2)]
            } else {
                0.0
            };
            m[(r, row + 1)] = d_prime[row] - next;
        }
        if end == EndCondition::NotAKnot {
            let (h0, h1) = (h[0], h[1]);
            m[(r, 0)] = ((h0 + h1) * m[(r, 1)] - h0 * m[(r, 2)]) / h1;
            let (ha, hb) = (h[k - 2], h[k - 1]);
            m[(r, k)] = ((ha + hb) * m[(r, k - 1)] - hb * m[(r, k - 2)]) / ha;
        }
    }
    m
}

impl<S: Scalar> GeometricPath<S> for JointSpline {
    fn dof(&self) -> usize {
        self.values.nrows()
    }

    fn evaluate_into(&self, s: S, out: &mut PathPoint<S>) -> Result<(), PathError> {
        check_eval(s, self.values.nrows(), out)?;
        let v = s.value();
        let k = self.knots.len() - 1;
        // Interval index: last knot <= v, capped at K - 1.
        let i = match self.knots.binary_search_by(|t| t.total_cmp(&v)) {
            Ok(i) => i.min(k - 1),
            Err(i) => i.saturating_sub(1).min(k - 1),
        };
        let (t0, t1) = (self.knots[i], self.knots[i + 1]);
        let h = t1 - t0;
        let a = S::cst(t1) - s; // distance to the right knot
        let b = s - S::cst(t0); // distance from the left knot
        let hs = S::cst(h);
        let six_h = S::cst(6.0 * h);
        for r in 0..self.values.nrows() {
            let (y0, y1) = (self.values[(r, i)], self.values[(r, i + 1)]);
            let (m0, m1) = (S::cst(self.second[(r, i)]), S::cst(self.second[(r, i + 1)]));
            let c0 = S::cst(y0 / h) - m0 * hs / S::cst(6.0);
            let c1 = S::cst(y1 / h) - m1 * hs / S::cst(6.0);
            out.q[r] = m0 * a * a * a / six_h + m1 * b * b * b / six_h + c0 * a + c1 * b;
            out.dq[r] = -(m0 * a * a) / S::cst(2.0 * h) + m1 * b * b / S::cst(2.0 * h) + c1 - c0;
            out.ddq[r] = (m0 * a + m1 * b) / hs;
        }
        Ok(())
    }

    /// The sum over the pieces that meet `[s_a, s_b]` of the overlap's length times the
    /// largest `|q_i'|` on it: `q''` is linear on a piece, so `q'` is a parabola whose extremes
    /// on the overlap lie at its ends or where `q''` vanishes.
    fn joint_travel(&self, s_a: f64, s_b: f64) -> Option<Vec<f64>> {
        let n = self.values.nrows();
        let mut travel = vec![0.0; n];
        let mut point = PathPoint::<f64>::zeros(n);
        for i in 0..self.knots.len() - 1 {
            let (t0, t1) = (self.knots[i], self.knots[i + 1]);
            let (lo, hi) = (s_a.max(t0), s_b.min(t1));
            if hi <= lo {
                continue;
            }
            for (r, travel) in travel.iter_mut().enumerate() {
                let (m0, m1) = (self.second[(r, i)], self.second[(r, i + 1)]);
                let mut at = vec![lo, hi];
                // q'' = (m0 (t1 − s) + m1 (s − t0)) / h vanishes at s = (m0 t1 − m1 t0)/(m0 − m1).
                if m0 != m1 {
                    let s = (m0 * t1 - m1 * t0) / (m0 - m1);
                    if s > lo && s < hi {
                        at.push(s);
                    }
                }
                let mut largest = 0.0_f64;
                for s in at {
                    self.evaluate_into(s, &mut point).ok()?;
                    largest = largest.max(point.dq[r].abs());
                }
                *travel += (hi - lo) * largest;
            }
        }
        Some(travel)
    }
}
