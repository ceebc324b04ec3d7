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
        constrained: solution.constrained.clone(),
        multipliers: solution.multipliers.clone(),
        intervals: Vec::new(),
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
        let state = ExecutedState::from(at);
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
    let replan = |budget_seconds: f64| {
        let settings = ReplanSettings {
            budget_seconds,
            ..ReplanSettings::default()
        };
        let replanner = Replanner::new(&model, &path, &limits, settings).unwrap();
        let started = Instant::now();
        let plan = replanner
            .replan(ExecutedState::at_rest(0.0, 0.0), &scene, None)
            .unwrap();
        (plan, started.elapsed().as_secs_f64())
    };
    let (full, full_seconds) = replan(f64::INFINITY);
    assert_eq!(full.status, ReplanStatus::Replanned);
    assert!(full.iterations > 10, "{}", full.iterations);
    // A budget that has passed before the first iteration: the solve stops at its first
    // iteration, no further round or start is tried, and the answer is still certified (here
    // the stop at s = 0, or a clear start as it is).
    let (cut, cut_seconds) = replan(1e-6);
    assert!(
        matches!(cut.status, ReplanStatus::Replanned | ReplanStatus::Stopping),
        "{:?}",
        cut.status
    );
    assert!(cut.iterations <= 2, "{} iterations", cut.iterations);
    assert!(cut.worst_margin >= -1e-4);
    assert!(
        cut_seconds < full_seconds,
        "{cut_seconds} s with the budget, {full_seconds} s without"
    );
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

/// The true box of the stop scenario: from x = 0.05 m at 0.65 m/s, at rest at x = 0.45 m (in
/// the robot's way) for 1.5 s, then on at 0.65 m/s.
fn stopping_box() -> (Motion, Vec<(f64, Vector3<f64>)>) {
    let start = Vector3::new(0.05, 0.15, 0.3);
    let v = Vector3::new(0.65, 0.0, 0.0);
    let t_stop = 0.4 / 0.65;
    let at = start + v * t_stop;
    let t_go = t_stop + 1.5;
    let knots = vec![
        (0.0, start),
        (t_stop, at),
        (t_go, at),
        (t_go + 10.0, at + v * 10.0),
    ];
    let motion = Motion::waypoints(
        knots.iter().map(|k| k.0).collect(),
        knots.iter().map(|k| Pose::from_translation(k.1)).collect(),
    )
    .unwrap();
    (motion, knots)
}

#[test]
fn a_box_that_stops_in_the_way_makes_the_robot_brake_wait_and_resume() {
    let (model, limits, scene) = setup();
    let path = box_conveyor::path();
    let (truth, knots) = stopping_box();
    let true_scene = scene.with_obstacle_estimate(0, truth.clone(), 0.0).unwrap();
    let replanner = Replanner::new(&model, &path, &limits, ReplanSettings::default()).unwrap();
    // The prediction of each cycle: the box goes on at the speed it has now (exact
    // measurements; the estimator's noise is the example's).
    let predicted = |t: f64| {
        let segment = knots.windows(2).find(|w| t < w[1].0).unwrap();
        let v = (segment[1].1 - segment[0].1) / (segment[1].0 - segment[0].0);
        let motion = Motion::constant_velocity(truth.pose_at(t), v, Vector3::zeros())
            .unwrap()
            .shifted(-t);
        scene.with_obstacle_estimate(0, motion, 0.0).unwrap()
    };
    let cycle = 0.1;
    let mut plan = replanner
        .replan(ExecutedState::at_rest(0.0, 0.0), &predicted(0.0), None)
        .unwrap();
    let mut pieces = vec![(0.0, plan.clone())];
    let mut statuses = Vec::new();
    for c in 0..80 {
        let t_next = (c + 1) as f64 * cycle;
        let next = plan.state_at(t_next);
        if next.s >= 1.0 {
            break;
        }
        let state = ExecutedState::from(next);
        let new = replanner
            .replan(state, &predicted(t_next - cycle), Some(&plan))
            .unwrap();
        assert!(
            matches!(new.status, ReplanStatus::Replanned | ReplanStatus::Stopping),
            "at {t_next} s: {:?} {}",
            new.status,
            new.message
        );
        statuses.push((t_next, new.status.clone(), next.sdot));
        plan = new;
        pieces.push((t_next, plan.clone()));
    }
    // It reaches the end.
    let end = plan.end_time();
    assert_eq!(plan.state_at(end + 1.0).s, 1.0);
    // It braked while moving, waited at rest, and re-planned to the end afterwards.
    let first_stop = statuses
        .iter()
        .position(|(_, status, sdot)| *status == ReplanStatus::Stopping && *sdot > 0.0)
        .expect("a stop from a moving state");
    let waits = statuses[first_stop..]
        .iter()
        .filter(|(_, status, sdot)| *status == ReplanStatus::Stopping && *sdot == 0.0)
        .count();
    assert!(waits >= 3, "{statuses:?}");
    assert!(statuses[first_stop..]
        .iter()
        .any(|(_, status, _)| *status == ReplanStatus::Replanned));
    // The executed motion keeps eps from the true box at 1 kHz.
    let mut evaluator = toppath::collision::ClearanceEvaluator::new(&model, &path, &true_scene);
    for i in 0..=(end * 1000.0) as usize {
        let t = i as f64 * 1e-3;
        let k = pieces.partition_point(|(from, _)| *from <= t).max(1) - 1;
        let state = pieces[k].1.state_at(t);
        evaluator.place_at(state.s).unwrap();
        let d = evaluator.pair_distance(0, t);
        assert!(d >= box_conveyor::EPS - 1e-4, "at {t} s: {d} m");
    }
}

