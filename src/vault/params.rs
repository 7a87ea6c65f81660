//! The parameter set of one vault: pole, vaulter, control, initial conditions and solver settings.
//! Defaults are the paper's (Drücker et al. 2018, Tables 2 and 3, Eq. 4, section 2.4).

use super::{Interpolation, VaultError};

/// Where the vaulter's relative motion (position of the mass in the tip frame x2–y2) comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MotionSource {
    /// The built-in reference vault: f(φ) then f(h_m,rel) (paper Eq. 4).
    Reference = 1,
    /// Supplied from outside (FMU inputs / [`super::Vault::set_external_input`]).
    External = 2,
}

impl MotionSource {
    pub fn from_i32(v: i32) -> Option<Self> {
        match v {
            1 => Some(Self::Reference),
            2 => Some(Self::External),
            _ => None,
        }
    }
}

/// How the pole starts moving (paper section 2.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PoleVelocity {
    /// Cubic velocity profile fitted to a pre-simulation with the pole density reduced by 1e-6.
    Presimulated = 1,
    /// Pole at rest; only the mass has the take-off velocity.
    AtRest = 2,
}

impl PoleVelocity {
    pub fn from_i32(v: i32) -> Option<Self> {
        match v {
            1 => Some(Self::Presimulated),
            2 => Some(Self::AtRest),
            _ => None,
        }
    }
}

/// All inputs of one vault simulation. Angles in radians, SI units throughout.
#[derive(Clone, Debug, PartialEq)]
pub struct VaultParams {
    /// Pole length L (Table 2: 4.2 m).
    pub pole_length: f64,
    /// Outer radius R (Table 2: 21 mm).
    pub pole_radius: f64,
    /// Wall thickness t (Table 2: 2.5 mm).
    pub pole_thickness: f64,
    /// Density ρ (Table 2: 1887.5 kg/m³).
    pub pole_density: f64,
    /// Poisson's ratio ν (Table 2: 0.285).
    pub pole_poisson: f64,
    /// Young's modulus E (Table 2: 37.5 GPa).
    pub pole_youngs_modulus: f64,
    /// Number of beam elements along the pole.
    pub n_elements: usize,
    /// Point mass of the vaulter (section 2.1: 80 kg).
    pub vaulter_mass: f64,
    /// Take-off speed v0 (Table 3: 8 m/s).
    pub takeoff_speed: f64,
    /// Take-off angle α above the horizontal (Table 3: 18°).
    pub takeoff_angle: f64,
    /// Initial chord angle of the pole above the horizontal at the start of the simulation.
    pub pole_angle: f64,
    /// Source of the relative motion.
    pub motion_source: MotionSource,
    /// Pole angle φ at which the control switches from f(φ) to f(h_m,rel) (Eq. 4: 60°).
    pub switch_angle: f64,
    /// h_m,rel = h_m / L at which the connector fails and the vaulter releases the pole (section 2.3: "when the
    /// pole was completely recovered").
    pub release_hrel: f64,
    /// How the reference COM tables f(φ), f(h_m,rel) are interpolated between keyframes. The paper
    /// interpolates linearly; the default monotone cubic removes the jumps of the prescribed relative velocity
    /// at the keyframes (with linear tables they cost ~20 J of the energy balance to numerical damping).
    pub interpolation: Interpolation,
    /// Gravitational acceleration (section 2.4: 9.81 m/s²).
    pub gravity: f64,
    /// Initial pole velocity option.
    pub pole_velocity: PoleVelocity,
    /// Internal solver time step.
    pub time_step: f64,
    /// Spectral radius at infinite frequency ρ∞ of the generalized-α integrator (1 = no numerical damping).
    pub rho_inf: f64,
    /// Relative Newton tolerance on the scaled residual and increment.
    pub tolerance: f64,
}

