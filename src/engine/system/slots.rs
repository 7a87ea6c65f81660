//! The stages of [`System::new`](super::System::new) after the symbolic factorisation: the slot of every
//! value an assembly adds (element blocks, the beams' 21 as arrays, continuum-pole patterns, constraint
//! Jacobians, augmented blocks, multiplier diagonals, connector curvatures, mass entries), computed once so
//! that an assembly is a sequence of indexed adds; and the constant parts of the system: the mass matrix
//! with its kinetic-energy terms, gravity and dead loads, the stiffness and mass scales of the augmentation.

use super::numbering::{ElementDofs, Numbering};
use super::{acc_max, GroupSlots};
use crate::engine::linsolve::LinsolveError;
use crate::engine::model::Model;
use crate::engine::Constraint;

/// The continuum poles' slot maps and scratch, and the constant of their potential energy.
pub(super) struct Groups {
    pub groups: Vec<GroupSlots>,
    pub potential_offset: f64,
}

impl Groups {
    /// Per continuum pole of `model`: the global slot of every value of its upper-triangle pattern.
    pub fn new(model: &Model, slot: impl Fn(usize, usize) -> usize) -> Self {
        let poles = model.continuum_poles();
        let mut potential_offset = 0.0;
        let mut groups = Vec::with_capacity(poles.len());
        for p in poles {
            let (g, sol) = (p.global_dofs(), p.solid());
            let mut slots = Vec::with_capacity(sol.nnz());
            for j in 0..sol.n_dof {
                for &i in &sol.row_idx[sol.col_ptr[j]..sol.col_ptr[j + 1]] {
                    slots.push(slot(g[i], g[j]));
                }
            }
            potential_offset += p.potential_offset(model.gravity);
            groups.push(GroupSlots {
                slots,
                scratch: p.scratch(),
            });
        }
        Self {
            groups,
            potential_offset,
        }
    }
}

/// The upper-triangle slots of every element block, and of the beams as arrays.
pub(super) struct ElementSlots {
    /// Row-major over a ≤ b, concatenated in element order, and where each element's start.
    pub slots: Vec<usize>,
    pub off: Vec<usize>,
    /// The beams (the first elements): their dofs and their 21 slots.
    pub beam_dofs: Vec<[usize; 6]>,
    pub beam_slots: Vec<[usize; 21]>,
}

impl ElementSlots {
    /// The slots of the elements of `model` with dofs `ed`.
    pub fn new(model: &Model, ed: &ElementDofs, slot: impl Fn(usize, usize) -> usize) -> Self {
        let mut slots = Vec::new();
        let mut off = vec![0];
        for e in 0..ed.len() {
            let d = ed.of_element(e);
            for a in 0..d.len() {
                for b in a..d.len() {
                    slots.push(slot(d[a], d[b]));
                }
            }
            off.push(slots.len());
        }
        let beam_dofs: Vec<[usize; 6]> = (0..model.elements.len())
            .map(|e| ed.of_element(e).try_into().expect("a beam has 6 dofs"))
            .collect();
        let beam_slots: Vec<[usize; 21]> = (0..model.elements.len())
            .map(|e| {
                slots[off[e]..off[e + 1]]
                    .try_into()
                    .expect("a beam has 21 upper-triangle slots")
            })
            .collect();
        Self {
            slots,
            off,
            beam_dofs,
            beam_slots,
        }
    }
}

/// The constant mass matrix: its entries with their slots, the terms of the kinetic energies, the point-mass
/// dofs and the largest diagonal.
pub(super) struct MassTerms {
    /// Entries (i ≤ j, value), their slots and their values alone.
    pub mm: Vec<(usize, usize, f64)>,
    pub mm_slots: Vec<usize>,
    pub mm_vals: Vec<f64>,
    /// The terms c v_i v_j of ½ vᵀ M v between two element dofs and between two point-mass dofs.
    pub kin_beams: Vec<(usize, usize, f64)>,
    pub kin_masses: Vec<(usize, usize, f64)>,
    pub point_mass_dof: Vec<bool>,
    pub m_max: f64,
}

