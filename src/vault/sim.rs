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
use super::rig::{settings, Rig};
use super::sensor::{pole_angle, Sensor, TrackingFilter};
use super::serial::Fields;
use super::{MotionSource, Outputs, PoleVelocity, ReferenceVault, VaultError, VaultParams};
use crate::engine::{Dof, Dynamics, Energies, GenAlpha, Model, SolverError, State, StepStats};

/// Largest relative position (m) an external driver may ask of the connector: the chain of Table 1 is 2.53 m
/// long.
const MAX_REL_DISTANCE: f64 = 3.0;
/// Largest relative speed (m/s) of the enforced motion: a bound on what a body can do, with room above the
/// built-in reference vault, whose pull-turn moves the mass at up to 14.7 m/s relative to the hands just before
/// the release (20.04 m/s with the stiffest pole of the Fig. 8 sweep, E = 45 GPa), so that every vault of the
/// built-in vaulter can also be driven from outside.
const MAX_REL_SPEED: f64 = 25.0;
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

/// Longest transition (s) onto a new input line (see [`External`]): the transition lasts one sampling interval
/// of the driver (the time between its last two samples), at most this long. 10 ms: the mismatch of a smooth
/// driver sampled at up to 10 ms (a fraction of a millimetre with the quadratic prediction) is taken up at
/// accelerations well below the driver's own.
pub const INPUT_TRANSITION_TIME: f64 = 0.01;

/// Shortest transition (s): a driver that samples faster than this is joined within this time (0.1 ms, a
/// tenth of the default solver step; the connector is enforced at the ends of solver steps only).
const MIN_TRANSITION_TIME: f64 = 1e-4;

/// Two input lines (or positions) closer than this (m, and m/s) are the same line: a master that sets the
/// value the line already has (e.g. at the sub-steps of a retry) does not start a new transition.
const SAME_LINE: f64 = 1e-12;

/// The external relative motion (vaulter.motionSource = external) and how it is enforced.
///
/// The driver gives, at a communication point t_c, a position u_c per input and, optionally, its rate u′_c
/// (fmi2SetRealInputDerivatives, order 1). The FMU predicts the driver's motion from t_c on by the cubic
///
/// ```text
/// q(t) = u_c + u′_c σ + c₂ σ² + c₃ σ³ + q′(S)·(s − σ),   s = t − t_c,  σ = min(s, S)
/// ```
///
/// with S = t_c − t_b the driver's last sampling interval (t_b its previous sample) and, per input:
/// - rate given: the master's own polynomial u_c + u′_c s (+ u″_c s²/2 with a second derivative, which holds
///   until the next sample), the standard's meaning of the input derivatives;
/// - rate not given: the cubic through the last four samples (fewer at the start: the parabola through
///   three, the chord through two; with one the rate is zero), u′_c its slope at t_c.
///
/// The polynomial acts over one sampling interval and the prediction continues straight beyond it (no
/// extrapolation further than the samples support). The prediction is exact for a driver moving along a
/// cubic, so that a smooth driver is followed without a lag whatever the communication step: sampled every
/// h, the prediction errs by O(h⁴) in position and O(h³) in rate (a first-order extrapolation trails it by
/// u″h²/2, and with rates estimated from values by u″h²). The connector enforces
///
/// ```text
/// p(t) = q(t) + c(t − t_c),   c(s) = e·H00(s/T) + d·T·H10(s/T) for 0 ≤ s < T,  c(s) = 0 for s ≥ T
/// ```
///
/// with the transition time T = S clamped to [`MIN_TRANSITION_TIME`, `INPUT_TRANSITION_TIME`] (a driver
/// without an earlier sample: [`INPUT_TRANSITION_TIME`]), H00, H10 the cubic Hermite basis (c(0) = e,
/// c′(0) = d, c(T) = c′(T) = 0) and e, d the differences between the motion enforced until t_c (position and
/// rate) and q at t_c: p is continuous with a continuous rate (no impulse on the mass), joins the prediction
/// T after t_c — one communication interval, so that transitions do not pile up into a lag — and equals it
/// from the start when the prediction was right. T and S depend only on the samples, not on the step the
/// master takes next, so a step retried in smaller steps enforces the same motion. A sample on the driver's
/// own line (u_c = u_b + u′_b (t_c − t_b) and, where given, u′_c = u′_b, within [`SAME_LINE`]) carries no new
/// information and changes nothing, so splitting a step changes nothing either.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct External {
    /// The driver's line: position at `t0`…
    pub(crate) rel: [f64; 2],
    /// …and its rate (given or estimated)…
    pub(crate) rate: [f64; 2],
    /// …and whether the driver gave a second derivative (then `coef[0]` is half of it, acting from `t0` on).
    pub(crate) acc_given: [bool; 2],
    /// The prediction's coefficients of σ² and σ³ per input (over [t0, t0 + span]).
    pub(crate) coef: [[f64; 2]; 2],
    /// The line's origin, where its transition starts.
    pub(crate) t0: f64,
    /// The driver's sampling interval at `t0` (0: no earlier sample).
    pub(crate) span: f64,
    /// The transition at `t0`: enforced position minus the prediction's (e)…
    pub(crate) offset: [f64; 2],
    /// …and enforced rate minus the prediction's (d).
    pub(crate) offset_rate: [f64; 2],
    /// The last four position samples, oldest first…
    pub(crate) samples: [[f64; 2]; 4],
    /// …and their times (equal times: fewer samples).
    pub(crate) sample_times: [f64; 4],
    /// The driver asked for the release.
    pub(crate) release: bool,
}

