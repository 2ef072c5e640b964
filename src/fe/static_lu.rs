//! Sparse LU with a static pivot order for the structurally symmetric FE
//! tangent.
//!
//! The tangent of the block models is structurally symmetric (element
//! couplings are symmetric, and every contact coupling is entered both ways,
//! see [`super::topology`]) and numerically close to symmetric: friction
//! makes it unsymmetric, but its diagonal stays the largest entry of its
//! column in practice. For such matrices the fill-reducing order of
//! A + Aᵀ (approximate minimum degree, faer's `amd`) with the diagonal as
//! pivot gives factors with the structure of the Cholesky factor of
//! A + Aᵀ, known before any value is, and about a fifth of the flops of
//! faer's general sparse LU (COLAMD column order, partial pivoting,
//! structure found during the numeric phase), which is written for
//! matrices without that structure. No crate in use offers a static-pivot
//! LU on a symmetric structure, so it is written here (≈150 lines):
//!
//! * symbolic: elimination tree (Liu's algorithm) and the row structures of
//!   L by the tree's reach (as in Davis, *Direct Methods for Sparse Linear
//!   Systems*, 2006, §4.1-4.2), done once per topology;
//! * numeric: an up-looking A = L U, row k of L and column k of U from the
//!   already-factored rows (Davis' up-looking LDLᵀ, applied to the two
//!   triangles separately), L unit lower triangular;
//! * a pivot smaller than `PIVOT_TOL` times the largest entry of its row and
//!   column in A is refused ([`StaticLuError`]); the caller then falls back
//!   to faer's partial-pivoting LU for that matrix, so a bad pivot costs
//!   time, never accuracy.

/// A pivot |U_kk| below this fraction of the largest |A| entry in row and
/// column k is refused (the matrix then goes to the pivoting LU).
pub const PIVOT_TOL: f64 = 1e-10;

/// A refused pivot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticLuError {
    /// Pivot position (in the permuted order).
    pub k: usize,
    /// Its value.
    pub pivot: f64,
}

/// Symbolic factorisation: the permutation, the structure of L (column by
/// column) and the value positions of A in the permuted order.
#[derive(Debug, Clone)]
pub struct StaticLu {
    n: usize,
    /// perm[k] = original index of permuted index k.
    perm: Vec<usize>,
    /// Row structure of L: for row k, the columns j < k with L_kj ≠ 0,
    /// ascending (rows_ptr / rows_idx, CSR).
    rows_ptr: Vec<usize>,
    rows_idx: Vec<usize>,
    /// Column structure of L (= row structure of U): for column j, the rows
    /// i > j, ascending (cols_ptr / cols_idx, CSC).
    cols_ptr: Vec<usize>,
    cols_idx: Vec<usize>,
    /// For permuted column k: (permuted row i ≤ k, value position of A(i,k),
    /// value position of A(k,i)) of the entries on and above the diagonal.
    upper: Vec<Vec<(usize, usize, usize)>>,
}

/// Numeric factors of one matrix, reused from matrix to matrix.
#[derive(Debug, Clone, Default)]
pub struct StaticFactors {
    /// L values, aligned with `cols_idx`.
    l: Vec<f64>,
    /// U values above the diagonal, aligned with `cols_idx` (U_ji at the
    /// slot of L_ij).
    u: Vec<f64>,
    /// Diagonal of U.
    d: Vec<f64>,
    /// Dense work vectors (row and column of the current step).
    wr: Vec<f64>,
    wc: Vec<f64>,
    /// Fill pointer per column.
    next: Vec<usize>,
}

