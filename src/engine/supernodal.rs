//! Supernodal sparse LDLᵀ with a fill-reducing ordering for saddle-point systems whose primal block is large
//! and mesh-like (the continuum pole: ≈ 4,400 unknowns, 27-node stencils), where the band solver of
//! [`SparseLdlt`](super::SparseLdlt) would fill the whole profile of the tube.
//!
//! ```text
//!     [ A  Gᵀ ]       A = c_m M + c_k (K + H) + ρ_a GᵀG   (n_primal × n_primal, positive definite)
//!     [ G  0  ]       G   the constraint rows (multipliers last)
//! ```
//!
//! * **Ordering.** Approximate minimum degree (Amestoy, Davis & Duff 1996, "An approximate minimum degree
//!   ordering algorithm", SIAM J. Matrix Anal. Appl. 17; faer's `amd::order`) of the *primal block only*,
//!   followed by the multipliers in their own order. Every multiplier is thus eliminated after every dof it
//!   constrains, so LDLᵀ without pivoting meets positive pivots in A (positive definite thanks to the mass
//!   or the augmentation) and negative Schur-complement pivots −G A⁻¹ Gᵀ for the multipliers, exactly as the
//!   band solver does (see `linsolve.rs`: an AMD over the whole matrix could put a multiplier first, a
//!   structurally zero pivot). The handful of multiplier rows fill in only along their elimination-tree
//!   paths.
//! * **Factorisation.** faer's supernodal LDLᵀ (`SymbolicCholesky::factorize_numeric_ldlt`, supernodes
//!   forced; Ng & Peyton 1993, "Block sparse Cholesky algorithms on advanced uniprocessor computers", SIAM J.
//!   Sci. Comput. 14): the symbolic analysis (ordering, elimination tree, supernodes) once in
//!   [`SupernodalLdlt::new`], the numeric refactorisation each Newton iteration into buffers allocated up
//!   front, no heap allocation per factorisation or solve.
//! * **Singularity.** faer rejects an exactly zero pivot ([`LinsolveError::Singular`]); non-finite values give
//!   [`LinsolveError::NotFinite`]. Unlike the band solver there is no relative pivot test (the supernodal
//!   kernel does not expose the terms of each pivot): the callers' matrices are regular by construction
//!   (mass in dynamics, augmentation in statics).
//!
//! Storage and slots are those of the band solver: the upper triangle in compressed columns, sorted rows,
//! diagonal always present, values addressed by [`slot`](SupernodalLdlt::slot).

use super::linsolve::{upper_slot, LinsolveError};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::ldlt::factor::{LdltError, LdltRegularization};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::perm::PermRef;
use faer::sparse::linalg::amd;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, LdltRef, LltRef, SymbolicCholesky,
    SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{FaerError, SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};
use std::sync::Arc;

/// Which factor a [`Supernodal`] computes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Factor {
    /// LDLᵀ without pivoting (saddle-point matrices).
    Ldlt,
    /// Cholesky LLᵀ (positive-definite matrices; a failure means the matrix is not).
    Llt,
}

/// Why a numeric factorisation failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum NumericFailure {
    /// LDLᵀ met an exactly zero pivot at this (permuted) index.
    ZeroPivot(usize),
    /// LLᵀ met a non-positive pivot.
    NotPositiveDefinite,
}

/// faer's forced-supernodal factor of a fixed upper-triangle CSC pattern (sorted rows): symbolic analysis
/// once in [`new`](Self::new), numeric refactorisation and solves in buffers allocated up front. The one
/// wrapper over faer's supernodal kernels, used by [`SupernodalLdlt`] (System) and by the solid-only
/// [`SolidLlt`](super::solid::SolidLlt).
pub(crate) struct Supernodal {
    n: usize,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    factor: Factor,
    /// Immutable after `new`; shared by clones.
    symbolic: Arc<SymbolicCholesky<usize>>,
    l_values: Vec<f64>,
    stack_req: StackReq,
    stack: MemBuffer,
    factored: bool,
}

impl Clone for Supernodal {
    fn clone(&self) -> Self {
        Supernodal {
            n: self.n,
            col_ptr: self.col_ptr.clone(),
            row_idx: self.row_idx.clone(),
            factor: self.factor,
            symbolic: Arc::clone(&self.symbolic),
            l_values: self.l_values.clone(),
            stack_req: self.stack_req,
            stack: MemBuffer::new(self.stack_req),
            factored: self.factored,
        }
    }
}

