//! The Clarabel backend (oxfordcontrol/Clarabel.rs, pure Rust): conic programs with a linear
//! objective over zero, nonnegative and second-order cones,
//!
//! ```text
//! minimise  qᵀx   subject to   h − A x ∈ K = K_1 × … × K_p
//! ```
//!
//! Clarabel is an interior-point method on the homogeneous embedding: infeasibility is detected
//! and reported as a status, never as an error. Its types stay in this module: problem code
//! describes a [`ConicProblem`] with triplets and [`Cone`]s and reads a [`ConicSolution`]; the
//! free-space SOCP of problem (5) is [`crate::topp::build_free_space_socp`], solved by [`crate::topp::FreeSpaceBackend::Clarabel`].
//!
//! # Example
//! ```
//! use toppath::solvers::clarabel::{solve_conic, ClarabelOptions, Cone, ConicProblem};
//!
//! // min x0 + x1  s.t.  x0 ≥ 1, x1 ≥ 2:  h − A x = (x0 − 1, x1 − 2) ≥ 0.
//! let problem = ConicProblem {
//!     num_variables: 2,
//!     q: vec![1.0, 1.0],
//!     a: vec![(0, 0, -1.0), (1, 1, -1.0)],
//!     h: vec![-1.0, -2.0],
//!     cones: vec![Cone::Nonnegative(2)],
//! };
//! let sol = solve_conic(&problem, &ClarabelOptions::default()).unwrap();
//! assert!(sol.status.is_success());
//! assert!((sol.objective - 3.0).abs() < 1e-7);
//! ```

use std::time::Instant;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

use crate::nlp::{SolveError, SolveStatus};

/// The backend's name in messages (as [`crate::nlp::NlpSolver::name`] is for NLP backends).
pub const NAME: &str = "Clarabel";

/// Clarabel settings that toppath exposes; every other setting keeps Clarabel's default.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ClarabelOptions {
    /// Absolute and relative duality-gap tolerance and feasibility tolerance (`tol_gap_abs`,
    /// `tol_gap_rel`, `tol_feas`). Default `1e-9` (Clarabel's is `1e-8`; one digit more keeps
    /// the free-space `T` within 1e-8 of Ipopt's on box_conveyor).
    pub tolerance: f64,
    /// `max_iter`. Default 200 (Clarabel's).
    pub max_iterations: u32,
    /// `time_limit` in seconds; `None` for none. Default `None`.
    pub max_seconds: Option<f64>,
    /// `verbose`: print Clarabel's log to standard output. Default `false`.
    pub verbose: bool,
    /// `equilibrate_enable`: Ruiz equilibration of the data. Default `true`.
    pub equilibrate: bool,
}

impl Default for ClarabelOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-9,
            max_iterations: 200,
            max_seconds: None,
            verbose: false,
            equilibrate: true,
        }
    }
}

impl ClarabelOptions {
    /// Checks every field; the message names the field and the value.
    pub fn validate(&self) -> Result<(), SolveError> {
        let invalid = |name: &str, value: String, reason: &str| SolveError::InvalidOption {
            name: name.to_string(),
            value,
            reason: reason.to_string(),
        };
        if !(self.tolerance.is_finite() && self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(invalid(
                "tolerance",
                self.tolerance.to_string(),
                "must be in (0, 1)",
            ));
        }
        if self.max_iterations == 0 {
            return Err(invalid("max_iterations", "0".to_string(), "must be >= 1"));
        }
        if let Some(t) = self.max_seconds {
            if !(t.is_finite() && t > 0.0) {
                return Err(invalid(
                    "max_seconds",
                    t.to_string(),
                    "must be a finite positive number",
                ));
            }
        }
        Ok(())
    }

    fn settings(&self) -> DefaultSettings<f64> {
        DefaultSettings {
            max_iter: self.max_iterations,
            time_limit: self.max_seconds.unwrap_or(f64::INFINITY),
            verbose: self.verbose,
            tol_gap_abs: self.tolerance,
            tol_gap_rel: self.tolerance,
            tol_feas: self.tolerance,
            equilibrate_enable: self.equilibrate,
            ..DefaultSettings::default()
        }
    }
}

