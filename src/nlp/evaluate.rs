//! Evaluation of an [`Nlp`]: values, gradient, Jacobian and the lower triangle of the Hessian of
//! the Lagrangian `σ f(x) + Σ_i λ_i g_i(x)`, by forward-mode AD per block.
//!
//! Each block is evaluated on its own inputs only; its dense Jacobian and weighted Hessian
//! (see [`super::ad`]) are scattered into the triplet value arrays through the slot maps
//! computed by [`super::NlpBuilder::build`]. Linear rows and linear objective terms only copy
//! their constant coefficients. Nothing is allocated once a [`Workspace`] exists.

use super::ad::AdScratch;
use super::error::{EvalError, EvalKind};
use super::problem::{BlockEntry, Nlp, Target};

/// Scratch space for evaluating one [`Nlp`], sized for its largest block. Create it with
/// [`Nlp::workspace`]; one per thread.
pub struct Workspace {
    x: Vec<f64>,
    y: Vec<f64>,
    weights: Vec<f64>,
    jac: Vec<f64>,
    hess: Vec<f64>,
    ad: AdScratch,
}

impl Nlp {
    /// Scratch space sized for this problem's largest block.
    pub fn workspace(&self) -> Workspace {
        let (ni, no) = (self.max_inputs, self.max_outputs);
        Workspace {
            x: vec![0.0; ni],
            y: vec![0.0; no],
            weights: vec![0.0; no],
            jac: vec![0.0; ni * no],
            hess: vec![0.0; ni * (ni + 1) / 2],
            ad: AdScratch::new(ni, no),
        }
    }

    /// Number of structural non-zeros of the constraint Jacobian.
    pub fn jacobian_nnz(&self) -> usize {
        self.jacobian_rows().len()
    }

    /// Number of structural non-zeros of the Hessian's lower triangle.
    pub fn hessian_nnz(&self) -> usize {
        self.hessian_rows().len()
    }

    /// Objective value `f(x)`; `x` has length `n`.
    pub fn objective(&self, x: &[f64], ws: &mut Workspace) -> Result<f64, EvalError> {
        debug_assert_eq!(x.len(), self.num_variables());
        let mut f: f64 = self.grad_constant.iter().zip(x).map(|(c, v)| c * v).sum();
        for entry in self
            .blocks
            .iter()
            .filter(|e| matches!(e.target, Target::Objective))
        {
            let n_out = gather(entry, x, ws);
            entry
                .block
                .eval_f64(&ws.x[..entry.vars.len()], &mut ws.y[..n_out]);
            for (o, &v) in ws.y[..n_out].iter().enumerate() {
                finite(EvalKind::Objective, entry, || format!("output {o}"), v, x)?;
                f += v;
            }
        }
        Ok(f)
    }

    /// Objective gradient into `grad` (length `n`).
    pub fn gradient(
        &self,
        x: &[f64],
        grad: &mut [f64],
        ws: &mut Workspace,
    ) -> Result<(), EvalError> {
        debug_assert_eq!(grad.len(), self.num_variables());
        grad.copy_from_slice(&self.grad_constant);
        for entry in self
            .blocks
            .iter()
            .filter(|e| matches!(e.target, Target::Objective))
        {
            let jac = block_jacobian(entry, x, ws, EvalKind::Gradient)?;
            let n_in = entry.vars.len();
            for (k, d) in jac.iter().enumerate() {
                grad[entry.vars[k % n_in]] += d;
            }
        }
        Ok(())
    }

    /// Constraint values `g(x)` into `g` (length `m`).
    pub fn constraints(
        &self,
        x: &[f64],
        g: &mut [f64],
        ws: &mut Workspace,
    ) -> Result<(), EvalError> {
        debug_assert_eq!(g.len(), self.num_constraints());
        for row in &self.linear_rows {
            g[row.row] = row.terms.iter().map(|&(v, c)| c * x[v]).sum();
        }
        for entry in &self.blocks {
            if let Target::Constraints { first_row } = entry.target {
                let n_out = gather(entry, x, ws);
                entry
                    .block
                    .eval_f64(&ws.x[..entry.vars.len()], &mut ws.y[..n_out]);
                for (o, &v) in ws.y[..n_out].iter().enumerate() {
                    finite(EvalKind::Constraints, entry, || format!("output {o}"), v, x)?;
                    g[first_row + o] = v;
                }
            }
        }
        Ok(())
    }

