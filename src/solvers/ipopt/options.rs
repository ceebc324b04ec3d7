//! Typed Ipopt options with documented defaults, and a checked escape hatch for the rest.

use std::path::PathBuf;

use crate::nlp::SolveError;

/// How the barrier parameter `μ` is updated (Ipopt option `mu_strategy`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub enum MuStrategy {
    /// Fiacco–McCormick monotone decrease (Ipopt's default).
    #[default]
    Monotone,
    /// Adaptive update (quality-function based); often fewer iterations on nonconvex problems.
    Adaptive,
}

/// Which Hessian Ipopt uses (Ipopt option `hessian_approximation`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub enum HessianMode {
    /// The exact Hessian of the Lagrangian from AD.
    #[default]
    Exact,
    /// Limited-memory quasi-Newton (L-BFGS); the Hessian callback is never called.
    LimitedMemory,
}

/// Linear solver for the KKT systems. Debian's Ipopt 3.11 ships MUMPS only (the HSL solvers
/// fail at run time, ma97 even exits the process), so that is the only choice offered.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub enum LinearSolver {
    /// MUMPS (sequential).
    #[default]
    Mumps,
}

/// A value for an option that has no typed field.
#[derive(Debug, Clone, PartialEq)]
pub enum OptionValue {
    /// A string option, e.g. `nlp_scaling_method = gradient-based`.
    Str(String),
    /// A numeric option.
    Num(f64),
    /// An integer option.
    Int(i32),
}

impl std::fmt::Display for OptionValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OptionValue::Str(s) => write!(f, "\"{s}\""),
            OptionValue::Num(v) => write!(f, "{v}"),
            OptionValue::Int(v) => write!(f, "{v}"),
        }
    }
}

/// Ipopt settings. Every field has Ipopt's meaning; the defaults are listed per field.
///
/// The solve is always silent unless `print_level > 0` (the banner is suppressed with
/// `sb = yes`), and `option_file_name` is set to an empty name so that a stray `ipopt.opt` in
/// the working directory cannot change a run.
#[derive(Debug, Clone, PartialEq)]
pub struct IpoptOptions {
    /// Convergence tolerance `tol` (relative, on the scaled KKT error). Default `1e-8`.
    pub tolerance: f64,
    /// `acceptable_tol`: tolerance of the "acceptable" stop. Default `1e-6`.
    pub acceptable_tolerance: f64,
    /// `max_iter`. Default 3000.
    pub max_iterations: usize,
    /// `max_cpu_time` in seconds; `None` for no limit (Ipopt's 1e6 s). Default `None`.
    pub max_cpu_seconds: Option<f64>,
    /// `print_level`, 0 (silent) to 12. Default 0.
    pub print_level: u8,
    /// `mu_strategy`. Default [`MuStrategy::Monotone`].
    pub mu_strategy: MuStrategy,
    /// `mu_init`, the initial barrier parameter; `None` keeps Ipopt's 0.1. Default `None`.
    pub mu_init: Option<f64>,
    /// `hessian_approximation`. Default [`HessianMode::Exact`].
    pub hessian: HessianMode,
    /// `warm_start_init_point`: start from the multipliers of the [`crate::nlp::StartPoint`]
    /// (they must be given). Default `false`.
    pub warm_start: bool,
    /// With `warm_start`: `warm_start_bound_push`, `warm_start_bound_frac`,
    /// `warm_start_mult_bound_push`, how far the start is pushed into the interior.
    /// Default `1e-9`.
    pub warm_start_push: f64,
    /// `bound_relax_factor`: Ipopt relaxes bounds by this factor; 0 keeps iterates inside the
    /// bounds exactly (useful when a function is undefined outside them, e.g. `√b` for `b < 0`).
    /// Default `1e-8` (Ipopt's).
    pub bound_relax_factor: f64,
    /// `linear_solver`. Default [`LinearSolver::Mumps`].
    pub linear_solver: LinearSolver,
    /// A file that receives Ipopt's log at `print_level` `max(print_level, 5)`. Default `None`.
    pub log_file: Option<PathBuf>,
    /// Escape hatch: Ipopt options without a typed field, passed in order after the typed ones.
    /// Ipopt checks name and value when the solve starts; a rejection is a
    /// [`SolveError::InvalidOption`] naming the option. Options that have a typed field are
    /// refused by [`IpoptOptions::validate`]. Default empty.
    pub extra: Vec<(String, OptionValue)>,
}

impl Default for IpoptOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-8,
            acceptable_tolerance: 1e-6,
            max_iterations: 3000,
            max_cpu_seconds: None,
            print_level: 0,
            mu_strategy: MuStrategy::Monotone,
            mu_init: None,
            hessian: HessianMode::Exact,
            warm_start: false,
            warm_start_push: 1e-9,
            bound_relax_factor: 1e-8,
            linear_solver: LinearSolver::Mumps,
            log_file: None,
            extra: Vec::new(),
        }
    }
}

