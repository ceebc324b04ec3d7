//! Algorithm I certifies avoidable motions that the paper's single start (the uniformly slowed
//! free-space motion) missed: the box_conveyor scene with only the box changed, two cases found
//! by trying boxes of other sizes, speeds and positions (issue "Algorithm I certifies every
//! avoidable motion"). Before, the first ended `SolverFailed(Infeasible)` (shown as
//! "infeasible") and the second `NotCertified` after 8 rounds that re-solved the same problem.
//! Both have a simple collision-free motion: the free-space motion after a wait at `s = 0`.
//!
//! Every certified motion is checked here independently: the tube–box distance by parry's
//! GJK on a 1 kHz grid from the robot's configuration at each time (no bound, no skipping).

use nalgebra::Vector3;
use toppath::algorithm::RobotData;
use toppath::collision::{
    collision_free_delay, collision_free_pause, collision_free_start, solve_collision,
    ClearanceEvaluator, CollisionScene, CollisionSettings, CollisionSolution, CollisionStatus,
};
use toppath::experiments::box_conveyor;
use toppath::geometry::{distance, ConvexPolyhedron, Motion, Obstacle};
use toppath::path::{GeometricPath, PathPoint};
use toppath::spatial::Pose;
use toppath::topp::{solve_free_space, CheckSettings, FreeSpaceProblem, Grid, Timing};

/// The box_conveyor scene (Table I row 1: `γ_t = 1`, `γ_E = 0`, N = 50, ε = 1 cm) with a
/// cube of half-size `half` (m) whose centre moves as `start + velocity t`.
fn scene(half: f64, start: [f64; 3], velocity: [f64; 3]) -> (CollisionScene, CollisionSettings) {
    scene_of(&[(half, start, velocity)])
}

/// [`scene`] with several cubes `(half, start, velocity)`.
fn scene_of(boxes: &[(f64, [f64; 3], [f64; 3])]) -> (CollisionScene, CollisionSettings) {
    let model = box_conveyor::robot().unwrap();
    let obstacles = boxes
        .iter()
        .enumerate()
        .map(|(i, &(half, start, velocity))| {
            let cube = ConvexPolyhedron::cuboid(Vector3::repeat(half)).unwrap();
            let motion = Motion::constant_velocity(
                Pose::from_translation(Vector3::from(start)),
                Vector3::from(velocity),
                Vector3::zeros(),
            )
            .unwrap();
            Obstacle::new(&format!("box{i}"), vec![cube], motion).unwrap()
        })
        .collect();
    let body = box_conveyor::end_effector(&model).unwrap();
    let scene = CollisionScene::all_pairs(vec![body], obstacles, box_conveyor::EPS).unwrap();
    let settings = CollisionSettings {
        gamma_t: 1.0,
        gamma_e: 0.0,
        ..Default::default()
    };
    (scene, settings)
}

fn solve(scene: &CollisionScene, settings: &CollisionSettings) -> CollisionSolution {
    let model = box_conveyor::robot().unwrap();
    let path = box_conveyor::path();
    let limits = box_conveyor::limits(&model);
    solve_collision(&model, &path, &limits, scene, settings).unwrap()
}

/// The smallest tube–box distance (over the boxes) along `timing` on a 1 kHz grid, measured
/// directly.
fn min_distance_1khz(scene: &CollisionScene, timing: &Timing) -> f64 {
    let model = box_conveyor::robot().unwrap();
    let path = box_conveyor::path();
    let mut data = RobotData::new(&model);
    let mut point = PathPoint::zeros(model.dof());
    let body = &scene.bodies()[0];
    let samples = (timing.duration() * 1000.0).ceil() as usize;
    (0..=samples)
        .flat_map(|j| {
            let state = timing.state_at(j as f64 / 1000.0);
            path.evaluate_into(state.s, &mut point).unwrap();
            let pose = body.pose(&model, &mut data, point.q.as_slice()).unwrap();
            scene
                .obstacles()
                .iter()
                .map(|obstacle| {
                    distance(
                        &body.parts()[0],
                        &pose,
                        &obstacle.parts()[0],
                        &obstacle.pose_at(state.t),
                    )
                    .distance
                })
                .collect::<Vec<_>>()
        })
        .fold(f64::INFINITY, f64::min)
}

/// The duration of the shortest clear delayed start (the free-space motion after a wait).
fn delayed_start_duration(scene: &CollisionScene, free: &Timing) -> f64 {
    let model = box_conveyor::robot().unwrap();
    let path = box_conveyor::path();
    let (timing, _) = collision_free_delay(
        &model,
        &path,
        scene,
        free,
        &CheckSettings::default(),
        f64::INFINITY,
    )
    .unwrap()
    .expect("a delay clears the box");
    timing.duration()
}

