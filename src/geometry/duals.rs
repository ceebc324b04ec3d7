//! Dual (separating-hyperplane) certificates of the collision constraints of eq. (12).
//!
//! For a robot polyhedron `{x : A_r x ≤ b_r}` and an obstacle polyhedron `{y : A_o y ≤ b_o}`
//! (world H-forms), multipliers `λ ≥ 0`, `μ ≥ 0` with
//!
//! ```text
//! −b_rᵀλ − b_oᵀμ ≥ ε,     A_rᵀλ + A_oᵀμ = 0,     ‖A_rᵀλ‖² ≤ 1
//! ```
//!
//! prove that the distance is at least `ε`: for `x` in the robot body and `y` in the obstacle,
//! `λᵀ(A_r x − b_r) ≤ 0` and `μᵀ(A_o y − b_o) ≤ 0` add up to `n·(y − x) ≥ −b_rᵀλ − b_oᵀμ` with
//! `n = A_rᵀλ`, `‖n‖ ≤ 1`, hence `‖y − x‖ ≥ ε`. Conversely (strong duality) the largest such
//! bound is the distance. [`separating_duals`] builds the certificate from the GJK witnesses;
//! [`dual_residuals`] evaluates the five scalar constraints for any `(λ, μ, ε)`.

use super::distance::{distance, Separation};
use super::error::GeometryError;
use super::polyhedron::{ConvexPolyhedron, HalfSpaces};
use crate::spatial::Pose;
use nalgebra::{DMatrix, DVector, Vector3};

/// Multipliers that certify a separation (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct DualCertificate {
    /// Robot-face multipliers `λ ≥ 0`, one per robot face (zero on faces not active at the
    /// witness point).
    pub lambda: Vec<f64>,
    /// Obstacle-face multipliers `μ ≥ 0`, one per obstacle face.
    pub mu: Vec<f64>,
    /// The certified lower bound on the distance `−b_rᵀλ − b_oᵀμ` (m); equal to the distance up
    /// to round-off when the witnesses are exact.
    pub bound: f64,
    /// `‖A_rᵀλ + A_oᵀμ‖` (unitless; round-off: at most `1e-9` m divided by the largest
    /// `|offset|` of the two H-forms).
    pub equality_residual: f64,
}

/// The five scalar constraints of eq. (12) at given `(λ, μ, ε)`, plus the signs of the
/// multipliers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DualResiduals {
    /// `−b_rᵀλ − b_oᵀμ − ε` (m): feasible when `≥ 0`.
    pub bound_slack: f64,
    /// `A_rᵀλ + A_oᵀμ` (three equality rows): feasible when zero.
    pub equality: Vector3<f64>,
    /// `1 − ‖A_rᵀλ‖²`: feasible when `≥ 0`.
    pub norm_slack: f64,
    /// The smallest entry of `λ` and `μ`: feasible when `≥ 0`.
    pub min_multiplier: f64,
}

impl DualResiduals {
    /// The largest violation of any of the constraints (0 when all hold).
    pub fn max_violation(&self) -> f64 {
        [
            -self.bound_slack,
            self.equality.amax(),
            -self.norm_slack,
            -self.min_multiplier,
            0.0,
        ]
        .into_iter()
        .fold(0.0, f64::max)
    }

    /// `true` when every constraint holds within `tol`.
    pub fn is_feasible(&self, tol: f64) -> bool {
        self.max_violation() <= tol
    }
}

/// Evaluates the constraints of eq. (12) for world H-forms `robot`, `obstacle` and multipliers
/// `lambda` (length `robot.len()`), `mu` (length `obstacle.len()`), clearance `eps` (m).
///
/// # Errors
/// [`GeometryError::LengthMismatch`] if a multiplier vector has the wrong length.
pub fn dual_residuals(
    robot: &HalfSpaces,
    obstacle: &HalfSpaces,
    lambda: &[f64],
    mu: &[f64],
    eps: f64,
) -> Result<DualResiduals, GeometryError> {
    if lambda.len() != robot.len() {
        return Err(GeometryError::LengthMismatch {
            what: "lambda against robot faces".into(),
            left: lambda.len(),
            right: robot.len(),
        });
    }
    if mu.len() != obstacle.len() {
        return Err(GeometryError::LengthMismatch {
            what: "mu against obstacle faces".into(),
            left: mu.len(),
            right: obstacle.len(),
        });
    }
    let nr = combine(&robot.normals, lambda);
    let no = combine(&obstacle.normals, mu);
    let bound = -dot(&robot.offsets, lambda) - dot(&obstacle.offsets, mu);
    let min_multiplier = lambda
        .iter()
        .chain(mu)
        .copied()
        .fold(f64::INFINITY, f64::min);
    Ok(DualResiduals {
        bound_slack: bound - eps,
        equality: nr + no,
        norm_slack: 1.0 - nr.norm_squared(),
        min_multiplier,
    })
}

