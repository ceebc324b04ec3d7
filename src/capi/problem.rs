//! The safe side of the C API: a validated scenario, the options a C caller set on it, and the
//! outcome of its last solve. No raw pointer reaches this module.
//!
//! An option goes through the scenario's validated setter ([`Scenario::set_intervals`], ...),
//! which checks it with the check the file's value gets; the scenario is not read again.

use std::path::Path;

use super::codes::{ToppathCode, ToppathReplanStatus, ToppathStatus};
use super::last_error::CapiError;
use super::online::{EstimateArgs, Online};
use crate::nlp::SolveStatus;
use crate::replan::{ExecutedState, Plan};
use crate::scenario::{
    ErrorClass, RobotResult, RobotStatus, Scenario, ScenarioError, ScenarioPath, ScenarioResult,
};
use crate::topp::{controller_times, JointState, MotionEvaluator};

/// Largest number of samples one robot's motion is sampled at (a guard against a rate that
/// would exhaust memory): 10⁷, e.g. 10 s at 1 MHz.
pub(crate) const MAX_SAMPLES: usize = 10_000_000;

/// An option of the scenario that the C API sets, with its value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum ScenarioOption {
    /// `problem.intervals`: `N`.
    Intervals(usize),
    /// `problem.eps` (m): the default minimal distance (per-pair `problem.pairs` entries keep
    /// theirs).
    Eps(f64),
    /// `problem.gamma_t`.
    GammaT(f64),
    /// `problem.gamma_e`.
    GammaE(f64),
    /// `solver.max_iterations`.
    MaxIterations(usize),
    /// `solver.print_level`.
    PrintLevel(i64),
    /// `solver.backend`.
    Solver(super::ToppathSolver),
}

/// Where the last solve stands.
#[derive(Debug)]
enum SolveState {
    /// Not solved since creation or since the last option change.
    NotSolved,
    /// Solved: a status per robot.
    Solved(ScenarioResult),
    /// [`Scenario::solve`] returned an error.
    Failed(ScenarioError),
}

/// The content of a `ToppathProblem` handle.
#[derive(Debug)]
pub(crate) struct Problem {
    /// The scenario with the options set so far.
    scenario: Scenario,
    state: SolveState,
    /// The obstacle estimates and the plans of online re-planning.
    online: Online,
}

impl Problem {
    /// Reads and validates the scenario file at `path` (relative paths in it are relative to
    /// its folder), as [`Scenario::from_path`] does.
    pub fn from_file(path: &Path) -> Result<Problem, CapiError> {
        let scenario = Scenario::from_path(path).map_err(scenario_error)?;
        Ok(Problem::new(scenario))
    }

    /// Validates scenario `text` (see [`Scenario::from_str`]).
    pub fn from_text(text: &str, base_dir: &Path, label: &str) -> Result<Problem, CapiError> {
        let scenario = Scenario::from_str(text, base_dir, label).map_err(scenario_error)?;
        Ok(Problem::new(scenario))
    }

    fn new(scenario: Scenario) -> Problem {
        Problem {
            scenario,
            state: SolveState::NotSolved,
            online: Online::default(),
        }
    }

    /// Sets `option` through the scenario's validated setter; discards the results of an
    /// earlier solve and the re-plans (the obstacle estimates stay). On error
    /// (`InvalidArgument`, the setter's message) nothing changes.
    pub fn set_option(&mut self, option: ScenarioOption) -> Result<(), CapiError> {
        let s = &mut self.scenario;
        match option {
            ScenarioOption::Intervals(n) => s.set_intervals(n),
            ScenarioOption::Eps(v) => s.set_eps(v),
            ScenarioOption::GammaT(v) => s.set_gamma_t(v),
            ScenarioOption::GammaE(v) => s.set_gamma_e(v),
            ScenarioOption::MaxIterations(m) => s.set_max_iterations(m),
            ScenarioOption::PrintLevel(l) => s.set_print_level(l),
            ScenarioOption::Solver(solver) => {
                s.set_collision_backend(match solver {
                    super::ToppathSolver::Ipopt => crate::collision::CollisionBackend::ipopt(),
                    super::ToppathSolver::Native => crate::collision::CollisionBackend::native(),
                    super::ToppathSolver::NativeThenIpopt => {
                        crate::collision::CollisionBackend::native_then_ipopt()
                    }
                });
                Ok(())
            }
        }
        .map_err(|e| CapiError::new(ToppathCode::InvalidArgument, e.to_string()))?;
        self.state = SolveState::NotSolved;
        self.online.discard_plans();
        Ok(())
    }

    /// Solves every robot ([`Scenario::solve`], without progress reports). `Ok` when every
    /// robot got a status (certified or not); the error of the scenario otherwise. Either way
    /// [`Problem::status`] tells how it ended. Discards the re-plans (the obstacle estimates
    /// stay).
    pub fn solve(&mut self) -> Result<(), CapiError> {
        self.online.discard_plans();
        match self.scenario.solve(&mut |_| {}) {
            Ok(result) => {
                self.state = SolveState::Solved(result);
                Ok(())
            }
            Err(e) => {
                let error = scenario_error(e.clone());
                self.state = SolveState::Failed(e);
                Err(error)
            }
        }
    }

