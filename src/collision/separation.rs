//! The separation rows of eq. (12) at one (pair, node or interior point): the block of problem
//! (13) that carries the obstacle's motion, with its derivatives written by hand.
//!
//! The outputs are linear in the duals: `y = Σ_i λ_i a_i + Σ_j μ_j c_j(τ)` with the robot
//! face terms `a_i = (−b_i, n_i)` (constants: the path is known) and the obstacle face terms
//! `c_j(τ) = (−(R(τ) n_j · r(τ) + b_j), R(τ) n_j)` at the time `τ` of the point (`t_k` at a
//! node, [`InteriorPoint::time`] inside an interval). So the Jacobian needs `c_j`, `c_j'` and
//! `∂τ`, and the Hessian (pairs time–μ and time–time only) `c_j''` and `∂²τ` as well: one
//! hyper-dual evaluation of the motion at `τ` gives every `c_j` with its first two derivatives,
//! where AD over the whole block took one pass per Hessian pair and per input beyond 16, each
//! over every face (measured: BENCHMARKS.md §13).

use std::sync::{Arc, Mutex};

use nalgebra::Vector3;
use num_dual::HyperDual64;

use crate::geometry::{ConvexPolyhedron, Motion};
use crate::nlp::Block;
use crate::scalar::Scalar;
use crate::spatial::Pose;

/// The dual constraints of eq. (12) without the norm: outputs
/// `(−b_rᵀλ − b_o(t)ᵀμ, A_rᵀλ + A_o(t)ᵀμ)` (4 values) on inputs `(λ, μ, t)` at a node, or
/// `(λ, μ, t_k, e_k, e_{k+1})` at a point inside interval `k` on the path clock, or
/// `(λ, μ, t_k, t_{k+1})` on the time clock (see [`InteriorPoint`]).
pub(crate) struct DualSeparation {
    /// World normals of the robot part at this node (rows of `A_r`).
    pub robot_normals: Vec<Vector3<f64>>,
    /// World offsets `b_r`.
    pub robot_offsets: Vec<f64>,
    /// The obstacle part in its own frame.
    pub obstacle: Arc<ConvexPolyhedron>,
    /// The obstacle's motion (pose in time).
    pub motion: Arc<Motion>,
    /// `None` at a node; inside an interval, where.
    pub interior: Option<InteriorPoint>,
    /// The face terms at the time inputs they were last computed for.
    pub face_cache: FaceCache,
}

/// The face terms of a [`DualSeparation`] at the time inputs of its last Jacobian or Hessian:
/// an interior-point method evaluates the Jacobian after a step and the Hessian at the start of
/// the next iteration at the same point, and both need the same terms (one hyper-dual motion
/// evaluation and a rotation per obstacle face: about a third of the derivative callbacks'
/// instructions on two_robots B, BENCHMARKS.md §20).
#[derive(Default)]
pub(crate) struct FaceCache(Mutex<Option<([u64; 3], FaceTerms)>>);

/// A point inside interval `k`: the robot part placed at `s_k + θ Δs_k`, the obstacle at the
/// point's time, which follows the variables by its [`PointClock`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InteriorPoint {
    /// Fraction `θ ∈ (0, 1)` of the interval where the robot part is placed.
    pub theta: f64,
    /// Interval length `Δs_k`.
    pub ds: f64,
    /// How the point's time follows the variables.
    pub clock: PointClock,
}

/// How the time of an [`InteriorPoint`] follows the variables of its interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PointClock {
    /// The time the robot reaches `θ`: with constant `s̈` in the interval,
    /// `t = t_k + 2θΔs / (e_k + √((1 − θ) e_k² + θ e_{k+1}²))` (the speed there is
    /// `√((1 − θ) b_k + θ b_{k+1})`), on inputs `(t_k, e_k, e_{k+1})`. Right where the robot
    /// sweeps past the obstacle.
    Path,
    /// A fixed fraction `φ ∈ (0, 1)` of the interval's duration, `t = t_k + φ (t_{k+1} − t_k)`,
    /// on inputs `(t_k, t_{k+1})`: for an interval the robot crawls through while the obstacle
    /// moves past (it waits there), where the closest approach is a moment of the obstacle's
    /// motion and the time of a fixed `θ` moves by seconds as the crawl's speeds change. The
    /// robot part stays at `θ`; the constraint asks for the distance its part can move within
    /// the interval more, so that it holds wherever the robot is in the interval then.
    Time {
        /// Fraction `φ` of the interval's duration.
        phi: f64,
    },
}

impl InteriorPoint {
    /// Number of time inputs: 3 for [`PointClock::Path`], 2 for [`PointClock::Time`].
    pub fn time_inputs(&self) -> usize {
        match self.clock {
            PointClock::Path => 3,
            PointClock::Time { .. } => 2,
        }
    }

