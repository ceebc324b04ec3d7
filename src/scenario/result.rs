//! The result of solving a scenario: per robot the status, the motion and its diagnostics.

use std::borrow::Cow;
use std::sync::Arc;

use crate::collision::{CollisionScene, PairClearance, RoundReport, StrategyReport};
use crate::nlp::SolveStatus;
use crate::robot::RobotModel;
use crate::topp::{
    controller_times, CheckReport, JointState, Limits, MotionEvaluator, Timing, ToppError,
};

use super::{OutputSettings, ScenarioPath};

/// How the solve of one robot ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum RobotStatus {
    /// Solved, and the independent fine-grid check certifies every limit and clearance.
    Certified,
    /// Solved, but a limit or clearance falls short on the fine grid.
    NotCertified,
    /// A static obstacle overlaps the path: no timing avoids it.
    CannotBeAvoided,
    /// The solver ended without a solution (its status is attached).
    SolverFailed(SolveStatus),
    /// Not solved: a robot whose solved motion it must avoid was not certified.
    Skipped,
}

impl RobotStatus {
    /// The CLI exit code of this status alone: 0 certified, 3 not certified / cannot be
    /// avoided / infeasible / skipped, 4 other solver failures.
    pub fn exit_code(self) -> i32 {
        match self {
            RobotStatus::Certified => 0,
            RobotStatus::NotCertified | RobotStatus::CannotBeAvoided | RobotStatus::Skipped => 3,
            RobotStatus::SolverFailed(SolveStatus::Infeasible) => 3,
            RobotStatus::SolverFailed(_) => 4,
        }
    }
}

/// The result of one robot. Times in s, distances in m, `T` in s, energies in s (torques
/// normalised by their limits, see [`crate::topp::FreeSpaceProblem::energy_of`]).
#[derive(Debug, Clone, serde::Serialize)]
pub struct RobotResult {
    /// The robot's name.
    pub name: String,
    /// How the solve ended.
    pub status: RobotStatus,
    /// What is missing when not certified (pair, where, by how much); empty otherwise.
    pub message: String,
    /// `true` when collision pairs were part of the problem (Algorithm I), `false` for a
    /// free-space solve.
    pub collision_problem: bool,
    /// Motion time `T` (s); NaN when there is no motion (cannot be avoided, skipped).
    pub duration: f64,
    /// Energy `Σ_k Σ_i (τ_ik / τ_max,i)² Δt_k` (s); NaN when there is no motion.
    pub energy: f64,
    /// Solver iterations of the final motion (all collision rounds, or the free-space solve).
    pub iterations: usize,
    /// Free-space `T` on the same grid and limits (s).
    pub free_space_duration: f64,
    /// Iterations of the free-space phase's solve (Ipopt with the scenario's solver options).
    pub free_space_iterations: usize,
    /// Wall time in the solver (s).
    pub solve_seconds: f64,
    /// Wall time of the whole robot (s).
    pub total_seconds: f64,
    /// Solve–certify rounds of Algorithm I from the start of the motion (empty for a
    /// free-space solve).
    pub rounds: Vec<RoundReport>,
    /// Every start Algorithm I tried, in order, with its outcome (empty for a free-space
    /// solve).
    pub strategies: Vec<StrategyReport>,
    /// How long the motion waits at rest at `s = 0` before it moves (s).
    pub start_delay: f64,
    /// Smallest clearance of each pair on the fine grid, with where (empty without pairs).
    pub clearances: Vec<PairClearance>,
    /// The limits the motion was solved and checked with (after the file's overrides).
    pub limits: Limits,
    /// The independent limit check of the motion (1 kHz and 10 per interval).
    pub check: CheckReport,
    /// The timing of the motion (grid values `s`, `b`, `a`, `t`).
    pub timing: Timing,
    /// The free-space timing.
    pub free_space_timing: Timing,
    #[serde(skip)]
    pub(crate) model: Arc<RobotModel>,
    #[serde(skip)]
    pub(crate) path: Arc<ScenarioPath>,
    #[serde(skip)]
    pub(crate) scene: Arc<CollisionScene>,
}