impl External {
    /// At rest at `rel` at time `t0` (the start of a vault: the connector takes up the mass without a
    /// relative velocity).
    pub(crate) fn at_rest(rel: [f64; 2], t0: f64) -> Self {
        Self {
            rel,
            rate: [0.0; 2],
            acc_given: [false; 2],
            coef: [[0.0; 2]; 2],
            t0,
            span: 0.0,
            offset: [0.0; 2],
            offset_rate: [0.0; 2],
            samples: [rel; 4],
            sample_times: [t0; 4],
            release: false,
        }
    }

    /// The driver's own polynomial at time `t` (what a sample on it repeats): position, rate, second
    /// derivative.
    fn line(&self, t: f64) -> [[f64; 2]; 3] {
        let s = t - self.t0;
        let mut l = [self.rel, self.rate, [0.0; 2]];
        for i in 0..2 {
            let a = if self.acc_given[i] {
                2.0 * self.coef[0][i]
            } else {
                0.0
            };
            l[0][i] += (self.rate[i] + 0.5 * a * s) * s;
            l[1][i] += a * s;
            l[2][i] = a;
        }
        l
    }

    /// The prediction q and its rate at time `t`.
    fn predicted(&self, t: f64) -> ([f64; 2], [f64; 2]) {
        let s = (t - self.t0).max(0.0);
        let mut p = [0.0; 2];
        let mut v = [0.0; 2];
        for i in 0..2 {
            p[i] = self.rel[i] + self.rate[i] * s;
            v[i] = self.rate[i];
            // The driver's second derivative holds until the next sample; an estimated polynomial for one
            // sampling interval.
            let sg = if self.acc_given[i] {
                s
            } else {
                s.min(self.span)
            };
            let [c2, c3] = [self.coef[0][i], self.coef[1][i]];
            let dv = (2.0 * c2 + 3.0 * c3 * sg) * sg;
            p[i] += (c2 + c3 * sg) * sg * sg + dv * (s - sg);
            v[i] += dv;
        }
        (p, v)
    }

    /// The transition time of the current line.
    fn transition_time(&self) -> f64 {
        if self.span > 0.0 {
            self.span.clamp(MIN_TRANSITION_TIME, INPUT_TRANSITION_TIME)
        } else {
            INPUT_TRANSITION_TIME
        }
    }

    /// The enforced relative position and its rate at time `t`.
    pub(crate) fn enforced(&self, t: f64) -> ([f64; 2], [f64; 2]) {
        let (mut p, mut v) = self.predicted(t);
        let s = t - self.t0;
        let tt = self.transition_time();
        if s < tt {
            let x = (s / tt).max(0.0);
            let (h00, h10) = ((2.0 * x - 3.0) * x * x + 1.0, x * (x - 1.0) * (x - 1.0));
            let (dh00, dh10) = (6.0 * x * (x - 1.0) / tt, (3.0 * x - 1.0) * (x - 1.0));
            for i in 0..2 {
                p[i] += self.offset[i] * h00 + self.offset_rate[i] * tt * h10;
                v[i] += self.offset[i] * dh00 + self.offset_rate[i] * dh10;
            }
        }
        (p, v)
    }

    /// The enforced relative position at time `t`.
    pub(crate) fn at(&self, t: f64) -> [f64; 2] {
        self.enforced(t).0
    }

