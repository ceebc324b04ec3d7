//! The axis of the line plots: round ticks (multiples of 1, 2 or 5 times a power of ten, about
//! six per axis), as a `plotters` coordinate whose key points are exactly those ticks, labelled
//! with as many decimals as the step has.

use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;

/// Round tick step for a span.
pub(super) fn tick_step(span: f64) -> f64 {
    let raw = span / 6.0;
    let magnitude = 10f64.powf(raw.log10().floor());
    let r = raw / magnitude;
    let nice = if r < 1.5 {
        1.0
    } else if r < 3.0 {
        2.0
    } else if r < 7.0 {
        5.0
    } else {
        10.0
    };
    nice * magnitude
}

/// An axis from `lo` to `hi` whose ticks are the multiples of a round step ([`tick_step`])
/// inside it, labelled with as many decimals as the step has.
pub(super) struct RoundTicks {
    lo: f64,
    hi: f64,
    step: f64,
}

impl RoundTicks {
    pub(super) fn new(lo: f64, hi: f64) -> Self {
        Self {
            lo,
            hi,
            step: tick_step(hi - lo),
        }
    }

    fn ticks(&self) -> Vec<f64> {
        let first = (self.lo / self.step).ceil() as i64;
        (first..)
            .map(|k| k as f64 * self.step)
            .take_while(|v| *v <= self.hi + 1e-12 * self.step)
            .collect()
    }
}

impl Ranged for RoundTicks {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        RangedCoordf64::from(self.lo..self.hi).map(value, limit)
    }

    /// The round ticks as bold points (grid lines and labels), no light points.
    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

impl ValueFormatter<f64> for RoundTicks {
    fn format(value: &f64) -> String {
        value.to_string()
    }

    fn format_ext(&self, value: &f64) -> String {
        format_tick(*value, self.step)
    }
}

/// `v` with as many decimals as `step` has (0 for a step of 1 or more); round-off near 0 is 0.
pub(super) fn format_tick(v: f64, step: f64) -> String {
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10().floor()) as usize
    };
    let v = if v.abs() < step * 1e-9 { 0.0 } else { v };
    format!("{v:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round() {
        assert_eq!(tick_step(1.0), 0.2);
        assert_eq!(tick_step(170.0), 20.0);
        assert_eq!(tick_step(400.0), 50.0);
        assert_eq!(format_tick(0.30000000000000004, 0.1), "0.3");
        let axis = RoundTicks::new(-0.05, 1.05);
        assert_eq!(axis.ticks().len(), 6);
        assert_eq!(axis.format_ext(&axis.ticks()[5]), "1.0");
    }
}
