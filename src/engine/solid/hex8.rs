//! The 8-node hexahedron with one-point (uniform-strain) integration and **physical, objective hourglass
//! stabilisation**, total-Lagrangian, Neo-Hookean (Eq. 2) — the C3D8R of the paper made locking-free *and*
//! hourglass-free by giving each hourglass mode the stiffness of the bending it represents.
//!
//! # Formulation
//! * **Uniform strain** (Flanagan & Belytschko 1981, "A uniform strain hexahedron and quadrilateral with
//!   orthogonal hourglass control", IJNME 17): the deformation gradient is the volume average
//!   `F = Σ_a x_a ⊗ ḡ_a`, `ḡ_a = (1/V) ∫_V ∇_X N_a dV` (reference configuration, computed once with 2×2×2
//!   Gauss, exact for a trilinear map). Internal force `f_a = V P(F) ḡ_a` (P = F S). Because
//!   `Σ_e V_e ḡ_a` is the exact `∫ ∇N_a`, the patch test holds for *any* hexahedron shape. One point cannot
//!   shear-lock: the parasitic shear of an element in bending vanishes at the centre.
//! * **Hourglass vectors** `γ_αa = (h_αa − (h_α·X_i) ḡ_ia)/8`, `h_α ∈ {ξ₂ξ₃, ξ₃ξ₁, ξ₁ξ₂, ξ₁ξ₂ξ₃}` at the nodes:
//!   orthogonal to every linear field, so `q_α = Σ_a γ_αa x_a` (3-vector per mode) is zero for any
//!   homogeneous deformation (patch test unaffected) and for rigid motion.
//! * **Objective, physical stiffness of the modes.** The hourglass vector is pulled back with the mean
//!   deformation, `q̂_α = F⁻¹ q_α` (invariant under x → Rx + c), and the artificial energy is
//!   `W_hg = ½ Σ_α q̂_αᵀ K_α q̂_α`, `K_α = Σ_i k_iα e_i e_iᵀ` in the element's reference axes e_i (normalised
//!   columns of ∂X/∂ξ at the centre, half-lengths a_i). k_iα is the *exact* energy of the mode in a
//!   rectangular element with the parasitic shear dropped (the incompatible-mode value, cf. Belytschko &
//!   Bindeman 1993, "Assumed strain stabilization of the eight node hexahedral element", CMAME 105):
//!   for the bilinear mode ξ_jξ_k, `k_iα = E V/(3a_i²)` if i ∈ {j, k} (in-element bending),
//!   `k_iα = G V/3 (1/a_j² + 1/a_k²)` otherwise (twist); for ξ₁ξ₂ξ₃, `k_i = E V/(9 a_i²)` (its shears are
//!   parasitic as well and are dropped).
//!   So an element in bending has exactly the beam energy E∫ε² — no shear locking, no volumetric locking,
//!   no zero-energy mode, and no tuning coefficient. The tube's wall bending (ovalisation) with one element
//!   through the wall is carried with its physical stiffness too.
//! * **Consistent tangent** of both parts (Hessian, symmetric). With `w_αa = γ_αa − ḡ_a·q̂_α`,
//!   `p_α = F⁻ᵀ K_α q̂_α`, `s_a = F⁻ᵀ ḡ_a`, `A_α = F⁻ᵀ K_α F⁻¹`:
//!   `f^hg_a = Σ_α w_αa p_α`,
//!   `K^hg_ab = Σ_α w_αa w_αb A_α − f^hg_b ⊗ s_a − s_b ⊗ f^hg_a`.
//!   Material part `V Bᵀ ℂ B` (B = the 6×24 TL strain–displacement matrix with F) plus geometric
//!   `V (ḡ_a·S ḡ_b) I₃`. Checked against central finite differences in `tests/solid_element.rs`.
//! * **Mass**: consistent `M_ab = ∫ ρ N_a N_b dV` (3×3×3 Gauss, exact) or its row sum (lumped), ×I₃.
//!
//! # Why this element (numbers from `tests/solid_tube.rs` and `benches/solid.rs`)
//! The pole is a thin tube (t/R = 0.12) in bending. Full 2×2×2 integration of the trilinear hex locks: the
//! interpolated axial displacement leaves a parasitic shear γ = κ(z_mid − z) in each element, whose energy
//! relative to the bending energy is ≈ G c²/(6 E R²) for an axial element length c (estimate, not measured
//! here) — 40 % too stiff at c = 50 mm, still 1.6 % at c = 10 mm (420 elements along the pole). EAS / incompatible modes
//! (Simo & Rifai 1990, "A class of mixed assumed strain methods and the method of incompatible modes";
//! Simo & Armero 1992) remove that but cost 8 Gauss points plus a condensed 9×9 (or larger) block and an
//! element history per Newton iteration (≈ 10× the work of one point). A 20-node hex is accurate but
//! roughly triples the unknowns per cross-section, and the factorisation of this quasi-one-dimensional mesh grows
//! with the cube of the unknowns per section. The one-point element with physical hourglass stiffness costs
//! one constitutive evaluation per element and gives a rectangular element in pure bending its exact energy
//! (the tube under a small tip moment: θ −0.11 %, the rest being the clamp face's boundary layer).
//! Measured at the default mesh (24 × 1 × 60, half model, 4369 unknowns): cantilever tip −0.15 % from Euler–Bernoulli + Timoshenko, flex
//! test −0.11 % from the beam's, hourglass energy 0.80 % of the strain energy (it is the energy of the strain
//! gradient inside each element, ≈ (2π/n_circ)²/12 + t²/(12 R²)), ≈ 10 ms per Newton iteration.
//!
//! Element dofs (24): `[u₀, v₀, w₀, u₁, …, w₇]`, displacements of the 8 nodes in the node order
//! (ξ signs) `0 (−−−), 1 (+−−), 2 (++−), 3 (−+−), 4 (−−+), 5 (+−+), 6 (+++), 7 (−++)`.

