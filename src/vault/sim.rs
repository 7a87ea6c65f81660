//! One vault (Drücker et al. 2018, sections 2.3–2.4): the pole pinned in the box, the 80 kg point mass held at
//! the upper tip by the connector, the motion control of Eq. (3)–(4), the connector's failure (release), the
//! flight under gravity, the paper's initial conditions with the pre-simulated pole velocity, and the outcome
//! metrics. This is the Rust API that the FMU exposes unchanged.
//!
//! Geometry: global x–y at the box, x in the run direction, y up. The pole starts straight at the chord angle
//! φ0 leaning back towards the vaulter (tip at (−L cos φ0, L sin φ0)); node 0 is the base, node n the tip. The tip
//! frame x2–y2 has x2 along the pole's tangent at the tip (base → tip) and rotates with the tip node:
//! ψ = π − φ0 + θ_tip.

use super::serial::{read_params, write_params, Reader, Writer};
use super::{MotionSource, PoleVelocity, ReferenceVault, VaultError, VaultParams};
use crate::engine::constraint::rotated;
use crate::engine::{
    Constraint, Dynamics, Energies, GenAlpha, Model, NewtonSettings, State, StepStats, TubeSection,
};

/// Number of stations along the pole at which its shape is reported.
pub const N_SHAPE_STATIONS: usize = 11;

/// Pre-simulation (section 2.4): pole density factor, duration and step.
const PRESIM_DENSITY_FACTOR: f64 = 1e-6;
const PRESIM_DURATION: f64 = 0.01;
const PRESIM_STEP: f64 = 1e-4;
/// Largest relative position (m) and relative speed (m/s) an external driver may ask of the connector: the
/// chain of Table 1 is 2.53 m long, and no limb moves the body's centre of mass at 15 m/s relative to the hands.
const MAX_REL_DISTANCE: f64 = 3.0;
const MAX_REL_SPEED: f64 = 15.0;
/// Time constant of the sensor tracking filters (s).
pub const SENSOR_TIME_CONSTANT: f64 = 0.01;
/// Fraction of a step within which an event is taken at the step's start or end (see `event_step`).
const EVENT_SNAP: f64 = 0.1;
/// Smallest h_m,rel range over which the second part of the reference vault is laid (see `control_events`).
const MIN_HREL_SPAN: f64 = 0.05;
/// Crossbar window behind the box for a valid trial (section 3, IAAF).
const VALID_X: (f64, f64) = (0.0, 0.8);

/// Phase of the vault.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Connector active, control by the pole angle f(φ) (φ ≤ switch angle).
    PoleAngle = 1,
    /// Connector active, control by the relative height f(h_m,rel).
    RelativeHeight = 2,
    /// Pole released: the mass flies under gravity only.
    Flight = 3,
}

impl Phase {
    fn from_u64(v: u64) -> Option<Self> {
        match v {
            1 => Some(Self::PoleAngle),
            2 => Some(Self::RelativeHeight),
            3 => Some(Self::Flight),
            _ => None,
        }
    }
}

/// Category of a log message produced while advancing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LogKind {
    /// Pole release, phase switch, h_max reached.
    Events,
    /// Newton statistics, step cuts.
    Solver,
}

/// Everything a vault reports at its current time. SI units, angles in radians.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Outputs {
    pub time: f64,
    pub mass_x: f64,
    pub mass_y: f64,
    pub mass_vx: f64,
    pub mass_vy: f64,
    pub mass_ax: f64,
    pub mass_ay: f64,
    pub tip_x: f64,
    pub tip_y: f64,
    /// φ, Eq. (3).
    pub chord_angle: f64,
    pub chord_length: f64,
    /// 1 − chord/L.
    pub chord_shortening: f64,
    /// h_m / L, Eq. (3).
    pub h_rel: f64,
    /// Relative position of the mass in the tip frame x2–y2 (enforced while connected, measured after).
    pub x_rel: f64,
    pub y_rel: f64,
    /// Force the connector exerts on the mass (global x, y) and its moment on the pole tip.
    pub connector_fx: f64,
    pub connector_fy: f64,
    pub connector_moment: f64,
    /// Force of the planting box on the pole.
    pub box_fx: f64,
    pub box_fy: f64,
    pub e_kin_mass: f64,
    pub e_kin_pole: f64,
    pub e_strain: f64,
    pub e_pot: f64,
    /// Work done on the system by the connector (the vaulter's muscles) since the start.
    pub w_connector: f64,
    /// (E_kin + E_strain + E_pot) − (initial) − W_connector.
    pub e_residual: f64,
    pub phase: i32,
    pub released: bool,
    /// Release time (−1 before the release).
    pub release_time: f64,
    /// Position and velocity of the mass at the release (0 before it).
    pub release_x: f64,
    pub release_y: f64,
    pub release_vx: f64,
    pub release_vy: f64,
    /// Running maximum of the mass height since take-off and its x-position.
    pub h_max: f64,
    pub x_at_h_max: f64,
    /// 0 ≤ x_at_h_max ≤ 0.8 m (section 3).
    pub valid: bool,
    pub max_chord_shortening: f64,
    pub time_max_chord_shortening: f64,
    /// Largest bending strain |κ| R seen so far.
    pub max_bending_strain: f64,
    pub shape_x: [f64; N_SHAPE_STATIONS],
    pub shape_y: [f64; N_SHAPE_STATIONS],
}

