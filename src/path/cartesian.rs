//! Cartesian paths of a frame: a straight line or a polyline through poses, turned into joint
//! space by damped least-squares inverse kinematics and splined.
//!
//! The Cartesian parameter is arc length: `s` is the travelled fraction of the total
//! translation length of the polyline. The path is sampled at `K` uniform values of `s` plus
//! the corners of the polyline; each sample is solved by IK warm-started from the previous one
//! (the first from the seed), and a not-a-knot C² cubic spline through the joint samples (knots
//! at the sample parameters) gives `q(s)`, `q'(s)`, `q''(s)`. The spline is then checked at every
//! interval midpoint (position and orientation of the frame against the Cartesian target);
//! every interval that deviates more than the tolerance is split by a new IK sample seeded from
//! the spline, until none does.
//!
//! At a polyline corner the Cartesian path has a kink, which a C² joint path can follow only to
//! the tolerance: the refinement concentrates knots there, and `q''` grows near the corner as
//! the tolerance shrinks, so the robot must almost stop at a corner. Add intermediate poses that
//! round the corner where that is not wanted.

use super::spline::{EndCondition, JointSpline};
use super::{GeometricPath, PathError, PathPoint};
use crate::algorithm::{attached_frame_pose, frame_jacobian, AttachedFrame, RobotData};
use crate::robot::RobotModel;
use crate::spatial::Pose;
use nalgebra::{DVector, Matrix3, Matrix6, Rotation3, UnitQuaternion, Vector3, Vector6};

/// How the orientation of the frame evolves along a Cartesian path.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OrientationMode {
    /// The orientation of the first pose throughout (the others' orientations are ignored).
    Fixed,
    /// Per segment, the geodesic (slerp) from one pose's orientation to the next, at the same
    /// fraction as the translation.
    Interpolated,
}

/// Settings of the damped least-squares IK, `Δq = Jᵀ (J Jᵀ + λ² I)⁻¹ e` with `e` the 6-vector of
/// position error (m) and orientation error (rotation vector, rad) in world coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkSettings {
    /// Damping `λ` (default 1e-3; > 0).
    pub damping: f64,
    /// Iterations per sample (default 100; the first sample, from the seed, gets 10×).
    pub max_iterations: usize,
    /// Position tolerance (m, default 1e-10).
    pub position_tolerance: f64,
    /// Orientation tolerance (rad, default 1e-10).
    pub orientation_tolerance: f64,
    /// Largest joint step per iteration (rad or m, Euclidean norm, default 0.2).
    pub max_step: f64,
}

impl Default for IkSettings {
    fn default() -> Self {
        Self {
            damping: 1e-3,
            max_iterations: 100,
            position_tolerance: 1e-10,
            orientation_tolerance: 1e-10,
            max_step: 0.2,
        }
    }
}

/// Settings of the sampling of a Cartesian path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CartesianSettings {
    /// IK settings.
    pub ik: IkSettings,
    /// Uniform intervals of the first sampling (default 64; >= 3).
    pub initial_intervals: usize,
    /// Largest number of spline intervals the refinement may reach (default 16384).
    pub max_intervals: usize,
    /// Largest allowed deviation of the splined path from the Cartesian target, in position (m)
    /// and orientation (rad) at every interval midpoint (default 1e-7).
    pub tolerance: f64,
}

impl Default for CartesianSettings {
    fn default() -> Self {
        Self {
            ik: IkSettings::default(),
            initial_intervals: 64,
            max_intervals: 16384,
            tolerance: 1e-7,
        }
    }
}

impl CartesianSettings {
    fn validate(&self) -> Result<(), PathError> {
        let checks: [(&'static str, f64, bool, &'static str); 6] = [
            (
                "ik.damping",
                self.ik.damping,
                self.ik.damping > 0.0,
                "must be > 0",
            ),
            (
                "ik.position_tolerance",
                self.ik.position_tolerance,
                self.ik.position_tolerance > 0.0,
                "must be > 0",
            ),
            (
                "ik.orientation_tolerance",
                self.ik.orientation_tolerance,
                self.ik.orientation_tolerance > 0.0,
                "must be > 0",
            ),
            (
                "ik.max_step",
                self.ik.max_step,
                self.ik.max_step > 0.0,
                "must be > 0",
            ),
            (
                "tolerance",
                self.tolerance,
                self.tolerance > 0.0,
                "must be > 0",
            ),
            (
                "initial_intervals",
                self.initial_intervals as f64,
                self.initial_intervals >= 3 && self.initial_intervals <= self.max_intervals,
                "must be >= 3 and <= max_intervals",
            ),
        ];
        for (name, value, ok, reason) in checks {
            if !ok || !value.is_finite() {
                return Err(PathError::InvalidSetting {
                    name,
                    value,
                    reason,
                });
            }
        }
        if self.ik.max_iterations == 0 {
            return Err(PathError::InvalidSetting {
                name: "ik.max_iterations",
                value: 0.0,
                reason: "must be >= 1",
            });
        }
        Ok(())
    }
}

