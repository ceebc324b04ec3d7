//! Standard NLPs with known optima, for testing and benchmarking solver backends.
//!
//! Each constructor returns a built [`Nlp`] and documents its optimum and where the value comes
//! from, so that a backend can be checked against it.

use super::{Block, Nlp, NlpBuilder};
use crate::scalar::Scalar;

/// Hock–Schittkowski problem 71:
///
/// ```text
/// min  x0 x3 (x0 + x1 + x2) + x2
/// s.t. x0 x1 x2 x3 ≥ 25,  x0² + x1² + x2² + x3² = 40,  1 ≤ x ≤ 5,  x⁰ = (1, 5, 5, 1)
/// ```
///
/// Optimum `f* = 17.0140173` at `x* = (1, 4.7429994, 3.8211503, 1.3794082)` (Hock &
/// Schittkowski, "Test Examples for Nonlinear Programming Codes", 1981, problem 71).
pub fn hs071() -> Nlp {
    struct Objective;
    impl Block for Objective {
        fn num_inputs(&self) -> usize {
            4
        }
        fn num_outputs(&self) -> usize {
            1
        }
        fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
            out[0] = x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
        }
    }
    struct Constraints;
    impl Block for Constraints {
        fn num_inputs(&self) -> usize {
            4
        }
        fn num_outputs(&self) -> usize {
            2
        }
        fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
            out[0] = x[0] * x[1] * x[2] * x[3];
            out[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
        }
    }
    let mut b = NlpBuilder::new();
    let x = b
        .add_variables("x", 4, 1.0, 5.0, 1.0)
        .expect("valid bounds");
    for (i, v) in [1.0, 5.0, 5.0, 1.0].into_iter().enumerate() {
        b.set_initial_value(x.at(i), v).expect("valid start");
    }
    let vars: Vec<usize> = x.indices().collect();
    b.add_objective_block("hs071_objective", Objective, &vars)
        .expect("sizes match");
    b.add_constraint_block(
        "hs071_constraints",
        Constraints,
        &vars,
        &[25.0, 40.0],
        &[f64::INFINITY, 40.0],
    )
    .expect("sizes match");
    b.build().expect("hs071 is well formed")
}

/// Optimum of [`hs071`].
pub const HS071_OPTIMUM: f64 = 17.014_017_3;

/// Hock–Schittkowski problem 40 (equality constraints only):
///
/// ```text
/// min  −x0 x1 x2 x3
/// s.t. x0³ + x1² = 1,  x0² x3 − x2 = 0,  x3² − x1 = 0,  x⁰ = (0.8, 0.8, 0.8, 0.8)
/// ```
///
/// Optimum `f* = −0.25` at `x* = (2^(−1/3), 2^(−1/2), 2^(−11/12), 2^(−1/4))` (Hock &
/// Schittkowski 1981, problem 40; the point can be checked by hand: `x0³ = 1/2 = 1 − x1²`,
/// `x0² x3 = 2^(−2/3 − 1/4) = x2`, `x3² = 2^(−1/2) = x1`, product `2^(−2) `).
pub fn hs040() -> Nlp {
    struct Objective;
    impl Block for Objective {
        fn num_inputs(&self) -> usize {
            4
        }
        fn num_outputs(&self) -> usize {
            1
        }
        fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
            out[0] = -(x[0] * x[1] * x[2] * x[3]);
        }
    }
    struct Constraints;
    impl Block for Constraints {
        fn num_inputs(&self) -> usize {
            4
        }
        fn num_outputs(&self) -> usize {
            3
        }
        fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
            out[0] = x[0].powi(3) + x[1] * x[1];
            out[1] = x[0] * x[0] * x[3] - x[2];
            out[2] = x[3] * x[3] - x[1];
        }
    }
    let mut b = NlpBuilder::new();
    let x = b
        .add_variables("x", 4, f64::NEG_INFINITY, f64::INFINITY, 0.8)
        .expect("valid");
    let vars: Vec<usize> = x.indices().collect();
    b.add_objective_block("hs040_objective", Objective, &vars)
        .expect("sizes match");
    b.add_constraint_block(
        "hs040_constraints",
        Constraints,
        &vars,
        &[1.0, 0.0, 0.0],
        &[1.0, 0.0, 0.0],
    )
    .expect("sizes match");
    b.build().expect("hs040 is well formed")
}

/// The minimiser of [`hs040`].
pub fn hs040_solution() -> [f64; 4] {
    [
        2f64.powf(-1.0 / 3.0),
        2f64.powf(-0.5),
        2f64.powf(-11.0 / 12.0),
        2f64.powf(-0.25),
    ]
}