impl Supernodal {
    /// Symbolic analysis of the n×n upper-triangle pattern `(col_ptr, row_idx)` with `ordering`.
    pub(crate) fn new(
        n: usize,
        col_ptr: Vec<usize>,
        row_idx: Vec<usize>,
        ordering: SymmetricOrdering<'_, usize>,
        factor: Factor,
    ) -> Result<Self, FaerError> {
        let a = SymbolicSparseColMatRef::new_checked(n, n, &col_ptr, None, &row_idx);
        let params = CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
            ..Default::default()
        };
        let symbolic = factorize_symbolic_cholesky(a, Side::Upper, ordering, params)?;
        let numeric_req = match factor {
            Factor::Ldlt => {
                symbolic.factorize_numeric_ldlt_scratch::<f64>(Par::Seq, Default::default())
            }
            Factor::Llt => {
                symbolic.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default())
            }
        };
        let stack_req = StackReq::any_of(&[
            numeric_req,
            symbolic.solve_in_place_scratch::<f64>(1, Par::Seq),
        ]);
        let l_values = vec![0.0; symbolic.len_val()];
        Ok(Supernodal {
            n,
            col_ptr,
            row_idx,
            factor,
            symbolic: Arc::new(symbolic),
            l_values,
            stack_req,
            stack: MemBuffer::new(stack_req),
            factored: false,
        })
    }

    /// Dimension n.
    #[inline]
    pub(crate) fn dim(&self) -> usize {
        self.n
    }

    /// Number of entries of the pattern (upper triangle incl. diagonal).
    #[inline]
    pub(crate) fn nnz(&self) -> usize {
        self.row_idx.len()
    }

    /// Number of stored entries of the factor (a measure of fill).
    #[inline]
    pub(crate) fn nnz_factor(&self) -> usize {
        self.l_values.len()
    }

    /// Forgets the factorisation (the values changed).
    #[inline]
    pub(crate) fn invalidate(&mut self) {
        self.factored = false;
    }

    /// Whether the last [`factorize`](Self::factorize) succeeded and was not invalidated since.
    #[inline]
    pub(crate) fn is_factored(&self) -> bool {
        self.factored
    }

    /// The factor's values.
    #[inline]
    pub(crate) fn factor_values(&self) -> &[f64] {
        &self.l_values
    }

    /// Numeric factorisation of the matrix with upper-triangle `values`, reusing the symbolic analysis; no
    /// heap allocation.
    pub(crate) fn factorize(&mut self, values: &[f64]) -> Result<(), NumericFailure> {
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
        match self.factor {
            Factor::Ldlt => {
                self.symbolic
                    .factorize_numeric_ldlt(
                        &mut self.l_values,
                        a,
                        Side::Upper,
                        LdltRegularization::default(),
                        Par::Seq,
                        stack,
                        Default::default(),
                    )
                    .map_err(|e| match e {
                        LdltError::ZeroPivot { index } => NumericFailure::ZeroPivot(index),
                    })?;
            }
            Factor::Llt => {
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
                    .map_err(|_| NumericFailure::NotPositiveDefinite)?;
            }
        }
        self.factored = true;
        Ok(())
    }

    /// Solves A x = rhs in place with the last factorisation (NaN if there is none).
    pub(crate) fn solve_in_place(&mut self, rhs: &mut [f64]) {
        assert_eq!(rhs.len(), self.n);
        if !self.factored {
            rhs.fill(f64::NAN);
            return;
        }
        let x = MatMut::from_column_major_slice_mut(rhs, self.n, 1);
        let stack = MemStack::new(&mut self.stack);
        match self.factor {
            Factor::Ldlt => LdltRef::new(&self.symbolic, &self.l_values).solve_in_place_with_conj(
                Conj::No,
                x,
                Par::Seq,
                stack,
            ),
            Factor::Llt => LltRef::new(&self.symbolic, &self.l_values).solve_in_place_with_conj(
                Conj::No,
                x,
                Par::Seq,
                stack,
            ),
        }
    }
}

