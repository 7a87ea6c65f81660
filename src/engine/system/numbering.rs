//! Numbering and sparsity pattern, the first stage of [`System::new`](super::System::new): the global dofs
//! of every element gathered from its nodes' blocks, the position of every unknown in the factorisation (a
//! band along the beams with each fixed-dof multiplier after its node block; the identity with a continuum
//! pole, whose supernodal solver orders the unknowns itself) and the upper-triangle pattern of the whole
//! saddle-point matrix (element blocks, constraint rows and their augmented blocks, continuum-pole patterns),
//! from which the solver's symbolic factorisation is built.

use super::Solver;
use crate::engine::layout::NodeKind;
use crate::engine::linsolve::{LinsolveError, SparseLdlt};
use crate::engine::model::Model;
use crate::engine::supernodal::SupernodalLdlt;
use crate::engine::Constraint;

/// The global dofs of every element (beams first, then the other kinds, as the model lists them).
pub(super) struct ElementDofs {
    /// Global dofs of every element, concatenated in element order…
    pub dofs: Vec<usize>,
    /// …and where each element's start (one more entry than elements).
    pub off: Vec<usize>,
}

impl ElementDofs {
    /// Element dofs from their nodes' blocks.
    pub fn of(model: &Model) -> Self {
        let mut dofs = Vec::new();
        let mut off = vec![0];
        for el in model.all_elements() {
            for &nd in el.nodes() {
                dofs.extend(model.node_dofs(nd));
            }
            off.push(dofs.len());
        }
        Self { dofs, off }
    }

    /// The global dofs of element `e`.
    #[inline]
    pub fn of_element(&self, e: usize) -> &[usize] {
        &self.dofs[self.off[e]..self.off[e + 1]]
    }

    /// Number of elements.
    pub fn len(&self) -> usize {
        self.off.len() - 1
    }

    /// The largest dof count of an element (0 without elements).
    pub fn max_len(&self) -> usize {
        (0..self.len())
            .map(|e| self.of_element(e).len())
            .max()
            .unwrap_or(0)
    }
}

/// Sizes of the system and the position of every unknown in the factorisation.
pub(super) struct Numbering {
    pub n_dof: usize,
    pub n_lag: usize,
    /// Multiplier offsets per constraint (inside the λ block).
    pub lag_offsets: Vec<usize>,
    /// `perm[unknown] = position` in the factorisation.
    pub perm: Vec<usize>,
}

impl Numbering {
    /// The numbering of `model`.
    pub fn of(model: &Model) -> Self {
        let n_dof = model.n_dof();
        let n_lag = model.n_lagrange();
        let n = n_dof + n_lag;
        let lag_offsets = model.lagrange_offsets();
        // With a continuum pole the supernodal solver orders the unknowns itself (multipliers last).
        let perm = if model.continuum_poles().is_empty() {
            elimination_order(model, &lag_offsets)
        } else {
            (0..n).collect()
        };
        Self {
            n_dof,
            n_lag,
            lag_offsets,
            perm,
        }
    }

    /// Number of unknowns, dofs and multipliers.
    pub fn n(&self) -> usize {
        self.n_dof + self.n_lag
    }

    /// The upper-triangle pattern of the matrix in factorisation positions: the diagonal, the element blocks,
    /// per constraint its Jacobian column and the augmented block of each equation, the continuum poles'
    /// own patterns.
    pub fn pattern(&self, model: &Model, ed: &ElementDofs) -> Vec<(usize, usize)> {
        let (n_dof, n) = (self.n_dof, self.n());
        let mut pattern: Vec<(usize, usize)> = (0..n).map(|i| (i, i)).collect();
        for e in 0..ed.len() {
            let d = ed.of_element(e);
            for a in 0..d.len() {
                for b in a..d.len() {
                    pattern.push((d[a], d[b]));
                }
            }
        }
        for (k, c) in model.constraints.iter().enumerate() {
            let pat = c.pattern();
            for &(eq, dof) in &pat {
                pattern.push((dof, n_dof + self.lag_offsets[k] + eq));
                for &(eq2, dof2) in &pat {
                    if eq2 == eq {
                        pattern.push((dof, dof2));
                    }
                }
            }
        }
        for p in model.continuum_poles() {
            let (g, sol) = (p.global_dofs(), p.solid());
            for j in 0..sol.n_dof {
                for &i in &sol.row_idx[sol.col_ptr[j]..sol.col_ptr[j + 1]] {
                    pattern.push((g[i], g[j]));
                }
            }
        }
        pattern
            .into_iter()
            .map(|(i, j)| (self.perm[i], self.perm[j]))
            .collect()
    }

    /// The solver with the symbolic factorisation of `pattern`: band LDLᵀ for a beam model, supernodal LDLᵀ
    /// with AMD for a model with a continuum pole.
    pub fn symbolic(
        &self,
        model: &Model,
        pattern: &[(usize, usize)],
    ) -> Result<Solver, LinsolveError> {
        Ok(if model.continuum_poles().is_empty() {
            Solver::Band(SparseLdlt::new(self.n(), pattern)?)
        } else {
            Solver::Supernodal(SupernodalLdlt::new(self.n(), self.n_dof, pattern)?)
        })
    }
}

/// The elimination order: block by block of the dof layout (along the beams: a band), each fixed-dof multiplier
/// right after the node block it holds, then the remaining multipliers (connectors, fixed point-mass dofs). With the pin's multipliers at
/// the very end instead, their rows would fill in across the whole band (a quarter of the factor at 40
/// elements). Every multiplier still comes after the dofs it constrains, as LDLᵀ without pivoting needs.
/// Returns `perm[unknown] = position`.
fn elimination_order(model: &Model, lag_offsets: &[usize]) -> Vec<usize> {
    let layout = model.layout();
    let n_dof = model.n_dof();
    let n = n_dof + model.n_lagrange();
    let mut after_block: Vec<Vec<usize>> = vec![vec![]; layout.len()];
    let mut last = vec![];
    for (k, c) in model.constraints.iter().enumerate() {
        match *c {
            Constraint::Fix { dof, .. }
                if layout.kind(layout.block_of(dof)) != NodeKind::Point2d =>
            {
                after_block[layout.block_of(dof)].push(n_dof + lag_offsets[k])
            }
            _ => (0..c.n_eq()).for_each(|eq| last.push(n_dof + lag_offsets[k] + eq)),
        }
    }
    let mut order = Vec::with_capacity(n);
    for (b, lams) in after_block.iter().enumerate() {
        order.extend(layout.range(b));
        order.extend(lams);
    }
    order.extend(last);
    let mut perm = vec![0; n];
    for (pos, &u) in order.iter().enumerate() {
        perm[u] = pos;
    }
    perm
}
