//! The time-parametrised motion: exact evaluation at any time, sampling and export.
//!
//! On interval `k` the path acceleration `a_k` is constant, so with `τ = t − t_k`:
//! `ṡ = √b_k + a_k τ`, `s = s_k + √b_k τ + a_k τ²/2`, and the interval lasts
//! `Δt_k = 2 Δs_k / (√b_k + √b_{k+1})`. Joint quantities follow from the path:
//! `q = q(s)`, `q̇ = q'(s) ṡ`, `q̈ = q''(s) ṡ² + q'(s) s̈`, and torques from RNEA at that state.

use std::io::Write;

use nalgebra::DVector;

use super::error::ToppError;
use super::grid::Grid;
use crate::algorithm::{rnea, RobotData};
use crate::path::{GeometricPath, PathPoint};
use crate::robot::{JointKind, RobotModel};

/// Path state at one time.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PathState {
    /// Time (s).
    pub t: f64,
    /// Path parameter.
    pub s: f64,
    /// Path speed `ṡ` (1/s).
    pub sdot: f64,
    /// Path acceleration `s̈` (1/s²).
    pub sddot: f64,
    /// Interval of the grid the time falls in.
    pub interval: usize,
}

/// Joint state at one time (vectors of length `n`).
#[derive(Debug, Clone, PartialEq)]
pub struct JointState {
    /// Path state.
    pub path: PathState,
    /// Positions (rad or m).
    pub q: DVector<f64>,
    /// Velocities (rad/s or m/s).
    pub qdot: DVector<f64>,
    /// Accelerations (rad/s² or m/s²).
    pub qddot: DVector<f64>,
    /// Torques from RNEA (N m or N).
    pub tau: DVector<f64>,
}

impl JointState {
    /// Zero joint vectors of size `dof` at `path` (a buffer for
    /// [`MotionEvaluator::joint_state_into`]).
    pub(crate) fn at(path: PathState, dof: usize) -> Self {
        Self {
            path,
            q: DVector::zeros(dof),
            qdot: DVector::zeros(dof),
            qddot: DVector::zeros(dof),
            tau: DVector::zeros(dof),
        }
    }
}

/// A time parametrisation `s(t)` on a grid: piecewise constant path acceleration.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Timing {
    /// Grid nodes `s_k` (`N + 1`).
    pub s: Vec<f64>,
    /// `b_k = ṡ²` at the nodes (1/s²), `N + 1`.
    pub b: Vec<f64>,
    /// Path acceleration per interval `a_k = (b_{k+1} − b_k) / (2 Δs_k)` (1/s²), `N`.
    pub a: Vec<f64>,
    /// Time at each node (s), `N + 1`: `t_0` is the start delay (0 unless the motion waits at
    /// rest at `s_0` first, [`Timing::delayed`]).
    pub t: Vec<f64>,
}

impl Timing {
    /// The timing of node values `b` (length `N + 1`; tiny negative values from the solver are
    /// clamped to 0). The accelerations are recomputed from `b`, so that the motion is exactly
    /// consistent. Fails if an interval has zero speed at both ends (infinite time).
    pub fn new(grid: &Grid, b: &[f64]) -> Result<Self, ToppError> {
        Self::on_nodes(grid.nodes(), b)
    }

    /// The timing of node values `b` at increasing path parameters `s` (at least two, the
    /// same number as `b`, anywhere in `[0, 1]`: a part of a path, such as a braking motion
    /// that stops before the end, [`crate::replan`]); as [`Timing::new`] otherwise.
    pub fn on_nodes(s: &[f64], b: &[f64]) -> Result<Self, ToppError> {
        if s.len() < 2
            || s.windows(2)
                .any(|w| w[0].is_nan() || w[1].is_nan() || w[1] <= w[0])
        {
            return Err(ToppError::InvalidSetting {
                field: "s".to_string(),
                reason: format!(
                    "{} path parameters; at least 2, strictly increasing, are needed",
                    s.len()
                ),
            });
        }
        let n = s.len() - 1;
        if b.len() != n + 1 {
            return Err(ToppError::InvalidSetting {
                field: "b".to_string(),
                reason: format!("{} values for {} nodes", b.len(), n + 1),
            });
        }
        let b: Vec<f64> = b.iter().map(|v| v.max(0.0)).collect();
        let mut t = vec![0.0; n + 1];
        let mut a = vec![0.0; n];
        for k in 0..n {
            let ds = s[k + 1] - s[k];
            let speed = b[k].sqrt() + b[k + 1].sqrt();
            if speed.is_nan() || speed <= 0.0 || !speed.is_finite() {
                return Err(ToppError::InvalidSetting {
                    field: format!("b[{k}..={}]", k + 1),
                    reason: "the path speed is zero at both ends of an interval (infinite time)"
                        .to_string(),
                });
            }
            a[k] = (b[k + 1] - b[k]) / (2.0 * ds);
            t[k + 1] = t[k] + 2.0 * ds / speed;
        }
        Ok(Self {
            s: s.to_vec(),
            b,
            a,
            t,
        })
    }

