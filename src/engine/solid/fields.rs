//! Field recovery of a continuum-pole state: per element the deformation gradient F, the
//! Green–Lagrange strain E, the Cauchy stress σ of Eq. 2, the von Mises stress, the axial (fibre) stretch,
//! strain and stress — and, because one integration point sits at mid-wall, the same quantities at the
//! element's eight corners (inner and outer wall surface), recovered from the element's own hourglass
//! (strain-gradient) modes. [`SolidFields::evaluate`] fills preallocated per-element records and returns the
//! [`FieldExtremes`] of the wall without allocating, so it can run every time step.
//!
//! # Definitions
//! * **Centroid state** (what the element's integration point sees): the uniform-strain deformation gradient
//!   `F = I + Σ_a u_a ⊗ ḡ_a` of [`super::hex8`] (Flanagan & Belytschko 1981, "A uniform strain hexahedron and
//!   quadrilateral with orthogonal hourglass control", IJNME 17), `E = ½ (FᵀF − I)`, and
//!   `σ = μ J^(-5/3) (b − tr b/3 I) + κ (J − 1) I` ([`NeoHooke::cauchy`]; Holzapfel 2000, *Nonlinear Solid
//!   Mechanics*, §6.5).
//! * **Axial direction**: the element's *deformed axial fibre*. With `A = e₃` the unit reference axial
//!   direction of the element (∂X/∂ξ₃ at its centre normalised, ξ₃ the mesh's axial coordinate, = +x for the
//!   straight pole), the current direction is `a = F A / |F A|` and the axial stretch `λ = |F A|`.
//!   **Axial strain** = the logarithmic (true) fibre strain `ln λ` (ABAQUS's LE along the fibre; the
//!   engineering strain is `λ − 1` = `axial_stretch − 1`); **axial stress** = the Cauchy normal stress on the
//!   plane normal to the current fibre, `a · σ a`.
//! * **Von Mises stress** `σ_vM = √(½ [(σ₁₁−σ₂₂)² + (σ₂₂−σ₃₃)² + (σ₃₃−σ₁₁)²] + 3 (σ₁₂² + σ₂₃² + σ₁₃²))`
//!   (von Mises 1913, "Mechanik der festen Körper im plastisch-deformablen Zustand").
//! * **Wall (corner) values.** The element's energy is the centroid energy plus the hourglass energy of the
//!   modes `h_α ∈ {ξ₂ξ₃, ξ₃ξ₁, ξ₁ξ₂, ξ₁ξ₂ξ₃}` with the pulled-back amplitudes `q̂_α = F⁻¹ Σ_a γ_αa u_a`; for a
//!   rectangular element `q̂_α` is the coefficient of `h_α(ξ)` in the displacement field, so its normal-strain
//!   gradient is `δε_ii(ξ) = Σ_α (e_i·q̂_α) ∂h_α/∂ξ_i (ξ) / a_i` (a_i the half-lengths) and its twist shears
//!   `δγ_mj(ξ) = (e_m·q̂_α) ∂h_α/∂ξ_j / a_j` for the axis m outside the mode's pair (j ∈ pair) — exactly
//!   the strains whose energy the element's hourglass stiffness carries (the parasitic shears dropped; for
//!   two twist modes that share a shear component the element's mode-diagonal stiffness leaves out their
//!   coupling — only torsion excites that, absent in the vault's plane; the
//!   assumed-strain view of Belytschko & Bindeman 1993, "Assumed strain stabilization of the eight node
//!   hexahedral element", CMAME 105). At a corner ξ_c the fibre stretch is `λ (1 + δε₃₃(ξ_c))` and the
//!   stress is the centroid stress plus the stress conjugate to the hourglass energy, `E δε_ii` on the
//!   current axes `a_i ⊗ a_i` and `G δγ_ij` on `a_i ⊗ a_j + a_j ⊗ a_i` (a_i = F e_i / |F e_i|; the
//!   hourglass part of the element is linear elastic in these axes). On a rectangular element in bending
//!   this gives the linearly varying fibre strain exactly at the surfaces — the outer-fibre strain κR of
//!   beam theory (the beam model's `max_bending_strain` = |κ| R) — where the centroid value, at mid-wall and
//!   mid-facet, is ≈ (R − t/2) cos(π/n_circ) / R ≈ 0.93 of it at the default mesh. For the trapezoidal
//!   elements of the tube it is approximate (the hourglass vectors are not exactly the mode coefficients);
//!   `tests/solid_fields.rs` measures it in pure bending.
//! * **Position along the pole** `s`: the reference (material) arc length from the base reference node of the
//!   point where a value is taken, = its reference x coordinate (the pole is straight along x in the
//!   reference, base reference node at x = 0). For an element's centroid, the mean of its nodes' x.
//! * **Extremes** ([`FieldExtremes`]): over all corners (the wall's surfaces) of the elements outside the
//!   *end zones*, the axial strain and stress of largest magnitude **with their sign** (negative =
//!   compression) and the largest von Mises stress.
//! * **End zones** ([`SolidFields::end_zone`], default 5 R = 105 mm, 2.5 % of the pole): the rigid end ties
//!   (a kinematic coupling, [`super::tie`]) block the Poisson contraction and ovalisation of the end
//!   faces, which bends the wall locally — in the continuum an edge layer of the cylindrical shell of length
//!   ≈ π (Rt)^½ / (3(1−ν²))^¼ ≈ 18 mm with a surface strain up to ≈ ν (3(1−ν²))^½ ≈ 47 % above the
//!   membrane value at a fully clamped edge (estimate from the axisymmetric edge bending of a cylindrical
//!   shell, Timoshenko & Woinowsky-Krieger 1959, *Theory of Plates and Shells*). At the default mesh the
//!   discrete layer is longer and row-alternating; in pure bending (`tests/solid_fields.rs`) the
//!   outer-fibre strain is +0.75 % of κR at mid-span (the polygon's vertex radius is 1.0057 R), +4.1 %
//!   45 mm from a tie face, +1.0 % at 5 R. That peak belongs to the coupling, not to the pole (whose ends
//!   sit in the planting box and in the hands), so elements whose centroid lies within `end_zone` of a face
//!   are left out of the extremes, as one reads stresses away from a coupling (Saint-Venant's principle).
//!   Set `end_zone = 0` to include them.

