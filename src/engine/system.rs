//! Assembly of the saddle-point system
//!
//! ```text
//! [ c_m M + c_k (K + H)   Gᵀ ] [ Δq  ]     [ −c_k r ]
//! [ G                     0  ] [ Δλ' ]  =  [ −g     ],   Δλ = Δλ' / c_k,      shape (n_dof + n_lagrange)²
//! ```
//!
//! plus the augmented-Lagrangian term ρ_a Gᵀ(G Δq + g) in the dof rows (exactly consistent with G Δq = −g, so
//! the solution is unchanged), which makes the dof block positive definite even where K alone is singular (rigid
//! modes in statics, a near-massless pole in dynamics) so that LDLᵀ with the multipliers last needs no pivoting;
//! with K the beam tangent, H = Σ λ ∂²g/∂q² the constraint curvature, r the residual and g the constraint
//! values. Scaling the dof rows by c_k (1/(βh²)-type scaling in dynamics, l0/EA in statics) keeps the matrix
//! well conditioned. The sparsity pattern (element blocks, mass coupling, constraint rows, multiplier diagonal)
//! is fixed when the system is built; every slot index is computed once, so an assembly is a sequence of
//! indexed adds with no allocation. Inactive constraints become `λ = 0` rows.

use super::linsolve::{LinsolveError, SparseLdlt};
use super::model::Model;

/// Assembled system with its slot maps and scratch.
#[derive(Clone, Debug)]
pub struct System {
    pub n_dof: usize,
    pub n_lag: usize,
    pub ldlt: SparseLdlt,
    /// Position of each unknown in the factorisation, and scratch for permuted right-hand sides.
    perm: Vec<usize>,
    perm_buf: Vec<f64>,
    /// Upper-triangle slots of each element's 6×6 block, row-major over a ≤ b.
    el_slots: Vec<[usize; 21]>,
    /// Constant mass matrix entries (i ≤ j, value) and their slots.
    pub mm: Vec<(usize, usize, f64)>,
    mm_slots: Vec<usize>,
    /// Constraint Jacobian slots, concatenated in constraint order.
    jac_slots: Vec<usize>,
    jac_pat: Vec<(usize, usize)>,
    jac_offsets: Vec<usize>,
    /// Slots of the augmented term: per constraint equation, the upper triangle of its Jacobian row pairs.
    aug_slots: Vec<usize>,
    /// Largest element axial stiffness EA/l0 and largest mass-matrix diagonal.
    pub k_max: f64,
    pub m_max: f64,
    /// Augmented-Lagrangian right-hand side −ρ_a Gᵀ g for the dof rows (filled by `assemble`).
    pub rr_aug: Vec<f64>,
    /// Multiplier offsets per constraint (inside the λ block) and the slot of each multiplier's diagonal.
    pub lag_offsets: Vec<usize>,
    lag_diag_slots: Vec<usize>,
    /// Slots of the θθ curvature entry of each constraint (connectors only).
    hess_slots: Vec<Option<usize>>,
    /// Gravity and dead loads per unit load factor: f_grav (always on) and f_dead.
    pub ff_grav: Vec<f64>,
    pub ff_dead: Vec<f64>,
    /// Scratch: residual [r; g] (n_dof + n_lag), constraint force Gᵀλ (n_dof), Jacobian values.
    pub rr: Vec<f64>,
    pub ff_con: Vec<f64>,
    jac: Vec<f64>,
    kk_el: [[f64; 6]; 6],
}

