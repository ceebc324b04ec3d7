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

/// Linear solver for the KKT systems. Debian's Ipopt 3.11 ships MUMPS; its HSL solvers fail at
/// run time (ma97 even exits the process), so none of them is offered, but MA27's slot is
/// filled with toppath's own factorisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub enum LinearSolver {
    /// MUMPS (sequential).
    #[default]
    Mumps,
    /// toppath's sparse LDLᵀ ([`crate::solvers::kkt::KktFactorization`]: AMD order with
    /// constraint rows after their variables, no pivoting, exact inertia, iterative
    /// refinement), registered as Ipopt's MA27 (`linear_solver ma27`, `linear_system_scaling
    /// none`). A pivot that this order cannot take is reported as a singular matrix, which
    /// Ipopt answers with more regularisation.
    Ldlt,
}

/// How Ipopt scales the NLP (option `nlp_scaling_method`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub enum NlpScaling {
    /// Scaling from the gradients at the start point (Ipopt's default).
    #[default]
    GradientBased,
    /// No scaling: the problem scales its rows and objective itself.
    None,
}

/// How MUMPS orders the KKT matrix (option `mumps_pivot_order`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub enum MumpsOrdering {
    /// MUMPS's automatic choice (`7`; AMD here). Ipopt's default.
    #[default]
    Automatic,
    /// SCOTCH's nested dissection (`3`), see [`IpoptOptions::with_nested_dissection`].
    NestedDissection,
}

/// MUMPS settings of the KKT factorisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct MumpsOptions {
    /// MUMPS's own matrix scaling (`mumps_scaling = 77`, `mumps_permuting_scaling = 7`);
    /// `false` sets both to 0. Default `true` (Ipopt's).
    pub matrix_scaling: bool,
    /// The ordering. Default [`MumpsOrdering::Automatic`].
    pub ordering: MumpsOrdering,
}

impl Default for MumpsOptions {
    fn default() -> Self {
        Self {
            matrix_scaling: true,
            ordering: MumpsOrdering::Automatic,
        }
    }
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
    /// `mu_min`, the smallest barrier parameter; `None` keeps Ipopt's 1e-11. Default `None`.
    pub mu_min: Option<f64>,
    /// `mehrotra_algorithm`: Mehrotra's predictor-corrector (for convex problems; it runs its
    /// own adaptive barrier update). Default `false`.
    pub mehrotra: bool,
    /// `nlp_scaling_method`. Default [`NlpScaling::GradientBased`].
    pub nlp_scaling: NlpScaling,
    /// `linear_solver`. Default [`LinearSolver::Mumps`].
    pub linear_solver: LinearSolver,
    /// MUMPS's scaling and ordering. Default [`MumpsOptions::default`] (Ipopt's).
    pub mumps: MumpsOptions,
    /// `min_refinement_steps`: iterative-refinement steps always taken after a KKT solve.
    /// Default 1 (Ipopt's).
    pub min_refinement_steps: usize,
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
            mu_min: None,
            mehrotra: false,
            nlp_scaling: NlpScaling::GradientBased,
            linear_solver: LinearSolver::Mumps,
            mumps: MumpsOptions::default(),
            min_refinement_steps: 1,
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
    "linear_system_scaling",
    "mu_min",
    "mehrotra_algorithm",
    "nlp_scaling_method",
    "mumps_scaling",
    "mumps_permuting_scaling",
    "mumps_pivot_order",
    "min_refinement_steps",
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

    /// Adds MUMPS settings for toppath's KKT systems, whose rows the transcriptions scale to
    /// O(1) themselves (measured with Debian's Ipopt 3.11 and MUMPS 5.5 on the project's
    /// 2-core machine, `examples/bench_free_space.rs`, `examples/bench_collision.rs`):
    ///
    /// - `mumps_scaling = 0`, `mumps_permuting_scaling = 0`: no matrix scaling by MUMPS; it
    ///   cost more than half of each free-space iteration at N = 1000, and the collision
    ///   problem's factorisation took twice as long with it;
    /// - `min_refinement_steps = 0`: no iterative-refinement back-solve when the first solve's
    ///   residual already meets `residual_ratio_max` (Ipopt still refines when it does not);
    ///   about a third of the back-solves.
    ///
    /// Deterministic: the same problem gives the same iterates bit for bit.
    pub fn with_lean_mumps(mut self) -> Self {
        self.min_refinement_steps = 0;
        self.mumps.matrix_scaling = false;
        self
    }

