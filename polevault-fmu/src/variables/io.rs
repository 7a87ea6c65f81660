//! The values the table binds besides the parameters and outputs: the calculated parameters (derived from
//! the parameters, the flex test simulated), which input a variable is, and the inputs at instantiation.

use polevault::vault::{InputSample, VaultError, VaultParams};

/// The calculated parameters, derived from [`VaultParams`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Calculated {
    /// EI in N·m².
    pub bending_stiffness: f64,
    /// Simulated flex test deflection in cm.
    pub flex_number: f64,
    /// Euler buckling load (pinned–pinned) in N.
    pub buckling_load: f64,
    /// The base modulus the pole is built with (pole.E, or calibrated to pole.flexTarget) in Pa.
    pub modulus_used: f64,
}

impl Calculated {
    /// The calculated parameters of `p` (the flex test is simulated).
    pub fn of(p: &VaultParams) -> Result<Self, VaultError> {
        p.validate()?;
        let e = p.pole_modulus()?;
        Ok(Self {
            bending_stiffness: p.section_at(e, 0.5).ei(),
            flex_number: p.flex_number_for(e)?,
            buckling_load: std::f64::consts::PI.powi(2) * p.section_at(e, 0.5).ei()
                / p.pole_length.powi(2),
            modulus_used: e,
        })
    }
}

/// Which input a variable is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputSlot {
    /// input.xRel
    XRel,
    /// input.yRel
    YRel,
    /// input.release
    Release,
}

/// The inputs at instantiation: at rest at the take-off posture of the built-in reference vault, connector
/// holding (the vault's [`InputSample`], the one input model: the FMU hands over samples and derivatives, the
/// vault predicts).
pub fn initial_inputs() -> InputSample {
    InputSample::at_rest(
        polevault::vault::ReferenceVault::builtin().takeoff_com(),
        0.0,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn calculated_parameters_match_the_paper() {
        let c = Calculated::of(&VaultParams::default()).unwrap();
        assert!((c.bending_stiffness - 2278.0).abs() < 1.0, "{c:?}");
        // Nonlinear flex test: 15 ± 0.5 cm (linear theory 15.09 cm).
        assert!((c.flex_number - 15.0).abs() < 0.5, "{c:?}");
        assert!((c.buckling_load - 1275.0).abs() < 1.0, "{c:?}");
        assert_eq!(c.modulus_used, 37.5e9);
        // Calibrated to a flex number: the same pole, found back from its flex number.
        let p = VaultParams {
            pole_stiffness_from: polevault::vault::StiffnessFrom::FlexNumber,
            pole_flex_target: c.flex_number,
            pole_e: 30e9,
            ..VaultParams::default()
        };
        let d = Calculated::of(&p).unwrap();
        assert!((d.modulus_used / 37.5e9 - 1.0).abs() < 1e-6, "{d:?}");
        assert!((d.flex_number - c.flex_number).abs() < 1e-6, "{d:?}");
    }
}