/// The elimination order: node by node along the beams (a band), each fixed-dof multiplier right after the
/// node it holds, then the point masses and the remaining (connector) multipliers. With the pin's multipliers at
/// the very end instead, their rows would fill in across the whole band (a quarter of the factor at 40
/// elements). Every multiplier still comes after the dofs it constrains, as LDLᵀ without pivoting needs.
/// Returns `perm[unknown] = position`.
fn elimination_order(model: &Model, lag_offsets: &[usize]) -> Vec<usize> {
    let n_dof = model.n_dof();
    let n_beam = 3 * model.nodes.len();
    let n = n_dof + model.n_lagrange();
    let mut after_node: Vec<Vec<usize>> = vec![vec![]; model.nodes.len()];
    let mut last = vec![];
    for (k, c) in model.constraints.iter().enumerate() {
        match *c {
            super::Constraint::Fix { dof, .. } if dof < n_beam => {
                after_node[dof / 3].push(n_dof + lag_offsets[k])
            }
            _ => (0..c.n_eq()).for_each(|eq| last.push(n_dof + lag_offsets[k] + eq)),
        }
    }
    let mut order = Vec::with_capacity(n);
    for (node, lams) in after_node.iter().enumerate() {
        order.extend(3 * node..3 * node + 3);
        order.extend(lams);
    }
    order.extend(n_beam..n_dof);
    order.extend(last);
    let mut perm = vec![0; n];
    for (pos, &u) in order.iter().enumerate() {
        perm[u] = pos;
    }
    perm
}

/// What an assembly measured besides the matrix and residual.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AssemblyInfo {
    pub strain_energy: f64,
    pub max_bending_strain: f64,
    /// max |f_int| component (for residual scaling).
    pub f_int_max: f64,
}

impl System {
    /// Builds the pattern, the symbolic factorisation and all slot maps of `model`.
    pub fn new(model: &Model) -> Result<Self, LinsolveError> {
        let n_dof = model.n_dof();
        let n_lag = model.n_lagrange();
        let n = n_dof + n_lag;
        let lag_offsets = model.lagrange_offsets();
        let perm = elimination_order(model, &lag_offsets);
        let mut pattern: Vec<(usize, usize)> = (0..n).map(|i| (i, i)).collect();
        for el in &model.elements {
            let d = el.dofs();
            for a in 0..6 {
                for b in a..6 {
                    pattern.push((d[a], d[b]));
                }
            }
        }
        for (k, c) in model.constraints.iter().enumerate() {
            let pat = c.pattern();
            for &(eq, dof) in &pat {
                pattern.push((dof, n_dof + lag_offsets[k] + eq));
                for &(eq2, dof2) in &pat {
                    if eq2 == eq {
                        pattern.push((dof, dof2));
                    }
                }
            }
        }
        let pattern: Vec<(usize, usize)> = pattern
            .into_iter()
            .map(|(i, j)| (perm[i], perm[j]))
            .collect();
        let ldlt = SparseLdlt::new(n, &pattern)?;
        let slot = |i: usize, j: usize| ldlt.slot(perm[i], perm[j]);
        let el_slots = model
            .elements
            .iter()
            .map(|el| {
                let d = el.dofs();
                let mut s = [0; 21];
                let mut k = 0;
                for a in 0..6 {
                    for b in a..6 {
                        s[k] = slot(d[a], d[b]);
                        k += 1;
                    }
                }
                s
            })
            .collect();
        // Consistent mass of the beams, lumped point masses.
        let mut mm = Vec::new();
        for el in &model.elements {
            let d = el.dofs();
            let (mt, mr) = el.mass_coefficients();
            for (k, m) in [(0, mt), (1, mt), (2, mr)] {
                mm.push((d[k], d[k], m[0]));
                mm.push((d[k], d[k + 3], m[1]));
                mm.push((d[k + 3], d[k + 3], m[0]));
            }
        }
        for (k, pm) in model.masses.iter().enumerate() {
            for c in 0..2 {
                let d = model.mass_dof(k, c);
                mm.push((d, d, pm.mass));
            }
        }
        let m_max = mm
            .iter()
            .filter(|e| e.0 == e.1)
            .map(|e| e.2)
            .fold(0.0, f64::max);
        let mm_slots = mm.iter().map(|&(i, j, _)| slot(i, j)).collect();
        let mut jac_slots = Vec::new();
        let mut jac_pat = Vec::new();
        let mut jac_offsets = Vec::new();
        let mut aug_slots = Vec::new();
        let mut lag_diag_slots = Vec::new();
        let mut hess_slots = Vec::new();
        for (k, c) in model.constraints.iter().enumerate() {
            jac_offsets.push(jac_slots.len());
            for (eq, dof) in c.pattern() {
                jac_slots.push(slot(dof, n_dof + lag_offsets[k] + eq));
                jac_pat.push((eq, dof));
            }
            let pat = c.pattern();
            for p in 0..pat.len() {
                for q in p..pat.len() {
                    if pat[p].0 == pat[q].0 {
                        aug_slots.push(slot(pat[p].1, pat[q].1));
                    }
                }
            }
            for eq in 0..c.n_eq() {
                let i = n_dof + lag_offsets[k] + eq;
                lag_diag_slots.push(slot(i, i));
            }
            hess_slots.push(match *c {
                super::Constraint::Connector { node_dofs, .. } => {
                    Some(slot(node_dofs[2], node_dofs[2]))
                }
                _ => None,
            });
        }
        let n_jac = jac_slots.len();
        let mut ff_grav = vec![0.0; n_dof];
        for el in &model.elements {
            let d = el.dofs();
            let w = el.rho_a * el.l0 * model.gravity / 2.0;
            ff_grav[d[1]] -= w;
            ff_grav[d[4]] -= w;
        }
        for (k, pm) in model.masses.iter().enumerate() {
            ff_grav[model.mass_dof(k, 1)] -= pm.mass * model.gravity;
        }
        let mut ff_dead = vec![0.0; n_dof];
        for &(dof, v) in &model.loads {
            ff_dead[dof] += v;
        }
        Ok(Self {
            n_dof,
            n_lag,
            ldlt,
            perm,
            perm_buf: vec![0.0; n],
            el_slots,
            mm,
            mm_slots,
            jac_slots,
            jac_pat,
            jac_offsets,
            aug_slots,
            m_max,
            rr_aug: vec![0.0; n_dof],
            k_max: model
                .elements
                .iter()
                .map(|e| e.axial_stiffness())
                .fold(0.0, f64::max),
            lag_offsets,
            lag_diag_slots,
            hess_slots,
            ff_grav,
            ff_dead,
            rr: vec![0.0; n],
            ff_con: vec![0.0; n_dof],
            jac: vec![0.0; n_jac],
            kk_el: [[0.0; 6]; 6],
        })
    }

