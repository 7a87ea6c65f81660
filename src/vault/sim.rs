//! One vault (Drücker et al. 2018, sections 2.3–2.4): the [`Vault`] — its initial state (the paper's initial
//! conditions, with the pre-simulated pole velocity) and the stepping loop that advances it through the
//! control of Eq. (3)–(4), the release and the flight. The jobs the loop calls live in their own files: `rig`
//! (the engine model), `presim`, `sensor`, `control` (the control law), `events`, `outputs`, `state`.
//! This is the Rust API that the FMU exposes unchanged.
//!
//! Geometry: global x–y at the box, x in the run direction, y up. The pole starts straight at the chord angle
//! φ0 leaning back towards the vaulter (tip at (−L cos φ0, L sin φ0)); node 0 is the base, node n the tip.
//!
//! Time: a vault never takes a step that its clock cannot resolve. At construction and on every call the time
//! resolution (the spacing of f64 values, ulp) at the times involved must be at most [`TIME_RESOLUTION`] of
//! the solver time step, and every call does a bounded number of internal steps (each with a bounded number
//! of Newton iterations and step cuts), so every call returns.

use super::clock::check_time_resolution;
use super::control::{Control, Phase, TargetQuery, EVENT_SNAP};
use super::error::{solver_err, VaultError};
use super::events::event_step;
use super::input::{check_relative_position, External, InputSample};
use super::limiter::{LimitSearch, Limiter, Next, Trial};
use super::outputs::{Metrics, OutputSources, Outputs};
use super::params::{MotionSource, PoleVelocity, VaultParams};
use super::presim::{apply_profile, presimulate, PoleProfile};
use super::reference::ReferenceVault;
use super::rig::{set_connector_target, settings, Rig};
use super::sensor::{pole_angle, Sensor, TrackingFilter};
use super::serial::{Reader, Writer};
use super::snapshot::{Records, Snapshot};
use super::state::{self, Body};
use crate::engine::{
    Checkpoint, Dof, Dynamics, Energies, GenAlpha, Model, SolverError, State, StepStats,
};

/// The solver steps in blocks of this many steps of `solver.timeStep` (see [`Vault::advance`]): an event
/// that ends a step early spreads the rest of its block over equal steps.
pub const BLOCK_STEPS: usize = 10;

/// Category of a log message produced while advancing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LogKind {
    /// Pole release, phase switch, h_max reached.
    Events,
    /// Newton statistics, step cuts.
    Solver,
}

/// One vault simulation.
#[derive(Clone, Debug)]
pub struct Vault {
    pub(crate) params: VaultParams,
    pub(crate) reference: ReferenceVault,
    pub(crate) rig: Rig,
    pub(crate) dynamics: Dynamics,
    pub(crate) ext: External,
    pub(crate) control: Control,
    pub(crate) filter: TrackingFilter,
    pub(crate) metrics: Metrics,
    pub(crate) profile: Option<PoleProfile>,
    pub(crate) out: Outputs,
    /// The start of the time grid: the solver's steps are counted from it (see [`Vault::advance`]).
    pub(crate) grid_origin: f64,
    /// After a call that ended between two grid steps: the vault at the last grid step (what the next call
    /// continues from), while `self` is the partial step from there to the end of the call (what the outputs
    /// show). See [`Vault::advance`].
    pub(crate) anchor: Option<Box<Snapshot>>,
    /// The snapshot at the start of a call (its buffers kept for the next call).
    pub(crate) spare: Option<Box<Snapshot>>,
}

impl Vault {
    /// Builds the initial state of a vault (section 2.4): pole straight at `pole.initialAngle`, base pinned,
    /// the mass at the reference take-off position in x2–y2 with the take-off velocity, and the pole either at
    /// rest or with the pre-simulated velocity profile.
    pub fn new(params: VaultParams, reference: ReferenceVault) -> Result<Self, VaultError> {
        let rel0 = reference.takeoff_com();
        Self::new_at(params, reference, rel0, 0.0)
    }

