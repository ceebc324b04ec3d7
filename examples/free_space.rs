//! Free-space time-optimal motion on the box_conveyor path (no box): the project's Panda, joint
//! line, torque and velocity limits, rest to rest.
//!
//! `cargo run --release --example free_space -- [--n N] [--json PATH] [--csv PATH]`
//!
//! Prints T, the solver outcome and the independent check at 1 kHz; `--json` writes a summary
//! (`T`, `iterations`, `solve_seconds`, `status`, `max_violation` per limit kind), `--csv` the
//! trajectory sampled at 1 kHz.

use std::process::ExitCode;

use toppath::experiments::box_conveyor;
use toppath::topp::{solve_free_space, write_csv, FreeSpaceSettings, MotionEvaluator};

#[path = "support/mod.rs"]
mod support;

struct Args {
    intervals: usize,
    json: Option<String>,
    csv: Option<String>,
}

fn parse_args() -> Result<Args, String> {
    let usage = "free_space [--n N] [--json PATH] [--csv PATH]";
    let [n, json, csv] = support::parse_flags(usage, &["--n", "--json", "--csv"])?
        .try_into()
        .expect("one value per flag");
    let intervals = match n {
        Some(v) => support::parse_value("--n", &v, "a positive integer")?,
        None => 400,
    };
    Ok(Args {
        intervals,
        json,
        csv,
    })
}

fn main() -> ExitCode {
    support::main_with(run)
}

fn run() -> Result<ExitCode, String> {
    let args = parse_args()?;
    let model = box_conveyor::robot().map_err(|e| e.to_string())?;
    let path = box_conveyor::path();
    let limits = box_conveyor::limits(&model);
    let settings = FreeSpaceSettings::with_intervals(args.intervals);
    let sol = solve_free_space(&model, &path, &limits, &settings).map_err(|e| e.to_string())?;
    let check = &sol.check;
    println!("box_conveyor free space, N = {}", args.intervals);
    println!(
        "status        {:?} ({} iterations)",
        sol.status, sol.iterations
    );
    println!("T             {:.6} s", sol.duration);
    println!(
        "solve         {:.2} ms (Ipopt {:.2} ms, callbacks {:.2} ms), pipeline {:.2} ms",
        1e3 * sol.solve_timing.total_seconds,
        1e3 * sol.solve_timing.backend_seconds,
        1e3 * sol.solve_timing.callback_seconds,
        1e3 * sol.total_seconds
    );
    println!(
        "check         {} samples (1 kHz + 10 per interval)",
        check.samples
    );
    for w in [
        Some(&check.torque),
        Some(&check.velocity),
        check.acceleration.as_ref(),
    ]
    .into_iter()
    .flatten()
    {
        println!(
            "  {:<13} worst {:+.3e} relative to the limit (joint {}, value {:.4} vs {:.4}, t = {:.4} s)",
            w.kind.to_string(),
            w.relative_excess,
            w.index + 1,
            w.value,
            w.limit,
            w.t
        );
    }
    println!("certified     {}", sol.is_certified());
    if let Some(path_json) = &args.json {
        let summary = serde_json::json!({
            "scenario": "box_conveyor (free space)",
            "N": args.intervals,
            "T": sol.duration,
            "iterations": sol.iterations,
            "solve_seconds": sol.solve_timing.total_seconds,
            "pipeline_seconds": sol.total_seconds,
            "status": format!("{:?}", sol.status),
            "certified": sol.is_certified(),
            "max_violation": {
                "torque": check.torque.violation(),
                "velocity": check.velocity.violation(),
                "acceleration": check.acceleration.map(|a| a.violation()).unwrap_or(0.0),
            },
            "closest_approach": {
                "torque": check.torque.relative_excess,
                "velocity": check.velocity.relative_excess,
            },
            "check_samples": check.samples,
            "grid": sol.timing,
        });
        let text = serde_json::to_string_pretty(&summary).map_err(|e| e.to_string())?;
        std::fs::write(path_json, text + "\n")
            .map_err(|e| format!("cannot write {path_json}: {e}"))?;
        println!("wrote {path_json}");
    }
    if let Some(path_csv) = &args.csv {
        let mut text = Vec::new();
        let mut evaluator = MotionEvaluator::new(&model, &path);
        write_csv(&mut text, &sol.timing, &mut evaluator, 1000.0).map_err(|e| e.to_string())?;
        std::fs::write(path_csv, text).map_err(|e| format!("cannot write {path_csv}: {e}"))?;
        println!("wrote {path_csv}");
    }
    Ok(if sol.is_certified() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
