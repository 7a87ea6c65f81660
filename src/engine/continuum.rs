//! The continuum pole as an **element group** of the engine: the hexahedral Neo-Hookean tube of
//! [`solid`](super::solid) (Drücker et al. 2018, Eq. 2 and Fig. 9) inside [`Model`](super::Model),
//! [`System`](super::System), [`Dynamics`](super::Dynamics) and [`Statics`](super::Statics), so that a vault
//! uses it exactly like the beam.
//!
//! # Unknowns
//! * The two **reference nodes** (base and top, on the axis at the end faces' centroids) are ordinary
//!   [`NodeKind::Beam2d`](super::NodeKind::Beam2d) nodes of the model: absolute global (x, y) and the rotation
//!   θ from the reference configuration. The pin of the planting box, the vaulter's connector and every tip
//!   output address them as they address the beam's end nodes.
//! * The **mesh unknowns** (displacements of the free mesh nodes in the pole's own frame: 3 components, 2 on
//!   the symmetry plane z = 0) form one [`NodeKind::Internal`](super::NodeKind::Internal) block of the
//!   layout, in the solid's own order, so the solid's local unknown `j < n_int` is global dof
//!   `first + j` — no index map beyond an offset.
//!
//! The solid is meshed along its local x axis from (0, 0); the model places it at `base` with the axis at
//! angle α. The map between the solid's local unknowns u and the global q is affine with a constant
//! orthogonal Jacobian T: identity on the mesh unknowns, `R(α)` on each reference node's translation
//! (`X_r = base + R(α)(x_r + u_r)`), identity on θ. So `f = T f_loc`, `K = T K_loc Tᵀ` (only the six
//! reference columns change), the lumped mass is invariant (equal x and y masses), and gravity −g e_y is
//! `Rᵀ(0, −g)` on the mesh unknowns. The end faces are eliminated onto the reference nodes inside the solid
//! (master–slave ties, `solid/tie.rs`), so the group adds no multiplier.
//!
//! # What the group offers the assembly
//! Its upper-triangle pattern (`col_ptr`/`row_idx` of [`SolidModel`]), the internal force and tangent values
//! in that pattern, the strain and the hourglass (artificial) energy apart, a constant diagonal lumped mass
//! and the gravity load. `System` scatters the values through a slot map computed once; an inverted element
//! (det F ≤ 0) is a typed [`ElementError`](super::ElementError), which makes `Dynamics` cut the step.

use super::solid::{Hex8Error, NeoHooke, RefFix, SolidModel, TubeMesh, TubeMeshParams};
use std::ops::Range;

/// The material of the continuum pole.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContinuumMaterial {
    /// Young's modulus E (Pa).
    pub e: f64,
    /// Poisson's ratio ν.
    pub nu: f64,
    /// Density ρ (kg/m³).
    pub rho: f64,
}

/// The continuum pole inside a [`Model`](super::Model): the solid, where it sits, and its dofs there.
#[derive(Clone, Debug)]
pub struct ContinuumPole {
    solid: SolidModel,
    base: [f64; 2],
    /// (cos α, sin α) of the axis direction base → tip.
    rot: [f64; 2],
    /// Model nodes of the reference nodes (base, tip).
    nodes: [usize; 2],
    /// Internal unknowns and the global range they occupy.
    n_int: usize,
    internal: Range<usize>,
    /// Global dof of every local unknown (n_local).
    gmap: Vec<usize>,
    /// Lumped mass per local unknown.
    mass: Vec<f64>,
    /// Largest diagonal of the tangent in the reference configuration (stiffness scale).
    k_scale: f64,
    /// Per reference node: the local value slots (i, x), (i, y) of every mesh row i in its two translation
    /// columns; and the local slots of the 6 × 6 reference block (a ≤ b, row-major), None where absent.
    ref_pairs: [Vec<(usize, usize)>; 2],
    ref_block: Vec<Option<usize>>,
}

/// Scratch of one group's assembly (allocated once by `System`).
#[derive(Clone, Debug)]
pub(crate) struct GroupScratch {
    pub u: Vec<f64>,
    pub ff: Vec<f64>,
    pub vals: Vec<f64>,
    pub bufs: Vec<super::solid::AssemblyBuffers>,
}

