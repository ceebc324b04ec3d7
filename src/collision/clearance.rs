//! Clearances between robot parts and obstacle parts along a timed motion, measured with
//! parry's GJK distance at given times (the certification of Algorithm I step 5).

use crate::algorithm::RobotData;
use crate::geometry::distance;
use crate::path::{GeometricPath, PathPoint};
use crate::robot::RobotModel;
use crate::spatial::Pose;
use crate::topp::{PathState, Timing};

use super::displacement::DisplacementBound;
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
///
/// A sample that provably keeps a pair's clearance (see [`scan_clearance`]) is not measured:
/// the smallest distance of every pair, where it is, and every per-interval value below the
/// pair's `ε` are those of measuring every sample.
#[derive(Debug, Clone, PartialEq)]
pub struct ClearanceScan {
    /// Per pair: the smallest distance and where.
    pub pairs: Vec<PairClearance>,
    /// Per pair and grid interval: the smallest distance measured in that interval (m), `+∞`
    /// where no sample was measured. Exact where it is below the pair's `ε`; every sample not
    /// measured is at least `ε` away.
    pub per_interval: Vec<Vec<f64>>,
    /// Per pair and grid interval: the path parameter of that smallest distance.
    pub per_interval_s: Vec<Vec<f64>>,
    /// Number of time samples.
    pub samples: usize,
    /// Number of pair distances measured (GJK calls), at most `samples` times the pairs.
    pub measured: usize,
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
        self.move_to(s)?;
        self.place()
    }

    /// The configuration at path parameter `s` (size dof), without placing the bodies.
    ///
    /// # Errors
    /// [`CollisionError::Path`].
    fn move_to(&mut self, s: f64) -> Result<&[f64], CollisionError> {
        self.path
            .evaluate_into(s, &mut self.point)
            .map_err(|source| CollisionError::Path { s, source })?;
        Ok(self.point.q.as_slice())
    }

    /// Places the bodies at the configuration of the last [`ClearanceEvaluator::move_to`].
    fn place(&mut self) -> Result<&[Pose<f64>], CollisionError> {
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
    ) -> Result<PathState, CollisionError> {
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
) -> Result<PathState, CollisionError> {
    ClearanceEvaluator::new(model, path, scene).distances_at(timing, t, out)
}

/// The smallest distance of every pair while the robot rests at path parameter `s` and the
/// obstacles move, over the times `times` (s, ascending): per pair its smallest distance, when
/// and where (`s`). A sample is measured only where it could matter: a pair last measured `d`
/// apart is at least `d − δ` apart later, `δ` the obstacle part's displacement between the two
/// poses (the obstacle bound of `collision/displacement.rs`); while that bound keeps both the
/// pair's `ε` and its
/// smallest distance so far, the sample is skipped (so the result is that of measuring every
/// sample wherever it is below `ε`).
///
/// # Errors
/// As [`ClearanceEvaluator::place_at`].
pub fn scan_at_rest(
    model: &RobotModel,
    path: &dyn GeometricPath,
    scene: &CollisionScene,
    s: f64,
    times: &[f64],
) -> Result<Vec<PairClearance>, CollisionError> {
    let mut evaluator = ClearanceEvaluator::new(model, path, scene);
    evaluator.place_at(s)?;
    let bound = DisplacementBound::new(model, scene);
    let mut result = Vec::with_capacity(scene.pairs().len());
    for (i, p) in scene.pairs().iter().enumerate() {
        let motion = scene.obstacles()[p.obstacle].motion();
        let mut smallest = PairClearance {
            pair: i,
            name: p.name.clone(),
            eps: p.eps,
            min_distance: f64::INFINITY,
            t: f64::NAN,
            s,
        };
        let mut last: Option<(f64, Pose<f64>)> = None;
        for &t in times {
            let pose = motion.pose_at(t);
            if let Some((d, at)) = &last {
                let lower = d - bound.obstacle(i, at, &pose);
                if lower >= p.eps.max(smallest.min_distance) + BOUND_SLACK {
                    continue;
                }
            }
            let d = evaluator.pair_distance_to(i, &pose);
            if d < smallest.min_distance {
                smallest.min_distance = d;
                smallest.t = t;
            }
            last = Some((d, pose));
        }
        result.push(smallest);
    }
    Ok(result)
}

/// Every this many samples first: a first smallest distance per pair, against which the
/// other samples are bounded.
const COARSE_STRIDE: usize = 16;

