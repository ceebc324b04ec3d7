//! The two-robot scenario of section V-B ([`toppath::experiments::two_robots`]): the free-space
//! motions collide, and the avoiding robot's motion from Algorithm I is certified on the fine
//! grid and no faster than its free-space one; collision intervals save iterations and lose no
//! time; swapping the priority gives the same times (the scene is symmetric).
//!
//! The reference figures (T_B = 1.3336 s, 70 against 88 iterations for priority A, 68 against 106
//! for priority B, on 2026-12-13) were measured with
//! `cargo run --release --example two_robots` and are documented in the scenario module; the
//! tests assert the properties, not the figures, except the symmetric swap.

use toppath::experiments::two_robots::{
    self, collision_settings, solve_variant, Robot, Variant, VariantOutcome,
};

fn solve(priority: Robot, use_intervals: bool) -> VariantOutcome {
    let variant = Variant {
        priority,
        use_intervals,
    };
    solve_variant(variant, &collision_settings(&variant)).expect("the scenario is well formed")
}

#[test]
fn follower_avoids_the_leader_with_intervals() {
    let outcome = solve(Robot::A, true);
    let settings = collision_settings(&outcome.variant);

    // The scene: 2 bodies of B against 2 moving bodies of A, at eps = 0.02 m.
    assert_eq!(outcome.scene.pairs().len(), 4);
    assert!(outcome
        .scene
        .pairs()
        .iter()
        .all(|p| p.eps == two_robots::EPS));

    // Both free-space motions are solved and take the same time (same joint path, same
    // dynamics: B's base is only rotated about the gravity axis).
    assert!(outcome.leader.is_certified());
    assert!(outcome.follower_free.is_certified());
    assert!(
        (outcome.leader.duration - outcome.follower_free.duration).abs()
            < 1e-6 * outcome.leader.duration
    );

    // Moving in free space, the two robots collide (negative distance: penetration).
    assert!(
        outcome.free_space_min_clearance < 0.0,
        "free-space clearance {} m",
        outcome.free_space_min_clearance
    );

    // B's motion avoiding A is certified: every pair keeps eps - 1e-4 m on the 1 kHz grid ...
    let sol = &outcome.solution;
    assert!(sol.is_certified(), "{:?}: {}", sol.status, sol.message);
    assert!(
        sol.min_clearance() >= two_robots::EPS - 1e-4,
        "clearance {} m",
        sol.min_clearance()
    );
    // ... measured independently here too (the scene's own fine-grid curves).
    let path = two_robots::path(Robot::B);
    let curves = two_robots::clearance_curves(
        &outcome.follower_model,
        &path,
        &outcome.scene,
        &sol.timing,
        &settings.free_space.check,
    )
    .unwrap();
    let min = curves
        .iter()
        .flat_map(|c| c.distances.iter().copied())
        .fold(f64::INFINITY, f64::min);
    assert!(
        min >= two_robots::EPS - 1e-4,
        "recomputed clearance {min} m"
    );

    // Avoiding costs time: B is no faster than alone, and A (the leader) is unaffected.
    assert!(sol.duration >= outcome.follower_free.duration);
    assert_eq!(outcome.duration_of(Robot::A), outcome.leader.duration);
    assert_eq!(outcome.duration_of(Robot::B), sol.duration);
}

#[test]
fn intervals_need_fewer_iterations_and_lose_no_time() {
    let with = solve(Robot::A, true);
    let without = solve(Robot::A, false);
    for o in [&with, &without] {
        assert!(
            o.solution.is_certified(),
            "intervals {}: {:?}: {}",
            o.variant.use_intervals,
            o.solution.status,
            o.solution.message
        );
        assert!(o.solution.min_clearance() >= two_robots::EPS - 1e-4);
    }
    assert!(
        with.solution.iterations < without.solution.iterations,
        "{} iterations with intervals, {} without",
        with.solution.iterations,
        without.solution.iterations
    );
    let (t_with, t_without) = (with.solution.duration, without.solution.duration);
    assert!(
        t_with <= t_without * (1.0 + 1e-6),
        "T_B {t_with} s with intervals, {t_without} s without"
    );
}

#[test]
fn swapped_priority_gives_the_same_times() {
    // A avoids B: by the symmetry of the scene, A's time equals B's time when A leads.
    let b_leads = solve(Robot::B, true);
    assert!(
        b_leads.solution.is_certified(),
        "{:?}: {}",
        b_leads.solution.status,
        b_leads.solution.message
    );
    assert!(b_leads.solution.min_clearance() >= two_robots::EPS - 1e-4);
    assert!(b_leads.free_space_min_clearance < 0.0);
    let a_leads = solve(Robot::A, true);
    assert!(a_leads.solution.is_certified());
    let (ta, tb) = (b_leads.duration_of(Robot::A), a_leads.duration_of(Robot::B));
    assert!((ta - tb).abs() <= 1e-6 * tb, "T_A {ta} s, T_B {tb} s");
    assert_eq!(b_leads.duration_of(Robot::B), b_leads.leader.duration);
}

#[test]
fn leader_obstacles_hold_the_final_pose() {
    // A's bodies sampled along its free-space motion stay where A stopped after T_A.
    let model = two_robots::robot(Robot::A).unwrap();
    let path = two_robots::path(Robot::A);
    let free = toppath::topp::solve_free_space(
        &model,
        &path,
        &two_robots::limits(&model),
        &toppath::topp::FreeSpaceSettings::with_intervals(two_robots::INTERVALS),
    )
    .unwrap();
    let obstacles =
        two_robots::leader_obstacles(Robot::A, &model, &path, &free.timing, 1000.0).unwrap();
    assert_eq!(obstacles.len(), 2);
    let bodies = two_robots::bodies(Robot::A, &model).unwrap();
    let mut data = toppath::algorithm::RobotData::new(&model);
    let q_end = nalgebra::DVector::from_row_slice(&two_robots::Q_END);
    for (obstacle, body) in obstacles.iter().zip(&bodies) {
        let expected = body.pose(&model, &mut data, q_end.as_slice()).unwrap();
        for t in [free.duration, free.duration + 0.5, 10.0] {
            let pose = obstacle.pose_at(t);
            assert!((pose.translation - expected.translation).norm() < 1e-9);
            assert!((pose.rotation - expected.rotation).norm() < 1e-9);
        }
    }
}

#[test]
fn robot_b_faces_robot_a() {
    // The bases are 1.2 m apart and B is rotated by pi: the same configuration puts B's end
    // effector at the mirror image of A's through the vertical axis at x = 0.6.
    let a = two_robots::robot(Robot::A).unwrap();
    let b = two_robots::robot(Robot::B).unwrap();
    let frame = a.frame_id("panda_link7").unwrap();
    let mut da = toppath::algorithm::RobotData::new(&a);
    let mut db = toppath::algorithm::RobotData::new(&b);
    for q in [two_robots::Q_START, two_robots::Q_END] {
        let pa = toppath::algorithm::frame_pose(&a, &mut da, &q, frame)
            .unwrap()
            .translation;
        let pb = toppath::algorithm::frame_pose(&b, &mut db, &q, frame)
            .unwrap()
            .translation;
        assert!((pa.x + pb.x - 1.2).abs() < 1e-12);
        assert!((pa.y + pb.y).abs() < 1e-12);
        assert!((pa.z - pb.z).abs() < 1e-12);
    }
}
