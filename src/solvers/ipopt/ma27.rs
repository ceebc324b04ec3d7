//! toppath's KKT factorisation ([`crate::solvers::kkt`]) as Ipopt's MA27: the four MA27 entry
//! points with MA27's calling convention, registered through libipopt's `LSL_setMA27`, so that
//! `linear_solver ma27` ([`super::LinearSolver::Ldlt`]) factors Ipopt's Newton systems with it.
//!
//! What Ipopt 3.11's `Ma27TSolverInterface` does with them (read in its source): `ma27id` once
//! for the control arrays; `ma27ad` for each new sparsity pattern (1-based triplets, either
//! triangle, duplicates summed), with a fresh `IKEEP` array of `3n` integers, reading INFO(1)
//! (nonzero is fatal), INFO(5) and INFO(6) (the sizes of the real and integer arrays `A` and
//! `IW` it then allocates); `ma27bd` per factorisation, with the values in `A[0..nz]`, reading
//! INFO(1) (-3/-4: enlarge and retry, -5 or 3: singular, other nonzero: fatal) and INFO(15),
//! the number of negative eigenvalues, for its inertia test; `ma27cd` per right-hand side,
//! with `A` and `IW` of the last factorisation.
//!
//! The factorisations live here, keyed by the address of their `IKEEP` array (one per Ipopt
//! linear-solver instance and pattern); `ma27bd` writes that key into `IW[0..2]`, where
//! `ma27cd` (which gets no `IKEEP`) reads it. [`release_all`] drops them after each solve
//! (solves are serialised by the process-wide lock, so none is in use then). Panics are
//! caught at every entry point and become MA27 error codes; nothing unwinds into C.

use std::collections::HashMap;
use std::os::raw::c_int;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::{Mutex, MutexGuard, Once};
use std::time::Instant;

use super::ffi;
use crate::nlp::CallbackTime;
use crate::solvers::kkt::{KktError, KktFactorization};

/// MA27's INFO(1) codes that Ipopt reads.
const FATAL: c_int = -1;
const SINGULAR: c_int = -5;

static FACTORS: Mutex<Option<HashMap<usize, KktFactorization>>> = Mutex::new(None);
static REGISTER: Once = Once::new();
/// Time in factorisations and solves since the last [`take_timing`].
static TIMING: Mutex<(CallbackTime, CallbackTime)> = Mutex::new((
    CallbackTime {
        calls: 0,
        seconds: 0.0,
    },
    CallbackTime {
        calls: 0,
        seconds: 0.0,
    },
));

fn record(factorization: bool, started: Instant) {
    let mut t = TIMING.lock().unwrap_or_else(|p| p.into_inner());
    let slot = if factorization { &mut t.0 } else { &mut t.1 };
    slot.calls += 1;
    slot.seconds += started.elapsed().as_secs_f64();
}

/// The factorisations' and solves' time since the last call, and a reset.
pub(super) fn take_timing() -> (CallbackTime, CallbackTime) {
    let mut t = TIMING.lock().unwrap_or_else(|p| p.into_inner());
    std::mem::take(&mut *t)
}

fn factors() -> MutexGuard<'static, Option<HashMap<usize, KktFactorization>>> {
    FACTORS.lock().unwrap_or_else(|p| p.into_inner())
}

/// Registers the entry points with libipopt (once per process).
pub(super) fn register(lib: &ffi::IpoptLibrary) {
    REGISTER.call_once(|| {
        // SAFETY: the four functions have the exact C signatures of HSLLoader.h's typedefs.
        unsafe { lib.LSL_setMA27(Some(ma27ad), Some(ma27bd), Some(ma27cd), Some(ma27id)) }
    });
}

/// Drops every factorisation and the map itself (after a solve, under the solve lock): no
/// heap memory of ours outlives a solve.
pub(super) fn release_all() {
    *factors() = None;
}

/// The 20 integers of MA27's INFO, zeroed.
///
/// # Safety
/// `info` points to 20 writable integers.
unsafe fn info_array<'a>(info: *mut c_int) -> &'a mut [c_int] {
    let info = std::slice::from_raw_parts_mut(info, 20);
    info.fill(0);
    info
}

unsafe extern "C" fn ma27id(icntl: *mut c_int, cntl: *mut f64) {
    // SAFETY: Ipopt passes ICNTL(30) and CNTL(5); nothing of them is read here.
    std::slice::from_raw_parts_mut(icntl, 30).fill(0);
    std::slice::from_raw_parts_mut(cntl, 5).fill(0.0);
}