/// The pre-simulated initial pole velocity (section 2.4): a cubic along the pole for each velocity component
/// (the profile "has velocity components in the horizontal and vertical directions and is not necessarily
/// perpendicular to the pole"), v(s) = c1 s + c2 s² + c3 s³, meeting the paper's four conditions on the speed:
/// zero at the base; the pre-simulation's tip velocity; the position s_m and the value of the maximum (the
/// velocity at s_m equals the pre-simulation's and v′(s_m) = 0, so |v| is stationary there).
#[derive(Clone, Debug, PartialEq)]
pub struct PoleProfile {
    /// Nodal speeds of the pre-simulation at its end, from base to tip.
    pub presim_speed: Vec<f64>,
    /// Arc length of the speed maximum, its value, and the tip speed of the pre-simulation.
    pub s_max: f64,
    pub v_max: f64,
    pub v_tip: f64,
    /// Cubic coefficients of v_x(s) and v_y(s).
    pub coef: [[f64; 3]; 2],
}

impl PoleProfile {
    /// The fitted velocity at arc length s.
    pub fn velocity(&self, s: f64) -> [f64; 2] {
        self.coef.map(|[a, b, c]| s * (a + s * (b + s * c)))
    }

    /// The fitted speed at arc length s.
    pub fn speed(&self, s: f64) -> f64 {
        let [vx, vy] = self.velocity(s);
        vx.hypot(vy)
    }
}

/// Outcome metrics accumulated during the run.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Metrics {
    phase: Phase,
    release_time: f64,
    /// Mass position and velocity at the release: x, y, vx, vy.
    release_state: [f64; 4],
    h_max: f64,
    x_at_h_max: f64,
    apex_logged: bool,
    max_short: f64,
    t_max_short: f64,
    max_strain: f64,
    /// Tracking filter of the sensor φ: [[value, rate], [time, value of the last reading]].
    filter: [[f64; 2]; 2],
    /// Affine map h_m,rel → table h_m,rel of the second part: [h at the switch, table start, scale].
    hrel_map: [f64; 3],
}

impl Metrics {
    /// The h_m,rel at which the second-part table is read.
    fn table_hrel(&self, hrel: f64) -> f64 {
        let [h_switch, h_table, scale] = self.hrel_map;
        h_table + (hrel - h_switch) * scale
    }
}

/// Sensor readings of Eq. (3) and their rates.
#[derive(Clone, Copy, Debug)]
struct Sensor {
    phi: f64,
    dphi: f64,
    hrel: f64,
    dhrel: f64,
}

/// External motion input: relative position at `t0` and its rate.
#[derive(Clone, Copy, Debug, PartialEq)]
struct External {
    rel: [f64; 2],
    rate: [f64; 2],
    t0: f64,
    release: bool,
}

/// One vault simulation.
#[derive(Clone, Debug)]
pub struct Vault {
    params: VaultParams,
    reference: ReferenceVault,
    rig: Rig,
    dynamics: Dynamics,
    ext: External,
    metrics: Metrics,
    profile: Option<PoleProfile>,
    out: Outputs,
}

/// The model of section 2 — pole, pin, mass and connector — and where its parts sit.
#[derive(Clone, Debug)]
struct Rig {
    model: Model,
    /// Tip node, mass dofs, the pin's two constraints, the connector.
    tip: usize,
    mass_dofs: [usize; 2],
    pins: [usize; 2],
    conn: usize,
    /// Reference angle of the tip frame x2 (base → tip).
    psi0: f64,
}

impl Rig {
    /// The pole straight at the initial chord angle, pinned at the base, the mass at `rel0` in x2–y2.
    fn new(p: &VaultParams, density_factor: f64, rel0: [f64; 2]) -> Self {
        let sec = TubeSection {
            rho: p.pole_density * density_factor,
            ..p.section()
        };
        let (c, s) = (p.pole_angle.cos(), p.pole_angle.sin());
        let mut model = Model::new(p.gravity);
        let nodes = model.add_beam(
            [0.0, 0.0],
            [-p.pole_length * c, p.pole_length * s],
            p.n_elements,
            &sec,
        );
        let tip = *nodes.last().expect("at least two nodes");
        let pins = model.pin(nodes[0]);
        let psi0 = std::f64::consts::PI - p.pole_angle;
        let r = rotated(psi0, rel0);
        let tp = model.nodes[tip];
        let mass = model.add_mass(p.vaulter_mass, [tp[0] + r[0], tp[1] + r[1]]);
        let mass_dofs = [model.mass_dof(mass, 0), model.mass_dof(mass, 1)];
        let node_dofs = [
            Model::node_dof(tip, 0),
            Model::node_dof(tip, 1),
            Model::node_dof(tip, 2),
        ];
        let conn = model.add_constraint(Constraint::connector(node_dofs, mass_dofs, psi0, rel0));
        Self {
            model,
            tip,
            mass_dofs,
            pins,
            conn,
            psi0,
        }
    }
}

fn settings(p: &VaultParams) -> NewtonSettings {
    NewtonSettings {
        tol: p.tolerance,
        max_iter: 25,
        max_cuts: 6,
        length_scale: p.pole_length,
    }
}

