//! The serialized state of a vault: self-contained ([`Vault::serialize`]: the [`header`](write_header) of
//! version and parameters, then the body) or as the body alone inside an FMU state, which carries the
//! parameters once for itself and the vault. This file knows the vault's parts, not the [`Vault`]: its
//! `impl Vault` (in `sim`) writes the parts with [`Body::of`] and [`Body::write`] and reads them back with
//! [`read_parts`], then the time grid (its origin and anchor) itself.
//!
//! The body is written and read by ONE function, [`body`], over a [`Fields`] implementation (the writer or
//! the reader), so the two directions share one field order. A state read back is validated like a fresh
//! one: the parameters by [`VaultParams::validate`] (the error names the parameter), the clock by the same
//! time-resolution rule as a start time, every real finite, and the records consistent with each other.

use super::clock::check_time_resolution;
use super::control::{Control, Phase};
use super::error::VaultError;
use super::input::External;
use super::outputs::{Metrics, Outputs};
use super::params::{PoleVelocity, VaultParams};
use super::presim::PoleProfile;
use super::rig::{settings, Rig};
use super::sensor::TrackingFilter;
use super::serial::{Fields, Reader, Writer};
use super::snapshot::Records;
use crate::engine::{Dynamics, Energies, GenAlpha, State, StepStats};

/// THE version of the serialized layouts, of vault states and of FMU states (which embed a vault's body);
/// bump it whenever either changes.
pub const STATE_VERSION: u32 = 11;

/// Everything a vault state holds besides the parameters, the reference vault and the time grid.
pub(super) struct Body {
    state: State,
    energy: [f64; 8],
    stats: [u64; 3],
    connector_rel: [f64; 2],
    connector_active: bool,
    ext: External,
    control: Control,
    filter: TrackingFilter,
    metrics: Metrics,
    profile: Option<PoleProfile>,
}

/// THE field order of the body, for writing and for reading. `n_nodes` sizes the profile when it is read.
fn body(f: &mut impl Fields, b: &mut Body, n_nodes: usize) -> Result<(), String> {
    let st = &mut b.state;
    f.f64("time", &mut st.t)?;
    f.f64s("q", &mut st.q)?;
    f.f64s("v", &mut st.v)?;
    f.f64s("a", &mut st.a)?;
    f.f64s("acc", &mut st.acc)?;
    f.f64s("lambda", &mut st.lam)?;
    f.f64_array("energy", &mut b.energy)?;
    for s in &mut b.stats {
        f.u64("stats", s)?;
    }
    f.f64_array("connector target", &mut b.connector_rel)?;
    f.bool("connector active", &mut b.connector_active)?;
    b.ext.fields(f)?;
    let c = &mut b.control;
    let mut phase = c.phase as u64;
    f.u64("phase", &mut phase)?;
    c.phase = Phase::from_u64(phase).ok_or_else(|| format!("phase: {phase} is not 1, 2 or 3"))?;
    f.f64("release time", &mut c.release_time)?;
    f.f64_array("release state", &mut c.release_state)?;
    f.bool("apex passed", &mut c.apex_logged)?;
    f.f64_array("h_m,rel map", &mut c.hrel_map)?;
    let l = &mut c.limiter;
    f.bool("limiter lagging", &mut l.lagging)?;
    for v in [
        &mut l.alpha,
        &mut l.active_time,
        &mut l.max_force,
        &mut l.max_power,
    ] {
        f.f64("limiter", v)?;
    }
    f.f64_array("filter estimate", &mut b.filter.estimate)?;
    f.f64_array("filter reading", &mut b.filter.last)?;
    let m = &mut b.metrics;
    for v in [
        &mut m.h_max,
        &mut m.x_at_h_max,
        &mut m.max_short,
        &mut m.t_max_short,
        &mut m.max_strain,
    ] {
        f.f64("metrics", v)?;
    }
    let mut has_profile = b.profile.is_some();
    f.bool("profile present", &mut has_profile)?;
    if !has_profile {
        b.profile = None;
        return Ok(());
    }
    let pr = b.profile.get_or_insert_with(|| PoleProfile {
        presim_speed: vec![0.0; n_nodes],
        s_max: 0.0,
        v_max: 0.0,
        v_tip: 0.0,
        coef: [[0.0; 3]; 2],
    });
    f.f64s("profile speeds", &mut pr.presim_speed)?;
    f.f64("profile maximum position", &mut pr.s_max)?;
    f.f64("profile maximum", &mut pr.v_max)?;
    f.f64("profile tip speed", &mut pr.v_tip)?;
    for row in &mut pr.coef {
        f.f64_array("profile coefficients", row)?;
    }
    Ok(())
}