use super::material::{det3, inv3, NeoHooke};

/// Natural coordinates of the nodes.
pub const XI: [[f64; 3]; 8] = [
    [-1.0, -1.0, -1.0],
    [1.0, -1.0, -1.0],
    [1.0, 1.0, -1.0],
    [-1.0, 1.0, -1.0],
    [-1.0, -1.0, 1.0],
    [1.0, -1.0, 1.0],
    [1.0, 1.0, 1.0],
    [-1.0, 1.0, 1.0],
];

/// Trilinear shape functions and their ξ-derivatives at `xi`.
fn shape(xi: [f64; 3]) -> ([f64; 8], [[f64; 3]; 8]) {
    let mut n = [0.0; 8];
    let mut dn = [[0.0; 3]; 8];
    for a in 0..8 {
        let s = XI[a];
        let f = [
            0.5 * (1.0 + s[0] * xi[0]),
            0.5 * (1.0 + s[1] * xi[1]),
            0.5 * (1.0 + s[2] * xi[2]),
        ];
        n[a] = f[0] * f[1] * f[2];
        dn[a] = [
            0.5 * s[0] * f[1] * f[2],
            0.5 * s[1] * f[0] * f[2],
            0.5 * s[2] * f[0] * f[1],
        ];
    }
    (n, dn)
}

/// Jacobian ∂X/∂ξ (row i = X_i, column j = ξ_j).
fn jacobian(xx: &[[f64; 3]; 8], dn: &[[f64; 3]; 8]) -> [[f64; 3]; 3] {
    let mut jj = [[0.0; 3]; 3];
    for a in 0..8 {
        for i in 0..3 {
            for j in 0..3 {
                jj[i][j] += xx[a][i] * dn[a][j];
            }
        }
    }
    jj
}

/// Error of the element set-up or evaluation.
#[derive(Clone, Debug, PartialEq)]
pub enum Hex8Error {
    /// The reference element is inverted or degenerate (det ∂X/∂ξ ≤ 0 at a Gauss point).
    BadReference,
    /// det F ≤ 0 in the current configuration.
    Inverted,
}

/// One hexahedron: the reference quantities computed once.
#[derive(Clone, Debug)]
pub struct Hex8 {
    /// Global node indices.
    pub nodes: [usize; 8],
    /// Reference volume V.
    pub vol: f64,
    /// Mean reference gradients ḡ_a (8×3).
    pub gg: [[f64; 3]; 8],
    /// Hourglass vectors γ_αa (4×8).
    pub gam: [[f64; 8]; 4],
    /// Hourglass stiffness K_α in reference global axes (4 × 3×3).
    pub kh: [[[f64; 3]; 3]; 4],
    /// Consistent scalar mass M_ab = ∫ρ N_a N_b dV (8×8).
    pub mm: [[f64; 8]; 8],
}

