//! The augmented-Lagrangian right-hand side and the Newton correction: the term ρ_a Gᵀ r_λ of any
//! constraint-row right-hand side (the one place of that formula, [`System::add_augmented_rhs`]), the weight
//! ρ_a of an assembly, the constraint rows −g of a Newton right-hand side, and the correction
//! `q += Δq, λ += Δλ / c_k` shared by statics and dynamics.

use super::{acc_max, Coefficients, System};
use crate::engine::error::SolverError;
use crate::engine::model::Model;

/// `out[dof] += ρ_a · G[eq, dof] · r_λ[eq]` over one constraint's Jacobian entries: the augmented-Lagrangian
/// term ρ_a Gᵀ r_λ, with r_λ the right-hand side of the constraint rows. The one place of this formula.
#[inline]
pub(super) fn add_aug_terms(
    pat: &[(usize, usize)],
    jac: &[f64],
    rho_a: f64,
    r_lag: impl Fn(usize) -> f64,
    out: &mut [f64],
) {
    for (&(eq, dof), &jv) in pat.iter().zip(jac) {
        out[dof] += rho_a * jv * r_lag(eq);
    }
}

impl System {
    /// The constraint rows of a Newton right-hand side, `rhs[n_dof..] = −g` from the assembled residual;
    /// returns |g|∞.
    pub(crate) fn constraint_rhs(&self, rhs: &mut [f64]) -> f64 {
        let mut g_max = 0.0f64;
        for i in self.n_dof..rhs.len() {
            g_max = acc_max(g_max, self.rr[i].abs());
            rhs[i] = -self.rr[i];
        }
        g_max
    }

    /// The Newton correction shared by statics and dynamics: factorises, solves `rhs` in place and applies
    /// it, `q += Δq`, `λ += Δλ / c_k` (the dof rows were scaled by `c_k`); returns |Δq|∞.
    pub(crate) fn apply_correction(
        &mut self,
        rhs: &mut [f64],
        q: &mut [f64],
        lam: &mut [f64],
        c_k: f64,
    ) -> Result<f64, SolverError> {
        self.factorize()?;
        self.apply_correction_reusing(rhs, q, lam, c_k)
    }

    /// [`apply_correction`](Self::apply_correction) with the factorisation there is (of an earlier matrix: a
    /// modified-Newton correction). A factorisation invalidated since gives a non-finite increment.
    pub(crate) fn apply_correction_reusing(
        &mut self,
        rhs: &mut [f64],
        q: &mut [f64],
        lam: &mut [f64],
        c_k: f64,
    ) -> Result<f64, SolverError> {
        self.solve_in_place(rhs);
        let n_dof = self.n_dof;
        let mut increment = 0.0f64;
        for i in 0..n_dof {
            q[i] += rhs[i];
            increment = acc_max(increment, rhs[i].abs());
        }
        for (k, l) in lam.iter_mut().enumerate() {
            *l += rhs[n_dof + k] / c_k;
        }
        Ok(increment)
    }
    /// The augmentation weight ρ_a of an assembly with `coef`: of the order of the dof block's diagonal.
    #[inline]
    pub(super) fn augmentation(&self, coef: &Coefficients) -> f64 {
        coef.stiffness * self.k_max + coef.mass * self.m_max
    }

    /// Adds the augmented-Lagrangian term ρ_a Gᵀ r_λ of the active constraints at `q` to the dof rows of
    /// `rhs = [r_q; r_λ]` (n_dof + n_lagrange), with ρ_a the augmentation of an assembly with `coef`. The
    /// matrix of that assembly carries ρ_a GᵀG in its dof block; this term keeps the solution that of the plain
    /// saddle-point system whatever the constraint rows ask (G Δ = r_λ).
    pub fn add_augmented_rhs(
        &mut self,
        model: &Model,
        q: &[f64],
        coef: &Coefficients,
        rhs: &mut [f64],
    ) {
        let rho_a = self.augmentation(coef);
        let (r_q, r_lag) = rhs.split_at_mut(self.n_dof);
        let mut g = [0.0; 2];
        for (k, c) in model.constraints.iter().enumerate() {
            if !c.is_active() {
                continue;
            }
            let (jo, nj, off) = (self.jac_offsets[k], c.n_jac(), self.lag_offsets[k]);
            let jac = &mut self.jac[jo..jo + nj];
            c.eval(q, &mut g, jac);
            add_aug_terms(
                &self.jac_pat[jo..jo + nj],
                jac,
                rho_a,
                |eq| r_lag[off + eq],
                r_q,
            );
        }
    }
}
