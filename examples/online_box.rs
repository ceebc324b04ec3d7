//! Online re-planning in closed loop (issue 14; the paper's future work): the box_conveyor robot
//! and path, and a box whose true motion differs from what the robot first believes.
//!
//! `cargo run --release --example online_box -- [--scenario conveyor|stop] [--solver
//! native|ipopt|both] [--budget MS] [--warm-start off|PUSH] [--carry-intervals on|off] [--out DIR]
//! [--json PATH]`
//!
//! `--carry-intervals on` keeps the previous plan's collision intervals where they still apply
//! ([`toppath::replan::intervals`]; off by default, as the re-planner's default).
//!
//! - `conveyor` (default): the box really moves at 0.65 m/s, the first estimate says 0.5 m/s.
//!   It starts at x = 0.05 m, 0.15 m upstream of Table I's start: with Table I's start the
//!   robot waits for the box and a faster box is never in its way (the plan of the first
//!   estimate keeps 0.160 m from it), while from x = 0.05 m the first estimate's plan is the
//!   free-space motion, which passes in front of a 0.5 m/s box and into the true one.
//! - `stop`: the same box stops for 1.5 s with its centre at x = 0.5 m (in the robot's way) and
//!   then moves on.
//!
//! The loop, at 20 Hz (cycle Δ = 50 ms): the box's position is measured with 5 mm Gaussian
//! noise per axis (seeded); a constant-velocity estimator ([`ConstantVelocityEstimator`]:
//! least squares over the last 10 measurements with the prior velocity 0.5 m/s, σ_v = 0.1 m/s)
//! predicts its motion, and the box is grown by 3 σ of the predicted position at the current
//! plan's arrival (at least 0.5 s ahead; [`Estimate::margin`]); the robot re-plans from the
//! state its current plan has at the next cycle, under a budget of 25 ms, and the new plan
//! takes over then. The executed motion is the concatenation. Plan once: the plan of the first
//! estimate, executed as it is.
//!
//! Prints one line per cycle (time, s, ṡ, estimated speed, margin, status, iterations, solve
//! ms) and the clearances to the true box on a 1 kHz grid; writes `DIR/online_box_<scenario>.csv`
//! (the executed motion at 1 kHz) and `DIR/online_box_<scenario>.svg` (s(t) of every plan over
//! each other, the clearance to the true box over time, the solve time per cycle); `--json`
//! writes `cycles` (each with `t`, `status`, `solve_ms`, `iterations`, ...), `executed_T`,
//! `min_clearance_true`, `plan_once_min_clearance_true` and the model's figures.
//!
//! Exit code 0 when every cycle ended Replanned or Stopping, the robot reached s = 1 and the
//! executed motion kept `ε − 1e-4` m from the true box at every 1 kHz sample; 1 otherwise; 2 on
//! an error.

use std::fmt::Write as _;
use std::process::ExitCode;

use nalgebra::{Matrix3, Vector3};
use toppath::collision::{ClearanceEvaluator, CollisionBackend, CollisionScene};
use toppath::experiments::box_conveyor;
use toppath::geometry::Motion;
use toppath::path::JointLine;
use toppath::plot::{grid_of_plots, LinePlot, Series};
use toppath::replan::{
    ConstantVelocityEstimator, Estimate, ExecutedState, Plan, ReplanSettings, ReplanStatus,
    Replanner,
};
use toppath::robot::RobotModel;
use toppath::spatial::Pose;
use toppath::topp::{write_csv_states, Limits, MotionEvaluator, PathState};

#[path = "support/mod.rs"]
mod support;

