//! Collision avoidance on the box_conveyor scenario (../shared/scenarios/box_conveyor.md):
//! Algorithm I certifies every Table I case, the certificate is re-checked here independently
//! (GJK distances at 4 kHz in time, between nodes included), and an obstacle that sits on the
//! path gives a clear "cannot be avoided" status.

use std::sync::OnceLock;

use nalgebra::Vector3;
use toppath::collision::{
    solve_collision, CollisionScene, CollisionSettings, CollisionSolution, CollisionStatus,
};
use toppath::experiments::box_conveyor;
use toppath::geometry::{distance, ConvexPolyhedron, Motion, Obstacle};
use toppath::path::{GeometricPath, PathPoint};
use toppath::robot::RobotModel;
use toppath::spatial::Pose;
use toppath::topp::{solve_free_space, FreeSpaceSettings, Timing};

fn model() -> &'static RobotModel {
    static MODEL: OnceLock<RobotModel> = OnceLock::new();
    MODEL.get_or_init(|| box_conveyor::robot().expect("the project's Panda loads"))
}

fn settings(gamma_t: f64, gamma_e: f64) -> CollisionSettings {
    CollisionSettings {
        gamma_t,
        gamma_e,
        ..CollisionSettings::default()
    }
}

fn solve(scene: &CollisionScene, settings: &CollisionSettings) -> CollisionSolution {
    let model = model();
    solve_collision(
        model,
        &box_conveyor::path(),
        &box_conveyor::limits(model),
        scene,
        settings,
    )
    .expect("the collision problem is well posed")
}

/// The Table I cases, solved once for all tests.
fn table() -> &'static Vec<((f64, f64), CollisionSolution)> {
    static TABLE: OnceLock<Vec<((f64, f64), CollisionSolution)>> = OnceLock::new();
    TABLE.get_or_init(|| {
        let scene = box_conveyor::scene(model()).unwrap();
        [
            (1.0, 0.0),
            (0.0, 0.0),
            (0.0, 1e-6),
            (0.0, 1e-5),
            (0.0, 1e-4),
        ]
        .into_iter()
        .map(|(gt, ge)| ((gt, ge), solve(&scene, &settings(gt, ge))))
        .collect()
    })
}

/// The smallest tube–box distance (m) along `timing`, computed here from the path, forward
/// kinematics and the box's motion formula (not the library's scan), every 0.25 ms.
fn independent_min_clearance(timing: &Timing) -> (f64, f64) {
    let model = model();
    let path = box_conveyor::path();
    let scene = box_conveyor::scene(model).unwrap();
    let tube = &scene.bodies()[0].parts()[0];
    let cube = ConvexPolyhedron::cuboid(Vector3::repeat(box_conveyor::BOX_HALF_SIZE)).unwrap();
    let mut data = toppath::algorithm::RobotData::new(model);
    let mut point = PathPoint::zeros(model.dof());
    let frame = model.frame_id("panda_link7").unwrap();
    let mut worst = (f64::INFINITY, 0.0);
    let steps = (timing.duration() / 2.5e-4).ceil() as usize;
    for j in 0..=steps {
        let t = timing.duration() * j as f64 / steps as f64;
        let state = timing.state_at(t);
        path.evaluate_into(state.s, &mut point).unwrap();
        let tube_pose =
            toppath::algorithm::frame_pose(model, &mut data, point.q.as_slice(), frame).unwrap();
        let centre =
            Vector3::from(box_conveyor::BOX_START) + Vector3::from(box_conveyor::BOX_VELOCITY) * t;
        let d = distance(tube, &tube_pose, &cube, &Pose::from_translation(centre)).distance;
        if d < worst.0 {
            worst = (d, t);
        }
    }
    worst
}

