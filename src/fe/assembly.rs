//! Sparse assembly and the linear solver (faer).
//!
//! The sparsity pattern is fixed per mesh: element couplings plus, for every
//! contact candidate node, its coupling with the counter surface's vertical
//! dof (contact acts through nodal constraints on existing dofs, so the
//! pattern does not change when nodes come into or out of contact). The
//! symbolic LU factorisation (faer, COLAMD ordering) is therefore computed
//! once; every Newton iteration refactorises numerically into a
//! [`LuWorkspace`] that is allocated once per run, so the Newton loop does
//! not allocate. LU rather than Cholesky because the friction tangent is not
//! symmetric.
//!
//! **Two factorisations.** The default is [`StaticLu`]: approximate
//! minimum degree order of A + Aᵀ with diagonal pivots, its structure fixed
//! at [`Pattern::new`] (see [`super::static_lu`] for why). A matrix whose
//! diagonal pivot is refused goes to faer's sparse LU (COLAMD, partial
//! pivoting, supernodal) in the same call, so the answer never depends on
//! the choice, only the time does; [`LuWorkspace::fallbacks`] counts them.

use super::static_lu::{StaticFactors, StaticLu};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::sparse::linalg::amd;
use faer::sparse::linalg::lu::{factorize_symbolic_lu, LuSymbolicParams, NumericLu, SymbolicLu};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, Par};

/// Fixed sparsity pattern with value positions.
pub struct Pattern {
    /// Number of equations.
    pub n: usize,
    symbolic: SymbolicSparseColMat<usize>,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    lu: SymbolicLu<usize>,
    /// Static-pivot LU on the AMD order (None if the pattern is not
    /// structurally symmetric).
    fast: Option<StaticLu>,
}

/// Numeric LU factor and scratch memory, reused over the Newton iterations
/// of a run (made by [`Pattern::workspace`]).
pub struct LuWorkspace {
    numeric: NumericLu<usize, f64>,
    mem: MemBuffer,
    fast: Option<StaticFactors>,
    work: Vec<f64>,
    fallbacks: usize,
}

impl LuWorkspace {
    /// Factorisations that went to the pivoting LU because a static pivot
    /// was refused.
    pub fn fallbacks(&self) -> usize {
        self.fallbacks
    }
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
        let lu = factorize_symbolic_lu(
            symbolic.as_ref(),
            LuSymbolicParams {
                supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
                ..Default::default()
            },
        )
        .expect("symbolic LU");
        let fast = {
            let mut fwd = vec![0usize; n];
            let mut inv = vec![0usize; n];
            let mut mem = MemBuffer::new(amd::order_scratch::<usize>(n, row_idx.len()));
            amd::order(
                &mut fwd,
                &mut inv,
                symbolic.as_ref(),
                amd::Control::default(),
                MemStack::new(&mut mem),
            )
            .expect("AMD ordering");
            StaticLu::new(&col_ptr, &row_idx, &fwd, &inv)
        };
        Pattern {
            n,
            symbolic,
            col_ptr,
            row_idx,
            lu,
            fast,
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

    /// A factor and scratch memory for [`Pattern::solve_with`]: with
    /// `static_pivots` the static-pivot LU is tried first, otherwise faer's
    /// pivoting LU is used alone.
    pub fn workspace(&self, static_pivots: bool) -> LuWorkspace {
        let req = StackReq::any_of(&[
            self.lu
                .factorize_numeric_lu_scratch::<f64>(Par::Seq, Default::default()),
            self.lu.solve_in_place_scratch::<f64>(1, Par::Seq),
        ]);
        LuWorkspace {
            numeric: NumericLu::new(),
            mem: MemBuffer::new(req),
            fast: self
                .fast
                .as_ref()
                .filter(|_| static_pivots)
                .map(|f| f.factors()),
            work: vec![0.0; self.n],
            fallbacks: 0,
        }
    }

    /// Solve K x = b in place (numeric LU on the fixed symbolic
    /// factorisation), allocating a workspace for this one solve.
    pub fn solve(&self, values: &[f64], b: &mut [f64]) -> Result<(), SingularMatrix> {
        self.solve_with(&mut self.workspace(true), values, b)
    }

    /// Solve K x = b in place, factorising into `ws`.
    pub fn solve_with(
        &self,
        ws: &mut LuWorkspace,
        values: &[f64],
        b: &mut [f64],
    ) -> Result<(), SingularMatrix> {
        let mat = SparseColMatRef::new(self.symbolic.as_ref(), values);
        if let (Some(fast), Some(f)) = (&self.fast, ws.fast.as_mut()) {
            if fast.factorize(values, f).is_ok() {
                fast.solve(f, b, &mut ws.work);
                return finite(b);
            }
            ws.fallbacks += 1;
        }
        let stack = MemStack::new(&mut ws.mem);
        let lu = self
            .lu
            .factorize_numeric_lu(&mut ws.numeric, mat, Par::Seq, stack, Default::default())
            .map_err(|e| SingularMatrix(format!("{e:?}")))?;
        let rhs = faer::MatMut::from_column_major_slice_mut(b, self.n, 1);
        lu.solve_in_place_with_conj(Conj::No, rhs, Par::Seq, MemStack::new(&mut ws.mem));
        finite(b)
    }

    /// Entries of the static factor L (and U) below (above) the diagonal,
    /// and multiply-adds per factorisation; None without the static LU.
    pub fn static_factor_size(&self) -> Option<(usize, usize)> {
        self.fast.as_ref().map(|f| (f.factor_nnz(), f.flops()))
    }
}

/// A solution with a non-finite entry is a singular matrix.
fn finite(b: &[f64]) -> Result<(), SingularMatrix> {
    if b.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(SingularMatrix("non-finite solution".into()))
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
