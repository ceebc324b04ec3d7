//! Blocks: the small pieces an NLP is made of.
//!
//! A block owns a short list of variables (its inputs) and computes a few outputs with one
//! function written once over a generic [`Scalar`]. The assembler calls it on `f64` for values
//! and on vector dual numbers of num-dual for its dense Jacobian and Hessian (one call each for
//! blocks of up to 16 inputs). The Hessian pass costs `O(n_in²)` per operation: keep blocks
//! small (a few to a few tens of inputs) and split large functions into several.

use super::ad::{self, AdScratch};
use crate::scalar::Scalar;

/// A vector function `y = f(x)` of a few NLP variables, generic over the scalar.
///
/// `x.len() == self.num_inputs()` and `out.len() == self.num_outputs()` are guaranteed by the
/// assembler. `eval` must be a pure function of `x` (the same input gives the same output) and
/// must write every output.
///
/// # Example
/// ```
/// use toppath::nlp::Block;
/// use toppath::scalar::Scalar;
///
/// /// y = x0 * x1 - sin(x2)
/// struct ProductMinusSine;
/// impl Block for ProductMinusSine {
///     fn num_inputs(&self) -> usize { 3 }
///     fn num_outputs(&self) -> usize { 1 }
///     fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]) {
///         out[0] = x[0] * x[1] - x[2].sin();
///     }
/// }
/// let mut y = [0.0];
/// ProductMinusSine.eval(&[2.0, 3.0, 0.0], &mut y);
/// assert_eq!(y[0], 6.0);
/// ```
pub trait Block: Send + Sync + 'static {
    /// Number of inputs (the length of the variable list the block is registered with).
    fn num_inputs(&self) -> usize;
    /// Number of outputs.
    fn num_outputs(&self) -> usize;
    /// Computes the outputs `out` (length [`Block::num_outputs`]) from the inputs `x`
    /// (length [`Block::num_inputs`]).
    fn eval<S: Scalar>(&self, x: &[S], out: &mut [S]);

    /// The input pairs `(i, j)`, `j ≤ i < num_inputs`, whose second derivative may be non-zero
    /// for some output, or `None` (the default) for all pairs. Declaring the pattern saves one
    /// AD pass per pair left out, e.g. for a block that is linear in most of its inputs.
    /// A pair left out is taken as exactly zero: [`super::check_derivatives`] flags a wrong
    /// declaration, so test every block that declares one.
    fn hessian_pairs(&self) -> Option<Vec<(usize, usize)>> {
        None
    }

    /// The dense Jacobian at `x` (row-major `num_outputs × num_inputs`, every entry written)
    /// by hand, where the block's structure gives it cheaper than AD; returns `false` (the
    /// default) to leave it to AD. Test an override against [`super::check_derivatives`] or
    /// the AD result.
    fn jacobian_by_hand(&self, _x: &[f64], _jac: &mut [f64]) -> bool {
        false
    }

    /// `Σ_o w_o ∂²y_o/∂x_i∂x_j` at `x` for each pair `(i, j)` of `pairs` (a subset of
    /// [`Block::hessian_pairs`]) into `hess`, by hand; returns `false` (the default) to leave
    /// it to AD. Test an override as [`Block::jacobian_by_hand`].
    fn weighted_hessian_by_hand(
        &self,
        _x: &[f64],
        _weights: &[f64],
        _pairs: &[(usize, usize)],
        _hess: &mut [f64],
    ) -> bool {
        false
    }
}

/// Object-safe form of [`Block`]: values in `f64`, dense derivatives by AD (see [`super::ad`]).
pub(crate) trait ErasedBlock: Send + Sync {
    fn num_outputs(&self) -> usize;
    fn eval_f64(&self, x: &[f64], out: &mut [f64]);
    /// Row-major `n_out × n_in` Jacobian at `x`.
    fn jacobian(&self, x: &[f64], jac: &mut [f64], scratch: &mut AdScratch);
    /// `Σ_o w_o ∂²y_o/∂x_i∂x_j` at `x` for the listed pairs.
    fn weighted_hessian(
        &self,
        x: &[f64],
        w: &[f64],
        pairs: &[(usize, usize)],
        hess: &mut [f64],
        scratch: &mut AdScratch,
    );
}

impl<B: Block> ErasedBlock for B {
    fn num_outputs(&self) -> usize {
        Block::num_outputs(self)
    }
    fn eval_f64(&self, x: &[f64], out: &mut [f64]) {
        self.eval(x, out)
    }
    fn jacobian(&self, x: &[f64], jac: &mut [f64], scratch: &mut AdScratch) {
        if !self.jacobian_by_hand(x, jac) {
            ad::jacobian(self, x, jac, scratch)
        }
    }
    fn weighted_hessian(
        &self,
        x: &[f64],
        w: &[f64],
        pairs: &[(usize, usize)],
        hess: &mut [f64],
        scratch: &mut AdScratch,
    ) {
        if !self.weighted_hessian_by_hand(x, w, pairs, hess) {
            ad::weighted_hessian(self, x, w, pairs, hess, scratch)
        }
    }
}