    /// A sample from the driver at time `t`: position `u` and, per input, its rate (`None`: estimated from
    /// the samples). The enforced motion stays continuous (see the type's documentation).
    pub(crate) fn set(
        &mut self,
        t: f64,
        u: [f64; 2],
        rate: [Option<f64>; 2],
        acc: [Option<f64>; 2],
        release: bool,
    ) {
        self.release = release;
        let replaces = t <= self.sample_times[3];
        if !replaces {
            // A sample on the driver's own line adds nothing (the sub-steps of a retry).
            let [here, here_rate, here_acc] = self.line(t);
            let close = |a: f64, b: f64| (a - b).abs() <= SAME_LINE * (1.0 + a.abs());
            let on_line = (0..2).all(|i| {
                close(u[i], here[i])
                    && rate[i].map_or(true, |r| close(r, here_rate[i]))
                    && acc[i].map_or(!self.acc_given[i], |a| close(a, here_acc[i]))
            });
            if on_line && t > self.t0 {
                return;
            }
            self.samples.copy_within(1.., 0);
            self.sample_times.copy_within(1.., 0);
        }
        self.samples[3] = u;
        self.sample_times[3] = t;
        let tt = self.sample_times;
        // The samples that count: strictly increasing times, newest last (1 to 4 of them).
        let n = 1 + (1..4).take_while(|&k| tt[4 - k - 1] < tt[4 - k]).count();
        let span = tt[3] - tt[2];
        let mut m = [0.0; 2];
        let mut coef = [[0.0; 2]; 2];
        for i in 0..2 {
            let x: [f64; 4] = std::array::from_fn(|k| self.samples[k][i]);
            let (mi, c2, c3) = match (rate[i], acc[i]) {
                // The driver's own polynomial (the standard's meaning of the input derivatives).
                (Some(r), a) => (r, 0.5 * a.unwrap_or(0.0), 0.0),
                (None, _) => newton_slope(&tt, &x, n),
            };
            m[i] = mi;
            coef[0][i] = c2;
            coef[1][i] = c3;
        }
        let (p, v) = self.enforced(t);
        *self = Self {
            rel: u,
            rate: m,
            acc_given: [
                rate[0].is_some() && acc[0].is_some(),
                rate[1].is_some() && acc[1].is_some(),
            ],
            coef,
            t0: t,
            span: if n >= 2 { span } else { 0.0 },
            offset: [p[0] - u[0], p[1] - u[1]],
            offset_rate: [v[0] - m[0], v[1] - m[1]],
            ..*self
        };
    }

    /// Every field, in THE order of the serialized state.
    pub(crate) fn fields(&mut self, f: &mut impl Fields) -> Result<(), String> {
        f.f64_array("external position", &mut self.rel)?;
        f.f64_array("external rate", &mut self.rate)?;
        for g in &mut self.acc_given {
            f.bool("external second derivative given", g)?;
        }
        for c in &mut self.coef {
            f.f64_array("external prediction coefficients", c)?;
        }
        f.f64("external time", &mut self.t0)?;
        f.f64("external sampling interval", &mut self.span)?;
        f.f64_array("external transition offset", &mut self.offset)?;
        f.f64_array("external transition rate", &mut self.offset_rate)?;
        for s in &mut self.samples {
            f.f64_array("external samples", s)?;
        }
        f.f64_array("external sample times", &mut self.sample_times)?;
        f.bool("external release", &mut self.release)
    }

    /// Every real of the record (for the validation of a state read back).
    pub(crate) fn reals(&self) -> impl Iterator<Item = &f64> {
        self.rel
            .iter()
            .chain(&self.rate)
            .chain(self.coef.iter().flatten())
            .chain([&self.t0, &self.span])
            .chain(&self.offset)
            .chain(&self.offset_rate)
            .chain(self.samples.iter().flatten())
            .chain(&self.sample_times)
    }

