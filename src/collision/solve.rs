//! Algorithm I: free-space solve, collision intervals, collision solve from a collision-free
//! timing, and certification on a fine time grid with local tightening until certified.
//!
//! Size: over 600 lines because Algorithm I's steps (start search, interval search, rounds,
//! tightening, ending) still live together here; issue 12 ("one forward pipeline") splits them
//! into named step modules, and this file is left whole until then so that the split is one
//! reviewed change rather than two.

use std::collections::HashMap;

use crate::spatial::Pose;
use crate::topp::{LoweredLimits, PathSamples};
use std::sync::Arc;
use std::time::Instant;

use crate::algorithm::RobotData;
use crate::geometry::{distance, separating_duals_placed};
use crate::nlp::{NlpSolver, NoMonitor, SolveMonitor, SolveStatus, StartPoint};
use crate::path::{GeometricPath, PathPoint};
use crate::robot::RobotModel;
use crate::solvers::ipopt::{IpoptOptions, IpoptSolver, MuStrategy, OptionValue};
use crate::topp::{
    check_admissible, check_times, check_trajectory, lower_limits, sample_path,
    solve_free_space_by, CheckReport, CheckSettings, FreeSpaceBackend, FreeSpaceSettings, Grid,
    GridSpec, Limits, Timing,
};

use super::at_rest::split_at_rest;
use super::clearance::{scan_clearance, ClearanceEvaluator, ClearanceScan, PairClearance};
use super::error::CollisionError;
use super::scene::CollisionScene;
use super::transcription::{
    build_collision_nlp, ActiveConstraint, CollisionProblemData, InteriorPoint,
};
use super::work::{WorkEstimate, WorkLimit};

/// Settings of the collision-avoidance problem. Every field documents its default.
#[derive(Debug, Clone, PartialEq)]
pub struct CollisionSettings {
    /// The grid. Default 50 uniform intervals.
    pub grid: GridSpec,
    /// Weight `γ_t` of the cumulative time. Default 0.
    pub gamma_t: f64,
    /// Weight `γ_E` of the energy. Default 0.
    pub gamma_e: f64,
    /// Path speed at `s = 0` and `s = 1` (1/s). Default 0 (rest to rest).
    pub start_speed: f64,
    /// See `start_speed`.
    pub end_speed: f64,
    /// Use collision intervals (Algorithm I); `false` constrains every pair at every node.
    /// Default `true`.
    pub use_intervals: bool,
    /// Coarse grid of the interval search (intervals in `s`). Default 10.
    pub coarse_intervals: usize,
    /// A pair is critical at a coarse `s` where the robot body there comes closer than
    /// `ε + margin` (m) to the obstacle at any time the motion may pass `s`: between the
    /// free-space and the collision-free start timings, widened by a tenth of the start
    /// duration. Default 0.05 (two_robots: 88 of 204 (pair, node)s constrained instead of 124
    /// with 0.1, and fewer iterations than constraining every node for both priorities; a
    /// pair that comes closer elsewhere is added by certification).
    pub interval_margin: f64,
    /// Certification tolerance: a motion is certified when every pair keeps `ε − tolerance`
    /// (m) on the fine time grid. Default 1e-4.
    pub clearance_tolerance: f64,
    /// Largest relative limit violation accepted by the limit checker. Default 1e-4.
    pub limit_tolerance: f64,
    /// The fine time grid of certification and limit checks. Default 1 kHz, 10 per interval.
    pub check: CheckSettings,
    /// Largest number of solve–certify rounds. Default 8.
    pub max_rounds: usize,
    /// The timing the first collision solve starts from. Default
    /// [`CollisionStart::ClearedFreeSpace`].
    pub start: CollisionStart,
    /// The solver of the free-space step (problem (5) on the same grid and limits), whose
    /// timing gives the collision intervals and the collision-free start. Default
    /// [`FreeSpaceBackend::Reachability`] (the native solver: same `T` as Ipopt to 1e-10 on
    /// these grids, 0.02 ms instead of 8 ms at N = 50, `BENCHMARKS.md`); the free-space Ipopt
    /// options are [`crate::topp::FreeSpaceSettings::default_ipopt`].
    pub free_space: FreeSpaceBackend,
    /// Ipopt options of the collision solve. Default [`CollisionSettings::default_ipopt`].
    pub ipopt: IpoptOptions,
    /// The most work a collision solve may take: a problem estimated above it is refused
    /// before it is built ([`WorkEstimate`], [`CollisionError::TooMuchWork`]). Default
    /// [`WorkLimit::default`] (600 s, 4 GiB).
    pub work_limit: WorkLimit,
}

impl CollisionSettings {
    /// Ipopt options for problem (13): `tol = 1e-8`, `bound_relax_factor = 0` (b, e ≥ 0 kept
    /// exactly; DESIGN.md §4), adaptive barrier, 1000 iterations at most, and MUMPS without
    /// its own scaling or unneeded refinement ([`IpoptOptions::with_lean_mumps`]), but with its
    /// deterministic ordering: SCOTCH's ([`IpoptOptions::with_nested_dissection`]) would be
    /// about 1.7x faster per iteration here but makes iterates and iteration counts depend on
    /// the run. `mu_min = 1e-9`, a tenth of `tol`, instead of Ipopt's 1e-11: the adaptive
    /// barrier update otherwise drops to 1e-11 while the dual infeasibility of the degenerate
    /// dual variables still stalls near 1e-3 (box_conveyor `γ_t = 1`: 82 → 66 iterations;
    /// two_robots with intervals 74 / 69 → 70 / 68 for the two priorities).
    pub fn default_ipopt() -> IpoptOptions {
        IpoptOptions {
            tolerance: 1e-8,
            bound_relax_factor: 0.0,
            mu_strategy: MuStrategy::Adaptive,
            max_iterations: 1000,
            ..IpoptOptions::default()
        }
        .with_lean_mumps()
        .with_option("mu_min", OptionValue::Num(1e-9))
    }
}

