//! Derivative checker: AD derivatives against central finite differences.
//!
//! With `h_j = step · max(1, |x_j|)`:
//! - gradient entry `j`: `(f(x + h_j e_j) − f(x − h_j e_j)) / 2h_j`;
//! - Jacobian column `j`: the same difference of `g`;
//! - Hessian column `j`: the same difference of the AD gradient of the Lagrangian
//!   `σ∇f + Jᵀλ` (so the Hessian is checked against the first derivatives, which are
//!   themselves checked against values).
//!
//! Every entry of every column is compared, so an entry missing from the sparsity pattern shows
//! up as a large error. The error of an entry is `|ad − fd| / (1 + |fd|)`.

use super::error::EvalError;
use super::problem::Nlp;

/// Why the derivative check could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CheckError {
    /// `x` or `lambda` has the wrong length.
    #[error("check_derivatives: x has length {x} (need n = {n}), lambda has length {lambda} (need m = {m})")]
    SizeMismatch {
        /// Length of `x` given.
        x: usize,
        /// Length of `lambda` given.
        lambda: usize,
        /// Number of variables.
        n: usize,
        /// Number of constraints.
        m: usize,
    },
    /// An evaluation produced a non-finite value.
    #[error(transparent)]
    Eval(#[from] EvalError),
}

/// The entry with the largest error of one derivative.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct WorstEntry {
    /// Row (0 for the gradient).
    pub row: usize,
    /// Column (variable index).
    pub col: usize,
    /// Value from automatic differentiation.
    pub ad: f64,
    /// Value from central finite differences.
    pub fd: f64,
    /// `|ad − fd| / (1 + |fd|)`.
    pub error: f64,
}

/// Worst entries of gradient, Jacobian and Hessian (`None` when the derivative is empty).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct DerivativeReport {
    /// Worst objective-gradient entry.
    pub gradient: Option<WorstEntry>,
    /// Worst constraint-Jacobian entry.
    pub jacobian: Option<WorstEntry>,
    /// Worst entry of the Hessian of the Lagrangian (full symmetric matrix).
    pub hessian: Option<WorstEntry>,
}

impl DerivativeReport {
    /// The largest error over the three derivatives (0 when all are empty).
    pub fn max_error(&self) -> f64 {
        [self.gradient, self.jacobian, self.hessian]
            .iter()
            .flatten()
            .map(|e| e.error)
            .fold(0.0, f64::max)
    }
}

/// Compares the AD derivatives of `nlp` at `x` (length `n`) with central finite differences of
/// relative step `step` (1e-6 is a good choice); the Hessian is that of `σ f + λᵀ g` (`lambda`
/// of length `m`).
pub fn check_derivatives(
    nlp: &Nlp,
    x: &[f64],
    sigma: f64,
    lambda: &[f64],
    step: f64,
) -> Result<DerivativeReport, CheckError> {
    let (n, m) = (nlp.num_variables(), nlp.num_constraints());
    if x.len() != n || lambda.len() != m {
        return Err(CheckError::SizeMismatch {
            x: x.len(),
            lambda: lambda.len(),
            n,
            m,
        });
    }
    let mut ws = nlp.workspace();

    // AD values.
    let mut grad = vec![0.0; n];
    nlp.gradient(x, &mut grad, &mut ws)?;
    let mut jac = vec![0.0; nlp.jacobian_nnz()];
    nlp.jacobian_values(x, &mut jac, &mut ws)?;
    let mut hess = vec![0.0; nlp.hessian_nnz()];
    nlp.hessian_values(x, sigma, lambda, &mut hess, &mut ws)?;

    // Column lists of the sparse AD matrices.
    let mut jac_cols: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n];
    for ((&r, &c), &v) in nlp
        .jacobian_rows()
        .iter()
        .zip(nlp.jacobian_cols())
        .zip(&jac)
    {
        jac_cols[c].push((r, v));
    }
    let mut hess_cols: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n];
    for ((&r, &c), &v) in nlp.hessian_rows().iter().zip(nlp.hessian_cols()).zip(&hess) {
        hess_cols[c].push((r, v));
        if r != c {
            hess_cols[r].push((c, v));
        }
    }

    let mut report = DerivativeReport::default();
    let mut xp = x.to_vec();
    let (mut gp, mut gm) = (vec![0.0; m], vec![0.0; m]);
    let (mut lp, mut lm) = (vec![0.0; n], vec![0.0; n]);
    let mut dense = vec![0.0; m.max(n)];
    for j in 0..n {
        let h = step * x[j].abs().max(1.0);
        xp[j] = x[j] + h;
        let fp = nlp.objective(&xp, &mut ws)?;
        nlp.constraints(&xp, &mut gp, &mut ws)?;
        lagrangian_gradient(nlp, &xp, sigma, lambda, &mut lp, &mut jac, &mut ws)?;
        xp[j] = x[j] - h;
        let fm = nlp.objective(&xp, &mut ws)?;
        nlp.constraints(&xp, &mut gm, &mut ws)?;
        lagrangian_gradient(nlp, &xp, sigma, lambda, &mut lm, &mut jac, &mut ws)?;
        xp[j] = x[j];

        keep_worst(&mut report.gradient, 0, j, grad[j], (fp - fm) / (2.0 * h));

        dense[..m].fill(0.0);
        for &(r, v) in &jac_cols[j] {
            dense[r] += v;
        }
        for r in 0..m {
            keep_worst(
                &mut report.jacobian,
                r,
                j,
                dense[r],
                (gp[r] - gm[r]) / (2.0 * h),
            );
        }

        dense[..n].fill(0.0);
        for &(r, v) in &hess_cols[j] {
            dense[r] += v;
        }
        for r in 0..n {
            keep_worst(
                &mut report.hessian,
                r,
                j,
                dense[r],
                (lp[r] - lm[r]) / (2.0 * h),
            );
        }
    }
    Ok(report)
}

/// `σ∇f + Jᵀλ` at `x` into `out`; `jac` is scratch of length nnz(J).
fn lagrangian_gradient(
    nlp: &Nlp,
    x: &[f64],
    sigma: f64,
    lambda: &[f64],
    out: &mut [f64],
    jac: &mut [f64],
    ws: &mut super::Workspace,
) -> Result<(), EvalError> {
    nlp.gradient(x, out, ws)?;
    out.iter_mut().for_each(|v| *v *= sigma);
    nlp.jacobian_values(x, jac, ws)?;
    for ((&r, &c), &v) in nlp
        .jacobian_rows()
        .iter()
        .zip(nlp.jacobian_cols())
        .zip(jac.iter())
    {
        out[c] += lambda[r] * v;
    }
    Ok(())
}

fn keep_worst(worst: &mut Option<WorstEntry>, row: usize, col: usize, ad: f64, fd: f64) {
    let error = (ad - fd).abs() / (1.0 + fd.abs());
    let error = if error.is_nan() { f64::INFINITY } else { error };
    if worst.is_none_or(|w| error > w.error) {
        *worst = Some(WorstEntry {
            row,
            col,
            ad,
            fd,
            error,
        });
    }
}
