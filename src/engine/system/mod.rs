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
//! with K the element tangent, H = Σ λ ∂²g/∂q² the constraint curvature, r the residual and g the constraint
//! values; c_m, c_k and the load factor are the fields of [`Coefficients`], and the right-hand side −ρ_a Gᵀ g
//! of the augmented term (or ρ_a Gᵀ r_λ for any constraint-row right-hand side, [`System::add_augmented_rhs`])
//! is computed here and nowhere else. Scaling the dof rows by c_k (1/(βh²)-type scaling in dynamics, l0/EA in statics) keeps the matrix
//! well conditioned. The sparsity pattern (element blocks, mass coupling, constraint rows, multiplier diagonal)
//! is fixed when the system is built; every slot index is computed once, so an assembly is a sequence of
//! indexed adds with no allocation. Inactive constraints become `λ = 0` rows.
//!
//! Elements enter through the [`Element`](super::Element) trait only: their global dofs are gathered from the nodes' blocks of
//! the [`DofLayout`](super::DofLayout) once, the local vectors and the n × n tangent live in scratch sized for
//! the largest element, so any mix of element kinds and dof counts assembles the same way.
//!
//! Element groups — a [`ContinuumPole`](super::ContinuumPole): thousands of unknowns, its own upper-triangle pattern, its internal
//! force and tangent assembled by the solid in one pass — enter through a slot map from the group's pattern
//! into the global one (computed once) and a scratch of the group's size; their reference nodes are ordinary
//! nodes, so the constraints reach them as they reach beam nodes. A model with a group is factorised by the
//! supernodal LDLᵀ with AMD ([`SupernodalLdlt`](super::SupernodalLdlt), multipliers last); a beam model keeps the band solver and
//! its elimination order ([`Solver`]).
//!
//! Stages, one file each: numbering and pattern (numbering.rs) → symbolic factorisation ([`Solver`],
//! solver.rs) → slot maps, mass terms and loads (slots.rs), all in [`System::new`]; then per Newton iterate
//! the assembly (assemble.rs) and the augmented right-hand side with the correction (augmented.rs).

mod assemble;
mod augmented;
mod numbering;
mod slots;
mod solver;

use self::augmented::add_aug_terms;
use self::numbering::{ElementDofs, Numbering};
use self::slots::{ConstraintSlots, ElementSlots, Groups, Loads, MassTerms};
pub use self::solver::Solver;
use super::continuum::GroupScratch;
use super::linsolve::{LinsolveError, SparseLdlt};
use super::model::Model;

/// The weights of one assembly: the matrix is `mass · M + stiffness · (K + H)` (with the constraint blocks),
/// the residual is taken at the load factor `load`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Coefficients {
    /// Load factor multiplying the dead loads (statics; 0 in dynamics).
    pub load: f64,
    /// c_m, weight of the mass matrix (dynamics: 1; statics: 0).
    pub mass: f64,
    /// c_k, weight of the tangent stiffness and scale of the dof rows (dynamics: 1/c_a ~ βh²; statics: l0/EA).
    pub stiffness: f64,
}

impl Coefficients {
    /// Weights of the mass matrix alone (consistent accelerations, velocity projection).
    pub const INERTIA: Self = Self {
        load: 0.0,
        mass: 1.0,
        stiffness: 0.0,
    };
    /// Unit stiffness, no mass, no load: for a residual-only evaluation (energies, constraint forces).
    pub const UNIT_STIFFNESS: Self = Self {
        load: 0.0,
        mass: 0.0,
        stiffness: 1.0,
    };
}

/// Which parts an assembly computes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Parts {
    /// The residual, the constraint forces and the augmented right-hand side only.
    Residual,
    /// The residual and the matrix.
    ResidualAndMatrix,
}

/// A continuum pole's share of the system: its global slot of every local tangent value and its scratch.
#[derive(Clone, Debug)]
struct GroupSlots {
    slots: Vec<usize>,
    scratch: GroupScratch,
}

