//! A seeded suite of collision-avoidance cases around the box_conveyor robot and path, shared by
//! the test (tests/collision_suite.rs, a few dozen cases) and the bench
//! (examples/bench_avoidance.rs, hundreds): boxes of varied sizes moving along x, y or z at
//! varied speeds, crossing the end effector's free-space path at varied times; two boxes at
//! once; a box at rest beside the path with a moving one; and the two-robot setting of section
//! V-B with varied joint-line paths (robot A in free space, its arm and end-effector tubes the
//! obstacles of robot B). Each case is solved by Algorithm I and judged independently:
//! - a certified motion keeps every clearance on a 1 kHz grid (GJK at every tick, no bound, no
//!   skipping), `ε − 1e-4 m`, and its limits;
//! - a case with a clear start (a slowed or delayed free-space motion that keeps every
//!   clearance) must end certified;
//! - `CannotBeAvoided` only for a pair at rest too close to the path, and never a solver's
//!   infeasibility as the answer.

#![allow(dead_code)]

use std::time::Instant;

use nalgebra::Vector3;
use toppath::algorithm::{attached_frame_pose, AttachedFrame, RobotData};
use toppath::collision::{
    collision_free_delay, collision_free_pause, collision_free_start, solve_collision,
    CollisionScene, CollisionSettings, CollisionStatus,
};
use toppath::experiments::box_conveyor;
use toppath::experiments::two_robots::{self, Robot};
use toppath::geometry::{distance, ConvexPolyhedron, Motion, Obstacle};
use toppath::nlp::SolveStatus;
use toppath::path::{GeometricPath, JointLine, PathPoint};
use toppath::robot::RobotModel;
use toppath::spatial::Pose;
use toppath::topp::{
    solve_free_space, CheckSettings, FreeSpaceProblem, FreeSpaceSettings, Limits, Timing,
};

/// The kinds of case.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// One box crossing the path.
    OneBox,
    /// Two boxes crossing the path.
    TwoBoxes,
    /// A box at rest beside the path and a moving one.
    RestingAndMoving,
    /// Robot B avoiding robot A's free-space motion, both on varied joint lines.
    TwoRobots,
}

/// One generated case.
#[derive(Debug, Clone)]
pub struct Case {
    pub index: usize,
    pub kind: Kind,
    /// Per box: half size (m), start centre (m), velocity (m/s).
    pub boxes: Vec<(f64, [f64; 3], [f64; 3])>,
    /// [`Kind::TwoRobots`]: the joint lines (start, end) of robot A and robot B.
    pub paths: Vec<([f64; 7], [f64; 7])>,
}

/// The judged outcome of one case.
#[derive(Debug, Clone)]
pub struct Outcome {
    pub case: Case,
    pub status: CollisionStatus,
    pub message: String,
    pub duration: f64,
    pub iterations: usize,
    pub seconds: f64,
    /// A slowed or delayed free-space motion keeps every clearance.
    pub clear_start: bool,
    /// The smallest margin `distance − ε` of the motion on the 1 kHz grid (m), for a
    /// certified one.
    pub clearance_1khz: f64,
    /// What the case violates of the suite's criteria (empty: none).
    pub violations: Vec<String>,
    /// Every round of the answer's strategy was solved (optimal or acceptable): its motion is
    /// an optimum of the last round, not the last iterate of a failed solve.
    pub rounds_solved: bool,
}

