//! An up-front estimate of the work of problem (13), so that a problem out of reach (a grid
//! near the largest `N` with a moving obstacle, thousands of pairs) is refused with the estimate
//! and what to change, instead of running for minutes and then failing.
//!
//! The model counts the NLP of [`super::transcription`] when every moving pair is constrained
//! at every node (the most the rounds can reach; the intervals of Algorithm I usually constrain
//! fewer):
//! - per node, `b, e, t` and the limit rows, and per (pair, node) the duals `λ` (one per robot
//!   face), `μ` (one per obstacle face) and `w` (3), with 8 constraint rows; the KKT system is
//!   block-banded with one block of `k` rows per node;
//! - memory: the factor of a block-banded LDLᵀ, `3 k²` numbers of 8 bytes per node (the block,
//!   its coupling to the next node, and the solver's workspace);
//! - time: the iterations grow with the grid, and an iteration costs a fixed part plus a part
//!   per node that grows as `k³` (dense blocks) once the blocks are larger than the box's. Each
//!   solver has its own measured constants ([`SolverSpeed`]).
//!
//! Ipopt's constants were measured with Debian's Ipopt 3.11.9 + MUMPS on this project's 2-core
//! machine (2026-12-17, `cargo run --release --example bench_collision -- --work`):
//! box_conveyor (one pair, tube of 10 faces against a box of 6, `k = 37`) took 66 iterations
//! and 0.21 s at N = 50, 1181 iterations and 42 s at N = 1000: `max(60, 1.2 N)` iterations.
//! The native method's (2026-12-18, `bench_kkt --scaling`, box_conveyor row 1 from the
//! 50-interval grid's motion): 335, 553, 601 and 1503 iterations at N = 200, 500, 1000 and
//! 5000 (24, 25, 19 and 21 `√N`, the first fine round about two thirds of them), 5.6 ms per
//! iteration at N = 1000 and 53 ms at N = 5000 (the factor outgrows the caches): `25 √N`
//! iterations at 11 µs per node. Since the waits of fine grids are constrained in time and
//! moved from the coarse motion (BENCHMARKS.md §18, §19), box_conveyor takes far fewer (112 at
//! N = 1000, 163 at N = 5000), two_robots B about as many (640 at N = 1000): the constants are
//! kept.
//!
//! With a coarse grid ([`super::CollisionSettings::coarse_grid`]) a fine round that stops at the
//! iteration limit leaves the coarse grid's certified motion as the answer: such a solve does
//! not fail late, and only its time and memory are limited.

use super::coarse::starts_from_coarse_grid;
use super::scene::CollisionScene;
use super::settings::{CollisionBackend, CollisionSettings};

/// `0.2 s`, `17 min`, `3.1 h`.
fn duration_text(seconds: f64) -> String {
    if seconds < 120.0 {
        format!("{seconds:.1} s")
    } else if seconds < 7200.0 {
        format!("{:.0} min", seconds / 60.0)
    } else {
        format!("{:.1} h", seconds / 3600.0)
    }
}

/// Whose measured speed a [`WorkEstimate`] assumes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum SolverSpeed {
    /// Ipopt with MUMPS (or the LDLᵀ registered as its MA27: fewer seconds, the same
    /// iterations; the estimate keeps MUMPS's).
    Ipopt,
    /// toppath's interior-point method (alone, or with Ipopt as its fallback).
    Native,
}

impl SolverSpeed {
    /// The speed of `backend`: the native method's when it runs first.
    pub fn of(backend: &CollisionBackend) -> Self {
        match backend {
            CollisionBackend::Ipopt(_) => SolverSpeed::Ipopt,
            CollisionBackend::Native(_) | CollisionBackend::NativeThenIpopt(..) => {
                SolverSpeed::Native
            }
        }
    }

    /// Solver iterations over all rounds on `intervals` grid intervals.
    fn iterations(self, intervals: usize) -> f64 {
        let n = intervals as f64;
        match self {
            // box_conveyor: 1181 at N = 1000, 66 at N = 50
            SolverSpeed::Ipopt => (1.2 * n).max(60.0),
            SolverSpeed::Native => (25.0 * n.sqrt()).max(60.0),
        }
    }

    /// The share of all rounds' iterations that the first round takes (box_conveyor at
    /// N = 1000: Ipopt 0.6; native 0.67, 0.64 at N = 5000); a problem whose first round is
    /// estimated above the iteration limit would run to that limit and fail (Ipopt at
    /// N = 2000: 1000 iterations, then `IterationLimit`).
    fn first_round_share(self) -> f64 {
        match self {
            SolverSpeed::Ipopt => 0.6,
            SolverSpeed::Native => 0.7,
        }
    }

