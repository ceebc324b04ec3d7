//! Validated setters of a scenario's problem and solver settings, and the one check per
//! quantity that both the resolver (values from the file, errors at their file:line) and the
//! setters (values from a caller, [`ScenarioError::InvalidValue`]) use.

use super::{Scenario, ScenarioError};
use crate::collision::{CollisionBackend, CollisionSettings};
use crate::solvers::ipopt::IpoptOptions;
use crate::topp::{FreeSpaceBackend, FreeSpaceSettings, GridSpec};

/// A setting of a validated [`Scenario`] that can be changed after reading it; each is one
/// field of the scenario file (its [`ScenarioSetting::field`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum ScenarioSetting {
    /// `problem.intervals`: the number of path intervals `N`, 2 to 100000.
    Intervals,
    /// `problem.eps`: the default minimal distance of every body–obstacle pair (m, >= 0).
    Eps,
    /// `problem.gamma_t`: the weight of the cumulative time (>= 0).
    GammaT,
    /// `problem.gamma_e`: the weight of the energy (>= 0).
    GammaE,
    /// `solver.max_iterations`: Ipopt's iteration limit, 1 to 1000000.
    MaxIterations,
    /// `solver.print_level`: Ipopt's print level, 0 (silent) to 12.
    PrintLevel,
}

impl ScenarioSetting {
    /// The field path of the setting in the scenario file, e.g. `problem.intervals`.
    pub fn field(self) -> &'static str {
        match self {
            ScenarioSetting::Intervals => "problem.intervals",
            ScenarioSetting::Eps => "problem.eps",
            ScenarioSetting::GammaT => "problem.gamma_t",
            ScenarioSetting::GammaE => "problem.gamma_e",
            ScenarioSetting::MaxIterations => "solver.max_iterations",
            ScenarioSetting::PrintLevel => "solver.print_level",
        }
    }
}

impl std::fmt::Display for ScenarioSetting {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.field())
    }
}

/// The checks of the settings: the value to store, or why it is refused (the message the
/// error gives after the field). Integers are taken as `i128` so that both the file's `i64`
/// and a caller's `usize` are checked without a conversion that could wrap.
pub(crate) mod check {
    /// Largest number of path intervals `N`.
    pub const MAX_INTERVALS: i128 = 100_000;
    /// Largest Ipopt iteration limit.
    pub const MAX_ITERATIONS: i128 = 1_000_000;
    /// Largest Ipopt print level.
    pub const MAX_PRINT_LEVEL: i128 = 12;

    /// `v` (a `what`, e.g. "tolerance") must be finite and > 0.
    pub fn positive(v: f64, what: &str) -> Result<f64, String> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(format!("{what} {v} must be a finite number > 0"))
        }
    }

    /// `v` (a `what`, e.g. "margin") must be finite and >= 0.
    pub fn non_negative(v: f64, what: &str) -> Result<f64, String> {
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(format!("{what} {v} must be a finite number >= 0"))
        }
    }

    /// `problem.intervals`: 2 to [`MAX_INTERVALS`].
    pub fn intervals(n: i128) -> Result<usize, String> {
        if n < 2 {
            return Err(format!("N = {n}: at least 2 path intervals are needed"));
        }
        if n > MAX_INTERVALS {
            return Err(format!("N = {n} is too large (at most {MAX_INTERVALS})"));
        }
        Ok(n as usize)
    }

    /// `problem.eps` (m): finite, >= 0.
    pub fn eps(v: f64) -> Result<f64, String> {
        non_negative(v, "eps")
    }

    /// `problem.gamma_t`, `problem.gamma_e`: finite, >= 0.
    pub fn weight(v: f64) -> Result<f64, String> {
        non_negative(v, "weight")
    }

    /// `solver.max_iterations`: 1 to [`MAX_ITERATIONS`].
    pub fn max_iterations(m: i128) -> Result<usize, String> {
        if (1..=MAX_ITERATIONS).contains(&m) {
            Ok(m as usize)
        } else {
            Err(format!("{m} must be between 1 and {MAX_ITERATIONS}"))
        }
    }

    /// `solver.print_level`: 0 to [`MAX_PRINT_LEVEL`].
    pub fn print_level(l: i128) -> Result<u8, String> {
        if (0..=MAX_PRINT_LEVEL).contains(&l) {
            Ok(l as u8)
        } else {
            Err(format!("{l} must be between 0 and {MAX_PRINT_LEVEL}"))
        }
    }
}

