//! Sparse symmetric indefinite factorisation of the Newton (KKT) systems of interior-point
//! methods: `P A Pᵀ = L D Lᵀ` with unit lower `L` and diagonal `D`, the inertia read off the
//! signs of `D` (Sylvester's law of inertia), symbolic analysis once per sparsity pattern and a
//! numeric refactorisation per iteration, iterative refinement in the solve.
//!
//! The symbolic work is AMD's order (the `amd` crate) and the pattern of `L` from the
//! elimination tree, laid out with the schedule of the numeric refactorisations and the solves
//! once per pattern (`src/solvers/ldl.rs`); no pivoting. Without pivoting, the elimination order must not meet a
//! zero pivot: KKT matrices have rows with a zero diagonal (the constraint rows when Ipopt adds
//! no regularisation), and a fill-reducing order (AMD) may eliminate such a row before any of
//! its variables. The order used here is AMD's with each zero-diagonal row moved to just after
//! the last of its neighbours (with a nonzero diagonal) that AMD eliminates: every constraint
//! row is then eliminated after all of its variables, so for a positive definite `H` and a
//! Jacobian of full row rank every leading block `[H_VV Jᵀ; J 0]` is nonsingular and no pivot
//! is zero (Vanderbei's quasi-definite argument, with the constraints' Schur complement
//! `−J H⁻¹ Jᵀ` negative definite). That is the one piece written here (QDLDL takes a given
//! order; no crate orders for zero diagonals).
//!
//! A pivot `d_k = a_kk − Σ_j L_kj² d_j` that is lost in cancellation (`|d_k|` at most `1e-15`
//! times `|a_kk| + Σ_j L_kj² |d_j|`, e.g. the pivot of a linearly dependent constraint) counts
//! as zero: the matrix is reported singular (an interior-point method then regularises and
//! factors again). A regularised row (`a_kk = −δ_c`, however small) keeps its pivot.

use clarabel::algebra::CscMatrix;

use super::ldl::Ldl;
use crate::nlp::pattern::sorted_slots;

/// Relative size of a pivot (against what its elimination cancelled) below which the matrix
/// counts as singular: a few units of roundoff. Larger values (1e-13 was tried) flag the pivots
/// of rows that Ipopt regularised with a tiny `δ_c` and make it regularise ever more (on
/// box_conveyor: 37 instead of 26 iterations, `δ_w` about 1e-3 in the last ones).
const SINGULAR_PIVOT: f64 = 1e-15;

/// Relative size (against the largest entry) of a diagonal entry that counts as zero for the
/// elimination order.
const ZERO_DIAGONAL: f64 = 1e-13;

/// Most iterative-refinement steps per solve.
const REFINEMENT_STEPS: usize = 3;

/// Why a KKT matrix was not factored.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KktError {
    /// An entry's row or column is outside `0..n`.
    #[error("entry {index} at ({row}, {col}) is outside the {n} x {n} matrix")]
    OutOfRange {
        /// Index of the entry.
        index: usize,
        /// Its row.
        row: usize,
        /// Its column.
        col: usize,
        /// The dimension.
        n: usize,
    },
    /// The values do not match the pattern's entries.
    #[error("{got} values for a pattern of {expected} entries")]
    ValueCount {
        /// Values given.
        got: usize,
        /// Entries of the pattern.
        expected: usize,
    },
    /// A value is NaN or infinite.
    #[error("value {index} is {value}, not a finite number")]
    NonFinite {
        /// Index of the entry.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A pivot is (numerically) zero in the elimination order: singular, or not factorable
    /// without pivoting.
    #[error("the matrix is singular (a pivot of relative size below {SINGULAR_PIVOT:e})")]
    Singular,
    /// [`KktFactorization::solve`] before a successful factorisation.
    #[error("no factorisation: call factor first")]
    NotFactored,
}

/// The inertia of a factored symmetric matrix: numbers of positive and negative eigenvalues
/// (a factorisation without zero pivots has no zero eigenvalue).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Inertia {
    /// Positive eigenvalues.
    pub positive: usize,
    /// Negative eigenvalues.
    pub negative: usize,
}

/// The LDLᵀ factorisation of symmetric `n × n` matrices of one sparsity pattern.
///
/// The pattern is a list of entries `(row, col)` (0-based, either triangle, duplicates summed,
/// `(i, j)` and `(j, i)` the same entry); [`KktFactorization::factor`] takes one value per
/// entry in that order.
///
/// # Example
/// ```
/// use toppath::solvers::kkt::KktFactorization;
///
/// // [[2, 1], [1, 0]]: a KKT matrix with a zero diagonal, one positive and one negative
/// // eigenvalue
/// let mut kkt = KktFactorization::analyse(2, &[(0, 0), (1, 0), (1, 1)]).unwrap();
/// let inertia = kkt.factor(&[2.0, 1.0, 0.0]).unwrap();
/// assert_eq!((inertia.positive, inertia.negative), (1, 1));
/// let mut x = [3.0, 1.0];
/// kkt.solve(&mut x).unwrap();
/// assert!((x[0] - 1.0).abs() < 1e-15 && (x[1] - 1.0).abs() < 1e-15);
/// ```
pub struct KktFactorization {
    n: usize,
    /// The upper triangle in CSC with every diagonal entry present; values refilled per
    /// factorisation.
    upper: CscMatrix<f64>,
    /// For each input entry, its slot in `upper`.
    slot_of: Vec<usize>,
    /// Slot of each diagonal entry in `upper`.
    diagonal_slot: Vec<usize>,
    /// The factorisation (its order and symbolic structure kept across refactorisations).
    factor: Option<Ldl>,
    /// The zero-diagonal rows the current order was made for.
    zero_rows: Vec<bool>,
    factored: bool,
    /// Work vectors of the refined solve: `b`, the residual and its correction (length `n`).
    rhs: Vec<f64>,
    residual: Vec<f64>,
    correction: Vec<f64>,
}

