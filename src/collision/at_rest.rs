//! Pairs whose obstacle is at rest: their distance depends on the path position `s` only, not
//! on the timing, so no timing can change it and problem (13) has nothing to decide for them.
//! They are decided once, before any NLP, on a fine grid in `s`: clear by `ε − tolerance`
//! everywhere, and they never enter the NLP (a motion is certified with them); closer
//! somewhere, and the obstacle cannot be avoided, whatever the timing.

use crate::path::GeometricPath;
use crate::robot::RobotModel;
use crate::topp::{CheckSettings, FreeSpaceProblem, Grid};

use super::clearance::ClearanceEvaluator;
use super::error::CollisionError;
use super::intervals::CriticalRanges;
use super::scene::CollisionScene;
use super::settings::CollisionSettings;

/// The smallest distance of a pair whose obstacle is at rest, over the whole path.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RestClearance {
    /// Smallest distance (m; negative: penetration depth).
    pub min_distance: f64,
    /// Path parameter of the smallest distance.
    pub s: f64,
}

/// The path parameters at which pairs at rest are measured: every interval of `grid` split into
/// `max(check.samples_per_interval, ⌈check.rate_hz / N⌉)` equal parts (N = intervals), ends
/// included; at the default 1 kHz check and N = 50, 20 per interval: as dense in `s` as the
/// certification's 1 kHz samples of a one-second motion.
pub fn rest_check_points(grid: &Grid, check: &CheckSettings) -> Vec<f64> {
    let nodes = grid.nodes();
    let n = grid.intervals();
    let per_interval = check
        .samples_per_interval
        .max((check.rate_hz / n as f64).ceil() as usize)
        .max(1);
    let mut points = Vec::with_capacity(n * per_interval + 1);
    for k in 0..n {
        let (a, b) = (nodes[k], nodes[k + 1]);
        points.extend((0..per_interval).map(|j| a + (b - a) * j as f64 / per_interval as f64));
    }
    points.push(nodes[n]);
    points
}

/// Per pair of `scene`: its smallest distance over the path when its obstacle is at rest
/// ([`crate::geometry::Motion::rest_pose`]), measured at `points` (e.g.
/// [`rest_check_points`]); `None` for a pair whose distance depends on the timing.
///
/// # Errors
/// [`CollisionError::Path`] or [`CollisionError::Kinematics`] when the path or a body pose
/// cannot be evaluated.
pub fn rest_clearances(
    model: &RobotModel,
    path: &dyn GeometricPath,
    scene: &CollisionScene,
    points: &[f64],
) -> Result<Vec<Option<RestClearance>>, CollisionError> {
    let rest: Vec<_> = scene
        .pairs()
        .iter()
        .map(|p| scene.obstacles()[p.obstacle].motion().rest_pose())
        .collect();
    let mut out: Vec<Option<RestClearance>> = rest
        .iter()
        .map(|pose| {
            pose.map(|_| RestClearance {
                min_distance: f64::INFINITY,
                s: f64::NAN,
            })
        })
        .collect();
    if rest.iter().all(Option::is_none) {
        return Ok(out);
    }
    let mut evaluator = ClearanceEvaluator::new(model, path, scene);
    for &s in points {
        evaluator.place_at(s)?;
        for (i, (pose, clearance)) in rest.iter().zip(&mut out).enumerate() {
            let (Some(obstacle_pose), Some(c)) = (pose, clearance.as_mut()) else {
                continue;
            };
            let d = evaluator.pair_distance_to(i, obstacle_pose);
            if d < c.min_distance {
                *c = RestClearance { min_distance: d, s };
            }
        }
    }
    Ok(out)
}

/// The pair of `rest` (from [`rest_clearances`]) that makes the obstacle unavoidable: the one
/// with the smallest margin `distance − ε` among those closer than `ε − tolerance` somewhere.
pub fn unavoidable_pair(
    scene: &CollisionScene,
    rest: &[Option<RestClearance>],
    tolerance: f64,
) -> Option<(usize, RestClearance)> {
    scene
        .pairs()
        .iter()
        .zip(rest)
        .enumerate()
        .filter_map(|(i, (p, c))| c.map(|c| (i, p.eps, c)))
        .filter(|&(_, eps, c)| c.min_distance < eps - tolerance)
        .min_by(|a, b| (a.2.min_distance - a.1).total_cmp(&(b.2.min_distance - b.1)))
        .map(|(i, _, c)| (i, c))
}

/// A scene split into its pairs at rest, decided before any NLP, and its moving pairs, which
/// problem (13) constrains ([`split_at_rest`]).
#[derive(Debug, Clone)]
pub struct AtRestSplit {
    /// Per pair of the full scene: its clearance over the path when its obstacle is at rest,
    /// `None` when it moves.
    pub rest: Vec<Option<RestClearance>>,
    /// The pair at rest that cannot be avoided (closer than `ε − tolerance` somewhere), the
    /// closest one if several.
    pub unavoidable: Option<(usize, RestClearance)>,
    /// Indices of the moving pairs in the full scene, increasing.
    pub moving: Vec<usize>,
    /// The scene with the moving pairs only (same bodies and obstacles).
    pub moving_scene: CollisionScene,
}

impl AtRestSplit {
    /// The scene with the pairs at rest only (those not in [`AtRestSplit::moving`]).
    pub fn rest_scene(&self, scene: &CollisionScene) -> CollisionScene {
        let rest: Vec<usize> = (0..scene.pairs().len())
            .filter(|i| self.moving.binary_search(i).is_err())
            .collect();
        scene.with_pairs(&rest)
    }

    /// Per pair of the full scene, from `moving_ranges` (one per moving pair, in order): those
    /// ranges for moving pairs, none for pairs at rest (with their clearance over the path).
    pub fn full_ranges(&self, moving_ranges: Vec<CriticalRanges>) -> Vec<CriticalRanges> {
        debug_assert_eq!(moving_ranges.len(), self.moving.len());
        let mut moving_ranges = moving_ranges.into_iter();
        self.rest
            .iter()
            .map(|c| match c {
                Some(c) => CriticalRanges {
                    ranges: Vec::new(),
                    min_distance: c.min_distance,
                    at_rest: true,
                },
                None => moving_ranges
                    .next()
                    .unwrap_or(CriticalRanges::unsearched(Vec::new())),
            })
            .collect()
    }
}

/// Splits `scene` for Algorithm I on `problem`'s grid: measures the pairs at rest at
/// [`rest_check_points`] of the check settings ([`rest_clearances`]), finds an unavoidable one
/// ([`unavoidable_pair`] with the certification tolerance) and keeps the moving pairs for the
/// NLP.
///
/// # Errors
/// As [`rest_clearances`].
pub fn split_at_rest(
    problem: &FreeSpaceProblem,
    scene: &CollisionScene,
    settings: &CollisionSettings,
) -> Result<AtRestSplit, CollisionError> {
    let (model, path) = (problem.model(), problem.path());
    let points = rest_check_points(problem.grid(), &settings.free_space.check);
    let tolerance = settings.clearance_tolerance;
    let rest = rest_clearances(model, path, scene, &points)?;
    let unavoidable = unavoidable_pair(scene, &rest, tolerance);
    let moving: Vec<usize> = (0..scene.pairs().len())
        .filter(|&i| rest[i].is_none())
        .collect();
    Ok(AtRestSplit {
        moving_scene: scene.with_pairs(&moving),
        rest,
        unavoidable,
        moving,
    })
}