/// Where a continuum pole sits in its model: the base point (x, y) and axis angle α of the solid, the model
/// nodes (base, tip) of its reference nodes with their (x, y, θ) dofs, and the first global dof of its
/// internal block.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Placement {
    pub base: [f64; 2],
    pub angle: f64,
    pub nodes: [usize; 2],
    pub node_dofs: [[usize; 3]; 2],
    pub first: usize,
}

impl ContinuumPole {
    /// Index of the base reference node (for [`reference_state`](Self::reference_state)).
    pub const BASE: usize = 0;
    /// Index of the tip reference node.
    pub const TIP: usize = 1;

    /// Builds the solid from the mesh parameters and material (both reference nodes free; the model's
    /// constraints support it). `nodes` are the model nodes (base, tip), `first` the first global dof of the
    /// internal block.
    pub(crate) fn new(
        mesh: TubeMeshParams,
        mat: ContinuumMaterial,
        at: Placement,
    ) -> Result<Self, Hex8Error> {
        let Placement {
            base,
            angle,
            nodes,
            node_dofs,
            first,
        } = at;
        let nh = NeoHooke::from_e_nu(mat.e, mat.nu, mat.rho);
        let solid = SolidModel::new(TubeMesh::new(mesh), nh, [RefFix::FREE; 2])?;
        let n = solid.n_dof;
        let n_int = n - 6;
        for r in 0..2 {
            for k in 0..3 {
                assert_eq!(
                    solid.ref_dof(r, k),
                    Some(n_int + 3 * r + k),
                    "reference unknowns last"
                );
            }
        }
        let mut gmap: Vec<usize> = (first..first + n_int).collect();
        for nd in node_dofs {
            gmap.extend(nd);
        }
        let mass = solid.lumped_mass();
        // Slots of the reference columns.
        let slot = |r: usize, c: usize| -> Option<usize> {
            let (a, b) = (solid.col_ptr[c], solid.col_ptr[c + 1]);
            solid.row_idx[a..b].binary_search(&r).ok().map(|p| a + p)
        };
        let mut ref_pairs = [vec![], vec![]];
        for (r, pairs) in ref_pairs.iter_mut().enumerate() {
            let cx = n_int + 3 * r;
            for p in solid.col_ptr[cx]..solid.col_ptr[cx + 1] {
                let i = solid.row_idx[p];
                if i < n_int {
                    let sy = slot(i, cx + 1).expect("x and y of a reference node share their rows");
                    pairs.push((p, sy));
                }
            }
        }
        let mut ref_block = vec![];
        for a in 0..6 {
            for b in a..6 {
                ref_block.push(slot(n_int + a, n_int + b));
            }
        }
        let mut pole = ContinuumPole {
            solid,
            base,
            rot: [angle.cos(), angle.sin()],
            nodes,
            n_int,
            internal: first..first + n_int,
            gmap,
            mass,
            k_scale: 0.0,
            ref_pairs,
            ref_block,
        };
        // Stiffness scale: the largest tangent diagonal in the reference configuration.
        let mut s = pole.scratch();
        pole.solid
            .assemble(&s.u, &mut s.ff, Some(&mut s.vals), &mut s.bufs)?;
        pole.k_scale = (0..n)
            .map(|j| s.vals[pole.solid.diag_slot(j)])
            .fold(0.0, f64::max);
        Ok(pole)
    }

    /// Fresh scratch for the assembly.
    pub(crate) fn scratch(&self) -> GroupScratch {
        GroupScratch {
            u: vec![0.0; self.solid.n_dof],
            ff: vec![0.0; self.solid.n_dof],
            vals: vec![0.0; self.solid.nnz()],
            bufs: vec![self.solid.buffers()],
        }
    }

    /// The solid (mesh, elements, ties, local pattern).
    pub fn solid(&self) -> &SolidModel {
        &self.solid
    }

    /// The model nodes of the reference nodes: `[base, tip]`.
    pub fn nodes(&self) -> [usize; 2] {
        self.nodes
    }

    /// Global dofs of the mesh unknowns.
    pub fn internal_dofs(&self) -> Range<usize> {
        self.internal.clone()
    }

    /// Global dof of every local unknown of the solid, in the solid's order.
    pub fn global_dofs(&self) -> &[usize] {
        &self.gmap
    }

    /// Lumped mass of every local unknown.
    pub fn lumped_mass(&self) -> &[f64] {
        &self.mass
    }

