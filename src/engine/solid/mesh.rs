//! Structured hexahedral mesh of the hollow pole (Fig. 5): length L along global x, outer radius R, wall t,
//! `n_circ` elements around the circumference, `n_wall` through the wall, `n_axial` along the axis.
//! The section lies in the y–z plane; the vault plane is x–y (bending about z).
//!
//! * **Half model** (`half = true`, the default): the tube is cut by its symmetry plane z = 0, which is the
//!   vault plane; only z ≥ 0 is meshed (n_circ/2 elements around), the nodes on z = 0 get u_z = 0, and the
//!   assembly multiplies every element contribution by 2. This is exact for motion in the plane of the vault
//!   and halves the unknowns per cross-section, which cuts the factorisation (∝ unknowns per section³) by ≈ 6×.
//! * **Exact section** (`exact_section = true`, the default): the straight-sided elements make the section a
//!   ring of two regular n_circ-gons. Their circumradii ρ_o, ρ_i are chosen so that the polygonal ring has
//!   exactly the area A = π(R² − r²) and second moment I = π/4 (R⁴ − r⁴) of the circular tube (regular polygon
//!   of circumradius ρ: area n/2 ρ² sin φ, I = n ρ⁴ sin φ (2 + cos φ)/24, φ = 2π/n, isotropic). Mass and
//!   bending stiffness then do not carry the O((π/n)²) faceting error; without it n_circ = 16 loses ≈ 1.3 % of I.
//!
//! * **Profile** ([`TubeProfile`], the beam pole's law in `vault/profile.rs`): at the
//!   axial fraction u = X/L of a node ring the outer radius is R (1 + (r_tip − 1) u) and the wall
//!   t (1 + (t_tip − 1) u), each ring with its own exact-section polygon radii; each element gets the
//!   modulus multiplier m(u) of the raised-cosine stiffness bump at its axial centre (the mean u of its
//!   nodes), which [`super::SolidModel`] applies to E, μ and κ (density unchanged). A uniform profile builds
//!   exactly the uniform tube (every factor is 1 exactly).
//! * **Pre-bend** (`profile.pre_bend` = sag σ, the beam pole's centre line): the stress-free reference axis
//!   is the half sine P(ξ) = (ξ c, σ sin πξ), ξ = X/L the (graded) station fraction, with the chord c
//!   chosen so that the axis is L long (arc length of a 2048-segment polyline; the beam's 20–40 element
//!   polyline gives the same chord to ≈ 0.03 mm). Each node ring lies in the plane normal to the axis at its
//!   station (its in-plane offset along the normal n = (−t_y, t_x), t the unit tangent), so the elements
//!   are straight-sided pieces of the curved tube and the unloaded pole is stress-free. The top reference
//!   node sits at P(1) = (c, 0). The profile's u is the station fraction ξ (the beam's convention).
//!
//! Node numbering: `node(ia, ic, iw) = (ia · n_cn + ic) · (n_wall + 1) + iw`, cross-section by cross-section.
//! Element local axes: ξ₁ radial (iw), ξ₂ circumferential (ic, angle φ from +y towards +z), ξ₃ axial (ia).

use super::ProfileTable;
use std::f64::consts::PI;

/// Mesh parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TubeMeshParams {
    /// Length L (m).
    pub length: f64,
    /// Outer radius R (m).
    pub r_out: f64,
    /// Wall thickness t (m).
    pub wall: f64,
    /// Elements around the full circumference (even when `half`).
    pub n_circ: usize,
    /// Elements through the wall.
    pub n_wall: usize,
    /// Elements along the axis.
    pub n_axial: usize,
    /// Half model with the symmetry plane z = 0.
    pub half: bool,
    /// Polygon radii with the exact area and second moment of the circular tube.
    pub exact_section: bool,
    /// Axial grading c ∈ [0, 1): section k at x = L (s − c sin(2πs)/(2π)), s = k/n_axial, i.e. elements
    /// (1 − c)× the mean length at both ends and (1 + c)× at mid-span, to resolve the boundary layer of the
    /// rigid end ties (they block the Poisson contraction of the end face over a length ≈ R).
    pub grading: f64,
    /// The profile along the pole (uniform: [`TubeProfile::UNIFORM`]).
    pub profile: TubeProfile,
}

