//! Block derivatives by forward-mode AD.
//!
//! - Jacobian: a block with `k ≤ 16` inputs is evaluated once on vector dual numbers
//!   [`DualSVec64<W>`] of a width `W ≥ k` (size classes 2, 4, 8, 16), so each transcendental
//!   function is evaluated once per block; wider blocks take one [`Dual64`] pass per input.
//! - Hessian: one [`HyperDual64`] pass per input pair of the block's Hessian pattern (all pairs
//!   `j ≤ i` unless the block declares fewer with [`Block::hessian_pairs`]). Measured on this
//!   crate's benchmarks, scalar hyper-dual passes beat num-dual's `Dual2SVec64` (whose `W × W`
//!   matrix is carried through every operation) for blocks of up to 8 inputs.

use num_dual::{Dual64, DualSVec64, HyperDual64};

use super::block::Block;

/// Largest block served by the one-pass vector path.
const MAX_VECTOR_WIDTH: usize = 16;

/// Scratch buffers for every scalar type the AD paths use (inputs and outputs of the largest
/// block). Allocated once per workspace.
pub(crate) struct AdScratch {
    d2: Buffers<DualSVec64<2>>,
    d4: Buffers<DualSVec64<4>>,
    d8: Buffers<DualSVec64<8>>,
    d16: Buffers<DualSVec64<16>>,
    dual: Buffers<Dual64>,
    hyper: Buffers<HyperDual64>,
}

struct Buffers<T> {
    x: Vec<T>,
    y: Vec<T>,
}

impl<T: Copy> Buffers<T> {
    fn new(zero: T, inputs: usize, outputs: usize) -> Self {
        Self {
            x: vec![zero; inputs],
            y: vec![zero; outputs],
        }
    }
}

impl AdScratch {
    /// Buffers for blocks of at most `inputs` inputs and `outputs` outputs.
    pub fn new(inputs: usize, outputs: usize) -> Self {
        let width = |w: usize| inputs.min(w);
        Self {
            d2: Buffers::new(DualSVec64::from(0.0), width(2), outputs),
            d4: Buffers::new(DualSVec64::from(0.0), width(4), outputs),
            d8: Buffers::new(DualSVec64::from(0.0), width(8), outputs),
            d16: Buffers::new(DualSVec64::from(0.0), width(16), outputs),
            dual: Buffers::new(Dual64::from(0.0), inputs, outputs),
            hyper: Buffers::new(HyperDual64::from(0.0), inputs, outputs),
        }
    }
}

/// Dense Jacobian of `block` at `x` into `jac` (row-major `n_out × n_in`).
pub(crate) fn jacobian<B: Block>(block: &B, x: &[f64], jac: &mut [f64], s: &mut AdScratch) {
    match x.len() {
        0 => {}
        1..=2 => jacobian_vector::<B, 2>(block, x, jac, &mut s.d2),
        3..=4 => jacobian_vector::<B, 4>(block, x, jac, &mut s.d4),
        5..=8 => jacobian_vector::<B, 8>(block, x, jac, &mut s.d8),
        9..=MAX_VECTOR_WIDTH => jacobian_vector::<B, 16>(block, x, jac, &mut s.d16),
        _ => jacobian_by_direction(block, x, jac, &mut s.dual),
    }
}

/// `Σ_o w_o ∂²y_o/∂x_i∂x_j` for every pair `(i, j)` of `pairs` at `x` into `hess`
/// (same order as `pairs`).
pub(crate) fn weighted_hessian<B: Block>(
    block: &B,
    x: &[f64],
    weights: &[f64],
    pairs: &[(usize, usize)],
    hess: &mut [f64],
    s: &mut AdScratch,
) {
    let buf = &mut s.hyper;
    let (n_in, n_out) = (x.len(), block.num_outputs());
    for (k, &v) in x.iter().enumerate() {
        buf.x[k] = HyperDual64::from(v);
    }
    for (h, &(i, j)) in hess.iter_mut().zip(pairs) {
        buf.x[i].eps1 = 1.0;
        buf.x[j].eps2 = 1.0;
        block.eval(&buf.x[..n_in], &mut buf.y[..n_out]);
        *h = buf.y[..n_out]
            .iter()
            .zip(weights)
            .map(|(y, w)| w * y.eps1eps2)
            .sum();
        buf.x[i].eps1 = 0.0;
        buf.x[j].eps2 = 0.0;
    }
}

fn jacobian_vector<B: Block, const W: usize>(
    block: &B,
    x: &[f64],
    jac: &mut [f64],
    buf: &mut Buffers<DualSVec64<W>>,
) {
    let (n_in, n_out) = (x.len(), block.num_outputs());
    for (k, &v) in x.iter().enumerate() {
        buf.x[k] = DualSVec64::<W>::from_re(v).derivative(k);
    }
    block.eval(&buf.x[..n_in], &mut buf.y[..n_out]);
    for (o, y) in buf.y[..n_out].iter().enumerate() {
        let row = &mut jac[o * n_in..(o + 1) * n_in];
        match &y.eps.0 {
            Some(eps) => row.copy_from_slice(&eps.as_slice()[..n_in]),
            None => row.fill(0.0),
        }
    }
}

fn jacobian_by_direction<B: Block>(
    block: &B,
    x: &[f64],
    jac: &mut [f64],
    buf: &mut Buffers<Dual64>,
) {
    let (n_in, n_out) = (x.len(), block.num_outputs());
    for dir in 0..n_in {
        for (k, &v) in x.iter().enumerate() {
            buf.x[k] = Dual64::new(v, if k == dir { 1.0 } else { 0.0 });
        }
        block.eval(&buf.x[..n_in], &mut buf.y[..n_out]);
        for (o, y) in buf.y[..n_out].iter().enumerate() {
            jac[o * n_in + dir] = y.eps;
        }
    }
}
