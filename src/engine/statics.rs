//! Static equilibrium `f_int(q) + Gᵀλ = f_grav + load · f_dead`, `g(q) = 0` by Newton–Raphson on the consistent
//! tangent. Load control is the load factor; displacement control is a [`Constraint::Fix`](super::Constraint)
//! whose value the caller moves between solves (a moving support), which follows post-buckling paths where the
//! load would snap. The dof rows are scaled by l0/EA so the saddle-point matrix is well conditioned.

use super::dynamics::NewtonSettings;
use super::error::SolverError;
use super::model::Model;
use super::system::System;

/// Static solver with its assembled system.
#[derive(Clone, Debug)]
pub struct Statics {
    pub sys: System,
    pub settings: NewtonSettings,
    rhs: Vec<f64>,
    c_k: f64,
}

/// Result of a static solve.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StaticResult {
    pub iterations: usize,
    pub strain_energy: f64,
    pub max_bending_strain: f64,
}

impl Statics {
    pub fn new(model: &Model, settings: NewtonSettings) -> Result<Self, SolverError> {
        let sys = System::new(model)?;
        let n = sys.n_dof + sys.n_lag;
        let kref = model
            .elements
            .iter()
            .map(|e| e.axial_stiffness())
            .fold(1.0f64, f64::max);
        Ok(Self {
            sys,
            settings,
            rhs: vec![0.0; n],
            c_k: 1.0 / kref,
        })
    }

    /// Solves for equilibrium at `load`, starting from (and overwriting) `q`, `lam`. On error `q`, `lam` are left
    /// at the last iterate.
    pub fn solve(
        &mut self,
        model: &Model,
        q: &mut [f64],
        lam: &mut [f64],
        load: f64,
    ) -> Result<StaticResult, SolverError> {
        let n_dof = self.sys.n_dof;
        let c_k = self.c_k;
        let tol = self.settings.tol;
        let lscale = self.settings.length_scale;
        let mut increment = f64::INFINITY;
        let mut residual;
        for it in 0..=self.settings.max_iter {
            let info = self.sys.assemble(model, q, lam, load, 0.0, c_k, true);
            let mut fref = info.f_int_max;
            let mut rmax = 0.0f64;
            for i in 0..n_dof {
                fref = fref
                    .max(self.sys.ff_grav[i].abs())
                    .max((load * self.sys.ff_dead[i]).abs())
                    .max(self.sys.ff_con[i].abs());
                rmax = rmax.max(self.sys.rr[i].abs());
                self.rhs[i] = -c_k * self.sys.rr[i] + self.sys.rr_aug[i];
            }
            let mut gmax = 0.0f64;
            for i in n_dof..self.rhs.len() {
                gmax = gmax.max(self.sys.rr[i].abs());
                self.rhs[i] = -self.sys.rr[i];
            }
            residual = rmax / fref.max(1e-300);
            if !residual.is_finite() {
                return Err(SolverError::NotFinite { time: 0.0 });
            }
            // Round-off floor of the residual: ε·EA/l0·L relative to the force scale.
            let floor = 16.0 * f64::EPSILON * self.sys.k_max * lscale / fref.max(1e-300);
            if it > 0
                && increment <= tol * lscale
                && residual <= tol.max(floor)
                && gmax <= tol * lscale
            {
                return Ok(StaticResult {
                    iterations: it,
                    strain_energy: info.strain_energy,
                    max_bending_strain: info.max_bending_strain,
                });
            }
            if it == self.settings.max_iter {
                return Err(SolverError::NotConverged {
                    time: 0.0,
                    iterations: it,
                    residual,
                    increment,
                });
            }
            self.sys.factorize()?;
            self.sys.solve_in_place(&mut self.rhs);
            increment = 0.0;
            for i in 0..n_dof {
                q[i] += self.rhs[i];
                increment = increment.max(self.rhs[i].abs());
            }
            for (k, l) in lam.iter_mut().enumerate() {
                *l += self.rhs[n_dof + k] / c_k;
            }
        }
        unreachable!("the loop returns on its last iteration")
    }
}
