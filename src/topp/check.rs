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

    /// Takes `later`'s worst sample where it is worse than this one's.
    fn absorb(&mut self, later: Tracker) {
        if let Some(w) = later.0 {
            if self
                .0
                .is_none_or(|mine| w.relative_excess > mine.relative_excess)
            {
                self.0 = Some(w);
            }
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

/// Samples at and above which [`check_trajectory`] measures the two halves of the motion on two
/// threads: a sample costs about 3 µs (an RNEA pass and the path's evaluation, 7 joints), a
/// scoped thread 50–60 µs to start and join (BENCHMARKS.md §22). box_conveyor's certified
/// motion has 2059 samples.
const TWO_THREADS_FROM: usize = 256;

/// Samples the motion at every controller tick and at `samples_per_interval` points per grid
/// interval, and measures every limit of `limits`. A long motion is measured in two halves on
/// two threads (this one and a scoped second one); the report is the one a single pass over the
/// samples gives (the first of equally bad samples is kept).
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
    let span = Span {
        model,
        path,
        timing,
        limits,
        frames: &frames,
        keep_ticks: tick_count <= MAX_KEPT_TICKS,
    };
    let worst = if times.len() < TWO_THREADS_FROM {
        span.measure(&times)?
    } else {
        let (first, second) = times.split_at(times.len() / 2);
        std::thread::scope(|scope| {
            let later = std::thread::Builder::new()
                .spawn_scoped(scope, || span.measure(second))
                .ok();
            let earlier = span.measure(first);
            let later = match later {
                Some(handle) => handle
                    .join()
                    .unwrap_or_else(|panic| std::panic::resume_unwind(panic)),
                // No second thread to be had: the second half on this one.
                None => span.measure(second),
            };
            Ok::<_, ToppError>(earlier?.followed_by(later?))
        })?
    };
    let some = |t: Tracker| t.0.expect("at least one sample is checked");
    Ok(CheckReport {
        samples: times.len(),
        torque: some(worst.torque),
        velocity: some(worst.velocity),
        acceleration: limits
            .acceleration
            .as_ref()
            .map(|_| worst.acceleration.0.expect("samples")),
        cartesian_speed: worst.cartesian.into_iter().map(some).collect(),
        ticks: worst.ticks.map(|states| {
            Arc::new(ControllerTicks {
                rate_hz: settings.rate_hz,
                states,
            })
        }),
    })
}

/// What [`check_trajectory`] measures over a run of samples.
struct Span<'a> {
    model: &'a RobotModel,
    path: &'a dyn GeometricPath,
    timing: &'a Timing,
    limits: &'a Limits,
    frames: &'a [AttachedFrame],
    /// The joint states at the controller ticks are kept.
    keep_ticks: bool,
}

/// The worst sample of each limit over a run of samples, and the joint states at its ticks.
struct Worst {
    torque: Tracker,
    velocity: Tracker,
    acceleration: Tracker,
    cartesian: Vec<Tracker>,
    ticks: Option<Vec<JointState>>,
}

impl Worst {
    /// The worst over this run followed by `later`'s: a later sample is kept only where it is
    /// worse, as one pass over both runs keeps it.
    fn followed_by(mut self, later: Worst) -> Worst {
        self.torque.absorb(later.torque);
        self.velocity.absorb(later.velocity);
        self.acceleration.absorb(later.acceleration);
        for (mine, theirs) in self.cartesian.iter_mut().zip(later.cartesian) {
            mine.absorb(theirs);
        }
        if let (Some(ticks), Some(later)) = (self.ticks.as_mut(), later.ticks) {
            ticks.extend(later);
        }
        self
    }
}