    /// Stiffness scale (N/m): largest tangent diagonal in the reference configuration.
    pub fn stiffness_scale(&self) -> f64 {
        self.k_scale
    }

    /// Length of the pole (m).
    pub fn length(&self) -> f64 {
        self.solid.mesh.params.length
    }

    /// Total mass (kg).
    pub fn mass(&self) -> f64 {
        self.solid.mass()
    }

    /// Bending stiffness E·I of the meshed section at mid-length (N m²; the profile's radius, wall and
    /// modulus multiplier at u = 1/2, as the beam's `pole.EI`): the polygonal ring has exactly the tube's I
    /// when the mesh's `exact_section` is on.
    pub fn ei(&self) -> f64 {
        let p = &self.solid.mesh.params;
        let (r_out, wall) = (
            p.profile.radius_at(p.r_out, 0.5),
            p.profile.wall_at(p.wall, 0.5),
        );
        let r_in = r_out - wall;
        self.solid.mat.e * p.profile.stiffness_multiplier(0.5) * std::f64::consts::PI / 4.0
            * (r_out.powi(4) - r_in.powi(4))
    }

    /// Reference position of local reference node `r` in the global frame.
    fn ref_x0(&self, r: usize) -> [f64; 2] {
        let x = self.solid.refs[r].0;
        self.to_global(x)
    }

    /// A point of the solid's frame (x, y) in the global frame.
    #[inline]
    fn to_global(&self, x: [f64; 2]) -> [f64; 2] {
        let [c, s] = self.rot;
        [
            self.base[0] + c * x[0] - s * x[1],
            self.base[1] + s * x[0] + c * x[1],
        ]
    }

    /// The solid's local unknowns from the global vector q into `u` (n_local).
    pub fn gather(&self, q: &[f64], u: &mut [f64]) {
        u[..self.n_int].copy_from_slice(&q[self.internal.clone()]);
        let [c, s] = self.rot;
        for r in 0..2 {
            let x0 = self.ref_x0(r);
            let g = &self.gmap[self.n_int + 3 * r..self.n_int + 3 * r + 3];
            let (dx, dy) = (q[g[0]] - x0[0], q[g[1]] - x0[1]);
            let l = self.n_int + 3 * r;
            u[l] = c * dx + s * dy;
            u[l + 1] = -s * dx + c * dy;
            u[l + 2] = q[g[2]];
        }
    }

    /// Rotates the reference-node rows of a local force vector into the global frame (in place).
    pub(crate) fn force_to_global(&self, ff: &mut [f64]) {
        let [c, s] = self.rot;
        for r in 0..2 {
            let l = self.n_int + 3 * r;
            let (fx, fy) = (ff[l], ff[l + 1]);
            ff[l] = c * fx - s * fy;
            ff[l + 1] = s * fx + c * fy;
        }
    }

    /// Transforms local tangent values (the solid's upper-triangle pattern) to K = T K_loc Tᵀ in place.
    pub(crate) fn tangent_to_global(&self, vals: &mut [f64]) {
        let [c, s] = self.rot;
        for pairs in &self.ref_pairs {
            for &(px, py) in pairs {
                let (a, b) = (vals[px], vals[py]);
                vals[px] = c * a - s * b;
                vals[py] = s * a + c * b;
            }
        }
        // The 6 × 6 block of the reference unknowns: dense, both sides.
        let mut bb = [[0.0; 6]; 6];
        let mut k = 0;
        for a in 0..6 {
            for b in a..6 {
                let v = self.ref_block[k].map_or(0.0, |p| vals[p]);
                bb[a][b] = v;
                bb[b][a] = v;
                k += 1;
            }
        }
        let mut t = [[0.0; 6]; 6];
        for r in 0..2 {
            let o = 3 * r;
            t[o][o] = c;
            t[o][o + 1] = -s;
            t[o + 1][o] = s;
            t[o + 1][o + 1] = c;
            t[o + 2][o + 2] = 1.0;
        }
        let mut tb = [[0.0; 6]; 6];
        for i in 0..6 {
            for j in 0..6 {
                tb[i][j] = (0..6).map(|m| t[i][m] * bb[m][j]).sum();
            }
        }
        let mut k = 0;
        for a in 0..6 {
            for b in a..6 {
                if let Some(p) = self.ref_block[k] {
                    vals[p] = (0..6).map(|m| tb[a][m] * t[b][m]).sum();
                }
                k += 1;
            }
        }
    }

