//! The independent checker: samples a motion densely in time and measures every limit from
//! scratch (RNEA torques, path velocities and accelerations, frame speeds), with no use of the
//! transcription's projected dynamics or constraint rows.
//!
//! For a value `v` with limits `[lo, hi]` the *relative excess* is
//! `max(v − hi, lo − v) / max(|lo|, |hi|)`: negative inside the limits (its magnitude is the
//! margin left), zero on a limit, positive when violated. The report keeps the largest excess of
//! each kind of limit, with where it happened.

use std::sync::Arc;

use super::error::ToppError;
use super::limits::Limits;
use super::rows::LimitKind;
use super::trajectory::{controller_times, JointState, MotionEvaluator, Timing};
use crate::algorithm::{frame_jacobian, AttachedFrame, RobotData};
use crate::path::GeometricPath;
use crate::robot::RobotModel;

/// How densely the checker samples.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CheckSettings {
    /// Controller rate (Hz); every tick is checked. Default 1000.
    pub rate_hz: f64,
    /// At least this many equally spaced samples per grid interval, ends included. Default 10.
    pub samples_per_interval: usize,
}

impl Default for CheckSettings {
    fn default() -> Self {
        Self {
            rate_hz: 1000.0,
            samples_per_interval: 10,
        }
    }
}

/// The worst sample of one kind of limit.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct WorstSample {
    /// Kind of limit.
    pub kind: LimitKind,
    /// Relative excess (see the module documentation): < 0 inside, > 0 violated.
    pub relative_excess: f64,
    /// Value at the worst sample (N m, rad/s, rad/s², m/s).
    pub value: f64,
    /// The limit it came closest to or crossed.
    pub limit: f64,
    /// Joint index (or Cartesian limit index).
    pub index: usize,
    /// Time (s).
    pub t: f64,
    /// Path parameter.
    pub s: f64,
}

impl WorstSample {
    /// The violation: `max(0, relative_excess)`.
    pub fn violation(&self) -> f64 {
        self.relative_excess.max(0.0)
    }
}

/// Result of [`check_trajectory`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CheckReport {
    /// Number of time samples checked.
    pub samples: usize,
    /// Worst torque sample.
    pub torque: WorstSample,
    /// Worst velocity sample.
    pub velocity: WorstSample,
    /// Worst acceleration sample, when acceleration limits are set.
    pub acceleration: Option<WorstSample>,
    /// Worst sample of each Cartesian speed limit.
    pub cartesian_speed: Vec<WorstSample>,
    /// The joint states the check computed at the controller ticks, for the motion's outputs
    /// (its CSV and torque plot at the same rate are these states, not a second sampling);
    /// `None` beyond [`MAX_KEPT_TICKS`] ticks.
    #[serde(skip)]
    pub ticks: Option<Arc<ControllerTicks>>,
}

/// The joint states of a motion at every controller tick from 0 to `T` ([`controller_times`]),
/// as [`check_trajectory`] computed them.
#[derive(Debug, Clone, PartialEq)]
pub struct ControllerTicks {
    /// The controller rate (Hz).
    pub rate_hz: f64,
    /// One state per tick, in time order.
    pub states: Vec<JointState>,
}

/// Most controller ticks whose states a [`CheckReport`] keeps (100 s at 1 kHz, about 35 MB for
/// 7 joints); a longer motion is sampled again for its outputs.
pub const MAX_KEPT_TICKS: usize = 100_000;

impl CheckReport {
    /// The largest violation over all kinds (0 when every limit holds).
    pub fn max_violation(&self) -> f64 {
        let mut v = self.torque.violation().max(self.velocity.violation());
        if let Some(a) = &self.acceleration {
            v = v.max(a.violation());
        }
        self.cartesian_speed
            .iter()
            .fold(v, |v, c| v.max(c.violation()))
    }

    /// `true` when no limit is exceeded by more than `tolerance` (relative).
    pub fn holds(&self, tolerance: f64) -> bool {
        self.max_violation() <= tolerance
    }
}