/// Re-plan cycle (s): 20 Hz measurements and re-plans.
const CYCLE: f64 = 0.05;
/// Standard deviation of a position measurement per axis (m).
const NOISE_STD: f64 = 0.005;
/// The true speed of the conveyor (m/s, along +x).
const TRUE_SPEED: f64 = 0.65;
/// The first estimate of its speed (m/s): the prior of the estimator.
const PRIOR_SPEED: f64 = 0.5;
/// Standard deviation of the prior speed along the conveyor (m/s): the first estimate is 0.15
/// m/s off, 1.5 σ.
const PRIOR_STD: f64 = 0.1;
/// Standard deviation of the prior speed across the conveyor (m/s, y and z): the box rides on
/// it.
const PRIOR_STD_ACROSS: f64 = 0.01;
/// Measurements in the estimator's window.
const WINDOW: usize = 10;
/// Standard deviations of the growth of the predicted box.
const SIGMAS: f64 = 3.0;
/// The prediction horizon of the margin (s): the 3 σ of the predicted position this far ahead
/// (or at the current plan's arrival, when that is sooner), at least [`MIN_HORIZON`]. Beyond it
/// the plan is certified against a prediction trusted less than 3 σ; it is re-planned every
/// cycle long before then (a longer horizon grows the box so much while the speed is still
/// uncertain, 0.74 m at 2.4 s, that even waiting at s = 0 is unsafe).
const HORIZON: f64 = 1.0;
/// The shortest prediction horizon of the margin (s).
const MIN_HORIZON: f64 = 0.5;
/// Wall-time budget of one re-plan (s) by default (`--budget MS`), below the cycle: the
/// collision solve stops at its first iteration after it, and the work after the solve
/// (certification, or the stop's checks) comes on top.
const BUDGET: f64 = 0.025;
/// Where the box is at t = 0 (m).
const BOX_START: [f64; 3] = [0.05, 0.15, 0.3];
/// `stop`: where the box stops (x, m) and for how long (s).
const STOP_X: f64 = 0.5;
const STOP_SECONDS: f64 = 1.5;
/// The loop gives up after this many cycles (10 s).
const MAX_CYCLES: usize = 200;
/// Seed of the measurement noise.
const SEED: u64 = 2013;

struct Args {
    scenario: String,
    budget: f64,
    /// The solvers to run, by name (`--solver both`: native, then Ipopt).
    backends: Vec<(String, CollisionBackend)>,
    /// [`ReplanSettings::carry_intervals`].
    carry_intervals: bool,
    out: String,
    json: Option<String>,
}

fn parse_args() -> Result<Args, String> {
    let usage = "online_box [--scenario conveyor|stop] [--solver native|ipopt|both] [--budget MS] \
                 [--warm-start off|PUSH] [--carry-intervals on|off] [--out DIR] [--json PATH]";
    let [scenario, solver, budget, warm, carry, out, json] = support::parse_flags(
        usage,
        &[
            "--scenario",
            "--solver",
            "--budget",
            "--warm-start",
            "--carry-intervals",
            "--out",
            "--json",
        ],
    )?
    .try_into()
    .expect("one value per flag");
    let budget = match budget {
        None => BUDGET,
        Some(ms) => {
            let ms: f64 = support::parse_value("--budget", &ms, "a time in ms")?;
            if ms.is_nan() || ms <= 0.0 {
                return Err(format!("--budget: {ms} ms must be > 0 (inf for none)"));
            }
            1e-3 * ms
        }
    };
    let scenario = scenario.unwrap_or_else(|| "conveyor".to_string());
    if scenario != "conveyor" && scenario != "stop" {
        return Err(format!("--scenario: '{scenario}' is not conveyor or stop"));
    }
    // The re-planner's default: the native solver (then Ipopt) warm-started from the previous
    // solve's multipliers; `--warm-start off` or another push changes it.
    let mut native = (
        "native".to_string(),
        ReplanSettings::default().collision.backend,
    );
    if let (Some(push), CollisionBackend::NativeThenIpopt(options, _)) = (warm, &mut native.1) {
        if push == "off" {
            options.warm_start = false;
        } else {
            options.warm_start_push =
                support::parse_value("--warm-start", &push, "off or a relative push")?;
        }
    }
    let ipopt = ("ipopt".to_string(), CollisionBackend::ipopt());
    let backends = match solver.as_deref().unwrap_or("native") {
        "native" => vec![native],
        "ipopt" => vec![ipopt],
        "both" => vec![native, ipopt],
        other => return Err(format!("--solver: '{other}' is not native, ipopt or both")),
    };
    let carry_intervals = match carry.as_deref() {
        None | Some("off") => false,
        Some("on") => true,
        Some(other) => return Err(format!("--carry-intervals: '{other}' is not on or off")),
    };
    Ok(Args {
        scenario,
        budget,
        backends,
        carry_intervals,
        out: out.unwrap_or_else(|| "out".to_string()),
        json,
    })
}

