//! Clearances between robot parts and obstacle parts along a timed motion, measured with
//! parry's GJK distance at given times (the certification of Algorithm I step 5).

use crate::algorithm::RobotData;
use crate::geometry::distance;
use crate::path::{GeometricPath, PathPoint};
use crate::robot::RobotModel;
use crate::spatial::Pose;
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

/// The one place that measures clearance: evaluates the path at `s`, places the robot's bodies
/// there, and measures each pair's distance (GJK/EPA, [`distance`]) to its obstacle at a time
/// or a pose. Every step of Algorithm I that measures a distance goes through it (pairs at
/// rest, the interval search, the collision-free start, the rounds' scans, certification).
/// Owns its workspaces.
pub struct ClearanceEvaluator<'a> {
    model: &'a RobotModel,
    path: &'a dyn GeometricPath,
    scene: &'a CollisionScene,
    data: RobotData<f64>,
    point: PathPoint<f64>,
    poses: Vec<Pose<f64>>,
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
            poses: Vec::with_capacity(scene.bodies().len()),
        }
    }

    /// Places the robot at path parameter `s`: the world pose of every body (one per body of
    /// the scene), which the pair distances use until the next placement.
    ///
    /// # Errors
    /// [`CollisionError::Path`] or [`CollisionError::Kinematics`].
    pub fn place_at(&mut self, s: f64) -> Result<&[Pose<f64>], CollisionError> {
        self.path
            .evaluate_into(s, &mut self.point)
            .map_err(|source| CollisionError::Path { s, source })?;
        self.poses = self
            .scene
            .body_poses(self.model, &mut self.data, self.point.q.as_slice())?;
        Ok(&self.poses)
    }

    /// Distance (m, negative: penetration depth) of pair `pair` with the robot as last placed
    /// and its obstacle at `obstacle_pose`.
    pub fn pair_distance_to(&self, pair: usize, obstacle_pose: &Pose<f64>) -> f64 {
        let p = &self.scene.pairs()[pair];
        distance(
            self.scene.robot_part(p),
            &self.poses[p.body],
            self.scene.obstacle_part(p),
            obstacle_pose,
        )
        .distance
    }

    /// Distance (m) of pair `pair` with the robot as last placed and its obstacle where it is at
    /// time `t` (s).
    pub fn pair_distance(&self, pair: usize, t: f64) -> f64 {
        let p = &self.scene.pairs()[pair];
        let obstacle_pose = self.scene.obstacles()[p.obstacle].motion().pose_at(t);
        self.pair_distance_to(pair, &obstacle_pose)
    }

    /// Distances (m, negative: penetration depth) of every pair at time `t` along `timing`, into
    /// `out` (one per pair); returns the path state there.
    ///
    /// # Errors
    /// As [`ClearanceEvaluator::place_at`].
    pub fn distances_at(
        &mut self,
        timing: &Timing,
        t: f64,
        out: &mut Vec<f64>,
    ) -> Result<crate::topp::PathState, CollisionError> {
        let state = timing.state_at(t);
        self.place_at(state.s)?;
        out.clear();
        out.extend((0..self.scene.pairs().len()).map(|i| self.pair_distance(i, state.t)));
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
        .pairs()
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
    let mut per_interval = vec![vec![f64::INFINITY; n]; scene.pairs().len()];
    let mut per_interval_s = vec![vec![f64::NAN; n]; scene.pairs().len()];
    let mut evaluator = ClearanceEvaluator::new(model, path, scene);
    let mut distances = Vec::with_capacity(scene.pairs().len());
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