use super::hex8::{Hex8, Hex8Error, XI};
use super::material::{det3, inv3, NeoHooke};
use super::model::SolidModel;

/// Reference axes of one element, for the strain-gradient recovery.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ElementAxes {
    /// Unit reference axes `e_i` (rows): ∂X/∂ξ_i at the centre, normalised; `e[2]` is the axial direction.
    pub e: [[f64; 3]; 3],
    /// Half-lengths `a_i = |∂X/∂ξ_i|` at the centre.
    pub a: [f64; 3],
    /// Reference arc length s (x coordinate; for a pre-bent tube the sections' arc length, set by
    /// [`SolidFields::new`]) of the centroid (mean of the nodes).
    pub s_centre: f64,
    /// Reference arc length s of the 8 nodes (corner order of [`XI`]).
    pub s_node: [f64; 8],
}

impl ElementAxes {
    /// From the reference coordinates of the 8 nodes (node order of [`super::hex8`]).
    pub fn new(xx: &[[f64; 3]; 8]) -> Self {
        // ∂X/∂ξ_j at ξ = 0: Σ_a X_a ξ_aj / 8
        let mut e = [[0.0; 3]; 3];
        let mut a = [0.0; 3];
        for j in 0..3 {
            let mut c = [0.0; 3];
            for (x, s) in xx.iter().zip(XI.iter()) {
                for i in 0..3 {
                    c[i] += 0.125 * s[j] * x[i];
                }
            }
            let l = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
            a[j] = l;
            e[j] = [c[0] / l, c[1] / l, c[2] / l];
        }
        let mut s_node = [0.0; 8];
        for (s, x) in s_node.iter_mut().zip(xx.iter()) {
            *s = x[0];
        }
        ElementAxes {
            e,
            a,
            s_centre: s_node.iter().sum::<f64>() / 8.0,
            s_node,
        }
    }

    /// Pulled-back hourglass amplitudes in the element axes, `qe[α][i] = e_i · F⁻¹ Σ_a γ_αa u_a`, from the
    /// inverse mean deformation gradient `fi` and the nodal displacements `u`.
    pub fn mode_amplitudes(
        &self,
        el: &Hex8,
        fi: &[[f64; 3]; 3],
        u: &[[f64; 3]; 8],
    ) -> [[f64; 3]; 4] {
        let mut qe = [[0.0; 3]; 4];
        for (al, qa) in qe.iter_mut().enumerate() {
            let mut q = [0.0; 3];
            for a in 0..8 {
                let g = el.gam[al][a];
                q[0] += g * u[a][0];
                q[1] += g * u[a][1];
                q[2] += g * u[a][2];
            }
            let qh = mv(fi, &q);
            for i in 0..3 {
                qa[i] = self.e[i][0] * qh[0] + self.e[i][1] * qh[1] + self.e[i][2] * qh[2];
            }
        }
        qe
    }

