//! THE control law of the vault (Drücker et al. 2018, section 2.3, Eq. 3–4): the connector holds the mass at
//! a prescribed position in the tip frame x2–y2, taken from the reference vault as a function of the sensor
//! readings of Eq. (3),
//!
//! ```text
//! (x_rel, y_rel) = f(φ)          while φ ≤ φ_switch      (phase PoleAngle)
//!                = f(h_m,rel)    afterwards              (phase RelativeHeight)     — Eq. (4)
//! ```
//!
//! with the readings extrapolated linearly over the step (Eq. 3 is evaluated at the step's end). The switch is
//! one way. The connector fails — the vaulter releases the pole — when h_m,rel reaches
//! `control.releaseHeight` (phase Flight). With an external driver the position comes from the inputs and the
//! release from `input.release`. The law decides the [`Prescription`] of a step; it does not step the engine.

use super::input::External;
use super::limiter::{Limiter, CATCH_UP_TIME};
use super::params::{Interpolation, MotionSource, VaultParams};
use super::reference::ReferenceVault;
use super::sensor::Sensor;

/// Smallest h_m,rel range over which the second part of the reference vault is laid (see
/// [`Control::switch_to_relative_height`]).
const MIN_HREL_SPAN: f64 = 0.05;

/// Fraction of a step within which an event is taken at the step's start (also used by `events`).
pub(crate) const EVENT_SNAP: f64 = 0.1;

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
    /// The phase with this number (1–3).
    pub(crate) fn from_u64(v: u64) -> Option<Self> {
        match v {
            1 => Some(Self::PoleAngle),
            2 => Some(Self::RelativeHeight),
            3 => Some(Self::Flight),
            _ => None,
        }
    }
}

/// The state of the control: phase, the release, the map of the second part of the reference vault, and the
/// muscle limiter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Control {
    pub(crate) phase: Phase,
    /// Release time (−1 before the release).
    pub(crate) release_time: f64,
    /// Mass position and velocity at the release: x, y, vx, vy.
    pub(crate) release_state: [f64; 4],
    /// Whether the apex after the release was passed (and logged).
    pub(crate) apex_logged: bool,
    /// Affine map h_m,rel → table h_m,rel of the second part: [h at the switch, table start, scale].
    pub(crate) hrel_map: [f64; 3],
    /// The muscle limiter.
    pub(crate) limiter: Limiter,
}

impl Control {
    /// At take-off: control by the pole angle.
    pub(crate) fn start() -> Self {
        Self {
            phase: Phase::PoleAngle,
            release_time: -1.0,
            release_state: [0.0; 4],
            apex_logged: false,
            hrel_map: [0.0, 0.0, 1.0],
            limiter: Limiter::start(),
        }
    }

    /// The h_m,rel at which the second-part table is read.
    pub(crate) fn table_hrel(&self, hrel: f64) -> f64 {
        let [h_switch, h_table, scale] = self.hrel_map;
        h_table + (hrel - h_switch) * scale
    }

    /// The prescribed relative position at `t_new` (Eq. 4) for a step that starts at `t` with the readings
    /// of `q`; `None` in flight.
    pub(crate) fn target(&self, q: &TargetQuery, t: f64, t_new: f64) -> Option<[f64; 2]> {
        let dt = t_new - t;
        let s = q.sensor;
        Some(match (self.phase, q.source) {
            (Phase::Flight, _) => return None,
            (_, MotionSource::External) => q.ext.at(t_new),
            (Phase::PoleAngle, MotionSource::Reference) => {
                q.reference.com_by_angle(s.phi + s.dphi * dt)
            }
            (Phase::RelativeHeight, MotionSource::Reference) => q
                .reference
                .com_by_hrel_with(self.table_hrel(s.hrel + s.dhrel * dt), q.interpolation),
        })
    }

