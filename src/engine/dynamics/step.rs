//! One generalized-α step: the step as a Newton problem in (q_{n+1}, λ_{n+1}) — residual and tangent of
//! the recursion with the dissipative forces, the correction (fresh or with the factorisation reused) — and
//! [`Dynamics::try_step`], which predicts, runs the shared Newton driver, completes the velocities and books
//! the work of the constraint and dissipative forces and the energies.

use super::{Dynamics, GenAlpha, State};
use crate::engine::damping::Dissipation;
use crate::engine::error::{ElementError, SolverError};
use crate::engine::model::Model;
use crate::engine::newton::{self, NewtonProblem, Residual};
use crate::engine::system::{acc_max, Coefficients, Parts, System};

/// One generalized-α step as a Newton problem in (q_{n+1}, λ_{n+1}).
struct Step<'a> {
    model: &'a Model,
    sys: &'a mut System,
    state: &'a mut State,
    s0: &'a State,
    rhs: &'a mut [f64],
    mv: &'a mut [f64],
    ga: GenAlpha,
    h: f64,
    /// c_a = (1 − α_m)/((1 − α_f) β h²), the weight of M against K; the dof rows are scaled by c_k = 1/c_a.
    c_a: f64,
    c_k: f64,
    strain: f64,
    artificial: f64,
    max_strain: f64,
    /// Dissipation and its scratch (v_{n+1}, f_damp, f_fric).
    diss: Option<&'a Dissipation>,
    diss_buf: &'a mut [Vec<f64>; 3],
    /// Whether the last `residual` assembled the matrix.
    has_matrix: bool,
    /// Whether a correction may use the factorisation of the one before (modified Newton, `newton.rs`).
    reuse: bool,
}

impl NewtonProblem for Step<'_> {
    fn residual(&mut self, matrix: bool) -> Result<Residual, ElementError> {
        let parts = self.sys.parts_for(matrix);
        self.has_matrix = parts == Parts::ResidualAndMatrix;
        let (st, s0, h) = (&mut *self.state, self.s0, self.h);
        let GenAlpha {
            alpha_m: am,
            alpha_f: af,
            beta,
            ..
        } = self.ga;
        let bh2 = beta * h * h;
        let n_dof = self.sys.n_dof;
        // Accelerations from q_{n+1}.
        for i in 0..n_dof {
            let a_new = (st.q[i] - s0.q[i] - h * s0.v[i] - h * h * (0.5 - beta) * s0.a[i]) / bh2;
            st.a[i] = a_new;
            st.acc[i] = ((1.0 - am) * a_new + am * s0.a[i] - af * s0.acc[i]) / (1.0 - af);
        }
        let coef = Coefficients {
            load: 0.0,
            mass: 1.0,
            stiffness: self.c_k,
        };
        let sys = &mut *self.sys;
        let info = sys.assemble(self.model, &st.q, &st.lam, &coef, parts)?;
        self.strain = info.strain_energy;
        self.artificial = info.artificial_energy;
        self.max_strain = info.max_bending_strain;
        if let Some(d) = self.diss {
            // Dissipative forces at (q_{n+1}, v_{n+1}); their tangent ∂f/∂v γ/(βh), scaled like K by c_k.
            let gamma = self.ga.gamma;
            let [v, fd, ff] = &mut *self.diss_buf;
            fd.iter_mut().for_each(|x| *x = 0.0);
            ff.iter_mut().for_each(|x| *x = 0.0);
            for i in 0..n_dof {
                v[i] = s0.v[i] + h * (1.0 - gamma) * s0.a[i] + h * gamma * st.a[i];
            }
            let w = self.c_k * gamma / (beta * h);
            let mut add = |e: usize, kk: &[f64; 36]| sys.add_element_block(e, kk, w);
            let block: Option<&mut crate::engine::damping::ElementBlock> = if self.has_matrix {
                Some(&mut add)
            } else {
                None
            };
            d.damping(self.model, &st.q, v, fd, block);
            d.friction_force(self.model, &s0.q, &s0.v, ff);
            for i in 0..n_dof {
                sys.rr[i] += fd[i] + ff[i];
            }
        }
        sys.mass_times(&st.acc, self.mv);
        // f_ref = max(f_int_max, |M a|, |f_grav|, |Gᵀλ|): maxima of absolute values, the same in any order,
        // taken in independent chains (`acc_max`).
        let (mut f_mv, mut f_con, mut r_max) = (0.0f64, 0.0f64, 0.0f64);
        for i in 0..n_dof {
            f_mv = acc_max(f_mv, self.mv[i].abs());
            f_con = acc_max(f_con, sys.ff_con[i].abs());
            let r = sys.rr[i] + self.mv[i];
            r_max = acc_max(r_max, r.abs());
            self.rhs[i] = -self.c_k * r + sys.rr_aug[i];
        }
        let f_ref = acc_max(acc_max(acc_max(info.f_int_max, f_mv), sys.grav_max), f_con);
        let g_max = sys.constraint_rhs(self.rhs);
        Ok(Residual {
            r_max,
            f_ref,
            g_max,
            // Positions carry ε·L, seen through the stiffness EA/l0 and through the inertia c_a·M.
            k_ref: sys.k_max + self.c_a * sys.m_max,
        })
    }

    fn correct(&mut self) -> Result<f64, SolverError> {
        if !self.has_matrix {
            // The same iterate again, with the matrix (and the same right-hand side).
            let time = self.s0.t + self.h;
            self.residual(true)
                .map_err(|error| SolverError::Element { time, error })?;
        }
        self.sys
            .apply_correction(self.rhs, &mut self.state.q, &mut self.state.lam, self.c_k)
    }

    fn can_reuse(&self) -> bool {
        self.reuse && self.sys.beams_only()
    }

    fn correct_reusing(&mut self) -> Result<f64, SolverError> {
        self.sys.apply_correction_reusing(
            self.rhs,
            &mut self.state.q,
            &mut self.state.lam,
            self.c_k,
        )
    }
}

