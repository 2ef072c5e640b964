//! Sparse assembly and the linear solver (faer).
//!
//! The sparsity pattern is fixed per mesh: element couplings plus, for every
//! contact candidate node, its coupling with the counter surface's vertical
//! dof (contact acts through nodal constraints on existing dofs, so the
//! pattern does not change when nodes come into or out of contact). The
//! symbolic LU factorisation (faer, COLAMD ordering) is therefore computed
//! once; every Newton iteration refactorises numerically. LU rather than
//! Cholesky because the friction tangent is not symmetric.

use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};

/// Fixed sparsity pattern with value positions.
pub struct Pattern {
    /// Number of equations.
    pub n: usize,
    symbolic: SymbolicSparseColMat<usize>,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    lu: SymbolicLu<usize>,
}

/// Error of the linear solve.
#[derive(Debug, Clone)]
pub struct SingularMatrix(pub String);

impl Pattern {
    /// Build from the list of coupled equation pairs (row, col); duplicates allowed.
    pub fn new(n: usize, mut pairs: Vec<(usize, usize)>) -> Self {
        for i in 0..n {
            pairs.push((i, i));
        }
        // sort by (col, row)
        pairs.sort_unstable_by_key(|&(r, c)| (c, r));
        pairs.dedup();
        let mut col_ptr = vec![0usize; n + 1];
        let mut row_idx = Vec::with_capacity(pairs.len());
        for &(r, c) in &pairs {
            col_ptr[c + 1] += 1;
            row_idx.push(r);
        }
        for c in 0..n {
            col_ptr[c + 1] += col_ptr[c];
        }
        let symbolic =
            SymbolicSparseColMat::new_checked(n, n, col_ptr.clone(), None, row_idx.clone());
        let lu = SymbolicLu::try_new(symbolic.as_ref()).expect("symbolic LU");
        Pattern {
            n,
            symbolic,
            col_ptr,
            row_idx,
            lu,
        }
    }

    /// Number of stored entries.
    pub fn nnz(&self) -> usize {
        self.row_idx.len()
    }

    /// Position of entry (row, col) in the value array.
    pub fn position(&self, row: usize, col: usize) -> usize {
        let s = self.col_ptr[col];
        let e = self.col_ptr[col + 1];
        match self.row_idx[s..e].binary_search(&row) {
            Ok(p) => s + p,
            Err(_) => panic!("entry ({row}, {col}) not in the sparsity pattern"),
        }
    }

    /// Solve K x = b in place (numeric LU on the fixed symbolic factorisation).
    pub fn solve(&self, values: &[f64], b: &mut [f64]) -> Result<(), SingularMatrix> {
        let mat = SparseColMatRef::new(self.symbolic.as_ref(), values);
        let lu = Lu::try_new_with_symbolic(self.lu.clone(), mat)
            .map_err(|e| SingularMatrix(format!("{e:?}")))?;
        let rhs = faer::MatMut::from_column_major_slice_mut(b, self.n, 1);
        lu.solve_in_place(rhs);
        if b.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(SingularMatrix("non-finite solution".into()))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_small_unsymmetric_system() {
        // [4 1 0; 2 5 1; 0 1 3] x = [1 2 3]
        let pairs = vec![(0, 1), (1, 0), (1, 2), (2, 1)];
        let p = Pattern::new(3, pairs);
        let mut v = vec![0.0; p.nnz()];
        for &(r, c, x) in &[
            (0, 0, 4.0),
            (0, 1, 1.0),
            (1, 0, 2.0),
            (1, 1, 5.0),
            (1, 2, 1.0),
            (2, 1, 1.0),
            (2, 2, 3.0),
        ] {
            v[p.position(r, c)] += x;
        }
        let mut b = vec![1.0, 2.0, 3.0];
        p.solve(&v, &mut b).unwrap();
        let r0 = 4.0 * b[0] + b[1] - 1.0;
        let r1 = 2.0 * b[0] + 5.0 * b[1] + b[2] - 2.0;
        let r2 = b[1] + 3.0 * b[2] - 3.0;
        assert!(r0.abs() + r1.abs() + r2.abs() < 1e-12);
    }
}
