//! Obstacles at rest are decided before any NLP: their distance to a robot body depends on the
//! path position only, so no timing changes it. Clear by `ε − tolerance` everywhere: no
//! constraint, no collision solve when nothing else moves, and the free-space motion is
//! certified; closer somewhere: `CannotBeAvoided` naming the pair, `s`, the distance and `ε`.
//! Likewise a moving obstacle that the free-space motion keeps clear of (with `γ_E = 0`, when
//! that motion is optimal for (13) too) costs no collision solve.
//! Before this was so, a post 6 cm from the path cost a collision solve, and one whose closest
//! approach lay inside the tolerance band (`ε − 0.07 mm`) made the node constraints infeasible
//! (Ipopt: "infeasible problem", `SolverFailed`).

use nalgebra::Vector3;
use toppath::algorithm::RobotData;
use toppath::collision::{
    solve_collision, CollisionScene, CollisionSettings, CollisionSolution, CollisionStatus,
};
use toppath::experiments::box_conveyor;
use toppath::geometry::{distance, ConvexPolyhedron, Motion, Obstacle};
use toppath::path::{GeometricPath, PathPoint};
use toppath::robot::RobotModel;
use toppath::spatial::Pose;
use toppath::topp::{solve_free_space, FreeSpaceBackend, FreeSpaceSettings};

/// A cube of half-size 5 cm above the box's start, which the tube passes on its way.
const POST_CENTRE: [f64; 3] = [0.2, 0.15, 0.55];

fn post(motion: Motion) -> Obstacle {
    Obstacle::new(
        "post",
        vec![ConvexPolyhedron::cuboid(Vector3::repeat(0.05)).unwrap()],
        motion,
    )
    .unwrap()
}

fn at_rest() -> Motion {
    Motion::Static(Pose::from_translation(Vector3::from(POST_CENTRE)))
}

/// The smallest distance between the tube and the post over the path, on 20 000 points in
/// `s` (an independent dense scan, 20x finer than the solver's).
fn closest_approach(model: &RobotModel) -> f64 {
    let body = box_conveyor::end_effector(model).unwrap();
    let obstacle = post(at_rest());
    let path = box_conveyor::path();
    let mut data = RobotData::new(model);
    let mut point = PathPoint::zeros(model.dof());
    let pose = obstacle.motion().pose_at(0.0);
    (0..=20_000)
        .map(|k| {
            path.evaluate_into(k as f64 / 20_000.0, &mut point).unwrap();
            let body_pose = body.pose(model, &mut data, point.q.as_slice()).unwrap();
            distance(&body.parts()[0], &body_pose, &obstacle.parts()[0], &pose).distance
        })
        .fold(f64::INFINITY, f64::min)
}

fn solve(model: &RobotModel, obstacles: Vec<Obstacle>, eps: f64) -> CollisionSolution {
    solve_with(model, obstacles, eps, &CollisionSettings::default())
}

fn solve_with(
    model: &RobotModel,
    obstacles: Vec<Obstacle>,
    eps: f64,
    settings: &CollisionSettings,
) -> CollisionSolution {
    let scene = CollisionScene::all_pairs(
        vec![box_conveyor::end_effector(model).unwrap()],
        obstacles,
        eps,
    )
    .unwrap();
    solve_collision(
        model,
        &box_conveyor::path(),
        &box_conveyor::limits(model),
        &scene,
        settings,
    )
    .unwrap()
}

fn free_space_duration(model: &RobotModel) -> f64 {
    solve_free_space(
        model,
        &box_conveyor::path(),
        &box_conveyor::limits(model),
        &FreeSpaceSettings::with_intervals(box_conveyor::INTERVALS)
            .with_backend(FreeSpaceBackend::Reachability),
    )
    .unwrap()
    .duration
}

#[test]
fn a_post_far_from_the_path_costs_no_collision_solve() {
    let model = box_conveyor::robot().unwrap();
    let d = closest_approach(&model);
    assert!((0.07..0.5).contains(&d), "closest approach {d} m");
    // eps 6 cm below the closest approach.
    let solution = solve(&model, vec![post(at_rest())], d - 0.06);
    assert_eq!(
        solution.status,
        CollisionStatus::Certified,
        "{}",
        solution.message
    );
    assert_eq!(solution.iterations, 0);
    assert!(solution.rounds.is_empty());
    assert!((solution.duration - free_space_duration(&model)).abs() < 1e-12);
    assert!(solution.intervals[0].at_rest);
    assert!(solution.intervals[0].ranges.is_empty());
    // The certification on the time grid sees the same closest approach.
    assert!(
        (solution.min_clearance() - d).abs() < 1e-3,
        "{}",
        solution.min_clearance()
    );
}