/// Result of one element evaluation.
#[derive(Clone, Debug)]
pub struct Hex8Eval {
    /// Internal force (24).
    pub ff: [f64; 24],
    /// Tangent (24×24, row-major).
    pub kk: [f64; 576],
    /// Strain energy V Ψ(F).
    pub w_strain: f64,
    /// Artificial (hourglass) energy.
    pub w_hg: f64,
}

impl Default for Hex8Eval {
    fn default() -> Self {
        Hex8Eval {
            ff: [0.0; 24],
            kk: [0.0; 576],
            w_strain: 0.0,
            w_hg: 0.0,
        }
    }
}

impl Hex8 {
    /// Set up from the global node indices and the reference coordinates of the 8 nodes.
    pub fn new(nodes: [usize; 8], xx: &[[f64; 3]; 8], mat: &NeoHooke) -> Result<Self, Hex8Error> {
        let g = 1.0 / 3f64.sqrt();
        let mut vol = 0.0;
        let mut gsum = [[0.0; 3]; 8];
        for gp in XI.iter() {
            let xi = [g * gp[0], g * gp[1], g * gp[2]];
            let (_, dn) = shape(xi);
            let jj = jacobian(xx, &dn);
            let det = det3(&jj);
            if det.is_nan() || det <= 0.0 {
                return Err(Hex8Error::BadReference);
            }
            let ji = inv3(&jj, det);
            vol += det;
            for a in 0..8 {
                // ∇_X N = J⁻ᵀ ∇_ξ N ; times det J
                for i in 0..3 {
                    let mut s = 0.0;
                    for j in 0..3 {
                        s += ji[j][i] * dn[a][j];
                    }
                    gsum[a][i] += s * det;
                }
            }
        }
        let mut gg = [[0.0; 3]; 8];
        for a in 0..8 {
            for i in 0..3 {
                gg[a][i] = gsum[a][i] / vol;
            }
        }
        // hourglass base vectors at the nodes
        let mut hh = [[0.0; 8]; 4];
        for a in 0..8 {
            let s = XI[a];
            hh[0][a] = s[1] * s[2];
            hh[1][a] = s[2] * s[0];
            hh[2][a] = s[0] * s[1];
            hh[3][a] = s[0] * s[1] * s[2];
        }
        let mut gam = [[0.0; 8]; 4];
        for al in 0..4 {
            let mut hx = [0.0; 3];
            for a in 0..8 {
                for i in 0..3 {
                    hx[i] += hh[al][a] * xx[a][i];
                }
            }
            for a in 0..8 {
                let proj = hx[0] * gg[a][0] + hx[1] * gg[a][1] + hx[2] * gg[a][2];
                gam[al][a] = (hh[al][a] - proj) / 8.0;
            }
        }
        // element axes and half-lengths from ∂X/∂ξ at the centre
        let (_, dn0) = shape([0.0; 3]);
        let j0 = jacobian(xx, &dn0);
        let mut ax = [[0.0; 3]; 3];
        let mut half = [0.0; 3];
        for j in 0..3 {
            let c = [j0[0][j], j0[1][j], j0[2][j]];
            let l = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
            half[j] = l;
            ax[j] = [c[0] / l, c[1] / l, c[2] / l];
        }
        let e = mat.e;
        let gm = mat.mu;
        let mut kh = [[[0.0; 3]; 3]; 4];
        let pairs = [(1usize, 2usize), (2, 0), (0, 1)];
        for al in 0..4 {
            for i in 0..3 {
                let k = if al < 3 {
                    let (j, k) = pairs[al];
                    if i == j || i == k {
                        e * vol / (3.0 * half[i] * half[i])
                    } else {
                        gm * vol / 3.0 * (1.0 / (half[j] * half[j]) + 1.0 / (half[k] * half[k]))
                    }
                } else {
                    // normal-strain part only: the shears γ_ij ∝ ξ_iξ_k of this mode are the parasitic
                    // ones of an element in bending whose curvature varies along it (measured: keeping
                    // them stiffens the default-mesh cantilever by 0.6 %)
                    e * vol / (9.0 * half[i] * half[i])
                };
                for r in 0..3 {
                    for c in 0..3 {
                        kh[al][r][c] += k * ax[i][r] * ax[i][c];
                    }
                }
            }
        }
        // consistent mass, 3×3×3 Gauss
        let gp3 = [-(0.6f64).sqrt(), 0.0, (0.6f64).sqrt()];
        let w3 = [5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0];
        let mut mm = [[0.0; 8]; 8];
        for p in 0..3 {
            for q in 0..3 {
                for r in 0..3 {
                    let (n, dn) = shape([gp3[p], gp3[q], gp3[r]]);
                    let det = det3(&jacobian(xx, &dn));
                    let w = w3[p] * w3[q] * w3[r] * det * mat.rho;
                    for a in 0..8 {
                        for b in 0..8 {
                            mm[a][b] += w * n[a] * n[b];
                        }
                    }
                }
            }
        }
        Ok(Hex8 {
            nodes,
            vol,
            gg,
            gam,
            kh,
            mm,
        })
    }