fn main() -> ExitCode {
    support::main_with(run)
}

/// The true motion of the box.
fn true_motion(scenario: &str) -> Result<Motion, String> {
    let start = Vector3::from(BOX_START);
    let velocity = Vector3::new(TRUE_SPEED, 0.0, 0.0);
    let motion = if scenario == "stop" {
        let t_stop = (STOP_X - start.x) / TRUE_SPEED;
        let at_stop = start + velocity * t_stop;
        let t_go = t_stop + STOP_SECONDS;
        let t_end = t_go + 10.0;
        Motion::waypoints(
            vec![0.0, t_stop, t_go, t_end],
            vec![
                Pose::from_translation(start),
                Pose::from_translation(at_stop),
                Pose::from_translation(at_stop),
                Pose::from_translation(at_stop + velocity * 10.0),
            ],
        )
    } else {
        Motion::constant_velocity(Pose::from_translation(start), velocity, Vector3::zeros())
    };
    motion.map_err(|e| e.to_string())
}

/// Seeded Gaussian noise: splitmix64 and Box–Muller (a few lines; no crate for the example).
struct Noise(u64);

impl Noise {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    fn gaussian(&mut self, std: f64) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        std * (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }

    fn vector(&mut self, std: f64) -> Vector3<f64> {
        Vector3::new(self.gaussian(std), self.gaussian(std), self.gaussian(std))
    }
}

/// `(t, s)` of `state_at` every 10 ms (at least 2 samples) from `from` to `end` (s).
fn path_position(from: f64, end: f64, state_at: &dyn Fn(f64) -> PathState) -> Vec<Point> {
    let samples = ((end - from) / 0.01).ceil().max(1.0) as usize;
    (0..=samples)
        .map(|j| {
            let t = from + (end - from) * j as f64 / samples as f64;
            (t, state_at(t).s)
        })
        .collect()
}

/// A point of a line plot `(t, value)`.
type Point = (f64, f64);

/// One re-plan cycle, for the table and the JSON.
#[derive(serde::Serialize)]
struct Cycle {
    /// When the cycle runs (s); its plan takes over at `t + CYCLE`.
    t: f64,
    /// The state the plan starts from.
    s: f64,
    sdot: f64,
    estimate_speed: f64,
    margin: f64,
    status: String,
    iterations: usize,
    solve_ms: f64,
}

/// The executed motion: each plan from the time it takes over.
struct Executed {
    pieces: Vec<(f64, Plan)>,
}

impl Executed {
    fn state_at(&self, t: f64) -> PathState {
        let i = self.pieces.partition_point(|(from, _)| *from <= t).max(1) - 1;
        self.pieces[i].1.state_at(t)
    }

    fn end_time(&self) -> f64 {
        self.pieces.last().map_or(0.0, |(_, plan)| plan.end_time())
    }
}