/// Bounds are compared with this much to spare (m): far above the rounding of a GJK distance
/// and of the bound, far below any clearance that matters.
const BOUND_SLACK: f64 = 1e-9;

/// Distances of every pair at every time of `times` along `timing` (sorted, ascending).
///
/// Every 16th sample is measured first; then each other sample is measured only for the pairs
/// it could matter to: a pair measured `d` apart at a neighbouring sample (the last one
/// measured before, or the next coarse one) is at least `d − δ` apart, where `δ` bounds how far
/// its parts moved in between (robot from the two configurations, obstacle from its two poses:
/// the displacement bound of `collision/displacement.rs`). A sample whose bound stays above
/// both the pair's smallest distance so far and its `ε` cannot change the scan's answer and is
/// skipped.
///
/// # Errors
/// As [`ClearanceEvaluator::place_at`].
pub fn scan_clearance(
    model: &RobotModel,
    path: &dyn GeometricPath,
    timing: &Timing,
    scene: &CollisionScene,
    times: &[f64],
) -> Result<ClearanceScan, CollisionError> {
    let mut scanner = Scanner::new(model, path, timing, scene, times, Goal::Minimum);
    scanner.run()?;
    Ok(scanner.scan)
}

/// Where the last scan of a search fell short (a time, s): a search's candidates tend to fall
/// short where the one before did, so [`keeps_clear`] measures there first and a candidate
/// that falls short there is decided by one measurement. Only the order of the measurements
/// changes: the answers are those of scanning in order.
#[derive(Debug, Default, Clone, Copy)]
pub(crate) struct ShortfallHint(Option<(f64, f64)>);

/// Whether every pair keeps its `ε` at every time of `times` along `timing` (the criterion
/// of `scan_clearance(..).worst_margin() >= 0`), stopping at the first shortfall, which
/// `hint` gives first and records; samples that provably keep `ε` are skipped as in
/// [`scan_clearance`].
///
/// # Errors
/// As [`ClearanceEvaluator::place_at`].
pub(crate) fn keeps_clear(
    model: &RobotModel,
    path: &dyn GeometricPath,
    (timing, times): (&Timing, &[f64]),
    scene: &CollisionScene,
    hint: &mut ShortfallHint,
) -> Result<bool, CollisionError> {
    let goal = Goal::FirstShortfall { tolerance: 0.0 };
    let mut scanner = Scanner::new(model, path, timing, scene, times, goal);
    if let (Some((t, s)), false) = (hint.0, times.is_empty()) {
        let every_pair: Vec<usize> = (0..scene.pairs().len()).collect();
        let nearest = |t: f64| times.partition_point(|&x| x < t).min(times.len() - 1);
        for j in [nearest(t), nearest(timing.time_at_s(s))] {
            if scanner.measure(j, &every_pair)?.is_none() {
                return Ok(false);
            }
        }
    }
    let outcome = scanner.run()?;
    if outcome == Outcome::ShortfallFound {
        hint.0 = scanner.short_at.map(|j| {
            let t = times[j];
            (t, timing.state_at(t).s)
        });
    }
    Ok(outcome == Outcome::Complete)
}

/// Whether every pair stays at least `ε − tolerance` away (m) at every time of `times` along
/// `timing` (the criterion of `scan_clearance(..).worst_margin() >= −tolerance`), stopping at
/// the first shortfall.
///
/// # Errors
/// As [`ClearanceEvaluator::place_at`].
pub(crate) fn clears_within(
    model: &RobotModel,
    path: &dyn GeometricPath,
    timing: &Timing,
    scene: &CollisionScene,
    (times, tolerance): (&[f64], f64),
) -> Result<bool, CollisionError> {
    let goal = Goal::FirstShortfall { tolerance };
    let mut scanner = Scanner::new(model, path, timing, scene, times, goal);
    Ok(scanner.run()? == Outcome::Complete)
}

/// The first of `times` (its index) at which some pair comes closer than its `ε` along
/// `timing`, or `None` when none does: the coarse pass stops at its first shortfall and the
/// others are scanned in time order up to it; samples that provably keep `ε` are skipped as in
/// [`scan_clearance`].
///
/// # Errors
/// As [`ClearanceEvaluator::place_at`].
pub(crate) fn earliest_shortfall(
    model: &RobotModel,
    path: &dyn GeometricPath,
    timing: &Timing,
    scene: &CollisionScene,
    times: &[f64],
) -> Result<Option<usize>, CollisionError> {
    let goal = Goal::EarliestShortfall;
    let mut scanner = Scanner::new(model, path, timing, scene, times, goal);
    scanner.run()?;
    Ok(scanner.short_at)
}