    /// [`new`](Self::new) with the mass starting at `rel0` in x2–y2 instead of the reference take-off posture
    /// (an external driver's own starting posture), and the take-off at time `t0` instead of 0 (every time the
    /// vault reports is then on that clock; `t0` must resolve the solver time step, see the module header).
    pub fn new_at(
        params: VaultParams,
        reference: ReferenceVault,
        rel0: [f64; 2],
        t0: f64,
    ) -> Result<Self, VaultError> {
        params.validate()?;
        check_relative_position(rel0)?;
        check_time_resolution("t0", t0, params.solver_time_step)?;
        let mut v0 = [
            params.vaulter_takeoff_speed * params.vaulter_takeoff_angle.cos(),
            params.vaulter_takeoff_speed * params.vaulter_takeoff_angle.sin(),
        ];
        if params.vaulter_plant_loss > 0.0 {
            // The plant takes its fraction of the take-off kinetic energy before the pole takes the mass up.
            let k = params.plant_velocity_factor();
            v0 = v0.map(|c| c * k);
        }
        let e = params.pole_modulus()?;
        let profile = match params.pole_initial_velocity {
            PoleVelocity::AtRest => None,
            PoleVelocity::Presimulated => Some(presimulate(&params, e, rel0, v0)?),
        };
        let rig = Rig::new(&params, e, 1.0, rel0)?;
        let (model, mass_dofs) = (&rig.model, rig.mass_dofs);
        let q0 = model.reference_q();
        let mut vel = vec![0.0; model.n_dof()];
        if let Some(pr) = &profile {
            apply_profile(model, &params, pr, &mut vel);
        }
        vel[mass_dofs[0]] = v0[0];
        vel[mass_dofs[1]] = v0[1];
        let ga = GenAlpha::new(params.solver_rho_inf);
        let mut dynamics = Dynamics::config(ga, settings(&params))
            .start(model, t0, q0, vel)
            .map_err(solver_err("take-off", t0))?;
        // The losses act from the first step on (implicitly: v_{n+1} in the step), not in the initial
        // accelerations: the pre-simulated velocities carry local bending rates between the nodes, which the
        // stiffness-proportional damping of the short elements' high modes (β ω ≫ 1) would turn into
        // accelerations of 10⁵ rad/s² at the start.
        dynamics.set_dissipation(super::losses::dissipation(&params, model));
        // The connector takes up the mass at take-off: project onto G v = 0 (an impulsive, plastic start; with
        // the pre-simulated profile the correction is small).
        let w = vec![0.0; model.n_lagrange()];
        dynamics
            .project_velocities(model, &w)
            .map_err(solver_err("take-off", t0))?;
        let y0 = dynamics.state().q[mass_dofs[1]];
        let x0 = dynamics.state().q[mass_dofs[0]];
        let mut v = Self {
            params,
            reference,
            rig,
            dynamics,
            ext: External::at_rest(rel0, t0),
            control: Control::start(),
            filter: TrackingFilter::start(t0, 0.0, 0.0),
            metrics: Metrics::start(x0, y0),
            profile,
            out: Outputs::default(),
            grid_origin: t0,
            anchor: None,
            spare: None,
        };
        let z = v.raw_sensor();
        // Start on the steady state of a ramp with the initial rate (estimate = reading).
        v.filter = TrackingFilter::start(t0, z.phi, z.dphi);
        v.update_outputs();
        Ok(v)
    }

    /// The parameters.
    pub fn params(&self) -> &VaultParams {
        &self.params
    }

    /// The reference vault that drives the relative motion.
    pub fn reference(&self) -> &ReferenceVault {
        &self.reference
    }

    /// The pre-simulated pole profile (None when the pole starts at rest).
    pub fn pole_profile(&self) -> Option<&PoleProfile> {
        self.profile.as_ref()
    }

    /// The vault's time.
    pub fn time(&self) -> f64 {
        self.dynamics.state().t
    }

    /// The engine's state (positions, velocities, multipliers).
    pub fn state(&self) -> &State {
        self.dynamics.state()
    }

    /// The engine's energy record.
    pub fn energies(&self) -> &Energies {
        self.dynamics.energies()
    }

    /// The engine behind the vault (model and dynamic solver), for diagnostics and benchmarks.
    pub fn engine(&self) -> (&Model, &Dynamics) {
        (&self.rig.model, &self.dynamics)
    }

    /// Solver counters of the whole run.
    pub fn solver_stats(&self) -> StepStats {
        self.dynamics.stats()
    }

    /// The outputs at the current time.
    pub fn outputs(&self) -> &Outputs {
        &self.out
    }

    /// Whether the vault has released and passed its apex (nothing more to learn).
    pub fn finished(&self) -> bool {
        self.control.apex_logged
    }

    /// Sets the external relative motion (used when `vaulter.motionSource` is external) at the current time
    /// t_c: the line (x_rel, y_rel) + (dx_rel, dy_rel)·(t − t_c) in the tip frame x2–y2, which the connector
    /// joins smoothly from the motion it enforced until now (see [`External`]); `release` = true makes the
    /// connector fail at the start of the next step. After the release the inputs are not used and not checked.
    pub fn set_external_input(
        &mut self,
        x_rel: f64,
        y_rel: f64,
        dx_rel: f64,
        dy_rel: f64,
        release: bool,
    ) -> Result<(), VaultError> {
        self.set_external(
            x_rel,
            y_rel,
            [Some(dx_rel), Some(dy_rel)],
            [None, None],
            release,
        )
    }