impl Dynamics {
    /// One generalized-α step of size h from the current state, no cutting; returns the Newton iterations. On
    /// error the state is unchanged.
    pub fn try_step(&mut self, model: &Model, h: f64) -> Result<usize, SolverError> {
        self.prev.copy_from(&self.state);
        let GenAlpha {
            alpha_m: am,
            alpha_f: af,
            beta,
            gamma,
            ..
        } = self.ga;
        let bh2 = beta * h * h;
        let c_a = (1.0 - am) / ((1.0 - af) * bh2);
        let s0 = &self.prev;
        let state = &mut self.state;
        // Predictor: constant velocity (robust where a dof has almost no mass and a huge acceleration).
        for i in 0..self.sys.n_dof {
            state.q[i] = s0.q[i] + h * s0.v[i];
        }
        let mut step = Step {
            model,
            sys: &mut self.sys,
            state,
            s0,
            rhs: &mut self.rhs,
            mv: &mut self.mv,
            ga: self.ga,
            h,
            c_a,
            c_k: 1.0 / c_a,
            strain: 0.0,
            artificial: 0.0,
            max_strain: 0.0,
            diss: self.dissipation.as_ref(),
            diss_buf: &mut self.diss_buf,
            has_matrix: false,
            reuse: self.reuse_factorization,
        };
        let result = newton::solve(&mut step, &self.settings, s0.t + h);
        let (strain, artificial, max_strain) = (step.strain, step.artificial, step.max_strain);
        let iters = match result {
            Ok(it) => it,
            Err(e) => {
                self.state.copy_from(&self.prev);
                return Err(e);
            }
        };
        let (s0, state, sys) = (&self.prev, &mut self.state, &self.sys);
        for i in 0..sys.n_dof {
            state.v[i] = s0.v[i] + h * (1.0 - gamma) * s0.a[i] + h * gamma * state.a[i];
        }
        state.t = s0.t + h;
        // Work of −Gᵀλ along Δq (trapezoidal).
        let mut dw = 0.0;
        for i in 0..sys.n_dof {
            dw -= 0.5 * (self.ff_con_prev[i] + sys.ff_con[i]) * (state.q[i] - s0.q[i]);
        }
        self.energy.work_constraints += dw;
        if let Some(d) = &self.dissipation {
            // Work of the dissipative forces along Δq, with the forces the step applied: the damping at
            // (q_{n+1}, v_{n+1}), the friction at (q_n, v_n). (A trapezoid would take the force at v_n too, which for a velocity the
            // first step relaxes at once — an overdamped high mode, a friction stick — is not the force the
            // step felt.)
            let [_, fd, ff] = &mut self.diss_buf;
            fd.iter_mut().for_each(|x| *x = 0.0);
            ff.iter_mut().for_each(|x| *x = 0.0);
            d.damping(model, &state.q, &state.v, fd, None);
            d.friction_force(model, &s0.q, &s0.v, ff);
            let dq = |f: &[f64]| {
                (0..sys.n_dof)
                    .map(|i| f[i] * (state.q[i] - s0.q[i]))
                    .sum::<f64>()
            };
            self.energy.work_damping += dq(fd);
            self.energy.work_friction += dq(ff);
        }
        self.ff_con_prev.copy_from_slice(&self.sys.ff_con);
        self.book_energies(strain);
        self.artificial = artificial;
        self.bending_strain = max_strain;
        Ok(iters)
    }
}
