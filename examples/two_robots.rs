//! The paper's second experiment (Debrouwere et al. 2013, section V-B), made concrete in
//! [`toppath::experiments::two_robots`]: two Pandas face each other and follow intersecting
//! joint lines; the robot with priority moves time-optimally in free space, the other avoids
//! its known motion with Algorithm I.
//!
//! `cargo run --release --example two_robots -- [--out DIR] [--json PATH]`
//!
//! Prints the free-space motions (their negative clearance: they collide) and a table of the
//! four variants (priority A or B, collision intervals yes or no): status, `T_A`, `T_B`, Ipopt
//! iterations, solve time and the smallest certified clearance of the avoiding robot.
//! Writes to `DIR` (default `out`): `two_robots_clearance.csv` (per variant and for the free
//! space motions: the distance of each of the 4 pairs vs `t` and the follower's `s` on the
//! 1 kHz check grid),
//! `two_robots_clearance_priority_A.svg` and `..._B.svg` (distance vs `t` per pair of the
//! avoiding robot, with intervals, against the free-space motions, with the `eps` line; drawn
//! up to 0.3 m) and
//! `two_robots_sdot.svg` (path speed vs `t` of the leader and the follower, priority A).
//! `--json` writes `{"variants": [{"priority", "intervals", "status", "T_A", "T_B",
//! "iterations", "solve_seconds", "min_clearance", ...}]}`.
//! `TOPPATH_VERBOSE=1` also prints every solve–certify round.
//!
//! Exit code 0 when every variant is certified, 1 otherwise, 2 on an error.

use std::fmt::Write as _;
use std::process::ExitCode;

use toppath::algorithm::{frame_pose, RobotData};
use toppath::experiments::two_robots::{
    self, clearance_curves, collision_settings, solve_variant, ClearanceSample, Robot, Variant,
    VariantOutcome,
};
use toppath::path::GeometricPath;
use toppath::plot::{LinePlot, Series};
use toppath::topp::{controller_times, Timing};

/// Short names of the 4 pairs, in the scene's order (follower body – leader body).
const PAIRS: [&str; 4] = ["arm-arm", "arm-ee", "ee-arm", "ee-ee"];

/// Distances above this (m) are drawn at it, so that the eps line and the dips stay readable.
const PLOT_CLIP: f64 = 0.3;

#[path = "support/mod.rs"]
mod support;

struct Args {
    out: String,
    json: Option<String>,
}

fn parse_args() -> Result<Args, String> {
    let [out, json] =
        support::parse_flags("two_robots [--out DIR] [--json PATH]", &["--out", "--json"])?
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

fn yes_no(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "no"
    }
}

/// `ṡ` vs `t` at 1 kHz.
fn sdot_curve(timing: &Timing) -> Vec<(f64, f64)> {
    controller_times(timing.duration(), 1000.0)
        .into_iter()
        .map(|t| {
            let state = timing.state_at(t);
            (state.t, state.sdot)
        })
        .collect()
}

/// World position of the origin of `panda_link7` at `s` = 0, 0.5 and 1.
fn end_effector_points(robot: Robot) -> Result<Vec<[f64; 3]>, String> {
    let model = two_robots::robot(robot).map_err(|e| e.to_string())?;
    let frame = model
        .frame_id("panda_link7")
        .ok_or("the Panda has no panda_link7")?;
    let path = two_robots::path(robot);
    let mut data = RobotData::new(&model);
    [0.0, 0.5, 1.0]
        .iter()
        .map(|&s| {
            let q = path.evaluate(s).map_err(|e| e.to_string())?.q;
            let pose =
                frame_pose(&model, &mut data, q.as_slice(), frame).map_err(|e| e.to_string())?;
            Ok([pose.translation.x, pose.translation.y, pose.translation.z])
        })
        .collect()
}

/// The follower's clearance curves: along its free-space motion and with avoidance.
struct Curves {
    free: Vec<ClearanceSample>,
    avoid: Vec<ClearanceSample>,
}