    /// [`set_external_input`](Self::set_external_input) with, per input, the rate given (`Some`) or not
    /// (`None`: predicted from the positions set at the last communication points, see [`External`]) and,
    /// with a rate, the second derivative (`Some`: the motion from t_c is u + u′ s + u″ s²/2, until the next
    /// sample).
    pub fn set_external(
        &mut self,
        x_rel: f64,
        y_rel: f64,
        rate: [Option<f64>; 2],
        acc: [Option<f64>; 2],
        release: bool,
    ) -> Result<(), VaultError> {
        if self.control.phase == Phase::Flight {
            // Released: nothing of the inputs is used any more.
            return Ok(());
        }
        for (name, v) in [
            ("input.xRel", x_rel),
            ("input.yRel", y_rel),
            ("der(input.xRel)", rate[0].unwrap_or(0.0)),
            ("der(input.yRel)", rate[1].unwrap_or(0.0)),
            ("the second derivative of input.xRel", acc[0].unwrap_or(0.0)),
            ("the second derivative of input.yRel", acc[1].unwrap_or(0.0)),
        ] {
            if !v.is_finite() {
                return Err(VaultError::InvalidInput {
                    name,
                    msg: format!("not finite: {v}"),
                });
            }
        }
        check_relative_position([x_rel, y_rel])?;
        let t = self.time();
        self.ext.set(t, [x_rel, y_rel], rate, acc, release);
        Ok(())
    }

    /// Sets the external inputs from a driver's sample (value and, where given, its derivatives; see
    /// [`InputSample`]): the sample's polynomial at the vault's time is handed to the predictor, as
    /// [`set_external`](Self::set_external) does with its arguments.
    pub fn set_inputs(&mut self, sample: &InputSample) -> Result<(), VaultError> {
        let mut s = *sample;
        s.advance_to(self.time());
        self.set_external(
            s.value[0],
            s.value[1],
            s.rates(),
            s.accelerations(),
            s.release,
        )
    }

    /// Advances to `t_end`. On error the state is exactly as before the call.
    ///
    /// THE time grid: the solver's steps do not depend on the times the vault is advanced to. They are the
    /// steps of [`BLOCK_STEPS`]-step blocks from the start time t0: within the block that ends at
    /// t0 + k·[`BLOCK_STEPS`]·solver.timeStep, equal steps of at most solver.timeStep to its end — the steps
    /// t0 + j·solver.timeStep — except where an event (the switch, the release) ends a step early: the rest of
    /// its block is then split into equal steps (no sliver step: the generalized-α recursions want
    /// neighbouring steps of similar size). A call that ends on one of these steps (within 10⁻⁹ of the
    /// solver step) stops there, so every sequence of calls at such times gives the same vault bit for bit.
    ///
    /// A call that ends between two steps of the grid (an off-grid communication point, or one closer than a
    /// solver step to the last) keeps the vault at the last grid step (the anchor) and takes a partial step
    /// from there to `t_end`, which is what the outputs, [`time`](Self::time) and a serialized state show;
    /// the next call drops it and continues from the anchor. A partial step therefore never changes the
    /// trajectory: communication steps shorter than solver.timeStep show the motion within the grid step
    /// (each point one partial step from the last grid step) and do not refine the integration. After the
    /// apex the mass only falls and the pole is frozen: the anchor stays at the apex and every call is one
    /// closed-form step from it. With an external driver, inputs set at a partial step hold from the anchor
    /// on (the connector is enforced at the ends of the steps); a release asked there keeps the partial step
    /// (the release happens at that time).
    pub fn advance(
        &mut self,
        t_end: f64,
        log: &mut dyn FnMut(LogKind, &str),
    ) -> Result<(), VaultError> {
        let t0 = self.time();
        if !(t_end.is_finite() && t_end >= t0) {
            return Err(VaultError::InvalidInput {
                name: "t_end",
                msg: format!("{t_end} is before the time {t0}"),
            });
        }
        check_time_resolution("t_end", t_end, self.params.solver_time_step)?;
        let spare = self.spare.take();
        let start = self.save_into(spare);
        let anchor = self.anchor.take();
        let a = self.dynamics.stats();
        let result = self.advance_from(anchor.as_deref(), t_end, log);
        match result {
            Ok(new_anchor) => {
                let b = self.dynamics.stats();
                log(
                    LogKind::Solver,
                    &format!(
                        "t = {t0:.6} → {t_end:.6} s: {} steps, {} Newton iterations, {} step cuts",
                        b.steps.saturating_sub(a.steps),
                        b.iterations.saturating_sub(a.iterations),
                        b.cuts.saturating_sub(a.cuts)
                    ),
                );
                self.anchor = new_anchor;
                self.spare = Some(start);
                Ok(())
            }
            Err(e) => {
                self.restore_snapshot(&start);
                self.anchor = anchor;
                self.spare = Some(start);
                Err(e)
            }
        }
    }