    /// The prescription of a connected step that starts at `t` with the connector at `r_n` (x2–y2).
    pub(crate) fn prescription<'a>(
        &'a self,
        q: TargetQuery<'a>,
        t: f64,
        r_n: [f64; 2],
    ) -> Prescription<'a> {
        // While lagging: the lag now, of which a step takes up the fraction h / CATCH_UP_TIME.
        let lag = if self.limiter.lagging {
            self.target(&q, t, t)
                .map(|f| [f[0] - r_n[0], f[1] - r_n[1]])
        } else {
            None
        };
        Prescription {
            control: self,
            q,
            t,
            r_n,
            lag,
        }
    }

    /// Whether the switch of Eq. (4) is due in a step of size h: the reference vault is followed, the phase is
    /// PoleAngle and φ reaches the switch angle within [`EVENT_SNAP`] of the step.
    pub(crate) fn switch_due(&self, p: &VaultParams, s: &Sensor, h: f64) -> bool {
        self.phase == Phase::PoleAngle
            && p.vaulter_motion_source == MotionSource::Reference
            && s.phi + s.dphi.max(0.0) * (EVENT_SNAP * h) >= p.control_switch_angle
    }

    /// The switch to control by h_m,rel. The second part of the reference vault (maximum bend → release) is
    /// laid over the h_m,rel that this vault actually has left, from the switch to the release value: the
    /// relative motion is continuous at the switch (whatever h_m,rel a pole of this stiffness reaches there),
    /// and the release keyframe is reached when the connector fails.
    pub(crate) fn switch_to_relative_height(
        &mut self,
        p: &VaultParams,
        reference: &ReferenceVault,
        hrel: f64,
    ) {
        self.phase = Phase::RelativeHeight;
        let table = reference.hrel_table();
        let (h0, h1) = (table[0].0, table[table.len() - 1].0);
        let span = (p.control_release_height - hrel).max(MIN_HREL_SPAN);
        self.hrel_map = [hrel, h0, (h1 - h0) / span];
    }

    /// The release rule: with the reference vault when h_m,rel reaches the release height within
    /// [`EVENT_SNAP`] of a step of size h (phase RelativeHeight); with an external driver when it asks.
    pub(crate) fn release_due(&self, p: &VaultParams, ext: &External, s: &Sensor, h: f64) -> bool {
        match p.vaulter_motion_source {
            MotionSource::Reference => {
                self.phase == Phase::RelativeHeight
                    && s.hrel + s.dhrel.max(0.0) * (EVENT_SNAP * h) >= p.control_release_height
            }
            MotionSource::External => ext.release && self.phase != Phase::Flight,
        }
    }
}

/// What the control law reads to prescribe: where the motion comes from, the reference vault with its
/// interpolation, the external inputs' predictor and the readings at the step's start.
#[derive(Clone, Copy, Debug)]
pub(crate) struct TargetQuery<'a> {
    pub(crate) source: MotionSource,
    pub(crate) interpolation: Interpolation,
    pub(crate) reference: &'a ReferenceVault,
    pub(crate) ext: &'a External,
    pub(crate) sensor: &'a Sensor,
}

/// The relative position a connected step prescribes at a time in it, for a progress factor α of the muscle
/// limiter (see [`Limiter`]): r_n + α Δ, with Δ the unlimited increment (f(t_new) − r_n; while r lags f, the
/// reference's own increment plus the fraction min(1, (t_new − t)/[`CATCH_UP_TIME`]) of the lag); α = 1
/// without a lag is exactly Eq. (4).
pub(crate) struct Prescription<'a> {
    control: &'a Control,
    q: TargetQuery<'a>,
    t: f64,
    r_n: [f64; 2],
    lag: Option<[f64; 2]>,
}