/// A cone of the product `K`, over consecutive rows of `h − A x`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Cone {
    /// `{0}^d`: equalities.
    Zero(usize),
    /// `ℝ₊^d`: inequalities.
    Nonnegative(usize),
    /// `{(t, u) ∈ ℝ × ℝ^{d−1} : ‖u‖₂ ≤ t}` (`d ≥ 2`).
    SecondOrder(usize),
}

impl Cone {
    /// Number of rows the cone spans.
    pub fn dim(&self) -> usize {
        match *self {
            Cone::Zero(d) | Cone::Nonnegative(d) | Cone::SecondOrder(d) => d,
        }
    }
}

/// `minimise qᵀx subject to h − A x ∈ K`, `A` given as `(row, column, value)` triplets
/// (repeated entries are added).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ConicProblem {
    /// Number of variables `n`.
    pub num_variables: usize,
    /// Objective coefficients, length `n`.
    pub q: Vec<f64>,
    /// Triplets of `A` (`m × n`).
    pub a: Vec<(usize, usize, f64)>,
    /// Right-hand side `h`, length `m` (the rows of all cones in order).
    pub h: Vec<f64>,
    /// The cones, in row order; their dimensions add up to `m`.
    pub cones: Vec<Cone>,
}

/// What Clarabel returned.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ConicSolution {
    /// Backend-neutral status.
    pub status: SolveStatus,
    /// Clarabel's own status, e.g. `Solved`, `AlmostSolved`, `PrimalInfeasible`.
    pub clarabel_status: String,
    /// Primal point `x` (a certificate when infeasible), length `n`.
    pub x: Vec<f64>,
    /// Dual point `z ∈ K*`, length `m`.
    pub z: Vec<f64>,
    /// Primal objective `qᵀx`.
    pub objective: f64,
    /// Interior-point iterations.
    pub iterations: usize,
    /// Wall time of setup and solve (s).
    pub seconds: f64,
}

fn to_solve_status(status: SolverStatus) -> SolveStatus {
    match status {
        SolverStatus::Solved => SolveStatus::Optimal,
        SolverStatus::AlmostSolved => SolveStatus::Acceptable,
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            SolveStatus::Infeasible
        }
        SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => SolveStatus::Diverging,
        SolverStatus::MaxIterations => SolveStatus::IterationLimit,
        SolverStatus::MaxTime => SolveStatus::TimeLimit,
        SolverStatus::CallbackTerminated => SolveStatus::Cancelled,
        SolverStatus::NumericalError | SolverStatus::InsufficientProgress => {
            SolveStatus::NumericalFailure
        }
        SolverStatus::Unsolved => SolveStatus::BackendError,
    }
}