/// The predicted scene of an estimate, grown by its margin until `horizon_end` (s).
fn predicted(
    scene: &CollisionScene,
    estimate: &Estimate,
    from: f64,
    horizon_end: f64,
) -> Result<(CollisionScene, f64), String> {
    let until = horizon_end.clamp(from + MIN_HORIZON, from + HORIZON);
    let margin = estimate.margin(from, until, SIGMAS);
    // A box whose speed the estimate cannot tell from 0 is predicted at rest where it is.
    let motion = if estimate.at_rest(SIGMAS) {
        Motion::Static(Pose::from_translation(estimate.position_at(from)))
    } else {
        estimate
            .motion(Matrix3::identity())
            .map_err(|e| e.to_string())?
    };
    let scene = scene
        .with_obstacle_estimate(0, motion, margin)
        .map_err(|e| e.to_string())?;
    Ok((scene, margin))
}

/// Tube–true-box distance (m) at 1 kHz along `state_at` from 0 to `end`.
fn true_clearance(
    model: &RobotModel,
    path: &JointLine,
    truth: &CollisionScene,
    end: f64,
    state_at: &dyn Fn(f64) -> PathState,
) -> Result<Vec<(f64, f64)>, String> {
    let mut evaluator = ClearanceEvaluator::new(model, path, truth);
    let samples = (end * 1000.0).ceil() as usize;
    (0..=samples)
        .map(|i| {
            let t = (i as f64 * 1e-3).min(end);
            let state = state_at(t);
            evaluator.place_at(state.s).map_err(|e| e.to_string())?;
            Ok((t, evaluator.pair_distance(0, t)))
        })
        .collect()
}

/// The robot, its path and limits, the scene of the tube and the box, and the box's truth.
struct Setup {
    model: RobotModel,
    path: JointLine,
    limits: Limits,
    base_scene: CollisionScene,
    truth_motion: Motion,
    truth: CollisionScene,
}

/// One closed-loop run: its cycles, the executed motion and the plan of the first estimate.
struct Run {
    cycles: Vec<Cycle>,
    executed: Executed,
    once: Plan,
    all_replanned_or_stopping: bool,
}

/// The closed loop with `backend` under `budget` (s), carrying the intervals or not.
fn simulate(
    setup: &Setup,
    backend: &CollisionBackend,
    (budget, carry_intervals): (f64, bool),
    verbose: bool,
) -> Result<Run, String> {
    let mut settings = ReplanSettings {
        budget_seconds: budget,
        carry_intervals,
        ..ReplanSettings::default()
    };
    settings.collision.backend = backend.clone();
    let replanner = Replanner::new(&setup.model, &setup.path, &setup.limits, settings)
        .map_err(|e| e.to_string())?;
    let mut estimator = ConstantVelocityEstimator::new(
        WINDOW,
        NOISE_STD,
        Vector3::new(PRIOR_SPEED, 0.0, 0.0),
        Vector3::new(PRIOR_STD, PRIOR_STD_ACROSS, PRIOR_STD_ACROSS),
    )
    .map_err(|e| e.to_string())?;
    let mut noise = Noise(SEED);
    let measure = |t: f64, noise: &mut Noise| {
        setup.truth_motion.pose_at(t).translation + noise.vector(NOISE_STD)
    };
    let base_scene = &setup.base_scene;

    // The first plan, from the first measurement, before the robot starts.
    estimator
        .add_measurement(0.0, measure(0.0, &mut noise))
        .map_err(|e| e.to_string())?;
    let first = estimator.estimate().expect("one measurement");
    let start = ExecutedState::at_rest(0.0, 0.0);
    // Plan once: the first estimate taken as exact (no margin).
    let exact = Estimate {
        covariance: [nalgebra::Matrix2::zeros(); 3],
        ..first
    };
    let (once_scene, _) = predicted(base_scene, &exact, 0.0, 0.0)?;
    let once = replanner
        .replan(start, &once_scene, None)
        .map_err(|e| e.to_string())?;
    let (scene, margin) = predicted(base_scene, &first, 0.0, once.end_time())?;
    let plan = replanner
        .replan(start, &scene, None)
        .map_err(|e| e.to_string())?;
    let mut cycles = vec![cycle_of(-CYCLE, &start, &first, margin, &plan)];
    let mut executed = Executed {
        pieces: vec![(0.0, plan)],
    };
    if verbose {
        println!(
            "{:>6} {:>6} {:>7} {:>8} {:>8}  {:<10} {:>5} {:>8}",
            "t [s]", "s", "sdot", "v [m/s]", "grow [m]", "status", "iter", "solve ms"
        );
        print_cycle(&cycles[0]);
    }
    let mut all_replanned_or_stopping = cycles[0].status != "Unsafe";
    for c in 0..MAX_CYCLES {
        let t = c as f64 * CYCLE;
        if c > 0 {
            estimator
                .add_measurement(t, measure(t, &mut noise))
                .map_err(|e| e.to_string())?;
        }
        let current = &executed.pieces.last().expect("a plan").1;
        let t_next = t + CYCLE;
        let next = current.state_at(t_next);
        if next.s >= 1.0 {
            break;
        }
        let state = ExecutedState::from(next);
        let estimate = estimator.estimate().expect("measurements");
        let (scene, margin) = predicted(base_scene, &estimate, t_next, current.end_time())?;
        let plan = replanner
            .replan(state, &scene, Some(current))
            .map_err(|e| e.to_string())?;
        let cycle = cycle_of(t, &state, &estimate, margin, &plan);
        if verbose {
            print_cycle(&cycle);
        }
        cycles.push(cycle);
        if let ReplanStatus::Unsafe(report) = &plan.status {
            // No motion is handed out: the controller keeps the current plan (and would
            // raise an alarm).
            println!("  unsafe: {report:?}");
            all_replanned_or_stopping = false;
            continue;
        }
        executed.pieces.push((t_next, plan));
    }
    Ok(Run {
        cycles,
        executed,
        once,
        all_replanned_or_stopping,
    })
}

