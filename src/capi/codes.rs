//! The integer codes of the C API: what a call returned ([`ToppathCode`]) and how a solve
//! ended ([`ToppathStatus`]).
//!
//! Both are `#[repr(i32)]` enums, `int32_t` in C. Rust only ever *returns* them: a value coming
//! from C is taken as a plain `i32` (see `toppath_code_name`), so an out-of-range integer can
//! never become an invalid Rust enum.

use std::ffi::CStr;

/// What a call of the C API returned. `TOPPATH_CODE_OK` (0) is success; every other value is
/// a failure that also sets the thread's last error message (`toppath_last_error_message`).
#[repr(i32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ToppathCode {
    /// Success.
    Ok = 0,
    /// A pointer argument that must not be NULL is NULL (the handle, a string, an output).
    NullPointer = 1,
    /// A string argument is not valid UTF-8 (every string of the C API is UTF-8).
    InvalidUtf8 = 2,
    /// A caller's buffer is too small. Nothing was written to it; the size needed is in the
    /// message and in the `length` output (strings) or `toppath_sample_count` (samples).
    BufferTooSmall = 3,
    /// A size argument does not match the problem: `joints` is not the robot's number of
    /// joints, or `samples * joints` overflows `size_t`.
    SizeMismatch = 4,
    /// A call out of order: results read before a successful `toppath_solve`, after an option
    /// change discarded them, or after `toppath_solve` failed; a re-plan or an obstacle
    /// estimate before a successful `toppath_solve`; a plan read before `toppath_replan`.
    NotSolved = 5,
    /// A robot index is not below the number of robots (`toppath_robot_count`).
    IndexOutOfRange = 6,
    /// An argument or option value is out of range (e.g. N < 2, eps < 0, a rate that is not
    /// positive); the handle keeps its previous settings.
    InvalidArgument = 7,
    /// The scenario is invalid: the file cannot be read, is not TOML, has a wrong type, an
    /// unknown or missing field, or an unusable value (the message gives file:line:column and
    /// the field).
    InvalidInput = 8,
    /// The problem has no solution, found before any NLP is solved (e.g. gravity alone needs
    /// more torque than a joint has on the path).
    Infeasible = 9,
    /// A solver could not run (options rejected, callback failure).
    SolverFailed = 10,
    /// The robot has no motion to read: its status is "cannot be avoided" or "skipped", or its
    /// only re-plans were unsafe (no plan to execute).
    NoMotion = 11,
    /// The motion could not be evaluated at a sample time (the path failed there).
    Evaluation = 12,
    /// A panic or another internal failure was caught at the C boundary: a bug of toppath,
    /// please report it with the message. The handle stays valid with the results it had
    /// before the call.
    Internal = 13,
    /// The robot's motion is not certified (status not certified or solver failed): a limit
    /// or a clearance may be violated, so `toppath_sample` does not hand it out;
    /// `toppath_sample_uncertified` gives it to a caller who asks for it explicitly.
    NotCertified = 14,
}

impl ToppathCode {
    /// The C name of the code, e.g. `TOPPATH_CODE_NULL_POINTER`.
    pub fn name(self) -> &'static CStr {
        match self {
            ToppathCode::Ok => c"TOPPATH_CODE_OK",
            ToppathCode::NullPointer => c"TOPPATH_CODE_NULL_POINTER",
            ToppathCode::InvalidUtf8 => c"TOPPATH_CODE_INVALID_UTF8",
            ToppathCode::BufferTooSmall => c"TOPPATH_CODE_BUFFER_TOO_SMALL",
            ToppathCode::SizeMismatch => c"TOPPATH_CODE_SIZE_MISMATCH",
            ToppathCode::NotSolved => c"TOPPATH_CODE_NOT_SOLVED",
            ToppathCode::IndexOutOfRange => c"TOPPATH_CODE_INDEX_OUT_OF_RANGE",
            ToppathCode::InvalidArgument => c"TOPPATH_CODE_INVALID_ARGUMENT",
            ToppathCode::InvalidInput => c"TOPPATH_CODE_INVALID_INPUT",
            ToppathCode::Infeasible => c"TOPPATH_CODE_INFEASIBLE",
            ToppathCode::SolverFailed => c"TOPPATH_CODE_SOLVER_FAILED",
            ToppathCode::NoMotion => c"TOPPATH_CODE_NO_MOTION",
            ToppathCode::Evaluation => c"TOPPATH_CODE_EVALUATION",
            ToppathCode::Internal => c"TOPPATH_CODE_INTERNAL",
            ToppathCode::NotCertified => c"TOPPATH_CODE_NOT_CERTIFIED",
        }
    }

    /// The code of integer `value`, if it is one.
    pub fn from_i32(value: i32) -> Option<ToppathCode> {
        ALL_CODES.iter().copied().find(|c| *c as i32 == value)
    }
}

