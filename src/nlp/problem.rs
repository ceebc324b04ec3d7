//! Building an NLP: variables, constraints and objective terms from blocks, and the sparsity
//! patterns derived once from them.
//!
//! The problem is
//!
//! ```text
//! minimise    f(x) = Σ_objective-blocks Σ_outputs y + cᵀx
//! subject to  g_L ≤ g(x) ≤ g_U,   x_L ≤ x ≤ x_U
//! ```
//!
//! where every row of `g` is an output of one constraint block or one linear row.

use std::collections::BTreeSet;

use super::block::{Block, ErasedBlock};
use super::error::NlpBuildError;
use super::pattern::sorted_slots;

/// A contiguous, named range of variables or constraint rows.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Group {
    /// Name shown in diagnostics, e.g. `b` gives labels `b[0]`, `b[1]`, ...
    pub name: String,
    /// Index of the first member.
    pub start: usize,
    /// Number of members.
    pub len: usize,
}

impl Group {
    /// Global index of member `i` (`i < len`, checked in debug builds).
    pub fn at(&self, i: usize) -> usize {
        debug_assert!(
            i < self.len,
            "{}[{i}] out of range (len {})",
            self.name,
            self.len
        );
        self.start + i
    }

    /// Global indices of all members.
    pub fn indices(&self) -> std::ops::Range<usize> {
        self.start..self.start + self.len
    }
}

/// What a block's outputs feed.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Target {
    /// The outputs are summed into the objective.
    Objective,
    /// The outputs are constraint rows `first_row ..`.
    Constraints { first_row: usize },
}

pub(crate) struct BlockEntry {
    pub label: String,
    pub block: Box<dyn ErasedBlock>,
    pub vars: Vec<usize>,
    pub target: Target,
    /// For constraint blocks: Jacobian slot of (output o, input i) at `o * n_in + i`.
    pub jac_slots: Vec<usize>,
    /// The block's Hessian pattern: input pairs (i, j), j <= i.
    pub pairs: Vec<(usize, usize)>,
    /// Hessian slot of each pair of `pairs`.
    pub hess_slots: Vec<usize>,
}

pub(crate) struct LinearRow {
    pub row: usize,
    pub terms: Vec<(usize, f64)>,
}

/// Collects variables, constraints and objective terms; [`NlpBuilder::build`] checks them and
/// derives the sparsity patterns.
#[derive(Default)]
pub struct NlpBuilder {
    var_lower: Vec<f64>,
    var_upper: Vec<f64>,
    var_init: Vec<f64>,
    var_groups: Vec<Group>,
    con_lower: Vec<f64>,
    con_upper: Vec<f64>,
    con_groups: Vec<Group>,
    blocks: Vec<BlockEntry>,
    linear_rows: Vec<LinearRow>,
    linear_objective: Vec<(usize, f64)>,
}

impl NlpBuilder {
    /// An empty problem.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of variables declared so far.
    pub fn num_variables(&self) -> usize {
        self.var_init.len()
    }

    /// Number of constraint rows declared so far.
    pub fn num_constraints(&self) -> usize {
        self.con_lower.len()
    }

    /// Declares `len` variables named `name[0..len]` with common bounds `[lower, upper]`
    /// (use `f64::NEG_INFINITY` / `f64::INFINITY` for none) and initial value `init`.
    pub fn add_variables(
        &mut self,
        name: &str,
        len: usize,
        lower: f64,
        upper: f64,
        init: f64,
    ) -> Result<Group, NlpBuildError> {
        let group = Group {
            name: name.to_string(),
            start: self.num_variables(),
            len,
        };
        for i in 0..len {
            check_bounds(|| format!("variable {name}[{i}]"), lower, upper)?;
            check_init(|| format!("{name}[{i}]"), init)?;
        }
        self.var_lower.extend(std::iter::repeat_n(lower, len));
        self.var_upper.extend(std::iter::repeat_n(upper, len));
        self.var_init.extend(std::iter::repeat_n(init, len));
        self.var_groups.push(group.clone());
        Ok(group)
    }

    /// Changes the bounds of one variable.
    pub fn set_variable_bounds(
        &mut self,
        index: usize,
        lower: f64,
        upper: f64,
    ) -> Result<(), NlpBuildError> {
        self.check_variable("set_variable_bounds", index)?;
        check_bounds(
            || format!("variable {}", self.variable_label(index)),
            lower,
            upper,
        )?;
        self.var_lower[index] = lower;
        self.var_upper[index] = upper;
        Ok(())
    }

    /// Changes the initial value of one variable.
    pub fn set_initial_value(&mut self, index: usize, value: f64) -> Result<(), NlpBuildError> {
        self.check_variable("set_initial_value", index)?;
        check_init(|| self.variable_label(index), value)?;
        self.var_init[index] = value;
        Ok(())
    }

