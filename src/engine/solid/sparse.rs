//! Sparse Cholesky LLᵀ of the continuum pole's tangent: faer's **supernodal** factorisation with an **AMD**
//! fill-reducing ordering (`faer::sparse::linalg::cholesky::factorize_symbolic_cholesky`, forced supernodal).
//! Symbolic analysis (ordering, elimination tree, supernodes) once in [`SolidLlt::new`]; each Newton iteration
//! only refactorises the values ([`SolidLlt::factorize`]) and solves ([`SolidLlt::solve_in_place`]) in
//! buffers allocated up front — no heap allocation per iteration.
//!
//! Why LLᵀ: the master–slave ties (see `tie.rs`) keep the matrix free of multipliers, and the static tangent
//! of a supported tube (or M/(βh²) + K in dynamics) is positive definite; a failed LLᵀ then *means* loss of
//! stability (buckling) or a bad iterate, and is reported as an error. Why supernodal: the hexahedral mesh
//! couples every node with 26 neighbours × 3 dofs, and the factor of a tube cross-section is dense over
//! ≈ 2 sections of unknowns — blocks big enough for faer's dense kernels.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, LltRef, SymbolicCholesky,
    SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};

/// Errors of the factorisation.
#[derive(Clone, Debug, PartialEq)]
pub enum SparseError {
    /// Symbolic analysis failed.
    Symbolic(String),
    /// The matrix is not (numerically) positive definite.
    NotPositiveDefinite,
}

/// Supernodal LLᵀ with a fixed pattern (upper triangle, CSC, sorted rows).
pub struct SolidLlt {
    n: usize,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    symbolic: SymbolicCholesky<usize>,
    l_values: Vec<f64>,
    stack: MemBuffer,
    factored: bool,
}

impl std::fmt::Debug for SolidLlt {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SolidLlt")
            .field("n", &self.n)
            .field("nnz", &self.row_idx.len())
            .field("nnz_factor", &self.l_values.len())
            .finish()
    }
}

impl SolidLlt {
    /// Symbolic analysis of the upper-triangle pattern `(col_ptr, row_idx)` of an n×n matrix.
    pub fn new(n: usize, col_ptr: &[usize], row_idx: &[usize]) -> Result<Self, SparseError> {
        let a = SymbolicSparseColMatRef::new_checked(n, n, col_ptr, None, row_idx);
        let params = CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
            ..Default::default()
        };
        let symbolic = factorize_symbolic_cholesky(a, Side::Upper, SymmetricOrdering::Amd, params)
            .map_err(|e| SparseError::Symbolic(format!("{e:?}")))?;
        let req = symbolic
            .factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default())
            .or(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq));
        let l_values = vec![0.0; symbolic.len_val()];
        Ok(SolidLlt {
            n,
            col_ptr: col_ptr.to_vec(),
            row_idx: row_idx.to_vec(),
            symbolic,
            l_values,
            stack: MemBuffer::new(req),
            factored: false,
        })
    }

    /// Entries of the factor L.
    pub fn nnz_factor(&self) -> usize {
        self.l_values.len()
    }

    /// Numeric factorisation of the matrix with the given upper-triangle values.
    pub fn factorize(&mut self, values: &[f64]) -> Result<(), SparseError> {
        self.factored = false;
        let sym = SymbolicSparseColMatRef::new_checked(
            self.n,
            self.n,
            &self.col_ptr,
            None,
            &self.row_idx,
        );
        let a = SparseColMatRef::new(sym, values);
        let stack = MemStack::new(&mut self.stack);
        self.symbolic
            .factorize_numeric_llt(
                &mut self.l_values,
                a,
                Side::Upper,
                LltRegularization::default(),
                Par::Seq,
                stack,
                Default::default(),
            )
            .map_err(|_| SparseError::NotPositiveDefinite)?;
        self.factored = true;
        Ok(())
    }

    /// Solve A x = rhs in place (NaN if not factorised).
    pub fn solve_in_place(&mut self, rhs: &mut [f64]) {
        assert_eq!(rhs.len(), self.n);
        if !self.factored {
            rhs.fill(f64::NAN);
            return;
        }
        let llt = LltRef::new(&self.symbolic, &self.l_values);
        let x = MatMut::from_column_major_slice_mut(rhs, self.n, 1);
        let stack = MemStack::new(&mut self.stack);
        llt.solve_in_place_with_conj(Conj::No, x, Par::Seq, stack);
    }
}
