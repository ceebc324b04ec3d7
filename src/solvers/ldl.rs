//! The numeric `L D Lᵀ` factorisation and the solves of [`super::kkt::KktFactorization`], on a
//! symbolic structure computed once per sparsity pattern.
//!
//! An interior-point method factors matrices of one pattern dozens of times (once or twice per
//! iteration). The symbolic work, the elimination order and the pattern of `L`, is done once
//! ([`Ldl::analyse`] finds the pattern); what each numeric factorisation does is
//! then fixed too, and is laid out here as a schedule: for each column `j` of `L`, the columns
//! `k < j` with `L_jk ≠ 0` and where `L_jk` is stored. The factorisation is left-looking: column
//! `j` of the permuted matrix is scattered into a dense work vector, the columns of its row
//! pattern are subtracted (`x −= L_{:,k} L_jk d_k` below row `j`), and the result is gathered
//! into `L_{:,j}` and `d_j`. No elimination tree is walked per factorisation, unlike QDLDL's
//! up-looking numeric phase: on box_conveyor's Newton systems (n = 1306, 8171 nonzeros in `L`)
//! a factorisation with its pivot check takes 0.71 M instructions against QDLDL's 1.44 M
//! (callgrind; BENCHMARKS.md §13, §16: 0.89 M with bounds-checked loops). The size of what
//! each pivot's elimination cancelled, `|a_jj| + Σ_k L_jk² |d_k|`, falls out of the same updates: it decides whether a pivot was
//! lost to cancellation (see [`super::kkt`]).

/// The factors of one pattern, refilled by [`Ldl::factor`].
pub(crate) struct Ldl {
    n: usize,
    /// The elimination order: position `i` of the factors is row `perm[i]` of the matrix.
    perm: Vec<usize>,
    /// The lower triangle of the permuted matrix by columns (rows ≥ the column, diagonal
    /// included).
    a_colptr: Vec<usize>,
    a_rowval: Vec<usize>,
    a_values: Vec<f64>,
    /// For each entry of the input's upper triangle (its CSC slot), its place in `a_values`.
    a_slot: Vec<usize>,
    /// `L` below the diagonal by columns, rows increasing within a column.
    l_colptr: Vec<usize>,
    l_rowval: Vec<usize>,
    l_values: Vec<f64>,
    /// The row pattern of `L`: for row `j`, from `row_ptr[j]` to `row_ptr[j + 1]`, the
    /// columns `k` with `L_jk ≠ 0` (increasing) and where `L_jk` is stored in `l_values`.
    row_ptr: Vec<usize>,
    row_col: Vec<usize>,
    row_pos: Vec<usize>,
    d: Vec<f64>,
    work: Vec<f64>,
}

/// A pivot lost to cancellation or zero: the matrix counts as singular.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SingularPivot;

/// No parent or ancestor yet (a root of the elimination forest so far).
const NONE: usize = usize::MAX;

