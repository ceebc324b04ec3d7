//! The collision solvers side by side in one run: Ipopt with MUMPS (Debian's libipopt), Ipopt
//! with toppath's sparse LDLᵀ registered as its MA27 (`LinearSolver::Ldlt`), and toppath's
//! native interior-point method (`CollisionBackend::Native`, the same LDLᵀ), alone and with
//! Ipopt as its fallback (`CollisionBackend::NativeThenIpopt`), on Algorithm I's
//! collision solves of box_conveyor (Table I rows 1, 2 and 5) and two_robots B (priority A,
//! intervals). Per case and linear solver: rounds, Ipopt iterations, the collision NLP time, its
//! time per iteration split into the Newton systems' factorisations and solves (measured for
//! toppath's LDLᵀ; inside "rest" for MUMPS), our callbacks and the rest of Ipopt, the whole
//! certified pipeline (the wall time of the `solve_collision` call: the problem's preparation,
//! free space, start, intervals, rounds and certification, and the call's own teardown), T and
//! whether it is certified. Medians over the repeats. two_robots B is the follower's
//! `solve_collision` on the scene of the leader's motion (the leader solved once before).
//!
//! With `--scaling`, then box_conveyor row 1 at N = 50, 100, 200, 500 and 1000 (one run each);
//! with `--large`, at N = 5000 with the default backend (native, then Ipopt; about 90 s) and
//! Ipopt, whose work estimate refuses it (printed).
//! With `--threads`, then two native solves of box_conveyor row 1 one after the other and in two
//! threads at once (the native solver takes no global lock; Ipopt's solves are serialised).
//!
//! `cargo run --release --example bench_kkt [-- --repeats R] [--scaling] [--large] [--threads]`

use std::process::ExitCode;

use toppath::collision::{
    solve_collision, CollisionBackend, CollisionError, CollisionSettings, CollisionSolution,
};
use toppath::experiments::{box_conveyor, two_robots};
use toppath::solvers::ipopt::LinearSolver;

#[path = "support/mod.rs"]
mod support;
use support::{loadavg, machine, median};

fn main() -> ExitCode {
    support::main_with(run)
}

/// The solvers compared: Ipopt with each linear solver, and the native method.
#[derive(Clone, Copy)]
enum Solver {
    Ipopt(LinearSolver),
    Native,
    NativeThenIpopt,
}

fn with_solver(mut settings: CollisionSettings, solver: Solver) -> CollisionSettings {
    match solver {
        Solver::Ipopt(linear) => {
            settings.backend = CollisionBackend::ipopt();
            if let Some(options) = settings.backend.ipopt_options_mut() {
                options.linear_solver = linear;
            }
        }
        Solver::Native => settings.backend = CollisionBackend::native(),
        Solver::NativeThenIpopt => settings.backend = CollisionBackend::native_then_ipopt(),
    }
    settings
}

fn run() -> Result<ExitCode, String> {
    let args: Vec<String> = std::env::args().collect();
    let repeats = support::count_arg(&args, "--repeats", 5);
    println!(
        "machine: {}; load average at start {}; medians of {repeats} runs",
        machine(),
        loadavg()
    );
    println!(
        "| case | solver | rounds | iterations | NLP [ms] | ms/iter | of it KKT | callbacks | rest | pipeline [ms] | T [s] | certified |"
    );
    println!("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|");
    let model = box_conveyor::robot().map_err(|e| e.to_string())?;
    let path = box_conveyor::path();
    let limits = box_conveyor::limits(&model);
    let scene = box_conveyor::scene(&model).map_err(|e| e.to_string())?;
    let solvers = [
        ("Ipopt + MUMPS", Solver::Ipopt(LinearSolver::Mumps)),
        ("Ipopt + LDLᵀ", Solver::Ipopt(LinearSolver::Ldlt)),
        ("native + LDLᵀ", Solver::Native),
        ("native, then Ipopt", Solver::NativeThenIpopt),
    ];
    for (name, gamma_t, gamma_e) in [
        ("box_conveyor row 1 (γ_t = 1)", 1.0, 0.0),
        ("box_conveyor row 2 (γ_t = 0)", 0.0, 0.0),
        ("box_conveyor row 5 (γ_E = 1e-4)", 0.0, 1e-4),
    ] {
        for (label, solver) in solvers {
            let settings = with_solver(
                CollisionSettings {
                    gamma_t,
                    gamma_e,
                    ..CollisionSettings::default()
                },
                solver,
            );
            let runs: Vec<Timed> = (0..repeats)
                .map(|_| {
                    timed(|| solve_collision(&model, &path, &limits, &scene, &settings))
                        .map_err(|e| format!("{name}, {label}: {e}"))
                })
                .collect::<Result<_, _>>()?;
            row(name, label, &runs);
        }
    }
    let variant = two_robots::Variant {
        priority: two_robots::Robot::A,
        use_intervals: true,
    };
    let outcome = two_robots::solve_variant(variant, &two_robots::collision_settings(&variant))
        .map_err(|e| format!("two_robots: {e}"))?;
    let follower = variant.follower();
    let (b_model, b_path) = (&outcome.follower_model, two_robots::path(follower));
    let b_limits = two_robots::limits(b_model);
    for (label, solver) in solvers {
        let settings = with_solver(two_robots::collision_settings(&variant), solver);
        let runs: Vec<Timed> = (0..repeats)
            .map(|_| {
                timed(|| solve_collision(b_model, &b_path, &b_limits, &outcome.scene, &settings))
                    .map_err(|e| format!("two_robots, {label}: {e}"))
            })
            .collect::<Result<_, _>>()?;
        row("two_robots B (intervals)", label, &runs);
    }
    // box_conveyor, Table I row 1, on `n` intervals with `solver`.
    let row_one = |n: usize, solver: Solver| {
        with_solver(
            CollisionSettings {
                gamma_t: 1.0,
                ..CollisionSettings::with_intervals(n)
            },
            solver,
        )
    };
    if args.iter().any(|a| a == "--scaling") {
        for n in [50, 100, 200, 500, 1000] {
            for (label, solver) in solvers {
                let settings = row_one(n, solver);
                let run = timed(|| solve_collision(&model, &path, &limits, &scene, &settings))
                    .map_err(|e| format!("N = {n}, {label}: {e}"))?;
                row(&format!("box_conveyor row 1, N = {n}"), label, &[run]);
            }
        }
    }
    if args.iter().any(|a| a == "--large") {
        let n = 5000;
        // The default backend (native, then Ipopt) and Ipopt, whose estimate refuses it.
        let large = solvers
            .iter()
            .filter(|(_, solver)| !matches!(solver, Solver::Native));
        for &(label, solver) in large {
            let settings = row_one(n, solver);
            match timed(|| solve_collision(&model, &path, &limits, &scene, &settings)) {
                Ok(run) => row(&format!("box_conveyor row 1, N = {n}"), label, &[run]),
                Err(CollisionError::TooMuchWork(refused)) => {
                    println!("box_conveyor row 1, N = {n}, {label}: refused: {refused}")
                }
                Err(e) => return Err(format!("N = {n}, {label}: {e}")),
            }
        }
    }
    if args.iter().any(|a| a == "--threads") {
        threads(repeats)?;
    }
    Ok(ExitCode::SUCCESS)
}

