//! Ipopt's return codes as a Rust enum.

use super::ffi;
use crate::nlp::SolveStatus;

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
