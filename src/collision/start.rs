//! Algorithm I's collision-free start: the timing the first collision solve starts from.

use crate::path::GeometricPath;
use crate::robot::RobotModel;
use crate::topp::{
    check_times, reachability_profile, CheckSettings, FreeSpaceProblem, Grid, LoweredLimits, Timing,
};

use super::clearance::{keeps_clear, ShortfallHint};
use super::error::CollisionError;
use super::lazy_scan::LazyScan;
use super::scene::CollisionScene;
use super::settings::{CollisionSettings, CollisionStart};
use super::solution::StartPause;

/// A timing a collision solve starts from, and how it was made from the free-space timing.
#[derive(Debug, Clone)]
pub(crate) struct StartTiming {
    pub timing: Timing,
    /// The free-space timing's slowdown factor (1 for a delayed start, NaN for a cold start).
    pub slowdown: f64,
    /// How long the robot waits at rest at `s = 0` first (s).
    pub delay: f64,
    /// Its pause on the way, if any.
    pub pause: Option<StartPause>,
    /// The start keeps every clearance on the fine grid.
    pub clear: bool,
    /// The motion known before the rounds that it is, when it is one ([`super::coarse`]).
    pub prior: Option<PriorMotion>,
}

/// A start that is a motion known before the rounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum PriorMotion {
    /// The certified motion of a solve on this many uniform intervals.
    CoarseGrid(usize),
    /// A motion given by the caller ([`super::solve_collision_warm`]; the previous plan of a
    /// re-plan).
    Given,
}

impl StartTiming {
    /// The free-space timing itself (clear or not: the caller knows).
    pub fn free_space(free: &Timing) -> Self {
        StartTiming {
            timing: free.clone(),
            slowdown: 1.0,
            delay: 0.0,
            pause: None,
            clear: false,
            prior: None,
        }
    }

    /// The wait of a coarse grid's motion moved to one fine interval (`super::coarse`'s
    /// `wait_moved`): its pause, when this start is such a motion.
    pub fn moved_wait(&self) -> Option<StartPause> {
        match self.prior {
            Some(PriorMotion::CoarseGrid(_)) => self.pause,
            _ => None,
        }
    }

    /// A short description for reports, e.g. `"1.50x slower"` or `"waits 0.85 s"`.
    pub fn describe(&self) -> String {
        match self.prior {
            Some(PriorMotion::CoarseGrid(intervals)) => {
                let grid = format!("certified motion of the {intervals}-interval grid");
                return match self.moved_wait() {
                    Some(p) => format!("{grid}, its wait moved to s = {:.3}", p.s),
                    None => grid,
                };
            }
            Some(PriorMotion::Given) => return "the given motion (previous plan)".to_string(),
            None => {}
        }
        if let Some(pause) = self.pause {
            return format!(
                "pause of {:.3} s at s = {:.3} on the way",
                pause.seconds, pause.s
            );
        }
        match (self.delay > 0.0, self.slowdown.is_finite()) {
            (true, _) => format!("free-space motion after waiting {:.3} s", self.delay),
            (false, true) if self.slowdown == 1.0 => "free-space motion itself".to_string(),
            (false, true) => format!("free-space motion {:.2}x slower", self.slowdown),
            (false, false) => "cold constant-speed start".to_string(),
        }
    }
}

/// A way to make a start from the free-space timing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum StartFamily {
    /// The free-space timing slowed uniformly until it clears ([`collision_free_start`]).
    Slowdown,
    /// The free-space timing after a wait at `s = 0` long enough to clear
    /// ([`collision_free_delay`]).
    Delay,
    /// The time-optimal motion with a pause on the way, before the free-space motion's first
    /// shortfall ([`collision_free_pause`]).
    Pause,
    /// The free-space timing 3x slower, clear or not (when no family clears).
    Slowed,
    /// A constant path speed (1/s), clear or not.
    Cold(f64),
}

