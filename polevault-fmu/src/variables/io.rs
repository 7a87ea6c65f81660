//! The values the table binds besides the parameters and outputs: the calculated parameters (derived from
//! the parameters, the flex test simulated) and the inputs with their first derivatives.

use polevault::vault::{VaultError, VaultParams};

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

/// The inputs of the FMU and the time derivatives of the real ones (fmi2SetRealInputDerivatives, orders 1
/// and 2).
///
/// The relative position is a polynomial in time, u(t) = u + u′ d + u″ d²/2 with d = t − t_set: a value or
/// derivative given at a communication point holds from there, and derivatives given once keep the position
/// moving over the following steps (until a value or derivative is set again). An input whose derivative was
/// never given has u′ = 0 here (it holds its value, as FMI inputs do); the vault then predicts its motion from
/// its values at the last communication points (see `vault::sim::External`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inputs {
    /// input.xRel at `t_set`.
    pub x_rel: f64,
    /// input.yRel at `t_set`.
    pub y_rel: f64,
    /// Its derivative der(input.xRel).
    pub dx_rel: f64,
    /// der(input.yRel).
    pub dy_rel: f64,
    /// The second derivatives of input.xRel, input.yRel (order 2).
    pub dd_rel: [f64; 2],
    /// input.release.
    pub release: bool,
    /// The time at which (x_rel, y_rel) hold.
    pub t_set: f64,
    /// Whether fmi2SetRealInputDerivatives was called for input.xRel, input.yRel (since the instantiation
    /// or the last fmi2Reset).
    pub derivative_given: [bool; 2],
    /// Whether a second derivative (order 2) was given for them.
    pub second_given: [bool; 2],
}

impl Default for Inputs {
    /// At rest at the take-off posture of the built-in reference vault, connector holding.
    fn default() -> Self {
        let [x_rel, y_rel] = polevault::vault::ReferenceVault::builtin().takeoff_com();
        Self {
            x_rel,
            y_rel,
            dx_rel: 0.0,
            dy_rel: 0.0,
            dd_rel: [0.0; 2],
            release: false,
            t_set: 0.0,
            derivative_given: [false; 2],
            second_given: [false; 2],
        }
    }
}

impl Inputs {
    /// The relative position at time `t`.
    pub fn at(&self, t: f64) -> [f64; 2] {
        let d = t - self.t_set;
        [
            self.x_rel + (self.dx_rel + 0.5 * self.dd_rel[0] * d) * d,
            self.y_rel + (self.dy_rel + 0.5 * self.dd_rel[1] * d) * d,
        ]
    }

    /// The rates the vault is given: the derivatives where they were given, `None` (estimate) elsewhere.
    pub fn rates(&self) -> [Option<f64>; 2] {
        [
            (self.derivative_given[0] || self.second_given[0]).then_some(self.dx_rel),
            (self.derivative_given[1] || self.second_given[1]).then_some(self.dy_rel),
        ]
    }

    /// The second derivatives the vault is given (order 2), `None` where none was given.
    pub fn accelerations(&self) -> [Option<f64>; 2] {
        [
            self.second_given[0].then_some(self.dd_rel[0]),
            self.second_given[1].then_some(self.dd_rel[1]),
        ]
    }

    /// Moves the polynomial's origin to `t` (before a value or a derivative changes there).
    pub fn advance_to(&mut self, t: f64) {
        let d = t - self.t_set;
        [self.x_rel, self.y_rel] = self.at(t);
        self.dx_rel += self.dd_rel[0] * d;
        self.dy_rel += self.dd_rel[1] * d;
        self.t_set = t;
    }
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

    #[test]
    fn inputs_are_a_polynomial_in_time() {
        let mut i = Inputs {
            x_rel: 1.0,
            y_rel: 2.0,
            dx_rel: 0.5,
            dy_rel: -1.0,
            release: false,
            t_set: 1.0,
            derivative_given: [true, false],
            ..Inputs::default()
        };
        assert_eq!(i.rates(), [Some(0.5), None]);
        assert_eq!(i.at(3.0), [2.0, 0.0]);
        i.advance_to(3.0);
        assert_eq!((i.x_rel, i.y_rel, i.t_set), (2.0, 0.0, 3.0));
        assert_eq!(i.at(4.0), [2.5, -1.0]);
        // With a second derivative: a parabola, re-based with its rate.
        i.dd_rel = [2.0, 0.0];
        i.second_given = [true, false];
        assert_eq!(i.accelerations(), [Some(2.0), None]);
        assert_eq!(i.at(4.0), [3.5, -1.0]);
        i.advance_to(4.0);
        assert_eq!((i.x_rel, i.dx_rel), (3.5, 2.5));
        assert_eq!(i.at(5.0), [7.0, -2.0]);
    }
}
