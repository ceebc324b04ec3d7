//! Progress of a scenario solve or check: the phases of each robot, the events a caller sees,
//! and the one-line summaries they carry.

use crate::collision::{
    CollisionScene, CollisionSolution, CollisionStatus, CriticalRanges, PairSpec,
};
use crate::nlp::{IterationRecord, SolveStatus};
use crate::topp::{FreeSpaceMotion, FreeSpaceSolution};

use super::result::RobotResult;

/// A phase of the solve of one robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Phase {
    /// The free-space problem (5): the reference timing.
    FreeSpace,
    /// Algorithm I's collision-free start and interval search from the free-space timing: the
    /// critical pairs and `s`-intervals ([`super::Scenario::check`]; `solve` reports them with the
    /// collision solve, which runs the same search).
    Intervals,
    /// The collision problem (13), all solve–certify rounds (iteration events come from here).
    CollisionSolve,
    /// The fine-grid certification of the final motion (clearances and limits).
    Certification,
}

impl std::fmt::Display for Phase {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Phase::FreeSpace => "free space",
            Phase::Intervals => "intervals",
            Phase::CollisionSolve => "collision solve",
            Phase::Certification => "certification",
        })
    }
}

/// Progress of [`super::Scenario::solve`] and [`super::Scenario::check`].
#[derive(Debug, Clone, PartialEq)]
pub enum ProgressEvent {
    /// A phase of a robot starts.
    Started {
        /// The robot.
        robot: String,
        /// The phase.
        phase: Phase,
    },
    /// A phase of a robot ended; `summary` is one line of text (e.g. `T = 0.8752 s, 10
    /// iterations`).
    Finished {
        /// The robot.
        robot: String,
        /// The phase.
        phase: Phase,
        /// What came out.
        summary: String,
    },
    /// One Ipopt iteration of the collision solve.
    Iteration {
        /// The robot.
        robot: String,
        /// Solve–certify round, from 1.
        round: usize,
        /// Ipopt's iteration record.
        record: IterationRecord,
    },
}

/// One line on a free-space motion that Algorithm I starts from: its limits are checked with
/// the answer, where it is the answer.
pub(super) fn free_space_motion_summary(free: &FreeSpaceMotion) -> String {
    solve_line(free.duration, free.iterations, free.status)
}

/// One line on a checked free-space solution: the solve and the limits' verdict.
pub(super) fn free_space_summary(free: &FreeSpaceSolution) -> String {
    format!(
        "{}{}",
        solve_line(free.duration, free.iterations, free.status),
        if free.is_certified() {
            ", limits certified"
        } else {
            ", limits NOT certified"
        }
    )
}

fn solve_line(duration: f64, iterations: usize, status: SolveStatus) -> String {
    format!("T = {duration:.4} s, {iterations} iterations, {status:?}")
}

/// One line on the collision solve of `solution` for `scene`'s pairs.
pub(super) fn collision_solve_summary(
    solution: &CollisionSolution,
    scene: &CollisionScene,
) -> String {
    if solution.rounds.is_empty() {
        return match solution.status {
            CollisionStatus::Certified => format!(
                "no collision solve: {}; {}",
                if solution.intervals.iter().all(|c| c.at_rest) {
                    "every obstacle is at rest and clear of the path"
                } else {
                    "the free-space motion keeps every clearance"
                },
                ranges_summary(
                    scene
                        .pairs()
                        .iter()
                        .zip(&solution.intervals)
                        .map(pair_ranges)
                )
            ),
            _ => format!(
                "no collision solve: {:?}: {}",
                solution.status, solution.message
            ),
        };
    }
    let start = if let Some(pause) = solution.start_pause {
        format!(
            "start: the time-optimal motion with a pause of {:.3} s at s = {:.3}",
            pause.seconds, pause.s
        )
    } else if solution.start_delay > 0.0 {
        format!(
            "start: the free-space motion after waiting {:.3} s at s = 0",
            solution.start_delay
        )
    } else if solution.start_slowdown.is_finite() {
        format!(
            "start {:.2}x slower than free space",
            solution.start_slowdown
        )
    } else {
        "cold start at a constant path speed".to_string()
    };
    // Without intervals every moving pair has the range [0, 1]: every node.
    let constrained = ranges_summary(
        scene
            .pairs()
            .iter()
            .zip(&solution.intervals)
            .map(pair_ranges),
    );
    format!(
        "{:?}, {} iterations in {} round(s), {:.2} s in the solver; {start}; {constrained}",
        solution.status,
        solution.iterations,
        solution.rounds.len(),
        solution.solve_seconds,
    )
}

/// What [`ranges_summary`] says of one pair.
pub(super) struct PairRanges<'a> {
    pub name: &'a str,
    pub ranges: &'a [(f64, f64)],
    pub at_rest: bool,
    pub min_distance: f64,
}

fn pair_ranges<'a>((p, c): (&'a PairSpec, &'a CriticalRanges)) -> PairRanges<'a> {
    PairRanges {
        name: &p.name,
        ranges: &c.ranges,
        at_rest: c.at_rest,
        min_distance: c.min_distance,
    }
}

/// `intervals pair: s in [a, b], …; pair: never critical; pair: at rest, …`: where the pairs
/// are constrained.
pub(super) fn ranges_summary<'a>(pairs: impl Iterator<Item = PairRanges<'a>>) -> String {
    let parts: Vec<String> = pairs
        .map(|p| {
            let ranges = if p.at_rest {
                format!(
                    "at rest, never constrained (min {:.5} m over the path)",
                    p.min_distance
                )
            } else if p.ranges.is_empty() {
                "never critical".to_string()
            } else {
                format_ranges(p.ranges)
            };
            format!("{}: {ranges}", p.name)
        })
        .collect();
    if parts.is_empty() {
        "no pair".to_string()
    } else {
        format!("intervals {}", parts.join("; "))
    }
}

pub(super) fn certification_summary(r: &RobotResult) -> String {
    let mut s = format!("{:?}", r.status);
    if r.duration.is_finite() {
        s.push_str(&format!(", T = {:.4} s", r.duration));
    }
    if !r.clearances.is_empty() {
        s.push_str(&format!(", min clearance {:.5} m", r.min_clearance()));
    }
    s.push_str(&format!(
        ", worst limit excess {:+.2e} (relative)",
        r.worst_limit_excess()
    ));
    if !r.message.is_empty() {
        s.push_str(&format!(" — {}", r.message));
    }
    s
}

/// `s in [a, b], s in [c, d]`: ranges of the path parameter, two decimals.
pub fn format_ranges(ranges: &[(f64, f64)]) -> String {
    ranges
        .iter()
        .map(|(a, b)| format!("s in [{a:.2}, {b:.2}]"))
        .collect::<Vec<_>>()
        .join(", ")
}
