//! The clearance scan of Algorithm I's free-space motion, measured only as far as each step
//! needs it.

use std::cell::OnceCell;

use crate::path::GeometricPath;
use crate::robot::RobotModel;
use crate::topp::Timing;

use super::clearance::{clears_within, earliest_shortfall, scan_clearance, ClearanceScan};
use super::error::CollisionError;
use super::scene::CollisionScene;

/// The clearance scan of one motion on the fine time grid, measured only as far as a step asks:
/// Algorithm I asks whether the free-space motion clears (a scan to the first shortfall decides
/// whether it is the answer), the pause family where it first falls short (a scan to the
/// earliest shortfall), and only a step that needs every pair's smallest distance measures the
/// whole scan (a re-plan's given start often certifies first, and then nobody does).
pub(crate) struct LazyScan<'a> {
    model: &'a RobotModel,
    path: &'a dyn GeometricPath,
    timing: &'a Timing,
    scene: &'a CollisionScene,
    times: Vec<f64>,
    scan: OnceCell<ClearanceScan>,
}

impl<'a> LazyScan<'a> {
    /// The scan of `timing` against `scene` at `times` (s, ascending), not yet measured.
    pub fn new(
        model: &'a RobotModel,
        path: &'a dyn GeometricPath,
        timing: &'a Timing,
        scene: &'a CollisionScene,
        times: Vec<f64>,
    ) -> Self {
        Self {
            model,
            path,
            timing,
            scene,
            times,
            scan: OnceCell::new(),
        }
    }

    /// The motion scanned.
    pub fn timing(&self) -> &'a Timing {
        self.timing
    }

    /// The whole scan ([`scan_clearance`]), measured on the first call.
    ///
    /// # Errors
    /// As [`ClearanceEvaluator::place_at`].
    pub fn get(&self) -> Result<&ClearanceScan, CollisionError> {
        if let Some(scan) = self.scan.get() {
            return Ok(scan);
        }
        let scan = scan_clearance(self.model, self.path, self.timing, self.scene, &self.times)?;
        Ok(self.scan.get_or_init(|| scan))
    }

    /// Whether every pair stays at least `ε − tolerance` away (m) at every time: from the scan
    /// when it was measured, else by a scan that stops at the first shortfall.
    ///
    /// # Errors
    /// As [`ClearanceEvaluator::place_at`].
    pub fn clears_within(&self, tolerance: f64) -> Result<bool, CollisionError> {
        if let Some(scan) = self.scan.get() {
            return Ok(scan
                .pairs
                .iter()
                .all(|p| p.min_distance >= p.eps - tolerance));
        }
        clears_within(
            self.model,
            self.path,
            self.timing,
            self.scene,
            (&self.times, tolerance),
        )
    }

    /// The first grid interval in which some pair falls short of its `ε` (where the pause
    /// family pauses before), `None` when none does: from the scan when it was measured, else
    /// by a scan that stops at the earliest shortfall.
    ///
    /// # Errors
    /// As [`ClearanceEvaluator::place_at`](super::ClearanceEvaluator::place_at).
    pub fn first_shortfall_interval(&self) -> Result<Option<usize>, CollisionError> {
        if let Some(scan) = self.scan.get() {
            return Ok(first_shortfall_interval(scan));
        }
        let earliest =
            earliest_shortfall(self.model, self.path, self.timing, self.scene, &self.times)?;
        Ok(earliest.map(|j| self.timing.state_at(self.times[j]).interval))
    }
}

/// The first grid interval in which some pair of `scan` falls short of its `ε` (the grid
/// intervals follow the motion in time, so the interval of the earliest short sample).
fn first_shortfall_interval(scan: &ClearanceScan) -> Option<usize> {
    scan.pairs
        .iter()
        .zip(&scan.per_interval)
        .filter_map(|(pair, intervals)| intervals.iter().position(|&d| d < pair.eps))
        .min()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::clearance::{keeps_clear, ClearanceEvaluator, ShortfallHint};
    use crate::experiments::box_conveyor;
    use crate::topp::{check_times, CheckSettings, FreeSpaceProblem, FreeSpaceSettings, Grid};

    /// The box_conveyor free-space motion (it hits the box) slowed by `factor`.
    fn slowed(free: &Timing, factor: f64) -> Timing {
        let b: Vec<f64> = free.b.iter().map(|b| b / (factor * factor)).collect();
        Timing::new(&Grid::from_nodes(free.s.clone()).unwrap(), &b).unwrap()
    }

    /// Every sample measured, in time order: the first at which a pair is closer than `ε`.
    fn earliest_by_every_sample(
        evaluator: &mut ClearanceEvaluator<'_>,
        scene: &CollisionScene,
        timing: &Timing,
        times: &[f64],
    ) -> Option<usize> {
        times.iter().position(|&t| {
            evaluator.place_at(timing.state_at(t).s).unwrap();
            scene
                .pairs()
                .iter()
                .enumerate()
                .any(|(i, p)| evaluator.pair_distance(i, t) < p.eps)
        })
    }

    #[test]
    fn the_first_shortfall_is_where_measuring_every_sample_finds_it() {
        let model = box_conveyor::robot().unwrap();
        let path = box_conveyor::path();
        let limits = box_conveyor::limits(&model);
        let scene = box_conveyor::scene(&model).unwrap();
        let settings = FreeSpaceSettings::default();
        let problem = FreeSpaceProblem::new(&model, &path, &limits, &settings).unwrap();
        let free = problem.solve().unwrap().timing;
        let mut evaluator = ClearanceEvaluator::new(&model, &path, &scene);
        let mut hint = ShortfallHint::default();
        let mut short = 0;
        // Slower and slower: the box passes the tube at other samples, then not at all.
        for factor in [1.0, 1.25, 1.5, 1.75, 2.0, 2.25, 2.5, 3.0] {
            let timing = slowed(&free, factor);
            let times = check_times(&timing, &CheckSettings::default());
            let expected = earliest_by_every_sample(&mut evaluator, &scene, &timing, &times);
            let lazy = LazyScan::new(&model, &path, &timing, &scene, times.clone());
            let interval = expected.map(|j| timing.state_at(times[j]).interval);
            assert_eq!(lazy.first_shortfall_interval().unwrap(), interval);
            lazy.get().unwrap();
            assert_eq!(lazy.first_shortfall_interval().unwrap(), interval);
            // The hint of the slower candidates before changes the order, not the answer.
            let clear = keeps_clear(&model, &path, (&timing, &times), &scene, &mut hint).unwrap();
            assert_eq!(clear, expected.is_none(), "{factor}x slower");
            short += usize::from(!clear);
        }
        assert!(
            (2..8).contains(&short),
            "{short} of 8 candidates fall short"
        );
    }
}