/// Every code, in numerical order.
pub(crate) const ALL_CODES: [ToppathCode; 15] = [
    ToppathCode::Ok,
    ToppathCode::NullPointer,
    ToppathCode::InvalidUtf8,
    ToppathCode::BufferTooSmall,
    ToppathCode::SizeMismatch,
    ToppathCode::NotSolved,
    ToppathCode::IndexOutOfRange,
    ToppathCode::InvalidArgument,
    ToppathCode::InvalidInput,
    ToppathCode::Infeasible,
    ToppathCode::SolverFailed,
    ToppathCode::NoMotion,
    ToppathCode::Evaluation,
    ToppathCode::Internal,
    ToppathCode::NotCertified,
];

/// How the solve of a scenario, or of one of its robots, ended.
///
/// Per robot it mirrors the Rust `toppath::scenario::RobotStatus` (an Ipopt "infeasible" outcome is
/// `TOPPATH_STATUS_INFEASIBLE`). For the whole scenario (`toppath_status`) it is the most
/// severe robot status in the order certified < skipped < not certified < cannot be avoided
/// < infeasible < solver failed, or, when `toppath_solve` returned an error, the class of that
/// error (invalid input, infeasible, solver failed).
#[repr(i32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ToppathStatus {
    /// Solved, and the independent fine-grid check (1 kHz and 10 points per interval)
    /// certifies every limit and clearance.
    Certified = 0,
    /// Solved, but a limit or clearance falls short on the fine grid.
    NotCertified = 1,
    /// A static obstacle overlaps the path: no timing avoids it (no motion).
    CannotBeAvoided = 2,
    /// No solution: found before solving (gravity above a torque limit), or Ipopt found the
    /// problem locally infeasible.
    Infeasible = 3,
    /// The solver stopped without a solution (iteration limit, numerical failure, ...) or
    /// could not run.
    SolverFailed = 4,
    /// The scenario was rejected at solve time as invalid input.
    InvalidInput = 5,
    /// Not solved: a robot whose solved motion this robot must avoid was not certified (no
    /// motion).
    Skipped = 6,
}

impl ToppathStatus {
    /// The C name of the status, e.g. `TOPPATH_STATUS_CERTIFIED`.
    pub fn name(self) -> &'static CStr {
        match self {
            ToppathStatus::Certified => c"TOPPATH_STATUS_CERTIFIED",
            ToppathStatus::NotCertified => c"TOPPATH_STATUS_NOT_CERTIFIED",
            ToppathStatus::CannotBeAvoided => c"TOPPATH_STATUS_CANNOT_BE_AVOIDED",
            ToppathStatus::Infeasible => c"TOPPATH_STATUS_INFEASIBLE",
            ToppathStatus::SolverFailed => c"TOPPATH_STATUS_SOLVER_FAILED",
            ToppathStatus::InvalidInput => c"TOPPATH_STATUS_INVALID_INPUT",
            ToppathStatus::Skipped => c"TOPPATH_STATUS_SKIPPED",
        }
    }

    /// The status of integer `value`, if it is one.
    pub fn from_i32(value: i32) -> Option<ToppathStatus> {
        ALL_STATUSES.iter().copied().find(|s| *s as i32 == value)
    }

    /// Rank for the scenario-wide status: larger is more severe.
    pub(crate) fn severity(self) -> u8 {
        match self {
            ToppathStatus::Certified => 0,
            ToppathStatus::Skipped => 1,
            ToppathStatus::NotCertified => 2,
            ToppathStatus::CannotBeAvoided => 3,
            ToppathStatus::Infeasible => 4,
            ToppathStatus::SolverFailed => 5,
            ToppathStatus::InvalidInput => 6,
        }
    }
}