impl Default for VaultParams {
    fn default() -> Self {
        Self {
            pole_length: 4.2,
            pole_radius: 0.021,
            pole_thickness: 0.0025,
            pole_density: 1887.5,
            pole_poisson: 0.285,
            pole_youngs_modulus: 37.5e9,
            n_elements: 40,
            vaulter_mass: 80.0,
            takeoff_speed: 8.0,
            takeoff_angle: 18f64.to_radians(),
            // With the reference take-off posture (COM at (−1.041, 0.310) m in x2–y2) a straight pole at 30°
            // puts the top hand at 2.10 m and the COM at 1.31 m, inside the 1.2–1.4 m measured at take-off.
            pole_angle: 30f64.to_radians(),
            motion_source: MotionSource::Reference,
            switch_angle: 60f64.to_radians(),
            // The largest value that every pole of the paper's sweep (E = 30–45 GPa) reaches promptly with the
            // reference vault (at 1.2 the 45 GPa pole releases only after 1.6 s, at 1.25 no pole does); the
            // Table 2 pole then releases with its chord 8 % short.
            release_hrel: 1.1,
            interpolation: Interpolation::MonotoneCubic,
            gravity: 9.81,
            pole_velocity: PoleVelocity::Presimulated,
            time_step: 1e-3,
            // ABAQUS' implicit default (HHT α = −0.05) corresponds to ρ∞ = (1 + α)/(1 − α) ≈ 0.905. With it the
            // pole's connector-driven vibration is damped so little that h_max moves by ±1.5 cm with the step
            // size; ρ∞ = 0.8 gives h_max converged in the step to a few mm and still closes the energy balance
            // within 0.1 % of the take-off energy (README, "Numerics").
            rho_inf: 0.8,
            tolerance: 1e-8,
        }
    }
}

impl VaultParams {
    /// Checks every parameter; the error names the first one that is out of range.
    pub fn validate(&self) -> Result<(), VaultError> {
        fn pos(name: &'static str, v: f64) -> Result<(), VaultError> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(VaultError::InvalidParameter {
                    name,
                    msg: format!("must be finite and > 0, got {v}"),
                })
            }
        }
        pos("pole_length", self.pole_length)?;
        pos("pole_radius", self.pole_radius)?;
        pos("pole_thickness", self.pole_thickness)?;
        if self.pole_thickness > self.pole_radius {
            return Err(VaultError::InvalidParameter {
                name: "pole_thickness",
                msg: format!(
                    "wall {} m is thicker than the outer radius {} m",
                    self.pole_thickness, self.pole_radius
                ),
            });
        }
        pos("pole_density", self.pole_density)?;
        if !(self.pole_poisson.is_finite() && self.pole_poisson > -1.0 && self.pole_poisson < 0.5) {
            return Err(VaultError::InvalidParameter {
                name: "pole_poisson",
                msg: format!("must lie in (-1, 0.5), got {}", self.pole_poisson),
            });
        }
        pos("pole_youngs_modulus", self.pole_youngs_modulus)?;
        if !(2..=1000).contains(&self.n_elements) {
            return Err(VaultError::InvalidParameter {
                name: "n_elements",
                msg: format!("must lie in 2..=1000, got {}", self.n_elements),
            });
        }
        pos("vaulter_mass", self.vaulter_mass)?;
        if !(self.takeoff_speed.is_finite() && self.takeoff_speed >= 0.0) {
            return Err(VaultError::InvalidParameter {
                name: "takeoff_speed",
                msg: format!("must be finite and >= 0, got {}", self.takeoff_speed),
            });
        }
        let half_pi = std::f64::consts::FRAC_PI_2;
        if !(self.takeoff_angle.is_finite() && self.takeoff_angle.abs() < half_pi) {
            return Err(VaultError::InvalidParameter {
                name: "takeoff_angle",
                msg: format!("must lie in (-90°, 90°), got {} rad", self.takeoff_angle),
            });
        }
        if !(self.pole_angle.is_finite() && self.pole_angle > 0.0 && self.pole_angle < half_pi) {
            return Err(VaultError::InvalidParameter {
                name: "pole_angle",
                msg: format!("must lie in (0°, 90°), got {} rad", self.pole_angle),
            });
        }
        if !(self.switch_angle.is_finite()
            && self.switch_angle > 0.0
            && self.switch_angle < half_pi)
        {
            return Err(VaultError::InvalidParameter {
                name: "switch_angle",
                msg: format!("must lie in (0°, 90°), got {} rad", self.switch_angle),
            });
        }
        pos("release_hrel", self.release_hrel)?;
        if !(self.gravity.is_finite() && self.gravity >= 0.0) {
            return Err(VaultError::InvalidParameter {
                name: "gravity",
                msg: format!("must be finite and >= 0, got {}", self.gravity),
            });
        }
        pos("time_step", self.time_step)?;
        if !(self.rho_inf.is_finite() && (0.0..=1.0).contains(&self.rho_inf)) {
            return Err(VaultError::InvalidParameter {
                name: "rho_inf",
                msg: format!("must lie in [0, 1], got {}", self.rho_inf),
            });
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(VaultError::InvalidParameter {
                name: "tolerance",
                msg: format!("must lie in (0, 1), got {}", self.tolerance),
            });
        }
        Ok(())
    }
}