/// Supernodal LDLᵀ of a symmetric saddle-point matrix with a fixed pattern (see the module docs).
#[derive(Clone)]
pub struct SupernodalLdlt {
    n_primal: usize,
    values: Vec<f64>,
    diag_slot: Vec<usize>,
    core: Supernodal,
}

impl std::fmt::Debug for SupernodalLdlt {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SupernodalLdlt")
            .field("n", &self.core.dim())
            .field("n_primal", &self.n_primal)
            .field("nnz", &self.values.len())
            .field("nnz_factor", &self.core.nnz_factor())
            .finish()
    }
}

/// Upper-triangle CSC (sorted rows, diagonal last in each column) of the pattern `entries` (any triangle,
/// duplicates allowed) restricted to indices `< n`.
fn upper_csc(n: usize, entries: &[(usize, usize)]) -> (Vec<usize>, Vec<usize>) {
    let mut count = vec![1usize; n];
    for &(i, j) in entries {
        let (r, c) = (i.min(j), i.max(j));
        if c < n && r != c {
            count[c] += 1;
        }
    }
    let mut col_ptr = vec![0usize; n + 1];
    for j in 0..n {
        col_ptr[j + 1] = col_ptr[j] + count[j];
    }
    let mut fill = col_ptr.clone();
    let mut row_idx = vec![0usize; col_ptr[n]];
    for j in 0..n {
        row_idx[fill[j]] = j;
        fill[j] += 1;
    }
    for &(i, j) in entries {
        let (r, c) = (i.min(j), i.max(j));
        if c < n && r != c {
            row_idx[fill[c]] = r;
            fill[c] += 1;
        }
    }
    // sort + dedup each column, compacting
    let mut out_ptr = vec![0usize; n + 1];
    let mut out = Vec::with_capacity(row_idx.len());
    for j in 0..n {
        let col = &mut row_idx[col_ptr[j]..col_ptr[j + 1]];
        col.sort_unstable();
        let start = out.len();
        for &r in col.iter() {
            if out.len() == start || *out.last().unwrap() != r {
                out.push(r);
            }
        }
        out_ptr[j + 1] = out.len();
    }
    (out_ptr, out)
}

impl SupernodalLdlt {
    /// Symbolic analysis of the n×n pattern `entries` (pairs in any triangle, duplicates allowed, diagonal
    /// always included) whose first `n_primal` unknowns form the positive-definite block and the rest are
    /// multipliers: AMD on the primal block, multipliers last, supernodal symbolic factorisation.
    pub fn new(
        n: usize,
        n_primal: usize,
        entries: &[(usize, usize)],
    ) -> Result<Self, LinsolveError> {
        if n == 0 || n_primal > n {
            return Err(LinsolveError::Pattern(format!(
                "dimension {n} with {n_primal} primal unknowns"
            )));
        }
        if let Some(&(i, j)) = entries.iter().find(|&&(i, j)| i >= n || j >= n) {
            return Err(LinsolveError::Pattern(format!(
                "entry ({i}, {j}) out of range for n = {n}"
            )));
        }
        let (col_ptr, row_idx) = upper_csc(n, entries);
        let diag_slot: Vec<usize> = (0..n).map(|j| col_ptr[j + 1] - 1).collect();
        // AMD of the primal block.
        let (pp, pr) = upper_csc(n_primal, entries);
        let mut fwd = vec![0usize; n];
        let mut inv = vec![0usize; n];
        if n_primal > 0 {
            let a_p = SymbolicSparseColMatRef::new_checked(n_primal, n_primal, &pp, None, &pr);
            let mut buf = MemBuffer::new(amd::order_scratch::<usize>(n_primal, pr.len()));
            amd::order(
                &mut fwd[..n_primal],
                &mut inv[..n_primal],
                a_p,
                amd::Control::default(),
                MemStack::new(&mut buf),
            )
            .map_err(|e| LinsolveError::Pattern(format!("AMD ordering failed: {e:?}")))?;
        }
        for k in n_primal..n {
            fwd[k] = k;
        }
        for (k, &i) in fwd.iter().enumerate() {
            inv[i] = k;
        }
        let perm = PermRef::new_checked(&fwd, &inv, n);
        let nnz = row_idx.len();
        let core = Supernodal::new(
            n,
            col_ptr,
            row_idx,
            SymmetricOrdering::Custom(perm),
            Factor::Ldlt,
        )
        .map_err(|e| LinsolveError::Pattern(format!("symbolic analysis failed: {e:?}")))?;
        Ok(SupernodalLdlt {
            n_primal,
            values: vec![0.0; nnz],
            diag_slot,
            core,
        })
    }

