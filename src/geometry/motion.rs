//! Motions of obstacles in time: a value type (parry's `NonlinearRigidMotion` is the pattern)
//! that gives the world placement of the obstacle frame at time `t` (s, from the start of the
//! motion being planned).
//!
//! [`Motion::pose_at`] is generic over the [`Scalar`], so that `d/dt` of an obstacle's world
//! H-form `A_o(t)`, `b_o(t)` (and `d²/dt²`) comes from forward-mode AD when `t = t_k(b)` is an
//! expression in the NLP variables.

use super::error::GeometryError;
use crate::scalar::Scalar;
use crate::spatial::{axis_rotation, Pose};
use nalgebra::{Rotation3, UnitQuaternion, Vector3};

/// The placement of an obstacle frame as a function of time.
#[derive(Clone, Debug, PartialEq)]
pub enum Motion {
    /// Does not move.
    Static(Pose<f64>),
    /// Constant linear velocity `linear` (m/s) of the frame origin and constant angular velocity
    /// `angular` (rad/s) about world-parallel axes through the frame origin:
    /// `r(t) = r₀ + v t`, `R(t) = exp([ω]× t) R₀` (both `v` and `ω` in world coordinates).
    ConstantVelocity {
        /// Placement at `t = 0`.
        start: Pose<f64>,
        /// Linear velocity of the origin (m/s, world).
        linear: Vector3<f64>,
        /// Angular velocity (rad/s, world axes).
        angular: Vector3<f64>,
    },
    /// Through waypoints in time: piecewise linear position, slerp orientation, constant before
    /// the first and after the last time.
    Waypoints(Waypoints),
}

impl Motion {
    /// A motion through `poses` at strictly increasing `times` (s); see [`Waypoints::new`].
    ///
    /// # Errors
    /// As [`Waypoints::new`].
    pub fn waypoints(times: Vec<f64>, poses: Vec<Pose<f64>>) -> Result<Self, GeometryError> {
        Waypoints::new(times, poses).map(Motion::Waypoints)
    }

    /// The solved trajectory of another robot (or any recorded motion): dense samples of the
    /// placement of that robot's body frame at `times` (s), e.g. its forward kinematics at
    /// `q(s(t))` on a fine time grid of its solution. Interpolated like
    /// [`Motion::waypoints`] (linear position, slerp orientation between samples), so sample
    /// densely enough (e.g. 1 ms) for the linear interpolation error to be negligible against
    /// the clearance `eps`.
    ///
    /// # Errors
    /// As [`Waypoints::new`].
    pub fn sampled(times: Vec<f64>, poses: Vec<Pose<f64>>) -> Result<Self, GeometryError> {
        Waypoints::from_samples(times, poses).map(Motion::Waypoints)
    }

    /// A constant-velocity motion (see [`Motion::ConstantVelocity`]) with checked input.
    ///
    /// # Errors
    /// Non-finite entries, or a start rotation that is not a rotation matrix.
    pub fn constant_velocity(
        start: Pose<f64>,
        linear: Vector3<f64>,
        angular: Vector3<f64>,
    ) -> Result<Self, GeometryError> {
        let start = check_pose("constant-velocity start pose", &start)?;
        for (what, v) in [("linear velocity", linear), ("angular velocity", angular)] {
            for x in v.iter() {
                if !x.is_finite() {
                    return Err(GeometryError::NonFinite {
                        what: what.into(),
                        value: *x,
                    });
                }
            }
        }
        Ok(Motion::ConstantVelocity {
            start,
            linear,
            angular,
        })
    }