/// Mass hung at mid-span in the flex test (section 2.2: 22.7 kg, 50 lb) and the gravity it is weighed with.
pub const FLEX_TEST_MASS: f64 = 22.7;
pub const FLEX_TEST_GRAVITY: f64 = 9.81;

impl VaultParams {
    /// The pole's cross-section and material.
    pub fn section(&self) -> crate::engine::TubeSection {
        crate::engine::TubeSection {
            r_out: self.pole_radius,
            wall: self.pole_thickness,
            e: self.pole_youngs_modulus,
            nu: self.pole_poisson,
            rho: self.pole_density,
        }
    }

    /// Bending stiffness EI (N·m²), the paper's EI_eff.
    pub fn bending_stiffness(&self) -> f64 {
        self.section().ei()
    }

    /// Euler buckling load of the pinned–pinned pole π²EI/L² (N).
    pub fn buckling_load(&self) -> f64 {
        std::f64::consts::PI.powi(2) * self.bending_stiffness() / self.pole_length.powi(2)
    }

    /// The simulated flex test (section 2.2): the pole pin-supported at both ends (one end free to slide),
    /// 22.7 kg at mid-span, no self-weight; the nonlinear static mid-span deflection in cm is the flex number.
    pub fn flex_number(&self) -> Result<f64, VaultError> {
        use crate::engine::{Constraint, Model, NewtonSettings, Statics};
        self.validate()?;
        let n = 2 * self.n_elements.div_ceil(2).max(10);
        let l = self.pole_length;
        let mut m = Model::new(0.0);
        let nodes = m.add_beam([0.0, 0.0], [l, 0.0], n, &self.section());
        m.pin(nodes[0]);
        m.add_constraint(Constraint::fix(Model::node_dof(nodes[n], 1), 0.0));
        m.loads.push((
            Model::node_dof(nodes[n / 2], 1),
            -FLEX_TEST_MASS * FLEX_TEST_GRAVITY,
        ));
        let settings = NewtonSettings {
            tol: 1e-10,
            max_iter: 40,
            max_cuts: 0,
            length_scale: l,
        };
        let err = |e: crate::engine::SolverError| VaultError::Solver {
            time: 0.0,
            msg: format!("flex test: {e}"),
        };
        let mut st = Statics::new(&m, settings).map_err(err)?;
        let mut q = m.reference_q();
        let mut lam = vec![0.0; m.n_lagrange()];
        const STEPS: usize = 4;
        for k in 1..=STEPS {
            st.solve(&m, &mut q, &mut lam, k as f64 / STEPS as f64)
                .map_err(err)?;
        }
        Ok(-q[Model::node_dof(nodes[n / 2], 1)] * 100.0)
    }
}
