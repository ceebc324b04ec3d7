//! Algorithm I's proof that moving obstacles block every motion: a barrier in the plane of
//! path position `s` and time `t`, decided before any NLP when no start family clears.
//!
//! Every motion is a continuous curve `(s(t), t)` from `(0, 0)` with `s` non-decreasing (the
//! path is followed forward) that reaches `s = 1`. Cover `[0, 1] × [0, H]` with cells. A cell is
//! *blocked* when one pair is closer than its `ε` (less the certification tolerance) at every
//! point of it: its distance at the cell's centre (the signed distance the certification
//! measures, [`ClearanceEvaluator`]) plus how far the robot part can move within the cell's
//! `s`-range (the path's joint travel, [`GeometricPath::joint_travel`], through the joint radii
//! of [`DisplacementBound`]) plus how far the obstacle part can move within its time range
//! ([`crate::geometry::Motion::speed_bound`]) is still below it (the signed distance of two
//! convex parts changes by at most how far their points move). A curve through unblocked cells
//! only passes from a cell to the one right of it or above it: it cannot slip through a corner
//! between two blocked cells, whose closed sets share that corner. So when no chain of
//! unblocked cells, each right of or above the one before, leads from the cell at `(0, 0)` to
//! the last column (`s = 1`) or the top row (`t = H`), every motion meets a blocked cell, and
//! no motion keeps every `ε`.
//!
//! With the limits, more is known: where the time-optimal profile of the grid dominates every
//! admissible one (certified by the reachability passes), no motion reaches a path position
//! earlier than the free-space motion does, and cells wholly before that arrival are out of
//! reach too (the barrier then closes against them).
//!
//! The chains are followed column by column, and only the cells a chain reaches are measured
//! (one placement of the robot per column, one distance per pair and cell): a scene the robot
//! can escape stops at the first chain that reaches the last column or the top row. Paths that
//! cannot bound their joint travel between samples (Cartesian paths) get no proof.

use crate::path::GeometricPath;
use crate::topp::{reachability_profile, FreeSpaceProblem, GreedyOptimality, Timing};

use super::clearance::ClearanceEvaluator;
use super::displacement::DisplacementBound;
use super::error::CollisionError;
use super::scene::CollisionScene;
use super::settings::CollisionSettings;

/// Cells along `s`.
const COLUMNS: usize = 200;
/// Cells along `t`, up to the horizon.
const ROWS: usize = 600;
/// How many times a cell that its bounds do not prove blocked may be split into quarters.
const REFINEMENTS: usize = 3;

/// The proof, as a sentence, that the moving pairs of `scene` block every motion of `problem`
/// within `horizon` (s, `> 0`), or `None` when the cells do not prove it.
///
/// # Errors
/// [`CollisionError::Path`] or [`CollisionError::Kinematics`].
pub(crate) fn blocking_barrier(
    problem: &FreeSpaceProblem,
    scene: &CollisionScene,
    settings: &CollisionSettings,
    horizon: f64,
) -> Result<Option<String>, CollisionError> {
    let earliest = earliest_arrival(problem);
    let Some(proof) = barrier_cells(problem, scene, settings, horizon, earliest.as_ref())? else {
        return Ok(None);
    };
    Ok(Some(match earliest {
        Some(_) => format!(
            "{proof}; no motion within the limits on this grid reaches any s before the \
             time-optimal free-space motion does"
        ),
        None => proof,
    }))
}

/// The earliest time at which any motion of `problem` reaches each `s`: the time-optimal
/// profile of the reachability passes when it is certified to dominate every admissible
/// profile node by node ([`GreedyOptimality::Certified`]; `b` interpolates linearly between the
/// nodes, so it dominates between them too), else `None`.
fn earliest_arrival(problem: &FreeSpaceProblem) -> Option<Timing> {
    let profile = reachability_profile(
        problem.grid(),
        problem.lowered(),
        problem.start_speed(),
        problem.end_speed(),
    )
    .ok()?;
    if profile.optimality != GreedyOptimality::Certified {
        return None;
    }
    Timing::new(problem.grid(), &profile.b).ok()
}

