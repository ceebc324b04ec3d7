//! The Ipopt backend: the system Ipopt library (Debian's coinor-libipopt-dev, 3.11 or later)
//! through its C interface.
//!
//! FFI is quarantined here: `ffi` holds the bindgen declarations of
//! `vendor-headers/toppath_ipopt.h`, `callbacks` the `extern "C"` functions (all under
//! `catch_unwind`), and [`IpoptSolver`] the safe entry point. Solves are serialised by a
//! process-wide lock because MUMPS, Ipopt's linear solver here, is not thread-safe.
//!
//! # Example
//! ```
//! use toppath::nlp::{Block, NlpBuilder, NlpSolver};
//! use toppath::scalar::Scalar;
//! use toppath::solvers::ipopt::{IpoptOptions, IpoptSolver};
//!
//! /// (x0 - 1)^2 + (x1 - 2)^2
//! struct Distance;
//! impl Block for Distance {
//!     fn num_inputs(&self) -> usize { 2 }
//!     fn num_outputs(&self) -> usize { 1 }
//!     fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
//!         out[0] = (x[0] - 1.0).powi(2) + (x[1] - 2.0).powi(2);
//!     }
//! }
//! let mut b = NlpBuilder::new();
//! let x = b.add_variables("x", 2, -10.0, 10.0, 0.0).unwrap();
//! b.add_objective_block("distance", Distance, &[x.at(0), x.at(1)]).unwrap();
//! // x0 + x1 <= 1
//! b.add_linear_constraint("budget", &[(x.at(0), 1.0), (x.at(1), 1.0)], f64::NEG_INFINITY, 1.0)
//!     .unwrap();
//! let nlp = b.build().unwrap();
//! let solution = IpoptSolver::new(IpoptOptions::default()).unwrap().solve(&nlp).unwrap();
//! assert!(solution.status.is_success());
//! assert!((solution.x[0] - 0.0).abs() < 1e-6 && (solution.x[1] - 1.0).abs() < 1e-6);
//! ```

mod callbacks;
mod ffi;
mod ma27;
mod options;
mod presets;
mod status;

use std::ffi::CString;
use std::sync::Mutex;
use std::time::Instant;

pub use options::{
    HessianMode, IpoptOptions, LinearSolver, MuStrategy, MumpsOptions, MumpsOrdering, NlpScaling,
    OptionValue,
};
pub use presets::IpoptPreset;
pub use status::IpoptStatus;

use crate::nlp::{
    Multipliers, Nlp, NlpSolution, NlpSolver, SolveError, SolveMonitor, SolveStatus, SolveTiming,
    StartPoint,
};
use callbacks::CallbackContext;

/// The backend's name in messages and in [`crate::nlp::BackendStatus::backend`]
/// ([`NlpSolver::name`] of [`IpoptSolver`]).
pub const NAME: &str = "Ipopt";

/// Serialises every Ipopt call of the process (MUMPS keeps global state).
static IPOPT_LOCK: Mutex<()> = Mutex::new(());

/// The Ipopt backend with its options.
#[derive(Debug, Clone)]
pub struct IpoptSolver {
    options: IpoptOptions,
}

impl IpoptSolver {
    /// A solver with validated options.
    pub fn new(options: IpoptOptions) -> Result<Self, SolveError> {
        options.validate()?;
        Ok(Self { options })
    }

    /// The options in use.
    pub fn options(&self) -> &IpoptOptions {
        &self.options
    }
}

/// Frees the Ipopt problem on every exit path.
struct ProblemHandle {
    lib: &'static ffi::IpoptLibrary,
    raw: ffi::IpoptProblem,
}

impl Drop for ProblemHandle {
    fn drop(&mut self) {
        // SAFETY: the handle came from CreateIpoptProblem and is freed once.
        unsafe { self.lib.FreeIpoptProblem(self.raw) }
    }
}

