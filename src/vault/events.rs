//! Event location: a step is shortened so that it ends where the pole angle reaches the switch angle or
//! h_m,rel the release value (linear extrapolation of the sensor readings). Events then happen at their
//! time, not at the next multiple of the step: a release 1 ms late changes h_max by ~2 cm, the connector's
//! power being ~15 kW. An event within [`EVENT_SNAP`] of either end of the step is taken at that end (the
//! start by the control, the end by the next step), so no step is shorter than that fraction.

use super::control::{Phase, EVENT_SNAP};
use super::sensor::Sensor;
use super::{MotionSource, VaultParams};

/// The step to take from a nominal step `h`: shortened to end at the coming event, if one lies inside.
pub(crate) fn event_step(phase: Phase, p: &VaultParams, s: &Sensor, h: f64) -> f64 {
    match (phase, p.vaulter_motion_source) {
        (Phase::PoleAngle, MotionSource::Reference) => {
            crossing_step(s.phi, s.dphi, p.control_switch_angle, h)
        }
        (Phase::RelativeHeight, MotionSource::Reference) => {
            crossing_step(s.hrel, s.dhrel, p.control_release_height, h)
        }
        _ => h,
    }
}

/// The part of a step `h` after which `x + dx·t` reaches `target`, or `h` when it does not inside
/// [`EVENT_SNAP`]..1 − [`EVENT_SNAP`] of the step.
fn crossing_step(x: f64, dx: f64, target: f64, h: f64) -> f64 {
    if dx > 0.0 && x < target {
        let theta = (target - x) / (dx * h);
        if (EVENT_SNAP..=1.0 - EVENT_SNAP).contains(&theta) {
            return theta * h;
        }
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_crossing_inside_the_step_ends_it() {
        assert_eq!(crossing_step(0.0, 1.0, 0.5, 1.0), 0.5);
        // Too close to either end, moving away, or already past: the whole step.
        assert_eq!(crossing_step(0.0, 1.0, 0.05, 1.0), 1.0);
        assert_eq!(crossing_step(0.0, 1.0, 0.95, 1.0), 1.0);
        assert_eq!(crossing_step(0.0, -1.0, 0.5, 1.0), 1.0);
        assert_eq!(crossing_step(0.6, 1.0, 0.5, 1.0), 1.0);
    }

    #[test]
    fn the_event_depends_on_the_phase() {
        let p = VaultParams::default();
        let s = Sensor {
            phi: p.control_switch_angle - 0.5e-3,
            dphi: 1.0,
            hrel: p.control_release_height - 0.25e-3,
            dhrel: 1.0,
        };
        let h = 1e-3;
        assert!((event_step(Phase::PoleAngle, &p, &s, h) - 0.5e-3).abs() < 1e-15);
        assert!((event_step(Phase::RelativeHeight, &p, &s, h) - 0.25e-3).abs() < 1e-15);
        assert_eq!(event_step(Phase::Flight, &p, &s, h), h);
        let ext = VaultParams {
            vaulter_motion_source: MotionSource::External,
            ..p
        };
        assert_eq!(event_step(Phase::PoleAngle, &ext, &s, h), h);
    }
}
