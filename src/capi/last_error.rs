//! The thread's last error, and the guard that runs every exported body: a failure becomes a
//! code plus a message, a panic becomes [`ToppathCode::Internal`], and nothing unwinds into C.

use std::cell::RefCell;
use std::panic::{catch_unwind, AssertUnwindSafe};

use super::codes::ToppathCode;

/// A failure of a C API call: its code and what to tell the caller.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CapiError {
    pub code: ToppathCode,
    pub message: String,
}

impl CapiError {
    pub fn new(code: ToppathCode, message: impl Into<String>) -> Self {
        debug_assert!(code != ToppathCode::Ok);
        Self {
            code,
            message: message.into(),
        }
    }

    /// A NULL pointer for argument `argument`.
    pub fn null(argument: &str) -> Self {
        Self::new(
            ToppathCode::NullPointer,
            format!("`{argument}` is NULL: pass a valid pointer"),
        )
    }
}

/// The last failure on this thread.
struct LastError {
    code: ToppathCode,
    /// The message, `"function: reason"`, without NUL bytes.
    message: String,
}

thread_local! {
    static LAST_ERROR: RefCell<Option<LastError>> = const { RefCell::new(None) };
}

/// Records `error` of `function` as this thread's last error.
pub(crate) fn set_last_error(function: &str, error: &CapiError) {
    // A NUL inside the message would cut it short in C.
    let message = format!("{function}: {}", error.message).replace('\0', "\\0");
    LAST_ERROR.with(|last| {
        *last.borrow_mut() = Some(LastError {
            code: error.code,
            message,
        });
    });
}

/// The code of this thread's last failure (`Ok` when there is none).
pub(crate) fn last_error_code() -> ToppathCode {
    LAST_ERROR.with(|last| last.borrow().as_ref().map_or(ToppathCode::Ok, |e| e.code))
}

/// Calls `f` with this thread's last error message (`""` when there is none).
pub(crate) fn with_last_error_message<R>(f: impl FnOnce(&str) -> R) -> R {
    LAST_ERROR.with(|last| f(last.borrow().as_ref().map_or("", |e| e.message.as_str())))
}

/// Forgets this thread's last error.
pub(crate) fn clear_last_error() {
    LAST_ERROR.with(|last| *last.borrow_mut() = None);
}

/// Runs the body of exported function `function`: `Ok` becomes [`ToppathCode::Ok`], an error
/// its code (and the thread's last error), a panic [`ToppathCode::Internal`] with the panic's
/// message.
///
/// `AssertUnwindSafe`: after a panic the caller only sees the handle through later calls, and
/// every body mutates a handle only after its fallible work succeeded, so a panic leaves the
/// handle as it was before the call.
pub(crate) fn guard(function: &str, f: impl FnOnce() -> Result<(), CapiError>) -> ToppathCode {
    let error = match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(())) => return ToppathCode::Ok,
        Ok(Err(e)) => e,
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic without a message".to_string());
            CapiError::new(
                ToppathCode::Internal,
                format!(
                    "internal error (a panic caught at the C boundary; please report it): {what}"
                ),
            )
        }
    };
    // Recording the error allocates; a panic there must not unwind into C either.
    let code = error.code;
    let _ = catch_unwind(AssertUnwindSafe(|| set_last_error(function, &error)));
    code
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_becomes_an_internal_error_with_its_message() {
        clear_last_error();
        let code = guard("toppath_test", || panic!("boom {}", 42));
        assert_eq!(code, ToppathCode::Internal);
        assert_eq!(last_error_code(), ToppathCode::Internal);
        with_last_error_message(|m| {
            assert!(m.starts_with("toppath_test: internal error"), "{m}");
            assert!(m.ends_with("boom 42"), "{m}");
        });
        let code = guard("toppath_test", || std::panic::panic_any(7_u32));
        assert_eq!(code, ToppathCode::Internal);
        with_last_error_message(|m| assert!(m.ends_with("a panic without a message"), "{m}"));
    }

    #[test]
    fn errors_set_the_message_and_success_keeps_it() {
        clear_last_error();
        assert_eq!(last_error_code(), ToppathCode::Ok);
        let code = guard("f", || Err(CapiError::null("x\0y")));
        assert_eq!(code, ToppathCode::NullPointer);
        assert_eq!(guard("g", || Ok(())), ToppathCode::Ok);
        assert_eq!(last_error_code(), ToppathCode::NullPointer);
        with_last_error_message(|m| assert_eq!(m, "f: `x\\0y` is NULL: pass a valid pointer"));
        // Thread-local: another thread sees no error.
        std::thread::spawn(|| assert_eq!(last_error_code(), ToppathCode::Ok))
            .join()
            .unwrap();
        clear_last_error();
        with_last_error_message(|m| assert_eq!(m, ""));
    }
}