impl Ldl {
    /// The symbolic analysis of the matrix whose upper triangle has the CSC pattern
    /// `(colptr, rowval)` (every diagonal entry present), eliminated in the order `perm`
    /// (position `i` is row `perm[i]`): the pattern of `L` and the factorisation's schedule.
    ///
    /// The pattern is the one of the logical factorisation (no numerical cancellation):
    /// row `j` of `L` holds the columns of the row subtree of `j` in the elimination tree, the
    /// nodes met on the tree paths from the columns of row `j` of the permuted lower triangle
    /// up to `j` (Liu 1986; Davis, *Direct Methods for Sparse Linear Systems*, §4.2). Written
    /// here because it is a few loops over the arrays the schedule needs anyway, where QDLDL's
    /// logical factorisation, used before, permutes and copies the matrix, keeps its own
    /// factor arrays and runs its up-looking loop once, all to be copied again: on two_robots
    /// B's Newton systems (n = 3522, 23 499 nonzeros in `L`) the analysis after AMD's order
    /// took 1.2 ms per round that way and 0.9 ms this way, most of it the first writes to its
    /// fresh arrays (BENCHMARKS.md §23).
    pub fn analyse((colptr, rowval): (&[usize], &[usize]), perm: Vec<usize>) -> Self {
        let n = perm.len();
        let mut position = vec![0; n];
        for (i, &row) in perm.iter().enumerate() {
            position[row] = i;
        }
        // Each upper entry (r, c) is the entry (max, min) of the permuted lower triangle.
        let permuted = |slot: usize, c: usize| {
            let (a, b) = (position[rowval[slot]], position[c]);
            (a.max(b), a.min(b))
        };
        // The permuted lower triangle by columns (for the numeric scatter) and by rows (row
        // `r`: the columns `c < r` of its entries, increasing, for the elimination tree).
        let (mut a_colptr, mut a_rowptr) = (vec![0usize; n + 1], vec![0usize; n + 1]);
        for c in 0..n {
            for slot in colptr[c]..colptr[c + 1] {
                let (row, col) = permuted(slot, c);
                a_colptr[col + 1] += 1;
                if row != col {
                    a_rowptr[row + 1] += 1;
                }
            }
        }
        for j in 0..n {
            a_colptr[j + 1] += a_colptr[j];
            a_rowptr[j + 1] += a_rowptr[j];
        }
        let nnz = a_colptr[n];
        let (mut a_rowval, mut a_slot) = (vec![0; nnz], vec![0; nnz]);
        let mut a_colind = vec![0; a_rowptr[n]];
        let (mut next_col, mut next_row) = (a_colptr.clone(), a_rowptr.clone());
        for c in 0..n {
            let slots = colptr[c]..colptr[c + 1];
            for (slot, place) in slots.clone().zip(&mut a_slot[slots]) {
                let (row, col) = permuted(slot, c);
                a_rowval[next_col[col]] = row;
                *place = next_col[col];
                next_col[col] += 1;
                if row != col {
                    a_colind[next_row[row]] = col;
                    next_row[row] += 1;
                }
            }
        }
        // The elimination tree (Liu's algorithm with path compression).
        let (mut parent, mut ancestor) = (vec![NONE; n], vec![NONE; n]);
        for k in 0..n {
            for &i in &a_colind[a_rowptr[k]..a_rowptr[k + 1]] {
                let mut r = i;
                while ancestor[r] != NONE && ancestor[r] != k {
                    let up = ancestor[r];
                    ancestor[r] = k;
                    r = up;
                }
                if ancestor[r] == NONE {
                    ancestor[r] = k;
                    parent[r] = k;
                }
            }
        }
        // The row patterns of L (each row's columns increasing, the order in which the
        // numeric factorisation subtracts them) and the column counts.
        let (mut row_ptr, mut row_col) = (Vec::with_capacity(n + 1), Vec::new());
        row_ptr.push(0);
        let mut mark = vec![NONE; n];
        let mut l_colptr = vec![0usize; n + 1];
        for k in 0..n {
            mark[k] = k;
            let start = row_col.len();
            for &i in &a_colind[a_rowptr[k]..a_rowptr[k + 1]] {
                let mut j = i;
                while mark[j] != k {
                    mark[j] = k;
                    row_col.push(j);
                    l_colptr[j + 1] += 1;
                    j = parent[j];
                }
            }
            row_col[start..].sort_unstable();
            row_ptr.push(row_col.len());
        }
        for j in 0..n {
            l_colptr[j + 1] += l_colptr[j];
        }
        // The columns of L (rows increasing: the rows are visited in order) and where each
        // row-pattern entry is stored.
        let nnz_l = row_col.len();
        let (mut l_rowval, mut row_pos) = (vec![0; nnz_l], vec![0; nnz_l]);
        let mut next = l_colptr.clone();
        for k in 0..n {
            for q in row_ptr[k]..row_ptr[k + 1] {
                let j = row_col[q];
                l_rowval[next[j]] = k;
                row_pos[q] = next[j];
                next[j] += 1;
            }
        }
        let ldl = Self {
            n,
            perm,
            a_colptr,
            a_rowval,
            a_values: vec![0.0; nnz],
            a_slot,
            l_colptr,
            l_rowval,
            l_values: vec![0.0; nnz_l],
            row_ptr,
            row_col,
            row_pos,
            d: vec![0.0; n],
            work: vec![0.0; n],
        };
        ldl.check();
        ldl
    }

    /// Checks what the unchecked loops of [`Ldl::factor`] rely on: `L`'s columns are nested
    /// ranges of its arrays with every row below `n` and below the diagonal, and each entry
    /// of the row pattern names a column `k < j` and a place inside that column. The
    /// structure comes from [`Ldl::analyse`]; a failure is a bug there, not bad input.
    fn check(&self) {
        let n = self.n;
        let (colptr, rowval) = (&self.l_colptr, &self.l_rowval);
        assert!(colptr.len() == n + 1 && colptr[n] == rowval.len());
        assert_eq!(self.l_values.len(), rowval.len());
        assert!(self.d.len() == n && self.work.len() == n);
        for k in 0..n {
            assert!(colptr[k] <= colptr[k + 1]);
            assert!(rowval[colptr[k]..colptr[k + 1]]
                .iter()
                .all(|&r| r > k && r < n));
        }
        let row_ptr = &self.row_ptr;
        assert!(row_ptr.len() == n + 1 && row_ptr[n] == self.row_col.len());
        assert_eq!(self.row_pos.len(), self.row_col.len());
        for j in 0..n {
            assert!(row_ptr[j] <= row_ptr[j + 1]);
            for q in row_ptr[j]..row_ptr[j + 1] {
                let (k, p) = (self.row_col[q], self.row_pos[q]);
                assert!(k < j && colptr[k] <= p && p < colptr[k + 1] && rowval[p] == j);
            }
        }
    }

