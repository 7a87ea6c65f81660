//! The serialized state of a vault: self-contained ([`Vault::serialize`]: version, parameters, then the body)
//! or as the body alone inside an FMU state, which carries the parameters once for itself and the vault.
//!
//! The body is written and read by ONE function, [`body`], over a [`Fields`] implementation (the writer or
//! the reader), so the two directions share one field order. A state read back is validated like a fresh
//! one: the parameters by [`VaultParams::validate`] (the error names the parameter), the clock by the same
//! time-resolution rule as a start time, every real finite, and the records consistent with each other.

use super::clock::check_time_resolution;
use super::control::{Control, Phase};
use super::input::External;
use super::outputs::{Metrics, Outputs};
use super::presim::PoleProfile;
use super::rig::{settings, Rig};
use super::sensor::TrackingFilter;
use super::serial::{Fields, Reader, Writer};
use super::{ReferenceVault, Vault, VaultError, VaultParams};
use crate::engine::{Dynamics, Energies, GenAlpha, State, StepStats};

/// THE version of the serialized layouts, of vault states and of FMU states (which embed a vault's body);
/// bump it whenever either changes.
pub const STATE_VERSION: u32 = 11;

/// Everything a vault state holds besides the parameters and the reference vault.
struct Body {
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
    fn of(v: &Vault) -> Self {
        let e = v.dynamics.energies();
        let t = v.dynamics.stats();
        let (connector_rel, connector_active) = v.rig.connector();
        Self {
            state: v.dynamics.state().clone(),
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
            ext: v.ext,
            control: v.control,
            filter: v.filter,
            metrics: v.metrics,
            profile: v.profile.clone(),
        }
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
        if self.profile.is_some() != (p.pole_initial_velocity == super::PoleVelocity::Presimulated)
        {
            return Err(
                "pre-simulated profile present / absent against pole.initialVelocity".into(),
            );
        }
        Ok(())
    }
}

impl Vault {
    /// Self-contained binary form of the whole state: version, parameters, body (not the reference vault).
    pub fn serialize(&self, out: &mut Vec<u8>) {
        let mut w = Writer(std::mem::take(out));
        w.u32(STATE_VERSION);
        self.params.write(&mut w);
        self.write_body(&mut w);
        *out = w.0;
    }

    /// Inverse of [`serialize`](Self::serialize); `reference` is the reference vault the state was run with.
    pub fn deserialize(bytes: &[u8], reference: ReferenceVault) -> Result<Self, VaultError> {
        let mut r = Reader::new(bytes);
        let version = r.u32("version").map_err(VaultError::State)?;
        if version != STATE_VERSION {
            return Err(VaultError::State(format!(
                "state version {version}, this build reads {STATE_VERSION}"
            )));
        }
        let p = VaultParams::read(&mut r).map_err(VaultError::State)?;
        let v = Self::read_body(&mut r, p, reference)?;
        r.finish("the vault state").map_err(VaultError::State)?;
        Ok(v)
    }

    /// Appends the body (everything but the parameters) to `w`.
    pub fn write_body(&self, w: &mut Writer) {
        let mut b = Body::of(self);
        body(w, &mut b, 0).expect("writing cannot fail");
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
        p.validate()?;
        let state_err = VaultError::State;
        let mut rig = Rig::new(&p, p.pole_modulus()?, 1.0, reference.takeoff_com())
            .map_err(|e| VaultError::State(e.to_string()))?;
        let mut b = Body::sized(&rig);
        body(r, &mut b, p.pole_n_elements + 1).map_err(state_err)?;
        b.validate(&p).map_err(state_err)?;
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
        let dynamics = Dynamics::config(GenAlpha::new(p.solver_rho_inf), settings(&p))
            .resume(&rig.model, b.state, energy, total)
            .map_err(|e| VaultError::State(e.to_string()))?;
        let mut dynamics = dynamics;
        dynamics.set_dissipation(super::losses::dissipation(&p, &rig.model));
        let mut v = Self {
            params: p,
            reference,
            rig,
            dynamics,
            ext: b.ext,
            control: b.control,
            filter: b.filter,
            metrics: b.metrics,
            profile: b.profile,
            out: Outputs::default(),
            grid_origin: 0.0,
            anchor: None,
            spare: None,
        };
        v.grid_origin = r.f64("grid origin").map_err(state_err)?;
        if !v.grid_origin.is_finite() {
            return Err(VaultError::State(format!(
                "grid origin: {} is not finite",
                v.grid_origin
            )));
        }
        if r.bool("grid vault present").map_err(state_err)? {
            let g = Self::read_body(r, v.params.clone(), v.reference.clone())?;
            if g.anchor.is_some() || g.time() > v.time() {
                return Err(VaultError::State(
                    "grid vault: nested, or after the vault's time".into(),
                ));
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
