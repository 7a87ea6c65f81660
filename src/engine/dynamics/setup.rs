//! Building a [`Dynamics`]: one parameter set, [`DynamicsConfig`] (generalized-α coefficients, Newton
//! settings, dissipative forces), and two ways to start — [`DynamicsConfig::start`] from positions and
//! velocities with the consistent initial accelerations and multipliers solved for, and
//! [`DynamicsConfig::resume`] from a saved state and energy record without a solve — on the buffers and the
//! [`System`] of the model, with the energies at the start booked.

use super::{Checkpoint, Dynamics, Energies, GenAlpha, State, StepStats};
use crate::engine::damping::Dissipation;
use crate::engine::error::SolverError;
use crate::engine::model::Model;
use crate::engine::newton::NewtonSettings;
use crate::engine::system::{Coefficients, Parts, System};

/// How a [`Dynamics`] integrates — the generalized-α coefficients, the Newton settings and the dissipative
/// forces (none unless set) — and the constructor of one:
///
/// ```ignore
/// let d = Dynamics::config(GenAlpha::new(0.9), settings).start(&model, 0.0, q0, v0)?;
/// let d = Dynamics::config(ga, settings).dissipation(Some(diss)).start(&model, t0, q0, v0)?;
/// let d = Dynamics::config(ga, settings).resume(&model, state, energy, total)?;
/// ```
#[derive(Clone, Debug)]
pub struct DynamicsConfig {
    /// Generalized-α coefficients.
    pub ga: GenAlpha,
    /// Newton settings of the steps.
    pub settings: NewtonSettings,
    /// Dissipative forces acting in the steps (None: the elastic system; an inactive one counts as None).
    pub dissipation: Option<Dissipation>,
}

impl DynamicsConfig {
    /// Generalized-α `ga` and Newton `settings`, no dissipation.
    pub fn new(ga: GenAlpha, settings: NewtonSettings) -> Self {
        Self {
            ga,
            settings,
            dissipation: None,
        }
    }

    /// With the dissipative forces `d` (see [`Dynamics::set_dissipation`]).
    pub fn dissipation(mut self, d: Option<Dissipation>) -> Self {
        self.dissipation = d.filter(Dissipation::is_active);
        self
    }

    /// A solver for `model` starting at `t0` from positions `q0` and velocities `v0`; computes the consistent
    /// initial accelerations and multipliers (elastic: the dissipation acts from the first step on).
    pub fn start(
        self,
        model: &Model,
        t0: f64,
        q0: Vec<f64>,
        v0: Vec<f64>,
    ) -> Result<Dynamics, SolverError> {
        Dynamics::start(model, t0, q0, v0, self)
    }

    /// Rebuilds a solver from a saved state, energy record and counters (no initial solve): continuing from
    /// it is bit-identical to continuing the solver the state was taken from.
    pub fn resume(
        self,
        model: &Model,
        state: State,
        energy: Energies,
        total: StepStats,
    ) -> Result<Dynamics, SolverError> {
        Dynamics::resume(model, state, energy, total, self)
    }
}

impl Dynamics {
    /// The parameter set of a new solver: `Dynamics::config(ga, settings).start(model, t0, q0, v0)`.
    pub fn config(ga: GenAlpha, settings: NewtonSettings) -> DynamicsConfig {
        DynamicsConfig::new(ga, settings)
    }

