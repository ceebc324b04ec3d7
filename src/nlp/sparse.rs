//! The constraint Jacobian and the Hessian of the Lagrangian as [`sprs`] matrices (compressed
//! sparse columns), from the NLP's triplet structure and a vector of values in that structure's
//! order. Every structural entry is stored, also when its value is 0, so that matrices of one
//! NLP at different points share one pattern (what a KKT factorisation reuses).

use sprs::{CsMat, TriMat};

use super::error::EvalError;
use super::evaluate::Workspace;
use super::problem::Nlp;

impl Nlp {
    /// The constraint Jacobian `∇g` (`m × n`, CSC) with `values` in the order of
    /// [`Nlp::jacobian_rows`] / [`Nlp::jacobian_cols`], e.g. from [`Nlp::jacobian_values`].
    ///
    /// # Panics
    /// If `values.len()` is not [`Nlp::jacobian_nnz`] (a programming error, like
    /// `copy_from_slice`).
    pub fn jacobian_matrix(&self, values: &[f64]) -> CsMat<f64> {
        let shape = (self.num_constraints(), self.num_variables());
        csc_of(shape, self.jacobian_rows(), self.jacobian_cols(), values)
    }

    /// The lower triangle (row ≥ column) of the Hessian of the Lagrangian (`n × n`, CSC) with
    /// `values` in the order of [`Nlp::hessian_rows`] / [`Nlp::hessian_cols`], e.g. from
    /// [`Nlp::hessian_values`]. The upper triangle is not stored: the full matrix is this plus
    /// its transpose minus its diagonal.
    ///
    /// # Panics
    /// If `values.len()` is not [`Nlp::hessian_nnz`].
    pub fn hessian_matrix(&self, values: &[f64]) -> CsMat<f64> {
        let shape = (self.num_variables(), self.num_variables());
        csc_of(shape, self.hessian_rows(), self.hessian_cols(), values)
    }

    /// [`Nlp::jacobian_matrix`] evaluated at `x` (length `n`).
    ///
    /// # Errors
    /// A block derivative that is not finite ([`EvalError`]).
    pub fn jacobian_at(&self, x: &[f64], ws: &mut Workspace) -> Result<CsMat<f64>, EvalError> {
        let mut values = vec![0.0; self.jacobian_nnz()];
        self.jacobian_values(x, &mut values, ws)?;
        Ok(self.jacobian_matrix(&values))
    }

    /// [`Nlp::hessian_matrix`] of `σ ∇²f + Σ λ_i ∇²g_i` evaluated at `x` (length `n`, `lambda`
    /// length `m`).
    ///
    /// # Errors
    /// A block second derivative that is not finite ([`EvalError`]).
    pub fn hessian_at(
        &self,
        x: &[f64],
        sigma: f64,
        lambda: &[f64],
        ws: &mut Workspace,
    ) -> Result<CsMat<f64>, EvalError> {
        let mut values = vec![0.0; self.hessian_nnz()];
        self.hessian_values(x, sigma, lambda, &mut values, ws)?;
        Ok(self.hessian_matrix(&values))
    }
}

/// The CSC matrix of unique triplets (the NLP's structure has no repeated entry).
fn csc_of(shape: (usize, usize), rows: &[usize], cols: &[usize], values: &[f64]) -> CsMat<f64> {
    assert_eq!(
        values.len(),
        rows.len(),
        "sparse matrix: {} values for {} structural entries",
        values.len(),
        rows.len()
    );
    TriMat::from_triplets(shape, rows.to_vec(), cols.to_vec(), values.to_vec()).to_csc()
}

#[cfg(test)]
mod tests {
    use crate::nlp::test_problems::hs071;

    #[test]
    fn matrices_keep_every_structural_entry_at_its_place() {
        let nlp = hs071();
        let mut ws = nlp.workspace();
        let x = [1.0, 5.0, 5.0, 1.0];
        let mut values = vec![0.0; nlp.jacobian_nnz()];
        nlp.jacobian_values(&x, &mut values, &mut ws).unwrap();
        let jac = nlp.jacobian_at(&x, &mut ws).unwrap();
        assert!(jac.is_csc());
        assert_eq!(jac.shape(), (2, 4));
        assert_eq!(jac.nnz(), nlp.jacobian_nnz());
        for ((&r, &c), &v) in nlp
            .jacobian_rows()
            .iter()
            .zip(nlp.jacobian_cols())
            .zip(&values)
        {
            assert_eq!(jac.get(r, c), Some(&v), "J({r}, {c})");
        }
        // λ = 0, σ = 0: every value is 0, and every structural entry is still stored.
        let hess = nlp.hessian_at(&x, 0.0, &[0.0, 0.0], &mut ws).unwrap();
        assert_eq!((hess.shape(), hess.nnz()), ((4, 4), nlp.hessian_nnz()));
        assert!(hess.iter().all(|(&v, (r, c))| v == 0.0 && r >= c));
    }
}
