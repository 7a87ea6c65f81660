//! The element interface that [`System`](super::System) assembles: any element with a fixed number of dofs
//! taken from the blocks of its nodes (a 2-node beam: 2 × (x, y, θ) = 6; an 8-node hexahedron: 8 × (x, y, z) =
//! 24). The system gathers the element's dofs from the [`DofLayout`](super::DofLayout), evaluates it on its
//! local vectors and scatters the results through slot maps computed once, so an element of a new kind joins
//! without any change to the assembly.
//!
//! Shapes (n = [`Element::n_dof`]): `qe` (n) the element's dofs gathered from q in the order of its nodes and,
//! inside a node, of its [`NodeKind::dofs`](super::NodeKind::dofs); `ff_int` (n) internal force;
//! `kk` (n × n, row-major) consistent tangent ∂f_int/∂qe. Mass and gravity are constant in these dofs.

use std::fmt::Debug;

/// What an element evaluation measured besides its force (and tangent).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ElementEval {
    /// Strain energy of the element (J).
    pub energy: f64,
    /// Largest strain measure the element reports (the beam: bending strain |κ| R).
    pub max_strain: f64,
}

/// A finite element as the assembly sees it.
pub trait Element: Debug + Send + Sync {
    /// The element's nodes (indices of [`Model::nodes`](super::Model::nodes)), in the order of its local dofs.
    fn nodes(&self) -> &[usize];

    /// Number of element dofs: the sum of its nodes' dof counts.
    fn n_dof(&self) -> usize;

    /// Internal force of the configuration `qe` into `ff_int` (both n).
    fn calc_f_int(&self, qe: &[f64], ff_int: &mut [f64]) -> ElementEval;

    /// Internal force into `ff_int` (n) and consistent tangent into `kk` (n × n, row-major; at least its upper
    /// triangle a ≤ b is read).
    fn calc_jacobian(&self, qe: &[f64], kk: &mut [f64], ff_int: &mut [f64]) -> ElementEval;

    /// The constant mass matrix: calls `add(a, b, m_ab)` for local a ≤ b, each nonzero once.
    fn mass_entries(&self, add: &mut dyn FnMut(usize, usize, f64));

    /// Gravity load per unit acceleration g (acting along −y) into `ff` (n), added to what is there.
    fn gravity_load(&self, g: f64, ff: &mut [f64]);

    /// A stiffness of the element (N/m) of the order of its largest tangent entry (the beam: EA/l0): scales
    /// the augmentation and the round-off floor of the Newton test.
    fn stiffness_scale(&self) -> f64;

    /// Total mass of the element (kg).
    fn mass(&self) -> f64;
}
