//! Grid independence: on a fine grid, Algorithm I first solves on a coarse uniform grid and
//! starts the fine rounds from the certified coarse motion.
//!
//! Within an interval of constant path acceleration `b = ṡ²` is linear in `s`, so the coarse
//! motion evaluated at the fine nodes is the same motion (exactly, where every coarse node is a
//! fine node), which the coarse certification checked on the same fine time grid. The fine
//! rounds start from it; where they certify nothing shorter, the coarse motion itself,
//! certified again on the fine grid, is the answer. So a finer grid that holds every coarse
//! node never answers worse than the coarse one. (One that does not can lose the coarse
//! motion's wait at a coarse node inside a fine interval: N = 120 from 50 answers 1.567 s,
//! BENCHMARKS.md §19.) Where the coarse motion waits for an obstacle and the objective weighs
//! the cumulative time, the rounds start from it with the wait moved to the fine place that
//! the coarse grid cannot resolve ([`wait_moved`]), and the moment of the wait where the
//! obstacle comes closest is constrained from their first round ([`wait_moments`]).
//! box_conveyor row 1 answers its own optimum at every N: 1.556470 s at N = 200, 1.556355 s at
//! 500, 1.556402 s at 1000, against the coarse 1.557235 s, in 169, 127 and 112 iterations, the
//! coarse solve's 66
//! included (BENCHMARKS.md §18, §19).

use crate::nlp::{NlpSolver, SolveMonitor};
use crate::topp::{check_times, FreeSpaceProblem, GridSpec, LoweredLimits, Timing};

use super::clearance::{
    clears_within, keeps_clear, scan_at_rest, ClearanceEvaluator, ShortfallHint,
};
use super::displacement::part_travel;
use super::error::CollisionError;
use super::rounds::{Seed, WaitMoment};
use super::scene::CollisionScene;
use super::settings::CollisionSettings;
use super::solution::StartPause;
use super::solution::StrategyReport;
use super::solve::solve_collision_from_motion;
use super::start::{capped_at, smallest_clear, PriorMotion, StartTiming};
use super::tightening::{time_fraction, TIME_CLOCK_TRAVEL};
use super::transcription::cumulative_time_weight;

/// A motion known before the rounds: what the coarse solve spent (a strategy of the fine solve's
/// report) and, when it certified a motion (or a motion was given), the fine start from it.
#[derive(Default)]
pub(crate) struct PriorStart {
    /// The coarse solve's report (`None` for a given motion, which took no solve).
    pub report: Option<StrategyReport>,
    pub start: Option<StartTiming>,
    /// A clear motion that is an answer as it is, and the rounds' second start when those from
    /// `start` certify nothing shorter than it (the coarse motion, when they start from it
    /// with its wait moved).
    pub also_clear: Option<StartTiming>,
    /// What a given motion's solve leaves its rounds (nothing for a coarse grid's motion).
    pub seed: Seed,
}

/// The coarse solve on the grid of [`coarse_grid_of`] (`settings.coarse_grid` uniform intervals,
/// or a grid of about as many nested in the fine grid) and the start of the fine rounds from
/// its certified motion; `None` without a coarse grid, for a fine grid of at most twice
/// as many intervals, or when the coarse free-space step fails. `scene` is the whole scene (the
/// coarse solve splits it again), `moving` its moving pairs, which the start must keep clear of
/// on the fine time grid of `problem`.
///
/// # Errors
/// As [`super::solve_collision_prepared`].
pub(crate) fn coarse_start(
    solver: &dyn NlpSolver,
    problem: &FreeSpaceProblem,
    (scene, moving): (&CollisionScene, &CollisionScene),
    settings: &CollisionSettings,
    monitor: &mut dyn SolveMonitor,
) -> Result<Option<PriorStart>, CollisionError> {
    let Some(grid) = coarse_grid_of(problem.grid().nodes(), settings.coarse_grid) else {
        return Ok(None);
    };
    let intervals = grid.intervals();
    let mut coarse = settings.clone();
    coarse.free_space.grid = grid;
    coarse.coarse_grid = None;
    let coarse_problem = FreeSpaceProblem::new(
        problem.model(),
        problem.path(),
        problem.limits(),
        &coarse.free_space,
    )?;
    let free = coarse_problem.solve_motion()?;
    if !free.status.is_success() {
        return Ok(None);
    }
    let solution =
        solve_collision_from_motion(solver, &coarse_problem, &free, scene, &coarse, monitor)?;
    let report = StrategyReport::of(
        format!("coarse solve on {intervals} intervals"),
        false,
        &solution,
    );
    if !solution.is_certified() {
        return Ok(Some(PriorStart {
            report: Some(report),
            start: None,
            also_clear: None,
            seed: Seed::default(),
        }));
    }
    let start = prior_start(
        problem,
        moving,
        settings,
        &solution.timing,
        PriorMotion::CoarseGrid(intervals),
    )?;
    // Where the coarse motion waits for an obstacle and the objective has a cumulative time
    // term, the rounds start from it with the wait moved to one fine interval; the coarse
    // motion stays a clear answer as it is, and the next start. (T_cum makes the optimum wait
    // as far along the path as keeps clear, a place the coarse grid cannot resolve finer than
    // its interval; with γ_t = 0 every place of the wait gives the same T, and the rounds from
    // the coarse motion took fewer iterations: 60, 51, 48 against 82, 66, 61 at N = 200, 500,
    // 1000.)
    let moved = if start.clear && settings.gamma_t > 0.0 {
        wait_moved(problem, moving, settings, &start, 1.0 / intervals as f64)?
    } else {
        None
    };
    let (start, also_clear) = match moved {
        Some(moved) => (moved, Some(start)),
        None => (start, None),
    };
    Ok(Some(PriorStart {
        report: Some(report),
        start: Some(start),
        also_clear,
        seed: Seed::default(),
    }))
}