impl RobotResult {
    /// `true` only when certified.
    pub fn is_certified(&self) -> bool {
        self.status == RobotStatus::Certified
    }

    /// `true` when the timing is a motion to use or inspect (not for "cannot be avoided" and
    /// "skipped").
    pub fn has_motion(&self) -> bool {
        !matches!(
            self.status,
            RobotStatus::CannotBeAvoided | RobotStatus::Skipped
        )
    }

    /// The smallest clearance over all pairs (m), `+∞` without pairs.
    pub fn min_clearance(&self) -> f64 {
        self.clearances
            .iter()
            .map(|c| c.min_distance)
            .fold(f64::INFINITY, f64::min)
    }

    /// The largest relative limit excess over every checked limit (see
    /// [`crate::topp::check_trajectory`]): negative inside the limits (the margin left), zero on
    /// a limit, positive when violated.
    pub fn worst_limit_excess(&self) -> f64 {
        let c = &self.check;
        let mut worst = c.torque.relative_excess.max(c.velocity.relative_excess);
        if let Some(a) = &c.acceleration {
            worst = worst.max(a.relative_excess);
        }
        c.cartesian_speed
            .iter()
            .fold(worst, |w, s| w.max(s.relative_excess))
    }

    /// The robot model.
    pub fn model(&self) -> &Arc<RobotModel> {
        &self.model
    }

    /// The geometric path.
    pub fn path(&self) -> &Arc<ScenarioPath> {
        &self.path
    }

    /// The collision scene the robot was solved against (bodies, obstacles with their motions,
    /// pairs); empty pairs for a free-space solve.
    pub fn scene(&self) -> &Arc<CollisionScene> {
        &self.scene
    }

    /// The joint state of the certified motion at time `t` (s, clamped to `[0, T]`): `q`, `q̇`,
    /// `q̈`, `τ` (size `n`).
    ///
    /// # Errors
    /// [`SampleError::NotCertified`] when the motion is not certified (use
    /// [`RobotResult::joint_state_at_uncertified`] to inspect it), [`SampleError::NoMotion`]
    /// without a motion, [`SampleError::Evaluation`] if the path cannot be evaluated there.
    pub fn joint_state_at(&self, t: f64) -> Result<JointState, SampleError> {
        self.require_certified()?;
        self.joint_state_at_uncertified(t)
    }

    /// The joint states of the certified motion at `rate_hz` from 0 to `T` (the end included;
    /// [`controller_times`]).
    ///
    /// # Errors
    /// As [`RobotResult::joint_state_at`].
    pub fn sample(&self, rate_hz: f64) -> Result<Vec<JointState>, SampleError> {
        self.require_certified()?;
        self.sample_uncertified(rate_hz)
    }

    /// [`RobotResult::joint_state_at`] for any motion, certified or not: the caller opts in to
    /// a motion that may violate a limit or a clearance (to plot or diagnose it, never to
    /// send it to a robot without its own check).
    ///
    /// # Errors
    /// [`SampleError::NoMotion`] (cannot be avoided, skipped), [`SampleError::Evaluation`].
    pub fn joint_state_at_uncertified(&self, t: f64) -> Result<JointState, SampleError> {
        self.require_motion()?;
        let path: &ScenarioPath = &self.path;
        MotionEvaluator::new(&self.model, path)
            .joint_state(self.timing.state_at(t))
            .map_err(SampleError::Evaluation)
    }

    /// [`RobotResult::sample`] for any motion, certified or not (see
    /// [`RobotResult::joint_state_at_uncertified`]).
    ///
    /// # Errors
    /// As [`RobotResult::joint_state_at_uncertified`].
    pub fn sample_uncertified(&self, rate_hz: f64) -> Result<Vec<JointState>, SampleError> {
        Ok(self.motion_states(rate_hz)?.into_owned())
    }

