//! The native interior-point solver (src/solvers/interior_point/) on the NLP test problems,
//! against their literature optima and Ipopt's solutions.

use toppath::nlp::test_problems::{pendulum_swing_up, small_set};
use toppath::nlp::{NlpSolver, SolveStatus};
use toppath::solvers::interior_point::{InteriorPointOptions, InteriorPointSolver};
use toppath::solvers::ipopt::{IpoptOptions, IpoptSolver};

#[test]
fn native_reaches_ipopts_optima_on_the_test_problems() {
    let native = InteriorPointSolver::new(InteriorPointOptions::default()).unwrap();
    let ipopt = IpoptSolver::new(IpoptOptions::default()).unwrap();
    for (name, nlp, optimum) in small_set() {
        let ours = native.solve(&nlp).unwrap();
        let reference = ipopt.solve(&nlp).unwrap();
        println!(
            "{name}: native {:?} ({}) {} it f = {:.12e}; Ipopt {} it f = {:.12e}",
            ours.status,
            ours.backend_status.name,
            ours.iterations,
            ours.objective,
            reference.iterations,
            reference.objective
        );
        assert_eq!(ours.status, SolveStatus::Optimal, "{name}");
        let scale = reference.objective.abs().max(1.0);
        assert!(
            (ours.objective - reference.objective).abs() <= 1e-6 * scale,
            "{name}: {} against Ipopt's {}",
            ours.objective,
            reference.objective
        );
        if let Some(f) = optimum {
            assert!(
                (ours.objective - f).abs() <= 1e-6 * f.abs().max(1.0),
                "{name}"
            );
        }
    }
}

#[test]
fn native_solves_in_two_threads_agree_with_the_serial_one() {
    // Pure Rust, no global lock: the same problem solved in two threads at once gives the
    // serial result bit for bit.
    let serial = InteriorPointSolver::new(InteriorPointOptions::default())
        .unwrap()
        .solve(&pendulum_swing_up(30))
        .unwrap();
    let handles: Vec<_> = (0..2)
        .map(|_| {
            std::thread::spawn(|| {
                InteriorPointSolver::new(InteriorPointOptions::default())
                    .unwrap()
                    .solve(&pendulum_swing_up(30))
                    .unwrap()
            })
        })
        .collect();
    for h in handles {
        let threaded = h.join().unwrap();
        assert_eq!(threaded.x, serial.x);
        assert_eq!(threaded.iterations, serial.iterations);
    }
}

#[test]
fn invalid_options_are_refused_by_name() {
    for (options, name) in [
        (
            InteriorPointOptions {
                tolerance: 0.0,
                ..Default::default()
            },
            "tolerance",
        ),
        (
            InteriorPointOptions {
                max_iterations: 0,
                ..Default::default()
            },
            "max_iterations",
        ),
        (
            InteriorPointOptions {
                mu_min: 1.0,
                ..Default::default()
            },
            "mu_min",
        ),
        (
            InteriorPointOptions {
                bound_push: 0.7,
                ..Default::default()
            },
            "bound_push",
        ),
    ] {
        let e = InteriorPointSolver::new(options).unwrap_err();
        assert!(e.to_string().contains(name), "{e}");
    }
}

mod collision {
    use toppath::collision::{solve_collision, CollisionBackend, CollisionSettings};
    use toppath::experiments::{box_conveyor, two_robots};
    use toppath::solvers::interior_point::InteriorPointOptions;

    fn same_motion(
        case: &str,
        ipopt: &toppath::collision::CollisionSolution,
        native: &toppath::collision::CollisionSolution,
    ) {
        assert!(ipopt.is_certified(), "{case}: Ipopt certified");
        assert!(
            native.is_certified(),
            "{case}: native certified ({:?})",
            native.status
        );
        assert!(
            (native.duration - ipopt.duration).abs() <= 1e-6 * ipopt.duration,
            "{case}: T {} against Ipopt's {}",
            native.duration,
            ipopt.duration
        );
    }

    /// two_robots with priority A (B avoids A, intervals) solved by `backend`.
    fn two_robots_b(backend: CollisionBackend) -> toppath::collision::CollisionSolution {
        let variant = two_robots::Variant {
            priority: two_robots::Robot::A,
            use_intervals: true,
        };
        let settings = CollisionSettings {
            backend,
            ..two_robots::collision_settings(&variant)
        };
        two_robots::solve_variant(variant, &settings)
            .unwrap()
            .solution
    }

