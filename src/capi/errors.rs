//! The thread's last error, the names of codes and statuses, and the library version.

use std::ffi::{c_char, CStr};

use super::last_error;
use super::{ToppathCode, ToppathReplanStatus, ToppathStatus};

/// Copies this thread's last error message (UTF-8, `"function: reason"`; empty when no call
/// failed on this thread since the last `toppath_clear_last_error`) into `buffer` like
/// `snprintf`: at most `buffer_len - 1` bytes, cut at a character boundary, then a NUL.
/// Returns the message's full length in bytes without the NUL, so a result `>= buffer_len`
/// means the copy was cut. `buffer` may be NULL when `buffer_len` is 0. Never fails and never
/// changes the last error.
///
/// # Safety
/// `buffer` is NULL or valid for writes of `buffer_len` bytes.
#[no_mangle]
pub unsafe extern "C" fn toppath_last_error_message(
    buffer: *mut c_char,
    buffer_len: usize,
) -> usize {
    let copy = || {
        last_error::with_last_error_message(|message| {
            if !buffer.is_null() && buffer_len > 0 {
                let mut n = message.len().min(buffer_len - 1);
                while !message.is_char_boundary(n) {
                    n -= 1;
                }
                // SAFETY: `buffer` holds `buffer_len > n` bytes.
                unsafe {
                    std::ptr::copy_nonoverlapping(message.as_ptr(), buffer.cast::<u8>(), n);
                    *buffer.add(n) = 0;
                }
            }
            message.len()
        })
    };
    std::panic::catch_unwind(copy).unwrap_or(0)
}

/// The code of this thread's last failure, `TOPPATH_CODE_OK` when there is none.
#[no_mangle]
pub extern "C" fn toppath_last_error_code() -> ToppathCode {
    std::panic::catch_unwind(last_error::last_error_code).unwrap_or(ToppathCode::Internal)
}

/// Forgets this thread's last error.
#[no_mangle]
pub extern "C" fn toppath_clear_last_error() {
    let _ = std::panic::catch_unwind(last_error::clear_last_error);
}

/// The C name of code `code` (e.g. `"TOPPATH_CODE_NULL_POINTER"`), `"unknown"` for a value
/// that is not a code. The string is static.
#[no_mangle]
pub extern "C" fn toppath_code_name(code: i32) -> *const c_char {
    let name = || ToppathCode::from_i32(code).map_or(c"unknown", ToppathCode::name);
    std::panic::catch_unwind(name)
        .unwrap_or(c"unknown")
        .as_ptr()
}

/// The C name of status `status` (e.g. `"TOPPATH_STATUS_CERTIFIED"`), `"unknown"` for a value
/// that is not a status. The string is static.
#[no_mangle]
pub extern "C" fn toppath_status_name(status: i32) -> *const c_char {
    let name = || ToppathStatus::from_i32(status).map_or(c"unknown", ToppathStatus::name);
    std::panic::catch_unwind(name)
        .unwrap_or(c"unknown")
        .as_ptr()
}

/// The C name of re-plan status `status` (e.g. `"TOPPATH_REPLAN_STATUS_REPLANNED"`),
/// `"unknown"` for a value that is not one. The string is static.
#[no_mangle]
pub extern "C" fn toppath_replan_status_name(status: i32) -> *const c_char {
    let name =
        || ToppathReplanStatus::from_i32(status).map_or(c"unknown", ToppathReplanStatus::name);
    std::panic::catch_unwind(name)
        .unwrap_or(c"unknown")
        .as_ptr()
}

/// The version of the library, e.g. `"0.1.0"`. The string is static.
#[no_mangle]
pub extern "C" fn toppath_version() -> *const c_char {
    // A constant: checked at compile time, nothing here runs code that could panic.
    const VERSION: &CStr =
        match CStr::from_bytes_with_nul(concat!(env!("CARGO_PKG_VERSION"), "\0").as_bytes()) {
            Ok(v) => v,
            Err(_) => panic!("the package version has no NUL"),
        };
    VERSION.as_ptr()
}