    /// Strain gradient of the hourglass modes at the natural point `xi`, from the mode amplitudes in the
    /// element axes `qe[α][i] = e_i · q̂_α`: normal strains `δε_ii` (i = 0, 1, 2 = ξ₁, ξ₂, ξ₃ axes) and
    /// engineering twist shears `δγ` in the pairs (0 1), (1 2), (0 2).
    pub fn hourglass_strain(&self, qe: &[[f64; 3]; 4], xi: [f64; 3]) -> ([f64; 3], [f64; 3]) {
        let a = self.a;
        // ∂h_α/∂ξ_i; mode α < 3 has the pair PAIRS[α] and the twist axis α
        let dh = [
            [0.0, xi[2], xi[1]],
            [xi[2], 0.0, xi[0]],
            [xi[1], xi[0], 0.0],
            [xi[1] * xi[2], xi[0] * xi[2], xi[0] * xi[1]],
        ];
        let mut dn = [0.0; 3];
        for (q, d) in qe.iter().zip(dh.iter()) {
            for i in 0..3 {
                dn[i] += q[i] * d[i] / a[i];
            }
        }
        let mut dg = [0.0; 3];
        for m in 0..3 {
            let (j, k) = PAIRS[m];
            dg[shear_slot(m, j)] += qe[m][m] * dh[m][j] / a[j];
            dg[shear_slot(m, k)] += qe[m][m] * dh[m][k] / a[k];
        }
        (dn, dg)
    }
}

/// The pair of axes of the bilinear hourglass mode α (ξ₂ξ₃, ξ₃ξ₁, ξ₁ξ₂); its twist axis is α itself.
const PAIRS: [(usize, usize); 3] = [(1, 2), (2, 0), (0, 1)];

/// Voigt-like shear slot of the axis pair {i, j}: (0 1) → 0, (1 2) → 1, (0 2) → 2.
#[inline]
fn shear_slot(i: usize, j: usize) -> usize {
    match (i.min(j), i.max(j)) {
        (0, 1) => 0,
        (1, 2) => 1,
        _ => 2,
    }
}

/// Fields of one element.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ElementField {
    /// Deformation gradient F (uniform strain, row i = x_i, column j = X_j).
    pub f: [[f64; 3]; 3],
    /// Green–Lagrange strain E = ½(FᵀF − I), tensor components in Voigt order (11, 22, 33, 12, 23, 13).
    pub green_lagrange: [f64; 6],
    /// Cauchy stress σ (Pa), same order.
    pub cauchy: [f64; 6],
    /// Von Mises stress of σ (Pa).
    pub von_mises: f64,
    /// Current axial direction a = F A / |F A|.
    pub axial_dir: [f64; 3],
    /// Axial stretch λ = |F A|.
    pub axial_stretch: f64,
    /// Logarithmic axial strain ln λ.
    pub axial_strain: f64,
    /// Axial Cauchy stress a · σ a (Pa).
    pub axial_stress: f64,
    /// Reference arc length s of the centroid (m).
    pub s: f64,
    /// Wall (corner) logarithmic axial strain of largest magnitude, signed.
    pub wall_axial_strain: f64,
    /// Wall (corner) axial Cauchy stress of largest magnitude, signed (Pa).
    pub wall_axial_stress: f64,
    /// Largest wall (corner) von Mises stress (Pa).
    pub wall_von_mises: f64,
    /// Corner (0..8, order of [`XI`]) of each of the three wall values.
    pub wall_corner: [u8; 3],
}

/// Von Mises stress of a symmetric tensor in Voigt order (11, 22, 33, 12, 23, 13).
#[inline]
pub fn von_mises(s: &[f64; 6]) -> f64 {
    let d = (s[0] - s[1]).powi(2) + (s[1] - s[2]).powi(2) + (s[2] - s[0]).powi(2);
    (0.5 * d + 3.0 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5])).sqrt()
}

/// n · σ n for σ in Voigt order.
#[inline]
fn normal_stress(s: &[f64; 6], n: &[f64; 3]) -> f64 {
    s[0] * n[0] * n[0]
        + s[1] * n[1] * n[1]
        + s[2] * n[2] * n[2]
        + 2.0 * (s[3] * n[0] * n[1] + s[4] * n[1] * n[2] + s[5] * n[0] * n[2])
}