impl MassTerms {
    /// Consistent mass of the elements, lumped masses of the continuum poles, point masses.
    pub fn new(
        model: &Model,
        ed: &ElementDofs,
        slot: impl Fn(usize, usize) -> usize,
    ) -> Result<Self, LinsolveError> {
        let n_dof = model.n_dof();
        let mut mm = Vec::new();
        for (e, el) in model.all_elements().enumerate() {
            let d = ed.of_element(e);
            el.mass_entries(&mut |a, b, m| mm.push((d[a], d[b], m)));
        }
        for p in model.continuum_poles() {
            for (&d, &m) in p.global_dofs().iter().zip(p.lumped_mass()) {
                mm.push((d, d, m));
            }
        }
        let mut point_mass_dof = vec![false; n_dof];
        for (k, pm) in model.masses.iter().enumerate() {
            for d in model.mass_dofs(k) {
                mm.push((d, d, pm.mass));
                point_mass_dof[d] = true;
            }
        }
        let m_max = mm
            .iter()
            .filter(|e| e.0 == e.1)
            .map(|e| e.2)
            .fold(0.0, f64::max);
        if mm.iter().any(|&(i, j, _)| i >= n_dof || j >= n_dof) {
            return Err(LinsolveError::Pattern(
                "a mass entry lies outside the dofs".into(),
            ));
        }
        let mm_slots = mm.iter().map(|&(i, j, _)| slot(i, j)).collect();
        let kin_term = |&(i, j, m): &(usize, usize, f64)| (i, j, if i == j { 0.5 * m } else { m });
        let kin_beams = mm
            .iter()
            .filter(|e| !point_mass_dof[e.0] && !point_mass_dof[e.1])
            .map(kin_term)
            .collect();
        let kin_masses = mm
            .iter()
            .filter(|e| point_mass_dof[e.0] && point_mass_dof[e.1])
            .map(kin_term)
            .collect();
        Ok(Self {
            mm_vals: mm.iter().map(|e| e.2).collect(),
            mm,
            mm_slots,
            kin_beams,
            kin_masses,
            point_mass_dof,
            m_max,
        })
    }
}

/// The constraints' slots: Jacobian columns (with their pattern), augmented blocks, multiplier diagonals and
/// connector curvatures.
pub(super) struct ConstraintSlots {
    /// Jacobian slots and entries (eq, dof), concatenated in constraint order, and where each starts.
    pub jac_slots: Vec<usize>,
    pub jac_pat: Vec<(usize, usize)>,
    pub jac_offsets: Vec<usize>,
    /// Per constraint equation, the upper triangle of its Jacobian row pairs.
    pub aug_slots: Vec<usize>,
    /// The slot of each multiplier's diagonal.
    pub lag_diag_slots: Vec<usize>,
    /// The θθ curvature entry of each constraint (connectors only).
    pub hess_slots: Vec<Option<usize>>,
}

impl ConstraintSlots {
    /// The slots of the constraints of `model` numbered by `num`.
    pub fn new(model: &Model, num: &Numbering, slot: impl Fn(usize, usize) -> usize) -> Self {
        let (n_dof, lag_offsets) = (num.n_dof, &num.lag_offsets);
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
                Constraint::Connector { node_dofs, .. } => Some(slot(node_dofs[2], node_dofs[2])),
                Constraint::Fix { .. } => None,
            });
        }
        Self {
            jac_slots,
            jac_pat,
            jac_offsets,
            aug_slots,
            lag_diag_slots,
            hess_slots,
        }
    }
}

/// The constant loads: gravity f_grav (always on) with max |f_grav|, dead loads per unit load factor, and
/// the largest element stiffness scale.
pub(super) struct Loads {
    pub ff_grav: Vec<f64>,
    pub grav_max: f64,
    pub ff_dead: Vec<f64>,
    pub k_max: f64,
}

impl Loads {
    /// The loads of `model`; `ff_el` is element scratch of the largest element's size.
    pub fn new(model: &Model, ed: &ElementDofs, ff_el: &mut [f64]) -> Self {
        let n_dof = model.n_dof();
        let mut ff_grav = vec![0.0; n_dof];
        for (e, el) in model.all_elements().enumerate() {
            let d = ed.of_element(e);
            let ff = &mut ff_el[..d.len()];
            ff.iter_mut().for_each(|v| *v = 0.0);
            el.gravity_load(model.gravity, ff);
            for (&i, &f) in d.iter().zip(ff.iter()) {
                ff_grav[i] += f;
            }
        }
        for (k, pm) in model.masses.iter().enumerate() {
            ff_grav[model.mass_dofs(k)[1]] -= pm.mass * model.gravity;
        }
        for p in model.continuum_poles() {
            for (&d, f) in p.global_dofs().iter().zip(p.gravity_load(model.gravity)) {
                ff_grav[d] += f;
            }
        }
        let mut ff_dead = vec![0.0; n_dof];
        for &(dof, v) in &model.loads {
            ff_dead[dof] += v;
        }
        let k_max = model
            .all_elements()
            .map(|e| e.stiffness_scale())
            .chain(model.continuum_poles().iter().map(|p| p.stiffness_scale()))
            .fold(0.0, f64::max);
        Self {
            grav_max: ff_grav.iter().fold(0.0, |m, f| acc_max(m, f.abs())),
            ff_grav,
            ff_dead,
            k_max,
        }
    }
}