    /// The one pose of a motion that never moves, if it never does: a static motion, a
    /// constant velocity of zero (linear and angular), or waypoints that all have the same pose
    /// (held before the first and after the last time). Such an obstacle's distance to a robot
    /// body depends on the path position `s` only, never on the timing.
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector3;
    /// use toppath::geometry::Motion;
    /// use toppath::spatial::Pose;
    /// let p = Pose::from_translation(Vector3::new(0.5, 0.0, 0.2));
    /// let parked = Motion::waypoints(vec![0.0, 2.0], vec![p, p]).unwrap();
    /// assert_eq!(parked.rest_pose(), Some(p));
    /// let moving = Motion::constant_velocity(p, Vector3::x(), Vector3::zeros()).unwrap();
    /// assert_eq!(moving.rest_pose(), None);
    /// ```
    pub fn rest_pose(&self) -> Option<Pose<f64>> {
        match self {
            Motion::Static(pose) => Some(*pose),
            Motion::ConstantVelocity {
                start,
                linear,
                angular,
            } => (*linear == Vector3::zeros() && *angular == Vector3::zeros()).then_some(*start),
            Motion::Waypoints(w) => {
                let first = w.poses[0];
                w.poses.iter().all(|p| *p == first).then_some(first)
            }
        }
    }

    /// An upper bound (m/s) on the speed of every point within `radius` (m) of the moving
    /// frame's origin at every time in `[t_a, t_b]` (s): `|v| + |ω| radius` of a constant
    /// velocity, the largest of `(|Δr| + angle · radius) / Δt` over the waypoint segments that
    /// meet the interval (linear position and slerp have constant speeds per segment), 0 at
    /// rest.
    pub fn speed_bound(&self, t_a: f64, t_b: f64, radius: f64) -> f64 {
        match self {
            Motion::Static(_) => 0.0,
            Motion::ConstantVelocity {
                linear, angular, ..
            } => linear.norm() + angular.norm() * radius,
            Motion::Waypoints(w) => {
                // The segments that meet [t_a, t_b]: from the last one starting at or before
                // t_a to the last one starting before t_b (binary search: dense recorded
                // motions have thousands).
                let first = w.times.partition_point(|&t| t <= t_a).saturating_sub(1);
                let end = w.times.partition_point(|&t| t < t_b).min(w.segments.len());
                (first..end)
                    .filter(|&i| w.times[i] < t_b && w.times[i + 1] > t_a)
                    .map(|i| {
                        let moved = (w.poses[i + 1].translation - w.poses[i].translation).norm();
                        (moved + w.segments[i].1.abs() * radius) / (w.times[i + 1] - w.times[i])
                    })
                    .fold(0.0, f64::max)
            }
        }
    }

    /// The same motion on a clock that starts `dt` seconds later: `shifted(dt).pose_at(t) ==
    /// pose_at(t + dt)` (a re-plan at time `t0` sees the obstacles on its own clock,
    /// [`crate::replan`]). A constant velocity starts from its pose at `dt`, waypoint times move
    /// by `−dt`; a static motion is unchanged.
    pub fn shifted(&self, dt: f64) -> Motion {
        match self {
            Motion::Static(pose) => Motion::Static(*pose),
            Motion::ConstantVelocity {
                linear, angular, ..
            } => Motion::ConstantVelocity {
                start: self.pose_at(dt),
                linear: *linear,
                angular: *angular,
            },
            Motion::Waypoints(w) => Motion::Waypoints(Waypoints {
                times: w.times.iter().map(|t| t - dt).collect(),
                poses: w.poses.clone(),
                segments: w.segments.clone(),
            }),
        }
    }

    /// When the motion comes to rest for good: the time (s) from which it stays at the pose it
    /// returns (0 for a motion at rest from the start; the last waypoint's time for waypoints,
    /// which hold their last pose), or `None` when it never stops.
    pub fn final_rest(&self) -> Option<(f64, Pose<f64>)> {
        match self {
            Motion::Waypoints(w) => {
                let last = w.poses.len() - 1;
                // From the first of the trailing equal poses on.
                let first_equal = (0..=last)
                    .rev()
                    .take_while(|&k| w.poses[k] == w.poses[last])
                    .last()
                    .unwrap_or(last);
                let from = if first_equal == 0 {
                    0.0
                } else {
                    w.times[first_equal]
                };
                Some((from, w.poses[last]))
            }
            other => other.rest_pose().map(|pose| (0.0, pose)),
        }
    }