    /// Numeric factorisation of the assembled matrix.
    pub fn factorize(&mut self) -> Result<(), LinsolveError> {
        self.ldlt.factorize()
    }

    /// Solves with the last factorisation; `rhs` (length n_dof + n_lagrange) in the unknowns' own order.
    pub fn solve_in_place(&mut self, rhs: &mut [f64]) {
        for (i, &p) in self.perm.iter().enumerate() {
            self.perm_buf[p] = rhs[i];
        }
        self.ldlt.solve_in_place(&mut self.perm_buf);
        for (i, &p) in self.perm.iter().enumerate() {
            rhs[i] = self.perm_buf[p];
        }
    }

    /// y = M x (x, y of length n_dof).
    pub fn mass_times(&self, x: &[f64], y: &mut [f64]) {
        y.iter_mut().for_each(|v| *v = 0.0);
        for &(i, j, m) in &self.mm {
            y[i] += m * x[j];
            if i != j {
                y[j] += m * x[i];
            }
        }
    }

    /// ½ xᵀ M x over the given dofs range only (`dofs` = a predicate).
    pub fn kinetic_energy(&self, v: &[f64], dofs: impl Fn(usize) -> bool) -> f64 {
        let mut e = 0.0;
        for &(i, j, m) in &self.mm {
            if dofs(i) && dofs(j) {
                e += if i == j {
                    0.5 * m * v[i] * v[i]
                } else {
                    m * v[i] * v[j]
                };
            }
        }
        e
    }