fn solver_err(e: crate::engine::SolverError, t: f64) -> VaultError {
    VaultError::Solver {
        time: t,
        msg: e.to_string(),
    }
}

/// A relative position the body can take: finite and within reach of the hands.
fn check_relative_position([x, y]: [f64; 2]) -> Result<(), VaultError> {
    for (name, v) in [("x_rel", x), ("y_rel", y)] {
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
            name: "x_rel",
            msg: format!(
                "relative position ({x}, {y}) is {d:.3} m from the hands, more than the body allows ({MAX_REL_DISTANCE} m)"
            ),
        });
    }
    Ok(())
}

/// Pole angle φ (Eq. 3) and its rate from the tip position and velocity.
fn pole_angle(x: f64, y: f64, vx: f64, vy: f64) -> (f64, f64) {
    let r2 = x * x + y * y;
    let r = r2.sqrt();
    let phi = (y / r).clamp(-1.0, 1.0).asin();
    // d/dt asin(y/r) = (ẏ r² − y (x ẋ + y ẏ)) / (r³ cos φ) = sign(−x)·(... ) handled via atan2 form:
    // φ = atan2(y, |x|) ⇒ φ̇ = (|x| ẏ − y d|x|/dt) / r².
    let ax = x.abs();
    let dax = if x < 0.0 { -vx } else { vx };
    (phi, (ax * vy - y * dax) / r2)
}

impl Vault {
    /// Builds the initial state of a vault (section 2.4): pole straight at `pole_angle`, base pinned, the mass
    /// at the reference take-off position in x2–y2 with the take-off velocity, and the pole either at rest or
    /// with the pre-simulated velocity profile.
    pub fn new(params: VaultParams, reference: ReferenceVault) -> Result<Self, VaultError> {
        let rel0 = reference.takeoff_com();
        Self::new_at(params, reference, rel0, 0.0)
    }

