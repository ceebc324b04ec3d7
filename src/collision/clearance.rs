//! Clearances between robot parts and obstacle parts along a timed motion, measured with
//! parry's GJK distance at given times (the certification of Algorithm I step 5).

use crate::algorithm::RobotData;
use crate::geometry::distance;
use crate::path::{GeometricPath, PathPoint};
use crate::robot::RobotModel;
use crate::topp::Timing;

use super::error::CollisionError;
use super::scene::CollisionScene;

/// The smallest clearance of one pair found by a scan, and where.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PairClearance {
    /// Pair index.
    pub pair: usize,
    /// Pair name.
    pub name: String,
    /// Required distance `ε` (m).
    pub eps: f64,
    /// Smallest distance found (m; negative: penetration depth).
    pub min_distance: f64,
    /// Time of the smallest distance (s).
    pub t: f64,
    /// Path parameter there.
    pub s: f64,
}

/// A scan of every pair at every given time.
#[derive(Debug, Clone, PartialEq)]
pub struct ClearanceScan {
    /// Per pair: the smallest distance and where.
    pub pairs: Vec<PairClearance>,
    /// Per pair and grid interval: the smallest distance seen in that interval (m), `+∞` where
    /// no sample fell.
    pub per_interval: Vec<Vec<f64>>,
    /// Per pair and grid interval: the path parameter of that smallest distance.
    pub per_interval_s: Vec<Vec<f64>>,
    /// Number of time samples.
    pub samples: usize,
}

impl ClearanceScan {
    /// The smallest margin `distance − ε` over all pairs (m).
    pub fn worst_margin(&self) -> f64 {
        self.pairs
            .iter()
            .map(|p| p.min_distance - p.eps)
            .fold(f64::INFINITY, f64::min)
    }
}

/// Evaluates the distances of every pair along a timed motion; owns its workspaces.
pub struct ClearanceEvaluator<'a> {
    model: &'a RobotModel,
    path: &'a dyn GeometricPath,
    scene: &'a CollisionScene,
    data: RobotData<f64>,
    point: PathPoint<f64>,
}

impl<'a> ClearanceEvaluator<'a> {
    /// An evaluator for `scene` on `model` following `path`.
    pub fn new(
        model: &'a RobotModel,
        path: &'a dyn GeometricPath,
        scene: &'a CollisionScene,
    ) -> Self {
        Self {
            model,
            path,
            scene,
            data: RobotData::new(model),
            point: PathPoint::zeros(model.dof()),
        }
    }

    /// Distances (m, negative: penetration depth) of every pair at time `t` along `timing`, into
    /// `out` (one per pair); returns the path state there.
    pub fn distances_at(
        &mut self,
        timing: &Timing,
        t: f64,
        out: &mut Vec<f64>,
    ) -> Result<crate::topp::PathState, CollisionError> {
        let state = timing.state_at(t);
        self.path
            .evaluate_into(state.s, &mut self.point)
            .map_err(|e| CollisionError::Evaluation(format!("path at s = {}: {e}", state.s)))?;
        let body_poses =
            self.scene
                .body_poses(self.model, &mut self.data, self.point.q.as_slice())?;
        out.clear();
        for p in &self.scene.pairs {
            let obstacle_pose = self.scene.obstacles[p.obstacle].motion().pose_at(state.t);
            let d = distance(
                self.scene.robot_part(p),
                &body_poses[p.body],
                self.scene.obstacle_part(p),
                &obstacle_pose,
            );
            out.push(d.distance);
        }
        Ok(state)
    }
}

/// Distances (m) of every pair at time `t` along `timing`, into `out` (one per pair); a
/// one-off [`ClearanceEvaluator::distances_at`].
pub fn pair_distances_at(
    model: &RobotModel,
    path: &dyn GeometricPath,
    timing: &Timing,
    scene: &CollisionScene,
    t: f64,
    out: &mut Vec<f64>,
) -> Result<crate::topp::PathState, CollisionError> {
    ClearanceEvaluator::new(model, path, scene).distances_at(timing, t, out)
}

/// Distances of every pair at every time of `times` along `timing`.
pub fn scan_clearance(
    model: &RobotModel,
    path: &dyn GeometricPath,
    timing: &Timing,
    scene: &CollisionScene,
    times: &[f64],
) -> Result<ClearanceScan, CollisionError> {
    let n = timing.intervals();
    let mut pairs: Vec<PairClearance> = scene
        .pairs
        .iter()
        .enumerate()
        .map(|(i, p)| PairClearance {
            pair: i,
            name: p.name.clone(),
            eps: p.eps,
            min_distance: f64::INFINITY,
            t: 0.0,
            s: 0.0,
        })
        .collect();
    let mut per_interval = vec![vec![f64::INFINITY; n]; scene.pairs.len()];
    let mut per_interval_s = vec![vec![f64::NAN; n]; scene.pairs.len()];
    let mut evaluator = ClearanceEvaluator::new(model, path, scene);
    let mut distances = Vec::with_capacity(scene.pairs.len());
    for &t in times {
        let state = evaluator.distances_at(timing, t, &mut distances)?;
        for (i, &d) in distances.iter().enumerate() {
            if d < per_interval[i][state.interval] {
                per_interval[i][state.interval] = d;
                per_interval_s[i][state.interval] = state.s;
            }
            if d < pairs[i].min_distance {
                pairs[i].min_distance = d;
                pairs[i].t = state.t;
                pairs[i].s = state.s;
            }
        }
    }
    Ok(ClearanceScan {
        pairs,
        per_interval,
        per_interval_s,
        samples: times.len(),
    })
}