    /// Ok when the motion enforced at `t` is one the connector can follow; the error says what the driver
    /// should change.
    fn check(&self, t: f64) -> Result<(), VaultError> {
        let ([x, y], v) = self.enforced(t);
        let d = x.hypot(y);
        if !(d <= MAX_REL_DISTANCE) {
            return Err(VaultError::InvalidInput {
                name: "input.xRel",
                msg: format!(
                    "the enforced relative position ({x:.3}, {y:.3}) m at t = {t} s is {d:.3} m from the hands, more than the body allows ({MAX_REL_DISTANCE} m): keep input.xRel, input.yRel and the line they follow with der(input.xRel), der(input.yRel) within {MAX_REL_DISTANCE} m"
                ),
            });
        }
        let speed = v[0].hypot(v[1]);
        if !(speed <= MAX_REL_SPEED) {
            let line = self.rate[0].hypot(self.rate[1]);
            let what = if !(line <= MAX_REL_SPEED) {
                format!(
                    "the input line moves at ({:.3}, {:.3}) m/s ({line:.2} m/s; der(input.xRel), der(input.yRel) as given, or for an input without them the slope of the cubic through its last four values): lower the input derivatives or the change of the position inputs per communication step",
                    self.rate[0], self.rate[1]
                )
            } else {
                let e = self.offset[0].hypot(self.offset[1]);
                let de = self.offset_rate[0].hypot(self.offset_rate[1]);
                format!(
                    "the position inputs set at t = {} s lie {e:.4} m (and {de:.3} m/s) off the motion predicted until then, which the FMU takes up in {:.4} s (one sampling interval of the inputs, at most {INPUT_TRANSITION_TIME} s): change input.xRel, input.yRel and their derivatives less from one communication point to the next, or sample them more often (the transition from a rate mismatch Δu′ overshoots the new rate by up to Δu′/3)",
                    self.t0,
                    self.transition_time()
                )
            };
            return Err(VaultError::InvalidInput {
                name: "input.xRel",
                msg: format!(
                    "the enforced relative motion would reach {speed:.2} m/s at t = {t} s, faster than {MAX_REL_SPEED} m/s: the connector cannot follow; {what}"
                ),
            });
        }
        Ok(())
    }
}