    /// [`new`](Self::new) with the mass starting at `rel0` in x2–y2 instead of the reference take-off posture
    /// (an external driver's own starting posture), and the take-off at time `t0` instead of 0 (every time the
    /// vault reports is then on that clock).
    pub fn new_at(
        params: VaultParams,
        reference: ReferenceVault,
        rel0: [f64; 2],
        t0: f64,
    ) -> Result<Self, VaultError> {
        params.validate()?;
        check_relative_position(rel0)?;
        if !t0.is_finite() {
            return Err(VaultError::InvalidInput {
                name: "t0",
                msg: format!("start time {t0} is not finite"),
            });
        }
        let v0 = [
            params.takeoff_speed * params.takeoff_angle.cos(),
            params.takeoff_speed * params.takeoff_angle.sin(),
        ];
        let profile = match params.pole_velocity {
            PoleVelocity::AtRest => None,
            PoleVelocity::Presimulated => Some(Self::presimulate(&params, rel0, v0)?),
        };
        let rig = Rig::new(&params, 1.0, rel0);
        let (model, mass_dofs) = (&rig.model, rig.mass_dofs);
        let q0 = model.reference_q();
        let mut vel = vec![0.0; model.n_dof()];
        if let Some(pr) = &profile {
            Self::apply_profile(model, &params, pr, &mut vel);
        }
        vel[mass_dofs[0]] = v0[0];
        vel[mass_dofs[1]] = v0[1];
        let ga = GenAlpha::new(params.rho_inf);
        let mut dynamics = Dynamics::new(model, t0, q0, vel, ga, settings(&params))
            .map_err(|e| solver_err(e, t0))?;
        // The connector takes up the mass at take-off: project onto G v = 0 (an impulsive, plastic start; with
        // the pre-simulated profile the correction is small).
        let w = vec![0.0; model.n_lagrange()];
        dynamics
            .project_velocities(model, &w)
            .map_err(|e| solver_err(e, 0.0))?;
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
            metrics: Metrics {
                phase: Phase::PoleAngle,
                release_time: -1.0,
                release_state: [0.0; 4],
                h_max: y0,
                x_at_h_max: x0,
                apex_logged: false,
                max_short: 0.0,
                t_max_short: 0.0,
                max_strain: 0.0,
                filter: [[0.0; 2]; 2],
                hrel_map: [0.0, 0.0, 1.0],
            },
            profile,
            out: Outputs::default(),
        };
        let z = v.raw_sensor();
        // Start on the steady state of a ramp with the initial rate (estimate = reading).
        let lag = 2.0 * SENSOR_TIME_CONSTANT;
        v.metrics.filter = [[z.phi - lag * z.dphi, z.dphi], [t0, z.phi]];
        v.update_outputs();
        Ok(v)
    }

    /// The pre-simulation of section 2.4: pole density reduced by six orders of magnitude, only the mass
    /// velocity given, run for 0.01 s (the oscillations decay); the nodal speeds are fitted by a cubic p(s) with
    /// p(0) = 0, p(L) = tip speed, and the position and value of the maximum matched (p(s_m) = v_m, p′(s_m) = 0).
    fn presimulate(
        p: &VaultParams,
        rel0: [f64; 2],
        v0: [f64; 2],
    ) -> Result<PoleProfile, VaultError> {
        let Rig {
            mut model,
            mass_dofs,
            ..
        } = Rig::new(p, PRESIM_DENSITY_FACTOR, rel0);
        let mut vel = vec![0.0; model.n_dof()];
        vel[mass_dofs[0]] = v0[0];
        vel[mass_dofs[1]] = v0[1];
        let ga = GenAlpha::new(p.rho_inf);
        let mut d = Dynamics::new(&model, 0.0, model.reference_q(), vel, ga, settings(p))
            .map_err(|e| solver_err(e, 0.0))?;
        d.project_velocities(&model, &vec![0.0; model.n_lagrange()])
            .map_err(|e| solver_err(e, 0.0))?;
        let steps = (PRESIM_DURATION / PRESIM_STEP).round() as usize;
        for _ in 0..steps {
            d.advance(&mut model, PRESIM_STEP, &mut |_, _, _| {})
                .map_err(|e| VaultError::Solver {
                    time: d.state.t,
                    msg: format!("pre-simulation: {e}"),
                })?;
        }
        let n = model.nodes.len();
        let ds = p.pole_length / (n - 1) as f64;
        let speed: Vec<f64> = (0..n)
            .map(|i| d.state.v[3 * i].hypot(d.state.v[3 * i + 1]))
            .collect();
        // The maximum of the profile (Fig. 6): the largest interior local maximum of the nodal speeds (the tip,
        // carried by the mass, can be faster still; that is condition 2, not 3–4). None: the end nodes.
        let (i_max, v_max) = (1..n - 1)
            .filter(|&i| speed[i] >= speed[i - 1] && speed[i] >= speed[i + 1])
            .map(|i| (i, speed[i]))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap_or((n - 1, speed[n - 1]));
        let v_tip = speed[n - 1];
        let l = p.pole_length;
        let s_max = i_max as f64 * ds;
        let vel_of = |i: usize| [d.state.v[3 * i], d.state.v[3 * i + 1]];
        let coef = [0, 1].map(|c| {
            let (vm, vt) = (vel_of(i_max)[c], vel_of(n - 1)[c]);
            if i_max < n - 1 {
                // [s_m, s_m², s_m³; 1, 2 s_m, 3 s_m²; L, L², L³] c = [v_m, 0, v_tip].
                solve3(
                    [
                        [s_max, s_max * s_max, s_max.powi(3)],
                        [1.0, 2.0 * s_max, 3.0 * s_max * s_max],
                        [l, l * l, l.powi(3)],
                    ],
                    [vm, 0.0, vt],
                )
            } else {
                // No interior maximum: the tip velocity with zero slope there.
                solve3(
                    [
                        [l, l * l, l.powi(3)],
                        [1.0, 2.0 * l, 3.0 * l * l],
                        [0.5 * l, 0.25 * l * l, 0.125 * l.powi(3)],
                    ],
                    [vt, 0.0, vel_of((n - 1) / 2)[c]],
                )
            }
        });
        Ok(PoleProfile {
            presim_speed: speed,
            s_max,
            v_max,
            v_tip,
            coef,
        })
    }

    /// Initial pole velocities from the profile at the nodes; nodal rotation rates from the tangent's rate
    /// (central differences of the velocity along the pole).
    fn apply_profile(model: &Model, p: &VaultParams, pr: &PoleProfile, vel: &mut [f64]) {
        let n = model.nodes.len();
        let ds = p.pole_length / (n - 1) as f64;
        for i in 0..n {
            let [vx, vy] = pr.velocity(i as f64 * ds);
            vel[3 * i] = vx;
            vel[3 * i + 1] = vy;
        }
        let (c, s) = (p.pole_angle.cos(), p.pole_angle.sin());
        for i in 0..n {
            let (a, b) = if i == 0 {
                (0, 1)
            } else if i == n - 1 {
                (n - 2, n - 1)
            } else {
                (i - 1, i + 1)
            };
            let h = (b - a) as f64 * ds;
            let dv = [
                (vel[3 * b] - vel[3 * a]) / h,
                (vel[3 * b + 1] - vel[3 * a + 1]) / h,
            ];
            // θ̇ = t × dv/ds with t = (−c, s).
            vel[3 * i + 2] = -c * dv[1] - s * dv[0];
        }
    }

    pub fn params(&self) -> &VaultParams {
        &self.params
    }

    pub fn reference(&self) -> &ReferenceVault {
        &self.reference
    }

    /// The pre-simulated pole profile (None when the pole starts at rest).
    pub fn pole_profile(&self) -> Option<&PoleProfile> {
        self.profile.as_ref()
    }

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

    /// Sets the external relative motion (used when `motion_source` is External): position (x_rel, y_rel) in the
    /// tip frame x2–y2 at the current time and its rate, so that inside the next `advance` the position is
    /// x_rel + dx_rel·(t − t_now); `release` = true makes the connector fail at the start of the next step.
    pub fn set_external_input(
        &mut self,
        x_rel: f64,
        y_rel: f64,
        dx_rel: f64,
        dy_rel: f64,
        release: bool,
    ) -> Result<(), VaultError> {
        for (name, v) in [
            ("x_rel", x_rel),
            ("y_rel", y_rel),
            ("der(x_rel)", dx_rel),
            ("der(y_rel)", dy_rel),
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

    /// Advances to `t_end` in internal steps of at most `params.time_step`. On error the state is exactly as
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
        if self.params.motion_source == MotionSource::External
            && self.metrics.phase != Phase::Flight
        {
            // The driver's motion over the whole call must be one the connector can follow.
            let dt = t_end - t0;
            let target = [
                self.ext.rel[0] + self.ext.rate[0] * (t_end - self.ext.t0),
                self.ext.rel[1] + self.ext.rate[1] * (t_end - self.ext.t0),
            ];
            let cur = [self.out.x_rel, self.out.y_rel];
            let jump = (target[0] - cur[0]).hypot(target[1] - cur[1]);
            if dt > 0.0 && jump > MAX_REL_SPEED * dt {
                return Err(VaultError::InvalidInput {
                    name: "x_rel",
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
        let (ext, metrics, out) = (self.ext, self.metrics, self.out.clone());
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
                (self.ext, self.metrics, self.out) = (ext, metrics, out);
                Err(e)
            }
        }
    }

    fn advance_inner(
        &mut self,
        t_end: f64,
        log: &mut dyn FnMut(LogKind, &str),
    ) -> Result<(), VaultError> {
        let dt = self.params.time_step;
        let eps = 1e-9 * dt;
        while self.time() < t_end - eps {
            let t = self.time();
            // Equal steps of at most `time_step` to the end of the call (no sliver at the end: the
            // generalized-α recursions want neighbouring steps of similar size).
            let remaining = t_end - t;
            let h = remaining / (remaining / dt - 1e-9).ceil().max(1.0);
            let sensor = self.sensor();
            self.control_events(&sensor, h, log);
            let h = self.event_step(&sensor, h);
            if self.metrics.phase == Phase::Flight {
                // After the release only the mass is followed (as in the paper's Fig. 7): its flight is exact,
                // and the pole is left where it was released.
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
                metrics,
                ..
            } = self;
            let (model, conn) = (&mut rig.model, rig.conn);
            let phase = metrics.phase;
            let mut prescribe = |m: &mut Model, _: &State, t_new: f64| {
                let dt = t_new - t;
                let rel = match (phase, params.motion_source) {
                    (Phase::Flight, _) => return,
                    (_, MotionSource::External) => [
                        ext.rel[0] + ext.rate[0] * (t_new - ext.t0),
                        ext.rel[1] + ext.rate[1] * (t_new - ext.t0),
                    ],
                    (Phase::PoleAngle, MotionSource::Reference) => {
                        reference.com_by_angle(sensor.phi + sensor.dphi * dt)
                    }
                    (Phase::RelativeHeight, MotionSource::Reference) => reference.com_by_hrel_with(
                        metrics.table_hrel(sensor.hrel + sensor.dhrel * dt),
                        params.interpolation,
                    ),
                };
                if let Constraint::Connector { rel: r, .. } = &mut m.constraints[conn] {
                    *r = rel;
                }
            };
            let stats = dynamics
                .advance(model, h, &mut prescribe)
                .map_err(|e| solver_err(e, t))?;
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
    fn raw_sensor(&self) -> Sensor {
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

    /// The sensors at the start of a step, for the extrapolation of Eq. (3) to its end. The tip of the pole
    /// vibrates at high frequency, and feeding φ straight into the 80 kg relative motion closes an unstable loop
    /// (the connector force then excites the pole harder). Like a real sensor, φ goes through a critically
    /// damped second-order tracking filter (time constant [`SENSOR_TIME_CONSTANT`], solved exactly for the
    /// readings joined linearly), whose ramp lag 2τ is compensated: estimate = value + rate·2τ.
    /// h_m,rel comes from the heavy mass, whose motion is smooth: it is used as measured.
    fn sensor(&mut self) -> Sensor {
        let z = self.raw_sensor();
        let t = self.time();
        let f = &mut self.metrics.filter;
        let h = t - f[1][0];
        if h > 0.0 {
            // Exact response over the interval to the readings joined linearly (first-order hold): relative
            // to the ramp's steady state (lag 2s/ω, rate s) the deviation decays by exp(A h), with
            // exp(A h) = e^{−ωh} [[1 + ωh, h], [−ω²h, 1 − ωh]].
            let w = 1.0 / SENSOR_TIME_CONSTANT;
            let (z0, z1) = (f[1][1], z.phi);
            let slope = (z1 - z0) / h;
            let e0 = f[0][0] - (z0 - 2.0 * slope / w);
            let d0 = f[0][1] - slope;
            let k = (-w * h).exp();
            let e1 = k * ((1.0 + w * h) * e0 + h * d0);
            let d1 = k * (-w * w * h * e0 + (1.0 - w * h) * d0);
            f[0][0] = z1 - 2.0 * slope / w + e1;
            f[0][1] = slope + d1;
            f[1] = [t, z1];
        }
        let lag = 2.0 * SENSOR_TIME_CONSTANT;
        Sensor {
            phi: f[0][0] + lag * f[0][1],
            dphi: f[0][1],
            hrel: z.hrel,
            dhrel: z.dhrel,
        }
    }

    /// Shortens a step so that it ends where the pole angle reaches the switch angle or h_m,rel the release
    /// value (linear extrapolation): events then happen at their time, not at the next multiple of the step
    /// (a release 1 ms late changes h_max by ~2 cm, the connector's power being ~15 kW). An event within
    /// [`EVENT_SNAP`] of either end of the step is taken at that end, so no step is shorter than that fraction.
    fn event_step(&self, s: &Sensor, h: f64) -> f64 {
        let p = &self.params;
        let cross = |x: f64, dx: f64, target: f64| {
            if dx > 0.0 && x < target {
                let theta = (target - x) / (dx * h);
                if (EVENT_SNAP..=1.0 - EVENT_SNAP).contains(&theta) {
                    return theta * h;
                }
            }
            h
        };
        match (self.metrics.phase, p.motion_source) {
            (Phase::PoleAngle, MotionSource::Reference) => cross(s.phi, s.dphi, p.switch_angle),
            (Phase::RelativeHeight, MotionSource::Reference) => {
                cross(s.hrel, s.dhrel, p.release_hrel)
            }
            _ => h,
        }
    }

    /// Phase switch (Eq. 4, one way) and release at the start of a step of size h.
    fn control_events(&mut self, sensor: &Sensor, h: f64, log: &mut dyn FnMut(LogKind, &str)) {
        let t = self.time();
        let Sensor {
            phi,
            dphi,
            hrel,
            dhrel,
        } = *sensor;
        // An event is due when the quantity reaches its threshold within EVENT_SNAP of the coming step.
        let tol = EVENT_SNAP * h;
        if self.metrics.phase == Phase::PoleAngle
            && self.params.motion_source == MotionSource::Reference
            && phi + dphi.max(0.0) * tol >= self.params.switch_angle
        {
            self.metrics.phase = Phase::RelativeHeight;
            // The second part of the reference vault (maximum bend → release) is laid over the h_m,rel that
            // this vault actually has left, from the switch to the release value: the relative motion is
            // continuous at the switch (whatever h_m,rel a pole of this stiffness reaches there), and the
            // release keyframe is reached when the connector fails.
            let table = self.reference.hrel_table();
            let (h0, h1) = (table[0].0, table[table.len() - 1].0);
            let span = (self.params.release_hrel - hrel).max(MIN_HREL_SPAN);
            self.metrics.hrel_map = [hrel, h0, (h1 - h0) / span];
            log(
                LogKind::Events,
                &format!("t = {t:.4} s: pole angle {:.2}° passes the switch angle, control by h_m,rel = {hrel:.4}", phi.to_degrees()),
            );
        }
        let release = match self.params.motion_source {
            MotionSource::Reference => {
                self.metrics.phase == Phase::RelativeHeight
                    && hrel + dhrel.max(0.0) * tol >= self.params.release_hrel
            }
            MotionSource::External => self.ext.release && self.metrics.phase != Phase::Flight,
        };
        if release {
            self.metrics.phase = Phase::Flight;
            self.metrics.release_time = t;
            self.dynamics.release(&mut self.rig.model, self.rig.conn);
            let st = &self.dynamics.state;
            let [mx, my] = self.rig.mass_dofs;
            self.metrics.release_state = [st.q[mx], st.q[my], st.v[mx], st.v[my]];
            log(
                LogKind::Events,
                &format!(
                    "t = {t:.4} s: pole released at h_m,rel = {hrel:.4}, mass at ({:.3}, {:.3}) m moving ({:.3}, {:.3}) m/s",
                    st.q[self.rig.mass_dofs[0]], st.q[self.rig.mass_dofs[1]], st.v[self.rig.mass_dofs[0]], st.v[self.rig.mass_dofs[1]]
                ),
            );
        }
        if self.metrics.phase == Phase::Flight
            && !self.metrics.apex_logged
            && self.dynamics.state.v[self.rig.mass_dofs[1]] < 0.0
        {
            self.metrics.apex_logged = true;
            log(
                LogKind::Events,
                &format!(
                    "t = {t:.4} s: h_max = {:.4} m at x = {:.4} m",
                    self.metrics.h_max, self.metrics.x_at_h_max
                ),
            );
        }
    }

    pub fn outputs(&self) -> &Outputs {
        &self.out
    }

    /// Whether the vault has released and passed its apex (nothing more to learn).
    pub fn finished(&self) -> bool {
        self.metrics.apex_logged
    }

    fn update_outputs(&mut self) {
        let st = &self.dynamics.state;
        let l = self.params.pole_length;
        let d = Model::node_dof(self.rig.tip, 0);
        let (tx, ty) = (st.q[d], st.q[d + 1]);
        let [mx, my] = [st.q[self.rig.mass_dofs[0]], st.q[self.rig.mass_dofs[1]]];
        let chord = tx.hypot(ty);
        let (phi, _) = pole_angle(tx, ty, 0.0, 0.0);
        let m = &mut self.metrics;
        if my > m.h_max {
            m.h_max = my;
            m.x_at_h_max = mx;
        }
        let short = 1.0 - chord / l;
        if short > m.max_short {
            m.max_short = short;
            m.t_max_short = st.t;
        }
        m.max_strain = m.max_strain.max(self.dynamics.bending_strain);
        // Relative position in x2–y2: R(ψ)ᵀ (p_m − p_tip).
        let psi = self.rig.psi0 + st.q[d + 2];
        let (s, c) = psi.sin_cos();
        let (dx, dy) = (mx - tx, my - ty);
        let lam_c = self
            .dynamics
            .constraint_multipliers(&self.rig.model, self.rig.conn);
        let (lc0, lc1) = (lam_c[0], lam_c[1]);
        let rr = rotated(psi, [c * dx + s * dy, -s * dx + c * dy]);
        let lam_p = [
            self.dynamics
                .constraint_multipliers(&self.rig.model, self.rig.pins[0])[0],
            self.dynamics
                .constraint_multipliers(&self.rig.model, self.rig.pins[1])[0],
        ];
        let e = &self.dynamics.energy;
        let o = &mut self.out;
        o.time = st.t;
        o.mass_x = mx;
        o.mass_y = my;
        o.mass_vx = st.v[self.rig.mass_dofs[0]];
        o.mass_vy = st.v[self.rig.mass_dofs[1]];
        o.mass_ax = st.acc[self.rig.mass_dofs[0]];
        o.mass_ay = st.acc[self.rig.mass_dofs[1]];
        o.tip_x = tx;
        o.tip_y = ty;
        o.chord_angle = phi;
        o.chord_length = chord;
        o.chord_shortening = short;
        o.h_rel = my / l;
        o.x_rel = c * dx + s * dy;
        o.y_rel = -s * dx + c * dy;
        // Constraint force on the system is −Gᵀλ: on the mass −λ; on the tip rotation −λ·∂g/∂θ = −λ·(−dR/dψ r).
        o.connector_fx = -lc0;
        o.connector_fy = -lc1;
        o.connector_moment = -(lc0 * rr[1] - lc1 * rr[0]);
        o.box_fx = -lam_p[0];
        o.box_fy = -lam_p[1];
        o.e_kin_mass = e.kinetic_masses;
        o.e_kin_pole = e.kinetic_beams;
        o.e_strain = e.strain;
        o.e_pot = e.potential;
        o.w_connector = e.work_constraints;
        o.e_residual = e.residual();
        o.phase = m.phase as i32;
        o.released = m.phase == Phase::Flight;
        o.release_time = m.release_time;
        [o.release_x, o.release_y, o.release_vx, o.release_vy] = m.release_state;
        o.h_max = m.h_max;
        o.x_at_h_max = m.x_at_h_max;
        o.valid = (VALID_X.0..=VALID_X.1).contains(&m.x_at_h_max);
        o.max_chord_shortening = m.max_short;
        o.time_max_chord_shortening = m.t_max_short;
        o.max_bending_strain = m.max_strain;
        let n_el = self.rig.model.elements.len();
        for k in 0..N_SHAPE_STATIONS {
            let x = k as f64 / (N_SHAPE_STATIONS - 1) as f64 * n_el as f64;
            let i = (x.floor() as usize).min(n_el - 1);
            let f = x - i as f64;
            o.shape_x[k] = (1.0 - f) * st.q[3 * i] + f * st.q[3 * (i + 1)];
            o.shape_y[k] = (1.0 - f) * st.q[3 * i + 1] + f * st.q[3 * (i + 1) + 1];
        }
    }

    /// Runs to `t_end` (or until the apex after release when `stop_at_apex`) and returns the outputs every
    /// `dt_out` (including the start).
    pub fn run(
        &mut self,
        t_end: f64,
        dt_out: f64,
        stop_at_apex: bool,
    ) -> Result<Vec<Outputs>, VaultError> {
        let mut hist = vec![self.out.clone()];
        let n = (t_end / dt_out).round() as usize;
        for k in 1..=n {
            self.advance(k as f64 * dt_out, &mut |_, _| {})?;
            hist.push(self.out.clone());
            if stop_at_apex && self.finished() {
                break;
            }
        }
        Ok(hist)
    }

    /// Self-contained binary form of the whole state (parameters included; not the reference vault).
    pub fn serialize(&self, out: &mut Vec<u8>) {
        let mut w = Writer(std::mem::take(out));
        w.u64(STATE_VERSION);
        write_params(&mut w, &self.params);
        let st = &self.dynamics.state;
        w.f64(st.t);
        for v in [&st.q, &st.v, &st.a, &st.acc, &st.lam] {
            w.f64s(v);
        }
        let e = &self.dynamics.energy;
        for v in [
            e.kinetic_beams,
            e.kinetic_masses,
            e.strain,
            e.potential,
            e.work_constraints,
            e.initial,
        ] {
            w.f64(v);
        }
        let tot = self.dynamics.total;
        for v in [tot.steps, tot.iterations, tot.cuts] {
            w.u64(v as u64);
        }
        if let Constraint::Connector { rel, active, .. } = self.rig.model.constraints[self.rig.conn]
        {
            w.f64(rel[0]);
            w.f64(rel[1]);
            w.bool(active);
        }
        let x = &self.ext;
        for v in [x.rel[0], x.rel[1], x.rate[0], x.rate[1], x.t0] {
            w.f64(v);
        }
        w.bool(x.release);
        let m = &self.metrics;
        w.u64(m.phase as u64);
        for v in [m.release_time, m.h_max, m.x_at_h_max]
            .iter()
            .chain(&m.release_state)
        {
            w.f64(*v);
        }
        w.bool(m.apex_logged);
        for v in [m.max_short, m.t_max_short, m.max_strain] {
            w.f64(v);
        }
        for v in m.filter.iter().flatten().chain(&m.hrel_map) {
            w.f64(*v);
        }
        match &self.profile {
            None => w.bool(false),
            Some(pr) => {
                w.bool(true);
                w.f64s(&pr.presim_speed);
                for v in [pr.s_max, pr.v_max, pr.v_tip]
                    .iter()
                    .chain(pr.coef.iter().flatten())
                {
                    w.f64(*v);
                }
            }
        }
        *out = w.0;
    }

    /// Inverse of [`serialize`](Self::serialize); `reference` is the reference vault the state was run with.
    pub fn deserialize(bytes: &[u8], reference: ReferenceVault) -> Result<Self, VaultError> {
        Self::read_state(bytes, reference).map_err(VaultError::State)
    }

    fn read_state(bytes: &[u8], reference: ReferenceVault) -> Result<Self, String> {
        let mut r = Reader::new(bytes);
        let version = r.u64("version")?;
        if version != STATE_VERSION {
            return Err(format!(
                "state version {version}, this build reads {STATE_VERSION}"
            ));
        }
        let p = read_params(&mut r)?;
        p.validate().map_err(|e| format!("parameters: {e}"))?;
        let rel0 = reference.takeoff_com();
        let mut rig = Rig::new(&p, 1.0, rel0);
        let (nd, nl) = (rig.model.n_dof(), rig.model.n_lagrange());
        let t = r.f64("time")?;
        let state = State {
            t,
            q: r.f64s("q", nd)?,
            v: r.f64s("v", nd)?,
            a: r.f64s("a", nd)?,
            acc: r.f64s("acc", nd)?,
            lam: r.f64s("lambda", nl)?,
        };
        let energy = Energies {
            kinetic_beams: r.f64("energy")?,
            kinetic_masses: r.f64("energy")?,
            strain: r.f64("energy")?,
            potential: r.f64("energy")?,
            work_constraints: r.f64("energy")?,
            initial: r.f64("energy")?,
        };
        let total = StepStats {
            steps: r.len("stats")?,
            iterations: r.len("stats")?,
            cuts: r.len("stats")?,
        };
        let rel = [r.f64("connector")?, r.f64("connector")?];
        let active = r.bool("connector")?;
        if let Constraint::Connector {
            rel: cr,
            active: ca,
            ..
        } = &mut rig.model.constraints[rig.conn]
        {
            *cr = rel;
            *ca = active;
        }
        let ext = External {
            rel: [r.f64("external")?, r.f64("external")?],
            rate: [r.f64("external")?, r.f64("external")?],
            t0: r.f64("external")?,
            release: r.bool("external")?,
        };
        let metrics = Metrics {
            phase: Phase::from_u64(r.u64("phase")?).ok_or("invalid phase")?,
            release_time: r.f64("metrics")?,
            h_max: r.f64("metrics")?,
            x_at_h_max: r.f64("metrics")?,
            release_state: [
                r.f64("release")?,
                r.f64("release")?,
                r.f64("release")?,
                r.f64("release")?,
            ],
            apex_logged: r.bool("metrics")?,
            max_short: r.f64("metrics")?,
            t_max_short: r.f64("metrics")?,
            max_strain: r.f64("metrics")?,
            filter: [
                [r.f64("filter")?, r.f64("filter")?],
                [r.f64("filter")?, r.f64("filter")?],
            ],
            hrel_map: [r.f64("hrel map")?, r.f64("hrel map")?, r.f64("hrel map")?],
        };
        let profile = if r.bool("profile")? {
            let presim_speed = r.f64s("profile", rig.model.nodes.len())?;
            let (s_max, v_max, v_tip) = (r.f64("profile")?, r.f64("profile")?, r.f64("profile")?);
            let mut coef = [[0.0; 3]; 2];
            for v in coef.iter_mut().flatten() {
                *v = r.f64("profile")?;
            }
            Some(PoleProfile {
                presim_speed,
                s_max,
                v_max,
                v_tip,
                coef,
            })
        } else {
            None
        };
        r.finish("the vault state")?;
        let all_finite = state
            .q
            .iter()
            .chain(&state.v)
            .chain(&state.a)
            .chain(&state.acc)
            .chain(&state.lam)
            .all(|v| v.is_finite());
        if !all_finite || !t.is_finite() {
            return Err("non-finite values in the state".into());
        }
        let dynamics = Dynamics::from_state(
            &rig.model,
            state,
            energy,
            total,
            GenAlpha::new(p.rho_inf),
            settings(&p),
        )
        .map_err(|e| e.to_string())?;
        let mut v = Self {
            params: p,
            reference,
            rig,
            dynamics,
            ext,
            metrics,
            profile,
            out: Outputs::default(),
        };
        // The running metrics are restored, so recomputing the outputs from the configuration changes none.
        v.update_outputs();
        Ok(v)
    }
}

const STATE_VERSION: u64 = 3;

/// Solves a 3×3 system by Cramer's rule.
fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> [f64; 3] {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(a);
    let mut x = [0.0; 3];
    for (k, xk) in x.iter_mut().enumerate() {
        let mut m = a;
        for i in 0..3 {
            m[i][k] = b[i];
        }
        *xk = det(m) / d;
    }
    x
}