/// The Cartesian target: a polyline of poses parametrised by translation arc length.
#[derive(Clone, Debug, PartialEq)]
struct Polyline {
    poses: Vec<Pose<f64>>,
    /// Cumulative arc length fraction at each pose (0 .. 1).
    stations: Vec<f64>,
    orientation: OrientationMode,
}

impl Polyline {
    fn new(poses: &[Pose<f64>], orientation: OrientationMode) -> Result<Self, PathError> {
        if poses.len() < 2 {
            return Err(PathError::TooFewWaypoints {
                got: poses.len(),
                needed: 2,
            });
        }
        for (i, p) in poses.iter().enumerate() {
            let bad = p
                .translation
                .iter()
                .chain(p.rotation.iter())
                .find(|x| !x.is_finite());
            if let Some(&value) = bad {
                return Err(PathError::NonFinite {
                    what: "pose",
                    index: i,
                    value,
                });
            }
        }
        let lengths: Vec<f64> = poses
            .windows(2)
            .map(|w| (w[1].translation - w[0].translation).norm())
            .collect();
        let total: f64 = lengths.iter().sum();
        if total <= 1e-12 {
            return Err(PathError::ZeroLength);
        }
        if let Some(i) = lengths.iter().position(|&l| l <= 1e-12) {
            return Err(PathError::DuplicateWaypoint {
                index: i + 1,
                distance: lengths[i],
            });
        }
        let mut stations = vec![0.0];
        let mut acc = 0.0;
        for l in &lengths {
            acc += l;
            stations.push(acc / total);
        }
        *stations.last_mut().expect("two poses at least") = 1.0;
        Ok(Self {
            poses: poses.to_vec(),
            stations,
            orientation,
        })
    }

    /// The target pose at `s ∈ [0, 1]`.
    fn at(&self, s: f64) -> Pose<f64> {
        let k = self.poses.len() - 1;
        let i = (0..k).find(|&i| s <= self.stations[i + 1]).unwrap_or(k - 1);
        let (a, b) = (&self.poses[i], &self.poses[i + 1]);
        let u =
            ((s - self.stations[i]) / (self.stations[i + 1] - self.stations[i])).clamp(0.0, 1.0);
        let translation = a.translation + (b.translation - a.translation) * u;
        let rotation = match self.orientation {
            OrientationMode::Fixed => self.poses[0].rotation,
            OrientationMode::Interpolated => {
                let rel = rotation_log(&(a.rotation.transpose() * b.rotation));
                let step = Rotation3::from_scaled_axis(rel * u);
                a.rotation * step.matrix()
            }
        };
        Pose::new(rotation, translation)
    }
}

/// The rotation vector `θ a` of a rotation matrix (robust for every angle, through the unit
/// quaternion with non-negative real part).
fn rotation_log(r: &Matrix3<f64>) -> Vector3<f64> {
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r));
    let (w, v) = if q.w < 0.0 {
        (-q.w, -q.imag())
    } else {
        (q.w, q.imag())
    };
    let s = v.norm();
    if s < 1e-300 {
        return v * 2.0;
    }
    v * (2.0 * s.atan2(w) / s)
}

/// Position and orientation error from `current` to `target`: `(p_t - p, log(R_t Rᵀ))`, world
/// coordinates.
fn pose_error(target: &Pose<f64>, current: &Pose<f64>) -> Vector6<f64> {
    let dp = target.translation - current.translation;
    let rel: Matrix3<f64> = target.rotation * current.rotation.transpose();
    let dr = rotation_log(&rel);
    Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}

