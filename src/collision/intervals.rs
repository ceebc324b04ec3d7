//! Algorithm I, steps 2–3: the collision intervals. Per pair, the ranges of `s` where the robot
//! can come close to the obstacle at some time the motion may pass there; the collision solve
//! constrains the pair at the nodes inside them.

use crate::path::GeometricPath;
use crate::robot::RobotModel;
use crate::topp::{Grid, Timing};

use super::clearance::ClearanceEvaluator;
use super::error::CollisionError;
use super::scene::CollisionScene;
use super::settings::CollisionSettings;

/// Time samples of the interval search's sweep over the obstacle motions, per coarse point.
const SWEEP_SAMPLES: usize = 50;

/// The interval search's time window at `s` is `[t_free(s), t_start(s)]` widened by this
/// fraction of the start duration on each side.
const SWEEP_PAD: f64 = 0.1;

/// Algorithm I's collision intervals (steps 2–3) of one pair, from [`collision_ranges`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CriticalRanges {
    /// The `s`-ranges where the pair is critical, merged and increasing: `[s_{j−1}, s_{j+1}]`
    /// around every coarse point `s_j` where it comes within `ε + interval_margin`; empty when
    /// it never does, and for a pair at rest. The collision solve constrains the pair at the
    /// nodes inside them.
    pub ranges: Vec<(f64, f64)>,
    /// The smallest distance seen at the coarse points over their time windows (m; negative:
    /// penetration depth; NaN when the search did not run, e.g. without intervals); for a pair
    /// at rest, its smallest distance over the path ([`super::rest_clearances`]).
    pub min_distance: f64,
    /// The pair's obstacle is at rest: its distance does not depend on the timing, it was
    /// decided (clear) before any NLP and is never constrained.
    pub at_rest: bool,
}

impl CriticalRanges {
    /// A moving pair the search did not look at (`ranges` as given, NaN distance).
    pub fn unsearched(ranges: Vec<(f64, f64)>) -> Self {
        Self {
            ranges,
            min_distance: f64::NAN,
            at_rest: false,
        }
    }
}

/// Algorithm I's interval search: per pair of `scene`, where on the path it is critical. At
/// each point `s_j` of a coarse grid (`settings.coarse_intervals` intervals) the robot's
/// bodies at `q(s_j)` are compared with the obstacles at 51 times spanning every time the
/// motion may pass `s_j`: from the free-space time `free(s_j)` (no timing is earlier) to the
/// collision-free start's `start(s_j)` (the solve starts there and speeds up), widened by a
/// tenth of the start duration on each side; an obstacle at rest at one time.
/// A pair that comes closer elsewhere in the solution is added by certification.
///
/// # Errors
/// [`CollisionError::Path`] or [`CollisionError::Kinematics`].
pub fn collision_ranges(
    model: &RobotModel,
    path: &dyn GeometricPath,
    scene: &CollisionScene,
    settings: &CollisionSettings,
    free: &Timing,
    start: &Timing,
) -> Result<Vec<CriticalRanges>, CollisionError> {
    collision_ranges_except(model, path, scene, settings, (free, start), &[])
}

/// [`collision_ranges`] for the pairs whose ranges are not `known` (one entry per pair of
/// `scene`, or empty: none known; a known pair keeps its ranges and is not searched, e.g. a
/// re-plan's pair whose previous ranges still apply).
pub(crate) fn collision_ranges_except(
    model: &RobotModel,
    path: &dyn GeometricPath,
    scene: &CollisionScene,
    settings: &CollisionSettings,
    (free, start): (&Timing, &Timing),
    known: &[Option<CriticalRanges>],
) -> Result<Vec<CriticalRanges>, CollisionError> {
    let intervals = settings.coarse_intervals.max(1);
    let coarse: Vec<f64> = (0..=intervals)
        .map(|j| j as f64 / intervals as f64)
        .collect();
    let mut out = vec![
        CriticalRanges {
            ranges: Vec::new(),
            min_distance: f64::INFINITY,
            at_rest: false,
        };
        scene.pairs().len()
    ];
    let searched: Vec<usize> = (0..scene.pairs().len())
        .filter(|&i| known.get(i).is_none_or(Option::is_none))
        .collect();
    let mut evaluator = ClearanceEvaluator::new(model, path, scene);
    let pad = SWEEP_PAD * start.duration().max(free.duration());
    for (j, &s) in coarse.iter().enumerate() {
        if searched.is_empty() {
            break;
        }
        evaluator.place_at(s)?;
        let (t_free, t_start) = (free.time_at_s(s), start.time_at_s(s));
        let earliest = (t_free.min(t_start) - pad).max(0.0);
        let latest = t_free.max(t_start) + pad;
        for &i in &searched {
            let p = &scene.pairs()[i];
            let at_rest = scene.obstacles()[p.obstacle].motion().rest_pose().is_some();
            let samples = if at_rest { 0 } else { SWEEP_SAMPLES };
            let closest = (0..=samples)
                .map(|m| {
                    let t = if at_rest {
                        0.0
                    } else {
                        earliest + (latest - earliest) * m as f64 / SWEEP_SAMPLES as f64
                    };
                    evaluator.pair_distance(i, t)
                })
                .fold(f64::INFINITY, f64::min);
            let pair = &mut out[i];
            pair.min_distance = pair.min_distance.min(closest);
            if closest < p.eps + settings.interval_margin {
                let lo = coarse[j.saturating_sub(1)];
                let hi = coarse[(j + 1).min(intervals)];
                match pair.ranges.last_mut() {
                    Some(last) if lo <= last.1 => last.1 = last.1.max(hi),
                    _ => pair.ranges.push((lo, hi)),
                }
            }
        }
    }
    for (pair, known) in out.iter_mut().zip(known) {
        if let Some(known) = known {
            pair.clone_from(known);
        }
    }
    Ok(out)
}

/// Every moving pair of `scene` critical everywhere (`[(0, 1)]`): the problem without intervals.
pub fn everywhere(scene: &CollisionScene) -> Vec<CriticalRanges> {
    vec![CriticalRanges::unsearched(vec![(0.0, 1.0)]); scene.pairs().len()]
}

/// The nodes of `grid` to constrain per pair: those inside the pair's critical ranges.
pub(crate) fn nodes_in_ranges(grid: &Grid, ranges: &[CriticalRanges]) -> Vec<Vec<bool>> {
    ranges
        .iter()
        .map(|pair| {
            grid.nodes()
                .iter()
                .map(|&s| pair.ranges.iter().any(|&(lo, hi)| s >= lo && s <= hi))
                .collect()
        })
        .collect()
}