    #[test]
    fn box_conveyor_row_1_is_certified_with_ipopts_t() {
        let model = box_conveyor::robot().unwrap();
        let path = box_conveyor::path();
        let limits = box_conveyor::limits(&model);
        let scene = box_conveyor::scene(&model).unwrap();
        let run = |backend| {
            let settings = CollisionSettings {
                gamma_t: 1.0,
                backend,
                ..CollisionSettings::default()
            };
            solve_collision(&model, &path, &limits, &scene, &settings).unwrap()
        };
        same_motion(
            "box_conveyor",
            &run(CollisionBackend::ipopt()),
            &run(CollisionBackend::native()),
        );
    }

    #[test]
    fn with_the_ipopt_fallback_a_native_solve_that_stops_short_is_redone_by_ipopt() {
        // Ten native iterations end the longer rounds at the iteration limit: Ipopt solves
        // them again from the same start, and the motion is Ipopt's.
        let ipopt = two_robots_b(CollisionBackend::ipopt());
        let short = InteriorPointOptions {
            max_iterations: 10,
            ..CollisionBackend::default_native()
        };
        let both = two_robots_b(CollisionBackend::NativeThenIpopt(
            short,
            CollisionBackend::default_ipopt(),
        ));
        same_motion("two_robots B, native then Ipopt", &ipopt, &both);
        let backends: Vec<&str> = both.rounds.iter().map(|r| r.backend).collect();
        assert!(backends.contains(&"Ipopt"), "{backends:?}");
        for round in &both.rounds {
            // a native round is one the native method finished within its 10 iterations
            assert!(
                round.backend == "Ipopt" || round.iterations <= 10,
                "{backends:?}"
            );
        }
        assert!(both.is_certified());
        // and with the native defaults no round needs Ipopt (BENCHMARKS §13)
        let native_first = two_robots_b(CollisionBackend::native_then_ipopt());
        let backends: Vec<&str> = native_first.rounds.iter().map(|r| r.backend).collect();
        assert!(backends.iter().all(|b| *b == "native"), "{backends:?}");
    }

    #[test]
    fn two_robots_b_is_certified_with_ipopts_t() {
        let run = two_robots_b;
        same_motion(
            "two_robots B",
            &run(CollisionBackend::ipopt()),
            &run(CollisionBackend::native()),
        );
    }
}

#[test]
fn scenario_file_and_cli_choose_the_native_solver() {
    use std::path::Path;
    use std::process::Command;
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let file = root.join("scenarios/box_conveyor.toml");
    let text = std::fs::read_to_string(&file).unwrap();
    let solve = |extra: &str| {
        let s = toppath::scenario::Scenario::from_str(
            &format!("{text}\n[solver]\n{extra}\n"),
            &root.join("scenarios"),
            "box_conveyor.toml",
        )
        .unwrap();
        let name = s.collision_settings().backend.name();
        let result = s.solve(&mut |_| {}).unwrap();
        assert!(result.is_certified(), "{name}");
        (name, result.robots[0].duration)
    };
    let mut fallback = toppath::scenario::Scenario::from_str(
        &format!("{text}\n[solver]\nbackend = \"native_then_ipopt\"\nlinear_solver = \"mumps\"\n"),
        &root.join("scenarios"),
        "box_conveyor.toml",
    )
    .unwrap();
    let backend = &fallback.collision_settings().backend;
    assert_eq!(backend.name(), "native_then_ipopt");
    assert_eq!(
        backend.ipopt_options().unwrap().linear_solver,
        toppath::solvers::ipopt::LinearSolver::Mumps,
        "the fallback keeps the file's Ipopt options"
    );
    // and so does a switch to Ipopt alone (the CLI's --solver, the C API's toppath_set_solver)
    fallback.set_collision_backend(toppath::collision::CollisionBackend::ipopt());
    let backend = &fallback.collision_settings().backend;
    assert_eq!(backend.name(), "ipopt");
    assert_eq!(
        backend.ipopt_options().unwrap().linear_solver,
        toppath::solvers::ipopt::LinearSolver::Mumps,
        "a backend switch keeps the file's Ipopt options"
    );
    let (default, _) = solve("");
    assert_eq!(default, "native_then_ipopt", "the default backend");
    let (ipopt, t_ipopt) = solve("backend = \"ipopt\"");
    let (native, t_native) = solve("backend = \"native\"\nmax_iterations = 900");
    assert_eq!((ipopt, native), ("ipopt", "native"));
    assert!(
        (t_native - t_ipopt).abs() <= 1e-6 * t_ipopt,
        "{t_native} vs {t_ipopt}"
    );
    // the CLI's --solver overrides the file
    let out = std::env::temp_dir().join(format!("toppath-native-cli-{}", std::process::id()));
    let status = Command::new(env!("CARGO_BIN_EXE_toppath"))
        .args(["solve", "--quiet", "--solver", "native", "-o"])
        .arg(&out)
        .arg(&file)
        .status()
        .unwrap();
    assert!(status.success());
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("result.json")).unwrap()).unwrap();
    let t = json["robots"][0]["T"].as_f64().unwrap();
    assert!((t - t_ipopt).abs() <= 1e-6 * t_ipopt, "CLI native T {t}");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn the_c_api_chooses_the_native_solver() {
    use std::ffi::CString;
    use toppath::capi::*;
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let path = CString::new(root.join("scenarios/box_conveyor.toml").to_str().unwrap()).unwrap();
    unsafe {
        let mut t = [0.0; 2];
        for (k, solver) in [ToppathSolver::Ipopt, ToppathSolver::Native]
            .iter()
            .enumerate()
        {
            let mut problem = std::ptr::null_mut();
            assert_eq!(
                toppath_problem_from_file(path.as_ptr(), &mut problem),
                ToppathCode::Ok
            );
            assert_eq!(toppath_set_solver(problem, *solver as i32), ToppathCode::Ok);
            assert_eq!(toppath_solve(problem), ToppathCode::Ok);
            assert_eq!(
                toppath_robot_duration(problem, 0, &mut t[k]),
                ToppathCode::Ok
            );
            toppath_problem_destroy(problem);
        }
        assert!((t[1] - t[0]).abs() <= 1e-6 * t[0], "{t:?}");
    }
}