/// Checks the problem's sizes and values, then solves it with Clarabel.
pub fn solve_conic(
    problem: &ConicProblem,
    options: &ClarabelOptions,
) -> Result<ConicSolution, SolveError> {
    options.validate()?;
    let n = problem.num_variables;
    let m = problem.h.len();
    let bad = |what: String| Err(SolveError::Unsupported(what));
    if problem.q.len() != n {
        return bad(format!(
            "q has {} entries for {n} variables",
            problem.q.len()
        ));
    }
    let rows: usize = problem.cones.iter().map(Cone::dim).sum();
    if rows != m {
        return bad(format!("the cones span {rows} rows, h has {m}"));
    }
    if let Some(c) = problem
        .cones
        .iter()
        .find(|c| matches!(c, Cone::SecondOrder(d) if *d < 2))
    {
        return bad(format!("{c:?}: a second-order cone needs dimension >= 2"));
    }
    if let Some(&(i, j, v)) = problem
        .a
        .iter()
        .find(|&&(i, j, v)| i >= m || j >= n || !v.is_finite())
    {
        return bad(format!(
            "A entry ({i}, {j}) = {v} is outside the {m} x {n} matrix or not finite"
        ));
    }
    if let Some(i) = problem
        .q
        .iter()
        .chain(&problem.h)
        .position(|v| !v.is_finite())
    {
        return bad(format!("entry {i} of (q, h) is not finite"));
    }
    let started = Instant::now();
    let (mut ri, mut ci, mut vi) = (Vec::new(), Vec::new(), Vec::new());
    for &(i, j, v) in &problem.a {
        ri.push(i);
        ci.push(j);
        vi.push(v);
    }
    let a = CscMatrix::new_from_triplets(m, n, ri, ci, vi);
    let p = CscMatrix::<f64>::zeros((n, n));
    let cones: Vec<SupportedConeT<f64>> = problem
        .cones
        .iter()
        .map(|c| match *c {
            Cone::Zero(d) => SupportedConeT::ZeroConeT(d),
            Cone::Nonnegative(d) => SupportedConeT::NonnegativeConeT(d),
            Cone::SecondOrder(d) => SupportedConeT::SecondOrderConeT(d),
        })
        .collect();
    let mut solver = DefaultSolver::new(&p, &problem.q, &a, &problem.h, &cones, options.settings())
        .map_err(|e| SolveError::Unsupported(format!("Clarabel rejected the problem: {e}")))?;
    solver.solve();
    let sol = &solver.solution;
    Ok(ConicSolution {
        status: to_solve_status(sol.status),
        clarabel_status: format!("{:?}", sol.status),
        x: sol.x.clone(),
        z: sol.z.clone(),
        objective: sol.obj_val,
        iterations: sol.iterations as usize,
        seconds: started.elapsed().as_secs_f64(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn second_order_cone_projection() {
        // min t s.t. ‖(x − 3, y − 4)‖ ≤ t with x = y = 0 fixed: t = 5.
        // Variables (t, x, y); rows: zero cone x = 0, y = 0; SOC (t, 3 − x, 4 − y)... written
        // as h − A x = (t, x − 3, y − 4) ∈ SOC(3) after the zero rows.
        let problem = ConicProblem {
            num_variables: 3,
            q: vec![1.0, 0.0, 0.0],
            a: vec![
                (0, 1, 1.0),
                (1, 2, 1.0),
                (2, 0, -1.0),
                (3, 1, -1.0),
                (4, 2, -1.0),
            ],
            h: vec![0.0, 0.0, 0.0, -3.0, -4.0],
            cones: vec![Cone::Zero(2), Cone::SecondOrder(3)],
        };
        let sol = solve_conic(&problem, &ClarabelOptions::default()).unwrap();
        assert_eq!(sol.status, SolveStatus::Optimal, "{}", sol.clarabel_status);
        assert!((sol.objective - 5.0).abs() < 1e-7, "{}", sol.objective);
    }

    #[test]
    fn infeasibility_is_a_status() {
        // x ≥ 1 and x ≤ 0.
        let problem = ConicProblem {
            num_variables: 1,
            q: vec![1.0],
            a: vec![(0, 0, -1.0), (1, 0, 1.0)],
            h: vec![-1.0, 0.0],
            cones: vec![Cone::Nonnegative(2)],
        };
        let sol = solve_conic(&problem, &ClarabelOptions::default()).unwrap();
        assert_eq!(
            sol.status,
            SolveStatus::Infeasible,
            "{}",
            sol.clarabel_status
        );
    }

    #[test]
    fn bad_sizes_and_options_are_rejected() {
        let mut problem = ConicProblem {
            num_variables: 1,
            q: vec![1.0],
            a: vec![(0, 0, -1.0)],
            h: vec![-1.0],
            cones: vec![Cone::Nonnegative(2)],
        };
        let err = solve_conic(&problem, &ClarabelOptions::default()).unwrap_err();
        assert!(err.to_string().contains("span 2 rows, h has 1"), "{err}");
        problem.cones = vec![Cone::Nonnegative(1)];
        problem.a.push((0, 3, 1.0));
        let err = solve_conic(&problem, &ClarabelOptions::default()).unwrap_err();
        assert!(err.to_string().contains("(0, 3)"), "{err}");
        let options = ClarabelOptions {
            tolerance: 0.0,
            ..ClarabelOptions::default()
        };
        problem.a.pop();
        let err = solve_conic(&problem, &options).unwrap_err();
        assert!(err.to_string().contains("tolerance"), "{err}");
    }
}