    /// The status of the whole scenario.
    pub fn status(&self) -> Result<ToppathStatus, CapiError> {
        match &self.state {
            SolveState::NotSolved => Err(not_solved()),
            SolveState::Failed(e) => Ok(match e.class() {
                ErrorClass::Input => ToppathStatus::InvalidInput,
                ErrorClass::Infeasible => ToppathStatus::Infeasible,
                ErrorClass::Solver | ErrorClass::Output => ToppathStatus::SolverFailed,
            }),
            SolveState::Solved(result) => Ok(result
                .robots
                .iter()
                .map(|r| robot_status(r.status))
                .max_by_key(|s| s.severity())
                .unwrap_or(ToppathStatus::Certified)),
        }
    }

    /// Number of robots of the scenario.
    pub fn robot_count(&self) -> usize {
        self.scenario.robots().len()
    }

    /// Checks robot index `robot`.
    fn check_index(&self, robot: usize) -> Result<usize, CapiError> {
        let count = self.robot_count();
        if robot < count {
            Ok(robot)
        } else {
            Err(CapiError::new(
                ToppathCode::IndexOutOfRange,
                format!(
                    "robot index {robot} is out of range: the scenario has {count} robot(s), \
                     indices 0 to {}",
                    count.saturating_sub(1)
                ),
            ))
        }
    }

    /// The name of robot `robot` (file order).
    pub fn robot_name(&self, robot: usize) -> Result<&str, CapiError> {
        let r = self.check_index(robot)?;
        Ok(self.scenario.robots()[r].name())
    }

    /// The number of joints (dof) of robot `robot`.
    pub fn robot_dof(&self, robot: usize) -> Result<usize, CapiError> {
        let r = self.check_index(robot)?;
        Ok(self.scenario.robots()[r].model().dof())
    }

    /// The result of the last solve.
    pub fn result(&self) -> Result<&ScenarioResult, CapiError> {
        match &self.state {
            SolveState::Solved(result) => Ok(result),
            SolveState::NotSolved => Err(not_solved()),
            SolveState::Failed(e) => Err(CapiError::new(
                ToppathCode::NotSolved,
                format!("no result: the last toppath_solve failed: {e}"),
            )),
        }
    }

    /// The result of robot `robot`.
    pub fn robot_result(&self, robot: usize) -> Result<&RobotResult, CapiError> {
        let r = self.check_index(robot)?;
        Ok(&self.result()?.robots[r])
    }

    /// The result of robot `robot`, which must have a motion.
    pub fn motion(&self, robot: usize) -> Result<&RobotResult, CapiError> {
        let r = self.robot_result(robot)?;
        if r.has_motion() && r.timing.duration().is_finite() {
            Ok(r)
        } else {
            Err(CapiError::new(
                ToppathCode::NoMotion,
                format!(
                    "robot `{}` has no motion: {:?}: {}",
                    r.name, r.status, r.message
                ),
            ))
        }
    }

    /// The number of samples of robot `robot`'s motion at `rate_hz`: times `0, 1/rate, ...`
    /// and `T` (see [`controller_times`]).
    pub fn sample_count(&self, robot: usize, rate_hz: f64) -> Result<usize, CapiError> {
        let r = self.motion(robot)?;
        Ok(sample_times(r, rate_hz)?.len())
    }

    /// The result of robot `robot` if its motion may be sampled: it has one, and it is
    /// certified unless `allow_uncertified` (`NotCertified` otherwise).
    pub fn sampleable_motion(
        &self,
        robot: usize,
        allow_uncertified: bool,
    ) -> Result<&RobotResult, CapiError> {
        let r = self.motion(robot)?;
        if r.is_certified() || allow_uncertified {
            Ok(r)
        } else {
            Err(CapiError::new(
                ToppathCode::NotCertified,
                format!(
                    "robot `{}`: the motion is not certified ({:?}: {}); it is not handed out \
                     as a result (toppath_sample_uncertified gives it for inspection)",
                    r.name, r.status, r.message
                ),
            ))
        }
    }

    /// Evaluates robot `robot`'s motion at `rate_hz` and hands each sample to `row` with its
    /// index, in time order (the values of [`RobotResult::sample`]); an uncertified motion only
    /// with `allow_uncertified` ([`Problem::sampleable_motion`]).
    pub fn for_each_sample(
        &self,
        robot: usize,
        rate_hz: f64,
        allow_uncertified: bool,
        mut row: impl FnMut(usize, &JointState),
    ) -> Result<(), CapiError> {
        let r = self.sampleable_motion(robot, allow_uncertified)?;
        let times = sample_times(r, rate_hz)?;
        let path: &ScenarioPath = r.path();
        let mut evaluator = MotionEvaluator::new(r.model(), path);
        for (i, t) in times.into_iter().enumerate() {
            let state = evaluator
                .joint_state(r.timing.state_at(t))
                .map_err(|e| CapiError::new(ToppathCode::Evaluation, e.to_string()))?;
            row(i, &state);
        }
        Ok(())
    }
}