#[test]
fn free_space_motion_drives_the_tube_through_the_box() {
    let model = model();
    let free = solve_free_space(
        model,
        &box_conveyor::path(),
        &box_conveyor::limits(model),
        &FreeSpaceSettings::with_intervals(box_conveyor::INTERVALS),
    )
    .unwrap();
    let (d, t) = independent_min_clearance(&free.timing);
    assert!(
        d < -0.02,
        "the free-space motion should collide; min distance {d} m at t = {t} s"
    );
    assert!(
        (0.45..0.75).contains(&t),
        "collision expected around t = 0.52..0.67 s, found t = {t}"
    );
}

#[test]
fn every_table_i_case_is_certified_and_the_clearance_holds_between_nodes() {
    let eps = box_conveyor::EPS;
    for ((gt, ge), sol) in table() {
        assert_eq!(
            sol.status,
            CollisionStatus::Certified,
            "gamma_t = {gt}, gamma_E = {ge}: {}",
            sol.message
        );
        assert!(sol.rounds.iter().all(|r| r.status.is_success()));
        // The library's own certificate ...
        assert!(
            sol.min_clearance() >= eps - 1e-4,
            "{gt}/{ge}: {}",
            sol.min_clearance()
        );
        // ... and an independent re-check at 4 kHz.
        let (d, t) = independent_min_clearance(&sol.timing);
        assert!(
            d >= eps - 1e-4,
            "gamma_t = {gt}, gamma_E = {ge}: distance {d} m at t = {t} s is below eps - 1e-4"
        );
        assert!(sol.check.holds(1e-4), "limits: {:?}", sol.check);
        assert!(sol.duration > sol.free_space_duration);
    }
}

#[test]
fn energy_falls_as_its_weight_rises_while_time_grows_by_less_than_one_percent() {
    let rows = table();
    let t_ref = rows[1].1.duration;
    // Rows 1..4: gamma_t = 0 and gamma_E = 0, 1e-6, 1e-5, 1e-4.
    for pair in rows[1..].windows(2) {
        let (a, b) = (&pair[0].1, &pair[1].1);
        assert!(
            b.energy <= a.energy * (1.0 + 1e-9),
            "E rose from {} (gamma_E = {}) to {} (gamma_E = {})",
            a.energy,
            pair[0].0 .1,
            b.energy,
            pair[1].0 .1
        );
    }
    assert!(
        rows[4].1.energy < rows[1].1.energy * 0.99,
        "energy regularisation saves energy"
    );
    for ((_, ge), sol) in &rows[1..] {
        assert!(
            sol.duration <= t_ref * 1.01,
            "gamma_E = {ge}: T = {} vs {t_ref}",
            sol.duration
        );
    }
    // Cumulative-time regularisation gives the same motion time with more energy (bang-bang).
    let (first, second) = (&rows[0].1, &rows[1].1);
    assert!((first.duration - second.duration).abs() < 1e-4 * second.duration);
    assert!(first.energy > second.energy);
}

#[test]
fn all_nodes_variant_is_certified_with_the_same_time() {
    let scene = box_conveyor::scene(model()).unwrap();
    let with_intervals = &table()[1].1;
    let all_nodes = solve(
        &scene,
        &CollisionSettings {
            use_intervals: false,
            ..settings(0.0, 0.0)
        },
    );
    assert_eq!(
        all_nodes.status,
        CollisionStatus::Certified,
        "{}",
        all_nodes.message
    );
    assert!(
        (all_nodes.duration - with_intervals.duration).abs() < 1e-4 * with_intervals.duration,
        "all nodes T = {}, intervals T = {}",
        all_nodes.duration,
        with_intervals.duration
    );
}

