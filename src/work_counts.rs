//! Counts of the expensive steps done on the calling thread: path samplings ([`crate::topp::sample_path`])
//! and free-space solves (problem (5), any backend). They make "each piece of work is done once"
//! testable: a scenario solve samples each robot's path once and solves its problem (5) once
//! (`tests/pipeline_work.rs`). Counting costs one thread-local increment per step.

use std::cell::Cell;

/// Steps counted since the thread started (see [`counts`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct WorkCounts {
    /// Calls of [`crate::topp::sample_path`]: the path and its dynamics at every node and
    /// midpoint of a grid.
    pub path_samplings: usize,
    /// Solves of problem (5), by any backend.
    pub free_space_solves: usize,
}

impl std::ops::Sub for WorkCounts {
    type Output = WorkCounts;

    /// The steps between two [`counts`].
    fn sub(self, earlier: WorkCounts) -> WorkCounts {
        WorkCounts {
            path_samplings: self.path_samplings - earlier.path_samplings,
            free_space_solves: self.free_space_solves - earlier.free_space_solves,
        }
    }
}

thread_local! {
    static COUNTS: Cell<WorkCounts> = const { Cell::new(WorkCounts { path_samplings: 0, free_space_solves: 0 }) };
}

/// The steps done so far on this thread; the difference of two calls counts the steps between.
pub fn counts() -> WorkCounts {
    COUNTS.with(Cell::get)
}

pub(crate) fn count_path_sampling() {
    COUNTS.with(|c| {
        let mut v = c.get();
        v.path_samplings += 1;
        c.set(v);
    });
}

pub(crate) fn count_free_space_solve() {
    COUNTS.with(|c| {
        let mut v = c.get();
        v.free_space_solves += 1;
        c.set(v);
    });
}