#[test]
fn bad_states_and_settings_name_the_field() {
    let (model, limits, scene) = setup();
    let path = box_conveyor::path();
    let replanner = Replanner::new(&model, &path, &limits, ReplanSettings::default()).unwrap();
    for (state, field) in [
        (ExecutedState::at_rest(f64::NAN, 0.0), "t"),
        (ExecutedState::at_rest(0.0, 1.0), "s"),
        (ExecutedState::at_rest(0.0, -0.1), "s"),
        (
            ExecutedState {
                t: 0.0,
                s: 0.5,
                sdot: -1.0,
            },
            "sdot",
        ),
    ] {
        let error = replanner
            .replan(state, &scene, None)
            .unwrap_err()
            .to_string();
        assert!(
            error.contains(&format!("invalid executed state {field}:")),
            "{error}"
        );
    }
    for (settings, field) in [
        (
            ReplanSettings {
                budget_seconds: 0.0,
                ..ReplanSettings::default()
            },
            "budget_seconds",
        ),
        (
            ReplanSettings {
                min_intervals: 1,
                ..ReplanSettings::default()
            },
            "min_intervals",
        ),
        (
            ReplanSettings {
                rest_horizon: f64::INFINITY,
                ..ReplanSettings::default()
            },
            "rest_horizon",
        ),
    ] {
        let error = Replanner::new(&model, &path, &limits, settings)
            .err()
            .expect("refused")
            .to_string();
        assert!(error.contains(field), "{error}");
    }
}

#[test]
fn the_previous_plans_multipliers_warm_start_the_native_solver() {
    let (model, limits, scene) = setup();
    let path = box_conveyor::path();
    let offline = offline_plan(&model, &limits, &scene);
    assert!(offline.multipliers.is_some());
    // The re-planner's default warm-starts the native solver; the cold one turns it off.
    let mut cold = ReplanSettings::default();
    match &mut cold.collision.backend {
        toppath::collision::CollisionBackend::NativeThenIpopt(native, _) => {
            assert!(native.warm_start);
            native.warm_start = false;
        }
        other => panic!("default backend {other:?}"),
    }
    let cold = Replanner::new(&model, &path, &limits, cold).unwrap();
    let warm = Replanner::new(&model, &path, &limits, ReplanSettings::default()).unwrap();
    // Early enough that the rest of the path needs a collision solve.
    let t0 = 0.1 * offline.end_time();
    let at = offline.state_at(t0);
    let state = ExecutedState::from(at);
    let (a, b) = (
        cold.replan(state, &scene, Some(&offline)).unwrap(),
        warm.replan(state, &scene, Some(&offline)).unwrap(),
    );
    assert_eq!(a.status, ReplanStatus::Replanned, "{}", a.message);
    assert_eq!(b.status, ReplanStatus::Replanned, "{}", b.message);
    assert!(a.iterations > 0 && b.iterations > 0);
    // Without the multipliers the warm-start option is a cold start, iteration for iteration.
    assert_ne!(a.iterations, b.iterations, "the multipliers were not used");
    assert!(b.multipliers.is_some());
    assert!(
        (a.end_time() - b.end_time()).abs() <= 1e-6 * a.end_time(),
        "cold {} warm {}",
        a.end_time(),
        b.end_time()
    );
}

#[test]
fn the_previous_intervals_are_kept_where_they_still_apply() {
    let (model, limits, scene) = setup();
    let path = box_conveyor::path();
    let settings = ReplanSettings {
        carry_intervals: true,
        ..ReplanSettings::default()
    };
    let replanner = Replanner::new(&model, &path, &limits, settings).unwrap();
    let first = replanner
        .replan(ExecutedState::at_rest(0.0, 0.0), &scene, None)
        .unwrap();
    assert_eq!(first.status, ReplanStatus::Replanned, "{}", first.message);
    let searched = first.intervals[0]
        .as_ref()
        .expect("the box's pair was searched");
    assert!(!searched.ranges.is_empty());
    // Early enough that the rest of the path needs a collision solve.
    let t0 = 0.1 * first.end_time();
    let state = ExecutedState::from(first.state_at(t0));
    // The same prediction: the ranges still apply and are carried as they were searched.
    let same = replanner.replan(state, &scene, Some(&first)).unwrap();
    assert_eq!(same.status, ReplanStatus::Replanned, "{}", same.message);
    assert!(same.iterations > 0, "the rest needs a collision solve");
    assert_eq!(same.intervals, first.intervals);
    assert!(same.worst_margin >= -1e-4);
    // The box 0.05 m further on (more than half the search's 0.05 m margin): searched again,
    // against the new prediction.
    let moved = scene.shifted(0.05 / box_conveyor::BOX_VELOCITY[0]);
    let again = replanner.replan(state, &moved, Some(&first)).unwrap();
    assert_eq!(again.status, ReplanStatus::Replanned, "{}", again.message);
    let record = again.intervals[0].as_ref().expect("searched again");
    assert_eq!(&record.obstacle, moved.obstacles()[0].motion());
    assert_ne!(&record.obstacle, &searched.obstacle);
    assert!(again.worst_margin >= -1e-4);
}