/// A fine interval that the robot crosses more than this many times slower than its speed
/// bound allows is part of a wait.
const WAIT_SLOWDOWN: f64 = 10.0;

/// The crawl durations tried at a place, in coarse wait durations (the first that keeps clear
/// is bisected against the one before).
const CRAWL_FACTORS: [f64; 6] = [0.5, 0.75, 1.0, 1.25, 1.5, 2.0];

/// The coarse motion `coarse` (on the fine grid of `problem`) with its wait for an obstacle
/// moved to one fine interval, at the place of the lowest objective that keeps every clearance
/// of `moving` on the fine time grid: `None` when it does not wait, or no place keeps clear.
///
/// On a coarse grid the robot waits by crawling across a whole coarse interval
/// (`coarse_step`, in `s`); the fine optimum stops at a fine node and eases across the next
/// fine interval, often further on (box_conveyor row 1: the coarse motion crawls over
/// s = 0.46 … 0.48, the 1000-interval optimum waits at 0.494). Its rounds from the coarse
/// motion spent most of their iterations moving the wait there: 404 in the first round at
/// N = 1000, 71 from the wait moved to 0.493 (BENCHMARKS.md §18), and 46 in its only round
/// with the wait's moment constrained from the start ([`wait_moments`], §19).
///
/// The wait is the longest run of fine intervals crossed [`WAIT_SLOWDOWN`] times slower than
/// their speed bound allows. A moved motion is the fastest (reachability passes) that follows
/// the coarse motion's speeds more than a coarse interval away from the wait, is free of them
/// nearer, stops at the place and eases across its interval in the shortest crawl that keeps
/// clear ([`CRAWL_FACTORS`] times the coarse wait, bisected). The places run back from one
/// coarse interval past the wait to its start; the search stops where the objective of the
/// clear motions rises again (earlier places wait further behind).
fn wait_moved(
    problem: &FreeSpaceProblem,
    moving: &CollisionScene,
    settings: &CollisionSettings,
    coarse: &StartTiming,
    coarse_step: f64,
) -> Result<Option<StartTiming>, CollisionError> {
    let (grid, timing) = (problem.grid(), &coarse.timing);
    let nodes = grid.nodes();
    let lowered = problem.lowered();
    let n = grid.intervals();
    // Per interval: its duration over the fastest crossing its speed bounds allow.
    let slowdown: Vec<f64> = (0..n)
        .map(|k| {
            let fastest = grid.step(k) / lowered.b_max[k].min(lowered.b_max[k + 1]).sqrt();
            (timing.t[k + 1] - timing.t[k]) / fastest
        })
        .collect();
    let Some(slowest) = (0..n).max_by(|&a, &b| slowdown[a].total_cmp(&slowdown[b])) else {
        return Ok(None);
    };
    if slowdown[slowest] < WAIT_SLOWDOWN {
        return Ok(None);
    }
    let waits = |k: &usize| slowdown[*k] >= WAIT_SLOWDOWN;
    let first = (0..=slowest)
        .rev()
        .take_while(waits)
        .last()
        .unwrap_or(slowest);
    let last = (slowest..n).take_while(waits).last().unwrap_or(slowest);
    let seconds = timing.t[last + 1] - timing.t[first];
    let (free_from, free_to) = (nodes[first] - coarse_step, nodes[last + 1] + coarse_step);
    let mut capped = lowered.clone();
    for (k, cap) in capped.b_max.iter_mut().enumerate() {
        if nodes[k] < free_from || nodes[k] > free_to {
            *cap = cap.min(timing.b[k]);
        }
    }
    let latest = grid.interval_of(free_to.min(1.0)).min(n - 2);
    let (model, path) = (problem.model(), problem.path());
    let mut hint = ShortfallHint::default();
    let mut best: Option<(StartTiming, f64)> = None;
    for k in (first.max(1)..=latest).rev() {
        let clear = |crawl: f64| -> Result<Option<Timing>, CollisionError> {
            let Some(candidate) = waiting_at(problem, &mut capped, k, crawl)
                .and_then(|c| c.delayed(coarse.delay).ok())
            else {
                return Ok(None);
            };
            let times = check_times(&candidate, &settings.free_space.check);
            let kc = keeps_clear(model, path, (&candidate, &times), moving, &mut hint)?;
            Ok(kc.then_some(candidate))
        };
        let crawls = CRAWL_FACTORS.iter().map(|f| f * seconds);
        let close = |below: f64, above: f64| above - below <= seconds / 40.0;
        let Some((timing, crawl)) = smallest_clear(crawls, 0.0, close, clear)? else {
            continue;
        };
        let value = objective(problem, settings, &timing);
        if best.as_ref().is_some_and(|(_, v)| value >= *v) {
            // Earlier places wait longer on the path behind: the objective rises from here.
            break;
        }
        let start = StartTiming {
            delay: coarse.delay,
            timing,
            slowdown: f64::NAN,
            pause: Some(StartPause {
                s: nodes[k],
                seconds: crawl,
            }),
            clear: true,
            prior: coarse.prior,
        };
        best = Some((start, value));
    }
    Ok(best.map(|(start, _)| start))
}

