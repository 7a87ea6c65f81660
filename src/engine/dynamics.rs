//! Implicit dynamics: the generalized-α method of Chung & Hulbert (1993) in the form of Arnold & Brüls (2007),
//! which is convergent for index-3 constrained systems. Equilibrium `M q̈ + f_int(q) − f_ext + Gᵀλ = 0` and
//! `g(q, t) = 0` are enforced at t_{n+1}; the pseudo-acceleration `a` carries the α_m/α_f averaging:
//!
//! ```text
//! q_{n+1} = q_n + h v_n + h²(½ − β) a_n + h² β a_{n+1}
//! v_{n+1} = v_n + h (1 − γ) a_n + h γ a_{n+1}
//! (1 − α_m) a_{n+1} + α_m a_n = (1 − α_f) q̈_{n+1} + α_f q̈_n
//! ```
//!
//! with α_m = (2ρ∞ − 1)/(ρ∞ + 1), α_f = ρ∞/(ρ∞ + 1), γ = ½ − α_m + α_f, β = ¼(1 − α_m + α_f)². ρ∞ = 1 is
//! non-dissipative (trapezoidal); ABAQUS' default HHT α = −0.05 has the same high-frequency damping as ρ∞ = 0.905.
//! Newton–Raphson runs on the consistent tangent in q_{n+1} and λ; a failed step is cut in halves up to
//! `max_cuts` times, and if it still fails the state is restored exactly and a typed error returned.
//!
//! Every step books the energies: kinetic ½vᵀMv (beams and masses), strain, gravitational potential, and the
//! work done by the constraint forces −Gᵀλ along the path (trapezoidal in q), so that
//! `E_kin + E_strain + E_pot − E_0 − W_constraints` measures the integrator's energy error.

use super::error::SolverError;
use super::model::Model;
use super::system::System;

/// Generalized-α coefficients.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GenAlpha {
    pub rho_inf: f64,
    pub alpha_m: f64,
    pub alpha_f: f64,
    pub beta: f64,
    pub gamma: f64,
}

impl GenAlpha {
    /// Coefficients for spectral radius ρ∞ ∈ [0, 1].
    pub fn new(rho_inf: f64) -> Self {
        let alpha_m = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0);
        let alpha_f = rho_inf / (rho_inf + 1.0);
        let gamma = 0.5 - alpha_m + alpha_f;
        let beta = 0.25 * (gamma + 0.5).powi(2);
        Self {
            rho_inf,
            alpha_m,
            alpha_f,
            beta,
            gamma,
        }
    }

    /// ρ∞ with the same high-frequency damping as HHT with α ∈ [−1/3, 0]: ρ∞ = (1 + α)/(1 − α).
    pub fn rho_inf_of_hht(alpha: f64) -> f64 {
        (1.0 + alpha) / (1.0 - alpha)
    }
}

/// The dynamic state.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    pub t: f64,
    /// Positions/rotations, velocities, pseudo-accelerations and accelerations (n_dof each).
    pub q: Vec<f64>,
    pub v: Vec<f64>,
    pub a: Vec<f64>,
    pub acc: Vec<f64>,
    /// Lagrange multipliers (n_lagrange), in force units.
    pub lam: Vec<f64>,
}

impl State {
    /// Copies `other` into `self` without allocating.
    pub fn copy_from(&mut self, other: &State) {
        self.t = other.t;
        self.q.copy_from_slice(&other.q);
        self.v.copy_from_slice(&other.v);
        self.a.copy_from_slice(&other.a);
        self.acc.copy_from_slice(&other.acc);
        self.lam.copy_from_slice(&other.lam);
    }
}

/// Energy bookkeeping (J).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Energies {
    pub kinetic_beams: f64,
    pub kinetic_masses: f64,
    pub strain: f64,
    pub potential: f64,
    /// Work done on the system by the constraint forces since the start.
    pub work_constraints: f64,
    /// Kinetic + strain + potential at the start.
    pub initial: f64,
}

