//! `toppath`: solve and check scenario files (see the README section "Scenario files and the
//! CLI" and `toppath --help`).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use toppath::collision::CollisionBackend;
use toppath::scenario::{
    format_ranges, motion_file_name, uncertified_motion_file_name, ProgressEvent, Scenario,
    ScenarioError, UncertifiedMotions,
};

const EXIT_CODES: &str = "\
Exit codes:
  0  solve: every robot certified (limits and clearances on the fine grid); check: valid
  1  an output file or folder could not be written
  2  invalid input: the scenario cannot be read, is not TOML, has a wrong type, an unknown or
     missing field, or an unusable value (the message gives file:line:column: field: reason)
  3  infeasible (e.g. gravity needs more torque than a joint has), not certified, or an
     obstacle that cannot be avoided
  4  solver failure (Ipopt stopped without a solution, or could not run)

Nothing is written for a scenario that fails validation or is infeasible. A motion is written
as ROBOT.csv only when it is certified; an uncertified one only with --keep-uncertified, as
ROBOT.uncertified.csv (result.json and the plots carry the diagnosis either way), and a
ROBOT.csv of an earlier run is removed when this run does not certify that robot.";

/// Time-optimal path following with moving-obstacle avoidance (Debrouwere et al. 2013).
#[derive(Parser, Debug)]
#[command(name = "toppath", version, about, after_help = EXIT_CODES)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// `--solver`.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
enum SolverChoice {
    /// Ipopt (with toppath's LDLᵀ as its linear solver unless the file says otherwise).
    Ipopt,
    /// toppath's native interior-point method.
    Native,
    /// The native method, and Ipopt for each solve it ends without a solution.
    NativeThenIpopt,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Solve a scenario, certify the motions and write CSV, JSON and SVG outputs.
    #[command(after_help = EXIT_CODES)]
    Solve {
        /// The scenario file (TOML, version 1).
        scenario: PathBuf,
        /// Output folder (created if missing). Default: out/<scenario name> (the file's `name`,
        /// or its file name without extension).
        #[arg(short = 'o', long = "out", value_name = "DIR")]
        out: Option<PathBuf>,
        /// Print only errors.
        #[arg(long, conflicts_with = "verbose")]
        quiet: bool,
        /// Also print Ipopt's own log (print_level 5) on standard output.
        #[arg(long)]
        verbose: bool,
        /// Also write a motion that is not certified (it may violate a limit or a clearance),
        /// as ROBOT.uncertified.csv, to inspect it; never as ROBOT.csv.
        #[arg(long)]
        keep_uncertified: bool,
        /// The solver of the collision problems, overriding the file's `solver.backend`:
        /// `ipopt`, `native` (toppath's own interior-point method) or `native-then-ipopt`
        /// (the default).
        #[arg(long, value_enum, value_name = "SOLVER")]
        solver: Option<SolverChoice>,
    },
    /// Validate a scenario and print the model summary, the free-space T and the collision
    /// intervals at that timing, without the collision solve.
    #[command(after_help = EXIT_CODES)]
    Check {
        /// The scenario file (TOML, version 1).
        scenario: PathBuf,
        /// Print only errors.
        #[arg(long)]
        quiet: bool,
    },
}

/// `println!` that does not panic when standard output is closed (`toppath … | head`): the
/// text is best effort, the files and the exit code report the solve.
macro_rules! out {
    ($($arg:tt)*) => {{
        let _ = writeln!(std::io::stdout().lock(), $($arg)*);
    }};
}

/// `eprintln!` that does not panic when standard error is closed, and writes the line at once
/// (standard error is unbuffered: `writeln!` on it makes one system call per formatted piece).
macro_rules! err {
    ($($arg:tt)*) => {{
        let line = format!("{}\n", format_args!($($arg)*));
        let _ = std::io::stderr().lock().write_all(line.as_bytes());
    }};
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let code = match cli.command {
        Command::Solve {
            scenario,
            out,
            quiet,
            verbose,
            keep_uncertified,
            solver,
        } => {
            let uncertified = if keep_uncertified {
                UncertifiedMotions::WriteMarked
            } else {
                UncertifiedMotions::Omit
            };
            let options = SolveOptions {
                out,
                quiet,
                verbose,
                uncertified,
                solver,
            };
            solve(&scenario, options)
        }
        Command::Check { scenario, quiet } => check(&scenario, quiet),
    };
    ExitCode::from(code.clamp(0, 255) as u8)
}

