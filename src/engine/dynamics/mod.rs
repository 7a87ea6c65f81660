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
//! non-dissipative (trapezoidal); ABAQUS' default HHT α = −0.05 has the same high-frequency damping as
//! ρ∞ = (1 + α)/(1 − α) = 0.905.
//! Newton–Raphson (the shared driver of `newton.rs`) runs on the consistent tangent in q_{n+1} and λ; a failed
//! step is cut in halves up to `max_cuts` times, and if it still fails everything is restored from a
//! [`Checkpoint`] taken at the call's start and a typed error returned. Callers use the same checkpoint type
//! to roll back a sequence of calls.
//!
//! Every step books the energies: kinetic ½vᵀMv (beams and masses), strain, gravitational potential, and the
//! work done by the constraint forces −Gᵀλ along the path (trapezoidal in q), so that
//! `E_kin + E_strain + E_pot − E_0 − W_constraints` measures the integrator's energy error.

//!
//! Stages, one file each: the run's values and checkpoints (state.rs) → building a solver from a
//! [`DynamicsConfig`] (setup.rs) → one step as a Newton problem (step.rs) → here: the stepping with cuts and
//! rollback, velocity projection, releases, checkpoints and the accessors.

mod setup;
mod state;
mod step;

pub use self::setup::DynamicsConfig;
pub use self::state::{Checkpoint, Energies, GenAlpha, State, StepStats};

use super::damping::Dissipation;
use super::error::SolverError;
use super::model::Model;
use super::newton::NewtonSettings;
use super::system::{Coefficients, Parts, System};

/// The end of an `advance` is reached when the time is within this fraction of the step of it (round-off of
/// the substeps' sum)…
const END_OF_CALL_REL_STEP: f64 = 1e-12;
/// …or, for a tiny step late in a run, within 1e-4 · 1e-12 ≈ 1e-16 of t_end itself (the round-off of t_end).
const END_OF_CALL_REL_TIME: f64 = 1e-4;

/// The dynamic solver with its state.
///
/// The fields `state`, `energy`, `bending_strain` and `total` are public for the callers that read them
/// directly; new code uses the accessors [`state`](Self::state), [`energies`](Self::energies),
/// [`bending_strain`](Self::bending_strain) and [`stats`](Self::stats). Writing them bypasses the energy
/// bookkeeping.
#[derive(Clone, Debug)]
pub struct Dynamics {
    ga: GenAlpha,
    settings: NewtonSettings,
    sys: System,
    /// The current state (read it with [`state`](Self::state)).
    pub(crate) state: State,
    /// The energy record (read it with [`energies`](Self::energies)).
    pub(crate) energy: Energies,
    /// Largest bending strain in the current configuration.
    pub(crate) bending_strain: f64,
    /// The artificial (hourglass) part of `energy.strain` in the current configuration (continuum pole).
    artificial: f64,
    /// Statistics of the whole run.
    pub(crate) total: StepStats,
    /// Constraint forces Gᵀλ at the current state (for the trapezoidal work of the next step).
    ff_con_prev: Vec<f64>,
    /// The state at the start of the step being solved (the recursion's t_n).
    prev: State,
    /// Rollback of a failed `advance`, and the caller's checkpoint of `save_checkpoint`.
    call_start: Checkpoint,
    saved: Checkpoint,
    // Scratch, allocated once.
    rhs: Vec<f64>,
    mv: Vec<f64>,
    /// Dissipative forces (None: the elastic system) and their scratch: v_{n+1}, damping and friction
    /// forces at the end and at the start of a step.
    dissipation: Option<Dissipation>,
    diss_buf: [Vec<f64>; 3],
    /// Whether Newton may solve a correction with the factorisation of the one before once the increments
    /// are small (modified Newton; beam models; see [`set_factorization_reuse`](Self::set_factorization_reuse)).
    reuse_factorization: bool,
}

