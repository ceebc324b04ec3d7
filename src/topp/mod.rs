//! Free-space time-optimal path following: problem (5) of Debrouwere et al. (2013), the convex
//! problem of Verscheure et al. (2009).
//!
//! ```text
//! minimise    T = ∫₀¹ b(s)^(-1/2) ds
//! subject to  b' = 2a,  b ≥ 0,  b(0) = ṡ₀²,  b(1) = ṡ₁²
//!             τ_lo ≤ m(s) a + c(s) b + g(s) ≤ τ_hi           (torques)
//!             q'(s)² b ≤ q̇_max²                              (velocities)
//!             q̈_lo ≤ q'(s) a + q''(s) b ≤ q̈_hi               (accelerations, optional)
//!             ‖J(q) q'‖² b ≤ v_max²                           (frame speeds, optional)
//! ```
//!
//! Data flow, one way: [`FreeSpaceSettings`] (typed settings, the backend with its options) →
//! [`FreeSpaceProblem::new`], built once per robot: [`sample_path`] evaluates the path and its
//! projected dynamics on a [`Grid`], [`lower_limits`] lowers every limit to the canonical rows of
//! [`rows`] ([`IntervalRow`], [`LoweredLimits`]), and the admissibility checks reject impossible
//! points and boundary speeds ([`check_admissible`]) → [`FreeSpaceProblem::solve`] with the
//! backend → [`FreeSpaceSolution`]: the [`Timing`], the midpoint torques and the independent
//! [`check_trajectory`] at 1 kHz. [`Timing`] and [`MotionEvaluator`] evaluate the motion at any
//! time and export it ([`write_csv`]). [`solve_free_space`] runs it all.
//!
//! Backends of the same discretised problem (same grid, rows, bounds and checker), chosen by
//! [`FreeSpaceBackend`]: Ipopt on the NLP of [`build_free_space_nlp`] (see [`transcription`] for
//! the discretisation and why limits are enforced at three points per interval; any other
//! [`crate::nlp::NlpSolver`] through [`FreeSpaceProblem::solve_with`]), the native reachability
//! analysis ([`reachability`], no external solver), and the SOCP of Verscheure et al. with
//! Clarabel ([`socp`]).

mod braking;
mod check;
mod error;
mod feasibility;
mod free_space;
mod grid;
mod limits;
mod lowering;
pub mod presolve;
mod problem;
pub mod reachability;
pub mod rows;
mod samples;
mod sampling;
mod settings;
pub mod socp;
mod solution;
mod trajectory;
pub mod transcription;

pub use braking::{braking_profile, BrakingInfeasible};
pub use check::{
    check_times, check_trajectory, CheckReport, CheckSettings, ControllerTicks, WorstSample,
    MAX_KEPT_TICKS,
};
pub use error::ToppError;
pub use feasibility::{check_admissible, start_profile};
pub use free_space::{solve_free_space, solve_free_space_warm, solve_free_space_with};
pub use grid::Grid;
pub use limits::{CartesianSpeedLimit, Limits};
pub use lowering::lower_limits;
pub use problem::FreeSpaceProblem;
pub use reachability::{reachability_profile, GreedyOptimality, ReachabilityProfile};
pub use rows::{IntervalRow, LimitKind, LoweredLimits};
pub use samples::{PathSamples, PointSample};
pub use sampling::sample_path;
pub use settings::{FreeSpaceBackend, FreeSpaceSettings, GridSpec};
pub use socp::build_free_space_socp;
pub(crate) use solution::FreeSpaceMotion;
pub use solution::FreeSpaceSolution;
pub use trajectory::{
    controller_times, write_csv, write_csv_states, CsvWriteError, JointState, MotionEvaluator,
    PathState, Timing,
};
pub use transcription::{add_limit_rows, build_free_space_nlp, FreeSpaceNlp};