impl Body {
    /// The body of a vault of engine `dynamics` on `rig`, records `ext`, `control`, `filter`, `metrics` and
    /// pre-simulated `profile`.
    pub(super) fn of(
        dynamics: &Dynamics,
        rig: &Rig,
        ext: External,
        control: Control,
        filter: TrackingFilter,
        metrics: Metrics,
        profile: Option<PoleProfile>,
    ) -> Self {
        let e = dynamics.energies();
        let t = dynamics.stats();
        let (connector_rel, connector_active) = rig.connector();
        Self {
            state: dynamics.state().clone(),
            energy: [
                e.kinetic_beams,
                e.kinetic_masses,
                e.strain,
                e.potential,
                e.work_constraints,
                e.initial,
                e.work_damping,
                e.work_friction,
            ],
            stats: [t.steps as u64, t.iterations as u64, t.cuts as u64],
            connector_rel,
            connector_active,
            ext,
            control,
            filter,
            metrics,
            profile,
        }
    }

    /// Appends the body to `w`.
    pub(super) fn write(mut self, w: &mut Writer) {
        body(w, &mut self, 0).expect("writing cannot fail");
    }

    /// An empty body sized for `rig`, to read into.
    fn sized(rig: &Rig) -> Self {
        let (nd, nl) = (rig.model.n_dof(), rig.model.n_lagrange());
        Self {
            state: State {
                t: 0.0,
                q: vec![0.0; nd],
                v: vec![0.0; nd],
                a: vec![0.0; nd],
                acc: vec![0.0; nd],
                lam: vec![0.0; nl],
            },
            energy: [0.0; 8],
            stats: [0; 3],
            connector_rel: [0.0; 2],
            connector_active: true,
            ext: External::at_rest([0.0; 2], 0.0),
            control: Control::start(),
            filter: TrackingFilter::start(0.0, 0.0, 0.0),
            metrics: Metrics::start(0.0, 0.0),
            profile: None,
        }
    }

    /// Every real finite, the clock able to step, the records consistent.
    fn validate(&self, p: &VaultParams) -> Result<(), String> {
        let st = &self.state;
        let c = &self.control;
        let m = &self.metrics;
        fn finite<'a>(name: &str, mut values: impl Iterator<Item = &'a f64>) -> Result<(), String> {
            match values.find(|x| !x.is_finite()) {
                Some(x) => Err(format!("{name}: {x} is not finite")),
                None => Ok(()),
            }
        }
        finite("time", [st.t].iter())?;
        finite("q", st.q.iter())?;
        finite("v", st.v.iter())?;
        finite("a", st.a.iter())?;
        finite("acc", st.acc.iter())?;
        finite("lambda", st.lam.iter())?;
        finite("energy", self.energy.iter())?;
        finite("external input", self.ext.reals())?;
        let e = &self.ext;
        let times = &e.sample_times;
        if !(e.span >= 0.0 && times.windows(2).all(|w| w[0] <= w[1]) && e.t0 <= times[3]) {
            return Err(format!(
                "external input: the sample times {times:?}, the line's origin {} s and its sampling interval {} s \
                 are not in order",
                e.t0, e.span
            ));
        }
        finite(
            "control and metrics",
            [c.release_time]
                .iter()
                .chain(&c.release_state)
                .chain(&c.hrel_map)
                .chain([
                    &c.limiter.alpha,
                    &c.limiter.active_time,
                    &c.limiter.max_force,
                    &c.limiter.max_power,
                ])
                .chain(&self.filter.estimate)
                .chain(&self.filter.last)
                .chain(&self.connector_rel)
                .chain([
                    &m.h_max,
                    &m.x_at_h_max,
                    &m.max_short,
                    &m.t_max_short,
                    &m.max_strain,
                ]),
        )?;
        if let Some(pr) = &self.profile {
            finite(
                "profile",
                pr.presim_speed
                    .iter()
                    .chain([&pr.s_max, &pr.v_max, &pr.v_tip])
                    .chain(pr.coef.iter().flatten()),
            )?;
        }
        check_time_resolution("time", st.t, p.solver_time_step).map_err(|e| e.to_string())?;
        if self.connector_active != (c.phase != Phase::Flight) {
            return Err(format!(
                "connector {} in phase {:?}",
                if self.connector_active {
                    "holding"
                } else {
                    "released"
                },
                c.phase
            ));
        }
        let l = &c.limiter;
        if !(0.0..=1.0).contains(&l.alpha) || l.active_time < 0.0 {
            return Err(format!(
                "limiter progress factor {} (must lie in [0, 1]) or active time {} s (must be >= 0)",
                l.alpha, l.active_time
            ));
        }
        if (c.phase == Phase::Flight) != (c.release_time >= 0.0) {
            return Err(format!(
                "release time {} in phase {:?}",
                c.release_time, c.phase
            ));
        }
        if self.profile.is_some() != (p.pole_initial_velocity == PoleVelocity::Presimulated) {
            return Err(
                "pre-simulated profile present / absent against pole.initialVelocity".into(),
            );
        }
        Ok(())
    }
}