impl Energies {
    /// Kinetic + strain + potential.
    pub fn mechanical(&self) -> f64 {
        self.kinetic_beams + self.kinetic_masses + self.strain + self.potential
    }
    /// Balance residual: mechanical − initial − constraint work (zero for an exact integrator).
    pub fn residual(&self) -> f64 {
        self.mechanical() - self.initial - self.work_constraints
    }
}

/// Newton settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NewtonSettings {
    /// Relative tolerance on the residual (to the largest force) and the increment (to `length_scale`).
    pub tol: f64,
    pub max_iter: usize,
    /// How many times a step may be halved.
    pub max_cuts: usize,
    /// Length that scales the increment tolerance (e.g. the pole length).
    pub length_scale: f64,
}

impl Default for NewtonSettings {
    fn default() -> Self {
        Self {
            tol: 1e-8,
            max_iter: 25,
            max_cuts: 6,
            length_scale: 1.0,
        }
    }
}

/// Counters of an `advance`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepStats {
    pub steps: usize,
    pub iterations: usize,
    pub cuts: usize,
}

/// A saved copy of everything a run changes, in buffers allocated once (see
/// [`Dynamics::save_checkpoint`]).
#[derive(Clone, Debug)]
struct Checkpoint {
    state: State,
    energy: Energies,
    total: StepStats,
    bending_strain: f64,
    ff_con: Vec<f64>,
    constraints: Vec<super::Constraint>,
}

impl Checkpoint {
    fn new(state: &State, model: &Model) -> Self {
        Self {
            state: state.clone(),
            energy: Energies::default(),
            total: StepStats::default(),
            bending_strain: 0.0,
            ff_con: vec![0.0; state.q.len()],
            constraints: model.constraints.clone(),
        }
    }
}

/// The dynamic solver with its state.
#[derive(Clone, Debug)]
pub struct Dynamics {
    pub ga: GenAlpha,
    pub settings: NewtonSettings,
    pub sys: System,
    pub state: State,
    pub energy: Energies,
    /// Largest bending strain in the current configuration.
    pub bending_strain: f64,
    /// Statistics of the whole run.
    pub total: StepStats,
    ff_con_prev: Vec<f64>,
    // Scratch, allocated once.
    start: State,
    step_start: State,
    energy_start: Energies,
    ff_con_start: Vec<f64>,
    constraints_start: Vec<super::Constraint>,
    checkpoint: Checkpoint,
    rhs: Vec<f64>,
    mv: Vec<f64>,
}