/// The slope at the newest sample and the coefficients of s², s³ (s from the newest sample) of the polynomial
/// through the last `n` (1–4) samples (times `t`, values `x`, oldest first; Newton's divided differences).
fn newton_slope(t: &[f64; 4], x: &[f64; 4], n: usize) -> (f64, f64, f64) {
    let (tc, tb, ta, tz) = (t[3], t[2], t[1], t[0]);
    let (xc, xb, xa, xz) = (x[3], x[2], x[1], x[0]);
    if n < 2 {
        return (0.0, 0.0, 0.0);
    }
    let d1 = (xc - xb) / (tc - tb);
    if n < 3 {
        return (d1, 0.0, 0.0);
    }
    let ba = (xb - xa) / (tb - ta);
    let d2 = (d1 - ba) / (tc - ta);
    let (s1, s2) = (tc - tb, tc - ta);
    if n < 4 {
        return (d1 + d2 * s1, d2, 0.0);
    }
    let az = (xa - xz) / (ta - tz);
    let d3 = (d2 - (ba - az) / (tb - tz)) / (tc - tz);
    (d1 + d2 * s1 + d3 * s1 * s2, d2 + d3 * (s1 + s2), d3)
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
    /// The time from which the solver steps of an external drive are counted: the grid t_grid + k·solver.timeStep.
    pub(crate) grid_origin: f64,
    /// With an external driver, after a call that ended between two grid points: the vault at the last grid
    /// point (what the next call continues from), while `self` is the step from there to the end of the call
    /// (what the outputs show). See [`Vault::advance`].
    pub(crate) grid: Option<Box<Vault>>,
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
            grid: None,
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

    /// Advances to `t_end` in internal steps of at most `solver.timeStep`. On error the state is exactly as
    /// before the call.
    ///
    /// With an external driver (before the release) the solver steps stay on the grid grid_origin +
    /// k·solver.timeStep whatever the calls: a call that ends between two grid points steps to the last one,
    /// then takes a step from there to `t_end` for the outputs, which the next call drops to continue from the
    /// grid point (the connector is enforced at the ends of the steps only, so the motion enforced over the
    /// grid steps is the driver's whatever the communication step). Communication steps shorter than
    /// solver.timeStep therefore do not refine the integration. A release asked at such a point keeps the
    /// step to it (the release happens there).
    pub fn advance(
        &mut self,
        t_end: f64,
        log: &mut dyn FnMut(LogKind, &str),
    ) -> Result<(), VaultError> {
        if self.params.vaulter_motion_source != MotionSource::External
            || self.control.phase == Phase::Flight
        {
            return self.advance_direct(t_end, log);
        }
        let t0 = self.time();
        if !(t_end.is_finite() && t_end >= t0) {
            return Err(VaultError::InvalidInput {
                name: "t_end",
                msg: format!("{t_end} is before the time {t0}"),
            });
        }
        let backup = self.clone();
        let r = self.advance_on_grid(t_end, log);
        if r.is_err() {
            *self = backup;
        }
        r
    }

    fn advance_on_grid(
        &mut self,
        t_end: f64,
        log: &mut dyn FnMut(LogKind, &str),
    ) -> Result<(), VaultError> {
        if let Some(mut committed) = self.grid.take() {
            if !self.ext.release {
                // Back to the last grid point, with the inputs as they are now.
                committed.ext = self.ext;
                *self = *committed;
            }
        }
        let dt = self.params.solver_time_step;
        let k = ((t_end - self.grid_origin) / dt + 1e-6).floor();
        let t_grid = self.grid_origin + k * dt;
        if (t_end - t_grid).abs() <= 1e-6 * dt || t_grid < self.time() - 1e-6 * dt {
            // On the grid (or the vault is off it, after a restored state of another build): plain steps.
            return self.advance_direct(t_end, log);
        }
        if t_grid > self.time() + 1e-6 * dt {
            self.advance_direct(t_grid, log)?;
        }
        let committed = Box::new(self.clone());
        self.advance_direct(t_end, log)?;
        self.grid = Some(committed);
        Ok(())
    }

    /// [`advance`](Self::advance) in equal steps of at most `solver.timeStep` from the current time.
    fn advance_direct(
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
        let a = self.dynamics.stats();
        match self.advance_inner(t_end, log) {
            Ok(()) => {
                let b = self.dynamics.stats();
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
                (self.ext, self.control, self.filter, self.metrics, self.out) = saved;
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
                let h = if self.control.apex_logged {
                    t_end - t
                } else {
                    h
                };
                self.dynamics.advance_free_masses(&self.rig.model, h);
                self.update_outputs();
                continue;
            }
            if self.params.vaulter_motion_source == MotionSource::External {
                // The motion the connector is about to enforce must be one it can follow.
                self.ext.check(t + h)?;
            }
            // The prescribed relative motion of Eq. (4) through the muscle limiter (`control`).
            let Self {
                params,
                reference,
                rig,
                dynamics,
                ext,
                control,
                ..
            } = self;
            let stats = super::control::connected_step(
                params, reference, rig, dynamics, ext, control, &sensor, t, h,
            )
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
        assert!(
            v.outputs().e_residual.abs() < 50.0,
            "{}",
            v.outputs().e_residual
        );
    }

    #[test]
    fn external_line() {
        let mut e = External {
            rate: [0.5, -1.0],
            ..External::at_rest([1.0, 2.0], 2.0)
        };
        assert_eq!(e.at(2.0), [1.0, 2.0]);
        assert_eq!(e.at(4.0), [2.0, 0.0]);
        assert!(check_relative_position([3.5, 0.0]).is_err());
        assert!(check_relative_position([f64::NAN, 0.0]).is_err());
        // A sample on the driver's line changes nothing.
        let before = e;
        e.set(
            3.0,
            [1.5, 1.0],
            [Some(0.5), Some(-1.0)],
            [None, None],
            false,
        );
        assert_eq!(e, before);
        // A new line is joined continuously, position and rate, exactly one sampling interval (1 s here,
        // clamped to INPUT_TRANSITION_TIME) later; the first sample with a given rate is a straight line.
        e.set(
            3.0,
            [1.6, 1.0],
            [Some(0.0), Some(-1.0)],
            [None, None],
            false,
        );
        let (p, v) = e.enforced(3.0);
        assert!(
            (p[0] - 1.5).abs() < 1e-15 && (v[0] - 0.5).abs() < 1e-15,
            "{p:?} {v:?}"
        );
        let t1 = 3.0 + INPUT_TRANSITION_TIME;
        let (p1, v1) = e.enforced(t1);
        assert!(
            (p1[0] - 1.6).abs() < 1e-15 && v1[0].abs() < 1e-11 && v1[1] == -1.0,
            "{p1:?} {v1:?}"
        );
        assert!(
            (p1[1] - (1.0 - INPUT_TRANSITION_TIME)).abs() < 1e-15,
            "{p1:?}"
        );
        let (pm, _) = e.enforced(t1 - 1e-9);
        assert!((pm[0] - 1.6).abs() < 1e-12, "{pm:?}");
    }

    /// A driver on a cubic is predicted exactly from its values (after four samples) over one sampling
    /// interval, and straight on beyond it; a driver that gives its rate and second derivative is followed
    /// along its own parabola.
    #[test]
    fn a_driver_is_predicted_from_its_samples_or_followed_along_its_derivatives() {
        let u = |t: f64| 0.1 + 0.5 * t - 3.0 * t * t + 40.0 * t * t * t;
        let du = |t: f64| 0.5 - 6.0 * t + 120.0 * t * t;
        let mut e = External::at_rest([u(0.0), 0.0], 0.0);
        let h = 0.004;
        for k in 0..6 {
            let t = k as f64 * h;
            e.set(t, [u(t), 0.0], [None, Some(0.0)], [None, None], false);
        }
        let tc = 5.0 * h;
        for s in [0.25, 0.5, 1.0] {
            let (q, dq) = e.predicted(tc + s * h);
            assert!(
                (q[0] - u(tc + s * h)).abs() < 1e-13 && (dq[0] - du(tc + s * h)).abs() < 1e-11,
                "s {s}: {q:?} {dq:?}"
            );
        }
        let (q2, dq2) = e.predicted(tc + 2.0 * h);
        let (q1, dq1) = e.predicted(tc + h);
        assert!((dq2[0] - dq1[0]).abs() < 1e-12);
        assert!((q2[0] - (q1[0] + dq1[0] * h)).abs() < 1e-13);
        // The transition lasts one sampling interval.
        assert_eq!(e.transition_time(), h);
        // Rate and second derivative given: the driver's parabola, also beyond the sampling interval, and a
        // sample on it changes nothing.
        let mut g = External::at_rest([0.0, 0.0], 0.0);
        g.set(0.0, [0.0, 0.0], [Some(0.0); 2], [None; 2], false);
        g.set(
            0.01,
            [0.1, 0.0],
            [Some(2.0), Some(0.0)],
            [Some(-50.0), None],
            false,
        );
        let (q, dq) = g.predicted(0.04);
        assert!(
            (q[0] - (0.1 + 2.0 * 0.03 - 25.0 * 0.03 * 0.03)).abs() < 1e-14,
            "{q:?}"
        );
        assert!((dq[0] - (2.0 - 50.0 * 0.03)).abs() < 1e-13, "{dq:?}");
        let before = g;
        let r = 2.0 - 50.0 * 0.01;
        g.set(
            0.02,
            [0.1 + 0.02 - 25.0 * 1e-4, 0.0],
            [Some(r), Some(0.0)],
            [Some(-50.0), None],
            false,
        );
        assert_eq!(g, before);
    }

    #[test]
    fn without_a_rate_the_samples_give_it() {
        let mut e = External::at_rest([0.0, 0.0], 0.0);
        e.set(0.0, [0.0, 0.0], [None, None], [None, None], false);
        assert_eq!(e.rate, [0.0, 0.0]);
        e.set(0.01, [0.01, -0.02], [None, Some(3.0)], [None, None], false);
        assert!(
            (e.rate[0] - 1.0).abs() < 1e-12 && e.rate[1] == 3.0,
            "{:?}",
            e.rate
        );
        // A second value at the same time replaces the first sample.
        e.set(0.01, [0.02, -0.02], [None, None], [None, None], false);
        assert!(
            (e.rate[0] - 2.0).abs() < 1e-12 && (e.rate[1] + 2.0).abs() < 1e-12,
            "{:?}",
            e.rate
        );
        // A held value: the parabola through (0, 0), (0.01, 0.02), (0.02, 0.02), −100 t² + 3 t, has slope −1
        // at 0.02.
        e.set(0.02, [0.02, -0.02], [None, None], [None, None], false);
        assert!((e.rate[0] + 1.0).abs() < 1e-12, "{:?}", e.rate);
        assert!((e.coef[0][0] + 100.0).abs() < 1e-9, "{:?}", e.coef);
        // Held on: the cubic through four samples, then the held value is still.
        e.set(0.03, [0.02, -0.02], [None, None], [None, None], false);
        e.set(0.04, [0.02, -0.02], [None, None], [None, None], false);
        e.set(0.05, [0.02, -0.02], [None, None], [None, None], false);
        e.set(0.06, [0.02, -0.02], [None, None], [None, None], false);
        assert_eq!(e.rate, [0.0, 0.0]);
        assert_eq!(e.coef, [[0.0; 2]; 2]);
    }
}
