//! Creating and destroying a `ToppathProblem` handle.

use std::ffi::c_char;
use std::path::Path;

use super::last_error::guard;
use super::problem::Problem;
use super::{out_arg, str_arg, ToppathCode, ToppathProblem};

/// Moves `problem` into a new handle written to `out_problem`.
fn hand_out(problem: Problem, out_problem: &mut *mut ToppathProblem) {
    *out_problem = Box::into_raw(Box::new(ToppathProblem { inner: problem }));
}

/// Reads and validates the scenario file `path` (UTF-8; relative paths inside the file, such
/// as URDF files, are relative to the file's folder) and writes a new handle to
/// `*out_problem`.
///
/// Returns `TOPPATH_CODE_OK`; `TOPPATH_CODE_INVALID_INPUT` when the file cannot be read or is
/// not a valid scenario (the message gives file:line:column, the field and the reason);
/// `TOPPATH_CODE_NULL_POINTER`, `TOPPATH_CODE_INVALID_UTF8`. On failure `*out_problem` is set
/// to NULL (when `out_problem` is not NULL).
///
/// # Safety
/// `path` is NULL or a NUL-terminated string; `out_problem` is NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn toppath_problem_from_file(
    path: *const c_char,
    out_problem: *mut *mut ToppathProblem,
) -> ToppathCode {
    guard("toppath_problem_from_file", || {
        let out = out_arg(out_problem, "out_problem")?;
        *out = std::ptr::null_mut();
        let path = str_arg(path, "path")?;
        hand_out(Problem::from_file(Path::new(path))?, out);
        Ok(())
    })
}

/// Validates the scenario `text` and writes a new handle to `*out_problem`.
///
/// `base_dir`: the folder that relative paths in the text (URDF files) start from; NULL means
/// the current directory. `file_label`: the file name that error messages and reports use, and
/// whose stem is the scenario's default name; NULL means `"<string>"`.
///
/// Returns as `toppath_problem_from_file`.
///
/// # Safety
/// `text`, `base_dir` and `file_label` are NULL or NUL-terminated strings; `out_problem` is
/// NULL or valid for writes.
#[no_mangle]
pub unsafe extern "C" fn toppath_problem_from_string(
    text: *const c_char,
    base_dir: *const c_char,
    file_label: *const c_char,
    out_problem: *mut *mut ToppathProblem,
) -> ToppathCode {
    guard("toppath_problem_from_string", || {
        let out = out_arg(out_problem, "out_problem")?;
        *out = std::ptr::null_mut();
        let text = str_arg(text, "text")?;
        let base_dir = if base_dir.is_null() {
            "."
        } else {
            str_arg(base_dir, "base_dir")?
        };
        let label = if file_label.is_null() {
            "<string>"
        } else {
            str_arg(file_label, "file_label")?
        };
        let problem = Problem::from_text(text, Path::new(base_dir), label)?;
        hand_out(problem, out);
        Ok(())
    })
}

/// Frees `problem` and everything it holds. NULL is allowed (nothing happens).
///
/// # Safety
/// `problem` is NULL or a handle from `toppath_problem_from_*` that was not destroyed yet; it
/// must not be used afterwards.
#[no_mangle]
pub unsafe extern "C" fn toppath_problem_destroy(problem: *mut ToppathProblem) {
    if problem.is_null() {
        return;
    }
    let _ = guard("toppath_problem_destroy", || {
        drop(Box::from_raw(problem));
        Ok(())
    });
}