/// Assembled system with its slot maps and scratch.
#[derive(Clone, Debug)]
pub struct System {
    pub(crate) n_dof: usize,
    pub(crate) n_lag: usize,
    pub(crate) ldlt: Solver,
    /// Per continuum pole of the model: slot map and scratch.
    groups: Vec<GroupSlots>,
    /// Constant added to −f_grav·q to give the absolute potential energy (continuum poles' mesh unknowns
    /// are displacements).
    pub(crate) potential_offset: f64,
    /// Position of each unknown in the factorisation, and scratch for permuted right-hand sides.
    perm: Vec<usize>,
    perm_buf: Vec<f64>,
    /// Global dofs of every element, concatenated in element order, and where each element's start.
    el_dofs: Vec<usize>,
    el_dof_off: Vec<usize>,
    /// Upper-triangle slots of each element's n × n block, row-major over a ≤ b, concatenated.
    el_slots: Vec<usize>,
    el_slot_off: Vec<usize>,
    /// The same for the beams (the first elements), as arrays: dofs and the 21 slots of each.
    beam_dofs: Vec<[usize; 6]>,
    beam_slots: Vec<[usize; 21]>,
    /// Constant mass matrix entries (i ≤ j, value) and their slots.
    mm: Vec<(usize, usize, f64)>,
    mm_slots: Vec<usize>,
    /// The values of `mm` alone.
    mm_vals: Vec<f64>,
    /// The terms c v_i v_j of ½ vᵀ M v (c = ½ m_ii on the diagonal, m_ij off it), in the order of `mm`: of
    /// the entries between two element dofs, and between two point-mass dofs.
    kin_beams: Vec<(usize, usize, f64)>,
    kin_masses: Vec<(usize, usize, f64)>,
    /// Constraint Jacobian slots, concatenated in constraint order.
    jac_slots: Vec<usize>,
    jac_pat: Vec<(usize, usize)>,
    jac_offsets: Vec<usize>,
    /// Slots of the augmented term: per constraint equation, the upper triangle of its Jacobian row pairs.
    aug_slots: Vec<usize>,
    /// Largest element stiffness scale (EA/l0 for beams) and largest mass-matrix diagonal.
    pub(crate) k_max: f64,
    pub(crate) m_max: f64,
    /// Augmented-Lagrangian right-hand side −ρ_a Gᵀ g for the dof rows (n_dof, filled by `assemble`).
    pub(crate) rr_aug: Vec<f64>,
    /// Multiplier offsets per constraint (inside the λ block) and the slot of each multiplier's diagonal.
    pub(crate) lag_offsets: Vec<usize>,
    lag_diag_slots: Vec<usize>,
    /// Slots of the θθ curvature entry of each constraint (connectors only).
    hess_slots: Vec<Option<usize>>,
    /// Gravity and dead loads per unit load factor: f_grav (always on) and f_dead (n_dof each).
    pub(crate) ff_grav: Vec<f64>,
    pub(crate) ff_dead: Vec<f64>,
    /// max |f_grav| (constant).
    pub(crate) grav_max: f64,
    /// Whether each dof belongs to a point mass (n_dof).
    point_mass_dof: Vec<bool>,
    /// Scratch: residual [r; g] (n_dof + n_lag), constraint force Gᵀλ (n_dof), Jacobian values.
    pub(crate) rr: Vec<f64>,
    pub(crate) ff_con: Vec<f64>,
    jac: Vec<f64>,
    /// Whether an assembly of the residual alone gives the residual of an assembly with the matrix bit for
    /// bit: true for beam models (the beam has one force formula, [`CorotBeam`](super::CorotBeam)); false
    /// with elements of other kinds or a continuum pole, whose force may be computed differently alone.
    residual_alone_exact: bool,
    /// Element scratch sized for the largest element: qe, ff_int (n) and kk (n × n).
    qe: Vec<f64>,
    ff_el: Vec<f64>,
    kk_el: Vec<f64>,
}

/// `m.max(v)` for an accumulator `m` that is not NaN and a `v` that is an absolute value (or 0, or NaN), as
/// one comparison: a NaN `v` leaves `m`, as `f64::max` does, and no two such values are zeros of opposite
/// sign, so the result is `f64::max`'s bit for bit, and a maximum over them does not depend on the order.
/// Without `f64::max`'s NaN handling the running maximum is a short dependency chain.
#[inline(always)]
pub(crate) fn acc_max(m: f64, v: f64) -> f64 {
    if v > m {
        v
    } else {
        m
    }
}

/// What an assembly measured besides the matrix and residual.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AssemblyInfo {
    /// Total strain energy of the elements (J).
    pub strain_energy: f64,
    /// Largest element strain measure (the beams' bending strain |κ| R; a continuum pole reports none here,
    /// see [`ContinuumPole::max_axial_strain`](super::ContinuumPole::max_axial_strain)).
    pub max_bending_strain: f64,
    /// The artificial (hourglass) part of `strain_energy` (J): the continuum pole's hourglass energy.
    pub artificial_energy: f64,
    /// max |f_int| component (for residual scaling).
    pub f_int_max: f64,
}