/// xorshift64*: a small seeded generator (the suite must be reproducible, not random-grade).
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed.max(1))
    }
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn pick(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// The robot, its path and what the suite measures on them, built once.
pub struct Suite {
    pub model: RobotModel,
    pub path: toppath::path::JointLine,
    pub settings: CollisionSettings,
    free: Timing,
    /// The tube centre along the free-space motion: (time, position).
    tube_track: Vec<(f64, Vector3<f64>)>,
}

impl Suite {
    pub fn new() -> Self {
        let model = box_conveyor::robot().unwrap();
        let path = box_conveyor::path();
        let limits = box_conveyor::limits(&model);
        let settings = CollisionSettings {
            gamma_t: 1.0,
            gamma_e: 0.0,
            ..Default::default()
        };
        let free = solve_free_space(&model, &path, &limits, &settings.free_space)
            .unwrap()
            .timing;
        let frame = AttachedFrame::with_offset(
            model.frame_id("panda_link7").unwrap(),
            Pose::from_translation(Vector3::new(0.0, 0.0, 0.5 * box_conveyor::TUBE_LENGTH)),
        );
        let mut data = RobotData::new(&model);
        let mut point = PathPoint::zeros(model.dof());
        let tube_track = (0..=40)
            .map(|j| {
                let t = free.duration() * j as f64 / 40.0;
                let state = free.state_at(t);
                path.evaluate_into(state.s, &mut point).unwrap();
                let pose =
                    attached_frame_pose(&model, &mut data, point.q.as_slice(), &frame).unwrap();
                (t, pose.translation)
            })
            .collect();
        Self {
            model,
            path,
            settings,
            free,
            tube_track,
        }
    }

    /// Case `index` of the suite of `seed`: its kind cycles through the kinds.
    pub fn case(&self, seed: u64, index: usize) -> Case {
        let mut rng = Rng::new(seed ^ (index as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15));
        let kind = [
            Kind::OneBox,
            Kind::TwoBoxes,
            Kind::RestingAndMoving,
            Kind::TwoRobots,
        ][index % 4];
        let mut boxes = Vec::new();
        if kind == Kind::TwoRobots {
            let mut line = || {
                let mut vary = |q: [f64; 7]| {
                    let mut q = q;
                    for j in [0, 1, 3] {
                        q[j] += rng.uniform(-0.25, 0.25);
                    }
                    q
                };
                (vary(two_robots::Q_START), vary(two_robots::Q_END))
            };
            let paths = vec![line(), line()];
            return Case {
                index,
                kind,
                boxes,
                paths,
            };
        }
        let moving = if kind == Kind::TwoBoxes { 2 } else { 1 };
        for _ in 0..moving {
            boxes.push(self.crossing_box(&mut rng));
        }
        if kind == Kind::RestingAndMoving {
            boxes.push(self.resting_box(&mut rng));
        }
        Case {
            index,
            kind,
            boxes,
            paths: Vec::new(),
        }
    }

    /// A box that is near the tube's free-space track at a random time of it, moving along x,
    /// y or z at 0.1–0.8 m/s, crossing at 0–1.5 times the free-space duration.
    fn crossing_box(&self, rng: &mut Rng) -> (f64, [f64; 3], [f64; 3]) {
        let half = rng.uniform(0.05, 0.15);
        let (_, at) = self.tube_track[rng.pick(self.tube_track.len())];
        let offset = Vector3::new(
            rng.uniform(-0.12, 0.12),
            rng.uniform(-0.12, 0.12),
            rng.uniform(-0.12, 0.12),
        );
        let mut velocity = Vector3::zeros();
        velocity[rng.pick(3)] = rng.uniform(0.1, 0.8) * if rng.pick(2) == 0 { 1.0 } else { -1.0 };
        let crossing = rng.uniform(0.0, 1.5) * self.free.duration();
        let start = at + offset - velocity * crossing;
        (half, start.into(), velocity.into())
    }

    /// A box at rest 6–20 cm (surface to tube axis, roughly) beside the tube's track.
    fn resting_box(&self, rng: &mut Rng) -> (f64, [f64; 3], [f64; 3]) {
        let half = rng.uniform(0.03, 0.08);
        let (_, at) = self.tube_track[rng.pick(self.tube_track.len())];
        let direction =
            Vector3::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), 1.0).normalize();
        let gap = box_conveyor::TUBE_RADIUS + half * 3.0_f64.sqrt() + rng.uniform(0.06, 0.2);
        (half, (at + direction * gap).into(), [0.0; 3])
    }

    /// The scene of `case`: the tube against every box at `ε` = 1 cm.
    pub fn scene(&self, case: &Case) -> CollisionScene {
        let obstacles = case
            .boxes
            .iter()
            .enumerate()
            .map(|(i, &(half, start, velocity))| {
                let cube = ConvexPolyhedron::cuboid(Vector3::repeat(half)).unwrap();
                let start = Pose::from_translation(Vector3::from(start));
                let motion = if velocity == [0.0; 3] {
                    Motion::Static(start)
                } else {
                    Motion::constant_velocity(start, Vector3::from(velocity), Vector3::zeros())
                        .unwrap()
                };
                Obstacle::new(&format!("box{i}"), vec![cube], motion).unwrap()
            })
            .collect();
        let body = box_conveyor::end_effector(&self.model).unwrap();
        CollisionScene::all_pairs(vec![body], obstacles, box_conveyor::EPS).unwrap()
    }

    /// The follower's problem of a [`Kind::TwoRobots`] case: robot B's model, path and scene
    /// (its bodies against robot A's, moving with A's free-space motion along its path).
    fn two_robot_problem(&self, case: &Case) -> (RobotModel, JointLine, CollisionScene) {
        let (a, b) = (case.paths[0], case.paths[1]);
        let leader = two_robots::robot(Robot::A).unwrap();
        let leader_path = JointLine::new(&a.0, &a.1).unwrap();
        let free_settings = FreeSpaceSettings::with_intervals(two_robots::INTERVALS);
        let limits = two_robots::limits(&leader);
        let leader_timing = solve_free_space(&leader, &leader_path, &limits, &free_settings)
            .unwrap()
            .timing;
        let obstacles = two_robots::leader_obstacles(
            Robot::A,
            &leader,
            &leader_path,
            &leader_timing,
            two_robots::SAMPLE_RATE_HZ,
        )
        .unwrap();
        let follower = two_robots::robot(Robot::B).unwrap();
        let bodies = two_robots::bodies(Robot::B, &follower).unwrap();
        let scene = CollisionScene::all_pairs(bodies, obstacles, two_robots::EPS).unwrap();
        (follower, JointLine::new(&b.0, &b.1).unwrap(), scene)
    }

    /// Solves `case` and judges it.
    pub fn run(&self, case: Case) -> Outcome {
        let (model, path, scene, mut settings) = if case.kind == Kind::TwoRobots {
            let (model, path, scene) = self.two_robot_problem(&case);
            let variant = two_robots::Variant {
                priority: Robot::A,
                use_intervals: true,
            };
            (model, path, scene, two_robots::collision_settings(&variant))
        } else {
            let settings = self.settings.clone();
            (
                self.model.clone(),
                self.path.clone(),
                self.scene(&case),
                settings,
            )
        };
        // The suite's collision solver for every kind (two-robot cases bring their settings).
        settings.backend = self.settings.backend.clone();
        let limits = Limits::from_model(&model);
        let started = Instant::now();
        let solved = solve_collision(&model, &path, &limits, &scene, &settings);
        let seconds = started.elapsed().as_secs_f64();
        let problem = Problem {
            model: &model,
            path: &path,
            scene: &scene,
            settings: &settings,
        };
        let clear_start = problem.has_clear_start();
        let solution = match solved {
            Ok(solution) => solution,
            Err(e) => {
                return Outcome {
                    case,
                    status: CollisionStatus::NotCertified,
                    message: e.to_string(),
                    duration: f64::NAN,
                    iterations: 0,
                    seconds,
                    clear_start,
                    clearance_1khz: f64::NAN,
                    violations: vec![format!("error: {e}")],
                    rounds_solved: false,
                };
            }
        };
        let mut violations = Vec::new();
        let mut clearance_1khz = f64::NAN;
        if solution.is_certified() {
            clearance_1khz = problem.worst_margin_1khz(&solution.timing);
            if clearance_1khz < -1e-4 {
                violations.push(format!(
                    "certified but {clearance_1khz:.6} m short of eps at 1 kHz"
                ));
            }
            if !solution.check.holds(settings.free_space.tolerance) {
                violations.push("certified but a limit is exceeded".to_string());
            }
        } else if clear_start && solution.status != CollisionStatus::CannotBeAvoided {
            violations.push("a clear start exists but the case is not certified".to_string());
        }
        if solution.status == CollisionStatus::SolverFailed(SolveStatus::Infeasible) {
            violations.push("a solver's infeasibility given as the answer".to_string());
        }
        if solution.status == CollisionStatus::CannotBeAvoided && !problem.proven_unavoidable() {
            violations
                .push("cannot be avoided, but no pair is short at the start or at rest".into());
        }
        Outcome {
            case,
            status: solution.status.clone(),
            message: solution.message.clone(),
            duration: solution.duration,
            iterations: solution.iterations,
            seconds,
            clear_start,
            clearance_1khz,
            violations,
            rounds_solved: solution.rounds.iter().all(|r| r.status.is_success()),
        }
    }
}