/// The profile of the tube along its length (the beam pole's law, `vault/profile.rs`; u = X/L from the base).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TubeProfile {
    /// Outer radius at the tip / at the base (linear taper).
    pub radius_tip_ratio: f64,
    /// Wall thickness at the tip / at the base (linear taper).
    pub wall_tip_ratio: f64,
    /// Stiffness bump amplitude A: modulus multiplier m(u) = 1 + A (1 + cos(2π (u − u_c)/w))/2 for
    /// |u − u_c| < w/2, else 1.
    pub bump: f64,
    /// Bump width w (fraction of the length).
    pub bump_width: f64,
    /// Bump centre u_c (fraction of the length).
    pub bump_center: f64,
    /// Pre-bend: signed sag (m) along the local +y axis of a half-sine axis (module header); 0: straight.
    pub pre_bend: f64,
    /// A profile table (`pole.profile = table`): radius, wall and modulus ratios along u, replacing the
    /// linear taper and the bump (which must then be neutral); `None`: the standard profile.
    pub table: Option<ProfileTable>,
}

impl TubeProfile {
    /// The uniform tube.
    pub const UNIFORM: TubeProfile = TubeProfile {
        radius_tip_ratio: 1.0,
        wall_tip_ratio: 1.0,
        bump: 0.0,
        bump_width: 0.3,
        bump_center: 0.5,
        pre_bend: 0.0,
        table: None,
    };

    /// Outer radius at u of a tube with base radius `r` (the beam's `section_at` arithmetic).
    #[inline]
    pub fn radius_at(&self, r: f64, u: f64) -> f64 {
        if let Some(t) = &self.table {
            return r * t.at(u)[0];
        }
        r * (1.0 + (self.radius_tip_ratio - 1.0) * u)
    }

    /// Wall thickness at u of a tube with base wall `t`.
    #[inline]
    pub fn wall_at(&self, t: f64, u: f64) -> f64 {
        if let Some(table) = &self.table {
            return t * table.at(u)[1];
        }
        t * (1.0 + (self.wall_tip_ratio - 1.0) * u)
    }

    /// The modulus multiplier m(u) (the beam's `stiffness_multiplier` arithmetic).
    pub fn stiffness_multiplier(&self, u: f64) -> f64 {
        if let Some(t) = &self.table {
            return t.at(u)[2];
        }
        let a = self.bump;
        if a == 0.0 {
            return 1.0;
        }
        let d = (u - self.bump_center) / self.bump_width;
        if d.abs() >= 0.5 {
            1.0
        } else {
            1.0 + a * 0.5 * (1.0 + (2.0 * PI * d).cos())
        }
    }
}

impl TubeMeshParams {
    /// The paper's pole (Table 2) at the default mesh 24 × 1 × 60, graded 0.8 (half model: 12 elements
    /// around, 720 elements, 4369 unknowns). Chosen by the convergence table of `tests/solid_tube.rs`
    /// (cantilever tip vs EB + Timoshenko / hourglass share of the energy): n_circ 16: −0.22 % / 1.6 %,
    /// 24: −0.15 % / 0.80 %, 32: −0.13 % / 0.53 %; n_axial 30: −0.26 %, 60: −0.15 %, 120: −0.11 %;
    /// 2 elements through the wall change it by 0.01 % at 2.6× the cost; ungraded −0.38 %. 24 is the
    /// coarsest n_circ with the hourglass energy under 1 % of the strain energy, at ≈ 10 ms per Newton
    /// iteration (`benches/solid.rs`).
    pub fn paper() -> Self {
        TubeMeshParams {
            length: 4.2,
            r_out: 0.021,
            wall: 0.0025,
            n_circ: 24,
            n_wall: 1,
            n_axial: 60,
            half: true,
            exact_section: true,
            grading: 0.8,
            profile: TubeProfile::UNIFORM,
        }
    }
}

impl TubeMeshParams {
    /// Chord length of the (pre-bent) axis: c with the half sine (ξ c, σ sin πξ) L long (L when straight).
    pub fn chord(&self) -> f64 {
        let (l, sag) = (self.length, self.profile.pre_bend);
        if sag == 0.0 {
            return l;
        }
        const N: usize = 2048;
        let w = |x: f64| sag * (PI * x).sin();
        let length = |c: f64| {
            (0..N)
                .map(|k| {
                    let (a, b) = (k as f64 / N as f64, (k + 1) as f64 / N as f64);
                    (c * (b - a)).hypot(w(b) - w(a))
                })
                .sum::<f64>()
        };
        let mut c = l;
        for _ in 0..30 {
            c *= l / length(c);
        }
        c
    }