impl ProblemHandle {
    fn add_option(&self, name: &str, value: &options::OptionValue) -> Result<(), SolveError> {
        let invalid = |reason: &str| SolveError::InvalidOption {
            name: name.to_string(),
            value: value.to_string(),
            reason: reason.to_string(),
        };
        let key = CString::new(name).map_err(|_| invalid("the name contains a NUL byte"))?;
        // SAFETY: valid handle and NUL-terminated strings; Ipopt copies them.
        let accepted = unsafe {
            match value {
                OptionValue::Str(v) => {
                    let v = CString::new(v.as_str())
                        .map_err(|_| invalid("the value contains a NUL byte"))?;
                    self.lib.AddIpoptStrOption(
                        self.raw,
                        key.as_ptr() as *mut _,
                        v.as_ptr() as *mut _,
                    )
                }
                OptionValue::Num(v) => {
                    self.lib
                        .AddIpoptNumOption(self.raw, key.as_ptr() as *mut _, *v)
                }
                OptionValue::Int(v) => {
                    self.lib
                        .AddIpoptIntOption(self.raw, key.as_ptr() as *mut _, *v)
                }
            }
        };
        if accepted == 0 {
            return Err(invalid(
                "Ipopt rejected it (unknown option, wrong type or value out of range; see the \
                 Ipopt options reference)",
            ));
        }
        Ok(())
    }
}

fn index(what: &str, value: usize) -> Result<ffi::Index, SolveError> {
    ffi::Index::try_from(value).map_err(|_| {
        SolveError::Unsupported(format!(
            "{what} = {value} exceeds Ipopt's 32-bit index range"
        ))
    })
}

/// The checked start: `x` (length `n`, finite) and the multipliers (zeros, or the given ones
/// when warm-starting).
fn checked_start(
    nlp: &Nlp,
    start: &StartPoint,
    warm_start: bool,
) -> Result<(Vec<f64>, Multipliers), SolveError> {
    let (n, m) = (nlp.num_variables(), nlp.num_constraints());
    let x = start.primal(nlp)?;
    if !warm_start {
        let zeros = Multipliers {
            constraints: vec![0.0; m],
            lower_bounds: vec![0.0; n],
            upper_bounds: vec![0.0; n],
        };
        return Ok((x, zeros));
    }
    let Some(given) = start.checked_multipliers(nlp)? else {
        return Err(SolveError::InvalidStart(
            "warm_start is on but the start point has no multipliers; pass the \
             multipliers of a previous solution or turn warm_start off"
                .to_string(),
        ));
    };
    Ok((x, given.clone()))
}

/// The problem's sizes in Ipopt's index type: `n`, `m`, Jacobian and Hessian non-zeros.
fn checked_sizes(nlp: &Nlp) -> Result<[ffi::Index; 4], SolveError> {
    Ok([
        index("n", nlp.num_variables())?,
        index("m", nlp.num_constraints())?,
        index("Jacobian non-zeros", nlp.jacobian_nnz())?,
        index("Hessian non-zeros", nlp.hessian_nnz())?,
    ])
}

impl ProblemHandle {
    /// `CreateIpoptProblem` with the NLP's bounds, sizes and our callbacks.
    fn create(
        lib: &'static ffi::IpoptLibrary,
        nlp: &Nlp,
        sizes: [ffi::Index; 4],
    ) -> Result<Self, SolveError> {
        let [n, m, nnz_jac, nnz_hess] = sizes;
        let mut bounds = [
            nlp.variable_lower().to_vec(),
            nlp.variable_upper().to_vec(),
            nlp.constraint_lower().to_vec(),
            nlp.constraint_upper().to_vec(),
        ];
        // SAFETY: the arrays have the declared sizes and are copied by Ipopt.
        let raw = unsafe {
            let [xl, xu, gl, gu] = &mut bounds;
            lib.CreateIpoptProblem(
                n,
                xl.as_mut_ptr(),
                xu.as_mut_ptr(),
                m,
                gl.as_mut_ptr(),
                gu.as_mut_ptr(),
                nnz_jac,
                nnz_hess,
                0,
                Some(callbacks::eval_f),
                Some(callbacks::eval_g),
                Some(callbacks::eval_grad_f),
                Some(callbacks::eval_jac_g),
                Some(callbacks::eval_h),
            )
        };
        if raw.is_null() {
            return Err(SolveError::Unsupported(
                "CreateIpoptProblem returned null (the problem has no variables?)".to_string(),
            ));
        }
        Ok(Self { lib, raw })
    }