impl Default for CollisionSettings {
    fn default() -> Self {
        Self {
            grid: GridSpec::Uniform(50),
            gamma_t: 0.0,
            gamma_e: 0.0,
            start_speed: 0.0,
            end_speed: 0.0,
            use_intervals: true,
            coarse_intervals: 10,
            interval_margin: 0.05,
            clearance_tolerance: 1e-4,
            limit_tolerance: 1e-4,
            check: CheckSettings::default(),
            max_rounds: 8,
            start: CollisionStart::ClearedFreeSpace,
            free_space: FreeSpaceBackend::Reachability,
            ipopt: Self::default_ipopt(),
            work_limit: WorkLimit::default(),
        }
    }
}

/// The start of the first collision solve.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum CollisionStart {
    /// The free-space timing slowed down uniformly (bisected to within 5 %) until the fine
    /// check finds every pair clear: a collision-free, dual-feasible start (Algorithm I).
    ClearedFreeSpace,
    /// A cold start at this constant path speed `ṡ` (1/s), capped by the speed bounds, with
    /// the boundary speeds kept; as in the paper's box experiment (`b = 0.78`). Duals start
    /// from a separating plane where the pair is apart at that timing, at zero elsewhere.
    ConstantSpeed(f64),
}

/// How a collision solve ended.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub enum CollisionStatus {
    /// The solver converged and the fine check certifies every clearance and limit.
    Certified,
    /// The solver failed in a round (its status is attached).
    SolverFailed(SolveStatus),
    /// The rounds ran out before the fine check certified the motion.
    NotCertified,
    /// No timing keeps a pair apart: an obstacle at rest comes closer than `ε` to the path.
    CannotBeAvoided,
}

/// One solve–certify round.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RoundReport {
    /// Ipopt status.
    pub status: SolveStatus,
    /// Iterations.
    pub iterations: usize,
    /// Solve wall time (s).
    pub solve_seconds: f64,
    /// Number of constrained (pair, node) and (pair, interior point) combinations.
    pub active_constraints: usize,
    /// Smallest margin `distance − ε` on the fine grid after the round (m).
    pub worst_margin: f64,
}

impl std::fmt::Display for RoundReport {
    /// One line: status, iterations, solve time, constraints and the worst margin.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{:?}, {} iterations, {:.1} ms, {} constrained (pair, point)s, worst margin {:+.2e} m",
            self.status,
            self.iterations,
            1e3 * self.solve_seconds,
            self.active_constraints,
            self.worst_margin
        )
    }
}

/// The result of [`solve_collision`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CollisionSolution {
    /// How it ended.
    pub status: CollisionStatus,
    /// What is missing when not certified (pair, where, by how much), empty otherwise.
    pub message: String,
    /// Motion time `T` (s).
    pub duration: f64,
    /// Energy `Σ_k Σ_i (τ_ik / τ_max,i)² Δt_k` at the interval midpoints (s).
    pub energy: f64,
    /// The timing (grid values).
    pub timing: Timing,
    /// Free-space time `T` of the same grid and limits (s).
    pub free_space_duration: f64,
    /// Iterations over all rounds (collision solves only).
    pub iterations: usize,
    /// Iterations of the free-space solve (0 with the native default, which does not iterate).
    pub free_space_iterations: usize,
    /// Wall time of the collision solves (s).
    pub solve_seconds: f64,
    /// Wall time of everything (s).
    pub total_seconds: f64,
    /// Per round.
    pub rounds: Vec<RoundReport>,
    /// Smallest clearance of each pair on the fine grid, and where.
    pub clearances: Vec<PairClearance>,
    /// The limit check of the final motion.
    pub check: CheckReport,
    /// Slowdown factor of the collision-free start timing (1 = the free-space timing, also
    /// when every obstacle is at rest and no collision solve ran; NaN when no solve ran for
    /// another reason, or for a cold start).
    pub start_slowdown: f64,
    /// Per pair: where the interval search found it critical, i.e. where the first round
    /// constrained it ([`collision_ranges`]; `[(0, 1)]` for every moving pair without
    /// intervals; no range for a pair at rest, [`CriticalRanges::at_rest`]; empty when the
    /// search did not run).
    pub intervals: Vec<CriticalRanges>,
}

impl CollisionSolution {
    /// `true` only when certified: the solver succeeded and every clearance and limit holds on
    /// the fine grid.
    pub fn is_certified(&self) -> bool {
        self.status == CollisionStatus::Certified
    }

    /// The smallest clearance over all pairs (m).
    pub fn min_clearance(&self) -> f64 {
        self.clearances
            .iter()
            .map(|c| c.min_distance)
            .fold(f64::INFINITY, f64::min)
    }
}