fn fail(e: &ScenarioError) -> i32 {
    err!("error: {e}");
    e.exit_code()
}

/// Prints progress events on standard error.
fn reporter(quiet: bool) -> impl FnMut(&ProgressEvent) {
    move |event: &ProgressEvent| {
        if quiet {
            return;
        }
        match event {
            ProgressEvent::Started { robot, phase } => err!("[{robot}] {phase} ..."),
            ProgressEvent::Finished {
                robot,
                phase,
                summary,
            } => err!("[{robot}] {phase}: {summary}"),
            ProgressEvent::Iteration {
                robot,
                round,
                record: r,
            } => err!(
                "[{robot}]   round {round} iter {:4}  obj {:+.6e}  inf_pr {:.1e}  inf_du {:.1e}  mu {:.1e}  alpha {:.2}{}",
                r.iteration,
                r.objective,
                r.primal_infeasibility,
                r.dual_infeasibility,
                r.mu,
                r.alpha_primal,
                if r.restoration { "  (restoration)" } else { "" }
            ),
        }
    }
}

/// The command-line options of `toppath solve`.
struct SolveOptions {
    out: Option<PathBuf>,
    quiet: bool,
    verbose: bool,
    uncertified: UncertifiedMotions,
    solver: Option<SolverChoice>,
}

fn solve(file: &Path, options: SolveOptions) -> i32 {
    let SolveOptions {
        out,
        quiet,
        verbose,
        uncertified,
        solver,
    } = options;
    let mut scenario = match Scenario::from_path(file) {
        Ok(s) => s,
        Err(e) => return fail(&e),
    };
    match solver {
        Some(SolverChoice::Native) => scenario.set_collision_backend(CollisionBackend::native()),
        Some(SolverChoice::NativeThenIpopt) => {
            scenario.set_collision_backend(CollisionBackend::native_then_ipopt())
        }
        Some(SolverChoice::Ipopt) => scenario.set_collision_backend(CollisionBackend::ipopt()),
        None => {}
    }
    if verbose {
        if let Err(e) = scenario.set_print_level(5) {
            return fail(&e);
        }
    }
    let out = out.unwrap_or_else(|| Path::new("out").join(scenario.name()));
    if !quiet {
        err!(
            "toppath: solving {} ({} robot(s)); outputs to {}",
            file.display(),
            scenario.robots().len(),
            out.display()
        );
    }
    let mut progress = reporter(quiet);
    let result = match scenario.solve(&mut progress) {
        Ok(r) => r,
        Err(e) => return fail(&e),
    };
    let written = match result.write_outputs(&out, uncertified) {
        Ok(w) => w,
        Err(e) => {
            err!("error: {e}");
            return e.exit_code();
        }
    };
    let code = result.exit_code();
    if !quiet {
        for r in &result.robots {
            let t = if r.duration.is_finite() {
                format!("T = {:.6} s", r.duration)
            } else {
                "no motion".to_string()
            };
            let clearance = if r.clearances.is_empty() {
                String::new()
            } else {
                format!(", min clearance {:.5} m", r.min_clearance())
            };
            out!(
                "{}: {:?}, {t}, {} iterations, {:.2} s{clearance}, worst limit excess {:+.2e}",
                r.name,
                r.status,
                r.iterations,
                r.total_seconds,
                r.worst_limit_excess()
            );
        }
        for path in &written.written {
            out!("wrote {}", path.display());
        }
        for path in &written.removed {
            out!(
                "removed {} (an earlier run's motion; this run does not certify it)",
                path.display()
            );
        }
    }
    for r in result.robots.iter().filter(|r| !r.is_certified()) {
        err!("error: robot `{}`: {:?}: {}", r.name, r.status, r.message);
        if r.has_motion() && result.output_settings().trajectory_csv {
            let note = match uncertified {
                UncertifiedMotions::Omit => format!(
                    "its motion is not written as {} (not certified); --keep-uncertified \
                     writes it as {} for inspection",
                    motion_file_name(&r.name),
                    uncertified_motion_file_name(&r.name)
                ),
                UncertifiedMotions::WriteMarked => format!(
                    "its uncertified motion is {} (do not send it to a robot)",
                    uncertified_motion_file_name(&r.name)
                ),
            };
            err!("note: robot `{}`: {note}", r.name);
        }
    }
    code
}

