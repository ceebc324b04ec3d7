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
//! Data flow: [`sample_path`] evaluates the path and its projected dynamics on a [`Grid`];
//! [`lower_limits`] lowers every limit to the canonical rows of [`IntervalRow`];
//! [`check_admissible`] rejects impossible points and boundary speeds before solving;
//! [`build_free_space_nlp`] transcribes (see [`transcription`] for the discretisation and why
//! limits are enforced at three points per interval); [`solve_free_space`] runs it all and the
//! independent [`check_trajectory`] measures the motion at 1 kHz; [`Timing`] and
//! [`MotionEvaluator`] evaluate the motion at any time and export it ([`write_csv`]).
//!
//! Backends of the same discretised problem (same grid, rows, bounds and checker):
//! [`solve_free_space`] (Ipopt, the NLP above), [`solve_free_space_reachability`] (native
//! reachability analysis, no external solver, [`reachability`]), [`solve_free_space_socp`]
//! (the SOCP of Verscheure et al. with Clarabel, [`socp`]); [`solve_free_space_by`] picks one by
//! [`FreeSpaceBackend`].

mod backends;
mod check;
mod error;
mod feasibility;
mod free_space;
mod grid;
mod limits;
mod pipeline;
pub mod presolve;
pub mod reachability;
mod samples;
mod sampling;
pub mod socp;
mod trajectory;
pub mod transcription;

pub use backends::{solve_free_space_by, solve_free_space_warm, FreeSpaceBackend};
pub use check::{check_times, check_trajectory, CheckReport, CheckSettings, WorstSample};
pub use error::ToppError;
pub(crate) use feasibility::check_admissible_named;
pub use feasibility::{check_admissible, start_profile};
pub use free_space::{
    solve_free_space, solve_free_space_with, FreeSpaceSettings, FreeSpaceSolution, GridSpec,
};
pub use grid::Grid;
pub use limits::{CartesianSpeedLimit, Limits};
pub use reachability::{
    reachability_profile, solve_free_space_reachability, GreedyOptimality, ReachabilityProfile,
};
pub use samples::{PathSamples, PointSample};
pub use sampling::sample_path;
pub use socp::{build_free_space_socp, solve_free_space_socp};
pub use trajectory::{
    controller_times, write_csv, CsvWriteError, JointState, MotionEvaluator, PathState, Timing,
};
pub use transcription::{
    add_limit_rows, build_free_space_nlp, lower_limits, FreeSpaceNlp, IntervalRow, LimitKind,
    LoweredLimits,
};