/// Solves problem (13) with Ipopt by Algorithm I (see [`solve_collision_with`]).
pub fn solve_collision(
    model: &RobotModel,
    path: &dyn GeometricPath,
    limits: &Limits,
    scene: &CollisionScene,
    settings: &CollisionSettings,
) -> Result<CollisionSolution, CollisionError> {
    let solver = IpoptSolver::new(settings.ipopt.clone())?;
    solve_collision_with(
        &solver,
        model,
        path,
        limits,
        scene,
        settings,
        &mut NoMonitor,
    )
}

/// The time-scaled copy of `timing`: `b / α²` (the same path `α` times slower).
fn slowed(grid: &Grid, timing: &Timing, factor: f64) -> Result<Timing, CollisionError> {
    let b: Vec<f64> = timing.b.iter().map(|b| b / (factor * factor)).collect();
    Ok(Timing::new(grid, &b)?)
}

/// Algorithm I with any solver.
pub fn solve_collision_with(
    solver: &dyn NlpSolver,
    model: &RobotModel,
    path: &dyn GeometricPath,
    limits: &Limits,
    scene: &CollisionScene,
    settings: &CollisionSettings,
    monitor: &mut dyn SolveMonitor,
) -> Result<CollisionSolution, CollisionError> {
    let started = Instant::now();
    scene.validate(model)?;
    validate(settings)?;
    let grid = match &settings.grid {
        GridSpec::Uniform(n) => Grid::uniform(*n)?,
        GridSpec::Nodes(nodes) => Grid::from_nodes(nodes.clone())?,
    };
    let n = grid.intervals();
    // Up front: a problem (13) out of reach is refused before anything is solved.
    WorkEstimate::of(scene, n, model.dof())
        .check(&settings.work_limit, settings.ipopt.max_iterations)?;

    // 1. Free-space solve on the same grid.
    let fs_settings = FreeSpaceSettings {
        grid: settings.grid.clone(),
        start_speed: settings.start_speed,
        end_speed: settings.end_speed,
        check: settings.check,
        tolerance: settings.limit_tolerance,
        ..FreeSpaceSettings::default()
    };
    let free = solve_free_space_by(&settings.free_space, model, path, limits, &fs_settings)?;
    if !free.status.is_success() {
        return Err(CollisionError::InvalidSetting {
            field: "limits".to_string(),
            reason: format!(
                "the free-space problem itself was not solved ({:?})",
                free.status
            ),
        });
    }
    // Pairs whose obstacle is at rest: decided here, on a fine grid in s, once; they never
    // enter the NLP.
    let split = split_at_rest(
        model,
        path,
        scene,
        &grid,
        &settings.check,
        settings.clearance_tolerance,
    )?;
    if let Some((i, c)) = split.unavoidable {
        let p = &scene.pairs[i];
        return Ok(cannot_be_avoided(
            &free,
            &p.name,
            c.s,
            c.min_distance,
            p.eps,
            started,
        ));
    }
    let full_scene = scene;
    let scene = &split.moving_scene;
    let ending_with = |start_slowdown: f64, intervals: Vec<CriticalRanges>| Ending {
        model,
        path,
        limits,
        scene: full_scene,
        settings,
        free: &free,
        start_slowdown,
        intervals: split.full_ranges(intervals),
        started,
    };
    // The free-space motion is the answer when it keeps every clearance: every obstacle is at
    // rest (and clear), or the moving ones never come close. It is optimal for (13) when
    // γ_E = 0: the time-optimal profile reaches every s as early as possible, so it minimises
    // T and T_cum together; with an energy term the solve is still needed.
    if scene.pairs.is_empty() || settings.gamma_e == 0.0 {
        let unconstrained = CriticalRanges {
            ranges: Vec::new(),
            min_distance: f64::NAN,
            at_rest: false,
        };
        let ending = ending_with(1.0, vec![unconstrained; scene.pairs.len()]);
        let candidate = ending.finish(
            CollisionStatus::Certified,
            String::new(),
            free.timing.clone(),
            (0, 0.0, Vec::new()),
        )?;
        let clear = candidate
            .clearances
            .iter()
            .all(|c| c.min_distance >= c.eps - settings.clearance_tolerance);
        if scene.pairs.is_empty() || (clear && candidate.is_certified()) {
            return Ok(candidate);
        }
    }
    let disc = Discretisation::new(model, path, limits, scene, grid, settings)?;
    let mut data = RobotData::new(model);
    let mut point_buffer = PathPoint::zeros(model.dof());

    let (start, start_slowdown) = match settings.start {
        CollisionStart::ClearedFreeSpace => {
            match collision_free_start(model, path, scene, &free.timing, &settings.check)? {
                Some(found) => found,
                // No slowed timing clears: start from a slow one and let the solver try.
                None => (slowed(&disc.grid, &free.timing, 3.0)?, 3.0),
            }
        }
        CollisionStart::ConstantSpeed(sdot) => {
            // A cold start: constant path speed (within the speed bounds), boundary speeds kept.
            let n = disc.grid.intervals();
            let b: Vec<f64> = (0..=n)
                .map(|k| match k {
                    0 => settings.start_speed.powi(2),
                    k if k == n => settings.end_speed.powi(2),
                    k => (sdot * sdot).min(disc.lowered.b_max[k]),
                })
                .collect();
            (Timing::new(&disc.grid, &b)?, f64::NAN)
        }
    };

    // 2–3. Collision intervals on a coarse grid in s: where a robot body at q(s) comes within
    // ε + margin of the obstacle at any time the motion may pass s. No timing passes s earlier
    // than the time-optimal free-space one, and the solution starts from the collision-free
    // start timing and speeds up from there, so the times that matter lie between the two
    // (widened a little); certification catches the rare solution that leaves the window.
    let intervals = if settings.use_intervals {
        collision_ranges(model, path, scene, settings, &free.timing, &start)?
    } else {
        vec![
            CriticalRanges {
                ranges: vec![(0.0, 1.0)],
                min_distance: f64::NAN,
                at_rest: false,
            };
            scene.pairs.len()
        ]
    };
    let active = nodes_in_ranges(&disc.grid, &intervals);

    let torque_scale: Vec<f64> = (0..model.dof())
        .map(|i| {
            limits.torque_lower[i]
                .abs()
                .max(limits.torque_upper[i].abs())
        })
        .collect();
    let mut active = active;
    let mut extra_eps = vec![vec![0.0; n + 1]; scene.pairs.len()];
    let mut current = start;
    let ending = ending_with(start_slowdown, intervals);
    let mut rounds = Vec::new();
    let mut iterations = 0;
    let mut solve_seconds = 0.0;
    let mut last_duals = NodeDuals::new();
    let mut interior: Vec<InteriorConstraint> = Vec::new();
    let obstacle_of = |pair: usize| {
        let p = &scene.pairs[pair];
        (
            Arc::new(scene.obstacle_part(p).clone()),
            Arc::new(scene.obstacles[p.obstacle].motion().clone()),
        )
    };
    for _round in 0..settings.max_rounds {
        let n = disc.grid.intervals();
        // Active constraints with initial duals at the current timing: at nodes, and at the
        // interior points added by earlier rounds.
        let (active_ref, extra_ref, poses_ref) = (&active, &extra_eps, &disc.node_poses);
        let node_points = (0..scene.pairs.len()).flat_map(|i| {
            (0..=n)
                .filter(move |&k| active_ref[i][k])
                .map(move |k| (i, k, None, &poses_ref[k], extra_ref[i][k]))
        });
        let interior_points = interior
            .iter()
            .map(|p| (p.pair, p.interval, Some(p.point), &p.poses, p.extra_eps));
        let mut constraints = Vec::new();
        for (i, k, point, poses, extra) in node_points.chain(interior_points) {
            let p = &scene.pairs[i];
            let time = match point {
                None => current.t[k],
                Some(point) => {
                    point.time(current.t[k], current.b[k].sqrt(), current.b[k + 1].sqrt())
                }
            };
            let robot_part = scene.robot_part(p);
            let robot_pose = &poses[p.body];
            let robot = robot_part.transformed(robot_pose);
            let obstacle_pose = scene.obstacles[p.obstacle].motion().pose_at(time);
            let obstacle_part = scene.obstacle_part(p);
            let key = constraint_key(i, k, point);
            let (lambda0, mu0) = match last_duals.get(&key) {
                Some(d) => d.clone(),
                None => match separating_duals_placed(
                    robot_part,
                    robot_pose,
                    obstacle_part,
                    &obstacle_pose,
                ) {
                    Some(c) => (c.lambda, c.mu),
                    None => (
                        vec![0.0; robot.num_faces()],
                        vec![0.0; obstacle_part.num_faces()],
                    ),
                },
            };
            constraints.push(ActiveConstraint {
                pair: i,
                node: k,
                interior: point,
                eps: p.eps + extra,
                robot_normals: robot.normals().to_vec(),
                robot_offsets: robot.offsets().to_vec(),
                lambda0,
                mu0,
            });
        }
        let problem_data = CollisionProblemData {
            grid: &disc.grid,
            samples: &disc.samples,
            lowered: &disc.lowered,
            torque_scale: &torque_scale,
            sdot_start: settings.start_speed,
            sdot_end: settings.end_speed,
            gamma_t: settings.gamma_t,
            gamma_e: settings.gamma_e,
        };
        let problem = build_collision_nlp(
            &problem_data,
            &current.b,
            &current.t,
            &constraints,
            &obstacle_of,
        )?;
        let solution = solver.solve_monitored(&problem.nlp, &StartPoint::default(), monitor)?;
        iterations += solution.iterations;
        solve_seconds += solution.timing.total_seconds;
        // The timing from e = ṡ (b = e²), the variables the node times t_k are tied to: where
        // the robot nearly stops, t is very sensitive to b, and times recomputed from b alone
        // would place the obstacles elsewhere than the NLP did.
        let b: Vec<f64> = problem
            .e
            .indices()
            .map(|i| solution.x[i] * solution.x[i])
            .collect();
        let timing = Timing::new(&disc.grid, &b);
        let Ok(timing) = timing else {
            rounds.push(RoundReport {
                status: solution.status,
                iterations: solution.iterations,
                solve_seconds: solution.timing.total_seconds,
                active_constraints: constraints.len(),
                worst_margin: f64::NEG_INFINITY,
            });
            return ending.finish(
                CollisionStatus::SolverFailed(solution.status),
                "the solver returned a timing with zero speed over an interval".to_string(),
                current,
                (iterations, solve_seconds, rounds),
            );
        };
        for (c, (lambda, mu)) in constraints.iter().zip(&problem.duals) {
            let l: Vec<f64> = lambda.indices().map(|i| solution.x[i]).collect();
            let m: Vec<f64> = mu.indices().map(|i| solution.x[i]).collect();
            last_duals.insert(constraint_key(c.pair, c.node, c.interior), (l, m));
        }
        let scan = scan_clearance(
            model,
            path,
            &timing,
            scene,
            &check_times(&timing, &settings.check),
        )?;
        rounds.push(RoundReport {
            status: solution.status,
            iterations: solution.iterations,
            solve_seconds: solution.timing.total_seconds,
            active_constraints: constraints.len(),
            worst_margin: scan.worst_margin(),
        });
        if !solution.status.is_success() {
            return ending.finish(
                CollisionStatus::SolverFailed(solution.status),
                format!(
                    "Ipopt ended with {:?} ({:?})",
                    solution.status, solution.backend_status
                ),
                timing,
                (iterations, solve_seconds, rounds),
            );
        }
        current = timing;
        let tightening = tighten(
            &scan,
            scene,
            settings,
            &disc.grid,
            &mut active,
            &mut extra_eps,
            &mut interior,
        );
        for (pair, interval, point) in tightening.new_interior {
            let s = disc.grid.nodes()[interval] + point.theta * point.ds;
            path.evaluate_into(s, &mut point_buffer)
                .map_err(|e| CollisionError::Evaluation(format!("path at s = {s}: {e}")))?;
            let poses = scene.body_poses(model, &mut data, point_buffer.q.as_slice())?;
            interior.push(InteriorConstraint {
                pair,
                interval,
                point,
                poses,
                extra_eps: 0.0,
            });
        }
        if !tightening.changed {
            return ending.finish(
                CollisionStatus::Certified,
                String::new(),
                current,
                (iterations, solve_seconds, rounds),
            );
        }
    }
    ending.finish(
        CollisionStatus::NotCertified,
        format!("not certified after {} rounds", settings.max_rounds),
        current,
        (iterations, solve_seconds, rounds),
    )
}