impl Dynamics {
    /// Lets Newton solve a correction with the factorisation of the correction before once that one was below
    /// 1e-4 of the length scale (beam models only): a modified-Newton step whose error is of the order of that
    /// increment times the correction, far below the tolerance, and one assembly of the matrix and one
    /// factorisation fewer in most time steps. Off (the default): every correction with the matrix of its own
    /// iterate. Either way a step ends on the same convergence test.
    pub fn set_factorization_reuse(&mut self, on: bool) {
        self.reuse_factorization = on;
    }

    /// Whether Newton may reuse a factorisation ([`set_factorization_reuse`](Self::set_factorization_reuse)).
    pub fn factorization_reuse(&self) -> bool {
        self.reuse_factorization
    }

    /// The dissipative forces, if any.
    pub fn dissipation(&self) -> Option<&Dissipation> {
        self.dissipation.as_ref()
    }

    /// The current state.
    pub fn state(&self) -> &State {
        &self.state
    }

    /// The energy record.
    pub fn energies(&self) -> &Energies {
        &self.energy
    }

    /// Largest bending strain in the current configuration.
    pub fn bending_strain(&self) -> f64 {
        self.bending_strain
    }

    /// The artificial (hourglass) energy of a continuum pole in the current configuration (J): the part of
    /// `energies().strain` that is not the Neo-Hookean strain energy (0 for beams). ABAQUS users check that it
    /// stays under ~1 % of the strain energy.
    pub fn artificial_energy(&self) -> f64 {
        self.artificial
    }

    /// Counters of the whole run.
    pub fn stats(&self) -> StepStats {
        self.total
    }

    /// The generalized-α coefficients.
    pub fn gen_alpha(&self) -> &GenAlpha {
        &self.ga
    }

    /// The Newton settings.
    pub fn settings(&self) -> &NewtonSettings {
        &self.settings
    }

    /// The Newton settings, to change them between calls.
    pub fn settings_mut(&mut self) -> &mut NewtonSettings {
        &mut self.settings
    }

    /// The assembled system (pattern, factorisation, loads) of the last step.
    pub fn system(&self) -> &System {
        &self.sys
    }

    /// Projects the velocities onto the velocity-level constraints `G v = w` with the least change in kinetic
    /// energy (a perfectly plastic impulsive start): `[M Gᵀ; G 0] [v⁺; μ] = [M v; w]`. `w` has one entry per
    /// multiplier (−∂g/∂t; zero for scleronomic constraints). Recomputes accelerations and energies.
    pub fn project_velocities(&mut self, model: &Model, w: &[f64]) -> Result<(), SolverError> {
        let n_dof = self.sys.n_dof;
        let zeros = vec![0.0; self.sys.n_lag];
        let (sys, st, rhs) = (&mut self.sys, &mut self.state, &mut self.rhs);
        sys.assemble(
            model,
            &st.q,
            &zeros,
            &Coefficients::INERTIA,
            Parts::ResidualAndMatrix,
        )
        .map_err(|e| e.at(st.t))?;
        sys.mass_times(&st.v, &mut self.mv);
        rhs[..n_dof].copy_from_slice(&self.mv);
        rhs[n_dof..].copy_from_slice(w);
        sys.add_augmented_rhs(model, &st.q, &Coefficients::INERTIA, rhs);
        sys.factorize()?;
        sys.solve_in_place(rhs);
        if rhs.iter().any(|v| !v.is_finite()) {
            return Err(SolverError::NotFinite { time: st.t });
        }
        st.v.copy_from_slice(&rhs[..n_dof]);
        let fresh = DynamicsConfig {
            ga: self.ga,
            settings: self.settings,
            dissipation: self.dissipation.take(),
        }
        .start(
            model,
            self.state.t,
            self.state.q.clone(),
            self.state.v.clone(),
        )?;
        *self = Self {
            total: self.total,
            reuse_factorization: self.reuse_factorization,
            ..fresh
        };
        Ok(())
    }

