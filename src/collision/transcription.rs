//! Transcription of the collision-avoidance problem (13) into an NLP.
//!
//! Variables: `b_k = ṡ²`, `e_k = ṡ` and the node times `t_k` (`k = 0 … N`), and for every
//! constrained (pair, node) the dual variables `λ ≥ 0` (one per face of the robot part) and
//! `μ ≥ 0` (one per face of the obstacle part).
//!
//! - Time: `(t_{k+1} − t_k)(e_k + e_{k+1}) = 2Δs_k` and `e_k² = b_k`, the lifted form of the
//!   exact interval time (banded, and not singular where the robot nearly stops; DESIGN.md §4),
//!   `t_0 = 0`, or `t_0 ≥ 0` when the robot may wait at rest at the start (a start delay).
//! - Limits: the canonical rows of the free-space problem, linear in `b`
//!   ([`crate::topp::add_limit_rows`]), and the velocity bounds on `b`.
//! - Collision (eq. 12) at node `k`, with the robot part's world H-form `(A_r, b_r)` at `q(s_k)`
//!   (constants: the path is known) and the obstacle part's `(A_o(t_k), b_o(t_k))` at the time
//!   variable `t_k` (through the obstacle's motion, differentiated by AD):
//!   `−b_rᵀλ − b_oᵀμ ≥ ε`, `A_rᵀλ + A_oᵀμ = 0`, `‖A_rᵀλ‖² ≤ 1`; the same at points inside
//!   an interval that certification added, the obstacle at the time the robot reaches the
//!   point or, where the robot waits in the interval, at a fraction of its duration
//!   ([`InteriorPoint`], [`PointClock`]).
//! - Objective: `t_N + γ_t Δs Σ_k t_k + γ_E Σ_k Σ_i (τ_ik / τ_max,i)² (t_{k+1} − t_k)` with the
//!   torques at interval midpoints.

use std::sync::Arc;

use nalgebra::Vector3;

use crate::geometry::{ConvexPolyhedron, Motion};
use crate::nlp::{Block, Group, Nlp, NlpBuildError, NlpBuilder};
use crate::scalar::Scalar;
use crate::topp::{add_limit_rows, Grid, LoweredLimits, PathSamples};

use super::error::CollisionError;
use super::separation::{DualSeparation, FaceCache};
pub use super::separation::{InteriorPoint, PointClock};

/// `(t_{k+1} − t_k)(e_k + e_{k+1}) − 2Δs` on inputs `(t_k, t_{k+1}, e_k, e_{k+1})`.
struct IntervalTime {
    ds: f64,
}

impl Block for IntervalTime {
    fn num_inputs(&self) -> usize {
        4
    }
    fn num_outputs(&self) -> usize {
        1
    }
    fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
        out[0] = (x[1] - x[0]) * (x[2] + x[3]) - 2.0 * self.ds;
    }
    fn hessian_pairs(&self) -> Option<Vec<(usize, usize)>> {
        Some(vec![(2, 0), (3, 0), (2, 1), (3, 1)])
    }
}

/// `e² − b` on inputs `(e, b)`.
struct SpeedRoot;

impl Block for SpeedRoot {
    fn num_inputs(&self) -> usize {
        2
    }
    fn num_outputs(&self) -> usize {
        1
    }
    fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
        out[0] = x[0] * x[0] - x[1];
    }
    fn hessian_pairs(&self) -> Option<Vec<(usize, usize)>> {
        Some(vec![(0, 0)])
    }
}

/// Energy of interval `k`: `γ_E Σ_i ((m_i a + c_i b_mid + g_i) / τ_max,i)² (t_{k+1} − t_k)` on
/// inputs `(b_k, b_{k+1}, t_k, t_{k+1})`, `a = (b_{k+1} − b_k)/(2Δs)`.
struct IntervalEnergy {
    weight: f64,
    ds: f64,
    /// Per joint: (m, c, g) at the midpoint, divided by τ_max.
    coefficients: Vec<(f64, f64, f64)>,
}

