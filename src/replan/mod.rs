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
//!    (primal warm start, the places its solve constrained, its multipliers by name, and its
//!    collision intervals where they still apply to the new prediction, [`intervals`]), under
//!    a time budget ([`crate::nlp::Deadline`]);
//! 3. a motion is handed out only certified: the plan of step 2 when Algorithm I certifies one
//!    ([`ReplanStatus::Replanned`]), else the hardest braking along the path from `(s₀, ṡ₀)`
//!    to rest ([`crate::topp::braking_profile`]), checked against the limits and the predicted
//!    obstacles on the fine time grid, then waiting at rest for
//!    [`ReplanSettings::rest_horizon`] seconds, checked too ([`ReplanStatus::Stopping`]); the
//!    next cycle resumes when a plan to the end exists. When even braking and waiting collide
//!    (or braking cannot keep the limits), [`ReplanStatus::Unsafe`] says which pair, when and
//!    how close, and no motion is handed out.
//!
//! # Example
//! ```
//! use nalgebra::{Matrix3, Vector3};
//! use toppath::experiments::box_conveyor;
//! use toppath::replan::{ConstantVelocityEstimator, ExecutedState, ReplanSettings, ReplanStatus,
//!     Replanner};
//!
//! let model = box_conveyor::robot().unwrap();
//! let (path, limits) = (box_conveyor::path(), box_conveyor::limits(&model));
//! let scene = box_conveyor::scene(&model).unwrap();
//! let settings = ReplanSettings { budget_seconds: 0.05, ..ReplanSettings::default() };
//! let replanner = Replanner::new(&model, &path, &limits, settings).unwrap();
//! // Two measurements of the box, 50 ms apart, and the first estimate 0.5 m/s.
//! let mut estimator = ConstantVelocityEstimator::new(
//!     10, 0.005, Vector3::new(0.5, 0.0, 0.0), Vector3::new(0.1, 0.01, 0.01)).unwrap();
//! estimator.add_measurement(0.0, Vector3::new(0.2, 0.15, 0.3)).unwrap();
//! estimator.add_measurement(0.05, Vector3::new(0.232, 0.15, 0.3)).unwrap();
//! let estimate = estimator.estimate().unwrap();
//! // The box grown by 3 sigma of its predicted position 1 s ahead.
//! let margin = estimate.margin(0.05, 1.05, 3.0);
//! let predicted = scene
//!     .with_obstacle_estimate(0, estimate.motion(Matrix3::identity()).unwrap(), margin)
//!     .unwrap();
//! // The robot is at rest at s = 0 at t = 0.05 s.
//! let plan = replanner.replan(ExecutedState::at_rest(0.05, 0.0), &predicted, None).unwrap();
//! assert!(plan.is_certified());
//! if plan.status == ReplanStatus::Replanned {
//!     assert_eq!(plan.state_at(plan.end_time()).s, 1.0);
//! }
//! ```

mod estimate;
pub mod intervals;
mod plan;
mod replanner;
mod segment;
mod settings;

pub use estimate::{ConstantVelocityEstimator, Estimate};
pub use plan::{ExecutedState, Plan, ReplanStatus, UnsafeReport};
pub use replanner::{ReplanError, Replanner};
pub use segment::PathSegment;
pub use settings::ReplanSettings;
