//! Algorithm I's collision-free start: the timing the first collision solve starts from.

use crate::path::GeometricPath;
use crate::robot::RobotModel;
use crate::topp::{check_times, CheckSettings, FreeSpaceProblem, Grid, Timing};

use super::clearance::keeps_clear;
use super::error::CollisionError;
use super::scene::CollisionScene;
use super::settings::{CollisionSettings, CollisionStart};

/// The first collision solve's start timing and the slowdown of the free-space timing it is
/// (NaN for a cold start).
pub(crate) struct StartTiming {
    pub timing: Timing,
    pub slowdown: f64,
}

/// The start of `settings.start` for the moving pairs of `scene`: the cleared free-space
/// timing (or, when even 8x slower collides, 3x slower, and the solver tries from there), or the
/// cold constant-speed start.
pub(crate) fn start_timing(
    problem: &FreeSpaceProblem,
    scene: &CollisionScene,
    free: &Timing,
    settings: &CollisionSettings,
) -> Result<StartTiming, CollisionError> {
    let (model, path) = (problem.model(), problem.path());
    match settings.start {
        CollisionStart::ClearedFreeSpace => {
            let check = &settings.free_space.check;
            Ok(
                match collision_free_start(model, path, scene, free, check)? {
                    Some((timing, slowdown)) => StartTiming { timing, slowdown },
                    // No slowed timing clears: start from a slow one and let the solver try.
                    None => StartTiming {
                        timing: slowed(problem.grid(), free, 3.0)?,
                        slowdown: 3.0,
                    },
                },
            )
        }
        CollisionStart::ConstantSpeed(sdot) => {
            // A cold start: constant path speed (within the speed bounds), boundary speeds kept.
            let grid = problem.grid();
            let n = grid.intervals();
            let b_max = &problem.lowered().b_max;
            let b: Vec<f64> = (0..=n)
                .map(|k| match k {
                    0 => problem.start_speed().powi(2),
                    k if k == n => problem.end_speed().powi(2),
                    k => (sdot * sdot).min(b_max[k]),
                })
                .collect();
            Ok(StartTiming {
                timing: Timing::new(grid, &b)?,
                slowdown: f64::NAN,
            })
        }
    }
}

/// The time-scaled copy of `timing`: `b / α²` (the same path `α` times slower).
fn slowed(grid: &Grid, timing: &Timing, factor: f64) -> Result<Timing, CollisionError> {
    let b: Vec<f64> = timing.b.iter().map(|b| b / (factor * factor)).collect();
    Ok(Timing::new(grid, &b)?)
}

/// Algorithm I's collision-free start: the free-space timing `free` slowed uniformly (`ṡ`
/// divided by the factor) by the smallest factor at which every pair of `scene` keeps its `ε`
/// on the fine time grid `check`: the first clear one of 1, 1.25, 1.5, 2, 2.5, 3, 4, 6 and 8,
/// then bisected against the last colliding one to within 5 % (the closer the start is to the
/// optimum, the fewer iterations). Returns the timing and its factor, or `None` when even 8×
/// slower collides (e.g. an obstacle that waits on the path).
pub fn collision_free_start(
    model: &RobotModel,
    path: &dyn GeometricPath,
    scene: &CollisionScene,
    free: &Timing,
    check: &CheckSettings,
) -> Result<Option<(Timing, f64)>, CollisionError> {
    let grid = Grid::from_nodes(free.s.clone())?;
    let clear = |factor: f64| -> Result<Option<Timing>, CollisionError> {
        let candidate = slowed(&grid, free, factor)?;
        let times = check_times(&candidate, check);
        Ok(keeps_clear(model, path, &candidate, scene, &times)?.then_some(candidate))
    };
    let mut below = 1.0;
    for factor in [1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0, 6.0, 8.0] {
        let Some(mut start) = clear(factor)? else {
            below = factor;
            continue;
        };
        let mut above = factor;
        while factor > 1.0 && above / below > 1.05 {
            let mid = 0.5 * (below + above);
            match clear(mid)? {
                Some(candidate) => {
                    start = candidate;
                    above = mid;
                }
                None => below = mid,
            }
        }
        return Ok(Some((start, above)));
    }
    Ok(None)
}
