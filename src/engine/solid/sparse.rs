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

use crate::engine::supernodal::{Factor, NumericFailure, Supernodal};
use faer::sparse::linalg::cholesky::SymmetricOrdering;

/// Errors of the factorisation.
#[derive(Clone, Debug, PartialEq)]
pub enum SparseError {
    /// Symbolic analysis failed.
    Symbolic(String),
    /// The matrix is not (numerically) positive definite.
    NotPositiveDefinite,
}

/// Supernodal LLᵀ with a fixed pattern (upper triangle, CSC, sorted rows): the engine's supernodal core
/// (`supernodal.rs`) with faer's AMD ordering and the Cholesky factor.
pub struct SolidLlt {
    core: Supernodal,
}

impl std::fmt::Debug for SolidLlt {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SolidLlt")
            .field("n", &self.core.dim())
            .field("nnz", &self.core.nnz())
            .field("nnz_factor", &self.core.nnz_factor())
            .finish()
    }
}

impl SolidLlt {
    /// Symbolic analysis of the upper-triangle pattern `(col_ptr, row_idx)` of an n×n matrix.
    pub fn new(n: usize, col_ptr: &[usize], row_idx: &[usize]) -> Result<Self, SparseError> {
        let core = Supernodal::new(
            n,
            col_ptr.to_vec(),
            row_idx.to_vec(),
            SymmetricOrdering::Amd,
            Factor::Llt,
        )
        .map_err(|e| SparseError::Symbolic(format!("{e:?}")))?;
        Ok(SolidLlt { core })
    }

    /// Entries of the factor L.
    pub fn nnz_factor(&self) -> usize {
        self.core.nnz_factor()
    }

    /// Numeric factorisation of the matrix with the given upper-triangle values.
    pub fn factorize(&mut self, values: &[f64]) -> Result<(), SparseError> {
        self.core.factorize(values).map_err(|e| match e {
            NumericFailure::NotPositiveDefinite | NumericFailure::ZeroPivot(_) => {
                SparseError::NotPositiveDefinite
            }
        })
    }

    /// Solve A x = rhs in place (NaN if not factorised).
    pub fn solve_in_place(&mut self, rhs: &mut [f64]) {
        self.core.solve_in_place(rhs);
    }
}
