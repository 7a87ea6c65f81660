//! The values of a dynamic run: the generalized-α coefficients, the state (positions, velocities,
//! pseudo-accelerations, accelerations, multipliers), the energy record, the step counters, and the
//! [`Checkpoint`] that saves all a run changes for a rollback.

use super::Dynamics;
use crate::engine::model::Model;
use crate::engine::Constraint;

/// Generalized-α coefficients.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GenAlpha {
    /// Spectral radius at infinite frequency ρ∞ ∈ [0, 1] (1: no numerical damping).
    pub rho_inf: f64,
    /// α_m = (2ρ∞ − 1)/(ρ∞ + 1).
    pub alpha_m: f64,
    /// α_f = ρ∞/(ρ∞ + 1).
    pub alpha_f: f64,
    /// β = ¼(1 − α_m + α_f)².
    pub beta: f64,
    /// γ = ½ − α_m + α_f.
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
}

/// The dynamic state.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// Time (s).
    pub t: f64,
    /// Positions/rotations (n_dof).
    pub q: Vec<f64>,
    /// Velocities (n_dof).
    pub v: Vec<f64>,
    /// Pseudo-accelerations of the generalized-α recursion (n_dof).
    pub a: Vec<f64>,
    /// Accelerations (n_dof).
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
    /// Kinetic energy of the elements.
    pub kinetic_beams: f64,
    /// Kinetic energy of the point masses.
    pub kinetic_masses: f64,
    /// Strain energy.
    pub strain: f64,
    /// Gravitational potential energy.
    pub potential: f64,
    /// Work done on the system by the constraint forces since the start.
    pub work_constraints: f64,
    /// Kinetic + strain + potential at the start.
    pub initial: f64,
    /// Energy dissipated by material damping since the start (≥ 0; see `damping.rs`).
    pub work_damping: f64,
    /// Energy dissipated by friction since the start (≥ 0).
    pub work_friction: f64,
}

impl Energies {
    /// Kinetic + strain + potential.
    pub fn mechanical(&self) -> f64 {
        self.kinetic_beams + self.kinetic_masses + self.strain + self.potential
    }
    /// Balance residual: mechanical − initial − constraint work (zero for an exact integrator).
    pub fn residual(&self) -> f64 {
        self.mechanical() - self.initial - self.work_constraints
            + self.work_damping
            + self.work_friction
    }
}

/// Counters of an `advance`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepStats {
    /// Time steps taken (after cutting).
    pub steps: usize,
    /// Newton iterations of the steps taken.
    pub iterations: usize,
    /// Step halvings.
    pub cuts: usize,
}

/// A saved copy of everything a run changes — state, energies, counters, the constraint forces of the last
/// step (for the work of the next) and the model's constraints — in buffers allocated once:
/// [`Dynamics::save`] into it and [`Dynamics::restore`] from it never allocate after the first save.
#[derive(Clone, Debug)]
pub struct Checkpoint {
    pub(super) state: State,
    pub(super) energy: Energies,
    pub(super) total: StepStats,
    pub(super) bending_strain: f64,
    pub(super) artificial: f64,
    pub(super) ff_con: Vec<f64>,
    pub(super) constraints: Vec<Constraint>,
}

impl Checkpoint {
    /// The checkpoint of `d` and `model` now.
    pub fn new(d: &Dynamics, model: &Model) -> Self {
        Self {
            state: d.state.clone(),
            energy: d.energy,
            total: d.total,
            bending_strain: d.bending_strain,
            artificial: d.artificial,
            ff_con: d.ff_con_prev.clone(),
            constraints: model.constraints.clone(),
        }
    }

    /// The saved state.
    pub fn state(&self) -> &State {
        &self.state
    }

    /// A checkpoint with no buffers (allocates nothing): a placeholder while the real one is in use.
    pub(super) fn empty() -> Self {
        Self {
            state: State {
                t: 0.0,
                q: Vec::new(),
                v: Vec::new(),
                a: Vec::new(),
                acc: Vec::new(),
                lam: Vec::new(),
            },
            energy: Energies::default(),
            total: StepStats::default(),
            bending_strain: 0.0,
            artificial: 0.0,
            ff_con: Vec::new(),
            constraints: Vec::new(),
        }
    }
}