/// Add `c · sym(p ⊗ q)` (i.e. c/2 (p⊗q + q⊗p)) to a Voigt tensor.
#[inline]
fn add_sym(s: &mut [f64; 6], c: f64, p: &[f64; 3], q: &[f64; 3]) {
    s[0] += c * p[0] * q[0];
    s[1] += c * p[1] * q[1];
    s[2] += c * p[2] * q[2];
    s[3] += 0.5 * c * (p[0] * q[1] + p[1] * q[0]);
    s[4] += 0.5 * c * (p[1] * q[2] + p[2] * q[1]);
    s[5] += 0.5 * c * (p[0] * q[2] + p[2] * q[0]);
}

/// Fields of element `el` (reference axes `ax`) at nodal displacements `u` (8×3).
pub fn element_field(
    el: &Hex8,
    ax: &ElementAxes,
    mat: &NeoHooke,
    u: &[[f64; 3]; 8],
) -> Result<ElementField, Hex8Error> {
    let gg = &el.gg;
    let mut f = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for a in 0..8 {
        for i in 0..3 {
            for k in 0..3 {
                f[i][k] += u[a][i] * gg[a][k];
            }
        }
    }
    let detf = det3(&f);
    let sig = mat.cauchy(&f).ok_or(Hex8Error::Inverted)?;
    // E = ½(FᵀF − I), from the displacement gradient H = F − I without cancellation: ½(H + Hᵀ + HᵀH)
    let mut gl = [0.0; 6];
    for (v, &(k, l)) in super::material::VOIGT.iter().enumerate() {
        let mut hth = 0.0;
        for i in 0..3 {
            let hik = f[i][k] - if i == k { 1.0 } else { 0.0 };
            let hil = f[i][l] - if i == l { 1.0 } else { 0.0 };
            hth += hik * hil;
        }
        let hkl = f[k][l] - if k == l { 1.0 } else { 0.0 };
        let hlk = f[l][k] - if k == l { 1.0 } else { 0.0 };
        gl[v] = 0.5 * (hkl + hlk + hth);
    }
    // current axes a_i = F e_i / |F e_i|
    let mut cur = [[0.0; 3]; 3];
    let mut stretch = [0.0; 3];
    for i in 0..3 {
        let fe = mv(&f, &ax.e[i]);
        let l = (fe[0] * fe[0] + fe[1] * fe[1] + fe[2] * fe[2]).sqrt();
        stretch[i] = l;
        cur[i] = [fe[0] / l, fe[1] / l, fe[2] / l];
    }
    let lam = stretch[2];
    let axial_strain = lam.ln();
    let axial_stress = normal_stress(&sig, &cur[2]);
    let vm = von_mises(&sig);
    // hourglass amplitudes in the element axes
    let fi = inv3(&f, detf);
    let qe = ax.mode_amplitudes(el, &fi, u);
    let (e_mod, g_mod) = (mat.e, mat.mu);
    let mut wall = (0.0f64, 0.0f64, 0.0f64);
    let mut corner = [0u8; 3];
    for (c, xi) in XI.iter().enumerate() {
        let (dn, dg) = ax.hourglass_strain(&qe, *xi);
        let mut sc = sig;
        for i in 0..3 {
            add_sym(&mut sc, e_mod * dn[i], &cur[i], &cur[i]);
        }
        add_sym(&mut sc, 2.0 * g_mod * dg[0], &cur[0], &cur[1]);
        add_sym(&mut sc, 2.0 * g_mod * dg[1], &cur[1], &cur[2]);
        add_sym(&mut sc, 2.0 * g_mod * dg[2], &cur[0], &cur[2]);
        let eps = axial_strain + dn[2].ln_1p();
        let sax = normal_stress(&sc, &cur[2]);
        let vmc = von_mises(&sc);
        if c == 0 || eps.abs() > wall.0.abs() {
            wall.0 = eps;
            corner[0] = c as u8;
        }
        if c == 0 || sax.abs() > wall.1.abs() {
            wall.1 = sax;
            corner[1] = c as u8;
        }
        if c == 0 || vmc > wall.2 {
            wall.2 = vmc;
            corner[2] = c as u8;
        }
    }
    Ok(ElementField {
        f,
        green_lagrange: gl,
        cauchy: sig,
        von_mises: vm,
        axial_dir: cur[2],
        axial_stretch: lam,
        axial_strain,
        axial_stress,
        s: ax.s_centre,
        wall_axial_strain: wall.0,
        wall_axial_stress: wall.1,
        wall_von_mises: wall.2,
        wall_corner: corner,
    })
}

#[inline]
fn mv(a: &[[f64; 3]; 3], x: &[f64; 3]) -> [f64; 3] {
    [
        a[0][0] * x[0] + a[0][1] * x[1] + a[0][2] * x[2],
        a[1][0] * x[0] + a[1][1] * x[1] + a[1][2] * x[2],
        a[2][0] * x[0] + a[2][1] * x[1] + a[2][2] * x[2],
    ]
}