impl StaticLu {
    /// Symbolic factorisation of the structurally symmetric CSC pattern
    /// (`col_ptr`, sorted `row_idx`, every diagonal entry present) under
    /// the permutation `perm` (permuted k -> original index; `inv` its
    /// inverse). Returns None if the pattern is not structurally symmetric.
    pub fn new(
        col_ptr: &[usize],
        row_idx: &[usize],
        perm: &[usize],
        inv: &[usize],
    ) -> Option<Self> {
        let n = col_ptr.len() - 1;
        // Position of (r, c) in the CSC values.
        let find = |r: usize, c: usize| -> Option<usize> {
            let s = col_ptr[c];
            row_idx[s..col_ptr[c + 1]]
                .binary_search(&r)
                .ok()
                .map(|p| s + p)
        };
        // Upper entries of each permuted column with both value positions.
        let mut upper = vec![Vec::new(); n];
        for (k, up) in upper.iter_mut().enumerate() {
            let c = perm[k];
            for p in col_ptr[c]..col_ptr[c + 1] {
                let i = inv[row_idx[p]];
                // Every entry needs its transpose (structural symmetry).
                let t = find(c, row_idx[p])?;
                if i <= k {
                    up.push((i, p, t));
                }
            }
            up.sort_unstable();
        }
        // Elimination tree of the permuted matrix (Liu, with path compression).
        const NONE: usize = usize::MAX;
        let mut parent = vec![NONE; n];
        let mut ancestor = vec![NONE; n];
        for (k, up) in upper.iter().enumerate() {
            for &(i, _, _) in up {
                let mut j = i;
                while j != NONE && j < k {
                    let next = ancestor[j];
                    ancestor[j] = k;
                    if next == NONE {
                        parent[j] = k;
                    }
                    j = next;
                }
            }
        }
        // Row structure of L by the reach of each row's entries in the tree.
        let mut mark = vec![NONE; n];
        let mut rows_ptr = vec![0usize; n + 1];
        let mut rows_idx = Vec::new();
        let mut stack = Vec::new();
        for k in 0..n {
            mark[k] = k;
            let start = rows_idx.len();
            for &(i, _, _) in &upper[k] {
                let mut j = i;
                while mark[j] != k {
                    stack.push(j);
                    mark[j] = k;
                    j = parent[j];
                }
            }
            rows_idx.append(&mut stack);
            rows_idx[start..].sort_unstable();
            rows_ptr[k + 1] = rows_idx.len();
        }
        // Transpose: column structure of L.
        let mut cols_ptr = vec![0usize; n + 1];
        for &j in &rows_idx {
            cols_ptr[j + 1] += 1;
        }
        for j in 0..n {
            cols_ptr[j + 1] += cols_ptr[j];
        }
        let mut fill = cols_ptr.clone();
        let mut cols_idx = vec![0usize; rows_idx.len()];
        for k in 0..n {
            for &j in &rows_idx[rows_ptr[k]..rows_ptr[k + 1]] {
                cols_idx[fill[j]] = k;
                fill[j] += 1;
            }
        }
        Some(StaticLu {
            n,
            perm: perm.to_vec(),
            rows_ptr,
            rows_idx,
            cols_ptr,
            cols_idx,
            upper,
        })
    }

    /// Entries of L below the diagonal (equal to those of U above it).
    pub fn factor_nnz(&self) -> usize {
        self.cols_idx.len()
    }

    /// Multiply-adds of one numeric factorisation.
    pub fn flops(&self) -> usize {
        (0..self.n)
            .map(|j| {
                let c = self.cols_ptr[j + 1] - self.cols_ptr[j];
                c + c * c
            })
            .sum()
    }

    /// Empty factors sized for this structure.
    pub fn factors(&self) -> StaticFactors {
        let nnz = self.cols_idx.len();
        StaticFactors {
            l: vec![0.0; nnz],
            u: vec![0.0; nnz],
            d: vec![0.0; self.n],
            wr: vec![0.0; self.n],
            wc: vec![0.0; self.n],
            next: vec![0; self.n],
        }
    }

    /// Numeric factorisation of the matrix with CSC values `values` (on the
    /// pattern given to [`StaticLu::new`]) into `f`.
    pub fn factorize(&self, values: &[f64], f: &mut StaticFactors) -> Result<(), StaticLuError> {
        let StaticFactors {
            l,
            u,
            d,
            wr,
            wc,
            next,
        } = f;
        next.copy_from_slice(&self.cols_ptr[..self.n]);
        for k in 0..self.n {
            // Scatter row k (left of the diagonal) and column k (above it).
            let mut scale: f64 = 0.0;
            let mut akk = 0.0;
            for &(i, pc, pr) in &self.upper[k] {
                scale = scale.max(values[pc].abs()).max(values[pr].abs());
                if i == k {
                    akk = values[pc];
                } else {
                    wc[i] = values[pc];
                    wr[i] = values[pr];
                }
            }
            // Up-looking: for each j in the row structure (ascending, a
            // topological order of the tree), finalise L_kj and U_jk and
            // update the later entries of the row and column.
            let mut dk = akk;
            for &j in &self.rows_idx[self.rows_ptr[k]..self.rows_ptr[k + 1]] {
                let ukj = wc[j];
                let lkj = wr[j] / d[j];
                wc[j] = 0.0;
                wr[j] = 0.0;
                let (s, e) = (self.cols_ptr[j], next[j]);
                for p in s..e {
                    let i = self.cols_idx[p];
                    wr[i] -= lkj * u[p];
                    wc[i] -= l[p] * ukj;
                }
                dk -= lkj * ukj;
                l[e] = lkj;
                u[e] = ukj;
                next[j] = e + 1;
            }
            if dk.is_nan() || dk.abs() <= PIVOT_TOL * scale {
                // Leave the work vectors clean for the next factorisation.
                wr.iter_mut().for_each(|v| *v = 0.0);
                wc.iter_mut().for_each(|v| *v = 0.0);
                return Err(StaticLuError { k, pivot: dk });
            }
            d[k] = dk;
        }
        Ok(())
    }