    /// Gravity load (−g along global y) per local unknown, in global components for the reference nodes.
    pub fn gravity_load(&self, g: f64) -> Vec<f64> {
        let [c, s] = self.rot;
        let gl = [-g * s, -g * c];
        let mut f = vec![0.0; self.solid.n_dof];
        for kind in &self.solid.kinds {
            if let super::solid::NodeKind::Free(d) = kind {
                for k in 0..2 {
                    if d[k] != super::solid::model::NONE {
                        f[d[k] as usize] = self.mass[d[k] as usize] * gl[k];
                    }
                }
            }
        }
        for r in 0..2 {
            let l = self.n_int + 3 * r;
            f[l + 1] = -g * self.mass[l + 1];
        }
        f
    }

    /// The constant that makes −f_grav·q the absolute potential energy Σ m g y: the mesh unknowns are
    /// displacements, so their reference heights enter here.
    pub fn potential_offset(&self, g: f64) -> f64 {
        let mut e = 0.0;
        for (a, kind) in self.solid.kinds.iter().enumerate() {
            if let super::solid::NodeKind::Free(d) = kind {
                if d[1] != super::solid::model::NONE {
                    let x = self.solid.mesh.nodes[a];
                    e += self.mass[d[1] as usize] * g * self.to_global([x[0], x[1]])[1];
                }
            }
        }
        e
    }

    /// Current global position (x, y, z) of mesh node `a` (z out of the vault plane).
    pub fn node_position(&self, q: &[f64], a: usize) -> [f64; 3] {
        let mut u = vec![0.0; self.solid.n_dof];
        self.gather(q, &mut u);
        self.node_position_local(&u, a)
    }

    fn node_position_local(&self, u: &[f64], a: usize) -> [f64; 3] {
        let p = self.solid.position(u, a);
        let g = self.to_global([p[0], p[1]]);
        [g[0], g[1], p[2]]
    }

    /// Position (global x, y) and rotation of reference node `r` ([`Self::BASE`] or [`Self::TIP`]).
    pub fn reference_state(&self, q: &[f64], r: usize) -> ([f64; 2], f64) {
        let g = &self.gmap[self.n_int + 3 * r..self.n_int + 3 * r + 3];
        ([q[g[0]], q[g[1]]], q[g[2]])
    }

    /// The centreline at `n` stations from base to tip (n ≥ 2): the weighted mean (x, y) of the nodes of the
    /// cross-section nearest to s_k = k L/(n − 1) in the reference configuration (the section's centroid:
    /// the weights are the nodes' shares of the ring, exact for the symmetric half model).
    pub fn centreline(&self, q: &[f64], n: usize) -> Vec<[f64; 2]> {
        let mesh = &self.solid.mesh;
        let mut u = vec![0.0; self.solid.n_dof];
        self.gather(q, &mut u);
        let w = mesh.section_weights();
        let na = mesh.params.n_axial;
        let l = mesh.params.length;
        let xs = &mesh.section_s;
        (0..n)
            .map(|k| {
                let s = l * k as f64 / (n - 1) as f64;
                let ia = (0..=na)
                    .min_by(|&a, &b| (xs[a] - s).abs().total_cmp(&(xs[b] - s).abs()))
                    .unwrap_or(0);
                let mut c = [0.0; 2];
                for (j, a) in mesh.section_nodes(ia).enumerate() {
                    let p = self.node_position_local(&u, a);
                    c[0] += w[j] * p[0];
                    c[1] += w[j] * p[1];
                }
                c
            })
            .collect()
    }