impl Block for IntervalEnergy {
    fn num_inputs(&self) -> usize {
        4
    }
    fn num_outputs(&self) -> usize {
        1
    }
    fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
        let a = (x[1] - x[0]) * (0.5 / self.ds);
        let b_mid = (x[0] + x[1]) * 0.5;
        let mut sum = S::zero();
        for &(m, c, g) in &self.coefficients {
            let tau = a * m + b_mid * c + g;
            sum += tau * tau;
        }
        out[0] = sum * (x[3] - x[2]) * self.weight;
    }
    // Linear in t_k, t_{k+1}: no second derivative among them.
    fn hessian_pairs(&self) -> Option<Vec<(usize, usize)>> {
        Some(vec![(0, 0), (1, 0), (1, 1), (2, 0), (2, 1), (3, 0), (3, 1)])
    }
    // E = w D S with D = t_{k+1} − t_k, S = Σ τ_i², τ_i linear in (b_k, b_{k+1}): its
    // derivatives are a few sums over the joints, where AD carries a hyper-dual number through
    // every joint for every input pair (the energy's Hessian was two thirds of box_conveyor row
    // 5's Hessian callbacks; BENCHMARKS.md §22).
    fn jacobian_by_hand(&self, x: &[f64], jac: &mut [f64]) -> bool {
        let sums = self.sums(x);
        let (w, d) = (self.weight, x[3] - x[2]);
        jac[0] = 2.0 * w * d * sums.tau_alpha;
        jac[1] = 2.0 * w * d * sums.tau_beta;
        jac[2] = -w * sums.tau_tau;
        jac[3] = w * sums.tau_tau;
        true
    }
    fn weighted_hessian_by_hand(
        &self,
        x: &[f64],
        weights: &[f64],
        pairs: &[(usize, usize)],
        hess: &mut [f64],
    ) -> bool {
        let sums = self.sums(x);
        let (w, d) = (weights[0] * self.weight, x[3] - x[2]);
        for (h, &pair) in hess.iter_mut().zip(pairs) {
            *h = match pair {
                (0, 0) => 2.0 * w * d * sums.alpha_alpha,
                (1, 0) => 2.0 * w * d * sums.alpha_beta,
                (1, 1) => 2.0 * w * d * sums.beta_beta,
                (2, 0) => -2.0 * w * sums.tau_alpha,
                (2, 1) => -2.0 * w * sums.tau_beta,
                (3, 0) => 2.0 * w * sums.tau_alpha,
                (3, 1) => 2.0 * w * sums.tau_beta,
                _ => 0.0,
            };
        }
        true
    }
}

/// The sums over the joints that [`IntervalEnergy`]'s derivatives are made of, with
/// `τ_i = α_i b_k + β_i b_{k+1} + g_i` (`α_i = c_i/2 − m_i/(2Δs)`, `β_i = c_i/2 + m_i/(2Δs)`).
struct EnergySums {
    tau_tau: f64,
    tau_alpha: f64,
    tau_beta: f64,
    alpha_alpha: f64,
    alpha_beta: f64,
    beta_beta: f64,
}

impl IntervalEnergy {
    fn sums(&self, x: &[f64]) -> EnergySums {
        let half_over_ds = 0.5 / self.ds;
        let a = (x[1] - x[0]) * half_over_ds;
        let b_mid = (x[0] + x[1]) * 0.5;
        let mut sums = EnergySums {
            tau_tau: 0.0,
            tau_alpha: 0.0,
            tau_beta: 0.0,
            alpha_alpha: 0.0,
            alpha_beta: 0.0,
            beta_beta: 0.0,
        };
        for &(m, c, g) in &self.coefficients {
            // τ as `eval` computes it.
            let tau = a * m + b_mid * c + g;
            let (alpha, beta) = (0.5 * c - m * half_over_ds, 0.5 * c + m * half_over_ds);
            sums.tau_tau += tau * tau;
            sums.tau_alpha += tau * alpha;
            sums.tau_beta += tau * beta;
            sums.alpha_alpha += alpha * alpha;
            sums.alpha_beta += alpha * beta;
            sums.beta_beta += beta * beta;
        }
        sums
    }
}

/// `‖w‖²` on inputs `w` (3), `w = A_rᵀλ`.
struct DualNorm;

impl Block for DualNorm {
    fn num_inputs(&self) -> usize {
        3
    }
    fn num_outputs(&self) -> usize {
        1
    }
    fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
        out[0] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
    }
    fn hessian_pairs(&self) -> Option<Vec<(usize, usize)>> {
        Some(vec![(0, 0), (1, 1), (2, 2)])
    }
}