fn assert_certified_and_clear(case: &str, half: f64, start: [f64; 3], velocity: [f64; 3]) {
    let (scene, settings) = scene(half, start, velocity);
    let solution = solve(&scene, &settings);
    assert_eq!(
        solution.status,
        CollisionStatus::Certified,
        "{case}: {}",
        solution.message
    );
    let model = box_conveyor::robot().unwrap();
    let limits = box_conveyor::limits(&model);
    let free = solve_free_space(&model, &box_conveyor::path(), &limits, &settings.free_space)
        .unwrap()
        .timing;
    let delayed = delayed_start_duration(&scene, &free);
    assert!(
        solution.duration <= delayed + 1e-9,
        "{case}: T = {} s is longer than the clear delayed start's {delayed} s",
        solution.duration
    );
    let clearance = min_distance_1khz(&scene, &solution.timing);
    assert!(
        clearance >= box_conveyor::EPS - 1e-4,
        "{case}: the certified motion comes to {clearance} m of the box"
    );
    assert!(solution.check.holds(settings.free_space.tolerance));
    assert!(!solution.strategies.is_empty());
}

/// Was `SolverFailed(Infeasible)`: the rounds from the delayed start end locally infeasible,
/// and the delayed start itself is the certified answer (no faster motion was certified).
#[test]
#[allow(clippy::approx_constant)] // 0.3180 m is the case's x, not 1/π
fn a_box_that_crosses_early_is_let_through_first() {
    assert_certified_and_clear(
        "half 0.0977, start (0.3180, -0.2983, 0.2618), velocity 0.3069",
        0.0977,
        [0.3180, -0.2983, 0.2618],
        [0.3069, 0.0, 0.0],
    );
}

/// Was `NotCertified` after 8 rounds with the same worst margin: the shortfall sat just beside
/// a node, where asking the node for more changed nothing; it now gets an interior point.
#[test]
fn a_shortfall_beside_a_node_is_tightened_where_it_is() {
    assert_certified_and_clear(
        "half 0.1282, start (0.1867, 0.0553, 0.2555), velocity 0.5780",
        0.1282,
        [0.1867, 0.0553, 0.2555],
        [0.5780, 0.0, 0.0],
    );
}

/// Two boxes, one rising through the path early and one crossing it later (case 49 of the
/// seeded suite): neither a slower free-space motion nor a wait at the start clears both, but
/// a pause on the way does (the robot lets the first box pass at s = 0.24, then the second
/// passes behind it). The pause start keeps its clearance on a 1 kHz grid, and the motion solved
/// from it is certified, clear, and no longer than it.
#[test]
fn a_pause_on_the_way_lets_two_boxes_pass() {
    let boxes = [
        (
            0.0664877367065862,
            [
                0.5189887395241866,
                -0.11294506566518409,
                0.16669237804633263,
            ],
            [0.0, 0.0, 0.6247366105710348],
        ),
        (
            0.09313216244173637,
            [0.432864469956938, -0.7373991932188727, 0.3240895294045761],
            [0.0, 0.413319830283422, 0.0],
        ),
    ];
    let (scene, settings) = scene_of(&boxes);
    let model = box_conveyor::robot().unwrap();
    let path = box_conveyor::path();
    let limits = box_conveyor::limits(&model);
    let problem = FreeSpaceProblem::new(&model, &path, &limits, &settings.free_space).unwrap();
    let free = problem.solve().unwrap().timing;
    let check = CheckSettings::default();
    let inf = f64::INFINITY;
    assert!(collision_free_start(&model, &path, &scene, &free, &check)
        .unwrap()
        .is_none());
    assert!(
        collision_free_delay(&model, &path, &scene, &free, &check, inf)
            .unwrap()
            .is_none()
    );
    let (start, pause) = collision_free_pause(&problem, &scene, &free, &check, inf)
        .unwrap()
        .expect("a pause on the way clears both boxes");
    assert!(pause.s > 0.0 && pause.s < 1.0 && pause.seconds > 0.0);
    let start_clearance = min_distance_1khz(&scene, &start);
    assert!(
        start_clearance >= box_conveyor::EPS,
        "the pause start comes to {start_clearance} m"
    );
    let solution = solve(&scene, &settings);
    assert_eq!(
        solution.status,
        CollisionStatus::Certified,
        "{}",
        solution.message
    );
    assert!(solution.duration <= start.duration() + 1e-9);
    let clearance = min_distance_1khz(&scene, &solution.timing);
    assert!(
        clearance >= box_conveyor::EPS - 1e-4,
        "the certified motion comes to {clearance} m of a box"
    );
    assert!(solution.check.holds(settings.free_space.tolerance));
    assert!(solution
        .strategies
        .iter()
        .any(|s| s.start.contains("pause")));
}