/// Extended Rosenbrock function in `n = 2 pairs` variables, one block per pair:
///
/// ```text
/// min Σ_i 100 (x_{2i+1} − x_{2i}²)² + (1 − x_{2i})²,   x⁰ = (−1.2, 1, −1.2, 1, ...)
/// ```
///
/// Unique minimiser `x* = 1`, `f* = 0` (Moré, Garbow & Hillstrom, ACM TOMS 1981, problem 21).
pub fn extended_rosenbrock(pairs: usize) -> Nlp {
    struct Pair;
    impl Block for Pair {
        fn num_inputs(&self) -> usize {
            2
        }
        fn num_outputs(&self) -> usize {
            1
        }
        fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
            out[0] = (x[1] - x[0] * x[0]).powi(2) * 100.0 + (-x[0] + 1.0).powi(2);
        }
    }
    let mut b = NlpBuilder::new();
    let x = b
        .add_variables("x", 2 * pairs, f64::NEG_INFINITY, f64::INFINITY, 1.0)
        .expect("valid");
    for i in 0..pairs {
        b.set_initial_value(x.at(2 * i), -1.2).expect("valid");
        b.add_objective_block("rosenbrock_pair", Pair, &[x.at(2 * i), x.at(2 * i + 1)])
            .expect("sizes match");
    }
    b.build().expect("rosenbrock is well formed")
}

/// Minimum-energy transfer of a double integrator, discretised exactly (zero-order hold) on
/// `intervals` steps of `h = 1 / intervals`:
///
/// ```text
/// min  h Σ_k u_k²
/// s.t. p_{k+1} = p_k + h v_k + h²/2 u_k,   v_{k+1} = v_k + h u_k,
///      p_0 = v_0 = 0,  p_N = 1,  v_N = 0
/// ```
///
/// Variables are grouped `p`, `v` (length `N + 1`) and `u` (length `N`): `3N + 2` in all. The
/// dynamics are nonlinear-block constraints (so they exercise the AD path), the objective one
/// block per interval. [`double_integrator_optimum`] gives the exact discrete optimum; as
/// `N → ∞` it tends to 12, the continuous optimum with `u(t) = 6 − 12 t`.
pub fn double_integrator(intervals: usize) -> Nlp {
    struct Step {
        h: f64,
    }
    impl Block for Step {
        fn num_inputs(&self) -> usize {
            5
        }
        fn num_outputs(&self) -> usize {
            2
        }
        fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
            // x = (p_k, v_k, u_k, p_{k+1}, v_{k+1})
            let h = self.h;
            out[0] = x[3] - x[0] - x[1] * h - x[2] * (0.5 * h * h);
            out[1] = x[4] - x[1] - x[2] * h;
        }
    }
    struct Effort {
        h: f64,
    }
    impl Block for Effort {
        fn num_inputs(&self) -> usize {
            1
        }
        fn num_outputs(&self) -> usize {
            1
        }
        fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
            out[0] = x[0] * x[0] * self.h;
        }
    }
    let n = intervals;
    let h = 1.0 / n as f64;
    let mut b = NlpBuilder::new();
    let inf = f64::INFINITY;
    let p = b.add_variables("p", n + 1, -inf, inf, 0.0).expect("valid");
    let v = b.add_variables("v", n + 1, -inf, inf, 0.0).expect("valid");
    let u = b.add_variables("u", n, -inf, inf, 0.0).expect("valid");
    b.set_variable_bounds(p.at(0), 0.0, 0.0).expect("valid");
    b.set_variable_bounds(v.at(0), 0.0, 0.0).expect("valid");
    b.set_variable_bounds(p.at(n), 1.0, 1.0).expect("valid");
    b.set_variable_bounds(v.at(n), 0.0, 0.0).expect("valid");
    for k in 0..n {
        let vars = [p.at(k), v.at(k), u.at(k), p.at(k + 1), v.at(k + 1)];
        b.add_constraint_block("dynamics", Step { h }, &vars, &[0.0, 0.0], &[0.0, 0.0])
            .expect("sizes match");
        b.add_objective_block("effort", Effort { h }, &[u.at(k)])
            .expect("sizes match");
    }
    b.build().expect("double integrator is well formed")
}

/// Exact optimum of [`double_integrator`] with `intervals` steps, from the minimum-norm
/// solution of its two linear terminal conditions: with `v_k = h Σ_{j<k} u_j`, the
/// conditions are `Σ h u_k = 0` and `Σ w_k u_k = 1` with `w_k = h² (N − k − 1/2)`; the
/// minimiser of `h‖u‖²` is `u = Aᵀ(AAᵀ)⁻¹ (0, 1)` and the optimum `h uᵀu`.
pub fn double_integrator_optimum(intervals: usize) -> f64 {
    let n = intervals;
    let h = 1.0 / n as f64;
    let w: Vec<f64> = (0..n)
        .map(|k| h * h * (n as f64 - k as f64 - 0.5))
        .collect();
    // Gram matrix of the rows a1 = h·1 and a2 = w.
    let g11 = h * h * n as f64;
    let g12: f64 = w.iter().map(|wk| h * wk).sum();
    let g22: f64 = w.iter().map(|wk| wk * wk).sum();
    let det = g11 * g22 - g12 * g12;
    // (AAᵀ)⁻¹ (0, 1)
    let (y1, y2) = (-g12 / det, g11 / det);
    let cost: f64 = w.iter().map(|wk| (y1 * h + y2 * wk).powi(2)).sum();
    h * cost
}