impl Problem {
    /// Keeps the constant-velocity estimate `args` of a scenario obstacle for the re-plans
    /// (see [`Online::set_estimate`]); needs a solve (the obstacles are those of its scenes).
    pub fn set_obstacle_estimate(&mut self, args: &EstimateArgs) -> Result<(), CapiError> {
        let result = match &self.state {
            SolveState::Solved(result) => result,
            _ => return Err(needs_solve("set an obstacle estimate")),
        };
        self.online.set_estimate(result, args)
    }

    /// Re-plans robot `robot` from `state` against its solved scene with the estimates, under
    /// `budget_seconds` (see [`Online::replan`]).
    pub fn replan(
        &mut self,
        robot: usize,
        state: ExecutedState,
        budget_seconds: f64,
    ) -> Result<ToppathReplanStatus, CapiError> {
        let robot = self.check_index(robot)?;
        let result = match &self.state {
            SolveState::Solved(result) => result,
            _ => return Err(needs_solve("re-plan")),
        };
        self.online
            .replan(&self.scenario, result, robot, state, budget_seconds)
    }

    /// The plan robot `robot` executes (its latest certified re-plan).
    pub fn current_plan(&self, robot: usize) -> Result<&Plan, CapiError> {
        let robot = self.check_index(robot)?;
        self.online.current(robot)
    }

    /// The outcome of robot `robot`'s latest re-plan (certified or unsafe).
    pub fn last_replan(&self, robot: usize) -> Result<&Plan, CapiError> {
        let robot = self.check_index(robot)?;
        self.online.last(robot)
    }

    /// Robot `robot`'s current plan at time `t` (s, not before the plan's start).
    pub fn plan_sample(&self, robot: usize, t: f64) -> Result<JointState, CapiError> {
        let robot = self.check_index(robot)?;
        self.online.sample(self.result()?, robot, t)
    }
}

/// `NotSolved` for an online call (`what`) before a successful solve.
fn needs_solve(what: &str) -> CapiError {
    CapiError::new(
        ToppathCode::NotSolved,
        format!(
            "cannot {what} before a successful toppath_solve: the re-plans start from the \
             solved scenario's scenes (setting an option discards the solve)"
        ),
    )
}

/// The sample times of `r` at `rate_hz`, after checking the rate.
fn sample_times(r: &RobotResult, rate_hz: f64) -> Result<Vec<f64>, CapiError> {
    let duration = r.timing.duration();
    let invalid = |why: String| CapiError::new(ToppathCode::InvalidArgument, why);
    if !(rate_hz.is_finite() && rate_hz > 0.0) {
        return Err(invalid(format!(
            "rate_hz = {rate_hz}: the sampling rate must be a positive finite number (Hz)"
        )));
    }
    let count = (duration * rate_hz).floor() + 2.0;
    if count > MAX_SAMPLES as f64 {
        return Err(invalid(format!(
            "rate_hz = {rate_hz}: {count:.0} samples of T = {duration} s exceed the limit of \
             {MAX_SAMPLES}"
        )));
    }
    Ok(controller_times(duration, rate_hz))
}

/// The status of a robot.
fn robot_status(status: RobotStatus) -> ToppathStatus {
    match status {
        RobotStatus::Certified => ToppathStatus::Certified,
        RobotStatus::NotCertified => ToppathStatus::NotCertified,
        RobotStatus::CannotBeAvoided => ToppathStatus::CannotBeAvoided,
        RobotStatus::SolverFailed(SolveStatus::Infeasible) => ToppathStatus::Infeasible,
        RobotStatus::SolverFailed(_) => ToppathStatus::SolverFailed,
        RobotStatus::Skipped => ToppathStatus::Skipped,
    }
}

/// The per-robot status of robot `r`.
pub(crate) fn status_of(r: &RobotResult) -> ToppathStatus {
    robot_status(r.status)
}

fn not_solved() -> CapiError {
    CapiError::new(
        ToppathCode::NotSolved,
        "no result yet: call toppath_solve first (setting an option discards earlier results)",
    )
}

/// A scenario error as a C API error: its class decides the code, its text is the message.
fn scenario_error(e: ScenarioError) -> CapiError {
    let code = match e.class() {
        ErrorClass::Input => ToppathCode::InvalidInput,
        ErrorClass::Infeasible => ToppathCode::Infeasible,
        ErrorClass::Solver => ToppathCode::SolverFailed,
        // Solving writes nothing; an output error here would be a bug.
        ErrorClass::Output => ToppathCode::Internal,
    };
    CapiError::new(code, e.to_string())
}
