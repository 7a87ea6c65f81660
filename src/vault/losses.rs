//! The losses of a real vault that the paper leaves out (Drücker et al. 2018, section 4:
//! "since dissipative effects are neglected, the computed height is slightly larger"), each off by default:
//! material damping of the pole (`pole.lossFactor` at `pole.lossFrequency`), the energy lost at the plant
//! (`vaulter.plantLoss`) and friction in the box (`box.frictionMoment`). The energy balance books each:
//! `energy.damping`, `energy.friction` (engine, see `engine::Dissipation`), `energy.plantLoss` (here).

use super::VaultParams;
use crate::engine::{Dissipation, Model, NodeFriction};
use std::f64::consts::PI;

/// Regularisation rate of the box friction (rad/s): the moment is M_f tanh(ω / 0.05 rad/s), ω the rotation
/// rate of the pole's end in the box; within 1 % of M_f above 0.13 rad/s (the pole turns at 1–3 rad/s in the
/// box during the vault).
pub const BOX_FRICTION_RATE: f64 = 0.05;

impl VaultParams {
    /// The stiffness-proportional damping coefficient β = η / (2π f) (s) of `pole.lossFactor` η at
    /// `pole.lossFrequency` f: a mode of frequency ω then has the loss factor β ω.
    pub fn damping_beta(&self) -> f64 {
        self.pole_loss_factor / (2.0 * PI * self.pole_loss_frequency)
    }

    /// The kinetic energy the mass loses at the plant (J): `vaulter.plantLoss` × ½ m v0².
    pub fn plant_loss_energy(&self) -> f64 {
        self.vaulter_plant_loss * 0.5 * self.vaulter_mass * self.vaulter_takeoff_speed.powi(2)
    }

    /// The factor √(1 − f) on the take-off velocity of the mass after the plant.
    pub(crate) fn plant_velocity_factor(&self) -> f64 {
        (1.0 - self.vaulter_plant_loss).sqrt()
    }
}

/// The dissipative forces of the vault's model (None when every loss is off): damping on the pole's beams,
/// friction against the rotation of the pole's first element (its end in the box).
pub(crate) fn dissipation(p: &VaultParams, model: &Model) -> Option<Dissipation> {
    let friction = (p.box_friction_moment > 0.0).then_some(NodeFriction {
        element: 0,
        moment: p.box_friction_moment,
        rate: BOX_FRICTION_RATE,
    });
    let d = Dissipation::new(model, p.damping_beta(), friction);
    d.is_active().then_some(d)
}
