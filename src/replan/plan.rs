//! What a re-plan hands out: the state it starts from, its status and the certified motion.

use crate::collision::ConstrainedPoint;
use crate::nlp::NamedMultipliers;
use crate::topp::{PathState, Timing};

use super::intervals::SearchedRanges;

/// The state a re-plan starts from: where the executed motion will be when the new plan takes
/// over.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ExecutedState {
    /// Time on the obstacles' clock (s).
    pub t: f64,
    /// Path parameter, in `[0, 1)`.
    pub s: f64,
    /// Path speed `ṡ ≥ 0` (1/s).
    pub sdot: f64,
}

impl ExecutedState {
    /// At rest at `s` at time `t`.
    pub fn at_rest(t: f64, s: f64) -> Self {
        Self { t, s, sdot: 0.0 }
    }
}

impl From<PathState> for ExecutedState {
    /// Where a motion is at a time, e.g. the current plan at the next cycle
    /// ([`Plan::state_at`]: `t` on the obstacles' clock, `s` of the whole path).
    fn from(state: PathState) -> Self {
        Self {
            t: state.t,
            s: state.s,
            sdot: state.sdot,
        }
    }
}

/// Why no certified motion could be handed out: the closest approach of the braking motion (or
/// of the rest after it) to an obstacle, or the braking that the limits cannot follow.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct UnsafeReport {
    /// The pair that comes too close (empty when the limits rule out braking).
    pub pair: String,
    /// When, on the obstacles' clock (s).
    pub t: f64,
    /// Path parameter there.
    pub s: f64,
    /// The distance there (m; negative: penetration depth).
    pub distance: f64,
    /// The distance the pair must keep (m; the predicted obstacle's `ε + margin`).
    pub eps: f64,
    /// What happened, in a sentence.
    pub reason: String,
}

/// How a re-plan ended.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub enum ReplanStatus {
    /// A certified motion to the end of the path (`s = 1`, at rest).
    Replanned,
    /// No certified motion to the end was found (none exists against the prediction, or none
    /// within the budget): the certified braking to rest and a wait at rest.
    Stopping,
    /// Even braking and waiting come too close to an obstacle (or braking exceeds the limits):
    /// no motion is handed out.
    Unsafe(UnsafeReport),
}

/// The result of [`super::Replanner::replan`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Plan {
    /// How it ended.
    pub status: ReplanStatus,
    /// The state it starts from.
    pub start: ExecutedState,
    /// The motion along the whole path's parameter `s` (nodes from `start.s`), its time from 0
    /// at `start.t`; `None` for [`ReplanStatus::Unsafe`] and for a stop that starts at rest.
    pub timing: Option<Timing>,
    /// Until when (obstacles' clock, s) the motion and the rest at its end are certified against
    /// the prediction: the arrival for a plan to the end, the end of the rest horizon for a
    /// stop, `start.t` when unsafe.
    pub certified_until: f64,
    /// Smallest margin `distance − ε` of the handed-out motion on the fine time grid (m;
    /// `+∞` without a pair).
    pub worst_margin: f64,
    /// Iterations of the collision solves.
    pub iterations: usize,
    /// Wall time of the call (s).
    pub seconds: f64,
    /// What happened, for logs (the collision solve's status and message when it did not
    /// certify a motion to the end).
    pub message: String,
    /// Where the collision solve of a plan to the end constrained each pair (the whole path's
    /// `s`; empty otherwise): the next re-plan constrains the same places from its first round.
    pub constrained: Vec<ConstrainedPoint>,
    /// The last multipliers of that solve by group name (the next re-plan's first round starts
    /// from them where the solver's warm-start option is on). Not serialised.
    #[serde(skip)]
    pub multipliers: Option<NamedMultipliers>,
    /// Per pair of the scene, the collision intervals that solve used and what they were
    /// searched against, with [`super::ReplanSettings::carry_intervals`] (empty otherwise):
    /// the next re-plan keeps those that still apply ([`super::intervals`]). Not serialised.
    #[serde(skip)]
    pub intervals: Vec<Option<SearchedRanges>>,
}

impl Plan {
    /// `true` unless [`ReplanStatus::Unsafe`].
    pub fn is_certified(&self) -> bool {
        !matches!(self.status, ReplanStatus::Unsafe(_))
    }

    /// Time at which the motion ends (obstacles' clock, s): at `s = 1` for a plan to the end, at
    /// rest for a stop.
    pub fn end_time(&self) -> f64 {
        self.start.t + self.timing.as_ref().map_or(0.0, Timing::duration)
    }

    /// The path state at time `t` on the obstacles' clock (clamped to the plan's start; at
    /// rest at the end after it). `t` and `s` of the result are the obstacles' clock and the
    /// whole path's parameter.
    pub fn state_at(&self, t: f64) -> PathState {
        let local = (t - self.start.t).max(0.0);
        match &self.timing {
            Some(timing) => {
                let mut state = timing.state_at(local);
                if local >= timing.duration() {
                    state.s = timing.s[timing.s.len() - 1];
                    state.sdot = 0.0;
                    state.sddot = 0.0;
                }
                state.t = self.start.t + local;
                state
            }
            None => PathState {
                t: t.max(self.start.t),
                s: self.start.s,
                sdot: 0.0,
                sddot: 0.0,
                interval: 0,
            },
        }
    }
}