/// One constrained (pair, node) of the NLP.
#[derive(Debug, Clone, PartialEq)]
pub struct ActiveConstraint {
    /// Pair index.
    pub pair: usize,
    /// Node index (the interval's first node for an interior point).
    pub node: usize,
    /// `None` at the node; a point inside interval `node` otherwise.
    pub interior: Option<InteriorPoint>,
    /// Required distance at this node (m): the pair's `ε` plus any tightening.
    pub eps: f64,
    /// World H-form of the robot part at the node.
    pub robot_normals: Vec<Vector3<f64>>,
    /// World offsets of the robot part at the node.
    pub robot_offsets: Vec<f64>,
    /// Initial `λ`.
    pub lambda0: Vec<f64>,
    /// Initial `μ`.
    pub mu0: Vec<f64>,
}

/// Everything the transcription needs beyond the free-space data.
pub struct CollisionProblemData<'a> {
    /// The grid.
    pub grid: &'a Grid,
    /// Path samples (for the energy term).
    pub samples: &'a PathSamples,
    /// Lowered limits (torques, accelerations, speed bounds).
    pub lowered: &'a LoweredLimits,
    /// Torque normalisation `τ_max,i` of the energy term (N m).
    pub torque_scale: &'a [f64],
    /// Boundary speeds (1/s).
    pub sdot_start: f64,
    /// Boundary speeds (1/s).
    pub sdot_end: f64,
    /// `γ_t`.
    pub gamma_t: f64,
    /// `γ_E`.
    pub gamma_e: f64,
    /// The robot may wait at rest at `s_0` before it moves: `t_0 ≥ 0` is a variable (the start
    /// delay) instead of `t_0 = 0`. Only for a start from rest (`sdot_start = 0`).
    pub start_delay: bool,
    /// `b ≥ 0` stated as a bound too, not only implied by `e ≥ 0` and `e² = b`: the formulation
    /// a round falls back to when its solve fails. Without it `b` has its upper bound (the
    /// speed cap) only. As a bound, `b ≥ 0` makes each node where the robot stops (`b = e = 0`)
    /// degenerate: there the bound's gradient and the row `e² − b`'s are parallel, the
    /// multipliers are not unique, and the bound's and the row's grew without bound while Ipopt
    /// and the native method crawled through a dozen iterations of linear convergence, the dual
    /// infeasibility stuck near 1e-3. Without the bound: Table I row 1 66 → 44 iterations
    /// natively (Ipopt 66 → 29), the same `T`; two_robots B 74 → 59; the seeded suite 19 820 →
    /// 14 607 (BENCHMARKS.md §23). Iterates may have `b < 0` where `e² = b` is not yet met; the
    /// motion is read from `e`. From one cold re-plan start of box_conveyor (at half of `T`)
    /// the iterates without the bound reached a locally infeasible point (`b < 0`, `e = 0` over
    /// an interval) where with it they certify: a round whose solve fails is solved again with
    /// the bound (`src/collision/rounds.rs`).
    pub b_bounded_below: bool,
}

/// The NLP of problem (13) and where its variables are.
pub struct CollisionNlp {
    /// The problem.
    pub nlp: Nlp,
    /// `b_0 … b_N`.
    pub b: Group,
    /// `e_0 … e_N`.
    pub e: Group,
    /// `t_0 … t_N`.
    pub t: Group,
    /// `(λ, μ)` variable groups per active constraint, in the order given.
    pub duals: Vec<(Group, Group)>,
}

/// The timing variables of problem (13): `b`, `e = √b` and `t` at the `N + 1` nodes.
struct TimingVariables {
    b: Group,
    e: Group,
    t: Group,
}

