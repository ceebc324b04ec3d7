//! Online re-planning (`toppath::replan`): from the start it reproduces the offline solution,
//! from a moving mid-path state it continues the motion, the budget holds, and the stop is
//! certified or reported unsafe with the pair, time and distance.

use std::time::Instant;

use nalgebra::Vector3;
use toppath::collision::{solve_collision, CollisionScene, CollisionSettings};
use toppath::experiments::box_conveyor;
use toppath::geometry::{ConvexPolyhedron, Motion, Obstacle};
use toppath::replan::{
    ConstantVelocityEstimator, ExecutedState, Plan, ReplanSettings, ReplanStatus, Replanner,
};
use toppath::robot::RobotModel;
use toppath::spatial::Pose;
use toppath::topp::Limits;

fn setup() -> (RobotModel, Limits, CollisionScene) {
    let model = box_conveyor::robot().unwrap();
    let limits = box_conveyor::limits(&model);
    let scene = box_conveyor::scene(&model).unwrap();
    (model, limits, scene)
}

/// The offline solution as the plan being executed.
fn offline_plan(model: &RobotModel, limits: &Limits, scene: &CollisionScene) -> Plan {
    let solution = solve_collision(
        model,
        &box_conveyor::path(),
        limits,
        scene,
        &CollisionSettings::default(),
    )
    .unwrap();
    assert!(solution.is_certified());
    Plan {
        status: ReplanStatus::Replanned,
        start: ExecutedState::at_rest(0.0, 0.0),
        certified_until: solution.duration,
        timing: Some(solution.timing.clone()),
        worst_margin: solution.worst_margin(),
        iterations: solution.iterations,
        seconds: solution.total_seconds,
        message: String::new(),
    }
}

/// The scene with a box at rest centred at `centre`.
fn parked_box(model: &RobotModel, centre: Vector3<f64>) -> CollisionScene {
    let cube = ConvexPolyhedron::cuboid(Vector3::repeat(box_conveyor::BOX_HALF_SIZE)).unwrap();
    let obstacle = Obstacle::new(
        "parked box",
        vec![cube],
        Motion::Static(Pose::from_translation(centre)),
    )
    .unwrap();
    CollisionScene::all_pairs(
        vec![box_conveyor::end_effector(model).unwrap()],
        vec![obstacle],
        box_conveyor::EPS,
    )
    .unwrap()
}

#[test]
fn a_replan_from_the_start_reproduces_the_offline_solution() {
    let (model, limits, scene) = setup();
    let path = box_conveyor::path();
    let offline = offline_plan(&model, &limits, &scene);
    let replanner = Replanner::new(&model, &path, &limits, ReplanSettings::default()).unwrap();
    let plan = replanner
        .replan(ExecutedState::at_rest(0.0, 0.0), &scene, None)
        .unwrap();
    assert_eq!(plan.status, ReplanStatus::Replanned, "{}", plan.message);
    let t_offline = offline.end_time();
    assert!(
        (plan.end_time() - t_offline).abs() <= 1e-6 * t_offline,
        "re-plan T = {} against offline {}",
        plan.end_time(),
        t_offline
    );
    assert!(plan.worst_margin >= -1e-4);
}

#[test]
fn a_replan_from_a_moving_state_continues_the_motion() {
    let (model, limits, scene) = setup();
    let path = box_conveyor::path();
    let offline = offline_plan(&model, &limits, &scene);
    let replanner = Replanner::new(&model, &path, &limits, ReplanSettings::default()).unwrap();
    for fraction in [0.3, 0.5, 0.7] {
        let t0 = fraction * offline.end_time();
        let at = offline.state_at(t0);
        assert!(at.sdot > 0.0);
        let state = ExecutedState {
            t: t0,
            s: at.s,
            sdot: at.sdot,
        };
        let plan = replanner.replan(state, &scene, Some(&offline)).unwrap();
        assert_eq!(plan.status, ReplanStatus::Replanned, "{}", plan.message);
        // Continuous in s and sdot where it takes over.
        let first = plan.state_at(t0);
        assert!((first.s - at.s).abs() < 1e-12, "{} vs {}", first.s, at.s);
        assert!(
            (first.sdot - at.sdot).abs() < 1e-9 * at.sdot.max(1.0),
            "{} vs {}",
            first.sdot,
            at.sdot
        );
        // It reaches the end at rest, certified, no later than the rest of the offline motion
        // (the same problem on the rest of the path, on a grid of the same spacing).
        let end = plan.state_at(plan.end_time() + 1.0);
        assert_eq!(end.s, 1.0);
        assert_eq!(end.sdot, 0.0);
        assert!(plan.worst_margin >= -1e-4);
        assert!(
            plan.end_time() <= offline.end_time() + 5e-3,
            "at {fraction}: arrives {} against {}",
            plan.end_time(),
            offline.end_time()
        );
    }
}