    fn book_energies(&mut self, strain: f64) {
        let (sys, v) = (&self.sys, &self.state.v);
        (self.energy.kinetic_beams, self.energy.kinetic_masses) = sys.kinetic_energies(v);
        self.energy.strain = strain;
        self.energy.potential = -sys
            .ff_grav
            .iter()
            .zip(&self.state.q)
            .map(|(f, q)| f * q)
            .sum::<f64>();
        if sys.potential_offset != 0.0 {
            self.energy.potential += sys.potential_offset;
        }
    }

    /// Deactivates constraint `k` between steps (connector failure / release): its multipliers become zero and
    /// its force stops doing work from now on.
    pub fn release(&mut self, model: &mut Model, k: usize) {
        model.constraints[k].set_active(false);
        let off = self.sys.lag_offsets[k];
        for eq in 0..model.constraints[k].n_eq() {
            self.state.lam[off + eq] = 0.0;
        }
        // The current state was accepted by a step (or built), so its elements evaluate: no error here.
        let _ = self.sys.assemble(
            model,
            &self.state.q,
            &self.state.lam,
            &Coefficients::UNIT_STIFFNESS,
            Parts::Residual,
        );
        self.ff_con_prev.copy_from_slice(&self.sys.ff_con);
    }

    /// Advances by `h`, cutting the step in halves when Newton fails. Before every (sub)step `prescribe(model,
    /// state, t_new)` sets the time-dependent constraint data for the end of that substep (motion control).
    /// On error everything — state, energies, counters and the model's constraints — is restored to the call's
    /// start.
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
        let mut start = std::mem::replace(&mut self.call_start, Checkpoint::empty());
        self.save(model, &mut start);
        let result = self.advance_steps(model, h, prescribe);
        if result.is_err() {
            self.restore(model, &start);
        }
        self.call_start = start;
        result
    }

    /// The stepping loop of [`advance`](Self::advance), without the rollback.
    fn advance_steps(
        &mut self,
        model: &mut Model,
        h: f64,
        prescribe: &mut dyn FnMut(&mut Model, &State, f64),
    ) -> Result<StepStats, SolverError> {
        let t_end = self.state.t + h;
        let mut stats = StepStats::default();
        let mut sub = h;
        let mut depth = 0;
        let eps = END_OF_CALL_REL_STEP * h.max(t_end.abs() * END_OF_CALL_REL_TIME);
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
        let st = &mut self.state;
        for k in 0..model.masses.len() {
            for (d, a) in model.mass_dofs(k).into_iter().zip([0.0, -g]) {
                st.q[d] += h * st.v[d] + 0.5 * h * h * a;
                st.v[d] += h * a;
                st.acc[d] = a;
                st.a[d] = a;
            }
        }
        st.t += h;
        self.total.steps += 1;
        let strain = self.energy.strain;
        self.book_energies(strain);
    }

    /// Saves the state, energies, counters and the model's constraints into `c` (no allocation).
    pub fn save(&self, model: &Model, c: &mut Checkpoint) {
        c.state.copy_from(&self.state);
        c.energy = self.energy;
        c.total = self.total;
        c.bending_strain = self.bending_strain;
        c.artificial = self.artificial;
        c.ff_con.copy_from_slice(&self.ff_con_prev);
        c.constraints.clone_from(&model.constraints);
    }

    /// Returns to checkpoint `c`, bit for bit (no allocation).
    pub fn restore(&mut self, model: &mut Model, c: &Checkpoint) {
        self.state.copy_from(&c.state);
        self.energy = c.energy;
        self.total = c.total;
        self.bending_strain = c.bending_strain;
        self.artificial = c.artificial;
        self.ff_con_prev.copy_from_slice(&c.ff_con);
        model.constraints.clone_from(&c.constraints);
    }

    /// Saves a checkpoint inside the solver, to go back to it with
    /// [`restore_checkpoint`](Self::restore_checkpoint) after a sequence of steps (no allocation after the
    /// first call). The same as [`save`](Self::save) into a [`Checkpoint`] the solver keeps.
    pub fn save_checkpoint(&mut self, model: &Model) {
        let mut saved = std::mem::replace(&mut self.saved, Checkpoint::empty());
        self.save(model, &mut saved);
        self.saved = saved;
    }

    /// Returns to the last [`save_checkpoint`](Self::save_checkpoint) (the start, if none), bit for bit.
    pub fn restore_checkpoint(&mut self, model: &mut Model) {
        let saved = std::mem::replace(&mut self.saved, Checkpoint::empty());
        self.restore(model, &saved);
        self.saved = saved;
    }

    /// Force that constraint `k` exerts on the system (−Gᵀλ restricted to its equations), i.e. the multipliers
    /// with their sign: for a fixed dof this is the support reaction.
    pub fn constraint_multipliers<'a>(&'a self, model: &Model, k: usize) -> &'a [f64] {
        let off = self.sys.lag_offsets[k];
        &self.state.lam[off..off + model.constraints[k].n_eq()]
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Dof, TubeSection};
    use super::*;

    /// A clamped tube swinging from a velocity in its first mode (a large deflection) for 0.3 s, with and
    /// without factorisation reuse: the same steps, the same iterations but for a few, states that agree within
    /// the tolerance.
    #[test]
    fn modified_newton_keeps_the_solution_to_the_tolerance() {
        let sec = TubeSection {
            r_out: 0.02,
            wall: 0.0025,
            e: 37.5e9,
            nu: 0.3,
            rho: 1900.0,
        };
        let l = 4.2;
        let n = 20;
        let run = |reuse: bool| {
            let mut m = Model::new(9.81);
            let nodes = m.add_beam([0.0, 0.0], [l, 0.0], n, &sec);
            m.clamp(nodes[0]);
            let mut v0 = vec![0.0; m.n_dof()];
            for (i, &nd) in nodes.iter().enumerate() {
                let s = i as f64 / n as f64;
                v0[m.dof_of(nd, Dof::Y)] = 12.0 * s * s * (3.0 - s) / 2.0;
                v0[m.dof_of(nd, Dof::Theta)] = 12.0 * (6.0 * s - 3.0 * s * s) / 2.0 / l;
            }
            let settings = NewtonSettings {
                tol: 1e-10,
                length_scale: l,
                ..NewtonSettings::default()
            };
            let q0 = m.reference_q();
            let mut d = Dynamics::config(GenAlpha::new(0.9), settings)
                .start(&m, 0.0, q0, v0)
                .unwrap();
            assert!(!d.factorization_reuse(), "off by default");
            d.set_factorization_reuse(reuse);
            for _ in 0..300 {
                d.advance(&mut m, 1e-3, &mut |_, _, _| {}).unwrap();
            }
            let tip = m.dof_of(*nodes.last().unwrap(), Dof::Y);
            (d.state().q.clone(), d.state().q[tip], d.stats())
        };
        let (q_full, tip_full, s_full) = run(false);
        let (q_mod, _, s_mod) = run(true);
        let dq = q_full
            .iter()
            .zip(&q_mod)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        println!(
            "tip {tip_full:.6} m; max |Δq| {dq:.2e}; iterations {} (full) vs {} (modified), {} steps",
            s_full.iterations, s_mod.iterations, s_full.steps
        );
        assert!(tip_full.abs() > 0.5, "a large deflection: {tip_full}");
        assert_eq!((s_full.steps, s_full.cuts), (s_mod.steps, s_mod.cuts));
        assert!(s_mod.iterations <= s_full.iterations + s_full.steps / 10);
        // Within the Newton tolerance tol · L (4.2e-10 m here; measured 4e-12 over the 300 steps).
        assert!(dq < 1e-10 * l, "{dq:e}");
        assert!(dq > 0.0, "the modified corrections differ");
    }
}
