//! Ipopt's return codes as a Rust enum.

use super::ffi;
use crate::nlp::{BackendStatus, SolveStatus};

/// Every `ApplicationReturnStatus` of Ipopt, plus [`IpoptStatus::Unknown`] for a value this
/// crate does not know (a newer Ipopt), so that no value from C is undefined behaviour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub enum IpoptStatus {
    /// `Solve_Succeeded` (0).
    SolveSucceeded,
    /// `Solved_To_Acceptable_Level` (1).
    SolvedToAcceptableLevel,
    /// `Infeasible_Problem_Detected` (2).
    InfeasibleProblemDetected,
    /// `Search_Direction_Becomes_Too_Small` (3).
    SearchDirectionBecomesTooSmall,
    /// `Diverging_Iterates` (4).
    DivergingIterates,
    /// `User_Requested_Stop` (5).
    UserRequestedStop,
    /// `Feasible_Point_Found` (6).
    FeasiblePointFound,
    /// `Maximum_Iterations_Exceeded` (-1).
    MaximumIterationsExceeded,
    /// `Restoration_Failed` (-2).
    RestorationFailed,
    /// `Error_In_Step_Computation` (-3).
    ErrorInStepComputation,
    /// `Maximum_CpuTime_Exceeded` (-4).
    MaximumCpuTimeExceeded,
    /// `Not_Enough_Degrees_Of_Freedom` (-10).
    NotEnoughDegreesOfFreedom,
    /// `Invalid_Problem_Definition` (-11).
    InvalidProblemDefinition,
    /// `Invalid_Option` (-12).
    InvalidOption,
    /// `Invalid_Number_Detected` (-13).
    InvalidNumberDetected,
    /// `Unrecoverable_Exception` (-100).
    UnrecoverableException,
    /// `NonIpopt_Exception_Thrown` (-101).
    NonIpoptExceptionThrown,
    /// `Insufficient_Memory` (-102).
    InsufficientMemory,
    /// `Internal_Error` (-199).
    InternalError,
    /// A code this crate does not know.
    Unknown(i32),
}

impl IpoptStatus {
    /// The status of Ipopt's numeric code (`ApplicationReturnStatus`);
    /// [`IpoptStatus::Unknown`] for a code Ipopt does not define.
    pub fn from_code(code: i32) -> Self {
        Self::from_raw(ffi::ApplicationReturnStatus(code))
    }

    pub(crate) fn from_raw(raw: ffi::ApplicationReturnStatus) -> Self {
        use ffi::ApplicationReturnStatus as R;
        match raw {
            R::Solve_Succeeded => Self::SolveSucceeded,
            R::Solved_To_Acceptable_Level => Self::SolvedToAcceptableLevel,
            R::Infeasible_Problem_Detected => Self::InfeasibleProblemDetected,
            R::Search_Direction_Becomes_Too_Small => Self::SearchDirectionBecomesTooSmall,
            R::Diverging_Iterates => Self::DivergingIterates,
            R::User_Requested_Stop => Self::UserRequestedStop,
            R::Feasible_Point_Found => Self::FeasiblePointFound,
            R::Maximum_Iterations_Exceeded => Self::MaximumIterationsExceeded,
            R::Restoration_Failed => Self::RestorationFailed,
            R::Error_In_Step_Computation => Self::ErrorInStepComputation,
            R::Maximum_CpuTime_Exceeded => Self::MaximumCpuTimeExceeded,
            R::Not_Enough_Degrees_Of_Freedom => Self::NotEnoughDegreesOfFreedom,
            R::Invalid_Problem_Definition => Self::InvalidProblemDefinition,
            R::Invalid_Option => Self::InvalidOption,
            R::Invalid_Number_Detected => Self::InvalidNumberDetected,
            R::Unrecoverable_Exception => Self::UnrecoverableException,
            R::NonIpopt_Exception_Thrown => Self::NonIpoptExceptionThrown,
            R::Insufficient_Memory => Self::InsufficientMemory,
            R::Internal_Error => Self::InternalError,
            other => Self::Unknown(other.0),
        }
    }

