//! The pipeline around the collision NLP solve of a scenario: everything `toppath solve` does
//! besides Ipopt's solve (parse, prepare, free space, at-rest split, start, intervals, the NLP
//! assembly of each round, certification, outputs), in process and through the CLI.
//!
//! `cargo run --release --example bench_pipeline -- [--runs N] [--scenario FILE] [--cli BIN]...`
//!
//! In process: `Scenario::from_path`, `Scenario::solve` and `ScenarioResult::write_outputs`
//! into a temporary folder, timed separately; the pipeline's share is the wall time minus the
//! collision solves' time (`RobotResult::solve_seconds`, Ipopt with our callbacks). CLI: each
//! `--cli BIN` (e.g. an older build of `toppath`, side by side with the new one) is run as a
//! process; its share is the process's wall time minus the `solve_seconds` of its
//! `result.json`. Medians over the runs, with the machine and its load.

mod support;

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::Instant;

use support::{loadavg, machine, median, parse_value};
use toppath::scenario::{Phase, ProgressEvent, Scenario, UncertifiedMotions};

const USAGE: &str = "bench_pipeline [--runs N] [--scenario FILE] [--cli BIN]";

fn main() -> ExitCode {
    support::main_with(run)
}

/// One in-process run: (parse, solve, outputs, collision solves, prepare and free space,
/// collision phase) in seconds.
fn in_process(file: &Path, out: &Path) -> Result<[f64; 6], String> {
    let started = Instant::now();
    let scenario = Scenario::from_path(file).map_err(|e| e.to_string())?;
    let parsed = Instant::now();
    // Phase boundaries from the progress events (the last robot's, for one-robot scenarios).
    let (mut free_space_done, mut collision_started, mut collision_done) = (parsed, None, None);
    let result = scenario
        .solve(&mut |event| match event {
            ProgressEvent::Finished {
                phase: Phase::FreeSpace,
                ..
            } => free_space_done = Instant::now(),
            ProgressEvent::Started {
                phase: Phase::CollisionSolve,
                ..
            } => collision_started = Some(Instant::now()),
            ProgressEvent::Finished {
                phase: Phase::CollisionSolve,
                ..
            } => collision_done = Some(Instant::now()),
            _ => {}
        })
        .map_err(|e| e.to_string())?;
    let solved = Instant::now();
    let collision_phase = match (collision_started, collision_done) {
        (Some(a), Some(b)) => (b - a).as_secs_f64(),
        _ => 0.0,
    };
    result
        .write_outputs(out, UncertifiedMotions::Omit)
        .map_err(|e| e.to_string())?;
    let written = Instant::now();
    let collision: f64 = result
        .robots
        .iter()
        .filter(|r| r.collision_problem)
        .map(|r| r.solve_seconds)
        .sum();
    Ok([
        (parsed - started).as_secs_f64(),
        (solved - parsed).as_secs_f64(),
        (written - solved).as_secs_f64(),
        collision,
        (free_space_done - parsed).as_secs_f64(),
        collision_phase,
    ])
}

/// One CLI run of `bin`: (wall, collision solves) in seconds.
fn cli(bin: &Path, file: &Path, out: &Path) -> Result<[f64; 2], String> {
    let started = Instant::now();
    let status = Command::new(bin)
        .args(["solve", "--quiet", "--out"])
        .arg(out)
        .arg(file)
        .status()
        .map_err(|e| format!("cannot run {}: {e}", bin.display()))?;
    let wall = started.elapsed().as_secs_f64();
    if !status.success() {
        return Err(format!("{} exited with {status}", bin.display()));
    }
    let json = std::fs::read_to_string(out.join("result.json")).map_err(|e| e.to_string())?;
    let value: serde_json::Value = serde_json::from_str(&json).map_err(|e| e.to_string())?;
    let collision: f64 = value["robots"]
        .as_array()
        .ok_or("result.json has no robots")?
        .iter()
        .filter(|r| r["collision_problem"].as_bool() == Some(true))
        .filter_map(|r| r["timings"]["solve_seconds"].as_f64())
        .sum();
    Ok([wall, collision])
}

fn ms(v: f64) -> String {
    format!("{:>9.2}", 1e3 * v)
}

fn run() -> Result<ExitCode, String> {
    let (mut runs, mut file, mut clis) =
        (21, PathBuf::from("scenarios/box_conveyor.toml"), Vec::new());
    let mut args = std::env::args().skip(1);
    while let Some(flag) = args.next() {
        let mut value = || {
            args.next()
                .ok_or(format!("{flag} needs a value (usage: {USAGE})"))
        };
        match flag.as_str() {
            "--runs" => runs = parse_value("--runs", &value()?, "a number of runs")?,
            "--scenario" => file = PathBuf::from(value()?),
            "--cli" => clis.push(PathBuf::from(value()?)),
            _ => return Err(format!("unknown argument '{flag}' (usage: {USAGE})")),
        }
    }
    let out = tempfile::tempdir().map_err(|e| e.to_string())?;
    println!(
        "machine: {}; load average at start {}; {} ({runs} runs, medians, ms)",
        machine(),
        loadavg(),
        file.display()
    );
    in_process(&file, out.path())?; // warm-up (page cache, lazy statics)
    let samples: Vec<[f64; 6]> = (0..runs)
        .map(|_| in_process(&file, out.path()))
        .collect::<Result<_, _>>()?;
    let col = |i: usize| median(samples.iter().map(|s| s[i]).collect());
    let pipeline = median(samples.iter().map(|s| s[0] + s[1] + s[2] - s[3]).collect());
    // Inside the collision phase, besides the NLP solves: the at-rest split, the start, the
    // intervals, each round's NLP assembly and fine scan, certification.
    let algorithm = median(samples.iter().map(|s| s[5] - s[3]).collect());
    println!(
        "{:<12} {:>9} {:>9} {:>9} {:>9} {:>9} {:>11} {:>9}",
        "in process", "parse", "prep+free", "solve", "NLP", "outputs", "Alg.I-NLP", "pipeline"
    );
    println!(
        "{:<12} {} {} {} {} {} {:>11.2} {}",
        "",
        ms(col(0)),
        ms(col(4)),
        ms(col(1)),
        ms(col(3)),
        ms(col(2)),
        1e3 * algorithm,
        ms(pipeline)
    );
    if !clis.is_empty() {
        println!("{:<28} {:>9} {:>9} {:>9}", "CLI", "wall", "NLP", "pipeline");
    }
    for bin in &clis {
        cli(bin, &file, out.path())?; // warm-up
        let samples: Vec<[f64; 2]> = (0..runs)
            .map(|_| cli(bin, &file, out.path()))
            .collect::<Result<_, _>>()?;
        let wall = median(samples.iter().map(|s| s[0]).collect());
        let nlp = median(samples.iter().map(|s| s[1]).collect());
        let pipeline = median(samples.iter().map(|s| s[0] - s[1]).collect());
        println!(
            "{:<28} {} {} {}",
            bin.display(),
            ms(wall),
            ms(nlp),
            ms(pipeline)
        );
    }
    println!("load average at end {}", loadavg());
    Ok(ExitCode::SUCCESS)
}
