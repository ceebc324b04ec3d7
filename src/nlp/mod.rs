//! A solver-agnostic sparse NLP built from small blocks, with exact derivatives by forward-mode
//! automatic differentiation.
//!
//! ```text
//! minimise f(x)  subject to  g_L ≤ g(x) ≤ g_U,  x_L ≤ x ≤ x_U
//! ```
//!
//! - [`NlpBuilder`] collects variables (grouped and named for diagnostics), constraint blocks,
//!   objective blocks and linear rows; [`NlpBuilder::build`] derives the sparsity of the
//!   constraint Jacobian and of the lower triangle of the Hessian of the Lagrangian once
//!   (`pattern.rs`: the sorted distinct entries and each entry's slot, which the KKT matrices
//!   of `crate::solvers::kkt` use too).
//! - A [`Block`] owns a short list of variables and evaluates its outputs with one generic
//!   function; [`Nlp`] evaluates it in `f64`, [`num_dual::Dual64`] and
//!   [`num_dual::HyperDual64`] and scatters the dense block derivatives into triplets.
//! - [`Nlp::jacobian_matrix`] and [`Nlp::hessian_matrix`] (or [`Nlp::jacobian_at`],
//!   [`Nlp::hessian_at`]) give the derivatives as [`sprs::CsMat`] matrices (CSC, every
//!   structural entry stored; the Hessian's lower triangle).
//! - [`check_derivatives`] compares the AD derivatives with central finite differences.
//! - [`NlpSolver`] is the backend interface that every NLP backend implements; results carry a
//!   backend-neutral [`SolveStatus`] and the backend's own [`BackendStatus`] (name, code), so
//!   this layer names no backend.
//! - [`multipliers_by_name`] carries a solution's multipliers to a neighbouring NLP (a warm
//!   start).
//! - [`export`] writes the Jacobian and Hessian at a point as Matrix Market files and the
//!   bounds and point as JSON, for experiments with other optimisation tools.
//! - [`hock_schittkowski`] is a robustness suite of Hock–Schittkowski problems with their
//!   literature optima, for comparing solver backends.

pub(crate) mod ad;
mod block;
mod derivative_check;
mod error;
mod evaluate;
pub mod export;
pub mod hock_schittkowski;
pub(crate) mod pattern;
mod problem;
mod solver;
mod sparse;
pub mod test_problems;
mod warm_start;

pub use block::Block;
pub use derivative_check::{check_derivatives, CheckError, DerivativeReport, WorstEntry};
pub use error::{EvalError, EvalKind, NlpBuildError};
pub use evaluate::Workspace;
pub use problem::{Group, Nlp, NlpBuilder};
pub use solver::{
    BackendStatus, CallbackTime, CancelToken, Control, Deadline, IterationRecord, Multipliers,
    NlpSolution, NlpSolver, NoMonitor, SolveError, SolveMonitor, SolveStatus, SolveTiming,
    StartPoint,
};
pub use warm_start::{multipliers_by_name, NamedMultipliers};
