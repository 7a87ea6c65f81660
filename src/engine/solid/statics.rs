//! Static Newton–Raphson on the continuum pole alone (for the tests, the flex test and the benchmark):
//! `r(u) = λ f_ext − f_int(u) = 0`, full Newton with the consistent tangent, load stepping by the caller.
//! One symbolic analysis in [`SolidStatics::new`]; per iteration one assembly, one numeric LLᵀ
//! refactorisation and one solve, all in preallocated buffers.

use super::hex8::Hex8Error;
use super::model::{AssemblyBuffers, SolidEnergies, SolidModel};
use super::sparse::{SolidLlt, SparseError};

/// Failure of the static solve.
#[derive(Clone, Debug, PartialEq)]
pub enum SolidSolveError {
    /// An element inverted (det F ≤ 0).
    Element(Hex8Error),
    /// The factorisation failed.
    Linear(SparseError),
    /// No convergence within the iteration limit (last relative residual).
    NoConvergence(f64),
}

impl From<Hex8Error> for SolidSolveError {
    fn from(e: Hex8Error) -> Self {
        SolidSolveError::Element(e)
    }
}
impl From<SparseError> for SolidSolveError {
    fn from(e: SparseError) -> Self {
        SolidSolveError::Linear(e)
    }
}

/// Newton statistics of one load level.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SolidStaticStats {
    /// Newton iterations taken.
    pub iterations: usize,
    /// Final relative residual.
    pub residual: f64,
    /// Strain and hourglass energy at the solution.
    pub energies: SolidEnergies,
}

/// The static solver and its work space.
#[derive(Debug)]
pub struct SolidStatics {
    /// The factorisation (symbolic once).
    pub llt: SolidLlt,
    /// Values of the tangent in the pattern of the model.
    pub values: Vec<f64>,
    /// Internal forces, one per unknown.
    pub ff_int: Vec<f64>,
    /// Residual, one per unknown.
    pub rr: Vec<f64>,
    /// Per-thread assembly scratch.
    pub bufs: Vec<AssemblyBuffers>,
    /// Relative residual tolerance ‖r‖ / ‖f_ext‖.
    pub tol: f64,
    /// Increment tolerance ‖Δu‖∞ (m or rad): converged when the Newton correction is below it, which is
    /// where the residual stalls at round-off (≈ 1e-7 N at E = 37.5 GPa, mm elements).
    pub du_tol: f64,
    /// Iteration limit.
    pub max_iter: usize,
}

impl SolidStatics {
    /// Symbolic analysis and buffers; `threads` = 1 or 2 assembly threads.
    pub fn new(m: &SolidModel, threads: usize) -> Result<Self, SolidSolveError> {
        let llt = SolidLlt::new(m.n_dof, &m.col_ptr, &m.row_idx)?;
        Ok(SolidStatics {
            llt,
            values: vec![0.0; m.nnz()],
            ff_int: vec![0.0; m.n_dof],
            rr: vec![0.0; m.n_dof],
            bufs: (0..threads.clamp(1, 2)).map(|_| m.buffers()).collect(),
            tol: 1e-9,
            du_tol: 1e-10,
            max_iter: 30,
        })
    }

    /// One Newton iteration's linear algebra: assemble at `u`, residual `rr = f_ext − f_int`, factorise,
    /// `rr ← K⁻¹ rr`. Returns ‖f_ext − f_int‖ and the energies.
    pub fn iteration(
        &mut self,
        m: &SolidModel,
        u: &[f64],
        f_ext: &[f64],
    ) -> Result<(f64, SolidEnergies), SolidSolveError> {
        let en = m.assemble(u, &mut self.ff_int, Some(&mut self.values), &mut self.bufs)?;
        let mut rn = 0.0;
        for ((r, fe), fi) in self.rr.iter_mut().zip(f_ext).zip(&self.ff_int) {
            *r = fe - fi;
            rn += *r * *r;
        }
        self.llt.factorize(&self.values)?;
        self.llt.solve_in_place(&mut self.rr);
        Ok((rn.sqrt(), en))
    }

    /// Solve for equilibrium with `f_ext` starting from `u` (updated in place).
    pub fn solve(
        &mut self,
        m: &SolidModel,
        u: &mut [f64],
        f_ext: &[f64],
    ) -> Result<SolidStaticStats, SolidSolveError> {
        let fnorm = f_ext.iter().map(|v| v * v).sum::<f64>().sqrt().max(1e-30);
        let mut last = f64::INFINITY;
        for it in 0..self.max_iter {
            let (rn, en) = self.iteration(m, u, f_ext)?;
            last = rn / fnorm;
            if last < self.tol {
                return Ok(SolidStaticStats {
                    iterations: it,
                    residual: last,
                    energies: en,
                });
            }
            let mut dmax: f64 = 0.0;
            for (ui, du) in u.iter_mut().zip(&self.rr) {
                *ui += du;
                dmax = dmax.max(du.abs());
            }
            if dmax < self.du_tol && it > 0 {
                let en = m.assemble(u, &mut self.ff_int, None, &mut self.bufs)?;
                return Ok(SolidStaticStats {
                    iterations: it + 1,
                    residual: last,
                    energies: en,
                });
            }
        }
        Err(SolidSolveError::NoConvergence(last))
    }
}