    /// The placement of the obstacle frame in the world at time `t` (s).
    ///
    /// Generic over the scalar: with a dual number `t`, the derivative parts of the result are
    /// `dR/dt`, `dr/dt` (and higher derivatives for hyper-dual numbers). Derivatives are those
    /// of the formulas of each variant; a [`Motion::Waypoints`] motion is only piecewise smooth
    /// (kinks at the waypoint times, zero derivative outside the time range).
    ///
    /// # Example
    /// ```
    /// use nalgebra::Vector3;
    /// use num_dual::Dual64;
    /// use toppath::geometry::Motion;
    /// use toppath::spatial::Pose;
    /// let m = Motion::constant_velocity(
    ///     Pose::from_translation(Vector3::new(0.2, 0.15, 0.3)),
    ///     Vector3::new(0.5, 0.0, 0.0),
    ///     Vector3::zeros(),
    /// ).unwrap();
    /// let p = m.pose_at(Dual64::from(2.0).derivative());
    /// assert!((p.translation.x.re - 1.2).abs() < 1e-15);
    /// assert!((p.translation.x.eps - 0.5).abs() < 1e-15);
    /// ```
    pub fn pose_at<S: Scalar>(&self, t: S) -> Pose<S> {
        match self {
            Motion::Static(pose) => pose.cast(),
            Motion::ConstantVelocity {
                start,
                linear,
                angular,
            } => {
                let start: Pose<S> = start.cast();
                let v = linear.map(S::cst);
                let translation = start.translation + v * t;
                let rate = angular.norm();
                let rotation = if rate > 0.0 {
                    axis_rotation(&(angular / rate), t * S::cst(rate)) * start.rotation
                } else {
                    start.rotation
                };
                Pose::new(rotation, translation)
            }
            Motion::Waypoints(w) => w.pose_at(t),
        }
    }
}

/// Poses at strictly increasing times, interpolated linearly in position and by slerp in
/// orientation (constant outside `[times[0], times[last]]`).
#[derive(Clone, Debug, PartialEq)]
pub struct Waypoints {
    times: Vec<f64>,
    poses: Vec<Pose<f64>>,
    /// Per segment `i`: the unit axis (in the frame of pose `i`) and angle (rad) of
    /// `R_iᵀ R_{i+1}`.
    segments: Vec<(Vector3<f64>, f64)>,
}

impl Waypoints {
    /// Checks and stores the waypoints: `times` (s) strictly increasing and finite, one pose
    /// per time, every rotation orthonormal within `1e-6` (re-orthonormalised on storage).
    /// One waypoint gives a static motion.
    ///
    /// Between `t_i` and `t_{i+1}`, with `u = (t − t_i)/(t_{i+1} − t_i)`:
    /// `r = (1 − u) r_i + u r_{i+1}` and `R = R_i exp(u log(R_iᵀ R_{i+1}))` (the slerp, along
    /// the shorter arc).
    ///
    /// # Errors
    /// [`GeometryError::NoWaypoints`], [`GeometryError::LengthMismatch`],
    /// [`GeometryError::NonFinite`], [`GeometryError::TimesNotIncreasing`],
    /// [`GeometryError::NotARotation`].
    pub fn new(times: Vec<f64>, poses: Vec<Pose<f64>>) -> Result<Self, GeometryError> {
        if times.len() != poses.len() {
            return Err(GeometryError::LengthMismatch {
                what: "waypoint times against poses".into(),
                left: times.len(),
                right: poses.len(),
            });
        }
        if times.is_empty() {
            return Err(GeometryError::NoWaypoints);
        }
        for (i, t) in times.iter().enumerate() {
            if !t.is_finite() {
                return Err(GeometryError::NonFinite {
                    what: format!("waypoint time {i}"),
                    value: *t,
                });
            }
            if i > 0 && *t <= times[i - 1] {
                return Err(GeometryError::TimesNotIncreasing {
                    index: i,
                    previous: times[i - 1],
                    value: *t,
                });
            }
        }
        let poses = poses
            .iter()
            .enumerate()
            .map(|(i, p)| check_pose(&format!("waypoint pose {i}"), p))
            .collect::<Result<Vec<_>, _>>()?;
        let segments = poses
            .windows(2)
            .map(|w| {
                let rel =
                    Rotation3::from_matrix_unchecked(w[0].rotation.transpose() * w[1].rotation);
                match rel.axis_angle() {
                    Some((axis, angle)) => (axis.into_inner(), angle),
                    None => (Vector3::x(), 0.0),
                }
            })
            .collect();
        Ok(Self {
            times,
            poses,
            segments,
        })
    }