/// Damped least-squares IK of one target from `q` (updated in place).
/// Returns `Err((position error, orientation error, iterations))` when it does not converge.
fn solve_ik(
    model: &RobotModel,
    data: &mut RobotData<f64>,
    frame: &AttachedFrame,
    target: &Pose<f64>,
    q: &mut DVector<f64>,
    ik: &IkSettings,
    max_iterations: usize,
) -> Result<(), PathError> {
    let lambda2 = ik.damping * ik.damping;
    let mut e = Vector6::zeros();
    for it in 0..=max_iterations {
        let pose = attached_frame_pose(model, data, q.as_slice(), frame)?;
        e = pose_error(target, &pose);
        let (ep, er) = (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm());
        if ep <= ik.position_tolerance && er <= ik.orientation_tolerance {
            return Ok(());
        }
        if it == max_iterations {
            break;
        }
        let j = frame_jacobian(model, data, q.as_slice(), frame)?;
        let a: Matrix6<f64> = j * j.transpose() + Matrix6::identity() * lambda2;
        let Some(chol) = a.cholesky() else {
            break;
        };
        let mut dq = j.transpose() * chol.solve(&e);
        let norm = dq.norm();
        if norm > ik.max_step {
            dq *= ik.max_step / norm;
        }
        *q += dq;
    }
    Err(PathError::IkResidual {
        s: f64::NAN, // filled in by the caller
        position_error: e.fixed_rows::<3>(0).norm(),
        orientation_error: e.fixed_rows::<3>(3).norm(),
        iterations: max_iterations,
    })
}

/// A Cartesian line or polyline of a frame, as a joint-space path.
#[derive(Clone, Debug, PartialEq)]
pub struct CartesianPath {
    target: Polyline,
    spline: JointSpline,
    max_deviation: f64,
}

impl CartesianPath {
    /// The straight line of `frame` from `start` to `end` (world placements).
    ///
    /// # Errors
    /// As [`CartesianPath::polyline`].
    pub fn line(
        model: &RobotModel,
        frame: &AttachedFrame,
        start: &Pose<f64>,
        end: &Pose<f64>,
        orientation: OrientationMode,
        seed: &[f64],
        settings: &CartesianSettings,
    ) -> Result<Self, PathError> {
        Self::polyline(model, frame, &[*start, *end], orientation, seed, settings)
    }

    /// The polyline of `frame` through `poses` (world placements, at least 2), starting the IK
    /// from `seed` (size `n`).
    ///
    /// # Errors
    /// [`PathError::IkResidual`] (unreachable target, with its `s`),
    /// [`PathError::JointLimit`] (with `s` and the joint), [`PathError::DuplicateWaypoint`],
    /// [`PathError::ZeroLength`], [`PathError::TooFewWaypoints`], [`PathError::NonFinite`],
    /// [`PathError::Dimension`] (seed size), [`PathError::InvalidSetting`],
    /// [`PathError::Accuracy`] (refinement limit reached), [`PathError::Algorithm`] (a frame of
    /// another model).
    pub fn polyline(
        model: &RobotModel,
        frame: &AttachedFrame,
        poses: &[Pose<f64>],
        orientation: OrientationMode,
        seed: &[f64],
        settings: &CartesianSettings,
    ) -> Result<Self, PathError> {
        settings.validate()?;
        if seed.len() != model.dof() {
            return Err(PathError::Dimension {
                argument: "seed",
                expected: model.dof(),
                got: seed.len(),
            });
        }
        if let Some((index, &value)) = seed.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(PathError::NonFinite {
                what: "seed",
                index,
                value,
            });
        }
        let target = Polyline::new(poses, orientation)?;
        let mut data = RobotData::<f64>::new(model);
        let ik = &settings.ik;
        let at = |e: PathError, s: f64| match e {
            PathError::IkResidual {
                position_error,
                orientation_error,
                iterations,
                ..
            } => PathError::IkResidual {
                s,
                position_error,
                orientation_error,
                iterations,
            },
            other => other,
        };
        // First sampling: uniform in s, plus a knot at every polyline corner.
        let k0 = settings.initial_intervals;
        let mut knots: Vec<f64> = (0..=k0).map(|i| i as f64 / k0 as f64).collect();
        for &c in &target.stations[1..target.stations.len() - 1] {
            knots.retain(|&t| (t - c).abs() > 1e-9);
            knots.push(c);
        }
        knots.sort_by(f64::total_cmp);
        let mut samples: Vec<DVector<f64>> = Vec::with_capacity(knots.len());
        let mut q = DVector::from_column_slice(seed);
        for (i, &s) in knots.iter().enumerate() {
            let iters = if i == 0 {
                ik.max_iterations * 10
            } else {
                ik.max_iterations
            };
            solve_ik(model, &mut data, frame, &target.at(s), &mut q, ik, iters)
                .map_err(|e| at(e, s))?;
            check_limits(model, &q, s)?;
            samples.push(q.clone());
        }
        // Local refinement: split every interval whose midpoint deviates more than the
        // tolerance, with a new IK sample seeded by the spline.
        let mut point = PathPoint::zeros(model.dof());
        loop {
            let spline = JointSpline::with_knots(&knots, &samples, EndCondition::NotAKnot)?;
            let mut worst = (0.0f64, 0.0f64);
            let mut splits: Vec<(usize, f64, DVector<f64>)> = Vec::new();
            for i in 0..knots.len() - 1 {
                let s = 0.5 * (knots[i] + knots[i + 1]);
                spline.evaluate_into(s, &mut point)?;
                check_limits(model, &point.q, s)?;
                let pose = attached_frame_pose(model, &mut data, point.q.as_slice(), frame)?;
                let e = pose_error(&target.at(s), &pose);
                let dev = e.fixed_rows::<3>(0).norm().max(e.fixed_rows::<3>(3).norm());
                if dev > worst.0 {
                    worst = (dev, s);
                }
                if dev > settings.tolerance {
                    splits.push((i, s, point.q.clone()));
                }
            }
            if splits.is_empty() {
                return Ok(Self {
                    target,
                    spline,
                    max_deviation: worst.0,
                });
            }
            let intervals = knots.len() - 1;
            if intervals + splits.len() > settings.max_intervals {
                return Err(PathError::Accuracy {
                    s: worst.1,
                    deviation: worst.0,
                    tolerance: settings.tolerance,
                    intervals,
                });
            }
            // Insert from the back so that earlier indices stay valid.
            for (i, s, mut qm) in splits.into_iter().rev() {
                solve_ik(
                    model,
                    &mut data,
                    frame,
                    &target.at(s),
                    &mut qm,
                    ik,
                    ik.max_iterations,
                )
                .map_err(|e| at(e, s))?;
                check_limits(model, &qm, s)?;
                knots.insert(i + 1, s);
                samples.insert(i + 1, qm);
            }
        }
    }

    /// The Cartesian target pose of the frame at `s ∈ [0, 1]` (clamped), world coordinates.
    pub fn target(&self, s: f64) -> Pose<f64> {
        self.target.at(s.clamp(0.0, 1.0))
    }

    /// The joint spline that realises the path.
    pub fn joint_spline(&self) -> &JointSpline {
        &self.spline
    }

    /// Number of spline intervals after refinement.
    pub fn intervals(&self) -> usize {
        self.spline.knots().len() - 1
    }

    /// The largest deviation (m or rad) found at the interval midpoints.
    pub fn max_deviation(&self) -> f64 {
        self.max_deviation
    }
}