impl System {
    /// Builds the pattern, the symbolic factorisation and all slot maps of `model`, in stages: numbering and
    /// pattern (numbering.rs), symbolic factorisation, slot maps, mass terms and loads (slots.rs).
    pub fn new(model: &Model) -> Result<Self, LinsolveError> {
        let num = Numbering::of(model);
        let ed = ElementDofs::of(model);
        let ldlt = num.symbolic(model, &num.pattern(model, &ed))?;
        let slot = |i: usize, j: usize| ldlt.slot(num.perm[i], num.perm[j]);
        let Groups {
            groups,
            potential_offset,
        } = Groups::new(model, slot);
        let els = ElementSlots::new(model, &ed, slot);
        let mass = MassTerms::new(model, &ed, slot)?;
        let con = ConstraintSlots::new(model, &num, slot);
        let n_max = ed.max_len();
        let mut ff_el = vec![0.0; n_max];
        let loads = Loads::new(model, &ed, &mut ff_el);
        let (n, n_dof) = (num.n(), num.n_dof);
        Ok(Self {
            n_dof,
            n_lag: num.n_lag,
            groups,
            potential_offset,
            perm_buf: vec![0.0; n],
            perm: num.perm,
            residual_alone_exact: model.continuum_poles().is_empty()
                && ed.len() == model.elements.len(),
            el_dofs: ed.dofs,
            el_dof_off: ed.off,
            el_slots: els.slots,
            el_slot_off: els.off,
            beam_dofs: els.beam_dofs,
            beam_slots: els.beam_slots,
            mm: mass.mm,
            mm_slots: mass.mm_slots,
            mm_vals: mass.mm_vals,
            kin_beams: mass.kin_beams,
            kin_masses: mass.kin_masses,
            point_mass_dof: mass.point_mass_dof,
            m_max: mass.m_max,
            jac: vec![0.0; con.jac_slots.len()],
            jac_slots: con.jac_slots,
            jac_pat: con.jac_pat,
            jac_offsets: con.jac_offsets,
            aug_slots: con.aug_slots,
            lag_diag_slots: con.lag_diag_slots,
            hess_slots: con.hess_slots,
            lag_offsets: num.lag_offsets,
            k_max: loads.k_max,
            grav_max: loads.grav_max,
            ff_grav: loads.ff_grav,
            ff_dead: loads.ff_dead,
            rr_aug: vec![0.0; n_dof],
            rr: vec![0.0; n],
            ff_con: vec![0.0; n_dof],
            qe: vec![0.0; n_max],
            ff_el,
            kk_el: vec![0.0; n_max * n_max],
            ldlt,
        })
    }

    /// What a Newton iterate that may be the last assembles: [`Parts::Residual`] where that residual is the
    /// one an assembly with the matrix would give (beam models), else [`Parts::ResidualAndMatrix`].
    pub(crate) fn parts_for(&self, matrix: bool) -> Parts {
        if matrix || !self.residual_alone_exact {
            Parts::ResidualAndMatrix
        } else {
            Parts::Residual
        }
    }

    /// Whether the model is of beams only (no other element kinds, no continuum pole).
    pub(crate) fn beams_only(&self) -> bool {
        self.residual_alone_exact
    }

    /// Number of dofs.
    pub fn n_dof(&self) -> usize {
        self.n_dof
    }

    /// Number of Lagrange multipliers.
    pub fn n_lagrange(&self) -> usize {
        self.n_lag
    }

    /// The residual `[f_int + Gᵀλ − f_grav − load·f_dead; g]` of the last assembly (n_dof + n_lagrange).
    pub fn residual(&self) -> &[f64] {
        &self.rr
    }

    /// The constraint forces Gᵀλ of the last assembly (n_dof).
    pub fn constraint_forces(&self) -> &[f64] {
        &self.ff_con
    }

    /// The augmented right-hand side −ρ_a Gᵀ g of the last assembly (n_dof).
    pub fn augmented_rhs(&self) -> &[f64] {
        &self.rr_aug
    }

    /// Gravity load f_grav (n_dof).
    pub fn gravity_load(&self) -> &[f64] {
        &self.ff_grav
    }

    /// Dead load per unit load factor f_dead (n_dof).
    pub fn dead_load(&self) -> &[f64] {
        &self.ff_dead
    }