    /// Dense samples of a recorded motion (e.g. the body frame of another robot along its
    /// solved trajectory); the same as [`Waypoints::new`].
    ///
    /// # Errors
    /// As [`Waypoints::new`].
    pub fn from_samples(times: Vec<f64>, poses: Vec<Pose<f64>>) -> Result<Self, GeometryError> {
        Self::new(times, poses)
    }

    /// The waypoint times (s).
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The waypoint poses (rotations re-orthonormalised).
    pub fn poses(&self) -> &[Pose<f64>] {
        &self.poses
    }

    /// The interpolated placement at time `t` (s); see [`Motion::pose_at`].
    pub fn pose_at<S: Scalar>(&self, t: S) -> Pose<S> {
        let tv = t.value();
        if tv.is_nan() {
            // No segment contains a NaN time: propagate it like the other motions do.
            let nan = S::cst(f64::NAN);
            return Pose::new(
                nalgebra::Matrix3::from_element(nan),
                Vector3::from_element(nan),
            );
        }
        let last = self.times.len() - 1;
        if last == 0 || tv <= self.times[0] {
            return self.poses[0].cast();
        }
        if tv >= self.times[last] {
            return self.poses[last].cast();
        }
        // Segment i with times[i] <= t < times[i+1].
        let i = self.times.partition_point(|&x| x <= tv) - 1;
        let (t0, t1) = (self.times[i], self.times[i + 1]);
        let u = (t - S::cst(t0)) / S::cst(t1 - t0);
        let a: Pose<S> = self.poses[i].cast();
        let b: Pose<S> = self.poses[i + 1].cast();
        let translation = a.translation + (b.translation - a.translation) * u;
        let (axis, angle) = self.segments[i];
        let rotation = a.rotation * axis_rotation(&axis, u * S::cst(angle));
        Pose::new(rotation, translation)
    }
}

/// Checks a pose (finite, rotation orthonormal with det +1 within 1e-6) and returns it with an
/// exactly orthonormalised rotation.
fn check_pose(what: &str, pose: &Pose<f64>) -> Result<Pose<f64>, GeometryError> {
    for x in pose.rotation.iter().chain(pose.translation.iter()) {
        if !x.is_finite() {
            return Err(GeometryError::NonFinite {
                what: what.into(),
                value: *x,
            });
        }
    }
    let r = pose.rotation;
    let error = (r.transpose() * r - nalgebra::Matrix3::identity()).norm();
    let det = r.determinant();
    if error > 1e-6 || det <= 0.0 {
        return Err(GeometryError::NotARotation {
            what: what.into(),
            error,
            det,
        });
    }
    // `from_rotation_matrix` assumes an orthonormal input and does not normalise its result:
    // normalise, so that the stored rotation is orthonormal to round-off.
    let q = UnitQuaternion::new_normalize(
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r)).into_inner(),
    );
    Ok(Pose::new(
        *q.to_rotation_matrix().matrix(),
        pose.translation,
    ))
}
