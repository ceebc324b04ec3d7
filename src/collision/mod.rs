//! Collision avoidance with moving obstacles: problem (13) of Debrouwere et al. (2013) and its
//! Algorithm I.
//!
//! The robot's bodies and the obstacles are unions of convex polyhedra
//! ([`crate::geometry`]). A pair (robot part, obstacle part) is at least `ε` apart at node `k`
//! iff there are `λ, μ ≥ 0` with (eq. 12)
//!
//! ```text
//! −b_r(s_k)ᵀλ − b_o(t_k)ᵀμ ≥ ε,   A_r(s_k)ᵀλ + A_o(t_k)ᵀμ = 0,   ‖A_r(s_k)ᵀλ‖² ≤ 1
//! ```
//!
//! where the robot side is known from the path and the obstacle side depends on the node time
//! `t_k`, a variable of the problem: the NLP is nonconvex ([`transcription`]).
//!
//! [`solve_collision`] runs Algorithm I, one step per file (see [`solve_collision_prepared`]
//! for the list): the free-space problem (5), prepared once ([`crate::topp::FreeSpaceProblem`])
//! and solved by the native backend by default; pairs whose obstacle is at
//! rest decided on a fine grid in `s` before any NLP (their distance does not depend on the
//! timing: clear, or the obstacle cannot be avoided; [`rest_clearances`]), so that only pairs
//! with a moving obstacle enter problem (13), and a scene without one is answered by the
//! free-space motion; a collision-free start from one of three families, each
//! checked on the fine grid (the free-space timing slowed until it clears, the paper's; the
//! free-space timing after a wait at `s = 0`, [`collision_free_delay`]; the time-optimal timing
//! with a pause on the way, [`collision_free_pause`]), or, when none clears, a proof that the
//! obstacles block every motion (a barrier in the plane of path position and time); the
//! collision intervals, from distances on a coarse grid in `s` against
//! the obstacles at the free-space time and over their whole motion (the solution passes each
//! `s` at a time not known in advance: a robot that waits for an obstacle is near it at other
//! `s` than at the free-space timing); the collision solve with constraints only there; then
//! certification on a fine time grid ([`scan_clearance`]) and local tightening where the
//! clearance falls short: missing nodes are added, and where the motion is short between two
//! constrained nodes, a constraint at the closest approach inside the interval (its time an
//! exact expression of the interval's speeds, [`transcription::InteriorPoint`]; where the robot
//! waits in the interval while the obstacle passes, at that moment of the interval's
//! duration, [`transcription::PointClock`]); until
//! certified or a clear status says which pair, where and by how much. On a fine grid the
//! rounds start from the certified motion of a coarse one (`coarse.rs`,
//! [`CollisionSettings::coarse_grid`]).

mod at_rest;
mod barrier;
mod certify;
mod clearance;
mod coarse;
mod displacement;
mod error;
mod intervals;
mod lazy_scan;
mod rounds;
mod scene;
mod separation;
mod settings;
mod solution;
mod solve;
mod start;
mod strategies;
mod tightening;
pub mod transcription;
mod unavoidable;
mod work;

pub use at_rest::{
    rest_check_points, rest_clearances, split_at_rest, unavoidable_pair, AtRestSplit, RestClearance,
};
pub use clearance::{
    pair_distances_at, scan_at_rest, scan_clearance, ClearanceEvaluator, ClearanceScan,
    PairClearance,
};
pub(crate) use displacement::DisplacementBound;
pub use error::CollisionError;
pub use intervals::{collision_ranges, CriticalRanges};
pub use scene::{CollisionScene, PairSpec};
pub use settings::{CollisionBackend, CollisionSettings, CollisionStart};
pub use solution::{
    CollisionSolution, CollisionStatus, ConstrainedPoint, RoundReport, StartPause, StrategyReport,
};
pub(crate) use solve::solve_collision_from_motion;
pub use solve::{
    solve_collision, solve_collision_prepared, solve_collision_warm, solve_collision_with,
    WarmStart,
};
pub use start::{collision_free_delay, collision_free_pause, collision_free_start};
pub use work::{SolveBasis, SolverSpeed, TooMuchWork, WorkEstimate, WorkLimit};
