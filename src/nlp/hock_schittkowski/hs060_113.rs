//! Hock–Schittkowski problems 60–113 (three to ten variables).

use super::{free, linear, variables, INF};
use crate::nlp::{Block, Nlp};
use crate::scalar::Scalar;

/// Hock–Schittkowski problem 60:
///
/// ```text
/// min  (x1 − 1)² + (x1 − x2)² + (x2 − x3)⁴
/// s.t. x1 (1 + x2²) + x3⁴ − 4 − 3 √2 = 0,  −10 ≤ x ≤ 10,  x⁰ = (2, 2, 2)
/// ```
///
/// Optimum `f* = 0.03256820025` at `x* ≈ (1.10486, 1.19667, 1.53526)` (H&S 1981,
/// problem 60).
pub fn hs060() -> Nlp {
    block!(Objective: 3 => 1, |x, y| {
        y[0] = (x[0] - 1.0).powi(2) + (x[0] - x[1]).powi(2) + (x[1] - x[2]).powi(4);
    });
    block!(Constraint: 3 => 1, |x, y| {
        y[0] = x[0] * (x[1] * x[1] + 1.0) + x[2].powi(4) - (4.0 + 3.0 * 2f64.sqrt());
    });
    let (mut b, x) = variables(&[2.0; 3], &[-10.0; 3], &[10.0; 3]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    b.add_constraint_block("constraint", Constraint, &x, &[0.0], &[0.0])
        .expect("sizes match");
    b.build().expect("hs060 is well formed")
}

/// Hock–Schittkowski problem 63:
///
/// ```text
/// min  1000 − x1² − 2 x2² − x3² − x1 x2 − x1 x3
/// s.t. 8 x1 + 14 x2 + 7 x3 − 56 = 0,  x1² + x2² + x3² − 25 = 0,  x ≥ 0,  x⁰ = (2, 2, 2)
/// ```
///
/// Optimum `f* = 961.7151721` at `x* ≈ (3.51212, 0.216988, 3.55217)` (H&S 1981,
/// problem 63).
pub fn hs063() -> Nlp {
    block!(Objective: 3 => 1, |x, y| {
        y[0] = -(x[0] * x[0]) - x[1] * x[1] * 2.0 - x[2] * x[2] - x[0] * x[1] - x[0] * x[2]
            + 1000.0;
    });
    block!(Constraint: 3 => 1, |x, y| {
        y[0] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] - 25.0;
    });
    let (mut b, x) = variables(&[2.0; 3], &[0.0; 3], &[INF; 3]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    linear(&mut b, "linear", &x, &[8.0, 14.0, 7.0], 56.0, 56.0);
    b.add_constraint_block("constraint", Constraint, &x, &[0.0], &[0.0])
        .expect("sizes match");
    b.build().expect("hs063 is well formed")
}

/// Hock–Schittkowski problem 65:
///
/// ```text
/// min  (x1 − x2)² + (x1 + x2 − 10)²/9 + (x3 − 5)²
/// s.t. 48 − x1² − x2² − x3² ≥ 0,  −4.5 ≤ x1, x2 ≤ 4.5,  −5 ≤ x3 ≤ 5,  x⁰ = (−5, 5, 0)
/// ```
///
/// Optimum `f* = 0.9535288567` at `x* ≈ (3.65046, 3.65046, 4.62042)` (H&S 1981,
/// problem 65). The start lies outside the bounds of `x1` and `x2`; solvers project it.
pub fn hs065() -> Nlp {
    block!(Objective: 3 => 1, |x, y| {
        y[0] = (x[0] - x[1]).powi(2)
            + (x[0] + x[1] - 10.0).powi(2) * (1.0 / 9.0)
            + (x[2] - 5.0).powi(2);
    });
    block!(Constraint: 3 => 1, |x, y| {
        y[0] = -(x[0] * x[0]) - x[1] * x[1] - x[2] * x[2] + 48.0;
    });
    let (mut b, x) = variables(&[-5.0, 5.0, 0.0], &[-4.5, -4.5, -5.0], &[4.5, 4.5, 5.0]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    b.add_constraint_block("constraint", Constraint, &x, &[0.0], &[INF])
        .expect("sizes match");
    b.build().expect("hs065 is well formed")
}

/// Hock–Schittkowski problem 76:
///
/// ```text
/// min  x1² + 0.5 x2² + x3² + 0.5 x4² − x1 x3 + x3 x4 − x1 − 3 x2 + x3 − x4
/// s.t. −x1 − 2 x2 − x3 − x4 + 5 ≥ 0,  −3 x1 − x2 − 2 x3 + x4 + 4 ≥ 0,
///      x2 + 4 x3 − 1.5 ≥ 0,  x ≥ 0,  x⁰ = (0.5, 0.5, 0.5, 0.5)
/// ```
///
/// Optimum `f* = −4.681818181` at `x* ≈ (0.272727, 2.09091, 0, 0.545455)` (H&S 1981,
/// problem 76; exactly `−103/22` at `x* = (3, 23, 0, 6)/11`).
pub fn hs076() -> Nlp {
    block!(Objective: 4 => 1, |x, y| {
        let (x1, x2, x3, x4) = (x[0], x[1], x[2], x[3]);
        y[0] = x1 * x1 + x2 * x2 * 0.5 + x3 * x3 + x4 * x4 * 0.5 - x1 * x3 + x3 * x4
            - x1
            - x2 * 3.0
            + x3
            - x4;
    });
    let (mut b, x) = variables(&[0.5; 4], &[0.0; 4], &[INF; 4]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    linear(&mut b, "linear_1", &x, &[1.0, 2.0, 1.0, 1.0], -INF, 5.0);
    linear(&mut b, "linear_2", &x, &[3.0, 1.0, 2.0, -1.0], -INF, 4.0);
    linear(&mut b, "linear_3", &x, &[0.0, 1.0, 4.0, 0.0], 1.5, INF);
    b.build().expect("hs076 is well formed")
}

/// Hock–Schittkowski problem 77:
///
/// ```text
/// min  (x1 − 1)² + (x1 − x2)² + (x3 − 1)² + (x4 − 1)⁴ + (x5 − 1)⁶
/// s.t. x1² x4 + sin(x4 − x5) − 2 √2 = 0,  x2 + x3⁴ x4² − 8 − √2 = 0,  x⁰ = (2, 2, 2, 2, 2)
/// ```
///
/// Optimum `f* = 0.24150513` at `x* ≈ (1.16617, 1.18211, 1.38026, 1.50604, 0.61092)`
/// (H&S 1981, problem 77; given to 8 digits).
pub fn hs077() -> Nlp {
    block!(Objective: 5 => 1, |x, y| {
        y[0] = (x[0] - 1.0).powi(2)
            + (x[0] - x[1]).powi(2)
            + (x[2] - 1.0).powi(2)
            + (x[3] - 1.0).powi(4)
            + (x[4] - 1.0).powi(6);
    });
    block!(Constraints: 5 => 2, |x, y| {
        let r2 = 2f64.sqrt();
        y[0] = x[0] * x[0] * x[3] + (x[3] - x[4]).sin() - 2.0 * r2;
        y[1] = x[1] + x[2].powi(4) * x[3] * x[3] - (8.0 + r2);
    });
    let (mut b, x) = free(&[2.0; 5]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    b.add_constraint_block("constraints", Constraints, &x, &[0.0; 2], &[0.0; 2])
        .expect("sizes match");
    b.build().expect("hs077 is well formed")
}

// The constraints of HS78 and HS80: `Σ xi² − 10 = 0`, `x2 x3 − 5 x4 x5 = 0`,
// `x1³ + x2³ + 1 = 0`.
block!(Hs078Constraints: 5 => 3, |x, y| {
    y[0] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3] + x[4] * x[4] - 10.0;
    y[1] = x[1] * x[2] - x[3] * x[4] * 5.0;
    y[2] = x[0].powi(3) + x[1].powi(3) + 1.0;
});

/// Hock–Schittkowski problem 78:
///
/// ```text
/// min  x1 x2 x3 x4 x5
/// s.t. x1² + x2² + x3² + x4² + x5² − 10 = 0,  x2 x3 − 5 x4 x5 = 0,  x1³ + x2³ + 1 = 0,
///      x⁰ = (−2, 1.5, 2, −1, −1)
/// ```
///
/// Optimum `f* = −2.91970041` at `x* ≈ (−1.71714, 1.59571, 1.82725, −0.763643,
/// −0.763643)` (H&S 1981, problem 78; given to 9 digits).
pub fn hs078() -> Nlp {
    block!(Objective: 5 => 1, |x, y| {
        y[0] = x[0] * x[1] * x[2] * x[3] * x[4];
    });
    let (mut b, x) = free(&[-2.0, 1.5, 2.0, -1.0, -1.0]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    b.add_constraint_block("constraints", Hs078Constraints, &x, &[0.0; 3], &[0.0; 3])
        .expect("sizes match");
    b.build().expect("hs078 is well formed")
}

/// Hock–Schittkowski problem 79:
///
/// ```text
/// min  (x1 − 1)² + (x1 − x2)² + (x2 − x3)² + (x3 − x4)⁴ + (x4 − x5)⁴
/// s.t. x1 + x2² + x3³ − 2 − 3 √2 = 0,  x2 − x3² + x4 + 2 − 2 √2 = 0,  x1 x5 − 2 = 0,
///      x⁰ = (2, 2, 2, 2, 2)
/// ```
///
/// Optimum `f* = 0.0787768209` at `x* ≈ (1.19113, 1.36260, 1.47282, 1.63502, 1.67908)`
/// (H&S 1981, problem 79).
pub fn hs079() -> Nlp {
    block!(Objective: 5 => 1, |x, y| {
        y[0] = (x[0] - 1.0).powi(2)
            + (x[0] - x[1]).powi(2)
            + (x[1] - x[2]).powi(2)
            + (x[2] - x[3]).powi(4)
            + (x[3] - x[4]).powi(4);
    });
    block!(Constraints: 5 => 3, |x, y| {
        let r2 = 2f64.sqrt();
        y[0] = x[0] + x[1] * x[1] + x[2].powi(3) - (2.0 + 3.0 * r2);
        y[1] = x[1] - x[2] * x[2] + x[3] + (2.0 - 2.0 * r2);
        y[2] = x[0] * x[4] - 2.0;
    });
    let (mut b, x) = free(&[2.0; 5]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    b.add_constraint_block("constraints", Constraints, &x, &[0.0; 3], &[0.0; 3])
        .expect("sizes match");
    b.build().expect("hs079 is well formed")
}

/// Hock–Schittkowski problem 80:
///
/// ```text
/// min  exp(x1 x2 x3 x4 x5)
/// s.t. x1² + x2² + x3² + x4² + x5² − 10 = 0,  x2 x3 − 5 x4 x5 = 0,  x1³ + x2³ + 1 = 0,
///      −2.3 ≤ x1, x2 ≤ 2.3,  −3.2 ≤ x3, x4, x5 ≤ 3.2,  x⁰ = (−2, 2, 2, −1, −1)
/// ```
///
/// Optimum `f* = 0.0539498478` at `x* ≈ (−1.71714, 1.59571, 1.82725, −0.763643,
/// −0.763643)` (H&S 1981, problem 80).
pub fn hs080() -> Nlp {
    block!(Objective: 5 => 1, |x, y| {
        y[0] = (x[0] * x[1] * x[2] * x[3] * x[4]).exp();
    });
    let (mut b, x) = variables(
        &[-2.0, 2.0, 2.0, -1.0, -1.0],
        &[-2.3, -2.3, -3.2, -3.2, -3.2],
        &[2.3, 2.3, 3.2, 3.2, 3.2],
    );
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    b.add_constraint_block("constraints", Hs078Constraints, &x, &[0.0; 3], &[0.0; 3])
        .expect("sizes match");
    b.build().expect("hs080 is well formed")
}

/// Hock–Schittkowski problem 100:
///
/// ```text
/// min  (x1 − 10)² + 5 (x2 − 12)² + x3⁴ + 3 (x4 − 11)² + 10 x5⁶ + 7 x6² + x7⁴
///      − 4 x6 x7 − 10 x6 − 8 x7
/// s.t. 127 − 2 x1² − 3 x2⁴ − x3 − 4 x4² − 5 x5 ≥ 0,
///      282 − 7 x1 − 3 x2 − 10 x3² − x4 + x5 ≥ 0,
///      196 − 23 x1 − x2² − 6 x6² + 8 x7 ≥ 0,
///      −4 x1² − x2² + 3 x1 x2 − 2 x3² − 5 x6 + 11 x7 ≥ 0,  x⁰ = (1, 2, 0, 4, 0, 1, 1)
/// ```
///
/// Optimum `f* = 680.6300573` at
/// `x* ≈ (2.33050, 1.95137, −0.477541, 4.36573, −0.624487, 1.03813, 1.59423)`
/// (H&S 1981, problem 100).
pub fn hs100() -> Nlp {
    block!(Objective: 7 => 1, |x, y| {
        y[0] = (x[0] - 10.0).powi(2)
            + (x[1] - 12.0).powi(2) * 5.0
            + x[2].powi(4)
            + (x[3] - 11.0).powi(2) * 3.0
            + x[4].powi(6) * 10.0
            + x[5] * x[5] * 7.0
            + x[6].powi(4)
            - x[5] * x[6] * 4.0
            - x[5] * 10.0
            - x[6] * 8.0;
    });
    block!(Constraints: 7 => 4, |x, y| {
        let (x1, x2, x3, x4, x5, x6, x7) = (x[0], x[1], x[2], x[3], x[4], x[5], x[6]);
        y[0] = -(x1 * x1 * 2.0) - x2.powi(4) * 3.0 - x3 - x4 * x4 * 4.0 - x5 * 5.0 + 127.0;
        y[1] = -(x1 * 7.0) - x2 * 3.0 - x3 * x3 * 10.0 - x4 + x5 + 282.0;
        y[2] = -(x1 * 23.0) - x2 * x2 - x6 * x6 * 6.0 + x7 * 8.0 + 196.0;
        y[3] = -(x1 * x1 * 4.0) - x2 * x2 + x1 * x2 * 3.0 - x3 * x3 * 2.0 - x6 * 5.0 + x7 * 11.0;
    });
    let (mut b, x) = free(&[1.0, 2.0, 0.0, 4.0, 0.0, 1.0, 1.0]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    b.add_constraint_block("constraints", Constraints, &x, &[0.0; 4], &[INF; 4])
        .expect("sizes match");
    b.build().expect("hs100 is well formed")
}

/// Hock–Schittkowski problem 113 (Wong 2):
///
/// ```text
/// min  x1² + x2² + x1 x2 − 14 x1 − 16 x2 + (x3 − 10)² + 4 (x4 − 5)² + (x5 − 3)²
///      + 2 (x6 − 1)² + 5 x7² + 7 (x8 − 11)² + 2 (x9 − 10)² + (x10 − 7)² + 45
/// s.t. 105 − 4 x1 − 5 x2 + 3 x7 − 9 x8 ≥ 0,
///      −10 x1 + 8 x2 + 17 x7 − 2 x8 ≥ 0,
///      8 x1 − 2 x2 − 5 x9 + 2 x10 + 12 ≥ 0,
///      −3 (x1 − 2)² − 4 (x2 − 3)² − 2 x3² + 7 x4 + 120 ≥ 0,
///      −5 x1² − 8 x2 − (x3 − 6)² + 2 x4 + 40 ≥ 0,
///      −0.5 (x1 − 8)² − 2 (x2 − 4)² − 3 x5² + x6 + 30 ≥ 0,
///      −x1² − 2 (x2 − 2)² + 2 x1 x2 − 14 x5 + 6 x6 ≥ 0,
///      3 x1 − 6 x2 − 12 (x9 − 8)² + 7 x10 ≥ 0,
///      x⁰ = (2, 3, 5, 5, 1, 2, 7, 3, 6, 10)
/// ```
///
/// Optimum `f* = 24.3062091` at `x* ≈ (2.17200, 2.36368, 8.77393, 5.09598, 0.990655,
/// 1.43057, 1.32164, 9.82873, 8.28009, 8.37593)` (H&S 1981, problem 113; given to
/// 9 digits).
pub fn hs113() -> Nlp {
    block!(Objective: 10 => 1, |x, y| {
        y[0] = x[0] * x[0] + x[1] * x[1] + x[0] * x[1] - x[0] * 14.0 - x[1] * 16.0
            + (x[2] - 10.0).powi(2)
            + (x[3] - 5.0).powi(2) * 4.0
            + (x[4] - 3.0).powi(2)
            + (x[5] - 1.0).powi(2) * 2.0
            + x[6] * x[6] * 5.0
            + (x[7] - 11.0).powi(2) * 7.0
            + (x[8] - 10.0).powi(2) * 2.0
            + (x[9] - 7.0).powi(2)
            + 45.0;
    });
    // Inputs (x1, x2, x3, x4, x5, x6, x9, x10).
    block!(Constraints: 8 => 5, |x, y| {
        let (x1, x2, x3, x4, x5, x6, x9, x10) = (x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7]);
        y[0] = -((x1 - 2.0).powi(2) * 3.0) - (x2 - 3.0).powi(2) * 4.0 - x3 * x3 * 2.0
            + x4 * 7.0
            + 120.0;
        y[1] = -(x1 * x1 * 5.0) - x2 * 8.0 - (x3 - 6.0).powi(2) + x4 * 2.0 + 40.0;
        y[2] = -((x1 - 8.0).powi(2) * 0.5) - (x2 - 4.0).powi(2) * 2.0 - x5 * x5 * 3.0 + x6 + 30.0;
        y[3] = -(x1 * x1) - (x2 - 2.0).powi(2) * 2.0 + x1 * x2 * 2.0 - x5 * 14.0 + x6 * 6.0;
        y[4] = x1 * 3.0 - x2 * 6.0 - (x9 - 8.0).powi(2) * 12.0 + x10 * 7.0;
    });
    let (mut b, x) = free(&[2.0, 3.0, 5.0, 5.0, 1.0, 2.0, 7.0, 3.0, 6.0, 10.0]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    let coefs: [(&str, [f64; 10], f64); 3] = [
        (
            "linear_1",
            [-4.0, -5.0, 0.0, 0.0, 0.0, 0.0, 3.0, -9.0, 0.0, 0.0],
            -105.0,
        ),
        (
            "linear_2",
            [-10.0, 8.0, 0.0, 0.0, 0.0, 0.0, 17.0, -2.0, 0.0, 0.0],
            0.0,
        ),
        (
            "linear_3",
            [8.0, -2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -5.0, 2.0],
            -12.0,
        ),
    ];
    for (label, row, lower) in coefs {
        linear(&mut b, label, &x, &row, lower, INF);
    }
    let inputs = [x[0], x[1], x[2], x[3], x[4], x[5], x[8], x[9]];
    b.add_constraint_block("constraints", Constraints, &inputs, &[0.0; 5], &[INF; 5])
        .expect("sizes match");
    b.build().expect("hs113 is well formed")
}