    /// The time inputs of the point in interval `k` from the node times `t` and speeds `e`
    /// (the NLP's variable indices, or their values): `(t_k, e_k, e_{k+1})` on the path clock,
    /// `(t_k, t_{k+1})` on the time clock.
    pub fn time_inputs_of<T>(
        &self,
        k: usize,
        t: impl Fn(usize) -> T,
        e: impl Fn(usize) -> T,
    ) -> Vec<T> {
        match self.clock {
            PointClock::Path => vec![t(k), e(k), e(k + 1)],
            PointClock::Time { .. } => vec![t(k), t(k + 1)],
        }
    }

    /// The time at the point from its time inputs (see [`PointClock`]).
    pub fn time<S: Scalar>(&self, inputs: &[S]) -> S {
        match self.clock {
            PointClock::Path => {
                let (t_k, e_k, e_next) = (inputs[0], inputs[1], inputs[2]);
                let theta = self.theta;
                let speed = (e_k * e_k * (1.0 - theta) + e_next * e_next * theta).sqrt();
                t_k + (e_k + speed + 1e-300).recip() * (2.0 * theta * self.ds)
            }
            PointClock::Time { phi } => inputs[0] + (inputs[1] - inputs[0]) * phi,
        }
    }
}

impl DualSeparation {
    fn time_inputs(&self) -> usize {
        self.interior.map_or(1, |p| p.time_inputs())
    }
}

impl Block for DualSeparation {
    fn num_inputs(&self) -> usize {
        self.robot_normals.len() + self.obstacle.num_faces() + self.time_inputs()
    }
    fn num_outputs(&self) -> usize {
        4
    }
    fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
        let (mr, mo) = (self.robot_normals.len(), self.obstacle.num_faces());
        let (lambda, rest) = x.split_at(mr);
        let (mu, t) = rest.split_at(mo);
        let time = match &self.interior {
            None => t[0],
            Some(point) => point.time(t),
        };
        let pose: Pose<S> = self.motion.pose_at(time);
        let mut bound = S::zero();
        let mut normal = Vector3::<S>::zeros();
        for ((n, &b), &l) in self
            .robot_normals
            .iter()
            .zip(&self.robot_offsets)
            .zip(lambda)
        {
            bound -= l * b;
            normal += Vector3::new(S::cst(n.x), S::cst(n.y), S::cst(n.z)) * l;
        }
        for ((n, &b), &m) in self
            .obstacle
            .normals()
            .iter()
            .zip(self.obstacle.offsets())
            .zip(mu)
        {
            // World face: n_w = R n, b_w = b + n_w · r.
            let nw = pose.rotation * Vector3::new(S::cst(n.x), S::cst(n.y), S::cst(n.z));
            let bw = nw.dot(&pose.translation) + b;
            bound -= m * bw;
            normal += nw * m;
        }
        out[0] = bound;
        out[1] = normal.x;
        out[2] = normal.y;
        out[3] = normal.z;
    }
    fn hessian_pairs(&self) -> Option<Vec<(usize, usize)>> {
        // λ enters linearly; μ multiplies functions of the time inputs, which enter
        // nonlinearly.
        let (mr, mo) = (self.robot_normals.len(), self.obstacle.num_faces());
        let first_time = mr + mo;
        let mut pairs = Vec::new();
        for t in first_time..first_time + self.time_inputs() {
            pairs.extend((mr..mr + mo).map(|j| (t, j)));
            pairs.extend((first_time..=t).map(|u| (t, u)));
        }
        Some(pairs)
    }

    fn jacobian_by_hand(&self, x: &[f64], jac: &mut [f64]) -> bool {
        let (mr, mo) = (self.robot_normals.len(), self.obstacle.num_faces());
        let n_in = x.len();
        let mu = &x[mr..mr + mo];
        for (i, (n, &b)) in self
            .robot_normals
            .iter()
            .zip(&self.robot_offsets)
            .enumerate()
        {
            for (o, v) in [-b, n.x, n.y, n.z].into_iter().enumerate() {
                jac[o * n_in + i] = v;
            }
        }
        self.with_face_terms(&x[mr + mo..], |terms| {
            for (j, c) in terms.value.iter().enumerate() {
                for o in 0..4 {
                    jac[o * n_in + mr + j] = c[o];
                }
            }
            for o in 0..4 {
                let dy_dtau: f64 = mu.iter().zip(&terms.first).map(|(m, c)| m * c[o]).sum();
                for a in 0..self.time_inputs() {
                    jac[o * n_in + mr + mo + a] = dy_dtau * terms.time_gradient[a];
                }
            }
        });
        true
    }

    fn weighted_hessian_by_hand(
        &self,
        x: &[f64],
        weights: &[f64],
        pairs: &[(usize, usize)],
        hess: &mut [f64],
    ) -> bool {
        let (mr, mo) = (self.robot_normals.len(), self.obstacle.num_faces());
        let first_time = mr + mo;
        let mu = &x[mr..first_time];
        self.with_face_terms(&x[first_time..], |terms| {
            // w · c_j' and Σ_j μ_j w · c_j', Σ_j μ_j w · c_j''.
            let slope_of = |j: usize| dot4(weights, &terms.first[j]);
            let slope: f64 = mu.iter().enumerate().map(|(j, m)| m * slope_of(j)).sum();
            let curvature: f64 = mu
                .iter()
                .zip(&terms.second)
                .map(|(m, c)| m * dot4(weights, c))
                .sum();
            let (g, h) = (&terms.time_gradient, &terms.time_hessian);
            for (out, &(i, j)) in hess.iter_mut().zip(pairs) {
                *out = if i < first_time {
                    0.0
                } else if j >= first_time {
                    let (a, b) = (i - first_time, j - first_time);
                    curvature * g[a] * g[b] + slope * h[a][b]
                } else if j >= mr {
                    slope_of(j - mr) * g[i - first_time]
                } else {
                    0.0
                };
            }
        });
        true
    }
}