    /// The same motion started `delay` seconds later (s, finite, `>= 0`): the robot waits at
    /// rest at `s_0` until then. Only a motion that starts at rest can wait.
    ///
    /// # Errors
    /// [`ToppError::InvalidSetting`] for a delay that is negative or not finite, or a positive
    /// delay of a motion that starts moving (`b_0 > 0`).
    pub fn delayed(mut self, delay: f64) -> Result<Self, ToppError> {
        let invalid = |reason: String| ToppError::InvalidSetting {
            field: "delay".to_string(),
            reason,
        };
        if !(delay.is_finite() && delay >= 0.0) {
            return Err(invalid(format!("{delay} s must be a finite time >= 0")));
        }
        if delay > 0.0 && self.b[0] > 0.0 {
            return Err(invalid(format!(
                "the motion starts moving (b_0 = {}): only a motion from rest can wait",
                self.b[0]
            )));
        }
        let shift = delay - self.t[0];
        self.t.iter_mut().for_each(|t| *t += shift);
        Ok(self)
    }

    /// How long the robot waits at rest at `s_0` before it moves (s).
    pub fn start_delay(&self) -> f64 {
        self.t[0]
    }

    /// Total duration `T` (s), the start delay included.
    pub fn duration(&self) -> f64 {
        self.t[self.t.len() - 1]
    }

    /// Number of intervals.
    pub fn intervals(&self) -> usize {
        self.a.len()
    }

    /// The time (s) at which the motion reaches path parameter `s` (clamped to `[0, 1]`):
    /// the root of `s = s_k + ṡ_k τ + s̈_k τ²/2` in the interval that holds `s`.
    pub fn time_at_s(&self, s: f64) -> f64 {
        let n = self.intervals();
        let k = match self.s.binary_search_by(|v| v.total_cmp(&s)) {
            Ok(k) => return self.t[k],
            Err(k) => k.saturating_sub(1).min(n - 1),
        };
        let (e, a, ds) = (self.b[k].sqrt(), self.a[k], s - self.s[k]);
        let tau = if a.abs() < 1e-12 {
            ds / e.max(1e-12)
        } else {
            (-e + (e * e + 2.0 * a * ds).max(0.0).sqrt()) / a
        };
        self.t[k] + tau.clamp(0.0, self.t[k + 1] - self.t[k])
    }

    /// The path state at time `t` (clamped to `[0, T]`); at rest at `s_0` during the start
    /// delay.
    pub fn state_at(&self, t: f64) -> PathState {
        let t = t.clamp(0.0, self.duration());
        if t < self.t[0] {
            return PathState {
                t,
                s: self.s[0],
                sdot: 0.0,
                sddot: 0.0,
                interval: 0,
            };
        }
        let n = self.intervals();
        let k = match self.t.binary_search_by(|v| v.total_cmp(&t)) {
            Ok(k) => k.min(n - 1),
            Err(k) => k.saturating_sub(1).min(n - 1),
        };
        self.state_in(k, t - self.t[k])
    }

    /// The path state `tau` seconds after the start of interval `k`.
    pub fn state_in(&self, k: usize, tau: f64) -> PathState {
        let e = self.b[k].sqrt();
        let a = self.a[k];
        let tau = tau.clamp(0.0, self.t[k + 1] - self.t[k]);
        let s = (self.s[k] + e * tau + 0.5 * a * tau * tau).clamp(self.s[k], self.s[k + 1]);
        let sdot = (e + a * tau).max(0.0);
        PathState {
            t: self.t[k] + tau,
            s,
            sdot,
            sddot: a,
            interval: k,
        }
    }
}

/// Evaluates joint states along a timing: the path and the robot model together.
pub struct MotionEvaluator<'a> {
    model: &'a RobotModel,
    path: &'a dyn GeometricPath,
    data: RobotData<f64>,
    point: PathPoint<f64>,
}

impl<'a> MotionEvaluator<'a> {
    /// An evaluator with its own workspace.
    pub fn new(model: &'a RobotModel, path: &'a dyn GeometricPath) -> Self {
        Self {
            model,
            path,
            data: RobotData::new(model),
            point: PathPoint::zeros(model.dof()),
        }
    }

    /// Joint positions, velocities, accelerations and RNEA torques at a path state.
    pub fn joint_state(&mut self, state: PathState) -> Result<JointState, ToppError> {
        let mut out = JointState::at(state, self.model.dof());
        self.joint_state_into(state, &mut out)?;
        Ok(out)
    }

    /// [`MotionEvaluator::joint_state`] into `out` (its vectors of size dof reused, as at every
    /// sample of a fine-grid check).
    pub fn joint_state_into(
        &mut self,
        state: PathState,
        out: &mut JointState,
    ) -> Result<(), ToppError> {
        let fail = |reason: String| ToppError::Evaluation { s: state.s, reason };
        self.path
            .evaluate_into(state.s, &mut self.point)
            .map_err(|e| fail(e.to_string()))?;
        let p = &self.point;
        out.path = state;
        out.q.copy_from(&p.q);
        let (sdot, sddot) = (state.sdot, state.sddot);
        for i in 0..p.q.len() {
            out.qdot[i] = p.dq[i] * sdot;
            out.qddot[i] = p.ddq[i] * (sdot * sdot) + p.dq[i] * sddot;
        }
        let tau = rnea(
            self.model,
            &mut self.data,
            out.q.as_slice(),
            out.qdot.as_slice(),
            out.qddot.as_slice(),
        )
        .map_err(|e| fail(e.to_string()))?;
        out.tau.copy_from(tau);
        Ok(())
    }
}

