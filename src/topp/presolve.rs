//! Exact removal of redundant rows before solving.
//!
//! At one evaluation point of interval `k`, every canonical row involves only `a_k` and the
//! interpolated `b_p = (1 − w) b_k + w b_{k+1}`: the point's rows are half-planes in the
//! `(a, b_p)` plane, together with `0 ≤ b_p ≤ b_max`. A row whose half-planes contain the
//! polygon cut out by the others is implied by them, in the NLP as well, and is dropped.
//! Typically two to four joints shape each polygon, so most torque rows of a 7-dof arm go,
//! which shrinks Ipopt's KKT system (its cost per iteration is linear in the number of rows).
//!
//! The polygon is built by clipping a large box with each half-plane (Sutherland–Hodgman on a
//! convex polygon); a row is kept when one of its half-planes owns an edge of the final polygon,
//! or when any polygon vertex lies within a relative tolerance of its boundary (kept rather than
//! risk dropping an active row).

use super::rows::IntervalRow;

/// Half-plane `n_a a + n_b b ≤ rhs`, owned by row `owner`.
#[derive(Clone, Copy)]
struct HalfPlane {
    na: f64,
    nb: f64,
    rhs: f64,
    owner: usize,
}

impl HalfPlane {
    fn excess(&self, p: (f64, f64)) -> f64 {
        self.na * p.0 + self.nb * p.1 - self.rhs
    }
    fn scale(&self) -> f64 {
        self.na
            .abs()
            .max(self.nb.abs())
            .max(self.rhs.abs())
            .max(1e-300)
    }
}

/// Clips the convex polygon `poly` (vertices in order) by `h`.
fn clip(poly: &[(f64, f64)], h: &HalfPlane) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(poly.len() + 1);
    for i in 0..poly.len() {
        let (p, q) = (poly[i], poly[(i + 1) % poly.len()]);
        let (ep, eq) = (h.excess(p), h.excess(q));
        if ep <= 0.0 {
            out.push(p);
        }
        if (ep < 0.0 && eq > 0.0) || (ep > 0.0 && eq < 0.0) {
            let t = ep / (ep - eq);
            out.push((p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1)));
        }
    }
    out
}

/// Indices (into `rows`) of the rows of one point that are not implied by the others, given
/// `b_p ∈ [b_lo, b_hi]`. `rows` all belong to the same interval and point.
pub(crate) fn essential_rows(rows: &[&IntervalRow], b_lo: f64, b_hi: f64) -> Vec<usize> {
    let mut planes = Vec::with_capacity(2 * rows.len());
    for (i, r) in rows.iter().enumerate() {
        let beta = r.beta_lo + r.beta_hi;
        if r.upper.is_finite() {
            planes.push(HalfPlane {
                na: r.alpha,
                nb: beta,
                rhs: r.upper - r.gamma,
                owner: i,
            });
        }
        if r.lower.is_finite() {
            planes.push(HalfPlane {
                na: -r.alpha,
                nb: -beta,
                rhs: r.gamma - r.lower,
                owner: i,
            });
        }
    }
    // A box that contains the polygon: |a| is bounded by every two-sided row with α ≠ 0; the
    // tightest such bound keeps coordinates small, so vertices are computed accurately. If a
    // side of the box survives the clipping, no row bounds that side and nothing is lost.
    let b_top = if b_hi.is_finite() { b_hi } else { 1e9 };
    let a_box = rows
        .iter()
        .filter(|r| r.alpha != 0.0 && r.lower.is_finite() && r.upper.is_finite())
        .map(|r| {
            let beta = (r.beta_lo + r.beta_hi).abs();
            ((r.lower - r.gamma).abs().max((r.upper - r.gamma).abs())
                + beta * b_top.max(b_lo.abs()))
                / r.alpha.abs()
        })
        .fold(f64::INFINITY, f64::min)
        .min(1e9)
        * 2.0
        + 1.0;
    let mut poly = vec![
        (-a_box, b_lo),
        (a_box, b_lo),
        (a_box, b_top),
        (-a_box, b_top),
    ];
    for h in &planes {
        poly = clip(&poly, h);
        if poly.is_empty() {
            // Infeasible point: keep everything and let the admissibility check report it.
            return (0..rows.len()).collect();
        }
    }
    let mut keep = vec![false; rows.len()];
    for h in &planes {
        // Relative to the size of the terms at the polygon's scale.
        let tol =
            1e-9 * (h.na.abs() * a_box + h.nb.abs() * b_top.max(1.0) + h.rhs.abs()).max(h.scale());
        if poly.iter().any(|&p| h.excess(p) > -tol) {
            keep[h.owner] = true;
        }
    }
    keep.iter()
        .enumerate()
        .filter(|(_, &k)| k)
        .map(|(i, _)| i)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::topp::rows::{IntervalRow, LimitKind};

    /// A small deterministic generator (no test dependency on a crate).
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
        fn range(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * self.next()
        }
    }

    fn row(alpha: f64, beta: f64, gamma: f64, lower: f64, upper: f64) -> IntervalRow {
        IntervalRow {
            interval: 0,
            s: 0.5,
            kind: LimitKind::Torque,
            index: 0,
            alpha,
            beta_lo: 0.5 * beta,
            beta_hi: 0.5 * beta,
            gamma,
            lower,
            upper,
        }
    }

    fn holds(r: &IntervalRow, a: f64, b: f64) -> bool {
        let v = r.alpha * a + (r.beta_lo + r.beta_hi) * b + r.gamma;
        v >= r.lower - 1e-9 && v <= r.upper + 1e-9
    }

    #[test]
    fn dropped_rows_are_implied_by_the_kept_ones() {
        let mut rng = Lcg(7);
        for case in 0..200 {
            // Torque-like rows: each admits a = 0, b = 0 (gravity inside the limits).
            let rows: Vec<IntervalRow> = (0..7)
                .map(|_| {
                    let limit = rng.range(5.0, 90.0);
                    row(
                        rng.range(-20.0, 20.0),
                        rng.range(-30.0, 30.0),
                        rng.range(-0.8, 0.8) * limit,
                        -limit,
                        limit,
                    )
                })
                .collect();
            let refs: Vec<&IntervalRow> = rows.iter().collect();
            let b_hi = rng.range(0.1, 3.0);
            let kept = essential_rows(&refs, 0.0, b_hi);
            assert!(!kept.is_empty(), "case {case}");
            // Every point that satisfies the kept rows satisfies all rows.
            for _ in 0..4000 {
                let (a, b) = (rng.range(-60.0, 60.0), rng.range(0.0, b_hi));
                if kept.iter().all(|&i| holds(&rows[i], a, b)) {
                    assert!(
                        rows.iter().all(|r| holds(r, a, b)),
                        "case {case}: ({a}, {b}) breaks a dropped row"
                    );
                }
            }
        }
    }

    #[test]
    fn a_binding_row_is_kept_and_a_loose_one_dropped() {
        // |a| <= 1 binds; |a| <= 5 is implied by it.
        let rows = [row(1.0, 0.0, 0.0, -1.0, 1.0), row(1.0, 0.0, 0.0, -5.0, 5.0)];
        let refs: Vec<&IntervalRow> = rows.iter().collect();
        assert_eq!(essential_rows(&refs, 0.0, 1.0), vec![0]);
    }
}