    /// The vault's records besides the engine.
    fn records(&self) -> Records {
        Records {
            ext: self.ext,
            control: self.control,
            filter: self.filter,
            metrics: self.metrics,
            out: self.out.clone(),
        }
    }

    /// The snapshot of the vault now, in the buffers of `slot` if it holds one.
    pub(crate) fn save_into(&self, slot: Option<Box<Snapshot>>) -> Box<Snapshot> {
        match slot {
            Some(mut s) => {
                s.save(&self.dynamics, &self.rig.model, self.records());
                s
            }
            None => Box::new(Snapshot::new(
                &self.dynamics,
                &self.rig.model,
                self.records(),
            )),
        }
    }

    /// Returns to snapshot `s`, bit for bit.
    pub(crate) fn restore_snapshot(&mut self, s: &Snapshot) {
        let r = s.restore(&mut self.dynamics, &mut self.rig.model);
        (self.ext, self.control, self.filter, self.metrics, self.out) =
            (r.ext, r.control, r.filter, r.metrics, r.out);
    }

    /// [`advance`](Self::advance) without the rollback: back to the `anchor` (if the vault is on a partial
    /// step), along the grid to `t_end`, and a partial step to it if it lies between two grid steps; returns
    /// the new anchor in that case.
    fn advance_from(
        &mut self,
        anchor: Option<&Snapshot>,
        t_end: f64,
        log: &mut dyn FnMut(LogKind, &str),
    ) -> Result<Option<Box<Snapshot>>, VaultError> {
        if let Some(a) = anchor {
            if !(self.ext.release && self.control.phase != Phase::Flight) {
                // Back to the last grid step, with the inputs as they are now.
                let ext = self.ext;
                self.restore_snapshot(a);
                self.ext = ext;
            }
        }
        let dt = self.params.solver_time_step;
        let tol = 1e-9 * dt;
        // A bound on the internal steps of the call: no step is shorter than EVENT_SNAP of the equal steps
        // (events shorten a step to no less), plus slack; and every step must move the clock.
        let max_steps = ((t_end - self.time()) / dt / EVENT_SNAP).ceil() as u64 + 16;
        let mut steps = 0u64;
        let mut last = f64::NEG_INFINITY;
        let mut pending: Option<Box<Snapshot>> = None;
        while self.time() < t_end - tol {
            let t = self.time();
            steps += 1;
            if steps > max_steps || t <= last {
                return Err(VaultError::InvalidInput {
                    name: "t_end",
                    msg: format!(
                        "no progress at t = {t} s after {steps} internal steps towards {t_end} s"
                    ),
                });
            }
            last = t;
            let h = self.grid_step(t);
            if t + h > t_end + tol {
                // The call may end inside this step: the grid step's start, to come back to.
                pending = Some(self.save_into(pending.take()));
            }
            let sensor = self.sensor();
            self.control_events(&sensor, h, log);
            let h = event_step(self.control.phase, &self.params, &sensor, h);
            let after_apex = self.control.phase == Phase::Flight && self.control.apex_logged;
            if after_apex {
                // The anchor stays at the apex (its event logged once); every call is one closed-form step.
                let s = self.save_into(pending.take());
                self.partial_step(t_end, log)?;
                return Ok(Some(s));
            }
            if t + h > t_end + tol {
                let s = pending
                    .take()
                    .expect("saved when the step may pass the end");
                self.restore_snapshot(&s);
                self.partial_step(t_end, log)?;
                return Ok(Some(s));
            }
            self.step(&sensor, t, h, log)?;
        }
        Ok(None)
    }

    /// The nominal step of the grid from `t`: equal steps of at most `solver.timeStep` to the end of its block
    /// (see [`advance`](Self::advance)).
    fn grid_step(&self, t: f64) -> f64 {
        let dt = self.params.solver_time_step;
        let block = BLOCK_STEPS as f64 * dt;
        let k = ((t - self.grid_origin) / block + 1e-6).floor() + 1.0;
        let remaining = self.grid_origin + k * block - t;
        remaining / (remaining / dt - 1e-9).ceil().max(1.0)
    }