    /// Reference position of the top reference node (the axis end): (L, 0) straight, (c, 0) pre-bent.
    pub fn tip_reference(&self) -> [f64; 2] {
        [self.chord(), 0.0]
    }
}

/// The axis point and unit tangent at the station fraction u of a tube with chord `chord`.
fn axis_at(p: &TubeMeshParams, chord: f64, u: f64) -> ([f64; 2], [f64; 2]) {
    let sag = p.profile.pre_bend;
    let t = [chord, sag * PI * (PI * u).cos()];
    let n = t[0].hypot(t[1]);
    ([u * chord, sag * (PI * u).sin()], [t[0] / n, t[1] / n])
}

/// The mesh.
#[derive(Clone, Debug)]
pub struct TubeMesh {
    /// The parameters it was made from.
    pub params: TubeMeshParams,
    /// Reference coordinates (m).
    pub nodes: Vec<[f64; 3]>,
    /// Hexahedra (node order of [`super::hex8`]).
    pub elems: Vec<[usize; 8]>,
    /// Nodes per cross-section.
    pub per_section: usize,
    /// Nodes around the circumference per ring (n_circ, or n_circ/2 + 1 in the half model).
    pub n_cn: usize,
    /// Nodes on the symmetry plane z = 0 (half model only).
    pub sym_nodes: Vec<usize>,
    /// Radii of the outer and inner polygon vertices (of the base ring).
    pub rho: [f64; 2],
    /// Modulus multiplier of each element (the profile's stiffness bump at its axial centre).
    pub modulus_factor: Vec<f64>,
    /// Per cross-section: its reference arc length from the base (m; the station fraction ξ times L; for
    /// the straight tube exactly the section's x).
    pub section_s: Vec<f64>,
    /// Per cross-section: the axis point (x, y) of its reference position.
    pub axis: Vec<[f64; 2]>,
    /// Chord length of the axis (L for the straight tube).
    pub chord: f64,
}