/// [`blocking_barrier`] with the earliest arrival known (or not).
fn barrier_cells(
    problem: &FreeSpaceProblem,
    scene: &CollisionScene,
    settings: &CollisionSettings,
    horizon: f64,
    earliest: Option<&Timing>,
) -> Result<Option<String>, CollisionError> {
    let pairs = scene.pairs();
    if pairs.is_empty() || !(horizon.is_finite() && horizon > 0.0) {
        return Ok(None);
    }
    let (ds, dt) = (1.0 / COLUMNS as f64, horizon / ROWS as f64);
    let mut cells = Cells {
        path: problem.path(),
        scene,
        bound: DisplacementBound::new(problem.model(), scene),
        evaluator: ClearanceEvaluator::new(problem.model(), problem.path(), scene),
        tolerance: settings.clearance_tolerance,
        blocking: vec![false; pairs.len()],
        column: None,
    };
    // Cells of the previous column that a chain reaches.
    let mut previous = vec![false; ROWS];
    for j in 0..COLUMNS {
        let s_range = (j as f64 * ds, ((j + 1) as f64 * ds).min(1.0));
        // No motion is at s ≥ s_a before the earliest arrival there.
        let arrival = earliest.map_or(0.0, |e| e.time_at_s(s_range.0) - 1e-9);
        let mut current = vec![false; ROWS];
        for i in 0..ROWS {
            let reached = (j == 0 && i == 0) || previous[i] || (i > 0 && current[i - 1]);
            let t_range = (i as f64 * dt, (i + 1) as f64 * dt);
            if !reached || t_range.1 < arrival {
                continue;
            }
            match cells.blocked(s_range, t_range, REFINEMENTS)? {
                Some(true) => {}
                Some(false) if i < ROWS - 1 && j < COLUMNS - 1 => current[i] = true,
                // A chain reaches s = 1 or t = H, or the path cannot bound its travel.
                _ => return Ok(None),
            }
        }
        if current.iter().all(|&reached| !reached) {
            let names: Vec<&str> = pairs
                .iter()
                .zip(&cells.blocking)
                .filter(|(_, &b)| b)
                .map(|(p, _)| p.name.as_str())
                .collect();
            return Ok(Some(format!(
                "in the plane of path position s and time t, the places where {} come closer \
                 than eps enclose the start: no motion from s = 0 at t = 0 passes s = {:.3} \
                 before t = {horizon:.2} s without meeting them (proved on cells of {ds} in s \
                 and {dt:.4} s in t, split up to {REFINEMENTS} times where needed, each with a \
                 bound on the motion inside it)",
                names.join(", "),
                s_range.1,
            )));
        }
        previous = current;
    }
    Ok(None)
}

/// The cells' measurements and bounds.
struct Cells<'a> {
    path: &'a dyn GeometricPath,
    scene: &'a CollisionScene,
    bound: DisplacementBound,
    evaluator: ClearanceEvaluator<'a>,
    tolerance: f64,
    /// Per pair: it blocks some cell.
    blocking: Vec<bool>,
    /// The `s`-range the robot is placed for (at its centre) and, per pair, how far its robot
    /// part can move within it: the cells of one column share them.
    column: Option<((f64, f64), Vec<f64>)>,
}

impl Cells<'_> {
    /// Whether the cell `[s_a, s_b] × [t_a, t_b]` is blocked: by one pair at every point
    /// (bounded from its centre), or, when its centre is within some `ε` but the bounds do not
    /// prove the whole cell, by its four quarters, each blocked, `refinements` times at most.
    /// `None` when the path cannot bound its travel.
    fn blocked(
        &mut self,
        (s_a, s_b): (f64, f64),
        (t_a, t_b): (f64, f64),
        refinements: usize,
    ) -> Result<Option<bool>, CollisionError> {
        let (s_c, t_c) = (0.5 * (s_a + s_b), 0.5 * (t_a + t_b));
        if self
            .column
            .as_ref()
            .is_none_or(|(range, _)| *range != (s_a, s_b))
        {
            let Some(travel) = joint_travel_from(self.path, (s_a, s_c, s_b)) else {
                return Ok(None);
            };
            let moves = (0..self.scene.pairs().len())
                .map(|p| self.bound.robot_travel(p, travel.iter().copied()))
                .collect();
            self.evaluator.place_at(s_c)?;
            self.column = Some(((s_a, s_b), moves));
        }
        let mut centre_short = false;
        for (p, pair) in self.scene.pairs().iter().enumerate() {
            let d = self.evaluator.pair_distance(p, t_c);
            let motion = self.scene.obstacles()[pair.obstacle].motion();
            let speed = motion.speed_bound(t_a, t_b, self.bound.obstacle_radius(p));
            let robot = self.column.as_ref().map_or(f64::INFINITY, |(_, m)| m[p]);
            let limit = pair.eps - self.tolerance;
            if d + robot + speed * (t_c - t_a) < limit {
                self.blocking[p] = true;
                return Ok(Some(true));
            }
            centre_short |= d < limit;
        }
        if !centre_short || refinements == 0 {
            return Ok(Some(false));
        }
        for s_range in [(s_a, s_c), (s_c, s_b)] {
            for t_range in [(t_a, t_c), (t_c, t_b)] {
                match self.blocked(s_range, t_range, refinements - 1)? {
                    Some(true) => {}
                    other => return Ok(other),
                }
            }
        }
        Ok(Some(true))
    }
}

/// Per joint: how far it can move from where it is at `s_c` while `s` stays in `[s_a, s_b]`,
/// or `None` when the path cannot bound its travel.
fn joint_travel_from(
    path: &dyn GeometricPath,
    (s_a, s_c, s_b): (f64, f64, f64),
) -> Option<Vec<f64>> {
    let below = path.joint_travel(s_a, s_c)?;
    let above = path.joint_travel(s_c, s_b)?;
    Some(below.iter().zip(&above).map(|(a, b)| a.max(*b)).collect())
}