impl StartFamily {
    /// The families of `settings.start` in the order they are tried: with
    /// [`CollisionStart::ClearedFreeSpace`], the slowdown (the paper's) first, then the delay,
    /// then the pause on the way (its search costs the most).
    /// The slowdown goes first even when the delay is shorter: both reach the same optimum
    /// where the obstacle is passed the same way, and from the slowdown in fewer iterations
    /// (box_conveyor, Table I row 1: 66 against 77, T equal to the last digit). With
    /// [`CollisionStart::ConstantSpeed`], the one cold start.
    pub fn of(settings: &CollisionSettings) -> Vec<StartFamily> {
        match settings.start {
            CollisionStart::ClearedFreeSpace => vec![
                StartFamily::Slowdown,
                StartFamily::Delay,
                StartFamily::Pause,
            ],
            CollisionStart::ConstantSpeed(sdot) => vec![StartFamily::Cold(sdot)],
        }
    }

    /// The start of this family for the moving pairs of `scene`, when it has one shorter than
    /// `max_duration` (s): `None` when the family does not clear (or only later), and for the
    /// slowdown and the delay when the problem starts moving (`ṡ₀ > 0`). `free_scan` is the
    /// clearance scan of the free-space motion against `scene` on the fine grid.
    pub fn start(
        self,
        problem: &FreeSpaceProblem,
        scene: &CollisionScene,
        free_scan: &LazyScan,
        settings: &CollisionSettings,
        max_duration: f64,
    ) -> Result<Option<StartTiming>, CollisionError> {
        let free = free_scan.timing();
        let (model, path) = (problem.model(), problem.path());
        let check = &settings.free_space.check;
        if problem.start_speed() > 0.0 && matches!(self, StartFamily::Slowdown | StartFamily::Delay)
        {
            // A motion that starts moving (a re-plan, [`crate::replan`]) can neither be slowed
            // down as a whole (its start speed is given) nor wait at its start.
            return Ok(None);
        }
        let start =
            match self {
                StartFamily::Slowdown => collision_free_start(model, path, scene, free, check)?
                    .map(|(timing, slowdown)| StartTiming {
                        timing,
                        slowdown,
                        delay: 0.0,
                        pause: None,
                        clear: true,
                        prior: None,
                    }),
                StartFamily::Delay => {
                    let max_delay = max_duration - free.duration();
                    collision_free_delay(model, path, scene, free, check, max_delay)?.map(
                        |(timing, delay)| StartTiming {
                            timing,
                            slowdown: 1.0,
                            delay,
                            pause: None,
                            clear: true,
                            prior: None,
                        },
                    )
                }
                StartFamily::Pause => {
                    let first = free_scan.first_shortfall_interval()?;
                    pause_before(problem, scene, free, check, first, max_duration)?.map(
                        |(timing, pause)| StartTiming {
                            timing,
                            slowdown: f64::NAN,
                            delay: 0.0,
                            pause: Some(pause),
                            clear: true,
                            prior: None,
                        },
                    )
                }
                StartFamily::Slowed => Some(StartTiming {
                    timing: slowed(problem.grid(), free, 3.0)?,
                    slowdown: 3.0,
                    delay: 0.0,
                    pause: None,
                    clear: false,
                    prior: None,
                }),
                StartFamily::Cold(sdot) => Some(cold_start(problem, sdot)?),
            };
        Ok(start.filter(|s| s.timing.duration() < max_duration))
    }
}

/// A cold start: constant path speed `sdot` (within the speed bounds), boundary speeds kept.
fn cold_start(problem: &FreeSpaceProblem, sdot: f64) -> Result<StartTiming, CollisionError> {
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
        delay: 0.0,
        pause: None,
        clear: false,
        prior: None,
    })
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
    let mut hint = ShortfallHint::default();
    let clear = |factor: f64| -> Result<Option<Timing>, CollisionError> {
        let candidate = slowed(&grid, free, factor)?;
        let times = check_times(&candidate, check);
        Ok(keeps_clear(model, path, (&candidate, &times), scene, &mut hint)?.then_some(candidate))
    };
    let factors = [1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0, 6.0, 8.0];
    smallest_clear(factors, 1.0, |below, above| above / below <= 1.05, clear)
}

