//! The paper's first experiment (Debrouwere et al. 2013, section V-A and Table I), made
//! concrete in `../shared/scenarios/box_conveyor.md`: the Panda's end-effector tube avoids a box
//! on a conveyor while following the joint line time-optimally.
//!
//! `cargo run --release --example box_conveyor -- [--out DIR] [--json PATH]`
//!
//! Prints the Table I analogue for `(γ_t, γ_E)` in {(1,0), (0,0), (0,1e-6), (0,1e-5), (0,1e-4)}:
//! status, `T` and `E` normalised to the first row, Ipopt iterations, solve time and the
//! certified clearance; and the free-space `T` with its (negative) clearance. Writes to `DIR`
//! (default `out`): `box_conveyor.csv` (per node: `s`, joint-1 torque of the free-space motion
//! and of every case), `box_conveyor_clearance.csv` (tube–box distance vs `s` at 1 kHz, free
//! space and the (γ_t, γ_E) = (0, 0) case, as in the paper), `box_conveyor_fig3.svg` (joint-1 torque vs `s` per case, like the
//! paper's Fig. 3) and `box_conveyor_fig4.svg` (joint-1 torque and clearance vs `s` with and
//! without avoidance for (γ_t, γ_E) = (0, 0), like Fig. 4). `--json` writes `free_space_T` and `cases`.
//!
//! Exit code 0 when every case is certified, 1 otherwise, 2 on an error.

use std::fmt::Write as _;
use std::process::ExitCode;

use toppath::collision::{
    solve_collision, ClearanceEvaluator, CollisionBackend, CollisionScene, CollisionSettings,
    CollisionSolution,
};
use toppath::experiments::box_conveyor;
use toppath::path::JointLine;
use toppath::plot::{grid_of_plots, LinePlot, Series};
use toppath::robot::RobotModel;
use toppath::topp::{
    check_times, solve_free_space, CheckSettings, FreeSpaceSettings, MotionEvaluator, Timing,
};

/// The Table I weights `(γ_t, γ_E)`.
const CASES: [(f64, f64); 5] = [
    (1.0, 0.0),
    (0.0, 0.0),
    (0.0, 1e-6),
    (0.0, 1e-5),
    (0.0, 1e-4),
];

#[path = "support/mod.rs"]
mod support;

struct Args {
    out: String,
    json: Option<String>,
}

fn parse_args() -> Result<Args, String> {
    let [out, json] = support::parse_flags(
        "box_conveyor [--out DIR] [--json PATH]",
        &["--out", "--json"],
    )?
    .try_into()
    .expect("one value per flag");
    Ok(Args {
        out: out.unwrap_or_else(|| "out".to_string()),
        json,
    })
}

fn main() -> ExitCode {
    support::main_with(run)
}

/// Joint-1 torque (N m) at every node of `timing`.
fn joint1_torque(
    model: &RobotModel,
    path: &JointLine,
    timing: &Timing,
) -> Result<Vec<(f64, f64)>, String> {
    let mut evaluator = MotionEvaluator::new(model, path);
    let mut points = Vec::with_capacity(timing.s.len());
    for k in 0..timing.s.len() {
        // The torque inside interval k (constant s̈ there): evaluate just after the node, and at
        // the last node just before it.
        let state = if k < timing.intervals() {
            timing.state_in(k, 0.0)
        } else {
            timing.state_in(k - 1, timing.t[k] - timing.t[k - 1])
        };
        let joint = evaluator.joint_state(state).map_err(|e| e.to_string())?;
        points.push((state.s, joint.tau[0]));
    }
    Ok(points)
}

/// Tube–box distance (m) vs `s` on the 1 kHz check grid of `timing`.
fn clearance_curve(
    model: &RobotModel,
    path: &JointLine,
    scene: &CollisionScene,
    timing: &Timing,
) -> Result<Vec<(f64, f64)>, String> {
    let mut evaluator = ClearanceEvaluator::new(model, path, scene);
    let mut distances = Vec::new();
    let mut points = Vec::new();
    for t in check_times(timing, &CheckSettings::default()) {
        let state = evaluator
            .distances_at(timing, t, &mut distances)
            .map_err(|e| e.to_string())?;
        points.push((state.s, distances[0]));
    }
    Ok(points)
}