/// The obstacle face terms `c_j(τ)` (4 values each) with their first and second derivatives
/// in `τ`, and the time `τ` with its gradient and Hessian in the time inputs.
struct FaceTerms {
    value: Vec<[f64; 4]>,
    first: Vec<[f64; 4]>,
    second: Vec<[f64; 4]>,
    /// `∂τ/∂t_a` for the time inputs (1, 2 or 3).
    time_gradient: [f64; 3],
    /// `∂²τ/∂t_a∂t_b`.
    time_hessian: [[f64; 3]; 3],
}

impl DualSeparation {
    /// Runs `f` on the face terms at `time_inputs` (at most 3), computed only when the inputs
    /// differ from the last ones (bit for bit: the terms are the same numbers either way).
    fn with_face_terms<R>(&self, time_inputs: &[f64], f: impl FnOnce(&FaceTerms) -> R) -> R {
        let mut key = [u64::MAX; 3];
        for (k, v) in key.iter_mut().zip(time_inputs) {
            *k = v.to_bits();
        }
        // A poisoned lock only means another evaluation panicked midway: the terms are
        // recomputed below when their key is not this one.
        let mut cache = self.face_cache.0.lock().unwrap_or_else(|e| e.into_inner());
        match &*cache {
            Some((cached, terms)) if *cached == key => f(terms),
            _ => {
                let terms = self.face_terms(time_inputs);
                let result = f(&terms);
                *cache = Some((key, terms));
                result
            }
        }
    }

    // The time's Hessian is filled as the symmetric matrix it is, by index.
    #[allow(clippy::needless_range_loop)]
    fn face_terms(&self, time_inputs: &[f64]) -> FaceTerms {
        let mut time_gradient = [0.0; 3];
        let mut time_hessian = [[0.0; 3]; 3];
        let tau = match &self.interior {
            None => {
                time_gradient[0] = 1.0;
                time_inputs[0]
            }
            Some(point) => {
                let inputs = point.time_inputs();
                let at = |a: Option<usize>, b: Option<usize>| {
                    let v: Vec<HyperDual64> = (0..inputs)
                        .map(|k| {
                            HyperDual64::new(
                                time_inputs[k],
                                if a == Some(k) { 1.0 } else { 0.0 },
                                if b == Some(k) { 1.0 } else { 0.0 },
                                0.0,
                            )
                        })
                        .collect();
                    point.time(&v)
                };
                for a in 0..inputs {
                    for b in 0..=a {
                        let d = at(Some(a), Some(b));
                        time_gradient[a] = d.eps1;
                        time_hessian[a][b] = d.eps1eps2;
                        time_hessian[b][a] = d.eps1eps2;
                    }
                }
                at(None, None).re
            }
        };
        let pose: Pose<HyperDual64> = self.motion.pose_at(HyperDual64::new(tau, 1.0, 1.0, 0.0));
        let faces = self.obstacle.num_faces();
        let (mut value, mut first, mut second) = (
            Vec::with_capacity(faces),
            Vec::with_capacity(faces),
            Vec::with_capacity(faces),
        );
        for (n, &b) in self.obstacle.normals().iter().zip(self.obstacle.offsets()) {
            let nw = pose.rotation * Vector3::new(n.x, n.y, n.z).map(HyperDual64::from);
            let bw = nw.dot(&pose.translation) + b;
            let c = [-bw, nw.x, nw.y, nw.z];
            value.push(c.map(|v| v.re));
            first.push(c.map(|v| v.eps1));
            second.push(c.map(|v| v.eps1eps2));
        }
        FaceTerms {
            value,
            first,
            second,
            time_gradient,
            time_hessian,
        }
    }
}

