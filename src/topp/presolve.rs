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

use super::transcription::IntervalRow;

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
    // A box much larger than any admissible acceleration; if a row still touches it the row is
    // kept (the box is not part of the problem).
    let a_box = 1e9;
    let b_top = if b_hi.is_finite() { b_hi } else { 1e9 };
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
        let tol = 1e-9 * h.scale();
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
