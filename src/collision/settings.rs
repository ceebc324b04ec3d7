//! Typed settings of the collision-avoidance problem (13) and of Algorithm I, with their
//! documented defaults and one validation.

use crate::nlp::{NlpSolver, SolveError};
use crate::solvers::fallback::Fallback;
use crate::solvers::interior_point::{InteriorPointOptions, InteriorPointSolver};
use crate::solvers::ipopt::{IpoptOptions, IpoptSolver, LinearSolver, MuStrategy};
use crate::topp::{FreeSpaceBackend, FreeSpaceSettings, GridSpec};

use super::error::CollisionError;
use super::work::WorkLimit;

/// The solver of the collision problem (13), with its options.
#[derive(Debug, Clone, PartialEq)]
pub enum CollisionBackend {
    /// Ipopt on the NLP of [`super::transcription`] (default options:
    /// [`CollisionBackend::default_ipopt`]).
    Ipopt(IpoptOptions),
    /// toppath's native interior-point method
    /// ([`crate::solvers::interior_point::InteriorPointSolver`]; default options:
    /// [`CollisionBackend::default_native`]).
    Native(InteriorPointOptions),
    /// The native method, and Ipopt from the same start for each solve it ends without a
    /// solution ([`crate::solvers::fallback::Fallback`]; each round's report names the
    /// backend that produced its solution).
    NativeThenIpopt(InteriorPointOptions, IpoptOptions),
}

impl CollisionBackend {
    /// Ipopt with [`CollisionBackend::default_ipopt`].
    pub fn ipopt() -> Self {
        CollisionBackend::Ipopt(Self::default_ipopt())
    }

    /// The native solver with [`CollisionBackend::default_native`].
    pub fn native() -> Self {
        CollisionBackend::Native(Self::default_native())
    }

    /// The native method with Ipopt as its fallback, both with their defaults.
    pub fn native_then_ipopt() -> Self {
        CollisionBackend::NativeThenIpopt(Self::default_native(), Self::default_ipopt())
    }

