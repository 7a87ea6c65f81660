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

use super::control::{Control, Phase, EVENT_SNAP};
use super::events::event_step;
use super::outputs::Metrics;
use super::presim::{apply_profile, presimulate, PoleProfile};
use super::rig::{set_connector_target, settings, Rig};
use super::sensor::{pole_angle, Sensor, TrackingFilter};
use super::{MotionSource, Outputs, PoleVelocity, ReferenceVault, VaultError, VaultParams};
use crate::engine::{Dynamics, Energies, GenAlpha, Model, SolverError, State, StepStats};

/// Largest relative position (m) an external driver may ask of the connector: the chain of Table 1 is 2.53 m
/// long.
const MAX_REL_DISTANCE: f64 = 3.0;
/// Largest relative speed (m/s): no limb moves the body's centre of mass at 15 m/s relative to the hands.
const MAX_REL_SPEED: f64 = 15.0;
/// The largest time resolution (ulp of the time) allowed, as a fraction of the solver time step: 1e-6 keeps
/// every step's length exact to a millionth (with the default 1 ms step, vault times up to ~8·10⁶ s).
pub const TIME_RESOLUTION: f64 = 1e-6;

/// Category of a log message produced while advancing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LogKind {
    /// Pole release, phase switch, h_max reached.
    Events,
    /// Newton statistics, step cuts.
    Solver,
}

/// External motion input: relative position at `t0` and its rate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct External {
    pub(crate) rel: [f64; 2],
    pub(crate) rate: [f64; 2],
    pub(crate) t0: f64,
    pub(crate) release: bool,
}

impl External {
    /// The relative position at time `t`.
    pub(crate) fn at(&self, t: f64) -> [f64; 2] {
        [
            self.rel[0] + self.rate[0] * (t - self.t0),
            self.rel[1] + self.rate[1] * (t - self.t0),
        ]
    }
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
}

pub(crate) fn solver_err(context: &'static str, time: f64) -> impl Fn(SolverError) -> VaultError {
    move |source| VaultError::Solver {
        time,
        context,
        source,
    }
}

/// The spacing of f64 values at `t` (its ulp).
pub fn time_resolution(t: f64) -> f64 {
    let a = t.abs();
    if a == 0.0 {
        return f64::from_bits(1);
    }
    f64::from_bits(a.to_bits() + 1) - a
}

/// Ok when a clock at `t` resolves steps of `dt` (to [`TIME_RESOLUTION`] of them); the error names `name`.
pub(crate) fn check_time_resolution(name: &'static str, t: f64, dt: f64) -> Result<(), VaultError> {
    if !t.is_finite() {
        return Err(VaultError::InvalidInput {
            name,
            msg: format!("time {t} is not finite"),
        });
    }
    let res = time_resolution(t);
    if res > TIME_RESOLUTION * dt {
        return Err(VaultError::InvalidInput {
            name,
            msg: format!(
                "at t = {t:e} s the clock resolves only {res:e} s, more than {TIME_RESOLUTION:e} of the solver \
                 time step solver.timeStep = {dt:e} s (t + Δt is not t + Δt): use a start time nearer 0 or a \
                 larger step"
            ),
        });
    }
    Ok(())
}

