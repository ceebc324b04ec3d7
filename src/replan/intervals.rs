//! Algorithm I's collision intervals carried from one re-plan to the next where they still
//! apply, instead of being searched again on every cycle.
//!
//! The interval search marks the path positions where a pair comes within
//! `ε + interval_margin` of its obstacle's prediction. When the new prediction of that obstacle
//! lies within `δ` of the one the ranges were searched against (every point of the obstacle
//! part, at every time of the plan, by the displacement bound of the clearance scans) and the
//! pair's `ε` grew by at most `Δε`, then every position where the pair now comes within
//! `ε' + interval_margin − δ − Δε` of the obstacle lies inside the old ranges. The ranges are
//! kept while `δ + Δε` is at most half the margin ([`STILL_APPLIES`]); otherwise the pair is
//! searched again. Each kept range keeps the prediction it was searched against, so the
//! allowance does not accumulate over cycles. The time windows of the search are those of the
//! search that made the ranges; certification adds any place the solution comes closer
//! elsewhere, as for searched ranges. A kept range is widened to the points of the new
//! segment's coarse search grid around it, as a search on the segment draws its ranges.
//!
//! Off by default ([`super::ReplanSettings::carry_intervals`]): the search costs about 0.3 ms
//! per re-plan on box_conveyor, and on `examples/online_box.rs` the carried ranges, which
//! differ from a new search's by a coarse interval here and there, took more iterations (529
//! against 419 over the 32 cycles without a budget; kept exactly as searched, without the
//! widening, 1116 with one cycle of 651).

use crate::collision::{
    CollisionScene, CollisionSettings, CollisionSolution, CriticalRanges, DisplacementBound,
};
use crate::geometry::Motion;
use crate::robot::RobotModel;

use super::plan::{ExecutedState, Plan};
use super::segment::PathSegment;

/// Ranges are kept while the prediction's displacement and the growth of `ε` stay within this
/// fraction of the interval search's margin.
pub const STILL_APPLIES: f64 = 0.5;

/// The collision intervals of one pair and what they were searched against.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchedRanges {
    /// The critical ranges of the whole path's `s`, increasing.
    pub ranges: Vec<(f64, f64)>,
    /// The pair's `ε` in that search (m).
    pub eps: f64,
    /// The pair's obstacle motion in that search, on the obstacles' clock.
    pub obstacle: Motion,
}

/// What a re-plan's solve knew of the intervals: per pair of the scene, the previous ranges
/// that still apply (on the segment's `σ`), for [`crate::collision::WarmStart::intervals`],
/// and the records they came from.
pub(crate) struct CarriedRanges {
    pub on_segment: Vec<Option<CriticalRanges>>,
    pub records: Vec<Option<SearchedRanges>>,
}

impl CarriedRanges {
    /// Nothing carried, for `pairs` pairs.
    pub fn none(pairs: usize) -> Self {
        Self {
            on_segment: vec![None; pairs],
            records: vec![None; pairs],
        }
    }
}

/// The previous plan's ranges that still apply to `scene` (obstacles' clock) from `state` on
/// the rest of the path `segment`, per pair of `scene`, each widened to the points of the
/// segment's coarse search grid around it (as a search on the segment would draw it); none
/// when the plan has no ranges for a scene of this many pairs.
pub(crate) fn carried_ranges(
    model: &RobotModel,
    scene: &CollisionScene,
    (previous, state, segment): (&Plan, &ExecutedState, &PathSegment),
    settings: &CollisionSettings,
) -> CarriedRanges {
    let (interval_margin, rate_hz) = (settings.interval_margin, settings.free_space.check.rate_hz);
    let coarse = settings.coarse_intervals.max(1) as f64;
    let pairs = scene.pairs().len();
    if previous.intervals.len() != pairs {
        return CarriedRanges::none(pairs);
    }
    // The times the new plan may pass the ranges: the previous plan's rest, widened as the
    // search widens its windows.
    let rest = (previous.end_time() - state.t).max(0.0);
    let until = previous.end_time() + 0.1 * rest;
    let samples = ((until - state.t) * rate_hz).ceil().max(1.0) as usize;
    let times: Vec<f64> = (0..=samples)
        .map(|k| state.t + (until - state.t) * k as f64 / samples as f64)
        .collect();
    let bound = DisplacementBound::new(model, scene);
    let mut carried = CarriedRanges::none(pairs);
    for (i, record) in previous.intervals.iter().enumerate() {
        let Some(record) = record else { continue };
        let p = &scene.pairs()[i];
        let motion = scene.obstacles()[p.obstacle].motion();
        let grown = (p.eps - record.eps).max(0.0);
        let allowance = STILL_APPLIES * interval_margin - grown;
        let moved = times
            .iter()
            .map(|&t| bound.obstacle(i, &record.obstacle.pose_at(t), &motion.pose_at(t)))
            .fold(0.0f64, f64::max);
        // A NaN displacement (an unbounded part) proves nothing: searched again.
        if moved.is_nan() || moved > allowance {
            continue;
        }
        let ranges = record
            .ranges
            .iter()
            .filter(|&&(_, hi)| hi >= state.s)
            .map(|&(lo, hi)| {
                let (lo, hi) = (segment.sigma_of(lo.max(state.s)), segment.sigma_of(hi));
                let (lo, hi) = ((lo * coarse + 1e-9).floor(), (hi * coarse - 1e-9).ceil());
                (lo / coarse, (hi / coarse).min(1.0))
            })
            .collect();
        carried.on_segment[i] = Some(CriticalRanges::unsearched(ranges));
        carried.records[i] = Some(record.clone());
    }
    carried
}

/// The records of the ranges `solution` (on `segment`) used, per pair of `scene`: a pair whose
/// ranges were carried keeps the record they came from, a searched pair gets a record of this
/// search; pairs at rest and pairs without a search (`use_intervals` off) none.
pub(crate) fn searched_ranges(
    scene: &CollisionScene,
    solution: &CollisionSolution,
    segment: &PathSegment,
    carried: Vec<Option<SearchedRanges>>,
    use_intervals: bool,
) -> Vec<Option<SearchedRanges>> {
    if !use_intervals || solution.intervals.len() != scene.pairs().len() {
        return vec![None; scene.pairs().len()];
    }
    let mut carried = carried;
    carried.resize(scene.pairs().len(), None);
    solution
        .intervals
        .iter()
        .zip(carried)
        .enumerate()
        .map(|(i, (c, carried))| {
            if c.at_rest {
                return None;
            }
            if c.min_distance.is_nan() {
                // Not searched by this solve: carried (or not known at all).
                return carried;
            }
            let p = &scene.pairs()[i];
            Some(SearchedRanges {
                ranges: c
                    .ranges
                    .iter()
                    .map(|&(lo, hi)| (segment.s_of(lo), segment.s_of(hi)))
                    .collect(),
                eps: p.eps,
                obstacle: scene.obstacles()[p.obstacle].motion().clone(),
            })
        })
        .collect()
}
