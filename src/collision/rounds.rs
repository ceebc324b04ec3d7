//! Algorithm I's solve–certify rounds: build problem (13) with the active constraints, solve it
//! from the current timing and the last duals, scan the motion on the fine time grid, tighten
//! where it falls short, until nothing falls short or the rounds run out.

use std::collections::HashMap;
use std::sync::Arc;

use crate::geometry::{separating_duals_placed, ConvexPolyhedron};
use crate::nlp::{NamedMultipliers, NlpSolver, SolveMonitor, SolveStatus, StartPoint};
use crate::spatial::Pose;
use crate::topp::{check_times, FreeSpaceProblem, Timing, ToppError};

use super::clearance::{scan_clearance, ClearanceEvaluator, ClearanceScan};
use super::error::CollisionError;
use super::intervals::{nodes_in_ranges, CriticalRanges};
use super::scene::CollisionScene;
use super::settings::CollisionSettings;
use super::solution::{CollisionStatus, RoundReport};
use super::tightening::{
    constraint_key, point_placement, tighten, ConstraintKey, InteriorConstraint,
};
use super::transcription::{
    build_collision_nlp, ActiveConstraint, CollisionNlp, CollisionProblemData, InteriorPoint,
    PointClock,
};

/// How the rounds ended: the status, the final timing and, when the last round scanned it, its
/// fine scan (of the scene the rounds constrain).
pub(crate) struct RoundsOutcome {
    pub status: CollisionStatus,
    pub message: String,
    pub timing: Timing,
    pub scan: Option<ClearanceScan>,
    pub iterations: usize,
    pub solve_seconds: f64,
    pub rounds: Vec<RoundReport>,
    /// Where the last round constrained each pair: `(pair, s)` of its nodes and interior
    /// points (pairs of the scene the rounds ran on).
    pub constrained: Vec<(usize, f64)>,
    /// The certifying round's multipliers by name (`None` when no round certified).
    pub multipliers: Option<NamedMultipliers>,
}

/// What the rounds know before their first solve beyond the start: from a neighbouring
/// problem's solve (a re-plan's previous plan) where it constrained the pairs (`(pair, s)`),
/// its multipliers by name, and per pair the collision intervals that still apply (`None`:
/// searched again; empty: none known); from a start that waits, the moments of the wait to
/// constrain.
#[derive(Debug, Clone, Default)]
pub(crate) struct Seed {
    pub points: Vec<(usize, f64)>,
    /// Moments of a wait inside an interval to constrain from the first round, on the time
    /// clock (the moved wait of a coarse motion, [`super::coarse::wait_moments`]).
    pub moments: Vec<WaitMoment>,
    pub multipliers: Option<NamedMultipliers>,
    pub intervals: Vec<Option<CriticalRanges>>,
}

/// A moment of a wait to constrain from the first round: pair `pair` in grid interval
/// `interval`, its robot part placed at the fraction `theta` of the interval, its obstacle at
/// the fraction `phi` of the interval's duration ([`PointClock::Time`]), asking for
/// `extra_eps` (m) beyond the pair's `ε` (the robot part's travel across the interval).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct WaitMoment {
    pub pair: usize,
    pub interval: usize,
    pub theta: f64,
    pub phi: f64,
    pub extra_eps: f64,
}

/// A round improves the worst margin by more than this (m), or it makes no progress.
const PROGRESS: f64 = 1e-6;

/// A seed closer than this to a node (as a fraction of the interval) constrains the node.
const SEED_AT_NODE: f64 = 0.05;

/// After this many rounds in a row without progress, the rounds from this start end.
const STALLED_ROUNDS: usize = 2;

/// A round's motion longer than this many times its start's is a failed round (not checked).
const MAX_SLOWDOWN: f64 = 100.0;

