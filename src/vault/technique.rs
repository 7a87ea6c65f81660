//! THE control law of the vault stand-alone (Vaulter.fmu): [`Technique`], the φ tracking filter, the phase,
//! Eq. (4), the switch and the release exactly as the [`Vault`](super::Vault) applies them with the reference
//! vault, for a model that reads φ and h_m,rel from elsewhere.

use super::control::{Control, Phase, TargetQuery};
use super::events::event_step;
use super::input::External;
use super::params::{MotionSource, VaultParams};
use super::reference::ReferenceVault;
use super::sensor::{Sensor, TrackingFilter};

/// The sensor readings of Eq. (3) as the control law takes them: φ (rad) and h_m,rel with their rates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Readings {
    /// Pole chord angle φ (through the tracking filter).
    pub phi: f64,
    /// dφ/dt.
    pub dphi: f64,
    /// h_m,rel = h_m / L.
    pub hrel: f64,
    /// dh_m,rel/dt.
    pub dhrel: f64,
}

/// What [`Technique::events`] did at the start of a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Events {
    /// The switch of Eq. (4) to control by h_m,rel happened.
    pub switched: bool,
    /// The release rule fired: the vaulter lets go of the pole.
    pub released: bool,
}

/// THE control law of the vault stand-alone (Vaulter.fmu), exactly as [`Vault`](super::Vault) applies it with the reference
/// vault: the φ tracking filter of `sensor`, the phase, Eq. (4) with the extrapolation of the readings over
/// the step, the one-way switch at `control.switchAngle` and the release at `control.releaseHeight` (with
/// the event location of `events`). Only the fields `control_switch_angle`, `control_release_height` and
/// `control_interpolation` of the [`VaultParams`] passed are used.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Technique {
    control: Control,
    filter: TrackingFilter,
}

impl Technique {
    /// At take-off at time `t0`, the pole at chord angle `phi0` turning at `dphi0` (the filter starts on the
    /// steady state of that ramp, as the vault's does).
    pub fn start(t0: f64, phi0: f64, dphi0: f64) -> Self {
        Self {
            control: Control::start(),
            filter: TrackingFilter::start(t0, phi0, dphi0),
        }
    }

    /// The readings at the start of a step at `t`: the raw φ through the tracking filter, h_m,rel as measured.
    pub fn sense(&mut self, t: f64, phi: f64, hrel: f64, dhrel: f64) -> Readings {
        self.filter.update(t, phi);
        let (phi, dphi) = self.filter.read();
        Readings {
            phi,
            dphi,
            hrel,
            dhrel,
        }
    }

    /// The phase.
    pub fn phase(&self) -> Phase {
        self.control.phase
    }

    /// Switch and release at the start of a step of size `h` (as the vault's `control_events`).
    pub fn events(
        &mut self,
        p: &VaultParams,
        reference: &ReferenceVault,
        r: &Readings,
        h: f64,
    ) -> Events {
        let p = &Self::reference_params(p);
        let s = Self::sensor(r);
        let mut e = Events::default();
        if self.control.switch_due(p, &s, h) {
            self.control.switch_to_relative_height(p, reference, r.hrel);
            e.switched = true;
        }
        let no_driver = External::at_rest([0.0; 2], 0.0);
        if self.control.release_due(p, &no_driver, &s, h) {
            self.control.phase = Phase::Flight;
            e.released = true;
        }
        e
    }

    /// The step to take from a nominal step `h`: shortened to end at the coming switch or release.
    pub fn event_step(&self, p: &VaultParams, r: &Readings, h: f64) -> f64 {
        event_step(
            self.control.phase,
            &Self::reference_params(p),
            &Self::sensor(r),
            h,
        )
    }

    /// Eq. (4): the prescribed COM position in x2–y2 a time `dt` after the readings `r`; `None` in flight.
    pub fn target(
        &self,
        p: &VaultParams,
        reference: &ReferenceVault,
        r: &Readings,
        dt: f64,
    ) -> Option<[f64; 2]> {
        let no_driver = External::at_rest([0.0; 2], 0.0);
        let s = Self::sensor(r);
        let q = TargetQuery {
            source: MotionSource::Reference,
            interpolation: p.control_interpolation,
            reference,
            ext: &no_driver,
            sensor: &s,
        };
        self.control.target(&q, 0.0, dt)
    }

    /// The table and key Eq. (4) reads a time `dt` after the readings: (phase, φ) by angle, (phase, table
    /// h_m,rel) by relative height; `None` in flight.
    pub fn table_key(&self, r: &Readings, dt: f64) -> Option<(Phase, f64)> {
        match self.control.phase {
            Phase::PoleAngle => Some((Phase::PoleAngle, r.phi + r.dphi * dt)),
            Phase::RelativeHeight => Some((
                Phase::RelativeHeight,
                self.control.table_hrel(r.hrel + r.dhrel * dt),
            )),
            Phase::Flight => None,
        }
    }

    /// The state as numbers (phase, h_m,rel map, filter), for FMU states.
    pub fn to_array(&self) -> [f64; 8] {
        let m = self.control.hrel_map;
        let f = self.filter;
        [
            self.control.phase as i32 as f64,
            m[0],
            m[1],
            m[2],
            f.estimate[0],
            f.estimate[1],
            f.last[0],
            f.last[1],
        ]
    }

    /// Inverse of [`to_array`](Self::to_array); refuses a phase that is none and numbers that are not finite.
    pub fn from_array(a: &[f64; 8]) -> Result<Self, String> {
        if let Some(x) = a.iter().find(|x| !x.is_finite()) {
            return Err(format!("technique state: {x} is not finite"));
        }
        let phase = Phase::from_u64(a[0] as u64)
            .filter(|_| a[0].fract() == 0.0 && a[0] >= 1.0)
            .ok_or_else(|| format!("technique state: {} is not a phase", a[0]))?;
        let mut control = Control::start();
        control.phase = phase;
        control.hrel_map = [a[1], a[2], a[3]];
        Ok(Self {
            control,
            filter: TrackingFilter {
                estimate: [a[4], a[5]],
                last: [a[6], a[7]],
            },
        })
    }

    fn reference_params(p: &VaultParams) -> VaultParams {
        VaultParams {
            vaulter_motion_source: MotionSource::Reference,
            ..p.clone()
        }
    }

    fn sensor(r: &Readings) -> Sensor {
        Sensor {
            phi: r.phi,
            dphi: r.dphi,
            hrel: r.hrel,
            dhrel: r.dhrel,
        }
    }
}