    /// Lumped (row-sum) nodal masses.
    pub fn lumped_mass(&self) -> [f64; 8] {
        let mut m = [0.0; 8];
        for a in 0..8 {
            m[a] = self.mm[a].iter().sum();
        }
        m
    }

    /// Internal force, tangent and energies at nodal **displacements** `x` (8×3, current minus reference
    /// position: F = I + Σ u_a ⊗ ḡ_a and q_α = Σ γ_αa u_a lose no digits to the pole's 4 m coordinates).
    /// `out` is overwritten. With `tangent = false` only the force and energies are computed.
    pub fn eval(
        &self,
        x: &[[f64; 3]; 8],
        mat: &NeoHooke,
        tangent: bool,
        out: &mut Hex8Eval,
    ) -> Result<(), Hex8Error> {
        let gg = &self.gg;
        let v = self.vol;
        // F = I + Σ u_a ⊗ ḡ_a
        let mut ff = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        for a in 0..8 {
            for i in 0..3 {
                for k in 0..3 {
                    ff[i][k] += x[a][i] * gg[a][k];
                }
            }
        }
        let detf = det3(&ff);
        if detf.is_nan() || detf <= 0.0 {
            return Err(Hex8Error::Inverted);
        }
        let mut cc = [[0.0; 3]; 3];
        for k in 0..3 {
            for l in 0..3 {
                cc[k][l] = ff[0][k] * ff[0][l] + ff[1][k] * ff[1][l] + ff[2][k] * ff[2][l];
            }
        }
        let resp = mat.response(&cc).ok_or(Hex8Error::Inverted)?;
        let s = &resp.ss;
        let sm = [[s[0], s[3], s[5]], [s[3], s[1], s[4]], [s[5], s[4], s[2]]];
        // P = F S
        let mut pp = [[0.0; 3]; 3];
        for i in 0..3 {
            for l in 0..3 {
                pp[i][l] = ff[i][0] * sm[0][l] + ff[i][1] * sm[1][l] + ff[i][2] * sm[2][l];
            }
        }
        for a in 0..8 {
            for i in 0..3 {
                out.ff[3 * a + i] =
                    v * (pp[i][0] * gg[a][0] + pp[i][1] * gg[a][1] + pp[i][2] * gg[a][2]);
            }
        }
        out.w_strain = v * resp.psi;

        // hourglass
        let fi = inv3(&ff, detf);
        let mut ww = [[0.0; 8]; 4]; // w_αa
        let mut fh = [[0.0; 3]; 8]; // hourglass nodal forces
        let mut w_hg = 0.0;
        for al in 0..4 {
            let mut q = [0.0; 3];
            for a in 0..8 {
                let g = self.gam[al][a];
                q[0] += g * x[a][0];
                q[1] += g * x[a][1];
                q[2] += g * x[a][2];
            }
            let qa = mv(&fi, &q);
            let kq = mv(&self.kh[al], &qa);
            w_hg += 0.5 * (qa[0] * kq[0] + qa[1] * kq[1] + qa[2] * kq[2]);
            let p = mtv(&fi, &kq);
            for a in 0..8 {
                let w = self.gam[al][a] - (gg[a][0] * qa[0] + gg[a][1] * qa[1] + gg[a][2] * qa[2]);
                ww[al][a] = w;
                for i in 0..3 {
                    fh[a][i] += w * p[i];
                }
            }
        }
        for a in 0..8 {
            for i in 0..3 {
                out.ff[3 * a + i] += fh[a][i];
            }
        }
        out.w_hg = w_hg;
        if !tangent {
            return Ok(());
        }

        // material tangent V Bᵀ ℂ B (B: 6×24)
        let mut bb = [[0.0; 24]; 6];
        for b in 0..8 {
            let g = gg[b];
            for i in 0..3 {
                let c = 3 * b + i;
                bb[0][c] = ff[i][0] * g[0];
                bb[1][c] = ff[i][1] * g[1];
                bb[2][c] = ff[i][2] * g[2];
                bb[3][c] = ff[i][0] * g[1] + ff[i][1] * g[0];
                bb[4][c] = ff[i][1] * g[2] + ff[i][2] * g[1];
                bb[5][c] = ff[i][0] * g[2] + ff[i][2] * g[0];
            }
        }
        let mut db = [[0.0; 24]; 6];
        for r in 0..6 {
            for c in 0..24 {
                let mut t = 0.0;
                for k in 0..6 {
                    t += resp.dd[r][k] * bb[k][c];
                }
                db[r][c] = v * t;
            }
        }
        let kk = &mut out.kk;
        for r in 0..24 {
            for c in r..24 {
                let mut t = 0.0;
                for k in 0..6 {
                    t += bb[k][r] * db[k][c];
                }
                kk[r * 24 + c] = t;
            }
        }
        // geometric: V ḡ_a·S ḡ_b on the diagonal of each 3×3 block
        let mut sg = [[0.0; 3]; 8];
        for a in 0..8 {
            sg[a] = mv(&sm, &gg[a]);
        }
        // hourglass: A_α = F⁻ᵀ K_α F⁻¹, spatial gradients s_a = F⁻ᵀ ḡ_a
        let mut aa = [[[0.0; 3]; 3]; 4];
        for al in 0..4 {
            let kf = mm3(&self.kh[al], &fi);
            aa[al] = mtm(&fi, &kf);
        }
        let mut sp = [[0.0; 3]; 8];
        for a in 0..8 {
            sp[a] = mtv(&fi, &gg[a]);
        }
        for a in 0..8 {
            for b in a..8 {
                let geo = v * (gg[a][0] * sg[b][0] + gg[a][1] * sg[b][1] + gg[a][2] * sg[b][2]);
                let mut blk = [[0.0; 3]; 3];
                for al in 0..4 {
                    let w2 = ww[al][a] * ww[al][b];
                    for i in 0..3 {
                        for j in 0..3 {
                            blk[i][j] += w2 * aa[al][i][j];
                        }
                    }
                }
                for i in 0..3 {
                    for j in 0..3 {
                        blk[i][j] -= fh[b][i] * sp[a][j] + sp[b][i] * fh[a][j];
                    }
                    blk[i][i] += geo;
                }
                for i in 0..3 {
                    let r = 3 * a + i;
                    let j0 = if a == b { i } else { 0 };
                    for j in j0..3 {
                        kk[r * 24 + 3 * b + j] += blk[i][j];
                    }
                }
            }
        }
        // mirror the upper triangle
        for r in 0..24 {
            for c in 0..r {
                kk[r * 24 + c] = kk[c * 24 + r];
            }
        }
        Ok(())
    }
}

#[inline]
fn mv(a: &[[f64; 3]; 3], x: &[f64; 3]) -> [f64; 3] {
    [
        a[0][0] * x[0] + a[0][1] * x[1] + a[0][2] * x[2],
        a[1][0] * x[0] + a[1][1] * x[1] + a[1][2] * x[2],
        a[2][0] * x[0] + a[2][1] * x[1] + a[2][2] * x[2],
    ]
}

#[inline]
fn mtv(a: &[[f64; 3]; 3], x: &[f64; 3]) -> [f64; 3] {
    [
        a[0][0] * x[0] + a[1][0] * x[1] + a[2][0] * x[2],
        a[0][1] * x[0] + a[1][1] * x[1] + a[2][1] * x[2],
        a[0][2] * x[0] + a[1][2] * x[1] + a[2][2] * x[2],
    ]
}

#[inline]
fn mm3(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    c
}

/// aᵀ b
#[inline]
fn mtm(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = a[0][i] * b[0][j] + a[1][i] * b[1][j] + a[2][i] * b[2][j];
        }
    }
    c
}