#[allow(clippy::too_many_arguments)]
unsafe extern "C" fn ma27ad(
    n: *mut c_int,
    nz: *mut c_int,
    irn: *const c_int,
    icn: *const c_int,
    _iw: *mut c_int,
    _liw: *mut c_int,
    ikeep: *mut c_int,
    _iw1: *mut c_int,
    nsteps: *mut c_int,
    _iflag: *mut c_int,
    _icntl: *mut c_int,
    _cntl: *mut f64,
    info: *mut c_int,
    ops: *mut f64,
) {
    // SAFETY: the pointers are MA27AD's arguments as Ipopt passes them (sizes n, nz, 20).
    let info = info_array(info);
    let analysed = catch_unwind(AssertUnwindSafe(|| {
        let (n, nz) = (usize::try_from(*n).ok()?, usize::try_from(*nz).ok()?);
        let rows = std::slice::from_raw_parts(irn, nz);
        let cols = std::slice::from_raw_parts(icn, nz);
        let entries: Option<Vec<(usize, usize)>> = rows
            .iter()
            .zip(cols)
            .map(|(&r, &c)| Some((usize::try_from(r - 1).ok()?, usize::try_from(c - 1).ok()?)))
            .collect();
        KktFactorization::analyse(n, &entries?).ok()
    }));
    match analysed {
        Ok(Some(factor)) => {
            factors()
                .get_or_insert_with(HashMap::new)
                .insert(ikeep as usize, factor);
            info[4] = *nz; // NRLNEC: A holds only the values
            info[5] = 2; // NIRNEC: IW holds the key of the factorisation
            *nsteps = 1;
            *ops = 0.0;
        }
        _ => info[0] = FATAL,
    }
}

#[allow(clippy::too_many_arguments)]
unsafe extern "C" fn ma27bd(
    _n: *mut c_int,
    nz: *mut c_int,
    _irn: *const c_int,
    _icn: *const c_int,
    a: *mut f64,
    _la: *mut c_int,
    iw: *mut c_int,
    liw: *mut c_int,
    ikeep: *mut c_int,
    _nsteps: *mut c_int,
    maxfrt: *mut c_int,
    _iw1: *mut c_int,
    _icntl: *mut c_int,
    _cntl: *mut f64,
    info: *mut c_int,
) {
    // SAFETY: MA27BD's arguments as Ipopt passes them: A holds nz values, IW liw integers.
    let info = info_array(info);
    *maxfrt = 1;
    if *liw < 2 {
        info[0] = -3;
        info[1] = 2;
        return;
    }
    let key = ikeep as usize;
    let started = Instant::now();
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        let values = std::slice::from_raw_parts(a, usize::try_from(*nz).ok()?);
        let mut guard = factors();
        let factor = guard.as_mut()?.get_mut(&key)?;
        Some(factor.factor(values))
    }));
    record(true, started);
    match outcome {
        Ok(Some(Ok(inertia))) => {
            let iw = std::slice::from_raw_parts_mut(iw, 2);
            iw[0] = key as u32 as c_int;
            iw[1] = (key >> 32) as u32 as c_int;
            info[14] = c_int::try_from(inertia.negative).unwrap_or(c_int::MAX);
        }
        Ok(Some(Err(KktError::Singular))) => info[0] = SINGULAR,
        _ => info[0] = FATAL,
    }
}

#[allow(clippy::too_many_arguments)]
unsafe extern "C" fn ma27cd(
    n: *mut c_int,
    _a: *mut f64,
    _la: *mut c_int,
    iw: *mut c_int,
    _liw: *mut c_int,
    _w: *mut f64,
    _maxfrt: *mut c_int,
    rhs: *mut f64,
    _iw1: *mut c_int,
    _nsteps: *mut c_int,
    _icntl: *mut c_int,
    _cntl: *mut f64,
) {
    // SAFETY: MA27CD's arguments as Ipopt passes them: RHS holds n values, IW the key.
    let Ok(len) = usize::try_from(*n) else {
        return;
    };
    let rhs = std::slice::from_raw_parts_mut(rhs, len);
    let iw = std::slice::from_raw_parts(iw, 2);
    let key = (iw[0] as u32 as usize) | ((iw[1] as u32 as usize) << 32);
    let started = Instant::now();
    let solved = catch_unwind(AssertUnwindSafe(|| {
        let mut guard = factors();
        let factor = guard.as_mut()?.get_mut(&key)?;
        factor.solve(rhs).ok()
    }));
    record(false, started);
    if !matches!(solved, Ok(Some(()))) {
        // No way to report from MA27CD: a NaN solution makes Ipopt's step computation fail.
        rhs.fill(f64::NAN);
    }
}