#[test]
fn an_obstacle_sitting_on_the_path_cannot_be_avoided() {
    let model = model();
    let path = box_conveyor::path();
    // A static box around the end effector's position halfway along the path.
    let mut data = toppath::algorithm::RobotData::new(model);
    let mut point = PathPoint::zeros(model.dof());
    path.evaluate_into(0.5, &mut point).unwrap();
    let frame = model.frame_id("panda_link7").unwrap();
    let ee = toppath::algorithm::frame_pose(model, &mut data, point.q.as_slice(), frame).unwrap();
    let block = Obstacle::new(
        "block",
        vec![ConvexPolyhedron::cuboid(Vector3::repeat(0.05)).unwrap()],
        Motion::Static(Pose::from_translation(ee.translation)),
    )
    .unwrap();
    let scene = CollisionScene::all_pairs(
        vec![box_conveyor::end_effector(model).unwrap()],
        vec![block],
        0.01,
    )
    .unwrap();
    let sol = solve(&scene, &settings(0.0, 0.0));
    assert_eq!(sol.status, CollisionStatus::CannotBeAvoided);
    assert!(!sol.is_certified());
    assert!(
        sol.message.contains("cannot be avoided") && sol.message.contains("block"),
        "message should name the pair: {}",
        sol.message
    );
}

#[test]
fn invalid_settings_are_rejected_with_the_field_named() {
    let scene = box_conveyor::scene(model()).unwrap();
    let model = model();
    let bad = CollisionSettings {
        gamma_e: -1.0,
        ..CollisionSettings::default()
    };
    let err = solve_collision(
        model,
        &box_conveyor::path(),
        &box_conveyor::limits(model),
        &scene,
        &bad,
    )
    .unwrap_err();
    assert!(err.to_string().contains("gamma_e"), "{err}");
    // A scene is built validated: a negative eps never reaches a solve.
    let mut pairs = scene.pairs().to_vec();
    pairs[0].eps = -0.01;
    let err = CollisionScene::new(scene.bodies().to_vec(), scene.obstacles().to_vec(), pairs)
        .unwrap_err();
    assert!(err.to_string().contains("scene.pairs[0].eps"), "{err}");
}

#[test]
fn cold_starts_converge_and_a_local_infeasibility_certifies_nothing() {
    use toppath::collision::{CollisionBackend, CollisionStart};
    let scene = box_conveyor::scene(model()).unwrap();
    let reference = &table()[1].1;
    // sdot = 0.45 /s (T = 2.2 s) keeps the tube clear of the box: same optimum.
    let clear = solve(
        &scene,
        &CollisionSettings {
            start: CollisionStart::ConstantSpeed(0.45),
            ..settings(0.0, 0.0)
        },
    );
    assert_eq!(
        clear.status,
        CollisionStatus::Certified,
        "{}",
        clear.message
    );
    assert!((clear.duration - reference.duration).abs() < 1e-4 * reference.duration);
    // The paper's b = 0.78 (sdot = 0.883 /s) drives the tube through the box. From there the
    // third round's problem is ended locally infeasible by both methods (the native one, since
    // it has Ipopt's watchdog procedure, fails its restoration phase and its Ipopt fallback
    // reports the infeasibility; before, its iterations happened on a motion that keeps clear
    // after 638 of them, T = 1.6656 s): nothing is certified, and the message says that the
    // infeasibility proves nothing about the obstacle.
    let from_colliding = CollisionSettings {
        start: CollisionStart::ConstantSpeed(0.78f64.sqrt()),
        ..settings(0.0, 0.0)
    };
    let native = solve(&scene, &from_colliding);
    if native.status == CollisionStatus::Certified {
        // (a path that ends on a clear motion is certified by the fine-grid re-check like any
        // answer: never shorter than the optimum from the clear start)
        assert!(native.duration > reference.duration, "{}", native.duration);
        assert!(native.worst_margin() >= -1e-4, "{}", native.worst_margin());
    } else {
        assert_eq!(native.status, CollisionStatus::NotCertified);
        assert!(
            native
                .message
                .contains("which does not prove that no motion exists"),
            "{}",
            native.message
        );
    }
    // Ipopt ends in a local infeasibility, which proves nothing about the obstacle: not
    // certified, saying so.
    let colliding = solve(
        &scene,
        &CollisionSettings {
            backend: CollisionBackend::ipopt(),
            ..from_colliding
        },
    );
    assert_eq!(colliding.status, CollisionStatus::NotCertified);
    assert!(
        colliding
            .message
            .contains("no certified motion found from the starts tried")
            && colliding.message.contains("Ipopt ended with Infeasible"),
        "{}",
        colliding.message
    );
}