/// Algorithm I's second collision-free start family: the free-space timing `free` after a wait
/// at rest at `s = 0`, by the shortest delay at which every pair of `scene` keeps its `ε` on the
/// fine time grid `check` (an obstacle that crosses the path early is let through first): the
/// first clear one of 1/20, 1/10, 1/5, 1/3, 1/2, 3/4, 1, 3/2, 2, 3 and 5 times the free-space
/// duration `T` below `max_delay` (s; `f64::INFINITY` for no bound), then bisected against the
/// last colliding one to within `T/40`. Returns the timing and its delay (s), or `None` when no
/// delay below `max_delay` clears or the motion does not start at rest.
pub fn collision_free_delay(
    model: &RobotModel,
    path: &dyn GeometricPath,
    scene: &CollisionScene,
    free: &Timing,
    check: &CheckSettings,
    max_delay: f64,
) -> Result<Option<(Timing, f64)>, CollisionError> {
    if free.b[0] > 0.0 {
        return Ok(None);
    }
    let duration = free.duration();
    let mut hint = ShortfallHint::default();
    let clear = |delay: f64| -> Result<Option<Timing>, CollisionError> {
        let candidate = free.clone().delayed(delay)?;
        let times = check_times(&candidate, check);
        Ok(keeps_clear(model, path, (&candidate, &times), scene, &mut hint)?.then_some(candidate))
    };
    let fractions = [
        0.05,
        0.1,
        0.2,
        1.0 / 3.0,
        0.5,
        0.75,
        1.0,
        1.5,
        2.0,
        3.0,
        5.0,
    ];
    // A NaN bound allows nothing.
    let delays = fractions
        .iter()
        .map(|f| f * duration)
        .take_while(|&d| d < max_delay && !max_delay.is_nan());
    smallest_clear(
        delays,
        0.0,
        |below, above| above - below <= duration / 40.0,
        clear,
    )
}

/// Algorithm I's third collision-free start family, for an obstacle that crosses the path
/// after the robot has started: the time-optimal motion (within the limits of `problem`) that
/// brakes to a crawl on one grid interval before the first shortfall of `free` (the
/// free-space timing), takes a chosen time to cross it (the pause) and resumes, with the
/// shortest pause at which every pair of `scene` keeps its `ε` on the fine time grid `check`.
///
/// The crawl is an exact motion of the grid's discretisation, not a stop: `b ≤ (Δs/w)²` at both
/// ends of the interval makes crossing it take `w` seconds, and the reachability passes
/// ([`reachability_profile`]) give the fastest braking into it and away from it. The places
/// tried are the nodes 1, 1/4, 1/2 and 3/4 of the way back from the first interval where `free`
/// falls short to the start; at each, the pauses 1/20 … 3 times the free-space duration `T`
/// below `max_duration − T` (as [`collision_free_delay`]), the first clear one bisected to
/// within `T/40`; the shortest clear motion over the places is kept. Cost: at most about 60
/// fine-grid clearance checks, most of which stop at an early shortfall.
///
/// Returns the timing and its pause, or `None` when `free` keeps every clearance (no pause is
/// needed), falls short in its first interval (the delay is the family for that) or no pause
/// below `max_duration` (s) clears.
///
/// # Errors
/// As [`scan_clearance`](super::scan_clearance).
pub fn collision_free_pause(
    problem: &FreeSpaceProblem,
    scene: &CollisionScene,
    free: &Timing,
    check: &CheckSettings,
    max_duration: f64,
) -> Result<Option<(Timing, StartPause)>, CollisionError> {
    let times = check_times(free, check);
    let free_scan = LazyScan::new(problem.model(), problem.path(), free, scene, times);
    let first = free_scan.first_shortfall_interval()?;
    pause_before(problem, scene, free, check, first, max_duration)
}