/// The value of `setting` checked, or the caller's error naming it.
fn checked<T>(
    setting: ScenarioSetting,
    value: impl std::fmt::Display,
    result: Result<T, String>,
) -> Result<T, ScenarioError> {
    result.map_err(|reason| ScenarioError::InvalidValue {
        setting,
        value: value.to_string(),
        reason,
    })
}

/// Setters of the settings a caller may change after reading the file (the C API's options,
/// the CLI's `--verbose`). Each checks its value with the check the file's value gets, and
/// sets what resolving the file with that value would have set; on error nothing changes.
impl Scenario {
    /// Sets the number of path intervals `N` (2 to 100000; the file's `problem.intervals`) of
    /// the collision and free-space solves.
    ///
    /// # Errors
    /// [`ScenarioError::InvalidValue`] for [`ScenarioSetting::Intervals`].
    pub fn set_intervals(&mut self, intervals: usize) -> Result<(), ScenarioError> {
        let setting = ScenarioSetting::Intervals;
        let n = checked(setting, intervals, check::intervals(intervals as i128))?;
        self.collision.free_space.grid = GridSpec::Uniform(n);
        self.free_space.grid = GridSpec::Uniform(n);
        Ok(())
    }

    /// Sets the default minimal distance `eps` (m, >= 0; the file's `problem.eps`) of every
    /// body–obstacle pair; pairs listed in `problem.pairs` keep their own.
    ///
    /// # Errors
    /// [`ScenarioError::InvalidValue`] for [`ScenarioSetting::Eps`].
    pub fn set_eps(&mut self, eps: f64) -> Result<(), ScenarioError> {
        self.eps = checked(ScenarioSetting::Eps, eps, check::eps(eps))?;
        Ok(())
    }

    /// Sets the weight `gamma_t` (>= 0; the file's `problem.gamma_t`) of the cumulative time
    /// in the collision objective.
    ///
    /// # Errors
    /// [`ScenarioError::InvalidValue`] for [`ScenarioSetting::GammaT`].
    pub fn set_gamma_t(&mut self, gamma_t: f64) -> Result<(), ScenarioError> {
        self.collision.gamma_t = checked(ScenarioSetting::GammaT, gamma_t, check::weight(gamma_t))?;
        Ok(())
    }

    /// Sets the weight `gamma_e` (>= 0; the file's `problem.gamma_e`) of the energy in the
    /// collision objective.
    ///
    /// # Errors
    /// [`ScenarioError::InvalidValue`] for [`ScenarioSetting::GammaE`].
    pub fn set_gamma_e(&mut self, gamma_e: f64) -> Result<(), ScenarioError> {
        self.collision.gamma_e = checked(ScenarioSetting::GammaE, gamma_e, check::weight(gamma_e))?;
        Ok(())
    }

    /// Sets Ipopt's iteration limit `max_iter` (1 to 1000000; the file's
    /// `solver.max_iterations`) of every solve.
    ///
    /// # Errors
    /// [`ScenarioError::InvalidValue`] for [`ScenarioSetting::MaxIterations`].
    pub fn set_max_iterations(&mut self, max_iterations: usize) -> Result<(), ScenarioError> {
        let setting = ScenarioSetting::MaxIterations;
        let m = checked(
            setting,
            max_iterations,
            check::max_iterations(max_iterations as i128),
        )?;
        for options in ipopt_options(&mut self.collision, &mut self.free_space) {
            options.max_iterations = m;
        }
        self.collision.backend.set_max_iterations(m);
        Ok(())
    }

