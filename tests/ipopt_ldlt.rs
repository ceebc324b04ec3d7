//! Ipopt with toppath's LDLᵀ in MA27's slot (`LinearSolver::Ldlt`) against Ipopt with MUMPS:
//! the same optima on the NLP test problems, and on Algorithm I's collision solves the same T
//! (1e-9 relative) and iterations within 10 %, both certified.

use toppath::collision::{solve_collision, CollisionSettings};
use toppath::experiments::{box_conveyor, two_robots};
use toppath::nlp::test_problems::small_set;
use toppath::nlp::{Nlp, NlpSolution, NlpSolver, SolveStatus};
use toppath::solvers::ipopt::{IpoptOptions, IpoptSolver, LinearSolver};

fn solve(nlp: &Nlp, linear_solver: LinearSolver) -> NlpSolution {
    IpoptSolver::new(IpoptOptions {
        linear_solver,
        ..IpoptOptions::default()
    })
    .unwrap()
    .solve(nlp)
    .unwrap()
}

#[test]
fn test_problems_reach_the_same_optima_as_with_mumps() {
    for (name, nlp, optimum) in small_set() {
        let mumps = solve(&nlp, LinearSolver::Mumps);
        let ldlt = solve(&nlp, LinearSolver::Ldlt);
        assert_eq!(mumps.status, SolveStatus::Optimal, "{name}: MUMPS");
        assert_eq!(ldlt.status, SolveStatus::Optimal, "{name}: LDLt");
        let scale = mumps.objective.abs().max(1.0);
        assert!(
            (ldlt.objective - mumps.objective).abs() <= 1e-7 * scale,
            "{name}: {} against MUMPS's {}",
            ldlt.objective,
            mumps.objective
        );
        if let Some(f) = optimum {
            assert!(
                (ldlt.objective - f).abs() <= 1e-6 * f.abs().max(1.0),
                "{name}"
            );
        }
        for (a, b) in ldlt.x.iter().zip(&mumps.x) {
            assert!(
                (a - b).abs() <= 1e-5 * b.abs().max(1.0),
                "{name}: x differs"
            );
        }
    }
}

fn with_solver(mut settings: CollisionSettings, solver: LinearSolver) -> CollisionSettings {
    settings
        .backend
        .ipopt_options_mut()
        .expect("Ipopt backend")
        .linear_solver = solver;
    settings
}

fn same_motion(
    case: &str,
    mumps: &toppath::collision::CollisionSolution,
    ldlt: &toppath::collision::CollisionSolution,
) {
    assert!(
        mumps.is_certified() && ldlt.is_certified(),
        "{case}: both certified"
    );
    assert!(
        (ldlt.duration - mumps.duration).abs() <= 1e-9 * mumps.duration,
        "{case}: T {} against MUMPS's {}",
        ldlt.duration,
        mumps.duration
    );
    let (a, b) = (ldlt.iterations as f64, mumps.iterations as f64);
    assert!(
        (a - b).abs() <= 0.1 * b,
        "{case}: {a} iterations against MUMPS's {b}"
    );
}

#[test]
fn box_conveyor_table_i_row_1_is_the_same_motion() {
    let model = box_conveyor::robot().unwrap();
    let path = box_conveyor::path();
    let limits = box_conveyor::limits(&model);
    let scene = box_conveyor::scene(&model).unwrap();
    let run = |solver| {
        solve_collision(
            &model,
            &path,
            &limits,
            &scene,
            &with_solver(CollisionSettings::default(), solver),
        )
        .unwrap()
    };
    same_motion(
        "box_conveyor",
        &run(LinearSolver::Mumps),
        &run(LinearSolver::Ldlt),
    );
}

#[test]
fn two_robots_b_is_the_same_motion() {
    let variant = two_robots::Variant {
        priority: two_robots::Robot::A,
        use_intervals: true,
    };
    let run = |solver| {
        let settings = with_solver(two_robots::collision_settings(&variant), solver);
        two_robots::solve_variant(variant, &settings)
            .unwrap()
            .solution
    };
    same_motion(
        "two_robots B",
        &run(LinearSolver::Mumps),
        &run(LinearSolver::Ldlt),
    );
}

#[test]
fn a_scenario_chooses_the_linear_solver() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("scenarios/box_conveyor.toml")).unwrap();
    let solve = |extra: &str| {
        let scenario = toppath::scenario::Scenario::from_str(
            &format!("{text}\n[solver]\n{extra}\n"),
            &root.join("scenarios"),
            "box_conveyor.toml",
        )
        .unwrap();
        let options = scenario
            .collision_settings()
            .backend
            .ipopt_options()
            .unwrap()
            .linear_solver;
        let result = scenario.solve(&mut |_| {}).unwrap();
        assert!(result.is_certified());
        (options, result.robots[0].duration)
    };
    let (mumps_solver, mumps) = solve("linear_solver = \"mumps\"");
    let (ldlt_solver, ldlt) = solve("");
    assert_eq!(mumps_solver, LinearSolver::Mumps);
    assert_eq!(
        ldlt_solver,
        LinearSolver::Ldlt,
        "the default of the collision solves"
    );
    assert!(
        (mumps - ldlt).abs() <= 1e-9 * mumps,
        "{mumps} against {ldlt}"
    );
    let bad = toppath::scenario::Scenario::from_str(
        &format!("{text}\n[solver]\nlinear_solver = \"ma57\"\n"),
        &root.join("scenarios"),
        "box_conveyor.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(
        bad.contains("linear_solver") && bad.contains("ldlt"),
        "{bad}"
    );
}