/// The same for a round that the monitor stopped for time (a re-plan's budget): its iterate is
/// checked only when no longer than its start. Checking costs time in proportion to the
/// motion's length (about 2 ms per second of motion on box_conveyor: the scan and the limit
/// check at 1 kHz), all of it after the deadline, and a longer iterate does not improve on the
/// start; the answer is then the best certified motion so far or the clear start itself. With
/// twice the start (the rule before, against cut iterates of 8–14 s from a 1.4 s start), the
/// stop scenario of `examples/online_box.rs` had cycles of 29–31 ms once the start searches
/// left its solves more time; with once, 25.9–26.4 ms (BENCHMARKS.md §15).
const MAX_SLOWDOWN_OUT_OF_TIME: f64 = 1.0;

/// The last `(λ, μ)` of each constraint.
type NodeDuals = HashMap<ConstraintKey, (Vec<f64>, Vec<f64>)>;

/// What the rounds carry from one to the next.
struct RoundState<'a> {
    problem: &'a FreeSpaceProblem<'a>,
    scene: &'a CollisionScene,
    settings: &'a CollisionSettings,
    /// Per pair, per node: constrained.
    active: Vec<Vec<bool>>,
    /// Per pair, per node: distance asked for beyond `ε` (m).
    extra_eps: Vec<Vec<f64>>,
    interior: Vec<InteriorConstraint>,
    last_duals: NodeDuals,
    /// Per node, per robot body: its world pose.
    node_poses: Vec<Vec<Pose<f64>>>,
    torque_scale: Vec<f64>,
    /// Per pair: its obstacle part, shared by the pair's constraints of every round.
    obstacle_parts: Vec<Arc<ConvexPolyhedron>>,
    /// The robot may wait at rest at `s = 0` first (`t_0` is a variable).
    start_delay: bool,
}

/// Runs the rounds on the moving pairs of `scene` from `start` (`clear`: it keeps every
/// clearance as it is, so it is the answer where the rounds find nothing shorter), constraining
/// each pair at the nodes inside its `intervals` first, and at the places `seed` (pair, path
/// parameter `s`) where a previous solve of a neighbouring problem constrained it (a re-plan's
/// previous plan: the node, or both nodes of the interval and an interior point at `s`).
///
/// # Errors
/// [`CollisionError::Solver`] when the solver cannot run, evaluation and NLP build errors.
pub(crate) fn solve_rounds(
    solver: &dyn NlpSolver,
    problem: &FreeSpaceProblem,
    (scene, settings): (&CollisionScene, &CollisionSettings),
    (start, clear): (Timing, bool),
    (intervals, seed): (&[CriticalRanges], &Seed),
    monitor: &mut dyn SolveMonitor,
) -> Result<RoundsOutcome, CollisionError> {
    let start_delay = start.start_delay() > 0.0;
    let mut state = RoundState::new(problem, scene, settings, intervals, start_delay)?;
    state.seed(&seed.points)?;
    state.seed_moments(&seed.moments)?;
    let initial = seed.multipliers.as_ref();
    let mut outcome = rounds(&mut state, solver, (start, clear, initial), monitor)?;
    outcome.constrained = state.constrained_points();
    Ok(outcome)
}