    /// Solve A x = b in place with the factors `f`; `work` has length n.
    pub fn solve(&self, f: &StaticFactors, b: &mut [f64], work: &mut [f64]) {
        let y = work;
        for (k, yk) in y.iter_mut().enumerate() {
            *yk = b[self.perm[k]];
        }
        // L y = P b (unit lower, column oriented).
        for j in 0..self.n {
            let yj = y[j];
            if yj != 0.0 {
                for p in self.cols_ptr[j]..self.cols_ptr[j + 1] {
                    y[self.cols_idx[p]] -= f.l[p] * yj;
                }
            }
        }
        // U x = y (row oriented: U_ji stored at the slots of column j).
        for j in (0..self.n).rev() {
            let mut s = y[j];
            for p in self.cols_ptr[j]..self.cols_ptr[j + 1] {
                s -= f.u[p] * y[self.cols_idx[p]];
            }
            y[j] = s / f.d[j];
        }
        for (k, yk) in y.iter().enumerate() {
            b[self.perm[k]] = *yk;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    /// A random structurally symmetric, unsymmetric matrix with a dominant
    /// diagonal on a 2D grid pattern (5-point stencil plus one dense row and
    /// column, like the counter surface's equation).
    fn grid_matrix(
        nx: usize,
        ny: usize,
        rng: &mut Rng,
    ) -> (usize, Vec<usize>, Vec<usize>, Vec<f64>) {
        let n = nx * ny + 1;
        let mut pairs = Vec::new();
        for x in 0..nx {
            for y in 0..ny {
                let a = x * ny + y;
                pairs.push((a, a));
                if x + 1 < nx {
                    pairs.push((a, a + ny));
                    pairs.push((a + ny, a));
                }
                if y + 1 < ny {
                    pairs.push((a, a + 1));
                    pairs.push((a + 1, a));
                }
                if y == 0 {
                    pairs.push((a, n - 1));
                    pairs.push((n - 1, a));
                }
            }
        }
        pairs.push((n - 1, n - 1));
        pairs.sort_unstable_by_key(|&(r, c)| (c, r));
        pairs.dedup();
        let mut col_ptr = vec![0; n + 1];
        let mut row_idx = Vec::new();
        let mut values = Vec::new();
        for &(r, c) in &pairs {
            col_ptr[c + 1] += 1;
            row_idx.push(r);
            values.push(if r == c {
                8.0 + rng.uniform()
            } else {
                rng.uniform() - 0.5
            });
        }
        for c in 0..n {
            col_ptr[c + 1] += col_ptr[c];
        }
        (n, col_ptr, row_idx, values)
    }

    fn matvec(n: usize, col_ptr: &[usize], row_idx: &[usize], v: &[f64], x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; n];
        for c in 0..n {
            for p in col_ptr[c]..col_ptr[c + 1] {
                y[row_idx[p]] += v[p] * x[c];
            }
        }
        y
    }

    #[test]
    fn solves_unsymmetric_grid_systems_to_round_off() {
        let mut rng = Rng::new(7);
        for (nx, ny) in [(1, 1), (3, 2), (12, 5), (30, 9)] {
            let (n, cp, ri, v) = grid_matrix(nx, ny, &mut rng);
            // A scrambled permutation: the factorisation must not depend on
            // the order being a good one.
            let mut perm: Vec<usize> = (0..n).collect();
            for i in (1..n).rev() {
                perm.swap(i, rng.below(i + 1));
            }
            let mut inv = vec![0; n];
            for (k, &p) in perm.iter().enumerate() {
                inv[p] = k;
            }
            let lu = StaticLu::new(&cp, &ri, &perm, &inv).expect("symmetric pattern");
            let mut f = lu.factors();
            lu.factorize(&v, &mut f).unwrap();
            let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
            let mut b = matvec(n, &cp, &ri, &v, &x);
            let mut work = vec![0.0; n];
            lu.solve(&f, &mut b, &mut work);
            let err = b
                .iter()
                .zip(&x)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(err < 1e-12, "{nx}x{ny}: max error {err:e}");
            // Refactorising other values into the same factors.
            let v2: Vec<f64> = v.iter().map(|a| a * 1.5).collect();
            lu.factorize(&v2, &mut f).unwrap();
            let mut b = matvec(n, &cp, &ri, &v2, &x);
            lu.solve(&f, &mut b, &mut work);
            let err = b
                .iter()
                .zip(&x)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(err < 1e-12, "{nx}x{ny} refactorised: max error {err:e}");
        }
    }

    #[test]
    fn refuses_a_zero_pivot() {
        // [0 1; 1 0] is regular but needs pivoting.
        let cp = vec![0, 2, 4];
        let ri = vec![0, 1, 0, 1];
        let v = vec![0.0, 1.0, 1.0, 0.0];
        let lu = StaticLu::new(&cp, &ri, &[0, 1], &[0, 1]).unwrap();
        let mut f = lu.factors();
        let e = lu.factorize(&v, &mut f).unwrap_err();
        assert_eq!(e.k, 0);
    }

    #[test]
    fn rejects_an_unsymmetric_pattern() {
        // (1, 0) present, (0, 1) absent.
        let cp = vec![0, 2, 3];
        let ri = vec![0, 1, 1];
        assert!(StaticLu::new(&cp, &ri, &[0, 1], &[0, 1]).is_none());
    }
}