    /// Constraint Jacobian values into `values` (length [`Nlp::jacobian_nnz`], in the order of
    /// [`Nlp::jacobian_rows`] / [`Nlp::jacobian_cols`]).
    pub fn jacobian_values(
        &self,
        x: &[f64],
        values: &mut [f64],
        ws: &mut Workspace,
    ) -> Result<(), EvalError> {
        debug_assert_eq!(values.len(), self.jacobian_nnz());
        values.copy_from_slice(&self.jac_constant);
        for entry in &self.blocks {
            if let Target::Constraints { .. } = entry.target {
                let jac = block_jacobian(entry, x, ws, EvalKind::Jacobian)?;
                for (&slot, &d) in entry.jac_slots.iter().zip(jac) {
                    values[slot] += d;
                }
            }
        }
        Ok(())
    }

    /// Lower triangle of the Hessian of the Lagrangian `σ ∇²f + Σ λ_i ∇²g_i` into `values`
    /// (length [`Nlp::hessian_nnz`], order of [`Nlp::hessian_rows`] / [`Nlp::hessian_cols`]);
    /// `lambda` has length `m`.
    pub fn hessian_values(
        &self,
        x: &[f64],
        sigma: f64,
        lambda: &[f64],
        values: &mut [f64],
        ws: &mut Workspace,
    ) -> Result<(), EvalError> {
        debug_assert_eq!(values.len(), self.hessian_nnz());
        debug_assert_eq!(lambda.len(), self.num_constraints());
        values.fill(0.0);
        for entry in &self.blocks {
            let n_out = gather(entry, x, ws);
            match entry.target {
                Target::Objective => ws.weights[..n_out].fill(sigma),
                Target::Constraints { first_row } => {
                    ws.weights[..n_out].copy_from_slice(&lambda[first_row..first_row + n_out])
                }
            }
            if ws.weights[..n_out].iter().all(|&w| w == 0.0) {
                continue;
            }
            let n_in = entry.vars.len();
            let n_pairs = entry.pairs.len();
            entry.block.weighted_hessian(
                &ws.x[..n_in],
                &ws.weights[..n_out],
                &entry.pairs,
                &mut ws.hess[..n_pairs],
                &mut ws.ad,
            );
            for (p, (&slot, &h)) in entry.hess_slots.iter().zip(&ws.hess[..n_pairs]).enumerate() {
                let (i, j) = entry.pairs[p];
                let location = || format!("Hessian entry (input {i}, input {j})");
                finite(EvalKind::Hessian, entry, location, h, x)?;
                // An off-diagonal pair (i, j) of the block stands for both (i, j) and (j, i) of
                // the symmetric matrix: its lower-triangle entry receives it once.
                values[slot] += h;
            }
        }
        Ok(())
    }
}

/// Copies the block's inputs into the workspace; returns its output count.
fn gather(entry: &BlockEntry, x: &[f64], ws: &mut Workspace) -> usize {
    for (k, &v) in entry.vars.iter().enumerate() {
        ws.x[k] = x[v];
    }
    entry.block.num_outputs()
}

/// The block's dense Jacobian (row-major `n_out × n_in`), checked for finite entries.
fn block_jacobian<'w>(
    entry: &BlockEntry,
    x: &[f64],
    ws: &'w mut Workspace,
    kind: EvalKind,
) -> Result<&'w [f64], EvalError> {
    let n_out = gather(entry, x, ws);
    let n_in = entry.vars.len();
    let jac = &mut ws.jac[..n_in * n_out];
    entry.block.jacobian(&ws.x[..n_in], jac, &mut ws.ad);
    for (k, &d) in jac.iter().enumerate() {
        finite(
            kind,
            entry,
            || format!("d output {} / d input {}", k / n_in, k % n_in),
            d,
            x,
        )?;
    }
    Ok(&ws.jac[..n_in * n_out])
}

fn finite(
    kind: EvalKind,
    entry: &BlockEntry,
    location: impl FnOnce() -> String,
    value: f64,
    x: &[f64],
) -> Result<(), EvalError> {
    if value.is_finite() {
        return Ok(());
    }
    Err(EvalError {
        kind,
        block: entry.label.clone(),
        location: location(),
        value,
        inputs: entry.vars.iter().map(|&v| x[v]).collect(),
    })
}