/// The fastest timing of `problem` within the node bounds `capped` that comes to a stop at node
/// `k` and crosses interval `[k, k + 1]` from rest in `seconds` (`b_k ≈ 0`,
/// `b_{k+1} ≤ (2Δs/seconds)²`): the robot waits at `s_k` and eases into the interval, as the
/// fine optimum does; `None` when the limits do not allow it.
fn waiting_at(
    problem: &FreeSpaceProblem,
    capped: &mut LoweredLimits,
    k: usize,
    seconds: f64,
) -> Option<Timing> {
    let ds = problem.grid().step(k);
    let caps = [
        STOPPED * (ds / seconds).powi(2),
        (2.0 * ds / seconds).powi(2),
    ];
    capped_at(problem, capped, k, caps)
}

/// `b` at the node where the moved wait stops, in units of `(Δs / crawl)²` (not zero: the
/// interval times stay finite).
const STOPPED: f64 = 1e-6;

/// The objective of problem (13) at `timing`: `T + γ_t T_cum + γ_E E`.
fn objective(problem: &FreeSpaceProblem, settings: &CollisionSettings, timing: &Timing) -> f64 {
    let grid = problem.grid();
    let cumulative: f64 = (0..=grid.intervals())
        .map(|k| cumulative_time_weight(grid, k) * timing.t[k])
        .sum();
    let energy = if settings.gamma_e == 0.0 {
        0.0
    } else {
        problem.energy_of(timing)
    };
    timing.duration() + settings.gamma_t * cumulative + settings.gamma_e * energy
}

/// A grid of `intervals` starts from the certified motion of the coarse grid `coarse_grid`
/// (intervals), which stays the answer when its own rounds certify nothing shorter: with a
/// coarse grid, for a grid of more than twice as many intervals.
pub(crate) fn starts_from_coarse_grid(intervals: usize, coarse_grid: Option<usize>) -> bool {
    coarse_grid.is_some_and(|c| intervals > 2 * c)
}