/// Algorithm I's collision-free start: the free-space timing `free` slowed uniformly (`ṡ`
/// divided by the factor) by the smallest factor at which every pair of `scene` keeps its `ε`
/// on the fine time grid `check`: the first clear one of 1, 1.25, 1.5, 2, 2.5, 3, 4, 6 and 8,
/// then bisected against the last colliding one to within 5 % (the closer the start is to the
/// optimum, the fewer iterations). Returns the timing and its factor, or `None` when even 8×
/// slower collides (e.g. an obstacle that waits on the path).
pub fn collision_free_start(
    model: &RobotModel,
    path: &dyn GeometricPath,
    scene: &CollisionScene,
    free: &Timing,
    check: &CheckSettings,
) -> Result<Option<(Timing, f64)>, CollisionError> {
    let grid = Grid::from_nodes(free.s.clone())?;
    let clear = |factor: f64| -> Result<Option<Timing>, CollisionError> {
        let candidate = slowed(&grid, free, factor)?;
        let times = check_times(&candidate, check);
        Ok(keeps_clear(model, path, &candidate, scene, &times)?.then_some(candidate))
    };
    let mut below = 1.0;
    for factor in [1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0, 6.0, 8.0] {
        let Some(mut start) = clear(factor)? else {
            below = factor;
            continue;
        };
        let mut above = factor;
        while factor > 1.0 && above / below > 1.05 {
            let mid = 0.5 * (below + above);
            match clear(mid)? {
                Some(candidate) => {
                    start = candidate;
                    above = mid;
                }
                None => below = mid,
            }
        }
        return Ok(Some((start, above)));
    }
    Ok(None)
}