    /// Assembles the residual `rr = [f_int + Gᵀλ − f_grav − load·f_dead; g]` (unscaled, without inertia) and, if
    /// `matrix`, the matrix `c_m M + c_k (K + H)` with the constraint blocks. Also fills `ff_con = Gᵀλ`.
    #[allow(clippy::too_many_arguments)] // the three coefficients are the assembly's whole configuration
    pub fn assemble(
        &mut self,
        model: &Model,
        q: &[f64],
        lam: &[f64],
        load: f64,
        c_m: f64,
        c_k: f64,
        matrix: bool,
    ) -> AssemblyInfo {
        // Augmentation weight of the order of the dof block's diagonal.
        let rho_a = c_k * self.k_max + c_m * self.m_max;
        let n_dof = self.n_dof;
        let mut info = AssemblyInfo::default();
        if matrix {
            self.ldlt.clear();
        }
        for i in 0..n_dof {
            self.rr[i] = -self.ff_grav[i] - load * self.ff_dead[i];
        }
        let mut fmax = 0.0f64;
        for (e, el) in model.elements.iter().enumerate() {
            let d = el.dofs();
            let qe = [q[d[0]], q[d[1]], q[d[2]], q[d[3]], q[d[4]], q[d[5]]];
            let ev = if matrix {
                let ev = el.calc_jacobian(&qe, &mut self.kk_el);
                let vals = self.ldlt.values_mut();
                let s = &self.el_slots[e];
                let mut k = 0;
                for a in 0..6 {
                    let row = &self.kk_el[a];
                    for &v in &row[a..] {
                        vals[s[k]] += c_k * v;
                        k += 1;
                    }
                }
                ev
            } else {
                el.calc_f_int(&qe)
            };
            for a in 0..6 {
                self.rr[d[a]] += ev.ff_int[a];
                fmax = fmax.max(ev.ff_int[a].abs());
            }
            info.strain_energy += ev.energy;
            info.max_bending_strain = info.max_bending_strain.max(el.max_bending_strain(&ev.f_l));
        }
        info.f_int_max = fmax;
        if matrix && c_m != 0.0 {
            let vals = self.ldlt.values_mut();
            for (k, &(_, _, m)) in self.mm.iter().enumerate() {
                vals[self.mm_slots[k]] += c_m * m;
            }
        }
        self.ff_con.iter_mut().for_each(|v| *v = 0.0);
        self.rr_aug.iter_mut().for_each(|v| *v = 0.0);
        let mut g = [0.0; 2];
        let mut lag_diag = 0;
        let mut aug = 0;
        for (k, c) in model.constraints.iter().enumerate() {
            let off = self.lag_offsets[k];
            let neq = c.n_eq();
            let jo = self.jac_offsets[k];
            if c.is_active() {
                let nj = c.n_jac();
                c.eval(q, &mut g, &mut self.jac[jo..jo + nj]);
                for p in 0..nj {
                    let (eq, dof) = self.jac_pat[jo + p];
                    let jv = self.jac[jo + p];
                    self.ff_con[dof] += jv * lam[off + eq];
                    if matrix {
                        let s = self.jac_slots[jo + p];
                        self.ldlt.values_mut()[s] += jv;
                    }
                }
                for eq in 0..neq {
                    self.rr[n_dof + off + eq] = g[eq];
                }
                // ρ_a Gᵀ G into the matrix, −ρ_a Gᵀ g into the augmented right-hand side.
                for p in 0..nj {
                    let (eq, dof) = self.jac_pat[jo + p];
                    self.rr_aug[dof] -= rho_a * self.jac[jo + p] * g[eq];
                    if matrix {
                        for q2 in p..nj {
                            if self.jac_pat[jo + q2].0 == eq {
                                let v = rho_a * self.jac[jo + p] * self.jac[jo + q2];
                                self.ldlt.values_mut()[self.aug_slots[aug]] += v;
                                aug += 1;
                            }
                        }
                    }
                }
                if matrix {
                    if let Some(s) = self.hess_slots[k] {
                        let lk = &lam[off..off + neq];
                        let vals = self.ldlt.values_mut();
                        c.hessian(q, lk, |_, _, v| vals[s] += c_k * v);
                    }
                }
            } else {
                if matrix {
                    let nj = c.n_jac();
                    for p in 0..nj {
                        for q2 in p..nj {
                            if self.jac_pat[jo + q2].0 == self.jac_pat[jo + p].0 {
                                aug += 1;
                            }
                        }
                    }
                }
                for eq in 0..neq {
                    // λ = 0 row: residual λ itself, with the multiplier scaled like Δλ' = c_k Δλ.
                    self.rr[n_dof + off + eq] = c_k * lam[off + eq];
                    if matrix {
                        let s = self.lag_diag_slots[lag_diag + eq];
                        self.ldlt.values_mut()[s] += 1.0;
                    }
                }
            }
            lag_diag += neq;
        }
        for i in 0..n_dof {
            self.rr[i] += self.ff_con[i];
        }
        info
    }
}