    /// [`DynamicsConfig::start`].
    fn start(
        model: &Model,
        t0: f64,
        q0: Vec<f64>,
        v0: Vec<f64>,
        config: DynamicsConfig,
    ) -> Result<Self, SolverError> {
        let n_dof = model.n_dof();
        if q0.len() != n_dof || v0.len() != n_dof {
            return Err(SolverError::Setup(format!(
                "q0/v0 must have {n_dof} entries"
            )));
        }
        let n_lag = model.n_lagrange();
        let state = State {
            t: t0,
            q: q0,
            v: v0,
            a: vec![0.0; n_dof],
            acc: vec![0.0; n_dof],
            lam: vec![0.0; n_lag],
        };
        let mut d = Self::with_state(
            model,
            state,
            Energies::default(),
            StepStats::default(),
            &config,
        )?;
        // Consistent accelerations: [M Gᵀ; G 0] [q̈; λ] = [f_ext − f_int; −κ].
        let zeros = vec![0.0; n_lag];
        let (sys, st, rhs) = (&mut d.sys, &mut d.state, &mut d.rhs);
        sys.assemble(
            model,
            &st.q,
            &zeros,
            &Coefficients::INERTIA,
            Parts::ResidualAndMatrix,
        )
        .map_err(|e| e.at(t0))?;
        for i in 0..n_dof {
            rhs[i] = -sys.rr[i];
        }
        for (k, c) in model.constraints.iter().enumerate() {
            let off = n_dof + sys.lag_offsets[k];
            let mut kappa = [0.0; 2];
            if c.is_active() {
                c.velocity_terms(&st.q, &st.v, &mut kappa);
            }
            for eq in 0..c.n_eq() {
                rhs[off + eq] = -kappa[eq];
            }
        }
        sys.add_augmented_rhs(model, &st.q, &Coefficients::INERTIA, rhs);
        sys.factorize()?;
        sys.solve_in_place(rhs);
        st.acc.copy_from_slice(&rhs[..n_dof]);
        st.a.copy_from_slice(&rhs[..n_dof]);
        st.lam.copy_from_slice(&rhs[n_dof..]);
        if rhs.iter().any(|v| !v.is_finite()) {
            return Err(SolverError::NotFinite { time: t0 });
        }
        // Energies at the start.
        let strain = d.evaluate_state(model)?;
        d.book_energies(strain);
        d.energy.initial = d.energy.mechanical();
        d.energy.work_constraints = 0.0;
        d.set_dissipation(config.dissipation);
        Ok(d)
    }

    /// [`DynamicsConfig::resume`].
    fn resume(
        model: &Model,
        state: State,
        energy: Energies,
        total: StepStats,
        config: DynamicsConfig,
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
        let mut d = Self::with_state(model, state, energy, total, &config)?;
        d.evaluate_state(model)?;
        d.set_dissipation(config.dissipation);
        Ok(d)
    }

    /// Evaluates the current state (residual only, unit stiffness) into what a step continues from: the
    /// artificial energy, the constraint forces and the largest bending strain; returns the strain energy.
    fn evaluate_state(&mut self, model: &Model) -> Result<f64, SolverError> {
        let t = self.state.t;
        let info = self
            .sys
            .assemble(
                model,
                &self.state.q,
                &self.state.lam,
                &Coefficients::UNIT_STIFFNESS,
                Parts::Residual,
            )
            .map_err(|e| e.at(t))?;
        self.artificial = info.artificial_energy;
        self.ff_con_prev.copy_from_slice(&self.sys.ff_con);
        self.bending_strain = info.max_bending_strain;
        Ok(info.strain_energy)
    }

    /// The solver around `state` with its buffers; nothing evaluated yet.
    fn with_state(
        model: &Model,
        state: State,
        energy: Energies,
        total: StepStats,
        config: &DynamicsConfig,
    ) -> Result<Self, SolverError> {
        let sys = System::new(model)?;
        let n = sys.n_dof + sys.n_lag;
        let checkpoint = Checkpoint {
            state: state.clone(),
            energy,
            total,
            bending_strain: 0.0,
            artificial: 0.0,
            ff_con: vec![0.0; sys.n_dof],
            constraints: model.constraints.clone(),
        };
        Ok(Self {
            ga: config.ga,
            settings: config.settings,
            ff_con_prev: vec![0.0; sys.n_dof],
            rhs: vec![0.0; n],
            mv: vec![0.0; sys.n_dof],
            dissipation: None,
            reuse_factorization: false,
            diss_buf: [
                vec![0.0; sys.n_dof],
                vec![0.0; sys.n_dof],
                vec![0.0; sys.n_dof],
            ],
            sys,
            prev: state.clone(),
            state,
            energy,
            bending_strain: 0.0,
            artificial: 0.0,
            total,
            call_start: checkpoint.clone(),
            saved: checkpoint,
        })
    }

    /// Sets the dissipative forces (None: none, the default) from the next step on. They act implicitly in
    /// the steps (at v_{n+1}); the initial accelerations of [`DynamicsConfig::start`] are always the elastic ones:
    /// initial velocities with local bending rates between the nodes (a fitted profile) would otherwise give
    /// the short elements' overdamped high modes (β ω ≫ 1) accelerations of 10⁵ rad/s².
    pub fn set_dissipation(&mut self, d: Option<Dissipation>) {
        self.dissipation = d.filter(Dissipation::is_active);
    }
}
