//! Settings of the re-planner.

use crate::collision::{CollisionBackend, CollisionSettings};

use super::replanner::ReplanError;

/// How [`super::Replanner`] plans the rest of the path. Every field documents its default.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplanSettings {
    /// Algorithm I's settings. Their grid gives the spacing of the re-plan grids (a re-plan from
    /// `s₀` has `⌈N (1 − s₀)⌉` uniform intervals, at least [`Self::min_intervals`]); the start
    /// speed is the executed state's. Default [`CollisionSettings::default`] (50 intervals, the
    /// native solver with Ipopt as fallback) with the native solver's warm start on
    /// ([`ReplanSettings::from_collision`]).
    pub collision: CollisionSettings,
    /// The fewest intervals of a re-plan grid. Default 10.
    pub min_intervals: usize,
    /// Wall-time budget of one re-plan (s): the collision solve stops at its first iteration
    /// after it, and the call answers with the best certified motion it has (a clear start of
    /// Algorithm I, else the stop). Default `f64::INFINITY`.
    pub budget_seconds: f64,
    /// Of the budget, the time kept for the stop (s): the collision solve's deadline is
    /// `budget_seconds − stop_reserve_seconds` after the call began, so that a call that ends
    /// with the stop (the braking, its checks and the rest's, about 3 ms on box_conveyor)
    /// still ends near its budget. Default 0.005.
    pub stop_reserve_seconds: f64,
    /// How long the robot must be able to wait at rest after braking (s): a stop is handed out
    /// only when the predicted obstacles keep clear of the robot at rest for that long (the
    /// next cycles re-plan long before it ends). Default 1.
    pub rest_horizon: f64,
    /// Carry the previous plan's collision intervals to the re-plan where they still apply to
    /// the new prediction ([`super::intervals`]), instead of searching them again. Default
    /// `false`: on `examples/online_box.rs` (no budget) the carried intervals took 529
    /// iterations over the 32 cycles (one cycle 139) against 419 when searched every cycle,
    /// for a search of about 0.3 ms per cycle (BENCHMARKS.md §14).
    pub carry_intervals: bool,
}

impl Default for ReplanSettings {
    fn default() -> Self {
        Self::from_collision(CollisionSettings::default())
    }
}

impl ReplanSettings {
    /// The re-plan settings over Algorithm I's `collision` (other fields default), with the
    /// native solver, where it runs, warm-started from the previous solve's multipliers
    /// (`InteriorPointOptions::warm_start`, `warm_start_push = 0.1`; [`super::Plan::multipliers`]
    /// feeds them to the first round of the solve from the previous plan; later rounds start
    /// cold). On `examples/online_box.rs` without a budget: 419 iterations over 32 cycles
    /// instead of 507, the same executed T; with the 25 ms budget, the largest cycle 22.8–23.7 ms
    /// instead of 24.0–24.3 ms (conveyor) and 27.3–32.8 ms instead of 28.7–40.6 ms (stop), four
    /// interleaved runs each (BENCHMARKS.md §14).
    pub fn from_collision(mut collision: CollisionSettings) -> Self {
        let native = match &mut collision.backend {
            CollisionBackend::Native(native) | CollisionBackend::NativeThenIpopt(native, _) => {
                Some(native)
            }
            CollisionBackend::Ipopt(_) => None,
        };
        if let Some(native) = native {
            native.warm_start = true;
            native.warm_start_push = 0.1;
        }
        Self {
            collision,
            min_intervals: 10,
            budget_seconds: f64::INFINITY,
            stop_reserve_seconds: 0.005,
            rest_horizon: 1.0,
            carry_intervals: false,
        }
    }

    /// Checks every value no type rules out.
    ///
    /// # Errors
    /// [`ReplanError::InvalidSetting`] naming the field, or the collision settings' error.
    pub fn validate(&self) -> Result<(), ReplanError> {
        self.collision.validate()?;
        let invalid = |field: &str, reason: String| {
            Err(ReplanError::InvalidSetting {
                field: field.to_string(),
                reason,
            })
        };
        if self.min_intervals < 2 {
            return invalid(
                "min_intervals",
                format!("{} must be at least 2", self.min_intervals),
            );
        }
        if self.budget_seconds.is_nan() || self.budget_seconds <= 0.0 {
            return invalid(
                "budget_seconds",
                format!(
                    "{} must be a time > 0 s (infinity for no budget)",
                    self.budget_seconds
                ),
            );
        }
        if !(self.stop_reserve_seconds.is_finite() && self.stop_reserve_seconds >= 0.0) {
            return invalid(
                "stop_reserve_seconds",
                format!("{} must be a finite time >= 0 s", self.stop_reserve_seconds),
            );
        }
        if !(self.rest_horizon.is_finite() && self.rest_horizon >= 0.0) {
            return invalid(
                "rest_horizon",
                format!("{} must be a finite time >= 0 s", self.rest_horizon),
            );
        }
        Ok(())
    }
}