/// Appends the header of a self-contained state: [`STATE_VERSION`], the parameters `p`.
pub(super) fn write_header(w: &mut Writer, p: &VaultParams) {
    w.u32(STATE_VERSION);
    p.write(w);
}

/// Reads the header written by [`write_header`]: the version must be [`STATE_VERSION`]; the parameters.
pub(super) fn read_header(r: &mut Reader) -> Result<VaultParams, VaultError> {
    let version = r.u32("version").map_err(VaultError::State)?;
    if version != STATE_VERSION {
        return Err(VaultError::State(format!(
            "state version {version}, this build reads {STATE_VERSION}"
        )));
    }
    VaultParams::read(r).map_err(VaultError::State)
}

/// Reads a body written by [`Body::write`] for the parameters `p` (the take-off COM `takeoff_com` of the
/// reference vault), validating both: the rig, the engine resumed on it, the records (their outputs not yet
/// computed) and the pre-simulated profile.
pub(super) fn read_parts(
    r: &mut Reader,
    p: &VaultParams,
    takeoff_com: [f64; 2],
) -> Result<(Rig, Dynamics, Records, Option<PoleProfile>), VaultError> {
    p.validate()?;
    let state_err = VaultError::State;
    let mut rig = Rig::new(p, p.pole_modulus()?, 1.0, takeoff_com)
        .map_err(|e| VaultError::State(e.to_string()))?;
    let mut b = Body::sized(&rig);
    body(r, &mut b, p.pole_n_elements + 1).map_err(state_err)?;
    b.validate(p).map_err(state_err)?;
    rig.set_connector(b.connector_rel, b.connector_active);
    let e = b.energy;
    let energy = Energies {
        kinetic_beams: e[0],
        kinetic_masses: e[1],
        strain: e[2],
        potential: e[3],
        work_constraints: e[4],
        initial: e[5],
        work_damping: e[6],
        work_friction: e[7],
    };
    let count = |v: u64| {
        usize::try_from(v).map_err(|_| VaultError::State(format!("stats: {v} is too large")))
    };
    let total = StepStats {
        steps: count(b.stats[0])?,
        iterations: count(b.stats[1])?,
        cuts: count(b.stats[2])?,
    };
    let Body {
        state,
        ext,
        control,
        filter,
        metrics,
        profile,
        ..
    } = b;
    let mut dynamics = Dynamics::config(GenAlpha::new(p.solver_rho_inf), settings(p))
        .resume(&rig.model, state, energy, total)
        .map_err(|e| VaultError::State(e.to_string()))?;
    dynamics.set_dissipation(super::losses::dissipation(p, &rig.model));
    let records = Records {
        ext,
        control,
        filter,
        metrics,
        out: Outputs::default(),
    };
    Ok((rig, dynamics, records, profile))
}