fn excess(value: f64, lo: f64, hi: f64) -> (f64, f64) {
    let scale = lo.abs().max(hi.abs()).max(f64::MIN_POSITIVE);
    if value - hi >= lo - value {
        ((value - hi) / scale, hi)
    } else {
        ((lo - value) / scale, lo)
    }
}

struct Tracker(Option<WorstSample>);

impl Tracker {
    fn offer(
        &mut self,
        kind: LimitKind,
        index: usize,
        value: f64,
        (lo, hi): (f64, f64),
        (t, s): (f64, f64),
    ) {
        let (e, limit) = excess(value, lo, hi);
        let e = if e.is_nan() { f64::INFINITY } else { e };
        if self.0.is_none_or(|w| e > w.relative_excess) {
            self.0 = Some(WorstSample {
                kind,
                relative_excess: e,
                value,
                limit,
                index,
                t,
                s,
            });
        }
    }
}

/// The checker's sample times: every controller tick from 0 to `T` and `samples_per_interval`
/// equally spaced times (ends included) in every grid interval, sorted (s).
pub fn check_times(timing: &Timing, settings: &CheckSettings) -> Vec<f64> {
    check_samples(timing, settings)
        .into_iter()
        .map(|(t, _)| t)
        .collect()
}

/// [`check_times`], each marked `true` when it is a controller tick: the ticks and the
/// interval samples, each list in time order, merged (a tick first on a tie), which is what a
/// stable sort of the two lists one after the other gives, in linear time.
fn check_samples(timing: &Timing, settings: &CheckSettings) -> Vec<(f64, bool)> {
    let ticks = controller_times(timing.duration(), settings.rate_hz);
    let per = settings.samples_per_interval.max(2);
    let mut inner: Vec<f64> = Vec::with_capacity(timing.intervals() * per);
    for k in 0..timing.intervals() {
        let (t0, t1) = (timing.t[k], timing.t[k + 1]);
        inner.extend((0..per).map(|j| t0 + (t1 - t0) * j as f64 / (per - 1) as f64));
    }
    // An interval's last sample can round above the next one's first.
    if !inner.is_sorted_by(|a, b| a.total_cmp(b).is_le()) {
        inner.sort_by(|a, b| a.total_cmp(b));
    }
    let mut times = Vec::with_capacity(ticks.len() + inner.len());
    let (mut ticks, mut inner) = (ticks.into_iter().peekable(), inner.into_iter().peekable());
    loop {
        let tick_first = match (ticks.peek(), inner.peek()) {
            (Some(tick), Some(sample)) => tick.total_cmp(sample).is_le(),
            (Some(_), None) => true,
            (None, Some(_)) => false,
            (None, None) => return times,
        };
        times.push(match tick_first {
            true => (ticks.next().expect("peeked"), true),
            false => (inner.next().expect("peeked"), false),
        });
    }
}