/// Every this many samples first: where a timing collides, the collision usually lasts many
/// samples, and a coarse pass finds it at a fraction of the cost of the full scan.
const CLEAR_STRIDE: usize = 8;

/// Whether every pair keeps its `ε` at every time of `times` along `timing` (the criterion of
/// `scan_clearance(..).worst_margin() >= 0`), stopping at the first shortfall: every
/// [`CLEAR_STRIDE`]-th time first, then the others. The collision-free start's search tries
/// slowdowns that mostly collide; the full scan is only needed for the ones that do not.
fn keeps_clear(
    model: &RobotModel,
    path: &dyn GeometricPath,
    timing: &Timing,
    scene: &CollisionScene,
    times: &[f64],
) -> Result<bool, CollisionError> {
    let mut evaluator = ClearanceEvaluator::new(model, path, scene);
    let mut distances = Vec::with_capacity(scene.pairs.len());
    let coarse = times.iter().step_by(CLEAR_STRIDE);
    let rest = times
        .iter()
        .enumerate()
        .filter(|(j, _)| j % CLEAR_STRIDE != 0)
        .map(|(_, t)| t);
    for &t in coarse.chain(rest) {
        evaluator.distances_at(timing, t, &mut distances)?;
        if distances.iter().zip(&scene.pairs).any(|(&d, p)| d < p.eps) {
            return Ok(false);
        }
    }
    Ok(true)
}

/// Time samples of the interval search's sweep over the obstacle motions, per coarse point.
const SWEEP_SAMPLES: usize = 50;

/// The interval search's time window at `s` is `[t_free(s), t_start(s)]` widened by this
/// fraction of the start duration on each side.
const SWEEP_PAD: f64 = 0.1;