    /// Ipopt's constant and its name in `IpStdCInterface.h`; the bare code for
    /// [`IpoptStatus::Unknown`].
    fn constant(self) -> Result<(ffi::ApplicationReturnStatus, &'static str), i32> {
        use ffi::ApplicationReturnStatus as R;
        Ok(match self {
            Self::SolveSucceeded => (R::Solve_Succeeded, "Solve_Succeeded"),
            Self::SolvedToAcceptableLevel => {
                (R::Solved_To_Acceptable_Level, "Solved_To_Acceptable_Level")
            }
            Self::InfeasibleProblemDetected => (
                R::Infeasible_Problem_Detected,
                "Infeasible_Problem_Detected",
            ),
            Self::SearchDirectionBecomesTooSmall => (
                R::Search_Direction_Becomes_Too_Small,
                "Search_Direction_Becomes_Too_Small",
            ),
            Self::DivergingIterates => (R::Diverging_Iterates, "Diverging_Iterates"),
            Self::UserRequestedStop => (R::User_Requested_Stop, "User_Requested_Stop"),
            Self::FeasiblePointFound => (R::Feasible_Point_Found, "Feasible_Point_Found"),
            Self::MaximumIterationsExceeded => (
                R::Maximum_Iterations_Exceeded,
                "Maximum_Iterations_Exceeded",
            ),
            Self::RestorationFailed => (R::Restoration_Failed, "Restoration_Failed"),
            Self::ErrorInStepComputation => {
                (R::Error_In_Step_Computation, "Error_In_Step_Computation")
            }
            Self::MaximumCpuTimeExceeded => {
                (R::Maximum_CpuTime_Exceeded, "Maximum_CpuTime_Exceeded")
            }
            Self::NotEnoughDegreesOfFreedom => (
                R::Not_Enough_Degrees_Of_Freedom,
                "Not_Enough_Degrees_Of_Freedom",
            ),
            Self::InvalidProblemDefinition => {
                (R::Invalid_Problem_Definition, "Invalid_Problem_Definition")
            }
            Self::InvalidOption => (R::Invalid_Option, "Invalid_Option"),
            Self::InvalidNumberDetected => (R::Invalid_Number_Detected, "Invalid_Number_Detected"),
            Self::UnrecoverableException => (R::Unrecoverable_Exception, "Unrecoverable_Exception"),
            Self::NonIpoptExceptionThrown => {
                (R::NonIpopt_Exception_Thrown, "NonIpopt_Exception_Thrown")
            }
            Self::InsufficientMemory => (R::Insufficient_Memory, "Insufficient_Memory"),
            Self::InternalError => (R::Internal_Error, "Internal_Error"),
            Self::Unknown(code) => return Err(code),
        })
    }

    /// Ipopt's numeric code of this status (e.g. `-1` for
    /// [`IpoptStatus::MaximumIterationsExceeded`]).
    pub fn code(self) -> i32 {
        self.constant().map_or_else(|code| code, |(raw, _)| raw.0)
    }

    /// Ipopt's name of this status as in `IpStdCInterface.h` (e.g.
    /// `Maximum_Iterations_Exceeded`); `unknown status code` for [`IpoptStatus::Unknown`].
    pub fn name(self) -> &'static str {
        self.constant()
            .map_or("unknown status code", |(_, name)| name)
    }

    /// This status in the backend-neutral form of [`crate::nlp::NlpSolution::backend_status`].
    pub fn to_backend_status(self) -> BackendStatus {
        BackendStatus {
            backend: super::NAME,
            code: self.code(),
            name: self.name(),
        }
    }

    /// The Ipopt status a [`BackendStatus`] stands for; `None` when another backend wrote it.
    pub fn from_backend_status(status: &BackendStatus) -> Option<Self> {
        (status.backend == super::NAME).then(|| Self::from_code(status.code))
    }

    /// The backend-neutral status this code stands for.
    pub fn to_solve_status(self) -> SolveStatus {
        match self {
            Self::SolveSucceeded => SolveStatus::Optimal,
            Self::SolvedToAcceptableLevel => SolveStatus::Acceptable,
            Self::InfeasibleProblemDetected => SolveStatus::Infeasible,
            Self::DivergingIterates => SolveStatus::Diverging,
            Self::UserRequestedStop => SolveStatus::Cancelled,
            Self::MaximumIterationsExceeded => SolveStatus::IterationLimit,
            Self::MaximumCpuTimeExceeded => SolveStatus::TimeLimit,
            Self::SearchDirectionBecomesTooSmall
            | Self::RestorationFailed
            | Self::ErrorInStepComputation
            | Self::InvalidNumberDetected => SolveStatus::NumericalFailure,
            // A feasible point found in square-problem mode is not an optimum.
            Self::FeasiblePointFound
            | Self::NotEnoughDegreesOfFreedom
            | Self::InvalidProblemDefinition
            | Self::InvalidOption
            | Self::UnrecoverableException
            | Self::NonIpoptExceptionThrown
            | Self::InsufficientMemory
            | Self::InternalError
            | Self::Unknown(_) => SolveStatus::BackendError,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_names_and_backend_statuses_round_trip() {
        let mut known = 0;
        for code in -300..=300 {
            let status = IpoptStatus::from_code(code);
            assert_eq!(status.code(), code);
            let neutral = status.to_backend_status();
            assert_eq!((neutral.backend, neutral.code), ("Ipopt", code));
            assert_eq!(IpoptStatus::from_backend_status(&neutral), Some(status));
            if let IpoptStatus::Unknown(_) = status {
                assert_eq!(neutral.name, "unknown status code");
            } else {
                known += 1;
                // The name is the C constant's (CamelCase of the Rust variant with underscores).
                let squashed: String = status.name().chars().filter(|c| *c != '_').collect();
                assert!(
                    format!("{status:?}").eq_ignore_ascii_case(&squashed),
                    "{status:?}"
                );
            }
        }
        assert_eq!(known, 19);
        let other = BackendStatus {
            backend: "Other",
            code: 0,
            name: "Solve_Succeeded",
        };
        assert_eq!(IpoptStatus::from_backend_status(&other), None);
        assert_eq!(
            IpoptStatus::MaximumIterationsExceeded
                .to_backend_status()
                .to_string(),
            "Ipopt status Maximum_Iterations_Exceeded (-1)"
        );
    }
}