/// Samples the motion at every controller tick and at `samples_per_interval` points per grid
/// interval, and measures every limit of `limits`.
pub fn check_trajectory(
    model: &RobotModel,
    path: &dyn GeometricPath,
    timing: &Timing,
    limits: &Limits,
    settings: &CheckSettings,
) -> Result<CheckReport, ToppError> {
    if !(settings.rate_hz.is_finite() && settings.rate_hz > 0.0) {
        return Err(ToppError::InvalidSetting {
            field: "check.rate_hz".to_string(),
            reason: format!("{} must be a positive number", settings.rate_hz),
        });
    }
    let times = check_samples(timing, settings);
    let tick_count = times.iter().filter(|(_, tick)| *tick).count();
    let mut ticks = (tick_count <= MAX_KEPT_TICKS).then(|| Vec::with_capacity(tick_count));

    let frames: Vec<AttachedFrame> = limits
        .cartesian_speed
        .iter()
        .enumerate()
        .map(|(k, c)| {
            model
                .frame_id(&c.frame)
                .map(AttachedFrame::at)
                .ok_or_else(|| ToppError::InvalidSetting {
                    field: format!("limits.cartesian_speed[{k}].frame"),
                    reason: format!("no frame named '{}' in robot '{}'", c.frame, model.name()),
                })
        })
        .collect::<Result<_, _>>()?;

    let mut evaluator = MotionEvaluator::new(model, path);
    let mut data = RobotData::new(model);
    let mut torque = Tracker(None);
    let mut velocity = Tracker(None);
    let mut acceleration = Tracker(None);
    let mut cartesian: Vec<Tracker> = frames.iter().map(|_| Tracker(None)).collect();
    let mut js = JointState::at(timing.state_at(0.0), model.dof());
    for &(t, tick) in &times {
        evaluator.joint_state_into(timing.state_at(t), &mut js)?;
        if let (true, Some(ticks)) = (tick, ticks.as_mut()) {
            ticks.push(js.clone());
        }
        let (t, s) = (js.path.t, js.path.s);
        for i in 0..model.dof() {
            torque.offer(
                LimitKind::Torque,
                i,
                js.tau[i],
                (limits.torque_lower[i], limits.torque_upper[i]),
                (t, s),
            );
            let v = limits.velocity[i];
            velocity.offer(LimitKind::Velocity, i, js.qdot[i], (-v, v), (t, s));
            if let Some((lo, hi)) = &limits.acceleration {
                acceleration.offer(
                    LimitKind::Acceleration,
                    i,
                    js.qddot[i],
                    (lo[i], hi[i]),
                    (t, s),
                );
            }
        }
        for (k, frame) in frames.iter().enumerate() {
            let jac = frame_jacobian(model, &mut data, js.q.as_slice(), frame).map_err(|e| {
                ToppError::Evaluation {
                    s,
                    reason: e.to_string(),
                }
            })?;
            let v = (jac.fixed_rows::<3>(0) * &js.qdot).norm();
            let max = limits.cartesian_speed[k].max_speed;
            cartesian[k].offer(LimitKind::CartesianSpeed, k, v, (-max, max), (t, s));
        }
    }
    let some = |t: Tracker| t.0.expect("at least one sample is checked");
    Ok(CheckReport {
        samples: times.len(),
        torque: some(torque),
        velocity: some(velocity),
        acceleration: limits
            .acceleration
            .as_ref()
            .map(|_| acceleration.0.expect("samples")),
        cartesian_speed: cartesian.into_iter().map(some).collect(),
        ticks: ticks.map(|states| {
            Arc::new(ControllerTicks {
                rate_hz: settings.rate_hz,
                states,
            })
        }),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::topp::Grid;

    /// The merge is the stable sort of the ticks followed by the interval samples (what the
    /// checker did before it merged), on grids whose node times are not round numbers.
    #[test]
    fn the_samples_are_the_ticks_and_interval_samples_in_time_order() {
        for (intervals, rate_hz) in [(7, 1000.0), (50, 333.0), (13, 29.0), (2, 1e4)] {
            let grid = Grid::uniform(intervals).unwrap();
            let b: Vec<f64> = (0..=intervals)
                .map(|k| match k {
                    0 => 0.0,
                    k => 0.3 + 0.2 * ((k as f64) * 1.7).sin().abs(),
                })
                .collect();
            let timing = Timing::new(&grid, &b).unwrap().delayed(0.0123).unwrap();
            let settings = CheckSettings {
                rate_hz,
                samples_per_interval: 7,
            };
            let mut expected: Vec<(f64, bool)> = controller_times(timing.duration(), rate_hz)
                .into_iter()
                .map(|t| (t, true))
                .collect();
            for k in 0..timing.intervals() {
                let (t0, t1) = (timing.t[k], timing.t[k + 1]);
                expected.extend((0..7).map(|j| (t0 + (t1 - t0) * j as f64 / 6.0, false)));
            }
            expected.sort_by(|a, b| a.0.total_cmp(&b.0));
            let merged = check_samples(&timing, &settings);
            assert_eq!(merged.len(), expected.len());
            for (m, e) in merged.iter().zip(&expected) {
                assert_eq!((m.0.to_bits(), m.1), (e.0.to_bits(), e.1));
            }
        }
    }
}
