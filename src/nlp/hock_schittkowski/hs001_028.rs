//! Hock–Schittkowski problems 1–28 (two and three variables).

use std::f64::consts::PI;

use super::{free, linear, variables, INF};
use crate::nlp::{Block, Nlp};
use crate::scalar::Scalar;

/// Hock–Schittkowski problem 1 (Rosenbrock with a bound):
///
/// ```text
/// min  100 (x2 − x1²)² + (1 − x1)²
/// s.t. x2 ≥ −1.5,  x⁰ = (−2, 1)
/// ```
///
/// Optimum `f* = 0` at `x* = (1, 1)` (H&S 1981, problem 1).
pub fn hs001() -> Nlp {
    block!(Objective: 2 => 1, |x, y| {
        y[0] = (x[1] - x[0] * x[0]).powi(2) * 100.0 + (x[0] - 1.0).powi(2);
    });
    let (mut b, x) = variables(&[-2.0, 1.0], &[-INF, -1.5], &[INF, INF]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    b.build().expect("hs001 is well formed")
}

/// Hock–Schittkowski problem 3:
///
/// ```text
/// min  x2 + 10⁻⁵ (x2 − x1)²
/// s.t. x2 ≥ 0,  x⁰ = (10, 1)
/// ```
///
/// Optimum `f* = 0` at `x* = (0, 0)` (H&S 1981, problem 3).
pub fn hs003() -> Nlp {
    block!(Objective: 2 => 1, |x, y| {
        y[0] = x[1] + (x[1] - x[0]).powi(2) * 1e-5;
    });
    let (mut b, x) = variables(&[10.0, 1.0], &[-INF, 0.0], &[INF, INF]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    b.build().expect("hs003 is well formed")
}

/// Hock–Schittkowski problem 4:
///
/// ```text
/// min  (x1 + 1)³ / 3 + x2
/// s.t. x1 ≥ 1,  x2 ≥ 0,  x⁰ = (1.125, 0.125)
/// ```
///
/// Optimum `f* = 8/3` at `x* = (1, 0)` (H&S 1981, problem 4).
pub fn hs004() -> Nlp {
    block!(Objective: 2 => 1, |x, y| {
        y[0] = (x[0] + 1.0).powi(3) * (1.0 / 3.0) + x[1];
    });
    let (mut b, x) = variables(&[1.125, 0.125], &[1.0, 0.0], &[INF, INF]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    b.build().expect("hs004 is well formed")
}

/// Hock–Schittkowski problem 5:
///
/// ```text
/// min  sin(x1 + x2) + (x1 − x2)² − 1.5 x1 + 2.5 x2 + 1
/// s.t. −1.5 ≤ x1 ≤ 4,  −3 ≤ x2 ≤ 3,  x⁰ = (0, 0)
/// ```
///
/// Optimum `f* = −(√3/2 + π/3) ≈ −1.9132229549` at `x* = (1/2 − π/3, −1/2 − π/3)` (H&S 1981,
/// problem 5).
pub fn hs005() -> Nlp {
    block!(Objective: 2 => 1, |x, y| {
        y[0] = (x[0] + x[1]).sin() + (x[0] - x[1]).powi(2) - x[0] * 1.5 + x[1] * 2.5 + 1.0;
    });
    let (mut b, x) = variables(&[0.0, 0.0], &[-1.5, -3.0], &[4.0, 3.0]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    b.build().expect("hs005 is well formed")
}

/// Hock–Schittkowski problem 6:
///
/// ```text
/// min  (1 − x1)²
/// s.t. 10 (x2 − x1²) = 0,  x⁰ = (−1.2, 1)
/// ```
///
/// Optimum `f* = 0` at `x* = (1, 1)` (H&S 1981, problem 6).
pub fn hs006() -> Nlp {
    block!(Objective: 1 => 1, |x, y| {
        y[0] = (x[0] - 1.0).powi(2);
    });
    block!(Constraint: 2 => 1, |x, y| {
        y[0] = (x[1] - x[0] * x[0]) * 10.0;
    });
    let (mut b, x) = free(&[-1.2, 1.0]);
    b.add_objective_block("objective", Objective, &x[..1])
        .expect("sizes match");
    b.add_constraint_block("constraint", Constraint, &x, &[0.0], &[0.0])
        .expect("sizes match");
    b.build().expect("hs006 is well formed")
}

/// Hock–Schittkowski problem 7:
///
/// ```text
/// min  ln(1 + x1²) − x2
/// s.t. (1 + x1²)² + x2² − 4 = 0,  x⁰ = (2, 2)
/// ```
///
/// Optimum `f* = −√3` at `x* = (0, √3)` (H&S 1981, problem 7).
pub fn hs007() -> Nlp {
    block!(Objective: 2 => 1, |x, y| {
        y[0] = (x[0] * x[0] + 1.0).ln() - x[1];
    });
    block!(Constraint: 2 => 1, |x, y| {
        y[0] = (x[0] * x[0] + 1.0).powi(2) + x[1] * x[1] - 4.0;
    });
    let (mut b, x) = free(&[2.0, 2.0]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    b.add_constraint_block("constraint", Constraint, &x, &[0.0], &[0.0])
        .expect("sizes match");
    b.build().expect("hs007 is well formed")
}

/// Hock–Schittkowski problem 8 (a feasibility problem: the objective is constant):
///
/// ```text
/// min  −1
/// s.t. x1² + x2² − 25 = 0,  x1 x2 − 9 = 0,  x⁰ = (2, 1)
/// ```
///
/// Optimum `f* = −1` at any of the four feasible points, e.g.
/// `x* = (a, 9/a)` with `a = √((25 + √301)/2)` (H&S 1981, problem 8).
pub fn hs008() -> Nlp {
    block!(Objective: 1 => 1, |x, y| {
        y[0] = x[0] * 0.0 - 1.0;
    });
    block!(Constraints: 2 => 2, |x, y| {
        y[0] = x[0] * x[0] + x[1] * x[1] - 25.0;
        y[1] = x[0] * x[1] - 9.0;
    });
    let (mut b, x) = free(&[2.0, 1.0]);
    b.add_objective_block("objective", Objective, &x[..1])
        .expect("sizes match");
    b.add_constraint_block("constraints", Constraints, &x, &[0.0; 2], &[0.0; 2])
        .expect("sizes match");
    b.build().expect("hs008 is well formed")
}

/// Hock–Schittkowski problem 9:
///
/// ```text
/// min  sin(π x1 / 12) cos(π x2 / 16)
/// s.t. 4 x1 − 3 x2 = 0,  x⁰ = (0, 0)
/// ```
///
/// Optimum `f* = −0.5` at `x* = (12k − 3, 16k − 4)`, `k = 0, ±1, ±2, …` (H&S 1981, problem 9).
pub fn hs009() -> Nlp {
    block!(Objective: 2 => 1, |x, y| {
        y[0] = (x[0] * (PI / 12.0)).sin() * (x[1] * (PI / 16.0)).cos();
    });
    let (mut b, x) = free(&[0.0, 0.0]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    linear(&mut b, "linear", &x, &[4.0, -3.0], 0.0, 0.0);
    b.build().expect("hs009 is well formed")
}

/// Hock–Schittkowski problem 10:
///
/// ```text
/// min  x1 − x2
/// s.t. −3 x1² + 2 x1 x2 − x2² + 1 ≥ 0,  x⁰ = (−10, 10)
/// ```
///
/// Optimum `f* = −1` at `x* = (0, 1)` (H&S 1981, problem 10).
pub fn hs010() -> Nlp {
    block!(Constraint: 2 => 1, |x, y| {
        y[0] = -(x[0] * x[0] * 3.0) + x[0] * x[1] * 2.0 - x[1] * x[1] + 1.0;
    });
    let (mut b, x) = free(&[-10.0, 10.0]);
    b.add_linear_objective("objective", &[(x[0], 1.0), (x[1], -1.0)])
        .expect("valid terms");
    b.add_constraint_block("constraint", Constraint, &x, &[0.0], &[INF])
        .expect("sizes match");
    b.build().expect("hs010 is well formed")
}

/// Hock–Schittkowski problem 11:
///
/// ```text
/// min  (x1 − 5)² + x2² − 25
/// s.t. −x1² + x2 ≥ 0,  x⁰ = (4.9, 0.1)
/// ```
///
/// Optimum `f* = −8.498464223` at `x* ≈ (1.23477, 1.52466)` (H&S 1981, problem 11). The
/// constraint is active: `x2* = x1*²` with `x1*` the real root of `2 x1³ + x1 − 5 = 0`.
pub fn hs011() -> Nlp {
    block!(Objective: 2 => 1, |x, y| {
        y[0] = (x[0] - 5.0).powi(2) + x[1] * x[1] - 25.0;
    });
    block!(Constraint: 2 => 1, |x, y| {
        y[0] = x[1] - x[0] * x[0];
    });
    let (mut b, x) = free(&[4.9, 0.1]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    b.add_constraint_block("constraint", Constraint, &x, &[0.0], &[INF])
        .expect("sizes match");
    b.build().expect("hs011 is well formed")
}

/// Hock–Schittkowski problem 12:
///
/// ```text
/// min  0.5 x1² + x2² − x1 x2 − 7 x1 − 7 x2
/// s.t. 25 − 4 x1² − x2² ≥ 0,  x⁰ = (0, 0)
/// ```
///
/// Optimum `f* = −30` at `x* = (2, 3)` (H&S 1981, problem 12).
pub fn hs012() -> Nlp {
    block!(Objective: 2 => 1, |x, y| {
        y[0] = x[0] * x[0] * 0.5 + x[1] * x[1] - x[0] * x[1] - x[0] * 7.0 - x[1] * 7.0;
    });
    block!(Constraint: 2 => 1, |x, y| {
        y[0] = -(x[0] * x[0] * 4.0) - x[1] * x[1] + 25.0;
    });
    let (mut b, x) = free(&[0.0, 0.0]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    b.add_constraint_block("constraint", Constraint, &x, &[0.0], &[INF])
        .expect("sizes match");
    b.build().expect("hs012 is well formed")
}

/// Hock–Schittkowski problem 14:
///
/// ```text
/// min  (x1 − 2)² + (x2 − 1)²
/// s.t. x1 − 2 x2 + 1 = 0,  −x1²/4 − x2² + 1 ≥ 0,  x⁰ = (2, 2)
/// ```
///
/// Optimum `f* = 9 − 2.875 √7 ≈ 1.3934649806` at `x* = ((√7 − 1)/2, (√7 + 1)/4)` (H&S 1981,
/// problem 14).
pub fn hs014() -> Nlp {
    block!(Objective: 2 => 1, |x, y| {
        y[0] = (x[0] - 2.0).powi(2) + (x[1] - 1.0).powi(2);
    });
    block!(Constraint: 2 => 1, |x, y| {
        y[0] = -(x[0] * x[0] * 0.25) - x[1] * x[1] + 1.0;
    });
    let (mut b, x) = free(&[2.0, 2.0]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    linear(&mut b, "linear", &x, &[1.0, -2.0], -1.0, -1.0);
    b.add_constraint_block("constraint", Constraint, &x, &[0.0], &[INF])
        .expect("sizes match");
    b.build().expect("hs014 is well formed")
}

/// Hock–Schittkowski problem 15:
///
/// ```text
/// min  100 (x2 − x1²)² + (1 − x1)²
/// s.t. x1 x2 − 1 ≥ 0,  x1 + x2² ≥ 0,  x1 ≤ 0.5,  x⁰ = (−2, 1)
/// ```
///
/// Optimum `f* = 306.5` at `x* = (0.5, 2)` (H&S 1981, problem 15).
pub fn hs015() -> Nlp {
    block!(Objective: 2 => 1, |x, y| {
        y[0] = (x[1] - x[0] * x[0]).powi(2) * 100.0 + (x[0] - 1.0).powi(2);
    });
    block!(Constraints: 2 => 2, |x, y| {
        y[0] = x[0] * x[1] - 1.0;
        y[1] = x[0] + x[1] * x[1];
    });
    let (mut b, x) = variables(&[-2.0, 1.0], &[-INF, -INF], &[0.5, INF]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    b.add_constraint_block("constraints", Constraints, &x, &[0.0; 2], &[INF; 2])
        .expect("sizes match");
    b.build().expect("hs015 is well formed")
}

/// Hock–Schittkowski problem 21:
///
/// ```text
/// min  0.01 x1² + x2² − 100
/// s.t. 10 x1 − x2 − 10 ≥ 0,  2 ≤ x1 ≤ 50,  −50 ≤ x2 ≤ 50,  x⁰ = (−1, −1)
/// ```
///
/// Optimum `f* = −99.96` at `x* = (2, 0)` (H&S 1981, problem 21).
pub fn hs021() -> Nlp {
    block!(Objective: 2 => 1, |x, y| {
        y[0] = x[0] * x[0] * 0.01 + x[1] * x[1] - 100.0;
    });
    let (mut b, x) = variables(&[-1.0, -1.0], &[2.0, -50.0], &[50.0, 50.0]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    linear(&mut b, "linear", &x, &[10.0, -1.0], 10.0, INF);
    b.build().expect("hs021 is well formed")
}

/// Hock–Schittkowski problem 22:
///
/// ```text
/// min  (x1 − 2)² + (x2 − 1)²
/// s.t. −x1 − x2 + 2 ≥ 0,  −x1² + x2 ≥ 0,  x⁰ = (2, 2)
/// ```
///
/// Optimum `f* = 1` at `x* = (1, 1)` (H&S 1981, problem 22).
pub fn hs022() -> Nlp {
    block!(Objective: 2 => 1, |x, y| {
        y[0] = (x[0] - 2.0).powi(2) + (x[1] - 1.0).powi(2);
    });
    block!(Constraint: 2 => 1, |x, y| {
        y[0] = x[1] - x[0] * x[0];
    });
    let (mut b, x) = free(&[2.0, 2.0]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    linear(&mut b, "linear", &x, &[1.0, 1.0], -INF, 2.0);
    b.add_constraint_block("constraint", Constraint, &x, &[0.0], &[INF])
        .expect("sizes match");
    b.build().expect("hs022 is well formed")
}

/// Hock–Schittkowski problem 23:
///
/// ```text
/// min  x1² + x2²
/// s.t. x1 + x2 − 1 ≥ 0,  x1² + x2² − 1 ≥ 0,  9 x1² + x2² − 9 ≥ 0,
///      x1² − x2 ≥ 0,  x2² − x1 ≥ 0,  −50 ≤ x ≤ 50,  x⁰ = (3, 1)
/// ```
///
/// Optimum `f* = 2` at `x* = (1, 1)` (H&S 1981, problem 23).
pub fn hs023() -> Nlp {
    block!(Objective: 2 => 1, |x, y| {
        y[0] = x[0] * x[0] + x[1] * x[1];
    });
    block!(Constraints: 2 => 4, |x, y| {
        y[0] = x[0] * x[0] + x[1] * x[1] - 1.0;
        y[1] = x[0] * x[0] * 9.0 + x[1] * x[1] - 9.0;
        y[2] = x[0] * x[0] - x[1];
        y[3] = x[1] * x[1] - x[0];
    });
    let (mut b, x) = variables(&[3.0, 1.0], &[-50.0; 2], &[50.0; 2]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    linear(&mut b, "linear", &x, &[1.0, 1.0], 1.0, INF);
    b.add_constraint_block("constraints", Constraints, &x, &[0.0; 4], &[INF; 4])
        .expect("sizes match");
    b.build().expect("hs023 is well formed")
}

/// Hock–Schittkowski problem 24:
///
/// ```text
/// min  ((x1 − 3)² − 9) x2³ / (27 √3)
/// s.t. x1/√3 − x2 ≥ 0,  x1 + √3 x2 ≥ 0,  −x1 − √3 x2 + 6 ≥ 0,  x ≥ 0,  x⁰ = (1, 0.5)
/// ```
///
/// Optimum `f* = −1` at `x* = (3, √3)` (H&S 1981, problem 24). The second and third
/// constraints are one ranged linear row `0 ≤ x1 + √3 x2 ≤ 6`.
pub fn hs024() -> Nlp {
    block!(Objective: 2 => 1, |x, y| {
        y[0] = ((x[0] - 3.0).powi(2) - 9.0) * x[1].powi(3) * (1.0 / (27.0 * 3f64.sqrt()));
    });
    let r3 = 3f64.sqrt();
    let (mut b, x) = variables(&[1.0, 0.5], &[0.0; 2], &[INF; 2]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    linear(&mut b, "linear_1", &x, &[1.0 / r3, -1.0], 0.0, INF);
    linear(&mut b, "linear_2", &x, &[1.0, r3], 0.0, 6.0);
    b.build().expect("hs024 is well formed")
}

/// Hock–Schittkowski problem 26:
///
/// ```text
/// min  (x1 − x2)² + (x2 − x3)⁴
/// s.t. (1 + x2²) x1 + x3⁴ − 3 = 0,  x⁰ = (−2.6, 2, 2)
/// ```
///
/// Optimum `f* = 0` at `x* = (1, 1, 1)` (H&S 1981, problem 26; the minimiser is degenerate).
pub fn hs026() -> Nlp {
    block!(Objective: 3 => 1, |x, y| {
        y[0] = (x[0] - x[1]).powi(2) + (x[1] - x[2]).powi(4);
    });
    block!(Constraint: 3 => 1, |x, y| {
        y[0] = (x[1] * x[1] + 1.0) * x[0] + x[2].powi(4) - 3.0;
    });
    let (mut b, x) = free(&[-2.6, 2.0, 2.0]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    b.add_constraint_block("constraint", Constraint, &x, &[0.0], &[0.0])
        .expect("sizes match");
    b.build().expect("hs026 is well formed")
}

/// Hock–Schittkowski problem 27:
///
/// ```text
/// min  0.01 (x1 − 1)² + (x2 − x1²)²
/// s.t. x1 + x3² + 1 = 0,  x⁰ = (2, 2, 2)
/// ```
///
/// Optimum `f* = 0.04` at `x* = (−1, 1, 0)` (H&S 1981, problem 27).
pub fn hs027() -> Nlp {
    block!(Objective: 2 => 1, |x, y| {
        y[0] = (x[0] - 1.0).powi(2) * 0.01 + (x[1] - x[0] * x[0]).powi(2);
    });
    block!(Constraint: 2 => 1, |x, y| {
        y[0] = x[0] + x[1] * x[1] + 1.0;
    });
    let (mut b, x) = free(&[2.0, 2.0, 2.0]);
    b.add_objective_block("objective", Objective, &x[..2])
        .expect("sizes match");
    b.add_constraint_block("constraint", Constraint, &[x[0], x[2]], &[0.0], &[0.0])
        .expect("sizes match");
    b.build().expect("hs027 is well formed")
}

/// Hock–Schittkowski problem 28:
///
/// ```text
/// min  (x1 + x2)² + (x2 + x3)²
/// s.t. x1 + 2 x2 + 3 x3 − 1 = 0,  x⁰ = (−4, 1, 1)
/// ```
///
/// Optimum `f* = 0` at `x* = (0.5, −0.5, 0.5)` (H&S 1981, problem 28).
pub fn hs028() -> Nlp {
    block!(Objective: 3 => 1, |x, y| {
        y[0] = (x[0] + x[1]).powi(2) + (x[1] + x[2]).powi(2);
    });
    let (mut b, x) = free(&[-4.0, 1.0, 1.0]);
    b.add_objective_block("objective", Objective, &x)
        .expect("sizes match");
    linear(&mut b, "linear", &x, &[1.0, 2.0, 3.0], 1.0, 1.0);
    b.build().expect("hs028 is well formed")
}