fn check(file: &Path, quiet: bool) -> i32 {
    let scenario = match Scenario::from_path(file) {
        Ok(s) => s,
        Err(e) => return fail(&e),
    };
    let mut progress = reporter(quiet);
    let summary = match scenario.check(&mut progress) {
        Ok(s) => s,
        Err(e) => return fail(&e),
    };
    if quiet {
        return 0;
    }
    let names: Vec<&str> = scenario
        .solve_order()
        .iter()
        .map(|&i| scenario.robots()[i].name())
        .collect();
    out!(
        "scenario `{}` ({}): {} robot(s), solve order {}, N = {}",
        scenario.name(),
        scenario.file(),
        scenario.robots().len(),
        names.join(" -> "),
        match &scenario.free_space_settings().grid {
            toppath::topp::GridSpec::Uniform(n) => *n,
            toppath::topp::GridSpec::Nodes(n) => n.len() - 1,
        }
    );
    if !scenario.meshes().is_empty() {
        out!("meshes ({}):", scenario.meshes().len());
        for m in scenario.meshes() {
            out!("  {m}");
        }
    }
    for r in &summary.robots {
        out!(
            "robot `{}`: {} dof, chain {} -> {} (joints {})",
            r.name,
            r.dof,
            r.chain.0,
            r.chain.1,
            r.joints.join(", ")
        );
        out!(
            "  bodies: {}",
            if r.bodies.is_empty() {
                "none".to_string()
            } else {
                r.bodies.join(", ")
            }
        );
        out!(
            "  obstacles: {}",
            if r.obstacles.is_empty() {
                "none (free-space problem)".to_string()
            } else {
                r.obstacles.join(", ")
            }
        );
        out!("  pairs: {}", r.pairs.len());
        for (name, eps) in &r.pairs {
            out!("    {name} (eps = {eps} m)");
        }
        out!(
            "  free space: T = {:.6} s, {} iterations, limits {}",
            r.free_space_duration,
            r.free_space_iterations,
            if r.free_space_certified {
                "certified"
            } else {
                "NOT certified"
            }
        );
        if !r.intervals.is_empty() {
            let window = if r.intervals.iter().all(|p| p.at_rest) {
                "every obstacle is at rest: no collision solve unless one is too close".to_string()
            } else if r.start_slowdown.is_finite() {
                format!(
                    "times from the free-space timing to the collision-free start, {:.2}x slower",
                    r.start_slowdown
                )
            } else {
                "no collision-free slowdown up to 8x: times around the free-space timing"
                    .to_string()
            };
            out!(
                "  collision intervals (coarse grid of {} intervals; {window}{}):",
                scenario.collision_settings().coarse_intervals,
                if r.approximate {
                    "; other robots at their free-space timing"
                } else {
                    ""
                }
            );
            for p in &r.intervals {
                if p.at_rest {
                    out!(
                        "    {}: obstacle at rest, decided before any solve: min distance {:+.5} m \
                         over the path (eps {} m): {}",
                        p.pair,
                        p.min_distance,
                        p.eps,
                        if p.unavoidable {
                            "CANNOT be avoided by any timing"
                        } else {
                            "clear, never constrained"
                        }
                    );
                    continue;
                }
                let ranges = if p.ranges.is_empty() {
                    "never within eps + margin".to_string()
                } else {
                    format_ranges(&p.ranges)
                };
                out!(
                    "    {}: {ranges} (eps {} m; min distance {:+.4} m at the free-space timing)",
                    p.pair,
                    p.eps,
                    p.min_distance
                );
            }
        }
    }
    0
}