/// What a scan is for.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Goal {
    /// Every pair's smallest distance (and the per-interval values below `ε`).
    Minimum,
    /// Only whether every pair stays at least `ε − tolerance` away (m): the scan stops at the
    /// first shortfall.
    FirstShortfall { tolerance: f64 },
    /// The earliest sample at which a pair comes closer than its `ε`.
    EarliestShortfall,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Outcome {
    Complete,
    ShortfallFound,
}

/// A pair measured at one sample: the start of its bounds at other samples.
#[derive(Debug, Clone)]
struct Measured {
    distance: f64,
    q: Vec<f64>,
    obstacle: Pose<f64>,
}

/// The state of one scan.
struct Scanner<'a> {
    evaluator: ClearanceEvaluator<'a>,
    bound: DisplacementBound,
    timing: &'a Timing,
    scene: &'a CollisionScene,
    times: &'a [f64],
    goal: Goal,
    scan: ClearanceScan,
    /// The sample found short: the one that ended a [`Goal::FirstShortfall`] scan, the
    /// earliest of a [`Goal::EarliestShortfall`] scan.
    short_at: Option<usize>,
    /// The sample whose obstacle poses `poses` holds, each computed when first asked for
    /// (an obstacle is in several pairs, and a sample is bounded before it is measured).
    poses_sample: usize,
    poses: Vec<Option<Pose<f64>>>,
}

impl<'a> Scanner<'a> {
    fn new(
        model: &'a RobotModel,
        path: &'a dyn GeometricPath,
        timing: &'a Timing,
        scene: &'a CollisionScene,
        times: &'a [f64],
        goal: Goal,
    ) -> Self {
        let pairs = scene.pairs();
        let n = timing.intervals();
        let scan = ClearanceScan {
            pairs: pairs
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
                .collect(),
            per_interval: vec![vec![f64::INFINITY; n]; pairs.len()],
            per_interval_s: vec![vec![f64::NAN; n]; pairs.len()],
            samples: times.len(),
            measured: 0,
        };
        Self {
            evaluator: ClearanceEvaluator::new(model, path, scene),
            bound: DisplacementBound::new(model, scene),
            timing,
            scene,
            times,
            goal,
            scan,
            short_at: None,
            poses_sample: usize::MAX,
            poses: vec![None; scene.obstacles().len()],
        }
    }

    /// Obstacle `obstacle`'s pose at sample `j` (time `t`).
    fn obstacle_pose(&mut self, j: usize, t: f64, obstacle: usize) -> Pose<f64> {
        if self.poses_sample != j {
            self.poses_sample = j;
            self.poses.fill(None);
        }
        *self.poses[obstacle].get_or_insert_with(|| self.scene.obstacles()[obstacle].pose_at(t))
    }

    /// The coarse pass, then the others in time order (nothing to measure without pairs).
    fn run(&mut self) -> Result<Outcome, CollisionError> {
        if self.scene.pairs().is_empty() {
            return Ok(Outcome::Complete);
        }
        let every_pair: Vec<usize> = (0..self.scene.pairs().len()).collect();
        // Per coarse sample, each pair's latest measurement at or before it: a coarse sample
        // is measured only for the pairs that the latest measurements do not prove (any
        // measured sample bounds every other one), so where the pairs stay far apart most
        // coarse samples take no distance at all.
        let mut coarse: Vec<Vec<Measured>> = Vec::new();
        let mut latest: Vec<Measured> = Vec::new();
        let mut pending = Vec::with_capacity(every_pair.len());
        // The samples after the earliest shortfall of the coarse pass do not change the
        // earliest one.
        let mut end = self.times.len();
        for j in (0..self.times.len()).step_by(COARSE_STRIDE) {
            if latest.is_empty() {
                pending.clone_from(&every_pair);
            } else {
                self.unproven(j, &latest, None, &mut pending)?;
            }
            if !pending.is_empty() {
                let Some(measured) = self.measure(j, &pending)? else {
                    return Ok(Outcome::ShortfallFound);
                };
                if latest.is_empty() {
                    latest = measured;
                } else {
                    for (&i, m) in pending.iter().zip(measured) {
                        latest[i] = m;
                    }
                }
            }
            coarse.push(latest.clone());
            if self.short_at.is_some() {
                end = j;
                break;
            }
        }
        let mut last: Vec<Measured> = Vec::new();
        for j in 0..end {
            if j % COARSE_STRIDE == 0 {
                last.clone_from(&coarse[j / COARSE_STRIDE]);
                continue;
            }
            let next = coarse.get(j / COARSE_STRIDE + 1);
            self.unproven(j, &last, next, &mut pending)?;
            if pending.is_empty() {
                continue;
            }
            let Some(measured) = self.measure(j, &pending)? else {
                return Ok(Outcome::ShortfallFound);
            };
            if self.short_at == Some(j) {
                return Ok(Outcome::ShortfallFound);
            }
            for (&i, m) in pending.iter().zip(measured) {
                last[i] = m;
            }
        }
        Ok(match self.short_at {
            Some(_) => Outcome::ShortfallFound,
            None => Outcome::Complete,
        })
    }