    /// Nonzeros of `L` below the diagonal.
    pub fn nonzeros(&self) -> usize {
        self.l_rowval.len()
    }

    /// Factors the matrix whose upper-triangle values (one per CSC slot of the pattern) are
    /// `upper`; returns the number of positive pivots. A pivot `d_j` with
    /// `|d_j| ≤ singular · (|a_jj| + Σ_k L_jk² |d_k|)` (zero, NaN, or lost in cancellation) is
    /// [`SingularPivot`].
    pub fn factor(&mut self, upper: &[f64], singular: f64) -> Result<usize, SingularPivot> {
        let Self {
            n,
            a_colptr,
            a_rowval,
            a_values,
            a_slot,
            l_colptr,
            l_rowval,
            l_values,
            row_ptr,
            row_col,
            row_pos,
            d,
            work,
            ..
        } = self;
        assert_eq!(
            upper.len(),
            a_slot.len(),
            "one value per entry of the pattern"
        );
        for (&slot, &v) in a_slot.iter().zip(upper) {
            a_values[slot] = v;
        }
        let mut positive = 0;
        for j in 0..*n {
            let column = a_colptr[j]..a_colptr[j + 1];
            for (&r, &v) in a_rowval[column.clone()].iter().zip(&a_values[column]) {
                work[r] = v;
            }
            // SAFETY: `new` checked the schedule once (`Ldl::check`): every row index of `L`
            // is below `n` (the length of `work` and `d`), every `row_col` entry is a column
            // below `n`, every `row_pos` entry lies inside the column `row_col` names, and
            // `l_colptr` is nondecreasing with `l_colptr[n] == l_values.len()`. So every
            // index below is in bounds. The checked form of this loop spent about two thirds
            // of a factorisation in bounds checks and slice set-up (L averages 6 entries per
            // column: the per-entry overhead dominated; BENCHMARKS.md §16).
            let (d_j, cancelled) = unsafe {
                let mut d_j = *work.get_unchecked(j);
                let mut cancelled = d_j.abs();
                for q in row_ptr[j]..row_ptr[j + 1] {
                    let k = *row_col.get_unchecked(q);
                    let p = *row_pos.get_unchecked(q);
                    let l_jk = *l_values.get_unchecked(p);
                    let t = l_jk * *d.get_unchecked(k);
                    d_j -= l_jk * t;
                    cancelled += (l_jk * t).abs();
                    for e in p + 1..*l_colptr.get_unchecked(k + 1) {
                        let r = *l_rowval.get_unchecked(e);
                        *work.get_unchecked_mut(r) -= *l_values.get_unchecked(e) * t;
                    }
                }
                (d_j, cancelled)
            };
            work[j] = 0.0;
            let column = l_colptr[j]..l_colptr[j + 1];
            if d_j.is_nan() || d_j.abs() <= singular * cancelled {
                for &r in &l_rowval[column] {
                    work[r] = 0.0;
                }
                return Err(SingularPivot);
            }
            d[j] = d_j;
            if d_j > 0.0 {
                positive += 1;
            }
            let inverse = 1.0 / d_j;
            for (&r, l) in l_rowval[column.clone()].iter().zip(&mut l_values[column]) {
                *l = work[r] * inverse;
                work[r] = 0.0;
            }
        }
        Ok(positive)
    }