/// The rounds of [`solve_rounds`] on its prepared state.
fn rounds(
    state: &mut RoundState,
    solver: &dyn NlpSolver,
    (start, clear, initial): (Timing, bool, Option<&NamedMultipliers>),
    monitor: &mut dyn SolveMonitor,
) -> Result<RoundsOutcome, CollisionError> {
    let (problem, scene, settings) = (state.problem, state.scene, state.settings);
    // The best worst margin so far and the rounds since it last improved.
    let (mut best_margin, mut stalled) = (f64::NEG_INFINITY, 0);
    let start_duration = start.duration();
    let mut outcome = RoundsOutcome {
        status: CollisionStatus::NotCertified,
        message: format!("not certified after {} rounds", settings.max_rounds),
        timing: start,
        scan: None,
        iterations: 0,
        solve_seconds: 0.0,
        rounds: Vec::new(),
        constrained: Vec::new(),
        multipliers: None,
    };
    for round in 0..settings.max_rounds {
        if round > 0 && monitor.stop_requested() {
            outcome.message = format!("not certified: stopped after {round} rounds (out of time)");
            break;
        }
        let constraints = state.constraints(&outcome.timing);
        let mut nlp = state.build(&outcome.timing, &constraints, false)?;
        // The first round starts from a neighbouring problem's multipliers when there are any
        // (a backend uses them where its warm-start option is on); later rounds start cold:
        // their constraints differ from the last round's, and the last round's multipliers sent
        // the native method to worse optima and erratic iteration counts (BENCHMARKS.md §13,
        // §14).
        let start = StartPoint {
            x: None,
            multipliers: (round == 0)
                .then(|| initial.map(|m| m.for_nlp(&nlp.nlp)))
                .flatten(),
        };
        let mut solution = solver.solve_monitored(&nlp.nlp, &start, monitor)?;
        if !solution.status.is_success() && !monitor.stop_requested() {
            // Once more with `b ≥ 0` as a bound (`CollisionProblemData::b_bounded_below`).
            outcome.iterations += solution.iterations;
            outcome.solve_seconds += solution.timing.total_seconds;
            // (The same variables and rows: the start applies as it is.)
            nlp = state.build(&outcome.timing, &constraints, true)?;
            solution = solver.solve_monitored(&nlp.nlp, &start, monitor)?;
        }
        outcome.iterations += solution.iterations;
        outcome.solve_seconds += solution.timing.total_seconds;
        let mut report = RoundReport {
            status: solution.status,
            backend: solution.backend_status.backend,
            iterations: solution.iterations,
            solve_seconds: solution.timing.total_seconds,
            callback_seconds: solution.timing.callback_seconds,
            linear_solver_seconds: solution.timing.linear_factorizations.seconds
                + solution.timing.linear_solves.seconds,
            active_constraints: constraints.len(),
            worst_margin: f64::NEG_INFINITY,
        };
        let Ok(timing) = state.timing_of(&nlp, &solution.x) else {
            outcome.rounds.push(report);
            outcome.status = CollisionStatus::SolverFailed(solution.status);
            outcome.message =
                "the solver returned a timing with zero speed over an interval".to_string();
            outcome.scan = None;
            return Ok(outcome);
        };
        // A motion far slower than the clear start it began from is no candidate, and checking
        // it at the controller rate would take without bound (a speed near zero somewhere
        // makes T arbitrarily long): the round failed.
        let duration = timing.duration();
        let out_of_time = solution.status == SolveStatus::Cancelled && monitor.stop_requested();
        let max_slowdown = if out_of_time {
            MAX_SLOWDOWN_OUT_OF_TIME
        } else {
            MAX_SLOWDOWN
        };
        if duration.is_nan() || duration > max_slowdown * start_duration {
            outcome.rounds.push(report);
            let status = if solution.status.is_success() {
                SolveStatus::NumericalFailure
            } else {
                solution.status
            };
            outcome.status = CollisionStatus::SolverFailed(status);
            outcome.message = format!(
                "{} returned a motion of T = {:.3e} s, more than {max_slowdown}x the start's \
                 {start_duration:.3} s{}; not checked",
                solver.name(),
                timing.duration(),
                if out_of_time {
                    " when stopped for time"
                } else {
                    ""
                }
            );
            outcome.scan = None;
            return Ok(outcome);
        }
        // From a clear start, a solved round longer than the start ends the rounds: later
        // rounds only add constraints and do not come back below it, and the start as it is
        // is the better answer (e.g. box_conveyor's fine grids of 500 and 1000 intervals from
        // the coarse motion: 1.61 and 1.83 s against 1.557 s; BENCHMARKS.md §16).
        if clear && solution.status.is_success() && duration > start_duration {
            outcome.rounds.push(report);
            outcome.message = format!(
                "round {} returned T = {duration:.4} s, longer than the clear start's \
                 {start_duration:.4} s",
                round + 1
            );
            return Ok(outcome);
        }
        state.record_duals(&constraints, &nlp, &solution.x);
        let times = check_times(&timing, &settings.free_space.check);
        let scan = scan_clearance(problem.model(), problem.path(), &timing, scene, &times)?;
        report.worst_margin = scan.worst_margin();
        outcome.rounds.push(report);
        outcome.timing = timing;
        if !solution.status.is_success() {
            outcome.status = CollisionStatus::SolverFailed(solution.status);
            outcome.message = format!(
                "{} ended with {:?} ({})",
                solver.name(),
                solution.status,
                solution.backend_status
            );
            outcome.scan = Some(scan);
            return Ok(outcome);
        }
        let margin = scan.worst_margin();
        let changed = state.tighten(&scan, &outcome.timing)?;
        outcome.scan = Some(scan);
        if !changed {
            outcome.status = CollisionStatus::Certified;
            outcome.message = String::new();
            // Only a certified motion's multipliers serve a later solve (a re-plan's).
            outcome.multipliers = Some(NamedMultipliers::of(&nlp.nlp, &solution.multipliers));
            return Ok(outcome);
        }
        // Rounds that make no progress end this start: the next one is tried instead.
        if margin > best_margin + PROGRESS {
            (best_margin, stalled) = (margin, 0);
        } else {
            stalled += 1;
            if stalled >= STALLED_ROUNDS {
                outcome.message = format!(
                    "no progress: the worst margin stayed at {best_margin:+.2e} m for {stalled} \
                     rounds"
                );
                return Ok(outcome);
            }
        }
    }
    Ok(outcome)
}