#[test]
fn a_post_inside_the_tolerance_band_is_certified_without_constraints() {
    let model = box_conveyor::robot().unwrap();
    let d = closest_approach(&model);
    let eps = d + 0.7e-4; // the closest approach is eps − 0.07 mm; the tolerance is 0.1 mm
    for motion in [
        at_rest(),
        // A waypoint motion that never moves is at rest too.
        Motion::waypoints(
            vec![0.0, 0.5, 3.0],
            vec![Pose::from_translation(Vector3::from(POST_CENTRE)); 3],
        )
        .unwrap(),
        Motion::constant_velocity(
            Pose::from_translation(Vector3::from(POST_CENTRE)),
            Vector3::zeros(),
            Vector3::zeros(),
        )
        .unwrap(),
    ] {
        let solution = solve(&model, vec![post(motion.clone())], eps);
        assert_eq!(
            solution.status,
            CollisionStatus::Certified,
            "{motion:?}: {}",
            solution.message
        );
        assert_eq!(solution.iterations, 0);
        assert!(solution.min_clearance() >= eps - 1e-4);
    }
}

#[test]
fn a_post_closer_than_the_band_cannot_be_avoided_and_says_where() {
    let model = box_conveyor::robot().unwrap();
    let d = closest_approach(&model);
    let eps = d + 2e-4;
    let solution = solve(&model, vec![post(at_rest())], eps);
    assert_eq!(solution.status, CollisionStatus::CannotBeAvoided);
    assert_eq!(solution.iterations, 0);
    let m = &solution.message;
    assert!(m.contains("end-effector tube[0] – post[0]"), "{m}");
    assert!(m.contains("at rest") && m.contains("s = 0."), "{m}");
    assert!(m.contains(&format!("{d:.5} m")), "{m}");
    assert!(m.contains(&format!("eps = {eps} m")), "{m}");
}

#[test]
fn only_the_moving_obstacle_enters_the_nlp() {
    let model = box_conveyor::robot().unwrap();
    let d = closest_approach(&model);
    let eps = d + 0.7e-4;
    // The conveyor box alone, and with the post in the tolerance band: the same solve.
    let alone = solve(&model, vec![box_conveyor::conveyor_box().unwrap()], eps);
    let both = solve(
        &model,
        vec![box_conveyor::conveyor_box().unwrap(), post(at_rest())],
        eps,
    );
    assert_eq!(
        alone.status,
        CollisionStatus::Certified,
        "{}",
        alone.message
    );
    assert_eq!(both.status, CollisionStatus::Certified, "{}", both.message);
    assert_eq!(both.iterations, alone.iterations);
    assert_eq!(both.duration.to_bits(), alone.duration.to_bits());
    assert_eq!(both.rounds.len(), alone.rounds.len());
    for (a, b) in alone.rounds.iter().zip(&both.rounds) {
        assert_eq!(a.active_constraints, b.active_constraints);
    }
    assert!(!both.intervals[0].at_rest && both.intervals[1].at_rest);
    // Both pairs are certified on the fine time grid: the post's clearance is reported too.
    assert_eq!(both.clearances.len(), 2);
    assert!(both.clearances[1].min_distance >= eps - 1e-4);
    assert!(both.clearances[0].min_distance >= eps - 1e-4);
}

#[test]
fn a_moving_obstacle_that_stays_away_costs_no_collision_solve() {
    // The conveyor box 1.5 m further along y: the free-space motion keeps every clearance, and
    // with γ_E = 0 it is optimal for (13) too.
    let model = box_conveyor::robot().unwrap();
    let far_box = Obstacle::new(
        "far box",
        vec![ConvexPolyhedron::cuboid(Vector3::repeat(box_conveyor::BOX_HALF_SIZE)).unwrap()],
        Motion::constant_velocity(
            Pose::from_translation(Vector3::new(0.2, 1.65, 0.3)),
            Vector3::from(box_conveyor::BOX_VELOCITY),
            Vector3::zeros(),
        )
        .unwrap(),
    )
    .unwrap();
    let solution = solve(&model, vec![far_box.clone()], box_conveyor::EPS);
    assert_eq!(
        solution.status,
        CollisionStatus::Certified,
        "{}",
        solution.message
    );
    assert_eq!(solution.iterations, 0);
    assert!(!solution.intervals[0].at_rest);
    assert!((solution.duration - free_space_duration(&model)).abs() < 1e-12);
    assert!(solution.min_clearance() > 1.0);
    // With an energy term the free-space motion is not optimal: the collision solve runs.
    let with_energy = solve_with(
        &model,
        vec![far_box],
        box_conveyor::EPS,
        &CollisionSettings {
            gamma_e: 1e-4,
            ..CollisionSettings::default()
        },
    );
    assert!(with_energy.iterations > 0);
    assert!(with_energy.is_certified(), "{}", with_energy.message);
}
