//! The `[problem]` and `[solver]` tables into the collision and free-space settings, and the
//! per-pair minimal distances of `problem.pairs`.

use super::obstacle::ObstacleSpec;
use super::{list, Resolver, R};
use crate::collision::{CollisionBackend, CollisionSettings};
use crate::scenario::file::{
    BackendEntry, LinearSolverEntry, PairEntry, ProblemEntry, SolverEntry,
};
use crate::scenario::settings::{check, free_space_backend_for, ipopt_options};
use crate::scenario::{ScenarioRobot, ScenarioSetting};
use crate::solvers::ipopt::LinearSolver;
use crate::topp::{FreeSpaceBackend, FreeSpaceSettings, GridSpec};

/// A per-pair minimal distance.
#[derive(Debug, Clone)]
pub(crate) struct PairOverride {
    pub robot: usize,
    pub body: usize,
    pub obstacle: usize,
    pub eps: f64,
}

/// The default distance, the settings of both problems, and the per-pair distances.
type ProblemSettings = (f64, CollisionSettings, FreeSpaceSettings, Vec<PairOverride>);

impl Resolver<'_> {
    /// The value of `setting` checked by its shared check (the setters of
    /// [`crate::scenario::Scenario`] use the same one), the error at its field.
    fn setting<T>(&self, setting: ScenarioSetting, checked: Result<T, String>) -> R<T> {
        checked.map_err(|reason| self.invalid(setting.field(), reason))
    }

    pub(super) fn problem(
        &self,
        p: &ProblemEntry,
        s: &SolverEntry,
        robots: &[ScenarioRobot],
        obstacles: &[ObstacleSpec],
    ) -> R<ProblemSettings> {
        let at = |f: &str| format!("problem.{f}");
        let intervals = self.setting(
            ScenarioSetting::Intervals,
            check::intervals(p.intervals.into()),
        )?;
        let eps = self.setting(ScenarioSetting::Eps, check::eps(p.eps))?;
        let gamma_t = self.setting(ScenarioSetting::GammaT, check::weight(p.gamma_t))?;
        let gamma_e = self.setting(ScenarioSetting::GammaE, check::weight(p.gamma_e))?;
        let start_speed = self.non_negative(&at("start_speed"), p.start_speed, "speed")?;
        let end_speed = self.non_negative(&at("end_speed"), p.end_speed, "speed")?;
        if p.coarse_intervals < 1 || p.coarse_intervals > 10_000 {
            return Err(self.invalid(
                &at("coarse_intervals"),
                format!("{} must be between 1 and 10000", p.coarse_intervals),
            ));
        }
        let margin = self.non_negative(&at("interval_margin"), p.interval_margin, "margin")?;
        let clearance_tolerance = self.non_negative(
            &at("clearance_tolerance"),
            p.clearance_tolerance,
            "tolerance",
        )?;
        let limit_tolerance =
            self.non_negative(&at("limit_tolerance"), p.limit_tolerance, "tolerance")?;
        if p.max_rounds < 1 || p.max_rounds > 100 {
            return Err(self.invalid(
                &at("max_rounds"),
                format!("{} must be between 1 and 100", p.max_rounds),
            ));
        }
        let coarse_grid = match p.coarse_grid {
            0 => None,
            n if (2..=100_000).contains(&n) => Some(n as usize),
            n => {
                return Err(self.invalid(
                    &at("coarse_grid"),
                    format!("{n} must be 0 (no coarse solve) or between 2 and 100000 intervals"),
                ))
            }
        };
        let grid = GridSpec::Uniform(intervals);
        // The robots without pairs; their backend goes with the collision backend (`solver`).
        let mut free_space = FreeSpaceSettings {
            grid,
            start_speed,
            end_speed,
            tolerance: limit_tolerance,
            ..FreeSpaceSettings::default()
        };
        // Algorithm I's free-space step: the same problem, solved natively.
        let mut collision = CollisionSettings {
            free_space: FreeSpaceSettings {
                backend: FreeSpaceBackend::Reachability,
                ..free_space.clone()
            },
            gamma_t,
            gamma_e,
            use_intervals: p.use_intervals,
            coarse_intervals: p.coarse_intervals as usize,
            interval_margin: margin,
            clearance_tolerance,
            max_rounds: p.max_rounds as usize,
            coarse_grid,
            ..CollisionSettings::default()
        };
        self.solver(s, &mut collision, &mut free_space)?;
        let pairs = self.pairs(&p.pairs, robots, obstacles)?;
        Ok((eps, collision, free_space, pairs))
    }

    /// The `[solver]` table into the Ipopt options of both problems and the work limit.
    fn solver(
        &self,
        s: &SolverEntry,
        collision: &mut CollisionSettings,
        free_space: &mut FreeSpaceSettings,
    ) -> R<()> {
        // The backend of problem (13), and with it that of problem (5) for the robots without
        // pairs.
        if let Some(entry) = s.backend {
            collision.backend = match entry {
                BackendEntry::Native => CollisionBackend::native(),
                BackendEntry::NativeThenIpopt => CollisionBackend::native_then_ipopt(),
                BackendEntry::Ipopt => CollisionBackend::ipopt(),
            };
        }
        free_space.backend =
            free_space_backend_for(&collision.backend, FreeSpaceBackend::default_ipopt());
        if let Some(m) = s.max_iterations {
            let m = self.setting(
                ScenarioSetting::MaxIterations,
                check::max_iterations(m.into()),
            )?;
            for options in ipopt_options(collision, free_space) {
                options.max_iterations = m;
            }
            collision.backend.set_max_iterations(m);
        }
        if let Some(t) = s.tolerance {
            let t = self.positive("solver.tolerance", t, "tolerance")?;
            for options in ipopt_options(collision, free_space) {
                options.tolerance = t;
            }
            collision.backend.set_tolerance(t);
        }
        if let Some(seconds) = s.max_seconds {
            let seconds = self.positive("solver.max_seconds", seconds, "time limit")?;
            collision.work_limit.max_seconds = seconds;
        }
        let max_seconds = collision.work_limit.max_seconds;
        collision.backend.set_max_seconds(max_seconds);
        if let Some(solver) = s.linear_solver {
            let solver = match solver {
                LinearSolverEntry::Mumps => LinearSolver::Mumps,
                LinearSolverEntry::Ldlt => LinearSolver::Ldlt,
            };
            for options in ipopt_options(collision, free_space) {
                options.linear_solver = solver;
            }
        }
        if let Some(l) = s.print_level {
            let l = self.setting(ScenarioSetting::PrintLevel, check::print_level(l.into()))?;
            for options in ipopt_options(collision, free_space) {
                options.print_level = l;
            }
        }
        Ok(())
    }

    /// `problem.pairs`: each entry's distance for every pair it names (a robot that avoids the
    /// obstacle and has the body).
    fn pairs(
        &self,
        entries: &[PairEntry],
        robots: &[ScenarioRobot],
        obstacles: &[ObstacleSpec],
    ) -> R<Vec<PairOverride>> {
        let mut pairs = Vec::new();
        for (k, e) in entries.iter().enumerate() {
            let at = |f: &str| format!("problem.pairs[{k}].{f}");
            let eps = self.non_negative(&at("eps"), e.eps, "eps")?;
            let candidates: Vec<usize> = match &e.robot {
                Some(name) => {
                    vec![robots.iter().position(|r| &r.name == name).ok_or_else(|| {
                        self.invalid(
                            &at("robot"),
                            format!(
                                "no robot named `{name}`; the robots are {}",
                                list(robots.iter().map(|r| r.name.as_str()))
                            ),
                        )
                    })?]
                }
                None => (0..robots.len()).collect(),
            };
            let obstacle = obstacles
                .iter()
                .position(|o| o.name == e.obstacle)
                .ok_or_else(|| {
                    self.invalid(
                        &at("obstacle"),
                        format!(
                            "no obstacle named `{}`; the obstacles are {}",
                            e.obstacle,
                            list(obstacles.iter().map(|o| o.name.as_str()))
                        ),
                    )
                })?;
            let before = pairs.len();
            for r in candidates {
                let Some(body) = robots[r].bodies.iter().position(|b| b.name() == e.body) else {
                    continue;
                };
                if !obstacles[obstacle].applies_to[r] {
                    if e.robot.is_some() {
                        return Err(self.invalid(
                            &at("obstacle"),
                            format!(
                                "obstacle `{}` does not apply to robot `{}`",
                                e.obstacle, robots[r].name
                            ),
                        ));
                    }
                    continue;
                }
                pairs.push(PairOverride {
                    robot: r,
                    body,
                    obstacle,
                    eps,
                });
            }
            if pairs.len() == before {
                return Err(self.invalid(
                    &at("body"),
                    format!(
                        "no robot that avoids obstacle `{}` has a body `{}`",
                        e.obstacle, e.body
                    ),
                ));
            }
        }
        Ok(pairs)
    }
}
