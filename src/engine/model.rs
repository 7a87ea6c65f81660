//! The discrete model: beam nodes and corotational elements, point masses, constraints, dead loads and gravity,
//! and the layout of the unknowns.
//!
//! Unknown vector (length `n_dof + n_lagrange`): beam node `i` owns dofs `3i, 3i+1, 3i+2` (x, y, θ), point mass
//! `k` owns `3 n_nodes + 2k, +1` (x, y), then one Lagrange multiplier per constraint equation. Translations are
//! absolute positions; rotations are measured from the reference configuration.

use super::beam::CorotBeam;
use super::constraint::Constraint;
use super::section::TubeSection;

/// A point mass with gravity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointMass {
    pub mass: f64,
    /// Reference position.
    pub x0: [f64; 2],
}

/// Beam nodes, elements, masses and constraints.
#[derive(Clone, Debug)]
pub struct Model {
    /// Reference positions of the beam nodes.
    pub nodes: Vec<[f64; 2]>,
    pub elements: Vec<CorotBeam>,
    pub masses: Vec<PointMass>,
    pub constraints: Vec<Constraint>,
    /// Dead loads (dof, value), multiplied by the load factor in statics.
    pub loads: Vec<(usize, f64)>,
    /// Gravitational acceleration (acts in −y).
    pub gravity: f64,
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

    /// Adds a point mass; returns its index. Masses must be added after all beam nodes.
    pub fn add_mass(&mut self, mass: f64, x0: [f64; 2]) -> usize {
        self.masses.push(PointMass { mass, x0 });
        self.masses.len() - 1
    }

    /// Adds a constraint; returns its index.
    pub fn add_constraint(&mut self, c: Constraint) -> usize {
        self.constraints.push(c);
        self.constraints.len() - 1
    }

    /// Pins a node: both translations fixed at their reference values (rotation free). Returns the constraint
    /// indices (x, y).
    pub fn pin(&mut self, node: usize) -> [usize; 2] {
        let p = self.nodes[node];
        [
            self.add_constraint(Constraint::fix(Self::node_dof(node, 0), p[0])),
            self.add_constraint(Constraint::fix(Self::node_dof(node, 1), p[1])),
        ]
    }

    /// Clamps a node: translations and rotation fixed.
    pub fn clamp(&mut self, node: usize) -> [usize; 3] {
        let [a, b] = self.pin(node);
        [
            a,
            b,
            self.add_constraint(Constraint::fix(Self::node_dof(node, 2), 0.0)),
        ]
    }

    /// Global dof `k` (0 = x, 1 = y, 2 = θ) of beam node `node`.
    #[inline]
    pub fn node_dof(node: usize, k: usize) -> usize {
        3 * node + k
    }

    /// Global dof `k` (0 = x, 1 = y) of point mass `m`.
    #[inline]
    pub fn mass_dof(&self, m: usize, k: usize) -> usize {
        3 * self.nodes.len() + 2 * m + k
    }

    /// Number of displacement/rotation dofs.
    pub fn n_dof(&self) -> usize {
        3 * self.nodes.len() + 2 * self.masses.len()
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
            q[3 * i] = p[0];
            q[3 * i + 1] = p[1];
        }
        for (k, m) in self.masses.iter().enumerate() {
            let d = self.mass_dof(k, 0);
            q[d] = m.x0[0];
            q[d + 1] = m.x0[1];
        }
        q
    }

    /// Total mass of the beams.
    pub fn beam_mass(&self) -> f64 {
        self.elements.iter().map(|e| e.rho_a * e.l0).sum()
    }
}