    /// Writes into the global velocity vector `v` the rigid-section velocity field of a centreline motion:
    /// `field(s) = (v_c, ω)`, the velocity (global x, y) of the axis point at arc length `s` (m from the base,
    /// reference configuration, the section's `section_s`) and the rotation rate of its cross-section. Each
    /// mesh node at in-plane offset d from its section's axis point gets v_c + ω × d; the reference nodes get
    /// (v_c, ω) at s = 0 and L. For the vault's initial pole velocity (the pre-simulated profile), as the
    /// beam's nodes get it.
    pub fn set_velocity(&self, v: &mut [f64], field: impl Fn(f64) -> ([f64; 2], f64)) {
        let [c, s] = self.rot;
        let mesh = &self.solid.mesh;
        for (a, kind) in self.solid.kinds.iter().enumerate() {
            if let super::solid::NodeKind::Free(d) = kind {
                let x = mesh.nodes[a];
                let ia = a / mesh.per_section;
                let (vc, w) = field(mesh.section_s[ia]);
                // offset from the axis in the pole's frame ((0, y) for the straight tube); ω × d in global
                // components
                let p = mesh.axis[ia];
                let dl = [x[0] - p[0], x[1] - p[1]];
                let dg = if mesh.params.profile.pre_bend == 0.0 {
                    [-s * x[1], c * x[1]]
                } else {
                    [c * dl[0] - s * dl[1], s * dl[0] + c * dl[1]]
                };
                let vg = [vc[0] - w * dg[1], vc[1] + w * dg[0]];
                let vl = [c * vg[0] + s * vg[1], -s * vg[0] + c * vg[1]];
                for k in 0..2 {
                    if d[k] != super::solid::model::NONE {
                        v[self.gmap[d[k] as usize]] = vl[k];
                    }
                }
                if d[2] != super::solid::model::NONE {
                    v[self.gmap[d[2] as usize]] = 0.0;
                }
            }
        }
        for (r, sr) in [(0, 0.0), (1, self.length())] {
            let (vc, w) = field(sr);
            let g = &self.gmap[self.n_int + 3 * r..self.n_int + 3 * r + 3];
            v[g[0]] = vc[0];
            v[g[1]] = vc[1];
            v[g[2]] = w;
        }
    }

    /// A force `f` (global x, y; N) at the axis of the cross-section nearest to `s` (m from the base, reference
    /// configuration) as dead loads (global dof, value) spread over the section's nodes with their ring weights
    /// (the flex test's mid-span load). An end section (tied) puts the whole force on its reference node.
    pub fn section_loads(&self, s: f64, f: [f64; 2]) -> Vec<(usize, f64)> {
        let mesh = &self.solid.mesh;
        let na = mesh.params.n_axial;
        let ia = (0..=na)
            .min_by(|&a, &b| {
                let (xa, xb) = (mesh.section_s[a], mesh.section_s[b]);
                (xa - s).abs().total_cmp(&(xb - s).abs())
            })
            .unwrap_or(0);
        if ia == 0 || ia == na {
            let r = usize::from(ia == na);
            let g = &self.gmap[self.n_int + 3 * r..self.n_int + 3 * r + 2];
            return vec![(g[0], f[0]), (g[1], f[1])];
        }
        let [c, sn] = self.rot;
        let fl = [c * f[0] + sn * f[1], -sn * f[0] + c * f[1]];
        let w = mesh.section_weights();
        let mut out = vec![];
        for (j, a) in mesh.section_nodes(ia).enumerate() {
            for k in 0..2 {
                if let Some(d) = self.solid.node_dof(a, k) {
                    out.push((self.gmap[d], w[j] * fl[k]));
                }
            }
        }
        out
    }

    /// The largest axial (fibre) strain magnitude in the wall and its reference position along the axis
    /// (m from the base): per element, the stretch of the material fibre along the pole's axis,
    /// λ = |F e_x| with the element's mean deformation gradient F = I + Σ_a u_a ⊗ ḡ_a, strain λ − 1 (signed;
    /// the one of largest magnitude is returned).
    pub fn max_axial_strain(&self, q: &[f64]) -> (f64, f64) {
        let mut u = vec![0.0; self.solid.n_dof];
        self.gather(q, &mut u);
        let mut best = (0.0f64, 0.0);
        for el in &self.solid.elems {
            let mut f0 = [1.0, 0.0, 0.0];
            let mut xc = 0.0;
            for a in 0..8 {
                let d = self.solid.displacement(&u, el.nodes[a]);
                for i in 0..3 {
                    f0[i] += d[i] * el.gg[a][0];
                }
                xc += self.solid.mesh.nodes[el.nodes[a]][0] / 8.0;
            }
            let eps = (f0[0] * f0[0] + f0[1] * f0[1] + f0[2] * f0[2]).sqrt() - 1.0;
            if eps.abs() > best.0.abs() {
                best = (eps, xc);
            }
        }
        best
    }
}