    /// [`RobotResult::sample_uncertified`], borrowed from the limit check when it sampled this
    /// motion at this rate (the same states, computed once), else sampled here.
    pub(crate) fn motion_states(&self, rate_hz: f64) -> Result<Cow<'_, [JointState]>, SampleError> {
        self.require_motion()?;
        let times = controller_times(self.timing.duration(), rate_hz);
        let checked = self.check.ticks.as_deref().filter(|ticks| {
            ticks.rate_hz == rate_hz
                && ticks.states.len() == times.len()
                && ticks
                    .states
                    .iter()
                    .zip(&times)
                    .all(|(js, &t)| js.path == self.timing.state_at(t))
        });
        if let Some(ticks) = checked {
            return Ok(Cow::Borrowed(&ticks.states));
        }
        let path: &ScenarioPath = &self.path;
        let mut evaluator = MotionEvaluator::new(&self.model, path);
        times
            .into_iter()
            .map(|t| evaluator.joint_state(self.timing.state_at(t)))
            .collect::<Result<Vec<_>, _>>()
            .map(Cow::Owned)
            .map_err(SampleError::Evaluation)
    }

    fn require_motion(&self) -> Result<(), SampleError> {
        if self.has_motion() && self.timing.duration().is_finite() {
            Ok(())
        } else {
            Err(SampleError::NoMotion {
                robot: self.name.clone(),
                status: self.status,
                message: self.message.clone(),
            })
        }
    }

    fn require_certified(&self) -> Result<(), SampleError> {
        self.require_motion()?;
        if self.is_certified() {
            Ok(())
        } else {
            Err(SampleError::NotCertified {
                robot: self.name.clone(),
                status: self.status,
                message: self.message.clone(),
            })
        }
    }
}

/// Why [`RobotResult::sample`] or [`RobotResult::joint_state_at`] gave no joint states.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SampleError {
    /// The motion exists but is not certified: a limit or a clearance may be violated. The
    /// `_uncertified` methods give it to a caller who asks for it explicitly.
    #[error(
        "robot `{robot}`: the motion is not certified ({status:?}: {message}); it is not handed \
         out as a result (sample_uncertified / joint_state_at_uncertified give it for \
         inspection)"
    )]
    NotCertified {
        /// The robot.
        robot: String,
        /// Its status.
        status: RobotStatus,
        /// What is missing.
        message: String,
    },
    /// There is no motion: the obstacle cannot be avoided, or the robot was skipped.
    #[error("robot `{robot}` has no motion ({status:?}: {message})")]
    NoMotion {
        /// The robot.
        robot: String,
        /// Its status.
        status: RobotStatus,
        /// Why.
        message: String,
    },
    /// The path could not be evaluated at a sample time.
    #[error(transparent)]
    Evaluation(ToppError),
}

/// The result of [`crate::scenario::Scenario::solve`]: one [`RobotResult`] per robot, in file
/// order.
#[derive(Debug, Clone)]
pub struct ScenarioResult {
    /// The scenario's name.
    pub name: String,
    /// The scenario file label.
    pub file: String,
    /// Per robot, in file order.
    pub robots: Vec<RobotResult>,
    /// Robot indices in the order they were solved.
    pub solve_order: Vec<usize>,
    /// Wall time of the whole solve (s).
    pub total_seconds: f64,
    pub(crate) output: OutputSettings,
    pub(crate) eps: f64,
}

impl ScenarioResult {
    /// `true` when every robot is certified.
    pub fn is_certified(&self) -> bool {
        self.robots.iter().all(RobotResult::is_certified)
    }

    /// The CLI exit code: 0 when every robot is certified, otherwise the largest code of the
    /// robots' statuses ([`RobotStatus::exit_code`]: 3 not certified / cannot be avoided, 4
    /// solver failure).
    pub fn exit_code(&self) -> i32 {
        self.robots
            .iter()
            .map(|r| r.status.exit_code())
            .max()
            .unwrap_or(0)
    }

    /// The result of robot `name`.
    pub fn robot(&self, name: &str) -> Option<&RobotResult> {
        self.robots.iter().find(|r| r.name == name)
    }

    /// The output settings of the scenario.
    pub fn output_settings(&self) -> &OutputSettings {
        &self.output
    }
}
