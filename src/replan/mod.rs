//! Online re-planning from obstacle estimates: the paper's future work ("real-time
//! implementation using estimations of the object trajectories").
//!
//! A controller executes a plan; every cycle it asks [`Replanner::replan`] for a new one from
//! the state it will have when the new plan takes over ([`ExecutedState`]: time `t₀` on the
//! obstacles' clock, path position `s₀`, path speed `ṡ₀ ≥ 0`) against the latest predicted
//! scene (obstacle motions from estimates, [`Estimate`], grown by their uncertainty). The steps:
//!
//! 1. the rest of the path `[s₀, 1]` as a path of its own ([`PathSegment`]: `σ ↦ s₀ + σ(1 − s₀)`)
//!    on a grid of the original spacing (at least [`ReplanSettings::min_intervals`]), starting
//!    at `ṡ₀` (a moving start), with the obstacles on the plan's clock
//!    ([`crate::collision::CollisionScene::shifted`]);
//! 2. Algorithm I on it ([`crate::collision::solve_collision_warm`]): the free-space motion
//!    when it keeps every clearance, else the rounds, first from the rest of the previous plan
//!    (primal warm start; the separating-plane variables of eq. (12) are recomputed from that
//!    start's geometry, not carried over), under a time budget ([`crate::nlp::Deadline`]);
//! 3. a motion is handed out only certified: the plan of step 2 when Algorithm I certifies one
//!    ([`ReplanStatus::Replanned`]), else the hardest braking along the path from `(s₀, ṡ₀)`
//!    to rest ([`crate::topp::braking_profile`]), checked against the limits and the predicted
//!    obstacles on the fine time grid, then waiting at rest for
//!    [`ReplanSettings::rest_horizon`] seconds, checked too ([`ReplanStatus::Stopping`]); the
//!    next cycle resumes when a plan to the end exists. When even braking and waiting collide
//!    (or braking cannot keep the limits), [`ReplanStatus::Unsafe`] says which pair, when and
//!    how close, and no motion is handed out.

mod estimate;
mod plan;
mod replanner;
mod segment;
mod settings;

pub use estimate::{ConstantVelocityEstimator, Estimate};
pub use plan::{ExecutedState, Plan, ReplanStatus, UnsafeReport};
pub use replanner::{ReplanError, Replanner};
pub use segment::PathSegment;
pub use settings::ReplanSettings;