    /// The linear solver (its pattern, values and factor).
    pub fn solver(&self) -> &Solver {
        &self.ldlt
    }

    /// The band factorisation of a beam model (None when the model holds a continuum pole).
    pub fn ldlt(&self) -> Option<&SparseLdlt> {
        match &self.ldlt {
            Solver::Band(l) => Some(l),
            Solver::Supernodal(_) => None,
        }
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
        let n = self.n_dof;
        let (x, y) = (&x[..n], &mut y[..n]);
        y.fill(0.0);
        for &(i, j, m) in &self.mm {
            // SAFETY: every entry of `mm` is between two dofs (< n_dof), checked in `new`; x, y have n_dof.
            unsafe {
                *y.get_unchecked_mut(i) += m * *x.get_unchecked(j);
                if i != j {
                    *y.get_unchecked_mut(j) += m * *x.get_unchecked(i);
                }
            }
        }
    }

    /// ½ vᵀ M v over the dofs for which `dofs(i)` holds.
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

    /// ½ vᵀ M v of the elements and of the point masses: [`kinetic_energy`](Self::kinetic_energy) over the
    /// dofs that are not point-mass dofs and over those that are, the same sums bit for bit.
    pub fn kinetic_energies(&self, v: &[f64]) -> (f64, f64) {
        let sum = |terms: &[(usize, usize, f64)]| {
            let mut e = 0.0;
            for &(i, j, c) in terms {
                e += c * v[i] * v[j];
            }
            e
        };
        (sum(&self.kin_beams), sum(&self.kin_masses))
    }

    /// Whether dof `i` belongs to a point mass.
    pub fn is_point_mass_dof(&self, i: usize) -> bool {
        self.point_mass_dof[i]
    }
}

#[cfg(test)]
mod tests {
    use super::super::TubeSection;
    use super::super::{
        Constraint, Dof, Element, ElementEval, Model, NewtonSettings, NodeKind, Statics,
    };
    use std::sync::Arc;

    /// A corotational 3D bar on two solid nodes (x, y, z each): an element of another kind and node layout than
    /// the beam, assembled by the same `System`.
    #[derive(Debug)]
    struct Bar {
        nodes: [usize; 2],
        l0: f64,
        ea: f64,
        rho_a: f64,
    }

    impl Bar {
        /// Unit direction, length and axial force of the configuration.
        fn axis(&self, qe: &[f64]) -> ([f64; 3], f64, f64) {
            let d = [qe[3] - qe[0], qe[4] - qe[1], qe[5] - qe[2]];
            let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            (d.map(|x| x / l), l, self.ea / self.l0 * (l - self.l0))
        }
    }

    impl Element for Bar {
        fn nodes(&self) -> &[usize] {
            &self.nodes
        }
        fn n_dof(&self) -> usize {
            6
        }
        fn calc_f_int(&self, qe: &[f64], ff: &mut [f64]) -> ElementEval {
            let (e, l, n) = self.axis(qe);
            for c in 0..3 {
                ff[c] = -n * e[c];
                ff[3 + c] = n * e[c];
            }
            ElementEval {
                energy: 0.5 * n * (l - self.l0),
                max_strain: (l - self.l0).abs() / self.l0,
            }
        }
        fn calc_jacobian(&self, qe: &[f64], kk: &mut [f64], ff: &mut [f64]) -> ElementEval {
            let ev = self.calc_f_int(qe, ff);
            let (e, l, n) = self.axis(qe);
            let k = self.ea / self.l0;
            for i in 0..3 {
                for j in 0..3 {
                    let delta = if i == j { 1.0 } else { 0.0 };
                    let v = k * e[i] * e[j] + n / l * (delta - e[i] * e[j]);
                    kk[i * 6 + j] = v;
                    kk[(i + 3) * 6 + j + 3] = v;
                    kk[i * 6 + j + 3] = -v;
                    kk[(i + 3) * 6 + j] = -v;
                }
            }
            ev
        }
        fn mass_entries(&self, add: &mut dyn FnMut(usize, usize, f64)) {
            (0..6).for_each(|a| add(a, a, self.mass() / 2.0));
        }
        fn gravity_load(&self, g: f64, ff: &mut [f64]) {
            ff[1] -= self.mass() * g / 2.0;
            ff[4] -= self.mass() * g / 2.0;
        }
        fn stiffness_scale(&self) -> f64 {
            self.ea / self.l0
        }
        fn mass(&self) -> f64 {
            self.rho_a * self.l0
        }
    }