impl TubeMesh {
    /// Build the mesh. Panics on invalid parameters (n_circ < 4 or odd with `half`, zero counts, t ≥ R).
    pub fn new(p: TubeMeshParams) -> Self {
        assert!(
            p.n_circ >= 4 && p.n_wall >= 1 && p.n_axial >= 1,
            "mesh counts"
        );
        assert!(
            !p.half || p.n_circ.is_multiple_of(2),
            "half model needs an even n_circ"
        );
        assert!(
            p.wall > 0.0 && p.wall < p.r_out && p.length > 0.0,
            "tube geometry"
        );
        assert!((0.0..1.0).contains(&p.grading), "grading in [0, 1)");
        let radii = |r_out: f64, wall: f64| -> [f64; 2] {
            let r_in = r_out - wall;
            if p.exact_section {
                let phi = 2.0 * PI / p.n_circ as f64;
                let an = 0.5 * p.n_circ as f64 * phi.sin();
                let cn = p.n_circ as f64 * phi.sin() * (2.0 + phi.cos()) / 24.0;
                let area = PI * (r_out.powi(2) - r_in.powi(2));
                let inertia = PI / 4.0 * (r_out.powi(4) - r_in.powi(4));
                let dif = area / an; // ρo² − ρi²
                let sum = inertia / cn / dif; // ρo² + ρi²
                [(0.5 * (sum + dif)).sqrt(), (0.5 * (sum - dif)).sqrt()]
            } else {
                [r_out, r_in]
            }
        };
        let rho = radii(p.r_out, p.wall);
        let prof = p.profile;
        for u in [0.0, 1.0] {
            let (r, t) = (prof.radius_at(p.r_out, u), prof.wall_at(p.wall, u));
            assert!(t > 0.0 && t < r, "tapered tube geometry at u = {u}");
        }
        let n_cn = if p.half { p.n_circ / 2 + 1 } else { p.n_circ };
        let nw = p.n_wall + 1;
        let per_section = n_cn * nw;
        let mut nodes = Vec::with_capacity(per_section * (p.n_axial + 1));
        let mut sym_nodes = Vec::new();
        let bent = prof.pre_bend != 0.0;
        let chord = p.chord();
        let mut section_s = Vec::with_capacity(p.n_axial + 1);
        let mut axis = Vec::with_capacity(p.n_axial + 1);
        for ia in 0..=p.n_axial {
            let sa = ia as f64 / p.n_axial as f64;
            let x = p.length * (sa - p.grading * (2.0 * PI * sa).sin() / (2.0 * PI));
            let u = x / p.length;
            let rho = radii(prof.radius_at(p.r_out, u), prof.wall_at(p.wall, u));
            // Axis point and normal of the section (straight: (x, 0) and +y exactly).
            let (pa, nrm) = if bent {
                let (pt, t) = axis_at(&p, chord, u);
                (pt, [-t[1], t[0]])
            } else {
                ([x, 0.0], [0.0, 1.0])
            };
            section_s.push(if bent { u * p.length } else { x });
            axis.push(pa);
            for ic in 0..n_cn {
                let phi = 2.0 * PI * ic as f64 / p.n_circ as f64;
                for iw in 0..nw {
                    let r = rho[1] + (rho[0] - rho[1]) * iw as f64 / p.n_wall as f64;
                    let on_plane = p.half && (ic == 0 || ic == n_cn - 1);
                    if on_plane {
                        sym_nodes.push(nodes.len());
                    }
                    // exactly on the plane
                    let z = if on_plane { 0.0 } else { r * phi.sin() };
                    let y = r * phi.cos();
                    if bent {
                        nodes.push([pa[0] + y * nrm[0], pa[1] + y * nrm[1], z]);
                    } else {
                        nodes.push([x, y, z]);
                    }
                }
            }
        }
        let node = |ia: usize, ic: usize, iw: usize| (ia * n_cn + ic % n_cn) * nw + iw;
        let n_ce = if p.half { p.n_circ / 2 } else { p.n_circ };
        let mut elems = Vec::with_capacity(n_ce * p.n_wall * p.n_axial);
        for ia in 0..p.n_axial {
            for ic in 0..n_ce {
                for iw in 0..p.n_wall {
                    elems.push([
                        node(ia, ic, iw),
                        node(ia, ic, iw + 1),
                        node(ia, ic + 1, iw + 1),
                        node(ia, ic + 1, iw),
                        node(ia + 1, ic, iw),
                        node(ia + 1, ic, iw + 1),
                        node(ia + 1, ic + 1, iw + 1),
                        node(ia + 1, ic + 1, iw),
                    ]);
                }
            }
        }
        // Each element at the mean station fraction of its two sections.
        let modulus_factor = (0..p.n_axial)
            .flat_map(|ia| {
                let u = 0.5 * (section_s[ia] + section_s[ia + 1]) / p.length;
                std::iter::repeat_n(prof.stiffness_multiplier(u), n_ce * p.n_wall)
            })
            .collect();
        TubeMesh {
            params: p,
            nodes,
            elems,
            per_section,
            n_cn,
            sym_nodes,
            rho,
            modulus_factor,
            section_s,
            axis,
            chord,
        }
    }

    /// The axis point and unit tangent (local x–y) at the station fraction u (0 base, 1 tip).
    pub fn axis_at(&self, u: f64) -> ([f64; 2], [f64; 2]) {
        axis_at(&self.params, self.chord, u)
    }

    /// Nodes of cross-section `ia` (0 = base face, n_axial = top face).
    pub fn section_nodes(&self, ia: usize) -> std::ops::Range<usize> {
        ia * self.per_section..(ia + 1) * self.per_section
    }

    /// Weight of each node of a cross-section for spreading a section force (sums to 1): the share of the
    /// ring's circumference and wall each node stands for (trapezoidal rule in both directions).
    pub fn section_weights(&self) -> Vec<f64> {
        let p = &self.params;
        let nw = p.n_wall + 1;
        let mut w = vec![0.0; self.per_section];
        let mut total = 0.0;
        for ic in 0..self.n_cn {
            let wc = if p.half && (ic == 0 || ic == self.n_cn - 1) {
                0.5
            } else {
                1.0
            };
            for iw in 0..nw {
                let ww = if iw == 0 || iw == p.n_wall { 0.5 } else { 1.0 };
                w[ic * nw + iw] = wc * ww;
                total += wc * ww;
            }
        }
        for v in w.iter_mut() {
            *v /= total;
        }
        w
    }
}