impl Dynamics {
    /// A solver for `model` starting at `t0` from positions `q0` and velocities `v0`; computes the consistent
    /// initial accelerations and multipliers.
    pub fn new(
        model: &Model,
        t0: f64,
        q0: Vec<f64>,
        v0: Vec<f64>,
        ga: GenAlpha,
        settings: NewtonSettings,
    ) -> Result<Self, SolverError> {
        let n_dof = model.n_dof();
        if q0.len() != n_dof || v0.len() != n_dof {
            return Err(SolverError::Setup(format!(
                "q0/v0 must have {n_dof} entries"
            )));
        }
        let n_lag = model.n_lagrange();
        let mut sys = System::new(model)?;
        let state = State {
            t: t0,
            q: q0,
            v: v0,
            a: vec![0.0; n_dof],
            acc: vec![0.0; n_dof],
            lam: vec![0.0; n_lag],
        };
        let n = n_dof + n_lag;
        let mut d = Self {
            ga,
            settings,
            sys: sys.clone(),
            state: state.clone(),
            energy: Energies::default(),
            bending_strain: 0.0,
            total: StepStats::default(),
            ff_con_prev: vec![0.0; n_dof],
            start: state.clone(),
            checkpoint: Checkpoint::new(&state, model),
            step_start: state,
            energy_start: Energies::default(),
            ff_con_start: vec![0.0; n_dof],
            constraints_start: model.constraints.clone(),
            rhs: vec![0.0; n],
            mv: vec![0.0; n_dof],
        };
        // Consistent accelerations: [M Gᵀ; G 0] [q̈; λ] = [f_ext − f_int; −κ].
        let zeros = vec![0.0; n_lag];
        sys.assemble(model, &d.state.q, &zeros, 0.0, 1.0, 0.0, true);
        for i in 0..n_dof {
            d.rhs[i] = -sys.rr[i];
        }
        for (k, c) in model.constraints.iter().enumerate() {
            let off = n_dof + sys.lag_offsets[k];
            let mut kappa = [0.0; 2];
            if c.is_active() {
                c.velocity_terms(&d.state.q, &d.state.v, &mut kappa);
            }
            for eq in 0..c.n_eq() {
                d.rhs[off + eq] = -kappa[eq];
            }
            // Augmented term −ρ_a Gᵀ κ (the matrix carries ρ_a GᵀG with ρ_a = m_max here).
            if c.is_active() {
                let mut g = [0.0; 2];
                let mut jac = [0.0; 10];
                c.eval(&d.state.q, &mut g, &mut jac);
                for (p, (eq, dof)) in c.pattern().into_iter().enumerate() {
                    d.rhs[dof] -= sys.m_max * jac[p] * kappa[eq];
                }
            }
        }
        sys.factorize()?;
        sys.solve_in_place(&mut d.rhs);
        d.state.acc.copy_from_slice(&d.rhs[..n_dof]);
        d.state.a.copy_from_slice(&d.rhs[..n_dof]);
        d.state.lam.copy_from_slice(&d.rhs[n_dof..]);
        if d.rhs.iter().any(|v| !v.is_finite()) {
            return Err(SolverError::NotFinite { time: t0 });
        }
        // Energies at the start.
        let info = d
            .sys
            .assemble(model, &d.state.q, &d.state.lam, 0.0, 0.0, 1.0, false);
        d.ff_con_prev.copy_from_slice(&d.sys.ff_con);
        d.book_energies(model, info.strain_energy);
        d.bending_strain = info.max_bending_strain;
        d.energy.initial = d.energy.mechanical();
        d.energy.work_constraints = 0.0;
        Ok(d)
    }

    /// Rebuilds a solver from a saved state and energy record (no initial solve): continuing from it is
    /// bit-identical to continuing the solver the state was taken from.
    pub fn from_state(
        model: &Model,
        state: State,
        energy: Energies,
        total: StepStats,
        ga: GenAlpha,
        settings: NewtonSettings,
    ) -> Result<Self, SolverError> {
        let n_dof = model.n_dof();
        let n_lag = model.n_lagrange();
        if state.q.len() != n_dof
            || state.v.len() != n_dof
            || state.a.len() != n_dof
            || state.acc.len() != n_dof
            || state.lam.len() != n_lag
        {
            return Err(SolverError::Setup(format!(
                "state does not fit the model ({n_dof} dofs, {n_lag} multipliers)"
            )));
        }
        let mut sys = System::new(model)?;
        let info = sys.assemble(model, &state.q, &state.lam, 0.0, 0.0, 1.0, false);
        Ok(Self {
            ga,
            settings,
            ff_con_prev: sys.ff_con.clone(),
            rhs: vec![0.0; n_dof + n_lag],
            mv: vec![0.0; n_dof],
            sys,
            start: state.clone(),
            step_start: state.clone(),
            checkpoint: Checkpoint::new(&state, model),
            state,
            energy,
            bending_strain: info.max_bending_strain,
            total,
            energy_start: energy,
            ff_con_start: vec![0.0; n_dof],
            constraints_start: model.constraints.clone(),
        })
    }

