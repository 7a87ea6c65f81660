//! The discrete model: beam nodes and corotational elements, point masses, constraints, dead loads and gravity,
//! and the layout of the unknowns.
//!
//! Unknown vector (length `n_dof + n_lagrange`): the dofs in the blocks of the [`DofLayout`] — one block per
//! node and per point mass, in the order they were added (with the beams first: beam node `i` at `3i, 3i+1,
//! 3i+2` (x, y, θ), point mass `k` at `3 n_nodes + 2k, +1` (x, y)) — then one Lagrange multiplier per
//! constraint equation. Translations are absolute positions; rotations are measured from the reference
//! configuration. Ask the layout for dof indices ([`Model::node_dofs`], [`Model::dof_of`],
//! [`Model::mass_dofs`]) rather than computing them.

use super::beam::CorotBeam;
use super::constraint::Constraint;
use super::continuum::{ContinuumMaterial, ContinuumPole, Placement};
use super::element::Element;
use super::error::SolverError;
use super::layout::{Dof, DofLayout, NodeKind};
use super::section::TubeSection;
use super::solid::TubeMeshParams;
use std::ops::Range;
use std::sync::Arc;

/// A point mass with gravity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointMass {
    /// Mass (kg).
    pub mass: f64,
    /// Reference position.
    pub x0: [f64; 2],
}

/// The two reference nodes of a continuum pole (model node indices): the base (to pin) and the tip (to carry
/// the connector), each with (x, y, θ) like a beam node.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PoleNodes {
    /// Node at the base face's centroid.
    pub base: usize,
    /// Node at the top face's centroid.
    pub tip: usize,
    /// Index of the pole among [`Model::continuum_poles`].
    pub pole: usize,
}

/// Nodes, elements, masses, constraints and loads, with the layout of their dofs.
#[derive(Clone, Debug)]
pub struct Model {
    /// Reference positions of the beam nodes.
    pub nodes: Vec<[f64; 2]>,
    /// The corotational beam elements.
    pub elements: Vec<CorotBeam>,
    /// The point masses.
    pub masses: Vec<PointMass>,
    /// The constraints, in the order of their multipliers.
    pub constraints: Vec<Constraint>,
    /// Dead loads (dof, value), multiplied by the load factor in statics.
    pub loads: Vec<(usize, f64)>,
    /// Gravitational acceleration (acts in −y).
    pub gravity: f64,
    /// Elements of other kinds than the beam (see [`add_element`](Self::add_element)).
    others: Vec<Arc<dyn Element>>,
    /// Element groups: continuum poles (see [`add_continuum_pole`](Self::add_continuum_pole)).
    poles: Vec<Arc<ContinuumPole>>,
    layout: DofLayout,
    /// Reference z of each node (0 for the planar beam nodes).
    node_z: Vec<f64>,
    /// Layout block of each node and of each point mass.
    node_block: Vec<usize>,
    mass_block: Vec<usize>,
}

impl Model {
    /// An empty model.
    pub fn new(gravity: f64) -> Self {
        Self {
            nodes: vec![],
            elements: vec![],
            masses: vec![],
            constraints: vec![],
            loads: vec![],
            gravity,
            others: vec![],
            poles: vec![],
            layout: DofLayout::default(),
            node_z: vec![],
            node_block: vec![],
            mass_block: vec![],
        }
    }

