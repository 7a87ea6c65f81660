//! The compressible Neo-Hookean law of the paper's Eq. 2 in the total-Lagrangian form the hexahedron needs:
//!
//! ```text
//!     Ψ(C) = μ/2 (J^(-2/3) I₁ − 3) + κ/2 (J − 1)²,     I₁ = tr C,  J = √det C,  C = FᵀF
//! ```
//!
//! (tr b̂ = J^(-2/3) tr b = J^(-2/3) tr C). Second Piola–Kirchhoff stress S = 2 ∂Ψ/∂C and material tangent
//! ℂ = 4 ∂²Ψ/∂C∂C, with p = κ (J − 1) (Holzapfel 2000, *Nonlinear Solid Mechanics*, §6.4–6.6):
//!
//! ```text
//!     S = μ J^(-2/3) (I − I₁/3 C⁻¹) + J p C⁻¹
//!     ℂ = 2μ J^(-2/3)/3 [ I₁ 𝕀_C⁻¹ + I₁/3 C⁻¹⊗C⁻¹ − I⊗C⁻¹ − C⁻¹⊗I ] + J (p + J κ) C⁻¹⊗C⁻¹ − 2 J p 𝕀_C⁻¹
//!     𝕀_C⁻¹ (IJKL) = ½ (C⁻¹_IK C⁻¹_JL + C⁻¹_IL C⁻¹_JK)
//! ```
//!
//! μ = E / (2(1 + ν)), κ = E / (3(1 − 2ν)), so that the law is Hooke's with (E, ν) at small strain.
//! Voigt order (11, 22, 33, 12, 23, 13), engineering shears: `S_v = ℂ_v E_v` with E_v = [E11, E22, E33, 2E12,
//! 2E23, 2E13].

/// Neo-Hookean material constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NeoHooke {
    /// Shear modulus μ (Pa).
    pub mu: f64,
    /// Bulk modulus κ (Pa).
    pub kappa: f64,
    /// Young's modulus E (Pa), kept for the hourglass stiffness.
    pub e: f64,
    /// Density ρ (kg/m³).
    pub rho: f64,
}

/// Voigt index pairs.
pub const VOIGT: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (0, 1), (1, 2), (0, 2)];

/// Stress response at one point: energy density, S (Voigt), ℂ (Voigt, 6×6).
#[derive(Clone, Copy, Debug, Default)]
pub struct Response {
    /// Strain energy density Ψ (J/m³).
    pub psi: f64,
    /// Second Piola–Kirchhoff stress S in Voigt order (Pa).
    pub ss: [f64; 6],
    /// Material tangent ℂ = ∂S/∂E in Voigt order (Pa).
    pub dd: [[f64; 6]; 6],
}

impl NeoHooke {
    /// From Young's modulus, Poisson's ratio and density.
    pub fn from_e_nu(e: f64, nu: f64, rho: f64) -> Self {
        NeoHooke {
            mu: e / (2.0 * (1.0 + nu)),
            kappa: e / (3.0 * (1.0 - 2.0 * nu)),
            e,
            rho,
        }
    }

    /// Poisson's ratio ν = (3κ − 2μ) / (2(3κ + μ)).
    pub fn nu(&self) -> f64 {
        (3.0 * self.kappa - 2.0 * self.mu) / (2.0 * (3.0 * self.kappa + self.mu))
    }