    /// Projects the velocities onto the velocity-level constraints `G v = w` with the least change in kinetic
    /// energy (a perfectly plastic impulsive start): `[M Gᵀ; G 0] [v⁺; μ] = [M v; w]`. `w` has one entry per
    /// multiplier (−∂g/∂t; zero for scleronomic constraints). Recomputes accelerations and energies.
    pub fn project_velocities(&mut self, model: &Model, w: &[f64]) -> Result<(), SolverError> {
        let n_dof = self.sys.n_dof;
        let zeros = vec![0.0; self.sys.n_lag];
        self.sys
            .assemble(model, &self.state.q, &zeros, 0.0, 1.0, 0.0, true);
        self.sys.mass_times(&self.state.v, &mut self.mv);
        self.rhs[..n_dof].copy_from_slice(&self.mv);
        self.rhs[n_dof..].copy_from_slice(w);
        // Augmented term ρ_a Gᵀ w (the matrix carries ρ_a GᵀG with ρ_a = m_max here).
        for (k, c) in model.constraints.iter().enumerate() {
            if c.is_active() {
                let off = self.sys.lag_offsets[k];
                let mut g = [0.0; 2];
                let mut jac = [0.0; 10];
                c.eval(&self.state.q, &mut g, &mut jac);
                for (p, (eq, dof)) in c.pattern().into_iter().enumerate() {
                    self.rhs[dof] += self.sys.m_max * jac[p] * w[off + eq];
                }
            }
        }
        self.sys.factorize()?;
        self.sys.solve_in_place(&mut self.rhs);
        if self.rhs.iter().any(|v| !v.is_finite()) {
            return Err(SolverError::NotFinite { time: self.state.t });
        }
        self.state.v.copy_from_slice(&self.rhs[..n_dof]);
        let fresh = Self::new(
            model,
            self.state.t,
            self.state.q.clone(),
            self.state.v.clone(),
            self.ga,
            self.settings,
        )?;
        *self = Self {
            total: self.total,
            ..fresh
        };
        Ok(())
    }

    fn book_energies(&mut self, model: &Model, strain: f64) {
        let nb = 3 * model.nodes.len();
        let v = &self.state.v;
        self.energy.kinetic_beams = self.sys.kinetic_energy(v, |i| i < nb);
        self.energy.kinetic_masses = self.sys.kinetic_energy(v, |i| i >= nb);
        self.energy.strain = strain;
        self.energy.potential = -self
            .sys
            .ff_grav
            .iter()
            .zip(&self.state.q)
            .map(|(f, q)| f * q)
            .sum::<f64>();
    }

    /// Deactivates constraint `k` between steps (connector failure / release): its multipliers become zero and
    /// its force stops doing work from now on.
    pub fn release(&mut self, model: &mut Model, k: usize) {
        model.constraints[k].set_active(false);
        let off = self.sys.lag_offsets[k];
        for eq in 0..model.constraints[k].n_eq() {
            self.state.lam[off + eq] = 0.0;
        }
        self.sys
            .assemble(model, &self.state.q, &self.state.lam, 0.0, 0.0, 1.0, false);
        self.ff_con_prev.copy_from_slice(&self.sys.ff_con);
    }