    /// Registers a constraint block: its outputs become new rows with bounds
    /// `lower[o] ≤ y_o ≤ upper[o]` (`lower`, `upper` of length `block.num_outputs()`;
    /// equal bounds make an equality). Returns the rows as a group named `label`.
    pub fn add_constraint_block<B: Block>(
        &mut self,
        label: &str,
        block: B,
        vars: &[usize],
        lower: &[f64],
        upper: &[f64],
    ) -> Result<Group, NlpBuildError> {
        let n_out = block.num_outputs();
        self.check_block_inputs(label, block.num_inputs(), vars)?;
        check_len(label, "lower bounds", lower.len(), n_out)?;
        check_len(label, "upper bounds", upper.len(), n_out)?;
        for o in 0..n_out {
            check_bounds(|| format!("constraint {label}[{o}]"), lower[o], upper[o])?;
        }
        let pairs = hessian_pattern(label, &block)?;
        let group = self.push_rows(label, lower, upper);
        self.blocks.push(BlockEntry {
            label: label.to_string(),
            block: Box::new(block),
            vars: vars.to_vec(),
            target: Target::Constraints {
                first_row: group.start,
            },
            jac_slots: Vec::new(),
            pairs,
            hess_slots: Vec::new(),
        });
        Ok(group)
    }

    /// Registers an objective block: the sum of its outputs is added to the objective.
    pub fn add_objective_block<B: Block>(
        &mut self,
        label: &str,
        block: B,
        vars: &[usize],
    ) -> Result<(), NlpBuildError> {
        self.check_block_inputs(label, block.num_inputs(), vars)?;
        let pairs = hessian_pattern(label, &block)?;
        self.blocks.push(BlockEntry {
            label: label.to_string(),
            block: Box::new(block),
            vars: vars.to_vec(),
            target: Target::Objective,
            jac_slots: Vec::new(),
            pairs,
            hess_slots: Vec::new(),
        });
        Ok(())
    }

    /// Adds one linear constraint row `lower ≤ Σ coef·x_var ≤ upper`. Its Jacobian is constant
    /// and costs no differentiation. Returns the row index.
    pub fn add_linear_constraint(
        &mut self,
        label: &str,
        terms: &[(usize, f64)],
        lower: f64,
        upper: f64,
    ) -> Result<usize, NlpBuildError> {
        self.check_linear_terms(label, terms)?;
        check_bounds(|| format!("constraint {label}"), lower, upper)?;
        let row = self.push_rows(label, &[lower], &[upper]).start;
        self.linear_rows.push(LinearRow {
            row,
            terms: terms.to_vec(),
        });
        Ok(row)
    }

    /// Adds the linear term `Σ coef·x_var` to the objective (constant gradient, no AD).
    pub fn add_linear_objective(
        &mut self,
        label: &str,
        terms: &[(usize, f64)],
    ) -> Result<(), NlpBuildError> {
        self.check_linear_terms(label, terms)?;
        self.linear_objective.extend_from_slice(terms);
        Ok(())
    }

    /// Label of variable `index` (e.g. `b[3]`) for diagnostics.
    pub fn variable_label(&self, index: usize) -> String {
        label_in(&self.var_groups, index, "x")
    }