/// Algorithm I's collision intervals (steps 2–3) of one pair, from [`collision_ranges`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CriticalRanges {
    /// The `s`-ranges where the pair is critical, merged and increasing: `[s_{j−1}, s_{j+1}]`
    /// around every coarse point `s_j` where it comes within `ε + interval_margin`; empty when
    /// it never does, and for a pair at rest. The collision solve constrains the pair at the
    /// nodes inside them.
    pub ranges: Vec<(f64, f64)>,
    /// The smallest distance seen at the coarse points over their time windows (m; negative:
    /// penetration depth; NaN when the search did not run, e.g. without intervals); for a pair
    /// at rest, its smallest distance over the path ([`super::rest_clearances`]).
    pub min_distance: f64,
    /// The pair's obstacle is at rest: its distance does not depend on the timing, it was
    /// decided (clear) before any NLP and is never constrained.
    pub at_rest: bool,
}

/// Algorithm I's interval search: per pair of `scene`, where on the path it is critical. At
/// each point `s_j` of a coarse grid (`settings.coarse_intervals` intervals) the robot's
/// bodies at `q(s_j)` are compared with the obstacles at 51 times spanning every time the
/// motion may pass `s_j`: from the free-space time `free(s_j)` (no timing is earlier) to the
/// collision-free start's `start(s_j)` (the solve starts there and speeds up), widened by a
/// tenth of the start duration on each side; an obstacle at rest at one time.
/// A pair that comes closer elsewhere in the solution is added by certification.
pub fn collision_ranges(
    model: &RobotModel,
    path: &dyn GeometricPath,
    scene: &CollisionScene,
    settings: &CollisionSettings,
    free: &Timing,
    start: &Timing,
) -> Result<Vec<CriticalRanges>, CollisionError> {
    let intervals = settings.coarse_intervals.max(1);
    let coarse: Vec<f64> = (0..=intervals)
        .map(|j| j as f64 / intervals as f64)
        .collect();
    let mut out = vec![
        CriticalRanges {
            ranges: Vec::new(),
            min_distance: f64::INFINITY,
            at_rest: false,
        };
        scene.pairs.len()
    ];
    let mut data = RobotData::new(model);
    let mut point = PathPoint::zeros(model.dof());
    let pad = SWEEP_PAD * start.duration().max(free.duration());
    for (j, &s) in coarse.iter().enumerate() {
        path.evaluate_into(s, &mut point)
            .map_err(|e| CollisionError::Evaluation(format!("path at s = {s}: {e}")))?;
        let poses = scene.body_poses(model, &mut data, point.q.as_slice())?;
        let (t_free, t_start) = (free.time_at_s(s), start.time_at_s(s));
        let earliest = (t_free.min(t_start) - pad).max(0.0);
        let latest = t_free.max(t_start) + pad;
        for (i, p) in scene.pairs.iter().enumerate() {
            let motion = scene.obstacles[p.obstacle].motion();
            let times: Vec<f64> = if motion.rest_pose().is_some() {
                vec![0.0]
            } else {
                (0..=SWEEP_SAMPLES)
                    .map(|m| earliest + (latest - earliest) * m as f64 / SWEEP_SAMPLES as f64)
                    .collect()
            };
            let closest = times
                .iter()
                .map(|&t| {
                    distance(
                        scene.robot_part(p),
                        &poses[p.body],
                        scene.obstacle_part(p),
                        &motion.pose_at(t),
                    )
                    .distance
                })
                .fold(f64::INFINITY, f64::min);
            let pair = &mut out[i];
            pair.min_distance = pair.min_distance.min(closest);
            if closest < p.eps + settings.interval_margin {
                let lo = coarse[j.saturating_sub(1)];
                let hi = coarse[(j + 1).min(intervals)];
                match pair.ranges.last_mut() {
                    Some(last) if lo <= last.1 => last.1 = last.1.max(hi),
                    _ => pair.ranges.push((lo, hi)),
                }
            }
        }
    }
    Ok(out)
}

/// The nodes of `grid` to constrain per pair: those inside the pair's critical ranges.
fn nodes_in_ranges(grid: &Grid, ranges: &[CriticalRanges]) -> Vec<Vec<bool>> {
    ranges
        .iter()
        .map(|pair| {
            grid.nodes()
                .iter()
                .map(|&s| pair.ranges.iter().any(|&(lo, hi)| s >= lo && s <= hi))
                .collect()
        })
        .collect()
}

/// What [`tighten`] asks for.
struct Tightening {
    /// Something changed (constraints added or tightened); `false` means nothing falls short:
    /// certified clearances.
    changed: bool,
    /// New interior constraints `(pair, interval, point)`.
    new_interior: Vec<(usize, usize, InteriorPoint)>,
}

/// A constraint at a point inside an interval (see [`InteriorPoint`]).
struct InteriorConstraint {
    pair: usize,
    interval: usize,
    point: InteriorPoint,
    /// World pose of every robot body at the point.
    poses: Vec<Pose<f64>>,
    /// Distance asked for beyond the pair's `ε` (m).
    extra_eps: f64,
}

/// Key of a constraint's last duals: pair, node, and `θ` in millionths (0 at the node).
type ConstraintKey = (usize, usize, u32);

fn constraint_key(pair: usize, node: usize, point: Option<InteriorPoint>) -> ConstraintKey {
    let theta = point.map_or(0, |p| (p.theta * 1e6).round() as u32);
    (pair, node, theta)
}

