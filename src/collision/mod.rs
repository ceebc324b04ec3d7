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
//! [`solve_collision`] runs Algorithm I: the free-space problem (5), distances on a coarse grid
//! at that timing (the critical pairs and `s`-intervals, with a margin), the collision solve
//! from a collision-free start (the free-space timing slowed until clear, with dual values of a
//! separating plane), then certification on a fine time grid ([`scan_clearance`]) and local
//! tightening where the clearance falls short between nodes, until certified or a clear status
//! says which pair, where and by how much.

mod clearance;
mod error;
mod scene;
mod solve;
pub mod transcription;

pub use clearance::{
    pair_distances_at, scan_clearance, ClearanceEvaluator, ClearanceScan, PairClearance,
};
pub use error::CollisionError;
pub use scene::{CollisionScene, PairSpec};
pub use solve::{
    energy_of, solve_collision, solve_collision_with, CollisionSettings, CollisionSolution,
    CollisionStart, CollisionStatus, RoundReport,
};