    /// Into `pending`: the pairs that sample `j` could matter to, given their last measurement
    /// `last` and the next coarse one `next`.
    fn unproven(
        &mut self,
        j: usize,
        last: &[Measured],
        next: Option<&Vec<Measured>>,
        pending: &mut Vec<usize>,
    ) -> Result<(), CollisionError> {
        pending.clear();
        let state = self.timing.state_at(self.times[j]);
        self.evaluator.move_to(state.s)?;
        let scene = self.scene;
        for (i, p) in scene.pairs().iter().enumerate() {
            let obstacle = self.obstacle_pose(j, state.t, p.obstacle);
            let q = self.evaluator.point.q.as_slice();
            let lower = |m: &Measured| {
                m.distance
                    - self.bound.robot(i, &m.q, q)
                    - self.bound.obstacle(i, &m.obstacle, &obstacle)
            };
            let mut bound = lower(&last[i]);
            if let Some(next) = next {
                bound = bound.max(lower(&next[i]));
            }
            let threshold = match self.goal {
                Goal::Minimum => self.scan.pairs[i].min_distance.max(p.eps),
                Goal::FirstShortfall { tolerance } => p.eps - tolerance,
                Goal::EarliestShortfall => p.eps,
            };
            // A NaN bound (an unbounded joint radius) proves nothing: measured.
            let proven = bound > threshold + BOUND_SLACK;
            if !proven {
                pending.push(i);
            }
        }
        Ok(())
    }

    /// Measures the pairs `which` at sample `j` and records them; `None` when the goal is the
    /// first shortfall and one falls short.
    fn measure(
        &mut self,
        j: usize,
        which: &[usize],
    ) -> Result<Option<Vec<Measured>>, CollisionError> {
        let state = self.timing.state_at(self.times[j]);
        self.evaluator.place_at(state.s)?;
        self.scan.measured += which.len();
        let mut measured = Vec::with_capacity(which.len());
        let scene = self.scene;
        for &i in which {
            let p = &scene.pairs()[i];
            let obstacle = self.obstacle_pose(j, state.t, p.obstacle);
            let d = self.evaluator.pair_distance_to(i, &obstacle);
            match self.goal {
                Goal::FirstShortfall { tolerance } if d < p.eps - tolerance => {
                    self.short_at = Some(j);
                    return Ok(None);
                }
                Goal::EarliestShortfall if d < p.eps => {
                    self.short_at = Some(self.short_at.map_or(j, |e| e.min(j)));
                }
                _ => {}
            }
            self.record(i, d, &state);
            measured.push(Measured {
                distance: d,
                q: self.evaluator.point.q.as_slice().to_vec(),
                obstacle,
            });
        }
        Ok(Some(measured))
    }

    /// Records pair `i` at distance `d` at `state`; of equal distances the earliest is kept
    /// (what a scan in time order would keep).
    fn record(&mut self, i: usize, d: f64, state: &PathState) {
        let k = state.interval;
        let (best, best_s) = (
            &mut self.scan.per_interval[i][k],
            &mut self.scan.per_interval_s[i][k],
        );
        if d < *best || (d == *best && state.s < *best_s) {
            *best = d;
            *best_s = state.s;
        }
        let pair = &mut self.scan.pairs[i];
        if d < pair.min_distance || (d == pair.min_distance && state.t < pair.t) {
            pair.min_distance = d;
            pair.t = state.t;
            pair.s = state.s;
        }
    }
}
