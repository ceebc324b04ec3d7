//! How the errors of the library's steps become scenario errors: limits the path cannot
//! satisfy point at the robot's `limits` (file:line), a solver that cannot run names the robot.

use super::error::{ScenarioError, Source};
use super::Scenario;
use crate::collision::CollisionError;
use crate::nlp::SolveError;
use crate::topp::ToppError;

impl Scenario {
    pub(super) fn source(&self) -> Source<'_> {
        Source::new(&self.text, &self.file)
    }

    /// The error for a free-space failure of robot `r`.
    pub(super) fn topp_error(&self, r: usize, e: ToppError) -> ScenarioError {
        let robot = &self.robots[r].name;
        match e {
            ToppError::GravityExceedsTorque { ref joint_name, .. } => {
                let src = self.source();
                let field = format!("robots[{r}].limits.torque.{joint_name}");
                let field = if src.span_of(&field) != src.span_of(&format!("robots[{r}]")) {
                    field
                } else {
                    format!("robots[{r}].limits")
                };
                ScenarioError::Infeasible {
                    location: src.location_of(src.span_of(&field).start),
                    field,
                    robot: robot.clone(),
                    message: e.to_string(),
                }
            }
            ToppError::PointInadmissible { .. }
            | ToppError::BoundarySpeed { .. }
            | ToppError::NotControllable { .. } => {
                let src = self.source();
                let field = format!("robots[{r}].limits");
                ScenarioError::Infeasible {
                    location: src.location_of(src.span_of(&field).start),
                    field,
                    robot: robot.clone(),
                    message: e.to_string(),
                }
            }
            ToppError::Solver(e) => self.solver_error(r, e),
            ToppError::Nlp(e) => ScenarioError::Solver {
                robot: robot.clone(),
                message: e.to_string(),
            },
            ToppError::NotSolved { .. } => ScenarioError::Solver {
                robot: robot.clone(),
                message: e.to_string(),
            },
            ToppError::InvalidSetting { .. } | ToppError::Evaluation { .. } => self
                .source()
                .invalid(&format!("robots[{r}]"), e.to_string()),
        }
    }

    pub(super) fn solver_error(&self, r: usize, e: SolveError) -> ScenarioError {
        ScenarioError::Solver {
            robot: self.robots[r].name.clone(),
            message: e.to_string(),
        }
    }

    pub(super) fn collision_error(&self, r: usize, e: CollisionError) -> ScenarioError {
        match e {
            CollisionError::FreeSpace(e) => self.topp_error(r, e),
            CollisionError::Solver(e) => self.solver_error(r, e),
            CollisionError::InvalidSetting { .. } => self
                .source()
                .invalid(&format!("robots[{r}]"), e.to_string()),
            other => ScenarioError::Solver {
                robot: self.robots[r].name.clone(),
                message: other.to_string(),
            },
        }
    }
}