/// Options the typed fields own: setting them through [`IpoptOptions::with_option`] would be
/// ambiguous, so it is refused.
const TYPED: &[&str] = &[
    "tol",
    "acceptable_tol",
    "max_iter",
    "max_cpu_time",
    "print_level",
    "mu_strategy",
    "mu_init",
    "hessian_approximation",
    "warm_start_init_point",
    "warm_start_bound_push",
    "warm_start_bound_frac",
    "warm_start_mult_bound_push",
    "bound_relax_factor",
    "linear_solver",
    "option_file_name",
    "sb",
];

impl IpoptOptions {
    /// Adds an Ipopt option that has no typed field (escape hatch). Ipopt checks name and
    /// value when the solve starts; a rejection is a [`SolveError::InvalidOption`].
    pub fn with_option(mut self, name: &str, value: OptionValue) -> Self {
        self.extra.push((name.to_string(), value));
        self
    }

    /// Checks the typed fields; Ipopt checks the rest when the solve starts.
    pub fn validate(&self) -> Result<(), SolveError> {
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(invalid(name, v, "must be a finite positive number"))
            }
        };
        positive("tol", self.tolerance)?;
        positive("acceptable_tol", self.acceptable_tolerance)?;
        positive("warm_start_bound_push", self.warm_start_push)?;
        if let Some(t) = self.max_cpu_seconds {
            positive("max_cpu_time", t)?;
        }
        if let Some(mu) = self.mu_init {
            positive("mu_init", mu)?;
        }
        if !(self.bound_relax_factor.is_finite() && self.bound_relax_factor >= 0.0) {
            return Err(invalid(
                "bound_relax_factor",
                self.bound_relax_factor,
                "must be >= 0",
            ));
        }
        if self.print_level > 12 {
            return Err(invalid(
                "print_level",
                self.print_level,
                "must be in 0..=12",
            ));
        }
        if self.max_iterations > i32::MAX as usize {
            return Err(invalid(
                "max_iter",
                self.max_iterations,
                "must fit in a 32-bit int",
            ));
        }
        for (name, value) in &self.extra {
            if TYPED.contains(&name.as_str()) {
                return Err(SolveError::InvalidOption {
                    name: name.clone(),
                    value: value.to_string(),
                    reason: "this option has a typed field in IpoptOptions (or is fixed by \
                             toppath); set that field instead"
                        .to_string(),
                });
            }
        }
        Ok(())
    }

    /// Every option as it is passed to Ipopt, typed fields first.
    pub(crate) fn to_ipopt(&self) -> Vec<(String, OptionValue)> {
        use OptionValue::{Int, Num, Str};
        let s = |v: &str| Str(v.to_string());
        let mut out = vec![
            ("sb".to_string(), s("yes")),
            ("option_file_name".to_string(), s("")),
            ("print_level".to_string(), Int(self.print_level as i32)),
            ("tol".to_string(), Num(self.tolerance)),
            ("acceptable_tol".to_string(), Num(self.acceptable_tolerance)),
            ("max_iter".to_string(), Int(self.max_iterations as i32)),
            (
                "mu_strategy".to_string(),
                s(match self.mu_strategy {
                    MuStrategy::Monotone => "monotone",
                    MuStrategy::Adaptive => "adaptive",
                }),
            ),
            (
                "hessian_approximation".to_string(),
                s(match self.hessian {
                    HessianMode::Exact => "exact",
                    HessianMode::LimitedMemory => "limited-memory",
                }),
            ),
            (
                "bound_relax_factor".to_string(),
                Num(self.bound_relax_factor),
            ),
            (
                "linear_solver".to_string(),
                s(match self.linear_solver {
                    LinearSolver::Mumps => "mumps",
                }),
            ),
        ];
        if let Some(t) = self.max_cpu_seconds {
            out.push(("max_cpu_time".to_string(), Num(t)));
        }
        if let Some(mu) = self.mu_init {
            out.push(("mu_init".to_string(), Num(mu)));
        }
        if self.warm_start {
            out.push(("warm_start_init_point".to_string(), s("yes")));
            for name in [
                "warm_start_bound_push",
                "warm_start_bound_frac",
                "warm_start_mult_bound_push",
            ] {
                out.push((name.to_string(), Num(self.warm_start_push)));
            }
        }
        out.extend(self.extra.iter().cloned());
        out
    }
}

fn invalid(name: &str, value: impl std::fmt::Display, reason: &str) -> SolveError {
    SolveError::InvalidOption {
        name: name.to_string(),
        value: value.to_string(),
        reason: reason.to_string(),
    }
}