/// One case's follower problem, for the independent judgements.
struct Problem<'a> {
    model: &'a RobotModel,
    path: &'a JointLine,
    scene: &'a CollisionScene,
    settings: &'a CollisionSettings,
}

impl Problem<'_> {
    /// A slowed, delayed or paused free-space motion keeps every pair clear.
    fn has_clear_start(&self) -> bool {
        let check = CheckSettings::default();
        let (model, path, scene) = (self.model, self.path, self.scene);
        let limits = Limits::from_model(model);
        let problem =
            FreeSpaceProblem::new(model, path, &limits, &self.settings.free_space).unwrap();
        let free = problem.solve().unwrap().timing;
        let inf = f64::INFINITY;
        collision_free_start(model, path, scene, &free, &check)
            .unwrap()
            .is_some()
            || collision_free_delay(model, path, scene, &free, &check, inf)
                .unwrap()
                .is_some()
            || collision_free_pause(&problem, scene, &free, &check, inf)
                .unwrap()
                .is_some()
    }

    /// An independent confirmation that no motion avoids the scene: a pair short of its `ε` at
    /// `q(0)` with the obstacle where it is at `t = 0`, an obstacle at rest short of its `ε` at
    /// one of 2001 points of the path, or a barrier in the sampled plane of path position and
    /// time ([`Problem::sampled_barrier`]).
    fn proven_unavoidable(&self) -> bool {
        let mut data = RobotData::new(self.model);
        let mut point = PathPoint::zeros(self.model.dof());
        let mut short_at = |s: f64, at_rest_only: bool| {
            self.path.evaluate_into(s, &mut point).unwrap();
            self.scene.pairs().iter().any(|p| {
                let body = &self.scene.bodies()[p.body];
                let obstacle = &self.scene.obstacles()[p.obstacle];
                let rest = obstacle.motion().rest_pose();
                if at_rest_only && rest.is_none() {
                    return false;
                }
                let pose = body
                    .pose(self.model, &mut data, point.q.as_slice())
                    .unwrap();
                let obstacle_pose = rest.unwrap_or_else(|| obstacle.pose_at(0.0));
                distance(
                    &body.parts()[p.body_part],
                    &pose,
                    &obstacle.parts()[p.obstacle_part],
                    &obstacle_pose,
                )
                .distance
                    < p.eps - 1e-4
            })
        };
        short_at(0.0, false)
            || (0..=2000).any(|j| short_at(j as f64 / 2000.0, true))
            || self.sampled_barrier()
    }

    /// Independent evidence of a barrier in the plane of path position and time (the proof of
    /// the library's collision/barrier.rs): on 301 × 901 sample points of `[0, 1] × [0, 6 T]`
    /// (`T` the free-space duration), no chain of clear points not before the free-space
    /// motion's arrival, each right of, above or diagonally above-right of the one before,
    /// leads from `(0, 0)` to `s = 1` or to the top.
    fn sampled_barrier(&self) -> bool {
        let (columns, rows) = (300, 900);
        let limits = Limits::from_model(self.model);
        let free = solve_free_space(self.model, self.path, &limits, &self.settings.free_space)
            .unwrap()
            .timing;
        let horizon = 6.0 * free.duration();
        let mut data = RobotData::new(self.model);
        let mut point = PathPoint::zeros(self.model.dof());
        let mut previous = vec![false; rows + 1];
        for j in 0..=columns {
            self.path
                .evaluate_into(j as f64 / columns as f64, &mut point)
                .unwrap();
            let poses: Vec<Pose<f64>> = self
                .scene
                .bodies()
                .iter()
                .map(|b| b.pose(self.model, &mut data, point.q.as_slice()).unwrap())
                .collect();
            let mut current = vec![false; rows + 1];
            for i in 0..=rows {
                let reached = (j == 0 && i == 0)
                    || previous[i]
                    || (i > 0 && (current[i - 1] || previous[i - 1]));
                if !reached {
                    continue;
                }
                let t = horizon * i as f64 / rows as f64;
                // No motion is at s before the time-optimal free-space motion.
                let arrived = t >= free.time_at_s(j as f64 / columns as f64);
                let clear = arrived
                    && self.scene.pairs().iter().all(|p| {
                        let obstacle = &self.scene.obstacles()[p.obstacle];
                        distance(
                            &self.scene.bodies()[p.body].parts()[p.body_part],
                            &poses[p.body],
                            &obstacle.parts()[p.obstacle_part],
                            &obstacle.pose_at(t),
                        )
                        .distance
                            >= p.eps - 1e-4
                    });
                if clear && (i == rows || j == columns) {
                    return false;
                }
                current[i] = clear;
            }
            if current.iter().all(|&c| !c) {
                return true;
            }
            previous = current;
        }
        false
    }

    /// The smallest margin `distance − ε` of every pair along `timing` on a 1 kHz grid, by GJK
    /// at every tick (m).
    fn worst_margin_1khz(&self, timing: &Timing) -> f64 {
        let mut data = RobotData::new(self.model);
        let mut point = PathPoint::zeros(self.model.dof());
        let ticks = (timing.duration() * 1000.0).ceil() as usize;
        let mut smallest = f64::INFINITY;
        for j in 0..=ticks {
            let state = timing.state_at(j as f64 / 1000.0);
            self.path.evaluate_into(state.s, &mut point).unwrap();
            for p in self.scene.pairs() {
                let body = &self.scene.bodies()[p.body];
                let pose = body
                    .pose(self.model, &mut data, point.q.as_slice())
                    .unwrap();
                let obstacle = &self.scene.obstacles()[p.obstacle];
                let d = distance(
                    &body.parts()[p.body_part],
                    &pose,
                    &obstacle.parts()[p.obstacle_part],
                    &obstacle.pose_at(state.t),
                )
                .distance;
                smallest = smallest.min(d - p.eps);
            }
        }
        smallest
    }
}

/// A one-line name of an outcome's status.
pub fn status_name(status: &CollisionStatus) -> String {
    match status {
        CollisionStatus::SolverFailed(s) => format!("SolverFailed({s:?})"),
        other => format!("{other:?}"),
    }
}