    /// One generalized-α step of size h from the current state, no cutting. On error the state is unchanged.
    pub fn try_step(&mut self, model: &Model, h: f64) -> Result<usize, SolverError> {
        let Self {
            ga,
            settings,
            sys,
            state,
            step_start: s0,
            rhs,
            mv,
            ..
        } = self;
        let n_dof = sys.n_dof;
        let GenAlpha {
            alpha_m: am,
            alpha_f: af,
            beta,
            gamma,
            ..
        } = *ga;
        s0.copy_from(state);
        let bh2 = beta * h * h;
        let c_a = (1.0 - am) / ((1.0 - af) * bh2);
        let c_k = 1.0 / c_a;
        // Predictor: constant velocity (robust where a dof has almost no mass and a huge acceleration).
        for i in 0..n_dof {
            state.q[i] = s0.q[i] + h * s0.v[i];
        }
        let tol = settings.tol;
        let lscale = settings.length_scale;
        let mut increment = f64::INFINITY;
        let mut residual = f64::INFINITY;
        let mut converged = false;
        let mut strain = 0.0;
        let mut max_strain = 0.0;
        let mut iters = 0;
        for it in 0..=settings.max_iter {
            // Accelerations from q_{n+1}.
            for i in 0..n_dof {
                let a_new =
                    (state.q[i] - s0.q[i] - h * s0.v[i] - h * h * (0.5 - beta) * s0.a[i]) / bh2;
                state.a[i] = a_new;
                state.acc[i] = ((1.0 - am) * a_new + am * s0.a[i] - af * s0.acc[i]) / (1.0 - af);
            }
            let info = sys.assemble(model, &state.q, &state.lam, 0.0, 1.0, c_k, true);
            strain = info.strain_energy;
            max_strain = info.max_bending_strain;
            sys.mass_times(&state.acc, mv);
            let mut fref = info.f_int_max;
            let mut rmax = 0.0f64;
            for i in 0..n_dof {
                fref = fref
                    .max(mv[i].abs())
                    .max(sys.ff_grav[i].abs())
                    .max(sys.ff_con[i].abs());
                let r = sys.rr[i] + mv[i];
                rmax = rmax.max(r.abs());
                rhs[i] = -c_k * r + sys.rr_aug[i];
            }
            let mut gmax = 0.0f64;
            for i in n_dof..rhs.len() {
                gmax = gmax.max(sys.rr[i].abs());
                rhs[i] = -sys.rr[i];
            }
            residual = rmax / fref.max(1e-300);
            if !residual.is_finite() {
                break;
            }
            // Round-off floor of the residual: positions carry ε·L, seen through the stiffness EA/l0 and through
            // the inertia c_a·M (relative to the force scale).
            let floor =
                16.0 * f64::EPSILON * (sys.k_max + c_a * sys.m_max) * lscale / fref.max(1e-300);
            if it > 0
                && increment <= tol * lscale
                && residual <= tol.max(floor)
                && gmax <= tol * lscale
            {
                converged = true;
                break;
            }
            if it == settings.max_iter {
                break;
            }
            if let Err(e) = sys.factorize() {
                state.copy_from(s0);
                return Err(e.into());
            }
            sys.solve_in_place(rhs);
            increment = 0.0;
            for i in 0..n_dof {
                state.q[i] += rhs[i];
                increment = increment.max(rhs[i].abs());
            }
            for (k, l) in state.lam.iter_mut().enumerate() {
                *l += rhs[n_dof + k] / c_k;
            }
            iters = it + 1;
            if !increment.is_finite() {
                break;
            }
        }
        if !converged {
            let time = s0.t + h;
            state.copy_from(s0);
            return Err(if residual.is_finite() && increment.is_finite() {
                SolverError::NotConverged {
                    time,
                    iterations: iters,
                    residual,
                    increment,
                }
            } else {
                SolverError::NotFinite { time }
            });
        }
        for i in 0..n_dof {
            state.v[i] = s0.v[i] + h * (1.0 - gamma) * s0.a[i] + h * gamma * state.a[i];
        }
        state.t = s0.t + h;
        // Work of −Gᵀλ along Δq (trapezoidal).
        let mut dw = 0.0;
        for i in 0..n_dof {
            dw -= 0.5 * (self.ff_con_prev[i] + sys.ff_con[i]) * (state.q[i] - s0.q[i]);
        }
        self.energy.work_constraints += dw;
        self.ff_con_prev.copy_from_slice(&sys.ff_con);
        self.book_energies(model, strain);
        self.bending_strain = max_strain;
        Ok(iters)
    }