/// Two native (and two Ipopt) solves of box_conveyor row 1: serially and in two threads.
fn threads(repeats: usize) -> Result<(), String> {
    let model = box_conveyor::robot().map_err(|e| e.to_string())?;
    let path = box_conveyor::path();
    let limits = box_conveyor::limits(&model);
    let scene = box_conveyor::scene(&model).map_err(|e| e.to_string())?;
    println!("\n| two solves of box_conveyor row 1 | serial [ms] | two threads [ms] | ratio |");
    println!("|---|---:|---:|---:|");
    for (label, solver) in [
        ("native + LDLᵀ", Solver::Native),
        ("Ipopt + LDLᵀ", Solver::Ipopt(LinearSolver::Ldlt)),
    ] {
        let settings = with_solver(
            CollisionSettings {
                gamma_t: 1.0,
                ..CollisionSettings::default()
            },
            solver,
        );
        let one = || {
            solve_collision(&model, &path, &limits, &scene, &settings)
                .map(|s| s.is_certified())
                .map_err(|e| e.to_string())
        };
        let (mut serial, mut parallel) = (Vec::new(), Vec::new());
        for _ in 0..repeats {
            let started = std::time::Instant::now();
            let ok = one()? && one()?;
            serial.push(started.elapsed().as_secs_f64());
            let started = std::time::Instant::now();
            let both = std::thread::scope(|scope| {
                let a = scope.spawn(one);
                let b = scope.spawn(one);
                (a.join(), b.join())
            });
            parallel.push(started.elapsed().as_secs_f64());
            let certified = match both {
                (Ok(a), Ok(b)) => a? && b?,
                _ => return Err("a solving thread panicked".to_string()),
            };
            if !(ok && certified) {
                return Err(format!("{label}: not certified"));
            }
        }
        let (s, p) = (median(serial), median(parallel));
        println!(
            "| {label} | {:.1} | {:.1} | {:.2} |",
            1e3 * s,
            1e3 * p,
            p / s
        );
    }
    Ok(())
}

/// A solution and the wall time of the call that produced it (s).
type Timed = (CollisionSolution, f64);

/// `solve` and its wall time.
fn timed(
    solve: impl FnOnce() -> Result<CollisionSolution, CollisionError>,
) -> Result<Timed, CollisionError> {
    let started = std::time::Instant::now();
    let solution = solve()?;
    Ok((solution, started.elapsed().as_secs_f64()))
}

fn row(case: &str, solver: &str, timed_runs: &[Timed]) {
    let runs: Vec<&CollisionSolution> = timed_runs.iter().map(|(r, _)| r).collect();
    let first = runs[0];
    let per_iteration = |f: fn(&toppath::collision::RoundReport) -> f64| {
        median(
            runs.iter()
                .map(|r| r.rounds.iter().map(f).sum::<f64>() / r.iterations.max(1) as f64)
                .collect(),
        ) * 1e3
    };
    let solve = median(runs.iter().map(|r| r.solve_seconds).collect());
    let pipeline = median(timed_runs.iter().map(|(_, wall)| *wall).collect());
    let (total, kkt, callbacks) = (
        per_iteration(|r| r.solve_seconds),
        per_iteration(|r| r.linear_solver_seconds),
        per_iteration(|r| r.callback_seconds),
    );
    let kkt_text = if kkt > 0.0 {
        format!("{kkt:.2}")
    } else {
        "(in rest)".to_string()
    };
    println!(
        "| {case} | {solver} | {} | {} | {:.1} | {total:.2} | {kkt_text} | {callbacks:.2} | {:.2} | {:.1} | {:.9} | {} |",
        first.rounds.len(),
        first.iterations,
        1e3 * solve,
        total - kkt - callbacks,
        1e3 * pipeline,
        first.duration,
        if runs.iter().all(|r| r.is_certified()) {
            "yes"
        } else {
            "NO"
        }
    );
}