    /// A short name for tables and messages.
    pub fn name(&self) -> &'static str {
        match self {
            CollisionBackend::Ipopt(_) => "ipopt",
            CollisionBackend::Native(_) => "native",
            CollisionBackend::NativeThenIpopt(..) => "native_then_ipopt",
        }
    }

    /// The solver, its options checked.
    ///
    /// # Errors
    /// [`SolveError::InvalidOption`] for an invalid option.
    pub fn solver(&self) -> Result<Box<dyn NlpSolver>, SolveError> {
        Ok(match self {
            CollisionBackend::Ipopt(options) => Box::new(IpoptSolver::new(options.clone())?),
            CollisionBackend::Native(options) => {
                Box::new(InteriorPointSolver::new(options.clone())?)
            }
            CollisionBackend::NativeThenIpopt(native, ipopt) => Box::new(Fallback::new(
                Box::new(InteriorPointSolver::new(native.clone())?),
                Box::new(IpoptSolver::new(ipopt.clone())?),
                "native, then Ipopt",
            )),
        })
    }

    /// The Ipopt options, when this backend is Ipopt.
    pub fn ipopt_options(&self) -> Option<&IpoptOptions> {
        match self {
            CollisionBackend::Ipopt(options) | CollisionBackend::NativeThenIpopt(_, options) => {
                Some(options)
            }
            CollisionBackend::Native(_) => None,
        }
    }

    /// The Ipopt options to change, when this backend is Ipopt.
    pub fn ipopt_options_mut(&mut self) -> Option<&mut IpoptOptions> {
        match self {
            CollisionBackend::Ipopt(options) | CollisionBackend::NativeThenIpopt(_, options) => {
                Some(options)
            }
            CollisionBackend::Native(_) => None,
        }
    }

    /// The iteration limit of one solve (for the work estimate).
    pub fn max_iterations(&self) -> usize {
        match self {
            CollisionBackend::Ipopt(options) => options.max_iterations,
            CollisionBackend::Native(options) => options.max_iterations,
            // each solver stops at its own limit; the larger is the limit of a solve
            CollisionBackend::NativeThenIpopt(native, ipopt) => {
                native.max_iterations.max(ipopt.max_iterations)
            }
        }
    }

    /// Sets the iteration limit of one solve.
    pub fn set_max_iterations(&mut self, max_iterations: usize) {
        match self {
            CollisionBackend::Ipopt(options) => options.max_iterations = max_iterations,
            CollisionBackend::Native(options) => options.max_iterations = max_iterations,
            CollisionBackend::NativeThenIpopt(native, ipopt) => {
                native.max_iterations = max_iterations;
                ipopt.max_iterations = max_iterations;
            }
        }
    }

    /// The convergence tolerance.
    pub fn tolerance(&self) -> f64 {
        match self {
            CollisionBackend::Ipopt(options) => options.tolerance,
            CollisionBackend::Native(options) | CollisionBackend::NativeThenIpopt(options, _) => {
                options.tolerance
            }
        }
    }

    /// Sets the convergence tolerance.
    pub fn set_tolerance(&mut self, tolerance: f64) {
        match self {
            CollisionBackend::Ipopt(options) => options.tolerance = tolerance,
            CollisionBackend::Native(options) => options.tolerance = tolerance,
            CollisionBackend::NativeThenIpopt(native, ipopt) => {
                native.tolerance = tolerance;
                ipopt.tolerance = tolerance;
            }
        }
    }

    /// Sets the time limit of one solve (s): Ipopt's CPU time, the native solver's wall time.
    pub fn set_max_seconds(&mut self, seconds: f64) {
        match self {
            CollisionBackend::Ipopt(options) => options.max_cpu_seconds = Some(seconds),
            CollisionBackend::Native(options) => options.max_seconds = Some(seconds),
            CollisionBackend::NativeThenIpopt(native, ipopt) => {
                native.max_seconds = Some(seconds);
                ipopt.max_cpu_seconds = Some(seconds);
            }
        }
    }

    /// Native options for problem (13): tolerance 1e-8 as Ipopt's, 1000 iterations at most.
    pub fn default_native() -> InteriorPointOptions {
        InteriorPointOptions {
            tolerance: 1e-8,
            max_iterations: 1000,
            mu_min: 1e-9,
            ..InteriorPointOptions::default()
        }
    }

    /// Ipopt options for problem (13): `tol = 1e-8`, `bound_relax_factor = 0` (e ≥ 0 kept
    /// exactly; DESIGN.md §4), adaptive barrier, 1000 iterations at most, and MUMPS without
    /// its own scaling or unneeded refinement ([`IpoptOptions::with_lean_mumps`]), but with its
    /// deterministic ordering: SCOTCH's ([`IpoptOptions::with_nested_dissection`]) would be
    /// about 1.7x faster per iteration here but makes iterates and iteration counts depend on
    /// the run. `mu_min = 1e-9`, a tenth of `tol`, instead of Ipopt's 1e-11: the adaptive
    /// barrier update otherwise drops to 1e-11 while the dual infeasibility of the degenerate
    /// dual variables still stalls near 1e-3 (box_conveyor `γ_t = 1`: 82 → 66 iterations;
    /// two_robots with intervals 74 / 69 → 70 / 68 for the two priorities).
    ///
    /// The Newton systems go to toppath's sparse LDLᵀ in MA27's slot
    /// ([`LinearSolver::Ldlt`]), not MUMPS: the same iterates (same iteration counts and T to
    /// 1e-9 on box_conveyor, two_robots and the 240 cases of the avoidance suite, every
    /// outcome the same), 2-3x less time per iteration (BENCHMARKS.md §12). MUMPS stays one
    /// field away (`linear_solver: LinearSolver::Mumps`; its lean options are kept for it).
    pub fn default_ipopt() -> IpoptOptions {
        IpoptOptions {
            tolerance: 1e-8,
            bound_relax_factor: 0.0,
            mu_strategy: MuStrategy::Adaptive,
            max_iterations: 1000,
            mu_min: Some(1e-9),
            linear_solver: LinearSolver::Ldlt,
            ..IpoptOptions::default()
        }
        .with_lean_mumps()
    }
}

/// The start of the first collision solve.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum CollisionStart {
    /// The free-space timing slowed down uniformly (bisected to within 5 %) until the fine
    /// check finds every pair clear: a collision-free, dual-feasible start (Algorithm I).
    ClearedFreeSpace,
    /// A cold start at this constant path speed `ṡ` (1/s), capped by the speed bounds, with
    /// the boundary speeds kept; as in the paper's box experiment (`b = 0.78`). Duals start
    /// from a separating plane where the pair is apart at that timing, at zero elsewhere.
    ConstantSpeed(f64),
}

