//! Hock–Schittkowski problems 35–53 (three to five variables).

use super::{free, linear, variables, INF};
use crate::nlp::{Block, Nlp, NlpBuilder};
use crate::scalar::Scalar;

/// Hock–Schittkowski problem 35 (Beale):
///
/// ```text
/// min  9 − 8 x1 − 6 x2 − 4 x3 + 2 x1² + 2 x2² + x3² + 2 x1 x2 + 2 x1 x3
/// s.t. 3 − x1 − x2 − 2 x3 ≥ 0,  x ≥ 0,  x⁰ = (0.5, 0.5, 0.5)
/// ```
///
/// Optimum `f* = 1/9` at `x* = (4/3, 7/9, 4/9)` (H&S 1981, problem 35).
pub fn hs035() -> Nlp {
    block!(Objective: 3 => 1, |x, y| {
        y[0] = -(x[0] * 8.0) - x[1] * 6.0 - x[2] * 4.0
            + x[0] * x[0] * 2.0
            + x[1] * x[1] * 2.0
            + x[2] * x[2]
            + x[0] * x[1] * 2.0
            + x[0] * x[2] * 2.0
            + 9.0;
    });
    let (mut b, x) = variables(&[0.5; 3], &[0.0; 3], &[INF; 3]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    linear(&mut b, "linear", &x, &[1.0, 1.0, 2.0], -INF, 3.0);
    b.build().expect("hs035 is well formed")
}

/// Hock–Schittkowski problem 38 (Colville):
///
/// ```text
/// min  100 (x2 − x1²)² + (1 − x1)² + 90 (x4 − x3²)² + (1 − x3)²
///      + 10.1 ((x2 − 1)² + (x4 − 1)²) + 19.8 (x2 − 1)(x4 − 1)
/// s.t. −10 ≤ x ≤ 10,  x⁰ = (−3, −1, −3, −1)
/// ```
///
/// Optimum `f* = 0` at `x* = (1, 1, 1, 1)` (H&S 1981, problem 38).
pub fn hs038() -> Nlp {
    block!(Objective: 4 => 1, |x, y| {
        y[0] = (x[1] - x[0] * x[0]).powi(2) * 100.0
            + (x[0] - 1.0).powi(2)
            + (x[3] - x[2] * x[2]).powi(2) * 90.0
            + (x[2] - 1.0).powi(2)
            + ((x[1] - 1.0).powi(2) + (x[3] - 1.0).powi(2)) * 10.1
            + (x[1] - 1.0) * (x[3] - 1.0) * 19.8;
    });
    let (mut b, x) = variables(&[-3.0, -1.0, -3.0, -1.0], &[-10.0; 4], &[10.0; 4]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    b.build().expect("hs038 is well formed")
}

/// Hock–Schittkowski problem 39:
///
/// ```text
/// min  −x1
/// s.t. x2 − x1³ − x3² = 0,  x1² − x2 − x4² = 0,  x⁰ = (2, 2, 2, 2)
/// ```
///
/// Optimum `f* = −1` at `x* = (1, 1, 0, 0)` (H&S 1981, problem 39).
pub fn hs039() -> Nlp {
    block!(Constraints: 4 => 2, |x, y| {
        y[0] = x[1] - x[0].powi(3) - x[2] * x[2];
        y[1] = x[0] * x[0] - x[1] - x[3] * x[3];
    });
    let (mut b, x) = free(&[2.0; 4]);
    b.add_linear_objective("objective", &[(x[0], -1.0)])
        .expect("valid terms");
    b.add_constraint_block("constraints", Constraints, &x, &[0.0; 2], &[0.0; 2])
        .expect("sizes match");
    b.build().expect("hs039 is well formed")
}

/// Hock–Schittkowski problem 42:
///
/// ```text
/// min  (x1 − 1)² + (x2 − 2)² + (x3 − 3)² + (x4 − 4)²
/// s.t. x1 − 2 = 0,  x3² + x4² − 2 = 0,  x⁰ = (1, 1, 1, 1)
/// ```
///
/// Optimum `f* = 28 − 10 √2 ≈ 13.8578643763` at `x* = (2, 2, 0.6 √2, 0.8 √2)` (H&S 1981,
/// problem 42).
pub fn hs042() -> Nlp {
    block!(Objective: 4 => 1, |x, y| {
        y[0] = (x[0] - 1.0).powi(2)
            + (x[1] - 2.0).powi(2)
            + (x[2] - 3.0).powi(2)
            + (x[3] - 4.0).powi(2);
    });
    block!(Constraint: 2 => 1, |x, y| {
        y[0] = x[0] * x[0] + x[1] * x[1] - 2.0;
    });
    let (mut b, x) = free(&[1.0; 4]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    linear(&mut b, "linear", &x, &[1.0, 0.0, 0.0, 0.0], 2.0, 2.0);
    b.add_constraint_block("constraint", Constraint, &x[2..], &[0.0], &[0.0])
        .expect("sizes match");
    b.build().expect("hs042 is well formed")
}

/// Hock–Schittkowski problem 43 (Rosen–Suzuki):
///
/// ```text
/// min  x1² + x2² + 2 x3² + x4² − 5 x1 − 5 x2 − 21 x3 + 7 x4
/// s.t. 8 − x1² − x2² − x3² − x4² − x1 + x2 − x3 + x4 ≥ 0,
///      10 − x1² − 2 x2² − x3² − 2 x4² + x1 + x4 ≥ 0,
///      5 − 2 x1² − x2² − x3² − 2 x1 + x2 + x4 ≥ 0,  x⁰ = (0, 0, 0, 0)
/// ```
///
/// Optimum `f* = −44` at `x* = (0, 1, 2, −1)` (H&S 1981, problem 43).
pub fn hs043() -> Nlp {
    block!(Objective: 4 => 1, |x, y| {
        y[0] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] * 2.0 + x[3] * x[3] - x[0] * 5.0
            - x[1] * 5.0
            - x[2] * 21.0
            + x[3] * 7.0;
    });
    block!(Constraints: 4 => 3, |x, y| {
        let (x1, x2, x3, x4) = (x[0], x[1], x[2], x[3]);
        y[0] = -(x1 * x1) - x2 * x2 - x3 * x3 - x4 * x4 - x1 + x2 - x3 + x4 + 8.0;
        y[1] = -(x1 * x1) - x2 * x2 * 2.0 - x3 * x3 - x4 * x4 * 2.0 + x1 + x4 + 10.0;
        y[2] = -(x1 * x1 * 2.0) - x2 * x2 - x3 * x3 - x1 * 2.0 + x2 + x4 + 5.0;
    });
    let (mut b, x) = free(&[0.0; 4]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    b.add_constraint_block("constraints", Constraints, &x, &[0.0; 3], &[INF; 3])
        .expect("sizes match");
    b.build().expect("hs043 is well formed")
}

/// Hock–Schittkowski problem 46:
///
/// ```text
/// min  (x1 − x2)² + (x3 − 1)² + (x4 − 1)⁴ + (x5 − 1)⁶
/// s.t. x1² x4 + sin(x4 − x5) − 1 = 0,  x2 + x3⁴ x4² − 2 = 0,
///      x⁰ = (√2/2, 1.75, 0.5, 2, 2)
/// ```
///
/// Optimum `f* = 0` at `x* = (1, 1, 1, 1, 1)` (H&S 1981, problem 46).
pub fn hs046() -> Nlp {
    block!(Objective: 5 => 1, |x, y| {
        y[0] = (x[0] - x[1]).powi(2)
            + (x[2] - 1.0).powi(2)
            + (x[3] - 1.0).powi(4)
            + (x[4] - 1.0).powi(6);
    });
    block!(Constraints: 5 => 2, |x, y| {
        y[0] = x[0] * x[0] * x[3] + (x[3] - x[4]).sin() - 1.0;
        y[1] = x[1] + x[2].powi(4) * x[3] * x[3] - 2.0;
    });
    let (mut b, x) = free(&[0.5 * 2f64.sqrt(), 1.75, 0.5, 2.0, 2.0]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    b.add_constraint_block("constraints", Constraints, &x, &[0.0; 2], &[0.0; 2])
        .expect("sizes match");
    b.build().expect("hs046 is well formed")
}

/// Hock–Schittkowski problem 47:
///
/// ```text
/// min  (x1 − x2)² + (x2 − x3)³ + (x3 − x4)⁴ + (x4 − x5)⁴
/// s.t. x1 + x2² + x3³ − 3 = 0,  x2 − x3² + x4 − 1 = 0,  x1 x5 − 1 = 0,
///      x⁰ = (2, √2, −1, 2 − √2, 0.5)
/// ```
///
/// Optimum `f* = 0` at `x* = (1, 1, 1, 1, 1)` (H&S 1981, problem 47).
pub fn hs047() -> Nlp {
    block!(Objective: 5 => 1, |x, y| {
        y[0] = (x[0] - x[1]).powi(2)
            + (x[1] - x[2]).powi(3)
            + (x[2] - x[3]).powi(4)
            + (x[3] - x[4]).powi(4);
    });
    block!(Constraints: 5 => 3, |x, y| {
        y[0] = x[0] + x[1] * x[1] + x[2].powi(3) - 3.0;
        y[1] = x[1] - x[2] * x[2] + x[3] - 1.0;
        y[2] = x[0] * x[4] - 1.0;
    });
    let r2 = 2f64.sqrt();
    let (mut b, x) = free(&[2.0, r2, -1.0, 2.0 - r2, 0.5]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    b.add_constraint_block("constraints", Constraints, &x, &[0.0; 3], &[0.0; 3])
        .expect("sizes match");
    b.build().expect("hs047 is well formed")
}

/// Hock–Schittkowski problem 48:
///
/// ```text
/// min  (x1 − 1)² + (x2 − x3)² + (x4 − x5)²
/// s.t. x1 + x2 + x3 + x4 + x5 − 5 = 0,  x3 − 2 (x4 + x5) + 3 = 0,
///      x⁰ = (3, 5, −3, 2, −2)
/// ```
///
/// Optimum `f* = 0` at `x* = (1, 1, 1, 1, 1)` (H&S 1981, problem 48).
pub fn hs048() -> Nlp {
    block!(Objective: 5 => 1, |x, y| {
        y[0] = (x[0] - 1.0).powi(2) + (x[1] - x[2]).powi(2) + (x[3] - x[4]).powi(2);
    });
    let (mut b, x) = free(&[3.0, 5.0, -3.0, 2.0, -2.0]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    linear(&mut b, "linear_1", &x, &[1.0; 5], 5.0, 5.0);
    linear(
        &mut b,
        "linear_2",
        &x,
        &[0.0, 0.0, 1.0, -2.0, -2.0],
        -3.0,
        -3.0,
    );
    b.build().expect("hs048 is well formed")
}

/// Hock–Schittkowski problem 49:
///
/// ```text
/// min  (x1 − x2)² + (x3 − 1)² + (x4 − 1)⁴ + (x5 − 1)⁶
/// s.t. x1 + x2 + x3 + 4 x4 − 7 = 0,  x3 + 5 x5 − 6 = 0,  x⁰ = (10, 7, 2, −3, 0.8)
/// ```
///
/// Optimum `f* = 0` at `x* = (1, 1, 1, 1, 1)` (H&S 1981, problem 49; the minimiser is
/// degenerate).
pub fn hs049() -> Nlp {
    block!(Objective: 5 => 1, |x, y| {
        y[0] = (x[0] - x[1]).powi(2)
            + (x[2] - 1.0).powi(2)
            + (x[3] - 1.0).powi(4)
            + (x[4] - 1.0).powi(6);
    });
    let (mut b, x) = free(&[10.0, 7.0, 2.0, -3.0, 0.8]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    linear(&mut b, "linear_1", &x, &[1.0, 1.0, 1.0, 4.0, 0.0], 7.0, 7.0);
    linear(&mut b, "linear_2", &x, &[0.0, 0.0, 1.0, 0.0, 5.0], 6.0, 6.0);
    b.build().expect("hs049 is well formed")
}

/// Hock–Schittkowski problem 50:
///
/// ```text
/// min  (x1 − x2)² + (x2 − x3)² + (x3 − x4)⁴ + (x4 − x5)²
/// s.t. x1 + 2 x2 + 3 x3 − 6 = 0,  x2 + 2 x3 + 3 x4 − 6 = 0,  x3 + 2 x4 + 3 x5 − 6 = 0,
///      x⁰ = (35, −31, 11, 5, −5)
/// ```
///
/// Optimum `f* = 0` at `x* = (1, 1, 1, 1, 1)` (H&S 1981, problem 50).
pub fn hs050() -> Nlp {
    block!(Objective: 5 => 1, |x, y| {
        y[0] = (x[0] - x[1]).powi(2)
            + (x[1] - x[2]).powi(2)
            + (x[2] - x[3]).powi(4)
            + (x[3] - x[4]).powi(2);
    });
    let (mut b, x) = free(&[35.0, -31.0, 11.0, 5.0, -5.0]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    linear(&mut b, "linear_1", &x, &[1.0, 2.0, 3.0, 0.0, 0.0], 6.0, 6.0);
    linear(&mut b, "linear_2", &x, &[0.0, 1.0, 2.0, 3.0, 0.0], 6.0, 6.0);
    linear(&mut b, "linear_3", &x, &[0.0, 0.0, 1.0, 2.0, 3.0], 6.0, 6.0);
    b.build().expect("hs050 is well formed")
}

/// The linear equality rows `x1 + 3 x2 = c`, `x3 + x4 − 2 x5 = 0`, `x2 − x5 = 0` of HS51,
/// HS52 and HS53.
fn hs051_rows(b: &mut NlpBuilder, x: &[usize], c: f64) {
    linear(b, "linear_1", x, &[1.0, 3.0, 0.0, 0.0, 0.0], c, c);
    linear(b, "linear_2", x, &[0.0, 0.0, 1.0, 1.0, -2.0], 0.0, 0.0);
    linear(b, "linear_3", x, &[0.0, 1.0, 0.0, 0.0, -1.0], 0.0, 0.0);
}

block!(Hs051Objective: 5 => 1, |x, y| {
    y[0] = (x[0] - x[1]).powi(2)
        + (x[1] + x[2] - 2.0).powi(2)
        + (x[3] - 1.0).powi(2)
        + (x[4] - 1.0).powi(2);
});

/// Hock–Schittkowski problem 51:
///
/// ```text
/// min  (x1 − x2)² + (x2 + x3 − 2)² + (x4 − 1)² + (x5 − 1)²
/// s.t. x1 + 3 x2 − 4 = 0,  x3 + x4 − 2 x5 = 0,  x2 − x5 = 0,  x⁰ = (2.5, 0.5, 2, −1, 0.5)
/// ```
///
/// Optimum `f* = 0` at `x* = (1, 1, 1, 1, 1)` (H&S 1981, problem 51).
pub fn hs051() -> Nlp {
    let (mut b, x) = free(&[2.5, 0.5, 2.0, -1.0, 0.5]);
    b.add_objective_block("objective", Hs051Objective, &x)
        .expect("sizes match");
    hs051_rows(&mut b, &x, 4.0);
    b.build().expect("hs051 is well formed")
}

/// Hock–Schittkowski problem 52:
///
/// ```text
/// min  (4 x1 − x2)² + (x2 + x3 − 2)² + (x4 − 1)² + (x5 − 1)²
/// s.t. x1 + 3 x2 = 0,  x3 + x4 − 2 x5 = 0,  x2 − x5 = 0,  x⁰ = (2, 2, 2, 2, 2)
/// ```
///
/// Optimum `f* = 1859/349 ≈ 5.326647564` at
/// `x* = (−33, 11, 180, −158, 11)/349` (H&S 1981, problem 52).
pub fn hs052() -> Nlp {
    block!(Objective: 5 => 1, |x, y| {
        y[0] = (x[0] * 4.0 - x[1]).powi(2)
            + (x[1] + x[2] - 2.0).powi(2)
            + (x[3] - 1.0).powi(2)
            + (x[4] - 1.0).powi(2);
    });
    let (mut b, x) = free(&[2.0; 5]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    hs051_rows(&mut b, &x, 0.0);
    b.build().expect("hs052 is well formed")
}

/// Hock–Schittkowski problem 53:
///
/// ```text
/// min  (x1 − x2)² + (x2 + x3 − 2)² + (x4 − 1)² + (x5 − 1)²
/// s.t. x1 + 3 x2 = 0,  x3 + x4 − 2 x5 = 0,  x2 − x5 = 0,  −10 ≤ x ≤ 10,
///      x⁰ = (2, 2, 2, 2, 2)
/// ```
///
/// Optimum `f* = 176/43 ≈ 4.093023256` at `x* = (−33, 11, 27, −5, 11)/43` (H&S 1981,
/// problem 53).
pub fn hs053() -> Nlp {
    let (mut b, x) = variables(&[2.0; 5], &[-10.0; 5], &[10.0; 5]);
    b.add_objective_block("objective", Hs051Objective, &x)
        .expect("sizes match");
    hs051_rows(&mut b, &x, 0.0);
    b.build().expect("hs053 is well formed")
}