    /// Checks nothing more (every addition was checked) and derives the sparsity patterns of
    /// the constraint Jacobian and of the lower triangle of the Hessian of the Lagrangian.
    pub fn build(self) -> Result<Nlp, NlpBuildError> {
        let NlpBuilder {
            var_lower,
            var_upper,
            var_init,
            var_groups,
            con_lower,
            con_upper,
            con_groups,
            mut blocks,
            linear_rows,
            linear_objective,
        } = self;
        let n = var_init.len();

        // Patterns, sorted by (row, col), duplicates merged into one slot; the slots are handed
        // out below in the order the keys were collected.
        let mut jac_keys = Vec::new();
        let mut hess_keys = Vec::new();
        for entry in &blocks {
            if let Target::Constraints { first_row } = entry.target {
                for o in 0..entry.block.num_outputs() {
                    jac_keys.extend(entry.vars.iter().map(|&v| (first_row + o, v)));
                }
            }
            hess_keys.extend(
                entry
                    .pairs
                    .iter()
                    .map(|&(i, j)| global_pair(&entry.vars, i, j)),
            );
        }
        for row in &linear_rows {
            jac_keys.extend(row.terms.iter().map(|&(v, _)| (row.row, v)));
        }
        let (jac_keys, jac_slot_of) = sorted_slots(&jac_keys, con_lower.len(), n);
        let (hess_keys, hess_slot_of) = sorted_slots(&hess_keys, n, n);
        let (mut jac_slots, mut hess_slots) = (jac_slot_of.into_iter(), hess_slot_of.into_iter());
        for entry in &mut blocks {
            if let Target::Constraints { .. } = entry.target {
                let count = entry.block.num_outputs() * entry.vars.len();
                entry.jac_slots = jac_slots.by_ref().take(count).collect();
            }
            entry.hess_slots = hess_slots.by_ref().take(entry.pairs.len()).collect();
        }
        let mut jac_constant = vec![0.0; jac_keys.len()];
        for row in &linear_rows {
            for (&(_, coef), slot) in row.terms.iter().zip(jac_slots.by_ref()) {
                jac_constant[slot] += coef;
            }
        }
        let mut grad_constant = vec![0.0; n];
        for &(v, coef) in &linear_objective {
            grad_constant[v] += coef;
        }

        let max_inputs = blocks.iter().map(|b| b.vars.len()).max().unwrap_or(0);
        let max_outputs = blocks
            .iter()
            .map(|b| b.block.num_outputs())
            .max()
            .unwrap_or(0);
        Ok(Nlp {
            var_lower,
            var_upper,
            var_init,
            var_groups,
            con_lower,
            con_upper,
            con_groups,
            blocks,
            linear_rows,
            jac_rows: jac_keys.iter().map(|k| k.0).collect(),
            jac_cols: jac_keys.iter().map(|k| k.1).collect(),
            jac_constant,
            hess_rows: hess_keys.iter().map(|k| k.0).collect(),
            hess_cols: hess_keys.iter().map(|k| k.1).collect(),
            grad_constant,
            max_inputs,
            max_outputs,
        })
    }

    fn push_rows(&mut self, label: &str, lower: &[f64], upper: &[f64]) -> Group {
        let group = Group {
            name: label.to_string(),
            start: self.num_constraints(),
            len: lower.len(),
        };
        self.con_lower.extend_from_slice(lower);
        self.con_upper.extend_from_slice(upper);
        self.con_groups.push(group.clone());
        group
    }

    fn check_variable(&self, owner: &str, index: usize) -> Result<(), NlpBuildError> {
        if index >= self.num_variables() {
            return Err(NlpBuildError::UnknownVariable {
                owner: owner.to_string(),
                index,
                count: self.num_variables(),
            });
        }
        Ok(())
    }

    fn check_block_inputs(
        &self,
        label: &str,
        n_in: usize,
        vars: &[usize],
    ) -> Result<(), NlpBuildError> {
        check_len(label, "variables", vars.len(), n_in)?;
        for &v in vars {
            self.check_variable(label, v)?;
        }
        self.check_distinct(label, vars.iter().copied())
    }

    fn check_linear_terms(&self, label: &str, terms: &[(usize, f64)]) -> Result<(), NlpBuildError> {
        for &(v, coef) in terms {
            self.check_variable(label, v)?;
            if !coef.is_finite() {
                return Err(NlpBuildError::InvalidCoefficient {
                    owner: label.to_string(),
                    variable: self.variable_label(v),
                    value: coef,
                });
            }
        }
        self.check_distinct(label, terms.iter().map(|t| t.0))
    }

    fn check_distinct(
        &self,
        label: &str,
        vars: impl Iterator<Item = usize>,
    ) -> Result<(), NlpBuildError> {
        let mut seen = BTreeSet::new();
        for v in vars {
            if !seen.insert(v) {
                return Err(NlpBuildError::DuplicateVariable {
                    owner: label.to_string(),
                    variable: self.variable_label(v),
                });
            }
        }
        Ok(())
    }
}

/// A built NLP: bounds, initial point, blocks and sparsity patterns. Immutable; evaluation
/// scratch space lives in a [`super::Workspace`].
pub struct Nlp {
    pub(crate) var_lower: Vec<f64>,
    pub(crate) var_upper: Vec<f64>,
    pub(crate) var_init: Vec<f64>,
    var_groups: Vec<Group>,
    pub(crate) con_lower: Vec<f64>,
    pub(crate) con_upper: Vec<f64>,
    con_groups: Vec<Group>,
    pub(crate) blocks: Vec<BlockEntry>,
    pub(crate) linear_rows: Vec<LinearRow>,
    jac_rows: Vec<usize>,
    jac_cols: Vec<usize>,
    pub(crate) jac_constant: Vec<f64>,
    hess_rows: Vec<usize>,
    hess_cols: Vec<usize>,
    pub(crate) grad_constant: Vec<f64>,
    pub(crate) max_inputs: usize,
    pub(crate) max_outputs: usize,
}