/// A box that moves along the path towards its start (case 24 of the seeded suite): in the
/// plane of path position and time it sweeps from s = 1 at t = 0 back to s = 0, a barrier
/// between the start and every way to s = 1. The answer is `CannotBeAvoided` with that proof,
/// before any NLP; the box is clear of the robot at q(0) at t = 0 and of q(1), so the proofs at
/// the path's ends do not apply. (tests/collision_suite.rs confirms the barrier on sampled
/// points independently.)
#[test]
fn a_box_that_sweeps_the_path_towards_its_start_cannot_be_avoided() {
    let (scene, settings) = scene(
        0.0821497854107052,
        [0.516743673325029, 0.5121585018394674, 0.4467724735825429],
        [0.0, -0.43220364848174486, 0.0],
    );
    let solution = solve(&scene, &settings);
    assert_eq!(
        solution.status,
        CollisionStatus::CannotBeAvoided,
        "{}",
        solution.message
    );
    assert!(
        solution.message.contains("enclose the start"),
        "{}",
        solution.message
    );
    assert_eq!(solution.iterations, 0, "decided before any NLP");
    let model = box_conveyor::robot().unwrap();
    let path = box_conveyor::path();
    let mut evaluator = ClearanceEvaluator::new(&model, &path, &scene);
    evaluator.place_at(0.0).unwrap();
    assert!(evaluator.pair_distance(0, 0.0) > box_conveyor::EPS);
}

/// A delayed timing waits at rest at `s = 0`, then moves as before: same shape, shifted.
#[test]
fn a_delayed_timing_waits_then_moves_as_before() {
    let grid = Grid::uniform(4).unwrap();
    let timing = Timing::new(&grid, &[0.0, 1.0, 2.0, 1.0, 0.0]).unwrap();
    let delayed = timing.clone().delayed(0.5).unwrap();
    assert!((delayed.duration() - timing.duration() - 0.5).abs() < 1e-12);
    assert_eq!(delayed.start_delay(), 0.5);
    let waiting = delayed.state_at(0.3);
    assert_eq!((waiting.s, waiting.sdot, waiting.sddot), (0.0, 0.0, 0.0));
    assert_eq!(waiting.t, 0.3);
    for t in [0.1, 0.4, 0.9, 1.3] {
        let (a, b) = (timing.state_at(t), delayed.state_at(t + 0.5));
        assert!((a.s - b.s).abs() < 1e-12 && (a.sdot - b.sdot).abs() < 1e-12);
    }
    // Only a motion from rest can wait.
    let moving = Timing::new(&grid, &[1.0, 1.0, 2.0, 1.0, 0.0]).unwrap();
    assert!(moving.delayed(0.5).is_err());
    assert!(timing.delayed(-1.0).is_err());
}

/// The tube's centre (m) at the path's start (`s = 0`) or end (`s = 1`).
fn tube_centre(s: f64) -> Vector3<f64> {
    let model = box_conveyor::robot().unwrap();
    let body = box_conveyor::end_effector(&model).unwrap();
    let mut point = PathPoint::zeros(model.dof());
    box_conveyor::path().evaluate_into(s, &mut point).unwrap();
    let pose = body
        .pose(&model, &mut RobotData::new(&model), point.q.as_slice())
        .unwrap();
    pose.transform_point(&Vector3::new(0.0, 0.0, 0.5 * box_conveyor::TUBE_LENGTH))
}

fn solve_against(motion: Motion) -> CollisionSolution {
    let model = box_conveyor::robot().unwrap();
    let cube = ConvexPolyhedron::cuboid(Vector3::repeat(0.05)).unwrap();
    let obstacle = Obstacle::new("box", vec![cube], motion).unwrap();
    let body = box_conveyor::end_effector(&model).unwrap();
    let scene = CollisionScene::all_pairs(vec![body], vec![obstacle], box_conveyor::EPS).unwrap();
    solve(&scene, &CollisionSettings::default())
}

/// Every motion is at q(0) at t = 0: a box there then, even one that leaves at once, cannot be
/// avoided, and the answer says why without a solve.
#[test]
fn a_box_on_the_start_configuration_at_time_zero_cannot_be_avoided() {
    let motion = Motion::constant_velocity(
        Pose::from_translation(tube_centre(0.0)),
        Vector3::new(0.0, 0.0, 1.0),
        Vector3::zeros(),
    )
    .unwrap();
    let solution = solve_against(motion);
    assert_eq!(solution.status, CollisionStatus::CannotBeAvoided);
    assert!(
        solution.message.contains("at t = 0"),
        "{}",
        solution.message
    );
    assert_eq!(solution.iterations, 0);
}

/// Every motion ends at q(1) no earlier than the free-space T: a box that parks there before
/// then cannot be avoided; one that parks there later can (the robot arrives first).
#[test]
fn a_box_parked_on_the_end_configuration_cannot_be_avoided_only_if_it_arrives_first() {
    let end = tube_centre(1.0);
    let away = end + Vector3::new(0.0, 0.0, 0.6);
    let parked_at = |t: f64| {
        Motion::waypoints(
            vec![0.0, t],
            vec![Pose::from_translation(away), Pose::from_translation(end)],
        )
        .unwrap()
    };
    let early = solve_against(parked_at(0.5));
    assert_eq!(early.status, CollisionStatus::CannotBeAvoided);
    assert!(early.message.contains("rests"), "{}", early.message);
    let late = solve_against(parked_at(30.0));
    assert_ne!(
        late.status,
        CollisionStatus::CannotBeAvoided,
        "{}",
        late.message
    );
}