    /// Seconds of an iteration that do not grow with the grid (solver, callbacks).
    fn seconds_per_iteration(self) -> f64 {
        match self {
            SolverSpeed::Ipopt => 2.2e-3,
            // box_conveyor row 1 at N = 50: 0.23 ms per iteration in all
            SolverSpeed::Native => 2e-4,
        }
    }

    /// Seconds per node and iteration at blocks of [`REFERENCE_BLOCK`] rows or fewer.
    fn seconds_per_node_iteration(self) -> f64 {
        match self {
            SolverSpeed::Ipopt => 3.3e-5,
            // 53 ms per iteration at N = 5000 (5.6 ms at N = 1000)
            SolverSpeed::Native => 1.1e-5,
        }
    }
}

/// What an estimate assumes about the solve: whose speed, and the coarse grid whose certified
/// motion a fine grid falls back on ([`super::CollisionSettings::coarse_grid`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct SolveBasis {
    /// The solver's speed.
    pub speed: SolverSpeed,
    /// The coarse grid (intervals), when there is one.
    pub coarse_grid: Option<usize>,
}

impl SolveBasis {
    /// The basis of a solve with `settings`.
    pub fn of(settings: &CollisionSettings) -> Self {
        SolveBasis {
            speed: SolverSpeed::of(&settings.backend),
            coarse_grid: settings.coarse_grid,
        }
    }
}

/// A problem whose first round is estimated above the iteration limit is refused when reaching
/// that limit takes longer than this (s): a deliberately small limit (a quick look at an
/// unfinished solve) stays allowed, a solve that would run for minutes and then fail does not.
const LONGEST_FAILING_SOLVE: f64 = 30.0;
/// The KKT block of box_conveyor per node (rows): 3 + 7 limit rows + 10 + 6 + 3 duals + 8.
const REFERENCE_BLOCK: f64 = 37.0;

/// The size and cost of problem (13) before it is built (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct WorkEstimate {
    /// Grid intervals `N`.
    pub intervals: usize,
    /// Pairs whose obstacle moves (pairs at rest never enter the NLP).
    pub moving_pairs: usize,
    /// Variables with every moving pair constrained at every node.
    pub variables: usize,
    /// Constraint rows, likewise.
    pub constraints: usize,
    /// Rows of the KKT block of one node.
    pub block_rows: usize,
    /// Memory of the factorised KKT system (bytes).
    pub memory_bytes: f64,
    /// Solver iterations over all rounds.
    pub iterations: f64,
    /// Solver iterations of the first round (the largest one).
    pub first_round_iterations: f64,
    /// Solve time (s) on a machine like the one of the measurements.
    pub seconds: f64,
    #[serde(skip)]
    counts: Counts,
}

/// The most work a collision solve may take: a problem whose [`WorkEstimate`] exceeds it is
/// refused before it is built ([`TooMuchWork`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct WorkLimit {
    /// Estimated solve time (s). Default 600 (box_conveyor: N = 50 takes 0.2 s, N = 1000 about
    /// 40 s, N = 5000 an estimated 17 minutes).
    pub max_seconds: f64,
    /// Estimated memory (bytes). Default 4 GiB.
    pub max_memory_bytes: f64,
}

impl Default for WorkLimit {
    fn default() -> Self {
        Self {
            max_seconds: 600.0,
            max_memory_bytes: 4.0 * GIB,
        }
    }
}

/// Bytes in a GiB.
const GIB: f64 = 1024.0 * 1024.0 * 1024.0;

impl WorkEstimate {
    /// The estimate for the moving pairs of `scene` (its pairs whose obstacle is not at rest)
    /// on `intervals` grid intervals, for a robot of `dof` joints, solved on `basis`.
    pub fn of(
        scene: &CollisionScene,
        intervals: usize,
        dof: usize,
        basis: SolveBasis,
    ) -> WorkEstimate {
        Self::for_pairs(
            scene
                .pairs()
                .iter()
                .filter(|p| scene.obstacles()[p.obstacle].motion().rest_pose().is_none())
                .map(|p| {
                    (
                        scene.robot_part(p).num_faces(),
                        scene.obstacle_part(p).num_faces(),
                    )
                }),
            intervals,
            dof,
            basis,
        )
    }

    /// The estimate for moving pairs given by their face counts `(robot part, obstacle part)`.
    pub fn for_pairs(
        face_counts: impl IntoIterator<Item = (usize, usize)>,
        intervals: usize,
        dof: usize,
        basis: SolveBasis,
    ) -> WorkEstimate {
        let (mut moving_pairs, mut dual_variables) = (0, 0);
        for (robot_faces, obstacle_faces) in face_counts {
            moving_pairs += 1;
            dual_variables += robot_faces + obstacle_faces + 3;
        }
        Counts {
            moving_pairs,
            dual_variables,
            dof,
            basis,
        }
        .estimate(intervals)
    }

