//! Errors of the collision-avoidance problem. A motion that cannot be certified is a status of
//! the result, not an error; these are problems found before or around the solve.

use thiserror::Error;

use crate::algorithm::AlgorithmError;
use crate::geometry::GeometryError;
use crate::nlp::{NlpBuildError, SolveError, SolveStatus};
use crate::path::PathError;
use crate::topp::ToppError;

use super::work::TooMuchWork;

/// Why a collision-avoidance problem could not be set up or solved.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CollisionError {
    /// A setting or scene entry is out of range; `field` names it.
    #[error("invalid setting {field}: {reason}")]
    InvalidSetting {
        /// The field, e.g. `scene.pairs[2].eps`.
        field: String,
        /// What is wrong and what to do.
        reason: String,
    },
    /// The free-space part (sampling, limits, free-space solve) failed.
    #[error(transparent)]
    FreeSpace(#[from] ToppError),
    /// The path could not be evaluated at `s`.
    #[error("the path cannot be evaluated at s = {s}: {source}")]
    Path {
        /// The path parameter.
        s: f64,
        /// Why.
        source: PathError,
    },
    /// A body or obstacle was rejected.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    /// A body's pose could not be computed (forward kinematics).
    #[error("a robot body cannot be placed: {0}")]
    Kinematics(#[from] AlgorithmError),
    /// Algorithm I's free-space step did not solve problem (5) on the collision grid.
    #[error(
        "the free-space problem (5) on the collision grid was not solved by {backend} (status \
         {status:?}); check the limits and the grid"
    )]
    FreeSpaceNotSolved {
        /// The free-space backend.
        backend: &'static str,
        /// Its status.
        status: SolveStatus,
    },
    /// The NLP could not be built (an internal inconsistency; please report it).
    #[error("internal: the NLP could not be built: {0}")]
    Nlp(#[from] NlpBuildError),
    /// The solver could not run.
    #[error(transparent)]
    Solver(#[from] SolveError),
    /// The problem is estimated to need more time or memory than the limit allows; refused
    /// before it is built ([`crate::collision::WorkEstimate`]).
    #[error(transparent)]
    TooMuchWork(#[from] Box<TooMuchWork>),
}