/// The certificate of eq. (12) built from a GJK separation of the two bodies whose world
/// H-forms are `robot` and `obstacle` (`separation` from [`distance`] with the robot polyhedron
/// as `a` and the obstacle as `b`).
///
/// With the unit witness direction `n` (robot towards obstacle): `λ ≥ 0` on the robot faces
/// active at `point_a` with `A_rᵀλ = n`, and `μ ≥ 0` on the obstacle faces active at
/// `point_b` with `A_oᵀμ = −A_rᵀλ`, each by a small non-negative least-squares fit
/// (Lawson–Hanson). Then `‖A_rᵀλ‖ = 1` and `bound = −b_rᵀλ − b_oᵀμ = n·(point_b − point_a)`,
/// the distance up to round-off.
///
/// Near contact the witness direction is only known to about `ε|x|/distance`, so the two fits
/// are alternated (projections onto the two normal cones) until `A_rᵀλ + A_oᵀμ = 0` holds to
/// round-off: a residual `r` would shift the bound by `r·|s|` for a scene translated by `s`.
///
/// Returns `None` unless the bodies are strictly apart (`separation.distance > 0`), or if the
/// witness direction is not in the normal cones of the witness points within `1e-6` (witnesses
/// that do not belong to these H-forms), or if the equality residual times the largest offset
/// stays above `1e-9` m.
pub fn separating_duals(
    robot: &HalfSpaces,
    obstacle: &HalfSpaces,
    separation: &Separation,
) -> Option<DualCertificate> {
    if separation.distance.is_nan()
        || separation.distance <= 0.0
        || robot.is_empty()
        || obstacle.is_empty()
    {
        return None;
    }
    let (pa, pb) = (&separation.point_a, &separation.point_b);
    let (mut lambda, nr) = unit_cone_fit(robot, pa, &separation.normal)?;
    let mut mu = cone_fit(obstacle, pb, &(-nr))?;
    let mut equality_residual = (nr + combine(&obstacle.normals, &mu)).norm();
    // The witness direction is only known to about ε|x|/distance: near contact it can leave the
    // intersection of the two normal cones by 1e-8 and more. Alternate the two fits (projections
    // onto the cones) until A_rᵀλ + A_oᵀμ = 0 holds to round-off: a residual r would move the
    // bound by r·s when the scene is translated by s.
    for _ in 0..50 {
        if equality_residual <= 1e-14 {
            break;
        }
        let (l, n) = unit_cone_fit(robot, pa, &(-combine(&obstacle.normals, &mu)))?;
        let m = cone_fit(obstacle, pb, &(-n))?;
        let res = (n + combine(&obstacle.normals, &m)).norm();
        if res >= equality_residual {
            break;
        }
        (lambda, mu, equality_residual) = (l, m, res);
    }
    let scale = robot
        .offsets
        .iter()
        .chain(&obstacle.offsets)
        .fold(1.0, |s, b| f64::max(s, b.abs()));
    if equality_residual * scale > 1e-9 {
        return None;
    }
    let bound = -dot(&robot.offsets, &lambda) - dot(&obstacle.offsets, &mu);
    Some(DualCertificate {
        lambda,
        mu,
        bound,
        equality_residual,
    })
}

/// [`separating_duals`] for polyhedra at world poses: computes the separation and the world
/// H-forms first. `None` when the bodies touch or overlap.
pub fn separating_duals_placed(
    robot: &ConvexPolyhedron,
    robot_pose: &Pose<f64>,
    obstacle: &ConvexPolyhedron,
    obstacle_pose: &Pose<f64>,
) -> Option<DualCertificate> {
    let sep = distance(robot, robot_pose, obstacle, obstacle_pose);
    separating_duals(
        &robot.halfspaces_at(robot_pose),
        &obstacle.halfspaces_at(obstacle_pose),
        &sep,
    )
}

/// [`cone_fit`] to the direction of `target`, scaled so that `‖Aᵀw‖ = 1`; with `Aᵀw`.
fn unit_cone_fit(
    h: &HalfSpaces,
    point: &Vector3<f64>,
    target: &Vector3<f64>,
) -> Option<(Vec<f64>, Vector3<f64>)> {
    let t = target.try_normalize(0.0)?;
    let mut w = cone_fit(h, point, &t)?;
    let n = combine(&h.normals, &w);
    let len = n.norm();
    if len.is_nan() || len <= 0.5 {
        return None;
    }
    w.iter_mut().for_each(|x| *x /= len);
    Some((w, n / len))
}