impl Span<'_> {
    /// Measures every limit at the samples `times` (time, controller tick or not).
    fn measure(&self, times: &[(f64, bool)]) -> Result<Worst, ToppError> {
        let (model, limits) = (self.model, self.limits);
        let mut worst = Worst {
            torque: Tracker(None),
            velocity: Tracker(None),
            acceleration: Tracker(None),
            cartesian: self.frames.iter().map(|_| Tracker(None)).collect(),
            ticks: self
                .keep_ticks
                .then(|| Vec::with_capacity(times.iter().filter(|(_, tick)| *tick).count())),
        };
        let mut evaluator = MotionEvaluator::new(model, self.path);
        let mut data = RobotData::new(model);
        let mut js = JointState::at(self.timing.state_at(0.0), model.dof());
        for &(t, tick) in times {
            evaluator.joint_state_into(self.timing.state_at(t), &mut js)?;
            if let (true, Some(ticks)) = (tick, worst.ticks.as_mut()) {
                ticks.push(js.clone());
            }
            let (t, s) = (js.path.t, js.path.s);
            for i in 0..model.dof() {
                worst.torque.offer(
                    LimitKind::Torque,
                    i,
                    js.tau[i],
                    (limits.torque_lower[i], limits.torque_upper[i]),
                    (t, s),
                );
                let v = limits.velocity[i];
                worst
                    .velocity
                    .offer(LimitKind::Velocity, i, js.qdot[i], (-v, v), (t, s));
                if let Some((lo, hi)) = &limits.acceleration {
                    worst.acceleration.offer(
                        LimitKind::Acceleration,
                        i,
                        js.qddot[i],
                        (lo[i], hi[i]),
                        (t, s),
                    );
                }
            }
            for (k, frame) in self.frames.iter().enumerate() {
                let jac =
                    frame_jacobian(model, &mut data, js.q.as_slice(), frame).map_err(|e| {
                        ToppError::Evaluation {
                            s,
                            reason: e.to_string(),
                        }
                    })?;
                let v = (jac.fixed_rows::<3>(0) * &js.qdot).norm();
                let max = limits.cartesian_speed[k].max_speed;
                worst.cartesian[k].offer(LimitKind::CartesianSpeed, k, v, (-max, max), (t, s));
            }
        }
        Ok(worst)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiments::box_conveyor;
    use crate::topp::{CartesianSpeedLimit, Grid};

    /// The check of a long motion (two halves on two threads) reports what one pass over all
    /// its samples reports: the same worst samples (value, place) and the same controller-tick
    /// states, with acceleration and frame-speed limits too.
    #[test]
    fn the_two_halves_report_what_one_pass_reports() {
        let model = box_conveyor::robot().unwrap();
        let path = box_conveyor::path();
        let mut limits = box_conveyor::limits(&model);
        let dof = model.dof();
        limits.acceleration = Some((vec![-3.0; dof], vec![2.0; dof]));
        let tip = model.tip_frame();
        limits.cartesian_speed = vec![CartesianSpeedLimit {
            frame: model.frame(tip).unwrap().name.clone(),
            max_speed: 0.4,
        }];
        let grid = Grid::uniform(20).unwrap();
        let b: Vec<f64> = (0..=20)
            .map(|k| 0.4 + 0.3 * ((k as f64) * 0.9).sin())
            .collect();
        let timing = Timing::new(&grid, &b).unwrap();
        let settings = CheckSettings::default();
        let report = check_trajectory(&model, &path, &timing, &limits, &settings).unwrap();
        let times = check_samples(&timing, &settings);
        assert!(report.samples == times.len() && times.len() >= 2 * TWO_THREADS_FROM);
        let span = Span {
            model: &model,
            path: &path,
            timing: &timing,
            limits: &limits,
            frames: &[AttachedFrame::at(tip)],
            keep_ticks: true,
        };
        let one_pass = span.measure(&times).unwrap();
        assert_eq!(Some(report.torque), one_pass.torque.0);
        assert_eq!(Some(report.velocity), one_pass.velocity.0);
        assert_eq!(report.acceleration, one_pass.acceleration.0);
        assert_eq!(
            report.cartesian_speed,
            vec![one_pass.cartesian[0].0.unwrap()]
        );
        assert_eq!(report.ticks.unwrap().states, one_pass.ticks.unwrap());
    }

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