/// Builds problem (13) from a start `(b, t)` (length `N + 1` each) and the active collision
/// constraints with their obstacle parts and motions.
pub fn build_collision_nlp(
    data: &CollisionProblemData<'_>,
    b_start: &[f64],
    t_start: &[f64],
    active: &[ActiveConstraint],
    obstacle_of: &dyn Fn(usize) -> (Arc<ConvexPolyhedron>, Arc<Motion>),
) -> Result<CollisionNlp, CollisionError> {
    let mut builder = NlpBuilder::new();
    let timing = add_timing(&mut builder, data, b_start, t_start)?;
    add_limit_rows(&mut builder, data.grid, data.lowered, &timing.b)?;
    add_objective(&mut builder, data, &timing)?;
    let duals = active
        .iter()
        .map(|c| {
            let (part, motion) = obstacle_of(c.pair);
            add_separation(&mut builder, c, part, motion, &timing)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let TimingVariables { b, e, t } = timing;
    Ok(CollisionNlp {
        nlp: builder.build()?,
        b,
        e,
        t,
        duals,
    })
}

/// The timing variables with their bounds and start (`b ≥ 0` a bound only with
/// [`CollisionProblemData::b_bounded_below`]), the interval-time rows and `e² = b`.
fn add_timing(
    builder: &mut NlpBuilder,
    data: &CollisionProblemData<'_>,
    b_start: &[f64],
    t_start: &[f64],
) -> Result<TimingVariables, NlpBuildError> {
    let grid = data.grid;
    let n = grid.intervals();
    let inf = f64::INFINITY;
    let b = builder.add_variables("b", n + 1, -inf, inf, 0.0)?;
    let e = builder.add_variables("e", n + 1, 0.0, inf, 0.0)?;
    let t = builder.add_variables("t", n + 1, 0.0, inf, 0.0)?;
    let b_lower = if data.b_bounded_below { 0.0 } else { -inf };
    for k in 0..=n {
        let cap = data.lowered.b_max[k];
        builder.set_variable_bounds(b.at(k), b_lower, cap)?;
        builder.set_variable_bounds(e.at(k), 0.0, cap.sqrt())?;
        let b0 = b_start[k].clamp(0.0, cap);
        builder.set_initial_value(b.at(k), b0)?;
        builder.set_initial_value(e.at(k), b0.sqrt())?;
        builder.set_initial_value(t.at(k), t_start[k])?;
    }
    for (k, v) in [(0, data.sdot_start), (n, data.sdot_end)] {
        builder.set_variable_bounds(b.at(k), v * v, v * v)?;
        builder.set_variable_bounds(e.at(k), v, v)?;
        builder.set_initial_value(b.at(k), v * v)?;
        builder.set_initial_value(e.at(k), v)?;
    }
    let delay_cap = if data.start_delay && data.sdot_start == 0.0 {
        inf
    } else {
        0.0
    };
    builder.set_variable_bounds(t.at(0), 0.0, delay_cap)?;
    builder.set_initial_value(t.at(0), t_start[0].clamp(0.0, delay_cap))?;
    for k in 0..n {
        let vars = [t.at(k), t.at(k + 1), e.at(k), e.at(k + 1)];
        let block = IntervalTime { ds: grid.step(k) };
        builder.add_constraint_block("interval_time", block, &vars, &[0.0], &[0.0])?;
    }
    for k in 1..n {
        let vars = [e.at(k), b.at(k)];
        builder.add_constraint_block("speed_root", SpeedRoot, &vars, &[0.0], &[0.0])?;
    }
    Ok(TimingVariables { b, e, t })
}

/// The weight of node `k`'s time in `T_cum = Σ_k Δs t_k` (the scenario's definition): `Δs` of
/// the node's interval (the last node's, of the last interval).
pub(crate) fn cumulative_time_weight(grid: &Grid, k: usize) -> f64 {
    grid.step(k.min(grid.intervals() - 1))
}

/// `T + γ_t T_cum + γ_E E`.
fn add_objective(
    builder: &mut NlpBuilder,
    data: &CollisionProblemData<'_>,
    timing: &TimingVariables,
) -> Result<(), NlpBuildError> {
    let (grid, b, t) = (data.grid, &timing.b, &timing.t);
    let n = grid.intervals();
    let mut linear = vec![(t.at(n), 1.0)];
    if data.gamma_t != 0.0 {
        for k in 0..=n {
            let ds = cumulative_time_weight(grid, k);
            if k == n {
                linear[0].1 += data.gamma_t * ds;
            } else {
                linear.push((t.at(k), data.gamma_t * ds));
            }
        }
    }
    builder.add_linear_objective("time", &linear)?;
    if data.gamma_e != 0.0 {
        for k in 0..n {
            let p = &data.samples.midpoints[k];
            let coefficients = (0..p.m.len())
                .map(|i| {
                    let s = data.torque_scale[i];
                    (p.m[i] / s, p.c[i] / s, p.g[i] / s)
                })
                .collect();
            let block = IntervalEnergy {
                weight: data.gamma_e,
                ds: grid.step(k),
                coefficients,
            };
            let vars = [b.at(k), b.at(k + 1), t.at(k), t.at(k + 1)];
            builder.add_objective_block("energy", block, &vars)?;
        }
    }
    Ok(())
}

/// The dual separation constraint `c` (eq. 12) against obstacle `part` moving by `motion`:
/// its `λ`, `μ` with their start, the separation rows and `‖A_rᵀλ‖² ≤ 1`. Returns `(λ, μ)`.
fn add_separation(
    builder: &mut NlpBuilder,
    c: &ActiveConstraint,
    part: Arc<ConvexPolyhedron>,
    motion: Arc<Motion>,
    timing: &TimingVariables,
) -> Result<(Group, Group), NlpBuildError> {
    let (e, t) = (&timing.e, &timing.t);
    let inf = f64::INFINITY;
    let label = match c.interior {
        None => format!("pair{}_node{}", c.pair, c.node),
        Some(p) => {
            let phi = match p.clock {
                PointClock::Path => String::new(),
                PointClock::Time { phi } => format!("_phi{phi:.3}"),
            };
            format!("pair{}_interval{}_theta{:.3}{phi}", c.pair, c.node, p.theta)
        }
    };
    let faces = c.robot_normals.len();
    let lambda = builder.add_variables(&format!("lambda[{label}]"), faces, 0.0, inf, 0.0)?;
    let mu = builder.add_variables(&format!("mu[{label}]"), part.num_faces(), 0.0, inf, 0.0)?;
    for (i, &v) in c.lambda0.iter().enumerate() {
        builder.set_initial_value(lambda.at(i), v.max(0.0))?;
    }
    for (j, &v) in c.mu0.iter().enumerate() {
        builder.set_initial_value(mu.at(j), v.max(0.0))?;
    }
    let mut vars: Vec<usize> = lambda.indices().chain(mu.indices()).collect();
    match c.interior {
        None => vars.push(t.at(c.node)),
        Some(p) => vars.extend(p.time_inputs_of(c.node, |k| t.at(k), |k| e.at(k))),
    }
    let block = DualSeparation {
        robot_normals: c.robot_normals.clone(),
        robot_offsets: c.robot_offsets.clone(),
        obstacle: part,
        motion,
        interior: c.interior,
        face_cache: FaceCache::default(),
    };
    builder.add_constraint_block(
        &format!("separation[{label}]"),
        block,
        &vars,
        &[c.eps, 0.0, 0.0, 0.0],
        &[inf, 0.0, 0.0, 0.0],
    )?;
    // ‖A_rᵀλ‖² ≤ 1 through w = A_rᵀλ (3 linear rows) and ‖w‖² ≤ 1: a diagonal 3×3
    // Hessian instead of a dense one over every robot face.
    let w = builder.add_variables(&format!("w[{label}]"), 3, -1.0, 1.0, 0.0)?;
    for axis in 0..3 {
        let mut terms = vec![(w.at(axis), 1.0)];
        let mut w0 = 0.0;
        for (i, n) in c.robot_normals.iter().enumerate() {
            if n[axis] != 0.0 {
                terms.push((lambda.at(i), -n[axis]));
            }
            w0 += n[axis] * c.lambda0.get(i).copied().unwrap_or(0.0).max(0.0);
        }
        builder.set_initial_value(w.at(axis), w0.clamp(-1.0, 1.0))?;
        let name = format!("dual_normal[{label}][{axis}]");
        builder.add_linear_constraint(&name, &terms, 0.0, 0.0)?;
    }
    let norm_vars: Vec<usize> = w.indices().collect();
    let name = format!("dual_norm[{label}]");
    builder.add_constraint_block(&name, DualNorm, &norm_vars, &[f64::NEG_INFINITY], &[1.0])?;
    Ok((lambda, mu))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algorithm::RobotData;
    use crate::experiments::box_conveyor;
    use crate::nlp::ad::{jacobian, weighted_hessian, AdScratch};
    use crate::nlp::check_derivatives;
    use crate::path::{GeometricPath, PathPoint};
    use crate::topp::{lower_limits, sample_path};

    /// AD gradient, Jacobian and Hessian of the whole problem (13) (time, speed-root, limit,
    /// energy, separation and norm blocks) agree with central finite differences at a point
    /// away from every kink, with the box moving (so `t` enters the separation rows).
    #[test]
    fn collision_nlp_derivatives_match_finite_differences() {
        let model = box_conveyor::robot().unwrap();
        let path = box_conveyor::path();
        let limits = box_conveyor::limits(&model);
        let scene = box_conveyor::scene(&model).unwrap();
        let grid = Grid::uniform(8).unwrap();
        let samples = sample_path(&model, &path, &grid, &limits).unwrap();
        let lowered = lower_limits(&grid, &samples, &limits);
        let torque_scale: Vec<f64> = limits.torque_upper.iter().map(|t| t.abs()).collect();
        let data = CollisionProblemData {
            grid: &grid,
            samples: &samples,
            lowered: &lowered,
            torque_scale: &torque_scale,
            sdot_start: 0.0,
            sdot_end: 0.0,
            gamma_t: 0.7,
            start_delay: false,
            gamma_e: 0.3,
            b_bounded_below: false,
        };
        let pair = &scene.pairs()[0];
        let mut robot_data = RobotData::new(&model);
        let mut point = PathPoint::zeros(model.dof());
        let active: Vec<ActiveConstraint> = [3, 4, 6]
            .iter()
            .map(|&k| {
                path.evaluate_into(grid.nodes()[k], &mut point).unwrap();
                let poses = scene
                    .body_poses(&model, &mut robot_data, point.q.as_slice())
                    .unwrap();
                let robot = scene.robot_part(pair).transformed(&poses[0]);
                ActiveConstraint {
                    pair: 0,
                    node: k,
                    interior: match k {
                        6 => Some(InteriorPoint {
                            theta: 0.3,
                            ds: grid.step(k),
                            clock: PointClock::Path,
                        }),
                        4 => Some(InteriorPoint {
                            theta: 0.6,
                            ds: grid.step(k),
                            clock: PointClock::Time { phi: 0.4 },
                        }),
                        _ => None,
                    },
                    eps: pair.eps,
                    robot_normals: robot.normals().to_vec(),
                    robot_offsets: robot.offsets().to_vec(),
                    lambda0: vec![0.1; robot.num_faces()],
                    mu0: vec![0.2; 6],
                }
            })
            .collect();
        let obstacle_of = |_: usize| {
            (
                Arc::new(scene.obstacle_part(pair).clone()),
                Arc::new(scene.obstacles()[0].motion().clone()),
            )
        };
        let b: Vec<f64> = (0..=8).map(|k| 0.5 + 0.1 * k as f64).collect();
        let t: Vec<f64> = (0..=8).map(|k| 0.12 * k as f64).collect();
        let problem = build_collision_nlp(&data, &b, &t, &active, &obstacle_of).unwrap();
        let n = problem.nlp.num_variables();
        let m = problem.nlp.num_constraints();
        // A deterministic interior point with distinct values everywhere.
        let x: Vec<f64> = (0..n)
            .map(|i| 0.3 + 0.5 * ((i as f64 * 0.7314).sin().abs()))
            .collect();
        let lambda: Vec<f64> = (0..m).map(|j| (j as f64 * 1.37).cos()).collect();
        let report = check_derivatives(&problem.nlp, &x, 1.3, &lambda, 1e-6).unwrap();
        assert!(
            report.max_error() < 1e-5,
            "AD and finite differences disagree: {report:?}"
        );
        assert!(report.hessian.is_some() && report.jacobian.is_some());
    }

    /// The energy block's derivatives by hand are AD's (every input pair, so the pairs its
    /// pattern leaves out are checked to be zero), at rest (b_k = 0) and moving.
    #[test]
    fn the_energy_derivatives_by_hand_are_those_of_ad() {
        let block = IntervalEnergy {
            weight: 1e-4,
            ds: 0.02,
            coefficients: vec![(0.8, -0.3, 0.4), (-1.2, 0.05, -0.7), (0.1, 0.9, 0.0)],
        };
        let pairs: Vec<(usize, usize)> =
            (0..4).flat_map(|i| (0..=i).map(move |j| (i, j))).collect();
        let mut scratch = AdScratch::new(4, 1);
        for x in [[0.0, 0.31, 0.2, 0.45], [0.27, 0.12, 1.1, 1.16]] {
            let (mut by_ad, mut by_hand) = ([0.0; 4], [0.0; 4]);
            jacobian(&block, &x, &mut by_ad, &mut scratch);
            assert!(block.jacobian_by_hand(&x, &mut by_hand));
            for (h, a) in by_hand.iter().zip(&by_ad) {
                assert!((h - a).abs() <= 1e-12 * (1.0 + a.abs()), "{h} against {a}");
            }
            let (mut by_ad, mut by_hand) = (vec![0.0; pairs.len()], vec![0.0; pairs.len()]);
            weighted_hessian(&block, &x, &[1.7], &pairs, &mut by_ad, &mut scratch);
            assert!(block.weighted_hessian_by_hand(&x, &[1.7], &pairs, &mut by_hand));
            for ((h, a), p) in by_hand.iter().zip(&by_ad).zip(&pairs) {
                assert!(
                    (h - a).abs() <= 1e-12 * (1.0 + a.abs()),
                    "{p:?}: {h} against {a}"
                );
            }
        }
    }
}