impl std::fmt::Debug for KktFactorization {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("KktFactorization")
            .field("n", &self.n)
            .field("entries", &self.slot_of.len())
            .field("factored", &self.factored)
            .finish()
    }
}

impl KktFactorization {
    /// The symbolic analysis of the pattern `entries` of an `n × n` symmetric matrix.
    ///
    /// # Errors
    /// [`KktError::OutOfRange`] for an entry outside the matrix.
    pub fn analyse(n: usize, entries: &[(usize, usize)]) -> Result<Self, KktError> {
        for (index, &(row, col)) in entries.iter().enumerate() {
            if row >= n || col >= n {
                return Err(KktError::OutOfRange { index, row, col, n });
            }
        }
        // Upper-triangle slots as (column, row) keys, each column's rows sorted, the diagonal
        // included (the keys of the entries first, then the n diagonal keys).
        let keys: Vec<(usize, usize)> = entries
            .iter()
            .map(|&(r, c)| (r.max(c), r.min(c)))
            .chain((0..n).map(|j| (j, j)))
            .collect();
        let (upper_keys, mut slot_of) = sorted_slots(&keys, n, n);
        let diagonal_slot = slot_of.split_off(entries.len());
        let mut colptr = vec![0; n + 1];
        for &(j, _) in &upper_keys {
            colptr[j + 1] += 1;
        }
        for j in 0..n {
            colptr[j + 1] += colptr[j];
        }
        let rowval: Vec<usize> = upper_keys.iter().map(|&(_, i)| i).collect();
        let nnz = rowval.len();
        Ok(Self {
            n,
            upper: CscMatrix::new(n, n, colptr, rowval, vec![0.0; nnz]),
            slot_of,
            diagonal_slot,
            factor: None,
            zero_rows: vec![false; n],
            factored: false,
            rhs: vec![0.0; n],
            residual: vec![0.0; n],
            correction: vec![0.0; n],
        })
    }

    /// Dimension `n`.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// Nonzeros of the factor `L` (below the diagonal), after a factorisation.
    pub fn factor_nonzeros(&self) -> usize {
        self.factor.as_ref().map_or(0, Ldl::nonzeros)
    }

    /// Factors the matrix with `values` (one per pattern entry) and returns its inertia.
    ///
    /// # Errors
    /// [`KktError::ValueCount`], [`KktError::NonFinite`], [`KktError::Singular`].
    pub fn factor(&mut self, values: &[f64]) -> Result<Inertia, KktError> {
        self.factored = false;
        if values.len() != self.slot_of.len() {
            return Err(KktError::ValueCount {
                got: values.len(),
                expected: self.slot_of.len(),
            });
        }
        let nz = &mut self.upper.nzval;
        nz.fill(0.0);
        for (index, (&slot, &v)) in self.slot_of.iter().zip(values).enumerate() {
            if !v.is_finite() {
                return Err(KktError::NonFinite { index, value: v });
            }
            nz[slot] += v;
        }
        // A refactorisation in the current order; a new order when the zero diagonals moved
        // and the current order meets a zero pivot.
        if self.factor.is_none() {
            self.zero_rows = self.zero_diagonal_rows();
        }
        let mut result = self.refactor();
        if result.is_err() {
            let zero_rows = self.zero_diagonal_rows();
            if zero_rows != self.zero_rows {
                self.zero_rows = zero_rows;
                self.factor = None;
                result = self.refactor();
            }
        }
        let inertia = result?;
        self.factored = true;
        Ok(inertia)
    }