    /// Sets the solver of the collision problems (13) (the file's `solver.backend`), keeping
    /// the scenario's iteration limit, tolerance and time limit, and, where both the old and
    /// the new backend run Ipopt, the file's Ipopt linear solver and print level. The
    /// free-space problems (5) of the robots without pairs follow it
    /// ([`free_space_backend_for`]; [`Scenario::set_free_space_backend`] sets another one).
    pub fn set_collision_backend(&mut self, mut backend: CollisionBackend) {
        let options = self
            .free_space
            .backend
            .ipopt_options()
            .cloned()
            .unwrap_or_else(FreeSpaceBackend::default_ipopt);
        self.free_space.backend = free_space_backend_for(&backend, options);
        let old = &self.collision.backend;
        backend.set_max_iterations(old.max_iterations());
        backend.set_tolerance(old.tolerance());
        backend.set_max_seconds(self.collision.work_limit.max_seconds);
        if let (Some(kept), Some(options)) = (old.ipopt_options(), backend.ipopt_options_mut()) {
            options.linear_solver = kept.linear_solver;
            options.print_level = kept.print_level;
        }
        self.collision.backend = backend;
    }

    /// Sets the backend of the free-space problems (5) of the robots without collision pairs
    /// (default: the one that goes with the collision backend, [`free_space_backend_for`], with
    /// the file's `[solver]` options for Ipopt); Algorithm I's own free-space step is
    /// native either way, and problem (13) goes to the collision backend
    /// ([`Scenario::set_collision_backend`]). Every backend solves the same discretised problem
    /// (README, "Three backends").
    pub fn set_free_space_backend(&mut self, backend: FreeSpaceBackend) {
        self.free_space.backend = backend;
    }

    /// Sets Ipopt's `print_level` (0 silent to 12, e.g. 5 for the CLI's `--verbose`; the
    /// file's `solver.print_level`) of every solve. Ipopt's log goes to standard output.
    ///
    /// # Errors
    /// [`ScenarioError::InvalidValue`] for [`ScenarioSetting::PrintLevel`].
    pub fn set_print_level(&mut self, level: i64) -> Result<(), ScenarioError> {
        let setting = ScenarioSetting::PrintLevel;
        let level = checked(setting, level, check::print_level(level.into()))?;
        for options in ipopt_options(&mut self.collision, &mut self.free_space) {
            options.print_level = level;
        }
        Ok(())
    }
}

/// The Ipopt options of every solve a scenario runs: the collision solves and, when they use
/// Ipopt, the free-space solves (Algorithm I's own free-space step included).
pub(super) fn ipopt_options<'a>(
    collision: &'a mut CollisionSettings,
    free_space: &'a mut FreeSpaceSettings,
) -> impl Iterator<Item = &'a mut IpoptOptions> {
    let CollisionSettings {
        backend,
        free_space: collision_free_space,
        ..
    } = collision;
    [
        backend.ipopt_options_mut(),
        collision_free_space.backend.ipopt_options_mut(),
        free_space.backend.ipopt_options_mut(),
    ]
    .into_iter()
    .flatten()
}

/// Problem (5)'s backend for the robots without pairs that goes with the collision backend
/// `backend` (`solver.backend`, the CLI's `--solver`): the reachability analysis alone for the
/// native method, the reachability analysis then Ipopt (`options`) where its profile is not
/// provably optimal for the native method with Ipopt's fallback (the default), Ipopt for Ipopt.
pub fn free_space_backend_for(
    backend: &CollisionBackend,
    options: IpoptOptions,
) -> FreeSpaceBackend {
    match backend {
        CollisionBackend::Native(_) => FreeSpaceBackend::Reachability,
        CollisionBackend::NativeThenIpopt(..) => FreeSpaceBackend::ReachabilityThenIpopt(options),
        CollisionBackend::Ipopt(_) => FreeSpaceBackend::Ipopt(options),
    }
}