/// Interior points closer than this (as a fraction of the interval) are the same point.
const SAME_POINT: f64 = 0.05;

/// Adds or tightens constraints where the fine scan falls short: an interval whose nodes are
/// not both constrained gets them (and their neighbours); an interval constrained at both nodes
/// but short between them gets a constraint at the closest approach (an interior point, whose
/// time is tied to the interval's speeds), or, where it already has one, asks for the
/// shortfall more there.
fn tighten(
    scan: &ClearanceScan,
    scene: &CollisionScene,
    settings: &CollisionSettings,
    grid: &Grid,
    active: &mut [Vec<bool>],
    extra_eps: &mut [Vec<f64>],
    interior: &mut [InteriorConstraint],
) -> Tightening {
    let nodes = grid.nodes();
    let mut changed = false;
    let mut new_interior: Vec<(usize, usize, InteriorPoint)> = Vec::new();
    for (i, p) in scene.pairs.iter().enumerate() {
        for (k, &d) in scan.per_interval[i].iter().enumerate() {
            let shortfall = p.eps - settings.clearance_tolerance - d;
            if shortfall <= 0.0 {
                continue;
            }
            changed = true;
            let last = active[i].len() - 1;
            if !(active[i][k] && active[i][k + 1]) {
                // Neighbours too, so that the motion cannot slip through next to the interval.
                for node in [k.saturating_sub(1), k, k + 1, (k + 2).min(last)] {
                    active[i][node] = true;
                }
                continue;
            }
            let more = shortfall + 2.0 * settings.clearance_tolerance;
            let ds = nodes[k + 1] - nodes[k];
            let s = scan.per_interval_s[i][k];
            let theta = if s.is_finite() {
                (s - nodes[k]) / ds
            } else {
                0.5
            };
            if !(SAME_POINT..=1.0 - SAME_POINT).contains(&theta) {
                // Short at the node itself (to the solver's tolerance): ask for more there.
                let node = if theta < 0.5 { k } else { k + 1 };
                extra_eps[i][node] += more;
                continue;
            }
            if let Some(existing) = interior.iter_mut().find(|c| {
                c.pair == i && c.interval == k && (c.point.theta - theta).abs() < SAME_POINT
            }) {
                existing.extra_eps += more;
            } else if !new_interior
                .iter()
                .any(|&(pair, interval, _)| pair == i && interval == k)
            {
                new_interior.push((i, k, InteriorPoint { theta, ds }));
            }
        }
    }
    Tightening {
        changed,
        new_interior,
    }
}

/// The last `(λ, μ)` of each constraint.
type NodeDuals = HashMap<ConstraintKey, (Vec<f64>, Vec<f64>)>;

/// The grid of the collision solve and everything computed from it: the path samples, the
/// limit rows and the world placements of the robot bodies at the nodes.
struct Discretisation {
    grid: Grid,
    samples: PathSamples,
    lowered: LoweredLimits,
    /// Per node, per robot body: its world pose.
    node_poses: Vec<Vec<Pose<f64>>>,
}

impl Discretisation {
    fn new(
        model: &RobotModel,
        path: &dyn GeometricPath,
        limits: &Limits,
        scene: &CollisionScene,
        grid: Grid,
        settings: &CollisionSettings,
    ) -> Result<Self, CollisionError> {
        let samples = sample_path(model, path, &grid, limits)?;
        let lowered = lower_limits(&grid, &samples, limits);
        check_admissible(&grid, &lowered, settings.start_speed, settings.end_speed)?;
        let mut data = RobotData::new(model);
        let mut point = PathPoint::zeros(model.dof());
        let mut node_poses = Vec::with_capacity(grid.nodes().len());
        for &s in grid.nodes() {
            path.evaluate_into(s, &mut point)
                .map_err(|e| CollisionError::Evaluation(format!("path at s = {s}: {e}")))?;
            node_poses.push(scene.body_poses(model, &mut data, point.q.as_slice())?);
        }
        Ok(Self {
            grid,
            samples,
            lowered,
            node_poses,
        })
    }
}

fn validate(settings: &CollisionSettings) -> Result<(), CollisionError> {
    let bad = |field: &str, reason: String| {
        Err(CollisionError::InvalidSetting {
            field: field.to_string(),
            reason,
        })
    };
    for (field, v) in [("gamma_t", settings.gamma_t), ("gamma_e", settings.gamma_e)] {
        if !(v.is_finite() && v >= 0.0) {
            return bad(field, format!("{v} must be a finite weight >= 0"));
        }
    }
    if settings.coarse_intervals < 1 {
        return bad("coarse_intervals", "must be at least 1".to_string());
    }
    if !(settings.interval_margin.is_finite() && settings.interval_margin >= 0.0) {
        return bad(
            "interval_margin",
            format!("{} must be a distance >= 0 m", settings.interval_margin),
        );
    }
    if !(settings.clearance_tolerance.is_finite() && settings.clearance_tolerance >= 0.0) {
        return bad(
            "clearance_tolerance",
            format!("{} must be >= 0 m", settings.clearance_tolerance),
        );
    }
    if let CollisionStart::ConstantSpeed(sdot) = settings.start {
        if !(sdot.is_finite() && sdot > 0.0) {
            return bad(
                "start",
                format!("constant start speed {sdot} must be a finite path speed > 0 (1/s)"),
            );
        }
    }
    if settings.max_rounds < 1 {
        return bad("max_rounds", "must be at least 1".to_string());
    }
    let WorkLimit {
        max_seconds,
        max_memory_bytes,
    } = settings.work_limit;
    if !(max_seconds > 0.0 && max_memory_bytes > 0.0) {
        return bad(
            "work_limit",
            format!(
                "{max_seconds} s and {max_memory_bytes} bytes must both be > 0 (infinity for no \
                 limit)"
            ),
        );
    }
    Ok(())
}