    /// Dimension n.
    #[inline]
    pub fn dim(&self) -> usize {
        self.core.dim()
    }

    /// Number of stored values (upper triangle incl. diagonal).
    #[inline]
    pub fn nnz(&self) -> usize {
        self.values.len()
    }

    /// Number of stored entries of the factor (a measure of fill).
    #[inline]
    pub fn nnz_factor(&self) -> usize {
        self.core.nnz_factor()
    }

    /// Index into [`values_mut`](Self::values_mut) of entry (i, j) = (j, i). Panics if not in the pattern.
    #[inline]
    pub fn slot(&self, i: usize, j: usize) -> usize {
        upper_slot(
            &self.core.col_ptr,
            &self.core.row_idx,
            &self.diag_slot,
            i,
            j,
        )
        .unwrap_or_else(|| panic!("SupernodalLdlt::slot: entry ({i}, {j}) is not in the pattern"))
    }

    /// Zero all values.
    #[inline]
    pub fn clear(&mut self) {
        self.values.fill(0.0);
        self.core.invalidate();
    }

    /// The stored values, indexed by [`slot`](Self::slot).
    #[inline]
    pub fn values_mut(&mut self) -> &mut [f64] {
        self.core.invalidate();
        &mut self.values
    }

    /// Read-only view of the stored values.
    #[inline]
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// Numeric LDLᵀ of the current values, reusing the symbolic analysis; no heap allocation.
    pub fn factorize(&mut self) -> Result<(), LinsolveError> {
        self.core.invalidate();
        if !self.values.iter().all(|v| v.is_finite()) {
            return Err(LinsolveError::NotFinite);
        }
        self.core.factorize(&self.values).map_err(|e| match e {
            NumericFailure::ZeroPivot(pivot) => LinsolveError::Singular { pivot },
            NumericFailure::NotPositiveDefinite => unreachable!("an LDLᵀ factor"),
        })?;
        if !self.core.factor_values().iter().all(|v| v.is_finite()) {
            self.core.invalidate();
            return Err(LinsolveError::NotFinite);
        }
        Ok(())
    }

    /// Whether the values have been factorised since the last change.
    pub fn is_factored(&self) -> bool {
        self.core.is_factored()
    }

    /// Solves A x = rhs in place with the last factorisation (NaN if there is none).
    pub fn solve_in_place(&mut self, rhs: &mut [f64]) {
        self.core.solve_in_place(rhs);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 1D chain of springs with mass (primal, SPD) and one multiplier fixing its middle node.
    #[test]
    fn saddle_point_solve_matches_the_residual() {
        let n_p = 50;
        let n = n_p + 1;
        let mut pat = vec![];
        for i in 0..n_p - 1 {
            pat.push((i, i + 1));
        }
        pat.push((25, n_p));
        let mut s = SupernodalLdlt::new(n, n_p, &pat).unwrap();
        let add = |s: &mut SupernodalLdlt, i, j, v| {
            let k = s.slot(i, j);
            s.values_mut()[k] += v;
        };
        for i in 0..n_p {
            add(&mut s, i, i, 2.0 + 0.01);
            if i + 1 < n_p {
                add(&mut s, i, i + 1, -1.0);
            }
        }
        add(&mut s, 25, n_p, 1.0);
        s.factorize().unwrap();
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut x = b.clone();
        s.solve_in_place(&mut x);
        // residual A x − b with the upper-triangle storage
        let mut r = vec![0.0; n];
        for j in 0..n {
            for p in s.core.col_ptr[j]..s.core.col_ptr[j + 1] {
                let i = s.core.row_idx[p];
                let v = s.values[p];
                r[i] += v * x[j];
                if i != j {
                    r[j] += v * x[i];
                }
            }
        }
        let err = r
            .iter()
            .zip(&b)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-12, "{err}");
        assert!(x[25].abs() < 1e-12 || (x[25] - b[n_p]).abs() < 1e-12);
    }
}