fn check_limits(model: &RobotModel, q: &DVector<f64>, s: f64) -> Result<(), PathError> {
    for (j, &value) in model.joints().iter().zip(q.iter()) {
        let l = j.limits();
        if value < l.lower || value > l.upper {
            return Err(PathError::JointLimit {
                s,
                joint: j.name().to_string(),
                value,
                lower: l.lower,
                upper: l.upper,
            });
        }
    }
    Ok(())
}

impl<S: crate::scalar::Scalar> GeometricPath<S> for CartesianPath {
    fn dof(&self) -> usize {
        GeometricPath::<S>::dof(&self.spline)
    }

    fn evaluate_into(&self, s: S, out: &mut PathPoint<S>) -> Result<(), PathError> {
        self.spline.evaluate_into(s, out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_log_is_the_inverse_of_exp() {
        for v in [
            Vector3::new(1e-14, 0.0, -2e-14),
            Vector3::new(0.3, -0.2, 0.1),
            Vector3::new(0.0, 0.0, 3.1),
        ] {
            let r = *Rotation3::from_scaled_axis(v).matrix();
            assert!((rotation_log(&r) - v).norm() < 1e-12, "{v:?}");
        }
        assert_eq!(rotation_log(&Matrix3::identity()), Vector3::zeros());
    }

    #[test]
    fn polyline_interpolates_orientation_along_the_geodesic() {
        let a = Pose::<f64>::from_xyz_rpy([0.0, 0.0, 0.0], [0.0, 0.0, 0.0]);
        let b = Pose::<f64>::from_xyz_rpy([1.0, 0.0, 0.0], [0.0, 0.0, 1.0]);
        let p = Polyline::new(&[a, b], OrientationMode::Interpolated).unwrap();
        let mid = p.at(0.5);
        assert!((mid.translation - Vector3::new(0.5, 0.0, 0.0)).norm() < 1e-15);
        let expected = Pose::<f64>::from_xyz_rpy([0.0; 3], [0.0, 0.0, 0.5]).rotation;
        assert!((mid.rotation - expected).norm() < 1e-15);
        let fixed = Polyline::new(&[a, b], OrientationMode::Fixed).unwrap();
        assert_eq!(fixed.at(0.7).rotation, a.rotation);
    }
}