/// Multipliers `w ≥ 0` (one per face, zero off the active set at `point`) with `Aᵀw ≈ target`,
/// trying growing activity tolerances; `None` if no fit is better than 1e-6.
fn cone_fit(h: &HalfSpaces, point: &Vector3<f64>, target: &Vector3<f64>) -> Option<Vec<f64>> {
    let scale = h.offsets.iter().map(|b| b.abs()).fold(1.0, f64::max);
    let slack: Vec<f64> = h
        .normals
        .iter()
        .zip(&h.offsets)
        .map(|(a, b)| b - a.dot(point))
        .collect();
    let mut best: Option<(f64, Vec<f64>)> = None;
    for rel in [1e-10, 1e-8, 1e-6] {
        let active: Vec<usize> = (0..h.len())
            .filter(|&i| slack[i].abs() <= rel * scale)
            .collect();
        if active.is_empty() {
            continue;
        }
        let cols: Vec<Vector3<f64>> = active.iter().map(|&i| h.normals[i]).collect();
        let x = nnls(&cols, target);
        let fit = combine(&cols, &x);
        let res = (fit - target).norm();
        let mut w = vec![0.0; h.len()];
        for (&i, xi) in active.iter().zip(&x) {
            w[i] = *xi;
        }
        if best.as_ref().is_none_or(|(r, _)| res < *r) {
            best = Some((res, w));
        }
        if res < 1e-10 {
            break;
        }
    }
    best.filter(|(r, _)| *r < 1e-6).map(|(_, w)| w)
}

/// Lawson–Hanson non-negative least squares: `min ‖C x − d‖` subject to `x ≥ 0`, for the
/// `3 × k` matrix whose columns are `cols`.
fn nnls(cols: &[Vector3<f64>], d: &Vector3<f64>) -> Vec<f64> {
    let k = cols.len();
    let mut x = vec![0.0; k];
    let mut passive = vec![false; k];
    let tol = 1e-14;
    for _ in 0..3 * k + 3 {
        let r = d - combine(cols, &x);
        // The most promising index outside the passive set.
        let candidate = (0..k)
            .filter(|&j| !passive[j])
            .map(|j| (j, cols[j].dot(&r)))
            .filter(|&(_, w)| w > tol)
            .max_by(|a, b| a.1.total_cmp(&b.1));
        let Some((j, _)) = candidate else { break };
        passive[j] = true;
        for _ in 0..3 * k + 3 {
            let z = passive_least_squares(cols, &passive, d);
            let bad: Vec<usize> = (0..k).filter(|&i| passive[i] && z[i] <= 0.0).collect();
            if bad.is_empty() {
                x = z;
                break;
            }
            let alpha = bad
                .iter()
                .map(|&i| x[i] / (x[i] - z[i]))
                .fold(f64::INFINITY, f64::min);
            for i in 0..k {
                if passive[i] {
                    x[i] += alpha * (z[i] - x[i]);
                    if x[i] <= tol {
                        x[i] = 0.0;
                        passive[i] = false;
                    }
                }
            }
        }
    }
    x
}

/// Unconstrained least squares on the passive columns (minimum norm, by SVD); zero elsewhere.
fn passive_least_squares(cols: &[Vector3<f64>], passive: &[bool], d: &Vector3<f64>) -> Vec<f64> {
    let idx: Vec<usize> = (0..cols.len()).filter(|&i| passive[i]).collect();
    let mut z = vec![0.0; cols.len()];
    if idx.is_empty() {
        return z;
    }
    let m = DMatrix::from_fn(3, idx.len(), |r, c| cols[idx[c]][r]);
    let rhs = DVector::from_column_slice(d.as_slice());
    if let Ok(sol) = m.svd(true, true).solve(&rhs, 1e-13) {
        for (c, &i) in idx.iter().enumerate() {
            z[i] = sol[c];
        }
    }
    z
}

fn combine(cols: &[Vector3<f64>], w: &[f64]) -> Vector3<f64> {
    cols.iter()
        .zip(w)
        .fold(Vector3::zeros(), |acc, (c, wi)| acc + c * *wi)
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nnls_recovers_a_cone_combination() {
        let cols = [
            Vector3::x(),
            Vector3::y(),
            Vector3::new(1.0, 1.0, 0.0).normalize(),
        ];
        let x = nnls(&cols, &Vector3::new(2.0, 3.0, 0.0));
        let fit = combine(&cols, &x);
        assert!((fit - Vector3::new(2.0, 3.0, 0.0)).norm() < 1e-12);
        assert!(x.iter().all(|v| *v >= 0.0));
        // Outside the cone: the projection onto it.
        let x = nnls(&cols, &Vector3::new(-1.0, 1.0, 0.0));
        assert!((combine(&cols, &x) - Vector3::new(0.0, 1.0, 0.0)).norm() < 1e-12);
    }
}