#[test]
fn a_warm_start_from_the_solution_converges_at_once() {
    // From its own solution (primal and multipliers), each test problem is solved again in a
    // few iterations, to the same optimum; the cold start needs more.
    use toppath::nlp::StartPoint;
    let cold = InteriorPointSolver::new(InteriorPointOptions::default()).unwrap();
    let warm = InteriorPointSolver::new(InteriorPointOptions {
        warm_start: true,
        warm_start_push: 1e-9,
        ..InteriorPointOptions::default()
    })
    .unwrap();
    for (name, nlp, _) in small_set() {
        let first = cold.solve(&nlp).unwrap();
        let start = StartPoint {
            x: Some(first.x.clone()),
            multipliers: Some(first.multipliers.clone()),
        };
        let again = warm
            .solve_monitored(&nlp, &start, &mut toppath::nlp::NoMonitor)
            .unwrap();
        println!(
            "{name}: cold {} it, warm {} it",
            first.iterations, again.iterations
        );
        assert_eq!(again.status, SolveStatus::Optimal, "{name}");
        assert!(
            (again.objective - first.objective).abs() <= 1e-7 * first.objective.abs().max(1.0),
            "{name}"
        );
        assert!(
            again.iterations <= 3.max(first.iterations / 2),
            "{name}: {} warm iterations, {} cold",
            again.iterations,
            first.iterations
        );
    }
}

/// `x² + 1 = 0` has no solution: the line search stalls, the restoration phase minimises the
/// violation to its least value (1, at `x = 0`) and the solve reports a local infeasibility,
/// never success.
#[test]
fn a_locally_infeasible_problem_ends_infeasible_through_restoration() {
    use toppath::nlp::{Block, NlpBuilder};
    use toppath::scalar::Scalar;
    /// `(x − centre)² + offset`.
    struct ShiftedSquare {
        centre: f64,
        offset: f64,
    }
    impl Block for ShiftedSquare {
        fn num_inputs(&self) -> usize {
            1
        }
        fn num_outputs(&self) -> usize {
            1
        }
        fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
            out[0] = (x[0] - self.centre) * (x[0] - self.centre) + self.offset;
        }
    }
    let (distance, square_plus_one) = (
        ShiftedSquare {
            centre: 2.0,
            offset: 0.0,
        },
        ShiftedSquare {
            centre: 0.0,
            offset: 1.0,
        },
    );
    let mut b = NlpBuilder::new();
    let x = b
        .add_variables("x", 1, f64::NEG_INFINITY, f64::INFINITY, 3.0)
        .unwrap();
    b.add_objective_block("distance", distance, &[x.at(0)])
        .unwrap();
    b.add_constraint_block(
        "square_plus_one",
        square_plus_one,
        &[x.at(0)],
        &[0.0],
        &[0.0],
    )
    .unwrap();
    let nlp = b.build().unwrap();
    let solution = InteriorPointSolver::new(InteriorPointOptions::default())
        .unwrap()
        .solve(&nlp)
        .unwrap();
    println!(
        "{:?} {} {:?}",
        solution.status, solution.backend_status.name, solution.x
    );
    assert!(
        solution.log.iter().any(|r| r.restoration),
        "{:?}",
        solution.log
    );
    assert_eq!(
        solution.status,
        SolveStatus::Infeasible,
        "{:?}",
        solution.backend_status
    );
    assert!(solution.x[0].abs() < 1e-3, "x = {:?}", solution.x);
}
