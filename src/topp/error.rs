//! Errors of the time-optimal path-following problem. Infeasibility found by the solver is a
//! status of the result, not an error; these are problems found before or around the solve.

use thiserror::Error;

use crate::nlp::{NlpBuildError, SolveError};

/// Why a time-optimal problem could not be set up or solved.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ToppError {
    /// A setting or limit is out of range; `field` names it.
    #[error("invalid setting {field}: {reason}")]
    InvalidSetting {
        /// The field, e.g. `limits.velocity[2]` or `intervals`.
        field: String,
        /// What is wrong and what to do.
        reason: String,
    },
    /// A boundary speed is impossible.
    #[error("the {which} speed sdot = {sdot} 1/s {reason}")]
    BoundarySpeed {
        /// `start` or `end`.
        which: &'static str,
        /// The speed given (1/s).
        sdot: f64,
        /// Why it is impossible.
        reason: String,
    },
    /// Gravity alone needs more torque than a joint has, and no admissible acceleration and
    /// speed compensates: the path cannot be followed.
    #[error(
        "infeasible path: at s = {s:.6}, gravity alone needs {gravity_torque:.4} N m on joint \
         '{joint_name}' (index {joint}) but its torque limits are [{lower}, {upper}] N m and no \
         admissible acceleration and speed compensates; raise the limit, change the path or the \
         robot's base pose"
    )]
    GravityExceedsTorque {
        /// Path parameter.
        s: f64,
        /// Joint index in the chain (0-based).
        joint: usize,
        /// Joint name from the robot description (empty when unknown).
        joint_name: String,
        /// Gravity torque there (N m).
        gravity_torque: f64,
        /// Lower torque limit (N m).
        lower: f64,
        /// Upper torque limit (N m).
        upper: f64,
    },
    /// No acceleration and speed satisfy the limits at a point of the grid.
    #[error("infeasible path: no admissible acceleration and speed at s = {s:.6}")]
    PointInadmissible {
        /// Path parameter.
        s: f64,
    },
    /// Every grid point is admissible on its own, but from node `node` no admissible speed can
    /// be continued to the end speed within the limits: the controllable set of the
    /// reachability analysis is empty there ([`super::reachability`]).
    #[error(
        "infeasible path: the controllable set is empty at s = {s:.6} (node {node}): no \
         admissible speed there can be continued within the limits of the next interval to a \
         speed in {:.6} .. {:.6} 1/s, the speeds from which the end speed is still reachable; \
         relax the limits after s = {s:.6} or change the path",
        next_range.0,
        next_range.1
    )]
    NotControllable {
        /// Path parameter of the node.
        s: f64,
        /// Node index.
        node: usize,
        /// The controllable path speeds `ṡ` at the next node (1/s).
        next_range: (f64, f64),
    },
    /// A backend ended without a solution whose timing is a motion that can be checked (e.g.
    /// an infeasibility certificate, or an iterate with a duration of days).
    #[error("the {backend} backend ended with status {status:?} and no usable motion: {reason}")]
    NotSolved {
        /// `clarabel`, `reachability`, ...
        backend: &'static str,
        /// The backend's status.
        status: crate::nlp::SolveStatus,
        /// Why the result cannot be used.
        reason: String,
    },
    /// The path or the dynamics could not be evaluated.
    #[error("path evaluation failed at s = {s}: {reason}")]
    Evaluation {
        /// Path parameter.
        s: f64,
        /// The underlying error.
        reason: String,
    },
    /// The NLP could not be built (an internal inconsistency; please report it).
    #[error("internal: the NLP could not be built: {0}")]
    Nlp(#[from] NlpBuildError),
    /// The solver could not run.
    #[error(transparent)]
    Solver(#[from] SolveError),
}