/// Times of a sampling at `rate_hz` from 0 to `T` (the end included).
pub fn controller_times(duration: f64, rate_hz: f64) -> Vec<f64> {
    let dt = 1.0 / rate_hz;
    let count = (duration / dt).floor() as usize;
    let mut times: Vec<f64> = (0..=count).map(|i| i as f64 * dt).collect();
    if duration - times[times.len() - 1] > 1e-12 {
        times.push(duration);
    }
    times
}

/// Why [`write_csv`] could not write the motion.
#[derive(Debug, thiserror::Error)]
pub enum CsvWriteError {
    /// The motion could not be evaluated at a sample time (path or dynamics).
    #[error("cannot evaluate the motion at t = {t} s: {source}")]
    Motion {
        /// The sample time (s).
        t: f64,
        /// The evaluation error.
        #[source]
        source: ToppError,
    },
    /// The CSV writer failed: the destination's I/O error (a full disk, a closed pipe, ...).
    #[error("cannot write the CSV text: {0}")]
    Write(#[from] csv::Error),
}

/// Writes the motion sampled at `rate_hz` as CSV (RFC 4180 quoting, `\n` line ends): a header
/// `t [s], s [-], sdot [1/s]`, then per joint `q_NAME`, `qdot_NAME`, `qddot_NAME`, `tau_NAME`
/// with units in brackets (a joint name with a comma or a quote is quoted), then one row per
/// sample time of [`controller_times`], every value the shortest decimal that reads back as the
/// same `f64`.
///
/// # Errors
/// [`CsvWriteError::Motion`] when a sample cannot be evaluated, [`CsvWriteError::Write`] when
/// `out` fails.
pub fn write_csv(
    out: &mut dyn Write,
    timing: &Timing,
    evaluator: &mut MotionEvaluator<'_>,
    rate_hz: f64,
) -> Result<(), CsvWriteError> {
    let states = controller_times(timing.duration(), rate_hz)
        .into_iter()
        .map(|t| {
            evaluator
                .joint_state(timing.state_at(t))
                .map_err(|source| CsvWriteError::Motion { t, source })
        })
        .collect::<Result<Vec<_>, _>>()?;
    write_csv_states(out, evaluator.model, &states)
}

/// [`write_csv`] of motion samples already taken (e.g. by
/// [`crate::scenario::RobotResult::sample`]), one row per sample of `model`'s joints.
///
/// # Errors
/// [`CsvWriteError::Write`] when `out` fails.
pub fn write_csv_states(
    out: &mut dyn Write,
    model: &RobotModel,
    states: &[JointState],
) -> Result<(), CsvWriteError> {
    let builder = |quoting| {
        let mut builder = csv::WriterBuilder::new();
        builder
            .terminator(csv::Terminator::Any(b'\n'))
            .quote_style(quoting);
        builder
    };
    // The header quoted where a joint name needs it; the numbers never do, so their writer
    // does not scan them for characters to quote.
    let mut header = builder(csv::QuoteStyle::Necessary).from_writer(&mut *out);
    header.write_record(csv_header(model))?;
    header.flush().map_err(csv::Error::from)?;
    drop(header);
    let mut writer = builder(csv::QuoteStyle::Never).from_writer(out);
    // The shortest decimal that reads back as the same f64 (ryu): lossless, and several times
    // faster than fixed-precision `format!`.
    let mut number = ryu::Buffer::new();
    for js in states {
        let path = [js.path.t, js.path.s, js.path.sdot];
        let joints = js.q.iter().chain(&js.qdot).chain(&js.qddot).chain(&js.tau);
        for &v in path.iter().chain(joints) {
            writer.write_field(number.format(v))?;
        }
        writer.write_record(None::<&[u8]>)?;
    }
    writer.flush().map_err(csv::Error::from)?;
    Ok(())
}

/// The column names of [`write_csv`], with units.
fn csv_header(model: &RobotModel) -> Vec<String> {
    let mut header = vec![
        "t [s]".to_string(),
        "s [-]".to_string(),
        "sdot [1/s]".to_string(),
    ];
    let units: Vec<[&str; 4]> = model
        .joints()
        .iter()
        .map(|j| match j.kind() {
            JointKind::Prismatic => ["m", "m/s", "m/s^2", "N"],
            _ => ["rad", "rad/s", "rad/s^2", "N m"],
        })
        .collect();
    for (which, prefix) in ["q", "qdot", "qddot", "tau"].iter().enumerate() {
        for (j, unit) in model.joints().iter().zip(&units) {
            header.push(format!("{prefix}_{} [{}]", j.name(), unit[which]));
        }
    }
    header
}