fn cannot_be_avoided(
    free: &crate::topp::FreeSpaceSolution,
    pair: &str,
    s: f64,
    d: f64,
    eps: f64,
    started: Instant,
) -> CollisionSolution {
    CollisionSolution {
        status: CollisionStatus::CannotBeAvoided,
        message: format!(
            "pair {pair} cannot be avoided: the obstacle is at rest and {d:.5} m from the robot at \
             s = {s:.4} (needs eps = {eps} m) whatever the timing; change the path, the \
             obstacle or eps"
        ),
        duration: f64::NAN,
        energy: f64::NAN,
        timing: free.timing.clone(),
        free_space_duration: free.duration,
        iterations: 0,
        free_space_iterations: free.iterations,
        solve_seconds: 0.0,
        total_seconds: started.elapsed().as_secs_f64(),
        rounds: Vec::new(),
        clearances: Vec::new(),
        check: free.check.clone(),
        start_slowdown: f64::NAN,
        intervals: Vec::new(),
    }
}

#[allow(clippy::too_many_arguments)]
/// What every exit of the rounds shares: the problem, the free-space solution and the start.
struct Ending<'a> {
    model: &'a RobotModel,
    path: &'a dyn GeometricPath,
    limits: &'a Limits,
    scene: &'a CollisionScene,
    settings: &'a CollisionSettings,
    free: &'a crate::topp::FreeSpaceSolution,
    start_slowdown: f64,
    intervals: Vec<CriticalRanges>,
    started: Instant,
}

impl Ending<'_> {
    /// The solution with `timing`, checked on the fine grid (a certified status with a limit
    /// exceeded becomes not certified), and the totals of the rounds.
    fn finish(
        &self,
        status: CollisionStatus,
        message: String,
        timing: Timing,
        (iterations, solve_seconds, rounds): (usize, f64, Vec<RoundReport>),
    ) -> Result<CollisionSolution, CollisionError> {
        let scan = scan_clearance(
            self.model,
            self.path,
            &timing,
            self.scene,
            &check_times(&timing, &self.settings.check),
        )?;
        let check = check_trajectory(
            self.model,
            self.path,
            &timing,
            self.limits,
            &self.settings.check,
        )?;
        let mut status = status;
        let mut message = message;
        if status == CollisionStatus::Certified && !check.holds(self.settings.limit_tolerance) {
            status = CollisionStatus::NotCertified;
            message = format!(
                "a limit is exceeded by {:.2e} (relative) on the fine grid",
                check.max_violation()
            );
        }
        if status != CollisionStatus::Certified && message.is_empty() {
            message = "not certified".to_string();
        }
        if status != CollisionStatus::Certified {
            if let Some(worst) = scan
                .pairs
                .iter()
                .min_by(|a, b| (a.min_distance - a.eps).total_cmp(&(b.min_distance - b.eps)))
            {
                if worst.min_distance < worst.eps - self.settings.clearance_tolerance {
                    message.push_str(&format!(
                        "; pair {} comes to {:.5} m at t = {:.4} s, s = {:.4} ({:.5} m short of eps = {} m)",
                        worst.name,
                        worst.min_distance,
                        worst.t,
                        worst.s,
                        worst.eps - worst.min_distance,
                        worst.eps
                    ));
                }
            }
        }
        let energy = energy_of(&timing, self.model, self.path, self.limits)?;
        Ok(CollisionSolution {
            status,
            message,
            duration: timing.duration(),
            energy,
            timing,
            free_space_duration: self.free.duration,
            iterations,
            free_space_iterations: self.free.iterations,
            solve_seconds,
            total_seconds: self.started.elapsed().as_secs_f64(),
            rounds,
            clearances: scan.pairs,
            check,
            start_slowdown: self.start_slowdown,
            intervals: self.intervals.clone(),
        })
    }
}

/// `Σ_k Σ_i (τ_ik / τ_max,i)² Δt_k` with the torques at the interval midpoints.
pub fn energy_of(
    timing: &Timing,
    model: &RobotModel,
    path: &dyn GeometricPath,
    limits: &Limits,
) -> Result<f64, CollisionError> {
    let mut data = RobotData::new(model);
    let mut energy = 0.0;
    for k in 0..timing.intervals() {
        let s = 0.5 * (timing.s[k] + timing.s[k + 1]);
        let d = crate::path_dynamics::path_dynamics_at(model, &mut data, path, s)
            .map_err(|e| CollisionError::Evaluation(e.to_string()))?;
        let b_mid = 0.5 * (timing.b[k] + timing.b[k + 1]);
        let dt = timing.t[k + 1] - timing.t[k];
        for i in 0..model.dof() {
            let tau = d.m[i] * timing.a[k] + d.c[i] * b_mid + d.g[i];
            let scale = limits.torque_lower[i]
                .abs()
                .max(limits.torque_upper[i].abs());
            energy += (tau / scale).powi(2) * dt;
        }
    }
    Ok(energy)
}