/// Every status, in numerical order.
pub(crate) const ALL_STATUSES: [ToppathStatus; 7] = [
    ToppathStatus::Certified,
    ToppathStatus::NotCertified,
    ToppathStatus::CannotBeAvoided,
    ToppathStatus::Infeasible,
    ToppathStatus::SolverFailed,
    ToppathStatus::InvalidInput,
    ToppathStatus::Skipped,
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_round_trip_and_are_numbered_in_order() {
        for (i, c) in ALL_CODES.iter().enumerate() {
            assert_eq!(*c as i32, i as i32);
            assert_eq!(ToppathCode::from_i32(i as i32), Some(*c));
        }
        for (i, s) in ALL_STATUSES.iter().enumerate() {
            assert_eq!(*s as i32, i as i32);
            assert_eq!(ToppathStatus::from_i32(i as i32), Some(*s));
        }
        for (i, s) in ALL_REPLAN_STATUSES.iter().enumerate() {
            assert_eq!(*s as i32, i as i32);
            assert_eq!(ToppathReplanStatus::from_i32(i as i32), Some(*s));
        }
        assert_eq!(ToppathCode::from_i32(-1), None);
        assert_eq!(ToppathStatus::from_i32(7), None);
        assert_eq!(ToppathReplanStatus::from_i32(3), None);
    }
}

/// How a re-plan (`toppath_replan`) ended. Rust only writes it; `toppath_replan_status_name`
/// takes it as an `int32_t`.
#[repr(i32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ToppathReplanStatus {
    /// A certified motion from the executed state to the end of the path (`s = 1`, at rest);
    /// it becomes the robot's current plan.
    Replanned = 0,
    /// No certified motion to the end was found (none exists against the prediction, or none
    /// within the budget): the certified hardest braking to rest and a wait at rest (the
    /// stop is certified until `toppath_plan_certified_until`); it becomes the current plan,
    /// and the next re-plans resume when a motion to the end exists.
    Stopping = 1,
    /// Even braking and waiting come too close to an obstacle (or braking exceeds a limit): no
    /// motion is handed out, the current plan stays the previous one, and
    /// `toppath_replan_unsafe_report` tells which pair, when and how close.
    Unsafe = 2,
}

impl ToppathReplanStatus {
    /// The C name of the status, e.g. `TOPPATH_REPLAN_STATUS_REPLANNED`.
    pub fn name(self) -> &'static CStr {
        match self {
            ToppathReplanStatus::Replanned => c"TOPPATH_REPLAN_STATUS_REPLANNED",
            ToppathReplanStatus::Stopping => c"TOPPATH_REPLAN_STATUS_STOPPING",
            ToppathReplanStatus::Unsafe => c"TOPPATH_REPLAN_STATUS_UNSAFE",
        }
    }

    /// The status of integer `value`, if it is one.
    pub fn from_i32(value: i32) -> Option<ToppathReplanStatus> {
        ALL_REPLAN_STATUSES
            .iter()
            .copied()
            .find(|s| *s as i32 == value)
    }
}

/// Every re-plan status, in numerical order.
pub(crate) const ALL_REPLAN_STATUSES: [ToppathReplanStatus; 3] = [
    ToppathReplanStatus::Replanned,
    ToppathReplanStatus::Stopping,
    ToppathReplanStatus::Unsafe,
];

/// The solver of the collision problems, for `toppath_set_solver` (which takes its value as
/// an `int32_t`).
#[repr(i32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ToppathSolver {
    /// Ipopt (with toppath's LDLᵀ as its linear solver unless the file says otherwise).
    Ipopt = 0,
    /// toppath's native interior-point method.
    Native = 1,
    /// The native method, and Ipopt for each solve it ends without a solution.
    NativeThenIpopt = 2,
}