/// The wall's extreme values over all corners of all elements. Axial strain and stress: largest magnitude,
/// sign kept (negative = compression); von Mises: largest. `s_*` = reference arc length from the base (m),
/// `elem_*` = element index.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FieldExtremes {
    /// Logarithmic axial strain of largest magnitude (signed).
    pub max_axial_strain: f64,
    /// Where along the pole (reference arc length from the base, m).
    pub s_axial_strain: f64,
    /// In which element.
    pub elem_axial_strain: usize,
    /// Axial Cauchy stress of largest magnitude (signed, Pa).
    pub max_axial_stress: f64,
    /// Where along the pole (reference arc length from the base, m).
    pub s_axial_stress: f64,
    /// In which element.
    pub elem_axial_stress: usize,
    /// Largest von Mises stress (Pa).
    pub max_von_mises: f64,
    /// Where along the pole (reference arc length from the base, m).
    pub s_von_mises: f64,
    /// In which element.
    pub elem_von_mises: usize,
}

/// Field evaluator of one [`SolidModel`]: the element axes (computed once) and the per-element fields of
/// the last evaluation.
#[derive(Clone, Debug)]
pub struct SolidFields {
    /// Reference axes per element.
    pub axes: Vec<ElementAxes>,
    /// Fields per element from the last [`SolidFields::evaluate`].
    pub cells: Vec<ElementField>,
    /// Length (m) next to each tied end face whose elements (by centroid) are left out of the
    /// [`FieldExtremes`] (their fields are still computed and exported). Default 5 R, see the module doc.
    pub end_zone: f64,
    /// Pole length L (m).
    length: f64,
}

impl SolidFields {
    /// Set up for model `m` (allocates the per-element records once).
    pub fn new(m: &SolidModel) -> Self {
        let axes = m
            .mesh
            .elems
            .iter()
            .map(|nodes| {
                let mut xx = [[0.0; 3]; 8];
                for a in 0..8 {
                    xx[a] = m.mesh.nodes[nodes[a]];
                }
                let mut ax = ElementAxes::new(&xx);
                if m.mesh.params.profile.pre_bend != 0.0 {
                    // The pre-bent tube: arc length of the node's section, not its x.
                    for (s, &a) in ax.s_node.iter_mut().zip(nodes) {
                        *s = m.mesh.section_s[a / m.mesh.per_section];
                    }
                    ax.s_centre = ax.s_node.iter().sum::<f64>() / 8.0;
                }
                ax
            })
            .collect();
        SolidFields {
            axes,
            cells: vec![ElementField::default(); m.elems.len()],
            end_zone: 5.0 * m.mesh.params.r_out,
            length: m.mesh.params.length,
        }
    }

    /// Evaluate every element at the unknowns `u` of `m` into [`SolidFields::cells`] and return the wall's
    /// extremes over the elements outside the end zones. No heap allocation.
    pub fn evaluate(&mut self, m: &SolidModel, u: &[f64]) -> Result<FieldExtremes, Hex8Error> {
        let mut ex = FieldExtremes::default();
        let (lo, hi) = (self.end_zone, self.length - self.end_zone);
        let mut first = true;
        let mut x = [[0.0; 3]; 8];
        for (e, ((el, ax), cell)) in m
            .elems
            .iter()
            .zip(&self.axes)
            .zip(self.cells.iter_mut())
            .enumerate()
        {
            for a in 0..8 {
                x[a] = m.displacement(u, el.nodes[a]);
            }
            let fe = element_field(el, ax, &m.mats[e], &x)?;
            *cell = fe;
            if ax.s_centre < lo || ax.s_centre > hi {
                continue;
            }
            if first || fe.wall_axial_strain.abs() > ex.max_axial_strain.abs() {
                ex.max_axial_strain = fe.wall_axial_strain;
                ex.s_axial_strain = ax.s_node[fe.wall_corner[0] as usize];
                ex.elem_axial_strain = e;
            }
            if first || fe.wall_axial_stress.abs() > ex.max_axial_stress.abs() {
                ex.max_axial_stress = fe.wall_axial_stress;
                ex.s_axial_stress = ax.s_node[fe.wall_corner[1] as usize];
                ex.elem_axial_stress = e;
            }
            if first || fe.wall_von_mises > ex.max_von_mises {
                ex.max_von_mises = fe.wall_von_mises;
                ex.s_von_mises = ax.s_node[fe.wall_corner[2] as usize];
                ex.elem_von_mises = e;
            }
            first = false;
        }
        Ok(ex)
    }
}