impl<'a> RoundState<'a> {
    fn new(
        problem: &'a FreeSpaceProblem<'a>,
        scene: &'a CollisionScene,
        settings: &'a CollisionSettings,
        intervals: &[CriticalRanges],
        start_delay: bool,
    ) -> Result<Self, CollisionError> {
        let grid = problem.grid();
        let n = grid.intervals();
        let mut evaluator = ClearanceEvaluator::new(problem.model(), problem.path(), scene);
        let node_poses = grid
            .nodes()
            .iter()
            .map(|&s| Ok(evaluator.place_at(s)?.to_vec()))
            .collect::<Result<Vec<_>, CollisionError>>()?;
        let limits = problem.limits();
        let torque_scale = (0..problem.model().dof())
            .map(|i| {
                limits.torque_lower[i]
                    .abs()
                    .max(limits.torque_upper[i].abs())
            })
            .collect();
        Ok(Self {
            problem,
            scene,
            settings,
            active: nodes_in_ranges(grid, intervals),
            extra_eps: vec![vec![0.0; n + 1]; scene.pairs().len()],
            interior: Vec::new(),
            last_duals: NodeDuals::new(),
            node_poses,
            torque_scale,
            obstacle_parts: scene
                .pairs()
                .iter()
                .map(|p| Arc::new(scene.obstacle_part(p).clone()))
                .collect(),
            start_delay,
        })
    }