    /// A partial step from the current (grid) time to `t_end`, shorter than the grid step: equal steps of
    /// at most `solver.timeStep`, events located as on the grid.
    fn partial_step(
        &mut self,
        t_end: f64,
        log: &mut dyn FnMut(LogKind, &str),
    ) -> Result<(), VaultError> {
        let dt = self.params.solver_time_step;
        let eps = 1e-9 * dt;
        let mut last = f64::NEG_INFINITY;
        while self.time() < t_end - eps {
            let t = self.time();
            if t <= last {
                return Err(VaultError::InvalidInput {
                    name: "t_end",
                    msg: format!("no progress at t = {t} s towards {t_end} s"),
                });
            }
            last = t;
            let remaining = t_end - t;
            let h = remaining / (remaining / dt - 1e-9).ceil().max(1.0);
            let sensor = self.sensor();
            self.control_events(&sensor, h, log);
            let h = event_step(self.control.phase, &self.params, &sensor, h);
            let h = if self.control.phase == Phase::Flight && self.control.apex_logged {
                t_end - t
            } else {
                h
            };
            self.step(&sensor, t, h, log)?;
        }
        Ok(())
    }

    /// One step from `t` by `h` with the readings `sensor` taken at its start: the free flight after the
    /// release, else the connected step of the control law through the muscle limiter.
    fn step(
        &mut self,
        sensor: &Sensor,
        t: f64,
        h: f64,
        log: &mut dyn FnMut(LogKind, &str),
    ) -> Result<(), VaultError> {
        if self.control.phase == Phase::Flight {
            // After the release only the mass is followed (as in the paper's Fig. 7): its flight is exact,
            // and the pole is left where it was released.
            self.dynamics.advance_free_masses(&self.rig.model, h);
            self.update_outputs();
            return Ok(());
        }
        if self.params.vaulter_motion_source == MotionSource::External {
            // The motion the connector is about to enforce must be one it can follow.
            self.ext.check(t + h)?;
        }
        let stats = self
            .connected_step(sensor, t, h)
            .map_err(solver_err("step", t))?;
        if stats.cuts > 0 {
            log(
                LogKind::Solver,
                &format!(
                    "t = {:.6} s: step of {h:.3e} s cut {} times, {} Newton iterations",
                    t, stats.cuts, stats.iterations
                ),
            );
        }
        self.update_outputs();
        Ok(())
    }
    /// One connected step from `t` by `h`: the control law's [`Prescription`](super::control::Prescription)
    /// through the muscle limiter, whose search asks for trial steps from the step's start until one meets
    /// the limits. Without limits, or when none binds, exactly the unlimited step.
    fn connected_step(
        &mut self,
        sensor: &Sensor,
        t: f64,
        h: f64,
    ) -> Result<StepStats, SolverError> {
        let Self {
            params,
            reference,
            rig,
            dynamics,
            ext,
            control,
            ..
        } = self;
        let ctl = *control;
        let (r_n, _) = rig.connector();
        let q = TargetQuery {
            source: params.vaulter_motion_source,
            interpolation: params.control_interpolation,
            reference,
            ext,
            sensor,
        };
        let presc = ctl.prescription(q, t, r_n);
        let conn = rig.conn;
        let run = |dynamics: &mut Dynamics, rig: &mut Rig, alpha: f64| {
            dynamics.advance(&mut rig.model, h, &mut |m, _, t_new| {
                if let Some(rel) = presc.at(t_new, alpha) {
                    set_connector_target(m, conn, rel);
                }
            })
        };
        // The step: the muscles' power — the work of the mean of the connector forces at its ends along the
        // relative motion, over its length (as the energy balance books the connector's work: trapezoidal) —
        // and the force |F| at its end.
        let f_start = rig.connector_force(dynamics);
        let outcome = |dynamics: &Dynamics, rig: &Rig, a: f64, stats: StepStats| {
            let f = rig.connector_force(dynamics);
            let (r, _) = rig.connector();
            let mean = [0.5 * (f_start[0] + f[0]), 0.5 * (f_start[1] + f[1])];
            let power = (mean[0] * (r[0] - r_n[0]) + mean[1] * (r[1] - r_n[1])) / h;
            let force = f[0].hypot(f[1]);
            Trial {
                a,
                f,
                power,
                force,
                g: Limiter::excess(params, power, force),
                stats,
            }
        };
        let limited = params.vaulter_max_force > 0.0 || params.vaulter_max_power > 0.0;
        if !limited {
            let stats = run(dynamics, rig, 1.0)?;
            let x = outcome(dynamics, rig, 1.0, stats);
            control.limiter.record(1.0, h, x.power, x.force);
            return Ok(stats);
        }
        let (mut search, mut a) =
            LimitSearch::start(params, &ctl.limiter, f_start, presc.demand(t + h), h);
        let start = Checkpoint::new(dynamics, &rig.model);
        let x = loop {
            dynamics.restore(&mut rig.model, &start);
            let last = run(dynamics, rig, a)
                .ok()
                .map(|stats| outcome(dynamics, rig, a, stats));
            match search.after(last) {
                Next::Try(next) => a = next,
                Next::Accept(x) => break x,
                Next::Rerun(a) => {
                    dynamics.restore(&mut rig.model, &start);
                    let stats = run(dynamics, rig, a)?;
                    break outcome(dynamics, rig, a, stats);
                }
            }
        };
        control.limiter.record(x.a, h, x.power, x.force);
        Ok(x.stats)
    }