/// A relative position the body can take: finite and within reach of the hands.
fn check_relative_position([x, y]: [f64; 2]) -> Result<(), VaultError> {
    for (name, v) in [("input.xRel", x), ("input.yRel", y)] {
        if !v.is_finite() {
            return Err(VaultError::InvalidInput {
                name,
                msg: format!("not finite: {v}"),
            });
        }
    }
    let d = x.hypot(y);
    if d > MAX_REL_DISTANCE {
        return Err(VaultError::InvalidInput {
            name: "input.xRel",
            msg: format!(
                "relative position ({x}, {y}) is {d:.3} m from the hands, more than the body allows ({MAX_REL_DISTANCE} m)"
            ),
        });
    }
    Ok(())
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
        let v0 = [
            params.vaulter_takeoff_speed * params.vaulter_takeoff_angle.cos(),
            params.vaulter_takeoff_speed * params.vaulter_takeoff_angle.sin(),
        ];
        let profile = match params.pole_initial_velocity {
            PoleVelocity::AtRest => None,
            PoleVelocity::Presimulated => Some(presimulate(&params, rel0, v0)?),
        };
        let rig = Rig::new(&params, 1.0, rel0)?;
        let (model, mass_dofs) = (&rig.model, rig.mass_dofs);
        let q0 = model.reference_q();
        let mut vel = vec![0.0; model.n_dof()];
        if let Some(pr) = &profile {
            apply_profile(model, &params, pr, &mut vel);
        }
        vel[mass_dofs[0]] = v0[0];
        vel[mass_dofs[1]] = v0[1];
        let ga = GenAlpha::new(params.solver_rho_inf);
        let mut dynamics = Dynamics::new(model, t0, q0, vel, ga, settings(&params))
            .map_err(solver_err("take-off", t0))?;
        // The connector takes up the mass at take-off: project onto G v = 0 (an impulsive, plastic start; with
        // the pre-simulated profile the correction is small).
        let w = vec![0.0; model.n_lagrange()];
        dynamics
            .project_velocities(model, &w)
            .map_err(solver_err("take-off", t0))?;
        let y0 = dynamics.state.q[mass_dofs[1]];
        let x0 = dynamics.state.q[mass_dofs[0]];
        let mut v = Self {
            params,
            reference,
            rig,
            dynamics,
            ext: External {
                rel: rel0,
                rate: [0.0; 2],
                t0,
                release: false,
            },
            control: Control::start(),
            filter: TrackingFilter::start(t0, 0.0, 0.0),
            metrics: Metrics::start(x0, y0),
            profile,
            out: Outputs::default(),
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
        self.dynamics.state.t
    }

    /// The engine's state (positions, velocities, multipliers).
    pub fn state(&self) -> &State {
        &self.dynamics.state
    }

    /// The engine's energy record.
    pub fn energies(&self) -> &Energies {
        &self.dynamics.energy
    }

    /// The engine behind the vault (model and dynamic solver), for diagnostics and benchmarks.
    pub fn engine(&self) -> (&Model, &Dynamics) {
        (&self.rig.model, &self.dynamics)
    }

    /// Solver counters of the whole run.
    pub fn solver_stats(&self) -> StepStats {
        self.dynamics.total
    }

    /// The outputs at the current time.
    pub fn outputs(&self) -> &Outputs {
        &self.out
    }

    /// Whether the vault has released and passed its apex (nothing more to learn).
    pub fn finished(&self) -> bool {
        self.control.apex_logged
    }

    /// Sets the external relative motion (used when `vaulter.motionSource` is external): position
    /// (x_rel, y_rel) in the tip frame x2–y2 at the current time and its rate, so that inside the next
    /// `advance` the position is x_rel + dx_rel·(t − t_now); `release` = true makes the connector fail at the
    /// start of the next step.
    pub fn set_external_input(
        &mut self,
        x_rel: f64,
        y_rel: f64,
        dx_rel: f64,
        dy_rel: f64,
        release: bool,
    ) -> Result<(), VaultError> {
        for (name, v) in [
            ("input.xRel", x_rel),
            ("input.yRel", y_rel),
            ("der(input.xRel)", dx_rel),
            ("der(input.yRel)", dy_rel),
        ] {
            if !v.is_finite() {
                return Err(VaultError::InvalidInput {
                    name,
                    msg: format!("not finite: {v}"),
                });
            }
        }
        check_relative_position([x_rel, y_rel])?;

        self.ext = External {
            rel: [x_rel, y_rel],
            rate: [dx_rel, dy_rel],
            t0: self.time(),
            release,
        };
        Ok(())
    }

    /// Advances to `t_end` in internal steps of at most `solver.timeStep`. On error the state is exactly as
    /// before the call.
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
        if self.params.vaulter_motion_source == MotionSource::External
            && self.control.phase != Phase::Flight
        {
            // The driver's motion over the whole call must be one the connector can follow.
            let dt = t_end - t0;
            let target = self.ext.at(t_end);
            let cur = [self.out.x_rel, self.out.y_rel];
            let jump = (target[0] - cur[0]).hypot(target[1] - cur[1]);
            if dt > 0.0 && jump > MAX_REL_SPEED * dt {
                return Err(VaultError::InvalidInput {
                    name: "input.xRel",
                    msg: format!(
                        "the relative position moves {jump:.3} m in {dt} s (from ({:.3}, {:.3}) to ({:.3}, {:.3})): faster than {MAX_REL_SPEED} m/s, the connector cannot follow",
                        cur[0], cur[1], target[0], target[1]
                    ),
                });
            }
        }
        // Everything a failed call must give back, without allocating: the engine's checkpoint and the
        // vault's own small records.
        self.dynamics.save_checkpoint(&self.rig.model);
        let saved = (
            self.ext,
            self.control,
            self.filter,
            self.metrics,
            self.out.clone(),
        );
        let a = self.dynamics.total;
        match self.advance_inner(t_end, log) {
            Ok(()) => {
                let b = self.dynamics.total;
                log(
                    LogKind::Solver,
                    &format!(
                        "t = {t0:.6} → {t_end:.6} s: {} steps, {} Newton iterations, {} step cuts",
                        b.steps - a.steps,
                        b.iterations - a.iterations,
                        b.cuts - a.cuts
                    ),
                );
                Ok(())
            }
            Err(e) => {
                self.dynamics.restore_checkpoint(&mut self.rig.model);
                (
                    self.ext,
                    self.control,
                    self.filter,
                    self.metrics,
                    self.out,
                ) = saved;
                Err(e)
            }
        }
    }

    fn advance_inner(
        &mut self,
        t_end: f64,
        log: &mut dyn FnMut(LogKind, &str),
    ) -> Result<(), VaultError> {
        let dt = self.params.solver_time_step;
        let eps = 1e-9 * dt;
        // A bound on the internal steps of the call: no step is shorter than EVENT_SNAP of the equal steps
        // (events shorten a step to no less), plus slack; and every step must move the clock.
        let max_steps = ((t_end - self.time()) / dt / EVENT_SNAP).ceil() as u64 + 16;
        let mut steps = 0u64;
        let mut last = f64::NEG_INFINITY;
        while self.time() < t_end - eps {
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
            // Equal steps of at most `solver.timeStep` to the end of the call (no sliver at the end: the
            // generalized-α recursions want neighbouring steps of similar size).
            let remaining = t_end - t;
            let h = remaining / (remaining / dt - 1e-9).ceil().max(1.0);
            let sensor = self.sensor();
            self.control_events(&sensor, h, log);
            let h = event_step(self.control.phase, &self.params, &sensor, h);
            if self.control.phase == Phase::Flight {
                // After the release only the mass is followed (as in the paper's Fig. 7): its flight is exact,
                // and the pole is left where it was released. Up to the apex the steps sample the running
                // maximum height; past it nothing is left to sample (the mass only falls, the pole is frozen),
                // so the rest of the call is one closed-form step and a long call is cheap.
                let h = if self.control.apex_logged { t_end - t } else { h };
                self.dynamics.advance_free_masses(&self.rig.model, h);
                self.update_outputs();
                continue;
            }
            let Self {
                params,
                reference,
                rig,
                dynamics,
                ext,
                control,
                ..
            } = self;
            let (model, conn) = (&mut rig.model, rig.conn);
            let mut prescribe = |m: &mut Model, _: &State, t_new: f64| {
                if let Some(rel) = control.target(
                    params.vaulter_motion_source,
                    params.control_interpolation,
                    reference,
                    ext,
                    &sensor,
                    t,
                    t_new,
                ) {
                    set_connector_target(m, conn, rel);
                }
            };
            let stats = dynamics
                .advance(model, h, &mut prescribe)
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
        }
        Ok(())
    }

    /// The connector's raw sensor readings (Eq. 3): φ from the tip position, h_m,rel from the mass height, and
    /// their rates from the velocities.
    pub(crate) fn raw_sensor(&self) -> Sensor {
        let st = &self.dynamics.state;
        let l = self.params.pole_length;
        let d = Model::node_dof(self.rig.tip, 0);
        let (phi, dphi) = pole_angle(st.q[d], st.q[d + 1], st.v[d], st.v[d + 1]);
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
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_clock_must_resolve_the_step() {
        assert_eq!(time_resolution(1.0), f64::EPSILON);
        assert!(check_time_resolution("t0", 0.0, 1e-3).is_ok());
        assert!(check_time_resolution("t0", 1e3, 1e-3).is_ok());
        for t in [1e13, 2f64.powi(44), 1e14, 1e300, f64::INFINITY] {
            let e = check_time_resolution("t0", t, 1e-3).unwrap_err();
            assert!(e.to_string().contains("t0"), "{e}");
        }
        // t + Δt == t: a step of 1e-17 s at t = 1 s.
        assert!(check_time_resolution("t_end", 1.0, 1e-17).is_err());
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
        assert_eq!(v.solver_stats().steps, steps + 1);
        assert_eq!(v.outputs().h_max, h_max);
        assert!((v.time() - 10_000.0).abs() < 1e-9);
        // Exact ballistics: the energy balance still closes.
        assert!(v.outputs().e_residual.abs() < 50.0, "{}", v.outputs().e_residual);
    }

    #[test]
    fn external_line() {
        let e = External {
            rel: [1.0, 2.0],
            rate: [0.5, -1.0],
            t0: 2.0,
            release: false,
        };
        assert_eq!(e.at(2.0), [1.0, 2.0]);
        assert_eq!(e.at(4.0), [2.0, 0.0]);
        assert!(check_relative_position([3.5, 0.0]).is_err());
        assert!(check_relative_position([f64::NAN, 0.0]).is_err());
    }
}