    /// The active constraints with initial duals at `current`: at nodes, and at the interior
    /// points added by earlier rounds. Duals start from the last round's, or from a separating
    /// plane where the pair is apart, or at zero.
    fn constraints(&self, current: &Timing) -> Vec<ActiveConstraint> {
        let scene = self.scene;
        let n = self.problem.grid().intervals();
        let node_points = (0..scene.pairs().len()).flat_map(|i| {
            (0..=n)
                .filter(move |&k| self.active[i][k])
                .map(move |k| (i, k, None, &self.node_poses[k], self.extra_eps[i][k]))
        });
        let interior_points = self
            .interior
            .iter()
            .map(|p| (p.pair, p.interval, Some(p.point), &p.poses, p.extra_eps));
        let mut constraints = Vec::new();
        for (i, k, point, poses, extra) in node_points.chain(interior_points) {
            let p = &scene.pairs()[i];
            let time = match point {
                None => current.t[k],
                Some(point) => {
                    point.time(&point.time_inputs_of(k, |j| current.t[j], |j| current.b[j].sqrt()))
                }
            };
            let robot_part = scene.robot_part(p);
            let robot_pose = &poses[p.body];
            let robot = robot_part.transformed(robot_pose);
            let obstacle_pose = scene.obstacles()[p.obstacle].motion().pose_at(time);
            let obstacle_part = scene.obstacle_part(p);
            let (lambda0, mu0) = match self.last_duals.get(&constraint_key(i, k, point)) {
                Some(d) => d.clone(),
                None => {
                    match separating_duals_placed(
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
                    }
                }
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
        constraints
    }

    /// Problem (13) with `constraints`, started at `current`; `b_bounded_below` as
    /// [`CollisionProblemData::b_bounded_below`].
    fn build(
        &self,
        current: &Timing,
        constraints: &[ActiveConstraint],
        b_bounded_below: bool,
    ) -> Result<CollisionNlp, CollisionError> {
        let (problem, settings, scene) = (self.problem, self.settings, self.scene);
        let data = CollisionProblemData {
            grid: problem.grid(),
            samples: problem.samples(),
            lowered: problem.lowered(),
            torque_scale: &self.torque_scale,
            sdot_start: problem.start_speed(),
            sdot_end: problem.end_speed(),
            gamma_t: settings.gamma_t,
            gamma_e: settings.gamma_e,
            start_delay: self.start_delay,
            b_bounded_below,
        };
        let obstacle_of = |pair: usize| {
            let obstacle = &scene.obstacles()[scene.pairs()[pair].obstacle];
            (
                Arc::clone(&self.obstacle_parts[pair]),
                obstacle.shared_motion(),
            )
        };
        build_collision_nlp(&data, &current.b, &current.t, constraints, &obstacle_of)
    }

    /// The timing of the solution `x` of `nlp`: from e = ṡ (b = e²), the variables the node
    /// times t_k are tied to (where the robot nearly stops, t is very sensitive to b, and times
    /// recomputed from b alone would place the obstacles elsewhere than the NLP did), after the
    /// start delay t_0 when the robot may wait.
    fn timing_of(&self, nlp: &CollisionNlp, x: &[f64]) -> Result<Timing, ToppError> {
        let b: Vec<f64> = nlp.e.indices().map(|i| x[i] * x[i]).collect();
        let delay = if self.start_delay {
            x[nlp.t.at(0)].max(0.0)
        } else {
            0.0
        };
        Timing::new(self.problem.grid(), &b)?.delayed(delay)
    }

    /// Keeps the duals of the solution `x` for the next round's start.
    fn record_duals(&mut self, constraints: &[ActiveConstraint], nlp: &CollisionNlp, x: &[f64]) {
        for (c, (lambda, mu)) in constraints.iter().zip(&nlp.duals) {
            let l: Vec<f64> = lambda.indices().map(|i| x[i]).collect();
            let m: Vec<f64> = mu.indices().map(|i| x[i]).collect();
            self.last_duals
                .insert(constraint_key(c.pair, c.node, c.interior), (l, m));
        }
    }

    /// Constrains each `(pair, s)` of `seed`: the node at `s`, or both nodes of the interval
    /// that holds `s` and an interior point there.
    fn seed(&mut self, seed: &[(usize, f64)]) -> Result<(), CollisionError> {
        if seed.is_empty() {
            return Ok(());
        }
        let grid = self.problem.grid();
        let mut evaluator =
            ClearanceEvaluator::new(self.problem.model(), self.problem.path(), self.scene);
        for &(pair, s) in seed {
            if pair >= self.active.len() || !(0.0..=1.0).contains(&s) {
                continue;
            }
            let k = grid.interval_of(s);
            let ds = grid.step(k);
            let theta = (s - grid.nodes()[k]) / ds;
            if theta <= SEED_AT_NODE {
                self.active[pair][k] = true;
            } else if theta >= 1.0 - SEED_AT_NODE {
                self.active[pair][k + 1] = true;
            } else {
                let point = InteriorPoint {
                    theta,
                    ds,
                    clock: PointClock::Path,
                };
                self.push_interior(&mut evaluator, (pair, k, point), s, 0.0)?;
            }
        }
        Ok(())
    }

    /// Constrains each moment of `moments` from the first round: both nodes of its interval and
    /// a point on the time clock there.
    fn seed_moments(&mut self, moments: &[WaitMoment]) -> Result<(), CollisionError> {
        if moments.is_empty() {
            return Ok(());
        }
        let grid = self.problem.grid();
        let mut evaluator =
            ClearanceEvaluator::new(self.problem.model(), self.problem.path(), self.scene);
        for m in moments {
            let (pair, k) = (m.pair, m.interval);
            if pair >= self.active.len() || k >= grid.intervals() {
                continue;
            }
            let ds = grid.step(k);
            let point = InteriorPoint {
                theta: m.theta,
                ds,
                clock: PointClock::Time { phi: m.phi },
            };
            let s = grid.nodes()[k] + m.theta * ds;
            self.push_interior(&mut evaluator, (pair, k, point), s, m.extra_eps)?;
        }
        Ok(())
    }

    /// Adds the constraint of pair `pair` at `point` inside interval `k` (both nodes of the
    /// interval constrained too), the robot placed at path parameter `s` (the point's place),
    /// asking for `extra_eps` (m) beyond the pair's `ε`.
    fn push_interior(
        &mut self,
        evaluator: &mut ClearanceEvaluator,
        (pair, k, point): (usize, usize, InteriorPoint),
        s: f64,
        extra_eps: f64,
    ) -> Result<(), CollisionError> {
        self.active[pair][k] = true;
        self.active[pair][k + 1] = true;
        let poses = evaluator.place_at(s)?.to_vec();
        self.interior.push(InteriorConstraint {
            pair,
            interval: k,
            point,
            poses,
            extra_eps,
        });
        Ok(())
    }

    /// The interior points `(pair, s)` (the nodes follow from the collision intervals, which
    /// the next solve searches again).
    fn constrained_points(&self) -> Vec<(usize, f64)> {
        let nodes = self.problem.grid().nodes();
        self.interior
            .iter()
            .map(|c| (c.pair, nodes[c.interval] + c.point.theta * c.point.ds))
            .collect()
    }

    /// Tightens where `scan` falls short ([`tighten`]) and places the new interior points;
    /// `false` when nothing falls short.
    fn tighten(&mut self, scan: &ClearanceScan, timing: &Timing) -> Result<bool, CollisionError> {
        let grid = self.problem.grid();
        let (scene, node_poses) = (self.scene, &self.node_poses);
        let mut evaluator =
            ClearanceEvaluator::new(self.problem.model(), self.problem.path(), self.scene);
        let mut place = |pair: usize, k: usize, s: f64| {
            let at_s = evaluator.place_at(s)?;
            Ok(point_placement(
                scene,
                (node_poses, at_s),
                timing,
                (pair, k, s),
            ))
        };
        let tightening = tighten(
            scan,
            self.scene,
            self.settings,
            grid,
            (&mut self.active, &mut self.extra_eps),
            &mut self.interior,
            &mut place,
        )?;
        for new in tightening.new_interior {
            let s = grid.nodes()[new.interval] + new.point.theta * new.point.ds;
            let point = (new.pair, new.interval, new.point);
            self.push_interior(&mut evaluator, point, s, new.extra_eps)?;
        }
        Ok(tightening.changed)
    }
}