    /// Phase switch (Eq. 4, one way) and release at the start of a step of size h.
    pub(crate) fn control_events(
        &mut self,
        sensor: &Sensor,
        h: f64,
        log: &mut dyn FnMut(LogKind, &str),
    ) {
        let t = self.time();
        let Sensor { phi, hrel, .. } = *sensor;
        if self.control.switch_due(&self.params, sensor, h) {
            self.control
                .switch_to_relative_height(&self.params, &self.reference, hrel);
            log(
                LogKind::Events,
                &format!("t = {t:.4} s: pole angle {:.2}° passes the switch angle, control by h_m,rel = {hrel:.4}", phi.to_degrees()),
            );
        }
        if self.control.release_due(&self.params, &self.ext, sensor, h) {
            self.control.phase = Phase::Flight;
            self.control.release_time = t;
            self.dynamics.release(&mut self.rig.model, self.rig.conn);
            let st = self.dynamics.state();
            let [mx, my] = self.rig.mass_dofs;
            self.control.release_state = [st.q[mx], st.q[my], st.v[mx], st.v[my]];
            log(
                LogKind::Events,
                &format!(
                    "t = {t:.4} s: pole released at h_m,rel = {hrel:.4}, mass at ({:.3}, {:.3}) m moving ({:.3}, {:.3}) m/s",
                    st.q[mx], st.q[my], st.v[mx], st.v[my]
                ),
            );
        }
        if self.control.phase == Phase::Flight
            && !self.control.apex_logged
            && self.dynamics.state().v[self.rig.mass_dofs[1]] < 0.0
        {
            self.control.apex_logged = true;
            log(
                LogKind::Events,
                &format!(
                    "t = {t:.4} s: h_max = {:.4} m at x = {:.4} m",
                    self.metrics.h_max, self.metrics.x_at_h_max
                ),
            );
        }
    }

    /// Updates the running metrics and recomputes the outputs from the engine's state.
    pub(crate) fn update_outputs(&mut self) {
        let src = OutputSources {
            params: &self.params,
            rig: &mut self.rig,
            dynamics: &self.dynamics,
            control: &self.control,
        };
        super::outputs::update(src, &mut self.metrics, &mut self.out);
    }

    /// Runs to `t_end` (or until the apex after release when `stop_at_apex`) and returns the outputs every
    /// `dt_out` (including the start). Output times are counted in whole intervals from the vault's time at
    /// the call, t = t₀ + k·dt_out, so they do not drift.
    pub fn run(
        &mut self,
        t_end: f64,
        dt_out: f64,
        stop_at_apex: bool,
    ) -> Result<Vec<Outputs>, VaultError> {
        if !(dt_out.is_finite() && dt_out > 0.0) {
            return Err(VaultError::InvalidInput {
                name: "dt_out",
                msg: format!("output interval {dt_out} is not finite and > 0"),
            });
        }
        let t0 = self.time();
        let mut hist = vec![self.out.clone()];
        let n = ((t_end - t0) / dt_out).round().max(0.0) as usize;
        for k in 1..=n {
            self.advance(t0 + k as f64 * dt_out, &mut |_, _| {})?;
            hist.push(self.out.clone());
            if stop_at_apex && self.finished() {
                break;
            }
        }
        Ok(hist)
    }

    /// The connector's raw sensor readings (Eq. 3): φ from the tip position, h_m,rel from the mass height, and
    /// their rates from the velocities.
    pub(crate) fn raw_sensor(&self) -> Sensor {
        let st = self.dynamics.state();
        let l = self.params.pole_length;
        let m = &self.rig.model;
        let (dx, dy) = (
            m.dof_of(self.rig.tip, Dof::X),
            m.dof_of(self.rig.tip, Dof::Y),
        );
        let (phi, dphi) = pole_angle(st.q[dx], st.q[dy], st.v[dx], st.v[dy]);
        Sensor {
            phi,
            dphi,
            hrel: st.q[self.rig.mass_dofs[1]] / l,
            dhrel: st.v[self.rig.mass_dofs[1]] / l,
        }
    }

    /// The sensors at the start of a step, for the extrapolation of Eq. (3) to its end: φ through the
    /// tracking filter (see `sensor`), h_m,rel as measured.
    fn sensor(&mut self) -> Sensor {
        let z = self.raw_sensor();
        self.filter.update(self.time(), z.phi);
        let (phi, dphi) = self.filter.read();
        Sensor {
            phi,
            dphi,
            hrel: z.hrel,
            dhrel: z.dhrel,
        }
    }