    /// Orders the KKT system with SCOTCH's nested dissection (`mumps_pivot_order = 3`)
    /// instead of MUMPS's automatic choice (AMD here). On banded systems AMD gives a chain of
    /// thousands of tiny fronts whose per-front overhead dominates MUMPS; SCOTCH's amalgamated
    /// blocks cut the free-space problem's time per iteration from 1.8 / 21.9 ms to 1.0 / 6.0 ms
    /// at N = 50 / 1000 (with [`IpoptOptions::with_lean_mumps`]).
    ///
    /// Not bit-reproducible in general: SCOTCH 7 orders with threads and its own random state,
    /// so the ordering, and with it the last bits of the iterates, can depend on the run and on
    /// the solves before it in the process. On the free-space problem (a band) the solutions
    /// were bit-identical over 18 solves at each of N = 50, 100, 500, 1000; on the collision
    /// problem they were not (`T` varied by 4e-16 relative and the two_robots all-nodes solve
    /// took 80 or 88 iterations), which is why [`crate::collision::CollisionSettings`] does not
    /// use it. Its threads spin-wait for each other: under valgrind run with `--fair-sched=yes`
    /// (the default scheduler starves them; a box_conveyor solve took minutes instead of 23 s).
    pub fn with_nested_dissection(mut self) -> Self {
        self.mumps.ordering = MumpsOrdering::NestedDissection;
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
        if let Some(mu) = self.mu_min {
            positive("mu_min", mu)?;
        }
        if self.min_refinement_steps > i32::MAX as usize {
            return Err(invalid(
                "min_refinement_steps",
                self.min_refinement_steps,
                "must fit in a 32-bit int",
            ));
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
                    LinearSolver::Ldlt => "ma27",
                }),
            ),
        ];
        if self.linear_solver == LinearSolver::Ldlt {
            // MC19 (Ipopt's default scaling with MA27) is an HSL routine that is not there.
            out.push(("linear_system_scaling".to_string(), s("none")));
        }
        if let Some(t) = self.max_cpu_seconds {
            out.push(("max_cpu_time".to_string(), Num(t)));
        }
        if let Some(mu) = self.mu_init {
            out.push(("mu_init".to_string(), Num(mu)));
        }
        out.extend(self.algorithm_options());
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

impl IpoptOptions {
    /// The options of the typed algorithm fields that differ from Ipopt's defaults (only those
    /// are passed, so that default options leave Ipopt untouched).
    fn algorithm_options(&self) -> Vec<(String, OptionValue)> {
        use OptionValue::{Int, Num, Str};
        let mut out = Vec::new();
        if self.nlp_scaling == NlpScaling::None {
            out.push(("nlp_scaling_method".to_string(), Str("none".to_string())));
        }
        if self.mehrotra {
            out.push(("mehrotra_algorithm".to_string(), Str("yes".to_string())));
        }
        if let Some(mu) = self.mu_min {
            out.push(("mu_min".to_string(), Num(mu)));
        }
        if self.min_refinement_steps != 1 {
            let steps = Int(self.min_refinement_steps as i32);
            out.push(("min_refinement_steps".to_string(), steps));
        }
        if !self.mumps.matrix_scaling {
            out.push(("mumps_scaling".to_string(), Int(0)));
            out.push(("mumps_permuting_scaling".to_string(), Int(0)));
        }
        if self.mumps.ordering == MumpsOrdering::NestedDissection {
            out.push(("mumps_pivot_order".to_string(), Int(3)));
        }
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
