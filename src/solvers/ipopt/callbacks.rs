//! The `extern "C"` callbacks Ipopt calls. Each runs its body under `catch_unwind`; a panic or a
//! non-finite value is recorded in the [`CallbackContext`] and reported to Ipopt as a failed
//! evaluation, and the next intermediate callback stops the solve. The solve then returns an
//! error whatever status Ipopt reports.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::slice;
use std::time::Instant;

use super::ffi::{Bool, Index, Number, UserDataPtr};
use crate::nlp::{
    Control, EvalError, EvalKind, IterationRecord, Nlp, SolveMonitor, SolveTiming, Workspace,
};

const TRUE: Bool = 1;
const FALSE: Bool = 0;

/// A recorded callback failure.
pub(crate) struct CallbackFailure {
    pub callback: String,
    pub reason: String,
}

/// Everything the callbacks need; Ipopt passes it back as `user_data`.
pub(crate) struct CallbackContext<'a> {
    pub nlp: &'a Nlp,
    pub workspace: Workspace,
    pub monitor: &'a mut dyn SolveMonitor,
    pub failure: Option<CallbackFailure>,
    pub log: Vec<IterationRecord>,
    pub timing: SolveTiming,
    pub iterations: usize,
    pub cancelled: bool,
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        format!("panic: {s}")
    } else if let Some(s) = payload.downcast_ref::<String>() {
        format!("panic: {s}")
    } else {
        "panic with a non-text payload".to_string()
    }
}