    /// Solves `A x = b` in place (`b` on entry, `x` on exit) with the last factorisation.
    pub fn solve(&mut self, b: &mut [f64]) {
        let Self {
            perm,
            l_colptr,
            l_rowval,
            l_values,
            d,
            work: x,
            ..
        } = self;
        for (x_i, &row) in x.iter_mut().zip(perm.iter()) {
            *x_i = b[row];
        }
        let n = x.len();
        // SAFETY: as in `factor`, `check` established that `l_colptr` (length n + 1) bounds
        // every column inside `l_rowval` and `l_values` and that every row index is below
        // `n = x.len()`.
        unsafe {
            for j in 0..n {
                let x_j = *x.get_unchecked(j);
                if x_j != 0.0 {
                    for e in *l_colptr.get_unchecked(j)..*l_colptr.get_unchecked(j + 1) {
                        let r = *l_rowval.get_unchecked(e);
                        *x.get_unchecked_mut(r) -= *l_values.get_unchecked(e) * x_j;
                    }
                }
            }
            for (x_j, d_j) in x.iter_mut().zip(d.iter()) {
                *x_j /= d_j;
            }
            for j in (0..n).rev() {
                let mut x_j = *x.get_unchecked(j);
                for e in *l_colptr.get_unchecked(j)..*l_colptr.get_unchecked(j + 1) {
                    x_j -=
                        *l_values.get_unchecked(e) * *x.get_unchecked(*l_rowval.get_unchecked(e));
                }
                *x.get_unchecked_mut(j) = x_j;
            }
        }
        for (x_i, &row) in x.iter_mut().zip(perm.iter()) {
            b[row] = *x_i;
            *x_i = 0.0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Ldl;
    use clarabel::algebra::CscMatrix;
    use clarabel::qdldl::{QDLDLFactorisation, QDLDLSettingsBuilder};

    /// A reproducible xorshift stream.
    fn next(state: &mut u64) -> u64 {
        *state ^= *state << 13;
        *state ^= *state >> 7;
        *state ^= *state << 17;
        *state
    }

    /// The pattern of `L` from the elimination tree is QDLDL's logical factorisation's, entry
    /// for entry and in the same order within each column, on random symmetric patterns
    /// (banded stage-like couplings and long-range entries) in random orders; and a
    /// factorisation on it solves the system.
    #[test]
    fn the_symbolic_pattern_is_the_logical_factorisations() {
        let mut state = 0x2013_u64;
        for case in 0..60 {
            let n = 5 + (next(&mut state) % 120) as usize;
            // The upper triangle by columns, every diagonal present, rows increasing.
            let mut columns: Vec<Vec<usize>> = (0..n).map(|j| vec![j]).collect();
            for (j, column) in columns.iter_mut().enumerate() {
                for i in j.saturating_sub(4)..j {
                    if next(&mut state) % 3 == 0 {
                        column.push(i);
                    }
                }
                if next(&mut state) % 4 == 0 {
                    column.push((next(&mut state) % (j as u64 + 1)) as usize);
                }
                column.sort_unstable();
                column.dedup();
            }
            let mut colptr = vec![0];
            let mut rowval = Vec::new();
            for column in &columns {
                rowval.extend_from_slice(column);
                colptr.push(rowval.len());
            }
            // A random order (Fisher–Yates).
            let mut perm: Vec<usize> = (0..n).collect();
            for k in (1..n).rev() {
                perm.swap(k, (next(&mut state) % (k as u64 + 1)) as usize);
            }
            let ldl = Ldl::analyse((&colptr, &rowval), perm.clone());
            // Diagonally dominant values: QDLDL factors them without a zero pivot.
            let mut values = vec![0.0; rowval.len()];
            for j in 0..n {
                for p in colptr[j]..colptr[j + 1] {
                    values[p] = if rowval[p] == j { 4.0 * n as f64 } else { -1.0 };
                }
            }
            let matrix = CscMatrix::new(n, n, colptr.clone(), rowval.clone(), values.clone());
            let logical = QDLDLSettingsBuilder::default()
                .perm(perm)
                .logical(true)
                .build()
                .unwrap();
            let reference = QDLDLFactorisation::new(&matrix, Some(logical)).unwrap();
            assert_eq!(
                ldl.l_colptr, reference.L.colptr,
                "case {case}: column counts"
            );
            assert_eq!(ldl.l_rowval, reference.L.rowval, "case {case}: rows");
            let mut ldl = ldl;
            assert_eq!(ldl.factor(&values, 1e-15), Ok(n), "case {case}");
            let b: Vec<f64> = (0..n).map(|i| 1.0 + i as f64).collect();
            let mut x = b.clone();
            ldl.solve(&mut x);
            // the residual of the symmetric matrix from its upper triangle
            let mut r = b.clone();
            for j in 0..n {
                for p in colptr[j]..colptr[j + 1] {
                    let i = rowval[p];
                    r[i] -= values[p] * x[j];
                    if i != j {
                        r[j] -= values[p] * x[i];
                    }
                }
            }
            let norm = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!(
                norm < 1e-12 * n as f64 * 4.0,
                "case {case}: residual {norm}"
            );
        }
    }
}