    /// The rows whose diagonal entry counts as zero (at most `ZERO_DIAGONAL` times the largest
    /// entry) in the values of `upper`.
    fn zero_diagonal_rows(&self) -> Vec<bool> {
        let nz = &self.upper.nzval;
        let largest = nz
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()))
            .max(f64::MIN_POSITIVE);
        let tiny = ZERO_DIAGONAL * largest;
        self.diagonal_slot
            .iter()
            .map(|&s| nz[s].abs() <= tiny)
            .collect()
    }

    /// One numeric factorisation in the current order (a new order and symbolic analysis if
    /// there is none).
    fn refactor(&mut self) -> Result<Inertia, KktError> {
        if self.factor.is_none() {
            let order = self.order();
            self.factor = Some(Ldl::analyse(
                (&self.upper.colptr, &self.upper.rowval),
                order,
            ));
        }
        let factor = self.factor.as_mut().unwrap_or_else(|| unreachable!());
        let positive = factor
            .factor(&self.upper.nzval, SINGULAR_PIVOT)
            .map_err(|_| KktError::Singular)?;
        Ok(Inertia {
            positive,
            negative: self.n - positive,
        })
    }

    /// AMD's order of the pattern, each zero-diagonal row moved to just after its last
    /// eliminated neighbour with a nonzero diagonal.
    fn order(&self) -> Vec<usize> {
        // AMD's order with its default controls.
        let upper = &self.upper;
        let amd = amd::order(
            self.n,
            &upper.colptr,
            &upper.rowval,
            &amd::Control::default(),
        )
        .map_or_else(|_| (0..self.n).collect(), |(perm, _, _)| perm);
        if !self.zero_rows.iter().any(|&z| z) {
            return amd;
        }
        let mut position = vec![0; self.n];
        for (k, &row) in amd.iter().enumerate() {
            position[row] = k;
        }
        // neighbours of each row (both triangles)
        let mut last_neighbour: Vec<Option<usize>> = vec![None; self.n];
        let (colptr, rowval) = (&self.upper.colptr, &self.upper.rowval);
        for j in 0..self.n {
            for &i in &rowval[colptr[j]..colptr[j + 1]] {
                if i == j {
                    continue;
                }
                for (row, other) in [(i, j), (j, i)] {
                    if self.zero_rows[row] && !self.zero_rows[other] {
                        let best = &mut last_neighbour[row];
                        if best.is_none_or(|b| position[other] > position[b]) {
                            *best = Some(other);
                        }
                    }
                }
            }
        }
        // Each row keyed by (position of the pivot it follows, then itself after it).
        let mut keyed: Vec<(usize, usize, usize)> = amd
            .iter()
            .map(|&row| match last_neighbour[row] {
                Some(v) if position[v] > position[row] => (position[v], 1, row),
                _ => (position[row], 0, row),
            })
            .collect();
        keyed.sort_unstable();
        keyed.into_iter().map(|(_, _, row)| row).collect()
    }

    /// Solves `A x = b` in place with the last factorisation, one forward and backward
    /// substitution without refinement (where an inexact solution serves, as Ipopt's
    /// `allow_inexact` solves of its barrier oracle).
    ///
    /// # Errors
    /// As [`KktFactorization::solve`].
    pub fn solve_unrefined(&mut self, rhs: &mut [f64]) -> Result<(), KktError> {
        if rhs.len() != self.n {
            return Err(KktError::ValueCount {
                got: rhs.len(),
                expected: self.n,
            });
        }
        match (&mut self.factor, self.factored) {
            (Some(f), true) => {
                f.solve(rhs);
                Ok(())
            }
            _ => Err(KktError::NotFactored),
        }
    }

    /// Solves `A x = b` in place (`rhs` is `b` on entry, `x` on exit) with the last
    /// factorisation, refined iteratively against the factored matrix (at most 3 steps, while
    /// the residual shrinks).
    ///
    /// # Errors
    /// [`KktError::NotFactored`] without a successful factorisation; [`KktError::ValueCount`]
    /// for a right-hand side of the wrong size.
    pub fn solve(&mut self, rhs: &mut [f64]) -> Result<(), KktError> {
        if rhs.len() != self.n {
            return Err(KktError::ValueCount {
                got: rhs.len(),
                expected: self.n,
            });
        }
        self.rhs.copy_from_slice(rhs);
        self.solve_unrefined(rhs)?;
        let b = &self.rhs;
        let Some(factor) = &mut self.factor else {
            return Err(KktError::NotFactored);
        };
        let mut previous = f64::INFINITY;
        for _ in 0..REFINEMENT_STEPS {
            residual_of(&self.upper, rhs, b, &mut self.residual);
            let norm = self.residual.iter().fold(0.0f64, |m, r| m.max(r.abs()));
            let scale = b
                .iter()
                .fold(0.0f64, |m, v| m.max(v.abs()))
                .max(f64::MIN_POSITIVE);
            if norm <= 1e-15 * scale || norm >= 0.5 * previous {
                break;
            }
            previous = norm;
            self.correction.copy_from_slice(&self.residual);
            factor.solve(&mut self.correction);
            for (x, c) in rhs.iter_mut().zip(&self.correction) {
                *x += c;
            }
        }
        Ok(())
    }
}

/// `r = b − A x` for the symmetric `A` stored as its upper triangle.
fn residual_of(upper: &CscMatrix<f64>, x: &[f64], b: &[f64], r: &mut [f64]) {
    r.copy_from_slice(b);
    for j in 0..upper.n {
        for p in upper.colptr[j]..upper.colptr[j + 1] {
            let (i, v) = (upper.rowval[p], upper.nzval[p]);
            r[i] -= v * x[j];
            if i != j {
                r[j] -= v * x[i];
            }
        }
    }
}
