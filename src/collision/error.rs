//! Errors of the collision-avoidance problem. A motion that cannot be certified is a status of
//! the result, not an error; these are problems found before or around the solve.

use thiserror::Error;

use crate::nlp::{NlpBuildError, SolveError};
use crate::topp::ToppError;

use super::work::{WorkEstimate, WorkLimit};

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
    /// Kinematics or geometry could not be evaluated.
    #[error("evaluation failed: {0}")]
    Evaluation(String),
    /// The NLP could not be built (an internal inconsistency; please report it).
    #[error("internal: the NLP could not be built: {0}")]
    Nlp(#[from] NlpBuildError),
    /// The solver could not run.
    #[error(transparent)]
    Solver(#[from] SolveError),
    /// The problem is estimated to need more time or memory than the limit allows; refused
    /// before it is built ([`crate::collision::WorkEstimate`]).
    #[error(
        "{}; the limits are {:.0} s, {:.1} GiB and {max_iterations} iterations per solve: {}, \
         fewer moving pairs or bodies with fewer faces, or raise the limits",
        estimate.summary(),
        limit.max_seconds,
        limit.max_memory_bytes / (1024.0 * 1024.0 * 1024.0),
        if *largest_intervals >= 2 {
            format!("use N <= {largest_intervals}")
        } else {
            "no grid fits".to_string()
        }
    )]
    TooMuchWork {
        /// The estimate (boxed: it is large next to the other variants).
        estimate: Box<WorkEstimate>,
        /// The limit it exceeds.
        limit: WorkLimit,
        /// Ipopt's iteration limit per solve.
        max_iterations: usize,
        /// The largest grid (intervals) within the limit for the same pairs (0: none).
        largest_intervals: usize,
    },
}