impl Nlp {
    /// Number of variables `n`.
    pub fn num_variables(&self) -> usize {
        self.var_init.len()
    }
    /// Number of constraint rows `m`.
    pub fn num_constraints(&self) -> usize {
        self.con_lower.len()
    }
    /// Lower variable bounds, length `n` (`-inf` where none).
    pub fn variable_lower(&self) -> &[f64] {
        &self.var_lower
    }
    /// Upper variable bounds, length `n` (`+inf` where none).
    pub fn variable_upper(&self) -> &[f64] {
        &self.var_upper
    }
    /// Initial point, length `n`.
    pub fn initial_point(&self) -> &[f64] {
        &self.var_init
    }
    /// Lower constraint bounds, length `m`.
    pub fn constraint_lower(&self) -> &[f64] {
        &self.con_lower
    }
    /// Upper constraint bounds, length `m`.
    pub fn constraint_upper(&self) -> &[f64] {
        &self.con_upper
    }
    /// Row indices of the constraint Jacobian's structural non-zeros (sorted by row, column).
    pub fn jacobian_rows(&self) -> &[usize] {
        &self.jac_rows
    }
    /// Column indices of the constraint Jacobian's structural non-zeros.
    pub fn jacobian_cols(&self) -> &[usize] {
        &self.jac_cols
    }
    /// Row indices of the Hessian's lower-triangle non-zeros (row ≥ column).
    pub fn hessian_rows(&self) -> &[usize] {
        &self.hess_rows
    }
    /// Column indices of the Hessian's lower-triangle non-zeros.
    pub fn hessian_cols(&self) -> &[usize] {
        &self.hess_cols
    }
    /// The variable groups in declaration order.
    pub fn variable_groups(&self) -> &[Group] {
        &self.var_groups
    }
    /// The constraint groups in declaration order.
    pub fn constraint_groups(&self) -> &[Group] {
        &self.con_groups
    }
    /// Label of variable `index`, e.g. `b[3]`.
    pub fn variable_label(&self, index: usize) -> String {
        label_in(&self.var_groups, index, "x")
    }
    /// Label of constraint row `row`, e.g. `torque[12]`.
    pub fn constraint_label(&self, row: usize) -> String {
        label_in(&self.con_groups, row, "g")
    }
    /// Number of nonlinear (AD-evaluated) blocks.
    pub fn num_blocks(&self) -> usize {
        self.blocks.len()
    }
}

fn label_in(groups: &[Group], index: usize, fallback: &str) -> String {
    match groups.iter().find(|g| g.indices().contains(&index)) {
        Some(g) if g.len == 1 => g.name.clone(),
        Some(g) => format!("{}[{}]", g.name, index - g.start),
        None => format!("{fallback}[{index}]"),
    }
}

/// The lower-triangle (row ≥ column) global entry of the block's input pair (i, j).
fn global_pair(vars: &[usize], i: usize, j: usize) -> (usize, usize) {
    let (a, b) = (vars[i], vars[j]);
    (a.max(b), a.min(b))
}

/// The block's Hessian pattern, normalised to `j ≤ i`, sorted, without duplicates.
fn hessian_pattern<B: Block>(label: &str, block: &B) -> Result<Vec<(usize, usize)>, NlpBuildError> {
    let n = block.num_inputs();
    let Some(declared) = block.hessian_pairs() else {
        return Ok((0..n).flat_map(|i| (0..=i).map(move |j| (i, j))).collect());
    };
    let mut pairs = BTreeSet::new();
    for (i, j) in declared {
        if i >= n || j >= n {
            return Err(NlpBuildError::InvalidHessianPattern {
                owner: label.to_string(),
                pair: (i, j),
                inputs: n,
            });
        }
        pairs.insert((i.max(j), i.min(j)));
    }
    Ok(pairs.into_iter().collect())
}

fn check_bounds(item: impl Fn() -> String, lower: f64, upper: f64) -> Result<(), NlpBuildError> {
    if lower.is_nan()
        || upper.is_nan()
        || lower > upper
        || lower == f64::INFINITY
        || upper == f64::NEG_INFINITY
    {
        return Err(NlpBuildError::InvalidBounds {
            item: item(),
            lower,
            upper,
        });
    }
    Ok(())
}

fn check_init(variable: impl Fn() -> String, value: f64) -> Result<(), NlpBuildError> {
    if !value.is_finite() {
        return Err(NlpBuildError::InvalidInitialValue {
            variable: variable(),
            value,
        });
    }
    Ok(())
}

fn check_len(
    owner: &str,
    what: &'static str,
    found: usize,
    expected: usize,
) -> Result<(), NlpBuildError> {
    if found != expected {
        return Err(NlpBuildError::SizeMismatch {
            owner: owner.to_string(),
            what,
            found,
            expected,
        });
    }
    Ok(())
}