fn curves(outcome: &VariantOutcome) -> Result<Curves, String> {
    let follower = outcome.variant.follower();
    let path = two_robots::path(follower);
    let check = collision_settings(&outcome.variant).free_space.check;
    let curve = |timing: &Timing| {
        clearance_curves(
            &outcome.follower_model,
            &path,
            &outcome.scene,
            timing,
            &check,
        )
        .map_err(|e| e.to_string())
    };
    Ok(Curves {
        free: curve(&outcome.follower_free.timing)?,
        avoid: curve(&outcome.solution.timing)?,
    })
}

fn run() -> Result<ExitCode, String> {
    let args = parse_args()?;
    let mut outcomes = Vec::new();
    for variant in Variant::ALL {
        let outcome =
            solve_variant(variant, &collision_settings(&variant)).map_err(|e| e.to_string())?;
        outcomes.push(outcome);
    }

    println!(
        "two_robots: two Pandas facing each other (B at ({}, {}, {}) m, yaw {:.4} rad), \
         N = {}, eps = {} m, 4 pairs (arm and end-effector tubes), interval margin {} m",
        two_robots::BASE_B[0],
        two_robots::BASE_B[1],
        two_robots::BASE_B[2],
        two_robots::BASE_B_YAW,
        two_robots::INTERVALS,
        two_robots::EPS,
        two_robots::INTERVAL_MARGIN
    );
    for robot in [Robot::A, Robot::B] {
        let points = end_effector_points(robot)?;
        println!(
            "robot {}: panda_link7 origin at s = 0, 0.5, 1: {}",
            robot.label(),
            points
                .iter()
                .map(|p| format!("({:+.3}, {:+.3}, {:+.3})", p[0], p[1], p[2]))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    for o in outcomes.iter().filter(|o| o.variant.use_intervals) {
        println!(
            "free space: T_{} = {:.4} s, T_{} = {:.4} s; {} avoiding {}: minimum clearance {:+.4} m ({})",
            o.variant.priority.label(),
            o.leader.duration,
            o.variant.follower().label(),
            o.follower_free.duration,
            o.variant.follower().label(),
            o.variant.priority.label(),
            o.free_space_min_clearance,
            if o.free_space_min_clearance < 0.0 {
                "collides"
            } else {
                "does not collide"
            }
        );
    }
    println!();
    println!(
        "{:>8} {:>9}  {:<12} {:>8} {:>8} {:>6} {:>9} {:>9} {:>12}",
        "priority",
        "intervals",
        "status",
        "T_A (s)",
        "T_B (s)",
        "iter",
        "solve ms",
        "total ms",
        "clearance m"
    );
    for o in &outcomes {
        let sol = &o.solution;
        println!(
            "{:>8} {:>9}  {:<12} {:>8.4} {:>8.4} {:>6} {:>9.1} {:>9.1} {:>12.5}",
            o.variant.priority.label(),
            yes_no(o.variant.use_intervals),
            format!("{:?}", sol.status),
            o.duration_of(Robot::A),
            o.duration_of(Robot::B),
            sol.iterations,
            1e3 * sol.solve_seconds,
            1e3 * sol.total_seconds,
            sol.min_clearance()
        );
        if !sol.is_certified() {
            println!("    {}", sol.message);
        }
        if std::env::var_os("TOPPATH_VERBOSE").is_some() {
            println!(
                "    T = {:.9} s (free space {:.9} s), start slowdown {}",
                sol.duration, sol.free_space_duration, sol.start_slowdown
            );
            for c in &sol.clearances {
                println!(
                    "    pair {}: {:.5} m at t = {:.4} s, s = {:.4}",
                    c.name, c.min_distance, c.t, c.s
                );
            }
            for r in &sol.rounds {
                println!("    round: {r}");
            }
        }
    }

    std::fs::create_dir_all(&args.out).map_err(|e| format!("cannot create {}: {e}", args.out))?;
    let write = |name: &str, text: String| support::write_output(&args.out, name, text);

    // Clearances vs time, every variant and the free-space motions.
    let all_curves: Vec<Curves> = outcomes.iter().map(curves).collect::<Result<_, _>>()?;
    let mut csv = String::from("priority,intervals,motion,t_s,s");
    for p in PAIRS {
        write!(csv, ",{p}_m").expect("writing to a String");
    }
    csv.push('\n');
    for (o, c) in outcomes.iter().zip(&all_curves) {
        let mut rows = vec![("avoidance", &c.avoid)];
        if o.variant.use_intervals {
            rows.insert(0, ("free_space", &c.free));
        }
        for (motion, curve) in rows {
            for c in curve {
                write!(
                    csv,
                    "{},{},{motion},{:.6},{:.6}",
                    o.variant.priority.label(),
                    yes_no(o.variant.use_intervals),
                    c.t,
                    c.s
                )
                .expect("writing to a String");
                for v in &c.distances {
                    write!(csv, ",{v:.6}").expect("writing to a String");
                }
                csv.push('\n');
            }
        }
    }
    write("two_robots_clearance.csv", csv)?;

    for (o, c) in outcomes
        .iter()
        .zip(&all_curves)
        .filter(|(o, _)| o.variant.use_intervals)
    {
        let (leader, follower) = (o.variant.priority.label(), o.variant.follower().label());
        let mut plot = LinePlot::new(
            &format!(
                "Clearance of robot {follower} to robot {leader} (priority {leader}; drawn up to {PLOT_CLIP} m)"
            ),
            "t (s)",
            "distance (m)",
        )
        .with_reference(two_robots::EPS, "eps");
        for (i, name) in PAIRS.iter().enumerate() {
            let pick = |curve: &[ClearanceSample]| -> Vec<(f64, f64)> {
                curve
                    .iter()
                    .map(|c| (c.t, c.distances[i].min(PLOT_CLIP)))
                    .collect()
            };
            plot = plot
                .with(Series::dashed(
                    &format!("{name}, free space"),
                    pick(&c.free),
                ))
                .with(Series::line(
                    &format!("{name}, with avoidance"),
                    pick(&c.avoid),
                ));
        }
        write(
            &format!("two_robots_clearance_priority_{leader}.svg"),
            plot.to_svg().map_err(|e| e.to_string())?,
        )?;
    }

    let priority_a: Vec<&VariantOutcome> = outcomes
        .iter()
        .filter(|o| o.variant.priority == Robot::A)
        .collect();
    let mut sdot = LinePlot::new("Path speed, priority A", "t (s)", "sdot (1/s)")
        .with(Series::line(
            "A (leader, free space)",
            sdot_curve(&priority_a[0].leader.timing),
        ))
        .with(Series::dashed(
            "B alone (free space)",
            sdot_curve(&priority_a[0].follower_free.timing),
        ));
    for o in &priority_a {
        sdot = sdot.with(Series::line(
            &format!(
                "B avoiding A, intervals {}",
                yes_no(o.variant.use_intervals)
            ),
            sdot_curve(&o.solution.timing),
        ));
    }
    write(
        "two_robots_sdot.svg",
        sdot.to_svg().map_err(|e| e.to_string())?,
    )?;

    if let Some(json_path) = &args.json {
        let variants: Vec<serde_json::Value> = outcomes
            .iter()
            .map(|o| {
                let sol = &o.solution;
                serde_json::json!({
                    "priority": o.variant.priority.label(),
                    "intervals": o.variant.use_intervals,
                    "status": format!("{:?}", sol.status),
                    "certified": sol.is_certified(),
                    "T_A": o.duration_of(Robot::A),
                    "T_B": o.duration_of(Robot::B),
                    "follower_free_space_T": o.follower_free.duration,
                    "free_space_min_clearance": o.free_space_min_clearance,
                    "iterations": sol.iterations,
                    "rounds": sol.rounds.len(),
                    "solve_seconds": sol.solve_seconds,
                    "total_seconds": sol.total_seconds,
                    "min_clearance": sol.min_clearance(),
                    "message": sol.message,
                })
            })
            .collect();
        let summary = serde_json::json!({
            "scenario": "two_robots",
            "N": two_robots::INTERVALS,
            "eps": two_robots::EPS,
            "variants": variants,
        });
        let text = serde_json::to_string_pretty(&summary).map_err(|e| e.to_string())?;
        std::fs::write(json_path, text + "\n")
            .map_err(|e| format!("cannot write {json_path}: {e}"))?;
        println!("wrote {json_path}");
    }
    Ok(if outcomes.iter().all(|o| o.solution.is_certified()) {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
