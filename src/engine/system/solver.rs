//! The linear solver behind a [`System`](super::System): the band LDLᵀ of the beam models or the supernodal
//! LDLᵀ with AMD of a model with a continuum pole, one enum dispatching slot lookup, clearing, numeric
//! factorisation and solves to whichever of the two the system was built with.

use crate::engine::linsolve::{LinsolveError, SparseLdlt};
use crate::engine::supernodal::SupernodalLdlt;

/// The linear solver of a system: the band LDLᵀ of the beams (identity ordering on the band + arrowhead
/// numbering), or, when the model holds a continuum pole, the supernodal LDLᵀ with AMD on the dofs and the
/// multipliers last ([`SupernodalLdlt`]). Both store the upper triangle and are addressed by slots.
#[derive(Clone, Debug)]
pub enum Solver {
    /// Simplicial up-looking LDLᵀ, identity ordering (the beam models).
    Band(SparseLdlt),
    /// Supernodal LDLᵀ, AMD ordering (models with a continuum pole).
    Supernodal(SupernodalLdlt),
}

impl Solver {
    #[inline]
    pub(super) fn slot(&self, i: usize, j: usize) -> usize {
        match self {
            Solver::Band(l) => l.slot(i, j),
            Solver::Supernodal(l) => l.slot(i, j),
        }
    }
    #[inline]
    pub(super) fn values_mut(&mut self) -> &mut [f64] {
        match self {
            Solver::Band(l) => l.values_mut(),
            Solver::Supernodal(l) => l.values_mut(),
        }
    }
    #[inline]
    pub(super) fn clear(&mut self) {
        match self {
            Solver::Band(l) => l.clear(),
            Solver::Supernodal(l) => l.clear(),
        }
    }
    #[inline]
    pub(super) fn factorize(&mut self) -> Result<(), LinsolveError> {
        match self {
            Solver::Band(l) => l.factorize(),
            Solver::Supernodal(l) => l.factorize(),
        }
    }
    #[inline]
    pub(super) fn solve_in_place(&mut self, rhs: &mut [f64]) {
        match self {
            Solver::Band(l) => l.solve_in_place(rhs),
            Solver::Supernodal(l) => l.solve_in_place(rhs),
        }
    }
    /// Entries of the factor (a measure of fill).
    pub fn nnz_factor(&self) -> usize {
        match self {
            Solver::Band(l) => l.nnz_factor(),
            Solver::Supernodal(l) => l.nnz_factor(),
        }
    }
    /// Stored values of the matrix (upper triangle).
    pub fn nnz(&self) -> usize {
        match self {
            Solver::Band(l) => l.nnz(),
            Solver::Supernodal(l) => l.nnz(),
        }
    }
}