fn run() -> Result<ExitCode, String> {
    let args = parse_args()?;
    let model = box_conveyor::robot().map_err(|e| e.to_string())?;
    let path = box_conveyor::path();
    let limits = box_conveyor::limits(&model);
    let scene = box_conveyor::scene(&model).map_err(|e| e.to_string())?;

    let free = solve_free_space(
        &model,
        &path,
        &limits,
        &FreeSpaceSettings::with_intervals(box_conveyor::INTERVALS),
    )
    .map_err(|e| e.to_string())?;
    let free_clearance = clearance_curve(&model, &path, &scene, &free.timing)?;
    let free_min = free_clearance
        .iter()
        .map(|p| p.1)
        .fold(f64::INFINITY, f64::min);

    let mut solutions: Vec<CollisionSolution> = Vec::new();
    for (gamma_t, gamma_e) in CASES {
        let settings = CollisionSettings {
            gamma_t,
            gamma_e,
            ..CollisionSettings::with_intervals(box_conveyor::INTERVALS)
        };
        let solution = solve_collision(&model, &path, &limits, &scene, &settings)
            .map_err(|e| e.to_string())?;
        solutions.push(solution);
    }

    println!(
        "box_conveyor: Panda end-effector tube vs a box on a conveyor, N = {}, eps = {} m",
        box_conveyor::INTERVALS,
        box_conveyor::EPS
    );
    println!(
        "free space: T = {:.4} s ({} iterations), minimum tube-box clearance {:+.4} m (collides)",
        free.duration, free.iterations, free_min
    );
    println!();
    println!("Table I analogue (E and T normalised to the first row)");
    println!(
        "{:>8} {:>8}  {:<12} {:>8} {:>8} {:>9} {:>6} {:>10} {:>12}",
        "gamma_t", "gamma_E", "status", "E/E1", "T/T1", "T (s)", "iter", "solve ms", "clearance m"
    );
    let (e1, t1) = (solutions[0].energy, solutions[0].duration);
    for ((gamma_t, gamma_e), sol) in CASES.iter().zip(&solutions) {
        println!(
            "{:>8} {:>8}  {:<12} {:>8.4} {:>8.4} {:>9.4} {:>6} {:>10.1} {:>12.5}",
            gamma_t,
            format!("{gamma_e:e}"),
            format!("{:?}", sol.status),
            sol.energy / e1,
            sol.duration / t1,
            sol.duration,
            sol.iterations,
            1e3 * sol.solve_seconds,
            sol.min_clearance()
        );
        if !sol.is_certified() {
            println!("    {}", sol.message);
        }
        if std::env::var_os("TOPPATH_VERBOSE").is_some() {
            println!(
                "    E = {:.9}, T = {:.9} s, start slowdown {}, pipeline {:.1} ms",
                sol.energy,
                sol.duration,
                sol.start_slowdown,
                1e3 * sol.total_seconds
            );
            for r in &sol.rounds {
                println!("    round: {r}");
            }
        }
    }

    // The solver swap: the same cases with Ipopt alone beside the default backend.
    println!();
    println!(
        "solver swap: {} (the default) against Ipopt alone",
        CollisionSettings::default().backend.name()
    );
    println!(
        "{:>8} {:>8}  {:>6} {:>10} {:>6} {:>10} {:>12}",
        "gamma_t", "gamma_E", "iter", "solve ms", "Ipopt", "Ipopt ms", "T rel. diff"
    );
    for ((gamma_t, gamma_e), sol) in CASES.iter().zip(&solutions) {
        let settings = CollisionSettings {
            gamma_t: *gamma_t,
            gamma_e: *gamma_e,
            backend: CollisionBackend::ipopt(),
            ..CollisionSettings::with_intervals(box_conveyor::INTERVALS)
        };
        let ipopt = solve_collision(&model, &path, &limits, &scene, &settings)
            .map_err(|e| e.to_string())?;
        println!(
            "{:>8} {:>8}  {:>6} {:>10.1} {:>6} {:>10.1} {:>12.1e}",
            gamma_t,
            format!("{gamma_e:e}"),
            sol.iterations,
            1e3 * sol.solve_seconds,
            ipopt.iterations,
            1e3 * ipopt.solve_seconds,
            (sol.duration - ipopt.duration) / ipopt.duration
        );
    }

    std::fs::create_dir_all(&args.out).map_err(|e| format!("cannot create {}: {e}", args.out))?;
    let write = |name: &str, text: String| support::write_output(&args.out, name, text);

    // Fig. 3: joint-1 torque per case; the CSV holds the same numbers.
    let free_torque = joint1_torque(&model, &path, &free.timing)?;
    let torques: Vec<Vec<(f64, f64)>> = solutions
        .iter()
        .map(|s| joint1_torque(&model, &path, &s.timing))
        .collect::<Result<_, _>>()?;
    let mut csv = String::from("s,tau1_free_space");
    for (gamma_t, gamma_e) in CASES {
        write!(csv, ",tau1_gt{gamma_t}_ge{gamma_e:e}").expect("writing to a String");
    }
    csv.push('\n');
    for (k, (s, tau)) in free_torque.iter().enumerate() {
        write!(csv, "{s:.6},{tau:.6}").expect("writing to a String");
        for case in &torques {
            write!(csv, ",{:.6}", case[k].1).expect("writing to a String");
        }
        csv.push('\n');
    }
    write("box_conveyor.csv", csv)?;
    let tau_max = limits.torque_upper[0];
    let mut fig3 = LinePlot::new("Joint-1 torque along the path (Fig. 3)", "s", "tau_1 (N m)")
        .with_reference(tau_max, "tau_max")
        .with_reference(-tau_max, "-tau_max");
    for ((gamma_t, gamma_e), torque) in CASES.iter().zip(&torques) {
        fig3 = fig3.with(Series::line(
            &format!("gamma_t = {gamma_t}, gamma_E = {gamma_e:e}"),
            torque.clone(),
        ));
    }
    write(
        "box_conveyor_fig3.svg",
        fig3.to_svg().map_err(|e| e.to_string())?,
    )?;

    // Fig. 4: joint-1 torque and clearance with and without avoidance.
    let avoid_clearance = clearance_curve(&model, &path, &scene, &solutions[1].timing)?;
    let mut csv = String::from("curve,s,clearance_m\n");
    for (name, curve) in [
        ("free_space", &free_clearance),
        ("avoidance", &avoid_clearance),
    ] {
        for (s, d) in curve {
            writeln!(csv, "{name},{s:.6},{d:.6}").expect("writing to a String");
        }
    }
    write("box_conveyor_clearance.csv", csv)?;
    let fig4_torque = LinePlot::new(
        "Joint-1 torque with and without avoidance (Fig. 4)",
        "s",
        "tau_1 (N m)",
    )
    .with_reference(tau_max, "tau_max")
    .with_reference(-tau_max, "-tau_max")
    .with(Series::dashed("without avoidance", free_torque.clone()))
    .with(Series::line(
        "with avoidance (gamma_t = gamma_E = 0, as in the paper)",
        torques[1].clone(),
    ));
    let fig4_clearance = LinePlot::new("Tube-box clearance (Fig. 4)", "s", "distance (m)")
        .with_reference(box_conveyor::EPS, "eps")
        .with(Series::dashed("without avoidance", free_clearance.clone()))
        .with(Series::line(
            "with avoidance (gamma_t = gamma_E = 0, as in the paper)",
            avoid_clearance,
        ));
    write(
        "box_conveyor_fig4.svg",
        grid_of_plots(&[fig4_torque, fig4_clearance], 1, 1.0).map_err(|e| e.to_string())?,
    )?;

    if let Some(json_path) = &args.json {
        let cases: Vec<serde_json::Value> = CASES
            .iter()
            .zip(&solutions)
            .map(|((gamma_t, gamma_e), sol)| {
                serde_json::json!({
                    "gamma_t": gamma_t,
                    "gamma_E": gamma_e,
                    "status": format!("{:?}", sol.status),
                    "certified": sol.is_certified(),
                    "T": sol.duration,
                    "E": sol.energy,
                    "iterations": sol.iterations,
                    "solve_seconds": sol.solve_seconds,
                    "total_seconds": sol.total_seconds,
                    "min_clearance": sol.min_clearance(),
                    "rounds": sol.rounds.len(),
                    "message": sol.message,
                })
            })
            .collect();
        let summary = serde_json::json!({
            "scenario": "box_conveyor",
            "N": box_conveyor::INTERVALS,
            "eps": box_conveyor::EPS,
            "free_space_T": free.duration,
            "free_space_min_clearance": free_min,
            "cases": cases,
        });
        let text = serde_json::to_string_pretty(&summary).map_err(|e| e.to_string())?;
        std::fs::write(json_path, text + "\n")
            .map_err(|e| format!("cannot write {json_path}: {e}"))?;
        println!("wrote {json_path}");
    }
    Ok(if solutions.iter().all(|s| s.is_certified()) {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