    /// Energy density, S and ℂ at the right Cauchy–Green tensor `cc` (symmetric 3×3). `None` if det C ≤ 0.
    pub fn response(&self, cc: &[[f64; 3]; 3]) -> Option<Response> {
        let det = det3(cc);
        if det.is_nan() || det <= 0.0 {
            return None;
        }
        let ci = inv3(cc, det);
        let jj = det.sqrt();
        let i1 = cc[0][0] + cc[1][1] + cc[2][2];
        let j23 = jj.powf(-2.0 / 3.0);
        let p = self.kappa * (jj - 1.0);
        let psi = 0.5 * self.mu * (j23 * i1 - 3.0) + 0.5 * self.kappa * (jj - 1.0).powi(2);
        let mut ss = [0.0; 6];
        for (v, &(i, j)) in VOIGT.iter().enumerate() {
            let d = if i == j { 1.0 } else { 0.0 };
            ss[v] = self.mu * j23 * (d - i1 / 3.0 * ci[i][j]) + jj * p * ci[i][j];
        }
        let a = 2.0 * self.mu * j23 / 3.0;
        let b = jj * (p + jj * self.kappa);
        let c = 2.0 * jj * p;
        let mut dd = [[0.0; 6]; 6];
        for (u, &(i, j)) in VOIGT.iter().enumerate() {
            let dij = if i == j { 1.0 } else { 0.0 };
            for (v, &(k, l)) in VOIGT.iter().enumerate().skip(u) {
                let dkl = if k == l { 1.0 } else { 0.0 };
                let isym = 0.5 * (ci[i][k] * ci[j][l] + ci[i][l] * ci[j][k]);
                let cc2 = ci[i][j] * ci[k][l];
                let val = a * (i1 * isym + i1 / 3.0 * cc2 - dij * ci[k][l] - ci[i][j] * dkl)
                    + b * cc2
                    - c * isym;
                dd[u][v] = val;
                dd[v][u] = val;
            }
        }
        Some(Response { psi, ss, dd })
    }
}

impl NeoHooke {
    /// Cauchy stress of Eq. 2 at the deformation gradient `f` (Voigt order (11, 22, 33, 12, 23, 13), tensor
    /// components), `None` if det F ≤ 0:
    ///
    /// ```text
    ///     σ = J⁻¹ F S Fᵀ = μ J^(-5/3) (b − (tr b)/3 I) + κ (J − 1) I,     b = F Fᵀ
    /// ```
    ///
    /// (Holzapfel 2000, *Nonlinear Solid Mechanics*, §6.5, the decoupled compressible Neo-Hookean solid).
    pub fn cauchy(&self, f: &[[f64; 3]; 3]) -> Option<[f64; 6]> {
        let jj = det3(f);
        if jj.is_nan() || jj <= 0.0 {
            return None;
        }
        let mut b = [0.0; 6];
        for (v, &(i, j)) in VOIGT.iter().enumerate() {
            b[v] = f[i][0] * f[j][0] + f[i][1] * f[j][1] + f[i][2] * f[j][2];
        }
        let tr3 = (b[0] + b[1] + b[2]) / 3.0;
        let c = self.mu * jj.powf(-5.0 / 3.0);
        let p = self.kappa * (jj - 1.0);
        let mut s = [0.0; 6];
        for v in 0..6 {
            s[v] = c * (b[v] - if v < 3 { tr3 } else { 0.0 }) + if v < 3 { p } else { 0.0 };
        }
        Some(s)
    }
}

/// Determinant of a 3×3 matrix.
#[inline]
pub fn det3(a: &[[f64; 3]; 3]) -> f64 {
    a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
        - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
        + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
}

/// Inverse of a 3×3 matrix with known determinant.
#[inline]
pub fn inv3(a: &[[f64; 3]; 3], det: f64) -> [[f64; 3]; 3] {
    let d = 1.0 / det;
    [
        [
            (a[1][1] * a[2][2] - a[1][2] * a[2][1]) * d,
            (a[0][2] * a[2][1] - a[0][1] * a[2][2]) * d,
            (a[0][1] * a[1][2] - a[0][2] * a[1][1]) * d,
        ],
        [
            (a[1][2] * a[2][0] - a[1][0] * a[2][2]) * d,
            (a[0][0] * a[2][2] - a[0][2] * a[2][0]) * d,
            (a[0][2] * a[1][0] - a[0][0] * a[1][2]) * d,
        ],
        [
            (a[1][0] * a[2][1] - a[1][1] * a[2][0]) * d,
            (a[0][1] * a[2][0] - a[0][0] * a[2][1]) * d,
            (a[0][0] * a[1][1] - a[0][1] * a[1][0]) * d,
        ],
    ]
}