    /// Self-contained binary form of the whole state: version, parameters, body (not the reference vault).
    pub fn serialize(&self, out: &mut Vec<u8>) {
        let mut w = Writer(std::mem::take(out));
        state::write_header(&mut w, &self.params);
        self.write_body(&mut w);
        *out = w.0;
    }

    /// Inverse of [`serialize`](Self::serialize); `reference` is the reference vault the state was run with.
    pub fn deserialize(bytes: &[u8], reference: ReferenceVault) -> Result<Self, VaultError> {
        let mut r = Reader::new(bytes);
        let p = state::read_header(&mut r)?;
        let v = Self::read_body(&mut r, p, reference)?;
        r.finish("the vault state").map_err(VaultError::State)?;
        Ok(v)
    }

    /// Appends the body (everything but the parameters) to `w`: the parts, the grid origin, the anchor.
    pub fn write_body(&self, w: &mut Writer) {
        let (d, rig, p) = (&self.dynamics, &self.rig, self.profile.clone());
        Body::of(d, rig, self.ext, self.control, self.filter, self.metrics, p).write(w);
        w.f64(self.grid_origin);
        match &self.anchor {
            Some(a) => {
                // The anchor as a vault body of its own (no anchor in it).
                w.bool(true);
                let mut g = self.clone();
                g.anchor = None;
                g.restore_snapshot(a);
                g.write_body(w);
            }
            None => w.bool(false),
        }
    }