#[test]
fn the_budget_holds() {
    let (model, limits, scene) = setup();
    let path = box_conveyor::path();
    for budget in [0.002, 0.01] {
        let settings = ReplanSettings {
            budget_seconds: budget,
            ..ReplanSettings::default()
        };
        let replanner = Replanner::new(&model, &path, &limits, settings).unwrap();
        let started = Instant::now();
        let plan = replanner
            .replan(ExecutedState::at_rest(0.0, 0.0), &scene, None)
            .unwrap();
        let elapsed = started.elapsed().as_secs_f64();
        assert!(
            matches!(
                plan.status,
                ReplanStatus::Replanned | ReplanStatus::Stopping
            ),
            "{:?}",
            plan.status
        );
        assert!(plan.worst_margin >= -1e-4);
        // The solve stops at its first iteration after the budget; what follows it (the
        // certification of the best motion or the stop's checks) is bounded work.
        assert!(
            elapsed <= budget + 0.02,
            "budget {budget} s, took {elapsed} s ({:?})",
            plan.status
        );
    }
}

#[test]
fn a_box_parked_ahead_makes_the_robot_stop_before_it() {
    let (model, limits, _) = setup();
    let path = box_conveyor::path();
    let replanner = Replanner::new(&model, &path, &limits, ReplanSettings::default()).unwrap();
    // Where the tube is at s = 0.8 of the path, moving at half the free-space speed at s = 0.3.
    let free = toppath::topp::solve_free_space(
        &model,
        &path,
        &limits,
        &toppath::topp::FreeSpaceSettings::with_intervals(50),
    )
    .unwrap();
    let at = free.timing.state_at(free.timing.time_at_s(0.3));
    let tube_at = |s: f64| {
        let q = toppath::path::GeometricPath::evaluate(&path, s).unwrap().q;
        let mut data = toppath::algorithm::RobotData::new(&model);
        let body = box_conveyor::end_effector(&model).unwrap();
        toppath::algorithm::attached_frame_pose(&model, &mut data, q.as_slice(), body.frame())
            .unwrap()
            .translation
    };
    let far = parked_box(&model, tube_at(0.8) + Vector3::new(0.0, 0.0, 0.05));
    let state = ExecutedState {
        t: 0.0,
        s: 0.3,
        sdot: 0.5 * at.sdot,
    };
    let plan = replanner.replan(state, &far, None).unwrap();
    assert_eq!(plan.status, ReplanStatus::Stopping, "{}", plan.message);
    let timing = plan.timing.as_ref().unwrap();
    let stop = plan.state_at(plan.end_time());
    assert_eq!(stop.sdot, 0.0);
    assert!(stop.s > 0.3 && stop.s < 0.8, "stops at {}", stop.s);
    assert!(timing.b.iter().all(|b| *b <= timing.b[0] + 1e-12));
    assert!(plan.worst_margin >= -1e-4);
    assert!(plan.certified_until >= plan.end_time() + 1.0 - 1e-9);
    // A box just ahead of the moving robot: even braking hits it.
    let near = parked_box(&model, tube_at(0.33));
    let fast = ExecutedState {
        t: 0.0,
        s: 0.3,
        sdot: at.sdot,
    };
    let plan = replanner.replan(fast, &near, None).unwrap();
    match &plan.status {
        ReplanStatus::Unsafe(report) => {
            assert!(report.pair.contains("parked box"), "{report:?}");
            assert!(report.distance < box_conveyor::EPS, "{report:?}");
            assert!(report.t >= 0.0 && report.s >= 0.3, "{report:?}");
        }
        other => panic!("expected Unsafe, got {other:?}: {}", plan.message),
    }
    assert!(plan.timing.is_none());
}

#[test]
fn the_estimator_recovers_a_constant_velocity_within_its_uncertainty() {
    let velocity = Vector3::new(0.65, 0.0, 0.0);
    let start = Vector3::new(0.2, 0.15, 0.3);
    let mut estimator = ConstantVelocityEstimator::new(
        10,
        0.005,
        Vector3::new(0.5, 0.0, 0.0),
        Vector3::repeat(0.1),
    )
    .unwrap();
    let mut rng = 7_u64;
    let mut noise = || {
        // Box–Muller from a 64-bit LCG (seeded, reproducible).
        let mut uniform = || {
            rng = rng
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((rng >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let (u, v) = (uniform(), uniform());
        0.005 * (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    };
    for i in 0..20 {
        let t = 0.05 * i as f64;
        let z = start + velocity * t + Vector3::new(noise(), noise(), noise());
        estimator.add_measurement(t, z).unwrap();
    }
    let estimate = estimator.estimate().unwrap();
    let std_v = estimate.covariance[0][(1, 1)].sqrt();
    assert!((estimate.velocity - velocity).amax() < 3.0 * std_v + 1e-12);
    // The predicted position 1 s ahead lies within the 3-sigma margin.
    let t = estimate.time + 1.0;
    let error = (estimate.position_at(t) - (start + velocity * t)).norm();
    assert!(error < estimate.margin(estimate.time, t, 3.0), "{error}");
    assert!(estimate.margin(estimate.time, t, 3.0) < 0.1);
    // A time that does not increase is refused.
    assert!(estimator.add_measurement(0.5, start).is_err());
}
