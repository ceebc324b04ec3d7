//! Algorithm I's last step: certification of the final motion on the fine time grid (every
//! pair's clearance and every limit), and the solution that reports it.

use std::time::Instant;

use crate::topp::{
    check_times, check_trajectory, CheckReport, FreeSpaceMotion, FreeSpaceProblem, Timing,
};

use super::at_rest::AtRestSplit;
use super::clearance::{scan_clearance, ClearanceScan, PairClearance};
use super::error::CollisionError;
use super::intervals::CriticalRanges;
use super::rounds::RoundsOutcome;
use super::scene::CollisionScene;
use super::settings::CollisionSettings;
use super::solution::{CollisionSolution, CollisionStatus, ConstrainedPoint, StartPause};

/// The free-space step as Algorithm I takes it: the motion, and its limit check where the
/// caller has one (a [`crate::topp::FreeSpaceSolution`]'s); without one, the motion is checked
/// only where it becomes the answer.
pub(crate) struct FreeStep<'a> {
    pub motion: &'a FreeSpaceMotion,
    pub check: Option<&'a CheckReport>,
    /// When the collision solve began: before its own free-space step where it ran one (a
    /// solution's `total_seconds` counts from here).
    pub started: Instant,
}

/// The limit check of `timing` on the fine grid of `settings`: `known` where the caller has it
/// (the free-space solution's own), else measured.
///
/// # Errors
/// As [`check_trajectory`].
pub(crate) fn limit_check(
    problem: &FreeSpaceProblem,
    settings: &CollisionSettings,
    timing: &Timing,
    known: Option<&CheckReport>,
) -> Result<CheckReport, CollisionError> {
    Ok(match known {
        Some(check) => check.clone(),
        None => check_trajectory(
            problem.model(),
            problem.path(),
            timing,
            problem.limits(),
            &settings.free_space.check,
        )?,
    })
}

/// What every ending of Algorithm I shares: the problem, the scene and its split, the
/// free-space step and the start.
pub(crate) struct Certifier<'a> {
    pub problem: &'a FreeSpaceProblem<'a>,
    /// The full scene (pairs at rest included).
    pub scene: &'a CollisionScene,
    pub split: &'a AtRestSplit,
    pub settings: &'a CollisionSettings,
    pub free: &'a FreeStep<'a>,
    pub start_slowdown: f64,
    /// The start's wait at rest at `s = 0` (s).
    pub start_delay: f64,
    /// The start's pause on the way.
    pub start_pause: Option<StartPause>,
    /// Per pair of the full scene.
    pub intervals: Vec<CriticalRanges>,
    pub started: Instant,
}

impl Certifier<'_> {
    /// The solution with the rounds' final timing: clearances of every pair and limits checked
    /// on the fine grid (a certified status with a limit exceeded or a pair short becomes not
    /// certified), the totals of the rounds. `check` is the limit check of the timing when it
    /// is already known (the free-space motion's). The moving pairs' scan of the last round is
    /// reused: only the pairs at rest are scanned here.
    pub fn certify(
        &self,
        outcome: RoundsOutcome,
        check: Option<&CheckReport>,
    ) -> Result<CollisionSolution, CollisionError> {
        let problem = self.problem;
        let timing = outcome.timing;
        let clearances = self.clearances(&timing, outcome.scan)?;
        let check = limit_check(problem, self.settings, &timing, check)?;
        let (status, message) = self.judge(outcome.status, outcome.message, &check, &clearances);
        let constrained = outcome
            .constrained
            .iter()
            .map(|&(pair, s)| ConstrainedPoint {
                pair: self.split.moving[pair],
                s,
            })
            .collect();
        Ok(CollisionSolution {
            status,
            message,
            duration: timing.duration(),
            energy: problem.energy_of(&timing),
            timing,
            free_space_duration: self.free.motion.duration,
            iterations: outcome.iterations,
            free_space_iterations: self.free.motion.iterations,
            solve_seconds: outcome.solve_seconds,
            total_seconds: self.started.elapsed().as_secs_f64(),
            rounds: outcome.rounds,
            clearances,
            check,
            start_slowdown: self.start_slowdown,
            start_delay: self.start_delay,
            start_pause: self.start_pause,
            strategies: Vec::new(),
            intervals: self.intervals.clone(),
            constrained,
            multipliers: outcome.multipliers,
        })
    }

    /// Every pair's smallest clearance along `timing`, in the full scene's order: the moving
    /// pairs from `moving_scan` (their scan of this timing, when known), the others scanned.
    fn clearances(
        &self,
        timing: &Timing,
        moving_scan: Option<ClearanceScan>,
    ) -> Result<Vec<PairClearance>, CollisionError> {
        let problem = self.problem;
        let times = check_times(timing, &self.settings.free_space.check);
        let scan = |scene: &CollisionScene| {
            scan_clearance(problem.model(), problem.path(), timing, scene, &times)
        };
        let moving = &self.split.moving;
        let (moving_pairs, rest_scene) = match moving_scan {
            Some(scan) => (scan.pairs, self.split.rest_scene(self.scene)),
            // Nothing known: the full scene at once.
            None => return Ok(scan(self.scene)?.pairs),
        };
        let rest_pairs = scan(&rest_scene)?.pairs;
        let (mut moving_pairs, mut rest_pairs) = (moving_pairs.into_iter(), rest_pairs.into_iter());
        let merged = (0..self.scene.pairs().len())
            .map(|i| {
                let mut c = if moving.binary_search(&i).is_ok() {
                    moving_pairs.next()
                } else {
                    rest_pairs.next()
                }
                .expect("one clearance per pair");
                c.pair = i;
                c
            })
            .collect();
        Ok(merged)
    }

    /// The final status and message: a certified solve with a limit exceeded becomes not
    /// certified; an uncertified one says which pair falls short, where and by how much.
    fn judge(
        &self,
        status: CollisionStatus,
        message: String,
        check: &CheckReport,
        clearances: &[PairClearance],
    ) -> (CollisionStatus, String) {
        let (mut status, mut message) = (status, message);
        if status == CollisionStatus::Certified && !check.holds(self.settings.free_space.tolerance)
        {
            status = CollisionStatus::NotCertified;
            message = format!(
                "a limit is exceeded by {:.2e} (relative) on the fine grid",
                check.max_violation()
            );
        }
        if status == CollisionStatus::Certified {
            return (status, message);
        }
        if message.is_empty() {
            message = "not certified".to_string();
        }
        let worst = clearances
            .iter()
            .min_by(|a, b| (a.min_distance - a.eps).total_cmp(&(b.min_distance - b.eps)));
        if let Some(worst) = worst {
            if worst.min_distance < worst.eps - self.settings.clearance_tolerance {
                message.push_str(&format!(
                    "; pair {} comes to {:.5} m at t = {:.4} s, s = {:.4} ({:.5} m short of eps = {} m)",
                    worst.name,
                    worst.min_distance,
                    worst.t,
                    worst.s,
                    worst.eps - worst.min_distance,
                    worst.eps
                ));
            }
        }
        (status, message)
    }
}