/// The figures of a run that the summary, the JSON and the exit code need.
struct Summary {
    executed_t: f64,
    reached_end: bool,
    clearance: Vec<Point>,
    once_clearance: Vec<Point>,
    min_true: f64,
    once_min_true: f64,
    median_ms: f64,
    max_ms: f64,
    iterations: usize,
}

fn summarise(setup: &Setup, run: &Run) -> Result<Summary, String> {
    let (executed, once) = (&run.executed, &run.once);
    let executed_t = executed.end_time();
    let reached_end = executed.state_at(executed_t + 1.0).s >= 1.0;
    let (model, path, truth) = (&setup.model, &setup.path, &setup.truth);
    let clearance = true_clearance(model, path, truth, executed_t, &|t| executed.state_at(t))?;
    let once_clearance =
        true_clearance(model, path, truth, once.end_time(), &|t| once.state_at(t))?;
    let min_of = |points: &[Point]| points.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    let solve_ms: Vec<f64> = run.cycles.iter().map(|c| c.solve_ms).collect();
    Ok(Summary {
        executed_t,
        reached_end,
        min_true: min_of(&clearance),
        once_min_true: min_of(&once_clearance),
        clearance,
        once_clearance,
        median_ms: support::median(solve_ms.clone()),
        max_ms: solve_ms.iter().copied().fold(0.0, f64::max),
        iterations: run.cycles.iter().map(|c| c.iterations).sum(),
    })
}