/// The coarse grid the fine grid `nodes` starts from, for the configured `coarse_grid` (`None`:
/// no coarse solve, as [`starts_from_coarse_grid`] decides), every node of it a fine node: the
/// uniform grid of the configured size when the fine grid holds its nodes; else the uniform
/// grid of the nearest size (the smaller of two as near) from a third of it up to less than
/// half the fine grid's intervals whose nodes it holds; else the fine nodes nearest to the
/// configured uniform grid's. Only on such a nested grid is the coarse motion the same motion
/// on the fine grid (a wait at a coarse node inside a fine interval is lost otherwise: N = 120
/// from the uniform 50 answered 1.5674 s in 1384 iterations, from 40 1.5566 s; N = 149 from the
/// uniform 50 1.5581 s, from its own nodes nearest to them 1.5571 s; BENCHMARKS.md §20).
pub(crate) fn coarse_grid_of(nodes: &[f64], coarse_grid: Option<usize>) -> Option<GridSpec> {
    let intervals = nodes.len().saturating_sub(1);
    let configured = coarse_grid.filter(|&c| starts_from_coarse_grid(intervals, Some(c)))?;
    let nearest_node = |s: f64| {
        let at = nodes.partition_point(|&v| v < s).min(intervals);
        if at > 0 && s - nodes[at - 1] < nodes[at] - s {
            at - 1
        } else {
            at
        }
    };
    let nested = |d: usize| {
        (1..d).all(|k| {
            let s = k as f64 / d as f64;
            (nodes[nearest_node(s)] - s).abs() <= NESTED_NODE
        })
    };
    if nested(configured) {
        return Some(GridSpec::Uniform(configured));
    }
    let smallest = configured.div_ceil(3).max(2);
    let nearest = (smallest..intervals.div_ceil(2))
        .filter(|&d| starts_from_coarse_grid(intervals, Some(d)) && nested(d))
        .min_by_key(|&d| (d.abs_diff(configured), d));
    if let Some(d) = nearest {
        return Some(GridSpec::Uniform(d));
    }
    let mut subset: Vec<usize> = (0..=configured)
        .map(|j| nearest_node(j as f64 / configured as f64))
        .collect();
    subset.dedup();
    Some(GridSpec::Nodes(
        subset.into_iter().map(|i| nodes[i]).collect(),
    ))
}

/// How close a fine node is to a coarse one to be the same node (path parameter).
const NESTED_NODE: f64 = 1e-12;

/// The start of the rounds from a motion known before the solve (`motion`, a timing of the same
/// path on any grid: a coarse grid's certified motion or a given one, e.g. the previous plan of
/// a re-plan), on the grid of `problem`, with whether it keeps every clearance of `moving` on the
/// fine time grid (then it is a candidate answer as it is).
///
/// # Errors
/// As [`super::scan_clearance`]; a motion that cannot be put on the grid (zero speed at both
/// ends of an interval) is [`CollisionError::FreeSpace`].
pub(crate) fn prior_start(
    problem: &FreeSpaceProblem,
    moving: &CollisionScene,
    settings: &CollisionSettings,
    motion: &Timing,
    prior: PriorMotion,
) -> Result<StartTiming, CollisionError> {
    let timing = refined(motion, problem)?;
    let times = check_times(&timing, &settings.free_space.check);
    let tolerance = settings.clearance_tolerance;
    let clear = clears_within(
        problem.model(),
        problem.path(),
        &timing,
        moving,
        (&times, tolerance),
    )?;
    Ok(StartTiming {
        delay: timing.t[0],
        timing,
        slowdown: f64::NAN,
        pause: None,
        clear,
        prior: Some(prior),
    })
}

/// The motion of `coarse` on the grid of `problem`: `b` interpolated linearly in `s` (exact
/// within each coarse interval), the start delay kept.
fn refined(coarse: &Timing, problem: &FreeSpaceProblem) -> Result<Timing, CollisionError> {
    let b: Vec<f64> = problem
        .grid()
        .nodes()
        .iter()
        .map(|&s| {
            let k = coarse
                .s
                .partition_point(|&x| x <= s)
                .clamp(1, coarse.s.len() - 1)
                - 1;
            let (s0, s1) = (coarse.s[k], coarse.s[k + 1]);
            let u = ((s - s0) / (s1 - s0)).clamp(0.0, 1.0);
            coarse.b[k] + u * (coarse.b[k + 1] - coarse.b[k])
        })
        .collect();
    Ok(Timing::new(problem.grid(), &b)?.delayed(coarse.t[0])?)
}