    /// Advances by `h`, cutting the step in halves when Newton fails. Before every (sub)step `prescribe(model,
    /// state, t_new)` sets the time-dependent constraint data for the end of that substep (motion control).
    /// On error everything — state, energies and the model's constraints — is restored to the call's start.
    pub fn advance(
        &mut self,
        model: &mut Model,
        h: f64,
        prescribe: &mut dyn FnMut(&mut Model, &State, f64),
    ) -> Result<StepStats, SolverError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(SolverError::Setup(format!(
                "time step must be finite and > 0, got {h}"
            )));
        }
        self.start.copy_from(&self.state);
        self.energy_start = self.energy;
        self.ff_con_start.copy_from_slice(&self.ff_con_prev);
        self.constraints_start.clone_from(&model.constraints);
        let t_end = self.state.t + h;
        let mut stats = StepStats::default();
        let mut sub = h;
        let mut depth = 0;
        let eps = 1e-12 * h.max(t_end.abs() * 1e-4);
        while self.state.t < t_end - eps {
            let hh = sub.min(t_end - self.state.t);
            let t_new = self.state.t + hh;
            prescribe(model, &self.state, t_new);
            match self.try_step(model, hh) {
                Ok(it) => {
                    stats.steps += 1;
                    stats.iterations += it;
                }
                Err(e) => {
                    if depth < self.settings.max_cuts {
                        depth += 1;
                        sub = hh / 2.0;
                        stats.cuts += 1;
                    } else {
                        self.state.copy_from(&self.start);
                        self.energy = self.energy_start;
                        self.ff_con_prev.copy_from_slice(&self.ff_con_start);
                        model.constraints.clone_from(&self.constraints_start);
                        return Err(e);
                    }
                }
            }
        }
        self.state.t = t_end;
        self.total.steps += stats.steps;
        self.total.iterations += stats.iterations;
        self.total.cuts += stats.cuts;
        Ok(stats)
    }

    /// Advances only the point masses, exactly (free flight under gravity: q += v h − ½ g h², v −= g h), with the
    /// beams held where they are. For masses that no constraint holds any more, whose motion then no longer
    /// depends on the beams. Energies are booked as usual (the beams' terms stay constant).
    pub fn advance_free_masses(&mut self, model: &Model, h: f64) {
        let g = model.gravity;
        let first = 3 * model.nodes.len();
        let st = &mut self.state;
        for d in first..self.sys.n_dof {
            let is_y = (d - first) % 2 == 1;
            let a = if is_y { -g } else { 0.0 };
            st.q[d] += h * st.v[d] + 0.5 * h * h * a;
            st.v[d] += h * a;
            st.acc[d] = a;
            st.a[d] = a;
        }
        st.t += h;
        self.total.steps += 1;
        let strain = self.energy.strain;
        self.book_energies(model, strain);
    }

    /// Saves the state, energies, counters and the model's constraints, to go back to them with
    /// [`restore_checkpoint`](Self::restore_checkpoint) after a sequence of steps (no allocation).
    pub fn save_checkpoint(&mut self, model: &Model) {
        let c = &mut self.checkpoint;
        c.state.copy_from(&self.state);
        c.energy = self.energy;
        c.total = self.total;
        c.bending_strain = self.bending_strain;
        c.ff_con.copy_from_slice(&self.ff_con_prev);
        c.constraints.clone_from(&model.constraints);
    }

    /// Returns to the last [`save_checkpoint`](Self::save_checkpoint), bit for bit.
    pub fn restore_checkpoint(&mut self, model: &mut Model) {
        let c = &self.checkpoint;
        self.state.copy_from(&c.state);
        self.energy = c.energy;
        self.total = c.total;
        self.bending_strain = c.bending_strain;
        self.ff_con_prev.copy_from_slice(&c.ff_con);
        model.constraints.clone_from(&c.constraints);
    }

    /// Force that constraint `k` exerts on the system (−Gᵀλ restricted to its equations), i.e. the multipliers
    /// with their sign: for a fixed dof this is the support reaction.
    pub fn constraint_multipliers<'a>(&'a self, model: &Model, k: usize) -> &'a [f64] {
        let off = self.sys.lag_offsets[k];
        &self.state.lam[off..off + model.constraints[k].n_eq()]
    }
}