/// The same problem solved again, after other solves in the same process, gives the same
/// motion to the last bit and the same iterations: the collision solve's Ipopt/MUMPS settings
/// are deterministic (MUMPS's SCOTCH ordering was not: its threads made `T` and the iteration
/// counts depend on the run and on the solves before, see `IpoptOptions::with_nested_dissection`).
#[test]
fn repeated_collision_solves_are_bit_identical() {
    let scene = box_conveyor::scene(model()).unwrap();
    let first = solve(&scene, &settings(0.0, 0.0));
    // Other work in between (the Table I cases, possibly from other tests in this process).
    let _ = table();
    let again = solve(&scene, &settings(0.0, 0.0));
    assert_eq!(first.duration.to_bits(), again.duration.to_bits());
    assert_eq!(first.energy.to_bits(), again.energy.to_bits());
    assert_eq!(first.iterations, again.iterations);
    assert_eq!(first.timing.b, again.timing.b);
    assert_eq!(
        first.min_clearance().to_bits(),
        again.min_clearance().to_bits()
    );
}

/// Algorithm I's first steps through the public functions the solve and `toppath check` share:
/// the collision-free start keeps every pair clear on the fine grid and is within 5 % of the
/// smallest clear uniform slowdown (5 % faster collides); the interval search constrains the
/// tube–box pair where the box crosses the path (s in [0.4, 0.9] on the coarse grid of 10) and
/// is what the collision solve reports it used.
#[test]
fn the_start_and_the_intervals_are_the_solves() {
    use toppath::collision::{collision_free_start, collision_ranges, scan_clearance};
    use toppath::topp::{check_times, solve_free_space, CheckSettings, FreeSpaceBackend, Grid};

    let model = model();
    let path = box_conveyor::path();
    let limits = box_conveyor::limits(model);
    let scene = box_conveyor::scene(model).unwrap();
    // The solve's free-space step: the native solver by default.
    let free = solve_free_space(
        model,
        &path,
        &limits,
        &FreeSpaceSettings::with_intervals(50).with_backend(FreeSpaceBackend::Reachability),
    )
    .unwrap()
    .timing;
    let check = CheckSettings::default();
    let (start, factor) = collision_free_start(model, &path, &scene, &free, &check)
        .unwrap()
        .expect("a slower timing lets the box pass");
    assert!(factor > 1.0, "the free-space timing collides");
    assert!((start.duration() / free.duration() - factor).abs() < 1e-9);
    let worst = |timing: &Timing| {
        scan_clearance(model, &path, timing, &scene, &check_times(timing, &check))
            .unwrap()
            .worst_margin()
    };
    assert!(worst(&start) >= 0.0);
    let grid = Grid::from_nodes(free.s.clone()).unwrap();
    let faster_factor = factor / 1.05;
    let faster_b: Vec<f64> = free.b.iter().map(|b| b / faster_factor.powi(2)).collect();
    assert!(worst(&Timing::new(&grid, &faster_b).unwrap()) < 0.0);

    let settings = CollisionSettings::default();
    let ranges = collision_ranges(model, &path, &scene, &settings, &free, &start).unwrap();
    assert_eq!(ranges.len(), 1);
    assert_eq!(ranges[0].ranges, vec![(0.4, 0.9)]);
    assert!(
        ranges[0].min_distance < 0.0,
        "the box crosses the free-space motion"
    );
    let solved = solve(&scene, &settings);
    assert_eq!(solved.intervals, ranges);
    assert!((solved.start_slowdown - factor).abs() < 1e-9);
}
