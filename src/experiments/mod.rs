//! The paper's experiments as built-in scenes (robots, paths, obstacles, settings), so that
//! examples, tests and benchmarks share one definition (figures from `shared/scenarios/*.md`).

pub mod box_conveyor;
pub mod two_robots;