    /// Reads a body written by [`write_body`](Self::write_body) for the parameters `p`, validating both.
    pub fn read_body(
        r: &mut Reader,
        p: VaultParams,
        reference: ReferenceVault,
    ) -> Result<Self, VaultError> {
        let (rig, dynamics, rec, profile) = state::read_parts(r, &p, reference.takeoff_com())?;
        let state_err = VaultError::State;
        let grid_origin = r.f64("grid origin").map_err(state_err)?;
        if !grid_origin.is_finite() {
            let msg = format!("grid origin: {grid_origin} is not finite");
            return Err(VaultError::State(msg));
        }
        let (ext, control, filter, metrics, out) =
            (rec.ext, rec.control, rec.filter, rec.metrics, rec.out);
        let mut v = Self {
            params: p,
            reference,
            rig,
            dynamics,
            ext,
            control,
            filter,
            metrics,
            profile,
            out,
            grid_origin,
            anchor: None,
            spare: None,
        };
        if r.bool("grid vault present").map_err(state_err)? {
            let g = Self::read_body(r, v.params.clone(), v.reference.clone())?;
            if g.anchor.is_some() || g.time() > v.time() {
                let msg = "grid vault: nested, or after the vault's time";
                return Err(VaultError::State(msg.into()));
            }
            v.anchor = Some(g.save_into(None));
        }
        // The running metrics are restored, so recomputing the outputs from the configuration changes none.
        v.update_outputs();
        Ok(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn initial_outputs_describe_the_take_off() {
        let p = VaultParams::default();
        let v = Vault::new(p.clone(), ReferenceVault::builtin()).unwrap();
        let o = v.outputs();
        assert_eq!(o.time, 0.0);
        // The straight pole at its initial angle: the shape stations on the chord, the tip at its end.
        assert!((o.chord_angle - p.pole_initial_angle).abs() < 1e-12);
        assert!((o.chord_length - p.pole_length).abs() < 1e-9);
        assert_eq!([o.shape_x[0], o.shape_y[0]], [0.0, 0.0]);
        assert_eq!([o.shape_x[10], o.shape_y[10]], [o.tip_x, o.tip_y]);
        // The relative position is the reference take-off posture, the metrics start at the mass.
        let rel = ReferenceVault::builtin().takeoff_com();
        assert!((o.x_rel - rel[0]).abs() < 1e-9 && (o.y_rel - rel[1]).abs() < 1e-9);
        assert_eq!((o.h_max, o.x_at_h_max), (o.mass_y, o.mass_x));
        assert_eq!((o.phase, o.released, o.release_time), (1, false, -1.0));
        assert!((o.h_rel - o.mass_y / p.pole_length).abs() < 1e-15);
    }

    #[test]
    fn outputs_every_interval_and_the_same_as_advancing_by_hand() {
        let p = VaultParams::default();
        let mut a = Vault::new(p.clone(), ReferenceVault::builtin()).unwrap();
        let h = a.run(0.05, 0.01, false).unwrap();
        assert_eq!(h.len(), 6);
        for (k, o) in h.iter().enumerate() {
            assert!((o.time - k as f64 * 0.01).abs() < 1e-12, "{}", o.time);
        }
        let mut b = Vault::new(p, ReferenceVault::builtin()).unwrap();
        for k in 1..=5 {
            b.advance(k as f64 * 0.01, &mut |_, _| {}).unwrap();
        }
        assert_eq!(b.outputs(), h.last().unwrap());
        assert!(a.run(1.0, 0.0, false).is_err());
    }

    #[test]
    fn a_vault_at_a_start_time_its_clock_cannot_step_is_refused() {
        let r = ReferenceVault::builtin();
        let rel = r.takeoff_com();
        let e = Vault::new_at(VaultParams::default(), r.clone(), rel, 1e13).unwrap_err();
        assert!(e.to_string().contains("solver.timeStep"), "{e}");
        let mut v = Vault::new_at(VaultParams::default(), r, rel, 1e3).unwrap();
        assert!(v.advance(1e13, &mut |_, _| {}).is_err());
        v.advance(1e3 + 0.01, &mut |_, _| {}).unwrap();
    }

    #[test]
    fn a_long_call_after_the_apex_is_one_closed_form_step() {
        let mut v = Vault::new(VaultParams::default(), ReferenceVault::builtin()).unwrap();
        let mut k = 0;
        while !v.finished() {
            k += 1;
            v.advance(k as f64 * 0.01, &mut |_, _| {}).unwrap();
        }
        let (h_max, steps) = (v.outputs().h_max, v.solver_stats().steps);
        let start = std::time::Instant::now();
        v.advance(10_000.0, &mut |_, _| {}).unwrap();
        assert!(start.elapsed().as_secs_f64() < 0.1);
        // After the apex every call is one closed-form step from the anchor at the apex (the last call's
        // step dropped): the count is the same.
        assert_eq!(v.solver_stats().steps, steps);
        assert_eq!(v.outputs().h_max, h_max);
        assert!((v.time() - 10_000.0).abs() < 1e-9);
        // Exact ballistics: the energy balance still closes.
        assert!(
            v.outputs().e_residual.abs() < 50.0,
            "{}",
            v.outputs().e_residual
        );
    }

    // The serialized state (state.rs).

    fn advanced(p: VaultParams) -> Vault {
        let mut v = Vault::new(p, ReferenceVault::builtin()).unwrap();
        v.advance(0.05, &mut |_, _| {}).unwrap();
        v
    }

    #[test]
    fn round_trip_is_bit_identical() {
        let v = advanced(VaultParams::default());
        let mut b = vec![];
        v.serialize(&mut b);
        let mut w = Vault::deserialize(&b, ReferenceVault::builtin()).unwrap();
        let mut b2 = vec![];
        w.serialize(&mut b2);
        assert_eq!(b, b2);
        assert_eq!(w.outputs(), v.outputs());
        let mut v = v;
        v.advance(0.1, &mut |_, _| {}).unwrap();
        w.advance(0.1, &mut |_, _| {}).unwrap();
        assert_eq!(w.outputs(), v.outputs());
    }

    #[test]
    fn a_state_is_validated_like_its_parameters() {
        let v = advanced(VaultParams::default());
        let mut w = Writer::default();
        v.write_body(&mut w);
        for (dt, name) in [(1e-20, "solver.timeStep"), (1e300, "solver.timeStep")] {
            let p = VaultParams {
                solver_time_step: dt,
                ..VaultParams::default()
            };
            let e =
                Vault::read_body(&mut Reader::new(&w.0), p, ReferenceVault::builtin()).unwrap_err();
            assert!(e.to_string().contains(name), "{e}");
        }
    }

    #[test]
    fn damaged_bodies_are_refused_naming_the_field() {
        let v = advanced(VaultParams::default());
        let mut w = Writer::default();
        v.write_body(&mut w);
        let read = |bytes: &[u8]| {
            Vault::read_body(
                &mut Reader::new(bytes),
                VaultParams::default(),
                ReferenceVault::builtin(),
            )
            .map(|_| ())
            .unwrap_err()
            .to_string()
        };
        // The time first: NaN, then a time the clock cannot step.
        let mut b = w.0.clone();
        b[..8].copy_from_slice(&f64::NAN.to_le_bytes());
        assert!(read(&b).contains("time"), "{}", read(&b));
        b[..8].copy_from_slice(&1e13f64.to_le_bytes());
        assert!(read(&b).contains("solver.timeStep"), "{}", read(&b));
        // The first position: NaN.
        let mut b = w.0.clone();
        b[16..24].copy_from_slice(&f64::NAN.to_le_bytes());
        assert!(read(&b).contains("q"), "{}", read(&b));
        assert!(read(&w.0[..100]).contains("truncated"));
        // An external-input record out of order: a negative sampling interval.
        let mut bad = advanced(VaultParams::default());
        bad.ext.span = -0.01;
        let mut wb = Writer::default();
        bad.write_body(&mut wb);
        assert!(read(&wb.0).contains("not in order"), "{}", read(&wb.0));
    }
}