    /// A straight beam of `n_el` equal elements from `a` to `b`; returns the node indices.
    pub fn add_beam(
        &mut self,
        a: [f64; 2],
        b: [f64; 2],
        n_el: usize,
        sec: &TubeSection,
    ) -> Vec<usize> {
        let first = self.nodes.len();
        for i in 0..=n_el {
            let s = i as f64 / n_el as f64;
            self.nodes
                .push([a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])]);
            self.node_block.push(self.layout.push(NodeKind::Beam2d));
            self.node_z.push(0.0);
        }
        for i in 0..n_el {
            let (n1, n2) = (first + i, first + i + 1);
            self.elements.push(CorotBeam::new(
                [n1, n2],
                self.nodes[n1],
                self.nodes[n2],
                sec,
            ));
        }
        (first..=first + n_el).collect()
    }

    /// Adds a node of `kind` at the reference position `x0` (x, y, z; z is ignored by planar kinds); returns
    /// its index. Its dofs follow those added before it.
    pub fn add_node(&mut self, kind: NodeKind, x0: [f64; 3]) -> usize {
        self.nodes.push([x0[0], x0[1]]);
        self.node_z.push(x0[2]);
        self.node_block.push(self.layout.push(kind));
        self.nodes.len() - 1
    }

    /// Adds an element of another kind on existing nodes; returns its index among those elements. The
    /// assembly takes it as it takes the beams (see [`Element`]).
    pub fn add_element(&mut self, el: Arc<dyn Element>) -> usize {
        let n: usize = el
            .nodes()
            .iter()
            .map(|&i| self.layout.kind(self.node_block[i]).n_dof())
            .sum();
        assert_eq!(
            n,
            el.n_dof(),
            "the element's dof count must be its nodes' total"
        );
        self.others.push(el);
        self.others.len() - 1
    }

    /// The elements other than the beams.
    pub(crate) fn other_elements(&self) -> impl Iterator<Item = &dyn Element> + '_ {
        self.others.iter().map(|e| &**e)
    }

    /// Every element, the beams first, as the assembly sees them.
    pub fn all_elements(&self) -> impl Iterator<Item = &dyn Element> + '_ {
        self.elements
            .iter()
            .map(|e| e as &dyn Element)
            .chain(self.others.iter().map(|e| &**e))
    }

    /// A model holding only a continuum pole (see [`add_continuum_pole`](Self::add_continuum_pole)): the
    /// counterpart of `Model::new` + [`add_beam`](Self::add_beam) for the vault. Its base node is node 0, its
    /// tip node 1 (dofs 0..3 and 3..6, as a beam's end nodes would have in a two-node beam); add the pin,
    /// the point mass and the connector afterwards exactly as for the beam.
    pub fn continuum_pole(
        gravity: f64,
        mesh: TubeMeshParams,
        mat: ContinuumMaterial,
        base: [f64; 2],
        angle: f64,
    ) -> Result<(Model, PoleNodes), SolverError> {
        let mut m = Model::new(gravity);
        let nodes = m.add_continuum_pole(mesh, mat, base, angle)?;
        Ok((m, nodes))
    }

    /// Adds a continuum pole (hexahedral Neo-Hookean tube, [`ContinuumPole`]) of length `mesh.length` from
    /// `base` along the direction at `angle` (rad, from +x): two reference nodes (base, tip) of kind
    /// [`NodeKind::Beam2d`] and one [`NodeKind::Internal`] block of mesh unknowns after them. Fails if the
    /// mesh has a degenerate element.
    pub fn add_continuum_pole(
        &mut self,
        mesh: TubeMeshParams,
        mat: ContinuumMaterial,
        base: [f64; 2],
        angle: f64,
    ) -> Result<PoleNodes, SolverError> {
        let l = mesh.length;
        let tip_x = if mesh.profile.pre_bend == 0.0 {
            [base[0] + l * angle.cos(), base[1] + l * angle.sin()]
        } else {
            // The pre-bent tube's axis ends at its chord.
            let c = mesh.chord();
            [base[0] + c * angle.cos(), base[1] + c * angle.sin()]
        };
        let b = self.add_node(NodeKind::Beam2d, [base[0], base[1], 0.0]);
        let t = self.add_node(NodeKind::Beam2d, [tip_x[0], tip_x[1], 0.0]);
        let nd = |m: &Self, n| [Dof::X, Dof::Y, Dof::Theta].map(|d| m.dof_of(n, d));
        let node_dofs = [nd(self, b), nd(self, t)];
        let first = self.layout.n_dof();
        let at = Placement {
            base,
            angle,
            nodes: [b, t],
            node_dofs,
            first,
        };
        let pole = ContinuumPole::new(mesh, mat, at)
            .map_err(|e| SolverError::Setup(format!("continuum pole mesh: {e:?}")))?;
        let block = self.layout.push_internal(pole.internal_dofs().len());
        debug_assert_eq!(self.layout.range(block), pole.internal_dofs());
        self.poles.push(Arc::new(pole));
        Ok(PoleNodes {
            base: b,
            tip: t,
            pole: self.poles.len() - 1,
        })
    }

    /// The continuum poles of the model.
    pub fn continuum_poles(&self) -> &[Arc<ContinuumPole>] {
        &self.poles
    }

    /// Adds a point mass; returns its index. Its dofs follow those added before it.
    pub fn add_mass(&mut self, mass: f64, x0: [f64; 2]) -> usize {
        self.masses.push(PointMass { mass, x0 });
        self.mass_block.push(self.layout.push(NodeKind::Point2d));
        self.masses.len() - 1
    }

    /// Adds a constraint; returns its index.
    pub fn add_constraint(&mut self, c: Constraint) -> usize {
        self.constraints.push(c);
        self.constraints.len() - 1
    }

    /// Adds an active connector holding point mass `mass` at `rel` in the frame of beam node `node` (reference
    /// angle `psi0`); returns the constraint index.
    pub fn add_connector(&mut self, node: usize, mass: usize, psi0: f64, rel: [f64; 2]) -> usize {
        let nd = [Dof::X, Dof::Y, Dof::Theta].map(|d| self.dof_of(node, d));
        let c = Constraint::connector(nd, self.mass_dofs(mass), psi0, rel);
        self.add_constraint(c)
    }

    /// Sets the relative position that connector `k` prescribes (motion control). Panics if constraint `k` is
    /// not a connector.
    pub fn set_connector_target(&mut self, k: usize, rel: [f64; 2]) {
        self.constraints[k].set_connector_target(rel);
    }

    /// Sets the value that fixed dof `k` prescribes (a moving support). Panics if constraint `k` is not a
    /// fixed dof.
    pub fn set_fix_value(&mut self, k: usize, value: f64) {
        self.constraints[k].set_fix_value(value);
    }

    /// Pins a node: both translations fixed at their reference values (rotation free). Returns the constraint
    /// indices (x, y).
    pub fn pin(&mut self, node: usize) -> [usize; 2] {
        let p = self.nodes[node];
        [
            self.add_constraint(Constraint::fix(self.dof_of(node, Dof::X), p[0])),
            self.add_constraint(Constraint::fix(self.dof_of(node, Dof::Y), p[1])),
        ]
    }

    /// Clamps a node: translations and rotation fixed.
    pub fn clamp(&mut self, node: usize) -> [usize; 3] {
        let [a, b] = self.pin(node);
        [
            a,
            b,
            self.add_constraint(Constraint::fix(self.dof_of(node, Dof::Theta), 0.0)),
        ]
    }

    /// Global dof `k` (0 = x, 1 = y, 2 = θ) of beam node `node` in a model whose beams were all added before any
    /// point mass. Prefer [`dof_of`](Self::dof_of), which holds for every layout.
    #[inline]
    pub fn node_dof(node: usize, k: usize) -> usize {
        3 * node + k
    }

    /// The dof layout.
    pub fn layout(&self) -> &DofLayout {
        &self.layout
    }

    /// Global dofs of node `node`.
    pub fn node_dofs(&self, node: usize) -> Range<usize> {
        self.layout.range(self.node_block[node])
    }

    /// Global index of `dof` of node `node`.
    pub fn dof_of(&self, node: usize, dof: Dof) -> usize {
        self.layout.dof(self.node_block[node], dof)
    }

    /// Global dofs (x, y) of point mass `m`.
    pub fn mass_dofs(&self, m: usize) -> [usize; 2] {
        let b = self.mass_block[m];
        [self.layout.dof(b, Dof::X), self.layout.dof(b, Dof::Y)]
    }

    /// Global dof `k` (0 = x, 1 = y) of point mass `m`.
    #[inline]
    pub fn mass_dof(&self, m: usize, k: usize) -> usize {
        self.mass_dofs(m)[k]
    }

    /// Number of displacement/rotation dofs.
    pub fn n_dof(&self) -> usize {
        self.layout.n_dof()
    }

    /// Number of Lagrange multipliers (one per constraint equation).
    pub fn n_lagrange(&self) -> usize {
        self.constraints.iter().map(|c| c.n_eq()).sum()
    }

    /// Offset of each constraint's first multiplier inside the multiplier block.
    pub fn lagrange_offsets(&self) -> Vec<usize> {
        let mut off = Vec::with_capacity(self.constraints.len());
        let mut k = 0;
        for c in &self.constraints {
            off.push(k);
            k += c.n_eq();
        }
        off
    }

    /// Reference configuration vector q0 (length n_dof).
    pub fn reference_q(&self) -> Vec<f64> {
        let mut q = vec![0.0; self.n_dof()];
        for (i, p) in self.nodes.iter().enumerate() {
            q[self.dof_of(i, Dof::X)] = p[0];
            q[self.dof_of(i, Dof::Y)] = p[1];
            let b = self.node_block[i];
            if self.layout.kind(b).local(Dof::Z).is_some() {
                q[self.layout.dof(b, Dof::Z)] = self.node_z[i];
            }
        }
        for (k, m) in self.masses.iter().enumerate() {
            let [dx, dy] = self.mass_dofs(k);
            q[dx] = m.x0[0];
            q[dy] = m.x0[1];
        }
        q
    }
}
