//! Errors of building and evaluating paths.

use crate::algorithm::AlgorithmError;
use thiserror::Error;

/// Why a path could not be built or evaluated; says where (`s`, waypoint index, joint) and why.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum PathError {
    /// A vector has the wrong length.
    #[error("{argument} has length {got}, expected {expected}")]
    Dimension {
        /// Which argument.
        argument: &'static str,
        /// Expected length.
        expected: usize,
        /// Given length.
        got: usize,
    },
    /// The path parameter is outside `[0, 1]` or not finite.
    #[error("path parameter s = {s} is outside [0, 1]")]
    OutOfRange {
        /// The given parameter.
        s: f64,
    },
    /// An input holds NaN or infinity.
    #[error("{what} holds the non-finite value {value} at index {index}")]
    NonFinite {
        /// Which input.
        what: &'static str,
        /// Index of the offending waypoint or entry.
        index: usize,
        /// The value.
        value: f64,
    },
    /// Fewer waypoints than the path needs.
    #[error("{got} waypoints given, at least {needed} are needed")]
    TooFewWaypoints {
        /// Given.
        got: usize,
        /// Needed.
        needed: usize,
    },
    /// Two consecutive waypoints coincide (the parametrisation would divide by zero).
    #[error("waypoints {} and {index} coincide (distance {distance:e}); remove one of them", index - 1)]
    DuplicateWaypoint {
        /// Index of the second of the two.
        index: usize,
        /// Their distance (rad or m).
        distance: f64,
    },
    /// Knots that are not strictly increasing from 0 to 1.
    #[error("knot {index} = {value} breaks the strictly increasing sequence from 0 to 1")]
    BadKnots {
        /// Index of the offending knot.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// Start and end coincide: the path has no length.
    #[error("the path has zero length (start and end coincide); a path needs motion")]
    ZeroLength,
    /// Inverse kinematics did not converge.
    #[error(
        "IK residual too large at s = {s}: position error {position_error:e} m, orientation \
         error {orientation_error:e} rad after {iterations} iterations; the target is \
         unreachable or the seed is too far from it"
    )]
    IkResidual {
        /// Path parameter of the failing sample.
        s: f64,
        /// Remaining position error (m).
        position_error: f64,
        /// Remaining orientation error (rad).
        orientation_error: f64,
        /// Iterations spent.
        iterations: usize,
    },
    /// A joint leaves its position limits along the path.
    #[error(
        "joint limit crossed at s = {s}: joint `{joint}` at {value} is outside [{lower}, {upper}]"
    )]
    JointLimit {
        /// Path parameter.
        s: f64,
        /// Joint name.
        joint: String,
        /// Its value there.
        value: f64,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
    /// The joint spline could not follow the Cartesian path within the tolerance with the
    /// largest allowed number of samples.
    #[error(
        "the joint spline deviates {deviation:e} (m or rad) from the Cartesian path at s = {s} \
         with {intervals} intervals (tolerance {tolerance:e}); raise max_intervals or the \
         tolerance"
    )]
    Accuracy {
        /// Where the deviation is largest.
        s: f64,
        /// Largest deviation.
        deviation: f64,
        /// Tolerance.
        tolerance: f64,
        /// Intervals used.
        intervals: usize,
    },
    /// A setting is out of its valid range.
    #[error("setting {name} = {value} is invalid: {reason}")]
    InvalidSetting {
        /// Setting name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The valid range.
        reason: &'static str,
    },
    /// A kinematics call failed (wrong sizes or a frame of another model).
    #[error(transparent)]
    Algorithm(#[from] AlgorithmError),
}
