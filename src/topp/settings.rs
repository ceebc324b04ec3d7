//! Typed settings of the free-space problem (5): the grid, the boundary speeds, the checker and
//! the backend that solves it, with its own options (one enum for every backend).

use super::check::CheckSettings;
use super::error::ToppError;
use super::grid::Grid;
use crate::solvers::clarabel::ClarabelOptions;
use crate::solvers::ipopt::{IpoptOptions, MuStrategy, NlpScaling};

/// How the path parameter is discretised.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub enum GridSpec {
    /// `N` equal intervals.
    Uniform(usize),
    /// Given nodes from 0 to 1, strictly increasing.
    Nodes(Vec<f64>),
}

impl GridSpec {
    /// The grid this specification describes.
    ///
    /// # Errors
    /// [`ToppError::InvalidSetting`] for no interval or nodes that are not increasing from 0 to 1.
    pub fn build(&self) -> Result<Grid, ToppError> {
        match self {
            GridSpec::Uniform(n) => Grid::uniform(*n),
            GridSpec::Nodes(nodes) => Grid::from_nodes(nodes.clone()),
        }
    }

    /// The number of intervals `N` (0 for an empty node list, which [`GridSpec::build`] rejects).
    pub fn intervals(&self) -> usize {
        match self {
            GridSpec::Uniform(n) => *n,
            GridSpec::Nodes(nodes) => nodes.len().saturating_sub(1),
        }
    }
}

/// Which solver runs problem (5), with its options. Every backend sees the same grid, rows,
/// bounds and boundary speeds ([`super::FreeSpaceProblem`]) and is judged by the same checker,
/// so their `T` can be compared on one grid.
#[derive(Debug, Clone, PartialEq)]
pub enum FreeSpaceBackend {
    /// Ipopt on the NLP of [`super::build_free_space_nlp`] (default options:
    /// [`FreeSpaceBackend::default_ipopt`]).
    Ipopt(IpoptOptions),
    /// Clarabel on the SOCP of [`super::socp`].
    Clarabel(ClarabelOptions),
    /// The native reachability analysis of [`super::reachability`]; no external solver and no
    /// options (two passes, not an iterative method).
    Reachability,
    /// The reachability analysis where it certifies its profile optimal for the discretised
    /// problem ([`crate::nlp::SolveStatus::Optimal`]), else Ipopt with these options: the exact
    /// answer without a solver where the greedy profile is provably optimal (every
    /// time-optimal problem (5) of box_conveyor and two_robots), the reference solver where it
    /// is not (e.g. midpoint speed rows of curved paths).
    ReachabilityThenIpopt(IpoptOptions),
}

impl FreeSpaceBackend {
    /// A short name for tables and messages: `ipopt`, `clarabel`, `reachability`.
    pub fn name(&self) -> &'static str {
        match self {
            FreeSpaceBackend::Ipopt(_) => "ipopt",
            FreeSpaceBackend::Clarabel(_) => "clarabel",
            FreeSpaceBackend::Reachability => "reachability",
            FreeSpaceBackend::ReachabilityThenIpopt(_) => "reachability_then_ipopt",
        }
    }

    /// Ipopt with [`FreeSpaceBackend::default_ipopt`].
    pub fn ipopt() -> Self {
        FreeSpaceBackend::Ipopt(Self::default_ipopt())
    }

    /// Ipopt options tuned for problem (5), which is convex: Mehrotra's predictor-corrector
    /// (8–10 iterations for N = 50…1000 instead of 14–21), `tol = 1e-9`,
    /// `bound_relax_factor = 0` (iterates stay inside `b ≥ 0`), adaptive barrier update, no
    /// automatic NLP scaling (the transcription scales rows and objective itself; Ipopt's
    /// gradient-based scaling made it stop 7e-6 short of the optimum at N = 1000), and MUMPS
    /// tuned for banded systems ([`IpoptOptions::with_lean_mumps`],
    /// [`IpoptOptions::with_nested_dissection`]: no matrix scaling, no unneeded refinement,
    /// nested-dissection ordering; 3.5x faster per iteration at N = 1000, measured with
    /// `examples/bench_free_space.rs`).
    pub fn default_ipopt() -> IpoptOptions {
        IpoptOptions {
            tolerance: 1e-9,
            bound_relax_factor: 0.0,
            mu_strategy: MuStrategy::Adaptive,
            nlp_scaling: NlpScaling::None,
            mehrotra: true,
            ..IpoptOptions::default()
        }
        .with_lean_mumps()
        .with_nested_dissection()
    }

    /// The Ipopt options, when this backend is (or falls back to) Ipopt.
    pub fn ipopt_options(&self) -> Option<&IpoptOptions> {
        match self {
            FreeSpaceBackend::Ipopt(options) | FreeSpaceBackend::ReachabilityThenIpopt(options) => {
                Some(options)
            }
            _ => None,
        }
    }

    /// The Ipopt options to change, when this backend is (or falls back to) Ipopt.
    pub fn ipopt_options_mut(&mut self) -> Option<&mut IpoptOptions> {
        match self {
            FreeSpaceBackend::Ipopt(options) | FreeSpaceBackend::ReachabilityThenIpopt(options) => {
                Some(options)
            }
            _ => None,
        }
    }
}

/// Settings of the free-space problem. Every field documents its default.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeSpaceSettings {
    /// The grid. Default `GridSpec::Uniform(100)`.
    pub grid: GridSpec,
    /// Path speed `ṡ` at `s = 0` (1/s). Default 0 (start at rest).
    pub start_speed: f64,
    /// Path speed `ṡ` at `s = 1` (1/s). Default 0 (end at rest).
    pub end_speed: f64,
    /// The solver and its options. Default [`FreeSpaceBackend::ipopt`].
    pub backend: FreeSpaceBackend,
    /// The checker's sampling. Default 1 kHz and 10 samples per interval.
    pub check: CheckSettings,
    /// Largest relative limit violation the checker accepts for a certified motion.
    /// Default `1e-4`.
    pub tolerance: f64,
}

impl FreeSpaceSettings {
    /// `N` uniform intervals, other fields default.
    pub fn with_intervals(intervals: usize) -> Self {
        Self {
            grid: GridSpec::Uniform(intervals),
            ..Self::default()
        }
    }

    /// The same settings solved by `backend`.
    pub fn with_backend(self, backend: FreeSpaceBackend) -> Self {
        Self { backend, ..self }
    }

    /// Checks the values that no type rules out (the grid is checked when it is built, the
    /// boundary speeds against the limits by [`super::FreeSpaceProblem::new`]).
    ///
    /// # Errors
    /// [`ToppError::InvalidSetting`] naming the field.
    pub fn validate(&self) -> Result<(), ToppError> {
        let invalid = |field: &str, reason: String| ToppError::InvalidSetting {
            field: field.to_string(),
            reason,
        };
        if !(self.tolerance.is_finite() && self.tolerance >= 0.0) {
            return Err(invalid(
                "tolerance",
                format!("{} must be a number >= 0", self.tolerance),
            ));
        }
        Ok(())
    }
}

impl Default for FreeSpaceSettings {
    fn default() -> Self {
        Self {
            grid: GridSpec::Uniform(100),
            start_speed: 0.0,
            end_speed: 0.0,
            backend: FreeSpaceBackend::ipopt(),
            check: CheckSettings::default(),
            tolerance: 1e-4,
        }
    }
}