impl Prescription<'_> {
    /// The prescribed position at `t_new` for the factor `alpha`; `None` in flight.
    pub(crate) fn at(&self, t_new: f64, alpha: f64) -> Option<[f64; 2]> {
        let f = self.control.target(&self.q, self.t, t_new)?;
        let r_n = self.r_n;
        let d = match self.lag {
            None if alpha == 1.0 => return Some(f),
            None => [f[0] - r_n[0], f[1] - r_n[1]],
            Some(l) => {
                let keep = 1.0 - ((t_new - self.t) / CATCH_UP_TIME).min(1.0);
                [f[0] - r_n[0] - keep * l[0], f[1] - r_n[1] - keep * l[1]]
            }
        };
        Some([r_n[0] + alpha * d[0], r_n[1] + alpha * d[1]])
    }

    /// The unlimited increment Δ of a step to `t_new`: a trial with factor α moves the target by α Δ.
    pub(crate) fn demand(&self, t_new: f64) -> [f64; 2] {
        match self.at(t_new, 1.0) {
            Some(f) => [f[0] - self.r_n[0], f[1] - self.r_n[1]],
            None => [0.0; 2],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sensor(phi_deg: f64, hrel: f64) -> Sensor {
        Sensor {
            phi: phi_deg.to_radians(),
            dphi: 1.0,
            hrel,
            dhrel: 1.0,
        }
    }

    fn ext(release: bool) -> External {
        // A line the enforced motion has joined (no transition left at t ≥ 0).
        External {
            rate: [1.0, -1.0],
            release,
            ..External::at_rest([0.1, 0.2], 0.0)
        }
    }

    #[test]
    fn eq4_first_by_angle_then_by_relative_height() {
        let p = VaultParams::default();
        let r = ReferenceVault::builtin();
        let mut c = Control::start();
        let s = sensor(40.0, 0.5);
        let by_angle = c
            .target(
                &TargetQuery {
                    source: p.vaulter_motion_source,
                    interpolation: p.control_interpolation,
                    reference: &r,
                    ext: &ext(false),
                    sensor: &s,
                },
                0.0,
                0.0,
            )
            .unwrap();
        assert_eq!(by_angle, r.com_by_angle(s.phi));
        // The reading is extrapolated over the step.
        let later = c
            .target(
                &TargetQuery {
                    source: p.vaulter_motion_source,
                    interpolation: p.control_interpolation,
                    reference: &r,
                    ext: &ext(false),
                    sensor: &s,
                },
                0.0,
                0.01,
            )
            .unwrap();
        assert_eq!(later, r.com_by_angle(s.phi + 0.01));
        assert!(!c.switch_due(&p, &sensor(50.0, 0.5), 1e-3));
        assert!(c.switch_due(&p, &sensor(60.0, 0.5), 1e-3));
        // After the switch the table continues from where the vault is: the first keyframe at the switch.
        c.switch_to_relative_height(&p, &r, 0.5);
        assert_eq!(c.phase, Phase::RelativeHeight);
        let table = r.hrel_table();
        assert!((c.table_hrel(0.5) - table[0].0).abs() < 1e-15);
        assert!((c.table_hrel(p.control_release_height) - table[table.len() - 1].0).abs() < 1e-12);
        let s = sensor(70.0, 0.5);
        let by_hrel = c
            .target(
                &TargetQuery {
                    source: p.vaulter_motion_source,
                    interpolation: p.control_interpolation,
                    reference: &r,
                    ext: &ext(false),
                    sensor: &s,
                },
                0.0,
                0.0,
            )
            .unwrap();
        assert_eq!(
            by_hrel,
            r.com_by_hrel_with(table[0].0, p.control_interpolation)
        );
        assert!(!c.switch_due(&p, &s, 1e-3), "the switch is one way");
    }

    #[test]
    fn release_rule() {
        let p = VaultParams::default();
        let r = ReferenceVault::builtin();
        let mut c = Control::start();
        // Not before the switch, whatever h_m,rel.
        assert!(!c.release_due(&p, &ext(false), &sensor(50.0, 2.0), 1e-3));
        c.switch_to_relative_height(&p, &r, 0.6);
        assert!(!c.release_due(&p, &ext(false), &sensor(80.0, 1.0), 1e-3));
        assert!(c.release_due(&p, &ext(false), &sensor(80.0, 1.1), 1e-3));
        // Within EVENT_SNAP of the step: taken now.
        assert!(c.release_due(&p, &ext(false), &sensor(80.0, 1.1 - 0.05e-3), 1e-3));
        c.phase = Phase::Flight;
        assert_eq!(
            c.target(
                &TargetQuery {
                    source: p.vaulter_motion_source,
                    interpolation: p.control_interpolation,
                    reference: &r,
                    ext: &ext(false),
                    sensor: &sensor(80.0, 1.2)
                },
                0.0,
                0.1
            ),
            None
        );
    }

    #[test]
    fn an_external_driver_sets_position_and_release() {
        let p = VaultParams {
            vaulter_motion_source: MotionSource::External,
            ..VaultParams::default()
        };
        let r = ReferenceVault::builtin();
        let c = Control::start();
        let s = sensor(80.0, 2.0);
        assert!(
            !c.switch_due(&p, &s, 1e-3),
            "no switch with an external driver"
        );
        assert!(!c.release_due(&p, &ext(false), &s, 1e-3));
        assert!(c.release_due(&p, &ext(true), &s, 1e-3));
        let at = c
            .target(
                &TargetQuery {
                    source: p.vaulter_motion_source,
                    interpolation: p.control_interpolation,
                    reference: &r,
                    ext: &ext(false),
                    sensor: &s,
                },
                0.0,
                0.5,
            )
            .unwrap();
        assert_eq!(at, [0.1 + 0.5, 0.2 - 0.5]);
    }
}