/// Runs one evaluation callback body with timing, panic capture and failure recording.
///
/// # Safety
/// `user` must be the `CallbackContext` pointer given to `IpoptSolve`, alive for the call.
unsafe fn evaluate(
    user: UserDataPtr,
    kind: EvalKind,
    body: impl FnOnce(&Nlp, &mut Workspace) -> Result<(), EvalError>,
) -> Bool {
    let ctx = unsafe { &mut *(user as *mut CallbackContext<'_>) };
    if ctx.failure.is_some() {
        return FALSE;
    }
    let start = Instant::now();
    let nlp = ctx.nlp;
    let result = catch_unwind(AssertUnwindSafe(|| body(nlp, &mut ctx.workspace)));
    ctx.timing.record(kind, start.elapsed());
    let reason = match result {
        Ok(Ok(())) => return TRUE,
        Ok(Err(e)) => e.to_string(),
        Err(payload) => panic_message(payload.as_ref()),
    };
    ctx.failure = Some(CallbackFailure {
        callback: kind.to_string(),
        reason,
    });
    FALSE
}

/// # Safety
/// Called by Ipopt with valid arrays of the declared sizes.
pub(crate) unsafe extern "C" fn eval_f(
    n: Index,
    x: *mut Number,
    _new_x: Bool,
    obj_value: *mut Number,
    user: UserDataPtr,
) -> Bool {
    unsafe {
        evaluate(user, EvalKind::Objective, |nlp, ws| {
            let x = slice::from_raw_parts(x, n as usize);
            *obj_value = nlp.objective(x, ws)?;
            Ok(())
        })
    }
}

/// # Safety
/// Called by Ipopt with valid arrays of the declared sizes.
pub(crate) unsafe extern "C" fn eval_grad_f(
    n: Index,
    x: *mut Number,
    _new_x: Bool,
    grad_f: *mut Number,
    user: UserDataPtr,
) -> Bool {
    unsafe {
        evaluate(user, EvalKind::Gradient, |nlp, ws| {
            let x = slice::from_raw_parts(x, n as usize);
            let grad = slice::from_raw_parts_mut(grad_f, n as usize);
            nlp.gradient(x, grad, ws)
        })
    }
}

/// # Safety
/// Called by Ipopt with valid arrays of the declared sizes.
pub(crate) unsafe extern "C" fn eval_g(
    n: Index,
    x: *mut Number,
    _new_x: Bool,
    m: Index,
    g: *mut Number,
    user: UserDataPtr,
) -> Bool {
    unsafe {
        evaluate(user, EvalKind::Constraints, |nlp, ws| {
            if m == 0 {
                return Ok(());
            }
            let x = slice::from_raw_parts(x, n as usize);
            let g = slice::from_raw_parts_mut(g, m as usize);
            nlp.constraints(x, g, ws)
        })
    }
}

/// # Safety
/// Called by Ipopt with valid arrays of the declared sizes (`values` null for the structure).
pub(crate) unsafe extern "C" fn eval_jac_g(
    n: Index,
    x: *mut Number,
    _new_x: Bool,
    _m: Index,
    nele_jac: Index,
    i_row: *mut Index,
    j_col: *mut Index,
    values: *mut Number,
    user: UserDataPtr,
) -> Bool {
    unsafe {
        evaluate(user, EvalKind::Jacobian, |nlp, ws| {
            let nnz = nele_jac as usize;
            if nnz == 0 {
                return Ok(());
            }
            if values.is_null() {
                write_structure(nlp.jacobian_rows(), nlp.jacobian_cols(), i_row, j_col);
                return Ok(());
            }
            let x = slice::from_raw_parts(x, n as usize);
            nlp.jacobian_values(x, slice::from_raw_parts_mut(values, nnz), ws)
        })
    }
}

/// # Safety
/// Called by Ipopt with valid arrays of the declared sizes (`values` null for the structure).
pub(crate) unsafe extern "C" fn eval_h(
    n: Index,
    x: *mut Number,
    _new_x: Bool,
    obj_factor: Number,
    m: Index,
    lambda: *mut Number,
    _new_lambda: Bool,
    nele_hess: Index,
    i_row: *mut Index,
    j_col: *mut Index,
    values: *mut Number,
    user: UserDataPtr,
) -> Bool {
    unsafe {
        evaluate(user, EvalKind::Hessian, |nlp, ws| {
            let nnz = nele_hess as usize;
            if nnz == 0 {
                return Ok(());
            }
            if values.is_null() {
                write_structure(nlp.hessian_rows(), nlp.hessian_cols(), i_row, j_col);
                return Ok(());
            }
            let x = slice::from_raw_parts(x, n as usize);
            let lambda: &[f64] = if m == 0 {
                &[]
            } else {
                slice::from_raw_parts(lambda, m as usize)
            };
            nlp.hessian_values(
                x,
                obj_factor,
                lambda,
                slice::from_raw_parts_mut(values, nnz),
                ws,
            )
        })
    }
}

unsafe fn write_structure(rows: &[usize], cols: &[usize], i_row: *mut Index, j_col: *mut Index) {
    let (ir, jc) = unsafe {
        (
            slice::from_raw_parts_mut(i_row, rows.len()),
            slice::from_raw_parts_mut(j_col, cols.len()),
        )
    };
    for k in 0..rows.len() {
        // Sizes were checked against i32::MAX before the problem was created.
        ir[k] = rows[k] as Index;
        jc[k] = cols[k] as Index;
    }
}

/// # Safety
/// Called by Ipopt once per iteration with our context as `user`.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe extern "C" fn intermediate(
    alg_mod: Index,
    iter_count: Index,
    obj_value: Number,
    inf_pr: Number,
    inf_du: Number,
    mu: Number,
    d_norm: Number,
    regularization_size: Number,
    alpha_du: Number,
    alpha_pr: Number,
    ls_trials: Index,
    user: UserDataPtr,
) -> Bool {
    let ctx = unsafe { &mut *(user as *mut CallbackContext<'_>) };
    if ctx.failure.is_some() {
        return FALSE;
    }
    let record = IterationRecord {
        iteration: iter_count.max(0) as usize,
        objective: obj_value,
        primal_infeasibility: inf_pr,
        dual_infeasibility: inf_du,
        mu,
        step_norm: d_norm,
        regularization: regularization_size,
        alpha_dual: alpha_du,
        alpha_primal: alpha_pr,
        line_search_trials: ls_trials.max(0) as usize,
        restoration: alg_mod == 1,
    };
    ctx.iterations = record.iteration;
    ctx.log.push(record);
    let monitor = &mut ctx.monitor;
    match catch_unwind(AssertUnwindSafe(|| monitor.on_iteration(&record))) {
        Ok(Control::Continue) => TRUE,
        Ok(Control::Stop) => {
            ctx.cancelled = true;
            FALSE
        }
        Err(payload) => {
            ctx.failure = Some(CallbackFailure {
                callback: "intermediate (monitor)".to_string(),
                reason: panic_message(payload.as_ref()),
            });
            FALSE
        }
    }
}