/// The moments of the moved wait of `start` to constrain from the first round, on the time
/// clock. The start stops at a fine node and eases out across the next interval while the
/// obstacle passes; the optimum of the rounds eases into a stop one interval further on and
/// waits there (box_conveyor row 1 at N = 500 and 1000), where its first round fell short
/// inside that interval (0.8 mm at N = 1000, at 86 % of its duration) and a second round, from
/// cold, took 112 iterations. So each pair of `moving` that comes within [`WAIT_NEAR`] times
/// its `ε` of its obstacle while the robot rests at the far node of the start's wait, over the
/// wait's times, gets a point in the interval after the wait, at the fraction of the wait's
/// duration where it comes closest. Only where the robot part moves at most
/// [`TIME_CLOCK_TRAVEL`] of `ε` across that interval: the point asks for that travel more (as
/// tightening's points on the time clock do).
pub(crate) fn wait_moments(
    problem: &FreeSpaceProblem,
    moving: &CollisionScene,
    settings: &CollisionSettings,
    start: &StartTiming,
) -> Result<Vec<WaitMoment>, CollisionError> {
    let (grid, timing) = (problem.grid(), &start.timing);
    let Some(pause) = start.moved_wait() else {
        return Ok(Vec::new());
    };
    let wait = grid.interval_of(pause.s);
    let next = wait + 1;
    if next >= grid.intervals() {
        return Ok(Vec::new());
    }
    let (t_k, t_next) = (timing.t[wait], timing.t[next]);
    let times: Vec<f64> = check_times(timing, &settings.free_space.check)
        .into_iter()
        .filter(|t| (t_k..=t_next).contains(t))
        .collect();
    let (model, path, nodes) = (problem.model(), problem.path(), grid.nodes());
    let at_rest = scan_at_rest(model, path, moving, nodes[next], &times)?;
    let mut evaluator = ClearanceEvaluator::new(model, path, moving);
    let poses = [
        evaluator.place_at(nodes[next])?.to_vec(),
        evaluator.place_at(nodes[next + 1])?.to_vec(),
    ];
    let mut moments = Vec::new();
    for (pair, (p, closest)) in moving.pairs().iter().zip(&at_rest).enumerate() {
        let travel = part_travel(moving, pair, &poses[0], &poses[1]);
        if closest.min_distance < WAIT_NEAR * p.eps
            && closest.t.is_finite()
            && travel <= TIME_CLOCK_TRAVEL * p.eps
        {
            moments.push(WaitMoment {
                pair,
                interval: next,
                theta: 0.5,
                phi: time_fraction(closest.t, t_k, t_next),
                extra_eps: travel,
            });
        }
    }
    Ok(moments)
}

/// A pair is constrained at a wait's moment when it comes within this many times its `ε` of
/// its obstacle while the robot rests there.
const WAIT_NEAR: f64 = 2.0;

#[cfg(test)]
mod tests {
    use super::coarse_grid_of;
    use crate::topp::{Grid, GridSpec};

    fn uniform(n: usize) -> Vec<f64> {
        Grid::uniform(n).unwrap().nodes().to_vec()
    }

    /// The configured coarse grid where the fine grid holds its nodes; else the nearest nested
    /// uniform size from a third of it to less than half the fine grid (the smaller of two as
    /// near); else the fine nodes nearest to the configured grid's; none for a fine grid of at
    /// most twice it.
    #[test]
    fn the_coarse_grid_is_nested_in_the_fine_one() {
        let at_50 = |n: usize| coarse_grid_of(&uniform(n), Some(50));
        let uniform_of = |n: usize| Some(GridSpec::Uniform(n));
        assert_eq!(at_50(100), None);
        assert_eq!(at_50(1000), uniform_of(50));
        assert_eq!(at_50(150), uniform_of(50));
        assert_eq!(at_50(120), uniform_of(40)); // 40 and 60 (not below half of 120)
        assert_eq!(at_50(110), uniform_of(22)); // 22 and 55 (not below half)
        assert_eq!(at_50(180), uniform_of(45)); // 45 and 60
        assert_eq!(at_50(330), uniform_of(55));
        assert_eq!(coarse_grid_of(&uniform(1000), None), None);
        // 113 is prime; 106 = 2 · 53, and 2 is below a third of 50: 50 intervals of its nodes
        for n in [113, 106] {
            let fine = uniform(n);
            let Some(GridSpec::Nodes(nodes)) = at_50(n) else {
                panic!("N = {n}: {:?}", at_50(n));
            };
            assert_eq!(nodes.len(), 51, "N = {n}");
            assert!(nodes.windows(2).all(|w| w[0] < w[1]));
            for (j, s) in nodes.iter().enumerate() {
                assert!(fine.contains(s), "N = {n}: {s} is no fine node");
                let off = (s - j as f64 / 50.0).abs();
                assert!(off <= 0.5 / n as f64 + 1e-12, "N = {n}: node {j} at {s}");
            }
        }
        // Given nodes: the uniform coarse nodes must be among them.
        let mut nodes = uniform(120);
        nodes.insert(1, 0.001);
        assert_eq!(coarse_grid_of(&nodes, Some(50)), uniform_of(40));
    }
}