    /// Passes the options, opens the log file and installs the intermediate callback.
    fn configure(
        &self,
        options: &IpoptOptions,
        log_file: Option<&CString>,
    ) -> Result<(), SolveError> {
        for (name, value) in options.to_ipopt() {
            self.add_option(&name, &value)?;
        }
        if let Some(file) = log_file {
            let level = options.print_level.max(5) as i32;
            // SAFETY: valid handle and NUL-terminated path.
            if unsafe {
                self.lib
                    .OpenIpoptOutputFile(self.raw, file.as_ptr() as *mut _, level)
            } == 0
            {
                return Err(SolveError::InvalidOption {
                    name: "log_file".to_string(),
                    value: file.to_string_lossy().into_owned(),
                    reason: "Ipopt could not open the file for writing".to_string(),
                });
            }
        }
        // SAFETY: valid handle and a callback of the declared type.
        unsafe {
            self.lib
                .SetIntermediateCallback(self.raw, Some(callbacks::intermediate))
        };
        Ok(())
    }
}

/// The log file's path of `options` as a C string.
fn log_file_c(options: &IpoptOptions) -> Result<Option<CString>, SolveError> {
    let Some(path) = &options.log_file else {
        return Ok(None);
    };
    CString::new(path.to_string_lossy().as_bytes())
        .map(Some)
        .map_err(|_| SolveError::InvalidOption {
            name: "log_file".to_string(),
            value: path.display().to_string(),
            reason: "the path contains a NUL byte".to_string(),
        })
}

impl NlpSolver for IpoptSolver {
    fn name(&self) -> &'static str {
        NAME
    }

    fn solve_monitored(
        &self,
        nlp: &Nlp,
        start: &StartPoint,
        monitor: &mut dyn SolveMonitor,
    ) -> Result<NlpSolution, SolveError> {
        let (mut x, mut mult) = checked_start(nlp, start, self.options.warm_start)?;
        let sizes = checked_sizes(nlp)?;
        let log_file = log_file_c(&self.options)?;

        let lib = ffi::library()?;
        let _guard = IPOPT_LOCK
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        if self.options.linear_solver == LinearSolver::Ldlt {
            ma27::register(lib);
        }
        ma27::take_timing();
        let started = Instant::now();
        let problem = ProblemHandle::create(lib, nlp, sizes)?;
        problem.configure(&self.options, log_file.as_ref())?;

        let mut ctx = CallbackContext {
            nlp,
            workspace: nlp.workspace(),
            monitor,
            failure: None,
            log: Vec::with_capacity(64),
            timing: SolveTiming::default(),
            iterations: 0,
            cancelled: false,
        };
        let mut g = vec![0.0; nlp.num_constraints()];
        let mut objective = f64::NAN;
        // SAFETY: all arrays have the declared sizes; ctx outlives the call.
        let raw_status = unsafe {
            lib.IpoptSolve(
                problem.raw,
                x.as_mut_ptr(),
                g.as_mut_ptr(),
                &mut objective,
                mult.constraints.as_mut_ptr(),
                mult.lower_bounds.as_mut_ptr(),
                mult.upper_bounds.as_mut_ptr(),
                &mut ctx as *mut CallbackContext<'_> as ffi::UserDataPtr,
            )
        };
        drop(problem);
        ma27::release_all();
        let total = started.elapsed().as_secs_f64();

        if let Some(failure) = ctx.failure {
            return Err(SolveError::CallbackFailed {
                callback: failure.callback,
                reason: failure.reason,
                iterations: ctx.iterations,
            });
        }
        let ipopt_status = IpoptStatus::from_raw(raw_status);
        if ipopt_status == IpoptStatus::InvalidOption {
            return Err(SolveError::InvalidOption {
                name: "(one of the options)".to_string(),
                value: String::new(),
                reason: "Ipopt reported Invalid_Option at solve time".to_string(),
            });
        }
        let mut status = ipopt_status.to_solve_status();
        if ctx.cancelled {
            status = SolveStatus::Cancelled;
        }
        let mut timing = ctx.timing;
        (timing.linear_factorizations, timing.linear_solves) = ma27::take_timing();
        timing.total_seconds = total;
        timing.backend_seconds = (total - timing.callback_seconds).max(0.0);
        Ok(NlpSolution {
            status,
            backend_status: ipopt_status.to_backend_status(),
            x,
            objective,
            constraints: g,
            multipliers: mult,
            iterations: ctx.iterations,
            log: ctx.log,
            timing,
        })
    }
}