/// Settings of the collision-avoidance problem. Every field documents its default.
#[derive(Debug, Clone, PartialEq)]
pub struct CollisionSettings {
    /// The free-space problem (5) on the same grid: the grid (default 50 uniform intervals),
    /// the boundary speeds (default 0, rest to rest), the fine time grid of certification and
    /// limit checks (default 1 kHz, 10 per interval), the limit tolerance (default 1e-4) and the
    /// backend of Algorithm I's free-space step (default [`FreeSpaceBackend::Reachability`],
    /// the native solver: same `T` as Ipopt to 1e-10 on these grids, 0.02 ms instead of 8 ms at
    /// N = 50, `BENCHMARKS.md`).
    pub free_space: FreeSpaceSettings,
    /// Weight `γ_t` of the cumulative time. Default 0.
    pub gamma_t: f64,
    /// Weight `γ_E` of the energy. Default 0.
    pub gamma_e: f64,
    /// Use collision intervals (Algorithm I); `false` constrains every pair at every node.
    /// Default `true`.
    pub use_intervals: bool,
    /// Coarse grid of the interval search (intervals in `s`). Default 10.
    pub coarse_intervals: usize,
    /// A pair is critical at a coarse `s` where the robot body there comes closer than
    /// `ε + margin` (m) to the obstacle at any time the motion may pass `s`: between the
    /// free-space and the collision-free start timings, widened by a tenth of the start
    /// duration. Default 0.05 (two_robots: 88 of 204 (pair, node)s constrained instead of 124
    /// with 0.1, and fewer iterations than constraining every node for both priorities; a
    /// pair that comes closer elsewhere is added by certification).
    pub interval_margin: f64,
    /// Certification tolerance: a motion is certified when every pair keeps `ε − tolerance`
    /// (m) on the fine time grid. Default 1e-4.
    pub clearance_tolerance: f64,
    /// Largest number of solve–certify rounds. Default 8.
    pub max_rounds: usize,
    /// Grid independence: on a grid of more than twice this many intervals, Algorithm I first
    /// solves on this many uniform intervals (when the fine grid does not hold their nodes, on
    /// the nearest number from a third of it whose nodes it holds, if there is one: 40 for a
    /// fine grid of 120; else on the fine nodes nearest to theirs) and starts the fine rounds
    /// from the certified coarse motion
    /// (`src/collision/coarse.rs`); `None` solves on the fine grid alone. Default `Some(50)`.
    pub coarse_grid: Option<usize>,
    /// The timing the first collision solve starts from. Default
    /// [`CollisionStart::ClearedFreeSpace`].
    pub start: CollisionStart,
    /// The solver of the collision solves. Default [`CollisionBackend::native_then_ipopt`]: the
    /// native interior-point method, measured faster than Ipopt on every benchmark case with
    /// the same `T` to 1e-6 (box_conveyor Table I row 1: 21 against 38 ms for the whole
    /// `solve_collision` call with Ipopt on toppath's LDLᵀ, two_robots B: 67 against 127 ms;
    /// the seeded suite: the same 195 of 240 cases certified; BENCHMARKS.md §23), and Ipopt
    /// from the same start for any solve it
    /// ends without a solution (a different implementation of the same algorithm: where the
    /// native method's restoration fails, Ipopt's may not).
    pub backend: CollisionBackend,
    /// The most work a collision solve may take: a problem estimated above it is refused
    /// before it is built ([`super::WorkEstimate`], [`CollisionError::TooMuchWork`]). Default
    /// [`WorkLimit::default`] (600 s, 4 GiB).
    pub work_limit: WorkLimit,
}

impl Default for CollisionSettings {
    fn default() -> Self {
        Self {
            free_space: FreeSpaceSettings {
                grid: GridSpec::Uniform(50),
                backend: FreeSpaceBackend::Reachability,
                ..FreeSpaceSettings::default()
            },
            gamma_t: 0.0,
            gamma_e: 0.0,
            use_intervals: true,
            coarse_intervals: 10,
            interval_margin: 0.05,
            clearance_tolerance: 1e-4,
            max_rounds: 8,
            coarse_grid: Some(50),
            start: CollisionStart::ClearedFreeSpace,
            backend: CollisionBackend::native_then_ipopt(),
            work_limit: WorkLimit::default(),
        }
    }
}

impl CollisionSettings {
    /// `N` uniform intervals, other fields default.
    pub fn with_intervals(intervals: usize) -> Self {
        let mut settings = Self::default();
        settings.free_space.grid = GridSpec::Uniform(intervals);
        settings
    }

    /// Checks every value no type rules out, once, at the entry of a collision solve.
    ///
    /// # Errors
    /// [`CollisionError::InvalidSetting`] naming the field.
    pub fn validate(&self) -> Result<(), CollisionError> {
        let bad = |field: &str, reason: String| {
            Err(CollisionError::InvalidSetting {
                field: field.to_string(),
                reason,
            })
        };
        self.free_space.validate()?;
        for (field, v) in [("gamma_t", self.gamma_t), ("gamma_e", self.gamma_e)] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(field, format!("{v} must be a finite weight >= 0"));
            }
        }
        if self.coarse_intervals < 1 {
            return bad("coarse_intervals", "must be at least 1".to_string());
        }
        for (field, v) in [
            ("interval_margin", self.interval_margin),
            ("clearance_tolerance", self.clearance_tolerance),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(field, format!("{v} must be a distance >= 0 m"));
            }
        }
        if let CollisionStart::ConstantSpeed(sdot) = self.start {
            if !(sdot.is_finite() && sdot > 0.0) {
                return bad(
                    "start",
                    format!("constant start speed {sdot} must be a finite path speed > 0 (1/s)"),
                );
            }
        }
        if self.max_rounds < 1 {
            return bad("max_rounds", "must be at least 1".to_string());
        }
        if self.coarse_grid.is_some_and(|n| n < 2) {
            return bad("coarse_grid", "must be at least 2 intervals".to_string());
        }
        let WorkLimit {
            max_seconds,
            max_memory_bytes,
        } = self.work_limit;
        if !(max_seconds > 0.0 && max_memory_bytes > 0.0) {
            return bad(
                "work_limit",
                format!(
                    "{max_seconds} s and {max_memory_bytes} bytes must both be > 0 (infinity for \
                     no limit)"
                ),
            );
        }
        Ok(())
    }
}
