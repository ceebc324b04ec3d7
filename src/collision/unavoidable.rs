//! Algorithm I's proofs that a moving obstacle cannot be avoided, decided before any NLP from
//! what every motion must do: every motion is at `q(0)` at `t = 0`, and every motion ends at
//! `q(1)` no earlier than the free-space duration `T_free` (the fastest motion on this grid and
//! with these limits; waiting only adds time). So a pair short of its `ε` at `q(0)` with the
//! obstacle where it is at `t = 0`, or at `q(1)` with an obstacle that rests there from a time
//! `≤ T_free` on, collides in every motion. Only such a proof makes a motion
//! [`super::CollisionStatus::CannotBeAvoided`]; pairs at rest are decided by
//! [`super::at_rest`].

use crate::topp::FreeSpaceProblem;

use super::clearance::ClearanceEvaluator;
use super::error::CollisionError;
use super::scene::CollisionScene;
use super::settings::CollisionSettings;

/// Why a pair cannot be avoided.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Unavoidable {
    /// Pair index in the scene given.
    pub pair: usize,
    /// Its distance there (m).
    pub distance: f64,
    /// The proof, as a sentence.
    pub reason: String,
}

/// The first pair of `scene` (moving pairs) that no motion of `problem` avoids, with its proof,
/// or `None`. `free_duration` is the free-space `T` (s).
///
/// # Errors
/// [`CollisionError::Path`] or [`CollisionError::Kinematics`].
pub(crate) fn unavoidable_moving_pair(
    problem: &FreeSpaceProblem,
    scene: &CollisionScene,
    settings: &CollisionSettings,
    free_duration: f64,
) -> Result<Option<Unavoidable>, CollisionError> {
    let mut evaluator = ClearanceEvaluator::new(problem.model(), problem.path(), scene);
    let short = |d: f64, eps: f64| d < eps - settings.clearance_tolerance;
    evaluator.place_at(0.0)?;
    for (i, p) in scene.pairs().iter().enumerate() {
        let d = evaluator.pair_distance(i, 0.0);
        if short(d, p.eps) {
            return Ok(Some(Unavoidable {
                pair: i,
                distance: d,
                reason: format!(
                    "at t = 0 the obstacle is {d:.5} m from the robot at its start configuration \
                     q(0) (needs eps = {} m), where every motion starts",
                    p.eps
                ),
            }));
        }
    }
    evaluator.place_at(1.0)?;
    for (i, p) in scene.pairs().iter().enumerate() {
        let motion = scene.obstacles()[p.obstacle].motion();
        let Some((from, pose)) = motion.final_rest() else {
            continue;
        };
        let d = evaluator.pair_distance_to(i, &pose);
        if from <= free_duration && short(d, p.eps) {
            return Ok(Some(Unavoidable {
                pair: i,
                distance: d,
                reason: format!(
                    "the obstacle rests {d:.5} m from the robot's end configuration q(1) (needs \
                     eps = {} m) from t = {from:.4} s on, and no motion arrives before \
                     T = {free_duration:.4} s (the fastest on this grid)",
                    p.eps
                ),
            }));
        }
    }
    Ok(None)
}
