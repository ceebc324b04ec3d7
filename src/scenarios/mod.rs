//! Reference scenarios of the paper's experiments, built in so that examples, tests and
//! benchmarks share one definition (figures from `shared/scenarios/*.md`).

pub mod box_conveyor;
pub mod two_robots;