fn dot4(w: &[f64], c: &[f64; 4]) -> f64 {
    w[0] * c[0] + w[1] * c[1] + w[2] * c[2] + w[3] * c[3]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nlp::ad::{jacobian, weighted_hessian, AdScratch};
    use crate::spatial::Pose;
    use nalgebra::Matrix3;

    fn block(motion: Motion, interior: Option<InteriorPoint>) -> DualSeparation {
        let obstacle = ConvexPolyhedron::cuboid(Vector3::new(0.1, 0.2, 0.15)).unwrap();
        DualSeparation {
            robot_normals: vec![
                Vector3::new(1.0, 0.0, 0.0),
                Vector3::new(0.0, 0.6, 0.8),
                Vector3::new(-0.6, 0.0, -0.8),
            ],
            robot_offsets: vec![0.3, -0.2, 0.1],
            obstacle: Arc::new(obstacle),
            motion: Arc::new(motion),
            interior,
            face_cache: FaceCache::default(),
        }
    }

    /// Hand derivatives equal AD's (to round-off) for a rotating and translating obstacle and
    /// for a recorded one, at nodes and inside intervals.
    #[test]
    fn hand_derivatives_equal_the_ad_ones_at_each_point() {
        let rotating = Motion::ConstantVelocity {
            start: Pose::new(Matrix3::identity(), Vector3::new(0.4, -0.1, 0.3)),
            linear: Vector3::new(0.5, 0.1, -0.2),
            angular: Vector3::new(0.3, -1.1, 0.7),
        };
        let turn =
            |a: f64| nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), a).into_inner();
        let recorded = Motion::waypoints(
            vec![0.0, 0.5, 1.0],
            vec![
                Pose::new(turn(0.0), Vector3::new(0.0, 0.0, 0.0)),
                Pose::new(turn(0.8), Vector3::new(0.2, 0.1, 0.0)),
                Pose::new(turn(1.5), Vector3::new(0.3, 0.4, 0.1)),
            ],
        )
        .unwrap();
        let inside = Some(InteriorPoint {
            theta: 0.35,
            ds: 0.02,
            clock: PointClock::Path,
        });
        let waiting = Some(InteriorPoint {
            theta: 0.35,
            ds: 0.02,
            clock: PointClock::Time { phi: 0.6 },
        });
        for (motion, interior) in [
            (rotating.clone(), None),
            (rotating.clone(), inside),
            (rotating, waiting),
            (recorded.clone(), None),
            (recorded.clone(), inside),
            (recorded, waiting),
        ] {
            let b = block(motion, interior);
            let n_in = b.num_inputs();
            let mut x: Vec<f64> = (0..n_in)
                .map(|i| 0.2 + 0.1 * (i as f64).sin().abs())
                .collect();
            let time_start = n_in - b.time_inputs();
            let mut scratch = AdScratch::new(n_in, 4);
            // Two points and back: the face terms kept from the last point must not serve the
            // next one.
            for time in [0.31, 0.47, 0.31] {
                x[time_start] = time;
                let (mut by_ad, mut by_hand) = (vec![0.0; 4 * n_in], vec![0.0; 4 * n_in]);
                jacobian(&b, &x, &mut by_ad, &mut scratch);
                assert!(b.jacobian_by_hand(&x, &mut by_hand));
                for (h, a) in by_hand.iter().zip(&by_ad) {
                    assert!((h - a).abs() <= 1e-12 * (1.0 + a.abs()), "{h} against {a}");
                }
                // every pair, so a pair the pattern leaves out is checked to be zero
                let pairs: Vec<(usize, usize)> = (0..n_in)
                    .flat_map(|i| (0..=i).map(move |j| (i, j)))
                    .collect();
                let weights = [0.7, -1.3, 0.4, 2.1];
                let mut by_ad = vec![0.0; pairs.len()];
                let mut by_hand = vec![0.0; pairs.len()];
                weighted_hessian(&b, &x, &weights, &pairs, &mut by_ad, &mut scratch);
                assert!(b.weighted_hessian_by_hand(&x, &weights, &pairs, &mut by_hand));
                for ((h, a), p) in by_hand.iter().zip(&by_ad).zip(&pairs) {
                    assert!(
                        (h - a).abs() <= 1e-12 * (1.0 + a.abs()),
                        "{p:?}: {h} against {a}"
                    );
                }
            }
        }
    }
}