fn run() -> Result<ExitCode, String> {
    let args = parse_args()?;
    let model = box_conveyor::robot().map_err(|e| e.to_string())?;
    let base_scene = box_conveyor::scene(&model).map_err(|e| e.to_string())?;
    let truth_motion = true_motion(&args.scenario)?;
    let truth = base_scene
        .with_obstacle_estimate(0, truth_motion.clone(), 0.0)
        .map_err(|e| e.to_string())?;
    let setup = Setup {
        limits: box_conveyor::limits(&model),
        path: box_conveyor::path(),
        model,
        base_scene,
        truth_motion,
        truth,
    };
    let eps = box_conveyor::EPS;
    let mut runs = Vec::new();
    for (name, backend) in &args.backends {
        let options = (args.budget, args.carry_intervals);
        let run = simulate(&setup, backend, options, args.backends.len() == 1)?;
        let summary = summarise(&setup, &run)?;
        runs.push((name.clone(), run, summary));
    }
    println!(
        "\n{:<7} {:>6} {:>9} {:>8} {:>10} {:>11} {:>9} {:>16}",
        "solver", "cycles", "Stopping", "Unsafe", "median ms", "max ms", "iter", "T, min dist [m]"
    );
    for (name, run, summary) in &runs {
        let count = |status: &str| run.cycles.iter().filter(|c| c.status == status).count();
        println!(
            "{name:<7} {:>6} {:>9} {:>8} {:>10.2} {:>11.2} {:>9} {:>7.4}, {:.4}",
            run.cycles.len(),
            count("Stopping"),
            count("Unsafe"),
            summary.median_ms,
            summary.max_ms,
            summary.iterations,
            summary.executed_t,
            summary.min_true
        );
    }
    let (name, run, summary) = &runs[0];
    println!(
        "executed ({name}): T = {:.4} s, reaches s = 1: {}, smallest distance to the true box \
         {:.4} m (eps = {eps} m)",
        summary.executed_t, summary.reached_end, summary.min_true
    );
    println!(
        "plan once (first estimate {PRIOR_SPEED} m/s taken as exact): T = {:.4} s, smallest \
         distance to the true box {:.4} m{}",
        run.once.end_time(),
        summary.once_min_true,
        if summary.once_min_true < eps - 1e-4 {
            " (collides)"
        } else {
            ""
        }
    );
    let all_good = runs.iter().all(|(_, run, summary)| {
        run.all_replanned_or_stopping && summary.reached_end && summary.min_true >= eps - 1e-4
    });

    std::fs::create_dir_all(&args.out).map_err(|e| format!("cannot create {}: {e}", args.out))?;
    let file = format!("online_box_{}", args.scenario);
    write_executed_csv(&setup.model, &setup.path, &run.executed, &args.out, &file)?;
    let svg = picture(
        (&run.executed, &run.once),
        (&summary.clearance, &summary.once_clearance),
        &run.cycles,
        eps,
        args.budget,
    )?;
    support::write_output(&args.out, &format!("{file}.svg"), svg)?;
    if let Some(json) = &args.json {
        let solvers: Vec<_> = runs
            .iter()
            .map(|(name, run, summary)| {
                serde_json::json!({
                    "solver": name,
                    "cycles": run.cycles,
                    "solve_ms_median": summary.median_ms,
                    "solve_ms_max": summary.max_ms,
                    "executed_T": summary.executed_t,
                    "reached_end": summary.reached_end,
                    "min_clearance_true": summary.min_true,
                })
            })
            .collect();
        let value = serde_json::json!({
            "scenario": args.scenario,
            "solver": name,
            "cycle_s": CYCLE,
            "budget_s": args.budget,
            "model": {
                "true_speed": TRUE_SPEED,
                "prior_speed": PRIOR_SPEED,
                "prior_speed_std": PRIOR_STD,
                "prior_speed_std_across": PRIOR_STD_ACROSS,
                "noise_std": NOISE_STD,
                "window": WINDOW,
                "sigmas": SIGMAS,
                "horizon_s": HORIZON,
            },
            "cycles": run.cycles,
            "solve_ms_median": summary.median_ms,
            "solve_ms_max": summary.max_ms,
            "executed_T": summary.executed_t,
            "reached_end": summary.reached_end,
            "eps": eps,
            "min_clearance_true": summary.min_true,
            "plan_once_T": run.once.end_time(),
            "plan_once_min_clearance_true": summary.once_min_true,
            "solvers": solvers,
        });
        let text = serde_json::to_string_pretty(&value).map_err(|e| e.to_string())?;
        std::fs::write(json, text).map_err(|e| format!("cannot write {json}: {e}"))?;
        println!("wrote {json}");
    }
    Ok(if all_good {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn cycle_of(t: f64, state: &ExecutedState, estimate: &Estimate, margin: f64, plan: &Plan) -> Cycle {
    Cycle {
        t,
        s: state.s,
        sdot: state.sdot,
        estimate_speed: estimate.velocity.norm(),
        margin,
        status: match plan.status {
            ReplanStatus::Replanned => "Replanned",
            ReplanStatus::Stopping => "Stopping",
            ReplanStatus::Unsafe(_) => "Unsafe",
        }
        .to_string(),
        iterations: plan.iterations,
        solve_ms: 1e3 * plan.seconds,
    }
}

fn print_cycle(c: &Cycle) {
    println!(
        "{:>6.2} {:>6.4} {:>7.4} {:>8.4} {:>8.4}  {:<10} {:>5} {:>8.2}",
        c.t + CYCLE,
        c.s,
        c.sdot,
        c.estimate_speed,
        c.margin,
        c.status,
        c.iterations,
        c.solve_ms
    );
}

/// The executed motion at 1 kHz as the trajectory CSV of the crate.
fn write_executed_csv(
    model: &RobotModel,
    path: &JointLine,
    executed: &Executed,
    dir: &str,
    name: &str,
) -> Result<(), String> {
    let mut evaluator = MotionEvaluator::new(model, path);
    let end = executed.end_time();
    let states = (0..=(end * 1000.0).ceil() as usize)
        .map(|i| evaluator.joint_state(executed.state_at((i as f64 * 1e-3).min(end))))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| e.to_string())?;
    let mut text = Vec::new();
    write_csv_states(&mut text, model, &states).map_err(|e| e.to_string())?;
    let text = String::from_utf8(text).map_err(|e| e.to_string())?;
    support::write_output(dir, &format!("{name}.csv"), text)
}

/// s(t) of every plan, the clearances to the true box, the solve time per cycle.
fn picture(
    (executed, once): (&Executed, &Plan),
    (clearance, once_clearance): (&[Point], &[Point]),
    cycles: &[Cycle],
    eps: f64,
    budget: f64,
) -> Result<String, String> {
    let mut plans = LinePlot::new("Path position of every plan", "t [s]", "s");
    for (i, (from, plan)) in executed.pieces.iter().enumerate() {
        let name = if i == 0 {
            "plans (each from its take-over)"
        } else {
            ""
        };
        let points = path_position(*from, plan.end_time(), &|t| plan.state_at(t));
        plans = plans.with(Series::dashed(name, points));
    }
    let executed_points = path_position(0.0, executed.end_time(), &|t| executed.state_at(t));
    let once_points = path_position(0.0, once.end_time(), &|t| once.state_at(t));
    plans = plans
        .with(Series::line("executed", executed_points))
        .with(Series::line("plan once", once_points));
    let distances = LinePlot::new("Distance to the true box", "t [s]", "distance [m]")
        .with(Series::line("executed", clearance.to_vec()))
        .with(Series::line("plan once", once_clearance.to_vec()))
        .with_reference(eps, "eps");
    let mut solves =
        LinePlot::new("Re-plan time per cycle", "t [s]", "solve [ms]").with(Series::line(
            "solve time",
            cycles.iter().map(|c| (c.t + CYCLE, c.solve_ms)).collect(),
        ));
    if budget.is_finite() {
        solves = solves.with_reference(1e3 * budget, "budget");
    }
    let mut text = String::new();
    let svg = grid_of_plots(&[plans, distances, solves], 1, 1.0).map_err(|e| e.to_string())?;
    write!(text, "{svg}").map_err(|e| e.to_string())?;
    Ok(text)
}