/// [`collision_free_pause`] with the first shortfall interval of `free` known.
fn pause_before(
    problem: &FreeSpaceProblem,
    scene: &CollisionScene,
    free: &Timing,
    check: &CheckSettings,
    first_shortfall: Option<usize>,
    max_duration: f64,
) -> Result<Option<(Timing, StartPause)>, CollisionError> {
    let Some(first) = first_shortfall.filter(|&k| k >= 2) else {
        return Ok(None);
    };
    // The crawl interval [k, k + 1] ends at or before the first short interval.
    let mut places: Vec<usize> = [first - 1, first * 3 / 4, first / 2, first / 4]
        .into_iter()
        .filter(|&k| k >= 1)
        .collect();
    places.dedup();
    let (model, path) = (problem.model(), problem.path());
    let duration = free.duration();
    let mut lowered = problem.lowered().clone();
    let mut best: Option<(Timing, StartPause)> = None;
    let mut hint = ShortfallHint::default();
    for k in places {
        let limit = best.as_ref().map_or(max_duration, |(t, _)| t.duration());
        let clear = |seconds: f64| -> Result<Option<Timing>, CollisionError> {
            let Some(candidate) = paused(problem, &mut lowered, k, seconds) else {
                return Ok(None);
            };
            let clear = candidate.duration() < limit && {
                let times = check_times(&candidate, check);
                keeps_clear(model, path, (&candidate, &times), scene, &mut hint)?
            };
            Ok(clear.then_some(candidate))
        };
        let pauses = [0.05, 0.1, 0.2, 1.0 / 3.0, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0]
            .iter()
            .map(|f| f * duration)
            .take_while(|&w| duration + w < limit);
        let close = |below: f64, above: f64| above - below <= duration / 40.0;
        if let Some((timing, seconds)) = smallest_clear(pauses, 0.0, close, clear)? {
            let s = problem.grid().nodes()[k];
            best = Some((timing, StartPause { s, seconds }));
        }
    }
    Ok(best)
}

/// The time-optimal timing of `problem` that crosses grid interval `[k, k + 1]` in `seconds`
/// (at most): `None` when the limits do not allow it.
fn paused(
    problem: &FreeSpaceProblem,
    lowered: &mut LoweredLimits,
    k: usize,
    seconds: f64,
) -> Option<Timing> {
    let cap = (problem.grid().step(k) / seconds).powi(2);
    capped_at(problem, lowered, k, [cap, cap])
}

/// The time-optimal timing of `problem` within the node bounds `b_max` of `lowered` (a copy of
/// the problem's), with those of nodes `k` and `k + 1` capped at `caps` (and restored after):
/// `None` when the limits do not allow it.
pub(crate) fn capped_at(
    problem: &FreeSpaceProblem,
    lowered: &mut LoweredLimits,
    k: usize,
    caps: [f64; 2],
) -> Option<Timing> {
    let grid = problem.grid();
    let kept = (lowered.b_max[k], lowered.b_max[k + 1]);
    lowered.b_max[k] = kept.0.min(caps[0]);
    lowered.b_max[k + 1] = kept.1.min(caps[1]);
    let profile = reachability_profile(grid, lowered, problem.start_speed(), problem.end_speed());
    (lowered.b_max[k], lowered.b_max[k + 1]) = kept;
    Timing::new(grid, &profile.ok()?.b).ok()
}

/// The search of the start families: the first of `candidates` (increasing) at which `clear`
/// gives a timing, then bisected against the last colliding one (`below` before the first)
/// until `close(below, above)`. Returns the timing and its parameter.
pub(crate) fn smallest_clear(
    candidates: impl IntoIterator<Item = f64>,
    mut below: f64,
    close: impl Fn(f64, f64) -> bool,
    mut clear: impl FnMut(f64) -> Result<Option<Timing>, CollisionError>,
) -> Result<Option<(Timing, f64)>, CollisionError> {
    for candidate in candidates {
        let Some(mut start) = clear(candidate)? else {
            below = candidate;
            continue;
        };
        let mut above = candidate;
        while !close(below, above) {
            let mid = 0.5 * (below + above);
            match clear(mid)? {
                Some(timing) => {
                    start = timing;
                    above = mid;
                }
                None => below = mid,
            }
        }
        return Ok(Some((start, above)));
    }
    Ok(None)
}
