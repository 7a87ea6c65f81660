//! The checks of [`VaultParams::validate`] that involve more than one parameter: the wall within the radius
//! (at the base, at the tip, hollow for the continuum), the profile table's stations, the flex-test span, the
//! pre-bend's bound [`MAX_PRE_BEND`] and what the continuum pole refuses.

use super::enums::{PoleModel, ProfileSource};
use super::list::VaultParams;
use crate::vault::error::VaultError;

/// Largest pre-bend sag as a fraction of the length.
pub const MAX_PRE_BEND: f64 = 0.2;

impl VaultParams {
    /// The checks that involve more than one parameter.
    pub(super) fn validate_together(&self) -> Result<(), VaultError> {
        if self.pole_thickness > self.pole_radius {
            return Err(VaultError::InvalidParameter {
                name: "pole.thickness",
                msg: format!(
                    "wall {} m is thicker than the outer radius {} m (pole.radius)",
                    self.pole_thickness, self.pole_radius
                ),
            });
        }
        let (t_tip, r_tip) = (
            self.pole_thickness * self.pole_thickness_tip_ratio,
            self.pole_radius * self.pole_radius_tip_ratio,
        );
        if t_tip > r_tip {
            return Err(VaultError::InvalidParameter {
                name: "pole.thicknessTipRatio",
                msg: format!("the wall at the tip ({t_tip} m) is thicker than the outer radius there ({r_tip} m, pole.radiusTipRatio)"),
            });
        }
        if self.pole_profile == ProfileSource::Table {
            self.validate_profile_table()?;
        }
        if 2.0 * self.flex_test_overhang >= self.pole_length {
            return Err(VaultError::InvalidParameter {
                name: "flexTest.overhang",
                msg: format!(
                    "two overhangs of {} m leave no span on a pole of {} m (pole.length)",
                    self.flex_test_overhang, self.pole_length
                ),
            });
        }
        if self.pole_pre_bend.abs() > MAX_PRE_BEND * self.pole_length {
            return Err(VaultError::InvalidParameter {
                name: "pole.preBend",
                msg: format!(
                    "a sag of {} m is more than {} of the pole length {} m",
                    self.pole_pre_bend, MAX_PRE_BEND, self.pole_length
                ),
            });
        }
        if self.pole_model == PoleModel::Continuum {
            if !self.pole_n_circ.is_multiple_of(2) {
                return Err(VaultError::InvalidParameter {
                    name: "pole.nCirc",
                    msg: format!(
                        "the half model needs an even count, got {}",
                        self.pole_n_circ
                    ),
                });
            }
            if self.pole_thickness >= self.pole_radius {
                return Err(VaultError::InvalidParameter {
                    name: "pole.thickness",
                    msg: "the continuum pole needs a hollow section (wall < outer radius)".into(),
                });
            }
            if self.pole_thickness * self.pole_thickness_tip_ratio
                >= self.pole_radius * self.pole_radius_tip_ratio
            {
                return Err(VaultError::InvalidParameter {
                    name: "pole.thicknessTipRatio",
                    msg: "the continuum pole needs a hollow section at the tip too (wall < outer radius there)"
                        .into(),
                });
            }
            for (name, neutral) in [
                ("pole.lossFactor", self.pole_loss_factor == 0.0),
                ("box.frictionMoment", self.box_friction_moment == 0.0),
                ("flexTest.overhang", self.flex_test_overhang == 0.0),
            ] {
                if !neutral {
                    return Err(VaultError::InvalidParameter {
                        name,
                        msg: "the continuum pole takes the taper, the stiffness bump and the pre-bend but \
                              not damping, box friction or a flex-test overhang (built for pole.model = beam \
                              only)"
                            .into(),
                    });
                }
            }
        }
        Ok(())
    }

    /// `pole.profile` = table: a table is given, the standard taper and bump are neutral (the table replaces
    /// them), and the wall stays within the radius at every station (hollow for the continuum).
    fn validate_profile_table(&self) -> Result<(), VaultError> {
        let Some(table) = &self.pole_profile_table else {
            return Err(VaultError::InvalidParameter {
                name: "pole.profile",
                msg: "table, but no profile table is given (the FMU reads it from resources/pole_profile.csv; \
                      the Rust API takes it in VaultParams::pole_profile_table)"
                    .into(),
            });
        };
        for (name, neutral) in [
            ("pole.radiusTipRatio", self.pole_radius_tip_ratio == 1.0),
            (
                "pole.thicknessTipRatio",
                self.pole_thickness_tip_ratio == 1.0,
            ),
            ("pole.stiffnessBump", self.pole_stiffness_bump == 0.0),
        ] {
            if !neutral {
                return Err(VaultError::InvalidParameter {
                    name,
                    msg: "the profile comes from the table (pole.profile = table), which replaces the standard \
                          taper and bump: leave this at its neutral value (1 for the tip ratios, 0 for the bump)"
                        .into(),
                });
            }
        }
        let continuum = self.pole_model == PoleModel::Continuum;
        for [u, r, t, _] in table.stations() {
            let (r_u, t_u) = (self.pole_radius * r, self.pole_thickness * t);
            if t_u > r_u || (continuum && t_u >= r_u) {
                return Err(VaultError::InvalidParameter {
                    name: "pole.profile",
                    msg: format!(
                        "the profile table's station u = {u} makes the wall ({t_u} m) {} the outer radius there ({r_u} m)",
                        if continuum { "at least as thick as (the continuum pole needs a hollow section)" } else { "thicker than" }
                    ),
                });
            }
        }
        Ok(())
    }
}
