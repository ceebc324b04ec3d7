//! Collision meshes against the tube model: scenarios/panda_meshes.toml (example-robot-data's
//! Panda, the collision meshes of links 5, 6, 7 and the hand against the moving box) with each
//! mesh bounded by 8, 16, 32 and 64 faces, beside scenarios/box_conveyor.toml (the paper's
//! single end-effector tube), in one run.
//!
//! `cargo run --release --example bench_meshes -- [--runs N]` (after `make deps`, which installs
//! the description).
//!
//! Per row: the faces of the bodies, the largest Hausdorff distance and volume excess of a mesh
//! polyhedron over its mesh's hull, the scenario load (parse, URDF, mesh files, bounding
//! polyhedra), the whole solve (free space, start, intervals, the collision NLP, certification)
//! and its collision NLP share, iterations, T and the smallest clearance. Medians over the runs.

mod support;

use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

use support::{count_arg, loadavg, machine, median};
use toppath::scenario::Scenario;

fn main() -> ExitCode {
    support::main_with(run)
}

/// One row: (label, scenario text).
fn variants() -> Result<Vec<(String, String)>, String> {
    let read = |f: &str| std::fs::read_to_string(f).map_err(|e| format!("{f}: {e}"));
    let tube = read("scenarios/box_conveyor.toml")?;
    let meshes = read("scenarios/panda_meshes.toml")?;
    let mut rows = vec![("tube (box_conveyor)".to_string(), tube)];
    for faces in [8, 16, 32, 64] {
        rows.push((
            format!("meshes, max_faces {faces}"),
            meshes.replace("max_faces = 16", &format!("max_faces = {faces}")),
        ));
    }
    Ok(rows)
}

fn run() -> Result<ExitCode, String> {
    let runs = count_arg(&std::env::args().collect::<Vec<_>>(), "--runs", 5);
    let base = Path::new("scenarios");
    println!(
        "machine: {}; load average at start {}; {runs} runs per row, medians",
        machine(),
        loadavg()
    );
    println!(
        "| model | faces per body | Hausdorff max [mm] | volume excess max [%] | load [ms] | \
         solve [ms] | of it NLP [ms] | iterations | T [s] | min clearance [m] | certified |"
    );
    println!("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|");
    for (label, text) in variants()? {
        let (mut load, mut solve, mut nlp) = (Vec::new(), Vec::new(), Vec::new());
        let mut last = None;
        for _ in 0..runs {
            let started = Instant::now();
            let scenario = Scenario::from_str(&text, base, "bench.toml")
                .map_err(|e| format!("{label}: {e} (for the meshes, run `make deps` first)"))?;
            let loaded = Instant::now();
            let result = scenario.solve(&mut |_| {}).map_err(|e| e.to_string())?;
            load.push((loaded - started).as_secs_f64());
            solve.push(loaded.elapsed().as_secs_f64());
            nlp.push(result.robots[0].solve_seconds);
            last = Some((scenario, result));
        }
        let (scenario, result) = last.ok_or("no run")?;
        let robot = &result.robots[0];
        let faces: Vec<String> = scenario.robots()[0]
            .bodies()
            .iter()
            .map(|b| {
                b.parts()
                    .iter()
                    .map(|p| p.num_faces())
                    .sum::<usize>()
                    .to_string()
            })
            .collect();
        let worst = |f: fn(&toppath::mesh::MeshSummary) -> f64| {
            scenario
                .meshes()
                .iter()
                .map(|m| f(&m.summary))
                .fold(0.0, f64::max)
        };
        let clearance = robot
            .clearances
            .iter()
            .map(|c| c.min_distance)
            .fold(f64::INFINITY, f64::min);
        println!(
            "| {label} | {} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} | {} | {:.6} | {:.5} | {} |",
            faces.join(", "),
            worst(|m| m.hausdorff) * 1e3,
            worst(|m| m.volume_excess) * 1e2,
            1e3 * median(load),
            1e3 * median(solve),
            1e3 * median(nlp),
            robot.iterations,
            robot.duration,
            clearance,
            if result.is_certified() { "yes" } else { "NO" }
        );
    }
    Ok(ExitCode::SUCCESS)
}