    /// `Err` with the estimate, the limit and the largest grid that fits when the estimate
    /// exceeds `limit`: its time or memory, or (without a coarse grid to fall back on) a first
    /// round above `max_iterations` (the solver's iteration limit, which would stop the solve
    /// without a solution) that takes more than 30 s to reach.
    ///
    /// # Errors
    /// [`TooMuchWork`].
    pub fn check(&self, limit: &WorkLimit, max_iterations: usize) -> Result<(), Box<TooMuchWork>> {
        if self.fits(limit, max_iterations) {
            return Ok(());
        }
        Err(Box::new(TooMuchWork {
            estimate: *self,
            limit: *limit,
            max_iterations,
            largest_intervals: self.largest_intervals(limit, max_iterations),
        }))
    }

    fn fits(&self, limit: &WorkLimit, max_iterations: usize) -> bool {
        let seconds_per_iteration = self.seconds / self.iterations;
        // A fine grid that starts from the coarse grid's motion keeps it as the answer when
        // the fine rounds stop early.
        let falls_back = starts_from_coarse_grid(self.intervals, self.counts.basis.coarse_grid);
        let fails_late = !falls_back
            && self.first_round_iterations > max_iterations as f64
            && max_iterations as f64 * seconds_per_iteration > LONGEST_FAILING_SOLVE;
        self.seconds <= limit.max_seconds
            && self.memory_bytes <= limit.max_memory_bytes
            && !fails_late
    }

    /// One line: the grid, pairs, size, time and memory.
    pub fn summary(&self) -> String {
        format!(
            "N = {} with {} moving pair(s): problem (13) has up to {} variables and {} \
             constraints ({} KKT rows per node); estimated {}, {:.0} iterations ({:.0} in \
             the first round) and {:.2} GiB",
            self.intervals,
            self.moving_pairs,
            self.variables,
            self.constraints,
            self.block_rows,
            duration_text(self.seconds),
            self.iterations,
            self.first_round_iterations,
            self.memory_bytes / GIB
        )
    }

    /// The largest grid (intervals, at least 2, at most this one's) whose estimate fits
    /// `limit` and `max_iterations` for the same pairs; 0 when even N = 2 does not.
    pub fn largest_intervals(&self, limit: &WorkLimit, max_iterations: usize) -> usize {
        let counts = self.counts;
        let fits = |n: usize| counts.estimate(n).fits(limit, max_iterations);
        let (mut lo, mut hi) = (2usize, self.intervals.max(2));
        if !fits(lo) {
            return 0;
        }
        if fits(hi) {
            return hi;
        }
        while hi - lo > 1 {
            let mid = lo + (hi - lo) / 2;
            if fits(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }
}

/// What the estimate depends on besides the grid.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
struct Counts {
    moving_pairs: usize,
    /// `λ`, `μ` and `w` of all moving pairs at one node.
    dual_variables: usize,
    dof: usize,
    basis: SolveBasis,
}

impl Counts {
    fn estimate(self, intervals: usize) -> WorkEstimate {
        let nodes = intervals + 1;
        let block_rows = 3 + self.dof + self.dual_variables + 8 * self.moving_pairs;
        let k = block_rows as f64;
        let speed = self.basis.speed;
        let iterations = speed.iterations(intervals);
        let per_node = speed.seconds_per_node_iteration() * (k / REFERENCE_BLOCK).powi(3).max(1.0);
        WorkEstimate {
            intervals,
            moving_pairs: self.moving_pairs,
            variables: nodes * (3 + self.dual_variables),
            constraints: nodes * (2 + self.dof + 8 * self.moving_pairs),
            block_rows,
            memory_bytes: 8.0 * nodes as f64 * 3.0 * k * k,
            iterations,
            first_round_iterations: speed.first_round_share() * iterations,
            seconds: iterations * (speed.seconds_per_iteration() + nodes as f64 * per_node),
            counts: self,
        }
    }
}

/// A problem (13) estimated above the work limit: refused before it is built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "{}; the limits are {:.0} s, {:.1} GiB and {max_iterations} iterations per solve: {}, \
     fewer moving pairs or bodies with fewer faces, or raise the limits",
    estimate.summary(),
    limit.max_seconds,
    limit.max_memory_bytes / (1024.0 * 1024.0 * 1024.0),
    if *largest_intervals >= 2 {
        format!("use N <= {largest_intervals}")
    } else {
        "no grid fits".to_string()
    }
)]
pub struct TooMuchWork {
    /// The estimate.
    pub estimate: WorkEstimate,
    /// The limit it exceeds.
    pub limit: WorkLimit,
    /// The solver's iteration limit per solve.
    pub max_iterations: usize,
    /// The largest grid (intervals) within the limit for the same pairs (0: none).
    pub largest_intervals: usize,
}
