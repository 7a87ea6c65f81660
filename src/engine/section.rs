//! Cross-section and material of the pole: a hollow circular tube of outer radius R and wall t, linear elastic
//! (E, ν) with density ρ. Gives the stiffnesses (EA, EI, κGA) and the inertias per length (ρA, ρI) that the beam
//! element needs.

use std::f64::consts::PI;

/// A hollow circular tube, linear elastic.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TubeSection {
    /// Outer radius R (m).
    pub r_out: f64,
    /// Wall thickness t (m).
    pub wall: f64,
    /// Young's modulus E (Pa).
    pub e: f64,
    /// Poisson's ratio ν.
    pub nu: f64,
    /// Density ρ (kg/m³).
    pub rho: f64,
}

impl TubeSection {
    /// Inner radius R − t.
    pub fn r_in(&self) -> f64 {
        self.r_out - self.wall
    }
    /// Area A = π (R² − r²).
    pub fn area(&self) -> f64 {
        PI * (self.r_out.powi(2) - self.r_in().powi(2))
    }
    /// Second moment of area I = π/4 (R⁴ − r⁴).
    pub fn inertia(&self) -> f64 {
        PI / 4.0 * (self.r_out.powi(4) - self.r_in().powi(4))
    }
    /// Shear modulus G = E / (2(1 + ν)).
    pub fn shear_modulus(&self) -> f64 {
        self.e / (2.0 * (1.0 + self.nu))
    }
    /// Timoshenko shear coefficient of a hollow circular section (Cowper 1966):
    /// κ = 6(1+ν)(1+m²)² / ((7+6ν)(1+m²)² + (20+12ν)m²), m = r/R.
    pub fn shear_coefficient(&self) -> f64 {
        let m2 = (self.r_in() / self.r_out).powi(2);
        let nu = self.nu;
        6.0 * (1.0 + nu) * (1.0 + m2).powi(2)
            / ((7.0 + 6.0 * nu) * (1.0 + m2).powi(2) + (20.0 + 12.0 * nu) * m2)
    }
    /// Axial stiffness EA (N).
    pub fn ea(&self) -> f64 {
        self.e * self.area()
    }
    /// Bending stiffness EI (N·m²).
    pub fn ei(&self) -> f64 {
        self.e * self.inertia()
    }
    /// Shear stiffness κGA (N).
    pub fn gas(&self) -> f64 {
        self.shear_coefficient() * self.shear_modulus() * self.area()
    }
    /// Mass per length ρA (kg/m).
    pub fn rho_a(&self) -> f64 {
        self.rho * self.area()
    }
    /// Rotary inertia per length ρI (kg·m).
    pub fn rho_i(&self) -> f64 {
        self.rho * self.inertia()
    }
}