/// Pendulum swing-up with least effort: a nonlinear optimal-control problem for benchmarks.
///
/// ```text
/// min  h Σ_k u_k²
/// s.t. θ_{k+1} = θ_k + h/2 (ω_k + ω_{k+1})                        (linear rows)
///      ω_{k+1} = ω_k + h/2 (2 u_k − sin θ_k − sin θ_{k+1})        (blocks)
///      |u_k| ≤ 2,  θ_0 = ω_0 = 0,  θ_N = π,  ω_N = 0,  horizon 10 s
/// ```
///
/// `3N + 2` variables (`θ`, `ω` of length `N + 1`, `u` of length `N`), `2N` equality rows.
/// The `ω` blocks declare their Hessian pattern (only `θ_k` and `θ_{k+1}` enter nonlinearly).
/// The optimum is not known in closed form; use it for timing, not for values.
pub fn pendulum_swing_up(intervals: usize) -> Nlp {
    struct VelocityStep {
        h: f64,
    }
    impl Block for VelocityStep {
        fn num_inputs(&self) -> usize {
            5
        }
        fn num_outputs(&self) -> usize {
            1
        }
        fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
            // x = (θ_k, ω_k, u_k, θ_{k+1}, ω_{k+1})
            out[0] = x[4] - x[1] - (x[2] * 2.0 - x[0].sin() - x[3].sin()) * (0.5 * self.h);
        }
        fn hessian_pairs(&self) -> Option<Vec<(usize, usize)>> {
            Some(vec![(0, 0), (3, 3)])
        }
    }
    struct Effort {
        h: f64,
    }
    impl Block for Effort {
        fn num_inputs(&self) -> usize {
            1
        }
        fn num_outputs(&self) -> usize {
            1
        }
        fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
            out[0] = x[0] * x[0] * self.h;
        }
    }
    let n = intervals;
    let h = 10.0 / n as f64;
    let inf = f64::INFINITY;
    let pi = std::f64::consts::PI;
    let mut b = NlpBuilder::new();
    let theta = b
        .add_variables("theta", n + 1, -inf, inf, 0.0)
        .expect("valid");
    let omega = b
        .add_variables("omega", n + 1, -inf, inf, 0.0)
        .expect("valid");
    let u = b.add_variables("u", n, -2.0, 2.0, 0.0).expect("valid");
    for k in 0..=n {
        b.set_initial_value(theta.at(k), pi * k as f64 / n as f64)
            .expect("valid");
    }
    b.set_variable_bounds(theta.at(0), 0.0, 0.0).expect("valid");
    b.set_variable_bounds(omega.at(0), 0.0, 0.0).expect("valid");
    b.set_variable_bounds(theta.at(n), pi, pi).expect("valid");
    b.set_variable_bounds(omega.at(n), 0.0, 0.0).expect("valid");
    for k in 0..n {
        let terms = [
            (theta.at(k + 1), 1.0),
            (theta.at(k), -1.0),
            (omega.at(k), -0.5 * h),
            (omega.at(k + 1), -0.5 * h),
        ];
        b.add_linear_constraint("angle_step", &terms, 0.0, 0.0)
            .expect("valid");
        let vars = [
            theta.at(k),
            omega.at(k),
            u.at(k),
            theta.at(k + 1),
            omega.at(k + 1),
        ];
        b.add_constraint_block("velocity_step", VelocityStep { h }, &vars, &[0.0], &[0.0])
            .expect("sizes match");
        b.add_objective_block("effort", Effort { h }, &[u.at(k)])
            .expect("sizes match");
    }
    b.build().expect("pendulum is well formed")
}

/// A problem of the set [`small_set`]: its name, the NLP and its known optimum (`None` where
/// only a solver's value is known).
pub type NamedProblem = (&'static str, Nlp, Option<f64>);

/// The small problems above, for comparing solver backends on one list: HS071, HS040, the
/// extended Rosenbrock function with 50 pairs, the double integrator on 40 intervals and the
/// pendulum swing-up on 30.
pub fn small_set() -> Vec<NamedProblem> {
    vec![
        ("hs071", hs071(), Some(HS071_OPTIMUM)),
        ("hs040", hs040(), None),
        ("extended_rosenbrock 50", extended_rosenbrock(50), Some(0.0)),
        (
            "double_integrator 40",
            double_integrator(40),
            Some(double_integrator_optimum(40)),
        ),
        ("pendulum_swing_up 30", pendulum_swing_up(30), None),
    ]
}