    #[test]
    fn mass_products_and_kinetic_energies_are_the_scatter_sums_bit_for_bit() {
        let sec = TubeSection {
            r_out: 0.021,
            wall: 0.0025,
            e: 37.5e9,
            nu: 0.285,
            rho: 1887.5,
        };
        let mut m = Model::new(9.81);
        m.add_beam([0.0, 0.0], [4.0, 1.0], 12, &sec);
        m.add_mass(80.0, [4.5, 1.2]);
        let sys = super::System::new(&m).unwrap();
        let n = m.n_dof();
        let x: Vec<f64> = (0..n)
            .map(|i| ((i * 37 % 11) as f64 - 5.3) * 0.71)
            .collect();
        // The reference: the scatter over the entry list.
        let mut y_ref = vec![0.0; n];
        for &(i, j, mij) in &sys.mm {
            y_ref[i] += mij * x[j];
            if i != j {
                y_ref[j] += mij * x[i];
            }
        }
        let mut y = vec![1.0; n];
        sys.mass_times(&x, &mut y);
        assert!(y
            .iter()
            .zip(&y_ref)
            .all(|(a, b)| a.to_bits() == b.to_bits()));
        let (kb, km) = sys.kinetic_energies(&x);
        let kb_ref = sys.kinetic_energy(&x, |i| !sys.is_point_mass_dof(i));
        let km_ref = sys.kinetic_energy(&x, |i| sys.is_point_mass_dof(i));
        assert_eq!(
            (kb.to_bits(), km.to_bits()),
            (kb_ref.to_bits(), km_ref.to_bits())
        );
        assert!(km > 0.0 && kb > 0.0);
    }

    #[test]
    fn an_element_of_another_kind_assembles_beside_the_beams() {
        let sec = TubeSection {
            r_out: 0.021,
            wall: 0.0025,
            e: 37.5e9,
            nu: 0.285,
            rho: 1887.5,
        };
        let mut m = Model::new(0.0);
        // A cantilever beam (clamped, tip load) and, on their own nodes after it, a 3D bar along x pulled at
        // its free end (held in y, z there).
        let nodes = m.add_beam([0.0, 0.0], [1.0, 0.0], 4, &sec);
        m.clamp(nodes[0]);
        let a = m.add_node(NodeKind::Solid3d, [0.0, 0.0, 0.5]);
        let b = m.add_node(NodeKind::Solid3d, [2.0, 0.0, 0.5]);
        m.add_element(Arc::new(Bar {
            nodes: [a, b],
            l0: 2.0,
            ea: 1e6,
            rho_a: 1.0,
        }));
        assert_eq!(m.node_dofs(a), 15..18);
        assert_eq!(m.dof_of(b, Dof::Z), 20);
        for d in [Dof::X, Dof::Y, Dof::Z] {
            m.add_constraint(Constraint::fix(
                m.dof_of(a, d),
                m.reference_q()[m.dof_of(a, d)],
            ));
        }
        for d in [Dof::Y, Dof::Z] {
            m.add_constraint(Constraint::fix(
                m.dof_of(b, d),
                m.reference_q()[m.dof_of(b, d)],
            ));
        }
        let (f_bar, f_beam) = (1e3, 10.0);
        m.loads.push((m.dof_of(b, Dof::X), f_bar));
        m.loads.push((m.dof_of(nodes[4], Dof::Y), f_beam));
        let settings = NewtonSettings {
            tol: 1e-12,
            max_iter: 20,
            max_cuts: 0,
            length_scale: 1.0,
        };
        let mut st = Statics::new(&m, settings).unwrap();
        let mut q = m.reference_q();
        let mut lam = vec![0.0; m.n_lagrange()];
        st.solve(&m, &mut q, &mut lam, 1.0).unwrap();
        // The bar stretches by F l0 / EA; the beam's tip deflects by about F L³/(3 EI) (small load).
        let stretch = q[m.dof_of(b, Dof::X)] - 2.0;
        assert!((stretch - f_bar * 2.0 / 1e6).abs() < 1e-12, "{stretch}");
        let v = q[m.dof_of(nodes[4], Dof::Y)];
        let v_lin = f_beam / (3.0 * sec.ei());
        assert!((v - v_lin).abs() < 1e-2 * v_lin, "{v} vs {v_lin}");
        assert_eq!(q[m.dof_of(b, Dof::Z)], 0.5);
    }
}
